//! Independent verification of the ridespec library (docs/conventions.md#verification).
//!
//! Every test compares the library against something that does not come from the code under
//! test: a closed form written out by hand here, a published value (the paper, Abramowitz &
//! Stegun), a physical balance, or a brute-force numerical method implemented in this file.
//! Tolerances are stated next to each check with the reason for them.
//!
//! One integration-test binary, one module per area. The small numerical tools the modules
//! share (complex determinant, Cholesky, Simpson's rule, a random-vehicle strategy) live here
//! and are deliberately written without any help from the library.

// Index loops read like the equations they check.
#![allow(clippy::needless_range_loop)]

mod closed_sets;
mod coherence;
mod description;
mod drive;
mod family;
mod family_study;
mod fatigue;
mod frf;
mod full_car_family;
mod general_family;
mod modal;
mod model_props;
mod multisine;
mod profile_study;
mod quantities;
mod road;
mod spectral;
mod statics;
mod study;
mod time_domain;

use proptest::prelude::*;
use ridespec::model::{Battery, FullCar};
use ridespec::C64;

/// Determinant of a complex square matrix by Gaussian elimination with partial pivoting.
pub fn complex_det(mut a: Vec<Vec<C64>>) -> C64 {
    let n = a.len();
    let mut det = C64::new(1.0, 0.0);
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&i, &j| a[i][col].norm().total_cmp(&a[j][col].norm()))
            .unwrap();
        if a[piv][col].norm() == 0.0 {
            return C64::new(0.0, 0.0);
        }
        if piv != col {
            a.swap(piv, col);
            det = -det;
        }
        let p = a[col][col];
        det *= p;
        let (top, bottom) = a.split_at_mut(col + 1);
        let pivot_row = &top[col];
        for row in bottom.iter_mut() {
            let factor = row[col] / p;
            for (x, &v) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= factor * v;
            }
        }
    }
    det
}

/// Solves a complex linear system `A x = b` by Gaussian elimination with partial pivoting.
pub fn complex_solve(mut a: Vec<Vec<C64>>, mut b: Vec<C64>) -> Vec<C64> {
    let n = a.len();
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&i, &j| a[i][col].norm().total_cmp(&a[j][col].norm()))
            .unwrap();
        a.swap(piv, col);
        b.swap(piv, col);
        let p = a[col][col];
        let (top, bottom) = a.split_at_mut(col + 1);
        let pivot_row = &top[col];
        let b_pivot = b[col];
        for (row, br) in bottom.iter_mut().zip(&mut b[col + 1..]) {
            let factor = row[col] / p;
            for (x, &v) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= factor * v;
            }
            *br -= factor * b_pivot;
        }
    }
    let mut x = vec![C64::new(0.0, 0.0); n];
    for r in (0..n).rev() {
        let mut s = b[r];
        for c in r + 1..n {
            s -= a[r][c] * x[c];
        }
        x[r] = s / a[r][r];
    }
    x
}

/// Whether a real symmetric matrix (given as rows) has a Cholesky factor with strictly
/// positive pivots, i.e. is positive definite.
pub fn cholesky_ok(a: &[Vec<f64>]) -> bool {
    let n = a.len();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s = a[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                // Also rejects NaN pivots.
                if s.is_nan() || s <= 0.0 {
                    return false;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    true
}

/// Composite Simpson's rule on `[a, b]` with `n` (rounded up to even) intervals.
pub fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let n = n + n % 2;
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for k in 1..n {
        let x = a + h * k as f64;
        s += if k % 2 == 1 { 4.0 * f(x) } else { 2.0 * f(x) };
    }
    s * h / 3.0
}

/// `∫_a^b f(x) dx` by Simpson's rule in `u = ln x` (for power-law integrands over decades).
pub fn simpson_log(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    simpson(|u| f(u.exp()) * u.exp(), a.ln(), b.ln(), n)
}

/// Asserts that `err` is an invalid-parameter error whose key satisfies `pred`, and prints
/// the key on failure.
pub fn assert_key(err: ridespec::Error, pred: impl Fn(&str) -> bool, what: &str) {
    match err.key() {
        Some(k) if pred(k) => {}
        other => panic!("{what}: unexpected error key {other:?} ({err})"),
    }
}

/// A random but physically valid full car: every mass, inertia, stiffness and damper positive
/// in a plausible range, all per-corner values drawn independently (asymmetric vehicles), a
/// random geometry and a random battery (mass, e, f).
pub fn arb_car() -> impl Strategy<Value = FullCar> {
    use prop::array::uniform4;
    (
        (800.0..2500.0f64, 300.0..1500.0f64, 900.0..3500.0f64),
        (0.8..2.0f64, 0.8..2.0f64, 0.5..1.0f64, 0.5..1.0f64),
        uniform4(10_000.0..60_000.0f64),
        uniform4(500.0..5_000.0f64),
        uniform4(100_000.0..300_000.0f64),
        uniform4(0.0..300.0f64),
        uniform4(25.0..70.0f64),
        (0.0..600.0f64, -1.0..1.0f64, -0.6..0.6f64),
    )
        .prop_map(
            |((mc, ixx, iyy), (a, b, c, d), ks, cs, kt, ct, mw, (mb, e, f))| FullCar {
                body_mass_kg: mc,
                roll_inertia_kg_m2: ixx,
                pitch_inertia_kg_m2: iyy,
                a_m: a,
                b_m: b,
                c_m: c,
                d_m: d,
                cg_height_m: 0.5,
                spring_n_per_m: ks,
                damper_n_s_per_m: cs,
                tyre_stiffness_n_per_m: kt,
                tyre_damping_n_s_per_m: ct,
                wheel_mass_kg: mw,
                battery: Battery {
                    mass_kg: mb,
                    e_m: e,
                    f_m: f,
                },
                payloads: Vec::new(),
                battery_mounts: None,
                seat: None,
            },
        )
}

/// A fixed, deliberately asymmetric car with an eccentric battery, for deterministic tests.
pub fn asymmetric_car() -> FullCar {
    FullCar {
        body_mass_kg: 1320.0,
        roll_inertia_kg_m2: 610.0,
        pitch_inertia_kg_m2: 2050.0,
        a_m: 1.25,
        b_m: 1.6,
        c_m: 0.74,
        d_m: 0.86,
        cg_height_m: 0.55,
        spring_n_per_m: [27_000.0, 23_500.0, 21_000.0, 25_500.0],
        damper_n_s_per_m: [1_900.0, 1_650.0, 1_450.0, 1_700.0],
        tyre_stiffness_n_per_m: [175_000.0, 190_000.0, 182_000.0, 168_000.0],
        tyre_damping_n_s_per_m: [40.0, 0.0, 65.0, 20.0],
        wheel_mass_kg: [42.0, 47.0, 39.0, 44.0],
        battery: Battery {
            mass_kg: 350.0,
            e_m: 0.27,
            f_m: -0.18,
        },
        payloads: Vec::new(),
        battery_mounts: None,
        seat: None,
    }
}

/// Dense rows of a library matrix, so the tests compute with plain `Vec`s.
pub fn rows(m: &ridespec::Matrix) -> Vec<Vec<f64>> {
    (0..m.rows()).map(|i| m.row(i).to_vec()).collect()
}

/// SplitMix64: a tiny deterministic generator for test vectors (no extra dependency).
pub struct SplitMix(pub u64);

impl SplitMix {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}
