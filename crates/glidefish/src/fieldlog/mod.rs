//! Field logs (Chapter 9: Grace logged depth, pitch, roll, yaw, GPS fixes at the surface and
//! its sensor): reading a logger's CSV through a column mapping, finding the steady glide
//! and spiral segments, setting the model's steady motions at the logged controls beside
//! them, and calibrating the model from them with [`crate::identify`].
//!
//! ```text
//! LOG.csv + MAP.toml ──import──► FieldLog ──detect──► [Segment] ──compare──► model vs log
//!                                                        └──────calibrate──► identify::Fit
//! ```
//!
//! [`mapping`] parses the mapping TOML (docs/field-log.md), [`import`] reads the rows in SI
//! units, [`segments`] detects the steady segments, [`compare`] solves the steady glide or
//! spiral at each segment's controls, [`calibrate`] fits named parameters to the segments.
//! [`read`] does the first three steps on texts.

pub mod calibrate;
pub mod compare;
pub mod import;
pub mod mapping;
pub mod segments;

pub use calibrate::{calibrate, observations, Calibration, CalibrationReport};
pub use compare::{compare, Compared, SegmentComparison};
pub use import::{import, FieldLog, LogRow};
pub use mapping::{Mapping, Quantity};
pub use segments::{detect, geodesic_distance, DetectorOptions, FixTravel, Segment, SegmentKind, Stat};

use crate::datafile::{DataFile, DataFileError};
use crate::equilibrium::EquilibriumError;
use crate::identify::IdentifyError;
use crate::units::UnitError;
use crate::vehicle::OutOfRange;

/// What went wrong. Every variant but [`FieldLogError::Equilibrium`] and a failed fit is bad
/// input ([`FieldLogError::is_bad_input`]); each names the file, the line and the field or
/// column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FieldLogError {
    /// The mapping is not TOML, has an unknown key or a value of the wrong type.
    #[error("{origin}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    MapSyntax { origin: String, line: Option<usize>, message: String },
    /// A required entry of the mapping is missing.
    #[error("{origin}:{line}: {field} is missing")]
    MapMissing { origin: String, line: usize, field: String },
    /// A column's unit that its quantity cannot have.
    #[error("{origin}:{line}: {field} = \"{unit}\": {source}")]
    MapUnit {
        origin: String,
        line: usize,
        field: String,
        unit: String,
        #[source]
        source: UnitError,
    },
    /// A quantity of the mapping that does not parse or has the wrong unit.
    #[error("{origin}:{line}: {field}: {source}")]
    MapQuantity {
        origin: String,
        line: usize,
        field: String,
        #[source]
        source: UnitError,
    },
    /// A value outside what is allowed.
    #[error("{origin}:{line}: {field} = {written}: must be {allowed}")]
    MapValue { origin: String, line: usize, field: String, written: String, allowed: String },
    /// A control given both as a column and in a `[[controls]]` range.
    #[error("{origin}:{line}: {field} and {other} both given; give one")]
    MapConflict { origin: String, line: usize, field: String, other: String },
    /// The CSV itself (width, header, a cell that is not a number).
    #[error(transparent)]
    Data(#[from] DataFileError),
    /// A mapped column the log does not have.
    #[error("{origin}: no column \"{column}\" (mapped by {field}); the log's columns: {}", columns.join(", "))]
    MissingColumn { origin: String, column: String, field: String, columns: Vec<String> },
    #[error("{origin}:{line}: column {column}: time {t} s does not increase (line {previous_line} has {previous} s)")]
    TimeNotIncreasing { origin: String, line: usize, column: String, t: f64, previous: f64, previous_line: usize },
    #[error("{origin}:{line}: column {column}: {value} is out of range: {allowed}")]
    OutOfRange { origin: String, line: usize, column: String, value: String, allowed: String },
    #[error("{origin}:{line}: column {given} has a GPS fix but column {missing} is empty; a fix needs both")]
    HalfFix { origin: String, line: usize, given: String, missing: String },
    #[error("{origin}: no steady segments found (see docs/field-log.md for the detector's thresholds)")]
    NoSegments { origin: String },
    #[error("segment {segment} ({controls}): {source}")]
    OutsideActuatorRange {
        segment: usize,
        controls: String,
        #[source]
        source: OutOfRange,
    },
    /// The model has no steady motion at a segment's controls.
    #[error("segment {segment} ({kind}): the model's steady motion at {controls} cannot be solved: {source}")]
    Equilibrium {
        segment: usize,
        kind: &'static str,
        controls: String,
        #[source]
        source: EquilibriumError,
    },
    #[error(transparent)]
    Identify(#[from] IdentifyError),
}

impl FieldLogError {
    /// Whether the input is wrong (rather than a computation failing).
    pub fn is_bad_input(&self) -> bool {
        match self {
            FieldLogError::Equilibrium { .. } => false,
            FieldLogError::Identify(e) => e.is_bad_input(),
            _ => true,
        }
    }
}

/// Parse a mapping and a log (texts; the origins name them in messages), import the log and
/// detect its steady segments with the mapping's detector options.
pub fn read(log_text: &str, log_origin: &str, map_text: &str, map_origin: &str) -> Result<(Mapping, FieldLog, Vec<Segment>), FieldLogError> {
    let map = mapping::parse(map_text, map_origin)?;
    let data = DataFile::parse(log_text, log_origin)?;
    let log = import(&data, &map)?;
    let segments = detect(&log, &map.detector);
    Ok((map, log, segments))
}

/// What `log import` reports: the log, its fixes, the detector's thresholds and the segments.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ImportReport {
    pub log: String,
    pub mapping: String,
    pub rows: usize,
    pub fixes: usize,
    #[cfg_attr(feature = "serde", serde(rename = "t_first_s"))]
    pub t_first: f64,
    #[cfg_attr(feature = "serde", serde(rename = "t_last_s"))]
    pub t_last: f64,
    pub sensor_unit: Option<String>,
    pub detector: DetectorOptions,
    pub segments: Vec<Segment>,
}

impl ImportReport {
    pub fn new(map: &Mapping, log: &FieldLog, segments: &[Segment]) -> Self {
        ImportReport {
            log: log.origin.clone(),
            mapping: map.origin.clone(),
            rows: log.rows.len(),
            fixes: log.fixes().count(),
            t_first: log.rows.first().map_or(f64::NAN, |r| r.t),
            t_last: log.rows.last().map_or(f64::NAN, |r| r.t),
            sensor_unit: log.sensor_unit.clone(),
            detector: map.detector,
            segments: segments.to_vec(),
        }
    }
}

/// What `log compare` reports: the model against each segment, and the calibration if one
/// was asked for.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct CompareReport {
    pub log: String,
    pub vehicle: String,
    pub segments: Vec<SegmentComparison>,
    pub calibration: Option<CalibrationReport>,
}
