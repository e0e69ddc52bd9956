//! `ridespec road …` and studies on profiles: synthesis, spectra, IRI, bad profile files, and a
//! study whose road is a profile.

use crate::{run_fails, run_ok};

/// A small valid two-track ERD profile: 3 samples header-declared, in mm.
fn erd(samples_declared: usize, rows: &[&str], dx: &str) -> String {
    let mut s = format!(
        "ERDFILEV2.00\n2,{samples_declared},-1,1,5,{dx},-1,\nTITLE   test\nUNITSNAMmm      mm\nSHORTNAMLElev   RElev\nXUNITS  m\nEND\n"
    );
    for r in rows {
        s.push_str(r);
        s.push('\n');
    }
    s
}

/// Asserts stderr names `file` and `:line:` and contains `what`.
fn assert_names(stderr: &str, file: &str, line: usize, what: &str) {
    assert!(
        stderr.contains(&format!("{file}:{line}:")),
        "expected `{file}:{line}:` in:\n{stderr}"
    );
    assert!(
        stderr.to_lowercase().contains(&what.to_lowercase()),
        "expected `{what}` in:\n{stderr}"
    );
}

clitest!(synth_psd_iri_round_trip, |dir, cmd| {
    run_ok(cmd.args([
        "road",
        "synth",
        "--class",
        "C",
        "--length-m",
        "3000",
        "--dx-m",
        "0.1",
        "--seed",
        "7",
        "--out",
        "c.erd",
    ]));
    // Same seed, same file: reproducible.
    run_ok(dir.command().args([
        "road",
        "synth",
        "--class",
        "C",
        "--length-m",
        "3000",
        "--dx-m",
        "0.1",
        "--seed",
        "7",
        "--out",
        "c2.erd",
    ]));
    let (a, b) = (dir.read("c.erd"), dir.read("c2.erd"));
    let strip = |t: &str| {
        t.lines()
            .filter(|l| !l.starts_with("COMMENT"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(strip(&a), strip(&b));
    let out = run_ok(
        dir.command()
            .args(["road", "psd", "c.erd", "--out", "road"]),
    );
    assert!(out.contains("class"), "{out}");
    let fit: serde_json::Value = serde_json::from_str(&dir.read("road/road_fit.json")).unwrap();
    // Class C is what was synthesised (Gd(n0) = 256e-6 m³, bounds ×2/÷2).
    assert_eq!(fit["right"]["class_w2"], "C");
    assert_eq!(fit["left"]["class_w2"], "C");
    let g = fit["right"]["gd_n0_w2_m3"].as_f64().unwrap();
    assert!((g / 256e-6 - 1.0).abs() < 0.3, "{g}");
    let csv = dir.read("road/road_psd.csv");
    assert!(csv.starts_with(
        "n_cpm,n_lo_cpm,n_hi_cpm,bins,dof,gll_m3,grr_m3,glr_re_m3,glr_im_m3,coherence"
    ));
    // The default estimator, its resolution and degrees of freedom are recorded.
    let e = &fit["spectral_estimate"];
    assert_eq!(e["estimator"]["method"], "smoothed-periodogram");
    assert_eq!(e["coverage"]["lowest_resolved_cpm"], 0.011);
    assert!(e["bands"].as_array().unwrap().len() > 50);
    // The figure: both tracks over the class bands with their fits, and the coherence panel
    // against the isotropic model; well-formed, its font embedded, within the stated sizes.
    let fig = dir.join("road/road_psd.svg");
    let (svg, texts) = crate::figures::svg_texts(&fig);
    for w in [
        "(a) spatial PSD of both tracks",
        "(b) coherence of the tracks, estimated from the profile",
        "right track",
        "left track",
        "right fit: Gd(n0) =",
        "left fit: Gd(n0) =",
        "isotropic model",
        "class C",
        "Coherence |γ|",
    ] {
        assert!(
            texts.iter().any(|t| t.contains(w)),
            "road_psd.svg lacks `{w}`: {texts:?}"
        );
    }
    let long = crate::figures::polylines(&svg)
        .into_iter()
        .filter(|p| p.1 > 20)
        .count();
    assert!(long >= 3, "two PSDs and a coherence: {long} long polylines");
    crate::figures::assert_svg_embeds_its_font(&fig);
    crate::figures::assert_png_not_blank(&dir.join("road/road_psd.png"), 1000);
    crate::figures::assert_sizes(&dir.join("road"), "road_psd");
    let out = run_ok(
        dir.command()
            .args(["road", "iri", "c.erd", "--out", "iri.csv"]),
    );
    assert!(out.contains("IRI"), "{out}");
    let iri = dir.read("iri.csv");
    assert!(iri.starts_with("track,start_m,end_m,iri_m_per_km"));
    // 30 segments of 100 m per track plus one whole-track row each.
    assert_eq!(iri.lines().count(), 1 + 2 * 30 + 2);
});

clitest!(csv_profiles_read_and_write, |dir, cmd| {
    run_ok(cmd.args([
        "road",
        "synth",
        "--class",
        "A",
        "--length-m",
        "500",
        "--dx-m",
        "0.25",
        "--out",
        "a.csv",
    ]));
    let text = dir.read("a.csv");
    assert!(text.starts_with("distance_m,left_m,right_m"));
    run_ok(
        dir.command()
            .args(["road", "iri", "a.csv", "--segment-m", "50"]),
    );
});

clitest!(truncated_erd_names_file_and_line, |dir, cmd| {
    dir.write("t.erd", &erd(4, &["1 2", "3 4", "5"], "0.25"));
    let err = run_fails(cmd.args(["road", "iri", "t.erd"]));
    assert_names(&err, "t.erd", 10, "");
});

clitest!(sample_count_mismatch, |dir, cmd| {
    let rows: Vec<String> = (0..10).map(|i| format!("{i} {i}")).collect();
    let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
    dir.write("m.erd", &erd(20, &rows, "0.25"));
    let err = run_fails(cmd.args(["road", "psd", "m.erd"]));
    assert!(err.contains("m.erd:"), "{err}");
    assert!(err.contains("20") && err.contains("10"), "{err}");
});

clitest!(non_numeric_and_nan_values, |dir, cmd| {
    dir.write("n.erd", &erd(3, &["1 2", "x 4", "5 6"], "0.25"));
    let err = run_fails(cmd.args(["road", "iri", "n.erd"]));
    assert_names(&err, "n.erd", 9, "x");
    dir.write(
        "nan.csv",
        "distance_m,left_m,right_m\n0,0,0\n0.25,NaN,0\n0.5,0,0\n",
    );
    let err = run_fails(dir.command().args(["road", "iri", "nan.csv"]));
    assert_names(&err, "nan.csv", 3, "");
});

clitest!(unequal_tracks_in_csv, |dir, cmd| {
    dir.write(
        "u.csv",
        "distance_m,left_m,right_m\n0,0,0\n0.25,0.001\n0.5,0,0\n",
    );
    let err = run_fails(cmd.args(["road", "psd", "u.csv"]));
    assert_names(&err, "u.csv", 3, "");
});

clitest!(non_uniform_distances, |dir, cmd| {
    dir.write(
        "d.csv",
        "distance_m,elevation_m\n0,0\n0.25,0\n0.6,0\n0.75,0\n",
    );
    let err = run_fails(cmd.args(["road", "iri", "d.csv"]));
    assert_names(&err, "d.csv", 4, "");
});

clitest!(zero_or_negative_spacing, |dir, cmd| {
    dir.write("z.erd", &erd(3, &["1 2", "3 4", "5 6"], "0"));
    let err = run_fails(cmd.args(["road", "iri", "z.erd"]));
    assert_names(&err, "z.erd", 2, "spacing");
    dir.write("neg.erd", &erd(3, &["1 2", "3 4", "5 6"], "-0.25"));
    let err = run_fails(dir.command().args(["road", "iri", "neg.erd"]));
    assert_names(&err, "neg.erd", 2, "spacing");
});

clitest!(profile_too_short_for_the_segment, |dir, cmd| {
    run_ok(cmd.args([
        "road",
        "synth",
        "--length-m",
        "50",
        "--dx-m",
        "0.25",
        "--out",
        "s.erd",
    ]));
    let err = run_fails(dir.command().args([
        "road",
        "psd",
        "s.erd",
        "--estimator",
        "welch",
        "--segment-m",
        "102.4",
    ]));
    assert!(err.contains("s.erd") && err.contains("segment"), "{err}");
    // A Welch flag without the Welch estimator is refused.
    let err = run_fails(
        dir.command()
            .args(["road", "psd", "s.erd", "--segment-m", "10"]),
    );
    assert!(
        err.contains("--segment-m") && err.contains("welch"),
        "{err}"
    );
    // And for a study reading the same profile.
    dir.write(
        "st.toml",
        "[road]\nprofile = \"s.erd\"\nestimator = \"welch\"\nsegment_m = 409.6\n[speeds]\nlist_mps = [10.0]\nreport_mps = [10.0]\n",
    );
    let err = run_fails(dir.command().args(["study", "st.toml", "--out", "o"]));
    assert!(
        err.contains("st.toml:4:") && err.contains("road.segment_m"),
        "{err}"
    );
    assert!(!dir.join("o").join("rms.csv").exists());
    // The default estimator runs on the 50 m profile and warns that it resolves the band only
    // from 8 cycles per profile, 0.16 cycles/m, with the share of the variance below.
    let out = dir
        .command()
        .args(["road", "psd", "s.erd", "--out", "short"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning:")
            && err.contains("0.1600 cycles/m")
            && err.contains("% of the band's variance"),
        "{err}"
    );
});

clitest!(study_on_a_profile_records_it, |dir, cmd| {
    run_ok(cmd.args([
        "road",
        "synth",
        "--class",
        "B",
        "--length-m",
        "2000",
        "--dx-m",
        "0.1",
        "--seed",
        "3",
        "--out",
        "b.erd",
    ]));
    dir.write(
        "st.toml",
        "[road]\nprofile = \"b.erd\"\n[speeds]\nlist_mps = [5.0, 20.0]\nreport_mps = [20.0]\n",
    );
    run_ok(dir.command().args(["study", "st.toml", "--out", "o", "-q"]));
    let s: serde_json::Value = serde_json::from_str(&dir.read("o/summary.json")).unwrap();
    let p = &s["inputs"]["road"]["profile"];
    // The estimator, its bands with their degrees of freedom, and the coherence's source.
    let e = &p["spectral_estimate"];
    assert_eq!(e["estimator"]["method"], "smoothed-periodogram");
    assert_eq!(e["estimator"]["bands_per_octave"], 12.0);
    assert!(e["min_dof"].as_f64().unwrap() >= 7.0, "{e}");
    assert_eq!(
        s["inputs"]["road"]["coherence"]["kind"],
        "estimated from the profile"
    );
    assert!(p["path"].as_str().unwrap().ends_with("b.erd"));
    // The SHA-256 of the file, computed here independently of ridespec (sha256sum).
    let sum = std::process::Command::new("sha256sum")
        .arg(dir.join("b.erd"))
        .output()
        .unwrap();
    let sum = String::from_utf8_lossy(&sum.stdout);
    assert_eq!(
        p["sha256"].as_str().unwrap(),
        sum.split_whitespace().next().unwrap()
    );
    assert_eq!(p["samples"], 20000);
    // A two-track profile brings its own coherence: stating one is an error.
    dir.write(
        "st2.toml",
        "[road]\nprofile = \"b.erd\"\ncoherence = \"independent\"\n",
    );
    let err = run_fails(dir.command().args(["study", "st2.toml", "--out", "o2"]));
    assert!(
        err.contains("st2.toml:3:") && err.contains("road.coherence"),
        "{err}"
    );
});

clitest!(single_track_profile_needs_a_stated_coherence, |dir, cmd| {
    let mut csv = String::from("distance_m,elevation_m\n");
    for i in 0..8000 {
        let x = i as f64 * 0.25;
        csv.push_str(&format!(
            "{x},{}\n",
            0.003 * (0.7 * x).sin() + 0.002 * (0.13 * x).cos()
        ));
    }
    dir.write("one.csv", &csv);
    dir.write(
        "st.toml",
        "[road]\nprofile = \"one.csv\"\n[speeds]\nlist_mps = [10.0]\nreport_mps = [10.0]\n",
    );
    let err = run_fails(cmd.args(["study", "st.toml", "--out", "o"]));
    assert!(
        err.contains("single track") && err.contains("coherence"),
        "{err}"
    );
    dir.write(
        "st.toml",
        "[road]\nprofile = \"one.csv\"\ncoherence = \"isotropic\"\n[speeds]\nlist_mps = [10.0]\nreport_mps = [10.0]\n",
    );
    run_ok(dir.command().args(["study", "st.toml", "--out", "o", "-q"]));
});

clitest!(
    /// The prose `road psd` prints (the estimator line, the short-profile warning) reads as
    /// sentences: no run of blanks inside a line (a broken string continuation once put 18
    /// spaces in the middle of both).
    road_psd_prose_has_no_runs_of_blanks,
    |dir, cmd| {
        run_ok(cmd.args([
            "road", "synth", "--class", "B", "--length-m", "500", "--dx-m", "0.1", "--out", "b.erd", "-q",
        ]));
        let out = dir
            .command()
            .args(["road", "psd", "b.erd", "--out", "psd"])
            .output()
            .unwrap();
        assert!(out.status.success());
        let stdout = String::from_utf8(out.stdout).unwrap();
        let stderr = String::from_utf8(out.stderr).unwrap();
        // A 500 m profile does not reach the band's lower edge: the warning is there.
        assert!(stderr.starts_with("warning: "), "{stderr}");
        let prose: Vec<&str> = stdout
            .lines()
            .filter(|l| l.starts_with("Road PSD of"))
            .chain(stderr.lines())
            .collect();
        assert_eq!(prose.len(), 2, "{stdout}\n{stderr}");
        for l in prose {
            assert!(!l.trim_end().contains("  "), "a run of blanks in {l:?}");
        }
    }
);
