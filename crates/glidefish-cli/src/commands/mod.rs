//! One module per subcommand.

pub mod args;
pub mod datafile;
pub mod ensemble;
pub mod ensemble_run;
pub mod glide;
pub mod identify;
pub mod lti;
pub mod reproduce;
pub mod sagittal;
pub mod scenario;
pub mod simulate;
pub mod spiral;
pub mod steady;
pub mod sweep;
pub mod vehicle;

use crate::cli::{Cli, Command};
use crate::error::{CliError, CliResult};

pub fn dispatch(cli: Cli) -> CliResult {
    if let Some(n) = cli.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n as usize)
            .build_global()
            .map_err(|e| CliError::failed(format!("--threads {n}: cannot start the worker threads: {e}")))?;
    }
    match cli.command {
        Command::Vehicle(cmd) => vehicle::run(cmd),
        Command::Simulate(args) => simulate::run(args),
        Command::Glide(args) => glide::run(args),
        Command::Spiral(args) => spiral::run(args),
        Command::Reproduce(args) => reproduce::run(args),
        Command::Sweep(cmd) => sweep::run(cmd),
        Command::Lti(cmd) => lti::run(cmd),
        Command::NewtonRegion(a) => ensemble::run_newton_region(a),
        Command::Basin(a) => ensemble::run_basin(a),
        Command::Sagittal(cmd) => sagittal::run(cmd),
        Command::Identify(args) => identify::run(args),
    }
}
