//! The Rust side of `bench/python_overhead.py`: the same work as the Python package's calls,
//! through the Rust API, so that the script can compare medians measured in one sitting.
//!
//! - `frf_2048`: `ridespec.frf(car, np.geomspace(0.01, 200, 2048))` — the linear model, the
//!   grid, `Frf::compute` and the heave, roll and pitch rows;
//! - `paper_study`: `ridespec.Study.paper().run()`;
//! - `simulate_100k_{body,all}`: `ridespec.simulate(car, u, dt_s=1e-3, outputs=...)` over
//!   100 000 samples with heave, roll and pitch, or every catalogue quantity.
//!
//! Run with `cargo bench -p ridespec --bench python_parity`.

use ridespec::frf::{FrequencyGrid, Frf};
use ridespec::model::full_car::outputs;
use ridespec::model::{Formulation, FullCar, OutputRow};
use ridespec::sim::Simulator;
use ridespec::study::{PsdSpeeds, Study};

fn main() {
    divan::main();
}

/// Samples of the simulation benchmarks.
const STEPS: usize = 100_000;

fn car() -> FullCar {
    FullCar::paper_ev().with_battery_at(0.3, -0.2)
}

/// `np.geomspace(0.01, 200, 2048)`.
fn geomspace() -> Vec<f64> {
    let (a, b, n) = (0.01_f64.ln(), 200.0_f64.ln(), 2048);
    (0..n)
        .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
        .collect()
}

#[divan::bench(sample_count = 200)]
fn frf_2048(bencher: divan::Bencher) {
    let car = car();
    let f = geomspace();
    bencher.bench(|| {
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let grid = FrequencyGrid::from_values(divan::black_box(f.clone())).unwrap();
        let h = Frf::compute(&model, &grid).unwrap();
        outputs::body_displacements()
            .iter()
            .map(|row| h.output(row).unwrap())
            .collect::<Vec<_>>()
    });
}

#[divan::bench(sample_count = 30)]
fn paper_study(bencher: divan::Bencher) {
    bencher.bench(|| Study::paper().run(PsdSpeeds::Report, &|_| {}).unwrap());
}

/// A smooth four-corner input, row-major (sample after sample).
fn inputs() -> Vec<f64> {
    (0..STEPS * 4)
        .map(|i| {
            let (k, j) = (i / 4, i % 4);
            0.01 * ((k as f64) * 1e-3 * (1.0 + j as f64)).sin()
        })
        .collect()
}

fn simulate(bencher: divan::Bencher, rows: &[OutputRow]) {
    let model = car().linear_model(Formulation::Consistent).unwrap();
    let u = inputs();
    let r = rows.len();
    bencher
        .counter(divan::counter::ItemsCount::new(STEPS))
        .bench(|| {
            let mut sim = Simulator::new(&model, 1e-3, rows).unwrap();
            let mut y = vec![0.0; STEPS * r];
            sim.set_initial_quasi_static(&u[..4]).unwrap();
            sim.outputs(&mut y[..r]).unwrap();
            sim.step_many(&u[4..], &mut y[r..]).unwrap();
            y
        });
}

#[divan::bench(sample_count = 30)]
fn simulate_100k_body(bencher: divan::Bencher) {
    simulate(bencher, &outputs::body_displacements());
}

#[divan::bench(sample_count = 30)]
fn simulate_100k_all(bencher: divan::Bencher) {
    let car = car();
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let q = ridespec::statics::static_equilibrium(&model).unwrap();
    simulate(
        bencher,
        &outputs::catalogue(&car, &q, &[outputs::default_seat()]),
    );
}
