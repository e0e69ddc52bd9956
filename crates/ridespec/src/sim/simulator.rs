//! The stepping simulator: the discretised model and the output rows folded into one matrix
//! product per step.
//!
//! # Outputs
//!
//! An [`OutputRow`] is `y = Dq q + Dv q̇ + Da q̈ + Du u + Du̇ u̇` with `q̇ = v + G u` and `q̈` from the
//! equation of motion, `q̈ = −M⁻¹K p − M⁻¹C v + M⁻¹(F_k − C G) u + G u̇`. At sample `k` the input
//! rate is the slope of the hold that ended there, `u̇_k = (u_k − u_{k−1})/h` (zero at the first
//! sample). Collecting terms, each row becomes one dot product
//!
//! ```text
//! y_k = [Cx | −E_d/h | E_u + E_d/h] · [x_k; u_{k−1}; u_k]
//! Cx  = [Dq + Da A21, Dv + Da A22],  E_u = Du + Dv G + Da B2,  E_d = Du̇ + Da G
//! ```
//!
//! (`A21`, `A22`, `B2` the lower blocks of `A` and `B`).
//!
//! # One product per step
//!
//! With `O = [O_x | O_u]` the output matrix above (rows acting on `[x_{k+1}; u_k; u_{k+1}]`)
//! and `x_{k+1} = T z'`, `z' = [x_k; u_k; u_{k+1}]`, the outputs at `k+1` are
//! `(O_x T + [0 | O_u]) z'`. [`Simulator::step`] therefore does a single product of the stacked
//! matrix `S = [T; O_x T + [0 | O_u]]` with `z'`, which gives the new state and every output at
//! once. `S` is stored in blocks of 8 rows, each block column by column, so that a block's 8
//! accumulators stay in two SIMD registers across the columns (and the padding is at most 7
//! rows); on x86-64 CPUs with AVX2 and FMA (detected at run time) the same loop runs compiled
//! for them. For the 7-DoF car with all 39 catalogue quantities that is 22 columns × 56 rows per
//! step.
//!
//! # Driving it
//!
//! [`Simulator::step`] takes one input sample, [`Simulator::step_many`] a slice of samples
//! (row-major, for array front ends), [`Simulator::run`] any iterator of samples and yields the
//! outputs; [`simulate`] collects whole series. [`super::Drive`] drives the model over a road
//! profile at a constant or changing speed.

use super::StateSpace;
use crate::cpu::{multiversion, Avx2Fma};
use crate::error::{self, Error, Result};
use crate::linalg::Matrix;
use crate::model::{LinearModel, OutputRow};

/// The output values `Dq·δ_st` that the static equilibrium adds to each row (`u = 0`).
///
/// The simulator reports deviations from static equilibrium; add these for values measured from
/// the unloaded-spring configuration.
///
/// # Errors
/// When the static equilibrium does not exist (singular `K`) or a row has the wrong length
/// or a non-finite coefficient.
pub fn static_outputs(model: &LinearModel, outputs: &[OutputRow]) -> Result<Vec<f64>> {
    let delta = crate::statics::static_equilibrium(model)?;
    outputs
        .iter()
        .map(|row| {
            check_row(row, model.n_dofs(), model.n_inputs())?;
            Ok(row.dq.iter().zip(&delta).map(|(a, b)| a * b).sum())
        })
        .collect()
}

/// Steps the discretised model and evaluates output rows; the hot loop allocates nothing.
///
/// Internally it keeps one contiguous work vector `z = [x_k; u_{k−1}; u_k]`. A step shifts the
/// new input in and does one product of the stacked matrix `[T; O_x T + [0 | O_u]]` with
/// `[x_k; u_k; u_{k+1}]`, which yields `x_{k+1}` and every output at `k+1` (see the module docs).
#[derive(Debug, Clone)]
pub struct Simulator {
    h: f64,
    n: usize,
    m: usize,
    r: usize,
    /// The stacked step matrix `S = [T; O_x·T + [0 | O_u]]`, `stride` rows (zero-padded) and one
    /// column per entry of `z' = [x_k; u_k; u_{k+1}]`, stored in blocks of [`BLOCK`] rows, each
    /// block column by column (so a block's accumulators stay in registers over the columns).
    /// Its first `2n` rows are the transition `T = [Φ | Γ0 | Γ1]`, so they give `x_{k+1}`; rows
    /// from `y_row` on give the outputs at `k+1` directly (the output matrix `O = [O_x | O_u]` acts on
    /// `[x_{k+1}; u_k; u_{k+1}]`, and `x_{k+1} = T z'`). Both blocks start on a multiple of 4
    /// and are zero-padded, so a step is one sequence of axpys over contiguous, 4-aligned
    /// columns: no reductions, whole SIMD registers, no sparse bookkeeping.
    stacked: Vec<f64>,
    /// First row of the output block in `stacked`: `2n` rounded up to a multiple of 4.
    y_row: usize,
    /// Present when the CPU has AVX2 and FMA (checked once; the step then runs a copy of the
    /// same code compiled for them).
    simd: Option<Avx2Fma>,
    /// Output matrix `r × (2n + 2m)` acting on `z = [x_k; u_{k−1}; u_k]`, stored sparse by
    /// rows (compressed sparse rows): most catalogue quantities read one to four entries of `z`
    /// (a displacement, a body point, a suspension travel), so the sparse product does a fifth
    /// of the dense work. Row `i` is `out_val[out_start[i]..out_start[i+1]]` at the columns
    /// `out_col[..]`.
    out_val: Vec<f64>,
    out_col: Vec<u32>,
    out_start: Vec<u32>,
    /// `[x_k; u_{k−1}; u_k]`.
    z: Vec<f64>,
    /// Scratch for `S z'` (`x_{k+1}` then the outputs).
    acc: Vec<f64>,
    /// `G = M⁻¹F_c`, row-major `n × m`, to convert between `q̇` and the state.
    g: Vec<f64>,
    /// `K`, kept for the quasi-static initial state.
    stiffness: Matrix,
    /// `F_k`, row-major `n × m`.
    input_stiffness: Vec<f64>,
    steps: u64,
}

impl Simulator {
    /// Discretises `model` with step `h` (s) and prepares the output rows.
    ///
    /// The initial state is static equilibrium on a flat road (`x = 0`, `u = 0`); use
    /// [`Simulator::set_initial_quasi_static`] or [`Simulator::set_initial_state`] to change it.
    ///
    /// # Errors
    /// When `h` is not positive, the model is malformed or `M` singular, the discretisation
    /// fails ([`StateSpace::discretise`]), or an output row has the wrong length or a
    /// non-finite coefficient.
    pub fn new(model: &LinearModel, h: f64, outputs: &[OutputRow]) -> Result<Simulator> {
        let h = error::positive("time_step_s", h)?;
        let ss = StateSpace::new(model)?;
        let d = ss.discretise(h)?;
        let n = ss.n_dofs();
        let m = ss.n_inputs();
        let n2 = 2 * n;
        let w = n2 + 2 * m;
        for row in outputs {
            check_row(row, n, m)?;
        }

        let r = outputs.len();
        let mut out = vec![0.0; r * w];
        for (k, row) in outputs.iter().enumerate() {
            let o = &mut out[k * w..(k + 1) * w];
            // Cx = [Dq + Da·A21, Dv + Da·A22]; E_u = Du + Dv·G + Da·B2; E_d = Du̇ + Da·G.
            for (j, oj) in o[..n2].iter_mut().enumerate() {
                let base = if j < n { row.dq[j] } else { row.dv[j - n] };
                let acc: f64 = (0..n).map(|i| row.da[i] * ss.a[(n + i, j)]).sum();
                *oj = base + acc;
            }
            for j in 0..m {
                let e_u = row.du[j]
                    + (0..n)
                        .map(|i| row.dv[i] * ss.g[(i, j)] + row.da[i] * ss.b[(n + i, j)])
                        .sum::<f64>();
                let e_d = row.du_dot[j] + (0..n).map(|i| row.da[i] * ss.g[(i, j)]).sum::<f64>();
                o[n2 + j] = -e_d / h;
                o[n2 + m + j] = e_u + e_d / h;
            }
        }

        let (mut out_val, mut out_col, mut out_start) = (Vec::new(), Vec::new(), vec![0u32]);
        for row in out.chunks_exact(w) {
            for (j, &v) in row.iter().enumerate() {
                if v != 0.0 {
                    out_val.push(v);
                    out_col.push(j as u32);
                }
            }
            out_start.push(out_val.len() as u32);
        }

        // The stacked step matrix (see the field's docs).
        let y_row = n2.div_ceil(4) * 4;
        let stride = (y_row + r).div_ceil(BLOCK) * BLOCK;
        let mut dense = vec![0.0; w * stride];
        let t = |i: usize, j: usize| -> f64 {
            if j < n2 {
                d.phi[(i, j)]
            } else if j < n2 + m {
                d.gamma0[(i, j - n2)]
            } else {
                d.gamma1[(i, j - n2 - m)]
            }
        };
        for j in 0..w {
            let col = &mut dense[j * stride..(j + 1) * stride];
            for i in 0..n2 {
                col[i] = t(i, j);
            }
            for k in 0..r {
                let o = &out[k * w..(k + 1) * w];
                let mut v: f64 = (0..n2).map(|l| o[l] * t(l, j)).sum();
                if j >= n2 {
                    v += o[j];
                }
                col[y_row + k] = v;
            }
        }
        // Blocked layout: block b of BLOCK rows, column j at ((b·w) + j)·BLOCK.
        let mut stacked = vec![0.0; w * stride];
        for b in 0..stride / BLOCK {
            for j in 0..w {
                let dst = (b * w + j) * BLOCK;
                let src = j * stride + b * BLOCK;
                stacked[dst..dst + BLOCK].copy_from_slice(&dense[src..src + BLOCK]);
            }
        }

        Ok(Simulator {
            h,
            n,
            m,
            r,
            stacked,
            y_row,
            simd: Avx2Fma::detect(),
            out_val,
            out_col,
            out_start,
            z: vec![0.0; w],
            acc: vec![0.0; stride],
            g: ss.g.as_slice().to_vec(),
            stiffness: model.stiffness.clone(),
            input_stiffness: model.input_stiffness.as_slice().to_vec(),
            steps: 0,
        })
    }

    /// Step h, s.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// Number of DoFs n.
    pub fn n_dofs(&self) -> usize {
        self.n
    }

    /// Number of inputs m.
    pub fn n_inputs(&self) -> usize {
        self.m
    }

    /// Number of output rows.
    pub fn n_outputs(&self) -> usize {
        self.r
    }

    /// Steps taken since the initial state was set.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Time since the initial state, `steps · h`, s.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.h
    }

    /// The state `x = [q − δ_st; q̇ − G u]` (length 2n).
    pub fn state(&self) -> &[f64] {
        &self.z[..2 * self.n]
    }

    /// The current input `u_k`.
    pub fn input(&self) -> &[f64] {
        let n2 = 2 * self.n;
        &self.z[n2 + self.m..]
    }

    /// Sets the state to the quasi-static response to `u0`: `q − δ_st = K⁻¹ F_k u0`, `q̇ = 0`,
    /// with the input at rest at `u0` (so the first step's input rate is `(u_1 − u0)/h`).
    ///
    /// A road that starts at `u0` and stays there leaves the vehicle exactly at rest; starting a
    /// random road this way avoids the transient of dropping the car onto it.
    ///
    /// # Errors
    /// [`Error::Length`] when `u0` is not one value per input; [`Error::Singular`] when `K` is
    /// singular.
    pub fn set_initial_quasi_static(&mut self, u0: &[f64]) -> Result<()> {
        check_len("initial input u0", self.m, u0.len())?;
        let (n, m) = (self.n, self.m);
        let rhs: Vec<f64> = (0..n)
            .map(|i| {
                (0..m)
                    .map(|j| self.input_stiffness[i * m + j] * u0[j])
                    .sum()
            })
            .collect();
        let p = self.stiffness.solve(
            &rhs,
            "the stiffness matrix K",
            "every DoF must be held by springs and tyres for a quasi-static state to exist",
        )?;
        let zeros = vec![0.0; n];
        self.set_initial_state(&p, &zeros, u0)
    }

    /// Sets the state from displacements `q − δ_st` (about static equilibrium), velocities `q̇`
    /// and the input `u0` at the initial time (held at rest: the first input rate is `(u_1 − u0)/h`).
    ///
    /// # Errors
    /// [`Error::Length`] for a slice of the wrong length; [`Error::InvalidParameter`] for a
    /// non-finite value.
    pub fn set_initial_state(&mut self, q: &[f64], q_dot: &[f64], u0: &[f64]) -> Result<()> {
        check_len("initial displacements q", self.n, q.len())?;
        check_len("initial velocities q_dot", self.n, q_dot.len())?;
        check_len("initial input u0", self.m, u0.len())?;
        let (n, m) = (self.n, self.m);
        if q.iter().chain(q_dot).chain(u0).any(|v| !v.is_finite()) {
            return Err(Error::invalid(
                "initial state",
                "displacements, velocities and inputs must be finite",
            ));
        }
        self.z[..n].copy_from_slice(q);
        for (i, (v, &qd)) in self.z[n..2 * n].iter_mut().zip(q_dot).enumerate() {
            // v = q̇ − G u.
            let gu: f64 = (0..m).map(|j| self.g[i * m + j] * u0[j]).sum();
            *v = qd - gu;
        }
        let n2 = 2 * n;
        self.z[n2..n2 + m].copy_from_slice(u0);
        self.z[n2 + m..].copy_from_slice(u0);
        self.steps = 0;
        Ok(())
    }

    /// Writes every output row's value at the current time into `y_out`.
    ///
    /// # Errors
    /// [`Error::Length`] when `y_out` is not one value per output row.
    pub fn outputs(&self, y_out: &mut [f64]) -> Result<()> {
        check_len("output buffer", self.r, y_out.len())?;
        self.eval_outputs(y_out);
        Ok(())
    }

    /// `y = O z` with the sparse output rows (`y_out.len() == r`, checked by the callers).
    #[inline]
    fn eval_outputs(&self, y_out: &mut [f64]) {
        sparse_rows(
            &self.out_val,
            &self.out_col,
            &self.out_start,
            &self.z,
            y_out,
        );
    }

    /// Advances one step to the input `u_next` (linear from the current input over the step)
    /// and writes every output row's value at the new time into `y_out`.
    ///
    /// Allocation-free. Inputs are not checked for NaN (that would cost more than the step);
    /// a NaN input propagates into the state.
    ///
    /// # Errors
    /// [`Error::Length`] when `u_next` or `y_out` has the wrong length.
    pub fn step(&mut self, u_next: &[f64], y_out: &mut [f64]) -> Result<()> {
        check_len("input sample", self.m, u_next.len())?;
        check_len("output buffer", self.r, y_out.len())?;
        let n2 = 2 * self.n;
        let m = self.m;
        // z = [x_k; u_{k−1}; u_k] → [x_k; u_k; u_{k+1}].
        self.z.copy_within(n2 + m.., n2);
        self.z[n2 + m..].copy_from_slice(u_next);
        let kernel = StepKernel {
            stacked: &self.stacked,
            n2,
            y_row: self.y_row,
        };
        step_kernel(self.simd, &kernel, &mut self.z, &mut self.acc, y_out);
        self.steps += 1;
        Ok(())
    }

    /// Advances through many samples at once: `inputs` holds `k` samples of `m` values
    /// (row-major, sample after sample) and `outputs` receives `k` rows of `r` values, the
    /// outputs after each step. The slice form suits array front ends (NumPy and the like).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `inputs` is not whole samples; [`Error::Length`] when
    /// `outputs` is not `k × r`.
    pub fn step_many(&mut self, inputs: &[f64], outputs: &mut [f64]) -> Result<()> {
        let (m, r) = (self.m, self.r);
        if m == 0 || inputs.len() / m * m != inputs.len() {
            return Err(Error::invalid(
                "inputs",
                format!("the input slice must hold whole samples of {m} values"),
            ));
        }
        let k = inputs.len() / m;
        check_len("output slice (samples × outputs)", k * r, outputs.len())?;
        if r == 0 {
            let mut none = [0.0; 0];
            for u in inputs.chunks_exact(m) {
                self.step(u, &mut none)?;
            }
            return Ok(());
        }
        for (u, y) in inputs.chunks_exact(m).zip(outputs.chunks_exact_mut(r)) {
            self.step(u, y)?;
        }
        Ok(())
    }

    /// Drives the simulator through `inputs` (one sample of `m` values per item), yielding the
    /// outputs after each step. Each item allocates its output vector; for the allocation-free
    /// path use [`Simulator::step`] or [`Simulator::step_many`].
    pub fn run<I, S>(&mut self, inputs: I) -> Outputs<'_, I::IntoIter>
    where
        I: IntoIterator<Item = S>,
        S: AsRef<[f64]>,
    {
        Outputs {
            sim: self,
            inputs: inputs.into_iter(),
        }
    }
}

/// The iterator of [`Simulator::run`]: the outputs after each input sample.
#[derive(Debug)]
pub struct Outputs<'a, I> {
    sim: &'a mut Simulator,
    inputs: I,
}

impl<I, S> Iterator for Outputs<'_, I>
where
    I: Iterator<Item = S>,
    S: AsRef<[f64]>,
{
    type Item = Result<Vec<f64>>;
    fn next(&mut self) -> Option<Self::Item> {
        let u = self.inputs.next()?;
        let mut y = vec![0.0; self.sim.r];
        Some(self.sim.step(u.as_ref(), &mut y).map(|()| y))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        self.inputs.size_hint()
    }
}

/// Rows per block of the stacked step matrix: two AVX registers of accumulators.
const BLOCK: usize = 8;

/// The data of one step, borrowed from the [`Simulator`].
struct StepKernel<'a> {
    stacked: &'a [f64],
    n2: usize,
    y_row: usize,
}

impl StepKernel<'_> {
    /// `acc = S z'` as axpys over the padded columns of `S`, then `z[..2n] = x_{k+1}` and the
    /// outputs out of `acc`. `z` already holds `z' = [x_k; u_k; u_{k+1}]`.
    #[inline(always)]
    fn run(&self, z: &mut [f64], acc: &mut [f64], y_out: &mut [f64]) {
        let w = z.len();
        for (block, out) in self
            .stacked
            .chunks_exact(w * BLOCK)
            .zip(acc.chunks_exact_mut(BLOCK))
        {
            // BLOCK accumulators in registers; one column per z entry.
            let mut a = [0.0; BLOCK];
            for (col, &zj) in block.chunks_exact(BLOCK).zip(z.iter()) {
                for i in 0..BLOCK {
                    a[i] += col[i] * zj;
                }
            }
            out.copy_from_slice(&a);
        }
        z[..self.n2].copy_from_slice(&acc[..self.n2]);
        let r = y_out.len();
        y_out.copy_from_slice(&acc[self.y_row..self.y_row + r]);
    }
}

multiversion! {
    /// [`StepKernel::run`], compiled for baseline x86-64 and for AVX2/FMA; the second copy runs
    /// when `simd` holds the proof that the CPU has them.
    fn step_kernel[simd](
        kernel: &StepKernel<'_>,
        z: &mut [f64],
        acc: &mut [f64],
        y_out: &mut [f64],
    ) {
        kernel.run(z, acc, y_out);
    }
}

/// `y = O z` for compressed sparse rows `(val, col, start)`.
#[inline(always)]
fn sparse_rows(val: &[f64], col: &[u32], start: &[u32], z: &[f64], y_out: &mut [f64]) {
    for (y, se) in y_out.iter_mut().zip(start.windows(2)) {
        let (a, b) = (se[0] as usize, se[1] as usize);
        let mut acc = 0.0;
        for (v, &c) in val[a..b].iter().zip(&col[a..b]) {
            // Every column index is below z.len() by construction; `get` keeps this safe and
            // its branch is always predicted.
            acc += v * z.get(c as usize).copied().unwrap_or(0.0);
        }
        *y = acc;
    }
}

/// Simulates `model` with step `h` through the input samples `inputs` (`u_k` at `t_k = k·h`,
/// linear in between), starting quasi-statically at the first sample.
///
/// Returns one time series per output row: `result[i][k]` is output `i` at `t_k`, about static
/// equilibrium. No samples give empty series.
///
/// # Errors
/// As [`Simulator::new`], [`Simulator::set_initial_quasi_static`] and [`Simulator::step`].
pub fn simulate<I, S>(
    model: &LinearModel,
    h: f64,
    inputs: I,
    outputs: &[OutputRow],
) -> Result<Vec<Vec<f64>>>
where
    I: IntoIterator<Item = S>,
    S: AsRef<[f64]>,
{
    let mut sim = Simulator::new(model, h, outputs)?;
    let mut inputs = inputs.into_iter();
    let r = outputs.len();
    let (lower, _) = inputs.size_hint();
    let mut series: Vec<Vec<f64>> = (0..r).map(|_| Vec::with_capacity(lower)).collect();
    let Some(first) = inputs.next() else {
        return Ok(series);
    };
    sim.set_initial_quasi_static(first.as_ref())?;
    let mut y = vec![0.0; r];
    sim.outputs(&mut y)?;
    for (s, &v) in series.iter_mut().zip(&y) {
        s.push(v);
    }
    for u in inputs {
        sim.step(u.as_ref(), &mut y)?;
        for (s, &v) in series.iter_mut().zip(&y) {
            s.push(v);
        }
    }
    Ok(series)
}

fn check_len(what: &str, expected: usize, found: usize) -> Result<()> {
    if expected == found {
        Ok(())
    } else {
        Err(Error::Length {
            what: what.into(),
            expected,
            found,
        })
    }
}

fn check_row(row: &OutputRow, n: usize, m: usize) -> Result<()> {
    let what = |part: &str| format!("output row `{}` {part}", row.name);
    check_len(&what("dq"), n, row.dq.len())?;
    check_len(&what("dv"), n, row.dv.len())?;
    check_len(&what("da"), n, row.da.len())?;
    check_len(&what("du"), m, row.du.len())?;
    check_len(&what("du_dot"), m, row.du_dot.len())?;
    let all = row.dq.iter().chain(&row.dv).chain(&row.da);
    if all
        .chain(&row.du)
        .chain(&row.du_dot)
        .any(|v| !v.is_finite())
    {
        return Err(Error::invalid(
            format!("output `{}`", row.name),
            "has a non-finite coefficient",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Formulation, FullCar, QuarterCar, Unit};
    use crate::sim::default_step;
    use crate::C64;
    use std::f64::consts::PI;

    use crate::testing::Rng;

    fn max_abs(v: &[f64]) -> f64 {
        v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
    }

    fn max_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
    }

    fn eccentric_car(tyre_damping: f64) -> LinearModel {
        let mut car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
        car.tyre_damping_n_s_per_m = [tyre_damping; 4];
        car.linear_model(Formulation::Consistent).unwrap()
    }

    /// Rows reading q_i (dq = e_i) and q̇_i (dv = e_i).
    fn q_and_qdot_rows(n: usize, m: usize) -> Vec<OutputRow> {
        let mut rows = Vec::new();
        for i in 0..n {
            let mut e = vec![0.0; n];
            e[i] = 1.0;
            rows.push(OutputRow::displacement(
                format!("q{i}"),
                Unit::One,
                e.clone(),
                m,
            ));
            let mut r = OutputRow::displacement(format!("qd{i}"), Unit::One, vec![0.0; n], m);
            r.dv = e;
            rows.push(r);
        }
        rows
    }

    /// Classical RK4 on the second-order equations in their own coordinates (q, q̇):
    /// `q̈ = M⁻¹(F_k u + F_c u̇ − C q̇ − K q)`, `u(t) = u0 + (u1 − u0)·t/h`. Shares nothing with
    /// the simulator but the model matrices.
    fn rk4_reference(
        model: &LinearModel,
        q0: &[f64],
        qd0: &[f64],
        u0: &[f64],
        u1: &[f64],
        h: f64,
        substeps: usize,
    ) -> (Vec<f64>, Vec<f64>) {
        let n = model.n_dofs();
        let m = model.n_inputs();
        let m_inv = model.mass.inverse("M", "").unwrap();
        let udot: Vec<f64> = (0..m).map(|j| (u1[j] - u0[j]) / h).collect();
        let rhs = |t: f64, q: &[f64], qd: &[f64]| -> Vec<f64> {
            let u: Vec<f64> = (0..m).map(|j| u0[j] + udot[j] * t).collect();
            let fk = model.input_stiffness.matvec(&u);
            let fc = model.input_damping.matvec(&udot);
            let kq = model.stiffness.matvec(q);
            let cqd = model.damping.matvec(qd);
            let force: Vec<f64> = (0..n).map(|i| fk[i] + fc[i] - kq[i] - cqd[i]).collect();
            m_inv.matvec(&force)
        };
        let (mut q, mut qd) = (q0.to_vec(), qd0.to_vec());
        let dt = h / substeps as f64;
        let add = |a: &[f64], b: &[f64], s: f64| -> Vec<f64> {
            a.iter().zip(b).map(|(x, y)| x + s * y).collect()
        };
        for k in 0..substeps {
            let t = k as f64 * dt;
            let (k1q, k1v) = (qd.clone(), rhs(t, &q, &qd));
            let (q2, v2) = (add(&q, &k1q, dt / 2.0), add(&qd, &k1v, dt / 2.0));
            let (k2q, k2v) = (v2.clone(), rhs(t + dt / 2.0, &q2, &v2));
            let (q3, v3) = (add(&q, &k2q, dt / 2.0), add(&qd, &k2v, dt / 2.0));
            let (k3q, k3v) = (v3.clone(), rhs(t + dt / 2.0, &q3, &v3));
            let (q4, v4) = (add(&q, &k3q, dt), add(&qd, &k3v, dt));
            let (k4q, k4v) = (v4.clone(), rhs(t + dt, &q4, &v4));
            for i in 0..n {
                q[i] += dt / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
                qd[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
            }
        }
        (q, qd)
    }

    /// One FOH step of the full car against fine RK4, with and without tyre damping (the
    /// latter exercises the shifted velocity state and `F_c u̇`), at a short and a long step.
    /// Tolerance: 1e-10 relative to the largest component (measured ≲ 1e-13).
    #[test]
    fn one_step_matches_fine_rk4() {
        let mut rng = Rng(7);
        for tyre_damping in [0.0, 250.0] {
            let model = eccentric_car(tyre_damping);
            let (n, m) = (model.n_dofs(), model.n_inputs());
            let rows = q_and_qdot_rows(n, m);
            for h in [1e-3, 2e-2] {
                let q0: Vec<f64> = (0..n).map(|_| 0.02 * rng.sym()).collect();
                let qd0: Vec<f64> = (0..n).map(|_| 0.3 * rng.sym()).collect();
                let u0: Vec<f64> = (0..m).map(|_| 0.02 * rng.sym()).collect();
                let u1: Vec<f64> = (0..m).map(|_| 0.02 * rng.sym()).collect();
                let mut sim = Simulator::new(&model, h, &rows).unwrap();
                sim.set_initial_state(&q0, &qd0, &u0).unwrap();
                let mut y = vec![0.0; rows.len()];
                sim.step(&u1, &mut y).unwrap();
                let q: Vec<f64> = (0..n).map(|i| y[2 * i]).collect();
                let qd: Vec<f64> = (0..n).map(|i| y[2 * i + 1]).collect();
                let (q_ref, qd_ref) = rk4_reference(&model, &q0, &qd0, &u0, &u1, h, 2000);
                let eq = max_diff(&q, &q_ref) / max_abs(&q_ref);
                let ev = max_diff(&qd, &qd_ref) / max_abs(&qd_ref);
                eprintln!("ct = {tyre_damping}, h = {h}: rel. error q {eq:.2e}, q̇ {ev:.2e}");
                assert!(eq < 1e-10 && ev < 1e-10, "q {eq:e}, q̇ {ev:e}");
            }
        }
    }

    /// Amplitude and phase of `y ≈ a sin ωt + b cos ωt` from samples spanning a whole number of
    /// periods (the sines are orthogonal over such a window).
    fn fit_sine(y: &[f64], omega: f64, t0: f64, h: f64) -> C64 {
        let (mut s, mut c) = (0.0, 0.0);
        for (k, &v) in y.iter().enumerate() {
            let t = t0 + k as f64 * h;
            s += v * (omega * t).sin();
            c += v * (omega * t).cos();
        }
        let scale = 2.0 / y.len() as f64;
        // a sin + b cos = Im[(a + j b) e^{jωt}]: the complex amplitude relative to sin ωt.
        C64::new(s * scale, c * scale)
    }

    /// Quarter car under `u = sin 2πft`: the settled body and wheel responses against the
    /// closed-form transfer functions, written out here by hand:
    ///
    /// ```text
    /// D(s)   = (ms s² + cs s + ks)(mu s² + (cs + ct) s + ks + kt) − (cs s + ks)²
    /// Zs/U   = (kt + ct s)(cs s + ks) / D
    /// Zu/U   = (kt + ct s)(ms s² + cs s + ks) / D
    /// ```
    ///
    /// Outputs: body displacement, body acceleration (Da), wheel velocity (Dv), with and without
    /// tyre damping. Tolerance 0.1 % of the amplitude on the complex amplitude.
    #[test]
    fn sine_steady_state_matches_quarter_car_closed_form() {
        for ct in [0.0, 300.0] {
            let (ms, mu, ks, cs, kt) = (400.0, 45.0, 25000.0, 1800.0, 180000.0);
            let qc = QuarterCar {
                sprung_mass_kg: ms,
                unsprung_mass_kg: mu,
                spring_n_per_m: ks,
                damper_n_s_per_m: cs,
                tyre_stiffness_n_per_m: kt,
                tyre_damping_n_s_per_m: ct,
            };
            let model = qc.linear_model().unwrap();
            let body = OutputRow::displacement("zs", Unit::Metre, vec![1.0, 0.0], 1);
            let mut body_acc =
                OutputRow::displacement("as", Unit::MetrePerSecond2, vec![0.0, 0.0], 1);
            body_acc.da = vec![1.0, 0.0];
            let mut wheel_vel =
                OutputRow::displacement("vu", Unit::MetrePerSecond, vec![0.0, 0.0], 1);
            wheel_vel.dv = vec![0.0, 1.0];
            let rows = [body, body_acc, wheel_vel];
            for f in [1.0, 10.0] {
                let omega = 2.0 * PI * f;
                let s = C64::new(0.0, omega);
                let den = (ms * s * s + cs * s + ks) * (mu * s * s + (cs + ct) * s + ks + kt)
                    - (cs * s + ks) * (cs * s + ks);
                let zs = (kt + ct * s) * (cs * s + ks) / den;
                let zu = (kt + ct * s) * (ms * s * s + cs * s + ks) / den;
                // The simulator is exact for the piecewise-linear interpolant of the samples,
                // whose fundamental is the sine scaled by sinc²(ωh/2) (the hat function's
                // spectrum); the remaining images at ω ± 2πk/h are filtered out by the car.
                let h = 2e-4;
                let x = omega * h / 2.0;
                let hold = (x.sin() / x).powi(2);
                let exact = [zs * hold, s * s * zs * hold, s * zu * hold];

                let settle = 10.0; // slowest decay ≈ 2.2 s⁻¹: transients below 1e-9
                let per_period = (1.0 / (f * h)).round() as usize;
                let periods = (2.0 * f).round() as usize;
                let n_settle = (settle / h).round() as usize;
                let n_total = n_settle + periods * per_period;
                let inputs = (0..n_total).map(|k| [(omega * k as f64 * h).sin()]);
                let y = simulate(&model, h, inputs, &rows).unwrap();
                for (i, ex) in exact.iter().enumerate() {
                    let got = fit_sine(&y[i][n_settle..], omega, n_settle as f64 * h, h);
                    let err = (got - ex).norm() / ex.norm();
                    eprintln!(
                        "ct = {ct}, f = {f} Hz, {}: rel. error {err:.2e}",
                        rows[i].name
                    );
                    assert!(err < 1e-3, "ct {ct}, f {f}, row {i}: {err:e}");
                }
            }
        }
    }

    /// A constant road with a quasi-static start stays at rest: every output, including the tyre
    /// forces (with Du and Du̇), a suspension deflection and an acceleration, is constant to 1e-12
    /// relative to the output's scale over 2000 steps (measured ~4e-13).
    #[test]
    fn quasi_static_start_stays_at_rest() {
        use crate::conventions::Corner;
        use crate::model::full_car::outputs;
        let car = {
            let mut c = FullCar::paper_ev().with_battery_at(0.3, -0.2);
            c.tyre_damping_n_s_per_m = [250.0; 4];
            c
        };
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let mut rows = outputs::body_displacements();
        for corner in Corner::ALL {
            rows.push(outputs::tyre_force(&car, corner));
        }
        rows.push(outputs::suspension_deflection(&car, Corner::RearRight));
        let mut acc = OutputRow::displacement("heave_acc", Unit::MetrePerSecond2, vec![0.0; 7], 4);
        acc.da[0] = 1.0;
        rows.push(acc);
        let u0 = [0.013, -0.004, 0.021, 0.008];
        let mut sim = Simulator::new(&model, 1e-3, &rows).unwrap();
        sim.set_initial_quasi_static(&u0).unwrap();
        let mut y0 = vec![0.0; rows.len()];
        sim.outputs(&mut y0).unwrap();
        // Scales: the larger of an output's value and its direct road term |Du·u0| (a tyre force
        // kt·(u − z) is a small difference of large terms); for the acceleration, which is 0,
        // ω_max² times the largest displacement (what a 1e-12 relative state error shows as).
        let q_scale = max_abs(&y0[..3]);
        let scales: Vec<f64> = rows
            .iter()
            .zip(&y0)
            .map(|(row, y)| {
                if row.da.iter().any(|&a| a != 0.0) {
                    70.0_f64.powi(2) * q_scale
                } else {
                    let direct: f64 = row.du.iter().zip(&u0).map(|(d, u)| (d * u).abs()).sum();
                    y.abs().max(direct)
                }
            })
            .collect();
        let mut y = vec![0.0; rows.len()];
        let mut worst = 0.0_f64;
        for _ in 0..2000 {
            sim.step(&u0, &mut y).unwrap();
            for (i, &scale) in scales.iter().enumerate() {
                worst = worst.max((y[i] - y0[i]).abs() / scale);
            }
        }
        eprintln!("quasi-static drift: {worst:.2e}");
        assert!(worst < 1e-12, "{worst:e}");
        // Independent check of the quasi-static state itself: with no inertia force, the dynamic
        // tyre forces balance among themselves in heave, roll and pitch (the road warps the car,
        // so they are not zero one by one).
        let forces = &y0[3..7];
        let f_scale = max_abs(forces);
        assert!(
            f_scale > 1.0,
            "the warped road must load the tyres: {forces:?}"
        );
        let positions = Corner::ALL.map(|c| car.corner_position(c));
        let heave: f64 = forces.iter().sum();
        let roll: f64 = forces.iter().zip(&positions).map(|(f, p)| f * p.1).sum();
        let pitch: f64 = forces.iter().zip(&positions).map(|(f, p)| f * p.0).sum();
        for (what, v) in [
            ("force", heave),
            ("roll moment", roll),
            ("pitch moment", pitch),
        ] {
            assert!(v.abs() < 1e-10 * f_scale, "{what} imbalance {v:e}");
        }
    }

    /// `step_many` (slices), `run` (iterator) and `step` give the same outputs, and the portable
    /// kernel agrees with the AVX2/FMA one (when the CPU has it) to rounding: 1e-12 of each
    /// output's largest value over the run.
    #[test]
    fn slice_iterator_and_portable_paths_agree() {
        use crate::model::full_car::outputs;
        let car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let q = crate::statics::static_equilibrium(&model).unwrap();
        let rows = outputs::catalogue(&car, &q, &[outputs::default_seat()]);
        let r = rows.len();
        let mut rng = Rng(5);
        let k = 500;
        let u: Vec<f64> = (0..4 * k).map(|_| 0.01 * rng.sym()).collect();
        let mut a = Simulator::new(&model, 1e-3, &rows).unwrap();
        let mut by_step = vec![0.0; k * r];
        for (uk, yk) in u.chunks_exact(4).zip(by_step.chunks_exact_mut(r)) {
            a.step(uk, yk).unwrap();
        }
        let mut b = Simulator::new(&model, 1e-3, &rows).unwrap();
        let mut by_slice = vec![0.0; k * r];
        b.step_many(&u, &mut by_slice).unwrap();
        assert_eq!(by_step, by_slice);
        let mut c = Simulator::new(&model, 1e-3, &rows).unwrap();
        let by_iter: Vec<f64> = c
            .run(u.chunks_exact(4))
            .collect::<Result<Vec<_>>>()
            .unwrap()
            .concat();
        assert_eq!(by_step, by_iter);
        let mut d = Simulator::new(&model, 1e-3, &rows).unwrap();
        d.simd = None;
        let mut portable = vec![0.0; k * r];
        d.step_many(&u, &mut portable).unwrap();
        for i in 0..r {
            let col = |v: &[f64]| -> Vec<f64> { v.iter().skip(i).step_by(r).copied().collect() };
            let (x, y) = (col(&by_step), col(&portable));
            let scale = max_abs(&x).max(1e-300);
            assert!(max_diff(&x, &y) <= 1e-12 * scale, "{}", rows[i].name);
        }
        assert!(matches!(
            b.step_many(&u[..7], &mut by_slice[..r]),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            b.step_many(&u[..8], &mut by_slice[..r]),
            Err(Error::Length { .. })
        ));
    }

    #[test]
    fn rejects_bad_arguments() {
        let model = eccentric_car(0.0);
        let rows = crate::model::full_car::outputs::body_displacements();
        for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                Simulator::new(&model, h, &rows),
                Err(Error::InvalidParameter { .. })
            ));
        }
        let mut sim = Simulator::new(&model, 1e-3, &rows).unwrap();
        let mut y = vec![0.0; 3];
        assert!(matches!(
            sim.step(&[0.0; 3], &mut y),
            Err(Error::Length { .. })
        ));
        assert!(matches!(
            sim.step(&[0.0; 4], &mut [0.0; 2]),
            Err(Error::Length { .. })
        ));
        assert!(matches!(
            sim.set_initial_quasi_static(&[0.0; 5]),
            Err(Error::Length { .. })
        ));
        let bad = OutputRow::displacement("bad", Unit::Metre, vec![1.0; 6], 4);
        assert!(matches!(
            Simulator::new(&model, 1e-3, &[bad]),
            Err(Error::Length { .. })
        ));
        assert!(default_step(&model, 0.0, 10.0).is_err());
        assert!(default_step(&model, 0.05, f64::NAN).is_err());
        let empty: Vec<Vec<f64>> = Vec::new();
        let y = simulate(&model, 1e-3, &empty, &rows).unwrap();
        assert!(y.iter().all(|s| s.is_empty()));
    }
}
