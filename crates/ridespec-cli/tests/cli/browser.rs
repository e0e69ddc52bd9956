//! `report.html` in a real browser: headless Chromium renders it at two widths, the
//! screenshots are not blank, and the DOM it builds holds every figure and table.
//!
//! Needs `chromium` (or `chromium-browser`, `google-chrome`) on PATH; `.ci/run` installs it.
//! Without one the test fails when `CI` is set and is skipped (with a message) otherwise.

use crate::figures::{assert_png_not_blank, report_ids};
use crate::{run_ok, TestDir};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A hung browser must not hang the suite.
const TIMEOUT: Duration = Duration::from_secs(120);

fn find_browser() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    [
        "chromium",
        "chromium-browser",
        "google-chrome",
        "google-chrome-stable",
    ]
    .iter()
    .flat_map(|name| std::env::split_paths(&path).map(move |d| d.join(name)))
    .find(|p| p.is_file())
}

/// Runs the browser headless on `url` with a fresh profile directory, killing it after
/// [`TIMEOUT`].
fn browse(bin: &Path, profile: &Path, args: &[String], url: &str) -> Output {
    let mut child = Command::new(bin)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .arg(url)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", bin.display()));
    // Drain the pipes on threads so a chatty browser cannot block on a full pipe.
    let mut so = child.stdout.take().expect("stdout");
    let mut se = child.stderr.take().expect("stderr");
    let t_out = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = std::io::Read::read_to_end(&mut so, &mut v);
        v
    });
    let t_err = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = std::io::Read::read_to_end(&mut se, &mut v);
        v
    });
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait for the browser") {
            break s;
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "{} did not finish within {TIMEOUT:?}: {args:?}",
                bin.display()
            );
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    Output {
        status,
        stdout: t_out.join().unwrap_or_default(),
        stderr: t_err.join().unwrap_or_default(),
    }
}

clitest!(report_renders_in_a_real_browser, |dir, cmd| {
    let Some(browser) = find_browser() else {
        if std::env::var_os("CI").is_some() {
            panic!("no chromium on PATH, and CI is set: .ci/run installs it");
        }
        eprintln!("SKIPPED report_renders_in_a_real_browser: no chromium/chromium-browser/google-chrome on PATH");
        return;
    };
    run_ok(cmd.args([
        "study",
        "paper",
        "--out",
        "out",
        "-q",
        "--compare-formulations",
    ]));
    let report = std::fs::canonicalize(dir.join("out/report.html")).expect("report.html");
    let url = format!("file://{}", report.display());

    for (w, h) in [(1280, 2000), (800, 2000)] {
        let shot = dir.join(&format!("shot-{w}.png"));
        let profile = TestDir::new(&format!("chromium-profile-{w}"));
        let out = browse(
            &browser,
            profile.path(),
            &[
                format!("--screenshot={}", shot.display()),
                format!("--window-size={w},{h}"),
            ],
            &url,
        );
        assert!(
            shot.is_file(),
            "no screenshot at width {w}; status {:?}, stderr:\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
        assert_png_not_blank(&shot, w);
        if let Some(keep) = std::env::var_os("RIDESPEC_KEEP_SCREENSHOTS") {
            let _ = std::fs::copy(&shot, Path::new(&keep).join(format!("report-{w}.png")));
        }
    }

    let profile = TestDir::new("chromium-profile-dom");
    let out = browse(&browser, profile.path(), &["--dump-dom".to_string()], &url);
    let dom = String::from_utf8_lossy(&out.stdout);
    assert!(
        dom.contains("</html>"),
        "--dump-dom gave no document; status {:?}, stderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    for id in report_ids(true) {
        assert!(
            dom.contains(&format!("id=\"{id}\"")),
            "the rendered DOM lacks #{id}"
        );
    }
    assert_eq!(dom.matches("<figure").count(), 10, "ten figures in the DOM");
    assert_eq!(
        dom.matches("<svg").count(),
        10,
        "ten inline SVGs in the DOM"
    );
    assert!(
        dom.matches("<table").count() >= 4,
        "ranking, vehicle, cases, formulations"
    );
});
