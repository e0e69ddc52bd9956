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
        "--rank-draws",
        "0",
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
    let figures = crate::figures::FIGURES.len() + 1;
    assert_eq!(
        dom.matches("<figure").count(),
        figures,
        "every figure in the DOM"
    );
    assert_eq!(
        dom.matches("<svg").count(),
        figures,
        "every figure an inline SVG in the DOM"
    );
    assert!(
        dom.matches("<table").count() >= 12,
        "ranking, spread, comfort, battery-comfort, road holding, exceedance, modes, outputs, \
         rank stability, vehicle, cases, formulations"
    );
    // The decision quantities in words, as a reader finds them.
    for text in [
        "Seat comfort (ISO 2631-1)",
        "not uncomfortable",
        "min–max normalised across the case set",
        "absolute spread",
        "battery acc. RMS (mean, g)",
        "road-holding margin",
        "lift-off probability",
        "static roll (deg)",
        "front hop",
        "rear tramp",
        "Rank stability",
    ] {
        assert!(dom.contains(text), "the rendered DOM lacks `{text}`");
    }

    // No horizontal overflow at either width: a copy of the report with a script that writes
    // the page's scroll width and the rightmost edge of any element outside a scrolling table
    // into the DOM (a figure counts as its whole <svg>, which clips what is drawn in it).
    // (The report itself has no scripts.)
    let probe = dir.join("out/probe.html");
    let html = std::fs::read_to_string(&report).expect("report.html");
    let script = "<script>window.addEventListener('load', () => { \
        const d = document.documentElement; let worst = ''; let right = 0; \
        for (const e of document.querySelectorAll('main *')) { \
          if (e.closest('.scroll') || (e.closest('svg') && e.tagName !== 'svg')) continue; const r = e.getBoundingClientRect().right; \
          if (r > right) { right = r; worst = e.tagName + '#' + e.id; } } \
        const p = document.createElement('pre'); p.id = 'probe'; \
        p.textContent = 'scroll=' + d.scrollWidth + ' client=' + d.clientWidth + \
          ' right=' + Math.ceil(right) + ' worst=' + worst; document.body.appendChild(p); });\
        </script>";
    std::fs::write(&probe, html.replace("</body>", &format!("{script}</body>"))).unwrap();
    let probe_url = format!("file://{}", probe.display());
    for w in [1280, 800] {
        let profile = TestDir::new(&format!("chromium-profile-probe-{w}"));
        let out = browse(
            &browser,
            profile.path(),
            &[
                format!("--window-size={w},2000"),
                "--virtual-time-budget=5000".to_string(),
                "--dump-dom".to_string(),
            ],
            &probe_url,
        );
        let dom = String::from_utf8_lossy(&out.stdout);
        let line = dom
            .split("id=\"probe\">")
            .nth(1)
            .and_then(|s| s.split('<').next())
            .unwrap_or_else(|| panic!("no probe output at {w} px: {dom:.300}"))
            .to_string();
        let field = |k: &str| -> i64 {
            line.split_whitespace()
                .find_map(|f| f.strip_prefix(&format!("{k}=")))
                .and_then(|v| v.parse().ok())
                .unwrap_or_else(|| panic!("no {k} in `{line}`"))
        };
        assert!(
            field("scroll") <= field("client"),
            "horizontal overflow at {w} px: {line}"
        );
        assert!(
            field("right") <= field("client"),
            "an element sticks out at {w} px: {line}"
        );
    }
});
