//! Spiral grids that do not fail where a spiral exists, and that count the spirals that
//! coexist at each point (issue 11, item 5).
//!
//! Natural-parameter continuation ([`crate::equilibrium::sweep`]) cannot follow a branch
//! that turns: between a fold and the next it loses the spiral or jumps to another branch.
//! Here every line of the grid in the tail angle (fixed m0, r_p1) is traced once more as a
//! whole branch by pseudo-arclength continuation ([`super::spiral_branch`]) from a solved
//! point of the line, over the tail actuator range on the side of the line's angles. At
//! each grid angle, every crossing of the branch is polished by Newton: those are the
//! spirals that coexist there. A point where natural continuation failed takes a spiral
//! from the branch (its `start` says so: "arclength continuation from …").
//!
//! Then the full model is simulated from the dissertation's initial state
//! (600 s by default, classified by [`crate::sim::motion::classify`]) wherever the branches leave a doubt:
//! no spiral found, several spirals, no stable one, or a spiral far (more than
//! [`GridOptions::jump`] in θ or φ) from a grid neighbour's. A simulation that settles on a
//! spiral, or ends close to a stable one it is still approaching ([`APPROACH`]), is polished
//! by Newton and that spiral is reported (a new one if the branches had not found it: a
//! branch beyond the actuator range, or an isola); one that does not settle
//! gives the row its motion class (periodic, tumbling, not settled). Doubtful neighbours of
//! a point whose spiral changed are simulated in turn, until nothing changes.

use rayon::prelude::*;

use super::coexisting::{add_crossings, same};
use super::{spiral_branch, BranchRequest, ContinuationOptions, Direction, Parameter};
use crate::sim::motion::{classify, ClassifyOptions, MotionClass, MotionError};
use crate::sim::{ControlSchedule, InitialState, SimConfig, Simulator};
use crate::dynamics::{Controls, Model};
use crate::equilibrium::record::SpiralRecord;
use crate::equilibrium::spiral::{self, Spiral};
use crate::equilibrium::sweep::{self, check_grid, snake_order, Counter, NoProgress, Stage, SweepError, SweepProgress};
use crate::equilibrium::{EquilibriumError, NewtonOptions, Start};
use crate::vehicle::{Control, Vehicle};

/// One point of a spiral grid.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPoint {
    pub controls: Controls,
    /// The spiral reported (natural continuation's when it succeeded; else one from the
    /// branch, a stable one first), or why none was found.
    pub outcome: Result<SpiralRecord, EquilibriumError>,
    /// Distinct steady spirals found at these controls.
    pub spirals: usize,
    /// How many of them are stable.
    pub stable_spirals: usize,
    /// The long-time motion of the simulation from the dissertation's initial state, when
    /// the point was simulated (module text); `Err` if the simulation itself failed.
    pub motion: Option<Result<MotionClass, MotionError>>,
    /// The reported spiral is the one that simulation settled on.
    pub reached_by_simulation: bool,
}

/// Settings of [`spiral_grid`].
#[derive(Debug, Clone, PartialEq)]
pub struct GridOptions {
    pub newton: NewtonOptions,
    pub continuation: ContinuationOptions,
    /// Simulated time of the settling runs (s).
    pub duration: f64,
    pub classify: ClassifyOptions,
    /// A spiral farther than this from a grid neighbour's in θ or φ (rad) is checked by
    /// simulation.
    pub jump: f64,
    /// Which points are simulated.
    pub simulate: Simulate,
}

/// The longest settling simulation (s).
pub const MAX_DURATION: f64 = 1e6;

/// Which points of a grid are checked by simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Simulate {
    /// None: the branches only (no motion classes, no spirals beyond the traced branches).
    Never,
    /// The doubtful points and their neighbours (module text).
    Doubtful,
    /// Every point.
    All,
}

impl Default for GridOptions {
    fn default() -> Self {
        GridOptions { newton: NewtonOptions::default(), continuation: ContinuationOptions::default(), duration: 600.0, classify: ClassifyOptions::default(), jump: 10f64.to_radians(), simulate: Simulate::Doubtful }
    }
}

/// The most rounds of neighbour checks (each round simulates the doubtful neighbours of the
/// points whose spiral changed in the previous one).
const MAX_ROUNDS: usize = 20;


/// The spirals at each tail angle of one line of the grid, from the branch through its
/// first solved point (or through the spiral at 1° when none was solved).
fn line_spirals(model: &Model, vehicle: &Vehicle, m0: f64, r_p1: f64, tails: &[f64], natural: &[Option<&Spiral>], newton: &NewtonOptions, cont: &ContinuationOptions) -> Vec<Vec<Spiral>> {
    let act = &vehicle.actuators.tail;
    let lo = if tails.iter().all(|t| *t >= 0.0) { act.min.max(0.0) } else { act.min };
    let hi = if tails.iter().all(|t| *t <= 0.0) { act.max.min(0.0) } else { act.max };
    let start: Option<(f64, [f64; 6])> = natural.iter().zip(tails).find_map(|(s, t)| s.map(|s| (*t, s.state()))).or_else(|| {
        let t = 1f64.to_radians().copysign(tails[0]).clamp(lo, hi);
        spiral::solve(model, Controls::new(m0, r_p1, t), None, newton).ok().map(|s| (t, s.state()))
    });
    let mut out = vec![Vec::new(); tails.len()];
    let Some((t0, x0)) = start else { return out };
    let request = BranchRequest { controls: Controls::new(m0, r_p1, t0), parameter: Parameter::Control(Control::Tail), range: (lo, hi), direction: Direction::Both };
    let Ok(branch) = spiral_branch(model, &request, Some(x0), cont, newton) else { return out };
    let from = format!("the spiral at tail {:.4}° along the tail angle", t0.to_degrees());
    // a tail angle of 0 is a straight glide, not a spiral: that point keeps its error
    for (k, &t) in tails.iter().enumerate().filter(|(_, t)| **t != 0.0) {
        add_crossings(model, &branch, t, Controls::new(m0, r_p1, t), newton, &from, &mut out[k]);
    }
    out
}

/// Steady spirals over `m0 × r_p1 × tail` (SI), returned in Cartesian order (m0 outermost,
/// tail innermost; solved in snake order): natural
/// continuation on all cores ([`sweep::spirals_parallel`]), completed line by line in the
/// tail angle by arclength continuation and checked by simulation where in doubt (module
/// text). Every value must lie in the vehicle's actuator range.
pub fn spiral_grid(vehicle: &Vehicle, m0: &[f64], r_p1: &[f64], tail: &[f64], opts: &GridOptions) -> Result<Vec<GridPoint>, SweepError> {
    spiral_grid_with(vehicle, m0, r_p1, tail, opts, &NoProgress)
}

/// [`spiral_grid`], reporting each stage as its items finish: the points of natural
/// continuation, the tail-angle lines, and each round of settling simulations.
pub fn spiral_grid_with(vehicle: &Vehicle, m0: &[f64], r_p1: &[f64], tail: &[f64], opts: &GridOptions, progress: &dyn SweepProgress) -> Result<Vec<GridPoint>, SweepError> {
    check_grid(vehicle, &[(Control::M0, m0), (Control::RP1, r_p1), (Control::Tail, tail)])?;
    opts.continuation.validate().map_err(|e| SweepError::Options(e.to_string()))?;
    opts.classify.validate().map_err(|e| SweepError::Options(e.to_string()))?;
    if !(opts.duration > 0.0 && opts.duration <= MAX_DURATION) {
        return Err(SweepError::Options(format!("settling simulation time {} s: allowed 0 < duration ≤ 10⁶ s", opts.duration)));
    }
    if !(opts.jump > 0.0 && opts.jump.is_finite()) {
        return Err(SweepError::Options(format!("jump {} rad: must be positive and finite", opts.jump)));
    }
    let newton = &opts.newton;
    let model = Model::new(vehicle);
    let (nm, nr, nt) = (m0.len(), r_p1.len(), tail.len());
    let order = snake_order(&[nm, nr, nt]);
    let points: Vec<Controls> = order.iter().map(|i| Controls::new(m0[i[0]], r_p1[i[1]], tail[i[2]])).collect();
    let natural = sweep::spirals_parallel_with(&model, &points, newton, progress);
    // position in the list of each (m0, r_p1, tail) index
    let flat = |a: usize, b: usize, c: usize| (a * nr + b) * nt + c;
    let mut at = vec![0usize; points.len()];
    for (k, i) in order.iter().enumerate() {
        at[flat(i[0], i[1], i[2])] = k;
    }
    let lines: Vec<(usize, usize)> = (0..nm).flat_map(|a| (0..nr).map(move |b| (a, b))).collect();
    let count = Counter::start(progress, Stage::Branches, lines.len());
    let found: Vec<Vec<Vec<Spiral>>> = lines
        .par_iter()
        .map(|&(a, b)| {
            let nat: Vec<Option<&Spiral>> = (0..nt).map(|c| natural[at[flat(a, b, c)]].as_ref().ok()).collect();
            let line = line_spirals(&model, vehicle, m0[a], r_p1[b], tail, &nat, newton, &opts.continuation);
            count.tick();
            line
        })
        .collect();
    let mut per_point: Vec<Vec<Spiral>> = vec![Vec::new(); points.len()];
    for (l, &(a, b)) in lines.iter().enumerate() {
        for (c, spirals) in found[l].iter().enumerate() {
            per_point[at[flat(a, b, c)]] = spirals.clone();
        }
    }
    // every distinct spiral of each point with its stability; the first is natural continuation's
    let mut cands: Vec<Vec<Candidate>> = points
        .par_iter()
        .zip(natural.par_iter())
        .zip(per_point.into_par_iter())
        .map(|((_, nat), branch)| {
            let mut all: Vec<Spiral> = nat.as_ref().ok().cloned().into_iter().collect();
            for s in branch {
                if !all.iter().any(|o| same(o, &s)) {
                    all.push(s);
                }
            }
            all.into_iter().map(|s| Candidate::new(&model, s)).collect()
        })
        .collect();
    let mut chosen: Vec<Option<usize>> = cands.iter().zip(&natural).map(|(c, nat)| initial_choice(c, nat.is_ok())).collect();
    let mut motion: Vec<Option<Result<MotionClass, MotionError>>> = vec![None; points.len()];
    let mut reached = vec![false; points.len()];
    let sim = Simulator::new(vehicle);
    let neighbours = |k: usize| -> Vec<usize> {
        let i = &order[k];
        let mut out = Vec::new();
        for (axis, n) in [(0usize, nm), (1, nr), (2, nt)] {
            for d in [-1i64, 1] {
                let j = i[axis] as i64 + d;
                if j >= 0 && (j as usize) < n {
                    let mut q = [i[0], i[1], i[2]];
                    q[axis] = j as usize;
                    out.push(at[flat(q[0], q[1], q[2])]);
                }
            }
        }
        out
    };
    let far = |a: Option<&Spiral>, b: Option<&Spiral>| match (a, b) {
        (Some(a), Some(b)) => (a.theta - b.theta).abs() > opts.jump || (a.phi - b.phi).abs() > opts.jump,
        _ => false,
    };
    // round 0: the doubtful points and every point far from a neighbour
    let doubtful = |c: &[Candidate]| c.len() != 1 || !c.iter().any(|x| x.stable);
    let mut todo: Vec<usize> = (0..points.len())
        .filter(|&k| points[k].tail != 0.0)
        .filter(|&k| opts.simulate == Simulate::All || (opts.simulate == Simulate::Doubtful && (doubtful(&cands[k]) || neighbours(k).into_iter().any(|j| far(pick(&cands, &chosen, k), pick(&cands, &chosen, j))))))
        .collect();
    for round in 0..MAX_ROUNDS {
        todo.retain(|&k| motion[k].is_none() && points[k].tail != 0.0);
        todo.sort_unstable();
        todo.dedup();
        if todo.is_empty() {
            break;
        }
        let count = Counter::start(progress, Stage::Simulation { round: round + 1 }, todo.len());
        let results: Vec<(usize, Result<MotionClass, MotionError>, Option<Spiral>)> = todo
            .par_iter()
            .map(|&k| {
                let (m, p) = settled(&sim, &model, points[k], opts);
                count.tick();
                (k, m, p)
            })
            .collect();
        let mut changed = Vec::new();
        for (k, m, polished) in results {
            motion[k] = Some(m);
            let Some(s) = polished else { continue };
            let i = match cands[k].iter().position(|c| same(&c.spiral, &s)) {
                Some(i) => i,
                None => {
                    cands[k].push(Candidate::new(&model, s));
                    cands[k].len() - 1
                }
            };
            reached[k] = true;
            if chosen[k] != Some(i) {
                chosen[k] = Some(i);
                changed.push(k);
            }
        }
        // the neighbours of a changed point that now lie far from it, or have no spiral
        if opts.simulate != Simulate::Doubtful {
            break;
        }
        todo = changed
            .iter()
            .flat_map(|&k| neighbours(k).into_iter().map(move |j| (k, j)))
            .filter(|&(k, j)| chosen[j].is_none() || far(pick(&cands, &chosen, k), pick(&cands, &chosen, j)))
            .map(|(_, j)| j)
            .collect();
    }
    let solved: Vec<GridPoint> = points
        .into_par_iter()
        .zip(natural.into_par_iter())
        .zip(cands.into_par_iter().zip(chosen.into_par_iter()))
        .zip(motion.into_par_iter().zip(reached.into_par_iter()))
        .map(|(((controls, nat), (cands, chosen)), (motion, reached))| {
            let stable_spirals = cands.iter().filter(|c| c.stable).count();
            let outcome = match chosen.map(|i| &cands[i]) {
                Some(c) => c.stability.as_ref().map(|st| SpiralRecord::new(&vehicle.name, &c.spiral, st, None)).map_err(Clone::clone),
                None => Err(nat.err().unwrap_or_else(|| EquilibriumError::InvalidRequest("no spiral".into()))),
            };
            GridPoint { controls, outcome, spirals: cands.len(), stable_spirals, motion, reached_by_simulation: reached }
        })
        .collect();
    Ok(sweep::into_cartesian(&[nm, nr, nt], &order, solved))
}

/// Simulate at `u` from the dissertation's initial state and classify. A settled spiral (or
/// glide) is polished by Newton. A run that has not settled but ends within
/// [`APPROACH`] of a stable spiral that Newton finds from its last state is taken to be
/// approaching that spiral (a weakly damped mode: its class stays "not settled").
pub(crate) fn settled(sim: &Simulator, model: &Model, u: Controls, opts: &GridOptions) -> (Result<MotionClass, MotionError>, Option<Spiral>) {
    let init = InitialState::dissertation_spiral_start();
    let cfg = SimConfig { duration: opts.duration, ..SimConfig::default() };
    let traj = match sim.simulate(&init, &ControlSchedule::constant(u), &cfg) {
        Ok(t) => t,
        Err(e) => return (Err(MotionError::Simulation(e)), None),
    };
    let m = classify(model, &traj, &opts.classify);
    let last = traj.samples.last().map(|smp| reduced(&smp.state));
    let start = Start::SettledSimulation { duration: opts.duration };
    let polished = match (&m, last) {
        (Ok(MotionClass::SteadySpiral(s) | MotionClass::SteadyGlide(s)), _) => spiral::solve_from(model, u, spiral::state_from_reduced(&s.state), &opts.newton, start).ok(),
        (Ok(MotionClass::NotSettled(_)), Some(r)) => {
            let x = spiral::state_from_reduced(&r);
            spiral::solve_from(model, u, x, &opts.newton, start).ok().filter(|s| {
                let d = s.state();
                let near = (d[0] - x[0]).abs() < APPROACH && (d[1] - x[1]).abs() < APPROACH && (d[3] - x[3]).abs() < APPROACH * x[3].abs();
                near && s.stability(model).is_ok_and(|st| st.stable)
            })
        }
        _ => None,
    };
    (m, polished)
}

/// How close (rad in θ and φ; relative in V) the end of a run that has not settled must be
/// to a stable spiral to count as approaching it.
pub const APPROACH: f64 = 1e-2;

/// The reduced state (φ, θ, v, ω) of a model state.
fn reduced(x: &crate::dynamics::State) -> [f64; 8] {
    use crate::dynamics::idx;
    let d = crate::dynamics::derived(x);
    [d.phi, d.theta, x[idx::VEL], x[idx::VEL + 1], x[idx::VEL + 2], x[idx::RATE], x[idx::RATE + 1], x[idx::RATE + 2]]
}

/// The spiral chosen at point `k`, if any.
fn pick<'a>(cands: &'a [Vec<Candidate>], chosen: &[Option<usize>], k: usize) -> Option<&'a Spiral> {
    chosen[k].map(|i| &cands[k][i].spiral)
}

/// A spiral found at a point, with its stability.
#[derive(Debug, Clone)]
struct Candidate {
    spiral: Spiral,
    stability: Result<crate::stability::Stability, EquilibriumError>,
    stable: bool,
}

impl Candidate {
    fn new(model: &Model, spiral: Spiral) -> Self {
        let stability = spiral.stability(model);
        let stable = stability.as_ref().is_ok_and(|st| st.stable);
        Candidate { spiral, stability, stable }
    }
}

/// Before any simulation: natural continuation's spiral when it found one, else a stable
/// one from the branch, else any.
fn initial_choice(c: &[Candidate], natural_ok: bool) -> Option<usize> {
    if c.is_empty() {
        None
    } else if natural_ok {
        Some(0)
    } else {
        Some(c.iter().position(|x| x.stable).unwrap_or(0))
    }
}
