//! Periodic orbits of the reduced 8-state field by single shooting, with their Floquet
//! multipliers.
//!
//! The state is `s = (φ, θ, v1, v2, v3, ω1, ω2, ω3)` of
//! [`attitude_velocity_field`](crate::stability::attitude_velocity_field) (position and heading
//! are cyclic, so a limit cycle of the glider is a periodic orbit of this field). The unknowns
//! are the initial point `s0 ∈ R⁸` and the period `T`; the equations are
//!
//! ```text
//! s(T; s0) − s0 = 0                     (8 equations: the orbit closes)
//! (s0 − s_g) · f(s_g) = 0               (phase condition: s0 on the hyperplane through the
//!                                        guess s_g normal to the flow there)
//! ```
//!
//! Newton's Jacobian is the bordered matrix `[[M − I, f(s(T))], [f(s_g)ᵀ, 0]]`, where the
//! monodromy `M = ∂s(T)/∂s0` comes from the variational equations `Φ̇ = J(s) Φ`, `Φ(0) = I`,
//! integrated with the state (72 equations); `J` is the exact Jacobian of the field by
//! automatic differentiation ([`linearise`]). The Floquet multipliers are the eigenvalues of
//! `M`; one of them is 1 (the flow direction) to the accuracy of the orbit, and the orbit is
//! orbitally stable when the other seven lie inside the unit circle.
//!
//! The roll φ enters the field only through sin φ and cos φ, but the orbit must close in φ
//! itself: a tumbling motion whose roll keeps growing is not a periodic orbit of this
//! formulation, and the shooting is meant for motions classified periodic
//! ([`crate::sim::motion::MotionClass::Periodic`]).
//!
//! Everything is capped: Newton iterations, step halvings, integrator steps, the period's
//! range. No panic, no hang.

use nalgebra::{Complex, SMatrix, SVector};

use super::dopri::{Dopri5, DopriError, DopriOptions};
use crate::dynamics::{Controls, Model};
use crate::stability::{assess, attitude_velocity_field, linearise, StabilityError};

/// Settings of the shooting Newton.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ShootingOptions {
    /// Most Newton iterations (1 to 200). Default 30.
    pub max_iterations: usize,
    /// Converged when the max-norm of the residual (closure and phase) is below this. Default 1e-10.
    pub tolerance: f64,
    /// Integrator of the state and its variational equations. Default rtol 1e-11,
    /// atol 1e-13, at most 2,000,000 steps per period.
    pub integrator: DopriOptions,
    /// The period may range over [T_guess / factor, T_guess · factor] (factor > 1). Default 4.
    pub period_factor: f64,
    /// Step halvings of the damped Newton step per iteration (0 to 60). Default 20.
    pub max_halvings: usize,
}

impl Default for ShootingOptions {
    fn default() -> Self {
        ShootingOptions {
            max_iterations: 30,
            tolerance: 1e-10,
            integrator: DopriOptions { rtol: 1e-11, atol: 1e-13, max_steps: 2_000_000, ..DopriOptions::default() },
            period_factor: 4.0,
            max_halvings: 20,
        }
    }
}

impl ShootingOptions {
    /// Check the settings: a typed error naming the field, its value and what is allowed.
    pub fn validate(&self) -> Result<(), ShootingError> {
        let bad = |name: &'static str, value: f64, allowed: &'static str| Err(ShootingError::InvalidOption { name, value, allowed });
        if !(1..=200).contains(&self.max_iterations) {
            return bad("max_iterations", self.max_iterations as f64, "an integer from 1 to 200");
        }
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return bad("tolerance", self.tolerance, "a number in (0, 1)");
        }
        if !(self.period_factor > 1.0 && self.period_factor <= 1e3) {
            return bad("period_factor", self.period_factor, "a number in (1, 1000]");
        }
        if self.max_halvings > 60 {
            return bad("max_halvings", self.max_halvings as f64, "an integer from 0 to 60");
        }
        Ok(())
    }
}

/// A periodic orbit of the reduced field and its Floquet analysis.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PeriodicOrbit {
    /// A point of the orbit, `(φ, θ, v1, v2, v3, ω1, ω2, ω3)` (rad, m/s, rad/s), on the
    /// phase hyperplane of the guess.
    pub initial: [f64; 8],
    /// Period (s).
    #[cfg_attr(feature = "serde", serde(rename = "period_s"))]
    pub period: f64,
    /// Floquet multipliers (eigenvalues of the monodromy), by decreasing modulus.
    #[cfg_attr(feature = "serde", serde(serialize_with = "serial::complex_list"))]
    pub floquet_multipliers: Vec<Complex<f64>>,
    /// |μ − 1| of the multiplier nearest 1 (the flow direction): small when the orbit is accurate.
    pub trivial_multiplier_error: f64,
    /// Largest modulus of the other seven multipliers.
    pub largest_nontrivial_modulus: f64,
    /// Orbitally stable: the seven non-trivial multipliers lie inside the unit circle.
    pub stable: bool,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Max-norm of the residual (closure and phase) at the solution.
    pub residual_norm: f64,
    /// The monodromy matrix ∂s(T)/∂s0.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub monodromy: SMatrix<f64, 8, 8>,
}

/// Why no periodic orbit was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ShootingError {
    #[error("invalid shooting option {name} = {value}: must be {allowed}")]
    InvalidOption { name: &'static str, value: f64, allowed: &'static str },
    #[error("the guess is not usable: {0}")]
    BadGuess(&'static str),
    #[error("the period left its range: T = {period} s (allowed ({min}, {max}) s)")]
    PeriodOutOfRange { period: f64, min: f64, max: f64 },
    #[error("integrating one period failed: {0}")]
    Integration(#[source] DopriError),
    #[error("a non-finite value appeared at Newton iteration {iteration}")]
    NonFinite { iteration: usize },
    #[error("the bordered shooting Jacobian is singular at Newton iteration {iteration}")]
    Singular { iteration: usize },
    #[error("Newton did not converge in {iterations} iterations: residual {residual:e} (tolerance {tolerance:e})")]
    NotConverged { iterations: usize, residual: f64, tolerance: f64 },
    #[error("the damped Newton step could not reduce the residual {residual:e} at iteration {iteration}")]
    LineSearch { iteration: usize, residual: f64 },
    #[error("Floquet multipliers: {0}")]
    Multipliers(#[source] StabilityError),
}

/// The end point s(T; s0) of the reduced field (eq 5.1 kinematics, (3.4)–(3.5) dynamics).
pub fn flow(model: &Model, u: &Controls, s0: &[f64; 8], period: f64, integrator: &DopriOptions) -> Result<[f64; 8], DopriError> {
    let f = |_t: f64, y: &SVector<f64, 8>| -> SVector<f64, 8> {
        let a: [f64; 8] = (*y).into();
        SVector::from(attitude_velocity_field(model, &a, *u))
    };
    let mut d = Dopri5::new(&f, 0.0, SVector::from(*s0), *integrator)?;
    while d.t() < period {
        d.step(&f, period)?;
    }
    Ok((*d.y()).into())
}

/// s(T; s0) and the monodromy ∂s(T)/∂s0: the state with its variational equations
/// Φ̇ = J(s) Φ, Φ(0) = I (72 equations).
pub fn flow_with_monodromy(model: &Model, u: &Controls, s0: &[f64; 8], period: f64, integrator: &DopriOptions) -> Result<([f64; 8], SMatrix<f64, 8, 8>), DopriError> {
    const N: usize = 72;
    let f = |_t: f64, y: &SVector<f64, N>| -> SVector<f64, N> {
        let s: [f64; 8] = std::array::from_fn(|i| y[i]);
        let fs = attitude_velocity_field(model, &s, *u);
        let j = linearise(model, &s, u);
        let phi = SMatrix::<f64, 8, 8>::from_column_slice(&y.as_slice()[8..]);
        let dphi = j * phi;
        let mut out = SVector::<f64, N>::zeros();
        out.as_mut_slice()[..8].copy_from_slice(&fs);
        out.as_mut_slice()[8..].copy_from_slice(dphi.as_slice());
        out
    };
    let mut y0 = SVector::<f64, N>::zeros();
    y0.as_mut_slice()[..8].copy_from_slice(s0);
    y0.as_mut_slice()[8..].copy_from_slice(SMatrix::<f64, 8, 8>::identity().as_slice());
    let mut d = Dopri5::new(&f, 0.0, y0, *integrator)?;
    while d.t() < period {
        d.step(&f, period)?;
    }
    let y = d.y();
    let s: [f64; 8] = std::array::from_fn(|i| y[i]);
    Ok((s, SMatrix::<f64, 8, 8>::from_column_slice(&y.as_slice()[8..])))
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| if x.is_nan() { f64::NAN } else { m.max(x.abs()) })
}

/// Residual (closure, phase) of (s0, T) against the guess `sg` with flow direction `fg`.
fn residual(end: &[f64; 8], s0: &[f64; 8], sg: &[f64; 8], fg: &[f64; 8]) -> SVector<f64, 9> {
    let mut r = SVector::<f64, 9>::zeros();
    for i in 0..8 {
        r[i] = end[i] - s0[i];
        r[8] += (s0[i] - sg[i]) * fg[i];
    }
    r
}

/// A periodic orbit through the neighbourhood of `guess` with period near `period_guess`
/// (s), by single shooting with a damped Newton; Floquet multipliers and stability of the
/// result.
pub fn shoot(model: &Model, u: &Controls, guess: &[f64; 8], period_guess: f64, opts: &ShootingOptions) -> Result<PeriodicOrbit, ShootingError> {
    opts.validate()?;
    if !guess.iter().all(|x| x.is_finite()) {
        return Err(ShootingError::BadGuess("the initial point has a non-finite component"));
    }
    if !(period_guess > 0.0 && period_guess.is_finite()) {
        return Err(ShootingError::BadGuess("the period guess must be positive and finite"));
    }
    let fg = attitude_velocity_field(model, guess, *u);
    let fg_norm = fg.iter().map(|x| x * x).sum::<f64>().sqrt();
    // an (almost) equilibrium: the phase condition would be degenerate
    if !(fg_norm >= 100.0 * opts.tolerance && fg_norm.is_finite()) {
        return Err(ShootingError::BadGuess("the field (almost) vanishes at the guess, |f| < 100 × tolerance, or is non-finite: an equilibrium, not a point of a cycle"));
    }
    // the phase condition with a unit normal keeps the equations' scales comparable
    let ng: [f64; 8] = std::array::from_fn(|i| fg[i] / fg_norm);
    let (t_min, t_max) = (period_guess / opts.period_factor, period_guess * opts.period_factor);
    let check_t = |t: f64| {
        if t > t_min && t < t_max && t.is_finite() {
            Ok(())
        } else {
            Err(ShootingError::PeriodOutOfRange { period: t, min: t_min, max: t_max })
        }
    };

    let mut s0 = *guess;
    let mut period = period_guess;
    let (mut end, mut m) = flow_with_monodromy(model, u, &s0, period, &opts.integrator).map_err(ShootingError::Integration)?;
    let mut r = residual(&end, &s0, guess, &ng);
    let mut rn = max_abs(r.as_slice());
    let mut iterations = 0;
    while !(rn < opts.tolerance) {
        if !rn.is_finite() {
            return Err(ShootingError::NonFinite { iteration: iterations });
        }
        if iterations >= opts.max_iterations {
            return Err(ShootingError::NotConverged { iterations, residual: rn, tolerance: opts.tolerance });
        }
        iterations += 1;
        // bordered Jacobian [[M − I, f(s(T))], [n_gᵀ, 0]]
        let fe = attitude_velocity_field(model, &end, *u);
        let mut jac = SMatrix::<f64, 9, 9>::zeros();
        for i in 0..8 {
            for j in 0..8 {
                jac[(i, j)] = m[(i, j)] - if i == j { 1.0 } else { 0.0 };
            }
            jac[(i, 8)] = fe[i];
            jac[(8, i)] = ng[i];
        }
        if !jac.iter().all(|x| x.is_finite()) {
            return Err(ShootingError::NonFinite { iteration: iterations });
        }
        let dx = jac.lu().solve(&(-r)).ok_or(ShootingError::Singular { iteration: iterations })?;
        if !dx.iter().all(|x| x.is_finite()) {
            return Err(ShootingError::Singular { iteration: iterations });
        }
        // damped step: halve until the residual decreases (the period stays in range)
        let mut lambda = 1.0;
        let mut accepted = None;
        for _ in 0..=opts.max_halvings {
            let s_try: [f64; 8] = std::array::from_fn(|i| s0[i] + lambda * dx[i]);
            let t_try = period + lambda * dx[8];
            if check_t(t_try).is_ok() {
                if let Ok((e, mm)) = flow_with_monodromy(model, u, &s_try, t_try, &opts.integrator) {
                    let r_try = residual(&e, &s_try, guess, &ng);
                    let rn_try = max_abs(r_try.as_slice());
                    if rn_try.is_finite() && rn_try < rn {
                        accepted = Some((s_try, t_try, e, mm, r_try, rn_try));
                        break;
                    }
                }
            }
            lambda *= 0.5;
        }
        match accepted {
            Some((s_new, t_new, e, mm, r_new, rn_new)) => {
                s0 = s_new;
                period = t_new;
                end = e;
                m = mm;
                r = r_new;
                rn = rn_new;
            }
            None => {
                // say why: the full step's period out of range, else no decrease
                check_t(period + dx[8])?;
                return Err(ShootingError::LineSearch { iteration: iterations, residual: rn });
            }
        }
    }
    check_t(period)?;
    let st = assess(&m).map_err(ShootingError::Multipliers)?;
    let mut mult = st.eigenvalues;
    mult.sort_by(|a, b| b.norm().partial_cmp(&a.norm()).unwrap_or(std::cmp::Ordering::Equal).then(b.im.partial_cmp(&a.im).unwrap_or(std::cmp::Ordering::Equal)));
    let one = Complex::new(1.0, 0.0);
    let trivial = (0..mult.len()).min_by(|&a, &b| (mult[a] - one).norm().partial_cmp(&(mult[b] - one).norm()).unwrap_or(std::cmp::Ordering::Equal)).unwrap_or(0);
    let trivial_multiplier_error = (mult[trivial] - one).norm();
    let largest = mult.iter().enumerate().filter(|(i, _)| *i != trivial).map(|(_, z)| z.norm()).fold(0.0f64, f64::max);
    Ok(PeriodicOrbit {
        initial: s0,
        period,
        floquet_multipliers: mult,
        trivial_multiplier_error,
        largest_nontrivial_modulus: largest,
        stable: largest < 1.0,
        iterations,
        residual_norm: rn,
        monodromy: m,
    })
}

#[cfg(feature = "serde")]
pub(crate) mod serial {
    use nalgebra::Complex;
    use serde::ser::{SerializeSeq, Serializer};

    use crate::equilibrium::record::Eigenvalue;

    pub fn complex_list<S: Serializer>(v: &[Complex<f64>], s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(v.len()))?;
        for z in v {
            seq.serialize_element(&Eigenvalue { re: z.re, im: z.im })?;
        }
        seq.end()
    }
}
