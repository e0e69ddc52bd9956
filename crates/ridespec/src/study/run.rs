//! Running a study: per case the vehicle, its static equilibrium, modes and FRF, then one
//! [`ResponseSweep`] over the road side shared by every case.

use super::definition::{prefix, Study};
use super::index::{Aggregation, VibrationIndex};
use super::results::{CaseResult, ComfortRow, QuantityStats, RoadHoldingRow, StudyResult};
use super::vehicle::CaseModel;
use crate::conventions::Corner;
use crate::error::{Error, Result};
use crate::frf::OutputFrf;
use crate::modal::modal_analysis;
use crate::model::full_car::outputs;
use crate::model::Unit;
use crate::spectral::{ResponseSweep, SpeedPsds, WeightedQuantity, Workspace};
use crate::statics::static_equilibrium;
use rayon::prelude::*;

/// Which speeds get their response PSD kept in the result.
#[derive(Debug, Clone, PartialEq)]
pub enum PsdSpeeds {
    /// Only the study's report speeds.
    Report,
    /// Every speed of the sweep.
    All,
}

impl Study {
    /// Runs the same study under the other formulation
    /// ([`Formulation::other`](crate::model::Formulation::other)), for a
    /// side-by-side comparison of what the corrections of the paper's equations change.
    ///
    /// # Errors
    ///
    /// As [`Study::run`].
    pub fn run_other_formulation(
        &self,
        psd_speeds: PsdSpeeds,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<StudyResult> {
        let other = Study {
            formulation: self.formulation.other(),
            ..self.clone()
        };
        other.run(psd_speeds, progress)
    }

    /// Runs the study. `progress` is called once per finished case with the number finished so
    /// far; it may be called from several threads.
    ///
    /// # Errors
    ///
    /// Those of [`Study::validate`]; for a case (key `cases[i]`), a vehicle that cannot be built,
    /// a tyre whose static load is not positive (the wheel lifts off), or a singular stiffness
    /// or dynamic stiffness.
    pub fn run(
        &self,
        psd_speeds: PsdSpeeds,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<StudyResult> {
        self.run_in_waves(psd_speeds, progress, self.cases.len(), &mut |_| Ok(()))
    }

    /// Runs the study as [`Study::run`] and hands every [`CaseResult`] to `sink` as soon as
    /// it is computed, in case order, before it goes into the result. The cases are computed
    /// in parallel in waves of one case per worker thread, so the sink holds at most one wave
    /// of them at a time: a sink that writes the bulky fields (the PSDs at every kept speed,
    /// the FRF, the statistics) and takes them out of the case (`std::mem::take`) keeps the
    /// memory of the run bounded whatever the number of cases. What the sink leaves in the
    /// case is in the result; the indices use only the RMS values.
    ///
    /// # Errors
    ///
    /// As [`Study::run`], and the first error of `sink` (no further case is computed).
    pub fn run_streaming<E: From<Error>>(
        &self,
        psd_speeds: PsdSpeeds,
        progress: &(dyn Fn(usize) + Sync),
        sink: &mut dyn FnMut(&mut CaseResult) -> std::result::Result<(), E>,
    ) -> std::result::Result<StudyResult, E> {
        let wave = rayon::current_num_threads().max(1);
        let mut sink_error = None;
        let result = self.run_in_waves(psd_speeds, progress, wave, &mut |case| {
            sink(case).map_err(|e| {
                sink_error = Some(e);
                // Stops the run; replaced by the sink's own error below.
                Error::invalid("sink", "stopped")
            })
        });
        match (result, sink_error) {
            (_, Some(e)) => Err(e),
            (r, None) => Ok(r?),
        }
    }

    /// The study, its cases computed in parallel `wave` at a time, each wave's results handed
    /// to `sink` in case order.
    fn run_in_waves(
        &self,
        psd_speeds: PsdSpeeds,
        progress: &(dyn Fn(usize) + Sync),
        wave: usize,
        sink: &mut dyn FnMut(&mut CaseResult) -> Result<()>,
    ) -> Result<StudyResult> {
        self.validate()?;
        let grid = self.grid.build()?;
        let freqs = grid.freqs_hz();

        let mut road = self.road_sweep(&self.vehicle, &self.road, &grid)?;
        let psd_speed_idx: Vec<usize> = match psd_speeds {
            PsdSpeeds::Report => self
                .report_speeds_mps
                .iter()
                .filter_map(|&v| self.speed_index(v))
                .collect(),
            PsdSpeeds::All => (0..self.speeds_mps.len()).collect(),
        };
        // Only the speeds whose PSDs are kept need their factors one by one.
        road.keep_psds_at(&psd_speed_idx)?;
        // The three ISO 2631-1 weighted comfort quantities follow the study's quantities (a
        // quarter car, a half car or a general model without a seat has none).
        let comfort_rows = match &self.family {
            None => Some(self.comfort_rows()?),
            Some(f) => {
                let model = f.model.linear_model()?;
                f.comfort_rows(&f.quantities(&f.model)?, &model)
            }
        };
        let has_comfort = comfort_rows.is_some();
        let comfort: Vec<WeightedQuantity> = comfort_rows
            .unwrap_or_default()
            .into_iter()
            .zip(self.comfort_factors(freqs)?)
            .map(|(quantity, gain_sq)| WeightedQuantity { quantity, gain_sq })
            .collect();
        // Then the full car's road-holding quantities, unweighted: the four suspension travels
        // and the four dynamic tyre forces (they do not depend on the battery position).
        let road_holding_rows = self.family.is_none();
        let extras: Vec<WeightedQuantity> = comfort
            .into_iter()
            .chain(
                Corner::ALL
                    .iter()
                    .map(|&c| outputs::suspension_deflection(&self.vehicle, c))
                    .chain(
                        Corner::ALL
                            .iter()
                            .map(|&c| outputs::tyre_force(&self.vehicle, c)),
                    )
                    .map(|quantity| WeightedQuantity {
                        quantity: quantity.padded(self.vehicle.n_dofs()),
                        gain_sq: vec![1.0; freqs.len()],
                    })
                    .filter(|_| road_holding_rows),
            )
            .collect();
        let done = std::sync::atomic::AtomicUsize::new(0);
        // Each wave's results are kept in order, so that the error reported is the first
        // case's whatever the number of threads.
        let mut cases: Vec<CaseResult> = Vec::with_capacity(self.cases.len());
        for start in (0..self.cases.len()).step_by(wave.max(1)) {
            let end = (start + wave.max(1)).min(self.cases.len());
            let computed: Vec<CaseResult> = self.cases[start..end]
                .par_iter()
                .enumerate()
                .map(|(k, case)| (start + k, case))
                .map_init(Workspace::new, |ws, (i, case)| -> Result<CaseResult> {
                    let at_case = |e: Error| match e {
                        Error::InvalidParameter { .. } => e,
                        other => Error::invalid(format!("cases[{i}]"), other.to_string()),
                    };
                    let overflow = |what: &str| overflow(i, what);
                    let CaseModel {
                        model,
                        static_q,
                        static_tyre_loads_n,
                        quantities,
                        frf_rows,
                    } = match &self.family {
                        Some(f) => f.case_model(self, i, case).map_err(at_case)?,
                        None => self.full_car_case(i, case)?,
                    };
                    let modal = modal_analysis(&model).map_err(at_case)?;
                    // Each worker keeps its workspace (kernel coefficients, FRF) from case to case.
                    let frf = ws.frf(&model, &grid).map_err(at_case)?;
                    let sweep = ResponseSweep::from_frf_in(&road, &frf, &quantities, &extras, ws)
                        .map_err(at_case)?;
                    // The paper's FRF rows (heave, roll, pitch; the model's own for the other
                    // families) for the files and figures.
                    let body_frf: Vec<OutputFrf> = frf_rows
                        .iter()
                        .map(|q| frf.output(q))
                        .collect::<Result<_>>()?;
                    let nq = quantities.len();
                    let mut rms: Vec<Vec<f64>> = Vec::with_capacity(self.speeds_mps.len());
                    let mut comfort = Vec::with_capacity(self.speeds_mps.len());
                    let mut road_holding = Vec::with_capacity(self.speeds_mps.len());
                    let nc = if has_comfort { 3 } else { 0 };
                    for (root, &v) in sweep.rms().into_iter().zip(&self.speeds_mps) {
                        if has_comfort {
                            comfort.push(ComfortRow::new(v, root[nq], root[nq + 1], root[nq + 2]));
                        }
                        if road_holding_rows {
                            let at = |k: usize| -> [f64; 4] {
                                std::array::from_fn(|c| root[nq + nc + 4 * k + c])
                            };
                            road_holding.push(RoadHoldingRow::new(
                                v,
                                at(0),
                                at(1),
                                &static_tyre_loads_n,
                            ));
                        }
                        rms.push(root[..nq].to_vec());
                    }
                    if rms.iter().flatten().any(|v| !v.is_finite()) {
                        return Err(overflow("RMS response"));
                    }
                    let psd: Vec<SpeedPsds> = psd_speed_idx
                        .iter()
                        .map(|&s| sweep.psds(s))
                        .collect::<Result<_>>()?;
                    let stats = psd
                        .iter()
                        .map(|p| {
                            let spectral = sweep.spectral_stats(p);
                            let per = quantities
                                .iter()
                                .zip(spectral)
                                .map(|(q, s)| {
                                    QuantityStats::from_spectral(q, s, &static_tyre_loads_n)
                                })
                                .collect();
                            (p.speed_mps, per)
                        })
                        .collect();
                    sweep.recycle(ws);
                    ws.recycle_frf(frf);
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
                        road_holding,
                        stats,
                    })
                })
                .collect::<Vec<Result<CaseResult>>>()
                .into_iter()
                .collect::<Result<_>>()?;
            for mut c in computed {
                sink(&mut c)?;
                cases.push(c);
            }
        }

        let reference = self.reference_quantities()?;
        let names: Vec<String> = reference.iter().map(|q| q.name.clone()).collect();
        let units: Vec<Unit> = reference.iter().map(|q| q.unit).collect();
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

impl Study {
    /// Case `i` of the full car: the battery moved, the model built, its static equilibrium
    /// (every tyre loaded) and the study's quantities.
    fn full_car_case(&self, i: usize, case: &super::Case) -> Result<CaseModel> {
        let car = self.vehicle.with_battery_at(case.e_m, case.f_m);
        let model = car
            .linear_model(self.formulation)
            .map_err(|e| prefix(&format!("cases[{i}]"), e))?;
        let static_q = static_equilibrium(&model).map_err(|e| match e {
            Error::InvalidParameter { .. } => e,
            other => Error::invalid(format!("cases[{i}]"), other.to_string()),
        })?;
        if static_q.iter().any(|v| !v.is_finite()) {
            return Err(overflow(i, "static equilibrium"));
        }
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
        let frf_rows = outputs::body_displacements()
            .into_iter()
            .map(|q| q.padded(model.n_dofs()))
            .collect();
        Ok(CaseModel {
            model,
            static_q,
            static_tyre_loads_n,
            quantities,
            frf_rows,
        })
    }
}

/// Case `i`'s `what` is not a finite number.
fn overflow(i: usize, what: &str) -> Error {
    Error::invalid(
        format!("cases[{i}]"),
        format!(
            "the {what} is not a finite number: the vehicle's parameters are too large or too \
             small for the arithmetic (an overflow to infinity or NaN)"
        ),
    )
}
