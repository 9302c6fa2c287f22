//! `glidefish log import|compare`: field logs (docs/field-log.md). The mapping, the import,
//! the steady-segment detector, the comparison and the calibration are the library's
//! ([`glidefish::fieldlog`]); this module parses the arguments and renders.

mod compare;
mod import;

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use glidefish::fieldlog::{self, FieldLog, FieldLogError, Mapping, Segment};

pub use compare::CompareArgs;
pub use import::ImportArgs;

use crate::error::{CliError, CliResult};

#[derive(Debug, Subcommand)]
pub enum LogCmd {
    /// Read a field log through its column mapping and print its steady glide and spiral
    /// segments (time span, attitude, depth and yaw rate, controls, speed between GPS fixes).
    Import(ImportArgs),
    /// Set the model's steady glide or spiral at each segment's logged controls beside the log
    /// (pitch, roll, depth rate, yaw rate), and optionally calibrate parameters from the
    /// segments (`--identify CD0,mw_rw3`).
    Compare(CompareArgs),
}

/// The log and its mapping, the arguments both commands share.
#[derive(Debug, Args)]
pub struct LogFiles {
    /// The log (CSV: time, depth, pitch, roll, yaw, GPS fixes, sensor, controls), e.g.
    /// examples/logs/synthetic-grace-drag.csv.
    pub log: PathBuf,
    /// The column mapping (TOML; docs/field-log.md), e.g. examples/logs/synthetic-grace.toml.
    #[arg(long = "map", value_name = "MAP.toml")]
    pub map: PathBuf,
}

pub fn run(cmd: LogCmd) -> CliResult {
    match cmd {
        LogCmd::Import(a) => import::run(a),
        LogCmd::Compare(a) => compare::run(a),
    }
}

/// Exit 2 for bad input, 1 for a computation that failed.
pub fn log_error(e: FieldLogError) -> CliError {
    if e.is_bad_input() {
        CliError::bad(e.to_string())
    } else {
        CliError::failed(e.to_string())
    }
}

fn read_text(path: &Path) -> CliResult<String> {
    glidefish::files::input::read_text(path).map_err(|e| CliError::bad(e.to_string()))
}

/// Read, import and detect.
fn read(files: &LogFiles) -> CliResult<(Mapping, FieldLog, Vec<Segment>)> {
    let map_text = read_text(&files.map)?;
    let log_text = read_text(&files.log)?;
    fieldlog::read(&log_text, &files.log.display().to_string(), &map_text, &files.map.display().to_string()).map_err(log_error)
}

/// An angle in degrees, a number to a fixed number of decimals, "-" for NaN.
fn fixed(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        "-".into()
    }
}
