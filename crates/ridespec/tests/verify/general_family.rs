//! The general TOML descriptions of the full-car family in `examples/models/` against the
//! built-in builder, matrix by matrix: the mounted battery (`full_car_mounted.toml`, the preset
//! `paper-ev-mounted`), the driver seat (`full_car_seat.toml`, `full-car-seat`), extra payloads
//! (`full_car_payloads.toml`), and the mounted battery with the seat (the two files' parts
//! together, `full-car-mounted-battery-seat`).
//!
//! The general model orders its DoFs body by body, then the point masses (`body_heave`, …,
//! `pack_heave`, …, `wheel_fr`, …, `seat`); the builder puts the pack's after the wheels
//! (`heave`, …, `wheel_fr`, …, `pack_heave`, …, `seat`). The comparison maps each DoF by its
//! name (`body_heave` is `heave`), so it checks every entry of M, C, K, F_k, F_c and W, and the
//! rows of the named outputs, against the builder's entry of the same pair of DoFs.

use ridespec::description::{GeneralDescription, PointDescription};
use ridespec::model::full_car::outputs;
use ridespec::model::{Formulation, FullCar, LinearModel, OutputRow, Payload, Seat};
use ridespec::Matrix;
use std::path::Path;

fn example(name: &str) -> GeneralDescription {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../examples/models/{name}"));
    let text = std::fs::read_to_string(&path).unwrap();
    toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// For each builder DoF, the index of the general model's DoF of the same name.
fn permutation(general: &LinearModel, builder: &LinearModel) -> Vec<usize> {
    assert_eq!(general.n_dofs(), builder.n_dofs(), "number of DoFs");
    builder
        .dofs
        .iter()
        .map(|d| {
            let name = match d.name.as_str() {
                "heave" | "roll" | "pitch" => format!("body_{}", d.name),
                other => other.to_string(),
            };
            general
                .dof_index(&name)
                .unwrap_or_else(|| panic!("the general model has no DoF `{name}`"))
        })
        .collect()
}

/// `a` (general, rows and columns `p[i]`) against `b` (builder), to 1e-12 of b's largest entry.
fn assert_close(what: &str, a: &Matrix, b: &Matrix, rows: &[usize], square: bool) {
    let scale = b.max_abs().max(1.0);
    for i in 0..b.rows() {
        for j in 0..b.cols() {
            let x = a[(rows[i], if square { rows[j] } else { j })];
            let y = b[(i, j)];
            assert!(
                (x - y).abs() <= 1e-12 * scale,
                "{what}[{i},{j}]: general {x} vs builder {y}"
            );
        }
    }
}

fn assert_same_model(general: &LinearModel, builder: &LinearModel) -> Vec<usize> {
    let p = permutation(general, builder);
    assert_close("M", &general.mass, &builder.mass, &p, true);
    assert_close("C", &general.damping, &builder.damping, &p, true);
    assert_close("K", &general.stiffness, &builder.stiffness, &p, true);
    assert_close(
        "F_k",
        &general.input_stiffness,
        &builder.input_stiffness,
        &p,
        false,
    );
    assert_close(
        "F_c",
        &general.input_damping,
        &builder.input_damping,
        &p,
        false,
    );
    let scale = builder
        .gravity_load
        .iter()
        .fold(1.0f64, |m, x| m.max(x.abs()));
    for (i, b) in builder.gravity_load.iter().enumerate() {
        let a = general.gravity_load[p[i]];
        assert!((a - b).abs() <= 1e-12 * scale, "W[{i}]: {a} vs {b}");
    }
    let names = |m: &LinearModel| -> Vec<(String, f64)> {
        m.inputs.iter().map(|i| (i.name.clone(), i.x_m)).collect()
    };
    assert_eq!(names(general), names(builder), "road inputs");
    p
}

/// The general model's output `name` reads the same DoFs with the same coefficients as the
/// builder's row.
fn assert_same_row(general: &[OutputRow], name: &str, builder: &OutputRow, p: &[usize]) {
    let g = general
        .iter()
        .find(|r| r.name == name)
        .unwrap_or_else(|| panic!("no general output `{name}`"));
    for (what, a, b) in [
        ("dq", &g.dq, &builder.dq),
        ("dv", &g.dv, &builder.dv),
        ("da", &g.da, &builder.da),
    ] {
        for (i, y) in b.iter().enumerate() {
            let x = a[p[i]];
            assert!(
                (x - y).abs() <= 1e-12 * y.abs().max(1.0),
                "{name}.{what}[{i}]: general {x} vs builder {y}"
            );
        }
    }
    assert_eq!(
        (&g.du, &g.du_dot),
        (&builder.du, &builder.du_dot),
        "{name}: input terms"
    );
}

fn builder_row(car: &FullCar, name: &str) -> OutputRow {
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let q = ridespec::statics::static_equilibrium(&model).unwrap();
    outputs::select(car, &q, &[], &[name]).unwrap().remove(0)
}

/// `full_car_mounted.toml` builds `paper-ev-mounted`'s 10-DoF M, C, K, F and W: the pack a
/// second rigid body, its weight on its own heave, the mounts' `k·v vᵀ` on the (pack, body)
/// blocks; again with the pack and its mounts moved to (e, f) = (0.3, −0.2) m. Its outputs are
/// the builder's pack acceleration and mount force and deflection (tension, extension positive).
#[test]
fn general_mounted_battery_toml_gives_the_builders_matrices() {
    let mut description = example("full_car_mounted.toml");
    let car = FullCar::paper_ev_mounted();
    let g = description.resolve().unwrap();
    let gm = g.linear_model().unwrap();
    let p = assert_same_model(&gm, &car.linear_model(Formulation::Consistent).unwrap());
    let rows = g.output_rows().unwrap();
    for name in [
        "pack_acc_m_s2",
        "mount_force_fl_n",
        "mount_deflection_fl_m",
        "tyre_force_fl_n",
    ] {
        assert_same_row(&rows, name, &builder_row(&car, name), &p);
    }

    // Moved: the pack body's CG and every mount point by (e, f).
    let (e, f) = (0.3, -0.2);
    let pack = description
        .bodies
        .iter_mut()
        .find(|b| b.name == "pack")
        .unwrap();
    pack.x_m = e;
    pack.y_m = f;
    let mut moved_points = 0;
    for s in description
        .springs
        .iter_mut()
        .filter(|s| s.name.starts_with("mount_"))
    {
        for point in [&mut s.from, &mut s.to] {
            if let PointDescription::OnBody { x_m, y_m, .. } = point {
                *x_m += e;
                *y_m += f;
                moved_points += 1;
            }
        }
    }
    assert_eq!(moved_points, 8);
    let moved = description;
    let car = car.with_battery_at(e, f);
    let g = moved.resolve().unwrap();
    let p = assert_same_model(
        &g.linear_model().unwrap(),
        &car.linear_model(Formulation::Consistent).unwrap(),
    );
    let rows = g.output_rows().unwrap();
    assert_same_row(
        &rows,
        "mount_force_fl_n",
        &builder_row(&car, "mount_force_fl_n"),
        &p,
    );
}

/// `full_car_seat.toml` builds the `full-car-seat` model's 8-DoF matrices with the default
/// seat ([`Seat::illustrative`]); its outputs are the builder's seat-mass acceleration and
/// cushion force.
#[test]
fn general_seat_toml_gives_the_builders_matrices() {
    let g = example("full_car_seat.toml").resolve().unwrap();
    let mut car = FullCar::paper_ev();
    car.seat = Some(Seat::illustrative());
    let p = assert_same_model(
        &g.linear_model().unwrap(),
        &car.linear_model(Formulation::Consistent).unwrap(),
    );
    let rows = g.output_rows().unwrap();
    for name in ["seat_mass_acc_m_s2", "seat_cushion_force_n"] {
        assert_same_row(&rows, name, &builder_row(&car, name), &p);
    }
}

/// `full_car_payloads.toml` (the battery at (0.3, −0.2) m, a driver, a passenger and cargo as
/// payloads of the body) builds the full car with those payloads: each payload's `m·t tᵀ` in M
/// and `−m·g·t` in W.
#[test]
fn general_payloads_toml_gives_the_builders_matrices() {
    let g = example("full_car_payloads.toml").resolve().unwrap();
    let mut car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
    for (name, mass_kg, x_m, y_m) in [
        ("driver", 75.0, 0.1, 0.37),
        ("passenger", 75.0, 0.1, -0.37),
        ("cargo", 50.0, -2.0, 0.0),
    ] {
        car.payloads.push(Payload {
            name: name.into(),
            mass_kg,
            x_m,
            y_m,
        });
    }
    let built = car.linear_model(Formulation::Consistent).unwrap();
    let p = assert_same_model(&g.linear_model().unwrap(), &built);
    let rows = g.output_rows().unwrap();
    assert_same_row(
        &rows,
        "battery_acc_m_s2",
        &builder_row(&car, "battery_acc_m_s2"),
        &p,
    );
    // The payloads do change the car: the body block of M is not the 7-DoF preset's.
    let bare = FullCar::paper_ev()
        .with_battery_at(0.3, -0.2)
        .linear_model(Formulation::Consistent)
        .unwrap();
    assert!((built.mass[(0, 0)] - bare.mass[(0, 0)] - 200.0).abs() < 1e-9);
}

/// The mounted battery and the seat together (`full-car-mounted-battery-seat`, 11 DoF): the
/// seat file's seat mass, cushion and outputs added to the mounted file build the builder's
/// matrices.
#[test]
fn general_mounted_battery_with_seat_gives_the_builders_matrices() {
    let mut description = example("full_car_mounted.toml");
    let seat = example("full_car_seat.toml");
    description
        .point_masses
        .extend(seat.point_masses.into_iter().filter(|m| m.name == "seat"));
    description.springs.extend(
        seat.springs
            .into_iter()
            .filter(|s| s.name == "seat_cushion"),
    );
    let g = description.resolve().unwrap();
    let car = FullCar {
        seat: Some(Seat::illustrative()),
        ..FullCar::paper_ev_mounted()
    };
    assert_eq!(car.n_dofs(), 11);
    assert_same_model(
        &g.linear_model().unwrap(),
        &car.linear_model(Formulation::Consistent).unwrap(),
    );
}
