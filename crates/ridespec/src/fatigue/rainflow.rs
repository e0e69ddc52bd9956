//! Rainflow counting, ASTM E1049-85 §5.4.4 (the three-point method with half cycles), and
//! Miner's damage of the counted cycles.
//!
//! A history is first reduced to its turning points (peaks and valleys; the first and last
//! samples count as turning points, runs of equal samples as one). Then, with `X` the range of
//! the two most recent turning points not yet discarded and `Y` the range before it:
//!
//! 1. read the next turning point; when there is none, go to 6;
//! 2. with fewer than three points, go to 1;
//! 3. if `X < Y`, go to 1;
//! 4. if `Y` contains the starting point (the oldest point kept), go to 5; otherwise count `Y`
//!    as one cycle, discard its two points, and go to 2;
//! 5. count `Y` as half a cycle, discard its first point (the starting point moves to its
//!    second), and go to 2;
//! 6. count every range left as half a cycle.
//!
//! [`RainflowCounter`] takes the samples one at a time, so a long simulated history is counted
//! as it is made, in memory that grows only with the number of ranges left open (for a
//! stationary history, a few dozen).

use super::sn::SnCurve;
use crate::error::{Error, Result};

/// A counted cycle: a full cycle (`count` 1) or a half cycle (`count` 0.5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cycle {
    /// Range, peak to valley (positive), in the history's unit.
    pub range: f64,
    /// Mean of the two turning points.
    pub mean: f64,
    /// 1 for a full cycle, 0.5 for a half cycle.
    pub count: f64,
}

/// A streaming rainflow counter (ASTM E1049-85, see the [module docs](self)).
#[derive(Debug, Clone, Default)]
pub struct RainflowCounter {
    /// Turning points not yet discarded; the first is the starting point.
    stack: Vec<f64>,
    /// The last sample that extends the current run, not yet known to be a turning point.
    pending: Option<f64>,
    /// Direction of the current run: +1 rising, −1 falling, 0 not known yet.
    direction: i8,
    cycles: Vec<Cycle>,
    samples: u64,
}

impl RainflowCounter {
    /// An empty counter.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the next sample of the history.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`history`) for a sample that is not finite.
    pub fn push(&mut self, x: f64) -> Result<()> {
        if !x.is_finite() {
            return Err(Error::invalid(
                "history",
                format!(
                    "sample {} is {x}: rainflow needs finite samples",
                    self.samples
                ),
            ));
        }
        self.samples += 1;
        let Some(last) = self.pending else {
            self.pending = Some(x);
            self.turning_point(x);
            return Ok(());
        };
        if x == last {
            return Ok(());
        }
        let d: i8 = if x > last { 1 } else { -1 };
        if self.direction != 0 && d != self.direction {
            self.turning_point(last);
        }
        self.direction = d;
        self.pending = Some(x);
        Ok(())
    }

    /// Adds every sample of `history`.
    ///
    /// # Errors
    ///
    /// As [`RainflowCounter::push`].
    pub fn extend(&mut self, history: &[f64]) -> Result<()> {
        history.iter().try_for_each(|&x| self.push(x))
    }

    /// Full cycles counted so far (the ranges still open are counted by
    /// [`RainflowCounter::finish`]).
    pub fn cycles(&self) -> &[Cycle] {
        &self.cycles
    }

    /// Counts the ranges left as half cycles (step 6) and returns every cycle, in the order
    /// they were counted.
    pub fn finish(mut self) -> Vec<Cycle> {
        // The end of the last run is a turning point; with no run (one sample, or all equal)
        // the history is its starting point alone.
        if let (Some(last), true) = (self.pending, self.direction != 0) {
            self.turning_point(last);
        }
        for pair in self.stack.windows(2) {
            self.cycles.push(cycle(pair[0], pair[1], 0.5));
        }
        self.cycles
    }

    /// Steps 2–5 for a new turning point.
    fn turning_point(&mut self, x: f64) {
        self.stack.push(x);
        while self.stack.len() >= 3 {
            let n = self.stack.len();
            let (a, b, c) = (self.stack[n - 3], self.stack[n - 2], self.stack[n - 1]);
            let x_range = (c - b).abs();
            let y_range = (b - a).abs();
            if x_range < y_range {
                break;
            }
            if n == 3 {
                self.cycles.push(cycle(a, b, 0.5));
                self.stack.remove(0);
            } else {
                self.cycles.push(cycle(a, b, 1.0));
                self.stack.truncate(n - 3);
                self.stack.push(c);
            }
        }
    }
}

fn cycle(a: f64, b: f64, count: f64) -> Cycle {
    Cycle {
        range: (b - a).abs(),
        mean: 0.5 * (a + b),
        count,
    }
}

/// The rainflow cycles of `history` (ASTM E1049-85 §5.4.4), in the order they are counted.
///
/// # Errors
///
/// [`Error::InvalidParameter`] (`history`) for a sample that is not finite.
pub fn rainflow(history: &[f64]) -> Result<Vec<Cycle>> {
    let mut counter = RainflowCounter::new();
    counter.extend(history)?;
    Ok(counter.finish())
}

/// Miner's damage of `cycles` under `sn`: `Σ count·S^k/C`.
pub fn miner_damage(cycles: &[Cycle], sn: &SnCurve) -> f64 {
    cycles
        .iter()
        .map(|c| c.count * sn.damage_per_cycle(c.range))
        .sum()
}
