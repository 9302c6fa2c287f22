//! `glidefish.Model`: the 6-DOF vector field of Chapter 3 (eqs 3.1–3.14) and its exact
//! Jacobians (forward-mode AD), on numpy arrays. The state is x = (b, q, v, ω): position (m),
//! unit quaternion body → inertial (scalar first), body velocity (m/s), body rate (rad/s);
//! the controls u = (m0 kg, r_p1 m, δ rad).

use glidefish::dynamics::{state_from_euler, Controls, Model, State, N};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::convert::vector;

#[pyclass(module = "glidefish", frozen, name = "Model")]
pub struct PyModel {
    model: Model,
}

impl PyModel {
    pub fn new(v: &glidefish::Vehicle) -> Self {
        PyModel { model: Model::new(v) }
    }
}

fn args(x: &Bound<'_, PyAny>, u: &Bound<'_, PyAny>) -> PyResult<(State, Controls)> {
    let x = vector("x", x, Some(N))?;
    let u = vector("u", u, Some(3))?;
    // the rotation of (3.1) is that of a unit quaternion: another norm is a wrong state, not a
    // state the field can be evaluated at (1e-4 leaves room for finite-difference steps)
    let qn = (x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]).sqrt();
    if !((qn - 1.0).abs() <= 1e-4) {
        return Err(crate::errors::bad(format!("x[3:7]: the quaternion (body → inertial, scalar first) must have unit norm (got |q| = {qn}); Model.state builds x from Euler angles")));
    }
    Ok((State::from_column_slice(&x), Controls::new(u[0], u[1], u[2])))
}

#[pymethods]
impl PyModel {
    /// ẋ = f(x, u): `x` of shape (13,), `u` = (m0, r_p1, tail) in SI.
    fn field<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>, u: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (x, u) = args(x, u)?;
        Ok(PyArray1::from_slice(py, self.model.field(&x, &u).as_slice()))
    }

    /// (∂f/∂x of shape (13, 13), ∂f/∂u of shape (13, 3)), exact (automatic differentiation).
    fn jacobian<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>, u: &Bound<'py, PyAny>) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>)> {
        let (x, u) = args(x, u)?;
        let (_, a) = self.model.jacobian_state(&x, &u);
        let (_, b) = self.model.jacobian_controls(&x, &u);
        let rows = |m: &dyn Fn(usize, usize) -> f64, c: usize| (0..N).map(|i| (0..c).map(|j| m(i, j)).collect::<Vec<f64>>()).collect::<Vec<_>>();
        let a = PyArray2::from_vec2(py, &rows(&|i, j| a[(i, j)], N)).map_err(|e| crate::errors::bad(e.to_string()))?;
        let b = PyArray2::from_vec2(py, &rows(&|i, j| b[(i, j)], 3)).map_err(|e| crate::errors::bad(e.to_string()))?;
        Ok((a, b))
    }

    /// The state (13,) from position (m), Euler angles φ, θ, ψ (rad), body velocity (m/s) and
    /// body rate (rad/s).
    #[staticmethod]
    #[pyo3(signature = (position, phi, theta, psi, velocity, rate))]
    fn state<'py>(py: Python<'py>, position: &Bound<'py, PyAny>, phi: f64, theta: f64, psi: f64, velocity: &Bound<'py, PyAny>, rate: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let p = vector("position", position, Some(3))?;
        let v = vector("velocity", velocity, Some(3))?;
        let w = vector("rate", rate, Some(3))?;
        let x = state_from_euler([p[0], p[1], p[2]], phi, theta, psi, [v[0], v[1], v[2]], [w[0], w[1], w[2]]);
        Ok(PyArray1::from_slice(py, x.as_slice()))
    }
}
