//! Rank stability: how often each case of a study keeps its rank when the case set, the road or
//! the vehicle change a little (issue 12).
//!
//! For each index set, under the study's [`Aggregation`], both the paper's min–max index and
//! the baseline-normalised index are ranked (competition ranking, as [`VibrationIndex`](super::VibrationIndex)) and
//! perturbed by four families:
//!
//! 1. **Leave one case out.** For each other case L the index is recomputed over the cases
//!    without L. Case c *keeps its rank* when its rank among the remaining cases equals its
//!    full-set rank minus one if L ranked strictly above it (a lower rank number), else its
//!    full-set rank: removing a better case moves it up by one, removing a worse or tied case
//!    moves it not at all. The fraction is over the n − 1 cases L. The baseline-normalised
//!    index keeps the study's case 1 as its reference even when case 1 is left out (it is the
//!    reference, not a competitor), so it keeps every rank under this family by construction.
//! 2. **The road band's lower edge** at each of [`RankingOptions::band_lower_edges_cpm`]
//!    (default 7 log-spaced values 0.005–0.02 cycles/m), the rest of the road as it is.
//! 3. **Road classes**: the track PSDs replaced by ISO 8608 classes
//!    ([`RankingOptions::classes`], default A–D, class means), coherence and band as they are.
//!    When the study's road is itself an ISO 8608 power law of the same waviness, a class only
//!    scales every PSD by one factor s, so every RMS scales by √s and both indices, being
//!    ratios of RMS values, do not change: ranks are kept exactly.
//! 4. **Vehicle parameters**: [`RankingOptions::draws`] (default 200) vehicles with every
//!    parameter of [`Parameter::vehicle`] multiplied by an independent uniform factor in
//!    `[1 − spread, 1 + spread]` (default ±10 %), seeded Monte Carlo: draw d uses the ChaCha8
//!    stream d of [`RankingOptions::seed`], so the result does not depend on the number of
//!    threads. The road is held as the study holds it (an isotropic coherence's track spacing
//!    does not follow c + d).
//!
//! Under families 2–4 a case keeps its rank when its rank equals the nominal one. A case is
//! *stable* when it keeps its rank in at least [`RankingOptions::stable_fraction`] (default
//! 95 %) of the perturbations of every family.
//!
//! Only the index-set quantities are computed, through the response-spectra door
//! ([`ResponseSweep`]): no PSDs, statistics or modes. Road-only perturbations reuse each
//! case's FRF.

use super::definition::Study;
use super::index::{aggregate, baseline_index, competition_rank, min_max_index, Aggregation};
use super::sensitivity::Parameter;
use crate::error::{Error, Result};
use crate::frf::{FrequencyGrid, Frf};
use crate::map::{AxisRange, MapEngine, MapGrid, MapSpec, MapWorker};
use crate::model::{Formulation, FullCar, OutputRow};
use crate::road::{ClassBound, IsoClass, RoadSpectrum, TrackPsd};
use crate::spectral::{ResponseSweep, RoadSweep, Workspace};
use crate::statics::static_equilibrium;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// What [`Study::rank_stability`] perturbs.
#[derive(Debug, Clone, PartialEq)]
pub struct RankingOptions {
    /// Lower edges of the road band to try, cycles/m (each below the band's upper edge).
    pub band_lower_edges_cpm: Vec<f64>,
    /// ISO 8608 classes (class means) to try.
    pub classes: Vec<IsoClass>,
    /// Monte Carlo vehicles.
    pub draws: usize,
    /// Relative half-width of the uniform parameter factors (0.1: ±10 %).
    pub spread: f64,
    /// Seed of the Monte Carlo draws.
    pub seed: u64,
    /// Fraction of kept ranks, in every family, for a case to be stable.
    pub stable_fraction: f64,
}

impl Default for RankingOptions {
    /// 7 log-spaced band edges 0.005–0.02 cycles/m, classes A–D, 200 draws of ±10 %, seed 1,
    /// stable at 95 %.
    fn default() -> Self {
        RankingOptions {
            band_lower_edges_cpm: (0..7)
                .map(|i| 0.005 * 4f64.powf(f64::from(i) / 6.0))
                .collect(),
            classes: vec![IsoClass::A, IsoClass::B, IsoClass::C, IsoClass::D],
            draws: 200,
            spread: 0.1,
            seed: 1,
            stable_fraction: 0.95,
        }
    }
}

/// How one case's rank fares under the perturbations, for one index.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseStability {
    /// The case's nominal rank (1 = least vibration).
    pub rank: usize,
    /// Fraction of the other cases whose removal leaves the rank as expected (see the module
    /// docs); 1 for a study of one case.
    pub leave_one_out: f64,
    /// Fraction of the band lower edges under which the rank is kept.
    pub band_edge: f64,
    /// Fraction of the road classes under which the rank is kept.
    pub road_class: f64,
    /// Fraction of the Monte Carlo vehicles under which the rank is kept.
    pub vehicle: f64,
    /// Every fraction is at least [`RankingOptions::stable_fraction`].
    pub stable: bool,
}

/// The rank stability of every case under one index set, for both indices.
#[derive(Debug, Clone, PartialEq)]
pub struct SetStability {
    /// The index set's name.
    pub set: String,
    /// The paper's min–max index, per case.
    pub min_max: Vec<CaseStability>,
    /// The baseline-normalised index, per case.
    pub baseline: Vec<CaseStability>,
}

/// The result of [`Study::rank_stability`].
#[derive(Debug, Clone, PartialEq)]
pub struct RankStability {
    /// The aggregation over speeds (the study's).
    pub aggregation: Aggregation,
    /// The perturbations used.
    pub options: RankingOptions,
    /// One entry per index set, in the study's order.
    pub sets: Vec<SetStability>,
}

/// The ranks of one evaluation: `[set]` (min–max ranks, baseline ranks), each `[case]`.
type Ranks = Vec<(Vec<usize>, Vec<usize>)>;

/// Every case's index-set quantities and FRF for one vehicle.
struct VehicleFrfs {
    quantities: Vec<Vec<OutputRow>>,
    frfs: Vec<Frf>,
}

impl Study {
    /// How often each case keeps its rank under leave-one-case-out, the road band's lower
    /// edge, road classes and random vehicle parameters (see the module docs of
    /// `study::ranking` for the exact definitions).
    ///
    /// # Errors
    ///
    /// Those of [`Study::validate`]; [`Error::InvalidParameter`] for options out of range
    /// (`ranking.band_lower_edges_cpm[i]` not positive or not below the band's upper edge,
    /// `ranking.spread` not in [0, 1), `ranking.stable_fraction` not in [0, 1]); a case whose
    /// tyre lifts off or a singular stiffness, nominally or in a draw (`ranking.draw[d]`).
    pub fn rank_stability(&self, options: &RankingOptions) -> Result<RankStability> {
        self.validate()?;
        self.full_car_only("rank stability")?;
        for (i, &n) in options.band_lower_edges_cpm.iter().enumerate() {
            crate::error::positive(&format!("ranking.band_lower_edges_cpm[{i}]"), n)?;
            if n >= self.road.band_cpm.1 {
                return Err(Error::invalid(
                    format!("ranking.band_lower_edges_cpm[{i}]"),
                    format!(
                        "{n} cycles/m is not below the road band's upper edge {}",
                        self.road.band_cpm.1
                    ),
                ));
            }
        }
        if !(options.spread >= 0.0 && options.spread < 1.0) {
            return Err(Error::invalid(
                "ranking.spread",
                format!("must lie in [0, 1), got {}", options.spread),
            ));
        }
        if !(0.0..=1.0).contains(&options.stable_fraction) {
            return Err(Error::invalid(
                "ranking.stable_fraction",
                format!("must lie in [0, 1], got {}", options.stable_fraction),
            ));
        }
        let grid = self.grid.build()?;
        let names = self.index_quantity_names();

        // Nominal: the aggregates per case, kept for leave-one-out.
        let nominal_frfs = self.vehicle_frfs(&self.vehicle, &grid, &names)?;
        let nominal_road = self.road_sweep(&self.vehicle, &self.road, &grid)?;
        let nominal = self.aggregates(&nominal_frfs, &nominal_road)?;
        let nominal_ranks = self.ranks(&nominal, &names);

        let roads: Vec<RoadSpectrum> = options
            .band_lower_edges_cpm
            .iter()
            .map(|&lo| RoadSpectrum {
                band_cpm: (lo, self.road.band_cpm.1),
                ..self.road.clone()
            })
            .chain(options.classes.iter().map(|&c| RoadSpectrum {
                right: TrackPsd::iso8608(c, ClassBound::Mean),
                left: TrackPsd::iso8608(c, ClassBound::Mean),
                ..self.road.clone()
            }))
            .collect();
        let road_ranks: Vec<Ranks> = roads
            .par_iter()
            .map(|road| {
                let sweep = self.road_sweep(&self.vehicle, road, &grid)?;
                Ok(self.ranks(&self.aggregates(&nominal_frfs, &sweep)?, &names))
            })
            .collect::<Result<_>>()?;
        let (band_ranks, class_ranks) = road_ranks.split_at(options.band_lower_edges_cpm.len());

        let vehicle_ranks: Vec<Ranks> = (0..options.draws)
            .into_par_iter()
            .map_init(
                || (Workspace::new(), MapWorker::default()),
                |(ws, worker), d| {
                    let car =
                        perturbed_vehicle(&self.vehicle, options.seed, d as u64, options.spread);
                    let mut run = || -> Result<Ranks> {
                        // The map engine's rank-one update moves a rigid point mass: a
                        // mounted pack takes the direct solve (docs/conventions.md#family).
                        let rank_one = self.formulation == Formulation::Consistent
                            && self.vehicle.battery_mounts.is_none();
                        let aggregates = if rank_one {
                            self.rank_one_aggregates(&car, &names, &nominal_road, worker)?
                        } else {
                            let sweep = self.road_sweep(&car, &self.road, &grid)?;
                            self.vehicle_aggregates(&car, &sweep, &names, ws)?
                        };
                        Ok(self.ranks(&aggregates, &names))
                    };
                    run().map_err(|e| super::definition::prefix(&format!("ranking.draw[{d}]"), e))
                },
            )
            .collect::<Result<_>>()?;

        let mut sets = Vec::with_capacity(self.index_sets.len());
        for (si, set) in self.index_sets.iter().enumerate() {
            let cols = columns(&set.quantities, &names);
            let agg: Vec<Vec<f64>> = nominal
                .iter()
                .map(|a| cols.iter().map(|&q| a[q]).collect())
                .collect();
            let reference = agg.first().cloned().unwrap_or_default();
            let loo = [
                leave_one_out_kept(&agg, &|a| min_max_index(a).1),
                leave_one_out_kept(&agg, &|a| baseline_index(a, &reference)),
            ];
            let n = self.cases.len();
            let mut both = [Vec::with_capacity(n), Vec::with_capacity(n)];
            for (kind, out) in both.iter_mut().enumerate() {
                let pick = |r: &Ranks| -> Vec<usize> {
                    if kind == 0 {
                        r[si].0.clone()
                    } else {
                        r[si].1.clone()
                    }
                };
                let nominal_rank = pick(&nominal_ranks);
                let kept = |family: &[Ranks]| -> Vec<f64> {
                    let perturbed: Vec<Vec<usize>> = family.iter().map(pick).collect();
                    kept_fraction(&nominal_rank, &perturbed)
                };
                let (band, class, vehicle) =
                    (kept(band_ranks), kept(class_ranks), kept(&vehicle_ranks));
                for c in 0..n {
                    let loo_c = loo[kind][c];
                    let fractions = [loo_c, band[c], class[c], vehicle[c]];
                    out.push(CaseStability {
                        rank: nominal_rank[c],
                        leave_one_out: loo_c,
                        band_edge: band[c],
                        road_class: class[c],
                        vehicle: vehicle[c],
                        stable: fractions.iter().all(|&f| f >= options.stable_fraction),
                    });
                }
            }
            let [min_max, baseline] = both;
            sets.push(SetStability {
                set: set.name.clone(),
                min_max,
                baseline,
            });
        }
        Ok(RankStability {
            aggregation: self.aggregation,
            options: options.clone(),
            sets,
        })
    }

    /// The quantities of every index set, each once, in order of first appearance.
    fn index_quantity_names(&self) -> Vec<String> {
        let mut v: Vec<String> = Vec::new();
        for s in &self.index_sets {
            for q in &s.quantities {
                if !v.contains(q) {
                    v.push(q.clone());
                }
            }
        }
        v
    }

    /// The model of `vehicle` with its battery at case `i`'s position and the quantities
    /// `names` (in that order) of that case.
    pub(crate) fn case_model(
        &self,
        vehicle: &FullCar,
        i: usize,
        names: &[String],
    ) -> Result<(crate::model::LinearModel, Vec<OutputRow>)> {
        let case = &self.cases[i];
        let car = vehicle.with_battery_at(case.e_m, case.f_m);
        let model = car.linear_model(self.formulation)?;
        let static_q = static_equilibrium(&model)?;
        if let Some(c) = (0..4).find(|&c| car.tyre_stiffness_n_per_m[c] * static_q[3 + c] >= 0.0) {
            return Err(Error::invalid(
                format!("cases[{i}]"),
                format!(
                    "the static load on tyre {} is not positive: the wheel lifts off",
                    c + 1
                ),
            ));
        }
        let all = self.quantities(&car, &static_q)?;
        let rows = names
            .iter()
            .map(|n| {
                all.iter()
                    .find(|q| &q.name == n)
                    .cloned()
                    .ok_or_else(|| Error::invalid("index.sets", format!("unknown quantity `{n}`")))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok((model, rows))
    }

    /// Per case the quantities `names` (in that order) and the FRF of `vehicle` with its
    /// battery at the case's position.
    fn vehicle_frfs(
        &self,
        vehicle: &FullCar,
        grid: &FrequencyGrid,
        names: &[String],
    ) -> Result<VehicleFrfs> {
        let mut quantities = Vec::with_capacity(self.cases.len());
        let mut frfs = Vec::with_capacity(self.cases.len());
        for i in 0..self.cases.len() {
            let (model, rows) = self.case_model(vehicle, i, names)?;
            quantities.push(rows);
            frfs.push(Frf::compute(&model, grid)?);
        }
        Ok(VehicleFrfs { quantities, frfs })
    }

    /// The aggregated RMS `[case][quantity]` of `vehicle` on a road side, one case at a time
    /// in the workspace `ws` (nothing kept).
    fn vehicle_aggregates(
        &self,
        vehicle: &FullCar,
        road: &RoadSweep,
        names: &[String],
        ws: &mut Workspace,
    ) -> Result<Vec<Vec<f64>>> {
        let weights = self.speed_weights.as_deref();
        (0..self.cases.len())
            .map(|i| {
                let (model, rows) = self.case_model(vehicle, i, names)?;
                let sweep = ResponseSweep::new_in(road, &model, &rows, &[], ws)?;
                let rms = sweep.rms();
                sweep.recycle(ws);
                Ok((0..rows.len())
                    .map(|q| aggregate(&rms, q, self.aggregation, weights))
                    .collect())
            })
            .collect()
    }

    /// The aggregated RMS `[case][quantity]` of `vehicle` on the study's road, as
    /// [`Study::vehicle_aggregates`] but through the map engine: one FRF of the car without
    /// its battery and one of its body's unit forces, then a Sherman–Morrison update per case
    /// (the battery is a rank-one mass change under the consistent formulation), the cases'
    /// kernels in one block. About four times cheaper for the paper's nine cases.
    fn rank_one_aggregates(
        &self,
        vehicle: &FullCar,
        names: &[String],
        road: &RoadSweep,
        worker: &mut MapWorker,
    ) -> Result<Vec<Vec<f64>>> {
        let study = Study {
            vehicle: vehicle.clone(),
            ..self.clone()
        };
        let first = &self.cases[0];
        let at = |key: &str, v: f64| AxisRange::new(key, v, v, 1);
        let grid = MapGrid::new(at("e_m", first.e_m)?, at("f_m", first.f_m)?)?;
        let spec = MapSpec {
            quantities: Some(names.to_vec()),
            comfort: false,
            ..MapSpec::new(grid)
        };
        let engine = MapEngine::build_on(&study, &spec, Some(std::slice::from_ref(road)))?;
        let positions: Vec<(f64, f64)> = self.cases.iter().map(|c| (c.e_m, c.f_m)).collect();
        let rms = engine.aggregated_rms(&positions, worker)?;
        let cols = columns(names, engine.quantities());
        Ok(rms
            .iter()
            .map(|r| cols.iter().map(|&q| r[q]).collect())
            .collect())
    }

    /// The aggregated RMS `[case][quantity]` of the vehicle's FRFs on a road side.
    fn aggregates(&self, v: &VehicleFrfs, road: &RoadSweep) -> Result<Vec<Vec<f64>>> {
        let mut ws = Workspace::new();
        let weights = self.speed_weights.as_deref();
        v.frfs
            .iter()
            .zip(&v.quantities)
            .map(|(frf, rows)| {
                let sweep = ResponseSweep::from_frf_in(road, frf, rows, &[], &mut ws)?;
                let rms = sweep.rms();
                sweep.recycle(&mut ws);
                Ok((0..rows.len())
                    .map(|q| aggregate(&rms, q, self.aggregation, weights))
                    .collect())
            })
            .collect()
    }

    /// Both ranks of every index set from the aggregates of the quantities `names`.
    fn ranks(&self, aggregated: &[Vec<f64>], names: &[String]) -> Ranks {
        self.index_sets
            .iter()
            .map(|set| {
                let cols = columns(&set.quantities, names);
                let agg: Vec<Vec<f64>> = aggregated
                    .iter()
                    .map(|a| cols.iter().map(|&q| a[q]).collect())
                    .collect();
                let (_, mm) = min_max_index(&agg);
                let base = agg.first().cloned().unwrap_or_default();
                (
                    competition_rank(&mm),
                    competition_rank(&baseline_index(&agg, &base)),
                )
            })
            .collect()
    }
}

/// The positions of `wanted` in `names` (every one is there by construction).
fn columns(wanted: &[String], names: &[String]) -> Vec<usize> {
    wanted
        .iter()
        .filter_map(|q| names.iter().position(|n| n == q))
        .collect()
}

/// Per case, the fraction of `perturbed` rankings in which its rank equals `nominal`'s (1 when
/// there are none).
fn kept_fraction(nominal: &[usize], perturbed: &[Vec<usize>]) -> Vec<f64> {
    (0..nominal.len())
        .map(|c| {
            if perturbed.is_empty() {
                return 1.0;
            }
            let kept = perturbed.iter().filter(|r| r[c] == nominal[c]).count();
            kept as f64 / perturbed.len() as f64
        })
        .collect()
}

/// Per case, the fraction of the other cases L whose removal leaves the case's rank by
/// `index` (a function of the remaining cases' aggregates) at its full-set rank minus one if L
/// ranked strictly above it (else at its full-set rank), from the aggregated RMS
/// `[case][quantity]`.
fn leave_one_out_kept(
    aggregated: &[Vec<f64>],
    index: &dyn Fn(&[Vec<f64>]) -> Vec<f64>,
) -> Vec<f64> {
    let n = aggregated.len();
    let full = competition_rank(&index(aggregated));
    let mut kept = vec![0usize; n];
    for l in 0..n {
        let rest: Vec<Vec<f64>> = (0..n)
            .filter(|&c| c != l)
            .map(|c| aggregated[c].clone())
            .collect();
        let ranks = competition_rank(&index(&rest));
        for (r, c) in (0..n).filter(|&c| c != l).enumerate() {
            let expected = full[c] - usize::from(full[l] < full[c]);
            if ranks[r] == expected {
                kept[c] += 1;
            }
        }
    }
    kept.iter()
        .map(|&k| {
            if n > 1 {
                k as f64 / (n - 1) as f64
            } else {
                1.0
            }
        })
        .collect()
}

/// The vehicle of Monte Carlo draw `draw`: every [`Parameter::vehicle`] parameter times
/// `1 + spread·(2u − 1)`, u uniform in [0, 1) from ChaCha8 stream `draw` of `seed`, in
/// parameter order.
fn perturbed_vehicle(vehicle: &FullCar, seed: u64, draw: u64, spread: f64) -> FullCar {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(draw);
    let mut car = vehicle.clone();
    for p in Parameter::vehicle() {
        let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        let v = p.value(&car);
        p.set(&mut car, v * (1.0 + spread * (2.0 * u - 1.0)));
    }
    car
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::{paper_index, Case, GridSpec};

    /// Four cases of two quantities, ranked by hand. Full set, q1 over [0, 2], q2 over [1, 4]:
    /// P = (1, 2) → 0.5 + 1/3, Q = (2, 1) → 1, R = (0, 1.5) → 1/6, S = (1.5, 4) → 1.75, so
    /// R 1, P 2, Q 3, S 4. Without S, q2 spans [1, 2]: P → 1.5, Q → 1, R → 0.5, so Q (2) now
    /// beats P (3): both lose their expected ranks (P 2, Q 3). Without R (q1 over [1, 2]):
    /// P 1/3, Q 1, S 1.5 → 1, 2, 3 as expected; without P: R, Q, S → 1, 2, 3 as expected;
    /// without Q (q1 over [0, 1.5], q2 over [1.5, 4]): P 0.867, R 0, S 2 → 2, 1, 3 as expected.
    /// So P and Q keep their rank in 2 of 3, R and S in 3 of 3. The baseline-normalised index
    /// never depends on the other cases: every case keeps its rank in 3 of 3.
    #[test]
    fn leave_one_out_flips_a_near_tie_of_the_min_max_index() {
        let agg = vec![
            vec![1.0, 2.0],
            vec![2.0, 1.0],
            vec![0.0, 1.5],
            vec![1.5, 4.0],
        ];
        assert_eq!(competition_rank(&min_max_index(&agg).1), vec![2, 3, 1, 4]);
        let kept = leave_one_out_kept(&agg, &|a| min_max_index(a).1);
        let want = [2.0 / 3.0, 2.0 / 3.0, 1.0, 1.0];
        for (k, w) in kept.iter().zip(want) {
            assert!((k - w).abs() < 1e-15, "{kept:?}");
        }
        let reference = agg[0].clone();
        let base = leave_one_out_kept(&agg, &|a| baseline_index(a, &reference));
        assert_eq!(base, vec![1.0; 4]);
    }

    /// A small paper-like study: the symmetric paper car, the paper index, a concentric case,
    /// a mirror-image pair (0.3, ±0.2) and a rear case, 3 speeds, 256 frequencies.
    fn small_study() -> Study {
        let mut s = Study::paper();
        s.cases = [(0.0, 0.0), (0.3, 0.2), (0.3, -0.2), (-0.3, 0.0)]
            .iter()
            .map(|&(e, f)| Case {
                name: String::new(),
                e_m: e,
                f_m: f,
            })
            .collect();
        s.speeds_mps = vec![6.0, 15.0, 30.0];
        s.report_speeds_mps = vec![];
        s.grid = GridSpec {
            points: 256,
            ..GridSpec::default()
        };
        s.index_sets = vec![paper_index()];
        s
    }

    fn options(draws: usize) -> RankingOptions {
        RankingOptions {
            draws,
            seed: 7,
            ..RankingOptions::default()
        }
    }

    /// The same seed gives the same result twice, and on pools of 1 and 2 threads; another
    /// seed draws other vehicles.
    #[test]
    fn rank_stability_is_reproducible_for_a_seed_whatever_the_pool() {
        let study = small_study();
        let opts = options(12);
        let pool = |n| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .unwrap()
        };
        let one = pool(1).install(|| study.rank_stability(&opts).unwrap());
        let two = pool(2).install(|| study.rank_stability(&opts).unwrap());
        let again = pool(2).install(|| study.rank_stability(&opts).unwrap());
        assert_eq!(one, two);
        assert_eq!(two, again);
        let a = perturbed_vehicle(&study.vehicle, 7, 3, 0.1);
        assert_eq!(a, perturbed_vehicle(&study.vehicle, 7, 3, 0.1));
        assert_ne!(a, perturbed_vehicle(&study.vehicle, 8, 3, 0.1));
        assert_ne!(a, perturbed_vehicle(&study.vehicle, 7, 4, 0.1));
        // Every factor within ±10 %, and not all the same.
        let factors: Vec<f64> = Parameter::vehicle()
            .iter()
            .filter(|p| p.value(&study.vehicle) != 0.0)
            .map(|p| p.value(&a) / p.value(&study.vehicle))
            .collect();
        assert!(factors.iter().all(|f| (0.9..=1.1).contains(f)));
        assert!(factors.iter().any(|&f| (f - factors[0]).abs() > 1e-3));
    }

    /// On the symmetric car the mirror-image pair (0.3, ±0.2) ties exactly and shares a rank.
    /// A random vehicle is asymmetric, which breaks the tie: in each draw at most one of the
    /// pair keeps the shared rank, so their kept fractions sum to at most 1 and at least one of
    /// them is not stable. A road class only scales the ISO 8608 class-A PSD (by 4, 16, 64), so
    /// every aggregated RMS scales by its square root and every rank is kept; the band edge
    /// keeps the car and road symmetric, so the pair stays tied.
    #[test]
    fn a_mirror_pair_flips_under_random_vehicles_and_classes_keep_every_rank() {
        let study = small_study();
        let result = study.rank_stability(&options(20)).unwrap();
        let set = &result.sets[0];
        for index in [&set.min_max, &set.baseline] {
            assert_eq!(index[1].rank, index[2].rank, "{index:?}");
            assert!(index[1].vehicle + index[2].vehicle <= 1.0, "{index:?}");
            assert!(!index[1].stable || !index[2].stable);
            for c in index {
                assert_eq!(c.road_class, 1.0, "{index:?}");
            }
            assert_eq!(index[1].band_edge, 1.0);
            assert_eq!(index[2].band_edge, 1.0);
        }
        // The baseline index does not depend on the other cases.
        assert!(set.baseline.iter().all(|c| c.leave_one_out == 1.0));

        // The invariance itself: class B's aggregated RMS is twice class A's.
        let grid = study.grid.build().unwrap();
        let names = study.index_quantity_names();
        let frfs = study.vehicle_frfs(&study.vehicle, &grid, &names).unwrap();
        let at = |class| {
            let road = RoadSpectrum {
                right: TrackPsd::iso8608(class, ClassBound::Mean),
                left: TrackPsd::iso8608(class, ClassBound::Mean),
                ..study.road.clone()
            };
            let sweep = study.road_sweep(&study.vehicle, &road, &grid).unwrap();
            study.aggregates(&frfs, &sweep).unwrap()
        };
        let (a, b) = (at(IsoClass::A), at(IsoClass::B));
        for (ra, rb) in a.iter().flatten().zip(b.iter().flatten()) {
            assert!((rb / ra - 2.0).abs() < 1e-12, "{rb} / {ra}");
        }
    }

    /// The draws' rank-one path (the map engine's Sherman–Morrison update per case) gives the
    /// aggregates of a direct FRF solve per case, for random vehicles with any speed
    /// aggregation; and the paper-as-printed formulation, which the rank-one path cannot
    /// update, still ranks its draws by the direct solve.
    #[test]
    fn the_draws_rank_one_aggregates_equal_a_direct_solve_per_case() {
        let mut study = small_study();
        let grid = study.grid.build().unwrap();
        let names = study.index_quantity_names();
        for (d, aggregation) in [Aggregation::Mean, Aggregation::Max]
            .into_iter()
            .enumerate()
        {
            study.aggregation = aggregation;
            let car = perturbed_vehicle(&study.vehicle, 3, d as u64, 0.1);
            // The template is the nominal car's road side: the draw's other wheelbase is
            // put in by `for_inputs`, the direct path builds the draw's own from scratch.
            let nominal = study
                .road_sweep(&study.vehicle, &study.road, &grid)
                .unwrap();
            let fast = study
                .rank_one_aggregates(&car, &names, &nominal, &mut MapWorker::default())
                .unwrap();
            let sweep = study.road_sweep(&car, &study.road, &grid).unwrap();
            let direct = study
                .vehicle_aggregates(&car, &sweep, &names, &mut Workspace::new())
                .unwrap();
            assert_eq!(fast.len(), study.cases.len());
            for (f, g) in fast.iter().flatten().zip(direct.iter().flatten()) {
                assert!((f - g).abs() <= 1e-9 * g.abs(), "{f} vs {g}");
            }
        }
        study.formulation = Formulation::PaperAsPrinted;
        let result = study.rank_stability(&options(3)).unwrap();
        assert_eq!(result.sets[0].min_max.len(), study.cases.len());
    }

    /// Options out of range are refused with their key.
    #[test]
    fn bad_options_are_refused() {
        let study = small_study();
        let bad = |o: RankingOptions, key: &str| match study.rank_stability(&o) {
            Err(Error::InvalidParameter { key: k, .. }) => assert!(k.starts_with(key), "{k}"),
            other => panic!("{other:?}"),
        };
        let base = options(0);
        bad(
            RankingOptions {
                band_lower_edges_cpm: vec![0.01, 5.0],
                ..base.clone()
            },
            "ranking.band_lower_edges_cpm[1]",
        );
        bad(
            RankingOptions {
                spread: 1.5,
                ..base.clone()
            },
            "ranking.spread",
        );
        bad(
            RankingOptions {
                stable_fraction: f64::NAN,
                ..base
            },
            "ranking.stable_fraction",
        );
    }
}
