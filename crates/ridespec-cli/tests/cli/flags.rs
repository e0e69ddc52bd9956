//! The flags every command shares: each `--help` works, each closed-set flag refuses a value
//! outside its set with a message that lists the set (usage error, status 2, nothing written),
//! and `-q` silences every command that writes files.

use crate::{run_fails, run_ok};

/// Every command and subcommand, as typed after `ridespec`.
const COMMANDS: &[&[&str]] = &[
    &["study"],
    &["init"],
    &["modes"],
    &["static"],
    &["frf"],
    &["road"],
    &["road", "psd"],
    &["road", "synth"],
    &["road", "iri"],
    &["simulate"],
];

clitest!(every_command_has_help, |dir, cmd| {
    run_ok(cmd.arg("--help"));
    for c in COMMANDS {
        let help = run_ok(dir.command().args(*c).arg("--help"));
        assert!(help.contains("Usage: ridespec"), "`{c:?} --help`:\n{help}");
    }
    assert!(dir.listing(".").is_empty(), "{:?}", dir.listing("."));
});

const SIM: &[&str] = &["simulate", "--speed-mps", "10", "--duration-s", "1"];

clitest!(closed_sets_refuse_other_values, |dir, cmd| {
    dir.write("p.csv", "distance_m,elevation_m\n0,0\n0.1,0.001\n0.2,0\n");
    let classes: &[&str] = &["A", "B", "C", "D", "E", "F", "G", "H"];
    let formulations: &[&str] = &["consistent", "paper-as-printed"];
    let formats: &[&str] = &["svg", "png", "both"];
    let channels: &[&str] = &["left-right", "right-left"];
    let synth = ["road", "synth", "--out", "r.erd"];
    // A valid command line ending in the flag under test, and the values it must list.
    let cases: Vec<(Vec<&str>, &[&str])> = vec![
        (
            vec!["study", "paper", "--out", "o", "--formulation"],
            formulations,
        ),
        (vec!["study", "paper", "--out", "o", "--figures"], formats),
        (vec!["modes", "--formulation"], formulations),
        (vec!["static", "--formulation"], formulations),
        (vec!["frf", "--formulation"], formulations),
        ([&synth[..], &["--class"]].concat(), classes),
        (
            [&synth[..], &["--bound"]].concat(),
            &["mean", "lower", "upper"],
        ),
        (
            [&synth[..], &["--coherence"]].concat(),
            &["isotropic", "independent", "identical", "a number"],
        ),
        ([&synth[..], &["--method"]].concat(), &["ifft", "sinusoid"]),
        (
            vec!["road", "psd", "p.csv", "--out", "o", "--channels"],
            channels,
        ),
        (
            vec!["road", "iri", "p.csv", "--out", "i.csv", "--channels"],
            channels,
        ),
        ([SIM, &["--class"]].concat(), classes),
        (
            [SIM, &["--class", "A", "--formulation"]].concat(),
            formulations,
        ),
        ([SIM, &["--class", "A", "--figures"]].concat(), formats),
        ([SIM, &["--road", "p.csv", "--channels"]].concat(), channels),
    ];
    for (mut args, valid) in cases {
        let flag = *args.last().unwrap();
        args.push("nonsense");
        let err = run_fails(dir.command().args(&args));
        let message = err.split("Usage:").next().unwrap_or_default();
        assert!(
            message.contains(flag),
            "{args:?}: `{flag}` not named in:\n{err}"
        );
        assert!(
            message.contains("nonsense"),
            "{args:?}: the value not named in:\n{err}"
        );
        for v in valid {
            assert!(message.contains(v), "{args:?}: `{v}` not listed in:\n{err}");
        }
        assert_eq!(dir.listing("."), ["p.csv"], "{args:?} wrote files");
    }
    let _ = cmd;
});

clitest!(quiet_silences_every_command_that_writes, |dir, cmd| {
    // Each command line writes `file`; with -q it prints nothing at all.
    let runs: &[(&[&str], &str)] = &[
        (&["init", "--out", "s.toml", "--force"], "s.toml"),
        (&["frf", "--points", "8", "--out", "f.csv"], "f.csv"),
        (
            &[
                "road",
                "synth",
                "--class",
                "B",
                "--length-m",
                "600",
                "--dx-m",
                "0.1",
                "--out",
                "r.erd",
            ],
            "r.erd",
        ),
        (
            &["road", "psd", "r.erd", "--out", "psd"],
            "psd/road_psd.csv",
        ),
        (&["road", "iri", "r.erd", "--out", "iri.csv"], "iri.csv"),
        (
            &[
                "simulate",
                "--road",
                "r.erd",
                "--speed-mps",
                "10",
                "--duration-s",
                "1",
                "--no-figures",
                "--out",
                "sim",
            ],
            "sim/time_stats.csv",
        ),
        (
            &["study", "s.toml", "--out", "st", "--no-figures"],
            "st/summary.json",
        ),
        (
            &[
                "map",
                "s.toml",
                "--e-m",
                "0,0.3,2",
                "--f-m",
                "0,0.2,2",
                "--rank-draws",
                "0",
                "--no-figures",
                "--out",
                "mp",
            ],
            "mp/map.csv",
        ),
    ];
    for (args, file) in runs {
        for quiet in ["-q", "--quiet"] {
            let out = run_ok(dir.command().args(*args).arg(quiet));
            assert_eq!(out, "", "{args:?} {quiet} printed:\n{out}");
            assert!(
                dir.join(file).is_file(),
                "{args:?} {quiet} did not write {file}"
            );
        }
        // Without it, the same command says what it wrote.
        let out = run_ok(dir.command().args(*args));
        assert!(!out.is_empty(), "{args:?} printed nothing without -q");
    }
    let _ = cmd;
});
