//! Python values to SI: a number is taken as SI, a string is a quantity with a unit
//! (`"30g"`, `"0.5cm"`, `"45deg"`) or a list or range (`"10g..40g:5g"`) read by the library's
//! own parsers ([`glidefish::units`]), so Python accepts exactly what the CLI accepts.

use glidefish::units::{parse_quantity, range, Dimension};
use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::bad;

/// The dimension whose SI unit is `si_unit` (`"kg"`, `"m/s"`, `""` for dimensionless).
pub fn dimension_of(si_unit: &str) -> Option<Dimension> {
    Dimension::ALL.into_iter().find(|d| d.si_unit() == si_unit)
}

/// The dimension named by a binding's argument (its SI unit).
pub fn dimension(si_unit: &str) -> PyResult<Dimension> {
    dimension_of(si_unit).ok_or_else(|| bad(format!("unknown SI unit \"{si_unit}\"")))
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into())
}

/// One quantity: a finite number (SI) or a string with a unit of dimension `dim`.
pub fn quantity(field: &str, v: &Bound<'_, PyAny>, dim: Dimension) -> PyResult<f64> {
    if let Ok(s) = v.extract::<String>() {
        return parse_quantity(&s, dim).map_err(|e| bad(format!("{field}: {e}")));
    }
    if v.is_instance_of::<pyo3::types::PyBool>() {
        return Err(bad(format!("{field}: expected a number ({}) or a string with a unit, got a bool", unit_text(dim))));
    }
    match v.extract::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(x) => Err(bad(format!("{field}: {x} is not a finite number"))),
        Err(_) => Err(bad(format!("{field}: expected a number ({}) or a string with a unit (accepted: {}), got {}", unit_text(dim), dim.accepted().join(", "), type_name(v)))),
    }
}

/// An optional quantity (`None` stays `None`).
pub fn opt_quantity(field: &str, v: Option<&Bound<'_, PyAny>>, dim: Dimension) -> PyResult<Option<f64>> {
    match v {
        None => Ok(None),
        Some(v) if v.is_none() => Ok(None),
        Some(v) => quantity(field, v, dim).map(Some),
    }
}

fn unit_text(dim: Dimension) -> String {
    if dim.si_unit().is_empty() {
        "dimensionless".into()
    } else {
        format!("SI, {}", dim.si_unit())
    }
}

/// Values for an array argument: a string is a quantity, a list or a range with units
/// (`"10g..40g:5g"`, 1-D); a number or any array-like is taken as SI (its shape kept); every
/// value must be finite.
pub fn values<'py>(py: Python<'py>, field: &str, v: &Bound<'py, PyAny>, dim: Dimension) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(s) = v.extract::<String>() {
        let vals = range::values(&s, dim).map_err(|e| bad(format!("{field}: {e}")))?;
        return Ok(numpy::PyArray1::from_vec(py, vals).to_dyn().clone());
    }
    let np = py.import("numpy")?;
    let arr = np.call_method1("asarray", (v, "float64")).map_err(|e| bad(format!("{field}: not numbers ({}): {e}", type_name(v))))?;
    let arr = arr.cast_into::<PyArrayDyn<f64>>().map_err(|e| bad(format!("{field}: not a float array: {e}")))?;
    let ro = arr.readonly();
    let s = ro.as_slice().map_err(|e| bad(format!("{field}: {e}")))?;
    if let Some((i, x)) = s.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(bad(format!("{field}: element {i} is {x}, not a finite number")));
    }
    drop(ro);
    if arr.len() == 0 {
        return Err(bad(format!("{field}: no values (an empty array)")));
    }
    // a copy: the caller's array is never written into
    Ok(arr.to_owned_array().into_pyarray_dyn(py))
}

trait IntoDyn<'py> {
    fn into_pyarray_dyn(self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>>;
}

impl<'py> IntoDyn<'py> for numpy::ndarray::ArrayD<f64> {
    fn into_pyarray_dyn(self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        numpy::PyArray::from_owned_array(py, self)
    }
}

/// A 1-D float array's values, or `ValueError` naming the field and the shape.
pub fn vector(field: &str, v: &Bound<'_, PyAny>, len: Option<usize>) -> PyResult<Vec<f64>> {
    let py = v.py();
    let np = py.import("numpy")?;
    let arr = np.call_method1("asarray", (v, "float64")).map_err(|e| bad(format!("{field}: not numbers ({}): {e}", type_name(v))))?;
    let arr = arr.cast_into::<PyArrayDyn<f64>>().map_err(|e| bad(format!("{field}: not a float array: {e}")))?;
    let shape = arr.shape().to_vec();
    let ok = shape.len() == 1 && len.is_none_or(|n| shape[0] == n);
    if !ok {
        let want = len.map_or("(n,)".to_string(), |n| format!("({n},)"));
        return Err(bad(format!("{field}: expected an array of shape {want}, got shape {shape:?}")));
    }
    let ro = arr.readonly();
    let s = ro.as_slice().map_err(|e| bad(format!("{field}: {e}")))?.to_vec();
    if let Some((i, x)) = s.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(bad(format!("{field}: element {i} is {x}, not a finite number")));
    }
    Ok(s)
}

/// A 2-D float array (row-major), or `ValueError` naming the field and the shape.
pub fn matrix(field: &str, v: &Bound<'_, PyAny>) -> PyResult<nalgebra::DMatrix<f64>> {
    let py = v.py();
    let np = py.import("numpy")?;
    let arr = np.call_method1("asarray", (v, "float64")).map_err(|e| bad(format!("{field}: not numbers ({}): {e}", type_name(v))))?;
    let arr = arr.cast_into::<PyArrayDyn<f64>>().map_err(|e| bad(format!("{field}: not a float array: {e}")))?;
    let shape = arr.shape().to_vec();
    if shape.len() != 2 {
        return Err(bad(format!("{field}: expected a 2-D array (a matrix), got shape {shape:?}")));
    }
    let ro = arr.readonly();
    let a = ro.as_array();
    Ok(nalgebra::DMatrix::from_fn(shape[0], shape[1], |i, j| a[[i, j]]))
}
