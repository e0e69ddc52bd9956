//! A study as a user describes it: every part optional, the paper's study filling in the rest.

use super::fatigue::FatigueDescription;
use super::map::MapDescription;
use super::road::{MeasuredProfile, ProfileSource, RoadDescription};
use super::vehicle::VehicleDescription;
use super::within;
use crate::error::{Error, Result};
use crate::frf::GridSpec;
use crate::model::full_car::outputs::{self, BodyPoint};
use crate::model::{Family, Formulation, FullCar};
use crate::road::welch::RoadPsd;
use crate::study::{
    battery_comfort_index_for, paper_cases, paper_index, Aggregation, Case, FamilyVehicle,
    IndexSet, Study, DEFAULT_REPORT_SPEEDS_MPS,
};

/// A study file's content. What is left out is the paper study's: the `paper-ev` vehicle, the
/// nine battery cases, 1…46 m/s, ISO 8608 class A, the default grid, the paper and
/// battery-comfort indices, the seat point.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a study: keys such as `name` and tables such as `[vehicle]`, `[road]`, `[[cases]]`",
    deny_unknown_fields
)]
pub struct StudyDescription {
    /// A name for reports (the caller's default when not given).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Which equations to use.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub formulation: Option<Formulation>,
    /// The vehicle (default `paper-ev`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<VehicleDescription>,
    /// The battery cases.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cases: Option<Vec<Case>>,
    /// The speed sweep and the report speeds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speeds: Option<SpeedsDescription>,
    /// The road.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub road: Option<RoadDescription>,
    /// The frequency grid.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grid: Option<GridSpec>,
    /// The RMS integration band.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub integration: Option<IntegrationDescription>,
    /// The vibration indices.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub index: Option<IndexDescription>,
    /// Quantities to compute besides those of the index sets; `["all"]` for every standard
    /// quantity.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outputs: Option<Vec<String>>,
    /// Body points whose vertical motion is reported (default the driver seat).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub points: Option<Vec<BodyPoint>>,
    /// The design-space map of battery positions (used by a map, ignored by a study).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub map: Option<MapDescription>,
    /// Spectral fatigue (`fatigue.csv` of a study; resolved by
    /// [`FatigueDescription::resolve`], not by [`StudyDescription::resolve`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fatigue: Option<FatigueDescription>,
    /// Allow battery positions outside the body footprint (beyond the axles or the wheel
    /// tracks); default false, and such a position is an error naming `e_m` or `f_m`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub allow_outside_footprint: Option<bool>,
    /// The payload a general model's cases move (default `battery`); only for a study whose
    /// vehicle is a general model ([`StudyDescription::resolve_family`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub moves: Option<String>,
}

/// The `[speeds]` table: either `list_mps`, or `from_mps` and `to_mps` with an optional
/// `step_mps` (default 1); and the report speeds (default those of 3, 10, 18, 27, 40 m/s that
/// are in the sweep).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a `[speeds]` table (`list_mps`, or `from_mps` and `to_mps`)",
    deny_unknown_fields
)]
pub struct SpeedsDescription {
    /// First speed of a range, m/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub from_mps: Option<f64>,
    /// Last speed of a range, m/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub to_mps: Option<f64>,
    /// Step of a range, m/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step_mps: Option<f64>,
    /// The speeds, m/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub list_mps: Option<Vec<f64>>,
    /// Speeds at which response PSDs are reported, m/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub report_mps: Option<Vec<f64>>,
}

/// The `[integration]` table.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "an `[integration]` table (`band_hz`)",
    deny_unknown_fields
)]
pub struct IntegrationDescription {
    /// RMS integration band `[f_lo, f_hi]`, Hz (default the whole grid).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub band_hz: Option<[f64; 2]>,
}

/// The `[index]` table.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "an `[index]` table (`aggregation`, `speed_weights`, `[[index.sets]]`)",
    deny_unknown_fields
)]
pub struct IndexDescription {
    /// The aggregation over speeds that defines the headline index.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aggregation: Option<Aggregation>,
    /// Speed-distribution weights, one per speed, for the weighted mean.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_weights: Option<Vec<f64>>,
    /// The index sets; the first is the headline.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sets: Option<Vec<IndexSet>>,
}

impl StudyDescription {
    /// The profile file the road is measured on, if it names one, for the caller to load and
    /// pass to [`StudyDescription::resolve`].
    ///
    /// # Errors
    /// Every error [`StudyDescription::resolve`] would report before it needs the profile (the
    /// vehicle's, the speeds', the road's choice of a profile and its channels), so that a
    /// caller that asks first and loads second reports the same first error.
    pub fn profile_source(&self) -> Result<Option<ProfileSource<'_>>> {
        self.vehicle_and_speeds()?;
        match &self.road {
            Some(road) => road.profile_source(),
            None => Ok(None),
        }
    }

    /// The study, named `default_name` unless the description names it, and the Welch estimate
    /// of its road when that is measured on a profile. `profile` is the profile that
    /// [`StudyDescription::profile_source`] names, loaded by the caller.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] with the dotted key of the value at fault: the vehicle's
    /// keys under `vehicle.` ([`VehicleDescription::resolve`]), `speeds` or `speeds.*` for a
    /// speed sweep that cannot be built, the road's ([`RoadDescription::resolve`],
    /// [`RoadDescription::resolve_measured`]), `road.profile` when the road names a profile
    /// and none is given or the other way round, then [`Study::validate`]'s (`cases[2].e_m`,
    /// `speeds.report_mps`, ...).
    pub fn resolve(
        &self,
        default_name: &str,
        profile: Option<&MeasuredProfile>,
    ) -> Result<(Study, Option<RoadPsd>)> {
        let (vehicle, _) = self.vehicle_and_speeds()?;
        if self.moves.is_some() {
            return Err(Error::invalid(
                "moves",
                "`moves` names the payload a general model's cases move; the full car's cases \
                 move its battery",
            ));
        }
        let width = vehicle.track_width_m();
        let (study, estimate) = self.build(default_name, profile, vehicle, width)?;
        study.validate()?;
        Ok((study, estimate))
    }

    /// The study of a quarter car, a half car or a general model (docs/models.md#studies),
    /// `family` being the vehicle that the caller resolved from the file's `[vehicle]` table
    /// (which this description then leaves out: `vehicle` must be `None`). What is left out is
    /// the model's: its default cases and index sets ([`FamilyVehicle::default_cases`],
    /// [`FamilyVehicle::default_index_sets`]), no study points; the road's coherence is the
    /// isotropic one over the model's `track_width_m` when its wheels run in both tracks, and
    /// `identical` (it does not enter) when they run in one, unless the road names one.
    ///
    /// # Errors
    /// As [`StudyDescription::resolve`]; `vehicle` when the description has a vehicle table,
    /// `points` when it has study points, `vehicle.track_width_m` for a general model with
    /// wheels in both tracks and no track width, and [`FamilyVehicle::check_case`]'s.
    pub fn resolve_family(
        &self,
        default_name: &str,
        profile: Option<&MeasuredProfile>,
        family: Family,
    ) -> Result<(Study, Option<RoadPsd>)> {
        if self.vehicle.is_some() {
            return Err(Error::invalid(
                "vehicle",
                "the vehicle of a family study is resolved by the caller",
            ));
        }
        if self.points.is_some() {
            return Err(Error::invalid(
                "points",
                format!(
                    "study points are body points of the full car; the {} model names its \
                     outputs in its own description",
                    family.kind()
                ),
            ));
        }
        let one_track = {
            let model = family.linear_model().map_err(|e| within("vehicle", e))?;
            let first = model.inputs.first().map(|i| i.track);
            model.inputs.iter().all(|i| Some(i.track) == first)
        };
        let width =
            match (family.track_width_m(), one_track) {
                (Some(w), _) => w,
                (None, true) => FullCar::paper_ev().track_width_m(),
                (None, false) => return Err(Error::invalid(
                    "vehicle.track_width_m",
                    "the model's wheels run in both tracks: give `track_width_m` for the road's \
                     left/right coherence",
                )),
            };
        // The full car in `Study::vehicle` is not used; its track width is the model's, for the
        // road's coherence wherever the road is resolved again (a map's road mix).
        let mut placeholder = FullCar::paper_ev();
        placeholder.c_m = width / 2.0;
        placeholder.d_m = width / 2.0;
        let (mut study, estimate) = self.build(default_name, profile, placeholder, width)?;
        let vehicle = FamilyVehicle {
            model: family,
            moves: self.moves.clone(),
        };
        if self.cases.is_none() {
            study.cases = vehicle.default_cases();
        }
        if self.index.as_ref().and_then(|i| i.sets.as_ref()).is_none() {
            study.index_sets = vehicle.default_index_sets()?;
        }
        let road_coherence = self.road.as_ref().and_then(|r| r.coherence.as_ref());
        if one_track && road_coherence.is_none() {
            study.road.coherence = crate::road::Coherence::Identical;
        }
        study.points = Vec::new();
        study.family = Some(vehicle);
        study.validate()?;
        Ok((study, estimate))
    }

    /// The study before it is checked, on `vehicle`, its road's coherence over `track_width_m`.
    fn build(
        &self,
        default_name: &str,
        profile: Option<&MeasuredProfile>,
        vehicle: FullCar,
        track_width_m: f64,
    ) -> Result<(Study, Option<RoadPsd>)> {
        let (speeds, report) = self.speeds()?;
        let cases = self.cases.clone().unwrap_or_else(paper_cases);
        let default_road = RoadDescription::default();
        let road_desc = self.road.as_ref().unwrap_or(&default_road);
        let (road, estimate) = match (&road_desc.profile, profile) {
            (Some(_), Some(m)) => {
                let (r, est) = road_desc.resolve_measured(m, track_width_m)?;
                (r, Some(est))
            }
            (None, None) => (road_desc.resolve(track_width_m)?, None),
            (Some(file), None) => {
                return Err(Error::invalid(
                    "road.profile",
                    format!("the profile `{file}` was not given to resolve the study with"),
                ))
            }
            (None, Some(m)) => {
                return Err(Error::invalid(
                    "road.profile",
                    format!("the profile {} was given, but the road names none", m.name),
                ))
            }
        };
        let index = self.index.as_ref();
        let default_sets = vec![paper_index(), battery_comfort_index_for(&vehicle)];
        let study = Study {
            name: self
                .name
                .clone()
                .unwrap_or_else(|| default_name.to_string()),
            vehicle,
            cases,
            speeds_mps: speeds,
            report_speeds_mps: report,
            speed_weights: index.and_then(|i| i.speed_weights.clone()),
            road,
            grid: self.grid.unwrap_or_default(),
            integration_band_hz: self
                .integration
                .as_ref()
                .and_then(|i| i.band_hz)
                .map(|b| (b[0], b[1])),
            formulation: self.formulation.unwrap_or_default(),
            aggregation: index.and_then(|i| i.aggregation).unwrap_or_default(),
            outputs: match &self.outputs {
                None => Some(Vec::new()),
                Some(list) if list.iter().any(|n| n == "all") => None,
                Some(list) => Some(list.clone()),
            },
            points: self
                .points
                .clone()
                .unwrap_or_else(|| vec![outputs::default_seat()]),
            index_sets: index.and_then(|i| i.sets.clone()).unwrap_or(default_sets),
            allow_outside_footprint: self.allow_outside_footprint.unwrap_or(false),
            family: None,
        };
        Ok((study, estimate))
    }

    /// The vehicle, then the sweep and report speeds: what is resolved before the road.
    fn vehicle_and_speeds(&self) -> Result<(FullCar, Speeds)> {
        let vehicle = match &self.vehicle {
            Some(v) => v.resolve().map_err(|e| within("vehicle", e))?,
            None => FullCar::paper_ev(),
        };
        Ok((vehicle, self.speeds()?))
    }

    /// The sweep and report speeds.
    fn speeds(&self) -> Result<Speeds> {
        match &self.speeds {
            None => Ok((
                (1..=46).map(f64::from).collect(),
                DEFAULT_REPORT_SPEEDS_MPS.to_vec(),
            )),
            Some(s) => s.resolve(),
        }
    }
}

/// The speeds of a sweep and the report speeds, m/s.
type Speeds = (Vec<f64>, Vec<f64>);

impl SpeedsDescription {
    /// The sweep and the report speeds.
    fn resolve(&self) -> Result<Speeds> {
        let list = match (&self.list_mps, self.from_mps, self.to_mps, self.step_mps) {
            (Some(l), None, None, None) => l.clone(),
            (None, Some(a), Some(b), step) => speed_range(a, b, step.unwrap_or(1.0))?,
            (None, None, None, None) => (1..=46).map(f64::from).collect(),
            _ => return Err(Error::invalid(
                "speeds",
                "give either `list_mps`, or `from_mps` and `to_mps` (with an optional `step_mps`)",
            )),
        };
        let report = self.report_mps.clone().unwrap_or_else(|| {
            DEFAULT_REPORT_SPEEDS_MPS
                .iter()
                .copied()
                .filter(|v| list.iter().any(|s| (s - v).abs() < 1e-9))
                .collect()
        });
        Ok((list, report))
    }
}

/// `from`, `from + step`, … up to `to` (within 1e-9 steps).
fn speed_range(from: f64, to: f64, step: f64) -> Result<Vec<f64>> {
    for (k, v) in [
        ("speeds.from_mps", from),
        ("speeds.to_mps", to),
        ("speeds.step_mps", step),
    ] {
        if !v.is_finite() || v <= 0.0 {
            return Err(Error::invalid(
                k,
                format!("must be a finite speed above 0, got {v}"),
            ));
        }
    }
    if to < from {
        return Err(Error::invalid(
            "speeds.to_mps",
            format!("the last speed {to} m/s is below the first {from} m/s"),
        ));
    }
    let n = ((to - from) / step + 1e-9).floor() as usize + 1;
    if n > 100_000 {
        return Err(Error::invalid(
            "speeds.step_mps",
            format!("{n} speeds is too many; use a larger step"),
        ));
    }
    Ok((0..n).map(|i| from + i as f64 * step).collect())
}
