//! Steady motions: glides in the sagittal plane (Chapter 4), spirals (Chapter 5), their
//! inverse problems (§4.2, §8.3.1), and the Newton solver they share.

pub mod glide;
// what the inverse spiral reaches at a speed (issue 15)
pub mod reach;
pub mod record;
pub mod spiral;
pub mod sweep;

pub use crate::numerics::newton;
pub use newton::{Damping, NewtonError, NewtonOptions, NewtonReport};

/// Wrap an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::PI;
    let mut x = a % (2.0 * PI);
    if x > PI {
        x -= 2.0 * PI;
    } else if x <= -PI {
        x += 2.0 * PI;
    }
    x
}

/// Which start led to a solution.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    /// The dissertation's (or the module's documented) default guess.
    DefaultGuess,
    /// A guess the caller gave.
    UserGuess,
    /// Continuation from another equilibrium along a path in the controls.
    Continuation { from: String, steps: usize },
    /// Pseudo-arclength continuation along a branch (through folds), from the point named.
    Arclength { from: String },
    /// A simulation of the full model that settled, polished by Newton.
    SettledSimulation { duration: f64 },
}

impl std::fmt::Display for Start {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Start::DefaultGuess => f.write_str("default guess"),
            Start::UserGuess => f.write_str("user guess"),
            Start::Continuation { from, steps } => write!(f, "continuation from {from} in {steps} steps"),
            Start::Arclength { from } => write!(f, "arclength continuation from {from}"),
            Start::SettledSimulation { duration } => write!(f, "simulation from the dissertation's initial state settled within {duration} s, polished by Newton"),
        }
    }
}

/// Which steady motion a solve was after.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(rename_all = "snake_case"))]
pub enum Motion {
    SteadyGlide,
    InverseGlide,
    SteadySpiral,
    InverseSpiral,
}

impl std::fmt::Display for Motion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Motion::SteadyGlide => "steady glide",
            Motion::InverseGlide => "inverse glide",
            Motion::SteadySpiral => "steady spiral",
            Motion::InverseSpiral => "inverse spiral",
        })
    }
}

/// Where one attempt of a multi-start solve began.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AttemptStart {
    /// The caller's guess.
    UserGuess,
    /// The documented default guess.
    DefaultGuess,
    /// The n-th of a fixed list of guesses (1-based), the first being the default.
    Guess(usize),
    /// Continuation in the tail angle from the straight glide.
    ContinuationFromGlide,
}

impl std::fmt::Display for AttemptStart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AttemptStart::UserGuess => f.write_str("user guess"),
            AttemptStart::DefaultGuess => f.write_str("default guess"),
            AttemptStart::Guess(i) => write!(f, "guess {i}"),
            AttemptStart::ContinuationFromGlide => f.write_str("continuation from the straight glide"),
        }
    }
}

/// One failed attempt of a multi-start solve: where it began and why it failed.
#[derive(Debug, Clone, PartialEq)]
pub struct Attempt {
    pub start: AttemptStart,
    pub error: EquilibriumError,
}

impl std::fmt::Display for Attempt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.start, self.error)
    }
}

/// The unknowns of each solve with their display unit: (name, unit, factor from SI).
fn unknowns(what: Motion) -> &'static [(&'static str, &'static str, f64)] {
    const DEG: f64 = 180.0 / std::f64::consts::PI;
    match what {
        // (5.7)–(5.8) in (θ, φ, ω3, V, α, β)
        Motion::SteadySpiral => &[("θ", "°", DEG), ("φ", "°", DEG), ("ω3", " rad/s", 1.0), ("V", " m/s", 1.0), ("α", "°", DEG), ("β", "°", DEG)],
        // (4.7)–(4.9) in (θ, V, α)
        Motion::SteadyGlide => &[("θ", "°", DEG), ("V", " m/s", 1.0), ("α", "°", DEG)],
        Motion::InverseGlide => &[("α", "°", DEG), ("m0", " g", 1e3), ("r_p1", " cm", 1e2)],
        // (8.37) in (θ, φ, α, β, m0, r_p1, δ)
        Motion::InverseSpiral => &[("θ", "°", DEG), ("φ", "°", DEG), ("α", "°", DEG), ("β", "°", DEG), ("m0", " g", 1e3), ("r_p1", " cm", 1e2), ("δ", "°", DEG)],
    }
}

/// An iterate of `what`'s unknowns with names and units: "θ = −41.2°, φ = …".
pub fn labelled(what: Motion, x: &[f64]) -> String {
    let names = unknowns(what);
    if names.len() != x.len() {
        // not this solve's unknowns: numbered, never bare
        return x.iter().enumerate().map(|(i, v)| format!("x{i} = {v:.6}")).collect::<Vec<_>>().join(", ");
    }
    names.iter().zip(x).map(|(&(n, u, f), v)| format!("{n} = {:.4}{u}", v * f)).collect::<Vec<_>>().join(", ")
}

/// "; last iterate θ = …" (nothing when no iteration ran).
fn last_iterate(what: Motion, x: &[f64]) -> String {
    if x.is_empty() {
        String::new()
    } else {
        format!("; last iterate {}", labelled(what, x))
    }
}

/// Why a steady motion could not be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EquilibriumError {
    #[error("invalid request: {0}")]
    InvalidRequest(String),
    #[error("{what}: {source}{}", last_iterate(*what, source.last_iterate()))]
    Newton { what: Motion, source: NewtonError },
    #[error("{what}: Newton converged to a non-physical root ({why}) at {}", labelled(*what, x))]
    NonPhysical { what: Motion, why: String, x: Vec<f64> },
    /// Every start of a multi-start solve failed; the attempts in the order they were tried.
    #[error("{what}: every start failed: {}", attempts.iter().map(Attempt::to_string).collect::<Vec<_>>().join("; "))]
    AllStartsFailed { what: Motion, attempts: Vec<Attempt> },
    #[error("requested glide angle {requested_deg:.3}° is outside the admissible range: |glide angle| must lie in [{min_deg:.3}°, 90°) for this vehicle (best lift-to-drag ratio {best_lift_to_drag:.3} at α = {alpha_best_deg:.3}°)")]
    GlideAngleUnreachable { requested_deg: f64, min_deg: f64, best_lift_to_drag: f64, alpha_best_deg: f64 },
    /// The steady motion was found, but its linearisation's eigenvalues could not be
    /// computed (a non-finite Jacobian, or an eigenvalue iteration that hit its cap).
    #[error("{what} stability: {source}")]
    Stability { what: Motion, source: crate::stability::StabilityError },
}
