//! The sagittal-plane model of Chapter 6 (eqs 6.6–6.9), its equilibrium, its
//! singular-perturbation form (6.10)–(6.20), and the closed loop with the controllers of
//! [`crate::control`].
//!
//! * [`model`]: the 4-state model in `x = (V, θ_g, α, ω2)` with the control surface's
//!   effective angle of attack `u_δ` as input, the Chapter 6 parameter set
//!   [`SagittalParams::CHAPTER6`] (OCR decimal points restored), the equilibrium by the
//!   project's Newton, and the exact (AD) linearisation.
//! * [`nondim`]: the non-dimensional form (6.10)–(6.19) with `T_s`, `ε1`, `ε2`, `μ`, the
//!   reduced and approximated reduced models (6.20), the Lyapunov function (6.21), the
//!   passivity output (6.24)–(6.25), and the Jacobian (6.32) *typed in as printed*.
//! * [`closed_loop`]: the linearisation of the **full** closed loop with the actuator lag
//!   (5 states) beside the two 2×2 block tests of §6.2.2, K_C / K_Fδ sweeps and stability
//!   boundaries, and sample-and-hold closed-loop simulation with metrics.
//! * [`pi_loop`]: the same for the PI baseline, whose integrator is a state of the loop
//!   (plant, actuator, integrator: 6 states), with K_i and K_p boundaries.
//! * [`sampled`]: the exact linearised one-period map of the loop as [`simulate`] samples
//!   it (zero-order hold by the matrix exponential, the controllers' discrete updates), its
//!   spectral radius and boundaries in K_C, K_p and K_i at a sample period.
//! * [`observer`]: the design of the nonlinear observer of §6.3 (A0, C0, the filter Riccati
//!   equation (6.36), H0 (6.37), observability) and the model the observer runs.
//! * [`simulate`]: the closed loop in time — plant with actuator lag, sampled (noisy) pitch,
//!   controller and observer at the sample rate — with settling time, overshoot, peak
//!   control effort and integrated absolute error.
//! * [`noise`]: a small seeded Gaussian generator for measurement noise.
//!
//! Sign conventions (Fig. 6.1): pitch θ nose up positive, glide angle θ_g positive gliding
//! up, α = θ − θ_g, ω2 = θ̇. The text of §6.1.1 says the control force F_s acts "in the
//! Oz direction" (against the lift), but (6.6)–(6.7) add `F_s sinα` to the speed equation
//! and `F_s cosα` to the path equation with the lift's sign, i.e. F_s acts along −Oz_b
//! (with the lift). This code follows the equations; with the text's reading the sign of
//! K_Fδ flips, which a user can reproduce with a negative `k_fd`.

pub mod closed_loop;
pub mod model;
pub mod noise;
pub mod nondim;
pub mod observer;
pub mod pi_loop;
pub mod sampled;
pub mod simulate;
pub mod study;
#[cfg(feature = "serde")]
mod serial;

pub use model::{Equilibrium, SagittalModel, SagittalParams};
pub use nondim::Scaling;

/// Index of the speed V (m/s) in the sagittal state.
pub const V: usize = 0;
/// Index of the glide angle θ_g (rad, positive gliding up).
pub const THETA_G: usize = 1;
/// Index of the angle of attack α (rad).
pub const ALPHA: usize = 2;
/// Index of the pitch rate ω2 (rad/s).
pub const OMEGA2: usize = 3;
/// Names of the sagittal states, in order.
pub const STATE_NAMES: [&str; 4] = ["V", "theta_g", "alpha", "omega2"];

pub use crate::control::glide::{GlideController, GlideMeasurement, SmoothLaw};

/// Errors of the sagittal model and its analyses.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SagittalError {
    #[error("invalid sagittal parameter {field} = {value}: {allowed}")]
    InvalidParameter { field: &'static str, value: f64, allowed: &'static str },
    #[error("sagittal equilibrium: {0}")]
    Equilibrium(#[from] crate::equilibrium::newton::NewtonError),
    #[error("the equilibrium is not a forward glide (V = {speed} m/s)")]
    NotGliding { speed: f64 },
    #[error("closed-loop simulation failed: {0}")]
    Simulation(#[from] crate::sim::dopri::DopriError),
    #[error("invalid simulation setting {field} = {value}: {allowed}")]
    InvalidSetting { field: &'static str, value: f64, allowed: &'static str },
    #[error("observer design failed: {step}: {source}")]
    Observer {
        /// The step that failed ("observability of (A0, C0)", "filter Riccati equation (6.36)", …).
        step: &'static str,
        #[source]
        source: crate::lti::LtiError,
    },
    #[error("observer design failed: (A0, C0) is not observable from the pitch: Kalman rank {rank} of {states}")]
    NotObservable { rank: usize, states: usize },
    #[error(transparent)]
    Control(#[from] crate::control::glide::ControlError),
    #[error("the speed fell to {speed} m/s at t = {t} s: the glider stalled (the model (6.7) divides by V)")]
    Stalled { t: f64, speed: f64 },
    #[error("open-loop eigenvalues: {0}")]
    Eigenvalues(#[source] crate::lti::LtiError),
    #[error("closed-loop eigenvalues: {0}")]
    Stability(#[from] crate::stability::StabilityError),
    #[error("zero-order-hold discretisation failed: {0}")]
    Discretisation(#[source] crate::lti::LtiError),
    #[error("{controller}: {source}")]
    Run {
        /// The controller of the run that failed.
        controller: String,
        #[source]
        source: Box<SagittalError>,
    },
    #[error("no stability change of the full closed loop in {what} ∈ [{lo}, {hi}]")]
    NoBoundary { what: &'static str, lo: f64, hi: f64 },
}
