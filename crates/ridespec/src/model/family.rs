//! The models beside the full car that the single-vehicle front ends (`modes`, `frf`, `static`,
//! `simulate`) run: the quarter car, the half car and the general model, behind one type.

use super::{GeneralModel, HalfCar, LinearModel, OutputRow, QuarterCar};
use crate::conventions::Track;
use crate::error::Result;

/// A quarter car, a half car or a general model.
#[derive(Debug, Clone, PartialEq)]
pub enum Family {
    /// The 2-DoF quarter car.
    QuarterCar(QuarterCar),
    /// The 4-DoF half car.
    HalfCar(HalfCar),
    /// A model assembled from named parts.
    General(GeneralModel),
}

impl Family {
    /// The name a vehicle file selects it by: `quarter-car`, `half-car`, `general`.
    pub fn kind(&self) -> &'static str {
        match self {
            Family::QuarterCar(_) => "quarter-car",
            Family::HalfCar(_) => "half-car",
            Family::General(_) => "general",
        }
    }

    /// The preset of that name (`quarter-car`, `half-car`), or `None`.
    pub fn preset(name: &str) -> Option<Family> {
        match name {
            "quarter-car" => Some(Family::QuarterCar(QuarterCar::paper_ev())),
            "half-car" => Some(Family::HalfCar(HalfCar::paper_ev())),
            _ => None,
        }
    }

    /// The linear model.
    ///
    /// # Errors
    ///
    /// As the builder's `linear_model`: a parameter out of range, named by its key.
    pub fn linear_model(&self) -> Result<LinearModel> {
        match self {
            Family::QuarterCar(q) => q.linear_model(),
            Family::HalfCar(h) => h.linear_model(),
            Family::General(g) => g.linear_model(),
        }
    }

    /// Every standard quantity, in a stable order ([`QuarterCar::outputs`],
    /// [`HalfCar::outputs`], [`GeneralModel::quantities`]).
    ///
    /// # Errors
    ///
    /// As [`GeneralModel::quantities`] for a general model.
    pub fn quantities(&self) -> Result<Vec<OutputRow>> {
        match self {
            Family::QuarterCar(q) => Ok(q.outputs()),
            Family::HalfCar(h) => Ok(h.outputs()),
            Family::General(g) => g.quantities(),
        }
    }

    /// The displacements a frequency-response table shows: the quarter car's body and wheel,
    /// the half car's heave and pitch, a general model's rigid-body DoFs (every DoF when it has
    /// no rigid body).
    ///
    /// # Errors
    ///
    /// As [`Family::linear_model`].
    pub fn frf_rows(&self) -> Result<Vec<OutputRow>> {
        let model = self.linear_model()?;
        let names: Vec<String> = match self {
            Family::QuarterCar(_) => vec!["body".into(), "wheel".into()],
            Family::HalfCar(_) => vec!["heave".into(), "pitch".into()],
            Family::General(g) => {
                let bodies: usize = g
                    .bodies
                    .iter()
                    .map(|b| b.dofs.heave as usize + b.dofs.roll as usize + b.dofs.pitch as usize)
                    .sum();
                let n = if bodies > 0 { bodies } else { model.n_dofs() };
                model.dofs[..n].iter().map(|d| d.name.clone()).collect()
            }
        };
        names.iter().map(|n| model.dof_output(n)).collect()
    }

    /// The lateral distance of the two tracks for the road's coherence, m; `None` when every
    /// road input runs in one track (the coherence then does not enter).
    pub fn track_width_m(&self) -> Option<f64> {
        match self {
            Family::QuarterCar(_) | Family::HalfCar(_) => None,
            Family::General(g) => {
                let one = |t: Track| g.wheels.iter().all(|w| w.track == t);
                if one(Track::Left) || one(Track::Right) {
                    None
                } else {
                    g.track_width()
                }
            }
        }
    }
}
