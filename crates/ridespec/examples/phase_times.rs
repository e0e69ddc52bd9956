use ridespec::frf::Frf;
use ridespec::modal::modal_analysis;
use ridespec::model::Formulation;
use ridespec::spectral::*;
use ridespec::statics::static_equilibrium;
use ridespec::study::{PsdSpeeds, Study};
use std::time::Instant;
fn t<R>(name: &str, n: usize, f: impl Fn() -> R) {
    let mut best = f64::INFINITY;
    for _ in 0..n {
        let s = Instant::now();
        std::hint::black_box(f());
        best = best.min(s.elapsed().as_secs_f64());
    }
    println!("{name:40} {:9.3} ms", best * 1e3);
}
fn main() {
    let mut study = Study::paper();
    if std::env::var("ALL").is_ok() {
        study.outputs = None;
    }
    if let Ok(n) = std::env::var("LOOP") {
        for _ in 0..n.parse::<usize>().unwrap() {
            std::hint::black_box(study.run(PsdSpeeds::Report, &|_| {}).unwrap());
        }
        return;
    }
    let grid = study.grid.build().unwrap();
    let freqs = grid.freqs_hz();
    let w = trapezoid_weights(freqs, None);
    let car = study.vehicle.with_battery_at(0.3, -0.2);
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let layout =
        InputMatrix::for_road(&model.inputs, Formulation::Consistent, &study.road).unwrap();
    t("whole study", 20, || study.run(PsdSpeeds::Report, &|_| {}));
    t("sweep", 20, || {
        SpeedSweep::from_road(&layout, &study.road, freqs, &study.speeds_mps, &w)
    });
    t("modal", 20, || modal_analysis(&model));
    t("frf", 20, || Frf::compute(&model, &grid));
    let frf = Frf::compute(&model, &grid).unwrap();
    let sq = static_equilibrium(&model).unwrap();
    let qs = study.quantities(&car, &sq).unwrap();
    println!("{} quantities", qs.len());
    t("outputs", 20, || {
        qs.iter()
            .map(|q| frf.output(q).unwrap())
            .collect::<Vec<_>>()
    });
    let rows: Vec<_> = qs.iter().map(|q| frf.output(q).unwrap()).collect();
    t("kernel", 20, || SpectralKernel::new(&layout, &rows));
    let kernel = SpectralKernel::new(&layout, &rows).unwrap();
    let sweep = SpeedSweep::from_road(&layout, &study.road, freqs, &study.speeds_mps, &w).unwrap();
    t("mean_squares", 20, || kernel.mean_squares(&sweep));
    let rf = InputSpectra::new(&layout, &study.road, freqs, 10.0, &w).unwrap();
    t("psd 1 speed all q", 20, || {
        let mut g = vec![0.0; freqs.len()];
        for o in 0..rows.len() {
            kernel.psd(&rf, o, &mut g);
        }
        g
    });
    t("stats 1 speed all q", 20, || {
        let mut g = vec![0.0; freqs.len()];
        for o in 0..rows.len() {
            kernel.psd(&rf, o, &mut g);
            std::hint::black_box(ridespec::stats::spectral_stats(&g, freqs, &w));
        }
        g
    });
    t("input spectra 1 speed", 20, || {
        InputSpectra::new(&layout, &study.road, freqs, 10.0, &w)
    });
    t("whole study", 20, || study.run(PsdSpeeds::Report, &|_| {}));
}
