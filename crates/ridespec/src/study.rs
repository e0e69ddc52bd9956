//! Studies: battery cases × speeds on one vehicle and road, and the compound vibration index
//! (SPEC §6, paper §3 and Fig. 10).
//!
//! Per case the vehicle is built, its static equilibrium and modes found, and its FRF computed
//! once on the grid. The road's speed-dependent input factors are computed once per speed and
//! shared by every case. A quantity whose FRF is a fixed multiple of another's (a velocity or
//! an acceleration of a displacement, a tyre force of a tyre deflection) reuses that row's
//! quadratic form; the mean squares of every quantity at every speed are then one blocked
//! matrix product per case. The PSDs kept at the report speeds are stored compactly
//! ([`SpeedPsds`]).

use crate::comfort::{self, Axis, ComfortCategory, Location};
use crate::conventions::{Corner, GRAVITY};
use crate::error::{self, Error, Result};
use crate::frf::{FrequencyGrid, Frf, OutputFrf, Spacing};
use crate::modal::{modal_analysis, ModalAnalysis};
use crate::model::full_car::outputs::{self, BodyPoint};
use crate::model::{Formulation, FullCar, OutputRow};
use crate::road::RoadSpectrum;
use crate::spectral::{
    trapezoid_weights, InputMatrix, InputSpectra, KernelRow, SpectralKernel, SpeedSweep,
};
use crate::statics::static_equilibrium;
use crate::stats::{self, SpectralStats};
use rayon::prelude::*;

/// One battery position.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// A description ("front right").
    #[serde(default)]
    pub name: String,
    /// Battery longitudinal offset e, m (forward positive).
    pub e_m: f64,
    /// Battery lateral offset f, m (left positive).
    pub f_m: f64,
}

/// The frequency grid of a study.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Lowest frequency, Hz.
    pub f_min_hz: f64,
    /// Highest frequency, Hz.
    pub f_max_hz: f64,
    /// Number of points.
    pub points: usize,
    /// Log or linear spacing.
    #[serde(default)]
    pub spacing: Spacing,
}

impl Default for GridSpec {
    /// SPEC §6: 2048 points, log-spaced, 0.01–200 Hz.
    fn default() -> Self {
        GridSpec {
            f_min_hz: 0.01,
            f_max_hz: 200.0,
            points: 2048,
            spacing: Spacing::Log,
        }
    }
}

impl GridSpec {
    /// The grid.
    pub fn build(&self) -> Result<FrequencyGrid> {
        FrequencyGrid::new(self.f_min_hz, self.f_max_hz, self.points, self.spacing)
    }
}

/// How a case's RMS over the speed sweep is reduced to one number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Aggregation {
    /// Mean over speeds (default).
    #[default]
    Mean,
    /// Maximum over speeds.
    Max,
    /// Mean weighted by the study's speed distribution.
    WeightedMean,
}

impl Aggregation {
    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            Aggregation::Mean => "mean",
            Aggregation::Max => "max",
            Aggregation::WeightedMean => "weighted-mean",
        }
    }
}

/// Which speeds get their response PSD kept in the result.
#[derive(Debug, Clone, PartialEq)]
pub enum PsdSpeeds {
    /// Only the study's report speeds.
    Report,
    /// Every speed of the sweep.
    All,
}

/// A complete study: one vehicle, battery cases, a speed sweep and a road.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// A name for reports.
    pub name: String,
    /// The vehicle; each case moves its battery.
    pub vehicle: FullCar,
    /// The battery cases, in order (case numbers are 1-based positions in this list).
    pub cases: Vec<Case>,
    /// The speeds of the sweep, m/s.
    pub speeds_mps: Vec<f64>,
    /// Speeds at which response PSDs are reported, m/s (each must be in the sweep).
    pub report_speeds_mps: Vec<f64>,
    /// Optional speed-distribution weights, one per speed, for the weighted mean.
    pub speed_weights: Option<Vec<f64>>,
    /// The road.
    pub road: RoadSpectrum,
    /// The frequency grid.
    pub grid: GridSpec,
    /// Integration band for RMS, Hz; `None` integrates over the whole grid.
    pub integration_band_hz: Option<(f64, f64)>,
    /// Which equations to use.
    pub formulation: Formulation,
    /// The aggregation that defines the headline index and rank.
    pub aggregation: Aggregation,
    /// Quantities to compute besides those of the index sets, by stable name (see
    /// [`outputs::catalogue`]); `None` computes every standard quantity.
    pub outputs: Option<Vec<String>>,
    /// Body points whose vertical motion is reported besides the battery CG.
    pub points: Vec<BodyPoint>,
    /// The compound vibration indices to compute; the first is the headline.
    pub index_sets: Vec<IndexSet>,
}

/// A named set of quantities over which a compound vibration index is computed.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IndexSet {
    /// Name used in files (`paper`, `battery-comfort`).
    pub name: String,
    /// Quantity names.
    pub quantities: Vec<String>,
}

/// The paper's index: heave, roll and pitch displacement (Fig. 10).
pub fn paper_index() -> IndexSet {
    IndexSet {
        name: "paper".into(),
        quantities: vec!["heave_m".into(), "roll_rad".into(), "pitch_rad".into()],
    }
}

/// The battery and comfort index: acceleration at the battery CG and at the driver seat.
pub fn battery_comfort_index() -> IndexSet {
    IndexSet {
        name: "battery-comfort".into(),
        quantities: vec!["battery_acc_m_s2".into(), "seat_acc_m_s2".into()],
    }
}

/// The paper's nine battery cases (Table 1).
pub fn paper_cases() -> Vec<Case> {
    [
        ("at car CG (concentric)", 0.0, 0.0),
        ("front right", 0.3, -0.2),
        ("front left", 0.3, 0.2),
        ("rear right", -0.3, -0.2),
        ("rear left", -0.3, 0.2),
        ("front centre, away from CG", 0.6, 0.0),
        ("front centre, close to CG", 0.3, 0.0),
        ("rear centre, close to CG", -0.3, 0.0),
        ("rear centre, away from CG", -0.6, 0.0),
    ]
    .iter()
    .map(|&(name, e, f)| Case {
        name: name.into(),
        e_m: e,
        f_m: f,
    })
    .collect()
}

/// The default report speeds, m/s.
pub const DEFAULT_REPORT_SPEEDS_MPS: [f64; 5] = [3.0, 10.0, 18.0, 27.0, 40.0];

impl Study {
    /// The paper's study (SPEC §6) on the embedded default road: `paper-ev`, nine cases,
    /// 1…46 m/s, ISO 8608 class A with isotropic coherence, 2048 log-spaced points 0.01–200 Hz.
    pub fn paper() -> Self {
        let vehicle = FullCar::paper_ev();
        let road = RoadSpectrum::paper_default(vehicle.track_width_m())
            .expect("the embedded default road is valid");
        Study {
            name: "paper".into(),
            vehicle,
            cases: paper_cases(),
            speeds_mps: (1..=46).map(f64::from).collect(),
            report_speeds_mps: DEFAULT_REPORT_SPEEDS_MPS.to_vec(),
            speed_weights: None,
            road,
            grid: GridSpec::default(),
            integration_band_hz: None,
            formulation: Formulation::Consistent,
            aggregation: Aggregation::Mean,
            outputs: Some(Vec::new()),
            points: vec![outputs::default_seat()],
            index_sets: vec![paper_index(), battery_comfort_index()],
        }
    }

    /// The quantities the study reports for one case (the battery point moves with the case,
    /// and load ratios use the case's static tyre loads), in catalogue order.
    pub fn quantities(&self, car: &FullCar, static_q: &[f64]) -> Result<Vec<OutputRow>> {
        let all = outputs::catalogue(car, static_q, &self.points);
        match &self.outputs {
            None => Ok(all),
            Some(names) => {
                for (i, n) in names.iter().enumerate() {
                    if !all.iter().any(|q| &q.name == n) {
                        let known: Vec<&str> = all.iter().map(|q| q.name.as_str()).collect();
                        return Err(Error::invalid(
                            format!("outputs[{i}]"),
                            format!("unknown quantity `{n}`; known: {}", known.join(", ")),
                        ));
                    }
                }
                let mut wanted: Vec<&str> = names.iter().map(String::as_str).collect();
                for set in &self.index_sets {
                    wanted.extend(set.quantities.iter().map(String::as_str));
                }
                Ok(all
                    .into_iter()
                    .filter(|q| wanted.contains(&q.name.as_str()))
                    .collect())
            }
        }
    }

    /// The quantities the study reports, for its vehicle as given (names and units are the same
    /// for every case).
    pub fn reference_quantities(&self) -> Result<Vec<OutputRow>> {
        let model = self.vehicle.linear_model(self.formulation)?;
        let q = static_equilibrium(&model)?;
        self.quantities(&self.vehicle, &q)
    }

    /// The names of the quantities the study reports, in order.
    pub fn quantity_names(&self) -> Result<Vec<String>> {
        Ok(self
            .reference_quantities()?
            .into_iter()
            .map(|r| r.name)
            .collect())
    }

    /// Checks the study; errors name the study-file key.
    pub fn validate(&self) -> Result<()> {
        self.vehicle.validate().map_err(|e| prefix("vehicle", e))?;
        if self.cases.is_empty() {
            return Err(Error::invalid("cases", "the study has no cases"));
        }
        for (i, c) in self.cases.iter().enumerate() {
            error::finite(&format!("cases[{i}].e_m"), c.e_m)?;
            error::finite(&format!("cases[{i}].f_m"), c.f_m)?;
        }
        if self.speeds_mps.is_empty() {
            return Err(Error::invalid("speeds.list_mps", "the speed list is empty"));
        }
        for (i, &v) in self.speeds_mps.iter().enumerate() {
            error::positive(&format!("speeds.list_mps[{i}]"), v)?;
        }
        for (i, &v) in self.report_speeds_mps.iter().enumerate() {
            let key = format!("speeds.report_mps[{i}]");
            error::positive(&key, v)?;
            if self.speed_index(v).is_none() {
                return Err(Error::invalid(
                    key,
                    format!("report speed {v} m/s is not one of the sweep's speeds"),
                ));
            }
        }
        if let Some(w) = &self.speed_weights {
            if w.len() != self.speeds_mps.len() {
                return Err(Error::invalid(
                    "index.speed_weights",
                    format!(
                        "needs one weight per speed ({}), got {}",
                        self.speeds_mps.len(),
                        w.len()
                    ),
                ));
            }
            for (i, &x) in w.iter().enumerate() {
                error::non_negative(&format!("index.speed_weights[{i}]"), x)?;
            }
            if w.iter().sum::<f64>() <= 0.0 {
                return Err(Error::invalid(
                    "index.speed_weights",
                    "the weights must not all be zero",
                ));
            }
        } else if self.aggregation == Aggregation::WeightedMean {
            return Err(Error::invalid(
                "index.aggregation",
                "`weighted-mean` needs `index.speed_weights`",
            ));
        }
        for (i, p) in self.points.iter().enumerate() {
            error::finite(&format!("points[{i}].x_m"), p.x_m)?;
            error::finite(&format!("points[{i}].y_m"), p.y_m)?;
            let ok = !p.name.is_empty()
                && p.name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !ok {
                return Err(Error::invalid(
                    format!("points[{i}].name"),
                    "a point name must be letters, digits or underscores",
                ));
            }
        }
        let names = self.quantity_names()?;
        if self.index_sets.is_empty() {
            return Err(Error::invalid(
                "index.sets",
                "at least one index set is needed",
            ));
        }
        for (i, set) in self.index_sets.iter().enumerate() {
            if set.quantities.is_empty() {
                return Err(Error::invalid(
                    format!("index.sets[{i}].quantities"),
                    "an index needs at least one quantity",
                ));
            }
            for (j, q) in set.quantities.iter().enumerate() {
                if !names.contains(q) {
                    return Err(Error::invalid(
                        format!("index.sets[{i}].quantities[{j}]"),
                        format!("unknown quantity `{q}`; known: {}", names.join(", ")),
                    ));
                }
            }
        }
        self.road.validate()?;
        self.grid.build()?;
        if let Some((lo, hi)) = self.integration_band_hz {
            error::band("integration.band_hz", lo, hi)?;
            let grid = self.grid.build()?;
            let inside = grid
                .freqs_hz()
                .iter()
                .filter(|&&f| f >= lo && f <= hi)
                .count();
            if inside < 2 {
                return Err(Error::invalid(
                    "integration.band_hz",
                    format!(
                        "the band {lo}–{hi} Hz holds {inside} grid point(s) of {}–{} Hz; it needs at least 2",
                        self.grid.f_min_hz, self.grid.f_max_hz
                    ),
                ));
            }
        }
        let work = self.cases.len() as f64 * self.speeds_mps.len() as f64 * self.grid.points as f64;
        if work > 2e9 {
            return Err(Error::invalid(
                "grid.points",
                format!(
                    "{} cases × {} speeds × {} frequencies is more than this tool computes in one run (2·10⁹)",
                    self.cases.len(),
                    self.speeds_mps.len(),
                    self.grid.points
                ),
            ));
        }
        Ok(())
    }

    /// The point whose vertical acceleration is the seat-surface z axis of the comfort
    /// evaluation: the study point named `seat`, else the first study point, else
    /// [`outputs::default_seat`].
    pub fn seat_point(&self) -> BodyPoint {
        self.points
            .iter()
            .find(|p| p.name == "seat")
            .or(self.points.first())
            .cloned()
            .unwrap_or_else(outputs::default_seat)
    }

    /// The seat-surface comfort quantities of ISO 2631-1, unweighted: the seat point's
    /// vertical acceleration, roll and pitch angular acceleration, in [`COMFORT_COLUMNS`] order.
    fn comfort_rows(&self) -> Result<Vec<OutputRow>> {
        let seat_acc = outputs::body_point_motion(&self.seat_point()).swap_remove(2);
        let rates = outputs::body_rates();
        let find = |name: &str| {
            rates
                .iter()
                .find(|r| r.name == name)
                .cloned()
                .ok_or_else(|| Error::invalid("outputs", format!("missing body rate `{name}`")))
        };
        Ok(vec![
            seat_acc,
            find("roll_acc_rad_s2")?,
            find("pitch_acc_rad_s2")?,
        ])
    }

    /// `|W(f)|²` of the comfort weightings (Wk vertical, We roll and pitch) on the grid, once
    /// per study: the PSD of a weighted quantity is `|W|²` times the unweighted one's.
    fn comfort_factors(&self, freqs: &[f64]) -> Result<Vec<Vec<f64>>> {
        [Axis::Z, Axis::Roll, Axis::Pitch]
            .iter()
            .map(|&axis| {
                let w = comfort::comfort_axis(Location::SeatSurface, axis)
                    .ok_or_else(|| Error::invalid("comfort", "no seat-surface weighting"))?;
                Ok(freqs
                    .iter()
                    .map(|&f| w.weighting.complex(f).norm_sqr())
                    .collect())
            })
            .collect()
    }

    fn speed_index(&self, v: f64) -> Option<usize> {
        self.speeds_mps
            .iter()
            .position(|&s| (s - v).abs() <= 1e-9 * v.abs().max(1.0))
    }

    /// Runs the study. `progress` is called once per finished case with the number finished so
    /// far; it may be called from several threads.
    pub fn run(
        &self,
        psd_speeds: PsdSpeeds,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<StudyResult> {
        self.validate()?;
        let grid = self.grid.build()?;
        let freqs = grid.freqs_hz();
        let weights = trapezoid_weights(freqs, self.integration_band_hz);

        let layout_model = self.vehicle.linear_model(self.formulation)?;
        let layout = InputMatrix::for_road(&layout_model.inputs, self.formulation, &self.road)?;
        let sweep = SpeedSweep::from_road(&layout, &self.road, freqs, &self.speeds_mps, &weights)?;
        let psd_speed_idx: Vec<usize> = match psd_speeds {
            PsdSpeeds::Report => self
                .report_speeds_mps
                .iter()
                .filter_map(|&v| self.speed_index(v))
                .collect(),
            PsdSpeeds::All => (0..self.speeds_mps.len()).collect(),
        };

        // Only the speeds whose PSDs are kept need their factors one by one.
        let road_factors: Vec<InputSpectra> = psd_speed_idx
            .par_iter()
            .map(|&s| InputSpectra::new(&layout, &self.road, freqs, self.speeds_mps[s], &weights))
            .collect::<Result<_>>()?;
        let comfort_rows = self.comfort_rows()?;
        let comfort_factors = self.comfort_factors(freqs)?;
        let omega: Vec<f64> = freqs
            .iter()
            .map(|f| 2.0 * std::f64::consts::PI * f)
            .collect();
        let done = std::sync::atomic::AtomicUsize::new(0);
        let cases: Vec<CaseResult> = self
            .cases
            .par_iter()
            .enumerate()
            .map(|(i, case)| {
                let car = self.vehicle.with_battery_at(case.e_m, case.f_m);
                let model = car
                    .linear_model(self.formulation)
                    .map_err(|e| prefix(&format!("cases[{i}]"), e))?;
                let static_q = static_equilibrium(&model)?;
                let static_tyre_loads_n: Vec<f64> = (0..4)
                    .map(|c| -car.tyre_stiffness_n_per_m[c] * static_q[3 + c])
                    .collect();
                if let Some(c) = static_tyre_loads_n.iter().position(|&l| l <= 0.0) {
                    return Err(Error::invalid(
                        format!("cases[{i}]"),
                        format!(
                            "the static load on tyre {} is not positive: the wheel lifts off",
                            c + 1
                        ),
                    ));
                }
                let quantities = self.quantities(&car, &static_q)?;
                let modal = modal_analysis(&model)?;
                let frf = Frf::compute_in(&model, &grid, FRF_BUFFER.with(|b| b.take()))?;
                let plan = RowPlan::new(&quantities, &comfort_rows, &comfort_factors, &omega)?;
                let kernel_rows: Vec<KernelRow> = plan
                    .rows
                    .iter()
                    .map(|r| match r {
                        PlannedRow::Multiple { of, s2 } => KernelRow::Multiple {
                            of: *of,
                            scale: *s2,
                        },
                        PlannedRow::Scaled { of, factors, .. } => {
                            KernelRow::Scaled { of: *of, factors }
                        }
                        PlannedRow::Base(q) => KernelRow::Response { frf: &frf, row: q },
                    })
                    .collect();
                // Each worker thread keeps its coefficient storage from case to case and from
                // study to study (`COEFFICIENTS`).
                let kernel = SpectralKernel::from_rows_in(
                    &layout,
                    &kernel_rows,
                    COEFFICIENTS.with(|c| c.take()),
                )?;
                // The paper's FRF rows (heave, roll, pitch) for the files and figures.
                let body_frf: Vec<OutputFrf> = outputs::body_displacements()
                    .iter()
                    .map(|q| frf.output(q))
                    .collect::<Result<_>>()?;
                let nq = quantities.len();
                let comfort_at = plan.rows.len() - COMFORT_COLUMNS.len();
                let mut rms: Vec<Vec<f64>> = Vec::with_capacity(self.speeds_mps.len());
                let mut comfort = Vec::with_capacity(self.speeds_mps.len());
                for (row, &v) in kernel
                    .mean_squares(&sweep)
                    .into_iter()
                    .zip(&self.speeds_mps)
                {
                    let root: Vec<f64> = row.into_iter().map(|ms| ms.max(0.0).sqrt()).collect();
                    comfort.push(ComfortRow::new(
                        v,
                        root[comfort_at],
                        root[comfort_at + 1],
                        root[comfort_at + 2],
                    ));
                    rms.push(root[..nq].to_vec());
                }
                let psd: Vec<SpeedPsds> = psd_speed_idx
                    .iter()
                    .zip(&road_factors)
                    .map(|(&s, road)| plan.psds(&kernel, road, self.speeds_mps[s], nq, freqs.len()))
                    .collect();
                let stats = psd
                    .iter()
                    .map(|p| {
                        (
                            p.speed_mps,
                            plan.stats(&quantities, p, freqs, &weights, &static_tyre_loads_n),
                        )
                    })
                    .collect();
                let buffer = kernel.into_buffer();
                COEFFICIENTS.with(|c| c.set(buffer));
                let frf_buffer = frf.into_buffer();
                FRF_BUFFER.with(|b| b.set(frf_buffer));
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(n);
                Ok(CaseResult {
                    number: i + 1,
                    case: case.clone(),
                    static_q,
                    static_tyre_loads_n,
                    modal,
                    frf: body_frf,
                    rms,
                    psd,
                    comfort,
                    stats,
                })
            })
            .collect::<Result<_>>()?;

        let reference = self.reference_quantities()?;
        let names: Vec<String> = reference.iter().map(|q| q.name.clone()).collect();
        let units: Vec<String> = reference.iter().map(|q| q.unit.clone()).collect();
        let mut indices = Vec::new();
        for set in &self.index_sets {
            let cols: Vec<usize> = set
                .quantities
                .iter()
                .filter_map(|q| names.iter().position(|n| n == q))
                .collect();
            let mut aggs = vec![(Aggregation::Mean, None), (Aggregation::Max, None)];
            if let Some(w) = &self.speed_weights {
                aggs.push((Aggregation::WeightedMean, Some(w.as_slice())));
            }
            for (agg, w) in aggs {
                indices.push(VibrationIndex::compute(set, &cases, &cols, agg, w));
            }
        }
        Ok(StudyResult {
            quantities: names,
            units,
            speeds_mps: self.speeds_mps.clone(),
            freqs_hz: freqs.to_vec(),
            cases,
            indices,
            aggregation: self.aggregation,
        })
    }
}

thread_local! {
    /// The spectral-kernel coefficient storage of the thread's last case (a few MB with every
    /// quantity), kept so that the next case, or the next study of a design sweep, reuses its
    /// pages instead of faulting in fresh ones.
    static COEFFICIENTS: std::cell::Cell<Vec<f64>> = const { std::cell::Cell::new(Vec::new()) };
    /// The storage of the thread's last case's FRF (about 0.9 MB), kept for the same reason.
    static FRF_BUFFER: std::cell::Cell<Vec<f64>> = const { std::cell::Cell::new(Vec::new()) };
}

/// How each kernel row of a case is made. Rows whose FRF is a fixed multiple `s·(jω)^p` of an
/// earlier base row's ([`OutputRow::proportional_to`]: velocities and accelerations of a
/// displacement, tyre forces and load ratios of a tyre deflection) scale that row's kernel
/// coefficients by `s²ω^{2p}` instead of computing their own FRF and quadratic form. The rows
/// are the study's quantities, then any comfort quantity no base covers, then the three
/// ISO 2631-1 weighted comfort rows (`|W|²` times their quantity).
struct RowPlan {
    rows: Vec<PlannedRow>,
}

enum PlannedRow {
    Base(OutputRow),
    /// `s²` times row `of` at every frequency (p = 0: a tyre force or load ratio of the tyre
    /// deflection): it needs no factors.
    Multiple {
        of: usize,
        s2: f64,
    },
    /// `factors` times row `of`; `derivative` is `(s², p)` when the factors are `s²ω^{2p}`
    /// (p ≥ 1), `None` for a frequency weighting.
    Scaled {
        of: usize,
        factors: std::sync::Arc<[f64]>,
        derivative: Option<(f64, u32)>,
    },
}

impl PlannedRow {
    /// `(of, s², p)` when this row's FRF is `s·(jω)^p` times row `of`'s.
    fn derivative(&self) -> Option<(usize, f64, u32)> {
        match *self {
            PlannedRow::Multiple { of, s2 } => Some((of, s2, 0)),
            PlannedRow::Scaled {
                of,
                derivative: Some((s2, p)),
                ..
            } => Some((of, s2, p)),
            _ => None,
        }
    }
}

impl RowPlan {
    fn new(
        quantities: &[OutputRow],
        comfort_rows: &[OutputRow],
        comfort_factors: &[Vec<f64>],
        omega: &[f64],
    ) -> Result<Self> {
        let mut rows: Vec<PlannedRow> = Vec::new();
        let mut base_ids: Vec<usize> = Vec::new();
        // The row's (base index, (s², p)): an existing base times s²ω^{2p}, or a new base.
        let mut place =
            |q: &OutputRow, rows: &mut Vec<PlannedRow>| -> (usize, Option<(f64, u32)>) {
                for &b in &base_ids {
                    if let PlannedRow::Base(base) = &rows[b] {
                        if let Some((s, p)) = q.proportional_to(base) {
                            return (b, Some((s * s, p)));
                        }
                    }
                }
                base_ids.push(rows.len());
                rows.push(PlannedRow::Base(q.clone()));
                (rows.len() - 1, None)
            };
        let factors_of = |(s2, p): (f64, u32)| -> Vec<f64> {
            match p {
                0 => vec![s2; omega.len()],
                1 => omega.iter().map(|w| s2 * w * w).collect(),
                2 => omega.iter().map(|w| s2 * (w * w) * (w * w)).collect(),
                _ => omega.iter().map(|w| s2 * w.powi(2 * p as i32)).collect(),
            }
        };
        for q in quantities {
            match place(q, &mut rows) {
                (of, Some((s2, 0))) => rows.push(PlannedRow::Multiple { of, s2 }),
                (of, Some(d)) => rows.push(PlannedRow::Scaled {
                    of,
                    factors: factors_of(d).into(),
                    derivative: Some(d),
                }),
                (_, None) => {}
            }
        }
        let mut weighted = Vec::new();
        for (q, w) in comfort_rows.iter().zip(comfort_factors) {
            let (of, d) = place(q, &mut rows);
            let factors: std::sync::Arc<[f64]> = match d {
                Some(d) => factors_of(d).iter().zip(w).map(|(a, b)| a * b).collect(),
                None => w.as_slice().into(),
            };
            weighted.push(PlannedRow::Scaled {
                of,
                factors,
                derivative: None,
            });
        }
        if weighted.len() != COMFORT_COLUMNS.len() {
            return Err(Error::invalid("comfort", "needs three comfort quantities"));
        }
        rows.extend(weighted);
        Ok(RowPlan { rows })
    }
}

impl RowPlan {
    /// The statistics of each quantity at one speed from its PSD in `psds` (zero outside the
    /// road's band). A quantity that is `s²ω^{2p}` times a base takes its moments from the base's:
    /// `m_n = s²(2π)^{2p}·M_{n+2p}` (one pass over each base instead of one per quantity).
    fn stats(
        &self,
        quantities: &[OutputRow],
        psds: &SpeedPsds,
        freqs: &[f64],
        weights: &[f64],
        static_tyre_loads_n: &[f64],
    ) -> Vec<QuantityStats> {
        let r = psds.support();
        // The highest moment each base needs: 4 + 2p over the rows derived from it.
        let mut order = vec![None::<u32>; quantities.len()];
        for row in &self.rows[..quantities.len()] {
            if let Some((of, _, p)) = row.derivative() {
                if of < order.len() {
                    order[of] = Some(order[of].unwrap_or(4).max(4 + 2 * p));
                }
            }
        }
        let moments: Vec<Option<Vec<f64>>> = order
            .iter()
            .enumerate()
            .map(|(i, o)| {
                o.and_then(|o| {
                    psds.stored_band(i).map(|g| {
                        stats::spectral_moments(g, &freqs[r.clone()], &weights[r.clone()], o)
                    })
                })
            })
            .collect();
        let two_pi = 2.0 * std::f64::consts::PI;
        quantities
            .iter()
            .enumerate()
            .map(|(i, q)| {
                let spectral = match (self.rows[i].derivative(), &moments[i]) {
                    (Some((of, s2, p)), _) if moments.get(of).is_some_and(Option::is_some) => {
                        let m = moments[of].as_deref().unwrap_or(&[]);
                        let c = s2 * two_pi.powi(2 * p as i32);
                        let at = |n: u32| c * m.get((n + 2 * p) as usize).copied().unwrap_or(0.0);
                        SpectralStats::from_moments(at(0), at(1), at(2), at(4))
                    }
                    (_, Some(m)) => SpectralStats::from_moments(m[0], m[1], m[2], m[4]),
                    _ => match psds.stored_band(i) {
                        Some(g) => stats::spectral_stats(g, &freqs[r.clone()], &weights[r.clone()]),
                        None => stats::spectral_stats(
                            &psds.row(i)[r.clone()],
                            &freqs[r.clone()],
                            &weights[r.clone()],
                        ),
                    },
                };
                QuantityStats::from_spectral(q, spectral, static_tyre_loads_n)
            })
            .collect()
    }
}

impl RowPlan {
    /// The PSDs of the first `nq` rows (the quantities) at one speed: each base row's on the
    /// road's band, each derived row as its multiple of the base.
    fn psds(
        &self,
        kernel: &SpectralKernel,
        road: &InputSpectra,
        speed_mps: f64,
        nq: usize,
        n_freqs: usize,
    ) -> SpeedPsds {
        let rows = self.rows[..nq]
            .iter()
            .enumerate()
            .map(|(i, r)| match r {
                PlannedRow::Base(_) => PsdRow::Stored(kernel.psd_on_band(road, i)),
                PlannedRow::Multiple { of, s2 } => PsdRow::Derived {
                    of: *of,
                    scale: *s2,
                    factors: None,
                },
                PlannedRow::Scaled { of, factors, .. } => PsdRow::Derived {
                    of: *of,
                    scale: 1.0,
                    factors: Some(factors.clone()),
                },
            })
            .collect();
        let band = road.support();
        SpeedPsds {
            speed_mps,
            n_freqs,
            support: (band.start, band.end),
            rows,
        }
    }
}

/// The response PSDs of every quantity of a case at one speed, on the study's grid (one-sided,
/// unit²/Hz).
///
/// Stored compactly: a PSD is zero outside the road's band at this speed, so only the band is
/// kept; and a quantity whose FRF is a fixed multiple of another's (a velocity or acceleration
/// of a displacement, a tyre force of a tyre deflection) is kept as that multiple, its values
/// computed when read. [`SpeedPsds::row`] gives any quantity's PSD on the whole grid.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedPsds {
    /// The speed, m/s.
    pub speed_mps: f64,
    n_freqs: usize,
    support: (usize, usize),
    rows: Vec<PsdRow>,
}

#[derive(Debug, Clone, PartialEq)]
enum PsdRow {
    /// The values on the band.
    Stored(Vec<f64>),
    /// `scale·factors[k]` times the PSD of the earlier quantity `of`.
    Derived {
        of: usize,
        scale: f64,
        factors: Option<std::sync::Arc<[f64]>>,
    },
}

impl SpeedPsds {
    /// Number of quantities.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no quantities.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The grid index range outside which every PSD at this speed is zero.
    pub fn support(&self) -> std::ops::Range<usize> {
        self.support.0..self.support.1
    }

    /// PSD of quantity `q` at grid index `k` (zero past the grid or the quantities).
    pub fn value(&self, q: usize, k: usize) -> f64 {
        let (k0, k1) = self.support;
        if k < k0 || k >= k1 {
            return 0.0;
        }
        match self.rows.get(q) {
            Some(PsdRow::Stored(v)) => v[k - k0],
            Some(PsdRow::Derived { of, scale, factors }) if *of < q => {
                let a = factors.as_ref().map_or(1.0, |f| f[k]);
                scale * (a * self.value(*of, k))
            }
            _ => 0.0,
        }
    }

    /// PSD of quantity `q` on the whole grid.
    pub fn row(&self, q: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.n_freqs];
        let (k0, k1) = self.support;
        self.fill_band(q, &mut out[k0..k1]);
        out
    }

    /// Writes quantity `q`'s values on the band into `out` (the same arithmetic as
    /// [`SpeedPsds::value`]).
    fn fill_band(&self, q: usize, out: &mut [f64]) {
        match self.rows.get(q) {
            Some(PsdRow::Stored(v)) => out.copy_from_slice(v),
            Some(PsdRow::Derived { of, scale, factors }) if *of < q => {
                self.fill_band(*of, out);
                match factors {
                    Some(f) => {
                        for (o, &a) in out.iter_mut().zip(&f[self.support.0..]) {
                            *o = scale * (a * *o);
                        }
                    }
                    None => {
                        for o in out.iter_mut() {
                            *o = scale * (1.0 * *o);
                        }
                    }
                }
            }
            _ => out.fill(0.0),
        }
    }

    /// Every quantity's PSD on the whole grid, `[quantity][k]`.
    pub fn rows(&self) -> Vec<Vec<f64>> {
        (0..self.rows.len()).map(|q| self.row(q)).collect()
    }

    /// The stored values of quantity `q` on the band, when it is stored rather than derived.
    fn stored_band(&self, q: usize) -> Option<&[f64]> {
        match self.rows.get(q) {
            Some(PsdRow::Stored(v)) => Some(v),
            _ => None,
        }
    }
}

fn prefix(p: &str, e: Error) -> Error {
    match e {
        Error::InvalidParameter { key, reason } => Error::InvalidParameter {
            key: format!("{p}.{key}"),
            reason,
        },
        other => other,
    }
}

/// The weighted quantities of [`ComfortRow`], as named in files.
pub const COMFORT_COLUMNS: [&str; 3] = [
    "seat_acc_wk_m_s2",
    "roll_acc_we_rad_s2",
    "pitch_acc_we_rad_s2",
];

/// The ISO 2631-1 comfort evaluation on the seat surface of a seated driver at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComfortRow {
    /// The speed, m/s.
    pub speed_mps: f64,
    /// Wk-weighted RMS of the seat point's vertical acceleration, m/s².
    pub seat_acc_wk_m_s2: f64,
    /// We-weighted RMS of the body roll acceleration, rad/s².
    pub roll_acc_we_rad_s2: f64,
    /// We-weighted RMS of the body pitch acceleration, rad/s².
    pub pitch_acc_we_rad_s2: f64,
    /// The vibration total value `√(awz² + 0.63²·aw_roll² + 0.4²·aw_pitch²)` with the
    /// seat-surface comfort factors of [`comfort::comfort_axis`], m/s² (as a plain number).
    pub vibration_total_value_m_s2: f64,
    /// The Annex C category of the total value.
    pub category: ComfortCategory,
}

impl ComfortRow {
    /// The row from the three weighted RMS values.
    pub fn new(speed_mps: f64, seat_wk: f64, roll_we: f64, pitch_we: f64) -> Self {
        let total = comfort::seat_comfort_total_value(&[
            (Axis::Z, seat_wk),
            (Axis::Roll, roll_we),
            (Axis::Pitch, pitch_we),
        ]);
        ComfortRow {
            speed_mps,
            seat_acc_wk_m_s2: seat_wk,
            roll_acc_we_rad_s2: roll_we,
            pitch_acc_we_rad_s2: pitch_we,
            vibration_total_value_m_s2: total,
            category: comfort::comfort_category(total),
        }
    }
}

/// The exposure over which [`QuantityStats::expected_peak`] is the expected largest peak, s.
pub const STATS_EXPOSURE_S: f64 = 3600.0;

/// The acceleration level of [`QuantityStats::prob_abs_exceeds_g`], m/s².
pub const ACC_THRESHOLD_M_S2: f64 = GRAVITY;

/// Spectral statistics of one quantity at one speed, from its response PSD.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuantityStats {
    /// Moments, rates and bandwidths ([`stats::spectral_stats`]).
    pub spectral: SpectralStats,
    /// Davenport's expected largest peak over [`STATS_EXPOSURE_S`], in the quantity's unit.
    pub expected_peak: f64,
    /// For a dynamic tyre force: `P(F < −static load)`, wheel lift-off.
    pub lift_off_probability: Option<f64>,
    /// For a translational acceleration (m/s²): `P(|a| > 9.81 m/s²)`.
    pub prob_abs_exceeds_g: Option<f64>,
}

impl QuantityStats {
    /// The statistics of quantity `q` from its PSD `psd` on `freqs_hz` with quadrature weights
    /// `quad_weights`; `static_tyre_loads_n` (per corner, N) for the lift-off probability.
    pub fn new(
        q: &OutputRow,
        psd: &[f64],
        freqs_hz: &[f64],
        quad_weights: &[f64],
        static_tyre_loads_n: &[f64],
    ) -> Self {
        Self::from_spectral(
            q,
            stats::spectral_stats(psd, freqs_hz, quad_weights),
            static_tyre_loads_n,
        )
    }

    /// The statistics of quantity `q` from its spectral statistics.
    pub fn from_spectral(
        q: &OutputRow,
        spectral: SpectralStats,
        static_tyre_loads_n: &[f64],
    ) -> Self {
        let expected_peak = stats::expected_largest_peak(
            spectral.rms,
            spectral.zero_upcrossing_hz,
            STATS_EXPOSURE_S,
        );
        let tag = q
            .name
            .strip_prefix("tyre_force_")
            .and_then(|t| t.strip_suffix("_n"));
        let lift_off_probability = Corner::ALL
            .iter()
            .position(|c| tag == Some(c.tag()))
            .and_then(|i| static_tyre_loads_n.get(i))
            .map(|&load| stats::lift_off_probability(spectral.rms, load));
        let prob_abs_exceeds_g =
            (q.unit == "m/s²").then(|| stats::prob_abs_exceeds(spectral.rms, ACC_THRESHOLD_M_S2));
        QuantityStats {
            spectral,
            expected_peak,
            lift_off_probability,
            prob_abs_exceeds_g,
        }
    }
}

/// Everything computed for one case.
#[derive(Debug, Clone)]
pub struct CaseResult {
    /// 1-based case number.
    pub number: usize,
    /// The case.
    pub case: Case,
    /// Static equilibrium δ_st of every DoF (m, rad), from the unloaded springs.
    pub static_q: Vec<f64>,
    /// Static tyre loads per corner, N (compression positive).
    pub static_tyre_loads_n: Vec<f64>,
    /// Modes and characteristic polynomial.
    pub modal: ModalAnalysis,
    /// FRF of heave, roll and pitch to each road input.
    pub frf: Vec<OutputFrf>,
    /// RMS `[speed][quantity]` about static equilibrium.
    pub rms: Vec<Vec<f64>>,
    /// Response PSDs kept, one set per speed.
    pub psd: Vec<SpeedPsds>,
    /// The ISO 2631-1 seat comfort evaluation at every speed of the sweep.
    pub comfort: Vec<ComfortRow>,
    /// Spectral statistics at the speeds whose PSDs are kept: `(speed, [quantity])`.
    pub stats: Vec<(f64, Vec<QuantityStats>)>,
}

/// The compound vibration index for one aggregation.
#[derive(Debug, Clone, PartialEq)]
pub struct VibrationIndex {
    /// The index set's name.
    pub set: String,
    /// The quantities it combines.
    pub quantities: Vec<String>,
    /// The aggregation.
    pub aggregation: Aggregation,
    /// `[case][quantity]` aggregated RMS.
    pub aggregated: Vec<Vec<f64>>,
    /// `[case][quantity]` normalised `(x − min)/(max − min)` across cases (0 when all equal).
    pub normalised: Vec<Vec<f64>>,
    /// `[case]` sum of the normalised values.
    pub index: Vec<f64>,
    /// `[case]` rank, 1 = lowest index; equal indices (to rounding) share the lower rank.
    pub rank: Vec<usize>,
    /// `[case][quantity]` change of the aggregated RMS against case 1, percent.
    pub change_pct: Vec<Vec<f64>>,
}

impl VibrationIndex {
    /// Computes the index over the cases' RMS tables.
    pub fn compute(
        set: &IndexSet,
        cases: &[CaseResult],
        columns: &[usize],
        aggregation: Aggregation,
        weights: Option<&[f64]>,
    ) -> Self {
        let nq = columns.len();
        let aggregated: Vec<Vec<f64>> = cases
            .iter()
            .map(|c| {
                columns
                    .iter()
                    .map(|&q| {
                        let xs = c.rms.iter().map(|row| row[q]);
                        match aggregation {
                            Aggregation::Mean => xs.sum::<f64>() / c.rms.len() as f64,
                            Aggregation::Max => xs.fold(f64::NEG_INFINITY, f64::max),
                            Aggregation::WeightedMean => {
                                let w = weights.unwrap_or(&[]);
                                let sw: f64 = w.iter().sum();
                                xs.zip(w).map(|(x, w)| x * w).sum::<f64>() / sw
                            }
                        }
                    })
                    .collect()
            })
            .collect();
        let mut normalised = vec![vec![0.0; nq]; cases.len()];
        for q in 0..nq {
            let col = aggregated.iter().map(|a| a[q]);
            let lo = col.clone().fold(f64::INFINITY, f64::min);
            let hi = col.fold(f64::NEG_INFINITY, f64::max);
            for (c, a) in aggregated.iter().enumerate() {
                // Equal values across cases carry no ranking information.
                normalised[c][q] = if hi > lo {
                    (a[q] - lo) / (hi - lo)
                } else {
                    0.0
                };
            }
        }
        let index: Vec<f64> = normalised.iter().map(|r| r.iter().sum()).collect();
        // Competition ranking ("1224"): cases whose indices agree to rounding share a rank, so
        // mirror-image batteries (f → −f on a symmetric car) are not ranked by noise.
        let tie = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-12);
        let rank: Vec<usize> = index
            .iter()
            .map(|&x| 1 + index.iter().filter(|&&y| y < x && !tie(x, y)).count())
            .collect();
        let change_pct = aggregated
            .iter()
            .map(|a| {
                (0..nq)
                    .map(|q| {
                        let base = aggregated[0][q];
                        if base != 0.0 {
                            100.0 * (a[q] - base) / base
                        } else {
                            0.0
                        }
                    })
                    .collect()
            })
            .collect();
        VibrationIndex {
            set: set.name.clone(),
            quantities: set.quantities.clone(),
            aggregation,
            aggregated,
            normalised,
            index,
            rank,
            change_pct,
        }
    }
}

/// The result of [`Study::run`].
#[derive(Debug, Clone)]
pub struct StudyResult {
    /// Names of the study quantities (with units: `heave_m`, `roll_rad`, ...).
    pub quantities: Vec<String>,
    /// Their SI units (`m`, `rad`, `m/s²`, `N`, `1`).
    pub units: Vec<String>,
    /// The speeds, m/s.
    pub speeds_mps: Vec<f64>,
    /// The grid, Hz.
    pub freqs_hz: Vec<f64>,
    /// Per-case results, in case order.
    pub cases: Vec<CaseResult>,
    /// The index under each aggregation computed (mean, max, and weighted mean when weights
    /// were given).
    pub indices: Vec<VibrationIndex>,
    /// The aggregation that defines the headline index.
    pub aggregation: Aggregation,
}

impl StudyResult {
    /// The headline index (the first index set, under the study's aggregation).
    pub fn index(&self) -> &VibrationIndex {
        self.index_of(&self.indices[0].set)
            .unwrap_or(&self.indices[0])
    }

    /// The index of a named set under the study's aggregation.
    pub fn index_of(&self, set: &str) -> Option<&VibrationIndex> {
        self.indices
            .iter()
            .find(|i| i.set == set && i.aggregation == self.aggregation)
    }

    /// The column of a quantity in the RMS and PSD tables.
    pub fn column(&self, quantity: &str) -> Option<usize> {
        self.quantities.iter().position(|q| q == quantity)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A compact PSD set reads back the same values by `value` and by `row`: stored values on
    /// the band, zeros outside, and derived rows as their multiple of the base.
    #[test]
    fn compact_psds_read_back_consistently() {
        let n = 10;
        let factors: std::sync::Arc<[f64]> = (0..n).map(|k| 1.0 + k as f64).collect();
        let psds = SpeedPsds {
            speed_mps: 10.0,
            n_freqs: n,
            support: (2, 7),
            rows: vec![
                PsdRow::Stored(vec![1.0, 2.0, 3.0, 4.0, 5.0]),
                PsdRow::Derived {
                    of: 0,
                    scale: 1.0,
                    factors: Some(factors.clone()),
                },
                PsdRow::Derived {
                    of: 1,
                    scale: 0.5,
                    factors: None,
                },
            ],
        };
        assert_eq!(psds.len(), 3);
        assert_eq!(psds.support(), 2..7);
        for q in 0..3 {
            let row = psds.row(q);
            assert_eq!(row.len(), n);
            for (k, &x) in row.iter().enumerate() {
                assert_eq!(x.to_bits(), psds.value(q, k).to_bits(), "q {q} k {k}");
                let base = if (2..7).contains(&k) {
                    (k - 1) as f64
                } else {
                    0.0
                };
                let want = match q {
                    0 => base,
                    1 => factors[k] * base,
                    _ => 0.5 * factors[k] * base,
                };
                assert_eq!(x, want, "q {q} k {k}");
            }
        }
        assert_eq!(psds.value(3, 4), 0.0);
        assert_eq!(psds.rows().len(), 3);
    }
}
