//! The full-car family (docs/conventions.md#payloads, #mounted-battery, #seat): payload point
//! masses, the battery on elastic mounts (10 DoF) and the driver seat (8 DoF), checked against a
//! physical balance, a closed form, the stiff-mount limit and the exact time-domain simulator.

use crate::multisine;
use ridespec::conventions::{Corner, GRAVITY};
use ridespec::frf::{FrequencyGrid, Frf, GridSpec, Spacing};
use ridespec::model::full_car::outputs;
use ridespec::model::{Formulation, FullCar, OutputRow, Payload, Seat};
use ridespec::statics::static_equilibrium;
use ridespec::study::{Case, PsdSpeeds, Study};
use ridespec::C64;

fn payload(name: &str, m: f64, x: f64, y: f64) -> Payload {
    Payload {
        name: name.into(),
        mass_kg: m,
        x_m: x,
        y_m: y,
    }
}

fn passengers() -> Vec<Payload> {
    vec![
        payload("driver", 75.0, 0.4, 0.35),
        payload("passenger", 68.0, 0.4, -0.35),
        payload("cargo", 120.0, -1.3, 0.1),
    ]
}

/// A weight acting at a point of the car: (mass, x, y).
type Weight = (f64, f64, f64);

/// The static force and moment balance, written from the parameters alone: the tyre forces
/// `kt_i·(−z_i)` carry every mass of the car, and the springs every sprung mass, with moments
/// about the x and y axes through the body CG balancing those of the weights at their points
/// (small angles: the points where they are in the unloaded configuration). Relative 1e-9:
/// rounding of a 7–11 DoF solve.
fn check_balance(car: &FullCar, sprung: &[Weight]) {
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let q = static_equilibrium(&model).unwrap();
    let g = GRAVITY;
    let wheels: Vec<Weight> = Corner::ALL
        .iter()
        .map(|&c| {
            let (x, y) = car.corner_position(c);
            (car.wheel_mass_kg[c.index()], x, y)
        })
        .collect();
    let moments = |w: &[Weight]| {
        w.iter().fold((0.0, 0.0, 0.0), |(f, mx, my), &(m, x, y)| {
            (f + m * g, mx + m * g * y, my + m * g * x)
        })
    };
    let (ws, wsx, wsy) = moments(sprung);
    let (ww, wwx, wwy) = moments(&wheels);
    let (mut ft, mut ftx, mut fty) = (0.0, 0.0, 0.0);
    let (mut fs, mut fsx, mut fsy) = (0.0, 0.0, 0.0);
    for c in Corner::ALL {
        let i = c.index();
        let (x, y) = car.corner_position(c);
        let tyre = -car.tyre_stiffness_n_per_m[i] * q[3 + i];
        // The spring's compression: wheel minus body point above it.
        let body = q[0] + y * q[1] - x * q[2];
        let spring = car.spring_n_per_m[i] * (q[3 + i] - body);
        ft += tyre;
        ftx += tyre * y;
        fty += tyre * x;
        fs += spring;
        fsx += spring * y;
        fsy += spring * x;
    }
    let close = |a: f64, b: f64, what: &str| {
        let scale = (ws + ww) * 2.0;
        assert!(
            (a - b).abs() <= 1e-9 * scale,
            "{}: {what}: {a} vs {b}",
            car.model_name()
        );
    };
    close(ft, ws + ww, "tyre forces vs total weight");
    close(ftx, wsx + wwx, "tyre moment about x");
    close(fty, wsy + wwy, "tyre moment about y");
    close(fs, ws, "spring forces vs sprung weight");
    close(fsx, wsx, "spring moment about x");
    close(fsy, wsy, "spring moment about y");
}

/// Payloads, on the rigid-battery car, the mounted-battery car and the car with a seat: the
/// static solution balances every weight where it is.
#[test]
fn payloads_balance_in_static_equilibrium() {
    let mut car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
    car.payloads = passengers();
    let (mb, e, f) = (car.battery.mass_kg, car.battery.e_m, car.battery.f_m);
    let mut sprung: Vec<Weight> = vec![(car.body_mass_kg, 0.0, 0.0), (mb, e, f)];
    sprung.extend(car.payloads.iter().map(|p| (p.mass_kg, p.x_m, p.y_m)));
    check_balance(&car, &sprung);
    // The pack hangs on its mounts: its weight reaches the body at its CG all the same.
    let mounted = FullCar {
        payloads: passengers(),
        ..FullCar::paper_ev_mounted().with_battery_at(-0.4, 0.25)
    };
    let mut sprung_m = sprung.clone();
    sprung_m[1] = (mb, -0.4, 0.25);
    check_balance(&mounted, &sprung_m);
    // The seat mass rests on the body at its cushion's point.
    let seat = Seat::illustrative();
    let with_seat = FullCar {
        seat: Some(seat.clone()),
        ..mounted
    };
    sprung_m.push((seat.mass_kg, seat.x_m, seat.y_m));
    check_balance(&with_seat, &sprung_m);
}

/// A payload is the battery's twin: a 300 kg payload at (e, f) on a car without battery mass
/// gives the matrices and load of the battery at (e, f), in both formulations (the printed M
/// without heave couplings, and the printed pitch-load sign, for `paper-as-printed`).
#[test]
fn a_payload_at_the_battery_position_is_the_battery() {
    for formulation in Formulation::ALL {
        let battery = FullCar::paper_ev().with_battery_at(0.3, -0.2);
        let mut twin = FullCar::paper_ev();
        twin.battery.mass_kg = 0.0;
        twin.payloads = vec![payload("b", 300.0, 0.3, -0.2)];
        let (a, b) = (
            battery.linear_model(formulation).unwrap(),
            twin.linear_model(formulation).unwrap(),
        );
        for (x, y) in a.mass.as_slice().iter().zip(b.mass.as_slice()) {
            assert!(
                (x - y).abs() <= 1e-12 * x.abs().max(1.0),
                "{formulation:?} M"
            );
        }
        for (x, y) in a.gravity_load.iter().zip(&b.gravity_load) {
            assert!(
                (x - y).abs() <= 1e-12 * x.abs().max(1.0),
                "{formulation:?} W"
            );
        }
        assert_eq!(a.stiffness, b.stiffness);
    }
}

/// A study of the mounted battery, the case positions moving the pack with its mounts.
fn mounted_study(stiffen: f64) -> Study {
    let mut s = Study::paper();
    let mut car = FullCar::paper_ev_mounted();
    car.payloads = vec![payload("driver", 75.0, 0.4, 0.35)];
    if let Some(p) = &mut car.battery_mounts {
        for m in &mut p.mounts {
            m.stiffness_n_per_m *= stiffen;
        }
    }
    s.vehicle = car;
    s.cases = [(0.0, 0.0), (0.3, -0.2), (-0.6, 0.0)]
        .iter()
        .map(|&(e, f)| Case {
            name: format!("{e},{f}"),
            e_m: e,
            f_m: f,
        })
        .collect();
    s.speeds_mps = vec![5.0, 18.0, 40.0];
    s.report_speeds_mps = vec![18.0];
    s.grid = GridSpec {
        f_min_hz: 0.05,
        f_max_hz: 100.0,
        points: 600,
        spacing: Spacing::Log,
    };
    s.outputs = None;
    s
}

/// The worst relative RMS difference between the mounted-battery study with mounts `stiffen`×
/// stiffer and the 7-DoF study of the battery rigid at (e, f) with the pack's inertias added to
/// the body's, over every quantity the two catalogues share, every case and speed: `(worst of
/// all, worst of the paper's heave, roll and pitch, the quantity of the worst)`. The 7-DoF car is
/// written out here from the parameters, not taken from the library's own limit.
fn stiff_limit_gap(stiffen: f64) -> (f64, f64, String) {
    let stiff = mounted_study(stiffen);
    let mut rigid = stiff.clone();
    let pack = stiff.vehicle.battery_mounts.clone().unwrap();
    rigid.vehicle.battery_mounts = None;
    rigid.vehicle.roll_inertia_kg_m2 += pack.roll_inertia_kg_m2;
    rigid.vehicle.pitch_inertia_kg_m2 += pack.pitch_inertia_kg_m2;
    let a = stiff.run(PsdSpeeds::Report, &|_| {}).unwrap();
    let b = rigid.run(PsdSpeeds::Report, &|_| {}).unwrap();
    let (mut worst, mut worst_disp, mut which) = (0.0_f64, 0.0_f64, String::new());
    for (j, name) in b.quantities.iter().enumerate() {
        let i = a.quantities.iter().position(|n| n == name).unwrap();
        let displacement = matches!(name.as_str(), "heave_m" | "roll_rad" | "pitch_rad");
        for (ca, cb) in a.cases.iter().zip(&b.cases) {
            for (ra, rb) in ca.rms.iter().zip(&cb.rms) {
                let rel = (ra[i] - rb[j]).abs() / rb[j];
                if rel > worst {
                    worst = rel;
                    which = name.clone();
                }
                if displacement {
                    worst_disp = worst_disp.max(rel);
                }
            }
        }
    }
    // The pack itself moves as the body point under it.
    let pack_acc = a.column("pack_acc_m_s2").unwrap();
    let floor_acc = a.column("battery_acc_m_s2").unwrap();
    for c in &a.cases {
        for r in &c.rms {
            assert!((r[pack_acc] - r[floor_acc]).abs() <= 1e3 / stiffen * r[floor_acc]);
        }
    }
    (worst, worst_disp, which)
}

/// docs/conventions.md#mounted-battery: as the mounts stiffen, the 10-DoF study tends to the
/// 7-DoF study (every quantity the two share, 3 cases, 3 speeds, the body's and wheels'
/// motion, points, suspension, tyres).
///
/// With mounts 10⁴× stiffer (pack modes near 1.6–2.1 kHz) the paper's quantities (heave, roll,
/// pitch) agree within 1e-6. What is left is not rounding but the physics of a stiff
/// mount: below its resonance f_m the pack adds the dynamic mass `Mb·(f/f_m)²` to the body, a
/// relative change of about `(Mb/M)·(f/f_m)²` ≈ 0.14·(10 Hz / 1.8 kHz)² ≈ 4e-6 for quantities
/// that carry the wheel-hop band (accelerations, tyre forces), so these are held to 1e-5 there;
/// and the gap falls as 1/k: at 10⁵× every quantity agrees within 1e-6, and the worst gap is
/// 10 ± 3 times smaller than at 10⁴×.
#[test]
fn stiff_mounts_reproduce_the_rigid_battery_study() {
    let (w4, d4, q4) = stiff_limit_gap(1e4);
    let (w5, d5, q5) = stiff_limit_gap(1e5);
    eprintln!(
        "stiff mounts: ×1e4 worst {w4:.1e} ({q4}), heave/roll/pitch {d4:.1e}; \
         ×1e5 worst {w5:.1e} ({q5}), heave/roll/pitch {d5:.1e}"
    );
    assert!(d4 < 1e-6, "×1e4: heave, roll or pitch differs by {d4:.2e}");
    assert!(w4 < 1e-5, "×1e4: {q4} differs by {w4:.2e}");
    assert!(w5 < 1e-6, "×1e5: {q5} differs by {w5:.2e}");
    let ratio = w4 / w5;
    assert!(
        (7.0..=13.0).contains(&ratio),
        "the gap falls by {ratio}, not ~10"
    );
}

/// The preset's pack modes lie within 15–25 Hz (the documented tuning), and the car's own
/// body and wheel modes stay below them.
#[test]
fn the_mounted_preset_puts_the_pack_modes_at_15_to_25_hz() {
    let car = FullCar::paper_ev_mounted();
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let modal = ridespec::modal::modal_analysis(&model).unwrap();
    let pack: Vec<f64> = modal
        .modes
        .iter()
        .filter(|m| model.dofs[m.dominant_dof].name.starts_with("pack_"))
        .map(|m| m.freq_hz)
        .collect();
    eprintln!("pack modes: {pack:?} Hz");
    assert_eq!(pack.len(), 3, "{pack:?}");
    assert!(pack.iter().all(|&f| (15.0..=25.0).contains(&f)), "{pack:?}");
}

/// docs/conventions.md#verification for the mounted pack: the pack's accelerations and every
/// mount's deflection and force from the spectral engine against the exact simulator, on a
/// multi-sine road of known line spectra up to 35 Hz (past the pack modes), at two speeds with
/// an eccentric pack. Within 1 % of the RMS (the simulator's first-order hold and the finite
/// record are the only differences).
#[test]
fn pack_acceleration_and_mount_forces_match_the_simulator() {
    let (df, k_max, h) = (0.05, 700, 5e-4);
    let car = FullCar::paper_ev_mounted().with_battery_at(0.3, -0.2);
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let rows: Vec<OutputRow> = outputs::pack_quantities(&car)
        .into_iter()
        .filter(|r| r.name.contains("acc") || r.name.starts_with("mount_"))
        .collect();
    assert!(rows.iter().any(|r| r.name == "pack_acc_m_s2"));
    assert_eq!(
        rows.iter()
            .filter(|r| r.name.starts_with("mount_force_"))
            .count(),
        4
    );
    let mut worst: f64 = 0.0;
    for (speed, seed) in [(10.0, 3), (27.0, 4)] {
        let (freqs, amps) = multisine::road(speed, df, k_max, seed);
        let spec =
            multisine::spectral_rms(&model, Formulation::Consistent, speed, &freqs, &amps, &rows);
        let sim =
            multisine::simulated_rms(&model, car.wheelbase_m(), speed, &freqs, &amps, h, &rows);
        for (i, r) in rows.iter().enumerate() {
            let rel = (spec[i] - sim[i]).abs() / sim[i];
            worst = worst.max(rel);
            assert!(
                rel < 0.01,
                "{speed} m/s, {}: spectral {} vs simulated {} ({:.3} %)",
                r.name,
                spec[i],
                sim[i],
                100.0 * rel
            );
        }
    }
    eprintln!("pack vs simulator: worst relative RMS difference {worst:.2e}");
}

/// docs/conventions.md#seat: the seat mass is a base-excited 1-DoF oscillator on the floor point
/// under it, so its FRF over the floor point's, from every road input, is
/// `(k + jωc) / (k − ω²m + jωc)` at every frequency (written out here), to 1e-9.
#[test]
fn seat_transmissibility_is_the_base_excited_oscillator() {
    let seat = Seat::illustrative();
    let mut car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
    car.seat = Some(seat.clone());
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let grid = FrequencyGrid::new(0.1, 60.0, 300, Spacing::Log).unwrap();
    let frf = Frf::compute(&model, &grid).unwrap();
    let mass = outputs::seat_quantities(&car).swap_remove(0);
    assert_eq!(mass.name, "seat_mass_m");
    let floor = outputs::body_point("floor", seat.x_m, seat.y_m).padded(car.n_dofs());
    let (hs, hf) = (frf.output(&mass).unwrap(), frf.output(&floor).unwrap());
    let (m, k, c) = (seat.mass_kg, seat.stiffness_n_per_m, seat.damping_n_s_per_m);
    for (n, &f) in grid.freqs_hz().iter().enumerate() {
        let w = 2.0 * std::f64::consts::PI * f;
        let t = C64::new(k, w * c) / C64::new(k - w * w * m, w * c);
        for (a, b) in hs.at(n).iter().zip(hf.at(n)) {
            assert!(
                (a - t * b).norm() <= 1e-9 * b.norm().max(1e-12),
                "{f} Hz: {a} vs {}",
                t * b
            );
        }
    }
}

/// With a seat, the study's seat comfort (Wk) comes from the seat mass: the seat model's
/// weighted vertical RMS differs from the floor point's, and it equals the spectral RMS of the
/// seat mass acceleration weighted by Wk, computed here through the comfort weighting directly.
#[test]
fn seat_comfort_comes_from_the_seat_mass() {
    let mut s = Study::paper();
    s.cases.truncate(2);
    s.speeds_mps = vec![20.0];
    s.report_speeds_mps = vec![20.0];
    s.grid.points = 512;
    let floor = s.run(PsdSpeeds::Report, &|_| {}).unwrap();
    s.vehicle.seat = Some(Seat {
        x_m: 0.1,
        y_m: 0.37,
        ..Seat::illustrative()
    });
    s.outputs = Some(vec!["seat_mass_acc_m_s2".into()]);
    let seated = s.run(PsdSpeeds::Report, &|_| {}).unwrap();
    let (a, b) = (floor.cases[1].comfort[0], seated.cases[1].comfort[0]);
    assert!(
        (a.seat_acc_wk_m_s2 - b.seat_acc_wk_m_s2).abs() > 0.02 * a.seat_acc_wk_m_s2,
        "floor {} vs seat {}",
        a.seat_acc_wk_m_s2,
        b.seat_acc_wk_m_s2
    );
    // Independently: the seat mass's acceleration PSD from the study, weighted by |Wk|².
    let col = seated.column("seat_mass_acc_m_s2").unwrap();
    let psd = &seated.cases[1].psd[0];
    let wk = ridespec::comfort::comfort_axis(
        ridespec::comfort::Location::SeatSurface,
        ridespec::comfort::Axis::Z,
    )
    .unwrap();
    let f = &seated.freqs_hz;
    let g: Vec<f64> = f
        .iter()
        .zip(psd.row(col))
        .map(|(&f, p)| p * wk.weighting.complex(f).norm_sqr())
        .collect();
    let ms: f64 = (1..f.len())
        .map(|i| 0.5 * (g[i] + g[i - 1]) * (f[i] - f[i - 1]))
        .sum();
    let rms = ms.sqrt();
    assert!(
        (rms - b.seat_acc_wk_m_s2).abs() <= 1e-6 * rms,
        "Wk seat RMS {rms} vs study {}",
        b.seat_acc_wk_m_s2
    );
}

/// The map engine moves a rigid point mass: on a mounted battery it refuses, by key. The
/// mounted pack's map is a direct solve per position ([`Study::family_map`]): each cell's
/// aggregated RMS is that of a study with the cell's position as its case, and its index the
/// ratio to the first case's.
#[test]
fn a_mounted_battery_maps_by_direct_solves() {
    let mut s = mounted_study(1.0);
    s.speeds_mps = vec![10.0, 25.0];
    s.report_speeds_mps = vec![10.0];
    s.grid.points = 256;
    let grid = ridespec::map::MapGrid::from_triples([-0.3, 0.3, 3.0], [-0.2, 0.2, 3.0]).unwrap();
    let spec = ridespec::map::MapSpec::new(grid);
    let err = ridespec::map::MapEngine::new(&s, &spec).err().unwrap();
    assert_eq!(err.key(), Some("vehicle.model"), "{err}");
    assert!(
        err.to_string().contains("full-car-mounted-battery"),
        "{err}"
    );
    let map = s.family_map(&spec).unwrap();
    assert_eq!(map.rows.len(), 9);
    let one = |e: f64, f: f64| -> Vec<f64> {
        let mut t = s.clone();
        t.cases = vec![ridespec::study::Case {
            name: String::new(),
            e_m: e,
            f_m: f,
        }];
        let r = t.run(ridespec::study::PsdSpeeds::Report, &|_| {}).unwrap();
        let names = t.reference_quantities().unwrap();
        map.quantities
            .iter()
            .map(|q| {
                let k = names.iter().position(|n| &n.name == q).unwrap();
                let v: Vec<f64> = r.cases[0].rms.iter().map(|sp| sp[k]).collect();
                v.iter().sum::<f64>() / v.len() as f64
            })
            .collect()
    };
    let base = one(s.cases[0].e_m, s.cases[0].f_m);
    for row in map.rows.iter().step_by(4) {
        let want = one(row.e_m, row.f_m);
        for (q, (a, b)) in row.rms.iter().zip(&want).enumerate() {
            assert!(
                (a - b).abs() <= 1e-12 * b,
                "{q} at ({}, {}): {a} vs {b}",
                row.e_m,
                row.f_m
            );
        }
        let paper = ["heave_m", "roll_rad", "pitch_rad"];
        let idx: f64 = paper
            .iter()
            .map(|p| {
                let k = map.quantities.iter().position(|n| n == p).unwrap();
                want[k] / base[k]
            })
            .sum::<f64>()
            / 3.0;
        assert!(
            (row.index[0] - idx).abs() <= 1e-12,
            "{} vs {idx}",
            row.index[0]
        );
    }
}

/// Sensitivities are those of the 7-DoF matrices: the mounted battery and the seat are refused
/// by key, payloads are not.
#[test]
fn sensitivities_refuse_the_larger_models() {
    let s = mounted_study(1.0);
    let err = s.sensitivities(0).err().unwrap();
    assert_eq!(err.key(), Some("vehicle.model"), "{err}");
    let mut seat = Study::paper();
    seat.vehicle.seat = Some(Seat::illustrative());
    assert_eq!(
        seat.sensitivities(0).err().unwrap().key(),
        Some("vehicle.model")
    );
}

/// The map moves the battery and leaves the payloads where they are: with payloads and a seat,
/// each map position equals `Study::run` with that position as a case (mean over speeds of
/// every quantity's RMS and of the comfort total, which comes from the seat mass), to 1e-9.
#[test]
fn a_map_moves_the_battery_while_payloads_and_the_seat_stay() {
    let mut s = Study::paper();
    s.vehicle.payloads = passengers();
    s.vehicle.seat = Some(Seat::illustrative());
    s.grid.points = 200;
    s.speeds_mps = vec![8.0, 21.0, 35.0];
    s.report_speeds_mps = vec![8.0];
    let positions = [(0.0, 0.0), (0.45, -0.3), (-0.6, 0.2)];
    s.cases = positions
        .iter()
        .map(|&(e, f)| Case {
            name: format!("{e},{f}"),
            e_m: e,
            f_m: f,
        })
        .collect();
    let grid = ridespec::map::MapGrid::from_triples([-0.6, 0.6, 3.0], [-0.3, 0.3, 3.0]).unwrap();
    let mut spec = ridespec::map::MapSpec::new(grid);
    spec.quantities = Some(vec![
        "heave_m".into(),
        "battery_acc_m_s2".into(),
        "seat_mass_acc_m_s2".into(),
        "tyre_load_ratio_rl".into(),
    ]);
    let engine = ridespec::map::MapEngine::new(&s, &spec).unwrap();
    let mut study = s.clone();
    study.outputs = None;
    let r = study.run(PsdSpeeds::Report, &|_| {}).unwrap();
    let mean = |xs: Vec<f64>| xs.iter().sum::<f64>() / xs.len() as f64;
    for (k, &(e, f)) in positions.iter().enumerate() {
        let row = engine.evaluate(e, f).unwrap();
        for (name, &map_rms) in engine.quantities().iter().zip(&row.rms) {
            let q = r.column(name).unwrap();
            let want = mean(r.cases[k].rms.iter().map(|x| x[q]).collect());
            assert!(
                (map_rms - want).abs() <= 1e-9 * want,
                "({e}, {f}) {name}: map {map_rms} vs study {want}"
            );
        }
        let total = mean(
            r.cases[k]
                .comfort
                .iter()
                .map(|c| c.vibration_total_value_m_s2)
                .collect(),
        );
        let map_total = row.comfort_total_m_s2.unwrap();
        assert!(
            (map_total - total).abs() <= 1e-9 * total,
            "({e}, {f}) comfort: map {map_total} vs study {total}"
        );
    }
}

/// Rank stability runs on a mounted battery (its Monte Carlo draws take the direct solve, the
/// map engine's rank-one update being for a rigid point mass), and ranks every case.
#[test]
fn rank_stability_runs_on_the_mounted_battery() {
    let mut s = mounted_study(1.0);
    s.grid.points = 200;
    let options = ridespec::study::RankingOptions {
        draws: 2,
        ..Default::default()
    };
    let r = s.rank_stability(&options).unwrap();
    assert_eq!(r.sets[0].min_max.len(), s.cases.len());
}
