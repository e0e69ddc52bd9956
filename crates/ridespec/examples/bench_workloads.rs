//! The four core workloads of the benchmarks as one program, for instruction counts
//! (`bench/instructions.sh`): `bench_workloads WORKLOAD N` runs WORKLOAD N times, where WORKLOAD
//! is `frf_one_case`, `spectral_sweep_one_case`, `whole_paper_study` or `step_all_quantities`
//! (the same work as the divan benchmarks of those names).
use ridespec::frf::Frf;
use ridespec::model::full_car::outputs;
use ridespec::model::{Formulation, FullCar};
use ridespec::sim::Simulator;
use ridespec::spectral::{trapezoid_weights, InputMatrix, InputSpectra, SpectralKernel};
use ridespec::study::{PsdSpeeds, Study};

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_default();
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(1);
    let study = Study::paper();
    let car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let grid = study.grid.build().unwrap();
    let mut total = 0.0;
    match which.as_str() {
        "frf_one_case" => {
            for _ in 0..n {
                total += Frf::compute(&model, &grid).unwrap().at(100)[0].re;
            }
        }
        "spectral_sweep_one_case" => {
            let frf = Frf::compute(&model, &grid).unwrap();
            let rows: Vec<_> = outputs::body_displacements()
                .iter()
                .map(|r| frf.output(r).unwrap())
                .collect();
            let layout = InputMatrix::new(&model.inputs, Formulation::Consistent).unwrap();
            let w = trapezoid_weights(grid.freqs_hz(), None);
            let road: Vec<_> = study
                .speeds_mps
                .iter()
                .map(|&v| InputSpectra::new(&layout, &study.road, grid.freqs_hz(), v, &w).unwrap())
                .collect();
            for _ in 0..n {
                let kernel = SpectralKernel::new(&layout, &rows).unwrap();
                for q in &road {
                    for o in 0..3 {
                        total += kernel.mean_square(q, o).sqrt();
                    }
                }
            }
        }
        "whole_paper_study" => {
            for _ in 0..n {
                total += study.run(PsdSpeeds::Report, &|_| {}).unwrap().cases[0].rms[0][0];
            }
        }
        "step_all_quantities" => {
            let q = ridespec::statics::static_equilibrium(&model).unwrap();
            let rows = outputs::catalogue(&car, &q, &[outputs::default_seat()]);
            let steps = 10_000;
            let u: Vec<f64> = (0..4 * steps)
                .map(|i| 1e-3 * ((i as f64) * 0.37).sin())
                .collect();
            let mut sim = Simulator::new(&model, 1e-3, &rows).unwrap();
            let mut y = vec![0.0; rows.len()];
            for _ in 0..n {
                sim.set_initial_quasi_static(&u[..4]).unwrap();
                for k in 0..steps {
                    sim.step(&u[4 * k..4 * k + 4], &mut y).unwrap();
                    total += y[0];
                }
            }
        }
        other => panic!("unknown workload `{other}`"),
    }
    println!("{which}: {total:e}");
}
