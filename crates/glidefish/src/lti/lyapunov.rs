//! Sylvester and Lyapunov equations by the Bartels–Stewart method, and the real Schur form
//! (with its 1×1/2×2 block structure) that the rest of the module uses for eigenvalues.
//!
//! Bartels–Stewart: with real Schur forms Aᵀ = U₁S₁U₁ᵀ and B = U₂T₂U₂ᵀ (S₁, T₂ upper
//! quasi-triangular), AX + XB = C becomes S₁ᵀY + YT₂ = U₁ᵀCU₂ with X = U₁YU₂ᵀ, which is solved
//! block by block (blocks of size 1 or 2, so each block equation has at most 4 unknowns and is
//! solved by Gaussian elimination with complete pivoting). O(n³) work.

use nalgebra::linalg::Schur;
use nalgebra::{Complex, DMatrix};

use super::LtiError;
use super::check;

/// A real Schur decomposition `M = Q T Qᵀ` with `T` upper quasi-triangular, and the diagonal
/// blocks of `T` as `(start, size)` with size 1 (real eigenvalue) or 2 (complex pair).
#[derive(Debug, Clone)]
pub(crate) struct RealSchur {
    pub q: DMatrix<f64>,
    pub t: DMatrix<f64>,
    pub blocks: Vec<(usize, usize)>,
}

impl RealSchur {
    /// The eigenvalues read off the diagonal blocks, in block order.
    pub fn eigenvalues(&self) -> Vec<Complex<f64>> {
        let t = &self.t;
        let mut out = Vec::with_capacity(t.nrows());
        for &(i, s) in &self.blocks {
            if s == 1 {
                out.push(Complex::new(t[(i, i)], 0.0));
            } else {
                let (a, b, c, d) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
                let mean = 0.5 * (a + d);
                let half = 0.5 * (a - d);
                let disc = half * half + b * c;
                if disc >= 0.0 {
                    let r = disc.sqrt();
                    out.push(Complex::new(mean + r, 0.0));
                    out.push(Complex::new(mean - r, 0.0));
                } else {
                    let r = (-disc).sqrt();
                    out.push(Complex::new(mean, r));
                    out.push(Complex::new(mean, -r));
                }
            }
        }
        out
    }
}

/// Real Schur decomposition via nalgebra (Francis double-shift QR), with the block structure
/// made explicit: negligible subdiagonal entries are set to zero, and a quasi-triangular form
/// with two adjacent non-zero subdiagonal entries (not converged) is reported as an error.
///
/// **Deflation.** nalgebra deflates a subdiagonal entry h once |h| ≤ ε(|t_ii| + |t_i+1,i+1|),
/// relative to its diagonal neighbours. Where those are far smaller than the matrix (eigenvalues
/// of 1e-4 in a matrix of norm 3e4, like the 22-state closed loop of the low-pass tracking
/// design), rounding keeps h above that bound and the iteration never ends. Then the QR is
/// repeated with a looser deflation tolerance (1e-14, 1e-12, 1e-10), entries below it are set
/// to zero, and the result is accepted only if it is backward stable, as LAPACK's is (the exact
/// Schur form of a matrix within p(n)·ε·‖M‖ of M, p a modest polynomial):
/// ‖M − Q T Qᵀ‖_F ≤ 100·n·ε·‖M‖_F, with Q orthogonal to the same bound (an entry zeroed that
/// mattered fails this test). On the tracking design's closed loops the accepted forms have
/// backward errors of 2e-13 (n = 18) and below. A matrix that converges at ε is decomposed
/// exactly as before.
pub(crate) fn real_schur(m: &DMatrix<f64>) -> Result<RealSchur, LtiError> {
    let n = m.nrows();
    debug_assert_eq!(n, m.ncols());
    let max_iter = 100 * n.max(4);
    // the QR iteration never ends on a non-finite matrix: refuse it first
    if let Some((i, v)) = m.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(LtiError::NonFinite { name: "the matrix of the Schur decomposition", row: i % n.max(1) + 1, col: i / n.max(1) + 1, value: *v });
    }
    let first = schur_at(m, f64::EPSILON, max_iter);
    if !matches!(first, Err(LtiError::NotConverged { .. })) {
        return first;
    }
    let bound = 100.0 * n as f64 * f64::EPSILON;
    let norm = m.norm();
    let mut worst = f64::NAN;
    for eps in [1e-14, 1e-12, 1e-10] {
        let Ok(s) = schur_at(m, eps, max_iter) else { continue };
        let backward = (m - &s.q * &s.t * s.q.transpose()).norm() / norm.max(f64::MIN_POSITIVE);
        let orthogonality = (s.q.transpose() * &s.q - DMatrix::<f64>::identity(n, n)).norm();
        let err = backward.max(orthogonality);
        if err <= bound {
            return Ok(s);
        }
        worst = if worst.is_nan() { err } else { worst.min(err) };
    }
    Err(match first {
        Err(LtiError::NotConverged { what, iterations, measure, residual, tolerance }) if worst.is_nan() => {
            LtiError::NotConverged { what, iterations, measure, residual, tolerance }
        }
        _ => LtiError::NotConverged {
            what: "real Schur decomposition (Francis QR, loosened deflation)",
            iterations: max_iter,
            measure: "relative backward error",
            residual: worst,
            tolerance: bound,
        },
    })
}

/// One Francis QR with deflation tolerance `eps` (relative to the diagonal neighbours), then
/// the block structure: entries below the subdiagonal, and subdiagonal entries within `eps`,
/// set to zero.
fn schur_at(m: &DMatrix<f64>, eps: f64, max_iter: usize) -> Result<RealSchur, LtiError> {
    let n = m.nrows();
    let not_converged = |measure, residual| LtiError::NotConverged {
        what: "real Schur decomposition (Francis QR)",
        iterations: max_iter,
        measure,
        residual,
        tolerance: eps,
    };
    let schur = Schur::try_new(m.clone(), eps, max_iter).ok_or(not_converged("iterations", f64::NAN))?;
    let (q, mut t) = schur.unpack();
    for j in 0..n {
        for i in (j + 2)..n {
            t[(i, j)] = 0.0;
        }
    }
    let mut blocks = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        let two = i + 1 < n && {
            let sub = t[(i + 1, i)].abs();
            let negligible = sub <= eps * (t[(i, i)].abs() + t[(i + 1, i + 1)].abs());
            if negligible {
                t[(i + 1, i)] = 0.0;
            }
            !negligible
        };
        if two {
            if i + 2 < n && t[(i + 2, i + 1)] != 0.0 {
                let sub2 = t[(i + 2, i + 1)].abs();
                if sub2 > eps * (t[(i + 1, i + 1)].abs() + t[(i + 2, i + 2)].abs()) {
                    return Err(not_converged("subdiagonal entry", sub2));
                }
                t[(i + 2, i + 1)] = 0.0;
            }
            blocks.push((i, 2));
            i += 2;
        } else {
            blocks.push((i, 1));
            i += 1;
        }
    }
    Ok(RealSchur { q, t, blocks })
}

/// Eigenvalues of a square matrix (real Schur form), sorted by real part, then imaginary part.
pub(crate) fn eigenvalues(m: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, LtiError> {
    let mut ev = real_schur(m)?.eigenvalues();
    sort_eigenvalues(&mut ev);
    Ok(ev)
}

pub(crate) fn sort_eigenvalues(ev: &mut [Complex<f64>]) {
    ev.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
}

/// Solve `s1ᵀ Y + Y t2 = F` in place (`f` becomes `Y`), for upper quasi-triangular `s1`, `t2`
/// with the given diagonal blocks.
fn solve_quasi_triangular(
    s1: &DMatrix<f64>,
    b1: &[(usize, usize)],
    t2: &DMatrix<f64>,
    b2: &[(usize, usize)],
    f: &mut DMatrix<f64>,
) -> Result<(), LtiError> {
    let scale = s1.amax().max(t2.amax());
    let small = f64::EPSILON * scale;
    for &(j0, q) in b2 {
        for &(i0, p) in b1 {
            // rhs = F_ij − S1[0..i0, i-block]ᵀ · Y[0..i0, j-block] − Y[i-block, 0..j0] · T2[0..j0, j-block]
            let mut rhs = f.view((i0, j0), (p, q)).clone_owned();
            if i0 > 0 {
                rhs -= s1.view((0, i0), (i0, p)).transpose() * f.view((0, j0), (i0, q));
            }
            if j0 > 0 {
                rhs -= f.view((i0, 0), (p, j0)) * t2.view((0, j0), (j0, q));
            }
            // Kronecker form of S1_iiᵀ Y + Y T2_jj = rhs, unknown vec(Y) (column-major, index c·p + r).
            let k = p * q;
            let mut m = [[0.0f64; 4]; 4];
            let mut v = [0.0f64; 4];
            for c in 0..q {
                for r in 0..p {
                    let row = c * p + r;
                    v[row] = rhs[(r, c)];
                    for r2 in 0..p {
                        m[row][c * p + r2] += s1[(i0 + r2, i0 + r)];
                    }
                    for c2 in 0..q {
                        m[row][c2 * p + r] += t2[(j0 + c2, j0 + c)];
                    }
                }
            }
            let y = solve_small(&mut m, &mut v, k, small, scale)?;
            for c in 0..q {
                for r in 0..p {
                    f[(i0 + r, j0 + c)] = y[c * p + r];
                }
            }
        }
    }
    Ok(())
}

/// Gaussian elimination with complete pivoting on a k×k system (k ≤ 4).
fn solve_small(m: &mut [[f64; 4]; 4], v: &mut [f64; 4], k: usize, small: f64, scale: f64) -> Result<[f64; 4], LtiError> {
    let mut perm = [0usize, 1, 2, 3]; // column permutation
    for col in 0..k {
        // complete pivot in the trailing block
        let (mut pr, mut pc, mut best) = (col, col, -1.0);
        for (r, row) in m.iter().enumerate().take(k).skip(col) {
            for (c, x) in row.iter().enumerate().take(k).skip(col) {
                if x.abs() > best {
                    best = x.abs();
                    pr = r;
                    pc = c;
                }
            }
        }
        if !(best > small) {
            return Err(LtiError::SingularSylvester { pivot: best.max(0.0), scale });
        }
        m.swap(col, pr);
        v.swap(col, pr);
        if pc != col {
            for row in m.iter_mut().take(k) {
                row.swap(col, pc);
            }
            perm.swap(col, pc);
        }
        for r in (col + 1)..k {
            let factor = m[r][col] / m[col][col];
            if factor != 0.0 {
                for c in col..k {
                    m[r][c] -= factor * m[col][c];
                }
                v[r] -= factor * v[col];
            }
        }
    }
    let mut z = [0.0f64; 4];
    for r in (0..k).rev() {
        let mut s = v[r];
        for c in (r + 1)..k {
            s -= m[r][c] * z[c];
        }
        z[r] = s / m[r][r];
    }
    let mut y = [0.0f64; 4];
    for c in 0..k {
        y[perm[c]] = z[c];
    }
    Ok(y)
}

/// Solves the Sylvester equation `A X + X B = C` (A n×n, B m×m, C n×m) by Bartels–Stewart.
///
/// Unique solvability needs λᵢ(A) + μⱼ(B) ≠ 0 for all eigenvalues; a (nearly) singular
/// equation returns [`LtiError::SingularSylvester`].
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::sylvester;
/// let a = dmatrix![1.0, 2.0; 0.0, 3.0];
/// let b = dmatrix![4.0];
/// let c = dmatrix![1.0; 1.0];
/// let x = sylvester(&a, &b, &c).unwrap();
/// assert!((&a * &x + &x * &b - &c).norm() < 1e-14);
/// ```
pub fn sylvester(a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>, LtiError> {
    check::non_empty("A", a)?;
    check::square("A", a)?;
    check::non_empty("B", b)?;
    check::square("B", b)?;
    check::shape("C", c, a.nrows(), b.nrows(), || {
        format!("A is {n}×{n} and B is {m}×{m}, so C must be {n}×{m}", n = a.nrows(), m = b.nrows())
    })?;
    check::finite("A", a)?;
    check::finite("B", b)?;
    check::finite("C", c)?;
    let sa = real_schur(&a.transpose())?; // Aᵀ = U1 S1 U1ᵀ
    let sb = real_schur(b)?; // B = U2 T2 U2ᵀ
    let mut f = sa.q.transpose() * c * &sb.q;
    solve_quasi_triangular(&sa.t, &sa.blocks, &sb.t, &sb.blocks, &mut f)?;
    Ok(&sa.q * f * sb.q.transpose())
}

/// Solves the continuous Lyapunov equation in control form, `Aᵀ X + X A + Q = 0`
/// (Q symmetric; the returned X is symmetrised). Stable A and Q ⪰ 0 give X ⪰ 0.
///
/// For the filter (observability-Gramian-dual) form `A X + X Aᵀ + Q = 0` pass `Aᵀ`.
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::lyapunov;
/// // scalar: 2·a·x + q = 0 → x = −q/(2a)
/// let x = lyapunov(&dmatrix![-2.0], &dmatrix![3.0]).unwrap();
/// assert!((x[(0, 0)] - 0.75).abs() < 1e-15);
/// ```
pub fn lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, LtiError> {
    check::non_empty("A", a)?;
    check::square("A", a)?;
    let n = a.nrows();
    check::shape("Q", q, n, n, || format!("A is {n}×{n}, so Q must be {n}×{n}"))?;
    check::finite("A", a)?;
    check::finite("Q", q)?;
    check::symmetric("Q", q, 1e-10)?;
    lyapunov_unchecked(a, q)
}

/// `Aᵀ X + X A + Q = 0` without input checks (one Schur decomposition of A).
pub(crate) fn lyapunov_unchecked(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, LtiError> {
    let s = match real_schur(a) {
        Ok(s) => s,
        Err(e) => return kronecker_fallback(a, q).ok_or(e),
    };
    // Aᵀ = U Tᵀ Uᵀ: Tᵀ Y + Y T = −Uᵀ Q U, X = U Y Uᵀ
    let mut f = -(s.q.transpose() * q * &s.q);
    solve_quasi_triangular(&s.t, &s.blocks, &s.t, &s.blocks, &mut f)?;
    let x = &s.q * f * s.q.transpose();
    Ok(symmetrise(&x))
}

/// Fallback when the Schur decomposition fails: the Kronecker system (n ≤ 30).
fn kronecker_fallback(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    if a.nrows() > 30 {
        return None;
    }
    sylvester_kronecker(&a.transpose(), a, &(-q)).map(|x| symmetrise(&x))
}

/// Solves `A X + X B = C` through the Kronecker form `(I ⊗ A + Bᵀ ⊗ I) vec X = vec C` by LU.
/// O((nm)³): for cross-checks and small fallbacks only.
pub(crate) fn sylvester_kronecker(a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let (n, m) = (a.nrows(), b.nrows());
    let mut k = DMatrix::<f64>::zeros(n * m, n * m);
    for col in 0..m {
        for i in 0..n {
            for j in 0..n {
                k[(col * n + i, col * n + j)] += a[(i, j)];
            }
        }
        for c2 in 0..m {
            let bb = b[(c2, col)];
            if bb != 0.0 {
                for i in 0..n {
                    k[(col * n + i, c2 * n + i)] += bb;
                }
            }
        }
    }
    let rhs = DMatrix::from_column_slice(n * m, 1, c.as_slice());
    let x = k.lu().solve(&rhs)?;
    if x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some(DMatrix::from_column_slice(n, m, x.as_slice()))
}

pub(crate) fn symmetrise(x: &DMatrix<f64>) -> DMatrix<f64> {
    (x + x.transpose()) * 0.5
}

#[cfg(test)]
mod tests {
    use super::super::test_systems::Rng;
    use super::*;

    #[test]
    fn schur_reconstructs_and_blocks_are_consistent() {
        let mut rng = Rng::new(7);
        for n in 1..=25 {
            let a = rng.matrix(n, n);
            let s = real_schur(&a).unwrap();
            let back = &s.q * &s.t * s.q.transpose();
            assert!((back - &a).norm() <= 1e-12 * a.norm(), "n = {n}");
            assert_eq!(s.blocks.iter().map(|b| b.1).sum::<usize>(), n);
            let ev = s.eigenvalues();
            let trace: f64 = ev.iter().map(|z| z.re).sum();
            assert!((trace - a.trace()).abs() < 1e-10 * (1.0 + a.norm()));
        }
    }

    #[test]
    fn sylvester_matches_kronecker_on_random_systems() {
        let mut rng = Rng::new(11);
        for (n, m) in [(1, 1), (2, 3), (3, 2), (5, 5), (8, 3), (12, 12), (20, 7)] {
            let a = rng.matrix(n, n);
            let b = rng.matrix(m, m) + DMatrix::identity(m, m) * 3.0; // keep λ(A)+μ(B) away from 0
            let c = rng.matrix(n, m);
            let x = sylvester(&a, &b, &c).unwrap();
            let res = (&a * &x + &x * &b - &c).norm();
            assert!(res <= 1e-12 * (a.norm() + b.norm()) * x.norm().max(1.0), "{n}×{m}: residual {res:e}");
            let xk = sylvester_kronecker(&a, &b, &c).unwrap();
            assert!((&x - &xk).norm() <= 1e-9 * xk.norm().max(1.0), "{n}×{m}");
        }
    }

    #[test]
    fn lyapunov_residual_on_stable_random_systems() {
        let mut rng = Rng::new(3);
        for n in [1, 2, 3, 6, 10, 20, 30] {
            let a = rng.stable_matrix(n);
            let f = rng.matrix(n, n);
            let q = f.transpose() * &f;
            let x = lyapunov(&a, &q).unwrap();
            let res = (a.transpose() * &x + &x * &a + &q).norm();
            let scale = 2.0 * a.norm() * x.norm() + q.norm();
            assert!(res <= 1e-13 * scale, "n = {n}: relative residual {:e}", res / scale);
            assert_eq!(x, x.transpose());
        }
    }

    #[test]
    fn singular_sylvester_is_reported() {
        // λ(A) = 1, μ(B) = −1: AX + XB = C is singular.
        let a = DMatrix::from_element(1, 1, 1.0);
        let b = DMatrix::from_element(1, 1, -1.0);
        let c = DMatrix::from_element(1, 1, 1.0);
        assert!(matches!(sylvester(&a, &b, &c), Err(LtiError::SingularSylvester { .. })));
    }
}
