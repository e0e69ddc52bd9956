//! `ridespec init`: the paper study as a commented TOML file a user edits.
//!
//! The text is generated from the library's `Study::paper()` values, so the file and the
//! embedded study cannot drift apart; `study FILE` reads it back to the same numbers.

use ridespec::road::{Coherence, TrackPsd};
use ridespec::study::Study;

fn list(xs: &[f64]) -> String {
    let items: Vec<String> = xs.iter().map(|x| fmt(*x)).collect();
    format!("[{}]", items.join(", "))
}

/// Shortest text that reads back to the same f64, always with a decimal point.
fn fmt(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// The commented study file for `study`.
pub fn study_toml(study: &Study) -> String {
    let v = &study.vehicle;
    let mut out = String::new();
    let mut w = |s: &str| {
        out.push_str(s);
        out.push('\n');
    };
    w("# ridespec study file.");
    w("#");
    w("# Run it with:   ridespec study THIS_FILE.toml --out results");
    w("# Units are SI and appear in every key name. Per-corner arrays are in the paper's");
    w("# corner order [front right, front left, rear right, rear left]. Axes follow ISO 8855:");
    w("# x forward, y left, z up; roll is right side down positive, pitch nose down positive.");
    w("");
    w(&format!("name = \"{}\"", study.name));
    w("# \"consistent\" or \"paper-as-printed\" (the paper's Eqs. 8, 9, 15 as printed); see");
    w("# docs/conventions.md#formulations in the ridespec repository.");
    w(&format!("formulation = \"{}\"", study.formulation.name()));
    w("# Quantities to compute besides those of the indices at the end (psd.csv and rms.csv get a");
    w("# column each), by name, or [\"all\"]. Names: heave_m roll_rad pitch_rad, *_vel_*, *_acc_*,");
    w("# battery_m battery_acc_m_s2 (the battery CG), seat_m seat_acc_m_s2 (the points below),");
    w("# suspension_travel_fr_m, tyre_deflection_fr_m, tyre_force_fr_n, tyre_load_ratio_fr,");
    w("# wheel_fr_m, wheel_acc_fr_m_s2 (and fl, rr, rl).");
    match &study.outputs {
        None => w("outputs = [\"all\"]"),
        Some(list) => {
            let items: Vec<String> = list.iter().map(|n| format!("\"{n}\"")).collect();
            w(&format!("outputs = [{}]", items.join(", ")));
        }
    }
    w("# Battery positions (the cases below, and the vehicle's battery) must lie within the body");
    w("# footprint: e from -b (rear axle) to a (front axle), f from -c (right wheels) to d (left");
    w("# wheels). `true` allows positions outside it.");
    w(&format!(
        "allow_outside_footprint = {}",
        study.allow_outside_footprint
    ));
    w("");
    w("[vehicle]");
    w("# Start from a preset and override any key below, or delete `preset` and give them all.");
    w("# preset = \"paper-ev\"          # or \"paper-ev-mounted\" (battery on elastic mounts)");
    w("# The model (docs/conventions.md#family): \"full-car\" (7 DoF, rigid battery),");
    w("# \"full-car-mounted-battery\" (10 DoF), \"full-car-seat\" (8 DoF),");
    w("# \"full-car-mounted-battery-seat\" (11 DoF).");
    w("# model = \"full-car\"");
    w(&format!(
        "body_mass_kg = {}            # Mc, body without battery",
        fmt(v.body_mass_kg)
    ));
    w(&format!(
        "roll_inertia_kg_m2 = {}      # Ixx about the body CG",
        fmt(v.roll_inertia_kg_m2)
    ));
    w(&format!(
        "pitch_inertia_kg_m2 = {}    # Iyy about the body CG",
        fmt(v.pitch_inertia_kg_m2)
    ));
    w(&format!(
        "a_m = {}                      # CG to front axle",
        fmt(v.a_m)
    ));
    w(&format!(
        "b_m = {}                      # CG to rear axle",
        fmt(v.b_m)
    ));
    w(&format!(
        "c_m = {}                      # CG to right wheels",
        fmt(v.c_m)
    ));
    w(&format!(
        "d_m = {}                      # CG to left wheels",
        fmt(v.d_m)
    ));
    w(&format!(
        "cg_height_m = {}              # no role in this vertical model",
        fmt(v.cg_height_m)
    ));
    w(&format!("spring_n_per_m = {}", list(&v.spring_n_per_m)));
    w(&format!("damper_n_s_per_m = {}", list(&v.damper_n_s_per_m)));
    w(&format!(
        "tyre_stiffness_n_per_m = {}",
        list(&v.tyre_stiffness_n_per_m)
    ));
    w(&format!(
        "tyre_damping_n_s_per_m = {}",
        list(&v.tyre_damping_n_s_per_m)
    ));
    w(&format!("wheel_mass_kg = {}", list(&v.wheel_mass_kg)));
    w("");
    w("[vehicle.battery]");
    w("# A point mass rigidly attached in the body's x-y plane; each case below sets its (e, f).");
    w(&format!("mass_kg = {}", fmt(v.battery.mass_kg)));
    w("# With model = \"full-car-mounted-battery\": the pack's inertias about its CG, its");
    w("# footprint and at least 3 mounts in the pack frame (docs/conventions.md#mounted-battery).");
    w("# roll_inertia_kg_m2 = 43");
    w("# pitch_inertia_kg_m2 = 82");
    w("# length_m = 1.8");
    w("# width_m = 1.3");
    w("# [[vehicle.battery.mounts]]");
    w("# name = \"fr\"");
    w("# x_m = 0.7");
    w("# y_m = -0.5");
    w("# stiffness_n_per_m = 7.6e5");
    w("# damping_n_s_per_m = 1500");
    w("");
    w("# Payloads: point masses carried by the body, one table each (docs/conventions.md#payloads).");
    w("# [[vehicle.payload]]");
    w("# name = \"driver\"");
    w("# mass_kg = 75");
    w("# x_m = 0.4");
    w("# y_m = 0.35");
    w("");
    w("# With model = \"full-car-seat\": the seat mass on its cushion (docs/conventions.md#seat);");
    w("# its acceleration then gives the Wk seat comfort.");
    w("# [vehicle.seat]");
    w("# mass_kg = 60");
    w("# stiffness_n_per_m = 48000");
    w("# damping_n_s_per_m = 1200");
    w("# x_m = 0.1");
    w("# y_m = 0.37");
    w("");
    w("# Battery positions: e forward, f left of the body CG (paper Table 1). Case names must");
    w("# differ from each other (so must point names and index-set names).");
    for c in &study.cases {
        w("[[cases]]");
        w(&format!("name = \"{}\"", c.name));
        w(&format!("e_m = {}", fmt(c.e_m)));
        w(&format!("f_m = {}", fmt(c.f_m)));
        w("");
    }
    w("[speeds]");
    w("# A range (from, to, step) or an explicit `list_mps = [...]`.");
    let sp = &study.speeds_mps;
    let step = if sp.len() > 1 { sp[1] - sp[0] } else { 1.0 };
    w(&format!("from_mps = {}", fmt(sp[0])));
    w(&format!("to_mps = {}", fmt(sp[sp.len() - 1])));
    w(&format!("step_mps = {}", fmt(step)));
    w("# Speeds whose response PSDs go to psd.csv (each must be in the sweep).");
    w(&format!("report_mps = {}", list(&study.report_speeds_mps)));
    w("");
    w("[road]");
    w("# ISO 8608 class A..H with bound \"mean\", \"lower\" or \"upper\"; or a power law");
    w("# Gd(n) = gd_n0_m3 * (n / n0_cpm)^-waviness (cycles/m form), or");
    w("# Phi(Omega) = phi_omega0_m3 * (Omega / omega0_rad_per_m)^-waviness (angular form).");
    match &study.road.right {
        TrackPsd::PowerLaw {
            gd_n0_m3,
            n0_cpm,
            waviness,
        } => {
            if let Some(class) = ridespec::road::IsoClass::ALL.iter().find(|c| {
                (c.mean_gd_n0_m3() - gd_n0_m3).abs() < 1e-15 && *n0_cpm == 0.1 && *waviness == 2.0
            }) {
                w(&format!("iso8608_class = \"{}\"", class.letter()));
                w("bound = \"mean\"");
            } else {
                w(&format!("gd_n0_m3 = {}", fmt(*gd_n0_m3)));
                w(&format!("n0_cpm = {}", fmt(*n0_cpm)));
                w(&format!("waviness = {}", fmt(*waviness)));
            }
        }
        TrackPsd::Table { .. } => w("# (a tabulated PSD cannot be written here)"),
    }
    w("# Spatial band outside which the road PSD is zero, cycles/m.");
    w(&format!(
        "band_cpm = {}",
        list(&[study.road.band_cpm.0, study.road.band_cpm.1])
    ));
    w("# Left/right coherence: \"independent\", \"identical\", \"isotropic\", or a number in [-1, 1].");
    match &study.road.coherence {
        Coherence::Isotropic {
            track_spacing_m,
            waviness,
        } => {
            w("coherence = \"isotropic\"");
            w(&format!(
                "track_spacing_m = {}       # default: c + d",
                fmt(*track_spacing_m)
            ));
            w(&format!(
                "coherence_waviness = {}     # default: the PSD's waviness",
                fmt(*waviness)
            ));
        }
        Coherence::Independent => w("coherence = \"independent\""),
        Coherence::Identical => w("coherence = \"identical\""),
        Coherence::Constant(r) => w(&format!("coherence = {}", fmt(*r))),
        Coherence::Table { .. } => w("# (a tabulated coherence cannot be written here)"),
    }
    w("# Instead of a formula, a two-track profile (ERD or CSV, relative to this file) whose");
    w("# spectra and complex coherence the road then uses (no iso8608_class, no coherence):");
    w("# profile = \"roads/class_b_2km.erd\"");
    w("# Its spectra are estimated by estimator = \"periodogram\" (the default): the whole");
    w("# profile end-matched (the line through its first and last samples removed), one");
    w("# periodogram at the resolution 1/length, smoothed over bands_per_octave = 12 bands of at");
    w("# least 4 bins (each a ratio estimate against n^-2, unbiased for a steep road spectrum),");
    w("# from 8 cycles per profile length or band_cpm's lower edge, whichever is higher;");
    w("# taper_fraction = 0 (a Tukey taper over that fraction, half at each end). Or");
    w("# estimator = \"welch\" with segment_m (default min(409.6, length/4)) and overlap = 0.5.");
    w("# summary.json records the estimator, its bands and their degrees of freedom.");
    w("");
    w("[grid]");
    w("# Frequency grid of the FRF and response PSDs.");
    w(&format!("f_min_hz = {}", fmt(study.grid.f_min_hz)));
    w(&format!("f_max_hz = {}", fmt(study.grid.f_max_hz)));
    w(&format!("points = {}", study.grid.points));
    w(&format!(
        "spacing = \"{}\"            # \"log\" or \"linear\"",
        match study.grid.spacing {
            ridespec::frf::Spacing::Log => "log",
            ridespec::frf::Spacing::Linear => "linear",
        }
    ));
    w("");
    w("[integration]");
    w("# RMS integrates the response PSD over the grid points inside this band (trapezoidal).");
    match study.integration_band_hz {
        Some((lo, hi)) => w(&format!("band_hz = {}", list(&[lo, hi]))),
        None => w(&format!(
            "# band_hz = {}   # default: the whole grid",
            list(&[study.grid.f_min_hz, study.grid.f_max_hz])
        )),
    }
    w("");
    w("[index]");
    w("# How each case's RMS over the speed sweep is aggregated for the compound vibration index:");
    w("# \"mean\", \"max\", or \"weighted-mean\" with one `speed_weights` entry per speed.");
    w(&format!("aggregation = \"{}\"", study.aggregation.name()));
    if let Some(ws) = &study.speed_weights {
        w(&format!("speed_weights = {}", list(ws)));
    } else {
        w("# speed_weights = [...]");
    }
    w("");
    w("# Compound vibration indices; the first is the headline index and rank.");
    for set in &study.index_sets {
        w("[[index.sets]]");
        w(&format!("name = \"{}\"", set.name));
        let items: Vec<String> = set.quantities.iter().map(|n| format!("\"{n}\"")).collect();
        w(&format!("quantities = [{}]", items.join(", ")));
        w("");
    }
    w("# Body points whose vertical motion is reported (x forward, y left of the body CG).");
    for p in &study.points {
        w("[[points]]");
        w(&format!("name = \"{}\"", p.name));
        w(&format!("x_m = {}", fmt(p.x_m)));
        w(&format!("y_m = {}", fmt(p.y_m)));
        w("");
    }
    w("# Spectral fatigue of the force quantities (docs/fatigue.md): uncomment to write fatigue.csv.");
    w("# Basquin N·S^k = C, S the cycle's range in N; these numbers are an example, not data for a");
    w("# real part: give the curve of your component.");
    w("# [fatigue]");
    w("# k = 5.0");
    w("# c = 3.125e24                # 10⁶ cycles of a 5 kN range: C = 10⁶·5000⁵");
    w("# methods = [\"narrow-band\", \"dirlik\", \"tovo-benasciutti\", \"tovo-benasciutti-alpha075\"]");
    w("");
    out
}
