//! `ridespec map` on a half car, a general model or a full car with its battery on mounts
//! (docs/models.md#maps): the half car's battery over e along its centre line, a general
//! model's moved payload over (e, f), the mounted pack with its mounts over (e, f), each
//! position a direct solve ([`Study::family_map`]); `map.csv`, `map.parquet` and `map.json`.
//! The quarter car is refused (nothing moves). The rank-one engine, the sensitivities at the
//! optimum, the rank stability and the full car's heat maps are the full car's.

use super::emit;
use crate::config::StudySource;
use crate::error::UserError;
use crate::map_output::{csv_line, map_columns, map_values};
use crate::output;
use crate::parquet_table::ParquetTable;
use ridespec::description::MapDescription;
use ridespec::map::{MapGrid, MapSpec};
use ridespec::model::{Family, FullCar};
use ridespec::study::Study;
use std::path::Path;
use std::time::Instant;

/// What the map run needs besides the study and the spec.
pub(crate) struct Facts<'a> {
    pub out: &'a Path,
    pub quiet: bool,
    /// `mean`, `max` or `weighted`.
    pub aggregation: &'static str,
    pub t0: Instant,
}

/// The model's own default grid where the map leaves it out: the half car's e over its
/// wheelbase less the full car's margin, at 0.05 m, and f the single value 0; a general model's
/// grid must be given (its payload's floor is not known).
///
/// # Errors
///
/// `vehicle.model` for the quarter car; `map.e_m` for a general model without a grid.
pub(crate) fn default_grid(model: &Family, desc: &mut MapDescription) -> ridespec::Result<()> {
    match model {
        Family::QuarterCar(_) => Err(ridespec::Error::invalid(
            "vehicle.model",
            "a map moves the battery or a payload over a grid of positions; the quarter car has \
             nothing to move (run `ridespec study` on it)",
        )),
        Family::HalfCar(h) => {
            if desc.e_m.is_none() {
                let mut car = FullCar::paper_ev();
                car.a_m = h.a_m;
                car.b_m = h.b_m;
                let e = MapGrid::default_for(&car)?.e;
                desc.e_m = Some([e.from, e.to, e.points as f64]);
            }
            if desc.f_m.is_none() {
                desc.f_m = Some([0.0, 0.0, 1.0]);
            }
            Ok(())
        }
        Family::General(_) => {
            let missing = if desc.e_m.is_none() {
                Some("map.e_m")
            } else if desc.f_m.is_none() {
                Some("map.f_m")
            } else {
                None
            };
            match missing {
                Some(key) => Err(ridespec::Error::invalid(
                    key,
                    "a general model's map needs its grid: give `e_m` and `f_m` as [from, to, \
                     points] (m, the moved payload's x and y)",
                )),
                None => Ok(()),
            }
        }
    }
}

/// Runs the map and writes its files.
pub(crate) fn run(
    study: &Study,
    spec: &MapSpec,
    source: &StudySource,
    locate: &dyn Fn(ridespec::Error) -> UserError,
    facts: Facts,
) -> Result<(), UserError> {
    let tc = Instant::now();
    let map = study.family_map(spec).map_err(locate)?;
    let compute_s = tc.elapsed().as_secs_f64();
    let sets: Vec<&str> = map.index_sets.iter().map(String::as_str).collect();
    let comfort = map.rows.iter().any(|r| r.comfort_total_m_s2.is_some());
    let columns = map_columns(&map.quantities, &map.units, &sets, comfort);

    let set = output::OutputSet::create(facts.out)?;
    let mut csv = set.file("map.csv")?;
    csv.write_str(&columns.join(","))?;
    csv.write_str("\n")?;
    let pq_stream = set.file("map.parquet")?;
    let parquet_err = |e: parquet::errors::ParquetError| {
        UserError(format!(
            "{}: cannot write: {e}",
            facts.out.join("map.parquet").display()
        ))
    };
    let mut pq = ParquetTable::new(pq_stream, &columns).map_err(parquet_err)?;
    let (mut line, mut values) = (String::new(), Vec::new());
    for row in &map.rows {
        map_values(row, &mut values);
        line.clear();
        csv_line(&mut line, &values);
        csv.write_str(&line)?;
        pq.push(&values).map_err(parquet_err)?;
    }
    csv.finish()?;
    pq.finish().map_err(parquet_err)?.finish()?;
    // The best position of every index set (the first of equal ones).
    let best: Vec<(String, f64, f64, f64)> = sets
        .iter()
        .enumerate()
        .filter_map(|(s, name)| {
            map.rows
                .iter()
                .min_by(|a, b| a.index[s].total_cmp(&b.index[s]))
                .map(|r| (name.to_string(), r.e_m, r.f_m, r.index[s]))
        })
        .collect();
    let names = ["map.csv", "map.parquet", "map.json"];
    let kind = study
        .family
        .as_ref()
        .map_or(study.vehicle.model_name().name(), |f| f.kind());
    let source = match source {
        StudySource::Embedded => serde_json::json!({"kind": "embedded", "name": "paper"}),
        StudySource::File(p) => {
            serde_json::json!({"kind": "file", "path": p.display().to_string()})
        }
    };
    let json = serde_json::json!({
        "ridespec_version": env!("CARGO_PKG_VERSION"),
        "study": study.name,
        "source": source,
        "model": kind,
        "moves": study.family.as_ref().map_or("battery".to_string(), |f| match f.model {
            Family::General(_) => f.moved_payload().to_string(),
            _ => "battery".into(),
        }),
        "method": "a direct solve per position (the study run with the positions as its cases)",
        "inputs": {
            "grid": {"e_m": spec.grid.e, "f_m": spec.grid.f},
            "footprint_m": spec.footprint.as_ref().map(|p| p.vertices().to_vec()),
            "speeds_mps": study.speeds_mps,
            "aggregation": facts.aggregation,
            "speed_weights": study.speed_weights,
            "frequency_grid": study.grid,
            "integration_band_hz": study.integration_band_hz.map(|(a, b)| [a, b]),
            "quantities": map.quantities,
            "units": map.units,
            "index_sets": study.index_sets,
            "index": "baseline-normalised: sum over the set's quantities of RMS / RMS(case 1), divided by their number",
            "baseline_case": study.cases.first().map(|c| serde_json::json!({"e_m": c.e_m, "f_m": c.f_m, "name": c.name})),
        },
        "positions": map.rows.len(),
        "best_cells": best.iter().map(|(s, e, f, x)| serde_json::json!({"index_set": s, "e_m": e, "f_m": f, "index": x})).collect::<Vec<_>>(),
        "timings_s": {"positions": compute_s, "process": facts.t0.elapsed().as_secs_f64()},
        "files": names,
    });
    set.write(
        "map.json",
        serde_json::to_string_pretty(&json)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    set.commit()?;
    if !facts.quiet {
        let mut s = format!(
            "Map `{}` of the {kind} model: {} positions (e {}…{} m, f {}…{} m), each a direct solve, {} speeds, in {:.2} s\nIndex: Σ RMS / RMS(case 1 at e = {} m, f = {} m) / n over each set's quantities, {} over speeds; lower is better.\n\n",
            study.name,
            map.rows.len(),
            spec.grid.e.from,
            spec.grid.e.to,
            spec.grid.f.from,
            spec.grid.f.to,
            study.speeds_mps.len(),
            compute_s,
            study.cases.first().map_or(0.0, |c| c.e_m),
            study.cases.first().map_or(0.0, |c| c.f_m),
            facts.aggregation,
        );
        let mut t = crate::table::Table::new(
            &["index set", "best cell e mm", "f mm", "index"],
            &[true, false, false, false],
        );
        for (name, e, f, x) in &best {
            t.row(vec![
                name.clone(),
                format!("{:.0}", 1e3 * e),
                format!("{:.0}", 1e3 * f),
                format!("{x:.4}"),
            ]);
        }
        s.push_str(&t.render());
        s.push_str(&format!(
            "\nWrote {} files to {}/: {}\n",
            names.len(),
            facts.out.display(),
            names.join(" ")
        ));
        emit(&s);
    }
    Ok(())
}
