//! Static equilibrium (docs/conventions.md#static-equilibrium, paper Eq. 9): `K δ_st = W`.

use crate::error::Result;
use crate::model::LinearModel;

/// The static deflection `δ_st = K⁻¹ W` of every DoF, from the unloaded-spring configuration.
///
/// A singular K (a vehicle that is not held by its springs and tyres in every DoF) is an error.
pub fn static_equilibrium(model: &LinearModel) -> Result<Vec<f64>> {
    model.stiffness.solve(
        &model.gravity_load,
        "the stiffness matrix K",
        "every DoF must be held by springs and tyres: check the stiffnesses and the geometry a, b, c, d",
    )
}
