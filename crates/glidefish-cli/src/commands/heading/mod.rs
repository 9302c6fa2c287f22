//! `glidefish heading …`: Chapter 7's sliding-mode heading control on Grace.

pub mod sweep;

use clap::Subcommand;

use crate::error::CliResult;

#[derive(Debug, Subcommand)]
pub enum HeadingCmd {
    /// The regime map over a grid of the boundary layer ε, the tail limit, k1 and k2: converged,
    /// steady offset, limit cycle, diverged or not settled, per run (rows to --out, a figure).
    Sweep(sweep::SweepArgs),
}

pub fn run(cmd: HeadingCmd) -> CliResult {
    match cmd {
        HeadingCmd::Sweep(a) => sweep::run(a),
    }
}
