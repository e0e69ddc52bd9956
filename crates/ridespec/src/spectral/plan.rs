//! The row plan: which quantity's response is a fixed multiple of another's.
//!
//! A quantity whose FRF is `s·(jω)^p` times an earlier base quantity's
//! ([`OutputRow::proportional_to`]: velocities and accelerations of a displacement, tyre forces
//! and load ratios of a tyre deflection) has the PSD `s²ω^{2p}·G_base`, and a frequency-weighted
//! quantity has `|W(f)|²` times its quantity's. Every consequence of that lives here: the kernel
//! scales the base's coefficients instead of forming a quadratic form ([`KernelRow::Scaled`],
//! [`KernelRow::Multiple`]), the compact PSDs keep the multiple instead of the values
//! ([`Derived`]), and the spectral moments of a derivative come from the base's
//! (`m_n = s²(2π)^{2p}·M_{n+2p}`).

use super::kernel::{KernelRow, SpectralKernel, SumSource, SumTerm};
use super::psds::SpeedPsds;
use super::speed_factors::InputSpectra;
use super::sweep::{WeightedQuantity, WeightedSum};
use crate::frf::Frf;
use crate::model::OutputRow;
use crate::stats::{self, SpectralStats};
use std::sync::Arc;

/// How each kernel row of a vehicle is made. The rows are the quantities, in order, then any
/// weighted quantity's quantity that no base covers, then the weighted quantities (`|W|²` times
/// their quantity).
#[derive(Debug, Clone)]
pub(crate) struct RowPlan {
    pub(super) rows: Vec<PlannedRow>,
}

#[derive(Debug, Clone)]
pub(super) enum PlannedRow {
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
        factors: Arc<[f64]>,
        derivative: Option<(f64, u32)>,
    },
    /// A sum of weighted rows ([`WeightedSum`]): each term an earlier base times its factors,
    /// or a quantity no base covers, evaluated for the sum alone.
    Sum(Vec<SumTerm>),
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

/// A row kept as a multiple of an earlier one: `scale·factors[k]` times row `of` at grid
/// index k (`factors` absent: 1).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Derived {
    pub(super) of: usize,
    pub(super) scale: f64,
    pub(super) factors: Option<Arc<[f64]>>,
}

impl Derived {
    /// The value at grid index `k` from the base's value there.
    pub(super) fn at(&self, k: usize, base: f64) -> f64 {
        let a = self.factors.as_ref().map_or(1.0, |f| f[k]);
        self.scale * (a * base)
    }

    /// Turns the base's values on the grid indices `k0..k0 + out.len()` into this row's, in
    /// place (the same arithmetic as [`Derived::at`]).
    pub(super) fn apply(&self, k0: usize, out: &mut [f64]) {
        let scale = self.scale;
        match &self.factors {
            Some(f) => {
                for (o, &a) in out.iter_mut().zip(&f[k0..]) {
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
}

/// One quantity's PSD in a [`SpeedPsds`].
#[derive(Debug, Clone, PartialEq)]
pub(super) enum PsdRow {
    /// The values on the band.
    Stored(Vec<f64>),
    /// A multiple of an earlier quantity's PSD.
    Derived(Derived),
}

impl RowPlan {
    /// The plan for `quantities` followed by `weighted`, on a grid with angular frequencies
    /// `omega`.
    pub(super) fn new(
        quantities: &[OutputRow],
        weighted: &[WeightedQuantity],
        omega: &[f64],
    ) -> Self {
        Self::with_sums(quantities, weighted, &[], omega)
    }

    /// The plan for `quantities`, then `weighted`, then one row per sum of `sums`.
    pub(super) fn with_sums(
        quantities: &[OutputRow],
        weighted: &[WeightedQuantity],
        sums: &[WeightedSum],
        omega: &[f64],
    ) -> Self {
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
        let mut weighted_rows = Vec::new();
        for wq in weighted {
            let w = &wq.gain_sq;
            let (of, d) = place(&wq.quantity, &mut rows);
            let factors: Arc<[f64]> = match d {
                Some(d) => factors_of(d).iter().zip(w).map(|(a, b)| a * b).collect(),
                None => w.as_slice().into(),
            };
            weighted_rows.push(PlannedRow::Scaled {
                of,
                factors,
                derivative: None,
            });
        }
        rows.extend(weighted_rows);
        for sum in sums {
            let terms = sum
                .terms
                .iter()
                .map(|wq| {
                    let w = &wq.gain_sq;
                    let base = base_ids.iter().find_map(|&b| match &rows[b] {
                        PlannedRow::Base(base) => wq
                            .quantity
                            .proportional_to(base)
                            .map(|(s, p)| (b, (s * s, p))),
                        _ => None,
                    });
                    match base {
                        Some((of, d)) => SumTerm {
                            source: SumSource::Row(of),
                            factors: factors_of(d).iter().zip(w).map(|(a, b)| a * b).collect(),
                        },
                        None => SumTerm {
                            source: SumSource::Response(wq.quantity.clone()),
                            factors: w.as_slice().into(),
                        },
                    }
                })
                .collect();
            rows.push(PlannedRow::Sum(terms));
        }
        RowPlan { rows }
    }

    /// Number of rows (at least the quantities and the weighted quantities).
    pub(super) fn len(&self) -> usize {
        self.rows.len()
    }

    /// The kernel rows: a base from the system's FRF, a derived row from its base's.
    pub(super) fn kernel_rows<'a>(&'a self, frf: &'a Frf) -> Vec<KernelRow<'a>> {
        self.rows
            .iter()
            .map(|r| match r {
                PlannedRow::Multiple { of, s2 } => KernelRow::Multiple {
                    of: *of,
                    scale: *s2,
                },
                PlannedRow::Scaled { of, factors, .. } => KernelRow::Scaled { of: *of, factors },
                PlannedRow::Base(q) => KernelRow::Response { frf, row: q },
                PlannedRow::Sum(terms) => KernelRow::Sum { terms, frf },
            })
            .collect()
    }

    /// The PSDs of the first `nq` rows (the quantities) at one speed: each base row's on the
    /// road's band, each derived row as its multiple of the base.
    pub(super) fn psds(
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
                PlannedRow::Base(_) | PlannedRow::Sum(_) => {
                    PsdRow::Stored(kernel.psd_on_band(road, i))
                }
                PlannedRow::Multiple { of, s2 } => PsdRow::Derived(Derived {
                    of: *of,
                    scale: *s2,
                    factors: None,
                }),
                PlannedRow::Scaled { of, factors, .. } => PsdRow::Derived(Derived {
                    of: *of,
                    scale: 1.0,
                    factors: Some(factors.clone()),
                }),
            })
            .collect();
        let band = road.support();
        SpeedPsds::new(speed_mps, n_freqs, (band.start, band.end), rows)
    }

    /// The spectral statistics of each quantity at one speed from its PSD in `psds` (zero
    /// outside the road's band). A quantity that is `s²ω^{2p}` times a base takes its moments
    /// from the base's: `m_n = s²(2π)^{2p}·M_{n+2p}` (one pass over each base instead of one per
    /// quantity).
    pub(super) fn spectral_stats(
        &self,
        psds: &SpeedPsds,
        freqs: &[f64],
        weights: &[f64],
    ) -> Vec<SpectralStats> {
        let nq = psds.len();
        let r = psds.support();
        // The highest moment each base needs: 4 + 2p over the rows derived from it.
        let mut order = vec![None::<u32>; nq];
        for row in &self.rows[..nq] {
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
        (0..nq)
            .map(|i| match (self.rows[i].derivative(), &moments[i]) {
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
            })
            .collect()
    }
}
