//! Track spatial PSDs: ISO 8608 classes, power laws, tables.
//!
//! All in the cycles/m form `Gd(n)` \[m³\], one-sided. The angular form `Φ(Ω) = Gd(n)/2π`,
//! Ω = 2πn rad/m, is accepted by [`TrackPsd::power_law_angular`].

use crate::error::{self, Error, Result};

/// ISO 8608 reference spatial frequency n0, cycles/m.
pub const ISO_N0_CPM: f64 = 0.1;

/// ISO 8608 road classes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[allow(missing_docs)]
pub enum IsoClass {
    A,
    B,
    C,
    D,
    E,
    F,
    G,
    H,
}

impl IsoClass {
    /// All classes, smoothest first.
    pub const ALL: [IsoClass; 8] = [
        IsoClass::A,
        IsoClass::B,
        IsoClass::C,
        IsoClass::D,
        IsoClass::E,
        IsoClass::F,
        IsoClass::G,
        IsoClass::H,
    ];

    /// Class mean Gd(n0), m³: 16·4^k ×10⁻⁶ for class index k (A = 0).
    pub fn mean_gd_n0_m3(self) -> f64 {
        16e-6 * 4f64.powi(self as i32)
    }

    /// The class letter.
    pub fn letter(self) -> char {
        (b'A' + self as u8) as char
    }
}

impl std::str::FromStr for IsoClass {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let up = s.trim().to_ascii_uppercase();
        IsoClass::ALL
            .iter()
            .find(|c| up.len() == 1 && up.starts_with(c.letter()))
            .copied()
            .ok_or_else(|| {
                Error::invalid(
                    "road.iso8608_class",
                    format!("unknown ISO 8608 class `{s}`; use one of A, B, C, D, E, F, G, H"),
                )
            })
    }
}

impl IsoClass {
    /// The class letter as a string slice, the name [`FromStr`](std::str::FromStr) reads.
    pub fn name(self) -> &'static str {
        ["A", "B", "C", "D", "E", "F", "G", "H"][self as usize]
    }
}

/// Writes the class letter, which [`FromStr`](std::str::FromStr) reads back.
impl std::fmt::Display for IsoClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.letter())
    }
}

/// Which value of an ISO 8608 class to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ClassBound {
    /// The class mean.
    #[default]
    Mean,
    /// The lower bound, mean ÷ 2 (the geometric midpoint with the class below).
    Lower,
    /// The upper bound, mean × 2.
    Upper,
}

impl ClassBound {
    /// Factor applied to the class mean.
    pub fn factor(self) -> f64 {
        match self {
            ClassBound::Mean => 1.0,
            ClassBound::Lower => 0.5,
            ClassBound::Upper => 2.0,
        }
    }
}

impl ClassBound {
    /// Every bound, the default first.
    pub const ALL: [ClassBound; 3] = [ClassBound::Mean, ClassBound::Lower, ClassBound::Upper];

    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ClassBound::Mean => "mean",
            ClassBound::Lower => "lower",
            ClassBound::Upper => "upper",
        }
    }
}

impl std::str::FromStr for ClassBound {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        ClassBound::ALL
            .into_iter()
            .find(|b| b.name() == s)
            .ok_or_else(|| {
                Error::invalid(
                    "road.bound",
                    format!("unknown class bound `{s}`; use `mean`, `lower` or `upper`"),
                )
            })
    }
}

/// Writes [`ClassBound::name`], which [`FromStr`](std::str::FromStr) reads back.
impl std::fmt::Display for ClassBound {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A track's spatial PSD.
#[derive(Debug, Clone, PartialEq)]
pub enum TrackPsd {
    /// `Gd(n) = Gd(n0)·(n/n0)^−w`.
    PowerLaw {
        /// Gd(n0), m³.
        gd_n0_m3: f64,
        /// Reference spatial frequency n0, cycles/m.
        n0_cpm: f64,
        /// Waviness w.
        waviness: f64,
    },
    /// A table `(n, Gd)` interpolated linearly in log–log; zero outside its range.
    Table {
        /// Spatial frequencies, cycles/m, strictly increasing and positive.
        n_cpm: Vec<f64>,
        /// PSD values, m³, positive.
        gd_m3: Vec<f64>,
    },
}

impl TrackPsd {
    /// An ISO 8608 class: `Gd(n0)` from the class, n0 = 0.1 cycles/m, w = 2.
    pub fn iso8608(class: IsoClass, bound: ClassBound) -> Self {
        TrackPsd::PowerLaw {
            gd_n0_m3: class.mean_gd_n0_m3() * bound.factor(),
            n0_cpm: ISO_N0_CPM,
            waviness: 2.0,
        }
    }

    /// A power law given in the angular form `Φ(Ω) = Φ(Ω0)·(Ω/Ω0)^−w` [m³/rad, Ω in rad/m].
    /// Converted to the cycles/m form: `Gd(n0) = 2π·Φ(Ω0)`, `n0 = Ω0/2π`.
    pub fn power_law_angular(phi_omega0_m3: f64, omega0_rad_per_m: f64, waviness: f64) -> Self {
        TrackPsd::PowerLaw {
            gd_n0_m3: crate::conventions::spatial_psd_from_angular(phi_omega0_m3),
            n0_cpm: omega0_rad_per_m / (2.0 * std::f64::consts::PI),
            waviness,
        }
    }

    /// Checks the parameters; `key` prefixes the names in errors.
    pub fn validate(&self, key: &str) -> Result<()> {
        match self {
            TrackPsd::PowerLaw {
                gd_n0_m3,
                n0_cpm,
                waviness,
            } => {
                error::positive(&format!("{key}.gd_n0_m3"), *gd_n0_m3)?;
                error::positive(&format!("{key}.n0_cpm"), *n0_cpm)?;
                error::positive(&format!("{key}.waviness"), *waviness)?;
            }
            TrackPsd::Table { n_cpm, gd_m3 } => {
                if n_cpm.len() != gd_m3.len() || n_cpm.len() < 2 {
                    return Err(Error::invalid(
                        format!("{key}.table"),
                        format!(
                            "needs at least two (n, Gd) pairs of equal length, got {} and {}",
                            n_cpm.len(),
                            gd_m3.len()
                        ),
                    ));
                }
                for i in 0..n_cpm.len() {
                    error::positive(&format!("{key}.n_cpm[{i}]"), n_cpm[i])?;
                    error::non_negative(&format!("{key}.gd_m3[{i}]"), gd_m3[i])?;
                    if i > 0 && n_cpm[i] <= n_cpm[i - 1] {
                        return Err(Error::invalid(
                            format!("{key}.n_cpm[{i}]"),
                            "spatial frequencies must be strictly increasing",
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// `Gd(n)`, m³, at n cycles/m (n > 0).
    pub fn gd(&self, n_cpm: f64) -> f64 {
        match self {
            TrackPsd::PowerLaw {
                gd_n0_m3,
                n0_cpm,
                waviness,
            } => {
                let r = n_cpm / n0_cpm;
                // w = 2 is by far the most common case; avoid powf there.
                if *waviness == 2.0 {
                    gd_n0_m3 / (r * r)
                } else {
                    gd_n0_m3 * r.powf(-waviness)
                }
            }
            TrackPsd::Table { n_cpm: ns, gd_m3 } => {
                let last = ns.len() - 1;
                if !(n_cpm >= ns[0] && n_cpm <= ns[last]) {
                    return 0.0;
                }
                let k = ns.partition_point(|&x| x <= n_cpm).clamp(1, last);
                let (n0, n1, g0, g1) = (ns[k - 1], ns[k], gd_m3[k - 1], gd_m3[k]);
                if g0 <= 0.0 || g1 <= 0.0 {
                    // Log interpolation is undefined at zero: fall back to linear.
                    return g0 + (g1 - g0) * (n_cpm - n0) / (n1 - n0);
                }
                let t = (n_cpm / n0).ln() / (n1 / n0).ln();
                (g0.ln() + t * (g1 / g0).ln()).exp()
            }
        }
    }

    /// Waviness w of a power law, if this is one.
    pub fn waviness(&self) -> Option<f64> {
        match self {
            TrackPsd::PowerLaw { waviness, .. } => Some(*waviness),
            TrackPsd::Table { .. } => None,
        }
    }
}
