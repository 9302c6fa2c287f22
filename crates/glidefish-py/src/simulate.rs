//! `glidefish.simulate`: the 6-DOF simulation with the CLI's options (a scenario file or text
//! for schedules, the initial state, tolerances, stop rules, currents and disturbances, and
//! keyword overrides as the CLI's flags override a scenario), returning the trajectory as
//! arrays keyed like the CSV columns (`sim::record::SampleRecord::COLUMNS`).

use glidefish::sim::record::{SampleRecord, WIDTH};
use glidefish::sim::scenario::{self, default_controls, Scenario};
use glidefish::sim::summary::RunSummary;
use glidefish::sim::motion::ClassifyOptions;
use glidefish::sim::{rate_about_vertical, InitialState, Schedule, Simulator};
use glidefish::units::Dimension;
use glidefish::vehicle::Control;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::convert::{opt_quantity, quantity};
use crate::errors::{bad, simulation};
use crate::json::to_py;
use crate::vehicle::Vehicle;

/// A control's value: a quantity (constant) or a schedule `[(t, value), ...]` (piecewise
/// linear between the knots, held after the last).
fn schedule(field: &str, v: &Bound<'_, PyAny>, dim: Dimension) -> PyResult<Schedule> {
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut knots = Vec::new();
        for (i, k) in v.try_iter()?.enumerate() {
            let k = k?;
            let pair: Vec<Bound<'_, PyAny>> = k.try_iter().and_then(|it| it.collect::<PyResult<Vec<_>>>()).map_err(|_| bad(format!("{field}[{i}]: expected a pair (t, value)")))?;
            if pair.len() != 2 {
                return Err(bad(format!("{field}[{i}]: expected a pair (t, value), got {} items", pair.len())));
            }
            knots.push((quantity(&format!("{field}[{i}] t"), &pair[0], Dimension::TIME)?, quantity(&format!("{field}[{i}] value"), &pair[1], dim)?));
        }
        return Schedule::piecewise_linear(knots).map_err(|e| bad(format!("{field}: {e}")));
    }
    Ok(Schedule::constant(quantity(field, v, dim)?))
}

/// The keyword arguments of `simulate`.
pub struct Ask<'a, 'py> {
    pub m0: Option<&'a Bound<'py, PyAny>>,
    pub r_p1: Option<&'a Bound<'py, PyAny>>,
    pub tail: Option<&'a Bound<'py, PyAny>>,
    pub duration: Option<&'a Bound<'py, PyAny>>,
    pub sample: Option<&'a Bound<'py, PyAny>>,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    pub theta0: Option<&'a Bound<'py, PyAny>>,
    pub phi0: Option<&'a Bound<'py, PyAny>>,
    pub speed0: Option<&'a Bound<'py, PyAny>>,
    pub yaw_rate0: Option<&'a Bound<'py, PyAny>>,
    pub depth_limit: Option<&'a Bound<'py, PyAny>>,
    pub stop_at_surface: bool,
}

fn some<'a, 'py>(v: Option<&'a Bound<'py, PyAny>>) -> Option<&'a Bound<'py, PyAny>> {
    v.filter(|x| !x.is_none())
}

/// The scenario: from a file (a vehicle it names relative to the file), from text, or none.
fn load_scenario(path: Option<std::path::PathBuf>, text: Option<String>) -> PyResult<Scenario> {
    match (path, text) {
        (Some(_), Some(_)) => Err(bad("scenario, scenario_text: give one, not both")),
        (Some(p), None) => {
            let text = glidefish::files::input::read_text(&p).map_err(|e| bad(format!("scenario: {e}")))?;
            let mut sc = scenario::parse_str(&text, &p.display().to_string()).map_err(|e| bad(e.to_string()))?;
            sc.vehicle = sc.vehicle.map(|v| {
                let candidate = p.parent().unwrap_or(std::path::Path::new(".")).join(&v);
                if v.ends_with(".toml") && candidate.exists() {
                    candidate.display().to_string()
                } else {
                    v
                }
            });
            Ok(sc)
        }
        (None, Some(t)) => scenario::parse_str(&t, "<scenario_text>").map_err(|e| bad(e.to_string())),
        (None, None) => Ok(Scenario::default()),
    }
}

#[allow(clippy::too_many_arguments)]
pub fn run<'py>(py: Python<'py>, vehicle: Option<&Vehicle>, scenario_path: Option<std::path::PathBuf>, scenario_text: Option<String>, a: Ask<'_, 'py>, summary: bool) -> PyResult<(Bound<'py, PyDict>, Option<Bound<'py, PyAny>>)> {
    let sc = load_scenario(scenario_path, scenario_text)?;
    let owned;
    let vehicle = match (vehicle, &sc.vehicle) {
        (Some(v), _) => v,
        (None, Some(name)) => {
            owned = crate::vehicle_resolve(name).map_err(|e| bad(format!("{}: vehicle = \"{name}\": {e}", sc.at("vehicle"))))?;
            &owned
        }
        (None, None) => {
            owned = crate::vehicle_resolve("miniature-glider")?;
            &owned
        }
    };
    let v = vehicle.vehicle();
    let mut sched = sc.controls.clone().unwrap_or_else(default_controls);
    let given = [(Control::M0, some(a.m0)), (Control::RP1, some(a.r_p1)), (Control::Tail, some(a.tail))];
    if let Some(x) = given[0].1 {
        sched.m0 = schedule("m0", x, Dimension::MASS)?;
    }
    if let Some(x) = given[1].1 {
        sched.r_p1 = schedule("r_p1", x, Dimension::LENGTH)?;
    }
    if let Some(x) = given[2].1 {
        sched.tail = schedule("tail", x, Dimension::ANGLE)?;
    }
    for (c, g) in given {
        if g.is_none() {
            sc.check_control(v, c).map_err(|e| bad(e.to_string()))?;
        }
    }
    for (c, s) in [(Control::M0, &sched.m0), (Control::RP1, &sched.r_p1), (Control::Tail, &sched.tail)] {
        for &(t, u) in s.knots() {
            v.check_control(c, u).map_err(|e| bad(format!("{}: {e}, commanded at t = {t} s", c.name())))?;
        }
    }
    let mut init = sc.initial.unwrap_or_else(InitialState::dissertation_spiral_start);
    if let Some(x) = opt_quantity("theta0", some(a.theta0), Dimension::ANGLE)? {
        init.theta = x;
    }
    if let Some(x) = opt_quantity("phi0", some(a.phi0), Dimension::ANGLE)? {
        init.phi = x;
    }
    if let Some(x) = opt_quantity("speed0", some(a.speed0), Dimension::SPEED)? {
        init.velocity = [x, 0.0, 0.0];
    }
    if some(a.yaw_rate0).is_some() || some(a.theta0).is_some() || some(a.phi0).is_some() {
        let r = opt_quantity("yaw_rate0", some(a.yaw_rate0), Dimension::ANGULAR_RATE)?.unwrap_or_else(|| init.vertical_rate());
        init.rate = rate_about_vertical(init.phi, init.theta, r);
    }
    let mut cfg = sc.config.clone().unwrap_or_default();
    if let Some(x) = opt_quantity("duration", some(a.duration), Dimension::TIME)? {
        cfg.duration = x;
    }
    if let Some(x) = opt_quantity("sample", some(a.sample), Dimension::TIME)? {
        cfg.sample_interval = x;
    }
    for (name, val, lo, hi) in [("rtol", a.rtol, scenario::MIN_RTOL, scenario::MAX_RTOL), ("atol", a.atol, scenario::MIN_ATOL, scenario::MAX_ATOL)] {
        if let Some(x) = val {
            if !(x >= lo && x <= hi) {
                return Err(bad(format!("{name}: {x:e} must lie in [{lo:e}, {hi}]")));
            }
        }
    }
    cfg.integrator.rtol = a.rtol.unwrap_or(cfg.integrator.rtol);
    cfg.integrator.atol = a.atol.unwrap_or(cfg.integrator.atol);
    if let Some(zl) = opt_quantity("depth_limit", some(a.depth_limit), Dimension::LENGTH)? {
        if !(zl > init.position[2]) {
            return Err(bad(format!("depth_limit: {zl} m must be deeper than the starting depth {} m (depth is positive down)", init.position[2])));
        }
        cfg.stop.depth_limit = Some(zl);
    }
    cfg.stop.surfacing |= a.stop_at_surface;
    if !(cfg.duration > 0.0 && cfg.duration <= scenario::MAX_DURATION) {
        return Err(bad(format!("duration: must be greater than 0 s and at most {:e} s (got {} s)", scenario::MAX_DURATION, cfg.duration)));
    }
    if sc.disturbance.is_some_and(|d| d.random_walk.is_some()) {
        return Err(bad(format!("{}: disturbance.random_walk: a random walk is sampled at the ticks of a closed loop; simulate runs open loop", sc.at("disturbance.random_walk"))));
    }
    let sim = Simulator::new(v).in_current(sc.current.clone().unwrap_or_default()).with_disturbance(sc.disturbance.unwrap_or_default());
    let (traj, rs) = py.detach(|| {
        let traj = sim.simulate(&init, &sched, &cfg)?;
        let rs = summary.then(|| RunSummary::new(&v.name, &sim.model, &traj, &sched, &ClassifyOptions::default()));
        Ok::<_, glidefish::sim::SimError>((traj, rs))
    })
    .map_err(|e| simulation(py, &v.name, e))?;
    let n = traj.samples.len();
    let mut cols: Vec<Vec<f64>> = vec![Vec::with_capacity(n); WIDTH];
    for smp in &traj.samples {
        for (c, x) in cols.iter_mut().zip(SampleRecord::new(smp).values()) {
            c.push(x);
        }
    }
    let d = PyDict::new(py);
    for (k, c) in SampleRecord::COLUMNS.iter().zip(cols) {
        d.set_item(*k, PyArray1::from_vec(py, c))?;
    }
    let s = match rs {
        Some(rs) => Some(to_py(py, &serde_json::to_value(&rs).map_err(|e| bad(e.to_string()))?)?),
        None => None,
    };
    Ok((d, s))
}
