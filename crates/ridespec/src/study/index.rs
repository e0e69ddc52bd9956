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
    /// `[case]` the baseline-normalised index `(1/n_q) Σ_q A_q(case) / A_q(case 1)` (issue 12;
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

#[cfg(test)]
mod tests {
    use crate::study::{GridSpec, PsdSpeeds, Study};

    /// The baseline-normalised index is 1 + the mean percent change against case 1 over the
    /// set's quantities, is 1 at case 1, and is the same for every case that remains when a
    /// case is dropped from the study (the min–max index of the remaining cases changes).
    #[test]
    fn baseline_index_does_not_depend_on_the_other_cases() {
        let mut study = Study::paper();
        study.speeds_mps = vec![5.0, 20.0, 35.0];
        study.report_speeds_mps = vec![];
        study.grid = GridSpec {
            points: 256,
            ..GridSpec::default()
        };
        let full = study.run(PsdSpeeds::Report, &|_| {}).unwrap();
        let mut fewer = study.clone();
        fewer.cases.remove(5); // case 6, the most forward battery
        let part = fewer.run(PsdSpeeds::Report, &|_| {}).unwrap();
        for set in ["paper", "battery-comfort"] {
            let a = full.index_of(set).unwrap();
            let b = part.index_of(set).unwrap();
            assert_eq!(a.baseline_index[0], 1.0);
            for (c, &x) in a.baseline_index.iter().enumerate() {
                let mean_change: f64 =
                    a.change_pct[c].iter().sum::<f64>() / a.quantities.len() as f64;
                assert!((x - (1.0 + mean_change / 100.0)).abs() < 1e-12, "{set} {c}");
            }
            let kept: Vec<f64> = (0..9)
                .filter(|&c| c != 5)
                .map(|c| a.baseline_index[c])
                .collect();
            for (x, y) in kept.iter().zip(&b.baseline_index) {
                assert!((x - y).abs() <= 1e-14 * x, "{set}: {x} vs {y}");
            }
            let ranks: Vec<usize> = {
                let mut order: Vec<usize> = (0..8).collect();
                order.sort_by(|&i, &j| kept[i].total_cmp(&kept[j]));
                let mut r = vec![0; 8];
                for (pos, &i) in order.iter().enumerate() {
                    r[i] = pos + 1;
                }
                r
            };
            // No ties among these cases except mirror pairs, which share the lower rank.
            for (c, (&got, &want)) in b.baseline_rank.iter().zip(&ranks).enumerate() {
                assert!(got <= want, "{set} case {c}: {got} vs {want}");
            }
            // Case 6 holds an extreme of the paper set's quantities: without it the min–max
            // index of the remaining cases moves.
            let moved = (0..9)
                .filter(|&c| c != 5)
                .zip(&b.index)
                .any(|(c, y)| (a.index[c] - y).abs() > 1e-6);
            assert!(moved || set != "paper", "{set}");
        }
    }
}
