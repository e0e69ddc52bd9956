//! The Basquin S–N curve `N·S^k = C`.

use crate::error::{self, Error, Result};

/// A Basquin S–N curve `N·S^k = C`: `N` cycles of **range** `S` (peak to valley, not the
/// amplitude) fail the part.
///
/// `S` is in the unit of the quantity it is applied to (N for a force, Pa for a stress), and `C`
/// in that unit to the power `k` (N^k for a force). A curve given for amplitudes `S_a = S/2`,
/// `N·S_a^k = C_a`, is the same curve with `C = 2^k·C_a`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SnCurve {
    k: f64,
    c: f64,
}

impl SnCurve {
    /// The curve `N·S^k = C` with exponent `k` and constant `c` (range convention).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`k` or `c`) when a value is not finite or not positive.
    pub fn new(k: f64, c: f64) -> Result<SnCurve> {
        error::positive("k", k)?;
        error::positive("c", c)?;
        Ok(SnCurve { k, c })
    }

    /// The curve from one point on it: `cycles` cycles of range `range` fail the part, so
    /// `C = cycles·range^k`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a `k`, `range` or `cycles` that is not finite and
    /// positive, or a `C` that overflows.
    pub fn through(k: f64, range: f64, cycles: f64) -> Result<SnCurve> {
        error::positive("k", k)?;
        error::positive("range", range)?;
        error::positive("cycles", cycles)?;
        let c = cycles * range.powf(k);
        if !c.is_finite() || c <= 0.0 {
            return Err(Error::invalid(
                "c",
                format!("cycles·range^k = {cycles}·{range}^{k} is out of the range of numbers"),
            ));
        }
        SnCurve::new(k, c)
    }

    /// The exponent `k` (the inverse slope of the curve on log–log axes).
    pub fn k(&self) -> f64 {
        self.k
    }

    /// The constant `C`, in the quantity's unit to the power `k`.
    pub fn c(&self) -> f64 {
        self.c
    }

    /// Cycles to failure at range `range`, `C/S^k` (infinite at a zero range).
    pub fn cycles_to_failure(&self, range: f64) -> f64 {
        self.c / range.abs().powf(self.k)
    }

    /// Miner's damage of one cycle of range `range`, `S^k/C`.
    pub fn damage_per_cycle(&self, range: f64) -> f64 {
        range.abs().powf(self.k) / self.c
    }
}
