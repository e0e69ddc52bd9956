//! International Roughness Index (docs/conventions.md#iri): ASTM E1926, Sayers' Golden Car.
//!
//! # The algorithm
//!
//! Sayers (1995), "On the calculation of International Roughness Index from longitudinal road
//! profile", TRR 1501, and ASTM E1926 (its appendix X2 program) define the IRI as the average
//! rectified slope of the suspension of a reference quarter car (the *Golden Car*) driven over
//! the profile at 80 km/h. In normalised form (per unit sprung mass), with state
//! `z = [z_s, ż_s, z_u, ż_u]` and road input `y`:
//!
//! ```text
//! z̈_s   = −k2 (z_s − z_u) − c (ż_s − ż_u)
//! μ z̈_u =  k2 (z_s − z_u) + c (ż_s − ż_u) − k1 (z_u − y)
//! k1 = kt/ms = 653 s⁻², k2 = ks/ms = 63.3 s⁻², c = cs/ms = 6 s⁻¹, μ = mu/ms = 0.15
//! ```
//!
//! i.e. `ż = A z + B y`. The standard's steps, all reproduced here:
//!
//! 1. **Smoothing and slope.** The profile is smoothed by a moving average of base length
//!    250 mm and converted to slope. The slope of a moving average over `k` intervals is the
//!    end-point difference, so both are one step:
//!    `s_j = (Y[j+k] − Y[j]) / (k·dx)`, `k = max(1, round(0.25/dx))`, `j = 0 … n−1−k`.
//!    For `dx ≥ 0.25 m` (more precisely `dx > 1/6 m`) `k = 1`: no smoothing, only the slope
//!    between neighbouring samples.
//! 2. **Initialisation.** The car starts in equilibrium on the average slope of the first 11 m
//!    (0.5 s at 80 km/h): `z_s' = z_u' = (Y(11 m) − Y(0)) / 11 m`, `ż_s' = ż_u' = 0` (slope form).
//!    `Y(11 m)` is the sample nearest to 11 m, `round(11/dx)`, and the difference is divided by
//!    that sample's true distance (exactly 11 m whenever 11/dx is an integer, as in the standard).
//! 3. **State transition.** With the slope as input, the states become slopes
//!    (`z' = ż/v`), and one sample interval `dt = dx/v` is the exact zero-order-hold update
//!    `z ← ST·z + PR·s_j`, `ST = e^{A·dt}`, `PR = A⁻¹(ST − I)B = ∫₀^dt e^{Aτ}dτ·B`, which equals
//!    `(I − ST)·[1, 0, 1, 0]ᵀ` (see [`golden_car_transition`]). A held slope is a piecewise-linear profile, so this
//!    update is exact for the linearly interpolated smoothed profile.
//! 4. **Rectified slope.** After each update `RS_j = |z_s' − z_u'| = |ż_s − ż_u| / v`; the IRI
//!    is the mean of `RS_j` over the `n − k` updates, reported in m/km (= mm/m = 1000 × m/m).
//!
//! # Segments
//!
//! As in Sayers' program (which filters the whole profile, then averages) and ProVAL's interval
//! reports, the filter is initialised **once**, at the start of the track, and runs
//! continuously across segment boundaries; the IRI of a segment is the mean rectified
//! slope of the updates that fall inside it. (Restarting per segment would re-run the 11 m
//! lead-in on data that is not the segment's start and bias short segments.) Hence the
//! whole-track IRI is the update-count-weighted mean of the segment IRIs. Update `j` covers
//! the interval `[j·dx, (j+1)·dx)` from the first sample (the index of the slope's first
//! sample, as in Sayers' program, where the filtered value replaces profile point `j`); it
//! belongs to the segment containing its midpoint. Segments are `[i·L, (i+1)·L)`, the last one
//! is shorter when the profile is not a whole number of segments long, and each reports the
//! distances its updates actually cover. The default segment is [`DEFAULT_SEGMENT_M`] = 100 m.
//!
//! The per-sample loop is a plain 4×4 update with no allocation: 800 000 samples take a few
//! milliseconds in a release build.

use super::Profile;
use crate::error::{self, Error, Result};

/// Golden Car tyre stiffness over sprung mass, `k1 = kt/ms`, s⁻².
pub const K1: f64 = 653.0;
/// Golden Car suspension stiffness over sprung mass, `k2 = ks/ms`, s⁻².
pub const K2: f64 = 63.3;
/// Golden Car suspension damping over sprung mass, `c = cs/ms`, s⁻¹.
pub const C: f64 = 6.0;
/// Golden Car unsprung over sprung mass, `μ = mu/ms`.
pub const MU: f64 = 0.15;
/// Simulated speed, 80 km/h in m/s.
pub const SPEED_M_S: f64 = 80.0 / 3.6;
/// Base length of the moving average applied to the profile, m.
pub const BASE_LENGTH_M: f64 = 0.25;
/// Length of profile whose average slope initialises the car (0.5 s at 80 km/h), m.
pub const LEAD_IN_M: f64 = 11.0;
/// Default IRI reporting segment, m.
pub const DEFAULT_SEGMENT_M: f64 = 100.0;

/// IRI of one reporting segment of a track.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IriSegment {
    /// Distance where the segment starts, m (from the first sample, or the profile's
    /// `start_m` in [`profile_iri`]).
    pub start_m: f64,
    /// Distance where the segment ends, m.
    pub end_m: f64,
    /// Mean rectified slope of the Golden Car over the segment, m/km.
    pub iri_m_per_km: f64,
}

/// IRI of one wheel track: over the whole track and per segment.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrackIri {
    /// IRI over the whole track, m/km.
    pub iri_m_per_km: f64,
    /// IRI per reporting segment, in order.
    pub segments: Vec<IriSegment>,
}

/// IRI of a road profile, per track.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProfileIri {
    /// Reporting segment length used, m.
    pub segment_m: f64,
    /// Right track.
    pub right: TrackIri,
    /// Left track; `None` for a single-track profile (the one track is reported as `right`).
    pub left: Option<TrackIri>,
}

impl ProfileIri {
    /// Mean Roughness Index (ASTM E1926): the average of the right and left IRI, m/km; the
    /// single track's IRI for a single-track profile.
    pub fn mri_m_per_km(&self) -> f64 {
        match &self.left {
            Some(left) => 0.5 * (self.right.iri_m_per_km + left.iri_m_per_km),
            None => self.right.iri_m_per_km,
        }
    }
}

/// IRI of one track over its whole length, m/km.
///
/// `profile_track_m` holds elevations in m at the constant spacing `dx_m` (m). Errors when
/// `dx_m` is not a finite positive number, when an elevation is not finite, or when the track
/// is shorter than the 11 m lead-in plus one base length.
pub fn iri(profile_track_m: &[f64], dx_m: f64) -> Result<f64> {
    let mut run = Run::new("track", profile_track_m, dx_m)?;
    let steps = run.steps;
    Ok(run.sum_range(0, steps) / steps as f64 * 1000.0)
}

/// IRI of one track per segment of `segment_m` metres (100 m is customary:
/// [`DEFAULT_SEGMENT_M`]). The filter runs continuously across segments (see the module
/// documentation); the last segment is shorter when the track is not a whole number of
/// segments long. Errors as [`iri`], and when `segment_m` is not positive, is shorter than one
/// sample interval, or is longer than the track.
pub fn iri_segments(track: &[f64], dx_m: f64, segment_m: f64) -> Result<Vec<IriSegment>> {
    Ok(track_iri("track", track, dx_m, segment_m, 0.0)?.segments)
}

/// IRI of both tracks of a profile, over the whole length and per `segment_m` segment.
/// A single-track profile gives one result (`right`; `left` is `None`). Segment distances
/// are in the profile's distance, starting at `p.start_m`.
pub fn profile_iri(p: &Profile, segment_m: f64) -> Result<ProfileIri> {
    p.validate()?;
    let right = track_iri("profile.right", &p.right_m, p.dx_m, segment_m, p.start_m)?;
    let left = if p.single_track {
        None
    } else {
        Some(track_iri(
            "profile.left",
            &p.left_m,
            p.dx_m,
            segment_m,
            p.start_m,
        )?)
    };
    Ok(ProfileIri {
        segment_m,
        right,
        left,
    })
}

/// The Golden Car's state-transition matrix `ST = e^{A·dt}` and particular-response vector
/// `PR = A⁻¹(ST − I)B` for one sample interval `dt = dx_m / v`, v = 80 km/h, as in Sayers'
/// program: `z_{j+1} = ST·z_j + PR·s_j` with the held profile slope `s_j`.
///
/// ST is the crate's one matrix exponential (Padé, scaling and squaring). PR needs no
/// inverse: the road enters through the tyre only, so `B = −A·e` with `e = [1, 0, 1, 0]ᵀ` (the
/// whole car displaced with the road is at rest), and since A commutes with ST,
/// `PR = −A⁻¹(ST − I)A·e = (I − ST)·e`, i.e. `PR_i = e_i − ST_i0 − ST_i2`. This evaluation is
/// also the exact one in floating point: a constant grade stays an equilibrium of the update
/// to the last bit. Never panics; a non-finite or negative `dx_m`, or one too large for the
/// exponential, gives NaN entries (the public IRI functions reject such spacings first).
pub fn golden_car_transition(dx_m: f64) -> ([[f64; 4]; 4], [f64; 4]) {
    let dt = dx_m / SPEED_M_S;
    if !(dt.is_finite() && dt >= 0.0) {
        return ([[f64::NAN; 4]; 4], [f64::NAN; 4]);
    }
    let (a, _) = golden_car_state_space();
    let mut m = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            m[i][j] = a[i][j] * dt;
        }
    }
    let Ok(flat) = crate::linalg::expm(m.as_flattened(), 4) else {
        return ([[f64::NAN; 4]; 4], [f64::NAN; 4]);
    };
    let st: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| flat[i * 4 + j]));
    let e = [1.0, 0.0, 1.0, 0.0];
    let pr = std::array::from_fn(|i| e[i] - st[i][0] - st[i][2]);
    (st, pr)
}

/// `A` and `B` of the normalised Golden Car, state `[z_s, ż_s, z_u, ż_u]`, input `y`.
fn golden_car_state_space() -> ([[f64; 4]; 4], [f64; 4]) {
    let a = [
        [0.0, 1.0, 0.0, 0.0],
        [-K2, -C, K2, C],
        [0.0, 0.0, 0.0, 1.0],
        [K2 / MU, C / MU, -(K1 + K2) / MU, -C / MU],
    ];
    let b = [0.0, 0.0, 0.0, K1 / MU];
    (a, b)
}

/// Moving-average length in samples for spacing `dx`: `max(1, round(0.25/dx))`.
fn base_samples(dx: f64) -> usize {
    // `as` saturates, so a denormal spacing cannot wrap around.
    ((BASE_LENGTH_M / dx).round() as usize).max(1)
}

/// One pass of the Golden Car over a validated track.
struct Run<'a> {
    track: &'a [f64],
    /// Moving-average length, samples.
    k: usize,
    /// `1/(k·dx)`.
    inv_base: f64,
    /// Number of slope updates, `n − k`.
    steps: usize,
    /// Sample spacing, m.
    dx: f64,
    st: [[f64; 4]; 4],
    pr: [f64; 4],
    z: [f64; 4],
}

impl<'a> Run<'a> {
    /// Checks the inputs and initialises the car on the slope of the first 11 m.
    fn new(key: &str, track: &'a [f64], dx: f64) -> Result<Self> {
        error::positive("dx_m", dx)?;
        if let Some(i) = track.iter().position(|v| !v.is_finite()) {
            return Err(Error::invalid(
                format!("{key}[{i}]"),
                format!("elevation is not a finite number: {}", track[i]),
            ));
        }
        let k = base_samples(dx);
        let base_m = k as f64 * dx;
        let needed_m = LEAD_IN_M + base_m;
        let n = track.len();
        let length_m = n.saturating_sub(1) as f64 * dx;
        // A relative slack of 1e-9 forgives spacings such as 0.1 m that are not exact in binary.
        if n < 2 || length_m < needed_m * (1.0 - 1e-9) || k >= n {
            return Err(Error::invalid(
                key,
                format!(
                    "the track covers {length_m} m ({n} samples at dx = {dx} m); the IRI needs at \
                     least the {LEAD_IN_M} m lead-in plus one {base_m} m base length = {needed_m} m"
                ),
            ));
        }
        // Sample nearest to 11 m; the length check above keeps it inside the track.
        let i11 = (((LEAD_IN_M / dx).round() as usize).max(1)).min(n - 1);
        let s0 = (track[i11] - track[0]) / (i11 as f64 * dx);
        let (st, pr) = golden_car_transition(dx);
        Ok(Run {
            track,
            k,
            inv_base: 1.0 / base_m,
            steps: n - k,
            dx,
            st,
            pr,
            z: [s0, 0.0, s0, 0.0],
        })
    }

    /// Advances the car over updates `from .. to` (`to ≤ steps`) and returns the sum of the
    /// rectified slopes `|z_s' − z_u'|`, m/m.
    fn sum_range(&mut self, from: usize, to: usize) -> f64 {
        let to = to.min(self.steps);
        if from >= to {
            return 0.0;
        }
        let st = self.st;
        let pr = self.pr;
        let [mut z0, mut z1, mut z2, mut z3] = self.z;
        let mut sum = 0.0;
        let ahead = &self.track[from + self.k..to + self.k];
        let behind = &self.track[from..to];
        for (&y_ahead, &y_behind) in ahead.iter().zip(behind) {
            let s = (y_ahead - y_behind) * self.inv_base;
            // Pairwise sums keep the dependency chain short.
            let n0 = (st[0][0] * z0 + st[0][1] * z1) + (st[0][2] * z2 + st[0][3] * z3) + pr[0] * s;
            let n1 = (st[1][0] * z0 + st[1][1] * z1) + (st[1][2] * z2 + st[1][3] * z3) + pr[1] * s;
            let n2 = (st[2][0] * z0 + st[2][1] * z1) + (st[2][2] * z2 + st[2][3] * z3) + pr[2] * s;
            let n3 = (st[3][0] * z0 + st[3][1] * z1) + (st[3][2] * z2 + st[3][3] * z3) + pr[3] * s;
            z0 = n0;
            z1 = n1;
            z2 = n2;
            z3 = n3;
            sum += (z0 - z2).abs();
        }
        self.z = [z0, z1, z2, z3];
        sum
    }
}

/// Whole-track and per-segment IRI in one pass; distances offset by `start_m`.
fn track_iri(key: &str, track: &[f64], dx: f64, segment_m: f64, start_m: f64) -> Result<TrackIri> {
    let mut run = Run::new(key, track, dx)?;
    error::positive("segment_m", segment_m)?;
    let length_m = (track.len() - 1) as f64 * dx;
    if segment_m > length_m * (1.0 + 1e-9) {
        return Err(Error::invalid(
            "segment_m",
            format!("the segment ({segment_m} m) is longer than the profile ({length_m} m)"),
        ));
    }
    if segment_m < dx * (1.0 - 1e-9) {
        return Err(Error::invalid(
            "segment_m",
            format!("the segment ({segment_m} m) is shorter than one sample interval ({dx} m)"),
        ));
    }
    let steps = run.steps;
    // Update j (midpoint (j + ½)·dx) belongs to segment i when i·L ≤ (j + ½)·dx < (i + 1)·L:
    // the first update of segment i is ceil(i·L/dx − ½). The relative slack absorbs spacings
    // that are not exact in binary (0.1 m steps in 100 m segments).
    let first_step = |i: usize| -> usize {
        let x = i as f64 * segment_m / dx - 0.5;
        let r = x.round();
        let j = if (x - r).abs() <= 1e-9 * x.abs().max(1.0) {
            r
        } else {
            x.ceil()
        };
        (j.max(0.0) as usize).min(steps)
    };
    let mut segments = Vec::new();
    let mut total = 0.0;
    let mut i = 0;
    loop {
        let from = first_step(i);
        if from >= steps {
            break;
        }
        let to = first_step(i + 1).max(from + 1).min(steps);
        let sum = run.sum_range(from, to);
        total += sum;
        segments.push(IriSegment {
            start_m: start_m + from as f64 * run.dx,
            end_m: start_m + to as f64 * run.dx,
            iri_m_per_km: sum / (to - from) as f64 * 1000.0,
        });
        i += 1;
    }
    Ok(TrackIri {
        iri_m_per_km: total / steps as f64 * 1000.0,
        segments,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::C64;
    use std::f64::consts::PI;

    /// Sayers' published ST and PR for dx = 0.25 m (Sayers 1995, TRR 1501, and ASTM E1926
    /// appendix X2; the same values are reprinted in the coefficient tables of many IRI
    /// programs, e.g. the Šroubek–Sorel–Žák IRI code and the UMTRI-derived ports).
    const SAYERS_ST_025: [[f64; 4]; 4] = [
        [0.9966071, 0.01091514, -0.002083274, 0.0003190145],
        [-0.5563044, 0.9438768, -0.8324718, 0.05064701],
        [0.02153176, 0.002126763, 0.7508714, 0.008221888],
        [3.335013, 0.3376467, -39.12762, 0.4347564],
    ];
    const SAYERS_PR_025: [f64; 4] = [0.005476107, 1.388776, 0.2275968, 35.79262];

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// Seeded xorshift, uniform in (−1, 1).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// A rough random track: integrated white noise (a random walk), a few mm/m of slope.
    fn rough_track(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = Rng(seed);
        let mut y = 0.0;
        (0..n)
            .map(|_| {
                y += 1e-3 * rng.next();
                y
            })
            .collect()
    }

    fn sinusoid(n: usize, dx: f64, amp: f64, wavelength: f64, phase: f64) -> Vec<f64> {
        (0..n)
            .map(|i| amp * (2.0 * PI * i as f64 * dx / wavelength + phase).sin())
            .collect()
    }

    // Measured against Sayers' 7-digit coefficients: all 16 ST entries and PR[1..3] agree to
    // ≤ 4.3e-7 relative (worst: PR[1] 4.3e-7, ST[3][2] 3.8e-7), i.e. to 6 significant figures.
    // The exception is PR[0]: 0.0054762056 here vs 0.005476107 published, 1.80e-5 relative
    // (the worst of all 20; 5 significant figures in the relative sense, 4 when rounded). The
    // published PR[0] is not consistent with the published ST to its printed precision:
    // PR = (I − ST)·[1, 0, 1, 0]ᵀ exactly (see `golden_car_transition`), and Sayers' own ST gives
    // PR[0] = 1 − 0.9966071 + 0.002083274 = 0.00547617 ± 0.00000005 (the rounding of ST[0][0]),
    // which contains ours and not his. PR[0] is a small difference of numbers near 1, so it is
    // the coefficient most exposed to the precision of the original computation. Ours is also
    // checked against an RK4 of one interval (below, to 1e-10). The 5-significant-figure
    // criterion, relative difference < 5e-5, holds for all 20 coefficients.
    #[test]
    fn transition_matches_sayers_published_coefficients_for_quarter_metre() {
        let (st, pr) = golden_car_transition(0.25);
        let mut worst: f64 = 0.0;
        for i in 0..4 {
            for j in 0..4 {
                let r = rel(st[i][j], SAYERS_ST_025[i][j]);
                worst = worst.max(r);
                assert!(
                    r < 1e-6,
                    "ST[{i}][{j}] = {} vs Sayers {}",
                    st[i][j],
                    SAYERS_ST_025[i][j]
                );
            }
            let r = rel(pr[i], SAYERS_PR_025[i]);
            worst = worst.max(r);
            let tol = if i == 0 { 5e-5 } else { 1e-6 };
            assert!(
                r < tol,
                "PR[{i}] = {} vs Sayers {}",
                pr[i],
                SAYERS_PR_025[i]
            );
        }
        assert!(worst < 2e-5, "worst relative difference {worst:e}");
    }

    /// ST and PR against a direct integration of the Golden Car over one interval, written
    /// from the equations of motion: column j of ST is the free response from the unit state
    /// e_j; PR is the response from rest to a unit input held over the interval.
    #[test]
    fn transition_matches_rk4_of_one_interval() {
        let f = |z: [f64; 4], y: f64| -> [f64; 4] {
            let susp = K2 * (z[0] - z[2]) + C * (z[1] - z[3]);
            [z[1], -susp, z[3], (susp - K1 * (z[2] - y)) / MU]
        };
        let integrate = |mut z: [f64; 4], y: f64, dt: f64| -> [f64; 4] {
            let n = 4000;
            let h = dt / n as f64;
            for _ in 0..n {
                let k1 = f(z, y);
                let k2 = f(std::array::from_fn(|q| z[q] + 0.5 * h * k1[q]), y);
                let k3 = f(std::array::from_fn(|q| z[q] + 0.5 * h * k2[q]), y);
                let k4 = f(std::array::from_fn(|q| z[q] + h * k3[q]), y);
                for q in 0..4 {
                    z[q] += h / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q]);
                }
            }
            z
        };
        for dx in [0.05, 0.25] {
            let dt = dx / SPEED_M_S;
            let (st, pr) = golden_car_transition(dx);
            for j in 0..4 {
                let col = integrate(std::array::from_fn(|q| f64::from(q == j)), 0.0, dt);
                for i in 0..4 {
                    let scale = st[i].iter().fold(1.0, |m: f64, v| m.max(v.abs()));
                    assert!(
                        (col[i] - st[i][j]).abs() < 1e-10 * scale,
                        "dx {dx} ST[{i}][{j}]"
                    );
                }
            }
            let resp = integrate([0.0; 4], 1.0, dt);
            for i in 0..4 {
                assert!(
                    rel(pr[i], resp[i]) < 1e-10,
                    "dx {dx} PR[{i}]: {} vs {}",
                    pr[i],
                    resp[i]
                );
            }
        }
    }

    /// PR equals Sayers' formula A⁻¹(ST − I)B, checked by multiplying back: A·PR = (ST − I)·B.
    #[test]
    fn particular_response_satisfies_sayers_formula() {
        for dx in [0.025, 0.1, 0.25, 0.5] {
            let (st, pr) = golden_car_transition(dx);
            let (a, b) = golden_car_state_space();
            for i in 0..4 {
                let lhs: f64 = (0..4).map(|k| a[i][k] * pr[k]).sum();
                let rhs: f64 = (0..4)
                    .map(|k| (st[i][k] - if i == k { 1.0 } else { 0.0 }) * b[k])
                    .sum();
                assert!(
                    (lhs - rhs).abs() <= 1e-10 * b[3],
                    "dx {dx}, row {i}: {lhs} vs {rhs}"
                );
            }
        }
    }

    /// Flat: exactly 0. Pure slopes: below 1e-12 as a slope (m/m), i.e. 1e-9 m/km; measured
    /// at most 1.8e-15 m/m (1.8e-12 m/km), the rounding of the update near its equilibrium.
    #[test]
    fn flat_and_ramp_profiles_give_zero() {
        for dx in [0.01, 0.05, 0.25, 0.3] {
            let n = (200.0 / dx) as usize;
            let flat = vec![0.37; n];
            assert_eq!(iri(&flat, dx).unwrap(), 0.0);
            // The car starts in, and stays in, equilibrium on a constant grade: one whose
            // samples are exact in binary (2⁻¹² m per sample, a 0.08 % to 2.4 % grade), and a
            // 4 % grade from 1.5 m whose elevations carry their own rounding.
            let exact: Vec<f64> = (0..n).map(|i| -3.0 + i as f64 / 4096.0).collect();
            let graded: Vec<f64> = (0..n).map(|i| 1.5 + 0.04 * i as f64 * dx).collect();
            for ramp in [exact, graded] {
                let slope = iri(&ramp, dx).unwrap() / 1000.0;
                assert!(slope.abs() < 1e-12, "dx {dx}: ramp IRI {slope:e} m/m");
            }
        }
    }

    #[test]
    fn iri_is_linear_in_amplitude_and_blind_to_offset_and_grade() {
        let dx = 0.05;
        let y = rough_track(20_000, 7);
        let base = iri(&y, dx).unwrap();
        assert!(base > 0.5 && base < 50.0, "plausible roughness: {base}");
        let tripled: Vec<f64> = y.iter().map(|v| 3.0 * v).collect();
        let r = iri(&tripled, dx).unwrap() / base;
        assert!((r - 3.0).abs() < 1e-12, "×3 amplitude gives ×{r}");
        let graded: Vec<f64> = y
            .iter()
            .enumerate()
            .map(|(i, v)| v + 12.0 - 0.03 * i as f64 * dx)
            .collect();
        let g = iri(&graded, dx).unwrap();
        assert!(rel(g, base) < 1e-9, "grade changes IRI: {g} vs {base}");
    }

    /// Steady-state IRI of the Golden Car on a sinusoid of amplitude `amp`, wavelength `wl`,
    /// after a moving average of base `base`: with H(ω) the transfer from road elevation to
    /// `ż_s − ż_u`, the mean of `|ż_s − ż_u|/v` is `(2/π)·amp·sinc(π·base/wl)·|H|/v`.
    fn closed_form_iri(amp: f64, wl: f64, base: f64) -> f64 {
        let w = 2.0 * PI * SPEED_M_S / wl;
        let s = C64::new(0.0, w);
        let spring = C64::new(K2, 0.0) + s * C;
        // Sprung mass: (s² + s c + k2) Zs = (k2 + s c) Zu.
        let t = spring / (s * s + spring);
        // Unsprung mass: (μ s² + (k2 + s c)(1 − T) + k1) Zu = k1 Y.
        let zu = C64::new(K1, 0.0) / (s * s * MU + spring * (C64::new(1.0, 0.0) - t) + K1);
        let h = (s * (t - 1.0) * zu).norm();
        let u = PI * base / wl;
        let smoothing = u.sin() / u;
        2.0 / PI * amp * smoothing * h / SPEED_M_S * 1000.0
    }

    /// Independent reference: RK4 of the 2-DoF Golden Car in displacement form, driven by the
    /// 250 mm moving average of `amp·sin(2πx/wl + phase)` (analytically `amp·sinc(π·B/wl)·sin`),
    /// started in equilibrium on the profile's 11 m lead-in slope, with `sub` RK4 steps per
    /// sample interval. Returns the mean of `|ż_s − ż_u|/v` (trapezoid rule) over each window
    /// `[a, b)` of `windows`, m/km. The discrete filter holds the smoothed slope at
    /// `x_j + k·dx/2` over `[x_j, x_j+1]` and samples the rectified slope at `x_j+1`, so the
    /// drive is shifted by `(k−1)·dx/2` and windows are offset by `dx/2` by the caller.
    #[allow(clippy::too_many_arguments)]
    fn rk4_reference(
        dx: f64,
        k: usize,
        amp: f64,
        wl: f64,
        phase: f64,
        x_end: f64,
        sub: usize,
        windows: &[(f64, f64)],
    ) -> Vec<f64> {
        let base = k as f64 * dx;
        let u = PI * base / wl;
        let amp_s = amp * u.sin() / u;
        let shift = (k as f64 - 1.0) * dx / 2.0;
        let road = |x: f64| amp_s * (2.0 * PI * (x + shift) / wl + phase).sin();
        let deriv = |x: f64, z: [f64; 4]| -> [f64; 4] {
            let y = road(x);
            let susp = K2 * (z[0] - z[2]) + C * (z[1] - z[3]);
            [z[1], -susp, z[3], (susp - K1 * (z[2] - y)) / MU]
        };
        // Lead-in: raw profile slope over the first 11 m, as the standard prescribes.
        let y_raw = |x: f64| amp * (2.0 * PI * x / wl + phase).sin();
        let s0 = (y_raw(LEAD_IN_M) - y_raw(0.0)) / LEAD_IN_M;
        let v = SPEED_M_S;
        let y0 = road(0.0);
        let mut z = [y0, v * s0, y0, v * s0];
        let hx = dx / sub as f64;
        let ht = hx / v;
        let nsteps = (x_end / hx).ceil() as usize;
        let mut rect = Vec::with_capacity(nsteps + 1);
        rect.push((z[1] - z[3]).abs() / v);
        for i in 0..nsteps {
            // Time derivative of the state at position x (x = v·t).
            let x = i as f64 * hx;
            let f = |x: f64, z: [f64; 4]| deriv(x, z);
            let k1 = f(x, z);
            let zk: [f64; 4] = std::array::from_fn(|q| z[q] + 0.5 * ht * k1[q]);
            let k2 = f(x + 0.5 * hx, zk);
            let zk: [f64; 4] = std::array::from_fn(|q| z[q] + 0.5 * ht * k2[q]);
            let k3 = f(x + 0.5 * hx, zk);
            let zk: [f64; 4] = std::array::from_fn(|q| z[q] + ht * k3[q]);
            let k4 = f(x + hx, zk);
            for q in 0..4 {
                z[q] += ht / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q]);
            }
            rect.push((z[1] - z[3]).abs() / v);
        }
        windows
            .iter()
            .map(|&(a, b)| {
                let ia = (a / hx).round() as usize;
                let ib = ((b / hx).round() as usize).min(rect.len() - 1);
                let integral: f64 = (ia..ib).map(|i| 0.5 * (rect[i] + rect[i + 1])).sum();
                integral * hx / ((ib - ia) as f64 * hx) * 1000.0
            })
            .collect()
    }

    /// Tolerance 0.1 % for the filter against both references. Measured relative differences
    /// (steady segments from 300 m on / whole track): dx = 0.05 m, λ = 4 m: 9.1e-5 / 9.6e-5 vs
    /// RK4 and 8.8e-5 vs the closed form; dx = 0.25 m, λ = 12.5 m: 4.4e-4 / 4.6e-4 vs RK4 and
    /// 4.5e-4 vs the closed form. The expected source is the zero-order hold of the slope,
    /// sinc(π·dx/λ) − 1 = −2.6e-4 and −6.6e-4, partly offset by sampling |·| at the interval
    /// ends. The two references agree with each other to ≤ 1e-5 (measured 3e-6 and 9e-6).
    #[test]
    fn sinusoid_matches_rk4_simulation_and_closed_form() {
        let amp = 0.004;
        // (dx, wavelength): smoothing over 5 samples; and dx = 0.25 m, where no smoothing is
        // applied and the 250 mm base is the slope between neighbours. Both wavelengths divide
        // 100 m, so steady segments hold whole periods.
        for (dx, wl, phase) in [(0.05, 4.0, 0.3), (0.25, 12.5, 1.1)] {
            let length: f64 = 800.0;
            let n = (length / dx).round() as usize + 1;
            let y = sinusoid(n, dx, amp, wl, phase);
            let k = base_samples(dx);
            let segs = iri_segments(&y, dx, 100.0).unwrap();
            let whole = iri(&y, dx).unwrap();
            let steps = n - k;
            let mut windows: Vec<(f64, f64)> = segs
                .iter()
                .map(|s| (s.start_m + dx / 2.0, s.end_m + dx / 2.0))
                .collect();
            windows.push((dx / 2.0, steps as f64 * dx + dx / 2.0));
            let reference =
                rk4_reference(dx, k, amp, wl, phase, steps as f64 * dx + dx, 8, &windows);
            let closed = closed_form_iri(amp, wl, k as f64 * dx);
            // The body mode decays within ~100 m: compare the full segments from 300 m on (the
            // last one is 99.8 m long at dx = 0.05 m, not a whole number of periods).
            let steady = segs
                .iter()
                .zip(&reference)
                .filter(|(s, _)| s.start_m >= 300.0 && s.end_m - s.start_m > 100.0 - 1e-9);
            let mut compared = 0;
            for (s, r) in steady {
                compared += 1;
                let e_rk4 = rel(s.iri_m_per_km, *r);
                let e_cf = rel(s.iri_m_per_km, closed);
                assert!(
                    rel(*r, closed) < 2e-5,
                    "dx {dx}: RK4 {r} vs closed form {closed}"
                );
                assert!(
                    e_rk4 < 1e-3,
                    "dx {dx}, segment at {}: {} vs RK4 {r}",
                    s.start_m,
                    s.iri_m_per_km
                );
                assert!(
                    e_cf < 1e-3,
                    "dx {dx}, segment at {}: {} vs closed form {closed}",
                    s.start_m,
                    s.iri_m_per_km
                );
            }
            assert!(compared >= 4, "dx {dx}: only {compared} steady segments");
            let e_whole = rel(whole, reference[segs.len()]);
            assert!(
                e_whole < 1e-3,
                "dx {dx}: whole {whole} vs RK4 {}",
                reference[segs.len()]
            );
        }
    }

    #[test]
    fn segments_tile_the_track_and_average_to_the_whole() {
        let dx = 0.1;
        let y = rough_track(10_051, 11); // 1005 m
        let segs = iri_segments(&y, dx, DEFAULT_SEGMENT_M).unwrap();
        let k = base_samples(dx);
        let steps = y.len() - k;
        assert_eq!(segs.len(), 11);
        assert!(segs[0].start_m.abs() < 1e-12);
        for w in segs.windows(2) {
            assert!((w[0].end_m - w[1].start_m).abs() < 1e-9);
        }
        for s in &segs[..10] {
            assert!((s.end_m - s.start_m - 100.0).abs() < 1e-9, "{s:?}");
        }
        let last = segs.last().unwrap();
        assert!((last.end_m - steps as f64 * dx).abs() < 1e-9, "{last:?}");
        // Continuous filter: the update-weighted mean of the segments is the whole-track IRI.
        let weighted: f64 = segs
            .iter()
            .map(|s| s.iri_m_per_km * (s.end_m - s.start_m))
            .sum::<f64>()
            / (steps as f64 * dx);
        let whole = iri(&y, dx).unwrap();
        assert!(rel(weighted, whole) < 1e-12, "{weighted} vs {whole}");
    }

    #[test]
    fn profile_iri_reports_each_track() {
        let dx = 0.25;
        let right = rough_track(2001, 3);
        let left = rough_track(2001, 4);
        let mut p = Profile::two_track(dx, right.clone(), left.clone()).unwrap();
        p.start_m = 1000.0;
        let r = profile_iri(&p, 100.0).unwrap();
        // Same filter, summed per segment rather than in one run: equal up to rounding.
        assert!(rel(r.right.iri_m_per_km, iri(&right, dx).unwrap()) < 1e-13);
        let l = r.left.as_ref().unwrap();
        assert!(rel(l.iri_m_per_km, iri(&left, dx).unwrap()) < 1e-13);
        assert_eq!(r.right.segments.len(), 5);
        assert!((r.right.segments[0].start_m - 1000.0).abs() < 1e-12);
        assert!((r.right.segments[4].end_m - 1500.0).abs() < 1e-9);
        let mri = 0.5 * (r.right.iri_m_per_km + l.iri_m_per_km);
        assert_eq!(r.mri_m_per_km(), mri);

        let single = Profile::single_track(dx, right.clone()).unwrap();
        let s = profile_iri(&single, 100.0).unwrap();
        assert!(s.left.is_none());
        assert_eq!(s.right.iri_m_per_km, r.right.iri_m_per_km);
        assert_eq!(s.mri_m_per_km(), s.right.iri_m_per_km);
    }

    #[test]
    fn invalid_inputs_are_errors_not_panics() {
        let y = rough_track(1000, 5);
        for dx in [0.0, -0.1, f64::NAN, f64::INFINITY] {
            let e = iri(&y, dx).unwrap_err();
            assert_eq!(e.key(), Some("dx_m"), "{e}");
        }
        // 11 m + 0.25 m needed: 45 intervals of 0.25 m = 11.25 m is enough, 44 is not.
        assert!(iri(&y[..46], 0.25).is_ok());
        let e = iri(&y[..45], 0.25).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("11 m") && msg.contains("11.25 m"), "{msg}");
        assert!(msg.contains("covers 11 m"), "{msg}");
        assert!(iri(&[], 0.25).is_err());
        assert!(iri(&[0.0], 0.25).is_err());
        let mut bad = y.clone();
        bad[17] = f64::NAN;
        assert_eq!(iri(&bad, 0.05).unwrap_err().key(), Some("track[17]"));

        // 999 intervals of 0.05 m = 49.95 m.
        for seg in [0.0, -5.0, f64::NAN, 50.0, 0.01] {
            let e = iri_segments(&y, 0.05, seg).unwrap_err();
            assert_eq!(e.key(), Some("segment_m"), "segment {seg}: {e}");
        }
        assert_eq!(iri_segments(&y, 0.05, 49.95).unwrap().len(), 1);

        let short = Profile::single_track(0.25, vec![0.0; 20]).unwrap();
        assert_eq!(
            profile_iri(&short, 1.0).unwrap_err().key(),
            Some("profile.right")
        );

        let (st, pr) = golden_car_transition(f64::NAN);
        assert!(st[0][0].is_nan() && pr[0].is_nan());
        let (st, _) = golden_car_transition(1e300);
        assert!(st.iter().flatten().all(|v| !v.is_infinite()));
    }

    /// 800 000 samples (20 km at 25 mm). Release: a few ms (see the module docs); this debug
    /// check only guards against an accidental per-sample allocation or quadratic loop.
    #[test]
    fn long_track_is_fast() {
        let y = rough_track(800_000, 9);
        let t = std::time::Instant::now();
        let v = iri(&y, 0.025).unwrap();
        let elapsed = t.elapsed();
        assert!(v.is_finite() && v > 0.0);
        assert!(elapsed.as_secs_f64() < 2.0, "800k samples took {elapsed:?}");
    }
}
