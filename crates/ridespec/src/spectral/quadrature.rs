//! The quadrature of a PSD on a grid: `∫ G df ≈ Σ_k w_k G(f_k)`.

/// Trapezoidal quadrature weights on a grid, restricted to the points inside `band_hz`
/// (inclusive): `∫ G df ≈ Σ_k w_k G(f_k)` over the sub-grid of points in the band (paper Eq. 20).
pub fn trapezoid_weights(freqs_hz: &[f64], band_hz: Option<(f64, f64)>) -> Vec<f64> {
    let (lo, hi) = band_hz.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    let inside: Vec<usize> = (0..freqs_hz.len())
        .filter(|&k| freqs_hz[k] >= lo && freqs_hz[k] <= hi)
        .collect();
    let mut w = vec![0.0; freqs_hz.len()];
    for pair in inside.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let half = 0.5 * (freqs_hz[b] - freqs_hz[a]);
        w[a] += half;
        w[b] += half;
    }
    w
}

/// `√(Σ_k w_k G_k)` for a PSD sampled on a grid, with weights from [`trapezoid_weights`].
pub fn rms(psd: &[f64], weights: &[f64]) -> f64 {
    psd.iter()
        .zip(weights)
        .map(|(g, w)| g * w)
        .sum::<f64>()
        .max(0.0)
        .sqrt()
}
