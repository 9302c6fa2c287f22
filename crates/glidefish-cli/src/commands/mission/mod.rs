//! `glidefish mission …`: mission files (docs/mission-file.md).
//!
//! - `mission check FILE.toml` ([`check`]): validate a mission file and print its summary.
//!
//! [`load`] reads and parses a mission file for every subcommand.

use std::path::Path;

use clap::{Subcommand, ValueEnum};
use glidefish::mission::file::{parse_str, MissionDocument};

use crate::error::{CliError, CliResult};

mod check;

#[derive(Debug, Subcommand)]
pub enum MissionCmd {
    /// Validate a mission file and print its summary: stations with local coordinates (m north and east of
    /// the origin) and the distance from the one before, legs, limits, area.
    ///
    /// Exit code 2 with a message naming the line, the field, the value and what is allowed when the file
    /// is wrong (a latitude beyond ±90°, a depth below the bottom or beyond limits.max_depth, a missing
    /// unit, an unknown key or station, a station outside the [area], ...). Format: docs/mission-file.md.
    ///
    /// Example: glidefish mission check examples/missions/wintergreen-lake.toml
    Check(check::CheckArgs),
}

/// Output format of the mission commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Table,
    Json,
}

pub fn run(cmd: MissionCmd) -> CliResult {
    match cmd {
        MissionCmd::Check(a) => check::run(a),
    }
}

/// Read and parse a mission file; a vehicle file named in it is resolved relative to the file.
/// Bad input is exit 2 with the parser's message.
pub fn load(path: &Path) -> CliResult<MissionDocument> {
    let text = glidefish::files::input::read_text(path).map_err(|e| match e {
        glidefish::files::input::InputError::Io { source, .. } => CliError::bad(format!("mission {}: cannot read: {source}", path.display())),
        e => CliError::bad(format!("mission {e}")),
    })?;
    let mut doc = parse_str(&text, &path.display().to_string()).map_err(|e| CliError::bad(e.to_string()))?;
    let v = &doc.mission.vehicle;
    let candidate = path.parent().unwrap_or(Path::new(".")).join(v);
    if v.ends_with(".toml") && candidate.exists() {
        doc.mission.vehicle = candidate.display().to_string();
    }
    Ok(doc)
}
