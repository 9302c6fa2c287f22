//! Levenberg–Marquardt for nonlinear least squares, min_p ½‖r(p)‖², on any problem that gives
//! its residual vector r and Jacobian J = ∂r/∂p ([`LeastSquares`]), with the covariance
//! (JᵀJ)⁻¹ at the solution and the diagnostics of the run ([`Diagnostics`]: steps, cost,
//! residual norm, why it stopped, condition of the column-scaled JᵀJ).
//!
//! The step solves (JᵀJ + μD)δ = −Jᵀr with D = diag(JᵀJ), kept non-decreasing (Marquardt's
//! scaling, as in MINPACK `lmder`, so that parameters of any unit are treated alike); μ is
//! updated by the gain ratio ρ of actual to predicted reduction (Nielsen's rule: μ ←
//! μ·max(1/3, 1 − (2ρ − 1)³) after an accepted step, μ ← μν, ν ← 2ν after a rejected one).
//! The tests are MINPACK's: `gtol` on the cosine between r and every column of J, `xtol` on
//! the scaled step, `ftol` on the actual and predicted reduction.
//!
//! It cannot hang or pass off inf/NaN as a result: the steps are capped
//! ([`Options::max_iterations`]), μ is bounded ([`Options::max_damping`]), the residuals and
//! the Jacobian are checked to be finite before any decomposition (a trial point where they
//! are not is rejected like one that increases the cost), and the symmetric eigen-decomposition
//! of the covariance runs with an iteration cap ([`EIGEN_MAX_ITERATIONS`]).
//!
//! ```
//! use nalgebra::{DMatrix, DVector};
//! use glidefish::numerics::levenberg_marquardt::{solve, LeastSquares, Options, Sample};
//!
//! // fit y = a·exp(b·x) to three points
//! struct Exp;
//! impl LeastSquares for Exp {
//!     type Point = ();
//!     type Error = std::convert::Infallible;
//!     fn evaluate(&mut self, p: &[f64], _: Option<&()>) -> Result<Sample<()>, Self::Error> {
//!         let xs = [0.0, 1.0, 2.0];
//!         let ys = [2.0, 2.0 * 1.5f64.exp(), 2.0 * 3.0f64.exp()];
//!         let r = DVector::from_fn(3, |i, _| p[0] * (p[1] * xs[i]).exp() - ys[i]);
//!         let j = DMatrix::from_fn(3, 2, |i, c| if c == 0 { (p[1] * xs[i]).exp() } else { p[0] * xs[i] * (p[1] * xs[i]).exp() });
//!         Ok(Sample { residuals: r, jacobian: j, point: () })
//!     }
//! }
//! let s = solve(&mut Exp, vec![1.0, 1.0], &Options::default()).unwrap();
//! assert!((s.parameters[0] - 2.0).abs() < 1e-8 && (s.parameters[1] - 1.5).abs() < 1e-8);
//! assert!(s.diagnostics.residual_norm < 1e-8);
//! ```

use std::fmt;

use nalgebra::{DMatrix, DVector, SymmetricEigen};

/// Most sweeps of the symmetric eigen-decomposition of the scaled JᵀJ (nalgebra's default is
/// unbounded, and loops forever on NaN).
pub const EIGEN_MAX_ITERATIONS: usize = 10_000;

/// r(p) and J(p) = ∂r/∂p at one point, with what else the problem computed there.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample<P> {
    pub residuals: DVector<f64>,
    /// One row per residual, one column per parameter.
    pub jacobian: DMatrix<f64>,
    pub point: P,
}

impl<P> Sample<P> {
    /// ‖r‖².
    pub fn cost(&self) -> f64 {
        self.residuals.iter().map(|v| v * v).sum()
    }

    fn finite(&self) -> bool {
        self.residuals.iter().chain(self.jacobian.iter()).all(|v| v.is_finite())
    }
}

/// A least-squares problem: residuals and their Jacobian at a parameter vector.
pub trait LeastSquares {
    /// What an evaluation computes besides r and J (handed back as `near` for a warm start).
    type Point;
    type Error;
    /// r and J at `p`; `near` is the sample at the last accepted point.
    fn evaluate(&mut self, p: &[f64], near: Option<&Self::Point>) -> Result<Sample<Self::Point>, Self::Error>;
    /// Whether this error at a trial point only says that the point is outside where the
    /// problem can be evaluated: the step is then rejected like one that increases the cost
    /// (at the starting point every error is returned). Default: no error is.
    fn rejects_step(&self, _error: &Self::Error) -> bool {
        false
    }
}

/// Settings of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Most steps (accepted or rejected).
    pub max_iterations: usize,
    /// Converged when max_j |J_jᵀr| / (‖J_j‖‖r‖) ≤ this (MINPACK's `gtol`).
    pub gradient_tolerance: f64,
    /// Converged when ‖D^½ δ‖ ≤ tol·(‖D^½ p‖ + tol) (MINPACK's `xtol`).
    pub step_tolerance: f64,
    /// Converged when a step reduces ‖r‖² by less than this fraction and predicts no more
    /// (MINPACK's `ftol`).
    pub cost_tolerance: f64,
    /// Converged when ‖r‖² ≤ this × the number of residuals (an exact fit).
    pub exact_cost_per_residual: f64,
    /// μ at the start, relative to D (dimensionless).
    pub initial_damping: f64,
    /// No step reduces the cost once μ exceeds this.
    pub max_damping: f64,
    /// The column-scaled JᵀJ is singular (the parameters not identifiable) when its condition
    /// number is not below this.
    pub max_condition: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            max_iterations: 200,
            gradient_tolerance: 1e-10,
            step_tolerance: 1e-10,
            cost_tolerance: 1e-12,
            exact_cost_per_residual: 1e-20,
            initial_damping: 1e-3,
            max_damping: 1e300,
            max_condition: 1e12,
        }
    }
}

/// Why the iteration stopped (successfully).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Termination {
    /// The residuals are orthogonal to every column of the Jacobian.
    Gradient,
    /// The last step was below the step tolerance.
    Step,
    /// The cost stopped decreasing (relative reduction below the tolerance).
    CostReduction,
    /// ‖r‖² at or below [`Options::exact_cost_per_residual`] per residual.
    ExactFit,
}

/// What the run did.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Diagnostics {
    /// Steps tried (accepted and rejected).
    pub iterations: usize,
    pub accepted_steps: usize,
    /// Evaluations of the problem (the start and every trial point).
    pub evaluations: usize,
    /// ‖r‖² at the start and at the solution.
    pub initial_cost: f64,
    pub cost: f64,
    /// ‖r‖ at the solution.
    pub residual_norm: f64,
    pub termination: Termination,
    /// Condition number of the column-scaled JᵀJ at the solution (the correlation matrix's
    /// inverse; large: nearly unidentifiable).
    pub condition: f64,
}

/// The solution.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution<P> {
    pub parameters: Vec<f64>,
    /// r, J and the problem's point at the solution.
    pub sample: Sample<P>,
    /// (JᵀJ)⁻¹ (unscaled), finite.
    pub covariance: DMatrix<f64>,
    pub diagnostics: Diagnostics,
}

/// What was not finite (displayed with its verb: "… are", "… is").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// The residuals or the Jacobian at the starting point.
    StartingPoint,
    /// JᵀJ or Jᵀr (their products overflow).
    NormalEquations,
    /// The covariance (JᵀJ)⁻¹.
    Covariance,
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Quantity::StartingPoint => "the residuals or their Jacobian at the starting point are",
            Quantity::NormalEquations => "the normal equations JᵀJ, Jᵀr are",
            Quantity::Covariance => "the covariance (JᵀJ)⁻¹ is",
        })
    }
}

/// Why [`solve`] failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LmError<E> {
    /// The problem's own error (at the start, or one that does not just reject a step).
    #[error(transparent)]
    Problem(E),
    /// Column `column` of J is zero at the start: the residuals do not depend on it.
    #[error("column {column} of the Jacobian is zero at the starting point")]
    ZeroColumn { column: usize },
    /// A quantity is inf or NaN.
    #[error("{what} not finite (cost {cost:e})")]
    NonFinite { what: Quantity, cost: f64, at: Vec<f64> },
    #[error("the iteration limit ({limit}) was reached")]
    MaxIterations { limit: usize, iterations: usize, cost: f64, at: Vec<f64> },
    #[error("no step reduces the cost (damping overflowed)")]
    DampingOverflow { iterations: usize, cost: f64, at: Vec<f64> },
    /// The column-scaled JᵀJ is singular: `direction` (in units of each parameter's standard
    /// error, unit length) is undetermined.
    #[error("the column-scaled JᵀJ is singular (condition {condition:.3e})")]
    Singular { condition: f64, direction: Vec<f64> },
    /// The eigen-decomposition did not converge within [`EIGEN_MAX_ITERATIONS`].
    #[error("the eigen-decomposition of JᵀJ did not converge in {EIGEN_MAX_ITERATIONS} iterations")]
    Decomposition,
}

fn all_finite<'a>(v: impl IntoIterator<Item = &'a f64>) -> bool {
    v.into_iter().all(|x| x.is_finite())
}

/// Minimise ½‖r(p)‖² from `p0` by Levenberg–Marquardt (see the module documentation).
pub fn solve<L: LeastSquares>(problem: &mut L, p0: Vec<f64>, opts: &Options) -> Result<Solution<L::Point>, LmError<L::Error>> {
    let n = p0.len();
    let mut p = p0;
    let mut sample = problem.evaluate(&p, None).map_err(LmError::Problem)?;
    let mut evaluations = 1;
    let m = sample.residuals.len();
    let initial_cost = sample.cost();
    if !sample.finite() {
        return Err(LmError::NonFinite { what: Quantity::StartingPoint, cost: initial_cost, at: p });
    }
    if let Some(column) = (0..n).find(|&c| sample.jacobian.column(c).iter().all(|v| *v == 0.0)) {
        return Err(LmError::ZeroColumn { column });
    }
    let mut f = initial_cost;
    let mut d = DVector::<f64>::zeros(n);
    let mut mu = opts.initial_damping; // relative to D = diag(JᵀJ): dimensionless
    let mut nu = 2.0;
    let mut iterations = 0;
    let mut accepted = 0;
    let termination;
    'outer: loop {
        let jac = &sample.jacobian;
        let a = jac.transpose() * jac;
        let g = jac.transpose() * &sample.residuals;
        if !(all_finite(a.iter()) && all_finite(g.iter())) {
            return Err(LmError::NonFinite { what: Quantity::NormalEquations, cost: f, at: p });
        }
        for c in 0..n {
            d[c] = d[c].max(a[(c, c)]);
        }
        // an exact fit: the problem's own precision is the floor
        if f <= opts.exact_cost_per_residual * m as f64 {
            termination = Termination::ExactFit;
            break;
        }
        // gradient test (cosine of the angle between r and each column of J)
        let rn = sample.residuals.norm();
        let gmax = (0..n).map(|c| g[c].abs() / (a[(c, c)].sqrt() * rn).max(f64::MIN_POSITIVE)).fold(0.0, f64::max);
        if gmax <= opts.gradient_tolerance {
            termination = Termination::Gradient;
            break;
        }
        loop {
            if iterations >= opts.max_iterations {
                return Err(LmError::MaxIterations { limit: opts.max_iterations, iterations, cost: f, at: p });
            }
            iterations += 1;
            let mut lhs = a.clone();
            for c in 0..n {
                lhs[(c, c)] += mu * d[c];
            }
            if !all_finite(lhs.iter()) {
                return Err(LmError::DampingOverflow { iterations, cost: f, at: p });
            }
            let delta = match lhs.clone().cholesky() {
                Some(ch) => ch.solve(&(-&g)),
                None => match lhs.lu().solve(&(-&g)) {
                    Some(s) => s,
                    None => {
                        mu *= nu;
                        nu *= 2.0;
                        continue;
                    }
                },
            };
            let dsq: DVector<f64> = d.map(f64::sqrt);
            let step_scaled = delta.component_mul(&dsq).norm();
            let p_scaled = DVector::from_column_slice(&p).component_mul(&dsq).norm();
            if step_scaled <= opts.step_tolerance * (p_scaled + opts.step_tolerance) {
                termination = Termination::Step;
                break 'outer;
            }
            let trial: Vec<f64> = p.iter().zip(delta.iter()).map(|(a, b)| a + b).collect();
            // predicted reduction of ½‖r‖²: ½ δᵀ(μDδ − g)
            let predicted = 0.5 * delta.dot(&(delta.component_mul(&d) * mu - &g));
            evaluations += 1;
            let trial_sample = match problem.evaluate(&trial, Some(&sample.point)) {
                Ok(s) => Some(s).filter(|s| all_finite(s.jacobian.iter())),
                Err(e) if problem.rejects_step(&e) => None,
                Err(e) => return Err(LmError::Problem(e)),
            };
            let gain = trial_sample.as_ref().map(|s| {
                let fnew = s.cost();
                (fnew, if predicted > 0.0 { 0.5 * (f - fnew) / predicted } else { -1.0 })
            });
            match gain {
                Some((fnew, rho)) if rho > 0.0 && fnew.is_finite() => {
                    let small = (f - fnew) <= opts.cost_tolerance * f && 2.0 * predicted <= opts.cost_tolerance * f;
                    p = trial;
                    sample = trial_sample.expect("some");
                    f = fnew;
                    accepted += 1;
                    mu *= (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
                    nu = 2.0;
                    if small {
                        termination = Termination::CostReduction;
                        break 'outer;
                    }
                    continue 'outer;
                }
                Some((fnew, _)) if fnew.is_finite() && (fnew - f).abs() <= opts.cost_tolerance * f && 2.0 * predicted <= opts.cost_tolerance * f => {
                    // MINPACK's ftol test on a rejected step: neither the actual nor the
                    // predicted change of the cost is significant.
                    termination = Termination::CostReduction;
                    break 'outer;
                }
                _ => {
                    mu *= nu;
                    nu *= 2.0;
                    if !mu.is_finite() || mu > opts.max_damping {
                        return Err(LmError::DampingOverflow { iterations, cost: f, at: p });
                    }
                }
            }
        }
    }
    let (covariance, condition) = covariance(&sample.jacobian, opts.max_condition).map_err(|e| match e {
        CovarianceError::NonFinite => LmError::NonFinite { what: Quantity::Covariance, cost: f, at: p.clone() },
        CovarianceError::Singular { condition, direction } => LmError::Singular { condition, direction },
        CovarianceError::Decomposition => LmError::Decomposition,
    })?;
    let residual_norm = sample.residuals.norm();
    Ok(Solution {
        parameters: p,
        sample,
        covariance,
        diagnostics: Diagnostics { iterations, accepted_steps: accepted, evaluations, initial_cost, cost: f, residual_norm, termination, condition },
    })
}

/// Why [`covariance`] failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CovarianceError {
    #[error("JᵀJ or its inverse is not finite")]
    NonFinite,
    #[error("the column-scaled JᵀJ is singular (condition {condition:.3e})")]
    Singular { condition: f64, direction: Vec<f64> },
    #[error("the eigen-decomposition of JᵀJ did not converge in {EIGEN_MAX_ITERATIONS} iterations")]
    Decomposition,
}

/// (JᵀJ)⁻¹ and the condition number of the column-scaled JᵀJ (S JᵀJ S, S = diag(JᵀJ)^−½:
/// the inverse of the correlation matrix), through the symmetric eigen-decomposition of the
/// scaled matrix. Singular when the condition is not below `max_condition`; the eigenvector
/// of the smallest eigenvalue is then the undetermined direction.
pub fn covariance(jacobian: &DMatrix<f64>, max_condition: f64) -> Result<(DMatrix<f64>, f64), CovarianceError> {
    let n = jacobian.ncols();
    let a = jacobian.transpose() * jacobian;
    let s: DVector<f64> = DVector::from_fn(n, |i, _| 1.0 / a[(i, i)].sqrt());
    let scaled = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * s[i] * s[j]);
    if !all_finite(scaled.iter()) {
        return Err(CovarianceError::NonFinite);
    }
    let eig = SymmetricEigen::try_new(scaled, f64::EPSILON, EIGEN_MAX_ITERATIONS).ok_or(CovarianceError::Decomposition)?;
    let (mut lo, mut hi, mut lo_i) = (f64::INFINITY, 0.0f64, 0);
    for (i, v) in eig.eigenvalues.iter().enumerate() {
        if *v < lo {
            lo = *v;
            lo_i = i;
        }
        hi = hi.max(*v);
    }
    let condition = if lo > 0.0 { hi / lo } else { f64::INFINITY };
    if !(condition < max_condition) {
        return Err(CovarianceError::Singular { condition, direction: eig.eigenvectors.column(lo_i).iter().copied().collect() });
    }
    let inv_scaled = eig.eigenvectors.clone() * DMatrix::from_diagonal(&eig.eigenvalues.map(|l| 1.0 / l)) * eig.eigenvectors.transpose();
    let cov = DMatrix::from_fn(n, n, |i, j| inv_scaled[(i, j)] * s[i] * s[j]);
    if !all_finite(cov.iter()) || (0..n).any(|i| !(cov[(i, i)] > 0.0)) {
        return Err(CovarianceError::NonFinite);
    }
    Ok((cov, condition))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// r = (p0 − 1, 10(p1 − p0²)) (Rosenbrock), optionally with a scale on the residuals.
    struct Rosenbrock {
        scale: f64,
    }

    impl LeastSquares for Rosenbrock {
        type Point = ();
        type Error = ();
        fn evaluate(&mut self, p: &[f64], _: Option<&()>) -> Result<Sample<()>, ()> {
            let k = self.scale;
            Ok(Sample {
                residuals: DVector::from_vec(vec![k * (p[0] - 1.0), k * 10.0 * (p[1] - p[0] * p[0])]),
                jacobian: DMatrix::from_row_slice(2, 2, &[k, 0.0, -20.0 * k * p[0], 10.0 * k]),
                point: (),
            })
        }
    }

    #[test]
    fn rosenbrock_converges_with_diagnostics() {
        let s = solve(&mut Rosenbrock { scale: 1.0 }, vec![-1.2, 1.0], &Options::default()).unwrap();
        assert!((s.parameters[0] - 1.0).abs() < 1e-8 && (s.parameters[1] - 1.0).abs() < 1e-8, "{:?}", s.parameters);
        let d = s.diagnostics;
        assert!(d.iterations >= d.accepted_steps && d.accepted_steps > 0 && d.evaluations <= d.iterations + 1);
        assert!(d.cost < 1e-16 && d.initial_cost > 1.0 && d.condition.is_finite());
        assert!(s.covariance.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn non_finite_input_is_an_error_before_any_decomposition() {
        // residuals that overflow (a σ of 1e-320 would do this)
        let e = solve(&mut Rosenbrock { scale: 1e308 }, vec![-1.2e3, 1.0], &Options::default()).unwrap_err();
        assert!(matches!(e, LmError::NonFinite { what: Quantity::StartingPoint | Quantity::NormalEquations, .. }), "{e:?}");
        let j = DMatrix::from_row_slice(2, 2, &[f64::NAN, 0.0, 0.0, 1.0]);
        assert_eq!(covariance(&j, 1e12).unwrap_err(), CovarianceError::NonFinite);
        let j = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
        assert!(matches!(covariance(&j, 1e12).unwrap_err(), CovarianceError::Singular { .. }));
    }

    #[test]
    fn the_iteration_cap_holds() {
        let opts = Options { max_iterations: 2, ..Options::default() };
        let e = solve(&mut Rosenbrock { scale: 1.0 }, vec![-1.2, 1.0], &opts).unwrap_err();
        assert!(matches!(e, LmError::MaxIterations { limit: 2, iterations: 2, .. }), "{e:?}");
    }
}
