//! Benchmarks of the core numerics (issue 2): the FRF of one case, the spectral sweep of one
//! case, and the whole paper study, plus its scaling in cases × speeds × frequencies.
//!
//! Run with `cargo bench -p ridespec --bench study`.

use ridespec::frf::Frf;
use ridespec::model::full_car::outputs;
use ridespec::model::{Formulation, FullCar};
use ridespec::spectral::{trapezoid_weights, InputMatrix, InputSpectra, RoadSweep, SpectralKernel};
use ridespec::study::{PsdSpeeds, RankingOptions, Study};

fn main() {
    divan::main();
}

/// FRF of one case: 2048 complex 7×7 solves with 4 right-hand sides.
#[divan::bench]
fn frf_one_case(bencher: divan::Bencher) {
    let study = Study::paper();
    let model = FullCar::paper_ev()
        .with_battery_at(0.3, -0.2)
        .linear_model(Formulation::Consistent)
        .unwrap();
    let grid = study.grid.build().unwrap();
    bencher.bench(|| Frf::compute(divan::black_box(&model), &grid).unwrap());
}

/// The spectral sweep of one case: the quadratic-form coefficients from its FRF, then RMS of
/// heave, roll and pitch at all 46 speeds. The road's per-speed factors are shared by all cases
/// of a study and are benchmarked apart (`road_factors_all_speeds`).
#[divan::bench]
fn spectral_sweep_one_case(bencher: divan::Bencher) {
    let study = Study::paper();
    let model = FullCar::paper_ev()
        .with_battery_at(0.3, -0.2)
        .linear_model(Formulation::Consistent)
        .unwrap();
    let grid = study.grid.build().unwrap();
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
    bencher.bench(|| {
        let kernel = SpectralKernel::new(&layout, divan::black_box(&rows)).unwrap();
        let mut total = 0.0;
        for q in &road {
            for o in 0..3 {
                total += kernel.mean_square(q, o).sqrt();
            }
        }
        total
    });
}

/// The road side of a study at all 46 speeds (shared by every case), as the study computes it:
/// the input layout and the stacked input factors (in parallel over speeds).
#[divan::bench]
fn road_factors_all_speeds(bencher: divan::Bencher) {
    let study = Study::paper();
    let model = FullCar::paper_ev()
        .linear_model(Formulation::Consistent)
        .unwrap();
    let grid = study.grid.build().unwrap();
    bencher.bench(|| {
        RoadSweep::new(
            &model.inputs,
            Formulation::Consistent,
            &study.road,
            &grid,
            &study.speeds_mps,
            None,
        )
        .unwrap()
    });
}

/// The road's temporal spectra alone (PSD, coherence) at every grid point and speed: the part
/// of `road_factors_all_speeds` that is not the phasor and the layout.
#[divan::bench]
fn road_temporal_spectra_all_speeds(bencher: divan::Bencher) {
    let study = Study::paper();
    let grid = study.grid.build().unwrap();
    bencher.bench(|| {
        let mut total = 0.0;
        for &v in &study.speeds_mps {
            for &f in grid.freqs_hz() {
                let s = study.road.temporal(f, v);
                total += s.rr + s.lr.re;
            }
        }
        total
    });
}

/// The whole paper study: 9 cases × 46 speeds × 2048 frequencies, every PSD at the report
/// speeds and every RMS (computation only; the CLI's file writing is measured by
/// `bench/study_wall.sh`).
#[divan::bench(sample_count = 50)]
fn whole_paper_study(bencher: divan::Bencher) {
    let study = Study::paper();
    bencher.bench(|| study.run(PsdSpeeds::Report, &|_| {}).unwrap());
}

/// The paper study with every catalogue quantity (`outputs = None`: body motion, the battery
/// and seat points, suspension travel, tyre deflection, force and load ratio, wheel motion)
/// instead of the paper's selection; issue 4 asks that all these quantities at most double the
/// run time of `whole_paper_study`. Compare with
/// `cargo bench -p ridespec --bench study -- whole_paper_study paper_study_all_quantities`.
#[divan::bench(sample_count = 50)]
fn paper_study_all_quantities(bencher: divan::Bencher) {
    let mut study = Study::paper();
    study.outputs = None;
    bencher.bench(|| study.run(PsdSpeeds::Report, &|_| {}).unwrap());
}

/// Scaling with the number of frequencies (cases and speeds fixed): time should double with
/// the grid.
#[divan::bench(args = [512, 1024, 2048, 4096], sample_count = 30)]
fn study_scaling_frequencies(bencher: divan::Bencher, points: usize) {
    let mut study = Study::paper();
    study.grid.points = points;
    bencher.bench(|| study.run(PsdSpeeds::Report, &|_| {}).unwrap());
}

/// Scaling with the number of speeds.
#[divan::bench(args = [23, 46, 92, 184], sample_count = 30)]
fn study_scaling_speeds(bencher: divan::Bencher, speeds: usize) {
    let mut study = Study::paper();
    study.speeds_mps = (1..=speeds)
        .map(|k| k as f64 * 46.0 / speeds as f64)
        .collect();
    study.report_speeds_mps.clear();
    bencher.bench(|| study.run(PsdSpeeds::Report, &|_| {}).unwrap());
}

/// Scaling with the number of cases.
#[divan::bench(args = [9, 18, 36], sample_count = 30)]
fn study_scaling_cases(bencher: divan::Bencher, cases: usize) {
    let mut study = Study::paper();
    let base = study.cases.clone();
    study.cases = (0..cases).map(|i| base[i % base.len()].clone()).collect();
    bencher.bench(|| study.run(PsdSpeeds::Report, &|_| {}).unwrap());
}

/// Analytic sensitivities of one case of the paper study (case 2, front right): the derivatives
/// of the 5 index-set quantities' mean RMS and of both indices with respect to 30 parameters,
/// 46 speeds × 2048 frequencies, with case 1 as the baseline. Compare with
/// `whole_paper_study` (one run of 9 cases), the unit of a finite difference, which needs two
/// runs per parameter.
#[divan::bench(sample_count = 10)]
fn sensitivities_one_case(bencher: divan::Bencher) {
    let study = Study::paper();
    bencher.bench(|| study.sensitivities(divan::black_box(1)).unwrap());
}

/// Rank stability of the paper study's 9 cases and 2 index sets: leave-one-out, 7 band
/// edges, classes A–D and 200 Monte Carlo vehicles (the defaults), 46 speeds × 2048
/// frequencies, on the machine's threads.
#[divan::bench(sample_count = 3, sample_size = 1)]
fn rank_stability_paper_200_draws(bencher: divan::Bencher) {
    let study = Study::paper();
    let options = RankingOptions::default();
    bencher.bench(|| study.rank_stability(divan::black_box(&options)).unwrap());
}
