//! The time-domain cross-checks of docs/conventions.md#verification: spectral results against an
//! exact-discretisation simulation of the same linear model. These are the tests that fix every
//! sign: the wheelbase delay, the `E[X·Y*]` cross-spectrum convention and the corner order.

use crate::multisine;
use ridespec::frf::{FrequencyGrid, Frf};
use ridespec::model::{Formulation, FullCar, OutputRow, Unit};
use ridespec::sim::Simulator;
use ridespec::C64;
use std::f64::consts::PI;

/// Outputs compared: heave, roll, pitch and the four wheel hops.
fn dof_rows(n_dofs: usize, n_inputs: usize) -> Vec<OutputRow> {
    (0..n_dofs)
        .map(|i| {
            let mut dq = vec![0.0; n_dofs];
            dq[i] = 1.0;
            OutputRow::displacement(format!("q{i}"), Unit::Metre, dq, n_inputs)
        })
        .collect()
}

#[test]
fn spectral_rms_matches_multisine_simulation_within_one_percent() {
    // 20 s period (Δf = 0.05 Hz), lines up to 15 Hz: the body modes (1.1–1.8 Hz) and the
    // wheel hop (10.5 Hz) are inside. h = 1 ms divides the period.
    let (df, k_max, h) = (0.05, 300, 1e-3);
    let cases = [
        ("eccentric front right", 0.3, -0.2),
        ("concentric", 0.0, 0.0),
    ];
    let names = ["heave", "roll", "pitch", "z1", "z2", "z3", "z4"];
    let mut worst: f64 = 0.0;
    for (label, e, f) in cases {
        let car = FullCar::paper_ev().with_battery_at(e, f);
        for (speed, seed) in [(10.0, 1), (27.0, 2)] {
            let (freqs, amps) = multisine::road(speed, df, k_max, seed);
            let model = car.linear_model(Formulation::Consistent).unwrap();
            let rows = dof_rows(7, 4);
            let spec = multisine::spectral_rms(
                &model,
                Formulation::Consistent,
                speed,
                &freqs,
                &amps,
                &rows,
            );
            let sim =
                multisine::simulated_rms(&model, car.wheelbase_m(), speed, &freqs, &amps, h, &rows);
            for i in 0..7 {
                let rel = (spec[i] - sim[i]).abs() / sim[i];
                worst = worst.max(rel);
                assert!(
                    rel < 0.01,
                    "{label}, {speed} m/s, {}: spectral {} vs simulated {} ({:.3} %)",
                    names[i],
                    spec[i],
                    sim[i],
                    100.0 * rel
                );
            }
        }
    }
    eprintln!("multi-sine check: worst relative RMS difference {worst:.2e}");
}

#[test]
fn printed_eq15_fails_the_same_check() {
    // The check above can fail: the printed Eq. 15 (a car driving backwards,
    // docs/conventions.md#inconsistencies, item 3) misses the simulated pitch RMS by more than the
    // 1 % tolerance at some speed.
    let car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
    let (df, k_max, h) = (0.05, 300, 1e-3);
    let mut worst: f64 = 0.0;
    for (speed, seed) in [(10.0, 1), (27.0, 2)] {
        let (freqs, amps) = multisine::road(speed, df, k_max, seed);
        // Simulate the printed model itself (its M lacks the battery couplings), so the only
        // thing left to differ is the printed input matrix.
        let model = car.linear_model(Formulation::PaperAsPrinted).unwrap();
        let rows = dof_rows(7, 4);
        let printed = multisine::spectral_rms(
            &model,
            Formulation::PaperAsPrinted,
            speed,
            &freqs,
            &amps,
            &rows,
        );
        let sim =
            multisine::simulated_rms(&model, car.wheelbase_m(), speed, &freqs, &amps, h, &rows);
        worst = worst.max((printed[2] - sim[2]).abs() / sim[2]);
    }
    eprintln!(
        "printed Eq. 15: worst pitch RMS error {:.1} %",
        100.0 * worst
    );
    assert!(
        worst > 0.01,
        "printed Eq. 15 pitch error only {:.3} %",
        100.0 * worst
    );
}

#[test]
fn full_car_frf_matches_sine_steady_state() {
    // Drive one road input with a unit sine at f and fit the steady-state amplitude and phase
    // of every DoF over whole periods; compare with H(f) from the frequency-domain solver.
    let car = FullCar::paper_ev().with_battery_at(-0.3, 0.2);
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let rows = dof_rows(7, 4);
    for &(f, input) in &[(1.25, 0usize), (1.6, 3), (10.5, 1), (4.0, 2)] {
        let h = 1.0 / (f * 400.0);
        let mut sim = Simulator::new(&model, h, &rows).unwrap();
        let per = 400;
        let warm_periods = (25.0 * f).ceil() as usize;
        let mut u = [0.0; 4];
        sim.set_initial_quasi_static(&u).unwrap();
        let mut y = [0.0; 7];
        let mut proj = [C64::new(0.0, 0.0); 7];
        for n in 1..=(warm_periods + 2) * per {
            let t = n as f64 * h;
            u[input] = (2.0 * PI * f * t).sin();
            sim.step(&u, &mut y).unwrap();
            if n > warm_periods * per {
                // y(t) = Re(Y e^{jωt}) with u = sin ωt = Re(−j e^{jωt}); project on e^{−jωt}.
                let e = C64::from_polar(1.0, -2.0 * PI * f * t);
                for i in 0..7 {
                    proj[i] += e * y[i] * (2.0 / (2 * per) as f64);
                }
            }
        }
        let frf = Frf::compute(&model, &FrequencyGrid::from_values(vec![f]).unwrap()).unwrap();
        // The first-order hold turns a sampled sine into one of amplitude sinc²(ωh/2).
        let x = PI * f * h;
        let hold = (x.sin() / x).powi(2);
        for i in 0..7 {
            let expected = frf.at(0)[i * 4 + input] * C64::new(0.0, -1.0) * hold;
            let err = (proj[i] - expected).norm();
            let scale = frf.at(0).iter().map(|z| z.norm()).fold(0.0, f64::max);
            assert!(
                err <= 2e-4 * scale,
                "f = {f} Hz, input {input}, DoF {i}: simulated {} vs FRF {expected}",
                proj[i]
            );
        }
    }
}
