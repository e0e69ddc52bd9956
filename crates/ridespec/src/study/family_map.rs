//! The design-space map of a study on the half car, a general model or the full car with its
//! battery on mounts (docs/models.md#maps):
//! every position a direct solve, the study run with the positions as its cases. The rank-one
//! engine of [`crate::map`] is the full car's; this is its plain counterpart, aggregated the
//! same way (over speeds as the study's aggregation, over the roads of a mix by occurrence).

use super::definition::{Case, Study};
use super::run::PsdSpeeds;
use crate::error::{Error, Result};
use crate::map::weights::over_speeds;
use crate::map::{MapRow, MapSpec};
use crate::model::{Family, Unit};

/// A family study's map: its quantities, index sets and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyMap {
    /// The quantities of [`MapRow::rms`], in order.
    pub quantities: Vec<String>,
    /// Their units.
    pub units: Vec<Unit>,
    /// The index sets of [`MapRow::index`], in order.
    pub index_sets: Vec<String>,
    /// One row per position inside the footprint, `e` outer.
    pub rows: Vec<MapRow>,
}

impl Study {
    /// The map of a half-car, general-model or mounted-battery study over `spec`'s grid: at
    /// every position inside the footprint, the half car's battery at `e` (the grid's `f` must
    /// be the single value 0), the general model's moved payload at `(e, f)`, or the mounted
    /// pack (with its mounts) at `(e, f)`, each quantity's RMS
    /// aggregated over speeds (the study's aggregation and speed weights) and over the roads of
    /// `spec.roads` (occurrence fractions), its mean square likewise, and the
    /// baseline-normalised index of every index set against the study's first case, in grid
    /// order (`e` outer). `comfort_total_m_s2` is the aggregated ISO 2631-1 total value where
    /// the model has a seat and `spec.comfort` asks for it.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`]: `vehicle.model` for a study of the full car with a rigid
    /// battery (it has [`crate::map::MapEngine`]) or of the quarter car (nothing moves); `map.f_m` for a half
    /// car's grid off its centre line; `map.quantities[i]` for a quantity the model does not
    /// have; those of [`Study::run`] (`cases[i]` being the i-th position evaluated).
    pub fn family_map(&self, spec: &MapSpec) -> Result<FamilyMap> {
        // A full car whose battery sits on mounts moves the pack with its mounts: not the
        // rank-one change of a point mass that the map engine updates, so a direct solve too.
        let mounted = self.family.is_none() && self.vehicle.battery_mounts.is_some();
        let model = match &self.family {
            Some(fam) => Some(&fam.model),
            None if mounted => None,
            None => {
                return Err(Error::invalid(
                    "vehicle.model",
                    "the full car's map runs on the map engine (MapEngine)",
                ))
            }
        };
        match model {
            None => {}
            Some(Family::QuarterCar(_)) => {
                return Err(Error::invalid(
                    "vehicle.model",
                    "a map moves the battery or a payload over a grid of positions; the \
                     quarter car has nothing to move (run `ridespec study` on it)",
                ))
            }
            Some(Family::HalfCar(_)) => {
                let f = &spec.grid.f;
                if f.points != 1 || f.from != 0.0 || f.to != 0.0 {
                    return Err(Error::invalid(
                        "map.f_m",
                        "the half car's battery moves along its centre line: its map is over e \
                         only (give `f_m = [0.0, 0.0, 1]`)",
                    ));
                }
            }
            Some(Family::General(_)) => {}
        }
        let (es, fs) = (spec.grid.e.values(), spec.grid.f.values());
        let mut cells = Vec::new();
        for (i, &e) in es.iter().enumerate() {
            for (j, &f) in fs.iter().enumerate() {
                if spec.footprint.as_ref().is_none_or(|p| p.contains(e, f)) {
                    cells.push((i, j, e, f));
                }
            }
        }
        let quantities: Vec<String> = match &spec.quantities {
            Some(q) => q.clone(),
            None => {
                let mut q: Vec<String> = Vec::new();
                for s in &self.index_sets {
                    for n in &s.quantities {
                        if !q.contains(n) {
                            q.push(n.clone());
                        }
                    }
                }
                q
            }
        };
        let base = self.cases.first().cloned().ok_or_else(|| {
            Error::invalid(
                "cases",
                "the study has no cases (its first is the baseline)",
            )
        })?;
        let mut cases = vec![base];
        cases.extend(cells.iter().map(|&(_, _, e, f)| Case {
            name: String::new(),
            e_m: e,
            f_m: f,
        }));
        let run_study = Study {
            cases,
            report_speeds_mps: Vec::new(),
            outputs: Some(quantities.clone()),
            ..self.clone()
        };
        let reference = run_study.reference_quantities().map_err(|e| match e {
            Error::InvalidParameter { key, reason } if key.starts_with("outputs") => {
                Error::invalid(key.replacen("outputs", "map.quantities", 1), reason)
            }
            e => e,
        })?;
        let names: Vec<String> = reference.iter().map(|q| q.name.clone()).collect();
        let cols: Vec<usize> = quantities
            .iter()
            .filter_map(|q| names.iter().position(|n| n == q))
            .collect();
        let roads: Vec<(crate::road::RoadSpectrum, f64)> = match &spec.roads {
            Some(mix) => mix
                .roads()
                .iter()
                .zip(mix.fractions())
                .map(|(r, w)| (r.road.clone(), w))
                .collect(),
            None => vec![(self.road.clone(), 1.0)],
        };
        let agg = self.aggregation;
        let weights = self.speed_weights.as_deref();
        let n = run_study.cases.len();
        let nq = cols.len();
        let mut rms = vec![vec![0.0; nq]; n];
        let mut ms = vec![vec![0.0; nq]; n];
        let mut comfort: Vec<Option<f64>> = vec![None; n];
        for (road, share) in roads {
            let on_road = Study {
                road,
                ..run_study.clone()
            };
            let result = on_road.run(PsdSpeeds::Report, &|_| {})?;
            for (p, c) in result.cases.iter().enumerate() {
                for (k, &col) in cols.iter().enumerate() {
                    rms[p][k] += share * over_speeds(agg, c.rms.iter().map(|s| s[col]), weights);
                    ms[p][k] +=
                        share * over_speeds(agg, c.rms.iter().map(|s| s[col] * s[col]), weights);
                }
                if spec.comfort && !c.comfort.is_empty() {
                    let total = over_speeds(
                        agg,
                        c.comfort.iter().map(|r| r.vibration_total_value_m_s2),
                        weights,
                    );
                    *comfort[p].get_or_insert(0.0) += share * total;
                }
            }
        }
        let sets: Vec<Vec<usize>> = self
            .index_sets
            .iter()
            .map(|s| {
                s.quantities
                    .iter()
                    .filter_map(|q| quantities.iter().position(|n| n == q))
                    .collect()
            })
            .collect();
        let index = |p: usize| -> Vec<f64> {
            sets.iter()
                .map(|ks| ks.iter().map(|&k| rms[p][k] / rms[0][k]).sum::<f64>() / ks.len() as f64)
                .collect()
        };
        let units = cols.iter().map(|&k| reference[k].unit).collect();
        let rows = cells
            .iter()
            .enumerate()
            .map(|(c, &(i, j, e, f))| MapRow {
                cell: Some((i, j)),
                e_m: e,
                f_m: f,
                rms: rms[c + 1].clone(),
                mean_square: ms[c + 1].clone(),
                index: index(c + 1),
                comfort_total_m_s2: comfort[c + 1],
            })
            .collect();
        Ok(FamilyMap {
            quantities,
            units,
            index_sets: self.index_sets.iter().map(|s| s.name.clone()).collect(),
            rows,
        })
    }
}
