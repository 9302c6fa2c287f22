//! `glidefish mission run FILE.toml`: plan the mission, run the plan on the full model in the
//! closed loop (docs/mission-run.md), and report the plan against the simulation: time, energy,
//! the arrival error at each station, the depth reached and the drift in the current. `--out
//! DIR` writes the track and the samples as CSV, the planned and simulated tracks and the
//! samples as GeoJSON (with an `[origin]`), and the map, depth and profile figures.
//!
//! Exit codes: 2 for bad input and for a plan that does not fit (as `mission plan`), 1 for a
//! run that fails (grounded, stalled, over its time cap, a failed integration: the message says
//! when and where).

use std::fmt::Write;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use glidefish::datafile::DataFile;
use glidefish::mission::compare::{compare, Comparison};
use glidefish::mission::execute::{execute, Bottom, Environment, ExecuteOptions, MissionRun};
use glidefish::mission::field::{Bloom, Field, Grid};
use glidefish::mission::geojson::{mission_geojson, SamplePoint, TrackPoint as GeoTrackPoint};
use glidefish::mission::plan::{self as planner, PlanOptions};
use glidefish::mission::spec::{Mission, Plan, Point};
use glidefish::sim::sensors::SensorSuite;

use super::Format;
use crate::error::{CliError, CliResult};
use crate::render::json::{self, Layout};
use crate::render::mission as figures;

/// The format of the figures `--out` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FigureFormat {
    Png,
    Svg,
    Pdf,
}

impl FigureFormat {
    fn ext(self) -> &'static str {
        match self {
            FigureFormat::Png => "png",
            FigureFormat::Svg => "svg",
            FigureFormat::Pdf => "pdf",
        }
    }
}

/// The instruments the flight computer reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum InstrumentsArg {
    /// Exact readings at every tick.
    Ideal,
    /// Grace's 10 Hz instruments with noise (assumed values, docs/scenario-file.md).
    Grace,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// The mission file (TOML, docs/mission-file.md), e.g. examples/missions/wintergreen-lake.toml.
    pub file: PathBuf,
    /// Output format of the report.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Write track.csv, samples.csv, mission.geojson (with an [origin]) and the figures map.png,
    /// depth.png, profile.png to this folder (created if missing), e.g. wintergreen/.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The format of the figures in --out: map.png, map.svg or map.pdf (and depth, profile).
    #[arg(long, value_enum, default_value = "png", requires = "out")]
    pub figure_format: FigureFormat,
    #[command(flatten)]
    pub figure: crate::cli::FigureArgs,
    /// The scalar field the virtual sensor reads: a CSV grid with columns north_m, east_m,
    /// depth_m and the value column (--field-column) [default: the built-in bloom, centred on
    /// the first station (docs/mission-run.md)].
    #[arg(long)]
    pub field: Option<PathBuf>,
    /// The value column of --field.
    #[arg(long, default_value = "value", requires = "field")]
    pub field_column: String,
    /// The instruments.
    #[arg(long, value_enum, default_value = "ideal")]
    pub instruments: InstrumentsArg,
    /// Noise seed of the instruments.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// What `mission run --format json` prints.
#[derive(serde::Serialize)]
struct Report<'a> {
    mission: &'a str,
    comparison: &'a Comparison,
    segments: &'a [glidefish::mission::execute::SegmentReport],
    usage: &'a glidefish::mission::execute::Usage,
    bins: &'a [glidefish::mission::execute::DepthBin],
    samples: usize,
}

pub fn run(a: RunArgs) -> CliResult {
    let origin = a.file.display().to_string();
    let doc = super::load(&a.file)?;
    let mission = &doc.mission;
    let vehicle = crate::commands::vehicle::resolve(&mission.vehicle).map_err(|e| CliError::bad(format!("{origin}: vehicle = \"{}\": {e}", mission.vehicle)))?;
    if mission.area.is_some() && mission.legs.is_empty() {
        return Err(CliError::bad(format!(
            "{origin}: a coverage mission (an [area] without legs) is planned by `mission plan`; `mission run` runs a mission's legs: write the chosen plan's legs into the file"
        )));
    }
    let report = planner::plan(mission, &vehicle, &PlanOptions::default()).map_err(|e| super::plan::plan_error(&origin, &e))?;
    let plan = &report.plan;
    let field = match &a.field {
        Some(path) => {
            let text = glidefish::files::input::read_text(path).map_err(|e| CliError::bad(format!("--field {e}")))?;
            let d = DataFile::parse(&text, &path.display().to_string()).map_err(|e| CliError::bad(format!("--field {e}")))?;
            Field::Grid(Grid::from_datafile(&d, &a.field_column).map_err(|e| CliError::bad(format!("--field {e}")))?)
        }
        None => Field::Bloom(Bloom::wintergreen(mission.stations.first().map_or(mission.start, |s| s.position))),
    };
    let env = Environment {
        current: mission.current.clone(),
        bottom: if mission.stations.is_empty() {
            mission.area_water_depth.map_or(Bottom::Unlimited, Bottom::Flat)
        } else {
            Bottom::Stations(mission.stations.iter().map(|s| (s.position, s.water_depth)).collect())
        },
        stations: mission.stations.iter().map(|s| s.position).collect(),
        field: Some(field),
    };
    let opts = ExecuteOptions {
        sensor: mission.sensor,
        instruments: match a.instruments {
            InstrumentsArg::Ideal => SensorSuite::ideal(),
            InstrumentsArg::Grace => SensorSuite::grace(),
        },
        seed: a.seed,
        ..ExecuteOptions::default()
    };
    let sim = execute(&vehicle, plan, &env, &opts).map_err(|e| CliError::failed(format!("{origin}: {e}")))?;
    let cmp = compare(&vehicle, &report, &sim);
    let quantity = env.field.as_ref().map_or("value", |f| f.quantity()).to_string();
    if let Some(dir) = &a.out {
        write_outputs(dir, a.figure_format, mission, &doc.readings, plan, &sim, &quantity)?;
    }
    let text = match a.format {
        Format::Json => {
            let r = Report { mission: &mission.name, comparison: &cmp, segments: &sim.segments, usage: &sim.usage, bins: &sim.bins, samples: sim.samples.len() };
            format!("{}\n", json::to_string(&r, Layout::Sections))
        }
        Format::Table => table(mission, &cmp, &sim),
    };
    crate::render::write_atomic(Path::new("-"), text.as_bytes())
}

fn write_outputs(dir: &Path, format: FigureFormat, mission: &Mission, readings: &[Vec<(String, f64)>], plan: &Plan, sim: &MissionRun, quantity: &str) -> CliResult {
    std::fs::create_dir_all(dir).map_err(|e| CliError::bad(format!("--out {}: cannot create the folder: {e}", dir.display())))?;
    crate::render::write_atomic(&dir.join("track.csv"), figures::track_csv(sim).as_bytes())?;
    crate::render::write_atomic(&dir.join("samples.csv"), figures::samples_csv(sim, quantity).as_bytes())?;
    if mission.origin.is_some() {
        let samples: Vec<SamplePoint> = sim.samples.iter().map(|s| SamplePoint { t: s.t, north: s.north, east: s.east, depth: s.depth, value: s.reading }).collect();
        let track: Vec<GeoTrackPoint> = sim.track.iter().map(|p| GeoTrackPoint { t: p.t, north: p.north, east: p.east, depth: p.depth }).collect();
        let fc = mission_geojson(mission, readings, Some(plan), &track, &samples).map_err(|e| CliError::failed(format!("mission.geojson: {e}")))?;
        let mut text = json::to_string(&fc, Layout::Records);
        text.push('\n');
        crate::render::write_atomic(&dir.join("mission.geojson"), text.as_bytes())?;
    }
    let stations: Vec<(String, Point)> = mission.stations.iter().map(|s| (s.name.clone(), s.position)).collect();
    let fig = |r: Result<(), String>, name: &str| r.map_err(|e| CliError::failed(format!("{}: {e}", dir.join(name).display())));
    let name = |f: &str| format!("{f}.{}", format.ext());
    let (map, depth, profile) = (name("map"), name("depth"), name("profile"));
    fig(figures::map_figure(&dir.join(&map), &format!("{}: map", mission.name), plan, sim, &stations, quantity), &map)?;
    fig(figures::depth_figure(&dir.join(&depth), &format!("{}: depth", mission.name), plan, sim), &depth)?;
    fig(figures::profile_figure(&dir.join(&profile), &format!("{}: samples", mission.name), sim, &stations, quantity), &profile)?;
    Ok(())
}


fn table(mission: &Mission, c: &Comparison, sim: &MissionRun) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "mission {}: {} segments run on the full model (closed loop)", mission.name, sim.segments.len());
    let _ = writeln!(o);
    let _ = writeln!(o, "{:>4} {:>4}  {:<10} {:>10} {:>10} {:>9} {:>10} {:>10}", "seg", "leg", "motion", "plan s", "sim s", "depth m", "deepest m", "drift m");
    for s in &sim.segments {
        let _ = writeln!(
            o,
            "{:>4} {:>4}  {:<10} {:>10.1} {:>10.1} {:>9.2} {:>10.2} {:>10.2}",
            s.index + 1,
            s.leg + 1,
            s.kind.name(),
            s.planned_duration,
            s.duration,
            s.end_depth,
            s.deepest,
            s.drift.north.hypot(s.drift.east)
        );
    }
    let _ = writeln!(o);
    let _ = writeln!(o, "time: planned {:.1} s, simulated {:.1} s ({:+.2} %)", c.planned_duration, c.simulated_duration, 100.0 * c.duration_error);
    let _ = writeln!(o, "energy planned:   {}", super::plan::energy_breakdown(&c.planned_energy));
    let _ = writeln!(o, "energy simulated: {} ({:+.2} %)", super::plan::energy_breakdown(&c.simulated_energy), 100.0 * c.energy_error);
    let _ = writeln!(o, "deepest: planned {:.2} m, reached {:.2} m", c.planned_deepest, c.deepest);
    let _ = writeln!(o, "drift at the end (simulated − planned end): north {:.2} m, east {:.2} m ({:.2} m)", c.drift.north, c.drift.east, c.drift.north.hypot(c.drift.east));
    if !c.arrivals.is_empty() {
        let _ = writeln!(o);
        let _ = writeln!(o, "arrivals:");
        for a in &c.arrivals {
            let name = a.station.and_then(|i| mission.stations.get(i)).map_or("(point)".to_string(), |s| s.name.clone());
            let _ = writeln!(o, "  segment {:>3}  {:<8} error {:.2} m", a.segment + 1, name, a.error);
        }
        let _ = writeln!(o, "  worst {:.2} m", c.worst_arrival);
    }
    let _ = writeln!(o, "samples: {} ({} Hz)", sim.samples.len(), mission.sensor.rate);
    o
}
