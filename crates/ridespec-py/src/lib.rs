//! `ridespec._ridespec`: the compiled half of the Python package `ridespec`.
//!
//! Every function here converts its arguments (NumPy arrays, names, numbers) into the library's
//! values, calls the library with the GIL released, and converts the result back into NumPy
//! arrays, usually without a copy (a `Vec` the library returns becomes the array's buffer). It
//! decides nothing numerical: every number comes from the `ridespec` crate.
//!
//! Errors: a library error or a bad argument raises `ridespec.Error` (a `ValueError`) whose
//! message names the argument or key (`` `freq_hz[3]`: … ``); study, vehicle and profile files
//! are read by the CLI's own readers, compiled in unchanged, so their errors carry the same
//! `file:line:column: key` messages as the CLI's.

use pyo3::prelude::*;

mod arrays;
mod car;
mod family;
mod road;
mod sim;
mod study;

// The CLI's readers of study, vehicle and profile files, compiled in unchanged so that a Python
// user gets the same located error messages as the command line (`file:line:col: `key`: …`).
// They must sit at the crate root under these names: they refer to each other as
// `crate::error`, `crate::road_file` and `crate::config`.
#[allow(dead_code)]
#[path = "../../ridespec-cli/src/config.rs"]
mod config;
#[allow(dead_code)]
#[path = "../../ridespec-cli/src/error.rs"]
mod error;
#[path = "../../ridespec-cli/src/family_file.rs"]
mod family_file;
#[allow(dead_code)]
#[path = "../../ridespec-cli/src/road_file.rs"]
mod road_file;

pyo3::create_exception!(
    ridespec,
    Error,
    pyo3::exceptions::PyValueError,
    "A bad argument, a bad file or a computation that cannot be done; the message names the \
     argument, or the file, line, column and key."
);

/// A library error as a Python `ridespec.Error`.
pub(crate) fn lib_err(e: ridespec::Error) -> PyErr {
    Error::new_err(e.to_string())
}

/// A message as a Python `ridespec.Error`.
pub(crate) fn err(message: impl Into<String>) -> PyErr {
    Error::new_err(message.into())
}

/// A CLI reader's error (already `file:line:col: …`) as a Python `ridespec.Error`.
pub(crate) fn user_err(e: error::UserError) -> PyErr {
    Error::new_err(e.0)
}

/// The extension module.
#[pymodule]
fn _ridespec(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<Error>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    car::register(m)?;
    family::register(m)?;
    road::register(m)?;
    study::register(m)?;
    sim::register(m)?;
    Ok(())
}
