//! The quarter car, the half car and the general model on the single-vehicle commands
//! (`modes`, `frf`, `static`, `simulate`): `--vehicle quarter-car|half-car`, or a vehicle file
//! whose `model` key (top level, or in its `[vehicle]` table) selects one of them
//! (docs/models.md). Anything else is the full-car family's, as before. A study file whose
//! `[vehicle]` table selects one of them runs `ridespec study` and `ridespec map` on it
//! ([`family_study`]).

use crate::args::VehicleArgs;
use crate::config::{self, Located, ProfileInfo, StudySource};
use crate::error::UserError;
pub(crate) use crate::family_file::{load_family, model_key};
use ridespec::description::{is_family, StudyDescription};
use ridespec::model::full_car::outputs::BodyPoint;
use ridespec::model::{Family, Formulation, FullCar, LinearModel, OutputRow};
use ridespec::road::RoadSpectrum;
use ridespec::sim::QuasiStationary;
use ridespec::study::Study;
use serde::Deserialize;
use std::path::Path;

/// A vehicle of one of the families beside the full car, built.
pub(crate) struct Other {
    /// The model's family and parameters.
    pub family: Family,
    /// Its linear model.
    pub model: LinearModel,
    /// "quarter-car model `quarter-car` (2 DoF, 1 road input)", for titles.
    pub label: String,
}

/// The vehicle of `--vehicle`, `--battery` and `--formulation` when it is a quarter car, a half
/// car or a general model; `None` for the full-car family.
pub(crate) fn other_vehicle(args: &VehicleArgs) -> Result<Option<Other>, UserError> {
    let arg = &args.vehicle;
    let family = if Path::new(arg).exists() {
        load_family(Path::new(arg))?
    } else {
        Family::preset(arg)
    };
    let Some(mut family) = family else {
        return Ok(None);
    };
    let kind = family.kind();
    if args.formulation != Formulation::Consistent {
        return Err(UserError(format!(
            "--formulation {}: the paper's printed equations are those of its full car; the {kind} model has the consistent equations only",
            args.formulation.name()
        )));
    }
    if let Some((e, f)) = args.battery {
        match &mut family {
            Family::HalfCar(h) if f == 0.0 => h.battery_e_m = e,
            Family::HalfCar(_) => {
                return Err(UserError(format!(
                    "--battery {e},{f}: the half car's battery sits on its centre line; give F = 0"
                )))
            }
            _ => {
                return Err(UserError(format!(
                    "--battery: the {kind} model has no battery to move (a general model's payloads are in its file)"
                )))
            }
        }
    }
    let model = family.linear_model()?;
    let plural = |n: usize, one: &str| {
        if n == 1 {
            format!("1 {one}")
        } else {
            format!("{n} {one}s")
        }
    };
    let label = format!(
        "{kind} model `{arg}` ({} DoF, {})",
        model.n_dofs(),
        plural(model.n_inputs(), "road input")
    );
    Ok(Some(Other {
        family,
        model,
        label,
    }))
}

/// The study of a study file whose `[vehicle]` table selects a quarter car, a half car or a
/// general model (`model = "quarter-car" | "half-car" | "general"`, docs/models.md#studies):
/// the vehicle parsed from that table, the rest of the file as any study's, both with their
/// positions in the file. `None` for any other study (`paper`, a full-car file). A vehicle
/// file (the `model` key at its top level) is refused: a study needs a study file.
pub(crate) fn family_study(
    arg: &str,
    command: &str,
) -> Result<Option<(Study, StudySource, Option<ProfileInfo>)>, UserError> {
    let path = Path::new(arg);
    if !path.is_file() {
        return Ok(None);
    }
    let text = config::read_text(path)?;
    let Ok(table) = toml::from_str::<toml::Table>(&text) else {
        // A syntax error: the study loader reports it where it is.
        return Ok(None);
    };
    let doc = Located::new(path, &text);
    match model_key(&table) {
        Some(("vehicle.", model)) if is_family(&model) => {}
        Some((_, model)) if is_family(&model) => {
            return Err(doc.key_error(
                "model",
                &format!(
                    "this is a `{model}` vehicle file; `ridespec {command}` takes a study file \
                     with the vehicle in its `[vehicle]` table (examples/models/*_study.toml, \
                     docs/models.md#studies)"
                ),
            ))
        }
        _ => return Ok(None),
    }
    let Some(family) = load_family(path)? else {
        return Ok(None);
    };
    let description = without_vehicle(&doc, &text)?;
    let (mut study, profile) =
        config::study_from_description(path, &text, &description, |d, name, p| {
            d.resolve_family(name, p, family)
        })?;
    config::printable_names(&mut study);
    Ok(Some((
        study,
        StudySource::File(path.to_path_buf()),
        profile,
    )))
}

/// A family study file's description without its `[vehicle]` table (the model's, read by
/// [`load_family`]), its values keeping their positions in the whole text.
fn without_vehicle(doc: &Located, text: &str) -> Result<StudyDescription, UserError> {
    let mut root = toml::de::DeTable::parse(text).map_err(|e| doc.serde_error(&e))?;
    root.get_mut().remove("vehicle");
    StudyDescription::deserialize(toml::de::Deserializer::from(root))
        .map_err(|e| doc.serde_error(&e))
}

/// [`config::map_description`] of a family study file (its `[map]` and `[road]` tables), `None`
/// for any other study.
pub(crate) fn family_map_description(
    arg: &str,
) -> Result<Option<(std::path::PathBuf, String, StudyDescription)>, UserError> {
    let path = Path::new(arg);
    if !path.is_file() {
        return Ok(None);
    }
    let text = config::read_text(path)?;
    let Ok(table) = toml::from_str::<toml::Table>(&text) else {
        return Ok(None);
    };
    if !matches!(model_key(&table), Some(("vehicle.", m)) if is_family(&m)) {
        return Ok(None);
    }
    let description = without_vehicle(&Located::new(path, &text), &text)?;
    Ok(Some((path.to_path_buf(), text, description)))
}

/// The DoF names of a family study's model, and which are rotations.
pub(crate) fn family_dofs(family: &Family) -> Result<Vec<(String, bool)>, UserError> {
    let model = family.linear_model()?;
    Ok(model
        .dofs
        .iter()
        .map(|d| {
            (
                d.name.clone(),
                d.kind.unit() == ridespec::model::Unit::Radian,
            )
        })
        .collect())
}

/// The vehicle of `ridespec simulate`: the full car with its catalogue, or another family with
/// its standard quantities.
pub(crate) struct SimVehicle {
    /// The linear model.
    pub model: LinearModel,
    /// The quantities written, in order.
    pub rows: Vec<OutputRow>,
    /// Track distance for the road's coherence; `None` when every input runs in one track.
    pub track_width_m: Option<f64>,
    formulation: Formulation,
    /// The full car and its body points, for its own spectral estimate.
    car: Option<(FullCar, Vec<BodyPoint>)>,
    kind: &'static str,
}

impl SimVehicle {
    /// The vehicle of `--vehicle`, `--battery`, `--formulation`; the full car's quantities
    /// include the body points `points`.
    pub fn new(args: &VehicleArgs, points: &[BodyPoint]) -> Result<SimVehicle, UserError> {
        if let Some(o) = other_vehicle(args)? {
            let rows = o.family.quantities()?;
            return Ok(SimVehicle {
                track_width_m: o.family.track_width_m(),
                model: o.model,
                rows,
                formulation: args.formulation,
                car: None,
                kind: o.family.kind(),
            });
        }
        let (car, model) = super::vehicle_of(args)?;
        let static_q = ridespec::statics::static_equilibrium(&model)?;
        let rows = ridespec::model::full_car::outputs::catalogue(&car, &static_q, points);
        Ok(SimVehicle {
            track_width_m: Some(car.track_width_m()),
            model,
            rows,
            formulation: args.formulation,
            car: Some((car, points.to_vec())),
            kind: "full-car",
        })
    }

    /// The spectral RMS of every quantity at `speeds`, `[speed][quantity]`.
    pub fn spectral_rms(
        &self,
        road: &RoadSpectrum,
        speeds: &[f64],
    ) -> Result<Vec<Vec<f64>>, ridespec::Error> {
        match &self.car {
            Some((car, points)) => {
                ridespec::sim::spectral_rms(car, self.formulation, road, points, speeds)
            }
            None => ridespec::sim::spectral_rms_of(
                &self.model,
                self.formulation,
                road,
                &self.rows,
                speeds,
            ),
        }
    }

    /// The quasi-stationary estimate over `range` on `n` speeds.
    pub fn quasi_stationary(
        &self,
        road: &RoadSpectrum,
        range: (f64, f64),
        n: usize,
    ) -> Result<QuasiStationary, ridespec::Error> {
        match &self.car {
            Some((car, points)) => {
                QuasiStationary::new(car, self.formulation, road, points, range, n)
            }
            None => QuasiStationary::of(&self.model, self.formulation, road, &self.rows, range, n),
        }
    }

    /// The model's family: `full-car`, `quarter-car`, `half-car`, `general`.
    pub fn kind(&self) -> &'static str {
        self.kind
    }

    /// The battery for simulate.json: the full car's, else null.
    pub fn battery_json(&self) -> serde_json::Value {
        match &self.car {
            Some((car, _)) => serde_json::json!({
                "e_m": car.battery.e_m, "f_m": car.battery.f_m, "mass_kg": car.battery.mass_kg
            }),
            None => serde_json::Value::Null,
        }
    }
}
