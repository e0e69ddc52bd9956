//! `ridespec`: random-vibration analysis of road vehicles from the command line.

mod commands;
mod config;
mod figures;
mod output;
mod report;
mod table;
mod template;

use clap::{Parser, Subcommand};
use commands::{road as road_cmd, simulate as simulate_cmd};
use config::{StudySource, UserError};
use ridespec::conventions::Corner;
use ridespec::model::full_car::{outputs, DOF_NAMES};
use ridespec::model::{Formulation, FullCar};
use ridespec::study::{PsdSpeeds, Study};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;
use table::Table;

const AFTER_HELP: &str = "\
Examples:
  ridespec study paper --out results          the paper's study on the embedded default road
  ridespec init --out my_study.toml           write the paper study as an editable file
  ridespec study my_study.toml --out results  run an edited study
  ridespec modes --battery 0.3,-0.2           natural frequencies with the battery front right
  ridespec static --battery 0.6,0             static equilibrium with the battery far forward
  ridespec frf --battery 0,0                  FRF magnitudes at a few frequencies
  ridespec road synth --class B --out b.erd   synthesise a two-track class B road
  ridespec road psd b.erd --out road          its Welch spectra and ISO 8608 class
  ridespec road iri b.erd                     its IRI per track and per 100 m
  ridespec simulate --class B --speed-mps 20 --duration-s 60 --out sim
                                              time histories over a synthesised class B road
  ridespec simulate --road b.erd --speed-profile ramp.csv --distance-m 1500 --out sim
                                              the same while speeding up, with the running RMS

Conventions (SPEC §1): ISO 8855 axes, x forward, y left, z up; roll right side down positive,
pitch nose down positive; corners 1 FR, 2 FL, 3 RR, 4 RL; one-sided PSDs in Hz.";

#[derive(Parser)]
#[command(
    name = "ridespec",
    version,
    about = "Random-vibration analysis of road vehicles: modes, FRFs, response spectra and RMS over a speed sweep",
    after_help = AFTER_HELP
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a study (battery cases × speeds) and write CSV files and summary.json.
    #[command(after_help = "\
Examples:
  ridespec study paper --out results
  ridespec study paper --out results --formulation paper-as-printed
  ridespec study my_study.toml --out results --full-psd
  ridespec study paper --battery-test examples/battery_test/example_profile.csv
  ridespec study paper --out results --compare-formulations   report both formulations
  ridespec study paper --out results --no-figures             tables and report only, faster

STUDY is `paper` (the embedded study of SPEC §6) or a TOML file (see `ridespec init`).
Files written to --out: static.csv modes.csv mode_shapes.csv charpoly.csv frf.csv psd.csv
rms.csv index.csv comfort.csv stats.csv summary.json, and battery_test.csv with --battery-test;
report.html (self-contained: tables and every figure inline) and figures/*.svg, figures/*.png:
road, battery_positions, psd_speeds, psd_map, frf_bode, rms_vs_speed, static_rms, index_ranked,
mode_shapes, and formulations with --compare-formulations.")]
    Study {
        /// `paper` or a study TOML file.
        study: String,
        /// Output directory (created if missing).
        #[arg(long, short, default_value = "results")]
        out: PathBuf,
        /// Override the study's formulation.
        #[arg(long, value_parser = parse_formulation)]
        formulation: Option<Formulation>,
        /// Write response PSDs at every speed, not only the report speeds.
        #[arg(long)]
        full_psd: bool,
        /// Compare the battery acceleration PSD with a vibration test profile (CSV
        /// `freq_hz,psd_g2_per_hz`, log–log interpolated) in octave bands; writes battery_test.csv.
        #[arg(long, value_name = "FILE")]
        battery_test: Option<PathBuf>,
        /// Skip the figures (report.html is still written, with its tables).
        #[arg(long)]
        no_figures: bool,
        /// Figure files to write under figures/ (report.html always inlines the SVGs).
        #[arg(long, value_enum, default_value = "both", value_name = "FORMAT")]
        figures: figures::Formats,
        /// Also run the study under the other formulation and report the differences.
        #[arg(long)]
        compare_formulations: bool,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Write the paper study as a commented TOML file to edit.
    #[command(after_help = "\
Examples:
  ridespec init                       writes study.toml
  ridespec init --out ev.toml --force")]
    Init {
        /// File to write.
        #[arg(long, short, default_value = "study.toml")]
        out: PathBuf,
        /// Overwrite an existing file.
        #[arg(long)]
        force: bool,
    },
    /// Natural frequencies, damping ratios and dominant DoFs of one vehicle.
    #[command(after_help = "\
Examples:
  ridespec modes
  ridespec modes --battery 0.3,-0.2 --charpoly
  ridespec modes --vehicle my_car.toml --formulation paper-as-printed")]
    Modes {
        #[command(flatten)]
        vehicle: VehicleArgs,
        /// Also print the monic characteristic polynomial (paper Eq. 14).
        #[arg(long)]
        charpoly: bool,
        /// Also print the normalised mode shapes.
        #[arg(long)]
        shapes: bool,
    },
    /// Static equilibrium δ = K⁻¹W of one vehicle.
    #[command(after_help = "\
Examples:
  ridespec static
  ridespec static --battery -0.3,0.2")]
    Static {
        #[command(flatten)]
        vehicle: VehicleArgs,
    },
    /// Frequency response of heave, roll and pitch from each road input.
    #[command(after_help = "\
Examples:
  ridespec frf
  ridespec frf --battery 0.3,0.2 --freqs 0.5,1,1.5,2,5,10,11
  ridespec frf --points 200 --out frf.csv")]
    Frf {
        #[command(flatten)]
        vehicle: VehicleArgs,
        /// Frequencies to print, Hz (comma-separated). Default: the natural frequencies and a few
        /// decades around them.
        #[arg(long, value_delimiter = ',')]
        freqs: Option<Vec<f64>>,
        /// Instead of printing, write a log-spaced FRF (0.01–200 Hz) with this many points to --out.
        #[arg(long)]
        points: Option<usize>,
        /// CSV file for --points.
        #[arg(long, short)]
        out: Option<PathBuf>,
    },
    /// Road profiles: spectra and ISO 8608 class, synthesis, IRI.
    #[command(subcommand)]
    Road(RoadCommand),
    /// Drive the vehicle over a road profile at a constant speed or along a speed profile:
    /// time histories, statistics, the spectral estimate beside them, and figures.
    #[command(after_help = simulate_cmd::AFTER_HELP)]
    Simulate(simulate_cmd::SimulateArgs),
}

#[derive(Subcommand)]
enum RoadCommand {
    /// Welch spectra, coherence and the ISO 8608 fit of a measured profile (ERD or CSV).
    #[command(after_help = "\
Examples:
  ridespec road psd examples/roads/class_b_2km.erd --out road
  ridespec road psd profile.csv --segment-m 204.8 --overlap 0.5 --fit-band 0.05,2

Writes road_psd.csv (n_cpm,gll_m3,grr_m3,glr_re_m3,glr_im_m3,coherence,msc) and road_fit.json.")]
    Psd {
        /// Profile file (.erd or .csv).
        file: PathBuf,
        /// Output directory.
        #[arg(long, short, default_value = "road")]
        out: PathBuf,
        /// Welch segment length, m.
        #[arg(long, default_value_t = 102.4)]
        segment_m: f64,
        /// Segment overlap, a fraction in [0, 1).
        #[arg(long, default_value_t = 0.5)]
        overlap: f64,
        /// Band of the ISO 8608 fit N_LO,N_HI, cycles/m.
        #[arg(long, value_delimiter = ',', num_args = 2, default_values_t = [0.011, 2.83])]
        fit_band: Vec<f64>,
        /// ERD channel order when the labels do not name the sides.
        #[arg(long, value_enum, default_value = "left-right")]
        channels: road_cmd::Channels,
    },
    /// Synthesise a two-track profile from an ISO 8608 class or a power law (seeded).
    #[command(after_help = "\
Examples:
  ridespec road synth --class B --length-m 2000 --dx-m 0.1 --seed 8608 --out class_b.erd
  ridespec road synth --gd-n0-m3 1e-4 --waviness 2.5 --coherence independent --out r.csv
  ridespec road synth --class C --exact --method sinusoid --out exact.erd")]
    Synth(road_cmd::SynthArgs),
    /// International Roughness Index per track (ASTM E1926), whole profile and per segment.
    #[command(after_help = "\
Examples:
  ridespec road iri examples/roads/class_b_2km.erd
  ridespec road iri profile.csv --segment-m 50 --out iri_50m.csv")]
    Iri {
        /// Profile file (.erd or .csv).
        file: PathBuf,
        /// Reporting segment length, m.
        #[arg(long, default_value_t = 100.0)]
        segment_m: f64,
        /// CSV file for the segments.
        #[arg(long, short, default_value = "iri.csv")]
        out: PathBuf,
        /// ERD channel order when the labels do not name the sides.
        #[arg(long, value_enum, default_value = "left-right")]
        channels: road_cmd::Channels,
    },
}

#[derive(clap::Args)]
struct VehicleArgs {
    /// A vehicle preset (`paper-ev`) or a TOML file with a `[vehicle]` table.
    #[arg(long, default_value = "paper-ev")]
    vehicle: String,
    /// Battery position E,F in m (forward, left of the body CG).
    #[arg(long, value_parser = parse_battery, allow_hyphen_values = true)]
    battery: Option<(f64, f64)>,
    /// Formulation.
    #[arg(long, value_parser = parse_formulation, default_value = "consistent")]
    formulation: Formulation,
}

fn parse_formulation(s: &str) -> Result<Formulation, String> {
    s.parse()
        .map_err(|_| format!("unknown formulation `{s}`; use `consistent` or `paper-as-printed`"))
}

fn parse_battery(s: &str) -> Result<(f64, f64), String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        return Err(format!(
            "expected E,F in metres (for example 0.3,-0.2), got `{s}`"
        ));
    }
    let num = |p: &str, what: &str| -> Result<f64, String> {
        let v: f64 = p
            .parse()
            .map_err(|_| format!("{what} `{p}` is not a number"))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("{what} must be finite, got `{p}`"))
        }
    };
    Ok((num(parts[0], "E")?, num(parts[1], "F")?))
}

fn main() {
    let cli = Cli::parse();
    let code = match run(cli) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            2
        }
    };
    std::process::exit(code);
}

/// Prints to stdout; a closed pipe (`ridespec modes | head`) ends quietly.
fn emit(text: &str) {
    let mut out = std::io::stdout().lock();
    if out
        .write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .is_err()
    {
        std::process::exit(0);
    }
}

fn run(cli: Cli) -> Result<(), UserError> {
    match cli.command {
        Command::Study {
            study,
            out,
            formulation,
            full_psd,
            battery_test,
            no_figures,
            figures,
            compare_formulations,
            quiet,
        } => run_study(
            &study,
            &out,
            formulation,
            full_psd,
            battery_test.as_deref(),
            report::Options {
                figures: !no_figures,
                formats: figures,
                compare: compare_formulations,
            },
            quiet,
        ),
        Command::Init { out, force } => {
            if out.exists() && !force {
                return Err(UserError(format!(
                    "{}: already exists; pass --force to overwrite it",
                    out.display()
                )));
            }
            output::write_atomic(&out, template::study_toml(&Study::paper()).as_bytes())?;
            emit(&format!(
                "wrote {}: the paper study. Edit it, then run\n  ridespec study {} --out results\n",
                out.display(),
                out.display()
            ));
            Ok(())
        }
        Command::Modes {
            vehicle,
            charpoly,
            shapes,
        } => run_modes(&vehicle, charpoly, shapes),
        Command::Static { vehicle } => run_static(&vehicle),
        Command::Frf {
            vehicle,
            freqs,
            points,
            out,
        } => run_frf(&vehicle, freqs, points, out),
        Command::Simulate(args) => simulate_cmd::run(&args),
        Command::Road(cmd) => {
            let text = match cmd {
                RoadCommand::Psd {
                    file,
                    out,
                    segment_m,
                    overlap,
                    fit_band,
                    channels,
                } => road_cmd::psd(
                    &file,
                    &out,
                    segment_m,
                    overlap,
                    (fit_band[0], fit_band[1]),
                    channels,
                )?,
                RoadCommand::Synth(args) => road_cmd::synth_cmd(&args)?,
                RoadCommand::Iri {
                    file,
                    segment_m,
                    out,
                    channels,
                } => road_cmd::iri_cmd(&file, segment_m, &out, channels)?,
            };
            emit(&text);
            Ok(())
        }
    }
}

fn vehicle_of(args: &VehicleArgs) -> Result<(FullCar, ridespec::model::LinearModel), UserError> {
    let mut car = config::vehicle_arg(&args.vehicle)?;
    if let Some((e, f)) = args.battery {
        car = car.with_battery_at(e, f);
    }
    let model = car.linear_model(args.formulation)?;
    Ok((car, model))
}

fn describe(car: &FullCar, f: Formulation) -> String {
    format!(
        "battery {:.0} kg at e = {} m, f = {} m; {} formulation",
        car.battery.mass_kg,
        car.battery.e_m,
        car.battery.f_m,
        f.name()
    )
}

fn run_modes(args: &VehicleArgs, charpoly: bool, shapes: bool) -> Result<(), UserError> {
    let (car, model) = vehicle_of(args)?;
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
        ],
        &[false, false, false, false, false, true, false],
    );
    for (k, m) in modal.modes.iter().enumerate() {
        t.row(vec![
            format!("{}", k + 1),
            format!("{:.4}", m.freq_hz),
            format!("{:.3}", m.omega_rad_s),
            format!("{:.4}", m.damped_freq_hz),
            format!("{:.4}", m.damping_ratio),
            DOF_NAMES[m.dominant_dof].to_string(),
            format!("{:.0} %", 100.0 * m.dominant_share),
        ]);
    }
    let mut s = format!(
        "Modes of `{}` ({})\n\n",
        args.vehicle,
        describe(&car, args.formulation)
    );
    s.push_str(&t.render());
    if shapes {
        s.push_str("\nMode shapes (largest component = 1; magnitude and phase in degrees)\n\n");
        let mut header = vec!["mode".to_string()];
        header.extend(DOF_NAMES.iter().map(|d| d.to_string()));
        let hdr: Vec<&str> = header.iter().map(|h| h.as_str()).collect();
        let mut t = Table::new(&hdr, &[false; 8]);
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
    if charpoly {
        s.push_str("\nCharacteristic polynomial det(s²M + sC + K)/det(M) (paper Eq. 14)\n\n");
        let deg = modal.charpoly.len() - 1;
        let mut t = Table::new(&["power", "coefficient"], &[false, false]);
        for (k, c) in modal.charpoly.iter().enumerate() {
            t.row(vec![format!("s^{}", deg - k), format!("{c:.6e}")]);
        }
        s.push_str(&t.render());
    }
    emit(&s);
    Ok(())
}

fn run_static(args: &VehicleArgs) -> Result<(), UserError> {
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
    for c in Corner::ALL {
        let i = c.index();
        t.row(vec![
            format!("tyre load {}", c.tag()),
            format!("{:.1}", -car.tyre_stiffness_n_per_m[i] * q[3 + i]),
            "N".into(),
        ]);
    }
    emit(&format!(
        "Static equilibrium δ = K⁻¹W of `{}` ({}), from the unloaded springs\n\n{}",
        args.vehicle,
        describe(&car, args.formulation),
        t.render()
    ));
    Ok(())
}

fn run_frf(
    args: &VehicleArgs,
    freqs: Option<Vec<f64>>,
    points: Option<usize>,
    out: Option<PathBuf>,
) -> Result<(), UserError> {
    let (car, model) = vehicle_of(args)?;
    let rows = outputs::body_displacements();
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
                        output::base_name(&row.name, &row.unit),
                        model.inputs[j].name,
                        h.norm(),
                        h.arg().to_degrees(),
                        row.unit
                    ));
                }
            }
        }
        output::write_atomic(&path, s.as_bytes())?;
        emit(&format!("wrote {} ({n} frequencies)\n", path.display()));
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
    let mut header = vec!["freq Hz".to_string()];
    for row in &rows {
        for inp in &model.inputs {
            header.push(format!(
                "|{}/{}| {}/m",
                output::base_name(&row.name, &row.unit),
                inp.name,
                if row.unit == "m" { "mm/mm" } else { "deg" }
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
        let mut cells = vec![format!("{f:.3}")];
        for (o, row) in out_rows.iter().zip(&rows) {
            for h in o.at(k) {
                let m = h.norm();
                cells.push(if row.unit == "m" {
                    format!("{m:.4}")
                } else {
                    format!("{:.4}", m.to_degrees())
                });
            }
        }
        t.row(cells);
    }
    emit(&format!(
        "FRF magnitudes of `{}` ({}): heave in m per m of road, roll and pitch in degrees per m\n\n{}",
        args.vehicle,
        describe(&car, args.formulation),
        t.render()
    ));
    Ok(())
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
                .map_err(|e| UserError(format!("{}: {e}", path.display())))?;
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
