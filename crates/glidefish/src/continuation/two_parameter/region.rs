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
use crate::continuation::branch::{Branch, BranchEnd, SpecialKind};
use crate::continuation::{self, BranchRequest, ContinuationError, ContinuationOptions, Direction, Parameter};
use crate::dynamics::{Controls, Model};
use crate::equilibrium::{spiral, Start};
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
    /// Further branches found from the neighbouring columns: spirals there that the first
    /// branch does not reach within the interval of the second control.
    pub extra: Vec<Branch>,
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

/// The spirals on `branch` at q and how many are stable: the crossings of q by the branch
/// drawn through its points and its special points (a fold is the exact tip of the branch
/// between two points, so that a q just inside the fold counts both spirals there). Each
/// piece between consecutive vertices has the stability of its branch point end.
pub fn count(branch: &Branch, q: f64) -> (usize, usize) {
    // vertices in arclength order: (parameter, stability if a branch point)
    let mut v: Vec<(f64, f64, Option<bool>)> = branch.points.iter().map(|p| (p.arclength, p.parameter, Some(p.stability.stable))).collect();
    v.extend(branch.special.iter().map(|sp| (sp.arclength, sp.parameter, None)));
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut n, mut stable) = (0, 0);
    for (i, w) in v.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        if !((a.1 - q) * (b.1 - q) <= 0.0 && a.1 != b.1) {
            continue;
        }
        // q exactly on a vertex shared by two pieces counts once
        if b.1 == q && i + 2 < v.len() {
            continue;
        }
        n += 1;
        let st = a.2.or(b.2).unwrap_or_else(|| v[i + 1..].iter().find_map(|x| x.2).unwrap_or(false));
        stable += st as usize;
    }
    (n, stable)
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
    let columns: Vec<RegionColumn> = req.first.par_iter().map(|&p| RegionColumn { first: p, branch: column(model, req, p, opts, newton), extra: Vec::new() }).collect();
    // an input error is the request's, not a column's
    for c in &columns {
        if let Err(e) = &c.branch {
            if e.is_input_error() {
                return Err(e.clone());
            }
        }
    }
    let (nx, ny) = (req.first.len(), req.second.len());
    let bounds = Bounds { first: (req.first[0], req.first[nx - 1]), second: (req.second[0], req.second[ny - 1]) };
    let seeds: Vec<Vec<Seed>> = columns.iter().map(|c| c.branch.as_ref().map(|b| seeds_of(b, Some(c.first), None)).unwrap_or_default()).collect();
    let mut map = RegionMap { fixed: req.fixed, plane: req.plane, first: req.first.clone(), second: req.second.clone(), cells: Vec::new(), columns, curves: Vec::new(), curve_failures: Vec::new() };
    map.fill_cells();
    // curves in steps of at most CURVE_MAX_STEP: smooth when drawn, and near enough to the
    // true curve for the seed and region checks
    let curve_opts = ContinuationOptions { max_step: opts.max_step.min(CURVE_MAX_STEP), initial_step: opts.initial_step.min(CURVE_MAX_STEP), ..opts.clone() };
    let opts = &curve_opts;
    add_curves(model, req, &seeds, &bounds, opts, &mut map.curves, &mut map.curve_failures);
    // A change of class between two columns with no curve between has two causes: a curve
    // that runs along q (no branch in q crosses it), or spirals in one column on a branch
    // that does not meet the one traced there within the interval of q (it turns outside).
    // Across each such gap, follow the branches in p from the spirals of either cell: their
    // special points seed curves, and a spiral reached in the other column that is on none
    // of its branches starts one more branch there.
    for _ in 0..MAX_REPAIR_ROUNDS {
        let gaps: Vec<UnexplainedChange> = map.unexplained_changes().into_iter().filter(|u| u.a.second == u.b.second).collect();
        if gaps.is_empty() {
            break;
        }
        let (curves_before, branches_before) = (map.curves.len(), map.columns.iter().map(|c| c.extra.len()).sum::<usize>());
        let found: Vec<GapFindings> = gaps.par_iter().map(|g| across_gap(model, &map, g, opts, newton)).collect();
        for f in &found {
            for (p, x, q) in &f.spirals {
                let Some(i) = map.columns.iter().position(|c| c.first == *p) else { continue };
                if on_column(model, map.plane, &map.fixed, &map.columns[i], *q, x, newton) {
                    continue;
                }
                let u = map.plane.controls(&map.fixed, *p, *q);
                let r = BranchRequest { controls: u, parameter: Parameter::Control(map.plane.second), range: bounds.second, direction: Direction::Both };
                if let Ok(b) = continuation::spiral_branch(model, &r, Some(*x), opts, newton) {
                    let seeds = vec![seeds_of(&b, Some(*p), None)];
                    map.columns[i].extra.push(b);
                    add_curves(model, req, &seeds, &bounds, opts, &mut map.curves, &mut map.curve_failures);
                }
            }
        }
        let seeds: Vec<Vec<Seed>> = found.into_iter().map(|f| f.seeds).collect();
        add_curves(model, req, &seeds, &bounds, opts, &mut map.curves, &mut map.curve_failures);
        map.fill_cells();
        if map.curves.len() == curves_before && map.columns.iter().map(|c| c.extra.len()).sum::<usize>() == branches_before {
            break;
        }
    }
    Ok(map)
}

/// Is the spiral x at (p, q) on one of the column's branches? Each crossing of q (linear
/// between branch points) is polished by Newton and compared with x to 10⁻⁷ in every unknown.
fn on_column(model: &Model, plane: Plane, fixed: &Controls, c: &RegionColumn, q: f64, x: &[f64; 6], newton: &NewtonOptions) -> bool {
    let u = plane.controls(fixed, c.first, q);
    c.branch.iter().chain(c.extra.iter()).any(|b| {
        b.crossings(q).iter().any(|(_, y)| {
            let Ok(y) = <[f64; 6]>::try_from(y.clone()) else { return false };
            match spiral::solve_from(model, u, y, newton, Start::UserGuess) {
                Ok(s) => s.state().iter().zip(x).all(|(a, b)| (a - b).abs() < 1e-7),
                Err(_) => false,
            }
        })
    })
}

/// The largest step along a curve (scaled arclength).
pub const CURVE_MAX_STEP: f64 = 0.01;

/// Rounds of seeding curves from branches in the first control across unexplained changes.
const MAX_REPAIR_ROUNDS: usize = 200;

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

/// What the branches in p across a gap found: seeds, and spirals (p, x, q) at the gap's
/// ends.
struct GapFindings {
    seeds: Vec<Seed>,
    spirals: Vec<(f64, [f64; 6], f64)>,
}

/// Across the gap `g` (between the cells' first values at their common second value): one
/// branch in p through each spiral of either cell's column, traced towards the other cell.
fn across_gap(model: &Model, map: &RegionMap, g: &UnexplainedChange, opts: &ContinuationOptions, newton: &NewtonOptions) -> GapFindings {
    let (p0, p1, q) = (g.a.first.min(g.b.first), g.a.first.max(g.b.first), g.a.second);
    let mut out = GapFindings { seeds: Vec::new(), spirals: Vec::new() };
    for (p, other, direction) in [(p0, p1, Direction::Increasing), (p1, p0, Direction::Decreasing)] {
        let Some(c) = map.columns.iter().find(|c| c.first == p) else { continue };
        for b in c.branch.iter().chain(c.extra.iter()) {
            for (_, x) in b.crossings(q) {
                let Ok(x) = <[f64; 6]>::try_from(x) else { continue };
                let u = map.plane.controls(&map.fixed, p, q);
                let r = BranchRequest { controls: u, parameter: Parameter::Control(map.plane.first), range: (p0, p1), direction };
                let Ok(br) = continuation::spiral_branch(model, &r, Some(x), opts, newton) else { continue };
                out.seeds.extend(seeds_of(&br, None, Some(q)));
                if let Some(last) = br.points.last().filter(|l| l.parameter == other && matches!(br.end, BranchEnd::ParameterBound { .. })) {
                    if let Ok(y) = <[f64; 6]>::try_from(last.x.clone()) {
                        out.spirals.push((other, y, q));
                    }
                }
            }
        }
    }
    out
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

/// The seeds of a group that no traced curve passes through: a seed is on a curve of its
/// kind when the curve's polyline passes within [`SEED_TOLERANCE`] of it (in units of the
/// box's sides).
fn uncovered(curves: &[Curve], group: &[Seed], bounds: &Bounds) -> Vec<usize> {
    let (sp, sq) = (bounds.first.1 - bounds.first.0, bounds.second.1 - bounds.second.0);
    (0..group.len())
        .filter(|k| {
            let s = &group[*k];
            let at = (s.first / sp, s.second / sq);
            !curves.iter().filter(|c| c.kind == s.kind).flat_map(|c| c.segments()).any(|(a, b)| segment_distance(at, at, (a.0 / sp, a.1 / sq), (b.0 / sp, b.1 / sq)) < SEED_TOLERANCE)
        })
        .collect()
}

/// How near a traced curve must pass to a seed to be its curve (units of the box's sides):
/// far above the chords' distance from the true curve, far below the distance between two
/// curves except where they cross.
pub const SEED_TOLERANCE: f64 = 2e-3;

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

/// The distance between segments ab and cd.
fn segment_distance(a: (f64, f64), b: (f64, f64), c: (f64, f64), d: (f64, f64)) -> f64 {
    if segments_cross(a, b, c, d) {
        return 0.0;
    }
    let to_segment = |p: (f64, f64), s: (f64, f64), e: (f64, f64)| {
        let (dx, dy) = (e.0 - s.0, e.1 - s.1);
        let l2 = dx * dx + dy * dy;
        let t = if l2 > 0.0 { (((p.0 - s.0) * dx + (p.1 - s.1) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
        ((p.0 - s.0 - t * dx).powi(2) + (p.1 - s.1 - t * dy).powi(2)).sqrt()
    };
    to_segment(a, c, d).min(to_segment(b, c, d)).min(to_segment(c, a, b)).min(to_segment(d, a, b))
}

/// How near (in units of the box's sides) a curve's polyline must pass to the segment between
/// two cell centres to explain a change of class there: the polyline's chords lie off the
/// true curve by up to about h²κ/8 (steps h ≤ [`CURVE_MAX_STEP`], curvature κ), so a cell
/// centre closer to the curve than that can fall on the chord's other side.
pub const CURVE_TOLERANCE: f64 = 1e-4;

impl RegionMap {
    /// (Re)count every cell from the columns' branches.
    fn fill_cells(&mut self) {
        let mut cells = Vec::with_capacity(self.first.len() * self.second.len());
        for &q in &self.second {
            for c in &self.columns {
                let (spirals, stable, class) = match &c.branch {
                    Ok(b) if covered(b, q) => {
                        let (n, s) = c.extra.iter().map(|e| count(e, q)).fold(count(b, q), |a, e| (a.0 + e.0, a.1 + e.1));
                        (n, s, RegionClass::of(n, s))
                    }
                    _ => (0, 0, RegionClass::Unknown),
                };
                cells.push(RegionCell { first: c.first, second: q, spirals, stable, class });
            }
        }
        self.cells = cells;
    }

    pub fn cell(&self, i: usize, j: usize) -> &RegionCell {
        &self.cells[j * self.first.len() + i]
    }

    /// Neighbouring cells (in either direction) whose classes differ although no curve
    /// crosses between them (or passes within [`CURVE_TOLERANCE`]); cells not traced are
    /// skipped. Empty when the curves bound the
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
                    if !segs.iter().any(|(c, d)| segment_distance(pa, pb, *c, *d) <= CURVE_TOLERANCE) {
                        out.push(UnexplainedChange { a, b });
                    }
                }
            }
        }
        out
    }
}
