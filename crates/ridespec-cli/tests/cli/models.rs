//! The quarter car, the half car and the general model on the command line (docs/models.md):
//! `--vehicle quarter-car|half-car` and vehicle files with `model = "..."`, located errors, and
//! a half-car simulation whose rear road input is the front one delayed by
//! the wheelbase.

use crate::{run_fails, run_ok, Csv};
use std::path::{Path, PathBuf};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../examples/models/{name}"))
}

/// The natural frequencies (Hz) of a `modes` table.
fn freqs(out: &str) -> Vec<f64> {
    out.lines()
        .filter_map(|l| {
            let mut w = l.split_whitespace();
            w.next()?.parse::<usize>().ok()?;
            w.next()?.parse::<f64>().ok()
        })
        .collect()
}

// The general description of the paper car is another assembly of the same equations: its
// modes are the built-in car's; the half car's are the full car's heave and pitch modes
// (symmetric car, battery at the CG), and the quarter car's body and wheel modes are those of
// its closed-form characteristic equation (checked in the library's verify tests).
clitest!(
    modes_of_the_general_full_car_are_the_builders,
    |dir, cmd| {
        let builtin = freqs(&run_ok(cmd.arg("modes")));
        let general = freqs(&run_ok(dir.command().args([
            "modes",
            "--vehicle",
            example("full_car.toml").to_str().unwrap(),
        ])));
        assert_eq!(builtin.len(), 7);
        assert_eq!(builtin, general);
        let half = freqs(&run_ok(dir.command().args([
            "modes",
            "--vehicle",
            "half-car",
        ])));
        assert_eq!(half.len(), 4);
        // Heave and pitch of the full car (modes 1 and 3) are the half car's first two.
        assert_eq!((half[0], half[1]), (builtin[0], builtin[2]));
        let quarter = freqs(&run_ok(dir.command().args([
            "modes",
            "--vehicle",
            "quarter-car",
        ])));
        assert_eq!(quarter.len(), 2);
    }
);

// A vehicle file's `model` key selects the family, its keys override the preset, and a
// `[vehicle]` table in a study-like file works the same way.
clitest!(vehicle_files_select_the_model, |dir, cmd| {
    dir.write(
        "q.toml",
        "model = \"quarter-car\"\nsprung_mass_kg = 300.0\n",
    );
    let out = run_ok(cmd.args(["frf", "--vehicle", "q.toml", "--freqs", "0.001"]));
    assert!(out.contains("quarter-car model"), "{out}");
    // At 0.001 Hz the body follows the road: |H| = 1 to the four significant figures shown.
    assert!(out.contains(" 1.000 "), "{out}");
    dir.write(
        "s.toml",
        "name = \"x\"\n[vehicle]\nmodel = \"half-car\"\nbattery_e_m = 0.5\n",
    );
    let out = run_ok(dir.command().args(["static", "--vehicle", "s.toml"]));
    assert!(
        out.contains("half-car model") && out.contains("pitch"),
        "{out}"
    );
    // The paper's printed equations are the full car's only.
    let err = run_fails(dir.command().args([
        "modes",
        "--vehicle",
        "half-car",
        "--formulation",
        "paper-as-printed",
    ]));
    assert!(err.contains("consistent equations only"), "{err}");
});

// An unknown point is placed at file:line:column of the key that names it.
clitest!(general_model_errors_are_located, |dir, cmd| {
    let text = std::fs::read_to_string(example("full_car.toml"))
        .unwrap()
        .replacen("to = \"wheel_fl\"", "to = \"whel_fl\"", 1);
    let line = text
        .lines()
        .position(|l| l.starts_with("to = \"whel_fl\""))
        .unwrap()
        + 1;
    dir.write("bad.toml", &text);
    let err = run_fails(cmd.args(["modes", "--vehicle", "bad.toml"]));
    assert!(
        err.contains(&format!(
            "bad.toml:{line}:6: `springs[1].to`: spring `susp_fl`: unknown point `whel_fl`"
        )),
        "{err}"
    );
    // A type error is the parser's, located too.
    let text = std::fs::read_to_string(example("half_car.toml"))
        .unwrap()
        .replacen("mass_kg = 750.0", "mass_kg = \"heavy\"", 1);
    dir.write("type.toml", &text);
    let err = run_fails(dir.command().args(["modes", "--vehicle", "type.toml"]));
    let line = text.lines().position(|l| l.contains("heavy")).unwrap() + 1;
    assert!(err.contains(&format!("type.toml:{line}:")), "{err}");
    assert!(err.contains("mass_kg"), "{err}");
});

// The half car's rear wheel runs L = 3.1 m behind the front one in the same track: at 20 m/s on
// a synthesised road sampled every 0.05 m with a step of 2.5 ms (one sample a step), the rear
// input is the front input 62 steps earlier, exactly.
clitest!(half_car_simulation_delays_the_rear_input, |dir, cmd| {
    run_ok(cmd.args([
        "simulate",
        "--vehicle",
        "half-car",
        "--class",
        "B",
        "--speed-mps",
        "20",
        "--duration-s",
        "10",
        "--step-s",
        "0.0025",
        "--no-figures",
        "--out",
        "sim",
    ]));
    let csv = Csv::read(&dir.join("sim/time.csv"));
    let col = |n: &str| csv.header.iter().position(|h| h == n).unwrap();
    let (f, r) = (col("u_f_m"), col("u_r_m"));
    assert!(csv.header.contains(&"tyre_force_r_n".to_string()));
    let v = |i: usize, c: usize| csv.rows[i][c].parse::<f64>().unwrap();
    let mut checked = 0;
    for i in 62..csv.rows.len() {
        let (a, b) = (v(i, r), v(i - 62, f));
        assert!(
            (a - b).abs() <= 1e-9 * b.abs() + 1e-12,
            "row {i}: {a} vs {b}"
        );
        checked += 1;
    }
    assert!(checked > 3000);
    let json = dir.read("sim/simulate.json");
    assert!(json.contains("\"model\": \"half-car\""), "{json}");
});
