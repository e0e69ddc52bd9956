//! `ridespec modes`: natural frequencies, damping ratios and mode shapes of one vehicle.

use super::{describe, emit, vehicle_of};
use crate::args::{Quiet, VehicleArgs};
use crate::error::UserError;
use crate::table::Table;

/// The examples of `ridespec modes --help`.
pub(crate) const AFTER_HELP: &str = "\
Examples:
  ridespec modes
  ridespec modes --battery 0.3,-0.2 --charpoly
  ridespec modes --vehicle my_study.toml --formulation paper-as-printed
  ridespec modes --vehicle paper-ev-mounted      the battery on mounts: 10 DoF
  ridespec modes --vehicle half-car
  ridespec modes --vehicle examples/models/full_car.toml";

/// The flags of `ridespec modes`.
#[derive(clap::Args)]
pub(crate) struct ModesArgs {
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Also print the monic characteristic polynomial (paper Eq. 14).
    #[arg(long)]
    charpoly: bool,
    /// Also print the normalised mode shapes.
    #[arg(long)]
    shapes: bool,
    #[command(flatten)]
    quiet: Quiet,
}

/// `ridespec modes`.
pub(crate) fn run(a: &ModesArgs) -> Result<(), UserError> {
    let args = &a.vehicle;
    let (title, model) = match super::models::other_vehicle(args)? {
        Some(other) => (other.label, other.model),
        None => {
            let (car, model) = vehicle_of(args)?;
            let what = describe(&car, args.formulation);
            (format!("`{}` ({what})", args.vehicle), model)
        }
    };
    let dof_names: Vec<&str> = model.dofs.iter().map(|d| d.name.as_str()).collect();
    let modal = ridespec::modal::modal_analysis(&model)?;
    let mut t = Table::new(
        &[
            "mode",
            "freq Hz",
            "omega rad/s",
            "damped Hz",
            "damping ratio",
            "dominant DoF",
            "energy share",
            "shape",
        ],
        &[false, false, false, false, false, true, false, true],
    );
    for (k, m) in modal.modes.iter().enumerate() {
        t.row(vec![
            format!("{}", k + 1),
            format!("{:.4}", m.freq_hz),
            format!("{:.3}", m.omega_rad_s),
            format!("{:.4}", m.damped_freq_hz),
            format!("{:.4}", m.damping_ratio),
            dof_names[m.dominant_dof].to_string(),
            format!("{:.0} %", 100.0 * m.dominant_share),
            m.shape_name.clone(),
        ]);
    }
    let mut s = format!("Modes of {title}\n\n");
    s.push_str(&t.render());
    if a.shapes {
        s.push_str("\nMode shapes (largest component = 1; magnitude and phase in degrees)\n\n");
        let mut header = vec!["mode".to_string()];
        header.extend(dof_names.iter().map(|d| d.to_string()));
        let hdr: Vec<&str> = header.iter().map(|h| h.as_str()).collect();
        let mut t = Table::new(&hdr, &vec![false; hdr.len()]);
        for (k, m) in modal.modes.iter().enumerate() {
            let mut row = vec![format!("{}", k + 1)];
            row.extend(
                m.shape
                    .iter()
                    .map(|v| format!("{:.3}∠{:.0}", v.norm(), v.arg().to_degrees())),
            );
            t.row(row);
        }
        s.push_str(&t.render());
    }
    if a.charpoly {
        s.push_str("\nCharacteristic polynomial det(s²M + sC + K)/det(M) (paper Eq. 14)\n\n");
        let deg = modal.charpoly.len() - 1;
        let mut t = Table::new(&["power", "coefficient"], &[false, false]);
        for (k, c) in modal.charpoly.iter().enumerate() {
            t.row(vec![format!("s^{}", deg - k), format!("{c:.6e}")]);
        }
        s.push_str(&t.render());
    }
    if !a.quiet.quiet {
        emit(&s);
    }
    Ok(())
}
