//! `glidefish track …`: Chapter 8 — three-dimensional curve tracking on Grace.

pub mod design;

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
}

pub fn run(c: TrackCmd) -> CliResult {
    match c {
        TrackCmd::Design(a) => design::run(a),
    }
}
