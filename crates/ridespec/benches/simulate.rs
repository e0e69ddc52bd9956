//! Time-domain simulator throughput (issue 6): steps per second of the 7-DoF `paper-ev` with
//! every catalogue quantity as an output (the battery CG and the default seat point included).
//!
//! Run with `cargo bench -p ridespec --bench simulate`. divan reports the time per call; each
//! call advances [`STEPS`] steps, so steps/s = STEPS / (median time). The `throughput` line
//! (items = steps) prints it directly.

use ridespec::model::full_car::outputs;
use ridespec::model::{Formulation, FullCar, LinearModel, OutputRow};
use ridespec::sim::Simulator;

fn main() {
    divan::main();
}

/// Steps per benchmark call.
const STEPS: usize = 100_000;

/// The road inputs of the benchmark: a smooth four-corner signal, precomputed so that only the
/// simulator is timed.
fn inputs() -> Vec<f64> {
    (0..STEPS * 4)
        .map(|i| {
            let (k, j) = (i / 4, i % 4);
            0.01 * ((k as f64) * 1e-3 * (1.0 + j as f64)).sin()
        })
        .collect()
}

/// `Simulator::step` in a loop, all catalogue quantities (39 rows), h = 1 ms.
#[divan::bench]
fn step_all_quantities(bencher: divan::Bencher) {
    let car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let q = ridespec::statics::static_equilibrium(&model).unwrap();
    let rows = outputs::catalogue(&car, &q, &[outputs::default_seat()]);
    bench_steps(bencher, &model, &rows);
}

/// The same with only heave, roll and pitch: the transition `x_{k+1} = T z` dominates.
#[divan::bench]
fn step_body_displacements(bencher: divan::Bencher) {
    let car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let rows = outputs::body_displacements();
    bench_steps(bencher, &model, &rows);
}

/// `STEPS` calls of `Simulator::step` from a quasi-static start, h = 1 ms.
fn bench_steps(bencher: divan::Bencher, model: &LinearModel, rows: &[OutputRow]) {
    let u = inputs();
    let mut sim = Simulator::new(model, 1e-3, rows).unwrap();
    let mut y = vec![0.0; rows.len()];
    bencher
        .counter(divan::counter::ItemsCount::new(STEPS))
        .bench_local(|| {
            sim.set_initial_quasi_static(&u[..4]).unwrap();
            let mut acc = 0.0;
            for k in 0..STEPS {
                sim.step(&u[4 * k..4 * k + 4], &mut y).unwrap();
                acc += y[0];
            }
            divan::black_box(acc)
        });
}
