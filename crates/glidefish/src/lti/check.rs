//! Input checks shared by the solvers: shapes, finiteness, symmetry, positive definiteness.

use nalgebra::{Cholesky, DMatrix, Dyn};

use super::LtiError;

pub(crate) fn non_empty(name: &'static str, m: &DMatrix<f64>) -> Result<(), LtiError> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return Err(LtiError::Empty { name, rows: m.nrows(), cols: m.ncols() });
    }
    Ok(())
}

pub(crate) fn square(name: &'static str, m: &DMatrix<f64>) -> Result<(), LtiError> {
    if m.nrows() != m.ncols() {
        return Err(LtiError::Dimension {
            name,
            rows: m.nrows(),
            cols: m.ncols(),
            why: format!("{name} must be square"),
        });
    }
    Ok(())
}

pub(crate) fn shape(
    name: &'static str,
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
    why: impl FnOnce() -> String,
) -> Result<(), LtiError> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(LtiError::Dimension { name, rows: m.nrows(), cols: m.ncols(), why: why() });
    }
    Ok(())
}

pub(crate) fn finite(name: &'static str, m: &DMatrix<f64>) -> Result<(), LtiError> {
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            let v = m[(i, j)];
            if !v.is_finite() {
                return Err(LtiError::NonFinite { name, row: i + 1, col: j + 1, value: v });
            }
        }
    }
    Ok(())
}

/// ‖M − Mᵀ‖_F ≤ tol·‖M‖_F.
pub(crate) fn symmetric(name: &'static str, m: &DMatrix<f64>, tolerance: f64) -> Result<(), LtiError> {
    let asym = (m - m.transpose()).norm();
    let norm = m.norm();
    let rel = if norm > 0.0 { asym / norm } else { 0.0 };
    if rel > tolerance {
        return Err(LtiError::NotSymmetric { name, relative_asymmetry: rel, tolerance });
    }
    Ok(())
}

/// Cholesky factor of the symmetric part of `m`, or `NotPositiveDefinite`.
pub(crate) fn positive_definite(name: &'static str, m: &DMatrix<f64>) -> Result<Cholesky<f64, Dyn>, LtiError> {
    let sym = super::lyapunov::symmetrise(m);
    let min_eig = || sym.clone().symmetric_eigen().eigenvalues.min();
    match Cholesky::new(sym.clone()) {
        Some(ch) => {
            // Cholesky succeeds on matrices that are positive definite only to rounding;
            // require a minimally sane condition (diagonal of L not negligible).
            let l = ch.l();
            let dmax = (0..l.nrows()).map(|i| l[(i, i)]).fold(0.0, f64::max);
            let dmin = (0..l.nrows()).map(|i| l[(i, i)]).fold(f64::INFINITY, f64::min);
            if !(dmin > 1e-8 * dmax) {
                return Err(LtiError::NotPositiveDefinite { name, min_eigenvalue: min_eig() });
            }
            Ok(ch)
        }
        None => Err(LtiError::NotPositiveDefinite { name, min_eigenvalue: min_eig() }),
    }
}
