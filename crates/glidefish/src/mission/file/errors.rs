//! Why a mission file was refused. Every variant names where (`origin:line`), the field
//! (`station[2].lat`), the value as written and what is allowed.

use crate::sim::scenario::{At, ScenarioError};
use crate::units::{format_number, UnitError};

/// A rejected mission file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MissionFileError {
    /// Not TOML (the toml crate's message, with its line).
    #[error("{at}: not a valid TOML mission file: {}", source.message().trim())]
    Syntax {
        at: At,
        #[source]
        source: Box<toml::de::Error>,
    },
    /// A key the mission file does not have.
    #[error("{at}: {field}: unknown key \"{key}\"; allowed keys here: {}", allowed.join(", "))]
    UnknownKey { at: At, field: String, key: String, allowed: &'static [&'static str] },
    /// A required key is absent.
    #[error("{at}: {field}: missing; {what}")]
    Missing { at: At, field: String, what: String },
    /// A value of the wrong TOML type (a table where a string is expected, ...).
    #[error("{at}: {field}: {found} given, expected {expected}")]
    WrongType { at: At, field: String, found: &'static str, expected: String },
    /// A quantity that does not read (no unit, a wrong unit, not a number).
    #[error("{at}: {field}: {source}")]
    Quantity {
        at: At,
        field: String,
        #[source]
        source: Box<UnitError>,
    },
    /// A value outside what is allowed (`written` as the file gives it).
    #[error("{at}: {field} = {written}: {allowed}")]
    OutOfRange { at: At, field: String, written: String, allowed: String },
    /// Keys that exclude each other.
    #[error("{at}: {field} and {other} both given; give one")]
    Conflict { at: At, field: String, other: String },
    /// A leg or `start` names a station the file does not have.
    #[error("{at}: {field} = \"{name}\": no such station; stations: {}", if known.is_empty() { "(none)".to_string() } else { known.join(", ") })]
    UnknownStation { at: At, field: String, name: String, known: Vec<String> },
    /// Two stations of one name.
    #[error("{at}: {field} = \"{name}\": a second station of this name (the first is station[{first}]); names must differ")]
    DuplicateStation { at: At, field: String, name: String, first: usize },
    /// Positions given as latitude/longitude without an `[origin]`.
    #[error("{at}: {field}: a latitude/longitude needs the mission's [origin] (lat, lon) to place it in the local frame")]
    NoOrigin { at: At, field: String },
    /// A mission with no stations, no legs and no coverage area.
    #[error("{at}: the mission has no [[station]], no [[leg]] and no [area]; give at least one")]
    Empty { at: At },
    /// The `[area]` polygon is not a simple polygon.
    #[error("{at}: {field}: {problem}")]
    Polygon { at: At, field: String, problem: String },
    /// A station outside the `[area]` polygon.
    #[error("{at}: {field}: station \"{name}\" at north {} m, east {} m is outside the [area] polygon; stations of a coverage mission lie inside it", format_number(*.north), format_number(*.east))]
    OutsideArea { at: At, field: String, name: String, north: f64, east: f64 },
    /// `[current]`, read and checked as a scenario's (its message names the line and key).
    #[error("{source}")]
    Current {
        #[source]
        source: Box<ScenarioError>,
    },
}

impl MissionFileError {
    /// Where the error is (for `Current`, where the scenario reader says).
    pub fn at(&self) -> &At {
        match self {
            MissionFileError::Syntax { at, .. }
            | MissionFileError::UnknownKey { at, .. }
            | MissionFileError::Missing { at, .. }
            | MissionFileError::WrongType { at, .. }
            | MissionFileError::Quantity { at, .. }
            | MissionFileError::OutOfRange { at, .. }
            | MissionFileError::Conflict { at, .. }
            | MissionFileError::UnknownStation { at, .. }
            | MissionFileError::DuplicateStation { at, .. }
            | MissionFileError::NoOrigin { at, .. }
            | MissionFileError::Empty { at }
            | MissionFileError::Polygon { at, .. }
            | MissionFileError::OutsideArea { at, .. } => at,
            MissionFileError::Current { source } => source.at(),
        }
    }

    /// The line (from 1) of the offending value, where known.
    pub fn line(&self) -> Option<usize> {
        self.at().line
    }

    /// The offending field (`station[2].lat`, `leg[0].to`), where there is one.
    pub fn field(&self) -> Option<&str> {
        match self {
            MissionFileError::UnknownKey { field, .. }
            | MissionFileError::Missing { field, .. }
            | MissionFileError::WrongType { field, .. }
            | MissionFileError::Quantity { field, .. }
            | MissionFileError::OutOfRange { field, .. }
            | MissionFileError::Conflict { field, .. }
            | MissionFileError::UnknownStation { field, .. }
            | MissionFileError::DuplicateStation { field, .. }
            | MissionFileError::NoOrigin { field, .. }
            | MissionFileError::Polygon { field, .. }
            | MissionFileError::OutsideArea { field, .. } => Some(field),
            MissionFileError::Current { source } => source.field(),
            MissionFileError::Syntax { .. } | MissionFileError::Empty { .. } => None,
        }
    }
}
