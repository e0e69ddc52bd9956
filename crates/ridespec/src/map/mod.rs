//! Design-space maps: a study evaluated at every battery position of a grid, aggregated over
//! the driving that matters, with the optimum of each index (docs/maps.md).
//!
//! ```text
//! MapGrid (+ Footprint) ──► MapEngine::new(&Study, &MapSpec)     once per map: H₀, G[:, body],
//!                                   │                             road factors, baseline
//!                                   ▼
//!                     per position: Sherman–Morrison update of H₀, statics, the
//!                     spectral kernel's mean squares ──► MapRow ──► the caller's sink
//!                                   │
//!                     Optimum per index set: best cell, then Nelder–Mead inside the footprint
//! ```
//!
//! - [`grid`]: [`MapGrid`] (`e_m = [from, to, points]`, `f_m = …`, or the floor inside the
//!   axles and tracks less a margin), [`Footprint`] (a simple polygon masking cells);
//! - [`weights`]: speed weights from a histogram or a drive cycle, and [`RoadMix`];
//! - [`MapEngine`]: the engine, [`MapRow`] its rows, [`MapSummary`] with the [`Optimum`]s and
//!   [`MapTimings`].
//!
//! The index of a map is the *baseline-normalised* index (docs/maps.md), `Σ_q RMS_q / RMS_q(base)
//! / n_q` over an index set's quantities, with the study's first case as the baseline; unlike
//! the paper's min–max index it does not depend on which other positions are on the map.
//!
//! ```
//! use ridespec::map::{MapEngine, MapGrid, MapSpec};
//! use ridespec::study::Study;
//!
//! let mut study = Study::paper();
//! study.grid.points = 256; // a coarse grid for the example
//! study.speeds_mps = vec![10.0, 20.0, 30.0];
//! study.report_speeds_mps = vec![10.0];
//! let grid = MapGrid::from_triples([-0.6, 0.6, 3.0], [-0.2, 0.2, 3.0])?;
//! let engine = MapEngine::new(&study, &MapSpec::new(grid))?;
//! let mut rows = Vec::new();
//! let summary = engine.run(|row| { rows.push(row.clone()); Ok(()) }, |_, _| {})?;
//! assert_eq!(rows.len(), 9);
//! let paper = &summary.optima[0]; // the `paper` index set: heave, roll, pitch
//! assert!(paper.value <= paper.best_cell_value);
//! # Ok::<(), ridespec::Error>(())
//! ```

mod engine;
pub mod grid;
mod optimum;
mod rank_one;
pub mod weights;

#[cfg(test)]
mod tests;

pub(crate) use engine::Worker as MapWorker;
pub use engine::{MapEngine, MapRow, MapScan, MapSpec, MapSummary, MapTimings};
pub use grid::{AxisRange, Footprint, MapGrid};
pub use optimum::{Optimum, GRADIENT_STEP_M, MAX_ITERATIONS};
pub use weights::{speed_weights_from_drive_cycle, speed_weights_from_histogram, MixRoad, RoadMix};
