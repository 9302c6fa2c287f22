//! Newton's method with exact (AD) Jacobians, optional damping, and full diagnostics.
//!
//! A [`System`] gives the residual generically over the scalar, so the Jacobian comes from
//! forward-mode automatic differentiation. [`solve`] returns a [`NewtonReport`] (solution,
//! iterations, residual norm, Jacobian condition number) or a [`NewtonError`] that says
//! which limit was hit and where the iteration stopped. Never a silent wrong number.

use nalgebra::{SMatrix, SVector};
use num_dual::{jacobian, DualSVec64};

use crate::scalar::Scalar;

/// A square nonlinear system f(x) = 0 in N unknowns.
pub trait System<const N: usize> {
    /// The residual, for any scalar (f64 or dual numbers).
    fn residual<T: Scalar>(&self, x: &[T; N]) -> [T; N];
    /// Map an iterate to its canonical representative (e.g. wrap angles); default: none.
    fn normalise(&self, _x: &mut [f64; N]) {}
}

/// How to take steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Damping {
    /// The plain Newton step, always λ = 1 (as in the dissertation, eq 5.16).
    None,
    /// Backtracking line search on ½‖f‖² (Armijo condition), λ halved down to 2⁻¹⁰.
    LineSearch,
    /// Powell's dogleg trust region with Jacobian column scaling (the method of MINPACK's
    /// `hybrj`, which MATLAB's and scipy's `fsolve` use). The default: it walks around the
    /// local minima of ‖f‖ where a line search stalls.
    TrustRegion,
}

/// Settings of a Newton solve. [`solve`] refuses options outside the documented bounds
/// ([`NewtonOptions::validate`]) with [`NewtonError::InvalidOptions`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Most iterations: 1 to [`MAX_ITERATIONS`].
    pub max_iterations: usize,
    /// Converged when ‖f‖∞ ≤ this (in the residual's units): [`MIN_TOLERANCE`] to
    /// [`MAX_TOLERANCE`]. A looser tolerance would call the initial guess a solution.
    pub residual_tolerance: f64,
    pub damping: Damping,
    /// A Jacobian whose estimated condition number exceeds this is treated as singular:
    /// 1 to [`MAX_CONDITION`].
    pub max_condition: f64,
    /// Trust region only: this many accepted steps in a row, each reducing ‖f‖² by less than
    /// 10 % of itself, end the solve as [`NewtonError::NoProgress`] (MINPACK `hybrj`'s
    /// progress test, which uses 5); 0 turns the test off. Default 20.
    pub max_slow_steps: usize,
    /// Trust region only: when the dogleg fails, try the line search from the same start
    /// (the error returned, if that fails too, is the dogleg's). Default on.
    pub line_search_fallback: bool,
}

/// The most Newton iterations a solve may be given.
pub const MAX_ITERATIONS: usize = 10_000;
/// The tightest residual tolerance (below it the residual's rounding floor is never reached).
pub const MIN_TOLERANCE: f64 = 1e-15;
/// The loosest residual tolerance (residuals are accelerations, m/s² and rad/s²).
pub const MAX_TOLERANCE: f64 = 1e-3;
/// The largest `max_condition` (beyond 1/ε the Jacobian's solve carries no digits).
pub const MAX_CONDITION: f64 = 1e16;
/// Iteration cap of the singular value decomposition in [`condition_number`]: nalgebra's
/// implicit QR loops for ever on matrices it cannot reduce, so every decomposition is capped.
pub const SVD_MAX_ITERATIONS: usize = 1_000;

impl NewtonOptions {
    /// The options inside their documented bounds, or which one is not.
    pub fn validate(&self) -> Result<(), NewtonError> {
        let bad = |field: &'static str, value: f64, allowed: String| Err(NewtonError::InvalidOptions { field, value, allowed });
        if !(1..=MAX_ITERATIONS).contains(&self.max_iterations) {
            return bad("max_iterations", self.max_iterations as f64, format!("1 to {MAX_ITERATIONS}"));
        }
        if !(self.residual_tolerance >= MIN_TOLERANCE && self.residual_tolerance <= MAX_TOLERANCE) {
            return bad("residual_tolerance", self.residual_tolerance, format!("{MIN_TOLERANCE:e} to {MAX_TOLERANCE:e}"));
        }
        if !(self.max_condition >= 1.0 && self.max_condition <= MAX_CONDITION) {
            return bad("max_condition", self.max_condition, format!("1 to {MAX_CONDITION:e}"));
        }
        Ok(())
    }
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions { max_iterations: 100, residual_tolerance: 1e-11, damping: Damping::TrustRegion, max_condition: 1e13, max_slow_steps: 20, line_search_fallback: true }
    }
}

/// A converged solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonReport<const N: usize> {
    pub x: [f64; N],
    pub iterations: usize,
    /// ‖f(x)‖∞ at the solution.
    pub residual_norm: f64,
    /// 2-norm condition number of the Jacobian at the solution (from its singular values).
    pub jacobian_condition: f64,
    /// Number of steps the line search shortened.
    pub damped_steps: usize,
    /// The trust region failed and the line search from the same start converged
    /// ([`NewtonOptions::line_search_fallback`]).
    pub fell_back_to_line_search: bool,
}

/// A failed solve, with where it stopped ([`NewtonError::last_iterate`]; not in the message, which
/// does not know the unknowns' names: the caller that does labels them, e.g.
/// [`crate::equilibrium::EquilibriumError`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NewtonError {
    #[error("Newton did not converge in {iterations} iterations: residual ‖f‖∞ = {residual_norm:.3e}")]
    MaxIterations { iterations: usize, residual_norm: f64, x: Vec<f64> },
    #[error("singular Jacobian at iteration {iteration} (condition ≈ {condition:.3e})")]
    SingularJacobian { iteration: usize, condition: f64, x: Vec<f64> },
    #[error("line search failed at iteration {iteration}: no step along the Newton direction reduces ‖f‖ (= {residual_norm:.3e})")]
    LineSearchFailed { iteration: usize, residual_norm: f64, x: Vec<f64> },
    /// The residual or its Jacobian left the finite numbers (checked before any
    /// decomposition of the Jacobian).
    #[error("non-finite residual or Jacobian at iteration {iteration}")]
    NonFinite { iteration: usize, x: Vec<f64> },
    #[error("trust region collapsed at iteration {iteration} (radius {radius:.3e}): stuck at a local minimum of ‖f‖ = {residual_norm:.3e}")]
    TrustRegionCollapsed { iteration: usize, radius: f64, residual_norm: f64, x: Vec<f64> },
    /// MINPACK `hybrj`'s progress test (its `info = 4`): the last steps each reduced
    /// ‖f‖² by less than a fraction of itself, so the iteration is creeping along a valley of
    /// ‖f‖ towards a minimum that is not a root.
    #[error("no progress at iteration {iteration}: {steps} steps in a row each reduced ‖f‖² by less than {min_reduction}, stuck near a local minimum of ‖f‖ = {residual_norm:.3e}")]
    NoProgress { iteration: usize, steps: usize, min_reduction: f64, residual_norm: f64, x: Vec<f64> },
    /// An option lies outside its documented bound ([`NewtonOptions::validate`]).
    #[error("invalid Newton option {field} = {value:e}: allowed from {allowed}")]
    InvalidOptions { field: &'static str, value: f64, allowed: String },
}

impl NewtonError {
    /// The iterate where the solve stopped (empty for [`NewtonError::InvalidOptions`]: no
    /// iteration ran).
    pub fn last_iterate(&self) -> &[f64] {
        match self {
            NewtonError::InvalidOptions { .. } => &[],
            NewtonError::MaxIterations { x, .. }
            | NewtonError::SingularJacobian { x, .. }
            | NewtonError::LineSearchFailed { x, .. }
            | NewtonError::NonFinite { x, .. }
            | NewtonError::TrustRegionCollapsed { x, .. }
            | NewtonError::NoProgress { x, .. } => x,
        }
    }
}

/// Residual and exact Jacobian at x.
pub fn residual_and_jacobian<const N: usize, S: System<N>>(s: &S, x: &[f64; N]) -> ([f64; N], SMatrix<f64, N, N>) {
    let (f, j) = jacobian(
        |xd: SVector<DualSVec64<N>, N>| {
            let a: [DualSVec64<N>; N] = xd.into();
            SVector::from(s.residual(&a))
        },
        &SVector::from(*x),
    );
    (f.into(), j)
}

fn inf_norm<const N: usize>(f: &[f64; N]) -> f64 {
    f.iter().fold(0.0, |m, v| if v.is_nan() { f64::NAN } else { m.max(v.abs()) })
}

fn half_sq<const N: usize>(f: &[f64; N]) -> f64 {
    0.5 * f.iter().map(|v| v * v).sum::<f64>()
}

/// Solve `a x = b` by LU with partial pivoting on the stack; `None` if a pivot vanishes.
pub fn lu_solve<const N: usize>(a: &SMatrix<f64, N, N>, b: &SVector<f64, N>) -> Option<SVector<f64, N>> {
    let mut m = *a;
    let mut x = *b;
    let scale = m.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    if !(scale > 0.0) || !scale.is_finite() {
        return None;
    }
    for col in 0..N {
        let mut p = col;
        for r in col + 1..N {
            if m[(r, col)].abs() > m[(p, col)].abs() {
                p = r;
            }
        }
        if m[(p, col)].abs() <= 1e-300_f64.max(scale * f64::EPSILON * 1e-3) {
            return None;
        }
        if p != col {
            m.swap_rows(p, col);
            x.swap_rows(p, col);
        }
        let piv = m[(col, col)];
        for r in col + 1..N {
            let f = m[(r, col)] / piv;
            if f != 0.0 {
                for cc in col..N {
                    m[(r, cc)] -= f * m[(col, cc)];
                }
                x[r] -= f * x[col];
            }
        }
    }
    for r in (0..N).rev() {
        let mut s = x[r];
        for cc in r + 1..N {
            s -= m[(r, cc)] * x[cc];
        }
        x[r] = s / m[(r, r)];
    }
    Some(x)
}

/// Condition number of a square matrix from its singular values; infinite (singular) for a
/// zero matrix, for a matrix with a non-finite entry, when the SVD does not converge in
/// [`SVD_MAX_ITERATIONS`], and whenever the ratio is not a finite number. A matrix whose
/// largest entry lies beyond 1e±150 is scaled by a power of two first (exact; the
/// condition number does not change).
pub fn condition_number<const N: usize>(j: &SMatrix<f64, N, N>) -> f64 {
    let scale = j.iter().fold(0.0f64, |m, v| if v.is_finite() { m.max(v.abs()) } else { f64::NAN });
    if !(scale > 0.0 && scale.is_finite()) {
        return f64::INFINITY;
    }
    // far from 1, scale by a power of two (exact): nalgebra's 2×2 and 3×3 SVDs do not
    // scale, and squares of entries near the overflow limit overflow (ε·5 is nalgebra's
    // default threshold)
    let s = if (1e-150..=1e150).contains(&scale) { 1.0 } else { 2f64.powi((scale.log2().round() as i32).clamp(-1022, 1023)) };
    let d = nalgebra::DMatrix::from_fn(N, N, |r, c| j[(r, c)] / s);
    let Some(svd) = nalgebra::linalg::SVD::try_new_unordered(d, false, false, 5.0 * f64::EPSILON, SVD_MAX_ITERATIONS) else {
        return f64::INFINITY;
    };
    let sv = svd.singular_values;
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for s in sv.iter() {
        lo = lo.min(*s);
        hi = hi.max(*s);
    }
    let c = hi / lo;
    if lo == 0.0 || !c.is_finite() {
        f64::INFINITY
    } else {
        c
    }
}

fn norm2<const N: usize>(v: &SVector<f64, N>) -> f64 {
    v.norm()
}

/// The stopping tests of both solvers at iteration `it`, in this order: a non-finite
/// residual; convergence (‖f‖∞ ≤ tolerance), then refused if the Jacobian is too
/// ill-conditioned; the iteration limit. `Some` when the iteration ends here.
fn stopping_tests<const N: usize>(o: &NewtonOptions, it: usize, x: &[f64; N], f: &[f64; N], j: &SMatrix<f64, N, N>, damped: usize) -> Option<Result<NewtonReport<N>, NewtonError>> {
    let fnorm = inf_norm(f);
    if !fnorm.is_finite() || !j.iter().all(|v| v.is_finite()) {
        return Some(Err(NewtonError::NonFinite { iteration: it, x: x.to_vec() }));
    }
    if fnorm <= o.residual_tolerance {
        let cond = condition_number(j);
        if cond > o.max_condition {
            return Some(Err(NewtonError::SingularJacobian { iteration: it, condition: cond, x: x.to_vec() }));
        }
        return Some(Ok(NewtonReport { x: *x, iterations: it, residual_norm: fnorm, jacobian_condition: cond, damped_steps: damped, fell_back_to_line_search: false }));
    }
    if it == o.max_iterations {
        return Some(Err(NewtonError::MaxIterations { iterations: it, residual_norm: fnorm, x: x.to_vec() }));
    }
    None
}

/// Solve f(x) = 0 from x0. The options are checked first ([`NewtonOptions::validate`]), and
/// a non-finite start is [`NewtonError::NonFinite`] at iteration 0.
pub fn solve<const N: usize, S: System<N>>(s: &S, x0: [f64; N], o: &NewtonOptions) -> Result<NewtonReport<N>, NewtonError> {
    o.validate()?;
    if !x0.iter().all(|v| v.is_finite()) {
        return Err(NewtonError::NonFinite { iteration: 0, x: x0.to_vec() });
    }
    if o.damping == Damping::TrustRegion {
        return match solve_dogleg(s, x0, o) {
            // Neither method dominates: on a 89,318-point spiral sweep of the miniature glider
            // (m0 5–40 g, r_p1 0.1–0.9 cm, tail 5–60°) the dogleg converges at 138 points where
            // the line search fails, and the line search at 410 where the dogleg fails.
            Err(e) if o.line_search_fallback => {
                let ls = NewtonOptions { damping: Damping::LineSearch, ..*o };
                solve(s, x0, &ls).map(|r| NewtonReport { fell_back_to_line_search: true, ..r }).map_err(|_| e)
            }
            r => r,
        };
    }
    let mut x = x0;
    s.normalise(&mut x);
    let mut damped = 0;
    for it in 0..=o.max_iterations {
        let (f, j) = residual_and_jacobian(s, &x);
        if let Some(end) = stopping_tests(o, it, &x, &f, &j, damped) {
            return end;
        }
        let fnorm = inf_norm(&f);
        let rhs = -SVector::from(f);
        let dx = match lu_solve(&j, &rhs) {
            Some(d) if d.iter().all(|v| v.is_finite()) => d,
            _ => {
                return Err(NewtonError::SingularJacobian { iteration: it, condition: condition_number(&j), x: x.to_vec() })
            }
        };
        match o.damping {
            Damping::None => {
                for i in 0..N {
                    x[i] += dx[i];
                }
                s.normalise(&mut x);
            }
            Damping::LineSearch | Damping::TrustRegion => {
                let phi0 = half_sq(&f);
                let mut lambda = 1.0;
                loop {
                    let mut xt = x;
                    for i in 0..N {
                        xt[i] += lambda * dx[i];
                    }
                    let ft = s.residual(&xt);
                    let phi = half_sq(&ft);
                    // Armijo: directional derivative of ½‖f‖² along the Newton step is −‖f‖².
                    if phi.is_finite() && phi <= phi0 * (1.0 - 2.0 * 1e-4 * lambda) {
                        x = xt;
                        s.normalise(&mut x);
                        break;
                    }
                    lambda *= 0.5;
                    if lambda < 1.0 / 1024.0 {
                        return Err(NewtonError::LineSearchFailed { iteration: it, residual_norm: fnorm, x: x.to_vec() });
                    }
                }
                if lambda < 1.0 {
                    damped += 1;
                }
            }
        }
    }
    unreachable!("the loop returns at it == max_iterations")
}

/// `hybrj`'s progress test (its `nslow2`, `info = 4`, with the exact Jacobian at every step):
/// [`NewtonOptions::max_slow_steps`] accepted steps in a row that each reduce ‖f‖² by less
/// than 10 % of itself end the solve as [`NewtonError::NoProgress`]. Near a root Newton's
/// steps reduce ‖f‖² by nearly 100 %, so a converging solve rarely trips it; a failing one no
/// longer runs to the iteration limit. `hybrj` stops after 5 such steps. The default here is
/// 20, measured on a 9,656-point spiral sweep of the miniature glider (m0 5–40 g, r_p1
/// 0.1–0.9 cm, tail 5–60°): without the test 9,292 points converge; with 5, 6 of them are
/// lost (they converge after a slow stretch), with 10, 3; with 20 none, and the sweep costs
/// 18 % fewer instructions. (`hybrj`'s `nslow1`, ten steps below 0.1 %, cannot trip before
/// this one here, since every step counted is an accepted step.)
const SLOW_REDUCTION: f64 = 0.1;

/// Powell's dogleg with scaling D = diag(column norms of J, never decreasing), as in
/// MINPACK `hybrj` (Moré, Garbow & Hillstrom 1980) but with the exact Jacobian every step.
fn solve_dogleg<const N: usize, S: System<N>>(s: &S, x0: [f64; N], o: &NewtonOptions) -> Result<NewtonReport<N>, NewtonError> {
    let mut x = x0;
    s.normalise(&mut x);
    let (mut f, mut j) = residual_and_jacobian(s, &x);
    let mut d = SVector::<f64, N>::zeros();
    let mut radius = 0.0;
    let mut damped = 0;
    // consecutive accepted steps with a relative reduction of ‖f‖² below SLOW_REDUCTION
    let mut slow = 0usize;
    for it in 0..=o.max_iterations {
        if let Some(end) = stopping_tests(o, it, &x, &f, &j, damped) {
            return end;
        }
        if o.max_slow_steps > 0 && slow >= o.max_slow_steps {
            return Err(NewtonError::NoProgress { iteration: it, steps: slow, min_reduction: SLOW_REDUCTION, residual_norm: inf_norm(&f), x: x.to_vec() });
        }
        let fnorm = inf_norm(&f);
        // scaling: column norms, kept non-decreasing
        for c in 0..N {
            let cn = j.column(c).norm();
            d[c] = if it == 0 { if cn > 0.0 { cn } else { 1.0 } } else { d[c].max(cn) };
        }
        if it == 0 {
            let dx = SVector::from(x).component_mul(&d).norm();
            radius = if dx > 0.0 { 100.0 * dx } else { 100.0 };
        }
        let fv = SVector::from(f);
        let gn = lu_solve(&j, &(-fv));
        // steepest descent in scaled variables
        let g = j.transpose() * fv; // gradient of ½‖f‖²
        let gs = g.component_div(&d).component_div(&d); // D⁻² g
        let jgs = j * gs;
        let step = loop {
            let p = match gn {
                Some(p) if norm2(&p.component_mul(&d)) <= radius => p,
                _ => {
                    let alpha = if jgs.norm() > 0.0 { g.dot(&gs) / jgs.norm_squared() } else { 0.0 };
                    let pc = -gs * alpha; // Cauchy point
                    let pcn = norm2(&pc.component_mul(&d));
                    match gn {
                        Some(pg) if pcn < radius => {
                            // p = pc + τ (pg − pc), ‖D p‖ = radius
                            let dd = (pg - pc).component_mul(&d);
                            let a = dd.norm_squared();
                            let b = 2.0 * pc.component_mul(&d).dot(&dd);
                            let c = pcn * pcn - radius * radius;
                            let tau = (-b + (b * b - 4.0 * a * c).max(0.0).sqrt()) / (2.0 * a);
                            pc + (pg - pc) * tau
                        }
                        _ => {
                            let gsn = norm2(&gs.component_mul(&d));
                            if gsn == 0.0 {
                                return Err(NewtonError::SingularJacobian { iteration: it, condition: condition_number(&j), x: x.to_vec() });
                            }
                            -gs * (radius / gsn)
                        }
                    }
                }
            };
            let pn = norm2(&p.component_mul(&d));
            let mut xt = x;
            for i in 0..N {
                xt[i] += p[i];
            }
            let ft = s.residual(&xt);
            let actual = fv.norm_squared() - SVector::from(ft).norm_squared();
            let predicted = fv.norm_squared() - (fv + j * p).norm_squared();
            let rho = if predicted > 0.0 && actual.is_finite() { actual / predicted } else { -1.0 };
            // MINPACK's radius update
            if rho < 0.1 {
                radius = 0.5 * radius.min(pn);
            } else if rho >= 0.5 {
                radius = radius.max(2.0 * pn);
            }
            if rho > 1e-4 {
                if gn.is_none_or(|pg| (pg - p).norm() > 1e-14 * pg.norm()) {
                    damped += 1;
                }
                let reduction = actual / fv.norm_squared();
                slow = if reduction < SLOW_REDUCTION { slow + 1 } else { 0 };
                break xt;
            }
            let xs = SVector::from(x).component_mul(&d).norm().max(1.0);
            if radius < 1e-15 * xs {
                return Err(NewtonError::TrustRegionCollapsed { iteration: it, radius, residual_norm: fnorm, x: x.to_vec() });
            }
        };
        x = step;
        s.normalise(&mut x);
        let (fnew, jnew) = residual_and_jacobian(s, &x);
        f = fnew;
        j = jnew;
    }
    unreachable!("the loop returns at it == max_iterations")
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Circle;
    impl System<2> for Circle {
        fn residual<T: Scalar>(&self, x: &[T; 2]) -> [T; 2] {
            [x[0] * x[0] + x[1] * x[1] - 4.0, x[0] - x[1]]
        }
    }

    /// x² + 1 (`NoRoot`) has no real root; ‖f‖ has its minimum 1 at x = 0.
    #[test]
    fn the_trust_region_stops_when_it_makes_no_progress() {
        // hybrj's 5 (with the default 20, this one collapses its trust region first)
        let o = NewtonOptions { max_slow_steps: 5, ..Default::default() };
        match solve(&NoRoot, [3.0], &o) {
            Err(NewtonError::NoProgress { iteration, steps, residual_norm, .. }) => {
                assert_eq!(steps, o.max_slow_steps);
                assert!(iteration < o.max_iterations, "stopped at {iteration}");
                assert!((residual_norm - 1.0).abs() < 0.1, "‖f‖ = {residual_norm}");
            }
            other => panic!("expected NoProgress, got {other:?}"),
        }
        // with the test off, the same solve runs into another limit
        let off = NewtonOptions { max_slow_steps: 0, ..o };
        assert!(!matches!(solve(&NoRoot, [3.0], &off), Err(NewtonError::NoProgress { .. }) | Ok(_)));
    }

    #[test]
    fn converges_quadratically_and_reports() {
        let r = solve(&Circle, [3.0, 1.0], &NewtonOptions::default()).unwrap();
        let s = 2f64.sqrt();
        assert!((r.x[0] - s).abs() < 1e-12 && (r.x[1] - s).abs() < 1e-12);
        assert!(r.iterations <= 8 && r.residual_norm <= 1e-11 && r.jacobian_condition.is_finite());
    }

    #[test]
    fn singular_start_is_an_error() {
        let e = solve(&Circle, [0.0, 0.0], &NewtonOptions::default()).unwrap_err();
        assert!(matches!(e, NewtonError::SingularJacobian { iteration: 0, .. }), "{e}");
    }

    struct NoRoot;
    impl System<1> for NoRoot {
        fn residual<T: Scalar>(&self, x: &[T; 1]) -> [T; 1] {
            [x[0] * x[0] + 1.0]
        }
    }

    #[test]
    fn no_root_fails_with_a_reason() {
        let e = solve(&NoRoot, [0.5], &NewtonOptions::default()).unwrap_err();
        assert!(matches!(e, NewtonError::TrustRegionCollapsed { .. } | NewtonError::NoProgress { .. } | NewtonError::SingularJacobian { .. } | NewtonError::MaxIterations { .. }), "{e}");
        let ls = NewtonOptions { damping: Damping::LineSearch, ..Default::default() };
        assert!(matches!(solve(&NoRoot, [0.5], &ls).unwrap_err(), NewtonError::LineSearchFailed { .. } | NewtonError::SingularJacobian { .. }));
        let o = NewtonOptions { damping: Damping::None, max_iterations: 20, ..Default::default() };
        assert!(solve(&NoRoot, [0.5], &o).is_err());
    }
}
