//! Special points between two consecutive branch points: detected by a sign change of a
//! test function, located by the Illinois variant of regula falsi along the arclength (each
//! trial point corrected back onto the branch), and checked independently.
//!
//! | kind | test function | check at the located point |
//! |---|---|---|
//! | fold | t_σ, the tangent's parameter component | smallest \|eigenvalue\| of F_x over the largest |
//! | branch point | det [F_y; tᵀ] | the 8-state eigenvalue nearest zero |
//! | Hopf | Re λ of the complex pair that crosses (tracked by continuity) | Re λ and Im λ (the frequency) |
//! | real crossing | det A (A the 8-state linearisation) | the real eigenvalue nearest zero |
//!
//! A fold is also a zero eigenvalue of A (a saddle-node of steady motions): a real crossing
//! in the same interval as a fold is the fold and is not reported twice.

use nalgebra::{Complex, DVector};

use super::arclength::{Node, Tracer};
use super::branch::{BranchPoint, SpecialCheck, SpecialKind, SpecialPoint};
use super::family::Family;
use super::ContinuationError;
use crate::stability;

/// The located root of a test function: the node and its arclength from the interval start.
struct Root<const N: usize> {
    node: Node<N>,
    s: f64,
    iterations: usize,
    /// The tracked eigenvalue at the root (Hopf).
    tracked: Option<Complex<f64>>,
}

enum Test {
    Fold,
    Branch,
    RealCrossing,
    Hopf(Complex<f64>),
    Bound(f64),
}

fn nearest(ev: &[Complex<f64>], to: Complex<f64>) -> Complex<f64> {
    *ev.iter()
        .filter(|z| z.im >= 0.0)
        .min_by(|a, b| (*a - to).norm().partial_cmp(&(*b - to).norm()).unwrap_or(std::cmp::Ordering::Equal))
        .unwrap_or(&to)
}

impl<const N: usize, F: Family<N>> Tracer<'_, N, F> {
    fn dynamics_det(&self, y: &DVector<f64>) -> f64 {
        let mut x = [0.0; N];
        x.copy_from_slice(&y.as_slice()[..N]);
        self.family.dynamics_jacobian(&x, self.p(y)).determinant()
    }

    /// Evaluate a test at a node; the Hopf test returns the tracked eigenvalue too.
    fn evaluate(&mut self, test: &Test, node: &Node<N>) -> Result<(f64, Option<Complex<f64>>), ContinuationError> {
        Ok(match test {
            Test::Fold => (node.t[N], None),
            Test::Branch => (node.bordered_det, None),
            Test::RealCrossing => (self.dynamics_det(&node.y), None),
            Test::Bound(b) => (node.y[N] - b, None),
            // tracked eigenvalue: evaluated in `locate`, which keeps the tracking state
            Test::Hopf(z) => (z.re, Some(*z)),
        })
    }

    /// Illinois regula falsi for the root of `test` on [0, h] along a's tangent, with
    /// g(0) = ga and g(h) = gb of opposite signs.
    fn locate(&mut self, a: &Node<N>, b: &Node<N>, h: f64, test: Test, ga: f64, gb: f64) -> Result<Root<N>, ContinuationError> {
        let (mut s_lo, mut g_lo, mut s_hi, mut g_hi) = (0.0, ga, h, gb);
        let mut tracked = match test {
            Test::Hopf(z) => Some(z),
            _ => None,
        };
        let mut best = Root { node: b.clone(), s: h, iterations: 0, tracked };
        let mut best_g = gb.abs();
        let mut last_side = 0i8;
        let s_tol = self.opts.locate_tolerance;
        for it in 1..=self.opts.max_locate_iterations {
            let mut s = (s_lo * g_hi - s_hi * g_lo) / (g_hi - g_lo);
            if !(s > s_lo && s < s_hi) {
                s = 0.5 * (s_lo + s_hi);
            }
            let node = self.node_at(a, s).map_err(|why| ContinuationError::Locate { parameter: self.p(&a.y), why })?;
            let g = match test {
                Test::Hopf(_) => {
                    let st = self.assess(&node.y)?;
                    let z = nearest(&st.eigenvalues, tracked.expect("Hopf test tracks an eigenvalue"));
                    tracked = Some(z);
                    z.re
                }
                _ => self.evaluate(&test, &node)?.0,
            };
            if g.abs() <= best_g {
                best_g = g.abs();
                best = Root { node: node.clone(), s, iterations: it, tracked };
            }
            if g == 0.0 {
                break;
            }
            if g.signum() == g_lo.signum() {
                s_lo = s;
                g_lo = g;
                if last_side == -1 {
                    g_hi *= 0.5;
                }
                last_side = -1;
            } else {
                s_hi = s;
                g_hi = g;
                if last_side == 1 {
                    g_lo *= 0.5;
                }
                last_side = 1;
            }
            best.iterations = it;
            // the state moves by about s_hi − s_lo (scaled), the parameter by at most that
            if s_hi - s_lo <= s_tol {
                break;
            }
        }
        Ok(best)
    }

    fn special(&mut self, kind: SpecialKind, root: Root<N>, after: usize, arclength0: f64) -> Result<SpecialPoint, ContinuationError> {
        let stability = self.assess(&root.node.y)?;
        let check = match kind {
            SpecialKind::Fold => {
                let ev = stability::assess(&root.node.fx).map_err(|source| ContinuationError::Stability { parameter: self.p(&root.node.y), source })?.eigenvalues;
                let smallest = *ev.iter().min_by(|a, b| a.norm().partial_cmp(&b.norm()).unwrap_or(std::cmp::Ordering::Equal)).expect("N ≥ 1");
                let largest = ev.iter().map(|z| z.norm()).fold(0.0, f64::max);
                SpecialCheck::Fold { smallest_eigenvalue: smallest, relative: smallest.norm() / largest }
            }
            SpecialKind::Hopf => {
                let z = nearest(&stability.eigenvalues, root.tracked.expect("Hopf root tracks its eigenvalue"));
                SpecialCheck::Hopf { real_part: z.re, frequency: z.im }
            }
            SpecialKind::BranchPoint | SpecialKind::RealCrossing => {
                let z = stability.eigenvalues.iter().filter(|z| z.im == 0.0).map(|z| z.re).min_by(|a, b| a.abs().partial_cmp(&b.abs()).unwrap_or(std::cmp::Ordering::Equal)).unwrap_or(f64::NAN);
                SpecialCheck::ZeroEigenvalue { eigenvalue: z }
            }
        };
        let mut x = [0.0; N];
        x.copy_from_slice(&root.node.y.as_slice()[..N]);
        self.family.normalise(&mut x);
        Ok(SpecialPoint { kind, after, arclength: arclength0 + root.s, parameter: self.p(&root.node.y), x: x.to_vec(), stability, check, locate_iterations: root.iterations })
    }
}

/// The special points between consecutive branch points `pa` (node `a`, index `after`)
/// and `pb` (node `b`, arclength `h` further), in arclength order.
pub(super) fn detect<const N: usize, F: Family<N>>(
    tr: &mut Tracer<'_, N, F>,
    a: &Node<N>,
    pa: &BranchPoint,
    b: &Node<N>,
    pb: &BranchPoint,
    h: f64,
    after: usize,
) -> Result<Vec<SpecialPoint>, ContinuationError> {
    let mut out = Vec::new();
    let s0 = pa.arclength;
    let fold = a.t[N] * b.t[N] < 0.0;
    if fold {
        let r = tr.locate(a, b, h, Test::Fold, a.t[N], b.t[N])?;
        out.push(tr.special(SpecialKind::Fold, r, after, s0)?);
    } else if a.bordered_det * b.bordered_det < 0.0 {
        let r = tr.locate(a, b, h, Test::Branch, a.bordered_det, b.bordered_det)?;
        out.push(tr.special(SpecialKind::BranchPoint, r, after, s0)?);
    } else {
        let (da, db) = (tr.dynamics_det(&a.y), tr.dynamics_det(&b.y));
        if da * db < 0.0 {
            let r = tr.locate(a, b, h, Test::RealCrossing, da, db)?;
            out.push(tr.special(SpecialKind::RealCrossing, r, after, s0)?);
        }
    }
    // complex pairs whose real part changes sign, matched by nearest neighbour
    let scale = pa.stability.eigenvalues.iter().map(|z| z.norm()).fold(0.0, f64::max).max(1e-300);
    let complex_tol = 1e-9 * scale;
    let mut used = vec![false; pb.stability.eigenvalues.len()];
    for za in pa.stability.eigenvalues.iter().filter(|z| z.im > complex_tol) {
        let Some((j, zb)) = pb
            .stability
            .eigenvalues
            .iter()
            .enumerate()
            .filter(|(j, z)| z.im >= 0.0 && !used[*j])
            .min_by(|(_, x), (_, y)| (**x - za).norm().partial_cmp(&(**y - za).norm()).unwrap_or(std::cmp::Ordering::Equal))
        else {
            continue;
        };
        used[j] = true;
        if za.re * zb.re < 0.0 && zb.im > complex_tol {
            let r = tr.locate(a, b, h, Test::Hopf(*za), za.re, zb.re)?;
            out.push(tr.special(SpecialKind::Hopf, r, after, s0)?);
        }
    }
    out.sort_by(|x, y| x.arclength.partial_cmp(&y.arclength).unwrap_or(std::cmp::Ordering::Equal));
    Ok(out)
}

/// The node where σ reaches `bound` between a and b (b lies beyond it), and its arclength
/// from a.
pub(super) fn locate_bound<const N: usize, F: Family<N>>(tr: &mut Tracer<'_, N, F>, a: &Node<N>, h: f64, bound: f64) -> Result<(Node<N>, f64), ContinuationError> {
    let b = tr.node_at(a, h).map_err(|why| ContinuationError::Locate { parameter: tr.p(&a.y), why })?;
    let (ga, gb) = (a.y[N] - bound, b.y[N] - bound);
    if ga == 0.0 {
        return Ok((a.clone(), 0.0));
    }
    let r = tr.locate(a, &b, h, Test::Bound(bound), ga, gb)?;
    // land exactly on the bound: one more correction in the plane σ = bound
    let mut e = DVector::zeros(N + 1);
    e[N] = 1.0;
    let mut pred = r.node.y.clone();
    pred[N] = bound;
    let (y, iterations, residual) = tr.correct(&pred, &e).map_err(|why| ContinuationError::Locate { parameter: bound * tr.scale, why })?;
    let (t, det, fx) = tr.tangent(&y, &r.node.t).map_err(|why| ContinuationError::Locate { parameter: bound * tr.scale, why })?;
    Ok((Node { y, t, bordered_det: det, fx, residual, iterations }, r.s))
}
