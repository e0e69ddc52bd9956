//! The conventions of docs/conventions.md (#axes, #corners, #spectra, #cross-spectra), encoded
//! once.
//!
//! - Axes (ISO 8855): x forward, y left, z up. Roll φ about +x (right side down positive), pitch θ
//!   about +y (nose down positive). A body point at (x, y) moves vertically by `z + y·φ − x·θ`.
//! - Corners in the paper's order: 1 front right, 2 front left, 3 rear right, 4 rear left.
//! - Spectra are one-sided in Hz, `RMS² = ∫₀^∞ G(f) df`; road spatial PSDs are in m³ against
//!   cycles/m; cross-spectra follow `G_xy ∝ E[X·Y*]`, so that `G_yy = H G_uu Hᴴ` for `Y = H U`.

/// Standard gravity used for static loads, m/s².
pub const GRAVITY: f64 = 9.81;

/// One of the two road tracks a wheel runs in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Track {
    /// The right wheel path (y < 0).
    Right,
    /// The left wheel path (y > 0).
    Left,
}

/// A corner of a four-wheeled vehicle, in the paper's numbering.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Corner {
    /// Corner 1.
    FrontRight,
    /// Corner 2.
    FrontLeft,
    /// Corner 3.
    RearRight,
    /// Corner 4.
    RearLeft,
}

impl Corner {
    /// All four corners in the paper's order (1 FR, 2 FL, 3 RR, 4 RL).
    pub const ALL: [Corner; 4] = [
        Corner::FrontRight,
        Corner::FrontLeft,
        Corner::RearRight,
        Corner::RearLeft,
    ];

    /// 0-based index in [`Corner::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// Short lowercase tag used in names (`fr`, `fl`, `rr`, `rl`).
    pub fn tag(self) -> &'static str {
        match self {
            Corner::FrontRight => "fr",
            Corner::FrontLeft => "fl",
            Corner::RearRight => "rr",
            Corner::RearLeft => "rl",
        }
    }

    /// The road track this corner's tyre runs in.
    pub fn track(self) -> Track {
        match self {
            Corner::FrontRight | Corner::RearRight => Track::Right,
            Corner::FrontLeft | Corner::RearLeft => Track::Left,
        }
    }

    /// Whether the corner is on the front axle.
    pub fn is_front(self) -> bool {
        matches!(self, Corner::FrontRight | Corner::FrontLeft)
    }

    /// Position (x, y) of the corner relative to the body CG, given the geometry:
    /// `a`, `b` CG to front and rear axle, `c`, `d` CG to right and left wheels.
    pub fn position(self, a: f64, b: f64, c: f64, d: f64) -> (f64, f64) {
        match self {
            Corner::FrontRight => (a, -c),
            Corner::FrontLeft => (a, d),
            Corner::RearRight => (-b, -c),
            Corner::RearLeft => (-b, d),
        }
    }
}

/// Row vector `t = [1, y, −x]` mapping body `[z, φ, θ]` to the vertical displacement of the body
/// point (x, y): `z + y·φ − x·θ`.
pub fn body_point_row(x: f64, y: f64) -> [f64; 3] {
    [1.0, y, -x]
}

/// Converts an angular spatial PSD `Φ(Ω)` [m³/(rad/m)·…] to the cycles/m form: `Gd(n) = 2π·Φ(Ω)`.
pub fn spatial_psd_from_angular(phi: f64) -> f64 {
    2.0 * std::f64::consts::PI * phi
}

/// Converts a cycles/m spatial PSD `Gd(n)` to the angular form `Φ(Ω) = Gd(n)/(2π)`.
pub fn spatial_psd_to_angular(gd: f64) -> f64 {
    gd / (2.0 * std::f64::consts::PI)
}

/// Temporal PSD at speed `v` from a spatial PSD: `G(f) = Gd(f/v)/v`.
pub fn temporal_from_spatial(gd_at_f_over_v: f64, v: f64) -> f64 {
    gd_at_f_over_v / v
}
