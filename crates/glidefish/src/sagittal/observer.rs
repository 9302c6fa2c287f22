//! Design of the nonlinear observer of §6.3: the linearisation A0, C0 at the equilibrium,
//! the filter Riccati equation (6.36) A0 P + P A0ᵀ + Q − P C0ᵀ R⁻¹ C0 P = 0, the gain
//! H0 = P C0ᵀ R⁻¹ (6.37), the observability of (A0, C0) and the error dynamics A0 − H0 C0
//! (6.41). The observer itself is the state machine [`crate::control::observer::OutputObserver`];
//! the sagittal model implements its [`ObserverModel`] here (output: the pitch θ = θ_g + α).
//!
//! The dissertation gives R = 0.1 as "the measurement noise variance" and leaves Q and the
//! units open. Here Q and R are the intensities of continuous white process and
//! measurement noise in the state units of (V, θ_g, α, ω2) (SI: m/s, rad, rad, rad/s), so
//! Q has units (state unit)²/s and R rad²·s; both are inputs ([`ObserverSettings`]) with
//! documented defaults. For measurements sampled at f_s with per-sample variance σ², the
//! equivalent intensity is σ²/f_s.

use nalgebra::{Complex, DMatrix, SMatrix};

use super::model::{Equilibrium, SagittalModel};
use super::nondim::printed_observer_a0;
use super::SagittalError;
use crate::control::observer::{ObserverModel, OutputObserver};
use crate::lti::{self, KalmanRank, Residual};

/// C0 of §6.3: the measured output is the pitch θ = θ_g + α.
pub const C0: [f64; 4] = [0.0, 1.0, 1.0, 0.0];

impl ObserverModel<4> for SagittalModel {
    fn field(&self, x: &[f64; 4], u: f64) -> [f64; 4] {
        self.field_f64(x, u)
    }
    /// The pitch θ = θ_g + α (6.35).
    fn output(&self, x: &[f64; 4]) -> f64 {
        x[1] + x[2]
    }
}

/// Weights of the filter Riccati equation (6.36).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ObserverSettings {
    /// Diagonal of Q: process-noise intensities of (V, θ_g, α, ω2) in
    /// ((m/s)²/s, rad²/s, rad²/s, (rad/s)²/s).
    pub q: [f64; 4],
    /// R: measurement-noise intensity of the pitch (rad²·s).
    pub r: f64,
}

impl Default for ObserverSettings {
    /// R = 0.1 (the value of §6.3) and Q = diag(1e-3, 1e-2, 1e-2, 1e-1) (a choice of this
    /// project; the dissertation does not print Q). With the Chapter 6 model this places the
    /// error dynamics A0 − H0C0 at about −0.39 ± 0.10i, −2.8 and −5.0 1/s: the slow (phugoid)
    /// error decays about four times faster than the plant's own phugoid (−0.09 ± 0.23i), while
    /// a pitch noise of variance 0.1 rad² per sample at 50 Hz still leaves a glide-angle error
    /// of only about 1.3° RMS (ten times more Q roughly doubles that for little gain in speed;
    /// see `docs/chapter6.md`).
    fn default() -> Self {
        ObserverSettings { q: [1e-3, 1e-2, 1e-2, 1e-1], r: 0.1 }
    }
}

impl ObserverSettings {
    pub fn validate(&self) -> Result<(), SagittalError> {
        if let Some(&q) = self.q.iter().find(|q| !(q.is_finite() && **q >= 0.0)) {
            return Err(SagittalError::InvalidSetting { field: "observer q", value: q, allowed: "each diagonal entry of Q must be finite and ≥ 0" });
        }
        if !(self.r.is_finite() && self.r > 0.0) {
            return Err(SagittalError::InvalidSetting { field: "observer r", value: self.r, allowed: "must be positive and finite (rad²·s)" });
        }
        Ok(())
    }
}

/// The observer design at an equilibrium.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ObserverDesign {
    pub settings: ObserverSettings,
    /// The equilibrium the design linearises about.
    pub equilibrium: Equilibrium,
    /// A0 = ∂f/∂x at the equilibrium, exact (AD) (1/s and mixed units).
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::matrix"))]
    pub a0: SMatrix<f64, 4, 4>,
    /// A0 typed in from §6.3 as printed.
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::matrix"))]
    pub a0_printed: SMatrix<f64, 4, 4>,
    /// Eigenvalues of A0 (the open-loop plant, 1/s).
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::eigenvalues"))]
    pub eig_plant: Vec<Complex<f64>>,
    /// The Kalman rank test of (A0, C0).
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::kalman_rank"))]
    pub observability: KalmanRank,
    /// The stabilising solution P of (6.36).
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::matrix"))]
    pub p: SMatrix<f64, 4, 4>,
    /// H0 = P C0ᵀ R⁻¹ (6.37), in (m/s, rad, rad, rad/s) per rad of pitch innovation, per second.
    pub gain: [f64; 4],
    /// Residual of (6.36) at P.
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::residual"))]
    pub residual: Residual,
    /// Eigenvalues of A0 − H0 C0, the linear error dynamics (6.41) (1/s).
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::eigenvalues"))]
    pub eig_error: Vec<Complex<f64>>,
}

impl ObserverDesign {
    /// The observer state machine with this gain, started at `x0`, RK4 sub-steps ≤ `max_step` s.
    pub fn observer(&self, model: SagittalModel, x0: [f64; 4], max_step: f64) -> Result<OutputObserver<SagittalModel, 4>, SagittalError> {
        Ok(OutputObserver::new(model, self.gain, x0, max_step)?)
    }
}

fn to_dmatrix<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_fn(R, C, |i, j| m[(i, j)])
}

/// Design the observer for `model` about `eq` (normally the open-loop equilibrium, u_δ = 0).
///
/// Errors: invalid settings, an unobservable (A0, C0) (then (6.36) has no positive definite
/// solution), or a Riccati solve that fails (the LTI error says why).
pub fn design(model: &SagittalModel, eq: &Equilibrium, settings: &ObserverSettings) -> Result<ObserverDesign, SagittalError> {
    settings.validate()?;
    let (a0, _) = model.linearise(&eq.x, eq.u_delta);
    let a = to_dmatrix(&a0);
    let c = DMatrix::from_row_slice(1, 4, &C0);
    let observability = lti::observability_rank(&a, &c).map_err(|source| SagittalError::Observer { step: "observability of (A0, C0)", source })?;
    if !observability.is_full() {
        return Err(SagittalError::NotObservable { rank: observability.rank, states: observability.states });
    }
    let q = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&settings.q));
    let r = DMatrix::from_element(1, 1, settings.r);
    let sol = lti::care_filter(&a, &c, &q, &r).map_err(|source| SagittalError::Observer { step: "filter Riccati equation (6.36)", source })?;
    let p = SMatrix::<f64, 4, 4>::from_fn(|i, j| sol.p[(i, j)]);
    let gain = [sol.gain[(0, 0)], sol.gain[(1, 0)], sol.gain[(2, 0)], sol.gain[(3, 0)]];
    let eig_plant = lti::eigenvalues(&a).map_err(|source| SagittalError::Observer { step: "eigenvalues of A0", source })?;
    Ok(ObserverDesign {
        settings: *settings,
        equilibrium: *eq,
        a0,
        a0_printed: printed_observer_a0(&model.p, eq),
        eig_plant,
        observability,
        p,
        gain,
        residual: sol.residual,
        eig_error: sol.eig_closed,
    })
}
