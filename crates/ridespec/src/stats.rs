//! Spectral statistics of a stationary Gaussian response: moments, Rice's crossing and peak rates,
//! bandwidth measures, exceedance probabilities and the expected largest peak.
//!
//! # Moments
//!
//! The moments are taken in **Hz**, of the one-sided PSD `G(f)` (unit²/Hz,
//! docs/conventions.md#spectra):
//!
//! ```text
//! m_k = ∫₀^∞ f^k G(f) df            m0 = σ² (the mean square)
//! ```
//!
//! so that Rice's formulas carry no factors of 2π:
//!
//! ```text
//! ν0+ = √(m2/m0)            mean rate of zero up-crossings, Hz
//! νp  = √(m4/m2)            mean rate of peaks (maxima), Hz
//! α   = ν0+/νp = m2/√(m0·m4)            irregularity factor, 0 < α ≤ 1 (1: narrow band)
//! q   = √(1 − m1²/(m0·m2))              Vanmarcke's bandwidth, 0 ≤ q < 1 (0: narrow band)
//! ```
//!
//! (With angular moments `λ_k = ∫ ω^k G df = (2π)^k m_k` the rates in rad/s are 2π times these.)
//! On a grid, `m_k ≈ Σ_j f_j^k G_j dq_j` with quadrature weights `dq` from
//! [`crate::spectral::trapezoid_weights`], or unit weights with line powers (unit²) for a discrete
//! spectrum.
//!
//! Nothing here panics. A ratio whose numerator or denominator is zero is reported as 0, so a
//! zero PSD has zero moments, zero rates, α = 0 and q = 0, and a PSD concentrated at 0 Hz has
//! ν0+ = 0; no NaN arises from zeros. NaN in the input propagates.
//!
//! # Extremes
//!
//! For a zero-mean Gaussian x of standard deviation σ = √m0, `P(|x| > a) = erfc(a/(σ√2))` and
//! `P(x < b) = ½·erfc(−b/(σ√2))` (`puruspe::erfc`). Wheel lift-off, `F_dyn < −F_static`, is the
//! one-sided case.
//!
//! The expected largest peak over an exposure `T` uses Davenport's (1964) peak factor for
//! Poisson up-crossings, `E[max] ≈ σ·(√(2 ln n) + γ/√(2 ln n))`, `n = ν0+·T`, γ = 0.5772 (Euler).
//! It is an asymptotic formula for `n ≫ 1`; see [`davenport_peak_factor`] for the small-`n`
//! handling.

use std::f64::consts::{E, FRAC_1_SQRT_2};

/// The Euler–Mascheroni constant γ of Davenport's peak factor.
pub const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// Below this number of up-crossings `ν0+·T` Davenport's asymptotic formula is not used: its
/// leading term `√(2 ln n)` falls under √2 and its correction `γ/√(2 ln n)` grows without bound
/// as `n → 1` (the formula has a spurious minimum at `n = e^{γ/2} ≈ 1.33`). See
/// [`davenport_peak_factor`].
pub const DAVENPORT_MIN_CYCLES: f64 = E;

/// Spectral moments (Hz convention, see the module docs) and the quantities built from them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpectralStats {
    /// `m0 = ∫ G df`, unit².
    pub m0: f64,
    /// `m1 = ∫ f G df`, unit²·Hz.
    pub m1: f64,
    /// `m2 = ∫ f² G df`, unit²·Hz².
    pub m2: f64,
    /// `m4 = ∫ f⁴ G df`, unit²·Hz⁴.
    pub m4: f64,
    /// `σ = √m0`, unit.
    pub rms: f64,
    /// Mean zero up-crossing rate `ν0+ = √(m2/m0)`, Hz.
    pub zero_upcrossing_hz: f64,
    /// Mean peak (maximum) rate `νp = √(m4/m2)`, Hz.
    pub peak_rate_hz: f64,
    /// Irregularity factor `α = m2/√(m0·m4)`.
    pub irregularity: f64,
    /// Vanmarcke's bandwidth `q = √(1 − m1²/(m0·m2))`.
    pub vanmarcke_q: f64,
}

/// The spectral moment `m_k = Σ_j f_j^k·G_j·dq_j` (Hz convention). Over the common length of the
/// three slices.
pub fn spectral_moment(psd: &[f64], freqs_hz: &[f64], quad_weights: &[f64], k: u32) -> f64 {
    psd.iter()
        .zip(freqs_hz)
        .zip(quad_weights)
        .map(|((&g, &f), &dq)| {
            if g == 0.0 || dq == 0.0 {
                0.0
            } else {
                f.powi(k as i32) * g * dq
            }
        })
        .sum()
}

/// `√(num/den)`, 0 when either is zero, and 0 for a (rounding-) negative ratio.
fn root_ratio(num: f64, den: f64) -> f64 {
    if num == 0.0 || den == 0.0 {
        return 0.0;
    }
    let r = num / den;
    if r < 0.0 {
        0.0
    } else {
        r.sqrt()
    }
}

/// The moments `m_0 … m_max` of a PSD on a grid in one pass (the sums of [`spectral_moment`]).
pub fn spectral_moments(psd: &[f64], freqs_hz: &[f64], quad_weights: &[f64], max: u32) -> Vec<f64> {
    const FIXED: usize = 9;
    if max as usize >= FIXED {
        let mut m = vec![0.0; max as usize + 1];
        for ((&g, &f), &dq) in psd.iter().zip(freqs_hz).zip(quad_weights) {
            let mut t = g * dq;
            for acc in m.iter_mut() {
                *acc += t;
                t *= f;
            }
        }
        return m;
    }
    moments_to_8(psd, freqs_hz, quad_weights)[..=max as usize].to_vec()
}

crate::cpu::multiversion! {
/// `m_0 … m_8` in one pass: the sums stay in registers, and the powers of f come from f², f⁴
/// in a short tree rather than a chain of eight multiplications.
fn moments_to_8(psd: &[f64], freqs_hz: &[f64], quad_weights: &[f64]) -> [f64; 9] {
    let mut m = [0.0; 9];
    for ((&g, &f), &dq) in psd.iter().zip(freqs_hz).zip(quad_weights) {
        let t0 = g * dq;
        let (f2, t1) = (f * f, t0 * f);
        let f4 = f2 * f2;
        let (t2, t3) = (t0 * f2, t1 * f2);
        let (t4, t5, t6, t7) = (t0 * f4, t1 * f4, t2 * f4, t3 * f4);
        let t8 = t4 * f4;
        for (acc, t) in m.iter_mut().zip([t0, t1, t2, t3, t4, t5, t6, t7, t8]) {
            *acc += t;
        }
    }
    m
}
}

/// Moments, rates and bandwidths of a one-sided PSD on a grid (see the module docs for the
/// formulas and for what zeros give).
pub fn spectral_stats(psd: &[f64], freqs_hz: &[f64], quad_weights: &[f64]) -> SpectralStats {
    // One pass for the four moments (the same sums as `spectral_moment`), in two lanes so that
    // the compiler can use packed arithmetic.
    let n = psd.len().min(freqs_hz.len()).min(quad_weights.len());
    let (psd, freqs_hz, quad_weights) = (&psd[..n], &freqs_hz[..n], &quad_weights[..n]);
    let mut acc = [[0.0_f64; 2]; 4];
    let lanes = psd
        .chunks_exact(2)
        .zip(freqs_hz.chunks_exact(2))
        .zip(quad_weights.chunks_exact(2));
    for ((g, f), dq) in lanes {
        for l in 0..2 {
            let a = g[l] * dq[l];
            let f2 = f[l] * f[l];
            acc[0][l] += a;
            acc[1][l] += a * f[l];
            acc[2][l] += a * f2;
            acc[3][l] += a * f2 * f2;
        }
    }
    if n % 2 == 1 {
        let (g, f, dq) = (psd[n - 1], freqs_hz[n - 1], quad_weights[n - 1]);
        let a = g * dq;
        acc[0][0] += a;
        acc[1][0] += a * f;
        acc[2][0] += a * f * f;
        acc[3][0] += a * f * f * f * f;
    }
    let [m0, m1, m2, m4] = acc.map(|a| a[0] + a[1]);
    SpectralStats::from_moments(m0, m1, m2, m4)
}

impl SpectralStats {
    /// The rates and bandwidths from the moments `m0, m1, m2, m4`.
    pub fn from_moments(m0: f64, m1: f64, m2: f64, m4: f64) -> SpectralStats {
        let rms = root_ratio(m0, 1.0);
        let zero_upcrossing_hz = root_ratio(m2, m0);
        let peak_rate_hz = root_ratio(m4, m2);
        let irregularity = if m2 == 0.0 || m0 * m4 == 0.0 {
            0.0
        } else {
            m2 / root_ratio(m0 * m4, 1.0)
        };
        let vanmarcke_q = if m0 * m2 == 0.0 {
            0.0
        } else {
            let r = 1.0 - m1 * m1 / (m0 * m2);
            if r < 0.0 {
                0.0
            } else {
                r.sqrt()
            }
        };
        SpectralStats {
            m0,
            m1,
            m2,
            m4,
            rms,
            zero_upcrossing_hz,
            peak_rate_hz,
            irregularity,
            vanmarcke_q,
        }
    }
}

/// Two-sided exceedance `P(|x| > a) = erfc(a/(σ√2))` for a zero-mean Gaussian of standard
/// deviation `sigma` (its magnitude is used). A negative `a` gives 1; `sigma = 0` (x ≡ 0) gives 0
/// for `a ≥ 0`.
pub fn prob_abs_exceeds(sigma: f64, a: f64) -> f64 {
    let sigma = sigma.abs();
    if a < 0.0 {
        return 1.0;
    }
    if sigma == 0.0 {
        return if a.is_nan() { f64::NAN } else { 0.0 };
    }
    puruspe::erfc(a / sigma * FRAC_1_SQRT_2)
}

/// One-sided `P(x < level) = ½·erfc(−level/(σ√2))` for a zero-mean Gaussian of standard deviation
/// `sigma` (its magnitude is used). `P(x < −a)` for `a > 0` is the lower tail. With `sigma = 0`
/// it is 1 for `level > 0` and 0 otherwise.
pub fn prob_below(sigma: f64, level: f64) -> f64 {
    let sigma = sigma.abs();
    if sigma == 0.0 {
        return if level.is_nan() {
            f64::NAN
        } else if level > 0.0 {
            1.0
        } else {
            0.0
        };
    }
    0.5 * puruspe::erfc(-level / sigma * FRAC_1_SQRT_2)
}

/// Probability of wheel lift-off, `P(F_dyn < −F_static) = ½·erfc(F_static/(σ_F√2))`, for a
/// zero-mean Gaussian dynamic tyre force of RMS `sigma_dyn_n` on a static wheel load
/// `static_load_n` (both N).
pub fn lift_off_probability(sigma_dyn_n: f64, static_load_n: f64) -> f64 {
    prob_below(sigma_dyn_n, -static_load_n)
}

/// The road-holding margin `F_static / σ_F`: the static wheel load in units of the RMS of the
/// dynamic tyre force, i.e. how many standard deviations the dynamic force must fall before the
/// wheel lifts off. Under the Gaussian assumption the lift-off probability is
/// `½·erfc(margin/√2)` ([`lift_off_probability`]); its inverse `σ_F / F_static` is the dynamic
/// load coefficient. `sigma_dyn_n = 0` gives +∞ (the load never varies); NaN propagates.
pub fn road_holding_margin(sigma_dyn_n: f64, static_load_n: f64) -> f64 {
    let sigma = sigma_dyn_n.abs();
    if sigma == 0.0 {
        return if static_load_n.is_nan() {
            f64::NAN
        } else {
            f64::INFINITY
        };
    }
    static_load_n / sigma
}

/// The dynamic load coefficient `σ_F / F_static` (dimensionless): the RMS of the dynamic tyre
/// force relative to the static wheel load; 1 / [`road_holding_margin`].
pub fn dynamic_load_coefficient(sigma_dyn_n: f64, static_load_n: f64) -> f64 {
    sigma_dyn_n.abs() / static_load_n
}

/// Davenport's peak factor `g(n) = √(2 ln n) + γ/√(2 ln n)`, the expected largest peak over `n`
/// mean zero up-crossings (`n = ν0+·T`) in units of σ.
///
/// The formula is asymptotic in `n` and only meaningful for `n > 1`; it overestimates the exact
/// Poisson-model value ([`poisson_peak_factor`]) by 3 % at n = 10, 0.9 % at 100 and 0.4 % at 1000.
/// For `n < DAVENPORT_MIN_CYCLES` (= e) the factor is held at its value at `n = e`,
/// `√2 + γ/√2 = 1.822`: continuous, non-decreasing, never NaN, and on the safe (high) side of the
/// Poisson-model expectation (1.61 at n = e, tending to 0 with n). NaN gives NaN; `n = ∞` gives ∞.
pub fn davenport_peak_factor(cycles: f64) -> f64 {
    if cycles.is_nan() {
        return f64::NAN;
    }
    let u = (2.0 * cycles.max(DAVENPORT_MIN_CYCLES).ln()).sqrt();
    u + EULER_GAMMA / u
}

/// The exact expected largest (positive) peak factor under the Poisson up-crossing model that
/// Davenport's formula approximates: `P(max ≤ ησ) = exp(−n·e^{−η²/2})`, so
/// `E[η] = ∫₀^∞ (1 − exp(−n·e^{−η²/2})) dη`. Valid in form for any `n ≥ 0` (it tends to
/// `n·√(π/2)` as `n → 0`, where the Poisson model itself is poor). Composite Simpson rule,
/// accurate to about 1e-9. `n ≤ 0` gives 0, NaN gives NaN.
pub fn poisson_peak_factor(cycles: f64) -> f64 {
    if cycles.is_nan() {
        return f64::NAN;
    }
    if cycles <= 0.0 {
        return 0.0;
    }
    if cycles.is_infinite() {
        return f64::INFINITY;
    }
    // The integrand is ≈ 1 up to η ≈ √(2 ln n) and decays like n·e^{−η²/2} beyond it.
    let eta_max = (2.0 * cycles.max(1.0).ln()).sqrt() + 12.0;
    let steps = 4000;
    let h = eta_max / steps as f64;
    let f = |eta: f64| -(-cycles * (-0.5 * eta * eta).exp()).exp_m1();
    let mut sum = f(0.0) + f(eta_max);
    for i in 1..steps {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        sum += w * f(i as f64 * h);
    }
    sum * h / 3.0
}

/// The expected largest peak `σ·g(ν0+·T)` over an exposure of `duration_s` seconds, with
/// Davenport's peak factor [`davenport_peak_factor`] (stationary Gaussian response, Poisson
/// up-crossings; intended for `ν0+·T ≫ 1`). `sigma = 0` gives 0.
pub fn expected_largest_peak(sigma: f64, zero_upcrossing_hz: f64, duration_s: f64) -> f64 {
    if sigma == 0.0 {
        return 0.0;
    }
    sigma.abs() * davenport_peak_factor(zero_upcrossing_hz * duration_s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectral::trapezoid_weights;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    /// A single spectral line at f0 (line power with a unit weight): ν0+ = νp = f0, α = 1, q = 0.
    #[test]
    fn single_line_is_ideally_narrow() {
        let f0 = 5.0;
        let freqs = [4.0, 5.0, 6.0];
        let psd = [0.0, 2.5, 0.0];
        let s = spectral_stats(&psd, &freqs, &[1.0; 3]);
        assert_eq!(s.m0, 2.5);
        assert!(close(s.rms, 2.5f64.sqrt(), 1e-15));
        assert!(close(s.zero_upcrossing_hz, f0, 1e-14));
        assert!(close(s.peak_rate_hz, f0, 1e-14));
        assert!(close(s.irregularity, 1.0, 1e-14));
        assert!(s.vanmarcke_q < 1e-7, "{}", s.vanmarcke_q);
    }

    /// A rectangle of width Δ = 0.02 Hz at 5 Hz: ν0+ ≈ νp ≈ f0 to O(Δ²/f0²), α ≈ 1 and
    /// q ≈ Δ/(2√3·f0) ≈ 0.0012.
    #[test]
    fn narrow_rectangle_is_nearly_ideal() {
        let (f0, width) = (5.0, 0.02);
        let freqs: Vec<f64> = (0..=200)
            .map(|i| f0 - width / 2.0 + width * i as f64 / 200.0)
            .collect();
        let dq = trapezoid_weights(&freqs, None);
        let s = spectral_stats(&vec![1.0; freqs.len()], &freqs, &dq);
        assert!(close(s.zero_upcrossing_hz, f0, 1e-5));
        assert!(close(s.peak_rate_hz, f0, 1e-5));
        assert!(close(s.irregularity, 1.0, 1e-5));
        let q_want = width / (2.0 * 3f64.sqrt() * f0);
        assert!(close(s.vanmarcke_q, q_want, 1e-3), "{}", s.vanmarcke_q);
    }

    /// Band-limited white noise G on [fa, fb]: `m_k = G(fb^{k+1} − fa^{k+1})/(k+1)`. On a linear
    /// grid of step 0.01 Hz the trapezoid rule is good to about 1e-7 relative here; the test
    /// allows 1e-6.
    #[test]
    fn band_limited_white_noise_matches_closed_forms() {
        let (g, fa, fb) = (0.3, 2.0, 20.0);
        let freqs: Vec<f64> = (0..=5000).map(|i| i as f64 / 100.0).collect();
        let dq = trapezoid_weights(&freqs, Some((fa, fb)));
        let psd = vec![g; freqs.len()];
        let s = spectral_stats(&psd, &freqs, &dq);
        let mk = |k: i32| g * (fb.powi(k + 1) - fa.powi(k + 1)) / (k + 1) as f64;
        let tol = 1e-6;
        assert!(close(s.m0, mk(0), tol));
        assert!(close(s.m1, mk(1), tol));
        assert!(close(s.m2, mk(2), tol));
        assert!(close(s.m4, mk(4), tol));
        let nu0 = ((fb.powi(3) - fa.powi(3)) / (3.0 * (fb - fa))).sqrt();
        let nup = (3.0 / 5.0 * (fb.powi(5) - fa.powi(5)) / (fb.powi(3) - fa.powi(3))).sqrt();
        assert!(close(s.zero_upcrossing_hz, nu0, tol));
        assert!(close(s.peak_rate_hz, nup, tol));
        assert!(close(s.irregularity, nu0 / nup, tol));
        let q = (1.0 - mk(1) * mk(1) / (mk(0) * mk(2))).sqrt();
        assert!(close(s.vanmarcke_q, q, tol));
        assert!(close(s.rms, mk(0).sqrt(), tol));
        // White noise from 0: ν0+ = fb/√3, νp = fb·√(3/5), α = √5/3, q = 1/2.
        let dq0 = trapezoid_weights(&freqs, Some((0.0, fb)));
        let s0 = spectral_stats(&psd, &freqs, &dq0);
        assert!(close(s0.zero_upcrossing_hz, fb / 3f64.sqrt(), tol));
        assert!(close(s0.peak_rate_hz, fb * 0.6f64.sqrt(), tol));
        assert!(close(s0.irregularity, 5f64.sqrt() / 3.0, tol));
        assert!(close(s0.vanmarcke_q, 0.5, tol));
    }

    #[test]
    fn zeros_give_zeros_not_nan() {
        let freqs = [0.0, 1.0, 2.0];
        let dq = trapezoid_weights(&freqs, None);
        assert_eq!(
            spectral_stats(&[0.0; 3], &freqs, &dq),
            SpectralStats::default()
        );
        assert_eq!(spectral_stats(&[], &[], &[]), SpectralStats::default());
        // All power at 0 Hz: m2 = m4 = 0, no crossings.
        let s = spectral_stats(&[1.0, 0.0, 0.0], &freqs, &[1.0; 3]);
        assert_eq!(s.m0, 1.0);
        assert_eq!(
            (
                s.zero_upcrossing_hz,
                s.peak_rate_hz,
                s.irregularity,
                s.vanmarcke_q
            ),
            (0.0, 0.0, 0.0, 0.0)
        );
        assert_eq!(expected_largest_peak(0.0, 0.0, 10.0), 0.0);
        assert_eq!(expected_largest_peak(0.0, 3.0, f64::INFINITY), 0.0);
    }

    /// erfc identities: P(|x| > σ) = 0.3173, 2σ: 0.0455, 3σ: 0.0027; the one-sided tail is half;
    /// the two tails and the middle add to 1.
    #[test]
    fn gaussian_exceedance() {
        let sigma = 2.0;
        for (k, p) in [
            (1.0, 0.317_310_507_862_914_1),
            (2.0, 0.045_500_263_896_358_4),
            (3.0, 0.002_699_796_063_260_2),
        ] {
            assert!(close(prob_abs_exceeds(sigma, k * sigma), p, 1e-9), "{k}σ");
            assert!(close(prob_below(sigma, -k * sigma), p / 2.0, 1e-9), "{k}σ");
            let middle = prob_below(sigma, k * sigma) - prob_below(sigma, -k * sigma);
            assert!((middle + prob_abs_exceeds(sigma, k * sigma) - 1.0).abs() < 1e-14);
        }
        assert_eq!(prob_abs_exceeds(sigma, 0.0), 1.0);
        assert_eq!(prob_abs_exceeds(sigma, -1.0), 1.0);
        assert_eq!(prob_below(sigma, 0.0), 0.5);
        assert_eq!(prob_abs_exceeds(0.0, 1.0), 0.0);
        assert_eq!(prob_below(0.0, -1.0), 0.0);
        assert_eq!(prob_below(0.0, 1.0), 1.0);
        // Lift-off with σ_F = F_static/2: P = ½ erfc(√2) = 0.02275.
        let p = lift_off_probability(2000.0, 4000.0);
        assert!(close(p, 0.022_750_131_948_179_2, 1e-9), "{p}");
        assert_eq!(lift_off_probability(0.0, 4000.0), 0.0);
    }

    /// Davenport: the formula, the value at n = 1000 (√(2 ln 1000) = 3.7169, + 0.1553 = 3.872),
    /// monotonicity, the small-n floor, and convergence towards the exact Poisson-model value.
    #[test]
    fn davenport_peak_factor_values() {
        for n in [3.0, 10.0, 1e3, 1e6, 1e12] {
            let u = (2.0 * f64::ln(n)).sqrt();
            assert!(close(davenport_peak_factor(n), u + 0.5772156649 / u, 1e-10));
        }
        assert!((davenport_peak_factor(1000.0) - 3.8722).abs() < 1e-4);
        let floor = 2f64.sqrt() + EULER_GAMMA / 2f64.sqrt();
        for n in [0.0, 0.5, 1.0, 1.3, 2.0, E] {
            assert!(close(davenport_peak_factor(n), floor, 1e-14), "{n}");
        }
        assert!(davenport_peak_factor(-1.0).is_finite());
        assert!(davenport_peak_factor(f64::NAN).is_nan());
        let mut last = 0.0;
        for i in 0..200 {
            let g = davenport_peak_factor(10f64.powf(i as f64 * 0.05));
            assert!(g >= last);
            last = g;
        }
        // Exact Poisson-model values (independent numerical integration): n = 1000 → 3.85576.
        assert!((poisson_peak_factor(1000.0) - 3.855_763_6).abs() < 1e-6);
        for (n, rel) in [(100.0, 0.01), (1e3, 0.005), (1e6, 0.002)] {
            let (d, p) = (davenport_peak_factor(n), poisson_peak_factor(n));
            assert!(d > p && (d - p) / p < rel, "n = {n}: {d} vs {p}");
        }
        assert!(close(
            poisson_peak_factor(1e-3),
            1e-3 * (std::f64::consts::PI / 2.0).sqrt(),
            1e-3
        ));
        assert_eq!(poisson_peak_factor(0.0), 0.0);
        // The expected largest peak over T = 1000/ν0+.
        let got = expected_largest_peak(2.0, 1.5, 1000.0 / 1.5);
        assert!(close(got, 2.0 * davenport_peak_factor(1000.0), 1e-12));
    }

    /// The road-holding margin against the standard normal tail: margins of 1, 2, 3 σ leave
    /// the published one-sided tails Φ(−1) = 0.158 655 3, Φ(−2) = 0.022 750 13,
    /// Φ(−3) = 0.001 349 898 as lift-off probabilities; the load coefficient is its inverse.
    #[test]
    fn road_holding_margin_against_the_normal_tail() {
        let load = 4000.0;
        for (k, tail) in [
            (1.0, 0.158_655_253_931_457),
            (2.0, 0.022_750_131_948_179_2),
            (3.0, 0.001_349_898_031_630_1),
        ] {
            let sigma = load / k;
            assert!(close(road_holding_margin(sigma, load), k, 1e-15));
            assert!(close(dynamic_load_coefficient(sigma, load), 1.0 / k, 1e-15));
            assert!(close(lift_off_probability(sigma, load), tail, 1e-9), "{k}σ");
        }
        assert_eq!(road_holding_margin(0.0, load), f64::INFINITY);
        assert_eq!(road_holding_margin(-1000.0, load), 4.0);
        assert!(road_holding_margin(0.0, f64::NAN).is_nan());
        assert_eq!(dynamic_load_coefficient(0.0, load), 0.0);
    }
}
