//! Road spectra (docs/conventions.md#spectra, #road): ISO 8608 classes, the angular form, the band,
//! the temporal form, and the variance invariants that tie the forms together.

use crate::{assert_key, simpson_log};
use ridespec::conventions::{
    spatial_psd_from_angular, spatial_psd_to_angular, temporal_from_spatial,
};
use ridespec::road::{ClassBound, Coherence, IsoClass, RoadSpectrum, TrackPsd, DEFAULT_BAND_CPM};
use std::f64::consts::PI;

/// ISO 8608 Table 1 (class means of Gd(n0) at n0 = 0.1 cycles/m, 10⁻⁶ m³), written out.
const ISO_MEANS_E6: [f64; 8] = [
    16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0, 262144.0,
];

#[test]
fn iso8608_class_values() {
    for (class, &mean) in IsoClass::ALL.iter().zip(&ISO_MEANS_E6) {
        let mean = mean * 1e-6;
        assert!((class.mean_gd_n0_m3() - mean).abs() <= 1e-15 * mean);
        for (bound, factor) in [
            (ClassBound::Mean, 1.0),
            (ClassBound::Lower, 0.5),
            (ClassBound::Upper, 2.0),
        ] {
            let psd = TrackPsd::iso8608(*class, bound);
            let g0 = psd.gd(0.1);
            assert!(
                (g0 - factor * mean).abs() <= 1e-14 * mean,
                "{class:?} {bound:?}"
            );
            // w = 2: Gd(n) = Gd(n0)·(n/0.1)^−2.
            for &n in &[0.011, 0.05, 0.2, 1.0, 2.83] {
                let want = factor * mean * (n / 0.1f64).powi(-2);
                assert!((psd.gd(n) - want).abs() <= 1e-13 * want);
            }
            assert_eq!(psd.waviness(), Some(2.0));
        }
    }
    // The class bounds are the geometric midpoints between neighbouring class means.
    for w in IsoClass::ALL.windows(2) {
        let upper = TrackPsd::iso8608(w[0], ClassBound::Upper).gd(0.1);
        let lower = TrackPsd::iso8608(w[1], ClassBound::Lower).gd(0.1);
        let mid = (w[0].mean_gd_n0_m3() * w[1].mean_gd_n0_m3()).sqrt();
        assert!((upper - mid).abs() <= 1e-14 * mid && (lower - mid).abs() <= 1e-14 * mid);
    }
    assert_eq!("c".parse::<IsoClass>().unwrap(), IsoClass::C);
    assert_key(
        "I".parse::<IsoClass>().unwrap_err(),
        |k| k == "road.iso8608_class",
        "class I",
    );
}

/// `Φ(Ω) = Gd(n)/2π`, Ω = 2πn: point values and the variance, which does not depend on the
/// variable used, `∫Φ dΩ = ∫Gd dn` over the same band (Ω from 2πn1 to 2πn2). Tolerance 1e-9
/// relative (Simpson in log variable on a smooth power law, 4000 intervals per decade-ish).
#[test]
fn angular_form_round_trip_and_variance() {
    for &g in &[1e-6, 3.7e-5, 0.25] {
        assert!((spatial_psd_from_angular(spatial_psd_to_angular(g)) - g).abs() <= 1e-15 * g);
        assert!((spatial_psd_to_angular(g) - g / (2.0 * PI)).abs() <= 1e-16 * g);
    }
    let (phi0, omega0, w) = (2.5e-6, 1.0, 2.3);
    let psd = TrackPsd::power_law_angular(phi0, omega0, w);
    let phi = |om: f64| phi0 * (om / omega0).powf(-w);
    for &om in &[0.05, 0.3, 1.0, 4.0, 17.0] {
        let n = om / (2.0 * PI);
        let want = 2.0 * PI * phi(om);
        assert!((psd.gd(n) - want).abs() <= 1e-12 * want, "Ω = {om}");
    }
    let (n1, n2) = (0.011, 2.83);
    let var_spatial = simpson_log(|n| psd.gd(n), n1, n2, 20_000);
    let var_angular = simpson_log(phi, 2.0 * PI * n1, 2.0 * PI * n2, 20_000);
    // Closed form of ∫ Φ dΩ for a power law.
    let (o1, o2) = (2.0 * PI * n1, 2.0 * PI * n2);
    let closed = phi0 * omega0.powf(w) * (o1.powf(1.0 - w) - o2.powf(1.0 - w)) / (w - 1.0);
    assert!((var_spatial - var_angular).abs() <= 1e-9 * closed);
    assert!((var_spatial - closed).abs() <= 1e-9 * closed);
}

/// The band: zero outside `[n_min, n_max]` and for n ≤ 0, the PSD itself at and inside the
/// (inclusive) limits; the cross-spectrum is `ρ·√(G_LL·G_RR)`.
#[test]
fn band_and_two_track_spectra() {
    let road = RoadSpectrum {
        right: TrackPsd::iso8608(IsoClass::B, ClassBound::Mean),
        left: TrackPsd::PowerLaw {
            gd_n0_m3: 40e-6,
            n0_cpm: 0.1,
            waviness: 2.5,
        },
        coherence: Coherence::Constant(0.6),
        band_cpm: (0.05, 1.5),
    };
    road.validate().unwrap();
    for &n in &[-1.0, 0.0, 0.01, 0.0499, 1.5001, 3.0, f64::NAN] {
        let s = road.spatial(n);
        assert!(
            s.rr == 0.0 && s.ll == 0.0 && s.lr.norm() == 0.0,
            "n = {n}: {s:?}"
        );
    }
    for &n in &[0.05, 0.1, 0.7, 1.5] {
        let s = road.spatial(n);
        let rr = 64e-6 * (n / 0.1f64).powi(-2);
        let ll = 40e-6 * (n / 0.1f64).powf(-2.5);
        assert!((s.rr - rr).abs() <= 1e-13 * rr);
        assert!((s.ll - ll).abs() <= 1e-13 * ll);
        let lr = 0.6 * (rr * ll).sqrt();
        assert!((s.lr.re - lr).abs() <= 1e-13 * lr && s.lr.im == 0.0);
    }
    assert_eq!(DEFAULT_BAND_CPM, (0.011, 2.83));
    let paper = RoadSpectrum::paper_default(1.6).unwrap();
    assert_eq!(paper.band_cpm, (0.011, 2.83));
    assert_eq!(
        paper.coherence,
        Coherence::Isotropic {
            track_spacing_m: 1.6,
            waviness: 2.0
        }
    );
    assert!((paper.right.gd(0.1) - 16e-6).abs() < 1e-18);
}

/// Temporal form `G(f) = Gd(f/v)/v` (point values) and equal variance in time and space:
/// `∫G df` over `[v·n1, v·n2]` equals `∫Gd dn` over `[n1, n2]`, and both equal the closed form
/// `Gd(n0)·n0²·(1/n1 − 1/n2)` for w = 2. Tolerance 1e-9 relative (Simpson in log variable).
#[test]
fn temporal_form_and_variance_invariance() {
    let road = RoadSpectrum::paper_default(1.6).unwrap();
    let (n1, n2) = road.band_cpm;
    let closed = 16e-6 * 0.01 * (1.0 / n1 - 1.0 / n2);
    // Slightly inside the band edges so that rounding of exp(ln n) cannot drop an end point.
    let (m1, m2) = (n1 * (1.0 + 1e-12), n2 * (1.0 - 1e-12));
    let spatial_var = simpson_log(|n| road.spatial(n).rr, m1, m2, 20_000);
    assert!((spatial_var - closed).abs() <= 1e-9 * closed);
    for &v in &[1.0, 7.5, 27.0, 46.0] {
        for &f in &[0.02, 0.5, 3.0, 20.0, 100.0] {
            let t = road.temporal(f, v);
            let want = if f / v >= n1 && f / v <= n2 {
                16e-6 * (f / v / 0.1f64).powi(-2) / v
            } else {
                0.0
            };
            assert!(
                (t.rr - want).abs() <= 1e-13 * want.max(1e-300),
                "v={v} f={f}"
            );
            assert!((t.ll - want).abs() <= 1e-13 * want.max(1e-300));
            let conv = temporal_from_spatial(road.spatial(f / v).rr, v);
            assert!((conv - t.rr).abs() <= 1e-15 * t.rr);
        }
        let (f1, f2) = (v * n1 * (1.0 + 1e-12), v * n2 * (1.0 - 1e-12));
        let temporal_var = simpson_log(|f| road.temporal(f, v).rr, f1, f2, 20_000);
        assert!(
            (temporal_var - closed).abs() <= 1e-9 * closed,
            "v = {v}: {temporal_var} vs {closed}"
        );
    }
}

/// A table is interpolated linearly in log–log, so a table sampled from a power law
/// reproduces the power law exactly between its nodes; zero outside its range.
#[test]
fn table_psd_is_exact_for_power_laws() {
    let w = 2.7;
    let law = |n: f64| 5e-6 * (n / 0.1f64).powf(-w);
    let ns = vec![0.02, 0.1, 0.4, 3.0];
    let table = TrackPsd::Table {
        gd_m3: ns.iter().map(|&n| law(n)).collect(),
        n_cpm: ns,
    };
    table.validate("road.right").unwrap();
    for &n in &[0.02, 0.03, 0.099, 0.1, 0.25, 1.7, 3.0] {
        assert!((table.gd(n) - law(n)).abs() <= 1e-12 * law(n), "n = {n}");
    }
    assert_eq!(table.gd(0.019), 0.0);
    assert_eq!(table.gd(3.01), 0.0);
    assert_eq!(table.waviness(), None);
}

#[test]
fn invalid_road_names_key() {
    let ok = RoadSpectrum::paper_default(1.6).unwrap();
    let mut r = ok.clone();
    r.band_cpm = (2.0, 0.5);
    assert_key(r.validate().unwrap_err(), |k| k == "road.band_cpm", "band");
    let mut r = ok.clone();
    r.band_cpm = (f64::NAN, 0.5);
    assert_key(
        r.validate().unwrap_err(),
        |k| k == "road.band_cpm",
        "band NaN",
    );
    let mut r = ok.clone();
    r.left = TrackPsd::PowerLaw {
        gd_n0_m3: -1e-6,
        n0_cpm: 0.1,
        waviness: 2.0,
    };
    assert_key(
        r.validate().unwrap_err(),
        |k| k == "road.left.gd_n0_m3",
        "left gd",
    );
    let mut r = ok.clone();
    r.right = TrackPsd::PowerLaw {
        gd_n0_m3: 1e-6,
        n0_cpm: 0.1,
        waviness: f64::NAN,
    };
    assert_key(
        r.validate().unwrap_err(),
        |k| k == "road.right.waviness",
        "right w",
    );
    let mut r = ok.clone();
    r.right = TrackPsd::Table {
        n_cpm: vec![0.1, 0.1],
        gd_m3: vec![1e-6, 1e-6],
    };
    assert_key(
        r.validate().unwrap_err(),
        |k| k == "road.right.n_cpm[1]",
        "table order",
    );
    let mut r = ok;
    r.coherence = Coherence::Constant(2.0);
    assert_key(
        r.validate().unwrap_err(),
        |k| k == "road.coherence",
        "coherence",
    );
    assert!(RoadSpectrum::new(
        TrackPsd::iso8608(IsoClass::A, ClassBound::Mean),
        Coherence::Independent,
        (0.5, 0.5),
    )
    .is_err());
}
