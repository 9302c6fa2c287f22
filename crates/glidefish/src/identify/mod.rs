//! Identification: a least-squares fit of named vehicle parameters to observed steady
//! motions (spirals, §5.2, or glides, §4.1).
//!
//! An [`Observation`] is one steady motion: its controls (m0, r_p1, δ; δ = 0 for a glide)
//! and the outputs that were measured (θ, φ, ω3, V, α, β, ... see [`Output`]), each with a
//! standard deviation σ. A [`Parameter`] is a named field of the model: `mw_rw3`, a
//! hydrodynamic coefficient in dimensional form (`KD0`, `KL_alpha`, ..., `Kq2`) or in the
//! dissertation's dimensionless form (`CD0`, `CMP_alpha`, ..., converted with the vehicle's
//! ½ρS), `g`, a mass or inertia, or `zcg_mass` (see [`Observation::z_cg`]).
//!
//! [`fit`] minimises χ² = Σ ((predicted − observed)/σ)² with Levenberg–Marquardt, where each
//! prediction solves the steady-motion equations ([`crate::equilibrium`]) for the current
//! parameters, warm-started from the same row's solution at the previous accepted iterate
//! (and falling back to the solvers' own strategies: the dissertation's guess, continuation
//! from the straight glide). The Jacobian of the predictions with respect to the parameters
//! comes from the implicit-function theorem at each solved equilibrium x*(p):
//!
//! ```text
//! f(x*(p), p) = 0   ⇒   dx*/dp = −(∂f/∂x)⁻¹ ∂f/∂p,     dy/dp = (∂y/∂x) dx*/dp
//! ```
//!
//! with ∂f/∂x and ∂y/∂x exact (forward-mode AD, the same Jacobian Newton uses) and ∂f/∂p by
//! central differences of the residual at fixed x (relative step 10⁻⁶, see
//! [`FitOptions::parameter_step`]; most parameters enter the residual linearly, so the
//! difference is exact up to rounding). No equilibrium is re-solved for the Jacobian.
//!
//! The result ([`Fit`]) holds the fitted values, the covariance (JᵀJ)⁻¹ with standard errors
//! both unscaled (σ taken as the true standard deviations) and scaled by the reduced
//! chi-square s² = χ²/(m − n), the correlation matrix, every residual, χ², the iterations and
//! why the iteration stopped. A failure is an [`IdentifyError`] that names what went wrong (a
//! row whose equilibrium cannot be solved names the row).
//!
//! [`file`] reads observation files (CSV with units in the column names) into observations;
//! [`request`] runs a whole identification from a request (vehicle, file, parameters, σ rules,
//! row selection) and gives the fitted values as updates of the vehicle file, which
//! [`crate::vehicle::writer::update_vehicle_source`] writes back into the file's text.
//!
//! ```
//! use glidefish::dynamics::{Controls, Model};
//! use glidefish::equilibrium::{spiral, NewtonOptions};
//! use glidefish::identify::{fit, FitOptions, Measurement, MotionKind, Observation, Output, Parameter, Problem};
//!
//! let vehicle = glidefish::vehicle::builtin::load("miniature-glider").unwrap();
//! let mut truth = Model::new(&vehicle);
//! truth.mw_rw[2] = 0.0063;
//! // two synthetic spirals
//! let mut observations = Vec::new();
//! for (i, tail) in [40.0_f64, 50.0].iter().enumerate() {
//!     let u = Controls::new(0.025, 0.005, tail.to_radians());
//!     let s = spiral::solve(&truth, u, None, &NewtonOptions::default()).unwrap();
//!     observations.push(Observation {
//!         label: format!("row {}", i + 1),
//!         kind: MotionKind::Spiral,
//!         controls: u,
//!         z_cg: None,
//!         measurements: vec![
//!             Measurement { output: Output::Theta, value: s.theta, sigma: 1e-3 },
//!             Measurement { output: Output::Speed, value: s.speed, sigma: 1e-3 },
//!         ],
//!     });
//! }
//! let problem = Problem {
//!     model: Model::new(&vehicle), // starts from the built-in 0.0060 kg·m
//!     parameters: vec![Parameter::parse("mw_rw3", &vehicle).unwrap()],
//!     observations,
//!     zcg_mass: None,
//! };
//! let f = fit(&problem, None, &FitOptions::default()).unwrap();
//! assert!((f.parameters[0].value - 0.0063).abs() < 1e-9);
//! ```

pub mod file;
pub mod request;
pub mod fit;
pub mod observation;
pub mod parameter;
pub mod problem;
pub mod quality;

pub use fit::{fit, Convergence, Fit, FitOptions, FittedParameter, Residual};
pub use observation::{printed_rounding, Measurement, MotionKind, Observation, Output};
pub use parameter::{Parameter, Target, HYDRO};
pub use problem::{Evaluation, Problem};

use crate::equilibrium::EquilibriumError;

/// Why a fit failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IdentifyError {
    #[error("unknown parameter `{name}`: {reason}")]
    UnknownParameter { name: String, reason: String },
    #[error("parameter `{0}` is given twice (or under two names)")]
    DuplicateParameter(String),
    #[error("nothing to fit: give at least one parameter")]
    NoParameters,
    #[error("no observations to fit")]
    NoObservations,
    #[error("{row}: {message}")]
    InvalidObservation { row: String, message: String },
    #[error("{residuals} residuals cannot determine {parameters} parameters")]
    TooFewResiduals { residuals: usize, parameters: usize },
    #[error("{0}")]
    Conflict(String),
    #[error("{row}: the steady {kind} cannot be solved at {at}: {source}")]
    RowFailed { row: String, kind: &'static str, at: String, source: EquilibriumError },
    #[error("parameter `{0}` does not change any fitted output at the starting values (its Jacobian column is zero): these data cannot determine it")]
    Insensitive(String),
    #[error("the parameters are not identifiable from these data: the combination {combination} is undetermined (condition number of the scaled JᵀJ {condition:.3e})")]
    NotIdentifiable { combination: String, condition: f64 },
    #[error("Levenberg–Marquardt did not converge: {reason} after {iterations} steps, chi-square {chi_square:.6e} at {at}")]
    NotConverged { reason: String, iterations: usize, chi_square: f64, at: String },
    /// Residuals, their Jacobian or the covariance are inf or NaN: no result is given.
    #[error("{what} not finite (chi-square {chi_square:e} at {at}); a σ so small that 1/σ² overflows, or a prediction that is not finite, does this")]
    NonFinite { what: crate::numerics::levenberg_marquardt::Quantity, chi_square: f64, at: String },
    /// The eigen-decomposition of the covariance did not converge within its iteration cap.
    #[error("the eigen-decomposition of the scaled JᵀJ did not converge in {} iterations", crate::numerics::levenberg_marquardt::EIGEN_MAX_ITERATIONS)]
    Decomposition,
}
