//! The frequency-response solve `(K − ω²M + jωC) X = F_re + jω F_im` at many ω: static
//! condensation of the leaf DoFs (a fixed-size copy for the full car, a general one for other
//! models) with faer's complex LU as the fallback.

use super::{Matrix, C64};
use crate::cpu::SettleSimd;
use crate::error::{Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor as lu_factor, solve as lu_solve};
use faer::{Mat, Par};

/// Solves `(K − ω²M + jωC) X = F_re + jω F_im` for many ω, reusing every buffer.
///
/// This is the workhorse of the frequency response. Its scratch (the complex matrix, the
/// right-hand sides, the permutation and faer's stack) is allocated once per solver.
pub struct DynamicStiffnessSolver {
    n: usize,
    m: usize,
    mass: Vec<f64>,
    damping: Vec<f64>,
    stiffness: Vec<f64>,
    input_stiffness: Vec<f64>,
    input_damping: Vec<f64>,
    a: Mat<C64>,
    rhs: Mat<C64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    mem: MemBuffer,
    condensation: Option<Condensation>,
}

/// `|re| + |im|`: a norm for pivoting and scale tests that needs no square root.
#[inline]
fn l1(z: C64) -> f64 {
    z.re.abs() + z.im.abs()
}

/// Static condensation of "leaf" DoFs: DoFs coupled to no other leaf (a full car's wheels, which
/// touch only the body). Their block of the dynamic stiffness is diagonal, so they are eliminated
/// exactly by a Schur complement and only the small core (the body) is factorised:
///
/// ```text
/// S = D_cc − D_cl D_ll⁻¹ D_lc,   S X_c = F_c − D_cl D_ll⁻¹ F_l,   X_l = D_ll⁻¹ (F_l − D_lc X_c)
/// ```
///
/// Mathematically the same solution as a full LU, at a fraction of the cost for 7×7.
struct Condensation {
    core: Vec<usize>,
    leaves: Vec<usize>,
    /// Core LU workspace, `nc × nc` and `nc × m`, row-major.
    s: Vec<C64>,
    r: Vec<C64>,
    d: Vec<C64>,
    piv: Vec<usize>,
    /// The `(k, m, c)` of each entry of `D = K − ω²M + jωC` the elimination reads, and the
    /// `(f_re, f_im)` of each entry of `F`, gathered once: core × core, leaf diagonal,
    /// leaf × core (row-major), then core × inputs and leaf × inputs.
    core_d: Vec<[f64; 3]>,
    leaf_diag: Vec<[f64; 3]>,
    leaf_core: Vec<[f64; 3]>,
    core_f: Vec<[f64; 2]>,
    leaf_f: Vec<[f64; 2]>,
}

impl Condensation {
    fn detect(
        mass: &Matrix,
        damping: &Matrix,
        stiffness: &Matrix,
        f_re: &Matrix,
        f_im: &Matrix,
    ) -> Option<Self> {
        let m = f_re.cols;
        let n = mass.rows;
        let coupled = |i: usize, j: usize| {
            mass[(i, j)] != 0.0 || damping[(i, j)] != 0.0 || stiffness[(i, j)] != 0.0
        };
        let mut leaves: Vec<usize> = Vec::new();
        for j in (0..n).rev() {
            if leaves.iter().all(|&l| !coupled(j, l)) {
                leaves.push(j);
            }
        }
        leaves.sort_unstable();
        let core: Vec<usize> = (0..n).filter(|j| !leaves.contains(j)).collect();
        // Worth it only when it removes DoFs and leaves a core to factorise.
        if leaves.len() < 2 || core.is_empty() || core.len() > 16 {
            return None;
        }
        let nc = core.len();
        let kmc = |i: usize, j: usize| [stiffness[(i, j)], mass[(i, j)], damping[(i, j)]];
        let f = |i: usize, j: usize| [f_re[(i, j)], f_im[(i, j)]];
        let pairs = |rows: &[usize], cols: &[usize]| -> Vec<(usize, usize)> {
            rows.iter()
                .flat_map(|&i| cols.iter().map(move |&j| (i, j)))
                .collect()
        };
        let inputs: Vec<usize> = (0..m).collect();
        Some(Condensation {
            core_d: pairs(&core, &core)
                .into_iter()
                .map(|(i, j)| kmc(i, j))
                .collect(),
            leaf_diag: leaves.iter().map(|&l| kmc(l, l)).collect(),
            leaf_core: pairs(&leaves, &core)
                .into_iter()
                .map(|(i, j)| kmc(i, j))
                .collect(),
            core_f: pairs(&core, &inputs)
                .into_iter()
                .map(|(i, j)| f(i, j))
                .collect(),
            leaf_f: pairs(&leaves, &inputs)
                .into_iter()
                .map(|(i, j)| f(i, j))
                .collect(),
            s: vec![C64::new(0.0, 0.0); nc * nc],
            r: vec![C64::new(0.0, 0.0); nc * m],
            d: vec![C64::new(0.0, 0.0); leaves.len()],
            piv: vec![0; nc],
            core,
            leaves,
        })
    }
}

impl DynamicStiffnessSolver {
    /// A solver for `n` DoFs and `m` inputs; `f_re`, `f_im` are `n × m`. M, C and K must be
    /// symmetric (checked by [`crate::model::LinearModel::check`]).
    pub fn new(
        mass: &Matrix,
        damping: &Matrix,
        stiffness: &Matrix,
        f_re: &Matrix,
        f_im: &Matrix,
    ) -> Self {
        let n = mass.rows;
        let m = f_re.cols;
        let req =
            lu_factor::lu_in_place_scratch::<usize, C64>(n, n, Par::Seq, Default::default()).or(
                lu_solve::solve_in_place_scratch::<usize, C64>(n, m, Par::Seq),
            );
        DynamicStiffnessSolver {
            n,
            m,
            mass: mass.data.clone(),
            damping: damping.data.clone(),
            stiffness: stiffness.data.clone(),
            input_stiffness: f_re.data.clone(),
            input_damping: f_im.data.clone(),
            a: Mat::zeros(n, n),
            rhs: Mat::zeros(n, m),
            perm: vec![0; n],
            perm_inv: vec![0; n],
            mem: MemBuffer::new(req),
            condensation: Condensation::detect(mass, damping, stiffness, f_re, f_im),
        }
    }

    /// Solves at angular frequency `omega` [rad/s] and writes `X` row-major (`n × m`) to `out`.
    ///
    /// # Errors
    /// [`Error::Singular`] when the dynamic stiffness is singular at `omega`.
    pub fn solve(&mut self, omega: f64, out: &mut [C64]) -> Result<()> {
        if self.solve_condensed(omega, out) {
            return Ok(());
        }
        self.solve_full(omega, out)
    }

    /// `D(ω)[i][j]` and `F(ω)[i][j]`.
    #[inline]
    fn dyn_entry(&self, omega: f64, i: usize, j: usize) -> C64 {
        let k = i * self.n + j;
        C64::new(
            self.stiffness[k] - omega * omega * self.mass[k],
            omega * self.damping[k],
        )
    }

    #[inline]
    fn rhs_entry(&self, omega: f64, i: usize, j: usize) -> C64 {
        let k = i * self.m + j;
        C64::new(self.input_stiffness[k], omega * self.input_damping[k])
    }

    /// The condensed solve; `false` when there is no condensation or a pivot is too small to
    /// trust (the full LU then decides).
    fn solve_condensed(&mut self, omega: f64, out: &mut [C64]) -> bool {
        let Some(mut c) = self.condensation.take() else {
            return false;
        };
        // The full car (3 body DoFs, 4 road inputs) gets a fixed-size copy of the same steps.
        let ok = match (c.core.len(), self.m, c.leaves.len() <= MAX_FIXED_LEAVES) {
            (3, 4, true) => condensed_fixed::<3, 4>(&c, omega, out),
            _ => self.condensed(&mut c, omega, out),
        };
        self.condensation = Some(c);
        ok
    }

    fn condensed(&self, c: &mut Condensation, omega: f64, out: &mut [C64]) -> bool {
        let (m, nc) = (self.m, c.core.len());
        let mut scale = 0.0_f64;
        for (q, &l) in c.leaves.iter().enumerate() {
            c.d[q] = self.dyn_entry(omega, l, l);
            scale = scale.max(l1(c.d[q]));
        }
        for (a, &i) in c.core.iter().enumerate() {
            for (b, &j) in c.core.iter().enumerate() {
                let v = self.dyn_entry(omega, i, j);
                scale = scale.max(l1(v));
                c.s[a * nc + b] = v;
            }
            for j in 0..m {
                c.r[a * m + j] = self.rhs_entry(omega, i, j);
            }
        }
        let tiny = 1e-10 * scale;
        if c.d.iter().any(|&d| l1(d) <= tiny) {
            return false;
        }
        // Eliminate the leaves. D is symmetric, so a leaf's row to the core is its column too.
        let mut row = [C64::new(0.0, 0.0); 16];
        let mut rhs = [C64::new(0.0, 0.0); 16];
        for (q, &l) in c.leaves.iter().enumerate() {
            let inv = C64::new(1.0, 0.0) / c.d[q];
            for (b, &j) in c.core.iter().enumerate() {
                row[b] = self.dyn_entry(omega, l, j);
            }
            for j in 0..m.min(16) {
                rhs[j] = self.rhs_entry(omega, l, j);
            }
            for a in 0..nc {
                let dil = row[a];
                if dil == C64::new(0.0, 0.0) {
                    continue;
                }
                let f = dil * inv;
                for b in 0..nc {
                    c.s[a * nc + b] -= f * row[b];
                }
                for j in 0..m {
                    let flj = if j < 16 {
                        rhs[j]
                    } else {
                        self.rhs_entry(omega, l, j)
                    };
                    c.r[a * m + j] -= f * flj;
                }
            }
        }
        // LU with partial pivoting of the core, solving for all right-hand sides.
        for k in 0..nc {
            let p = (k..nc)
                .max_by(|&x, &y| l1(c.s[x * nc + k]).total_cmp(&l1(c.s[y * nc + k])))
                .unwrap_or(k);
            if l1(c.s[p * nc + k]) <= tiny {
                return false;
            }
            c.piv[k] = p;
            if p != k {
                for j in 0..nc {
                    c.s.swap(k * nc + j, p * nc + j);
                }
                for j in 0..m {
                    c.r.swap(k * m + j, p * m + j);
                }
            }
            let inv = C64::new(1.0, 0.0) / c.s[k * nc + k];
            for i in k + 1..nc {
                let f = c.s[i * nc + k] * inv;
                if f == C64::new(0.0, 0.0) {
                    continue;
                }
                for j in k + 1..nc {
                    let t = c.s[k * nc + j];
                    c.s[i * nc + j] -= f * t;
                }
                for j in 0..m {
                    let t = c.r[k * m + j];
                    c.r[i * m + j] -= f * t;
                }
            }
        }
        for k in (0..nc).rev() {
            let inv = C64::new(1.0, 0.0) / c.s[k * nc + k];
            for j in 0..m {
                let mut v = c.r[k * m + j];
                for t in k + 1..nc {
                    v -= c.s[k * nc + t] * c.r[t * m + j];
                }
                c.r[k * m + j] = v * inv;
            }
        }
        // Core rows, then the leaves by back-substitution.
        for (a, &i) in c.core.iter().enumerate() {
            out[i * m..(i + 1) * m].copy_from_slice(&c.r[a * m..(a + 1) * m]);
        }
        for (q, &l) in c.leaves.iter().enumerate() {
            let inv = C64::new(1.0, 0.0) / c.d[q];
            for j in 0..m {
                let mut v = self.rhs_entry(omega, l, j);
                for (a, &i) in c.core.iter().enumerate() {
                    v -= self.dyn_entry(omega, l, i) * c.r[a * m + j];
                }
                out[l * m + j] = v * inv;
            }
        }
        true
    }

    /// The full complex LU of faer.
    fn solve_full(&mut self, omega: f64, out: &mut [C64]) -> Result<()> {
        let _settle = SettleSimd;
        let (n, m) = (self.n, self.m);
        debug_assert_eq!(out.len(), n * m);
        let w2 = omega * omega;
        let mut scale = 0.0_f64;
        // faer matrices are column-major; our matrices are row-major and M, C, K symmetric,
        // so row i of ours fills column i of faer's.
        for j in 0..n {
            let col = self.a.col_as_slice_mut(j);
            let r = j * n..(j + 1) * n;
            for ((a, (k, m)), c) in col
                .iter_mut()
                .zip(self.stiffness[r.clone()].iter().zip(&self.mass[r.clone()]))
                .zip(&self.damping[r])
            {
                *a = C64::new(k - w2 * m, omega * c);
                scale = scale.max(a.norm());
            }
        }
        for j in 0..m {
            let col = self.rhs.col_as_slice_mut(j);
            for (i, x) in col.iter_mut().enumerate() {
                let k = i * m + j;
                *x = C64::new(self.input_stiffness[k], omega * self.input_damping[k]);
            }
        }
        let stack = MemStack::new(&mut self.mem);
        let (_, perm) = lu_factor::lu_in_place(
            self.a.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            stack,
            Default::default(),
        );
        for i in 0..n {
            let d = self.a[(i, i)];
            // A pivot at rounding level relative to the matrix means a singular dynamic
            // stiffness (an undamped resonance on a grid frequency), not a large response.
            if !d.re.is_finite() || !d.im.is_finite() || d.norm() <= 1e-13 * scale {
                return Err(Error::Singular {
                    what: format!("the dynamic stiffness K − ω²M + jωC at ω = {omega} rad/s"),
                    hint: "an undamped resonance exactly on a grid frequency, or a zero stiffness"
                        .into(),
                });
            }
        }
        let lu = self.a.as_ref();
        let stack = MemStack::new(&mut self.mem);
        lu_solve::solve_in_place(lu, lu, perm, self.rhs.as_mut(), Par::Seq, stack);
        for j in 0..m {
            for (i, x) in self.rhs.col_as_slice(j).iter().enumerate() {
                out[i * m + j] = *x;
            }
        }
        Ok(())
    }
}

/// Most leaves [`condensed_fixed`] takes.
const MAX_FIXED_LEAVES: usize = 8;

/// [`DynamicStiffnessSolver::condensed`] for a core of `NC` DoFs and `M` inputs, on stack arrays
/// with the entries gathered in the [`Condensation`]; the same elimination, pivoting and
/// back-substitution, with the same "too small to trust" tests.
fn condensed_fixed<const NC: usize, const M: usize>(
    c: &Condensation,
    omega: f64,
    out: &mut [C64],
) -> bool {
    let zero = C64::new(0.0, 0.0);
    let w2 = omega * omega;
    let d = |e: &[f64; 3]| C64::new(e[0] - w2 * e[1], omega * e[2]);
    let fv = |e: &[f64; 2]| C64::new(e[0], omega * e[1]);
    let nl = c.leaves.len();
    if nl > MAX_FIXED_LEAVES
        || c.core_d.len() != NC * NC
        || c.core_f.len() != NC * M
        || c.leaf_core.len() != nl * NC
        || c.leaf_f.len() != nl * M
        || out.len() < (NC + nl) * M
    {
        return false;
    }
    let mut s = [[zero; NC]; NC];
    let mut r = [[zero; M]; NC];
    let mut scale = 0.0_f64;
    for a in 0..NC {
        for b in 0..NC {
            s[a][b] = d(&c.core_d[a * NC + b]);
            scale = scale.max(l1(s[a][b]));
        }
        for j in 0..M {
            r[a][j] = fv(&c.core_f[a * M + j]);
        }
    }
    let mut dl = [zero; MAX_FIXED_LEAVES];
    let mut rows = [[zero; NC]; MAX_FIXED_LEAVES];
    let mut rhs = [[zero; M]; MAX_FIXED_LEAVES];
    for q in 0..nl {
        dl[q] = d(&c.leaf_diag[q]);
        scale = scale.max(l1(dl[q]));
        for b in 0..NC {
            rows[q][b] = d(&c.leaf_core[q * NC + b]);
            scale = scale.max(l1(rows[q][b]));
        }
        for j in 0..M {
            rhs[q][j] = fv(&c.leaf_f[q * M + j]);
        }
    }
    let tiny = 1e-10 * scale;
    if dl[..nl].iter().any(|&x| l1(x) <= tiny) {
        return false;
    }
    // Eliminate the leaves (D is symmetric: a leaf's row to the core is its column too).
    for q in 0..nl {
        let inv = C64::new(1.0, 0.0) / dl[q];
        for a in 0..NC {
            let f = rows[q][a] * inv;
            for b in 0..NC {
                s[a][b] -= f * rows[q][b];
            }
            for j in 0..M {
                r[a][j] -= f * rhs[q][j];
            }
        }
    }
    // LU with partial pivoting of the core, all right-hand sides at once.
    for k in 0..NC {
        let mut p = k;
        for i in k + 1..NC {
            if l1(s[i][k]) > l1(s[p][k]) {
                p = i;
            }
        }
        if l1(s[p][k]) <= tiny {
            return false;
        }
        s.swap(k, p);
        r.swap(k, p);
        let inv = C64::new(1.0, 0.0) / s[k][k];
        for i in k + 1..NC {
            let f = s[i][k] * inv;
            for j in k + 1..NC {
                let t = s[k][j];
                s[i][j] -= f * t;
            }
            for j in 0..M {
                let t = r[k][j];
                r[i][j] -= f * t;
            }
        }
    }
    for k in (0..NC).rev() {
        let inv = C64::new(1.0, 0.0) / s[k][k];
        for j in 0..M {
            let mut v = r[k][j];
            for t in k + 1..NC {
                v -= s[k][t] * r[t][j];
            }
            r[k][j] = v * inv;
        }
    }
    for (a, &i) in c.core.iter().enumerate() {
        out[i * M..(i + 1) * M].copy_from_slice(&r[a]);
    }
    for q in 0..nl {
        let inv = C64::new(1.0, 0.0) / dl[q];
        let l = c.leaves[q];
        for j in 0..M {
            let mut v = rhs[q][j];
            for a in 0..NC {
                v -= rows[q][a] * r[a][j];
            }
            out[l * M + j] = v * inv;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Formulation, FullCar};

    /// `‖D X − F‖ / (‖D‖·‖X‖ + ‖F‖)` in the max norm, from the matrices directly.
    fn residual(s: &DynamicStiffnessSolver, omega: f64, x: &[C64]) -> f64 {
        let (n, m) = (s.n, s.m);
        let (mut worst, mut dmax, mut xmax, mut fmax) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
        for i in 0..n {
            for j in 0..m {
                let mut acc = -s.rhs_entry(omega, i, j);
                fmax = fmax.max(acc.norm());
                for k in 0..n {
                    let d = s.dyn_entry(omega, i, k);
                    dmax = dmax.max(d.norm());
                    acc += d * x[k * m + j];
                }
                worst = worst.max(acc.norm());
            }
        }
        for v in x {
            xmax = xmax.max(v.norm());
        }
        worst / (dmax * xmax + fmax)
    }

    /// The three solve paths (fixed-size condensation, general condensation, faer's full LU)
    /// give the same X, and X solves D X = F to rounding, for eccentric batteries, with and
    /// without tyre damping, from 0.01 to 200 Hz.
    #[test]
    fn solve_paths_agree_and_solve_the_system() {
        let mut damped = FullCar::paper_ev();
        damped.tyre_damping_n_s_per_m = [150.0, 220.0, 90.0, 300.0];
        for car in [
            FullCar::paper_ev().with_battery_at(0.3, -0.2),
            FullCar::paper_ev().with_battery_at(-0.6, 0.0),
            damped.with_battery_at(0.45, 0.3),
        ] {
            let model = car.linear_model(Formulation::Consistent).unwrap();
            let mut s = DynamicStiffnessSolver::new(
                &model.mass,
                &model.damping,
                &model.stiffness,
                &model.input_stiffness,
                &model.input_damping,
            );
            let (n, m) = (s.n, s.m);
            let mut c = s.condensation.take().expect("the full car condenses");
            assert_eq!((c.core.len(), c.leaves.len(), m), (3, 4, 4));
            for k in 0..60 {
                let omega = 2.0 * std::f64::consts::PI * 0.01 * 20000f64.powf(k as f64 / 59.0);
                let mut fixed = vec![C64::new(0.0, 0.0); n * m];
                let mut general = fixed.clone();
                let mut full = fixed.clone();
                assert!(condensed_fixed::<3, 4>(&c, omega, &mut fixed));
                assert!(s.condensed(&mut c, omega, &mut general));
                s.solve_full(omega, &mut full).unwrap();
                let scale = full.iter().fold(0.0_f64, |a, v| a.max(v.norm()));
                for i in 0..n * m {
                    assert!((fixed[i] - full[i]).norm() <= 1e-11 * scale, "ω = {omega}");
                    assert!(
                        (general[i] - full[i]).norm() <= 1e-11 * scale,
                        "ω = {omega}"
                    );
                }
                assert!(residual(&s, omega, &fixed) < 1e-13, "ω = {omega}");
            }
        }
    }
}
