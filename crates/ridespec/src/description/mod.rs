//! Descriptions: what a user writes to define a vehicle, a road and a study, before it is
//! resolved into the values the engines run on.
//!
//! A description is plain data with serde derives: any self-describing format loads it the same
//! way (a TOML file, a JSON document, a Python dict), and unknown keys are refused. Keys are
//! SI-named as in a study file (`body_mass_kg`, `band_cpm`, `list_mps`); every one is optional,
//! and resolving fills in the defaults (a vehicle preset, the paper's cases, speeds and road).
//!
//! Resolving checks every value and returns [`Error::InvalidParameter`](crate::Error) with the
//! dotted key of the offending value (`road.segment_m`, `vehicle.spring_n_per_m[2]`,
//! `cases[2].e_m`), so that a front end can point at it in whatever the user wrote.
//!
//! serde's type errors say what was expected in the file's vocabulary ("invalid type: integer
//! `3`, expected a `[vehicle]` table of vehicle parameters", the `expecting` of each type),
//! which a front end shows as it is.
//!
//! Descriptions never read files: a road measured on a profile names its file, and the caller
//! loads it and hands the [`Profile`](crate::road::Profile) in ([`MeasuredProfile`]).
//!
//! ```
//! use ridespec::description::StudyDescription;
//!
//! // The paper study on a class C road, as a JSON document or a Python dict would give it.
//! let text = r#"{"name": "class C", "road": {"iso8608_class": "C"}}"#;
//! let description: StudyDescription = serde_json::from_str(text)?;
//! let (study, _) = description.resolve("study", None)?;
//! assert_eq!((study.name.as_str(), study.cases.len()), ("class C", 9));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! - `vehicle`: [`VehicleDescription`], a preset and overrides, resolved into a
//!   [`FullCar`](crate::model::FullCar);
//! - `road`: [`RoadDescription`], a formula or a measured profile, resolved into a
//!   [`RoadSpectrum`](crate::road::RoadSpectrum);
//! - `study`: [`StudyDescription`], resolved into a [`Study`](crate::study::Study);
//! - a vehicle file's `model = "quarter-car" | "half-car" | "general"`: [`FamilyDescription`]
//!   ([`QuarterCarDescription`], [`HalfCarDescription`], [`GeneralDescription`]), resolved into
//!   a [`Family`](crate::model::Family) (`docs/models.md`);
//! - `map`: [`MapDescription`], the grid of battery positions, footprint and aggregation of a
//!   design-space map (`ridespec map`), which a study ignores;
//! - `fatigue`: [`FatigueDescription`], the S–N curves and methods of a study's spectral
//!   fatigue estimate, resolved into a [`FatigueSpec`](crate::fatigue::FatigueSpec).

mod fatigue;
mod general;
mod map;
mod road;
mod study;
mod vehicle;

pub use fatigue::{FatigueDescription, SnDescription};
pub use general::{
    is_family, resolve_family, BodyDescription, BodyDofName, DamperDescription, FamilyDescription,
    GeneralDescription, HalfCarDescription, MeasureName, NamedPointDescription, OutputDescription,
    PayloadDescription, PointDescription, PointMassDescription, QuarterCarDescription,
    SpringDescription, WheelDescription, MODEL_NAMES,
};
pub use map::{
    MapAggregation, MapDescription, MapRoadDescription, SpeedSource, SpeedTable, DRIVE_CYCLE_KEY,
    HISTOGRAM_KEY,
};
pub use road::{CoherenceDescription, MeasuredProfile, ProfileSource, RoadDescription};
pub use study::{IndexDescription, IntegrationDescription, SpeedsDescription, StudyDescription};
pub use vehicle::{BatteryDescription, SeatDescription, VehicleDescription};

use crate::error::Error;

/// The reason of an error, without its key: what a re-keyed error says.
fn reason_of(e: Error) -> String {
    match e {
        Error::InvalidParameter { reason, .. } => reason,
        other => other.to_string(),
    }
}

/// `e` with its key placed inside the table `table` (`spring_n_per_m` → `vehicle.spring_n_per_m`).
fn within(table: &str, e: Error) -> Error {
    match e {
        Error::InvalidParameter { key, reason } => Error::InvalidParameter {
            key: format!("{table}.{key}"),
            reason,
        },
        other => other,
    }
}
