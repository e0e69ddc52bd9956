//! Modal analysis (docs/conventions.md#modes): eigenvalues of the first-order system, natural
//! frequencies, damping ratios, mode shapes and the characteristic polynomial (paper Eq. 14).
//!
//! State form `ẋ = A x`, `x = [q, q̇]`, `A = [[0, I], [−M⁻¹K, −M⁻¹C]]`. For an eigenvalue λ:
//! natural frequency `|λ|/2π` Hz, damped frequency `Im λ/2π` Hz, damping ratio `−Re λ/|λ|`.

use crate::error::Result;
use crate::linalg::{self, Matrix, C64};
use crate::model::LinearModel;
use std::f64::consts::PI;

/// One mode: a complex-conjugate pair of eigenvalues (represented by the one with Im λ > 0),
/// or one real eigenvalue of an overdamped motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// The eigenvalue λ (Im λ ≥ 0), 1/s.
    pub eigenvalue: C64,
    /// Undamped natural frequency `|λ|/2π`, Hz.
    pub freq_hz: f64,
    /// Undamped natural angular frequency `|λ|`, rad/s.
    pub omega_rad_s: f64,
    /// Damped natural frequency `Im λ/2π`, Hz (0 for an overdamped mode).
    pub damped_freq_hz: f64,
    /// Damping ratio `−Re λ/|λ|`.
    pub damping_ratio: f64,
    /// Displacement part of the eigenvector, scaled so its largest component is exactly 1.
    pub shape: Vec<C64>,
    /// Index of the DoF holding the largest share of the mode's kinetic energy
    /// `|v_i|²·M_ii`. This measure is unit-consistent, unlike comparing metres with radians.
    pub dominant_dof: usize,
    /// The kinetic-energy share of the dominant DoF, 0…1.
    pub dominant_share: f64,
    /// What the mode looks like ([`shape_name`]): the dominant DoF's name for a body mode
    /// (`heave`, `roll`, `pitch`), and for a mode dominated by a wheel of an axle pair its
    /// shape: `front hop`, `front tramp`, `rear hop`, `rear tramp`.
    pub shape_name: String,
}

/// The name of a mode by its shape. When the dominant DoF is a wheel of an axle pair
/// (`wheel_fr`/`wheel_fl` at the front, `wheel_rr`/`wheel_rl` at the rear) the mode is
/// `hop` when the two wheels of that axle move in phase (`Re(v_r·conj(v_l)) ≥ 0`: both up
/// together, which the body feels as heave and pitch) and `tramp` when they move in
/// antiphase (one up, one down: the body feels roll). Any other mode takes the name of its
/// dominant DoF.
pub fn shape_name(dofs: &[crate::model::Dof], shape: &[C64], dominant_dof: usize) -> String {
    let name = dofs.get(dominant_dof).map_or("", |d| d.name.as_str());
    let pair = match name {
        "wheel_fr" | "wheel_fl" => Some(("front", "wheel_fr", "wheel_fl")),
        "wheel_rr" | "wheel_rl" => Some(("rear", "wheel_rr", "wheel_rl")),
        _ => None,
    };
    let at = |n: &str| {
        dofs.iter()
            .position(|d| d.name == n)
            .and_then(|i| shape.get(i))
    };
    match pair.and_then(|(axle, r, l)| Some((axle, at(r)?, at(l)?))) {
        Some((axle, r, l)) => {
            let kind = if (r * l.conj()).re >= 0.0 {
                "hop"
            } else {
                "tramp"
            };
            format!("{axle} {kind}")
        }
        None => name.to_string(),
    }
}

/// The result of [`modal_analysis`].
#[derive(Debug, Clone, PartialEq)]
pub struct ModalAnalysis {
    /// Modes sorted by natural frequency.
    pub modes: Vec<Mode>,
    /// All 2n eigenvalues of A.
    pub eigenvalues: Vec<C64>,
    /// Coefficients of the monic characteristic polynomial `det(s²M + sC + K)/det(M)`, highest
    /// power first: `charpoly[0] = 1` belongs to `s^{2n}`, `charpoly[2n]` to `s⁰`.
    pub charpoly: Vec<f64>,
}

/// The state matrix `A = [[0, I], [−M⁻¹K, −M⁻¹C]]`, the same matrix the simulator steps
/// ([`crate::sim::StateSpace`]).
///
/// # Errors
/// [`crate::Error::Singular`] when `M` is singular.
pub fn state_matrix(model: &LinearModel) -> Result<Matrix> {
    let minv = model
        .mass
        .inverse("the mass matrix M", "check masses and inertias")?;
    Ok(crate::sim::state_matrix_from_inverse(model, &minv))
}

/// Eigen-analysis of the model.
///
/// # Errors
/// When `M` is singular or the eigenvalue decomposition does not converge.
pub fn modal_analysis(model: &LinearModel) -> Result<ModalAnalysis> {
    let n = model.n_dofs();
    let a = state_matrix(model)?;
    let (values, vectors) = linalg::eigen(&a)?;
    // Tolerance for telling a real eigenvalue from one half of a complex pair.
    let scale = values.iter().fold(0.0_f64, |m, l| m.max(l.norm()));
    let tol = 1e-9 * scale.max(1.0);
    let mut modes = Vec::new();
    for (lambda, v) in values.iter().zip(&vectors) {
        if lambda.im < -tol {
            continue;
        }
        let lambda = if lambda.im.abs() <= tol {
            C64::new(lambda.re, 0.0)
        } else {
            *lambda
        };
        let mut shape: Vec<C64> = v[..n].to_vec();
        let imax = (0..n)
            .max_by(|&i, &j| shape[i].norm().total_cmp(&shape[j].norm()))
            .unwrap_or(0);
        let pivot = shape[imax];
        if pivot.norm() > 0.0 {
            for s in &mut shape {
                *s /= pivot;
            }
        }
        let energy: Vec<f64> = (0..n)
            .map(|i| shape[i].norm_sqr() * model.mass[(i, i)])
            .collect();
        let total: f64 = energy.iter().sum();
        let dominant = (0..n)
            .max_by(|&i, &j| energy[i].total_cmp(&energy[j]))
            .unwrap_or(0);
        let omega = lambda.norm();
        let shape_name = shape_name(&model.dofs, &shape, dominant);
        modes.push(Mode {
            eigenvalue: lambda,
            freq_hz: omega / (2.0 * PI),
            omega_rad_s: omega,
            damped_freq_hz: lambda.im / (2.0 * PI),
            damping_ratio: if omega > 0.0 { -lambda.re / omega } else { 0.0 },
            shape,
            dominant_dof: dominant,
            dominant_share: if total > 0.0 {
                energy[dominant] / total
            } else {
                0.0
            },
            shape_name,
        });
    }
    modes.sort_by(|x, y| x.freq_hz.total_cmp(&y.freq_hz));
    let charpoly = monic_polynomial_from_roots(&values);
    Ok(ModalAnalysis {
        modes,
        eigenvalues: values,
        charpoly,
    })
}

/// Coefficients of `Π (s − λ_k)`, highest power first. The roots of a real matrix come in
/// conjugate pairs, so the imaginary parts cancel up to rounding and are dropped.
fn monic_polynomial_from_roots(roots: &[C64]) -> Vec<f64> {
    let mut c = vec![C64::new(1.0, 0.0)];
    for &r in roots {
        let mut next = vec![C64::new(0.0, 0.0); c.len() + 1];
        for (k, &ck) in c.iter().enumerate() {
            next[k] += ck;
            next[k + 1] -= ck * r;
        }
        c = next;
    }
    c.iter().map(|z| z.re).collect()
}

/// Evaluates a polynomial (highest power first) at complex `s` by Horner's rule.
pub fn polyval(coefficients: &[f64], s: C64) -> C64 {
    coefficients
        .iter()
        .fold(C64::new(0.0, 0.0), |acc, &c| acc * s + c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Formulation, FullCar};

    /// The paper car with the battery at its CG is symmetric left to right: a mode whose front
    /// (or rear) wheels move in phase cannot roll the body, one whose wheels move in antiphase
    /// cannot heave it. The four wheel modes are the four shapes, once each, and each is
    /// carried by the wheels of the axle its name says.
    #[test]
    fn wheel_modes_of_the_paper_car_are_named_by_shape() {
        let model = FullCar::paper_ev()
            .with_battery_at(0.0, 0.0)
            .linear_model(Formulation::Consistent)
            .unwrap();
        let modal = modal_analysis(&model).unwrap();
        let mut names: Vec<&str> = modal.modes[3..]
            .iter()
            .map(|m| m.shape_name.as_str())
            .collect();
        names.sort_unstable();
        assert_eq!(
            names,
            ["front hop", "front tramp", "rear hop", "rear tramp"],
            "{:?}",
            modal.modes
        );
        let body: Vec<&str> = modal.modes[..3]
            .iter()
            .map(|m| m.shape_name.as_str())
            .collect();
        let mut body_sorted = body.clone();
        body_sorted.sort_unstable();
        assert_eq!(body_sorted, ["heave", "pitch", "roll"]);
        for m in &modal.modes[3..] {
            let v = &m.shape;
            let (front, rear) = (
                v[3].norm_sqr() + v[4].norm_sqr(),
                v[5].norm_sqr() + v[6].norm_sqr(),
            );
            let (own, other) = if m.shape_name.starts_with("front") {
                (front, rear)
            } else {
                (rear, front)
            };
            assert!(own > 3.0 * other, "{}: {own} vs {other}", m.shape_name);
            // Body motion in the mode, relative to the wheel's (largest component 1).
            let (heave, roll) = (v[0].norm(), v[1].norm());
            if m.shape_name.ends_with("hop") {
                assert!(roll < 1e-9 && heave > 1e-4, "{}: {v:?}", m.shape_name);
            } else {
                assert!(heave < 1e-9 && roll > 1e-4, "{}: {v:?}", m.shape_name);
            }
        }
    }
}
