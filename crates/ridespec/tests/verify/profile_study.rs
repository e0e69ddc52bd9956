//! A study on a synthesised two-track profile agrees with the same study on the formula it was
//! synthesised from: within 2 % on profiles with the exact target spectrum, within the estimate's
//! own statistical error on random-phase ones (docs/conventions.md#estimator).

use ridespec::road::synth::{synthesize, Realisation, SynthesisOptions};
use ridespec::road::welch::RoadPsd;
use ridespec::road::{
    ClassBound, Coherence, IsoClass, ProfileEstimator, ProfileSpectrumOptions, RoadSpectrum,
    TrackPsd,
};
use ridespec::study::{PsdSpeeds, Study, StudyResult};

fn class_b() -> RoadSpectrum {
    RoadSpectrum::new(
        TrackPsd::iso8608(IsoClass::B, ClassBound::Mean),
        Coherence::Isotropic {
            track_spacing_m: 1.6,
            waviness: 2.0,
        },
        (0.011, 2.83),
    )
    .unwrap()
}

/// A class B profile of `length_m` at 0.1 m (Nyquist 5 cycles/m, above the band).
fn profile(length_m: f64, realisation: Realisation, seed: u64) -> ridespec::road::Profile {
    let mut o = SynthesisOptions::new(length_m, 0.1, seed);
    o.realisation = realisation;
    synthesize(&class_b(), &o).unwrap()
}

/// The formula study and the study on `road`: the paper's car, a concentric and an eccentric
/// battery, every catalogue quantity, four speeds, a 512-point grid.
fn both(road: RoadSpectrum) -> (StudyResult, StudyResult) {
    let mut study = Study::paper();
    study.cases = vec![study.cases[0].clone(), study.cases[1].clone()];
    study.speeds_mps = vec![3.0, 12.0, 25.0, 40.0];
    study.report_speeds_mps = study.speeds_mps.clone();
    study.outputs = None;
    study.grid.points = 512;
    let mut on_formula = study.clone();
    on_formula.road = class_b();
    let mut on_profile = study;
    on_profile.road = road;
    (
        on_formula.run(PsdSpeeds::All, &|_| {}).unwrap(),
        on_profile.run(PsdSpeeds::All, &|_| {}).unwrap(),
    )
}

/// The worst relative RMS difference, with its quantity, case and speed.
fn worst(a: &StudyResult, b: &StudyResult) -> (f64, String) {
    let mut out = (0.0, String::new());
    for (ca, cb) in a.cases.iter().zip(&b.cases) {
        for (s, v) in a.speeds_mps.iter().enumerate() {
            for (q, name) in a.quantities.iter().enumerate() {
                let (ra, rb) = (ca.rms[s][q], cb.rms[s][q]);
                let rel = (rb - ra).abs() / ra;
                if rel > out.0 {
                    out = (
                        rel,
                        format!("case {}, {v} m/s, {name}: {ra:.5e} vs {rb:.5e}", ca.number),
                    );
                }
            }
        }
    }
    out
}

#[test]
fn study_on_exact_profiles_of_2_and_8_km_matches_the_formula_study_within_2_percent() {
    for length in [2000.0, 8000.0] {
        let p = profile(length, Realisation::Exact, 8608);
        let (road, est) =
            RoadSpectrum::from_profile(&p, &ProfileSpectrumOptions::default()).unwrap();
        // The default estimate resolves the whole band on either length.
        assert!(!est.coverage(road.band_cpm).is_short());
        let (a, b) = both(road);
        let (w, at) = worst(&a, &b);
        eprintln!(
            "exact {length} m: worst RMS difference {:.3} % ({at})",
            100.0 * w
        );
        assert!(w < 0.02, "exact {length} m: {:.3} % at {at}", 100.0 * w);
    }
}

/// The relative standard deviation of the mean square of one response PSD `g` (on grid `f` with
/// trapezoid weights `w`, at speed `v`) that the estimate's band errors cause: with `W_b` the share
/// of band b, `√(Σ_b W_b²·2/ν_b)/Σ W_b`.
fn ms_sigma(est: &RoadPsd, f: &[f64], w: &[f64], g: &[f64], v: f64) -> f64 {
    let mut share = vec![0.0; est.bands.len()];
    for k in 0..f.len() {
        let n = f[k] / v;
        if let Some(b) = est.bands.iter().position(|b| n >= b.lo_cpm && n < b.hi_cpm) {
            share[b] += g[k] * w[k];
        }
    }
    let total: f64 = share.iter().sum();
    let var: f64 = share
        .iter()
        .zip(&est.bands)
        .map(|(s, b)| s * s * 2.0 / b.dof)
        .sum();
    var.sqrt() / total
}

#[test]
fn study_on_random_phase_profiles_matches_within_the_estimates_statistical_error() {
    // Bound per quantity and speed: half (RMS from mean square) of 4 standard deviations of the
    // mean square, from each band's degrees of freedom, plus the 1 % that the exact profiles
    // above allow for the taper's leakage. The degrees of freedom are those of a Gaussian road;
    // a random-phase road, whose right track has exact line amplitudes, scatters less.
    for (length, seed) in [(2000.0, 1), (8000.0, 2)] {
        let p = profile(length, Realisation::RandomPhase, seed);
        let (road, est) =
            RoadSpectrum::from_profile(&p, &ProfileSpectrumOptions::default()).unwrap();
        let (a, b) = both(road);
        let w = ridespec::spectral::trapezoid_weights(&a.freqs_hz, None);
        let mut worst: f64 = 0.0;
        for (ca, cb) in a.cases.iter().zip(&b.cases) {
            for (s, p) in ca.psd.iter().enumerate() {
                let v = p.speed_mps;
                for (q, g) in p.rows().iter().enumerate() {
                    let sigma = ms_sigma(&est, &a.freqs_hz, &w, g, v);
                    let bound = 0.5 * 4.0 * sigma + 0.01;
                    let (ra, rb) = (ca.rms[s][q], cb.rms[s][q]);
                    let rel = (rb - ra).abs() / ra;
                    worst = worst.max(rel / bound);
                    assert!(
                        rel <= bound,
                        "{length} m, case {}, {v} m/s, {}: {ra:.5e} vs {rb:.5e}, {:.2} % > {:.2} %",
                        ca.number,
                        a.quantities[q],
                        100.0 * rel,
                        100.0 * bound
                    );
                }
            }
        }
        eprintln!(
            "random phase {length} m: worst difference {:.0} % of its bound (smallest band ν {:.1})",
            100.0 * worst,
            est.dof
        );
    }
}

#[test]
fn welch_stays_available_and_is_the_biased_one() {
    // The Welch estimate, as before this estimator became the default, on the 2 km exact profile:
    // it reads heave low (the reason for the change), and says that its table starts above the
    // band's lower edge.
    let p = profile(2000.0, Realisation::Exact, 8608);
    let opts = ProfileSpectrumOptions {
        estimator: ProfileEstimator::Welch,
        ..ProfileSpectrumOptions::default()
    };
    let (road, est) = RoadSpectrum::from_profile(&p, &opts).unwrap();
    assert_eq!(est.segment_samples, 4096);
    let cov = est.coverage(road.band_cpm);
    assert!(cov.is_short() && cov.unresolved_fraction > 0.01, "{cov:?}");
    assert!(cov.warning().unwrap().contains("% of the band's variance"));
    let (a, b) = both(road);
    let heave = a.quantities.iter().position(|q| q == "heave_m").unwrap();
    let low =
        (0..a.speeds_mps.len()).any(|s| b.cases[0].rms[s][heave] < 0.95 * a.cases[0].rms[s][heave]);
    assert!(low, "Welch no longer under-reads heave by 5 % at any speed");
}

#[test]
fn a_short_profile_warns_with_the_variance_it_lacks() {
    // 400 m: resolved from 8/400 = 0.02 cycles/m. For n⁻² over 0.011–2.83 the share below 0.02
    // is (1/0.011 − 1/0.02)/(1/0.011 − 1/2.83).
    let p = profile(400.0, Realisation::Exact, 3);
    let (road, est) = RoadSpectrum::from_profile(&p, &ProfileSpectrumOptions::default()).unwrap();
    let cov = est.coverage(road.band_cpm);
    assert!((cov.lowest_resolved_cpm - 0.02).abs() < 1e-12);
    let want = (1.0 / 0.011 - 1.0 / 0.02) / (1.0 / 0.011 - 1.0 / 2.83);
    assert!((cov.fitted_waviness - 2.0).abs() < 0.05, "{cov:?}");
    assert!(
        (cov.unresolved_fraction / want - 1.0).abs() < 0.03,
        "{cov:?} vs {want}"
    );
    assert!(cov.warning().is_some());
    // The road spectrum is zero below the lowest resolved frequency.
    assert_eq!(road.spatial(0.015).rr, 0.0);
    assert!(road.spatial(0.021).rr > 0.0);
}
