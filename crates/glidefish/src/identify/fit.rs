//! The fit: Levenberg–Marquardt on the σ-weighted residuals, its options and its result
//! (values, covariance, standard errors, correlation, residuals, convergence).

use std::fmt;

use nalgebra::{DMatrix, DVector};

use crate::dynamics::Model;
use crate::equilibrium::NewtonOptions;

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

pub(super) fn chi2(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// Fit the problem's parameters by Levenberg–Marquardt, starting from `initial` (default:
/// the parameters' values in [`Problem::model`]).
///
/// The step solves (JᵀJ + μD)δ = −Jᵀr with D = diag(JᵀJ), kept non-decreasing (Marquardt's
/// scaling, as in MINPACK `lmder`, so that parameters of any unit are treated alike); μ is
/// updated by the gain ratio ρ of actual to predicted reduction (Nielsen's rule: μ ←
/// μ·max(1/3, 1 − (2ρ − 1)³) after an accepted step, μ ← μν, ν ← 2ν after a rejected one).
/// A trial step at which some row's equilibrium cannot be solved is rejected like a step
/// that increases χ²; at the starting values it is an error naming the row.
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
    let mut p = p0.clone();
    let mut eval = problem.evaluate(&p, None, opts)?;
    let mut solves = problem.observations.len();
    let m = eval.residuals.len();
    let weighted = |e: &Evaluation| -> DMatrix<f64> {
        // J of the normalised residuals: rows divided by σ.
        let mut j = e.jacobian.clone();
        let mut r = 0;
        for o in &problem.observations {
            for meas in &o.measurements {
                for c in 0..n {
                    j[(r, c)] /= meas.sigma;
                }
                r += 1;
            }
        }
        j
    };
    let mut jac = weighted(&eval);
    for c in 0..n {
        if jac.column(c).iter().all(|v| *v == 0.0) {
            return Err(IdentifyError::Insensitive(problem.parameters[c].name.clone()));
        }
    }
    let initial_chi_square = chi2(&eval.residuals);
    let mut f = initial_chi_square;
    let mut d = DVector::<f64>::zeros(n);
    let mut mu = 1e-3; // relative to D = diag(JᵀJ): dimensionless
    let mut nu = 2.0;
    let mut iterations = 0;
    let mut accepted = 0;
    let convergence;
    'outer: loop {
        let r = DVector::from_vec(eval.residuals.clone());
        let a = jac.transpose() * &jac;
        let g = jac.transpose() * &r;
        for c in 0..n {
            d[c] = d[c].max(a[(c, c)]);
        }
        // rms residual below 1e-10 σ: the equilibria's own solve tolerance is the floor
        if f <= 1e-20 * m as f64 {
            convergence = Convergence::ExactFit;
            break;
        }
        // gradient test (cosine of the angle between r and each column of J)
        let rn = r.norm();
        let gmax = (0..n).map(|c| g[c].abs() / (a[(c, c)].sqrt() * rn).max(f64::MIN_POSITIVE)).fold(0.0, f64::max);
        if gmax <= opts.gradient_tolerance {
            convergence = Convergence::Gradient;
            break;
        }
        loop {
            if iterations >= opts.max_iterations {
                return Err(IdentifyError::NotConverged {
                    reason: format!("the iteration limit ({}) was reached", opts.max_iterations),
                    iterations,
                    chi_square: f,
                    at: describe(&problem.parameters, &p),
                });
            }
            iterations += 1;
            let mut lhs = a.clone();
            for c in 0..n {
                lhs[(c, c)] += mu * d[c];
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
            let p_scaled = DVector::from_vec(p.clone()).component_mul(&dsq).norm();
            if step_scaled <= opts.step_tolerance * (p_scaled + opts.step_tolerance) {
                convergence = Convergence::Step;
                break 'outer;
            }
            let trial: Vec<f64> = p.iter().zip(delta.iter()).map(|(a, b)| a + b).collect();
            // predicted reduction of ½χ²: ½ δᵀ(μDδ − g)
            let predicted = 0.5 * delta.dot(&(delta.component_mul(&d) * mu - &g));
            solves += problem.observations.len();
            let trial_eval = match problem.evaluate(&trial, Some(&eval.states), opts) {
                Ok(e) => Some(e),
                Err(IdentifyError::RowFailed { .. }) => None,
                Err(e) => return Err(e),
            };
            let gain = trial_eval.as_ref().map(|e| {
                let fnew = chi2(&e.residuals);
                (fnew, if predicted > 0.0 { 0.5 * (f - fnew) / predicted } else { -1.0 })
            });
            match gain {
                Some((fnew, rho)) if rho > 0.0 && fnew.is_finite() => {
                    let small = (f - fnew) <= opts.chi_square_tolerance * f && 2.0 * predicted <= opts.chi_square_tolerance * f;
                    p = trial;
                    eval = trial_eval.expect("some");
                    jac = weighted(&eval);
                    f = fnew;
                    accepted += 1;
                    mu *= (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
                    nu = 2.0;
                    if small {
                        convergence = Convergence::ChiSquare;
                        break 'outer;
                    }
                    continue 'outer;
                }
                Some((fnew, _)) if fnew.is_finite()
                    && (fnew - f).abs() <= opts.chi_square_tolerance * f
                    && 2.0 * predicted <= opts.chi_square_tolerance * f =>
                {
                    // MINPACK's ftol test on a rejected step: neither the actual nor the
                    // predicted change of χ² is significant.
                    convergence = Convergence::ChiSquare;
                    break 'outer;
                }
                _ => {
                    mu *= nu;
                    nu *= 2.0;
                    if !mu.is_finite() || mu > 1e300 {
                        return Err(IdentifyError::NotConverged {
                            reason: "no step reduces chi-square (damping overflowed)".into(),
                            iterations,
                            chi_square: f,
                            at: describe(&problem.parameters, &p),
                        });
                    }
                }
            }
        }
    }

    // Covariance (JᵀJ)⁻¹ through the correlation-scaled matrix, which shows identifiability.
    let a = jac.transpose() * &jac;
    let s: DVector<f64> = DVector::from_fn(n, |i, _| 1.0 / a[(i, i)].sqrt());
    let scaled = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * s[i] * s[j]);
    let eig = scaled.clone().symmetric_eigen();
    let (mut lo, mut hi, mut lo_i) = (f64::INFINITY, 0.0f64, 0);
    for (i, v) in eig.eigenvalues.iter().enumerate() {
        if *v < lo {
            lo = *v;
            lo_i = i;
        }
        hi = hi.max(*v);
    }
    let condition = if lo > 0.0 { hi / lo } else { f64::INFINITY };
    if !(condition < 1e12) {
        let v = eig.eigenvectors.column(lo_i);
        let combination = problem
            .parameters
            .iter()
            .enumerate()
            .filter(|(i, _)| v[*i].abs() > 0.05)
            .map(|(i, q)| format!("{:+.3}·{}", v[i], q.name))
            .collect::<Vec<_>>()
            .join(" ");
        return Err(IdentifyError::NotIdentifiable { combination: format!("{combination} (in units of each parameter's standard error)"), condition });
    }
    let inv_scaled = eig.eigenvectors.clone() * DMatrix::from_diagonal(&eig.eigenvalues.map(|l| 1.0 / l)) * eig.eigenvectors.transpose();
    let cov = DMatrix::from_fn(n, n, |i, j| inv_scaled[(i, j)] * s[i] * s[j]);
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
