//! NumPy arrays in and out: argument conversion that names the argument, and arrays made from
//! the library's `Vec`s without a copy.

use crate::err;
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// A C-contiguous float64 view of an argument: the array itself when it already is one (no
/// copy), else `numpy.ascontiguousarray(x, dtype=float64)` of it.
pub struct F64Arg<'py> {
    array: PyReadonlyArrayDyn<'py, f64>,
    name: &'static str,
}

impl<'py> F64Arg<'py> {
    /// Converts `obj`, naming `name` in the error.
    pub fn new(obj: &Bound<'py, PyAny>, name: &'static str) -> PyResult<Self> {
        let py = obj.py();
        let np = py.import("numpy")?;
        let converted = np
            .getattr("ascontiguousarray")?
            .call1((obj, "float64"))
            .map_err(|e| err(format!("`{name}`: expected an array of numbers ({e})")))?;
        let array = converted
            .extract::<PyReadonlyArrayDyn<'py, f64>>()
            .map_err(|e| err(format!("`{name}`: expected an array of numbers ({e})")))?;
        Ok(F64Arg { array, name })
    }

    /// The shape.
    pub fn shape(&self) -> &[usize] {
        self.array.shape()
    }

    /// The values, row-major.
    pub fn slice(&self) -> PyResult<&[f64]> {
        self.array
            .as_slice()
            .map_err(|e| err(format!("`{}`: {e}", self.name)))
    }

    /// The values of a one-dimensional argument.
    pub fn vector(&self) -> PyResult<&[f64]> {
        if self.shape().len() != 1 {
            return Err(err(format!(
                "`{}`: expected a one-dimensional array, got shape {:?}",
                self.name,
                self.shape()
            )));
        }
        self.slice()
    }

    /// The values of an `(n, cols)` argument, row-major, and `n`.
    pub fn rows(&self, cols: usize, what: &str) -> PyResult<(&[f64], usize)> {
        let shape = self.shape();
        if shape.len() != 2 || shape[1] != cols {
            return Err(err(format!(
                "`{}`: expected an array of shape (n, {cols}) ({what}), got shape {:?}",
                self.name, shape
            )));
        }
        Ok((self.slice()?, shape[0]))
    }
}

/// A 1-D array owning `v` (no copy).
pub fn vec1<'py, T: numpy::Element>(py: Python<'py>, v: Vec<T>) -> Bound<'py, PyArray1<T>> {
    PyArray1::from_vec(py, v)
}

/// An `(rows, cols)` array owning the row-major `v` (no copy).
pub fn mat<'py, T: numpy::Element>(
    py: Python<'py>,
    v: Vec<T>,
    rows: usize,
    cols: usize,
) -> PyResult<Bound<'py, PyArray2<T>>> {
    Array2::from_shape_vec((rows, cols), v)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| err(format!("internal shape error: {e}")))
}

/// An `(a, b, c)` array owning the row-major `v` (no copy).
pub fn cube<'py, T: numpy::Element>(
    py: Python<'py>,
    v: Vec<T>,
    dims: (usize, usize, usize),
) -> PyResult<Bound<'py, PyArray3<T>>> {
    Array3::from_shape_vec(dims, v)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| err(format!("internal shape error: {e}")))
}
