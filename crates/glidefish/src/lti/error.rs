//! The error type of the `lti` module family.

/// What went wrong in an LTI computation (Riccati, Lyapunov/Sylvester, rank tests).
///
/// Input errors ([`LtiError::Dimension`], [`LtiError::NotSymmetric`],
/// [`LtiError::NotPositiveDefinite`], [`LtiError::NonFinite`], [`LtiError::Empty`]) name the
/// matrix; computation errors say what failed and with which numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LtiError {
    /// A matrix has the wrong shape. `why` says what the shape should be and why,
    /// e.g. `A is 4×4, so B must have 4 rows`.
    #[error("{name} is {rows}×{cols} but {why}")]
    Dimension {
        /// The matrix, as the equation names it (`A`, `B`, `C`, `Q`, `R`, `S`).
        name: &'static str,
        rows: usize,
        cols: usize,
        why: String,
    },
    /// A matrix has no rows or no columns.
    #[error("{name} is {rows}×{cols}: it must have at least one row and one column")]
    Empty { name: &'static str, rows: usize, cols: usize },
    /// An entry is NaN or infinite.
    #[error("{name} has a non-finite entry {value} at row {row}, column {col} (counting from 1)")]
    NonFinite { name: &'static str, row: usize, col: usize, value: f64 },
    /// A matrix that must be symmetric is not (relative asymmetry above the tolerance).
    #[error(
        "{name} must be symmetric: ‖{name} − {name}ᵀ‖_F / ‖{name}‖_F = {relative_asymmetry:.3e} exceeds {tolerance:.1e}"
    )]
    NotSymmetric { name: &'static str, relative_asymmetry: f64, tolerance: f64 },
    /// A matrix that must be symmetric positive definite (the weight R) is not.
    #[error("{name} must be positive definite, but its Cholesky factorisation fails (smallest eigenvalue {min_eigenvalue:.3e})")]
    NotPositiveDefinite { name: &'static str, min_eigenvalue: f64 },
    /// The Riccati equation has no stabilising solution; `reason` says why
    /// (an uncontrollable/unobservable mode, Hamiltonian eigenvalues on the imaginary axis).
    #[error("no stabilising solution: {reason}")]
    NoStabilisingSolution { reason: String },
    /// An iteration stopped without reaching its tolerance.
    #[error("{what} did not converge after {iterations} iterations ({measure} = {residual:.3e}, tolerance {tolerance:.1e})")]
    NotConverged {
        /// Which iteration (`matrix sign function`, `Schur decomposition`, …).
        what: &'static str,
        iterations: usize,
        /// What `residual` measures.
        measure: &'static str,
        residual: f64,
        tolerance: f64,
    },
    /// A Sylvester/Lyapunov equation is singular: λᵢ(A) + λⱼ(B) ≈ 0 for some eigenvalues.
    #[error("the Sylvester equation AX + XB = C is (nearly) singular: A and −B have a common eigenvalue (pivot {pivot:.3e} relative to {scale:.3e})")]
    SingularSylvester { pivot: f64, scale: f64 },

    // --- the LTI toolkit of Chapter 8 (interconnections, Gramians, norms, balanced truncation)
    /// Two systems whose sizes do not fit the interconnection asked for (series, parallel,
    /// feedback, LFT), or a partition of a system's inputs/outputs that does not exist.
    #[error("{operation}: {detail}")]
    IncompatibleSystems {
        /// `series`, `parallel`, `append`, `feedback`, `lft`.
        operation: &'static str,
        /// What does not fit, with the sizes.
        detail: String,
    },
    /// An algebraic loop without a solution: the feedback or LFT interconnection is not well
    /// posed because `matrix` (I ± D₁D₂) is singular.
    #[error("{operation} is not well posed: {matrix} is singular (σ_min/σ_max = {rcond:.3e} ≤ {tolerance:.1e})")]
    IllPosed {
        operation: &'static str,
        /// The matrix that must be invertible, e.g. `I + D_g D_k`.
        matrix: &'static str,
        /// Its reciprocal condition number σ_min/σ_max (2-norm).
        rcond: f64,
        tolerance: f64,
    },
    /// A quantity that exists only for a stable system (Gramians, the H∞ and H2 norms, Hankel
    /// singular values) asked of a system with a pole in the closed right half plane; `pole`
    /// is the one with the largest real part.
    #[error("{quantity} needs a stable system (all poles with negative real part), but A has the pole {} (infinite norm)", fmt_pole(.pole))]
    Unstable {
        /// `controllability Gramian`, `H∞ norm`, …
        quantity: &'static str,
        pole: nalgebra::Complex<f64>,
    },
    /// The H2 norm of a system with a non-zero feedthrough D is infinite.
    #[error("the H2 norm is infinite: D is not zero (largest |entry| {largest:.3e} at row {row}, column {col})")]
    H2Infinite { largest: f64, row: usize, col: usize },
    /// A reduced order that is impossible for this system; `why` says which orders are allowed.
    #[error("order {order} is not possible: {why}")]
    OrderOutOfRange { order: usize, why: String },
    /// A pole on (or within rounding of) the imaginary axis, where a method needs the poles
    /// split into stable and antistable ones (balanced truncation of an unstable system).
    #[error("{what}: A has the pole {} on the imaginary axis (|Re| ≤ {tolerance:.1e}·‖A‖), so it is neither stable nor antistable", fmt_pole(.pole))]
    PoleOnImaginaryAxis { what: &'static str, pole: nalgebra::Complex<f64>, tolerance: f64 },
    /// A size parameter is out of its range (H∞ synthesis: the number of measurements or
    /// controls does not leave at least one exogenous input and one performance output).
    #[error("{name} = {value} is out of range: {allowed}")]
    OutOfRange {
        /// The parameter (`n_meas`, `n_con`).
        name: &'static str,
        value: usize,
        /// The allowed range and why, e.g. `the plant has 3 outputs, so 1 ≤ n_meas ≤ 2`.
        allowed: String,
    },
    /// The generalised plant violates an assumption of the H∞ output-feedback synthesis
    /// (Glover–Doyle); [`HinfAssumption`](super::HinfAssumption) names it and carries the evidence.
    #[error("the plant violates the H∞ synthesis assumption {0}")]
    HinfAssumption(super::HinfAssumption),
    /// No H∞ controller achieves γ: at a fixed γ, or at the largest γ the γ-iteration
    /// tried (then for no smaller γ either); `reason` says which condition failed.
    #[error("no H∞ controller achieves γ = {gamma:.6e}: {reason}")]
    NoHinfController { gamma: f64, reason: String },
}

/// A pole for messages: `-0.5` or `-0.5±2i` style, 6 significant digits.
fn fmt_pole(z: &nalgebra::Complex<f64>) -> String {
    if z.im == 0.0 {
        format!("{:.6}", z.re)
    } else {
        format!("{:.6}{:+.6}i", z.re, z.im)
    }
}

impl LtiError {
    /// Whether the error is about the input matrices (shape, emptiness, a non-finite entry,
    /// symmetry, definiteness, a size parameter out of range, a generalised plant that
    /// violates an H∞ synthesis assumption: exit code 2 in the CLI) rather than a failed
    /// computation (no stabilising solution, no convergence, a singular Sylvester equation,
    /// no H∞ controller found: exit code 1).
    /// Of the toolkit's errors, systems that cannot be interconnected, an ill-posed loop and an
    /// impossible reduced order are input errors; an unstable system (no Gramian, an infinite
    /// norm), an infinite H2 norm and a pole on the imaginary axis are failed computations
    /// (no solution exists).
    pub fn is_input_error(&self) -> bool {
        matches!(
            self,
            LtiError::Dimension { .. }
                | LtiError::Empty { .. }
                | LtiError::NonFinite { .. }
                | LtiError::NotSymmetric { .. }
                | LtiError::NotPositiveDefinite { .. }
                | LtiError::IncompatibleSystems { .. }
                | LtiError::IllPosed { .. }
                | LtiError::OrderOutOfRange { .. }
                | LtiError::OutOfRange { .. }
                | LtiError::HinfAssumption(_)
        )
    }
}
