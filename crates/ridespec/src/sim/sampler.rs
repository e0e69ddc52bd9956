//! The road under each model input, read from a two-track profile.
//!
//! [`RoadSampler`] interpolates each track linearly at each input's position. Where an input's
//! position falls before the profile's first sample (the rear wheels during the first `L` of a
//! measured profile) it reads the first sample: the car starts on a flat lead-in at the
//! profile's starting elevation. A *periodic* profile (a synthesised one, whose period is its
//! `N·dx`) wraps around instead, so the rear wheels see the road that precedes the start and a
//! run may be longer than one period.

use crate::conventions::Track;
use crate::error::{Error, Result};
use crate::model::LinearModel;
use crate::road::Profile;

/// Reads the road under each model input from a two-track profile (see the module docs).
#[derive(Debug, Clone)]
pub struct RoadSampler<'a> {
    profile: &'a Profile,
    /// Per input: its track and how far behind the front axle it runs, m.
    inputs: Vec<(Track, f64)>,
    periodic: bool,
}

impl<'a> RoadSampler<'a> {
    /// A sampler for `model`'s inputs on `profile`; `periodic` wraps positions around the
    /// profile's period `N·dx` (for synthesised profiles).
    ///
    /// # Errors
    /// When the profile is invalid or the model has no road inputs.
    pub fn new(model: &LinearModel, profile: &'a Profile, periodic: bool) -> Result<Self> {
        profile.validate()?;
        if model.inputs.is_empty() {
            return Err(Error::invalid("model", "has no road inputs"));
        }
        let x_front = model
            .inputs
            .iter()
            .map(|i| i.x_m)
            .fold(f64::NEG_INFINITY, f64::max);
        let inputs = model
            .inputs
            .iter()
            .map(|i| (i.track, x_front - i.x_m))
            .collect();
        Ok(RoadSampler {
            profile,
            inputs,
            periodic,
        })
    }

    /// The largest distance behind the front axle of any input (the wheelbase), m.
    pub fn wheelbase_m(&self) -> f64 {
        self.inputs.iter().map(|i| i.1).fold(0.0, f64::max)
    }

    /// Whether positions wrap around the profile.
    pub fn periodic(&self) -> bool {
        self.periodic
    }

    /// The farthest front-axle distance the profile covers (infinite when periodic), m.
    pub fn max_distance_m(&self) -> f64 {
        if self.periodic {
            f64::INFINITY
        } else {
            self.profile.length_m()
        }
    }

    /// Elevation of `track` at distance `s` from the first sample (linear interpolation).
    pub fn elevation(&self, track: Track, s: f64) -> f64 {
        let p = self.profile;
        let z = match track {
            Track::Right => &p.right_m,
            Track::Left => &p.left_m,
        };
        let n = z.len();
        let pos = s / p.dx_m;
        if self.periodic {
            let period = n as f64;
            let pos = pos.rem_euclid(period);
            let i = (pos.floor() as usize).min(n - 1);
            let w = pos - i as f64;
            let j = if i + 1 == n { 0 } else { i + 1 };
            return z[i] + w * (z[j] - z[i]);
        }
        if pos <= 0.0 {
            return z[0];
        }
        let last = (n - 1) as f64;
        if pos >= last {
            return z[n - 1];
        }
        let i = (pos.floor() as usize).min(n - 2);
        let w = pos - i as f64;
        z[i] + w * (z[i + 1] - z[i])
    }

    /// The road inputs with the front axle at `x_front` (m from the first sample).
    pub fn inputs_at(&self, x_front: f64, u: &mut [f64]) {
        for (ui, &(track, back)) in u.iter_mut().zip(&self.inputs) {
            *ui = self.elevation(track, x_front - back);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Formulation, FullCar};

    /// Inputs at the model's own offsets: front at x, rear a wheelbase behind, on their tracks;
    /// a periodic profile wraps, a measured one holds its first sample before the start.
    #[test]
    fn road_sampler_offsets_and_ends() {
        let car = FullCar::paper_ev();
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let dx = 0.1;
        let n = 100;
        let right: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let left: Vec<f64> = (0..n).map(|i| -(i as f64)).collect();
        let p = Profile::two_track(dx, right, left).unwrap();
        let s = RoadSampler::new(&model, &p, false).unwrap();
        assert!((s.wheelbase_m() - car.wheelbase_m()).abs() < 1e-12);
        let mut u = [0.0; 4];
        s.inputs_at(5.05, &mut u);
        // FR, FL at 5.05 m = sample 50.5; RR, RL at 1.95 m = sample 19.5.
        let expect = [50.5, -50.5, 19.5, -19.5];
        for (a, b) in u.iter().zip(expect) {
            assert!((a - b).abs() < 1e-9, "{u:?}");
        }
        s.inputs_at(1.0, &mut u);
        assert_eq!((u[2], u[3]), (0.0, 0.0), "flat lead-in");
        let w = RoadSampler::new(&model, &p, true).unwrap();
        // Period 10 m: the rear at 1.0 − 3.1 = −2.1 m reads 7.9 m = sample 79.
        w.inputs_at(1.0, &mut u);
        assert!(
            (u[2] - 79.0).abs() < 1e-9 && (u[3] + 79.0).abs() < 1e-9,
            "{u:?}"
        );
        // Between the last sample and the first one again.
        assert!((w.elevation(Track::Right, 9.95) - 49.5).abs() < 1e-9);
    }
}
