//! A vehicle as a user describes it: a preset to start from, then any parameter overriding it.

use super::reason_of;
use crate::error::{Error, Result};
use crate::model::{Battery, Formulation, FullCar};

/// A full-car vehicle: an optional `preset` (`paper-ev`) and any [`FullCar`] parameter, by the
/// same SI-named key. Without a preset every parameter must be given, except `cg_height_m` and
/// `tyre_damping_n_s_per_m` (zero) and the battery (none).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(expecting = "struct VehicleFile", deny_unknown_fields)]
pub struct VehicleDescription {
    /// The preset the other keys override.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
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
}

/// The battery of a [`VehicleDescription`]: its mass (the preset's when not given, else none)
/// and its position (at the CG when not given).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(expecting = "struct BatteryFile", deny_unknown_fields)]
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
        };
        car.validate()?;
        // A vehicle that validates can still be singular (it is not, with positive springs and
        // tyres, but the check costs nothing and guards future builders).
        let model = car.linear_model(Formulation::Consistent)?;
        crate::statics::static_equilibrium(&model).map_err(|e| {
            Error::invalid(
                "spring_n_per_m",
                format!("{e} (the springs must hold the body in heave, roll and pitch)"),
            )
        })?;
        Ok(car)
    }
}
