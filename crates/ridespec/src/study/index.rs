//! The compound vibration index: each case's RMS reduced over speeds, normalised across cases,
//! summed over an index set's quantities and ranked (paper Fig. 10).

use super::definition::IndexSet;
use super::results::CaseResult;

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
    /// `[case]` the baseline-normalised index `(1/n_q) Σ_q A_q(case) / A_q(case 1)` (SPEC §11;
    /// a quantity whose case-1 value is 0 adds 0). It does not depend on which other cases are
    /// in the set; case 1 has 1.
    pub baseline_index: Vec<f64>,
    /// `[case]` rank by [`VibrationIndex::baseline_index`], as [`VibrationIndex::rank`].
    pub baseline_rank: Vec<usize>,
}

/// Aggregates one case's RMS over speeds (`rms[speed][quantity]`) for the quantity at column
/// `q`.
pub(crate) fn aggregate(
    rms: &[Vec<f64>],
    q: usize,
    aggregation: Aggregation,
    weights: Option<&[f64]>,
) -> f64 {
    let xs = rms.iter().map(|row| row[q]);
    match aggregation {
        Aggregation::Mean => xs.sum::<f64>() / rms.len() as f64,
        Aggregation::Max => xs.fold(f64::NEG_INFINITY, f64::max),
        Aggregation::WeightedMean => {
            let w = weights.unwrap_or(&[]);
            let sw: f64 = w.iter().sum();
            xs.zip(w).map(|(x, w)| x * w).sum::<f64>() / sw
        }
    }
}

/// The paper's min–max index of each case from the aggregated RMS `[case][quantity]`: the
/// normalised values `(x − min)/(max − min)` per quantity (0 when all equal) and their sums.
pub(crate) fn min_max_index(aggregated: &[Vec<f64>]) -> (Vec<Vec<f64>>, Vec<f64>) {
    let nq = aggregated.first().map_or(0, Vec::len);
    let mut normalised = vec![vec![0.0; nq]; aggregated.len()];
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
    let index = normalised.iter().map(|r| r.iter().sum()).collect();
    (normalised, index)
}

/// The baseline-normalised index of each case from the aggregated RMS `[case][quantity]`,
/// against `baseline[quantity]` (a quantity whose baseline value is 0 adds 0).
pub(crate) fn baseline_index(aggregated: &[Vec<f64>], baseline: &[f64]) -> Vec<f64> {
    let n = baseline.len().max(1) as f64;
    aggregated
        .iter()
        .map(|a| {
            a.iter()
                .zip(baseline)
                .filter(|(_, &b)| b != 0.0)
                .map(|(x, b)| x / b)
                .sum::<f64>()
                / n
        })
        .collect()
}

/// Competition ranking ("1224"), 1 = lowest: values that agree to a relative 1e-9 share the
/// lower rank, so mirror-image batteries (f → −f on a symmetric car) are not ranked by noise.
pub(crate) fn competition_rank(values: &[f64]) -> Vec<usize> {
    let tie = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-12);
    values
        .iter()
        .map(|&x| 1 + values.iter().filter(|&&y| y < x && !tie(x, y)).count())
        .collect()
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
                    .map(|&q| aggregate(&c.rms, q, aggregation, weights))
                    .collect()
            })
            .collect();
        let (normalised, index) = min_max_index(&aggregated);
        let rank = competition_rank(&index);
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
        let baseline = aggregated.first().cloned().unwrap_or_default();
        let baseline_index = baseline_index(&aggregated, &baseline);
        let baseline_rank = competition_rank(&baseline_index);
        VibrationIndex {
            set: set.name.clone(),
            quantities: set.quantities.clone(),
            aggregation,
            aggregated,
            normalised,
            index,
            rank,
            change_pct,
            baseline_index,
            baseline_rank,
        }
    }
}
