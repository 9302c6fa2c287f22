//! The problem: a base model, the parameters and the observations; its predictions solve
//! the steady-motion equations, with the Jacobian from the implicit-function theorem.

use nalgebra::{DMatrix, SMatrix, SVector};
use num_dual::{jacobian, DualSVec64};

use crate::dynamics::{Controls, Model};
use crate::equilibrium::glide::{self, GlideEquations};
use crate::equilibrium::newton::{self, System};
use crate::equilibrium::spiral::{self, SpiralEquations};
use crate::equilibrium::{wrap_angle, EquilibriumError, NewtonOptions, Start};
use crate::scalar::Scalar;

use super::*;

/// What to fit: a base model, the parameters to vary, the observations.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// The model every other parameter comes from.
    pub model: Model,
    pub parameters: Vec<Parameter>,
    pub observations: Vec<Observation>,
    /// M in m_w·r_w3 = z_cg·M for rows that give z_cg (kg); required when any row does
    /// (it is the starting value when `zcg_mass` is fitted).
    pub zcg_mass: Option<f64>,
}

/// Outputs of a spiral state (θ, φ, ω3, V, α, β), in [`Output::ALL`] order (the glide angle
/// slot is 0).
pub(super) fn spiral_outputs<T: Scalar>(x: &[T; 6]) -> [T; 11] {
    let (k, v, _) = spiral::ansatz(x);
    let vz = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    let vz_d = k[0] * v[0] + k[2] * v[2]; // Table 5.2's variant without v2 (PARAMETERS.md)
    let (speed, w3) = (x[3], x[2]);
    let w = (w3 * w3).sqrt();
    let r = (speed * speed - vz * vz).sqrt() / w; // (5.6)
    let r_d = (speed * speed - vz_d * vz_d).sqrt() / w;
    let z = T::from(0.0);
    [x[0], x[1], x[2], x[3], x[4], x[5], vz, r, vz_d, r_d, z]
}

/// Outputs of a glide state (θ, V, α), in [`Output::ALL`] order (spiral-only slots 0).
pub(super) fn glide_outputs<T: Scalar>(x: &[T; 3]) -> [T; 11] {
    let z = T::from(0.0);
    let theta_g = x[0] - x[2]; // θ_g = θ − α (§4.1)
    let vz = -x[1] * theta_g.sin(); // depth rate −V sin θ_g, positive descending
    [x[0], z, z, x[1], x[2], z, vz, z, z, z, theta_g]
}

pub(super) fn out_index(o: Output) -> usize {
    Output::ALL.iter().position(|p| *p == o).expect("listed")
}

/// Parameter values formatted for messages: "mw_rw3 = 0.0063 kg*m, KD0 = 2.7 kg/m".
pub(super) fn describe(params: &[Parameter], p: &[f64]) -> String {
    params
        .iter()
        .zip(p)
        .map(|(q, v)| format!("{} = {} {}", q.name, crate::units::format_number(*v), q.unit()).trim_end().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Predictions of every measurement and their derivatives at one parameter vector.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Predicted outputs, one per measurement in observation order (SI).
    pub predictions: Vec<f64>,
    /// Normalised residuals (predicted − observed)/σ.
    pub residuals: Vec<f64>,
    /// d(prediction)/d(parameter), one row per measurement (SI per parameter unit).
    pub jacobian: DMatrix<f64>,
    /// The solved unknowns of every observation.
    pub states: Vec<Vec<f64>>,
}

impl Problem {
    /// The model and zcg mass of row `obs` at parameters `p`.
    fn row_model(&self, p: &[f64], obs: &Observation) -> Model {
        let mut m = self.model.clone();
        let mut zm = self.zcg_mass;
        for (q, v) in self.parameters.iter().zip(p) {
            q.apply(&mut m, &mut zm, *v);
        }
        if let (Some(z), Some(mass)) = (obs.z_cg, zm) {
            m.mw_rw[2] = z * mass; // m_w r_w3 = z_cg · M
        }
        m
    }

    /// The parameters' values in the base model.
    pub fn initial_values(&self) -> Vec<f64> {
        self.parameters
            .iter()
            .map(|q| q.get(&self.model, self.zcg_mass).unwrap_or(f64::NAN))
            .collect()
    }

    /// Number of residuals (measurements).
    pub fn residual_count(&self) -> usize {
        self.observations.iter().map(|o| o.measurements.len()).sum()
    }

    /// Check names, outputs and σ before fitting.
    pub fn validate(&self) -> Result<(), IdentifyError> {
        if self.parameters.is_empty() {
            return Err(IdentifyError::NoParameters);
        }
        if self.observations.is_empty() {
            return Err(IdentifyError::NoObservations);
        }
        for (i, a) in self.parameters.iter().enumerate() {
            for b in &self.parameters[..i] {
                if a.target == b.target {
                    let name = if a.name == b.name { a.name.clone() } else { format!("{} (= {})", a.name, b.name) };
                    return Err(IdentifyError::DuplicateParameter(name));
                }
            }
        }
        let has_zcg = self.observations.iter().any(|o| o.z_cg.is_some());
        let fits_zcg_mass = self.parameters.iter().any(|q| q.target == Target::ZcgMass);
        if has_zcg {
            if self.parameters.iter().any(|q| q.target == Target::MwRw(2)) {
                return Err(IdentifyError::Conflict(
                    "mw_rw3 is set row by row from z_cg (m_w·r_w3 = z_cg·M) and cannot also be fitted; fit zcg_mass (the mass M) instead".into(),
                ));
            }
            match self.zcg_mass {
                Some(m) if m.is_finite() && m > 0.0 => {}
                Some(m) => return Err(IdentifyError::Conflict(format!("the mass M of m_w·r_w3 = z_cg·M must be positive (got {m} kg)"))),
                None => {
                    return Err(IdentifyError::Conflict(
                        "rows give z_cg, which needs the mass M of m_w·r_w3 = z_cg·M (e.g. 4.2 kg)".into(),
                    ))
                }
            }
        } else if fits_zcg_mass {
            return Err(IdentifyError::Conflict(
                "zcg_mass can only be fitted to rows that give z_cg (m_w·r_w3 = z_cg·M)".into(),
            ));
        }
        for o in &self.observations {
            let bad = |message: String| IdentifyError::InvalidObservation { row: o.label.clone(), message };
            let u = o.controls;
            if !(u.m0.is_finite() && u.r_p1.is_finite() && u.tail.is_finite()) {
                return Err(bad(format!("controls must be finite: {u:?}")));
            }
            if o.kind == MotionKind::Glide && u.tail != 0.0 {
                return Err(bad("a glide has tail angle 0".into()));
            }
            if let Some(z) = o.z_cg {
                if !z.is_finite() {
                    return Err(bad(format!("z_cg must be finite (got {z})")));
                }
            }
            if o.measurements.is_empty() {
                return Err(bad("no measured outputs".into()));
            }
            for (j, m) in o.measurements.iter().enumerate() {
                if !m.output.applies_to(o.kind) {
                    return Err(bad(format!("a steady {} has no output {}", o.kind.as_str(), m.output)));
                }
                if o.measurements[..j].iter().any(|n| n.output == m.output) {
                    return Err(bad(format!("output {} is given twice", m.output)));
                }
                if !m.value.is_finite() {
                    return Err(bad(format!("{} = {} is not finite", m.output, m.value)));
                }
                if !(m.sigma > 0.0 && m.sigma.is_finite()) {
                    return Err(bad(format!("{}: the standard deviation must be positive and finite (got {})", m.output, m.sigma)));
                }
            }
        }
        let (m, n) = (self.residual_count(), self.parameters.len());
        if m < n {
            return Err(IdentifyError::TooFewResiduals { residuals: m, parameters: n });
        }
        Ok(())
    }

    /// Solve every row at parameters `p` (warm-started from `warm`, one state per row, when
    /// given) and return predictions, normalised residuals and the Jacobian.
    pub fn evaluate(&self, p: &[f64], warm: Option<&[Vec<f64>]>, opts: &FitOptions) -> Result<Evaluation, IdentifyError> {
        let m = self.residual_count();
        let n = self.parameters.len();
        let mut predictions = Vec::with_capacity(m);
        let mut residuals = Vec::with_capacity(m);
        let mut jac = DMatrix::zeros(m, n);
        let mut states = Vec::with_capacity(self.observations.len());
        let mut r = 0;
        for (i, obs) in self.observations.iter().enumerate() {
            let model = self.row_model(p, obs);
            let guess = warm.and_then(|w| w.get(i));
            let fail = |source: EquilibriumError| IdentifyError::RowFailed {
                row: obs.label.clone(),
                kind: obs.kind.as_str(),
                at: describe(&self.parameters, p),
                source,
            };
            // dy/dp for every output of this row (11 × n), from the implicit-function theorem.
            let (y, dy) = match obs.kind {
                MotionKind::Spiral => {
                    let x = solve_spiral(&model, obs.controls, guess, &opts.newton).map_err(fail)?;
                    let (_, jx) = newton::residual_and_jacobian(&SpiralEquations { model: &model, controls: obs.controls }, &x);
                    let res = |m: &Model| SpiralEquations { model: m, controls: obs.controls }.residual::<f64>(&x);
                    let dxdp = self.implicit_dxdp(p, obs, &jx, res, opts);
                    let (y, dydx) = jacobian(
                        |xd: SVector<DualSVec64<6>, 6>| {
                            let a: [DualSVec64<6>; 6] = xd.into();
                            SVector::from(spiral_outputs(&a))
                        },
                        &SVector::from(x),
                    );
                    states.push(x.to_vec());
                    (y, dxdp.map(|d| mul_dense(&dydx, &d)))
                }
                MotionKind::Glide => {
                    let x = solve_glide(&model, obs.controls, guess, &opts.newton).map_err(fail)?;
                    let (m0, r_p1) = (obs.controls.m0, obs.controls.r_p1);
                    let (_, jx) = newton::residual_and_jacobian(&GlideEquations { model: &model, m0, r_p1 }, &x);
                    let res = |m: &Model| GlideEquations { model: m, m0, r_p1 }.residual::<f64>(&x);
                    let dxdp = self.implicit_dxdp(p, obs, &jx, res, opts);
                    let (y, dydx) = jacobian(
                        |xd: SVector<DualSVec64<3>, 3>| {
                            let a: [DualSVec64<3>; 3] = xd.into();
                            SVector::from(glide_outputs(&a))
                        },
                        &SVector::from(x),
                    );
                    states.push(x.to_vec());
                    (y, dxdp.map(|d| mul_dense(&dydx, &d)))
                }
            };
            let dy = dy.ok_or_else(|| {
                fail(EquilibriumError::InvalidRequest(
                    "the Jacobian of the steady-motion equations is singular at the solution (no implicit derivative)".into(),
                ))
            })?;
            for meas in &obs.measurements {
                let k = out_index(meas.output);
                let pred = y[k];
                let mut diff = pred - meas.value;
                if meas.output.is_angle() {
                    diff = wrap_angle(diff);
                }
                predictions.push(pred);
                residuals.push(diff / meas.sigma);
                for j in 0..n {
                    jac[(r, j)] = dy[(k, j)];
                }
                r += 1;
            }
        }
        Ok(Evaluation { predictions, residuals, jacobian: jac, states })
    }

    /// dx*/dp = −(∂f/∂x)⁻¹ ∂f/∂p at a solved row: `jx` = ∂f/∂x (exact, AD), ∂f/∂p by
    /// central differences of `residual` (the row's residual at the solved x, as a function
    /// of the row model). `None` if ∂f/∂x is singular.
    fn implicit_dxdp<const N: usize>(
        &self,
        p: &[f64],
        obs: &Observation,
        jx: &SMatrix<f64, N, N>,
        residual: impl Fn(&Model) -> [f64; N],
        opts: &FitOptions,
    ) -> Option<DMatrix<f64>> {
        let n = p.len();
        let mut out = DMatrix::zeros(N, n);
        let mut pp = p.to_vec();
        for j in 0..n {
            let h = if p[j] != 0.0 { opts.parameter_step * p[j].abs() } else { opts.parameter_step };
            pp[j] = p[j] + h;
            let fp = residual(&self.row_model(&pp, obs));
            pp[j] = p[j] - h;
            let fm = residual(&self.row_model(&pp, obs));
            pp[j] = p[j];
            let dfdp: SVector<f64, N> = SVector::from_fn(|i, _| (fp[i] - fm[i]) / (2.0 * h));
            let dx = newton::lu_solve(jx, &(-dfdp))?;
            for i in 0..N {
                out[(i, j)] = dx[i];
            }
        }
        Some(out)
    }
}

/// (11 × N) · (N × n) into a dense matrix.
pub(super) fn mul_dense<const N: usize>(dydx: &SMatrix<f64, 11, N>, dxdp: &DMatrix<f64>) -> DMatrix<f64> {
    let n = dxdp.ncols();
    DMatrix::from_fn(11, n, |r, c| (0..N).map(|k| dydx[(r, k)] * dxdp[(k, c)]).sum())
}

/// A spiral for `controls`: from the warm start if given, else (or if that fails) by
/// [`spiral::solve`]'s strategies (the dissertation's guess, the warm start as user guess,
/// continuation from the straight glide).
pub(super) fn solve_spiral(model: &Model, controls: Controls, warm: Option<&Vec<f64>>, opts: &NewtonOptions) -> Result<[f64; 6], EquilibriumError> {
    let guess: Option<[f64; 6]> = warm.and_then(|w| w.as_slice().try_into().ok());
    if let Some(g) = guess {
        if let Ok(s) = spiral::solve_from(model, controls, g, opts, Start::UserGuess) {
            return Ok(s.state());
        }
    }
    spiral::solve(model, controls, guess, opts).map(|s| s.state())
}

/// A glide for (m0, r_p1): from the warm start if given (Newton on (4.7)–(4.9), the root
/// checked as physical), else by [`glide::solve`]'s guesses.
pub(super) fn solve_glide(model: &Model, controls: Controls, warm: Option<&Vec<f64>>, opts: &NewtonOptions) -> Result<[f64; 3], EquilibriumError> {
    let guess: Option<[f64; 3]> = warm.and_then(|w| w.as_slice().try_into().ok());
    // from the warm start when it gives a physical glide, else from the default start
    let glide_controls = Controls { tail: 0.0, ..controls };
    let warm_solved = guess.and_then(|g| glide::solve_from(model, glide_controls, g, opts, Start::UserGuess).ok());
    warm_solved.map_or_else(|| glide::solve(model, glide_controls, None, opts), Ok).map(|g| [g.theta, g.speed, g.alpha])
}
