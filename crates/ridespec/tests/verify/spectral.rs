//! Response spectra (docs/conventions.md#input-matrix, #rms, #verification): the fast engine
//! (`InputMatrix`, `InputSpectra`, `SpectralKernel`) against the literal quadratic form `h·G_uu·hᴴ`
//! with `G_uu` written out here from the text of docs/conventions.md#input-matrix (consistent) and
//! of the paper's Eq. 15 (paper-as-printed); properties of `G_uu`; symmetry; trapezoidal
//! quadrature.

use crate::{asymmetric_car, SplitMix};
use ridespec::conventions::Corner;
use ridespec::frf::{FrequencyGrid, Frf, OutputFrf, Spacing};
use ridespec::model::full_car::outputs;
use ridespec::model::{Battery, Formulation, FullCar, OutputRow};
use ridespec::road::{ClassBound, Coherence, IsoClass, RoadSpectrum, TrackPsd, TwoTrackSpectra};
use ridespec::spectral::{rms, trapezoid_weights, InputMatrix, InputSpectra, SpectralKernel};
use ridespec::C64;
use std::f64::consts::PI;

/// docs/conventions.md#input-matrix, literally: inputs 1 FR, 2 FL, 3 RR, 4 RL; tracks R, L, R, L;
/// fronts 1, 2; `G_uu[i][j] = G_{track(i),track(j)}·p_ij`, `p = e^{+j2πfτ}` for (front, rear),
/// `e^{−j2πfτ}` for (rear, front), 1 otherwise; `G_RL = conj(G_LR)`; τ = L/v.
pub(crate) fn spec_guu(s: &TwoTrackSpectra, f: f64, v: f64, wheelbase: f64) -> [[C64; 4]; 4] {
    let right = [true, false, true, false];
    let front = [true, true, false, false];
    let tau = wheelbase / v;
    let mut g = [[C64::new(0.0, 0.0); 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            let base = match (right[i], right[j]) {
                (true, true) => C64::new(s.rr, 0.0),
                (false, false) => C64::new(s.ll, 0.0),
                (false, true) => s.lr, // G_LR: i on the left, j on the right
                (true, false) => s.lr.conj(), // G_RL
            };
            let p = match (front[i], front[j]) {
                (true, false) => C64::from_polar(1.0, 2.0 * PI * f * tau),
                (false, true) => C64::from_polar(1.0, -2.0 * PI * f * tau),
                _ => C64::new(1.0, 0.0),
            };
            g[i][j] = base * p;
        }
    }
    g
}

/// The paper's Eq. 15 as printed, reading the letters: `S_LL` the left auto-spectrum, `S_RR`
/// the right one, `S_LR` the cross-spectrum everywhere (also where `S_RL` belongs), `σ = L/v`,
/// `ω = 2πf`. The paper's Eqs. 16–17 define `S_LL` from u1 (front right) and `S_RR` from u2
/// (front left), i.e. the letters are swapped against the geometry; the two readings agree
/// when both tracks have the same PSD, which is how the passing tests use this function (see
/// `paper_as_printed_auto_spectra_follow_eq16_definitions` for the case where they differ).
fn printed_eq15(s: &TwoTrackSpectra, f: f64, v: f64, wheelbase: f64) -> [[C64; 4]; 4] {
    let (ll, rr, lr) = (C64::new(s.ll, 0.0), C64::new(s.rr, 0.0), s.lr);
    let w_sigma = 2.0 * PI * f * wheelbase / v;
    let em = C64::from_polar(1.0, -w_sigma);
    let ep = C64::from_polar(1.0, w_sigma);
    [
        [ll, lr, ll * em, lr * em],
        [lr, rr, lr * em, rr * em],
        [ll * ep, lr * ep, ll, lr],
        [lr * ep, rr * ep, lr, rr],
    ]
}

/// `h·G·hᴴ = Σ_ij h_i G_ij conj(h_j)`.
pub(crate) fn quadratic_form(h: &[C64], g: &[[C64; 4]; 4]) -> C64 {
    let mut s = C64::new(0.0, 0.0);
    for i in 0..4 {
        for j in 0..4 {
            s += h[i] * g[i][j] * h[j].conj();
        }
    }
    s
}

/// `Σ_ij |h_i G_ij h_j|`: the scale against which rounding in the form is judged.
pub(crate) fn form_scale(h: &[C64], g: &[[C64; 4]; 4]) -> f64 {
    let mut s = 0.0;
    for i in 0..4 {
        for j in 0..4 {
            s += (h[i] * g[i][j] * h[j].conj()).norm();
        }
    }
    s
}

struct Setup {
    car: FullCar,
    freqs: Vec<f64>,
    rows: Vec<OutputFrf>,
}

fn setup(car: FullCar, formulation: Formulation, grid: &FrequencyGrid) -> (Setup, InputMatrix) {
    let model = car.linear_model(formulation).unwrap();
    let frf = Frf::compute(&model, grid).unwrap();
    let mut quantities: Vec<OutputRow> = outputs::body_displacements();
    quantities.push(outputs::suspension_deflection(&car, Corner::FrontRight));
    quantities.push(outputs::suspension_deflection(&car, Corner::RearLeft));
    quantities.push(outputs::tyre_force(&car, Corner::RearRight));
    quantities.push(outputs::body_point("seat", 0.4, 0.35));
    let rows = quantities.iter().map(|q| frf.output(q).unwrap()).collect();
    let layout = InputMatrix::new(&model.inputs, formulation).unwrap();
    (
        Setup {
            car,
            freqs: grid.freqs_hz().to_vec(),
            rows,
        },
        layout,
    )
}

/// Two different tracks (or, with `equal`, two tracks with the right track's PSD) and a
/// complex coherence ρ = 0.35 + 0.25j (a one-entry table holds its value everywhere).
fn complex_road(equal: bool) -> RoadSpectrum {
    let right = TrackPsd::iso8608(IsoClass::B, ClassBound::Mean);
    RoadSpectrum {
        left: if equal {
            right.clone()
        } else {
            TrackPsd::PowerLaw {
                gd_n0_m3: 90e-6,
                n0_cpm: 0.1,
                waviness: 2.4,
            }
        },
        right,
        coherence: Coherence::Table {
            n_cpm: vec![0.5],
            rho: vec![C64::new(0.35, 0.25)],
        },
        band_cpm: (0.011, 2.83),
    }
}

/// The road's temporal spectra written out by hand from docs/conventions.md#input-matrix for
/// `complex_road`.
fn complex_road_by_hand(f: f64, v: f64, equal: bool) -> TwoTrackSpectra {
    let n = f / v;
    if !(0.011..=2.83).contains(&n) {
        return TwoTrackSpectra::ZERO;
    }
    let rr = 64e-6 * (n / 0.1f64).powi(-2) / v;
    let ll = if equal {
        rr
    } else {
        90e-6 * (n / 0.1f64).powf(-2.4) / v
    };
    TwoTrackSpectra {
        rr,
        ll,
        lr: C64::new(0.35, 0.25) * (rr * ll).sqrt(),
    }
}

/// The engine against the literal form, PSD per frequency and mean square. Tolerance 1e-11 of
/// `Σ|h_i G_ij h_j|` (the engine regroups the 16 products into 7 terms; only rounding differs).
fn check_engine(
    formulation: Formulation,
    s: &Setup,
    layout: &InputMatrix,
    spectra: &InputSpectra,
    by_hand: &dyn Fn(usize) -> TwoTrackSpectra,
    v: f64,
) {
    let weights = trapezoid_weights(&s.freqs, None);
    let kernel = SpectralKernel::new(layout, &s.rows).unwrap();
    let wheelbase = s.car.a_m + s.car.b_m;
    for (o, row) in s.rows.iter().enumerate() {
        let mut psd = vec![0.0; s.freqs.len()];
        kernel.psd(spectra, o, &mut psd);
        let mut ms = 0.0;
        let mut ms_scale = 0.0;
        for (k, &f) in s.freqs.iter().enumerate() {
            let sp = by_hand(k);
            let g = match formulation {
                Formulation::Consistent => spec_guu(&sp, f, v, wheelbase),
                Formulation::PaperAsPrinted => printed_eq15(&sp, f, v, wheelbase),
            };
            let h = row.at(k);
            let q = quadratic_form(h, &g);
            let scale = form_scale(h, &g);
            if formulation == Formulation::Consistent {
                // Hermitian G_uu: the form is real.
                assert!(q.im.abs() <= 1e-12 * scale.max(1e-300), "Im {q}");
            }
            assert!(
                (psd[k] - q.re).abs() <= 1e-11 * scale + 1e-300,
                "{formulation:?} {}: f = {f} engine {} vs form {}",
                row.name,
                psd[k],
                q.re
            );
            ms += weights[k] * q.re;
            ms_scale += weights[k] * scale;
        }
        let engine_ms = kernel.mean_square(spectra, o);
        assert!(
            (engine_ms - ms).abs() <= 1e-11 * ms_scale,
            "{formulation:?} {}: mean square {engine_ms} vs {ms}",
            row.name
        );
        assert!((rms(&psd, &weights) - ms.max(0.0).sqrt()).abs() <= 1e-6 * ms.max(0.0).sqrt());
    }
}

#[test]
fn engine_matches_literal_form_with_complex_coherence() {
    let grid = FrequencyGrid::new(0.05, 60.0, 160, Spacing::Log).unwrap();
    for formulation in [Formulation::Consistent, Formulation::PaperAsPrinted] {
        // Different track PSDs for the consistent form; equal ones for the printed form, whose
        // L/R reading is ambiguous (see `printed_eq15`).
        let equal = formulation == Formulation::PaperAsPrinted;
        let road = complex_road(equal);
        road.validate().unwrap();
        let (s, layout) = setup(asymmetric_car(), formulation, &grid);
        for &v in &[3.0, 13.7, 41.0] {
            let weights = trapezoid_weights(&s.freqs, None);
            let spectra = InputSpectra::new(&layout, &road, &s.freqs, v, &weights).unwrap();
            let freqs = s.freqs.clone();
            check_engine(
                formulation,
                &s,
                &layout,
                &spectra,
                &|k| complex_road_by_hand(freqs[k], v, equal),
                v,
            );
        }
    }
}

/// Arbitrary per-frequency two-track spectra (random auto-spectra, a random complex
/// cross-spectrum with |G_LR| ≤ √(G_LL·G_RR)) through `InputSpectra::from_spectra`. For the
/// printed form the left auto-spectrum is set equal to the right one (see `printed_eq15`).
#[test]
fn engine_matches_literal_form_for_arbitrary_spectra() {
    let grid = FrequencyGrid::new(0.2, 30.0, 90, Spacing::Linear).unwrap();
    let mut rng = SplitMix(42);
    let spectra: Vec<TwoTrackSpectra> = grid
        .freqs_hz()
        .iter()
        .map(|_| {
            let rr = rng.uniform(0.1, 2.0) * 1e-5;
            let ll = rng.uniform(0.1, 2.0) * 1e-5;
            let mag = rng.uniform(0.0, 1.0) * (rr * ll).sqrt();
            TwoTrackSpectra {
                rr,
                ll,
                lr: C64::from_polar(mag, rng.uniform(-PI, PI)),
            }
        })
        .collect();
    for formulation in [Formulation::Consistent, Formulation::PaperAsPrinted] {
        let (s, layout) = setup(asymmetric_car(), formulation, &grid);
        let v = 17.0;
        let spectra: Vec<TwoTrackSpectra> = match formulation {
            Formulation::Consistent => spectra.clone(),
            Formulation::PaperAsPrinted => spectra
                .iter()
                .map(|t| TwoTrackSpectra {
                    rr: t.rr,
                    ll: t.rr,
                    lr: t.lr * (t.rr / t.ll).sqrt(),
                })
                .collect(),
        };
        let weights = trapezoid_weights(&s.freqs, None);
        let engine = InputSpectra::from_spectra(&layout, &s.freqs, &spectra, v, &weights).unwrap();
        check_engine(formulation, &s, &layout, &engine, &|k| spectra[k], v);
    }
}

/// The layouts simplified for a road's symmetries (equal tracks, real or zero cross-spectrum)
/// give the literal form `h·G_uu·hᴴ` too, with fewer columns; a simplified layout refuses
/// spectra that lack the property it assumes.
#[test]
fn simplified_layouts_match_literal_form() {
    let grid = FrequencyGrid::new(0.05, 60.0, 160, Spacing::Log).unwrap();
    let other = TrackPsd::PowerLaw {
        gd_n0_m3: 90e-6,
        n0_cpm: 0.1,
        waviness: 2.4,
    };
    let iso_b = TrackPsd::iso8608(IsoClass::B, ClassBound::Mean);
    let road = |left: &TrackPsd, coherence: Coherence| RoadSpectrum {
        right: iso_b.clone(),
        left: left.clone(),
        coherence,
        band_cpm: (0.011, 2.83),
    };
    let isotropic = Coherence::Isotropic {
        track_spacing_m: 1.5,
        waviness: 2.0,
    };
    // (road, consistent columns expected): 12 in general.
    let roads = [
        (road(&iso_b, isotropic.clone()), 6),
        (road(&other, isotropic), 9),
        (road(&other, Coherence::Independent), 6),
        (road(&iso_b, Coherence::Identical), 6),
        (road(&other, Coherence::Constant(-0.3)), 9),
    ];
    for (road, columns) in &roads {
        for formulation in [Formulation::Consistent, Formulation::PaperAsPrinted] {
            // The printed form's L/R letters are only unambiguous for equal tracks (see
            // `printed_eq15`).
            if formulation == Formulation::PaperAsPrinted && road.left != road.right {
                continue;
            }
            let (s, full) = setup(asymmetric_car(), formulation, &grid);
            let model = s.car.linear_model(formulation).unwrap();
            let layout = InputMatrix::for_road(&model.inputs, formulation, road).unwrap();
            assert!(layout.columns() <= full.columns());
            if formulation == Formulation::Consistent {
                assert_eq!(full.columns(), 12);
                assert_eq!(layout.columns(), *columns, "{road:?}");
            }
            for &v in &[3.0, 27.0] {
                let weights = trapezoid_weights(&s.freqs, None);
                let spectra = InputSpectra::new(&layout, road, &s.freqs, v, &weights).unwrap();
                let left = road.left.clone();
                let right = road.right.clone();
                let coherence = road.coherence.clone();
                let freqs = s.freqs.clone();
                let by_hand = move |k: usize| {
                    // Straight from the definitions, not through `RoadSpectrum::temporal`.
                    let n = freqs[k] / v;
                    if !(0.011..=2.83).contains(&n) {
                        return TwoTrackSpectra::ZERO;
                    }
                    let (rr, ll) = (right.gd(n) / v, left.gd(n) / v);
                    TwoTrackSpectra {
                        rr,
                        ll,
                        lr: coherence.rho(n) * (rr * ll).sqrt(),
                    }
                };
                check_engine(formulation, &s, &layout, &spectra, &by_hand, v);
            }
        }
    }
    // A layout simplified for equal tracks refuses a road whose tracks differ.
    let (s, _) = setup(asymmetric_car(), Formulation::Consistent, &grid);
    let model = s.car.linear_model(Formulation::Consistent).unwrap();
    let layout =
        InputMatrix::for_road(&model.inputs, Formulation::Consistent, &roads[0].0).unwrap();
    let weights = trapezoid_weights(&s.freqs, None);
    assert!(InputSpectra::new(&layout, &roads[1].0, &s.freqs, 10.0, &weights).is_err());
}

/// The cheaper per-row formula of docs/conventions.md#input-matrix,
/// `|A|²G_RR + |Bl|²G_LL + 2Re(Bl·G_LR·A*)`, with `A = h₁ + h₃e^{−j2πfτ}`,
/// `Bl = h₂ + h₄e^{−j2πfτ}`, agrees with the 4×4 form written above (this pins the hand-written
/// matrix to a second reading of the conventions), and `InputMatrix`'s own `G_uu` equals the
/// hand-written one, is Hermitian and positive semidefinite.
#[test]
fn input_matrix_is_hermitian_psd_and_matches_spec_text() {
    let car = asymmetric_car();
    let model = car.linear_model(Formulation::Consistent).unwrap();
    let layout = InputMatrix::new(&model.inputs, Formulation::Consistent).unwrap();
    // 7 distinct (spectrum, lag) groups for the full car, as the module documents.
    assert_eq!(layout.terms().len(), 7);
    let printed = InputMatrix::new(&model.inputs, Formulation::PaperAsPrinted).unwrap();
    let road = complex_road(false);
    let road_equal = complex_road(true);
    let wheelbase = car.a_m + car.b_m;
    let mut rng = SplitMix(3);
    for &v in &[2.0, 25.0] {
        for &f in &[0.1, 0.77, 2.5, 9.0, 31.0] {
            let s = road.temporal(f, v);
            let want = spec_guu(&s, f, v, wheelbase);
            let got = layout.matrix(&s, f, v);
            let scale = s.rr.max(s.ll);
            for i in 0..4 {
                for j in 0..4 {
                    assert!((got[i * 4 + j] - want[i][j]).norm() <= 1e-14 * scale);
                    assert!((got[i * 4 + j] - got[j * 4 + i].conj()).norm() <= 1e-14 * scale);
                }
            }
            // Positive semidefinite: xᴴGx ≥ 0 for random complex x (G has rank ≤ 2).
            for _ in 0..200 {
                let x: Vec<C64> = (0..4)
                    .map(|_| C64::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)))
                    .collect();
                let mut q = C64::new(0.0, 0.0);
                for i in 0..4 {
                    for j in 0..4 {
                        q += x[i].conj() * got[i * 4 + j] * x[j];
                    }
                }
                assert!(q.re >= -1e-13 * scale && q.im.abs() <= 1e-13 * scale);
            }
            // The cheaper formula, for random rows h.
            for _ in 0..20 {
                let h: Vec<C64> = (0..4)
                    .map(|_| C64::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)))
                    .collect();
                let e = C64::from_polar(1.0, -2.0 * PI * f * wheelbase / v);
                let a = h[0] + h[2] * e;
                let bl = h[1] + h[3] * e;
                let cheap =
                    a.norm_sqr() * s.rr + bl.norm_sqr() * s.ll + 2.0 * (bl * s.lr * a.conj()).re;
                let full = quadratic_form(&h, &want);
                assert!((cheap - full.re).abs() <= 1e-13 * scale && full.im.abs() <= 1e-13 * scale);
            }
            // The printed layout's matrix is Eq. 15 as printed.
            let se = road_equal.temporal(f, v);
            let got_p = printed.matrix(&se, f, v);
            let want_p = printed_eq15(&se, f, v, wheelbase);
            for i in 0..4 {
                for j in 0..4 {
                    assert!((got_p[i * 4 + j] - want_p[i][j]).norm() <= 1e-14 * scale);
                }
            }
        }
    }
}

fn symmetric_car(e: f64) -> FullCar {
    FullCar {
        body_mass_kg: 1450.0,
        roll_inertia_kg_m2: 690.0,
        pitch_inertia_kg_m2: 1950.0,
        a_m: 1.3,
        b_m: 1.65,
        c_m: 0.78,
        d_m: 0.78,
        cg_height_m: 0.5,
        spring_n_per_m: [26_000.0, 26_000.0, 22_500.0, 22_500.0],
        damper_n_s_per_m: [1_850.0, 1_850.0, 1_500.0, 1_500.0],
        tyre_stiffness_n_per_m: [178_000.0, 178_000.0, 186_000.0, 186_000.0],
        tyre_damping_n_s_per_m: [30.0, 30.0, 10.0, 10.0],
        wheel_mass_kg: [43.0, 43.0, 40.0, 40.0],
        battery: Battery {
            mass_kg: 310.0,
            e_m: e,
            f_m: 0.0,
        },
        payloads: Vec::new(),
        battery_mounts: None,
        seat: None,
    }
}

fn mean_squares(
    car: &FullCar,
    formulation: Formulation,
    road: &RoadSpectrum,
    v: f64,
    quantities: &[OutputRow],
) -> (Vec<Vec<f64>>, Vec<f64>, Vec<Vec<f64>>) {
    let grid = FrequencyGrid::new(0.01, 100.0, 600, Spacing::Log).unwrap();
    let model = car.linear_model(formulation).unwrap();
    let frf = Frf::compute(&model, &grid).unwrap();
    let rows: Vec<OutputFrf> = quantities.iter().map(|q| frf.output(q).unwrap()).collect();
    let layout = InputMatrix::new(&model.inputs, formulation).unwrap();
    let weights = trapezoid_weights(grid.freqs_hz(), None);
    let spectra = InputSpectra::new(&layout, road, grid.freqs_hz(), v, &weights).unwrap();
    let kernel = SpectralKernel::new(&layout, &rows).unwrap();
    let psd = (0..rows.len())
        .map(|o| {
            let mut g = vec![0.0; grid.len()];
            kernel.psd(&spectra, o, &mut g);
            g
        })
        .collect();
    let ms = (0..rows.len())
        .map(|o| kernel.mean_square(&spectra, o))
        .collect();
    // Per output and frequency, `Σ_i |h_i|²·max(G_RR, G_LL)`: the size of the terms the form
    // adds up, against which rounding is judged.
    let scale = rows
        .iter()
        .map(|row| {
            grid.freqs_hz()
                .iter()
                .enumerate()
                .map(|(k, &f)| {
                    let s = road.temporal(f, v);
                    row.at(k).iter().map(|h| h.norm_sqr()).sum::<f64>() * s.rr.max(s.ll)
                })
                .collect()
        })
        .collect();
    (psd, ms, scale)
}

/// docs/conventions.md#verification (symmetry): a left/right symmetric car (c = d, equal left and
/// right corners), a battery on the x axis and identical tracks give no roll. The roll PSD must
/// vanish to rounding. The engine sums the form as 7 grouped terms of size ~|h|²G that cancel, so
/// the residue is ~1e-16 of the terms: the PSD is below 1e-14 of `Σ|h_i|²G` at every frequency,
/// and the RMS (a square root) below 1e-7 of the same car's roll RMS on independent tracks.
/// Holds in both formulations (the printed Eq. 15 with identical tracks is also a rank-one
/// `G·a·aᴴ`).
#[test]
fn symmetric_car_on_identical_tracks_does_not_roll() {
    let roll = outputs::body_displacements()[1].clone();
    let heave = outputs::body_displacements()[0].clone();
    let psd = TrackPsd::iso8608(IsoClass::C, ClassBound::Mean);
    let identical = RoadSpectrum::new(psd.clone(), Coherence::Identical, (0.011, 2.83)).unwrap();
    let independent = RoadSpectrum::new(psd, Coherence::Independent, (0.011, 2.83)).unwrap();
    for car in [
        FullCar::paper_ev(),
        FullCar::paper_ev().with_battery_at(0.3, 0.0),
        symmetric_car(-0.45),
    ] {
        for formulation in [Formulation::Consistent, Formulation::PaperAsPrinted] {
            for &v in &[5.0, 22.0] {
                let q = [roll.clone(), heave.clone()];
                let (p_id, ms_id, scale) = mean_squares(&car, formulation, &identical, v, &q);
                let (_, ms_in, _) = mean_squares(&car, formulation, &independent, v, &q);
                assert!(ms_in[0] > 0.0 && ms_id[1] > 0.0);
                for (a, b) in p_id[0].iter().zip(&scale[0]) {
                    assert!(
                        a.abs() <= 1e-14 * b + 1e-300,
                        "roll PSD {a} vs term size {b}"
                    );
                }
                assert!(
                    ms_id[0].max(0.0).sqrt() <= 1e-7 * ms_in[0].sqrt(),
                    "{formulation:?} v = {v}: roll RMS {} on identical tracks",
                    ms_id[0].max(0.0).sqrt()
                );
            }
        }
    }
}

/// A symmetric car on independent tracks of equal PSD: the left and right suspension
/// deflections (and tyre forces) have equal RMS, front and rear. Also for the isotropic road
/// (any real coherence keeps the mirror symmetry). Tolerance 1e-9 relative.
#[test]
fn symmetric_car_left_right_equal_rms() {
    let psd = TrackPsd::iso8608(IsoClass::B, ClassBound::Upper);
    for coherence in [
        Coherence::Independent,
        Coherence::Isotropic {
            track_spacing_m: 1.56,
            waviness: 2.0,
        },
    ] {
        let road = RoadSpectrum::new(psd.clone(), coherence, (0.011, 2.83)).unwrap();
        for car in [FullCar::paper_ev(), symmetric_car(0.35)] {
            let q: Vec<OutputRow> = Corner::ALL
                .iter()
                .map(|&c| outputs::suspension_deflection(&car, c))
                .chain(Corner::ALL.iter().map(|&c| outputs::tyre_force(&car, c)))
                .collect();
            for &v in &[4.0, 30.0] {
                let (_, ms, _) = mean_squares(&car, Formulation::Consistent, &road, v, &q);
                let r: Vec<f64> = ms.iter().map(|m| m.sqrt()).collect();
                for (right, left) in [(0, 1), (2, 3), (4, 5), (6, 7)] {
                    assert!(
                        (r[right] - r[left]).abs() <= 1e-9 * r[right],
                        "v = {v}: {} {} vs {} {}",
                        q[right].name,
                        r[right],
                        q[left].name,
                        r[left]
                    );
                }
            }
        }
    }
}

/// Trapezoid weights: exact for a linear function on a random non-uniform grid; within a band
/// only the grid points inside count; G = 1 on [a, b] with a, b on the grid integrates to
/// b − a. Tolerance 1e-13 relative (sums of a few hundred terms).
#[test]
fn trapezoid_weights_are_exact_for_linear_functions() {
    let mut rng = SplitMix(9);
    let mut f: Vec<f64> = (0..300).map(|_| rng.uniform(0.0, 50.0)).collect();
    f.sort_by(f64::total_cmp);
    f.dedup();
    let w = trapezoid_weights(&f, None);
    let (a, b) = (f[0], f[f.len() - 1]);
    let (alpha, beta) = (0.7, -0.031);
    let integral: f64 = f.iter().zip(&w).map(|(x, w)| w * (alpha + beta * x)).sum();
    let exact = alpha * (b - a) + beta * (b * b - a * a) / 2.0;
    assert!((integral - exact).abs() <= 1e-13 * (alpha * (b - a)).abs());

    // A band between two grid points: the integral runs over the grid points inside it.
    let grid = FrequencyGrid::new(0.0, 10.0, 101, Spacing::Linear).unwrap();
    let fl = grid.freqs_hz();
    let wb = trapezoid_weights(fl, Some((2.0, 5.0)));
    for (x, wk) in fl.iter().zip(&wb) {
        if *x < 2.0 - 1e-12 || *x > 5.0 + 1e-12 {
            assert_eq!(*wk, 0.0, "weight outside the band at {x}");
        }
    }
    let ones: f64 = wb.iter().sum();
    assert!((ones - 3.0).abs() <= 1e-13, "∫1 = {ones}");
    let lin: f64 = fl.iter().zip(&wb).map(|(x, w)| w * x).sum();
    assert!((lin - (25.0 - 4.0) / 2.0).abs() <= 1e-12, "∫f = {lin}");
    // G = 1 inside [2, 5] only (zero elsewhere): its RMS over the whole grid is between
    // √(5 − 2) (the exact area) and √(3 + 0.1) (one grid step of linear ramp each side).
    let g: Vec<f64> = fl
        .iter()
        .map(|&x| if (2.0..=5.0).contains(&x) { 1.0 } else { 0.0 })
        .collect();
    let all = trapezoid_weights(fl, None);
    let r = rms(&g, &all);
    assert!(
        r >= 3f64.sqrt() - 1e-12 && r <= 3.1f64.sqrt() + 1e-12,
        "rms {r}"
    );
    assert!((rms(&g, &wb) - 3f64.sqrt()).abs() <= 1e-12);
}

/// Paper-as-printed with different left and right track PSDs. The paper defines the spectra
/// of Eq. 15 by Eqs. 16–19: `S_LL` from u1, `S_RR` from u2, `S_LR` from (u1, u2), and u1 is the
/// front-right input (Eq. 4, corner at −c; the text: "the right front wheel is exposed to the
/// input representing the road roughness in Figure 2(a)", the right-wheel profile). So the
/// printed matrix's (1,1) entry is the right track's PSD, and docs/conventions.md#inconsistencies
/// (item 3) lists only two ways in which Eq. 15 differs from the consistent form (the sign of the
/// delay phase, S_LR for S_RL) — not a swap of the tracks. The library reads the letters instead
/// (`printed_track = [Left, Right, Left, Right]` in `InputMatrix::new`), so in paper-as-printed
/// the right wheels receive the left track's PSD. Physical symptom checked first: on a road
/// whose right track is 10× rougher (independent tracks), the right-hand suspension must
/// deflect more than the left-hand one, in either formulation.
#[test]
fn paper_as_printed_auto_spectra_follow_eq16_definitions() {
    let car = symmetric_car(0.0);
    let road = RoadSpectrum {
        right: TrackPsd::iso8608(IsoClass::C, ClassBound::Mean),
        left: TrackPsd::iso8608(IsoClass::C, ClassBound::Mean).scaled_for_test(0.1),
        coherence: Coherence::Independent,
        band_cpm: (0.011, 2.83),
    };
    let q = [
        outputs::suspension_deflection(&car, Corner::FrontRight),
        outputs::suspension_deflection(&car, Corner::FrontLeft),
    ];
    for formulation in [Formulation::Consistent, Formulation::PaperAsPrinted] {
        let (_, ms, _) = mean_squares(&car, formulation, &road, 15.0, &q);
        assert!(
            ms[0] > ms[1],
            "{formulation:?}: right deflection MS {} not above left {} on a rougher right track",
            ms[0],
            ms[1]
        );
    }
    // And the engine equals Eq. 15 with the spectra as Eqs. 16–18 define them.
    let grid = FrequencyGrid::new(0.05, 60.0, 120, Spacing::Log).unwrap();
    let (s, layout) = setup(asymmetric_car(), Formulation::PaperAsPrinted, &grid);
    let road = complex_road(false);
    let v = 13.7;
    let weights = trapezoid_weights(&s.freqs, None);
    let spectra = InputSpectra::new(&layout, &road, &s.freqs, v, &weights).unwrap();
    let freqs = s.freqs.clone();
    let by_definition = |k: usize| {
        let t = complex_road_by_hand(freqs[k], v, false);
        // S_LL := PSD of u1 (right track), S_RR := PSD of u2 (left track), S_LR as before.
        TwoTrackSpectra {
            rr: t.ll,
            ll: t.rr,
            lr: t.lr,
        }
    };
    check_engine(
        Formulation::PaperAsPrinted,
        &s,
        &layout,
        &spectra,
        &by_definition,
        v,
    );
}

trait ScaledForTest {
    fn scaled_for_test(self, factor: f64) -> Self;
}

impl ScaledForTest for TrackPsd {
    /// The same power law with `Gd(n0)` multiplied by `factor`.
    fn scaled_for_test(self, factor: f64) -> Self {
        match self {
            TrackPsd::PowerLaw {
                gd_n0_m3,
                n0_cpm,
                waviness,
            } => TrackPsd::PowerLaw {
                gd_n0_m3: gd_n0_m3 * factor,
                n0_cpm,
                waviness,
            },
            other => other,
        }
    }
}
