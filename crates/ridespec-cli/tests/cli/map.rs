//! `ridespec map` and `study --sensitivities`: every map cell against `study` run at the same
//! battery positions and aggregated here, the Parquet file against the CSV, the speed weights
//! against a hand computation, sensitivities against finite differences of two studies, and bad
//! `[map]` input.

use crate::{run_fails, run_ok, Csv, TestDir};
use parquet::file::reader::{FileReader, SerializedFileReader};

/// The grid of the map tests: 5 × 3 positions.
const E: [f64; 5] = [-0.6, -0.3, 0.0, 0.3, 0.6];
const F: [f64; 3] = [-0.2, 0.0, 0.2];

/// A small study: three speeds, a coarse frequency grid, cases at `cases` (the first is the
/// map's baseline), and the `[map]` table `map`.
fn study_text(cases: &[(f64, f64)], map: &str) -> String {
    let mut s = String::from(
        "name = \"small\"\n[speeds]\nlist_mps = [10.0, 20.0, 30.0]\nreport_mps = [10.0]\n\
         [grid]\nf_min_hz = 0.1\nf_max_hz = 40.0\npoints = 300\n",
    );
    for (i, (e, f)) in cases.iter().enumerate() {
        s.push_str(&format!(
            "[[cases]]\nname = \"c{}\"\ne_m = {e:?}\nf_m = {f:?}\n",
            i + 1
        ));
    }
    s.push_str(map);
    s
}

/// Every grid cell, e-major (the map's row order), as cases.
fn grid_cases() -> Vec<(f64, f64)> {
    E.iter()
        .flat_map(|&e| F.iter().map(move |&f| (e, f)))
        .collect()
}

const MAP: &str = "[map]\ne_m = [-0.6, 0.6, 5]\nf_m = [-0.2, 0.2, 3]\n";

fn num(s: &str) -> f64 {
    s.parse()
        .unwrap_or_else(|_| panic!("`{s}` is not a number"))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

/// Per case of `rms.csv`: per speed, the row's values of `quantity`.
fn rms_by_case(rms: &Csv, quantity: &str) -> Vec<Vec<f64>> {
    let (kc, kq) = (rms.col("case"), rms.col(quantity));
    let mut out: Vec<Vec<f64>> = Vec::new();
    for r in &rms.rows {
        let c = num(&r[kc]) as usize;
        if out.len() < c {
            out.resize(c, Vec::new());
        }
        out[c - 1].push(num(&r[kq]));
    }
    out
}

/// Runs `study` on the map's cells and checks every map cell against it, aggregated here with
/// the speed weights `w` (one per speed, summing to 1).
fn check_map_against_study(dir: &TestDir, map_out: &str, w: &[f64]) {
    let map = Csv::read(&dir.join(map_out).join("map.csv"));
    let rms = Csv::read(&dir.join("study").join("rms.csv"));
    let comfort = Csv::read(&dir.join("study").join("comfort.csv"));
    assert_eq!(map.rows.len(), E.len() * F.len());
    let agg = |xs: &[f64]| xs.iter().zip(w).map(|(x, w)| x * w).sum::<f64>();
    let body = ["heave_m", "roll_rad", "pitch_rad"];
    let per_q: Vec<Vec<Vec<f64>>> = body.iter().map(|q| rms_by_case(&rms, q)).collect();
    let seat = rms_by_case(&rms, "seat_acc_m_s2");
    let vtv = rms_by_case(&comfort, "vibration_total_value_m_s2");
    for (c, row) in map.rows.iter().enumerate() {
        let (e, f) = grid_cases()[c];
        assert!(close(num(&row[map.col("e_m")]), e, 1e-12), "row {c}: e");
        assert!(close(num(&row[map.col("f_m")]), f, 1e-12), "row {c}: f");
        let mut index = 0.0;
        for (k, q) in body.iter().enumerate() {
            let want = agg(&per_q[k][c]);
            let got = num(&row[map.col(q)]);
            assert!(
                close(got, want, 1e-9),
                "cell {c} {q}: map {got}, study {want}"
            );
            index += want / agg(&per_q[k][0]) / body.len() as f64;
        }
        let got = num(&row[map.col("index_paper")]);
        assert!(close(got, index, 1e-9), "cell {c} index: {got} vs {index}");
        let want = agg(&seat[c]);
        let got = num(&row[map.col("seat_acc_m_s2")]);
        assert!(close(got, want, 1e-9), "cell {c} seat: {got} vs {want}");
        let want = agg(&vtv[c]);
        let got = num(&row[map.col("vibration_total_value_m_s2")]);
        assert!(close(got, want, 1e-9), "cell {c} comfort: {got} vs {want}");
    }
}

fn run_study_on_grid(dir: &TestDir, cmd: &mut assert_cmd::Command) {
    dir.write("cells.toml", &study_text(&grid_cases(), MAP));
    run_ok(cmd.args([
        "study",
        "cells.toml",
        "--out",
        "study",
        "-q",
        "--no-figures",
    ]));
}

clitest!(map_cells_equal_study_and_parquet_equals_csv, |dir, cmd| {
    run_study_on_grid(&dir, &mut cmd);
    run_ok(dir.command().args([
        "map",
        "cells.toml",
        "--out",
        "map",
        "-q",
        "--figures",
        "svg",
    ]));
    let third = 1.0 / 3.0;
    check_map_against_study(&dir, "map", &[third, third, third]);

    // map.parquet holds the same table, read back with the parquet crate's reader.
    let csv = Csv::read(&dir.join("map").join("map.csv"));
    let file = std::fs::File::open(dir.join("map").join("map.parquet")).unwrap();
    let reader = SerializedFileReader::new(file).unwrap();
    let mut n = 0;
    for (i, row) in reader.get_row_iter(None).unwrap().enumerate() {
        let row = row.unwrap();
        let fields: Vec<(String, f64)> = row
            .get_column_iter()
            .map(|(name, f)| match f {
                parquet::record::Field::Double(x) => (name.clone(), *x),
                other => panic!("column {name} is not a double: {other:?}"),
            })
            .collect();
        let names: Vec<&str> = fields.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            csv.header.iter().map(String::as_str).collect::<Vec<_>>()
        );
        for (k, (_, x)) in fields.iter().enumerate() {
            assert_eq!(*x, num(&csv.rows[i][k]), "row {i} column {}", csv.header[k]);
        }
        n += 1;
    }
    assert_eq!(n, csv.rows.len());

    // The figures are well-formed SVG.
    for f in ["map_index_paper.svg", "map_heave.svg", "tornado.svg"] {
        let text = dir.read(&format!("map/figures/{f}"));
        roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{f}: {e}"));
    }
    let json: serde_json::Value = serde_json::from_str(&dir.read("map/map.json")).unwrap();
    assert_eq!(json["positions"], 15);
    assert!(
        json["optima"][0]["continuous"]["index"].as_f64().unwrap()
            <= json["optima"][0]["grid_best"]["index"].as_f64().unwrap()
    );
});

clitest!(
    histogram_and_drive_cycle_weights_match_a_hand_computation,
    |dir, cmd| {
        run_study_on_grid(&dir, &mut cmd);
        // Histogram: 1 part at 10 m/s, 3 parts at 30 m/s.
        dir.write("h.csv", "speed_mps,weight\n10,1\n30,3\n");
        run_ok(dir.command().args([
            "map",
            "cells.toml",
            "--out",
            "hist",
            "-q",
            "--no-figures",
            "--speed-histogram",
            "h.csv",
        ]));
        check_map_against_study(&dir, "hist", &[0.25, 0.0, 0.75]);
        // Drive cycle, sample-and-hold: 5 s at 20 m/s, 10 s at 10 m/s, 1 s at 30 m/s (the last
        // sample carries no time): weights 10/16, 5/16, 1/16.
        dir.write("d.csv", "time_s,speed_mps\n0,20\n5,10\n15,30\n16,0\n");
        run_ok(dir.command().args([
            "map",
            "cells.toml",
            "--out",
            "cycle",
            "-q",
            "--no-figures",
            "--drive-cycle",
            "d.csv",
        ]));
        check_map_against_study(&dir, "cycle", &[10.0 / 16.0, 5.0 / 16.0, 1.0 / 16.0]);
    }
);

/// Writes the map study with `map` as its `[map]` table, runs `map` into `out`, expects exit
/// status 2 and no `out` directory; returns stderr.
fn map_fails(dir: &TestDir, cmd: &mut assert_cmd::Command, map: &str, extra: &[&str]) -> String {
    dir.write("m.toml", &study_text(&[(0.0, 0.0)], map));
    let stderr = run_fails(
        cmd.args(["map", "m.toml", "--out", "out", "-q"])
            .args(extra),
    );
    assert!(!dir.join("out").exists(), "--out was created:\n{stderr}");
    stderr
}

/// The line and column (1-based) of the first `needle` in the map study with `map`.
fn place(map: &str, needle: &str) -> (usize, usize) {
    let text = study_text(&[(0.0, 0.0)], map);
    let at = text.find(needle).expect("needle");
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = at - before.rfind('\n').map_or(0, |p| p + 1) + 1;
    (line, col)
}

clitest!(bad_map_input_is_located_and_writes_nothing, |dir, cmd| {
    for (map, key, at) in [
        ("[map]\ne_m = [0.6, -0.6, 5]\n", "map.e_m", "[0.6"),
        ("[map]\nf_m = [-0.2, 0.2, 0]\n", "map.f_m", "[-0.2"),
        (
            "[map]\nfootprint_m = [[0.0, 0.0], [0.5, 0.3], [0.5, 0.0], [0.0, 0.3]]\n",
            "map.footprint_m",
            "[[0.0",
        ),
        (
            "[map]\naggregation = \"weighted\"\n",
            "map.aggregation",
            "\"weighted\"",
        ),
    ] {
        let stderr = map_fails(&dir, &mut dir.command(), map, &[]);
        let (l, c) = place(map, at);
        let want = format!("m.toml:{l}:{c}: `{key}`");
        assert!(stderr.contains(&want), "want `{want}` in:\n{stderr}");
    }
    // Histogram rows: a negative weight, a speed outside the sweep, a line that is not numbers.
    for (csv, want) in [
        ("speed_mps,weight\n10,1\n20,-2\n", "h.csv:3:4: `weight`"),
        ("speed_mps,weight\n10,1\n45,2\n", "h.csv:3:1: `speed_mps`"),
        (
            "speed_mps,weight\n10,1\n20;2\n",
            "h.csv:3:5: expected 2 values",
        ),
    ] {
        dir.write("h.csv", csv);
        let map = "[map]\nspeed_histogram = \"h.csv\"\n";
        let stderr = map_fails(&dir, &mut dir.command(), map, &[]);
        assert!(stderr.contains(want), "want `{want}` in:\n{stderr}");
    }
    // A speed file the study names that is missing or not a regular file is placed at the
    // study's key.
    std::fs::create_dir_all(dir.join("adir")).unwrap();
    for (map, key) in [
        (
            "[map]\nspeed_histogram = \"nope.csv\"\n",
            "map.speed_histogram",
        ),
        ("[map]\ndrive_cycle = \"adir\"\n", "map.drive_cycle"),
    ] {
        let stderr = map_fails(&dir, &mut dir.command(), map, &[]);
        let at = map.split(" = ").nth(1).unwrap().trim_end();
        let (l, c) = place(map, at);
        let want = format!("m.toml:{l}:{c}: `{key}`");
        assert!(stderr.contains(&want), "want `{want}` in:\n{stderr}");
    }
    // Flags are named as flags.
    let stderr = map_fails(&dir, &mut cmd, "", &["--e-m", "0.5,-0.5,3"]);
    assert!(stderr.contains("--e-m:"), "{stderr}");
});

clitest!(
    study_sensitivities_agree_with_finite_differences,
    |dir, cmd| {
        // One case; the derivative of the mean heave RMS with respect to the front-right spring.
        let vehicle = |k1: f64| {
            format!("[vehicle]\npreset = \"paper-ev\"\nspring_n_per_m = [{k1:?}, 25000.0, 24000.0, 24000.0]\n")
        };
        let base = study_text(&[(0.3, -0.2)], "");
        dir.write("s.toml", &format!("{base}{}", vehicle(25000.0)));
        run_ok(cmd.args([
            "study",
            "s.toml",
            "--out",
            "s",
            "-q",
            "--no-figures",
            "--sensitivities",
        ]));
        let sens = Csv::read(&dir.join("s").join("sensitivity.csv"));
        let row = sens
            .rows
            .iter()
            .find(|r| {
                r[sens.col("parameter")] == "k_s1_n_m" && r[sens.col("quantity")] == "heave_m"
            })
            .expect("a k_s1_n_m / heave_m row");
        let analytic = num(&row[sens.col("derivative")]);
        let h = 2.5;
        let mean_heave = |name: &str, k1: f64| {
            dir.write(name, &format!("{base}{}", vehicle(k1)));
            let out = name.trim_end_matches(".toml");
            run_ok(
                dir.command()
                    .args(["study", name, "--out", out, "-q", "--no-figures"]),
            );
            let rms = Csv::read(&dir.join(out).join("rms.csv"));
            let v = &rms_by_case(&rms, "heave_m")[0];
            v.iter().sum::<f64>() / v.len() as f64
        };
        let fd = (mean_heave("plus.toml", 25000.0 + h) - mean_heave("minus.toml", 25000.0 - h))
            / (2.0 * h);
        assert!(
            close(analytic, fd, 1e-5),
            "analytic {analytic:e}, finite difference {fd:e}"
        );
        let el = num(&row[sens.col("elasticity")]);
        let rms = num(&row[sens.col("aggregated_value")]);
        assert!(close(el, 25000.0 / rms * analytic, 1e-9));
    }
);

clitest!(ranking_csv_matches_rms_and_the_summary_marks, |dir, cmd| {
    // Three cases; ranking.csv's baseline index is recomputed from rms.csv (mean over speeds),
    // and the summary's `~` marks are the cases ranking.csv calls unstable.
    let cases = [(0.0, 0.0), (0.6, -0.2), (-0.6, 0.2)];
    dir.write("r.toml", &study_text(&cases, ""));
    let stdout = run_ok(cmd.args([
        "study",
        "r.toml",
        "--out",
        "r",
        "--no-figures",
        "--rank-draws",
        "20",
    ]));
    let rms = Csv::read(&dir.join("r").join("rms.csv"));
    let ranking = Csv::read(&dir.join("r").join("ranking.csv"));
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let body = ["heave_m", "roll_rad", "pitch_rad"];
    let per_q: Vec<Vec<Vec<f64>>> = body.iter().map(|q| rms_by_case(&rms, q)).collect();
    let mut unstable = Vec::new();
    for r in ranking
        .rows
        .iter()
        .filter(|r| r[ranking.col("index_set")] == "paper")
    {
        let c = num(&r[ranking.col("case")]) as usize - 1;
        let want: f64 = (0..3)
            .map(|k| mean(&per_q[k][c]) / mean(&per_q[k][0]))
            .sum::<f64>()
            / 3.0;
        let got = num(&r[ranking.col("baseline_index")]);
        assert!(close(got, want, 1e-9), "case {c}: {got} vs {want}");
        let pct = num(&r[ranking.col("baseline_change_vs_case_1_pct")]);
        assert!(
            (pct - 100.0 * (want - 1.0)).abs() < 1e-7,
            "case {c}: {pct} %"
        );
        for col in [
            "rank_kept_leave_one_out_fraction",
            "rank_kept_band_edge_fraction",
            "rank_kept_road_class_fraction",
            "rank_kept_vehicle_fraction",
        ] {
            let x = num(&r[ranking.col(col)]);
            assert!((0.0..=1.0).contains(&x), "{col} = {x}");
        }
        if r[ranking.col("rank_stable")] == "false" {
            unstable.push(c + 1);
        }
    }
    let marked: Vec<usize> = stdout
        .lines()
        .filter_map(|l| {
            let cells: Vec<&str> = l.split_whitespace().collect();
            let case: usize = cells.first()?.parse().ok()?;
            cells.iter().any(|c| c.starts_with('~')).then_some(case)
        })
        .collect();
    // The `paper` rank column is the first rank; a case marked only for battery-comfort
    // would also count, so check the paper set's unstable cases are all marked.
    for c in &unstable {
        assert!(
            marked.contains(c),
            "case {c} unstable but not marked:\n{stdout}"
        );
    }
    assert_eq!(
        stdout.contains("~ rank not stable"),
        !marked.is_empty(),
        "{stdout}"
    );
});
