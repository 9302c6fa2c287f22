//! `glidefish._glidefish`: the Python extension module (PyO3, abi3 for CPython ≥ 3.9). It
//! calls the library (`crates/glidefish`) only; the Python package `glidefish`
//! (python/glidefish) wraps it with docstrings, broadcasting, pandas and Dask.

mod control;
mod convert;
mod ensemble;
mod errors;
mod json;
mod lti;
mod model;
mod simulate;
mod steady;
mod study;
mod sweep;
mod vehicle;

use pyo3::prelude::*;

pub(crate) fn vehicle_resolve(name: &str) -> PyResult<vehicle::Vehicle> {
    if let Some(source) = glidefish::vehicle::builtin::source(name) {
        return vehicle::Vehicle::parse(source.to_string(), glidefish::vehicle::builtin::origin(name));
    }
    let text = glidefish::files::input::read_text(std::path::Path::new(name))
        .map_err(|e| errors::bad(format!("no built-in vehicle \"{name}\" and no readable vehicle file: {e}; built-in vehicles: {}", glidefish::vehicle::builtin::names().join(", "))))?;
    vehicle::Vehicle::parse(text, name.to_string())
}

/// Values of an array argument: a string with units (quantity, list or range) or SI numbers.
#[pyfunction]
fn _values<'py>(py: Python<'py>, field: &str, value: &Bound<'py, PyAny>, si_unit: &str) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
    convert::values(py, field, value, convert::dimension(si_unit)?)
}

/// One quantity in SI: a number (SI) or a string with a unit of the dimension of `si_unit`.
#[pyfunction]
fn quantity(field: &str, value: &Bound<'_, PyAny>, si_unit: &str) -> PyResult<f64> {
    convert::quantity(field, value, convert::dimension(si_unit)?)
}

/// The 6-DOF simulation; see `glidefish.simulate`.
#[pyfunction]
#[pyo3(signature = (vehicle = None, scenario = None, scenario_text = None, *, m0 = None, r_p1 = None, tail = None, duration = None, sample = None, rtol = None, atol = None, theta0 = None, phi0 = None, speed0 = None, yaw_rate0 = None, depth_limit = None, stop_at_surface = false, summary = false))]
#[allow(clippy::too_many_arguments)]
fn _simulate<'py>(
    py: Python<'py>,
    vehicle: Option<PyRef<'py, vehicle::Vehicle>>,
    scenario: Option<std::path::PathBuf>,
    scenario_text: Option<String>,
    m0: Option<Bound<'py, PyAny>>,
    r_p1: Option<Bound<'py, PyAny>>,
    tail: Option<Bound<'py, PyAny>>,
    duration: Option<Bound<'py, PyAny>>,
    sample: Option<Bound<'py, PyAny>>,
    rtol: Option<f64>,
    atol: Option<f64>,
    theta0: Option<Bound<'py, PyAny>>,
    phi0: Option<Bound<'py, PyAny>>,
    speed0: Option<Bound<'py, PyAny>>,
    yaw_rate0: Option<Bound<'py, PyAny>>,
    depth_limit: Option<Bound<'py, PyAny>>,
    stop_at_surface: bool,
    summary: bool,
) -> PyResult<(Bound<'py, pyo3::types::PyDict>, Option<Bound<'py, PyAny>>)> {
    let ask = simulate::Ask {
        m0: m0.as_ref(),
        r_p1: r_p1.as_ref(),
        tail: tail.as_ref(),
        duration: duration.as_ref(),
        sample: sample.as_ref(),
        rtol,
        atol,
        theta0: theta0.as_ref(),
        phi0: phi0.as_ref(),
        speed0: speed0.as_ref(),
        yaw_rate0: yaw_rate0.as_ref(),
        depth_limit: depth_limit.as_ref(),
        stop_at_surface,
    };
    simulate::run(py, vehicle.as_deref(), scenario, scenario_text, ask, summary)
}

#[pymodule]
fn _glidefish(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SolveError", m.py().get_type::<errors::SolveError>())?;
    m.add_class::<vehicle::Vehicle>()?;
    m.add_class::<steady::GlideResult>()?;
    m.add_class::<steady::SpiralResult>()?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<control::PyPassivity>()?;
    m.add_class::<control::PyPi>()?;
    m.add_class::<control::PyObserver>()?;
    m.add_function(wrap_pyfunction!(_values, m)?)?;
    m.add_function(wrap_pyfunction!(quantity, m)?)?;
    m.add_function(wrap_pyfunction!(_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::_sweep_spiral, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::_sweep_glide, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::_spiral_repair, m)?)?;
    m.add_function(wrap_pyfunction!(ensemble::_basin, m)?)?;
    m.add_function(wrap_pyfunction!(ensemble::_newton_region, m)?)?;
    m.add_function(wrap_pyfunction!(lti::_care, m)?)?;
    m.add_function(wrap_pyfunction!(study::_table_5_2, m)?)?;
    m.add_function(wrap_pyfunction!(study::_table_5_2_rows, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
