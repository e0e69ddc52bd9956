//! Synthesis of two-track road profiles from any [`RoadSpectrum`] (docs/conventions.md#synthesis).
//!
//! # The profile
//!
//! With `N = round(L/dx)` samples, the profile is periodic with period `P = N·dx` and is a sum of
//! harmonics ("lines") at `n_h = h/P`, `Δn = 1/P`:
//!
//! ```text
//! z(x_j) = Σ_h Re( X_h · e^{j2π·n_h·x_j} ),   x_j = j·dx,  j = 0 … N−1,
//! ```
//!
//! over every h with `n_h` inside the road's band and strictly below the Nyquist frequency
//! `1/(2dx)` (lines above it would alias; the band is clipped there). A line of complex amplitude
//! `X` has variance `|X|²/2` and one-sided line density `|X|²/(2Δn)`; the realised line
//! cross-spectrum of two tracks is `X_L·X_R*/(2Δn)` (`G_LR ∝ E[L·R*]`,
//! docs/conventions.md#cross-spectra). The target line amplitude is `A = √(2·G(n_h)·Δn)`.
//!
//! # Realisations
//!
//! With `ρ = ρ(n_h)` the road's (possibly complex) coherence, `φ, ψ` independent uniform phases:
//!
//! - [`Realisation::RandomPhase`] (default): `X_R = A_R·e^{jφ}`,
//!   `X_L = A_L·(ρ·e^{jφ} + √(1−|ρ|²)·e^{jψ})`. Right auto-spectrum exact per line; left auto and
//!   cross exact in expectation (`E[X_L·X_R*] = ρ·A_L·A_R`).
//! - [`Realisation::Gaussian`]: the same with `e^{jφ}`, `e^{jψ}` replaced by independent standard
//!   complex Gaussians (Rayleigh amplitudes): a sample of a Gaussian process.
//! - [`Realisation::Exact`]: `X_R = A_R·e^{jφ}`, `X_L = A_L·e^{j(φ + arg ρ + s_h·δ)}`,
//!   `δ = arccos|ρ|`, `s_h = +1` for even h and `−1` for odd h. Both auto-spectra are exact per
//!   line, and so is the component of the cross-spectrum along ρ (for real ρ: the co-spectrum
//!   `Re G_LR = ρ·√(G_LL·G_RR)`). A single pair of sinusoids at one frequency is always fully
//!   coherent (its 2×2 line spectral matrix has rank one), so no realisation can give |ρ| < 1 line by
//!   line: the remaining quadrature part `±√(1−|ρ|²)·√(G_LL·G_RR)` alternates in sign between
//!   adjacent lines and cancels over each pair of lines up to the change of the target between
//!   them. Use [`SynthesisLines::line_spectra`] for the exact realised spectra.
//!
//! # Random draws and reproducibility
//!
//! One `ChaCha8Rng::seed_from_u64(seed)` stream; line h reads the four 64-bit words at word
//! position `8·h` (phases, or Box–Muller normals). Nothing depends on the number of threads, and a
//! line's draws do not depend on the band, so narrowing the band keeps the other lines as they were.
//! Both evaluation methods use the same lines, so they give the same profile to rounding.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use realfft::RealFftPlanner;

use super::{Profile, RoadSpectrum};
use crate::error::{self, Error, Result};
use crate::linalg::C64;

/// How the line sum is evaluated on the sample grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SynthesisMethod {
    /// One inverse real FFT of length N: O(N log N). Default.
    #[default]
    InverseFft,
    /// The sinusoid sum evaluated directly, O(N·K) for K lines (in parallel, by phase recurrence
    /// re-anchored every [`SINUSOID_CHUNK`] samples). Refused above [`MAX_SINUSOID_SUM_WORK`].
    SinusoidSum,
}

impl SynthesisMethod {
    /// Every method, the default first.
    pub const ALL: [SynthesisMethod; 2] =
        [SynthesisMethod::InverseFft, SynthesisMethod::SinusoidSum];

    /// The name used on the command line: `ifft` or `sinusoid`.
    pub fn name(self) -> &'static str {
        match self {
            SynthesisMethod::InverseFft => "ifft",
            SynthesisMethod::SinusoidSum => "sinusoid",
        }
    }
}

impl std::str::FromStr for SynthesisMethod {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        SynthesisMethod::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                Error::invalid(
                    "method",
                    format!("unknown synthesis method `{s}`; use `ifft` or `sinusoid`"),
                )
            })
    }
}

/// Writes [`SynthesisMethod::name`], which [`FromStr`](std::str::FromStr) reads back.
impl std::fmt::Display for SynthesisMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// How line amplitudes and phases are drawn (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Realisation {
    /// Exact amplitudes, random phases, left built from the right and an independent phase.
    #[default]
    RandomPhase,
    /// Complex Gaussian coefficients (Rayleigh amplitudes).
    Gaussian,
    /// Exact amplitudes and coherence-realising phase offsets.
    Exact,
}

/// Largest N·K accepted by [`SynthesisMethod::SinusoidSum`]: the direct sum's work grows as N·K,
/// and the limit keeps a mistyped length or spacing from running for minutes when the inverse
/// FFT gives the same profile.
pub const MAX_SINUSOID_SUM_WORK: f64 = 2e9;

/// Samples per block of the direct sinusoid sum; the phase of every line is recomputed exactly at
/// the start of each block, so the recurrence error stays at rounding level.
pub const SINUSOID_CHUNK: usize = 512;

/// Options of a synthesis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SynthesisOptions {
    /// Profile length L, m; the sample count is `N = round(L/dx)` and the period `N·dx`.
    pub length_m: f64,
    /// Sample spacing dx, m.
    pub dx_m: f64,
    /// Seed of the random stream.
    pub seed: u64,
    /// Evaluation method.
    pub method: SynthesisMethod,
    /// Amplitude and phase draws.
    pub realisation: Realisation,
}

impl SynthesisOptions {
    /// Length, spacing and seed; inverse FFT, random phases.
    pub fn new(length_m: f64, dx_m: f64, seed: u64) -> Self {
        SynthesisOptions {
            length_m,
            dx_m,
            seed,
            method: SynthesisMethod::InverseFft,
            realisation: Realisation::RandomPhase,
        }
    }
}

/// The lines of a synthesised profile: complex amplitudes of each track at each harmonic.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthesisLines {
    /// Samples N of the profile.
    pub n_samples: usize,
    /// Sample spacing, m.
    pub dx_m: f64,
    /// Line spacing `Δn = 1/(N·dx)`, cycles/m.
    pub dn_cpm: f64,
    /// Harmonic number h of each line (`n = h·Δn`), increasing.
    pub harmonic: Vec<usize>,
    /// Spatial frequency of each line, cycles/m.
    pub n_cpm: Vec<f64>,
    /// Right track complex amplitudes `X_R`, m: `z_R(x) = Σ Re(X_R·e^{j2πnx})`.
    pub right: Vec<C64>,
    /// Left track complex amplitudes `X_L`, m.
    pub left: Vec<C64>,
}

/// One-sided line spectra, m³ (line densities: `Σ G·Δn` is the variance).
#[derive(Debug, Clone, PartialEq)]
pub struct LineSpectra {
    /// Spatial frequency of each line, cycles/m.
    pub n_cpm: Vec<f64>,
    /// Right auto-spectrum.
    pub grr_m3: Vec<f64>,
    /// Left auto-spectrum.
    pub gll_m3: Vec<f64>,
    /// Cross-spectrum `G_LR ∝ E[L·R*]`.
    pub glr_m3: Vec<C64>,
}

impl SynthesisLines {
    /// Profile period `N·dx`, m.
    pub fn period_m(&self) -> f64 {
        self.n_samples as f64 * self.dx_m
    }

    /// The realised line spectra: `G_RR = |X_R|²/(2Δn)`, `G_LL = |X_L|²/(2Δn)`,
    /// `G_LR = X_L·X_R*/(2Δn)`.
    pub fn line_spectra(&self) -> LineSpectra {
        let s = 0.5 / self.dn_cpm;
        LineSpectra {
            n_cpm: self.n_cpm.clone(),
            grr_m3: self.right.iter().map(|x| x.norm_sqr() * s).collect(),
            gll_m3: self.left.iter().map(|x| x.norm_sqr() * s).collect(),
            glr_m3: self
                .left
                .iter()
                .zip(&self.right)
                .map(|(l, r)| l * r.conj() * s)
                .collect(),
        }
    }

    /// The target line spectra of `road` at these lines (`G(n_h)` and `ρ(n_h)·√(G_LL·G_RR)`).
    pub fn target_spectra(&self, road: &RoadSpectrum) -> LineSpectra {
        let t: Vec<_> = self.n_cpm.iter().map(|&n| road.spatial(n)).collect();
        LineSpectra {
            n_cpm: self.n_cpm.clone(),
            grr_m3: t.iter().map(|s| s.rr).collect(),
            gll_m3: t.iter().map(|s| s.ll).collect(),
            glr_m3: t.iter().map(|s| s.lr).collect(),
        }
    }

    /// Elevations (right, left) at distance `x_m` from the first sample, by the direct sum (any x,
    /// not only the sample grid; periodic with period `N·dx`).
    pub fn elevation_at(&self, x_m: f64) -> (f64, f64) {
        let mut zr = 0.0;
        let mut zl = 0.0;
        for i in 0..self.n_cpm.len() {
            // Reduce h·x/P modulo 1 before scaling by 2π to keep the phase accurate for large x.
            let cycles = (self.harmonic[i] as f64 * (x_m / self.period_m())).fract();
            let e = C64::from_polar(1.0, 2.0 * std::f64::consts::PI * cycles);
            zr += (self.right[i] * e).re;
            zl += (self.left[i] * e).re;
        }
        (zr, zl)
    }

    /// Evaluates the lines on the sample grid `x_j = j·dx`, j = 0 … N−1.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for [`SynthesisMethod::SinusoidSum`] with `N·K` above
    /// [`MAX_SINUSOID_SUM_WORK`].
    pub fn to_profile(&self, method: SynthesisMethod) -> Result<Profile> {
        let (right, left) = match method {
            SynthesisMethod::InverseFft => self.inverse_fft(),
            SynthesisMethod::SinusoidSum => self.sinusoid_sum()?,
        };
        Profile::two_track(self.dx_m, right, left)
    }

    fn inverse_fft(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.n_samples;
        let mut planner = RealFftPlanner::<f64>::new();
        let ifft = planner.plan_fft_inverse(n);
        let mut scratch = ifft.make_scratch_vec();
        let mut track = |amps: &[C64]| {
            // realfft's inverse is x_j = Σ_{k=0}^{N−1} Y_k·e^{+j2πkj/N} over the Hermitian
            // spectrum, i.e. Y_0 + 2·Re Σ_{0<k<N/2} Y_k·e^{+j2πkj/N} here: Y_h = X_h/2.
            let mut spec = ifft.make_input_vec();
            for (&h, &x) in self.harmonic.iter().zip(amps) {
                spec[h] = 0.5 * x;
            }
            let mut out = ifft.make_output_vec();
            ifft.process_with_scratch(&mut spec, &mut out, &mut scratch)
                .expect("DC and Nyquist bins are zero and the lengths match the plan");
            out
        };
        let right = track(&self.right);
        let left = track(&self.left);
        (right, left)
    }

    fn sinusoid_sum(&self) -> Result<(Vec<f64>, Vec<f64>)> {
        let n = self.n_samples;
        let work = n as f64 * self.n_cpm.len() as f64;
        if work > MAX_SINUSOID_SUM_WORK {
            return Err(Error::invalid(
                "synthesis.method",
                format!(
                    "the direct sinusoid sum of {} lines over {} samples ({:.1e} terms) exceeds \
                     the limit of {:.0e}; use the inverse FFT, which gives the same profile",
                    self.n_cpm.len(),
                    n,
                    work,
                    MAX_SINUSOID_SUM_WORK
                ),
            ));
        }
        let two_pi = 2.0 * std::f64::consts::PI;
        let k = self.harmonic.len();
        // Per-line rotation e^{j2πh/N} per sample, split into real and imaginary arrays.
        let (rot_re, rot_im): (Vec<f64>, Vec<f64>) = self
            .harmonic
            .iter()
            .map(|&h| {
                let r = C64::from_polar(1.0, two_pi * h as f64 / n as f64);
                (r.re, r.im)
            })
            .unzip();
        let mut right = vec![0.0; n];
        let mut left = vec![0.0; n];
        // Blocks are fixed by SINUSOID_CHUNK, not by the thread count, and each sample sums the
        // lines in the same order (LANES interleaved partial sums, then the lanes in order), so
        // the result is bitwise independent of the pool.
        right
            .par_chunks_mut(SINUSOID_CHUNK)
            .zip(left.par_chunks_mut(SINUSOID_CHUNK))
            .enumerate()
            .for_each(|(c, (zr, zl))| {
                let j0 = (c * SINUSOID_CHUNK) as u128;
                // Lines in blocks of LINE_BLOCK, so a block's phasors stay in cache while they are
                // rotated through the samples; each sample adds the blocks' partial sums in block
                // order.
                for lines in (0..k)
                    .step_by(LINE_BLOCK)
                    .map(|s| s..(s + LINE_BLOCK).min(k))
                {
                    // Phasors X·e^{j2π·h·j/N} at the block's first sample, exact start phase
                    // (h·j0 mod N)/N in integers; then rotated sample by sample. Lines are
                    // independent, so the rotation vectorises and no dependency chain forms.
                    let mut ph = Phasors::default();
                    for i in lines.clone() {
                        let p = ((self.harmonic[i] as u128 * j0) % n as u128) as f64 / n as f64;
                        let e = C64::from_polar(1.0, two_pi * p);
                        let (a, b) = (self.right[i] * e, self.left[i] * e);
                        ph.ar_re.push(a.re);
                        ph.ar_im.push(a.im);
                        ph.al_re.push(b.re);
                        ph.al_im.push(b.im);
                    }
                    let (rr, ri) = (&rot_re[lines.clone()], &rot_im[lines]);
                    for (out_r, out_l) in zr.iter_mut().zip(zl.iter_mut()) {
                        let (a, b) = ph.sum_and_rotate(rr, ri);
                        *out_r += a;
                        *out_l += b;
                    }
                }
            });
        Ok((right, left))
    }
}

/// Interleaved partial sums of [`Phasors::sum_and_rotate`].
const LANES: usize = 8;

/// Lines per cache block of the direct sinusoid sum.
const LINE_BLOCK: usize = 256;

/// The current phasors `X·e^{j2π·h·j/N}` of every line for both tracks (real and imaginary parts
/// apart, so the per-line work vectorises).
#[derive(Default)]
struct Phasors {
    ar_re: Vec<f64>,
    ar_im: Vec<f64>,
    al_re: Vec<f64>,
    al_im: Vec<f64>,
}

impl Phasors {
    /// Returns `(Σ Re a_R, Σ Re a_L)` and advances every phasor by one sample. The sums run in a
    /// fixed order: LANES interleaved partial sums over whole groups, the lanes in order, then the
    /// tail in order.
    fn sum_and_rotate(&mut self, r_re: &[f64], r_im: &[f64]) -> (f64, f64) {
        let mut sr = [0.0; LANES];
        let mut sl = [0.0; LANES];
        let groups = self
            .ar_re
            .chunks_exact_mut(LANES)
            .zip(self.ar_im.chunks_exact_mut(LANES))
            .zip(self.al_re.chunks_exact_mut(LANES))
            .zip(self.al_im.chunks_exact_mut(LANES))
            .zip(r_re.chunks_exact(LANES).zip(r_im.chunks_exact(LANES)));
        for ((((arr, ari), alr), ali), (c, d)) in groups {
            for l in 0..LANES {
                sr[l] += arr[l];
                sl[l] += alr[l];
                let x = arr[l] * c[l] - ari[l] * d[l];
                ari[l] = arr[l] * d[l] + ari[l] * c[l];
                arr[l] = x;
                let x = alr[l] * c[l] - ali[l] * d[l];
                ali[l] = alr[l] * d[l] + ali[l] * c[l];
                alr[l] = x;
            }
        }
        let mut zr: f64 = sr.iter().sum();
        let mut zl: f64 = sl.iter().sum();
        let k = r_re.len();
        for m in k - k % LANES..k {
            let (c, d) = (r_re[m], r_im[m]);
            let (a, b) = (self.ar_re[m], self.ar_im[m]);
            zr += a;
            self.ar_re[m] = a * c - b * d;
            self.ar_im[m] = a * d + b * c;
            let (a, b) = (self.al_re[m], self.al_im[m]);
            zl += a;
            self.al_re[m] = a * c - b * d;
            self.al_im[m] = a * d + b * c;
        }
        (zr, zl)
    }
}

/// Uniform in (0, 1] from 53 random bits.
fn unit_open0(u: u64) -> f64 {
    ((u >> 11) as f64 + 1.0) * (1.0 / (1u64 << 53) as f64)
}

/// Standard complex Gaussian (E|g|² = 1) by Box–Muller from two words.
fn complex_gaussian(a: u64, b: u64) -> C64 {
    let r = (-unit_open0(a).ln()).sqrt();
    C64::from_polar(r, 2.0 * std::f64::consts::PI * unit_open0(b))
}

/// Draws the lines of a synthesis (module documentation) without evaluating them.
///
/// # Errors
///
/// As [`RoadSpectrum::validate`] for the road; [`Error::InvalidParameter`] for a length or
/// spacing that is not finite and positive, a sample count outside 4 to 1e10, or no line inside
/// the band below the Nyquist frequency.
pub fn synthesis_lines(road: &RoadSpectrum, opts: &SynthesisOptions) -> Result<SynthesisLines> {
    road.validate()?;
    let dx = error::positive("synthesis.dx_m", opts.dx_m)?;
    let length = error::positive("synthesis.length_m", opts.length_m)?;
    let n_f = (length / dx).round();
    if !(4.0..=1e10).contains(&n_f) {
        return Err(Error::invalid(
            "synthesis.length_m",
            format!(
                "a length of {length} m at a spacing of {dx} m gives {n_f} samples; \
                 between 4 and 1e10 are supported"
            ),
        ));
    }
    let n = n_f as usize;
    let period = n as f64 * dx;
    let dn = 1.0 / period;
    let (lo, hi) = road.band_cpm;
    let h_lo = ((lo * period).ceil() as usize).max(1);
    // Strictly below Nyquist: 2h < N.
    let h_hi = ((hi * period).floor() as usize).min((n - 1) / 2);

    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let mut lines = SynthesisLines {
        n_samples: n,
        dx_m: dx,
        dn_cpm: dn,
        harmonic: Vec::new(),
        n_cpm: Vec::new(),
        right: Vec::new(),
        left: Vec::new(),
    };
    if h_lo <= h_hi {
        // Line h's words sit at position 8·h; reading lines in order is the same as seeking.
        rng.set_word_pos(8 * h_lo as u128);
    }
    let two_pi = 2.0 * std::f64::consts::PI;
    for h in h_lo..=h_hi {
        let w = [
            rng.next_u64(),
            rng.next_u64(),
            rng.next_u64(),
            rng.next_u64(),
        ];
        let n_h = h as f64 * dn;
        let s = road.spatial(n_h);
        if s.rr <= 0.0 && s.ll <= 0.0 {
            continue;
        }
        let a_r = (2.0 * s.rr * dn).sqrt();
        let a_l = (2.0 * s.ll * dn).sqrt();
        let mut rho = road.coherence.rho(n_h);
        if !(rho.re.is_finite() && rho.im.is_finite()) {
            rho = C64::new(0.0, 0.0);
        }
        if rho.norm() > 1.0 {
            rho /= rho.norm();
        }
        let rest = (1.0 - rho.norm_sqr()).max(0.0).sqrt();
        let (xr, xl) = match opts.realisation {
            Realisation::RandomPhase => {
                let ep = C64::from_polar(1.0, two_pi * unit_open0(w[0]));
                let eq = C64::from_polar(1.0, two_pi * unit_open0(w[1]));
                (a_r * ep, a_l * (rho * ep + rest * eq))
            }
            Realisation::Gaussian => {
                let g1 = complex_gaussian(w[0], w[1]);
                let g2 = complex_gaussian(w[2], w[3]);
                (a_r * g1, a_l * (rho * g1 + rest * g2))
            }
            Realisation::Exact => {
                let phi = two_pi * unit_open0(w[0]);
                let beta = if rho.norm() > 0.0 { rho.arg() } else { 0.0 };
                let delta = rho.norm().min(1.0).acos();
                let sign = if h % 2 == 0 { 1.0 } else { -1.0 };
                (
                    C64::from_polar(a_r, phi),
                    C64::from_polar(a_l, phi + beta + sign * delta),
                )
            }
        };
        lines.harmonic.push(h);
        lines.n_cpm.push(n_h);
        lines.right.push(xr);
        lines.left.push(xl);
    }
    if lines.harmonic.is_empty() {
        return Err(Error::invalid(
            "road.band_cpm",
            format!(
                "no harmonic of a {period} m profile (spacing {dn} cycles/m) lies in the band \
                 [{lo}, {hi}] cycles/m below the Nyquist frequency {} cycles/m; lengthen the \
                 profile or reduce the spacing",
                0.5 / dx
            ),
        ));
    }
    Ok(lines)
}

/// Synthesises a two-track profile of `road` (module documentation).
///
/// # Errors
///
/// As [`synthesis_lines`] and [`SynthesisLines::to_profile`].
pub fn synthesize(road: &RoadSpectrum, opts: &SynthesisOptions) -> Result<Profile> {
    synthesize_with_lines(road, opts).map(|(p, _)| p)
}

/// Synthesises a profile and returns its lines too (for exact realised spectra).
///
/// # Errors
///
/// As [`synthesis_lines`] and [`SynthesisLines::to_profile`].
pub fn synthesize_with_lines(
    road: &RoadSpectrum,
    opts: &SynthesisOptions,
) -> Result<(Profile, SynthesisLines)> {
    let lines = synthesis_lines(road, opts)?;
    let profile = lines.to_profile(opts.method)?;
    Ok((profile, lines))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::{ClassBound, Coherence, IsoClass, TrackPsd};

    fn iso_b_isotropic() -> RoadSpectrum {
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

    /// DFT of a real track at every harmonic, scaled to line amplitudes: X_h = (2/N)·Σ z_j e^{−j2πhj/N}.
    fn realised_amplitudes(z: &[f64], harmonics: &[usize]) -> Vec<C64> {
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(z.len());
        let mut input = z.to_vec();
        let mut out = fft.make_output_vec();
        fft.process(&mut input, &mut out).unwrap();
        let s = 2.0 / z.len() as f64;
        harmonics.iter().map(|&h| out[h] * s).collect()
    }

    #[test]
    fn exact_synthesis_reproduces_the_target_line_spectra() {
        // Real isotropic ρ and a complex, frequency-dependent ρ with unequal tracks.
        let complex_road = RoadSpectrum {
            right: TrackPsd::iso8608(IsoClass::C, ClassBound::Mean),
            left: TrackPsd::PowerLaw {
                gd_n0_m3: 100e-6,
                n0_cpm: 0.1,
                waviness: 2.5,
            },
            coherence: Coherence::Table {
                n_cpm: vec![0.0, 1.0],
                rho: vec![C64::from_polar(0.9, 0.6), C64::from_polar(0.1, -0.4)],
            },
            band_cpm: (0.011, 2.83),
        };
        for road in [iso_b_isotropic(), complex_road] {
            let mut opts = SynthesisOptions::new(2_000.0, 0.1, 31);
            opts.realisation = Realisation::Exact;
            let (profile, lines) = synthesize_with_lines(&road, &opts).unwrap();
            let target = lines.target_spectra(&road);
            // Realised spectra from the returned profile, by an independent forward DFT.
            let xr = realised_amplitudes(&profile.right_m, &lines.harmonic);
            let xl = realised_amplitudes(&profile.left_m, &lines.harmonic);
            let s = 0.5 / lines.dn_cpm;
            let mut worst_auto: f64 = 0.0;
            let mut worst_along: f64 = 0.0;
            let mut worst_pair: f64 = 0.0;
            for i in 0..lines.n_cpm.len() {
                let (grr, gll) = (xr[i].norm_sqr() * s, xl[i].norm_sqr() * s);
                let glr = xl[i] * xr[i].conj() * s;
                worst_auto = worst_auto
                    .max((grr / target.grr_m3[i] - 1.0).abs())
                    .max((gll / target.gll_m3[i] - 1.0).abs());
                // The cross-spectrum component along ρ's phase equals |ρ|·√(G_LL·G_RR).
                let t = target.glr_m3[i];
                let scale = (target.grr_m3[i] * target.gll_m3[i]).sqrt();
                let along = if t.norm() > 0.0 {
                    (glr * t.conj() / t.norm()).re
                } else {
                    glr.re
                };
                worst_along = worst_along.max((along - t.norm()).abs() / scale);
                // Over each (even h, odd h) pair the summed cross-spectrum equals the summed target
                // up to the change of the target between neighbours.
                if lines.harmonic[i] % 2 == 0 && i + 1 < lines.n_cpm.len() {
                    let j = i + 1;
                    let glr_j = xl[j] * xr[j].conj() * s;
                    let pair = (glr + glr_j - t - target.glr_m3[j]).norm()
                        / (scale + (target.grr_m3[j] * target.gll_m3[j]).sqrt());
                    let n = lines.n_cpm[i];
                    // The residual is the change of the quadrature part √(G_LL·G_RR)·sin δ (and of
                    // arg ρ) over one line, ≈ ½·|d ln(√(G_LL·G_RR)·sin δ)/dn|·Δn relative to the
                    // pair: ½·(w̄/n + 1/n + |dρ/dn|)·Δn with w̄ ≤ 2.25 and |dρ/dn| ≤ 1 here, so
                    // ≤ (1.7/n + 0.5)·Δn; the bound takes (2.5/n + 6)·Δn.
                    let bound = 2.0 * (1.25 + 3.0 * n) * lines.dn_cpm / n;
                    assert!(pair < bound, "pair at n = {n}: {pair} > {bound}");
                    worst_pair = worst_pair.max(pair / bound);
                }
            }
            eprintln!(
                "exact: auto rel err {worst_auto:.2e}, along-ρ cross err {worst_along:.2e}, \
                 worst pair residual {worst_pair:.3} of its bound"
            );
            assert!(worst_auto < 1e-12, "{worst_auto}");
            assert!(worst_along < 1e-12, "{worst_along}");
            // The returned lines are the realised ones.
            let ls = lines.line_spectra();
            for i in 0..lines.n_cpm.len() {
                assert!((ls.grr_m3[i] / target.grr_m3[i] - 1.0).abs() < 1e-13);
                assert!((ls.gll_m3[i] / target.gll_m3[i] - 1.0).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn exact_synthesis_of_identical_and_real_constant_coherence_is_exact_per_line() {
        // |ρ| = 1 needs no quadrature part: the complex cross-spectrum is exact line by line.
        for (coh, rho) in [
            (Coherence::Identical, 1.0),
            (Coherence::Constant(-1.0), -1.0),
        ] {
            let road = RoadSpectrum::new(
                TrackPsd::iso8608(IsoClass::A, ClassBound::Mean),
                coh,
                (0.011, 2.83),
            )
            .unwrap();
            let mut opts = SynthesisOptions::new(1_000.0, 0.25, 4);
            opts.realisation = Realisation::Exact;
            let (p, lines) = synthesize_with_lines(&road, &opts).unwrap();
            let ls = lines.line_spectra();
            for i in 0..ls.n_cpm.len() {
                let want = C64::new(rho * ls.grr_m3[i], 0.0);
                assert!((ls.glr_m3[i] - want).norm() < 1e-12 * ls.grr_m3[i]);
            }
            let worst = p
                .right_m
                .iter()
                .zip(&p.left_m)
                .map(|(r, l)| (l - rho * r).abs())
                .fold(0.0, f64::max);
            assert!(worst < 1e-15, "{worst}");
        }
    }

    #[test]
    fn random_phase_right_track_variance_is_exact_and_the_line_sum_is_the_target() {
        let road = iso_b_isotropic();
        let (p, lines) =
            synthesize_with_lines(&road, &SynthesisOptions::new(1_000.0, 0.1, 8)).unwrap();
        let target = lines.target_spectra(&road);
        let var_target: f64 = target.grr_m3.iter().sum::<f64>() * lines.dn_cpm;
        let var: f64 = p.right_m.iter().map(|z| z * z).sum::<f64>() / p.len() as f64;
        assert!((var / var_target - 1.0).abs() < 1e-12, "{var} {var_target}");
        // The mean is zero (no DC line).
        let mean: f64 = p.right_m.iter().sum::<f64>() / p.len() as f64;
        assert!(mean.abs() < 1e-15);
        // Lines: n = h/P inside the band and below Nyquist.
        assert!(lines.n_cpm[0] >= 0.011 && *lines.n_cpm.last().unwrap() < 5.0);
        assert_eq!(lines.harmonic[0], 11);
    }

    #[test]
    fn gaussian_realisation_has_the_target_spectra_on_average() {
        // Over K lines, mean of |X|²/A² is 1 ± 1/√K; of X_L·X_R*/(A_L A_R) is ρ ± √((1+ρ²)/2K).
        let road = RoadSpectrum::new(
            TrackPsd::iso8608(IsoClass::A, ClassBound::Mean),
            Coherence::Constant(0.6),
            (0.011, 2.83),
        )
        .unwrap();
        let mut opts = SynthesisOptions::new(5_000.0, 0.25, 17);
        opts.realisation = Realisation::Gaussian;
        let lines = synthesis_lines(&road, &opts).unwrap();
        let (ls, t) = (lines.line_spectra(), lines.target_spectra(&road));
        let k = ls.n_cpm.len() as f64;
        let mr = (0..ls.n_cpm.len())
            .map(|i| ls.grr_m3[i] / t.grr_m3[i])
            .sum::<f64>()
            / k;
        let ml = (0..ls.n_cpm.len())
            .map(|i| ls.gll_m3[i] / t.gll_m3[i])
            .sum::<f64>()
            / k;
        let mc = (0..ls.n_cpm.len())
            .map(|i| ls.glr_m3[i] / t.grr_m3[i])
            .sum::<C64>()
            / k;
        let sd = 1.0 / k.sqrt();
        assert!((mr - 1.0).abs() < 4.0 * sd, "{mr}");
        assert!((ml - 1.0).abs() < 4.0 * sd, "{ml}");
        assert!((mc - 0.6).norm() < 4.0 * sd, "{mc}");
    }

    fn run_in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(f)
    }

    #[test]
    fn same_seed_gives_the_same_profile_whatever_the_pool() {
        let road = iso_b_isotropic();
        for method in [SynthesisMethod::InverseFft, SynthesisMethod::SinusoidSum] {
            for realisation in [
                Realisation::RandomPhase,
                Realisation::Gaussian,
                Realisation::Exact,
            ] {
                let opts = SynthesisOptions {
                    length_m: 600.0,
                    dx_m: 0.25,
                    seed: 99,
                    method,
                    realisation,
                };
                let a = synthesize(&road, &opts).unwrap();
                let b = run_in_pool(1, || synthesize(&road, &opts).unwrap());
                let c = run_in_pool(2, || synthesize(&road, &opts).unwrap());
                // Bitwise: compare the bit patterns, not just the values.
                let bits = |p: &Profile| {
                    p.right_m
                        .iter()
                        .chain(&p.left_m)
                        .map(|v| v.to_bits())
                        .collect::<Vec<_>>()
                };
                assert_eq!(bits(&a), bits(&b), "{method:?} {realisation:?}");
                assert_eq!(bits(&a), bits(&c), "{method:?} {realisation:?}");
                let other = synthesize(&road, &SynthesisOptions { seed: 100, ..opts }).unwrap();
                assert_ne!(a.right_m, other.right_m);
                assert_ne!(a.left_m, other.left_m);
            }
        }
    }

    #[test]
    fn narrowing_the_band_keeps_the_other_lines() {
        let road = iso_b_isotropic();
        let narrow = RoadSpectrum {
            band_cpm: (0.2, 1.0),
            ..road.clone()
        };
        let opts = SynthesisOptions::new(500.0, 0.25, 3);
        let (a, b) = (
            synthesis_lines(&road, &opts).unwrap(),
            synthesis_lines(&narrow, &opts).unwrap(),
        );
        let off = a.harmonic.iter().position(|&h| h == b.harmonic[0]).unwrap();
        for i in 0..b.harmonic.len() {
            assert_eq!(a.harmonic[off + i], b.harmonic[i]);
            assert_eq!(a.right[off + i], b.right[i]);
            assert_eq!(a.left[off + i], b.left[i]);
        }
    }

    #[test]
    fn inverse_fft_and_sinusoid_sum_give_the_same_profile() {
        let road = RoadSpectrum {
            right: TrackPsd::iso8608(IsoClass::B, ClassBound::Mean),
            left: TrackPsd::iso8608(IsoClass::C, ClassBound::Upper),
            coherence: Coherence::Constant(0.3),
            band_cpm: (0.011, 2.83),
        };
        // N = 4001 (odd) and N = 4096 (even).
        for length in [400.1, 409.6] {
            let mut opts = SynthesisOptions::new(length, 0.1, 12);
            let a = synthesize(&road, &opts).unwrap();
            opts.method = SynthesisMethod::SinusoidSum;
            let (b, lines) = synthesize_with_lines(&road, &opts).unwrap();
            let rms = (a.right_m.iter().map(|z| z * z).sum::<f64>() / a.len() as f64).sqrt();
            let worst = a
                .right_m
                .iter()
                .zip(&b.right_m)
                .chain(a.left_m.iter().zip(&b.left_m))
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            eprintln!(
                "N = {}: max |iFFT − sum| = {:.2e} (rms {rms:.2e})",
                a.len(),
                worst
            );
            assert!(worst < 1e-9 * rms, "{worst}");
            // And the free-standing evaluation at a grid point and off the grid agrees.
            let j = 1234;
            let (zr, zl) = lines.elevation_at(j as f64 * 0.1);
            assert!((zr - a.right_m[j]).abs() < 1e-9 * rms);
            assert!((zl - a.left_m[j]).abs() < 1e-9 * rms);
            // Periodic with period N·dx.
            let (pr, _) = lines.elevation_at(j as f64 * 0.1 + lines.period_m());
            assert!((pr - zr).abs() < 1e-9 * rms);
        }
    }

    #[test]
    fn errors_name_the_parameter() {
        let road = iso_b_isotropic();
        let e = synthesize(&road, &SynthesisOptions::new(-1.0, 0.1, 0)).unwrap_err();
        assert_eq!(e.key(), Some("synthesis.length_m"));
        let e = synthesize(&road, &SynthesisOptions::new(100.0, 0.0, 0)).unwrap_err();
        assert_eq!(e.key(), Some("synthesis.dx_m"));
        let e = synthesize(&road, &SynthesisOptions::new(0.2, 0.1, 0)).unwrap_err();
        assert_eq!(e.key(), Some("synthesis.length_m"));
        // 50 m: first harmonic 0.02 cycles/m; a band of 0.011–0.015 holds none.
        let narrow = RoadSpectrum {
            band_cpm: (0.011, 0.015),
            ..road.clone()
        };
        let e = synthesize(&narrow, &SynthesisOptions::new(50.0, 0.1, 0)).unwrap_err();
        assert_eq!(e.key(), Some("road.band_cpm"));
        // Band above Nyquist (dx = 1 m → 0.5 cycles/m).
        let high = RoadSpectrum {
            band_cpm: (0.6, 2.0),
            ..road
        };
        let e = synthesize(&high, &SynthesisOptions::new(100.0, 1.0, 0)).unwrap_err();
        assert_eq!(e.key(), Some("road.band_cpm"));
    }
}
