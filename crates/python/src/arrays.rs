//! numpy arrays in and out: `(N, 3)` rows of 3-vectors, checked with errors that name the argument.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The values of an `(N, cols)` array of finite numbers (anything `numpy.asarray` takes), row by row; `name`
/// for the errors.
pub fn rows(obj: &Bound<'_, PyAny>, cols: usize, name: &str) -> PyResult<Vec<f64>> {
    let numpy = obj.py().import("numpy")?;
    let a = numpy
        .call_method1("asarray", (obj, "float64"))
        .map_err(|e| PyValueError::new_err(format!("{name}: {e} (expected an (N, {cols}) array of numbers)")))?;
    let a: PyReadonlyArrayDyn<'_, f64> = a.extract()?;
    let v = a.as_array();
    if v.ndim() != 2 || v.shape()[1] != cols {
        let shape: Vec<String> = v.shape().iter().map(|d| d.to_string()).collect();
        let shape = if shape.len() == 1 { format!("({},)", shape[0]) } else { format!("({})", shape.join(", ")) };
        return Err(PyValueError::new_err(format!("{name}: shape {shape}, expected (N, {cols})")));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!("{name}: {x} is not a finite number")));
    }
    Ok(v.iter().copied().collect())
}

/// A new `(rows, cols)` float64 array from row-major values.
pub fn matrix<'py>(py: Python<'py>, values: Vec<f64>, rows: usize, cols: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray1::from_vec(py, values).reshape([rows, cols])
}
