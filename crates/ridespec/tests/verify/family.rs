//! The smaller models and the general model (docs/models.md): the quarter-car preset against
//! its closed-form FRF, the half car as the exact reduction of a left–right symmetric full car
//! driven by identical tracks, and the general TOML descriptions in `examples/models/` against
//! the built-in builders, matrix by matrix.

use ridespec::conventions::Corner;
use ridespec::description::GeneralDescription;
use ridespec::frf::{FrequencyGrid, Frf, Spacing};
use ridespec::model::full_car::outputs;
use ridespec::model::{Formulation, FullCar, HalfCar, LinearModel, OutputRow, QuarterCar};
use ridespec::road::{ClassBound, Coherence, IsoClass, RoadSpectrum, TrackPsd};
use ridespec::spectral::ResponseSweep;
use ridespec::{Matrix, C64};
use std::f64::consts::PI;
use std::path::Path;

/// Closed-form quarter-car receptances (body, wheel) per metre of road, written out here.
///
/// `ms z̈s + cs(żs − żu) + ks(zs − zu) = 0`,
/// `mu z̈u + cs(żu − żs) + ks(zu − zs) + ct(żu − u̇) + kt(zu − u) = 0`. With `S = ks + jωcs`,
/// `T = kt + jωct`, `A = S − ω²ms`: `Zs/U = T·S/Δ`, `Zu/U = T·A/Δ`, `Δ = A(S + T − ω²mu) − S²`.
#[allow(clippy::too_many_arguments)]
fn quarter(ms: f64, mu: f64, ks: f64, cs: f64, kt: f64, ct: f64, w: f64) -> (C64, C64) {
    let s = C64::new(ks, w * cs);
    let t = C64::new(kt, w * ct);
    let a = s - w * w * ms;
    let delta = a * (s + t - w * w * mu) - s * s;
    (t * s / delta, t * a / delta)
}

fn example(name: &str) -> GeneralDescription {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../examples/models/{name}"));
    let text = std::fs::read_to_string(&path).unwrap();
    toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The quarter-car preset is a quarter of the paper's sprung mass (Table 2: body 1500 kg,
/// battery 300 kg) on one front corner (spring 25 000 N/m, damper 1800 N·s/m, tyre
/// 180 000 N/m, wheel 45 kg); its FRF, and that of `examples/models/quarter_car.toml` (the same
/// car as a general model), agree with the closed form to 1e-10 relative (a 2×2 complex solve
/// against Cramer's rule).
#[test]
fn quarter_car_preset_and_its_toml_match_the_closed_form() {
    let q = QuarterCar::paper_ev();
    let (ms, mu, ks, cs, kt) = (450.0, 45.0, 25_000.0, 1_800.0, 180_000.0);
    assert_eq!(
        (
            q.sprung_mass_kg,
            q.unsprung_mass_kg,
            q.spring_n_per_m,
            q.damper_n_s_per_m,
            q.tyre_stiffness_n_per_m,
            q.tyre_damping_n_s_per_m
        ),
        (ms, mu, ks, cs, kt, 0.0)
    );
    let general = example("quarter_car.toml").resolve().unwrap();
    let grid = FrequencyGrid::new(0.05, 60.0, 300, Spacing::Log).unwrap();
    for model in [q.linear_model().unwrap(), general.linear_model().unwrap()] {
        assert_eq!((model.n_dofs(), model.n_inputs()), (2, 1));
        let frf = Frf::compute(&model, &grid).unwrap();
        for (k, &f) in grid.freqs_hz().iter().enumerate() {
            let (hb, hw) = quarter(ms, mu, ks, cs, kt, 0.0, 2.0 * PI * f);
            let h = frf.at(k);
            assert!((h[0] - hb).norm() <= 1e-10 * hb.norm(), "body at {f} Hz");
            assert!((h[1] - hw).norm() <= 1e-10 * hw.norm(), "wheel at {f} Hz");
        }
    }
    // The tyre force row: kt(u − zu) = kt(1 − Hu) per metre of road.
    let frf = Frf::compute(&q.linear_model().unwrap(), &grid).unwrap();
    let force = &q.outputs()[3];
    assert_eq!(force.name, "tyre_force_n");
    let fh = frf.output(force).unwrap();
    for (k, &f) in grid.freqs_hz().iter().enumerate() {
        let (_, hw) = quarter(ms, mu, ks, cs, kt, 0.0, 2.0 * PI * f);
        let want = (C64::new(1.0, 0.0) - hw) * kt;
        assert!((fh.at(k)[0] - want).norm() <= 1e-9 * want.norm(), "{f} Hz");
    }
}

/// A full car symmetric left to right (paper geometry c = d, equal left and right springs,
/// dampers, tyres with tyre damping, wheels; the battery on the centre line at e = 0.4 m)
/// against the half car with half its body mass, pitch inertia and battery.
fn symmetric_pair() -> (FullCar, HalfCar) {
    let mut car = FullCar::paper_ev().with_battery_at(0.4, 0.0);
    car.tyre_damping_n_s_per_m = [60.0, 60.0, 40.0, 40.0];
    car.wheel_mass_kg = [44.0, 44.0, 48.0, 48.0];
    let half = HalfCar {
        body_mass_kg: car.body_mass_kg / 2.0,
        pitch_inertia_kg_m2: car.pitch_inertia_kg_m2 / 2.0,
        a_m: car.a_m,
        b_m: car.b_m,
        spring_n_per_m: [car.spring_n_per_m[0], car.spring_n_per_m[2]],
        damper_n_s_per_m: [car.damper_n_s_per_m[0], car.damper_n_s_per_m[2]],
        tyre_stiffness_n_per_m: [car.tyre_stiffness_n_per_m[0], car.tyre_stiffness_n_per_m[2]],
        tyre_damping_n_s_per_m: [60.0, 40.0],
        wheel_mass_kg: [44.0, 48.0],
        battery_mass_kg: car.battery.mass_kg / 2.0,
        battery_e_m: 0.4,
    };
    (car, half)
}

/// docs/models.md#half-car: identical left and right tracks lift the two wheels of an axle
/// together, so the symmetric full car's response to the half car's front input is the sum of
/// its responses to FR and FL (and rear: RR + RL). Heave and pitch then agree with the half
/// car's to 1e-10 relative at every frequency, and roll is zero: the half car is the exact
/// reduction, the wheelbase delay included (the inputs sit at the axles).
#[test]
fn symmetric_full_car_on_identical_tracks_is_the_half_car_frf() {
    let (car, half) = symmetric_pair();
    let full = car.linear_model(Formulation::Consistent).unwrap();
    let hm = half.linear_model().unwrap();
    assert_eq!(hm.inputs[0].x_m, car.a_m);
    assert_eq!(hm.inputs[1].x_m, -car.b_m);
    let grid = FrequencyGrid::new(0.05, 50.0, 250, Spacing::Log).unwrap();
    let ff = Frf::compute(&full, &grid).unwrap();
    let hf = Frf::compute(&hm, &grid).unwrap();
    // Full-car DoFs [z, φ, θ, z1..z4], inputs [FR, FL, RR, RL]; half car [z, θ, zf, zr], [f, r].
    for k in 0..grid.len() {
        let (h, g) = (ff.at(k), hf.at(k));
        let full_h = |dof: usize, axle: usize| h[dof * 4 + 2 * axle] + h[dof * 4 + 2 * axle + 1];
        for axle in 0..2 {
            for (fd, hd) in [(0, 0), (2, 1), (3 + 2 * axle, 2 + axle)] {
                let want = g[hd * 2 + axle];
                let got = full_h(fd, axle);
                assert!(
                    (got - want).norm() <= 1e-10 * want.norm().max(1e-12),
                    "dof {fd} from axle {axle} at {} Hz: {got} vs {want}",
                    grid.freqs_hz()[k]
                );
            }
            let scale = full_h(0, axle).norm();
            assert!(full_h(1, axle).norm() <= 1e-12 * scale.max(1.0), "roll");
        }
    }
}

/// The same reduction in RMS: on a class B road with coherence 1 (identical tracks), the
/// full car's heave, pitch and battery acceleration RMS equal the half car's on the same
/// track PSD, at three speeds, to 1e-9 relative; the full car's roll RMS is zero (to rounding).
#[test]
fn symmetric_full_car_on_identical_tracks_is_the_half_car_rms() {
    let (car, half) = symmetric_pair();
    let full = car.linear_model(Formulation::Consistent).unwrap();
    let hm = half.linear_model().unwrap();
    let road = RoadSpectrum::new(
        TrackPsd::iso8608(IsoClass::B, ClassBound::Mean),
        Coherence::Identical,
        (0.011, 2.83),
    )
    .unwrap();
    let grid = FrequencyGrid::new(0.01, 100.0, 1500, Spacing::Log).unwrap();
    let speeds = [5.0, 17.0, 33.0];
    let mut full_rows = outputs::body_displacements(); // heave, roll, pitch
    full_rows.push(
        outputs::body_point_motion(&outputs::BodyPoint {
            name: "battery".into(),
            x_m: 0.4,
            y_m: 0.0,
        })[2]
            .clone(),
    );
    let half_rows: Vec<OutputRow> = {
        let all = half.outputs();
        ["heave_m", "pitch_rad", "battery_acc_m_s2"]
            .iter()
            .map(|n| all.iter().find(|r| r.name == *n).unwrap().clone())
            .collect()
    };
    let f = ResponseSweep::new(
        &full,
        Formulation::Consistent,
        &road,
        &grid,
        &speeds,
        &full_rows,
        None,
    )
    .unwrap()
    .rms();
    let h = ResponseSweep::new(
        &hm,
        Formulation::Consistent,
        &road,
        &grid,
        &speeds,
        &half_rows,
        None,
    )
    .unwrap()
    .rms();
    for s in 0..speeds.len() {
        for (fi, hi) in [(0, 0), (2, 1), (3, 2)] {
            let (a, b) = (f[s][fi], h[s][hi]);
            assert!((a - b).abs() <= 1e-9 * b, "speed {s} row {fi}: {a} vs {b}");
        }
        // A zero response's RMS is the square root of the quadratic form's rounding residue
        // (ε relative in mean square), hence a bound of order √ε.
        assert!(f[s][1] <= 1e-7 * f[s][2], "roll RMS {}", f[s][1]);
    }
}

fn assert_close(what: &str, a: &Matrix, b: &Matrix) {
    assert_eq!((a.rows(), a.cols()), (b.rows(), b.cols()), "{what}: shape");
    let scale = b.max_abs().max(1.0);
    for i in 0..a.rows() {
        for j in 0..a.cols() {
            let d = (a[(i, j)] - b[(i, j)]).abs();
            assert!(
                d <= 1e-12 * scale,
                "{what}[{i},{j}]: {} vs {}",
                a[(i, j)],
                b[(i, j)]
            );
        }
    }
}

fn assert_same_matrices(general: &LinearModel, builder: &LinearModel) {
    assert_close("M", &general.mass, &builder.mass);
    assert_close("C", &general.damping, &builder.damping);
    assert_close("K", &general.stiffness, &builder.stiffness);
    assert_close("F_k", &general.input_stiffness, &builder.input_stiffness);
    assert_close("F_c", &general.input_damping, &builder.input_damping);
    let scale = builder
        .gravity_load
        .iter()
        .fold(1.0f64, |m, x| m.max(x.abs()));
    for (i, (a, b)) in general
        .gravity_load
        .iter()
        .zip(&builder.gravity_load)
        .enumerate()
    {
        assert!((a - b).abs() <= 1e-12 * scale, "W[{i}]: {a} vs {b}");
    }
    assert_eq!(general.inputs.len(), builder.inputs.len());
    for (a, b) in general.inputs.iter().zip(&builder.inputs) {
        assert_eq!(
            (a.name.as_str(), a.track, a.x_m),
            (b.name.as_str(), b.track, b.x_m)
        );
    }
}

/// `examples/models/full_car.toml` builds the paper car's M, C, K, F_k, F_c and W exactly as
/// `FullCar::linear_model(Consistent)` does (to 1e-12 of each matrix's largest entry): with the
/// battery at the CG, and with the battery payload moved off centre to (e, f) = (0.3, −0.2) m
/// and tyre damping added to every wheel (so that F_c is not zero). Its named outputs are the
/// builder's rows for the seat, the front-left suspension travel and tyre force.
#[test]
fn general_full_car_toml_gives_the_builders_matrices() {
    let mut description = example("full_car.toml");
    let g = description.resolve().unwrap();
    let builder = FullCar::paper_ev();
    assert_same_matrices(
        &g.linear_model().unwrap(),
        &builder.linear_model(Formulation::Consistent).unwrap(),
    );

    let (e, f) = (0.3, -0.2);
    description.bodies[0].payloads[0].x_m = e;
    description.bodies[0].payloads[0].y_m = f;
    for (i, w) in description.wheels.iter_mut().enumerate() {
        w.tyre_damping_n_s_per_m = 30.0 + 10.0 * i as f64;
    }
    let g = description.resolve().unwrap();
    let mut car = builder.with_battery_at(e, f);
    car.tyre_damping_n_s_per_m = [30.0, 40.0, 50.0, 60.0];
    let built = car.linear_model(Formulation::Consistent).unwrap();
    assert_same_matrices(&g.linear_model().unwrap(), &built);

    let rows = g.output_rows().unwrap();
    let find = |name: &str| rows.iter().find(|r| r.name == name).unwrap().clone();
    let same = |a: &OutputRow, b: &OutputRow| {
        assert_eq!((&a.dq, &a.dv, &a.da), (&b.dq, &b.dv, &b.da), "{}", a.name);
        assert_eq!((&a.du, &a.du_dot), (&b.du, &b.du_dot), "{}", a.name);
    };
    same(
        &find("seat_acc_m_s2"),
        &outputs::body_point_motion(&outputs::default_seat())[2],
    );
    same(
        &find("suspension_travel_fl_m"),
        &outputs::suspension_deflection(&car, Corner::FrontLeft),
    );
    same(
        &find("tyre_force_fl_n"),
        &outputs::tyre_force(&car, Corner::FrontLeft),
    );
}

/// `examples/models/half_car.toml` (a body with heave and pitch only) builds the half-car
/// preset's matrices.
#[test]
fn general_half_car_toml_gives_the_half_car_matrices() {
    let g = example("half_car.toml").resolve().unwrap();
    assert_same_matrices(
        &g.linear_model().unwrap(),
        &HalfCar::paper_ev().linear_model().unwrap(),
    );
}

/// The description refuses what it cannot build, with the key of the value and a reason that
/// names the part.
#[test]
fn general_description_errors_name_the_key_and_the_part() {
    let base = toml::to_string(&example("full_car.toml")).unwrap();
    let cases: [(&str, &str, &str, &str); 5] = [
        // A misspelt point in the second spring.
        (
            "to = \"wheel_fl\"",
            "to = \"whel_fl\"",
            "springs[1].to",
            "spring `susp_fl`: unknown point `whel_fl`",
        ),
        (
            "name = \"wheel_rr\"",
            "name = \"wheel_fl\"",
            "point_masses[2].name",
            "already used",
        ),
        (
            "mass_kg = 1500.0",
            "mass_kg = -1.0",
            "bodies[0].mass_kg",
            "",
        ),
        ("track_width_m = 1.6\n", "", "track_width_m", "both tracks"),
        (
            "element = \"fl\"",
            "element = \"front_left\"",
            "outputs[3].element",
            "unknown element `front_left`",
        ),
    ];
    for (from, to, key, reason) in cases {
        assert!(base.contains(from), "{from}");
        let text = base.replacen(from, to, 1);
        let d: GeneralDescription = toml::from_str(&text).unwrap();
        let e = d.resolve().unwrap_err();
        assert_eq!(e.key(), Some(key), "{e}");
        assert!(e.to_string().contains(reason), "{e}");
    }
}

/// A physical balance, independent of the assembly: at the static equilibrium of the general
/// full car with its battery payload off centre, the static tyre loads `−k_t·z_w` carry the
/// whole weight, and their moments about the body CG balance the weights' (Σ F·y = m_b·g·f
/// about x; Σ F·x = m_b·g·e plus the wheels' m_w·g·x about y), to 1e-9 relative.
#[test]
fn general_model_tyre_loads_balance_the_weight_and_the_payload_moment() {
    let mut description = example("full_car.toml");
    let (e, f) = (0.45, 0.25);
    description.bodies[0].payloads[0].x_m = e;
    description.bodies[0].payloads[0].y_m = f;
    let g = description.resolve().unwrap();
    let model = g.linear_model().unwrap();
    let q = ridespec::statics::static_equilibrium(&model).unwrap();
    let gravity = ridespec::conventions::GRAVITY;
    let weight = (1500.0 + 300.0 + 4.0 * 45.0) * gravity;
    let mb_g = 300.0 * gravity;
    let (mut total, mut mx, mut my) = (0.0, 0.0, 0.0);
    for (i, w) in g.wheels.iter().enumerate() {
        let dof = model.dof_index(&format!("wheel_{}", w.name)).unwrap();
        let load = -w.tyre_stiffness_n_per_m * q[dof];
        let y = if w.track == ridespec::conventions::Track::Left {
            0.8
        } else {
            -0.8
        };
        total += load;
        mx += load * y;
        my += load * w.x_m;
        assert!(load > 0.0, "wheel {i}");
    }
    assert!(
        (total - weight).abs() <= 1e-9 * weight,
        "{total} vs {weight}"
    );
    assert!(
        (mx - mb_g * f).abs() <= 1e-9 * weight,
        "{mx} vs {}",
        mb_g * f
    );
    // The wheels' own weights: two at x = 1.4 m, two at x = −1.7 m.
    let my_want = mb_g * e + 45.0 * gravity * (2.0 * 1.4 - 2.0 * 1.7);
    assert!((my - my_want).abs() <= 1e-9 * weight, "{my} vs {my_want}");
}

/// `examples/models/mounted_battery.toml` (the pack a second rigid body on four mounts) with the
/// mounts 10⁴× stiffer tends to the 7-DoF car with the battery rigid at (e, f) and the pack's
/// inertias added to the body's (the stiff-mount limit, docs/models.md): the body's heave, roll and
/// pitch FRF from every road input agree to 1e-4 relative from 0.2 to 15 Hz (the residual is
/// of order (f/f_pack)², f_pack ≈ 2 kHz), and the static equilibrium to 1e-6 relative.
#[test]
fn general_mounted_battery_with_stiff_mounts_tends_to_the_rigid_battery() {
    let mut description = example("mounted_battery.toml");
    for s in description.springs.iter_mut() {
        if s.name.starts_with("mount_") {
            s.stiffness_n_per_m *= 1e4;
        }
    }
    let g = description.resolve().unwrap();
    let gm = g.linear_model().unwrap();
    let mut car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
    car.roll_inertia_kg_m2 += 20.0;
    car.pitch_inertia_kg_m2 += 35.0;
    let fm = car.linear_model(Formulation::Consistent).unwrap();
    let grid = FrequencyGrid::new(0.2, 15.0, 80, Spacing::Log).unwrap();
    let (gf, ff) = (
        Frf::compute(&gm, &grid).unwrap(),
        Frf::compute(&fm, &grid).unwrap(),
    );
    for k in 0..grid.len() {
        let (a, b) = (gf.at(k), ff.at(k));
        for dof in 0..3 {
            for j in 0..4 {
                let (x, y) = (a[dof * 4 + j], b[dof * 4 + j]);
                assert!(
                    (x - y).norm() <= 1e-4 * y.norm() + 1e-12,
                    "dof {dof} input {j} at {} Hz: {x} vs {y}",
                    grid.freqs_hz()[k]
                );
            }
        }
    }
    let qg = ridespec::statics::static_equilibrium(&gm).unwrap();
    let qf = ridespec::statics::static_equilibrium(&fm).unwrap();
    for (i, name) in ["body_heave", "body_roll", "body_pitch"].iter().enumerate() {
        let x = qg[gm.dof_index(name).unwrap()];
        assert!(
            (x - qf[i]).abs() <= 1e-6 * qf[i].abs(),
            "{name}: {x} vs {}",
            qf[i]
        );
    }
}
