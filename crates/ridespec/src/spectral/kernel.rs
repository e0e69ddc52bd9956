//! The per-vehicle coefficients `C_g(f)` of the quadratic form `G_y = Σ_g Re(C_g·Q_g)`, and the
//! loops that evaluate it: a response PSD as one dot product per frequency, the mean squares of a
//! speed sweep as one blocked matrix product.

use super::input_matrix::InputMatrix;
use super::speed_factors::{InputSpectra, SpeedSweep};
use crate::cpu::multiversion;
use crate::error::{Error, Result};
use crate::frf::{Frf, OutputFrf};
use crate::model::OutputRow;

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
pub(crate) enum KernelRow<'a> {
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
    /// A sum of rows, each times a real factor per frequency: the row of a quantity whose
    /// PSD is the sum of weighted PSDs (the square of a vibration total value). A term that is
    /// not an earlier row is evaluated from the system's FRF into scratch storage and never
    /// stored, so the sum costs one matrix-product row however many terms it has.
    Sum {
        /// The terms.
        terms: &'a [SumTerm],
        /// The system's FRF, for the [`SumSource::Response`] terms.
        frf: &'a Frf,
    },
}

/// One term of a [`KernelRow::Sum`]: `factors[k]` times the coefficients of its source.
#[derive(Debug, Clone)]
pub(crate) struct SumTerm {
    /// Where the coefficients come from.
    pub(crate) source: SumSource,
    /// One real factor per frequency.
    pub(crate) factors: std::sync::Arc<[f64]>,
}

/// The coefficients a [`SumTerm`] scales.
#[derive(Debug, Clone)]
pub(crate) enum SumSource {
    /// An earlier row of the same group.
    Row(usize),
    /// A response quantity of the system's FRF, evaluated for the sum only.
    Response(OutputRow),
}

impl SpectralKernel {
    /// Builds the coefficients for each output FRF (all on the same grid, with the layout's
    /// number of inputs).
    ///
    /// # Errors
    ///
    /// [`Error::Length`] when an FRF has another number of inputs than the layout, or another
    /// number of frequencies than the first FRF.
    pub fn new(layout: &InputMatrix, outputs: &[OutputFrf]) -> Result<Self> {
        let rows: Vec<KernelRow> = outputs.iter().map(KernelRow::Frf).collect();
        Self::from_rows(layout, &rows)
    }

    /// Builds the coefficients row by row; a [`KernelRow::Scaled`] row costs one multiplication
    /// per coefficient instead of the quadratic form of an FRF.
    pub(crate) fn from_rows(layout: &InputMatrix, rows: &[KernelRow]) -> Result<Self> {
        Self::from_rows_in(layout, rows, Vec::new())
    }

    /// [`Self::from_rows`] storing the coefficients in `buffer`'s allocation (its contents are
    /// discarded): a sweep over many vehicles reuses one buffer ([`Self::into_buffer`])
    /// instead of asking the allocator for fresh pages each time.
    pub(crate) fn from_rows_in(
        layout: &InputMatrix,
        rows: &[KernelRow],
        mut buffer: Vec<f64>,
    ) -> Result<Self> {
        buffer.clear();
        let mut kernel = SpectralKernel {
            n_freqs: 0,
            stride: layout.columns(),
            n_outputs: 0,
            c: buffer,
            at: Vec::new(),
        };
        kernel.append_rows(layout, rows)?;
        Ok(kernel)
    }

    /// An empty kernel for `layout` whose rows are appended group by group
    /// ([`Self::append_rows`]), storing the coefficients in `buffer`'s allocation.
    pub(crate) fn empty_in(layout: &InputMatrix, mut buffer: Vec<f64>) -> Self {
        buffer.clear();
        SpectralKernel {
            n_freqs: 0,
            stride: layout.columns(),
            n_outputs: 0,
            c: buffer,
            at: Vec::new(),
        }
    }

    /// Appends a group of rows (one vehicle's) after the rows already there. The `of` of a
    /// [`KernelRow::Scaled`] or [`KernelRow::Multiple`] counts from the group's first row. The
    /// grid is the first row's when the kernel is empty, else must be the kernel's.
    ///
    /// # Errors
    ///
    /// As [`Self::new`]; a row that refers to a row that is not an earlier one of its group.
    pub(crate) fn append_rows(&mut self, layout: &InputMatrix, rows: &[KernelRow]) -> Result<()> {
        if self.n_outputs == 0 {
            self.n_freqs = rows.first().map_or(0, |r| match r {
                KernelRow::Frf(o) => o.len(),
                KernelRow::Response { frf, .. } => frf.freqs_hz().len(),
                KernelRow::Scaled { factors, .. } => factors.len(),
                KernelRow::Multiple { .. } => 0,
                KernelRow::Sum { frf, .. } => frf.freqs_hz().len(),
            });
        }
        let n_freqs = self.n_freqs;
        let stride = layout.columns();
        debug_assert_eq!(stride, self.stride);
        let row = n_freqs * stride;
        let group = self.at.len();
        // Rows are appended in order, so nothing is zeroed first.
        self.c.reserve(rows.len() * row);
        let c = &mut self.c;
        let at = &mut self.at;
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
                    append_coefficients(layout, out, c);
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
                    append_response_coefficients(layout, frf, &comb, n_freqs, c);
                    at.push((stored, 1.0));
                }
                KernelRow::Multiple { of, scale } => {
                    earlier(r, of)?;
                    let (base, s) = at[group + of];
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
                    let (base, s) = at[group + of];
                    append_scaled(c, base * row, stride, factors, s);
                    at.push((stored, 1.0));
                }
                KernelRow::Sum { terms, frf } => {
                    let start = c.len();
                    c.resize(start + row, 0.0);
                    let mut scratch = Vec::new();
                    for (t, term) in terms.iter().enumerate() {
                        if term.factors.len() != n_freqs {
                            return Err(Error::Length {
                                what: format!("factors of term {t} of kernel row {r}"),
                                expected: n_freqs,
                                found: term.factors.len(),
                            });
                        }
                        let (done, sum) = c.split_at_mut(start);
                        match &term.source {
                            SumSource::Row(of) => {
                                earlier(r, *of)?;
                                let (base, s) = at[group + of];
                                let src = &done[base * row..(base + 1) * row];
                                accumulate_scaled(sum, src, stride, &term.factors, s);
                            }
                            SumSource::Response(q) => {
                                if frf.n_inputs() != layout.n_inputs
                                    || frf.freqs_hz().len() != n_freqs
                                {
                                    return Err(Error::Length {
                                        what: format!("FRF of `{}`", q.name),
                                        expected: layout.n_inputs * n_freqs,
                                        found: frf.n_inputs() * frf.freqs_hz().len(),
                                    });
                                }
                                let comb = frf.combination(q)?;
                                scratch.clear();
                                append_response_coefficients(
                                    layout,
                                    frf,
                                    &comb,
                                    n_freqs,
                                    &mut scratch,
                                );
                                accumulate_scaled(sum, &scratch, stride, &term.factors, 1.0);
                            }
                        }
                    }
                    at.push((stored, 1.0));
                }
            }
        }
        self.n_outputs = self.at.len();
        Ok(())
    }

    /// The coefficients of cross terms: for each pair `(a, b)` of FRF rows (frequency-major,
    /// `n_inputs` values per frequency, on `n_freqs` frequencies) the coefficients
    /// `C_g = Σ_{(i,j,w)∈g} w·(a_i b_j* + b_i a_j*)/2`, so that `Σ_g Re(C_g·Q_g)` is the
    /// symmetric cross form `Re(a G_uu bᴴ + b G_uu aᴴ)/2` of the layout (`G_y` itself when
    /// `a = b`), and its frequency integral is the derivative of a mean square when `a = ∂h`,
    /// `b = h` (times 2).
    ///
    /// # Errors
    ///
    /// [`Error::Length`] when a row does not have `n_freqs · n_inputs` values.
    pub(crate) fn from_cross_pairs(
        layout: &InputMatrix,
        n_freqs: usize,
        pairs: &[(&[crate::linalg::C64], &[crate::linalg::C64])],
    ) -> Result<Self> {
        let stride = layout.columns().max(1);
        let m = layout.n_inputs;
        let mut c = vec![0.0; pairs.len() * n_freqs * stride];
        for (r, (&(a, b), row)) in pairs
            .iter()
            .zip(c.chunks_exact_mut((n_freqs * stride).max(1)))
            .enumerate()
        {
            for (what, x) in [("a", a), ("b", b)] {
                if x.len() != n_freqs * m {
                    return Err(Error::Length {
                        what: format!("cross pair {r} row {what}"),
                        expected: n_freqs * m,
                        found: x.len(),
                    });
                }
            }
            let mut col = 0;
            for t in &layout.terms {
                for &(i, j, w) in &t.pairs {
                    let half = 0.5 * w;
                    for ((slot, a), b) in row
                        .chunks_exact_mut(stride)
                        .zip(a.chunks_exact(m.max(1)))
                        .zip(b.chunks_exact(m.max(1)))
                    {
                        let p = a[i] * b[j].conj() + b[i] * a[j].conj();
                        slot[col] += half * p.re;
                        if !t.real {
                            slot[col + 1] += half * p.im;
                        }
                    }
                }
                col += t.width();
            }
        }
        Ok(SpectralKernel {
            n_freqs,
            stride,
            n_outputs: pairs.len(),
            c,
            at: (0..pairs.len()).map(|r| (r, 1.0)).collect(),
        })
    }

    /// The coefficient storage, for reuse by [`Self::from_rows_in`].
    pub(crate) fn into_buffer(self) -> Vec<f64> {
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
    ///
    /// # Panics
    ///
    /// When `o` is not below [`SpectralKernel::n_outputs`], `psd` is shorter than the grid, or
    /// `road` was built for another layout or grid.
    pub fn psd(&self, road: &InputSpectra, o: usize, psd: &mut [f64]) {
        debug_assert_eq!(psd.len(), self.n_freqs);
        debug_assert_eq!(road.stride, self.stride);
        psd.fill(0.0);
        let (k0, k1) = road.support;
        psd[k0..k1].copy_from_slice(&self.psd_on_band(road, o));
    }

    /// Response PSD of output `o` on the road's band only ([`InputSpectra::support`]); it is
    /// zero outside.
    ///
    /// # Panics
    ///
    /// As [`SpectralKernel::psd`].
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
    ///
    /// # Panics
    ///
    /// As [`SpectralKernel::psd`].
    pub fn mean_square(&self, road: &InputSpectra, o: usize) -> f64 {
        debug_assert_eq!(road.stride, self.stride);
        let (k0, k1) = road.support;
        let r = k0 * self.stride..k1 * self.stride;
        let (row, scale) = self.row(o);
        scale * dot(&row[r.clone()], &road.q_dq[r])
    }

    /// Mean squares of every output at every speed of a sweep, `[speed][output]`, as one
    /// matrix product.
    pub(crate) fn mean_squares(&self, sweep: &SpeedSweep) -> Vec<Vec<f64>> {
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
            let (sr, si) = (&mut acc_re[..len], &mut acc_im[..len]);
            for (p, &(i, j, w)) in t.pairs.iter().enumerate() {
                let (ar, ai) = (&hr[i * B..i * B + len], &hi[i * B..i * B + len]);
                let (br, bi) = (&hr[j * B..j * B + len], &hi[j * B..j * B + len]);
                // h_i·conj(h_j) = (ar·br + ai·bi) + j(ai·br − ar·bi); the first pair assigns.
                // A real group keeps only the real part.
                let quad = || ar.iter().zip(ai).zip(br.iter().zip(bi));
                match (p == 0, t.real) {
                    (true, true) => {
                        for (s, ((&ar, &ai), (&br, &bi))) in sr.iter_mut().zip(quad()) {
                            *s = w * (ar * br + ai * bi);
                        }
                    }
                    (false, true) => {
                        for (s, ((&ar, &ai), (&br, &bi))) in sr.iter_mut().zip(quad()) {
                            *s += w * (ar * br + ai * bi);
                        }
                    }
                    (true, false) => {
                        for ((s, u), ((&ar, &ai), (&br, &bi))) in
                            sr.iter_mut().zip(si.iter_mut()).zip(quad())
                        {
                            (*s, *u) = (w * (ar * br + ai * bi), w * (ai * br - ar * bi));
                        }
                    }
                    (false, false) => {
                        for ((s, u), ((&ar, &ai), (&br, &bi))) in
                            sr.iter_mut().zip(si.iter_mut()).zip(quad())
                        {
                            *s += w * (ar * br + ai * bi);
                            *u += w * (ai * br - ar * bi);
                        }
                    }
                }
            }
            if t.pairs.is_empty() {
                sr.fill(0.0);
                si.fill(0.0);
            }
            let slots = slots.chunks_exact_mut(stride);
            if t.real {
                for (slot, &re) in slots.zip(sr.iter()) {
                    slot[col] = re;
                }
            } else {
                for (slot, (&re, &im)) in slots.zip(sr.iter().zip(si.iter())) {
                    slot[col] = re;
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
/// Adds `s·factors[k]` times `src` to `dst` at every frequency k (`stride` values each).
fn accumulate_scaled(dst: &mut [f64], src: &[f64], stride: usize, factors: &[f64], s: f64) {
    // A stride known at compile time unrolls the frequency's values into vector operations.
    match stride {
        6 => accumulate_n::<6>(dst, src, factors, s),
        8 => accumulate_n::<8>(dst, src, factors, s),
        10 => accumulate_n::<10>(dst, src, factors, s),
        _ => {
            let stride = stride.max(1);
            for ((d, x), &a) in dst
                .chunks_exact_mut(stride)
                .zip(src.chunks_exact(stride))
                .zip(factors)
            {
                let f = a * s;
                for (d, &x) in d.iter_mut().zip(x) {
                    *d += x * f;
                }
            }
        }
    }
}
}

/// [`accumulate_scaled`] for stride `N`.
#[inline(always)]
fn accumulate_n<const N: usize>(dst: &mut [f64], src: &[f64], factors: &[f64], s: f64) {
    let (dst, _) = dst.as_chunks_mut::<N>();
    let (src, _) = src.as_chunks::<N>();
    for ((d, x), &a) in dst.iter_mut().zip(src).zip(factors) {
        let f = a * s;
        for i in 0..N {
            d[i] += x[i] * f;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frf::FrequencyGrid;
    use crate::model::full_car::outputs;
    use crate::model::{Formulation, FullCar};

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
