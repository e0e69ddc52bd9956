//! `ridespec road …`: read, analyse and synthesise two-track road profiles
//! (docs/conventions.md#profiles).

use super::emit;
use crate::args::{closed, from_str, ChannelArgs, DefaultDir, OutDirArg, Quiet};
use crate::error::UserError;
use crate::output::{self, OutputSet};
use crate::road_file::{load_profile, Channels};
use crate::table::Table;
use ridespec::road::coherence::CoherenceModel;
use ridespec::road::io::{self, Format};
use ridespec::road::iri;
use ridespec::road::iso8608::{IsoFit, IsoFitOptions, ISO_N0_CPM};
use ridespec::road::smoothed::SmoothedOptions;
use ridespec::road::synth::{self, Realisation, SynthesisMethod, SynthesisOptions};
use ridespec::road::{
    ClassBound, IsoClass, ProfileEstimator, ProfileSpectrumOptions, RoadSpectrum, TrackPsd,
    DEFAULT_BAND_CPM,
};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn in_file(path: &Path, e: ridespec::Error) -> UserError {
    UserError(format!("{}: {e}", path.display()))
}

/// The track spacing of the isotropic coherence drawn beside the profile's in road_psd.svg
/// (the paper car's c + d; a profile file does not record it), m.
const ROAD_PSD_TRACK_SPACING_M: f64 = 1.6;

/// The estimator of `ridespec road psd`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum EstimatorArg {
    /// End-matched whole-profile periodogram smoothed over constant relative bandwidth.
    Periodogram,
    /// Welch's method: Hann segments with overlap.
    Welch,
}

/// `ridespec road psd`.
pub fn psd(a: &PsdArgs) -> Result<String, UserError> {
    let file = &a.file;
    let out = &a.out.out;
    let fit_band = (a.fit_band.0, a.fit_band.1);
    let loaded = load_profile(file, a.channels.channels)?;
    let p = &loaded.profile;
    let defaults = ProfileSpectrumOptions::default();
    let opts = match a.estimator {
        EstimatorArg::Periodogram => {
            for (flag, set) in [
                ("--segment-m", a.segment_m.is_some()),
                ("--overlap", a.overlap.is_some()),
            ] {
                if set {
                    return Err(bad(flag, "goes with --estimator welch"));
                }
            }
            ProfileSpectrumOptions {
                smoothing: SmoothedOptions {
                    bands_per_octave: a
                        .bands_per_octave
                        .unwrap_or(defaults.smoothing.bands_per_octave),
                    taper_fraction: a
                        .taper_fraction
                        .unwrap_or(defaults.smoothing.taper_fraction),
                    ..defaults.smoothing
                },
                ..defaults
            }
        }
        EstimatorArg::Welch => {
            for (flag, set) in [
                ("--bands-per-octave", a.bands_per_octave.is_some()),
                ("--taper-fraction", a.taper_fraction.is_some()),
            ] {
                if set {
                    return Err(bad(flag, "goes with --estimator periodogram (the default)"));
                }
            }
            ProfileSpectrumOptions {
                estimator: ProfileEstimator::Welch,
                segment_m: a.segment_m,
                overlap: a.overlap.unwrap_or(defaults.overlap),
                ..defaults
            }
        }
    };
    let est = opts.estimate(p).map_err(|e| in_file(file, e))?;
    let summary = est.summary(opts.band_cpm);
    let fit_opts = IsoFitOptions {
        band_cpm: fit_band,
        ..IsoFitOptions::default()
    };
    let fits = est.fit_iso8608(&fit_opts).map_err(|e| in_file(file, e))?;

    let mut csv = String::from(
        "n_cpm,n_lo_cpm,n_hi_cpm,bins,dof,gll_m3,grr_m3,glr_re_m3,glr_im_m3,coherence,msc\n",
    );
    for k in 0..est.n_cpm.len() {
        let b = &est.bands[k];
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{}",
            est.n_cpm[k],
            b.lo_cpm,
            b.hi_cpm,
            b.bins,
            b.dof,
            est.gll_m3[k],
            est.grr_m3[k],
            est.glr_m3[k].re,
            est.glr_m3[k].im,
            est.coherence[k].norm(),
            est.msc[k]
        );
    }
    let fit_json = |f: &IsoFit| {
        serde_json::json!({
            "gd_n0_m3": f.gd_n0_m3,
            "n0_cpm": ISO_N0_CPM,
            "waviness": f.waviness,
            "r_squared": f.r_squared,
            "class": f.class.letter().to_string(),
            "class_lower_m3": f.class_lower_m3,
            "class_upper_m3": f.class_upper_m3,
            "gd_n0_w2_m3": f.gd_n0_w2_m3,
            "class_w2": f.class_w2.letter().to_string(),
            "points": f.points,
        })
    };
    let json = serde_json::json!({
        "ridespec_version": env!("CARGO_PKG_VERSION"),
        "profile": {
            "path": file.display().to_string(),
            "sha256": loaded.sha256,
            "samples": p.len(),
            "dx_m": p.dx_m,
            "length_m": p.length_m(),
            "single_track": p.single_track,
        },
        "spectral_estimate": serde_json::to_value(&summary).unwrap_or_default(),
        "band_cpm": [opts.band_cpm.0, opts.band_cpm.1],
        "convention": "one-sided spatial PSD, m^3 vs cycles/m; G_LR ∝ E[L R*]; coherence = |G_LR|/sqrt(G_LL G_RR), msc = its square",
        "fit_band_cpm": [fit_band.0, fit_band.1],
        "right": fit_json(&fits.right),
        "left": if p.single_track { serde_json::Value::Null } else { fit_json(&fits.left) },
    });
    let coherence: Vec<f64> = est.coherence.iter().map(|c| c.norm()).collect();
    let mut fit_lines = vec![(
        "right".to_string(),
        fits.right.gd_n0_m3,
        fits.right.waviness,
    )];
    if !p.single_track {
        fit_lines.push(("left".to_string(), fits.left.gd_n0_m3, fits.left.waviness));
    }
    let (svg, png) = crate::figures::road::render_road_psd(&crate::figures::road::RoadPsdFigure {
        name: file
            .file_name()
            .map_or(String::new(), |n| n.to_string_lossy().into_owned()),
        n_cpm: &est.n_cpm[..],
        gll_m3: if p.single_track {
            &[][..]
        } else {
            &est.gll_m3[..]
        },
        grr_m3: &est.grr_m3[..],
        coherence: if p.single_track {
            &[][..]
        } else {
            &coherence[..]
        },
        fits: fit_lines,
        fit_band,
        isotropic: (ROAD_PSD_TRACK_SPACING_M, fits.right.waviness),
    })
    .map_err(UserError)?;
    let dir = OutputSet::create(out)?;
    dir.write("road_psd.csv", csv.as_bytes())?;
    dir.write("road_psd.svg", svg.as_bytes())?;
    dir.write("road_psd.png", &png)?;
    dir.write(
        "road_fit.json",
        serde_json::to_string_pretty(&json)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    dir.commit()?;
    if let Some(w) = summary.coverage.warning() {
        super::warn(&w);
    }

    let mut t = Table::new(
        &[
            "track",
            "Gd(n0) 1e-6 m3",
            "waviness w",
            "R2",
            "class",
            "class bounds 1e-6 m3",
            "Gd(n0) at w=2",
            "class at w=2",
        ],
        &[true, false, false, false, true, false, false, true],
    );
    let mut tracks = vec![("right", &fits.right)];
    if !p.single_track {
        tracks.push(("left", &fits.left));
    }
    for (name, f) in tracks {
        t.row(vec![
            name.into(),
            format!("{:.2}", f.gd_n0_m3 * 1e6),
            format!("{:.3}", f.waviness),
            format!("{:.3}", f.r_squared),
            f.class.letter().to_string(),
            format!(
                "{:.0}–{:.0}",
                f.class_lower_m3 * 1e6,
                f.class_upper_m3 * 1e6
            ),
            format!("{:.2}", f.gd_n0_w2_m3 * 1e6),
            f.class_w2.letter().to_string(),
        ]);
    }
    let first = summary.bands.first();
    Ok(format!(
        "Road PSD of {} ({} samples at dx = {} m, {:.1} m{}): {}\n\
         {} points over {}–{} cycles/m, resolved from {:.4} cycles/m (bin spacing {:.5} cycles/m); \
         lowest band {:.4}–{:.4} cycles/m with {:.0} degrees of freedom, at least {:.0} per point\n\
         ISO 8608 fit over {}–{} cycles/m, n0 = 0.1 cycles/m:\n\n{}\nWrote road_psd.csv, road_fit.json and the figure road_psd.svg, .png to {}/\n",
        file.display(),
        p.len(),
        p.dx_m,
        p.length_m(),
        if p.single_track { ", single track" } else { "" },
        summary.description,
        summary.bands.len(),
        opts.band_cpm.0,
        opts.band_cpm.1,
        summary.coverage.lowest_resolved_cpm,
        summary.bin_spacing_cpm,
        first.map_or(f64::NAN, |b| b.lo_cpm),
        first.map_or(f64::NAN, |b| b.hi_cpm),
        first.map_or(f64::NAN, |b| b.dof),
        summary.min_dof,
        fit_band.0,
        fit_band.1,
        t.render(),
        out.display()
    ))
}

/// `ridespec road iri`.
pub fn iri_cmd(
    file: &Path,
    segment_m: f64,
    out: &Path,
    channels: Channels,
) -> Result<String, UserError> {
    let loaded = load_profile(file, channels)?;
    let p = &loaded.profile;
    let r = iri::profile_iri(p, segment_m).map_err(|e| in_file(file, e))?;
    let mut csv = String::from("track,start_m,end_m,iri_m_per_km\n");
    let mut tracks = vec![("right", &r.right)];
    if let Some(l) = &r.left {
        tracks.push(("left", l));
    }
    let mut t = Table::new(
        &["track", "IRI m/km", "segments", "min m/km", "max m/km"],
        &[true, false, false, false, false],
    );
    for (name, tr) in &tracks {
        for s in &tr.segments {
            let _ = writeln!(csv, "{name},{},{},{}", s.start_m, s.end_m, s.iri_m_per_km);
        }
        let (lo, hi) = tr
            .segments
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), s| {
                (l.min(s.iri_m_per_km), h.max(s.iri_m_per_km))
            });
        t.row(vec![
            name.to_string(),
            format!("{:.3}", tr.iri_m_per_km),
            tr.segments.len().to_string(),
            format!("{lo:.3}"),
            format!("{hi:.3}"),
        ]);
    }
    for (name, tr) in &tracks {
        let _ = writeln!(
            csv,
            "{name},{},{},{}",
            p.start_m,
            p.start_m + p.length_m(),
            tr.iri_m_per_km
        );
    }
    output::write_atomic(out, csv.as_bytes())?;
    Ok(format!(
        "IRI (ASTM E1926, Golden Car at 80 km/h) of {} ({:.1} m), {} m segments:\n\n{}{}\nWrote {} (per segment, then whole-track rows)\n",
        file.display(),
        p.length_m(),
        segment_m,
        t.render(),
        if r.left.is_some() {
            format!("mean roughness index (MRI) {:.3} m/km\n", r.mri_m_per_km())
        } else {
            String::new()
        },
        out.display()
    ))
}

/// The road description of `road synth`.
#[derive(clap::Args, Debug)]
pub struct SynthArgs {
    /// ISO 8608 class A–H (ignored when --gd-n0-m3 is given).
    #[arg(long, value_parser = closed::<IsoClass>(), default_value_t = IsoClass::A)]
    pub class: IsoClass,
    /// Class value: mean, lower or upper.
    #[arg(long, value_parser = closed::<ClassBound>(), default_value_t = ClassBound::default())]
    pub bound: ClassBound,
    /// A custom power law instead of a class: Gd(n0) in m³ (n0 = 0.1 cycles/m).
    #[arg(long)]
    pub gd_n0_m3: Option<f64>,
    /// Waviness w of the custom power law.
    #[arg(long, default_value_t = 2.0)]
    pub waviness: f64,
    /// Spatial band N_MIN,N_MAX in cycles/m.
    #[arg(long, value_name = "N_MIN,N_MAX", value_parser = crate::args::parse_pair,
          default_value_t = crate::args::Pair(DEFAULT_BAND_CPM.0, DEFAULT_BAND_CPM.1))]
    pub band_cpm: crate::args::Pair,
    /// Left/right coherence: isotropic, independent, identical, or a number in [−1, 1].
    #[arg(long, value_parser = from_str::<CoherenceModel>, allow_hyphen_values = true,
          default_value_t = CoherenceModel::default())]
    pub coherence: CoherenceModel,
    /// Track spacing B for isotropic coherence, m.
    #[arg(long, default_value_t = 1.6)]
    pub track_spacing_m: f64,
    /// Profile length, m.
    #[arg(long, default_value_t = 2000.0)]
    pub length_m: f64,
    /// Sample spacing, m.
    #[arg(long, default_value_t = 0.05)]
    pub dx_m: f64,
    /// Seed of the random stream (the same seed gives the same profile on any machine).
    #[arg(long, default_value_t = 1, value_parser = crate::args::whole::<u64>)]
    pub seed: u64,
    /// Evaluation: ifft (O(N log N)) or sinusoid (direct sum of the random-phase sinusoids).
    #[arg(long, value_parser = closed::<SynthesisMethod>(),
          default_value_t = SynthesisMethod::default())]
    pub method: SynthesisMethod,
    /// Reproduce the target auto- and cross-spectra exactly in this realisation.
    #[arg(long)]
    pub exact: bool,
    /// Output file; `.erd` or `.csv` picks the format.
    #[arg(long, short)]
    pub out: PathBuf,
    #[command(flatten)]
    quiet: Quiet,
}

fn bad(flag: &str, msg: impl std::fmt::Display) -> UserError {
    UserError(format!("{flag}: {msg}"))
}

/// `ridespec road synth`.
pub fn synth_cmd(a: &SynthArgs) -> Result<String, UserError> {
    let psd = match a.gd_n0_m3 {
        Some(g) => TrackPsd::PowerLaw {
            gd_n0_m3: g,
            n0_cpm: ISO_N0_CPM,
            waviness: a.waviness,
        },
        None => TrackPsd::iso8608(a.class, a.bound),
    };
    let w = psd.waviness().unwrap_or(2.0);
    let coherence = a.coherence.with(a.track_spacing_m, w);
    let band = (a.band_cpm.0, a.band_cpm.1);
    let road = RoadSpectrum::new(psd, coherence, band).map_err(|e| bad("road", e))?;
    let opts = SynthesisOptions {
        method: a.method,
        realisation: if a.exact {
            Realisation::Exact
        } else {
            Realisation::RandomPhase
        },
        ..SynthesisOptions::new(a.length_m, a.dx_m, a.seed)
    };
    let mut profile = synth::synthesize(&road, &opts).map_err(|e| bad("road synth", e))?;
    let command: Vec<String> = std::env::args().skip(1).collect();
    profile.keywords.push((
        "TITLE".into(),
        format!("ridespec synthetic road, seed {}", a.seed),
    ));
    profile
        .keywords
        .push(("COMMENT".into(), format!("ridespec {}", command.join(" "))));
    let format = Format::from_path_ext(&a.out).ok_or_else(|| {
        bad(
            "--out",
            format!("{}: use a .erd or .csv file name", a.out.display()),
        )
    })?;
    let text = match format {
        Format::Erd => io::write_erd(&profile),
        Format::Csv => io::write_csv(&profile),
    };
    output::write_atomic(&a.out, text.as_bytes())?;
    let (vr, vl) = (variance(&profile.right_m), variance(&profile.left_m));
    Ok(format!(
        "Wrote {}: {} samples per track at dx = {} m ({:.1} m), seed {}; RMS elevation right {:.2} mm, left {:.2} mm\n",
        a.out.display(),
        profile.len(),
        profile.dx_m,
        profile.length_m(),
        a.seed,
        vr.sqrt() * 1e3,
        vl.sqrt() * 1e3
    ))
}

fn variance(x: &[f64]) -> f64 {
    let n = x.len().max(1) as f64;
    let mean = x.iter().sum::<f64>() / n;
    x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n
}

/// The subcommands of `ridespec road`.
#[derive(clap::Subcommand)]
pub(crate) enum RoadCommand {
    /// Spectra, coherence and the ISO 8608 fit of a profile (ERD or CSV).
    #[command(after_help = "\
Examples:
  ridespec road psd examples/roads/class_b_2km.erd --out road
  ridespec road psd examples/roads/class_b_2km.erd --fit-band 0.05,2 --out road-fit
  ridespec road psd examples/roads/class_b_2km.erd --estimator welch --segment-m 204.8 --overlap 0.5 --out road-welch

Estimator (the same as a study's `[road] profile` uses): by default the whole profile, end-
matched (the line through its first and last samples removed, no taper unless
--taper-fraction), one periodogram at the profile's own resolution 1/length, smoothed over
1/12-octave bands (--bands-per-octave) of at least 4 bins, each band a ratio estimate against
an n^-2 reference (unbiased for n^-2 at any band width), from 8 cycles per profile length or
the band's lower edge 0.011 cycles/m, whichever is higher, to 2.83 cycles/m; the auto-spectra,
the cross-spectrum and the coherence alike. A profile too short for the lower edge gets a
warning with the share of the fitted spectrum's variance below its lowest resolved frequency.
--estimator welch: Hann segments of --segment-m (default the shorter of 409.6 m and a quarter
of the profile), --overlap 0.5, linear detrend.

Writes road_psd.csv (n_cpm,n_lo_cpm,n_hi_cpm,bins,dof,gll_m3,grr_m3,glr_re_m3,glr_im_m3,
coherence,msc: one row per band, its edges, bins and degrees of freedom) road_fit.json
(the estimator, its bands, the coverage of the band, the fits) and road_psd.svg, road_psd.png
(both tracks' PSDs over the ISO 8608 class bands with the fit lines, and the coherence against
the isotropic model for B = 1.6 m).")]
    Psd(PsdArgs),
    /// Synthesise a two-track profile from an ISO 8608 class or a power law (seeded).
    #[command(after_help = "\
Examples:
  ridespec road synth --class B --length-m 2000 --dx-m 0.1 --seed 8608 --out class_b.erd
  ridespec road synth --gd-n0-m3 1e-4 --waviness 2.5 --coherence independent --out r.csv
  ridespec road synth --class C --exact --method sinusoid --out exact.erd")]
    Synth(SynthArgs),
    /// International Roughness Index per track (ASTM E1926), whole profile and per segment.
    #[command(after_help = "\
Examples:
  ridespec road iri examples/roads/class_b_2km.erd
  ridespec road iri profile.csv --segment-m 50 --out iri_50m.csv")]
    Iri(IriArgs),
}

/// `road`, the default `--out` of `road psd`.
#[derive(Clone)]
pub(crate) struct RoadDir;

impl DefaultDir for RoadDir {
    const DIR: &'static str = "road";
}

/// The flags of `ridespec road psd`.
#[derive(clap::Args)]
pub struct PsdArgs {
    /// Profile file (.erd or .csv).
    file: PathBuf,
    #[command(flatten)]
    out: OutDirArg<RoadDir>,
    /// Spectral estimator: periodogram (smoothed, the default) or welch.
    #[arg(long, value_enum, default_value_t = EstimatorArg::Periodogram)]
    estimator: EstimatorArg,
    /// Smoothing bands per octave of the periodogram [default: 12].
    #[arg(long)]
    bands_per_octave: Option<f64>,
    /// Fraction of the profile tapered (Tukey), half at each end, periodogram only [default: 0].
    #[arg(long)]
    taper_fraction: Option<f64>,
    /// Welch segment length, m [default: the shorter of 409.6 m and a quarter of the profile].
    #[arg(long)]
    segment_m: Option<f64>,
    /// Welch segment overlap, a fraction in [0, 1) [default: 0.5].
    #[arg(long, allow_hyphen_values = true)]
    overlap: Option<f64>,
    /// Band of the ISO 8608 fit N_LO,N_HI, cycles/m.
    #[arg(long, value_name = "N_LO,N_HI", value_parser = crate::args::parse_pair,
          default_value_t = crate::args::Pair(
              ridespec::road::iso8608::DEFAULT_FIT_BAND_CPM.0,
              ridespec::road::iso8608::DEFAULT_FIT_BAND_CPM.1,
          ))]
    fit_band: crate::args::Pair,
    #[command(flatten)]
    channels: ChannelArgs,
    #[command(flatten)]
    quiet: Quiet,
}

/// The flags of `ridespec road iri`.
#[derive(clap::Args)]
pub(crate) struct IriArgs {
    /// Profile file (.erd or .csv).
    file: PathBuf,
    /// Reporting segment length, m.
    #[arg(long, default_value_t = iri::DEFAULT_SEGMENT_M)]
    segment_m: f64,
    /// CSV file for the segments.
    #[arg(long, short, default_value = "iri.csv")]
    out: PathBuf,
    #[command(flatten)]
    channels: ChannelArgs,
    #[command(flatten)]
    quiet: Quiet,
}

/// `ridespec road …`: runs the subcommand and prints its summary.
pub(crate) fn run(cmd: &RoadCommand) -> Result<(), UserError> {
    let (text, quiet) = match cmd {
        RoadCommand::Psd(a) => (psd(a)?, &a.quiet),
        RoadCommand::Synth(a) => (synth_cmd(a)?, &a.quiet),
        RoadCommand::Iri(a) => (
            iri_cmd(&a.file, a.segment_m, &a.out, a.channels.channels)?,
            &a.quiet,
        ),
    };
    if !quiet.quiet {
        emit(&text);
    }
    Ok(())
}
