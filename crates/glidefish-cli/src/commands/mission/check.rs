//! `glidefish mission check FILE.toml [--format table|json] [--geojson OUT.geojson]`.

use std::fmt::Write;
use std::path::PathBuf;

use clap::Args;
use glidefish::mission::file::{LegSummary, Summary};
use glidefish::mission::geojson::mission_geojson;
use glidefish::units::format_number;

use super::Format;
use crate::error::{CliError, CliResult};
use crate::render::json::{self, Layout};

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The mission file (TOML), e.g. examples/missions/wintergreen-lake.toml.
    pub file: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Also write the stations, the start and the [area] as GeoJSON (RFC 7946, WGS84 [lon, lat]) to this
    /// file (`-` for standard output); the mission needs an [origin].
    #[arg(long, value_parser = crate::render::paths::file_arg)]
    pub geojson: Option<PathBuf>,
}

pub fn run(a: CheckArgs) -> CliResult {
    let doc = super::load(&a.file)?;
    // the vehicle must exist: a built-in name or a readable, valid vehicle file
    crate::commands::vehicle::resolve(&doc.mission.vehicle).map_err(|e| CliError::bad(format!("{}: vehicle = \"{}\": {e}", a.file.display(), doc.mission.vehicle)))?;
    let summary = Summary::of(&doc);
    if let Some(out) = &a.geojson {
        let fc = mission_geojson(&doc.mission, &doc.readings, None, &[], &[]).map_err(|e| CliError::bad(format!("{}: --geojson: {e}", a.file.display())))?;
        let mut text = json::to_string(&fc, Layout::Records);
        text.push('\n');
        crate::render::write_atomic(out, text.as_bytes())?;
    }
    let text = match a.format {
        Format::Json => format!("{}\n", json::to_string(&summary, Layout::Sections)),
        Format::Table => table(&summary),
    };
    crate::render::write_atomic(std::path::Path::new("-"), text.as_bytes())
}

fn n(x: f64) -> String {
    format_number(x)
}

fn opt(x: Option<f64>) -> String {
    x.map_or_else(|| "-".to_string(), format_number)
}

/// Degrees to 8 decimals (1 mm), trailing zeros dropped: the precision the field tables print.
fn deg(x: f64) -> String {
    let s = format!("{x:.8}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Columns padded to their widest cell, two spaces apart.
fn columns(out: &mut String, rows: &[Vec<String>]) {
    let w: Vec<usize> = (0..rows[0].len()).map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0)).collect();
    for r in rows {
        let line: Vec<String> = r.iter().zip(&w).map(|(c, w)| format!("{c:<w$}")).collect();
        let _ = writeln!(out, "  {}", line.join("  ").trim_end());
    }
}

fn leg_detail(l: &LegSummary) -> String {
    let mut parts = Vec::new();
    if let Some([shallow, deep]) = l.depths_m {
        parts.push(match l.kind {
            "yo" => format!("dive to {} m, climb to {} m", n(deep), n(shallow)),
            _ => format!("down to {} m, up to {} m", n(deep), n(shallow)),
        });
    }
    if let Some(c) = l.cycles {
        parts.push(format!("{c} cycle{}", if c == 1 { "" } else { "s" }));
    }
    if let Some(a) = l.glide_angle_deg {
        parts.push(format!("glide angle {} deg", n(a)));
    }
    if let (Some(k), Some(t)) = (l.curvature_per_m, l.torsion_per_m) {
        parts.push(format!("curvature {} 1/m, torsion {} 1/m", n(k), n(t)));
    }
    if let Some(v) = l.speed_m_s {
        parts.push(format!("{} m/s", n(v)));
    }
    if let Some(m0) = l.m0_kg {
        parts.push(format!("m0 {} g", n(m0 * 1e3)));
    }
    if let Some(r) = l.r_p1_m {
        parts.push(format!("r_p1 {} cm", n(r * 1e2)));
    }
    if let Some(t) = l.tail_deg {
        parts.push(format!("tail {} deg", n(t)));
    }
    if let Some(d) = l.duration_s {
        parts.push(format!("{} s", n(d)));
    }
    if l.choice == Some("planner") {
        parts.push(format!("{} chosen by the planner", if l.kind == "yo" { "glide" } else { "spiral" }));
    }
    parts.join(", ")
}

fn table(s: &Summary) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "mission: {}", if s.name.is_empty() { "(unnamed)" } else { &s.name });
    let _ = writeln!(out, "vehicle: {}", s.vehicle);
    match s.origin_deg {
        Some([lat, lon]) => {
            let _ = writeln!(out, "origin: lat {} deg, lon {} deg (WGS84); local frame: north, east (m), depth down", deg(lat), deg(lon));
        }
        None => {
            let _ = writeln!(out, "origin: none (local metres only)");
        }
    }
    let _ = writeln!(out, "start: north {} m, east {} m", n(s.start.north_m), n(s.start.east_m));
    let _ = writeln!(out, "limits: battery {} J ({} Wh), max depth {} m, max time {} s", n(s.battery_J), n(s.battery_Wh), n(s.max_depth_m), n(s.max_time_s));
    let _ = writeln!(out, "sensor: {} Hz, depth bin {} m", n(s.sensor_rate_Hz), n(s.depth_bin_m));
    match s.current_velocity_m_s {
        Some(v) if s.current != "still water" => {
            let _ = writeln!(out, "current: {} ({}, {}, {}) m/s north, east, down", s.current, n(v[0]), n(v[1]), n(v[2]));
        }
        _ => {
            let _ = writeln!(out, "current: {}", s.current);
        }
    }
    let _ = writeln!(out, "stations: {} (path through them {} m)", s.stations.len(), n(s.station_path_m));
    if !s.stations.is_empty() {
        let mut rows = vec![["#", "name", "lat_deg", "lon_deg", "north_m", "east_m", "from_previous_m", "water_depth_m", "sampling_depths_m"].map(String::from).to_vec()];
        for (i, st) in s.stations.iter().enumerate() {
            let depths = if st.sampling_depths_m.is_empty() { "-".to_string() } else { st.sampling_depths_m.iter().map(|&d| n(d)).collect::<Vec<_>>().join(" ") };
            rows.push(vec![i.to_string(), st.name.clone(), st.lat_deg.map_or_else(|| "-".into(), deg), st.lon_deg.map_or_else(|| "-".into(), deg), n(st.north_m), n(st.east_m), opt(st.from_previous_m), n(st.water_depth_m), depths]);
        }
        columns(&mut out, &rows);
    }
    let _ = writeln!(out, "legs: {}", s.legs.len());
    if !s.legs.is_empty() {
        let mut rows = vec![["#", "kind", "target", "details"].map(String::from).to_vec()];
        for (i, l) in s.legs.iter().enumerate() {
            rows.push(vec![i.to_string(), l.kind.to_string(), l.target.clone().unwrap_or_else(|| "(where it is)".into()), leg_detail(l)]);
        }
        columns(&mut out, &rows);
    }
    if let Some(a) = &s.area {
        let _ = writeln!(
            out,
            "area: {} vertices, {} m^2, resolution {} m horizontal, {} m vertical, water depth {} m",
            a.vertices,
            n(a.area_m2),
            n(a.horizontal_resolution_m),
            n(a.vertical_resolution_m),
            n(a.water_depth_m)
        );
    }
    out
}
