// TEMPORARY placeholder: being written by a helper.
use clap::Args;
use crate::error::{CliError, CliResult};
/// Fit vehicle parameters to observed equilibria.
#[derive(Debug, Args)]
pub struct IdentifyArgs {
    /// Observations (CSV).
    pub data: String,
}
pub fn run(_a: IdentifyArgs) -> CliResult { Err(CliError::failed("not yet")) }
