//! The map against `Study::run` at the same positions, and the optimum against a brute-force
//! fine grid.

use super::*;
use crate::road::{ClassBound, Coherence, IsoClass, RoadSpectrum, TrackPsd, DEFAULT_BAND_CPM};
use crate::study::{Aggregation, Case, PsdSpeeds, Study, StudyResult};

/// A small study: a coarse frequency grid, four speeds, the paper's index sets and the seat.
fn small_study() -> Study {
    let mut s = Study::paper();
    s.grid.points = 160;
    s.speeds_mps = vec![4.0, 11.0, 23.0, 37.0];
    s.report_speeds_mps = vec![11.0];
    s.speed_weights = Some(vec![1.0, 3.0, 2.0, 0.5]);
    // An asymmetric car, so that roll is not zero at the baseline.
    s.vehicle.d_m = 0.75;
    s.vehicle.spring_n_per_m[1] = 26000.0;
    s
}

fn aggregate(agg: Aggregation, xs: &[f64], w: &[f64]) -> f64 {
    match agg {
        Aggregation::Mean => xs.iter().sum::<f64>() / xs.len() as f64,
        Aggregation::Max => xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        Aggregation::WeightedMean => {
            xs.iter().zip(w).map(|(x, w)| x * w).sum::<f64>() / w.iter().sum::<f64>()
        }
    }
}

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-10 * a.abs().max(b.abs()),
        "{what}: map {a} vs study {b}"
    );
}

/// Per case of a study result: aggregated RMS, mean square (per quantity of `names`) and
/// comfort total.
fn study_aggregates(
    r: &StudyResult,
    case: usize,
    names: &[String],
    agg: Aggregation,
    w: &[f64],
) -> (Vec<f64>, Vec<f64>, f64) {
    let c = &r.cases[case];
    let mut rms = Vec::new();
    let mut ms = Vec::new();
    for n in names {
        let q = r.column(n).unwrap();
        let xs: Vec<f64> = c.rms.iter().map(|row| row[q]).collect();
        let sq: Vec<f64> = xs.iter().map(|x| x * x).collect();
        rms.push(aggregate(agg, &xs, w));
        ms.push(aggregate(agg, &sq, w));
    }
    let totals: Vec<f64> = c
        .comfort
        .iter()
        .map(|row| row.vibration_total_value_m_s2)
        .collect();
    (rms, ms, aggregate(agg, &totals, w))
}

/// Every map cell equals `Study::run` for a study whose cases are those positions (the first
/// case, the baseline, first), for every quantity (the default ones plus tyre load ratios,
/// suspension travel and the battery acceleration, whose rows depend on the position), under
/// each aggregation, to 1e-10 relative; the index is recomputed from the study's aggregated
/// RMS; a footprint masks the cells outside it.
#[test]
fn cells_equal_the_study_at_the_same_positions() {
    let base = small_study();
    let grid = MapGrid::from_triples([-0.9, 0.6, 4.0], [-0.4, 0.3, 3.0]).unwrap();
    let footprint =
        Footprint::new(vec![[-1.0, -0.5], [0.7, -0.5], [0.7, 0.4], [-0.2, 0.4]]).unwrap();
    let extra = [
        "tyre_load_ratio_fl",
        "suspension_travel_rr_m",
        "battery_acc_m_s2",
        "wheel_fr_m",
    ];
    let mut spec = MapSpec::new(grid.clone());
    spec.footprint = Some(footprint.clone());
    spec.quantities = Some(extra.iter().map(|s| s.to_string()).collect());
    let inside: Vec<(f64, f64)> = grid
        .cells()
        .into_iter()
        .filter(|&(e, f)| footprint.contains(e, f))
        .collect();
    assert!(inside.len() < grid.len() && inside.len() > 4);
    let mut study = base.clone();
    study.outputs = None; // every catalogue quantity
    study.cases.truncate(1);
    study.cases.extend(inside.iter().map(|&(e, f)| Case {
        name: String::new(),
        e_m: e,
        f_m: f,
    }));
    let result = study.run(PsdSpeeds::Report, &|_| {}).unwrap();
    let w = base.speed_weights.clone().unwrap();
    for agg in [
        Aggregation::Mean,
        Aggregation::Max,
        Aggregation::WeightedMean,
    ] {
        let mut s = base.clone();
        s.aggregation = agg;
        let engine = MapEngine::new(&s, &spec).unwrap();
        let names = engine.quantities().to_vec();
        for n in extra
            .iter()
            .chain(["heave_m", "roll_rad", "seat_acc_m_s2"].iter())
        {
            assert!(names.iter().any(|q| q == n), "{n} missing from {names:?}");
        }
        let mut rows = Vec::new();
        let summary = engine
            .run(
                |r| {
                    rows.push(r.clone());
                    Ok(())
                },
                |_, _| {},
            )
            .unwrap();
        assert_eq!(summary.positions, inside.len());
        assert_eq!(summary.masked, grid.len() - inside.len());
        assert_eq!(rows.len(), inside.len());
        let (base_rms, _, _) = study_aggregates(&result, 0, &names, agg, &w);
        for (i, row) in rows.iter().enumerate() {
            assert_eq!((row.e_m, row.f_m), inside[i]);
            let (rms, ms, comfort) = study_aggregates(&result, i + 1, &names, agg, &w);
            for q in 0..names.len() {
                close(row.rms[q], rms[q], &format!("{agg:?} {} rms", names[q]));
                close(
                    row.mean_square[q],
                    ms[q],
                    &format!("{agg:?} {} ms", names[q]),
                );
            }
            close(row.comfort_total_m_s2.unwrap(), comfort, "comfort");
            for (k, set) in s.index_sets.iter().enumerate() {
                let idx = set
                    .quantities
                    .iter()
                    .map(|q| {
                        let c = names.iter().position(|n| n == q).unwrap();
                        rms[c] / base_rms[c]
                    })
                    .sum::<f64>()
                    / set.quantities.len() as f64;
                close(row.index[k], idx, &format!("index {}", set.name));
            }
        }
    }
}

/// The study's road (weight 1) and ISO class C with independent tracks (weight 3), and the
/// class C road.
fn two_road_mix(base: &Study) -> (RoadMix, RoadSpectrum) {
    let class_c = RoadSpectrum::new(
        TrackPsd::iso8608(IsoClass::C, ClassBound::Mean),
        Coherence::Independent,
        DEFAULT_BAND_CPM,
    )
    .unwrap();
    let mix = RoadMix::new(vec![
        MixRoad {
            label: "a".into(),
            road: base.road.clone(),
            weight: 1.0,
        },
        MixRoad {
            label: "c".into(),
            road: class_c.clone(),
            weight: 3.0,
        },
    ])
    .unwrap();
    (mix, class_c)
}

/// A road mix: the occurrence-weighted mean of two studies' aggregated RMS and mean squares.
#[test]
fn road_mix_is_the_weighted_mean_of_the_roads() {
    let base = small_study();
    let (mix, class_c) = two_road_mix(&base);
    let grid = MapGrid::from_triples([0.3, 0.3, 1.0], [-0.2, 0.4, 2.0]).unwrap();
    let mut spec = MapSpec::new(grid.clone());
    spec.roads = Some(mix);
    let engine = MapEngine::new(&base, &spec).unwrap();
    let names = engine.quantities().to_vec();
    let w = base.speed_weights.clone().unwrap();
    let mut results = Vec::new();
    for road in [base.road.clone(), class_c] {
        let mut s = base.clone();
        s.road = road;
        s.cases = grid
            .cells()
            .iter()
            .map(|&(e, f)| Case {
                name: String::new(),
                e_m: e,
                f_m: f,
            })
            .collect();
        results.push(s.run(PsdSpeeds::Report, &|_| {}).unwrap());
    }
    for (i, (e, f)) in grid.cells().into_iter().enumerate() {
        let row = engine.evaluate(e, f).unwrap();
        let a = study_aggregates(&results[0], i, &names, base.aggregation, &w);
        let c = study_aggregates(&results[1], i, &names, base.aggregation, &w);
        for q in 0..names.len() {
            close(row.rms[q], 0.25 * a.0[q] + 0.75 * c.0[q], &names[q]);
            close(row.mean_square[q], 0.25 * a.1[q] + 0.75 * c.1[q], &names[q]);
        }
        close(
            row.comfort_total_m_s2.unwrap(),
            0.25 * a.2 + 0.75 * c.2,
            "comfort",
        );
    }
}

/// The continuous optimum is no worse than the best cell and than any point of a fine grid
/// around it inside the footprint (brute force, 15 × 15 points over ±1.5 grid steps), and its
/// gradient agrees with the fine grid's slope.
#[test]
fn optimum_beats_a_brute_force_fine_grid() {
    let mut s = small_study();
    s.grid.points = 96;
    s.speeds_mps = vec![8.0, 20.0];
    s.report_speeds_mps = vec![8.0];
    s.speed_weights = None;
    let grid = MapGrid::from_triples([-1.2, 1.0, 5.0], [-0.5, 0.5, 5.0]).unwrap();
    let mut spec = MapSpec::new(grid.clone());
    spec.comfort = false;
    let engine = MapEngine::new(&s, &spec).unwrap();
    let summary = engine.run(|_| Ok(()), |_, _| {}).unwrap();
    let domain = engine.domain();
    for (k, opt) in summary.optima.iter().enumerate() {
        assert!(opt.value <= opt.best_cell_value, "{opt:?}");
        assert!(domain.contains(opt.e_m, opt.f_m), "{opt:?}");
        let (he, hf) = (grid.e.spacing(), grid.f.spacing());
        let mut lowest = f64::INFINITY;
        for i in 0..15 {
            for j in 0..15 {
                let e = opt.e_m + he * (i as f64 - 7.0) / 4.7;
                let f = opt.f_m + hf * (j as f64 - 7.0) / 4.7;
                if domain.contains(e, f) {
                    lowest = lowest.min(engine.evaluate(e, f).unwrap().index[k]);
                }
            }
        }
        // Nelder–Mead converges to well below the fine grid's resolution.
        assert!(
            opt.value <= lowest + 1e-7 * lowest.abs(),
            "{}: optimum {} vs fine grid {lowest}",
            opt.set,
            opt.value
        );
        // The gradient is a central difference; check it against a wider one.
        let h = 1e-3;
        let at = |e: f64, f: f64| engine.evaluate(e, f).unwrap().index[k];
        let ge = (at(opt.e_m + h, opt.f_m) - at(opt.e_m - h, opt.f_m)) / (2.0 * h);
        let gf = (at(opt.e_m, opt.f_m + h) - at(opt.e_m, opt.f_m - h)) / (2.0 * h);
        let scale = ge.abs().max(gf.abs()).max(1e-3);
        assert!((opt.gradient[0] - ge).abs() < 1e-2 * scale, "{opt:?} {ge}");
        assert!((opt.gradient[1] - gf).abs() < 1e-2 * scale, "{opt:?} {gf}");
    }
}

#[test]
fn bad_specs_name_their_key() {
    let s = small_study();
    let grid = MapGrid::from_triples([-0.5, 0.5, 2.0], [0.0, 0.0, 1.0]).unwrap();
    let mut spec = MapSpec::new(grid.clone());
    spec.quantities = Some(vec!["heave_mm".into()]);
    let err = MapEngine::new(&s, &spec).unwrap_err();
    assert_eq!(err.key(), Some("map.quantities[0]"));
    let mut spec = MapSpec::new(grid.clone());
    spec.footprint = Some(Footprint::new(vec![[2.0, 2.0], [3.0, 2.0], [3.0, 3.0]]).unwrap());
    let err = MapEngine::new(&s, &spec).unwrap_err();
    assert_eq!(err.key(), Some("map.footprint_m"));
    let mut p = s.clone();
    p.formulation = crate::model::Formulation::PaperAsPrinted;
    let err = MapEngine::new(&p, &MapSpec::new(grid.clone())).unwrap_err();
    assert_eq!(err.key(), Some("formulation"));
    // The paper's symmetric car on a road with identical tracks: no roll at the baseline.
    let mut sym = Study::paper();
    sym.grid.points = 64;
    sym.speeds_mps = vec![10.0];
    sym.report_speeds_mps = vec![10.0];
    sym.road.coherence = Coherence::Identical;
    let err = MapEngine::new(&sym, &MapSpec::new(grid)).unwrap_err();
    assert_eq!(err.key(), Some("index.sets[0]"));
}

/// The sensitivities on a road mix (what `ridespec map` writes at its optimum) against central
/// finite differences of the map engine on the same mix: each aggregated RMS and the
/// baseline-normalised index, for a spring, the battery mass, the wheelbase (which moves the
/// road's delay) and the battery's e (which moves the evaluated position, not the baseline).
#[test]
fn road_mix_sensitivities_match_finite_differences_of_the_map() {
    use crate::conventions::Corner;
    use crate::study::Parameter;
    let base = small_study();
    let (mix, _) = two_road_mix(&base);
    let (e, f) = (0.25, -0.15);
    let roads: Vec<(&RoadSpectrum, f64)> =
        mix.roads().iter().map(|r| (&r.road, r.weight)).collect();
    let sens = base.sensitivities_over_roads(e, f, &roads).unwrap();
    let mut spec = MapSpec::new(MapGrid::from_triples([e, e, 1.0], [f, f, 1.0]).unwrap());
    spec.roads = Some(mix.clone());
    spec.comfort = false;
    let map_at = |study: &Study, e: f64, f: f64| {
        let engine = MapEngine::new(study, &spec).unwrap();
        (engine.quantities().to_vec(), engine.evaluate(e, f).unwrap())
    };
    let (names, nominal) = map_at(&base, e, f);
    for (q, n) in names.iter().enumerate() {
        let s = sens.quantities.iter().position(|x| x == n).unwrap();
        close(sens.rms[s], nominal.rms[q], n);
    }
    let params = Parameter::all();
    for p in [
        Parameter::Spring(Corner::FrontLeft),
        Parameter::BatteryMass,
        Parameter::A,
        Parameter::E,
    ] {
        let i = params.iter().position(|&x| x == p).unwrap();
        let v = p.value(&base.vehicle.with_battery_at(e, f));
        let h = 1e-5 * v.abs().max(1e-2);
        let at = |x: f64| {
            if p == Parameter::E {
                map_at(&base, x, f).1
            } else {
                let mut s = base.clone();
                p.set(&mut s.vehicle, x);
                map_at(&s, e, f).1
            }
        };
        let (hi, lo) = (at(v + h), at(v - h));
        let fd_close = |fd: f64, an: f64, what: &str| {
            assert!(
                (fd - an).abs() <= 1e-5 * an.abs().max(1e-9 * fd.abs().max(1e-30)) + 1e-14,
                "{what} w.r.t. {p:?}: finite difference {fd} vs analytic {an}"
            );
        };
        for (q, n) in names.iter().enumerate() {
            let s = sens.quantities.iter().position(|x| x == n).unwrap();
            fd_close((hi.rms[q] - lo.rms[q]) / (2.0 * h), sens.d_rms[i][s], n);
        }
        for (k, set) in sens.index_sets.iter().enumerate() {
            fd_close(
                (hi.index[k] - lo.index[k]) / (2.0 * h),
                sens.d_index[i][k],
                set,
            );
        }
    }
}
