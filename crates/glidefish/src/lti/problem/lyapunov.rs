//! The Lyapunov problem of `glidefish lti lyap FILE.json`: `{"A", "Q"}` for the control-form
//! equation AᵀX + XA + Q = 0 (as [`lyapunov`](crate::lti::lyapunov) solves it; for the
//! filter form AX + XAᵀ + Q = 0 give Aᵀ), with Q symmetric. The solution carries its
//! residual, evaluated from the equation.
//!
//! ```
//! use glidefish::lti::problem::lyapunov::LyapunovProblem;
//! let p = LyapunovProblem::from_json(r#"{"A": [[-1, 1], [0, -2]], "Q": [[1, 0], [0, 1]]}"#).unwrap();
//! let s = p.solve().unwrap();
//! assert!(s.residual.relative < 1e-15);
//! ```

use nalgebra::DMatrix;

use super::system::{Field, Schema};
use super::ProblemError;
use crate::lti::{lyapunov, LtiError, Residual};

/// The keys of `lti lyap`.
pub const LYAP: Schema = Schema { command: "lti lyap", fields: &[Field::matrix("A"), Field::matrix("Q")] };

/// AᵀX + XA + Q = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct LyapunovProblem {
    pub a: DMatrix<f64>,
    pub q: DMatrix<f64>,
}

/// The solution X with its residual.
#[derive(Debug, Clone, PartialEq)]
pub struct LyapunovSolution {
    /// X (n×n, symmetric).
    pub x: DMatrix<f64>,
    /// ‖AᵀX + XA + Q‖_F, and relative to ‖AᵀX‖_F + ‖XA‖_F + ‖Q‖_F.
    pub residual: Residual,
}

impl LyapunovProblem {
    /// Read `{"A", "Q"}`; shapes and the symmetry of Q are checked by [`LyapunovProblem::solve`].
    pub fn from_json(text: &str) -> Result<LyapunovProblem, ProblemError> {
        let f = LYAP.read(text)?;
        let get = |k: &str| f.matrix(k).cloned().unwrap_or_else(|| DMatrix::zeros(0, 0));
        Ok(LyapunovProblem { a: get("A"), q: get("Q") })
    }

    /// Solve by Bartels–Stewart ([`lyapunov`]) and evaluate the residual.
    pub fn solve(&self) -> Result<LyapunovSolution, LtiError> {
        let x = lyapunov(&self.a, &self.q)?;
        let atx = self.a.transpose() * &x;
        let xa = &x * &self.a;
        let frobenius = (&atx + &xa + &self.q).norm();
        let scale = atx.norm() + xa.norm() + self.q.norm();
        let relative = if scale > 0.0 { frobenius / scale } else { frobenius };
        Ok(LyapunovSolution { x, residual: Residual { frobenius, relative } })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_solves_and_names_errors() {
        let p = LyapunovProblem::from_json(r#"{"A": -2, "Q": 3}"#).unwrap();
        assert!((p.solve().unwrap().x[(0, 0)] - 0.75).abs() < 1e-15);
        let e = LyapunovProblem::from_json(r#"{"A": -2, "Q": 3, "B": 1}"#).unwrap_err();
        assert_eq!(e.to_string(), r#"unknown key "B": lti lyap reads "A", "Q""#);
        let e = LyapunovProblem::from_json(r#"{"A": [[-1, 0], [0, -1]], "Q": 1}"#).unwrap().solve().unwrap_err();
        assert_eq!(e.to_string(), "Q is 1×1 but A is 2×2, so Q must be 2×2");
        // λ(A) = ±1: λᵢ + λⱼ = 0, no unique solution (a computation error)
        let e = LyapunovProblem::from_json(r#"{"A": [[1, 0], [0, -1]], "Q": [[1, 0], [0, 1]]}"#).unwrap().solve().unwrap_err();
        assert!(matches!(e, LtiError::SingularSylvester { .. }) && !e.is_input_error(), "{e}");
    }
}
