//! The vehicle's speed over a run and the front axle's exact position in time.
//!
//! `x(t)` is the position of the **front axle** along the profile, measured from the profile's
//! first sample; the vehicle starts with its front axle there, `x(0) = 0`. Every road input of
//! the [`crate::model::LinearModel`] carries its longitudinal position `x_m` from the body CG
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

use crate::error::{self, Error, Result};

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
    /// (then one row per point; blank lines and lines starting with `#` are skipped).
    ///
    /// # Errors
    /// [`Error::Parse`] with the 1-based line for a malformed file or an invalid value;
    /// [`Error::InvalidParameter`] when the profile as a whole fails [`SpeedProfile::validate`].
    pub fn parse_csv(text: &str) -> Result<SpeedProfile> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l))
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let Some((hl, header)) = lines.next() else {
            return Err(Error::parse_at(
                1,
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
                return Err(Error::parse_at(
                    hl,
                    error::column_of(header, header.trim_start()),
                    format!(
                        "the header must be `time_s,speed_mps` or `distance_m,speed_mps`, got `{}`",
                        error::shorten(header.trim())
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
            let at = |f: &str| error::column_of(line, f);
            if fields.len() != 2 {
                return Err(Error::parse_at(
                    ln,
                    fields.get(2).map_or(line.chars().count() + 1, |f| at(f)),
                    format!(
                        "expected 2 values ({axis},speed_mps), found {}",
                        fields.len()
                    ),
                ));
            }
            let x = error::parse_number_at(fields[0], ln, at(fields[0]), axis)?;
            let v = error::parse_number_at(fields[1], ln, at(fields[1]), "speed_mps")?;
            if v < 0.0 {
                return Err(Error::parse_at(
                    ln,
                    at(fields[1]),
                    format!("speed_mps must not be negative, got {v} (the car drives forwards)"),
                ));
            }
            if let Some(&prev) = xs.last() {
                if x <= prev {
                    return Err(Error::parse_at(
                        ln,
                        at(fields[0]),
                        format!("{axis} must increase strictly: {x} follows {prev}"),
                    ));
                }
            }
            xs.push(x);
            vs.push(v);
        }
        if xs.len() < 2 {
            return Err(Error::parse_at(
                last_line + 1,
                1,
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
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-positive constant speed, fewer than 2 rows, a
    /// non-finite or negative value, an abscissa that does not increase or a speed zero
    /// everywhere.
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

    /// Back to the start of the run.
    pub(super) fn reset(&mut self) {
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
