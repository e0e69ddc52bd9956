//! The battery as a rank-one change of the dynamic stiffness (docs/conventions.md: the battery point mass).
//!
//! The battery, a point mass Mb at (e, f), adds `Mb·v·vᵀ` with `v = (1, f, −e)` to the body block
//! of M (the consistent formulation), so with `D₀ = K + jωC − ω²M₀` of the car *without* the
//! battery's mass, `u = [v; 0]`, `G = D₀⁻¹` and `H₀ = D₀⁻¹F`, the car with the battery has
//! `D = D₀ − ω²Mb·u uᵀ` and, by Sherman–Morrison,
//!
//! ```text
//! H = H₀ + α (G u)(uᵀ H₀),    α = ω²Mb / (1 − ω²Mb·uᵀ G u)
//! ```
//!
//! Only the three body columns of G enter (`G u = G[:, body]·v`), so per map they are computed
//! once as the FRF of unit forces on heave, roll and pitch; per position and frequency the
//! update is a few complex multiply–adds instead of a 7×7 factorisation.

use crate::cpu::multiversion;
use crate::error::{Error, Result};
use crate::frf::{FrequencyGrid, Frf};
use crate::linalg::Matrix;
use crate::model::{Formulation, FullCar, LinearModel, RoadInput};

/// The battery-independent part of a map: `H₀`, `G[:, body]` and `ω²Mb` on the grid.
#[derive(Debug, Clone)]
pub(crate) struct RankOneBase {
    h0: Frf,
    g: Frf,
    omega2_mb: Vec<f64>,
    /// The DoFs whose rows of H are updated (the body, then whatever the quantities read).
    used: Vec<usize>,
}

/// Per-worker scratch of [`RankOneBase::update_into`].
#[derive(Debug, Default)]
pub(crate) struct RankOneScratch {
    /// `[used DoF][k]` real and imaginary parts of `α·(G u)_i`.
    t_re: Vec<f64>,
    t_im: Vec<f64>,
    /// `[input][k]` of `r = uᵀH₀`.
    r_re: Vec<f64>,
    r_im: Vec<f64>,
    /// `[k]` of α.
    alpha_re: Vec<f64>,
    alpha_im: Vec<f64>,
}

impl RankOneBase {
    /// The base of `car` (its battery mass, any battery position) on `grid`; `used` lists the
    /// DoFs beyond the body whose FRF rows are needed.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`formulation`) for `paper-as-printed`, whose mass matrix
    /// (paper Eq. 8, without the heave couplings) makes the battery a rank-two change; the
    /// car's own errors; [`Error::Singular`] for a singular dynamic stiffness of the car without
    /// the battery's mass.
    pub(crate) fn new(
        car: &FullCar,
        formulation: Formulation,
        grid: &FrequencyGrid,
        used: &[usize],
    ) -> Result<Self> {
        if formulation != Formulation::Consistent {
            return Err(Error::invalid(
                "formulation",
                "a map needs the `consistent` formulation: under `paper-as-printed` (paper Eq. 8, \
                 without the heave couplings Mb·f and −Mb·e) the battery is not the rank-one \
                 change Mb·v·vᵀ the map engine updates; run `study` for that formulation",
            ));
        }
        let mut bare = car.clone();
        bare.battery.mass_kg = 0.0;
        let model0 = bare.linear_model(formulation)?;
        let h0 = Frf::compute(&model0, grid)?;
        let g = Frf::compute(&unit_body_forces(&model0), grid)?;
        let mb = car.battery.mass_kg;
        let omega2_mb = grid
            .freqs_hz()
            .iter()
            .map(|f| {
                let w = 2.0 * std::f64::consts::PI * f;
                w * w * mb
            })
            .collect();
        let mut all: Vec<usize> = (0..3).chain(used.iter().copied()).collect();
        all.sort_unstable();
        all.dedup();
        all.retain(|&i| i < model0.n_dofs());
        Ok(RankOneBase {
            h0,
            g,
            omega2_mb,
            used: all,
        })
    }

    /// The FRF of the car with the battery at (e, f), written into `buffer` (reused: rows of
    /// DoFs that are not used keep whatever they held, the battery-free `H₀` on first use).
    ///
    /// # Errors
    ///
    /// [`Error::Singular`] when `1 − ω²Mb·uᵀGu` vanishes at a grid frequency (the car with the
    /// battery is singular there).
    pub(crate) fn update_into(
        &self,
        e: f64,
        f: f64,
        scratch: &mut RankOneScratch,
        mut buffer: Vec<f64>,
    ) -> Result<Frf> {
        let (hr, hi) = self.h0.parts();
        let (gr, gi) = self.g.parts();
        let nf = self.omega2_mb.len();
        let m = self.h0.n_inputs();
        let nd = self.h0.n_dofs();
        if buffer.len() != hr.len() + hi.len() {
            buffer.clear();
            buffer.extend_from_slice(hr);
            buffer.extend_from_slice(hi);
        }
        let nu = self.used.len();
        for s in [
            &mut scratch.t_re,
            &mut scratch.t_im,
            &mut scratch.r_re,
            &mut scratch.r_im,
        ] {
            s.resize(nu.max(m) * nf, 0.0);
        }
        scratch.alpha_re.resize(nf, 0.0);
        scratch.alpha_im.resize(nf, 0.0);
        let span = |x: usize| x * nf..(x + 1) * nf;
        // (G u)_i = G[i][0] + f·G[i][1] − e·G[i][2] for every used DoF i.
        for (a, &i) in self.used.iter().enumerate() {
            let g = |c: usize| span(i * 3 + c);
            combine3(
                &gr[g(0)],
                &gr[g(1)],
                &gr[g(2)],
                f,
                -e,
                &mut scratch.t_re[span(a)],
            );
            combine3(
                &gi[g(0)],
                &gi[g(1)],
                &gi[g(2)],
                f,
                -e,
                &mut scratch.t_im[span(a)],
            );
        }
        // α = ω²Mb / (1 − ω²Mb·s), s = vᵀ(G u)_body; then t_i = α·(G u)_i.
        let body: Vec<usize> = (0..3)
            .map(|b| self.used.iter().position(|&i| i == b).unwrap_or(b))
            .collect();
        {
            let (t_re, t_im) = (&scratch.t_re, &scratch.t_im);
            sherman_morrison_alpha(
                [
                    &t_re[span(body[0])],
                    &t_re[span(body[1])],
                    &t_re[span(body[2])],
                ],
                [
                    &t_im[span(body[0])],
                    &t_im[span(body[1])],
                    &t_im[span(body[2])],
                ],
                (f, -e),
                &self.omega2_mb,
                &mut scratch.alpha_re,
                &mut scratch.alpha_im,
            );
        }
        if let Some(k) = scratch
            .alpha_re
            .iter()
            .zip(&scratch.alpha_im)
            .position(|(a, b)| !(a.is_finite() && b.is_finite()))
        {
            return Err(Error::Singular {
                what: format!("the dynamic stiffness with the battery at (e = {e} m, f = {f} m)"),
                hint: format!("1 − ω²Mb·uᵀGu vanishes at {} Hz", self.h0.freqs_hz()[k]),
            });
        }
        for a in 0..nu {
            complex_scale(
                &scratch.alpha_re,
                &scratch.alpha_im,
                &mut scratch.t_re[span(a)],
                &mut scratch.t_im[span(a)],
            );
        }
        // r_j = uᵀ H₀[:, j] = H₀[0][j] + f·H₀[1][j] − e·H₀[2][j].
        for j in 0..m {
            let h = |c: usize| span(c * m + j);
            combine3(
                &hr[h(0)],
                &hr[h(1)],
                &hr[h(2)],
                f,
                -e,
                &mut scratch.r_re[span(j)],
            );
            combine3(
                &hi[h(0)],
                &hi[h(1)],
                &hi[h(2)],
                f,
                -e,
                &mut scratch.r_im[span(j)],
            );
        }
        // H[i][j] = H₀[i][j] + t_i·r_j.
        let half = nd * m * nf;
        let (out_re, out_im) = buffer.split_at_mut(half);
        for (a, &i) in self.used.iter().enumerate() {
            for j in 0..m {
                let at = span(i * m + j);
                add_outer(
                    (&hr[at.clone()], &hi[at.clone()]),
                    (&scratch.t_re[span(a)], &scratch.t_im[span(a)]),
                    (&scratch.r_re[span(j)], &scratch.r_im[span(j)]),
                    &mut out_re[at.clone()],
                    &mut out_im[at],
                );
            }
        }
        Ok(Frf::from_parts(self.h0.freqs_hz().to_vec(), nd, m, buffer))
    }
}

multiversion! {
/// `out = a + p·b + q·c`, element by element.
fn combine3(a: &[f64], b: &[f64], c: &[f64], p: f64, q: f64, out: &mut [f64]) {
    for (((o, &a), &b), &c) in out.iter_mut().zip(a).zip(b).zip(c) {
        *o = a + p * b + q * c;
    }
}
}

multiversion! {
/// `α = a / (1 − a·s)` with `a = ω²Mb` and `s = t₀ + p·t₁ + q·t₂` (complex), element by
/// element; a vanishing denominator gives a non-finite α.
fn sherman_morrison_alpha(
    t_re: [&[f64]; 3],
    t_im: [&[f64]; 3],
    pq: (f64, f64),
    omega2_mb: &[f64],
    alpha_re: &mut [f64],
    alpha_im: &mut [f64],
) {
    let (p, q) = pq;
    let n = omega2_mb.len();
    let (r0, r1, r2) = (&t_re[0][..n], &t_re[1][..n], &t_re[2][..n]);
    let (i0, i1, i2) = (&t_im[0][..n], &t_im[1][..n], &t_im[2][..n]);
    let (ar, ai) = (&mut alpha_re[..n], &mut alpha_im[..n]);
    for k in 0..n {
        let s_re = r0[k] + p * r1[k] + q * r2[k];
        let s_im = i0[k] + p * i1[k] + q * i2[k];
        let a = omega2_mb[k];
        let (dr, di) = (1.0 - a * s_re, -a * s_im);
        let d2 = dr * dr + di * di;
        ar[k] = a * dr / d2;
        ai[k] = -a * di / d2;
    }
}
}

multiversion! {
/// `t ← α·t` (complex, element by element).
fn complex_scale(a_re: &[f64], a_im: &[f64], t_re: &mut [f64], t_im: &mut [f64]) {
    for (((x, y), &ar), &ai) in t_re.iter_mut().zip(t_im.iter_mut()).zip(a_re).zip(a_im) {
        let (u, w) = (*x, *y);
        *x = ar * u - ai * w;
        *y = ar * w + ai * u;
    }
}
}

multiversion! {
/// `y = x + t·r` (complex, element by element).
fn add_outer(
    x: (&[f64], &[f64]),
    t: (&[f64], &[f64]),
    r: (&[f64], &[f64]),
    y_re: &mut [f64],
    y_im: &mut [f64],
) {
    let n = y_re.len();
    let (xr, xi, tr, ti, rr, ri) = (&x.0[..n], &x.1[..n], &t.0[..n], &t.1[..n], &r.0[..n], &r.1[..n]);
    let y_im = &mut y_im[..n];
    for k in 0..n {
        y_re[k] = xr[k] + (tr[k] * rr[k] - ti[k] * ri[k]);
        y_im[k] = xi[k] + (tr[k] * ri[k] + ti[k] * rr[k]);
    }
}
}

/// The model whose "inputs" are unit forces on heave, roll and pitch: its FRF is `G[:, body]`.
fn unit_body_forces(model: &LinearModel) -> LinearModel {
    let n = model.n_dofs();
    let mut input_stiffness = Matrix::zeros(n, 3);
    for c in 0..3 {
        input_stiffness[(c, c)] = 1.0;
    }
    LinearModel {
        inputs: (0..3)
            .map(|c| RoadInput {
                name: format!("force_{c}"),
                track: crate::conventions::Track::Right,
                x_m: 0.0,
            })
            .collect(),
        input_stiffness,
        input_damping: Matrix::zeros(n, 3),
        ..model.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rank-one update equals a direct solve of the car with the battery at (e, f), every
    /// DoF and input, at every frequency, to 1e-10 of the entry's largest magnitude; with tyre
    /// damping, an asymmetric car, and positions on and off the axes.
    #[test]
    fn rank_one_update_equals_a_direct_solve() {
        let mut car = FullCar::paper_ev();
        car.tyre_damping_n_s_per_m = [120.0, 150.0, 130.0, 110.0];
        car.d_m = 0.75;
        car.spring_n_per_m[2] = 26000.0;
        let grid = FrequencyGrid::new(0.05, 150.0, 300, Default::default()).unwrap();
        let all: Vec<usize> = (0..7).collect();
        let base = RankOneBase::new(&car, Formulation::Consistent, &grid, &all).unwrap();
        let mut scratch = RankOneScratch::default();
        let mut buffer = Vec::new();
        for (e, f) in [(0.0, 0.0), (0.3, -0.2), (-1.2, 0.6), (1.1, 0.0)] {
            let fast = base.update_into(e, f, &mut scratch, buffer).unwrap();
            let model = car
                .with_battery_at(e, f)
                .linear_model(Formulation::Consistent)
                .unwrap();
            let direct = Frf::compute(&model, &grid).unwrap();
            let nf = grid.len();
            for entry in 0..28 {
                let (a, b) = (fast.parts(), direct.parts());
                let scale = (0..nf)
                    .map(|k| b.0[entry * nf + k].hypot(b.1[entry * nf + k]))
                    .fold(0.0, f64::max);
                for k in 0..nf {
                    let i = entry * nf + k;
                    let d = (a.0[i] - b.0[i]).hypot(a.1[i] - b.1[i]);
                    assert!(d <= 1e-10 * scale, "({e}, {f}) entry {entry} k {k}: {d}");
                }
            }
            buffer = fast.into_buffer();
        }
        let err = RankOneBase::new(&car, Formulation::PaperAsPrinted, &grid, &all).unwrap_err();
        assert_eq!(err.key(), Some("formulation"));
    }
}
