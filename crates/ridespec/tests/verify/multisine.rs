//! The multi-sine two-track road shared by the time-domain checks: a road whose realised line
//! spectra are known exactly, the spectral engine fed with those lines, and the simulator driven
//! over the same road.

use crate::SplitMix;
use ridespec::frf::{FrequencyGrid, Frf};
use ridespec::model::{Formulation, LinearModel, OutputRow};
use ridespec::road::{Coherence, TrackPsd, TwoTrackSpectra};
use ridespec::sim::Simulator;
use ridespec::spectral::{InputMatrix, InputSpectra, SpectralKernel};
use ridespec::C64;
use std::f64::consts::PI;

/// A two-track multi-sine road: harmonics at f_k = k·Δf (temporal, at speed v), amplitudes from
/// an ISO 8608 class A track PSD, the left track built from the right one and an independent
/// phase so the isotropic coherence ρ(n_k) holds on average. Returns each harmonic's complex
/// amplitudes (X_R, X_L) with r(x) = Σ Re(X_R e^{j2πn_k x}).
pub fn road(speed: f64, df: f64, k_max: usize, seed: u64) -> (Vec<f64>, Vec<(C64, C64)>) {
    let psd = TrackPsd::iso8608(ridespec::road::IsoClass::A, Default::default());
    let coh = Coherence::Isotropic {
        track_spacing_m: 1.6,
        waviness: 2.0,
    };
    let mut rng = SplitMix(seed);
    let mut freqs = Vec::new();
    let mut amps = Vec::new();
    for k in 1..=k_max {
        let f = k as f64 * df;
        let n = f / speed;
        // One-sided temporal PSD G(f) = Gd(n)/v; a line of power G·Δf has amplitude √(2GΔf).
        let a = (2.0 * psd.gd(n) / speed * df).sqrt();
        let rho = coh.rho(n).re;
        let phi = 2.0 * PI * rng.uniform(0.0, 1.0);
        let psi = 2.0 * PI * rng.uniform(0.0, 1.0);
        let xr = C64::from_polar(a, phi);
        let xl = C64::from_polar(a, phi) * rho + C64::from_polar(a, psi) * (1.0 - rho * rho).sqrt();
        freqs.push(f);
        amps.push((xr, xl));
    }
    (freqs, amps)
}

/// The power of each line of each of `rows` from the spectral engine fed with the road's exact
/// line spectra: per line, G_RR = |X_R|²/2, G_LL = |X_L|²/2, G_LR = X_L·X_R*/2 (E[L·R*],
/// docs/conventions.md#cross-spectra). Returned `[row][line]`; a row's mean square is the sum of
/// its lines.
pub fn line_powers(
    model: &LinearModel,
    formulation: Formulation,
    speed: f64,
    freqs: &[f64],
    amps: &[(C64, C64)],
    rows: &[OutputRow],
) -> Vec<Vec<f64>> {
    let grid = FrequencyGrid::from_values(freqs.to_vec()).unwrap();
    let frf = Frf::compute(model, &grid).unwrap();
    let h: Vec<_> = rows.iter().map(|r| frf.output(r).unwrap()).collect();
    let layout = InputMatrix::new(&model.inputs, formulation).unwrap();
    let kernel = SpectralKernel::new(&layout, &h).unwrap();
    let lines: Vec<TwoTrackSpectra> = amps
        .iter()
        .map(|&(xr, xl)| TwoTrackSpectra {
            rr: 0.5 * xr.norm_sqr(),
            ll: 0.5 * xl.norm_sqr(),
            lr: 0.5 * xl * xr.conj(),
        })
        .collect();
    // Line powers with unit weights.
    let ones = vec![1.0; freqs.len()];
    let q = InputSpectra::from_spectra(&layout, freqs, &lines, speed, &ones).unwrap();
    (0..rows.len())
        .map(|o| {
            let mut p = vec![0.0; freqs.len()];
            kernel.psd(&q, o, &mut p);
            p
        })
        .collect()
}

/// RMS of `rows` from the exact line spectra: the square root of the summed line powers.
pub fn spectral_rms(
    model: &LinearModel,
    formulation: Formulation,
    speed: f64,
    freqs: &[f64],
    amps: &[(C64, C64)],
    rows: &[OutputRow],
) -> Vec<f64> {
    line_powers(model, formulation, speed, freqs, amps, rows)
        .iter()
        .map(|p| p.iter().sum::<f64>().sqrt())
        .collect()
}

/// RMS of `rows` about static equilibrium from the simulator over one full period of the
/// multi-sine, after a warm-up of two periods (body-mode transients decay as e^{−1.5 t}).
/// Front wheels at x = v·t, rear wheels at v·t − L.
pub fn simulated_rms(
    model: &LinearModel,
    wheelbase: f64,
    speed: f64,
    freqs: &[f64],
    amps: &[(C64, C64)],
    h: f64,
    rows: &[OutputRow],
) -> Vec<f64> {
    let mut sim = Simulator::new(model, h, rows).unwrap();
    let period = 1.0 / freqs[0];
    let per_period = (period / h).round() as usize;
    assert!(
        (per_period as f64 * h - period).abs() < 1e-9,
        "h must divide the period"
    );
    let delay = wheelbase / speed;
    // Rotating phasors e^{j2πf t} for the front and the delayed rear, advanced by recurrence.
    let step: Vec<C64> = freqs
        .iter()
        .map(|&f| C64::from_polar(1.0, 2.0 * PI * f * h))
        .collect();
    let mut front: Vec<C64> = vec![C64::new(1.0, 0.0); freqs.len()];
    let mut rear: Vec<C64> = freqs
        .iter()
        .map(|&f| C64::from_polar(1.0, -2.0 * PI * f * delay))
        .collect();
    let road = |front: &[C64], rear: &[C64]| -> [f64; 4] {
        let mut u = [0.0; 4];
        for (k, &(xr, xl)) in amps.iter().enumerate() {
            u[0] += (xr * front[k]).re;
            u[1] += (xl * front[k]).re;
            u[2] += (xr * rear[k]).re;
            u[3] += (xl * rear[k]).re;
        }
        u
    };
    sim.set_initial_quasi_static(&road(&front, &rear)).unwrap();
    let warm = 2 * per_period;
    let mut sum_sq = vec![0.0; rows.len()];
    let mut y = vec![0.0; rows.len()];
    for n in 1..=warm + per_period {
        for k in 0..freqs.len() {
            front[k] *= step[k];
            rear[k] *= step[k];
        }
        sim.step(&road(&front, &rear), &mut y).unwrap();
        if n > warm {
            for (s, v) in sum_sq.iter_mut().zip(&y) {
                *s += v * v;
            }
        }
    }
    sum_sq
        .iter()
        .map(|s| (s / per_period as f64).sqrt())
        .collect()
}
