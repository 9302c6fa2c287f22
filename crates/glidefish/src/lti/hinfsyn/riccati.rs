//! The H∞ Riccati equation AᵀX + XA − XGX + Q = 0 with an indefinite quadratic term.
//!
//! The LQ solver [`care`](super::super::care) needs G = BR⁻¹Bᵀ ≥ 0; in the H∞ equations
//! G = B₂B₂ᵀ − γ⁻²B₁B₁ᵀ (in general BR⁻¹Bᵀ with an indefinite R) has both signs. The method
//! is the same and does not need G ≥ 0: the stabilising solution spans the stable invariant
//! subspace of the Hamiltonian H = [A −G; −Q −Aᵀ], found with the matrix sign function
//! (Newton iteration Z ← (cZ + (cZ)⁻¹)/2 with Byers' determinant scaling, as in `care`,
//! here with an in-place Gauss–Jordan inverse: it is the inner loop of the γ-iteration) as
//! the kernel of sign(H) + I, which is the graph of X
//! whenever X exists; then Newton steps (A − GX)ᵀΔ + Δ(A − GX) = −Res(X) (exact linearisation
//! of the residual, valid for any symmetric G) polish it (graph by Householder QR). X is
//! accepted only if A − GX is Hurwitz; H with eigenvalues on or near the imaginary axis (the sign iteration meets a
//! singular iterate or does not settle) means no stabilising solution.

use nalgebra::DMatrix;

use super::super::lyapunov::{eigenvalues, lyapunov_unchecked, symmetrise};

/// Why the equation has no (acceptable) stabilising solution.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum RiccatiFailure {
    /// The sign iteration failed: H is singular, or has eigenvalues so close to the
    /// imaginary axis that the iteration does not settle (the text says which).
    Hamiltonian(String),
    /// The stable invariant subspace is not a graph (the text has σ_min/σ_max).
    NotGraph(String),
    /// The computed X does not make A − GX Hurwitz (its spectral abscissa).
    NotStabilising(f64),
    /// The relative residual stayed above the acceptance level.
    Residual(f64),
}

impl std::fmt::Display for RiccatiFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RiccatiFailure::Hamiltonian(s) | RiccatiFailure::NotGraph(s) => f.write_str(s),
            RiccatiFailure::NotStabilising(a) => write!(f, "the solution does not stabilise (closed-loop spectral abscissa {a:.3e})"),
            RiccatiFailure::Residual(r) => write!(f, "the relative residual {r:.3e} exceeds 1e-8"),
        }
    }
}

/// Relative residual above which a solution is refused (as in `care`).
const MAX_RELATIVE_RESIDUAL: f64 = 1e-8;
/// Newton refinement steps at most; each is one Lyapunov solve.
const MAX_NEWTON_STEPS: usize = 2;

/// Sign iterations at most. Scaled Newton needs ~log₂(1/δ) + 5 steps when the eigenvalues
/// closest to the axis have |Re λ|/|λ| ≈ δ.
const MAX_SIGN_ITERATIONS: usize = 60;
/// After this many steps a relative change still above [`STALL_CHANGE`] means the iteration
/// is not converging: eigenvalues on (or within rounding of) the imaginary axis. (Converging
/// runs on the test plants drop below 0.05 within 6–9 steps; on a Hamiltonian with
/// imaginary eigenvalues the change stays of order 1.)
const STALL_AFTER: usize = 14;
const STALL_CHANGE: f64 = 0.05;

/// In-place inverse of the n×n column-major matrix `a` by Gauss–Jordan elimination with
/// partial pivoting; returns ln|det a|, or `None` if a pivot is zero or the result is not finite.
fn invert_in_place(a: &mut [f64], n: usize, pivots: &mut [usize], col: &mut [f64]) -> Option<f64> {
    let mut logdet = 0.0;
    for k in 0..n {
        let mut p = k;
        let mut best = a[k + k * n].abs();
        for i in k + 1..n {
            let v = a[i + k * n].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if !(best > 0.0) || !best.is_finite() {
            return None;
        }
        pivots[k] = p;
        if p != k {
            for j in 0..n {
                a.swap(k + j * n, p + j * n);
            }
        }
        logdet += best.ln();
        let pinv = 1.0 / a[k + k * n];
        // the multipliers (column k), then column k of the eliminated identity
        for i in 0..n {
            col[i] = a[i + k * n];
            a[i + k * n] = 0.0;
        }
        a[k + k * n] = 1.0;
        for j in 0..n {
            let t = a[k + j * n] * pinv;
            a[k + j * n] = t;
            if t != 0.0 {
                let cj = &mut a[j * n..(j + 1) * n];
                for i in 0..n {
                    if i != k {
                        cj[i] -= col[i] * t;
                    }
                }
            }
        }
    }
    for k in (0..n).rev() {
        let p = pivots[k];
        if p != k {
            for i in 0..n {
                a.swap(i + k * n, i + p * n);
            }
        }
    }
    a.iter().all(|v| v.is_finite()).then_some(logdet)
}

/// sign(H) by the scaled Newton iteration (module text).
fn sign(h: &DMatrix<f64>) -> Result<DMatrix<f64>, RiccatiFailure> {
    let dim = h.nrows();
    let mut z = h.clone();
    let mut inv = vec![0.0; dim * dim];
    let mut pivots = vec![0usize; dim];
    let mut col = vec![0.0; dim];
    let mut scaling = true;
    let mut prev_change = f64::INFINITY;
    let mut diff = vec![0.0f64; dim];
    let mut size = vec![0.0f64; dim];
    for k in 1..=MAX_SIGN_ITERATIONS {
        inv.copy_from_slice(z.as_slice());
        let Some(logdet) = invert_in_place(&mut inv, dim, &mut pivots, &mut col) else {
            return Err(RiccatiFailure::Hamiltonian(format!(
                "the Hamiltonian matrix became singular in sign iteration {k}: an eigenvalue at or near 0, on the imaginary axis"
            )));
        };
        let c = if scaling { (-logdet / dim as f64).exp() } else { 1.0 };
        let (a, b) = (0.5 * c, 0.5 / c);
        diff.fill(0.0);
        size.fill(0.0);
        for (idx, (zv, iv)) in z.as_mut_slice().iter_mut().zip(&inv).enumerate() {
            let new = a * *zv + b * iv;
            diff[idx / dim] += (new - *zv).abs();
            size[idx / dim] += new.abs();
            *zv = new;
        }
        let change = diff.iter().fold(0.0f64, |m, v| m.max(*v)) / size.iter().fold(0.0f64, |m, v| m.max(*v));
        if !change.is_finite() {
            return Err(RiccatiFailure::Hamiltonian(format!("the sign iteration of the Hamiltonian diverged at step {k}")));
        }
        if change <= 1e-12 || (change < 1e-6 && change >= prev_change) {
            return Ok(z);
        }
        if change < 1e-2 {
            scaling = false;
        }
        if k >= STALL_AFTER && change > STALL_CHANGE {
            return Err(RiccatiFailure::Hamiltonian(format!(
                "the sign iteration of the Hamiltonian does not settle (relative change {change:.1e} after {k} steps): eigenvalues on or near the imaginary axis"
            )));
        }
        prev_change = change;
    }
    Err(RiccatiFailure::Hamiltonian(format!(
        "the sign iteration of the Hamiltonian did not converge in {MAX_SIGN_ITERATIONS} steps: eigenvalues near the imaginary axis"
    )))
}

/// The residual AᵀX + XA − XGX + Q and its size relative to the sum of the terms' norms.
fn residual(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> (DMatrix<f64>, f64) {
    let xa = x * a;
    let quad = x * g * x;
    let res = xa.transpose() + &xa - &quad + q;
    let denom = 2.0 * xa.norm() + quad.norm() + q.norm();
    let rel = if denom > 0.0 { res.norm() / denom } else { res.norm() };
    (symmetrise(&res), rel)
}

/// Solve [W₁₂; W₂₂ + I] X = −[W₁₁ + I; W₂₁] in least squares by Householder QR (the stable
/// invariant subspace of H is the kernel of W + I = sign(H) + I; it is the graph of X iff
/// the left-hand side has full column rank, judged by the diagonal of R).
fn graph(w: &DMatrix<f64>, n: usize) -> Result<DMatrix<f64>, RiccatiFailure> {
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n)).copy_from(&w.view((n, n), (n, n)));
    rhs.view_mut((0, 0), (n, n)).copy_from(&w.view((0, 0), (n, n)));
    rhs.view_mut((n, 0), (n, n)).copy_from(&w.view((n, 0), (n, n)));
    for i in 0..n {
        lhs[(n + i, i)] += 1.0;
        rhs[(i, i)] += 1.0;
    }
    let qr = lhs.qr();
    let r = qr.r();
    let dmax = (0..n).map(|i| r[(i, i)].abs()).fold(0.0, f64::max);
    let dmin = (0..n).map(|i| r[(i, i)].abs()).fold(f64::INFINITY, f64::min);
    if !(dmin > 1e-12 * dmax) {
        return Err(RiccatiFailure::NotGraph(format!(
            "the stable invariant subspace of the Hamiltonian is not the graph of a matrix (|r_min/r_max| = {:.1e})",
            dmin / dmax
        )));
    }
    let qtb = qr.q().transpose() * (-rhs);
    r.solve_upper_triangular(&qtb).filter(|x| x.iter().all(|v| v.is_finite())).ok_or_else(|| RiccatiFailure::NotGraph("the graph solve is singular".into()))
}

/// The stabilising solution X of AᵀX + XA − XGX + Q = 0 (G, Q symmetric, G of any sign), or
/// why there is none. `verify`: also refine X by Newton steps when its residual is above
/// 1e-12 and check that A − GX is Hurwitz (by its eigenvalues); without, the sign
/// iteration's convergence stands for stability (the γ-iteration's quick test; the final
/// γ is verified).
pub(crate) fn stabilising_solution(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>, verify: bool) -> Result<DMatrix<f64>, RiccatiFailure> {
    let n = a.nrows();
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    if h.iter().any(|v| !v.is_finite()) {
        return Err(RiccatiFailure::Hamiltonian("the Hamiltonian matrix has a non-finite entry".into()));
    }
    let w = sign(&h)?;
    let mut x = symmetrise(&graph(&w, n)?);
    let (mut res, mut rel) = residual(a, g, q, &x);
    if verify {
        for _ in 0..MAX_NEWTON_STEPS {
            if rel <= 1e-13 {
                break;
            }
            let acl = a - g * &x;
            let Ok(delta) = lyapunov_unchecked(&acl, &res) else { break };
            let xn = symmetrise(&(&x + delta));
            let (rn, reln) = residual(a, g, q, &xn);
            if !(reln < rel) {
                break;
            }
            x = xn;
            res = rn;
            rel = reln;
        }
    }
    if !(rel <= MAX_RELATIVE_RESIDUAL) {
        return Err(RiccatiFailure::Residual(rel));
    }
    if verify {
        let abscissa = eigenvalues(&(a - g * &x))
            .map_err(|e| RiccatiFailure::Hamiltonian(e.to_string()))?
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max);
        if !(abscissa < 0.0) {
            return Err(RiccatiFailure::NotStabilising(abscissa));
        }
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn gauss_jordan_inverse_matches() {
        let a = dmatrix![0.0, 2.0, 1.0, 0.5; 1.0, -1.0, 0.0, 3.0; 4.0, 0.0, 1.0, -2.0; 0.3, 0.2, -0.7, 1.0];
        let mut buf = a.as_slice().to_vec();
        let (mut piv, mut col) = (vec![0; 4], vec![0.0; 4]);
        let logdet = invert_in_place(&mut buf, 4, &mut piv, &mut col).unwrap();
        let inv = DMatrix::from_column_slice(4, 4, &buf);
        assert!((&a * &inv - DMatrix::<f64>::identity(4, 4)).amax() < 1e-14);
        assert!((logdet - a.determinant().abs().ln()).abs() < 1e-13);
        assert!(invert_in_place(&mut vec![1.0, 2.0, 2.0, 4.0], 2, &mut piv, &mut col).is_none());
    }

    #[test]
    fn scalar_equation_with_negative_quadratic_term() {
        // 2aX − gX² + q = 0 with g < 0: the stabilising root has a − gX < 0.
        for &(a, g, q) in &[(-2.0, -0.5, 1.0), (-1.0, 0.3, 2.0), (1.0, 1.0, 0.0), (-3.0, -1.0, 0.5)] {
            let x = stabilising_solution(&dmatrix![a], &dmatrix![g], &dmatrix![q], true).unwrap()[(0, 0)];
            assert!((2.0 * a * x - g * x * x + q).abs() < 1e-13, "a={a} g={g}: x={x}");
            assert!(a - g * x < 0.0);
        }
        // a > 0 with g < 0: a − gX = a + |g|X > 0 for X ≥ 0, and the other root is not
        // stabilising either (the discriminant a² + gq < 0 gives a Hamiltonian on the axis).
        assert!(stabilising_solution(&dmatrix![0.5], &dmatrix![-1.0], &dmatrix![1.0], true).is_err());
    }

    #[test]
    fn indefinite_matrix_equation_has_small_residual() {
        let a = dmatrix![-1.0, 2.0, 0.0; 0.0, -0.5, 1.0; 0.3, 0.0, -2.0];
        let b1 = dmatrix![1.0; 0.5; -0.2];
        let b2 = dmatrix![0.0, 1.0; 1.0, 0.0; 0.0, 0.3];
        let g = &b2 * b2.transpose() - &b1 * b1.transpose() * 0.25; // γ = 2
        let q = DMatrix::<f64>::identity(3, 3);
        let x = stabilising_solution(&a, &g, &q, true).unwrap();
        let (_, rel) = residual(&a, &g, &q, &x);
        assert!(rel < 1e-14, "{rel:e}");
        assert!(eigenvalues(&(&a - &g * &x)).unwrap().iter().all(|z| z.re < 0.0));
    }
}
