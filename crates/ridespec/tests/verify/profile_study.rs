//! A study on a synthesised two-track profile agrees with the same study on the formula it was
//! synthesised from, within the Welch estimate's own statistical error.

use ridespec::road::synth::{synthesize, SynthesisOptions};
use ridespec::road::{
    ClassBound, Coherence, IsoClass, ProfileSpectrumOptions, RoadSpectrum, TrackPsd,
};
use ridespec::study::{PsdSpeeds, Study};

#[test]
fn study_on_synthesised_profile_matches_the_formula_study() {
    let formula = RoadSpectrum::new(
        TrackPsd::iso8608(IsoClass::B, ClassBound::Mean),
        Coherence::Isotropic {
            track_spacing_m: 1.6,
            waviness: 2.0,
        },
        (0.011, 2.83),
    )
    .unwrap();
    // 30 km at 0.1 m (300,000 samples per track): the Nyquist frequency 5 cycles/m lies above
    // the band, so the profile carries all of it.
    let profile = synthesize(&formula, &SynthesisOptions::new(30_000.0, 0.1, 2026)).unwrap();
    // As `ridespec study` with `[road] profile`: 409.6 m segments, the band 0.011–2.83 cycles/m.
    let (measured, est) =
        RoadSpectrum::from_profile(&profile, &ProfileSpectrumOptions::default()).unwrap();
    assert_eq!(est.segment_samples, 4096);
    assert_eq!(measured.band_cpm, (0.011, 2.83));

    let mut study = Study::paper();
    study.cases = vec![study.cases[0].clone(), study.cases[1].clone()];
    study.speeds_mps = vec![5.0, 15.0, 30.0];
    study.report_speeds_mps = study.speeds_mps.clone();
    let mut on_formula = study.clone();
    on_formula.road = formula.clone();
    let mut on_profile = study;
    on_profile.road = measured;
    let a = on_formula.run(PsdSpeeds::All, &|_| {}).unwrap();
    let b = on_profile.run(PsdSpeeds::All, &|_| {}).unwrap();

    // The Welch estimate's error at one bin: relative standard deviation √(2/ν) of an
    // auto-spectrum with ν degrees of freedom (the same holds for the spectrum of any linear
    // combination of the tracks, which is what a response PSD is). A mean square sums many
    // bins; with W_b the share of bin b in the formula study's mean square, its relative
    // standard deviation is √(2/ν)·√(ΣW_b²)/ΣW_b. Add the Hann-window bias of a steep
    // (n⁻²) spectrum, about 6(Δn/n)² per bin, weighted the same way. The RMS error is half the
    // mean-square error; the test allows 4 standard deviations plus the bias.
    let sigma_bin = (2.0 / est.dof).sqrt();
    let dn = est.dn_cpm;
    let f = &a.freqs_hz;
    let w = ridespec::spectral::trapezoid_weights(f, None);
    let mut worst: f64 = 0.0;
    for (ca, cb) in a.cases.iter().zip(&b.cases) {
        for (s, p) in ca.psd.iter().enumerate() {
            let (v, psd_a) = (&p.speed_mps, p.rows());
            for (q, g) in psd_a.iter().enumerate() {
                let mut bins: std::collections::BTreeMap<i64, f64> = Default::default();
                for k in 0..f.len() {
                    let n = f[k] / v;
                    *bins.entry((n / dn).round() as i64).or_default() += g[k] * w[k];
                }
                let total: f64 = bins.values().sum();
                let sq: f64 = bins.values().map(|x| x * x).sum();
                let bias: f64 = bins
                    .iter()
                    .map(|(&b, &x)| x * 6.0 / (b.max(1) as f64).powi(2))
                    .sum::<f64>()
                    / total;
                let bound = 0.5 * (4.0 * sigma_bin * sq.sqrt() / total + bias);
                let (ra, rb) = (ca.rms[s][q], cb.rms[s][q]);
                let rel = (rb - ra).abs() / ra;
                worst = worst.max(rel / bound);
                assert!(
                    rel <= bound,
                    "case {}, {v} m/s, {}: formula {ra:.6e}, profile {rb:.6e}, difference {:.2} % > bound {:.2} %",
                    ca.number,
                    a.quantities[q],
                    100.0 * rel,
                    100.0 * bound
                );
            }
        }
    }
    eprintln!(
        "profile vs formula study: worst difference {:.0} % of its bound (ν = {:.0})",
        100.0 * worst,
        est.dof
    );
}
