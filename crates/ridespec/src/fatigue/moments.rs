//! The spectral moments a fatigue estimate needs, from a one-sided PSD on a grid.

use crate::error::{Error, Result};
use crate::stats::SpectralStats;

/// Negative PSD values down to this fraction of the largest value are rounding (a response PSD
/// is a sum of terms that cancel where it is small) and are taken as zero.
pub const NEGATIVE_ROUNDING: f64 = 1e-9;

/// The spectral moments of a one-sided PSD `G(f)` (unit²/Hz) in the Hz convention of
/// [`crate::stats`], `m_i = ∫ f^i G(f) df`, including the fractional ones of the α0.75 weighting,
/// and the rates and bandwidth parameters built from them:
///
/// ```text
/// ν0+ = √(m2/m0)                      zero up-crossings per second
/// νp  = √(m4/m2)                      peaks (maxima) per second
/// α1  = m1/√(m0·m2)                   α2 = m2/√(m0·m4) (the irregularity factor)
/// α0.75 = m0.75/√(m0·m1.5)
/// ```
///
/// `0 ≤ α2 ≤ α1 ≤ 1` and `α2 ≤ α0.75`; all tend to 1 for a narrow-band process.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FatigueMoments {
    /// `m0 = σ²`, unit².
    pub m0: f64,
    /// `m0.75`, unit²·Hz^0.75.
    pub m0_75: f64,
    /// `m1`, unit²·Hz.
    pub m1: f64,
    /// `m1.5`, unit²·Hz^1.5.
    pub m1_5: f64,
    /// `m2`, unit²·Hz².
    pub m2: f64,
    /// `m4`, unit²·Hz⁴.
    pub m4: f64,
}

impl FatigueMoments {
    /// The moments of `psd` (one-sided, unit²/Hz) on `freqs_hz` (Hz, not negative) with
    /// quadrature weights `quad_weights` (`∫ G df ≈ Σ_j w_j G_j`; [`crate::spectral::trapezoid_weights`]
    /// gives the trapezoid rule over a band, as the study's RMS uses). The integer moments are the
    /// sums of [`crate::stats::spectral_moment`]. Negative PSD values of rounding size (above
    /// [`NEGATIVE_ROUNDING`] times the largest value) are taken as zero.
    ///
    /// # Errors
    ///
    /// [`Error::Length`] when the three slices differ in length; [`Error::InvalidParameter`]
    /// (`psd`) for an empty PSD, a PSD value that is not finite or is negative beyond rounding,
    /// a frequency that is negative or not finite, or a weight that is negative or not finite.
    pub fn from_psd(psd: &[f64], freqs_hz: &[f64], quad_weights: &[f64]) -> Result<Self> {
        if psd.is_empty() {
            return Err(Error::invalid("psd", "the PSD is empty"));
        }
        for (what, v) in [
            ("frequencies", freqs_hz),
            ("quadrature weights", quad_weights),
        ] {
            if v.len() != psd.len() {
                return Err(Error::Length {
                    what: format!("PSD {what}"),
                    expected: psd.len(),
                    found: v.len(),
                });
            }
        }
        let bad = |what: &str, j: usize, x: f64| {
            Error::invalid(
                "psd",
                format!("{what} {j} is {x}: it must be finite and not negative"),
            )
        };
        let largest = psd.iter().fold(0.0_f64, |a, &g| a.max(g.abs()));
        for j in 0..psd.len() {
            if !(psd[j].is_finite() && psd[j] >= -NEGATIVE_ROUNDING * largest) {
                return Err(bad("PSD value", j, psd[j]));
            }
            if !(freqs_hz[j].is_finite() && freqs_hz[j] >= 0.0) {
                return Err(bad("frequency", j, freqs_hz[j]));
            }
            if !(quad_weights[j].is_finite() && quad_weights[j] >= 0.0) {
                return Err(bad("quadrature weight", j, quad_weights[j]));
            }
        }
        let f075: Vec<f64> = freqs_hz.iter().map(|f| f.powf(0.75)).collect();
        Ok(Self::from_checked(psd, freqs_hz, quad_weights, &f075))
    }

    /// The moments of a PSD whose values, frequencies and weights are checked, with
    /// `f075[j] = freqs_hz[j]^0.75` given (a study reuses it for every PSD on its grid).
    /// Negative values are taken as zero; a NaN makes the moments NaN.
    pub(crate) fn from_checked(
        psd: &[f64],
        freqs_hz: &[f64],
        quad_weights: &[f64],
        f075: &[f64],
    ) -> Self {
        let (mut m0, mut m0_75, mut m1, mut m1_5, mut m2, mut m4) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for j in 0..psd.len() {
            // Not `max`: a NaN must propagate to the moments, not vanish.
            let g = if psd[j] < 0.0 { 0.0 } else { psd[j] };
            let a = g * quad_weights[j];
            if a == 0.0 {
                continue;
            }
            let f = freqs_hz[j];
            let f2 = f * f;
            m0 += a;
            m0_75 += a * f075[j];
            m1 += a * f;
            m1_5 += a * f075[j] * f075[j];
            m2 += a * f2;
            m4 += a * f2 * f2;
        }
        FatigueMoments {
            m0,
            m0_75,
            m1,
            m1_5,
            m2,
            m4,
        }
    }

    /// [`FatigueMoments::from_psd`] with the trapezoid rule over the whole grid.
    ///
    /// # Errors
    ///
    /// As [`FatigueMoments::from_psd`].
    pub fn from_psd_trapezoid(psd: &[f64], freqs_hz: &[f64]) -> Result<Self> {
        if freqs_hz.len() != psd.len() {
            return Err(Error::Length {
                what: "PSD frequencies".into(),
                expected: psd.len(),
                found: freqs_hz.len(),
            });
        }
        let w = crate::spectral::trapezoid_weights(freqs_hz, None);
        Self::from_psd(psd, freqs_hz, &w)
    }

    /// The rates and bandwidths of [`crate::stats`] (`ν0+`, `νp`, α2, Vanmarcke's q, σ).
    pub fn stats(&self) -> SpectralStats {
        SpectralStats::from_moments(self.m0, self.m1, self.m2, self.m4)
    }

    /// `ν0+ = √(m2/m0)`, Hz (0 for a zero PSD).
    pub fn zero_upcrossing_hz(&self) -> f64 {
        self.stats().zero_upcrossing_hz
    }

    /// `νp = √(m4/m2)`, Hz (0 for a zero PSD).
    pub fn peak_rate_hz(&self) -> f64 {
        self.stats().peak_rate_hz
    }

    /// `α1 = m1/√(m0·m2)` (0 for a zero PSD).
    pub fn alpha1(&self) -> f64 {
        ratio(self.m1, self.m0 * self.m2)
    }

    /// `α2 = m2/√(m0·m4)`, the irregularity factor (0 for a zero PSD).
    pub fn alpha2(&self) -> f64 {
        ratio(self.m2, self.m0 * self.m4)
    }

    /// `α0.75 = m0.75/√(m0·m1.5)` (0 for a zero PSD).
    pub fn alpha075(&self) -> f64 {
        ratio(self.m0_75, self.m0 * self.m1_5)
    }
}

/// `num/√den`, at most 1 (the bandwidth parameters are ≤ 1 by Cauchy–Schwarz; rounding can
/// overshoot), 0 when either is zero.
fn ratio(num: f64, den: f64) -> f64 {
    if num <= 0.0 || den <= 0.0 {
        0.0
    } else {
        (num / den.sqrt()).min(1.0)
    }
}
