//! Ensembles from Python: `basin` (§5.2.4) and `newton_region` (§5.2.2) on the library's
//! runner, rows `start..stop` only when asked (the tasks of `glidefish.dask`), the GIL
//! released, a progress callback `progress(done, total)` called after every block (with the
//! GIL; an exception in it, or Ctrl-C, stops the run and is raised). The result is a dict of
//! arrays under the CSV's column names (`BasinRow::columns`, `RegionRow::columns`).

use glidefish::dynamics::{Controls, Model};
use glidefish::ensemble::basin::{Band, BasinSpec};
use glidefish::ensemble::basin_map::{self, BasinMap, BasinRow};
use glidefish::ensemble::component::{Component, GuessComponent, StartComponent};
use glidefish::ensemble::region_map::{self, Method, RegionMap, RegionRow};
use glidefish::ensemble::runner::{MemorySink, NoProgress, RunnerError, Sink, TableRow};
use glidefish::ensemble::{Axis, Sampling};
use glidefish::equilibrium::{spiral, NewtonOptions};
use glidefish::sim::dopri::DopriOptions;
use glidefish::units::{range, Dimension};
use glidefish::vehicle::Control;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::convert::{quantity, vector};
use crate::errors::{bad, equilibrium};
use crate::vehicle::Vehicle;

/// Rows kept in memory; after each block, Ctrl-C is checked and the callback called.
struct Collect<R> {
    rows: MemorySink<R>,
    callback: Option<Py<PyAny>>,
    total: u64,
    error: Option<PyErr>,
}

impl<R: Clone> Sink<R> for Collect<R> {
    fn write_block(&mut self, first: u64, rows: &[R]) -> Result<(), RunnerError> {
        self.rows.write_block(first, rows)?;
        let done = first + rows.len() as u64;
        let r = Python::attach(|py| -> PyResult<()> {
            py.check_signals()?;
            if let Some(cb) = &self.callback {
                cb.call1(py, (done, self.total))?;
            }
            Ok(())
        });
        r.map_err(|e| {
            let msg = e.to_string();
            self.error = Some(e);
            RunnerError::Sink(format!("stopped by Python: {msg}").into())
        })
    }
}

/// The axes of `vary` (a dict: component name → range string with units, or SI values).
fn axes<C: Component>(vary: &Bound<'_, PyDict>) -> PyResult<Vec<(Axis, C)>> {
    if vary.is_empty() || vary.len() > 3 {
        return Err(bad(format!("vary: give one to three components (got {})", vary.len())));
    }
    let mut out: Vec<(Axis, C)> = Vec::new();
    for (k, v) in vary.iter() {
        let name: String = k.extract().map_err(|_| bad("vary: the keys must be component names (strings)"))?;
        let c = C::from_name(name.trim()).map_err(|e| bad(format!("vary: {e}")))?;
        if out.iter().any(|(_, d)| *d == c) {
            return Err(bad(format!("vary: {} given twice", c.name())));
        }
        let field = format!("vary[{:?}]", c.name());
        let values = match v.extract::<String>() {
            Ok(s) => range::values(&s, c.dimension()).map_err(|e| bad(format!("{field}: {e}")))?,
            Err(_) => vector(&field, &v, None)?,
        };
        if values.is_empty() {
            return Err(bad(format!("{field}: no values")));
        }
        out.push((Axis { name: c.name().to_string(), values }, c));
    }
    let lens: Vec<usize> = out.iter().map(|(a, _)| a.values.len()).collect();
    if range::product_within(&lens, range::MAX_GRID_POINTS).is_err() {
        return Err(bad(format!("vary: the grid has more than {} points", range::thousands(range::MAX_GRID_POINTS))));
    }
    Ok(out)
}

/// The vehicle, its model, the controls (checked) and the target spiral.
fn target(py: Python<'_>, vehicle: &Vehicle, m0: &Bound<'_, PyAny>, r_p1: &Bound<'_, PyAny>, tail: &Bound<'_, PyAny>) -> PyResult<(Model, Controls, spiral::Spiral)> {
    let v = vehicle.vehicle();
    let u = Controls::new(quantity("m0", m0, Dimension::MASS)?, quantity("r_p1", r_p1, Dimension::LENGTH)?, quantity("tail", tail, Dimension::ANGLE)?);
    for (c, x) in [(Control::M0, u.m0), (Control::RP1, u.r_p1), (Control::Tail, u.tail)] {
        v.check_control(c, x).map_err(|e| bad(e.to_string()))?;
    }
    let model = Model::new(v);
    let s = py.detach(|| spiral::solve(&model, u, None, &NewtonOptions::default())).map_err(|e| equilibrium(py, e))?;
    Ok((model, u, s))
}

/// Rows `start..stop` of `len` (stop `None`: to the end), checked.
fn bounds(start: u64, stop: Option<u64>, len: u64) -> PyResult<(u64, u64)> {
    let stop = stop.unwrap_or(len);
    if start > stop || stop > len {
        return Err(bad(format!("start, stop: {start}..{stop} is not a range of the map's {len} rows")));
    }
    Ok((start, stop))
}

fn is_integer_column(c: &str) -> bool {
    matches!(c, "index" | "converged" | "ending" | "steps") || c.ends_with("_outcome") || c.ends_with("_reason") || c.ends_with("_iterations")
}

/// Typed rows as a dict of arrays under their CSV column names (codes and counts as int64).
fn columns<'py, R: TableRow>(py: Python<'py>, layout: &R::Layout, rows: &[R]) -> PyResult<Bound<'py, PyDict>> {
    let names = R::columns(layout);
    let mut cols: Vec<Vec<f64>> = vec![Vec::with_capacity(rows.len()); names.len()];
    let mut buf = Vec::with_capacity(names.len());
    for r in rows {
        buf.clear();
        r.write_values(&mut buf);
        for (c, x) in cols.iter_mut().zip(&buf) {
            c.push(*x);
        }
    }
    let d = PyDict::new(py);
    for (n, c) in names.iter().zip(cols) {
        if is_integer_column(n) {
            d.set_item(n, PyArray1::from_vec(py, c.into_iter().map(|x| x as i64).collect::<Vec<i64>>()))?;
        } else {
            d.set_item(n, PyArray1::from_vec(py, c))?;
        }
    }
    Ok(d)
}

fn runner_error(py: Python<'_>, e: RunnerError, collected: Option<PyErr>) -> PyErr {
    match (collected, e) {
        (Some(err), _) => err,
        (None, e @ RunnerError::Spec(_)) => bad(e.to_string()),
        (None, e) => crate::errors::solve_error(py, "runner", e.to_string(), &[]),
    }
}

/// The basin of attraction of the steady spiral at (m0, r_p1, tail), rows `start..stop`.
#[pyfunction]
#[pyo3(signature = (vehicle, m0, r_p1, tail, vary, random = None, seed = 1, max_time = None, dwell = None, band = None, check_interval = None, rtol = 1e-6, atol = 1e-9, block = 2048, start = 0, stop = None, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn _basin<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    m0: &Bound<'py, PyAny>,
    r_p1: &Bound<'py, PyAny>,
    tail: &Bound<'py, PyAny>,
    vary: &Bound<'py, PyDict>,
    random: Option<u64>,
    seed: u64,
    max_time: Option<&Bound<'py, PyAny>>,
    dwell: Option<&Bound<'py, PyAny>>,
    band: Option<&Bound<'py, PyAny>>,
    check_interval: Option<&Bound<'py, PyAny>>,
    rtol: f64,
    atol: f64,
    block: u64,
    start: u64,
    stop: Option<u64>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (model, controls, s) = target(py, vehicle, m0, r_p1, tail)?;
    let ax = axes::<StartComponent>(vary)?;
    let grid: Vec<Axis> = ax.iter().map(|(a, _)| a.clone()).collect();
    let sampling = match random {
        None => Sampling::Grid(grid),
        Some(0) => return Err(bad("random: must be at least 1")),
        Some(n) if n > range::MAX_GRID_POINTS => return Err(bad(format!("random: {n} is more than the limit of {}", range::thousands(range::MAX_GRID_POINTS)))),
        Some(n) => Sampling::random_in_box(&grid, n, seed),
    };
    let q = |field: &str, v: Option<&Bound<'py, PyAny>>, default: &str, dim| -> PyResult<f64> {
        match v.filter(|x| !x.is_none()) {
            Some(v) => quantity(field, v, dim),
            None => glidefish::units::parse_quantity(default, dim).map_err(|e| bad(e.to_string())),
        }
    };
    let band = match band.filter(|x| !x.is_none()) {
        None => Band::default(),
        Some(b) => {
            let parts: Vec<Bound<'py, PyAny>> = if b.is_instance_of::<PyList>() || b.is_instance_of::<PyTuple>() { b.try_iter()?.collect::<PyResult<_>>()? } else { Vec::new() };
            if parts.len() != 3 {
                return Err(bad("band: expected (angle, speed, rate), e.g. (\"0.5deg\", \"0.005m/s\", \"0.01rad/s\")"));
            }
            let b = Band { angle: quantity("band angle", &parts[0], Dimension::ANGLE)?, speed: quantity("band speed", &parts[1], Dimension::SPEED)?, rate: quantity("band rate", &parts[2], Dimension::ANGULAR_RATE)? };
            if !(b.angle > 0.0 && b.speed > 0.0 && b.rate > 0.0) {
                return Err(bad("band: every half-width must be positive"));
            }
            b
        }
    };
    for (name, x) in [("rtol", rtol), ("atol", atol)] {
        if !(x > 0.0 && x.is_finite()) {
            return Err(bad(format!("{name}: {x} is not a positive finite number")));
        }
    }
    if block == 0 {
        return Err(bad("block: must be at least 1"));
    }
    let spec = BasinSpec {
        model: &model,
        controls,
        target: s.reduced_state(),
        band,
        dwell: q("dwell", dwell, "5s", Dimension::TIME)?,
        max_time: q("max_time", max_time, "200s", Dimension::TIME)?,
        check_interval: q("check_interval", check_interval, "0.1s", Dimension::TIME)?,
        integrator: DopriOptions { rtol, atol, ..Default::default() },
    };
    spec.validate().map_err(|e| bad(e.to_string()))?;
    let map = BasinMap { spec, components: ax.iter().map(|x| x.1).collect(), sampling };
    let (a, b) = bounds(start, stop, map.sampling.len())?;
    let mut sink = Collect { rows: MemorySink::<BasinRow>::default(), callback: progress, total: b, error: None };
    let ran = py.detach(|| basin_map::run_range(&map, a, b, &mut sink, &mut NoProgress, block));
    if let Err(e) = ran {
        return Err(runner_error(py, e, sink.error.take()));
    }
    columns(py, &map.components, &sink.rows.rows)
}

/// Newton's convergence region of the steady spiral at (m0, r_p1, tail), rows `start..stop`.
#[pyfunction]
#[pyo3(signature = (vehicle, m0, r_p1, tail, vary, method = "both", max_iterations = 50, block = 2048, start = 0, stop = None, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn _newton_region<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    m0: &Bound<'py, PyAny>,
    r_p1: &Bound<'py, PyAny>,
    tail: &Bound<'py, PyAny>,
    vary: &Bound<'py, PyDict>,
    method: &str,
    max_iterations: usize,
    block: u64,
    start: u64,
    stop: Option<u64>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let methods = match method {
        "plain" => vec![Method::Plain],
        "damped" => vec![Method::Damped],
        "both" => vec![Method::Plain, Method::Damped],
        m => return Err(bad(format!("method: \"{m}\" is not one of \"plain\", \"damped\", \"both\""))),
    };
    NewtonOptions { max_iterations, ..Default::default() }.validate().map_err(|e| bad(format!("max_iterations: {e}")))?;
    if block == 0 {
        return Err(bad("block: must be at least 1"));
    }
    let (model, controls, s) = target(py, vehicle, m0, r_p1, tail)?;
    let ax = axes::<GuessComponent>(vary)?;
    let map = RegionMap {
        model: &model,
        controls,
        target: s.state(),
        components: ax.iter().map(|x| x.1).collect(),
        sampling: Sampling::Grid(ax.iter().map(|(a, _)| a.clone()).collect()),
        methods,
        max_iterations,
    };
    let (a, b) = bounds(start, stop, map.sampling.len())?;
    let mut sink = Collect { rows: MemorySink::<RegionRow>::default(), callback: progress, total: b, error: None };
    let ran = py.detach(|| region_map::run_range(&map, a, b, &mut sink, &mut NoProgress, block));
    if let Err(e) = ran {
        return Err(runner_error(py, e, sink.error.take()));
    }
    columns(py, &map.layout(), &sink.rows.rows)
}
