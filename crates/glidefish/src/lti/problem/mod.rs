//! The JSON inputs of the `glidefish lti` commands, read into typed problems.
//!
//! - [`care`]: the Riccati problem of `lti care` ([`CareProblem`]);
//! - [`system`]: a state-space system `{"A", "B", "C", "D"}` plus the command's own keys
//!   (`"order"` of `lti balred`, …), declared by a [`system::Schema`];
//! - [`lyapunov`]: the Lyapunov problem `{"A", "Q"}` of `lti lyap`
//!   ([`lyapunov::LyapunovProblem`]).
//!
//! A matrix is a nested row-major array (`[[1, 2], [3, 4]]`), or a bare number for a 1×1
//! matrix. Every [`ProblemError`] names the key, and where it applies the row and column
//! (counting from 1); each is the user's input. Numbers are read correctly rounded
//! (serde_json's `float_roundtrip`).

use nalgebra::DMatrix;
use serde_json::Value;

pub mod care;
pub mod lyapunov;
pub mod system;

pub use care::{CareMode, CareProblem};
use care::unknown_hint;

/// How a matrix is written, for messages.
const FORM: &str = "write a matrix as an array of rows, e.g. [[1, 0], [0, 1]]; a row vector as [[1, 2, 3]], a column as [[1], [2], [3]]";

/// Why a JSON text is not a problem of an `lti` command. Each is the user's input (exit code 2
/// in the CLI).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ProblemError {
    /// The text is not JSON.
    #[error("not valid JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// The JSON is not an object.
    #[error("expected a JSON object with the matrices, got {found}")]
    NotAnObject { found: &'static str },
    /// `"mode"` is neither `"control"` nor `"filter"`; `value` is its JSON text.
    #[error("\"mode\" is {value}; allowed: \"control\" (default) or \"filter\"")]
    Mode { value: String },
    /// A key that the form does not have.
    #[error("unknown key \"{key}\": {}{}", .mode.form(), unknown_hint(*.mode, .key))]
    UnknownKey { key: String, mode: CareMode },
    /// A key that the form needs is absent.
    #[error("\"{key}\" is missing: {}", .mode.form())]
    Missing { key: &'static str, mode: CareMode },
    /// The value is neither an array nor a number.
    #[error("\"{key}\" is {found}, not a matrix: {FORM}")]
    NotAMatrix { key: &'static str, found: &'static str },
    /// A flat array of numbers where an array of rows is needed.
    #[error("\"{key}\" is a flat array of {len} numbers, not an array of rows: {FORM}")]
    FlatArray { key: &'static str, len: usize },
    /// A row that is not an array (rows count from 1).
    #[error("\"{key}\": row {row} is {found}, not an array of numbers: {FORM}")]
    RowNotArray { key: &'static str, row: usize, found: &'static str },
    /// An entry that is not a number; `value` is its JSON text.
    #[error("\"{key}\": the entry at row {row}, column {column} is {found} ({value}), not a number")]
    EntryNotNumber { key: &'static str, row: usize, column: usize, found: &'static str, value: String },
    /// Rows of different lengths.
    #[error("\"{key}\" is not rectangular: row {row} has {len} entries but row 1 has {first}")]
    NotRectangular { key: &'static str, row: usize, len: usize, first: usize },
    /// A number that does not fit in an f64 (`1e400`); `text` is as written.
    #[error("\"{key}\": the entry at row {row}, column {column} ({text}) is not a finite number")]
    NonFinite { key: &'static str, row: usize, column: usize, text: String },
    /// A key that the command does not read (the commands of [`system`]).
    #[error("unknown key \"{key}\": {command} reads {accepted}")]
    UnknownField {
        key: String,
        /// The command, e.g. `lti hinfnorm`.
        command: &'static str,
        /// The keys it reads, for the message.
        accepted: String,
    },
    /// A key that the command needs is absent (the commands of [`system`]).
    #[error("\"{key}\" is missing: {command} reads {accepted}")]
    MissingField { key: &'static str, command: &'static str, accepted: String },
    /// A value that must be a non-negative integer is not; `value` is its JSON text.
    #[error("\"{key}\" is {value} ({found}), not a non-negative integer")]
    NotAnInteger { key: &'static str, found: &'static str, value: String },
}


impl ProblemError {
    /// The key the error is about (`"mode"` for a bad mode), if any.
    pub fn key(&self) -> Option<&str> {
        use ProblemError as E;
        match self {
            E::Json(_) | E::NotAnObject { .. } => None,
            E::Mode { .. } => Some("mode"),
            E::UnknownKey { key, .. } | E::UnknownField { key, .. } => Some(key),
            E::Missing { key, .. }
            | E::MissingField { key, .. }
            | E::NotAnInteger { key, .. }
            | E::NotAMatrix { key, .. }
            | E::FlatArray { key, .. }
            | E::RowNotArray { key, .. }
            | E::EntryNotNumber { key, .. }
            | E::NotRectangular { key, .. }
            | E::NonFinite { key, .. } => Some(key),
        }
    }
}


/// Short description of a JSON value's type for messages.
pub(crate) fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// The matrix `v` under `key`: a rectangular array of rows of finite numbers, or a number.
pub(crate) fn matrix(v: &Value, key: &'static str) -> Result<DMatrix<f64>, ProblemError> {
    use ProblemError as E;
    if let Value::Number(x) = v {
        return Ok(DMatrix::from_element(1, 1, number(x, key, 1, 1)?));
    }
    let rows = v.as_array().ok_or(E::NotAMatrix { key, found: kind(v) })?;
    let mut data: Vec<Vec<f64>> = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        let entries = match row {
            Value::Array(r) => r,
            Value::Number(_) => return Err(E::FlatArray { key, len: rows.len() }),
            other => return Err(E::RowNotArray { key, row: i + 1, found: kind(other) }),
        };
        let mut out = Vec::with_capacity(entries.len());
        for (j, e) in entries.iter().enumerate() {
            match e {
                Value::Number(x) => out.push(number(x, key, i + 1, j + 1)?),
                other => {
                    return Err(E::EntryNotNumber { key, row: i + 1, column: j + 1, found: kind(other), value: other.to_string() })
                }
            }
        }
        if let Some(first) = data.first() {
            if out.len() != first.len() {
                return Err(E::NotRectangular { key, row: i + 1, len: out.len(), first: first.len() });
            }
        }
        data.push(out);
    }
    let ncols = data.first().map_or(0, Vec::len);
    Ok(DMatrix::from_fn(data.len(), ncols, |i, j| data[i][j]))
}

fn number(x: &serde_json::Number, key: &'static str, row: usize, column: usize) -> Result<f64, ProblemError> {
    match x.as_f64() {
        Some(v) if v.is_finite() => Ok(v),
        _ => Err(ProblemError::NonFinite { key, row, column, text: x.to_string() }),
    }
}

