//! The continuous state-space form `ẋ = A x + B u` of a linear model, in deviation
//! coordinates, and the one builder of the first-order state matrix `A`.
//!
//! # Equations
//!
//! The model is `M q̈ + C q̇ + K q = F_k u + F_c u̇ + W`. Everything here works in **deviation
//! coordinates** `p = q − δ_st` measured from the static equilibrium `δ_st = K⁻¹ W`
//! ([`crate::statics::static_equilibrium`]). Because `K δ_st = W`, the gravity load drops out:
//!
//! ```text
//! M p̈ + C ṗ + K p = F_k u + F_c u̇
//! ```
//!
//! so every displacement the simulator reports is a deviation from static equilibrium, exactly
//! like the RMS values of the spectral engine. Add `Dq·δ_st` (see
//! [`super::static_outputs`]) for values from the unloaded-spring configuration.
//!
//! ## Tyre damping without `u̇`
//!
//! The input-rate term `F_c u̇` would make the state equation depend on `u̇`. We absorb it into
//! the velocity state, with `G = M⁻¹ F_c`:
//!
//! ```text
//! x = [p; v],   v = ṗ − G u
//! ṗ = v + G u
//! v̇ = −M⁻¹K p − M⁻¹C v + M⁻¹(F_k − C G) u
//! ```
//!
//! which is `ẋ = A x + B u` with
//!
//! ```text
//! A = [[0, I], [−M⁻¹K, −M⁻¹C]],   B = [[G], [M⁻¹(F_k − C G)]].
//! ```
//!
//! `A` is the usual first-order form, the one [`crate::modal`] analyses; only `B` changes.
//! Without tyre damping `G = 0`, `v = ṗ` and `B = [0; M⁻¹F_k]`.

use crate::error::Result;
use crate::linalg::Matrix;
use crate::model::LinearModel;

/// The continuous state-space form `ẋ = A x + B u` of a [`LinearModel`], in deviation coordinates
/// with the tyre-damping state `x = [q − δ_st; q̇ − G u]`, `G = M⁻¹F_c` (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// `A = [[0, I], [−M⁻¹K, −M⁻¹C]]`, `2n × 2n`.
    pub a: Matrix,
    /// `B = [[G], [M⁻¹(F_k − C G)]]`, `2n × m`.
    pub b: Matrix,
    /// `G = M⁻¹ F_c`, `n × m`: the velocity state is `v = q̇ − G u`, so `q̇ = v + G u`.
    pub g: Matrix,
}

impl StateSpace {
    /// Builds `A`, `B` and `G` from the model.
    ///
    /// # Errors
    /// When the model is malformed ([`LinearModel::check`]) or `M` is singular.
    pub fn new(model: &LinearModel) -> Result<StateSpace> {
        model.check()?;
        let n = model.n_dofs();
        let m = model.n_inputs();
        let m_inv = model.mass.inverse(
            "the mass matrix M",
            "every DoF needs a positive mass or inertia",
        )?;
        let a = state_matrix_from_inverse(model, &m_inv);
        let mc = m_inv.matmul(&model.damping);
        let g = m_inv.matmul(&model.input_damping);
        // B2 = M⁻¹F_k − (M⁻¹C) G: the damper force C·G·u that the shifted velocity state leaves out.
        let mfk = m_inv.matmul(&model.input_stiffness);
        let mcg = mc.matmul(&g);
        let b = Matrix::from_fn(2 * n, m, |i, j| {
            if i < n {
                g[(i, j)]
            } else {
                mfk[(i - n, j)] - mcg[(i - n, j)]
            }
        });
        Ok(StateSpace { a, b, g })
    }

    /// Number of DoFs n (the state has 2n entries).
    pub fn n_dofs(&self) -> usize {
        self.g.rows()
    }

    /// Number of inputs m.
    pub fn n_inputs(&self) -> usize {
        self.g.cols()
    }
}

/// The first-order state matrix `A = [[0, I], [−M⁻¹K, −M⁻¹C]]` of `model`, given `M⁻¹`.
///
/// The one builder of `A`: the simulator ([`StateSpace::new`]) and modal analysis
/// ([`crate::modal::state_matrix`]) both call it, so their eigenvalues and steps see the same
/// matrix to the last bit. Each caller inverts `M` itself, with its own error message.
pub(crate) fn state_matrix_from_inverse(model: &LinearModel, m_inv: &Matrix) -> Matrix {
    let n = model.n_dofs();
    let mk = m_inv.matmul(&model.stiffness);
    let mc = m_inv.matmul(&model.damping);
    Matrix::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => -mk[(i - n, j)],
        (false, false) => -mc[(i - n, j - n)],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Formulation, FullCar, QuarterCar};

    /// Modal analysis and the simulator build `A` with the same code: the matrices are equal bit
    /// for bit, for the full car (eccentric battery, tyre damping, both formulations) and the
    /// quarter car.
    #[test]
    fn modal_and_simulator_share_the_state_matrix() {
        let mut car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
        car.tyre_damping_n_s_per_m = [250.0; 4];
        let quarter = QuarterCar {
            sprung_mass_kg: 400.0,
            unsprung_mass_kg: 45.0,
            spring_n_per_m: 25000.0,
            damper_n_s_per_m: 1800.0,
            tyre_stiffness_n_per_m: 180000.0,
            tyre_damping_n_s_per_m: 300.0,
        };
        let models = [
            car.linear_model(Formulation::Consistent).unwrap(),
            car.linear_model(Formulation::PaperAsPrinted).unwrap(),
            quarter.linear_model().unwrap(),
        ];
        for model in &models {
            let modal = crate::modal::state_matrix(model).unwrap();
            let sim = StateSpace::new(model).unwrap().a;
            assert_eq!(modal.rows(), 2 * model.n_dofs());
            let same = modal
                .as_slice()
                .iter()
                .zip(sim.as_slice())
                .all(|(x, y)| x.to_bits() == y.to_bits());
            assert!(same && modal.rows() == sim.rows() && modal.cols() == sim.cols());
        }
    }
}
