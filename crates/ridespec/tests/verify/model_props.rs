//! Structural properties of the 7-DoF model (docs/conventions.md#model) against the paper's printed
//! closed forms (paper §2.1 matrices, written out by hand below) and against the kinetic energy of
//! the body plus a point-mass battery.

use crate::{arb_car, assert_key, cholesky_ok, rows, SplitMix};
use proptest::prelude::*;
use ridespec::conventions::GRAVITY;
use ridespec::model::{Formulation, FullCar};

/// Tolerance for entry-by-entry comparisons: 1e-12 of the largest entry. Both sides sum the
/// same handful of products in different orders, so only rounding separates them.
const REL: f64 = 1e-12;

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= REL * scale
}

fn symmetric(m: &[Vec<f64>]) -> bool {
    let scale = m.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
    (0..m.len()).all(|i| (0..m.len()).all(|j| close(m[i][j], m[j][i], scale)))
}

/// The paper's printed K (or C) with spring (damper) values `k` and tyre values `kt`:
/// K11 … K33 and the body–wheel couplings exactly as printed in §2.1.
fn printed_k(car: &FullCar, k: [f64; 4], kt: [f64; 4]) -> [[f64; 7]; 7] {
    let (a, b, c, d) = (car.a_m, car.b_m, car.c_m, car.d_m);
    let [k1, k2, k3, k4] = k;
    let k11 = k1 + k2 + k3 + k4;
    let k12 = -(c * (k1 + k3) - d * (k2 + k4));
    let k13 = -(a * (k1 + k2) - b * (k3 + k4));
    let k22 = c * c * (k1 + k3) + d * d * (k2 + k4);
    let k23 = -(-c * (a * k1 - b * k3) + d * (a * k2 - b * k4));
    let k33 = a * a * (k1 + k2) + b * b * (k3 + k4);
    [
        [k11, k12, k13, -k1, -k2, -k3, -k4],
        [k12, k22, k23, c * k1, -d * k2, c * k3, -d * k4],
        [k13, k23, k33, a * k1, a * k2, -b * k3, -b * k4],
        [-k1, c * k1, a * k1, k1 + kt[0], 0.0, 0.0, 0.0],
        [-k2, -d * k2, a * k2, 0.0, k2 + kt[1], 0.0, 0.0],
        [-k3, c * k3, -b * k3, 0.0, 0.0, k3 + kt[2], 0.0],
        [-k4, -d * k4, -b * k4, 0.0, 0.0, 0.0, k4 + kt[3]],
    ]
}

/// The consistent mass matrix from the kinetic energy
/// `T = ½Mc ż² + ½Ixx φ̇² + ½Iyy θ̇² + ½Mb (ż + f φ̇ − e θ̇)² + Σ ½ m_wi ż_i²`:
/// body block `diag(Mc, Ixx, Iyy) + Mb r rᵀ` with `r = [1, f, −e]`.
fn energy_mass(car: &FullCar) -> [[f64; 7]; 7] {
    let mb = car.battery.mass_kg;
    let r = [1.0, car.battery.f_m, -car.battery.e_m];
    let diag = [
        car.body_mass_kg,
        car.roll_inertia_kg_m2,
        car.pitch_inertia_kg_m2,
    ];
    let mut m = [[0.0; 7]; 7];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = mb * r[i] * r[j] + if i == j { diag[i] } else { 0.0 };
        }
    }
    for i in 0..4 {
        m[3 + i][3 + i] = car.wheel_mass_kg[i];
    }
    m
}

/// The paper's printed M (Eq. 8): no heave–roll, heave–pitch coupling.
fn printed_mass(car: &FullCar) -> [[f64; 7]; 7] {
    let (mb, e, f) = (car.battery.mass_kg, car.battery.e_m, car.battery.f_m);
    let mut m = [[0.0; 7]; 7];
    m[0][0] = car.body_mass_kg + mb;
    m[1][1] = car.roll_inertia_kg_m2 + mb * f * f;
    m[2][2] = car.pitch_inertia_kg_m2 + mb * e * e;
    m[1][2] = -mb * e * f;
    m[2][1] = -mb * e * f;
    for i in 0..4 {
        m[3 + i][3 + i] = car.wheel_mass_kg[i];
    }
    m
}

fn assert_matches(got: &[Vec<f64>], want: &[[f64; 7]; 7], what: &str) {
    let scale = want.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
    for i in 0..7 {
        for j in 0..7 {
            assert!(
                close(got[i][j], want[i][j], scale),
                "{what}[{i}][{j}]: library {} vs closed form {}",
                got[i][j],
                want[i][j]
            );
        }
    }
}

/// `xᵀ A x > 0` for random x (and for each unit vector): an eigenvalue-free definiteness test.
fn quadratic_form_positive(a: &[Vec<f64>], seed: u64) -> bool {
    let mut rng = SplitMix(seed);
    let n = a.len();
    let mut vectors: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect())
        .collect();
    for _ in 0..64 {
        vectors.push((0..n).map(|_| rng.uniform(-1.0, 1.0)).collect());
    }
    vectors.iter().all(|x| {
        let q: f64 = (0..n)
            .map(|i| (0..n).map(|j| x[i] * a[i][j] * x[j]).sum::<f64>())
            .sum();
        q > 0.0
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// M, C, K symmetric; M and K positive definite (library check, own Cholesky, xᵀAx > 0);
    /// C positive semidefinite (it is a sum of dampers, rank ≤ 4 without tyre damping).
    #[test]
    fn matrices_symmetric_and_definite(car in arb_car(), seed in any::<u64>()) {
        for formulation in [Formulation::Consistent, Formulation::PaperAsPrinted] {
            let model = car.linear_model(formulation).unwrap();
            let (m, c, k) = (rows(&model.mass), rows(&model.damping), rows(&model.stiffness));
            prop_assert!(symmetric(&m) && symmetric(&c) && symmetric(&k));
            prop_assert!(model.mass.is_positive_definite());
            prop_assert!(model.stiffness.is_positive_definite());
            prop_assert!(cholesky_ok(&m) && cholesky_ok(&k));
            prop_assert!(quadratic_form_positive(&m, seed));
            prop_assert!(quadratic_form_positive(&k, seed ^ 1));
            // C + εI is positive definite for a tiny ε relative to its scale.
            let scale = c.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
            let mut c_eps = c.clone();
            for (i, row) in c_eps.iter_mut().enumerate() {
                row[i] += 1e-9 * scale;
            }
            prop_assert!(cholesky_ok(&c_eps));
        }
    }

    /// K and C entry by entry against the paper's printed closed forms; F = [0; diag(kt)]
    /// (plus diag(ct) on the input damping); M against the kinetic energy (consistent) and the
    /// printed Eq. 8 (paper-as-printed); W against the gravity of each mass, with the printed
    /// sign of the pitch entry for paper-as-printed.
    #[test]
    fn matrices_match_closed_forms(car in arb_car()) {
        for formulation in [Formulation::Consistent, Formulation::PaperAsPrinted] {
            let model = car.linear_model(formulation).unwrap();
            assert_matches(
                &rows(&model.stiffness),
                &printed_k(&car, car.spring_n_per_m, car.tyre_stiffness_n_per_m),
                "K",
            );
            assert_matches(
                &rows(&model.damping),
                &printed_k(&car, car.damper_n_s_per_m, car.tyre_damping_n_s_per_m),
                "C",
            );
            let want_m = match formulation {
                Formulation::Consistent => energy_mass(&car),
                Formulation::PaperAsPrinted => printed_mass(&car),
            };
            assert_matches(&rows(&model.mass), &want_m, "M");
            for i in 0..7 {
                for j in 0..4 {
                    let want_k = if i == 3 + j { car.tyre_stiffness_n_per_m[j] } else { 0.0 };
                    let want_c = if i == 3 + j { car.tyre_damping_n_s_per_m[j] } else { 0.0 };
                    prop_assert_eq!(model.input_stiffness[(i, j)], want_k);
                    prop_assert_eq!(model.input_damping[(i, j)], want_c);
                }
            }
            let (mb, e, f, g) = (car.battery.mass_kg, car.battery.e_m, car.battery.f_m, GRAVITY);
            let pitch = match formulation {
                Formulation::Consistent => mb * g * e,
                Formulation::PaperAsPrinted => -mb * g * e,
            };
            let mut want_w = vec![-(car.body_mass_kg + mb) * g, -mb * g * f, pitch];
            want_w.extend(car.wheel_mass_kg.iter().map(|m| -m * g));
            for (w, want) in model.gravity_load.iter().zip(&want_w) {
                prop_assert!((w - want).abs() <= 1e-12 * want.abs().max(1.0));
            }
        }
    }
}

/// The printed M lacks exactly the heave–roll and heave–pitch couplings Mb·f and −Mb·e, and
/// the printed W has the opposite pitch sign (docs/conventions.md#inconsistencies, items 1, 2).
#[test]
fn paper_as_printed_differs_only_where_spec_says() {
    let car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
    let mb = car.battery.mass_kg;
    let cons = car.linear_model(Formulation::Consistent).unwrap();
    let prin = car.linear_model(Formulation::PaperAsPrinted).unwrap();
    assert_eq!(prin.mass[(0, 1)], 0.0);
    assert_eq!(prin.mass[(0, 2)], 0.0);
    assert_eq!(prin.mass[(1, 0)], 0.0);
    assert_eq!(prin.mass[(2, 0)], 0.0);
    assert!((cons.mass[(0, 1)] - mb * -0.2).abs() < 1e-12);
    assert!((cons.mass[(0, 2)] - -mb * 0.3).abs() < 1e-12);
    for i in 0..7 {
        for j in 0..7 {
            let coupling = (i == 0 && (j == 1 || j == 2)) || (j == 0 && (i == 1 || i == 2));
            if !coupling {
                assert_eq!(cons.mass[(i, j)], prin.mass[(i, j)], "M[{i}][{j}]");
            }
            assert_eq!(cons.stiffness[(i, j)], prin.stiffness[(i, j)]);
            assert_eq!(cons.damping[(i, j)], prin.damping[(i, j)]);
        }
    }
    assert!((prin.gravity_load[2] - -mb * GRAVITY * 0.3).abs() < 1e-9);
    assert!((cons.gravity_load[2] - mb * GRAVITY * 0.3).abs() < 1e-9);
    assert_eq!(prin.gravity_load[2], -cons.gravity_load[2]);
}

/// Invalid parameters are errors naming the key as written in a vehicle file.
#[test]
fn invalid_parameters_name_their_key() {
    type Edit = fn(&mut FullCar);
    let cases: [(Edit, &str); 12] = [
        (|c| c.body_mass_kg = 0.0, "body_mass_kg"),
        (|c| c.body_mass_kg = -1500.0, "body_mass_kg"),
        (|c| c.roll_inertia_kg_m2 = f64::NAN, "roll_inertia_kg_m2"),
        (|c| c.pitch_inertia_kg_m2 = 0.0, "pitch_inertia_kg_m2"),
        (|c| c.a_m = -1.4, "a_m"),
        (|c| c.d_m = 0.0, "d_m"),
        (|c| c.spring_n_per_m[2] = f64::NAN, "spring_n_per_m[2]"),
        (|c| c.damper_n_s_per_m[1] = -10.0, "damper_n_s_per_m[1]"),
        (
            |c| c.tyre_stiffness_n_per_m[3] = 0.0,
            "tyre_stiffness_n_per_m[3]",
        ),
        (|c| c.wheel_mass_kg[0] = 0.0, "wheel_mass_kg[0]"),
        (|c| c.battery.mass_kg = -300.0, "battery.mass_kg"),
        (|c| c.battery.e_m = f64::INFINITY, "battery.e_m"),
    ];
    for (edit, key) in cases {
        let mut car = FullCar::paper_ev();
        edit(&mut car);
        assert_key(car.validate().unwrap_err(), |k| k == key, key);
        assert_key(
            car.linear_model(Formulation::Consistent).unwrap_err(),
            |k| k == key,
            key,
        );
    }
    // A zero damper and a zero battery mass are valid (non-negative quantities).
    let mut car = FullCar::paper_ev();
    car.damper_n_s_per_m = [0.0; 4];
    car.battery.mass_kg = 0.0;
    car.validate().unwrap();
}
