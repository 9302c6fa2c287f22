//! Controllability, observability, stabilisability and detectability.
//!
//! The Kalman rank tests form `[B AB … Aⁿ⁻¹B]` (or `[C; CA; …; CAⁿ⁻¹]`) and count singular
//! values above the tolerance `tol = max(rows, cols) · ε · σ_max` (ε = 2.2e-16, the same rule
//! as MATLAB's `rank` and NumPy's `matrix_rank`). The Kalman matrix is badly conditioned for
//! many states (its columns grow like ‖A‖ᵏ), so for more than ~10 states, or a badly scaled A,
//! prefer the PBH tests [`is_stabilisable`] / [`is_detectable`], which only use one
//! `[A − λI, B]` per eigenvalue.
//!
//! The PBH tests are scale-aware: A is divided by its largest entry and each column of B by
//! its own largest entry (rounded up to powers of two) before the test (neither changes the rank of `[A − λI, B]`), so a
//! pair whose B is 1e-200 of A is judged by its structure, not by its units. Every singular
//! value decomposition runs with an iteration cap ([`SVD_MAX_ITERATIONS`]) on finite input.

use nalgebra::{Complex, DMatrix};

use super::check;
use super::lyapunov::eigenvalues;
use super::LtiError;

/// Iteration cap of the singular value decompositions of the rank tests.
pub const SVD_MAX_ITERATIONS: usize = 10_000;

/// Singular values of a finite matrix (unordered), with the iteration capped; `what` names
/// the matrix in the error.
fn singular_values<T: nalgebra::ComplexField<RealField = f64>>(m: DMatrix<T>, what: &'static str) -> Result<Vec<f64>, LtiError> {
    let fail = || LtiError::NotConverged { what, iterations: SVD_MAX_ITERATIONS, measure: "iterations", residual: f64::NAN, tolerance: f64::EPSILON };
    if !m.iter().all(|v| v.clone().is_finite()) {
        return Err(fail());
    }
    let svd = nalgebra::linalg::SVD::try_new_unordered(m, false, false, 5.0 * f64::EPSILON, SVD_MAX_ITERATIONS).ok_or_else(fail)?;
    let sv: Vec<f64> = svd.singular_values.iter().copied().collect();
    if sv.iter().all(|s| s.is_finite()) {
        Ok(sv)
    } else {
        Err(fail())
    }
}

/// The power of two at or above the largest magnitude `s` of a finite matrix's entries (1 if
/// they are all zero): dividing by it is exact, so a well-scaled test keeps its bits.
fn power_of_two_above(s: f64) -> f64 {
    if s > 0.0 {
        2f64.powi((s.log2().ceil() as i32).clamp(-1022, 1023))
    } else {
        1.0
    }
}

/// The outcome of a Kalman rank test.
#[derive(Debug, Clone, PartialEq)]
pub struct KalmanRank {
    /// Numerical rank of the Kalman matrix.
    pub rank: usize,
    /// Number of states n (full rank means `rank == n`).
    pub states: usize,
    /// Singular values of the Kalman matrix, largest first.
    pub singular_values: Vec<f64>,
    /// The threshold used: `max(rows, cols) · ε · σ_max`.
    pub tolerance: f64,
}

impl KalmanRank {
    /// `rank == states`.
    pub fn is_full(&self) -> bool {
        self.rank == self.states
    }
}

fn check_ab(a: &DMatrix<f64>, b: &DMatrix<f64>, bname: &'static str) -> Result<(), LtiError> {
    check::non_empty("A", a)?;
    check::square("A", a)?;
    check::non_empty(bname, b)?;
    let n = a.nrows();
    if b.nrows() != n {
        return Err(LtiError::Dimension {
            name: bname,
            rows: b.nrows(),
            cols: b.ncols(),
            why: format!("A is {n}×{n}, so {bname} must have {n} rows"),
        });
    }
    check::finite("A", a)?;
    check::finite(bname, b)
}

fn check_ac(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<(), LtiError> {
    check::non_empty("A", a)?;
    check::square("A", a)?;
    check::non_empty("C", c)?;
    let n = a.nrows();
    if c.ncols() != n {
        return Err(LtiError::Dimension {
            name: "C",
            rows: c.nrows(),
            cols: c.ncols(),
            why: format!("A is {n}×{n}, so C must have {n} columns"),
        });
    }
    check::finite("A", a)?;
    check::finite("C", c)
}

/// The controllability matrix `[B AB A²B … Aⁿ⁻¹B]` (n × nm).
pub fn controllability_matrix(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<DMatrix<f64>, LtiError> {
    check_ab(a, b, "B")?;
    let (n, m) = (a.nrows(), b.ncols());
    let mut k = DMatrix::zeros(n, n * m);
    let mut blk = b.clone();
    for i in 0..n {
        k.view_mut((0, i * m), (n, m)).copy_from(&blk);
        blk = a * blk;
    }
    Ok(k)
}

/// The observability matrix `[C; CA; …; CAⁿ⁻¹]` (np × n).
pub fn observability_matrix(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>, LtiError> {
    check_ac(a, c)?;
    let (n, p) = (a.nrows(), c.nrows());
    let mut o = DMatrix::zeros(n * p, n);
    let mut blk = c.clone();
    for i in 0..n {
        o.view_mut((i * p, 0), (p, n)).copy_from(&blk);
        blk *= a;
    }
    Ok(o)
}

fn numerical_rank(m: DMatrix<f64>, states: usize, what: &'static str) -> Result<KalmanRank, LtiError> {
    let (r, c) = m.shape();
    if let Some((i, v)) = m.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        // the powers of A overflowed: ‖A‖ⁿ⁻¹ is beyond f64 (prefer the PBH tests)
        return Err(LtiError::NonFinite { name: what, row: i % r + 1, col: i / r + 1, value: *v });
    }
    let mut sv = singular_values(m, what)?;
    sv.sort_by(|x, y| y.total_cmp(x));
    let smax = sv.first().copied().unwrap_or(0.0);
    let tolerance = r.max(c) as f64 * f64::EPSILON * smax;
    let rank = sv.iter().filter(|&&s| s > tolerance).count();
    Ok(KalmanRank { rank, states, singular_values: sv, tolerance })
}

/// Rank of the controllability matrix of (A, B) (see the module docs for the tolerance).
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::controllability_rank;
/// // double integrator driven through the second state: controllable
/// let r = controllability_rank(&dmatrix![0.0, 1.0; 0.0, 0.0], &dmatrix![0.0; 1.0]).unwrap();
/// assert!(r.is_full());
/// // driven through the first state only: the second state is not reachable
/// let r = controllability_rank(&dmatrix![0.0, 1.0; 0.0, 0.0], &dmatrix![1.0; 0.0]).unwrap();
/// assert_eq!(r.rank, 1);
/// ```
pub fn controllability_rank(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<KalmanRank, LtiError> {
    numerical_rank(controllability_matrix(a, b)?, a.nrows(), "the controllability matrix")
}

/// Rank of the observability matrix of (A, C).
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::observability_rank;
/// let r = observability_rank(&dmatrix![0.0, 1.0; 0.0, 0.0], &dmatrix![1.0, 0.0]).unwrap();
/// assert_eq!(r.rank, 2);
/// ```
pub fn observability_rank(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<KalmanRank, LtiError> {
    numerical_rank(observability_matrix(a, c)?, a.nrows(), "the observability matrix")
}

/// (A, B) controllable by the Kalman rank test.
pub fn is_controllable(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<bool, LtiError> {
    Ok(controllability_rank(a, b)?.is_full())
}

/// (A, C) observable by the Kalman rank test.
pub fn is_observable(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<bool, LtiError> {
    Ok(observability_rank(a, c)?.is_full())
}

/// Relative tolerance of the PBH tests: with Â = A / max|A|, B̂ = B with each column divided
/// by its largest entry and μ = λ / max|A|, a mode λ is uncontrollable if
/// σ_min([Â − μI, B̂]) ≤ `PBH_TOLERANCE` · ‖[Â, B̂]‖_F, and counts as not stable if
/// Re μ ≥ −`PBH_TOLERANCE` · ‖Â‖_F.
pub const PBH_TOLERANCE: f64 = 1e-8;

/// Eigenvalues λ of A with Re λ ≥ −tol·‖A‖ (or all, if `all`) for which `[A − λI, B]` loses
/// rank (PBH test): the uncontrollable (unstable) modes of (A, B).
pub fn uncontrollable_modes(a: &DMatrix<f64>, b: &DMatrix<f64>, all: bool) -> Result<Vec<Complex<f64>>, LtiError> {
    check_ab(a, b, "B")?;
    pbh_modes(a, b, all)
}

pub(crate) fn pbh_modes(a: &DMatrix<f64>, b: &DMatrix<f64>, all: bool) -> Result<Vec<Complex<f64>>, LtiError> {
    let n = a.nrows();
    let m = b.ncols();
    // scale-aware: Â = A / max|A|, each column of B over its largest entry
    let alpha = power_of_two_above(a.amax());
    let a = a / alpha;
    let mut b = b.clone();
    for mut col in b.column_iter_mut() {
        let s = power_of_two_above(col.amax());
        col /= s;
    }
    let anorm = a.norm();
    let scale = (anorm * anorm + b.norm_squared()).sqrt().max(f64::MIN_POSITIVE);
    let mut out: Vec<Complex<f64>> = Vec::new();
    for lam in eigenvalues(&a)? {
        if !all && lam.re < -PBH_TOLERANCE * anorm {
            continue;
        }
        let mut mat = DMatrix::<Complex<f64>>::zeros(n, n + m);
        for i in 0..n {
            for j in 0..n {
                mat[(i, j)] = Complex::new(a[(i, j)], 0.0);
            }
            mat[(i, i)] -= lam;
            for j in 0..m {
                mat[(i, n + j)] = Complex::new(b[(i, j)], 0.0);
            }
        }
        let smin = singular_values(mat, "the PBH matrix [A − λI, B]")?.into_iter().fold(f64::INFINITY, f64::min);
        if smin <= PBH_TOLERANCE * scale {
            out.push(lam * alpha);
        }
    }
    Ok(out)
}

/// (A, B) stabilisable: every eigenvalue of A with Re λ ≥ 0 (within [`PBH_TOLERANCE`]) is
/// controllable (PBH test).
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::is_stabilisable;
/// let a = dmatrix![1.0, 0.0; 0.0, -1.0];
/// assert!(is_stabilisable(&a, &dmatrix![1.0; 0.0]).unwrap());  // only the stable mode is uncontrollable
/// assert!(!is_stabilisable(&a, &dmatrix![0.0; 1.0]).unwrap()); // the unstable mode is
/// ```
pub fn is_stabilisable(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<bool, LtiError> {
    Ok(uncontrollable_modes(a, b, false)?.is_empty())
}

/// (A, C) detectable: every eigenvalue of A with Re λ ≥ 0 is observable (PBH test on (Aᵀ, Cᵀ)).
pub fn is_detectable(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<bool, LtiError> {
    check_ac(a, c)?;
    Ok(pbh_modes(&a.transpose(), &c.transpose(), false)?.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn kalman_ranks() {
        let a = dmatrix![0.0, 1.0, 0.0; 0.0, 0.0, 1.0; -1.0, -2.0, -3.0];
        assert!(is_controllable(&a, &dmatrix![0.0; 0.0; 1.0]).unwrap());
        assert!(is_observable(&a, &dmatrix![1.0, 0.0, 0.0]).unwrap());
        let d = dmatrix![1.0, 0.0; 0.0, 2.0];
        assert_eq!(controllability_rank(&d, &dmatrix![1.0; 0.0]).unwrap().rank, 1);
        assert_eq!(observability_rank(&d, &dmatrix![1.0, 1.0]).unwrap().rank, 2);
        // repeated eigenvalue with one input: never controllable
        let i2 = DMatrix::<f64>::identity(2, 2);
        assert!(!is_controllable(&i2, &dmatrix![1.0; 1.0]).unwrap());
    }

    #[test]
    fn pbh_finds_the_uncontrollable_oscillator() {
        let a = dmatrix![0.0, 1.0, 0.0; -1.0, 0.0, 0.0; 0.0, 0.0, -1.0];
        let b = dmatrix![0.0; 0.0; 1.0];
        let modes = uncontrollable_modes(&a, &b, false).unwrap();
        assert_eq!(modes.len(), 2, "{modes:?}");
        assert!(modes.iter().all(|z| z.re.abs() < 1e-12 && (z.im.abs() - 1.0).abs() < 1e-12));
        assert!(!is_stabilisable(&a, &b).unwrap());
        assert!(is_detectable(&a, &dmatrix![1.0, 0.0, 0.0]).unwrap());
        assert!(!is_detectable(&a, &dmatrix![0.0, 0.0, 1.0]).unwrap());
    }

    #[test]
    fn shapes_are_checked() {
        let a = DMatrix::<f64>::identity(3, 3);
        let e = controllability_rank(&a, &DMatrix::zeros(2, 1)).unwrap_err();
        assert_eq!(e.to_string(), "B is 2×1 but A is 3×3, so B must have 3 rows");
        let e = observability_rank(&a, &DMatrix::zeros(1, 2)).unwrap_err();
        assert_eq!(e.to_string(), "C is 1×2 but A is 3×3, so C must have 3 columns");
    }
}
