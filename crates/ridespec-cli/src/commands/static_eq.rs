//! `ridespec static`: the static equilibrium δ = K⁻¹W of one vehicle.

use super::{describe, emit, vehicle_of};
use crate::args::{Quiet, VehicleArgs};
use crate::error::UserError;
use crate::table::Table;
use ridespec::conventions::Corner;

/// The examples of `ridespec static --help`.
pub(crate) const AFTER_HELP: &str = "\
Examples:
  ridespec static
  ridespec static --battery -0.3,0.2
  ridespec static --vehicle paper-ev-mounted     with the mounts' static forces
  ridespec static --vehicle half-car --battery 0.5,0";

/// The flags of `ridespec static`.
#[derive(clap::Args)]
pub(crate) struct StaticArgs {
    #[command(flatten)]
    vehicle: VehicleArgs,
    #[command(flatten)]
    quiet: Quiet,
}

/// `ridespec static`.
pub(crate) fn run(a: &StaticArgs) -> Result<(), UserError> {
    let args = &a.vehicle;
    if let Some(other) = super::models::other_vehicle(args)? {
        let q = ridespec::statics::static_equilibrium(&other.model)?;
        let mut t = Table::new(&["DoF", "value", "unit"], &[true, false, true]);
        for (d, v) in other.model.dofs.iter().zip(&q) {
            let (value, unit) = match d.kind {
                ridespec::model::DofKind::Translation => (format!("{:.3}", v * 1e3), "mm"),
                ridespec::model::DofKind::Rotation => (format!("{:.4}", v.to_degrees()), "deg"),
            };
            t.row(vec![d.name.clone(), value, unit.into()]);
        }
        if !a.quiet.quiet {
            emit(&format!(
                "Static equilibrium of {} (from the unloaded springs)\n\n{}",
                other.label,
                t.render()
            ));
        }
        return Ok(());
    }
    let (car, model) = vehicle_of(args)?;
    let q = ridespec::statics::static_equilibrium(&model)?;
    let mut t = Table::new(&["quantity", "value", "unit"], &[true, false, true]);
    t.row(vec![
        "heave".into(),
        format!("{:.3}", q[0] * 1e3),
        "mm".into(),
    ]);
    t.row(vec![
        "roll".into(),
        format!("{:.4}", q[1].to_degrees()),
        "deg".into(),
    ]);
    t.row(vec![
        "pitch".into(),
        format!("{:.4}", q[2].to_degrees()),
        "deg".into(),
    ]);
    for c in Corner::ALL {
        let i = c.index();
        t.row(vec![
            format!("wheel {} z{}", c.tag(), i + 1),
            format!("{:.3}", q[3 + i] * 1e3),
            "mm".into(),
        ]);
    }
    if let Some(p) = car.pack_index() {
        t.row(vec![
            "pack heave".into(),
            format!("{:.3}", q[p] * 1e3),
            "mm".into(),
        ]);
        for (k, name) in [(1, "pack roll"), (2, "pack pitch")] {
            t.row(vec![
                name.into(),
                format!("{:.4}", q[p + k].to_degrees()),
                "deg".into(),
            ]);
        }
    }
    if let Some(s) = car.seat_index() {
        t.row(vec![
            "seat mass".into(),
            format!("{:.3}", q[s] * 1e3),
            "mm".into(),
        ]);
    }
    for c in Corner::ALL {
        let i = c.index();
        t.row(vec![
            format!("tyre load {}", c.tag()),
            format!("{:.1}", -car.tyre_stiffness_n_per_m[i] * q[3 + i]),
            "N".into(),
        ]);
    }
    // Each mount's static deflection and force, tension positive: negative while it carries
    // the pack (static.csv has the same numbers in m and N).
    for l in ridespec::statics::mount_loads(&car, &q)? {
        t.row(vec![
            format!("mount deflection {}", l.name),
            format!("{:.3}", l.deflection_m * 1e3),
            "mm".into(),
        ]);
        t.row(vec![
            format!("mount force {}", l.name),
            format!("{:.1}", l.force_n),
            "N".into(),
        ]);
    }
    if a.quiet.quiet {
        return Ok(());
    }
    emit(&format!(
        "Static equilibrium δ = K⁻¹W of `{}` ({}), from the unloaded springs\n\n{}",
        args.vehicle,
        describe(&car, args.formulation),
        t.render()
    ));
    Ok(())
}
