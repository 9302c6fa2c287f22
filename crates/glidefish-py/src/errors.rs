//! Errors as Python sees them: bad input is `ValueError` with the library's message (naming
//! the field); a computation that failed is `glidefish.SolveError`, whose `diagnostics`
//! attribute is a dict of what the library reported (the kind of failure, its message, and
//! the failure's own fields: the attempts of a multi-start solve, the time and state of a
//! simulation that blew up, ...).

use glidefish::equilibrium::EquilibriumError;
use glidefish::sim::SimError;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

pyo3::create_exception!(
    glidefish,
    SolveError,
    PyRuntimeError,
    "A computation failed (a solve that did not converge, a simulation that blew up). `diagnostics` is a dict with `kind`, `message` and the failure's own fields."
);

/// `ValueError(message)`.
pub fn bad(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// A `SolveError` with `message` and `diagnostics` (`kind`, `message` and `fields`).
pub fn solve_error(py: Python<'_>, kind: &str, message: String, fields: &[(&str, Py<PyAny>)]) -> PyErr {
    let err = SolveError::new_err(message.clone());
    let d = PyDict::new(py);
    let filled = (|| -> PyResult<()> {
        d.set_item("kind", kind)?;
        d.set_item("message", &message)?;
        for (k, v) in fields {
            d.set_item(*k, v)?;
        }
        err.value(py).setattr("diagnostics", d)
    })();
    match filled {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// A steady-motion error: bad requests are `ValueError`, failed solves `SolveError` with the
/// attempts of a multi-start solve, the non-physical root, or the Newton failure.
pub fn equilibrium(py: Python<'_>, e: EquilibriumError) -> PyErr {
    let msg = e.to_string();
    match &e {
        EquilibriumError::InvalidRequest(_) | EquilibriumError::GlideAngleUnreachable { .. } => bad(msg),
        EquilibriumError::AllStartsFailed { attempts, .. } => {
            let list: Vec<String> = attempts.iter().map(|a| a.to_string()).collect();
            solve_error(py, "all_starts_failed", msg, &[("attempts", list.into_pyobject(py).map(|o| o.into_any().unbind()).unwrap_or_else(|_| py.None()))])
        }
        EquilibriumError::NonPhysical { why, x, .. } => solve_error(
            py,
            "non_physical",
            msg,
            &[("why", why.clone().into_pyobject(py).map(|o| o.into_any().unbind()).unwrap_or_else(|_| py.None())), ("x", vec_obj(py, x))],
        ),
        EquilibriumError::Newton { source, .. } => solve_error(py, "newton", msg, &[("newton", format!("{source:?}").into_pyobject(py).map(|o| o.into_any().unbind()).unwrap_or_else(|_| py.None()))]),
        EquilibriumError::Stability { .. } => solve_error(py, "stability", msg, &[]),
        _ => solve_error(py, "equilibrium", msg, &[]),
    }
}

/// A simulation error: bad settings are `ValueError`; a run that blew up, stalled or gave up
/// is `SolveError` with the time and the last state.
pub fn simulation(py: Python<'_>, vehicle: &str, e: SimError) -> PyErr {
    let msg = format!("{vehicle}: {e}");
    match &e {
        SimError::InvalidConfig(_) | SimError::Current(_) | SimError::IntegratorOptions(_) => bad(msg),
        SimError::NonFinite { t, state } => solve_error(py, "non_finite", msg, &[("t_s", f_obj(py, *t)), ("state", vec_obj(py, state))]),
        SimError::StepSizeUnderflow { t, h, state, .. } => solve_error(py, "step_size_underflow", msg, &[("t_s", f_obj(py, *t)), ("h_s", f_obj(py, *h)), ("state", vec_obj(py, state))]),
        SimError::TooManySteps { t, max_steps, state } => {
            solve_error(py, "too_many_steps", msg, &[("t_s", f_obj(py, *t)), ("max_steps", f_obj(py, *max_steps as f64)), ("state", vec_obj(py, state))])
        }
        SimError::StepSizeCollapse { t, h, state, .. } => solve_error(py, "step_size_collapse", msg, &[("t_s", f_obj(py, *t)), ("h_s", f_obj(py, *h)), ("state", vec_obj(py, state))]),
        _ => solve_error(py, "simulation", msg, &[]),
    }
}

fn f_obj(py: Python<'_>, x: f64) -> Py<PyAny> {
    x.into_pyobject(py).map(|o| o.into_any().unbind()).unwrap_or_else(|_| py.None())
}

fn vec_obj(py: Python<'_>, x: &[f64]) -> Py<PyAny> {
    x.to_vec().into_pyobject(py).map(|o| o.into_any().unbind()).unwrap_or_else(|_| py.None())
}
