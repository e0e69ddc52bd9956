//! ISO 8608 road classes and the ISO 8608 fit of a measured track PSD.
//!
//! A class is a power law `Gd(n) = Gd(n0)·(n/n0)^−2` with `n0 = 0.1` cycles/m and
//! `Gd(n0) = 16·4^k ×10⁻⁶ m³` for class index k (A = 0); the class spans half to twice its mean.
//! [`fit_iso8608`] fits `Gd(n0)` and the waviness w to an estimate and classifies the result.

use super::welch::RoadPsd;
use crate::error::{self, Error, Result};

/// ISO 8608 reference spatial frequency n0, cycles/m.
pub const ISO_N0_CPM: f64 = 0.1;

/// ISO 8608 road classes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[allow(missing_docs)]
pub enum IsoClass {
    A,
    B,
    C,
    D,
    E,
    F,
    G,
    H,
}

impl IsoClass {
    /// All classes, smoothest first.
    pub const ALL: [IsoClass; 8] = [
        IsoClass::A,
        IsoClass::B,
        IsoClass::C,
        IsoClass::D,
        IsoClass::E,
        IsoClass::F,
        IsoClass::G,
        IsoClass::H,
    ];

    /// Class mean Gd(n0), m³: 16·4^k ×10⁻⁶ for class index k (A = 0).
    pub fn mean_gd_n0_m3(self) -> f64 {
        16e-6 * 4f64.powi(self as i32)
    }

    /// The class letter.
    pub fn letter(self) -> char {
        (b'A' + self as u8) as char
    }
}

impl std::str::FromStr for IsoClass {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let up = s.trim().to_ascii_uppercase();
        IsoClass::ALL
            .iter()
            .find(|c| up.len() == 1 && up.starts_with(c.letter()))
            .copied()
            .ok_or_else(|| {
                Error::invalid(
                    "road.iso8608_class",
                    format!("unknown ISO 8608 class `{s}`; use one of A, B, C, D, E, F, G, H"),
                )
            })
    }
}

impl IsoClass {
    /// The class letter as a string slice, the name [`FromStr`](std::str::FromStr) reads.
    pub fn name(self) -> &'static str {
        ["A", "B", "C", "D", "E", "F", "G", "H"][self as usize]
    }
}

/// Writes the class letter, which [`FromStr`](std::str::FromStr) reads back.
impl std::fmt::Display for IsoClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.letter())
    }
}

/// Which value of an ISO 8608 class to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ClassBound {
    /// The class mean.
    #[default]
    Mean,
    /// The lower bound, mean ÷ 2 (the geometric midpoint with the class below).
    Lower,
    /// The upper bound, mean × 2.
    Upper,
}

impl ClassBound {
    /// Factor applied to the class mean.
    pub fn factor(self) -> f64 {
        match self {
            ClassBound::Mean => 1.0,
            ClassBound::Lower => 0.5,
            ClassBound::Upper => 2.0,
        }
    }
}

impl ClassBound {
    /// Every bound, the default first.
    pub const ALL: [ClassBound; 3] = [ClassBound::Mean, ClassBound::Lower, ClassBound::Upper];

    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ClassBound::Mean => "mean",
            ClassBound::Lower => "lower",
            ClassBound::Upper => "upper",
        }
    }
}

impl std::str::FromStr for ClassBound {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        ClassBound::ALL
            .into_iter()
            .find(|b| b.name() == s)
            .ok_or_else(|| {
                Error::invalid(
                    "road.bound",
                    format!("unknown class bound `{s}`; use `mean`, `lower` or `upper`"),
                )
            })
    }
}

/// Writes [`ClassBound::name`], which [`FromStr`](std::str::FromStr) reads back.
impl std::fmt::Display for ClassBound {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Default ISO 8608 fit band, cycles/m (the ISO 8608 range 0.011–2.83 cycles/m).
pub const DEFAULT_FIT_BAND_CPM: (f64, f64) = super::DEFAULT_BAND_CPM;

/// Options of the ISO 8608 fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsoFitOptions {
    /// Fit band `[n_lo, n_hi]`, cycles/m. Default 0.011–2.83.
    pub band_cpm: (f64, f64),
    /// Smoothing before the fit: the PSD is averaged in fractional-octave bands of
    /// `1/bands_per_octave` octave, centred on `n0·2^(i/b)`, and each band is one point of the
    /// log–log regression, so every octave weighs the same (ISO 8608 presents PSDs in octave,
    /// third-octave or twelfth-octave bands). 0 fits the raw bins, which gives the top octave most of
    /// the weight. Default 3 (third octaves).
    pub bands_per_octave: u32,
}

impl Default for IsoFitOptions {
    fn default() -> Self {
        IsoFitOptions {
            band_cpm: DEFAULT_FIT_BAND_CPM,
            bands_per_octave: 3,
        }
    }
}

/// ISO 8608 fit of one track PSD: `log Gd(n) = log Gd(n0) − w·log(n/n0)`, n0 = 0.1 cycles/m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsoFit {
    /// Fitted Gd(n0), m³.
    pub gd_n0_m3: f64,
    /// Fitted waviness w.
    pub waviness: f64,
    /// Coefficient of determination of the free fit, on the log–log points.
    pub r_squared: f64,
    /// ISO 8608 class of `gd_n0_m3` (see [`iso_class`]).
    pub class: IsoClass,
    /// Lower bound of `class`, m³ (class mean ÷ 2).
    pub class_lower_m3: f64,
    /// Upper bound of `class`, m³ (class mean × 2).
    pub class_upper_m3: f64,
    /// Gd(n0) of the fit with w fixed at 2, m³: the quantity ISO 8608 classifies.
    pub gd_n0_w2_m3: f64,
    /// ISO 8608 class of `gd_n0_w2_m3`.
    pub class_w2: IsoClass,
    /// Number of points (bands or bins) fitted.
    pub points: usize,
}

/// ISO 8608 fits of the two tracks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackFits {
    /// Right track.
    pub right: IsoFit,
    /// Left track.
    pub left: IsoFit,
}

/// Bounds `(mean/2, mean·2)` of an ISO 8608 class, m³: the geometric midpoints with the
/// neighbouring classes.
pub fn class_bounds_m3(class: IsoClass) -> (f64, f64) {
    let mean = class.mean_gd_n0_m3();
    (0.5 * mean, 2.0 * mean)
}

/// The ISO 8608 class whose range `[mean/2, mean·2)` holds `gd_n0_m3`. Values below class A's
/// lower bound are class A, values at or above class H's upper bound class H (ISO 8608 leaves
/// those two ends open).
pub fn iso_class(gd_n0_m3: f64) -> IsoClass {
    IsoClass::ALL
        .iter()
        .copied()
        .find(|&c| gd_n0_m3 < class_bounds_m3(c).1)
        .unwrap_or(IsoClass::H)
}

/// Least-squares ISO 8608 fit of a PSD `(n_cpm, gd_m3)` over `opts.band_cpm`:
/// `ln Gd(n) = ln Gd(n0) − w·ln(n/n0)`, n0 = 0.1 cycles/m, giving Gd(n0), w and R²; and the fit
/// with w fixed at 2. Bins with n ≤ 0 or Gd ≤ 0 are ignored.
///
/// With `bands_per_octave = b > 0` each point is a fractional-octave band: its value is the mean of
/// the band's bins, and it is compared with the mean of the power law over the same bins,
/// `Gd(n0)·mean_i (n_i/n0)^−w`, so that the band averaging introduces no bias (an exact power law is
/// recovered exactly). With `b = 0` each bin is a point and the fit is the ordinary linear
/// regression of `ln Gd` on `ln(n/n0)`. R² is computed on the log values of the points.
///
/// # Errors
/// Unequal lengths, an invalid band, or fewer than 2 points at distinct frequencies in the band.
pub fn fit_iso8608(n_cpm: &[f64], gd_m3: &[f64], opts: &IsoFitOptions) -> Result<IsoFit> {
    if n_cpm.len() != gd_m3.len() {
        return Err(Error::Length {
            what: "iso fit: PSD values against spatial frequencies".into(),
            expected: n_cpm.len(),
            found: gd_m3.len(),
        });
    }
    let (lo, hi) = error::band("iso_fit.band_cpm", opts.band_cpm.0, opts.band_cpm.1)?;
    let n0 = ISO_N0_CPM;
    let usable: Vec<usize> = (0..n_cpm.len())
        .filter(|&k| n_cpm[k] > 0.0 && n_cpm[k] >= lo && n_cpm[k] <= hi && gd_m3[k] > 0.0)
        .collect();
    // Groups of bins: u = ln(n/n0) of each bin, and y = ln(mean Gd) of the group.
    let mut groups: Vec<(Vec<f64>, f64)> = Vec::new();
    let mut sum_g = 0.0;
    let mut cur_band: Option<i64> = None;
    let mut cur_u: Vec<f64> = Vec::new();
    for &k in &usable {
        let u = (n_cpm[k] / n0).ln();
        let band = if opts.bands_per_octave == 0 {
            k as i64
        } else {
            (opts.bands_per_octave as f64 * u / std::f64::consts::LN_2).round() as i64
        };
        if cur_band != Some(band) && !cur_u.is_empty() {
            let cnt = cur_u.len() as f64;
            groups.push((std::mem::take(&mut cur_u), (sum_g / cnt).ln()));
            sum_g = 0.0;
        }
        cur_band = Some(band);
        cur_u.push(u);
        sum_g += gd_m3[k];
    }
    if !cur_u.is_empty() {
        let cnt = cur_u.len() as f64;
        groups.push((cur_u, (sum_g / cnt).ln()));
    }
    let np = groups.len() as f64;
    let ubar: Vec<f64> = groups
        .iter()
        .map(|g| g.0.iter().sum::<f64>() / g.0.len() as f64)
        .collect();
    let mu = ubar.iter().sum::<f64>() / np.max(1.0);
    let suu: f64 = ubar.iter().map(|u| (u - mu).powi(2)).sum();
    if groups.len() < 2 || suu <= 0.0 {
        return Err(Error::invalid(
            "iso_fit.band_cpm",
            format!(
                "only {} usable point(s) at distinct frequencies in [{lo}, {hi}] cycles/m; the fit \
                 needs at least 2",
                groups.len()
            ),
        ));
    }
    let my = groups.iter().map(|g| g.1).sum::<f64>() / np;
    let syy: f64 = groups.iter().map(|g| (g.1 - my).powi(2)).sum();
    // Model of group b at waviness w, less ln Gd(n0): ln mean_i exp(−w·u_i).
    let model = |w: f64, u: &[f64]| -> f64 {
        if u.len() == 1 {
            return -w * u[0];
        }
        // Factor out the largest term to keep the exponentials finite.
        let m = u.iter().map(|&x| -w * x).fold(f64::NEG_INFINITY, f64::max);
        m + (u.iter().map(|&x| (-w * x - m).exp()).sum::<f64>() / u.len() as f64).ln()
    };
    // For a given w the best ln Gd(n0) is the mean residual; returns (intercept, SS_res).
    let fit_at = |w: f64| -> (f64, f64) {
        let r: Vec<f64> = groups.iter().map(|g| g.1 - model(w, &g.0)).collect();
        let a = r.iter().sum::<f64>() / np;
        (a, r.iter().map(|x| (x - a).powi(2)).sum())
    };
    // Start from the linear regression on the group-mean abscissae (exact when every group is one
    // bin), then refine w by golden-section search on the exact band model.
    let suy: f64 = ubar
        .iter()
        .zip(&groups)
        .map(|(u, g)| (u - mu) * (g.1 - my))
        .sum();
    let mut w = -suy / suu;
    if groups.iter().any(|g| g.0.len() > 1) {
        let (mut a, mut b) = (w - 1.0, w + 1.0);
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        let (mut c, mut d) = (b - phi * (b - a), a + phi * (b - a));
        let (mut fc, mut fd) = (fit_at(c).1, fit_at(d).1);
        for _ in 0..100 {
            if fc < fd {
                b = d;
                d = c;
                fd = fc;
                c = b - phi * (b - a);
                fc = fit_at(c).1;
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + phi * (b - a);
                fd = fit_at(d).1;
            }
            if b - a < 1e-13 {
                break;
            }
        }
        w = 0.5 * (a + b);
    }
    let (intercept, ss_res) = fit_at(w);
    let r_squared = if syy > 0.0 { 1.0 - ss_res / syy } else { 1.0 };
    let gd_n0_m3 = intercept.exp();
    let gd_n0_w2_m3 = fit_at(2.0).0.exp();
    let class = iso_class(gd_n0_m3);
    let (class_lower_m3, class_upper_m3) = class_bounds_m3(class);
    Ok(IsoFit {
        gd_n0_m3,
        waviness: w,
        r_squared,
        class,
        class_lower_m3,
        class_upper_m3,
        gd_n0_w2_m3,
        class_w2: iso_class(gd_n0_w2_m3),
        points: groups.len(),
    })
}

impl RoadPsd {
    /// ISO 8608 fits of both tracks' estimates (see [`fit_iso8608`]).
    ///
    /// # Errors
    /// As [`fit_iso8608`], for either track.
    pub fn fit_iso8608(&self, opts: &IsoFitOptions) -> Result<TrackFits> {
        Ok(TrackFits {
            right: fit_iso8608(&self.n_cpm, &self.grr_m3, opts)?,
            left: fit_iso8608(&self.n_cpm, &self.gll_m3, opts)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::synth::{synthesize, SynthesisOptions};
    use crate::road::welch::{welch, Detrend, WelchOptions};
    use crate::road::{Coherence, RoadSpectrum, TrackPsd};

    #[test]
    fn iso_fit_recovers_the_power_law_and_class() {
        for (gd, w, class, seed) in [
            (256e-6, 2.0, IsoClass::C, 1u64),
            (40e-6, 2.5, IsoClass::B, 2u64),
        ] {
            let road = RoadSpectrum::new(
                TrackPsd::PowerLaw {
                    gd_n0_m3: gd,
                    n0_cpm: 0.1,
                    waviness: w,
                },
                Coherence::Independent,
                (0.005, 5.0),
            )
            .unwrap();
            let p = synthesize(&road, &SynthesisOptions::new(10_000.0, 0.1, seed)).unwrap();
            let opts = WelchOptions {
                segment_m: 204.8,
                overlap: 0.5,
                detrend: Detrend::Linear,
            };
            let est = welch(&p, &opts).unwrap();
            let fits = est.fit_iso8608(&IsoFitOptions::default()).unwrap();
            for fit in [fits.right, fits.left] {
                eprintln!(
                    "w = {w}: Gd(n0) {:.4e} ({:+.2} %), w {:.4}, R² {:.5}, w=2 Gd(n0) {:.4e}, \
                     {} points",
                    fit.gd_n0_m3,
                    100.0 * (fit.gd_n0_m3 / gd - 1.0),
                    fit.waviness,
                    fit.r_squared,
                    fit.gd_n0_w2_m3,
                    fit.points
                );
                // Bounds: Gd(n0) within 10 %, w within 0.05, R² > 0.995.
                assert!((fit.gd_n0_m3 / gd - 1.0).abs() < 0.10);
                assert!((fit.waviness - w).abs() < 0.05);
                assert!(fit.r_squared > 0.995);
                assert_eq!(fit.class, class);
                let (lo, hi) = class_bounds_m3(class);
                assert_eq!((fit.class_lower_m3, fit.class_upper_m3), (lo, hi));
                if w == 2.0 {
                    assert!((fit.gd_n0_w2_m3 / gd - 1.0).abs() < 0.10);
                    assert_eq!(fit.class_w2, class);
                }
            }
        }
    }

    #[test]
    fn iso_fit_of_an_exact_power_law_is_exact_and_classes_follow_the_bounds() {
        let n: Vec<f64> = (1..2000).map(|k| k as f64 * 0.002).collect();
        for b in [0, 3, 12] {
            let g: Vec<f64> = n.iter().map(|n| 1e-4 * (n / 0.1f64).powf(-2.5)).collect();
            let fit = fit_iso8608(
                &n,
                &g,
                &IsoFitOptions {
                    band_cpm: (0.011, 2.83),
                    bands_per_octave: b,
                },
            )
            .unwrap();
            // The band model makes the fit exact with or without band averaging.
            let tol = if b == 0 { 1e-12 } else { 1e-9 };
            assert!((fit.gd_n0_m3 / 1e-4 - 1.0).abs() < tol, "{b}: {fit:?}");
            assert!((fit.waviness - 2.5).abs() < tol, "{b}: {fit:?}");
        }
        assert_eq!(iso_class(1e-9), IsoClass::A);
        assert_eq!(iso_class(31.9e-6), IsoClass::A);
        assert_eq!(iso_class(32e-6), IsoClass::B);
        assert_eq!(iso_class(64e-6), IsoClass::B);
        assert_eq!(iso_class(131071e-6), IsoClass::G);
        assert_eq!(iso_class(131072e-6), IsoClass::H);
        assert_eq!(iso_class(1.0), IsoClass::H);
        let e = fit_iso8608(
            &n,
            &n,
            &IsoFitOptions {
                band_cpm: (5.0, 6.0),
                bands_per_octave: 3,
            },
        )
        .unwrap_err();
        assert_eq!(e.key(), Some("iso_fit.band_cpm"));
    }
}
