//! One module per subcommand.

pub mod args;
pub mod scenario;
pub mod simulate;
pub mod vehicle;

use crate::cli::{Cli, Command};
use crate::error::CliResult;

pub fn dispatch(cli: Cli) -> CliResult {
    match cli.command {
        Command::Vehicle(cmd) => vehicle::run(cmd),
        Command::Simulate(args) => simulate::run(args),
    }
}
