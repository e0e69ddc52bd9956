//! One car's modes and frequency response: natural frequencies, damping and dominant DoF, then
//! the FRF magnitude of heave, roll and pitch from the front-right road input at each body mode.
//!
//! Run with `cargo run --release -p ridespec --example frf_one_car [E F]` (battery position in m,
//! forward and left of the body CG; default 0.3 −0.2, front right).
use ridespec::frf::{FrequencyGrid, Frf};
use ridespec::modal::modal_analysis;
use ridespec::model::{Formulation, FullCar};

fn main() -> ridespec::Result<()> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let (e, f) = match args[..] {
        [e, f] => (e, f),
        _ => (0.3, -0.2),
    };
    let car = FullCar::paper_ev().with_battery_at(e, f);
    let model = car.linear_model(Formulation::Consistent)?;

    let modal = modal_analysis(&model)?;
    println!("battery at e = {e} m, f = {f} m");
    println!("mode  freq Hz  damping  dominant DoF");
    for (i, m) in modal.modes.iter().enumerate() {
        let dof = &model.dofs[m.dominant_dof].name;
        println!(
            "{:>4}  {:>7.3}  {:>7.3}  {dof}",
            i + 1,
            m.freq_hz,
            m.damping_ratio
        );
    }

    // The FRF on a grid made of the three body-mode frequencies.
    let body: Vec<f64> = modal.modes.iter().take(3).map(|m| m.freq_hz).collect();
    let grid = FrequencyGrid::from_values(body.clone())?;
    let frf = Frf::compute(&model, &grid)?;
    println!("\n|H| from u_fr (front-right road input), per m of road");
    println!(" freq Hz  heave m/m  roll rad/m  pitch rad/m");
    let rows: Vec<_> = ["heave", "roll", "pitch"]
        .iter()
        .map(|d| frf.output(&model.dof_output(d)?))
        .collect::<ridespec::Result<_>>()?;
    for (k, f_hz) in body.iter().enumerate() {
        // Input 0 is u_fr: corners are in the order FR, FL, RR, RL.
        let mag: Vec<f64> = rows.iter().map(|r| r.at(k)[0].norm()).collect();
        println!(
            "{f_hz:>8.3}  {:>9.4}  {:>10.4}  {:>11.4}",
            mag[0], mag[1], mag[2]
        );
    }
    Ok(())
}
