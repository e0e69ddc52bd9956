//! Spectral damage rates: narrow-band, Dirlik, Tovo–Benasciutti.

use super::moments::FatigueMoments;
use super::sn::SnCurve;
use crate::error::{Error, Result};
use puruspe::ln_gamma;

/// A spectral method of fatigue damage (see the [module docs](super) for the formulas).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Narrow-band (Bendat 1964; Miles 1954): ranges Rayleigh, one cycle per zero up-crossing.
    NarrowBand,
    /// Dirlik (1985): an exponential and two Rayleigh densities fitted to rainflow ranges.
    Dirlik,
    /// Benasciutti & Tovo (2005): narrow-band and range-count damage weighted by `b` from α1
    /// and α2.
    TovoBenasciutti,
    /// Benasciutti & Tovo (2006): the same combination with `b` from α0.75 and α2.
    #[serde(rename = "tovo-benasciutti-alpha075")]
    TovoBenasciuttiAlpha075,
}

impl Method {
    /// Every method, in the order of files.
    pub const ALL: [Method; 4] = [
        Method::NarrowBand,
        Method::Dirlik,
        Method::TovoBenasciutti,
        Method::TovoBenasciuttiAlpha075,
    ];

    /// The name used in files and study files (`narrow-band`, `dirlik`, `tovo-benasciutti`,
    /// `tovo-benasciutti-alpha075`).
    pub fn name(self) -> &'static str {
        match self {
            Method::NarrowBand => "narrow-band",
            Method::Dirlik => "dirlik",
            Method::TovoBenasciutti => "tovo-benasciutti",
            Method::TovoBenasciuttiAlpha075 => "tovo-benasciutti-alpha075",
        }
    }

    /// The method of a name of [`Method::name`].
    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

/// Below this `1 − α2` the process is narrow-band to rounding: Dirlik's and Tovo–Benasciutti's
/// parameters become 0/0 there, and both equal the narrow-band damage in the limit.
pub const NARROW_BAND_LIMIT: f64 = 1e-9;

/// The damage rate (1/s) of a zero-mean stationary Gaussian process with spectral moments
/// `m` under the S–N curve `sn` (ranges in the process's unit), by `method`.
///
/// A zero PSD (or one with no up-crossings) does no damage: the rate is 0.
///
/// # Errors
///
/// [`Error::InvalidParameter`] (`psd`) for moments that are negative or not finite, or a rate
/// that is not a finite number (a PSD so large that `σ^k` overflows).
pub fn damage_rate(m: &FatigueMoments, sn: &SnCurve, method: Method) -> Result<f64> {
    for (name, v) in [
        ("m0", m.m0),
        ("m0.75", m.m0_75),
        ("m1", m.m1),
        ("m1.5", m.m1_5),
        ("m2", m.m2),
        ("m4", m.m4),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(Error::invalid(
                "psd",
                format!("the spectral moment {name} is {v}: it must be finite and not negative"),
            ));
        }
    }
    let nb = narrow_band(m, sn);
    let alpha2 = m.alpha2();
    let narrow = 1.0 - alpha2 < NARROW_BAND_LIMIT;
    let d = match method {
        Method::NarrowBand => nb,
        _ if nb == 0.0 => 0.0,
        _ if narrow => nb,
        Method::Dirlik => dirlik(m, sn)?,
        Method::TovoBenasciutti => {
            let (a1, a2) = (m.alpha1(), alpha2);
            let b = (a1 - a2)
                * (1.112 * (1.0 + a1 * a2 - (a1 + a2)) * (2.11 * a2).exp() + (a1 - a2))
                / ((a2 - 1.0) * (a2 - 1.0));
            tovo_benasciutti(nb, b, a2, sn.k())
        }
        Method::TovoBenasciuttiAlpha075 => {
            let (a075, a2) = (m.alpha075(), alpha2);
            let b = (a075 * a075 - a2 * a2) / (1.0 - a2 * a2);
            tovo_benasciutti(nb, b, a2, sn.k())
        }
    };
    if d.is_finite() {
        Ok(d)
    } else {
        Err(Error::invalid(
            "psd",
            format!(
                "the {} damage rate is not a finite number: the PSD is too large for the S–N \
                 exponent k = {} (σ^k overflows)",
                method.name(),
                sn.k()
            ),
        ))
    }
}

/// The life in seconds at damage rate `rate` (1/s): `1/rate`, infinite for no damage.
pub fn life_s(rate: f64) -> f64 {
    if rate > 0.0 {
        1.0 / rate
    } else {
        f64::INFINITY
    }
}

/// `ν0+·(2√(2 m0))^k·Γ(1 + k/2)/C`, evaluated in logarithms.
fn narrow_band(m: &FatigueMoments, sn: &SnCurve) -> f64 {
    let nu0 = m.zero_upcrossing_hz();
    if m.m0 <= 0.0 || nu0 <= 0.0 {
        return 0.0;
    }
    let k = sn.k();
    (nu0.ln() + k * (2.0 * (2.0 * m.m0).sqrt()).ln() + ln_gamma(1.0 + 0.5 * k) - sn.c().ln()).exp()
}

/// `[b + (1 − b)·α2^(k−1)]·D_NB` with `b` clamped to [0, 1].
fn tovo_benasciutti(nb: f64, b: f64, alpha2: f64, k: f64) -> f64 {
    let b = if b.is_nan() { 1.0 } else { b.clamp(0.0, 1.0) };
    (b + (1.0 - b) * alpha2.powf(k - 1.0)) * nb
}

/// Dirlik's damage rate, `νp/C·(2√m0)^k·[D1·Q^k·Γ(1+k) + 2^(k/2)·Γ(1+k/2)·(D2·|R|^k + D3)]`,
/// each term evaluated in logarithms.
fn dirlik(m: &FatigueMoments, sn: &SnCurve) -> Result<f64> {
    let k = sn.k();
    let nup = m.peak_rate_hz();
    let gamma = m.alpha2();
    let xm = m.m1 / m.m0 * (m.m2 / m.m4).sqrt();
    let d1 = 2.0 * (xm - gamma * gamma) / (1.0 + gamma * gamma);
    let r = (gamma - xm - d1 * d1) / (1.0 - gamma - d1 + d1 * d1);
    let d2 = (1.0 - gamma - d1 + d1 * d1) / (1.0 - r);
    let d3 = 1.0 - d1 - d2;
    let q = 1.25 * (gamma - d3 - d2 * r) / d1;
    let ln_base = nup.ln() + k * (2.0 * m.m0.sqrt()).ln() - sn.c().ln();
    let ln_rayleigh = 0.5 * k * std::f64::consts::LN_2 + ln_gamma(1.0 + 0.5 * k);
    let exponential = if d1 > 0.0 {
        d1 * (ln_base + k * q.abs().ln() + ln_gamma(1.0 + k)).exp()
    } else {
        0.0
    };
    let rayleigh_r = if d2 != 0.0 {
        d2 * (ln_base + ln_rayleigh + k * r.abs().ln()).exp()
    } else {
        0.0
    };
    let rayleigh_1 = d3 * (ln_base + ln_rayleigh).exp();
    let d = exponential + rayleigh_r + rayleigh_1;
    if [d1, d2, d3, q, r, d].iter().all(|v| v.is_finite()) {
        Ok(d.max(0.0))
    } else {
        Err(Error::invalid(
            "psd",
            format!(
                "Dirlik's parameters are not finite for this spectrum (α2 = {gamma}, xm = {xm}): \
                 D1 = {d1}, D2 = {d2}, D3 = {d3}, Q = {q}, R = {r}"
            ),
        ))
    }
}
