//! Static equilibrium (docs/conventions.md#static-equilibrium, #verification): the published check,
//! the effect of the battery position, and the physical force and moment balance of the body and of
//! each wheel.

use crate::{arb_car, asymmetric_car};
use proptest::prelude::*;
use ridespec::conventions::GRAVITY;
use ridespec::model::{Formulation, FullCar};
use ridespec::statics::static_equilibrium;

fn delta(car: &FullCar, formulation: Formulation) -> Vec<f64> {
    static_equilibrium(&car.linear_model(formulation).unwrap()).unwrap()
}

/// The published check of docs/conventions.md#static-equilibrium: paper car, battery at the CG,
/// δ_st = (−208.44 mm, 0, +0.5966°). Tolerance: half a unit in the last printed digit (0.005 mm,
/// 0.00005°).
#[test]
fn paper_ev_published_static_deflection() {
    for formulation in [Formulation::Consistent, Formulation::PaperAsPrinted] {
        let d = delta(&FullCar::paper_ev(), formulation);
        let heave_mm = d[0] * 1e3;
        let roll_deg = d[1].to_degrees();
        let pitch_deg = d[2].to_degrees();
        eprintln!(
            "{formulation:?}: heave {heave_mm:.4} mm, roll {roll_deg:.1e}°, pitch {pitch_deg:.6}°"
        );
        assert!(
            (heave_mm - -208.44).abs() <= 0.005,
            "heave {heave_mm} mm ({formulation:?})"
        );
        // Left/right symmetric car with a concentric battery: no roll at all (rounding only).
        assert!(roll_deg.abs() < 1e-10, "roll {roll_deg}°");
        assert!(
            (pitch_deg - 0.5966).abs() <= 0.00005,
            "pitch {pitch_deg}° ({formulation:?})"
        );
    }
}

/// The front (nose) sits lower than the rear: front axle body points z − aθ below the rear
/// ones z + bθ, and the front wheels sit lower too (a is shorter than b, so the front springs
/// carry more load).
#[test]
fn paper_ev_front_sits_lower() {
    let car = FullCar::paper_ev();
    let d = delta(&car, Formulation::Consistent);
    let (z, th) = (d[0], d[2]);
    let front = z - car.a_m * th;
    let rear = z + car.b_m * th;
    assert!(front < rear, "front {front} rear {rear}");
    assert!(d[3] < d[5] && d[4] < d[6], "wheels {:?}", &d[3..]);
}

/// Moving the battery forward increases the nose-down pitch (consistent), and the printed
/// paper load sign (docs/conventions.md#inconsistencies, item 2) reverses exactly that increment.
#[test]
fn forward_battery_pitches_nose_down() {
    let car = FullCar::paper_ev();
    let es = [-0.6, -0.3, 0.0, 0.3, 0.6];
    let pitch: Vec<f64> = es
        .iter()
        .map(|&e| delta(&car.with_battery_at(e, 0.0), Formulation::Consistent)[2])
        .collect();
    for w in pitch.windows(2) {
        assert!(w[1] > w[0], "pitch not increasing with e: {pitch:?}");
    }
    // δ_st is linear in W and K does not depend on the battery: the printed sign mirrors the
    // increment about the concentric value. Relative tolerance 1e-9 (linear solves of a
    // well-conditioned 7×7 system).
    let p0 = pitch[2];
    for (&e, &pc) in es.iter().zip(&pitch) {
        let pp = delta(&car.with_battery_at(e, 0.0), Formulation::PaperAsPrinted)[2];
        assert!(
            ((pp - p0) + (pc - p0)).abs() <= 1e-9 * p0.abs(),
            "e = {e}: printed {pp}, consistent {pc}, concentric {p0}"
        );
    }
    // A left battery rolls the body left side down, i.e. negative roll (right side down is +).
    let left = delta(&car.with_battery_at(0.0, 0.2), Formulation::Consistent);
    assert!(left[1] < 0.0, "roll {}", left[1]);
}

/// Physical balance at δ_st for a car: forces and moments computed from the element forces
/// (not from K), with the weights placed at their points of action.
fn check_balance(car: &FullCar) {
    let d = delta(car, Formulation::Consistent);
    let (z, phi, th) = (d[0], d[1], d[2]);
    let g = GRAVITY;
    let mb = car.battery.mass_kg;
    let (e, f) = (car.battery.e_m, car.battery.f_m);
    let body_weight = (car.body_mass_kg + mb) * g;
    let total_weight = body_weight + car.wheel_mass_kg.iter().sum::<f64>() * g;
    // Corner positions written out from the table of docs/conventions.md#corners: FR (a, −c),
    // FL (a, d), RR (−b, −c), RL (−b, d).
    let pos = [
        (car.a_m, -car.c_m),
        (car.a_m, car.d_m),
        (-car.b_m, -car.c_m),
        (-car.b_m, car.d_m),
    ];
    let (mut fz, mut mx, mut my) = (0.0, 0.0, 0.0);
    let mut tyre_total = 0.0;
    for (i, &(x, y)) in pos.iter().enumerate() {
        // Suspension extension: body point height minus wheel height.
        let s = z + y * phi - x * th - d[3 + i];
        let spring_on_body = -car.spring_n_per_m[i] * s; // upward when compressed
        fz += spring_on_body;
        mx += y * spring_on_body; // moment about +x of an upward force at (x, y)
        my += -x * spring_on_body; // moment about +y of an upward force at (x, y)
                                   // The wheel: spring reaction, tyre force −kt·z_i (upward when compressed), weight.
        let tyre = -car.tyre_stiffness_n_per_m[i] * d[3 + i];
        let wheel_sum = -spring_on_body + tyre - car.wheel_mass_kg[i] * g;
        assert!(
            wheel_sum.abs() <= 1e-9 * total_weight,
            "wheel {i}: residual {wheel_sum} N"
        );
        tyre_total += tyre;
    }
    // Weights: body weight at the CG (no moment), battery weight at (e, f).
    fz -= body_weight;
    mx += f * (-mb * g);
    my += -e * (-mb * g);
    // Tolerance: 1e-9 of the total weight (N) or of weight × 1 m (N·m); the solve is exact to
    // ~1e-13 relative, the slack covers the sums.
    assert!(fz.abs() <= 1e-9 * total_weight, "vertical residual {fz} N");
    assert!(
        mx.abs() <= 1e-9 * total_weight,
        "roll moment residual {mx} N·m"
    );
    assert!(
        my.abs() <= 1e-9 * total_weight,
        "pitch moment residual {my} N·m"
    );
    assert!(
        (tyre_total - total_weight).abs() <= 1e-9 * total_weight,
        "tyre loads {tyre_total} N vs weight {total_weight} N"
    );
}

/// A corner may lack a spring (docs/conventions.md#model: per-corner parameters; a failure study):
/// with three springs the body is still held and the balance holds; with both right-hand springs
/// missing the body is free to roll, K is singular and the static solve reports it.
#[test]
fn missing_springs() {
    let mut car = asymmetric_car();
    car.spring_n_per_m[1] = 0.0;
    check_balance(&car);
    let mut free = FullCar::paper_ev();
    free.spring_n_per_m[0] = 0.0;
    free.spring_n_per_m[2] = 0.0;
    let model = free.linear_model(Formulation::Consistent).unwrap();
    match static_equilibrium(&model) {
        Err(ridespec::Error::Singular { .. }) => {}
        other => panic!("expected a singular K, got {other:?}"),
    }
}

#[test]
fn balance_paper_ev_and_asymmetric_car() {
    check_balance(&FullCar::paper_ev());
    check_balance(&FullCar::paper_ev().with_battery_at(0.3, -0.2));
    check_balance(&asymmetric_car());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The paper car with a random battery (mass, e, f): body and wheels in equilibrium.
    #[test]
    fn balance_random_battery(mb in 0.0..800.0f64, e in -1.2..1.2f64, f in -0.7..0.7f64) {
        let mut car = FullCar::paper_ev().with_battery_at(e, f);
        car.battery.mass_kg = mb;
        check_balance(&car);
    }

    /// Any valid vehicle, random everything.
    #[test]
    fn balance_random_vehicle(car in arb_car()) {
        check_balance(&car);
    }
}

/// The static mount loads of a mounted battery balance the pack's weight (a rigid pack at rest:
/// its weight at its CG and the mount forces are its only loads): the forces (tension positive)
/// sum to −Mb·g, and their moments about the pack CG, Σ F_j·y_j (roll) and Σ F_j·x_j (pitch),
/// vanish. Checked on the preset moved off centre with payloads, and on three unequal mounts at
/// an irregular footprint (whose load shares are not equal), with each force k_j times its
/// deflection. Tolerance 1e-9 of the weight: one solve of K.
#[test]
fn mount_loads_balance_the_pack_weight() {
    use ridespec::model::{Mount, Payload};
    use ridespec::statics::mount_loads;
    let mut preset = FullCar::paper_ev_mounted().with_battery_at(0.3, -0.2);
    preset.payloads.push(Payload {
        name: "driver".into(),
        mass_kg: 75.0,
        x_m: 0.1,
        y_m: 0.37,
    });
    let mut three = FullCar::paper_ev_mounted().with_battery_at(-0.4, 0.1);
    if let Some(pack) = three.battery_mounts.as_mut() {
        let mount = |name: &str, x_m: f64, y_m: f64, k: f64| Mount {
            name: name.into(),
            x_m,
            y_m,
            stiffness_n_per_m: k,
            damping_n_s_per_m: 900.0,
        };
        pack.mounts = vec![
            mount("front", 0.8, 0.1, 9.0e5),
            mount("rear_left", -0.5, 0.6, 4.0e5),
            mount("rear_right", -0.6, -0.4, 6.5e5),
        ];
    }
    for car in [preset, three] {
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let q = static_equilibrium(&model).unwrap();
        let loads = mount_loads(&car, &q).unwrap();
        let pack = car.battery_mounts.as_ref().unwrap();
        assert_eq!(loads.len(), pack.mounts.len());
        let weight = car.battery.mass_kg * GRAVITY;
        let (mut sum, mut roll, mut pitch) = (0.0, 0.0, 0.0);
        for (l, m) in loads.iter().zip(&pack.mounts) {
            assert_eq!(l.name, m.name);
            assert!(
                l.force_n < 0.0,
                "mount {} carries the pack in compression",
                l.name
            );
            assert!((l.force_n - m.stiffness_n_per_m * l.deflection_m).abs() <= 1e-12 * weight);
            sum += l.force_n;
            roll += l.force_n * m.y_m;
            pitch += l.force_n * m.x_m;
        }
        assert!(
            (sum + weight).abs() <= 1e-9 * weight,
            "Σ F = {sum} N, −Mb·g = {}",
            -weight
        );
        assert!(roll.abs() <= 1e-9 * weight, "Σ F·y = {roll} N·m");
        assert!(pitch.abs() <= 1e-9 * weight, "Σ F·x = {pitch} N·m");
    }
    // A rigid battery has no mounts.
    let rigid = FullCar::paper_ev();
    let q = static_equilibrium(&rigid.linear_model(Formulation::Consistent).unwrap()).unwrap();
    assert!(mount_loads(&rigid, &q).unwrap().is_empty());
    // The wrong number of values is refused.
    assert!(mount_loads(&FullCar::paper_ev_mounted(), &q).is_err());
}
