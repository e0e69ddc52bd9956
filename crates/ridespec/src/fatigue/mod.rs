//! Spectral fatigue of a stationary Gaussian response (docs/fatigue.md): damage rate and life
//! from a one-sided PSD and a Basquin S–N curve, by the narrow-band, Dirlik and
//! Tovo–Benasciutti methods; and rainflow counting of a history, the time-domain reference.
//!
//! # Conventions
//!
//! The process `x(t)` is zero-mean, stationary and Gaussian (a response about the static
//! equilibrium), with one-sided PSD `G(f)` in unit²/Hz on a grid in Hz. Its moments are taken
//! in Hz ([`crate::stats`]): `m_i = ∫ f^i G(f) df`, so that
//!
//! ```text
//! ν0+ = √(m2/m0)   zero up-crossings per second      νp = √(m4/m2)   peaks per second
//! α1 = m1/√(m0·m2)     α2 = m2/√(m0·m4)     α0.75 = m0.75/√(m0·m1.5)     σ = √m0
//! ```
//!
//! The S–N curve is Basquin's `N·S^k = C` with `S` the **range** of a cycle (peak to valley,
//! twice the amplitude), in the quantity's unit; `C` is then in unit^k ([`SnCurve`]). Damage is
//! Miner's linear sum `D = Σ n_i/N_i`; the damage rate `D` is per second of driving and the life
//! is `1/D` seconds.
//!
//! # The methods
//!
//! Each method gives a density `p(S)` of rainflow ranges and a cycle rate `ν`; then
//! `D = ν/C · ∫ S^k p(S) dS`.
//!
//! **Narrow-band** (Miles 1954; Bendat 1964). One cycle per zero up-crossing, amplitudes
//! Rayleigh, range `S = 2A`:
//!
//! ```text
//! D_NB = ν0+ · (2√(2 m0))^k · Γ(1 + k/2) / C
//! ```
//!
//! It is exact for a narrow-band process and an upper bound of the rainflow damage of any
//! Gaussian process (Rychlik 1993).
//!
//! **Dirlik** (1985, PhD thesis, University of Warwick). With `Z = S/(2√m0)`, `γ = α2` and
//! `xm = (m1/m0)·√(m2/m4)`:
//!
//! ```text
//! D1 = 2(xm − γ²)/(1 + γ²)            R = (γ − xm − D1²)/(1 − γ − D1 + D1²)
//! D2 = (1 − γ − D1 + D1²)/(1 − R)     D3 = 1 − D1 − D2       Q = 1.25(γ − D3 − D2·R)/D1
//! p(S) = [D1/Q·e^(−Z/Q) + D2·Z/R²·e^(−Z²/(2R²)) + D3·Z·e^(−Z²/2)] / (2√m0),   ν = νp
//! D_DK = νp/C · (2√m0)^k · [D1·Q^k·Γ(1+k) + (√2)^k·Γ(1+k/2)·(D2·|R|^k + D3)]
//! ```
//!
//! **Tovo–Benasciutti** (Benasciutti & Tovo, *Int. J. Fatigue* 27 (2005) 867–877). The rainflow
//! damage lies between the range-count damage `D_RC = α2^(k−1)·D_NB` (ranges between adjacent
//! extremes, a lower bound) and `D_NB`; it is taken as their combination
//!
//! ```text
//! D_TB = b·D_NB + (1 − b)·D_RC = [b + (1 − b)·α2^(k−1)] · D_NB
//! b = (α1 − α2)·[1.112·(1 + α1α2 − (α1 + α2))·e^(2.11·α2) + (α1 − α2)] / (α2 − 1)²
//! ```
//!
//! ([`Method::TovoBenasciutti`]), and with the simpler weight of Benasciutti & Tovo
//! (*Probabilistic Engineering Mechanics* 21 (2006) 287–299), the α0.75 weighting,
//!
//! ```text
//! b = (α0.75² − α2²)/(1 − α2²)
//! ```
//!
//! ([`Method::TovoBenasciuttiAlpha075`]). `b` is clamped to [0, 1].
//!
//! As `α2 → 1` (narrow band) Dirlik's and both Tovo–Benasciutti estimates tend to `D_NB`; below
//! `1 − α2 <` [`NARROW_BAND_LIMIT`], where their parameters become 0/0 in floating point, they
//! return `D_NB`. Every power and Gamma function is evaluated in logarithms, so a large `k`
//! does not overflow before the division by `C`.
//!
//! # Rainflow
//!
//! [`rainflow()`] counts a history by ASTM E1049-85 §5.4.4 (the three-point method with half
//! cycles); [`rainflow::miner_damage`] sums `count·S^k/C` over its cycles.
//!
//! # Over a study
//!
//! [`Study::fatigue`](crate::study::Study::fatigue) evaluates every force quantity (or the
//! quantities named) of every case at every speed of the sweep, from the response PSDs on the
//! study's grid and integration band, and aggregates over a speed distribution:
//! `D̄ = Σ_s w_s·D_s` with `w_s` the (normalised) fraction of driving time at speed `v_s`. The
//! life in distance at a speed is `life_s·v`, and for the aggregate `life_s·Σ_s w_s·v_s`.
//!
//! ```
//! use ridespec::fatigue::{damage_rate, FatigueMoments, Method, SnCurve};
//!
//! // A narrow band: white noise of 1 N²/Hz between 9.9 and 10.1 Hz (σ² = 0.2 N²).
//! let freqs: Vec<f64> = (0..=200).map(|j| 9.9 + 0.001 * j as f64).collect();
//! let psd = vec![1.0; freqs.len()];
//! let m = FatigueMoments::from_psd_trapezoid(&psd, &freqs)?;
//! let sn = SnCurve::new(3.0, 1e6)?; // N·S³ = 10⁶ N³, S the range
//! let nb = damage_rate(&m, &sn, Method::NarrowBand)?;
//! let dirlik = damage_rate(&m, &sn, Method::Dirlik)?;
//! assert!((dirlik / nb - 1.0).abs() < 0.01);
//! # Ok::<(), ridespec::Error>(())
//! ```

mod methods;
mod moments;
pub mod rainflow;
mod sn;
mod study;
#[cfg(test)]
mod tests;

pub use methods::{damage_rate, life_s, Method, NARROW_BAND_LIMIT};
pub use moments::{FatigueMoments, NEGATIVE_ROUNDING};
pub use rainflow::{miner_damage, rainflow, Cycle, RainflowCounter};
pub use sn::SnCurve;
pub use study::{CaseFatigue, FatigueSpec, StudyFatigue, WeightSource};
