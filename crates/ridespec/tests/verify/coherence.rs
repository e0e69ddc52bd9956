//! Left/right coherence (docs/conventions.md#coherence): the isotropic-road coherence against
//! tabulated Bessel functions (Abramowitz & Stegun Table 9.8), closed forms for half-integer order,
//! a quadrature of the integral representation of K_ν, and a quadrature of the isotropic-road
//! definition itself (Kamash & Robson); the other coherence models and their validation.

use crate::{assert_key, simpson};
use ridespec::road::coherence::{isotropic, Coherence};
use ridespec::C64;
use std::f64::consts::PI;

/// Abramowitz & Stegun Table 9.8 (10 significant figures): (x, K0(x), K1(x)).
const AS_TABLE: [(f64, f64, f64); 3] = [
    (0.5, 0.924_419_071_2, 1.656_441_120),
    (1.0, 0.421_024_438_2, 0.601_907_230_2),
    (2.0, 0.113_893_872_7, 0.139_865_881_8),
];

/// w = 2: ρ = κ·K1(κ); w = 4 (ν = 2): ρ = (κ²/2)·K2(κ) with K2 = K0 + (2/κ)·K1 (recurrence
/// A&S 9.6.26), so both tabulated K0 and K1 are exercised. Tolerance 2e-9 relative: the table
/// carries 10 significant figures.
#[test]
fn isotropic_matches_abramowitz_stegun() {
    for (x, k0, k1) in AS_TABLE {
        let w2 = isotropic(x, 2.0);
        assert!(
            (w2 - x * k1).abs() <= 2e-9 * x * k1,
            "w=2, κ={x}: {w2} vs {}",
            x * k1
        );
        let k2 = k0 + 2.0 / x * k1;
        let want = 0.5 * x * x * k2;
        let w4 = isotropic(x, 4.0);
        assert!(
            (w4 - want).abs() <= 2e-9 * want,
            "w=4, κ={x}: {w4} vs {want}"
        );
    }
}

/// Half-integer orders have elementary closed forms (K_{1/2}, K_{3/2}, K_{5/2}, A&S 10.2.17):
/// w = 1: e^−κ; w = 3: (1+κ)e^−κ; w = 5: (1 + κ + κ²/3)e^−κ. w = 5 exercises the general
/// non-integer-order branch of the library. Tolerance 1e-10 relative.
#[test]
fn isotropic_half_integer_closed_forms() {
    for &k in &[1e-3f64, 0.05, 0.3, 1.0, 2.5, 6.0, 15.0, 40.0] {
        let e = (-k).exp();
        for (w, want) in [
            (1.0, e),
            (3.0, (1.0 + k) * e),
            (5.0, (1.0 + k + k * k / 3.0) * e),
        ] {
            let got = isotropic(k, w);
            assert!(
                (got - want).abs() <= 1e-10 * want,
                "w={w}, κ={k}: {got} vs {want}"
            );
        }
    }
}

/// `Γ(ν) = ∫_{−∞}^{∞} exp(ν u − e^u) du` (t = e^u in Euler's integral), by Simpson's rule.
fn gamma_quad(nu: f64) -> f64 {
    simpson(
        |u| (nu * u - u.exp()).exp(),
        -60.0 / nu.max(0.2),
        6.0,
        20_000,
    )
}

/// `K_ν(x) = ∫₀^∞ e^{−x cosh t} cosh(νt) dt` (A&S 9.6.24), by Simpson's rule up to where the
/// integrand is below e^−700.
fn bessel_k_quad(nu: f64, x: f64) -> f64 {
    let t_max = (700.0 / x + 1.0).acosh() + 1.0;
    simpson(
        |t| (-x * t.cosh() + nu * t).exp() * 0.5 * (1.0 + (-2.0 * nu * t).exp()),
        0.0,
        t_max,
        8_000,
    )
}

/// General waviness: `ρ = (2/Γ(ν))(κ/2)^ν K_ν(κ)` with Γ and K_ν both from quadrature here.
/// Tolerance 1e-8 relative (Simpson on smooth, doubly exponentially decaying integrands).
#[test]
fn isotropic_matches_bessel_quadrature() {
    for &w in &[0.7f64, 1.3, 2.0, 2.5, 3.7, 4.0, 6.2] {
        let nu = 0.5 * w;
        let g = gamma_quad(nu);
        for &k in &[0.01f64, 0.2, 1.0, 3.0, 8.0, 20.0] {
            let want = 2.0 / g * (0.5 * k).powf(nu) * bessel_k_quad(nu, k);
            let got = isotropic(k, w);
            assert!(
                (got - want).abs() <= 1e-8 * want,
                "w={w}, κ={k}: library {got} vs quadrature {want}"
            );
        }
    }
}

/// ρ(0) = 1 and ρ decreases monotonically in κ (strictly while it is representable).
#[test]
fn isotropic_is_one_at_zero_and_decreasing() {
    for &w in &[0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0, 10.0] {
        assert_eq!(isotropic(0.0, w), 1.0);
        let mut prev = 1.0;
        for i in 1..=3000 {
            let k = 0.01 * f64::from(i);
            let r = isotropic(k, w);
            assert!((0.0..=1.0).contains(&r), "w={w}, κ={k}: {r}");
            if prev > 1e-250 {
                assert!(r < prev, "w={w}: not decreasing at κ={k}: {r} ≥ {prev}");
            }
            prev = r;
        }
        // Near κ = 0 the coherence tends to 1 continuously.
        assert!(1.0 - isotropic(1e-8, w) < 1e-3);
    }
}

/// The isotropic road from its definition (Kamash & Robson).
///
/// An isotropic two-dimensional random surface has a two-sided 2-D PSD `S₂(k)` depending only
/// on `k = √(n_x² + n_y²)` (cycles/m). A track along x at lateral position y has the two-sided
/// 1-D spectrum obtained by integrating out n_y, and two tracks B apart have the cross-spectrum
/// with the lateral phase `e^{j2π n_y B}`:
/// ```text
/// S_track(n) = ∫ S₂(√(n² + n_y²)) dn_y,   S_cross(n) = ∫ S₂(√(n² + n_y²)) cos(2π n_y B) dn_y
/// ```
/// (the sine part vanishes because S₂ is even in n_y). A track power law `S_track ∝ n^−w`
/// requires `S₂(k) = A·k^−(w+1)`: substituting `n_y = n·t` gives
/// `S_track(n) = A·n^−w·∫(1 + t²)^−(w+1)/2 dt`. The coherence is the ratio
/// `ρ(n) = S_cross(n)/S_track(n)`, a function of `κ = 2πnB` only.
///
/// Here both integrals are done numerically over n_y (Simpson, step n/200, to 400·n), with the
/// analytic tail `A·N^−w/w` added to the auto-spectrum; the tail of the cross-spectrum is
/// oscillatory and below `A·N^−(w+1)/(2πB)`. The brief asks for 1e-4; the quadrature is good
/// to ~1e-7 (measured worst difference 1.2e-7, at w = 2, κ = 0.1, where the slowly decaying
/// oscillatory tail is truncated), so the assertion uses 1e-6.
fn isotropic_by_definition(w: f64, n: f64, b: f64) -> (f64, f64) {
    let a = 1.0;
    let s2 = |k: f64| a * k.powf(-(w + 1.0));
    let n_max = 400.0 * n;
    let steps = 80_000;
    let auto = 2.0
        * (simpson(|ny| s2((n * n + ny * ny).sqrt()), 0.0, n_max, steps) + a * n_max.powf(-w) / w);
    let cross = 2.0
        * simpson(
            |ny| s2((n * n + ny * ny).sqrt()) * (2.0 * PI * ny * b).cos(),
            0.0,
            n_max,
            steps,
        );
    (cross / auto, auto)
}

#[test]
fn isotropic_matches_two_dimensional_definition() {
    let b = 1.6;
    for &w in &[2.0, 2.5] {
        for &k in &[0.1, 0.5, 1.0, 2.0, 4.0] {
            let n = k / (2.0 * PI * b);
            let (rho, auto) = isotropic_by_definition(w, n, b);
            let lib = Coherence::Isotropic {
                track_spacing_m: b,
                waviness: w,
            }
            .rho(n);
            assert_eq!(lib.im, 0.0);
            eprintln!(
                "w={w}, κ={k}: library {:.10}, definition {rho:.10}, diff {:.1e}",
                lib.re,
                (lib.re - rho).abs()
            );
            assert!(
                (lib.re - rho).abs() <= 1e-6,
                "w={w}, κ={k}: library {} vs definition {rho}",
                lib.re
            );
            // The same 2-D spectrum does give a track power law of waviness w:
            // S_track(2n)/S_track(n) = 2^−w (1e-6: Simpson and tail are far more accurate).
            let (_, auto2) = isotropic_by_definition(w, 2.0 * n, b);
            assert!(
                (auto2 / auto - 2f64.powf(-w)).abs() <= 1e-6,
                "w={w}: track PSD ratio {}",
                auto2 / auto
            );
        }
    }
}

/// `Coherence::Isotropic` evaluates ρ at κ = 2π·n·B (B in metres, n in cycles/m).
#[test]
fn isotropic_uses_kappa_two_pi_n_b() {
    let coh = Coherence::Isotropic {
        track_spacing_m: 1.6,
        waviness: 2.0,
    };
    for &n in &[0.011, 0.1, 0.3, 1.0, 2.83] {
        let k = 2.0 * PI * n * 1.6;
        // κK1(κ) with K1 from the Bessel quadrature above.
        let want = k * bessel_k_quad(1.0, k);
        let got = coh.rho(n);
        assert!((got.re - want).abs() <= 1e-8 * want && got.im == 0.0);
    }
}

/// The simple models and the linearly interpolated complex table (end values held).
#[test]
fn other_coherence_models() {
    assert_eq!(Coherence::Independent.rho(0.3), C64::new(0.0, 0.0));
    assert_eq!(Coherence::Identical.rho(0.3), C64::new(1.0, 0.0));
    assert_eq!(Coherence::Constant(-0.4).rho(0.3), C64::new(-0.4, 0.0));
    let table = Coherence::Table {
        n_cpm: vec![0.1, 0.5, 1.0],
        rho: vec![C64::new(0.9, 0.0), C64::new(0.5, 0.3), C64::new(-0.1, -0.2)],
    };
    table.validate("road.coherence").unwrap();
    let close = |a: C64, b: C64| (a - b).norm() < 1e-14;
    assert!(close(table.rho(0.01), C64::new(0.9, 0.0)));
    assert!(close(table.rho(0.1), C64::new(0.9, 0.0)));
    // A quarter of the way from 0.1 to 0.5: 0.9 + (0.5 − 0.9)/4, 0 + 0.3/4.
    assert!(close(table.rho(0.2), C64::new(0.8, 0.075)));
    assert!(close(table.rho(0.5), C64::new(0.5, 0.3)));
    // Midway from 0.5 to 1.0.
    assert!(close(table.rho(0.75), C64::new(0.2, 0.05)));
    assert!(close(table.rho(5.0), C64::new(-0.1, -0.2)));
}

#[test]
fn invalid_coherence_names_key() {
    let k = "road.coherence";
    let bad = [
        (Coherence::Constant(1.5), "road.coherence"),
        (Coherence::Constant(f64::NAN), "road.coherence"),
        (
            Coherence::Isotropic {
                track_spacing_m: 0.0,
                waviness: 2.0,
            },
            "road.coherence.track_spacing_m",
        ),
        (
            Coherence::Isotropic {
                track_spacing_m: 1.6,
                waviness: -2.0,
            },
            "road.coherence.waviness",
        ),
        (
            Coherence::Isotropic {
                track_spacing_m: 1.6,
                waviness: f64::NAN,
            },
            "road.coherence.waviness",
        ),
        (
            Coherence::Table {
                n_cpm: vec![0.1, 0.2],
                rho: vec![C64::new(0.5, 0.0), C64::new(0.9, 0.9)],
            },
            "road.coherence.rho[1]",
        ),
        (
            Coherence::Table {
                n_cpm: vec![0.2, 0.1],
                rho: vec![C64::new(0.5, 0.0), C64::new(0.4, 0.0)],
            },
            "road.coherence.n_cpm[1]",
        ),
    ];
    for (coh, key) in bad {
        assert_key(coh.validate(k).unwrap_err(), |got| got == key, key);
    }
    let empty = Coherence::Table {
        n_cpm: vec![],
        rho: vec![],
    };
    assert_key(
        empty.validate(k).unwrap_err(),
        |got| got == k,
        "empty table",
    );
}

/// Far tail: the closed forms hold to 1e-9 relative out to κ = 650 (ρ ≈ 1e-280, still a
/// normal double), ρ stays finite and non-increasing up to the documented cut-off κ = 700,
/// and it is 0 beyond.
#[test]
fn isotropic_far_tail() {
    for &k in &[50.0f64, 120.0, 300.0, 650.0] {
        let e = (-k).exp();
        for (w, want) in [
            (1.0, e),
            (3.0, (1.0 + k) * e),
            (5.0, (1.0 + k + k * k / 3.0) * e),
        ] {
            let got = isotropic(k, w);
            assert!(
                (got - want).abs() <= 1e-9 * want,
                "w={w}, κ={k}: {got} vs {want}"
            );
        }
    }
    for &w in &[0.8, 2.0, 2.5, 4.0, 7.3] {
        let mut prev = isotropic(30.0, w);
        for i in 31..=700 {
            let r = isotropic(f64::from(i), w);
            assert!(r.is_finite() && r >= 0.0 && r <= prev, "w={w}, κ={i}: {r}");
            prev = r;
        }
        assert_eq!(isotropic(701.0, w), 0.0);
    }
}
