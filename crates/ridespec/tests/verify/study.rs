//! The paper study (docs/conventions.md#paper-study, #vibration-index): shape of the result, the
//! vibration index's defining properties, mirror symmetry of the battery cases, an independent
//! recomputation of some RMS values, and validation errors naming the study-file key.

use crate::assert_key;
use ridespec::conventions::GRAVITY;
use ridespec::frf::Frf;
use ridespec::model::full_car::outputs;
use ridespec::road::coherence::isotropic;
use ridespec::study::{Aggregation, PsdSpeeds, Study, StudyResult};
use ridespec::C64;
use std::f64::consts::PI;
use std::sync::OnceLock;

fn paper_result() -> &'static StudyResult {
    static RESULT: OnceLock<StudyResult> = OnceLock::new();
    RESULT.get_or_init(|| Study::paper().run(PsdSpeeds::Report, &|_| {}).unwrap())
}

#[test]
fn paper_study_shape() {
    let r = paper_result();
    assert_eq!(r.cases.len(), 9);
    assert_eq!(r.speeds_mps.len(), 46);
    assert_eq!(r.speeds_mps[0], 1.0);
    assert_eq!(r.speeds_mps[45], 46.0);
    // The paper's three quantities first, then those of the battery-and-comfort index.
    assert_eq!(r.quantities[..3], ["heave_m", "roll_rad", "pitch_rad"]);
    assert_eq!(r.quantities.len(), r.units.len());
    assert_eq!(r.freqs_hz.len(), 2048);
    for (i, c) in r.cases.iter().enumerate() {
        assert_eq!(c.number, i + 1);
        assert_eq!(c.rms.len(), 46);
        for row in &c.rms {
            assert_eq!(row.len(), r.quantities.len());
            assert!(row.iter().all(|x| x.is_finite() && *x > 0.0 || *x == 0.0));
        }
        assert!(c.rms.iter().all(|row| row[0] > 0.0 && row[2] > 0.0));
        // Report speeds 3, 10, 18, 27, 40 m/s, three quantities each, on the whole grid.
        assert_eq!(c.psd.len(), 5);
        for p in &c.psd {
            let (v, per_q) = (&p.speed_mps, p.rows());
            assert!([3.0, 10.0, 18.0, 27.0, 40.0].contains(v));
            assert_eq!(per_q.len(), r.quantities.len());
            assert!(per_q.iter().all(|g| g.len() == 2048));
        }
        // The static tyre loads carry the whole weight (physical balance).
        let car = Study::paper().vehicle;
        let weight =
            (car.body_mass_kg + car.battery.mass_kg + car.wheel_mass_kg.iter().sum::<f64>())
                * GRAVITY;
        let total: f64 = c.static_tyre_loads_n.iter().sum();
        assert!((total - weight).abs() <= 1e-9 * weight, "case {}", i + 1);
        assert_eq!(c.modal.modes.len(), 7);
    }
    // Two index sets (paper, battery-comfort) × mean, max (no weights given).
    assert_eq!(r.indices.len(), 4);
    assert_eq!(r.index().set, "paper");
    assert_eq!(r.index().aggregation, Aggregation::Mean);
}

/// The index's defining properties (docs/conventions.md#vibration-index), for each aggregation.
#[test]
fn vibration_index_properties() {
    let r = paper_result();
    for idx in &r.indices {
        // Aggregation by hand from the RMS tables.
        // The index set's quantities, as columns of the RMS table.
        let cols: Vec<usize> = idx
            .quantities
            .iter()
            .map(|q| r.column(q).unwrap())
            .collect();
        for (c, case) in r.cases.iter().enumerate() {
            for (q, &col) in cols.iter().enumerate() {
                let xs: Vec<f64> = case.rms.iter().map(|row| row[col]).collect();
                let want = match idx.aggregation {
                    Aggregation::Mean => xs.iter().sum::<f64>() / xs.len() as f64,
                    Aggregation::Max => xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                    Aggregation::WeightedMean => unreachable!(),
                };
                assert!((idx.aggregated[c][q] - want).abs() <= 1e-12 * want);
            }
        }
        for q in 0..cols.len() {
            let col: Vec<f64> = idx.normalised.iter().map(|n| n[q]).collect();
            assert!(col.iter().all(|x| (0.0..=1.0).contains(x)));
            let agg: Vec<f64> = idx.aggregated.iter().map(|a| a[q]).collect();
            let (lo, hi) = agg
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                    (l.min(x), h.max(x))
                });
            if hi > lo {
                assert!(
                    col.contains(&0.0) && col.contains(&1.0),
                    "quantity {q}: {col:?}"
                );
                for (n, a) in col.iter().zip(&agg) {
                    assert!((n - (a - lo) / (hi - lo)).abs() <= 1e-12);
                }
            }
        }
        for c in 0..9 {
            let sum: f64 = idx.normalised[c].iter().sum();
            assert!((idx.index[c] - sum).abs() <= 1e-12);
        }
        // Ranks (1 = lowest index) are competition ranks ("1224", src/study.rs): a case's
        // rank is 1 + the number of cases with a clearly lower index; indices equal to
        // rounding (mirror batteries on a symmetric car) share a rank. Without ties that is a
        // permutation of 1..=9.
        let tie = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-12);
        for c in 0..9 {
            let lower = (0..9)
                .filter(|&d| idx.index[d] < idx.index[c] && !tie(idx.index[c], idx.index[d]))
                .count();
            assert_eq!(idx.rank[c], 1 + lower, "case {}: {:?}", c + 1, idx.index);
        }
        assert!(idx.rank.contains(&1));
        let distinct = |v: &[f64]| {
            let mut s = v.to_vec();
            s.sort_by(f64::total_cmp);
            s.windows(2).all(|w| !tie(w[0], w[1]))
        };
        if distinct(&idx.index) {
            let mut ranks = idx.rank.clone();
            ranks.sort_unstable();
            assert_eq!(ranks, (1..=9).collect::<Vec<_>>());
        }
        // Mirror cases (2/3, 4/5) have equal paper indices and therefore equal ranks. (Not the
        // battery-comfort index: its driver seat sits on one side of the car.)
        if idx.set == "paper" {
            assert_eq!(idx.rank[1], idx.rank[2]);
            assert_eq!(idx.rank[3], idx.rank[4]);
        }
        // Rank order follows the index order.
        for a in 0..9 {
            for b in 0..9 {
                if idx.index[a] < idx.index[b] && !tie(idx.index[a], idx.index[b]) {
                    assert!(idx.rank[a] < idx.rank[b]);
                }
            }
        }
        assert!(idx.change_pct[0].iter().all(|&x| x == 0.0));
        for c in 0..9 {
            for q in 0..cols.len() {
                let base = idx.aggregated[0][q];
                let want = 100.0 * (idx.aggregated[c][q] - base) / base;
                assert!((idx.change_pct[c][q] - want).abs() <= 1e-9);
            }
        }
    }
}

/// Mirror cases (f → −f): 2 vs 3 and 4 vs 5. The paper car is left/right symmetric and the
/// default road (equal tracks, real isotropic coherence) is too, so heave, roll and pitch RMS
/// are equal at every speed (roll changes sign, not size). Tolerance 1e-9 relative: the two
/// FRFs come from separate LU factorisations of mirrored matrices. Static: same heave and pitch,
/// opposite roll.
#[test]
fn mirror_cases_have_equal_rms() {
    let r = paper_result();
    for (a, b) in [(1, 2), (3, 4)] {
        let (ca, cb) = (&r.cases[a], &r.cases[b]);
        assert_eq!(ca.case.e_m, cb.case.e_m);
        assert_eq!(ca.case.f_m, -cb.case.f_m);
        for (s, (ra, rb)) in ca.rms.iter().zip(&cb.rms).enumerate() {
            for q in 0..3 {
                assert!(
                    (ra[q] - rb[q]).abs() <= 1e-9 * ra[q],
                    "cases {} and {}, speed {}, quantity {q}: {} vs {}",
                    a + 1,
                    b + 1,
                    r.speeds_mps[s],
                    ra[q],
                    rb[q]
                );
            }
        }
        let (sa, sb) = (&ca.static_q, &cb.static_q);
        assert!((sa[0] - sb[0]).abs() <= 1e-12 && (sa[2] - sb[2]).abs() <= 1e-12);
        assert!((sa[1] + sb[1]).abs() <= 1e-12 && sa[1].abs() > 1e-6);
    }
    // Cases on the x axis (1, 6–9) do not roll statically.
    for c in [0, 5, 6, 7, 8] {
        assert!(r.cases[c].static_q[1].abs() < 1e-12);
    }
}

/// The study's RMS for an eccentric case at two speeds, recomputed from the FRF with the
/// literal input matrix of docs/conventions.md#input-matrix and the road written out by hand
/// (ISO 8608 class A mean, w = 2, band 0.011–2.83 cycles/m, isotropic coherence ρ = κK₁(κ) with
/// κ = 2π·n·B, B = 1.6 m), integrated by the trapezoid rule over the whole grid. Tolerance 1e-9
/// relative.
#[test]
fn study_rms_recomputed_by_hand() {
    let r = paper_result();
    let study = Study::paper();
    let case = &r.cases[1];
    let car = study.vehicle.with_battery_at(case.case.e_m, case.case.f_m);
    let model = car.linear_model(study.formulation).unwrap();
    let grid = study.grid.build().unwrap();
    let frf = Frf::compute(&model, &grid).unwrap();
    let rows: Vec<_> = outputs::body_displacements()
        .iter()
        .map(|q| frf.output(q).unwrap())
        .collect();
    let f = grid.freqs_hz();
    let wheelbase = car.a_m + car.b_m;
    for (s, v) in [(9usize, 10.0), (26, 27.0)] {
        assert_eq!(r.speeds_mps[s], v);
        for (q, row) in rows.iter().enumerate() {
            let g: Vec<f64> = (0..f.len())
                .map(|k| {
                    let n = f[k] / v;
                    if !(0.011..=2.83).contains(&n) {
                        return 0.0;
                    }
                    let gd = 16e-6 * (n / 0.1f64).powi(-2) / v;
                    let rho = isotropic(2.0 * PI * n * 1.6, 2.0);
                    let h = row.at(k);
                    let e = C64::from_polar(1.0, -2.0 * PI * f[k] * wheelbase / v);
                    let a = h[0] + h[2] * e; // right track: FR + RR delayed
                    let bl = h[1] + h[3] * e; // left track: FL + RL delayed
                                              // |A|²G + |Bl|²G + 2Re(Bl·ρG·A*), written out
                                              // (docs/conventions.md#input-matrix).
                    gd * (a.norm_sqr() + bl.norm_sqr() + 2.0 * rho * (bl * a.conj()).re)
                })
                .collect();
            let ms: f64 = (1..f.len())
                .map(|k| 0.5 * (f[k] - f[k - 1]) * (g[k] + g[k - 1]))
                .sum();
            let want = ms.sqrt();
            let got = case.rms[s][q];
            assert!(
                (got - want).abs() <= 1e-9 * want,
                "speed {v}, quantity {q}: study {got} vs by hand {want}"
            );
            if let Some(per_q) = case.psd.iter().find(|p| p.speed_mps == v).map(|p| p.rows()) {
                for k in 0..f.len() {
                    assert!((per_q[q][k] - g[k]).abs() <= 1e-9 * g[k].abs() + 1e-30);
                }
            }
        }
    }
}

/// Validation errors name the study-file key.
#[test]
fn invalid_studies_name_key() {
    type Edit = Box<dyn Fn(&mut Study)>;
    type KeyCheck = Box<dyn Fn(&str) -> bool>;
    let cases: Vec<(Edit, KeyCheck)> = vec![
        (
            Box::new(|s| s.speeds_mps.clear()),
            Box::new(|k| k == "speeds.list_mps"),
        ),
        (
            Box::new(|s| s.speeds_mps[3] = f64::NAN),
            Box::new(|k| k == "speeds.list_mps[3]"),
        ),
        (
            Box::new(|s| s.speeds_mps[0] = -1.0),
            Box::new(|k| k == "speeds.list_mps[0]"),
        ),
        (
            Box::new(|s| s.report_speeds_mps = vec![3.5]),
            Box::new(|k| k == "speeds.report_mps[0]"),
        ),
        (
            Box::new(|s| s.integration_band_hz = Some((20.0, 0.5))),
            Box::new(|k| k == "integration.band_hz"),
        ),
        (
            Box::new(|s| s.integration_band_hz = Some((f64::NAN, 5.0))),
            Box::new(|k| k == "integration.band_hz"),
        ),
        (
            Box::new(|s| s.road.band_cpm = (2.83, 0.011)),
            Box::new(|k| k == "road.band_cpm"),
        ),
        (
            Box::new(|s| s.grid.points = 1),
            Box::new(|k| k.starts_with("grid")),
        ),
        (
            Box::new(|s| s.grid.f_min_hz = f64::NAN),
            Box::new(|k| k.starts_with("grid")),
        ),
        (
            Box::new(|s| s.vehicle.body_mass_kg = -1.0),
            Box::new(|k| k == "vehicle.body_mass_kg"),
        ),
        (
            Box::new(|s| s.vehicle.spring_n_per_m[1] = f64::NAN),
            Box::new(|k| k == "vehicle.spring_n_per_m[1]"),
        ),
        (
            Box::new(|s| s.cases.clear()),
            Box::new(|k| k.starts_with("case")),
        ),
        (
            // The key's exact prefix (`case[i]` or `cases[i]`) is being settled elsewhere.
            Box::new(|s| s.cases[4].e_m = f64::NAN),
            Box::new(|k| k.starts_with("case") && k.contains("[4]") && k.ends_with("e_m")),
        ),
        (
            Box::new(|s| s.aggregation = Aggregation::WeightedMean),
            Box::new(|k| k == "index.aggregation"),
        ),
        (
            Box::new(|s| s.speed_weights = Some(vec![1.0; 3])),
            Box::new(|k| k == "index.speed_weights"),
        ),
        (
            Box::new(|s| s.speed_weights = Some(vec![0.0; 46])),
            Box::new(|k| k == "index.speed_weights"),
        ),
    ];
    for (i, (edit, pred)) in cases.iter().enumerate() {
        let mut s = Study::paper();
        edit(&mut s);
        assert_key(s.validate().unwrap_err(), pred, &format!("edit {i}"));
        // `run` validates first and reports the same error.
        assert_key(
            s.run(PsdSpeeds::Report, &|_| {}).unwrap_err(),
            pred,
            &format!("run, edit {i}"),
        );
    }
    Study::paper().validate().unwrap();
}

/// A small custom study with an integration band and speed weights: RMS over the band is the
/// trapezoid rule over the grid points inside it (recomputed from the kept PSDs), and the
/// weighted mean is `Σ w_s x_s / Σ w_s` by hand. Tolerance 1e-12 relative.
#[test]
fn integration_band_and_weighted_mean() {
    let mut study = Study::paper();
    study.cases.truncate(3);
    study.speeds_mps = vec![5.0, 12.0, 30.0];
    study.report_speeds_mps = vec![5.0, 12.0, 30.0];
    study.speed_weights = Some(vec![1.0, 3.0, 0.5]);
    study.aggregation = Aggregation::WeightedMean;
    study.integration_band_hz = Some((0.5, 8.0));
    let r = study.run(PsdSpeeds::All, &|_| {}).unwrap();
    let f = &r.freqs_hz;
    let inside: Vec<usize> = (0..f.len())
        .filter(|&k| (0.5..=8.0).contains(&f[k]))
        .collect();
    for case in &r.cases {
        for (s, p) in case.psd.iter().enumerate() {
            let (v, per_q) = (&p.speed_mps, p.rows());
            assert_eq!(*v, study.speeds_mps[s]);
            assert_eq!(per_q.len(), r.quantities.len());
            for (q, g) in per_q.iter().enumerate() {
                let ms: f64 = inside
                    .windows(2)
                    .map(|p| 0.5 * (f[p[1]] - f[p[0]]) * (g[p[1]] + g[p[0]]))
                    .sum();
                let got = case.rms[s][q];
                assert!((got - ms.sqrt()).abs() <= 1e-12 * got, "band RMS");
                // The band excludes part of the response: below the whole-grid RMS.
                let full: f64 = (1..f.len())
                    .map(|k| 0.5 * (f[k] - f[k - 1]) * (g[k] + g[k - 1]))
                    .sum();
                assert!(got < full.sqrt());
            }
        }
    }
    let idx = r.index();
    assert_eq!(idx.aggregation, Aggregation::WeightedMean);
    assert_eq!(r.indices.len(), 6);
    for (c, case) in r.cases.iter().enumerate() {
        for q in 0..3 {
            let want = (case.rms[0][q] + 3.0 * case.rms[1][q] + 0.5 * case.rms[2][q]) / 4.5;
            assert!((idx.aggregated[c][q] - want).abs() <= 1e-12 * want);
        }
    }
}

/// `Study::run_streaming` hands every case to the sink once, in case order, with the same
/// values as `Study::run` computes, and keeps in the result what the sink leaves; a sink error
/// stops the run and is returned.
#[test]
fn run_streaming_hands_cases_in_order() {
    let want = paper_result();
    let mut seen = Vec::new();
    let mut psd_rows = 0;
    let got = Study::paper()
        .run_streaming(PsdSpeeds::Report, &|_| {}, &mut |c| {
            seen.push(c.number);
            let w = &want.cases[c.number - 1];
            assert_eq!(c.rms, w.rms);
            assert_eq!(c.psd.len(), w.psd.len());
            for (p, q) in c.psd.iter().zip(&w.psd) {
                assert_eq!(p.speed_mps, q.speed_mps);
                assert_eq!(p.rows(), q.rows());
            }
            psd_rows += c.psd.len();
            c.psd = Vec::new();
            Ok::<(), ridespec::Error>(())
        })
        .unwrap();
    assert_eq!(seen, (1..=9).collect::<Vec<_>>());
    assert_eq!(psd_rows, 9 * 5);
    assert!(got.cases.iter().all(|c| c.psd.is_empty()));
    for (a, b) in got.indices.iter().zip(&want.indices) {
        assert_eq!(a.index, b.index);
        assert_eq!(a.rank, b.rank);
    }

    #[derive(Debug, PartialEq)]
    enum Stop {
        Sink(usize),
        Lib,
    }
    impl From<ridespec::Error> for Stop {
        fn from(_: ridespec::Error) -> Self {
            Stop::Lib
        }
    }
    let mut calls = 0;
    let err = Study::paper()
        .run_streaming(PsdSpeeds::Report, &|_| {}, &mut |c| {
            calls += 1;
            if c.number == 3 {
                Err(Stop::Sink(3))
            } else {
                Ok(())
            }
        })
        .unwrap_err();
    assert_eq!(err, Stop::Sink(3));
    assert_eq!(calls, 3, "no case after the failing one reaches the sink");
}

/// Road holding (every study computes it): the suspension travel and the dynamic tyre force
/// of each corner recomputed by hand from the FRF of the body and wheel coordinates (travel
/// `z + y·φ − x·θ − z_i`, force `(kt + jω·ct)·(u_i − z_i)`) and the input spectral matrix
/// written out; the margin is `F_static / σ_F` and the lift-off probability the Gaussian tail
/// `½·erfc(margin/√2)`.
#[test]
fn road_holding_recomputed_by_hand() {
    let r = paper_result();
    let study = Study::paper();
    let case = &r.cases[1];
    assert_eq!(case.road_holding.len(), r.speeds_mps.len());
    let car = study.vehicle.with_battery_at(case.case.e_m, case.case.f_m);
    let model = car.linear_model(study.formulation).unwrap();
    let grid = study.grid.build().unwrap();
    let frf = Frf::compute(&model, &grid).unwrap();
    let body: Vec<_> = outputs::body_displacements()
        .iter()
        .map(|q| frf.output(q).unwrap())
        .collect();
    let f = grid.freqs_hz();
    let wheelbase = car.a_m + car.b_m;
    let corners = [
        ("wheel_fr", car.a_m, -car.c_m),
        ("wheel_fl", car.a_m, car.d_m),
        ("wheel_rr", -car.b_m, -car.c_m),
        ("wheel_rl", -car.b_m, car.d_m),
    ];
    for (s, v) in [(9usize, 10.0), (26, 27.0)] {
        let row = &case.road_holding[s];
        assert_eq!(row.speed_mps, v);
        for (c, &(wheel, x, y)) in corners.iter().enumerate() {
            let w = frf.output(&model.dof_output(wheel).unwrap()).unwrap();
            let (kt, ct) = (car.tyre_stiffness_n_per_m[c], car.tyre_damping_n_s_per_m[c]);
            // The RMS of a quantity whose FRF to the four inputs is h(k).
            let rms = |h: &dyn Fn(usize) -> [C64; 4]| -> f64 {
                let g: Vec<f64> = (0..f.len())
                    .map(|k| {
                        let n = f[k] / v;
                        if !(0.011..=2.83).contains(&n) {
                            return 0.0;
                        }
                        let gd = 16e-6 * (n / 0.1f64).powi(-2) / v;
                        let rho = isotropic(2.0 * PI * n * 1.6, 2.0);
                        let h = h(k);
                        let e = C64::from_polar(1.0, -2.0 * PI * f[k] * wheelbase / v);
                        let a = h[0] + h[2] * e;
                        let bl = h[1] + h[3] * e;
                        gd * (a.norm_sqr() + bl.norm_sqr() + 2.0 * rho * (bl * a.conj()).re)
                    })
                    .collect();
                (1..f.len())
                    .map(|k| 0.5 * (f[k] - f[k - 1]) * (g[k] + g[k - 1]))
                    .sum::<f64>()
                    .sqrt()
            };
            let travel = rms(&|k| {
                std::array::from_fn(|j| {
                    body[0].at(k)[j] + y * body[1].at(k)[j] - x * body[2].at(k)[j] - w.at(k)[j]
                })
            });
            let force = rms(&|k| {
                let jw = C64::new(kt, 2.0 * PI * f[k] * ct);
                std::array::from_fn(|j| {
                    let u = if j == c { 1.0 } else { 0.0 };
                    jw * (C64::new(u, 0.0) - w.at(k)[j])
                })
            });
            let got = (row.suspension_travel_rms_m[c], row.tyre_force_rms_n[c]);
            assert!(
                (got.0 - travel).abs() <= 1e-9 * travel,
                "{v} m/s corner {c}: travel {} vs {travel}",
                got.0
            );
            assert!(
                (got.1 - force).abs() <= 1e-9 * force,
                "{v} m/s corner {c}: force {} vs {force}",
                got.1
            );
            let load = -kt * case.static_q[3 + c];
            let margin = load / force;
            assert!((row.road_holding_margin[c] - margin).abs() <= 1e-9 * margin);
            assert!((row.dynamic_load_coefficient[c] - 1.0 / margin).abs() <= 1e-9 / margin);
            let tail = 0.5 * erfc_by_series(margin / 2f64.sqrt());
            assert!(
                (row.lift_off_probability[c] - tail).abs() <= 1e-6 * tail + 1e-300,
                "{} vs {tail}",
                row.lift_off_probability[c]
            );
        }
        let worst = row.worst_corner();
        assert!((0..4).all(|c| row.road_holding_margin[worst] <= row.road_holding_margin[c]));
    }
}

/// erfc by its continued fraction (Lentz), independent of the library's: for x > 2 the
/// fraction converges quickly, below that the Maclaurin series of erf does.
fn erfc_by_series(x: f64) -> f64 {
    if x < 2.0 {
        let mut term = x;
        let mut sum = x;
        for n in 1..200 {
            term *= -x * x / n as f64;
            sum += term / (2 * n + 1) as f64;
        }
        return 1.0 - 2.0 / PI.sqrt() * sum;
    }
    // erfc(x) = exp(−x²)/√π · 1/(x + 1/2/(x + 1/(x + 3/2/(x + …)))).
    let mut frac = x;
    for k in (1..200).rev() {
        frac = x + (k as f64 / 2.0) / frac;
    }
    (-x * x).exp() / PI.sqrt() / frac
}
