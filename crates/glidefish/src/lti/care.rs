//! Continuous algebraic Riccati equations (CARE), control and filter forms.
//!
//! Method (see also `docs/lti.md`):
//!
//! 1. The cross term is removed, Ã = A − BR⁻¹Sᵀ, G = BR⁻¹Bᵀ, Q̃ = Q − SR⁻¹Sᵀ (R⁻¹ through
//!    a Cholesky factor), and the Hamiltonian H = [Ã −G; −Q̃ −Ãᵀ] is formed.
//!    If the solution's expected size is beyond 2^±20 (e.g. B = 1e-200 against R = 1e-300),
//!    the Hamiltonian is balanced first: with σ a power of two near that size, the
//!    equivalent equation in P̃ = P/σ (G → σG, Q̃ → Q̃/σ, the similarity diag(I, σI) of H) is
//!    solved, and P = σP̃.
//! 2. Its matrix sign function W = sign(H) is computed by the Newton iteration
//!    Z ← (cZ + (cZ)⁻¹)/2 with Byers' determinant scaling c = |det Z|^(−1/2n) (scaling is
//!    switched off once the iteration is close, so that the final steps converge quadratically).
//! 3. The stable invariant subspace of H is the kernel of W + I, which is the graph of the
//!    stabilising solution: [W₁₂; W₂₂ + I] P = −[W₁₁ + I; W₂₁], solved in least squares by SVD.
//!    A rank-deficient left-hand side means the stable subspace is not a graph: no stabilising
//!    solution.
//! 4. P is symmetrised and refined by Newton–Kleinman steps in defect-correction form,
//!    (A − BK)ᵀΔ + Δ(A − BK) = −Res(P), P ← P + Δ (a Lyapunov solve by Bartels–Stewart), kept
//!    only while the residual decreases.
//! 5. The closed loop A − BK must be Hurwitz; otherwise, and whenever a step above fails, the
//!    PBH test and the Hamiltonian's eigenvalues are examined to say why there is no stabilising
//!    solution.
//!
//! The filter form AP + PAᵀ − PCᵀR⁻¹CP + Q = 0 (eq 6.36) is solved as the dual control problem
//! (Aᵀ, Cᵀ, Q, R), H = PCᵀR⁻¹ = Kᵀ, closed loop A − HC.

use nalgebra::{Cholesky, Complex, DMatrix, Dyn};

use super::check;
use super::lyapunov::{eigenvalues, lyapunov_unchecked, symmetrise};
use super::structure::pbh_modes;
use super::LtiError;

/// Tuning of the CARE solver. `CareParams::default()` suits problems of up to ~50 states.
#[derive(Debug, Clone, PartialEq)]
pub struct CareParams {
    /// Maximum number of sign-function iterations (default 100).
    pub max_sign_iterations: usize,
    /// The sign iteration stops when ‖Z_{k+1} − Z_k‖₁ ≤ tol · ‖Z_{k+1}‖₁ (default 1e-12), or when
    /// the change stops decreasing below 1e-6 (rounding floor).
    pub sign_tolerance: f64,
    /// Maximum number of Newton–Kleinman refinement steps (default 3; usually 1–2 are taken).
    pub max_newton_steps: usize,
    /// Relative asymmetry ‖M − Mᵀ‖_F/‖M‖_F allowed for Q and R (default 1e-10); they are then
    /// symmetrised.
    pub symmetry_tolerance: f64,
    /// A solution whose relative residual exceeds this is reported as
    /// [`LtiError::NotConverged`] (default 1e-8).
    pub max_relative_residual: f64,
}

impl Default for CareParams {
    fn default() -> Self {
        CareParams {
            max_sign_iterations: 100,
            sign_tolerance: 1e-12,
            max_newton_steps: 3,
            symmetry_tolerance: 1e-10,
            max_relative_residual: 1e-8,
        }
    }
}

/// Size of the Riccati residual at the returned solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Residual {
    /// ‖Res(P)‖_F, the Frobenius norm of the equation's left-hand side.
    pub frobenius: f64,
    /// ‖Res(P)‖_F / (‖AᵀP‖_F + ‖PA‖_F + ‖(PB+S)R⁻¹(BᵀP+Sᵀ)‖_F + ‖Q‖_F) (for S = 0 the third
    /// term is ‖PBR⁻¹BᵀP‖_F; in the filter form ‖AP‖ + ‖PAᵀ‖ + ‖PCᵀR⁻¹CP‖ + ‖Q‖).
    pub relative: f64,
}

/// The stabilising solution of a CARE.
#[derive(Debug, Clone, PartialEq)]
pub struct CareSolution {
    /// The stabilising solution P (n×n, symmetric).
    pub p: DMatrix<f64>,
    /// Control form: K = R⁻¹(BᵀP + Sᵀ) (m×n), closed loop A − BK.
    /// Filter form: H = PCᵀR⁻¹ (n×p), closed loop A − HC.
    pub gain: DMatrix<f64>,
    pub residual: Residual,
    /// Eigenvalues of the closed loop, sorted by real part (all have negative real parts).
    pub eig_closed: Vec<Complex<f64>>,
    /// Sign-function iterations taken.
    pub sign_iterations: usize,
    /// Newton–Kleinman refinement steps kept.
    pub newton_steps: usize,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Form {
    Control,
    Filter,
}

/// Solves the control-form CARE AᵀP + PA − (PB+S)R⁻¹(BᵀP+Sᵀ) + Q = 0 for its stabilising
/// solution, with default [`CareParams`]. `s` is the optional n×m cross term.
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::care;
/// // double integrator, Q = I, R = 1: P = [√3 1; 1 √3]
/// let a = dmatrix![0.0, 1.0; 0.0, 0.0];
/// let b = dmatrix![0.0; 1.0];
/// let sol = care(&a, &b, &dmatrix![1.0, 0.0; 0.0, 1.0], &dmatrix![1.0], None).unwrap();
/// let s3 = 3f64.sqrt();
/// assert!((&sol.p - dmatrix![s3, 1.0; 1.0, s3]).norm() < 1e-12);
/// assert!((&sol.gain - dmatrix![1.0, s3]).norm() < 1e-12);
/// assert!(sol.residual.relative < 1e-14);
/// assert!(sol.eig_closed.iter().all(|z| z.re < 0.0));
/// ```
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
) -> Result<CareSolution, LtiError> {
    care_with_params(a, b, q, r, s, &CareParams::default())
}

/// [`care`] with explicit solver parameters.
pub fn care_with_params(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
    params: &CareParams,
) -> Result<CareSolution, LtiError> {
    check::non_empty("A", a)?;
    check::square("A", a)?;
    let n = a.nrows();
    check::non_empty("B", b)?;
    check::shape("B", b, n, b.ncols(), || format!("A is {n}×{n}, so B must have {n} rows"))?;
    let m = b.ncols();
    check::shape("Q", q, n, n, || format!("A is {n}×{n}, so Q must be {n}×{n}"))?;
    check::shape("R", r, m, m, || format!("B is {n}×{m}, so R must be {m}×{m}"))?;
    if let Some(s) = s {
        check::shape("S", s, n, m, || format!("B is {n}×{m}, so S must be {n}×{m}"))?;
    }
    check::finite("A", a)?;
    check::finite("B", b)?;
    check::finite("Q", q)?;
    check::finite("R", r)?;
    if let Some(s) = s {
        check::finite("S", s)?;
    }
    check::symmetric("Q", q, params.symmetry_tolerance)?;
    check::symmetric("R", r, params.symmetry_tolerance)?;
    let chol = check::positive_definite("R", r)?;
    solve(a, b, &symmetrise(q), &chol, s, params, Form::Control)
}

/// Solves the filter-form CARE AP + PAᵀ − PCᵀR⁻¹CP + Q = 0 (dissertation eq 6.36) for its
/// stabilising solution; the gain is the observer/Kalman gain H = PCᵀR⁻¹ (eq 6.37) and the
/// closed loop is A − HC.
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::care_filter;
/// // scalar: 2ap − p²c²/r + q = 0 → p = r(a + √(a² + c²q/r))/c²
/// let sol = care_filter(&dmatrix![1.0], &dmatrix![2.0], &dmatrix![3.0], &dmatrix![0.5]).unwrap();
/// let p = 0.5 * (1.0 + (1.0f64 + 4.0 * 3.0 / 0.5).sqrt()) / 4.0;
/// assert!((sol.p[(0, 0)] - p).abs() < 1e-14);
/// assert!((sol.gain[(0, 0)] - p * 2.0 / 0.5).abs() < 1e-13);
/// ```
pub fn care_filter(a: &DMatrix<f64>, c: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<CareSolution, LtiError> {
    care_filter_with_params(a, c, q, r, &CareParams::default())
}

/// [`care_filter`] with explicit solver parameters.
pub fn care_filter_with_params(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    params: &CareParams,
) -> Result<CareSolution, LtiError> {
    check::non_empty("A", a)?;
    check::square("A", a)?;
    let n = a.nrows();
    check::non_empty("C", c)?;
    check::shape("C", c, c.nrows(), n, || format!("A is {n}×{n}, so C must have {n} columns"))?;
    let p = c.nrows();
    check::shape("Q", q, n, n, || format!("A is {n}×{n}, so Q must be {n}×{n}"))?;
    check::shape("R", r, p, p, || format!("C is {p}×{n}, so R must be {p}×{p}"))?;
    check::finite("A", a)?;
    check::finite("C", c)?;
    check::finite("Q", q)?;
    check::finite("R", r)?;
    check::symmetric("Q", q, params.symmetry_tolerance)?;
    check::symmetric("R", r, params.symmetry_tolerance)?;
    let chol = check::positive_definite("R", r)?;
    let mut sol = solve(&a.transpose(), &c.transpose(), &symmetrise(q), &chol, None, params, Form::Filter)?;
    sol.gain = sol.gain.transpose();
    Ok(sol)
}

/// Residual and gain of the control-form equation at P.
struct Evaluation {
    res: DMatrix<f64>,
    gain: DMatrix<f64>,
    residual: Residual,
}

fn evaluate(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    chol: &Cholesky<f64, Dyn>,
    s: Option<&DMatrix<f64>>,
    p: &DMatrix<f64>,
) -> Evaluation {
    let atp = a.transpose() * p;
    let pa = atp.transpose();
    let mut l = p * b; // PB + S (n×m)
    if let Some(s) = s {
        l += s;
    }
    let gain = chol.solve(&l.transpose()); // K = R⁻¹(BᵀP + Sᵀ)
    let quad = &l * &gain;
    let res = &atp + &pa - &quad + q;
    let frobenius = res.norm();
    let denom = atp.norm() + pa.norm() + quad.norm() + q.norm();
    let relative = if denom > 0.0 { frobenius / denom } else { frobenius };
    Evaluation { res: symmetrise(&res), gain, residual: Residual { frobenius, relative } }
}

fn solve(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    chol: &Cholesky<f64, Dyn>,
    s: Option<&DMatrix<f64>>,
    params: &CareParams,
    form: Form,
) -> Result<CareSolution, LtiError> {
    let n = a.nrows();
    // Remove the cross term: Ã = A − BR⁻¹Sᵀ, Q̃ = Q − SR⁻¹Sᵀ, G = BR⁻¹Bᵀ (via R = LLᵀ).
    let l = chol.l();
    let w = l.solve_lower_triangular(&b.transpose()).expect("L is non-singular"); // L⁻¹Bᵀ
    let g = w.transpose() * &w;
    let (at, qt) = match s {
        Some(s) => {
            let v = l.solve_lower_triangular(&s.transpose()).expect("L is non-singular"); // L⁻¹Sᵀ
            (a - w.transpose() * &v, q - v.transpose() * &v)
        }
        None => (a.clone(), q.clone()),
    };
    let sigma = balancing(&at, &g, &qt);
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(&at);
    h.view_mut((0, n), (n, n)).copy_from(&(-&g * sigma));
    h.view_mut((n, 0), (n, n)).copy_from(&(-symmetrise(&qt) / sigma));
    h.view_mut((n, n), (n, n)).copy_from(&(-at.transpose()));
    if let Some((i, v)) = h.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(LtiError::NonFinite { name: "the Hamiltonian matrix", row: i % (2 * n) + 1, col: i / (2 * n) + 1, value: *v });
    }

    let attempt = || -> Result<CareSolution, LtiError> {
        let (wsign, sign_iterations) = sign_function(&h, params)?;
        let p0 = graph_solution(&wsign, n)?;
        let mut p = symmetrise(&p0) * sigma;
        let mut ev = evaluate(a, b, q, chol, s, &p);
        let mut newton_steps = 0;
        for _ in 0..params.max_newton_steps {
            if ev.residual.relative <= 4.0 * f64::EPSILON {
                break;
            }
            let acl = a - b * &ev.gain;
            let delta = match lyapunov_unchecked(&acl, &ev.res) {
                Ok(d) => d,
                Err(_) => break,
            };
            let pn = symmetrise(&(&p + delta));
            let en = evaluate(a, b, q, chol, s, &pn);
            if !(en.residual.frobenius < ev.residual.frobenius) {
                break;
            }
            p = pn;
            ev = en;
            newton_steps += 1;
        }
        let acl = a - b * &ev.gain;
        let eig_closed = eigenvalues(&acl)?;
        let abscissa = eig_closed.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
        if !(abscissa < 0.0) {
            return Err(LtiError::NoStabilisingSolution {
                reason: format!(
                    "the computed solution does not stabilise: the closed loop has an eigenvalue with real part {abscissa:.3e}"
                ),
            });
        }
        if !(ev.residual.relative <= params.max_relative_residual) {
            return Err(LtiError::NotConverged {
                what: "Riccati solution (sign function + Newton–Kleinman)",
                iterations: sign_iterations + newton_steps,
                measure: "relative residual",
                residual: ev.residual.relative,
                tolerance: params.max_relative_residual,
            });
        }
        Ok(CareSolution { p, gain: ev.gain, residual: ev.residual, eig_closed, sign_iterations, newton_steps })
    };
    attempt().map_err(|e| match diagnose(a, b, &h, form) {
        Some(reason) => LtiError::NoStabilisingSolution { reason },
        None => e,
    })
}

/// The balancing factor σ of the Hamiltonian (module text, step 1): the power of two nearest
/// the size p = (a + √(a² + gq))/g of the solution of the scalar equation 2ap − gp² + q = 0
/// with a = ‖Ã‖_F, g = ‖G‖_F, q = ‖Q̃‖_F (≈ √(q/g) when gq dominates, ≈ 2a/g when a does),
/// if it lies beyond 2^±20; else 1 (a well-scaled equation is solved as it is given).
fn balancing(a: &DMatrix<f64>, g: &DMatrix<f64>, qt: &DMatrix<f64>) -> f64 {
    let (an, gn, qn) = (a.norm(), g.norm(), qt.norm());
    if !(gn > 0.0 && qn > 0.0 && an.is_finite() && gn.is_finite() && qn.is_finite()) {
        return 1.0;
    }
    // log2 of (a + hypot(a, √g·√q)) / g, without overflow
    let root = an.hypot(gn.sqrt() * qn.sqrt());
    let e = ((an + root).log2() - gn.log2()).round();
    if e.is_finite() && e.abs() > 20.0 {
        2f64.powi((e as i32).clamp(-1000, 1000))
    } else {
        1.0
    }
}

/// Newton iteration for sign(H) with determinant scaling.
fn sign_function(h: &DMatrix<f64>, params: &CareParams) -> Result<(DMatrix<f64>, usize), LtiError> {
    let dim = h.nrows();
    let mut z = h.clone();
    let mut scaling = true;
    let mut prev_change = f64::INFINITY;
    let mut change = f64::INFINITY;
    for k in 1..=params.max_sign_iterations {
        let lu = z.clone().lu();
        let u = lu.u();
        let mut logdet = 0.0;
        for i in 0..dim {
            logdet += u[(i, i)].abs().ln();
        }
        let zinv = match lu.try_inverse() {
            Some(zi) if logdet.is_finite() && zi.iter().all(|v| v.is_finite()) => zi,
            _ => {
                return Err(LtiError::NoStabilisingSolution {
                    reason: format!(
                        "the Hamiltonian matrix became singular in sign iteration {k}: it has an eigenvalue at or near 0, on the imaginary axis"
                    ),
                })
            }
        };
        let c = if scaling { (-logdet / dim as f64).exp() } else { 1.0 };
        let znew = (&z * c + zinv * (1.0 / c)) * 0.5;
        if !znew.iter().all(|v| v.is_finite()) {
            return Err(LtiError::NotConverged {
                what: "matrix sign function of the Hamiltonian",
                iterations: k,
                measure: "non-finite iterate",
                residual: f64::INFINITY,
                tolerance: params.sign_tolerance,
            });
        }
        change = norm1(&(&znew - &z)) / norm1(&znew);
        z = znew;
        if change <= params.sign_tolerance {
            return Ok((z, k));
        }
        if change < 1e-2 {
            scaling = false;
        }
        if change < 1e-6 && change >= prev_change {
            // rounding floor reached: further steps do not improve Z
            return Ok((z, k));
        }
        prev_change = change;
    }
    if change < 1e-6 {
        return Ok((z, params.max_sign_iterations));
    }
    Err(LtiError::NotConverged {
        what: "matrix sign function of the Hamiltonian",
        iterations: params.max_sign_iterations,
        measure: "relative change ‖Z_{k+1} − Z_k‖₁/‖Z_{k+1}‖₁",
        residual: change,
        tolerance: params.sign_tolerance,
    })
}

/// The 1-norm (largest column sum of magnitudes).
pub(crate) fn norm1(m: &DMatrix<f64>) -> f64 {
    m.column_iter().map(|c| c.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// Iteration cap of the SVD of [`graph_solution`].
const GRAPH_SVD_MAX_ITERATIONS: usize = 10_000;

/// Solve [W₁₂; W₂₂ + I] P = −[W₁₁ + I; W₂₁] in least squares (SVD), refusing a rank-deficient
/// left-hand side (the stable invariant subspace is then not the graph of any P).
fn graph_solution(w: &DMatrix<f64>, n: usize) -> Result<DMatrix<f64>, LtiError> {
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
    let not_converged = || LtiError::NotConverged {
        what: "singular value decomposition of the stable subspace",
        iterations: GRAPH_SVD_MAX_ITERATIONS,
        measure: "iterations",
        residual: f64::NAN,
        tolerance: f64::EPSILON,
    };
    if !lhs.iter().chain(rhs.iter()).all(|v| v.is_finite()) {
        return Err(not_converged());
    }
    let svd = nalgebra::linalg::SVD::try_new(lhs, true, true, 5.0 * f64::EPSILON, GRAPH_SVD_MAX_ITERATIONS).ok_or_else(not_converged)?;
    let smax = svd.singular_values.max();
    let smin = svd.singular_values.min();
    if !(smin > 1e-12 * smax) {
        return Err(LtiError::NoStabilisingSolution {
            reason: format!(
                "the stable invariant subspace of the Hamiltonian is not the graph of a matrix (σ_min/σ_max = {:.1e})",
                smin / smax
            ),
        });
    }
    let p = svd.solve(&(-rhs), 0.0).map_err(|e| LtiError::NoStabilisingSolution { reason: e.to_string() })?;
    Ok(p)
}

/// Why there is no stabilising solution, if the structure says so (PBH test on the pair; the
/// Hamiltonian's eigenvalues on the imaginary axis).
fn diagnose(a: &DMatrix<f64>, b: &DMatrix<f64>, h: &DMatrix<f64>, form: Form) -> Option<String> {
    let fmt = |zs: &[Complex<f64>]| {
        zs.iter()
            .map(|z| if z.im == 0.0 { format!("{:.6}", z.re) } else { format!("{:.6}{:+.6}i", z.re, z.im) })
            .collect::<Vec<_>>()
            .join(", ")
    };
    if let Ok(modes) = pbh_modes(a, b, false) {
        if !modes.is_empty() {
            return Some(match form {
                Form::Control => format!(
                    "the pair (A, B) is not stabilisable: the eigenvalue(s) {} of A (real part ≥ 0) are uncontrollable (PBH test)",
                    fmt(&modes)
                ),
                Form::Filter => format!(
                    "the pair (A, C) is not detectable: the eigenvalue(s) {} of A (real part ≥ 0) are unobservable (PBH test)",
                    fmt(&modes)
                ),
            });
        }
    }
    if let Ok(ev) = eigenvalues(h) {
        let hn = h.norm();
        let on_axis: Vec<Complex<f64>> = ev.into_iter().filter(|z| z.re.abs() <= 1e-8 * hn).collect();
        if !on_axis.is_empty() {
            return Some(match form {
                Form::Control => format!(
                    "the Hamiltonian matrix has eigenvalues on the imaginary axis ({}; |Re| ≤ 1e-8·‖H‖): (Q, A) has an unobservable mode on the imaginary axis",
                    fmt(&on_axis)
                ),
                Form::Filter => format!(
                    "the Hamiltonian matrix has eigenvalues on the imaginary axis ({}; |Re| ≤ 1e-8·‖H‖): (A, Q) has a mode on the imaginary axis that the process noise does not excite",
                    fmt(&on_axis)
                ),
            });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::super::test_systems::{care_problems, Form as TForm};
    use super::*;
    use nalgebra::dmatrix;

    fn solve_problem(pb: &super::super::test_systems::Problem) -> CareSolution {
        match pb.form {
            TForm::Control => care(&pb.a, &pb.b, &pb.q, &pb.r, pb.s.as_ref()),
            TForm::Filter => care_filter(&pb.a, &pb.b, &pb.q, &pb.r),
        }
        .unwrap_or_else(|e| panic!("n = {}: {e}", pb.a.nrows()))
    }

    /// Residual of the filter form evaluated directly (not through the dual).
    fn filter_residual(a: &DMatrix<f64>, c: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>, p: &DMatrix<f64>) -> f64 {
        let rinv = r.clone().try_inverse().unwrap();
        let quad = p * c.transpose() * &rinv * c * p;
        let res = a * p + p * a.transpose() - &quad + q;
        res.norm() / ((a * p).norm() + (p * a.transpose()).norm() + quad.norm() + q.norm())
    }

    #[test]
    fn random_systems_have_small_residuals_and_stable_closed_loops() {
        let problems = care_problems();
        assert!(problems.len() >= 20);
        assert!(problems.iter().any(|p| p.s.is_some()) && problems.iter().any(|p| p.form == TForm::Filter));
        let mut worst = 0.0f64;
        for pb in &problems {
            let n = pb.a.nrows();
            let sol = solve_problem(pb);
            assert_eq!(sol.p, sol.p.transpose(), "P symmetric");
            assert!(sol.residual.relative < 1e-10, "n = {n}: relative residual {:e}", sol.residual.relative);
            assert!(sol.eig_closed.iter().all(|z| z.re < 0.0), "n = {n}: {:?}", sol.eig_closed);
            assert_eq!(sol.eig_closed.len(), n);
            match pb.form {
                TForm::Control => {
                    // gain and closed loop as documented
                    let mut l = &sol.p * &pb.b;
                    if let Some(s) = &pb.s {
                        l += s;
                    }
                    let k = pb.r.clone().try_inverse().unwrap() * l.transpose();
                    assert!((&k - &sol.gain).norm() <= 1e-9 * k.norm().max(1.0));
                }
                TForm::Filter => {
                    let rel = filter_residual(&pb.a, &pb.b, &pb.q, &pb.r, &sol.p);
                    assert!(rel < 1e-10, "filter n = {n}: {rel:e}");
                    let h = &sol.p * pb.b.transpose() * pb.r.clone().try_inverse().unwrap();
                    assert!((&h - &sol.gain).norm() <= 1e-9 * h.norm().max(1.0));
                    let ev = eigenvalues(&(&pb.a - &h * &pb.b)).unwrap();
                    assert!(ev.iter().all(|z| z.re < 0.0));
                }
            }
            worst = worst.max(sol.residual.relative);
        }
        eprintln!("worst relative residual over {} random systems: {worst:.3e}", problems.len());
    }

    #[test]
    fn scalar_case_in_closed_form() {
        // 2ap − (pb + s)²/r + q = 0 ⇔ b²p² + 2(bs − ar)p + (s² − qr) = 0; the stabilising root
        // (closed loop a − b(bp + s)/r < 0) is p = (ar − bs + √((ar − bs)² + b²(qr − s²)))/b².
        for &(a, b, q, r, s) in &[(1.0, 1.0, 1.0, 1.0, 0.0), (-2.0, 0.5, 3.0, 2.0, 0.0), (0.7, -1.3, 2.0, 0.4, 0.5), (3.0, 2.0, 0.0, 1.0, 0.0)] {
            let disc: f64 = (a * r - b * s) * (a * r - b * s) + b * b * (q * r - s * s);
            let p = (a * r - b * s + disc.sqrt()) / (b * b);
            let sm = if s != 0.0 { Some(dmatrix![s]) } else { None };
            let sol = care(&dmatrix![a], &dmatrix![b], &dmatrix![q], &dmatrix![r], sm.as_ref()).unwrap();
            assert!((sol.p[(0, 0)] - p).abs() <= 1e-13 * p.abs().max(1.0), "a={a}: {} vs {p}", sol.p[(0, 0)]);
            let k = (b * p + s) / r;
            assert!((sol.gain[(0, 0)] - k).abs() <= 1e-13 * k.abs().max(1.0));
            assert!((sol.eig_closed[0].re - (a - b * k)).abs() <= 1e-13 * (a - b * k).abs().max(1.0));
            assert!(sol.eig_closed[0].re < 0.0);
        }
        // Q = 0 with an unstable A: P mirrors the unstable pole, p = 2a r / b².
        let sol = care(&dmatrix![3.0], &dmatrix![2.0], &dmatrix![0.0], &dmatrix![1.0], None).unwrap();
        assert!((sol.p[(0, 0)] - 1.5).abs() < 1e-14);
        assert!((sol.eig_closed[0].re + 3.0).abs() < 1e-13);
    }

    #[test]
    fn unstabilisable_pair_is_reported() {
        let a = dmatrix![1.0, 0.0; 0.0, -1.0];
        let b = dmatrix![0.0; 1.0];
        let e = care(&a, &b, &DMatrix::identity(2, 2), &dmatrix![1.0], None).unwrap_err();
        match &e {
            LtiError::NoStabilisingSolution { reason } => {
                assert!(reason.contains("not stabilisable"), "{reason}");
                assert!(reason.contains("1.000000"), "{reason}");
            }
            other => panic!("expected NoStabilisingSolution, got {other:?}"),
        }
        assert!(e.to_string().starts_with("no stabilising solution"));
        // the dual: an unobservable unstable mode in the filter form
        let e = care_filter(&a, &dmatrix![0.0, 1.0], &DMatrix::identity(2, 2), &dmatrix![1.0]).unwrap_err();
        assert!(matches!(&e, LtiError::NoStabilisingSolution { reason } if reason.contains("not detectable")), "{e}");
    }

    #[test]
    fn imaginary_axis_and_marginal_cases_are_reported() {
        // an uncontrolled undamped oscillator: not stabilisable (eigenvalues ±i)
        let a = dmatrix![0.0, 1.0, 0.0; -1.0, 0.0, 0.0; 0.0, 0.0, 0.0];
        let b = dmatrix![0.0; 0.0; 1.0];
        let e = care(&a, &b, &DMatrix::identity(3, 3), &dmatrix![1.0], None).unwrap_err();
        assert!(matches!(&e, LtiError::NoStabilisingSolution { reason } if reason.contains("not stabilisable")), "{e}");
        // controllable, but Q does not see the oscillator: Hamiltonian eigenvalues on the axis
        let a = dmatrix![0.0, 1.0; -1.0, 0.0];
        let b = dmatrix![0.0; 1.0];
        let e = care(&a, &b, &DMatrix::zeros(2, 2), &dmatrix![1.0], None).unwrap_err();
        assert!(matches!(&e, LtiError::NoStabilisingSolution { reason } if reason.contains("imaginary axis")), "{e}");
    }

    #[test]
    fn input_errors_name_the_matrix() {
        let a = DMatrix::<f64>::identity(4, 4);
        let e = care(&a, &DMatrix::zeros(3, 2), &a, &DMatrix::identity(2, 2), None).unwrap_err();
        assert_eq!(e.to_string(), "B is 3×2 but A is 4×4, so B must have 4 rows");
        let b = DMatrix::from_element(4, 2, 1.0);
        let e = care(&a, &b, &a, &DMatrix::identity(3, 3), None).unwrap_err();
        assert_eq!(e.to_string(), "R is 3×3 but B is 4×2, so R must be 2×2");
        let e = care(&a, &b, &DMatrix::identity(3, 3), &DMatrix::identity(2, 2), None).unwrap_err();
        assert_eq!(e.to_string(), "Q is 3×3 but A is 4×4, so Q must be 4×4");
        let e = care(&a, &b, &a, &DMatrix::identity(2, 2), Some(&DMatrix::zeros(2, 4))).unwrap_err();
        assert_eq!(e.to_string(), "S is 2×4 but B is 4×2, so S must be 4×2");
        let e = care(&a, &b, &a, &dmatrix![1.0, 0.0; 0.0, -1.0], None).unwrap_err();
        assert!(matches!(e, LtiError::NotPositiveDefinite { name: "R", .. }), "{e}");
        let e = care(&a, &b, &a, &dmatrix![1.0, 0.5; 0.0, 1.0], None).unwrap_err();
        assert!(matches!(e, LtiError::NotSymmetric { name: "R", .. }), "{e}");
        let mut qn = a.clone();
        qn[(1, 2)] = f64::NAN;
        let e = care(&a, &b, &qn, &DMatrix::identity(2, 2), None).unwrap_err();
        assert_eq!(e.to_string(), "Q has a non-finite entry NaN at row 2, column 3 (counting from 1)");
        let e = care_filter(&a, &DMatrix::zeros(1, 3), &a, &dmatrix![1.0]).unwrap_err();
        assert_eq!(e.to_string(), "C is 1×3 but A is 4×4, so C must have 4 columns");
        let e = care(&DMatrix::zeros(0, 0), &b, &a, &dmatrix![1.0], None).unwrap_err();
        assert!(matches!(e, LtiError::Empty { name: "A", .. }));
        let e = care(&DMatrix::zeros(2, 3), &b, &a, &dmatrix![1.0], None).unwrap_err();
        assert_eq!(e.to_string(), "A is 2×3 but A must be square");
    }

    #[test]
    fn filter_form_is_the_dual_and_matches_a_hand_computation() {
        // Observer of the sagittal-model type: A stable-ish 4×4, pitch measured (C = [0 1 1 0]).
        let a = dmatrix![-0.5, 0.1, 2.0, 0.0; 0.2, -0.1, -1.0, 0.0; -0.2, 0.1, -3.0, 1.0; 0.0, 0.0, -5.0, -0.4];
        let c = dmatrix![0.0, 1.0, 1.0, 0.0];
        let q = DMatrix::<f64>::identity(4, 4) * 0.01;
        let r = dmatrix![0.1];
        let f = care_filter(&a, &c, &q, &r).unwrap();
        let d = care(&a.transpose(), &c.transpose(), &q, &r, None).unwrap();
        assert!((&f.p - &d.p).norm() <= 1e-12 * d.p.norm());
        assert!((&f.gain - d.gain.transpose()).norm() <= 1e-12 * d.gain.norm());
        assert!(filter_residual(&a, &c, &q, &r, &f.p) < 1e-12);
    }
}
