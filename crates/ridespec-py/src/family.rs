//! The models beside the full car (docs/models.md): `QuarterCar`, `HalfCar` and `GeneralModel`,
//! `read_vehicle`, and [`Vehicle`], the one argument type that `modes`, `frf`, `response_psd`,
//! `response_rms` and `simulate` take (a `FullCar` or any of these).

use crate::arrays::{mat, vec1};
use crate::car::{to_json, PyFullCar, BODY_DISPLACEMENTS};
use crate::{err, lib_err, user_err};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use ridespec::description::{resolve_family, FamilyDescription};
use ridespec::model::{Family, Formulation, FullCar, LinearModel, OutputRow};
use std::path::Path;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyQuarterCar>()?;
    m.add_class::<PyHalfCar>()?;
    m.add_class::<PyGeneralModel>()?;
    m.add_function(wrap_pyfunction!(read_vehicle, m)?)?;
    Ok(())
}

/// The vehicle argument of the analysis functions: a full car of the full-car family or one of
/// the models of docs/models.md.
pub enum Vehicle {
    /// A `FullCar` (7 DoF, or more with a mounted battery or a seat).
    Full(FullCar),
    /// A `QuarterCar`, `HalfCar` or `GeneralModel`.
    Other(Family),
}

impl Vehicle {
    /// The vehicle of a `car=` argument.
    pub fn extract(obj: &Bound<'_, PyAny>) -> PyResult<Vehicle> {
        if let Ok(c) = obj.cast::<PyFullCar>() {
            return Ok(Vehicle::Full(c.get().car.clone()));
        }
        if let Ok(c) = obj.cast::<PyQuarterCar>() {
            return Ok(Vehicle::Other(c.get().family.clone()));
        }
        if let Ok(c) = obj.cast::<PyHalfCar>() {
            return Ok(Vehicle::Other(c.get().family.clone()));
        }
        if let Ok(c) = obj.cast::<PyGeneralModel>() {
            return Ok(Vehicle::Other(c.get().family.clone()));
        }
        let ty = obj
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_default();
        Err(err(format!(
            "`car`: expected a FullCar, QuarterCar, HalfCar or GeneralModel, got {ty}"
        )))
    }

    /// The default outputs: the full car's heave, roll and pitch; the quarter car's body and
    /// wheel, the half car's heave and pitch, a general model's rigid-body DoFs.
    pub fn default_outputs(&self) -> ridespec::Result<Vec<String>> {
        match self {
            Vehicle::Full(_) => Ok(BODY_DISPLACEMENTS.iter().map(|s| s.to_string()).collect()),
            Vehicle::Other(f) => Ok(f.frf_rows()?.into_iter().map(|r| r.name).collect()),
        }
    }

    /// The linear model under `form` and the rows called `names` (the default outputs when
    /// `None`); the full car's catalogue includes the default seat point.
    ///
    /// # Errors
    ///
    /// `formulation` for `paper-as-printed` on a model other than the full car; `outputs[i]`
    /// for an unknown name, listing the known ones.
    pub fn model_and_rows(
        &self,
        form: Formulation,
        names: Option<&[String]>,
    ) -> ridespec::Result<(LinearModel, Vec<OutputRow>)> {
        let default;
        let names = match names {
            Some(n) => n,
            None => {
                default = self.default_outputs()?;
                &default
            }
        };
        match self {
            Vehicle::Full(car) => crate::car::model_and_rows(car, form, names),
            Vehicle::Other(f) => {
                let model = other_model(f, form)?;
                let all = f.quantities()?;
                let rows = names
                    .iter()
                    .enumerate()
                    .map(|(i, name)| {
                        all.iter()
                            .find(|q| &q.name == name)
                            .cloned()
                            .ok_or_else(|| {
                                let known: Vec<&str> =
                                    all.iter().map(|q| q.name.as_str()).collect();
                                ridespec::Error::invalid(
                                    format!("outputs[{i}]"),
                                    format!(
                                        "unknown quantity `{name}`; known: {}",
                                        known.join(", ")
                                    ),
                                )
                            })
                    })
                    .collect::<ridespec::Result<Vec<_>>>()?;
                Ok((model, rows))
            }
        }
    }

    /// The linear model under `form`.
    pub fn linear_model(&self, form: Formulation) -> ridespec::Result<LinearModel> {
        match self {
            Vehicle::Full(car) => car.linear_model(form),
            Vehicle::Other(f) => other_model(f, form),
        }
    }
}

/// The linear model of a quarter car, half car or general model; only the consistent
/// formulation exists for them.
fn other_model(f: &Family, form: Formulation) -> ridespec::Result<LinearModel> {
    if form != Formulation::Consistent {
        return Err(ridespec::Error::invalid(
            "formulation",
            format!(
                "`{}` is the paper's printed full car; the {} model has the consistent equations only",
                form.name(),
                f.kind()
            ),
        ));
    }
    f.linear_model()
}

/// `(M, C, K, F)` of a model, as arrays.
type Matrices<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
);

fn array<'py>(py: Python<'py>, x: &ridespec::Matrix) -> PyResult<Bound<'py, PyArray2<f64>>> {
    mat(py, x.as_slice().to_vec(), x.rows(), x.cols())
}

/// The family of a vehicle file or `None` for a full-car file, with the file's located errors.
fn load(path: &Path) -> Result<Option<Family>, crate::error::UserError> {
    crate::family_file::load_family(path)
}

/// A dict (or anything `json.dumps` takes) parsed as `T`, the messages prefixed by `what`.
/// When the whole does not parse, each key of a dict is tried alone so that the message names
/// the key at fault (a wrong type, a NaN, an unknown key): serde's own message names no key for
/// a wrong type.
pub fn parse_keyed<T: serde::de::DeserializeOwned>(
    what: &str,
    description: &Bound<'_, PyAny>,
) -> PyResult<T> {
    let py = description.py();
    let dumps = py.import("json")?.getattr("dumps")?;
    let strict = pyo3::types::PyDict::new(py);
    strict.set_item("allow_nan", false)?;
    let to_strict_json = |obj: &Bound<'_, PyAny>| -> Option<String> {
        dumps
            .call((obj,), Some(&strict))
            .and_then(|t| t.extract::<String>())
            .ok()
    };
    if let Some(Ok(t)) = to_strict_json(description).map(|text| serde_json::from_str::<T>(&text)) {
        return Ok(t);
    }
    if let Ok(dict) = description.cast::<pyo3::types::PyDict>() {
        for (k, v) in dict.iter() {
            let key: String = k.str()?.extract()?;
            let one = pyo3::types::PyDict::new(py);
            one.set_item(&k, &v)?;
            let Some(text) = to_strict_json(one.as_any()) else {
                return Err(err(format!(
                    "{what}: `{key}`: numbers must be finite (no nan or inf)"
                )));
            };
            match serde_json::from_str::<T>(&text) {
                // A key alone may lack the keys that `T` needs with it: not this key's fault.
                Err(e) if !e.to_string().starts_with("missing field") => {
                    return Err(err(format!("{what}: `{key}`: {e}")));
                }
                _ => {}
            }
        }
    }
    let text = to_json(description)?;
    serde_json::from_str::<T>(&text).map_err(|e| err(format!("{what}: {e}")))
}

/// A model of `kind` from a dict with the keys of its vehicle file; errors name the key.
fn family_from_dict(kind: &str, description: &Bound<'_, PyAny>) -> PyResult<Family> {
    let d = match kind {
        "quarter-car" => FamilyDescription::QuarterCar(parse_keyed(kind, description)?),
        "half-car" => FamilyDescription::HalfCar(parse_keyed(kind, description)?),
        _ => FamilyDescription::General(parse_keyed(kind, description)?),
    };
    resolve_family(&d).map_err(lib_err)
}

/// A model of `kind` from a vehicle file whose `model` key says so.
fn family_from_toml(py: Python<'_>, kind: &str, path: &Path) -> PyResult<Family> {
    let family = py.detach(|| load(path)).map_err(user_err)?;
    match family {
        Some(f) if f.kind() == kind => Ok(f),
        Some(f) => Err(err(format!(
            "{}: `model`: the file describes a `{}` model, not a `{kind}` (use ridespec.read_vehicle for any model)",
            path.display(),
            f.kind()
        ))),
        None => Err(err(format!(
            "{}: `model`: the file describes a full car, not a `{kind}` model (use ridespec.read_vehicle or FullCar.from_toml)",
            path.display()
        ))),
    }
}

/// The methods every model of docs/models.md has, on its Python class.
macro_rules! family_methods {
    ($ty:ident, { $($extra:tt)* }) => {
        #[pymethods]
        impl $ty {
            $($extra)*

            /// The generalized coordinates, in the order of the matrices' rows.
            #[getter]
            fn dofs(&self) -> PyResult<Vec<String>> {
                let m = self.family.linear_model().map_err(lib_err)?;
                Ok(m.dofs.into_iter().map(|d| d.name).collect())
            }

            /// The road inputs, in the order of F's columns and of `u`'s columns.
            #[getter]
            fn inputs(&self) -> PyResult<Vec<String>> {
                let m = self.family.linear_model().map_err(lib_err)?;
                Ok(m.inputs.into_iter().map(|i| i.name).collect())
            }

            /// Every output quantity `outputs=` accepts, with its unit in the name.
            #[getter]
            fn outputs(&self) -> PyResult<Vec<String>> {
                let rows = self.family.quantities().map_err(lib_err)?;
                Ok(rows.into_iter().map(|r| r.name).collect())
            }

            /// The model's kind: `quarter-car`, `half-car` or `general`.
            #[getter]
            fn model(&self) -> &'static str {
                self.family.kind()
            }

            /// `(M, C, K, F)`: mass, damping and stiffness (n×n) and input stiffness (n×m) of
            /// `M q̈ + C q̇ + K q = F u + F_c u̇`, SI units, rows in the order of `dofs`, F's
            /// columns in the order of `inputs` (`input_damping()` gives F_c, zero without
            /// tyre damping).
            fn matrices<'py>(&self, py: Python<'py>) -> PyResult<Matrices<'py>> {
                let m = self.family.linear_model().map_err(lib_err)?;
                Ok((
                    array(py, &m.mass)?,
                    array(py, &m.damping)?,
                    array(py, &m.stiffness)?,
                    array(py, &m.input_stiffness)?,
                ))
            }

            /// The input damping F_c (n×m), N·s/m: the tyre damping's force per unit road
            /// velocity.
            fn input_damping<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
                let m = self.family.linear_model().map_err(lib_err)?;
                array(py, &m.input_damping)
            }

            /// The gravity load W (n), N and N·m, of `M q̈ + C q̇ + K q = F u + W`.
            fn gravity_load<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
                let m = self.family.linear_model().map_err(lib_err)?;
                Ok(vec1(py, m.gravity_load))
            }

            /// The static equilibrium δ_st = K⁻¹W (n), m and rad, from the unloaded springs.
            fn static_equilibrium<'py>(
                &self,
                py: Python<'py>,
            ) -> PyResult<Bound<'py, PyArray1<f64>>> {
                let m = self.family.linear_model().map_err(lib_err)?;
                let q = ridespec::statics::static_equilibrium(&m).map_err(lib_err)?;
                Ok(vec1(py, q))
            }

            fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
                other
                    .cast::<$ty>()
                    .is_ok_and(|o| o.get().family == self.family)
            }

            fn __repr__(&self) -> String {
                match self.family.linear_model() {
                    Ok(m) => format!(
                        "{}({} DoF: {}; inputs: {})",
                        stringify!($ty).trim_start_matches("Py"),
                        m.n_dofs(),
                        m.dofs
                            .iter()
                            .map(|d| d.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", "),
                        m.inputs
                            .iter()
                            .map(|i| i.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                    Err(e) => format!("{}(<{e}>)", stringify!($ty).trim_start_matches("Py")),
                }
            }
        }
    };
}

/// The 2-DoF quarter car (docs/models.md#quarter-car): `q = [body, wheel]`, one road input `u`.
///
/// `QuarterCar()` is the preset `quarter-car` (a quarter of the paper car); keywords override
/// its parameters (`QuarterCar(sprung_mass_kg=300.0)`), by the keys of a vehicle file.
#[pyclass(module = "ridespec", name = "QuarterCar", frozen)]
#[derive(Clone)]
pub struct PyQuarterCar {
    pub family: Family,
}

family_methods!(PyQuarterCar, {
    #[new]
    #[pyo3(signature = (**parameters))]
    fn new(py: Python<'_>, parameters: Option<&Bound<'_, pyo3::types::PyDict>>) -> PyResult<Self> {
        let empty = pyo3::types::PyDict::new(py);
        let d = parameters.unwrap_or(&empty);
        Ok(PyQuarterCar {
            family: family_from_dict("quarter-car", d.as_any())?,
        })
    }

    /// A quarter car from a dict with the keys of a `model = "quarter-car"` file.
    #[staticmethod]
    fn from_dict(description: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(PyQuarterCar {
            family: family_from_dict("quarter-car", description)?,
        })
    }

    /// A `model = "quarter-car"` vehicle file; errors name the file, line, column and key.
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        Ok(PyQuarterCar {
            family: family_from_toml(py, "quarter-car", &path)?,
        })
    }

    /// Every parameter, by the keys of a vehicle file.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let Family::QuarterCar(q) = &self.family else {
            return Err(err("internal: not a quarter car"));
        };
        let text = serde_json::to_string(q).map_err(|e| err(e.to_string()))?;
        crate::car::from_json(py, &text)
    }
});

/// The 4-DoF half car in the pitch plane (docs/models.md#half-car):
/// `q = [heave, pitch, wheel_f, wheel_r]`, road inputs `u_f`, `u_r` in one track.
///
/// `HalfCar()` is the preset `half-car` (one side of the paper car); keywords override its
/// parameters (`HalfCar(battery_e_m=0.5)`), by the keys of a vehicle file.
#[pyclass(module = "ridespec", name = "HalfCar", frozen)]
#[derive(Clone)]
pub struct PyHalfCar {
    pub family: Family,
}

family_methods!(PyHalfCar, {
    #[new]
    #[pyo3(signature = (**parameters))]
    fn new(py: Python<'_>, parameters: Option<&Bound<'_, pyo3::types::PyDict>>) -> PyResult<Self> {
        let empty = pyo3::types::PyDict::new(py);
        let d = parameters.unwrap_or(&empty);
        Ok(PyHalfCar {
            family: family_from_dict("half-car", d.as_any())?,
        })
    }

    /// A half car from a dict with the keys of a `model = "half-car"` file.
    #[staticmethod]
    fn from_dict(description: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(PyHalfCar {
            family: family_from_dict("half-car", description)?,
        })
    }

    /// A `model = "half-car"` vehicle file; errors name the file, line, column and key.
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        Ok(PyHalfCar {
            family: family_from_toml(py, "half-car", &path)?,
        })
    }

    /// Every parameter, by the keys of a vehicle file.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let Family::HalfCar(h) = &self.family else {
            return Err(err("internal: not a half car"));
        };
        let text = serde_json::to_string(h).map_err(|e| err(e.to_string()))?;
        crate::car::from_json(py, &text)
    }
});

/// A general model assembled from named parts (docs/models.md#the-general-model): rigid bodies
/// with payloads, point masses, springs, dampers, wheels and named outputs. DoFs are named
/// `{body}_heave`, `{body}_roll`, `{body}_pitch`, then the point masses; inputs `u_{wheel}`.
#[pyclass(module = "ridespec", name = "GeneralModel", frozen)]
#[derive(Clone)]
pub struct PyGeneralModel {
    pub family: Family,
}

family_methods!(PyGeneralModel, {
    /// A general model from a dict with the keys of a `model = "general"` file
    /// (`{"bodies": [...], "springs": [...], "wheels": [...]}`); errors name the key.
    #[staticmethod]
    fn from_dict(description: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(PyGeneralModel {
            family: family_from_dict("general", description)?,
        })
    }

    /// A `model = "general"` vehicle file; errors name the file, line, column and key.
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        Ok(PyGeneralModel {
            family: family_from_toml(py, "general", &path)?,
        })
    }
});

/// Any vehicle file: a `FullCar` (a full-car vehicle file, or the `[vehicle]` of a study file:
/// `model = "full-car" | "full-car-mounted-battery" | …` or none), a `QuarterCar`, a `HalfCar`
/// or a `GeneralModel` as its `model` key says. Errors name the file, line, column and key, as
/// the command line's do.
#[pyfunction]
pub fn read_vehicle(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Py<PyAny>> {
    let family = py.detach(|| load(&path)).map_err(user_err)?;
    Ok(match family {
        Some(f @ Family::QuarterCar(_)) => Py::new(py, PyQuarterCar { family: f })?.into_any(),
        Some(f @ Family::HalfCar(_)) => Py::new(py, PyHalfCar { family: f })?.into_any(),
        Some(f @ Family::General(_)) => Py::new(py, PyGeneralModel { family: f })?.into_any(),
        None => {
            let car = py
                .detach(|| crate::car::load_vehicle_or_study(&path))
                .map_err(user_err)?;
            Py::new(py, PyFullCar { car })?.into_any()
        }
    })
}
