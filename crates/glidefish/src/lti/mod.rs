//! Linear time-invariant systems: continuous algebraic Riccati equations and related tools.
//!
//! - [`care`] / [`care_filter`]: the stabilising solution of the continuous algebraic Riccati
//!   equation in control form, AᵀP + PA − (PB+S)R⁻¹(BᵀP+Sᵀ) + Q = 0 with gain
//!   K = R⁻¹(BᵀP+Sᵀ) and closed loop A − BK, or in filter form (dissertation eq 6.36),
//!   AP + PAᵀ − PCᵀR⁻¹CP + Q = 0 with observer gain H = PCᵀR⁻¹ (eq 6.37) and closed loop
//!   A − HC. Hamiltonian matrix sign function with determinant scaling (Byers), then
//!   Newton–Kleinman refinement; the result carries the residual and the closed-loop
//!   eigenvalues. See `care.rs` for the method and `docs/lti.md` for the accuracy tests.
//! - [`lyapunov`] (AᵀX + XA + Q = 0) and [`sylvester`] (AX + XB = C): Bartels–Stewart on
//!   real Schur forms.
//! - [`controllability_rank`], [`observability_rank`] (Kalman rank tests by SVD),
//!   [`is_stabilisable`], [`is_detectable`], [`uncontrollable_modes`] (PBH tests).
//! - [`expm`]: the matrix exponential (scaling and squaring, Padé [13/13]).
//! - [`StateSpace`]: a continuous-time system (A, B, C, D), checked at construction, with its
//!   poles, frequency response and DC gain; the type the rest of the toolkit works on.
//! - [`interconnect`]: [`series`], [`parallel`], [`append`], [`feedback`] (negative by default,
//!   well-posedness checked) and the lower LFT [`lft`] (the closed loop of H∞ synthesis).
//! - [`gramian`]: [`controllability_gramian`], [`observability_gramian`] (Lyapunov equations).
//! - [`norms`]: [`hinf_norm`] (Hamiltonian level-set iteration of Boyd–Balakrishnan /
//!   Bruinsma–Steinbuch: value, peak frequency, bounds) and [`h2_norm`].
//! - [`balred`]: [`hankel_singular_values`] and [`balanced_truncation`] (square-root method,
//!   a-priori bound 2Σσᵢ; unstable modes kept whole).
//! - [`problem`]: the JSON inputs of the `glidefish lti` commands.
//! - [`hinfsyn`]: H∞ sub-optimal output-feedback synthesis (Glover–Doyle two-Riccati
//!   formulas, general D₁₁ and D₂₂, γ-iteration from a computed bracket, assumptions checked
//!   and named); see `hinfsyn/mod.rs` and `docs/lti.md`.
//!
//! Matrices are `nalgebra::DMatrix<f64>`: these solvers run at design time, not in inner loops.
//! Errors are one enum, [`LtiError`].

pub mod balred;
mod care;
mod check;
mod error;
mod expm;
pub mod gramian;
pub mod interconnect;
pub mod hinfsyn;
mod lyapunov;
pub mod norms;
pub mod problem;
mod statespace;
mod structure;
#[cfg(test)]
pub(crate) mod test_systems;

pub use balred::{balanced_truncation, hankel_singular_values, BalancedTruncation};
pub use care::{care, care_filter, care_filter_with_params, care_with_params, CareParams, CareSolution, Residual};
pub use error::LtiError;
pub use expm::expm;
pub use hinfsyn::{hinfsyn, GammaBracket, GammaStep, HinfAssumption, HinfOptions, HinfSynthesis};
pub use lyapunov::{lyapunov, sylvester};
pub use gramian::{controllability_factor, controllability_gramian, observability_factor, observability_gramian};
pub use interconnect::{append, feedback, lft, parallel, series, FeedbackSign};
pub use norms::{h2_norm, hinf_norm, hinf_norm_with_tolerance, HinfNorm};
pub use statespace::StateSpace;
pub use structure::{
    controllability_matrix, controllability_rank, is_controllable, is_detectable, is_observable, is_stabilisable,
    observability_matrix, observability_rank, uncontrollable_modes, KalmanRank, PBH_TOLERANCE,
};

/// Eigenvalues of a real square matrix (real Schur form), sorted by real part, then imaginary
/// part; `[re, im]` pairs are `z.re`, `z.im`.
///
/// ```
/// use nalgebra::dmatrix;
/// let ev = glidefish::lti::eigenvalues(&dmatrix![0.0, 1.0; -1.0, 0.0]).unwrap();
/// assert!((ev[0].im + 1.0).abs() < 1e-15 && (ev[1].im - 1.0).abs() < 1e-15);
/// ```
pub fn eigenvalues(m: &nalgebra::DMatrix<f64>) -> Result<Vec<nalgebra::Complex<f64>>, LtiError> {
    check::non_empty("M", m)?;
    check::square("M", m)?;
    check::finite("M", m)?;
    lyapunov::eigenvalues(m)
}
