//! The `[fatigue]` table of a study: S–N curves, methods, quantities and the speed
//! distribution of the spectral fatigue estimate (docs/fatigue.md).

use crate::error::{Error, Result};
use crate::fatigue::{FatigueSpec, Method, SnCurve};
use crate::study::Study;
use std::collections::BTreeMap;

/// One S–N curve `N·S^k = C` of a `[fatigue.sn.<quantity>]` table (S the range).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "an S–N curve table with `k` and `c` (N·S^k = C, S the range)",
    deny_unknown_fields
)]
pub struct SnDescription {
    /// The exponent k (> 0).
    pub k: f64,
    /// The constant C (> 0), in the quantity's unit to the power k, for ranges.
    pub c: f64,
}

/// The `[fatigue]` table. There is no default S–N curve: give `k` and `c` for every force
/// quantity, or a curve per quantity in `[fatigue.sn]`.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a `[fatigue]` table (`k`, `c`, `methods`, `quantities`, `speed_weights`, \
                 `[fatigue.sn.<quantity>]`)",
    deny_unknown_fields
)]
pub struct FatigueDescription {
    /// The exponent of the default S–N curve `N·S^k = C`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub k: Option<f64>,
    /// The constant of the default S–N curve, in N^k for forces, ranges (peak to valley).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub c: Option<f64>,
    /// The methods (default all: `narrow-band`, `dirlik`, `tovo-benasciutti`,
    /// `tovo-benasciutti-alpha075`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub methods: Option<Vec<Method>>,
    /// The quantities (default every force quantity with the default curve, or those of
    /// `[fatigue.sn]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quantities: Option<Vec<String>>,
    /// Fraction of driving time at each speed of the sweep (default `index.speed_weights`,
    /// else uniform).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_weights: Option<Vec<f64>>,
    /// S–N curves per quantity.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sn: Option<BTreeMap<String, SnDescription>>,
}

impl FatigueDescription {
    /// The fatigue specification for `study`, checked against its model
    /// ([`Study::fatigue_quantities`]).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] with the key under `fatigue.`: `k` or `c` not finite and
    /// positive, or one given without the other; `sn.<quantity>.k`, `sn.<quantity>.c`
    /// likewise; then those of [`Study::fatigue_quantities`].
    pub fn resolve(&self, study: &Study) -> Result<FatigueSpec> {
        let rekey = |prefix: &str, e: Error| match e {
            Error::InvalidParameter { key, reason } => Error::InvalidParameter {
                key: format!("{prefix}.{key}"),
                reason,
            },
            other => other,
        };
        let default_curve = match (self.k, self.c) {
            (Some(k), Some(c)) => Some(SnCurve::new(k, c).map_err(|e| rekey("fatigue", e))?),
            (None, None) => None,
            (Some(_), None) => {
                return Err(Error::invalid(
                    "fatigue.k",
                    "`k` needs `c` beside it (N·S^k = C, S the range)",
                ))
            }
            (None, Some(_)) => {
                return Err(Error::invalid(
                    "fatigue.c",
                    "`c` needs `k` beside it (N·S^k = C, S the range)",
                ))
            }
        };
        let curves = self
            .sn
            .iter()
            .flatten()
            .map(|(name, d)| {
                SnCurve::new(d.k, d.c)
                    .map(|c| (name.clone(), c))
                    .map_err(|e| rekey(&format!("fatigue.sn.{name}"), e))
            })
            .collect::<Result<Vec<_>>>()?;
        let spec = FatigueSpec {
            default_curve,
            curves,
            quantities: self.quantities.clone(),
            methods: self.methods.clone().unwrap_or_else(|| Method::ALL.to_vec()),
            speed_weights: self.speed_weights.clone(),
        };
        study.fatigue_quantities(&spec)?;
        Ok(spec)
    }
}
