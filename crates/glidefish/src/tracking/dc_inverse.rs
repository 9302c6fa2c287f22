//! A plain multivariable PI feedback for the 2-DOF loop, to exercise it independently of the
//! H∞ design: K(s) = (k_p + k_i/s)·G0⁻¹, with G0 = ∂y/∂u the DC gain of the spiral from
//! u = (r_p1, m0, δ) to y = (φ, θ, v1) at the operating spiral (the steady-state outputs'
//! sensitivity, by central differences of `equilibrium::spiral::solve`, each side
//! warm-started at the operating spiral). The loop gain is then (k_p + k_i/s)·I at DC: each
//! output's error is integrated at the rate k_i (1/s) through the control mix that moves
//! that output alone in steady state.
//!
//! Not the dissertation's controller (that is the H∞ design of §8.3.3); a classical
//! baseline feedback of the same shape (3 in, 3 out, continuous).

use nalgebra::DMatrix;

use crate::dynamics::Model;
use crate::equilibrium::spiral::{self, ansatz};
use crate::equilibrium::{EquilibriumError, NewtonOptions};
use crate::lti::{LtiError, StateSpace};

use super::feedforward::to_controls;

/// Why the DC-inverse feedback cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DcInverseError {
    #[error("the steady spiral near the operating point: {0}")]
    Spiral(#[from] EquilibriumError),
    #[error("the spiral's DC gain ∂(φ, θ, v1)/∂(r_p1, m0, δ) is singular")]
    Singular,
    #[error(transparent)]
    Lti(#[from] LtiError),
}

/// The steady spiral's outputs y = (φ, θ, v1) at u = (r_p1, m0, δ), and its unknowns.
fn outputs(model: &Model, u: &[f64; 3], guess: Option<[f64; 6]>) -> Result<([f64; 3], [f64; 6]), EquilibriumError> {
    let s = spiral::solve(model, to_controls(u), guess, &NewtonOptions::default())?;
    let (_, v, _) = ansatz(&s.state());
    Ok(([s.phi, s.theta, v[0]], s.state()))
}

/// G0 = ∂y/∂u at u0 by central differences (steps 0.1 mm, 0.1 g, 0.057°).
pub fn spiral_dc_gain(model: &Model, u0: &[f64; 3]) -> Result<DMatrix<f64>, EquilibriumError> {
    let (_, x0) = outputs(model, u0, None)?;
    let h = [1e-4, 1e-4, 1e-3];
    let mut g = DMatrix::zeros(3, 3);
    for j in 0..3 {
        let (mut up, mut dn) = (*u0, *u0);
        up[j] += h[j];
        dn[j] -= h[j];
        let (yp, _) = outputs(model, &up, Some(x0))?;
        let (yn, _) = outputs(model, &dn, Some(x0))?;
        for i in 0..3 {
            g[(i, j)] = (yp[i] - yn[i]) / (2.0 * h[j]);
        }
    }
    Ok(g)
}

/// K(s) = (k_p + k_i/s)·G0⁻¹ at the spiral of u0: states the three integrals of e.
pub fn dc_inverse_pi(model: &Model, u0: &[f64; 3], kp: f64, ki: f64) -> Result<StateSpace, DcInverseError> {
    let g = spiral_dc_gain(model, u0)?;
    let gi = g.try_inverse().ok_or(DcInverseError::Singular)?;
    Ok(StateSpace::new(DMatrix::zeros(3, 3), DMatrix::identity(3, 3) * ki, gi.clone(), gi * kp)?)
}

/// The default gains: k_p = 0.5, k_i = 0.2 1/s (the measured best of a few on the §8.4 run,
/// docs/tracking.md).
pub const DEFAULT_GAINS: (f64, f64) = (0.5, 0.2);
