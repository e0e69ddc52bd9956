//! `fatigue.csv` of a study with a `[fatigue]` table: a well-formed table whose rows agree
//! with each other (life = 1/damage, hours, kilometres) and whose aggregate rows are the
//! weighted means of the per-speed rows, recomputed here from the file; bad values exit 2 with
//! the file, line, column and key.

use crate::{num, run_fails, run_ok, Csv, TestDir};

/// Two cases, three speeds, a small grid, speed weights 1:3:0, a default S–N curve for the
/// forces and one per quantity for a suspension travel.
const STUDY: &str = r#"name = "fatigue"

[[cases]]
name = "concentric"
e_m = 0.0
f_m = 0.0

[[cases]]
name = "front right"
e_m = 0.3
f_m = -0.2

[speeds]
list_mps = [10.0, 20.0, 30.0]
report_mps = [20.0]

[grid]
f_min_hz = 0.05
f_max_hz = 100.0
points = 300

[index]
speed_weights = [1.0, 3.0, 0.0]

[fatigue]
k = 4.0
c = 1e20
methods = ["narrow-band", "dirlik", "tovo-benasciutti"]
quantities = ["tyre_force_fr_n", "tyre_force_fl_n", "tyre_force_rr_n", "tyre_force_rl_n", "suspension_travel_fl_m"]

[fatigue.sn.suspension_travel_fl_m]
k = 3.0
c = 1e-3
"#;

clitest!(
    /// The file is a table of finite numbers, one row per case, quantity, speed and method and
    /// one aggregate row per case, quantity and method; each aggregate damage rate is the mean
    /// of its per-speed rows weighted by `index.speed_weights`, and the terminal names the
    /// shortest life.
    fatigue_csv_is_well_formed_and_aggregates_by_the_speed_weights,
    |dir, cmd| {
        dir.write("s.toml", STUDY);
        let stdout = run_ok(cmd.args([
            "study",
            "s.toml",
            "--out",
            "out",
            "--rank-draws",
            "0",
            "--no-figures",
        ]));
        let csv = Csv::read(&dir.join("out/fatigue.csv"));
        assert_eq!(
            csv.header,
            [
                "case",
                "quantity",
                "speeds",
                "speed_m_s",
                "method",
                "damage_rate_per_s",
                "life_s",
                "life_h",
                "life_km"
            ]
        );
        let (cases, quantities, speeds, methods) = (2, 5, 3, 3);
        assert_eq!(
            csv.rows.len(),
            cases * quantities * (speeds + 1) * methods,
            "rows"
        );
        let (w, v) = ([1.0, 3.0, 0.0], [10.0, 20.0, 30.0]);
        let mean_v = (w[0] * v[0] + w[1] * v[1] + w[2] * v[2]) / 4.0;
        let col = |r: &Vec<String>, name: &str| r[csv.col(name)].clone();
        for r in &csv.rows {
            let d = num(&col(r, "damage_rate_per_s"));
            let life = num(&col(r, "life_s"));
            let speed = num(&col(r, "speed_m_s"));
            assert!(d > 0.0);
            assert!((life * d - 1.0).abs() < 1e-12);
            assert!((num(&col(r, "life_h")) * 3600.0 / life - 1.0).abs() < 1e-12);
            assert!((num(&col(r, "life_km")) * 1000.0 / (life * speed) - 1.0).abs() < 1e-12);
            if col(r, "speeds") == "distribution" {
                assert!((speed - mean_v).abs() < 1e-12);
                // The per-speed rows of the same case, quantity and method.
                let same: Vec<&Vec<String>> = csv
                    .rows
                    .iter()
                    .filter(|o| {
                        col(o, "speeds") == "one"
                            && ["case", "quantity", "method"]
                                .iter()
                                .all(|k| col(o, k) == col(r, k))
                    })
                    .collect();
                assert_eq!(same.len(), speeds);
                let mut want = 0.0;
                for o in same {
                    let s = num(&col(o, "speed_m_s"));
                    let j = v.iter().position(|&x| x == s).unwrap();
                    want += w[j] * num(&col(o, "damage_rate_per_s"));
                }
                want /= w.iter().sum::<f64>();
                assert!(
                    (d / want - 1.0).abs() < 1e-12,
                    "{r:?}: aggregate {d} vs weighted mean {want}"
                );
            } else {
                assert_eq!(col(r, "speeds"), "one");
            }
        }
        // A narrow-band estimate is never below Dirlik's (an upper bound of rainflow damage).
        let nb: Vec<f64> = csv
            .rows
            .iter()
            .filter(|r| col(r, "method") == "narrow-band")
            .map(|r| num(&col(r, "damage_rate_per_s")))
            .collect();
        let dk: Vec<f64> = csv
            .rows
            .iter()
            .filter(|r| col(r, "method") == "dirlik")
            .map(|r| num(&col(r, "damage_rate_per_s")))
            .collect();
        assert!(nb.iter().zip(&dk).all(|(a, b)| a >= b));
        assert!(
            stdout.contains("Fatigue: shortest life") && stdout.contains("fatigue.csv"),
            "{stdout}"
        );
        let summary = dir.read("out/summary.json");
        assert!(summary.contains("fatigue.csv"), "summary.json lists it");
    }
);

/// `STUDY` with the line `old` replaced by `new`; the 1-based line of the replacement.
fn edit(old: &str, new: &str) -> (String, usize) {
    let lines: Vec<&str> = STUDY.lines().collect();
    let at = lines
        .iter()
        .position(|l| *l == old)
        .expect("a line of STUDY");
    let mut out: Vec<&str> = lines.clone();
    out[at] = new;
    (out.join("\n") + "\n", at + 1)
}

/// Runs the study on `text` and checks the shared marks of a bad input: exit 2, the place
/// `s.toml:LINE:COL`, the key, nothing in `out`.
fn fails_at(dir: &TestDir, cmd: &mut assert_cmd::Command, text: &str, line: usize, key: &str) {
    dir.write("s.toml", text);
    let stderr = run_fails(cmd.args(["study", "s.toml", "--out", "out", "--rank-draws", "0"]));
    assert!(
        stderr.contains(&format!("s.toml:{line}:")),
        "expected line {line}:\n{stderr}"
    );
    let located = stderr
        .split(':')
        .nth(2)
        .and_then(|c| c.trim().parse::<usize>().ok());
    assert!(located.is_some_and(|c| c >= 1), "a column:\n{stderr}");
    assert!(
        stderr.contains(&format!("`{key}")),
        "expected `{key}`:\n{stderr}"
    );
    assert!(dir.listing("out").is_empty(), "nothing written");
}

clitest!(
    /// A negative exponent, a zero constant, an unknown method and an S–N curve for an unknown
    /// quantity are each refused with exit status 2 at their line and key.
    fatigue_bad_values_exit_2_with_their_place_and_key,
    |dir, cmd| {
        let (text, line) = edit("k = 4.0", "k = -4.0");
        fails_at(&dir, &mut cmd, &text, line, "fatigue.k");
        let (text, line) = edit("c = 1e20", "c = 0.0");
        fails_at(&dir, &mut dir.command(), &text, line, "fatigue.c");
        let (text, line) = edit(
            r#"methods = ["narrow-band", "dirlik", "tovo-benasciutti"]"#,
            r#"methods = ["narrow-band", "rainbow"]"#,
        );
        fails_at(&dir, &mut dir.command(), &text, line, "fatigue.methods");
        let (text, line) = edit("[fatigue.sn.suspension_travel_fl_m]", "[fatigue.sn.nope_n]");
        fails_at(&dir, &mut dir.command(), &text, line, "fatigue.sn.nope_n");
        let (text, line) = edit("c = 1e-3", "c = -1e-3");
        fails_at(
            &dir,
            &mut dir.command(),
            &text,
            line,
            "fatigue.sn.suspension_travel_fl_m.c",
        );
    }
);
