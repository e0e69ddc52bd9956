//! Spectral fatigue against rainflow counting of long histories from the exact time-domain
//! simulator: the paper car on a synthesised road, the dynamic tyre forces rainflow-counted
//! (ASTM E1049) and summed by Miner's rule, against `Study::fatigue` from the same model's
//! response PSDs.
//!
//! Test names start with `fatigue_` (`cargo test -p ridespec --test verify fatigue_`).

use ridespec::fatigue::{miner_damage, FatigueSpec, Method, RainflowCounter, SnCurve};
use ridespec::model::full_car::outputs;
use ridespec::model::{Formulation, FullCar};
use ridespec::road::synth::{self, Realisation, SynthesisOptions};
use ridespec::road::RoadSpectrum;
use ridespec::sim::{default_step, Drive, RoadSampler, SpeedProfile, Stop};
use ridespec::study::{Case, Study};

/// Rainflow damage rates (1/s) of the four dynamic tyre forces over one period of a periodic
/// road synthesised with `seed`, after a settling time, at speed `v`.
fn rainflow_rates(
    car: &FullCar,
    road: &RoadSpectrum,
    v: f64,
    length_m: f64,
    seed: u64,
    curves: &[SnCurve],
) -> Vec<Vec<f64>> {
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let rows: Vec<_> = ridespec::conventions::Corner::ALL
        .iter()
        .map(|&c| outputs::tyre_force(car, c))
        .collect();
    let dx = 0.02;
    let opts = SynthesisOptions {
        realisation: Realisation::Exact,
        ..SynthesisOptions::new(length_m, dx, seed)
    };
    let profile = synth::synthesize(road, &opts).unwrap();
    let period_s = profile.len() as f64 * dx / v;
    let h = default_step(&model, dx, v).unwrap();
    let n_settle = (10.0 / h).round() as u64;
    let n_period = (period_s / h).round() as u64;
    let sampler = RoadSampler::new(&model, &profile, true).unwrap();
    let speed = SpeedProfile::Constant(v);
    let stop = Stop::Duration((n_settle + n_period) as f64 * h);
    let mut drive = Drive::new(&model, &rows, sampler, &speed, h, stop).unwrap();
    let mut counters = vec![RainflowCounter::new(); rows.len()];
    drive
        .run(|s| {
            if s.index > n_settle {
                for (c, &y) in counters.iter_mut().zip(s.outputs) {
                    c.push(y).unwrap();
                }
            }
            true
        })
        .unwrap();
    let duration = n_period as f64 * h;
    counters
        .into_iter()
        .map(|c| {
            let cycles = c.finish();
            curves
                .iter()
                .map(|sn| miner_damage(&cycles, sn) / duration)
                .collect()
        })
        .collect()
}

/// Dirlik and Tovo–Benasciutti against rainflow counts of simulated tyre forces; narrow-band
/// as the upper bound (Rychlik 1993).
///
/// The paper car (battery front right) at 20 m/s on the paper's class A road, isotropic
/// coherence, synthesised 2000 m at dx = 0.02 m with exact line amplitudes and random phases
/// (so each run's response spectrum is the spectral engine's, and only the cycle sequence is
/// random), driven by the exact simulator (h = 1 ms) for one period (100 s) after 10 s of
/// settling, for 6 seeds. Each dynamic tyre force is rainflow-counted and Miner-summed with
/// k = 3 and k = 5. The spectral side is `Study::fatigue` of a one-case, one-speed study on the
/// default 2048-point grid: it shares the model with the simulation and nothing else.
///
/// The bound: the rainflow damage rate of one run is a random variable; its mean over the
/// n = 6 seeds has the standard error `s/√n` (s the sample standard deviation over the seeds,
/// 0.3–2 % of the mean here). A method passes when it is within `3·s/√n` of the mean plus its
/// own approximation error: the spectral methods are fits to rainflow statistics, not exact;
/// this test allows 10 % for Dirlik and Tovo–Benasciutti 2005 and 20 % for the α0.75 weight.
/// The narrow-band damage, an upper bound, must exceed the mean less `3·s/√n`. Measured
/// (printed with `--nocapture`): narrow-band +21…+29 %, Dirlik −4.5…+0.8 %, Tovo–Benasciutti
/// −8.6…−0.7 %, the α0.75 weight −16…−7 %.
#[test]
fn fatigue_spectral_methods_match_rainflow_of_simulated_tyre_forces() {
    let car = FullCar::paper_ev();
    let road = RoadSpectrum::paper_default(car.track_width_m()).unwrap();
    let v = 20.0;
    let ks = [3.0, 5.0];
    let curves: Vec<SnCurve> = ks.iter().map(|&k| SnCurve::new(k, 1.0).unwrap()).collect();

    // The spectral side: the study door on a one-case, one-speed study of the same car.
    let mut study = Study::paper();
    study.vehicle = car.clone();
    study.cases = vec![Case {
        name: "front right".into(),
        e_m: 0.3,
        f_m: -0.2,
    }];
    study.speeds_mps = vec![v];
    study.report_speeds_mps = vec![v];
    let spectral: Vec<_> = curves
        .iter()
        .map(|&sn| {
            let spec = FatigueSpec {
                default_curve: Some(sn),
                ..FatigueSpec::default()
            };
            study.fatigue(&spec).unwrap()
        })
        .collect();
    let names = &spectral[0].quantities;
    assert_eq!(
        names,
        &[
            "tyre_force_fr_n",
            "tyre_force_fl_n",
            "tyre_force_rr_n",
            "tyre_force_rl_n"
        ]
    );

    let case_car = car.with_battery_at(0.3, -0.2);
    let seeds = [11, 12, 13, 14, 15, 16];
    let runs: Vec<Vec<Vec<f64>>> = seeds
        .iter()
        .map(|&s| rainflow_rates(&case_car, &road, v, 2000.0, s, &curves))
        .collect();
    let n = seeds.len() as f64;
    for (q, name) in names.iter().enumerate() {
        for (j, &k) in ks.iter().enumerate() {
            let xs: Vec<f64> = runs.iter().map(|r| r[q][j]).collect();
            let mean = xs.iter().sum::<f64>() / n;
            let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
            let se = (var / n).sqrt();
            let at = |m: Method| {
                let f = &spectral[j];
                let col = f.methods.iter().position(|&x| x == m).unwrap();
                f.cases[0].damage_rate_per_s[q][0][col]
            };
            let nb = at(Method::NarrowBand);
            eprintln!(
                "{name} k {k}: rainflow {mean:.4e} ± {:.1} % (s.e.); narrow-band {:+.1} %, \
                 Dirlik {:+.1} %, TB {:+.1} %, TB α0.75 {:+.1} %",
                100.0 * se / mean,
                100.0 * (nb / mean - 1.0),
                100.0 * (at(Method::Dirlik) / mean - 1.0),
                100.0 * (at(Method::TovoBenasciutti) / mean - 1.0),
                100.0 * (at(Method::TovoBenasciuttiAlpha075) / mean - 1.0),
            );
            assert!(se < 0.1 * mean, "{name} k {k}: scatter too large to test");
            assert!(
                nb > mean - 3.0 * se,
                "{name} k {k}: narrow-band {nb} < {mean}"
            );
            for (m, tolerance) in [
                (Method::Dirlik, 0.10),
                (Method::TovoBenasciutti, 0.10),
                (Method::TovoBenasciuttiAlpha075, 0.20),
            ] {
                let d = at(m);
                let bound = 3.0 * se + tolerance * mean;
                assert!(
                    (d - mean).abs() < bound,
                    "{name} k {k} {m}: {d:e} vs rainflow {mean:e} ± {bound:e}"
                );
            }
        }
    }
}
