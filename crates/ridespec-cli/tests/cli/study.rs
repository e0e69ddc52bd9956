//! `ridespec study paper`: the files it writes, their shape, and physical checks on their values.

use crate::{num, rel_diff, run_ok, Csv, TestDir, PAPER_CASES};
use std::collections::BTreeSet;

/// The files `study` writes, README.md (output files) and the CLI's help.
/// ranking.csv joined the list with rank stability (issue 12), road_holding.csv with the
/// decision quantities (issue 15).
pub const STUDY_FILES: [&str; 16] = [
    // The output set's manifest (crates/ridespec-cli/src/output_set.rs).
    ".ridespec-set",
    "charpoly.csv",
    "comfort.csv",
    "figures",
    "frf.csv",
    "index.csv",
    "mode_shapes.csv",
    "modes.csv",
    "psd.csv",
    "ranking.csv",
    "report.html",
    "rms.csv",
    "road_holding.csv",
    "static.csv",
    "stats.csv",
    "summary.json",
];

/// Columns holding text rather than numbers.
const TEXT_COLUMNS: [&str; 14] = [
    "dominant_dof",
    "shape",
    "output",
    "input",
    "unit",
    "dof",
    "aggregation",
    "comfort_category",
    "quantity",
    // ranking.csv: the index set's name and two true/false columns.
    "index_set",
    "rank_stable",
    "baseline_rank_stable",
    // Empty where they do not apply; checked in `comfort_and_stats_files`.
    "lift_off_probability",
    "prob_abs_exceeds_9_81_m_s2",
];

const G: f64 = 9.81;
const BODY_KG: f64 = 1500.0;
const BATTERY_KG: f64 = 300.0;
const WHEEL_KG: f64 = 45.0;
const TYRE_N_PER_M: f64 = 180_000.0;
/// Corner positions (x, y), docs/conventions.md#corners: FR (a, −c), FL (a, +d), RR (−b, −c),
/// RL (−b, +d).
const CORNER_XY: [(f64, f64); 4] = [(1.4, -0.8), (1.4, 0.8), (-1.7, -0.8), (-1.7, 0.8)];
const GRID_POINTS: usize = 2048;
const SPEEDS: usize = 46;

/// Runs `study paper --out out` plus `extra` in `dir` and returns stdout.
pub fn run_paper(dir: &TestDir, cmd: &mut assert_cmd::Command, extra: &[&str]) -> String {
    let stdout = run_ok(cmd.args(["study", "paper", "--out", "out"]).args(extra));
    assert!(dir.join("out").is_dir());
    stdout
}

fn read(dir: &TestDir, name: &str) -> Csv {
    Csv::read(&dir.join("out").join(name))
}

/// Trapezoidal ∫ g df.
fn trapezoid(f: &[f64], g: &[f64]) -> f64 {
    f.windows(2)
        .zip(g.windows(2))
        .map(|(f, g)| 0.5 * (f[1] - f[0]) * (g[0] + g[1]))
        .sum()
}

clitest!(writes_every_file_and_nothing_else, |dir, cmd| {
    run_paper(&dir, &mut cmd, &[]);
    // Exactly these files: no temporary file left behind, the manifest the only hidden one.
    assert_eq!(dir.listing("out"), STUDY_FILES.to_vec());
    for name in dir.listing("out") {
        assert!(
            (!name.starts_with('.') || name == ".ridespec-set") && !name.ends_with(".tmp"),
            "{name}"
        );
    }
    let beside: Vec<String> = dir
        .listing("")
        .into_iter()
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(beside.is_empty(), "staging left beside --out: {beside:?}");
});

clitest!(every_csv_has_its_header_columns, |dir, cmd| {
    run_paper(&dir, &mut cmd, &[]);
    let header = |name: &str| read(&dir, name);
    header("static.csv").assert_header_starts(
        "static.csv",
        &[
            "case",
            "e_m",
            "f_m",
            "heave_m",
            "roll_rad",
            "pitch_rad",
            "z1_m",
            "z2_m",
            "z3_m",
            "z4_m",
        ],
    );
    let modes = header("modes.csv");
    modes.assert_header_starts("modes.csv", &["case", "mode", "freq_hz", "omega_rad_s"]);
    let (damping, dominant) = (modes.col("damping_ratio"), modes.col("dominant_dof"));
    assert!(damping < dominant, "{:?}", modes.header);
    modes.col("damped_freq_hz");
    assert_eq!(
        header("charpoly.csv").header,
        ["case", "power", "coefficient"]
    );
    header("frf.csv").assert_header_starts(
        "frf.csv",
        &[
            "case",
            "freq_hz",
            "output",
            "input",
            "magnitude",
            "phase_deg",
        ],
    );
    header("psd.csv").assert_header_starts(
        "psd.csv",
        &[
            "case",
            "speed_mps",
            "freq_hz",
            "heave_m2_per_hz",
            "roll_rad2_per_hz",
            "pitch_rad2_per_hz",
        ],
    );
    header("rms.csv").assert_header_starts(
        "rms.csv",
        &[
            "case",
            "e_m",
            "f_m",
            "speed_mps",
            "heave_m",
            "roll_rad",
            "pitch_rad",
        ],
    );
    let index = header("index.csv");
    index.assert_header_starts(
        "index.csv",
        &[
            "case",
            "heave_norm",
            "roll_norm",
            "pitch_norm",
            "index",
            "rank",
        ],
    );
    for c in ["heave_change_pct", "roll_change_pct", "pitch_change_pct"] {
        index.col(c);
    }
    header("mode_shapes.csv").assert_header_starts("mode_shapes.csv", &["case", "mode"]);
});

clitest!(row_counts_and_every_number_finite, |dir, cmd| {
    run_paper(&dir, &mut cmd, &[]);
    let mut csvs = Vec::new();
    for name in STUDY_FILES.iter().filter(|n| n.ends_with(".csv")) {
        let csv = read(&dir, name);
        for (j, h) in csv.header.iter().enumerate() {
            if TEXT_COLUMNS.contains(&h.as_str()) {
                continue;
            }
            for r in &csv.rows {
                num(&r[j]); // panics on anything but a finite number
            }
        }
        // Every file is per case, cases 1..=9, in order.
        let cases: Vec<usize> = csv.f64s("case").iter().map(|&c| c as usize).collect();
        assert!(
            cases.windows(2).all(|w| w[0] <= w[1]),
            "{name}: cases out of order"
        );
        assert_eq!(
            cases.iter().copied().collect::<BTreeSet<_>>(),
            (1..=9).collect::<BTreeSet<_>>(),
            "{name}"
        );
        csvs.push((*name, csv));
    }
    let get = |n: &str| &csvs.iter().find(|(m, _)| *m == n).unwrap().1;
    let per_case = |n: &str, k: usize| {
        let csv = get(n);
        assert_eq!(csv.rows.len(), 9 * k, "{n}: rows");
        for c in 1..=9 {
            assert_eq!(csv.case_rows(c).len(), k, "{n}: rows of case {c}");
        }
    };
    per_case("static.csv", 1);
    per_case("modes.csv", 7);
    per_case("mode_shapes.csv", 7 * 7);
    per_case("charpoly.csv", 15);
    per_case("psd.csv", 5 * GRID_POINTS);
    per_case("rms.csv", SPEEDS);
    per_case("index.csv", 1);
    per_case("comfort.csv", SPEEDS);
    // 3 outputs (heave, roll, pitch) × 4 road inputs at every grid frequency.
    per_case("frf.csv", GRID_POINTS * 3 * 4);

    // The battery positions are the paper's (docs/conventions.md#paper-study, paper Table 1).
    for name in ["static.csv", "rms.csv"] {
        let csv = get(name);
        for c in 1..=9 {
            for i in csv.case_rows(c) {
                let (e, f) = PAPER_CASES[c - 1];
                assert_eq!(
                    (csv.get(i, "e_m"), csv.get(i, "f_m")),
                    (e, f),
                    "{name} case {c}"
                );
            }
        }
    }
    // Modes 1..=7 per case; charpoly powers 14 … 0, monic.
    let modes = get("modes.csv");
    let charpoly = get("charpoly.csv");
    for c in 1..=9 {
        let m: Vec<f64> = modes
            .case_rows(c)
            .iter()
            .map(|&i| modes.get(i, "mode"))
            .collect();
        assert_eq!(m, (1..=7).map(f64::from).collect::<Vec<_>>());
        let rows = charpoly.case_rows(c);
        let powers: Vec<f64> = rows.iter().map(|&i| charpoly.get(i, "power")).collect();
        assert_eq!(powers, (0..=14).rev().map(f64::from).collect::<Vec<_>>());
        assert_eq!(
            charpoly.get(rows[0], "coefficient"),
            1.0,
            "case {c}: not monic"
        );
    }
    // RMS at 1, 2, …, 46 m/s (docs/conventions.md#paper-study).
    let rms = get("rms.csv");
    for c in 1..=9 {
        let v: Vec<f64> = rms
            .case_rows(c)
            .iter()
            .map(|&i| rms.get(i, "speed_mps"))
            .collect();
        assert_eq!(v, (1..=46).map(f64::from).collect::<Vec<_>>());
    }
    // The PSD at five report speeds from the sweep, each on the full 2048-point grid.
    let psd = get("psd.csv");
    let speeds: BTreeSet<u64> = psd.f64s("speed_mps").iter().map(|v| v.to_bits()).collect();
    assert_eq!(speeds.len(), 5);
    for s in &speeds {
        let v = f64::from_bits(*s);
        assert!(
            v.fract() == 0.0 && (1.0..=46.0).contains(&v),
            "report speed {v}"
        );
    }
});

clitest!(full_psd_writes_every_speed, |dir, cmd| {
    run_paper(&dir, &mut cmd, &["--full-psd", "--quiet"]);
    let text = dir.read("out/psd.csv");
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("case,speed_mps,freq_hz,"));
    let mut n = 0usize;
    let mut speeds = BTreeSet::new();
    for l in lines {
        n += 1;
        let v: f64 = num(l.split(',').nth(1).unwrap());
        speeds.insert(v as u64);
    }
    assert_eq!(n, 9 * SPEEDS * GRID_POINTS);
    assert_eq!(speeds, (1..=46).collect::<BTreeSet<u64>>());
    // rms.csv is unchanged in shape: 9 × 46.
    assert_eq!(read(&dir, "rms.csv").rows.len(), 9 * SPEEDS);
});

clitest!(static_matches_spec_and_balances_the_weights, |dir, cmd| {
    run_paper(&dir, &mut cmd, &[]);
    let st = read(&dir, "static.csv");
    // The check of docs/conventions.md#static-equilibrium: concentric battery,
    // δ = (−208.44 mm, 0, +0.5966°).
    let r1 = st.case_rows(1)[0];
    assert!((st.get(r1, "heave_m") * 1e3 + 208.44).abs() < 5e-3, "heave");
    assert!(
        (st.get(r1, "pitch_rad").to_degrees() - 0.5966).abs() < 5e-5,
        "pitch"
    );
    assert!(st.get(r1, "roll_rad").abs() < 1e-12, "roll");
    let total_weight = (BODY_KG + BATTERY_KG + 4.0 * WHEEL_KG) * G;
    for c in 1..=9 {
        let r = st.case_rows(c)[0];
        let (e, f) = PAPER_CASES[c - 1];
        // Tyre loads from the wheel deflections, F_i = −kt·z_i (road at 0).
        let loads: Vec<f64> = (1..=4)
            .map(|i| -TYRE_N_PER_M * st.get(r, &format!("z{i}_m")))
            .collect();
        let sum: f64 = loads.iter().sum();
        assert!(
            rel_diff(sum, total_weight) < 1e-9,
            "case {c}: Σ loads {sum} N"
        );
        // The whole car is a free body: tyre forces balance the weights' moments too.
        let my: f64 = loads.iter().zip(CORNER_XY).map(|(l, (x, _))| l * x).sum();
        let my_want = G * (BATTERY_KG * e + WHEEL_KG * CORNER_XY.iter().map(|p| p.0).sum::<f64>());
        assert!(
            (my - my_want).abs() < 1e-6,
            "case {c}: pitch moment {my} vs {my_want}"
        );
        let mx: f64 = loads.iter().zip(CORNER_XY).map(|(l, (_, y))| l * y).sum();
        let mx_want = G * (BATTERY_KG * f + WHEEL_KG * CORNER_XY.iter().map(|p| p.1).sum::<f64>());
        assert!(
            (mx - mx_want).abs() < 1e-6,
            "case {c}: roll moment {mx} vs {mx_want}"
        );
        // The tyre-load columns, where written, agree.
        for (i, tag) in ["fr", "fl", "rr", "rl"].iter().enumerate() {
            let name = format!("tyre_load_{tag}_n");
            if st.header.contains(&name) {
                assert!(
                    rel_diff(st.get(r, &name), loads[i]) < 1e-9,
                    "case {c} {name}"
                );
            }
        }
    }
    // docs/conventions.md#static-equilibrium: moving the battery forward increases the nose-down
    // pitch (cases 9, 8, 1, 7, 6).
    let pitch: Vec<f64> = [9, 8, 1, 7, 6]
        .iter()
        .map(|&c| st.get(st.case_rows(c)[0], "pitch_rad"))
        .collect();
    assert!(pitch.windows(2).all(|w| w[0] < w[1]), "{pitch:?}");
});

clitest!(charpoly_of_case_1_matches_paper_eq_14, |dir, cmd| {
    run_paper(&dir, &mut cmd, &[]);
    // The paper's printed Eq. (14), s^14 … s^0, four significant figures.
    let paper = [
        1.0, 169.9, 2.924e4, 2.728e6, 2.408e8, 1.379e10, 7.357e11, 2.472e13, 7.692e14, 1.142e16,
        1.665e17, 1.294e18, 1.061e19, 3.818e19, 1.765e20,
    ];
    let cp = read(&dir, "charpoly.csv");
    let rows = cp.case_rows(1);
    assert_eq!(rows.len(), 15);
    for (k, (&i, want)) in rows.iter().zip(paper).enumerate() {
        assert_eq!(cp.get(i, "power"), (14 - k) as f64);
        let got = cp.get(i, "coefficient");
        assert!(
            rel_diff(got, want) < 1e-3,
            "s^{}: {got} vs the paper's {want}",
            14 - k
        );
    }
});

clitest!(mirror_image_batteries_give_equal_rms, |dir, cmd| {
    run_paper(&dir, &mut cmd, &[]);
    let rms = read(&dir, "rms.csv");
    // The paper car is left/right symmetric (c = d, equal corners) and both tracks share one
    // PSD with a real coherence, so f → −f mirrors the response: heave, pitch and |roll| RMS
    // are equal for cases 2/3 and 4/5.
    for (a, b) in [(2, 3), (4, 5)] {
        let (ra, rb) = (rms.case_rows(a), rms.case_rows(b));
        for (&i, &j) in ra.iter().zip(&rb) {
            for q in ["heave_m", "pitch_rad", "roll_rad"] {
                let (x, y) = (rms.get(i, q), rms.get(j, q));
                assert!(rel_diff(x, y) < 1e-9, "cases {a}/{b} {q}: {x} vs {y}");
            }
        }
    }
    // With the battery on the centre line (f = 0) roll decouples from heave and pitch, and
    // the roll inertia Ixx + Mb·f² does not depend on e: roll RMS is the same for 1, 6–9.
    let r1 = rms.case_rows(1);
    for c in [6, 7, 8, 9] {
        for (&i, &j) in r1.iter().zip(&rms.case_rows(c)) {
            let (x, y) = (rms.get(i, "roll_rad"), rms.get(j, "roll_rad"));
            assert!(rel_diff(x, y) < 1e-9, "case {c} roll: {y} vs case 1 {x}");
        }
    }
});

clitest!(rms_is_the_integral_of_the_written_psd, |dir, cmd| {
    run_paper(&dir, &mut cmd, &[]);
    let psd = read(&dir, "psd.csv");
    let rms = read(&dir, "rms.csv");
    let (speed_col, freq_col) = (psd.col("speed_mps"), psd.col("freq_hz"));
    let mut checked = 0;
    for c in 1..=9 {
        let rows = psd.case_rows(c);
        // Group this case's PSD rows by speed, in file order.
        let mut groups: Vec<(f64, Vec<usize>)> = Vec::new();
        for i in rows {
            let v = num(&psd.rows[i][speed_col]);
            match groups.last_mut() {
                Some((w, g)) if *w == v => g.push(i),
                _ => groups.push((v, vec![i])),
            }
        }
        assert_eq!(groups.len(), 5, "case {c}: report speeds");
        for (v, g) in groups {
            let f: Vec<f64> = g.iter().map(|&i| num(&psd.rows[i][freq_col])).collect();
            assert_eq!(f.len(), GRID_POINTS);
            // The default grid: 2048 points log-spaced over 0.01–200 Hz (docs/conventions.md#rms).
            for (k, &fk) in f.iter().enumerate() {
                let want = 0.01 * (200.0f64 / 0.01).powf(k as f64 / (GRID_POINTS - 1) as f64);
                assert!(rel_diff(fk, want) < 1e-12, "grid point {k}: {fk} vs {want}");
            }
            let rms_row = rms
                .case_rows(c)
                .into_iter()
                .find(|&i| rms.get(i, "speed_mps") == v)
                .unwrap_or_else(|| panic!("no rms row for case {c} at {v} m/s"));
            for (p, q) in [
                ("heave_m2_per_hz", "heave_m"),
                ("roll_rad2_per_hz", "roll_rad"),
                ("pitch_rad2_per_hz", "pitch_rad"),
            ] {
                let j = psd.col(p);
                let gq: Vec<f64> = g.iter().map(|&i| num(&psd.rows[i][j])).collect();
                assert!(
                    gq.iter().all(|&x| x >= 0.0),
                    "case {c} {v} m/s {p}: negative PSD"
                );
                let want = trapezoid(&f, &gq).sqrt();
                let got = rms.get(rms_row, q);
                // psd.csv carries densities to single precision (relative rounding below
                // 6e-8 per value), so the integral of the written PSD matches to about 1e-7.
                assert!(
                    rel_diff(got, want) < 1e-6,
                    "case {c} at {v} m/s, {q}: rms.csv {got} vs √∫psd {want}"
                );
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 9 * 5 * 3);
});

/// The compound vibration index of docs/conventions.md#vibration-index, recomputed from rms.csv.
struct Index {
    mean: Vec<[f64; 3]>,
    index: Vec<f64>,
    rank: Vec<usize>,
}

fn index_from_rms(rms: &Csv) -> Index {
    let q = ["heave_m", "roll_rad", "pitch_rad"];
    let mean: Vec<[f64; 3]> = (1..=9)
        .map(|c| {
            let rows = rms.case_rows(c);
            let n = rows.len() as f64;
            q.map(|q| rows.iter().map(|&i| rms.get(i, q)).sum::<f64>() / n)
        })
        .collect();
    let mut index = vec![0.0; 9];
    for k in 0..3 {
        let lo = mean.iter().map(|m| m[k]).fold(f64::INFINITY, f64::min);
        let hi = mean.iter().map(|m| m[k]).fold(f64::NEG_INFINITY, f64::max);
        for c in 0..9 {
            if hi > lo {
                index[c] += (mean[c][k] - lo) / (hi - lo);
            }
        }
    }
    // Competition ranking; indices equal to rounding share the rank.
    let rank = (0..9)
        .map(|c| {
            1 + (0..9)
                .filter(|&d| index[d] < index[c] - 1e-9 * index[c].abs().max(1e-12))
                .count()
        })
        .collect();
    Index { mean, index, rank }
}

clitest!(index_is_recomputed_from_rms, |dir, cmd| {
    run_paper(&dir, &mut cmd, &[]);
    let rms = read(&dir, "rms.csv");
    let want = index_from_rms(&rms);
    let idx = read(&dir, "index.csv");
    assert_eq!(idx.rows.len(), 9);
    for c in 1..=9 {
        let r = idx.case_rows(c)[0];
        let got = idx.get(r, "index");
        assert!(
            (got - want.index[c - 1]).abs() < 1e-9,
            "case {c}: index {got}"
        );
        assert_eq!(
            idx.get(r, "rank") as usize,
            want.rank[c - 1],
            "case {c}: rank"
        );
        for (k, q) in ["heave", "roll", "pitch"].iter().enumerate() {
            // Percent change relative to case 1 (docs/conventions.md#vibration-index).
            let pct = 100.0 * (want.mean[c - 1][k] / want.mean[0][k] - 1.0);
            let got = idx.get(r, &format!("{q}_change_pct"));
            assert!(
                (got - pct).abs() < 1e-9,
                "case {c} {q}_change_pct {got} vs {pct}"
            );
            let norm = idx.get(r, &format!("{q}_norm"));
            assert!(
                (-1e-12..=1.0 + 1e-12).contains(&norm),
                "case {c} {q}_norm {norm}"
            );
        }
    }
    // The index sums three normalised values, so it is within [0, 3], and rank 1 exists.
    assert!(want.index.iter().all(|&x| (0.0..=3.0).contains(&x)));
    assert!(want.rank.contains(&1));
});

clitest!(
    summary_json_records_inputs_version_and_headline,
    |dir, cmd| {
        run_paper(&dir, &mut cmd, &[]);
        let text = dir.read("out/summary.json");
        let v: serde_json::Value = serde_json::from_str(&text).expect("summary.json parses");
        assert_eq!(v["ridespec_version"], env!("CARGO_PKG_VERSION"));
        assert_eq!(v["formulation"], "consistent");
        let inputs = &v["inputs"];
        assert!(inputs.is_object(), "no inputs");
        assert_eq!(inputs["vehicle"]["body_mass_kg"], 1500.0);
        assert_eq!(inputs["vehicle"]["battery"]["mass_kg"], 300.0);
        let speeds: Vec<f64> = inputs["speeds_mps"]
            .as_array()
            .expect("speeds_mps")
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(speeds, (1..=46).map(f64::from).collect::<Vec<_>>());
        let cases = inputs["cases"].as_array().expect("inputs.cases");
        assert_eq!(cases.len(), 9);
        for (c, (e, f)) in cases.iter().zip(PAPER_CASES) {
            assert_eq!((c["e_m"].as_f64(), c["f_m"].as_f64()), (Some(e), Some(f)));
        }
        // The report speeds are those in psd.csv.
        let psd = read(&dir, "psd.csv");
        let in_psd: BTreeSet<u64> = psd.f64s("speed_mps").iter().map(|x| x.to_bits()).collect();
        let listed: BTreeSet<u64> = inputs["report_speeds_mps"]
            .as_array()
            .expect("report_speeds_mps")
            .iter()
            .map(|x| x.as_f64().unwrap().to_bits())
            .collect();
        assert_eq!(in_psd, listed);

        // Headline: per-case index and rank as recomputed from rms.csv, and the static heave.
        let want = index_from_rms(&read(&dir, "rms.csv"));
        let st = read(&dir, "static.csv");
        let head = &v["headline"];
        let hc = head["cases"].as_array().expect("headline.cases");
        assert_eq!(hc.len(), 9);
        for (k, c) in hc.iter().enumerate() {
            assert_eq!(c["case"], k + 1);
            let index = c["index"].as_f64().expect("index");
            assert!(
                (index - want.index[k]).abs() < 1e-9,
                "case {}: index",
                k + 1
            );
            assert_eq!(c["rank"], want.rank[k]);
            // serde_json without `float_roundtrip` may read the last bit differently.
            let heave = c["static"]["heave_m"].as_f64().expect("static heave");
            let want = st.get(st.case_rows(k + 1)[0], "heave_m");
            assert!(
                rel_diff(heave, want) <= 2.0 * f64::EPSILON,
                "{heave} vs {want}"
            );
        }
        let best = head["best_case"].as_u64().expect("best_case") as usize;
        assert_eq!(want.rank[best - 1], 1);
        let worst = head["worst_case"].as_u64().expect("worst_case") as usize;
        assert_eq!(want.rank[worst - 1], *want.rank.iter().max().unwrap());
        // The file list names what is in the directory.
        let mut files: Vec<String> = v["files"]
            .as_array()
            .expect("files")
            .iter()
            .map(|f| f.as_str().unwrap().to_string())
            .collect();
        // Figures are listed one by one (`figures/road.svg`); the directory holds `figures`.
        let top: std::collections::BTreeSet<String> = files
            .iter()
            .map(|f| f.split('/').next().unwrap_or(f).to_string())
            .collect();
        assert!(files.iter().any(|f| f == "figures/rms_vs_speed.svg"));
        files = top.into_iter().collect();
        // Every file but the output set's manifest, which lists them in its turn.
        let listing: Vec<String> = dir
            .listing("out")
            .into_iter()
            .filter(|n| n != ".ridespec-set")
            .collect();
        assert_eq!(files, listing);
    }
);

clitest!(stdout_table_lists_nine_ranked_cases, |dir, cmd| {
    let stdout = run_paper(&dir, &mut cmd, &[]);
    let rows = crate::table_rows(&stdout);
    assert_eq!(rows.len(), 9, "{stdout}");
    let want = index_from_rms(&read(&dir, "rms.csv"));
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(
            r.first().map(String::as_str),
            Some((k + 1).to_string().as_str())
        );
        let (e, f) = PAPER_CASES[k];
        let n = r.len();
        assert!(n >= 5, "{r:?}");
        // … e m, f m, heave mm, roll deg, pitch deg, index, rank, then the battery-comfort
        // index and rank, the changes of heave, roll and pitch against case 1 and the comfort
        // at the headline speed.
        let n = n - 2 - 4;
        assert!(
            (num(&r[n - 7]) - e).abs() < 1e-9 && (num(&r[n - 6]) - f).abs() < 1e-9,
            "{r:?}"
        );
        let heave_mm = num(&r[n - 5]);
        assert!((heave_mm - want.mean[k][0] * 1e3).abs() < 1e-3, "{r:?}");
        assert!((num(&r[n - 2]) - want.index[k]).abs() < 1e-3, "{r:?}");
        // A rank that is not stable under perturbation carries a `~` (ranking.csv).
        assert_eq!(
            r[n - 1].trim_start_matches('~'),
            want.rank[k].to_string(),
            "{r:?}"
        );
    }
    assert!(stdout.contains("9 cases"), "{stdout}");
});

clitest!(comfort_and_stats_files, |dir, cmd| {
    run_paper(&dir, &mut cmd, &[]);
    // comfort.csv: the ISO 2631-1 seat-surface evaluation per case and speed.
    let comfort = read(&dir, "comfort.csv");
    assert_eq!(
        comfort.header,
        [
            "case",
            "speed_mps",
            "seat_acc_wk_m_s2",
            "roll_acc_we_rad_s2",
            "pitch_acc_we_rad_s2",
            "vibration_total_value_m_s2",
            "comfort_category"
        ]
    );
    let cat = comfort.col("comfort_category");
    for (i, r) in comfort.rows.iter().enumerate() {
        let (z, roll, pitch) = (
            comfort.get(i, "seat_acc_wk_m_s2"),
            comfort.get(i, "roll_acc_we_rad_s2"),
            comfort.get(i, "pitch_acc_we_rad_s2"),
        );
        assert!(z > 0.0 && roll > 0.0 && pitch > 0.0, "row {i}");
        // ISO 2631-1 §8.2.3, seat surface: k = 1 (z), 0.63 (roll), 0.4 (pitch).
        let total = (z * z + (0.63 * roll).powi(2) + (0.4 * pitch).powi(2)).sqrt();
        let av = comfort.get(i, "vibration_total_value_m_s2");
        assert!(rel_diff(av, total) < 1e-12, "row {i}: {av} vs {total}");
        let want = match av {
            a if a > 2.0 => "extremely uncomfortable",
            a if a >= 1.25 => "very uncomfortable",
            a if a >= 0.8 => "uncomfortable",
            a if a >= 0.5 => "fairly uncomfortable",
            a if a >= 0.315 => "a little uncomfortable",
            _ => "not uncomfortable",
        };
        assert_eq!(r[cat], want, "row {i}");
    }
    // stats.csv: every quantity at every report speed, rms as in rms.csv.
    let stats = read(&dir, "stats.csv");
    let rms = read(&dir, "rms.csv");
    let nq = rms.header.len() - 4;
    assert_eq!(stats.rows.len(), 9 * 5 * nq);
    let (qc, uc) = (stats.col("quantity"), stats.col("unit"));
    let (lc, pc) = (
        stats.col("lift_off_probability"),
        stats.col("prob_abs_exceeds_9_81_m_s2"),
    );
    for (i, r) in stats.rows.iter().enumerate() {
        let (case, v) = (stats.get(i, "case") as usize, stats.get(i, "speed_mps"));
        let row = rms
            .case_rows(case)
            .into_iter()
            .find(|&k| rms.get(k, "speed_mps") == v)
            .expect("speed in rms.csv");
        let want = rms.get(row, &r[qc]);
        let got = stats.get(i, "rms_unit");
        assert!(
            rel_diff(got, want) < 1e-9,
            "row {i} {}: {got} vs {want}",
            r[qc]
        );
        assert!(stats.get(i, "expected_peak_3600s_unit") >= 3.0 * got);
        let tyre = r[qc].starts_with("tyre_force_");
        assert_eq!(!r[lc].is_empty(), tyre, "row {i} {}", r[qc]);
        assert_eq!(!r[pc].is_empty(), r[uc] == "m/s²", "row {i} {}", r[qc]);
        for j in [lc, pc] {
            if !r[j].is_empty() {
                let p = num(&r[j]);
                assert!((0.0..=1.0).contains(&p), "row {i}: {p}");
            }
        }
    }
});

clitest!(
    /// Road holding, a quantity added to `outputs`, and the summary's new columns.
    /// road_holding.csv (computed for every study) against the same quantities requested in
    /// `outputs` (rms.csv, the catalogue's rows), its margin and lift-off probability against
    /// the static tyre loads of static.csv and the Gaussian tail, the report's table of every
    /// quantity, and the summary's change against case 1 recomputed from rms.csv.
    road_holding_outputs_and_summary_columns,
    |dir, cmd| {
    run_ok(cmd.args(["init", "--out", "s.toml", "-q"]));
    let toml = dir.read("s.toml");
    let toml = toml
        .replace(
            "outputs = []",
            "outputs = [\"tyre_force_fl_n\", \"suspension_travel_rr_m\", \"wheel_acc_fr_m_s2\"]",
        )
        .replace("step_mps = 1.0", "step_mps = 5.0")
        .replace(
            "report_mps = [3.0, 10.0, 18.0, 27.0, 40.0]",
            "report_mps = [6.0, 21.0]",
        )
        .replace("points = 2048", "points = 512");
    dir.write("s.toml", &toml);
    let stdout = run_ok(dir.command().args([
        "study",
        "s.toml",
        "--out",
        "out",
        "--no-figures",
        "--rank-draws",
        "0",
    ]));
    let rms = Csv::read(&dir.join("out/rms.csv"));
    let rh = Csv::read(&dir.join("out/road_holding.csv"));
    let st = Csv::read(&dir.join("out/static.csv"));
    assert_eq!(rh.rows.len(), rms.rows.len());
    for i in 0..rms.rows.len() {
        assert_eq!(rh.get(i, "speed_mps"), rms.get(i, "speed_mps"));
        for (a, b) in [
            ("tyre_force_fl_rms_n", "tyre_force_fl_n"),
            ("suspension_travel_rr_rms_m", "suspension_travel_rr_m"),
        ] {
            let (x, y) = (rh.get(i, a), rms.get(i, b));
            assert!(rel_diff(x, y) < 1e-12, "row {i}: {a} {x} vs {b} {y}");
        }
        let case: usize = rh.rows[i][rh.col("case")].parse().unwrap();
        let srow = st.case_rows(case)[0];
        for t in ["fr", "fl", "rr", "rl"] {
            let load = st.get(srow, &format!("tyre_load_{t}_n"));
            let sigma = rh.get(i, &format!("tyre_force_{t}_rms_n"));
            let margin = rh.get(i, &format!("road_holding_margin_{t}_sigma"));
            assert!(rel_diff(margin, load / sigma) < 1e-12, "{t}: {margin}");
            assert!(
                rel_diff(
                    rh.get(i, &format!("dynamic_load_coefficient_{t}")),
                    sigma / load
                ) < 1e-12
            );
            // Φ(−m) < e^{−m²/2}/(m√(2π)) for m > 0, the Mills-ratio bound.
            let p = rh.get(i, &format!("lift_off_probability_{t}"));
            let bound =
                (-0.5 * margin * margin).exp() / (margin * (2.0 * std::f64::consts::PI).sqrt());
            assert!(
                p >= 0.0 && p <= bound * (1.0 + 1e-12),
                "{t}: {p} vs bound {bound}"
            );
        }
    }
    // Every computed quantity is in the report, the added ones included.
    let html = dir.read("out/report.html");
    for q in &rms.header[4..] {
        assert!(
            html.contains(&format!("<code>{q}</code>")),
            "report.html lacks the quantity `{q}`"
        );
    }
    assert!(html.contains("id=\"table-road-holding\""));
    // The summary: the change of each case's mean heave RMS against case 1, and the comfort
    // category at the middle report speed (the lower of 6 and 21 m/s).
    let header = stdout
        .lines()
        .find(|l| l.starts_with("case "))
        .expect("a table header");
    assert!(
        header.contains("Δheave %") && header.contains("comfort at 6.00 m/s"),
        "{header}"
    );
    let mean = |case: usize| {
        let rows = rms.case_rows(case);
        rows.iter().map(|&r| rms.get(r, "heave_m")).sum::<f64>() / rows.len() as f64
    };
    for line in stdout.lines().filter(|l| {
        l.split_whitespace()
            .next()
            .is_some_and(|w| w.parse::<usize>().is_ok())
    }) {
        let case: usize = line.split_whitespace().next().unwrap().parse().unwrap();
        let want = 100.0 * (mean(case) - mean(1)) / mean(1);
        let shown = format!("{want:+.2}");
        assert!(
            line.contains(&shown),
            "case {case}: `{shown}` not in `{line}`"
        );
        assert!(
            [
                "not uncomfortable",
                "a little uncomfortable",
                "fairly uncomfortable"
            ]
            .iter()
            .any(|c| line.contains(c)),
            "{line}"
        );
    }
    }
);
