//! Scenario files for `glidefish simulate`: read the file, parse it with
//! [`glidefish::sim::scenario`] (format: docs/scenario-file.md), and locate a vehicle path
//! relative to the file.

use std::path::Path;

use glidefish::sim::scenario::{self, Scenario};

use crate::error::{CliError, CliResult};

/// Read and check a scenario file.
pub fn load(path: &Path) -> CliResult<Scenario> {
    let text = glidefish::files::input::read_text(path).map_err(|e| match e {
        glidefish::files::input::InputError::Io { source, .. } => CliError::bad(format!("scenario {}: cannot read: {source}", path.display())),
        e => CliError::bad(format!("scenario {e}")),
    })?;
    let mut sc = scenario::parse_str(&text, &path.display().to_string()).map_err(|e| CliError::bad(e.to_string()))?;
    // a vehicle file named relative to the scenario file
    sc.vehicle = sc.vehicle.map(|v| {
        let candidate = path.parent().unwrap_or(Path::new(".")).join(&v);
        if v.ends_with(".toml") && candidate.exists() {
            candidate.display().to_string()
        } else {
            v
        }
    });
    Ok(sc)
}
