//! Blocked products `A·Bᵀ` through faer's matrix-multiply kernel.

use crate::cpu::SettleSimd;
use faer::{Mat, Par};

/// `out = Σ_blocks A[rows, cols]·B[:, cols]ᵀ` for row-major `A` (m × k) and `B` (n × k), `out`
/// row-major m × n, where each row of `A` is zero outside the column ranges of the blocks that
/// list it (a speed's road factors outside its band), so the zeros are not multiplied. Ranges
/// past the matrices are clipped.
///
/// Every mean square of a study is a dot product of an output's coefficients with a speed's
/// road factors, so all of them together are one matrix product; faer's blocked kernel keeps
/// both operands in cache where a loop of dot products would stream them from memory.
///
/// # Panics
/// When `a` is not `m × k` or `b` not `n × k`.
pub(crate) fn mul_transposed_blocks(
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
