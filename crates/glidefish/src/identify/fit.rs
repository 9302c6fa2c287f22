//! The fit: Levenberg–Marquardt ([`crate::numerics::levenberg_marquardt`]) on the σ-weighted
//! residuals, its options and its result (values, covariance, standard errors, correlation,
//! residuals, convergence).

use std::fmt;

use nalgebra::DVector;

use crate::dynamics::Model;
use crate::equilibrium::NewtonOptions;
use crate::numerics::levenberg_marquardt::{self, LeastSquares, LmError, Sample, Termination};

use super::problem::describe;
use super::*;

/// Settings of [`fit`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Settings of every equilibrium solve.
    pub newton: NewtonOptions,
    /// Most Levenberg–Marquardt steps (accepted or rejected).
    pub max_iterations: usize,
    /// Converged when every column of J is nearly orthogonal to the residual vector:
    /// max_j |J_jᵀr| / (‖J_j‖‖r‖) ≤ this (MINPACK's `gtol`).
    pub gradient_tolerance: f64,
    /// Converged when a step changes no parameter by more than this relative to the
    /// parameters' size, measured in the scaled variables ‖D δ‖ ≤ tol·(‖D p‖ + tol),
    /// D = √diag(JᵀJ) (MINPACK's `xtol`).
    pub step_tolerance: f64,
    /// Converged when an accepted step reduces χ² by less than this fraction and predicts no
    /// more (MINPACK's `ftol`).
    pub chi_square_tolerance: f64,
    /// Relative step h of the central differences ∂f/∂p ≈ (f(p+h) − f(p−h))/2h at fixed
    /// x; a parameter that is 0 is stepped by this value in SI units.
    pub parameter_step: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            newton: NewtonOptions::default(),
            max_iterations: 200,
            gradient_tolerance: 1e-10,
            step_tolerance: 1e-10,
            chi_square_tolerance: 1e-12,
            parameter_step: 1e-6,
        }
    }
}

/// Why the iteration stopped (successfully).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Convergence {
    /// The residuals are orthogonal to every column of the Jacobian (gradient test).
    Gradient,
    /// The last step was below the step tolerance.
    Step,
    /// χ² stopped decreasing (relative reduction below the tolerance).
    ChiSquare,
    /// χ² ≤ 10⁻²⁰·m (rms residual below 10⁻¹⁰ σ): the predictions equal the observations
    /// to the equilibrium solver's precision.
    ExactFit,
}

impl fmt::Display for Convergence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Convergence::Gradient => "gradient: residuals orthogonal to every Jacobian column",
            Convergence::Step => "step: the last step was below the step tolerance",
            Convergence::ChiSquare => "chi-square: relative reduction below the tolerance",
            Convergence::ExactFit => "exact fit: rms residual below 1e-10 standard deviations",
        })
    }
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedParameter {
    pub name: String,
    /// SI unit of `initial`, `value` and the standard errors.
    pub unit: &'static str,
    pub description: &'static str,
    pub initial: f64,
    pub value: f64,
    /// √(s² C_ii): scaled by the reduced chi-square (the spread of the residuals).
    pub standard_error: f64,
    /// √C_ii: the σ of the data taken as the true standard deviations.
    pub standard_error_unscaled: f64,
}

/// One residual of the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Residual {
    /// Index into [`Problem::observations`] and its label.
    pub observation: usize,
    pub label: String,
    pub output: Output,
    /// SI (angles in rad).
    pub observed: f64,
    pub predicted: f64,
    pub sigma: f64,
    /// (predicted − observed)/σ, angles wrapped to (−π, π].
    pub normalised: f64,
}

/// The result of [`fit`].
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    pub parameters: Vec<FittedParameter>,
    /// (JᵀJ)⁻¹ in the parameters' SI units, unscaled.
    pub covariance: Vec<Vec<f64>>,
    /// C_ij/√(C_ii C_jj).
    pub correlation: Vec<Vec<f64>>,
    /// Condition number of the correlation-scaled JᵀJ (large: nearly unidentifiable).
    pub condition: f64,
    pub residuals: Vec<Residual>,
    pub chi_square: f64,
    pub initial_chi_square: f64,
    /// m − n (number of residuals minus parameters).
    pub degrees_of_freedom: usize,
    /// s² = χ²/(m − n) (NaN when m = n).
    pub reduced_chi_square: f64,
    /// Levenberg–Marquardt steps tried (accepted and rejected).
    pub iterations: usize,
    pub accepted_steps: usize,
    /// Equilibrium solves done (one per row per evaluation).
    pub equilibrium_solves: usize,
    pub convergence: Convergence,
    /// The base model with the fitted values.
    pub model: Model,
    pub zcg_mass: Option<f64>,
    /// Each observation's solved unknowns at the fit: (θ, φ, ω3, V, α, β) or (θ, V, α).
    pub states: Vec<Vec<f64>>,
}

/// The σ-weighted problem as [`levenberg_marquardt`] sees it: r = (predicted − observed)/σ,
/// J = ∂r/∂p (the rows of ∂y/∂p divided by σ); a trial point at which some row's equilibrium
/// cannot be solved is a rejected step.
struct Weighted<'a> {
    problem: &'a Problem,
    opts: &'a FitOptions,
}

impl LeastSquares for Weighted<'_> {
    type Point = Evaluation;
    type Error = IdentifyError;

    fn evaluate(&mut self, p: &[f64], near: Option<&Evaluation>) -> Result<Sample<Evaluation>, IdentifyError> {
        let e = self.problem.evaluate(p, near.map(|e| &e.states[..]), self.opts)?;
        let mut j = e.jacobian.clone();
        let mut r = 0;
        for o in &self.problem.observations {
            for meas in &o.measurements {
                for c in 0..j.ncols() {
                    j[(r, c)] /= meas.sigma;
                }
                r += 1;
            }
        }
        Ok(Sample { residuals: DVector::from_vec(e.residuals.clone()), jacobian: j, point: e })
    }

    fn rejects_step(&self, e: &IdentifyError) -> bool {
        matches!(e, IdentifyError::RowFailed { .. })
    }
}

/// Fit the problem's parameters by Levenberg–Marquardt ([`levenberg_marquardt::solve`], on
/// the σ-weighted residuals), starting from `initial` (default: the parameters' values in
/// [`Problem::model`]). A trial step at which some row's equilibrium cannot be solved is
/// rejected like a step that increases χ²; at the starting values it is an error naming the
/// row. Residuals, a Jacobian or a covariance that are not finite (a σ so small that 1/σ²
/// overflows) are an error, [`IdentifyError::NonFinite`].
pub fn fit(problem: &Problem, initial: Option<&[f64]>, opts: &FitOptions) -> Result<Fit, IdentifyError> {
    problem.validate()?;
    let n = problem.parameters.len();
    let p0: Vec<f64> = match initial {
        Some(v) if v.len() == n => v.to_vec(),
        Some(v) => {
            return Err(IdentifyError::Conflict(format!("{} starting values for {n} parameters", v.len())));
        }
        None => problem.initial_values(),
    };
    if let Some((q, v)) = problem.parameters.iter().zip(&p0).find(|(_, v)| !v.is_finite()) {
        return Err(IdentifyError::Conflict(format!("parameter {} has no finite starting value (got {v})", q.name)));
    }
    let lm = levenberg_marquardt::Options {
        max_iterations: opts.max_iterations,
        gradient_tolerance: opts.gradient_tolerance,
        step_tolerance: opts.step_tolerance,
        cost_tolerance: opts.chi_square_tolerance,
        ..Default::default()
    };
    let names = |at: &[f64]| describe(&problem.parameters, at);
    let solution = levenberg_marquardt::solve(&mut Weighted { problem, opts }, p0.clone(), &lm).map_err(|e| match e {
        LmError::Problem(e) => e,
        LmError::ZeroColumn { column } => IdentifyError::Insensitive(problem.parameters[column].name.clone()),
        LmError::NonFinite { what, cost, at } => IdentifyError::NonFinite { what, chi_square: cost, at: names(&at) },
        LmError::MaxIterations { limit, iterations, cost, at } => IdentifyError::NotConverged {
            reason: format!("the iteration limit ({limit}) was reached"),
            iterations,
            chi_square: cost,
            at: names(&at),
        },
        LmError::DampingOverflow { iterations, cost, at } => IdentifyError::NotConverged {
            reason: "no step reduces chi-square (damping overflowed)".into(),
            iterations,
            chi_square: cost,
            at: names(&at),
        },
        LmError::Singular { condition, direction } => {
            let combination = problem
                .parameters
                .iter()
                .zip(&direction)
                .filter(|(_, v)| v.abs() > 0.05)
                .map(|(q, v)| format!("{v:+.3}·{}", q.name))
                .collect::<Vec<_>>()
                .join(" ");
            IdentifyError::NotIdentifiable { combination: format!("{combination} (in units of each parameter's standard error)"), condition }
        }
        LmError::Decomposition => IdentifyError::Decomposition,
    })?;
    let d = solution.diagnostics;
    let (p, cov, eval) = (solution.parameters, solution.covariance, solution.sample.point);
    let (m, f, condition) = (eval.residuals.len(), d.cost, d.condition);
    let convergence = match d.termination {
        Termination::Gradient => Convergence::Gradient,
        Termination::Step => Convergence::Step,
        Termination::CostReduction => Convergence::ChiSquare,
        Termination::ExactFit => Convergence::ExactFit,
    };
    let (initial_chi_square, iterations, accepted, solves) = (d.initial_cost, d.iterations, d.accepted_steps, d.evaluations * problem.observations.len());
    let dof = m - n;
    let reduced = if dof > 0 { f / dof as f64 } else { f64::NAN };
    let parameters = problem
        .parameters
        .iter()
        .enumerate()
        .map(|(i, q)| FittedParameter {
            name: q.name.clone(),
            unit: q.unit(),
            description: q.description,
            initial: p0[i],
            value: p[i],
            standard_error: (cov[(i, i)] * reduced).sqrt(),
            standard_error_unscaled: cov[(i, i)].sqrt(),
        })
        .collect();
    let correlation = (0..n)
        .map(|i| (0..n).map(|j| cov[(i, j)] / (cov[(i, i)] * cov[(j, j)]).sqrt()).collect())
        .collect();
    let mut residuals = Vec::with_capacity(m);
    let mut r = 0;
    for (i, o) in problem.observations.iter().enumerate() {
        for meas in &o.measurements {
            residuals.push(Residual {
                observation: i,
                label: o.label.clone(),
                output: meas.output,
                observed: meas.value,
                predicted: eval.predictions[r],
                sigma: meas.sigma,
                normalised: eval.residuals[r],
            });
            r += 1;
        }
    }
    let mut model = problem.model.clone();
    let mut zcg_mass = problem.zcg_mass;
    for (q, v) in problem.parameters.iter().zip(&p) {
        q.apply(&mut model, &mut zcg_mass, *v);
    }
    Ok(Fit {
        parameters,
        covariance: (0..n).map(|i| (0..n).map(|j| cov[(i, j)]).collect()).collect(),
        correlation,
        condition,
        residuals,
        chi_square: f,
        initial_chi_square,
        degrees_of_freedom: dof,
        reduced_chi_square: reduced,
        iterations,
        accepted_steps: accepted,
        equilibrium_solves: solves,
        convergence,
        model,
        zcg_mass,
        states: eval.states,
    })
}
