//! Rendering of results: CSV, tables, plots, and safe file writing.

pub mod bifurcation;
// every figure's file: SVG drawn in quarter points, PNG by resvg, PDF by svg2pdf
pub mod canvas;
pub mod collect;
pub mod csv;
pub mod heatmap;
pub mod json;
pub mod lines;
// the executed mission's CSV and figures (issue 14)
pub mod mission;
pub mod output;
// output paths checked when the command line is parsed (extensions, writable)
pub mod paths;
#[cfg(feature = "parquet")]
pub mod parquet;
// called by `track run` (the 2-DOF tracking runs, Fig 8.12)
pub mod path3d;
pub mod plot;
pub mod record;
pub mod regime_map;
// sizes, fonts, line widths and colours of every figure
pub mod style;
// titles from a run's controls (schedules included)
pub mod title;

use std::path::Path;

pub use output::{render_atomic, write_atomic};
pub use style::PALETTE;

use crate::error::{CliError, CliResult};

/// Check, before any work, that a figure can be written to `out`: an extension of
/// [`paths::FIGURE_EXTENSIONS`] (any case), and a directory that takes the file.
pub fn check_figure_path(out: &Path) -> CliResult {
    paths::figure(out).map_err(|e| CliError::bad(format!("--plot {e}")))
}

/// A column name `NAME_UNIT` (`phi_deg`, `v1_m_s`, `curvature_per_m`) as its symbol and unit:
/// ("φ", "deg"). A name without a known unit suffix comes back whole, with an empty unit.
pub fn split_unit(col: &str) -> (String, String) {
    // longest suffixes first
    const UNITS: [(&str, &str); 12] = [
        ("_rad_s", "rad/s"),
        ("_ug_L", "µg/L"),
        ("_per_m", "1/m"),
        ("_kg_m", "kg·m"),
        ("_m_s", "m/s"),
        ("_deg", "deg"),
        ("_rad", "rad"),
        ("_kg", "kg"),
        ("_cm", "cm"),
        ("_s", "s"),
        ("_m", "m"),
        ("_g", "g"),
    ];
    let (name, unit) = UNITS.iter().find_map(|(suffix, unit)| col.strip_suffix(suffix).map(|n| (n, *unit))).unwrap_or((col, ""));
    let symbol = match name {
        "phi" => "φ".to_string(),
        "theta" => "θ".to_string(),
        "psi" => "ψ".to_string(),
        "alpha" => "α".to_string(),
        "beta" => "β".to_string(),
        "tail" | "delta" => "tail angle δ".to_string(),
        "curvature" => "curvature κ".to_string(),
        "torsion" => "torsion τ".to_string(),
        n if n.starts_with('w') && n.len() == 2 => format!("ω{}", &n[1..]),
        n => n.to_string(),
    };
    (symbol, unit.to_string())
}

/// An axis label with its unit: `phi_deg` → `φ (deg)`, `R_m` → `R (m)`; a label that is
/// already written for people (no unit suffix) is kept as it is.
pub fn axis_label(col: &str) -> String {
    match split_unit(col) {
        (name, unit) if unit.is_empty() => name,
        (name, unit) => format!("{} ({unit})", symbol(&name)),
    }
}

/// A quantity's name as figures write it (the name of [`split_unit`], which tables keep as
/// typed): `m0` → `m₀`, `V_vertical` → `vertical speed`; other names unchanged.
pub fn symbol(name: &str) -> String {
    match name {
        "m0" => "m₀",
        "V_vertical" | "V_v" => "vertical speed",
        "V_h" => "horizontal speed",
        "glide_angle" => "glide angle",
        n => n,
    }
    .to_string()
}

/// Check that `path` names an output format this build can write (by extension, any case):
/// .csv always, .parquet with the `parquet` feature; a character device, FIFO or `-`
/// (standard output) takes CSV under any name. Called before any work is done, so that a
/// bad name costs nothing and writes nothing. The directory must exist and take the file.
pub fn check_output_path(path: &Path) -> CliResult {
    check_output_extension(path)?;
    paths::writable(path).map_err(CliError::bad)
}

/// The extension part of [`check_output_path`].
fn check_output_extension(path: &Path) -> CliResult {
    let ext = path.extension().map(|e| e.to_string_lossy());
    match ext.as_deref().map(str::to_ascii_lowercase).as_deref() {
        Some("csv") => Ok(()),
        #[cfg(feature = "parquet")]
        Some("parquet") => Ok(()),
        #[cfg(not(feature = "parquet"))]
        Some("parquet") => Err(CliError::bad(format!(
            "{}: Parquet output needs the `parquet` feature: cargo build --release -p glidefish-cli --features parquet",
            path.display()
        ))),
        _ if output::is_stream(path) => Ok(()),
        _ => Err(CliError::bad(format!(
            "{}: unknown output extension {}; accepted: .csv, .parquet",
            path.display(),
            match ext {
                Some(e) => format!("\".{e}\""),
                None => "(none)".to_string(),
            }
        ))),
    }
}

/// Write a trajectory to `path`, choosing the format by extension: .csv, .parquet (feature `parquet`).
pub fn write_trajectory(traj: &glidefish::sim::Trajectory, path: &Path) -> CliResult {
    check_output_path(path)?;
    #[cfg(feature = "parquet")]
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("parquet")) {
        return parquet::write_trajectory(traj, path);
    }
    write_atomic(path, csv::trajectory_csv(traj).as_bytes())
}

