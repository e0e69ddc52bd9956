//! Studies on the quarter car, the half car and the general model (docs/models.md#studies),
//! against independent references: the symmetric full car's study (the half car is its exact
//! reduction on identical tracks), a direct integral of the closed-form quarter-car FRF over the
//! road's PSD, and the full car's study of the paper car written as a general model.

use ridespec::description::GeneralDescription;
use ridespec::frf::{GridSpec, Spacing};
use ridespec::model::{Family, FullCar, HalfCar, QuarterCar};
use ridespec::road::{Coherence, RoadSpectrum, TrackPsd};
use ridespec::study::{Case, FamilyVehicle, IndexSet, PsdSpeeds, Study, StudyResult};
use ridespec::C64;
use std::f64::consts::PI;
use std::path::Path;

fn set(name: &str, q: &[&str]) -> IndexSet {
    IndexSet {
        name: name.into(),
        quantities: q.iter().map(|s| s.to_string()).collect(),
    }
}

fn case(name: &str, e: f64, f: f64) -> Case {
    Case {
        name: name.into(),
        e_m: e,
        f_m: f,
    }
}

/// A small study: three speeds, a coarse grid, no PSDs kept.
fn small(family: Option<FamilyVehicle>, cases: Vec<Case>, sets: Vec<IndexSet>) -> Study {
    let mut s = Study::paper();
    s.speeds_mps = vec![5.0, 17.0, 33.0];
    s.report_speeds_mps = vec![17.0];
    s.grid = GridSpec {
        f_min_hz: 0.05,
        f_max_hz: 60.0,
        points: 600,
        spacing: Spacing::Log,
    };
    s.cases = cases;
    s.index_sets = sets;
    s.points = if family.is_some() {
        Vec::new()
    } else {
        s.points
    };
    s.family = family;
    s
}

fn run(s: &Study) -> StudyResult {
    s.run(PsdSpeeds::Report, &|_| {}).unwrap()
}

/// The RMS of `q` for every case and speed.
fn rms(r: &StudyResult, q: &str) -> Vec<Vec<f64>> {
    let k = r
        .column(q)
        .unwrap_or_else(|| panic!("no quantity `{q}` in {:?}", r.quantities));
    r.cases
        .iter()
        .map(|c| c.rms.iter().map(|row| row[k]).collect())
        .collect()
}

fn close(a: &[Vec<f64>], b: &[Vec<f64>], tol: f64, what: &str) {
    for (ra, rb) in a.iter().zip(b) {
        for (x, y) in ra.iter().zip(rb) {
            assert!(
                (x - y).abs() <= tol * y.abs(),
                "{what}: {x} vs {y} (relative {})",
                (x - y).abs() / y.abs()
            );
        }
    }
}

/// docs/models.md#half-car: a full car symmetric left to right (equal left and right springs,
/// dampers, tyres, wheels; c = d) on identical tracks is twice the half car with half its body
/// mass, pitch inertia and battery. The half-car study (its cases moving the battery along the
/// centre line) then gives the full-car study's heave, pitch and battery-acceleration RMS at
/// every case and speed, to 1e-9 relative.
#[test]
fn half_car_study_is_the_symmetric_full_car_study() {
    let mut car = FullCar::paper_ev();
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
        battery_e_m: 0.0,
    };
    let cases = vec![
        case("centre", 0.0, 0.0),
        case("front", 0.5, 0.0),
        case("rear", -0.6, 0.0),
    ];
    let q = ["heave_m", "pitch_rad", "battery_acc_m_s2"];
    let mut full = small(None, cases.clone(), vec![set("x", &q)]);
    full.vehicle = car;
    full.road.coherence = Coherence::Identical;
    let mut half_study = small(
        Some(FamilyVehicle::new(Family::HalfCar(half))),
        cases,
        vec![set("x", &q)],
    );
    half_study.road.coherence = Coherence::Identical;
    let (f, h) = (run(&full), run(&half_study));
    for name in q {
        close(&rms(&h, name), &rms(&f, name), 1e-9, name);
    }
    // The battery moves with the case: its acceleration differs from case to case.
    let b = rms(&h, "battery_acc_m_s2");
    assert!((b[1][1] - b[0][1]).abs() > 1e-3 * b[0][1]);
}

/// Closed-form quarter-car receptances (body, wheel) per metre of road:
/// `Zs/U = T·S/Δ`, `Zu/U = T·A/Δ`, `Δ = A(S + T − ω²mu) − S²`, `S = ks + jωcs`, `T = kt + jωct`,
/// `A = S − ω²ms`.
fn quarter(q: &QuarterCar, w: f64) -> (C64, C64) {
    let s = C64::new(q.spring_n_per_m, w * q.damper_n_s_per_m);
    let t = C64::new(q.tyre_stiffness_n_per_m, w * q.tyre_damping_n_s_per_m);
    let a = s - w * w * q.sprung_mass_kg;
    let delta = a * (s + t - w * w * q.unsprung_mass_kg) - s * s;
    (t * s / delta, t * a / delta)
}

/// The quarter car's study (one case) against a direct integral: on a power-law road
/// `Gd(n) = Gd(n0)(n/n0)^−w` whose band covers the whole frequency grid, the RMS of the body
/// displacement, the body acceleration and the dynamic tyre force at speed v is
/// `√∫ |H(f)|² Gd(f/v)/v df` over the grid's range, with H the closed-form receptance (times
/// −ω² for the acceleration, `kt(1 − Hu)` for the tyre force), integrated here by composite
/// Simpson in log f on 20 000 intervals. The study's trapezoid on its 4000-point log grid agrees
/// to 1e-5 relative (7e-7 measured: the trapezoid's error on that grid).
#[test]
fn quarter_car_study_is_the_direct_integral_of_the_closed_form() {
    let q = QuarterCar::paper_ev();
    let (gd0, n0, wav) = (64e-6, 0.1, 2.0);
    let mut s = small(
        Some(FamilyVehicle::new(Family::QuarterCar(q))),
        vec![case("", 0.0, 0.0)],
        vec![set("body", &["body_m", "body_acc_m_s2", "tyre_force_n"])],
    );
    s.grid.points = 4000;
    s.road = RoadSpectrum::new(
        TrackPsd::PowerLaw {
            gd_n0_m3: gd0,
            n0_cpm: n0,
            waviness: wav,
        },
        Coherence::Identical,
        (1e-4, 100.0),
    )
    .unwrap();
    let r = run(&s);
    let (lo, hi) = (s.grid.f_min_hz, s.grid.f_max_hz);
    for (k, &v) in s.speeds_mps.iter().enumerate() {
        let n = 20_000;
        let h = (hi / lo).ln() / n as f64;
        let mut sums = [0.0; 3];
        for i in 0..=n {
            let f = lo * (i as f64 * h).exp();
            let w = 2.0 * PI * f;
            let g = gd0 * (f / v / n0).powf(-wav) / v;
            let (hb, hw) = quarter(&q, w);
            let tyre = (C64::new(1.0, 0.0) - hw) * q.tyre_stiffness_n_per_m;
            let simpson = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            // df = f d(ln f)
            let weight = simpson * h / 3.0 * f * g;
            sums[0] += weight * hb.norm_sqr();
            sums[1] += weight * hb.norm_sqr() * w.powi(4);
            sums[2] += weight * tyre.norm_sqr();
        }
        for (j, name) in ["body_m", "body_acc_m_s2", "tyre_force_n"]
            .iter()
            .enumerate()
        {
            let got = rms(&r, name)[0][k];
            let want = sums[j].sqrt();
            assert!(
                (got - want).abs() <= 1e-5 * want,
                "{name} at {v} m/s: {got} vs {want}"
            );
        }
    }
    // The static tyre load is the weight of both masses.
    let load = r.cases[0].static_tyre_loads_n[0];
    let weight = (q.sprung_mass_kg + q.unsprung_mass_kg) * ridespec::conventions::GRAVITY;
    assert!((load - weight).abs() <= 1e-9 * weight);
}

fn general_paper_car() -> Family {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/models/full_car.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let d: GeneralDescription = toml::from_str(&text).unwrap();
    Family::General(d.resolve().unwrap())
}

/// `examples/models/full_car.toml` is the paper car as a general model. Its study, each case
/// moving the `battery` payload to the paper's nine positions (Table 1), gives the full car's
/// study on the paper road (class A, isotropic coherence over the 1.6 m track): heave, roll,
/// pitch, the battery's acceleration (which moves with it), the seat point's acceleration and
/// a tyre force, the ISO 2631-1 comfort values, the static tyre loads and the natural
/// frequencies, all to 1e-10 relative.
#[test]
fn general_paper_car_study_is_the_full_car_study() {
    let pairs = [
        ("heave_m", "body_heave_m"),
        ("roll_rad", "body_roll_rad"),
        ("pitch_rad", "body_pitch_rad"),
        ("battery_acc_m_s2", "battery_payload_acc_m_s2"),
        ("seat_acc_m_s2", "seat_acc_m_s2"),
        ("tyre_force_fl_n", "tyre_force_fl_n"),
    ];
    let full_q: Vec<&str> = pairs.iter().map(|p| p.0).collect();
    let gen_q: Vec<&str> = pairs.iter().map(|p| p.1).collect();
    let full = small(
        None,
        ridespec::study::paper_cases(),
        vec![set("x", &full_q)],
    );
    let general = small(
        Some(FamilyVehicle::new(general_paper_car())),
        ridespec::study::paper_cases(),
        vec![set("x", &gen_q)],
    );
    let (f, g) = (run(&full), run(&general));
    for (a, b) in pairs {
        close(&rms(&g, b), &rms(&f, a), 1e-10, b);
    }
    for (cf, cg) in f.cases.iter().zip(&g.cases) {
        assert_eq!(cf.comfort.len(), cg.comfort.len());
        for (x, y) in cf.comfort.iter().zip(&cg.comfort) {
            let (a, b) = (y.vibration_total_value_m_s2, x.vibration_total_value_m_s2);
            assert!((a - b).abs() <= 1e-10 * b, "comfort {a} vs {b}");
        }
        for (x, y) in cg.static_tyre_loads_n.iter().zip(&cf.static_tyre_loads_n) {
            assert!((x - y).abs() <= 1e-10 * y, "tyre load {x} vs {y}");
        }
        for (x, y) in cg.modal.modes.iter().zip(&cf.modal.modes) {
            assert!(
                (x.freq_hz - y.freq_hz).abs() <= 1e-10 * y.freq_hz,
                "mode {} vs {}",
                x.freq_hz,
                y.freq_hz
            );
        }
    }
}

/// Input the model cannot take is refused by the key at fault.
#[test]
fn family_study_errors_name_the_key() {
    let key = |s: &Study| s.validate().unwrap_err().key().map(String::from);
    let half = || Some(FamilyVehicle::new(Family::HalfCar(HalfCar::paper_ev())));
    let s = small(
        half(),
        vec![case("", 0.0, 0.0), case("", 0.3, 0.2)],
        vec![set("x", &["heave_m"])],
    );
    assert_eq!(key(&s).as_deref(), Some("cases[1].f_m"));
    let s = small(
        half(),
        vec![case("", 2.0, 0.0)],
        vec![set("x", &["heave_m"])],
    );
    assert_eq!(key(&s).as_deref(), Some("cases[0].e_m"));
    let s = small(
        half(),
        vec![case("", 0.0, 0.0)],
        vec![set("x", &["roll_rad"])],
    );
    assert_eq!(key(&s).as_deref(), Some("index.sets[0].quantities[0]"));
    let quarter = Some(FamilyVehicle::new(Family::QuarterCar(
        QuarterCar::paper_ev(),
    )));
    let s = small(
        quarter,
        vec![case("", 0.3, 0.0)],
        vec![set("x", &["body_m"])],
    );
    assert_eq!(key(&s).as_deref(), Some("cases[0].e_m"));
    let mut general = FamilyVehicle::new(general_paper_car());
    general.moves = Some("spare_wheel".into());
    let s = small(
        Some(general),
        vec![case("", 0.0, 0.0)],
        vec![set("x", &["body_heave_m"])],
    );
    assert_eq!(key(&s).as_deref(), Some("moves"));
    // What is written for the full car's parameters is refused, not computed on the full car.
    let s = small(
        half(),
        vec![case("", 0.0, 0.0)],
        vec![set("x", &["heave_m"])],
    );
    assert_eq!(s.sensitivities(0).unwrap_err().key(), Some("vehicle.model"));
}

/// The half car's map over e, by its definition: at each grid point, each quantity's RMS is the
/// study's at a case there, averaged over speeds by hand here, then weighted over a two-road mix
/// (class A three times as often as class C) by the occurrence fractions 3/4 and 1/4; the index
/// is Σ RMS / RMS(case 1) / n over the set. A grid off the centre line is refused at `map.f_m`.
#[test]
fn half_car_map_is_the_study_at_each_grid_point() {
    use ridespec::map::{AxisRange, MapGrid, MapSpec, MixRoad, RoadMix};
    use ridespec::road::{ClassBound, IsoClass};
    let half = || Some(FamilyVehicle::new(Family::HalfCar(HalfCar::paper_ev())));
    let q = ["heave_m", "pitch_rad"];
    let study = small(half(), vec![case("", 0.0, 0.0)], vec![set("paper", &q)]);
    let road = |class| {
        RoadSpectrum::new(
            TrackPsd::iso8608(class, ClassBound::Mean),
            Coherence::Identical,
            (0.011, 2.83),
        )
        .unwrap()
    };
    let mut spec = MapSpec::new(
        MapGrid::new(
            AxisRange::new("map.e_m", -0.5, 0.5, 3).unwrap(),
            AxisRange::new("map.f_m", 0.0, 0.0, 1).unwrap(),
        )
        .unwrap(),
    );
    spec.roads = Some(
        RoadMix::new(vec![
            MixRoad {
                label: "a".into(),
                road: road(IsoClass::A),
                weight: 3.0,
            },
            MixRoad {
                label: "c".into(),
                road: road(IsoClass::C),
                weight: 1.0,
            },
        ])
        .unwrap(),
    );
    let map = study.family_map(&spec).unwrap();
    assert_eq!(map.rows.len(), 3);
    // The reference: the study with the grid's positions as cases, on each road alone.
    let cases = vec![
        case("", 0.0, 0.0),
        case("", -0.5, 0.0),
        case("", 0.0, 0.0),
        case("", 0.5, 0.0),
    ];
    let on = |class| {
        let mut s = small(half(), cases.clone(), vec![set("paper", &q)]);
        s.road = road(class);
        run(&s)
    };
    let (a, c) = (on(IsoClass::A), on(IsoClass::C));
    let mean = |r: &StudyResult, case: usize, name: &str| {
        let v = &rms(r, name)[case];
        v.iter().sum::<f64>() / v.len() as f64
    };
    for (p, row) in map.rows.iter().enumerate() {
        let mut index = 0.0;
        for (k, name) in q.iter().enumerate() {
            let want = 0.75 * mean(&a, p + 1, name) + 0.25 * mean(&c, p + 1, name);
            let base = 0.75 * mean(&a, 0, name) + 0.25 * mean(&c, 0, name);
            assert!((row.rms[k] - want).abs() <= 1e-12 * want, "{name} at {p}");
            index += want / base / q.len() as f64;
        }
        assert!((row.index[0] - index).abs() <= 1e-12, "index at {p}");
    }
    // At the baseline's position the index is 1.
    assert!((map.rows[1].index[0] - 1.0).abs() <= 1e-12);
    spec.grid = MapGrid::from_triples([-0.5, 0.5, 3.0], [-0.1, 0.1, 3.0]).unwrap();
    assert_eq!(study.family_map(&spec).unwrap_err().key(), Some("map.f_m"));
    // `moves` is a general model's key: a full-car study refuses it.
    let d = ridespec::description::StudyDescription {
        moves: Some("battery".into()),
        ..Default::default()
    };
    assert_eq!(d.resolve("x", None).unwrap_err().key(), Some("moves"));
}
