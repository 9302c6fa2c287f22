//! The feedforward of curve tracking (§8.3.1): the inverse spiral mapping (8.14)–(8.37) of the
//! reference (κ(t), τ(t), V(t)) at every controller tick, each solve warm-started from the
//! previous tick's solution (and from `solve_inverse`'s default start if that fails).
//!
//! It gives the feedforward controls u_ff = (r_p1, m0, δ) and the steady outputs
//! y* = (φ*, θ*, v1*) of the matching spiral, about which the 2-DOF feedback acts (§8.3.3).
//!
//! **A failed inverse is an error**, never a silent hold: a reference (κ, τ, V) without a
//! steady spiral (Newton fails, or the root is not physical), or one whose controls fall
//! outside the vehicle's actuator ranges, stops the run before it flies, naming the tick's
//! time and the reference there ([`FeedforwardError`]). The whole plan is computed before the
//! loop runs (the reference is known in advance); it is the same computation as one solve per
//! tick, and a run never half-flies on a plan that breaks later.

use crate::dynamics::{Controls, Model};
use crate::equilibrium::spiral::{self, ansatz};
use crate::equilibrium::{EquilibriumError, NewtonOptions};
use crate::vehicle::Actuator;

use super::reference::{Reference, Target};

/// The feedforward at one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FeedforwardPoint {
    #[cfg_attr(feature = "serde", serde(rename = "t_s"))]
    pub t: f64,
    pub target: Target,
    /// The inverse mapping's controls u_ff = (r_p1, m0, δ) (m, kg, rad), the order of (8.1).
    #[cfg_attr(feature = "serde", serde(rename = "u_ff"))]
    pub controls: [f64; 3],
    /// The steady outputs y* = (φ*, θ*, v1*) (rad, rad, m/s) of (8.41).
    pub outputs: [f64; 3],
    /// Newton iterations of this tick's inverse solve (0 when the target repeats the last).
    pub iterations: usize,
}

/// Why the feedforward has no value at a tick.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FeedforwardError {
    #[error("at t = {t} s the reference (κ = {} 1/m, τ = {} 1/m, V = {} m/s) has no steady spiral (inverse mapping (8.37)): {source}", target.curvature, target.torsion, target.speed)]
    NoSpiral { t: f64, target: Target, source: EquilibriumError },
    #[error("at t = {t} s the reference (κ = {} 1/m, τ = {} 1/m, V = {} m/s) needs {control} = {value}, outside the vehicle's range [{min}, {max}] (SI)", target.curvature, target.torsion, target.speed)]
    OutOfRange { t: f64, target: Target, control: &'static str, value: f64, min: f64, max: f64 },
}

/// The inverse mapping of `reference` at the ticks t_k = k·`period`, k = 0..=n, warm-started
/// from tick to tick; the controls must lie within `actuators` (m0, r_p1, tail).
pub fn plan(model: &Model, reference: &Reference, period: f64, n: usize, actuators: &[Actuator; 3]) -> Result<Vec<FeedforwardPoint>, FeedforwardError> {
    let opts = NewtonOptions::default();
    let mut out: Vec<FeedforwardPoint> = Vec::with_capacity(n + 1);
    let mut guess: Option<[f64; 7]> = None;
    for k in 0..=n {
        let t = k as f64 * period;
        let target = reference.at(t);
        if let Some(last) = out.last() {
            if last.target == target {
                out.push(FeedforwardPoint { t, iterations: 0, ..*last });
                continue;
            }
        }
        // warm start from the last tick; if that fails, the default start of solve_inverse
        // (the warm start's error is the one reported when both fail)
        let solve = |g| spiral::solve_inverse(model, target.curvature, target.torsion, target.speed, reference.turn, g, &opts);
        let inv = match solve(guess) {
            Ok(inv) => inv,
            Err(source) if guess.is_some() => solve(None).map_err(|_| FeedforwardError::NoSpiral { t, target, source })?,
            Err(source) => return Err(FeedforwardError::NoSpiral { t, target, source }),
        };
        let s = &inv.spiral;
        let c = s.controls;
        for (i, (name, value)) in [("m0", c.m0), ("r_p1", c.r_p1), ("tail", c.tail)].into_iter().enumerate() {
            let a = &actuators[i];
            if !(value >= a.min && value <= a.max) {
                return Err(FeedforwardError::OutOfRange { t, target, control: name, value, min: a.min, max: a.max });
            }
        }
        let (_, v, _) = ansatz(&s.state());
        guess = Some(inv.inverse_newton.x);
        out.push(FeedforwardPoint { t, target, controls: from_controls(&c), outputs: [s.phi, s.theta, v[0]], iterations: inv.inverse_newton.iterations });
    }
    Ok(out)
}

/// The controls in the order of (8.1), u = (r_p1, m0, δ).
pub fn from_controls(c: &Controls) -> [f64; 3] {
    [c.r_p1, c.m0, c.tail]
}

/// The controls of u = (r_p1, m0, δ).
pub fn to_controls(u: &[f64; 3]) -> Controls {
    Controls { m0: u[1], r_p1: u[0], tail: u[2] }
}

/// The ranges (min, max) of the vehicle's actuators (m0, r_p1, tail) in the order of
/// u = (r_p1, m0, δ).
pub fn ranges_in_u_order(actuators: &[Actuator; 3]) -> [(f64, f64); 3] {
    [1, 0, 2].map(|i| (actuators[i].min, actuators[i].max))
}
