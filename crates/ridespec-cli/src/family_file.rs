//! Reading a vehicle file that describes a quarter car, a half car or a general model
//! (docs/models.md): the file's `model` key (top level, or in its `[vehicle]` table) selects the
//! description, which is parsed with the file's positions so that an error names the file,
//! line, column and key. The command line and the Python package (which compiles this file in)
//! read such files here.

use crate::config::{self, Located};
use crate::error::UserError;
use ridespec::description::{
    is_family, resolve_family, FamilyDescription, GeneralDescription, HalfCarDescription,
    QuarterCarDescription,
};
use ridespec::model::Family;
use serde::Deserialize;
use std::path::Path;

/// Where a file's `model` key is: its table's prefix (`vehicle.` or empty) and its value.
pub(crate) fn model_key(table: &toml::Table) -> Option<(&'static str, String)> {
    match table.get("vehicle") {
        Some(toml::Value::Table(v)) => v
            .get("model")
            .and_then(|m| m.as_str())
            .map(|m| ("vehicle.", m.to_string())),
        _ => table
            .get("model")
            .and_then(|m| m.as_str())
            .map(|m| ("", m.to_string())),
    }
}

/// A document with a `[vehicle]` table; its other keys are not read here.
#[derive(Deserialize)]
struct WithVehicle<T> {
    vehicle: T,
}

fn parse<T: for<'de> Deserialize<'de>>(
    doc: &Located,
    text: &str,
    in_vehicle: bool,
) -> Result<T, UserError> {
    if in_vehicle {
        toml::from_str::<WithVehicle<T>>(text)
            .map(|w| w.vehicle)
            .map_err(|e| doc.serde_error(&e))
    } else {
        toml::from_str::<T>(text).map_err(|e| doc.serde_error(&e))
    }
}

/// The family a vehicle file describes, or `None` when its `model` key does not select one of
/// `quarter-car`, `half-car`, `general` (a full-car file).
pub(crate) fn load_family(path: &Path) -> Result<Option<Family>, UserError> {
    let text = config::read_text(path)?;
    let doc = Located::new(path, &text);
    let Ok(table) = toml::from_str::<toml::Table>(&text) else {
        // A syntax error: the full-car loader reports it where it is.
        return Ok(None);
    };
    let Some((prefix, model)) = model_key(&table) else {
        return Ok(None);
    };
    if !is_family(&model) {
        return Ok(None);
    }
    let inside = !prefix.is_empty();
    let description = match model.as_str() {
        "quarter-car" => {
            FamilyDescription::QuarterCar(parse::<QuarterCarDescription>(&doc, &text, inside)?)
        }
        "half-car" => FamilyDescription::HalfCar(parse::<HalfCarDescription>(&doc, &text, inside)?),
        _ => FamilyDescription::General(parse::<GeneralDescription>(&doc, &text, inside)?),
    };
    resolve_family(&description).map(Some).map_err(|e| match e {
        ridespec::Error::InvalidParameter { key, reason } => {
            doc.key_error(&format!("{prefix}{key}"), &reason)
        }
        other => doc.lib_error(other),
    })
}
