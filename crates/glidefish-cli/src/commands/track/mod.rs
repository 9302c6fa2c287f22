//! `glidefish track …`: Chapter 8 — three-dimensional curve tracking on Grace.

pub mod design;
pub mod run;

use clap::Subcommand;

use crate::error::CliResult;

#[derive(Debug, Subcommand)]
pub enum TrackCmd {
    /// The H∞ feedback of the 2-DOF tracking controller (§8.3.3–8.4): the spiral
    /// linearisation (8.39)–(8.42) at an operating spiral, the weights (printed or low-pass)
    /// and the generalised plant (8.45)–(8.48), γ-iteration, the full (11th-order)
    /// controller, its Hankel singular values and the balanced truncation (7th order),
    /// with ‖T_zw‖∞, the loop poles and the sensitivity bandwidth of each.
    Design(design::DesignArgs),
    /// One tracking run (§8.4) on the full model in the closed loop: the reference (κ, τ, V),
    /// constant or with a sinusoid, followed by feedforward (the inverse spiral mapping), PI
    /// (8.50)–(8.52) or 2-DOF (feedforward + feedback on (φ, θ, v1)); convergence times,
    /// steady-state errors and control effort, with CSV and a figure.
    Run(run::RunArgs),
}

pub fn run(c: TrackCmd) -> CliResult {
    match c {
        TrackCmd::Design(a) => design::run(a),
        TrackCmd::Run(a) => run::run(a),
    }
}
