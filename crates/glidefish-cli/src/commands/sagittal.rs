// TEMPORARY placeholder: being written by a helper.
use clap::Subcommand;
use crate::error::{CliError, CliResult};
#[derive(Debug, Subcommand)]
pub enum SagittalCmd {
    /// The Chapter 6 equilibrium.
    Equilibrium,
}
pub fn run(_c: SagittalCmd) -> CliResult { Err(CliError::failed("not yet")) }
