//! `ridespec simulate`: drive the model over a two-track profile at a constant speed or along a
//! speed profile, streaming the time histories to disk.
//!
//! Everything is checked before the output directory is touched; every file goes into an
//! [`OutputSet`] swapped in whole at the end (a failed run leaves the previous one intact):
//! `time.csv` and `running_rms.csv` stream through a fixed buffer. Memory does not grow with the duration: the histories are
//! never held, the statistics are running sums, and the running RMS keeps one window of block
//! sums. (A synthesised road is one period of at most [`MAX_SYNTH_M`] that the run wraps
//! around.)

use crate::args::{closed, ChannelArgs, DefaultDir, FigureArgs, OutDirArg, Quiet, VehicleArgs};
use crate::config;
use crate::error::UserError;
use crate::figures::simulate as sim_figs;
use crate::output::{self, num, OutputSet};
use crate::road_file::load_profile;
use crate::table::{self, Table};
use ridespec::model::full_car::outputs;
use ridespec::road::synth::{self, SynthesisOptions};
use ridespec::road::{Coherence, IsoClass, Profile, RoadSpectrum, TrackPsd, DEFAULT_BAND_CPM};
use ridespec::sim::{Drive, RoadSampler, RunningRms, SpeedProfile, Stop, TimeStats};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

/// The examples and file list of `ridespec simulate --help`.
pub(crate) const AFTER_HELP: &str = "\
Examples:
  ridespec simulate --class B --speed-mps 20 --duration-s 60 --out sim
  ridespec simulate --road examples/roads/class_b_2km.erd --battery 0.3,-0.2 --speed-mps 25 \\
      --distance-m 1900 --out sim
  ridespec simulate --class A --speed-profile ramp.csv --duration-s 80 --window-s 10 --out sim
  ridespec simulate --class C --speed-mps 30 --duration-s 3600 --every 100 --out long
  ridespec simulate --class B --speed-mps 20 --duration-s 60 --figures svg --out sim
  ridespec simulate --vehicle half-car --class B --speed-mps 20 --duration-s 60 --out sim

The speed profile is a CSV with the header `time_s,speed_mps` or `distance_m,speed_mps`
(linear between rows, end speeds held). The front axle starts at the profile's first sample,
the rear axle runs the wheelbase behind it (on a flat lead-in for a profile file; a
synthesised profile is periodic and wraps around). The model starts at static equilibrium plus
the quasi-static response to the first road sample, at rest. Outputs are about static
equilibrium.

Files written to --out:
  time.csv          time_s,distance_m,speed_mps, every catalogue quantity, the road inputs u_*_m
  time_stats.csv    quantity,unit,mean,rms,std,peak,crest_factor,vdv, and at a constant speed
                    spectral_rms,ratio (ratio = std / spectral RMS for the same road spectrum)
  running_rms.csv   speed profiles: time_s,distance_m,speed_mps (window centre), then per
                    quantity <name>_running_rms<unit> and <name>_qs_rms<unit> (spectral RMS at
                    the instantaneous speed)
  simulate.json     inputs, step, conventions, the files written
  figures/histories.svg|png
                    the main histories against time: body heave (mm), roll and pitch (deg),
                    seat and battery acceleration (m/s²), suspension travel and dynamic tyre
                    force per corner (mm, N), road inputs (mm); a min/max envelope of 1000 time
                    buckets, so peaks show and the files stay small for any duration
  figures/running_rms_time.svg|png, figures/running_rms_speed.svg|png
                    speed profiles: running RMS (solid) vs quasi-stationary estimate (dashed) of
                    seat and battery acceleration, heave, pitch, tyre force and suspension
                    travel FL, against time and against speed
--figures svg|png|both picks the figure files (default both); --no-figures skips them.
The spectral estimate uses the class PSD of a synthesised road, or the spectra of a profile
file estimated as `ridespec study` does with `[road] profile`: an end-matched whole-profile
periodogram smoothed over 1/12-octave bands of at least 4 bins, resolved from 8 cycles per
profile length (simulate.json records the estimator, its bands and their degrees of freedom;
a profile too short for the band's lower edge gets a warning with the variance it lacks).
Speeds above 100 m/s (360 km/h) are refused. A run whose output is estimated above 10 GB is
refused before it starts unless --force is given (--every N makes time.csv smaller).";

/// Longest synthesised road, m: longer runs wrap around its period.
pub const MAX_SYNTH_M: f64 = 20_000.0;

/// Shortest synthesised road, m: its lines `1/P` apart must resolve the steep low end of the
/// road spectrum (the line sum over-weights the band's first lines by about `1/(P·n_min)`).
pub const MIN_SYNTH_M: f64 = 4_000.0;

/// Highest speed simulated, m/s (360 km/h): above it no road vehicle drives, and the study of
/// a road profile at such a speed says nothing about one.
pub const MAX_SPEED_MPS: f64 = 100.0;

/// Largest estimated output (time.csv and running_rms.csv) a run writes without `--force`,
/// bytes (10 GB).
pub const MAX_OUTPUT_BYTES: f64 = 10e9;

/// Speeds of the quasi-stationary table (interpolated linearly in between).
const QS_SPEEDS: usize = 41;

/// Lowest speed at which a spectral estimate is given, m/s: below it the road band reaches
/// below the 0.01 Hz bottom of the spectral grid.
const QS_MIN_SPEED: f64 = 1.0;

#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("road_source").required(true).args(["road", "class"])))]
#[command(group(clap::ArgGroup::new("speed").required(true).args(["speed_mps", "speed_profile"])))]
#[command(group(clap::ArgGroup::new("length").required(true).args(["duration_s", "distance_m"])))]
pub(crate) struct SimulateArgs {
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Road profile file (.erd or .csv); a single track drives both sides.
    #[arg(long, value_name = "FILE")]
    road: Option<PathBuf>,
    /// Instead of a file, synthesise an ISO 8608 class A–H road (mean of the class, isotropic
    /// coherence, band 0.011–2.83 cycles/m, seeded, periodic).
    #[arg(long, value_parser = closed::<IsoClass>())]
    class: Option<IsoClass>,
    /// Seed of the synthesised road.
    #[arg(long, default_value_t = 1, value_parser = crate::args::whole::<u64>)]
    seed: u64,
    /// Sample spacing of the synthesised road, m.
    #[arg(long, default_value_t = 0.05, allow_hyphen_values = true)]
    dx_m: f64,
    #[command(flatten)]
    channels: ChannelArgs,
    /// Constant speed, m/s.
    #[arg(long, allow_hyphen_values = true)]
    speed_mps: Option<f64>,
    /// Speed profile CSV: header `time_s,speed_mps` or `distance_m,speed_mps`, linear between
    /// rows, end speeds held.
    #[arg(long, value_name = "FILE")]
    speed_profile: Option<PathBuf>,
    /// Simulated time, s.
    #[arg(long, allow_hyphen_values = true)]
    duration_s: Option<f64>,
    /// Distance for the front axle to travel, m.
    #[arg(long, allow_hyphen_values = true)]
    distance_m: Option<f64>,
    /// Time step, s. Default: from the highest natural frequency (20 steps per period) and the
    /// road spacing (a whole number of steps per sample at the top speed).
    #[arg(long, allow_hyphen_values = true)]
    step_s: Option<f64>,
    /// Run even when the estimated output exceeds 10 GB (time.csv at about 20 bytes a value);
    /// without it such a run is refused before it starts.
    #[arg(long)]
    force: bool,
    /// Write every N-th sample to time.csv (statistics use every sample).
    #[arg(long, default_value_t = 1, value_parser = crate::args::whole::<u64>)]
    every: u64,
    /// Window of the running RMS (speed profiles), s.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    window_s: f64,
    #[command(flatten)]
    figures: FigureArgs,
    #[command(flatten)]
    out: OutDirArg<SimDir>,
    #[command(flatten)]
    quiet: Quiet,
}

/// `sim`, the default `--out` of a simulation.
#[derive(Clone)]
pub(crate) struct SimDir;

impl DefaultDir for SimDir {
    const DIR: &'static str = "sim";
}

fn bad(flag: &str, msg: impl std::fmt::Display) -> UserError {
    UserError(format!("{flag}: {msg}"))
}

fn positive(flag: &str, v: f64) -> Result<f64, UserError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(bad(
            flag,
            format!("must be a finite number above 0, got {v}"),
        ))
    }
}

/// Line and column (in characters) of the first row of a speed profile's text whose speed is
/// `v`, read row by row as `SpeedProfile::parse_csv` reads them (a byte-order mark dropped,
/// blank and `#` lines skipped, the header first, the speed second): where an error about that
/// speed points.
fn place_of_speed(text: &str, v: f64) -> Option<(usize, usize)> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .skip(1)
        .find_map(|(i, line)| {
            let (first, speed) = line.split_once(',')?;
            if speed.trim().parse::<f64>().ok()? != v {
                return None;
            }
            let lead = speed.chars().take_while(|c| c.is_whitespace()).count();
            Some((i + 1, first.chars().count() + 1 + lead + 1))
        })
}

/// Where the road came from.
enum RoadSource {
    File { path: PathBuf, sha256: String },
    Synth { class: IsoClass, seed: u64 },
}

/// `ridespec simulate`.
pub(crate) fn run(a: &SimulateArgs) -> Result<(), UserError> {
    let t0 = Instant::now();
    let points = [outputs::default_seat()];
    let vehicle = super::models::SimVehicle::new(&a.vehicle, &points)?;
    let model = &vehicle.model;

    // Speed.
    let mut speed_text = None;
    let speed = match (a.speed_mps, &a.speed_profile) {
        (Some(v), _) => SpeedProfile::Constant(positive("--speed-mps", v)?),
        (None, Some(path)) => {
            let text = config::read_text(path)?;
            let p = SpeedProfile::parse_csv(&text).map_err(|e| crate::error::in_file(path, e))?;
            speed_text = Some(text);
            p
        }
        (None, None) => return Err(UserError("give --speed-mps or --speed-profile".into())),
    };
    let constant = matches!(speed, SpeedProfile::Constant(_));
    let top = speed.speed_range().1;
    if top > MAX_SPEED_MPS {
        let what = match (&a.speed_profile, &speed_text) {
            (Some(p), Some(text)) => match place_of_speed(text, top) {
                Some((line, col)) => {
                    format!("{}:{line}:{col}: the speed profile reaches", p.display())
                }
                None => format!("{}: the speed profile reaches", p.display()),
            },
            _ => "--speed-mps:".to_string(),
        };
        return Err(UserError(format!(
            "{what} {top} m/s, above the {MAX_SPEED_MPS} m/s (360 km/h) that ridespec simulates for road vehicles"
        )));
    }
    let speed_name = |e: ridespec::Error| match &a.speed_profile {
        Some(p) => UserError(format!("{}: {}", p.display(), reason(e))),
        None => UserError(format!("--speed-mps: {}", reason(e))),
    };
    let stop = match (a.duration_s, a.distance_m) {
        (Some(t), _) => Stop::Duration(positive("--duration-s", t)?),
        (None, Some(d)) => Stop::Distance(positive("--distance-m", d)?),
        (None, None) => return Err(UserError("give --duration-s or --distance-m".into())),
    };
    let duration = match stop {
        Stop::Duration(t) => t,
        Stop::Distance(d) => speed.time_to_distance(d).map_err(speed_name)?,
    };
    let reach = {
        let mut k = speed.kinematics();
        k.advance_to(duration);
        k.distance_m()
    };
    if a.every == 0 {
        return Err(bad("--every", "must be at least 1"));
    }
    let window_s = positive("--window-s", a.window_s)?;

    // Road.
    let mut estimate_summary: Option<ridespec::road::EstimateSummary> = None;
    let (profile, source, periodic, road_spectrum): (
        Profile,
        RoadSource,
        bool,
        Option<RoadSpectrum>,
    ) = match (&a.road, &a.class) {
        (Some(path), _) => {
            let loaded = load_profile(path, a.channels.channels)?;
            let p = loaded.profile;
            if reach > p.length_m() * (1.0 + 1e-12) {
                return Err(UserError(format!(
                        "{}: the profile is {:.3} m long, but the run takes the front axle to {reach:.3} m; shorten --duration-s/--distance-m or use a longer profile",
                        path.display(),
                        p.length_m()
                    )));
            }
            let spectrum = profile_spectrum(&p).map(|(road, summary)| {
                if let Some(w) = summary.coverage.warning() {
                    super::warn(&w);
                }
                estimate_summary = Some(summary);
                road
            });
            (
                p,
                RoadSource::File {
                    path: path.clone(),
                    sha256: loaded.sha256,
                },
                false,
                spectrum,
            )
        }
        (None, Some(c)) => {
            let class = *c;
            let dx = positive("--dx-m", a.dx_m)?;
            let road = RoadSpectrum::new(
                TrackPsd::iso8608(class, Default::default()),
                match vehicle.track_width_m {
                    Some(b) => Coherence::Isotropic {
                        track_spacing_m: b,
                        waviness: 2.0,
                    },
                    // Every input runs in one track: the other track does not enter.
                    None => Coherence::Identical,
                },
                DEFAULT_BAND_CPM,
            )
            .map_err(|e| bad("--class", e))?;
            let length = reach.clamp(MIN_SYNTH_M, MAX_SYNTH_M);
            let opts = SynthesisOptions::new(length, dx, a.seed);
            let p = synth::synthesize(&road, &opts).map_err(|e| bad("--dx-m", reason(e)))?;
            (
                p,
                RoadSource::Synth {
                    class,
                    seed: a.seed,
                },
                true,
                Some(road),
            )
        }
        (None, None) => return Err(UserError("give --road FILE or --class".into())),
    };

    // Step.
    let (v_lo, v_hi) = speed.speed_range();
    let h = match a.step_s {
        Some(h) => positive("--step-s", h)?,
        None => ridespec::sim::default_step(model, profile.dx_m, v_hi)?,
    };
    let steps = (duration / h).ceil();
    if steps > 1e11 {
        return Err(bad(
            "--step-s",
            format!("{steps:e} steps is more than one run takes; use a larger step"),
        ));
    }

    let rows = &vehicle.rows;
    let sampler = RoadSampler::new(model, &profile, periodic)?;
    let mut drive = Drive::new(model, rows, sampler, &speed, h, stop).map_err(|e| match e {
        ridespec::Error::InvalidParameter { key, reason } if key == "speed_profile" => {
            speed_name(ridespec::Error::InvalidParameter { key, reason })
        }
        other => UserError(other.to_string()),
    })?;

    // Spectral estimates: at the constant speed, or tabulated over the profile's speeds.
    let spectral: Option<Vec<f64>> = match (&speed, &road_spectrum) {
        (SpeedProfile::Constant(v), Some(road)) if *v >= QS_MIN_SPEED => {
            Some(vehicle.spectral_rms(road, &[*v])?.swap_remove(0))
        }
        _ => None,
    };
    let qs = match (&speed, &road_spectrum) {
        (SpeedProfile::Constant(_), _) | (_, None) => None,
        (_, Some(road)) if v_hi >= QS_MIN_SPEED => {
            Some(vehicle.quasi_stationary(road, (v_lo.max(QS_MIN_SPEED), v_hi), QS_SPEEDS)?)
        }
        _ => None,
    };

    // Running RMS: blocks of a twentieth of the window.
    let blocks = 20usize;
    let block_len = ((window_s / h / blocks as f64).round() as usize).max(1);
    if !constant && (block_len * blocks) as f64 * h > duration {
        return Err(bad(
            "--window-s",
            format!("the running-RMS window {window_s} s is longer than the run ({duration:.3} s)"),
        ));
    }

    // The output's size, estimated before anything is written.
    let columns = 3 + rows.len() + model.inputs.len();
    let mut estimate = (steps / a.every as f64).ceil() * columns as f64 * 20.0;
    if !constant {
        estimate += (steps / block_len as f64).ceil() * (3 + 2 * rows.len()) as f64 * 20.0;
    }
    if estimate > MAX_OUTPUT_BYTES && !a.force {
        return Err(UserError(format!(
            "the run would write about {:.1} GB ({steps:e} steps × {columns} columns in time.csv), \
             more than the {:.0} GB limit; write fewer rows with --every N, shorten the run, or \
             give --force",
            estimate / 1e9,
            MAX_OUTPUT_BYTES / 1e9
        )));
    }

    // Everything is checked: write.
    let dir = OutputSet::create(&a.out.out)?;
    let mut time_csv = dir.file("time.csv")?;
    let mut header = String::from("time_s,distance_m,speed_mps");
    for r in rows {
        header.push(',');
        header.push_str(&r.name);
    }
    for i in &model.inputs {
        header.push_str(&format!(",{}_m", i.name));
    }
    header.push('\n');
    time_csv.write_str(&header)?;
    let mut running_csv = if constant {
        None
    } else {
        let mut s = dir.file("running_rms.csv")?;
        let mut head = String::from("time_s,distance_m,speed_mps");
        for r in rows {
            let (base, suffix) = split_unit(&r.name, r.unit);
            head.push_str(&format!(
                ",{base}_running_rms{suffix},{base}_qs_rms{suffix}"
            ));
        }
        head.push('\n');
        s.write_str(&head)?;
        Some(s)
    };

    let bar = if !a.quiet.quiet && std::io::stderr().is_terminal() && drive.steps() > 200_000 {
        let pb = indicatif::ProgressBar::new(drive.steps());
        pb.set_style(
            indicatif::ProgressStyle::with_template(
                "simulate [{bar:30}] {percent}% {elapsed} (eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        pb
    } else {
        indicatif::ProgressBar::hidden()
    };

    let mut stats = TimeStats::new(rows.len(), h);
    let mut running = RunningRms::new(rows.len(), block_len, blocks)?;
    // Kinematics at each block end, to place each window at its centre.
    let mut block_ends: std::collections::VecDeque<(f64, f64, f64)> =
        std::collections::VecDeque::with_capacity(blocks + 1);
    let mut line = String::with_capacity(64 * (rows.len() + 8));
    let mut io_error: Option<UserError> = None;
    let mut written: u64 = 0;
    let mut windows: u64 = 0;
    let every = a.every;
    // The figures' envelopes, filled as the run streams (bounded memory).
    let row_names: Vec<String> = rows.iter().map(|r| r.name.clone()).collect();
    let input_names: Vec<String> = model
        .inputs
        .iter()
        .map(|i| format!("{}_m", i.name))
        .collect();
    let mut hist = (!a.figures.no_figures)
        .then(|| sim_figs::Histories::new(drive.steps() as f64 * h, &row_names, &input_names));
    let mut run_fig = (!a.figures.no_figures && !constant)
        .then(|| sim_figs::RunningSeries::new((block_len * blocks) as f64 * h, &row_names));
    drive.run(|s| {
        stats.push(s.outputs);
        if let Some(hs) = hist.as_mut() {
            hs.push(s.time_s, s.outputs, s.inputs_m);
        }
        if s.index % every == 0 {
            line.clear();
            num(&mut line, s.time_s);
            line.push(',');
            num(&mut line, s.distance_m);
            line.push(',');
            num(&mut line, s.speed_mps);
            for &y in s.outputs.iter().chain(s.inputs_m) {
                line.push(',');
                num(&mut line, y);
            }
            line.push('\n');
            if let Err(e) = time_csv.write_str(&line) {
                io_error = Some(e);
                return false;
            }
            written += 1;
        }
        if let Some(csv) = running_csv.as_mut() {
            if s.index > 0 {
                let full = running.push(s.outputs);
                if running.block_done() {
                    block_ends.push_back((s.time_s, s.distance_m, s.speed_mps));
                    if block_ends.len() > blocks / 2 + 1 {
                        block_ends.pop_front();
                    }
                }
                if let Some(rms) = full {
                    // The window is the last `blocks` blocks; its centre is the end of the
                    // block `blocks/2` back.
                    let (t, x, v) = block_ends[0];
                    let est = qs.as_ref().and_then(|q| q.rms_at(v));
                    if let Some(f) = run_fig.as_mut() {
                        f.push(t, v, &rms, est.as_deref());
                    }
                    line.clear();
                    num(&mut line, t);
                    line.push(',');
                    num(&mut line, x);
                    line.push(',');
                    num(&mut line, v);
                    for (i, r) in rms.iter().enumerate() {
                        line.push(',');
                        num(&mut line, *r);
                        line.push(',');
                        if let Some(e) = &est {
                            num(&mut line, e[i]);
                        }
                    }
                    line.push('\n');
                    if let Err(e) = csv.write_str(&line) {
                        io_error = Some(e);
                        return false;
                    }
                    windows += 1;
                }
            }
        }
        if s.index & 0xffff == 0 {
            bar.set_position(s.index);
        }
        true
    })?;
    bar.finish_and_clear();
    if let Some(e) = io_error {
        return Err(e);
    }
    time_csv.finish()?;
    let mut files = vec!["time.csv".to_string()];
    if let Some(csv) = running_csv {
        csv.finish()?;
        files.push("running_rms.csv".into());
    }

    // Figures.
    if let Some(hs) = &hist {
        let what = run_description(&source, &speed, drive.steps() as f64 * h);
        let input = sim_figs::SimInput {
            what,
            histories: hs,
            running: run_fig.as_ref(),
        };
        let rendered = sim_figs::render_all(&input, a.figures.figures).map_err(UserError)?;
        for (name, bytes) in &rendered {
            dir.write(&format!("figures/{name}"), bytes)?;
            files.push(format!("figures/{name}"));
        }
    }

    // time_stats.csv.
    let st = stats.finish();
    let mut s = String::from("quantity,unit,mean,rms,std,peak,crest_factor,vdv");
    if spectral.is_some() {
        s.push_str(",spectral_rms,ratio");
    }
    s.push('\n');
    for (i, (r, q)) in rows.iter().zip(&st).enumerate() {
        s.push_str(&format!("{},{}", r.name, r.unit));
        for x in [q.mean, q.rms, q.std, q.peak, q.crest_factor, q.vdv] {
            s.push(',');
            num(&mut s, x);
        }
        if let Some(sp) = &spectral {
            s.push(',');
            num(&mut s, sp[i]);
            s.push(',');
            num(&mut s, if sp[i] > 0.0 { q.std / sp[i] } else { f64::NAN });
        }
        s.push('\n');
    }
    dir.write("time_stats.csv", s.as_bytes())?;
    files.push("time_stats.csv".into());
    files.push("simulate.json".into());

    let road_json = match &source {
        RoadSource::File { path, sha256 } => serde_json::json!({
            "kind": "profile",
            "path": path.display().to_string(),
            "sha256": sha256,
            "samples": profile.len(),
            "dx_m": profile.dx_m,
            "length_m": profile.length_m(),
            "single_track": profile.single_track,
            "spectral_estimate": match &estimate_summary {
                Some(e) => serde_json::to_value(e).unwrap_or_default(),
                None => serde_json::json!("none: the profile is too short for a spectral estimate"),
            },
        }),
        RoadSource::Synth { class, seed } => serde_json::json!({
            "kind": "synthesised",
            "iso8608_class": class.letter().to_string(),
            "bound": "mean",
            "coherence": "isotropic",
            "band_cpm": [DEFAULT_BAND_CPM.0, DEFAULT_BAND_CPM.1],
            "seed": seed,
            "dx_m": profile.dx_m,
            "period_m": profile.len() as f64 * profile.dx_m,
            "periodic": true,
            "spectral_estimate": "the class PSD and isotropic coherence it was synthesised from",
        }),
    };
    let speed_json = match &speed {
        SpeedProfile::Constant(v) => serde_json::json!({"kind": "constant", "speed_mps": v}),
        SpeedProfile::Time { time_s, .. } => serde_json::json!({
            "kind": "time", "file": a.speed_profile.as_ref().map(|p| p.display().to_string()),
            "rows": time_s.len(), "min_mps": v_lo, "max_mps": v_hi,
        }),
        SpeedProfile::Distance { distance_m, .. } => serde_json::json!({
            "kind": "distance", "file": a.speed_profile.as_ref().map(|p| p.display().to_string()),
            "rows": distance_m.len(), "min_mps": v_lo, "max_mps": v_hi,
        }),
    };
    let json = serde_json::json!({
        "ridespec_version": env!("CARGO_PKG_VERSION"),
        "command": std::env::args().skip(1).collect::<Vec<_>>(),
        "vehicle": a.vehicle.vehicle,
        "model": vehicle.kind(),
        "battery": vehicle.battery_json(),
        "formulation": a.vehicle.formulation.name(),
        "road": road_json,
        "speed": speed_json,
        "time_step_s": h,
        "steps": drive.steps(),
        "duration_s": drive.steps() as f64 * h,
        "distance_m": reach,
        "samples_written": written,
        "write_every": every,
        "running_rms": if constant { serde_json::Value::Null } else { serde_json::json!({
            "window_s": (block_len * blocks) as f64 * h,
            "windows": windows,
            "rows_at": "window centre",
            "quasi_stationary": "spectral RMS at the speed of the window centre, linear in mean square between tabulated speeds",
        })},
        "conventions": {
            "outputs": "about static equilibrium (add static.csv-style δ_st for absolute values)",
            "distance_m": "front-axle position from the profile's first sample; rear axle at distance − wheelbase",
            "initial_state": "static equilibrium plus the quasi-static response K⁻¹F_k·u(0), at rest",
            "inputs": "road elevation under each tyre, linear interpolation of the profile",
            "vdv": "(∫ y⁴ dt)^(1/4), unweighted, in unit·s^(1/4): m/s^1.75 for an acceleration",
            "ratio": "std / spectral_rms (the spectral estimate is about the mean)",
        },
        "files": files,
    });
    dir.write(
        "simulate.json",
        serde_json::to_string_pretty(&json)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    dir.commit()?;

    if !a.quiet.quiet {
        super::emit(&summary(
            rows,
            &st,
            spectral.as_deref(),
            &speed,
            h,
            drive.steps(),
            reach,
            &files,
            &a.out.out,
            t0,
        ));
    }
    Ok(())
}

/// "class B road (seed 1), 20 m/s, 60 s" for the figure titles.
fn run_description(source: &RoadSource, speed: &SpeedProfile, duration_s: f64) -> String {
    let road = match source {
        RoadSource::File { path, .. } => path
            .file_name()
            .map_or("profile".into(), |n| n.to_string_lossy().into_owned()),
        RoadSource::Synth { class, seed } => {
            format!("ISO class {} road (seed {seed})", class.letter())
        }
    };
    let sp = match speed {
        SpeedProfile::Constant(v) => format!("{} m/s", num_short(*v)),
        _ => {
            let (lo, hi) = speed.speed_range();
            format!("{}–{} m/s", num_short(lo), num_short(hi))
        }
    };
    format!("{road}, {sp}, {} s", num_short(duration_s))
}

/// A number for a title: at most three decimals, no trailing zeros.
fn num_short(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The default spectral estimate of a profile (the smoothed periodogram, as a study on that
/// profile uses it) and its summary; `None` when the profile is too short.
fn profile_spectrum(p: &Profile) -> Option<(RoadSpectrum, ridespec::road::EstimateSummary)> {
    let opts = ridespec::road::ProfileSpectrumOptions::default();
    RoadSpectrum::from_profile(p, &opts)
        .ok()
        .map(|(road, est)| (road, est.summary(opts.band_cpm)))
}

fn reason(e: ridespec::Error) -> String {
    match e {
        ridespec::Error::InvalidParameter { reason, .. } => reason,
        other => other.to_string(),
    }
}

/// `heave_m` → (`heave`, `_m`); a name without a unit suffix keeps an empty suffix.
fn split_unit(name: &str, unit: ridespec::model::Unit) -> (String, String) {
    let base = output::base_name(name, unit);
    let suffix = name[base.len()..].to_string();
    (base, suffix)
}

#[allow(clippy::too_many_arguments)]
fn summary(
    rows: &[ridespec::model::OutputRow],
    st: &[ridespec::sim::QuantityTimeStats],
    spectral: Option<&[f64]>,
    speed: &SpeedProfile,
    h: f64,
    steps: u64,
    reach: f64,
    files: &[String],
    dir: &std::path::Path,
    t0: Instant,
) -> String {
    let shown = [
        "heave_m",
        "roll_rad",
        "pitch_rad",
        "heave_acc_m_s2",
        "battery_acc_m_s2",
        "seat_acc_m_s2",
        "suspension_travel_fl_m",
        "tyre_force_fl_n",
    ];
    let mut head = vec![
        "quantity", "unit", "rms", "peak", "crest", "VDV", "VDV unit",
    ];
    if spectral.is_some() {
        head.extend(["spectral rms", "ratio"]);
    }
    head.push("rms g");
    let mut left = vec![false; head.len()];
    left[0] = true;
    left[1] = true;
    left[6] = true;
    let mut t = Table::new(&head, &left);
    // A model without the full car's names (a quarter car, a general model) shows them all.
    let any_shown = rows.iter().any(|r| shown.contains(&r.name.as_str()));
    for (i, r) in rows.iter().enumerate() {
        if any_shown && !shown.contains(&r.name.as_str()) {
            continue;
        }
        let q = &st[i];
        // Terminal units (mm, deg, m/s², N); the files keep SI.
        let (k, unit) = table::terminal_unit(r.unit);
        let mut cells = vec![
            output::base_name(&r.name, r.unit).to_string(),
            unit.to_string(),
            table::sig(q.rms * k, 4),
            table::sig(q.peak * k, 4),
            format!("{:.2}", q.crest_factor),
            table::sig(q.vdv * k, 4),
            table::vdv_unit(unit),
        ];
        if let Some(sp) = spectral {
            cells.push(table::sig(sp[i] * k, 4));
            cells.push(format!("{:.3}", q.std / sp[i]));
        }
        cells.push(if r.unit == ridespec::model::Unit::MetrePerSecond2 {
            table::sig(q.rms / table::G_M_S2, 3)
        } else {
            String::new()
        });
        t.row(cells);
    }
    let sp = match speed {
        SpeedProfile::Constant(v) => format!("{} m/s", table::sig(*v, 4)),
        _ => {
            let (lo, hi) = speed.speed_range();
            format!(
                "speed profile {}–{} m/s",
                table::sig(lo, 4),
                table::sig(hi, 4)
            )
        }
    };
    format!(
        "Simulated {} ({steps} steps of {}, {sp}), front axle to {reach:.1} m; values about static equilibrium\n\n{}\nWrote {} to {}/ in {:.0} ms\n",
        table::duration(steps as f64 * h),
        table::duration(h),
        t.render(),
        files.join(" "),
        dir.display(),
        t0.elapsed().as_secs_f64() * 1e3
    )
}
