// TEMPORARY placeholder: being written by a helper.
use clap::Subcommand;
use crate::error::{CliError, CliResult};
#[derive(Debug, Subcommand)]
pub enum LtiCmd {
    /// Solve a continuous algebraic Riccati equation given as JSON.
    Care { file: String },
}
pub fn run(_c: LtiCmd) -> CliResult { Err(CliError::failed("not yet")) }
