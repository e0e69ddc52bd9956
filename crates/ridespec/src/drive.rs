//! Driving the model over a two-track profile at a constant or changing speed (the time-domain
//! capability of issue 6), built on the exact simulator of [`crate::time`].
//!
//! # Kinematics
//!
//! `x(t)` is the position of the **front axle** along the profile, measured from the profile's
//! first sample; the vehicle starts with its front axle there, `x(0) = 0`. Every road input of
//! the [`LinearModel`] carries its longitudinal position `x_m` from the body CG
//! ([`crate::model::RoadInput`]); with `x_f` the foremost of them, input `i` is at
//! `x(t) − (x_f − x_i)` — for the full car the front wheels at `x(t)` and the rear wheels at
//! `x(t) − L`, `L = a + b`. No input is special-cased.
//!
//! `x(t) = ∫ v dt` is integrated exactly for each [`SpeedProfile`]:
//! - constant: `x = v·t`;
//! - speed against time, linear between rows: `x` is quadratic on each segment;
//! - speed against distance, linear between rows: `dx/dt = v(x)` with `v` linear in `x` gives
//!   `v(t) = v_i·e^{g τ}`, `x = x_i + v_i (e^{g τ} − 1)/g` on each segment (`g = dv/dx`).
//!
//! Before the first row and after the last one the end speeds are held.
//!
//! # Road
//!
//! [`RoadSampler`] interpolates each track linearly at each input's position. Where an input's
//! position falls before the profile's first sample (the rear wheels during the first `L` of a
//! measured profile) it reads the first sample: the car starts on a flat lead-in at the
//! profile's starting elevation. A *periodic* profile (a synthesised one, whose period is its
//! `N·dx`) wraps around instead, so the rear wheels see the road that precedes the start and a
//! run may be longer than one period.
//!
//! # Accuracy of the first-order hold
//!
//! At a constant speed with a step that divides `dx/v` ([`crate::time::default_step`]) every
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

use crate::conventions::Track;
use crate::error::{self, Error, Result};
use crate::model::{LinearModel, OutputRow};
use crate::road::Profile;
use crate::spectral::ResponseSweep;
use crate::time::Simulator;

/// The vehicle's speed over a run.
#[derive(Debug, Clone, PartialEq)]
pub enum SpeedProfile {
    /// A constant speed, m/s (> 0).
    Constant(f64),
    /// Speed against time: `time_s` strictly increasing (relative to the first row, which is
    /// the start of the run), `speed_mps ≥ 0`, linear in between, held after the last row.
    Time {
        /// Times, s.
        time_s: Vec<f64>,
        /// Speeds, m/s.
        speed_mps: Vec<f64>,
    },
    /// Speed against the front axle's distance along the profile: `distance_m` strictly
    /// increasing, `speed_mps ≥ 0`, linear in between, held outside.
    Distance {
        /// Distances, m.
        distance_m: Vec<f64>,
        /// Speeds, m/s.
        speed_mps: Vec<f64>,
    },
}

impl SpeedProfile {
    /// Reads a CSV speed profile with the header `time_s,speed_mps` or `distance_m,speed_mps`
    /// (then one row per point; blank lines and lines starting with `#` are skipped). Errors are
    /// [`Error::Parse`] with the 1-based line.
    pub fn parse_csv(text: &str) -> Result<SpeedProfile> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let Some((hl, header)) = lines.next() else {
            return Err(Error::parse(
                1,
                "empty file: expected the header `time_s,speed_mps` or `distance_m,speed_mps`",
            ));
        };
        let cols: Vec<String> = header
            .split(',')
            .map(|c| c.trim().trim_matches('"').to_ascii_lowercase())
            .collect();
        let by_time = match cols.iter().map(String::as_str).collect::<Vec<_>>()[..] {
            ["time_s", "speed_mps"] => true,
            ["distance_m", "speed_mps"] => false,
            _ => {
                return Err(Error::parse(
                    hl,
                    format!(
                        "the header must be `time_s,speed_mps` or `distance_m,speed_mps`, got `{header}`"
                    ),
                ))
            }
        };
        let axis = if by_time { "time_s" } else { "distance_m" };
        let (mut xs, mut vs) = (Vec::new(), Vec::new());
        let mut last_line = hl;
        for (ln, line) in lines {
            last_line = ln;
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() != 2 {
                return Err(Error::parse(
                    ln,
                    format!(
                        "expected 2 values ({axis},speed_mps), found {}",
                        fields.len()
                    ),
                ));
            }
            let x = error::parse_number(fields[0], ln, axis)?;
            let v = error::parse_number(fields[1], ln, "speed_mps")?;
            if v < 0.0 {
                return Err(Error::parse(
                    ln,
                    format!("speed_mps must not be negative, got {v} (the car drives forwards)"),
                ));
            }
            if let Some(&prev) = xs.last() {
                if x <= prev {
                    return Err(Error::parse(
                        ln,
                        format!("{axis} must increase strictly: {x} follows {prev}"),
                    ));
                }
            }
            xs.push(x);
            vs.push(v);
        }
        if xs.len() < 2 {
            return Err(Error::parse(
                last_line,
                format!("a speed profile needs at least 2 rows, found {}", xs.len()),
            ));
        }
        let p = if by_time {
            SpeedProfile::Time {
                time_s: xs,
                speed_mps: vs,
            }
        } else {
            SpeedProfile::Distance {
                distance_m: xs,
                speed_mps: vs,
            }
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks values and ordering.
    pub fn validate(&self) -> Result<()> {
        match self {
            SpeedProfile::Constant(v) => {
                error::positive("speed_mps", *v)?;
            }
            SpeedProfile::Time {
                time_s: x,
                speed_mps: v,
            }
            | SpeedProfile::Distance {
                distance_m: x,
                speed_mps: v,
            } => {
                if x.len() != v.len() || x.len() < 2 {
                    return Err(Error::invalid(
                        "speed_profile",
                        "needs at least 2 rows with one speed each",
                    ));
                }
                for (i, (&a, &s)) in x.iter().zip(v).enumerate() {
                    error::finite(&format!("speed_profile[{i}]"), a)?;
                    error::non_negative(&format!("speed_profile[{i}].speed_mps"), s)?;
                }
                if x.windows(2).any(|w| w[1] <= w[0]) {
                    return Err(Error::invalid(
                        "speed_profile",
                        "the abscissa must increase strictly",
                    ));
                }
                if v.iter().all(|&s| s == 0.0) {
                    return Err(Error::invalid(
                        "speed_profile",
                        "the speed is zero everywhere",
                    ));
                }
            }
        }
        Ok(())
    }

    /// The speeds the profile can take: (lowest, highest), m/s.
    pub fn speed_range(&self) -> (f64, f64) {
        match self {
            SpeedProfile::Constant(v) => (*v, *v),
            SpeedProfile::Time { speed_mps, .. } | SpeedProfile::Distance { speed_mps, .. } => (
                speed_mps.iter().copied().fold(f64::INFINITY, f64::min),
                speed_mps.iter().copied().fold(0.0, f64::max),
            ),
        }
    }

    /// The time the front axle needs to travel `distance_m` from the start, s.
    ///
    /// # Errors
    /// When the profile never gets there (its speed reaches zero before, or stays zero).
    pub fn time_to_distance(&self, distance_m: f64) -> Result<f64> {
        let d = error::non_negative("distance_m", distance_m)?;
        let never = |at: String| {
            Err(Error::invalid(
                "speed_profile",
                format!("the car never reaches {d} m: {at}"),
            ))
        };
        match self {
            SpeedProfile::Constant(v) => Ok(d / v),
            SpeedProfile::Time { time_s, speed_mps } => {
                let t0 = time_s[0];
                let mut x = 0.0;
                for i in 0..time_s.len() - 1 {
                    let (dt, v0, v1) = (time_s[i + 1] - time_s[i], speed_mps[i], speed_mps[i + 1]);
                    let seg = 0.5 * (v0 + v1) * dt;
                    if x + seg >= d {
                        // 0.5·a·τ² + v0·τ = d − x, a = (v1 − v0)/dt.
                        let a = (v1 - v0) / dt;
                        let rem = d - x;
                        let tau = if a.abs() < 1e-300 {
                            rem / v0
                        } else {
                            let disc = (v0 * v0 + 2.0 * a * rem).max(0.0);
                            2.0 * rem / (v0 + disc.sqrt())
                        };
                        return Ok(time_s[i] - t0 + tau.clamp(0.0, dt));
                    }
                    x += seg;
                }
                let v_end = speed_mps[speed_mps.len() - 1];
                if v_end > 0.0 {
                    Ok(time_s[time_s.len() - 1] - t0 + (d - x) / v_end)
                } else {
                    never(format!(
                        "the profile stops at {x} m (speed 0 from {} s on)",
                        time_s[time_s.len() - 1]
                    ))
                }
            }
            SpeedProfile::Distance { distance_m: xs, .. } => {
                let mut t = 0.0;
                let mut x = 0.0;
                let k = Kinematics::new(self);
                // Walk segment ends up to d.
                let mut targets: Vec<f64> =
                    xs.iter().copied().filter(|&p| p > 0.0 && p < d).collect();
                targets.push(d);
                for target in targets {
                    let v = k.speed_at_distance(x);
                    if v <= 0.0 {
                        return never(format!("the speed is 0 at {x} m"));
                    }
                    let v_target = k.speed_at_distance(target);
                    if v_target <= 0.0 {
                        return never(format!("the speed falls to 0 at {target} m"));
                    }
                    t += segment_time(x, target, v, v_target);
                    x = target;
                }
                Ok(t)
            }
        }
    }

    /// The position, speed and time of the front axle at each step `k·h`, from the start.
    pub fn kinematics(&self) -> Kinematics<'_> {
        Kinematics::new(self)
    }
}

/// Time to go from `x0` to `x1` on one linear piece of `v(x)` with end speeds `v0`, `v1`.
fn segment_time(x0: f64, x1: f64, v0: f64, v1: f64) -> f64 {
    let dx = x1 - x0;
    if dx <= 0.0 {
        return 0.0;
    }
    let g = (v1 - v0) / dx;
    if (g * dx).abs() < 1e-12 * v0.max(v1) {
        dx / v0
    } else {
        (v1 / v0).ln() / g
    }
}

/// Front-axle kinematics of a [`SpeedProfile`], advanced in time steps (exact integration).
#[derive(Debug, Clone)]
pub struct Kinematics<'a> {
    profile: &'a SpeedProfile,
    /// Time from the start, s.
    t: f64,
    /// Front-axle distance, m.
    x: f64,
    /// Segment index.
    seg: usize,
    /// For a time profile: the distance at each row.
    row_distance: Vec<f64>,
}

impl<'a> Kinematics<'a> {
    fn new(profile: &'a SpeedProfile) -> Self {
        let row_distance = match profile {
            SpeedProfile::Time { time_s, speed_mps } => {
                let mut d = vec![0.0; time_s.len()];
                for i in 1..time_s.len() {
                    d[i] = d[i - 1]
                        + 0.5 * (speed_mps[i] + speed_mps[i - 1]) * (time_s[i] - time_s[i - 1]);
                }
                d
            }
            _ => Vec::new(),
        };
        Kinematics {
            profile,
            t: 0.0,
            x: 0.0,
            seg: 0,
            row_distance,
        }
    }

    fn reset(&mut self) {
        self.t = 0.0;
        self.x = 0.0;
        self.seg = 0;
    }

    /// Time from the start, s.
    pub fn time_s(&self) -> f64 {
        self.t
    }

    /// Front-axle distance from the profile start, m.
    pub fn distance_m(&self) -> f64 {
        self.x
    }

    /// Speed now, m/s.
    pub fn speed_mps(&self) -> f64 {
        match self.profile {
            SpeedProfile::Constant(v) => *v,
            SpeedProfile::Time { time_s, speed_mps } => {
                interp(time_s, speed_mps, time_s[0] + self.t)
            }
            SpeedProfile::Distance { .. } => self.speed_at_distance(self.x),
        }
    }

    fn speed_at_distance(&self, x: f64) -> f64 {
        match self.profile {
            SpeedProfile::Distance {
                distance_m,
                speed_mps,
            } => interp(distance_m, speed_mps, x),
            _ => self.speed_mps(),
        }
    }

    /// Sets the time to `t_s` (≥ the current time) and moves the axle accordingly.
    pub fn advance_to(&mut self, t_s: f64) {
        let dt = t_s - self.t;
        if dt <= 0.0 {
            return;
        }
        match self.profile {
            SpeedProfile::Constant(v) => {
                self.x = v * t_s;
            }
            SpeedProfile::Time { time_s, speed_mps } => {
                let ta = time_s[0] + t_s;
                let n = time_s.len();
                while self.seg + 1 < n && time_s[self.seg + 1] <= ta {
                    self.seg += 1;
                }
                let i = self.seg;
                self.x = if i + 1 >= n {
                    self.row_distance[n - 1] + speed_mps[n - 1] * (ta - time_s[n - 1])
                } else {
                    let tau = ta - time_s[i];
                    let a = (speed_mps[i + 1] - speed_mps[i]) / (time_s[i + 1] - time_s[i]);
                    self.row_distance[i] + speed_mps[i] * tau + 0.5 * a * tau * tau
                };
            }
            SpeedProfile::Distance { distance_m: xs, .. } => {
                let mut rem = dt;
                let n = xs.len();
                // Find the piece the axle is on: before the first row, between rows, after.
                for _ in 0..(2 * n + 4) {
                    let v = self.speed_at_distance(self.x);
                    if v <= 0.0 || rem <= 0.0 {
                        break;
                    }
                    // The end of the current linear piece of v(x).
                    let next = xs
                        .iter()
                        .copied()
                        .find(|&p| p > self.x + 1e-12 * p.abs().max(1.0));
                    match next {
                        None => {
                            self.x += v * rem;
                            rem = 0.0;
                        }
                        Some(end) => {
                            let v_end = self.speed_at_distance(end);
                            let before_first = self.x < xs[0];
                            let g = if before_first {
                                0.0
                            } else {
                                (v_end - v) / (end - self.x)
                            };
                            let tau_end = if g == 0.0 || (g * (end - self.x)).abs() < 1e-12 * v {
                                (end - self.x) / v
                            } else if v_end <= 0.0 {
                                f64::INFINITY
                            } else {
                                (v_end / v).ln() / g
                            };
                            if rem < tau_end {
                                if g == 0.0 || (g * (end - self.x)).abs() < 1e-12 * v {
                                    self.x += v * rem;
                                } else {
                                    self.x += v * (g * rem).exp_m1() / g;
                                }
                                self.x = self.x.min(end);
                                rem = 0.0;
                            } else {
                                self.x = end;
                                rem -= tau_end;
                            }
                        }
                    }
                }
            }
        }
        self.t = t_s;
    }
}

/// Linear interpolation with the end values held outside.
fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let i = xs.partition_point(|&p| p <= x).saturating_sub(1).min(n - 2);
    let w = (x - xs[i]) / (xs[i + 1] - xs[i]);
    ys[i] + w * (ys[i + 1] - ys[i])
}

/// Reads the road under each model input from a two-track profile (module docs).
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

/// Running statistics of each output over a whole run: mean, RMS about static equilibrium,
/// standard deviation about the mean, peak |y|, crest factor and vibration dose value.
#[derive(Debug, Clone)]
pub struct TimeStats {
    h: f64,
    n: u64,
    sum: Vec<f64>,
    sum2: Vec<f64>,
    sum4: Vec<f64>,
    peak: Vec<f64>,
}

/// The statistics of one output over a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuantityTimeStats {
    /// Time mean.
    pub mean: f64,
    /// RMS about static equilibrium, `√(mean y²)`.
    pub rms: f64,
    /// Standard deviation about the time mean.
    pub std: f64,
    /// Largest |y|.
    pub peak: f64,
    /// `peak / rms`.
    pub crest_factor: f64,
    /// Vibration dose value `(∫ y⁴ dt)^{1/4}` (unweighted; for an acceleration in m/s^1.75).
    pub vdv: f64,
}

impl TimeStats {
    /// Statistics of `r` outputs sampled every `h_s` seconds.
    pub fn new(r: usize, h_s: f64) -> Self {
        TimeStats {
            h: h_s,
            n: 0,
            sum: vec![0.0; r],
            sum2: vec![0.0; r],
            sum4: vec![0.0; r],
            peak: vec![0.0; r],
        }
    }

    /// Adds one sample of every output.
    pub fn push(&mut self, y: &[f64]) {
        self.n += 1;
        for (i, &v) in y.iter().enumerate().take(self.sum.len()) {
            let v2 = v * v;
            self.sum[i] += v;
            self.sum2[i] += v2;
            self.sum4[i] += v2 * v2;
            self.peak[i] = self.peak[i].max(v.abs());
        }
    }

    /// Number of samples so far.
    pub fn samples(&self) -> u64 {
        self.n
    }

    /// The statistics of every output.
    pub fn finish(&self) -> Vec<QuantityTimeStats> {
        let n = self.n.max(1) as f64;
        (0..self.sum.len())
            .map(|i| {
                let mean = self.sum[i] / n;
                let ms = self.sum2[i] / n;
                let rms = ms.sqrt();
                QuantityTimeStats {
                    mean,
                    rms,
                    std: (ms - mean * mean).max(0.0).sqrt(),
                    peak: self.peak[i],
                    crest_factor: if rms > 0.0 { self.peak[i] / rms } else { 0.0 },
                    vdv: (self.sum4[i] * self.h).powf(0.25),
                }
            })
            .collect()
    }
}

/// The RMS of each output over a sliding window, updated once per block: the window is
/// `blocks` blocks of `block_len` samples, its mean square the mean of the blocks' (summed
/// afresh each time, so nothing drifts). Memory: `blocks × r` values, whatever the run.
#[derive(Debug, Clone)]
pub struct RunningRms {
    block_len: usize,
    blocks: usize,
    r: usize,
    ring: Vec<f64>,
    current: Vec<f64>,
    in_block: usize,
    done_blocks: usize,
    just_completed: bool,
}

impl RunningRms {
    /// A window of `blocks × block_len` samples of `r` outputs.
    pub fn new(r: usize, block_len: usize, blocks: usize) -> Result<Self> {
        if block_len == 0 || blocks == 0 {
            return Err(Error::invalid(
                "window_s",
                "the running-RMS window needs at least one block of one sample",
            ));
        }
        Ok(RunningRms {
            block_len,
            blocks,
            r,
            ring: vec![0.0; r * blocks],
            current: vec![0.0; r],
            in_block: 0,
            done_blocks: 0,
            just_completed: false,
        })
    }

    /// Samples per window.
    pub fn window_len(&self) -> usize {
        self.block_len * self.blocks
    }

    /// Whether the last [`RunningRms::push`] completed a block.
    pub fn block_done(&self) -> bool {
        self.just_completed
    }

    /// Adds one sample; when it completes a block and the window is full, returns the RMS of
    /// every output over the window that ends with it.
    pub fn push(&mut self, y: &[f64]) -> Option<Vec<f64>> {
        for (c, &v) in self.current.iter_mut().zip(y) {
            *c += v * v;
        }
        self.in_block += 1;
        self.just_completed = self.in_block == self.block_len;
        if !self.just_completed {
            return None;
        }
        let slot = self.done_blocks % self.blocks;
        self.ring[slot * self.r..(slot + 1) * self.r].copy_from_slice(&self.current);
        self.current.iter_mut().for_each(|c| *c = 0.0);
        self.in_block = 0;
        self.done_blocks += 1;
        if self.done_blocks < self.blocks {
            return None;
        }
        let n = self.window_len() as f64;
        Some(
            (0..self.r)
                .map(|i| {
                    let s: f64 = (0..self.blocks).map(|b| self.ring[b * self.r + i]).sum();
                    (s / n).sqrt()
                })
                .collect(),
        )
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
    let grid = crate::frf::GridSpec::default().build()?;
    let sweep = ResponseSweep::new(
        &model,
        formulation,
        road,
        &grid,
        speeds_mps,
        &quantities,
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
        let lo = error::positive("speed_mps", lo)?;
        let hi = error::positive("speed_mps", hi)?;
        let speeds: Vec<f64> = if hi <= lo || n < 2 {
            vec![lo]
        } else {
            (0..n)
                .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
                .collect()
        };
        let rms = spectral_rms(car, formulation, road, points, &speeds)?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Formulation, FullCar};

    /// The block-wise running RMS against a brute-force mean over the last `blocks·block_len`
    /// samples; relative tolerance 1e-12.
    #[test]
    fn running_rms_matches_brute_force_window() {
        let (block, blocks) = (7, 5);
        let mut r = RunningRms::new(2, block, blocks).unwrap();
        let y: Vec<[f64; 2]> = (0..400)
            .map(|k| {
                let t = k as f64;
                [(0.37 * t).sin() + 0.1, (0.05 * t).cos() * t]
            })
            .collect();
        let mut seen = 0;
        for (k, s) in y.iter().enumerate() {
            if let Some(rms) = r.push(s) {
                seen += 1;
                assert!(r.block_done());
                assert_eq!((k + 1) % block, 0);
                let w = &y[k + 1 - block * blocks..=k];
                for i in 0..2 {
                    let ms: f64 = w.iter().map(|v| v[i] * v[i]).sum::<f64>() / w.len() as f64;
                    assert!((rms[i] - ms.sqrt()).abs() <= 1e-12 * ms.sqrt(), "{k} {i}");
                }
            }
        }
        assert_eq!(seen, 400 / block - blocks + 1);
        assert!(RunningRms::new(1, 0, 3).is_err());
    }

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
