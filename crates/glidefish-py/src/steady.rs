//! Steady motions from Python: `Vehicle.glide`, `Vehicle.spiral` and their results.

use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::record::{GlideRecord, SpiralRecord};
use glidefish::equilibrium::{glide as g, spiral as s, Damping, NewtonError, NewtonOptions};
use glidefish::units::Dimension;
use glidefish::vehicle::Control;
use numpy::{Complex64, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::opt_quantity;
use crate::errors::{bad, equilibrium, solve_error};
use crate::json::to_py;

/// The library's Newton options from keyword arguments, checked against its bounds.
pub fn newton_options(damping: &str, max_iterations: Option<usize>, tolerance: Option<f64>) -> PyResult<NewtonOptions> {
    let damping = match damping {
        "trust-region" => Damping::TrustRegion,
        "line-search" => Damping::LineSearch,
        "none" => Damping::None,
        other => return Err(bad(format!("damping: \"{other}\" is not one of \"trust-region\", \"line-search\", \"none\""))),
    };
    let d = NewtonOptions::default();
    let o = NewtonOptions { damping, max_iterations: max_iterations.unwrap_or(d.max_iterations), residual_tolerance: tolerance.unwrap_or(d.residual_tolerance), ..d };
    o.validate().map_err(|e| match e {
        NewtonError::InvalidOptions { field, value, allowed } => {
            let name = if field == "residual_tolerance" { "tolerance" } else { field };
            bad(format!("{name}: {value} is outside the allowed range (from {allowed})"))
        }
        e => bad(e.to_string()),
    })?;
    Ok(o)
}

fn check(py: Python<'_>, v: &glidefish::Vehicle, c: Control, x: f64, needed: bool) -> PyResult<()> {
    v.check_control(c, x).map_err(|e| if needed { solve_error(py, "out_of_range", format!("this motion needs {e}"), &[]) } else { bad(e.to_string()) })
}

fn eigen_array<'py>(py: Python<'py>, ev: &[glidefish::equilibrium::record::Eigenvalue]) -> Bound<'py, PyArray1<Complex64>> {
    PyArray1::from_vec(py, ev.iter().map(|e| Complex64::new(e.re, e.im)).collect())
}

fn need<'a, 'py>(v: Option<&'a Bound<'py, PyAny>>, name: &str, with: &str) -> PyResult<&'a Bound<'py, PyAny>> {
    v.filter(|x| !x.is_none()).ok_or_else(|| bad(format!("{name} is required with {with}")))
}

fn given(v: Option<&Bound<'_, PyAny>>) -> bool {
    v.is_some_and(|x| !x.is_none())
}

/// A steady glide with its stability and Newton diagnostics; the record's keys as attributes.
#[pyclass(module = "glidefish", frozen, name = "Glide")]
pub struct GlideResult {
    pub record: GlideRecord,
}

/// A steady spiral with its helix, stability and Newton diagnostics; the record's keys as attributes.
#[pyclass(module = "glidefish", frozen, name = "Spiral")]
pub struct SpiralResult {
    pub record: SpiralRecord,
}

pub fn glide(
    py: Python<'_>,
    vehicle: &glidefish::Vehicle,
    m0: Option<&Bound<'_, PyAny>>,
    r_p1: Option<&Bound<'_, PyAny>>,
    glide_angle: Option<&Bound<'_, PyAny>>,
    speed: Option<&Bound<'_, PyAny>>,
    opts: &NewtonOptions,
) -> PyResult<GlideResult> {
    let forward = given(m0) || given(r_p1);
    let inverse = given(glide_angle) || given(speed);
    let model = Model::new(vehicle);
    let gl = match (forward, inverse) {
        (true, true) => return Err(bad("give either m0 and r_p1, or glide_angle and speed, not both")),
        (false, false) => return Err(bad("give m0= and r_p1= (forward), e.g. m0=\"30g\", r_p1=\"0.5cm\", or glide_angle= and speed= (inverse)")),
        (true, false) => {
            let m0 = opt_quantity("m0", Some(need(m0, "m0", "r_p1")?), Dimension::MASS)?.unwrap_or_default();
            let rp1 = opt_quantity("r_p1", Some(need(r_p1, "r_p1", "m0")?), Dimension::LENGTH)?.unwrap_or_default();
            check(py, vehicle, Control::M0, m0, false)?;
            check(py, vehicle, Control::RP1, rp1, false)?;
            py.detach(|| g::solve(&model, Controls::new(m0, rp1, 0.0), None, opts)).map_err(|e| equilibrium(py, e))?
        }
        (false, true) => {
            let ga = opt_quantity("glide_angle", Some(need(glide_angle, "glide_angle", "speed")?), Dimension::ANGLE)?.unwrap_or_default();
            let v = opt_quantity("speed", Some(need(speed, "speed", "glide_angle")?), Dimension::SPEED)?.unwrap_or_default();
            let gl = py.detach(|| g::solve_inverse(&model, ga, v, opts)).map_err(|e| equilibrium(py, e))?;
            check(py, vehicle, Control::M0, gl.m0, true)?;
            check(py, vehicle, Control::RP1, gl.r_p1, true)?;
            gl
        }
    };
    let st = gl.stability(&model).map_err(|e| equilibrium(py, e))?;
    Ok(GlideResult { record: GlideRecord::new(&vehicle.name, &gl, &st) })
}

/// What `Vehicle.spiral` was asked.
pub struct SpiralAsk<'a, 'py> {
    pub m0: Option<&'a Bound<'py, PyAny>>,
    pub r_p1: Option<&'a Bound<'py, PyAny>>,
    pub tail: Option<&'a Bound<'py, PyAny>>,
    pub curvature: Option<&'a Bound<'py, PyAny>>,
    pub torsion: Option<&'a Bound<'py, PyAny>>,
    pub speed: Option<&'a Bound<'py, PyAny>>,
    pub turn: f64,
    pub as_printed: bool,
}

pub fn spiral(py: Python<'_>, vehicle: &glidefish::Vehicle, a: SpiralAsk<'_, '_>, opts: &NewtonOptions) -> PyResult<SpiralResult> {
    let forward = given(a.m0) || given(a.r_p1) || given(a.tail);
    let inverse = given(a.curvature) || given(a.torsion) || given(a.speed);
    let model = Model::new(vehicle);
    let mut inverse_iterations = None;
    let sp = match (forward, inverse) {
        (true, true) => return Err(bad("give either the controls (m0, r_p1, tail) or the helix (curvature, torsion, speed), not both")),
        (false, false) => return Err(bad("give the controls, e.g. m0=\"25g\", r_p1=\"0.3cm\", tail=\"45deg\", or the helix, e.g. curvature=\"1.2/m\", torsion=\"1.07/m\", speed=\"0.264m/s\"")),
        (true, false) => {
            let w = "the controls";
            let m0 = opt_quantity("m0", Some(need(a.m0, "m0", w)?), Dimension::MASS)?.unwrap_or_default();
            let rp1 = opt_quantity("r_p1", Some(need(a.r_p1, "r_p1", w)?), Dimension::LENGTH)?.unwrap_or_default();
            let tail = opt_quantity("tail", Some(need(a.tail, "tail", w)?), Dimension::ANGLE)?.unwrap_or_default();
            check(py, vehicle, Control::M0, m0, false)?;
            check(py, vehicle, Control::RP1, rp1, false)?;
            check(py, vehicle, Control::Tail, tail, false)?;
            py.detach(|| s::solve(&model, Controls::new(m0, rp1, tail), None, opts)).map_err(|e| equilibrium(py, e))?
        }
        (false, true) => {
            let w = "the helix";
            let k = opt_quantity("curvature", Some(need(a.curvature, "curvature", w)?), Dimension::PER_LENGTH)?.unwrap_or_default();
            let t = opt_quantity("torsion", Some(need(a.torsion, "torsion", w)?), Dimension::PER_LENGTH)?.unwrap_or_default();
            let v = opt_quantity("speed", Some(need(a.speed, "speed", w)?), Dimension::SPEED)?.unwrap_or_default();
            let turn = if a.turn < 0.0 { -1.0 } else { 1.0 };
            let inv = py.detach(|| s::solve_inverse(&model, k, t, v, turn, None, opts)).map_err(|e| equilibrium(py, e))?;
            let u = inv.spiral.controls;
            check(py, vehicle, Control::M0, u.m0, true)?;
            check(py, vehicle, Control::RP1, u.r_p1, true)?;
            check(py, vehicle, Control::Tail, u.tail, true)?;
            inverse_iterations = Some(inv.inverse_newton.iterations);
            inv.spiral
        }
    };
    let st = sp.stability(&model).map_err(|e| equilibrium(py, e))?;
    let printed = if a.as_printed { Some(sp.stability_as_printed(&model).map_err(|e| equilibrium(py, e))?) } else { None };
    Ok(SpiralResult { record: SpiralRecord { inverse_iterations, ..SpiralRecord::new(&vehicle.name, &sp, &st, printed.as_ref()) } })
}

/// The record's keys (the CLI's JSON keys) and values.
fn record_dict<'py, T: serde::Serialize>(py: Python<'py>, r: &T) -> PyResult<Bound<'py, PyDict>> {
    let v = serde_json::to_value(r).map_err(|e| bad(e.to_string()))?;
    to_py(py, &v)?.cast_into::<PyDict>().map_err(|e| bad(e.to_string()))
}

macro_rules! record_getattr {
    ($self:ident, $py:ident, $name:ident) => {{
        if $name.starts_with('_') {
            return Err(pyo3::exceptions::PyAttributeError::new_err($name.to_string()));
        }
        let d = record_dict($py, &$self.record)?;
        match d.get_item($name)? {
            Some(v) => Ok(v.unbind()),
            None => Err(pyo3::exceptions::PyAttributeError::new_err(format!("{}: no such key; keys: {}", $name, d.keys()))),
        }
    }};
}

#[pymethods]
impl GlideResult {
    /// Eigenvalues of the 8-state linearisation (1/s), a complex array.
    #[getter]
    fn eigenvalues<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        eigen_array(py, &self.record.stability.eigenvalues)
    }
    #[getter]
    fn m0_kg(&self) -> f64 {
        self.record.m0_kg
    }
    #[getter]
    fn r_p1_m(&self) -> f64 {
        self.record.r_p1_m
    }
    #[getter]
    fn theta_deg(&self) -> f64 {
        self.record.theta_deg
    }
    #[getter]
    fn alpha_deg(&self) -> f64 {
        self.record.alpha_deg
    }
    #[getter]
    #[allow(non_snake_case)]
    fn V_m_s(&self) -> f64 {
        self.record.speed_m_s
    }
    #[getter]
    fn glide_angle_deg(&self) -> f64 {
        self.record.glide_angle_deg
    }
    #[getter]
    fn stable(&self) -> bool {
        self.record.stability.stable
    }
    /// Every key of the record (as the CLI's `glide --format json`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        record_dict(py, &self.record)
    }
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        record_getattr!(self, py, name)
    }
    fn __repr__(&self) -> String {
        let r = &self.record;
        format!("Glide(m0_kg={}, r_p1_m={}, theta_deg={:.4}, V_m_s={:.5}, stable={})", r.m0_kg, r.r_p1_m, r.theta_deg, r.speed_m_s, r.stability.stable)
    }
}

#[pymethods]
impl SpiralResult {
    /// Eigenvalues of the 8-state linearisation (1/s), a complex array.
    #[getter]
    fn eigenvalues<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        eigen_array(py, &self.record.stability.eigenvalues)
    }
    /// The eigenvalues of the recipe (5.24) as printed (with `as_printed=True`), else None.
    #[getter]
    fn eigenvalues_as_printed<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<Complex64>>> {
        self.record.eigenvalues_as_printed.as_ref().map(|e| eigen_array(py, e))
    }
    #[getter]
    fn m0_kg(&self) -> f64 {
        self.record.m0_kg
    }
    #[getter]
    fn r_p1_m(&self) -> f64 {
        self.record.r_p1_m
    }
    #[getter]
    fn tail_deg(&self) -> f64 {
        self.record.tail_deg
    }
    #[getter]
    fn theta_deg(&self) -> f64 {
        self.record.theta_deg
    }
    #[getter]
    fn phi_deg(&self) -> f64 {
        self.record.phi_deg
    }
    #[getter]
    fn w3_rad_s(&self) -> f64 {
        self.record.w3_rad_s
    }
    #[getter]
    #[allow(non_snake_case)]
    fn V_m_s(&self) -> f64 {
        self.record.speed_m_s
    }
    #[getter]
    fn alpha_deg(&self) -> f64 {
        self.record.alpha_deg
    }
    #[getter]
    fn beta_deg(&self) -> f64 {
        self.record.beta_deg
    }
    #[getter]
    fn curvature_per_m(&self) -> f64 {
        self.record.curvature_per_m
    }
    #[getter]
    fn torsion_per_m(&self) -> f64 {
        self.record.torsion_per_m
    }
    #[getter]
    #[allow(non_snake_case)]
    fn R_m(&self) -> f64 {
        self.record.radius_m
    }
    #[getter]
    fn stable(&self) -> bool {
        self.record.stability.stable
    }
    #[getter]
    fn iterations(&self) -> usize {
        self.record.solve.iterations
    }
    #[getter]
    fn residual_norm(&self) -> f64 {
        self.record.solve.residual_norm
    }
    /// Every key of the record (as the CLI's `spiral --single --format json`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        record_dict(py, &self.record)
    }
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        record_getattr!(self, py, name)
    }
    fn __repr__(&self) -> String {
        let r = &self.record;
        format!(
            "Spiral(m0_kg={}, r_p1_m={}, tail_deg={}, theta_deg={:.4}, phi_deg={:.4}, V_m_s={:.5}, R_m={:.4}, stable={})",
            r.m0_kg, r.r_p1_m, r.tail_deg, r.theta_deg, r.phi_deg, r.speed_m_s, r.radius_m, r.stability.stable
        )
    }
}
