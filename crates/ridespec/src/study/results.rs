//! What a study computes: per case the static state, modes, FRF, RMS, PSDs, comfort and
//! statistics; per study the indices.

use super::definition::Case;
use super::index::{Aggregation, VibrationIndex};
use crate::comfort::{self, Axis, ComfortCategory};
use crate::conventions::GRAVITY;
use crate::frf::OutputFrf;
use crate::modal::ModalAnalysis;
use crate::model::{OutputRow, Unit};
use crate::spectral::SpeedPsds;
use crate::stats::{self, SpectralStats};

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

/// Road holding at one speed, per corner (fr, fl, rr, rl): the RMS of the suspension travel
/// and of the dynamic tyre force, and what the tyre force means for grip under a zero-mean
/// Gaussian assumption ([`stats::road_holding_margin`], [`stats::lift_off_probability`]).
/// Every study computes it, whatever its `outputs`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadHoldingRow {
    /// The speed, m/s.
    pub speed_mps: f64,
    /// RMS of the suspension travel `t_i·[z, φ, θ] − z_i`, m.
    pub suspension_travel_rms_m: [f64; 4],
    /// RMS of the dynamic tyre force, N.
    pub tyre_force_rms_n: [f64; 4],
    /// `σ_F / F_static` ([`stats::dynamic_load_coefficient`]).
    pub dynamic_load_coefficient: [f64; 4],
    /// `F_static / σ_F` ([`stats::road_holding_margin`]), in standard deviations.
    pub road_holding_margin: [f64; 4],
    /// `P(F_dyn < −F_static)` ([`stats::lift_off_probability`]).
    pub lift_off_probability: [f64; 4],
}

impl RoadHoldingRow {
    /// The row from the RMS values and the case's static tyre loads (N, per corner).
    pub fn new(
        speed_mps: f64,
        suspension_travel_rms_m: [f64; 4],
        tyre_force_rms_n: [f64; 4],
        static_tyre_loads_n: &[f64],
    ) -> Self {
        let load = |c: usize| static_tyre_loads_n.get(c).copied().unwrap_or(f64::NAN);
        RoadHoldingRow {
            speed_mps,
            suspension_travel_rms_m,
            tyre_force_rms_n,
            dynamic_load_coefficient: std::array::from_fn(|c| {
                stats::dynamic_load_coefficient(tyre_force_rms_n[c], load(c))
            }),
            road_holding_margin: std::array::from_fn(|c| {
                stats::road_holding_margin(tyre_force_rms_n[c], load(c))
            }),
            lift_off_probability: std::array::from_fn(|c| {
                stats::lift_off_probability(tyre_force_rms_n[c], load(c))
            }),
        }
    }

    /// The corner with the smallest road-holding margin (the first of equal ones).
    pub fn worst_corner(&self) -> usize {
        (0..4).fold(0, |w, c| {
            if self.road_holding_margin[c] < self.road_holding_margin[w] {
                c
            } else {
                w
            }
        })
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
        let lift_off_probability = q
            .kind
            .tyre_force_corner()
            .and_then(|c| static_tyre_loads_n.get(c.index()))
            .map(|&load| stats::lift_off_probability(spectral.rms, load));
        let prob_abs_exceeds_g = q
            .unit
            .is_linear_acceleration()
            .then(|| stats::prob_abs_exceeds(spectral.rms, ACC_THRESHOLD_M_S2));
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
    /// Suspension travel and dynamic tyre load at every speed of the sweep.
    pub road_holding: Vec<RoadHoldingRow>,
    /// Spectral statistics at the speeds whose PSDs are kept: `(speed, [quantity])`.
    pub stats: Vec<(f64, Vec<QuantityStats>)>,
}

/// The result of [`Study::run`](super::Study::run).
#[derive(Debug, Clone)]
pub struct StudyResult {
    /// Names of the study quantities (with units: `heave_m`, `roll_rad`, ...).
    pub quantities: Vec<String>,
    /// Their SI units (`m`, `rad`, `m/s²`, `N`, `1`).
    pub units: Vec<Unit>,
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

impl StudyResult {
    /// The mean over speeds of case `case`'s RMS of the quantity at column `col` (NaN for a
    /// column or case that does not exist).
    pub fn mean_rms(&self, case: usize, col: usize) -> f64 {
        let Some(c) = self.cases.get(case) else {
            return f64::NAN;
        };
        let xs: Vec<f64> = c
            .rms
            .iter()
            .filter_map(|row| row.get(col).copied())
            .collect();
        if xs.len() != c.rms.len() || xs.is_empty() {
            return f64::NAN;
        }
        xs.iter().sum::<f64>() / xs.len() as f64
    }

    /// Per case, the change of [`StudyResult::mean_rms`] against case 1, percent (0 for case
    /// 1; NaN where case 1's value is 0).
    pub fn change_vs_case_1_pct(&self, col: usize) -> Vec<f64> {
        let base = self.mean_rms(0, col);
        (0..self.cases.len())
            .map(|c| {
                if base == 0.0 {
                    f64::NAN
                } else {
                    100.0 * (self.mean_rms(c, col) - base) / base
                }
            })
            .collect()
    }
}

/// The spread of one index quantity across the cases: what the min–max normalisation of
/// the paper's index hides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Smallest aggregated RMS over the cases, in the quantity's unit.
    pub min: f64,
    /// Largest aggregated RMS over the cases.
    pub max: f64,
    /// `max − min`.
    pub absolute: f64,
    /// `100·(max − min) / A(case 1)`, percent (NaN when case 1's value is 0).
    pub pct_of_case_1: f64,
}

impl VibrationIndex {
    /// Per index quantity, the spread of the aggregated RMS across the cases. The index maps
    /// each quantity's `[min, max]` onto `[0, 1]` whatever its width: a spread of 0.2 % and one
    /// of 20 % give the same index range.
    pub fn spread(&self) -> Vec<Spread> {
        let nq = self.quantities.len();
        (0..nq)
            .map(|q| {
                let col = self.aggregated.iter().filter_map(|a| a.get(q).copied());
                let min = col.clone().fold(f64::INFINITY, f64::min);
                let max = col.fold(f64::NEG_INFINITY, f64::max);
                let base = self.aggregated.first().and_then(|a| a.get(q)).copied();
                let absolute = max - min;
                Spread {
                    min,
                    max,
                    absolute,
                    pct_of_case_1: match base {
                        Some(b) if b != 0.0 => 100.0 * absolute / b,
                        _ => f64::NAN,
                    },
                }
            })
            .collect()
    }
}

impl super::Study {
    /// The speed at which one-line summaries quote per-speed values (the comfort category):
    /// the middle report speed (the lower of the two middle ones), or the middle speed of the
    /// sweep when there are no report speeds, m/s.
    pub fn headline_speed_mps(&self) -> f64 {
        let pick = |v: &[f64]| v.get(v.len().saturating_sub(1) / 2).copied();
        let mut report = self.report_speeds_mps.clone();
        report.sort_by(f64::total_cmp);
        pick(&report)
            .or_else(|| pick(&self.speeds_mps))
            .unwrap_or(f64::NAN)
    }
}
