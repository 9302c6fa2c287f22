//! The shared JSON reader of the `lti` commands that take a state-space system: an object
//! whose keys a [`Schema`] declares (matrices and non-negative integers, each required or
//! optional). Unknown keys, missing keys, malformed matrices and non-integers are
//! [`ProblemError`]s naming the key and what the command reads; the matrices' shapes are
//! checked when [`Fields::state_space`] builds the system (an [`LtiError`] naming the matrix).
//!
//! The system is `{"A", "B", "C"}` with an optional `"D"`: **an absent D is the zero matrix**
//! (p×m, from C's rows and B's columns), i.e. a strictly proper system.
//!
//! ```
//! use glidefish::lti::problem::system::{Field, Schema, SYSTEM_FIELDS};
//! const BALRED: Schema = Schema {
//!     command: "lti balred",
//!     fields: &[SYSTEM_FIELDS[0], SYSTEM_FIELDS[1], SYSTEM_FIELDS[2], SYSTEM_FIELDS[3], Field::integer("order")],
//! };
//! let f = BALRED.read(r#"{"A": [[-1, 0], [0, -2]], "B": [[1], [1]], "C": [[1, 1]], "order": 1}"#).unwrap();
//! assert_eq!(f.integer("order"), Some(1));
//! let sys = f.state_space().unwrap();
//! assert_eq!((sys.states(), sys.inputs(), sys.outputs()), (2, 1, 1));
//! assert_eq!(sys.d()[(0, 0)], 0.0);
//! let e = BALRED.read(r#"{"A": -1, "B": 1, "C": 1, "ordr": 1}"#).unwrap_err();
//! assert_eq!(e.to_string(), r#"unknown key "ordr": lti balred reads "A", "B", "C", "order" and optionally "D""#);
//! ```

use nalgebra::DMatrix;
use serde_json::{Map, Value};

use super::{kind, matrix, ProblemError};
use crate::lti::{check, LtiError, StateSpace};

/// What a key holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldKind {
    /// A matrix: an array of rows, or a bare number (1×1).
    Matrix,
    /// A non-negative integer (`"order": 7`).
    Integer,
}

/// One key a command reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Field {
    pub key: &'static str,
    pub kind: FieldKind,
    pub required: bool,
}

impl Field {
    /// A required matrix.
    pub const fn matrix(key: &'static str) -> Field {
        Field { key, kind: FieldKind::Matrix, required: true }
    }
    /// A required non-negative integer.
    pub const fn integer(key: &'static str) -> Field {
        Field { key, kind: FieldKind::Integer, required: true }
    }
    /// The same key, optional.
    pub const fn optional(self) -> Field {
        Field { required: false, ..self }
    }
}

/// The keys of a state-space system: `"A"`, `"B"`, `"C"` and the optional `"D"`.
pub const SYSTEM_FIELDS: [Field; 4] = [Field::matrix("A"), Field::matrix("B"), Field::matrix("C"), Field::matrix("D").optional()];

/// The keys a command reads.
#[derive(Debug, Clone, Copy)]
pub struct Schema {
    /// The command, for messages (`"lti hinfnorm"`).
    pub command: &'static str,
    pub fields: &'static [Field],
}

/// The values read by [`Schema::read`].
#[derive(Debug, Clone, PartialEq)]
pub struct Fields {
    matrices: Vec<(&'static str, DMatrix<f64>)>,
    integers: Vec<(&'static str, usize)>,
}

impl Schema {
    /// `"A", "B", "C", "order" and optionally "D"`, for messages.
    pub fn accepted(&self) -> String {
        let list = |required: bool| self.fields.iter().filter(|f| f.required == required).map(|f| format!("\"{}\"", f.key)).collect::<Vec<_>>().join(", ");
        let (req, opt) = (list(true), list(false));
        match (req.is_empty(), opt.is_empty()) {
            (_, true) => req,
            (true, false) => format!("optionally {opt}"),
            (false, false) => format!("{req} and optionally {opt}"),
        }
    }

    /// Read a JSON object with exactly these keys (the optional ones may be absent).
    pub fn read(&self, text: &str) -> Result<Fields, ProblemError> {
        let v: Value = serde_json::from_str(text)?;
        let obj: Map<String, Value> = match v {
            Value::Object(o) => o,
            other => return Err(ProblemError::NotAnObject { found: kind(&other) }),
        };
        for k in obj.keys() {
            if !self.fields.iter().any(|f| f.key == k) {
                return Err(ProblemError::UnknownField { key: k.clone(), command: self.command, accepted: self.accepted() });
            }
        }
        for f in self.fields.iter().filter(|f| f.required) {
            if !obj.contains_key(f.key) {
                return Err(ProblemError::MissingField { key: f.key, command: self.command, accepted: self.accepted() });
            }
        }
        let mut out = Fields { matrices: Vec::new(), integers: Vec::new() };
        for f in self.fields {
            let Some(v) = obj.get(f.key) else { continue };
            match f.kind {
                FieldKind::Matrix => out.matrices.push((f.key, matrix(v, f.key)?)),
                FieldKind::Integer => out.integers.push((f.key, integer(v, f.key)?)),
            }
        }
        Ok(out)
    }
}

fn integer(v: &Value, key: &'static str) -> Result<usize, ProblemError> {
    match v.as_u64().and_then(|x| usize::try_from(x).ok()) {
        Some(x) => Ok(x),
        None => Err(ProblemError::NotAnInteger { key, found: kind(v), value: v.to_string() }),
    }
}

impl Fields {
    /// The matrix under `key`, if given.
    pub fn matrix(&self, key: &str) -> Option<&DMatrix<f64>> {
        self.matrices.iter().find(|(k, _)| *k == key).map(|(_, m)| m)
    }

    /// The integer under `key`, if given.
    pub fn integer(&self, key: &str) -> Option<usize> {
        self.integers.iter().find(|(k, _)| *k == key).map(|(_, x)| *x)
    }

    /// The system (A, B, C, D) from the keys `"A"`, `"B"`, `"C"`, `"D"` (D absent: zero).
    /// A must be square with at least one state, B must have at least one column and C at
    /// least one row; errors name the matrix and the shape it must have.
    pub fn state_space(&self) -> Result<StateSpace, LtiError> {
        let empty = DMatrix::zeros(0, 0);
        let get = |k: &str| self.matrix(k).unwrap_or(&empty);
        let (a, b, c) = (get("A"), get("B"), get("C"));
        check::non_empty("A", a)?;
        check::square("A", a)?;
        let n = a.nrows();
        check::non_empty("B", b)?;
        check::shape("B", b, n, b.ncols(), || format!("A is {n}×{n}, so B must have {n} rows"))?;
        check::non_empty("C", c)?;
        check::shape("C", c, c.nrows(), n, || format!("A is {n}×{n}, so C must have {n} columns"))?;
        let (p, m) = (c.nrows(), b.ncols());
        let d = match self.matrix("D") {
            Some(d) => {
                check::shape("D", d, p, m, || format!("B is {n}×{m} and C is {p}×{n}, so D must be {p}×{m}"))?;
                d.clone()
            }
            None => DMatrix::zeros(p, m),
        };
        StateSpace::new(a.clone(), b.clone(), c.clone(), d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HINFNORM: Schema = Schema { command: "lti hinfnorm", fields: &SYSTEM_FIELDS };
    const WITH_INTS: Schema = Schema {
        command: "lti hinfsyn",
        fields: &[SYSTEM_FIELDS[0], SYSTEM_FIELDS[1], SYSTEM_FIELDS[2], SYSTEM_FIELDS[3], Field::integer("nmeas"), Field::integer("ncon")],
    };

    #[test]
    fn keys_are_declared_and_named_in_messages() {
        let e = HINFNORM.read(r#"{"A": -1, "B": 1, "C": 1, "E": 1}"#).unwrap_err();
        assert_eq!(e.to_string(), r#"unknown key "E": lti hinfnorm reads "A", "B", "C" and optionally "D""#);
        assert_eq!(e.key(), Some("E"));
        let e = HINFNORM.read(r#"{"A": -1, "C": 1}"#).unwrap_err();
        assert_eq!(e.to_string(), r#""B" is missing: lti hinfnorm reads "A", "B", "C" and optionally "D""#);
        let e = WITH_INTS.read(r#"{"A": -1, "B": [[1, 1]], "C": [[1], [1]], "nmeas": 1.5, "ncon": 1}"#).unwrap_err();
        assert_eq!(e.to_string(), r#""nmeas" is 1.5 (a number), not a non-negative integer"#);
        let e = WITH_INTS.read(r#"{"A": -1, "B": [[1, 1]], "C": [[1], [1]], "nmeas": 1, "ncon": "1"}"#).unwrap_err();
        assert_eq!(e.to_string(), r#""ncon" is "1" (a string), not a non-negative integer"#);
        let e = WITH_INTS.read(r#"{"A": -1, "B": [[1, 1]], "C": [[1], [1]], "nmeas": -1, "ncon": 1}"#).unwrap_err();
        assert_eq!(e.key(), Some("nmeas"));
        let f = WITH_INTS.read(r#"{"A": -1, "B": [[1, 1]], "C": [[1], [1]], "nmeas": 1, "ncon": 1}"#).unwrap();
        assert_eq!((f.integer("nmeas"), f.integer("ncon"), f.integer("order")), (Some(1), Some(1), None));
        let e = HINFNORM.read(r#"{"A": [[1, 2], [3]], "B": 1, "C": 1}"#).unwrap_err();
        assert!(matches!(e, ProblemError::NotRectangular { key: "A", row: 2, .. }));
        assert!(matches!(HINFNORM.read("[]"), Err(ProblemError::NotAnObject { .. })));
    }

    #[test]
    fn the_system_is_built_with_named_shape_errors() {
        let sys = HINFNORM.read(r#"{"A": [[-1, 0], [0, -2]], "B": [[1, 0], [0, 1]], "C": [[1, 1]], "D": [[0.5, 0]]}"#).unwrap().state_space().unwrap();
        assert_eq!((sys.states(), sys.inputs(), sys.outputs()), (2, 2, 1));
        assert_eq!(sys.d()[(0, 0)], 0.5);
        let shape = |text: &str| HINFNORM.read(text).unwrap().state_space().unwrap_err().to_string();
        assert_eq!(shape(r#"{"A": [[-1, 0], [0, -2]], "B": [[1]], "C": [[1, 1]]}"#), "B is 1×1 but A is 2×2, so B must have 2 rows");
        assert_eq!(shape(r#"{"A": [[-1, 0], [0, -2]], "B": [[1], [1]], "C": [[1]]}"#), "C is 1×1 but A is 2×2, so C must have 2 columns");
        assert_eq!(shape(r#"{"A": [[-1, 0], [0, -2]], "B": [[1], [1]], "C": [[1, 1]], "D": [[1, 2]]}"#), "D is 1×2 but B is 2×1 and C is 1×2, so D must be 1×1");
        assert_eq!(shape(r#"{"A": [[-1, 0]], "B": [[1]], "C": [[1, 1]]}"#), "A is 1×2 but A must be square");
        assert!(shape(r#"{"A": [], "B": [[1]], "C": [[1]]}"#).starts_with("A is 0×0: it must have at least one row"));
        assert!(shape(r#"{"A": -1, "B": [[]], "C": [[1]]}"#).starts_with("B is 1×0: it must have at least one"));
    }
}
