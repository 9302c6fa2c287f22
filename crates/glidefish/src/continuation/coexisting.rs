//! Every steady spiral at one set of controls that the branches through it reveal
//! (issue 11, item 4).
//!
//! The spiral at the controls ([`spiral::solve`]) is continued in each control — the tail
//! angle, m0 and r_p1 — over the vehicle's actuator range (the tail angle and m0 on the side
//! of their sign: crossing zero turns a spiral into a glide or a neutral float). Wherever
//! one of these branches comes back to the requested controls, its crossing is polished by
//! Newton; the distinct roots are the coexisting spirals. A spiral on a closed branch
//! (isola) that none of the three branches meets is not found; the result lists the branches
//! it looked along and how each ended.

use super::{spiral_branch, BranchEnd, BranchRequest, ContinuationError, ContinuationOptions, Direction, Parameter};
use crate::dynamics::{Controls, Model};
use crate::equilibrium::spiral::{self, Spiral};
use crate::equilibrium::{EquilibriumError, NewtonOptions, Start};
use super::grid::GridOptions;
use crate::equilibrium::record::SpiralRecord;
use crate::sim::motion::{MotionClass, MotionError};
use crate::sim::Simulator;
use crate::stability::Stability;
use crate::vehicle::{Control, Vehicle};

/// A spiral with its stability.
#[derive(Debug, Clone, PartialEq)]
pub struct FoundSpiral {
    pub spiral: Spiral,
    pub stability: Stability,
}

/// The spirals found at one set of controls.
#[derive(Debug, Clone, PartialEq)]
pub struct Coexisting {
    pub controls: Controls,
    /// Distinct spirals; the multi-start solve's first, when it found one.
    pub spirals: Vec<FoundSpiral>,
    /// The branches traced (parameter and how it ended), or why one could not be traced.
    pub branches: Vec<(Control, Result<BranchEnd, ContinuationError>)>,
    /// The multi-start solve at the controls succeeded (its spiral is the first).
    pub solved: bool,
}

/// The range a branch in `control` is traced over from `value`.
fn range_of(vehicle: &Vehicle, control: Control, value: f64) -> (f64, f64) {
    let a = vehicle.actuators.of(control);
    match control {
        Control::RP1 => (a.min, a.max),
        _ if value >= 0.0 => (a.min.max(0.0), a.max),
        _ => (a.min, a.max.min(0.0)),
    }
}

/// Same spiral: states within 1e-7 (rad, m/s, rad/s).
pub(crate) fn same(a: &Spiral, b: &Spiral) -> bool {
    a.state().iter().zip(b.state()).all(|(x, y)| (x - y).abs() < 1e-7)
}

/// Every crossing of `branch` with the parameter value of `controls` (`value`), polished by
/// Newton at `controls` (start: arclength continuation from `from`), added to `found` unless
/// it is already there.
pub(crate) fn add_crossings(model: &Model, branch: &super::Branch, value: f64, controls: Controls, newton: &NewtonOptions, from: &str, found: &mut Vec<Spiral>) {
    for (_, x) in branch.crossings(value) {
        let Ok(g) = <[f64; 6]>::try_from(x) else { continue };
        if let Ok(s) = spiral::solve_from(model, controls, g, newton, Start::Arclength { from: from.to_string() }) {
            if !found.iter().any(|o| same(o, &s)) {
                found.push(s);
            }
        }
    }
}

/// Every spiral at `controls` the branches in the three controls find (module text). When
/// the multi-start solve fails at the controls (between two folds it can), the branch in
/// the tail angle is traced from the spiral at a tail angle of 1° (of the same sign) instead.
/// An error only when no spiral is found at all.
pub fn spirals_at(vehicle: &Vehicle, controls: Controls, newton: &NewtonOptions, cont: &ContinuationOptions) -> Result<Coexisting, EquilibriumError> {
    let model = Model::new(vehicle);
    let solved = spiral::solve(&model, controls, None, newton);
    let mut found: Vec<Spiral> = solved.iter().cloned().collect();
    let mut branches = Vec::new();
    for control in [Control::Tail, Control::M0, Control::RP1] {
        let value = match control {
            Control::M0 => controls.m0,
            Control::RP1 => controls.r_p1,
            Control::Tail => controls.tail,
        };
        // the start: a spiral found so far, or (for the tail branch) the one at 1°
        let start = match found.first() {
            Some(s) => Some((controls, s.state(), "the spiral solved at these controls".to_string())),
            None if control == Control::Tail => {
                let u = Controls { tail: 1f64.to_radians().copysign(controls.tail), ..controls };
                spiral::solve(&model, u, None, newton).ok().map(|s| (u, s.state(), "the spiral at tail 1°".to_string()))
            }
            None => None,
        };
        let Some((u, x0, what)) = start else { continue };
        let request = BranchRequest { controls: u, parameter: Parameter::Control(control), range: range_of(vehicle, control, value), direction: Direction::Both };
        let branch = match spiral_branch(&model, &request, Some(x0), cont, newton) {
            Ok(b) => b,
            Err(e) => {
                branches.push((control, Err(e)));
                continue;
            }
        };
        add_crossings(&model, &branch, value, controls, newton, &format!("the branch in {} through {what}", control.name()), &mut found);
        branches.push((control, Ok(branch.end.clone())));
    }
    if found.is_empty() {
        return Err(solved.err().unwrap_or_else(|| EquilibriumError::InvalidRequest("no spiral found".into())));
    }
    let spirals = found
        .into_iter()
        .map(|s| s.stability(&model).map(|stability| FoundSpiral { spiral: s, stability }))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Coexisting { controls, spirals, branches, solved: solved.is_ok() })
}

/// The spiral of `found` closest to `state` (θ, φ, ω3, V, α, β), and the largest state
/// difference (rad, m/s, rad/s): which coexisting spiral a settled simulation reached.
pub fn nearest<'a>(found: &'a [FoundSpiral], state: &[f64; 6]) -> Option<(usize, &'a FoundSpiral, f64)> {
    found
        .iter()
        .enumerate()
        .map(|(i, f)| (i, f, f.spiral.state().iter().zip(state).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)))
        .min_by(|a, b| a.2.partial_cmp(&b.2).unwrap_or(std::cmp::Ordering::Equal))
}

/// Which of the coexisting spirals a simulation from the dissertation's initial state
/// reaches.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationCheck {
    /// Simulated time (s).
    pub duration: f64,
    /// The long-time motion of the run, or why the run failed.
    pub motion: Result<MotionClass, MotionError>,
    /// Index into [`Coexisting::spirals`] of the spiral it settled on (or is approaching);
    /// a spiral the branches had not found is appended first.
    pub reached: Option<usize>,
}

/// Simulate the full model at `found.controls` from the dissertation's initial state for
/// `opts.duration` and say which spiral it reaches (see [`super::grid`]: a settled run is
/// polished by Newton; a run still approaching a stable spiral counts).
pub fn check_by_simulation(vehicle: &Vehicle, found: &mut Coexisting, opts: &GridOptions) -> Result<SimulationCheck, EquilibriumError> {
    let model = Model::new(vehicle);
    let sim = Simulator::new(vehicle);
    let (motion, polished) = super::grid::settled(&sim, &model, found.controls, opts);
    let reached = match polished {
        Some(s) => Some(match found.spirals.iter().position(|f| same(&f.spiral, &s)) {
            Some(i) => i,
            None => {
                let stability = s.stability(&model)?;
                found.spirals.push(FoundSpiral { spiral: s, stability });
                found.spirals.len() - 1
            }
        }),
        None => None,
    };
    Ok(SimulationCheck { duration: opts.duration, motion, reached })
}

/// What `glidefish spiral` reports at one set of controls: the spiral (the multi-start
/// solve's, else the one a simulation reaches, else a stable one), every spiral found, and
/// the simulation check.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SpiralsReport {
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub spiral: SpiralRecord,
    /// Every spiral found at these controls (the first is `spiral`).
    pub spirals: Vec<SpiralRecord>,
    pub stable_spirals: usize,
    /// The branches looked along, and how each ended.
    pub branches: Vec<BranchLook>,
    pub simulation: Option<SimulationRecord>,
}

/// One branch looked along.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BranchLook {
    pub parameter: &'static str,
    /// How it ended, or why it could not be traced.
    pub end: String,
}

/// The simulation check as a record.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SimulationRecord {
    pub duration_s: f64,
    /// The long-time motion; none when the simulation failed (`error` says why).
    pub motion: Option<MotionClass>,
    pub error: Option<String>,
    /// Index into `spirals` of the spiral it reached, if any.
    pub reached_spiral: Option<usize>,
}

impl SpiralsReport {
    /// The report of `found` (and its simulation check) for `vehicle`, with the multi-start
    /// solve's spiral first when it found one (`solved_first`).
    pub fn new(vehicle: &str, found: &Coexisting, check: Option<&SimulationCheck>, solved_first: bool) -> Self {
        let mut order: Vec<usize> = (0..found.spirals.len()).collect();
        let lead = if solved_first {
            0
        } else {
            check.and_then(|c| c.reached).or_else(|| found.spirals.iter().position(|f| f.stability.stable)).unwrap_or(0)
        };
        order.retain(|&i| i != lead);
        order.insert(0, lead);
        let spirals: Vec<SpiralRecord> = order.iter().map(|&i| SpiralRecord::new(vehicle, &found.spirals[i].spiral, &found.spirals[i].stability, None)).collect();
        let simulation = check.map(|c| SimulationRecord {
            duration_s: c.duration,
            motion: c.motion.as_ref().ok().cloned(),
            error: c.motion.as_ref().err().map(|e| e.to_string()),
            reached_spiral: c.reached.and_then(|r| order.iter().position(|&i| i == r)),
        });
        SpiralsReport {
            spiral: spirals[0].clone(),
            stable_spirals: found.spirals.iter().filter(|f| f.stability.stable).count(),
            branches: found
                .branches
                .iter()
                .map(|(c, e)| BranchLook { parameter: c.name(), end: match e { Ok(end) => end.to_string(), Err(e) => format!("not traced: {e}") } })
                .collect(),
            spirals,
            simulation,
        }
    }
}
