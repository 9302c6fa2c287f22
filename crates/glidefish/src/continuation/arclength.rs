//! Pseudo-arclength continuation (Keller; Allgower & Georg, *Introduction to Numerical
//! Continuation Methods*, ch. 2 and 9) of F(x, p) = 0 in y = (x, σ), σ = p / p_scale.
//!
//! - Tangent: the unit null vector t of F_y = (F_x | F_p·p_scale), from the bordered system
//!   `[F_y; t_refᵀ] z = e_{N+1}`, so that t keeps the orientation of the previous tangent
//!   and passes through folds, where the parameter component t_σ changes sign.
//! - Predictor: y + h t. Corrector: Newton on `F(y) = 0, tᵀ(y − y_pred) = 0` with the
//!   bordered Jacobian `[F_y; tᵀ]` (exact by AD).
//! - Step length: grows after a corrector of at most two iterations, shrinks after five or
//!   more; a step is rejected (halved) when the corrector fails, the point lands far from its
//!   predictor, or the tangent turns by more than `max_turn`.

use nalgebra::{DMatrix, DVector, SMatrix};

use super::branch::{Branch, BranchEnd, BranchPoint, BranchStats};
use super::family::{Family, Parameter};
use super::special;
use super::{ContinuationError, ContinuationOptions};
use crate::stability::{self, Stability};

/// A corrected point with its tangent and the quantities the test functions need.
#[derive(Debug, Clone)]
pub(super) struct Node<const N: usize> {
    pub y: DVector<f64>,
    pub t: DVector<f64>,
    /// det of the bordered matrix `[F_y; tᵀ]` at (y, t) (branch-point test).
    pub bordered_det: f64,
    pub fx: SMatrix<f64, N, N>,
    pub residual: f64,
    pub iterations: usize,
}

/// The continuation problem: a family, its parameter scale and the options.
pub(super) struct Tracer<'a, const N: usize, F: Family<N>> {
    pub family: &'a F,
    pub scale: f64,
    pub opts: &'a ContinuationOptions,
    pub stats: BranchStats,
}

fn split<const N: usize>(y: &DVector<f64>) -> ([f64; N], f64) {
    let mut x = [0.0; N];
    x.copy_from_slice(&y.as_slice()[..N]);
    (x, y[N])
}

impl<'a, const N: usize, F: Family<N>> Tracer<'a, N, F> {
    pub fn p(&self, y: &DVector<f64>) -> f64 {
        y[N] * self.scale
    }

    /// `[F_x, F_p·scale; tᵀ]` and F at y.
    fn bordered(&self, y: &DVector<f64>, t: &DVector<f64>) -> (DMatrix<f64>, DVector<f64>, SMatrix<f64, N, N>) {
        let (x, s) = split::<N>(y);
        let lin = self.family.linearise(&x, s * self.scale);
        let mut b = DMatrix::zeros(N + 1, N + 1);
        for r in 0..N {
            for c in 0..N {
                b[(r, c)] = lin.fx[(r, c)];
            }
            b[(r, N)] = lin.fp[r] * self.scale;
        }
        for c in 0..=N {
            b[(N, c)] = t[c];
        }
        (b, DVector::from_iterator(N, lin.f.iter().copied()), lin.fx)
    }

    /// The unit tangent at y oriented along `reference`, and det of `[F_y; tᵀ]`.
    pub fn tangent(&self, y: &DVector<f64>, reference: &DVector<f64>) -> Result<(DVector<f64>, f64, SMatrix<f64, N, N>), String> {
        let (b, _, fx) = self.bordered(y, reference);
        let mut e = DVector::zeros(N + 1);
        e[N] = 1.0;
        let lu = b.lu();
        let z = lu.solve(&e).ok_or("the bordered Jacobian is singular (tangent)")?;
        let n = z.norm();
        if !(n.is_finite() && n > 0.0) {
            return Err("the tangent is not finite".into());
        }
        let t = z / n;
        let (b2, _, _) = self.bordered(y, &t);
        Ok((t, b2.determinant(), fx))
    }

    /// Newton on `F(y) = 0, nᵀ(y − y_pred) = 0` from `y_pred`, the plane normal `n`.
    pub fn correct(&mut self, y_pred: &DVector<f64>, n: &DVector<f64>) -> Result<(DVector<f64>, usize, f64), String> {
        let mut y = y_pred.clone();
        for it in 1..=self.opts.max_corrector_iterations {
            self.stats.corrector_iterations += 1;
            let (b, f, _) = self.bordered(&y, n);
            let mut rhs = DVector::zeros(N + 1);
            for r in 0..N {
                rhs[r] = f[r];
            }
            rhs[N] = n.dot(&(&y - y_pred));
            if !rhs.iter().all(|v| v.is_finite()) {
                return Err(format!("the residual became non-finite at iteration {it}"));
            }
            let dy = b.lu().solve(&rhs).ok_or_else(|| format!("the bordered Jacobian is singular at iteration {it}"))?;
            y -= &dy;
            let (mut x, s) = split::<N>(&y);
            self.family.normalise(&mut x);
            let res = self.family.residual(&x, s * self.scale).iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let step = dy.amax();
            if !res.is_finite() {
                return Err(format!("the residual became non-finite at iteration {it}"));
            }
            if res <= self.opts.tolerance && step <= self.opts.step_tolerance {
                // keep the representative continuous with the predictor: no wrapping here
                return Ok((y, it, res));
            }
        }
        Err(format!("the corrector did not converge in {} iterations", self.opts.max_corrector_iterations))
    }

    pub fn assess(&mut self, y: &DVector<f64>) -> Result<Stability, ContinuationError> {
        self.stats.eigen_evaluations += 1;
        let (x, s) = split::<N>(y);
        stability::assess(&self.family.dynamics_jacobian(&x, s * self.scale)).map_err(|source| ContinuationError::Stability { parameter: s * self.scale, source })
    }

    pub fn point(&mut self, node: &Node<N>, arclength: f64) -> Result<BranchPoint, ContinuationError> {
        let stability = self.assess(&node.y)?;
        let (x, s) = split::<N>(&node.y);
        let mut xn = x;
        self.family.normalise(&mut xn);
        let unstable = stability.eigenvalues.iter().filter(|z| z.re > 0.0).count();
        Ok(BranchPoint {
            arclength,
            parameter: s * self.scale,
            x: xn.to_vec(),
            tangent_parameter: node.t[N],
            stability,
            unstable_eigenvalues: unstable,
            corrector_iterations: node.iterations,
            residual: node.residual,
        })
    }

    /// One predictor–corrector step of length `h` from `a`, accepted only when the tangent
    /// turns by at most `max_turn` and the corrected point lies within h/2 of its predictor.
    pub fn step(&mut self, a: &Node<N>, h: f64) -> Result<Node<N>, String> {
        let n = self.node_at(a, h)?;
        let turn = n.t.dot(&a.t).clamp(-1.0, 1.0).acos();
        let drift = (&n.y - (&a.y + &a.t * h)).amax();
        if turn > self.opts.max_turn {
            Err(format!("the tangent turned by {:.1}° in one step", turn.to_degrees()))
        } else if drift > 0.5 * h.max(self.opts.min_step) {
            Err(format!("the corrector moved {drift:.2e} from its predictor (step {h:.2e})"))
        } else {
            Ok(n)
        }
    }

    /// The node at arclength `h` from `a` along a's tangent, corrected in the plane through
    /// the predictor orthogonal to that tangent.
    pub fn node_at(&mut self, a: &Node<N>, h: f64) -> Result<Node<N>, String> {
        let pred = &a.y + &a.t * h;
        let (y, iterations, residual) = self.correct(&pred, &a.t)?;
        let (t, det, fx) = self.tangent(&y, &a.t)?;
        Ok(Node { y, t, bordered_det: det, fx, residual, iterations })
    }
}

/// Trace the branch of `family` through `start` (x, p: a solved or nearly solved point),
/// in the direction of increasing parameter when `direction > 0`, until the parameter leaves
/// `[p_min, p_max]` or another end ([`BranchEnd`]).
pub fn trace<const N: usize, F: Family<N>>(
    family: &F,
    parameter: Parameter,
    start: ([f64; N], f64),
    range: (f64, f64),
    direction: f64,
    opts: &ContinuationOptions,
) -> Result<Branch, ContinuationError> {
    opts.validate()?;
    let (p_min, p_max) = range;
    if !(p_min.is_finite() && p_max.is_finite() && p_min < p_max) {
        return Err(ContinuationError::InvalidRequest(format!("the parameter interval [{p_min}, {p_max}] must be finite with its low end below its high end")));
    }
    let (x0, p0) = start;
    if !(p0 >= p_min && p0 <= p_max && x0.iter().all(|v| v.is_finite())) {
        return Err(ContinuationError::InvalidRequest(format!("the start (parameter {p0}) must be finite and lie in [{p_min}, {p_max}]")));
    }
    let scale = opts.parameter_scale.unwrap_or(p_max - p_min);
    let mut tr = Tracer { family, scale, opts, stats: BranchStats::default() };

    // polish the start at fixed parameter: the plane σ = σ0
    let mut y0 = DVector::zeros(N + 1);
    y0.as_mut_slice()[..N].copy_from_slice(&x0);
    y0[N] = p0 / scale;
    let mut e = DVector::zeros(N + 1);
    e[N] = 1.0;
    let (y, iterations, residual) = tr.correct(&y0, &e).map_err(|why| ContinuationError::Start { parameter: p0, why })?;
    let (mut xs, s0) = split::<N>(&y);
    family.normalise(&mut xs);
    family.admissible(&xs, p0).map_err(|why| ContinuationError::Start { parameter: p0, why })?;
    let mut y = y;
    y.as_mut_slice()[..N].copy_from_slice(&xs);
    y[N] = s0;
    let dir = if direction < 0.0 { -1.0 } else { 1.0 };
    let (t, det, fx) = tr.tangent(&y, &(&e * dir)).map_err(|why| ContinuationError::Start { parameter: p0, why })?;
    let mut node = Node { y, t, bordered_det: det, fx, residual, iterations };
    let first = tr.point(&node, 0.0)?;
    let mut points = vec![first];
    let mut special = Vec::new();
    let (s_min, s_max) = (p_min / scale, p_max / scale);
    let (start_y, start_t) = (node.y.clone(), node.t.clone());
    let mut h = opts.initial_step;
    let mut arclength = 0.0;

    let end = loop {
        if points.len() >= opts.max_points {
            break BranchEnd::MaxPoints { points: points.len() };
        }
        let next = match tr.step(&node, h) {
            Ok(n) => n,
            Err(why) => {
                tr.stats.rejected_steps += 1;
                if h <= opts.min_step {
                    break BranchEnd::StepTooSmall { parameter: tr.p(&node.y), step: h, why };
                }
                h = (h * 0.5).max(opts.min_step);
                continue;
            }
        };
        let (xn, sn) = split::<N>(&next.y);
        let mut xw = xn;
        family.normalise(&mut xw);
        if let Err(why) = family.admissible(&xw, sn * scale) {
            break BranchEnd::Inadmissible { parameter: tr.p(&node.y), why };
        }
        tr.stats.accepted_steps += 1;
        // leaving the interval: end exactly on the bound
        if sn < s_min || sn > s_max {
            let bound = if sn < s_min { s_min } else { s_max };
            let located = special::locate_bound(&mut tr, &node, h, bound)?;
            let p_last = points.last().cloned();
            let (nb, hb) = located;
            let bp = tr.point(&nb, arclength + hb)?;
            if let Some(a) = p_last {
                special.extend(special::detect(&mut tr, &node, &a, &nb, &bp, hb, points.len() - 1)?);
            }
            points.push(bp);
            break BranchEnd::ParameterBound { value: bound * scale };
        }
        let arc = arclength + h;
        let bp = tr.point(&next, arc)?;
        let a = points.last().expect("the start is a point").clone();
        special.extend(special::detect(&mut tr, &node, &a, &next, &bp, h, points.len() - 1)?);
        points.push(bp);
        arclength = arc;
        // a closed curve: back at the start, heading the same way
        if points.len() > 5 && (&next.y - &start_y).amax() < 0.5 * h && next.t.dot(&start_t) > 0.9 {
            break BranchEnd::ClosedLoop;
        }
        h = if next.iterations <= 2 { (h * 1.6).min(opts.max_step) } else if next.iterations >= 5 { (h * 0.6).max(opts.min_step) } else { h };
        node = next;
    };
    Ok(Branch { parameter, parameter_scale: scale, points, special, end, start_end: None, stats: tr.stats })
}
