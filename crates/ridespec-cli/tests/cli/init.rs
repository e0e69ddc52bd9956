//! `ridespec init`, the round trip through the written study file, and `--formulation`.

use crate::study::STUDY_FILES;
use crate::{rel_diff, run_fails, run_ok, Csv, TestDir, PAPER_CASES};

fn summary(dir: &TestDir, out: &str) -> serde_json::Value {
    serde_json::from_str(&dir.read(&format!("{out}/summary.json"))).expect("summary.json parses")
}

clitest!(
    init_then_study_reproduces_the_embedded_paper_study,
    |dir, cmd| {
        run_ok(cmd.args(["init", "--out", "study.toml"]));
        assert!(dir.join("study.toml").is_file());
        run_ok(
            dir.command()
                .args(["study", "study.toml", "--out", "A", "-q"]),
        );
        run_ok(dir.command().args(["study", "paper", "--out", "B", "-q"]));
        assert_eq!(dir.listing("A"), STUDY_FILES.to_vec());
        assert_eq!(dir.listing("B"), STUDY_FILES.to_vec());
        for name in STUDY_FILES.iter().filter(|n| n.ends_with(".csv")) {
            let (a, b) = (
                std::fs::read(dir.join("A").join(name)).unwrap(),
                std::fs::read(dir.join("B").join(name)).unwrap(),
            );
            assert!(
                a == b,
                "{name} differs between the init file and the embedded study"
            );
        }
        // summary.json differs only in where the study came from and how long it took.
        let (a, b) = (summary(&dir, "A"), summary(&dir, "B"));
        assert_eq!(a["headline"], b["headline"]);
        assert_eq!(a["inputs"], b["inputs"]);
        assert_eq!(a["formulation"], b["formulation"]);
        assert_eq!(a["source"]["kind"], "file");
        assert_eq!(b["source"]["kind"], "embedded");
    }
);

clitest!(init_writes_study_toml_by_default, |dir, cmd| {
    let stdout = run_ok(cmd.arg("init"));
    assert!(stdout.contains("study.toml"), "{stdout}");
    let text = dir.read("study.toml");
    // The nine paper cases (docs/conventions.md#paper-study), each with its battery position.
    assert_eq!(text.matches("[[cases]]").count(), 9);
    for (e, f) in PAPER_CASES {
        assert!(
            text.contains(&format!("e_m = {e:?}\nf_m = {f:?}")),
            "case ({e}, {f})"
        );
    }
    assert!(text.contains("[vehicle]") && text.contains("[road]"));
});

clitest!(init_refuses_to_overwrite_without_force, |dir, cmd| {
    dir.write("study.toml", "# mine\n");
    let stderr = run_fails(cmd.args(["init", "--out", "study.toml"]));
    assert!(stderr.contains("study.toml"), "{stderr}");
    assert!(stderr.contains("--force"), "{stderr}");
    assert_eq!(dir.read("study.toml"), "# mine\n", "the file was touched");
    assert!(dir.listing(".").iter().all(|n| !n.ends_with(".tmp")));

    run_ok(
        dir.command()
            .args(["init", "--out", "study.toml", "--force"]),
    );
    let text = dir.read("study.toml");
    assert_ne!(text, "# mine\n");
    assert_eq!(text.matches("[[cases]]").count(), 9);
    assert_eq!(dir.listing("."), ["study.toml"]);
});

clitest!(
    paper_as_printed_changes_pitch_and_is_recorded,
    |dir, cmd| {
        let stdout = run_ok(cmd.args([
            "study",
            "paper",
            "--out",
            "P",
            "--formulation",
            "paper-as-printed",
        ]));
        assert!(stdout.contains("paper-as-printed"), "{stdout}");
        run_ok(dir.command().args(["study", "paper", "--out", "C", "-q"]));
        assert_eq!(summary(&dir, "P")["formulation"], "paper-as-printed");
        assert_eq!(summary(&dir, "C")["formulation"], "consistent");

        // docs/conventions.md#inconsistencies: the printed Eq. (15) is a car driving backwards,
        // which changes pitch RMS by up to ~20 % at some speeds.
        let (p, c) = (
            Csv::read(&dir.join("P/rms.csv")),
            Csv::read(&dir.join("C/rms.csv")),
        );
        assert_eq!(p.rows.len(), c.rows.len());
        let worst = p
            .f64s("pitch_rad")
            .iter()
            .zip(c.f64s("pitch_rad"))
            .map(|(&a, b)| rel_diff(a, b))
            .fold(0.0, f64::max);
        assert!(worst > 0.05, "pitch RMS changes by at most {worst}");

        // docs/conventions.md#inconsistencies, item 2: only the sign of the battery's pitch load
        // flips, and δ = K⁻¹W is linear in W, so δ_printed(e, f) = δ(e, f) − 2·(δ(e, 0) − δ(0, 0))
        // with δ from the consistent run.
        let (sp, sc) = (
            Csv::read(&dir.join("P/static.csv")),
            Csv::read(&dir.join("C/static.csv")),
        );
        let case_of_e = |e: f64| 1 + PAPER_CASES.iter().position(|&p| p == (e, 0.0)).unwrap();
        let cols = [
            "heave_m",
            "roll_rad",
            "pitch_rad",
            "z1_m",
            "z2_m",
            "z3_m",
            "z4_m",
        ];
        for (k, &(e, _)) in PAPER_CASES.iter().enumerate() {
            let (r, r0, re) = (k, 0, case_of_e(e) - 1);
            for col in cols {
                let want = sc.get(r, col) - 2.0 * (sc.get(re, col) - sc.get(r0, col));
                let got = sp.get(r, col);
                assert!(
                    (got - want).abs() < 1e-12,
                    "case {} {col}: {got} vs {want}",
                    k + 1
                );
            }
        }
    }
);

clitest!(formulation_in_the_file_equals_the_flag, |dir, cmd| {
    run_ok(cmd.args(["init", "--out", "study.toml"]));
    let text = dir.read("study.toml");
    let line = "formulation = \"consistent\"";
    assert_eq!(text.matches(line).count(), 1);
    dir.write(
        "printed.toml",
        &text.replace(line, "formulation = \"paper-as-printed\""),
    );
    run_ok(
        dir.command()
            .args(["study", "printed.toml", "--out", "F", "-q"]),
    );
    run_ok(dir.command().args([
        "study",
        "study.toml",
        "--out",
        "G",
        "-q",
        "--formulation",
        "paper-as-printed",
    ]));
    for name in ["rms.csv", "static.csv", "index.csv"] {
        assert_eq!(
            dir.read(&format!("F/{name}")),
            dir.read(&format!("G/{name}")),
            "{name}"
        );
    }
    assert_eq!(summary(&dir, "F")["formulation"], "paper-as-printed");
});

// The template's commented `[fatigue]` example works once uncommented: the study writes
// fatigue.csv with every force quantity and the four methods it lists.
clitest!(init_fatigue_example_runs_when_uncommented, |dir, cmd| {
    run_ok(cmd.args(["init", "--out", "study.toml"]));
    let text = dir.read("study.toml");
    let start = text
        .find("# [fatigue]")
        .expect("the template has a [fatigue] example");
    let (head, tail) = text.split_at(start);
    let mut out = head.to_string();
    for line in tail.lines() {
        out.push_str(line.strip_prefix("# ").unwrap_or(line));
        out.push('\n');
    }
    dir.write("fatigue.toml", &out);
    run_ok(dir.command().args([
        "study",
        "fatigue.toml",
        "--out",
        "F",
        "--no-figures",
        "--rank-draws",
        "0",
        "-q",
    ]));
    let csv = Csv::read(&dir.join("F/fatigue.csv"));
    let (m, q) = (csv.col("method"), csv.col("quantity"));
    let methods: std::collections::BTreeSet<String> =
        csv.rows.iter().map(|r| r[m].clone()).collect();
    assert_eq!(methods.len(), 4, "{methods:?}");
    let quantities: std::collections::BTreeSet<String> =
        csv.rows.iter().map(|r| r[q].clone()).collect();
    for c in ["fr", "fl", "rr", "rl"] {
        assert!(
            quantities.contains(&format!("tyre_force_{c}_n")),
            "{quantities:?}"
        );
    }
});
