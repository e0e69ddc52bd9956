//! `ridespec simulate`: the files it writes, checked against values recomputed here (the
//! statistics from the written histories, the kinematics from their closed forms, the road
//! inputs from the profile the test wrote), and every bad input (exit status 2, the file and
//! line or the flag named, nothing written). Test names start with `simulate_`.

use crate::figures::{assert_png_not_blank, assert_svg_embeds_its_font, polylines, svg_texts};
use crate::{rel_diff, run_fails, run_ok, Csv, TestDir};

/// The catalogue quantities the full car reports (battery CG and the default seat point).
const SOME_QUANTITIES: [&str; 8] = [
    "heave_m",
    "roll_rad",
    "pitch_rad",
    "heave_acc_m_s2",
    "battery_acc_m_s2",
    "seat_acc_m_s2",
    "tyre_force_fl_n",
    "wheel_acc_rr_m_s2",
];

/// Wheelbase of `paper-ev`, a + b (docs/conventions.md#model).
const WHEELBASE_M: f64 = 3.1;

clitest!(
    /// Constant speed over a synthesised road: time.csv has the kinematics, every quantity and
    /// the inputs; time_stats.csv agrees with the statistics recomputed from time.csv, and its
    /// ratio column with std / spectral_rms.
    simulate_constant_speed_files_and_statistics,
    |dir, cmd| {
        run_ok(cmd.args([
            "simulate",
            "--class",
            "B",
            "--speed-mps",
            "20",
            "--duration-s",
            "8",
            "--battery",
            "0.3,-0.2",
            "--out",
            "sim",
        ]));
        let mut files = dir.listing("sim");
        files.sort();
        assert_eq!(
            files,
            [
                ".ridespec-set",
                "figures",
                "simulate.json",
                "time.csv",
                "time_stats.csv"
            ],
            "no temporary files are left"
        );
        let t = Csv::read(&dir.join("sim/time.csv"));
        t.assert_header_starts("time.csv", &["time_s", "distance_m", "speed_mps", "heave_m"]);
        for q in SOME_QUANTITIES.iter().chain(&["u_fr_m", "u_fl_m", "u_rr_m", "u_rl_m"]) {
            t.col(q);
        }
        let time = t.f64s("time_s");
        let h = time[1] - time[0];
        // The step divides dx/v = 0.05/20 s and the run covers 8 s.
        let per_sample = 0.05 / 20.0 / h;
        assert!((per_sample - per_sample.round()).abs() < 1e-9, "{per_sample}");
        assert!((time[time.len() - 1] - 8.0).abs() < h);
        for (k, (&ti, &x)) in time.iter().zip(&t.f64s("distance_m")).enumerate() {
            assert!((ti - k as f64 * h).abs() < 1e-9);
            assert!((x - 20.0 * ti).abs() < 1e-9, "x = v·t at {ti}");
        }
        assert!(t.f64s("speed_mps").iter().all(|&v| v == 20.0));

        let s = Csv::read(&dir.join("sim/time_stats.csv"));
        s.assert_header_starts(
            "time_stats.csv",
            &["quantity", "unit", "mean", "rms", "std", "peak", "crest_factor", "vdv", "spectral_rms", "ratio"],
        );
        let qcol = s.col("quantity");
        assert_eq!(s.rows.len(), t.header.len() - 3 - 4, "one row per quantity");
        for (i, row) in s.rows.iter().enumerate() {
            let name = &row[qcol];
            let y = t.f64s(name);
            let n = y.len() as f64;
            let mean = y.iter().sum::<f64>() / n;
            let rms = (y.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
            let peak = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let vdv = (y.iter().map(|v| v.powi(4)).sum::<f64>() * h).powf(0.25);
            let std = (rms * rms - mean * mean).max(0.0).sqrt();
            for (col, want) in [
                ("mean", mean),
                ("rms", rms),
                ("std", std),
                ("peak", peak),
                ("crest_factor", peak / rms),
                ("vdv", vdv),
                ("ratio", std / s.get(i, "spectral_rms")),
            ] {
                let got = s.get(i, col);
                assert!(
                    rel_diff(got, want) < 1e-9 || (got - want).abs() < 1e-12 * rms,
                    "{name} {col}: file {got} vs recomputed {want}"
                );
            }
        }
    }
);

clitest!(
    /// A speed ramp: the distance follows the closed form of the ramp, running_rms.csv pairs
    /// every quantity's running RMS with its quasi-stationary estimate at the window centre.
    simulate_speed_ramp_running_rms,
    |dir, cmd| {
        dir.write("ramp.csv", "time_s,speed_mps\n0,10\n20,20\n");
        run_ok(cmd.args([
            "simulate",
            "--class",
            "A",
            "--speed-profile",
            "ramp.csv",
            "--duration-s",
            "25",
            "--window-s",
            "4",
            "--every",
            "10",
            "--out",
            "sim",
        ]));
        let t = Csv::read(&dir.join("sim/time.csv"));
        for ((&ti, &x), &v) in t
            .f64s("time_s")
            .iter()
            .zip(&t.f64s("distance_m"))
            .zip(&t.f64s("speed_mps"))
        {
            let (xe, ve) = if ti <= 20.0 {
                (10.0 * ti + 0.25 * ti * ti, 10.0 + 0.5 * ti)
            } else {
                (300.0 + 20.0 * (ti - 20.0), 20.0)
            };
            assert!((x - xe).abs() < 1e-8 && (v - ve).abs() < 1e-9, "t = {ti}: {x} {v}");
        }
        let r = Csv::read(&dir.join("sim/running_rms.csv"));
        r.assert_header_starts(
            "running_rms.csv",
            &["time_s", "distance_m", "speed_mps", "heave_running_rms_m", "heave_qs_rms_m"],
        );
        r.col("seat_acc_running_rms_m_s2");
        r.col("tyre_load_ratio_fl_running_rms");
        let times = r.f64s("time_s");
        // Windows of 4 s in blocks of 0.2 s: the first centre is at 2 s, then every 0.2 s.
        assert!((times[0] - 2.0).abs() < 1e-6, "{}", times[0]);
        assert!((times[1] - times[0] - 0.2).abs() < 1e-6);
        for (k, &tc) in times.iter().enumerate() {
            let v = r.get(k, "speed_mps");
            let ve = if tc <= 20.0 { 10.0 + 0.5 * tc } else { 20.0 };
            assert!((v - ve).abs() < 1e-9, "centre speed at {tc}");
            let est = r.get(k, "seat_acc_qs_rms_m_s2");
            let run = r.get(k, "seat_acc_running_rms_m_s2");
            // A 4 s window of a ~1 Hz response scatters by tens of percent; a factor of 2 is a
            // sanity bound, the accuracy is checked in the library's verification suite.
            assert!(run > 0.5 * est && run < 2.0 * est, "t = {tc}: {run} vs {est}");
        }
    }
);

clitest!(
    /// A measured profile: the inputs in time.csv are the profile interpolated at the front axle
    /// and a wheelbase behind it (the rear wheels on a flat lead-in at the first elevation until
    /// they reach the profile), left and right on their tracks.
    simulate_profile_inputs_follow_the_road,
    |dir, cmd| {
        // Right track: a 1 % ramp; left track: a sine of wavelength 8 m. 10 cm spacing, 60 m.
        let mut csv = String::from("distance_m,left_m,right_m\n");
        let right = |x: f64| 0.01 * x;
        let left = |x: f64| 0.02 * (2.0 * std::f64::consts::PI * x / 8.0).sin();
        for i in 0..=600 {
            let x = i as f64 * 0.1;
            csv.push_str(&format!("{x},{},{}\n", left(x), right(x)));
        }
        dir.write("road.csv", &csv);
        run_ok(cmd.args([
            "simulate", "--road", "road.csv", "--speed-mps", "7", "--distance-m", "50", "--out",
            "sim",
        ]));
        let t = Csv::read(&dir.join("sim/time.csv"));
        let x = t.f64s("distance_m");
        assert!((x[x.len() - 1] - 50.0).abs() < 7.0 * 0.01, "ends at 50 m");
        // Linear interpolation of the samples: exact for the ramp, within dx²/8·|u''| for the sine.
        let sine_tol = 0.1 * 0.1 / 8.0 * 0.02 * (2.0 * std::f64::consts::PI / 8.0).powi(2) + 1e-12;
        for (k, &xf) in x.iter().enumerate() {
            let xr = (xf - WHEELBASE_M).max(0.0);
            assert!((t.get(k, "u_fr_m") - right(xf)).abs() < 1e-12);
            assert!((t.get(k, "u_rr_m") - right(xr)).abs() < 1e-12);
            assert!((t.get(k, "u_fl_m") - left(xf)).abs() <= sine_tol);
            assert!((t.get(k, "u_rl_m") - left(xr)).abs() <= sine_tol);
        }
        // A wheel on a steady ramp under a car at rest sits at the quasi-static position: the
        // first sample starts at rest on u(0), so the heave starts at zero with the road flat.
        assert_eq!(t.get(0, "heave_m"), 0.0);
    }
);

/// Runs a simulate command that must fail, returns stderr, and checks nothing was written.
fn fails(dir: &TestDir, args: &[&str]) -> String {
    let mut cmd = dir.command();
    cmd.arg("simulate").args(args).args(["--out", "sim"]);
    let err = run_fails(&mut cmd);
    assert!(
        dir.listing("sim").is_empty(),
        "{args:?}: wrote {:?}",
        dir.listing("sim")
    );
    err
}

clitest!(
    /// Malformed speed profiles: the file, the line and what is wrong.
    simulate_bad_speed_profiles,
    |dir, cmd| {
        let cases: [(&str, &str, &[&str]); 8] = [
            ("speed,time\n0,1\n", ":1:1:", &["header must be"]),
            ("time_s,speed_mps\n0,10\n5,fast\n", ":3:3:", &["speed_mps", "not a number"]),
            ("time_s,speed_mps\n0,10\n5,NaN\n", ":3:3:", &["finite"]),
            ("time_s,speed_mps\n0,10\n5,-3\n", ":3:3:", &["negative"]),
            ("time_s,speed_mps\n0,10\n5,12\n5,14\n", ":4:1:", &["increase"]),
            // A one-row profile is placed after its row.
            ("time_s,speed_mps\n0,10\n", ":3:1:", &["at least 2 rows"]),
            ("distance_m,speed_mps\n0,10\n5\n", ":3:2:", &["expected 2 values"]),
            ("", ":1:1:", &["empty"]),
        ];
        for (i, (text, line, words)) in cases.iter().enumerate() {
            let name = format!("v{i}.csv");
            dir.write(&name, text);
            let err = fails(
                &dir,
                &["--class", "A", "--speed-profile", &name, "--duration-s", "5"],
            );
            assert!(err.contains(&format!("{name}{line}")), "{text:?}: {err}");
            for w in *words {
                assert!(err.contains(w), "{text:?}: `{w}` not in {err}");
            }
        }
        let _ = cmd;
    }
);

clitest!(
    /// Speed profiles that never reach the requested distance, and roads too short for the run.
    simulate_unreachable_distance_and_short_road,
    |dir, cmd| {
        dir.write("stop.csv", "distance_m,speed_mps\n0,10\n40,0\n");
        let err = fails(
            &dir,
            &["--class", "A", "--speed-profile", "stop.csv", "--distance-m", "60"],
        );
        assert!(err.contains("stop.csv") && err.contains("never reaches 60 m"), "{err}");
        dir.write("brake.csv", "time_s,speed_mps\n0,10\n4,0\n");
        let err = fails(
            &dir,
            &["--class", "A", "--speed-profile", "brake.csv", "--distance-m", "30"],
        );
        assert!(err.contains("brake.csv") && err.contains("never reaches 30 m"), "{err}");

        let mut csv = String::from("distance_m,left_m,right_m\n");
        for i in 0..=100 {
            csv.push_str(&format!("{},0,0\n", i as f64 * 0.1));
        }
        dir.write("short.csv", &csv);
        let err = fails(
            &dir,
            &["--road", "short.csv", "--speed-mps", "10", "--duration-s", "2"],
        );
        assert!(err.contains("short.csv") && err.contains("10.000 m long") && err.contains("20.000 m"), "{err}");
        let _ = cmd;
    }
);

clitest!(
    /// Bad flags: each names the flag; missing choices are clap's usage errors (status 2).
    simulate_bad_flags,
    |dir, cmd| {
        for (args, word) in [
            (vec!["--class", "A", "--speed-mps", "-5", "--duration-s", "5"], "--speed-mps"),
            (vec!["--class", "A", "--speed-mps", "NaN", "--duration-s", "5"], "--speed-mps"),
            (vec!["--class", "A", "--speed-mps", "10", "--duration-s", "0"], "--duration-s"),
            (vec!["--class", "Q", "--speed-mps", "10", "--duration-s", "5"], "--class"),
            (vec!["--class", "A", "--speed-mps", "10", "--duration-s", "5", "--every", "0"], "--every"),
            (vec!["--class", "A", "--speed-mps", "10", "--duration-s", "5", "--step-s", "-1"], "--step-s"),
            (vec!["--class", "A", "--speed-mps", "10"], "--duration-s"),
            (vec!["--class", "A", "--duration-s", "5"], "--speed-mps"),
            (vec!["--speed-mps", "10", "--duration-s", "5"], "--road"),
            (vec!["--road", "missing.erd", "--speed-mps", "10", "--duration-s", "5"], "missing.erd"),
            (vec!["--class", "A", "--speed-mps", "10", "--distance-m", "50", "--duration-s", "5"], "--distance-m"),
        ] {
            let err = fails(&dir, &args);
            // The flag must be named in the message itself, not only in clap's usage line.
            let message = err.split("Usage:").next().unwrap_or_default();
            assert!(message.contains(word), "{args:?}: `{word}` not in {err}");
        }
        let _ = cmd;
    }
);

clitest!(
    /// A vehicle file with a bad value: the file, line:column and key, nothing written.
    simulate_bad_vehicle_file,
    |dir, cmd| {
        dir.write(
            "car.toml",
            "[vehicle]\npreset = \"paper-ev\"\nbody_mass_kg = -1.0\n",
        );
        let err = fails(
            &dir,
            &["--vehicle", "car.toml", "--class", "A", "--speed-mps", "10", "--duration-s", "5"],
        );
        assert!(
            err.contains("car.toml:3:16") && err.contains("vehicle.body_mass_kg"),
            "{err}"
        );
        let _ = cmd;
    }
);

/// The data series of an SVG figure: polylines in a colour (not the black axes) with more
/// points than a legend sample, as (stroke, dashed, points).
fn data_series(svg: &str) -> Vec<(String, bool, usize)> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed");
    let dashed: Vec<bool> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| n.attribute("stroke-dasharray").is_some())
        .collect();
    polylines(svg)
        .into_iter()
        .zip(dashed)
        .filter(|((stroke, n), _)| stroke != "#000000" && *n > 2)
        .map(|((stroke, n), d)| (stroke, d, n))
        .collect()
}

/// Checks an SVG figure is well-formed, holds every text of `want` and returns its data
/// series.
fn check_svg(path: &std::path::Path, want: &[&str]) -> Vec<(String, bool, usize)> {
    assert_svg_embeds_its_font(path);
    let (text, texts) = svg_texts(path);
    let all = texts.join("\n");
    for w in want {
        assert!(
            all.contains(w),
            "{} lacks `{w}`; it has:\n{all}",
            path.display()
        );
    }
    data_series(&text)
}

/// Texts of the history figure: title, the axis labels with their units, legend entries.
const HISTORY_TEXTS: [&str; 18] = [
    "Time histories",
    "(a) zoom,",
    "heave RMS",
    "Time (s)",
    "Heave (mm)",
    "Angle (deg)",
    "Acceleration (m/s²)",
    "Travel (mm)",
    "Force (N)",
    "Elevation (mm)",
    "heave",
    "roll",
    "pitch",
    "seat",
    "battery",
    "front right",
    "rear left",
    "dynamic tyre force",
];

/// Series of the history figure: heave; roll, pitch; seat, battery; four corners × 3; each
/// once over the whole run and once in the zoom window.
const HISTORY_SERIES: usize = 2 * (1 + 2 + 2 + 4 + 4 + 4);

/// The y-axis labels (with units) of the running-RMS panels.
const RUNNING_AXES: [&str; 6] = [
    "Seat acc. RMS (m/s²)",
    "Battery acc. RMS (m/s²)",
    "Heave RMS (mm)",
    "Pitch RMS (deg)",
    "Tyre force FL RMS (N)",
    "Susp. travel FL RMS (mm)",
];

clitest!(
    /// Along a speed profile: figures/ holds the histories and the running RMS against time
    /// and speed, as SVG and PNG; every SVG is well-formed with its title, unit-bearing axis
    /// labels and legend, the history figure has its 17 series, each running-RMS panel a solid
    /// running RMS and a dashed estimate; every PNG decodes and is not blank; simulate.json
    /// lists them.
    simulate_figures_along_a_speed_profile,
    |dir, cmd| {
        dir.write("ramp.csv", "time_s,speed_mps\n0,8\n6,16\n12,10\n");
        run_ok(cmd.args([
            "simulate", "--class", "B", "--speed-profile", "ramp.csv", "--duration-s", "12",
            "--window-s", "2", "--every", "50", "--out", "sim", "-q",
        ]));
        let ids = ["histories", "running_rms_speed", "running_rms_time"];
        let mut want: Vec<String> = ids
            .iter()
            .flat_map(|id| [format!("{id}.png"), format!("{id}.svg")])
            .collect();
        want.sort();
        assert_eq!(dir.listing("sim/figures"), want);
        let figs = dir.join("sim/figures");

        let series = check_svg(&figs.join("histories.svg"), &HISTORY_TEXTS);
        assert_eq!(series.len(), HISTORY_SERIES, "{series:?}");
        assert!(series.iter().all(|s| !s.1), "histories are solid lines");

        for (id, x_desc) in [("running_rms_time", "Time (s)"), ("running_rms_speed", "Speed (m/s)")] {
            let mut texts = vec![
                "Running RMS and quasi-stationary estimate",
                x_desc,
                "simulated running RMS (2 s window)",
                "quasi-stationary spectral RMS at the instantaneous speed",
                "ISO class B road (seed 1), 8–16 m/s, 12 s",
            ];
            if id == "running_rms_speed" {
                texts.extend(["accelerating", "braking"]);
            }
            texts.extend(RUNNING_AXES);
            let series = check_svg(&figs.join(format!("{id}.svg")), &texts);
            let solid = series.iter().filter(|s| !s.1).count();
            let dashed = series.iter().filter(|s| s.1).count();
            if id == "running_rms_speed" {
                // The running RMS in its branches (the ramp rises, then falls): at least two a
                // panel, in their own colours.
                assert!(solid >= 12 && dashed == 6, "{id}: branches in each of 6 panels: {series:?}");
                let colours: std::collections::HashSet<&String> =
                    series.iter().filter(|s| !s.1).map(|s| &s.0).collect();
                assert!(colours.len() >= 2, "{id}: up and down branches apart: {colours:?}");
            } else {
                assert_eq!((solid, dashed), (6, 6), "{id}: two series in each of 6 panels: {series:?}");
            }
            assert!(
                series.iter().all(|s| s.0 != series[0].0 || !s.1),
                "{id}: the estimate is in its own colour"
            );
        }
        for id in ids {
            assert_png_not_blank(&figs.join(format!("{id}.png")), 1000);
            // README.md: the histories PNG (1600 × 2000, 34 series) stays under 800 kB, the
            // running-RMS PNGs under the study figures' 300 kB.
            let limit = if id == "histories" { 800_000 } else { crate::figures::MAX_PNG_BYTES };
            let bytes = std::fs::metadata(figs.join(format!("{id}.png"))).unwrap().len();
            assert!(bytes <= limit, "{id}.png is {bytes} bytes (limit {limit})");
        }
        let json: serde_json::Value = serde_json::from_str(&dir.read("sim/simulate.json")).unwrap();
        let files: Vec<&str> = json["files"].as_array().unwrap().iter().filter_map(|v| v.as_str()).collect();
        for w in &want {
            assert!(files.contains(&format!("figures/{w}").as_str()), "{w} not in {files:?}");
        }
    }
);

clitest!(
    /// `--figures svg|png` writes only that format (and removes the other format an earlier
    /// run left); at a constant speed only the histories are drawn; `--no-figures` writes no
    /// figures directory and removes an earlier run's.
    simulate_figure_formats_and_no_figures,
    |dir, cmd| {
        let base = ["simulate", "--class", "A", "--speed-mps", "15", "--duration-s", "3", "--every", "100", "-q"];
        run_ok(cmd.args(base).args(["--out", "fresh", "--no-figures"]));
        assert!(!dir.join("fresh/figures").exists(), "--no-figures writes no figures dir");
        assert!(dir.join("fresh/time.csv").is_file());

        run_ok(dir.command().args(base).args(["--out", "sim", "--figures", "svg"]));
        assert_eq!(dir.listing("sim/figures"), ["histories.svg"]);
        check_svg(&dir.join("sim/figures/histories.svg"), &HISTORY_TEXTS);
        run_ok(dir.command().args(base).args(["--out", "sim", "--figures", "png"]));
        assert_eq!(dir.listing("sim/figures"), ["histories.png"]);
        assert_png_not_blank(&dir.join("sim/figures/histories.png"), 1000);
        run_ok(dir.command().args(base).args(["--out", "sim", "--no-figures"]));
        assert!(!dir.join("sim/figures").exists(), "an earlier run's figures are removed");
    }
);

clitest!(
    /// A long run (10 min at 30 m/s, 360 000 steps) draws a bounded envelope: at most 2 000
    /// points a series and a small SVG (the peaks kept by the envelope: its unit test).
    simulate_long_run_histories_stay_small,
    |dir, cmd| {
        run_ok(cmd.args([
            "simulate", "--class", "C", "--speed-mps", "30", "--duration-s", "600", "--every",
            "100000", "--figures", "svg", "--out", "sim", "-q",
        ]));
        let json: serde_json::Value = serde_json::from_str(&dir.read("sim/simulate.json")).unwrap();
        assert!(json["steps"].as_u64().unwrap() > 100 * 2000);
        let path = dir.join("sim/figures/histories.svg");
        let bytes = std::fs::metadata(&path).unwrap().len();
        assert!(bytes < 800_000, "histories.svg is {bytes} bytes");
        let series = check_svg(&path, &HISTORY_TEXTS);
        assert_eq!(series.len(), HISTORY_SERIES);
        for (stroke, _, n) in &series {
            assert!(*n <= 2000 && *n > 1000, "{stroke}: {n} points");
        }
    }
);
