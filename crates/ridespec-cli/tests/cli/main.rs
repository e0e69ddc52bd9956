//! Integration tests of the `ridespec` command-line tool.
//!
//! One test binary, one module per area, in the style of ripgrep's `tests/`: every test gets
//! a fresh temporary directory and a ready [`assert_cmd::Command`] for the `ridespec` binary
//! whose working directory is that temporary directory, through the [`clitest!`] macro:
//!
//! ```ignore
//! clitest!(writes_a_file, |dir, cmd| {
//!     cmd.args(["init", "--out", "s.toml"]).assert().success();
//!     assert!(dir.path().join("s.toml").exists());
//! });
//! ```
//!
//! Every check compares against something independent of the binary's own printed numbers:
//! docs/conventions.md, the paper, a physical law, or a value recomputed here from the written
//! files.

use std::path::{Path, PathBuf};
use std::process::Output;

/// Defines a `#[test]` that receives a fresh [`TestDir`] and a `ridespec` [`assert_cmd::Command`]
/// running inside it. Attributes (doc comments, `#[ignore = "..."]`) go before the name.
macro_rules! clitest {
    ($(#[$attr:meta])* $name:ident, |$dir:ident, $cmd:ident| $body:block) => {
        $(#[$attr])*
        #[test]
        fn $name() {
            let $dir = $crate::TestDir::new(stringify!($name));
            #[allow(unused_mut, unused_variables)]
            let mut $cmd = $dir.command();
            $body
        }
    };
}

mod atomic;
mod bad_input;
mod battery_test;
mod browser;
mod examples;
mod family;
mod family_study;
mod fatigue;
mod figures;
mod flags;
mod hostile;
mod init;
mod map;
mod models;
mod paper_cuts;
mod quick;
mod road;
mod simulate;
mod study;

/// A temporary directory that is removed when the test ends.
pub struct TestDir {
    dir: tempfile::TempDir,
}

impl TestDir {
    /// A new empty directory whose name contains the test's name.
    pub fn new(test_name: &str) -> Self {
        let dir = tempfile::Builder::new()
            .prefix(&format!("ridespec-cli-{test_name}-"))
            .tempdir()
            .expect("create a temporary directory");
        TestDir { dir }
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        self.dir.path()
    }

    /// A path inside the directory.
    pub fn join(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// A fresh `ridespec` command running in this directory.
    pub fn command(&self) -> assert_cmd::Command {
        let mut cmd = assert_cmd::Command::new(bin());
        cmd.current_dir(self.path());
        cmd
    }

    /// Writes `text` to `name` in the directory and returns the path.
    pub fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.join(name);
        std::fs::write(&p, text).expect("write a test file");
        p
    }

    /// Reads `name` (relative to the directory) as text.
    pub fn read(&self, name: &str) -> String {
        std::fs::read_to_string(self.join(name))
            .unwrap_or_else(|e| panic!("cannot read {name}: {e}"))
    }

    /// The sorted names of the entries of the sub-directory `name` (empty when it is missing).
    pub fn listing(&self, name: &str) -> Vec<String> {
        let Ok(rd) = std::fs::read_dir(self.join(name)) else {
            return Vec::new();
        };
        let mut v: Vec<String> = rd
            .map(|e| {
                e.expect("dir entry")
                    .file_name()
                    .to_string_lossy()
                    .into_owned()
            })
            .collect();
        v.sort();
        v
    }
}

/// The `ridespec` binary cargo built for these tests.
pub fn bin() -> &'static Path {
    assert_cmd::cargo::cargo_bin!("ridespec")
}

/// Runs `cmd`, asserts exit status 0 and no panic, and returns stdout.
pub fn run_ok(cmd: &mut assert_cmd::Command) -> String {
    let out = cmd.output().expect("run ridespec");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "ridespec failed with {:?}\nstderr:\n{stderr}",
        out.status
    );
    assert_no_panic(&stderr);
    String::from_utf8(out.stdout).expect("stdout is UTF-8")
}

/// Runs `cmd` expecting the user-error exit status 2; returns stderr.
pub fn run_fails(cmd: &mut assert_cmd::Command) -> String {
    let out: Output = cmd.output().expect("run ridespec");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(
        out.status.code(),
        Some(2),
        "expected exit status 2, got {:?}\nstdout:\n{}\nstderr:\n{stderr}",
        out.status,
        String::from_utf8_lossy(&out.stdout)
    );
    assert_no_panic(&stderr);
    stderr
}

/// A panic, or a backtrace hint, on stderr is always a bug.
pub fn assert_no_panic(stderr: &str) {
    for bad in ["panicked", "RUST_BACKTRACE", "stack backtrace"] {
        assert!(!stderr.contains(bad), "stderr contains `{bad}`:\n{stderr}");
    }
}

/// A CSV file as written by ridespec: a header and rows of plain (unquoted) fields.
pub struct Csv {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Csv {
    /// Parses `text`, checking that every row has as many fields as the header.
    pub fn parse(name: &str, text: &str) -> Csv {
        assert!(text.ends_with('\n'), "{name}: does not end with a newline");
        assert!(
            !text.contains('"'),
            "{name}: quoted fields are not expected"
        );
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .unwrap_or_else(|| panic!("{name}: empty"))
            .split(',')
            .map(str::to_string)
            .collect();
        let rows: Vec<Vec<String>> = lines
            .enumerate()
            .map(|(i, l)| {
                let r: Vec<String> = l.split(',').map(str::to_string).collect();
                assert_eq!(
                    r.len(),
                    header.len(),
                    "{name}: line {} has {} fields, the header {}",
                    i + 2,
                    r.len(),
                    header.len()
                );
                r
            })
            .collect();
        Csv { header, rows }
    }

    /// Reads and parses `path`.
    pub fn read(path: &Path) -> Csv {
        let text = std::fs::read_to_string(path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        Csv::parse(&path.display().to_string(), &text)
    }

    /// The index of column `name`.
    pub fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column `{name}` in {:?}", self.header))
    }

    /// Column `name` as numbers.
    pub fn f64s(&self, name: &str) -> Vec<f64> {
        let j = self.col(name);
        self.rows.iter().map(|r| num(&r[j])).collect()
    }

    /// The number in column `name` of row `row`.
    pub fn get(&self, row: usize, name: &str) -> f64 {
        num(&self.rows[row][self.col(name)])
    }

    /// The rows whose `case` column is `case`.
    pub fn case_rows(&self, case: usize) -> Vec<usize> {
        let j = self.col("case");
        let c = case.to_string();
        (0..self.rows.len())
            .filter(|&i| self.rows[i][j] == c)
            .collect()
    }

    /// Asserts that the header starts with `prefix`.
    pub fn assert_header_starts(&self, file: &str, prefix: &[&str]) {
        let got: Vec<&str> = self.header.iter().map(String::as_str).collect();
        assert!(
            got.len() >= prefix.len() && got[..prefix.len()] == *prefix,
            "{file}: header {got:?} does not start with {prefix:?}"
        );
    }
}

/// Parses a number, failing the test on anything but a finite f64.
pub fn num(s: &str) -> f64 {
    let x: f64 = s
        .parse()
        .unwrap_or_else(|_| panic!("`{s}` is not a number"));
    assert!(x.is_finite(), "`{s}` is not finite");
    x
}

/// `|a − b| / max(|a|, |b|)`, 0 when both are 0.
pub fn rel_diff(a: f64, b: f64) -> f64 {
    let scale = a.abs().max(b.abs());
    if scale == 0.0 {
        0.0
    } else {
        (a - b).abs() / scale
    }
}

/// The battery positions (e, f) of the paper's nine cases, docs/conventions.md#paper-study (paper
/// Table 1).
pub const PAPER_CASES: [(f64, f64); 9] = [
    (0.0, 0.0),
    (0.3, -0.2),
    (0.3, 0.2),
    (-0.3, -0.2),
    (-0.3, 0.2),
    (0.6, 0.0),
    (0.3, 0.0),
    (-0.3, 0.0),
    (-0.6, 0.0),
];

/// Rows of the first plain-text table in `text`: the lines after the first `---` rule, up to
/// the next blank line, split on runs of two or more spaces.
pub fn table_rows(text: &str) -> Vec<Vec<String>> {
    let mut lines = text
        .lines()
        .skip_while(|l| !l.trim_start().starts_with("---"));
    assert!(lines.next().is_some(), "no table in:\n{text}");
    lines
        .take_while(|l| !l.trim().is_empty())
        .map(|l| {
            l.split("  ")
                .map(str::trim)
                .filter(|c| !c.is_empty())
                .map(str::to_string)
                .collect()
        })
        .collect()
}
