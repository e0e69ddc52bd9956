//! Driving the model over a two-track profile at a constant or changing speed, built on the
//! exact simulator ([`super::Simulator`]), the speed profile's kinematics ([`super::Kinematics`])
//! and the road sampler ([`super::RoadSampler`]).
//!
//! # Accuracy of the first-order hold
//!
//! At a constant speed with a step that divides `dx/v` ([`super::default_step`]) every
//! road sample falls on a step and the linearly interpolated road is exactly piecewise linear
//! in time: the simulation is exact. At a changing speed with a constant step, the road between
//! two steps is no longer linear in time (its samples are passed at uneven times); the hold
//! then replaces it by its chord over each step, an error of second order in `h`
//! (`≈ h²/8 · |d²u/dt²|` on the input).
//!
//! # Initial state
//!
//! [`Drive::run`] puts the model at static equilibrium plus the quasi-static response
//! `K⁻¹ F_k u(0)` to the first input sample, at rest ([`Simulator::set_initial_quasi_static`]):
//! a car placed gently on the road where it starts, so the first seconds carry no transient from
//! dropping it onto the road.

use super::{Kinematics, RoadSampler, Simulator, SpeedProfile};
use crate::error::{self, Error, Result};
use crate::model::{LinearModel, OutputRow};
use crate::spectral::ResponseSweep;

/// One step of a [`Drive`]: where the car is and what it does.
#[derive(Debug)]
pub struct DriveStep<'s> {
    /// Step number, 0 for the initial state.
    pub index: u64,
    /// Time from the start, s.
    pub time_s: f64,
    /// Front-axle distance from the profile start, m.
    pub distance_m: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Road inputs, m (model input order).
    pub inputs_m: &'s [f64],
    /// Outputs, in the order of the output rows, about static equilibrium.
    pub outputs: &'s [f64],
}

/// How long a [`Drive`] runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// For a duration, s.
    Duration(f64),
    /// Until the front axle has travelled this far, m.
    Distance(f64),
}

/// A run of the model over a road at a speed profile: kinematics, road sampling and the exact
/// simulator, one step at a time, with nothing stored (memory does not grow with the run).
#[derive(Debug)]
pub struct Drive<'a> {
    sim: Simulator,
    road: RoadSampler<'a>,
    kin: Kinematics<'a>,
    steps: u64,
    u: Vec<f64>,
    y: Vec<f64>,
}

impl<'a> Drive<'a> {
    /// Prepares a run with step `h_s`; `stop` is checked against the road and the speed profile
    /// (the profile must cover the distance, the speed profile must get there).
    ///
    /// # Errors
    /// When the speed profile is invalid or never covers the distance, `h_s` or the stop is not
    /// positive, the run would outgrow the road, or the model cannot be discretised
    /// ([`Simulator::new`]).
    pub fn new(
        model: &LinearModel,
        outputs: &[OutputRow],
        road: RoadSampler<'a>,
        speed: &'a SpeedProfile,
        h_s: f64,
        stop: Stop,
    ) -> Result<Self> {
        speed.validate()?;
        let h = error::positive("time_step_s", h_s)?;
        let duration = match stop {
            Stop::Duration(t) => error::positive("duration_s", t)?,
            Stop::Distance(d) => speed.time_to_distance(error::positive("distance_m", d)?)?,
        };
        let steps = (duration / h - 1e-9).ceil().max(1.0);
        if steps > 1e13 {
            return Err(Error::invalid(
                "time_step_s",
                format!("{steps:e} steps of {h} s is more than a run can take"),
            ));
        }
        let steps = steps as u64;
        // The distance the run reaches must be on the road. The last step may end up to one
        // step past the requested end (the step count is rounded up); past the profile's end
        // a non-periodic road reads its last elevation.
        let mut k = speed.kinematics();
        k.advance_to(duration);
        let reach = k.distance_m();
        if reach > road.max_distance_m() * (1.0 + 1e-12) + 1e-9 {
            return Err(Error::invalid(
                "road",
                format!(
                    "the profile is {:.3} m long but the run takes the front axle to {reach:.3} m",
                    road.max_distance_m()
                ),
            ));
        }
        let sim = Simulator::new(model, h, outputs)?;
        let m = model.n_inputs();
        Ok(Drive {
            sim,
            road,
            kin: speed.kinematics(),
            steps,
            u: vec![0.0; m],
            y: vec![0.0; outputs.len()],
        })
    }

    /// Number of steps the run takes (samples written: this plus the initial one).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The step, s.
    pub fn step_size(&self) -> f64 {
        self.sim.step_size()
    }

    /// Runs from the initial state (quasi-static on the first input) to the end, calling `each`
    /// at every sample, the initial one included. `each` returns `false` to stop early. Each
    /// call starts the run afresh.
    ///
    /// # Errors
    /// When the stiffness matrix is singular (no quasi-static initial state exists).
    pub fn run<F>(&mut self, mut each: F) -> Result<()>
    where
        F: FnMut(&DriveStep<'_>) -> bool,
    {
        let h = self.sim.step_size();
        self.kin.reset();
        self.road.inputs_at(self.kin.distance_m(), &mut self.u);
        self.sim.set_initial_quasi_static(&self.u)?;
        self.sim.outputs(&mut self.y)?;
        let go = each(&DriveStep {
            index: 0,
            time_s: 0.0,
            distance_m: self.kin.distance_m(),
            speed_mps: self.kin.speed_mps(),
            inputs_m: &self.u,
            outputs: &self.y,
        });
        if !go {
            return Ok(());
        }
        for k in 1..=self.steps {
            let t = k as f64 * h;
            self.kin.advance_to(t);
            let x = self.kin.distance_m();
            self.road.inputs_at(x, &mut self.u);
            self.sim.step(&self.u, &mut self.y)?;
            let go = each(&DriveStep {
                index: k,
                time_s: t,
                distance_m: x,
                speed_mps: self.kin.speed_mps(),
                inputs_m: &self.u,
                outputs: &self.y,
            });
            if !go {
                break;
            }
        }
        Ok(())
    }
}

/// Spectral RMS of every catalogue quantity (`crate::model::full_car::outputs::catalogue` with
/// `points`, in its order) at several speeds, `result[speed][quantity]`, on the default study
/// grid through [`crate::spectral::ResponseSweep`] (the same arithmetic as `ridespec study`).
pub fn spectral_rms(
    car: &crate::model::FullCar,
    formulation: crate::model::Formulation,
    road: &crate::road::RoadSpectrum,
    points: &[crate::model::full_car::outputs::BodyPoint],
    speeds_mps: &[f64],
) -> Result<Vec<Vec<f64>>> {
    let model = car.linear_model(formulation)?;
    let static_q = crate::statics::static_equilibrium(&model)?;
    let quantities = crate::model::full_car::outputs::catalogue(car, &static_q, points);
    spectral_rms_of(&model, formulation, road, &quantities, speeds_mps)
}

/// [`spectral_rms`] of any model and quantities (a quarter car, a half car, a general model):
/// `result[speed][quantity]` on the default study grid.
pub fn spectral_rms_of(
    model: &crate::model::LinearModel,
    formulation: crate::model::Formulation,
    road: &crate::road::RoadSpectrum,
    quantities: &[crate::model::OutputRow],
    speeds_mps: &[f64],
) -> Result<Vec<Vec<f64>>> {
    let grid = crate::frf::GridSpec::default().build()?;
    let sweep = ResponseSweep::new(
        model,
        formulation,
        road,
        &grid,
        speeds_mps,
        quantities,
        None,
    )?;
    Ok(sweep.rms())
}

/// Mean squares tabulated against speed, interpolated linearly (the quasi-stationary estimate
/// at an instantaneous speed).
#[derive(Debug, Clone)]
pub struct QuasiStationary {
    speeds: Vec<f64>,
    /// `[speed][quantity]` mean squares.
    ms: Vec<Vec<f64>>,
}

impl QuasiStationary {
    /// The spectral RMS of every catalogue quantity on `n` speeds evenly spaced over
    /// `[lo, hi]` (a single speed when they are equal).
    pub fn new(
        car: &crate::model::FullCar,
        formulation: crate::model::Formulation,
        road: &crate::road::RoadSpectrum,
        points: &[crate::model::full_car::outputs::BodyPoint],
        (lo, hi): (f64, f64),
        n: usize,
    ) -> Result<Self> {
        let model = car.linear_model(formulation)?;
        let static_q = crate::statics::static_equilibrium(&model)?;
        let quantities = crate::model::full_car::outputs::catalogue(car, &static_q, points);
        Self::of(&model, formulation, road, &quantities, (lo, hi), n)
    }

    /// [`QuasiStationary::new`] of any model and quantities.
    pub fn of(
        model: &crate::model::LinearModel,
        formulation: crate::model::Formulation,
        road: &crate::road::RoadSpectrum,
        quantities: &[crate::model::OutputRow],
        (lo, hi): (f64, f64),
        n: usize,
    ) -> Result<Self> {
        let lo = error::positive("speed_mps", lo)?;
        let hi = error::positive("speed_mps", hi)?;
        let speeds: Vec<f64> = if hi <= lo || n < 2 {
            vec![lo]
        } else {
            (0..n)
                .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
                .collect()
        };
        let rms = spectral_rms_of(model, formulation, road, quantities, &speeds)?;
        let ms = rms
            .into_iter()
            .map(|row| row.into_iter().map(|r| r * r).collect())
            .collect();
        Ok(QuasiStationary { speeds, ms })
    }

    /// The tabulated speed range, m/s.
    pub fn range(&self) -> (f64, f64) {
        (self.speeds[0], self.speeds[self.speeds.len() - 1])
    }

    /// The estimated RMS of every quantity at speed `v`; `None` outside the tabulated range.
    pub fn rms_at(&self, v: f64) -> Option<Vec<f64>> {
        let (lo, hi) = self.range();
        let tol = 1e-9 * hi;
        if !(v >= lo - tol && v <= hi + tol) {
            return None;
        }
        let n = self.speeds.len();
        if n == 1 {
            return Some(self.ms[0].iter().map(|m| m.sqrt()).collect());
        }
        let i = self
            .speeds
            .partition_point(|&s| s <= v)
            .saturating_sub(1)
            .min(n - 2);
        let w = ((v - self.speeds[i]) / (self.speeds[i + 1] - self.speeds[i])).clamp(0.0, 1.0);
        Some(
            self.ms[i]
                .iter()
                .zip(&self.ms[i + 1])
                .map(|(a, b)| (a + w * (b - a)).max(0.0).sqrt())
                .collect(),
        )
    }
}
