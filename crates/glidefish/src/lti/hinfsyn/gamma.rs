//! The γ-iteration: from a computed bracket down to the smallest achievable γ.
//!
//! Facts used: the feasible set is an interval (γ_opt, ∞); X∞(γ) and Y∞(γ) are
//! non-increasing in γ where they exist, so ρ(γ) = ρ(X∞Y∞) is non-increasing, and at a
//! feasible γ_hi every feasible γ < γ_hi has γ² > ρ(γ) ≥ ρ(γ_hi): √ρ(γ_hi) is a lower bound
//! of γ_opt. Near the optimum ρ(γ) varies slowly when the coupling condition is the active
//! one, so √ρ is also a good estimate of γ_opt.
//!
//! 1. Lower bound: the feedthrough bound of D₁₁ (no controller changes those blocks; γ must
//!    exceed it strictly).
//! 2. Upper bound: start at 2× that bound (or 1 if it is 0). While γ is infeasible: if only
//!    the coupling failed (ρ > γ²), jump to √ρ·(1 + tol/2) (feasible whenever X∞, Y∞ still
//!    exist there, by the monotonicity); if a Riccati condition failed, multiply by 10 (at most
//!    16 decades: beyond that, no controller is reported).
//! 3. Shrink [γ_lo, γ_hi] until γ_hi − γ_lo ≤ tol·γ_hi, γ_lo raised to √ρ(γ_hi) whenever
//!    that is larger. The next γ is, in this order:
//!    - γ_lo·(1 + tol/2) once for each new γ_lo that is a bound not yet tested (the
//!      feedthrough bound, √ρ(γ_hi)): the optimum often sits right there;
//!    - if γ_lo failed only the coupling condition: the regula-falsi root in u = ln γ of
//!      φ(u) = 2u − ln ρ(e^u) (nearly linear where ρ is flat, and tame where ρ grows like a
//!      power of 1/(γ − γ*) near a Riccati breakdown), with the Illinois modification (the
//!      value at an end kept twice in a row is halved), kept 0.4·tol·γ_hi from both ends,
//!      and only while the bracket at least halves every two steps (Dekker's safeguard);
//!    - else the geometric mean √(γ_lo γ_hi) (bisection; γ_hi/10 while γ_lo = 0, down to
//!      10⁻¹²·start, below which γ ≈ 0 is reported as is).
//!
//! The controller is built at γ_hi, the smallest feasible γ found.

use super::formulas::{feedthrough_bound, test_gamma, Feasible, Infeasible};
use super::normalise::Plant;
use super::GammaStep;
use super::super::LtiError;

pub(crate) struct Iteration {
    pub best: Feasible,
    /// Largest γ known infeasible (or the feedthrough bound).
    pub lower: f64,
    pub feedthrough_bound: f64,
    pub steps: Vec<GammaStep>,
}

/// Logs a tested γ, and keeps `y_first` (solve Y∞ before X∞ in the next test) equal to
/// whether the Riccati equation that failed last is the Y∞ one.
fn record(steps: &mut Vec<GammaStep>, y_first: &mut bool, gamma: f64, r: &Result<Feasible, Infeasible>) {
    match r {
        Err(Infeasible::Y(_) | Infeasible::YIndefinite(_)) => *y_first = true,
        Err(Infeasible::X(_) | Infeasible::XIndefinite(_)) => *y_first = false,
        _ => {}
    }
    steps.push(match r {
        Ok(f) => GammaStep { gamma, feasible: true, failed_condition: None, rho: Some(f.rho) },
        Err(e) => GammaStep {
            gamma,
            feasible: false,
            failed_condition: Some(e.condition()),
            rho: match e {
                Infeasible::Coupling { rho } => Some(*rho),
                _ => None,
            },
        },
    });
}

/// Tests one fixed γ (no iteration).
pub(crate) fn fixed(p: &Plant, gamma: f64) -> Result<Iteration, LtiError> {
    let bound = feedthrough_bound(p);
    let r = test_gamma(p, gamma, bound, false, true);
    let mut steps = Vec::new();
    record(&mut steps, &mut false, gamma, &r);
    match r {
        Ok(best) => Ok(Iteration { best, lower: bound, feedthrough_bound: bound, steps }),
        Err(e) => Err(LtiError::NoHinfController { gamma, reason: e.to_string() }),
    }
}

pub(crate) fn iterate(p: &Plant, tol: f64, max_iterations: usize) -> Result<Iteration, LtiError> {
    let bound = feedthrough_bound(p);
    let mut steps = Vec::new();
    let mut y_first = false;
    let start = if bound > 0.0 { 2.0 * bound } else { 1.0 };
    let test = |g: f64, steps: &mut Vec<GammaStep>, y_first: &mut bool| {
        let r = test_gamma(p, g, bound, *y_first, false);
        record(steps, y_first, g, &r);
        r
    };
    // upward to a feasible γ
    let mut gamma = start;
    let mut lo = Lower { gamma: bound, rho: None, untested_bound: bound > 0.0 };
    let mut hi = loop {
        match test(gamma, &mut steps, &mut y_first) {
            Ok(f) => break f,
            Err(e) => {
                lo = Lower { gamma, rho: coupling_rho(&e), untested_bound: false };
                let next = match coupling_rho(&e) {
                    Some(rho) if rho.sqrt() * (1.0 + 0.5 * tol) > gamma => rho.sqrt() * (1.0 + 0.5 * tol),
                    _ => gamma * 10.0,
                };
                if next > 1e16 * start || steps.len() >= max_iterations {
                    return Err(LtiError::NoHinfController {
                        gamma,
                        reason: format!("{e} (the largest γ tried; the search started at {start:.3e})"),
                    });
                }
                gamma = next;
            }
        }
    };
    // shrink
    let (mut s_lo, mut s_hi) = (1.0, 1.0);
    let mut last_moved_hi: Option<bool> = None;
    // bracket widths two and one steps ago: regula falsi only while it halves the bracket
    // at least every two steps (Dekker's safeguard), else bisection
    let mut widths = [f64::INFINITY; 2];
    loop {
        let rho_bound = hi.rho.max(0.0).sqrt();
        if rho_bound > lo.gamma {
            lo = Lower { gamma: rho_bound, rho: None, untested_bound: true };
        }
        if !(hi.gamma - lo.gamma > tol * hi.gamma) || steps.len() >= max_iterations {
            break;
        }
        let g = if lo.untested_bound && lo.gamma * (1.0 + 0.5 * tol) < hi.gamma {
            lo.untested_bound = false;
            lo.gamma * (1.0 + 0.5 * tol)
        } else if lo.gamma == 0.0 {
            if hi.gamma / 10.0 < 1e-12 * start {
                break;
            }
            hi.gamma / 10.0
        } else if let (Some(rho_lo), true) = (lo.rho, hi.rho > 0.0 && widths[0] * 0.5 >= hi.gamma - lo.gamma) {
            // regula falsi on φ(u) = 2u − ln ρ(e^u), u = ln γ
            let (u_lo, u_hi) = (lo.gamma.ln(), hi.gamma.ln());
            let f_lo = (2.0 * u_lo - rho_lo.ln()) * s_lo;
            let f_hi = (2.0 * u_hi - hi.rho.ln()) * s_hi;
            let delta = 0.4 * tol * hi.gamma;
            if f_lo < 0.0 && f_hi > 0.0 {
                let u = u_lo + (u_hi - u_lo) * (-f_lo) / (f_hi - f_lo);
                u.exp().clamp(lo.gamma + delta, hi.gamma - delta)
            } else {
                (lo.gamma * hi.gamma).sqrt()
            }
        } else {
            (lo.gamma * hi.gamma).sqrt()
        };
        widths = [widths[1], hi.gamma - lo.gamma];
        match test(g, &mut steps, &mut y_first) {
            Ok(f) => {
                hi = f;
                s_lo = if last_moved_hi == Some(true) { s_lo * 0.5 } else { 1.0 };
                s_hi = 1.0;
                last_moved_hi = Some(true);
            }
            Err(e) => {
                lo = Lower { gamma: g, rho: coupling_rho(&e), untested_bound: false };
                s_hi = if last_moved_hi == Some(false) { s_hi * 0.5 } else { 1.0 };
                s_lo = 1.0;
                last_moved_hi = Some(false);
            }
        }
    }
    // the controller's γ, verified (Newton-refined solutions, stability by eigenvalues); if
    // that fails, go up by tol steps (rounding at the feasibility boundary)
    let mut g = hi.gamma;
    for _ in 0..8 {
        match test_gamma(p, g, bound, y_first, true) {
            Ok(best) => return Ok(Iteration { best, lower: lo.gamma, feedthrough_bound: bound, steps }),
            Err(e) => {
                record(&mut steps, &mut y_first, g, &Err(e));
                lo = Lower { gamma: g, rho: None, untested_bound: false };
                g *= 1.0 + tol;
            }
        }
    }
    Err(LtiError::NoHinfController { gamma: g, reason: "the verified Riccati solutions fail just above the γ found by the iteration".into() })
}

/// The lower end of the bracket: a γ known infeasible (with ρ if only the coupling failed),
/// or a proven lower bound (`untested_bound`, not yet probed).
struct Lower {
    gamma: f64,
    rho: Option<f64>,
    untested_bound: bool,
}

fn coupling_rho(e: &Infeasible) -> Option<f64> {
    match e {
        Infeasible::Coupling { rho } => Some(*rho),
        _ => None,
    }
}
