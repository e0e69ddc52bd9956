//! Exact discretisation of the state-space form with a first-order hold, and the default
//! time step for a road sampled in space.
//!
//! # Exact discretisation with a first-order hold
//!
//! Over a step `[t_k, t_k + h]` the input is taken linear between the samples `u_k`, `u_{k+1}`.
//! For such an input the solution is exact:
//!
//! ```text
//! x_{k+1} = Φ x_k + Γ0 u_k + Γ1 u_{k+1},   Φ = e^{A h}.
//! ```
//!
//! All three blocks come out of one matrix exponential (Van Loan's block construction):
//!
//! ```text
//!     ⎡ A h  B h  0 ⎤     ⎡ Φ  E12  E13 ⎤
//! exp ⎢  0    0   I ⎥  =  ⎢ 0   I    I  ⎥ ,   Γ1 = E13,  Γ0 = E12 − E13,
//!     ⎣  0    0   0 ⎦     ⎣ 0   0    I  ⎦
//! ```
//!
//! because the augmented system `ẋ = A x + B u`, `u̇ = w/h`, `ẇ = 0` started from
//! `(x_k, u_k, u_{k+1} − u_k)` carries exactly the linear input. A road profile sampled at `dx`
//! and interpolated linearly *is* piecewise linear, so a step that divides `dx/v` (see
//! [`default_step`]) simulates the sampled road with no discretisation error at all.

use super::StateSpace;
use crate::error::{self, Error, Result};
use crate::linalg::{self, Matrix};
use crate::model::LinearModel;

impl StateSpace {
    /// The exact first-order-hold discretisation for step `h` (s) (see the module docs).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `h` is not positive and finite or so large that `Φ`
    /// overflows; [`Error::Singular`] when the exponential's Padé denominator is singular.
    pub fn discretise(&self, h: f64) -> Result<FohDiscretisation> {
        let h = error::positive("time_step_s", h)?;
        let n2 = self.a.rows();
        let m = self.n_inputs();
        let w = n2 + 2 * m;
        // The augmented matrix [[A h, B h, 0], [0, 0, I], [0, 0, 0]].
        let mut aug = vec![0.0; w * w];
        for i in 0..n2 {
            for j in 0..n2 {
                aug[i * w + j] = self.a[(i, j)] * h;
            }
            for j in 0..m {
                aug[i * w + n2 + j] = self.b[(i, j)] * h;
            }
        }
        for j in 0..m {
            aug[(n2 + j) * w + n2 + m + j] = 1.0;
        }
        let e = linalg::expm(&aug, w)?;
        if e.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid(
                "time_step_s",
                format!(
                    "the step h = {h} s is too large for the discretisation to be representable"
                ),
            ));
        }
        let phi = Matrix::from_fn(n2, n2, |i, j| e[i * w + j]);
        let gamma1 = Matrix::from_fn(n2, m, |i, j| e[i * w + n2 + m + j]);
        let gamma0 = Matrix::from_fn(n2, m, |i, j| e[i * w + n2 + j] - e[i * w + n2 + m + j]);
        Ok(FohDiscretisation {
            h,
            phi,
            gamma0,
            gamma1,
        })
    }
}

/// `x_{k+1} = Φ x_k + Γ0 u_k + Γ1 u_{k+1}`: exact for an input linear over each step.
#[derive(Debug, Clone, PartialEq)]
pub struct FohDiscretisation {
    /// Step h, s.
    pub h: f64,
    /// `Φ = e^{A h}`, `2n × 2n`.
    pub phi: Matrix,
    /// Weight of the input at the start of the step, `2n × m`.
    pub gamma0: Matrix,
    /// Weight of the input at the end of the step, `2n × m`.
    pub gamma1: Matrix,
}

/// A step size for simulating `model` on a road sampled every `dx_m` metres at `speed_m_s`.
///
/// Two limits, and the smaller wins:
/// - dynamics: at least 20 steps per period of the fastest mode, `h ≤ 1/(20·f_max)` with
///   `f_max = max|λ(A)|/2π` — the discretisation is exact for any h, but outputs sampled more
///   coarsely would alias the wheel hop and make the input's piecewise-linear approximation coarse;
/// - road: `h ≤ dx/v`, and `h = (dx/v)/N` for a whole number N, so the road samples fall exactly
///   on steps. Interpolating the road linearly at the N − 1 intermediate steps then reproduces the
///   piecewise-linear road exactly and the simulation has no discretisation error.
///
/// # Errors
/// When `dx_m` or `speed_m_s` is not positive, the model is malformed or its eigenvalues do
/// not converge.
pub fn default_step(model: &LinearModel, dx_m: f64, speed_m_s: f64) -> Result<f64> {
    let dx = error::positive("dx_m", dx_m)?;
    let v = error::positive("speed_m_s", speed_m_s)?;
    let ss = StateSpace::new(model)?;
    let (lambda, _) = linalg::eigen(&ss.a)?;
    let omega_max = lambda.iter().fold(0.0_f64, |acc, l| acc.max(l.norm()));
    let road = dx / v;
    if !road.is_finite() || road <= 0.0 {
        return Err(Error::invalid(
            "dx_m",
            format!("the sample interval dx/v = {dx}/{v} is not a usable time step"),
        ));
    }
    if omega_max == 0.0 || !omega_max.is_finite() {
        return Ok(road);
    }
    let dynamics = 2.0 * std::f64::consts::PI / (20.0 * omega_max);
    let per_sample = (road / dynamics).ceil().max(1.0);
    Ok(road / per_sample)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Formulation, FullCar};
    use std::f64::consts::PI;

    fn eccentric_car(tyre_damping: f64) -> LinearModel {
        let mut car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
        car.tyre_damping_n_s_per_m = [tyre_damping; 4];
        car.linear_model(Formulation::Consistent).unwrap()
    }

    /// `default_step` respects both limits and divides the road interval evenly.
    #[test]
    fn default_step_limits() {
        let model = eccentric_car(0.0);
        let ss = StateSpace::new(&model).unwrap();
        let (lambda, _) = linalg::eigen(&ss.a).unwrap();
        let f_max = lambda.iter().map(|l| l.norm()).fold(0.0, f64::max) / (2.0 * PI);
        for (dx, v) in [(0.05, 1.0), (0.05, 30.0), (0.25, 10.0)] {
            let h = default_step(&model, dx, v).unwrap();
            assert!(h <= 1.0 / (20.0 * f_max) * (1.0 + 1e-12));
            assert!(h <= dx / v * (1.0 + 1e-12));
            let ratio = dx / v / h;
            assert!((ratio - ratio.round()).abs() < 1e-9, "{ratio}");
        }
    }
}
