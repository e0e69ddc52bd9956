//! Whole-body vibration as people feel it: the ISO 2631-1 (1997) frequency weightings, weighted
//! RMS values of a response PSD, the vibration total value and the comfort scale of Annex C.
//!
//! # The weightings
//!
//! Each weighting is the product of four analogue filters in `s = j2πf` (ISO 2631-1 Annex A,
//! restated in ISO 8041):
//!
//! ```text
//! band limiting, high pass   H_h(s) = s² / (s² + s·ω1/Q1 + ω1²)              Q1 = 1/√2
//! band limiting, low pass    H_l(s) = ω2² / (s² + s·ω2/Q2 + ω2²)             Q2 = 1/√2
//! a–v transition             H_t(s) = (1 + s/ω3) / (1 + s/(Q4·ω4) + s²/ω4²)
//! upward step                H_s(s) = (s² + s·ω5/Q5 + ω5²) / (s² + s·ω6/Q6 + ω6²)
//! W(s) = K · H_h · H_l · H_t · H_s,       ωi = 2π·fi
//! ```
//!
//! An infinite `f3` drops the numerator term of `H_t`, an infinite `f4` its denominator, and
//! infinite `f5 = f6` the whole upward step (`H_s = 1`). The upward step is written so that its
//! high-frequency gain is 1 and its low-frequency gain `(f5/f6)²`; that is the form whose values
//! reproduce the standard's Tables 3 and 4 (e.g. Wk at 1 Hz is 0.482, not 0.964).
//!
//! | weighting | f1 Hz | f2 Hz | f3 Hz | f4 Hz | Q4 | f5 Hz | Q5 | f6 Hz | Q6 | K |
//! |---|---|---|---|---|---|---|---|---|---|---|
//! | Wk (z, seat/standing/recumbent) | 0.4 | 100 | 12.5 | 12.5 | 0.63 | 2.37 | 0.91 | 3.35 | 0.91 | 1 |
//! | Wd (x, y)                       | 0.4 | 100 | 2    | 2    | 0.63 | ∞    | –    | ∞    | –    | 1 |
//! | We (rotation)                   | 0.4 | 100 | 1    | 1    | 0.63 | ∞    | –    | ∞    | –    | 1 |
//! | Wf (motion sickness, z)         | 0.08 | 0.63 | ∞  | 0.25 | 0.86 | 0.0625 | 0.80 | 0.10 | 0.80 | 1 |
//! | Wc (seat back, x)               | 0.4 | 100 | 8    | 8    | 0.63 | ∞    | –    | ∞    | –    | 1 |
//! | Wj (recumbent head, x)          | 0.4 | 100 | ∞    | ∞    | 1    | 3.75 | 0.91 | 5.32 | 0.91 | 1 |
//!
//! Note Wf: its band limit is 0.08–0.63 Hz (a real low pass at f2 = 0.63 Hz, not 100 Hz) and its
//! a–v transition has no f3 term, so it falls as f⁻⁴ above 0.63 Hz.
//!
//! Sources: ISO 2631-1:1997 Annex A, Table A.2; the same parameters with the gain K and the
//! explicit Q1 = Q2 = 1/√2 are ISO 8041:2005 Table 3 (reproduced as "Table 3.1 Parameters and
//! transfer functions of the frequency weightings (source: ISO 8041)" in the Larson Davis HVM200
//! Reference Manual, which also gives the filter sections above as code). The tests check the
//! magnitudes against ISO 2631-1 Tables 3 and 4 and against the ISO 8041 reference values at
//! 100 rad/s quoted by ZETLAB ("Frequency weighting functions").
//!
//! # Units
//!
//! Translational weightings take and give m/s²; We takes and gives rad/s². The vibration total
//! value of ISO 2631-1 §8.2.3 adds k-scaled rotational values (rad/s²) to translational ones
//! (m/s²) as plain numbers; so does [`vibration_total_value`].

use crate::linalg::C64;
use std::f64::consts::{FRAC_1_SQRT_2, PI};
use std::fmt;

/// An ISO 2631-1 frequency weighting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Weighting {
    /// Vertical (z) acceleration, seated, standing or recumbent (principal, Table 3).
    Wk,
    /// Horizontal (x, y) acceleration, seated, standing or recumbent (principal, Table 3).
    Wd,
    /// Rotational acceleration (roll, pitch, yaw) on the seat surface (additional, Table 4).
    We,
    /// Vertical acceleration for motion sickness, 0.1–0.5 Hz (principal, Table 3).
    Wf,
    /// Seat-back fore-and-aft (x) acceleration (additional, Table 4).
    Wc,
    /// Head vibration, recumbent (x) (additional, Table 4).
    Wj,
}

/// The constants of one weighting (ISO 2631-1 Table A.2, ISO 8041 Table 3). Frequencies in Hz;
/// `f64::INFINITY` where the standard writes ∞.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightingParameters {
    /// High-pass band limit f1 (Q1 = 1/√2).
    pub f1_hz: f64,
    /// Low-pass band limit f2 (Q2 = 1/√2).
    pub f2_hz: f64,
    /// Acceleration–velocity transition, numerator corner f3.
    pub f3_hz: f64,
    /// Acceleration–velocity transition, denominator corner f4.
    pub f4_hz: f64,
    /// Quality factor Q4 of the transition.
    pub q4: f64,
    /// Upward step, numerator corner f5.
    pub f5_hz: f64,
    /// Quality factor Q5.
    pub q5: f64,
    /// Upward step, denominator corner f6.
    pub f6_hz: f64,
    /// Quality factor Q6.
    pub q6: f64,
    /// Gain K.
    pub k: f64,
}

const INF: f64 = f64::INFINITY;

impl Weighting {
    /// All six weightings.
    pub const ALL: [Weighting; 6] = [
        Weighting::Wk,
        Weighting::Wd,
        Weighting::We,
        Weighting::Wf,
        Weighting::Wc,
        Weighting::Wj,
    ];

    /// The standard's name, `"Wk"`, `"Wd"`, ….
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
            Weighting::We => "We",
            Weighting::Wf => "Wf",
            Weighting::Wc => "Wc",
            Weighting::Wj => "Wj",
        }
    }

    /// The filter constants (see the module table).
    pub fn parameters(self) -> WeightingParameters {
        let p = |f1_hz, f2_hz, f3_hz, f4_hz, q4, f5_hz, q5, f6_hz, q6| WeightingParameters {
            f1_hz,
            f2_hz,
            f3_hz,
            f4_hz,
            q4,
            f5_hz,
            q5,
            f6_hz,
            q6,
            k: 1.0,
        };
        match self {
            Weighting::Wk => p(0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
            Weighting::Wd => p(0.4, 100.0, 2.0, 2.0, 0.63, INF, 1.0, INF, 1.0),
            Weighting::We => p(0.4, 100.0, 1.0, 1.0, 0.63, INF, 1.0, INF, 1.0),
            Weighting::Wf => p(0.08, 0.63, INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80),
            Weighting::Wc => p(0.4, 100.0, 8.0, 8.0, 0.63, INF, 1.0, INF, 1.0),
            Weighting::Wj => p(0.4, 100.0, INF, INF, 1.0, 3.75, 0.91, 5.32, 0.91),
        }
    }

    /// The complex weighting `W(j2πf)`. `W(−f) = W(f)*`; `W(0) = 0` (high pass).
    pub fn complex(self, f_hz: f64) -> C64 {
        let p = self.parameters();
        let s = C64::new(0.0, 2.0 * PI * f_hz);
        let s2 = s * s;
        let w = |f: f64| 2.0 * PI * f;
        let (w1, w2) = (w(p.f1_hz), w(p.f2_hz));
        let q = FRAC_1_SQRT_2;
        let high_pass = s2 / (s2 + s * (w1 / q) + w1 * w1);
        let low_pass = C64::new(w2 * w2, 0.0) / (s2 + s * (w2 / q) + w2 * w2);
        let mut transition = C64::new(1.0, 0.0);
        if p.f3_hz.is_finite() {
            transition += s / w(p.f3_hz);
        }
        if p.f4_hz.is_finite() {
            let w4 = w(p.f4_hz);
            transition /= 1.0 + s / (p.q4 * w4) + s2 / (w4 * w4);
        }
        let step = if p.f5_hz.is_finite() && p.f6_hz.is_finite() {
            let (w5, w6) = (w(p.f5_hz), w(p.f6_hz));
            (s2 + s * (w5 / p.q5) + w5 * w5) / (s2 + s * (w6 / p.q6) + w6 * w6)
        } else {
            C64::new(1.0, 0.0)
        };
        high_pass * low_pass * transition * step * p.k
    }

    /// The weighting factor `|W(j2πf)|`, the number ISO 2631-1 tabulates (there ×1000).
    pub fn magnitude(self, f_hz: f64) -> f64 {
        self.complex(f_hz).norm()
    }
}

impl fmt::Display for Weighting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The frequency-weighted RMS `a_w = √(Σ_k |W(f_k)|²·G(f_k)·dq_k)` of a one-sided PSD `psd`
/// (unit²/Hz) sampled at `freqs_hz`, with quadrature weights from
/// [`crate::spectral::trapezoid_weights`] (or line powers, unit², with unit weights for a discrete
/// spectrum).
///
/// The three slices should have the same length; extra entries of a longer one are ignored.
/// A negative sum (from a PSD with negative rounding noise) gives 0.
pub fn weighted_rms(psd: &[f64], freqs_hz: &[f64], quad_weights: &[f64], w: Weighting) -> f64 {
    psd.iter()
        .zip(freqs_hz)
        .zip(quad_weights)
        .map(|((&g, &f), &dq)| {
            if g == 0.0 || dq == 0.0 {
                0.0
            } else {
                w.complex(f).norm_sqr() * g * dq
            }
        })
        .sum::<f64>()
        .max(0.0)
        .sqrt()
}

/// The FRF of the weighted quantity: `frf` multiplied at each grid frequency by the complex
/// weighting `W(j2πf_k)`, so that its response PSD is `|W(f)|²·G_y(f)` and its mean square the
/// weighted mean square of [`weighted_rms`]. `freqs_hz` is the FRF's grid.
///
/// # Errors
///
/// [`Error::Length`](crate::Error::Length) when `freqs_hz` does not have one value per frequency
/// of `frf`.
pub fn weighted_frf(
    frf: &crate::frf::OutputFrf,
    freqs_hz: &[f64],
    w: Weighting,
    name: &str,
) -> crate::error::Result<crate::frf::OutputFrf> {
    let factors: Vec<C64> = freqs_hz.iter().map(|&f| w.complex(f)).collect();
    frf.scaled(name, frf.unit, &factors)
}

/// Where a seated person is in contact with the vibration (ISO 2631-1 Figure 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Location {
    /// Under the ischial tuberosities.
    SeatSurface,
    /// At the principal area of support of the back.
    SeatBack,
    /// Where the feet rest on the floor.
    Feet,
}

/// A basicentric axis of ISO 2631-1 Figure 1: x back-to-chest, y right-to-left, z buttocks-to-head;
/// roll, pitch and yaw (rx, ry, rz) about them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// Fore-and-aft translation.
    X,
    /// Lateral translation.
    Y,
    /// Vertical translation.
    Z,
    /// Rotation about x.
    Roll,
    /// Rotation about y.
    Pitch,
    /// Rotation about z.
    Yaw,
}

/// The weighting and the multiplying factor `k` the standard assigns to one axis at one location.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisWeighting {
    /// The frequency weighting to apply to that axis' acceleration.
    pub weighting: Weighting,
    /// The multiplying factor in the vibration total value.
    pub k: f64,
}

/// The ISO 2631-1 §8.2.2.2 / §8.2.3 *comfort* weighting and factor for a *seated* person:
///
/// | location | x | y | z | roll | pitch | yaw |
/// |---|---|---|---|---|---|---|
/// | seat surface | Wd, 1 | Wd, 1 | Wk, 1 | We, 0.63 | We, 0.4 | We, 0.2 |
/// | seat back    | Wc, 0.8 | Wd, 0.5 | Wd, 0.4 | – | – | – |
/// | feet         | Wk, 0.25 | Wk, 0.25 | Wk, 0.4 | – | – | – |
///
/// `None` where the standard gives no rotational evaluation (seat back, feet).
pub fn comfort_axis(location: Location, axis: Axis) -> Option<AxisWeighting> {
    use Weighting::*;
    let a = |weighting, k| Some(AxisWeighting { weighting, k });
    match (location, axis) {
        (Location::SeatSurface, Axis::X) | (Location::SeatSurface, Axis::Y) => a(Wd, 1.0),
        (Location::SeatSurface, Axis::Z) => a(Wk, 1.0),
        (Location::SeatSurface, Axis::Roll) => a(We, 0.63),
        (Location::SeatSurface, Axis::Pitch) => a(We, 0.4),
        (Location::SeatSurface, Axis::Yaw) => a(We, 0.2),
        (Location::SeatBack, Axis::X) => a(Wc, 0.8),
        (Location::SeatBack, Axis::Y) => a(Wd, 0.5),
        (Location::SeatBack, Axis::Z) => a(Wd, 0.4),
        (Location::Feet, Axis::X) | (Location::Feet, Axis::Y) => a(Wk, 0.25),
        (Location::Feet, Axis::Z) => a(Wk, 0.4),
        (Location::SeatBack | Location::Feet, Axis::Roll | Axis::Pitch | Axis::Yaw) => None,
    }
}

/// The ISO 2631-1 §7.2.3 *health* weighting and factor for a seated person, seat surface:
/// x Wd, k = 1.4; y Wd, k = 1.4; z Wk, k = 1. `None` for rotations (not used for health).
pub fn health_axis(axis: Axis) -> Option<AxisWeighting> {
    match axis {
        Axis::X | Axis::Y => Some(AxisWeighting {
            weighting: Weighting::Wd,
            k: 1.4,
        }),
        Axis::Z => Some(AxisWeighting {
            weighting: Weighting::Wk,
            k: 1.0,
        }),
        Axis::Roll | Axis::Pitch | Axis::Yaw => None,
    }
}

/// The vibration total value `a_v = √(Σ kᵢ²·a_wᵢ²)` (ISO 2631-1 §6.5, Eq. 9) of `(k, a_w)` pairs,
/// each `a_w` already weighted with its axis' weighting.
pub fn vibration_total_value(components: &[(f64, f64)]) -> f64 {
    components
        .iter()
        .map(|&(k, a)| (k * a) * (k * a))
        .sum::<f64>()
        .sqrt()
}

/// The comfort vibration total value on the *seat surface* of a seated person from weighted
/// RMS values per axis, with the factors of [`comfort_axis`]`(Location::SeatSurface, axis)`:
/// `a_v = √(awx² + awy² + awz² + 0.63²·aw_roll² + 0.4²·aw_pitch² + 0.2²·aw_yaw²)`, over the axes
/// given. Each value must already be weighted (Wd, Wd, Wk, We, We, We).
pub fn seat_comfort_total_value(weighted_rms_per_axis: &[(Axis, f64)]) -> f64 {
    let terms: Vec<(f64, f64)> = weighted_rms_per_axis
        .iter()
        .filter_map(|&(axis, a)| comfort_axis(Location::SeatSurface, axis).map(|w| (w.k, a)))
        .collect();
    vibration_total_value(&terms)
}

/// The likely reactions of ISO 2631-1 Annex C.2.3 to a (total) weighted RMS acceleration in
/// public transport.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ComfortCategory {
    /// Less than 0.315 m/s².
    NotUncomfortable,
    /// 0.315 to 0.63 m/s².
    ALittleUncomfortable,
    /// 0.5 to 1 m/s².
    FairlyUncomfortable,
    /// 0.8 to 1.6 m/s².
    Uncomfortable,
    /// 1.25 to 2.5 m/s².
    VeryUncomfortable,
    /// Greater than 2 m/s².
    ExtremelyUncomfortable,
}

impl ComfortCategory {
    /// The standard's wording, lower case: `"not uncomfortable"`, `"a little uncomfortable"`, ….
    pub fn label(self) -> &'static str {
        match self {
            ComfortCategory::NotUncomfortable => "not uncomfortable",
            ComfortCategory::ALittleUncomfortable => "a little uncomfortable",
            ComfortCategory::FairlyUncomfortable => "fairly uncomfortable",
            ComfortCategory::Uncomfortable => "uncomfortable",
            ComfortCategory::VeryUncomfortable => "very uncomfortable",
            ComfortCategory::ExtremelyUncomfortable => "extremely uncomfortable",
        }
    }

    /// The range the standard gives for the category, m/s² (they overlap; see
    /// [`comfort_category`]). `0` and `∞` for the open ends.
    pub fn nominal_range(self) -> (f64, f64) {
        match self {
            ComfortCategory::NotUncomfortable => (0.0, 0.315),
            ComfortCategory::ALittleUncomfortable => (0.315, 0.63),
            ComfortCategory::FairlyUncomfortable => (0.5, 1.0),
            ComfortCategory::Uncomfortable => (0.8, 1.6),
            ComfortCategory::VeryUncomfortable => (1.25, 2.5),
            ComfortCategory::ExtremelyUncomfortable => (2.0, INF),
        }
    }
}

impl fmt::Display for ComfortCategory {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.label())
    }
}

/// The ISO 2631-1 Annex C.2.3 comfort category of a weighted RMS (or total value) `a_w`, m/s².
///
/// The standard's ranges overlap (0.5–1 and 0.315–0.63, …). A value gets the *highest* category
/// whose lower bound it reaches, the bounds 0.315, 0.5, 0.8 and 1.25 belonging to the upper
/// category; "greater than 2" is strict, so 2.0 itself is very uncomfortable:
///
/// ```text
///        a < 0.315   not uncomfortable
/// 0.315 ≤ a < 0.5    a little uncomfortable
/// 0.5   ≤ a < 0.8    fairly uncomfortable
/// 0.8   ≤ a < 1.25   uncomfortable
/// 1.25  ≤ a ≤ 2      very uncomfortable
/// 2     < a          extremely uncomfortable
/// ```
///
/// NaN (a failed computation) is reported as extremely uncomfortable, so that it is never
/// mistaken for a comfortable ride.
pub fn comfort_category(a_w_m_s2: f64) -> ComfortCategory {
    let a = a_w_m_s2;
    if a.is_nan() || a > 2.0 {
        ComfortCategory::ExtremelyUncomfortable
    } else if a >= 1.25 {
        ComfortCategory::VeryUncomfortable
    } else if a >= 0.8 {
        ComfortCategory::Uncomfortable
    } else if a >= 0.5 {
        ComfortCategory::FairlyUncomfortable
    } else if a >= 0.315 {
        ComfortCategory::ALittleUncomfortable
    } else {
        ComfortCategory::NotUncomfortable
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectral::trapezoid_weights;

    /// One-third-octave nominal centre frequencies 0.1 … 80 Hz (ISO 2631-1 Tables 3 and 4).
    const F_TABLE: [f64; 30] = [
        0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15,
        4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0,
    ];
    /// Wf's band, 0.02 … 4 Hz (ISO 2631-1 Table 3).
    const F_TABLE_WF: [f64; 24] = [
        0.02, 0.025, 0.0315, 0.04, 0.05, 0.063, 0.08, 0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5,
        0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0,
    ];

    // ISO 2631-1:1997 Table 3 (principal) and Table 4 (additional weightings): factors ×1000,
    // as printed, at the nominal band centres above. Kept as text so that each entry's printed
    // precision is known.
    const WK: [&str; 30] = [
        "31.2", "48.6", "79.0", "121", "182", "263", "352", "418", "459", "477", "482", "484",
        "494", "531", "631", "804", "967", "1039", "1054", "1036", "988", "902", "768", "636",
        "513", "405", "314", "246", "186", "132",
    ];
    /// Wd; the 10 Hz entry is printed as 212 (see `wd_at_10_hz_is_a_misprint_in_table_3`).
    const WD: [&str; 30] = [
        "62.4", "97.3", "158", "243", "365", "530", "713", "853", "944", "992", "1011", "1008",
        "968", "890", "776", "642", "512", "409", "323", "253", "212", "161", "125", "100", "80.0",
        "63.2", "49.4", "38.8", "29.5", "21.1",
    ];
    const WF: [&str; 24] = [
        "24.2", "37.7", "59.7", "97.1", "157", "267", "461", "695", "895", "1006", "992", "854",
        "619", "384", "224", "116", "53.0", "23.5", "9.98", "3.77", "1.55", "0.64", "0.25",
        "0.097",
    ];
    const WC: [&str; 30] = [
        "62.4", "97.2", "158", "243", "364", "527", "708", "843", "929", "972", "991", "1000",
        "1007", "1012", "1017", "1022", "1024", "1013", "974", "891", "776", "647", "512", "409",
        "325", "256", "199", "156", "118", "84.4",
    ];
    const WE: [&str; 30] = [
        "62.5", "97.5", "159", "245", "368", "536", "723", "862", "939", "941", "880", "772",
        "632", "512", "409", "323", "253", "202", "160", "125", "100", "80.1", "62.5", "50.0",
        "39.9", "31.6", "24.7", "19.4", "14.8", "10.5",
    ];
    const WJ: [&str; 30] = [
        "31.0", "48.3", "78.5", "120", "181", "262", "351", "417", "458", "478", "484", "485",
        "483", "482", "489", "524", "628", "793", "946", "1017", "1030", "1026", "1018", "1012",
        "1007", "1001", "991", "972", "931", "843",
    ];

    /// Tolerance against the printed tables: one unit of the last printed digit (rounding alone
    /// accounts for half a unit) and at most 1 % (0.086 dB) relative. The worst entry is Wf at
    /// 3.15 Hz, printed 0.25 for 0.2523 (0.9 %, a two-digit entry); among the three- and
    /// four-digit entries the worst is Wk at 16 Hz, 768.7 for 768 (0.7 units, 0.09 %).
    fn check_table(w: Weighting, freqs: &[f64], table: &[&str], skip_hz: &[f64]) {
        assert_eq!(freqs.len(), table.len());
        for (&f, text) in freqs.iter().zip(table) {
            if skip_hz.contains(&f) {
                continue;
            }
            let printed: f64 = text.parse().unwrap();
            let decimals = text.split('.').nth(1).map_or(0, str::len) as i32;
            let unit = 10f64.powi(-decimals);
            let computed = 1000.0 * w.magnitude(f);
            let diff = (computed - printed).abs();
            assert!(
                diff <= unit && diff <= 0.01 * printed,
                "{w} at {f} Hz: computed {computed:.4}, ISO 2631-1 prints {text} (×1000)"
            );
        }
    }

    #[test]
    fn wk_matches_iso_2631_1_table_3() {
        check_table(Weighting::Wk, &F_TABLE, &WK, &[]);
    }

    #[test]
    fn wd_matches_iso_2631_1_table_3() {
        check_table(Weighting::Wd, &F_TABLE, &WD, &[10.0]);
    }

    /// Table 3 prints Wd(10 Hz) = 212; the standard's own Annex A filter gives 201.7, which also
    /// follows from the neighbours (Wd ∝ 1/f there: 253 at 8 Hz → 202 at 10 Hz, 161 at 12.5 Hz).
    /// The printed 212 is treated as a misprint.
    #[test]
    fn wd_at_10_hz_is_a_misprint_in_table_3() {
        let w = 1000.0 * Weighting::Wd.magnitude(10.0);
        assert!((w - 202.0).abs() < 0.5, "{w}");
        assert!((w - 212.0).abs() > 10.0);
    }

    #[test]
    fn wf_matches_iso_2631_1_table_3() {
        check_table(Weighting::Wf, &F_TABLE_WF, &WF, &[]);
    }

    #[test]
    fn wc_we_wj_match_iso_2631_1_table_4() {
        check_table(Weighting::Wc, &F_TABLE, &WC, &[]);
        check_table(Weighting::We, &F_TABLE, &WE, &[]);
        check_table(Weighting::Wj, &F_TABLE, &WJ, &[]);
    }

    /// ISO 8041 reference values at the reference frequency 100 rad/s (15.915 Hz), quoted with
    /// four significant figures by ZETLAB ("Frequency weighting functions"): Wc 0.5145,
    /// Wd 0.1261, We 0.06287, Wj 1.019. Checked to one unit of the last digit.
    #[test]
    fn weightings_match_iso_8041_reference_values() {
        let f_ref = 100.0 / (2.0 * PI);
        for (w, value, unit) in [
            (Weighting::Wc, 0.5145, 1e-4),
            (Weighting::Wd, 0.1261, 1e-4),
            (Weighting::We, 0.06287, 1e-5),
            (Weighting::Wj, 1.019, 1e-3),
        ] {
            let m = w.magnitude(f_ref);
            assert!((m - value).abs() <= unit, "{w}: {m} vs {value}");
        }
    }

    #[test]
    fn complex_is_hermitian_and_zero_at_dc() {
        for w in Weighting::ALL {
            assert_eq!(w.complex(0.0), C64::new(0.0, 0.0));
            for f in [0.05, 0.7, 3.0, 16.0, 90.0] {
                let (a, b) = (w.complex(f), w.complex(-f));
                assert!(
                    (a - b.conj()).norm() <= 1e-14 * a.norm().max(1e-300),
                    "{w} {f}"
                );
                assert_eq!(w.magnitude(f), a.norm());
            }
            assert!(w.magnitude(1e6).is_finite());
        }
        // Wk: the upward step has low-frequency gain (f5/f6)² and high-frequency gain 1.
        let ratio = Weighting::Wk.magnitude(1.0) / Weighting::Wd.magnitude(1.0);
        assert!((ratio - 0.5).abs() < 0.03, "{ratio}");
    }

    /// A sine of amplitude A at f0 has weighted RMS |W(f0)|·A/√2: as a single spectral line of
    /// power A²/2 (unit quadrature weight) exactly, and as a narrow band of the same power on a
    /// fine grid to O(Δ²).
    #[test]
    fn weighted_rms_of_a_sine() {
        let amp = 1.7;
        for w in Weighting::ALL {
            for f0 in [0.2, 1.0, 4.0, 12.5] {
                let want = w.magnitude(f0) * amp / 2f64.sqrt();
                // A line.
                let freqs = [f0 - 0.05, f0, f0 + 0.05];
                let psd = [0.0, amp * amp / 2.0, 0.0];
                let got = weighted_rms(&psd, &freqs, &[1.0, 1.0, 1.0], w);
                assert!(
                    (got - want).abs() <= 1e-12 * want,
                    "{w} {f0}: {got} vs {want}"
                );
                // A narrow rectangle of width Δ = f0/100 on a grid of step Δ/100.
                let width = f0 / 100.0;
                let n = 101;
                let freqs: Vec<f64> = (0..n)
                    .map(|i| f0 - width / 2.0 + width * i as f64 / (n - 1) as f64)
                    .collect();
                let dq = trapezoid_weights(&freqs, None);
                let psd = vec![amp * amp / 2.0 / width; n];
                let got = weighted_rms(&psd, &freqs, &dq, w);
                assert!(
                    (got - want).abs() <= 1e-3 * want,
                    "{w} {f0}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn weighted_rms_of_nothing_is_zero() {
        assert_eq!(weighted_rms(&[], &[], &[], Weighting::Wk), 0.0);
        let f = [0.0, 1.0, 2.0];
        assert_eq!(
            weighted_rms(&[0.0; 3], &f, &trapezoid_weights(&f, None), Weighting::Wf),
            0.0
        );
    }

    #[test]
    fn total_values_use_the_standard_factors() {
        assert_eq!(vibration_total_value(&[]), 0.0);
        assert!((vibration_total_value(&[(1.0, 3.0), (1.0, 4.0)]) - 5.0).abs() < 1e-15);
        // Seat surface, comfort: translational k = 1, rotational 0.63, 0.4, 0.2.
        let a = seat_comfort_total_value(&[
            (Axis::X, 0.3),
            (Axis::Y, 0.2),
            (Axis::Z, 0.6),
            (Axis::Roll, 1.0),
            (Axis::Pitch, 1.0),
            (Axis::Yaw, 1.0),
        ]);
        let want = (0.09f64 + 0.04 + 0.36 + 0.63 * 0.63 + 0.16 + 0.04).sqrt();
        assert!((a - want).abs() < 1e-15, "{a} vs {want}");
        assert_eq!(
            comfort_axis(Location::SeatSurface, Axis::Z),
            Some(AxisWeighting {
                weighting: Weighting::Wk,
                k: 1.0
            })
        );
        assert_eq!(
            comfort_axis(Location::SeatBack, Axis::X).map(|w| (w.weighting, w.k)),
            Some((Weighting::Wc, 0.8))
        );
        assert_eq!(
            comfort_axis(Location::Feet, Axis::Z).map(|w| w.k),
            Some(0.4)
        );
        assert_eq!(comfort_axis(Location::Feet, Axis::Roll), None);
        assert_eq!(health_axis(Axis::X).map(|w| w.k), Some(1.4));
        assert_eq!(
            health_axis(Axis::Z).map(|w| (w.weighting, w.k)),
            Some((Weighting::Wk, 1.0))
        );
        assert_eq!(health_axis(Axis::Yaw), None);
    }

    #[test]
    fn comfort_categories_at_and_between_boundaries() {
        use ComfortCategory::*;
        let cases = [
            (0.0, NotUncomfortable),
            (0.2, NotUncomfortable),
            (0.314_999, NotUncomfortable),
            (0.315, ALittleUncomfortable),
            (0.4, ALittleUncomfortable),
            (0.499_999, ALittleUncomfortable),
            // 0.5–0.63 lies in two ranges: the higher category wins.
            (0.5, FairlyUncomfortable),
            (0.6, FairlyUncomfortable),
            (0.63, FairlyUncomfortable),
            (0.799_999, FairlyUncomfortable),
            (0.8, Uncomfortable),
            (1.0, Uncomfortable),
            (1.249_999, Uncomfortable),
            (1.25, VeryUncomfortable),
            (1.6, VeryUncomfortable),
            // "greater than 2" is strict.
            (2.0, VeryUncomfortable),
            (2.000_001, ExtremelyUncomfortable),
            (2.5, ExtremelyUncomfortable),
            (10.0, ExtremelyUncomfortable),
            (f64::INFINITY, ExtremelyUncomfortable),
            (f64::NAN, ExtremelyUncomfortable),
        ];
        for (a, want) in cases {
            assert_eq!(comfort_category(a), want, "a_w = {a}");
        }
        // Every assignment lies inside the standard's own (overlapping) range.
        for i in 0..=300 {
            let a = i as f64 * 0.01;
            let (lo, hi) = comfort_category(a).nominal_range();
            assert!(lo <= a && a <= hi, "{a} outside {lo}..{hi}");
        }
        assert_eq!(NotUncomfortable.label(), "not uncomfortable");
        assert_eq!(ALittleUncomfortable.label(), "a little uncomfortable");
        assert_eq!(FairlyUncomfortable.label(), "fairly uncomfortable");
        assert_eq!(Uncomfortable.label(), "uncomfortable");
        assert_eq!(VeryUncomfortable.label(), "very uncomfortable");
        assert_eq!(
            ExtremelyUncomfortable.to_string(),
            "extremely uncomfortable"
        );
        assert!(NotUncomfortable < ExtremelyUncomfortable);
    }
}
