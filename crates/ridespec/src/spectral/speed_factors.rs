//! The speed-dependent road factors `Q_g(f, v) = G_kind(f, v)·e^{−j2πf·lag_g/v}`: one set per
//! speed ([`InputSpectra`]) or every speed of a sweep stacked ([`SpeedSweep`]). They depend on
//! the road, the input layout and the speed, not on the vehicle's dynamics.

use super::input_matrix::{check_symmetry, phasor, InputMatrix};
use crate::error::{self, Error, Result};
use crate::linalg::C64;
use crate::road::{RoadSpectrum, RoadSymmetry, TwoTrackSpectra};

/// The road factors of every speed of a sweep, stacked for [`SpectralKernel::mean_squares`].
#[derive(Debug, Clone)]
pub(crate) struct SpeedSweep {
    pub(super) n_speeds: usize,
    pub(super) q_dq: Vec<f64>,
    /// Each speed's support `(k0, k1)` (see [`InputSpectra::support`]).
    supports: Vec<(usize, usize)>,
}

/// Frequencies per block of the sweep's matrix product ([`SpeedSweep::blocks`]).
const SWEEP_BLOCK: usize = 128;

impl SpeedSweep {
    /// The blocks of the mean-square product: for each run of `SWEEP_BLOCK` frequencies, the
    /// runs of consecutive speeds whose support reaches into it, with the block's columns
    /// (`stride` per frequency). Factors outside a speed's support are zero, so leaving them
    /// out changes nothing but the work.
    pub(super) fn blocks(
        &self,
        stride: usize,
    ) -> Vec<(std::ops::Range<usize>, std::ops::Range<usize>)> {
        let n_freqs = self.q_dq.len() / (self.n_speeds * stride).max(1);
        let mut out = Vec::new();
        let mut f0 = 0;
        while f0 < n_freqs {
            let f1 = (f0 + SWEEP_BLOCK).min(n_freqs);
            let mut run: Option<usize> = None;
            for s in 0..=self.n_speeds {
                let active = self
                    .supports
                    .get(s)
                    .is_some_and(|&(k0, k1)| k0 < f1 && k1 > f0);
                match (active, run) {
                    (true, None) => run = Some(s),
                    (false, Some(r)) => {
                        out.push((r..s, f0 * stride..f1 * stride));
                        run = None;
                    }
                    _ => {}
                }
            }
            f0 = f1;
        }
        out
    }
}

/// The speed-dependent factors `Q_g(f) = G_kind(f, v)·e^{−j2πf·lag_g/v}` of every term, on a grid.
/// They depend on the road, the input layout and the speed, not on the vehicle's dynamics, so one
/// set serves every case of a study.
#[derive(Debug, Clone)]
pub struct InputSpectra {
    pub(super) stride: usize,
    /// Grid index range outside which every factor is zero (the road band at this speed).
    pub(super) support: (usize, usize),
    /// `[k][Re Q_g, −Im Q_g, …]`: `G_y(f_k)` is the dot product with the kernel's slice.
    pub(super) q: Vec<f64>,
    /// The same times the quadrature weight of frequency k.
    pub(super) q_dq: Vec<f64>,
}

impl InputSpectra {
    /// The grid index range `k0..k1` outside which every factor, and so every response PSD at
    /// this speed, is zero.
    pub fn support(&self) -> std::ops::Range<usize> {
        self.support.0..self.support.1
    }

    /// The factors at speed `v` for a road described by spectra, with quadrature weights
    /// `quad_weights` (see [`trapezoid_weights`](super::trapezoid_weights)) for the mean square.
    ///
    /// # Errors
    ///
    /// As [`InputSpectra::from_spectra`]: a speed that is not positive, a road without a
    /// property the layout was simplified for, or weights of another length than the grid.
    pub fn new(
        layout: &InputMatrix,
        road: &RoadSpectrum,
        freqs_hz: &[f64],
        speed_mps: f64,
        quad_weights: &[f64],
    ) -> Result<Self> {
        error::positive("speed_mps", speed_mps)?;
        check_symmetry(layout, road.symmetry())?;
        let spectra: Vec<TwoTrackSpectra> = freqs_hz
            .iter()
            .map(|&f| road.temporal(f, speed_mps))
            .collect();
        Self::from_spectra(layout, freqs_hz, &spectra, speed_mps, quad_weights)
    }

    /// The factors from temporal two-track spectra given per grid frequency (m²/Hz; or line
    /// powers in m² with unit quadrature weights, for a discrete spectrum).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a speed that is not positive or spectra that lack a
    /// property the layout was simplified for ([`InputMatrix::for_road`]); [`Error::Length`]
    /// when `spectra` or `quad_weights` do not have one value per frequency.
    pub fn from_spectra(
        layout: &InputMatrix,
        freqs_hz: &[f64],
        spectra: &[TwoTrackSpectra],
        speed_mps: f64,
        quad_weights: &[f64],
    ) -> Result<Self> {
        error::positive("speed_mps", speed_mps)?;
        for (what, len) in [
            ("spectra", spectra.len()),
            ("quad_weights", quad_weights.len()),
        ] {
            if len != freqs_hz.len() {
                return Err(Error::Length {
                    what: what.into(),
                    expected: freqs_hz.len(),
                    found: len,
                });
            }
        }
        check_symmetry(layout, RoadSymmetry::of_spectra(spectra))?;
        let stride = layout.columns();
        let mut q = vec![0.0; freqs_hz.len() * stride];
        let support = fill_factors(layout, freqs_hz, spectra, speed_mps, None, &mut q);
        let mut q_dq = vec![0.0; q.len()];
        for (k, &w) in quad_weights
            .iter()
            .enumerate()
            .take(support.1)
            .skip(support.0)
        {
            let r = k * stride..(k + 1) * stride;
            for (a, b) in q_dq[r.clone()].iter_mut().zip(&q[r]) {
                *a = b * w;
            }
        }
        Ok(InputSpectra {
            stride,
            support,
            q,
            q_dq,
        })
    }
}

/// Writes the factors `[Re Q_g, −Im Q_g, …]` (one value for a real group) of every frequency
/// into `out`, times the quadrature weight of each frequency when `quad_weights` is given;
/// returns the support `(k0, k1)` of nonzero spectra. `out` must be zero on entry.
fn fill_factors(
    layout: &InputMatrix,
    freqs_hz: &[f64],
    spectra: &[TwoTrackSpectra],
    speed_mps: f64,
    quad_weights: Option<&[f64]>,
    out: &mut [f64],
) -> (usize, usize) {
    let stride = layout.columns();
    let nf = freqs_hz.len();
    let is_zero = |s: &TwoTrackSpectra| s.rr == 0.0 && s.ll == 0.0 && s.lr.norm_sqr() == 0.0;
    let k0 = spectra.iter().position(|s| !is_zero(s)).unwrap_or(nf);
    let k1 = spectra
        .iter()
        .rposition(|s| !is_zero(s))
        .map_or(k0, |k| k + 1);
    // The distinct lags: a full car has 0 and ±L, so one sin/cos per frequency.
    let mut lags: Vec<f64> = Vec::new();
    for t in &layout.terms {
        if t.lag_m != 0.0 && !lags.iter().any(|&l| l == t.lag_m.abs()) {
            lags.push(t.lag_m.abs());
        }
    }
    let lag_of: Vec<(usize, bool)> = layout
        .terms
        .iter()
        .map(|t| {
            let i = lags.iter().position(|&l| l == t.lag_m.abs()).unwrap_or(0);
            (i, t.lag_m > 0.0)
        })
        .collect();
    let mut ph = vec![C64::new(1.0, 0.0); lags.len()];
    for k in k0..k1 {
        let (f, s) = (freqs_hz[k], &spectra[k]);
        for (p, &l) in ph.iter_mut().zip(&lags) {
            *p = phasor(f, l, speed_mps);
        }
        let dq = quad_weights.map_or(1.0, |w| w[k]);
        let slot = &mut out[k * stride..(k + 1) * stride];
        let mut col = 0;
        for (g, t) in layout.terms.iter().enumerate() {
            let mut v = t.kind.value(s) * dq;
            if t.lag_m != 0.0 {
                let (i, positive) = lag_of[g];
                v *= if positive { ph[i] } else { ph[i].conj() };
            }
            slot[col] = v.re;
            if !t.real {
                slot[col + 1] = -v.im;
            }
            col += t.width();
        }
    }
    (k0, k1)
}

/// A road's temporal two-track spectra at every speed and frequency of a sweep,
/// `[speed][frequency]`: what the factors of any set of road inputs on that road are made
/// from. They do not depend on where the inputs are, so vehicles whose wheelbases differ share
/// them ([`SpeedSweep::from_table`]).
#[derive(Debug, Clone)]
pub(crate) struct SpectraTable {
    n_freqs: usize,
    spectra: Vec<TwoTrackSpectra>,
}

impl SpectraTable {
    /// The spectra of `road` on `freqs_hz` at every speed, in parallel over the speeds.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`speeds[i]`) for a speed that is not positive.
    pub(crate) fn new(road: &RoadSpectrum, freqs_hz: &[f64], speeds_mps: &[f64]) -> Result<Self> {
        use rayon::prelude::*;
        for (i, &v) in speeds_mps.iter().enumerate() {
            error::positive(&format!("speeds[{i}]"), v)?;
        }
        let n_freqs = freqs_hz.len();
        let mut spectra = vec![TwoTrackSpectra::ZERO; n_freqs * speeds_mps.len()];
        spectra
            .par_chunks_mut(n_freqs.max(1))
            .zip(speeds_mps.par_iter())
            .for_each(|(out, &v)| {
                for (o, &f) in out.iter_mut().zip(freqs_hz) {
                    *o = road.temporal(f, v);
                }
            });
        Ok(SpectraTable { n_freqs, spectra })
    }

    fn at_speed(&self, s: usize) -> &[TwoTrackSpectra] {
        &self.spectra[s * self.n_freqs..(s + 1) * self.n_freqs]
    }
}

impl SpeedSweep {
    /// The stacked factors of a road at every speed from its spectra `table` (same speeds and
    /// grid), computed in parallel straight into one buffer (no per-speed copies): what
    /// [`SpectralKernel::mean_squares`] needs.
    ///
    /// # Errors
    ///
    /// [`Error::Length`] for quadrature weights or a table off the grid or the speeds;
    /// [`Error::InvalidParameter`] (`road`) when the road lacks a property the layout assumes.
    pub(crate) fn from_table(
        layout: &InputMatrix,
        road: &RoadSpectrum,
        table: &SpectraTable,
        freqs_hz: &[f64],
        speeds_mps: &[f64],
        quad_weights: &[f64],
    ) -> Result<Self> {
        use rayon::prelude::*;
        if quad_weights.len() != freqs_hz.len() {
            return Err(Error::Length {
                what: "quad_weights".into(),
                expected: freqs_hz.len(),
                found: quad_weights.len(),
            });
        }
        if table.n_freqs != freqs_hz.len()
            || table.spectra.len() != table.n_freqs * speeds_mps.len()
        {
            return Err(Error::Length {
                what: "road spectra table".into(),
                expected: freqs_hz.len() * speeds_mps.len(),
                found: table.spectra.len(),
            });
        }
        check_symmetry(layout, road.symmetry())?;
        let k = layout.columns() * freqs_hz.len();
        let mut q_dq = vec![0.0; speeds_mps.len() * k];
        let supports = q_dq
            .par_chunks_mut(k.max(1))
            .zip(speeds_mps.par_iter())
            .enumerate()
            .map(|(s, (out, &v))| {
                fill_factors(
                    layout,
                    freqs_hz,
                    table.at_speed(s),
                    v,
                    Some(quad_weights),
                    out,
                )
            })
            .collect();
        Ok(SpeedSweep {
            n_speeds: speeds_mps.len(),
            q_dq,
            supports,
        })
    }
}
