//! Frequency response (docs/conventions.md#frf, #verification): the quarter car against its
//! closed-form transfer functions, the quarter-car reduction of a symmetric full car, the
//! dynamic-stiffness residual of the full car, the static limit, response rows, and the frequency
//! grids.

use crate::{arb_car, assert_key, asymmetric_car, complex_solve, rows, SplitMix};
use proptest::prelude::*;
use ridespec::conventions::Corner;
use ridespec::frf::{FrequencyGrid, Frf, Spacing};
use ridespec::model::full_car::outputs;
use ridespec::model::{
    Battery, Formulation, FullCar, LinearModel, OutputRow, QuantityKind, QuarterCar, Unit,
};
use ridespec::C64;
use std::f64::consts::PI;

const J: C64 = C64 { re: 0.0, im: 1.0 };

/// Closed-form quarter-car receptances (body, wheel) per metre of road.
///
/// Equations of motion (z_s body, z_u wheel, u road):
/// ```text
/// ms z̈s + cs(żs − żu) + ks(zs − zu) = 0
/// mu z̈u + cs(żu − żs) + ks(zu − zs) + ct(żu − u̇) + kt(zu − u) = 0
/// ```
/// With `S = ks + jωcs` (suspension), `T = kt + jωct` (tyre), the harmonic balance is
/// `[[S − ω²ms, −S], [−S, S + T − ω²mu]]·[Zs, Zu] = [0, T·U]`, so by Cramer's rule
/// `Zs/U = T·S/Δ`, `Zu/U = T·(S − ω²ms)/Δ`, `Δ = (S − ω²ms)(S + T − ω²mu) − S²`.
/// For ct = 0 this is the brief's `kt(ks + jωcs)/[(ks − ω²ms + jωcs)(ks + kt − ω²mu + jωcs) − (ks + jωcs)²]`.
fn quarter_closed_form(q: &QuarterCar, w: f64) -> (C64, C64) {
    let s = C64::new(q.spring_n_per_m, w * q.damper_n_s_per_m);
    let t = C64::new(q.tyre_stiffness_n_per_m, w * q.tyre_damping_n_s_per_m);
    let a = s - w * w * q.sprung_mass_kg;
    let delta = a * (s + t - w * w * q.unsprung_mass_kg) - s * s;
    (t * s / delta, t * a / delta)
}

/// Tolerance 1e-10 relative: a 2×2 complex LU against Cramer's rule, both exact to rounding
/// except near the (damped, so never exact) resonances.
#[test]
fn quarter_car_matches_closed_form() {
    for ct in [0.0, 150.0] {
        let q = QuarterCar {
            sprung_mass_kg: 420.0,
            unsprung_mass_kg: 46.0,
            spring_n_per_m: 24_000.0,
            damper_n_s_per_m: 1_700.0,
            tyre_stiffness_n_per_m: 180_000.0,
            tyre_damping_n_s_per_m: ct,
        };
        let grid = FrequencyGrid::new(0.01, 100.0, 400, Spacing::Log).unwrap();
        let frf = Frf::compute(&q.linear_model().unwrap(), &grid).unwrap();
        assert_eq!((frf.n_dofs(), frf.n_inputs()), (2, 1));
        for (k, &f) in grid.freqs_hz().iter().enumerate() {
            let (hb, hw) = quarter_closed_form(&q, 2.0 * PI * f);
            let h = frf.at(k);
            assert!((h[0] - hb).norm() <= 1e-10 * hb.norm(), "body at {f} Hz");
            assert!((h[1] - hw).norm() <= 1e-10 * hw.norm(), "wheel at {f} Hz");
        }
        // Physical limits: |H_body| → 1 at low frequency, and the high-frequency body
        // response falls off (an isolating suspension).
        assert!((frf.at(0)[0] - 1.0).norm() < 1e-4);
        assert!(frf.at(grid.len() - 1)[0].norm() < 1e-3);
    }
}

/// docs/conventions.md#verification (limits): a full car with four identical corners, a = b, c = d
/// and a concentric battery, lifted by the same road motion under all four tyres, moves in pure
/// heave, and heave and wheel hop are exactly the quarter car with a quarter of the sprung mass.
#[test]
fn symmetric_full_car_reduces_to_quarter_car() {
    let (ks, cs, kt, mw) = (23_000.0, 1_750.0, 185_000.0, 44.0);
    let car = FullCar {
        body_mass_kg: 1400.0,
        roll_inertia_kg_m2: 700.0,
        pitch_inertia_kg_m2: 1900.0,
        a_m: 1.5,
        b_m: 1.5,
        c_m: 0.8,
        d_m: 0.8,
        cg_height_m: 0.5,
        spring_n_per_m: [ks; 4],
        damper_n_s_per_m: [cs; 4],
        tyre_stiffness_n_per_m: [kt; 4],
        tyre_damping_n_s_per_m: [0.0; 4],
        wheel_mass_kg: [mw; 4],
        battery: Battery {
            mass_kg: 320.0,
            e_m: 0.0,
            f_m: 0.0,
        },
        payloads: Vec::new(),
        battery_mounts: None,
        seat: None,
    };
    let q = QuarterCar {
        sprung_mass_kg: (1400.0 + 320.0) / 4.0,
        unsprung_mass_kg: mw,
        spring_n_per_m: ks,
        damper_n_s_per_m: cs,
        tyre_stiffness_n_per_m: kt,
        tyre_damping_n_s_per_m: 0.0,
    };
    let grid = FrequencyGrid::new(0.05, 50.0, 200, Spacing::Log).unwrap();
    let frf = Frf::compute(&car.linear_model(Formulation::Consistent).unwrap(), &grid).unwrap();
    for (k, &f) in grid.freqs_hz().iter().enumerate() {
        let h = frf.at(k);
        let uniform = |dof: usize| (0..4).map(|j| h[dof * 4 + j]).sum::<C64>();
        let (hb, hw) = quarter_closed_form(&q, 2.0 * PI * f);
        assert!(
            (uniform(0) - hb).norm() <= 1e-9 * hb.norm(),
            "heave at {f} Hz"
        );
        for wheel in 3..7 {
            assert!(
                (uniform(wheel) - hw).norm() <= 1e-9 * hw.norm(),
                "wheel at {f} Hz"
            );
        }
        assert!(uniform(1).norm() <= 1e-9 * hb.norm(), "roll at {f} Hz");
        assert!(uniform(2).norm() <= 1e-9 * hb.norm(), "pitch at {f} Hz");
    }
}

/// `‖(K − ω²M + jωC)H − (F_k + jωF_c)‖` relative to `‖D‖·‖H‖ + ‖F‖` below 1e-12, and H equal
/// to an independent Gaussian-elimination solve to 1e-9.
fn check_residual(model: &LinearModel, freqs: Vec<f64>) {
    let grid = FrequencyGrid::from_values(freqs).unwrap();
    let frf = Frf::compute(model, &grid).unwrap();
    let (m, c, k) = (
        rows(&model.mass),
        rows(&model.damping),
        rows(&model.stiffness),
    );
    let (fk, fc) = (rows(&model.input_stiffness), rows(&model.input_damping));
    let (n, ni) = (model.n_dofs(), model.n_inputs());
    for (kk, &f) in grid.freqs_hz().iter().enumerate() {
        let w = 2.0 * PI * f;
        let d: Vec<Vec<C64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| C64::new(k[i][j] - w * w * m[i][j], w * c[i][j]))
                    .collect()
            })
            .collect();
        let h = frf.at(kk);
        let dnorm = d.iter().flatten().map(|x| x.norm()).fold(0.0, f64::max);
        for col in 0..ni {
            let hc: Vec<C64> = (0..n).map(|i| h[i * ni + col]).collect();
            let rhs: Vec<C64> = (0..n)
                .map(|i| C64::new(fk[i][col], w * fc[i][col]))
                .collect();
            let hnorm = hc.iter().map(|x| x.norm()).fold(0.0, f64::max);
            let fnorm = rhs.iter().map(|x| x.norm()).fold(0.0, f64::max);
            for i in 0..n {
                let r: C64 = (0..n).map(|j| d[i][j] * hc[j]).sum::<C64>() - rhs[i];
                assert!(
                    r.norm() <= 1e-12 * (n as f64 * dnorm * hnorm + fnorm),
                    "residual {r} at {f} Hz, row {i}, input {col}"
                );
            }
            let own = complex_solve(d.clone(), rhs);
            for i in 0..n {
                assert!(
                    (own[i] - hc[i]).norm() <= 1e-9 * hnorm,
                    "H[{i}][{col}] at {f} Hz: {} vs own solve {}",
                    hc[i],
                    own[i]
                );
            }
        }
    }
}

fn random_freqs(seed: u64, count: usize) -> Vec<f64> {
    let mut rng = SplitMix(seed);
    let mut f: Vec<f64> = (0..count)
        .map(|_| 10f64.powf(rng.uniform(-2.0, 2.3)))
        .collect();
    f.sort_by(f64::total_cmp);
    f.dedup();
    f
}

#[test]
fn full_car_dynamic_stiffness_residual() {
    for formulation in [Formulation::Consistent, Formulation::PaperAsPrinted] {
        check_residual(
            &FullCar::paper_ev()
                .with_battery_at(0.3, -0.2)
                .linear_model(formulation)
                .unwrap(),
            random_freqs(7, 40),
        );
        check_residual(
            &asymmetric_car().linear_model(formulation).unwrap(),
            random_freqs(11, 40),
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn random_vehicle_dynamic_stiffness_residual(car in arb_car(), seed in any::<u64>()) {
        check_residual(&car.linear_model(Formulation::Consistent).unwrap(), random_freqs(seed, 8));
    }
}

/// At ω = 0, H = K⁻¹F: a unit lift of all four road inputs lifts the whole car rigidly
/// (heave 1 m, every wheel 1 m, no roll or pitch) — K·[1,0,0,1,1,1,1] = F·[1,1,1,1] because the
/// springs do not deflect. Each single input's static response is checked against an
/// independent solve of K x = F e_j. Tolerance 1e-12 at ω = 0; at 1e-4 Hz the inertia terms are
/// ~(2π·1e-4)²·M/K ≈ 1e-8 of the static values, so 1e-6 there.
#[test]
fn static_limit_is_rigid_lift() {
    for car in [
        FullCar::paper_ev().with_battery_at(0.6, 0.2),
        asymmetric_car(),
    ] {
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let grid = FrequencyGrid::from_values(vec![0.0, 1e-4]).unwrap();
        let frf = Frf::compute(&model, &grid).unwrap();
        let want = [1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0];
        for (k, tol) in [(0, 1e-12), (1, 1e-6)] {
            let h = frf.at(k);
            for (dof, &w) in want.iter().enumerate() {
                let lift: C64 = (0..4).map(|j| h[dof * 4 + j]).sum();
                assert!((lift - w).norm() <= tol, "dof {dof} at grid {k}: {lift}");
            }
        }
        let kmat: Vec<Vec<C64>> = rows(&model.stiffness)
            .into_iter()
            .map(|r| r.into_iter().map(|v| C64::new(v, 0.0)).collect())
            .collect();
        for j in 0..4 {
            let rhs: Vec<C64> = (0..7)
                .map(|i| C64::new(model.input_stiffness[(i, j)], 0.0))
                .collect();
            let x = complex_solve(kmat.clone(), rhs);
            for (i, xi) in x.iter().enumerate() {
                let hij = frf.at(0)[i * 4 + j];
                assert!((hij - xi).norm() <= 1e-12, "H(0)[{i}][{j}]");
                assert!(hij.im.abs() <= 1e-15);
            }
        }
    }
}

/// Response rows (docs/conventions.md#frf) built from H by hand: suspension deflection `t_i·H_body
/// − H_wheel`, dynamic tyre force `kt(δ_ij − H_{z_i,j}) + jωct(δ_ij − H_{z_i,j})`, body-point
/// acceleration `−ω²(H_z + y H_φ − x H_θ)`. Tolerance 1e-12 relative.
#[test]
fn output_rows_match_hand_built_combinations() {
    let car = asymmetric_car();
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let grid = FrequencyGrid::new(0.1, 40.0, 60, Spacing::Log).unwrap();
    let frf = Frf::compute(&model, &grid).unwrap();
    let (x, y) = (0.9, -0.3);
    let point = outputs::body_point("seat", x, y);
    let accel = OutputRow {
        name: "seat_acc".into(),
        unit: Unit::MetrePerSecond2,
        kind: QuantityKind::Other,
        dq: vec![0.0; 7],
        dv: vec![0.0; 7],
        da: point.dq.clone(),
        du: vec![0.0; 4],
        du_dot: vec![0.0; 4],
    };
    let acc = frf.output(&accel).unwrap();
    for corner in Corner::ALL {
        let i = corner.index();
        let (cx, cy) = match corner {
            Corner::FrontRight => (car.a_m, -car.c_m),
            Corner::FrontLeft => (car.a_m, car.d_m),
            Corner::RearRight => (-car.b_m, -car.c_m),
            Corner::RearLeft => (-car.b_m, car.d_m),
        };
        let susp = frf
            .output(&outputs::suspension_deflection(&car, corner))
            .unwrap();
        let tyre = frf.output(&outputs::tyre_force(&car, corner)).unwrap();
        for (k, &f) in grid.freqs_hz().iter().enumerate() {
            let w = 2.0 * PI * f;
            let h = frf.at(k);
            for j in 0..4 {
                let hs = h[j] + cy * h[4 + j] - cx * h[8 + j] - h[(3 + i) * 4 + j];
                let delta = if i == j { 1.0 } else { 0.0 };
                let ht = (car.tyre_stiffness_n_per_m[i] + J * w * car.tyre_damping_n_s_per_m[i])
                    * (delta - h[(3 + i) * 4 + j]);
                let ha = -w * w * (h[j] + y * h[4 + j] - x * h[8 + j]);
                let tol = |v: C64| 1e-12 * v.norm().max(1e-300) + 1e-14;
                assert!((susp.at(k)[j] - hs).norm() <= tol(hs), "susp {i} {j} {f}");
                assert!(
                    (tyre.at(k)[j] - ht).norm() <= 1e-12 * car.tyre_stiffness_n_per_m[i],
                    "tyre {i} {j} {f}"
                );
                assert!((acc.at(k)[j] - ha).norm() <= tol(ha), "acc {j} {f}");
            }
        }
    }
}

/// Grids: endpoints exact (to rounding), strictly increasing, geometric (log) or arithmetic
/// (linear) steps to 1e-12 relative.
#[test]
fn grids_endpoints_and_spacing() {
    let log = FrequencyGrid::new(0.01, 200.0, 2048, Spacing::Log).unwrap();
    let f = log.freqs_hz();
    assert_eq!(f.len(), 2048);
    assert!((f[0] - 0.01).abs() <= 1e-15 && (f[2047] - 200.0).abs() <= 1e-11);
    let ratio = (200.0f64 / 0.01).powf(1.0 / 2047.0);
    for w in f.windows(2) {
        assert!(w[1] > w[0]);
        assert!((w[1] / w[0] - ratio).abs() <= 1e-12 * ratio);
    }
    let lin = FrequencyGrid::new(0.0, 50.0, 501, Spacing::Linear).unwrap();
    let f = lin.freqs_hz();
    assert_eq!((f[0], f[500]), (0.0, 50.0));
    for (k, &v) in f.iter().enumerate() {
        assert!((v - 0.1 * k as f64).abs() <= 1e-12 * 50.0);
    }
    assert!(f.windows(2).all(|w| w[1] > w[0]));
    let two = FrequencyGrid::new(1.0, 2.0, 2, Spacing::Log).unwrap();
    assert_eq!(two.freqs_hz().len(), 2);
    assert!((two.freqs_hz()[1] - 2.0).abs() < 1e-15);
}

#[test]
fn bad_grids_are_errors() {
    let key_starts = |p: &'static str| move |k: &str| k.starts_with(p);
    for (lo, hi, n, sp) in [
        (1.0, 1.0, 10, Spacing::Log),
        (2.0, 1.0, 10, Spacing::Linear),
        (-1.0, 1.0, 10, Spacing::Linear),
        (f64::NAN, 1.0, 10, Spacing::Log),
        (0.1, f64::INFINITY, 10, Spacing::Log),
        (0.0, 10.0, 10, Spacing::Log),
        (0.1, 10.0, 1, Spacing::Log),
        (0.1, 10.0, 0, Spacing::Linear),
    ] {
        let err = FrequencyGrid::new(lo, hi, n, sp).unwrap_err();
        assert_key(
            err,
            key_starts("grid"),
            &format!("grid {lo} {hi} {n} {sp:?}"),
        );
    }
    for values in [
        vec![],
        vec![1.0, 1.0],
        vec![2.0, 1.0],
        vec![-1.0, 1.0],
        vec![0.0, f64::NAN],
    ] {
        let err = FrequencyGrid::from_values(values.clone()).unwrap_err();
        assert_key(err, key_starts("grid"), &format!("grid {values:?}"));
    }
}

/// An undamped quarter car (a zero damper is valid input) evaluated exactly at its first
/// natural frequency (closed form from `det(K − ω²M) = 0`): `K − ω²M` is singular to rounding,
/// and the solver documents that case as an `Error::Singular` ("an undamped resonance exactly
/// on a grid frequency"). The pivot test in `DynamicStiffnessSolver::solve` only rejects a pivot
/// that is exactly 0, which rounding never produces, so the FRF comes back as ~1e14 m/m of
/// rounding noise instead.
#[test]
fn undamped_resonance_on_grid_is_reported_singular() {
    let (ms, mu, ks, kt) = (400.0f64, 45.0, 22_000.0, 190_000.0);
    let q = QuarterCar {
        sprung_mass_kg: ms,
        unsprung_mass_kg: mu,
        spring_n_per_m: ks,
        damper_n_s_per_m: 0.0,
        tyre_stiffness_n_per_m: kt,
        tyre_damping_n_s_per_m: 0.0,
    };
    let (a, b, c) = (ms * mu, -(ms * (ks + kt) + mu * ks), ks * kt);
    let w2 = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    let grid = FrequencyGrid::from_values(vec![w2.sqrt() / (2.0 * PI)]).unwrap();
    match Frf::compute(&q.linear_model().unwrap(), &grid) {
        Err(ridespec::Error::Singular { .. }) => {}
        Ok(frf) => panic!(
            "expected Error::Singular, got |H| = {:.3e}",
            frf.at(0)[0].norm()
        ),
        Err(e) => panic!("expected Error::Singular, got {e}"),
    }
}
