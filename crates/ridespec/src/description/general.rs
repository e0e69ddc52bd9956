//! The quarter car, the half car and the general model as a user describes them
//! (`docs/models.md`): a vehicle table whose `model` key selects the family.
//!
//! - `model = "quarter-car"`: the preset [`QuarterCar::paper_ev`] with any of its keys
//!   overriding it ([`QuarterCarDescription`]);
//! - `model = "half-car"`: the preset [`HalfCar::paper_ev`] with any of its keys overriding it
//!   ([`HalfCarDescription`]);
//! - `model = "general"`: named parts ([`GeneralDescription`]), resolved into a
//!   [`GeneralModel`].
//!
//! Errors carry the key of the offending value within the table (`springs[2].to`,
//! `bodies[0].mass_kg`) and a reason that names the part (`spring "susp_fl": unknown point
//! "whel_fl"`).

use crate::conventions::Track;
use crate::error::{Error, Result};
use crate::model::general::{
    BodyDofs, Connection, Measure, NamedPoint, Output, OutputOf, Payload, Point, PointMass,
    RigidBody, Wheel,
};
use crate::model::{Family, GeneralModel, HalfCar, LinearModel, QuarterCar};

/// The `model` names this module resolves.
pub const MODEL_NAMES: [&str; 3] = ["quarter-car", "half-car", "general"];

/// Checks the `model` key of a description: absent, or `want`.
fn tag(model: &Option<String>, want: &str) -> Result<()> {
    match model {
        Some(m) if m != want => Err(Error::invalid(
            "model",
            format!("this table describes `model = \"{want}\"`, not `{m}`"),
        )),
        _ => Ok(()),
    }
}

/// A model that builds can still be singular (springs that do not hold a DoF) or too far apart
/// in scale for the arithmetic: both are refused here, with `key` for a singular stiffness.
fn check_solvable(model: &LinearModel, springs_key: &str) -> Result<()> {
    crate::statics::static_equilibrium(model).map_err(|e| match e {
        Error::Singular { .. } => Error::invalid(
            springs_key,
            format!("{e} (the springs and tyres must hold every DoF)"),
        ),
        e => e,
    })?;
    crate::modal::modal_analysis(model).map(|_| ())
}

/// A quarter car: the preset `quarter-car` with any key overriding it.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a quarter-car table (`model = \"quarter-car\"` and quarter-car parameters)",
    deny_unknown_fields
)]
pub struct QuarterCarDescription {
    /// `quarter-car`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// Sprung mass, kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sprung_mass_kg: Option<f64>,
    /// Unsprung mass, kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unsprung_mass_kg: Option<f64>,
    /// Suspension spring, N/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spring_n_per_m: Option<f64>,
    /// Suspension damper, N·s/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damper_n_s_per_m: Option<f64>,
    /// Tyre stiffness, N/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tyre_stiffness_n_per_m: Option<f64>,
    /// Tyre damping, N·s/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tyre_damping_n_s_per_m: Option<f64>,
}

impl QuarterCarDescription {
    /// The quarter car: the preset with the given keys overriding it, checked.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] with the key as written (`spring_n_per_m`): a value out of
    /// range ([`QuarterCar::linear_model`]) or a `model` other than `quarter-car`.
    pub fn resolve(&self) -> Result<QuarterCar> {
        tag(&self.model, "quarter-car")?;
        let mut q = QuarterCar::paper_ev();
        macro_rules! set {
            ($($f:ident),*) => { $( if let Some(v) = self.$f { q.$f = v; } )* };
        }
        set!(
            sprung_mass_kg,
            unsprung_mass_kg,
            spring_n_per_m,
            damper_n_s_per_m,
            tyre_stiffness_n_per_m,
            tyre_damping_n_s_per_m
        );
        check_solvable(&q.linear_model()?, "spring_n_per_m")?;
        Ok(q)
    }
}

/// A half car: the preset `half-car` with any key overriding it.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a half-car table (`model = \"half-car\"` and half-car parameters)",
    deny_unknown_fields
)]
pub struct HalfCarDescription {
    /// `half-car`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// Body mass without the battery, kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body_mass_kg: Option<f64>,
    /// Body pitch inertia, kg·m².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pitch_inertia_kg_m2: Option<f64>,
    /// CG to front axle, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub a_m: Option<f64>,
    /// CG to rear axle, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub b_m: Option<f64>,
    /// Springs `[front, rear]`, N/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spring_n_per_m: Option<[f64; 2]>,
    /// Dampers `[front, rear]`, N·s/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damper_n_s_per_m: Option<[f64; 2]>,
    /// Tyre stiffness `[front, rear]`, N/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tyre_stiffness_n_per_m: Option<[f64; 2]>,
    /// Tyre damping `[front, rear]`, N·s/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tyre_damping_n_s_per_m: Option<[f64; 2]>,
    /// Wheel masses `[front, rear]`, kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheel_mass_kg: Option<[f64; 2]>,
    /// Battery mass, kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub battery_mass_kg: Option<f64>,
    /// Battery position ahead of the CG, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub battery_e_m: Option<f64>,
}

impl HalfCarDescription {
    /// The half car: the preset with the given keys overriding it, checked.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] with the key as written (`spring_n_per_m[1]`): a value out
    /// of range ([`HalfCar::validate`]) or a `model` other than `half-car`.
    pub fn resolve(&self) -> Result<HalfCar> {
        tag(&self.model, "half-car")?;
        let mut h = HalfCar::paper_ev();
        macro_rules! set {
            ($($f:ident),*) => { $( if let Some(v) = self.$f { h.$f = v; } )* };
        }
        set!(
            body_mass_kg,
            pitch_inertia_kg_m2,
            a_m,
            b_m,
            spring_n_per_m,
            damper_n_s_per_m,
            tyre_stiffness_n_per_m,
            tyre_damping_n_s_per_m,
            wheel_mass_kg,
            battery_mass_kg,
            battery_e_m
        );
        check_solvable(&h.linear_model()?, "spring_n_per_m")?;
        Ok(h)
    }
}

/// A DoF of a rigid body, as a description names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase", expecting = "`heave`, `roll` or `pitch`")]
pub enum BodyDofName {
    /// Heave.
    Heave,
    /// Roll.
    Roll,
    /// Pitch.
    Pitch,
}

/// A point reference: a name (a point mass, a `[[points]]` name, `ground`) or an inline
/// `{ body = "...", x_m = ..., y_m = ... }`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    untagged,
    expecting = "a point: a name (a point mass, a `[[points]]` name, `ground`) or `{ body = \"...\", x_m = ..., y_m = ... }`"
)]
pub enum PointDescription {
    /// By name.
    Named(String),
    /// A body point.
    OnBody {
        /// The body.
        body: String,
        /// Position, m.
        x_m: f64,
        /// Lateral position, m (0 when not given).
        #[serde(default)]
        y_m: f64,
    },
}

impl PointDescription {
    fn resolve(&self) -> Point {
        match self {
            PointDescription::Named(n) => Point::Named(n.clone()),
            PointDescription::OnBody { body, x_m, y_m } => Point::OnBody {
                body: body.clone(),
                x_m: *x_m,
                y_m: *y_m,
            },
        }
    }
}

/// A `[[bodies]]` entry.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a `[[bodies]]` table (`name`, `mass_kg`, inertias, `x_m`, `y_m`, `dofs`, `payloads`)",
    deny_unknown_fields
)]
pub struct BodyDescription {
    /// Name.
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Roll inertia about its CG, kg·m² (needed with roll).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roll_inertia_kg_m2: Option<f64>,
    /// Pitch inertia about its CG, kg·m² (needed with pitch).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch_inertia_kg_m2: Option<f64>,
    /// CG position, m (0 when not given).
    #[serde(default)]
    pub x_m: f64,
    /// CG lateral position, m (0 when not given).
    #[serde(default)]
    pub y_m: f64,
    /// Its DoFs (all three when not given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dofs: Option<Vec<BodyDofName>>,
    /// Rigidly attached point masses.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub payloads: Vec<PayloadDescription>,
}

/// A payload point mass on a body.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a payload (`name`, `mass_kg`, `x_m`, `y_m`)",
    deny_unknown_fields
)]
pub struct PayloadDescription {
    /// Name.
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Position, m.
    #[serde(default)]
    pub x_m: f64,
    /// Lateral position, m.
    #[serde(default)]
    pub y_m: f64,
}

/// A `[[point_masses]]` entry.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a `[[point_masses]]` table (`name`, `mass_kg`)",
    deny_unknown_fields
)]
pub struct PointMassDescription {
    /// Name (also its DoF's).
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
}

/// A `[[points]]` entry: a named body point.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a `[[points]]` table (`name`, `body`, `x_m`, `y_m`)",
    deny_unknown_fields
)]
pub struct NamedPointDescription {
    /// Name.
    pub name: String,
    /// Body.
    pub body: String,
    /// Position, m.
    pub x_m: f64,
    /// Lateral position, m.
    #[serde(default)]
    pub y_m: f64,
}

/// A `[[springs]]` entry.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a `[[springs]]` table (`name`, `from`, `to`, `stiffness_n_per_m`, `damping_n_s_per_m`)",
    deny_unknown_fields
)]
pub struct SpringDescription {
    /// Name.
    pub name: String,
    /// First point.
    pub from: PointDescription,
    /// Second point.
    pub to: PointDescription,
    /// Stiffness, N/m.
    pub stiffness_n_per_m: f64,
    /// Parallel damping, N·s/m (0 when not given).
    #[serde(default)]
    pub damping_n_s_per_m: f64,
}

/// A `[[dampers]]` entry.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a `[[dampers]]` table (`name`, `from`, `to`, `damping_n_s_per_m`)",
    deny_unknown_fields
)]
pub struct DamperDescription {
    /// Name.
    pub name: String,
    /// First point.
    pub from: PointDescription,
    /// Second point.
    pub to: PointDescription,
    /// Damping, N·s/m.
    pub damping_n_s_per_m: f64,
}

/// A `[[wheels]]` entry: a tyre from a point to a road input.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a `[[wheels]]` table (`name`, `point`, `track`, `x_m`, `tyre_stiffness_n_per_m`, `tyre_damping_n_s_per_m`)",
    deny_unknown_fields
)]
pub struct WheelDescription {
    /// Name; the road input is `u_{name}`.
    pub name: String,
    /// The point the tyre carries.
    pub point: PointDescription,
    /// `left` or `right`.
    pub track: Track,
    /// Contact patch position, m (x forward).
    pub x_m: f64,
    /// Tyre stiffness, N/m.
    pub tyre_stiffness_n_per_m: f64,
    /// Tyre damping, N·s/m (0 when not given).
    #[serde(default)]
    pub tyre_damping_n_s_per_m: f64,
}

/// What an output measures, as a description names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(
    rename_all = "lowercase",
    expecting = "`displacement`, `velocity`, `acceleration` (a point), `deflection` or `force` (an element)"
)]
pub enum MeasureName {
    /// Displacement.
    Displacement,
    /// Velocity.
    Velocity,
    /// Acceleration.
    Acceleration,
    /// Deflection.
    Deflection,
    /// Force.
    Force,
}

/// An `[[outputs]]` entry: a point's motion or an element's deflection or force.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "an `[[outputs]]` table (`name`, `point` or `element`, `quantity`)",
    deny_unknown_fields
)]
pub struct OutputDescription {
    /// Base name; the unit is appended (`seat_acc` → `seat_acc_m_s2`).
    pub name: String,
    /// A point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<PointDescription>,
    /// A spring, damper or wheel.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub element: Option<String>,
    /// What it measures.
    pub quantity: MeasureName,
}

/// A general model: named parts (see `docs/models.md`).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a general model (`model = \"general\"`, `[[bodies]]`, `[[point_masses]]`, `[[points]]`, `[[springs]]`, `[[dampers]]`, `[[wheels]]`, `[[outputs]]`)",
    deny_unknown_fields
)]
pub struct GeneralDescription {
    /// `general`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// Rigid bodies.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<BodyDescription>,
    /// Point masses.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub point_masses: Vec<PointMassDescription>,
    /// Named body points.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<NamedPointDescription>,
    /// Springs.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub springs: Vec<SpringDescription>,
    /// Dampers.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dampers: Vec<DamperDescription>,
    /// Wheels.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wheels: Vec<WheelDescription>,
    /// Outputs.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub outputs: Vec<OutputDescription>,
    /// Lateral distance of the tracks, m (needed when wheels run in both).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track_width_m: Option<f64>,
}

impl GeneralDescription {
    /// The model the description names, not yet checked.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a `model` other than `general`, or an output with both
    /// or neither of `point` and `element` (`outputs[i]`).
    pub fn model(&self) -> Result<GeneralModel> {
        tag(&self.model, "general")?;
        let bodies = self
            .bodies
            .iter()
            .map(|b| {
                let dofs = match &b.dofs {
                    None => BodyDofs::ALL,
                    Some(list) => BodyDofs {
                        heave: list.contains(&BodyDofName::Heave),
                        roll: list.contains(&BodyDofName::Roll),
                        pitch: list.contains(&BodyDofName::Pitch),
                    },
                };
                RigidBody {
                    name: b.name.clone(),
                    mass_kg: b.mass_kg,
                    roll_inertia_kg_m2: b.roll_inertia_kg_m2.unwrap_or(0.0),
                    pitch_inertia_kg_m2: b.pitch_inertia_kg_m2.unwrap_or(0.0),
                    x_m: b.x_m,
                    y_m: b.y_m,
                    dofs,
                    payloads: b
                        .payloads
                        .iter()
                        .map(|p| Payload {
                            name: p.name.clone(),
                            mass_kg: p.mass_kg,
                            x_m: p.x_m,
                            y_m: p.y_m,
                        })
                        .collect(),
                }
            })
            .collect();
        let outputs = self
            .outputs
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let of = match (&o.point, &o.element) {
                    (Some(p), None) => OutputOf::Point(p.resolve()),
                    (None, Some(e)) => OutputOf::Element(e.clone()),
                    _ => {
                        return Err(Error::invalid(
                            format!("outputs[{i}]"),
                            format!(
                                "output `{}`: give one of `point` (a point's motion) and `element` (a spring's, damper's or wheel's deflection or force)",
                                o.name
                            ),
                        ))
                    }
                };
                let measure = match o.quantity {
                    MeasureName::Displacement => Measure::Displacement,
                    MeasureName::Velocity => Measure::Velocity,
                    MeasureName::Acceleration => Measure::Acceleration,
                    MeasureName::Deflection => Measure::Deflection,
                    MeasureName::Force => Measure::Force,
                };
                Ok(Output {
                    name: o.name.clone(),
                    of,
                    measure,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(GeneralModel {
            bodies,
            point_masses: self
                .point_masses
                .iter()
                .map(|m| PointMass {
                    name: m.name.clone(),
                    mass_kg: m.mass_kg,
                })
                .collect(),
            points: self
                .points
                .iter()
                .map(|p| NamedPoint {
                    name: p.name.clone(),
                    body: p.body.clone(),
                    x_m: p.x_m,
                    y_m: p.y_m,
                })
                .collect(),
            springs: self
                .springs
                .iter()
                .map(|s| Connection {
                    name: s.name.clone(),
                    from: s.from.resolve(),
                    to: s.to.resolve(),
                    stiffness_n_per_m: s.stiffness_n_per_m,
                    damping_n_s_per_m: s.damping_n_s_per_m,
                })
                .collect(),
            dampers: self
                .dampers
                .iter()
                .map(|d| Connection {
                    name: d.name.clone(),
                    from: d.from.resolve(),
                    to: d.to.resolve(),
                    stiffness_n_per_m: 0.0,
                    damping_n_s_per_m: d.damping_n_s_per_m,
                })
                .collect(),
            wheels: self
                .wheels
                .iter()
                .map(|w| Wheel {
                    name: w.name.clone(),
                    point: w.point.resolve(),
                    track: w.track,
                    x_m: w.x_m,
                    tyre_stiffness_n_per_m: w.tyre_stiffness_n_per_m,
                    tyre_damping_n_s_per_m: w.tyre_damping_n_s_per_m,
                })
                .collect(),
            outputs,
            track_width_m: self.track_width_m,
        })
    }

    /// The general model, checked: it builds, its outputs build, and its springs hold every DoF.
    ///
    /// # Errors
    ///
    /// As [`GeneralDescription::model`] and [`GeneralModel::quantities`]; a stiffness matrix
    /// that is singular (under `springs`).
    pub fn resolve(&self) -> Result<GeneralModel> {
        let model = self.model()?;
        let linear = model.linear_model()?;
        model.quantities()?;
        check_solvable(&linear, "springs")?;
        Ok(model)
    }
}

/// Resolves a description of one of [`MODEL_NAMES`] already parsed into its type.
///
/// # Errors
///
/// As the description's `resolve`.
pub fn resolve_family(description: &FamilyDescription) -> Result<Family> {
    match description {
        FamilyDescription::QuarterCar(d) => d.resolve().map(Family::QuarterCar),
        FamilyDescription::HalfCar(d) => d.resolve().map(Family::HalfCar),
        FamilyDescription::General(d) => d.resolve().map(Family::General),
    }
}

/// A quarter-car, half-car or general description; the front end picks the variant from the
/// table's `model` key and parses the table into it, so that its own parser's positions stay
/// with every value.
#[derive(Debug, Clone, PartialEq)]
pub enum FamilyDescription {
    /// `model = "quarter-car"`.
    QuarterCar(QuarterCarDescription),
    /// `model = "half-car"`.
    HalfCar(HalfCarDescription),
    /// `model = "general"`.
    General(GeneralDescription),
}

/// Whether `model` names one of this module's families, with the list for a message.
pub fn is_family(model: &str) -> bool {
    MODEL_NAMES.contains(&model)
}
