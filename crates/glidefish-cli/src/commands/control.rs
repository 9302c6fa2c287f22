//! `glidefish control run SCENARIO.toml`: a closed loop on the full model as a scenario file
//! describes it (`[controller]`, `[sensors]`, `[current]`, `[disturbance]`; docs/scenario-file.md).

use std::path::PathBuf;

use clap::{Args, Subcommand, ValueEnum};
use glidefish::control::run::{run as fly, ControlOutcome, ControlRequest, ControlSummary};
use glidefish::heading::regime::{RegimeReport, RegimeSettings};
use glidefish::heading::run::section_7_3_initial_state;
use glidefish::sim::closed_loop::{ControllerLaw, ControllerSpec, LoopConfig};
use glidefish::sim::sensors::{SensorSetup, SensorSuite};
use glidefish::sim::{ControlSchedule, StopReason};
use glidefish::dynamics::Controls;
use glidefish::units::Dimension;
use glidefish::vehicle::Control;

use super::args::quantity;
use super::scenario;
use super::vehicle::resolve;
use crate::error::{CliError, CliResult};
use crate::render::style::fixed;
use crate::render;

#[derive(Debug, Subcommand)]
pub enum ControlCmd {
    /// Fly a closed loop described by a scenario file: the `[controller]` (Chapter 7's heading
    /// autopilot, or none), the `[sensors]`, `[current]` and `[disturbance]`, on the full model.
    Run(ControlRunArgs),
}

/// Run a closed loop from a scenario file.
///
/// Defaults where the file is silent: the vehicle `grace`, the §7.3 initial state (θ = −30°,
/// ψ = 30°, v1 = 0.27 m/s), controls 40 g, 5 mm, 0° (§7.4), 60 s, no controller, ideal
/// instruments at every tick, still water. One sample is written per controller tick unless
/// the file gives `sample_interval`.
#[derive(Debug, Args)]
pub struct ControlRunArgs {
    /// Scenario file (TOML; docs/scenario-file.md), e.g. examples/scenarios/heading-cross-current.toml.
    pub scenario: PathBuf,
    /// Built-in vehicle name or vehicle file, overriding the file's [default: grace].
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Simulated time, e.g. 120s, overriding the file's [default: 60s].
    #[arg(long, allow_hyphen_values = true)]
    pub duration: Option<String>,
    /// CSV output file (the columns of `simulate`); `-` for standard output.
    #[arg(long, value_parser = crate::render::paths::table_arg)]
    pub out: Option<PathBuf>,
    /// Figure: trajectory and time series (.svg, .png or .pdf), e.g. loop.svg.
    #[arg(long, value_parser = crate::render::paths::figure_arg)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub figure: crate::cli::FigureArgs,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
    /// Summary: text on standard error, or one JSON object on standard output.
    #[arg(long, value_enum, default_value = "text")]
    pub format: Format,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Text,
    Json,
}

pub fn run(cmd: ControlCmd) -> CliResult {
    match cmd {
        ControlCmd::Run(a) => run_scenario(a),
    }
}

fn run_scenario(a: ControlRunArgs) -> CliResult {
    let sc = scenario::load(&a.scenario)?;
    let vehicle = match (&a.vehicle, &sc.vehicle) {
        (Some(v), _) => resolve(v)?,
        (None, Some(v)) => resolve(v).map_err(|e| CliError::bad(format!("{}: vehicle = \"{v}\": {e}", sc.at("vehicle"))))?,
        (None, None) => resolve("grace")?,
    };
    let schedule = sc.controls.clone().unwrap_or_else(|| ControlSchedule::constant(Controls::new(0.040, 0.005, 0.0)));
    for c in [Control::M0, Control::RP1, Control::Tail] {
        sc.check_control(&vehicle, c).map_err(|e| CliError::bad(e.to_string()))?;
    }
    let gives = |key: &str| sc.lines.keys().any(|k| k == key || k.starts_with(&format!("{key}.")));
    let base = LoopConfig::default();
    let cfg = sc.config.clone();
    let mut duration = if gives("duration") { cfg.as_ref().map_or(60.0, |c| c.duration) } else { 60.0 };
    if let Some(d) = &a.duration {
        duration = quantity("--duration", d, Dimension::TIME)?;
        if !(duration > 0.0 && duration <= glidefish::sim::scenario::MAX_DURATION) {
            return Err(CliError::bad(format!("--duration {d}: must be more than 0 s and at most {} s", glidefish::sim::scenario::MAX_DURATION)));
        }
    }
    let controller = sc.controller.unwrap_or_default();
    if let ControllerLaw::Heading(h) = &controller.law {
        let tail = &vehicle.actuators.tail;
        if h.tail_limit > tail.max.min(-tail.min) {
            return Err(CliError::bad(format!(
                "{}: controller.tail_limit = {:.4} deg: at most the vehicle's tail range ±{:.4} deg",
                sc.at("controller.tail_limit"),
                h.tail_limit.to_degrees(),
                tail.max.min(-tail.min).to_degrees()
            )));
        }
    }
    let req = ControlRequest {
        initial: sc.initial.unwrap_or_else(section_7_3_initial_state),
        schedule,
        controller,
        sensors: sc.sensors.unwrap_or(SensorSetup { suite: SensorSuite::ideal(), seed: 0 }),
        duration,
        sample_interval: if gives("sample_interval") { cfg.as_ref().map(|c| c.sample_interval) } else { None },
        integrator: if gives("integrator") { cfg.as_ref().map_or(base.integrator, |c| c.integrator) } else { base.integrator },
        stop: cfg.as_ref().map_or_else(Default::default, |c| c.stop),
        current: sc.current.clone().unwrap_or_default(),
        disturbance: sc.disturbance.unwrap_or_default(),
        regime: RegimeSettings::default(),
    };
    let out = a.out.clone().or(sc.out.clone());
    let plot = a.plot.clone().or(sc.plot.clone());
    if a.format == Format::Json && out.as_deref().is_some_and(|p| p.as_os_str() == "-") {
        return Err(CliError::bad("--format json prints the summary on standard output: write the CSV to a file (--out FILE), not to `-`"));
    }
    if let Some(p) = out.as_deref().filter(|p| p.as_os_str() != "-") {
        render::check_output_path(p)?;
    }
    if let Some(p) = &plot {
        render::check_figure_path(p)?;
    }
    let outcome = fly(&vehicle, &req).map_err(|e| CliError::failed(format!("{}: {e}", vehicle.name)))?;
    let traj = outcome.trajectory();
    match &out {
        Some(p) if p.as_os_str() == "-" => render::output::write_stdout(render::csv::trajectory_csv(traj).as_bytes())?,
        Some(p) => render::write_trajectory(traj, p)?,
        None => {}
    }
    if let Some(p) = &plot {
        let title = match &req.controller.law {
            ControllerLaw::None => format!("{}: closed loop without a controller, T = {} s", vehicle.name, req.controller.period),
            ControllerLaw::Heading(h) => format!(
                "{}: heading autopilot (7.26), k1 = {}, k2 = {}, eps = {} rad/s, tail limit {:.0} deg",
                vehicle.name,
                h.k1,
                h.k2,
                h.epsilon,
                h.tail_limit.to_degrees()
            ),
        };
        render::plot::trajectory_figure(traj, &title, p, &render::plot::Layout::default()).map_err(|e| CliError::failed(format!("plot {}: {e}", p.display())))?;
    }
    let summary = ControlSummary::new(&vehicle.name, &req, &outcome);
    if a.format == Format::Json {
        render::output::write_stdout((render::json::to_string(&summary, render::json::Layout::Records) + "\n").as_bytes())?;
    }
    if !a.quiet {
        eprint!("{}", text(&summary, &req.controller, &outcome, out.as_deref(), plot.as_deref()));
    }
    Ok(())
}

fn text(s: &ControlSummary, c: &ControllerSpec, o: &ControlOutcome, out: Option<&std::path::Path>, plot: Option<&std::path::Path>) -> String {
    let why = match s.stop {
        StopReason::Duration => "duration reached".to_string(),
        StopReason::DepthLimit { depth } => format!("depth limit {depth} m reached"),
        StopReason::Surfaced => "surfaced".to_string(),
    };
    let mut t = format!(
        "{}: closed loop, controller {} at T = {} s; simulated {:.3} s ({why}); {} steps accepted, {} rejected, {} field evaluations\n\
         final: depth {} m, yaw {} deg, pitch {} deg, roll {} deg, V {} m/s, tail {} deg\n",
        s.vehicle,
        s.controller,
        c.period,
        s.last.t_s,
        s.steps_accepted,
        s.steps_rejected,
        s.field_evaluations,
        fixed(s.last.z_m, 4),
        fixed(s.last.psi_deg, 4),
        fixed(s.last.theta_deg, 4),
        fixed(s.last.phi_deg, 4),
        fixed(s.last.V_m_s, 5),
        fixed(s.last.tail_deg, 4)
    );
    if let (ControlOutcome::Heading(h), Some(r)) = (o, &s.regime) {
        t += &format!(
            "relative degree at the glide (θ = {:.3} deg, V = {:.4} m/s): L_g h = {:.3e} 1/s, L_g L_f h = {:.6} 1/s² per rad\n",
            h.equilibrium.theta.to_degrees(),
            h.equilibrium.speed,
            h.relative_degree.lg_h,
            h.relative_degree.lg_lf_h
        );
        t += &format!("regime: {}\n", regime_text(r));
    }
    if let Some(p) = out.filter(|p| p.as_os_str() != "-") {
        t += &format!("wrote {}\n", p.display());
    }
    if let Some(p) = plot {
        t += &format!("wrote {}\n", p.display());
    }
    t
}

/// A regime report in words, in degrees and seconds (the words of `heading run`).
pub(crate) fn regime_text(r: &RegimeReport) -> String {
    format!("{}; tail saturated {:.1} % of the ticks; peak error {:.2} deg", super::heading::run::regime_line(r), 100.0 * r.saturated_share, r.peak_error.to_degrees())
}
