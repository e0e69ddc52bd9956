//! The continuous optimum of an index over the footprint: Nelder–Mead (argmin) from the best
//! grid cell, kept inside by projection with a penalty, and the gradient there by central
//! differences.

use super::engine::MapEngine;
use super::grid::Footprint;
use crate::error::{Error, Result};
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use std::sync::Mutex;

/// The step of the central differences of [`Optimum::gradient`], m.
pub const GRADIENT_STEP_M: f64 = 1e-4;

/// The most Nelder–Mead iterations of an optimum.
pub const MAX_ITERATIONS: u64 = 200;

/// The optimum of one index set.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Optimum {
    /// The index set's name.
    pub set: String,
    /// The best grid cell `(e, f)`, m.
    pub best_cell: (f64, f64),
    /// The index at the best cell.
    pub best_cell_value: f64,
    /// The continuous optimum's e, m (inside the footprint).
    pub e_m: f64,
    /// The continuous optimum's f, m.
    pub f_m: f64,
    /// The index there (never above [`Optimum::best_cell_value`]).
    pub value: f64,
    /// `(∂index/∂e, ∂index/∂f)` at the optimum, per m, by central differences of the engine
    /// with step [`GRADIENT_STEP_M`] (the points may lie just outside the footprint: the model
    /// holds for any position). Near zero at an interior optimum; at one on the boundary it
    /// points into the footprint.
    pub gradient: [f64; 2],
    /// Nelder–Mead iterations taken.
    pub iterations: u64,
}

/// The objective: the index at the projection of (e, f) onto the domain, plus a penalty
/// proportional to the distance moved, so the search is continuous and pulled back inside.
struct Objective<'a, 'e> {
    engine: &'a MapEngine<'e>,
    set: usize,
    domain: Footprint,
    penalty_per_m: f64,
    /// argmin unwraps the cost of its first simplex, so a failed evaluation returns a large
    /// finite cost and its error is kept here.
    error: Mutex<Option<Error>>,
}

impl CostFunction for Objective<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, p: &Vec<f64>) -> std::result::Result<f64, argmin::core::Error> {
        let (q, moved) = self.domain.project(p[0], p[1]);
        match self.engine.index_at(self.set, q[0], q[1]) {
            Ok(v) => Ok(v + self.penalty_per_m * moved),
            Err(e) => {
                if let Ok(mut slot) = self.error.lock() {
                    slot.get_or_insert(e);
                }
                Ok(f64::MAX / 4.0)
            }
        }
    }
}

pub(super) fn optimum(
    engine: &MapEngine,
    set: usize,
    start: (f64, f64),
    start_value: f64,
) -> Result<Optimum> {
    let names = engine.index_sets();
    let Some(name) = names.get(set) else {
        return Err(Error::invalid(
            "map.optimum",
            format!("index set {set} is past the {} sets", names.len()),
        ));
    };
    let domain = engine.domain();
    let grid = &engine.spec().grid;
    let (b0, b1, b2, b3) = domain.bounding_box();
    // The first simplex: the start and one grid step (or a tenth of the domain) along e and f,
    // each towards the domain's inside.
    let step = |spacing: f64, lo: f64, hi: f64, at: f64| {
        let s = if spacing > 0.0 {
            spacing
        } else {
            0.1 * (hi - lo)
        };
        let s = if s > 0.0 { s } else { 1e-3 };
        if at + s <= hi {
            s
        } else {
            -s
        }
    };
    let de = step(grid.e.spacing(), b0, b1, start.0);
    let df = step(grid.f.spacing(), b2, b3, start.1);
    let simplex = vec![
        vec![start.0, start.1],
        vec![start.0 + de, start.1],
        vec![start.0, start.1 + df],
    ];
    let objective = Objective {
        engine,
        set,
        domain: domain.clone(),
        penalty_per_m: 10.0 * start_value.abs().max(1e-12),
        error: Mutex::new(None),
    };
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-13)
        .map_err(|e| Error::NoConvergence(format!("Nelder–Mead set-up: {e}")))?;
    let result = Executor::new(objective, solver)
        .configure(|s| s.max_iters(MAX_ITERATIONS))
        .run()
        .map_err(|e| Error::NoConvergence(format!("Nelder–Mead: {e}")))?;
    if let Some(e) = result
        .problem
        .problem
        .as_ref()
        .and_then(|o| o.error.lock().ok().and_then(|mut slot| slot.take()))
    {
        return Err(e);
    }
    let state = result.state();
    let iterations = state.get_iter();
    let p = state
        .get_best_param()
        .cloned()
        .unwrap_or_else(|| vec![start.0, start.1]);
    let (q, _) = domain.project(p[0], p[1]);
    let mut value = engine.index_at(set, q[0], q[1])?;
    let (mut e, mut f) = (q[0], q[1]);
    if value.is_nan() || value > start_value {
        // The search found nothing better than the cell it started from.
        (e, f, value) = (start.0, start.1, start_value);
    }
    let h = GRADIENT_STEP_M;
    let d = |de: f64, df: f64| -> Result<f64> {
        let a = engine.index_at(set, e + de, f + df)?;
        let b = engine.index_at(set, e - de, f - df)?;
        Ok((a - b) / (2.0 * h))
    };
    let gradient = [d(h, 0.0)?, d(0.0, h)?];
    Ok(Optimum {
        set: name.to_string(),
        best_cell: start,
        best_cell_value: start_value,
        e_m: e,
        f_m: f,
        value,
        gradient,
        iterations,
    })
}
