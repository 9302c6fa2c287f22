//! `glidefish.lti.care`: the continuous algebraic Riccati equation (control form with the
//! optional cross term S, or the filter form of (6.36)), by the library's solver.

use glidefish::lti::{care, care_filter, LtiError};
use numpy::{Complex64, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::matrix;
use crate::errors::{bad, solve_error};

fn to_np<'py>(py: Python<'py>, m: &nalgebra::DMatrix<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows: Vec<Vec<f64>> = (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect();
    if rows.is_empty() {
        return Ok(PyArray2::zeros(py, [0, m.ncols()], false));
    }
    PyArray2::from_vec2(py, &rows).map_err(|e| bad(e.to_string()))
}

fn lti_err(py: Python<'_>, e: LtiError) -> PyErr {
    if e.is_input_error() {
        bad(e.to_string())
    } else {
        solve_error(py, "riccati", e.to_string(), &[])
    }
}

/// Control form (`form="control"`): AᵀP + PA − (PB+S)R⁻¹(BᵀP+Sᵀ) + Q = 0, gain K = R⁻¹(BᵀP+Sᵀ).
/// Filter form (`form="filter"`, B is C): AP + PAᵀ − PCᵀR⁻¹CP + Q = 0, gain H = PCᵀR⁻¹ (6.36)–(6.37).
#[pyfunction]
#[pyo3(signature = (a, b, q, r, s = None, form = "control"))]
pub fn _care<'py>(py: Python<'py>, a: &Bound<'py, PyAny>, b: &Bound<'py, PyAny>, q: &Bound<'py, PyAny>, r: &Bound<'py, PyAny>, s: Option<&Bound<'py, PyAny>>, form: &str) -> PyResult<Bound<'py, PyDict>> {
    let (a, b, q, r) = (matrix("A", a)?, matrix(if form == "filter" { "C" } else { "B" }, b)?, matrix("Q", q)?, matrix("R", r)?);
    let s = s.filter(|x| !x.is_none()).map(|x| matrix("S", x)).transpose()?;
    let sol = match form {
        "control" => py.detach(|| care(&a, &b, &q, &r, s.as_ref())),
        "filter" => {
            if s.is_some() {
                return Err(bad("S: the filter form has no cross term"));
            }
            py.detach(|| care_filter(&a, &b, &q, &r))
        }
        f => return Err(bad(format!("form: \"{f}\" is not \"control\" or \"filter\""))),
    }
    .map_err(|e| lti_err(py, e))?;
    let d = PyDict::new(py);
    d.set_item("P", to_np(py, &sol.p)?)?;
    d.set_item(if form == "filter" { "H" } else { "K" }, to_np(py, &sol.gain)?)?;
    d.set_item("closed_loop_eigenvalues", PyArray1::from_vec(py, sol.eig_closed.iter().map(|z| Complex64::new(z.re, z.im)).collect()))?;
    d.set_item("residual_frobenius", sol.residual.frobenius)?;
    d.set_item("residual_relative", sol.residual.relative)?;
    d.set_item("sign_iterations", sol.sign_iterations)?;
    d.set_item("newton_steps", sol.newton_steps)?;
    Ok(d)
}
