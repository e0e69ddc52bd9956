//! Frequency grids and frequency responses (docs/conventions.md#frf, paper Eq. 13).
//!
//! ```text
//! H(ω) = (K − ω²M + jωC)⁻¹ (F_k + jω F_c),   ω = 2πf
//! ```
//!
//! a `n × m` complex matrix per frequency (7 × 4 for the full car). H does not depend on speed,
//! so it is computed once per vehicle and grid. A response quantity `y` (an [`OutputRow`]) has the
//! FRF row `(Dq + jω Dv − ω² Da) H + Du + jω Du̇`.

use crate::error::{self, Error, Result};
use crate::linalg::{DynamicStiffnessSolver, C64};
use crate::model::{LinearModel, OutputRow};
use std::f64::consts::PI;

/// The largest grid accepted (2²⁰ points): far beyond any useful resolution, and small enough
/// that a mistyped value fails with a message instead of exhausting memory.
pub const MAX_GRID_POINTS: usize = 1 << 20;

/// How grid points are spaced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Spacing {
    /// Logarithmic (geometric) spacing.
    #[default]
    Log,
    /// Linear spacing.
    Linear,
}

/// A strictly increasing set of frequencies, Hz.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyGrid {
    freqs_hz: Vec<f64>,
}

impl FrequencyGrid {
    /// `points` frequencies from `f_min` to `f_max` inclusive, log- or linearly spaced.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`grid.f_min_hz`, `grid.f_max_hz`, `grid.points`) when a limit
    /// is not finite, `f_min_hz` is negative (or zero for a log grid), `f_min_hz >= f_max_hz`, or
    /// `points` is outside `2..=`[`MAX_GRID_POINTS`].
    pub fn new(f_min_hz: f64, f_max_hz: f64, points: usize, spacing: Spacing) -> Result<Self> {
        error::non_negative("grid.f_min_hz", f_min_hz)?;
        error::positive("grid.f_max_hz", f_max_hz)?;
        if f_min_hz >= f_max_hz {
            return Err(Error::invalid(
                "grid.f_min_hz",
                format!(
                    "the lowest frequency {f_min_hz} Hz must be below the highest {f_max_hz} Hz"
                ),
            ));
        }
        if !(2..=MAX_GRID_POINTS).contains(&points) {
            return Err(Error::invalid(
                "grid.points",
                format!("needs 2 to {MAX_GRID_POINTS} points, got {points}"),
            ));
        }
        let last = (points - 1) as f64;
        let freqs_hz = match spacing {
            Spacing::Log => {
                if f_min_hz <= 0.0 {
                    return Err(Error::invalid(
                        "grid.f_min_hz",
                        "a log-spaced grid must start above 0 Hz",
                    ));
                }
                let (l0, l1) = (f_min_hz.ln(), f_max_hz.ln());
                // The end points are set exactly: an integration band given as the grid's own
                // limits must include them.
                (0..points)
                    .map(|k| match k {
                        0 => f_min_hz,
                        k if k == points - 1 => f_max_hz,
                        k => (l0 + (l1 - l0) * k as f64 / last).exp(),
                    })
                    .collect()
            }
            Spacing::Linear => (0..points)
                .map(|k| match k {
                    k if k == points - 1 => f_max_hz,
                    k => f_min_hz + (f_max_hz - f_min_hz) * k as f64 / last,
                })
                .collect(),
        };
        Ok(FrequencyGrid { freqs_hz })
    }

    /// A grid from explicit values.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] when there are no values, or a value is not finite, is
    /// negative, or does not exceed the one before it.
    pub fn from_values(freqs_hz: Vec<f64>) -> Result<Self> {
        if freqs_hz.is_empty() {
            return Err(Error::invalid("grid", "has no frequencies"));
        }
        for (i, &f) in freqs_hz.iter().enumerate() {
            error::non_negative(&format!("grid[{i}]"), f)?;
            if i > 0 && f <= freqs_hz[i - 1] {
                return Err(Error::invalid(
                    format!("grid[{i}]"),
                    "frequencies must be strictly increasing",
                ));
            }
        }
        Ok(FrequencyGrid { freqs_hz })
    }

    /// The frequencies, Hz.
    pub fn freqs_hz(&self) -> &[f64] {
        &self.freqs_hz
    }

    /// Number of frequencies.
    pub fn len(&self) -> usize {
        self.freqs_hz.len()
    }

    /// Whether the grid is empty (never true for a constructed grid).
    pub fn is_empty(&self) -> bool {
        self.freqs_hz.is_empty()
    }
}

/// The description of a [`FrequencyGrid`] (a study file's `grid`); the default is the
/// paper's study grid.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a `[grid]` table (`f_min_hz`, `f_max_hz`, `points`, `spacing`)",
    deny_unknown_fields
)]
pub struct GridSpec {
    /// Lowest frequency, Hz.
    pub f_min_hz: f64,
    /// Highest frequency, Hz.
    pub f_max_hz: f64,
    /// Number of points.
    pub points: usize,
    /// Log or linear spacing.
    #[serde(default)]
    pub spacing: Spacing,
}

impl Default for GridSpec {
    /// docs/conventions.md#rms: 2048 points, log-spaced, 0.01–200 Hz.
    fn default() -> Self {
        GridSpec {
            f_min_hz: 0.01,
            f_max_hz: 200.0,
            points: 2048,
            spacing: Spacing::Log,
        }
    }
}

impl GridSpec {
    /// The grid.
    pub fn build(&self) -> Result<FrequencyGrid> {
        FrequencyGrid::new(self.f_min_hz, self.f_max_hz, self.points, self.spacing)
    }
}

/// The receptance FRF `H(f)` of every DoF to every road input, on one grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Frf {
    freqs_hz: Vec<f64>,
    n_dofs: usize,
    n_inputs: usize,
    /// `Re H[i][j](f_k)` at `(i·n_inputs + j)·n_freqs + k`, then `Im H[i][j](f_k)` at the same
    /// place in the second half: each entry's values over the grid are contiguous, so that
    /// combining entries runs along the frequencies. One allocation, reused as a whole
    /// ([`Frf::into_buffer`]).
    h: Vec<f64>,
}

impl Frf {
    /// Computes `H(f) = (K − ω²M + jωC)⁻¹ (F_k + jω F_c)` on the grid, one complex LU per
    /// frequency with reused scratch.
    ///
    /// # Errors
    ///
    /// [`Error::Singular`] when the dynamic stiffness is singular at a grid frequency (an
    /// undamped resonance exactly on it, or a zero stiffness).
    ///
    /// # Panics
    ///
    /// When the model's matrices do not have the sizes `n × n` and `n × m` of its DoFs and
    /// inputs; a model that passes [`LinearModel::check`] has the right sizes.
    pub fn compute(model: &LinearModel, grid: &FrequencyGrid) -> Result<Self> {
        Self::compute_in(model, grid, Vec::new())
    }

    /// [`Frf::compute`] into the allocation of `buffer` (its contents are discarded): a sweep
    /// over many vehicles reuses it ([`Frf::into_buffer`]) instead of faulting in fresh pages
    /// for every vehicle.
    ///
    /// # Errors
    ///
    /// As [`Frf::compute`].
    ///
    /// # Panics
    ///
    /// As [`Frf::compute`].
    pub fn compute_in(model: &LinearModel, grid: &FrequencyGrid, buffer: Vec<f64>) -> Result<Self> {
        let (n, m) = (model.n_dofs(), model.n_inputs());
        let nf = grid.len();
        let mut solver = DynamicStiffnessSolver::new(
            &model.mass,
            &model.damping,
            &model.stiffness,
            &model.input_stiffness,
            &model.input_damping,
        );
        // Solved a block of frequencies at a time, then written entry by entry: each entry's
        // values land contiguously instead of one scattered store per entry and frequency.
        const BLOCK: usize = 64;
        let e = n * m;
        let mut block = vec![C64::new(0.0, 0.0); BLOCK * e];
        let mut h = buffer;
        h.clear();
        h.resize(2 * nf * e, 0.0);
        let (re, im) = h.split_at_mut(nf * e);
        for (b, freqs) in grid.freqs_hz().chunks(BLOCK).enumerate() {
            let k0 = b * BLOCK;
            for (f, x) in freqs.iter().zip(block.chunks_exact_mut(e)) {
                solver.solve(2.0 * PI * f, x)?;
            }
            let len = freqs.len();
            for i in 0..e {
                let r = &mut re[i * nf + k0..i * nf + k0 + len];
                let im = &mut im[i * nf + k0..i * nf + k0 + len];
                for t in 0..len {
                    let x = block[t * e + i];
                    r[t] = x.re;
                    im[t] = x.im;
                }
            }
        }
        Ok(Frf {
            freqs_hz: grid.freqs_hz().to_vec(),
            n_dofs: n,
            n_inputs: m,
            h,
        })
    }

    /// The storage of `H`, for reuse by [`Frf::compute_in`].
    pub fn into_buffer(self) -> Vec<f64> {
        self.h
    }

    /// An FRF from values in this type's own layout (`Re H[i][j](f_k)` at
    /// `(i·n_inputs + j)·n_freqs + k`, then every `Im H` at the same place in the second half):
    /// the map engine's rank-one updates of a base FRF.
    ///
    /// # Panics
    ///
    /// When `h` does not hold `2·n_dofs·n_inputs·freqs_hz.len()` values.
    pub(crate) fn from_parts(
        freqs_hz: Vec<f64>,
        n_dofs: usize,
        n_inputs: usize,
        h: Vec<f64>,
    ) -> Self {
        assert_eq!(h.len(), 2 * n_dofs * n_inputs * freqs_hz.len());
        Frf {
            freqs_hz,
            n_dofs,
            n_inputs,
            h,
        }
    }

    /// `Re H` and `Im H`, each `[entry][k]`.
    pub(crate) fn parts(&self) -> (&[f64], &[f64]) {
        self.h.split_at(self.h.len() / 2)
    }

    /// The grid frequencies, Hz.
    pub fn freqs_hz(&self) -> &[f64] {
        &self.freqs_hz
    }

    /// Number of DoFs (rows of H).
    pub fn n_dofs(&self) -> usize {
        self.n_dofs
    }

    /// Number of inputs (columns of H).
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// `H` at grid index `k`, row-major `n_dofs × n_inputs`.
    ///
    /// # Panics
    ///
    /// When `k` is not below the number of grid frequencies.
    pub fn at(&self, k: usize) -> Vec<C64> {
        let nf = self.freqs_hz.len();
        let (re, im) = self.parts();
        (0..self.n_dofs * self.n_inputs)
            .map(|e| C64::new(re[e * nf + k], im[e * nf + k]))
            .collect()
    }

    /// The FRF of one response quantity: at each frequency, a row of `n_inputs` values
    /// `(Dq + jω Dv − ω² Da) H + Du + jω Du̇`.
    ///
    /// # Errors
    ///
    /// [`Error::Length`] when a coefficient vector of `row` does not have one value per DoF
    /// (`dq`, `dv`, `da`) or per input (`du`, `du_dot`) of this FRF.
    pub fn output(&self, row: &OutputRow) -> Result<OutputFrf> {
        let comb = self.combination(row)?;
        let m = self.n_inputs;
        let nf = self.freqs_hz.len();
        let mut values = vec![C64::new(0.0, 0.0); nf * m];
        let (mut re, mut im) = (vec![0.0; nf * m], vec![0.0; nf * m]);
        self.output_block(&comb, 0, nf, nf, &mut re, &mut im);
        for (j, (re, im)) in re.chunks_exact(nf).zip(im.chunks_exact(nf)).enumerate() {
            for (y, (&re, &im)) in values.chunks_exact_mut(m).zip(re.iter().zip(im)) {
                y[j] = C64::new(re, im);
            }
        }
        Ok(OutputFrf {
            name: row.name.clone(),
            unit: row.unit,
            n_inputs: m,
            values,
        })
    }

    /// A response quantity prepared for [`Frf::output_block`]: its lengths checked against this
    /// FRF, and the DoFs it touches listed.
    pub(crate) fn combination(&self, row: &OutputRow) -> Result<OutputCombination> {
        let (n, m) = (self.n_dofs, self.n_inputs);
        for (what, len, want) in [
            ("dq", row.dq.len(), n),
            ("dv", row.dv.len(), n),
            ("da", row.da.len(), n),
            ("du", row.du.len(), m),
            ("du_dot", row.du_dot.len(), m),
        ] {
            if len != want {
                return Err(Error::Length {
                    what: format!("output `{}` {what}", row.name),
                    expected: want,
                    found: len,
                });
            }
        }
        // Most rows touch one or a few DoFs: visit only those.
        let used = (0..n)
            .filter(|&i| row.dq[i] != 0.0 || row.dv[i] != 0.0 || row.da[i] != 0.0)
            .map(|i| (i, row.dq[i], row.dv[i], row.da[i]))
            .collect();
        let direct = row
            .du
            .iter()
            .zip(&row.du_dot)
            .any(|(a, b)| *a != 0.0 || *b != 0.0);
        Ok(OutputCombination {
            used,
            direct: direct.then(|| (row.du.clone(), row.du_dot.clone())),
        })
    }

    /// A prepared quantity's FRF row at the `len` grid indices from `k0`, as real and
    /// imaginary parts laid out `[input][t]` with a leading dimension `ld ≥ len`: input `j` at
    /// frequency `k0 + t` is `re[j·ld + t] + j·im[j·ld + t]`. A block at a time lets a caller
    /// combine the entries frequency by frequency without storing the row at every frequency.
    #[inline(always)]
    pub(crate) fn output_block(
        &self,
        comb: &OutputCombination,
        k0: usize,
        len: usize,
        ld: usize,
        re: &mut [f64],
        im: &mut [f64],
    ) {
        const CHUNK: usize = 64;
        let (m, nf) = (self.n_inputs, self.freqs_hz.len());
        let (mut dr, mut di) = ([0.0; CHUNK], [0.0; CHUNK]);
        let mut c0 = 0;
        while c0 < len {
            let l = CHUNK.min(len - c0);
            let k = k0 + c0;
            let freqs = &self.freqs_hz[k..k + l];
            let mut assign = true;
            if let Some((du, du_dot)) = &comb.direct {
                for j in 0..m {
                    re[j * ld + c0..j * ld + c0 + l].fill(du[j]);
                    for (y, &f) in im[j * ld + c0..j * ld + c0 + l].iter_mut().zip(freqs) {
                        *y = 2.0 * PI * f * du_dot[j];
                    }
                }
                assign = false;
            }
            for &(i, dq, dv, da) in &comb.used {
                // The DoF's factor dq − ω²da + jω dv at each frequency of the chunk.
                for ((r, im), &f) in dr.iter_mut().zip(di.iter_mut()).zip(freqs) {
                    let w = 2.0 * PI * f;
                    (*r, *im) = (dq - w * w * da, w * dv);
                }
                for j in 0..m {
                    let e = (i * m + j) * nf + k;
                    let (hr, hi) = self.parts();
                    let (xr, xi) = (&hr[e..e + l], &hi[e..e + l]);
                    let yr = &mut re[j * ld + c0..j * ld + c0 + l];
                    let yi = &mut im[j * ld + c0..j * ld + c0 + l];
                    let terms = yr
                        .iter_mut()
                        .zip(yi.iter_mut())
                        .zip(dr.iter().zip(&di))
                        .zip(xr.iter().zip(xi));
                    if assign {
                        for (((yr, yi), (&dr, &di)), (&xr, &xi)) in terms {
                            *yr = dr * xr - di * xi;
                            *yi = dr * xi + di * xr;
                        }
                    } else {
                        for (((yr, yi), (&dr, &di)), (&xr, &xi)) in terms {
                            *yr += dr * xr - di * xi;
                            *yi += dr * xi + di * xr;
                        }
                    }
                }
                assign = false;
            }
            if assign {
                for j in 0..m {
                    re[j * ld + c0..j * ld + c0 + l].fill(0.0);
                    im[j * ld + c0..j * ld + c0 + l].fill(0.0);
                }
            }
            c0 += l;
        }
    }
}

/// An [`OutputRow`] prepared for one [`Frf`] ([`Frf::combination`]).
#[derive(Debug, Clone)]
pub(crate) struct OutputCombination {
    /// `(DoF, dq, dv, da)` of each DoF the row touches.
    used: Vec<(usize, f64, f64, f64)>,
    /// `(du, du_dot)` when the row has a direct road term.
    direct: Option<(Vec<f64>, Vec<f64>)>,
}

/// The FRF of one response quantity to every road input.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputFrf {
    /// The quantity's name.
    pub name: String,
    /// Its SI unit (the FRF's unit is this per metre of road).
    pub unit: crate::model::Unit,
    n_inputs: usize,
    values: Vec<C64>,
}

impl OutputFrf {
    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// The row `h_j(f_k)`, j over inputs, at grid index `k`.
    ///
    /// # Panics
    ///
    /// When `k` is not below the number of frequencies.
    pub fn at(&self, k: usize) -> &[C64] {
        &self.values[k * self.n_inputs..(k + 1) * self.n_inputs]
    }

    /// Number of frequencies.
    pub fn len(&self) -> usize {
        self.values.len() / self.n_inputs.max(1)
    }

    /// Every value, frequency-major: `h_j(f_k)` at `k·n_inputs + j`.
    pub fn values(&self) -> &[C64] {
        &self.values
    }

    /// Whether there are no frequencies.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// This FRF multiplied at each grid frequency by a complex factor (a frequency weighting
    /// `W(f_k)`, say), under a new name and unit: `h'_j(f_k) = factors[k]·h_j(f_k)`. The
    /// response PSD of the result is `|W(f)|²·G_y(f)`.
    ///
    /// # Errors
    ///
    /// [`Error::Length`] when `factors` does not have one value per frequency.
    pub fn scaled(
        &self,
        name: &str,
        unit: crate::model::Unit,
        factors: &[C64],
    ) -> Result<OutputFrf> {
        if factors.len() != self.len() {
            return Err(Error::Length {
                what: format!("weighting factors of `{}`", self.name),
                expected: self.len(),
                found: factors.len(),
            });
        }
        let m = self.n_inputs.max(1);
        let values = self
            .values
            .chunks_exact(m)
            .zip(factors)
            .flat_map(|(row, &w)| row.iter().map(move |&h| h * w))
            .collect();
        Ok(OutputFrf {
            name: name.to_string(),
            unit,
            n_inputs: self.n_inputs,
            values,
        })
    }
}
