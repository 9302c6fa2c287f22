//! `glidefish log import LOG.csv --map MAP.toml`: the steady segments of a field log.

use std::path::PathBuf;

use clap::Args;
use glidefish::fieldlog::{ImportReport, Segment};

use super::{fixed, read, LogFiles};
use crate::commands::steady::print_output;
use crate::error::CliResult;
use crate::render::json::{self, Layout};
use crate::render::record::Format;
use crate::render::write_atomic;

#[derive(Debug, Args)]
pub struct ImportArgs {
    #[command(flatten)]
    pub files: LogFiles,
    /// Output format (table, json, or csv of the segments).
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Also write the segments as CSV to this file (`-`: standard output).
    #[arg(long, value_parser = crate::render::paths::file_arg, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
}

pub fn run(a: ImportArgs) -> CliResult {
    print_output(a.format, compute(&a))
}

fn compute(a: &ImportArgs) -> CliResult<String> {
    let (map, log, segments) = read(&a.files)?;
    if let Some(out) = &a.out {
        write_atomic(out, csv(&segments).as_bytes())?;
    }
    let report = ImportReport::new(&map, &log, &segments);
    Ok(match a.format {
        Format::Json => json::to_string(&report, Layout::Sections) + "\n",
        Format::Csv => csv(&segments),
        Format::Table => table(&report),
    })
}

/// The CSV columns of a segment.
const COLUMNS: [&str; 21] = [
    "segment", "kind", "t_start_s", "t_end_s", "samples", "m0_kg", "r_p1_m", "tail_deg", "pitch_deg", "pitch_std_deg", "roll_deg", "roll_std_deg", "depth_rate_m_s", "depth_rate_std_m_s", "yaw_rate_rad_s",
    "yaw_rate_std_rad_s", "depth_start_m", "depth_end_m", "fix_from_s", "fix_to_s", "horizontal_speed_m_s",
];

fn csv(segments: &[Segment]) -> String {
    let mut out = COLUMNS.join(",") + "\n";
    for s in segments {
        let f = s.fixes;
        let cells = [
            s.index.to_string(),
            s.kind.as_str().to_string(),
            format!("{}", s.t_start),
            format!("{}", s.t_end),
            s.samples.to_string(),
            // SI keys (docs/output-conventions.md); the table shows g and mm
            format!("{}", glidefish::units::decimal::snap(s.m0)),
            format!("{}", glidefish::units::decimal::snap(s.r_p1)),
            format!("{}", glidefish::units::decimal::snap(s.tail.to_degrees())),
            fixed(s.pitch.mean.to_degrees(), 4),
            fixed(s.pitch.std.to_degrees(), 4),
            fixed(s.roll.mean.to_degrees(), 4),
            fixed(s.roll.std.to_degrees(), 4),
            fixed(s.depth_rate.mean, 6),
            fixed(s.depth_rate.std, 6),
            fixed(s.yaw_rate.mean, 7),
            fixed(s.yaw_rate.std, 7),
            fixed(s.depth_start, 3),
            fixed(s.depth_end, 3),
            f.map_or(String::new(), |f| format!("{}", f.t_from)),
            f.map_or(String::new(), |f| format!("{}", f.t_to)),
            f.map_or(String::new(), |f| fixed(f.speed, 5)),
        ];
        out += &cells.join(",");
        out.push('\n');
    }
    out
}

fn table(r: &ImportReport) -> String {
    let mut out = format!(
        "log {} (mapping {}): {} rows, {:.1}–{:.1} s, {} GPS fixes{}\n",
        r.log,
        r.mapping,
        r.rows,
        r.t_first,
        r.t_last,
        r.fixes,
        r.sensor_unit.as_ref().map(|u| format!(", sensor in {u}")).unwrap_or_default()
    );
    let d = &r.detector;
    out += &format!(
        "detector: windows of {} s, at least {} s; bands pitch {}°, roll {}°, depth rate {} m/s, yaw rate {}°/s; spiral from |yaw rate| {}°/s; below {} m\n",
        d.window,
        d.min_duration,
        fixed(d.pitch_band.to_degrees(), 2),
        fixed(d.roll_band.to_degrees(), 2),
        d.depth_rate_band,
        fixed(d.yaw_rate_band.to_degrees(), 3),
        fixed(d.spiral_yaw_rate.to_degrees(), 3),
        d.surface_depth
    );
    if r.segments.is_empty() {
        out += "no steady segments found\n";
        return out;
    }
    out += &format!("{} steady segments (mean ± std):\n", r.segments.len());
    out += &format!(
        "{:>3}  {:<11} {:>15}  {:>6} {:>6} {:>5}  {:>15} {:>14} {:>18} {:>16}  {:>10}\n",
        "#", "kind", "t (s)", "m0 g", "rp1 mm", "tail°", "pitch (°)", "roll (°)", "depth rate (m/s)", "yaw rate (°/s)", "fixes m/s"
    );
    for s in &r.segments {
        let pm = |a: f64, b: f64, d: usize| format!("{} ± {}", fixed(a, d), fixed(b, d));
        out += &format!(
            "{:>3}  {:<11} {:>15}  {:>6} {:>6} {:>5}  {:>15} {:>14} {:>18} {:>16}  {:>10}\n",
            s.index,
            s.kind.as_str(),
            format!("{:.1}–{:.1}", s.t_start, s.t_end),
            fixed(s.m0 * 1e3, 1),
            fixed(s.r_p1 * 1e3, 2),
            fixed(s.tail.to_degrees(), 1),
            pm(s.pitch.mean.to_degrees(), s.pitch.std.to_degrees(), 2),
            pm(s.roll.mean.to_degrees(), s.roll.std.to_degrees(), 2),
            pm(s.depth_rate.mean, s.depth_rate.std, 4),
            pm(s.yaw_rate.mean.to_degrees(), s.yaw_rate.std.to_degrees(), 3),
            s.fixes.map_or("-".to_string(), |f| fixed(f.speed, 4)),
        );
    }
    out
}
