//! Every `Examples:` line of every `--help`, and every line of the README's tour, runs as
//! written and succeeds.
//!
//! The examples are read from the binary's own `--help` (top level, every subcommand, every
//! `road` subcommand, found from the `Commands:` lists), the tour from README.md's first ```sh
//! block after `## A tour`. Each runs in a fresh temporary directory holding a copy of the
//! repository's `examples/` and the few input files the lines name but do not make themselves
//! (a speed ramp, a speed histogram, a drive cycle, a CSV profile), made here first; lines run in
//! the order they are written, so a file one line writes is there for the next.
//!
//! `study` and `map` lines run the whole paper study or map. Their rank-stability Monte Carlo
//! (`--rank-draws`, default on) costs about 4 s of CPU a line in a debug build, against about
//! 0.3 s for everything else: in a debug build they run with `--rank-draws 0` added (the test
//! says so on stderr). The binary is always the one cargo built for this test run.

use crate::TestDir;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The repository root.
fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `ridespec ARGS --help`, as text.
fn help(args: &[&str]) -> String {
    let out = std::process::Command::new(crate::bin())
        .args(args)
        .arg("--help")
        .output()
        .expect("run ridespec --help");
    assert!(out.status.success(), "ridespec {args:?} --help failed");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The subcommand names of a `Commands:` list (without `help`).
fn commands(help: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in help.lines() {
        if line.trim_end() == "Commands:" {
            inside = true;
            continue;
        }
        if inside {
            if !line.starts_with("  ") {
                break;
            }
            if line.starts_with("   ") {
                // A wrapped description, not a command.
                continue;
            }
            let name = line.split_whitespace().next().unwrap_or("");
            if !name.is_empty() && name != "help" {
                out.push(name.to_string());
            }
        }
    }
    out
}

/// The command lines of the `Examples:` section of a help text: lines starting `ridespec`,
/// continued over a trailing `\`, without the description after two or more spaces.
fn examples(help: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut inside = false;
    let mut pending = String::new();
    for line in help.lines() {
        if line.trim_end() == "Examples:" {
            inside = true;
            continue;
        }
        if !inside {
            continue;
        }
        if line.trim().is_empty() {
            break;
        }
        let t = line.trim_start();
        if pending.is_empty() && !t.starts_with("ridespec") {
            continue;
        }
        let t = t.split("  ").next().unwrap_or("").trim_end();
        if let Some(head) = t.strip_suffix('\\') {
            pending.push_str(head);
            continue;
        }
        pending.push_str(t);
        out.push(std::mem::take(&mut pending));
    }
    out
}

/// Splits a command line into words (no quoting is used in the examples).
fn words(line: &str) -> Vec<String> {
    line.split_whitespace().map(str::to_string).collect()
}

/// A directory with the repository's examples and the inputs the lines need.
fn prepared(name: &str) -> TestDir {
    let dir = TestDir::new(name);
    copy_dir(&repo().join("examples"), &dir.join("examples"));
    dir.write("ramp.csv", "time_s,speed_mps\n0,10\n80,30\n");
    dir.write("speeds.csv", "speed_mps,weight\n10,1\n20,3\n30,2\n");
    dir.write("cycle.csv", "time_s,speed_mps\n0,0\n60,20\n120,30\n180,0\n");
    let ok = std::process::Command::new(crate::bin())
        .current_dir(dir.path())
        .args([
            "road",
            "synth",
            "--length-m",
            "500",
            "--dx-m",
            "0.1",
            "--out",
            "profile.csv",
            "-q",
        ])
        .status()
        .unwrap();
    assert!(ok.success());
    dir
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let t = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &t);
        } else {
            std::fs::copy(e.path(), &t).unwrap();
        }
    }
}

/// Runs each line in `dir`, in order; returns the lines run with `--rank-draws 0` added.
fn run_lines(dir: &TestDir, lines: &[String], what: &str) -> Vec<String> {
    let mut cheapened = Vec::new();
    for line in lines {
        let mut w = words(line);
        assert_eq!(w[0], "ridespec", "{what}: `{line}`");
        let heavy = matches!(w.get(1).map(String::as_str), Some("study" | "map"))
            && !w.iter().any(|a| a == "--help" || a == "--rank-draws");
        // The binary under test, never a release binary that may be older than this tree.
        let bin = crate::bin().to_path_buf();
        if heavy && cfg!(debug_assertions) {
            w.extend(["--rank-draws".to_string(), "0".to_string()]);
            cheapened.push(line.clone());
        }
        let t0 = Instant::now();
        let out = std::process::Command::new(&bin)
            .current_dir(dir.path())
            .args(&w[1..])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success() && !stderr.contains("panicked"),
            "{what}: `{line}` failed ({}):\n{stderr}",
            out.status
        );
        eprintln!("{what}: {:.2} s  {line}", t0.elapsed().as_secs_f64());
    }
    cheapened
}

clitest!(every_help_example_runs, |_dir, _cmd| {
    let top = help(&[]);
    let mut lines = examples(&top);
    let mut seen = 1;
    for c in commands(&top) {
        let h = help(&[&c]);
        lines.extend(examples(&h));
        seen += 1;
        for sub in commands(&h) {
            lines.extend(examples(&help(&[&c, &sub])));
            seen += 1;
        }
    }
    // Every command and subcommand has examples (12 help texts: the top level, 8 commands, 3
    // road subcommands, at the time of writing; a new command adds to them).
    assert!(seen >= 12, "{seen} help texts");
    assert!(
        lines.len() >= 30,
        "{} example lines: {lines:?}",
        lines.len()
    );
    assert!(
        lines
            .iter()
            .any(|l| l.contains("road psd") && l.contains("--fit-band")),
        "{lines:?}"
    );
    let dir = prepared("help_examples");
    let cheap = run_lines(&dir, &lines, "--help example");
    if !cheap.is_empty() {
        eprintln!(
            "{} study/map lines ran with --rank-draws 0 (debug build): {cheap:?}",
            cheap.len()
        );
    }
});

/// The README's tour: the ```sh block after `## A tour`, one command per line, comments after
/// `#` removed.
fn tour() -> Vec<String> {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let start = readme.find("## A tour").expect("README has a tour");
    let block = &readme[start..];
    let open = block.find("```sh").expect("the tour has a sh block") + 5;
    let close = open + block[open..].find("```").unwrap();
    block[open..close]
        .lines()
        .map(|l| l.split(" #").next().unwrap_or("").trim().to_string())
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .collect()
}

clitest!(the_readme_tour_runs_as_written, |_dir, _cmd| {
    let lines = tour();
    assert!(lines.len() >= 15, "{lines:?}");
    // Run from a copy of the repository's examples, as from the repository root: every file a
    // line reads is in the repository or written by an earlier line.
    let dir = TestDir::new("readme_tour");
    copy_dir(&repo().join("examples"), &dir.join("examples"));
    let mut rest = Vec::new();
    for l in &lines {
        if l.starts_with("ridespec ") {
            rest.push(l.clone());
        } else if let Some(body) = l.strip_prefix("printf ") {
            // `printf 'TEXT' > FILE`: the one shell line the tour uses to write an input.
            let (text, file) = body.split_once(" > ").expect("printf '…' > file");
            let text = text.trim_matches('\'').replace("\\n", "\n");
            std::fs::write(dir.join(file.trim()), text).unwrap();
        } else {
            panic!("README tour line neither ridespec nor printf: `{l}`");
        }
        let cheap = run_lines(&dir, &std::mem::take(&mut rest), "README tour");
        for s in cheap {
            eprintln!("ran with --rank-draws 0 (debug build): {s}");
        }
    }
});
