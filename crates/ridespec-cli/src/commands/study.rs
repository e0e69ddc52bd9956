//! `ridespec study`: run a study (battery cases × speeds) and write its tables, figures and
//! report.

use super::emit;
use crate::args::{closed, DefaultDir, FigureArgs, OutDirArg, Quiet};
use crate::config::{self, StudySource};
use crate::error::UserError;
use crate::table::Table;
use crate::{output, report};
use ridespec::model::Formulation;
use ridespec::study::{PsdSpeeds, Study};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The examples and file list of `ridespec study --help`.
pub(crate) const AFTER_HELP: &str = "\
Examples:
  ridespec study paper --out results
  ridespec study paper --out results --formulation paper-as-printed
  ridespec study my_study.toml --out results --full-psd
  ridespec study paper --battery-test examples/battery_test/example_profile.csv
  ridespec study paper --out results --compare-formulations   report both formulations
  ridespec study paper --out results --no-figures             tables and report only, faster

STUDY is `paper` (the embedded study, docs/conventions.md#paper-study) or a TOML file (see
`ridespec init`).
Files written to --out: static.csv modes.csv mode_shapes.csv charpoly.csv frf.csv psd.csv
rms.csv index.csv comfort.csv stats.csv summary.json, and battery_test.csv with --battery-test;
report.html (self-contained: tables and every figure inline) and figures/*.svg, figures/*.png:
road, battery_positions, psd_speeds, psd_map, frf_bode, rms_vs_speed, static_rms, index_ranked,
mode_shapes, and formulations with --compare-formulations.";

/// `results`, the default `--out` of a study.
#[derive(Clone)]
pub(crate) struct Results;

impl DefaultDir for Results {
    const DIR: &'static str = "results";
}

/// The flags of `ridespec study`.
#[derive(clap::Args)]
pub(crate) struct StudyArgs {
    /// `paper` or a study TOML file.
    study: String,
    #[command(flatten)]
    out: OutDirArg<Results>,
    /// Override the study's formulation.
    #[arg(long, value_parser = closed::<Formulation>())]
    formulation: Option<Formulation>,
    /// Write response PSDs at every speed, not only the report speeds.
    #[arg(long)]
    full_psd: bool,
    /// Compare the battery acceleration PSD with a vibration test profile (CSV
    /// `freq_hz,psd_g2_per_hz`, log–log interpolated) in octave bands; writes battery_test.csv.
    #[arg(long, value_name = "FILE")]
    battery_test: Option<PathBuf>,
    #[command(flatten)]
    figures: FigureArgs,
    /// Also run the study under the other formulation and report the differences.
    #[arg(long)]
    compare_formulations: bool,
    #[command(flatten)]
    quiet: Quiet,
}

/// `ridespec study`.
pub(crate) fn run(a: &StudyArgs) -> Result<(), UserError> {
    run_study(
        &a.study,
        &a.out.out,
        a.formulation,
        a.full_psd,
        a.battery_test.as_deref(),
        report::Options {
            figures: !a.figures.no_figures,
            formats: a.figures.figures,
            compare: a.compare_formulations,
        },
        a.quiet.quiet,
    )
}

/// The study quantity `--battery-test` compares with the test profile.
const BATTERY_ACC: &str = "battery_acc_m_s2";

fn run_study(
    arg: &str,
    out: &Path,
    formulation: Option<Formulation>,
    full_psd: bool,
    battery_test: Option<&Path>,
    report_opts: report::Options,
    quiet: bool,
) -> Result<(), UserError> {
    let t0 = Instant::now();
    let (mut study, source, profile) = config::load_study(arg)?;
    if let Some(f) = formulation {
        study.formulation = f;
    }
    // Read and check the test table before the (long) study runs.
    let test_profile = match battery_test {
        Some(path) => {
            let text = config::read_text(path)?;
            let table = ridespec::battery_test::TestProfile::parse_csv(&text)
                .map_err(|e| crate::error::in_file(path, e))?;
            if !study.quantity_names()?.iter().any(|q| q == BATTERY_ACC) {
                return Err(UserError(format!(
                    "--battery-test needs the quantity `{BATTERY_ACC}`, which this study does not \
                     compute; add it to `outputs` (or to an index set) in the study file"
                )));
            }
            Some((path, table))
        }
        None => None,
    };
    let bar = if !quiet && std::io::stderr().is_terminal() {
        let pb = indicatif::ProgressBar::new(study.cases.len() as u64);
        pb.set_style(
            indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} cases {elapsed}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        pb.set_message(format!("study `{}`", study.name));
        pb
    } else {
        indicatif::ProgressBar::hidden()
    };
    let psd_speeds = if full_psd {
        PsdSpeeds::All
    } else {
        PsdSpeeds::Report
    };
    let tc = Instant::now();
    let result = study
        .run(psd_speeds, &|n| bar.set_position(n as u64))
        .map_err(|e| match &source {
            StudySource::File(p) => {
                let text = std::fs::read_to_string(p).unwrap_or_default();
                config::Located::new(p, &text).lib_error(e)
            }
            StudySource::Embedded => UserError(e.to_string()),
        })?;
    let compute_ms = tc.elapsed().as_secs_f64() * 1e3;
    bar.finish_and_clear();

    let dir = output::OutDir::create(out)?;
    let inputs: Vec<String> = study
        .vehicle
        .linear_model(study.formulation)?
        .inputs
        .iter()
        .map(|i| i.name.clone())
        .collect();
    // Format every file in parallel (the large ones in per-case parts), then write each one
    // atomically; summary.json goes last and lists the files.
    type Files = Vec<(&'static str, Vec<String>)>;
    let (mut files, small): (Files, Files) = rayon::join(
        || {
            let (frf, psd) = rayon::join(
                || output::frf_csv(&result, &inputs),
                || output::psd_csv(&result),
            );
            vec![("frf.csv", frf), ("psd.csv", psd)]
        },
        || {
            vec![
                ("static.csv", vec![output::static_csv(&result)]),
                ("modes.csv", vec![output::modes_csv(&result)]),
                ("mode_shapes.csv", vec![output::mode_shapes_csv(&result)]),
                ("charpoly.csv", vec![output::charpoly_csv(&result)]),
                ("rms.csv", vec![output::rms_csv(&result)]),
                ("index.csv", vec![output::index_csv(&result)]),
                ("comfort.csv", vec![output::comfort_csv(&result)]),
                ("stats.csv", vec![output::stats_csv(&result)]),
            ]
        },
    );
    files.extend(small);
    if let Some((path, table)) = &test_profile {
        let csv = output::battery_test_csv(&result, table, BATTERY_ACC)
            .map_err(|e| UserError(format!("--battery-test {}: {e}", path.display())))?;
        files.push(("battery_test.csv", vec![csv]));
    }
    let format_ms = tc.elapsed().as_secs_f64() * 1e3 - compute_ms;
    let mut names: Vec<String> = files.iter().map(|(n, _)| n.to_string()).collect();
    names.push("summary.json".into());
    let writes: Vec<Result<(), UserError>> = {
        use rayon::prelude::*;
        files
            .par_iter()
            .map(|(name, parts)| dir.write(name, parts))
            .collect()
    };
    for w in writes {
        w?;
    }
    if std::env::var_os("RIDESPEC_TIMINGS").is_some() {
        eprintln!(
            "timings: load {:.1} ms, compute {compute_ms:.1} ms, format {format_ms:.1} ms, write {:.1} ms",
            (tc - t0).as_secs_f64() * 1e3,
            tc.elapsed().as_secs_f64() * 1e3 - compute_ms - format_ms
        );
    }
    let tr = Instant::now();
    names.extend(report::write(
        dir.path(),
        &study,
        profile.as_ref(),
        &result,
        report_opts,
    )?);
    let report_ms = tr.elapsed().as_secs_f64() * 1e3;
    if std::env::var_os("RIDESPEC_TIMINGS").is_some() {
        eprintln!("timings: figures and report {report_ms:.1} ms");
    }
    dir.write(
        "summary.json",
        &[output::summary_json(
            &study,
            &source,
            profile.as_ref(),
            &result,
            &names,
            compute_ms,
        )],
    )?;
    if !quiet {
        emit(&summary_table(
            &study,
            profile.as_ref(),
            &result,
            &names,
            dir.path(),
            t0,
        ));
    }
    if std::env::var_os("RIDESPEC_TIMINGS").is_some() {
        eprintln!(
            "timings: total in process {:.1} ms",
            t0.elapsed().as_secs_f64() * 1e3
        );
    }
    Ok(())
}

fn summary_table(
    study: &Study,
    profile: Option<&config::ProfileInfo>,
    result: &ridespec::study::StudyResult,
    names: &[String],
    dir: &Path,
    t0: Instant,
) -> String {
    let idx = result.index();
    let road = output::road_json(study, profile);
    let class = match profile {
        Some(p) => format!(
            "measured profile {} (Welch, {} segments)",
            p.path.display(),
            p.segments
        ),
        None => road["right"]["iso8608_class"]
            .as_str()
            .map_or("custom power law".to_string(), |c| {
                format!("ISO 8608 class {c}")
            }),
    };
    let coh = road["coherence"]["kind"]
        .as_str()
        .unwrap_or("?")
        .to_string();
    let mut s = format!(
        "Study `{}`: {} cases × {} speeds ({}–{} m/s) × {} frequencies, {} formulation\n",
        study.name,
        study.cases.len(),
        study.speeds_mps.len(),
        study.speeds_mps.first().copied().unwrap_or(0.0),
        study.speeds_mps.last().copied().unwrap_or(0.0),
        result.freqs_hz.len(),
        study.formulation.name(),
    );
    let second = result
        .indices
        .iter()
        .find(|i| i.set != idx.set && i.aggregation == idx.aggregation);
    s.push_str(&format!(
        "Road: {class}, band {}–{} cycles/m, {coh} coherence. RMS about static equilibrium, mean over speeds.\n",
        study.road.band_cpm.0, study.road.band_cpm.1,
    ));
    s.push_str(&format!(
        "Index `{}` over {} ({} over speeds, normalised across cases; rank 1 = least vibration){}.\n\n",
        idx.set,
        idx.quantities.join(", "),
        idx.aggregation.name(),
        second.map_or(String::new(), |b| format!("; `{}` over {}", b.set, b.quantities.join(", "))),
    ));
    let mut header: Vec<String> = [
        "case",
        "battery position",
        "e m",
        "f m",
        "heave mm",
        "roll deg",
        "pitch deg",
        "index",
        "rank",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    if let Some(b) = second {
        header.push(format!("{} index", b.set));
        header.push("rank".into());
    }
    let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut left = vec![false; hdr.len()];
    left[1] = true;
    let mut t = Table::new(&hdr, &left);
    for (c, r) in result.cases.iter().enumerate() {
        let rms_mean = |q: &str, scale: f64, digits: usize| -> String {
            result.column(q).map_or("-".into(), |k| {
                let n = r.rms.len().max(1) as f64;
                let mean = r.rms.iter().map(|row| row[k]).sum::<f64>() / n;
                format!("{:.*}", digits, scale * mean)
            })
        };
        let deg = 180.0 / std::f64::consts::PI;
        let mut row = vec![
            r.number.to_string(),
            r.case.name.clone(),
            format!("{:.2}", r.case.e_m),
            format!("{:.2}", r.case.f_m),
            rms_mean("heave_m", 1e3, 3),
            rms_mean("roll_rad", deg, 4),
            rms_mean("pitch_rad", deg, 4),
            format!("{:.3}", idx.index[c]),
            idx.rank[c].to_string(),
        ];
        if let Some(b) = second {
            row.push(format!("{:.3}", b.index[c]));
            row.push(b.rank[c].to_string());
        }
        t.row(row);
    }
    s.push_str(&t.render());
    s.push_str(&format!(
        "\nWrote {} files to {}/ in {:.0} ms: {}\n",
        names.len(),
        dir.display(),
        t0.elapsed().as_secs_f64() * 1e3,
        names.join(" ")
    ));
    s
}
