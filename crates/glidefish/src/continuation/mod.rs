//! Branches of steady motions and their bifurcations (issue 11; beyond the dissertation,
//! which maps basins of attraction but not branches of equilibria).
//!
//! Pseudo-arclength continuation ([`arclength`]) follows the steady spirals (5.7)–(5.8) or
//! glides (4.7)–(4.9) in one parameter — a control (δ, m0, r_p1) or a vehicle coefficient —
//! through folds, marks the stability of every point from the 8-state linearisation of the
//! full dynamics ([`crate::stability`]), and locates folds, Hopf points, branch points and
//! real eigenvalue crossings on the way ([`special`]).
//!
//! ```text
//! Model + fixed controls ──family::{SpiralFamily, GlideFamily}──▶ F(x, p)
//!        ──arclength::trace──▶ Branch { points (stability), special points, end, stats }
//! ```

pub mod arclength;
pub mod branch;
pub mod coexisting;
pub mod family;
pub mod grid;
pub mod record;
pub mod special;
pub mod two_parameter;

pub use branch::{Branch, BranchEnd, BranchPoint, BranchStats, Segment, SpecialCheck, SpecialKind, SpecialPoint};
pub use family::{Family, GlideFamily, Parameter, SpiralFamily};
pub use record::{BranchMotion, BranchRecord, BranchRow, SpecialRow};

use crate::dynamics::{Controls, Model};
use crate::equilibrium::{glide, spiral, EquilibriumError, NewtonOptions};
use crate::stability::StabilityError;
use crate::vehicle::Control;

/// Settings of a continuation. Steps and tolerances of the arclength are in the scaled
/// variables: the unknowns in SI (rad, m/s, rad/s) and the parameter divided by
/// `parameter_scale` (default: the width of the requested interval).
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuationOptions {
    /// First step length.
    pub initial_step: f64,
    /// Smallest step before the branch ends with [`BranchEnd::StepTooSmall`].
    pub min_step: f64,
    /// Largest step.
    pub max_step: f64,
    /// Most branch points.
    pub max_points: usize,
    /// Corrector convergence: ‖F‖∞ (m/s², rad/s²) …
    pub tolerance: f64,
    /// … and the last Newton step's largest component (scaled).
    pub step_tolerance: f64,
    pub max_corrector_iterations: usize,
    /// Largest angle between consecutive tangents (rad); a sharper turn halves the step.
    pub max_turn: f64,
    /// Special points are located to this arclength (scaled; the parameter is then known to
    /// `locate_tolerance × parameter_scale` or better).
    pub locate_tolerance: f64,
    pub max_locate_iterations: usize,
    /// Parameter scale (SI); `None`: the width of the interval.
    pub parameter_scale: Option<f64>,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            initial_step: 0.005,
            min_step: 1e-8,
            max_step: 0.05,
            max_points: 20_000,
            tolerance: 1e-10,
            step_tolerance: 1e-9,
            max_corrector_iterations: 8,
            max_turn: 15f64.to_radians(),
            locate_tolerance: 1e-11,
            max_locate_iterations: 80,
            parameter_scale: None,
        }
    }
}

/// The most points one branch may have.
pub const MAX_POINTS: usize = 1_000_000;

impl ContinuationOptions {
    /// Every field in its allowed range (a message naming the field, its value and the range).
    pub fn validate(&self) -> Result<(), ContinuationError> {
        let check = |field: &'static str, v: f64, lo: f64, hi: f64, allowed: &'static str| {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(ContinuationError::InvalidOptions { field, value: v, allowed })
            }
        };
        check("initial_step", self.initial_step, 1e-12, 1.0, "1e-12 to 1")?;
        check("min_step", self.min_step, 1e-14, self.initial_step, "1e-14 to the initial step")?;
        check("max_step", self.max_step, self.initial_step, 1.0, "the initial step to 1")?;
        check("max_points", self.max_points as f64, 2.0, MAX_POINTS as f64, "2 to 1,000,000")?;
        check("tolerance", self.tolerance, 1e-15, 1e-3, "1e-15 to 1e-3")?;
        check("step_tolerance", self.step_tolerance, 1e-15, 1e-3, "1e-15 to 1e-3")?;
        check("max_corrector_iterations", self.max_corrector_iterations as f64, 1.0, 100.0, "1 to 100")?;
        check("max_turn", self.max_turn, 1e-3, std::f64::consts::FRAC_PI_2, "1e-3 to π/2 rad")?;
        check("locate_tolerance", self.locate_tolerance, 1e-15, 1e-3, "1e-15 to 1e-3")?;
        check("max_locate_iterations", self.max_locate_iterations as f64, 1.0, 1000.0, "1 to 1000")?;
        if let Some(s) = self.parameter_scale {
            check("parameter_scale", s, 1e-300, 1e300, "a positive finite number")?;
        }
        Ok(())
    }
}

/// Why a branch could not be traced at all (an early end with points is a [`BranchEnd`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ContinuationError {
    #[error("invalid continuation request: {0}")]
    InvalidRequest(String),
    #[error("invalid continuation option {field} = {value}: allowed {allowed}")]
    InvalidOptions { field: &'static str, value: f64, allowed: &'static str },
    /// No steady motion at the start to continue from.
    #[error("no steady motion to start the branch from: {0}")]
    StartSolve(#[source] EquilibriumError),
    #[error("the branch's start at parameter {parameter} could not be polished: {why}")]
    Start { parameter: f64, why: String },
    #[error("the eigenvalues at parameter {parameter} could not be computed: {source}")]
    Stability { parameter: f64, source: StabilityError },
    #[error("a special point after parameter {parameter} could not be located: {why}")]
    Locate { parameter: f64, why: String },
    /// The simulation meant to give a start did not settle on (or approach) a stable spiral.
    #[error("the simulation from the dissertation's initial state gives no start: {why}")]
    NoSettledStart { why: String },
}

impl ContinuationError {
    /// Bad input (exit 2 at a front end) rather than a numerical failure.
    pub fn is_input_error(&self) -> bool {
        matches!(self, ContinuationError::InvalidRequest(_) | ContinuationError::InvalidOptions { .. })
    }
}

/// Which way a branch is traced from its start.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Increasing parameter first.
    Increasing,
    Decreasing,
    /// Both ways, joined into one branch through the start.
    Both,
}

/// Trace `family` through `start` in `direction` (see [`arclength::trace`]); `Both` joins
/// the decreasing half (reversed, negative arclength) and the increasing half.
pub fn trace<const N: usize, F: Family<N>>(
    family: &F,
    parameter: Parameter,
    start: ([f64; N], f64),
    range: (f64, f64),
    direction: Direction,
    opts: &ContinuationOptions,
) -> Result<Branch, ContinuationError> {
    match direction {
        Direction::Increasing => arclength::trace(family, parameter, start, range, 1.0, opts),
        Direction::Decreasing => arclength::trace(family, parameter, start, range, -1.0, opts),
        Direction::Both => {
            let back = arclength::trace(family, parameter.clone(), start, range, -1.0, opts)?;
            let fwd = arclength::trace(family, parameter, start, range, 1.0, opts)?;
            Ok(join(back, fwd))
        }
    }
}

fn join(back: Branch, fwd: Branch) -> Branch {
    let n1 = back.points.len();
    let mut points: Vec<BranchPoint> = back.points.into_iter().skip(1).rev().map(|mut p| {
        p.arclength = -p.arclength;
        p.tangent_parameter = -p.tangent_parameter;
        p
    }).collect();
    let mut special: Vec<SpecialPoint> = back.special.into_iter().rev().map(|mut q| {
        q.after = n1 - 2 - q.after;
        q.arclength = -q.arclength;
        q
    }).collect();
    let offset = points.len();
    points.extend(fwd.points);
    special.extend(fwd.special.into_iter().map(|mut q| {
        q.after += offset;
        q
    }));
    let stats = BranchStats {
        accepted_steps: back.stats.accepted_steps + fwd.stats.accepted_steps,
        rejected_steps: back.stats.rejected_steps + fwd.stats.rejected_steps,
        corrector_iterations: back.stats.corrector_iterations + fwd.stats.corrector_iterations,
        eigen_evaluations: back.stats.eigen_evaluations + fwd.stats.eigen_evaluations,
    };
    Branch { parameter: fwd.parameter, parameter_scale: fwd.parameter_scale, points, special, end: fwd.end, start_end: Some(back.end), stats }
}

/// What branch to trace: through the steady motion at `controls`, varying `parameter` over
/// `range` (SI), in `direction`. The parameter's value at `controls` (or in the model, for a
/// vehicle coefficient) is the start and must lie in `range`.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchRequest {
    pub controls: Controls,
    pub parameter: Parameter,
    pub range: (f64, f64),
    pub direction: Direction,
}

/// The branch of steady spirals of `request`. The start is the spiral at the controls
/// ([`spiral::solve`]), or a Newton polish of `guess` (θ, φ, ω3, V, α, β) when given, e.g.
/// a settled simulation's state.
pub fn spiral_branch(model: &Model, request: &BranchRequest, guess: Option<[f64; 6]>, opts: &ContinuationOptions, newton: &NewtonOptions) -> Result<Branch, ContinuationError> {
    let BranchRequest { controls, parameter, range, direction } = request.clone();
    if controls.tail == 0.0 && parameter != Parameter::Control(Control::Tail) {
        return Err(ContinuationError::InvalidRequest("tail angle 0: the steady motions are straight glides; continue glides instead".into()));
    }
    let p0 = parameter.value(model, &controls);
    let x0 = match guess {
        Some(x) => x,
        None => spiral::solve(model, controls, None, newton).map_err(ContinuationError::StartSolve)?.state(),
    };
    let family = SpiralFamily { model: model.clone(), controls, parameter: parameter.clone() };
    trace(&family, parameter, (x0, p0), range, direction, opts)
}

/// The branch of steady glides of `request` (the tail angle is 0; the parameter is m0, r_p1
/// or a vehicle coefficient).
pub fn glide_branch(model: &Model, request: &BranchRequest, opts: &ContinuationOptions, newton: &NewtonOptions) -> Result<Branch, ContinuationError> {
    let BranchRequest { controls, parameter, range, direction } = request.clone();
    if parameter == Parameter::Control(Control::Tail) {
        return Err(ContinuationError::InvalidRequest("a steady glide has no tail angle (δ = 0); continue spirals in the tail angle instead".into()));
    }
    let controls = Controls { tail: 0.0, ..controls };
    let p0 = parameter.value(model, &controls);
    let g = glide::solve(model, controls, None, newton).map_err(ContinuationError::StartSolve)?;
    let family = GlideFamily { model: model.clone(), controls, parameter: parameter.clone() };
    trace(&family, parameter, ([g.theta, g.speed, g.alpha], p0), range, direction, opts)
}

/// A start for a spiral branch from a simulation of `sim` at `controls` from the dissertation's
/// initial state (`opts.duration`, classified by [`crate::sim::motion::classify`]) that settles
/// on a spiral, or ends within [`grid::APPROACH`] of a stable one: the spiral's unknowns
/// (θ, φ, ω3, V, α, β), polished by Newton. For a start where the multi-start solve fails.
pub fn settled_start(sim: &crate::sim::Simulator, controls: Controls, opts: &grid::GridOptions) -> Result<[f64; 6], ContinuationError> {
    let (motion, polished) = grid::settled(sim, &sim.model, controls, opts);
    match (polished, motion) {
        (Some(s), _) => Ok(s.state()),
        (None, Ok(m)) => Err(ContinuationError::NoSettledStart { why: format!("after {} s it is {}", opts.duration, m.name()) }),
        (None, Err(e)) => Err(ContinuationError::NoSettledStart { why: e.to_string() }),
    }
}
