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
pub mod plan;
mod run;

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
    /// Plan a mission: each leg's motion and controls from the steady (inverse) glides and spirals, the
    /// predicted time, travel, energy by consumer and samples per depth bin, and whether it fits the
    /// battery, the time, the depth limit and the water depths (docs/mission-planning.md). A mission
    /// with an [area] is planned by the coverage planner: spiral- and yo-based plans side by side.
    ///
    /// Exit code 2 for bad input and for a plan that does not fit (the table is printed first, then the
    /// constraint that fails and by how much); 1 when a steady solve fails.
    ///
    /// Example: glidefish mission plan examples/missions/wintergreen-lake.toml
    Plan(PlanArgs),
    /// Plan a mission and run the plan on the full model in the closed loop: surface swims, heading-held
    /// glides with depth-triggered inflections, spirals, in the file's current, with a virtual sensor
    /// (docs/mission-run.md). Reports the plan against the simulation: time, energy, the arrival error at
    /// each station, the depth reached and the drift. --out DIR writes track.csv, samples.csv,
    /// mission.geojson and the figures map.png, depth.png, profile.png.
    ///
    /// Example: glidefish mission run examples/missions/wintergreen-lake.toml --out wintergreen
    Run(run::RunArgs),
}

#[derive(Debug, clap::Args)]
pub struct PlanArgs {
    /// The mission file (TOML), e.g. examples/missions/wintergreen-lake.toml.
    pub file: std::path::PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: plan::PlanFormat,
    /// Write plan.csv to this folder (created if missing), e.g. plan/.
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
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
        MissionCmd::Plan(a) => plan_cmd(a),
        MissionCmd::Run(a) => run::run(a),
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

fn plan_cmd(a: PlanArgs) -> CliResult {
    let origin = a.file.display().to_string();
    let doc = load(&a.file)?;
    let m = &doc.mission;
    let vehicle = crate::commands::vehicle::resolve(&m.vehicle).map_err(|e| CliError::bad(format!("{origin}: vehicle = \"{}\": {e}", m.vehicle)))?;
    let coverage = match (&m.area, m.resolution, m.area_water_depth) {
        (Some(polygon), Some(r), Some(water_depth)) => Some(glidefish::mission::plan::coverage::CoverageRequest {
            polygon: polygon.clone(),
            horizontal: r.horizontal,
            vertical: r.vertical,
            water_depth,
        }),
        _ => None,
    };
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir).map_err(|e| CliError::bad(format!("--out {}: cannot create the folder: {e}", dir.display())))?;
    }
    let (text, verdict) = plan::run(&origin, m, &vehicle, coverage.as_ref(), a.format, a.out.as_deref());
    let mut text = text;
    if !text.ends_with('\n') {
        text.push('\n');
    }
    crate::render::write_atomic(Path::new("-"), text.as_bytes())?;
    verdict
}
