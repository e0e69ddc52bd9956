//! `ridespec map`: a study evaluated over a grid of battery positions, streamed to `map.csv`
//! and `map.parquet`, with the optimum of each index set, the sensitivities there, figures and
//! a report.

use super::emit;
use crate::args::{DefaultDir, FigureArgs, OutDirArg, Quiet};
use crate::config::{self, Located, StudySource};
use crate::error::UserError;
use crate::figures::map::{Elasticity, HeatMap, MapFigures};
use crate::figures::Formats;
use crate::map_output::{self, csv_line, map_columns, map_values};
use crate::output;
use crate::parquet_table::ParquetTable;
use crate::speed_csv::{self, Table};
use ridespec::description::{
    MapAggregation, MapDescription, SpeedSource, SpeedTable, DRIVE_CYCLE_KEY, HISTOGRAM_KEY,
};
use ridespec::map::{MapEngine, MapRow, MapSpec};
use ridespec::study::Study;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The examples and file list of `ridespec map --help`.
pub(crate) const AFTER_HELP: &str = "\
Examples:
  ridespec map paper --out map                          the paper's car over its whole floor
  ridespec map paper --e-m -0.6,0.6,25 --f-m -0.4,0.4,17 --out map
  ridespec map my_study.toml --speed-histogram speeds.csv --out map
  ridespec map my_study.toml --drive-cycle cycle.csv --no-figures --out map
  ridespec map examples/models/half_car_study.toml --out half-map   the half car's battery over e

STUDY is `paper` or a study TOML file; its `[map]` table sets the grid and the aggregation:
  [map]
  e_m = [-1.0, 1.0, 41]            # from, to, points (m, forward of the body CG)
  f_m = [-0.6, 0.6, 25]            # (m, left)
  footprint_m = [[-1.0, -0.6], [1.0, -0.6], [1.0, 0.6], [-1.0, 0.6]]   # cells outside masked
  aggregation = \"weighted\"         # mean | max | weighted
  speed_histogram = \"speeds.csv\"   # speed_mps,weight   (or drive_cycle = time_s,speed_mps)
  [[map.roads]]                    # a road mix with occurrence weights
  class = \"A\"
  weight = 3
  [[map.roads]]
  class = \"C\"
  weight = 1
The default grid is the floor inside the axles and wheel tracks less a margin, at 0.05 m.
A half-car study maps e only (f the single value 0; default e over the wheelbase), a general
model's moves its payload over the grid it must give, a battery on mounts moves the pack with
its mounts, each position a direct solve; these write map.csv, map.parquet and map.json
(docs/models.md#maps). A quarter car has nothing to map.
The index of a map is the baseline-normalised index: Σ_q RMS_q / RMS_q(case 1) / n_q.
Files written to --out: map.csv map.parquet map.json sensitivity.csv ranking.csv, report.html
and figures/*.svg, figures/*.png: map_index_<set>, map_heave, map_roll, map_pitch, tornado,
rank_stability.";

/// `map`, the default `--out` of a map.
#[derive(Clone)]
pub(crate) struct MapDir;

impl DefaultDir for MapDir {
    const DIR: &'static str = "map";
}

/// The flags of `ridespec map`.
#[derive(clap::Args)]
pub(crate) struct MapArgs {
    /// `paper` or a study TOML file (with an optional `[map]` table).
    study: String,
    #[command(flatten)]
    out: OutDirArg<MapDir>,
    /// The battery x positions FROM,TO,POINTS in m (replaces `map.e_m`).
    #[arg(long = "e-m", value_name = "FROM,TO,POINTS", value_parser = parse_triple, allow_hyphen_values = true)]
    e_m: Option<[f64; 3]>,
    /// The battery y positions FROM,TO,POINTS in m (replaces `map.f_m`).
    #[arg(long = "f-m", value_name = "FROM,TO,POINTS", value_parser = parse_triple, allow_hyphen_values = true)]
    f_m: Option<[f64; 3]>,
    /// Weight the speeds by a histogram CSV `speed_mps,weight` (replaces the study's).
    #[arg(long, value_name = "FILE", conflicts_with = "drive_cycle")]
    speed_histogram: Option<PathBuf>,
    /// Weight the speeds by the time a drive cycle CSV `time_s,speed_mps` spends at each.
    #[arg(long, value_name = "FILE")]
    drive_cycle: Option<PathBuf>,
    /// Monte Carlo vehicles (each parameter ±10 %, seeded) of the study cases' rank stability
    /// in ranking.csv.
    #[arg(long, default_value_t = 200, value_name = "N")]
    rank_draws: usize,
    #[command(flatten)]
    figures: FigureArgs,
    #[command(flatten)]
    quiet: Quiet,
}

fn parse_triple(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!(
            "expected FROM,TO,POINTS (for example -0.6,0.6,25), got `{s}`"
        ));
    }
    let mut v = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        v[k] = p.parse().map_err(|_| format!("`{p}` is not a number"))?;
    }
    Ok(v)
}

/// Where the map's inputs came from, to place an error.
struct Sources<'a> {
    doc: Option<Located<'a>>,
    /// Keys set by a flag, and the flag.
    flags: Vec<(&'static str, &'static str)>,
    table: Option<Table>,
}

impl Sources<'_> {
    /// A library error about the map, at the flag, the table row or the study file's key.
    fn locate(&self, e: ridespec::Error) -> UserError {
        let ridespec::Error::InvalidParameter { key, reason } = &e else {
            return match &self.doc {
                Some(d) => d.lib_error(e),
                None => UserError(e.to_string()),
            };
        };
        if let Some((_, flag)) = self.flags.iter().find(|(k, _)| k == key) {
            return UserError(format!("{flag}: {reason}"));
        }
        for table_key in [HISTOGRAM_KEY, DRIVE_CYCLE_KEY] {
            if let Some(rest) = key.strip_prefix(table_key) {
                if let Some(t) = &self.table {
                    return match parse_row_key(rest) {
                        Some((row, field)) => {
                            let col = match field {
                                "speed_mps" if table_key == HISTOGRAM_KEY => 0,
                                "time_s" => 0,
                                _ => 1,
                            };
                            t.error_at(row, col, &format!("`{field}`: {reason}"))
                        }
                        None => UserError(format!("{}: {reason}", t.path.display())),
                    };
                }
            }
        }
        match &self.doc {
            Some(d) => d.key_error(key, reason),
            None => UserError(format!("`{key}`: {reason}")),
        }
    }
}

/// `[3].weight` → (3, "weight").
fn parse_row_key(rest: &str) -> Option<(usize, &str)> {
    let inner = rest.strip_prefix('[')?;
    let (i, field) = inner.split_once("].")?;
    Some((i.parse().ok()?, field))
}

/// What a finished run hands to the summary, the figures and map.json.
struct Gathered {
    /// Per grid cell (i_e, i_f): the index per set, then heave, roll and pitch RMS, when
    /// figures are drawn.
    cells: Vec<(usize, usize, Vec<f64>)>,
    /// Per index set: (worst value, e, f).
    worst: Vec<(f64, f64, f64)>,
}

/// `ridespec map`.
pub(crate) fn run(a: &MapArgs) -> Result<(), UserError> {
    let t0 = Instant::now();
    let (study, source, _profile) = match super::models::family_study(&a.study, "map")? {
        Some(loaded) => loaded,
        None => config::load_study(&a.study)?,
    };
    let file = match &study.family {
        Some(_) => super::models::family_map_description(&a.study)?,
        None => config::map_description(&a.study)?,
    };
    let (mut desc, study_road, doc_parts) = match &file {
        Some((path, text, d)) => (
            d.map.clone().unwrap_or_default(),
            d.road.clone(),
            Some((path.as_path(), text.as_str())),
        ),
        None => (MapDescription::default(), None, None),
    };
    let mut src = Sources {
        doc: doc_parts.map(|(p, t)| Located::new(p, t)),
        flags: Vec::new(),
        table: None,
    };
    // Flags replace the file's values.
    if let Some(t) = a.e_m {
        desc.e_m = Some(t);
        src.flags.push(("map.e_m", "--e-m"));
    }
    if let Some(t) = a.f_m {
        desc.f_m = Some(t);
        src.flags.push(("map.f_m", "--f-m"));
    }
    let mut speed_file: Option<PathBuf> = None;
    if let Some(p) = &a.speed_histogram {
        desc.speed_histogram = Some(p.display().to_string());
        desc.drive_cycle = None;
        desc.aggregation = Some(MapAggregation::Weighted);
        speed_file = Some(p.clone());
        src.flags.push(("map.speed_histogram", "--speed-histogram"));
    }
    if let Some(p) = &a.drive_cycle {
        desc.drive_cycle = Some(p.display().to_string());
        desc.speed_histogram = None;
        desc.aggregation = Some(MapAggregation::Weighted);
        speed_file = Some(p.clone());
        src.flags.push(("map.drive_cycle", "--drive-cycle"));
    }
    // The speed distribution, read relative to the study file unless a flag named it.
    let source_kind = desc.speed_source().map_err(|e| src.locate(e))?;
    let rows: Option<Vec<(f64, f64)>> = match source_kind {
        Some(kind) => {
            let (name, header) = match kind {
                SpeedSource::Histogram(n) => (n, speed_csv::HISTOGRAM_HEADER),
                SpeedSource::DriveCycle(n) => (n, speed_csv::DRIVE_CYCLE_HEADER),
            };
            let path = match (&speed_file, &file) {
                (Some(p), _) => p.clone(),
                (None, Some((study_path, _, _))) => {
                    study_path.parent().unwrap_or(Path::new(".")).join(name)
                }
                (None, None) => PathBuf::from(name),
            };
            // A file the study names that cannot be read is placed at its key, as
            // `road.profile` is; what is wrong inside it keeps the file's own line and column.
            let t = match (&speed_file, src.doc.as_ref()) {
                (None, Some(doc)) => {
                    let key = match kind {
                        SpeedSource::Histogram(_) => "map.speed_histogram",
                        SpeedSource::DriveCycle(_) => "map.drive_cycle",
                    };
                    let text = config::read_text(&path).map_err(|e| doc.key_error(key, &e.0))?;
                    speed_csv::parse(&path, &text, header)?
                }
                _ => speed_csv::read(&path, header)?,
            };
            let rows = t.x.iter().copied().zip(t.y.iter().copied()).collect();
            src.table = Some(t);
            Some(rows)
        }
        None => None,
    };
    let table = match (source_kind, &rows) {
        (Some(SpeedSource::Histogram(_)), Some(r)) => Some(SpeedTable::Histogram(r)),
        (Some(SpeedSource::DriveCycle(_)), Some(r)) => Some(SpeedTable::DriveCycle(r)),
        _ => None,
    };
    if let Some(f) = &study.family {
        super::map_family::default_grid(&f.model, &mut desc).map_err(|e| src.locate(e))?;
    }
    let (map_study, spec) = desc
        .resolve(&study, study_road.as_ref(), table)
        .map_err(|e| src.locate(e))?;
    // The half car, a general model and a battery on mounts: a direct solve per position.
    if map_study.family.is_some() || map_study.vehicle.battery_mounts.is_some() {
        return super::map_family::run(
            &map_study,
            &spec,
            &source,
            &|e| src.locate(e),
            super::map_family::Facts {
                out: &a.out.out,
                quiet: a.quiet.quiet,
                aggregation: desc.aggregation().name(),
                t0,
            },
        );
    }
    let engine = MapEngine::new(&map_study, &spec).map_err(|e| src.locate(e))?;

    // Every input is checked: only now is anything written.
    let set = output::OutputSet::create(&a.out.out)?;
    let figures_on = !a.figures.no_figures;
    let columns = map_columns(
        engine.quantities(),
        engine.units(),
        &engine.index_sets(),
        spec.comfort,
    );
    let mut csv = set.file("map.csv")?;
    csv.write_str(&columns.join(","))?;
    csv.write_str("\n")?;
    let pq_stream = set.file("map.parquet")?;
    let parquet_err = |e: parquet::errors::ParquetError| {
        UserError(format!(
            "{}: cannot write: {e}",
            a.out.out.join("map.parquet").display()
        ))
    };
    let mut pq = ParquetTable::new(pq_stream, &columns).map_err(parquet_err)?;

    let bar = if !a.quiet.quiet && std::io::stderr().is_terminal() {
        let pb = indicatif::ProgressBar::new(engine.n_positions() as u64);
        pb.set_style(
            indicatif::ProgressStyle::with_template(
                "{msg} [{bar:30}] {pos}/{len} positions {elapsed}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        pb.set_message(format!("map `{}`", map_study.name));
        pb
    } else {
        indicatif::ProgressBar::hidden()
    };
    let nsets = engine.index_sets().len();
    let body_cols: Vec<Option<usize>> = ["heave_m", "roll_rad", "pitch_rad"]
        .iter()
        .map(|q| engine.quantities().iter().position(|n| n == q))
        .collect();
    let mut g = Gathered {
        cells: Vec::new(),
        worst: vec![(f64::NEG_INFINITY, 0.0, 0.0); nsets],
    };
    let mut write_error: Option<UserError> = None;
    let mut line = String::new();
    let mut values = Vec::new();
    let tc = Instant::now();
    // The study's own cases, ranked, and how stable their ranks are: independent of the map,
    // so they run beside its scan and fill the gaps where the scan writes its rows.
    let ranking = || {
        let result = map_study.run(ridespec::study::PsdSpeeds::Report, &|_| {})?;
        let stability = map_study.rank_stability(&ridespec::study::RankingOptions {
            draws: a.rank_draws,
            ..Default::default()
        })?;
        Ok::<_, ridespec::Error>((result, stability))
    };
    let ((summary, compute_s), ranked) = rayon::join(
        || {
            let summary = engine.run(
                |row: &MapRow| {
                    map_values(row, &mut values);
                    line.clear();
                    csv_line(&mut line, &values);
                    let written = csv
                        .write_str(&line)
                        .and_then(|_| pq.push(&values).map_err(parquet_err));
                    if let Err(e) = written {
                        write_error = Some(e);
                        return Err(ridespec::Error::invalid("output", "cannot write"));
                    }
                    for s in 0..nsets {
                        let x = row.index[s];
                        if x > g.worst[s].0 {
                            g.worst[s] = (x, row.e_m, row.f_m);
                        }
                    }
                    if figures_on {
                        if let Some((i, j)) = row.cell {
                            let mut v = row.index.clone();
                            v.extend(body_cols.iter().map(|c| c.map_or(f64::NAN, |k| row.rms[k])));
                            g.cells.push((i, j, v));
                        }
                    }
                    Ok(())
                },
                |done, _| bar.set_position(done as u64),
            );
            (summary, tc.elapsed().as_secs_f64())
        },
        ranking,
    );
    bar.finish_and_clear();
    if let Some(e) = write_error {
        return Err(e);
    }
    let summary = summary.map_err(|e| src.locate(e))?;
    csv.finish()?;
    pq.finish().map_err(parquet_err)?.finish()?;
    let mut names: Vec<String> = vec!["map.csv".into(), "map.parquet".into()];

    // Sensitivities at the continuous optimum of the first index set, on the map's road mix.
    let ts = Instant::now();
    let roads: Vec<(&ridespec::road::RoadSpectrum, f64)> = match &spec.roads {
        Some(mix) => mix.roads().iter().map(|r| (&r.road, r.weight)).collect(),
        None => vec![(&map_study.road, 1.0)],
    };
    let sens = summary
        .optima
        .first()
        .map(|o| map_study.sensitivities_over_roads(o.e_m, o.f_m, &roads))
        .transpose()
        .map_err(|e| src.locate(e))?;
    let (result, stability) = ranked.map_err(|e| src.locate(e))?;
    set.write(
        "ranking.csv",
        map_output::ranking_csv(&result, &stability).as_bytes(),
    )?;
    names.push("ranking.csv".into());
    let sens_s = ts.elapsed().as_secs_f64();
    if let Some(s) = &sens {
        set.write(
            "sensitivity.csv",
            map_output::sensitivity_csv(&[(0, s)]).as_bytes(),
        )?;
        names.push("sensitivity.csv".into());
    }

    // Figures and report.
    let tf = Instant::now();
    let heat = if figures_on {
        heat_maps(&engine, &spec, &g, &summary)
    } else {
        Vec::new()
    };
    let fig_input = MapFigures {
        car: &map_study.vehicle,
        cases: map_study
            .cases
            .iter()
            .enumerate()
            .map(|(i, c)| (i + 1, c.e_m, c.f_m))
            .collect(),
        maps: heat,
        elasticities: sens.as_ref().map_or(Vec::new(), elasticities),
        elasticity_title: sens.as_ref().map_or(String::new(), |s| {
            format!(
                "index {} at its optimum e = {:.3} m, f = {:.3} m",
                s.index_sets.first().map_or("", String::as_str),
                s.e_m,
                s.f_m
            )
        }),
        families: crate::figures::map::stability_families(&stability),
        stability: crate::figures::map::stability_sets(&stability, &map_study.cases),
    };
    let rendered = if figures_on {
        crate::figures::map::render_all(&fig_input, a.figures.figures != Formats::Svg)
            .map_err(UserError)?
    } else {
        Vec::new()
    };
    names.extend(crate::report::write_map(
        &set,
        &map_study,
        &engine,
        &summary,
        &rendered,
        a.figures.figures,
        figures_on,
        &MapReportFacts {
            aggregation: desc.aggregation().name(),
            speed_file: src.table.as_ref().map(|t| t.path.display().to_string()),
        },
    )?);
    let figures_s = tf.elapsed().as_secs_f64();

    names.push("map.json".into());
    set.write(
        "map.json",
        map_json(
            &map_study,
            &source,
            &spec,
            &engine,
            &summary,
            &desc,
            src.table.as_ref(),
            &names,
            (compute_s, sens_s, figures_s, t0.elapsed().as_secs_f64()),
        )
        .as_bytes(),
    )?;
    set.commit()?;
    if !a.quiet.quiet {
        emit(&summary_text(
            &map_study, &spec, &engine, &summary, &g, &names, &a.out.out, t0,
        ));
    }
    Ok(())
}

/// What the report says about the map's inputs beyond the study.
pub(crate) struct MapReportFacts {
    /// `mean`, `max` or `weighted`.
    pub aggregation: &'static str,
    /// The speed distribution's file.
    pub speed_file: Option<String>,
}

fn elasticities(s: &ridespec::study::Sensitivities) -> Vec<Elasticity> {
    let mut out = Vec::new();
    if !s.index_sets.is_empty() {
        for (p, pv) in s.parameters.iter().enumerate() {
            out.push(Elasticity {
                label: pv.name.clone(),
                value: s.index_elasticity[p][0],
            });
        }
    }
    out
}

fn heat_maps(
    engine: &MapEngine,
    spec: &MapSpec,
    g: &Gathered,
    summary: &ridespec::map::MapSummary,
) -> Vec<HeatMap> {
    let (e, f) = (spec.grid.e.values(), spec.grid.f.values());
    let sets = engine.index_sets();
    let layer = |k: usize| -> Vec<Vec<f64>> {
        let mut v = vec![vec![f64::NAN; f.len()]; e.len()];
        for (i, j, xs) in &g.cells {
            if let Some(row) = v.get_mut(*i) {
                if let Some(c) = row.get_mut(*j) {
                    *c = xs[k];
                }
            }
        }
        v
    };
    let footprint = spec.footprint.as_ref().map(|p| p.vertices().to_vec());
    let mut maps = Vec::new();
    for (s, name) in sets.iter().enumerate() {
        let opt = summary.optima.get(s).map(|o| (o.e_m, o.f_m));
        maps.push(HeatMap {
            id: format!("map_index_{name}"),
            title: format!("Index `{name}` over the battery position (1 = case 1)"),
            label: format!("index `{name}` (–)"),
            scale: 1.0,
            e_m: e.clone(),
            f_m: f.clone(),
            values: layer(s),
            footprint: footprint.clone(),
            optimum: opt,
        });
    }
    let opt = summary.optima.first().map(|o| (o.e_m, o.f_m));
    for (k, q) in crate::figures::map::HEADLINE.iter().enumerate() {
        if engine.quantities().iter().any(|n| n == q.column) {
            maps.push(HeatMap {
                id: format!("map_{}", q.label.to_ascii_lowercase()),
                title: format!("{} RMS over the battery position", q.label),
                label: format!("{} RMS ({})", q.label.to_ascii_lowercase(), q.unit),
                scale: q.scale,
                e_m: e.clone(),
                f_m: f.clone(),
                values: layer(sets.len() + k),
                footprint: footprint.clone(),
                optimum: opt,
            });
        }
    }
    maps
}

#[allow(clippy::too_many_arguments)]
fn map_json(
    study: &Study,
    source: &StudySource,
    spec: &MapSpec,
    engine: &MapEngine,
    summary: &ridespec::map::MapSummary,
    desc: &MapDescription,
    table: Option<&Table>,
    files: &[String],
    (compute_s, sens_s, figures_s, total_s): (f64, f64, f64, f64),
) -> String {
    let source = match source {
        StudySource::Embedded => serde_json::json!({"kind": "embedded", "name": "paper"}),
        StudySource::File(p) => {
            serde_json::json!({"kind": "file", "path": p.display().to_string()})
        }
    };
    let roads = spec.roads.as_ref().map(|m| {
        m.roads()
            .iter()
            .zip(m.fractions())
            .map(|(r, w)| {
                serde_json::json!({"label": r.label, "weight": r.weight, "fraction": w,
                    "band_cpm": [r.road.band_cpm.0, r.road.band_cpm.1]})
            })
            .collect::<Vec<_>>()
    });
    let optima: Vec<serde_json::Value> = summary
        .optima
        .iter()
        .map(|o| {
            serde_json::json!({
                "index_set": o.set,
                "grid_best": {"e_m": o.best_cell.0, "f_m": o.best_cell.1, "index": o.best_cell_value},
                "continuous": {"e_m": o.e_m, "f_m": o.f_m, "index": o.value,
                    "gradient_per_m": {"d_index_d_e": o.gradient[0], "d_index_d_f": o.gradient[1]},
                    "iterations": o.iterations, "method": "Nelder-Mead inside the footprint"},
            })
        })
        .collect();
    let v = serde_json::json!({
        "ridespec_version": env!("CARGO_PKG_VERSION"),
        "study": study.name,
        "source": source,
        "formulation": study.formulation.name(),
        "inputs": {
            "vehicle": study.vehicle,
            "grid": {"e_m": spec.grid.e, "f_m": spec.grid.f},
            "footprint_m": spec.footprint.as_ref().map(|p| p.vertices().to_vec()),
            "speeds_mps": study.speeds_mps,
            "aggregation": desc.aggregation().name(),
            "speed_weights": study.speed_weights,
            "speed_distribution_file": table.map(|t| t.path.display().to_string()),
            "roads": roads,
            "frequency_grid": study.grid,
            "integration_band_hz": study.integration_band_hz.map(|(a, b)| [a, b]),
            "quantities": engine.quantities(),
            "units": engine.units(),
            "index_sets": study.index_sets,
            "index": "baseline-normalised: sum over the set's quantities of RMS / RMS(case 1), divided by their number",
            "baseline_case": study.cases.first().map(|c| serde_json::json!({"e_m": c.e_m, "f_m": c.f_m, "name": c.name})),
            "baseline_rms": engine.baseline_rms(),
        },
        "positions": summary.positions,
        "masked": summary.masked,
        "optima": optima,
        "sensitivities_at": summary.optima.first().map(|o| serde_json::json!({"index_set": o.set, "e_m": o.e_m, "f_m": o.f_m})),
        "timings_s": {
            "setup": summary.timings.setup_s,
            "positions": summary.timings.positions_s,
            "optimum": summary.timings.optimum_s,
            "map_total": compute_s,
            "sensitivities": sens_s,
            "figures_and_report": figures_s,
            "process": total_s,
        },
        "files": files,
    });
    serde_json::to_string_pretty(&v).unwrap_or_default()
}

/// A position in m to 0.1 mm, without trailing zeros.
fn metres(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// `x` with `sig` significant figures.
fn sig(x: f64, sig: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (sig as i32 - 1 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.digits$}")
}

#[allow(clippy::too_many_arguments)]
fn summary_text(
    study: &Study,
    spec: &MapSpec,
    engine: &MapEngine,
    summary: &ridespec::map::MapSummary,
    g: &Gathered,
    names: &[String],
    dir: &Path,
    t0: Instant,
) -> String {
    let mut s = format!(
        "Map `{}`: {} × {} grid (e {}…{} m, f {}…{} m), {} positions evaluated{}, {} speeds × {} frequencies, in {} s\n",
        study.name,
        spec.grid.e.points,
        spec.grid.f.points,
        metres(spec.grid.e.from),
        metres(spec.grid.e.to),
        metres(spec.grid.f.from),
        metres(spec.grid.f.to),
        summary.positions,
        if summary.masked > 0 {
            format!(" ({} outside the footprint)", summary.masked)
        } else {
            String::new()
        },
        study.speeds_mps.len(),
        engine.freqs_hz().len(),
        sig(summary.timings.setup_s + summary.timings.positions_s + summary.timings.optimum_s, 3),
    );
    s.push_str(&format!(
        "Index: Σ RMS / RMS(case 1 at e = {} m, f = {} m) / n over each set's quantities, {} over speeds; lower is better.\n\n",
        study.cases.first().map_or(0.0, |c| c.e_m),
        study.cases.first().map_or(0.0, |c| c.f_m),
        study.aggregation.name(),
    ));
    let mut t = crate::table::Table::new(
        &[
            "index set",
            "best cell e mm",
            "f mm",
            "index",
            "optimum e mm",
            "f mm",
            "index",
            "gradient /m",
            "worst cell e mm",
            "f mm",
            "index",
        ],
        &[
            true, false, false, false, false, false, false, false, false, false, false,
        ],
    );
    for (k, o) in summary.optima.iter().enumerate() {
        let w = g.worst.get(k).copied().unwrap_or((f64::NAN, 0.0, 0.0));
        t.row(vec![
            o.set.clone(),
            format!("{:.0}", 1e3 * o.best_cell.0),
            format!("{:.0}", 1e3 * o.best_cell.1),
            format!("{:.4}", o.best_cell_value),
            format!("{:.0}", 1e3 * o.e_m),
            format!("{:.0}", 1e3 * o.f_m),
            format!("{:.4}", o.value),
            format!("{:.1e}", o.gradient[0].hypot(o.gradient[1])),
            format!("{:.0}", 1e3 * w.1),
            format!("{:.0}", 1e3 * w.2),
            format!("{:.4}", w.0),
        ]);
    }
    s.push_str(&t.render());
    s.push_str(&format!(
        "\nWrote {} files to {}/ in {:.1} s: {}\n",
        names.len(),
        dir.display(),
        t0.elapsed().as_secs_f64(),
        names.join(" ")
    ));
    s
}
