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
