//! `ridespec study` and `ridespec map` on the quarter car, the half car and the general model
//! (docs/models.md#studies): the example study files run and write their files; the paper car
//! as a general model gives the full car's study; the half car's map at a grid point is its
//! study's case there; bad input is refused at its key with exit status 2 and nothing written.

use crate::{run_fails, run_ok, Csv};
use std::path::{Path, PathBuf};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../examples/models/{name}"))
}

fn example_text(name: &str) -> String {
    std::fs::read_to_string(example(name)).unwrap()
}

/// Line (1-based) of the first line of `text` that starts with `start`.
fn line_of(text: &str, start: &str) -> usize {
    text.lines()
        .position(|l| l.starts_with(start))
        .unwrap_or_else(|| panic!("no line starting with `{start}`"))
        + 1
}

/// The mean over speeds of `column` of case `case` in an rms.csv.
fn mean_rms(rms: &Csv, case: usize, column: &str) -> f64 {
    let (k, c) = (rms.col(column), rms.col("case"));
    let xs: Vec<f64> = rms
        .rows
        .iter()
        .filter(|r| r[c] == case.to_string())
        .map(|r| r[k].parse::<f64>().unwrap())
        .collect();
    xs.iter().sum::<f64>() / xs.len() as f64
}

// Each example study file runs and writes the files that apply to its model; summary.json names
// the model, the general model with a seat point has its comfort table, and the one figure is
// the model's RMS against speed.
clitest!(each_example_family_study_runs, |dir, cmd| {
    for (name, kind, cases) in [
        ("quarter_car_study.toml", "quarter-car", 1),
        ("half_car_study.toml", "half-car", 3),
        ("general_study.toml", "general", 9),
    ] {
        let out = format!("out-{kind}");
        let text = run_ok(dir.command().args([
            "study",
            example(name).to_str().unwrap(),
            "--out",
            &out,
            "--rank-draws",
            "0",
        ]));
        assert!(text.contains(&format!("of the {kind} model")), "{text}");
        for f in [
            "rms.csv",
            "psd.csv",
            "stats.csv",
            "summary.json",
            "static.csv",
            "modes.csv",
            "index.csv",
            "report.html",
        ] {
            assert!(dir.join(&out).join(f).is_file(), "{name}: no {f}");
        }
        let rms = Csv::parse("rms.csv", &dir.read(&format!("{out}/rms.csv")));
        assert_eq!(rms.rows.len(), cases * 20, "{name}");
        let summary: serde_json::Value =
            serde_json::from_str(&dir.read(&format!("{out}/summary.json"))).unwrap();
        assert_eq!(summary["inputs"]["vehicle"]["model"], kind);
        assert_eq!(
            dir.join(&out).join("comfort.csv").is_file(),
            kind == "general",
            "{name}"
        );
        assert!(!dir.join(&out).join("ranking.csv").exists());
        // The model's own figure, not the full car's plan view, inline in the report.
        let figs = dir.listing(&format!("{out}/figures"));
        assert_eq!(figs, ["rms_vs_speed.png", "rms_vs_speed.svg"], "{name}");
        let report = dir.read(&format!("{out}/report.html"));
        assert!(report.contains("id=\"svg-rms_vs_speed\""), "{name}");
    }
    let _ = cmd;
});

// examples/models/general_study.toml is the paper car as a general model, its battery payload
// moved to the paper's nine cases: its rms.csv is the full car's study's (the built-in
// `paper-ev`, same speeds and road) to 1e-10 relative, and so are its static tyre loads.
clitest!(general_example_study_is_the_full_car_study, |dir, cmd| {
    dir.write(
        "full.toml",
        "name = \"full\"\noutputs = [\"heave_m\", \"roll_rad\", \"pitch_rad\", \"battery_acc_m_s2\", \"seat_acc_m_s2\", \"tyre_force_fl_n\"]\n\
         [speeds]\nfrom_mps = 2.0\nto_mps = 40.0\nstep_mps = 2.0\n",
    );
    run_ok(cmd.args([
        "study",
        "full.toml",
        "--out",
        "full",
        "--rank-draws",
        "0",
        "--no-figures",
    ]));
    run_ok(dir.command().args([
        "study",
        example("general_study.toml").to_str().unwrap(),
        "--out",
        "general",
    ]));
    let f = Csv::parse("full", &dir.read("full/rms.csv"));
    let g = Csv::parse("general", &dir.read("general/rms.csv"));
    assert_eq!(f.rows.len(), g.rows.len());
    for (a, b) in [
        ("heave_m", "body_heave_m"),
        ("roll_rad", "body_roll_rad"),
        ("pitch_rad", "body_pitch_rad"),
        ("battery_acc_m_s2", "battery_payload_acc_m_s2"),
        ("seat_acc_m_s2", "seat_acc_m_s2"),
        ("tyre_force_fl_n", "tyre_force_fl_n"),
    ] {
        for (x, y) in f.f64s(a).iter().zip(g.f64s(b)) {
            assert!((x - y).abs() <= 1e-10 * x.abs(), "{a}: {x} vs {y}");
        }
    }
    let (fs, gs) = (
        Csv::parse("full static", &dir.read("full/static.csv")),
        Csv::parse("general static", &dir.read("general/static.csv")),
    );
    for (a, b) in [
        ("tyre_load_fr_n", "tyre_load_fr_n"),
        ("tyre_load_rl_n", "tyre_load_rl_n"),
    ] {
        for (x, y) in fs.f64s(a).iter().zip(gs.f64s(b)) {
            assert!((x - y).abs() <= 1e-10 * x.abs(), "{a}: {x} vs {y}");
        }
    }
});

// The half car's map moves its battery over e: at the grid point e = 0.6 m its heave and
// pitch RMS (mean over speeds) are the study's case 2, whose battery sits there.
clitest!(half_car_map_is_its_study_at_a_grid_point, |dir, cmd| {
    let study = example("half_car_study.toml");
    run_ok(cmd.args(["study", study.to_str().unwrap(), "--out", "s"]));
    run_ok(dir.command().args([
        "map",
        study.to_str().unwrap(),
        "--e-m",
        "-0.6,0.6,3",
        "--out",
        "m",
    ]));
    let rms = Csv::parse("rms.csv", &dir.read("s/rms.csv"));
    let map = Csv::parse("map.csv", &dir.read("m/map.csv"));
    assert_eq!(map.rows.len(), 3);
    let e = map.f64s("e_m");
    let row = e.iter().position(|&x| (x - 0.6).abs() < 1e-12).unwrap();
    for q in ["heave_m", "pitch_rad", "battery_acc_m_s2"] {
        let (a, b) = (map.get(row, q), mean_rms(&rms, 2, q));
        assert!((a - b).abs() <= 1e-9 * b, "{q}: map {a} vs study {b}");
    }
    // The baseline (case 1, e = 0) has index 1 at e = 0 m.
    let centre = e.iter().position(|&x| x.abs() < 1e-12).unwrap();
    assert!((map.get(centre, "index_paper") - 1.0).abs() < 1e-12);
    // The general model's map moves the payload over (e, f).
    run_ok(dir.command().args([
        "map",
        example("general_study.toml").to_str().unwrap(),
        "--e-m",
        "0.3,0.3,1",
        "--f-m",
        "-0.2,0.2,2",
        "--out",
        "g",
    ]));
    let g = Csv::parse("map.csv", &dir.read("g/map.csv"));
    assert_eq!(g.rows.len(), 2);
    // Left and right positions are mirror images: the same heave and roll RMS.
    let (a, b) = (g.get(0, "body_roll_rad"), g.get(1, "body_roll_rad"));
    assert!((a - b).abs() <= 1e-9 * a, "{a} vs {b}");
});

// Bad input is refused with exit status 2 at the file, line, column and key, before anything is
// written: a battery off the half car's centre line, a moved payload the general model lacks,
// an index quantity the model does not have, a half-car map off the centre line, a quarter-car
// map, a vehicle file given as a study, and the full car's sensitivities.
clitest!(family_study_errors_are_located, |dir, cmd| {
    let half = "name = \"h\"\n[vehicle]\nmodel = \"half-car\"\n[[cases]]\ne_m = 0.0\nf_m = 0.0\n[[cases]]\ne_m = 0.3\nf_m = 0.2\n";
    dir.write("half.toml", half);
    let err = run_fails(cmd.args(["study", "half.toml", "--out", "o"]));
    assert!(err.contains("half.toml:9:7: `cases[1].f_m`"), "{err}");
    assert!(err.contains("centre line"), "{err}");
    assert!(!dir.join("o").exists());

    let general = example_text("general_study.toml").replacen(
        "moves = \"battery\"",
        "moves = \"spare_wheel\"",
        1,
    );
    dir.write("general.toml", &general);
    let err = run_fails(dir.command().args(["study", "general.toml", "--out", "o"]));
    let line = line_of(&general, "moves");
    assert!(
        err.contains(&format!("general.toml:{line}:9: `moves`")),
        "{err}"
    );
    assert!(
        err.contains("spare_wheel") && err.contains("battery"),
        "{err}"
    );

    let sets = "name = \"h\"\n[vehicle]\nmodel = \"half-car\"\n[index]\n[[index.sets]]\nname = \"x\"\nquantities = [\"roll_rad\"]\n";
    dir.write("sets.toml", sets);
    let err = run_fails(dir.command().args(["study", "sets.toml", "--out", "o"]));
    assert!(
        err.contains("sets.toml:7:15: `index.sets[0].quantities[0]`") && err.contains("roll_rad"),
        "{err}"
    );

    let err = run_fails(dir.command().args([
        "map",
        example("half_car_study.toml").to_str().unwrap(),
        "--f-m",
        "-0.2,0.2,3",
        "--out",
        "o",
    ]));
    assert!(
        err.contains("--f-m") && err.contains("centre line"),
        "{err}"
    );

    let err = run_fails(dir.command().args([
        "map",
        example("quarter_car_study.toml").to_str().unwrap(),
        "--out",
        "o",
    ]));
    let q = example_text("quarter_car_study.toml");
    let line = line_of(&q, "model");
    assert!(
        err.contains(&format!(":{line}:9: `vehicle.model`")),
        "{err}"
    );
    assert!(err.contains("nothing to move"), "{err}");

    let err = run_fails(dir.command().args([
        "study",
        example("half_car.toml").to_str().unwrap(),
        "--out",
        "o",
    ]));
    assert!(
        err.contains("`model`") && err.contains("study file"),
        "{err}"
    );

    let err = run_fails(dir.command().args([
        "study",
        example("half_car_study.toml").to_str().unwrap(),
        "--sensitivities",
        "--out",
        "o",
    ]));
    assert!(err.contains("--sensitivities"), "{err}");
    assert!(!dir.join("o").exists());
});
