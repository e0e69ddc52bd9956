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
  ridespec study paper --out results --sensitivities          also sensitivity.csv per case
  ridespec study examples/paper_on_profile.toml --out results-profile   on a road profile
  ridespec study examples/models/half_car_study.toml --out half-results   the half car
  ridespec study examples/models/quarter_car_study.toml --out quarter-results

STUDY is `paper` (the embedded study, docs/conventions.md#paper-study) or a TOML file (see
`ridespec init`). A file whose `[vehicle]` table says `model = \"quarter-car\"`, `\"half-car\"` or
`\"general\"` studies that model (docs/models.md#studies): its cases move the half car's
battery along e, a general model's payload `moves` (default `battery`) over (e, f), and the
quarter car has one case; it writes the tables that apply (no ranking.csv or road_holding.csv;
comfort.csv where the model has `seat_acc_m_s2`) and the rms_vs_speed figure of its own
quantities.
A road profile (`[road] profile = \"file.erd\"`) enters through its estimated spectra and
complex coherence (docs/conventions.md#estimator): by default `estimator = \"periodogram\"`, the
whole profile end-matched and one periodogram smoothed over `bands_per_octave = 12` bands of at
least 4 bins (no taper unless `taper_fraction`), from 8 cycles per profile length or the band's
lower edge; `estimator = \"welch\"` with `segment_m`, `overlap`. summary.json records the
estimator, its bands and their degrees of freedom; a profile too short for the band's lower edge
gets a warning with the variance it lacks.
Files written to --out: static.csv modes.csv mode_shapes.csv charpoly.csv frf.csv psd.csv
rms.csv index.csv ranking.csv comfort.csv road_holding.csv stats.csv summary.json, battery_test.csv
with --battery-test, sensitivity.csv with --sensitivities, fatigue.csv with a [fatigue] table
(docs/fatigue.md);
report.html (self-contained: tables and every figure inline) and figures/*.svg, figures/*.png:
road, battery_positions, psd_speeds, psd_map, frf_bode, rms_vs_speed, static_rms, index_ranked,
battery_comfort, comfort, road_holding, rank_stability, mode_shapes, and formulations with
--compare-formulations.";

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
    /// Also write sensitivity.csv: the analytic derivative and elasticity of every aggregated
    /// RMS and index with respect to every vehicle parameter, per case.
    #[arg(long)]
    sensitivities: bool,
    /// Monte Carlo vehicles (each parameter ±10 %, seeded) of the rank stability in ranking.csv.
    #[arg(long, default_value_t = 200, value_name = "N")]
    rank_draws: usize,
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
        a.sensitivities,
        a.rank_draws,
    )
}

/// Speeds of psd.csv formatted at once (in parallel) before they are written.
const PSD_SPEEDS_AT_ONCE: usize = 8;

/// An error while the study streams its tables: the library's (located in the study file) or
/// a write error.
enum Stream {
    Lib(ridespec::Error),
    User(UserError),
}

impl From<ridespec::Error> for Stream {
    fn from(e: ridespec::Error) -> Self {
        Stream::Lib(e)
    }
}

impl From<UserError> for Stream {
    fn from(e: UserError) -> Self {
        Stream::User(e)
    }
}

/// The study quantity `--battery-test` compares with the test profile.
const BATTERY_ACC: &str = "battery_acc_m_s2";

#[allow(clippy::too_many_arguments)]
fn run_study(
    arg: &str,
    out: &Path,
    formulation: Option<Formulation>,
    full_psd: bool,
    battery_test: Option<&Path>,
    report_opts: report::Options,
    quiet: bool,
    sensitivities: bool,
    rank_draws: usize,
) -> Result<(), UserError> {
    let t0 = Instant::now();
    let (mut study, source, profile) = match super::models::family_study(arg, "study")? {
        Some(loaded) => loaded,
        None => config::load_study(arg)?,
    };
    if let Some(f) = &study.family {
        family_flags(f.kind(), formulation, &report_opts, sensitivities)?;
    }
    if let Some(w) = profile.as_ref().and_then(|p| p.estimate.coverage.warning()) {
        super::warn(&w);
    }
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
    // Errors in the study file come before --out is touched.
    let located = |e: ridespec::Error| match &source {
        StudySource::File(p) => {
            let text = std::fs::read_to_string(p).unwrap_or_default();
            config::Located::new(p, &text).lib_error(e)
        }
        StudySource::Embedded => UserError(e.to_string()),
    };
    study.validate().map_err(located)?;
    let fatigue = match &study.family {
        None => crate::fatigue_output::load(arg, &study)?,
        Some(f) => {
            refuse_fatigue(arg, f.kind())?;
            None
        }
    };
    let reference = study.reference_quantities().map_err(located)?;
    let quantities: Vec<String> = reference.iter().map(|q| q.name.clone()).collect();
    let units: Vec<ridespec::model::Unit> = reference.iter().map(|q| q.unit).collect();
    let freqs = study.grid.build().map_err(located)?.freqs_hz().to_vec();
    let inputs: Vec<String> = match &study.family {
        Some(f) => f.model.linear_model(),
        None => study.vehicle.linear_model(study.formulation),
    }
    .map_err(located)?
    .inputs
    .iter()
    .map(|i| i.name.clone())
    .collect();
    let battery = match &test_profile {
        Some((path, table)) => Some(
            output::BatteryTest::new(table, &quantities, BATTERY_ACC, &freqs)
                .map_err(|e| UserError(format!("--battery-test {}: {e}", path.display())))?,
        ),
        None => None,
    };

    // Every file goes into a staging folder swapped in as --out at the end. The large tables
    // stream as the study computes, a case at a time (case 1 is kept whole for the figures).
    let set = output::OutputSet::create(out)?;
    let mut frf_csv = set.file("frf.csv")?;
    frf_csv.write_str(output::FRF_HEADER)?;
    let mut psd_csv = set.file("psd.csv")?;
    psd_csv.write_str(&output::psd_header(&quantities, &units))?;
    let mut stats_csv = set.file("stats.csv")?;
    stats_csv.write_str(output::STATS_HEADER)?;
    stats_csv.write_str("\n")?;
    let mut battery_csv = match &battery {
        Some(_) => {
            let mut f = set.file("battery_test.csv")?;
            f.write_str(output::BATTERY_TEST_HEADER)?;
            f.write_str("\n")?;
            Some(f)
        }
        None => None,
    };
    let tc = Instant::now();
    // The battery test's band ratios, for the report.
    let mut bt_rows: Vec<(usize, f64, Vec<ridespec::battery_test::BandRatio>)> = Vec::new();
    let mut sink = |c: &mut ridespec::study::CaseResult| -> Result<(), Stream> {
        let ((frf, stats), bt) = rayon::join(
            || {
                (
                    output::frf_rows(c, &freqs, &inputs),
                    output::stats_rows(c, &quantities, &units),
                )
            },
            || battery.as_ref().map(|b| b.rows(c, &freqs)).transpose(),
        );
        frf_csv.write_str(&frf)?;
        stats_csv.write_str(&stats)?;
        if let (Some(f), Some(rows)) = (battery_csv.as_mut(), bt?) {
            f.write_str(&rows)?;
        }
        if let Some(b) = &battery {
            for (v, bands) in b.compare_case(c, &freqs)? {
                bt_rows.push((c.number, v, bands));
            }
        }
        // A few speeds at a time, formatted in parallel: a bounded buffer.
        for chunk in c.psd.chunks(PSD_SPEEDS_AT_ONCE) {
            use rayon::prelude::*;
            let parts: Vec<String> = chunk
                .par_iter()
                .map(|p| output::psd_rows(c.number, p, &freqs))
                .collect();
            for part in parts {
                psd_csv.write_str(&part)?;
            }
        }
        if c.number > 1 {
            c.psd = Vec::new();
            c.frf = Vec::new();
            c.stats = Vec::new();
        }
        Ok(())
    };
    let result = study
        .run_streaming(psd_speeds, &|n| bar.set_position(n as u64), &mut sink)
        .map_err(|e| match e {
            Stream::Lib(e) => located(e),
            Stream::User(e) => e,
        })?;
    frf_csv.finish()?;
    psd_csv.finish()?;
    stats_csv.finish()?;
    if let Some(f) = battery_csv {
        f.finish()?;
    }
    let sens = if sensitivities {
        use rayon::prelude::*;
        (0..study.cases.len())
            .into_par_iter()
            .map(|c| study.sensitivities(c))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| UserError(format!("--sensitivities: {e}")))?
    } else {
        Vec::new()
    };
    if let Some(f) = &study.family {
        // The quarter car, the half car and the general model: their own tables and report.
        let compute_ms = tc.elapsed().as_secs_f64() * 1e3;
        bar.finish_and_clear();
        let dofs = super::models::family_dofs(&f.model)?;
        let names: Vec<&str> = dofs.iter().map(|(n, _)| n.as_str()).collect();
        let rotation: Vec<bool> = dofs.iter().map(|d| d.1).collect();
        let mut small = vec![
            (
                "static.csv",
                crate::family_output::static_csv(&result, &dofs, &inputs),
            ),
            ("modes.csv", output::modes_csv_named(&result, &names)),
            (
                "mode_shapes.csv",
                output::mode_shapes_csv_named(&result, &names, &rotation),
            ),
            ("charpoly.csv", output::charpoly_csv(&result)),
            ("rms.csv", output::rms_csv(&result)),
            ("index.csv", output::index_csv(&result)),
        ];
        if result.cases.iter().any(|c| !c.comfort.is_empty()) {
            small.push(("comfort.csv", output::comfort_csv(&result)));
        }
        for (name, text) in &small {
            set.write(name, text.as_bytes())?;
        }
        let mut names: Vec<String> = ["frf.csv", "psd.csv"]
            .into_iter()
            .chain(small.iter().map(|(n, _)| *n))
            .chain(["stats.csv"])
            .chain(battery.as_ref().map(|_| "battery_test.csv"))
            .map(str::to_string)
            .collect();
        names.extend(report::write_family(
            &set,
            &study,
            profile.as_ref(),
            &result,
            &dofs,
            report_opts,
        )?);
        names.push("summary.json".into());
        let json = output::summary_json(
            &study,
            &source,
            profile.as_ref(),
            &result,
            &names,
            compute_ms,
        );
        set.write(
            "summary.json",
            crate::family_output::patch_summary(&json, f, &result, &dofs, &inputs).as_bytes(),
        )?;
        set.commit()?;
        if !quiet {
            emit(&crate::family_output::summary_text(
                &study,
                &result,
                &names,
                out,
                t0.elapsed().as_secs_f64() * 1e3,
            ));
        }
        return Ok(());
    }
    let stability = study
        .rank_stability(&ridespec::study::RankingOptions {
            draws: rank_draws,
            ..Default::default()
        })
        .map_err(|e| UserError(format!("rank stability: {e}")))?;
    let compute_ms = tc.elapsed().as_secs_f64() * 1e3;
    bar.finish_and_clear();

    let small = [
        ("static.csv", output::static_csv(&result, &study.vehicle)),
        ("modes.csv", output::modes_csv(&result, &study.vehicle)),
        (
            "mode_shapes.csv",
            output::mode_shapes_csv(&result, &study.vehicle),
        ),
        ("charpoly.csv", output::charpoly_csv(&result)),
        ("rms.csv", output::rms_csv(&result)),
        ("index.csv", output::index_csv(&result)),
        ("comfort.csv", output::comfort_csv(&result)),
        ("road_holding.csv", output::road_holding_csv(&result)),
        (
            "ranking.csv",
            crate::map_output::ranking_csv(&result, &stability),
        ),
    ];
    for (name, text) in &small {
        set.write(name, text.as_bytes())?;
    }
    let (fatigue_line, fatigue_result) = match &fatigue {
        Some(input) => {
            let (line, result) = crate::fatigue_output::write(&set, &study, input)?;
            (Some(line), Some(result))
        }
        None => (None, None),
    };
    if !sens.is_empty() {
        let items: Vec<(usize, &ridespec::study::Sensitivities)> =
            result.cases.iter().map(|c| c.number).zip(&sens).collect();
        set.write(
            "sensitivity.csv",
            crate::map_output::sensitivity_csv(&items).as_bytes(),
        )?;
    }
    let mut names: Vec<String> = ["frf.csv", "psd.csv"]
        .into_iter()
        .chain(small.iter().map(|(n, _)| *n))
        .chain(["stats.csv"])
        .chain(battery.as_ref().map(|_| "battery_test.csv"))
        .chain((!sens.is_empty()).then_some("sensitivity.csv"))
        .chain(fatigue.as_ref().map(|_| crate::fatigue_output::FILE))
        .map(str::to_string)
        .collect();
    names.push("summary.json".into());
    if std::env::var_os("RIDESPEC_TIMINGS").is_some() {
        eprintln!(
            "timings: load {:.1} ms, compute and stream the large tables {compute_ms:.1} ms, \
             small tables {:.1} ms",
            (tc - t0).as_secs_f64() * 1e3,
            tc.elapsed().as_secs_f64() * 1e3 - compute_ms
        );
    }
    let tr = Instant::now();
    let other = report::other_formulation(&study, report_opts)?;
    let bt_report = battery_test.map(|p| report::BatteryTestReport {
        path: p.display().to_string(),
        rows: bt_rows,
    });
    names.extend(report::write(
        &set,
        &study,
        profile.as_ref(),
        &result,
        report_opts,
        report::Extras {
            stability: Some(&stability),
            battery_test: bt_report.as_ref(),
            other: other.as_ref(),
            fatigue: fatigue_result.as_ref(),
        },
    )?);
    let report_ms = tr.elapsed().as_secs_f64() * 1e3;
    if std::env::var_os("RIDESPEC_TIMINGS").is_some() {
        eprintln!("timings: figures and report {report_ms:.1} ms");
    }
    set.write(
        "summary.json",
        output::summary_json(
            &study,
            &source,
            profile.as_ref(),
            &result,
            &names,
            compute_ms,
        )
        .as_bytes(),
    )?;
    set.commit()?;
    if !quiet {
        emit(&summary_table(
            &study,
            profile.as_ref(),
            &result,
            &stability,
            &names,
            out,
            t0,
        ));
        if let Some(line) = &fatigue_line {
            emit(line);
        }
        if let Some(o) = &other {
            emit(&formulation_table(&study, &result, o));
        }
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
    stability: &ridespec::study::RankStability,
    names: &[String],
    dir: &Path,
    t0: Instant,
) -> String {
    // `~` beside a rank that some perturbation family changes too often.
    let mark = |set: &str, c: usize| -> &'static str {
        stability
            .sets
            .iter()
            .find(|s| s.set == set)
            .and_then(|s| s.min_max.get(c))
            .map_or("", |cs| if cs.stable { "" } else { "~" })
    };
    let idx = result.index();
    let road = output::road_json(study, profile);
    let class = match profile {
        Some(p) => format!(
            "profile {} ({}; resolved from {:.4} cycles/m, at least {:.0} degrees of freedom per band)",
            p.path.display(),
            p.estimate.description,
            p.estimate.coverage.lowest_resolved_cpm,
            p.estimate.min_dof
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
        "Index `{}` over {} ({} over speeds, min–max normalised across these cases: it stretches any spread to 0–1; rank 1 = least vibration){}.\nΔ: change of the mean RMS against case 1; comfort: ISO 2631-1 seat total value and Annex C category.\n\n",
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
    let hv = study.headline_speed_mps();
    let hs = result
        .speeds_mps
        .iter()
        .position(|&v| (v - hv).abs() <= 1e-9 * v.abs().max(1.0));
    header.extend([
        "Δheave %".to_string(),
        "Δroll %".to_string(),
        "Δpitch %".to_string(),
        format!("comfort at {} m/s", report::sig(hv, 3)),
    ]);
    let pct: Vec<Vec<f64>> = ["heave_m", "roll_rad", "pitch_rad"]
        .iter()
        .map(|q| {
            result
                .column(q)
                .map_or(vec![f64::NAN; result.cases.len()], |k| {
                    result.change_vs_case_1_pct(k)
                })
        })
        .collect();
    let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut left = vec![false; hdr.len()];
    left[1] = true;
    left[hdr.len() - 1] = true;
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
            format!("{}{}", mark(&idx.set, c), idx.rank[c]),
        ];
        if let Some(b) = second {
            row.push(format!("{:.3}", b.index[c]));
            row.push(format!("{}{}", mark(&b.set, c), b.rank[c]));
        }
        for p in &pct {
            row.push(format!("{:+.2}", p[c]));
        }
        row.push(hs.and_then(|s| r.comfort.get(s)).map_or("-".into(), |x| {
            format!(
                "{} m/s² {}",
                report::sig(x.vibration_total_value_m_s2, 3),
                x.category.label()
            )
        }));
        t.row(row);
    }
    s.push_str(&t.render());
    let o = &stability.options;
    if stability
        .sets
        .iter()
        .any(|s| s.min_max.iter().any(|c| !c.stable))
    {
        s.push_str(&format!(
            "\n~ rank not stable: kept in fewer than {:.0} % of the cases left out, band lower edges {}–{} cycles/m, classes {}, or {} vehicles ±{:.0} % (ranking.csv)\n",
            100.0 * o.stable_fraction,
            o.band_lower_edges_cpm.first().copied().unwrap_or(0.0),
            o.band_lower_edges_cpm.last().copied().unwrap_or(0.0),
            o.classes.iter().map(|c| c.name()).collect::<Vec<_>>().join(""),
            o.draws,
            100.0 * o.spread,
        ));
    }
    s.push_str(&format!(
        "\nWrote {} files to {}/ in {:.0} ms: {}\n",
        names.len(),
        dir.display(),
        t0.elapsed().as_secs_f64() * 1e3,
        names.join(" ")
    ));
    s
}

/// `--compare-formulations`: per case the mean RMS of heave, roll and pitch under both
/// formulations, the change, and both ranks.
fn formulation_table(
    study: &Study,
    result: &ridespec::study::StudyResult,
    other: &ridespec::study::StudyResult,
) -> String {
    let (cons, printed) = if study.formulation == Formulation::Consistent {
        (result, other)
    } else {
        (other, result)
    };
    let (ic, ip) = (cons.index(), printed.index());
    let mut t = Table::new(
        &[
            "case",
            "heave mm",
            "printed",
            "Δ %",
            "roll deg",
            "printed",
            "Δ %",
            "pitch deg",
            "printed",
            "Δ %",
            "rank",
            "printed",
        ],
        &[false; 12],
    );
    let deg = 180.0 / std::f64::consts::PI;
    for c in 0..cons.cases.len().min(printed.cases.len()) {
        let mut row = vec![cons.cases[c].number.to_string()];
        for (q, scale) in [("heave_m", 1e3), ("roll_rad", deg), ("pitch_rad", deg)] {
            let a = cons.column(q).map_or(f64::NAN, |k| cons.mean_rms(c, k));
            let b = printed
                .column(q)
                .map_or(f64::NAN, |k| printed.mean_rms(c, k));
            row.push(report::sig(scale * a, 4));
            row.push(report::sig(scale * b, 4));
            row.push(format!("{:+.1}", 100.0 * (b - a) / a));
        }
        row.push(ic.rank[c].to_string());
        row.push(ip.rank[c].to_string());
        t.row(row);
    }
    format!(
        "\nFormulations: consistent against paper-as-printed (mean RMS over speeds; report.html has the details)\n\n{}",
        t.render()
    )
}

/// Refuses the flags written for the full car on a study of the quarter car, the half car or a
/// general model (docs/models.md#studies).
fn family_flags(
    kind: &str,
    formulation: Option<Formulation>,
    opts: &report::Options,
    sensitivities: bool,
) -> Result<(), UserError> {
    if let Some(f) = formulation.filter(|f| *f != Formulation::Consistent) {
        return Err(UserError(format!(
            "--formulation {}: the paper's printed equations are those of its full car; the {kind} model has the consistent equations only",
            f.name()
        )));
    }
    if opts.compare {
        return Err(UserError(format!(
            "--compare-formulations: the {kind} model has one formulation (the consistent equations)"
        )));
    }
    if sensitivities {
        return Err(UserError(format!(
            "--sensitivities: the analytic derivatives are those of the full car's parameters; the {kind} model's study runs without them"
        )));
    }
    Ok(())
}

/// Refuses a `[fatigue]` table in a study of the quarter car, the half car or a general model:
/// the study's fatigue runs on the full-car family.
fn refuse_fatigue(arg: &str, kind: &str) -> Result<(), UserError> {
    let path = Path::new(arg);
    let text = config::read_text(path)?;
    let has = toml::from_str::<toml::Table>(&text)
        .map(|t| t.contains_key("fatigue"))
        .unwrap_or(false);
    if has {
        let doc = config::Located::new(path, &text);
        return Err(doc.key_error(
            "fatigue",
            &format!(
                "the study's spectral fatigue runs on the full-car family, not on the {kind} model"
            ),
        ));
    }
    Ok(())
}
