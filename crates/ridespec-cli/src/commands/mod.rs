//! One module per command: its flags, its `--help` examples, and `run`, which resolves the flags
//! into library values, computes, and writes.

pub(crate) mod frf;
pub(crate) mod init;
pub(crate) mod map;
pub(crate) mod map_family;
pub(crate) mod models;
pub(crate) mod modes;
pub(crate) mod road;
pub(crate) mod simulate;
pub(crate) mod static_eq;
pub(crate) mod study;

use crate::args::VehicleArgs;
use crate::config;
use crate::error::UserError;
use ridespec::model::{Formulation, FullCar, LinearModel};
use std::io::Write;

/// Prints `warning: text` to standard error (not silenced by `--quiet`).
pub(crate) fn warn(text: &str) {
    eprintln!(
        "warning: {}",
        crate::error::printable_lines(text).trim_end()
    );
}

/// Prints to stdout; a closed pipe (`ridespec modes | head`) ends quietly.
/// Control characters other than line breaks (escape sequences from a case name, say) are
/// written as visible `\u{..}` escapes, so nothing a file holds can drive the terminal.
pub(crate) fn emit(text: &str) {
    let text = crate::error::printable_lines(text);
    let mut out = std::io::stdout().lock();
    if out
        .write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .is_err()
    {
        std::process::exit(0);
    }
}

/// The vehicle of `--vehicle` and `--battery`, and its model in `--formulation`.
pub(crate) fn vehicle_of(args: &VehicleArgs) -> Result<(FullCar, LinearModel), UserError> {
    let mut car = config::vehicle_arg(&args.vehicle)?;
    if let Some((e, f)) = args.battery {
        car = car.with_battery_at(e, f);
    }
    let model = car.linear_model(args.formulation)?;
    Ok((car, model))
}

/// "battery 300 kg at e = 0 m, f = 0 m; consistent formulation", for the table titles; a model
/// other than `full-car` and any payloads are named first.
fn describe(car: &FullCar, f: Formulation) -> String {
    let mut s = String::new();
    let model = car.model_name();
    if model != ridespec::model::ModelName::FullCar {
        s.push_str(&format!("model {model} ({} DoF); ", car.n_dofs()));
    }
    if !car.payloads.is_empty() {
        let total: f64 = car.payloads.iter().map(|p| p.mass_kg).sum();
        s.push_str(&format!(
            "{} payload(s), {total:.0} kg; ",
            car.payloads.len()
        ));
    }
    s.push_str(&format!(
        "battery {:.0} kg at e = {} m, f = {} m; {} formulation",
        car.battery.mass_kg,
        car.battery.e_m,
        car.battery.f_m,
        f.name()
    ));
    s
}
