//! Sweeps of steady motions over lists of controls, each solve continued from its solved
//! neighbour (the previous point), falling back to the full start strategy.
//!
//! The parallel sweeps ([`spirals_parallel`], [`glides_parallel`]) cut the list into chains
//! of [`CHAIN`] consecutive points, solved on all cores; each chain is solved as the
//! sequential sweep would solve it alone. The chains are fixed by the list, not by the
//! number of threads, so the results are the same for any thread count. A point that fails
//! in its chain is tried once more from its predecessor's solution (in list order, after the
//! parallel pass), so no point that continuation from its neighbour reaches is lost at a
//! chain boundary. A list of at most [`CHAIN`] points gives exactly the sequential sweep's
//! results.

use super::glide::{self, Glide};
use super::spiral::{self, Spiral};
use super::record::{GlideRecord, SpiralRecord};
use super::{EquilibriumError, NewtonOptions, Start};
use rayon::prelude::*;

use crate::dynamics::{Controls, Model};
use crate::vehicle::{Control, OutOfRange, Vehicle};

/// Points per continuation chain of the parallel sweeps.
pub const CHAIN: usize = 1024;

/// What a sweep is doing, for a progress bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Newton at each point from its neighbour's solution (points).
    Continuation,
    /// Arclength continuation along the tail-angle lines of a spiral grid (lines).
    Branches,
    /// Settling simulations of doubtful points, round 1, 2, … (simulations).
    Simulation { round: usize },
}

impl Stage {
    /// What the stage counts, for people: "solving points", "tracing branches", …
    pub fn describe(self) -> String {
        match self {
            Stage::Continuation => "solving points".into(),
            Stage::Branches => "tracing tail-angle branches".into(),
            Stage::Simulation { round } => format!("simulating doubtful points (round {round})"),
        }
    }
}

/// Progress of a sweep. The library calls it (from worker threads, item by item) and never
/// prints; a front end draws a bar.
pub trait SweepProgress: Sync {
    /// A stage starts with `total` items.
    fn stage(&self, stage: Stage, total: u64);
    /// `done` items of the current stage are finished (calls may arrive out of order).
    fn done(&self, done: u64);
}

/// No progress reporting.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoProgress;

impl SweepProgress for NoProgress {
    fn stage(&self, _stage: Stage, _total: u64) {}
    fn done(&self, _done: u64) {}
}

/// Counts the finished items of one stage into a [`SweepProgress`], from any thread.
pub(crate) struct Counter<'a> {
    done: std::sync::atomic::AtomicU64,
    progress: &'a dyn SweepProgress,
}

impl<'a> Counter<'a> {
    /// Start `stage` of `total` items.
    pub(crate) fn start(progress: &'a dyn SweepProgress, stage: Stage, total: usize) -> Self {
        progress.stage(stage, total as u64);
        Counter { done: std::sync::atomic::AtomicU64::new(0), progress }
    }

    /// One more item finished.
    pub(crate) fn tick(&self) {
        self.progress.done(self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1);
    }
}

/// Order a Cartesian product so that consecutive points differ in one control by one step
/// ("snake" order), which keeps continuation steps short. `axes` are the value lists of the
/// controls in nesting order (outermost first); the result lists index tuples.
pub fn snake_order(lens: &[usize]) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = vec![vec![]];
    for &n in lens {
        let mut next = Vec::with_capacity(out.len() * n);
        for (k, prefix) in out.iter().enumerate() {
            for j in 0..n {
                let jj = if k % 2 == 0 { j } else { n - 1 - j };
                let mut p = prefix.clone();
                p.push(jj);
                next.push(p);
            }
        }
        out = next;
    }
    out
}

/// The position of an index tuple in the Cartesian (row-major) order of `lens`: the first
/// axis outermost, the last innermost.
pub fn cartesian_index(lens: &[usize], i: &[usize]) -> usize {
    lens.iter().zip(i).fold(0, |k, (&n, &j)| k * n + j)
}

/// Items listed in `order` (index tuples of a product of `lens`, e.g. [`snake_order`]) put
/// back into the Cartesian order a reader expects ([`cartesian_index`]): whatever order the
/// continuation solved them in, row k of the output is the k-th point of the product.
pub fn into_cartesian<T>(lens: &[usize], order: &[Vec<usize>], items: Vec<T>) -> Vec<T> {
    let mut slots: Vec<Option<T>> = std::iter::repeat_with(|| None).take(items.len()).collect();
    for (i, item) in order.iter().zip(items) {
        slots[cartesian_index(lens, i)] = Some(item);
    }
    slots.into_iter().map(|x| x.expect("the order lists every point of the product once")).collect()
}

/// Solve spirals at each controls in order. Point i starts from point i−1's solution when
/// that one succeeded; otherwise (and if that fails) from the full strategy of
/// [`spiral::solve`]. Results are in the input order.
pub fn spirals(model: &Model, points: &[Controls], opts: &NewtonOptions) -> Vec<Result<Spiral, EquilibriumError>> {
    spirals_ticking(model, points, opts, &|| {})
}

/// [`spirals`], calling `tick` as each point is solved.
fn spirals_ticking(model: &Model, points: &[Controls], opts: &NewtonOptions, tick: &(dyn Fn() + Sync)) -> Vec<Result<Spiral, EquilibriumError>> {
    let mut out = Vec::with_capacity(points.len());
    let mut prev: Option<[f64; 6]> = None;
    for &u in points {
        let r = match prev {
            Some(x) => spiral::solve_from(model, u, x, opts, from_previous_point())
                .or_else(|_| spiral::solve(model, u, None, opts)),
            None => spiral::solve(model, u, None, opts),
        };
        prev = r.as_ref().ok().map(|s| s.state());
        out.push(r);
        tick();
    }
    out
}

/// [`spirals`] on all cores, in chains of [`CHAIN`] points (module text), then one repair
/// pass in list order: a point that failed is tried once more from its predecessor's
/// solution, so that a chain that starts at a hard point does not lose what continuation
/// across the chain boundary would have reached.
pub fn spirals_parallel(model: &Model, points: &[Controls], opts: &NewtonOptions) -> Vec<Result<Spiral, EquilibriumError>> {
    spirals_parallel_with(model, points, opts, &NoProgress)
}

/// [`spirals_parallel`], reporting the points as they are solved ([`Stage::Continuation`]).
pub fn spirals_parallel_with(model: &Model, points: &[Controls], opts: &NewtonOptions, progress: &dyn SweepProgress) -> Vec<Result<Spiral, EquilibriumError>> {
    let count = Counter::start(progress, Stage::Continuation, points.len());
    chains_then_repair(points, |chain| spirals_ticking(model, chain, opts, &|| count.tick()), |prev: &Spiral, &u| spiral::solve_from(model, u, prev.state(), opts, from_previous_point()).ok())
}

/// [`glides`] on all cores, in chains of [`CHAIN`] points, with the same repair pass as
/// [`spirals_parallel`].
pub fn glides_parallel(model: &Model, points: &[(f64, f64)], opts: &NewtonOptions) -> Vec<Result<Glide, EquilibriumError>> {
    glides_parallel_with(model, points, opts, &NoProgress)
}

/// [`glides_parallel`], reporting the points as they are solved ([`Stage::Continuation`]).
pub fn glides_parallel_with(model: &Model, points: &[(f64, f64)], opts: &NewtonOptions, progress: &dyn SweepProgress) -> Vec<Result<Glide, EquilibriumError>> {
    let count = Counter::start(progress, Stage::Continuation, points.len());
    chains_then_repair(points, |chain| glides_ticking(model, chain, opts, &|| count.tick()), |g: &Glide, &(m0, rp1)| {
        (g.m0.signum() == m0.signum()).then(|| glide::solve_from(model, Controls::new(m0, rp1, 0.0), [g.theta, g.speed, g.alpha], opts, from_previous_point()).ok()).flatten()
    })
}

/// Solve `points` chain by chain on all cores, then retry in order each failed point whose
/// predecessor was solved, from that solution.
fn chains_then_repair<P: Sync, T: Send>(
    points: &[P],
    chain: impl Fn(&[P]) -> Vec<Result<T, EquilibriumError>> + Sync + Send,
    retry: impl Fn(&T, &P) -> Option<T>,
) -> Vec<Result<T, EquilibriumError>> {
    let mut out: Vec<_> = points.par_chunks(CHAIN).map(chain).collect::<Vec<_>>().into_iter().flatten().collect();
    for i in 1..out.len() {
        if let (Ok(prev), Err(_)) = (&out[i - 1], &out[i]) {
            if let Some(t) = retry(prev, &points[i]) {
                out[i] = Ok(t);
            }
        }
    }
    out
}

/// How a sweep point starts from its predecessor's solution.
fn from_previous_point() -> Start {
    Start::Continuation { from: "the previous sweep point".into(), steps: 1 }
}

/// What a spiral sweep cost: Newton iterations over all points, and how many points fell
/// back from their neighbour's solution to the full start strategy (the first point, which
/// has no neighbour, is not counted).
pub fn spiral_sweep_cost(results: &[Result<Spiral, EquilibriumError>]) -> (usize, usize) {
    let iterations = results.iter().filter_map(|r| r.as_ref().ok()).map(|s| s.newton.iterations).sum();
    let fallbacks = results.iter().skip(1).filter(|r| r.as_ref().is_ok_and(|s| !matches!(s.start, Start::Continuation { .. }))).count();
    (iterations, fallbacks)
}

/// Solve glides at each (m0, r_p1) in order, continuing from the previous solution.
pub fn glides(model: &Model, points: &[(f64, f64)], opts: &NewtonOptions) -> Vec<Result<Glide, EquilibriumError>> {
    glides_ticking(model, points, opts, &|| {})
}

/// [`glides`], calling `tick` as each point is solved.
fn glides_ticking(model: &Model, points: &[(f64, f64)], opts: &NewtonOptions, tick: &(dyn Fn() + Sync)) -> Vec<Result<Glide, EquilibriumError>> {
    let mut out = Vec::with_capacity(points.len());
    let mut prev: Option<Glide> = None;
    for &(m0, rp1) in points {
        let u = Controls::new(m0, rp1, 0.0);
        let r = match &prev {
            Some(g) if g.m0.signum() == m0.signum() => glide::solve_from(model, u, [g.theta, g.speed, g.alpha], opts, from_previous_point())
                .or_else(|_| glide::solve(model, u, None, opts)),
            _ => glide::solve(model, u, None, opts),
        };
        prev = r.as_ref().ok().cloned();
        out.push(r);
        tick();
    }
    out
}

/// The most points one grid sweep may have.
pub const MAX_POINTS: usize = 10_000_000;

/// Why a grid sweep could not start (a point that cannot be solved is a row, not an error).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// A swept value lies outside the vehicle's actuator range.
    #[error(transparent)]
    OutOfRange(#[from] OutOfRange),
    /// The grid is larger than [`MAX_POINTS`].
    #[error("the sweep has {points} points, more than the limit of {}", fmt_thousands(MAX_POINTS))]
    TooLarge { points: usize },
    /// The continuation settings of a sweep that completes its lines by arclength
    /// continuation are out of range.
    #[error("{0}")]
    Options(String),
    /// A control has no values: the grid would have no point.
    #[error("no values of {}: a sweep needs at least one point", .control.name())]
    Empty { control: Control },
}

fn fmt_thousands(n: usize) -> String {
    crate::units::range::thousands(n as u64)
}

/// One point of a grid sweep: its controls, and its record or why it could not be solved.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint<R> {
    pub controls: Controls,
    pub outcome: Result<R, EquilibriumError>,
}

pub(crate) fn check_grid(vehicle: &Vehicle, axes: &[(Control, &[f64])]) -> Result<(), SweepError> {
    if let Some((c, _)) = axes.iter().find(|(_, v)| v.is_empty()) {
        return Err(SweepError::Empty { control: *c });
    }
    for (c, values) in axes {
        for &v in *values {
            vehicle.check_control(*c, v)?;
        }
    }
    let points = axes.iter().map(|(_, v)| v.len()).try_fold(1usize, |n, k| n.checked_mul(k)).unwrap_or(usize::MAX);
    if points > MAX_POINTS {
        return Err(SweepError::TooLarge { points });
    }
    Ok(())
}

/// Steady spirals over the Cartesian product `m0 × r_p1 × tail` (SI), solved in snake order
/// ([`snake_order`], m0 outermost), each from its neighbour ([`spirals_parallel`]), with its
/// stability and record, on all cores; returned in Cartesian order (m0 outermost, tail
/// innermost: [`into_cartesian`]). Every value must lie in the vehicle's actuator range.
pub fn spiral_grid(vehicle: &Vehicle, m0: &[f64], r_p1: &[f64], tail: &[f64], opts: &NewtonOptions) -> Result<Vec<SweepPoint<SpiralRecord>>, SweepError> {
    check_grid(vehicle, &[(Control::M0, m0), (Control::RP1, r_p1), (Control::Tail, tail)])?;
    let lens = [m0.len(), r_p1.len(), tail.len()];
    let order = snake_order(&lens);
    let points: Vec<Controls> = order.iter().map(|i| Controls::new(m0[i[0]], r_p1[i[1]], tail[i[2]])).collect();
    Ok(into_cartesian(&lens, &order, spiral_list(vehicle, &points, opts)?))
}

/// Steady spirals at a list of controls (SI), in the list's order, each solved from its
/// predecessor ([`spirals_parallel`]), with its stability and record, on all cores (the
/// Python bindings' broadcast sweeps; [`spiral_grid`] on a grid). Every value must lie in
/// the vehicle's actuator range.
pub fn spiral_list(vehicle: &Vehicle, points: &[Controls], opts: &NewtonOptions) -> Result<Vec<SweepPoint<SpiralRecord>>, SweepError> {
    check_points(vehicle, points.iter().map(|u| [u.m0, u.r_p1, u.tail]), &[Control::M0, Control::RP1, Control::Tail], points.len())?;
    let model = Model::new(vehicle);
    let results = spirals_parallel(&model, points, opts);
    Ok(points
        .par_iter()
        .zip(results.into_par_iter())
        .map(|(&controls, r)| SweepPoint { controls, outcome: r.and_then(|s| Ok(SpiralRecord::new(&vehicle.name, &s, &s.stability(&model)?, None))) })
        .collect())
}

/// Every control value of a list of points in the vehicle's range, and the list not too long.
fn check_points<const K: usize>(vehicle: &Vehicle, values: impl Iterator<Item = [f64; K]>, controls: &[Control; K], len: usize) -> Result<(), SweepError> {
    if len > MAX_POINTS {
        return Err(SweepError::TooLarge { points: len });
    }
    for p in values {
        for (c, v) in controls.iter().zip(p) {
            vehicle.check_control(*c, v)?;
        }
    }
    Ok(())
}

/// Steady glides over the Cartesian product `m0 × r_p1` (SI), solved in snake order, each
/// from its neighbour ([`glides_parallel`]), with its stability and record, on all cores;
/// returned in Cartesian order (m0 outermost).
pub fn glide_grid(vehicle: &Vehicle, m0: &[f64], r_p1: &[f64], opts: &NewtonOptions) -> Result<Vec<SweepPoint<GlideRecord>>, SweepError> {
    glide_grid_with(vehicle, m0, r_p1, opts, &NoProgress)
}

/// [`glide_grid`], reporting the points as they are solved.
pub fn glide_grid_with(vehicle: &Vehicle, m0: &[f64], r_p1: &[f64], opts: &NewtonOptions, progress: &dyn SweepProgress) -> Result<Vec<SweepPoint<GlideRecord>>, SweepError> {
    check_grid(vehicle, &[(Control::M0, m0), (Control::RP1, r_p1)])?;
    let lens = [m0.len(), r_p1.len()];
    let order = snake_order(&lens);
    let points: Vec<(f64, f64)> = order.iter().map(|i| (m0[i[0]], r_p1[i[1]])).collect();
    Ok(into_cartesian(&lens, &order, glide_list_with(vehicle, &points, opts, progress)?))
}

/// Steady glides at a list of (m0, r_p1) (SI), in the list's order, each solved from its
/// predecessor ([`glides_parallel`]), with its stability and record, on all cores.
pub fn glide_list(vehicle: &Vehicle, points: &[(f64, f64)], opts: &NewtonOptions) -> Result<Vec<SweepPoint<GlideRecord>>, SweepError> {
    glide_list_with(vehicle, points, opts, &NoProgress)
}

/// [`glide_list`], reporting the points as they are solved.
pub fn glide_list_with(vehicle: &Vehicle, points: &[(f64, f64)], opts: &NewtonOptions, progress: &dyn SweepProgress) -> Result<Vec<SweepPoint<GlideRecord>>, SweepError> {
    check_points(vehicle, points.iter().map(|&(m0, rp1)| [m0, rp1]), &[Control::M0, Control::RP1], points.len())?;
    let model = Model::new(vehicle);
    let results = glides_parallel_with(&model, points, opts, progress);
    Ok(points
        .par_iter()
        .zip(results.into_par_iter())
        .map(|(&(m0, r_p1), r)| SweepPoint { controls: Controls::new(m0, r_p1, 0.0), outcome: r.and_then(|g| Ok(GlideRecord::new(&vehicle.name, &g, &g.stability(&model)?))) })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snake_visits_every_point_once_with_unit_steps() {
        let o = snake_order(&[3, 4, 2]);
        assert_eq!(o.len(), 24);
        let mut seen = std::collections::HashSet::new();
        for w in o.windows(2) {
            let d: usize = w[0].iter().zip(&w[1]).map(|(a, b)| a.abs_diff(*b)).sum();
            assert_eq!(d, 1, "{w:?}");
        }
        for p in &o {
            assert!(seen.insert(p.clone()));
        }
    }

    #[test]
    fn grids_check_ranges_and_size_and_come_back_in_cartesian_order() {
        let v = crate::vehicle::builtin::load("miniature-glider").unwrap();
        let opts = NewtonOptions::default();
        let tail = [30f64.to_radians(), 45f64.to_radians()];
        let rows = spiral_grid(&v, &[0.02, 0.03], &[0.005], &tail, &opts).unwrap();
        let m0: Vec<f64> = rows.iter().map(|p| p.controls.m0).collect();
        let td: Vec<f64> = rows.iter().map(|p| p.controls.tail).collect();
        // solved in snake order (30°, 45°, then 45°, 30°), written in the product's order
        assert_eq!(m0, [0.02, 0.02, 0.03, 0.03]);
        assert_eq!(td, [tail[0], tail[1], tail[0], tail[1]]);
        let glides = glide_grid(&v, &[0.02, 0.03], &[0.003, 0.005, 0.007], &opts).unwrap();
        let rp: Vec<f64> = glides.iter().map(|p| p.controls.r_p1).collect();
        assert_eq!(rp, [0.003, 0.005, 0.007, 0.003, 0.005, 0.007]);
        for p in &rows {
            let r = p.outcome.as_ref().unwrap();
            assert_eq!((r.m0_kg, r.r_p1_m), (p.controls.m0, p.controls.r_p1));
            assert!((r.tail_deg - p.controls.tail.to_degrees()).abs() < 1e-12);
        }
        match spiral_grid(&v, &[0.02], &[0.005], &[80f64.to_radians()], &opts) {
            Err(SweepError::OutOfRange(e)) => assert_eq!(e.control, Control::Tail),
            other => panic!("expected an out-of-range tail, got {other:?}"),
        }
        let many: Vec<f64> = (0..4000).map(|i| 0.01 + 1e-6 * i as f64).collect();
        assert_eq!(glide_grid(&v, &many, &many.iter().map(|x| x * 0.1).collect::<Vec<_>>(), &opts), Err(SweepError::TooLarge { points: 16_000_000 }));
        assert!(matches!(spiral_grid(&v, &[], &[0.005], &tail, &opts), Err(SweepError::Empty { control: Control::M0 })));
        let msg = SweepError::TooLarge { points: 16_000_000 }.to_string();
        assert_eq!(msg, "the sweep has 16000000 points, more than the limit of 10,000,000");
    }

    /// A list sweep of the grid's snake-ordered points, put in Cartesian order, is the grid sweep;
    /// its ranges are checked.
    #[test]
    fn list_sweeps_are_the_grid_sweeps_of_the_same_points() {
        let v = crate::vehicle::builtin::load("miniature-glider").unwrap();
        let opts = NewtonOptions::default();
        let tail = [30f64.to_radians(), 45f64.to_radians()];
        let (m0, rp1) = ([0.02, 0.03], [0.004, 0.005]);
        let grid = spiral_grid(&v, &m0, &rp1[1..], &tail, &opts).unwrap();
        // the grid is solved in snake order and returned in Cartesian order
        let lens = [2, 1, 2];
        let order = snake_order(&lens);
        let points: Vec<Controls> = order.iter().map(|i| Controls::new(m0[i[0]], rp1[1 + i[1]], tail[i[2]])).collect();
        assert_eq!(into_cartesian(&lens, &order, spiral_list(&v, &points, &opts).unwrap()), grid);
        let glides = glide_grid(&v, &m0, &rp1, &opts).unwrap();
        let order = snake_order(&[2, 2]);
        let gp: Vec<(f64, f64)> = order.iter().map(|i| (m0[i[0]], rp1[i[1]])).collect();
        assert_eq!(into_cartesian(&[2, 2], &order, glide_list(&v, &gp, &opts).unwrap()), glides);
        match spiral_list(&v, &[Controls::new(0.02, 0.005, 80f64.to_radians())], &opts) {
            Err(SweepError::OutOfRange(e)) => assert_eq!(e.control, Control::Tail),
            other => panic!("expected an out-of-range tail, got {other:?}"),
        }
        assert!(spiral_list(&v, &[], &opts).unwrap().is_empty());
    }

    /// The parallel sweep is the sequential sweep chain by chain, whatever the thread count.
    #[test]
    fn parallel_sweeps_are_the_sequential_sweep_per_chain() {
        let v = crate::vehicle::builtin::load("miniature-glider").unwrap();
        let model = Model::new(&v);
        let opts = NewtonOptions::default();
        let n = CHAIN + 300;
        let points: Vec<Controls> = (0..n).map(|i| Controls::new(0.01 + 0.03 * i as f64 / n as f64, 0.005, (30.0 + 25.0 * ((i * 7) % 50) as f64 / 50.0).to_radians())).collect();
        let bits = |r: &Result<Spiral, EquilibriumError>| r.as_ref().map(|s| s.state().map(f64::to_bits)).ok();
        let par = spirals_parallel(&model, &points, &opts);
        let seq: Vec<_> = points.chunks(CHAIN).flat_map(|c| spirals(&model, c, &opts)).collect();
        assert_eq!(par.len(), n);
        assert!(par.iter().all(|r| r.is_ok()));
        // every chain solved every point here, so there was nothing to repair
        assert!(par.iter().zip(&seq).all(|(a, b)| bits(a) == bits(b)));
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| spirals_parallel(&model, &points, &opts));
        assert!(par.iter().zip(&one).all(|(a, b)| bits(a) == bits(b)));
        // a short list: exactly the sequential sweep
        let short = &points[..200];
        assert!(spirals_parallel(&model, short, &opts).iter().zip(&spirals(&model, short, &opts)).all(|(a, b)| bits(a) == bits(b)));
        let gp: Vec<(f64, f64)> = (0..n).map(|i| (0.01 + 0.03 * i as f64 / n as f64, 0.005)).collect();
        let gb = |r: &Result<Glide, EquilibriumError>| r.as_ref().map(|g| [g.theta, g.speed, g.alpha].map(f64::to_bits)).ok();
        let g1 = glides_parallel(&model, &gp, &opts);
        let g2: Vec<_> = gp.chunks(CHAIN).flat_map(|c| glides(&model, c, &opts)).collect();
        assert!(g1.iter().all(|r| r.is_ok()));
        assert!(g1.iter().zip(&g2).all(|(a, b)| gb(a) == gb(b)));
    }
}
