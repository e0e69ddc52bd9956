//! Left/right coherence `ρ(n) = G_LR(n)/√(G_LL·G_RR)` (docs/conventions.md#coherence).
//!
//! Isotropic road (Kamash & Robson), exact for a power law of waviness w and track spacing B:
//!
//! ```text
//! ρ(n) = (2/Γ(w/2))·(κ/2)^(w/2)·K_{w/2}(κ),   κ = 2π·n·B
//! ```
//!
//! which is `κ·K₁(κ)` for w = 2 and `(1+κ)·e^−κ` for w = 3. K_ν is the modified Bessel function
//! of the second kind, from the `puruspe` crate.

use crate::error::{self, Error, Result};
use crate::linalg::C64;

/// A coherence model.
#[derive(Debug, Clone, PartialEq)]
pub enum Coherence {
    /// ρ = 0.
    Independent,
    /// ρ = 1: both tracks are the same profile.
    Identical,
    /// A constant real ρ in [−1, 1].
    Constant(f64),
    /// The isotropic road of waviness w with the tracks B apart.
    Isotropic {
        /// Track spacing B, m.
        track_spacing_m: f64,
        /// Waviness w of the underlying power law.
        waviness: f64,
    },
    /// A complex table ρ(n), interpolated linearly; outside its range the end values hold.
    Table {
        /// Spatial frequencies, cycles/m, strictly increasing.
        n_cpm: Vec<f64>,
        /// ρ at each frequency (|ρ| ≤ 1).
        rho: Vec<C64>,
    },
}

impl Coherence {
    /// Checks the parameters; errors name `key` (the coherence's key in a study file).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a constant outside [−1, 1], an isotropic track spacing or
    /// waviness that is not positive (or a waviness above 10), or a table that is empty, has
    /// unequal lengths, frequencies that are negative or not strictly increasing, or a |ρ| above 1.
    pub fn validate(&self, key: &str) -> Result<()> {
        match self {
            Coherence::Independent | Coherence::Identical => Ok(()),
            Coherence::Constant(r) => {
                error::finite(key, *r)?;
                if r.abs() > 1.0 {
                    return Err(Error::invalid(
                        key,
                        format!("a coherence must lie in [−1, 1], got {r}"),
                    ));
                }
                Ok(())
            }
            Coherence::Isotropic {
                track_spacing_m,
                waviness,
            } => {
                error::positive(&format!("{key}.track_spacing_m"), *track_spacing_m)?;
                error::positive(&format!("{key}.waviness"), *waviness)?;
                if *waviness > 10.0 {
                    return Err(Error::invalid(
                        format!("{key}.waviness"),
                        format!("isotropic coherence supports waviness up to 10, got {waviness}"),
                    ));
                }
                Ok(())
            }
            Coherence::Table { n_cpm, rho } => {
                if n_cpm.len() != rho.len() || n_cpm.is_empty() {
                    return Err(Error::invalid(
                        key,
                        "a coherence table needs equal, non-zero numbers of n and ρ values",
                    ));
                }
                for i in 0..n_cpm.len() {
                    error::non_negative(&format!("{key}.n_cpm[{i}]"), n_cpm[i])?;
                    if i > 0 && n_cpm[i] <= n_cpm[i - 1] {
                        return Err(Error::invalid(
                            format!("{key}.n_cpm[{i}]"),
                            "spatial frequencies must be strictly increasing",
                        ));
                    }
                    let r = rho[i];
                    if !(r.re.is_finite() && r.im.is_finite()) || r.norm() > 1.0 + 1e-9 {
                        return Err(Error::invalid(
                            format!("{key}.rho[{i}]"),
                            format!("|ρ| must be at most 1, got {r}"),
                        ));
                    }
                }
                Ok(())
            }
        }
    }

    /// ρ(n) at n cycles/m.
    ///
    /// # Panics
    ///
    /// For a [`Coherence::Table`] that is empty or has fewer ρ values than frequencies (one that
    /// fails [`Coherence::validate`]).
    pub fn rho(&self, n_cpm: f64) -> C64 {
        match self {
            Coherence::Independent => C64::new(0.0, 0.0),
            Coherence::Identical => C64::new(1.0, 0.0),
            Coherence::Constant(r) => C64::new(*r, 0.0),
            Coherence::Isotropic {
                track_spacing_m,
                waviness,
            } => C64::new(
                isotropic(
                    2.0 * std::f64::consts::PI * n_cpm * track_spacing_m,
                    *waviness,
                ),
                0.0,
            ),
            Coherence::Table { n_cpm: ns, rho } => {
                let last = ns.len() - 1;
                if n_cpm <= ns[0] {
                    return rho[0];
                }
                if n_cpm >= ns[last] {
                    return rho[last];
                }
                let k = ns.partition_point(|&x| x <= n_cpm).clamp(1, last);
                let t = (n_cpm - ns[k - 1]) / (ns[k] - ns[k - 1]);
                rho[k - 1] + (rho[k] - rho[k - 1]) * t
            }
        }
    }
}

/// A coherence model as a user names it: one of the named models or a constant. The isotropic
/// model's track spacing and waviness belong to the road, not to the name, so
/// [`CoherenceModel::with`] supplies them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum CoherenceModel {
    /// [`Coherence::Isotropic`]; the default.
    #[default]
    Isotropic,
    /// [`Coherence::Independent`].
    Independent,
    /// [`Coherence::Identical`].
    Identical,
    /// [`Coherence::Constant`].
    Constant(f64),
}

impl CoherenceModel {
    /// The named models, the default first (a constant is written as its number).
    pub const NAMED: [CoherenceModel; 3] = [
        CoherenceModel::Isotropic,
        CoherenceModel::Independent,
        CoherenceModel::Identical,
    ];

    /// The model, with the track spacing B and waviness w an isotropic one needs.
    pub fn with(self, track_spacing_m: f64, waviness: f64) -> Coherence {
        match self {
            CoherenceModel::Isotropic => Coherence::Isotropic {
                track_spacing_m,
                waviness,
            },
            CoherenceModel::Independent => Coherence::Independent,
            CoherenceModel::Identical => Coherence::Identical,
            CoherenceModel::Constant(r) => Coherence::Constant(r),
        }
    }
}

/// Reads a model name or a number; the range of a number is checked by [`Coherence::validate`].
impl std::str::FromStr for CoherenceModel {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "isotropic" => Ok(CoherenceModel::Isotropic),
            "independent" => Ok(CoherenceModel::Independent),
            "identical" => Ok(CoherenceModel::Identical),
            _ => s.parse().map(CoherenceModel::Constant).map_err(|_| {
                Error::invalid(
                    "road.coherence",
                    format!(
                        "unknown coherence `{s}`; use `independent`, `identical`, `isotropic` or a number in [−1, 1]"
                    ),
                )
            }),
        }
    }
}

/// Writes the model name, or the constant's number, which [`FromStr`](std::str::FromStr) reads
/// back.
impl std::fmt::Display for CoherenceModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CoherenceModel::Isotropic => f.write_str("isotropic"),
            CoherenceModel::Independent => f.write_str("independent"),
            CoherenceModel::Identical => f.write_str("identical"),
            CoherenceModel::Constant(r) => write!(f, "{r}"),
        }
    }
}

/// The isotropic-road coherence `(2/Γ(ν))·(κ/2)^ν·K_ν(κ)`, ν = w/2, for κ = 2π·n·B ≥ 0.
///
/// It is 1 at κ = 0 and decays like `√κ^(2ν−1)·e^−κ`; beyond κ = 700 it is below 10⁻³⁰⁰ and
/// returned as 0.
pub fn isotropic(kappa: f64, waviness: f64) -> f64 {
    if kappa.is_nan() || waviness.is_nan() || waviness <= 0.0 {
        return f64::NAN;
    }
    if kappa <= 0.0 {
        return 1.0;
    }
    if kappa > 700.0 {
        return 0.0;
    }
    let nu = 0.5 * waviness;
    if waviness == 2.0 {
        return kappa * puruspe::Kn(1, kappa);
    }
    if waviness == 3.0 {
        return (1.0 + kappa) * (-kappa).exp();
    }
    let k_nu = if nu.fract() == 0.0 && nu <= 64.0 {
        puruspe::Kn(nu as u32, kappa)
    } else {
        puruspe::Inu_Knu(nu, kappa).1
    };
    // (2/Γ(ν))·(κ/2)^ν, in logs to stay finite for large κ and ν.
    let log_prefactor = std::f64::consts::LN_2 - puruspe::ln_gamma(nu) + nu * (0.5 * kappa).ln();
    (log_prefactor.exp() * k_nu).clamp(0.0, 1.0)
}
