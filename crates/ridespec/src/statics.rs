//! Static equilibrium (docs/conventions.md#static-equilibrium, paper Eq. 9): `K δ_st = W`.

use crate::error::Result;
use crate::model::{FullCar, LinearModel};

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

/// The static load of one battery mount at the static equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct MountLoad {
    /// The mount's name (`fr`, …), as in `mount_force_<name>_n`.
    pub name: String,
    /// Its static deflection `s_j = t_jᵇᵀ q_pack − t_jᶜᵀ q_body`, m (extension positive, so
    /// negative while it carries the pack).
    pub deflection_m: f64,
    /// Its static force `k_j·s_j`, N (tension positive, so negative while it carries the pack).
    pub force_n: f64,
}

/// The static deflection and force of every mount of `car`'s mounted battery
/// (docs/conventions.md#mounted-battery) at the static equilibrium `static_q` (of
/// [`static_equilibrium`] on `car`'s model); empty when the battery is rigid. With the pack at
/// rest, the forces balance its weight: they sum to `−Mb·g` and their moments about the pack
/// CG vanish.
///
/// # Errors
///
/// [`Error::Length`](crate::Error::Length) when `static_q` does not hold one value per DoF of
/// `car` ([`FullCar::n_dofs`]).
pub fn mount_loads(car: &FullCar, static_q: &[f64]) -> Result<Vec<MountLoad>> {
    let Some(pack) = &car.battery_mounts else {
        return Ok(Vec::new());
    };
    if static_q.len() != car.n_dofs() {
        return Err(crate::Error::Length {
            what: "static equilibrium".into(),
            expected: car.n_dofs(),
            found: static_q.len(),
        });
    }
    Ok(pack
        .mounts
        .iter()
        .map(|m| {
            let row = car.mount_deflection_row(m);
            let s: f64 = row.iter().zip(static_q).map(|(a, q)| a * q).sum();
            MountLoad {
                name: m.name.clone(),
                deflection_m: s,
                force_n: m.stiffness_n_per_m * s,
            }
        })
        .collect())
}
