//! A Riccati problem as JSON (what `glidefish lti care FILE.json` reads): an object with the
//! matrices of the control form `{"A", "B", "Q", "R"}` and optionally `"S"`, or of the filter
//! form (`"mode": "filter"`, eq 6.36) `{"A", "C", "Q", "R"}`. A matrix is a nested row-major
//! array (`[[1, 2], [3, 4]]`), or a bare number for a 1×1 matrix.
//!
//! [`CareProblem::from_json`] checks the form (keys, mode, that every matrix is a rectangular
//! array of finite numbers); shapes, symmetry and definiteness are checked by the solvers,
//! which [`CareProblem::solve`] calls. Every [`ProblemError`] names the key, and where it
//! applies the row and column (counting from 1); each is the user's input. Of the solver's
//! errors, [`LtiError::is_input_error`] tells the input errors from failed computations.
//!
//! ```
//! use glidefish::lti::problem::{CareMode, CareProblem, ProblemError};
//! let p = CareProblem::from_json(r#"{"A": [[0, 1], [0, 0]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": 1}"#).unwrap();
//! assert_eq!(p.mode, CareMode::Control);
//! let sol = p.solve().unwrap();
//! assert!(sol.residual.relative < 1e-12);
//! let e = CareProblem::from_json(r#"{"A": [[1, 2], [3]], "B": 1, "Q": 1, "R": 1}"#).unwrap_err();
//! assert!(matches!(e, ProblemError::NotRectangular { key, row: 2, .. } if key == "A"));
//! ```

use nalgebra::DMatrix;
use serde_json::{Map, Value};

use super::{kind, matrix, ProblemError};
use crate::lti::{care, care_filter, CareSolution, LtiError};

/// Which Riccati equation a problem poses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CareMode {
    /// AᵀP + PA − (PB+S)R⁻¹(BᵀP+Sᵀ) + Q = 0, gain K = R⁻¹(BᵀP+Sᵀ).
    Control,
    /// AP + PAᵀ − PCᵀR⁻¹CP + Q = 0 (eq 6.36), gain H = PCᵀR⁻¹ (eq 6.37).
    Filter,
}

impl CareMode {
    /// `"control"` or `"filter"`, as the JSON's `"mode"` spells it.
    pub fn as_str(self) -> &'static str {
        match self {
            CareMode::Control => "control",
            CareMode::Filter => "filter",
        }
    }

    /// The keys this form needs, the second being the input (B) or output (C) matrix.
    pub fn needed(self) -> [&'static str; 4] {
        match self {
            CareMode::Control => ["A", "B", "Q", "R"],
            CareMode::Filter => ["A", "C", "Q", "R"],
        }
    }

    /// The optional keys of this form.
    pub fn optional(self) -> &'static [&'static str] {
        match self {
            CareMode::Control => &["S"],
            CareMode::Filter => &[],
        }
    }

    /// What this form needs, for messages.
    pub(super) fn form(self) -> &'static str {
        match self {
            CareMode::Control => "the control form needs \"A\", \"B\", \"Q\", \"R\" (and optionally \"S\")",
            CareMode::Filter => "the filter form (\"mode\": \"filter\") needs \"A\", \"C\", \"Q\", \"R\"",
        }
    }
}

/// A parsed Riccati problem. For the filter form `b` holds C and `s` is `None`.
#[derive(Debug, Clone, PartialEq)]
pub struct CareProblem {
    pub mode: CareMode,
    pub a: DMatrix<f64>,
    /// B (control form) or C (filter form).
    pub b: DMatrix<f64>,
    pub q: DMatrix<f64>,
    pub r: DMatrix<f64>,
    /// The cross term S of the control form, if given.
    pub s: Option<DMatrix<f64>>,
}

pub(super) fn unknown_hint(mode: CareMode, key: &str) -> &'static str {
    match (mode, key) {
        (CareMode::Control, "C") => "; for the filter form set \"mode\": \"filter\"",
        (CareMode::Filter, "B" | "S") => "; the filter form has no input matrix or cross term",
        _ => "",
    }
}

impl CareProblem {
    /// Read a problem from JSON text; see the [module documentation](self).
    pub fn from_json(text: &str) -> Result<CareProblem, ProblemError> {
        let v: Value = serde_json::from_str(text)?;
        let obj: Map<String, Value> = match v {
            Value::Object(o) => o,
            other => return Err(ProblemError::NotAnObject { found: kind(&other) }),
        };
        let mode = match obj.get("mode") {
            None => CareMode::Control,
            Some(Value::String(s)) if s == "control" => CareMode::Control,
            Some(Value::String(s)) if s == "filter" => CareMode::Filter,
            Some(other) => return Err(ProblemError::Mode { value: other.to_string() }),
        };
        let needed = mode.needed();
        for k in obj.keys() {
            if k != "mode" && !needed.contains(&k.as_str()) && !mode.optional().contains(&k.as_str()) {
                return Err(ProblemError::UnknownKey { key: k.clone(), mode });
            }
        }
        for k in needed {
            if !obj.contains_key(k) {
                return Err(ProblemError::Missing { key: k, mode });
            }
        }
        let get = |k: &'static str| matrix(&obj[k], k);
        Ok(CareProblem {
            mode,
            a: get("A")?,
            b: get(needed[1])?,
            q: get("Q")?,
            r: get("R")?,
            s: if obj.contains_key("S") { Some(get("S")?) } else { None },
        })
    }

    /// Solve the problem: [`care`] for the control form, [`care_filter`] for the filter form.
    pub fn solve(&self) -> Result<CareSolution, LtiError> {
        match self.mode {
            CareMode::Control => care(&self.a, &self.b, &self.q, &self.r, self.s.as_ref()),
            CareMode::Filter => care_filter(&self.a, &self.b, &self.q, &self.r),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    fn m(text: &str) -> Result<DMatrix<f64>, ProblemError> {
        matrix(&serde_json::from_str(text).unwrap(), "A")
    }

    #[test]
    fn shapes_and_messages() {
        let a = m("[[1, 2, 3], [4, 5, 6]]").unwrap();
        assert_eq!((a.nrows(), a.ncols()), (2, 3));
        assert_eq!(a[(1, 0)], 4.0);
        assert_eq!(a[(0, 2)], 3.0);
        assert_eq!(m("2.5").unwrap(), DMatrix::from_element(1, 1, 2.5));
        assert_eq!(m("[[1], [2]]").unwrap().shape(), (2, 1));
        assert_eq!(m("[]").unwrap().shape(), (0, 0));
        assert!(m("[1, 2]").unwrap_err().to_string().starts_with("\"A\" is a flat array of 2 numbers"));
        assert_eq!(m("[[1, 2], [3]]").unwrap_err().to_string(), "\"A\" is not rectangular: row 2 has 1 entries but row 1 has 2");
        assert_eq!(m(r#"[[1, "x"]]"#).unwrap_err().to_string(), "\"A\": the entry at row 1, column 2 is a string (\"x\"), not a number");
        assert!(m(r#"{"a": 1}"#).unwrap_err().to_string().starts_with("\"A\" is an object, not a matrix"));
        assert!(m(r#"[[1], "2"]"#).unwrap_err().to_string().starts_with("\"A\": row 2 is a string"));
        // serde_json refuses numbers beyond f64 itself ("number out of range")
        let e = CareProblem::from_json(r#"{"A": [[1, 1e400]], "B": 1, "Q": 1, "R": 1}"#).unwrap_err();
        assert!(matches!(&e, ProblemError::Json(_)), "{e:?}");
    }

    #[test]
    fn keys_and_modes() {
        let e = CareProblem::from_json(r#"{"A": 1, "B": 1, "C": 1, "Q": 1, "R": 1}"#).unwrap_err();
        assert_eq!(e.key(), Some("C"));
        assert!(e.to_string().ends_with("; for the filter form set \"mode\": \"filter\""), "{e}");
        let e = CareProblem::from_json(r#"{"mode": "filter", "A": 1, "Q": 1, "R": 1}"#).unwrap_err();
        assert!(matches!(e, ProblemError::Missing { key: "C", mode: CareMode::Filter }));
        let e = CareProblem::from_json(r#"{"mode": 3}"#).unwrap_err();
        assert_eq!(e.to_string(), "\"mode\" is 3; allowed: \"control\" (default) or \"filter\"");
        assert!(matches!(CareProblem::from_json("[1]"), Err(ProblemError::NotAnObject { found: "an array" })));
        assert!(matches!(CareProblem::from_json("{"), Err(ProblemError::Json(_))));
        let p = CareProblem::from_json(r#"{"mode": "filter", "A": -1, "C": 1, "Q": 1, "R": 1}"#).unwrap();
        assert_eq!((p.mode, p.s.is_none()), (CareMode::Filter, true));
        assert!(p.solve().is_ok());
    }

    /// Numbers are read correctly rounded (serde_json's `float_roundtrip`): without it this
    /// entry read as 9.525436070774528 (found by tests/properties.rs).
    #[test]
    fn entries_read_exactly() {
        let p = CareProblem::from_json(r#"{"A": [[9.525436070774527, 0]], "B": 1, "Q": 1, "R": 1}"#).unwrap();
        assert_eq!(p.a[(0, 0)], 9.525436070774527);
    }

    /// Issue 16: large but finite entries reach the solver; it must return (an error or a
    /// solution), not panic in the PBH test (fixed in `lti/structure.rs`: a scale-aware test with
    /// capped SVDs on finite input); found again by `fuzz/lti_json`.
    #[test]
    fn huge_entries_reach_the_solver_without_panic() {
        let p = CareProblem::from_json(r#"{"A":[[1e300,1e300],[1e300,1e300]],"B":[[1],[1]],"Q":[[1,0],[0,1]],"R":[[1]]}"#).unwrap();
        let r = std::panic::catch_unwind(|| p.solve());
        assert!(r.is_ok(), "lti::care panicked on a finite problem");
    }
}
