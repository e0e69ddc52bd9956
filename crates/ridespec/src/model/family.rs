//! The model family, in one place: which member of the full-car family a vehicle file asks for
//! (`model = "full-car" | "full-car-mounted-battery" | "full-car-seat" | …`, [`ModelName`], options
//! of [`FullCar`]), and the models beside the full car that the single-vehicle front ends
//! (`modes`, `frf`, `static`, `simulate`) run: the quarter car, the half car and the general
//! model, behind one type ([`Family`]).

use super::attachments::{BatteryMounts, Seat};
use super::full_car::FullCar;
use super::{GeneralModel, HalfCar, LinearModel, OutputRow, QuarterCar};
use crate::conventions::Track;
use crate::error::{Error, Result};

/// A model of the full-car family, by its name in a vehicle file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelName {
    /// The paper's 7-DoF full car, its battery a rigid point mass (payloads allowed).
    #[default]
    FullCar,
    /// 10 DoF: the full car with the battery a rigid pack on elastic mounts.
    FullCarMountedBattery,
    /// 8 DoF: the full car with a driver seat mass on a cushion.
    FullCarSeat,
    /// 11 DoF: the mounted battery and the seat.
    FullCarMountedBatterySeat,
}

impl ModelName {
    /// Every model of the family, the default first.
    pub const ALL: [ModelName; 4] = [
        ModelName::FullCar,
        ModelName::FullCarMountedBattery,
        ModelName::FullCarSeat,
        ModelName::FullCarMountedBatterySeat,
    ];

    /// The name used in files (`full-car-mounted-battery`).
    pub fn name(self) -> &'static str {
        match self {
            ModelName::FullCar => "full-car",
            ModelName::FullCarMountedBattery => "full-car-mounted-battery",
            ModelName::FullCarSeat => "full-car-seat",
            ModelName::FullCarMountedBatterySeat => "full-car-mounted-battery-seat",
        }
    }

    /// Whether the battery is on mounts.
    pub fn mounted_battery(self) -> bool {
        matches!(
            self,
            ModelName::FullCarMountedBattery | ModelName::FullCarMountedBatterySeat
        )
    }

    /// Whether the driver seat is a mass of its own.
    pub fn seat(self) -> bool {
        matches!(
            self,
            ModelName::FullCarSeat | ModelName::FullCarMountedBatterySeat
        )
    }

    /// The model with the given options.
    pub fn from_options(mounted_battery: bool, seat: bool) -> Self {
        match (mounted_battery, seat) {
            (false, false) => ModelName::FullCar,
            (true, false) => ModelName::FullCarMountedBattery,
            (false, true) => ModelName::FullCarSeat,
            (true, true) => ModelName::FullCarMountedBatterySeat,
        }
    }

    /// Number of DoFs of this model.
    pub fn n_dofs(self) -> usize {
        7 + 3 * usize::from(self.mounted_battery()) + usize::from(self.seat())
    }
}

impl std::fmt::Display for ModelName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ModelName {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        ModelName::ALL
            .iter()
            .copied()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = ModelName::ALL.iter().map(|m| m.name()).collect();
                Error::invalid(
                    "model",
                    format!("unknown model `{s}`; the models are: {}", names.join(", ")),
                )
            })
    }
}

impl FullCar {
    /// Which model of the family this car is.
    pub fn model_name(&self) -> ModelName {
        ModelName::from_options(self.battery_mounts.is_some(), self.seat.is_some())
    }

    /// This car as the model `model`: a mounted battery or a seat that the model has and the car
    /// lacks is taken from `mounts` and `seat` (the illustrative
    /// [`BatteryMounts::illustrative`] and [`Seat::illustrative`] when `None`); what the model
    /// lacks is removed.
    pub fn as_model(
        &self,
        model: ModelName,
        mounts: Option<BatteryMounts>,
        seat: Option<Seat>,
    ) -> FullCar {
        let mut car = self.clone();
        car.battery_mounts = if model.mounted_battery() {
            mounts
                .or_else(|| self.battery_mounts.clone())
                .or_else(|| Some(BatteryMounts::illustrative()))
        } else {
            None
        };
        car.seat = if model.seat() {
            seat.or_else(|| self.seat.clone())
                .or_else(|| Some(Seat::illustrative()))
        } else {
            None
        };
        car
    }

    /// The 7-DoF car that the mounted-battery car tends to as every mount stiffens
    /// (docs/conventions.md#mounted-battery): the battery rigid at (e, f) and the pack's
    /// inertias added to the body's. The car itself when its battery is not mounted; a seat
    /// and payloads are kept.
    pub fn rigid_battery_limit(&self) -> FullCar {
        let mut car = self.clone();
        if let Some(p) = car.battery_mounts.take() {
            car.roll_inertia_kg_m2 += p.roll_inertia_kg_m2;
            car.pitch_inertia_kg_m2 += p.pitch_inertia_kg_m2;
        }
        car
    }
}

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
