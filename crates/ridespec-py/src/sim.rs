//! The time domain: `simulate`.

use crate::arrays::{self, mat, F64Arg};
use crate::car::{self, model_and_rows, PyFullCar, BODY_DISPLACEMENTS};
use crate::{err, lib_err};
use numpy::PyArray2;
use pyo3::prelude::*;
use ridespec::sim::Simulator;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    Ok(())
}

/// Time-domain response of `car` to the road inputs `u` (docs/conventions.md#simulation):
/// `u[k]` holds the road displacement under the four tyres (FR, FL, RR, RL), m, at
/// `t_k = k·dt_s`, linear in between (first-order hold; the exact discretisation of
/// `M q̈ + C q̇ + K q = F u`). The car starts at rest in the quasi-static state of `u[0]`.
///
/// Returns an array of shape (len(u), len(outputs)): each output (default heave_m, roll_rad,
/// pitch_rad) at every `t_k`, about static equilibrium, SI units.
#[pyfunction]
#[pyo3(signature = (car, u, dt_s, outputs=None, formulation="consistent"))]
fn simulate<'py>(
    py: Python<'py>,
    car: &Bound<'py, PyFullCar>,
    u: &Bound<'py, PyAny>,
    dt_s: f64,
    outputs: Option<Vec<String>>,
    formulation: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let form = car::formulation(formulation)?;
    let names = arrays::names(outputs, &BODY_DISPLACEMENTS);
    let u = F64Arg::new(u, "u")?;
    let (u, n) = u.rows(4, "one road displacement per corner FR, FL, RR, RL")?;
    if let Some(i) = u.iter().position(|v| !v.is_finite()) {
        return Err(err(format!(
            "`u[{}, {}]`: road inputs must be finite",
            i / 4,
            i % 4
        )));
    }
    let c = &car.get().car;
    let (y, r) = py
        .detach(|| -> ridespec::Result<_> {
            let (model, rows) = model_and_rows(c, form, &names)?;
            let mut sim = Simulator::new(&model, dt_s, &rows)
                .map_err(|e| car::rekey(e, "time_step_s", "dt_s"))?;
            let r = rows.len();
            let mut y = vec![0.0; n * r];
            if n > 0 {
                sim.set_initial_quasi_static(&u[..4])?;
                sim.outputs(&mut y[..r])?;
                sim.step_many(&u[4..], &mut y[r..])?;
            }
            Ok((y, r))
        })
        .map_err(lib_err)?;
    mat(py, y, n, r)
}
