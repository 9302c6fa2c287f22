//! What can be wrong with a vehicle file, and where: [`VehicleError`] and its [`Location`].

use std::fmt;

use super::schema::{table_list, Provenance};
use crate::units::{Dimension, UnitError};
use crate::vehicle::validate::Problem;

/// Where in which file something went wrong: displayed as `origin:line` (or `origin`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// File path, or `builtin:NAME`.
    pub origin: String,
    /// 1-based line, where known.
    pub line: Option<usize>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}", self.origin, line),
            None => f.write_str(&self.origin),
        }
    }
}

/// A vehicle file that cannot be used. The message names the origin and line
/// (`path/to/file.toml:12:`), the field path, the offending value and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VehicleError {
    /// No built-in vehicle has this name.
    #[error("no built-in vehicle `{name}`; built-in vehicles: {}", known.join(", "))]
    UnknownBuiltin { at: Location, name: String, known: Vec<&'static str> },
    /// The text is not TOML.
    #[error("{at}: TOML syntax error: {message}")]
    Syntax { at: Location, message: String },
    /// Nothing (or only comments) in the file.
    #[error(
        "{at}: the file is empty; a vehicle file needs the tables {} (see docs/vehicle-file.md)",
        table_list()
    )]
    Empty { at: Location },
    /// A key or table the format does not have.
    #[error("{at}: unknown {kind} `{path}`; {allowed}")]
    UnknownField {
        at: Location,
        path: String,
        /// "field" or "table".
        kind: &'static str,
        /// The names allowed there (and a suggestion, if one is close).
        allowed: String,
    },
    /// A required key or table is absent.
    #[error("{at}: missing {kind} `{path}`: {expected}")]
    MissingField {
        at: Location,
        path: String,
        kind: &'static str,
        expected: String,
    },
    /// A value of the wrong TOML type (a boolean where a quantity belongs, ...).
    #[error("{at}: {path}: expected {expected}, found {found}")]
    WrongType {
        at: Location,
        path: String,
        expected: String,
        found: String,
    },
    /// The value's number or unit cannot be read (see [`UnitError`]).
    #[error("{at}: {path}: {error}")]
    Unit {
        at: Location,
        path: String,
        /// Boxed to keep the error small.
        error: Box<UnitError>,
    },
    /// A plain TOML number where a dimensional quantity belongs.
    #[error("{at}: {path} = {written} has no unit; {} needs one of: {}, written inside a string, e.g. {} = \"{written} {}\"",
        article(*.expected), .expected.accepted().join(", "), last_key(.path), .expected.accepted()[0])]
    BareNumber {
        at: Location,
        path: String,
        written: String,
        expected: Dimension,
    },
    /// A readable value outside the allowed range (a negative mass, g ≤ 0, ...).
    #[error("{at}: {path} = \"{written}\": {allowed}")]
    OutOfRange {
        at: Location,
        path: String,
        written: String,
        allowed: String,
    },
    /// `provenance = "..."` with a spelling the format does not know.
    #[error("{at}: {path}: unknown provenance \"{written}\"; allowed: {}", Provenance::FILE_SPELLINGS.join(", "))]
    UnknownProvenance {
        at: Location,
        path: String,
        written: String,
    },
    /// A coefficient of the other hydrodynamic form.
    #[error("{at}: {path} belongs to the {other} form of [hydrodynamics], but this file says form = \"{form}\"; the {form} form takes: {allowed}")]
    OtherForm {
        at: Location,
        path: String,
        form: &'static str,
        other: &'static str,
        allowed: String,
    },
    /// A readable value outside its physical bound (a negative drag coefficient, an inertia
    /// of 1e-320 kg·m²), or a vehicle that fails [`Vehicle::validate`](crate::Vehicle::validate)
    /// at this field (an ill-conditioned mass matrix, a derived K = ½ρS·C that overflows).
    #[error("{at}: {path} = \"{written}\": {problem}")]
    Implausible {
        at: Location,
        path: String,
        written: String,
        /// Boxed to keep the error small.
        problem: Box<Problem>,
    },
    /// Values that are fine one by one but not together (min > max, a rate limit on an
    /// ideal actuator).
    #[error("{at}: {path}: {message}")]
    Inconsistent {
        at: Location,
        path: String,
        message: String,
    },
}

impl VehicleError {
    /// Where the error is.
    pub fn location(&self) -> &Location {
        match self {
            VehicleError::Syntax { at, .. }
            | VehicleError::UnknownBuiltin { at, .. }
            | VehicleError::Empty { at }
            | VehicleError::UnknownField { at, .. }
            | VehicleError::MissingField { at, .. }
            | VehicleError::WrongType { at, .. }
            | VehicleError::Unit { at, .. }
            | VehicleError::BareNumber { at, .. }
            | VehicleError::OutOfRange { at, .. }
            | VehicleError::UnknownProvenance { at, .. }
            | VehicleError::OtherForm { at, .. }
            | VehicleError::Implausible { at, .. }
            | VehicleError::Inconsistent { at, .. } => at,
        }
    }

    /// The 1-based line, where known.
    pub fn line(&self) -> Option<usize> {
        self.location().line
    }

    /// The dotted field path the error is about, if it is about one.
    pub fn path(&self) -> Option<&str> {
        match self {
            VehicleError::Syntax { .. } | VehicleError::Empty { .. } | VehicleError::UnknownBuiltin { .. } => None,
            VehicleError::UnknownField { path, .. }
            | VehicleError::MissingField { path, .. }
            | VehicleError::WrongType { path, .. }
            | VehicleError::Unit { path, .. }
            | VehicleError::BareNumber { path, .. }
            | VehicleError::OutOfRange { path, .. }
            | VehicleError::UnknownProvenance { path, .. }
            | VehicleError::OtherForm { path, .. }
            | VehicleError::Implausible { path, .. }
            | VehicleError::Inconsistent { path, .. } => Some(path),
        }
    }
}

/// A value inside its hard bound but outside the usual band: the file is accepted, and the
/// value is worth a second look (often a unit off by a factor of 1000).
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleWarning {
    pub at: Location,
    /// Dotted field path.
    pub path: String,
    /// The value as written ("" if the field is not in the file).
    pub written: String,
    /// What is usual, in words with numbers.
    pub usual: String,
}

impl fmt::Display for VehicleWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {} = \"{}\" is unusual (allowed, but check it): {}", self.at, self.path, self.written, self.usual)
    }
}

pub(super) fn article(d: Dimension) -> String {
    let name = d.name();
    let a = if name.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    };
    format!("{a} {name}")
}

fn last_key(path: &str) -> &str {
    let key = path.rsplit('.').next().unwrap_or(path);
    if key == "value" {
        // `mass.m1.value` inside an inline table: the example is `value = "..."`.
        "value"
    } else {
        key
    }
}

