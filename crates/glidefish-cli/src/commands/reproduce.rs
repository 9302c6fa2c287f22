// TEMPORARY placeholder: being written by a helper.
use clap::Args;
use crate::error::{CliError, CliResult};
/// Reproduce a table of the dissertation beside the computed one.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Which table.
    pub what: String,
}
pub fn run(_a: ReproduceArgs) -> CliResult { Err(CliError::failed("not yet")) }
