//! The fatigue numerics against closed forms, the ASTM E1049 example, quadrature of the
//! densities the methods stand for, and their narrow-band limit.

use super::*;
use crate::error::Error;

/// Composite Simpson's rule of `f` over [a, b] with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for j in 1..n {
        let x = a + j as f64 * h;
        s += if j % 2 == 1 { 4.0 } else { 2.0 } * f(x);
    }
    s * h / 3.0
}

/// White noise of level `g` between `f1` and `f2` on a linear grid of `n` points.
fn band(g: f64, f1: f64, f2: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let freqs: Vec<f64> = (0..n)
        .map(|j| f1 + (f2 - f1) * j as f64 / (n - 1) as f64)
        .collect();
    (vec![g; n], freqs)
}

/// The PSD of a single-degree-of-freedom oscillator (natural frequency `fn_hz`, damping ratio
/// `zeta`) under white noise of level `g`, on a log grid of `n` points over 0.1–200 Hz.
fn oscillator(fn_hz: f64, zeta: f64, g: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let (lo, hi) = (0.1_f64.ln(), 200_f64.ln());
    let freqs: Vec<f64> = (0..n)
        .map(|j| (lo + (hi - lo) * j as f64 / (n - 1) as f64).exp())
        .collect();
    let psd = freqs
        .iter()
        .map(|&f| {
            let r = f / fn_hz;
            g / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2))
        })
        .collect();
    (psd, freqs)
}

/// Two oscillators' responses added (independent): a bimodal, broad-band spectrum.
fn bimodal(n: usize) -> (Vec<f64>, Vec<f64>) {
    let (a, freqs) = oscillator(1.2, 0.25, 1.0, n);
    let (b, _) = oscillator(11.0, 0.3, 0.02, n);
    (a.iter().zip(&b).map(|(x, y)| x + y).collect(), freqs)
}

/// ASTM E1049-85 §5.4.4, Fig. 6: the history −2, 1, −3, 5, −1, 3, −4, 4, −2 counts as the
/// standard's table: ranges 3 (½), 4 (1½), 6 (½), 8 (1), 9 (½), cycle by cycle with their means
/// in the order the procedure counts them.
#[test]
fn rainflow_reproduces_the_astm_e1049_example() {
    let history = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];
    let cycles = rainflow(&history).unwrap();
    let want = [
        (3.0, -0.5, 0.5),
        (4.0, -1.0, 0.5),
        (4.0, 1.0, 1.0),
        (8.0, 1.0, 0.5),
        (9.0, 0.5, 0.5),
        (8.0, 0.0, 0.5),
        (6.0, 1.0, 0.5),
    ];
    let got: Vec<(f64, f64, f64)> = cycles.iter().map(|c| (c.range, c.mean, c.count)).collect();
    assert_eq!(got, want);
    // The table of the standard: counts per range.
    let mut table: Vec<(f64, f64)> = Vec::new();
    for c in &cycles {
        match table.iter_mut().find(|(r, _)| *r == c.range) {
            Some(e) => e.1 += c.count,
            None => table.push((c.range, c.count)),
        }
    }
    table.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(
        table,
        [(3.0, 0.5), (4.0, 1.5), (6.0, 0.5), (8.0, 1.0), (9.0, 0.5)]
    );
}

/// The same history sampled finely (linear ramps between the turning points, with plateaus)
/// counts the same cycles: turning points are found from the samples.
#[test]
fn rainflow_finds_turning_points_in_sampled_histories() {
    let points = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];
    let mut history = Vec::new();
    for w in points.windows(2) {
        for j in 0..10 {
            history.push(w[0] + (w[1] - w[0]) * j as f64 / 10.0);
        }
        history.push(w[1]); // a plateau of two equal samples at each turning point
    }
    history.push(-2.0);
    let a = rainflow(&points).unwrap();
    let b = rainflow(&history).unwrap();
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!((x.range - y.range).abs() < 1e-12 && (x.mean - y.mean).abs() < 1e-12);
        assert_eq!(x.count, y.count);
    }
    // A sine of amplitude 2 over 50 periods, from 0: turning points 0, (2, −2)×50, 0. Each new
    // extreme closes a range that contains the starting point (step 5), so the 99 ranges of 4
    // count as half cycles: 49.5 cycles of range 4.
    let sine: Vec<f64> = (0..=50 * 64)
        .map(|j| 2.0 * (2.0 * std::f64::consts::PI * j as f64 / 64.0).sin())
        .collect();
    let cycles = rainflow(&sine).unwrap();
    let full: f64 = cycles
        .iter()
        .filter(|c| (c.range - 4.0).abs() < 1e-9)
        .map(|c| c.count)
        .sum();
    assert!((full - 49.5).abs() < 1e-12, "{full}");
    let sn = SnCurve::new(3.0, 1.0).unwrap();
    let d = miner_damage(&cycles, &sn);
    let by_hand: f64 = cycles.iter().map(|c| c.count * c.range.powi(3)).sum();
    assert!((d - by_hand).abs() < 1e-9 * by_hand);
    // Degenerate histories.
    assert!(rainflow(&[]).unwrap().is_empty());
    assert!(rainflow(&[1.0, 1.0, 1.0]).unwrap().is_empty());
    assert_eq!(rainflow(&[0.0, 2.0]).unwrap().len(), 1);
    assert!(rainflow(&[0.0, f64::NAN]).is_err());
}

/// Narrow-band damage of a Rayleigh process against the closed forms `E[S^k]` of Rayleigh
/// amplitudes (S = 2A) at k = 2 and 4, `E[S²] = 8σ²`, `E[S⁴] = 128σ⁴`, and against Simpson's
/// quadrature of the Rayleigh density at a non-integer k; ν0+ from the analytic moments of
/// band-limited white noise.
#[test]
fn narrow_band_damage_matches_the_rayleigh_closed_form() {
    let (g, f1, f2) = (4.0, 9.0, 11.0);
    let (psd, freqs) = band(g, f1, f2, 2001);
    let m = FatigueMoments::from_psd_trapezoid(&psd, &freqs).unwrap();
    let m0 = g * (f2 - f1);
    let m2 = g * (f2.powi(3) - f1.powi(3)) / 3.0;
    assert!((m.m0 - m0).abs() < 1e-12 * m0);
    assert!((m.m2 - m2).abs() < 1e-6 * m2);
    let nu0 = (m2 / m0).sqrt();
    let c = 1e7;
    for (k, es) in [(2.0, 8.0 * m0), (4.0, 128.0 * m0 * m0)] {
        let sn = SnCurve::new(k, c).unwrap();
        let d = damage_rate(&m, &sn, Method::NarrowBand).unwrap();
        let want = nu0 * es / c;
        assert!((d / want - 1.0).abs() < 1e-6, "k {k}: {d} vs {want}");
        assert!((life_s(d) * want - 1.0).abs() < 1e-6);
    }
    let k = 3.7;
    let sigma = m0.sqrt();
    let es = simpson(
        |a| (2.0 * a).powf(k) * a / (sigma * sigma) * (-a * a / (2.0 * sigma * sigma)).exp(),
        0.0,
        12.0 * sigma,
        4000,
    );
    let d = damage_rate(&m, &SnCurve::new(k, c).unwrap(), Method::NarrowBand).unwrap();
    let want = nu0 * es / c;
    assert!((d / want - 1.0).abs() < 1e-6, "{d} vs {want}");
}

/// For a sharp single peak (α2 → 1) Dirlik and both Tovo–Benasciutti estimates tend to the
/// narrow-band damage; for a broad band they do not, and they lie between the range-count
/// damage `α2^(k−1)·D_NB` and `D_NB`.
#[test]
fn methods_tend_to_narrow_band_for_a_sharp_peak_and_lie_between_the_bounds() {
    let sn = SnCurve::new(4.0, 1e9).unwrap();
    let mut last_gap = f64::INFINITY;
    for half_width in [1.0, 0.1, 0.01] {
        let (psd, freqs) = band(1.0, 10.0 - half_width, 10.0 + half_width, 801);
        let m = FatigueMoments::from_psd_trapezoid(&psd, &freqs).unwrap();
        let nb = damage_rate(&m, &sn, Method::NarrowBand).unwrap();
        let mut gap: f64 = 0.0;
        for method in [
            Method::Dirlik,
            Method::TovoBenasciutti,
            Method::TovoBenasciuttiAlpha075,
        ] {
            let d = damage_rate(&m, &sn, method).unwrap();
            gap = gap.max((d / nb - 1.0).abs());
        }
        assert!(gap < last_gap, "half width {half_width}: {gap}");
        last_gap = gap;
    }
    assert!(last_gap < 1e-3, "{last_gap}");
    // An exact line (α2 = 1 to rounding) gives the narrow-band damage itself.
    let m = FatigueMoments::from_psd_trapezoid(&[0.0, 1.0, 0.0], &[9.999, 10.0, 10.001]).unwrap();
    let nb = damage_rate(&m, &sn, Method::NarrowBand).unwrap();
    for method in Method::ALL {
        let d = damage_rate(&m, &sn, method).unwrap();
        assert!((d / nb - 1.0).abs() < 1e-6, "{method}");
    }

    let (psd, freqs) = bimodal(2048);
    let m = FatigueMoments::from_psd_trapezoid(&psd, &freqs).unwrap();
    let a2 = m.alpha2();
    assert!(a2 < 0.5, "{a2}");
    for k in [3.0, 5.0, 8.0] {
        let sn = SnCurve::new(k, 1.0).unwrap();
        let nb = damage_rate(&m, &sn, Method::NarrowBand).unwrap();
        let rc = a2.powf(k - 1.0) * nb;
        for method in [
            Method::Dirlik,
            Method::TovoBenasciutti,
            Method::TovoBenasciuttiAlpha075,
        ] {
            let d = damage_rate(&m, &sn, method).unwrap();
            assert!(d < nb && d > rc, "{method} k {k}: {rc} < {d} < {nb}");
        }
    }
}

/// Dirlik's closed-form damage is the k-th moment of his range density: the density, written
/// out here from the 1985 formulas, integrates to 1, and Simpson's quadrature of `S^k·p(S)`
/// times `νp/C` gives the library's rate.
#[test]
fn dirlik_damage_is_the_moment_of_dirlik_density() {
    let (psd, freqs) = bimodal(2048);
    let m = FatigueMoments::from_psd_trapezoid(&psd, &freqs).unwrap();
    let (m0, m1, m2, m4) = (m.m0, m.m1, m.m2, m.m4);
    let g = m2 / (m0 * m4).sqrt();
    let xm = m1 / m0 * (m2 / m4).sqrt();
    let d1 = 2.0 * (xm - g * g) / (1.0 + g * g);
    let r = (g - xm - d1 * d1) / (1.0 - g - d1 + d1 * d1);
    let d2 = (1.0 - g - d1 + d1 * d1) / (1.0 - r);
    let d3 = 1.0 - d1 - d2;
    let q = 1.25 * (g - d3 - d2 * r) / d1;
    assert!(d1 > 0.0 && d2 > 0.0 && d3 > 0.0 && q > 0.0 && r > 0.0);
    let s0 = 2.0 * m0.sqrt();
    let p = |s: f64| {
        let z = s / s0;
        (d1 / q * (-z / q).exp()
            + d2 * z / (r * r) * (-z * z / (2.0 * r * r)).exp()
            + d3 * z * (-z * z / 2.0).exp())
            / s0
    };
    let top = 40.0 * s0;
    let total = simpson(p, 0.0, top, 20000);
    assert!((total - 1.0).abs() < 1e-6, "{total}");
    for k in [2.0, 3.5, 6.0] {
        let sn = SnCurve::new(k, 1e3).unwrap();
        let want = (m4 / m2).sqrt() / 1e3 * simpson(|s| s.powf(k) * p(s), 0.0, top, 20000);
        let d = damage_rate(&m, &sn, Method::Dirlik).unwrap();
        assert!((d / want - 1.0).abs() < 1e-6, "k {k}: {d} vs {want}");
    }
}

/// The damage rates do not depend on the grid once it resolves the spectrum: a damped
/// oscillator's response on 512 and 8192 log-spaced points agrees within 0.5 % for every
/// method.
#[test]
fn damage_does_not_depend_on_grid_refinement() {
    let sn = SnCurve::new(5.0, 1e12).unwrap();
    let coarse = oscillator(3.0, 0.1, 1.0, 512);
    let fine = oscillator(3.0, 0.1, 1.0, 8192);
    let mc = FatigueMoments::from_psd_trapezoid(&coarse.0, &coarse.1).unwrap();
    let mf = FatigueMoments::from_psd_trapezoid(&fine.0, &fine.1).unwrap();
    for method in Method::ALL {
        let a = damage_rate(&mc, &sn, method).unwrap();
        let b = damage_rate(&mf, &sn, method).unwrap();
        assert!((a / b - 1.0).abs() < 5e-3, "{method}: {a} vs {b}");
    }
}

/// Impossible parameters are errors, not NaN; a zero PSD does no damage.
#[test]
fn impossible_parameters_are_refused() {
    for (k, c) in [
        (0.0, 1.0),
        (-1.0, 1.0),
        (3.0, 0.0),
        (3.0, -2.0),
        (f64::NAN, 1.0),
    ] {
        let e = SnCurve::new(k, c).unwrap_err();
        assert!(matches!(e, Error::InvalidParameter { .. }), "{e}");
    }
    assert!(SnCurve::new(3.0, f64::INFINITY).is_err());
    assert!(FatigueMoments::from_psd_trapezoid(&[], &[]).is_err());
    assert!(FatigueMoments::from_psd_trapezoid(&[1.0, f64::NAN], &[1.0, 2.0]).is_err());
    assert!(FatigueMoments::from_psd_trapezoid(&[1.0, -1.0], &[1.0, 2.0]).is_err());
    // Rounding-size negative values, as a response PSD has where it cancels, count as zero.
    let m = FatigueMoments::from_psd_trapezoid(&[1.0, -1e-12], &[1.0, 2.0]).unwrap();
    assert_eq!(
        m,
        FatigueMoments::from_psd_trapezoid(&[1.0, 0.0], &[1.0, 2.0]).unwrap()
    );
    let nan = FatigueMoments::from_checked(&[1.0, f64::NAN], &[1.0, 2.0], &[0.5, 0.5], &[1.0, 1.7]);
    assert!(nan.m0.is_nan());
    assert!(FatigueMoments::from_psd_trapezoid(&[1.0, 1.0], &[1.0]).is_err());
    assert!(FatigueMoments::from_psd(&[1.0, 1.0], &[1.0, 2.0], &[0.5]).is_err());
    let m = FatigueMoments::from_psd_trapezoid(&[0.0; 4], &[1.0, 2.0, 3.0, 4.0]).unwrap();
    let sn = SnCurve::new(3.0, 1.0).unwrap();
    for method in Method::ALL {
        assert_eq!(damage_rate(&m, &sn, method).unwrap(), 0.0);
    }
    assert_eq!(life_s(0.0), f64::INFINITY);
    let bad = FatigueMoments { m0: f64::NAN, ..m };
    assert!(damage_rate(&bad, &sn, Method::Dirlik).is_err());
    // One S–N point gives C = N·S^k.
    let sn = SnCurve::through(4.0, 1000.0, 2e6).unwrap();
    assert!((sn.c() / (2e6 * 1e12) - 1.0).abs() < 1e-12);
    assert!((sn.cycles_to_failure(1000.0) / 2e6 - 1.0).abs() < 1e-12);
    for m in Method::ALL {
        assert_eq!(Method::from_name(m.name()), Some(m));
    }
}

/// A small study: two cases, three speeds, a coarse grid.
fn small_study() -> crate::study::Study {
    let mut s = crate::study::Study::paper();
    s.cases.truncate(2);
    s.speeds_mps = vec![10.0, 20.0, 30.0];
    s.report_speeds_mps = vec![20.0];
    s.grid.points = 400;
    s
}

/// Over a study: every force quantity by default (the four tyre forces here), each speed's
/// damage from that speed's response PSD (recomputed here through the spectral door), and the
/// aggregate the weighted mean of the speeds' damage rates, with the study's weights when the
/// spec has none and uniform weights when neither has.
#[test]
fn study_fatigue_aggregates_the_speeds_by_their_weights() {
    use crate::model::full_car::outputs;
    use crate::model::Unit;
    let mut study = small_study();
    let sn = SnCurve::new(4.0, 1e20).unwrap();
    let spec = FatigueSpec {
        default_curve: Some(sn),
        ..FatigueSpec::default()
    };
    let uniform = study.fatigue(&spec).unwrap();
    assert_eq!(uniform.weight_source, WeightSource::Uniform);
    let all = crate::study::Study {
        outputs: None,
        ..study.clone()
    };
    let forces: Vec<String> = all
        .reference_quantities()
        .unwrap()
        .into_iter()
        .filter(|q| q.unit == Unit::Newton)
        .map(|q| q.name)
        .collect();
    assert_eq!(uniform.quantities, forces);
    assert_eq!(forces.len(), 4);

    // Case 2's FL tyre force at 20 m/s, through the spectral door directly.
    let case = &study.cases[1];
    let car = study.vehicle.with_battery_at(case.e_m, case.f_m);
    let model = car.linear_model(study.formulation).unwrap();
    let grid = study.grid.build().unwrap();
    let row = outputs::tyre_force(&car, crate::conventions::Corner::ALL[1]);
    let q = uniform
        .quantities
        .iter()
        .position(|n| n == &row.name)
        .unwrap();
    let sweep = crate::spectral::ResponseSweep::new(
        &model,
        study.formulation,
        &study.road,
        &grid,
        &[20.0],
        &[row],
        None,
    )
    .unwrap();
    let psd = sweep.psd(0, 0).unwrap();
    let m = FatigueMoments::from_psd_trapezoid(&psd, grid.freqs_hz()).unwrap();
    for (j, &method) in uniform.methods.iter().enumerate() {
        let want = damage_rate(&m, &sn, method).unwrap();
        let got = uniform.cases[1].damage_rate_per_s[q][1][j];
        assert!((got / want - 1.0).abs() < 1e-9, "{method}: {got} vs {want}");
    }

    let check = |f: &StudyFatigue, w: &[f64]| {
        let sw: f64 = w.iter().sum();
        for c in &f.cases {
            for (q, per) in c.aggregate_per_s.iter().enumerate() {
                for (j, &agg) in per.iter().enumerate() {
                    let want: f64 = (0..w.len())
                        .map(|s| w[s] * c.damage_rate_per_s[q][s][j])
                        .sum::<f64>()
                        / sw;
                    assert!((agg / want - 1.0).abs() < 1e-12);
                }
            }
        }
        let mean_v: f64 = w.iter().zip(&f.speeds_mps).map(|(a, v)| a * v).sum::<f64>() / sw;
        assert!((f.mean_speed_mps() - mean_v).abs() < 1e-12);
    };
    check(&uniform, &[1.0, 1.0, 1.0]);
    study.speed_weights = Some(vec![1.0, 3.0, 0.0]);
    let weighted = study.fatigue(&spec).unwrap();
    assert_eq!(weighted.weight_source, WeightSource::Study);
    check(&weighted, &[1.0, 3.0, 0.0]);
    let own = FatigueSpec {
        speed_weights: Some(vec![0.0, 0.0, 2.0]),
        ..spec.clone()
    };
    let f = study.fatigue(&own).unwrap();
    assert_eq!(f.weight_source, WeightSource::Fatigue);
    check(&f, &[0.0, 0.0, 2.0]);
    let (c, qi, _, life) = f.shortest_life().unwrap();
    let shortest = f
        .cases
        .iter()
        .flat_map(|c| c.aggregate_per_s.iter().flatten())
        .fold(0.0_f64, |a, &d| a.max(d));
    assert!((life * shortest - 1.0).abs() < 1e-12);
    assert!(c < 2 && qi < 4);
}

/// Bad fatigue specifications are refused with the study-file key of the value at fault.
#[test]
fn study_fatigue_names_the_key_at_fault() {
    let study = small_study();
    let sn = SnCurve::new(4.0, 1e20).unwrap();
    let key = |spec: FatigueSpec| {
        study
            .fatigue_quantities(&spec)
            .unwrap_err()
            .key()
            .map(String::from)
    };
    let base = FatigueSpec {
        default_curve: Some(sn),
        ..FatigueSpec::default()
    };
    assert_eq!(
        key(FatigueSpec {
            methods: vec![],
            ..base.clone()
        })
        .as_deref(),
        Some("fatigue.methods")
    );
    assert_eq!(
        key(FatigueSpec {
            curves: vec![("nope_n".into(), sn)],
            ..base.clone()
        })
        .as_deref(),
        Some("fatigue.sn.nope_n")
    );
    assert_eq!(
        key(FatigueSpec {
            quantities: Some(vec!["heave_m".into(), "nope".into()]),
            ..base.clone()
        })
        .as_deref(),
        Some("fatigue.quantities[1]")
    );
    assert_eq!(
        key(FatigueSpec {
            speed_weights: Some(vec![1.0]),
            ..base.clone()
        })
        .as_deref(),
        Some("fatigue.speed_weights")
    );
    assert_eq!(
        key(FatigueSpec {
            speed_weights: Some(vec![1.0, -1.0, 1.0]),
            ..base.clone()
        })
        .as_deref(),
        Some("fatigue.speed_weights[1]")
    );
    assert_eq!(key(FatigueSpec::default()).as_deref(), Some("fatigue.k"));
    assert_eq!(
        key(FatigueSpec {
            quantities: Some(vec!["tyre_force_fl_n".into()]),
            ..FatigueSpec::default()
        })
        .as_deref(),
        Some("fatigue.quantities[0]")
    );
    // A curve for a quantity alone selects it; any quantity of the model can be named.
    let names = crate::study::Study {
        outputs: None,
        ..study.clone()
    }
    .quantity_names()
    .unwrap();
    let susp = names
        .iter()
        .find(|n| n.starts_with("suspension"))
        .unwrap()
        .clone();
    let got = study
        .fatigue_quantities(&FatigueSpec {
            curves: vec![(susp.clone(), sn)],
            ..FatigueSpec::default()
        })
        .unwrap();
    assert_eq!(got.len(), 1);
    assert_eq!(got[0].0, susp);
}

/// The study's damage rates of the tyre forces do not depend on the grid: the default 2048
/// log-spaced points against 8192, every method within 1 %.
#[test]
fn study_fatigue_does_not_depend_on_grid_refinement() {
    let mut study = small_study();
    study.cases.truncate(1);
    study.speeds_mps = vec![20.0];
    let spec = FatigueSpec {
        default_curve: Some(SnCurve::new(5.0, 1e25).unwrap()),
        ..FatigueSpec::default()
    };
    study.grid.points = 2048;
    let a = study.fatigue(&spec).unwrap();
    study.grid.points = 8192;
    let b = study.fatigue(&spec).unwrap();
    for q in 0..a.quantities.len() {
        for (j, m) in a.methods.iter().enumerate() {
            let (x, y) = (
                a.cases[0].damage_rate_per_s[q][0][j],
                b.cases[0].damage_rate_per_s[q][0][j],
            );
            assert!(
                (x / y - 1.0).abs() < 0.01,
                "{} {m}: {x} vs {y}",
                a.quantities[q]
            );
        }
    }
}
