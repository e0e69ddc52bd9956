//! `ridespec study paper --battery-test FILE`: battery_test.csv against the PSD in psd.csv.

use crate::{num, rel_diff, run_fails, run_ok, Csv};

/// The shipped (illustrative) profile.
fn example_profile() -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/battery_test/example_profile.csv");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `∫_lo^hi g df` of the piecewise-linear interpolant of `g` on `f` (the band inside the grid).
fn band_integral(f: &[f64], g: &[f64], lo: f64, hi: f64) -> f64 {
    let at = |k: usize, x: f64| g[k] + (x - f[k]) / (f[k + 1] - f[k]) * (g[k + 1] - g[k]);
    let mut s = 0.0;
    for k in 0..f.len() - 1 {
        let (a, b) = (f[k].max(lo), f[k + 1].min(hi));
        if b > a {
            s += 0.5 * (b - a) * (at(k, a) + at(k, b));
        }
    }
    s
}

clitest!(
    battery_test_rms_is_the_band_integral_of_the_psd,
    |dir, cmd| {
        dir.write("profile.csv", &example_profile());
        run_ok(cmd.args([
            "study",
            "paper",
            "--out",
            "out",
            "--quiet",
            "--battery-test",
            "profile.csv",
        ]));
        let bt = Csv::read(&dir.join("out").join("battery_test.csv"));
        assert_eq!(
            bt.header,
            [
                "case",
                "speed_mps",
                "f_lo_hz",
                "f_hi_hz",
                "vehicle_g_rms",
                "test_g_rms",
                "ratio"
            ]
        );
        let psd = Csv::read(&dir.join("out").join("psd.csv"));
        let (pc, ps, pf, pg) = (
            psd.col("case"),
            psd.col("speed_mps"),
            psd.col("freq_hz"),
            psd.col("battery_acc_m2_s4_per_hz"),
        );
        // The example table spans 2–200 Hz and the grid 0.01–200 Hz: the base-2 octave bands
        // centred on 3.9, 7.8, …, 125 Hz lie inside both.
        let speeds: std::collections::BTreeSet<String> =
            psd.rows.iter().map(|r| r[ps].clone()).collect();
        assert_eq!(bt.rows.len(), 9 * speeds.len() * 6);
        let g0 = 9.80665;
        let mut worst: f64 = 0.0;
        for (i, row) in bt.rows.iter().enumerate() {
            let (lo, hi) = (bt.get(i, "f_lo_hz"), bt.get(i, "f_hi_hz"));
            assert!(
                lo >= 2.0 && hi <= 200.0 && rel_diff(hi / lo, 2.0) < 1e-12,
                "{lo}–{hi}"
            );
            let (f, g): (Vec<f64>, Vec<f64>) = psd
                .rows
                .iter()
                .filter(|r| r[pc] == row[0] && num(&r[ps]) == num(&row[1]))
                .map(|r| (num(&r[pf]), num(&r[pg])))
                .unzip();
            assert_eq!(f.len(), 2048);
            let want = band_integral(&f, &g, lo, hi).sqrt() / g0;
            let got = bt.get(i, "vehicle_g_rms");
            worst = worst.max(rel_diff(got, want));
            // psd.csv is written to single precision.
            assert!(rel_diff(got, want) < 1e-4, "row {i}: {got} vs {want}");
            let ratio = bt.get(i, "vehicle_g_rms") / bt.get(i, "test_g_rms");
            assert!(rel_diff(bt.get(i, "ratio"), ratio) < 1e-12);
        }
        eprintln!("battery_test.csv vs psd.csv: worst relative difference {worst:.1e}");
        // The 50–88.4 Hz part of the 44.2–88.4 Hz band: the test profile falls as (f/50)^s with
        // s = log(0.1)/log(4) from 0.02 g²/Hz; 44.2–50 Hz is flat at 0.02 g²/Hz.
        let k = bt
            .rows
            .iter()
            .position(|r| num(&r[2]) > 44.0 && num(&r[2]) < 45.0)
            .unwrap();
        let (lo, hi) = (bt.get(k, "f_lo_hz"), bt.get(k, "f_hi_hz"));
        let s = 0.1f64.ln() / 4f64.ln();
        let ms = 0.02 * (50.0 - lo) + 0.02 * 50.0 / (s + 1.0) * ((hi / 50.0).powf(s + 1.0) - 1.0);
        assert!(rel_diff(bt.get(k, "test_g_rms"), ms.sqrt()) < 1e-12);
    }
);

clitest!(battery_test_table_errors_name_file_and_line, |dir, cmd| {
    dir.write("bad.csv", "freq_hz,psd_g2_per_hz\n2,0.002\n10,-0.02\n");
    let err = run_fails(cmd.args([
        "study",
        "paper",
        "--out",
        "out",
        "--battery-test",
        "bad.csv",
    ]));
    // FILE:LINE:COL, the column of the negative value.
    assert!(err.contains("bad.csv:3:4: "), "{err}");
    assert!(!dir.join("out").exists());
});

clitest!(battery_test_needs_the_battery_acceleration, |dir, cmd| {
    run_ok(cmd.args(["init", "--out", "s.toml"]));
    let text = dir.read("s.toml");
    let edited = text.replace(
        "quantities = [\"battery_acc_m_s2\", \"seat_acc_m_s2\"]",
        "quantities = [\"seat_acc_m_s2\"]",
    );
    assert_ne!(edited, text, "the template changed: update this test");
    assert!(
        !edited
            .lines()
            .any(|l| !l.trim_start().starts_with('#') && l.contains("battery_acc_m_s2")),
        "{edited}"
    );
    dir.write("s.toml", &edited);
    dir.write("profile.csv", &example_profile());
    let err = run_fails(dir.command().args([
        "study",
        "s.toml",
        "--out",
        "out",
        "--battery-test",
        "profile.csv",
    ]));
    assert!(err.contains("battery_acc_m_s2"), "{err}");
});
