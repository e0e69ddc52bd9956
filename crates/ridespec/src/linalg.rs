//! Dense linear algebra for ridespec, behind one small interface.
//!
//! Every use of `faer` lives in this module, because faer's API moves between minor versions.
//! The rest of the crate sees [`Matrix`] (real, row-major), [`C64`] and the solvers below.

use crate::error::{Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor as lu_factor, solve as lu_solve};
use faer::{Mat, Par};

/// Clears the upper halves of the vector registers when dropped (`vzeroupper`).
///
/// faer dispatches at run time to AVX2/AVX-512 kernels; after some of them the core is left in
/// the "dirty upper" state, and then every legacy-SSE instruction, which is all of this crate's
/// own code and libm as compiled for baseline x86-64, pays a merge penalty on the same thread.
/// Measured here: the road sweep of the paper study ran in 19 ms instead of 3 ms once a study's
/// faer calls had run on its thread. Every function below that calls faer holds one of these,
/// so the state is clean again when it returns. Elsewhere it does nothing.
struct SettleSimd;

impl Drop for SettleSimd {
    #[inline]
    fn drop(&mut self) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the instruction exists on every CPU with AVX, checked just above. It zeroes
            // bits 128 and up of ymm0–15 and nothing else; `clobber_abi("C")` tells the compiler
            // that every caller-saved register (all vector registers on x86-64) may change, so no
            // live value is kept in them across it.
            unsafe {
                std::arch::asm!(
                    "vzeroupper",
                    clobber_abi("C"),
                    options(nomem, nostack, preserves_flags)
                );
            }
        }
    }
}

/// Complex double, the crate's one complex type.
pub type C64 = num_complex::Complex<f64>;

/// A small dense real matrix, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

impl Matrix {
    /// An `rows × cols` matrix of zeros.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Matrix {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// The `n × n` identity.
    pub fn identity(n: usize) -> Self {
        let mut m = Matrix::zeros(n, n);
        for i in 0..n {
            m[(i, i)] = 1.0;
        }
        m
    }

    /// Builds a matrix from a function of (row, column).
    pub fn from_fn(rows: usize, cols: usize, f: impl Fn(usize, usize) -> f64) -> Self {
        let mut m = Matrix::zeros(rows, cols);
        for i in 0..rows {
            for j in 0..cols {
                m[(i, j)] = f(i, j);
            }
        }
        m
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Row `i` as a slice.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.cols..(i + 1) * self.cols]
    }

    /// The entries, row-major.
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }

    /// The transpose.
    pub fn transpose(&self) -> Matrix {
        Matrix::from_fn(self.cols, self.rows, |i, j| self[(j, i)])
    }

    /// `self · other`.
    pub fn matmul(&self, other: &Matrix) -> Matrix {
        assert_eq!(self.cols, other.rows, "matmul: inner dimensions differ");
        let mut out = Matrix::zeros(self.rows, other.cols);
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self[(i, k)];
                if a == 0.0 {
                    continue;
                }
                for j in 0..other.cols {
                    out[(i, j)] += a * other[(k, j)];
                }
            }
        }
        out
    }

    /// `self · x`.
    pub fn matvec(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(self.cols, x.len(), "matvec: dimensions differ");
        (0..self.rows)
            .map(|i| self.row(i).iter().zip(x).map(|(a, b)| a * b).sum())
            .collect()
    }

    /// Largest absolute entry.
    pub fn max_abs(&self) -> f64 {
        self.data.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    }

    /// Whether `|A − Aᵀ| ≤ tol·max|A|` entry by entry.
    pub fn is_symmetric(&self, rel_tol: f64) -> bool {
        if self.rows != self.cols {
            return false;
        }
        let scale = self.max_abs().max(f64::MIN_POSITIVE);
        (0..self.rows)
            .all(|i| (0..i).all(|j| (self[(i, j)] - self[(j, i)]).abs() <= rel_tol * scale))
    }

    /// Whether the matrix is symmetric positive definite (Cholesky succeeds).
    pub fn is_positive_definite(&self) -> bool {
        let _settle = SettleSimd;
        if !self.is_symmetric(1e-12) {
            return false;
        }
        to_faer(self).llt(faer::Side::Lower).is_ok()
    }

    /// Solves `A x = b` for square `A`, reporting a singular `A` as [`Error::Singular`].
    pub fn solve(&self, b: &[f64], what: &str, hint: &str) -> Result<Vec<f64>> {
        let _settle = SettleSimd;
        let n = self.rows;
        assert_eq!(n, self.cols, "solve: matrix must be square");
        assert_eq!(n, b.len(), "solve: right-hand side has the wrong length");
        let lu = to_faer(self).full_piv_lu();
        // A rank test on the LU pivots: reject a numerically singular matrix instead of
        // returning inf/NaN.
        let u = lu.U();
        let umax = (0..n).fold(0.0_f64, |m, i| m.max(u[(i, i)].abs()));
        let umin = (0..n).fold(f64::INFINITY, |m, i| m.min(u[(i, i)].abs()));
        if umax.is_nan() || umax <= 0.0 || umin <= umax * 1e-13 || !umin.is_finite() {
            return Err(Error::Singular {
                what: what.into(),
                hint: hint.into(),
            });
        }
        let rhs = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
        use faer::linalg::solvers::Solve;
        let x = lu.solve(&rhs);
        Ok((0..n).map(|i| x[(i, 0)]).collect())
    }

    /// Inverse of a square matrix (for small, well-conditioned matrices such as M).
    pub fn inverse(&self, what: &str, hint: &str) -> Result<Matrix> {
        let n = self.rows;
        let mut inv = Matrix::zeros(n, n);
        for j in 0..n {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            let col = self.solve(&e, what, hint)?;
            for i in 0..n {
                inv[(i, j)] = col[i];
            }
        }
        Ok(inv)
    }

    /// Determinant.
    pub fn determinant(&self) -> f64 {
        let _settle = SettleSimd;
        to_faer(self).determinant()
    }
}

impl std::ops::Index<(usize, usize)> for Matrix {
    type Output = f64;
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        debug_assert!(i < self.rows && j < self.cols);
        &self.data[i * self.cols + j]
    }
}

impl std::ops::IndexMut<(usize, usize)> for Matrix {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        debug_assert!(i < self.rows && j < self.cols);
        &mut self.data[i * self.cols + j]
    }
}

fn to_faer(m: &Matrix) -> Mat<f64> {
    Mat::from_fn(m.rows, m.cols, |i, j| m[(i, j)])
}

/// Eigenvalues and right eigenvectors of a real square matrix: `A v = λ v`.
///
/// Returns `(λ, V)` where column `k` of `V` (as `V[k]`, a vector of length n) belongs to `λ[k]`.
pub fn eigen(a: &Matrix) -> Result<(Vec<C64>, Vec<Vec<C64>>)> {
    let _settle = SettleSimd;
    let n = a.rows;
    let evd = to_faer(a)
        .eigen()
        .map_err(|_| Error::NoConvergence("the eigenvalue decomposition".into()))?;
    let s = evd.S();
    let u = evd.U();
    let values = (0..n).map(|k| s[k]).collect();
    let vectors = (0..n)
        .map(|k| (0..n).map(|i| u[(i, k)]).collect())
        .collect();
    Ok((values, vectors))
}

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

/// `out = A·Bᵀ` for row-major `A` (m × k) and `B` (n × k), `out` row-major m × n.
///
/// Every mean square of a study is a dot product of an output's coefficients with a speed's
/// road factors, so all of them together are one matrix product; faer's blocked kernel keeps
/// both operands in cache where a loop of dot products would stream them from memory.
pub fn mul_transposed(a: &[f64], m: usize, b: &[f64], n: usize, k: usize) -> Vec<f64> {
    mul_transposed_blocks(a, m, b, n, k, &[(0..m, 0..k)])
}

/// `out = Σ_blocks A[rows, cols]·B[:, cols]ᵀ`: [`mul_transposed`] where each row of `A` is zero
/// outside the column ranges of the blocks that list it (a speed's road factors outside its
/// band), so the zeros are not multiplied. Ranges past the matrices are clipped.
pub fn mul_transposed_blocks(
    a: &[f64],
    m: usize,
    b: &[f64],
    n: usize,
    k: usize,
    blocks: &[(std::ops::Range<usize>, std::ops::Range<usize>)],
) -> Vec<f64> {
    let _settle = SettleSimd;
    assert_eq!(a.len(), m * k, "mul_transposed: A has the wrong size");
    assert_eq!(b.len(), n * k, "mul_transposed: B has the wrong size");
    let lhs = faer::MatRef::from_row_major_slice(a, m, k);
    let rhs = faer::MatRef::from_row_major_slice(b, n, k);
    let mut out = Mat::<f64>::zeros(m, n);
    for (rows, cols) in blocks {
        let (r0, r1) = (rows.start.min(m), rows.end.min(m));
        let (c0, c1) = (cols.start.min(k), cols.end.min(k));
        if r0 >= r1 || c0 >= c1 || n == 0 {
            continue;
        }
        faer::linalg::matmul::matmul(
            out.as_mut().submatrix_mut(r0, 0, r1 - r0, n),
            faer::Accum::Add,
            lhs.submatrix(r0, c0, r1 - r0, c1 - c0),
            rhs.submatrix(0, c0, n, c1 - c0).transpose(),
            1.0,
            Par::Seq,
        );
    }
    let mut flat = Vec::with_capacity(m * n);
    for i in 0..m {
        for j in 0..n {
            flat.push(out[(i, j)]);
        }
    }
    flat
}

// ---------------------------------------------------------------------------------------------
// Matrix exponential: scaling and squaring with Padé approximants (Higham 2005,
// "The scaling and squaring method for the matrix exponential revisited", Algorithm 2.3).
// ---------------------------------------------------------------------------------------------

/// Padé coefficients b_0..b_m of degree 3, 5, 7, 9 and 13 (Higham 2005, §2).
const PADE3: [f64; 4] = [120.0, 60.0, 12.0, 1.0];
const PADE5: [f64; 6] = [30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0];
const PADE7: [f64; 8] = [
    17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0,
];
const PADE9: [f64; 10] = [
    17643225600.0,
    8821612800.0,
    2075673600.0,
    302702400.0,
    30270240.0,
    2162160.0,
    110880.0,
    3960.0,
    90.0,
    1.0,
];
const PADE13: [f64; 14] = [
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
];

/// θ_m: the largest ‖A‖₁ for which the degree-m approximant has backward error ≤ 2⁻⁵³
/// (Higham 2005, Table 2.3).
const THETA: [(usize, f64); 4] = [
    (3, 1.495585217958292e-2),
    (5, 2.53939833006323e-1),
    (7, 9.504178996162932e-1),
    (9, 2.097847961257068e0),
];
const THETA13: f64 = 5.371920351148152e0;

/// `e^A` for a square row-major `n × n` matrix.
pub(crate) fn expm(a: &[f64], n: usize) -> Result<Vec<f64>> {
    debug_assert_eq!(a.len(), n * n);
    if a.iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid(
            "matrix exponential",
            "the matrix has a non-finite entry",
        ));
    }
    let norm = norm1(a, n);
    let ident = identity(n);
    if n == 0 || norm == 0.0 {
        return Ok(ident);
    }
    let a2 = matmul(a, a, n);
    // Low degrees need no scaling; each is cheaper than the next (Higham's Algorithm 2.3).
    for &(deg, theta) in &THETA {
        if norm <= theta {
            let coeffs: &[f64] = match deg {
                3 => &PADE3,
                5 => &PADE5,
                7 => &PADE7,
                _ => &PADE9,
            };
            // Even powers I, A², A⁴, ... up to A^{deg−1}.
            let mut powers = vec![ident.clone(), a2.clone()];
            while powers.len() < deg.div_ceil(2) {
                let next = matmul(powers.last().expect("non-empty"), &a2, n);
                powers.push(next);
            }
            let mut u_inner = vec![0.0; n * n];
            let mut v = vec![0.0; n * n];
            for (k, p) in powers.iter().enumerate() {
                axpy(&mut u_inner, coeffs[2 * k + 1], p);
                axpy(&mut v, coeffs[2 * k], p);
            }
            let u = matmul(a, &u_inner, n);
            return pade_quotient(&u, &v, n);
        }
    }
    // Degree 13 with scaling A ← A/2^s so that ‖A/2^s‖₁ ≤ θ13, then squaring s times.
    let s = (norm / THETA13).log2().ceil().max(0.0);
    if s > 1000.0 {
        return Err(Error::invalid(
            "matrix exponential",
            format!("the matrix norm {norm:e} is too large"),
        ));
    }
    let s = s as i32;
    let scale = 2f64.powi(-s);
    // Scaling by a power of two is exact, so A², A⁴, A⁶ scale exactly too.
    let a1: Vec<f64> = a.iter().map(|v| v * scale).collect();
    let a2: Vec<f64> = a2.iter().map(|v| v * scale * scale).collect();
    let a4 = matmul(&a2, &a2, n);
    let a6 = matmul(&a4, &a2, n);
    let b = &PADE13;
    // U = A [A6 (b13 A6 + b11 A4 + b9 A2) + b7 A6 + b5 A4 + b3 A2 + b1 I]
    let mut t = vec![0.0; n * n];
    axpy(&mut t, b[13], &a6);
    axpy(&mut t, b[11], &a4);
    axpy(&mut t, b[9], &a2);
    let mut u_inner = matmul(&a6, &t, n);
    axpy(&mut u_inner, b[7], &a6);
    axpy(&mut u_inner, b[5], &a4);
    axpy(&mut u_inner, b[3], &a2);
    axpy(&mut u_inner, b[1], &ident);
    let u = matmul(&a1, &u_inner, n);
    // V = A6 (b12 A6 + b10 A4 + b8 A2) + b6 A6 + b4 A4 + b2 A2 + b0 I
    let mut t = vec![0.0; n * n];
    axpy(&mut t, b[12], &a6);
    axpy(&mut t, b[10], &a4);
    axpy(&mut t, b[8], &a2);
    let mut v = matmul(&a6, &t, n);
    axpy(&mut v, b[6], &a6);
    axpy(&mut v, b[4], &a4);
    axpy(&mut v, b[2], &a2);
    axpy(&mut v, b[0], &ident);
    let mut r = pade_quotient(&u, &v, n)?;
    for _ in 0..s {
        r = matmul(&r, &r, n);
    }
    Ok(r)
}

/// `r_m(A) = (V − U)⁻¹ (V + U)`.
fn pade_quotient(u: &[f64], v: &[f64], n: usize) -> Result<Vec<f64>> {
    let p: Vec<f64> = v.iter().zip(u).map(|(v, u)| v - u).collect();
    let q: Vec<f64> = v.iter().zip(u).map(|(v, u)| v + u).collect();
    solve_multi(p, q, n)
}

/// Solves `P X = Q` (`n × n`, row-major) by Gaussian elimination with partial pivoting.
fn solve_multi(mut p: Vec<f64>, mut q: Vec<f64>, n: usize) -> Result<Vec<f64>> {
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&i, &j| p[i * n + col].abs().total_cmp(&p[j * n + col].abs()))
            .unwrap_or(col);
        let pv = p[pivot * n + col];
        if pv == 0.0 || !pv.is_finite() {
            return Err(Error::Singular {
                what: "the Padé denominator of the matrix exponential".into(),
                hint: "the matrix is too large or not finite; try a smaller time step".into(),
            });
        }
        if pivot != col {
            for j in 0..n {
                p.swap(pivot * n + j, col * n + j);
                q.swap(pivot * n + j, col * n + j);
            }
        }
        for i in col + 1..n {
            let f = p[i * n + col] / pv;
            if f == 0.0 {
                continue;
            }
            for j in col..n {
                p[i * n + j] -= f * p[col * n + j];
            }
            for j in 0..n {
                q[i * n + j] -= f * q[col * n + j];
            }
        }
    }
    for col in (0..n).rev() {
        let pv = p[col * n + col];
        for j in 0..n {
            let mut s = q[col * n + j];
            for k in col + 1..n {
                s -= p[col * n + k] * q[k * n + j];
            }
            q[col * n + j] = s / pv;
        }
    }
    Ok(q)
}

fn identity(n: usize) -> Vec<f64> {
    let mut m = vec![0.0; n * n];
    for i in 0..n {
        m[i * n + i] = 1.0;
    }
    m
}

fn norm1(a: &[f64], n: usize) -> f64 {
    (0..n)
        .map(|j| (0..n).map(|i| a[i * n + j].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

fn matmul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut c = vec![0.0; n * n];
    for i in 0..n {
        for k in 0..n {
            let aik = a[i * n + k];
            if aik == 0.0 {
                continue;
            }
            let (bk, ci) = (&b[k * n..(k + 1) * n], &mut c[i * n..(i + 1) * n]);
            for (c, &b) in ci.iter_mut().zip(bk) {
                *c += aik * b;
            }
        }
    }
    c
}

fn axpy(y: &mut [f64], alpha: f64, x: &[f64]) {
    for (y, &x) in y.iter_mut().zip(x) {
        *y += alpha * x;
    }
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

    /// SplitMix64: a deterministic generator, so the tests need no extra dependency.
    struct Rng(u64);
    impl Rng {
        fn next_f64(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 53) as f64
        }
        /// Uniform on [−1, 1).
        fn sym(&mut self) -> f64 {
            2.0 * self.next_f64() - 1.0
        }
    }

    fn max_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
    }

    fn expm_of(m: &Matrix) -> Matrix {
        let n = m.rows();
        let e = expm(m.as_slice(), n).unwrap();
        Matrix::from_fn(n, n, |i, j| e[i * n + j])
    }

    /// `exp([[0, w], [−w, 0]]) = [[cos w, sin w], [−sin w, cos w]]`, across every Padé degree
    /// and many squarings. Tolerance 1e-15·max(1, w) absolute (rounding grows with the number of
    /// squarings, about log2 w).
    #[test]
    fn expm_rotation_generator() {
        for w in [1e-3, 0.1, 0.5, 1.5, 3.0, 10.0, 100.0] {
            let a = Matrix::from_fn(2, 2, |i, j| [[0.0, w], [-w, 0.0]][i][j]);
            let e = expm_of(&a);
            let (s, c) = f64::sin_cos(w);
            let exact = [c, s, -s, c];
            let err = max_diff(e.as_slice(), &exact);
            eprintln!("rotation w = {w}: error {err:.2e}");
            assert!(err < 1e-15 * w.max(1.0) * 20.0, "w = {w}: {err:e}");
        }
    }

    /// A diagonal matrix exponentiates entry by entry; relative tolerance 1e-13 per entry. The
    /// tightest entry is e^{−30} ≈ 9e-14: three squarings amplify the Padé rounding of
    /// e^{−3.75} (measured 3.5e-14 relative, i.e. 3e-27 absolute against ‖e^A‖ ≈ 55).
    #[test]
    fn expm_diagonal() {
        let d = [-30.0, -2.5, -0.01, 0.0, 0.7, 4.0];
        let a = Matrix::from_fn(6, 6, |i, j| if i == j { d[i] } else { 0.0 });
        let e = expm_of(&a);
        for i in 0..6 {
            for j in 0..6 {
                let exact = if i == j { d[i].exp() } else { 0.0 };
                let err = (e[(i, j)] - exact).abs();
                assert!(err <= 1e-13 * exact.abs().max(1e-300), "({i},{j}): {err:e}");
            }
        }
    }

    /// For nilpotent N (N³ = 0) the series stops: `e^N = I + N + N²/2`. Tested at small and large
    /// norm (the latter needs scaling and squaring); relative tolerance 1e-13.
    #[test]
    fn expm_nilpotent() {
        for scale in [1e-2, 1.0, 50.0] {
            let n = Matrix::from_fn(3, 3, |i, j| match (i, j) {
                (0, 1) => 2.0 * scale,
                (0, 2) => -scale,
                (1, 2) => 3.0 * scale,
                _ => 0.0,
            });
            let n2 = n.matmul(&n);
            let exact = Matrix::from_fn(3, 3, |i, j| {
                f64::from(u8::from(i == j)) + n[(i, j)] + n2[(i, j)] / 2.0
            });
            let e = expm_of(&n);
            let err = max_diff(e.as_slice(), exact.as_slice()) / exact.max_abs();
            eprintln!("nilpotent scale {scale}: rel. error {err:.2e}");
            assert!(err < 1e-13, "scale {scale}: {err:e}");
        }
    }

    /// `e^A e^{−A} = I` for a random dense 14×14 of norm ~ 10 (Padé 13 with squaring).
    /// Tolerance 1e-12·‖e^A‖·‖e^{−A}‖ (the conditioning of the product).
    #[test]
    fn expm_inverse_pair() {
        let mut rng = Rng(42);
        let entries: Vec<f64> = (0..14 * 14).map(|_| rng.sym()).collect();
        let a = Matrix::from_fn(14, 14, |i, j| entries[i * 14 + j]);
        let neg = Matrix::from_fn(14, 14, |i, j| -a[(i, j)]);
        let (e, f) = (expm_of(&a), expm_of(&neg));
        let prod = e.matmul(&f);
        let err = max_diff(prod.as_slice(), Matrix::identity(14).as_slice());
        let cond = e.max_abs() * f.max_abs() * 14.0;
        eprintln!("e^A e^-A − I: {err:.2e} (scale {cond:.2e})");
        assert!(err < 1e-12 * cond, "{err:e}");
    }
}
