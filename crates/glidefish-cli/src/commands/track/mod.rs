//! `glidefish track …`: Chapter 8 — three-dimensional curve tracking by curvature, torsion
//! and speed.

pub mod run;

use clap::Subcommand;

use crate::error::CliResult;

#[derive(Debug, Subcommand)]
pub enum TrackCmd {
    /// One tracking run (§8.4) on the full model in the closed loop: the reference (κ, τ, V),
    /// constant or with a sinusoid, followed by feedforward (the inverse spiral mapping), PI
    /// (8.50)–(8.52) or 2-DOF (feedforward + feedback on (φ, θ, v1)); convergence times,
    /// steady-state errors and control effort, with CSV and a figure.
    Run(run::RunArgs),
}

pub fn run(c: TrackCmd) -> CliResult {
    match c {
        TrackCmd::Run(a) => run::run(a),
    }
}
