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
        report_fatigue_section_is_fatigue_csv(&dir.read("out/report.html"), &csv, methods);
    }
);

/// The text of a table cell or header: its text nodes joined.
fn cell_text(n: roxmltree::Node) -> String {
    n.descendants()
        .filter(|d| d.is_text())
        .filter_map(|d| d.text())
        .collect::<String>()
        .trim()
        .to_string()
}

/// A number the report printed: `∞` is infinite, else a float (three significant figures).
fn printed(s: &str) -> f64 {
    if s == "∞" {
        f64::INFINITY
    } else {
        s.parse()
            .unwrap_or_else(|_| panic!("not a number in the report: `{s}`"))
    }
}

/// `a` (printed to three significant figures) is `b` (full precision from fatigue.csv).
fn same_3sf(what: &str, a: f64, b: f64) {
    let ok = if b.is_infinite() {
        a == b
    } else {
        (a - b).abs() <= 5e-3 * b.abs()
    };
    assert!(ok, "{what}: report {a} vs fatigue.csv {b}");
}

/// report.html's fatigue section, parsed as XML (well-formed), holds the numbers of the same
/// run's fatigue.csv: per case, quantity and method the aggregate damage rate and life in
/// hours, and the life at the report speed (20 m/s); the navigation links to it.
fn report_fatigue_section_is_fatigue_csv(html: &str, csv: &Csv, n_methods: usize) {
    assert!(
        html.contains("<a href=\"#fatigue\">Fatigue</a>"),
        "nav link"
    );
    let start = html.find("<h2 id=\"fatigue\">").expect("a fatigue section");
    let end = html[start + 4..]
        .find("<h2 ")
        .map_or(html.len(), |e| start + 4 + e);
    let section = format!("<div>{}</div>", &html[start..end]);
    let doc = roxmltree::Document::parse(&section)
        .unwrap_or_else(|e| panic!("the fatigue section is not well-formed: {e}\n{section}"));
    let table = |id: &str| -> Vec<Vec<String>> {
        let t = doc
            .descendants()
            .find(|n| n.attribute("id") == Some(id))
            .unwrap_or_else(|| panic!("no table {id}"));
        t.children()
            .filter(|n| n.has_tag_name("tr"))
            .map(|tr| {
                tr.children()
                    .filter(|c| c.is_element())
                    .map(cell_text)
                    .collect()
            })
            .collect()
    };
    let col = |r: &Vec<String>, name: &str| r[csv.col(name)].clone();
    let find = |case: &str, q: &str, speeds: &str, method: &str, speed: Option<f64>| {
        csv.rows
            .iter()
            .find(|r| {
                col(r, "case") == case
                    && col(r, "quantity") == q
                    && col(r, "speeds") == speeds
                    && col(r, "method") == method
                    && speed.is_none_or(|v| num(&col(r, "speed_m_s")) == v)
            })
            .unwrap_or_else(|| panic!("no fatigue.csv row {case} {q} {speeds} {method}"))
            .clone()
    };
    let agg = table("table-fatigue");
    let header = &agg[0];
    let methods: Vec<String> = header[3..]
        .iter()
        .step_by(2)
        .map(|h| h.trim_end_matches(" damage rate (1/s)").to_string())
        .collect();
    assert_eq!(methods.len(), n_methods, "{header:?}");
    let rows = &agg[1..];
    let aggregates = csv
        .rows
        .iter()
        .filter(|r| col(r, "speeds") == "distribution")
        .count();
    assert_eq!(
        rows.len() * n_methods,
        aggregates,
        "one row per case and quantity"
    );
    for r in rows {
        for (j, m) in methods.iter().enumerate() {
            let c = find(&r[0], &r[2], "distribution", m, None);
            let what = format!("case {} {} {m}", r[0], r[2]);
            same_3sf(
                &what,
                printed(&r[3 + 2 * j]),
                num(&col(&c, "damage_rate_per_s")),
            );
            same_3sf(&what, printed(&r[4 + 2 * j]), num(&col(&c, "life_h")));
        }
    }
    let at = table("table-fatigue-speeds");
    assert_eq!(at.len() - 1, rows.len(), "one report speed");
    for r in &at[1..] {
        assert_eq!(printed(&r[2]), 20.0);
        for (j, m) in methods.iter().enumerate() {
            let c = find(&r[0], &r[1], "one", m, Some(20.0));
            same_3sf(
                &format!("case {} {} {m} at 20 m/s", r[0], r[1]),
                printed(&r[3 + j]),
                num(&col(&c, "life_h")),
            );
        }
    }
}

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
