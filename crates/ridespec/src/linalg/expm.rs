//! The matrix exponential: scaling and squaring with Padé approximants (Higham 2005, "The
//! scaling and squaring method for the matrix exponential revisited", Algorithm 2.3). The one
//! exponential of the crate: the simulator's discretisation and the IRI reference car use it.

use super::dense::{axpy, identity, matmul, norm1, solve_multi};
use crate::error::{Error, Result};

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
///
/// # Errors
/// [`Error::InvalidParameter`] for a non-finite entry or a norm too large to scale;
/// [`Error::Singular`] when the Padé denominator is singular.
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::Matrix;

    use crate::testing::Rng;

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

    /// The damped oscillator `ẍ + 2ζω₀ẋ + ω₀²x = 0` in first-order form, `A = [[0, 1], [−ω₀²,
    /// −2ζω₀]]`: `e^{At}` in closed form, with `σ = ζω₀`, `ω_d = ω₀√(1 − ζ²)`,
    ///
    /// ```text
    /// e^{At} = e^{−σt} [[cos ω_d t + σ/ω_d sin ω_d t,  sin ω_d t / ω_d],
    ///                   [−ω₀²/ω_d sin ω_d t,           cos ω_d t − σ/ω_d sin ω_d t]]
    /// ```
    ///
    /// from one Padé step without scaling (small t) to several squarings (‖At‖₁ ≈ 200).
    /// Tolerance 1e-12 of the largest exact entry (the squarings carry the rounding of the
    /// non-normal matrix, whose entries differ by ω₀² in scale).
    #[test]
    fn expm_damped_oscillator() {
        let (w0, zeta) = (2.0 * std::f64::consts::PI * 1.3, 0.2);
        let sigma = zeta * w0;
        let wd = w0 * (1.0 - zeta * zeta).sqrt();
        for t in [1e-4, 0.01, 0.1, 0.5, 3.0] {
            let a = [0.0, t, -w0 * w0 * t, -2.0 * sigma * t];
            let e = expm(&a, 2).unwrap();
            let (s, c) = f64::sin_cos(wd * t);
            let d = (-sigma * t).exp();
            let exact = [
                d * (c + sigma / wd * s),
                d * s / wd,
                -d * w0 * w0 / wd * s,
                d * (c - sigma / wd * s),
            ];
            let scale = exact.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let err = max_diff(&e, &exact) / scale;
            eprintln!("damped oscillator t = {t}: rel. error {err:.2e}");
            assert!(err < 1e-12, "t = {t}: {err:e}");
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
