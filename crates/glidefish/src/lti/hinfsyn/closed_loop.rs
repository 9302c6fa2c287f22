//! The closed loop F_l(P, K) of the generalised plant and a controller u = Ky, and its H∞
//! norm (to check the synthesis).
//!
//! With Rᵤ = (I − D_kD₂₂)⁻¹ and S = (I − D₂₂D_k)⁻¹ (both exist when the loop is well posed):
//!
//!   A_cl = [A + B₂RᵤD_kC₂, B₂RᵤC_k; B_kSC₂, A_k + B_kSD₂₂C_k],  B_cl = [B₁ + B₂RᵤD_kD₂₁; B_kSD₂₁],
//!   C_cl = [C₁ + D₁₂RᵤD_kC₂, D₁₂RᵤC_k],  D_cl = D₁₁ + D₁₂RᵤD_kD₂₁.
//!
//! The norm: Boyd–Balakrishnan–Bruinsma–Steinbuch bisection on the Hamiltonian
//! H(γ) = [A + BR⁻¹DᵀC, γBR⁻¹Bᵀ; −γCᵀS⁻¹C, −(A + BR⁻¹DᵀC)ᵀ] (R = γ²I − DᵀD, S = γ²I − DDᵀ),
//! whose imaginary eigenvalues jω are the frequencies where γ is a singular value of G(jω).

use nalgebra::{Complex, DMatrix};

use super::super::lyapunov::eigenvalues;
use super::super::{LtiError, StateSpace};
use super::normalise::Plant;

/// F_l(P, K) (module text), or `None` if the loop is not well posed (I − D₂₂D_k singular).
pub(crate) fn lft(p: &Plant, k: &StateSpace) -> Option<StateSpace> {
    let (n, nk) = (p.n(), k.states());
    let (m1, p1) = (p.m1(), p.p1());
    let (ak, bk, ck, dk) = (k.a(), k.b(), k.c(), k.d());
    let mut iu = -(dk * &p.d22);
    for i in 0..iu.nrows() {
        iu[(i, i)] += 1.0;
    }
    let ru = iu.try_inverse()?;
    let mut iy = -(&p.d22 * dk);
    for i in 0..iy.nrows() {
        iy[(i, i)] += 1.0;
    }
    let s = iy.try_inverse()?;
    let nn = n + nk;
    let mut a = DMatrix::<f64>::zeros(nn, nn);
    a.view_mut((0, 0), (n, n)).copy_from(&(&p.a + &p.b2 * &ru * dk * &p.c2));
    a.view_mut((0, n), (n, nk)).copy_from(&(&p.b2 * &ru * ck));
    a.view_mut((n, 0), (nk, n)).copy_from(&(bk * &s * &p.c2));
    a.view_mut((n, n), (nk, nk)).copy_from(&(ak + bk * &s * &p.d22 * ck));
    let mut b = DMatrix::<f64>::zeros(nn, m1);
    b.view_mut((0, 0), (n, m1)).copy_from(&(&p.b1 + &p.b2 * &ru * dk * &p.d21));
    b.view_mut((n, 0), (nk, m1)).copy_from(&(bk * &s * &p.d21));
    let mut c = DMatrix::<f64>::zeros(p1, nn);
    c.view_mut((0, 0), (p1, n)).copy_from(&(&p.c1 + &p.d12 * &ru * dk * &p.c2));
    c.view_mut((0, n), (p1, nk)).copy_from(&(&p.d12 * &ru * ck));
    let d = &p.d11 + &p.d12 * &ru * dk * &p.d21;
    StateSpace::new(a, b, c, d).ok()
}

fn sigma_max(g: &StateSpace, omega: f64) -> f64 {
    let h = g.frequency_response(omega);
    if h.iter().any(|z| !z.re.is_finite() || !z.im.is_finite()) {
        return f64::INFINITY;
    }
    h.singular_values().max()
}

/// ‖G‖∞ of a stable system to the relative tolerance `tol`, with the peak frequency
/// (BBBS, module text).
pub(crate) fn hinf_norm(g: &StateSpace, tol: f64) -> Result<(f64, f64), LtiError> {
    let (a, b, c, d) = (g.a(), g.b(), g.c(), g.d());
    let n = g.states();
    let sd = if d.nrows() > 0 && d.ncols() > 0 { d.singular_values().max() } else { 0.0 };
    if n == 0 {
        return Ok((sd, 0.0));
    }
    let poles = eigenvalues(a)?;
    let mut lb = sd;
    let mut peak = f64::INFINITY;
    let mut candidates = vec![0.0];
    // the pole with the largest |Im/Re|/|λ| (BBBS), and every lightly damped pole
    if let Some(p) = poles.iter().filter(|z| z.im != 0.0).max_by(|x, y| (x.im / x.re).abs().total_cmp(&(y.im / y.re).abs())) {
        candidates.push(p.norm());
    }
    for z in &poles {
        candidates.push(z.im.abs());
    }
    for w in candidates {
        let s = sigma_max(g, w);
        if s > lb {
            lb = s;
            peak = w;
        }
    }
    if lb == 0.0 {
        return Ok((0.0, 0.0));
    }
    for _ in 0..60 {
        let gamma = (1.0 + 2.0 * tol) * lb;
        let mut r = -(d.transpose() * d);
        let mut s = -(d * d.transpose());
        for i in 0..r.nrows() {
            r[(i, i)] += gamma * gamma;
        }
        for i in 0..s.nrows() {
            s[(i, i)] += gamma * gamma;
        }
        let (Some(ri), Some(si)) = (r.try_inverse(), s.try_inverse()) else {
            return Err(LtiError::NotConverged { what: "H∞ norm bisection", iterations: 0, measure: "singular γ²I − DᵀD", residual: gamma, tolerance: tol });
        };
        let e = a + b * &ri * d.transpose() * c;
        let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
        h.view_mut((0, 0), (n, n)).copy_from(&e);
        h.view_mut((0, n), (n, n)).copy_from(&(b * &ri * b.transpose() * gamma));
        h.view_mut((n, 0), (n, n)).copy_from(&(-(c.transpose() * &si * c) * gamma));
        h.view_mut((n, n), (n, n)).copy_from(&(-e.transpose()));
        let hn = h.norm();
        let mut omegas: Vec<f64> = eigenvalues(&h)?
            .into_iter()
            .filter(|z: &Complex<f64>| z.im >= 0.0 && z.re.abs() <= 1e-9 * hn.max(1.0))
            .map(|z| z.im)
            .collect();
        if omegas.is_empty() {
            return Ok((lb, peak));
        }
        omegas.sort_by(f64::total_cmp);
        let mut improved = false;
        let mids: Vec<f64> = if omegas.len() == 1 { vec![omegas[0]] } else { omegas.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect() };
        for w in mids {
            let s = sigma_max(g, w);
            if s > lb {
                lb = s;
                peak = w;
                improved = true;
            }
        }
        if !improved {
            // rounding: the imaginary eigenvalues are spurious at this γ
            return Ok((lb, peak));
        }
    }
    Ok((lb, peak))
}
