//! Hankel singular values and balanced truncation (square-root method), with unstable modes
//! kept whole.
//!
//! **Hankel singular values** of a stable system: σᵢ = √λᵢ(W_c W_o) with the Gramians of
//! `gramian.rs`. Square-root method: factors W_c = L_c L_cᵀ and W_o = L_o L_oᵀ, computed directly
//! by Hammarling's method ([`controllability_factor`](super::gramian::controllability_factor)),
//! never by factoring a computed Gramian (which would lose the small values' digits: a Gramian
//! is accurate to ε‖W‖, its factor then only to √ε); then the SVD L_oᵀ L_c = U Σ Vᵀ gives
//! σ = diag(Σ), descending.
//!
//! **Balanced truncation** to order r: with Σ_r, U_r, V_r the leading r singular triplets,
//! T_r = L_c V_r Σ_r^(−1/2) and T_l = Σ_r^(−1/2) U_rᵀ L_oᵀ (T_l T_r = I):
//! A_r = T_l A T_r, B_r = T_l B, C_r = C T_r, D_r = D. The reduced system is balanced (both of its
//! Gramians equal Σ_r) and stable, and ‖G − G_r‖∞ ≤ 2 Σ_{i>r} σᵢ (the a-priori bound, Glover
//! 1984).
//!
//! **Unstable systems** (an H∞ controller may be one): A is split into its stable and
//! antistable parts. The matrix sign function S = sign(A) (scaled Newton iteration) gives the
//! projector (I − S)/2 onto the stable invariant subspace; an orthonormal basis of it and of its
//! complement (SVD) bring A to the block triangular form [A_s A₁₂; 0 A_u], and the Sylvester
//! equation A_s X − X A_u + A₁₂ = 0 (Bartels–Stewart) removes A₁₂. The stable part is reduced
//! to order r − n_u; the n_u unstable modes are kept whole and added in parallel; the bound
//! holds for the stable part, and so for G − G_r (Hsu–Hou 1991, as slycot's `ab09md`). A pole on
//! the imaginary axis (neither stable nor antistable) is an error naming it.

use nalgebra::DMatrix;

use super::gramian::{controllability_factor, observability_factor, require_stable, STABILITY_MARGIN};
use super::interconnect::parallel;
use super::lyapunov::sylvester;
use super::{LtiError, StateSpace};

/// A balanced truncation and what it rests on.
#[derive(Debug, Clone, PartialEq)]
pub struct BalancedTruncation {
    /// The reduced system: the truncated stable part (balanced) first, then the unstable modes.
    pub reduced: StateSpace,
    /// The Hankel singular values of the stable part of the system, descending.
    pub hankel_singular_values: Vec<f64>,
    /// 2 Σ_{i>r_s} σᵢ over the stable part's discarded values: ‖G − G_r‖∞ ≤ `error_bound`.
    pub error_bound: f64,
    /// Unstable modes (poles with real part ≥ 0), kept whole in `reduced`.
    pub unstable_states: usize,
}

/// The square-root factors and their SVD: L_oᵀ L_c = U Σ Vᵀ.
struct SquareRoot {
    lc: DMatrix<f64>,
    lo: DMatrix<f64>,
    u: DMatrix<f64>,
    sigma: Vec<f64>,
    v: DMatrix<f64>,
}

fn square_root(sys: &StateSpace) -> Result<SquareRoot, LtiError> {
    let lc = controllability_factor(sys)?;
    let lo = observability_factor(sys)?;
    let m = lo.transpose() * &lc;
    let svd = m.svd(true, true);
    let (u, vt) = (svd.u.expect("U requested"), svd.v_t.expect("Vᵀ requested"));
    // order descending
    let mut idx: Vec<usize> = (0..svd.singular_values.len()).collect();
    idx.sort_by(|&i, &j| svd.singular_values[j].total_cmp(&svd.singular_values[i]));
    let sigma: Vec<f64> = idx.iter().map(|&i| svd.singular_values[i]).collect();
    let u = DMatrix::from_fn(u.nrows(), idx.len(), |r, c| u[(r, idx[c])]);
    let v = DMatrix::from_fn(vt.ncols(), idx.len(), |r, c| vt[(idx[c], r)]);
    Ok(SquareRoot { lc, lo, u, sigma, v })
}

/// The Hankel singular values of a stable system, descending (n values; a non-minimal system
/// has some at rounding level). An unstable system is an error naming the pole.
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::{balred::hankel_singular_values, StateSpace};
/// // 1/(s+a) has the single Hankel singular value 1/(2a)
/// let g = StateSpace::new(dmatrix![-2.0], dmatrix![1.0], dmatrix![1.0], dmatrix![0.0]).unwrap();
/// assert!((hankel_singular_values(&g).unwrap()[0] - 0.25).abs() < 1e-15);
/// ```
pub fn hankel_singular_values(sys: &StateSpace) -> Result<Vec<f64>, LtiError> {
    require_stable(sys, "the Hankel singular values")?;
    if sys.states() == 0 {
        return Ok(Vec::new());
    }
    Ok(square_root(sys)?.sigma)
}

/// Balanced truncation of a stable system to `order` states.
fn truncate_stable(sys: &StateSpace, order: usize, unstable: usize) -> Result<(StateSpace, Vec<f64>, f64), LtiError> {
    let n = sys.states();
    if n == 0 {
        return Ok((sys.clone(), Vec::new(), 0.0));
    }
    let sr = square_root(sys)?;
    let sigma = sr.sigma.clone();
    let bound = 2.0 * sigma[order..].iter().sum::<f64>();
    if order == 0 {
        return Ok((StateSpace::gain(sys.d().clone())?, sigma, bound));
    }
    let s1 = sigma[0];
    let floor = n as f64 * f64::EPSILON * s1;
    if !(sigma[order - 1] > floor) {
        let minimal = sigma.iter().filter(|&&s| s > floor).count();
        return Err(LtiError::OrderOutOfRange {
            order: order + unstable,
            why: format!(
                "the stable part has only {minimal} Hankel singular values above n·ε·σ₁ = {floor:.3e} (σ_{order} = {:.3e}): it is not controllable and observable beyond that order; choose an order ≤ {}",
                sigma[order - 1],
                minimal + unstable
            ),
        });
    }
    let scale: Vec<f64> = sigma[..order].iter().map(|s| 1.0 / s.sqrt()).collect();
    let mut tr = &sr.lc * sr.v.columns(0, order);
    let mut tl = sr.u.columns(0, order).transpose() * sr.lo.transpose();
    for (j, &c) in scale.iter().enumerate() {
        tr.column_mut(j).scale_mut(c);
        tl.row_mut(j).scale_mut(c);
    }
    let ar = &tl * sys.a() * &tr;
    let br = &tl * sys.b();
    let cr = sys.c() * &tr;
    Ok((StateSpace::new(ar, br, cr, sys.d().clone())?, sigma, bound))
}

/// Balanced truncation to `order` states (0 ≤ order ≤ n); see the [module documentation](self).
/// The unstable modes are kept, so `order` must be at least their number.
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::{balred::balanced_truncation, norms::hinf_norm, interconnect::parallel, StateSpace};
/// let g = StateSpace::new(dmatrix![-1.0, 0.0; 0.0, -20.0], dmatrix![1.0; 1.0], dmatrix![1.0, 1.0], dmatrix![0.0]).unwrap();
/// let bt = balanced_truncation(&g, 1).unwrap();
/// let neg = glidefish::lti::StateSpace::new(bt.reduced.a().clone(), bt.reduced.b().clone(), -bt.reduced.c(), -bt.reduced.d()).unwrap();
/// let err = hinf_norm(&parallel(&g, &neg).unwrap()).unwrap().value;
/// // truncating one state of two attains the bound 2σ₂ (an equality for r = n − 1),
/// // so the computed error may exceed it by rounding
/// assert!(err <= bt.error_bound * (1.0 + 1e-12) && err >= 0.5 * bt.error_bound);
/// ```
pub fn balanced_truncation(sys: &StateSpace, order: usize) -> Result<BalancedTruncation, LtiError> {
    let n = sys.states();
    if order > n {
        return Err(LtiError::OrderOutOfRange { order, why: format!("the system has {n} states; choose an order from 0 to {n}") });
    }
    let split = stable_antistable(sys)?;
    let nu = split.unstable.states();
    if order < nu {
        return Err(LtiError::OrderOutOfRange {
            order,
            why: format!("the system has {nu} unstable modes, which are kept whole; choose an order from {nu} to {n}"),
        });
    }
    let (reduced_stable, hsv, bound) = truncate_stable(&split.stable, order - nu, nu)?;
    let reduced = if nu == 0 { reduced_stable } else { parallel(&reduced_stable, &split.unstable)? };
    Ok(BalancedTruncation { reduced, hankel_singular_values: hsv, error_bound: bound, unstable_states: nu })
}

/// G = G_s + G_u: the stable part (with D) and the antistable part (D = 0).
struct Split {
    stable: StateSpace,
    unstable: StateSpace,
}

/// Split `sys` into its stable and antistable parts (module documentation).
fn stable_antistable(sys: &StateSpace) -> Result<Split, LtiError> {
    let n = sys.states();
    let (m, p) = (sys.inputs(), sys.outputs());
    let margin = STABILITY_MARGIN * sys.a().norm();
    let poles = sys.poles()?;
    if let Some(z) = poles.iter().find(|z| z.re.abs() <= margin) {
        return Err(LtiError::PoleOnImaginaryAxis {
            what: "balanced truncation splits the system into stable and antistable parts",
            pole: nalgebra::Complex::new(z.re, z.im.abs()),
            tolerance: STABILITY_MARGIN,
        });
    }
    let nu = poles.iter().filter(|z| z.re > 0.0).count();
    let ns = n - nu;
    let empty = |rows: usize, cols: usize| DMatrix::<f64>::zeros(rows, cols);
    if nu == 0 {
        let unstable = StateSpace::new(empty(0, 0), empty(0, m), empty(p, 0), empty(p, m))?;
        return Ok(Split { stable: sys.clone(), unstable });
    }
    if ns == 0 {
        let stable = StateSpace::gain(sys.d().clone())?;
        let unstable = StateSpace::new(sys.a().clone(), sys.b().clone(), sys.c().clone(), empty(p, m))?;
        return Ok(Split { stable, unstable });
    }
    let s = sign(sys.a())?;
    let projector = (DMatrix::identity(n, n) - s) * 0.5;
    let svd = projector.svd(true, false);
    let u = svd.u.expect("U requested");
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&i, &j| svd.singular_values[j].total_cmp(&svd.singular_values[i]));
    let q = DMatrix::from_fn(n, n, |r, c| u[(r, idx[c])]); // [basis of the stable subspace, complement]
    let t = q.transpose() * sys.a() * &q;
    let a21 = t.view((ns, 0), (nu, ns)).norm();
    let tol = 1e-8 * sys.a().norm();
    if !(a21 <= tol) {
        return Err(LtiError::NotConverged {
            what: "stable/antistable split (matrix sign function)",
            iterations: SIGN_MAX_ITERATIONS,
            measure: "‖A₂₁‖_F of the block triangular form",
            residual: a21,
            tolerance: tol,
        });
    }
    let a11 = t.view((0, 0), (ns, ns)).clone_owned();
    let a12 = t.view((0, ns), (ns, nu)).clone_owned();
    let a22 = t.view((ns, ns), (nu, nu)).clone_owned();
    // A₁₁X − XA₂₂ + A₁₂ = 0  ⇔  A₁₁X + X(−A₂₂) = −A₁₂
    let x = sylvester(&a11, &(-&a22), &(-&a12))?;
    let qb = q.transpose() * sys.b();
    let cq = sys.c() * &q;
    let bs = qb.rows(0, ns) - &x * qb.rows(ns, nu);
    let bu = qb.rows(ns, nu).clone_owned();
    let cs = cq.columns(0, ns).clone_owned();
    let cu = cq.columns(0, ns) * &x + cq.columns(ns, nu);
    Ok(Split { stable: StateSpace::new(a11, bs, cs, sys.d().clone())?, unstable: StateSpace::new(a22, bu, cu, empty(p, m))? })
}

/// Iteration cap of the sign function.
const SIGN_MAX_ITERATIONS: usize = 100;

/// The matrix sign function by the Newton iteration Z ← (cZ + (cZ)⁻¹)/2 with determinant
/// scaling c = |det Z|^(−1/n) (switched off near convergence), for A without eigenvalues on
/// the imaginary axis.
fn sign(a: &DMatrix<f64>) -> Result<DMatrix<f64>, LtiError> {
    let n = a.nrows();
    let mut z = a.clone();
    let mut scaling = true;
    let mut prev = f64::INFINITY;
    let mut change = f64::INFINITY;
    for _ in 0..SIGN_MAX_ITERATIONS {
        let lu = z.clone().lu();
        let logdet: f64 = (0..n).map(|i| lu.u()[(i, i)].abs().ln()).sum();
        let Some(zinv) = lu.try_inverse().filter(|zi| logdet.is_finite() && zi.iter().all(|v| v.is_finite())) else {
            break;
        };
        let c = if scaling { (-logdet / n as f64).exp() } else { 1.0 };
        let znew = (&z * c + zinv * (1.0 / c)) * 0.5;
        change = super::care::norm1(&(&znew - &z)) / super::care::norm1(&znew);
        z = znew;
        if change <= 1e-13 || (change < 1e-6 && change >= prev) {
            return Ok(z);
        }
        if change < 1e-2 {
            scaling = false;
        }
        prev = change;
    }
    Err(LtiError::NotConverged {
        what: "matrix sign function of A (stable/antistable split)",
        iterations: SIGN_MAX_ITERATIONS,
        measure: "relative change ‖Z_{k+1} − Z_k‖₁/‖Z_{k+1}‖₁",
        residual: change,
        tolerance: 1e-13,
    })
}

#[cfg(test)]
mod tests {
    use super::super::gramian::{controllability_gramian, observability_gramian};
    use super::super::norms::hinf_norm;
    use super::super::test_systems::Rng;
    use super::*;
    use nalgebra::dmatrix;

    fn random(rng: &mut Rng, n: usize, p: usize, m: usize) -> StateSpace {
        StateSpace::new(rng.stable_matrix(n), rng.matrix(n, m), rng.matrix(p, n), rng.matrix(p, m) * 0.3).unwrap()
    }

    /// G − G_r (a parallel connection with the negated reduced system).
    fn difference(g: &StateSpace, gr: &StateSpace) -> StateSpace {
        let neg = StateSpace::new(gr.a().clone(), gr.b().clone(), -gr.c(), -gr.d()).unwrap();
        parallel(g, &neg).unwrap()
    }

    #[test]
    fn the_error_bound_holds_on_random_systems() {
        let mut rng = Rng::new(401);
        let mut tightest = f64::INFINITY;
        for &(n, p, m) in &[(2, 1, 1), (4, 1, 2), (6, 2, 2), (8, 2, 1), (12, 3, 2), (16, 2, 3), (20, 1, 1)] {
            let g = random(&mut rng, n, p, m);
            // the largest order whose σ_r is well above rounding (a SISO system of 20 states
            // is numerically of lower order)
            let hsv = hankel_singular_values(&g).unwrap();
            let top = hsv.iter().filter(|&&s| s > 1e-10 * hsv[0]).count().min(n - 1);
            for r in [0, 1, n / 2, top] {
                let bt = balanced_truncation(&g, r).unwrap();
                assert_eq!(bt.reduced.states(), r);
                assert_eq!(bt.unstable_states, 0);
                assert!(bt.reduced.is_stable().unwrap());
                let err = hinf_norm(&difference(&g, &bt.reduced)).unwrap().value;
                // ‖G − G_r‖∞ ≤ 2 Σ_{i>r} σᵢ; and ≥ σ_{r+1} (the Hankel-norm lower bound). At
                // r = n − 1 the bound is attained (equality), and both sides carry an absolute
                // rounding error of order ε·σ₁ (the computed σᵢ and ‖G − G_r‖∞ alike): hence the
                // 1e-12·σ₁ term (measured excess at n = 8, r = 7: 8.2e-16 absolute).
                let slack = 1e-9 * bt.error_bound + 1e-12 * bt.hankel_singular_values[0];
                assert!(err <= bt.error_bound + slack, "n = {n}, r = {r}: {err} > bound {}", bt.error_bound);
                assert!(err >= bt.hankel_singular_values[r] * (1.0 - 1e-6), "n = {n}, r = {r}: {err} < σ_(r+1)");
                tightest = tightest.min(bt.error_bound / err);
            }
        }
        eprintln!("balanced truncation: bound / error ≥ {tightest:.3} over the random systems");
    }

    #[test]
    fn the_reduced_system_is_balanced_and_hsvs_are_invariant() {
        let mut rng = Rng::new(402);
        for &(n, p, m) in &[(3, 1, 1), (7, 2, 2), (12, 2, 3)] {
            let g = random(&mut rng, n, p, m);
            let hsv = hankel_singular_values(&g).unwrap();
            // invariant under a random similarity transform
            let t = rng.matrix(n, n) + DMatrix::identity(n, n) * 2.0;
            let ti = t.clone().try_inverse().unwrap();
            let gt = StateSpace::new(&ti * g.a() * &t, &ti * g.b(), g.c() * &t, g.d().clone()).unwrap();
            let hsv_t = hankel_singular_values(&gt).unwrap();
            for (a, b) in hsv.iter().zip(&hsv_t) {
                assert!((a - b).abs() <= 1e-9 * a.max(1e-6 * hsv[0]), "n = {n}: {a} vs {b}");
            }
            // truncation at r: both Gramians equal diag(σ₁..σ_r)
            let r = n.div_ceil(2);
            let bt = balanced_truncation(&g, r).unwrap();
            let wc = controllability_gramian(&bt.reduced).unwrap();
            let wo = observability_gramian(&bt.reduced).unwrap();
            let diag = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&hsv[..r]));
            assert!((&wc - &diag).norm() <= 1e-9 * hsv[0] && (&wo - &diag).norm() <= 1e-9 * hsv[0], "n = {n}");
        }
    }

    #[test]
    fn unstable_modes_are_kept_whole() {
        let mut rng = Rng::new(403);
        for &(ns, nu, p, m) in &[(4, 1, 1, 1), (8, 2, 2, 2), (10, 3, 1, 2)] {
            let n = ns + nu;
            // diag(stable, antistable) under a random similarity
            let mut a = DMatrix::zeros(n, n);
            a.view_mut((0, 0), (ns, ns)).copy_from(&rng.stable_matrix(ns));
            a.view_mut((ns, ns), (nu, nu)).copy_from(&(-rng.stable_matrix(nu)));
            let t = rng.matrix(n, n) + DMatrix::identity(n, n) * 3.0;
            let a = &t * a * t.clone().try_inverse().unwrap();
            let g = StateSpace::new(a, rng.matrix(n, m), rng.matrix(p, n), rng.matrix(p, m)).unwrap();
            let r = nu + ns / 2;
            let bt = balanced_truncation(&g, r).unwrap();
            assert_eq!((bt.unstable_states, bt.reduced.states(), bt.hankel_singular_values.len()), (nu, r, ns));
            let unstable_poles = bt.reduced.poles().unwrap().iter().filter(|z| z.re > 0.0).count();
            assert_eq!(unstable_poles, nu);
            // the error G − G_r is stable (the unstable parts cancel) and within the bound
            let diff = difference(&g, &bt.reduced);
            for w in [0.0, 0.3, 1.0, 3.0, 10.0] {
                let e = super::super::norms::max_singular_value(&diff, w);
                assert!(e <= bt.error_bound * (1.0 + 1e-8), "ns = {ns}: σ̄(E(j{w})) = {e} > {}", bt.error_bound);
            }
            let e = balanced_truncation(&g, nu - 1).unwrap_err();
            assert!(e.to_string().contains(&format!("{nu} unstable modes")), "{e}");
        }
        // a pole on the imaginary axis cannot be split
        let osc = StateSpace::new(dmatrix![0.0, 1.0; -1.0, 0.0], dmatrix![0.0; 1.0], dmatrix![1.0, 0.0], dmatrix![0.0]).unwrap();
        assert!(matches!(balanced_truncation(&osc, 1), Err(LtiError::PoleOnImaginaryAxis { .. })));
        assert!(matches!(hankel_singular_values(&osc), Err(LtiError::Unstable { .. })));
    }

    #[test]
    fn impossible_orders_are_named() {
        let g = StateSpace::new(dmatrix![-1.0, 0.0; 0.0, -2.0], dmatrix![1.0; 0.0], dmatrix![1.0, 1.0], dmatrix![0.0]).unwrap();
        let e = balanced_truncation(&g, 3).unwrap_err();
        assert_eq!(e.to_string(), "order 3 is not possible: the system has 2 states; choose an order from 0 to 2");
        assert!(e.is_input_error());
        // the mode at −2 is uncontrollable: the minimal order is 1
        let e = balanced_truncation(&g, 2).unwrap_err();
        assert!(e.to_string().contains("choose an order ≤ 1"), "{e}");
        let bt = balanced_truncation(&g, 1).unwrap();
        assert!((bt.reduced.dc_gain().unwrap()[(0, 0)] - 1.0).abs() < 1e-12);
        assert!(bt.error_bound < 1e-12);
    }
}
