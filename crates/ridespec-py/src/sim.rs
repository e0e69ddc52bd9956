//! The time domain: `simulate`.

use crate::arrays::{mat, F64Arg};
use crate::car;
use crate::family::Vehicle;
use crate::{err, lib_err};
use numpy::PyArray2;
use pyo3::prelude::*;
use ridespec::sim::Simulator;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    Ok(())
}

/// Time-domain response of `car` (a `FullCar`, `QuarterCar`, `HalfCar` or `GeneralModel`) to
/// the road inputs `u` (docs/conventions.md#simulation): `u[k]` holds the road displacement
/// under each tyre, m, in the order of `car.inputs` (the full car's FR, FL, RR, RL), at
/// `t_k = k·dt_s`, linear in between (first-order hold; the exact discretisation of
/// `M q̈ + C q̇ + K q = F u + F_c u̇`). The car starts at rest in the quasi-static state of
/// `u[0]`.
///
/// Returns an array of shape (len(u), len(outputs)): each output (default as `frf`'s) at every
/// `t_k`, about static equilibrium, SI units.
#[pyfunction]
#[pyo3(signature = (car, u, dt_s, outputs=None, formulation="consistent"))]
fn simulate<'py>(
    py: Python<'py>,
    car: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    dt_s: f64,
    outputs: Option<Vec<String>>,
    formulation: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let form = car::formulation(formulation)?;
    let c = Vehicle::extract(car)?;
    let (model, rows) = c
        .model_and_rows(form, outputs.as_deref())
        .map_err(lib_err)?;
    let ni = model.n_inputs();
    let what = match &c {
        Vehicle::Full(_) => "one road displacement per corner FR, FL, RR, RL".to_string(),
        Vehicle::Other(_) => {
            let names: Vec<&str> = model.inputs.iter().map(|i| i.name.as_str()).collect();
            format!("one road displacement per input {}", names.join(", "))
        }
    };
    let u = F64Arg::new(u, "u")?;
    let (u, n) = u.rows(ni, &what)?;
    if let Some(i) = u.iter().position(|v| !v.is_finite()) {
        return Err(err(format!(
            "`u[{}, {}]`: road inputs must be finite",
            i / ni,
            i % ni
        )));
    }
    let (y, r) = py
        .detach(|| -> ridespec::Result<_> {
            let mut sim = Simulator::new(&model, dt_s, &rows)
                .map_err(|e| car::rekey(e, "time_step_s", "dt_s"))?;
            let r = rows.len();
            let mut y = vec![0.0; n * r];
            if n > 0 {
                sim.set_initial_quasi_static(&u[..ni])?;
                sim.outputs(&mut y[..r])?;
                sim.step_many(&u[ni..], &mut y[r..])?;
            }
            Ok((y, r))
        })
        .map_err(lib_err)?;
    mat(py, y, n, r)
}
