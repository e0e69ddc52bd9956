//! Studies: `Study` (cases × speeds on one road) and its `StudyResult`.

use crate::arrays::{cube, mat, vec1, F64Arg};
use crate::car::{formulation, to_json, PyFullCar};
use crate::road::PyRoad;
use crate::{err, lib_err, user_err};
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use ridespec::description::StudyDescription;
use ridespec::study::{Case, PsdSpeeds, Study, StudyResult};

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyStudy>()?;
    m.add_class::<PyStudyResult>()?;
    Ok(())
}

/// A study: one vehicle, battery cases (positions e, f), a speed sweep, a road, a frequency
/// grid and the compound vibration indices (docs/conventions.md#paper-study). Immutable: the
/// `with_*` methods return modified copies.
#[pyclass(module = "ridespec", name = "Study", frozen)]
#[derive(Clone)]
pub struct PyStudy {
    study: Study,
}

fn checked(study: Study) -> PyResult<PyStudy> {
    study.validate().map_err(lib_err)?;
    Ok(PyStudy { study })
}

#[pymethods]
impl PyStudy {
    /// The paper's study: `paper-ev`, the nine battery cases of Table 1, 1…46 m/s, ISO 8608
    /// class A with isotropic coherence, 2048 log-spaced frequencies 0.01–200 Hz.
    #[staticmethod]
    fn paper() -> Self {
        PyStudy {
            study: Study::paper(),
        }
    }

    /// A study file (as `ridespec init` writes); a measured road's profile is read relative to
    /// the file. Errors name the file, line, column and key, as the command line's do.
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        let study = py
            .detach(|| {
                let text = crate::config::read_text(&path)?;
                crate::config::study_from_str(&path, &text).map(|(s, _)| s)
            })
            .map_err(user_err)?;
        Ok(PyStudy { study })
    }

    /// A study of a dict with the keys of a study file (`{"road": {"iso8608_class": "C"},
    /// "cases": [{"e_m": 0.3, "f_m": 0.0}]}`); errors name the dotted key. A road on a measured
    /// profile needs a file: use `Study.from_toml`.
    #[staticmethod]
    fn from_dict(description: &Bound<'_, PyAny>) -> PyResult<Self> {
        let text = to_json(description)?;
        let d: StudyDescription = crate::car::from_description(&text, "study", None)?;
        let (study, _) = d.resolve("study", None).map_err(lib_err)?;
        Ok(PyStudy { study })
    }

    /// The same study with the battery cases `cases`: a list of `(e_m, f_m)` or
    /// `(name, e_m, f_m)`.
    fn with_cases(&self, cases: &Bound<'_, PyAny>) -> PyResult<Self> {
        let mut list = Vec::new();
        for (i, c) in cases.try_iter()?.enumerate() {
            let c = c?;
            let case = if let Ok((e_m, f_m)) = c.extract::<(f64, f64)>() {
                Case {
                    name: format!("e={e_m} f={f_m}"),
                    e_m,
                    f_m,
                }
            } else if let Ok((name, e_m, f_m)) = c.extract::<(String, f64, f64)>() {
                Case { name, e_m, f_m }
            } else {
                return Err(err(format!(
                    "`cases[{i}]`: expected (e_m, f_m) or (name, e_m, f_m)"
                )));
            };
            list.push(case);
        }
        checked(Study {
            cases: list,
            ..self.study.clone()
        })
    }

    /// The same study on `road`.
    fn with_road(&self, road: &Bound<'_, PyRoad>) -> PyResult<Self> {
        checked(Study {
            road: road.get().road.clone(),
            ..self.study.clone()
        })
    }

    /// The same study with `car` (each case still moves its battery).
    fn with_vehicle(&self, car: &Bound<'_, PyFullCar>) -> PyResult<Self> {
        checked(Study {
            vehicle: car.get().car.clone(),
            ..self.study.clone()
        })
    }

    /// The same study over the speeds `speeds_mps`; the PSDs are kept at `report_mps`
    /// (default: the study's report speeds that are in the new sweep).
    #[pyo3(signature = (speeds_mps, report_mps=None))]
    fn with_speeds(
        &self,
        speeds_mps: &Bound<'_, PyAny>,
        report_mps: Option<Vec<f64>>,
    ) -> PyResult<Self> {
        let speeds = F64Arg::new(speeds_mps, "speeds_mps")?.vector()?.to_vec();
        let report = report_mps.unwrap_or_else(|| {
            self.study
                .report_speeds_mps
                .iter()
                .copied()
                .filter(|v| speeds.contains(v))
                .collect()
        });
        let study = Study {
            speeds_mps: speeds,
            report_speeds_mps: report,
            speed_weights: None,
            ..self.study.clone()
        };
        study.validate().map_err(|e| {
            let e = crate::car::rekey(e, "speeds.list_mps", "speeds_mps");
            lib_err(crate::car::rekey(e, "speeds.report_mps", "report_mps"))
        })?;
        Ok(PyStudy { study })
    }

    /// The same study under `formulation` (`consistent` or `paper-as-printed`).
    fn with_formulation(&self, formulation: &str) -> PyResult<Self> {
        Ok(PyStudy {
            study: Study {
                formulation: self::formulation(formulation)?,
                ..self.study.clone()
            },
        })
    }

    /// The study's name.
    #[getter]
    fn name(&self) -> String {
        self.study.name.clone()
    }

    /// The battery cases, `(name, e_m, f_m)`.
    #[getter]
    fn cases(&self) -> Vec<(String, f64, f64)> {
        self.study
            .cases
            .iter()
            .map(|c| (c.name.clone(), c.e_m, c.f_m))
            .collect()
    }

    /// The speeds of the sweep, m/s.
    #[getter]
    fn speeds_mps<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.study.speeds_mps)
    }

    /// The names of the quantities the study reports, in the order of the RMS table's columns.
    #[getter]
    fn quantities(&self) -> PyResult<Vec<String>> {
        self.study.quantity_names().map_err(lib_err)
    }

    /// The formulation (`consistent` or `paper-as-printed`).
    #[getter]
    fn formulation(&self) -> &'static str {
        self.study.formulation.name()
    }

    /// The vehicle (with its battery where the vehicle description puts it).
    #[getter]
    fn vehicle(&self) -> PyFullCar {
        PyFullCar {
            car: self.study.vehicle.clone(),
        }
    }

    /// Runs the study with the GIL released (the cases in parallel on the library's thread
    /// pool). `psd_speeds="report"` keeps the response PSDs at the report speeds, `"all"` at
    /// every speed.
    #[pyo3(signature = (psd_speeds="report"))]
    fn run(&self, py: Python<'_>, psd_speeds: &str) -> PyResult<PyStudyResult> {
        let keep = match psd_speeds {
            "report" => PsdSpeeds::Report,
            "all" => PsdSpeeds::All,
            other => {
                return Err(err(format!(
                    "`psd_speeds`: unknown choice `{other}`; use `report` or `all`"
                )))
            }
        };
        let study = &self.study;
        let result = py.detach(|| study.run(keep, &|_| {})).map_err(lib_err)?;
        PyStudyResult::new(py, result)
    }

    fn __repr__(&self) -> String {
        let s = &self.study;
        format!(
            "Study('{}': {} cases × {} speeds × {} frequencies, {} formulation)",
            s.name,
            s.cases.len(),
            s.speeds_mps.len(),
            s.grid.points,
            s.formulation
        )
    }
}

/// The result of `Study.run()`.
#[pyclass(module = "ridespec", name = "StudyResult", frozen)]
pub struct PyStudyResult {
    result: StudyResult,
    /// RMS about static equilibrium, (cases, speeds, quantities), SI units.
    #[pyo3(get)]
    rms: Py<PyArray3<f64>>,
    /// The quantity names, with their units (`heave_m`, `roll_rad`, ...).
    #[pyo3(get)]
    quantities: Vec<String>,
    /// Their SI units (`m`, `rad`, `m/s²`, `N`, `1`).
    #[pyo3(get)]
    units: Vec<String>,
    /// The speeds, m/s.
    #[pyo3(get)]
    speeds_mps: Py<PyArray1<f64>>,
    /// The frequency grid, Hz.
    #[pyo3(get)]
    freqs_hz: Py<PyArray1<f64>>,
    /// Static equilibrium of every case, (cases, 7), m and rad.
    #[pyo3(get)]
    static_q: Py<PyArray2<f64>>,
}

impl PyStudyResult {
    fn new(py: Python<'_>, result: StudyResult) -> PyResult<Self> {
        let (nc, ns, nq) = (
            result.cases.len(),
            result.speeds_mps.len(),
            result.quantities.len(),
        );
        let mut rms = Vec::with_capacity(nc * ns * nq);
        for c in &result.cases {
            for row in &c.rms {
                rms.extend_from_slice(row);
            }
        }
        let ndof = result.cases.first().map_or(0, |c| c.static_q.len());
        let static_q: Vec<f64> = result
            .cases
            .iter()
            .flat_map(|c| c.static_q.iter().copied())
            .collect();
        Ok(PyStudyResult {
            rms: cube(py, rms, (nc, ns, nq))?.unbind(),
            quantities: result.quantities.clone(),
            units: result
                .units
                .iter()
                .map(|u| u.symbol().to_string())
                .collect(),
            speeds_mps: PyArray1::from_slice(py, &result.speeds_mps).unbind(),
            freqs_hz: PyArray1::from_slice(py, &result.freqs_hz).unbind(),
            static_q: mat(py, static_q, nc, ndof)?.unbind(),
            result,
        })
    }
}

#[pymethods]
impl PyStudyResult {
    /// The cases, `(name, e_m, f_m)`, in the order of the RMS table's first axis.
    #[getter]
    fn cases(&self) -> Vec<(String, f64, f64)> {
        self.result
            .cases
            .iter()
            .map(|c| (c.case.name.clone(), c.case.e_m, c.case.f_m))
            .collect()
    }

    /// The headline compound vibration index (the paper's, mean over speeds):
    /// `{"set", "aggregation", "quantities", "aggregated" (cases, quantities), "index" (cases),
    /// "rank" (cases; 1 = least vibration), "change_pct" (cases, quantities, against case 1)}`.
    #[pyo3(signature = (set=None))]
    fn index<'py>(&self, py: Python<'py>, set: Option<&str>) -> PyResult<Bound<'py, PyDict>> {
        if self.result.indices.is_empty() {
            return Err(err("`set`: the study computed no index"));
        }
        let idx = match set {
            None => self.result.index(),
            Some(s) => self.result.index_of(s).ok_or_else(|| {
                let mut known: Vec<&str> =
                    self.result.indices.iter().map(|i| i.set.as_str()).collect();
                known.dedup();
                err(format!(
                    "`set`: no index `{s}`; known: {}",
                    known.join(", ")
                ))
            })?,
        };
        let d = PyDict::new(py);
        let nq = idx.quantities.len();
        let nc = idx.index.len();
        d.set_item("set", &idx.set)?;
        d.set_item("aggregation", idx.aggregation.name())?;
        d.set_item("quantities", &idx.quantities)?;
        d.set_item("aggregated", mat(py, idx.aggregated.concat(), nc, nq)?)?;
        d.set_item("index", vec1(py, idx.index.clone()))?;
        d.set_item(
            "rank",
            vec1(py, idx.rank.iter().map(|&r| r as i64).collect()),
        )?;
        d.set_item("change_pct", mat(py, idx.change_pct.concat(), nc, nq)?)?;
        Ok(d)
    }

    /// Natural frequencies of each case, (cases, modes), Hz, sorted.
    #[getter]
    fn natural_freq_hz<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        // An overdamped motion is one real mode instead of a pair: pad shorter rows with NaN.
        let cases = &self.result.cases;
        let nm = cases.iter().map(|c| c.modal.modes.len()).max().unwrap_or(0);
        let v: Vec<f64> = cases
            .iter()
            .flat_map(|c| {
                let f = c.modal.modes.iter().map(|m| m.freq_hz);
                f.chain(std::iter::repeat(f64::NAN))
                    .take(nm)
                    .collect::<Vec<f64>>()
            })
            .collect();
        mat(py, v, self.result.cases.len(), nm)
    }

    /// A table as a pandas DataFrame (pandas must be installed): `"rms"` has one row per case
    /// and speed (`case`, `e_m`, `f_m`, `speed_mps`, then one column per quantity, as the
    /// command line's `rms.csv`); `"index"` one row per case (`case`, `name`, `e_m`, `f_m`,
    /// `index`, `rank`).
    #[pyo3(signature = (table="rms"))]
    fn to_pandas<'py>(&self, py: Python<'py>, table: &str) -> PyResult<Bound<'py, PyAny>> {
        let pd = py.import("pandas").map_err(|_| {
            pyo3::exceptions::PyImportError::new_err("to_pandas needs pandas: pip install pandas")
        })?;
        let r = &self.result;
        let cols = PyDict::new(py);
        match table {
            "rms" => {
                let ns = r.speeds_mps.len();
                let n = r.cases.len() * ns;
                let rep = |f: &dyn Fn(&ridespec::study::CaseResult) -> f64| -> Vec<f64> {
                    r.cases
                        .iter()
                        .flat_map(|c| std::iter::repeat_n(f(c), ns))
                        .collect()
                };
                let case: Vec<i64> = r
                    .cases
                    .iter()
                    .flat_map(|c| std::iter::repeat_n(c.number as i64, ns))
                    .collect();
                cols.set_item("case", vec1(py, case))?;
                cols.set_item("e_m", vec1(py, rep(&|c| c.case.e_m)))?;
                cols.set_item("f_m", vec1(py, rep(&|c| c.case.f_m)))?;
                let speeds: Vec<f64> = (0..n).map(|i| r.speeds_mps[i % ns]).collect();
                cols.set_item("speed_mps", vec1(py, speeds))?;
                for (q, name) in r.quantities.iter().enumerate() {
                    let v: Vec<f64> = r
                        .cases
                        .iter()
                        .flat_map(|c| c.rms.iter().map(move |row| row[q]))
                        .collect();
                    cols.set_item(name, vec1(py, v))?;
                }
            }
            "index" if !r.indices.is_empty() => {
                let idx = r.index();
                cols.set_item(
                    "case",
                    vec1(py, r.cases.iter().map(|c| c.number as i64).collect()),
                )?;
                cols.set_item(
                    "name",
                    PyList::new(py, r.cases.iter().map(|c| c.case.name.clone()))?,
                )?;
                cols.set_item(
                    "e_m",
                    vec1(py, r.cases.iter().map(|c| c.case.e_m).collect()),
                )?;
                cols.set_item(
                    "f_m",
                    vec1(py, r.cases.iter().map(|c| c.case.f_m).collect()),
                )?;
                cols.set_item("index", vec1(py, idx.index.clone()))?;
                cols.set_item(
                    "rank",
                    vec1(py, idx.rank.iter().map(|&x| x as i64).collect()),
                )?;
            }
            other => {
                return Err(err(format!(
                    "`table`: unknown table `{other}`; use `rms` or `index`"
                )))
            }
        }
        pd.getattr("DataFrame")?.call1((cols,))
    }

    fn __repr__(&self) -> String {
        let r = &self.result;
        format!(
            "StudyResult({} cases × {} speeds × {} quantities: {})",
            r.cases.len(),
            r.speeds_mps.len(),
            r.quantities.len(),
            r.quantities.join(", ")
        )
    }
}
