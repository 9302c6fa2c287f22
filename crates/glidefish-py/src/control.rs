//! The Chapter 6 flight code as Python objects with a `step` method: the passivity-based
//! glide controller (6.27)–(6.30), the P/PI baselines of §6.4.3, and the output observer
//! (6.34)–(6.37), each on the sagittal model of §6.2.3 (`SagittalParams::CHAPTER6`) about
//! its open-loop equilibrium. The code that steps is the flight code itself
//! (`glidefish_control`).

use glidefish::sagittal::closed_loop::passivity_design;
use glidefish::sagittal::observer::{design, ObserverSettings};
use glidefish::sagittal::{SagittalModel, SagittalParams};
use glidefish_control::glide::{GlideController, GlideMeasurement};
use glidefish_control::observer::OutputObserver;
use glidefish_control::passivity::PassivityController as Passivity;
use glidefish_control::pid::{PiController as Pi, PiGains};
use glidefish::units::Dimension;
use numpy::PyArray1;
use pyo3::prelude::*;
use std::sync::Mutex;

use crate::convert::{opt_quantity, vector};
use crate::errors::bad;

fn chapter6() -> PyResult<(SagittalModel, glidefish::sagittal::Equilibrium)> {
    let m = SagittalModel::new(SagittalParams::CHAPTER6).map_err(|e| bad(e.to_string()))?;
    let eq = m.equilibrium().map_err(|e| bad(e.to_string()))?;
    Ok((m, eq))
}

fn finite(name: &str, x: f64) -> PyResult<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(bad(format!("{name}: {x} is not a finite number")))
    }
}

fn lock<T>(m: &Mutex<T>) -> PyResult<std::sync::MutexGuard<'_, T>> {
    m.lock().map_err(|_| bad("the controller panicked in an earlier call"))
}

/// One tick of a glide controller: the command for speed V (m/s) and glide angle θ_g (rad) at t (s).
fn glide_step(c: &Mutex<impl GlideController>, speed: f64, glide_angle: f64, t: f64) -> PyResult<f64> {
    let m = GlideMeasurement { speed: finite("speed", speed)?, glide_angle: finite("glide_angle", glide_angle)? };
    Ok(lock(c)?.update(&m, finite("t", t)?))
}

/// The passivity-based glide controller (6.30) with gain K_C on the Chapter 6 model.
#[pyclass(module = "glidefish.control", name = "PassivityController")]
pub struct PyPassivity {
    inner: Mutex<Passivity>,
    design: glidefish_control::passivity::PassivityDesign,
}

#[pymethods]
impl PyPassivity {
    #[new]
    #[pyo3(signature = (k_c = 1.0))]
    fn new(k_c: f64) -> PyResult<Self> {
        let (m, eq) = chapter6()?;
        let d = passivity_design(&m, &eq, k_c).map_err(|e| bad(e.to_string()))?;
        Ok(PyPassivity { inner: Mutex::new(Passivity::new(d)), design: d })
    }
    /// The command u_δ (rad) for speed V (m/s) and glide angle θ_g (rad) at time t (s).
    fn step(&self, speed: f64, glide_angle: f64, t: f64) -> PyResult<f64> {
        glide_step(&self.inner, speed, glide_angle, t)
    }
    fn reset(&self) -> PyResult<()> {
        lock(&self.inner)?.reset();
        Ok(())
    }
    /// The equilibrium the design holds: V_e (m/s), θ_ge (rad), α_e (rad).
    #[getter]
    fn equilibrium(&self) -> (f64, f64, f64) {
        (self.design.v_e, self.design.theta_ge, self.design.alpha_e)
    }
    #[getter]
    fn k_c(&self) -> f64 {
        self.design.k_c
    }
}

/// The P/PI glide-angle baseline (§6.4.3): u_δ = −K_p e − K_i ∫e, |u_δ| ≤ u_max, anti-windup;
/// e = θ_g − reference. `k_i=0` is the P law.
#[pyclass(module = "glidefish.control", name = "PiController")]
pub struct PyPi {
    inner: Mutex<Pi>,
}

#[pymethods]
impl PyPi {
    #[new]
    #[pyo3(signature = (reference, k_p = 0.5, k_i = 0.1, u_max = None))]
    fn new(reference: &Bound<'_, PyAny>, k_p: f64, k_i: f64, u_max: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let r = opt_quantity("reference", Some(reference), Dimension::ANGLE)?.unwrap_or_default();
        let u_max = opt_quantity("u_max", u_max, Dimension::ANGLE)?.unwrap_or(45f64.to_radians());
        let gains = PiGains { k_p, k_i, u_max };
        Ok(PyPi { inner: Mutex::new(Pi::new(gains, r).map_err(|e| bad(e.to_string()))?) })
    }
    /// The command u_δ (rad) for speed V (m/s) and glide angle θ_g (rad) at time t (s).
    fn step(&self, speed: f64, glide_angle: f64, t: f64) -> PyResult<f64> {
        glide_step(&self.inner, speed, glide_angle, t)
    }
    fn reset(&self) -> PyResult<()> {
        lock(&self.inner)?.reset();
        Ok(())
    }
    /// The integral of the error (rad·s).
    #[getter]
    fn integral(&self) -> PyResult<f64> {
        Ok(lock(&self.inner)?.integral())
    }
}

/// The output observer (6.34)–(6.35) of the Chapter 6 model, gain H0 from the filter
/// Riccati equation (6.36)–(6.37) with Q = diag(q) and R = r; state (V, θ_g, α, ω2).
#[pyclass(module = "glidefish.control", name = "Observer")]
pub struct PyObserver {
    inner: Mutex<OutputObserver<SagittalModel, 4>>,
    gain: [f64; 4],
}

#[pymethods]
impl PyObserver {
    #[new]
    #[pyo3(signature = (q = None, r = None, x0 = None, max_step = 0.005))]
    fn new(q: Option<&Bound<'_, PyAny>>, r: Option<f64>, x0: Option<&Bound<'_, PyAny>>, max_step: f64) -> PyResult<Self> {
        let (m, eq) = chapter6()?;
        let mut settings = ObserverSettings::default();
        if let Some(q) = q {
            let v = vector("q", q, Some(4))?;
            settings.q = [v[0], v[1], v[2], v[3]];
        }
        if let Some(r) = r {
            settings.r = r;
        }
        let d = design(&m, &eq, &settings).map_err(|e| bad(e.to_string()))?;
        let x0 = match x0 {
            Some(x) => {
                let v = vector("x0", x, Some(4))?;
                [v[0], v[1], v[2], v[3]]
            }
            None => eq.x,
        };
        let o = d.observer(m, x0, max_step).map_err(|e| bad(e.to_string()))?;
        Ok(PyObserver { gain: o.gain(), inner: Mutex::new(o) })
    }
    /// Advance to time t (s) with the measured pitch θ (rad) and the applied u_δ (rad); the
    /// estimate (V, θ_g, α, ω2).
    fn step<'py>(&self, py: Python<'py>, t: f64, pitch: f64, u_applied: f64) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = lock(&self.inner)?.update(t, pitch, u_applied).map_err(|e| bad(e.to_string()))?;
        Ok(PyArray1::from_slice(py, &x))
    }
    /// The gain H0 (4,).
    #[getter]
    fn gain<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.gain)
    }
    #[getter]
    fn estimate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(PyArray1::from_slice(py, &lock(&self.inner)?.estimate()))
    }
}
