//! Newton convergence regions (§5.2.2, Fig. 5.1): from which initial guesses does Newton's
//! method reach the steady spiral?

use crate::dynamics::{Controls, Model};
use crate::equilibrium::newton::{self, NewtonError, NewtonOptions};
use crate::equilibrium::spiral::{normalise_state, SpiralEquations};
use crate::equilibrium::wrap_angle;

/// What became of one initial guess.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Converged to the target equilibrium (within `match_tolerance` in every unknown).
    Target,
    /// Converged to another root (given normalised; `physical` = V > 0, |α|, |β| ≤ 45°).
    Elsewhere { root: [f64; 6], physical: bool },
    /// Did not converge; the reason in short form.
    Failed(FailReason),
}

/// Why a Newton run failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FailReason {
    MaxIterations,
    SingularJacobian,
    LineSearch,
    TrustRegion,
    NonFinite,
}

impl FailReason {
    pub fn as_str(self) -> &'static str {
        match self {
            FailReason::MaxIterations => "max_iterations",
            FailReason::SingularJacobian => "singular_jacobian",
            FailReason::LineSearch => "line_search",
            FailReason::TrustRegion => "trust_region",
            FailReason::NonFinite => "non_finite",
        }
    }
    /// A stable numeric code for binary outputs (1..=5).
    pub fn code(self) -> u8 {
        match self {
            FailReason::MaxIterations => 1,
            FailReason::SingularJacobian => 2,
            FailReason::LineSearch => 3,
            FailReason::TrustRegion => 4,
            FailReason::NonFinite => 5,
        }
    }
}

/// One point of a convergence map.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionPoint {
    pub outcome: Outcome,
    /// Iterations taken (to convergence, or until it failed).
    pub iterations: usize,
    /// ‖f‖∞ at the end (NaN if unknown).
    pub residual: f64,
}

/// Distance between two spiral states with angles compared modulo 2π.
pub fn state_distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    let mut d: f64 = 0.0;
    for i in 0..6 {
        let diff = if matches!(i, 0 | 1 | 4 | 5) { wrap_angle(a[i] - b[i]) } else { a[i] - b[i] };
        d = d.max(diff.abs());
    }
    d
}

/// Run Newton from `guess` and classify the result against `target`.
pub fn classify(model: &Model, controls: Controls, target: &[f64; 6], guess: [f64; 6], opts: &NewtonOptions, match_tolerance: f64) -> RegionPoint {
    let eqs = SpiralEquations { model, controls };
    match newton::solve(&eqs, guess, opts) {
        Ok(r) => {
            let mut x = r.x;
            normalise_state(&mut x);
            let outcome = if state_distance(&x, target) <= match_tolerance {
                Outcome::Target
            } else {
                let physical = x[3] > 0.0 && x[4].abs() <= 0.25 * std::f64::consts::PI && x[5].abs() <= 0.25 * std::f64::consts::PI;
                Outcome::Elsewhere { root: x, physical }
            };
            RegionPoint { outcome, iterations: r.iterations, residual: r.residual_norm }
        }
        Err(e) => {
            let (reason, iterations, residual) = match e {
                NewtonError::MaxIterations { iterations, residual_norm, .. } => (FailReason::MaxIterations, iterations, residual_norm),
                NewtonError::SingularJacobian { iteration, .. } => (FailReason::SingularJacobian, iteration, f64::NAN),
                NewtonError::LineSearchFailed { iteration, residual_norm, .. } => (FailReason::LineSearch, iteration, residual_norm),
                NewtonError::TrustRegionCollapsed { iteration, residual_norm, .. } | NewtonError::NoProgress { iteration, residual_norm, .. } => {
                    (FailReason::TrustRegion, iteration, residual_norm)
                }
                NewtonError::NonFinite { iteration, .. } => (FailReason::NonFinite, iteration, f64::NAN),
                // refused before the first iteration; `region_map::run`/`run_to` check the map's
                // options before any point, so a map never gets here
                NewtonError::InvalidOptions { .. } => (FailReason::MaxIterations, 0, f64::NAN),
            };
            RegionPoint { outcome: Outcome::Failed(reason), iterations, residual }
        }
    }
}
