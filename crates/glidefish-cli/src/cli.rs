//! Command-line grammar (clap).

use clap::{Parser, Subcommand};

/// Modelling, steady motions and simulation of gliding robotic fish.
///
/// Quantities carry their unit: `30g`, `0.5cm`, `45deg`, `120s`, `0.3m/s`.
/// The largest `--threads`.
pub const MAX_THREADS: u16 = 256;

/// Worker threads started per core at most, whatever `--threads` asks for.
pub const THREADS_PER_CORE: usize = 4;

/// The worker threads started for `--threads requested` on a machine with `cores` cores:
/// min(requested, 4 × cores).
pub fn worker_threads(requested: u16, cores: usize) -> usize {
    (requested as usize).min(THREADS_PER_CORE * cores.max(1))
}

#[derive(Debug, Parser)]
#[command(name = "glidefish", version, about, long_about = None)]
pub struct Cli {
    /// Worker threads of the commands that run in parallel (sweep, newton-region, basin,
    /// heading sweep, bifurcations, reproduce), 1 to 256, e.g. --threads 4: the same as their
    /// own --threads; refused for the others [default: every core, or RAYON_NUM_THREADS].
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=MAX_THREADS as i64))]
    pub threads: Option<u16>,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// List, show and check vehicle files.
    #[command(subcommand)]
    Vehicle(VehicleCmd),
    /// Simulate the 6-DOF model from an initial state under (scheduled) controls.
    Simulate(crate::commands::simulate::SimulateArgs),
    /// Steady glide in the sagittal plane: (r_p1, m0) → glide, or (glide angle, speed) → controls.
    Glide(crate::commands::glide::GlideArgs),
    /// Steady spiral: (m0, r_p1, tail) → spiral, or (curvature, torsion, speed) → controls.
    Spiral(crate::commands::spiral::SpiralArgs),
    /// Sweep steady glides or spirals over ranges of the controls (table, CSV, JSON, plots).
    #[command(subcommand)]
    Sweep(crate::commands::sweep::SweepCmd),
    /// Trace a branch of steady spirals or glides in one parameter (arclength continuation):
    /// folds, Hopf points, stability along it, and its bifurcation diagram.
    #[command(subcommand)]
    Continue(crate::commands::continue_::ContinueCmd),
    /// Linear-systems tools: continuous algebraic Riccati equations (control and filter forms).
    #[command(subcommand)]
    Lti(crate::commands::lti::LtiCmd),
    /// Chapter 6: the sagittal model, passivity-based glide control, P/PI, observer, figures.
    #[command(subcommand)]
    Sagittal(crate::commands::sagittal::SagittalCmd),
    /// Chapter 7: sliding-mode heading control on Grace (one run with its regime report; the regime map over ε, tail limit, k1, k2).
    #[command(subcommand)]
    Heading(crate::commands::heading::HeadingCmd),
    /// Chapter 8: three-dimensional curve tracking: the H∞ design of the 2-DOF controller, and tracking runs (feedforward, PI, 2-DOF).
    #[command(subcommand)]
    Track(crate::commands::track::TrackCmd),
    /// Map Newton's convergence region for a steady spiral over initial guesses (§5.2.2, Fig. 5.1).
    NewtonRegion(crate::commands::ensemble::NewtonRegionArgs),
    /// Map the basin of attraction of a steady spiral with convergence times (§5.2.4, Figs 5.2–5.3).
    Basin(crate::commands::ensemble::BasinArgs),
    /// Reproduce the dissertation: its tables beside the computed ones, its figures as SVG + CSV with an index.
    Reproduce(crate::commands::reproduce::ReproduceArgs),
    /// Fit vehicle parameters to observed steady motions (least squares).
    Identify(crate::commands::identify::IdentifyArgs),
    /// Field logs: import a logger's CSV through a column mapping, find the steady glides and
    /// spirals, compare them with the model and calibrate it (docs/field-log.md).
    #[command(subcommand)]
    Log(crate::commands::log::LogCmd),
    /// Two-parameter bifurcation picture: regions with no, one, several or only unstable spirals, bounded by fold and Hopf curves.
    #[command(subcommand)]
    Bifurcations(crate::commands::bifurcations::BifurcationsCmd),
    /// Closed loops on the full model: a flight computer on sampled, noisy instruments (scenario `[controller]`).
    #[command(subcommand)]
    Control(crate::commands::control::ControlCmd),
    /// Missions (Chapter 9, §10.2): sampling plans of surface swims, glides and spirals (`mission check`).
    #[command(subcommand)]
    Mission(crate::commands::mission::MissionCmd),
}

/// `--threads` of a command that runs in parallel (only those take it: issue 15, defect 8).
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub struct Threads {
    /// Worker threads, 1 to 256, e.g. --threads 4 [default: every core, or
    /// RAYON_NUM_THREADS]. At most four per core are started (more would only wait for a
    /// core). Results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=MAX_THREADS as i64))]
    pub threads: Option<u16>,
}

/// `--figure-width` of every command that writes a figure (checked when the command line is
/// parsed: a bad width is exit 2 before any work).
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub struct FigureArgs {
    /// Width of the figure(s): 3.5in (single column), 7in (double column), or any width with
    /// its unit (17.8cm, 504pt), 2 in to 20 in, e.g. --figure-width 3.5in [default: each
    /// kind's, docs/figure-style.md]. Text stays 7–9 pt at any width.
    #[arg(long, value_name = "WIDTH", value_parser = crate::render::style::parse_width)]
    pub figure_width: Option<f64>,
}

impl Command {
    /// The `--threads` of a command that runs in parallel (`Some(None)`: not given), `None`
    /// for a command that does not take it.
    pub fn threads(&self) -> Option<Option<u16>> {
        use crate::commands::{bifurcations::BifurcationsCmd, heading::HeadingCmd, sweep::SweepCmd};
        Some(match self {
            Command::Sweep(SweepCmd::Spiral(a)) => a.threads.threads,
            Command::Sweep(SweepCmd::Glide(a)) => a.threads.threads,
            Command::NewtonRegion(a) => a.threads.threads,
            Command::Basin(a) => a.threads.threads,
            Command::Heading(HeadingCmd::Sweep(a)) => a.threads.threads,
            Command::Bifurcations(BifurcationsCmd::Spiral(a)) => a.threads.threads,
            Command::Reproduce(a) => a.threads.threads,
            _ => return None,
        })
    }

    /// The `--figure-width` of a command that writes figures (`None`: not given, or a
    /// command that draws none).
    pub fn figure_width(&self) -> Option<f64> {
        use crate::commands::{bifurcations::BifurcationsCmd, continue_::ContinueCmd, control::ControlCmd, heading::HeadingCmd, mission::MissionCmd, sagittal::SagittalCmd, sweep::SweepCmd, track::TrackCmd};
        let f = match self {
            Command::Simulate(a) => &a.figure,
            Command::Sweep(SweepCmd::Spiral(a)) => &a.output.figure,
            Command::Sweep(SweepCmd::Glide(a)) => &a.output.figure,
            Command::Continue(ContinueCmd::Spiral(a) | ContinueCmd::Glide(a)) => &a.figure,
            Command::NewtonRegion(a) => &a.figure,
            Command::Basin(a) => &a.figure,
            Command::Sagittal(SagittalCmd::Run(a)) => &a.figure,
            Command::Heading(HeadingCmd::Run(a)) => &a.figure,
            Command::Heading(HeadingCmd::Sweep(a)) => &a.figure,
            Command::Track(TrackCmd::Run(a)) => &a.figure,
            Command::Bifurcations(BifurcationsCmd::Spiral(a)) => &a.figure,
            Command::Control(ControlCmd::Run(a)) => &a.figure,
            Command::Reproduce(a) => &a.figure,
            Command::Mission(MissionCmd::Run(a)) => &a.figure,
            _ => return None,
        };
        f.figure_width
    }
}

#[derive(Debug, Subcommand)]
pub enum VehicleCmd {
    /// List the built-in vehicles.
    List,
    /// Show a vehicle's parameters with units and provenance.
    Show {
        /// Built-in vehicle name or path to a vehicle TOML file, e.g. grace or my-glider.toml.
        vehicle: String,
    },
    /// Validate a vehicle file (exit code 2 with a message naming the field if it is wrong).
    Check {
        /// Path to a vehicle TOML file, e.g. my-glider.toml.
        file: String,
    },
}

#[cfg(test)]
mod help_texts;
