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
//! Spirals on a branch not connected to the traced one (an isola) are not seen.

use rayon::prelude::*;

use super::{spiral_branch, BranchRequest, ContinuationOptions, Direction, Parameter};
use crate::dynamics::{Controls, Model};
use crate::equilibrium::record::SpiralRecord;
use crate::equilibrium::spiral::{self, Spiral};
use crate::equilibrium::sweep::{self, check_grid, snake_order, SweepError};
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
}

/// Two solutions are the same spiral when their states agree to this (rad, m/s, rad/s).
const SAME: f64 = 1e-7;

fn same(a: &Spiral, b: &Spiral) -> bool {
    a.state().iter().zip(b.state()).all(|(x, y)| (x - y).abs() < SAME)
}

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
    for (k, &t) in tails.iter().enumerate() {
        let u = Controls::new(m0, r_p1, t);
        for (_, x) in branch.crossings(t) {
            let Ok(g) = <[f64; 6]>::try_from(x) else { continue };
            if let Ok(s) = spiral::solve_from(model, u, g, newton, Start::Arclength { from: from.clone() }) {
                if !out[k].iter().any(|o| same(o, &s)) {
                    out[k].push(s);
                }
            }
        }
    }
    out
}

/// Steady spirals over `m0 × r_p1 × tail` (SI) in snake order (m0 outermost), solved by
/// natural continuation on all cores ([`sweep::spirals_parallel`]) and then, line by line
/// in the tail angle, completed by arclength continuation (module text). Every value must
/// lie in the vehicle's actuator range.
pub fn spiral_grid(vehicle: &Vehicle, m0: &[f64], r_p1: &[f64], tail: &[f64], newton: &NewtonOptions, cont: &ContinuationOptions) -> Result<Vec<GridPoint>, SweepError> {
    check_grid(vehicle, &[(Control::M0, m0), (Control::RP1, r_p1), (Control::Tail, tail)])?;
    cont.validate().map_err(|e| SweepError::Options(e.to_string()))?;
    let model = Model::new(vehicle);
    let order = snake_order(&[m0.len(), r_p1.len(), tail.len()]);
    let points: Vec<Controls> = order.iter().map(|i| Controls::new(m0[i[0]], r_p1[i[1]], tail[i[2]])).collect();
    let natural = sweep::spirals_parallel(&model, &points, newton);
    // position in the list of each (m0, r_p1, tail) index
    let mut at = vec![0usize; points.len()];
    for (k, i) in order.iter().enumerate() {
        at[(i[0] * r_p1.len() + i[1]) * tail.len() + i[2]] = k;
    }
    let lines: Vec<(usize, usize)> = (0..m0.len()).flat_map(|a| (0..r_p1.len()).map(move |b| (a, b))).collect();
    let found: Vec<Vec<Vec<Spiral>>> = lines
        .par_iter()
        .map(|&(a, b)| {
            let nat: Vec<Option<&Spiral>> = (0..tail.len()).map(|c| natural[at[(a * r_p1.len() + b) * tail.len() + c]].as_ref().ok()).collect();
            line_spirals(&model, vehicle, m0[a], r_p1[b], tail, &nat, newton, cont)
        })
        .collect();
    let mut per_point: Vec<Vec<Spiral>> = vec![Vec::new(); points.len()];
    for (l, &(a, b)) in lines.iter().enumerate() {
        for (c, spirals) in found[l].iter().enumerate() {
            per_point[at[(a * r_p1.len() + b) * tail.len() + c]] = spirals.clone();
        }
    }
    Ok(points
        .into_par_iter()
        .zip(natural.into_par_iter())
        .zip(per_point.into_par_iter())
        .map(|((controls, nat), branch)| {
            let mut all: Vec<Spiral> = nat.as_ref().ok().cloned().into_iter().collect();
            for s in branch {
                if !all.iter().any(|o| same(o, &s)) {
                    all.push(s);
                }
            }
            let assessed: Vec<(Spiral, Result<crate::stability::Stability, EquilibriumError>)> = all.into_iter().map(|s| {
                let st = s.stability(&model);
                (s, st)
            }).collect();
            let stable = assessed.iter().filter(|(_, st)| st.as_ref().is_ok_and(|st| st.stable)).count();
            let spirals = assessed.len();
            // natural continuation's spiral when it has one, else a stable one from the branch
            let chosen = if nat.is_ok() { assessed.first() } else { assessed.iter().find(|(_, st)| st.as_ref().is_ok_and(|st| st.stable)).or(assessed.first()) };
            let outcome = match chosen {
                Some((s, Ok(st))) => Ok(SpiralRecord::new(&vehicle.name, s, st, None)),
                Some((_, Err(e))) => Err(e.clone()),
                None => Err(nat.err().expect("no spiral at all: natural continuation failed")),
            };
            GridPoint { controls, outcome, spirals, stable_spirals: stable }
        })
        .collect())
}
