//! The hostile-input corpus (`tests/hostile/`, listed with the expected location of each error
//! in `tests/hostile/expected.tsv`): malformed and hostile study files, profiles, test tables,
//! speed profiles and vehicle files. Each must give exit status 2, one error line at the exact
//! `FILE:LINE:COL` (columns counting characters), and leave nothing behind.
//!
//! The expected locations are counted by hand from the files' bytes (the table says where),
//! not taken from the program's output. Special files that cannot be committed (FIFOs) are made
//! here.

use crate::{run_fails, run_ok, TestDir};
use std::path::{Path, PathBuf};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/hostile")
}

/// One row of `expected.tsv`.
struct Case {
    file: String,
    kind: String,
    location: Option<String>,
    words: Vec<String>,
}

fn cases() -> Vec<Case> {
    let table = std::fs::read_to_string(corpus().join("expected.tsv")).expect("expected.tsv");
    table
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let cols: Vec<&str> = l.split('\t').collect();
            assert!(cols.len() >= 3, "bad row {l:?}");
            Case {
                file: cols[0].into(),
                kind: cols[1].into(),
                location: (cols[2] != "-").then(|| cols[2].to_string()),
                words: cols.get(3).map_or(Vec::new(), |w| {
                    w.split('|')
                        .filter(|s| !s.is_empty())
                        .map(String::from)
                        .collect()
                }),
            }
        })
        .collect()
}

/// Runs one case in a fresh directory holding a copy of its file; returns stderr.
fn run_case(c: &Case) -> String {
    let dir = TestDir::new(&format!("hostile-{}", c.file.replace('.', "_")));
    std::fs::copy(corpus().join(&c.file), dir.join(&c.file)).expect("copy the corpus file");
    let mut before = vec![c.file.clone()];
    let mut cmd = dir.command();
    match c.kind.as_str() {
        "study" => cmd.args(["study", &c.file, "--out", "out"]),
        "profile" => {
            dir.write(
                "s.toml",
                &format!(
                    "[road]\nprofile = \"{}\"\ncoherence = \"isotropic\"\n",
                    c.file
                ),
            );
            before.push("s.toml".into());
            cmd.args(["study", "s.toml", "--out", "out"])
        }
        "battery-test" => cmd.args(["study", "paper", "--battery-test", &c.file, "--out", "out"]),
        "speed" => cmd.args([
            "simulate",
            "--class",
            "A",
            "--speed-profile",
            &c.file,
            "--duration-s",
            "5",
            "--out",
            "out",
        ]),
        "vehicle" => cmd.args(["modes", "--vehicle", &c.file]),
        other => panic!("unknown kind {other}"),
    };
    let stderr = run_fails(&mut cmd);
    before.sort();
    assert_eq!(dir.listing("."), before, "{}: files left behind", c.file);
    stderr
}

#[test]
fn every_hostile_file_is_refused_at_its_location() {
    let cases = cases();
    assert!(cases.len() >= 30, "the corpus lost files");
    let mut failures = Vec::new();
    for c in &cases {
        let stderr = run_case(c);
        let mut ok = stderr.trim_end().lines().count() == 1;
        if let Some(loc) = &c.location {
            ok &= stderr.starts_with(&format!("error: {loc}: "));
        } else {
            ok &= stderr.starts_with("error: ");
        }
        for w in &c.words {
            ok &= stderr.contains(w.as_str());
        }
        // serde's names of the library's types are not the user's words.
        ok &= !stderr.contains("struct ") && !stderr.contains("untagged enum");
        if !ok {
            failures.push(format!(
                "{} ({}): expected {:?} and {:?}, got:\n{stderr}",
                c.file, c.kind, c.location, c.words
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_corpus_file_is_in_the_table() {
    let listed: Vec<String> = cases().into_iter().map(|c| c.file).collect();
    for e in std::fs::read_dir(corpus()).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        if name != "expected.tsv" {
            assert!(listed.contains(&name), "{name} has no row in expected.tsv");
        }
    }
}

clitest!(
    /// A FIFO as a profile, a study and a battery-test table is refused at once (opening one
    /// would block until a writer came), pointing at `road.profile` for the profile.
    fifo_inputs_are_refused_without_blocking,
    |dir, cmd| {
        let status = std::process::Command::new("mkfifo")
            .arg(dir.join("pipe.erd"))
            .status()
            .expect("mkfifo");
        assert!(status.success());
        dir.write("s.toml", "[road]\nprofile = \"pipe.erd\"\n");
        let t0 = std::time::Instant::now();
        let err = run_fails(cmd.args(["study", "s.toml", "--out", "out"]));
        assert!(err.contains("s.toml:2:11: `road.profile`"), "{err}");
        assert!(err.contains("not a regular file"), "{err}");
        let err = run_fails(dir.command().args(["study", "pipe.erd", "--out", "out"]));
        assert!(err.contains("pipe.erd: is not a regular file"), "{err}");
        let err = run_fails(dir.command().args([
            "study",
            "paper",
            "--battery-test",
            "pipe.erd",
            "--out",
            "out",
        ]));
        assert!(err.contains("not a regular file"), "{err}");
        let err = run_fails(dir.command().args(["road", "psd", "pipe.erd", "--out", "out"]));
        assert!(err.contains("not a regular file"), "{err}");
        assert!(t0.elapsed().as_secs() < 60, "blocked on the FIFO");
        assert!(!dir.join("out").exists());
    }
);

clitest!(
    /// `/dev/zero` and a directory given straight to the profile commands.
    devices_and_directories_are_refused,
    |dir, cmd| {
        let err = run_fails(cmd.args(["road", "psd", "/dev/zero", "--out", "out"]));
        assert!(err.contains("/dev/zero: is not a regular file"), "{err}");
        std::fs::create_dir(dir.join("d.erd")).unwrap();
        let err = run_fails(dir.command().args(["road", "iri", "d.erd"]));
        assert!(err.contains("d.erd: is a directory"), "{err}");
        let err = run_fails(dir.command().args([
            "simulate",
            "--road",
            "/dev/zero",
            "--speed-mps",
            "10",
            "--duration-s",
            "1",
            "--out",
            "out",
        ]));
        assert!(err.contains("not a regular file"), "{err}");
        assert!(!dir.join("out").exists());
    }
);

clitest!(
    /// The same located message for a study that overflows, with one thread or two.
    physics_errors_do_not_depend_on_the_thread_count,
    |dir, cmd| {
        // Both cases lift the rear wheels off: the error must be the first case's, whichever
        // thread finishes first.
        let text = "allow_outside_footprint = true\n\n[vehicle]\npreset = \"paper-ev\"\n\n\
                    [vehicle.battery]\nmass_kg = 5000.0\n\n\
                    [[cases]]\nname = \"a\"\ne_m = 3.0\nf_m = 0.0\n\n\
                    [[cases]]\nname = \"b\"\ne_m = 4.0\nf_m = 0.0\n";
        dir.write("s.toml", text);
        let mut errs = Vec::new();
        for threads in ["1", "2", "2", "1"] {
            let err = run_fails(
                dir.command()
                    .env("RAYON_NUM_THREADS", threads)
                    .args(["study", "s.toml", "--out", "out"]),
            );
            errs.push(err);
        }
        assert!(errs.iter().all(|e| *e == errs[0]), "{errs:?}");
        assert!(errs[0].starts_with("error: s.toml:"), "{}", errs[0]);
        assert!(errs[0].contains("`cases[0]`"), "{}", errs[0]);
        assert!(errs[0].contains("lifts off"), "{}", errs[0]);
        assert!(!dir.join("out").exists());
        let _ = cmd;
    }
);

clitest!(
    /// Control characters and markup in every user string: the study's name and its case names
    /// (point and index-set names are refused unless plain). The terminal gets no raw control
    /// character, every SVG parses as XML, the report and the files hold none either, and the
    /// markup arrives as text.
    control_characters_and_markup_in_names,
    |dir, cmd| {
        let text = r#"name = "evil\u001b[2J\u0007 <b>&amp;</b>"

[[cases]]
name = "red\u001b[31m alert\u0007"
e_m = 0.0
f_m = 0.0

[[cases]]
name = "<script>alert(1)</script> & \"quotes\" \t tab \u009b csi"
e_m = 0.3
f_m = -0.2

[speeds]
list_mps = [10.0, 20.0]

[grid]
f_min_hz = 0.5
f_max_hz = 30.0
points = 48
spacing = "log"
"#;
        dir.write("s.toml", text);
        let out = run_ok(cmd.args(["study", "s.toml", "--out", "out", "--figures", "svg"]));
        let raw = |s: &str| s.chars().any(|c| c.is_control() && !matches!(c, '\n' | '\r'));
        assert!(!raw(&out), "raw control characters on the terminal:\n{out:?}");
        assert!(out.contains("red\\u{1b}[31m alert\\u{7}"), "{out}");
        let mut svgs = 0;
        for name in dir.listing("out/figures") {
            let svg = dir.read(&format!("out/figures/{name}"));
            roxmltree::Document::parse(&svg)
                .unwrap_or_else(|e| panic!("{name} is not well-formed XML: {e}"));
            assert!(!svg.contains("<script>"), "{name} holds raw markup");
            svgs += 1;
        }
        assert!(svgs >= 8, "{:?}", dir.listing("out/figures"));
        let report = dir.read("out/report.html");
        assert!(!raw(&report.replace('\t', " ")), "raw control characters in report.html");
        assert!(!report.contains("<script>"), "raw markup in report.html");
        assert!(report.contains("&lt;script&gt;"), "the markup is not shown as text");
        for name in dir.listing("out").iter().filter(|n| n.ends_with(".csv") || n.ends_with(".json")) {
            let text = dir.read(&format!("out/{name}"));
            assert!(!raw(&text), "raw control characters in {name}");
        }
        let summary: serde_json::Value =
            serde_json::from_str(&dir.read("out/summary.json")).expect("summary.json parses");
        assert!(summary.to_string().contains("alert"), "{summary}");
        // The map of the same study: its terminal table, figures (the cases drawn on the car),
        // report and files.
        let out = run_ok(dir.command().args([
            "map", "s.toml", "--e-m", "-0.3,0.3,3", "--f-m", "-0.2,0.2,3", "--rank-draws", "0",
            "--figures", "svg", "--out", "mp",
        ]));
        assert!(!raw(&out), "raw control characters on the map's terminal:\n{out:?}");
        assert!(out.contains("evil\\u{1b}[2J"), "{out}");
        let mut svgs = 0;
        for name in dir.listing("mp/figures") {
            let svg = dir.read(&format!("mp/figures/{name}"));
            roxmltree::Document::parse(&svg)
                .unwrap_or_else(|e| panic!("map {name} is not well-formed XML: {e}"));
            assert!(!svg.contains("<script>"), "map {name} holds raw markup");
            svgs += 1;
        }
        assert!(svgs >= 3, "{:?}", dir.listing("mp/figures"));
        let report = dir.read("mp/report.html");
        assert!(!raw(&report.replace('\t', " ")), "raw control characters in the map's report");
        assert!(!report.contains("<script>"), "raw markup in the map's report");
        for name in dir.listing("mp").iter().filter(|n| n.ends_with(".csv") || n.ends_with(".json")) {
            let text = dir.read(&format!("mp/{name}"));
            assert!(!raw(&text), "raw control characters in the map's {name}");
        }
        // The same for an error message that quotes a hostile value.
        dir.write("bad.csv", "distance_m,\u{1b}[31mleft_m,right_m\n0,0,0\n0.1,0,0\n");
        let err = run_fails(dir.command().args(["road", "iri", "bad.csv"]));
        assert!(!raw(&err.replace('\n', "")), "raw control characters in the error: {err:?}");
        assert!(err.contains("bad.csv:1:12:"), "{err}");
    }
);

clitest!(
    /// An input over the stated size limit (1 GiB, config::MAX_INPUT_BYTES) is refused: a
    /// sparse file one byte over it, as a profile given straight and as a study's
    /// `road.profile` (placed at that key), as a study and as a speed profile.
    inputs_over_the_size_limit_are_refused,
    |dir, cmd| {
        let limit: u64 = 1 << 30;
        for name in ["big.erd", "big.toml", "big.csv"] {
            let f = std::fs::File::create(dir.join(name)).unwrap();
            f.set_len(limit + 1).unwrap();
        }
        let over = format!("is {} bytes, more than the {limit} bytes (1 GiB)", limit + 1);
        let err = run_fails(cmd.args(["road", "iri", "big.erd"]));
        assert!(err.starts_with("error: big.erd: ") && err.contains(&over), "{err}");
        dir.write("s.toml", "[road]\nprofile = \"big.erd\"\n");
        let err = run_fails(dir.command().args(["study", "s.toml", "--out", "out"]));
        assert!(err.starts_with("error: s.toml:2:11: `road.profile`: "), "{err}");
        assert!(err.contains(&over), "{err}");
        let err = run_fails(dir.command().args(["study", "big.toml", "--out", "out"]));
        assert!(err.contains("big.toml: ") && err.contains(&over), "{err}");
        let err = run_fails(dir.command().args([
            "simulate",
            "--class",
            "A",
            "--speed-profile",
            "big.csv",
            "--duration-s",
            "1",
            "--out",
            "out",
        ]));
        assert!(err.contains("big.csv: ") && err.contains(&over), "{err}");
        assert!(!dir.join("out").exists());
    }
);
