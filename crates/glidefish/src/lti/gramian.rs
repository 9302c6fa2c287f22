//! Controllability and observability Gramians of a stable system, through the Lyapunov
//! solver (Bartels–Stewart, `lyapunov.rs`):
//!
//! - controllability: A W_c + W_c Aᵀ + B Bᵀ = 0, W_c = ∫₀^∞ e^{At} B Bᵀ e^{Aᵀt} dt;
//! - observability:   Aᵀ W_o + W_o A + Cᵀ C = 0, W_o = ∫₀^∞ e^{Aᵀt} Cᵀ C e^{At} dt.
//!
//! The integrals exist only for a stable A: a pole with real part ≥ 0 is an error
//! ([`LtiError::Unstable`]) that names it.
//!
//! The **factors** W = L Lᵀ ([`controllability_factor`], [`observability_factor`]) are
//! computed directly, without forming W, by Hammarling's method (1982) in complex arithmetic:
//! with the complex Schur form A = Q T Qᴴ (T upper triangular) and B̃ = QᴴB, the upper
//! triangular U with T(UUᴴ) + (UUᴴ)Tᴴ + B̃B̃ᴴ = 0 is found column by column from the last:
//! for T = [T₁₁ t; 0 τ], B̃ = [B₁; b], U = [U₁₁ u; 0 υ],
//! υ = ‖b‖/√(−2 Re τ), (T₁₁ + τ̄I) u = −υ t − B₁b̄ᴴ/υ, and U₁₁ solves the same equation for
//! (T₁₁, B₁ − u b/υ). Then L = QU, the real factor is [Re L, Im L] (Re(LLᴴ) = W), compressed to
//! n×n by a QR factorisation. The factor is accurate relative to ‖L‖ (not only to ‖W‖ as a
//! factor of a computed W would be), so small Hankel singular values keep their digits.

use nalgebra::{Complex, DMatrix};

use super::lyapunov::{lyapunov_unchecked, symmetrise};
use super::{LtiError, StateSpace};

/// Poles with real part ≥ −[`STABILITY_MARGIN`]·‖A‖_F count as unstable: a pole that close to
/// the imaginary axis is on it to rounding (the eigenvalues of A are accurate to about ε‖A‖).
pub const STABILITY_MARGIN: f64 = 100.0 * f64::EPSILON;

/// `Err(Unstable)` naming the pole with the largest real part if any has real part
/// ≥ −[`STABILITY_MARGIN`]·‖A‖_F.
pub(crate) fn require_stable(sys: &StateSpace, quantity: &'static str) -> Result<(), LtiError> {
    let poles = sys.poles()?;
    let margin = STABILITY_MARGIN * sys.a().norm();
    if let Some(worst) = poles.iter().copied().max_by(|x, y| x.re.total_cmp(&y.re).then(x.im.abs().total_cmp(&y.im.abs()))) {
        if !(worst.re < -margin) {
            // report the pole of a complex pair with positive imaginary part
            let pole = nalgebra::Complex::new(worst.re, worst.im.abs());
            return Err(LtiError::Unstable { quantity, pole });
        }
    }
    Ok(())
}

/// The controllability Gramian W_c, the solution of A W_c + W_c Aᵀ + B Bᵀ = 0 (symmetric,
/// positive semidefinite). A system without states has the 0×0 Gramian.
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::{gramian::controllability_gramian, StateSpace};
/// // 1/(s+2): W_c = 1/(2·2)
/// let g = StateSpace::new(dmatrix![-2.0], dmatrix![1.0], dmatrix![1.0], dmatrix![0.0]).unwrap();
/// assert!((controllability_gramian(&g).unwrap()[(0, 0)] - 0.25).abs() < 1e-15);
/// ```
pub fn controllability_gramian(sys: &StateSpace) -> Result<DMatrix<f64>, LtiError> {
    require_stable(sys, "the controllability Gramian")?;
    if sys.states() == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    // lyapunov_unchecked(M, Q) solves MᵀX + XM + Q = 0; with M = Aᵀ this is AX + XAᵀ + Q = 0
    let q = symmetrise(&(sys.b() * sys.b().transpose()));
    lyapunov_unchecked(&sys.a().transpose(), &q)
}

/// The observability Gramian W_o, the solution of Aᵀ W_o + W_o A + Cᵀ C = 0.
pub fn observability_gramian(sys: &StateSpace) -> Result<DMatrix<f64>, LtiError> {
    require_stable(sys, "the observability Gramian")?;
    if sys.states() == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    let q = symmetrise(&(sys.c().transpose() * sys.c()));
    lyapunov_unchecked(sys.a(), &q)
}

/// A real n×n factor L of the controllability Gramian, W_c = L Lᵀ (Hammarling's method, module
/// documentation).
pub fn controllability_factor(sys: &StateSpace) -> Result<DMatrix<f64>, LtiError> {
    require_stable(sys, "the controllability Gramian")?;
    lyapunov_factor(sys.a(), sys.b())
}

/// A real n×n factor L of the observability Gramian, W_o = L Lᵀ (the controllability factor
/// of the dual (Aᵀ, Cᵀ)).
pub fn observability_factor(sys: &StateSpace) -> Result<DMatrix<f64>, LtiError> {
    require_stable(sys, "the observability Gramian")?;
    lyapunov_factor(&sys.a().transpose(), &sys.c().transpose())
}

/// L (real, n×n) with A X + X Aᵀ + B Bᵀ = 0, X = L Lᵀ, for a stable A (Hammarling).
fn lyapunov_factor(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<DMatrix<f64>, LtiError> {
    let n = a.nrows();
    if n == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    let ac = a.map(|x| Complex::new(x, 0.0));
    let max_iter = 100 * n.max(4);
    let schur = nalgebra::linalg::Schur::try_new(ac, f64::EPSILON, max_iter).ok_or(LtiError::NotConverged {
        what: "complex Schur decomposition (Francis QR)",
        iterations: max_iter,
        measure: "iterations",
        residual: f64::NAN,
        tolerance: f64::EPSILON,
    })?;
    let (q, t) = schur.unpack();
    let mut bb = q.adjoint() * b.map(|x| Complex::new(x, 0.0));
    let mut u = DMatrix::<Complex<f64>>::zeros(n, n);
    for k in (0..n).rev() {
        let tau = t[(k, k)];
        if !(tau.re < 0.0) {
            return Err(LtiError::Unstable { quantity: "the Gramian factor (Hammarling)", pole: Complex::new(tau.re, tau.im.abs()) });
        }
        let b2 = bb.row(k).clone_owned();
        let beta = b2.norm();
        let ups = beta / (-2.0 * tau.re).sqrt();
        u[(k, k)] = Complex::new(ups, 0.0);
        if k == 0 || ups == 0.0 {
            continue;
        }
        // (T₁₁ + τ̄I) w = −υ t₁₂ − B₁ b̄ᵀ/υ, back substitution
        let g = bb.rows(0, k) * b2.adjoint(); // k×1
        let mut w = DMatrix::<Complex<f64>>::zeros(k, 1);
        for i in (0..k).rev() {
            let mut r = -t[(i, k)] * ups - g[(i, 0)] / ups;
            for j in (i + 1)..k {
                r -= t[(i, j)] * w[(j, 0)];
            }
            w[(i, 0)] = r / (t[(i, i)] + tau.conj());
        }
        u.view_mut((0, k), (k, 1)).copy_from(&w);
        let update = &w * &b2 / Complex::new(ups, 0.0);
        let mut top = bb.rows_mut(0, k);
        top -= update;
    }
    let l = q * u;
    // real factor [Re L, Im L] (n×2n), compressed: [Re L, Im L]ᵀ = Q R, factor Rᵀ
    let mut lr = DMatrix::<f64>::zeros(n, 2 * n);
    for j in 0..n {
        for i in 0..n {
            lr[(i, j)] = l[(i, j)].re;
            lr[(i, n + j)] = l[(i, j)].im;
        }
    }
    let r = lr.transpose().qr().r();
    Ok(r.transpose())
}

#[cfg(test)]
mod tests {
    use super::super::test_systems::Rng;
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn residuals_on_random_stable_systems() {
        let mut rng = Rng::new(201);
        for &(n, m, p) in &[(1, 1, 1), (2, 1, 2), (5, 2, 3), (10, 3, 2), (20, 2, 2), (40, 4, 3)] {
            let sys = StateSpace::new(rng.stable_matrix(n), rng.matrix(n, m), rng.matrix(p, n), rng.matrix(p, m)).unwrap();
            let (a, b, c) = (sys.a(), sys.b(), sys.c());
            let wc = controllability_gramian(&sys).unwrap();
            let wo = observability_gramian(&sys).unwrap();
            let rc = (a * &wc + &wc * a.transpose() + b * b.transpose()).norm();
            let ro = (a.transpose() * &wo + &wo * a + c.transpose() * c).norm();
            let sc = 2.0 * a.norm() * wc.norm() + (b * b.transpose()).norm();
            let so = 2.0 * a.norm() * wo.norm() + (c.transpose() * c).norm();
            assert!(rc <= 1e-13 * sc && ro <= 1e-13 * so, "n = {n}: {:e} {:e}", rc / sc, ro / so);
            assert_eq!(wc, wc.transpose());
            // positive semidefinite up to rounding
            let emin = wc.clone().symmetric_eigen().eigenvalues.min();
            assert!(emin >= -1e-12 * wc.norm(), "n = {n}: λ_min(W_c) = {emin:e}");
        }
    }

    #[test]
    fn hammarling_factors_reproduce_the_gramians() {
        let mut rng = Rng::new(202);
        for &(n, m, p) in &[(1, 1, 1), (2, 1, 1), (5, 2, 3), (12, 1, 2), (30, 3, 3)] {
            let sys = StateSpace::new(rng.stable_matrix(n), rng.matrix(n, m), rng.matrix(p, n), DMatrix::zeros(p, m)).unwrap();
            let (a, b, c) = (sys.a(), sys.b(), sys.c());
            let lc = controllability_factor(&sys).unwrap();
            let lo = observability_factor(&sys).unwrap();
            let (wc, wo) = (&lc * lc.transpose(), &lo * lo.transpose());
            let rc = (a * &wc + &wc * a.transpose() + b * b.transpose()).norm() / (2.0 * a.norm() * wc.norm() + (b * b.transpose()).norm());
            let ro = (a.transpose() * &wo + &wo * a + c.transpose() * c).norm() / (2.0 * a.norm() * wo.norm() + (c.transpose() * c).norm());
            assert!(rc <= 1e-13 && ro <= 1e-13, "n = {n}: {rc:e} {ro:e}");
            let wc_bs = controllability_gramian(&sys).unwrap();
            assert!((&wc - &wc_bs).norm() <= 1e-11 * wc_bs.norm(), "n = {n}");
        }
    }

    #[test]
    fn second_order_closed_form() {
        // ẍ + 2ζω ẋ + ω² x = u, y = x: W_c = diag(1/(4ζω³), 1/(4ζω))
        let (w, z) = (3.0, 0.2);
        let sys = StateSpace::new(dmatrix![0.0, 1.0; -w * w, -2.0 * z * w], dmatrix![0.0; 1.0], dmatrix![1.0, 0.0], dmatrix![0.0]).unwrap();
        let wc = controllability_gramian(&sys).unwrap();
        let expect = dmatrix![1.0 / (4.0 * z * w * w * w), 0.0; 0.0, 1.0 / (4.0 * z * w)];
        assert!((&wc - &expect).norm() < 1e-14, "{wc}");
    }

    #[test]
    fn an_unstable_system_names_its_pole() {
        let sys = StateSpace::new(dmatrix![-1.0, 0.0; 0.0, 0.5], dmatrix![1.0; 1.0], dmatrix![1.0, 1.0], dmatrix![0.0]).unwrap();
        let e = controllability_gramian(&sys).unwrap_err();
        assert!(matches!(e, LtiError::Unstable { .. }) && !e.is_input_error());
        assert!(e.to_string().contains("the pole 0.500000"), "{e}");
        // a pole on the imaginary axis (an undamped oscillator) has no Gramian either
        let osc = StateSpace::new(dmatrix![0.0, 1.0; -4.0, 0.0], dmatrix![0.0; 1.0], dmatrix![1.0, 0.0], dmatrix![0.0]).unwrap();
        let e = observability_gramian(&osc).unwrap_err();
        assert!(e.to_string().contains("+2.000000i"), "{e}");
    }
}
