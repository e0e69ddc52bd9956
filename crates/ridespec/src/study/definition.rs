//! What a study is: the vehicle, the battery cases, the speeds, the road, the grid and the
//! index sets, with the paper's defaults and the checks that name study-file keys.

use super::index::Aggregation;
use super::vehicle::FamilyVehicle;
use crate::comfort::{self, Axis, Location};
use crate::error::{self, Error, Result};
use crate::frf::GridSpec;
use crate::model::full_car::outputs::{self, BodyPoint};
use crate::model::{Formulation, FullCar, OutputRow};
use crate::road::RoadSpectrum;
use crate::statics::static_equilibrium;

/// One battery position.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a battery case: a `[[cases]]` table with `e_m`, `f_m` and an optional `name`",
    deny_unknown_fields
)]
pub struct Case {
    /// A description ("front right").
    #[serde(default)]
    pub name: String,
    /// Battery longitudinal offset e, m (forward positive).
    pub e_m: f64,
    /// Battery lateral offset f, m (left positive).
    pub f_m: f64,
}

/// A complete study: one vehicle, battery cases, a speed sweep and a road.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// A name for reports.
    pub name: String,
    /// The vehicle; each case moves its battery.
    pub vehicle: FullCar,
    /// The battery cases, in order (case numbers are 1-based positions in this list).
    pub cases: Vec<Case>,
    /// The speeds of the sweep, m/s.
    pub speeds_mps: Vec<f64>,
    /// Speeds at which response PSDs are reported, m/s (each must be in the sweep).
    pub report_speeds_mps: Vec<f64>,
    /// Optional speed-distribution weights, one per speed, for the weighted mean.
    pub speed_weights: Option<Vec<f64>>,
    /// The road.
    pub road: RoadSpectrum,
    /// The frequency grid.
    pub grid: GridSpec,
    /// Integration band for RMS, Hz; `None` integrates over the whole grid.
    pub integration_band_hz: Option<(f64, f64)>,
    /// Which equations to use.
    pub formulation: Formulation,
    /// The aggregation that defines the headline index and rank.
    pub aggregation: Aggregation,
    /// Quantities to compute besides those of the index sets, by stable name (see
    /// [`outputs::catalogue`]); `None` computes every standard quantity.
    pub outputs: Option<Vec<String>>,
    /// Body points whose vertical motion is reported besides the battery CG.
    pub points: Vec<BodyPoint>,
    /// The compound vibration indices to compute; the first is the headline.
    pub index_sets: Vec<IndexSet>,
    /// Whether battery positions outside the body footprint (beyond the axles or the wheel
    /// tracks: `e > a`, `e < −b`, `f > d`, `f < −c`) are allowed; [`Study::validate`] refuses
    /// them otherwise.
    pub allow_outside_footprint: bool,
    /// A quarter car, a half car or a general model in place of the full car
    /// (docs/models.md#studies): when given, it is the study's vehicle and [`Study::vehicle`]
    /// is not used (but for its track width, the model's when it resolves a study file, for the
    /// road's coherence); each case moves the half car's battery or the general model's named
    /// payload.
    pub family: Option<FamilyVehicle>,
}

/// A named set of quantities over which a compound vibration index is computed.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "an index set: an `[[index.sets]]` table with `name` and `quantities`",
    deny_unknown_fields
)]
pub struct IndexSet {
    /// Name used in files (`paper`, `battery-comfort`).
    pub name: String,
    /// Quantity names.
    pub quantities: Vec<String>,
}

/// The paper's index: heave, roll and pitch displacement (Fig. 10).
pub fn paper_index() -> IndexSet {
    IndexSet {
        name: "paper".into(),
        quantities: vec!["heave_m".into(), "roll_rad".into(), "pitch_rad".into()],
    }
}

/// The battery and comfort index: acceleration at the battery CG and at the driver seat.
pub fn battery_comfort_index() -> IndexSet {
    IndexSet {
        name: "battery-comfort".into(),
        quantities: vec!["battery_acc_m_s2".into(), "seat_acc_m_s2".into()],
    }
}

/// The battery and comfort index of `car`'s model: [`battery_comfort_index`], with the pack's
/// own acceleration `pack_acc_m_s2` for a mounted battery and the seat mass's
/// `seat_mass_acc_m_s2` for a car with a seat (what the pack and the occupant feel).
pub fn battery_comfort_index_for(car: &FullCar) -> IndexSet {
    let mut set = battery_comfort_index();
    for q in &mut set.quantities {
        if q == "battery_acc_m_s2" && car.battery_mounts.is_some() {
            *q = "pack_acc_m_s2".into();
        }
        if q == "seat_acc_m_s2" && car.seat.is_some() {
            *q = "seat_mass_acc_m_s2".into();
        }
    }
    set
}

/// The paper's nine battery cases (Table 1).
pub fn paper_cases() -> Vec<Case> {
    [
        ("at car CG (concentric)", 0.0, 0.0),
        ("front right", 0.3, -0.2),
        ("front left", 0.3, 0.2),
        ("rear right", -0.3, -0.2),
        ("rear left", -0.3, 0.2),
        ("front centre, away from CG", 0.6, 0.0),
        ("front centre, close to CG", 0.3, 0.0),
        ("rear centre, close to CG", -0.3, 0.0),
        ("rear centre, away from CG", -0.6, 0.0),
    ]
    .iter()
    .map(|&(name, e, f)| Case {
        name: name.into(),
        e_m: e,
        f_m: f,
    })
    .collect()
}

/// The default report speeds, m/s.
pub const DEFAULT_REPORT_SPEEDS_MPS: [f64; 5] = [3.0, 10.0, 18.0, 27.0, 40.0];

impl Study {
    /// The paper's study (docs/conventions.md#paper-study) on the embedded default road:
    /// `paper-ev`, nine cases, 1…46 m/s, ISO 8608 class A with isotropic coherence, 2048
    /// log-spaced points 0.01–200 Hz.
    pub fn paper() -> Self {
        let vehicle = FullCar::paper_ev();
        let road = RoadSpectrum::paper_default(vehicle.track_width_m())
            .expect("the embedded default road is valid");
        Study {
            name: "paper".into(),
            vehicle,
            cases: paper_cases(),
            speeds_mps: (1..=46).map(f64::from).collect(),
            report_speeds_mps: DEFAULT_REPORT_SPEEDS_MPS.to_vec(),
            speed_weights: None,
            road,
            grid: GridSpec::default(),
            integration_band_hz: None,
            formulation: Formulation::Consistent,
            aggregation: Aggregation::Mean,
            outputs: Some(Vec::new()),
            points: vec![outputs::default_seat()],
            index_sets: vec![paper_index(), battery_comfort_index()],
            allow_outside_footprint: false,
            family: None,
        }
    }

    /// The quantities the study reports for one case (the battery point moves with the case,
    /// and load ratios use the case's static tyre loads), in catalogue order.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`outputs[i]`) for a name in [`Study::outputs`] that is not in
    /// the catalogue.
    pub fn quantities(&self, car: &FullCar, static_q: &[f64]) -> Result<Vec<OutputRow>> {
        self.select_quantities(outputs::catalogue(car, static_q, &self.points))
    }

    /// The quantities of `all` that the study reports: those of [`Study::outputs`] and of the
    /// index sets, or every one when `outputs` is `None`.
    pub(crate) fn select_quantities(&self, all: Vec<OutputRow>) -> Result<Vec<OutputRow>> {
        match &self.outputs {
            None => Ok(all),
            Some(names) => {
                for (i, n) in names.iter().enumerate() {
                    if !all.iter().any(|q| &q.name == n) {
                        let known: Vec<&str> = all.iter().map(|q| q.name.as_str()).collect();
                        return Err(Error::invalid(
                            format!("outputs[{i}]"),
                            format!("unknown quantity `{n}`; known: {}", known.join(", ")),
                        ));
                    }
                }
                let mut wanted: Vec<&str> = names.iter().map(String::as_str).collect();
                for set in &self.index_sets {
                    wanted.extend(set.quantities.iter().map(String::as_str));
                }
                Ok(all
                    .into_iter()
                    .filter(|q| wanted.contains(&q.name.as_str()))
                    .collect())
            }
        }
    }

    /// The quantities the study reports, for its vehicle as given (names and units are the same
    /// for every case).
    ///
    /// # Errors
    ///
    /// The vehicle's ([`FullCar::linear_model`], a singular stiffness in the static
    /// equilibrium) and those of [`Study::quantities`].
    pub fn reference_quantities(&self) -> Result<Vec<OutputRow>> {
        if let Some(f) = &self.family {
            return self.select_quantities(f.quantities(&f.model)?);
        }
        let model = self.vehicle.linear_model(self.formulation)?;
        let q = static_equilibrium(&model)?;
        self.quantities(&self.vehicle, &q)
    }

    /// The names of the quantities the study reports, in order.
    ///
    /// # Errors
    ///
    /// As [`Study::reference_quantities`].
    pub fn quantity_names(&self) -> Result<Vec<String>> {
        Ok(self
            .reference_quantities()?
            .into_iter()
            .map(|r| r.name)
            .collect())
    }

    /// Checks the study.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the study-file key (`vehicle.…`, `cases[i].e_m`,
    /// `speeds.list_mps[i]`, `speeds.report_mps[i]`, `index.speed_weights`, `points[i].…`,
    /// `index.sets[i].…`, `road.…`, `grid.…`, `integration.band_hz`) of the first value that is
    /// not usable: an empty or non-positive speed list, a report speed outside the sweep, bad
    /// speed weights, an unknown quantity, an invalid road, grid or band, or more work than one
    /// run takes; a battery outside the body footprint (`cases[i].e_m` beyond the front axle
    /// `a` or the rear axle `b`, `cases[i].f_m` beyond the left track `d` or the right track
    /// `c`; also `vehicle.battery.e_m`, `vehicle.battery.f_m`) unless
    /// [`Study::allow_outside_footprint`]; a name given twice (`cases[i].name`,
    /// `points[i].name`, `index.sets[i].name`, the second of the two).
    pub fn validate(&self) -> Result<()> {
        if self.cases.is_empty() {
            return Err(Error::invalid("cases", "the study has no cases"));
        }
        match &self.family {
            Some(f) => {
                f.model.linear_model().map_err(|e| prefix("vehicle", e))?;
                for (i, c) in self.cases.iter().enumerate() {
                    f.check_case(i, c, self.allow_outside_footprint)?;
                }
                if self.formulation != Formulation::Consistent {
                    return Err(Error::invalid(
                        "formulation",
                        format!(
                            "the paper's printed equations are those of its full car; the {} \
                             model has the consistent equations only",
                            f.kind()
                        ),
                    ));
                }
                if !self.points.is_empty() {
                    return Err(Error::invalid(
                        "points",
                        format!(
                            "study points are body points of the full car; the {} model names                              its outputs in its own description",
                            f.kind()
                        ),
                    ));
                }
            }
            None => {
                self.vehicle.validate().map_err(|e| prefix("vehicle", e))?;
                let b = &self.vehicle.battery;
                self.inside_footprint("vehicle.battery", b.e_m, b.f_m)?;
                for (i, c) in self.cases.iter().enumerate() {
                    error::finite(&format!("cases[{i}].e_m"), c.e_m)?;
                    error::finite(&format!("cases[{i}].f_m"), c.f_m)?;
                    self.inside_footprint(&format!("cases[{i}]"), c.e_m, c.f_m)?;
                }
            }
        }
        unique("cases", "case", self.cases.iter().map(|c| c.name.as_str()))?;
        unique(
            "points",
            "point",
            self.points.iter().map(|p| p.name.as_str()),
        )?;
        unique(
            "index.sets",
            "index set",
            self.index_sets.iter().map(|s| s.name.as_str()),
        )?;
        if self.speeds_mps.is_empty() {
            return Err(Error::invalid("speeds.list_mps", "the speed list is empty"));
        }
        for (i, &v) in self.speeds_mps.iter().enumerate() {
            error::positive(&format!("speeds.list_mps[{i}]"), v)?;
        }
        for (i, &v) in self.report_speeds_mps.iter().enumerate() {
            let key = format!("speeds.report_mps[{i}]");
            error::positive(&key, v)?;
            if self.speed_index(v).is_none() {
                return Err(Error::invalid(
                    key,
                    format!("report speed {v} m/s is not one of the sweep's speeds"),
                ));
            }
        }
        if let Some(w) = &self.speed_weights {
            if w.len() != self.speeds_mps.len() {
                return Err(Error::invalid(
                    "index.speed_weights",
                    format!(
                        "needs one weight per speed ({}), got {}",
                        self.speeds_mps.len(),
                        w.len()
                    ),
                ));
            }
            for (i, &x) in w.iter().enumerate() {
                error::non_negative(&format!("index.speed_weights[{i}]"), x)?;
            }
            if w.iter().sum::<f64>() <= 0.0 {
                return Err(Error::invalid(
                    "index.speed_weights",
                    "the weights must not all be zero",
                ));
            }
        } else if self.aggregation == Aggregation::WeightedMean {
            return Err(Error::invalid(
                "index.aggregation",
                "`weighted-mean` needs `index.speed_weights`",
            ));
        }
        for (i, p) in self.points.iter().enumerate() {
            error::finite(&format!("points[{i}].x_m"), p.x_m)?;
            error::finite(&format!("points[{i}].y_m"), p.y_m)?;
            let ok = !p.name.is_empty()
                && p.name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !ok {
                return Err(Error::invalid(
                    format!("points[{i}].name"),
                    "a point name must be letters, digits or underscores",
                ));
            }
        }
        let names = self.quantity_names()?;
        if self.index_sets.is_empty() {
            return Err(Error::invalid(
                "index.sets",
                "at least one index set is needed",
            ));
        }
        for (i, set) in self.index_sets.iter().enumerate() {
            // The name is part of column names (`index_<name>_mean`).
            let ok = !set.name.is_empty()
                && set
                    .name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
            if !ok {
                return Err(Error::invalid(
                    format!("index.sets[{i}].name"),
                    "an index set name must be letters, digits, `-` or `_`",
                ));
            }
            if set.quantities.is_empty() {
                return Err(Error::invalid(
                    format!("index.sets[{i}].quantities"),
                    "an index needs at least one quantity",
                ));
            }
            for (j, q) in set.quantities.iter().enumerate() {
                if !names.contains(q) {
                    return Err(Error::invalid(
                        format!("index.sets[{i}].quantities[{j}]"),
                        format!("unknown quantity `{q}`; known: {}", names.join(", ")),
                    ));
                }
            }
        }
        self.road.validate()?;
        self.grid.build()?;
        if let Some((lo, hi)) = self.integration_band_hz {
            error::band("integration.band_hz", lo, hi)?;
            let grid = self.grid.build()?;
            let inside = grid
                .freqs_hz()
                .iter()
                .filter(|&&f| f >= lo && f <= hi)
                .count();
            if inside < 2 {
                return Err(Error::invalid(
                    "integration.band_hz",
                    format!(
                        "the band {lo}–{hi} Hz holds {inside} grid point(s) of {}–{} Hz; it needs at least 2",
                        self.grid.f_min_hz, self.grid.f_max_hz
                    ),
                ));
            }
        }
        let work = self.cases.len() as f64 * self.speeds_mps.len() as f64 * self.grid.points as f64;
        if work > 2e9 {
            return Err(Error::invalid(
                "grid.points",
                format!(
                    "{} cases × {} speeds × {} frequencies is more than this tool computes in one run (2·10⁹)",
                    self.cases.len(),
                    self.speeds_mps.len(),
                    self.grid.points
                ),
            ));
        }
        Ok(())
    }

    /// Checks that a battery at (e, f) lies within the body footprint, unless the study allows
    /// it outside: `key.e_m` for `e > a` or `e < −b`, `key.f_m` for `f > d` or `f < −c`.
    fn inside_footprint(&self, key: &str, e: f64, f: f64) -> Result<()> {
        if self.allow_outside_footprint {
            return Ok(());
        }
        let v = &self.vehicle;
        let hint = "(set `allow_outside_footprint = true` in the study to allow it)";
        if e > v.a_m || e < -v.b_m {
            let (side, limit) = if e > v.a_m {
                ("forward of the front axle", v.a_m)
            } else {
                ("rearward of the rear axle", -v.b_m)
            };
            return Err(Error::invalid(
                format!("{key}.e_m"),
                format!(
                    "the battery at e = {e} m is outside the body footprint, {side} (e = {limit} m) {hint}"
                ),
            ));
        }
        if f > v.d_m || f < -v.c_m {
            let (side, limit) = if f > v.d_m {
                ("left of the left wheel track", v.d_m)
            } else {
                ("right of the right wheel track", -v.c_m)
            };
            return Err(Error::invalid(
                format!("{key}.f_m"),
                format!(
                    "the battery at f = {f} m is outside the body footprint, {side} (f = {limit} m) {hint}"
                ),
            ));
        }
        Ok(())
    }

    /// The point whose vertical acceleration is the seat-surface z axis of the comfort
    /// evaluation: the study point named `seat`, else the first study point, else
    /// [`outputs::default_seat`].
    pub fn seat_point(&self) -> BodyPoint {
        self.points
            .iter()
            .find(|p| p.name == "seat")
            .or(self.points.first())
            .cloned()
            .unwrap_or_else(outputs::default_seat)
    }

    /// The seat-surface comfort quantities of ISO 2631-1, unweighted: the seat's vertical
    /// acceleration (the seat mass's when the vehicle has a seat, else the seat point's on the
    /// floor, [`outputs::seat_surface_acceleration`]), roll and pitch angular acceleration, in
    /// [`COMFORT_COLUMNS`](super::COMFORT_COLUMNS) order, over the vehicle's DoFs.
    pub(crate) fn comfort_rows(&self) -> Result<Vec<OutputRow>> {
        let n = self.vehicle.n_dofs();
        let seat_acc = outputs::seat_surface_acceleration(&self.vehicle, &self.seat_point());
        let rates: Vec<OutputRow> = outputs::body_rates()
            .into_iter()
            .map(|r| r.padded(n))
            .collect();
        let find = |name: &str| {
            rates
                .iter()
                .find(|r| r.name == name)
                .cloned()
                .ok_or_else(|| Error::invalid("outputs", format!("missing body rate `{name}`")))
        };
        Ok(vec![
            seat_acc,
            find("roll_acc_rad_s2")?,
            find("pitch_acc_rad_s2")?,
        ])
    }

    /// `|W(f)|²` of the comfort weightings (Wk vertical, We roll and pitch) on the grid, once
    /// per study: the PSD of a weighted quantity is `|W|²` times the unweighted one's.
    pub(crate) fn comfort_factors(&self, freqs: &[f64]) -> Result<Vec<Vec<f64>>> {
        [Axis::Z, Axis::Roll, Axis::Pitch]
            .iter()
            .map(|&axis| {
                let w = comfort::comfort_axis(Location::SeatSurface, axis)
                    .ok_or_else(|| Error::invalid("comfort", "no seat-surface weighting"))?;
                Ok(freqs
                    .iter()
                    .map(|&f| w.weighting.complex(f).norm_sqr())
                    .collect())
            })
            .collect()
    }

    /// The square of the seat's ISO 2631-1 vibration total value as one sum of weighted
    /// quantities: the comfort rows with `gain_sq = k²·|W|²` (factors 1, 0.63, 0.4 of
    /// [`comfort::comfort_axis`]), so its mean square is `a_v²` ([`comfort::vibration_total_value`]).
    pub(crate) fn comfort_total_sum(&self, freqs: &[f64]) -> Result<crate::spectral::WeightedSum> {
        let rows = self.comfort_rows()?;
        let factors = self.comfort_factors(freqs)?;
        let terms = rows
            .into_iter()
            .zip(factors)
            .zip([Axis::Z, Axis::Roll, Axis::Pitch])
            .map(|((quantity, gain_sq), axis)| {
                let k = comfort::comfort_axis(Location::SeatSurface, axis)
                    .ok_or_else(|| Error::invalid("comfort", "no seat-surface weighting"))?
                    .k;
                let k2 = k * k;
                Ok(crate::spectral::WeightedQuantity {
                    quantity,
                    gain_sq: gain_sq.iter().map(|g| k2 * g).collect(),
                })
            })
            .collect::<Result<_>>()?;
        Ok(crate::spectral::WeightedSum { terms })
    }

    pub(super) fn speed_index(&self, v: f64) -> Option<usize> {
        self.speeds_mps
            .iter()
            .position(|&s| (s - v).abs() <= 1e-9 * v.abs().max(1.0))
    }

    /// The road side of this study for `vehicle`'s road inputs on `road`: the input spectra
    /// per speed on `grid`, shared by every vehicle with the same inputs.
    pub(crate) fn road_sweep(
        &self,
        vehicle: &FullCar,
        road: &RoadSpectrum,
        grid: &crate::frf::FrequencyGrid,
    ) -> Result<crate::spectral::RoadSweep> {
        let model = match &self.family {
            Some(f) => f.model.linear_model()?,
            None => vehicle.linear_model(self.formulation)?,
        };
        crate::spectral::RoadSweep::new(
            &model.inputs,
            self.formulation,
            road,
            grid,
            &self.speeds_mps,
            self.integration_band_hz,
        )
    }
}

/// Refuses a non-empty name given twice in the list `key` (`cases`), naming the second.
fn unique<'a>(key: &str, what: &str, names: impl Iterator<Item = &'a str>) -> Result<()> {
    let mut seen: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    for (i, name) in names.enumerate() {
        if name.is_empty() {
            continue;
        }
        if let Some(first) = seen.insert(name, i) {
            return Err(Error::invalid(
                format!("{key}[{i}].name"),
                format!(
                    "duplicate {what} name `{}`: {key}[{first}] has it too",
                    name.escape_debug()
                ),
            ));
        }
    }
    Ok(())
}

/// `e` with its key under `p` (`vehicle.mass_kg`).
pub(super) fn prefix(p: &str, e: Error) -> Error {
    match e {
        Error::InvalidParameter { key, reason } => Error::InvalidParameter {
            key: format!("{p}.{key}"),
            reason,
        },
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_case(e: f64, f: f64) -> Study {
        let mut s = Study::paper();
        s.cases = vec![Case {
            name: "x".into(),
            e_m: e,
            f_m: f,
        }];
        s
    }

    /// The footprint is the rectangle between the axles (a forward, b rearward) and the wheel
    /// tracks (d left, c right): its edges are inside, anything beyond is refused by key.
    #[test]
    fn battery_outside_the_footprint_is_refused_by_key() {
        let v = FullCar::paper_ev();
        for (e, f) in [(v.a_m, 0.0), (-v.b_m, 0.0), (0.0, v.d_m), (0.0, -v.c_m)] {
            with_case(e, f).validate().unwrap();
        }
        let key = |e: f64, f: f64| {
            with_case(e, f)
                .validate()
                .unwrap_err()
                .key()
                .map(String::from)
        };
        assert_eq!(key(v.a_m + 1e-9, 0.0).as_deref(), Some("cases[0].e_m"));
        assert_eq!(key(-v.b_m - 1e-9, 0.0).as_deref(), Some("cases[0].e_m"));
        assert_eq!(key(0.0, v.d_m + 1e-9).as_deref(), Some("cases[0].f_m"));
        assert_eq!(key(0.0, -v.c_m - 1e-9).as_deref(), Some("cases[0].f_m"));
        let mut s = with_case(v.a_m + 1.0, -v.c_m - 1.0);
        s.allow_outside_footprint = true;
        s.validate().unwrap();
    }

    /// A name given twice is refused at its second occurrence; unnamed cases may repeat.
    #[test]
    fn duplicate_names_name_the_second() {
        let mut s = Study::paper();
        s.cases[4].name = s.cases[1].name.clone();
        assert_eq!(s.validate().unwrap_err().key(), Some("cases[4].name"));
        let mut s = Study::paper();
        for c in &mut s.cases {
            c.name.clear();
        }
        s.validate().unwrap();
        let mut s = Study::paper();
        s.index_sets.push(paper_index());
        assert_eq!(s.validate().unwrap_err().key(), Some("index.sets[2].name"));
        let mut s = Study::paper();
        s.points.push(outputs::default_seat());
        assert_eq!(s.validate().unwrap_err().key(), Some("points[1].name"));
    }
}
