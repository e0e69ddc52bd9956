//! Two-track road profiles: right and left elevations at a constant spacing
//! (docs/conventions.md#profiles).

use crate::error::{self, Error, Result};

/// A road profile: elevations in m at a constant spacing `dx_m`, for the right and left wheel
/// tracks. A single measured track is stored in both, with `single_track` set; the coherence
/// between the sides is then stated by the user, not measured.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Sample spacing, m (> 0).
    pub dx_m: f64,
    /// Distance of the first sample, m.
    pub start_m: f64,
    /// Right track elevations, m.
    pub right_m: Vec<f64>,
    /// Left track elevations, m (equal to `right_m` for a single track).
    pub left_m: Vec<f64>,
    /// Whether only one track was measured.
    pub single_track: bool,
    /// Header keywords kept from the source file (ERD `KEYWORD value` lines), in order.
    pub keywords: Vec<(String, String)>,
}

impl Profile {
    /// A two-track profile.
    ///
    /// # Errors
    ///
    /// As [`Profile::validate`].
    pub fn two_track(dx_m: f64, right_m: Vec<f64>, left_m: Vec<f64>) -> Result<Self> {
        let p = Profile {
            dx_m,
            start_m: 0.0,
            right_m,
            left_m,
            single_track: false,
            keywords: Vec::new(),
        };
        p.validate()?;
        Ok(p)
    }

    /// A single-track profile, used for both sides.
    ///
    /// # Errors
    ///
    /// As [`Profile::validate`].
    pub fn single_track(dx_m: f64, elevation_m: Vec<f64>) -> Result<Self> {
        let p = Profile {
            dx_m,
            start_m: 0.0,
            left_m: elevation_m.clone(),
            right_m: elevation_m,
            single_track: true,
            keywords: Vec::new(),
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks spacing, lengths and values.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] when `dx_m` is not finite and positive, `start_m` is not
    /// finite, the tracks differ in length or have fewer than 2 samples, or an elevation is not
    /// finite.
    pub fn validate(&self) -> Result<()> {
        error::positive("dx_m", self.dx_m)?;
        error::finite("start_m", self.start_m)?;
        if self.right_m.len() != self.left_m.len() {
            return Err(Error::invalid(
                "profile",
                format!(
                    "the tracks have unequal lengths: right {} samples, left {}",
                    self.right_m.len(),
                    self.left_m.len()
                ),
            ));
        }
        if self.right_m.len() < 2 {
            return Err(Error::invalid(
                "profile",
                format!("needs at least 2 samples, got {}", self.right_m.len()),
            ));
        }
        for (name, track) in [("right", &self.right_m), ("left", &self.left_m)] {
            if let Some(i) = track.iter().position(|v| !v.is_finite()) {
                return Err(Error::invalid(
                    format!("profile.{name}[{i}]"),
                    format!("elevation is not a finite number: {}", track[i]),
                ));
            }
        }
        Ok(())
    }

    /// Number of samples per track.
    pub fn len(&self) -> usize {
        self.right_m.len()
    }

    /// Whether the profile has no samples (never, for a validated profile).
    pub fn is_empty(&self) -> bool {
        self.right_m.is_empty()
    }

    /// Length covered, m: `(len − 1)·dx`.
    pub fn length_m(&self) -> f64 {
        (self.len().saturating_sub(1)) as f64 * self.dx_m
    }

    /// Distance of sample `i`, m: `start + i·dx`, rounded to the decimals that dx and start are
    /// written with (at most 12), so that `3·0.05` is `0.15` and not `0.15000000000000002`; a
    /// spacing without a short decimal form is not rounded.
    pub fn distance_m(&self, i: usize) -> f64 {
        let x = self.start_m + i as f64 * self.dx_m;
        let decimals = |v: f64| {
            (0..=12).find(|&d| {
                let p = 10f64.powi(d);
                ((v * p).round() / p - v).abs() <= v.abs().max(1.0) * 1e-13
            })
        };
        match (decimals(self.dx_m), decimals(self.start_m)) {
            (Some(a), Some(b)) => {
                let p = 10f64.powi(a.max(b));
                let r = (x * p).round() / p;
                if r.is_finite() {
                    r
                } else {
                    x
                }
            }
            _ => x,
        }
    }
}

#[cfg(test)]
mod distance_tests {
    use super::*;

    #[test]
    fn distances_are_clean_decimals() {
        let mut p = Profile::single_track(0.05, vec![0.0; 40_000]).unwrap();
        assert_eq!(p.distance_m(3).to_string(), "0.15");
        assert_eq!(p.distance_m(39_999).to_string(), "1999.95");
        p.dx_m = 0.1;
        assert_eq!(p.distance_m(7).to_string(), "0.7");
        p.dx_m = 0.25;
        p.start_m = 10.0;
        assert_eq!(p.distance_m(2).to_string(), "10.5");
        // A spacing without a short decimal form is left as it is.
        p.dx_m = 1.0 / 3.0;
        p.start_m = 0.0;
        assert_eq!(p.distance_m(3), 3.0 * (1.0 / 3.0));
    }
}
