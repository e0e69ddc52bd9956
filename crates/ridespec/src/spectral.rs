//! Input spectral matrix, response PSD and RMS (SPEC §5–6, paper Eqs. 12, 15, 20).
//!
//! For a response quantity with FRF row `h` (one entry per road input) the response PSD is the
//! quadratic form
//!
//! ```text
//! G_y(f) = h(f) · G_uu(f) · h(f)ᴴ          (one-sided, Hz; cross-spectra G_xy ∝ E[X·Y*])
//! ```
//!
//! with the `m × m` input spectral matrix of SPEC §5,
//! `G_uu[i][j] = G_{track(i),track(j)}(f) · e^{−j2πf·lag_ij/v}`. The lag of a pair is a distance:
//! `lag_ij = x_j − x_i` for the consistent form, so a front input i and a rear input j (x_j − x_i =
//! −L) carry `e^{+j2πfL/v}`, as SPEC §5 requires.
//!
//! The engine never forms `G_uu`. It groups the terms of the quadratic form by (cross-spectrum,
//! lag) into a few [`CrossTerm`]s `g`. Per vehicle and grid it stores, for each output and group,
//! the coefficient `C_g(f) = Σ_{(i,j)∈g} w_ij·h_i h_j*` (`w_ij = 2` for a pair that stands for
//! itself and its Hermitian mirror, else 1); per speed and grid, shared by every vehicle of a
//! study, it stores `Q_g(f) = G_kind(f, v)·e^{−j2πf·lag_g/v}`. Then
//!
//! ```text
//! G_y(f) = Σ_g Re(C_g(f) · Q_g(f))
//! ```
//!
//! A group whose `Q_g` is real (zero lag, real spectrum) needs only `Re C_g`. For the paper's
//! car the general layout has 7 groups in 12 real columns. A road with equal tracks and a real
//! coherence (the embedded default) lets `G_LL` join `G_RR` and `G_RL` join `G_LR`
//! ([`InputMatrix::for_road`]): 4 groups in 6 columns, about 12 flops per frequency, speed and
//! output.

use crate::conventions::Track;
use crate::cpu::multiversion;
use crate::error::{self, Error, Result};
use crate::frf::{Frf, OutputFrf};
use crate::linalg::C64;
use crate::model::OutputRow;
use crate::model::{Formulation, RoadInput};
use crate::road::{RoadSpectrum, TwoTrackSpectra};
use std::f64::consts::PI;

/// Which of the road's spectra an entry of `G_uu` uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SpectrumKind {
    /// `G_RR`.
    RightRight,
    /// `G_LL`.
    LeftLeft,
    /// `G_LR ∝ E[L·R*]`.
    LeftRight,
    /// `G_RL = conj(G_LR)`.
    RightLeft,
}

impl SpectrumKind {
    fn of(a: Track, b: Track) -> Self {
        match (a, b) {
            (Track::Right, Track::Right) => SpectrumKind::RightRight,
            (Track::Left, Track::Left) => SpectrumKind::LeftLeft,
            (Track::Left, Track::Right) => SpectrumKind::LeftRight,
            (Track::Right, Track::Left) => SpectrumKind::RightLeft,
        }
    }

    /// The value of this spectrum from a set of two-track spectra.
    pub fn value(self, s: &TwoTrackSpectra) -> C64 {
        match self {
            SpectrumKind::RightRight => C64::new(s.rr, 0.0),
            SpectrumKind::LeftLeft => C64::new(s.ll, 0.0),
            SpectrumKind::LeftRight => s.lr,
            SpectrumKind::RightLeft => s.lr.conj(),
        }
    }
}

/// What is known about a road's spectra at every frequency and speed. Each property lets terms
/// of the quadratic form merge (SPEC §5 is the general form; these are exact special cases).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RoadSymmetry {
    /// `G_RR = G_LL` everywhere (both tracks have the same PSD).
    pub equal_tracks: bool,
    /// `G_LR` is real everywhere (a real coherence).
    pub real_cross: bool,
    /// `G_LR = 0` everywhere (independent tracks).
    pub uncorrelated: bool,
}

impl RoadSymmetry {
    /// Nothing known: the general form.
    pub const NONE: RoadSymmetry = RoadSymmetry {
        equal_tracks: false,
        real_cross: false,
        uncorrelated: false,
    };

    /// The properties that a set of spectra actually has (exact comparisons).
    pub fn of_spectra(spectra: &[TwoTrackSpectra]) -> Self {
        RoadSymmetry {
            equal_tracks: spectra.iter().all(|s| s.rr == s.ll),
            real_cross: spectra.iter().all(|s| s.lr.im == 0.0),
            uncorrelated: spectra.iter().all(|s| s.lr.re == 0.0 && s.lr.im == 0.0),
        }
    }

    /// Whether spectra with the properties `self` satisfy everything `assumed` takes for granted.
    pub fn satisfies(self, assumed: RoadSymmetry) -> bool {
        (self.equal_tracks || !assumed.equal_tracks)
            && (self.real_cross || !assumed.real_cross)
            && (self.uncorrelated || !assumed.uncorrelated)
    }
}

/// One group of terms of the quadratic form `h G_uu hᴴ`: every pair (i, j) whose `G_uu[i][j]`
/// carries the same spectrum and the same lag. The group contributes
/// `Re(C·Q)`, `C = Σ w·h_i h_j*` over its pairs, `Q = G_kind·e^{−j2πf·lag/v}`.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossTerm {
    /// The spectrum.
    pub kind: SpectrumKind,
    /// The lag, m: the entry carries `e^{−j2πf·lag/v}`.
    pub lag_m: f64,
    /// The `(i, j, w)` index pairs of the group with their weights: 2 for a pair that stands for
    /// itself and its Hermitian mirror, else 1.
    pub pairs: Vec<(usize, usize, f64)>,
    /// `Q` is real at every frequency (zero lag and a real spectrum): the group needs one
    /// column instead of two.
    pub real: bool,
}

impl CrossTerm {
    /// Number of real columns the group takes in the engine's flat layout.
    pub fn width(&self) -> usize {
        if self.real {
            1
        } else {
            2
        }
    }
}

/// The structure of the input spectral matrix for a set of road inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct InputMatrix {
    n_inputs: usize,
    terms: Vec<CrossTerm>,
    /// What the grouping takes for granted about the road.
    assumes: RoadSymmetry,
}

impl InputMatrix {
    /// The layout for `inputs` in the chosen formulation, valid for any road.
    ///
    /// - `Consistent`: `G_uu[i][j] = G_{track(i),track(j)}·e^{−j2πf(x_j − x_i)/v}` (SPEC §5).
    ///   The matrix is Hermitian, so only i ≤ j is kept, the i < j terms with weight 2.
    /// - `PaperAsPrinted`: the printed Eq. 15 for the four inputs FR, FL, RR, RL. It uses `S_LR`
    ///   where `S_RL` belongs, and it puts `e^{−jωσ}` on the (front, rear) entries, i.e. lag
    ///   `x_i − x_j` (SPEC §9 item 3). All 16 entries are kept and the real part of the form is
    ///   taken. Eq. 15's L/R letters are read through the paper's own Eqs. 16–17, which compute
    ///   "S_LL" from u1 (the front-right input): each input keeps its own track's auto-spectrum.
    pub fn new(inputs: &[RoadInput], formulation: Formulation) -> Result<Self> {
        let m = inputs.len();
        let mut entries: Vec<(SpectrumKind, f64, (usize, usize, f64))> = Vec::new();
        match formulation {
            Formulation::Consistent => {
                for i in 0..m {
                    for j in i..m {
                        let kind = SpectrumKind::of(inputs[i].track, inputs[j].track);
                        let lag = inputs[j].x_m - inputs[i].x_m;
                        let weight = if i == j { 1.0 } else { 2.0 };
                        entries.push((kind, lag, (i, j, weight)));
                    }
                }
            }
            Formulation::PaperAsPrinted => {
                if m != 4 {
                    return Err(Error::invalid(
                        "formulation",
                        format!("paper-as-printed Eq. 15 needs the full car's four inputs, the model has {m}"),
                    ));
                }
                for i in 0..4 {
                    for j in 0..4 {
                        let kind = match SpectrumKind::of(inputs[i].track, inputs[j].track) {
                            SpectrumKind::RightLeft => SpectrumKind::LeftRight,
                            k => k,
                        };
                        let lag = inputs[i].x_m - inputs[j].x_m;
                        entries.push((kind, lag, (i, j, 1.0)));
                    }
                }
            }
        }
        Ok(Self::group(m, entries, RoadSymmetry::NONE))
    }

    /// The layout for `inputs` with the terms merged that are equal for `road` (see
    /// [`InputMatrix::simplified`]). Use it only with factors of that road.
    pub fn for_road(
        inputs: &[RoadInput],
        formulation: Formulation,
        road: &crate::road::RoadSpectrum,
    ) -> Result<Self> {
        Ok(Self::new(inputs, formulation)?.simplified(road.symmetry()))
    }

    /// The same quadratic form with fewer columns for roads that have the properties `sym`:
    /// equal tracks make `G_LL` the same term as `G_RR`, a real cross-spectrum makes `G_RL` the
    /// same as `G_LR` (and real at zero lag), and independent tracks drop the cross terms.
    /// [`InputSpectra`] refuses spectra that lack an assumed property.
    pub fn simplified(&self, sym: RoadSymmetry) -> InputMatrix {
        let mut entries = Vec::new();
        for t in &self.terms {
            let kind = match t.kind {
                SpectrumKind::LeftLeft if sym.equal_tracks => SpectrumKind::RightRight,
                SpectrumKind::RightLeft if sym.real_cross => SpectrumKind::LeftRight,
                k => k,
            };
            let cross = matches!(kind, SpectrumKind::LeftRight | SpectrumKind::RightLeft);
            if cross && sym.uncorrelated {
                continue;
            }
            for &p in &t.pairs {
                entries.push((kind, t.lag_m, p));
            }
        }
        let assumes = RoadSymmetry {
            equal_tracks: sym.equal_tracks || self.assumes.equal_tracks,
            real_cross: sym.real_cross || self.assumes.real_cross,
            uncorrelated: sym.uncorrelated || self.assumes.uncorrelated,
        };
        Self::group(self.n_inputs, entries, assumes)
    }

    fn group(
        n_inputs: usize,
        entries: Vec<(SpectrumKind, f64, (usize, usize, f64))>,
        assumes: RoadSymmetry,
    ) -> Self {
        let mut terms: Vec<CrossTerm> = Vec::new();
        for (kind, lag_m, pair) in entries {
            // Lags are differences of the same few positions: compare with a tolerance.
            if let Some(t) = terms
                .iter_mut()
                .find(|t| t.kind == kind && (t.lag_m - lag_m).abs() < 1e-12)
            {
                t.pairs.push(pair);
            } else {
                let auto = matches!(kind, SpectrumKind::RightRight | SpectrumKind::LeftLeft);
                terms.push(CrossTerm {
                    kind,
                    lag_m,
                    pairs: vec![pair],
                    real: lag_m == 0.0 && (auto || assumes.real_cross),
                });
            }
        }
        InputMatrix {
            n_inputs,
            terms,
            assumes,
        }
    }

    /// The groups of terms.
    pub fn terms(&self) -> &[CrossTerm] {
        &self.terms
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// What the grouping takes for granted about the road's spectra.
    pub fn assumes(&self) -> RoadSymmetry {
        self.assumes
    }

    /// Number of real values per frequency in the engine's flat layout (one per real group,
    /// two per complex group).
    pub fn columns(&self) -> usize {
        self.terms.iter().map(CrossTerm::width).sum()
    }

    /// The full `m × m` matrix `G_uu(f)`, row-major, from temporal two-track spectra at `f` and
    /// speed `v`. For reports and tests; the engine does not use it.
    pub fn matrix(&self, spectra: &TwoTrackSpectra, f_hz: f64, speed_mps: f64) -> Vec<C64> {
        let m = self.n_inputs;
        let mut g = vec![C64::new(0.0, 0.0); m * m];
        for t in &self.terms {
            let q = t.kind.value(spectra) * phasor(f_hz, t.lag_m, speed_mps);
            for &(i, j, w) in &t.pairs {
                g[i * m + j] = q;
                if w == 2.0 {
                    g[j * m + i] = q.conj();
                }
            }
        }
        g
    }
}

/// `e^{−j2πf·lag/v}`.
fn phasor(f_hz: f64, lag_m: f64, speed_mps: f64) -> C64 {
    C64::from_polar(1.0, -2.0 * PI * f_hz * lag_m / speed_mps)
}

/// Per-output coefficients `C_g(f)` of the quadratic form, computed once per vehicle and grid.
///
/// Stored per output as one flat array, frequency-major: at frequency k the
/// [`InputMatrix::columns`] values `[Re C_0, Im C_0, Re C_1, …]` (only `Re C_g` for a real
/// group). [`InputSpectra`] stores its factors in the same layout with the imaginary part
/// negated, so that `G_y(f_k)` is a dot product of two slices and `∫ G_y df` is one long dot
/// product.
#[derive(Debug, Clone)]
pub struct SpectralKernel {
    n_freqs: usize,
    stride: usize,
    n_outputs: usize,
    /// `[stored row][k][column]`, one row of `n_freqs·stride` values per stored row.
    c: Vec<f64>,
    /// Where each output's coefficients are: `(stored row, constant factor)`. A
    /// [`KernelRow::Multiple`] shares its base's stored row.
    at: Vec<(usize, f64)>,
}

/// One row of a [`SpectralKernel`].
#[derive(Debug, Clone, Copy)]
pub enum KernelRow<'a> {
    /// The coefficients of a quantity's FRF.
    Frf(&'a OutputFrf),
    /// The coefficients of a response quantity of a system's FRF, its FRF row evaluated a
    /// block of frequencies at a time and never stored whole (cheaper than [`Frf::output`]
    /// followed by [`KernelRow::Frf`], with the same values).
    Response {
        /// The system's FRF.
        frf: &'a Frf,
        /// The quantity.
        row: &'a OutputRow,
    },
    /// An earlier row's coefficients times a real factor per frequency: the row of a quantity
    /// whose FRF is `a(f)` times that row's, with `factors[k] = |a(f_k)|²` (a velocity from a
    /// displacement, a frequency-weighted acceleration; see
    /// [`crate::model::OutputRow::proportional_to`]).
    Scaled {
        /// Index of the row it scales (an earlier row).
        of: usize,
        /// `|a(f_k)|²`, one per frequency.
        factors: &'a [f64],
    },
    /// An earlier row times a constant `|a|²` (a tyre force from the tyre deflection): it
    /// stores no coefficients and costs no matrix-product row; its PSD and mean square are the
    /// earlier row's times `scale`.
    Multiple {
        /// Index of the row it multiplies (an earlier row).
        of: usize,
        /// `|a|²`.
        scale: f64,
    },
}

impl SpectralKernel {
    /// Builds the coefficients for each output FRF (all on the same grid, with the layout's
    /// number of inputs).
    pub fn new(layout: &InputMatrix, outputs: &[OutputFrf]) -> Result<Self> {
        let rows: Vec<KernelRow> = outputs.iter().map(KernelRow::Frf).collect();
        Self::from_rows(layout, &rows)
    }

    /// Builds the coefficients row by row; a [`KernelRow::Scaled`] row costs one multiplication
    /// per coefficient instead of the quadratic form of an FRF.
    pub fn from_rows(layout: &InputMatrix, rows: &[KernelRow]) -> Result<Self> {
        Self::from_rows_in(layout, rows, Vec::new())
    }

    /// [`Self::from_rows`] storing the coefficients in `buffer`'s allocation (its contents are
    /// discarded): a sweep over many vehicles reuses one buffer ([`Self::into_buffer`])
    /// instead of asking the allocator for fresh pages each time.
    pub fn from_rows_in(
        layout: &InputMatrix,
        rows: &[KernelRow],
        mut buffer: Vec<f64>,
    ) -> Result<Self> {
        let n_freqs = rows.first().map_or(0, |r| match r {
            KernelRow::Frf(o) => o.len(),
            KernelRow::Response { frf, .. } => frf.freqs_hz().len(),
            KernelRow::Scaled { factors, .. } => factors.len(),
            KernelRow::Multiple { .. } => 0,
        });
        let stride = layout.columns();
        let row = n_freqs * stride;
        // Rows are appended in order, so nothing is zeroed first.
        buffer.clear();
        buffer.reserve(rows.len() * row);
        let mut c = buffer;
        let mut at: Vec<(usize, f64)> = Vec::with_capacity(rows.len());
        let earlier = |r: usize, of: usize| -> Result<()> {
            if of >= r {
                return Err(Error::invalid(
                    format!("kernel row {r}"),
                    format!("scales row {of}, which is not an earlier row"),
                ));
            }
            Ok(())
        };
        for (r, spec) in rows.iter().enumerate() {
            let stored = c.len() / row.max(1);
            match *spec {
                KernelRow::Frf(out) => {
                    if out.n_inputs() != layout.n_inputs || out.len() != n_freqs {
                        return Err(Error::Length {
                            what: format!("FRF of `{}`", out.name),
                            expected: layout.n_inputs * n_freqs,
                            found: out.n_inputs() * out.len(),
                        });
                    }
                    append_coefficients(layout, out, &mut c);
                    at.push((stored, 1.0));
                }
                KernelRow::Response { frf, row: q } => {
                    if frf.n_inputs() != layout.n_inputs || frf.freqs_hz().len() != n_freqs {
                        return Err(Error::Length {
                            what: format!("FRF of `{}`", q.name),
                            expected: layout.n_inputs * n_freqs,
                            found: frf.n_inputs() * frf.freqs_hz().len(),
                        });
                    }
                    let comb = frf.combination(q)?;
                    append_response_coefficients(layout, frf, &comb, n_freqs, &mut c);
                    at.push((stored, 1.0));
                }
                KernelRow::Multiple { of, scale } => {
                    earlier(r, of)?;
                    let (base, s) = at[of];
                    at.push((base, s * scale));
                }
                KernelRow::Scaled { of, factors } => {
                    earlier(r, of)?;
                    if factors.len() != n_freqs {
                        return Err(Error::Length {
                            what: format!("factors of kernel row {r}"),
                            expected: n_freqs,
                            found: factors.len(),
                        });
                    }
                    let (base, s) = at[of];
                    append_scaled(&mut c, base * row, stride, factors, s);
                    at.push((stored, 1.0));
                }
            }
        }
        Ok(SpectralKernel {
            n_freqs,
            stride,
            n_outputs: rows.len(),
            c,
            at,
        })
    }

    /// The coefficient storage, for reuse by [`Self::from_rows_in`].
    pub fn into_buffer(self) -> Vec<f64> {
        self.c
    }

    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.n_outputs
    }

    /// The stored coefficients output `o` uses, and the constant they are multiplied by.
    fn row(&self, o: usize) -> (&[f64], f64) {
        let n = self.n_freqs * self.stride;
        let (r, s) = self.at[o];
        (&self.c[r * n..(r + 1) * n], s)
    }

    /// Response PSD `G_y(f)` of output `o` on the grid, written into `psd`.
    pub fn psd(&self, road: &InputSpectra, o: usize, psd: &mut [f64]) {
        debug_assert_eq!(psd.len(), self.n_freqs);
        debug_assert_eq!(road.stride, self.stride);
        psd.fill(0.0);
        let (k0, k1) = road.support;
        psd[k0..k1].copy_from_slice(&self.psd_on_band(road, o));
    }

    /// Response PSD of output `o` on the road's band only ([`InputSpectra::support`]); it is
    /// zero outside.
    pub fn psd_on_band(&self, road: &InputSpectra, o: usize) -> Vec<f64> {
        let (k0, k1) = road.support;
        let s = self.stride.max(1);
        let r = k0 * s..k1 * s;
        let (row, scale) = self.row(o);
        let mut g = Vec::with_capacity(k1 - k0);
        extend_slot_dots(&mut g, &row[r.clone()], &road.q[r], s, scale);
        g
    }

    /// Mean square `∫ G_y df` of output `o`, with the quadrature weights `road` was built with.
    pub fn mean_square(&self, road: &InputSpectra, o: usize) -> f64 {
        debug_assert_eq!(road.stride, self.stride);
        let (k0, k1) = road.support;
        let r = k0 * self.stride..k1 * self.stride;
        let (row, scale) = self.row(o);
        scale * dot(&row[r.clone()], &road.q_dq[r])
    }

    /// Mean squares of every output at every speed of a sweep, `[speed][output]`, as one
    /// matrix product.
    pub fn mean_squares(&self, sweep: &SpeedSweep) -> Vec<Vec<f64>> {
        let k = self.n_freqs * self.stride;
        let stored = self.c.len() / k.max(1);
        let flat = crate::linalg::mul_transposed_blocks(
            &sweep.q_dq,
            sweep.n_speeds,
            &self.c,
            stored,
            k,
            &sweep.blocks(self.stride),
        );
        flat.chunks_exact(stored.max(1))
            .take(sweep.n_speeds)
            .map(|per| self.at.iter().map(|&(r, s)| s * per[r]).collect())
            .collect()
    }
}

/// Frequencies per block of [`append_response_coefficients`].
const RESPONSE_BLOCK: usize = 64;

multiversion! {
/// Appends `[Re C_g, Im C_g, …]` of a prepared response quantity of `frf` at every frequency
/// to `c`. Its FRF row is evaluated a block of frequencies at a time, input by input, and the
/// pair products are summed per group over the block before they are written.
fn append_response_coefficients(
    layout: &InputMatrix,
    frf: &Frf,
    comb: &crate::frf::OutputCombination,
    n_freqs: usize,
    c: &mut Vec<f64>,
) {
    const B: usize = RESPONSE_BLOCK;
    let stride = layout.columns().max(1);
    let m = layout.n_inputs;
    c.reserve(n_freqs * stride);
    // The block's slots, appended to `c` when complete (nothing is zeroed first).
    let mut block = vec![0.0; B * stride];
    // `[input][t]` real and imaginary parts of the block, and one group's sums.
    let mut hr = vec![0.0; m * B];
    let mut hi = vec![0.0; m * B];
    let (mut acc_re, mut acc_im) = ([0.0; B], [0.0; B]);
    let mut k0 = 0;
    while k0 < n_freqs {
        let len = B.min(n_freqs - k0);
        frf.output_block(comb, k0, len, B, &mut hr, &mut hi);
        let slots = &mut block[..len * stride];
        let mut col = 0;
        for t in &layout.terms {
            for (p, &(i, j, w)) in t.pairs.iter().enumerate() {
                let (ar, ai) = (&hr[i * B..i * B + len], &hi[i * B..i * B + len]);
                let (br, bi) = (&hr[j * B..j * B + len], &hi[j * B..j * B + len]);
                // h_i·conj(h_j) = (ar·br + ai·bi) + j(ai·br − ar·bi); the first pair assigns.
                let first = p == 0;
                for ((((sr, si), (&ar, &ai)), &br), &bi) in acc_re[..len]
                    .iter_mut()
                    .zip(&mut acc_im[..len])
                    .zip(ar.iter().zip(ai))
                    .zip(br)
                    .zip(bi)
                {
                    let (re, im) = (w * (ar * br + ai * bi), w * (ai * br - ar * bi));
                    if first {
                        (*sr, *si) = (re, im);
                    } else {
                        *sr += re;
                        *si += im;
                    }
                }
            }
            if t.pairs.is_empty() {
                acc_re[..len].fill(0.0);
                acc_im[..len].fill(0.0);
            }
            for (slot, (&re, &im)) in slots
                .chunks_exact_mut(stride)
                .zip(acc_re[..len].iter().zip(&acc_im[..len]))
            {
                slot[col] = re;
                if !t.real {
                    slot[col + 1] = im;
                }
            }
            col += t.width();
        }
        c.extend_from_slice(slots);
        k0 += len;
    }
}
}

multiversion! {
/// Appends a copy of the row of `c` that starts at `from` with `stride` values per frequency,
/// times `s·factors[k]` at frequency k: a chunk at a time through a small buffer, one read and
/// one write per value.
fn append_scaled(c: &mut Vec<f64>, from: usize, stride: usize, factors: &[f64], s: f64) {
    const CHUNK: usize = 64;
    let stride = stride.max(1);
    let mut buf = vec![0.0; CHUNK * stride];
    let mut k0 = 0;
    while k0 < factors.len() {
        let len = CHUNK.min(factors.len() - k0);
        let n = len * stride;
        let src = &c[from + k0 * stride..from + k0 * stride + n];
        for ((dst, src), &a) in buf[..n]
            .chunks_exact_mut(stride)
            .zip(src.chunks_exact(stride))
            .zip(&factors[k0..k0 + len])
        {
            let f = a * s;
            for (d, &x) in dst.iter_mut().zip(src) {
                *d = x * f;
            }
        }
        c.extend_from_slice(&buf[..n]);
        k0 += len;
    }
}
}

/// Appends `[Re C_g, Im C_g, …]` of one FRF at every frequency to `c`.
fn append_coefficients(layout: &InputMatrix, out: &OutputFrf, c: &mut Vec<f64>) {
    let stride = layout.columns().max(1);
    let m = layout.n_inputs.max(1);
    let start = c.len();
    c.resize(start + out.len() * stride, 0.0);
    let row = &mut c[start..];
    let h = out.values();
    // Pair by pair over all frequencies: short, branch-free inner loops.
    let mut col = 0;
    for t in &layout.terms {
        for &(i, j, w) in &t.pairs {
            let slots = row.chunks_exact_mut(stride).zip(h.chunks_exact(m));
            if t.real {
                for (slot, h) in slots {
                    let p = h[i] * h[j].conj();
                    slot[col] += w * p.re;
                }
            } else {
                for (slot, h) in slots {
                    let p = h[i] * h[j].conj();
                    slot[col] += w * p.re;
                    slot[col + 1] += w * p.im;
                }
            }
        }
        col += t.width();
    }
}

/// The road factors of every speed of a sweep, stacked for [`SpectralKernel::mean_squares`].
#[derive(Debug, Clone)]
pub struct SpeedSweep {
    n_speeds: usize,
    q_dq: Vec<f64>,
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
    fn blocks(&self, stride: usize) -> Vec<(std::ops::Range<usize>, std::ops::Range<usize>)> {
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

impl SpeedSweep {
    /// Stacks the per-speed factors (all on one grid and layout).
    pub fn new(speeds: &[InputSpectra]) -> Self {
        let mut q_dq = Vec::with_capacity(speeds.iter().map(|s| s.q_dq.len()).sum());
        for s in speeds {
            q_dq.extend_from_slice(&s.q_dq);
        }
        SpeedSweep {
            n_speeds: speeds.len(),
            q_dq,
            supports: speeds.iter().map(|s| s.support).collect(),
        }
    }
}

/// Values per block of `extend_slot_dots`: computed into a stack buffer by a loop the
/// compiler vectorises, then appended (a `Vec::extend` over an iterator would run in the
/// allocator's generic code, compiled for baseline x86-64 only).
const EXTEND_BLOCK: usize = 64;

multiversion! {
/// Appends `scale·G_y(f_k)` to `g` for the slots of `row` and `q` (`stride` values per
/// frequency).
fn extend_slot_dots(g: &mut Vec<f64>, row: &[f64], q: &[f64], stride: usize, scale: f64) {
    let mut buf = [0.0; EXTEND_BLOCK];
    let n = EXTEND_BLOCK * stride;
    for (c, q) in row.chunks(n).zip(q.chunks(n)) {
        let len = c.len() / stride;
        for ((d, c), q) in buf
            .iter_mut()
            .zip(c.chunks_exact(stride))
            .zip(q.chunks_exact(stride))
        {
            *d = scale * slot_dot(c, q);
        }
        g.extend_from_slice(&buf[..len]);
    }
}
}

/// `G_y(f_k)` from one frequency's kernel and factor slots. Six slots (a two-track road with
/// equal tracks) get a short sum tree instead of a chain of six dependent additions.
#[inline(always)]
fn slot_dot(c: &[f64], q: &[f64]) -> f64 {
    match (c, q) {
        ([c0, c1, c2, c3, c4, c5], [q0, q1, q2, q3, q4, q5]) => {
            (c0 * q0 + c1 * q1) + (c2 * q2 + c3 * q3) + (c4 * q4 + c5 * q5)
        }
        _ => c.iter().zip(q).map(|(a, b)| a * b).sum(),
    }
}

/// A dot product with independent partial sums, so that the compiler can vectorise it.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for l in 0..8 {
            acc[l] += x[l] * y[l];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    acc.iter().sum::<f64>() + tail
}

/// The speed-dependent factors `Q_g(f) = G_kind(f, v)·e^{−j2πf·lag_g/v}` of every term, on a grid.
/// They depend on the road, the input layout and the speed, not on the vehicle's dynamics, so one
/// set serves every case of a study.
#[derive(Debug, Clone)]
pub struct InputSpectra {
    stride: usize,
    /// Grid index range outside which every factor is zero (the road band at this speed).
    support: (usize, usize),
    /// `[k][Re Q_g, −Im Q_g, …]`: `G_y(f_k)` is the dot product with the kernel's slice.
    q: Vec<f64>,
    /// The same times the quadrature weight of frequency k.
    q_dq: Vec<f64>,
}

impl InputSpectra {
    /// The grid index range `k0..k1` outside which every factor, and so every response PSD at
    /// this speed, is zero.
    pub fn support(&self) -> std::ops::Range<usize> {
        self.support.0..self.support.1
    }

    /// The factors at speed `v` for a road described by spectra, with quadrature weights
    /// `quad_weights` (see [`trapezoid_weights`]) for the mean square.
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
    /// powers in m² with unit quadrature weights, for a discrete spectrum). Fails when the
    /// spectra lack a property the layout was simplified for, or the lengths differ.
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

fn check_symmetry(layout: &InputMatrix, actual: RoadSymmetry) -> Result<()> {
    if actual.satisfies(layout.assumes) {
        Ok(())
    } else {
        Err(Error::invalid(
            "road",
            format!(
                "the spectra lack a property the input layout was simplified for ({:?}); build the layout for this road",
                layout.assumes
            ),
        ))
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

impl SpeedSweep {
    /// The stacked factors of a road at every speed, computed in parallel straight into one
    /// buffer (no per-speed copies): what [`SpectralKernel::mean_squares`] needs.
    pub fn from_road(
        layout: &InputMatrix,
        road: &RoadSpectrum,
        freqs_hz: &[f64],
        speeds_mps: &[f64],
        quad_weights: &[f64],
    ) -> Result<Self> {
        use rayon::prelude::*;
        for (i, &v) in speeds_mps.iter().enumerate() {
            error::positive(&format!("speeds[{i}]"), v)?;
        }
        if quad_weights.len() != freqs_hz.len() {
            return Err(Error::Length {
                what: "quad_weights".into(),
                expected: freqs_hz.len(),
                found: quad_weights.len(),
            });
        }
        check_symmetry(layout, road.symmetry())?;
        let k = layout.columns() * freqs_hz.len();
        let mut q_dq = vec![0.0; speeds_mps.len() * k];
        let supports = q_dq
            .par_chunks_mut(k.max(1))
            .zip(speeds_mps.par_iter())
            .map_init(
                || Vec::with_capacity(freqs_hz.len()),
                |spectra, (out, &v)| {
                    spectra.clear();
                    spectra.extend(freqs_hz.iter().map(|&f| road.temporal(f, v)));
                    fill_factors(layout, freqs_hz, spectra, v, Some(quad_weights), out)
                },
            )
            .collect();
        Ok(SpeedSweep {
            n_speeds: speeds_mps.len(),
            q_dq,
            supports,
        })
    }
}

/// Trapezoidal quadrature weights on a grid, restricted to the points inside `band_hz`
/// (inclusive): `∫ G df ≈ Σ_k w_k G(f_k)` over the sub-grid of points in the band (paper Eq. 20).
pub fn trapezoid_weights(freqs_hz: &[f64], band_hz: Option<(f64, f64)>) -> Vec<f64> {
    let (lo, hi) = band_hz.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    let inside: Vec<usize> = (0..freqs_hz.len())
        .filter(|&k| freqs_hz[k] >= lo && freqs_hz[k] <= hi)
        .collect();
    let mut w = vec![0.0; freqs_hz.len()];
    for pair in inside.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let half = 0.5 * (freqs_hz[b] - freqs_hz[a]);
        w[a] += half;
        w[b] += half;
    }
    w
}

/// `√(Σ_k w_k G_k)` for a PSD sampled on a grid, with weights from [`trapezoid_weights`].
pub fn rms(psd: &[f64], weights: &[f64]) -> f64 {
    psd.iter()
        .zip(weights)
        .map(|(g, w)| g * w)
        .sum::<f64>()
        .max(0.0)
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frf::FrequencyGrid;
    use crate::model::full_car::outputs;
    use crate::model::FullCar;

    /// A kernel row built straight from the system FRF (`KernelRow::Response`, evaluated a
    /// block at a time) equals the row built from the stored quantity FRF, for every catalogue
    /// quantity: displacements, rates, accelerations, and rows with a direct road term (tyre
    /// deflection and force), on a grid that is not a whole number of blocks, with tyre
    /// damping, in the general layout.
    #[test]
    fn response_rows_match_stored_frf_rows() {
        let mut car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
        car.tyre_damping_n_s_per_m = [120.0, 150.0, 130.0, 110.0];
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let grid =
            FrequencyGrid::new(0.05, 150.0, 2 * RESPONSE_BLOCK + 37, Default::default()).unwrap();
        let frf = Frf::compute(&model, &grid).unwrap();
        let q = crate::statics::static_equilibrium(&model).unwrap();
        let rows = outputs::catalogue(&car, &q, &[outputs::default_seat()]);
        let stored: Vec<OutputFrf> = rows.iter().map(|r| frf.output(r).unwrap()).collect();
        let layout = InputMatrix::new(&model.inputs, Formulation::Consistent).unwrap();
        let a = SpectralKernel::new(&layout, &stored).unwrap();
        let direct: Vec<KernelRow> = rows
            .iter()
            .map(|row| KernelRow::Response { frf: &frf, row })
            .collect();
        let b = SpectralKernel::from_rows(&layout, &direct).unwrap();
        // The baseline copy of the loops gives the same bits as the AVX2 copy.
        let mut scaled = direct.clone();
        let factors: Vec<f64> = grid.freqs_hz().iter().map(|f| 1.0 + f * f).collect();
        scaled.push(KernelRow::Scaled {
            of: 3,
            factors: &factors,
        });
        let wide = SpectralKernel::from_rows(&layout, &scaled).unwrap();
        crate::cpu::FORCE_BASELINE.store(true, std::sync::atomic::Ordering::Relaxed);
        let narrow = SpectralKernel::from_rows(&layout, &scaled);
        crate::cpu::FORCE_BASELINE.store(false, std::sync::atomic::Ordering::Relaxed);
        assert_eq!(wide.c, narrow.unwrap().c);
        assert_eq!(a.c.len(), b.c.len());
        let n = a.n_freqs * a.stride;
        for (r, (x, y)) in a.c.chunks_exact(n).zip(b.c.chunks_exact(n)).enumerate() {
            let scale = x.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
            for (u, v) in x.iter().zip(y) {
                assert!(
                    (u - v).abs() <= 1e-13 * scale,
                    "{}: {u} vs {v}",
                    rows[r].name
                );
            }
        }
    }
}
