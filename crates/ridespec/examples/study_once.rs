//! Runs the paper study once, with the paper's quantities or (`all`) with every quantity, `n`
//! times: a fixed workload for instruction counts and CPU time (`bench/study_ratio.sh`).
use ridespec::study::{PsdSpeeds, Study};

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "paper".into());
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut study = Study::paper();
    if which == "all" {
        study.outputs = None;
    }
    let mut total = 0.0;
    for _ in 0..n {
        let r = study
            .run(PsdSpeeds::Report, &|_| {})
            .expect("the paper study runs");
        total += r.cases[0].rms[0][0];
    }
    println!("{which}: {total:e}");
}
