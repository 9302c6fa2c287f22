//! Errors as the command reports them: a message for people and an exit code
//! (2 for bad input, 1 for a failed computation).

use std::fmt;

#[derive(Debug)]
pub enum CliError {
    /// The user's input is wrong (file, field, value): exit code 2.
    BadInput(String),
    /// The computation failed (solver, simulation, I/O while writing results): exit code 1.
    Failed(String),
    /// The result was computed and printed, but it does not pass its own test (`identify`:
    /// a fit inconsistent with the stated uncertainties): exit code 3.
    PoorFit(String),
}

impl CliError {
    pub fn bad(msg: impl Into<String>) -> Self {
        CliError::BadInput(msg.into())
    }
    pub fn failed(msg: impl Into<String>) -> Self {
        CliError::Failed(msg.into())
    }
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::BadInput(_) => 2,
            CliError::Failed(_) => 1,
            CliError::PoorFit(_) => 3,
        }
    }
    pub fn report(&self) {
        match self {
            CliError::PoorFit(m) => eprintln!("poor fit: {m}"),
            _ => eprintln!("error: {self}"),
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::BadInput(m) | CliError::Failed(m) | CliError::PoorFit(m) => f.write_str(m),
        }
    }
}

impl From<glidefish::vehicle::VehicleError> for CliError {
    fn from(e: glidefish::vehicle::VehicleError) -> Self {
        CliError::BadInput(e.to_string())
    }
}

impl From<glidefish::datafile::DataFileError> for CliError {
    fn from(e: glidefish::datafile::DataFileError) -> Self {
        CliError::BadInput(e.to_string())
    }
}

pub type CliResult<T = ()> = Result<T, CliError>;
