//! The quick commands: `modes`, `static`, `frf`, `--help`, and a closed stdout.

use crate::{num, rel_diff, run_ok, table_rows, Csv};
use std::collections::BTreeSet;
use std::io::{BufRead, BufReader};
use std::process::Stdio;

clitest!(
    modes_prints_seven_modes_in_the_expected_bands,
    |dir, cmd| {
        let stdout = run_ok(cmd.arg("modes"));
        let rows = table_rows(&stdout);
        assert_eq!(rows.len(), 7, "{stdout}");
        let mut body_dofs = BTreeSet::new();
        let mut wheel_shapes = BTreeSet::new();
        for (k, r) in rows.iter().enumerate() {
            // mode, freq Hz, omega rad/s, damped Hz, damping ratio, dominant DoF, energy
            // share, shape
            assert_eq!(r[0], (k + 1).to_string());
            let (f, w, fd, zeta) = (num(&r[1]), num(&r[2]), num(&r[3]), num(&r[4]));
            assert!((w - 2.0 * std::f64::consts::PI * f).abs() < 2e-3, "{r:?}");
            assert!((fd - f * (1.0 - zeta * zeta).sqrt()).abs() < 2e-4, "{r:?}");
            assert!(zeta > 0.0 && zeta < 1.0, "{r:?}");
            if k < 3 {
                // Body modes: 1.0–1.9 Hz; the paper's case 1 has them near 6–11 rad/s
                // (docs/conventions.md#modes).
                assert!((1.0..=1.9).contains(&f), "body mode {r:?}");
                assert!((6.0..=11.5).contains(&w), "body mode {r:?}");
                body_dofs.insert(r[5].clone());
            } else {
                // Wheel hop: √((ks + kt)/mw)/2π ≈ 10.7 Hz, a little lower with the body moving;
                // the paper has 65–68 rad/s.
                assert!((10.0..=11.0).contains(&f), "wheel hop {r:?}");
                assert!((65.0..=68.0).contains(&w), "wheel hop {r:?}");
                assert!(r[5].starts_with("wheel_"), "{r:?}");
                // The last column names the shape: each axle of the symmetric car
                // has a hop (wheels in phase) and a tramp (antiphase) mode.
                wheel_shapes.insert(r[7].clone());
            }
        }
        let want: BTreeSet<String> = ["heave", "roll", "pitch"].map(String::from).into();
        assert_eq!(body_dofs, want);
        let want: BTreeSet<String> = ["front hop", "front tramp", "rear hop", "rear tramp"]
            .map(String::from)
            .into();
        assert_eq!(wheel_shapes, want, "{stdout}");
        drop(dir);
    }
);

/// The `s^N  coefficient` lines of the charpoly table.
fn charpoly_lines(stdout: &str) -> Vec<(u32, f64)> {
    stdout
        .lines()
        .filter_map(|l| {
            let mut it = l.split_whitespace();
            let p = it.next()?.strip_prefix("s^")?.parse().ok()?;
            Some((p, num(it.next()?)))
        })
        .collect()
}

clitest!(modes_charpoly_prints_fifteen_powers, |dir, cmd| {
    let stdout = run_ok(cmd.args(["modes", "--battery", "0.3,-0.2", "--charpoly"]));
    let cp = charpoly_lines(&stdout);
    let powers: Vec<u32> = cp.iter().map(|p| p.0).collect();
    assert_eq!(powers, (0..=14).rev().collect::<Vec<_>>(), "{stdout}");
    assert_eq!(cp[0].1, 1.0);
    assert_eq!(table_rows(&stdout).len(), 7);

    // With the battery at the CG the constant term is the paper's Eq. (14) s^0, 1.765e20.
    let stdout = run_ok(dir.command().args(["modes", "--charpoly"]));
    let cp = charpoly_lines(&stdout);
    assert_eq!(cp.len(), 15);
    assert!(rel_diff(cp[14].1, 1.765e20) < 1e-3, "{:?}", cp[14]);
    assert!(rel_diff(cp[1].1, 169.9) < 1e-3, "{:?}", cp[1]);
});

/// `quantity → value` of the `static` table.
fn static_values(stdout: &str) -> Vec<(String, f64)> {
    table_rows(stdout)
        .into_iter()
        .map(|r| (r[0].clone(), num(&r[1])))
        .collect()
}

fn value(v: &[(String, f64)], name: &str) -> f64 {
    v.iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no `{name}` in {v:?}"))
        .1
}

clitest!(
    static_forward_battery_pitches_the_nose_down_more,
    |dir, cmd| {
        let fwd = static_values(&run_ok(cmd.args(["static", "--battery", "0.6,0"])));
        let aft = static_values(&run_ok(dir.command().args([
            "static",
            "--battery",
            "-0.6,0",
        ])));
        assert!(
            value(&fwd, "pitch") > value(&aft, "pitch"),
            "forward {} deg, rearward {} deg",
            value(&fwd, "pitch"),
            value(&aft, "pitch")
        );
        // The check of docs/conventions.md#static-equilibrium, and the tyre loads carry the whole
        // car's weight.
        let cg = static_values(&run_ok(dir.command().arg("static")));
        assert!((value(&cg, "heave") + 208.44).abs() < 5e-3, "{cg:?}");
        assert!((value(&cg, "pitch") - 0.5966).abs() < 1e-4, "{cg:?}");
        for v in [&fwd, &aft, &cg] {
            let loads: f64 = v
                .iter()
                .filter(|(n, _)| n.starts_with("tyre load"))
                .map(|(_, x)| x)
                .sum();
            assert!(
                (loads - 1980.0 * 9.81).abs() < 0.5,
                "Σ tyre loads {loads} N"
            );
        }
    }
);

clitest!(frf_points_writes_a_csv, |dir, cmd| {
    let stdout = run_ok(cmd.args(["frf", "--points", "50", "--out", "f.csv"]));
    assert!(stdout.contains("f.csv"), "{stdout}");
    let csv = Csv::read(&dir.join("f.csv"));
    csv.assert_header_starts(
        "f.csv",
        &["freq_hz", "output", "input", "magnitude", "phase_deg"],
    );
    assert_eq!(csv.rows.len(), 50 * 3 * 4);
    let (o, i) = (csv.col("output"), csv.col("input"));
    let outputs: BTreeSet<&str> = csv.rows.iter().map(|r| r[o].as_str()).collect();
    let inputs: BTreeSet<&str> = csv.rows.iter().map(|r| r[i].as_str()).collect();
    assert_eq!(outputs, ["heave", "pitch", "roll"].into());
    assert_eq!(inputs.len(), 4, "{inputs:?}");
    let freqs: Vec<f64> = csv.f64s("freq_hz");
    let mut distinct: Vec<f64> = freqs.clone();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    assert_eq!(distinct.len(), 50);
    // Log-spaced 0.01–200 Hz.
    for (k, &f) in distinct.iter().enumerate() {
        let want = 0.01 * 20_000f64.powf(k as f64 / 49.0);
        assert!(rel_diff(f, want) < 1e-12, "{f} vs {want}");
    }
    for x in csv.f64s("magnitude").iter().chain(&csv.f64s("phase_deg")) {
        assert!(x.is_finite());
    }
    // Quasi-statically (0.01 Hz) lifting all four wheels by 1 m lifts the body by 1 m: the
    // heave responses to the four inputs sum to 1, all nearly in phase.
    let heave_at_fmin: Vec<usize> = (0..csv.rows.len())
        .filter(|&r| csv.rows[r][o] == "heave" && num(&csv.rows[r][0]) == 0.01)
        .collect();
    assert_eq!(heave_at_fmin.len(), 4);
    let sum: f64 = heave_at_fmin.iter().map(|&r| csv.get(r, "magnitude")).sum();
    assert!((sum - 1.0).abs() < 1e-3, "Σ|H_heave| at 0.01 Hz = {sum}");
    for &r in &heave_at_fmin {
        assert!(csv.get(r, "phase_deg").abs() < 0.1);
    }
});

clitest!(frf_prints_a_table_by_default, |dir, cmd| {
    let stdout = run_ok(cmd.arg("frf"));
    let rows = table_rows(&stdout);
    assert!(rows.len() >= 5, "{stdout}");
    for r in &rows {
        // freq + 3 outputs × 4 inputs
        assert_eq!(r.len(), 13, "{r:?}");
        r.iter().for_each(|c| {
            num(c);
        });
    }
    assert!(
        dir.listing(".").is_empty(),
        "frf without --points wrote files"
    );
});

clitest!(every_help_has_examples, |dir, cmd| {
    let top = run_ok(cmd.arg("--help"));
    assert!(top.contains("Examples"), "{top}");
    for sub in ["study", "init", "modes", "static", "frf"] {
        let help = run_ok(dir.command().args([sub, "--help"]));
        assert!(help.contains("Examples"), "`{sub} --help`:\n{help}");
        assert!(
            help.contains(&format!("ridespec {sub}")),
            "`{sub} --help`:\n{help}"
        );
    }
});

/// Spawns `ridespec args…` with stdout piped, reads `lines` lines (0: none) and closes the
/// pipe, then waits: a closed stdout must end the program quietly, like `ridespec … | head`.
fn closed_pipe(dir: &crate::TestDir, args: &[&str], lines: usize) {
    let mut child = std::process::Command::new(crate::bin())
        .args(args)
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn ridespec");
    let stdout = child.stdout.take().unwrap();
    if lines > 0 {
        let mut r = BufReader::new(stdout);
        for _ in 0..lines {
            let mut s = String::new();
            r.read_line(&mut s).unwrap();
        }
        drop(r);
    } else {
        drop(stdout);
    }
    let out = child.wait_with_output().expect("wait for ridespec");
    let stderr = String::from_utf8_lossy(&out.stderr);
    crate::assert_no_panic(&stderr);
    assert!(
        out.status.success(),
        "{args:?} with a closed stdout: {:?}\n{stderr}",
        out.status
    );
}

clitest!(closed_stdout_ends_quietly, |dir, cmd| {
    closed_pipe(&dir, &["modes"], 0);
    closed_pipe(&dir, &["modes", "--shapes", "--charpoly"], 1);
    // Far more than a pipe buffer (64 KiB), so the write surely meets the closed pipe.
    let freqs: Vec<String> = (1..=3000).map(|k| format!("{}", k as f64 * 0.01)).collect();
    let freqs = freqs.join(",");
    closed_pipe(&dir, &["frf", "--freqs", &freqs], 1);
    closed_pipe(&dir, &["study", "paper", "--out", "out"], 1);
    drop(cmd);
});
