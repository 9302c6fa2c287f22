//! Tracing a fold or Hopf curve in the plane of two controls: pseudo-arclength continuation
//! of its extended system ([`super::systems`]) with [`crate::continuation::arclength`]'s
//! predictor and bordered corrector, both ways from a special point of a one-parameter
//! branch, until the curve leaves the box of the two controls, ends at a Bogdanov–Takens
//! point, or fails. Codimension-two points met on the way are located (Illinois regula
//! falsi along the arclength, every trial corrected onto the curve) and marked.
//!
//! | curve | point | test function (sign change) |
//! |---|---|---|
//! | fold | cusp | a = wᵀF_xx[v, v]·sign(wᵀF_q): the fold's quadratic coefficient (w, v the left and right null vectors of F_x) |
//! | fold | Bogdanov–Takens | tr adj A = Σᵢ Πⱼ≠ᵢ λⱼ: a second real eigenvalue of A reaches zero |
//! | Hopf | Bogdanov–Takens (the curve ends) | ω: the pair's frequency reaches zero |
//! | Hopf | zero-Hopf | det A: a real eigenvalue crosses zero on the Hopf curve |

use nalgebra::{DVector, SMatrix};
use num_dual::HyperDual64;

use super::systems::{self, FoldSystem, HopfSystem, Plane};
use crate::continuation::arclength::{Node, Tracer};
use crate::continuation::branch::BranchStats;
use crate::continuation::family::Family;
use crate::continuation::{ContinuationError, ContinuationOptions};
use crate::dynamics::{Controls, Model};

/// Which bifurcation a curve continues.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(rename_all = "snake_case"))]
pub enum CurveKind {
    /// Folds (saddle-nodes) of steady spirals: F_x singular.
    Fold,
    /// Hopf points: a complex pair of the 8-state linearisation on the imaginary axis.
    Hopf,
}

impl CurveKind {
    pub fn label(self) -> &'static str {
        match self {
            CurveKind::Fold => "LP",
            CurveKind::Hopf => "H",
        }
    }
}

/// A codimension-two point on a curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(rename_all = "snake_case"))]
pub enum Codim2Kind {
    /// Two fold curves meet in a cusp: the fold's quadratic coefficient vanishes.
    Cusp,
    /// A double zero eigenvalue: the Hopf curve ends on the fold curve.
    BogdanovTakens,
    /// A real eigenvalue crosses zero on the Hopf curve (it crosses a fold curve).
    ZeroHopf,
}

impl Codim2Kind {
    /// The usual short labels (MatCont): CP, BT, ZH.
    pub fn label(self) -> &'static str {
        match self {
            Codim2Kind::Cusp => "CP",
            Codim2Kind::BogdanovTakens => "BT",
            Codim2Kind::ZeroHopf => "ZH",
        }
    }
}

/// One point of a curve.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvePoint {
    /// Scaled arclength from the seed (negative on the side traced backwards).
    pub arclength: f64,
    /// The first control (SI).
    pub first: f64,
    /// The second control (SI).
    pub second: f64,
    /// The steady spiral (θ, φ, ω3, V, α, β) at the bifurcation.
    pub x: [f64; 6],
    /// Hopf curves: the critical pair's angular frequency ω (rad/s).
    pub frequency: Option<f64>,
    pub corrector_iterations: usize,
    /// ‖residual of the extended system‖∞.
    pub residual: f64,
}

/// A located codimension-two point.
#[derive(Debug, Clone, PartialEq)]
pub struct Codim2Point {
    pub kind: Codim2Kind,
    /// Between curve points `after` and `after + 1`.
    pub after: usize,
    pub first: f64,
    pub second: f64,
    pub x: [f64; 6],
    pub frequency: Option<f64>,
    /// The test function at the located point (zero at the exact point).
    pub test: f64,
    pub locate_iterations: usize,
}

/// Why one side of a curve ended.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(tag = "reason", rename_all = "snake_case"))]
pub enum CurveEnd {
    /// The first control reached an end of its interval (the last point lies on it).
    FirstBound { value: f64 },
    /// The second control reached an end of its interval.
    SecondBound { value: f64 },
    /// The Hopf curve ended at a Bogdanov–Takens point on a fold curve (ω reached zero;
    /// the last point is that point).
    BogdanovTakens { first: f64, second: f64 },
    /// The curve came back to its seed.
    ClosedLoop,
    MaxPoints { points: usize },
    /// The corrector failed even at the smallest step.
    StepTooSmall { first: f64, second: f64, step: f64, why: String },
    /// The spirals on the curve left the model's physical region.
    Inadmissible { first: f64, second: f64, why: String },
}

impl CurveEnd {
    /// The curve was traced to where it was asked to go, or to its natural end.
    pub fn is_complete(&self) -> bool {
        matches!(self, CurveEnd::FirstBound { .. } | CurveEnd::SecondBound { .. } | CurveEnd::BogdanovTakens { .. } | CurveEnd::ClosedLoop)
    }
}

impl std::fmt::Display for CurveEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CurveEnd::FirstBound { .. } => f.write_str("reached the end of the first control's interval"),
            CurveEnd::SecondBound { .. } => f.write_str("reached the end of the second control's interval"),
            CurveEnd::BogdanovTakens { .. } => f.write_str("ended at a Bogdanov–Takens point"),
            CurveEnd::ClosedLoop => f.write_str("closed on itself"),
            CurveEnd::MaxPoints { points } => write!(f, "stopped at the limit of {points} points"),
            CurveEnd::StepTooSmall { step, why, .. } => write!(f, "stopped: the corrector failed at the smallest step {step:.1e} ({why})"),
            CurveEnd::Inadmissible { why, .. } => write!(f, "stopped: {why}"),
        }
    }
}

/// A traced fold or Hopf curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    pub kind: CurveKind,
    pub plane: Plane,
    /// Points in arclength order, through the seed.
    pub points: Vec<CurvePoint>,
    pub codim2: Vec<Codim2Point>,
    /// How the curve ended at its last point …
    pub end: CurveEnd,
    /// … and at its first point.
    pub start_end: CurveEnd,
    pub stats: BranchStats,
}

impl Curve {
    /// Line segments ((p, q), (p, q)) of the curve in the plane of the controls (SI).
    pub fn segments(&self) -> impl Iterator<Item = ((f64, f64), (f64, f64))> + '_ {
        self.points.windows(2).map(|w| ((w[0].first, w[0].second), (w[1].first, w[1].second)))
    }
}

/// The box of the two controls (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub first: (f64, f64),
    pub second: (f64, f64),
}

/// Where a curve starts: a fold or Hopf point of a one-parameter branch in the second
/// control at first = `first`.
#[derive(Debug, Clone, PartialEq)]
pub struct Seed {
    pub kind: CurveKind,
    pub first: f64,
    pub second: f64,
    pub x: [f64; 6],
}

/// The left and right null vectors of a square matrix (unit; the singular vectors of its
/// smallest singular value) and that singular value.
/// `None` for a matrix with a non-finite entry or an SVD that does not converge within
/// [`crate::numerics::newton::SVD_MAX_ITERATIONS`].
fn null_vectors<const N: usize>(a: &SMatrix<f64, N, N>) -> Option<([f64; N], [f64; N], f64)> {
    if !a.iter().all(|v| v.is_finite()) {
        return None;
    }
    let d = nalgebra::DMatrix::from_fn(N, N, |r, c| a[(r, c)]);
    let svd = nalgebra::linalg::SVD::try_new(d, true, true, 5.0 * f64::EPSILON, crate::numerics::newton::SVD_MAX_ITERATIONS)?;
    let (k, smin) = svd.singular_values.iter().enumerate().fold((0, f64::INFINITY), |(k, m), (i, s)| if *s < m { (i, *s) } else { (k, m) });
    let (u, vt) = (svd.u?, svd.v_t?);
    Some((std::array::from_fn(|i| u[(i, k)]), std::array::from_fn(|i| vt[(k, i)]), smin))
}

/// The fold's quadratic coefficient a = wᵀF_xx[v, v], signed by wᵀF_q (the cusp test).
pub(crate) fn cusp_test(model: &Model, fixed: &Controls, plane: Plane, x: &[f64; 6], p: f64, q: f64) -> f64 {
    let u = plane.controls(fixed, p, q);
    let (_, fx) = crate::numerics::newton::residual_and_jacobian(&crate::equilibrium::spiral::SpiralEquations { model, controls: u }, x);
    // a test that cannot be evaluated is NaN: no sign change is seen across it
    let Some((w, v, _)) = null_vectors(&fx) else { return f64::NAN };
    // F_xx[v, v]: the ε1ε2-part of F(x + (ε1 + ε2) v)
    let xh: [HyperDual64; 6] = std::array::from_fn(|i| HyperDual64::new(x[i], v[i], v[i], 0.0));
    let uh = plane.controls(fixed, HyperDual64::from(p), HyperDual64::from(q));
    let fxx = systems::spiral_residual(model, &xh, uh).map(|r| r.eps1eps2);
    // F_q: the ε-part of F at q + ε
    let uq = plane.controls(fixed, HyperDual64::from(p), HyperDual64::new(q, 1.0, 0.0, 0.0));
    let xq: [HyperDual64; 6] = x.map(HyperDual64::from);
    let fq = systems::spiral_residual(model, &xq, uq).map(|r| r.eps1);
    let wfq: f64 = w.iter().zip(&fq).map(|(a, b)| a * b).sum();
    let a: f64 = w.iter().zip(&fxx).map(|(a, b)| a * b).sum();
    a * wfq.signum()
}

/// tr adj A = Σᵢ det A with row and column i removed (the product of the other eigenvalues
/// when one is zero; the Bogdanov–Takens test on a fold curve).
fn trace_adjugate(a: &SMatrix<f64, 8, 8>) -> f64 {
    (0..8)
        .map(|i| {
            let m = nalgebra::DMatrix::from_fn(7, 7, |r, c| a[(r + (r >= i) as usize, c + (c >= i) as usize)]);
            m.determinant()
        })
        .sum()
}

/// What each kind of curve needs from its system: the codimension-two tests at a node and
/// how to read a node as a curve point.
trait CurveSystem<const N: usize>: Family<N> {
    const KIND: CurveKind;
    fn xq(&self, z: &[f64; N]) -> ([f64; 6], f64);
    fn frequency(&self, _z: &[f64; N]) -> Option<f64> {
        None
    }
    /// Codimension-two test functions at (z, p), in a fixed order.
    fn tests(&self, z: &[f64; N], p: f64) -> Vec<(Codim2Kind, f64)>;
}

impl CurveSystem<13> for FoldSystem {
    const KIND: CurveKind = CurveKind::Fold;
    fn xq(&self, z: &[f64; 13]) -> ([f64; 6], f64) {
        FoldSystem::split(z)
    }
    fn tests(&self, z: &[f64; 13], p: f64) -> Vec<(Codim2Kind, f64)> {
        let (x, q) = FoldSystem::split(z);
        let a = self.dynamics_jacobian(z, p);
        vec![(Codim2Kind::Cusp, cusp_test(&self.model, &self.fixed, self.plane, &x, p, q)), (Codim2Kind::BogdanovTakens, trace_adjugate(&a))]
    }
}

impl CurveSystem<24> for HopfSystem {
    const KIND: CurveKind = CurveKind::Hopf;
    fn xq(&self, z: &[f64; 24]) -> ([f64; 6], f64) {
        let (x, q, _) = HopfSystem::split(z);
        (x, q)
    }
    fn frequency(&self, z: &[f64; 24]) -> Option<f64> {
        Some(z[23])
    }
    fn tests(&self, z: &[f64; 24], p: f64) -> Vec<(Codim2Kind, f64)> {
        vec![(Codim2Kind::BogdanovTakens, z[23]), (Codim2Kind::ZeroHopf, self.dynamics_jacobian(z, p).determinant())]
    }
}

fn arr<const N: usize>(y: &DVector<f64>) -> [f64; N] {
    std::array::from_fn(|i| y[i])
}

/// Illinois regula falsi for the root of `g` on [0, h] along a's tangent (g(0) = ga and
/// g(h) = gb of opposite signs); each trial point corrected onto the curve.
fn locate<const N: usize, F: Family<N>>(tr: &mut Tracer<'_, N, F>, a: &Node<N>, h: f64, ga: f64, gb: f64, g: &dyn Fn(&Tracer<'_, N, F>, &Node<N>) -> f64) -> Result<(Node<N>, f64, f64, usize), ContinuationError> {
    let (mut s_lo, mut g_lo, mut s_hi, mut g_hi) = (0.0, ga, h, gb);
    let mut best: Option<(Node<N>, f64, f64, usize)> = None;
    let mut last_side = 0i8;
    for it in 1..=tr.opts.max_locate_iterations {
        let mut s = (s_lo * g_hi - s_hi * g_lo) / (g_hi - g_lo);
        if !(s > s_lo && s < s_hi) {
            s = 0.5 * (s_lo + s_hi);
        }
        let node = tr.node_at(a, s).map_err(|why| ContinuationError::Locate { parameter: tr.p(&a.y), why })?;
        let v = g(tr, &node);
        if best.as_ref().is_none_or(|b| v.abs() <= b.2.abs()) {
            best = Some((node, s, v, it));
        }
        if let Some(b) = best.as_mut() {
            b.3 = it;
        }
        if v == 0.0 {
            break;
        }
        if v.signum() == g_lo.signum() {
            s_lo = s;
            g_lo = v;
            if last_side == -1 {
                g_hi *= 0.5;
            }
            last_side = -1;
        } else {
            s_hi = s;
            g_hi = v;
            if last_side == 1 {
                g_lo *= 0.5;
            }
            last_side = 1;
        }
        if s_hi - s_lo <= tr.opts.locate_tolerance {
            break;
        }
    }
    best.ok_or_else(|| ContinuationError::Locate { parameter: tr.p(&a.y), why: "no locating iteration allowed".into() })
}

struct Half {
    points: Vec<CurvePoint>,
    codim2: Vec<Codim2Point>,
    end: CurveEnd,
}

fn point<const N: usize, S: CurveSystem<N>>(tr: &Tracer<'_, N, S>, node: &Node<N>, arclength: f64) -> CurvePoint {
    let z = arr::<N>(&node.y);
    let (x, q) = tr.family.xq(&z);
    CurvePoint { arclength, first: tr.p(&node.y), second: q, x, frequency: tr.family.frequency(&z), corrector_iterations: node.iterations, residual: node.residual }
}

/// One side of the curve from `start` along its tangent.
fn half<const N: usize, S: CurveSystem<N>>(tr: &mut Tracer<'_, N, S>, start: Node<N>, bounds: &Bounds) -> Result<Half, ContinuationError> {
    let opts = tr.opts;
    let scale = tr.scale;
    let (s_min, s_max) = (bounds.first.0 / scale, bounds.first.1 / scale);
    let (q_min, q_max) = bounds.second;
    let tests_at = |tr: &Tracer<'_, N, S>, n: &Node<N>| tr.family.tests(&arr::<N>(&n.y), tr.p(&n.y));
    let mut node = start;
    let mut points = vec![point(tr, &node, 0.0)];
    let mut tests = tests_at(tr, &node);
    let mut codim2 = Vec::new();
    let (start_y, start_t) = (node.y.clone(), node.t.clone());
    let mut h = opts.initial_step;
    let mut arclength = 0.0;
    let end = loop {
        if points.len() >= opts.max_points {
            break CurveEnd::MaxPoints { points: points.len() };
        }
        let next = match tr.step(&node, h) {
            Ok(n) => n,
            Err(why) => {
                tr.stats.rejected_steps += 1;
                if h <= opts.min_step {
                    let last = points.last().expect("the seed is a point");
                    break CurveEnd::StepTooSmall { first: last.first, second: last.second, step: h, why };
                }
                h = (h * 0.5).max(opts.min_step);
                continue;
            }
        };
        let zn = arr::<N>(&next.y);
        if let Err(why) = tr.family.admissible(&zn, tr.p(&next.y)) {
            let last = points.last().expect("the seed is a point");
            break CurveEnd::Inadmissible { first: last.first, second: last.second, why };
        }
        tr.stats.accepted_steps += 1;
        // leaving the box: end exactly on the bound crossed first along the step
        let (sn, qn) = (next.y[N], next.y[6]);
        let crossings = [
            (sn < s_min).then_some((N, s_min)),
            (sn > s_max).then_some((N, s_max)),
            (qn < q_min).then_some((6, q_min)),
            (qn > q_max).then_some((6, q_max)),
        ];
        let mut hit: Option<(Node<N>, f64, usize, f64)> = None;
        for (i, b) in crossings.into_iter().flatten() {
            let g = move |_: &Tracer<'_, N, S>, n: &Node<N>| n.y[i] - b;
            let (nb, hb, _, _) = locate(tr, &node, h, node.y[i] - b, next.y[i] - b, &g)?;
            if hit.as_ref().is_none_or(|x| hb < x.1) {
                hit = Some((nb, hb, i, b));
            }
        }
        let (next, step, bound) = match hit {
            Some((nb, hb, i, b)) => (nb, hb, Some((i, b))),
            None => (next, h, None),
        };
        // codimension-two points in (node, next]
        let new_tests = tests_at(tr, &next);
        let mut found: Vec<(Codim2Point, CurvePoint, f64)> = Vec::new();
        for (k, ((kind, ga), (_, gb))) in tests.iter().zip(&new_tests).enumerate() {
            if ga * gb < 0.0 {
                let g = move |tr: &Tracer<'_, N, S>, n: &Node<N>| tr.family.tests(&arr::<N>(&n.y), tr.p(&n.y))[k].1;
                let (nr, hr, v, iters) = locate(tr, &node, step, *ga, *gb, &g)?;
                let cp = point(tr, &nr, arclength + hr);
                let q = Codim2Point { kind: *kind, after: points.len() - 1, first: cp.first, second: cp.second, x: cp.x, frequency: cp.frequency, test: v, locate_iterations: iters };
                found.push((q, cp, hr));
            }
        }
        found.sort_by(|a, b| a.2.total_cmp(&b.2));
        // a Hopf curve ends where its frequency reaches zero (what lies beyond is dropped)
        let bt = found.iter().position(|(q, _, _)| S::KIND == CurveKind::Hopf && q.kind == Codim2Kind::BogdanovTakens);
        if let Some(i) = bt {
            found.truncate(i + 1);
            let (q, cp, _) = found.pop().expect("the Bogdanov–Takens point");
            codim2.extend(found.into_iter().map(|f| f.0));
            let end = CurveEnd::BogdanovTakens { first: cp.first, second: cp.second };
            codim2.push(q);
            points.push(cp);
            break end;
        }
        codim2.extend(found.into_iter().map(|f| f.0));
        let arc = arclength + step;
        // a bound met at the node itself (a seed on the box's edge) adds no second point there
        if bound.is_none() || step > 10.0 * opts.locate_tolerance {
            points.push(point(tr, &next, arc));
        }
        if let Some((i, b)) = bound {
            break if i == N { CurveEnd::FirstBound { value: b * scale } } else { CurveEnd::SecondBound { value: b } };
        }
        arclength = arc;
        tests = new_tests;
        if points.len() > 5 && (&next.y - &start_y).amax() < 0.5 * h && next.t.dot(&start_t) > 0.9 {
            break CurveEnd::ClosedLoop;
        }
        h = if next.iterations <= 2 { (h * 1.6).min(opts.max_step) } else if next.iterations >= 5 { (h * 0.6).max(opts.min_step) } else { h };
        node = next;
    };
    Ok(Half { points, codim2, end })
}

fn trace_both<const N: usize, S: CurveSystem<N>>(system: &S, plane: Plane, y0: DVector<f64>, bounds: &Bounds, opts: &ContinuationOptions) -> Result<Curve, ContinuationError> {
    opts.validate()?;
    let scale = opts.parameter_scale.unwrap_or(bounds.first.1 - bounds.first.0);
    let mut tr = Tracer { family: system, scale, opts, stats: BranchStats::default() };
    let p0 = y0[N] * scale;
    let mut e = DVector::zeros(N + 1);
    e[N] = 1.0;
    let (y, iterations, residual) = tr.correct(&y0, &e).map_err(|why| ContinuationError::Start { parameter: p0, why })?;
    system.admissible(&arr::<N>(&y), p0).map_err(|why| ContinuationError::Start { parameter: p0, why })?;
    let mut halves = Vec::new();
    for dir in [-1.0, 1.0] {
        let (t, det, fx) = tr.tangent(&y, &(&e * dir)).map_err(|why| ContinuationError::Start { parameter: p0, why })?;
        let node = Node { y: y.clone(), t, bordered_det: det, fx, residual, iterations };
        halves.push(half(&mut tr, node, bounds)?);
    }
    let fwd = halves.pop().expect("two halves");
    let back = halves.pop().expect("two halves");
    let n1 = back.points.len();
    let mut points: Vec<CurvePoint> = back.points.into_iter().skip(1).rev().map(|mut p| {
        p.arclength = -p.arclength;
        p
    }).collect();
    let mut codim2: Vec<Codim2Point> = back.codim2.into_iter().rev().map(|mut q| {
        q.after = n1 - 2 - q.after;
        q
    }).collect();
    let offset = points.len();
    points.extend(fwd.points);
    codim2.extend(fwd.codim2.into_iter().map(|mut q| {
        q.after += offset;
        q
    }));
    Ok(Curve { kind: S::KIND, plane, points, codim2, end: fwd.end, start_end: back.end, stats: tr.stats })
}

/// The fold curve through the fold `seed` (a fold of the branch in the second control at
/// first = seed.first).
pub fn fold_curve(model: &Model, fixed: &Controls, plane: Plane, seed: &Seed, bounds: &Bounds, opts: &ContinuationOptions) -> Result<Curve, ContinuationError> {
    let scale = opts.parameter_scale.unwrap_or(bounds.first.1 - bounds.first.0);
    let u = plane.controls(fixed, seed.first, seed.second);
    let (_, fx) = crate::numerics::newton::residual_and_jacobian(&crate::equilibrium::spiral::SpiralEquations { model, controls: u }, &seed.x);
    let (_, v, _) = null_vectors(&fx).ok_or_else(|| ContinuationError::Start { parameter: seed.first, why: "the null vector of F_x at the fold could not be computed (non-finite Jacobian or SVD not converged)".into() })?;
    let mut y = DVector::zeros(14);
    y.as_mut_slice()[..6].copy_from_slice(&seed.x);
    y[6] = seed.second;
    y.as_mut_slice()[7..13].copy_from_slice(&v);
    y[13] = seed.first / scale;
    let system = FoldSystem { model: model.clone(), fixed: *fixed, plane };
    trace_both(&system, plane, y, bounds, opts)
}

/// The Hopf curve through the Hopf point `seed`.
pub fn hopf_curve(model: &Model, fixed: &Controls, plane: Plane, seed: &Seed, bounds: &Bounds, opts: &ContinuationOptions) -> Result<Curve, ContinuationError> {
    let scale = opts.parameter_scale.unwrap_or(bounds.first.1 - bounds.first.0);
    let u = plane.controls(fixed, seed.first, seed.second);
    let a = systems::dynamics_jacobian(model, &seed.x, &u);
    let st = crate::stability::assess(&a).map_err(|source| ContinuationError::Stability { parameter: seed.first, source })?;
    // the critical pair: the complex eigenvalue nearest the imaginary axis
    let crit = st
        .eigenvalues
        .iter()
        .filter(|z| z.im > 0.0)
        .min_by(|x, y| x.re.abs().total_cmp(&y.re.abs()))
        .copied()
        .ok_or_else(|| ContinuationError::Start { parameter: seed.first, why: "no complex pair at the Hopf point".into() })?;
    let w = crit.im;
    // (v_r, v_i): the null space of [[A, ωI], [−ωI, A]] (A v = iω v in real form)
    let m = SMatrix::<f64, 16, 16>::from_fn(|r, c| {
        let (br, bc) = (r / 8, c / 8);
        let (i, j) = (r % 8, c % 8);
        match (br, bc) {
            (0, 0) | (1, 1) => a[(i, j)],
            (0, 1) if i == j => w,
            (1, 0) if i == j => -w,
            _ => 0.0,
        }
    });
    let (_, n, _) = null_vectors(&m).ok_or_else(|| ContinuationError::Start { parameter: seed.first, why: "the critical eigenvector at the Hopf point could not be computed (non-finite Jacobian or SVD not converged)".into() })?;
    let (mut vr, mut vi): ([f64; 8], [f64; 8]) = (std::array::from_fn(|i| n[i]), std::array::from_fn(|i| n[8 + i]));
    // rotate the phase so that ⟨v_r, v_i⟩ = 0, then take ℓ = v_r
    let dot = |a: &[f64; 8], b: &[f64; 8]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let ang = 0.5 * (2.0 * dot(&vr, &vi)).atan2(dot(&vr, &vr) - dot(&vi, &vi));
    let (s, c) = ang.sin_cos();
    let (r0, i0) = (vr, vi);
    for k in 0..8 {
        vr[k] = c * r0[k] + s * i0[k];
        vi[k] = -s * r0[k] + c * i0[k];
    }
    let norm = (dot(&vr, &vr) + dot(&vi, &vi)).sqrt();
    vr.iter_mut().chain(vi.iter_mut()).for_each(|v| *v /= norm);
    let nr = dot(&vr, &vr).sqrt();
    let phase = vr.map(|v| v / nr);
    let mut y = DVector::zeros(25);
    y.as_mut_slice()[..6].copy_from_slice(&seed.x);
    y[6] = seed.second;
    y.as_mut_slice()[7..15].copy_from_slice(&vr);
    y.as_mut_slice()[15..23].copy_from_slice(&vi);
    y[23] = w;
    y[24] = seed.first / scale;
    let system = HopfSystem { model: model.clone(), fixed: *fixed, plane, phase };
    trace_both(&system, plane, y, bounds, opts)
}

/// The curve of `seed`'s kind through it.
pub fn curve(model: &Model, fixed: &Controls, plane: Plane, seed: &Seed, bounds: &Bounds, opts: &ContinuationOptions) -> Result<Curve, ContinuationError> {
    match seed.kind {
        CurveKind::Fold => fold_curve(model, fixed, plane, seed, bounds, opts),
        CurveKind::Hopf => hopf_curve(model, fixed, plane, seed, bounds, opts),
    }
}
