//! Response quantities: ISO 2631-1 weighted seat values computed in the frequency domain, the
//! spectral statistics of the study, and physical limits of the extra quantities
//! (battery point, suspension travel, tyre deflection and force), including a time-domain check
//! of the dynamic tyre force RMS.

use crate::multisine;
use ridespec::comfort::Weighting;
use ridespec::conventions::Corner;
use ridespec::frf::{FrequencyGrid, Frf};
use ridespec::model::full_car::outputs;
use ridespec::model::{Formulation, FullCar, OutputRow};
use ridespec::sim::Simulator;
use ridespec::statics::static_equilibrium;
use ridespec::study::{PsdSpeeds, Study, StudyResult};
use ridespec::C64;
use std::f64::consts::PI;

/// Trapezoidal weights over the whole grid, written out here.
fn trapezoid(f: &[f64]) -> Vec<f64> {
    let mut w = vec![0.0; f.len()];
    for k in 1..f.len() {
        let half = 0.5 * (f[k] - f[k - 1]);
        w[k - 1] += half;
        w[k] += half;
    }
    w
}

/// The paper study cut to two cases (concentric, front right) with every PSD kept and the
/// given quantities selected.
fn small_study(outputs: &[&str]) -> StudyResult {
    let mut study = Study::paper();
    study.cases.truncate(2);
    study.outputs = Some(outputs.iter().map(|s| s.to_string()).collect());
    study.run(PsdSpeeds::All, &|_| {}).unwrap()
}

#[test]
fn weighted_seat_rms_equals_weighted_psd_integral() {
    let r = small_study(&["roll_acc_rad_s2", "pitch_acc_rad_s2"]);
    let f = &r.freqs_hz;
    let dq = trapezoid(f);
    // √Σ |W(f)|² G_y(f) dq from the study's own unweighted PSD.
    let weighted = |g: &[f64], w: Weighting| -> f64 {
        (0..f.len())
            .map(|k| w.complex(f[k]).norm_sqr() * g[k] * dq[k])
            .sum::<f64>()
            .sqrt()
    };
    let cols = [
        r.column("seat_acc_m_s2").unwrap(),
        r.column("roll_acc_rad_s2").unwrap(),
        r.column("pitch_acc_rad_s2").unwrap(),
    ];
    let wk_max = f
        .iter()
        .map(|&x| Weighting::Wk.magnitude(x))
        .fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for c in &r.cases {
        assert_eq!(c.comfort.len(), r.speeds_mps.len());
        for p in &c.psd {
            let (v, per_q) = (&p.speed_mps, p.rows());
            let row = c.comfort.iter().find(|x| x.speed_mps == *v).unwrap();
            let want = [
                weighted(&per_q[cols[0]], Weighting::Wk),
                weighted(&per_q[cols[1]], Weighting::We),
                weighted(&per_q[cols[2]], Weighting::We),
            ];
            let got = [
                row.seat_acc_wk_m_s2,
                row.roll_acc_we_rad_s2,
                row.pitch_acc_we_rad_s2,
            ];
            for (g, w) in got.iter().zip(&want) {
                let rel = (g - w).abs() / w;
                worst = worst.max(rel);
                assert!(rel < 1e-9, "case {} at {v} m/s: {g} vs {w}", c.number);
            }
            // ISO 2631-1 §8.2.3 seat surface factors: 1, 0.63, 0.4.
            let av = (want[0].powi(2) + (0.63 * want[1]).powi(2) + (0.4 * want[2]).powi(2)).sqrt();
            assert!((row.vibration_total_value_m_s2 - av).abs() <= 1e-9 * av);
            assert_eq!(
                row.category,
                ridespec::comfort::comfort_category(row.vibration_total_value_m_s2)
            );
            // The weighted value is at most max|Wk| times the unweighted RMS.
            let unweighted = (0..f.len())
                .map(|k| per_q[cols[0]][k] * dq[k])
                .sum::<f64>()
                .sqrt();
            assert!(want[0] <= wk_max * unweighted * (1.0 + 1e-12));
        }
    }
    eprintln!("weighted seat RMS: worst relative difference {worst:.2e}");
}

#[test]
fn stats_match_closed_form_moments() {
    let r = small_study(&["tyre_force_fl_n", "tyre_force_rr_n", "wheel_acc_fr_m_s2"]);
    let f = &r.freqs_hz;
    let dq = trapezoid(f);
    let moment =
        |g: &[f64], k: i32| -> f64 { (0..f.len()).map(|i| f[i].powi(k) * g[i] * dq[i]).sum() };
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-9 * b.abs().max(1e-300),
            "{what}: {a} vs {b}"
        );
    };
    for c in &r.cases {
        assert_eq!(c.stats.len(), c.psd.len());
        for (p, (v2, stats)) in c.psd.iter().zip(&c.stats) {
            let (v, per_q) = (&p.speed_mps, p.rows());
            assert_eq!(v, v2);
            for (q, name) in r.quantities.iter().enumerate() {
                let (g, s) = (&per_q[q], &stats[q]);
                let (m0, m1, m2, m4) = (moment(g, 0), moment(g, 1), moment(g, 2), moment(g, 4));
                let what = |x: &str| format!("case {} {v} m/s {name} {x}", c.number);
                close(s.spectral.m0, m0, &what("m0"));
                close(s.spectral.m1, m1, &what("m1"));
                close(s.spectral.m2, m2, &what("m2"));
                close(s.spectral.m4, m4, &what("m4"));
                close(s.spectral.rms, m0.sqrt(), &what("rms"));
                // RMS from the PSD equals the study's RMS (GEMM path).
                let si = r.speeds_mps.iter().position(|x| x == v).unwrap();
                close(s.spectral.rms, c.rms[si][q], &what("rms vs rms table"));
                let nu0 = (m2 / m0).sqrt();
                close(s.spectral.zero_upcrossing_hz, nu0, &what("nu0"));
                close(s.spectral.peak_rate_hz, (m4 / m2).sqrt(), &what("nup"));
                close(
                    s.spectral.irregularity,
                    m2 / (m0 * m4).sqrt(),
                    &what("alpha"),
                );
                close(
                    s.spectral.vanmarcke_q,
                    (1.0 - m1 * m1 / (m0 * m2)).sqrt(),
                    &what("q"),
                );
                // Davenport over one hour: σ(√(2 ln n) + γ/√(2 ln n)), n = ν0·3600 ≫ e here.
                let n = nu0 * 3600.0;
                assert!(n > 100.0, "{}", what("cycles"));
                let u = (2.0 * n.ln()).sqrt();
                close(
                    s.expected_peak,
                    m0.sqrt() * (u + 0.5772156649015329 / u),
                    &what("peak"),
                );
                // Lift-off P(F < −W) = ½ erfc(W/(σ√2)) for tyre forces only.
                let corner = Corner::ALL
                    .iter()
                    .position(|k| *name == format!("tyre_force_{}_n", k.tag()));
                match corner {
                    Some(i) => {
                        let w = c.static_tyre_loads_n[i];
                        let p = 0.5 * puruspe::erfc(w / (m0.sqrt() * 2f64.sqrt()));
                        let got = s.lift_off_probability.expect("lift-off");
                        assert!((got - p).abs() <= 1e-12 + 1e-9 * p, "{}", what("lift-off"));
                    }
                    None => assert!(s.lift_off_probability.is_none(), "{}", what("lift-off")),
                }
                // P(|a| > g) = erfc(g/(σ√2)) for accelerations in m/s² only.
                let unit = &r.units[q];
                match s.prob_abs_exceeds_g {
                    Some(got) => {
                        assert_eq!(unit.symbol(), "m/s²");
                        let p = puruspe::erfc(9.81 / (m0.sqrt() * 2f64.sqrt()));
                        assert!((got - p).abs() <= 1e-12 + 1e-9 * p, "{}", what("P(|a|>g)"));
                    }
                    None => assert_ne!(unit.symbol(), "m/s²", "{}", what("P(|a|>g)")),
                }
            }
        }
    }
}

/// The FRF rows of `rows` for `car` on `grid`.
fn frf_rows(
    car: &FullCar,
    grid: &FrequencyGrid,
    rows: &[OutputRow],
) -> Vec<ridespec::frf::OutputFrf> {
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let frf = Frf::compute(&model, grid).unwrap();
    rows.iter().map(|r| frf.output(r).unwrap()).collect()
}

#[test]
fn battery_point_equals_heave_when_concentric() {
    for car in [FullCar::paper_ev(), crate::asymmetric_car()] {
        let car = car.with_battery_at(0.0, 0.0);
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let q = static_equilibrium(&model).unwrap();
        let all = outputs::catalogue(&car, &q, &[]);
        let pick = |n: &str| all.iter().find(|r| r.name == n).unwrap().clone();
        let rows = [
            pick("battery_m"),
            pick("heave_m"),
            pick("battery_acc_m_s2"),
            pick("heave_acc_m_s2"),
        ];
        let grid = FrequencyGrid::new(0.01, 200.0, 512, Default::default()).unwrap();
        let h = frf_rows(&car, &grid, &rows);
        for pair in [(0, 1), (2, 3)] {
            for k in 0..grid.len() {
                for (a, b) in h[pair.0].at(k).iter().zip(h[pair.1].at(k)) {
                    assert!(
                        (a - b).norm() <= 1e-12 * b.norm().max(1e-300),
                        "{k}: {a} vs {b}"
                    );
                }
            }
        }
    }
}

/// A wheel on a fixed body: `z_i/u_i = kt/(ks + kt − m ω² + jω(cs))` (tyre damping zero).
fn wheel_on_fixed_body(car: &FullCar, i: usize, f: f64) -> C64 {
    let w = 2.0 * PI * f;
    let kt = car.tyre_stiffness_n_per_m[i];
    C64::new(kt, 0.0)
        / C64::new(
            car.spring_n_per_m[i] + kt - car.wheel_mass_kg[i] * w * w,
            w * car.damper_n_s_per_m[i],
        )
}

#[test]
fn suspension_and_tyre_deflection_limits_at_200_hz() {
    // Far above wheel hop (10.5 Hz) the body stands still and each wheel barely follows its own
    // input (|z_i/u_i| ≈ kt/(m ω²) ≈ 2.5·10⁻³ at 200 Hz). So tyre deflection z_i − u_i → −u_i
    // (|h_ii| → 1, h_ij → 0) and suspension travel t_i·q_body − z_i → −z_i, i.e. the wheel on a
    // fixed body. Note: suspension travel itself → 0 here, not → the road input; it is the tyre
    // deflection that follows the road.
    let car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
    let f = 200.0;
    let grid = FrequencyGrid::from_values(vec![f]).unwrap();
    let mut worst_tyre: f64 = 0.0;
    let mut worst_susp: f64 = 0.0;
    for c in Corner::ALL {
        let i = c.index();
        let rows = [
            outputs::tyre_deflection(c),
            outputs::suspension_deflection(&car, c),
        ];
        let h = frf_rows(&car, &grid, &rows);
        let (tyre, susp) = (h[0].at(0), h[1].at(0));
        let z = wheel_on_fixed_body(&car, i, f);
        for j in 0..4 {
            if j == i {
                // Tyre: |h_ii + 1| = |z_i/u_i| ≤ 3·10⁻³.
                let e = (tyre[j] + 1.0).norm();
                worst_tyre = worst_tyre.max(e);
                assert!(e < 3e-3, "{}: tyre deflection {}", c.tag(), tyre[j]);
                // Suspension: −z_i/u_i of the fixed-body wheel within 1 %.
                let e = (susp[j] + z).norm() / z.norm();
                worst_susp = worst_susp.max(e);
                assert!(e < 0.01, "{}: suspension {} vs {}", c.tag(), susp[j], -z);
            } else {
                // Cross terms go through the body: below 10⁻⁵ of a unit input.
                assert!(tyre[j].norm() < 1e-5, "{} from {j}: {}", c.tag(), tyre[j]);
                assert!(susp[j].norm() < 1e-5, "{} from {j}: {}", c.tag(), susp[j]);
            }
        }
    }
    eprintln!(
        "200 Hz: tyre deflection |h_ii + 1| ≤ {worst_tyre:.2e}; suspension vs fixed-body wheel {worst_susp:.2e}"
    );
}

#[test]
fn tyre_force_tends_to_kt_times_road_above_wheel_hop() {
    // At 100 Hz the wheel hardly moves, so F = kt (u − z) → kt·u: within 1.2 % of kt
    // (|z/u| ≈ kt/(m ω²) ≈ 1.0 %), and within 0.1 % of kt·(1 − z/u) with the fixed-body wheel.
    let car = FullCar::paper_ev().with_battery_at(-0.3, 0.2);
    let f = 100.0;
    let grid = FrequencyGrid::from_values(vec![f]).unwrap();
    let mut worst: f64 = 0.0;
    let mut worst_refined: f64 = 0.0;
    for c in Corner::ALL {
        let i = c.index();
        let kt = car.tyre_stiffness_n_per_m[i];
        let h = frf_rows(&car, &grid, &[outputs::tyre_force(&car, c)]);
        let row = h[0].at(0);
        for j in 0..4 {
            if j == i {
                let e = (row[j] - kt).norm() / kt;
                worst = worst.max(e);
                assert!(e < 0.012, "{}: {} vs kt = {kt}", c.tag(), row[j]);
                let refined = kt * (1.0 - wheel_on_fixed_body(&car, i, f));
                let e = (row[j] - refined).norm() / refined.norm();
                worst_refined = worst_refined.max(e);
                assert!(e < 1e-3, "{}: {} vs {refined}", c.tag(), row[j]);
            } else {
                assert!(
                    row[j].norm() < 1e-4 * kt,
                    "{} from {j}: {}",
                    c.tag(),
                    row[j]
                );
            }
        }
    }
    eprintln!(
        "100 Hz tyre force: |h/kt − 1| ≤ {worst:.2e}, vs fixed-body wheel {worst_refined:.2e}"
    );
}

// ---- time-domain check of the dynamic tyre force (the shared multi-sine road) ----

#[test]
fn tyre_force_rms_matches_multisine_simulation_within_one_percent() {
    // Same set-up as the multi-sine check of docs/conventions.md#verification: Δf = 0.05 Hz, lines
    // to 15 Hz (wheel hop at 10.5 Hz inside), h = 1 ms. Eccentric paper car at two speeds, and the
    // asymmetric car (which has tyre damping, so the force has a rate term) at one.
    let (df, k_max, h) = (0.05, 300, 1e-3);
    let runs = [
        (FullCar::paper_ev().with_battery_at(0.3, -0.2), 10.0, 1),
        (FullCar::paper_ev().with_battery_at(0.3, -0.2), 27.0, 2),
        (crate::asymmetric_car(), 18.0, 3),
    ];
    let mut worst: f64 = 0.0;
    for (car, speed, seed) in runs {
        let mut rows: Vec<OutputRow> = Corner::ALL
            .iter()
            .map(|&c| outputs::tyre_force(&car, c))
            .collect();
        rows.extend(
            Corner::ALL
                .iter()
                .map(|&c| outputs::suspension_deflection(&car, c)),
        );
        let (freqs, amps) = multisine::road(speed, df, k_max, seed);
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let spec =
            multisine::spectral_rms(&model, Formulation::Consistent, speed, &freqs, &amps, &rows);
        let sim =
            multisine::simulated_rms(&model, car.wheelbase_m(), speed, &freqs, &amps, h, &rows);
        for (i, r) in rows.iter().enumerate() {
            let rel = (spec[i] - sim[i]).abs() / sim[i];
            worst = worst.max(rel);
            assert!(
                rel < 0.01,
                "{speed} m/s {}: spectral {} vs simulated {} ({:.3} %)",
                r.name,
                spec[i],
                sim[i],
                100.0 * rel
            );
        }
    }
    eprintln!("tyre force / suspension travel multi-sine check: worst relative RMS difference {worst:.2e}");
}

// ---- exceedance probability against a Monte Carlo count over simulated multi-sine roads ----

/// One period (`n` samples, `t_j = j·T/n`) of `r(t) = Σ_k Re(A_k e^{j2πk t/T})`, k = 1..K, by one
/// inverse real FFT (realfft's inverse is `Σ_k Y_k e^{+j2πkj/n}` over the Hermitian spectrum,
/// so `Y_k = A_k/2`).
fn periodic_series(amps: &[C64], n: usize) -> Vec<f64> {
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let ifft = planner.plan_fft_inverse(n);
    let mut spec = ifft.make_input_vec();
    assert!(amps.len() < n / 2);
    for (k, a) in amps.iter().enumerate() {
        spec[k + 1] = 0.5 * a;
    }
    let mut out = ifft.make_output_vec();
    ifft.process(&mut spec, &mut out).unwrap();
    out
}

#[test]
fn exceedance_probability_matches_monte_carlo_count_over_simulated_roads() {
    // Road: random-phase multi-sine, Δf = 0.01 Hz (period T = 100 s), 10 000 lines to 100 Hz,
    // ISO 8608 class A with isotropic coherence, at 20 m/s; several seeds, each one independent
    // realisation. With this many lines the response is Gaussian to good accuracy. The road is
    // synthesised by inverse FFT on n = 2¹⁷ samples per period (h = T/n ≈ 0.76 ms; the hold's
    // sinc² is 0.98 at 100 Hz, where neither quantity has any power to speak of, and the RMS
    // check below bounds the effect). Warm-up: the last 20 s of the period (body transients
    // decay as e^{−1.5 t}), then one full period is counted.
    //
    // Tolerance. For a stationary Gaussian y and the even indicator I = 1{|y| > a}, the Hermite
    // expansion gives |Cov(I(0), I(τ))| ≤ p(1 − p)·ρ(τ)², and ∫ρ² dτ = ∫G² df / (2σ⁴) = 1/(2B_s)
    // with the statistical bandwidth B_s = (∫G df)²/∫G² df. So the sample fraction p̂ over a
    // record of length T has Var p̂ ≤ p(1 − p)/N_eff with N_eff = 2·B_s·T. For a line spectrum
    // over one period (G = P_k/Δf, T = 1/Δf) that is N_eff = 2(ΣP_k)²/ΣP_k² per seed. We require
    // |p̂ − p| ≤ 4·√(p(1 − p)/N_eff), and that this tolerance is below p/3, so the check is not
    // trivially met.
    let car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let q_st = static_equilibrium(&model).unwrap();
    let all = outputs::catalogue(&car, &q_st, &[]);
    let names = ["battery_acc_m_s2", "tyre_force_fr_n"];
    let rows: Vec<OutputRow> = names
        .iter()
        .map(|n| all.iter().find(|r| r.name == *n).unwrap().clone())
        .collect();
    let (speed, df, k_max, n) = (20.0, 0.01, 10_000, 1usize << 17);
    let h = 1.0 / (df * n as f64);
    let warm = (20.0 / h).round() as usize;
    let delay = car.wheelbase_m() / speed;
    let levels = [1.0, 2.0];
    // 16 seeds, 1 600 s of driving: N_eff ≈ 8 400 for the battery acceleration (B_s ≈ 2.6 Hz)
    // and 54 000 for the tyre force (B_s ≈ 17 Hz); the 2σ tolerances are 0.009 and 0.004.
    let seeds = 11u64..27;
    // Per quantity: N_eff and, per level, the count of samples above it.
    let mut n_eff = [0.0; 2];
    let mut counts = [[0usize; 2]; 2];
    let mut total = 0usize;
    // Σ over seeds of the predicted P(|y| > c·σ_seed), σ_seed from the spectral engine.
    let mut predicted = [[0.0; 2]; 2];
    let mut n_seeds = 0usize;
    for seed in seeds {
        let (freqs, amps) = multisine::road(speed, df, k_max, seed);
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let powers =
            multisine::line_powers(&model, Formulation::Consistent, speed, &freqs, &amps, &rows);
        let sigma: Vec<f64> = powers
            .iter()
            .map(|p| p.iter().sum::<f64>().sqrt())
            .collect();
        for (ne, p) in n_eff.iter_mut().zip(&powers) {
            let s1: f64 = p.iter().sum();
            let s2: f64 = p.iter().map(|x| x * x).sum();
            *ne += 2.0 * s1 * s1 / s2;
        }
        let rear = |x: C64, f: f64| x * C64::from_polar(1.0, -2.0 * PI * f * delay);
        let series = [
            periodic_series(&amps.iter().map(|a| a.0).collect::<Vec<_>>(), n),
            periodic_series(&amps.iter().map(|a| a.1).collect::<Vec<_>>(), n),
            periodic_series(
                &amps
                    .iter()
                    .zip(&freqs)
                    .map(|(a, &f)| rear(a.0, f))
                    .collect::<Vec<_>>(),
                n,
            ),
            periodic_series(
                &amps
                    .iter()
                    .zip(&freqs)
                    .map(|(a, &f)| rear(a.1, f))
                    .collect::<Vec<_>>(),
                n,
            ),
        ];
        let u = |j: usize| -> [f64; 4] {
            let j = j % n;
            [series[0][j], series[1][j], series[2][j], series[3][j]]
        };
        let mut sim = Simulator::new(&model, h, &rows).unwrap();
        let start = n - warm;
        sim.set_initial_quasi_static(&u(start)).unwrap();
        let mut y = [0.0; 2];
        let mut sum_sq = [0.0; 2];
        for j in start + 1..=n + n {
            sim.step(&u(j), &mut y).unwrap();
            if j > n {
                for q in 0..2 {
                    sum_sq[q] += y[q] * y[q];
                    for (l, &c) in levels.iter().enumerate() {
                        if y[q].abs() > c * sigma[q] {
                            counts[q][l] += 1;
                        }
                    }
                }
            }
        }
        total += n;
        n_seeds += 1;
        for q in 0..2 {
            for (l, &c) in levels.iter().enumerate() {
                predicted[q][l] += ridespec::stats::prob_abs_exceeds(sigma[q], c * sigma[q]);
            }
        }
        // The simulated RMS over the period is the spectral σ (Parseval), to the hold's error.
        for q in 0..2 {
            let rms = (sum_sq[q] / n as f64).sqrt();
            let rel = (rms - sigma[q]).abs() / sigma[q];
            assert!(
                rel < 0.01,
                "seed {seed} {}: RMS {rms} vs σ {}",
                names[q],
                sigma[q]
            );
        }
    }
    for q in 0..2 {
        for (l, &c) in levels.iter().enumerate() {
            // a = c·σ of each realisation: every seed predicts erfc(c/√2); the mean is that.
            let p = predicted[q][l] / n_seeds as f64;
            let p_hat = counts[q][l] as f64 / total as f64;
            let tol = 4.0 * (p * (1.0 - p) / n_eff[q]).sqrt();
            eprintln!(
                "{} |y| > {c}σ: count {p_hat:.5} vs erfc {p:.5} (N_eff {:.0}, tolerance {tol:.5})",
                names[q], n_eff[q]
            );
            assert!(tol < p / 3.0, "{}: tolerance {tol} too loose", names[q]);
            assert!(
                (p_hat - p).abs() <= tol,
                "{} at {c}σ: {p_hat} vs {p} (tolerance {tol})",
                names[q]
            );
        }
    }
}

// ---- rows computed as multiples of other rows ----

/// `OutputRow::proportional_to` finds the pairs it should in the catalogue (velocity and
/// acceleration of every displacement, tyre force and load ratio of the tyre deflection when
/// there is no tyre damping), and whenever it claims `h_a = s·(jω)^p·h_b` the two FRFs computed
/// independently by `Frf::output` agree with it at every grid frequency.
#[test]
fn proportional_rows_are_proportional_frfs() {
    for car in [
        FullCar::paper_ev().with_battery_at(0.3, -0.2),
        crate::asymmetric_car(),
    ] {
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let q = static_equilibrium(&model).unwrap();
        let rows = outputs::catalogue(&car, &q, &[outputs::default_seat()]);
        let grid = FrequencyGrid::new(0.05, 150.0, 120, ridespec::frf::Spacing::Log).unwrap();
        let frf = Frf::compute(&model, &grid).unwrap();
        let h: Vec<_> = rows.iter().map(|r| frf.output(r).unwrap()).collect();
        let mut found = Vec::new();
        for (a, ra) in rows.iter().enumerate() {
            for (b, rb) in rows.iter().enumerate() {
                let Some((s, p)) = ra.proportional_to(rb) else {
                    continue;
                };
                found.push((ra.name.clone(), rb.name.clone(), p));
                for (k, &f) in grid.freqs_hz().iter().enumerate() {
                    let jw = C64::new(0.0, 2.0 * PI * f);
                    let factor = jw.powu(p) * s;
                    for (x, y) in h[a].at(k).iter().zip(h[b].at(k)) {
                        let want = factor * y;
                        assert!(
                            (x - want).norm() <= 1e-9 * (x.norm() + want.norm()) + 1e-300,
                            "{} vs {}·(jω)^{p}·{} at {f} Hz",
                            ra.name,
                            s,
                            rb.name
                        );
                    }
                }
            }
        }
        let has = |a: &str, b: &str, p: u32| found.iter().any(|x| x.0 == a && x.1 == b && x.2 == p);
        for dof in ["heave", "battery", "seat"] {
            let (d, v, acc) = match dof {
                "heave" => ("heave_m", "heave_vel_m_s", "heave_acc_m_s2"),
                "battery" => ("battery_m", "battery_vel_m_s", "battery_acc_m_s2"),
                _ => ("seat_m", "seat_vel_m_s", "seat_acc_m_s2"),
            };
            assert!(
                has(v, d, 1) && has(acc, d, 2) && has(acc, v, 1),
                "{dof}: {found:?}"
            );
        }
        assert!(has("roll_acc_rad_s2", "roll_rad", 2));
        assert!(has("wheel_acc_fl_m_s2", "wheel_fl_m", 2));
        let tyre_damped = car.tyre_damping_n_s_per_m.iter().any(|&c| c != 0.0);
        assert_eq!(
            has("tyre_force_rr_n", "tyre_deflection_rr_m", 0),
            !tyre_damped,
            "{found:?}"
        );
        assert!(has("tyre_load_ratio_rr", "tyre_force_rr_n", 0));
        // Different motions are not multiples of each other.
        assert!(!has("heave_m", "roll_rad", 0));
        assert!(!has("suspension_fr_m", "heave_m", 0));
        assert!(!has("heave_m", "heave_acc_m_s2", 0));
    }
}

/// The study computes most rows as scaled copies of others (see `RowPlan` in `study.rs`). Every
/// quantity's PSD and RMS from a study with all of them must still equal the literal quadratic
/// form `h·G_uu·hᴴ` of docs/conventions.md#input-matrix with that quantity's own FRF, and the
/// weighted comfort values `√Σ|W|²·G·Δf` of their own unweighted FRFs.
#[test]
fn study_with_every_quantity_matches_literal_form() {
    let mut study = Study::paper();
    study.cases = vec![study.cases[1].clone(), study.cases[5].clone()];
    study.speeds_mps = vec![4.0, 19.0, 33.0];
    study.report_speeds_mps = study.speeds_mps.clone();
    study.outputs = None;
    let r = study.run(PsdSpeeds::All, &|_| {}).unwrap();
    let f = &r.freqs_hz;
    let dq = trapezoid(f);
    let mut worst: f64 = 0.0;
    for c in &r.cases {
        let car = study.vehicle.with_battery_at(c.case.e_m, c.case.f_m);
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let q = static_equilibrium(&model).unwrap();
        let rows = outputs::catalogue(&car, &q, &study.points);
        assert_eq!(rows.len(), r.quantities.len());
        let grid = study.grid.build().unwrap();
        let frf = Frf::compute(&model, &grid).unwrap();
        for (s, p) in c.psd.iter().enumerate() {
            let (v, per_q) = (&p.speed_mps, p.rows());
            let spectra: Vec<_> = f.iter().map(|&x| study.road.temporal(x, *v)).collect();
            let literal = |row: &OutputRow| -> (Vec<f64>, Vec<f64>) {
                let h = frf.output(row).unwrap();
                (0..f.len())
                    .map(|k| {
                        let g = crate::spectral::spec_guu(&spectra[k], f[k], *v, car.wheelbase_m());
                        (
                            crate::spectral::quadratic_form(h.at(k), &g).re,
                            crate::spectral::form_scale(h.at(k), &g),
                        )
                    })
                    .unzip()
            };
            for (i, row) in rows.iter().enumerate() {
                assert_eq!(row.name, r.quantities[i]);
                let (want, scale) = literal(row);
                let ms: f64 = want.iter().zip(&dq).map(|(g, w)| g * w).sum();
                let ms_scale: f64 = scale.iter().zip(&dq).map(|(g, w)| g * w).sum();
                for k in 0..f.len() {
                    assert!(
                        (per_q[i][k] - want[k]).abs() <= 1e-10 * scale[k] + 1e-300,
                        "{} at {v} m/s, {} Hz: {} vs {}",
                        row.name,
                        f[k],
                        per_q[i][k],
                        want[k]
                    );
                }
                // The statistics (moments of derived rows come from their base's) against the
                // moments of this quantity's own PSD.
                let own = ridespec::stats::spectral_stats(&per_q[i], f, &dq);
                let got = &c.stats[s].1[i].spectral;
                for (name, g, w) in [
                    ("m0", got.m0, own.m0),
                    ("m1", got.m1, own.m1),
                    ("m2", got.m2, own.m2),
                    ("m4", got.m4, own.m4),
                ] {
                    assert!(
                        (g - w).abs() <= 1e-9 * w.abs() + 1e-300,
                        "{} at {v} m/s: {name} {g} vs {w}",
                        row.name
                    );
                }
                let rms = c.rms[s][i];
                assert!(
                    (rms * rms - ms).abs() <= 1e-10 * ms_scale,
                    "{} at {v} m/s: RMS {rms} vs {}",
                    row.name,
                    ms.sqrt()
                );
                if ms > 0.0 {
                    worst = worst.max((rms - ms.sqrt()).abs() / ms.sqrt());
                }
            }
            // The comfort rows from their own unweighted FRFs.
            let seat = outputs::body_point_motion(&study.seat_point()).swap_remove(2);
            let rates = outputs::body_rates();
            let by_name = |n: &str| rates.iter().find(|r| r.name == n).unwrap().clone();
            let parts = [
                (seat, Weighting::Wk),
                (by_name("roll_acc_rad_s2"), Weighting::We),
                (by_name("pitch_acc_rad_s2"), Weighting::We),
            ];
            let want: Vec<f64> = parts
                .iter()
                .map(|(row, w)| {
                    let (g, _) = literal(row);
                    (0..f.len())
                        .map(|k| w.complex(f[k]).norm_sqr() * g[k] * dq[k])
                        .sum::<f64>()
                        .sqrt()
                })
                .collect();
            let got = c.comfort.iter().find(|x| x.speed_mps == *v).unwrap();
            for (g, w) in [
                got.seat_acc_wk_m_s2,
                got.roll_acc_we_rad_s2,
                got.pitch_acc_we_rad_s2,
            ]
            .iter()
            .zip(&want)
            {
                assert!((g - w).abs() <= 1e-9 * w, "comfort {g} vs {w}");
            }
        }
    }
    eprintln!("every quantity against the literal form: worst relative RMS difference {worst:.2e}");
}
