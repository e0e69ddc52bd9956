//! CLI paper cuts: `--vehicle` reads a study file's `[vehicle]`, the documented comma forms of
//! the band flags, negative option values, `-q` on the commands that only print, and the
//! simulator's speed and output-size limits.

use crate::{run_fails, run_ok};

/// The modes table of `modes` output: every line after the title.
fn table(out: &str) -> String {
    out.lines().skip(1).collect::<Vec<_>>().join("\n")
}

clitest!(
    /// `init` writes a study; `--vehicle` on it reads its `[vehicle]`: the same modes as a bare
    /// vehicle file with the same parameters, and different ones from the preset once the
    /// study's vehicle is edited.
    vehicle_flag_reads_a_study_file,
    |dir, cmd| {
        run_ok(cmd.args(["init", "--out", "s.toml", "-q"]));
        let study = dir.read("s.toml");
        let from_study = run_ok(dir.command().args(["modes", "--vehicle", "s.toml"]));
        let preset = run_ok(dir.command().args(["modes", "--vehicle", "paper-ev"]));
        // The init file's vehicle is the preset.
        assert_eq!(table(&from_study), table(&preset));
        // A heavier body, in the study file and in a bare vehicle file.
        let heavier = study.replace("body_mass_kg = 1500.0", "body_mass_kg = 2500.0");
        assert_ne!(heavier, study, "the template's body mass line changed");
        dir.write("heavy.toml", &heavier);
        dir.write("bare.toml", "preset = \"paper-ev\"\nbody_mass_kg = 2500.0\n");
        let heavy = run_ok(dir.command().args(["modes", "--vehicle", "heavy.toml"]));
        let bare = run_ok(dir.command().args(["modes", "--vehicle", "bare.toml"]));
        assert_eq!(table(&heavy), table(&bare));
        assert_ne!(table(&heavy), table(&preset));
        // `static` and `frf` take it too.
        run_ok(dir.command().args(["static", "--vehicle", "s.toml", "-q"]));
        run_ok(dir.command().args(["frf", "--vehicle", "s.toml", "-q"]));
        // An error in the study's vehicle is located in the study file.
        let bad = study.replace("a_m = 1.4", "a_m = -1.4");
        dir.write("bad.toml", &bad);
        let err = run_fails(dir.command().args(["modes", "--vehicle", "bad.toml"]));
        let line = bad.lines().position(|l| l.starts_with("a_m = -1.4")).unwrap() + 1;
        assert!(
            err.contains(&format!("bad.toml:{line}:7: `vehicle.a_m`")),
            "{err}"
        );
    }
);

clitest!(
    /// `--band-cpm 0.05,2` and `--fit-band 0.05,2` as the help and the docs write them.
    band_flags_take_the_comma_form,
    |dir, cmd| {
        let synth = [
            "road",
            "synth",
            "--class",
            "B",
            "--length-m",
            "800",
            "--dx-m",
            "0.1",
            "--band-cpm",
            "0.05,2",
            "--out",
            "r.erd",
            "-q",
        ];
        run_ok(cmd.args(synth));
        run_ok(dir.command().args([
            "road",
            "psd",
            "r.erd",
            "--fit-band",
            "0.05,2",
            "--out",
            "psd",
            "-q",
        ]));
        let json = dir.listing("psd");
        let summary = json
            .iter()
            .find(|n| n.ends_with(".json"))
            .unwrap_or_else(|| panic!("no JSON in {json:?}"));
        let v: serde_json::Value =
            serde_json::from_str(&dir.read(&format!("psd/{summary}"))).unwrap();
        let band = &v["fit_band_cpm"];
        assert_eq!(band[0].as_f64(), Some(0.05), "{v}");
        assert_eq!(band[1].as_f64(), Some(2.0), "{v}");
        // The band reached the synthesis: below 0.05 cycles/m the band-limited road has next to
        // none of the power the same seed's road on the default band 0.011–2.83 has there.
        let mut full = synth;
        full[9] = "0.011,2.83";
        full[11] = "full.erd";
        run_ok(dir.command().args(full));
        run_ok(dir.command().args(["road", "psd", "full.erd", "--out", "psd_full", "-q"]));
        let low = |folder: &str| -> f64 {
            let csv = crate::Csv::read(&dir.join(&format!("{folder}/road_psd.csv")));
            let (n_hi, g) = (csv.f64s("n_hi_cpm"), csv.f64s("gll_m3"));
            n_hi.iter().zip(&g).filter(|(n, _)| **n < 0.04).map(|(_, g)| g).sum()
        };
        let (limited, unlimited) = (low("psd"), low("psd_full"));
        assert!(unlimited > 0.0, "no bands below 0.04 cycles/m");
        assert!(limited < 1e-2 * unlimited, "{limited} vs {unlimited}");
        // A malformed pair says what is expected.
        let err = run_fails(dir.command().args(["road", "psd", "r.erd", "--fit-band", "0.05"]));
        assert!(err.contains("--fit-band") && err.contains("LO,HI"), "{err}");
    }
);

clitest!(
    /// Negative numbers reach the option's own check instead of being taken for a flag.
    negative_option_values_get_a_clear_message,
    |dir, cmd| {
        let err = run_fails(cmd.args(["road", "synth", "--seed", "-1", "--out", "r.erd"]));
        assert!(err.contains("--seed") && err.contains("whole number"), "{err}");
        let sim = ["simulate", "--class", "A", "--duration-s", "1", "--out", "sim"];
        let err = run_fails(dir.command().args(sim).args(["--speed-mps", "-5"]));
        assert!(err.contains("--speed-mps") && err.contains("above 0"), "{err}");
        let err = run_fails(
            dir.command()
                .args(sim)
                .args(["--speed-mps", "5", "--seed", "-3"]),
        );
        assert!(err.contains("--seed") && err.contains("whole number"), "{err}");
        let err = run_fails(dir.command().args(["frf", "--points", "-8", "--out", "f.csv"]));
        assert!(err.contains("--points") && err.contains("whole number"), "{err}");
        let err = run_fails(dir.command().args([
            "road",
            "synth",
            "--length-m",
            "-100",
            "--out",
            "r.erd",
        ]));
        assert!(err.contains("length"), "{err}");
        assert!(dir.listing(".").is_empty(), "{:?}", dir.listing("."));
    }
);

clitest!(
    /// `-q` on the commands that only print: nothing on stdout, still checked.
    quiet_on_the_printing_commands,
    |dir, cmd| {
        for c in [&["modes"][..], &["static"], &["frf"], &["modes", "--charpoly"]] {
            let out = run_ok(dir.command().args(c).arg("-q"));
            assert_eq!(out, "", "{c:?} -q printed:\n{out}");
            assert!(!run_ok(dir.command().args(c)).is_empty());
        }
        // An error still reaches stderr.
        run_fails(cmd.args(["modes", "-q", "--vehicle", "nowhere.toml"]));
    }
);

clitest!(
    /// Speeds above 100 m/s, and runs whose output would exceed 10 GB without --force, are
    /// refused before anything is written.
    simulate_refuses_nonsense_runs,
    |dir, cmd| {
        let err = run_fails(cmd.args([
            "simulate",
            "--class",
            "A",
            "--speed-mps",
            "150",
            "--duration-s",
            "1",
            "--out",
            "sim",
        ]));
        assert!(err.contains("150 m/s") && err.contains("100 m/s"), "{err}");
        // A week at 30 m/s, every step written: far more than 10 GB.
        let err = run_fails(dir.command().args([
            "simulate",
            "--class",
            "A",
            "--speed-mps",
            "30",
            "--duration-s",
            "604800",
            "--out",
            "sim",
        ]));
        assert!(err.contains("GB") && err.contains("--force"), "{err}");
        assert!(dir.listing(".").is_empty(), "{:?}", dir.listing("."));
    }
);
