//! The battery as a rank-one change of the dynamic stiffness (SPEC §10).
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
        let v = [1.0, f, -e];
        let nu = self.used.len();
        for s in [
            &mut scratch.t_re,
            &mut scratch.t_im,
            &mut scratch.r_re,
            &mut scratch.r_im,
        ] {
            s.resize(nu.max(m) * nf, 0.0);
        }
        // (G u)_i = Σ_c G[i][c]·v_c for every used DoF i.
        for (a, &i) in self.used.iter().enumerate() {
            let (tr, ti) = (
                &mut scratch.t_re[a * nf..(a + 1) * nf],
                &mut scratch.t_im[a * nf..(a + 1) * nf],
            );
            let row = |c: usize| (i * 3 + c) * nf;
            let (g0, g1, g2) = (row(0), row(1), row(2));
            for k in 0..nf {
                tr[k] = gr[g0 + k] + v[1] * gr[g1 + k] + v[2] * gr[g2 + k];
                ti[k] = gi[g0 + k] + v[1] * gi[g1 + k] + v[2] * gi[g2 + k];
            }
        }
        // s = vᵀ(G u)_body and α = ω²Mb / (1 − ω²Mb·s), kept in r_re / r_im's first row for
        // the moment; then t_i ← α·(G u)_i.
        let body: Vec<usize> = (0..3)
            .map(|b| self.used.iter().position(|&i| i == b).unwrap_or(b))
            .collect();
        let (mut alpha_re, mut alpha_im) = (vec![0.0; nf], vec![0.0; nf]);
        for k in 0..nf {
            let s_re = (0..3)
                .map(|b| v[b] * scratch.t_re[body[b] * nf + k])
                .sum::<f64>();
            let s_im = (0..3)
                .map(|b| v[b] * scratch.t_im[body[b] * nf + k])
                .sum::<f64>();
            let a = self.omega2_mb[k];
            let (dr, di) = (1.0 - a * s_re, -a * s_im);
            let d2 = dr * dr + di * di;
            if d2.is_nan() || d2 <= 0.0 || !d2.is_finite() {
                return Err(Error::Singular {
                    what: format!(
                        "the dynamic stiffness with the battery at (e = {e} m, f = {f} m)"
                    ),
                    hint: format!("1 − ω²Mb·uᵀGu vanishes at {} Hz", self.h0.freqs_hz()[k]),
                });
            }
            alpha_re[k] = a * dr / d2;
            alpha_im[k] = -a * di / d2;
        }
        for a in 0..nu {
            let (tr, ti) = (
                &mut scratch.t_re[a * nf..(a + 1) * nf],
                &mut scratch.t_im[a * nf..(a + 1) * nf],
            );
            for k in 0..nf {
                let (x, y) = (tr[k], ti[k]);
                tr[k] = alpha_re[k] * x - alpha_im[k] * y;
                ti[k] = alpha_re[k] * y + alpha_im[k] * x;
            }
        }
        // r_j = uᵀ H₀[:, j] = Σ_c v_c·H₀[c][j].
        for j in 0..m {
            let (rr, ri) = (
                &mut scratch.r_re[j * nf..(j + 1) * nf],
                &mut scratch.r_im[j * nf..(j + 1) * nf],
            );
            let at = |c: usize| (c * m + j) * nf;
            let (h0, h1, h2) = (at(0), at(1), at(2));
            for k in 0..nf {
                rr[k] = hr[h0 + k] + v[1] * hr[h1 + k] + v[2] * hr[h2 + k];
                ri[k] = hi[h0 + k] + v[1] * hi[h1 + k] + v[2] * hi[h2 + k];
            }
        }
        // H[i][j] = H₀[i][j] + t_i·r_j.
        let half = nd * m * nf;
        let (out_re, out_im) = buffer.split_at_mut(half);
        for (a, &i) in self.used.iter().enumerate() {
            let (tr, ti) = (
                &scratch.t_re[a * nf..(a + 1) * nf],
                &scratch.t_im[a * nf..(a + 1) * nf],
            );
            for j in 0..m {
                let at = (i * m + j) * nf;
                let (rr, ri) = (
                    &scratch.r_re[j * nf..(j + 1) * nf],
                    &scratch.r_im[j * nf..(j + 1) * nf],
                );
                let (yr, yi) = (&mut out_re[at..at + nf], &mut out_im[at..at + nf]);
                let (xr, xi) = (&hr[at..at + nf], &hi[at..at + nf]);
                for k in 0..nf {
                    yr[k] = xr[k] + (tr[k] * rr[k] - ti[k] * ri[k]);
                    yi[k] = xi[k] + (tr[k] * ri[k] + ti[k] * rr[k]);
                }
            }
        }
        Ok(Frf::from_parts(self.h0.freqs_hz().to_vec(), nd, m, buffer))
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
