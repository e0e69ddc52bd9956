//! The time-domain simulation against independent references: the exact step against
//! a fine integration, a long constant-speed run against the spectral engine, a single bump at a
//! changing speed against an adaptive Runge–Kutta integration of the same equations, a speed
//! ramp against the quasi-stationary spectral estimate, and the front-axle kinematics against
//! closed forms and a fine integration of dx/dt = v(x).
//!
//! Test names start with `time_` (`cargo test -p ridespec --test verify time_`).

use ridespec::model::full_car::outputs;
use ridespec::model::{Formulation, FullCar, LinearModel, OutputRow};
use ridespec::road::synth::{self, Realisation, SynthesisOptions};
use ridespec::road::{Profile, RoadSpectrum};
use ridespec::sim::{default_step, Simulator};
use ridespec::sim::{Drive, QuasiStationary, RoadSampler, RunningRms, SpeedProfile, Stop};
use std::f64::consts::PI;

fn catalogue(car: &FullCar, model: &LinearModel) -> Vec<OutputRow> {
    let q = ridespec::statics::static_equilibrium(model).unwrap();
    outputs::catalogue(car, &q, &[outputs::default_seat()])
}

/// Evaluates an output row from (q, q̇, q̈, u, u̇) directly.
fn eval_row(row: &OutputRow, q: &[f64], qd: &[f64], qdd: &[f64], u: &[f64], ud: &[f64]) -> f64 {
    let d = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    d(&row.dq, q) + d(&row.dv, qd) + d(&row.da, qdd) + d(&row.du, u) + d(&row.du_dot, ud)
}

/// The reference equations `q̈ = M⁻¹(F_k u + F_c u̇ − C q̇ − K q)` in their own coordinates
/// (about static equilibrium: the gravity load balances K δ_st and drops out).
struct Reference {
    m_inv: ridespec::Matrix,
    model: LinearModel,
}

impl Reference {
    fn new(model: &LinearModel) -> Self {
        Reference {
            m_inv: model.mass.inverse("M", "").unwrap(),
            model: model.clone(),
        }
    }
    fn accel(&self, q: &[f64], qd: &[f64], u: &[f64], ud: &[f64]) -> Vec<f64> {
        let md = &self.model;
        let fk = md.input_stiffness.matvec(u);
        let fc = md.input_damping.matvec(ud);
        let kq = md.stiffness.matvec(q);
        let cq = md.damping.matvec(qd);
        let f: Vec<f64> = (0..q.len())
            .map(|i| fk[i] + fc[i] - kq[i] - cq[i])
            .collect();
        self.m_inv.matvec(&f)
    }
}

/// Dormand–Prince 5(4) with step-size control on `s = [q; q̇]`, from `t0` to `t1` exactly.
/// `road(t)` gives (u, u̇). Tolerance per step: `atol + rtol·|s|` in the max norm.
#[allow(clippy::too_many_arguments)]
fn dopri(
    reference: &Reference,
    road: &dyn Fn(f64) -> (Vec<f64>, Vec<f64>),
    s: &mut [f64],
    t0: f64,
    t1: f64,
    h: &mut f64,
    rtol: f64,
    atol: f64,
) {
    let n = s.len() / 2;
    let f = |t: f64, s: &[f64]| -> Vec<f64> {
        let (u, ud) = road(t);
        let a = reference.accel(&s[..n], &s[n..], &u, &ud);
        let mut out = s[n..].to_vec();
        out.extend(a);
        out
    };
    const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
    const A: [[f64; 6]; 7] = [
        [0.0; 6],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
        ],
        [
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
        ],
    ];
    const B5: [f64; 7] = [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
        0.0,
    ];
    const B4: [f64; 7] = [
        5179.0 / 57600.0,
        0.0,
        7571.0 / 16695.0,
        393.0 / 640.0,
        -92097.0 / 339200.0,
        187.0 / 2100.0,
        1.0 / 40.0,
    ];
    let mut t = t0;
    while t < t1 {
        let dt = h.min(t1 - t);
        let mut k: Vec<Vec<f64>> = Vec::with_capacity(7);
        for st in 0..7 {
            let mut y = s.to_vec();
            for (j, kj) in k.iter().enumerate() {
                for i in 0..y.len() {
                    y[i] += dt * A[st][j] * kj[i];
                }
            }
            k.push(f(t + C[st] * dt, &y));
        }
        let mut y5 = s.to_vec();
        let mut err: f64 = 0.0;
        for i in 0..s.len() {
            let (mut d5, mut d4) = (0.0, 0.0);
            for st in 0..7 {
                d5 += B5[st] * k[st][i];
                d4 += B4[st] * k[st][i];
            }
            y5[i] += dt * d5;
            let sc = atol + rtol * s[i].abs().max(y5[i].abs());
            err = err.max((dt * (d5 - d4)).abs() / sc);
        }
        if err <= 1.0 {
            s.copy_from_slice(&y5);
            t += dt;
        }
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        *h = (dt * factor).max(1e-12);
    }
}

/// One exact step of the full car with tyre damping, every catalogue quantity (accelerations,
/// tyre forces with their `u̇` terms, load ratios) against the same quantities computed from a
/// fine RK4 integration of the second-order equations (2000 substeps; RK4's error there is
/// ~(h/2000)⁴, far below the tolerance). Tolerance: 1e-9 of each quantity's scale (the largest
/// of its value and the terms it is the difference of), measured ~1e-12.
#[test]
fn time_one_step_all_quantities_match_rk4() {
    let mut car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
    car.tyre_damping_n_s_per_m = [300.0; 4];
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let rows = catalogue(&car, &model);
    let reference = Reference::new(&model);
    let (n, m) = (7, 4);
    let mut rng = crate::SplitMix(11);
    let mut worst: f64 = 0.0;
    for h in [1e-3, 1e-2] {
        let q0: Vec<f64> = (0..n).map(|_| rng.uniform(-0.02, 0.02)).collect();
        let qd0: Vec<f64> = (0..n).map(|_| rng.uniform(-0.3, 0.3)).collect();
        let u0: Vec<f64> = (0..m).map(|_| rng.uniform(-0.02, 0.02)).collect();
        let u1: Vec<f64> = (0..m).map(|_| rng.uniform(-0.02, 0.02)).collect();
        let mut sim = Simulator::new(&model, h, &rows).unwrap();
        sim.set_initial_state(&q0, &qd0, &u0).unwrap();
        let mut y = vec![0.0; rows.len()];
        sim.step(&u1, &mut y).unwrap();

        let ud: Vec<f64> = (0..m).map(|j| (u1[j] - u0[j]) / h).collect();
        let u_at = |t: f64| -> Vec<f64> { (0..m).map(|j| u0[j] + ud[j] * t).collect() };
        let (mut q, mut qd) = (q0.clone(), qd0.clone());
        let sub = 2000;
        let dt = h / sub as f64;
        for k in 0..sub {
            let t = k as f64 * dt;
            let acc = |t: f64, q: &[f64], qd: &[f64]| reference.accel(q, qd, &u_at(t), &ud);
            let add = |a: &[f64], b: &[f64], s: f64| -> Vec<f64> {
                a.iter().zip(b).map(|(x, y)| x + s * y).collect()
            };
            let (k1q, k1v) = (qd.clone(), acc(t, &q, &qd));
            let (q2, v2) = (add(&q, &k1q, dt / 2.0), add(&qd, &k1v, dt / 2.0));
            let (k2q, k2v) = (v2.clone(), acc(t + dt / 2.0, &q2, &v2));
            let (q3, v3) = (add(&q, &k2q, dt / 2.0), add(&qd, &k2v, dt / 2.0));
            let (k3q, k3v) = (v3.clone(), acc(t + dt / 2.0, &q3, &v3));
            let (q4, v4) = (add(&q, &k3q, dt), add(&qd, &k3v, dt));
            let (k4q, k4v) = (v4.clone(), acc(t + dt, &q4, &v4));
            for i in 0..n {
                q[i] += dt / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
                qd[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
            }
        }
        let qdd = reference.accel(&q, &qd, &u1, &ud);
        for (i, row) in rows.iter().enumerate() {
            let exact = eval_row(row, &q, &qd, &qdd, &u1, &ud);
            // Scale: the largest single term of the row (a tyre force is a small difference of
            // kt·u and kt·z).
            let terms = row
                .dq
                .iter()
                .zip(&q)
                .chain(row.dv.iter().zip(&qd))
                .chain(row.da.iter().zip(&qdd))
                .chain(row.du.iter().zip(&u1))
                .chain(row.du_dot.iter().zip(&ud))
                .map(|(a, b)| (a * b).abs())
                .fold(exact.abs(), f64::max);
            let err = (y[i] - exact).abs() / terms;
            worst = worst.max(err);
            assert!(
                err < 1e-9,
                "h = {h}, {}: {} vs {exact} ({err:e})",
                row.name,
                y[i]
            );
        }
    }
    eprintln!("one step, all quantities vs RK4: worst relative error {worst:.2e}");
}

/// A long constant-speed run over a synthesised class A road reproduces the spectral RMS of
/// every catalogue quantity within 2 %.
///
/// The road is synthesised from the same `RoadSpectrum` the spectral engine integrates
/// (`Realisation::Exact`: auto-spectra exact per line, so a single run is not a random draw),
/// 4000 m at dx = 0.02 m, periodic. At 20 m/s and h = dx/v = 1 ms, after a 10 s settling the RMS
/// is taken over exactly one period (200 s), where the lines are orthogonal. The period must be
/// long: its lines `h/P` sample the steep `n⁻²` spectrum from the band's lower edge, and that
/// sum exceeds the integral by about `Δn/n_min` (a 1000 m profile already gives +4.7 % on the
/// mean square of the road itself, +2.3 % on the wheel RMS; 4000 m gives +1.1 %, +0.6 %). The spectral side is
/// the study engine (FRF on the 2048-point grid, input spectral matrix, trapezoid), which shares
/// nothing with the simulator but the model. Remaining differences: the line sum against the
/// integral (above), and the linear interpolation of the samples (amplitude sinc²(π n dx),
/// ≥ 0.99 in the band).
#[test]
fn time_constant_speed_run_reproduces_spectral_rms_within_2_percent() {
    let car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let rows = catalogue(&car, &model);
    let road = RoadSpectrum::paper_default(car.track_width_m()).unwrap();
    let (dx, v, length) = (0.02, 20.0, 4000.0);
    let opts = SynthesisOptions {
        realisation: Realisation::Exact,
        ..SynthesisOptions::new(length, dx, 6)
    };
    let profile = synth::synthesize(&road, &opts).unwrap();
    let period_s = profile.len() as f64 * dx / v;
    let h = default_step(&model, dx, v).unwrap();
    let settle = 10.0;
    let n_settle = (settle / h).round() as u64;
    let n_period = (period_s / h).round() as u64;
    assert!((n_period as f64 * h - period_s).abs() < 1e-9 * period_s);
    let speed = SpeedProfile::Constant(v);
    let sampler = RoadSampler::new(&model, &profile, true).unwrap();
    let mut drive = Drive::new(
        &model,
        &rows,
        sampler,
        &speed,
        h,
        Stop::Duration((n_settle + n_period) as f64 * h),
    )
    .unwrap();
    let mut sum2 = vec![0.0; rows.len()];
    drive
        .run(|s| {
            if s.index > n_settle {
                for (a, y) in sum2.iter_mut().zip(s.outputs) {
                    *a += y * y;
                }
            }
            true
        })
        .unwrap();
    let spectral = ridespec::sim::spectral_rms(
        &car,
        Formulation::Consistent,
        &road,
        &[outputs::default_seat()],
        &[v],
    )
    .unwrap();
    let mut worst: (f64, &str) = (0.0, "");
    for (i, row) in rows.iter().enumerate() {
        let sim = (sum2[i] / n_period as f64).sqrt();
        let spec = spectral[0][i];
        let rel = (sim - spec).abs() / spec;
        if rel > worst.0 {
            worst = (rel, &row.name);
        }
        assert!(
            rel < 0.02,
            "{}: simulated {sim:e} vs spectral {spec:e} ({:.2} %)",
            row.name,
            100.0 * rel
        );
    }
    eprintln!(
        "constant speed, {} quantities: worst {:.3} % ({})",
        rows.len(),
        100.0 * worst.0,
        worst.1
    );
}

/// A cosine bump under the left wheels while the car accelerates from 8 to 12 m/s: every
/// catalogue quantity of the 7-DoF model through the whole pipeline (speed profile → front-axle
/// position → rear delay → interpolated profile → exact simulator) against a Dormand–Prince
/// integration of the equations of motion with the bump evaluated analytically at the exact
/// positions `x(t) = 8t + 2t²` (front) and `x(t) − L` (rear), rtol 1e-10.
///
/// The simulator sees the bump sampled every 5 mm and interpolated linearly (input error
/// ≤ dx²/8·|u''| ≈ 5 µm on a 30 mm bump) and a chord over each 0.1 ms step at a changing speed
/// (second order in h, ≈ 3e-7 m). Tolerance: 0.5 % of each quantity's peak |y|.
#[test]
fn time_single_bump_at_changing_speed_matches_adaptive_integration() {
    let car = FullCar::paper_ev().with_battery_at(-0.3, 0.2);
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let rows = catalogue(&car, &model);
    let (height, len, x0) = (0.03, 0.6, 2.0);
    let bump = |x: f64| -> (f64, f64) {
        // (u, du/dx)
        if x <= x0 || x >= x0 + len {
            (0.0, 0.0)
        } else {
            let ph = 2.0 * PI * (x - x0) / len;
            (
                0.5 * height * (1.0 - ph.cos()),
                0.5 * height * ph.sin() * 2.0 * PI / len,
            )
        }
    };
    let dx = 0.005;
    let n = (20.0 / dx) as usize + 1;
    let left: Vec<f64> = (0..n).map(|i| bump(i as f64 * dx).0).collect();
    let profile = Profile::two_track(dx, vec![0.0; n], left).unwrap();
    let speed = SpeedProfile::Time {
        time_s: vec![0.0, 1.0],
        speed_mps: vec![8.0, 12.0],
    };
    let h = 1e-4;
    let duration = 1.6;
    let sampler = RoadSampler::new(&model, &profile, false).unwrap();
    let mut drive =
        Drive::new(&model, &rows, sampler, &speed, h, Stop::Duration(duration)).unwrap();
    let every = 10u64;
    let mut sim: Vec<(f64, Vec<f64>)> = Vec::new();
    drive
        .run(|s| {
            if s.index % every == 0 {
                sim.push((s.time_s, s.outputs.to_vec()));
            }
            true
        })
        .unwrap();

    let wheelbase = car.wheelbase_m();
    let x_of = |t: f64| -> (f64, f64) {
        if t <= 1.0 {
            (8.0 * t + 2.0 * t * t, 8.0 + 4.0 * t)
        } else {
            (10.0 + 12.0 * (t - 1.0), 12.0)
        }
    };
    let road = |t: f64| -> (Vec<f64>, Vec<f64>) {
        let (x, v) = x_of(t);
        let (uf, sf) = bump(x);
        let (ur, sr) = bump(x - wheelbase);
        // Corners FR, FL, RR, RL: the bump is on the left track.
        (vec![0.0, uf, 0.0, ur], vec![0.0, sf * v, 0.0, sr * v])
    };
    let reference = Reference::new(&model);
    let mut s = vec![0.0; 14];
    let mut step = 1e-4;
    let mut ref_out: Vec<Vec<f64>> = Vec::new();
    let mut t_prev = 0.0;
    for (t, _) in &sim {
        dopri(
            &reference, &road, &mut s, t_prev, *t, &mut step, 1e-10, 1e-14,
        );
        t_prev = *t;
        let (u, ud) = road(*t);
        let qdd = reference.accel(&s[..7], &s[7..], &u, &ud);
        ref_out.push(
            rows.iter()
                .map(|r| eval_row(r, &s[..7], &s[7..], &qdd, &u, &ud))
                .collect(),
        );
    }
    let mut worst: (f64, &str) = (0.0, "");
    for (i, row) in rows.iter().enumerate() {
        let peak = ref_out.iter().map(|r| r[i].abs()).fold(0.0, f64::max);
        assert!(peak > 0.0, "{} never moves", row.name);
        let err = sim
            .iter()
            .zip(&ref_out)
            .map(|((_, y), r)| (y[i] - r[i]).abs())
            .fold(0.0, f64::max)
            / peak;
        if err > worst.0 {
            worst = (err, &row.name);
        }
        assert!(
            err < 5e-3,
            "{}: max error {:.3} % of peak",
            row.name,
            100.0 * err
        );
    }
    eprintln!(
        "bump at changing speed: worst error {:.4} % of peak ({})",
        100.0 * worst.0,
        worst.1
    );
}

/// Over a speed ramp 10 → 30 m/s in 80 s on a synthesised class A road, the running RMS over a
/// 10 s window (≈ 12 body periods) follows the quasi-stationary spectral estimate at the
/// window-centre speed.
///
/// A window of length W estimates a mean square with a relative scatter of about `1/√(B·W)`
/// for a response of effective bandwidth B: for the wide-band wheel accelerations and tyre
/// forces (B of several Hz) ≈ 10 % on the RMS, for the body accelerations (B ≈ 1 Hz) ≈ 20 %.
/// Stated bands: every window within ±30 % of the estimate for the wheel accelerations and
/// tyre forces, ±45 % for the body accelerations; and, where the scatter averages out, the mean
/// of the window mean squares over the ramp within ±8 % of the mean estimate for all of them.
#[test]
fn time_speed_ramp_running_rms_follows_quasi_stationary_estimate() {
    let car = FullCar::paper_ev().with_battery_at(0.3, 0.0);
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let rows = catalogue(&car, &model);
    let road = RoadSpectrum::paper_default(car.track_width_m()).unwrap();
    let opts = SynthesisOptions {
        realisation: Realisation::Exact,
        ..SynthesisOptions::new(2000.0, 0.05, 31)
    };
    let profile = synth::synthesize(&road, &opts).unwrap();
    let speed = SpeedProfile::Time {
        time_s: vec![0.0, 80.0],
        speed_mps: vec![10.0, 30.0],
    };
    let h = 1e-3;
    let (block, blocks) = (500usize, 20usize); // 0.5 s blocks, 10 s window
    let sampler = RoadSampler::new(&model, &profile, true).unwrap();
    let mut drive = Drive::new(&model, &rows, sampler, &speed, h, Stop::Duration(80.0)).unwrap();
    let mut running = RunningRms::new(rows.len(), block, blocks).unwrap();
    let mut windows: Vec<(f64, Vec<f64>)> = Vec::new();
    drive
        .run(|s| {
            if s.index == 0 {
                return true;
            }
            if let Some(rms) = running.push(s.outputs) {
                // Window (t − W, t]; its centre speed on the linear ramp.
                let centre = s.time_s - 0.5 * (block * blocks) as f64 * h;
                windows.push((10.0 + 0.25 * centre, rms));
            }
            true
        })
        .unwrap();
    let qs = QuasiStationary::new(
        &car,
        Formulation::Consistent,
        &road,
        &[outputs::default_seat()],
        (10.0, 30.0),
        21,
    )
    .unwrap();
    let checked: Vec<(usize, f64)> = rows
        .iter()
        .enumerate()
        .filter_map(|(i, r)| {
            let n = r.name.as_str();
            if n.starts_with("wheel_acc_") || n.starts_with("tyre_force_") {
                Some((i, 0.30))
            } else if ["heave_acc_m_s2", "battery_acc_m_s2", "seat_acc_m_s2"].contains(&n) {
                Some((i, 0.45))
            } else {
                None
            }
        })
        .collect();
    assert_eq!(checked.len(), 11);
    assert!(windows.len() > 100, "{} windows", windows.len());
    let mut worst_window: f64 = 0.0;
    let mut worst_mean: f64 = 0.0;
    for &(i, band) in &checked {
        let (mut ms_sim, mut ms_qs) = (0.0, 0.0);
        for (v, rms) in &windows {
            let est = qs.rms_at(*v).unwrap()[i];
            let ratio = rms[i] / est;
            worst_window = worst_window.max((ratio - 1.0).abs());
            assert!(
                (ratio - 1.0).abs() < band,
                "{} at {v:.1} m/s: running {} vs quasi-stationary {est} (ratio {ratio:.3})",
                rows[i].name,
                rms[i]
            );
            ms_sim += rms[i] * rms[i];
            ms_qs += est * est;
        }
        let mean_ratio = ms_sim / ms_qs;
        worst_mean = worst_mean.max((mean_ratio - 1.0).abs());
        assert!(
            (mean_ratio - 1.0).abs() < 0.08,
            "{}: mean square over the ramp {:.3} of the estimate",
            rows[i].name,
            mean_ratio
        );
    }
    eprintln!(
        "speed ramp: {} windows; worst window deviation {:.1} %, worst ramp-mean deviation {:.2} %",
        windows.len(),
        100.0 * worst_window,
        100.0 * worst_mean
    );
}

/// Front-axle kinematics: a time profile against its closed form, a distance profile against a
/// fine RK4 integration of dx/dt = v(x), and `time_to_distance` against the kinematics.
#[test]
fn time_speed_profile_kinematics() {
    // Time: 0 → 10 m/s in 5 s, hold 5 s, then 10 → 0 in 4 s; x by hand.
    let p = SpeedProfile::Time {
        time_s: vec![0.0, 5.0, 10.0, 14.0],
        speed_mps: vec![0.0, 10.0, 10.0, 0.0],
    };
    let exact = |t: f64| -> f64 {
        if t <= 5.0 {
            t * t
        } else if t <= 10.0 {
            25.0 + 10.0 * (t - 5.0)
        } else if t <= 14.0 {
            let s = t - 10.0;
            75.0 + 10.0 * s - 1.25 * s * s
        } else {
            95.0
        }
    };
    let mut k = p.kinematics();
    for i in 1..=160 {
        let t = i as f64 * 0.1;
        k.advance_to(t);
        assert!((k.distance_m() - exact(t)).abs() < 1e-9, "t = {t}");
    }
    let t50 = p.time_to_distance(50.0).unwrap();
    assert!((exact(t50) - 50.0).abs() < 1e-9);
    assert!(p.time_to_distance(96.0).is_err(), "the car stops at 95 m");

    // Distance: v(x) linear pieces 5 → 20 m/s over 100 m, 20 → 10 over the next 50 m, held.
    let p = SpeedProfile::Distance {
        distance_m: vec![0.0, 100.0, 150.0],
        speed_mps: vec![5.0, 20.0, 10.0],
    };
    let v_of = |x: f64| -> f64 {
        if x <= 100.0 {
            5.0 + 0.15 * x
        } else if x <= 150.0 {
            20.0 - 0.2 * (x - 100.0)
        } else {
            10.0
        }
    };
    let mut k = p.kinematics();
    let (mut x, dt) = (0.0, 1e-4);
    for i in 1..=150_000 {
        // RK4 on dx/dt = v(x).
        let k1 = v_of(x);
        let k2 = v_of(x + 0.5 * dt * k1);
        let k3 = v_of(x + 0.5 * dt * k2);
        let k4 = v_of(x + dt * k3);
        x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        if i % 1000 == 0 {
            let t = i as f64 * dt;
            k.advance_to(t);
            // RK4 crosses the kinks of v(x) with an O(dt) local error: 1e-6 m.
            assert!(
                (k.distance_m() - x).abs() < 1e-6,
                "t = {t}: {} vs {x}",
                k.distance_m()
            );
            assert!((k.speed_mps() - v_of(x)).abs() < 1e-6);
        }
    }
    for d in [50.0, 100.0, 120.0, 200.0] {
        let t = p.time_to_distance(d).unwrap();
        let mut k = p.kinematics();
        k.advance_to(t);
        assert!(
            (k.distance_m() - d).abs() < 1e-9 * d,
            "{d}: {}",
            k.distance_m()
        );
    }
    // A distance profile whose speed falls to zero never gets past that point.
    let stop = SpeedProfile::Distance {
        distance_m: vec![0.0, 40.0],
        speed_mps: vec![10.0, 0.0],
    };
    assert!(stop.time_to_distance(39.0).is_ok());
    assert!(stop.time_to_distance(41.0).is_err());
}
