//! `glidefish heading …`: Chapter 7 — sliding-mode heading control on Grace.

pub mod figure;
pub mod run;
pub mod sweep;

use clap::Subcommand;

use crate::error::CliResult;

#[derive(Debug, Subcommand)]
pub enum HeadingCmd {
    /// One heading run (§7.3): the sliding-mode autopilot (7.16)–(7.27) on the full model of
    /// Grace, from a deviated heading; its settings, L_g h and L_g L_f h at the glide, and the
    /// regime report (converged / limit cycle / diverged / …), with CSV and a figure.
    Run(run::RunArgs),
    /// The regime map over a grid of the boundary layer ε, the tail limit, k1 and k2: converged,
    /// steady offset, limit cycle, diverged or not settled, per run (rows to --out, a figure).
    Sweep(sweep::SweepArgs),
}

pub fn run(c: HeadingCmd) -> CliResult {
    match c {
        HeadingCmd::Run(a) => run::run(a),
        HeadingCmd::Sweep(a) => sweep::run(a),
    }
}
