//! `glidefish mission plan FILE.toml`: the planner's segments (leg, motion, controls with
//! units, duration, travel, energy), the totals, the samples per depth bin and the fit
//! verdict, as a table or `--format json`; `--out DIR` writes plan.csv. A mission with an
//! `[area]` is planned by the coverage planner: both plans side by side, then the chosen one.
//!
//! Exit codes: 2 for bad input, **2 for a plan that does not fit** (the battery, max_time,
//! max_depth or a station's water depth: a property of the mission file; the table is printed
//! first, then the constraint that fails and by how much), 1 for a failed steady solve.
//!
//! The mission-file reader (`glidefish::mission::file`) is another branch's; until it is
//! merged this module holds the rendering and the run on a parsed [`Mission`], exercised by
//! its tests, and `mission plan`'s clap entry calls [`run`] with what the reader returns.

use std::fmt::Write;
use std::path::Path;

use clap::ValueEnum;
use glidefish::mission::plan::coverage::{Coverage, CoveragePlan, CoverageRequest};
use glidefish::mission::plan::{self, PlanError, PlanOptions, PlanReport};
use glidefish::mission::spec::{Mission, Motion, Segment};
use glidefish::vehicle::Vehicle;

use crate::error::{CliError, CliResult};
use crate::render::json::{self, Layout};

/// Output of `mission plan`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum PlanFormat {
    /// Tables for people.
    #[default]
    Table,
    /// One JSON object: the plan report (segments, legs, bins, violations).
    Json,
}

/// A planning error as the CLI reports it: input errors (and a plan that does not fit) exit
/// 2, a failed steady solve exits 1.
pub fn plan_error(origin: &str, e: &PlanError) -> CliError {
    let msg = format!("{origin}: {e}");
    if e.is_input_error() {
        CliError::bad(msg)
    } else {
        CliError::failed(msg)
    }
}

/// Plan `mission` (by the coverage planner when `coverage` is given), print, write `out`.
/// Returns the text to print and, for a plan that does not fit, the error to exit with after
/// printing it.
pub fn run(origin: &str, mission: &Mission, vehicle: &Vehicle, coverage: Option<&CoverageRequest>, format: PlanFormat, out: Option<&Path>) -> (String, CliResult) {
    let opts = PlanOptions::default();
    let (text, report) = match coverage {
        None => match plan::make_plan(mission, vehicle, &opts) {
            Ok(r) => {
                let text = match format {
                    PlanFormat::Table => table(mission, &r),
                    PlanFormat::Json => json::to_string(&r, Layout::Sections),
                };
                (text, r)
            }
            Err(e) => return (String::new(), Err(plan_error(origin, &e))),
        },
        Some(req) => match plan::coverage::plan_coverage(mission, vehicle, req, &opts) {
            Ok(c) => {
                let text = match format {
                    PlanFormat::Table => coverage_table(&c),
                    PlanFormat::Json => json::to_string(&c, Layout::Sections),
                };
                (text, c.chosen_plan().report.clone())
            }
            Err(e) => return (String::new(), Err(CliError::bad(format!("{origin}: {e}")))),
        },
    };
    if let Some(dir) = out {
        if let Err(e) = write_csv(&report, dir) {
            return (text, Err(e));
        }
    }
    let verdict = if report.fits() { Ok(()) } else { Err(plan_error(origin, &PlanError::Infeasible(report.violations.clone()))) };
    (text, verdict)
}

/// Write `DIR/plan.csv`: one row per segment.
pub fn write_csv(report: &PlanReport, dir: &Path) -> CliResult {
    std::fs::create_dir_all(dir).map_err(|e| CliError::failed(format!("{}: cannot create the directory: {e}", dir.display())))?;
    let path = dir.join("plan.csv");
    std::fs::write(&path, csv(report)).map_err(|e| CliError::failed(format!("{}: cannot write: {e}", path.display())))
}

/// The kind of a motion, its controls (m0 g, r_p1 cm, tail deg) and heading (deg) where it
/// has them.
fn describe(m: &Motion) -> (&'static str, Option<[f64; 3]>, Option<f64>) {
    let u = |c: &glidefish::dynamics::Controls| [c.m0 * 1e3, c.r_p1 * 1e2, c.tail.to_degrees()];
    match m {
        Motion::Surface { heading, .. } => ("surface", None, Some(heading.to_degrees())),
        Motion::Glide { controls, heading, .. } => ("glide", Some(u(controls)), Some(heading.to_degrees())),
        Motion::Spiral { controls, .. } => ("spiral", Some(u(controls)), None),
        Motion::Transition { to, .. } => ("transition", Some(u(to)), None),
        Motion::Hold => ("hold", None, None),
    }
}

fn travel(s: &Segment) -> f64 {
    s.start.distance(&s.end)
}

const CSV_HEADER: &str = "segment,leg,motion,m0_kg,r_p1_m,tail_deg,heading_deg,start_north_m,start_east_m,start_depth_m,end_north_m,end_east_m,end_depth_m,duration_s,travel_m,pump_J,movable_mass_J,servo_J,hotel_J,propulsion_J,energy_J";

/// plan.csv: one row per segment (a transition's controls are those it moves to).
pub fn csv(report: &PlanReport) -> String {
    let mut out = String::from(CSV_HEADER);
    out.push('\n');
    let f = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
    for (k, s) in report.plan.segments.iter().enumerate() {
        let (kind, u, heading) = describe(&s.motion);
        let e = &s.energy;
        let _ = writeln!(
            out,
            "{},{},{kind},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            k + 1,
            s.leg + 1,
            // SI keys (docs/output-conventions.md); the table shows g and cm
            f(u.map(|u| glidefish::units::decimal::snap(u[0] * 1e-3))),
            f(u.map(|u| glidefish::units::decimal::snap(u[1] * 1e-2))),
            f(u.map(|u| glidefish::units::decimal::snap(u[2]))),
            f(heading),
            s.start.north,
            s.start.east,
            s.start_depth,
            s.end.north,
            s.end.east,
            s.end_depth,
            s.duration,
            travel(s),
            e.pump,
            e.movable_mass,
            e.servo,
            e.hotel,
            e.propulsion,
            e.total()
        );
    }
    out
}

fn station_name(mission: &Mission, i: Option<usize>) -> String {
    i.and_then(|i| mission.stations.get(i)).map_or("-".to_string(), |s| s.name.clone())
}

/// An energy by consumer as `mission plan` and `mission run` print it.
pub fn energy_breakdown(e: &glidefish::mission::spec::EnergyUse) -> String {
    format!(
        "{:.1} J ({:.4} Wh) = pump {:.1} + movable mass {:.1} + servo {:.1} + hotel {:.1} + propulsion {:.1} J",
        e.total(),
        e.total() / 3600.0,
        e.pump,
        e.movable_mass,
        e.servo,
        e.hotel,
        e.propulsion
    )
}

/// The table of `mission plan`.
pub fn table(mission: &Mission, r: &PlanReport) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "mission {}: {} legs, {} segments", mission.name, r.legs.len(), r.plan.segments.len());
    let _ = writeln!(o);
    let _ = writeln!(o, "{:>4} {:>4}  {:<10} {:>8} {:>8} {:>7} {:>8}  {:>15} {:>9} {:>9} {:>9}", "seg", "leg", "motion", "m0 g", "r_p1 cm", "tail °", "head °", "depth m", "time s", "travel m", "energy J");
    for (k, s) in r.plan.segments.iter().enumerate() {
        let (kind, u, heading) = describe(&s.motion);
        let num = |x: Option<f64>, w: usize, p: usize| x.map_or(format!("{:>w$}", "-"), |v| format!("{v:>w$.p$}"));
        let _ = writeln!(
            o,
            "{:>4} {:>4}  {:<10} {} {} {} {}  {:>15} {:>9.1} {:>9.2} {:>9.1}",
            k + 1,
            s.leg + 1,
            kind,
            num(u.map(|u| u[0]), 8, 2),
            num(u.map(|u| u[1]), 8, 3),
            num(u.map(|u| u[2]), 7, 1),
            num(heading, 8, 1),
            format!("{:.2} → {:.2}", s.start_depth, s.end_depth),
            s.duration,
            travel(s),
            s.energy.total()
        );
    }
    let _ = writeln!(o);
    let _ = writeln!(o, "{:>4}  {:<7} {:<8} {:>9} {:>9} {:>9} {:>10}", "leg", "kind", "station", "time s", "travel m", "deepest m", "energy J");
    for l in &r.legs {
        let _ = writeln!(o, "{:>4}  {:<7} {:<8} {:>9.1} {:>9.2} {:>9.2} {:>10.1}", l.leg + 1, l.kind, station_name(mission, l.station), l.duration, l.travel, l.deepest, l.energy.total());
    }
    let e = &r.plan.energy;
    let _ = writeln!(o);
    let _ = writeln!(o, "total: {:.1} s ({:.2} h), travel {:.1} m, deepest {:.2} m", r.plan.duration, r.plan.duration / 3600.0, r.plan.travel, r.deepest);
    let _ = writeln!(o, "energy: {}", energy_breakdown(e));
    if !r.bins.is_empty() {
        let _ = writeln!(o);
        let _ = writeln!(o, "samples per depth bin ({} Hz, {} m bins):", mission.sensor.rate, mission.sensor.depth_bin);
        for b in &r.bins {
            let cells: Vec<String> = b.bins.iter().map(|d| format!("{}–{} m: {}", d.top, d.bottom, d.samples)).collect();
            let _ = writeln!(o, "  leg {} ({}): {}", b.leg + 1, station_name(mission, b.station), cells.join(", "));
        }
    }
    let _ = writeln!(o);
    if r.fits() {
        let _ = writeln!(
            o,
            "fit: the plan fits (battery {:.1} of {:.1} J, time {:.1} of {:.1} s, deepest {:.2} of {:.2} m; {} m clearance above the bottom)",
            e.total(),
            mission.limits.battery_energy,
            r.plan.duration,
            mission.limits.max_time,
            r.deepest,
            mission.limits.max_depth,
            r.clearance
        );
    } else {
        let _ = writeln!(o, "fit: the plan does NOT fit:");
        for v in &r.violations {
            let _ = writeln!(o, "  {v}");
        }
    }
    o
}

fn coverage_row(p: &CoveragePlan) -> String {
    let e = p.report.plan.energy.total();
    let how = match p.glide_path {
        Some((xi, v)) => format!("glide {:.1}° at {:.2} m/s", xi.to_degrees(), v),
        None => format!("spiral {:.0} g, {:.2} cm, {:.0}°", p.controls.m0 * 1e3, p.controls.r_p1 * 1e2, p.controls.tail.to_degrees()),
    };
    format!(
        "{:<7} {:<30} {:>8.2} {:>8} {:>8} {:>10.0} {:>8.2} {:>10.1} {:>9.2}",
        format!("{:?}", p.method).to_lowercase(),
        how,
        p.depth,
        p.samples,
        p.records,
        e,
        e / 3600.0,
        p.energy_per_sample,
        p.report.plan.duration / 3600.0
    )
}

/// The table of a coverage plan: both options side by side, then the chosen plan's totals.
pub fn coverage_table(c: &Coverage) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "coverage: {} stations in {} rows (boustrophedon)", c.stations.len(), c.rows.len());
    let _ = writeln!(o);
    let _ = writeln!(o, "{:<7} {:<30} {:>8} {:>8} {:>8} {:>10} {:>8} {:>10} {:>9}", "method", "motion", "depth m", "samples", "records", "energy J", "Wh", "J/sample", "time h");
    let _ = writeln!(o, "{}", coverage_row(&c.spiral));
    let _ = writeln!(o, "{}", coverage_row(&c.yo));
    let chosen = c.chosen_plan();
    let _ = writeln!(o);
    let _ = writeln!(o, "chosen: {} ({:.1} J per sample)", format!("{:?}", c.chosen).to_lowercase(), chosen.energy_per_sample);
    if chosen.report.fits() {
        let _ = writeln!(o, "fit: the plan fits");
    } else {
        let _ = writeln!(o, "fit: the plan does NOT fit:");
        for v in &chosen.report.violations {
            let _ = writeln!(o, "  {v}");
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use glidefish::mission::spec::{GlideChoice, Leg, Limits, Point, SensorSpec, Station, Target};
    use glidefish::sim::current::Current;
    use glidefish::vehicle::builtin;

    fn mission(battery: f64) -> Mission {
        Mission {
            name: "two legs".into(),
            vehicle: "grace".into(),
            origin: None,
            start: Point::new(0.0, 0.0),
            stations: vec![Station { name: "A".into(), position: Point::new(30.0, 0.0), geo: None, sampling_depths: vec![1.0], water_depth: 6.0 }],
            current: Current::Still,
            limits: Limits { battery_energy: battery, max_depth: 10.0, max_time: 3600.0 },
            sensor: SensorSpec { rate: 1.0, depth_bin: 0.5 },
            area: None,
            resolution: None,
            area_water_depth: None,
            legs: vec![
                Leg::Swim { to: Target::Station(0), speed: None },
                Leg::Yo { towards: None, dive_to: 2.0, climb_to: 0.0, cycles: 1, glide: GlideChoice::Controls { m0: 0.040, r_p1: 0.005 } },
            ],
        }
    }

    #[test]
    fn table_json_and_csv_of_a_plan() {
        let v = builtin::load("grace").unwrap();
        let (text, verdict) = run("m.toml", &mission(72_000.0), &v, None, PlanFormat::Table, None);
        assert!(verdict.is_ok());
        assert!(text.contains("   1    1  surface") && text.contains("   2    2  transition    40.00    0.500"), "{text}");
        assert!(text.contains("pump 366.4 + movable mass 3.0 + servo 0.0"), "{text}");
        assert!(text.contains("fit: the plan fits"), "{text}");
        assert!(text.contains("leg 2 (-): 0–0.5 m:"), "{text}");
        let (j, _) = run("m.toml", &mission(72_000.0), &v, None, PlanFormat::Json, None);
        assert!(j.starts_with("{\"plan\": {\"segments\": [") && j.contains("\"violations\": []"), "{j}");
        let dir = std::env::temp_dir().join(format!("glidefish-mission-plan-{}", std::process::id()));
        let (_, verdict) = run("m.toml", &mission(72_000.0), &v, None, PlanFormat::Table, Some(&dir));
        assert!(verdict.is_ok());
        let csv = std::fs::read_to_string(dir.join("plan.csv")).unwrap();
        assert_eq!(csv.lines().count(), 6);
        assert!(csv.starts_with(CSV_HEADER));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_plan_over_budget_prints_then_exits_2_naming_the_battery() {
        let v = builtin::load("grace").unwrap();
        let (text, verdict) = run("m.toml", &mission(1000.0), &v, None, PlanFormat::Table, None);
        assert!(text.contains("fit: the plan does NOT fit:\n  battery (limits.battery)"), "{text}");
        let e = verdict.unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().starts_with("m.toml: the plan does not fit: battery (limits.battery): the plan needs 2020.32 J"), "{e}");
    }

    #[test]
    fn coverage_side_by_side() {
        let v = builtin::load("grace").unwrap();
        let rect = vec![Point::new(0.0, 0.0), Point::new(0.0, 60.0), Point::new(40.0, 60.0), Point::new(40.0, 0.0)];
        let req = CoverageRequest { polygon: rect, horizontal: 20.0, vertical: 0.5, water_depth: 5.0 };
        let mut m = mission(200.0 * 3600.0);
        m.limits.max_time = 1e6;
        let (text, verdict) = run("c.toml", &m, &v, Some(&req), PlanFormat::Table, None);
        assert!(verdict.is_ok(), "{text}");
        assert!(text.starts_with("coverage: 6 stations in 2 rows"), "{text}");
        assert!(text.contains("\nspiral ") && text.contains("\nyo ") && text.contains("chosen: "), "{text}");
    }
}
