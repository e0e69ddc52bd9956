//! The paper's study: nine battery positions, 1…46 m/s, the embedded class A road; prints each
//! case's mean RMS of heave, roll and pitch, the paper's index and its rank.
//!
//! Run with `cargo run --release -p ridespec --example paper_study [paper-as-printed]`.
use ridespec::model::Formulation;
use ridespec::study::{PsdSpeeds, Study};

fn main() -> ridespec::Result<()> {
    let mut study = Study::paper();
    if let Some(name) = std::env::args().nth(1) {
        study.formulation = name.parse::<Formulation>()?;
    }
    let result = study.run(PsdSpeeds::Report, &|_| {})?;

    let index = result.index();
    let columns: Vec<usize> = ["heave_m", "roll_rad", "pitch_rad"]
        .iter()
        .map(|q| {
            result
                .column(q)
                .expect("the paper's quantities are computed")
        })
        .collect();
    println!(
        "{} formulation; RMS about static equilibrium, mean over {} speeds",
        study.formulation.name(),
        result.speeds_mps.len()
    );
    println!("case  battery position              heave mm  roll deg  pitch deg  index  rank");
    for (c, case) in result.cases.iter().enumerate() {
        let mean =
            |q: usize| case.rms.iter().map(|row| row[q]).sum::<f64>() / case.rms.len() as f64;
        println!(
            "{:>4}  {:<26}  {:>8.3}  {:>8.4}  {:>9.4}  {:>5.3}  {:>4}",
            case.number,
            case.case.name,
            mean(columns[0]) * 1e3,
            mean(columns[1]).to_degrees(),
            mean(columns[2]).to_degrees(),
            index.index[c],
            index.rank[c]
        );
    }
    Ok(())
}
