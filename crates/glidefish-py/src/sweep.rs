//! Sweeps of steady motions over numpy arrays, on all cores with the GIL released: a list of
//! points (the broadcast form; `equilibrium::sweep::{spiral_list, glide_list}`) or a
//! Cartesian grid (`spiral_grid`, `glide_grid`: solved in snake order, returned in C order).
//! The result is a dict of 1-D arrays; the Python layer reshapes it.

use glidefish::dynamics::Controls;
use glidefish::equilibrium::record::{GlideRecord, SpiralRecord};
use glidefish::equilibrium::sweep::{self, SweepError, SweepPoint};
use glidefish::equilibrium::EquilibriumError;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::vector;
use crate::errors::bad;
use crate::steady::newton_options;
use crate::vehicle::Vehicle;

fn sweep_err(e: SweepError) -> PyErr {
    bad(e.to_string())
}

/// Columns of a sweep: name → values, plus `converged` and `error` (None where solved).
struct Columns {
    names: &'static [&'static str],
    values: Vec<Vec<f64>>,
    stable: Vec<bool>,
    converged: Vec<bool>,
    errors: Vec<Option<String>>,
}

impl Columns {
    fn new(names: &'static [&'static str], n: usize) -> Self {
        Columns { names, values: vec![Vec::with_capacity(n); names.len()], stable: Vec::with_capacity(n), converged: Vec::with_capacity(n), errors: Vec::with_capacity(n) }
    }
    fn push(&mut self, row: Result<([f64; 32], bool), &EquilibriumError>) {
        match row {
            Ok((vals, stable)) => {
                for (c, v) in self.values.iter_mut().zip(vals) {
                    c.push(v);
                }
                self.stable.push(stable);
                self.converged.push(true);
                self.errors.push(None);
            }
            Err(e) => {
                for c in &mut self.values {
                    c.push(f64::NAN);
                }
                self.stable.push(false);
                self.converged.push(false);
                self.errors.push(Some(e.to_string()));
            }
        }
    }
    fn into_dict<'py>(self, py: Python<'py>, inputs: &[(&str, Vec<f64>)]) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in inputs {
            d.set_item(*k, PyArray1::from_vec(py, v.clone()))?;
        }
        for (k, v) in self.names.iter().zip(self.values) {
            d.set_item(*k, PyArray1::from_vec(py, v))?;
        }
        d.set_item("stable", PyArray1::from_vec(py, self.stable))?;
        d.set_item("converged", PyArray1::from_vec(py, self.converged))?;
        let np = py.import("numpy")?;
        d.set_item("error", np.call_method1("array", (self.errors, "object"))?)?;
        Ok(d)
    }
}

const SPIRAL_COLUMNS: &[&str] = &[
    "theta_deg",
    "phi_deg",
    "w3_rad_s",
    "V_m_s",
    "alpha_deg",
    "beta_deg",
    "V_vertical_m_s",
    "R_m",
    "curvature_per_m",
    "torsion_per_m",
    "V_vertical_dissertation_m_s",
    "R_dissertation_m",
    "max_re_eigenvalue_per_s",
    "slowest_time_constant_s",
    "iterations",
    "residual_norm",
];

fn spiral_row(r: &SpiralRecord) -> ([f64; 32], bool) {
    let mut v = [f64::NAN; 32];
    let max_re = r.stability.eigenvalues.iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max);
    let vals = [
        r.theta_deg,
        r.phi_deg,
        r.w3_rad_s,
        r.speed_m_s,
        r.alpha_deg,
        r.beta_deg,
        r.vertical_speed_m_s,
        r.radius_m,
        r.curvature_per_m,
        r.torsion_per_m,
        r.vertical_speed_dissertation_m_s,
        r.radius_dissertation_m,
        max_re,
        r.stability.slowest_time_constant_s.unwrap_or(f64::NAN),
        r.solve.iterations as f64,
        r.solve.residual_norm,
    ];
    v[..vals.len()].copy_from_slice(&vals);
    (v, r.stability.stable)
}

const GLIDE_COLUMNS: &[&str] = &["V_m_s", "alpha_deg", "theta_deg", "glide_angle_deg", "V_h_m_s", "V_v_m_s", "max_re_eigenvalue_per_s", "slowest_time_constant_s", "iterations", "residual_norm"];

fn glide_row(r: &GlideRecord) -> ([f64; 32], bool) {
    let mut v = [f64::NAN; 32];
    let max_re = r.stability.eigenvalues.iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max);
    let vals = [
        r.speed_m_s,
        r.alpha_deg,
        r.theta_deg,
        r.glide_angle_deg,
        r.horizontal_speed_m_s,
        r.vertical_speed_m_s,
        max_re,
        r.stability.slowest_time_constant_s.unwrap_or(f64::NAN),
        r.solve.iterations as f64,
        r.solve.residual_norm,
    ];
    v[..vals.len()].copy_from_slice(&vals);
    (v, r.stability.stable)
}

/// Steady spirals at the points (m0[i], r_p1[i], tail[i]) (`grid=False`, SI, equal lengths) or
/// over the grid m0 × r_p1 × tail (`grid=True`, rows in C order, m0 outermost).
#[pyfunction]
#[pyo3(signature = (vehicle, m0, r_p1, tail, grid, damping = "trust-region", max_iterations = None, tolerance = None))]
#[allow(clippy::too_many_arguments)]
pub fn _sweep_spiral<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    m0: &Bound<'py, PyAny>,
    r_p1: &Bound<'py, PyAny>,
    tail: &Bound<'py, PyAny>,
    grid: bool,
    damping: &str,
    max_iterations: Option<usize>,
    tolerance: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let opts = newton_options(damping, max_iterations, tolerance)?;
    let (m0, rp1, tail) = (vector("m0", m0, None)?, vector("r_p1", r_p1, None)?, vector("tail", tail, None)?);
    let v = vehicle.vehicle();
    let points = if grid {
        // the library returns the grid in C order (m0 outermost)
        py.detach(|| sweep::spiral_grid(v, &m0, &rp1, &tail, &opts)).map_err(sweep_err)?
    } else {
        if m0.len() != rp1.len() || m0.len() != tail.len() {
            return Err(bad(format!("m0, r_p1, tail: the point lists have lengths {}, {}, {}; they must be equal", m0.len(), rp1.len(), tail.len())));
        }
        let u: Vec<Controls> = (0..m0.len()).map(|i| Controls::new(m0[i], rp1[i], tail[i])).collect();
        py.detach(|| sweep::spiral_list(v, &u, &opts)).map_err(sweep_err)?
    };
    spiral_dict(py, &points)
}

/// Spiral sweep points as the dict of columns.
fn spiral_dict<'py>(py: Python<'py>, points: &[SweepPoint<SpiralRecord>]) -> PyResult<Bound<'py, PyDict>> {
    let mut cols = Columns::new(SPIRAL_COLUMNS, points.len());
    let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
    for p in points {
        a.push(p.controls.m0);
        b.push(p.controls.r_p1);
        c.push(p.controls.tail);
        cols.push(p.outcome.as_ref().map(spiral_row));
    }
    cols.into_dict(py, &[("m0_kg", a), ("r_p1_m", b), ("tail_rad", c)])
}

/// Steady glides at the points (m0[i], r_p1[i]) or over the grid m0 × r_p1 (C order).
#[pyfunction]
#[pyo3(signature = (vehicle, m0, r_p1, grid, damping = "trust-region", max_iterations = None, tolerance = None))]
#[allow(clippy::too_many_arguments)]
pub fn _sweep_glide<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    m0: &Bound<'py, PyAny>,
    r_p1: &Bound<'py, PyAny>,
    grid: bool,
    damping: &str,
    max_iterations: Option<usize>,
    tolerance: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let opts = newton_options(damping, max_iterations, tolerance)?;
    let (m0, rp1) = (vector("m0", m0, None)?, vector("r_p1", r_p1, None)?);
    let v = vehicle.vehicle();
    let points = if grid {
        py.detach(|| sweep::glide_grid(v, &m0, &rp1, &opts)).map_err(sweep_err)?
    } else {
        if m0.len() != rp1.len() {
            return Err(bad(format!("m0, r_p1: the point lists have lengths {}, {}; they must be equal", m0.len(), rp1.len())));
        }
        let u: Vec<(f64, f64)> = m0.iter().copied().zip(rp1.iter().copied()).collect();
        py.detach(|| sweep::glide_list(v, &u, &opts)).map_err(sweep_err)?
    };
    let mut cols = Columns::new(GLIDE_COLUMNS, points.len());
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for p in &points {
        a.push(p.controls.m0);
        b.push(p.controls.r_p1);
        cols.push(p.outcome.as_ref().map(glide_row));
    }
    cols.into_dict(py, &[("m0_kg", a), ("r_p1_m", b)])
}

/// The repair pass of `equilibrium::sweep::spirals_parallel` across the boundary of two
/// parts of a distributed sweep: the predecessor chain `chain_*` is solved again as the
/// library solved it (`sweep::spirals`, deterministic), then each point of `next_*` in turn
/// from its predecessor's solution (`spiral::solve_from`, as the library's retry), stopping
/// at the first that fails. The rows of the points repaired (possibly none).
#[pyfunction]
#[pyo3(signature = (vehicle, chain_m0, chain_r_p1, chain_tail, next_m0, next_r_p1, next_tail, damping = "trust-region", max_iterations = None, tolerance = None))]
#[allow(clippy::too_many_arguments)]
pub fn _spiral_repair<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    chain_m0: &Bound<'py, PyAny>,
    chain_r_p1: &Bound<'py, PyAny>,
    chain_tail: &Bound<'py, PyAny>,
    next_m0: &Bound<'py, PyAny>,
    next_r_p1: &Bound<'py, PyAny>,
    next_tail: &Bound<'py, PyAny>,
    damping: &str,
    max_iterations: Option<usize>,
    tolerance: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    use glidefish::equilibrium::{spiral, Start};
    let opts = newton_options(damping, max_iterations, tolerance)?;
    let pts = |a: Vec<f64>, b: Vec<f64>, c: Vec<f64>| -> Vec<Controls> { (0..a.len().min(b.len()).min(c.len())).map(|i| Controls::new(a[i], b[i], c[i])).collect() };
    let chain = pts(vector("chain_m0", chain_m0, None)?, vector("chain_r_p1", chain_r_p1, None)?, vector("chain_tail", chain_tail, None)?);
    let next = pts(vector("next_m0", next_m0, None)?, vector("next_r_p1", next_r_p1, None)?, vector("next_tail", next_tail, None)?);
    let v = vehicle.vehicle();
    let model = glidefish::dynamics::Model::new(v);
    let repaired = py.detach(|| {
        let mut out = Vec::new();
        let Some(Ok(mut prev)) = sweep::spirals(&model, &chain, &opts).pop() else { return out };
        for &u in &next {
            let Ok(s) = spiral::solve_from(&model, u, prev.state(), &opts, Start::Continuation { from: "the previous sweep point".into(), steps: 1 }) else { break };
            out.push(SweepPoint { controls: u, outcome: s.stability(&model).map(|st| SpiralRecord::new(&v.name, &s, &st, None)) });
            prev = s;
        }
        out
    });
    spiral_dict(py, &repaired)
}
