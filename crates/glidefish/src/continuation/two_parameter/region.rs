//! The region map: on a grid of two controls (p, q), how many steady spirals exist at each
//! cell and how many of them are stable. At each grid value of p the branch of spirals in q
//! is traced by arclength continuation ([`crate::continuation::spiral_branch`], parallel
//! over p); its crossings of each grid value of q are the coexisting spirals, and their
//! stability comes from the branch points on either side (or, in an interval where the
//! stability changes, from the side of the special point the crossing lies on). The fold
//! and Hopf points of those branches seed the fold and Hopf curves ([`super::curve`]),
//! which bound the regions.
//!
//! Only the branch through the spiral at the low end of q (or the first grid value of q
//! where a spiral is found) is followed: a closed branch (isola) of spirals that does not
//! meet it is not counted.

use rayon::prelude::*;

use super::curve::{self, Bounds, Curve, CurveKind, Seed};
use super::systems::Plane;
use crate::continuation::branch::{Branch, SpecialKind};
use crate::continuation::{self, BranchRequest, ContinuationError, ContinuationOptions, Direction, Parameter};
use crate::dynamics::{Controls, Model};
use crate::equilibrium::NewtonOptions;

/// What exists at one cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(rename_all = "snake_case"))]
pub enum RegionClass {
    /// No steady spiral.
    NoSpiral,
    /// Exactly one spiral, and it is stable.
    OneStable,
    /// Two or more spirals, at least one stable (the cell says how many of each).
    Coexisting,
    /// One or more spirals, none stable.
    OnlyUnstable,
    /// The branch could not be traced here (its column failed, or it ended before this cell).
    Unknown,
}

impl RegionClass {
    /// All classes, in code order.
    pub const ALL: [RegionClass; 5] = [RegionClass::NoSpiral, RegionClass::OneStable, RegionClass::Coexisting, RegionClass::OnlyUnstable, RegionClass::Unknown];

    /// The class of a cell with `spirals` spirals of which `stable` are stable.
    pub fn of(spirals: usize, stable: usize) -> Self {
        match (spirals, stable) {
            (0, _) => RegionClass::NoSpiral,
            (_, 0) => RegionClass::OnlyUnstable,
            (1, _) => RegionClass::OneStable,
            _ => RegionClass::Coexisting,
        }
    }

    /// 0 … 4, the order of [`RegionClass::ALL`].
    pub fn code(self) -> usize {
        RegionClass::ALL.iter().position(|c| *c == self).expect("listed")
    }

    pub fn describe(self) -> &'static str {
        match self {
            RegionClass::NoSpiral => "no spiral",
            RegionClass::OneStable => "one stable spiral",
            RegionClass::Coexisting => "coexisting spirals (≥ 1 stable)",
            RegionClass::OnlyUnstable => "only unstable spirals",
            RegionClass::Unknown => "not traced",
        }
    }
}

/// One cell of the map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegionCell {
    /// The first control (SI).
    pub first: f64,
    /// The second control (SI).
    pub second: f64,
    /// Steady spirals found here …
    pub spirals: usize,
    /// … and how many of them are stable.
    pub stable: usize,
    pub class: RegionClass,
}

/// The branch traced at one grid value of the first control.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionColumn {
    pub first: f64,
    /// The branch, or why it could not be traced.
    pub branch: Result<Branch, ContinuationError>,
}

/// A curve that could not be traced from its seed.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveFailure {
    pub seed: Seed,
    pub error: ContinuationError,
}

/// What to map: the two controls, their grid values (SI, increasing) and the third
/// control's fixed value (in `fixed`; the plane's two are overwritten).
#[derive(Debug, Clone, PartialEq)]
pub struct RegionRequest {
    pub fixed: Controls,
    pub plane: Plane,
    pub first: Vec<f64>,
    pub second: Vec<f64>,
}

/// The region map with the fold and Hopf curves.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionMap {
    pub fixed: Controls,
    pub plane: Plane,
    pub first: Vec<f64>,
    pub second: Vec<f64>,
    /// cells[j * first.len() + i] at (first[i], second[j]).
    pub cells: Vec<RegionCell>,
    pub columns: Vec<RegionColumn>,
    pub curves: Vec<Curve>,
    pub curve_failures: Vec<CurveFailure>,
}

fn increasing(name: &str, v: &[f64]) -> Result<(), ContinuationError> {
    if v.len() < 2 || !v.iter().all(|x| x.is_finite()) || !v.windows(2).all(|w| w[1] > w[0]) {
        return Err(ContinuationError::InvalidRequest(format!("the {name} grid needs two or more finite values in increasing order")));
    }
    Ok(())
}

/// The branch in the second control at first = p: from the spiral at the first grid value
/// of q where one is found, traced both ways across the whole interval.
fn column(model: &Model, req: &RegionRequest, p: f64, opts: &ContinuationOptions, newton: &NewtonOptions) -> Result<Branch, ContinuationError> {
    let range = (req.second[0], req.second[req.second.len() - 1]);
    let mut first_error = None;
    for &q in &req.second {
        let u = req.plane.controls(&req.fixed, p, q);
        let r = BranchRequest { controls: u, parameter: Parameter::Control(req.plane.second), range, direction: Direction::Both };
        match continuation::spiral_branch(model, &r, None, opts, newton) {
            Ok(b) => return Ok(b),
            Err(e @ (ContinuationError::StartSolve(_) | ContinuationError::Start { .. })) => {
                first_error.get_or_insert(e);
            }
            Err(e) => return Err(e),
        }
    }
    Err(first_error.expect("the grid has values"))
}

/// The spirals on `branch` at q and how many are stable.
pub fn count(branch: &Branch, q: f64) -> (usize, usize) {
    let mut stable = 0;
    let crossings = branch.crossings(q);
    for (i, _) in &crossings {
        let (a, b) = (&branch.points[*i], &branch.points[*i + 1]);
        let st = if a.stability.stable == b.stability.stable {
            a.stability.stable
        } else {
            // the stability changes in this interval: which side of its special point?
            let s = a.arclength + (q - a.parameter) / (b.parameter - a.parameter) * (b.arclength - a.arclength);
            match branch.special.iter().find(|sp| sp.after == *i) {
                Some(sp) => {
                    if s < sp.arclength {
                        a.stability.stable
                    } else {
                        b.stability.stable
                    }
                }
                None => {
                    if s - a.arclength < b.arclength - s {
                        a.stability.stable
                    } else {
                        b.stability.stable
                    }
                }
            }
        };
        stable += st as usize;
    }
    (crossings.len(), stable)
}

/// Is q covered by the branch (within the parameter range it reached, or anywhere when it
/// was traced to both ends)?
fn covered(branch: &Branch, q: f64) -> bool {
    let complete = branch.end.is_complete() && branch.start_end.as_ref().is_none_or(|e| e.is_complete());
    if complete {
        return true;
    }
    let (lo, hi) = branch.parameter_range();
    q >= lo && q <= hi
}

/// Map the regions of `req` and trace the fold and Hopf curves through the special points
/// of its branches (curves within the box of the grid).
pub fn region_map(model: &Model, req: &RegionRequest, opts: &ContinuationOptions, newton: &NewtonOptions) -> Result<RegionMap, ContinuationError> {
    if req.plane.first == req.plane.second {
        return Err(ContinuationError::InvalidRequest(format!("the two axes must be different controls (both are {})", req.plane.first.name())));
    }
    increasing(req.plane.first.name(), &req.first)?;
    increasing(req.plane.second.name(), &req.second)?;
    opts.validate()?;
    let columns: Vec<RegionColumn> = req.first.par_iter().map(|&p| RegionColumn { first: p, branch: column(model, req, p, opts, newton) }).collect();
    // an input error is the request's, not a column's
    for c in &columns {
        if let Err(e) = &c.branch {
            if e.is_input_error() {
                return Err(e.clone());
            }
        }
    }
    let (nx, ny) = (req.first.len(), req.second.len());
    let mut cells = Vec::with_capacity(nx * ny);
    for &q in &req.second {
        for c in &columns {
            let (spirals, stable, class) = match &c.branch {
                Ok(b) if covered(b, q) => {
                    let (n, s) = count(b, q);
                    (n, s, RegionClass::of(n, s))
                }
                _ => (0, 0, RegionClass::Unknown),
            };
            cells.push(RegionCell { first: c.first, second: q, spirals, stable, class });
        }
    }
    let bounds = Bounds { first: (req.first[0], req.first[nx - 1]), second: (req.second[0], req.second[ny - 1]) };
    let seeds: Vec<Vec<Seed>> = columns.iter().map(|c| c.branch.as_ref().map(|b| seeds_of(b, Some(c.first), None)).unwrap_or_default()).collect();
    let (mut curves, mut curve_failures) = (Vec::new(), Vec::new());
    // curves in steps of at most CURVE_MAX_STEP: smooth when drawn, and their crossings of a
    // grid line (linear between points) near enough to tell two nearby seeds apart
    let curve_opts = ContinuationOptions { max_step: opts.max_step.min(CURVE_MAX_STEP), initial_step: opts.initial_step.min(CURVE_MAX_STEP), ..opts.clone() };
    let opts = &curve_opts;
    add_curves(model, req, &seeds, &bounds, opts, &mut curves, &mut curve_failures);
    let mut map = RegionMap { fixed: req.fixed, plane: req.plane, first: req.first.clone(), second: req.second.clone(), cells, columns, curves, curve_failures };
    // a curve that no branch in q crosses (it runs along q) shows as a change of class
    // between columns with no curve between: follow the branch in p across that gap and
    // seed from its special points, until every change is explained or nothing new is found
    for _ in 0..MAX_REPAIR_ROUNDS {
        let gaps: Vec<UnexplainedChange> = map.unexplained_changes().into_iter().filter(|u| u.a.second == u.b.second).collect();
        if gaps.is_empty() {
            break;
        }
        let before = map.curves.len();
        let extra: Vec<Vec<Seed>> = gaps.par_iter().map(|g| gap_seeds(model, &map, g, opts, newton)).collect();
        add_curves(model, req, &extra, &bounds, opts, &mut map.curves, &mut map.curve_failures);
        if map.curves.len() == before {
            break;
        }
    }
    Ok(map)
}

/// The largest step along a curve (scaled arclength).
pub const CURVE_MAX_STEP: f64 = 0.01;

/// Rounds of seeding curves from branches in the first control across unexplained changes.
const MAX_REPAIR_ROUNDS: usize = 4;

/// The fold and Hopf points of `branch` as seeds; the branch varies the second control
/// (`first` = its fixed first control) or the first (`second` = its fixed second control).
fn seeds_of(branch: &Branch, first: Option<f64>, second: Option<f64>) -> Vec<Seed> {
    branch
        .special
        .iter()
        .filter_map(|sp| {
            let kind = match sp.kind {
                SpecialKind::Fold => CurveKind::Fold,
                SpecialKind::Hopf => CurveKind::Hopf,
                _ => return None,
            };
            Some(Seed { kind, first: first.unwrap_or(sp.parameter), second: second.unwrap_or(sp.parameter), x: sp.x.clone().try_into().ok()? })
        })
        .collect()
}

/// The special points of the branches in the first control across the gap `g` (between
/// the cells' first values at their common second value), one branch through each spiral
/// of the left cell's column there.
fn gap_seeds(model: &Model, map: &RegionMap, g: &UnexplainedChange, opts: &ContinuationOptions, newton: &NewtonOptions) -> Vec<Seed> {
    let (p0, p1, q) = (g.a.first.min(g.b.first), g.a.first.max(g.b.first), g.a.second);
    let Some(col) = map.columns.iter().find(|c| c.first == p0) else { return Vec::new() };
    let Ok(b) = &col.branch else { return Vec::new() };
    let mut out = Vec::new();
    for (_, x) in b.crossings(q) {
        let Ok(x) = <[f64; 6]>::try_from(x) else { continue };
        let u = map.plane.controls(&map.fixed, p0, q);
        let r = BranchRequest { controls: u, parameter: Parameter::Control(map.plane.first), range: (p0, p1), direction: Direction::Increasing };
        if let Ok(br) = continuation::spiral_branch(model, &r, Some(x), opts, newton) {
            out.extend(seeds_of(&br, None, Some(q)));
        }
    }
    out
}

/// Where `curve` crosses the line first = v (the second control's values there), or, with
/// `of_second`, the line second = v (the first control's values); linear between points.
fn crossings_at(curve: &Curve, v: f64, of_second: bool) -> Vec<f64> {
    curve
        .segments()
        .map(|(a, b)| if of_second { ((a.1, a.0), (b.1, b.0)) } else { (a, b) })
        .filter(|((p0, _), (p1, _))| (p0 - v) * (p1 - v) <= 0.0 && p0 != p1)
        .map(|((p0, q0), (p1, q1))| q0 + (v - p0) / (p1 - p0) * (q1 - q0))
        .collect()
}

/// Trace one curve per seed that no curve traced before passes through; `seeds` in groups
/// (a column's, or a gap's), compared within their group.
fn add_curves(model: &Model, req: &RegionRequest, seeds: &[Vec<Seed>], bounds: &Bounds, opts: &ContinuationOptions, curves: &mut Vec<Curve>, failures: &mut Vec<CurveFailure>) {
    for group in seeds {
        let mut tried = vec![false; group.len()];
        // after each new curve, match again: one curve often passes through several seeds
        while let Some(k) = uncovered(curves, group, bounds).into_iter().find(|k| !tried[*k]) {
            tried[k] = true;
            let seed = &group[k];
            if failures.iter().any(|f| f.seed == *seed) {
                continue;
            }
            match curve::curve(model, &req.fixed, req.plane, seed, bounds, opts) {
                Ok(cv) => curves.push(cv),
                Err(error) => failures.push(CurveFailure { seed: seed.clone(), error }),
            }
        }
    }
}

/// The seeds of a group that no traced curve passes through. The group's seeds lie on one
/// line (first or second control fixed); the curves' crossings of that line are matched
/// one to one with the seeds of the same kind, nearest pairs first, within 10⁻³ of the
/// line's span. A curve crossing the line twice near a cusp thus covers both seeds there,
/// and one curve does not cover a second, nearby seed on another curve.
fn uncovered(curves: &[Curve], group: &[Seed], bounds: &Bounds) -> Vec<usize> {
    let Some(s0) = group.first() else { return Vec::new() };
    let along_second = group.iter().all(|s| s.first == s0.first);
    let span = if along_second { bounds.second.1 - bounds.second.0 } else { bounds.first.1 - bounds.first.0 };
    let tol = 1e-3 * span;
    let own = |s: &Seed| if along_second { s.second } else { s.first };
    let mut out = Vec::new();
    for kind in [CurveKind::Fold, CurveKind::Hopf] {
        let idx: Vec<usize> = (0..group.len()).filter(|k| group[*k].kind == kind).collect();
        let cross: Vec<f64> = curves.iter().filter(|c| c.kind == kind).flat_map(|c| if along_second { crossings_at(c, s0.first, false) } else { crossings_at(c, s0.second, true) }).collect();
        let mut pairs: Vec<(f64, usize, usize)> = idx.iter().flat_map(|k| cross.iter().enumerate().map(move |(j, v)| ((v - own(&group[*k])).abs(), *k, j))).filter(|p| p.0 < tol).collect();
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (mut seed_used, mut cross_used) = (vec![false; group.len()], vec![false; cross.len()]);
        for (_, k, j) in pairs {
            if !seed_used[k] && !cross_used[j] {
                seed_used[k] = true;
                cross_used[j] = true;
            }
        }
        out.extend(idx.into_iter().filter(|k| !seed_used[*k]));
    }
    out.sort_unstable();
    out
}

/// A pair of neighbouring cells of different classes with no fold or Hopf curve crossing
/// the segment between their centres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnexplainedChange {
    pub a: RegionCell,
    pub b: RegionCell,
}

fn segments_cross(a: (f64, f64), b: (f64, f64), c: (f64, f64), d: (f64, f64)) -> bool {
    let orient = |p: (f64, f64), q: (f64, f64), r: (f64, f64)| (q.0 - p.0) * (r.1 - p.1) - (q.1 - p.1) * (r.0 - p.0);
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    d1 * d2 <= 0.0 && d3 * d4 <= 0.0
}

impl RegionMap {
    pub fn cell(&self, i: usize, j: usize) -> &RegionCell {
        &self.cells[j * self.first.len() + i]
    }

    /// Neighbouring cells (in either direction) whose classes differ although no curve
    /// crosses between them; cells not traced are skipped. Empty when the curves bound the
    /// regions.
    pub fn unexplained_changes(&self) -> Vec<UnexplainedChange> {
        let (nx, ny) = (self.first.len(), self.second.len());
        // compare in coordinates scaled by the box, so that both axes count alike
        let (sp, sq) = (self.first[nx - 1] - self.first[0], self.second[ny - 1] - self.second[0]);
        let segs: Vec<((f64, f64), (f64, f64))> = self.curves.iter().flat_map(|c| c.segments().map(|(a, b)| ((a.0 / sp, a.1 / sq), (b.0 / sp, b.1 / sq)))).collect();
        let mut out = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let a = *self.cell(i, j);
                for (di, dj) in [(1, 0), (0, 1)] {
                    if i + di >= nx || j + dj >= ny {
                        continue;
                    }
                    let b = *self.cell(i + di, j + dj);
                    if a.class == b.class && a.spirals == b.spirals && a.stable == b.stable || a.class == RegionClass::Unknown || b.class == RegionClass::Unknown {
                        continue;
                    }
                    let (pa, pb) = ((a.first / sp, a.second / sq), (b.first / sp, b.second / sq));
                    if !segs.iter().any(|(c, d)| segments_cross(pa, pb, *c, *d)) {
                        out.push(UnexplainedChange { a, b });
                    }
                }
            }
        }
        out
    }
}
