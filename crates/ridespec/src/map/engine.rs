//! The map engine: a study evaluated at every battery position of a grid.

use super::grid::{Footprint, MapGrid};
use super::optimum::{self, Optimum};
use super::rank_one::{RankOneBase, RankOneScratch};
use super::weights::{over_speeds, RoadMix};
use crate::conventions::{Corner, GRAVITY};
use crate::error::{Error, Result};
use crate::frf::FrequencyGrid;
use crate::model::full_car::outputs;
use crate::model::full_car::outputs::BodyPoint;
use crate::model::{OutputRow, QuantityKind, Unit};
use crate::spectral::{RoadSweep, SweepBlock, WeightedSum, Workspace};
use crate::statics::static_equilibrium;
use crate::study::Study;
use rayon::prelude::*;
use std::sync::Mutex;
use std::time::Instant;

/// What to map besides the study: the positions, the roads and the quantities.
#[derive(Debug, Clone, PartialEq)]
pub struct MapSpec {
    /// The grid of battery positions.
    pub grid: MapGrid,
    /// Cells outside this polygon are not evaluated (`None`: every cell is).
    pub footprint: Option<Footprint>,
    /// Roads with occurrence weights (`None`: the study's road alone).
    pub roads: Option<RoadMix>,
    /// The quantities, by the names of `rms.csv` (`None`: the quantities of the study's index
    /// sets). They are reported in the catalogue order of [`outputs::catalogue`].
    pub quantities: Option<Vec<String>>,
    /// Whether to compute the ISO 2631-1 seat comfort total value.
    pub comfort: bool,
}

impl MapSpec {
    /// The grid with every cell, the study's road, the index sets' quantities and the comfort
    /// value.
    pub fn new(grid: MapGrid) -> Self {
        MapSpec {
            grid,
            footprint: None,
            roads: None,
            quantities: None,
            comfort: true,
        }
    }
}

/// One battery position of a map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapRow {
    /// The grid cell `(i_e, i_f)`, or `None` for a position off the grid
    /// ([`MapEngine::evaluate`]).
    pub cell: Option<(usize, usize)>,
    /// Battery longitudinal offset e, m.
    pub e_m: f64,
    /// Battery lateral offset f, m.
    pub f_m: f64,
    /// Aggregated RMS of each quantity ([`MapEngine::quantities`] order), in its SI unit.
    pub rms: Vec<f64>,
    /// Aggregated mean square of each quantity, in its unit squared.
    pub mean_square: Vec<f64>,
    /// The baseline-normalised index of each index set ([`MapEngine::index_sets`] order):
    /// `Σ_q RMS_q / RMS_q(baseline) / n_q`, the baseline being the study's first case.
    pub index: Vec<f64>,
    /// The aggregated ISO 2631-1 seat comfort vibration total value, m/s² (`None` when the spec
    /// leaves comfort out).
    pub comfort_total_m_s2: Option<f64>,
}

/// Wall-clock times of a map run, s.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct MapTimings {
    /// Building the engine: the battery-free FRF, the road factors, the baseline.
    pub setup_s: f64,
    /// Evaluating every position.
    pub positions_s: f64,
    /// The continuous optima.
    pub optimum_s: f64,
}

/// What a map run returns beside its rows.
#[derive(Debug, Clone, PartialEq)]
pub struct MapSummary {
    /// Positions evaluated (cells inside the footprint).
    pub positions: usize,
    /// Cells masked by the footprint.
    pub masked: usize,
    /// The optimum of each index set.
    pub optima: Vec<Optimum>,
    /// The timings.
    pub timings: MapTimings,
}

/// What [`MapEngine::scan`] returns beside its rows.
#[derive(Debug, Clone, PartialEq)]
pub struct MapScan {
    /// Positions evaluated.
    pub positions: usize,
    /// Cells masked by the footprint.
    pub masked: usize,
    /// Per index set, the best cell `(e, f, index)` (the first in row order among equals).
    pub best_cells: Vec<(f64, f64, f64)>,
    /// Wall-clock time of the scan, s.
    pub positions_s: f64,
}

/// Per-worker buffers (kept across engines by the rank-stability draws).
#[derive(Debug, Default)]
pub(crate) struct Worker {
    /// One per road of the mix.
    ws: Vec<Workspace>,
    scratch: RankOneScratch,
    frf: Vec<f64>,
}

/// How a quantity's row follows the battery.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Follows {
    /// Not at all.
    Fixed,
    /// The battery point's motion, of this time derivative.
    Battery(usize),
    /// A tyre load ratio: the static load moves with the battery.
    LoadRatio(Corner),
}

/// The static equilibrium as a function of the battery position: `K` does not depend on it and
/// the gravity load is `W₀ + Mb·g·(−1, −f, e, 0, …)` (consistent formulation), so
/// `δ = K⁻¹W₀ + Mb·g·(−k₀ − f·k₁ + e·k₂)` with `k_c = K⁻¹ e_c`.
#[derive(Debug, Clone)]
struct Statics {
    bare: Vec<f64>,
    k: [Vec<f64>; 3],
    mb_g: f64,
}

impl Statics {
    fn at(&self, e: f64, f: f64) -> Vec<f64> {
        let c = [-self.mb_g, -self.mb_g * f, self.mb_g * e];
        (0..self.bare.len())
            .map(|i| self.bare[i] + c[0] * self.k[0][i] + c[1] * self.k[1][i] + c[2] * self.k[2][i])
            .collect()
    }
}

/// A study evaluated over the battery positions of a map (docs/maps.md).
///
/// Built once per map from a [`Study`] (vehicle, road, speeds, frequency grid, integration band,
/// aggregation and speed weights, body points, index sets) and a [`MapSpec`]. The work that does
/// not depend on the battery position is done here once: the FRF `H₀` of the car without the
/// battery's mass and the body columns of `G = D₀⁻¹`, the road factors of every speed and road,
/// the comfort weightings. Each position then costs a Sherman–Morrison update of `H₀` (the
/// battery is the rank-one mass change `Mb·v·vᵀ`, v = (1, f, −e)), its static equilibrium and
/// position-dependent rows (the battery point, the tyre load ratios), and the response-spectra
/// kernel of [`crate::spectral`].
///
/// Aggregation: each quantity's RMS over the speeds by the study's [`Study::aggregation`]
/// (with [`Study::speed_weights`] for the weighted mean), on each road, then the
/// occurrence-weighted mean over the roads of the mix. The mean square is aggregated the same
/// way (its own mean, max or weighted mean over speeds). The comfort total value is computed per
/// speed from the three weighted seat RMS values and aggregated like an RMS.
#[derive(Debug)]
pub struct MapEngine<'s> {
    study: &'s Study,
    spec: MapSpec,
    grid: FrequencyGrid,
    base: RankOneBase,
    roads: Vec<RoadSweep>,
    fractions: Vec<f64>,
    comfort: Vec<WeightedSum>,
    names: Vec<String>,
    units: Vec<Unit>,
    templates: Vec<(OutputRow, Follows)>,
    statics: Statics,
    sets: Vec<(String, Vec<usize>)>,
    baseline_rms: Vec<f64>,
    /// The grid's e and f values; the cells are not stored (memory must not grow with them).
    es: Vec<f64>,
    fs: Vec<f64>,
    n_inside: usize,
    masked: usize,
    pool: Mutex<Vec<Worker>>,
    setup_s: f64,
}

/// Positions per parallel task.
const BLOCK: usize = 16;

/// Tasks per wave: results are handed to the sink a wave at a time, in order.
const WAVE_BLOCKS: usize = 64;

impl<'s> MapEngine<'s> {
    /// The engine for `study` over `spec`.
    ///
    /// # Errors
    ///
    /// Those of [`Study::validate`]; [`Error::InvalidParameter`] naming `vehicle.model` for a
    /// mounted battery (the engine moves a rigid point mass); `formulation` for
    /// `paper-as-printed` (its printed mass matrix, without the heave couplings, makes the
    /// battery a rank-two change the engine does not update), `map.quantities[i]` for an unknown quantity,
    /// `map.footprint_m` when no cell is inside the footprint, `index.sets[i]` when a quantity
    /// of an index set has a zero aggregated RMS at the baseline (the study's first case), and
    /// the baseline's own errors; [`Error::Singular`] for a singular dynamic stiffness.
    pub fn new(study: &'s Study, spec: &MapSpec) -> Result<Self> {
        study.full_car_only("the rank-one map engine")?;
        let t0 = Instant::now();
        let mut engine = Self::build(study, spec)?;
        let first = &study.cases[0];
        let mut w = engine.take_worker();
        let (rms, _, _) = engine
            .aggregates(&[(first.e_m, first.f_m)], &mut w)?
            .remove(0);
        engine.give_back(w);
        for (i, (set, cols)) in engine.sets.iter().enumerate() {
            if let Some(&q) = cols.iter().find(|&&q| rms[q].is_nan() || rms[q] <= 0.0) {
                return Err(Error::invalid(
                    format!("index.sets[{i}]"),
                    format!(
                        "`{}` of index set `{set}` has zero aggregated RMS at the baseline (the \
                         first case, e = {} m, f = {} m): the baseline-normalised index is undefined",
                        engine.names[q], first.e_m, first.f_m
                    ),
                ));
            }
        }
        engine.baseline_rms = rms;
        engine.setup_s = t0.elapsed().as_secs_f64();
        Ok(engine)
    }

    /// The engine without its baseline: everything [`MapEngine::new`] sets up but the first
    /// case's RMS, so the map's index is not available, only [`MapEngine::aggregated_rms`].
    pub(crate) fn build(study: &'s Study, spec: &MapSpec) -> Result<Self> {
        Self::build_on(study, spec, None)
    }

    /// [`MapEngine::build`] reusing the road spectra of `roads` (one per road of the spec's
    /// mix, built for the same grid and speeds, for any wheelbase,
    /// [`RoadSweep::for_inputs`]) instead of evaluating the roads again.
    pub(crate) fn build_on(
        study: &'s Study,
        spec: &MapSpec,
        roads: Option<&[RoadSweep]>,
    ) -> Result<Self> {
        let t0 = Instant::now();
        study.validate()?;
        if study.vehicle.battery_mounts.is_some() {
            // The rank-one update moves a point mass; a mounted pack moves its mounts' springs.
            return Err(Error::invalid(
                "vehicle.model",
                format!(
                    "a map moves the battery as a rigid point mass (a rank-one change of M), so \
                     it does not run on `{}`, whose pack sits on mounts that move with it; map \
                     the `full-car` model, or run `study` with the positions as cases",
                    study.vehicle.model_name()
                ),
            ));
        }
        let grid = study.grid.build()?;
        let car = &study.vehicle;
        let model = car.linear_model(study.formulation)?;
        let static_q = static_equilibrium(&model)?;
        let catalogue = outputs::catalogue(car, &static_q, &study.points);
        let wanted: Vec<String> = match &spec.quantities {
            Some(names) => {
                for (i, n) in names.iter().enumerate() {
                    if !catalogue.iter().any(|q| &q.name == n) {
                        let known: Vec<&str> = catalogue.iter().map(|q| q.name.as_str()).collect();
                        return Err(Error::invalid(
                            format!("map.quantities[{i}]"),
                            format!("unknown quantity `{n}`; known: {}", known.join(", ")),
                        ));
                    }
                }
                names.clone()
            }
            None => Vec::new(),
        };
        let mut wanted: Vec<&str> = wanted.iter().map(String::as_str).collect();
        for set in &study.index_sets {
            wanted.extend(set.quantities.iter().map(String::as_str));
        }
        let rows: Vec<&OutputRow> = catalogue
            .iter()
            .filter(|q| wanted.contains(&q.name.as_str()))
            .collect();
        let names: Vec<String> = rows.iter().map(|q| q.name.clone()).collect();
        let units: Vec<Unit> = rows.iter().map(|q| q.unit).collect();
        let templates: Vec<(OutputRow, Follows)> = rows
            .iter()
            .map(|&q| {
                let follows = match &q.kind {
                    QuantityKind::BodyPoint { point, order } if point == "battery" => {
                        Follows::Battery(*order as usize)
                    }
                    QuantityKind::TyreLoadRatio(c) => Follows::LoadRatio(*c),
                    _ => Follows::Fixed,
                };
                (q.clone(), follows)
            })
            .collect();
        let statics = {
            let mut bare = car.clone();
            bare.battery.mass_kg = 0.0;
            let mut m = bare.linear_model(study.formulation)?;
            let w0 = static_equilibrium(&m)?;
            let mut unit = |c: usize| -> Result<Vec<f64>> {
                m.gravity_load = (0..m.n_dofs())
                    .map(|i| f64::from(u8::from(i == c)))
                    .collect();
                static_equilibrium(&m)
            };
            Statics {
                bare: w0,
                k: [unit(0)?, unit(1)?, unit(2)?],
                mb_g: car.battery.mass_kg * GRAVITY,
            }
        };
        let comfort: Vec<WeightedSum> = if spec.comfort {
            vec![study.comfort_total_sum(grid.freqs_hz())?]
        } else {
            Vec::new()
        };
        let comfort_rows: Vec<OutputRow> = comfort
            .iter()
            .flat_map(|s| s.terms.iter().map(|t| t.quantity.clone()))
            .collect();
        // The DoFs any row reads: the battery's rows read the body, which is always updated.
        let used: Vec<usize> = rows
            .iter()
            .copied()
            .chain(comfort_rows.iter())
            .flat_map(|r| {
                (0..r.dq.len()).filter(|&i| r.dq[i] != 0.0 || r.dv[i] != 0.0 || r.da[i] != 0.0)
            })
            .collect();
        let base = RankOneBase::new(car, study.formulation, &grid, &used)?;
        let mix = match &spec.roads {
            Some(m) => m.clone(),
            None => RoadMix::single("study", study.road.clone()),
        };
        let roads = match roads {
            Some(template) if template.len() == mix.roads().len() => template
                .iter()
                .map(|r| r.for_inputs(&model.inputs))
                .collect::<Result<Vec<_>>>()?,
            _ => mix
                .roads()
                .iter()
                .map(|r| study.road_sweep(&study.vehicle, &r.road, &grid))
                .collect::<Result<Vec<_>>>()?,
        };
        let sets: Vec<(String, Vec<usize>)> = study
            .index_sets
            .iter()
            .map(|s| {
                let cols = s
                    .quantities
                    .iter()
                    .filter_map(|q| names.iter().position(|n| n == q))
                    .collect();
                (s.name.clone(), cols)
            })
            .collect();
        let footprint = spec.footprint.as_ref();
        let (es, fs) = (spec.grid.e.values(), spec.grid.f.values());
        let n_inside = (0..spec.grid.len())
            .filter(|&c| {
                let (e, f) = (es[c / fs.len()], fs[c % fs.len()]);
                footprint.is_none_or(|p| p.contains(e, f))
            })
            .count();
        let masked = spec.grid.len() - n_inside;
        if n_inside == 0 {
            return Err(Error::invalid(
                "map.footprint_m",
                "no cell of the grid is inside the footprint",
            ));
        }
        Ok(MapEngine {
            study,
            spec: spec.clone(),
            grid,
            base,
            roads,
            fractions: mix.fractions(),
            comfort,
            names,
            units,
            templates,
            statics,
            sets,
            baseline_rms: Vec::new(),
            es,
            fs,
            n_inside,
            masked,
            pool: Mutex::new(Vec::new()),
            setup_s: t0.elapsed().as_secs_f64(),
        })
    }

    /// The aggregated RMS of each quantity ([`MapEngine::quantities`] order) at each of
    /// `positions` (e, f), in this thread, one block, in the buffers of `w` (which may come
    /// from another engine).
    ///
    /// # Errors
    ///
    /// As [`MapEngine::evaluate`].
    pub(crate) fn aggregated_rms(
        &self,
        positions: &[(f64, f64)],
        w: &mut Worker,
    ) -> Result<Vec<Vec<f64>>> {
        w.ws.resize_with(self.roads.len(), Workspace::new);
        let out = self.aggregates(positions, w)?;
        Ok(out.into_iter().map(|(rms, _, _)| rms).collect())
    }

    /// The quantities' names, as in `rms.csv` (`heave_m`, …): the order of [`MapRow::rms`].
    pub fn quantities(&self) -> &[String] {
        &self.names
    }

    /// The quantities' SI units.
    pub fn units(&self) -> &[Unit] {
        &self.units
    }

    /// The index sets' names: the order of [`MapRow::index`].
    pub fn index_sets(&self) -> Vec<&str> {
        self.sets.iter().map(|(n, _)| n.as_str()).collect()
    }

    /// The aggregated RMS of each quantity at the baseline (the study's first case).
    pub fn baseline_rms(&self) -> &[f64] {
        &self.baseline_rms
    }

    /// Wall-clock time of [`MapEngine::new`], s.
    pub fn setup_s(&self) -> f64 {
        self.setup_s
    }

    /// The spec the engine was built with.
    pub fn spec(&self) -> &MapSpec {
        &self.spec
    }

    /// The study.
    pub fn study(&self) -> &Study {
        self.study
    }

    /// The positions evaluated, `(e, f)` in row order (e-major, cells outside the footprint
    /// left out).
    pub fn positions(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        let nf = self.fs.len();
        let footprint = self.spec.footprint.as_ref();
        (0..self.spec.grid.len())
            .map(move |c| (self.es[c / nf], self.fs[c % nf]))
            .filter(move |&(e, f)| footprint.is_none_or(|p| p.contains(e, f)))
    }

    /// Number of positions evaluated.
    pub fn n_positions(&self) -> usize {
        self.n_inside
    }

    /// Number of cells masked by the footprint.
    pub fn n_masked(&self) -> usize {
        self.masked
    }

    /// The domain of the continuous optimum: the footprint, else the grid's rectangle.
    pub fn domain(&self) -> Footprint {
        self.spec
            .footprint
            .clone()
            .unwrap_or_else(|| self.spec.grid.rectangle())
    }

    /// The row of one battery position (anywhere, on the grid or not; the footprint is not
    /// checked).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`map.position`) for a coordinate that is not finite or a
    /// position at which a tyre's static load is not positive; the vehicle's errors;
    /// [`Error::Singular`] for a singular dynamic stiffness.
    pub fn evaluate(&self, e_m: f64, f_m: f64) -> Result<MapRow> {
        let mut w = self.take_worker();
        let rows = self.rows(&[(None, e_m, f_m)], &mut w);
        self.give_back(w);
        Ok(rows?.remove(0))
    }

    /// Evaluates every position, handing each row to `sink` in row order (e-major), a block at
    /// a time; `progress(done, total)` is called on the caller's thread after each wave of
    /// rows. Then the continuous optimum of each index set ([`MapEngine::optimum`]).
    ///
    /// # Errors
    ///
    /// As [`MapEngine::scan`] and [`MapEngine::optimum`].
    pub fn run(
        &self,
        sink: impl FnMut(&MapRow) -> Result<()>,
        progress: impl FnMut(usize, usize),
    ) -> Result<MapSummary> {
        let scan = self.scan(sink, progress)?;
        let t1 = Instant::now();
        let optima = scan
            .best_cells
            .iter()
            .enumerate()
            .map(|(s, &(e, f, v))| self.optimum(s, (e, f), v))
            .collect::<Result<Vec<_>>>()?;
        Ok(MapSummary {
            positions: scan.positions,
            masked: scan.masked,
            optima,
            timings: MapTimings {
                setup_s: self.setup_s,
                positions_s: scan.positions_s,
                optimum_s: t1.elapsed().as_secs_f64(),
            },
        })
    }

    /// Evaluates every position (the first part of [`MapEngine::run`], without the optima):
    /// rows to `sink` in row order, `progress(done, total)` after each wave.
    ///
    /// Positions are evaluated in parallel, a block at a time (one matrix product per block and
    /// road); the rows held at any time are one wave's (about a thousand), whatever the number
    /// of positions.
    ///
    /// # Errors
    ///
    /// The first error of a position ([`MapEngine::evaluate`]) or of `sink`.
    pub fn scan(
        &self,
        mut sink: impl FnMut(&MapRow) -> Result<()>,
        mut progress: impl FnMut(usize, usize),
    ) -> Result<MapScan> {
        let t0 = Instant::now();
        let total = self.n_inside;
        let nsets = self.sets.len();
        // Per index set: (e, f, value) of the best cell so far (the first in row order wins).
        let mut best: Vec<Option<(f64, f64, f64)>> = vec![None; nsets];
        let wave = BLOCK * WAVE_BLOCKS;
        let mut done = 0;
        let n_cells = self.spec.grid.len();
        for start in (0..n_cells).step_by(wave) {
            let chunk = self.cells(start..(start + wave).min(n_cells));
            let blocks: Vec<Vec<MapRow>> = chunk
                .par_chunks(BLOCK)
                .map(|block| {
                    let mut w = self.take_worker();
                    let at: Vec<_> = block
                        .iter()
                        .map(|&(ie, jf, e, f)| (Some((ie, jf)), e, f))
                        .collect();
                    let rows = self.rows(&at, &mut w);
                    self.give_back(w);
                    rows
                })
                .collect::<Result<_>>()?;
            for row in blocks.iter().flatten() {
                for (s, b) in best.iter_mut().enumerate() {
                    let x = row.index[s];
                    if b.is_none_or(|(_, _, v)| x < v) {
                        *b = Some((row.e_m, row.f_m, x));
                    }
                }
                sink(row)?;
            }
            done += chunk.len();
            progress(done, total);
        }
        Ok(MapScan {
            positions: total,
            masked: self.masked,
            best_cells: best
                .into_iter()
                .map(|b| b.unwrap_or((f64::NAN, f64::NAN, f64::NAN)))
                .collect(),
            positions_s: t0.elapsed().as_secs_f64(),
        })
    }

    /// The continuous optimum of index set `set` inside [`MapEngine::domain`], by Nelder–Mead
    /// from the cell `start` (e, f) whose index is `start_value`, with the gradient at the
    /// optimum by central differences of the engine.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`map.optimum`) for a set index past the sets; the errors of
    /// [`MapEngine::evaluate`].
    pub fn optimum(&self, set: usize, start: (f64, f64), start_value: f64) -> Result<Optimum> {
        optimum::optimum(self, set, start, start_value)
    }

    /// Index `set` at (e, f).
    pub(crate) fn index_at(&self, set: usize, e: f64, f: f64) -> Result<f64> {
        Ok(self.evaluate(e, f)?.index[set])
    }

    /// The cells of grid indices `range` inside the footprint, `(i_e, i_f, e, f)`.
    fn cells(&self, range: std::ops::Range<usize>) -> Vec<(usize, usize, f64, f64)> {
        let nf = self.fs.len();
        let footprint = self.spec.footprint.as_ref();
        range
            .map(|c| (c / nf, c % nf))
            .map(|(ie, jf)| (ie, jf, self.es[ie], self.fs[jf]))
            .filter(|&(_, _, e, f)| footprint.is_none_or(|p| p.contains(e, f)))
            .collect()
    }

    fn take_worker(&self) -> Worker {
        self.pool
            .lock()
            .ok()
            .and_then(|mut p| p.pop())
            .unwrap_or_else(|| Worker {
                ws: self.roads.iter().map(|_| Workspace::new()).collect(),
                ..Worker::default()
            })
    }

    fn give_back(&self, w: Worker) {
        if let Ok(mut p) = self.pool.lock() {
            p.push(w);
        }
    }

    /// The rows of a block of positions `(cell, e, f)`.
    #[allow(clippy::type_complexity)]
    fn rows(
        &self,
        at: &[(Option<(usize, usize)>, f64, f64)],
        w: &mut Worker,
    ) -> Result<Vec<MapRow>> {
        let positions: Vec<(f64, f64)> = at.iter().map(|&(_, e, f)| (e, f)).collect();
        let aggregates = self.aggregates(&positions, w)?;
        Ok(at
            .iter()
            .zip(aggregates)
            .map(|(&(cell, e, f), (rms, mean_square, comfort))| {
                let index = self
                    .sets
                    .iter()
                    .map(|(_, cols)| {
                        cols.iter()
                            .map(|&q| rms[q] / self.baseline_rms[q])
                            .sum::<f64>()
                            / cols.len() as f64
                    })
                    .collect();
                MapRow {
                    cell,
                    e_m: e,
                    f_m: f,
                    rms,
                    mean_square,
                    index,
                    comfort_total_m_s2: comfort,
                }
            })
            .collect())
    }

    /// The quantities' rows with the battery at (e, f): the fixed ones as they are, the battery
    /// point's at (e, f), the load ratios with the static loads there.
    fn rows_at(&self, e: f64, f: f64) -> Result<Vec<OutputRow>> {
        crate::error::finite("map.position", e)?;
        crate::error::finite("map.position", f)?;
        let car = &self.study.vehicle;
        let static_q = self.statics.at(e, f);
        let loads: Vec<f64> = (0..4)
            .map(|c| -car.tyre_stiffness_n_per_m[c] * static_q[3 + c])
            .collect();
        if let Some(c) = loads.iter().position(|&l| l.is_nan() || l <= 0.0) {
            return Err(Error::invalid(
                "map.position",
                format!(
                    "with the battery at (e = {e} m, f = {f} m) the static load on tyre {} is \
                     not positive: the wheel lifts off",
                    c + 1
                ),
            ));
        }
        let battery = BodyPoint {
            name: "battery".into(),
            x_m: e,
            y_m: f,
        };
        let mut motion: Option<Vec<OutputRow>> = None;
        Ok(self
            .templates
            .iter()
            .map(|(row, follows)| match *follows {
                Follows::Fixed => row.clone(),
                Follows::Battery(order) => motion
                    .get_or_insert_with(|| {
                        let n = car.n_dofs();
                        let rows = outputs::body_point_motion(&battery);
                        rows.into_iter().map(|r| r.padded(n)).collect()
                    })
                    .get(order)
                    .cloned()
                    .unwrap_or_else(|| row.clone()),
                Follows::LoadRatio(c) => {
                    outputs::tyre_load_ratio(car, c, loads[c.index()]).padded(car.n_dofs())
                }
            })
            .collect())
    }

    /// Aggregated RMS and mean square per quantity, and the aggregated comfort total, at each
    /// position of a block: the positions' kernels appended to one block per road, then one
    /// product per road.
    #[allow(clippy::type_complexity)]
    fn aggregates(
        &self,
        positions: &[(f64, f64)],
        w: &mut Worker,
    ) -> Result<Vec<(Vec<f64>, Vec<f64>, Option<f64>)>> {
        let mut blocks: Vec<SweepBlock> = self
            .roads
            .iter()
            .zip(w.ws.iter_mut())
            .map(|(road, ws)| SweepBlock::new(road, ws))
            .collect();
        let mut nq = 0;
        let filled = positions.iter().try_for_each(|&(e, f)| -> Result<()> {
            let rows = self.rows_at(e, f)?;
            nq = rows.len();
            let frf = self
                .base
                .update_into(e, f, &mut w.scratch, std::mem::take(&mut w.frf))?;
            let pushed = blocks
                .iter_mut()
                .try_for_each(|b| b.push_with_sums(&frf, &rows, &[], &self.comfort));
            w.frf = frf.into_buffer();
            pushed
        });
        let tables: Vec<Vec<Vec<Vec<f64>>>> = match filled {
            Ok(()) => blocks.iter().map(SweepBlock::mean_squares).collect(),
            Err(_) => Vec::new(),
        };
        for (b, ws) in blocks.into_iter().zip(w.ws.iter_mut()) {
            b.recycle(ws);
        }
        filled?;
        let study = self.study;
        let agg = study.aggregation;
        let weights = study.speed_weights.as_deref();
        Ok((0..positions.len())
            .map(|p| {
                let mut rms = vec![0.0; nq];
                let mut ms = vec![0.0; nq];
                let mut comfort = self.spec.comfort.then_some(0.0);
                for (per_road, &share) in tables.iter().zip(&self.fractions) {
                    let table = &per_road[p]; // [speed][quantity, then comfort]
                    for q in 0..nq {
                        let r =
                            over_speeds(agg, table.iter().map(|s| s[q].max(0.0).sqrt()), weights);
                        let m = over_speeds(agg, table.iter().map(|s| s[q]), weights);
                        rms[q] += share * r;
                        ms[q] += share * m;
                    }
                    if let Some(c) = comfort.as_mut() {
                        // The sum's mean square is the total value squared.
                        let totals = table.iter().map(|s| s[nq].max(0.0).sqrt());
                        *c += share * over_speeds(agg, totals, weights);
                    }
                }
                (rms, ms, comfort)
            })
            .collect())
    }

    /// The frequency grid.
    pub fn freqs_hz(&self) -> &[f64] {
        self.grid.freqs_hz()
    }
}
