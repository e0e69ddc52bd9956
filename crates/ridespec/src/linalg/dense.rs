//! The crate's dense real matrix and complex scalar, the faer-backed solves and eigen-analysis
//! on them, and small kernels on square row-major slices.

use crate::cpu::SettleSimd;
use crate::error::{Error, Result};
use faer::Mat;

/// Complex double, the crate's one complex type.
pub type C64 = num_complex::Complex<f64>;

/// A small dense real matrix, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    pub(super) rows: usize,
    pub(super) cols: usize,
    pub(super) data: Vec<f64>,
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
    ///
    /// # Panics
    /// When the inner dimensions differ.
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
    ///
    /// # Panics
    /// When `x` does not have one entry per column.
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
    ///
    /// # Errors
    /// [`Error::Singular`] (with `what` and `hint`) when `A` is numerically singular.
    ///
    /// # Panics
    /// When `A` is not square or `b` has the wrong length.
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
    ///
    /// # Errors
    /// [`Error::Singular`] (with `what` and `hint`) when the matrix is numerically singular.
    ///
    /// # Panics
    /// When the matrix is not square.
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

/// A copy in faer's layout.
pub(super) fn to_faer(m: &Matrix) -> Mat<f64> {
    Mat::from_fn(m.rows, m.cols, |i, j| m[(i, j)])
}

/// Eigenvalues and right eigenvectors of a real square matrix: `A v = λ v`.
///
/// Returns `(λ, V)` where column `k` of `V` (as `V[k]`, a vector of length n) belongs to `λ[k]`.
///
/// # Errors
/// [`Error::NoConvergence`] when the decomposition does not converge.
pub(crate) fn eigen(a: &Matrix) -> Result<(Vec<C64>, Vec<Vec<C64>>)> {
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

// Kernels on square row-major slices, for code that works on flat buffers (the matrix
// exponential).

/// Solves `P X = Q` (`n × n`, row-major) by Gaussian elimination with partial pivoting.
///
/// # Errors
/// [`Error::Singular`] on a zero or non-finite pivot.
pub(crate) fn solve_multi(mut p: Vec<f64>, mut q: Vec<f64>, n: usize) -> Result<Vec<f64>> {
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

/// The `n × n` identity, row-major.
pub(crate) fn identity(n: usize) -> Vec<f64> {
    let mut m = vec![0.0; n * n];
    for i in 0..n {
        m[i * n + i] = 1.0;
    }
    m
}

/// The 1-norm (largest column sum of |entries|) of a row-major `n × n` matrix.
pub(crate) fn norm1(a: &[f64], n: usize) -> f64 {
    (0..n)
        .map(|j| (0..n).map(|i| a[i * n + j].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// `A·B` for row-major `n × n` matrices.
pub(crate) fn matmul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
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

/// `y += α·x`.
pub(crate) fn axpy(y: &mut [f64], alpha: f64, x: &[f64]) {
    for (y, &x) in y.iter_mut().zip(x) {
        *y += alpha * x;
    }
}
