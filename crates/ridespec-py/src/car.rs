//! The vehicle: `FullCar`, its matrices and static equilibrium, `modes` and `frf`.

use crate::arrays::{cube, mat, vec1, F64Arg};
use crate::family::Vehicle;
use crate::{err, lib_err, user_err};
use numpy::{Complex64, PyArray1, PyArray2};
use pyo3::prelude::*;
use ridespec::description::VehicleDescription;
use ridespec::frf::{FrequencyGrid, Frf};
use ridespec::model::full_car::outputs;
use ridespec::model::{
    BatteryMounts, Formulation, FullCar, LinearModel, Mount, OutputRow, Payload, Seat,
};
use std::path::Path;

/// The paper's outputs, the default of `frf`, `response_psd` and `simulate`.
pub const BODY_DISPLACEMENTS: [&str; 3] = ["heave_m", "roll_rad", "pitch_rad"];

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyFullCar>()?;
    m.add_class::<PyModes>()?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add_function(wrap_pyfunction!(frf, m)?)?;
    Ok(())
}

/// `formulation=` parsed, the error naming the argument.
pub fn formulation(name: &str) -> PyResult<Formulation> {
    name.parse().map_err(lib_err)
}

/// An error whose key starts with `from` re-keyed to start with `to` (`grid[3]` → `freq_hz[3]`).
pub fn rekey(e: ridespec::Error, from: &str, to: &str) -> ridespec::Error {
    match e {
        ridespec::Error::InvalidParameter { key, reason } if key.starts_with(from) => {
            ridespec::Error::InvalidParameter {
                key: format!("{to}{}", &key[from.len()..]),
                reason,
            }
        }
        other => other,
    }
}

/// A frequency grid from a `freq_hz=` argument.
pub fn grid(freq_hz: &[f64]) -> ridespec::Result<FrequencyGrid> {
    FrequencyGrid::from_values(freq_hz.to_vec()).map_err(|e| rekey(e, "grid", "freq_hz"))
}

/// The linear model of `car` and the catalogue rows called `names` (the default seat point
/// included), from the static equilibrium of that model.
pub fn model_and_rows(
    car: &FullCar,
    formulation: Formulation,
    names: &[String],
) -> ridespec::Result<(LinearModel, Vec<OutputRow>)> {
    let model = car.linear_model(formulation)?;
    let q = ridespec::statics::static_equilibrium(&model)?;
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let rows = outputs::select(car, &q, &[outputs::default_seat()], &names)?;
    Ok((model, rows))
}

/// `battery=(e, f)`, m.
fn with_battery(car: FullCar, battery: Option<(f64, f64)>) -> PyResult<FullCar> {
    let car = match battery {
        Some((e, f)) => car.with_battery_at(e, f),
        None => car,
    };
    car.validate().map_err(lib_err)?;
    Ok(car)
}

/// A car checked, as a Python `FullCar`; errors name the key (`payload[1].name`).
fn checked(car: FullCar) -> PyResult<PyFullCar> {
    car.validate().map_err(lib_err)?;
    Ok(PyFullCar { car })
}

/// A `mounts=` list: tuples `(name, x_m, y_m, stiffness_n_per_m[, damping_n_s_per_m])` or dicts
/// with those keys.
fn mount_list(list: &Bound<'_, PyAny>) -> PyResult<Vec<Mount>> {
    let mut mounts = Vec::new();
    for (j, m) in list.try_iter()?.enumerate() {
        let m = m?;
        let mount = if let Ok((name, x_m, y_m, k)) = m.extract::<(String, f64, f64, f64)>() {
            Mount {
                name,
                x_m,
                y_m,
                stiffness_n_per_m: k,
                damping_n_s_per_m: 0.0,
            }
        } else if let Ok((name, x_m, y_m, k, c)) = m.extract::<(String, f64, f64, f64, f64)>() {
            Mount {
                name,
                x_m,
                y_m,
                stiffness_n_per_m: k,
                damping_n_s_per_m: c,
            }
        } else if m.is_instance_of::<pyo3::types::PyDict>() {
            serde_json::from_str::<Mount>(&to_json(&m)?)
                .map_err(|e| err(format!("`mounts[{j}]`: {e}")))?
        } else {
            return Err(err(format!(
                "`mounts[{j}]`: expected (name, x_m, y_m, stiffness_n_per_m, damping_n_s_per_m) or a dict with those keys"
            )));
        };
        mounts.push(mount);
    }
    Ok(mounts)
}

/// A Python dict (or anything `json.dumps` takes) as JSON text.
pub fn to_json(obj: &Bound<'_, PyAny>) -> PyResult<String> {
    let json = obj.py().import("json")?;
    json.getattr("dumps")?.call1((obj,))?.extract()
}

/// A description (the dict of `FullCar.from_dict`, `Road.from_dict`, `Study.from_dict`) read
/// from its JSON text: an error names the key it is about (`cases[1].e_m`, after `prefix.`),
/// or starts with `what` when it is about the whole description.
pub fn from_description<T: serde::de::DeserializeOwned>(
    text: &str,
    what: &str,
    prefix: Option<&str>,
) -> PyResult<T> {
    serde_json::from_str(text).map_err(|e| {
        // `json.dumps` writes one line; the column is that of the value's last character.
        let key = if e.line() == 1 {
            json_key_at(text, e.column())
        } else {
            String::new()
        };
        let full = e.to_string();
        let msg = full
            .rfind(" at line ")
            .map_or(full.as_str(), |i| &full[..i]);
        match (key.is_empty(), prefix) {
            (true, _) => err(format!("{what}: {msg}")),
            (false, Some(p)) => err(format!("`{p}.{key}`: {msg}")),
            (false, None) => err(format!("`{key}`: {msg}")),
        }
    })
}

/// The dotted key path (`cases[1].e_m`) of the value being read at byte `offset` of the
/// one-line JSON `text` (what `json.dumps` writes): where a serde error about a value points.
fn json_key_at(text: &str, offset: usize) -> String {
    enum Frame {
        Object(Option<String>),
        Array(usize),
    }
    let bytes = text.as_bytes();
    let end = offset.min(bytes.len());
    let mut stack: Vec<Frame> = Vec::new();
    let mut i = 0;
    // Whether the next string in the innermost object is a key.
    let mut want_key = false;
    while i < end {
        match bytes[i] {
            b'{' => {
                stack.push(Frame::Object(None));
                want_key = true;
            }
            b'[' => stack.push(Frame::Array(0)),
            b'}' | b']' => {
                stack.pop();
                want_key = false;
            }
            b',' => match stack.last_mut() {
                Some(Frame::Array(n)) => *n += 1,
                Some(Frame::Object(k)) => {
                    *k = None;
                    want_key = true;
                }
                None => {}
            },
            b'"' => {
                let start = i + 1;
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' {
                    if bytes[i] == b'\\' {
                        i += 1;
                    }
                    i += 1;
                }
                if want_key {
                    if let Some(Frame::Object(k)) = stack.last_mut() {
                        let raw = &text[start..i.min(text.len())];
                        let unescaped = serde_json::from_str::<String>(&format!("\"{raw}\""));
                        *k = Some(unescaped.unwrap_or_else(|_| raw.to_string()));
                    }
                    want_key = false;
                }
            }
            _ => {}
        }
        i += 1;
    }
    let mut path = String::new();
    for f in &stack {
        match f {
            Frame::Object(Some(k)) => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
            }
            Frame::Object(None) => {}
            Frame::Array(n) => path.push_str(&format!("[{n}]")),
        }
    }
    path
}

/// JSON text as a Python object.
pub fn from_json<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.getattr("loads")?.call1((text,))
}

/// The full car of docs/conventions.md#model: body heave, roll and pitch, four wheel hops, a
/// battery at (e, f) on the body, corners FR, FL, RR, RL; with payload point masses, the
/// battery as a pack on elastic mounts (3 more DoFs) and a driver seat mass (1 more DoF) as
/// options (the model family, docs/models.md).
///
/// Make one with `FullCar.paper_ev(battery=(e, f))`, `FullCar.paper_ev_mounted()`,
/// `FullCar.preset(name)`, `FullCar.from_toml(path)` or `FullCar.from_dict({...})`; it is
/// immutable (`car.with_battery(e, f)`, `with_payload(...)`, `with_battery_mounts(...)`,
/// `with_seat(...)` return modified copies).
#[pyclass(module = "ridespec", name = "FullCar", frozen)]
#[derive(Clone)]
pub struct PyFullCar {
    pub car: FullCar,
}

#[pymethods]
impl PyFullCar {
    /// The paper's car (`paper-ev`, Table 2), battery at `battery=(e, f)` m from the body CG
    /// (e forward, f left; default at the CG).
    #[staticmethod]
    #[pyo3(signature = (battery=None))]
    fn paper_ev(battery: Option<(f64, f64)>) -> PyResult<Self> {
        Ok(PyFullCar {
            car: with_battery(FullCar::paper_ev(), battery)?,
        })
    }

    /// The preset `paper-ev-mounted`: the paper's car with its battery a pack on four
    /// illustrative elastic mounts (10 DoF; docs/conventions.md#mounted-battery), the pack's CG
    /// at `battery=(e, f)` m.
    #[staticmethod]
    #[pyo3(signature = (battery=None))]
    fn paper_ev_mounted(battery: Option<(f64, f64)>) -> PyResult<Self> {
        Ok(PyFullCar {
            car: with_battery(FullCar::paper_ev_mounted(), battery)?,
        })
    }

    /// An embedded preset by name (`paper-ev`, `paper-ev-mounted`), battery at `battery=(e, f)` m.
    #[staticmethod]
    #[pyo3(signature = (name, battery=None))]
    fn preset(name: &str, battery: Option<(f64, f64)>) -> PyResult<Self> {
        let car = FullCar::preset(name).map_err(|e| lib_err(rekey(e, "vehicle", "name")))?;
        Ok(PyFullCar {
            car: with_battery(car, battery)?,
        })
    }

    /// The vehicle of a TOML file: the `[vehicle]` table of a study file (resolved as the study
    /// resolves it) or a vehicle file (a bare vehicle table or one with a `[vehicle]` table).
    /// Errors name the file, line, column and key, as the command line's do.
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        let car = py
            .detach(|| load_vehicle_or_study(&path))
            .map_err(user_err)?;
        Ok(PyFullCar { car })
    }

    /// The vehicle of a dict with the keys of a study file's `[vehicle]` table
    /// (`{"preset": "paper-ev", "body_mass_kg": 1600, "battery": {"e_m": 0.3}}`).
    #[staticmethod]
    fn from_dict(description: &Bound<'_, PyAny>) -> PyResult<Self> {
        let text = to_json(description)?;
        let d: VehicleDescription = from_description(&text, "vehicle", None)?;
        Ok(PyFullCar {
            car: d.resolve().map_err(lib_err)?,
        })
    }

    /// Every parameter, by the keys of a vehicle file (SI units in the names).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(&self.car).map_err(|e| err(e.to_string()))?;
        from_json(py, &text)
    }

    /// The same car with its battery at (e_m, f_m), m.
    fn with_battery(&self, e_m: f64, f_m: f64) -> PyResult<Self> {
        Ok(PyFullCar {
            car: with_battery(self.car.clone(), Some((e_m, f_m)))?,
        })
    }

    /// The same car carrying one more payload point mass `name` of `mass_kg` at body point
    /// (`x_m` forward, `y_m` left of the body CG), m: a passenger, cargo
    /// (docs/conventions.md#payloads). It adds its mass, its inertia about the body CG and its
    /// heave–roll–pitch coupling to M, and its weight to W.
    fn with_payload(&self, name: &str, mass_kg: f64, x_m: f64, y_m: f64) -> PyResult<Self> {
        let mut car = self.car.clone();
        car.payloads.push(Payload {
            name: name.to_string(),
            mass_kg,
            x_m,
            y_m,
        });
        checked(car)
    }

    /// The same car without its payloads (the battery stays).
    fn without_payloads(&self) -> Self {
        let mut car = self.car.clone();
        car.payloads.clear();
        PyFullCar { car }
    }

    /// The payloads besides the battery, `(name, mass_kg, x_m, y_m)`.
    #[getter]
    fn payloads(&self) -> Vec<(String, f64, f64, f64)> {
        self.car
            .payloads
            .iter()
            .map(|p| (p.name.clone(), p.mass_kg, p.x_m, p.y_m))
            .collect()
    }

    /// The same car with its battery a rigid pack on elastic mounts (10 DoF, or 11 with a
    /// seat; docs/conventions.md#mounted-battery). Every argument left out keeps the car's
    /// current pack, else the illustrative pack of `paper-ev-mounted`: `mounts` a list of
    /// `(name, x_m, y_m, stiffness_n_per_m, damping_n_s_per_m)` at pack-frame points (from the
    /// pack CG), or dicts with those keys; the pack's own inertias about its CG and its
    /// footprint (for the corner accelerations).
    #[pyo3(signature = (mounts=None, roll_inertia_kg_m2=None, pitch_inertia_kg_m2=None, length_m=None, width_m=None))]
    fn with_battery_mounts(
        &self,
        mounts: Option<&Bound<'_, PyAny>>,
        roll_inertia_kg_m2: Option<f64>,
        pitch_inertia_kg_m2: Option<f64>,
        length_m: Option<f64>,
        width_m: Option<f64>,
    ) -> PyResult<Self> {
        let mut pack = self
            .car
            .battery_mounts
            .clone()
            .unwrap_or_else(BatteryMounts::illustrative);
        if let Some(list) = mounts {
            pack.mounts = mount_list(list)?;
        }
        pack.roll_inertia_kg_m2 = roll_inertia_kg_m2.unwrap_or(pack.roll_inertia_kg_m2);
        pack.pitch_inertia_kg_m2 = pitch_inertia_kg_m2.unwrap_or(pack.pitch_inertia_kg_m2);
        pack.length_m = length_m.unwrap_or(pack.length_m);
        pack.width_m = width_m.unwrap_or(pack.width_m);
        let mut car = self.car.clone();
        car.battery_mounts = Some(pack);
        checked(car)
    }

    /// The same car with its battery rigid at (e, f) again: the 7-DoF limit of stiff mounts,
    /// the pack's own inertias added to the body's (docs/conventions.md#mounted-battery).
    fn rigid_battery(&self) -> Self {
        PyFullCar {
            car: self.car.rigid_battery_limit(),
        }
    }

    /// The battery pack on its mounts as a dict (`roll_inertia_kg_m2`, `pitch_inertia_kg_m2`,
    /// `length_m`, `width_m`, `mounts`), or None for a rigid battery.
    #[getter]
    fn battery_mounts<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.car
            .battery_mounts
            .as_ref()
            .map(|p| {
                let text = serde_json::to_string(p).map_err(|e| err(e.to_string()))?;
                from_json(py, &text)
            })
            .transpose()
    }

    /// The same car with a driver seat mass on a cushion spring and damper at body point
    /// (`x_m`, `y_m`) (8 DoF, or 11 with a mounted battery; docs/conventions.md#seat): seat
    /// comfort then comes from the seat mass (`seat_acc_m_s2`). Every argument left out keeps
    /// the car's current seat, else the illustrative seat (60 kg, 48 000 N/m, 1 200 N·s/m at
    /// (0.1, 0.37) m).
    #[pyo3(signature = (mass_kg=None, stiffness_n_per_m=None, damping_n_s_per_m=None, x_m=None, y_m=None))]
    fn with_seat(
        &self,
        mass_kg: Option<f64>,
        stiffness_n_per_m: Option<f64>,
        damping_n_s_per_m: Option<f64>,
        x_m: Option<f64>,
        y_m: Option<f64>,
    ) -> PyResult<Self> {
        let s = self.car.seat.clone().unwrap_or_else(Seat::illustrative);
        let seat = Seat {
            mass_kg: mass_kg.unwrap_or(s.mass_kg),
            stiffness_n_per_m: stiffness_n_per_m.unwrap_or(s.stiffness_n_per_m),
            damping_n_s_per_m: damping_n_s_per_m.unwrap_or(s.damping_n_s_per_m),
            x_m: x_m.unwrap_or(s.x_m),
            y_m: y_m.unwrap_or(s.y_m),
        };
        let mut car = self.car.clone();
        car.seat = Some(seat);
        checked(car)
    }

    /// The same car without a seat mass.
    fn without_seat(&self) -> Self {
        let mut car = self.car.clone();
        car.seat = None;
        PyFullCar { car }
    }

    /// The seat as a dict (`mass_kg`, `stiffness_n_per_m`, `damping_n_s_per_m`, `x_m`, `y_m`),
    /// or None.
    #[getter]
    fn seat<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.car
            .seat
            .as_ref()
            .map(|p| {
                let text = serde_json::to_string(p).map_err(|e| err(e.to_string()))?;
                from_json(py, &text)
            })
            .transpose()
    }

    /// Which model of the full-car family this is: `full-car`, `full-car-mounted-battery`,
    /// `full-car-seat` or `full-car-mounted-battery-seat`.
    #[getter]
    fn model(&self) -> &'static str {
        self.car.model_name().name()
    }

    /// The battery position (e, f), m.
    #[getter]
    fn battery(&self) -> (f64, f64) {
        (self.car.battery.e_m, self.car.battery.f_m)
    }

    /// The battery mass, kg.
    #[getter]
    fn battery_mass_kg(&self) -> f64 {
        self.car.battery.mass_kg
    }

    /// Wheelbase a + b, m.
    #[getter]
    fn wheelbase_m(&self) -> f64 {
        self.car.wheelbase_m()
    }

    /// Track width c + d, m.
    #[getter]
    fn track_width_m(&self) -> f64 {
        self.car.track_width_m()
    }

    /// The generalized coordinates, in the order of the matrices' rows.
    #[getter]
    fn dofs(&self) -> Vec<&'static str> {
        self.car.dof_names()
    }

    /// The road inputs, in the order of F's columns and of `u`'s columns (FR, FL, RR, RL).
    #[getter]
    fn inputs(&self) -> PyResult<Vec<String>> {
        let model = self
            .car
            .linear_model(Formulation::Consistent)
            .map_err(lib_err)?;
        Ok(model.inputs.into_iter().map(|i| i.name).collect())
    }

    /// Every output quantity `outputs=` accepts, with its unit in the name (docs/quantities.md).
    #[getter]
    fn outputs(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        let car = &self.car;
        py.detach(|| {
            let model = car.linear_model(Formulation::Consistent)?;
            let q = ridespec::statics::static_equilibrium(&model)?;
            Ok(outputs::catalogue(car, &q, &[outputs::default_seat()])
                .into_iter()
                .map(|r| r.name)
                .collect())
        })
        .map_err(lib_err)
    }

    /// `(M, C, K, F)`: mass, damping and stiffness (n×n: 7, 8 with a seat, 10 with a mounted
    /// battery, 11 with both) and input stiffness (n×4) of
    /// `M q̈ + C q̇ + K q = F u`, SI units, rows in the order of `dofs`, F's columns in the order
    /// of `inputs`. `formulation` is `"consistent"` (default) or `"paper-as-printed"`.
    #[pyo3(signature = (formulation="consistent"))]
    #[allow(clippy::type_complexity)]
    fn matrices<'py>(
        &self,
        py: Python<'py>,
        formulation: &str,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
    )> {
        let model = self
            .car
            .linear_model(self::formulation(formulation)?)
            .map_err(lib_err)?;
        let m = |x: &ridespec::Matrix| mat(py, x.as_slice().to_vec(), x.rows(), x.cols());
        Ok((
            m(&model.mass)?,
            m(&model.damping)?,
            m(&model.stiffness)?,
            m(&model.input_stiffness)?,
        ))
    }

    /// The gravity load W (n), N and N·m, of `M q̈ + C q̇ + K q = F u + W`.
    #[pyo3(signature = (formulation="consistent"))]
    fn gravity_load<'py>(
        &self,
        py: Python<'py>,
        formulation: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let model = self
            .car
            .linear_model(self::formulation(formulation)?)
            .map_err(lib_err)?;
        Ok(vec1(py, model.gravity_load))
    }

    /// The static equilibrium δ_st = K⁻¹W (n), m and rad, from the unloaded springs.
    #[pyo3(signature = (formulation="consistent"))]
    fn static_equilibrium<'py>(
        &self,
        py: Python<'py>,
        formulation: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let model = self
            .car
            .linear_model(self::formulation(formulation)?)
            .map_err(lib_err)?;
        let q = ridespec::statics::static_equilibrium(&model).map_err(lib_err)?;
        Ok(vec1(py, q))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyFullCar>()
            .is_ok_and(|o| o.get().car == self.car)
    }

    fn __repr__(&self) -> String {
        let c = &self.car;
        format!(
            "FullCar(model='{}', body_mass_kg={}, battery_mass_kg={}, battery=({}, {}), payloads={}, wheelbase_m={}, track_width_m={})",
            c.model_name(),
            c.body_mass_kg,
            c.battery.mass_kg,
            c.battery.e_m,
            c.battery.f_m,
            c.payloads.len(),
            c.wheelbase_m(),
            c.track_width_m()
        )
    }
}

/// A vehicle file, or the vehicle of a study file (a document with keys besides `vehicle`).
pub(crate) fn load_vehicle_or_study(path: &Path) -> Result<FullCar, crate::error::UserError> {
    let text = crate::config::read_text(path)?;
    let is_study = toml::from_str::<toml::Table>(&text)
        .is_ok_and(|t| t.contains_key("vehicle") && t.len() > 1);
    if is_study {
        let (study, _) = crate::config::study_from_str(path, &text)?;
        Ok(study.vehicle)
    } else {
        crate::config::load_vehicle(path)
    }
}

/// The modes of a car: one entry per mode, sorted by natural frequency.
#[pyclass(module = "ridespec", name = "Modes", frozen)]
pub struct PyModes {
    /// Undamped natural frequencies |λ|/2π, Hz.
    #[pyo3(get)]
    freq_hz: Py<PyArray1<f64>>,
    /// Undamped natural angular frequencies |λ|, rad/s.
    #[pyo3(get)]
    omega_rad_s: Py<PyArray1<f64>>,
    /// Damped natural frequencies Im λ/2π, Hz (0 for an overdamped mode).
    #[pyo3(get)]
    damped_freq_hz: Py<PyArray1<f64>>,
    /// Damping ratios −Re λ/|λ|.
    #[pyo3(get)]
    damping_ratio: Py<PyArray1<f64>>,
    /// The DoF holding the largest share of each mode's kinetic energy (`heave`, `wheel_fr`, ...).
    #[pyo3(get)]
    dominant_dof: Vec<String>,
    /// That DoF's share of the kinetic energy, 0…1.
    #[pyo3(get)]
    dominant_share: Py<PyArray1<f64>>,
    /// Mode shapes, complex (n_dofs, n_modes): column i is mode i's displacement part, scaled
    /// so its largest component is 1 (the layout of `numpy.linalg.eig`).
    #[pyo3(get)]
    shapes: Py<PyArray2<Complex64>>,
    /// The eigenvalue λ of each mode (Im λ ≥ 0), 1/s.
    #[pyo3(get)]
    eigenvalues: Py<PyArray1<Complex64>>,
    /// Coefficients of the monic characteristic polynomial det(s²M + sC + K)/det(M), highest
    /// power first (`numpy.polyval` order).
    #[pyo3(get)]
    charpoly: Py<PyArray1<f64>>,
    /// The DoF names, the rows of `shapes`.
    #[pyo3(get)]
    dofs: Vec<String>,
}

#[pymethods]
impl PyModes {
    fn __len__(&self) -> usize {
        self.dominant_dof.len()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let f: Vec<f64> = self.freq_hz.bind(py).extract()?;
        let z: Vec<f64> = self.damping_ratio.bind(py).extract()?;
        let mut s = String::from("Modes(\n  f Hz      zeta    dominant\n");
        for ((f, z), d) in f.iter().zip(&z).zip(&self.dominant_dof) {
            s.push_str(&format!("  {f:<8.4} {z:<7.4} {d}\n"));
        }
        s.push(')');
        Ok(s)
    }
}

/// Natural frequencies, damping ratios, dominant DoFs and mode shapes of `car` (a `FullCar`,
/// `QuarterCar`, `HalfCar` or `GeneralModel`; docs/conventions.md#modes): eigen-analysis of
/// the state matrix A = [[0, I], [−M⁻¹K, −M⁻¹C]].
#[pyfunction]
#[pyo3(signature = (car, formulation="consistent"))]
fn modes(py: Python<'_>, car: &Bound<'_, PyAny>, formulation: &str) -> PyResult<PyModes> {
    let form = self::formulation(formulation)?;
    let car = Vehicle::extract(car)?;
    let (analysis, dofs) = py
        .detach(|| {
            let model = car.linear_model(form)?;
            let a = ridespec::modal::modal_analysis(&model)?;
            let dofs: Vec<String> = model.dofs.iter().map(|d| d.name.clone()).collect();
            Ok((a, dofs))
        })
        .map_err(lib_err)?;
    let modes = &analysis.modes;
    let n = dofs.len();
    let col = |f: fn(&ridespec::modal::Mode) -> f64| {
        vec1(py, modes.iter().map(f).collect::<Vec<f64>>()).unbind()
    };
    let mut shapes = Vec::with_capacity(n * modes.len());
    for i in 0..n {
        for m in modes {
            shapes.push(m.shape.get(i).copied().unwrap_or_default());
        }
    }
    Ok(PyModes {
        freq_hz: col(|m| m.freq_hz),
        omega_rad_s: col(|m| m.omega_rad_s),
        damped_freq_hz: col(|m| m.damped_freq_hz),
        damping_ratio: col(|m| m.damping_ratio),
        dominant_share: col(|m| m.dominant_share),
        dominant_dof: modes
            .iter()
            .map(|m| dofs.get(m.dominant_dof).cloned().unwrap_or_default())
            .collect(),
        shapes: mat(py, shapes, n, modes.len())?.unbind(),
        eigenvalues: vec1(py, modes.iter().map(|m| m.eigenvalue).collect()).unbind(),
        charpoly: vec1(py, analysis.charpoly).unbind(),
        dofs,
    })
}

/// Frequency response of output quantities to the road inputs of `car` (a `FullCar`,
/// `QuarterCar`, `HalfCar` or `GeneralModel`; docs/conventions.md#frf):
/// H(f) = (K − ω²M + jωC)⁻¹(F + jωF_c), ω = 2πf, and each quantity's row
/// `(Dq + jω Dv − ω² Da) H + Du + jω Du̇`.
///
/// Returns a complex array of shape (len(freq_hz), len(outputs), len(car.inputs)):
/// `H[k, i, j]` is output i per unit road displacement at input j (the full car's FR, FL, RR,
/// RL) at `freq_hz[k]`. Default outputs: the full car's heave, roll and pitch, the quarter
/// car's body and wheel, the half car's heave and pitch, a general model's rigid-body DoFs.
#[pyfunction]
#[pyo3(signature = (car, freq_hz, outputs=None, formulation="consistent"))]
fn frf<'py>(
    py: Python<'py>,
    car: &Bound<'py, PyAny>,
    freq_hz: &Bound<'py, PyAny>,
    outputs: Option<Vec<String>>,
    formulation: &str,
) -> PyResult<Bound<'py, numpy::PyArray3<Complex64>>> {
    let form = self::formulation(formulation)?;
    let f = F64Arg::new(freq_hz, "freq_hz")?;
    let f = f.vector()?;
    let car = Vehicle::extract(car)?;
    let (values, dims) = py
        .detach(|| -> ridespec::Result<_> {
            let (model, rows) = car.model_and_rows(form, outputs.as_deref())?;
            let grid = grid(f)?;
            let h = Frf::compute(&model, &grid)?;
            let (nf, no, ni) = (grid.len(), rows.len(), model.n_inputs());
            let mut out = vec![Complex64::default(); nf * no * ni];
            for (o, row) in rows.iter().enumerate() {
                let y = h.output(row)?;
                for (k, at) in y.values().chunks_exact(ni).enumerate() {
                    out[(k * no + o) * ni..(k * no + o + 1) * ni].copy_from_slice(at);
                }
            }
            Ok((out, (nf, no, ni)))
        })
        .map_err(lib_err)?;
    cube(py, values, dims)
}
