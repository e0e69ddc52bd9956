//! Modal analysis (docs/conventions.md#modes, paper Eq. 14): the characteristic polynomial against
//! the printed coefficients and against a determinant computed here, eigenpair residuals, mode
//! counting, the paper's frequency ranges and a closed-form undamped quarter car.

use crate::{arb_car, asymmetric_car, complex_det, rows};
use proptest::prelude::*;
use ridespec::modal::{modal_analysis, polyval};
use ridespec::model::{Formulation, FullCar, LinearModel, QuarterCar};
use ridespec::C64;

/// Paper Eq. 14, printed to 4 significant figures, highest power (s¹⁴) first.
const EQ14: [f64; 15] = [
    1.0, 169.9, 2.924e4, 2.728e6, 2.408e8, 1.379e10, 7.357e11, 2.472e13, 7.692e14, 1.142e16,
    1.665e17, 1.294e18, 1.061e19, 3.818e19, 1.765e20,
];

/// `s²M + sC + K` as dense complex rows.
fn dynamic_matrix(model: &LinearModel, s: C64) -> Vec<Vec<C64>> {
    let (m, c, k) = (
        rows(&model.mass),
        rows(&model.damping),
        rows(&model.stiffness),
    );
    let n = m.len();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| s * s * m[i][j] + s * c[i][j] + k[i][j])
                .collect()
        })
        .collect()
}

/// Case 1 (battery at the CG) against Eq. 14. The printed values carry 4 significant figures,
/// i.e. up to 5e-4 relative rounding (169.9 → 2.9e-4; 1.061e19 → 4.7e-4), so the tolerance is
/// 1e-3. Measured worst relative difference: 3.58e-4, at s⁰ (library 1.76437e20, printed
/// 1.765e20). Eleven coefficients round exactly to the printed digits; four (s¹³ = 169.8498,
/// s¹⁰ = 2.40748e8, s¹ = 3.81724e19, s⁰ = 1.76437e20) sit one unit of the last printed digit
/// below the print, all on the same side — consistent with the paper's inputs differing from
/// Table 2 in a later digit (s¹³ = tr(M⁻¹C) is 169.8498 from Table 2 exactly). Besides the
/// 1e-3 tolerance, every coefficient is pinned within one unit of its 4th significant figure,
/// and the worst relative difference below 4e-4.
#[test]
fn case1_charpoly_matches_paper_eq14() {
    let model = FullCar::paper_ev()
        .linear_model(Formulation::Consistent)
        .unwrap();
    let modal = modal_analysis(&model).unwrap();
    assert_eq!(modal.charpoly.len(), 15);
    let mut worst = (0.0f64, 0usize);
    for (i, (&got, &printed)) in modal.charpoly.iter().zip(&EQ14).enumerate() {
        let rel = (got - printed).abs() / printed;
        eprintln!(
            "s^{:2}: library {got:.6e}, printed {printed:.4e}, rel {rel:.2e}",
            14 - i
        );
        assert!(rel < 1e-3, "s^{}: {got} vs printed {printed}", 14 - i);
        // Within one unit of the 4th significant figure of the print (the leading 1 is exact).
        let unit = 10f64.powf(printed.log10().floor() - 3.0);
        assert!(
            (got - printed).abs() <= unit * (1.0 + 1e-9),
            "s^{}: {got} more than one printed unit from {printed}",
            14 - i
        );
        if rel > worst.0 {
            worst = (rel, 14 - i);
        }
    }
    eprintln!("worst relative difference {:.3e} at s^{}", worst.0, worst.1);
    assert!(worst.0 < 4e-4, "worst {worst:?}");
}

/// `polyval(charpoly, s) = det(s²M + sC + K)/det(M)`, with both determinants computed by the
/// Gaussian elimination in this test binary. Points away from the roots so the value is not
/// a cancellation residue; tolerance 1e-9 relative (the roots-to-coefficients product and the
/// eliminations each lose a few digits at most).
fn check_charpoly(model: &LinearModel) {
    let modal = modal_analysis(model).unwrap();
    let det_m = complex_det(
        rows(&model.mass)
            .into_iter()
            .map(|r| r.into_iter().map(|v| C64::new(v, 0.0)).collect())
            .collect(),
    );
    for s in [
        C64::new(3.0, 5.0),
        C64::new(0.0, 20.0),
        C64::new(-10.0, 40.0),
        C64::new(100.0, 0.0),
        C64::new(1.0, 150.0),
    ] {
        let direct = complex_det(dynamic_matrix(model, s)) / det_m;
        let p = polyval(&modal.charpoly, s);
        let rel = (p - direct).norm() / direct.norm();
        assert!(
            rel < 1e-9,
            "s = {s}: polyval {p}, det ratio {direct}, rel {rel}"
        );
    }
}

#[test]
fn charpoly_equals_determinant_ratio() {
    check_charpoly(
        &FullCar::paper_ev()
            .linear_model(Formulation::Consistent)
            .unwrap(),
    );
    for formulation in [Formulation::Consistent, Formulation::PaperAsPrinted] {
        check_charpoly(&asymmetric_car().linear_model(formulation).unwrap());
    }
}

/// `(λ²M + λC + K)v = 0` for every mode; residual relative to
/// `(|λ|²‖M‖ + |λ|‖C‖ + ‖K‖)·‖v‖` below 1e-10 (a backward-stable eigensolver gives ~1e-14).
fn check_eigenpairs(model: &LinearModel) {
    let modal = modal_analysis(model).unwrap();
    let norm = |m: &ridespec::Matrix| m.max_abs() * m.rows() as f64;
    for mode in &modal.modes {
        let l = mode.eigenvalue;
        let d = dynamic_matrix(model, l);
        let v = &mode.shape;
        let vnorm = v.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
        let res = d
            .iter()
            .map(|row| {
                row.iter()
                    .zip(v)
                    .map(|(a, x)| a * x)
                    .sum::<C64>()
                    .norm_sqr()
            })
            .sum::<f64>()
            .sqrt();
        let scale = (l.norm_sqr() * norm(&model.mass)
            + l.norm() * norm(&model.damping)
            + norm(&model.stiffness))
            * vnorm;
        assert!(res <= 1e-10 * scale, "λ = {l}: residual {res} vs {scale}");
        // The reported quantities are the stated functions of λ.
        assert!((mode.omega_rad_s - l.norm()).abs() <= 1e-12 * l.norm());
        assert!((mode.freq_hz - l.norm() / (2.0 * std::f64::consts::PI)).abs() <= 1e-12 * l.norm());
        assert!((mode.damping_ratio - -l.re / l.norm()).abs() <= 1e-12);
        // Normalised so the largest component is exactly 1.
        let vmax = v.iter().map(|x| x.norm()).fold(0.0, f64::max);
        assert!((vmax - 1.0).abs() < 1e-12);
        assert!(v.iter().any(|x| (x - C64::new(1.0, 0.0)).norm() < 1e-12));
    }
}

#[test]
fn eigenpairs_have_small_residuals() {
    for formulation in [Formulation::Consistent, Formulation::PaperAsPrinted] {
        check_eigenpairs(&FullCar::paper_ev().linear_model(formulation).unwrap());
        check_eigenpairs(&asymmetric_car().linear_model(formulation).unwrap());
    }
}

/// Paper §4: body (heave, roll, pitch) modes 6–11 rad/s, wheel hop 65–68 rad/s. The paper
/// reads these off PSD peaks ("around 6 rad/s – 11 rad/s"), so the body band is widened to
/// 11.5 rad/s. Conjugate pairs are counted once: 14 eigenvalues, 7 modes, all underdamped.
#[test]
fn case1_modes_in_paper_ranges() {
    let model = FullCar::paper_ev()
        .linear_model(Formulation::Consistent)
        .unwrap();
    let modal = modal_analysis(&model).unwrap();
    assert_eq!(modal.eigenvalues.len(), 14);
    assert_eq!(modal.modes.len(), 7);
    for l in &modal.eigenvalues {
        let has_conj = modal
            .eigenvalues
            .iter()
            .any(|m| (m - l.conj()).norm() <= 1e-9 * l.norm());
        assert!(has_conj, "{l} has no conjugate");
        assert!(l.re < 0.0, "{l} is not damped");
    }
    for (i, mode) in modal.modes.iter().enumerate() {
        eprintln!(
            "mode {i}: {:.3} rad/s, ζ = {:.3}, dominant dof {}",
            mode.omega_rad_s, mode.damping_ratio, mode.dominant_dof
        );
        assert!(mode.eigenvalue.im > 0.0);
        if i < 3 {
            assert!((6.0..=11.5).contains(&mode.omega_rad_s), "body mode {i}");
            assert!(mode.dominant_dof < 3, "body mode {i} dominated by a wheel");
        } else {
            assert!((65.0..=68.0).contains(&mode.omega_rad_s), "wheel mode {i}");
            assert!(
                mode.dominant_dof >= 3,
                "wheel mode {i} dominated by the body"
            );
        }
    }
    // Heave, roll and pitch each dominate one body mode.
    let mut body: Vec<usize> = modal.modes[..3].iter().map(|m| m.dominant_dof).collect();
    body.sort_unstable();
    assert_eq!(body, vec![0, 1, 2]);
}

/// Undamped quarter car: ω² are the roots of
/// `ms·mu·ω⁴ − (ms(ks + kt) + mu·ks)·ω² + ks·kt = 0` (det(K − ω²M) = 0 written out).
/// Tolerance 1e-9 relative.
#[test]
fn undamped_quarter_car_closed_form_frequencies() {
    let (ms, mu, ks, kt) = (400.0, 45.0, 22_000.0, 190_000.0);
    let qc = QuarterCar {
        sprung_mass_kg: ms,
        unsprung_mass_kg: mu,
        spring_n_per_m: ks,
        damper_n_s_per_m: 0.0,
        tyre_stiffness_n_per_m: kt,
        tyre_damping_n_s_per_m: 0.0,
    };
    let modal = modal_analysis(&qc.linear_model().unwrap()).unwrap();
    let (a, b, c) = (ms * mu, -(ms * (ks + kt) + mu * ks), ks * kt);
    let disc = (b * b - 4.0 * a * c).sqrt();
    let w2 = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)];
    assert_eq!(modal.modes.len(), 2);
    for (mode, w2) in modal.modes.iter().zip(w2) {
        assert!(
            (mode.omega_rad_s - w2.sqrt()).abs() <= 1e-9 * w2.sqrt(),
            "{} vs {}",
            mode.omega_rad_s,
            w2.sqrt()
        );
        assert!(mode.damping_ratio.abs() < 1e-9);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Random vehicles: the characteristic polynomial and the eigenpairs hold too.
    #[test]
    fn random_vehicles_charpoly_and_eigenpairs(car in arb_car()) {
        let model = car.linear_model(Formulation::Consistent).unwrap();
        check_charpoly(&model);
        check_eigenpairs(&model);
        let modal = modal_analysis(&model).unwrap();
        let n_real = modal.modes.iter().filter(|m| m.eigenvalue.im == 0.0).count();
        // 14 eigenvalues: every complex pair gives one mode, every real eigenvalue one.
        prop_assert_eq!(2 * (modal.modes.len() - n_real) + n_real, 14);
    }
}
