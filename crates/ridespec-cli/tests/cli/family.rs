//! The model family from the command line (docs/conventions.md#family): `model = "..."` and
//! `[[vehicle.payload]]` in a vehicle or study file, the mounted battery's outputs, the map of a
//! mounted pack, and bad values located by file, line, column and key.

use crate::{run_fails, run_ok, table_rows, Csv};

/// A small study of `vehicle` (a `[vehicle]` table and what follows it): two cases, two
/// speeds, a coarse grid.
fn small_study(vehicle: &str) -> String {
    format!(
        "name = \"family\"\n[speeds]\nlist_mps = [10.0, 25.0]\nreport_mps = [10.0]\n\
         [grid]\nf_min_hz = 0.1\nf_max_hz = 60.0\npoints = 200\n\
         [[cases]]\nname = \"centre\"\ne_m = 0.0\nf_m = 0.0\n\
         [[cases]]\nname = \"front right\"\ne_m = 0.3\nf_m = -0.2\n{vehicle}"
    )
}

const MOUNTED: &str = "[vehicle]\npreset = \"paper-ev\"\nmodel = \"full-car-mounted-battery\"\n\
                       [[vehicle.payload]]\nname = \"driver\"\nmass_kg = 75\nx_m = 0.4\ny_m = 0.35\n";

clitest!(
    /// A mounted-battery study writes the pack's and the mounts' quantities, the pack's static
    /// coordinates and figures; the battery-comfort index uses the pack's acceleration.
    mounted_study_writes_pack_and_mount_quantities,
    |dir, cmd| {
        let text = small_study(MOUNTED).replace("name = \"family\"\n", "name = \"family\"\noutputs = [\"all\"]\n");
        let study = dir.write("s.toml", &text);
        run_ok(cmd.args(["study", study.to_str().unwrap(), "--out", "out"]).args([
            "--rank-draws",
            "0",
            "--figures",
            "svg",
        ]));
        let rms = Csv::read(&dir.join("out/rms.csv"));
        for q in [
            "pack_acc_m_s2",
            "pack_corner_acc_rl_m_s2",
            "mount_deflection_fr_m",
            "mount_force_rl_n",
        ] {
            let values = rms.f64s(q);
            assert!(values.iter().all(|v| v.is_finite() && *v > 0.0), "{q}");
        }
        let stat = Csv::read(&dir.join("out/static.csv"));
        stat.assert_header_starts(
            "static.csv",
            &[
                "case", "e_m", "f_m", "heave_m", "roll_rad", "pitch_rad", "z1_m", "z2_m", "z3_m",
                "z4_m", "pack_heave_m", "pack_roll_rad", "pack_pitch_rad", "tyre_load_fr_n",
            ],
        );
        // The pack hangs lower than the body point under it: its mounts are compressed by
        // Mb·g / Σk = 300·9.81 / (4·7.6e5) ≈ 0.97 mm.
        for r in 0..stat.rows.len() {
            let sag = stat.get(r, "heave_m") + stat.get(r, "f_m") * stat.get(r, "roll_rad")
                - stat.get(r, "e_m") * stat.get(r, "pitch_rad")
                - stat.get(r, "pack_heave_m");
            let want = 300.0 * 9.81 / (4.0 * 7.6e5);
            assert!((sag - want).abs() < 1e-3 * want, "case {r}: sag {sag} m");
            // Each mount's static deflection is the pack point minus the body point under it
            // (SPEC §10, from the DoF columns of the same row), its force k·s; the forces
            // (tension positive) balance the pack's weight at its CG: Σ F = −Mb·g and their
            // moments about the pack CG vanish.
            let (mut sum, mut roll, mut pitch) = (0.0, 0.0, 0.0);
            for (name, x, y) in [("fr", 0.7, -0.5), ("fl", 0.7, 0.5), ("rr", -0.7, -0.5), ("rl", -0.7, 0.5)] {
                let g = |c: &str| stat.get(r, c);
                let (e, f) = (g("e_m"), g("f_m"));
                let s = g("pack_heave_m") + y * g("pack_roll_rad") - x * g("pack_pitch_rad")
                    - (g("heave_m") + (f + y) * g("roll_rad") - (e + x) * g("pitch_rad"));
                let d = g(&format!("mount_deflection_{name}_m"));
                let force = g(&format!("mount_force_{name}_n"));
                assert!((d - s).abs() < 1e-6 * s.abs(), "case {r} mount {name}: {d} vs {s}");
                assert!((force - 7.6e5 * d).abs() < 1e-6 * force.abs(), "mount {name}");
                sum += force;
                roll += force * y;
                pitch += force * x;
            }
            let weight = 300.0 * 9.81;
            assert!((sum + weight).abs() < 1e-6 * weight, "case {r}: Σ F = {sum} N");
            assert!(roll.abs() < 1e-6 * weight && pitch.abs() < 1e-6 * weight, "case {r}: {roll}, {pitch}");
        }
        let index = dir.read("out/index.csv");
        assert!(index.contains("pack_acc_m_s2_aggregated"), "{index}");
        // The figures that draw the car draw its payload (a diamond and its label) and the
        // mounted pack's mounts (a triangle each): the battery positions at both cases' packs,
        // the mode shapes (three panels) at case 1's.
        for (figure, panels, packs) in [("battery_positions", 1, 2), ("mode_shapes", 3, 1)] {
            let svg = dir.read(&format!("out/figures/{figure}.svg"));
            assert_eq!(svg.matches("driver 75 kg").count(), panels, "{figure}: payload label");
            assert_eq!(
                svg.matches("<polygon").count(),
                panels * (1 + 4 * packs),
                "{figure}: one diamond per panel and a triangle per mount of each pack drawn"
            );
        }
    }
);

clitest!(
    /// `static` on the mounted preset: the mounts together carry the pack's weight
    /// (tension positive, so their forces sum to −Mb·g), and `modes` names the pack's DoFs.
    static_and_modes_on_the_mounted_preset,
    |dir, cmd| {
        let out = run_ok(cmd.args(["static", "--vehicle", "paper-ev-mounted"]));
        let total: f64 = table_rows(&out)
            .iter()
            .filter(|r| r.first().is_some_and(|c| c.starts_with("mount force")))
            .map(|r| r[1].parse::<f64>().unwrap())
            .sum();
        assert!((total + 300.0 * 9.81).abs() < 0.5, "{total} N\n{out}");
        // Each mount's deflection (mm) times its stiffness (7.6e5 N/m) is its force.
        let rows = table_rows(&out);
        for m in ["fr", "fl", "rr", "rl"] {
            let value = |label: &str| {
                rows.iter()
                    .find(|r| r.first().is_some_and(|c| c == label))
                    .map(|r| r[1].parse::<f64>().unwrap())
                    .unwrap_or_else(|| panic!("no row `{label}`\n{out}"))
            };
            let (d_mm, f_n) = (value(&format!("mount deflection {m}")), value(&format!("mount force {m}")));
            assert!(d_mm < 0.0 && (7.6e5 * d_mm * 1e-3 - f_n).abs() < 1.0, "{m}: {d_mm} mm, {f_n} N");
        }
        let modes = run_ok(
            dir.command()
                .args(["modes", "--vehicle", "paper-ev-mounted"]),
        );
        for dof in ["pack_heave", "pack_roll", "pack_pitch"] {
            assert!(modes.contains(dof), "{dof}\n{modes}");
        }
    }
);

clitest!(
    /// A map of the mounted battery moves the pack with its mounts, a direct solve per
    /// position: the cell at the second case's position (0.3, -0.2) has the mean RMS that
    /// `ridespec study` gives that case, and its baseline-normalised index is its RMS over the
    /// first case's; map.json names the model and the method.
    map_moves_a_mounted_pack_by_direct_solves,
    |dir, cmd| {
        let study = dir.write(
            "s.toml",
            &format!(
                "{}[map]\ne_m = [-0.3, 0.3, 3]\nf_m = [-0.2, 0.2, 3]\n",
                small_study(MOUNTED)
            ),
        );
        let s = study.to_str().unwrap();
        run_ok(cmd.args(["map", s, "--out", "m", "-q"]));
        run_ok(dir.command().args([
            "study",
            s,
            "--out",
            "st",
            "-q",
            "--no-figures",
            "--rank-draws",
            "0",
        ]));
        let map = Csv::read(&dir.join("m/map.csv"));
        assert_eq!(map.rows.len(), 9);
        let rms = Csv::read(&dir.join("st/rms.csv"));
        let mean = |case: &str, q: &str| -> f64 {
            let (c, k) = (rms.col("case"), rms.col(q));
            let v: Vec<f64> = rms
                .rows
                .iter()
                .filter(|r| r[c] == case)
                .map(|r| r[k].parse().unwrap())
                .collect();
            v.iter().sum::<f64>() / v.len() as f64
        };
        let cell = map
            .rows
            .iter()
            .find(|r| {
                (r[map.col("e_m")].parse::<f64>().unwrap() - 0.3).abs() < 1e-12
                    && (r[map.col("f_m")].parse::<f64>().unwrap() + 0.2).abs() < 1e-12
            })
            .expect("the cell at (0.3, -0.2)");
        for q in ["heave_m", "roll_rad", "pitch_rad"] {
            let (got, want) = (cell[map.col(q)].parse::<f64>().unwrap(), mean("2", q));
            assert!((got - want).abs() <= 1e-9 * want, "{q}: map {got} vs study {want}");
        }
        let paper: f64 = ["heave_m", "roll_rad", "pitch_rad"]
            .iter()
            .map(|q| mean("2", q) / mean("1", q))
            .sum::<f64>()
            / 3.0;
        let index = cell[map.col("index_paper")].parse::<f64>().unwrap();
        assert!((index - paper).abs() <= 1e-9, "index {index} vs {paper}");
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("m/map.json")).unwrap())
                .unwrap();
        assert_eq!(json["model"], "full-car-mounted-battery");
        assert!(json["method"].as_str().unwrap().contains("direct solve"));
    }
);

clitest!(
    /// Bad payload and mount values are located: a negative mass, an unknown key, mounts on a
    /// model without them, an unknown model.
    bad_family_values_are_located,
    |dir, cmd| {
        let negative = dir.write(
            "neg.toml",
            "[vehicle]\npreset = \"paper-ev\"\n[[vehicle.payload]]\nname = \"cargo\"\n\
             mass_kg = -5\nx_m = 0\ny_m = 0\n",
        );
        let err = run_fails(cmd.args(["static", "--vehicle", negative.to_str().unwrap()]));
        assert!(err.contains("neg.toml:5:"), "{err}");
        assert!(err.contains("vehicle.payload[0].mass_kg"), "{err}");

        let unknown = dir.write(
            "unknown.toml",
            "[vehicle]\npreset = \"paper-ev\"\n[[vehicle.payload]]\nname = \"cargo\"\n\
             mass_kg = 5\nx_m = 0\ny_m = 0\nz_m = 1\n",
        );
        let err = run_fails(
            dir.command()
                .args(["static", "--vehicle", unknown.to_str().unwrap()]),
        );
        assert!(err.contains("unknown.toml:8:"), "{err}");
        assert!(err.contains("z_m"), "{err}");

        let rigid = dir.write(
            "rigid.toml",
            "[vehicle]\npreset = \"paper-ev\"\n[[vehicle.battery.mounts]]\nname = \"a\"\n\
             x_m = 0\ny_m = 0\nstiffness_n_per_m = 1e6\n",
        );
        let err = run_fails(
            dir.command()
                .args(["static", "--vehicle", rigid.to_str().unwrap()]),
        );
        assert!(err.contains("rigid.toml:"), "{err}");
        assert!(err.contains("vehicle.battery.mounts"), "{err}");
        assert!(err.contains("full-car-mounted-battery"), "{err}");

        let model = dir.write("model.toml", "[vehicle]\nmodel = \"tricycle\"\n");
        let err = run_fails(
            dir.command()
                .args(["static", "--vehicle", model.to_str().unwrap()]),
        );
        assert!(err.contains("model.toml:2:"), "{err}");
        assert!(err.contains("full-car-seat"), "{err}");
    }
);

clitest!(
    /// The map's figures draw the car with what it carries: the payloads' diamonds and labels
    /// beside the body outline (the map runs the 7-DoF car with payloads; a seat or a mounted
    /// pack is refused).
    map_figures_draw_the_payloads,
    |dir, cmd| {
        let vehicle = "[vehicle]\npreset = \"paper-ev\"\n\
                       [[vehicle.payload]]\nname = \"driver\"\nmass_kg = 75\nx_m = 0.4\ny_m = 0.35\n\
                       [[vehicle.payload]]\nname = \"cargo\"\nmass_kg = 40\nx_m = -2.0\ny_m = 0.0\n";
        let study = dir.write(
            "s.toml",
            &format!(
                "{}[map]\ne_m = [-0.3, 0.3, 3]\nf_m = [-0.2, 0.2, 3]\n",
                small_study(vehicle)
            ),
        );
        run_ok(cmd.args(["map", study.to_str().unwrap(), "--out", "m", "-q"]).args([
            "--figures",
            "svg",
        ]));
        for figure in ["map_index_paper", "map_heave"] {
            let svg = dir.read(&format!("m/figures/{figure}.svg"));
            roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{figure}: {e}"));
            assert!(svg.contains("driver 75 kg"), "{figure}: the payload's label");
            assert!(svg.contains("cargo 40 kg"), "{figure}: the payload's label");
            assert!(svg.matches("<polygon").count() >= 2, "{figure}: the payloads' diamonds");
        }
    }
);
