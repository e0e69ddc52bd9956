//! Spatial auto- and cross-spectra of a measured two-track profile by Welch's method
//! (paper Eqs. 16–19).
//!
//! [`RoadSpectrum::from_profile`](super::RoadSpectrum::from_profile) turns a profile into the road
//! spectrum a study runs on by this estimate; [`RoadPsd::fit_iso8608`] fits and classifies it.
//!
//! # Estimator
//!
//! The profile is cut into `K` segments of `M` samples (`M = round(segment_m/dx)`), each starting
//! `S = round(M·(1 − overlap))` samples after the previous one; samples after the last whole
//! segment are not used. Each segment is detrended (by default its least-squares line is removed;
//! see [`Detrend`]) to `d_j`, multiplied by the periodic Hann window `w_j = ½(1 − cos(2πj/M))` and transformed,
//! `X_k = Σ_j w_j·d_j·e^{−j2πjk/M}`. With `U = Σ_j w_j²` the one-sided spatial densities are
//!
//! ```text
//! G_RR(n_k) = c_k·dx/(U·K) · Σ_segments |X_R,k|²                [m³],   n_k = k/(M·dx)  [cycles/m]
//! G_LR(n_k) = c_k·dx/(U·K) · Σ_segments X_L,k·X_R,k*            (G_LR ∝ E[L·R*], docs/conventions.md)
//! c_k = 2 for 0 < k < M/2, c_k = 1 at n = 0 and at the Nyquist bin n = 1/(2dx) (M even)
//! ```
//!
//! for bins `k = 0 … ⌊M/2⌋`, spaced `Δn = 1/(M·dx)`.
//!
//! **Normalisation (Parseval).** The rectangle-rule integral of the estimate over all bins is
//! exactly the window-weighted mean square of the detrended segments,
//!
//! ```text
//! Σ_k G(n_k)·Δn = (1/K)·Σ_segments Σ_j w_j²·d_j² / Σ_j w_j²,
//! ```
//!
//! which is an unbiased estimate of the variance of a stationary profile (less what the linear
//! detrend removes at wavelengths comparable to the segment). The n = 0 bin holds only the leakage
//! left after detrending and is negligible; [`RoadPsd::variance_m2`] includes it. For a
//! sinusoid of amplitude A with a whole number k ≥ 2 of cycles per segment the integral is A²/2
//! exactly with [`Detrend::Mean`] or [`Detrend::None`], and within O(1/k²) with the linear detrend
//! (which also removes the sinusoid's small correlation with a straight line).
//!
//! **Coherence.** [`RoadPsd::coherence`] is the complex coherence `ρ = G_LR/√(G_LL·G_RR)` (the ratio
//! used by [`Coherence`](super::Coherence)); [`RoadPsd::msc`] is the magnitude-squared coherence
//! `γ² = |G_LR|²/(G_LL·G_RR) = |ρ|²`.
//!
//! **Degrees of freedom.** At interior bins each auto-spectrum estimate is distributed
//! approximately as `G·χ²_ν/ν` with (Welch 1967, for the Hann window actually used)
//!
//! ```text
//! ν = 2K / (1 + 2·Σ_{l=1}^{K−1} (1 − l/K)·c(l·S)),   c(s) = (Σ_j w_j·w_{j+s})² / (Σ_j w_j²)²,
//! ```
//!
//! about 1.89·K for 50 % overlap (c(M/2) = 1/36). The n = 0 and Nyquist bins have half as many.

use std::sync::Arc;

use realfft::{RealFftPlanner, RealToComplex};

use super::Profile;
use crate::error::{self, Error, Result};
use crate::linalg::C64;

/// Default Welch segment length, m.
pub const DEFAULT_SEGMENT_M: f64 = 102.4;

/// Default segment overlap, as a fraction of the segment.
pub const DEFAULT_OVERLAP: f64 = 0.5;

/// What is removed from each segment before windowing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Detrend {
    /// The least-squares straight line. Default.
    #[default]
    Linear,
    /// The segment mean only.
    Mean,
    /// Nothing.
    None,
}

/// Options of the Welch estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WelchOptions {
    /// Segment length, m; rounded to a whole number `M = round(segment_m/dx)` of samples (any `M`
    /// is allowed, not only powers of two). Default 102.4 m.
    pub segment_m: f64,
    /// Overlap of consecutive segments, a fraction in [0, 1). Default 0.5.
    pub overlap: f64,
    /// Detrending of each segment. Default linear.
    pub detrend: Detrend,
}

impl Default for WelchOptions {
    fn default() -> Self {
        WelchOptions {
            segment_m: DEFAULT_SEGMENT_M,
            overlap: DEFAULT_OVERLAP,
            detrend: Detrend::Linear,
        }
    }
}

/// How a [`RoadPsd`] was estimated.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "method", rename_all = "kebab-case")]
pub enum Estimator {
    /// The whole-profile tapered periodogram smoothed over constant relative bandwidth
    /// ([`super::smoothed`]), the default for a road spectrum from a profile.
    SmoothedPeriodogram(super::smoothed::SmoothedOptions),
    /// Welch's method (this module).
    Welch {
        /// Segment length, m.
        segment_m: f64,
        /// Overlap of consecutive segments, a fraction.
        overlap: f64,
        /// Segments averaged.
        segments: usize,
        /// The detrend of each segment.
        detrend: Detrend,
    },
}

impl Estimator {
    /// A one-line description for the terminal and the report.
    pub fn describe(&self) -> String {
        match self {
            Estimator::SmoothedPeriodogram(o) => format!(
                "whole-profile periodogram, linear detrend, Tukey taper {:.0} %, smoothed over \
                 1/{} octave bands of at least {} bins",
                o.taper_fraction * 100.0,
                o.bands_per_octave,
                o.min_bins
            ),
            Estimator::Welch {
                segment_m,
                overlap,
                segments,
                ..
            } => format!(
                "Welch, {segments} Hann segments of {segment_m:.1} m, {:.0} % overlap, linear detrend",
                overlap * 100.0
            ),
        }
    }
}

/// The frequencies one point of a [`RoadPsd`] stands for, and its statistical weight.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpectralBand {
    /// Lower edge, cycles/m.
    pub lo_cpm: f64,
    /// Upper edge, cycles/m; the band's width is the estimate's resolution there.
    pub hi_cpm: f64,
    /// Periodogram (or Welch) bins averaged.
    pub bins: usize,
    /// Degrees of freedom ν of each auto-spectrum value (relative standard deviation √(2/ν)).
    pub dof: f64,
}

/// An estimate of a two-track profile's spatial spectra (one-sided, m³ against cycles/m): Welch's
/// ([`welch`]) or the smoothed periodogram ([`super::smoothed::smoothed_periodogram`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RoadPsd {
    /// Spatial frequencies of the points, cycles/m: Welch's bins `n_k = k·Δn`, k = 0 … ⌊M/2⌋,
    /// or the smoothing bands' centres.
    pub n_cpm: Vec<f64>,
    /// Right track auto-PSD, m³.
    pub grr_m3: Vec<f64>,
    /// Left track auto-PSD, m³.
    pub gll_m3: Vec<f64>,
    /// Cross-PSD `G_LR ∝ E[L·R*]`, m³ (`G_RL = conj(G_LR)`).
    pub glr_m3: Vec<C64>,
    /// Complex coherence `ρ = G_LR/√(G_LL·G_RR)` (0 where either auto-PSD is 0).
    pub coherence: Vec<C64>,
    /// Magnitude-squared coherence `γ² = |G_LR|²/(G_LL·G_RR)`, in [0, 1].
    pub msc: Vec<f64>,
    /// Bin spacing `Δn = 1/(M·dx)`, cycles/m: the resolution of one segment (Welch) or of the
    /// whole record (periodogram).
    pub dn_cpm: f64,
    /// Sample spacing of the profile, m.
    pub dx_m: f64,
    /// Segment length M, samples (the whole record for the periodogram).
    pub segment_samples: usize,
    /// Step between segment starts S, samples.
    pub step_samples: usize,
    /// Number of segments averaged, K (1 for the periodogram).
    pub segments: usize,
    /// Statistical degrees of freedom ν of each auto-spectrum estimate at interior bins
    /// (Welch), or the smallest of the bands' (periodogram; [`RoadPsd::bands`] has each).
    pub dof: f64,
    /// Whether the profile had a single track (both tracks then equal, ρ = 1).
    pub single_track: bool,
    /// How the estimate was made.
    pub estimator: Estimator,
    /// Per point, the band it stands for and its degrees of freedom.
    pub bands: Vec<SpectralBand>,
    /// The lowest spatial frequency the estimate carries into a road spectrum, cycles/m: the
    /// band's lower edge or, for a record too short to resolve it, `min_cycles` per record
    /// (periodogram); the first bin at or above 0 (Welch, whose road table then starts at its
    /// first bin inside the band).
    pub lowest_resolved_cpm: f64,
}

/// The segmentation of a profile of `n` samples.
#[derive(Debug, Clone, Copy)]
struct Segmentation {
    m: usize,
    step: usize,
    count: usize,
}

fn segmentation(n: usize, dx: f64, opts: &WelchOptions) -> Result<Segmentation> {
    error::positive("segment_m", opts.segment_m)?;
    error::finite("overlap", opts.overlap)?;
    if !(0.0..1.0).contains(&opts.overlap) {
        return Err(Error::invalid(
            "overlap",
            format!(
                "the segment overlap must be a fraction in [0, 1), got {}",
                opts.overlap
            ),
        ));
    }
    let m_f = (opts.segment_m / dx).round();
    if m_f < 4.0 {
        return Err(Error::invalid(
            "segment_m",
            format!(
                "a segment of {} m is only {} samples at a spacing of {} m; it needs at least 4",
                opts.segment_m, m_f, dx
            ),
        ));
    }
    if m_f > n as f64 {
        return Err(Error::invalid(
            "segment_m",
            format!(
                "the profile is {} m long ({} samples at {} m), shorter than one segment of {} m \
                 ({} samples); use a shorter segment_m",
                round9((n.saturating_sub(1)) as f64 * dx),
                n,
                dx,
                opts.segment_m,
                m_f
            ),
        ));
    }
    let m = m_f as usize;
    let step = ((m as f64 * (1.0 - opts.overlap)).round() as usize).clamp(1, m);
    let count = (n - m) / step + 1;
    Ok(Segmentation { m, step, count })
}

/// `x` rounded to 9 decimals, for messages (so 499·0.1 prints as 49.9).
fn round9(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// The periodic Hann window of length m.
fn hann(m: usize) -> Vec<f64> {
    (0..m)
        .map(|j| 0.5 * (1.0 - (2.0 * std::f64::consts::PI * j as f64 / m as f64).cos()))
        .collect()
}

/// Welch's equivalent degrees of freedom for `count` segments of window `w` stepped by `step`.
fn welch_dof(w: &[f64], step: usize, count: usize) -> f64 {
    let u: f64 = w.iter().map(|x| x * x).sum();
    let mut s = 0.0;
    for l in 1..count {
        let shift = l * step;
        if shift >= w.len() {
            break;
        }
        let c: f64 = (0..w.len() - shift).map(|j| w[j] * w[j + shift]).sum();
        s += (1.0 - l as f64 / count as f64) * (c / u).powi(2);
    }
    2.0 * count as f64 / (1.0 + 2.0 * s)
}

/// The FFT plan, window and buffers for one segment length, reused across segments and tracks.
struct SegmentTransform {
    fft: Arc<dyn RealToComplex<f64>>,
    window: Vec<f64>,
    /// Centred abscissa `t_j = j − (M−1)/2` for the detrend, and `Σ t_j²`.
    t: Vec<f64>,
    stt: f64,
    detrend: Detrend,
    input: Vec<f64>,
    scratch: Vec<C64>,
}

impl SegmentTransform {
    fn new(m: usize, detrend: Detrend) -> Self {
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(m);
        let c = 0.5 * (m as f64 - 1.0);
        let t: Vec<f64> = (0..m).map(|j| j as f64 - c).collect();
        let stt = t.iter().map(|x| x * x).sum();
        SegmentTransform {
            detrend,
            input: fft.make_input_vec(),
            scratch: fft.make_scratch_vec(),
            fft,
            window: hann(m),
            t,
            stt,
        }
    }

    /// Detrends, windows and transforms `seg` into `out` (length M/2 + 1).
    fn transform(&mut self, seg: &[f64], out: &mut [C64]) {
        let m = seg.len() as f64;
        let (mean, slope) = match self.detrend {
            Detrend::None => (0.0, 0.0),
            Detrend::Mean => (seg.iter().sum::<f64>() / m, 0.0),
            Detrend::Linear => (
                seg.iter().sum::<f64>() / m,
                seg.iter().zip(&self.t).map(|(x, t)| x * t).sum::<f64>() / self.stt,
            ),
        };
        for (((y, &x), &t), &w) in self
            .input
            .iter_mut()
            .zip(seg)
            .zip(&self.t)
            .zip(&self.window)
        {
            *y = (x - mean - slope * t) * w;
        }
        self.fft
            .process_with_scratch(&mut self.input, out, &mut self.scratch)
            .expect("buffer lengths match the plan");
    }
}

/// Welch estimate of the spatial auto-, cross-spectra and coherence of a two-track profile.
///
/// See the module documentation for the estimator, its normalisation and degrees of freedom.
///
/// # Errors
/// `segment_m` not positive, shorter than 4 samples, or longer than the profile (the message names
/// both lengths); `overlap` outside [0, 1); an invalid profile.
pub fn welch(profile: &Profile, opts: &WelchOptions) -> Result<RoadPsd> {
    profile.validate()?;
    let dx = profile.dx_m;
    let n = profile.len();
    let seg = segmentation(n, dx, opts)?;
    let m = seg.m;
    let bins = m / 2 + 1;
    let mut tr = SegmentTransform::new(m, opts.detrend);
    let u: f64 = tr.window.iter().map(|w| w * w).sum();
    let dof = welch_dof(&tr.window, seg.step, seg.count);

    let single = profile.single_track || profile.right_m == profile.left_m;
    let mut xr = vec![C64::new(0.0, 0.0); bins];
    let mut xl = vec![C64::new(0.0, 0.0); bins];
    let mut srr = vec![0.0; bins];
    let mut sll = vec![0.0; bins];
    let mut slr = vec![C64::new(0.0, 0.0); bins];
    for s in 0..seg.count {
        let range = s * seg.step..s * seg.step + m;
        tr.transform(&profile.right_m[range.clone()], &mut xr);
        if single {
            for k in 0..bins {
                srr[k] += xr[k].norm_sqr();
            }
        } else {
            tr.transform(&profile.left_m[range], &mut xl);
            for k in 0..bins {
                srr[k] += xr[k].norm_sqr();
                sll[k] += xl[k].norm_sqr();
                slr[k] += xl[k] * xr[k].conj();
            }
        }
    }
    if single {
        sll.clone_from(&srr);
        slr = srr.iter().map(|&p| C64::new(p, 0.0)).collect();
    }

    let base = dx / (u * seg.count as f64);
    let scale = |k: usize| {
        if k == 0 || (m % 2 == 0 && k == m / 2) {
            base
        } else {
            2.0 * base
        }
    };
    let dn = 1.0 / (m as f64 * dx);
    let n_cpm: Vec<f64> = (0..bins).map(|k| k as f64 * dn).collect();
    let grr_m3: Vec<f64> = (0..bins).map(|k| srr[k] * scale(k)).collect();
    let gll_m3: Vec<f64> = (0..bins).map(|k| sll[k] * scale(k)).collect();
    let glr_m3: Vec<C64> = (0..bins).map(|k| slr[k] * scale(k)).collect();
    let mut coherence = Vec::with_capacity(bins);
    let mut msc = Vec::with_capacity(bins);
    for k in 0..bins {
        let d = grr_m3[k] * gll_m3[k];
        if d > 0.0 {
            let mut rho = glr_m3[k] / d.sqrt();
            // |ρ| ≤ 1 by Cauchy–Schwarz; only rounding can push it over.
            if rho.norm() > 1.0 {
                rho /= rho.norm();
            }
            coherence.push(rho);
            msc.push(rho.norm_sqr());
        } else {
            coherence.push(C64::new(0.0, 0.0));
            msc.push(0.0);
        }
    }
    let bands = n_cpm
        .iter()
        .enumerate()
        .map(|(k, &nk)| SpectralBand {
            lo_cpm: (nk - 0.5 * dn).max(0.0),
            hi_cpm: nk + 0.5 * dn,
            bins: 1,
            dof: if k == 0 || (m % 2 == 0 && k == m / 2) {
                0.5 * dof
            } else {
                dof
            },
        })
        .collect();
    Ok(RoadPsd {
        estimator: Estimator::Welch {
            segment_m: m as f64 * dx,
            overlap: opts.overlap,
            segments: seg.count,
            detrend: opts.detrend,
        },
        bands,
        lowest_resolved_cpm: 0.0,
        n_cpm,
        grr_m3,
        gll_m3,
        glr_m3,
        coherence,
        msc,
        dn_cpm: dn,
        dx_m: dx,
        segment_samples: m,
        step_samples: seg.step,
        segments: seg.count,
        dof,
        single_track: single,
    })
}

impl RoadPsd {
    /// Segment length M·dx, m.
    pub fn segment_m(&self) -> f64 {
        self.segment_samples as f64 * self.dx_m
    }

    /// Rectangle-rule integrals `Σ_k G(n_k)·Δn` over all bins, (right, left), m²: for Welch the
    /// window-weighted variance of the detrended profile (module documentation); for the
    /// periodogram `Σ_b G(n_b)·(hi_b − lo_b)` over its bands.
    pub fn variance_m2(&self) -> (f64, f64) {
        match self.estimator {
            Estimator::Welch { .. } => (
                self.grr_m3.iter().sum::<f64>() * self.dn_cpm,
                self.gll_m3.iter().sum::<f64>() * self.dn_cpm,
            ),
            Estimator::SmoothedPeriodogram(_) => {
                let w = |g: &[f64]| -> f64 {
                    g.iter()
                        .zip(&self.bands)
                        .map(|(g, b)| g * (b.hi_cpm - b.lo_cpm))
                        .sum()
                };
                (w(&self.grr_m3), w(&self.gll_m3))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::synth::{synthesize, Realisation, SynthesisOptions};
    use crate::road::{ClassBound, Coherence, IsoClass, RoadSpectrum, TrackPsd};
    use std::f64::consts::PI;

    fn wopts(segment_m: f64, overlap: f64) -> WelchOptions {
        WelchOptions {
            segment_m,
            overlap,
            detrend: Detrend::Linear,
        }
    }

    /// A deterministic N(0, 1) stream for the tests (ChaCha8 + Box–Muller).
    fn gaussian(seed: u64, n: usize) -> Vec<f64> {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut u = || ((rng.next_u64() >> 11) as f64 + 1.0) * (1.0 / (1u64 << 53) as f64);
        (0..n)
            .map(|_| (-2.0 * u().ln()).sqrt() * (2.0 * PI * u()).cos())
            .collect()
    }

    fn argmax(v: &[f64]) -> usize {
        (0..v.len()).max_by(|&a, &b| v[a].total_cmp(&v[b])).unwrap()
    }

    #[test]
    fn sinusoid_on_a_bin_integrates_to_its_variance_at_the_right_n() {
        // dx = 0.05 m, M = 1024 (51.2 m): 25 cycles per segment puts the line on bin 25.
        let (dx, m, a, alpha) = (0.05, 1024usize, 0.01, 0.7);
        let n_line = 25.0 / (m as f64 * dx);
        let x: Vec<f64> = (0..40_000).map(|j| j as f64 * dx).collect();
        let right: Vec<f64> = x
            .iter()
            .map(|x| a * (2.0 * PI * n_line * x).sin())
            .collect();
        let left: Vec<f64> = x
            .iter()
            .map(|x| a * (2.0 * PI * n_line * x + alpha).sin())
            .collect();
        let p = Profile::two_track(dx, right, left).unwrap();
        for (detrend, tol) in [
            (Detrend::Mean, 1e-12),
            (Detrend::None, 1e-12),
            (Detrend::Linear, 1e-3),
        ] {
            let opts = WelchOptions {
                detrend,
                ..wopts(m as f64 * dx, 0.5)
            };
            let est = welch(&p, &opts).unwrap();
            assert_eq!(est.segment_samples, m);
            let (vr, vl) = est.variance_m2();
            // Whole number of cycles per segment: Σ G Δn = A²/2 exactly (to rounding) when the
            // segment is not detrended or only its (zero) mean removed. A linear detrend removes the
            // sinusoid's own small correlation with the line t (slope ≈ 6A/(π·k·M) for k cycles) and
            // so alters the power by O((1/k)²): bound 1e-3 at k = 25.
            assert!((vr / (a * a / 2.0) - 1.0).abs() < tol, "{detrend:?} {vr}");
            assert!((vl / (a * a / 2.0) - 1.0).abs() < tol, "{detrend:?} {vl}");
            let k = argmax(&est.grr_m3);
            assert_eq!(k, 25);
            assert!((est.n_cpm[k] - n_line).abs() < 1e-12);
            // L leads R by α in phase: G_LR ∝ E[L·R*] has phase +α, and the line is fully
            // coherent.
            assert!((est.coherence[k].arg() - alpha).abs() < tol, "{detrend:?}");
            assert!((est.msc[k] - 1.0).abs() < tol, "{detrend:?}");
        }
    }

    #[test]
    fn sinusoid_off_bin_integrates_to_its_variance_within_half_a_percent() {
        let (dx, a) = (0.1, 0.003);
        let n_line = 0.3712; // 38.01 cycles in a 102.4 m segment
        let y: Vec<f64> = (0..50_000)
            .map(|j| a * (2.0 * PI * n_line * j as f64 * dx + 0.3).cos())
            .collect();
        let est = welch(
            &Profile::single_track(dx, y).unwrap(),
            &WelchOptions::default(),
        )
        .unwrap();
        let (v, _) = est.variance_m2();
        let rel = v / (a * a / 2.0) - 1.0;
        assert!(rel.abs() < 5e-3, "relative error {rel}");
        let k = argmax(&est.grr_m3);
        assert!((est.n_cpm[k] - n_line).abs() <= est.dn_cpm / 2.0);
    }

    #[test]
    fn parseval_holds_exactly_for_the_window_weighted_mean_square() {
        // Independent reference: detrend, window and sum squares directly, segment by segment.
        let dx = 0.2;
        let x = gaussian(7, 3001);
        let y: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(j, v)| v + 0.01 * j as f64)
            .collect();
        let opts = wopts(60.0, 0.3);
        let est = welch(&Profile::single_track(dx, y.clone()).unwrap(), &opts).unwrap();
        let (m, s, kseg) = (est.segment_samples, est.step_samples, est.segments);
        assert_eq!((m, s), (300, 210));
        let w = hann(m);
        let u: f64 = w.iter().map(|w| w * w).sum();
        let mut acc = 0.0;
        for seg in 0..kseg {
            let d = &y[seg * s..seg * s + m];
            // Least squares line by the normal equations.
            let (mut sx, mut sxx, mut sy, mut sxy) = (0.0, 0.0, 0.0, 0.0);
            for (j, v) in d.iter().enumerate() {
                let t = j as f64;
                sx += t;
                sxx += t * t;
                sy += v;
                sxy += t * v;
            }
            let mf = m as f64;
            let b = (mf * sxy - sx * sy) / (mf * sxx - sx * sx);
            let a0 = (sy - b * sx) / mf;
            acc += d
                .iter()
                .enumerate()
                .map(|(j, v)| (w[j] * (v - a0 - b * j as f64)).powi(2))
                .sum::<f64>()
                / u;
        }
        let reference = acc / kseg as f64;
        let (v, _) = est.variance_m2();
        assert!((v / reference - 1.0).abs() < 1e-12, "{v} vs {reference}");
    }

    #[test]
    fn white_noise_level_is_variance_times_2dx_within_chi_square_bounds() {
        let (dx, sigma) = (0.05, 0.004);
        let r: Vec<f64> = gaussian(11, 1 << 17).iter().map(|v| sigma * v).collect();
        let l: Vec<f64> = gaussian(12, 1 << 17).iter().map(|v| sigma * v).collect();
        let est = welch(&Profile::two_track(dx, r, l).unwrap(), &wopts(51.2, 0.5)).unwrap();
        let level = sigma * sigma * 2.0 * dx;
        let kseg = est.segments as f64;
        // Periodic Hann at 50 %: Σ_{j<M/2} w_j·w_(j+M/2) = M/16 and Σw² = 3M/8, so c = 1/36.
        let expect_dof = 2.0 * kseg / (1.0 + 2.0 * (1.0 - 1.0 / kseg) / 36.0);
        assert!((est.dof / expect_dof - 1.0).abs() < 2e-3, "{}", est.dof);
        let interior = 1..est.n_cpm.len() - 1;
        let sd = (2.0 / est.dof).sqrt();
        // Every interior bin within ±5σ of the χ²_ν/ν distribution (K = 255, ν ≈ 483, σ ≈ 0.064).
        let mut worst: f64 = 0.0;
        for k in interior.clone() {
            for g in [est.grr_m3[k], est.gll_m3[k]] {
                worst = worst.max((g / level - 1.0).abs());
            }
        }
        assert!(worst < 5.0 * sd, "worst bin {worst}, bound {}", 5.0 * sd);
        // Mean over all b interior bins: adjacent Hann bins are correlated (4/9, 1/36), so the
        // effective dof is ν·b/(1 + 8/9 + 1/18); bound 4σ, plus the sampling error of σ² itself.
        let b = interior.len() as f64;
        let mean_r = est.grr_m3[interior.clone()].iter().sum::<f64>() / b;
        let dof_eff = est.dof * b / (1.0 + 8.0 / 9.0 + 1.0 / 18.0);
        let bound = 4.0 * (2.0 / dof_eff).sqrt();
        assert!(
            (mean_r / level - 1.0).abs() < bound,
            "mean level error {}, bound {bound}",
            mean_r / level - 1.0
        );
        // Independent tracks: |ρ|² averages 1/K_eff; the band-averaged coherence is near 0.
        let mean_rho: C64 = est.coherence[interior.clone()].iter().sum::<C64>() / b;
        assert!(mean_rho.norm() < 4.0 * (2.0 / dof_eff).sqrt(), "{mean_rho}");
    }

    #[test]
    fn errors_name_the_parameter_and_the_lengths() {
        let p = Profile::single_track(0.1, vec![0.0; 500]).unwrap();
        let too_long = welch(&p, &wopts(102.4, 0.5)).unwrap_err();
        assert_eq!(too_long.key(), Some("segment_m"));
        let msg = too_long.to_string();
        assert!(
            msg.contains("49.9 m") && msg.contains("1024 samples"),
            "{msg}"
        );
        for overlap in [1.0, -0.1, f64::NAN] {
            let e = welch(&p, &wopts(10.0, overlap)).unwrap_err();
            assert_eq!(e.key(), Some("overlap"), "{e}");
        }
        for segment_m in [0.0, -1.0] {
            let e = welch(&p, &wopts(segment_m, 0.5)).unwrap_err();
            assert_eq!(e.key(), Some("segment_m"));
        }
        assert!(welch(&p, &wopts(0.2, 0.0)).is_err());
    }

    /// Per-band comparison of a Welch estimate with the target road.
    struct BandCheck {
        worst_psd: f64,
        worst_psd_bound: f64,
        worst_rho: f64,
        worst_rho_bound: f64,
    }

    /// Third-octave bands over [lo, hi]: relative error of the band-averaged PSD against the target
    /// averaged over the same bins, and the band coherence Re ΣG_LR/√(ΣG_LL·ΣG_RR) against the
    /// target's. Bounds: PSD k·√(2/dof_eff) + bias, coherence k·(1 − ρ²)·√(2/dof_eff) + bias, with
    /// dof_eff = ν·b/(1 + 8/9 + 1/18) for b bins.
    fn check_bands(est: &RoadPsd, road: &RoadSpectrum, lo: f64, hi: f64, k: f64) -> BandCheck {
        let mut out = BandCheck {
            worst_psd: 0.0,
            worst_psd_bound: 0.0,
            worst_rho: 0.0,
            worst_rho_bound: 0.0,
        };
        let mut c = lo;
        while c * 2f64.powf(1.0 / 6.0) <= hi {
            let (a, b) = (c * 2f64.powf(-1.0 / 6.0), c * 2f64.powf(1.0 / 6.0));
            let idx: Vec<usize> = (0..est.n_cpm.len())
                .filter(|&i| est.n_cpm[i] >= a && est.n_cpm[i] < b)
                .collect();
            c *= 2f64.powf(1.0 / 3.0);
            if idx.is_empty() {
                continue;
            }
            let nb = idx.len() as f64;
            let dof_eff = est.dof * nb / (1.0 + 8.0 / 9.0 + 1.0 / 18.0);
            let sd = (2.0 / dof_eff).sqrt();
            let sum = |f: &dyn Fn(usize) -> f64| idx.iter().map(|&i| f(i)).sum::<f64>();
            let (er, el) = (sum(&|i| est.grr_m3[i]), sum(&|i| est.gll_m3[i]));
            let elr = sum(&|i| est.glr_m3[i].re);
            let t = |i: usize| road.spatial(est.n_cpm[i]);
            let (tr, tl) = (sum(&|i| t(i).rr), sum(&|i| t(i).ll));
            let tlr = sum(&|i| t(i).lr.re);
            // Allowance for the Hann window's smoothing of a steep spectrum: the window's second
            // moment is Δn²/3, so the curvature bias is ≈ ½·(G''/G)·Δn²/3 = (Δn/n)² for n⁻²;
            // allowed six times over.
            let bias = 6.0 * (est.dn_cpm / (a * b).sqrt()).powi(2);
            for rel in [er / tr - 1.0, el / tl - 1.0] {
                let bound = k * sd + bias;
                if rel.abs() / bound > out.worst_psd / out.worst_psd_bound.max(1e-300) {
                    out.worst_psd = rel.abs();
                    out.worst_psd_bound = bound;
                }
                assert!(
                    rel.abs() < bound,
                    "PSD band {a:.4}–{b:.4}: rel error {rel:.4}, bound {bound:.4}"
                );
            }
            let rho_est = elr / (er * el).sqrt();
            let rho_t = tlr / (tr * tl).sqrt();
            // + 0.01 for the ratio estimator's own bias, ~(1 − ρ²)/K_eff, and ρ's variation
            // across the band.
            let bound = k * (1.0 - rho_t * rho_t) * sd + bias + 0.01;
            let err = (rho_est - rho_t).abs();
            if err / bound > out.worst_rho / out.worst_rho_bound.max(1e-300) {
                out.worst_rho = err;
                out.worst_rho_bound = bound;
            }
            assert!(
                err < bound,
                "coherence band {a:.4}–{b:.4}: {rho_est:.4} vs {rho_t:.4}, bound {bound:.4}"
            );
        }
        out
    }

    #[test]
    fn welch_of_a_synthesised_iso_b_isotropic_road_matches_the_target() {
        let road = RoadSpectrum::new(
            TrackPsd::iso8608(IsoClass::B, ClassBound::Mean),
            Coherence::Isotropic {
                track_spacing_m: 1.6,
                waviness: 2.0,
            },
            (0.011, 2.83),
        )
        .unwrap();
        // 20 km at 0.25 m: 80 000 samples, lines up to Nyquist 2 cycles/m; 128 m segments give
        // K = 311, ν ≈ 589. Third-octave bands over 0.05–1.9 cycles/m, k = 4.
        for realisation in [Realisation::RandomPhase, Realisation::Gaussian] {
            let mut opts = SynthesisOptions::new(20_000.0, 0.25, 2024);
            opts.realisation = realisation;
            let profile = synthesize(&road, &opts).unwrap();
            let est = welch(&profile, &wopts(128.0, 0.5)).unwrap();
            assert_eq!(est.segments, 311);
            let c = check_bands(&est, &road, 0.05, 1.9, 4.0);
            eprintln!(
                "ISO B {realisation:?}: ν = {:.1}, worst PSD band error {:.4} (its bound {:.4}), \
                 worst coherence error {:.4} (its bound {:.4})",
                est.dof, c.worst_psd, c.worst_psd_bound, c.worst_rho, c.worst_rho_bound
            );
        }
    }

    #[test]
    fn welch_of_an_exact_synthesis_with_complex_coherence_matches_the_target() {
        let road = RoadSpectrum {
            right: TrackPsd::iso8608(IsoClass::C, ClassBound::Mean),
            left: TrackPsd::PowerLaw {
                gd_n0_m3: 100e-6,
                n0_cpm: 0.1,
                waviness: 2.5,
            },
            coherence: Coherence::Table {
                n_cpm: vec![0.0, 1.0],
                rho: vec![C64::from_polar(0.8, 0.6), C64::from_polar(0.2, -0.4)],
            },
            band_cpm: (0.011, 2.83),
        };
        let mut opts = SynthesisOptions::new(8_000.0, 0.2, 5);
        opts.realisation = Realisation::Exact;
        let profile = synthesize(&road, &opts).unwrap();
        let est = welch(&profile, &wopts(102.4, 0.5)).unwrap();
        // Complex coherence, band by band, against the target ρ weighted the same way.
        let mut worst: f64 = 0.0;
        let mut c = 0.05;
        while c < 2.0 {
            let idx: Vec<usize> = (0..est.n_cpm.len())
                .filter(|&i| est.n_cpm[i] >= c / 1.26 && est.n_cpm[i] < c * 1.26)
                .collect();
            let mut g = [C64::new(0.0, 0.0); 3];
            let mut t = [C64::new(0.0, 0.0); 3];
            for &i in &idx {
                let s = road.spatial(est.n_cpm[i]);
                g[0] += est.grr_m3[i];
                g[1] += est.gll_m3[i];
                g[2] += est.glr_m3[i];
                t[0] += s.rr;
                t[1] += s.ll;
                t[2] += s.lr;
            }
            let re = g[2] / (g[0] * g[1]).sqrt();
            let rt = t[2] / (t[0] * t[1]).sqrt();
            worst = worst.max((re - rt).norm());
            c *= 1.59;
        }
        // Exact amplitudes and coherence-realising phases leave only leakage between lines inside
        // each segment: bound 0.05 on the complex band coherence.
        eprintln!("exact complex-coherence synthesis: worst band |Δρ| {worst:.4}");
        assert!(worst < 0.05, "{worst}");
    }
}
