//! The mission file (TOML; the format is in docs/mission-file.md): a vehicle, an origin as
//! WGS84 latitude/longitude, stations, limits, the sensor, a current, an optional coverage
//! area, and legs, every quantity with its unit. [`parse_str`] reads the text into a
//! [`crate::mission::spec::Mission`] in the local frame (by [`crate::mission::geodesy`]);
//! every refusal is a [`MissionFileError`] naming the line, the field, the value and what is
//! allowed.

mod errors;
mod parse;
pub mod polygon;
mod summary;

pub use errors::MissionFileError;
pub use summary::{AreaSummary, LegSummary, LocalPoint, StationSummary, Summary};
pub use parse::{parse_str, MissionDocument, DEFAULT_SENSOR, MAX_BATTERY, MAX_CYCLES, MAX_ITEMS, MAX_MAX_DEPTH, MAX_MISSION_TIME, MAX_SENSOR_RATE, MAX_SPEED};
