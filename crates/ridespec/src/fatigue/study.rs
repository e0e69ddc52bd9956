//! Spectral fatigue over a study: every case, speed, quantity and method, and the aggregate over
//! a speed distribution.

use super::methods::{damage_rate, life_s, Method};
use super::moments::FatigueMoments;
use super::sn::SnCurve;
use crate::error::{self, Error, Result};
use crate::model::Unit;
use crate::spectral::{ResponseSweep, Workspace};
use crate::study::Study;
use rayon::prelude::*;

/// What to compute: which quantities, with which S–N curves and methods, and the speed
/// distribution of the aggregate.
#[derive(Debug, Clone, PartialEq)]
pub struct FatigueSpec {
    /// The S–N curve of every quantity that `curves` does not name; `None`: only the quantities
    /// of `curves` (or of `quantities`, each of which then needs a curve).
    pub default_curve: Option<SnCurve>,
    /// S–N curves of named quantities (`tyre_force_fl_n`).
    pub curves: Vec<(String, SnCurve)>,
    /// The quantities, by name; `None`: every force quantity (unit N) of the model when
    /// `default_curve` is given, else the quantities that `curves` names.
    pub quantities: Option<Vec<String>>,
    /// The methods, in the order of the output.
    pub methods: Vec<Method>,
    /// The fraction of driving time spent at each speed of the sweep (any non-negative
    /// weights, normalised to sum 1); `None`: the study's speed weights, else uniform.
    pub speed_weights: Option<Vec<f64>>,
}

impl Default for FatigueSpec {
    /// No curve, no quantity, every method, the study's speed weights.
    fn default() -> Self {
        FatigueSpec {
            default_curve: None,
            curves: Vec::new(),
            quantities: None,
            methods: Method::ALL.to_vec(),
            speed_weights: None,
        }
    }
}

/// Where the weights of the speed aggregate came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WeightSource {
    /// [`FatigueSpec::speed_weights`].
    Fatigue,
    /// The study's speed weights ([`Study::speed_weights`]).
    Study,
    /// None given: every speed of the sweep equally long.
    Uniform,
}

impl WeightSource {
    /// The name used in files (`fatigue`, `study`, `uniform`).
    pub fn name(self) -> &'static str {
        match self {
            WeightSource::Fatigue => "fatigue",
            WeightSource::Study => "study",
            WeightSource::Uniform => "uniform",
        }
    }
}

/// The damage of one case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseFatigue {
    /// 1-based case number.
    pub number: usize,
    /// Damage rate, 1/s, `[quantity][speed][method]`.
    pub damage_rate_per_s: Vec<Vec<Vec<f64>>>,
    /// Damage rate over the speed distribution, 1/s, `[quantity][method]`:
    /// `Σ_s w_s·D_s` with the normalised weights [`StudyFatigue::weights`].
    pub aggregate_per_s: Vec<Vec<f64>>,
}

/// The result of [`Study::fatigue`].
#[derive(Debug, Clone, PartialEq)]
pub struct StudyFatigue {
    /// The quantities, by name.
    pub quantities: Vec<String>,
    /// Their S–N curves.
    pub curves: Vec<SnCurve>,
    /// The speeds of the sweep, m/s.
    pub speeds_mps: Vec<f64>,
    /// The time fraction at each speed (sum 1).
    pub weights: Vec<f64>,
    /// Where the weights came from.
    pub weight_source: WeightSource,
    /// The methods.
    pub methods: Vec<Method>,
    /// Per case, in case order.
    pub cases: Vec<CaseFatigue>,
}

impl StudyFatigue {
    /// The mean speed of the distribution `Σ_s w_s·v_s`, m/s: the distance per second of the
    /// aggregate.
    pub fn mean_speed_mps(&self) -> f64 {
        self.weights
            .iter()
            .zip(&self.speeds_mps)
            .map(|(w, v)| w * v)
            .sum()
    }

    /// The shortest aggregate life, s, and where: `(case index, quantity index, method)`;
    /// `None` when nothing does damage.
    pub fn shortest_life(&self) -> Option<(usize, usize, Method, f64)> {
        let mut best: Option<(usize, usize, Method, f64)> = None;
        for (c, case) in self.cases.iter().enumerate() {
            for (q, per) in case.aggregate_per_s.iter().enumerate() {
                for (&m, &d) in self.methods.iter().zip(per) {
                    let life = life_s(d);
                    if life.is_finite() && best.is_none_or(|b| life < b.3) {
                        best = Some((c, q, m, life));
                    }
                }
            }
        }
        best
    }
}

impl Study {
    /// The quantities of `spec` with their S–N curves, checked against this study's model:
    /// what [`Study::fatigue`] computes, for a front end to check before a long run.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] with the study-file key: `fatigue.methods` when it is empty
    /// or names a method twice, `fatigue.quantities[i]` for a quantity the model does not have
    /// or that has no S–N curve, `fatigue.sn.<name>` for a curve of an unknown quantity,
    /// `fatigue.k` when no quantity results, `fatigue.speed_weights` (or `[i]`) for weights of
    /// the wrong length, negative, not finite, or all zero; the vehicle's errors.
    pub fn fatigue_quantities(&self, spec: &FatigueSpec) -> Result<Vec<(String, SnCurve)>> {
        if spec.methods.is_empty() {
            return Err(Error::invalid(
                "fatigue.methods",
                "give at least one method",
            ));
        }
        for (i, m) in spec.methods.iter().enumerate() {
            if spec.methods[..i].contains(m) {
                return Err(Error::invalid(
                    format!("fatigue.methods[{i}]"),
                    format!("`{m}` is given twice; keep one"),
                ));
            }
        }
        self.fatigue_weights(spec)?;
        let all = Study {
            outputs: None,
            ..self.clone()
        }
        .reference_quantities()?;
        let known = |n: &str| all.iter().any(|q| q.name == n);
        let names: Vec<String> = all.iter().map(|q| q.name.clone()).collect();
        for (name, _) in &spec.curves {
            if !known(name) {
                return Err(Error::invalid(
                    format!("fatigue.sn.{name}"),
                    format!("unknown quantity `{name}`; known: {}", names.join(", ")),
                ));
            }
        }
        let chosen: Vec<String> = match (&spec.quantities, &spec.default_curve) {
            (Some(list), _) => {
                for (i, n) in list.iter().enumerate() {
                    if !known(n) {
                        return Err(Error::invalid(
                            format!("fatigue.quantities[{i}]"),
                            format!("unknown quantity `{n}`; known: {}", names.join(", ")),
                        ));
                    }
                    if list[..i].contains(n) {
                        return Err(Error::invalid(
                            format!("fatigue.quantities[{i}]"),
                            format!("`{n}` is given twice; keep one"),
                        ));
                    }
                }
                list.clone()
            }
            (None, Some(_)) => all
                .iter()
                .filter(|q| q.unit == Unit::Newton)
                .map(|q| q.name.clone())
                .collect(),
            (None, None) => all
                .iter()
                .filter(|q| spec.curves.iter().any(|(n, _)| n == &q.name))
                .map(|q| q.name.clone())
                .collect(),
        };
        if chosen.is_empty() {
            return Err(Error::invalid(
                "fatigue.k",
                "no quantity to assess: give a default S–N curve (`k` and `c`) for every force \
                 quantity, or a curve per quantity in `[fatigue.sn]`",
            ));
        }
        chosen
            .into_iter()
            .enumerate()
            .map(|(i, name)| {
                let curve = spec
                    .curves
                    .iter()
                    .find(|(n, _)| n == &name)
                    .map(|(_, c)| *c)
                    .or(spec.default_curve)
                    .ok_or_else(|| {
                        Error::invalid(
                            format!("fatigue.quantities[{i}]"),
                            format!(
                                "`{name}` has no S–N curve: give `[fatigue.sn.{name}]` or a \
                                 default `k` and `c`"
                            ),
                        )
                    })?;
                Ok((name, curve))
            })
            .collect()
    }

    /// The normalised speed weights of `spec` and where they came from.
    fn fatigue_weights(&self, spec: &FatigueSpec) -> Result<(Vec<f64>, WeightSource)> {
        let n = self.speeds_mps.len();
        let (raw, source, key) = match (&spec.speed_weights, &self.speed_weights) {
            (Some(w), _) => (w.clone(), WeightSource::Fatigue, "fatigue.speed_weights"),
            (None, Some(w)) => (w.clone(), WeightSource::Study, "index.speed_weights"),
            (None, None) => (vec![1.0; n], WeightSource::Uniform, "fatigue.speed_weights"),
        };
        if raw.len() != n {
            return Err(Error::invalid(
                key,
                format!("needs one weight per speed ({n}), got {}", raw.len()),
            ));
        }
        for (i, &w) in raw.iter().enumerate() {
            error::non_negative(&format!("{key}[{i}]"), w)?;
        }
        let sum: f64 = raw.iter().sum();
        if !(sum > 0.0 && sum.is_finite()) {
            return Err(Error::invalid(key, "the weights must not all be zero"));
        }
        Ok((raw.iter().map(|w| w / sum).collect(), source))
    }

    /// Spectral fatigue of every case: for each quantity of [`Study::fatigue_quantities`], each
    /// speed of the sweep and each method, the damage rate from the quantity's response PSD
    /// on the study's grid (moments over the integration band, as the RMS), and the aggregate
    /// over the speed distribution.
    ///
    /// # Errors
    ///
    /// Those of [`Study::fatigue_quantities`] and [`Study::validate`]; for a case (`cases[i]`),
    /// a vehicle that cannot be built or whose wheel lifts off; a damage rate that overflows
    /// (`fatigue.k`, see [`damage_rate`]).
    pub fn fatigue(&self, spec: &FatigueSpec) -> Result<StudyFatigue> {
        self.validate()?;
        self.full_car_only("fatigue")?;
        let chosen = self.fatigue_quantities(spec)?;
        let (weights, weight_source) = self.fatigue_weights(spec)?;
        let all = Study {
            outputs: None,
            ..self.clone()
        };
        let names: Vec<String> = chosen.iter().map(|(n, _)| n.clone()).collect();
        let curves: Vec<SnCurve> = chosen.iter().map(|(_, c)| *c).collect();
        let grid = self.grid.build()?;
        let mut road = self.road_sweep(&self.vehicle, &self.road, &grid)?;
        // The road's factors at every speed once, shared by every case.
        road.keep_psds_at(&(0..self.speeds_mps.len()).collect::<Vec<_>>())?;
        let freqs = road.freqs_hz().to_vec();
        let quad = road.quad_weights().to_vec();
        let f075: Vec<f64> = freqs.iter().map(|f| f.powf(0.75)).collect();
        let cases = (0..self.cases.len())
            .into_par_iter()
            .map_init(Workspace::new, |ws, i| -> Result<CaseFatigue> {
                let (model, rows) =
                    all.case_model(&all.vehicle, i, &names)
                        .map_err(|e| match e {
                            Error::InvalidParameter { .. } => e,
                            other => Error::invalid(format!("cases[{i}]"), other.to_string()),
                        })?;
                let sweep = ResponseSweep::new_in(&road, &model, &rows, &[], ws)?;
                let mut damage = vec![vec![Vec::new(); self.speeds_mps.len()]; rows.len()];
                for s in 0..self.speeds_mps.len() {
                    let psds = sweep.psds(s)?;
                    for q in 0..rows.len() {
                        let m = FatigueMoments::from_checked(&psds.row(q), &freqs, &quad, &f075);
                        damage[q][s] = spec
                            .methods
                            .iter()
                            .map(|&method| {
                                damage_rate(&m, &curves[q], method).map_err(|e| {
                                    Error::invalid(
                                        "fatigue.k",
                                        format!("{} at {} m/s: {e}", names[q], self.speeds_mps[s]),
                                    )
                                })
                            })
                            .collect::<Result<_>>()?;
                    }
                }
                sweep.recycle(ws);
                let aggregate_per_s = damage
                    .iter()
                    .map(|per_speed| {
                        (0..spec.methods.len())
                            .map(|m| per_speed.iter().zip(&weights).map(|(d, w)| w * d[m]).sum())
                            .collect()
                    })
                    .collect();
                Ok(CaseFatigue {
                    number: i + 1,
                    damage_rate_per_s: damage,
                    aggregate_per_s,
                })
            })
            .collect::<Vec<Result<CaseFatigue>>>()
            .into_iter()
            .collect::<Result<Vec<_>>>()?;
        Ok(StudyFatigue {
            quantities: names,
            curves,
            speeds_mps: self.speeds_mps.clone(),
            weights,
            weight_source,
            methods: spec.methods.clone(),
            cases,
        })
    }
}
