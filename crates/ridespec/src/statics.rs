//! Static equilibrium (docs/conventions.md#static-equilibrium, paper Eq. 9): `K δ_st = W`.

use crate::error::Result;
use crate::model::LinearModel;

/// The static deflection `δ_st = K⁻¹ W` of every DoF, from the unloaded-spring configuration.
///
/// # Errors
///
/// [`Error::Singular`](crate::Error::Singular) when K is singular: the vehicle is not held by
/// its springs and tyres in every DoF (both springs of one side missing, say).
///
/// # Panics
///
/// When K is not square or W's length differs from K's order; a model that passes
/// [`LinearModel::check`] has neither fault.
pub fn static_equilibrium(model: &LinearModel) -> Result<Vec<f64>> {
    model.stiffness.solve(
        &model.gravity_load,
        "the stiffness matrix K",
        "every DoF must be held by springs and tyres: check the stiffnesses and the geometry a, b, c, d",
    )
}
