//! `ridespec frf`: the frequency response of heave, roll and pitch from each road input.

use super::{describe, emit, vehicle_of};
use crate::args::{Quiet, VehicleArgs};
use crate::error::UserError;
use crate::output;
use crate::table::{self, Table};
use ridespec::model::full_car::outputs;
use std::path::PathBuf;

/// The examples of `ridespec frf --help`.
pub(crate) const AFTER_HELP: &str = "\
Examples:
  ridespec frf
  ridespec frf --battery 0.3,0.2 --freqs 0.5,1,1.5,2,5,10,11
  ridespec frf --points 200 --out frf.csv
  ridespec frf --vehicle quarter-car --freqs 1,1.2,10";

/// The flags of `ridespec frf`.
#[derive(clap::Args)]
pub(crate) struct FrfArgs {
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Frequencies to print, Hz (comma-separated). Default: the natural frequencies and a few
    /// decades around them.
    #[arg(long, value_delimiter = ',')]
    freqs: Option<Vec<f64>>,
    /// Instead of printing, write a log-spaced FRF (0.01–200 Hz) with this many points to --out.
    #[arg(long, value_parser = crate::args::whole::<usize>)]
    points: Option<usize>,
    /// CSV file for --points.
    #[arg(long, short)]
    out: Option<PathBuf>,
    #[command(flatten)]
    quiet: Quiet,
}

/// `ridespec frf`.
pub(crate) fn run(a: &FrfArgs) -> Result<(), UserError> {
    let args = &a.vehicle;
    let (freqs, points, out) = (a.freqs.clone(), a.points, a.out.clone());
    let (title, model, rows) = match super::models::other_vehicle(args)? {
        Some(other) => (other.label, other.model, other.family.frf_rows()?),
        None => {
            let (car, model) = vehicle_of(args)?;
            let what = describe(&car, args.formulation);
            let title = format!("`{}` ({what})", args.vehicle);
            let rows: Vec<_> = outputs::body_displacements()
                .into_iter()
                .map(|r| r.padded(model.n_dofs()))
                .collect();
            (title, model, rows)
        }
    };
    if let Some(n) = points {
        let grid = ridespec::frf::FrequencyGrid::new(0.01, 200.0, n, ridespec::frf::Spacing::Log)
            .map_err(|e| UserError(format!("--points: {e}")))?;
        let frf = ridespec::frf::Frf::compute(&model, &grid)?;
        let path = out.unwrap_or_else(|| PathBuf::from("frf.csv"));
        let mut s = String::from("freq_hz,output,input,magnitude,phase_deg,unit\n");
        for row in &rows {
            let o = frf.output(row)?;
            for (k, f) in grid.freqs_hz().iter().enumerate() {
                for (j, h) in o.at(k).iter().enumerate() {
                    s.push_str(&format!(
                        "{f},{},{},{},{},{}/m\n",
                        output::base_name(&row.name, row.unit),
                        model.inputs[j].name,
                        h.norm(),
                        h.arg().to_degrees(),
                        row.unit
                    ));
                }
            }
        }
        output::write_atomic(&path, s.as_bytes())?;
        if !a.quiet.quiet {
            emit(&format!("wrote {} ({n} frequencies)\n", path.display()));
        }
        return Ok(());
    }
    if out.is_some() {
        return Err(UserError("--out goes with --points".into()));
    }
    let freqs = match freqs {
        Some(f) => f,
        None => {
            let modal = ridespec::modal::modal_analysis(&model)?;
            let mut f: Vec<f64> = vec![0.1, 0.5, 3.0, 5.0, 20.0, 50.0];
            f.extend(modal.modes.iter().map(|m| (m.freq_hz * 1e3).round() / 1e3));
            f.sort_by(f64::total_cmp);
            f.dedup_by(|a, b| (*a - *b).abs() < 0.05);
            f
        }
    };
    let grid = ridespec::frf::FrequencyGrid::from_values(freqs)
        .map_err(|e| UserError(format!("--freqs: {e}")))?;
    let frf = ridespec::frf::Frf::compute(&model, &grid)?;
    // Terminal units per mm of road elevation: heave mm/mm (= m/m), roll and pitch deg/mm.
    let mut header = vec!["freq Hz".to_string()];
    for row in &rows {
        let (_, unit) = table::terminal_unit(row.unit);
        for inp in &model.inputs {
            header.push(format!(
                "|{}/{}| {unit}/mm",
                output::base_name(&row.name, row.unit),
                inp.name,
            ));
        }
    }
    // Compact columns: one per output and input.
    let hdr: Vec<&str> = header.iter().map(|h| h.as_str()).collect();
    let mut t = Table::new(&hdr, &vec![false; hdr.len()]);
    let out_rows: Vec<_> = rows
        .iter()
        .map(|r| frf.output(r))
        .collect::<Result<_, _>>()?;
    for (k, f) in grid.freqs_hz().iter().enumerate() {
        let mut cells = vec![table::sig(*f, 4)];
        for (o, row) in out_rows.iter().zip(&rows) {
            // SI per m of road → terminal unit per mm of road.
            let (scale, _) = table::terminal_unit(row.unit);
            for h in o.at(k) {
                cells.push(table::sig(h.norm() * scale * 1e-3, 4));
            }
        }
        t.row(cells);
    }
    if a.quiet.quiet {
        return Ok(());
    }
    emit(&format!(
        "FRF magnitudes of {title}: displacements in mm per mm of road elevation, rotations in degrees per mm\n\n{}",
        t.render()
    ));
    Ok(())
}
