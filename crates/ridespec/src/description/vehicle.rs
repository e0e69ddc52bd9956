//! A vehicle as a user describes it: a preset to start from, then any parameter overriding it.

use super::reason_of;
use crate::error::{Error, Result};
use crate::model::{Battery, BatteryMounts, Formulation, FullCar, ModelName, Mount, Payload, Seat};

/// A full-car vehicle: an optional `preset` (`paper-ev`) and any [`FullCar`] parameter, by the
/// same SI-named key. Without a preset every parameter must be given, except `cg_height_m` and
/// `tyre_damping_n_s_per_m` (zero) and the battery (none).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a `[vehicle]` table of vehicle parameters",
    deny_unknown_fields
)]
pub struct VehicleDescription {
    /// The preset the other keys override.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// The model of the full-car family (default the preset's, else `full-car`): `full-car`
    /// (7 DoF, rigid battery), `full-car-mounted-battery` (10 DoF), `full-car-seat` (8 DoF),
    /// `full-car-mounted-battery-seat` (11 DoF).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<ModelName>,
    /// Sprung mass, kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body_mass_kg: Option<f64>,
    /// Body roll inertia, kg·m².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roll_inertia_kg_m2: Option<f64>,
    /// Body pitch inertia, kg·m².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pitch_inertia_kg_m2: Option<f64>,
    /// CG to front axle, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub a_m: Option<f64>,
    /// CG to rear axle, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub b_m: Option<f64>,
    /// CG to the right track, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub c_m: Option<f64>,
    /// CG to the left track, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub d_m: Option<f64>,
    /// CG height above the road, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cg_height_m: Option<f64>,
    /// Suspension springs per corner (FR, FL, RR, RL), N/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spring_n_per_m: Option<[f64; 4]>,
    /// Suspension dampers per corner, N·s/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damper_n_s_per_m: Option<[f64; 4]>,
    /// Tyre stiffness per corner, N/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tyre_stiffness_n_per_m: Option<[f64; 4]>,
    /// Tyre damping per corner, N·s/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tyre_damping_n_s_per_m: Option<[f64; 4]>,
    /// Unsprung mass per corner, kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheel_mass_kg: Option<[f64; 4]>,
    /// The battery, overriding the preset's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub battery: Option<BatteryDescription>,
    /// Point masses carried by the body (`[[vehicle.payload]]`), replacing the preset's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub payload: Option<Vec<Payload>>,
    /// The driver seat of the models with a seat, overriding the preset's (or the illustrative
    /// seat's) values.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seat: Option<SeatDescription>,
}

/// The `[vehicle.seat]` table: any key left out is the preset's seat's, else
/// [`Seat::illustrative`]'s.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a `[vehicle.seat]` table (`mass_kg`, `stiffness_n_per_m`, `damping_n_s_per_m`, \
                 `x_m`, `y_m`)",
    deny_unknown_fields
)]
pub struct SeatDescription {
    /// Seat mass, kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// Cushion stiffness, N/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stiffness_n_per_m: Option<f64>,
    /// Cushion damping, N·s/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_n_s_per_m: Option<f64>,
    /// Attachment point, m forward of the CG.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x_m: Option<f64>,
    /// Attachment point, m left of the CG.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub y_m: Option<f64>,
}

/// The battery of a [`VehicleDescription`]: its mass (the preset's when not given, else none)
/// and its position (at the CG when not given).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a `[vehicle.battery]` table (`mass_kg`, `e_m`, `f_m`; for a mounted battery also \
                 `roll_inertia_kg_m2`, `pitch_inertia_kg_m2`, `length_m`, `width_m` and \
                 `[[vehicle.battery.mounts]]`)",
    deny_unknown_fields
)]
pub struct BatteryDescription {
    /// Battery mass, kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// Longitudinal offset e from the CG, m (forward positive).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub e_m: Option<f64>,
    /// Lateral offset f from the CG, m (left positive).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub f_m: Option<f64>,
    /// Mounted battery only: the pack's roll inertia about its own CG, kg·m².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roll_inertia_kg_m2: Option<f64>,
    /// Mounted battery only: the pack's pitch inertia about its own CG, kg·m².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pitch_inertia_kg_m2: Option<f64>,
    /// Mounted battery only: the pack's length (x), m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    /// Mounted battery only: the pack's width (y), m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub width_m: Option<f64>,
    /// Mounted battery only: the mounts, in the pack frame, replacing the preset's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mounts: Option<Vec<Mount>>,
}

impl BatteryDescription {
    /// The first key given that only a mounted battery uses.
    fn pack_key(&self) -> Option<&'static str> {
        [
            ("roll_inertia_kg_m2", self.roll_inertia_kg_m2.is_some()),
            ("pitch_inertia_kg_m2", self.pitch_inertia_kg_m2.is_some()),
            ("length_m", self.length_m.is_some()),
            ("width_m", self.width_m.is_some()),
            ("mounts", self.mounts.is_some()),
        ]
        .iter()
        .find(|(_, given)| *given)
        .map(|(k, _)| *k)
    }
}

impl VehicleDescription {
    /// The vehicle: the preset with the given parameters overriding it, checked, and held in
    /// static equilibrium by its springs.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] with the key as written in the vehicle table
    /// (`preset`, `body_mass_kg`, `spring_n_per_m[2]`): an unknown preset, a parameter missing
    /// with no preset to take it from, a value out of range ([`FullCar::validate`]), or springs
    /// that do not hold the body (under `spring_n_per_m`).
    pub fn resolve(&self) -> Result<FullCar> {
        let base = match &self.preset {
            Some(name) => {
                Some(FullCar::preset(name).map_err(|e| Error::invalid("preset", reason_of(e)))?)
            }
            None => None,
        };
        macro_rules! get {
            ($field:ident) => {
                match (self.$field, &base) {
                    (Some(v), _) => v,
                    (None, Some(b)) => b.$field,
                    (None, None) => {
                        return Err(Error::invalid(
                            stringify!($field),
                            concat!(
                                "missing `",
                                stringify!($field),
                                "` (give it, or start from a preset with `preset = \"paper-ev\"`)"
                            ),
                        ))
                    }
                }
            };
        }
        let battery_base = base.as_ref().map(|b| b.battery);
        let bf = self.battery.as_ref();
        let battery = Battery {
            mass_kg: match (bf.and_then(|b| b.mass_kg), battery_base) {
                (Some(m), _) => m,
                (None, Some(b)) => b.mass_kg,
                (None, None) => 0.0,
            },
            e_m: bf.and_then(|b| b.e_m).unwrap_or(0.0),
            f_m: bf.and_then(|b| b.f_m).unwrap_or(0.0),
        };
        let car = FullCar {
            body_mass_kg: get!(body_mass_kg),
            roll_inertia_kg_m2: get!(roll_inertia_kg_m2),
            pitch_inertia_kg_m2: get!(pitch_inertia_kg_m2),
            a_m: get!(a_m),
            b_m: get!(b_m),
            c_m: get!(c_m),
            d_m: get!(d_m),
            cg_height_m: self
                .cg_height_m
                .or(base.as_ref().map(|b| b.cg_height_m))
                .unwrap_or(0.0),
            spring_n_per_m: get!(spring_n_per_m),
            damper_n_s_per_m: get!(damper_n_s_per_m),
            tyre_stiffness_n_per_m: get!(tyre_stiffness_n_per_m),
            tyre_damping_n_s_per_m: self
                .tyre_damping_n_s_per_m
                .or(base.as_ref().map(|b| b.tyre_damping_n_s_per_m))
                .unwrap_or([0.0; 4]),
            wheel_mass_kg: get!(wheel_mass_kg),
            battery,
            payloads: self
                .payload
                .clone()
                .or(base.as_ref().map(|b| b.payloads.clone()))
                .unwrap_or_default(),
            battery_mounts: None,
            seat: None,
        };
        let car = self.with_model(car, base.as_ref())?;
        car.validate()?;
        // A vehicle that validates can still be singular: values so far apart that M or K is
        // numerically singular (a 1e20 kg body on 45 kg wheels), or so large that they overflow.
        // Both formulations are built, so that neither fails later with no key.
        for f in [Formulation::Consistent, Formulation::PaperAsPrinted] {
            let model = car.linear_model(f).map_err(|e| suspect(&car, e))?;
            crate::statics::static_equilibrium(&model).map_err(|e| match e {
                Error::Singular { .. } => Error::invalid(
                    "spring_n_per_m",
                    format!("{e} (the springs must hold the body in heave, roll and pitch)"),
                ),
                e => suspect(&car, e),
            })?;
            if let Err(e) = crate::modal::modal_analysis(&model) {
                return Err(suspect(&car, e));
            }
        }
        Ok(car)
    }
}

impl VehicleDescription {
    /// `car` made the model the description asks for (`model`, else the preset's, else
    /// `full-car`), its pack and seat from the description over the preset's (or the
    /// illustrative ones).
    fn with_model(&self, car: FullCar, base: Option<&FullCar>) -> Result<FullCar> {
        let model = self
            .model
            .or(base.map(FullCar::model_name))
            .unwrap_or_default();
        let bf = self.battery.as_ref();
        if let Some(key) = bf.and_then(BatteryDescription::pack_key) {
            if !model.mounted_battery() {
                return Err(Error::invalid(
                    format!("battery.{key}"),
                    format!(
                        "the model `{model}` has a rigid battery, so `{key}` has no use; set \
                         `model = \"{}\"` to put the battery on mounts",
                        ModelName::from_options(true, model.seat())
                    ),
                ));
            }
        }
        if self.seat.is_some() && !model.seat() {
            return Err(Error::invalid(
                "seat",
                format!(
                    "the model `{model}` has no seat mass; set `model = \"{}\"` to use the seat",
                    ModelName::from_options(model.mounted_battery(), true)
                ),
            ));
        }
        let mounts = model.mounted_battery().then(|| {
            let mut pack = base
                .and_then(|b| b.battery_mounts.clone())
                .unwrap_or_else(BatteryMounts::illustrative);
            if let Some(b) = bf {
                pack.roll_inertia_kg_m2 = b.roll_inertia_kg_m2.unwrap_or(pack.roll_inertia_kg_m2);
                pack.pitch_inertia_kg_m2 =
                    b.pitch_inertia_kg_m2.unwrap_or(pack.pitch_inertia_kg_m2);
                pack.length_m = b.length_m.unwrap_or(pack.length_m);
                pack.width_m = b.width_m.unwrap_or(pack.width_m);
                if let Some(m) = &b.mounts {
                    pack.mounts = m.clone();
                }
            }
            pack
        });
        let seat = model.seat().then(|| {
            let mut seat = base
                .and_then(|b| b.seat.clone())
                .unwrap_or_else(Seat::illustrative);
            if let Some(d) = &self.seat {
                seat.mass_kg = d.mass_kg.unwrap_or(seat.mass_kg);
                seat.stiffness_n_per_m = d.stiffness_n_per_m.unwrap_or(seat.stiffness_n_per_m);
                seat.damping_n_s_per_m = d.damping_n_s_per_m.unwrap_or(seat.damping_n_s_per_m);
                seat.x_m = d.x_m.unwrap_or(seat.x_m);
                seat.y_m = d.y_m.unwrap_or(seat.y_m);
            }
            seat
        });
        Ok(car.as_model(model, mounts, seat))
    }
}

/// `e` (a matrix of `car` that is singular or not finite) placed at the parameter most likely
/// at fault: among the parameters of the matrix it names (masses and inertias for M, springs
/// and tyres for K, dampers for C; all of them otherwise), the one farthest in orders of
/// magnitude from the median of the others.
fn suspect(car: &FullCar, e: Error) -> Error {
    let text = e.to_string();
    let mut masses: Vec<(String, f64)> = vec![
        ("body_mass_kg".into(), car.body_mass_kg),
        ("roll_inertia_kg_m2".into(), car.roll_inertia_kg_m2),
        ("pitch_inertia_kg_m2".into(), car.pitch_inertia_kg_m2),
    ];
    if car.battery.mass_kg != 0.0 {
        masses.push(("battery.mass_kg".into(), car.battery.mass_kg));
    }
    let corners = |name: &str, v: &[f64; 4]| -> Vec<(String, f64)> {
        v.iter()
            .enumerate()
            .map(|(i, &x)| (format!("{name}[{i}]"), x))
            .collect()
    };
    masses.extend(corners("wheel_mass_kg", &car.wheel_mass_kg));
    let mut stiff = corners("spring_n_per_m", &car.spring_n_per_m);
    stiff.extend(corners(
        "tyre_stiffness_n_per_m",
        &car.tyre_stiffness_n_per_m,
    ));
    let damp = corners("damper_n_s_per_m", &car.damper_n_s_per_m);
    let params = if text.contains("mass") {
        masses
    } else if text.contains("stiffness") {
        stiff
    } else if text.contains("damping") {
        damp
    } else {
        masses.into_iter().chain(stiff).chain(damp).collect()
    };
    let log = |v: f64| v.abs().max(f64::MIN_POSITIVE).ln();
    let mut logs: Vec<f64> = params.iter().map(|(_, v)| log(*v)).collect();
    logs.sort_by(f64::total_cmp);
    let median = logs[logs.len() / 2];
    let worst = params.iter().max_by(|a, b| {
        let da = if a.1.is_finite() {
            (log(a.1) - median).abs()
        } else {
            f64::INFINITY
        };
        let db = if b.1.is_finite() {
            (log(b.1) - median).abs()
        } else {
            f64::INFINITY
        };
        da.total_cmp(&db)
    });
    let reason = match &e {
        Error::InvalidParameter { key, reason } => format!("the {key} {reason}"),
        other => other.to_string(),
    };
    match worst {
        Some((key, v)) => Error::invalid(
            key.clone(),
            format!(
                "{reason}: the value {v:e} is too far from the others of its kind for the \
                 arithmetic (a vehicle's masses, or its stiffnesses, must lie within about 12 \
                 orders of magnitude of each other)"
            ),
        ),
        None => e,
    }
}
