//! Shared pieces of the steady-motion commands (`glide`, `spiral`, `sweep`): solver flags,
//! control-range checks, error mapping, and the records they print.

use clap::Args;
use glidefish::equilibrium::{Damping, EquilibriumError, NewtonOptions};
use glidefish::vehicle::Control;
use glidefish::Vehicle;

use crate::error::{CliError, CliResult};
use crate::render::record::{error_json, Format};

/// Newton settings shared by the steady-motion commands. Their defaults are the library's
/// (`NewtonOptions::default()`), so every entry point solves the same way.
#[derive(Debug, Args, Clone)]
pub struct SolverArgs {
    /// How Newton steps are damped: Powell's dogleg trust region (as MATLAB's and scipy's
    /// fsolve), a backtracking line search, or none (plain Newton, as in the dissertation,
    /// eq 5.16).
    #[arg(long, value_enum, default_value = "trust-region")]
    pub damping: DampingArg,
    /// Plain Newton steps (as in the dissertation, eq 5.16): the same as --damping none.
    #[arg(long)]
    pub plain_newton: bool,
    /// Most Newton iterations per solve (1 to 10000).
    #[arg(long, default_value_t = NewtonOptions::default().max_iterations)]
    pub max_iterations: usize,
    /// Converged when the largest residual (m/s², rad/s²) is below this (1e-15 to 1e-3).
    #[arg(long, allow_hyphen_values = true, default_value_t = NewtonOptions::default().residual_tolerance)]
    pub tolerance: f64,
}

/// `--damping`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum DampingArg {
    TrustRegion,
    LineSearch,
    None,
}

impl SolverArgs {
    /// The Newton options, checked against the library's bounds
    /// ([`NewtonOptions::validate`]): a value outside them is bad input naming the flag.
    pub fn options(&self) -> CliResult<NewtonOptions> {
        let damping = match (self.plain_newton, self.damping) {
            (true, _) | (false, DampingArg::None) => Damping::None,
            (false, DampingArg::LineSearch) => Damping::LineSearch,
            (false, DampingArg::TrustRegion) => Damping::TrustRegion,
        };
        let o = NewtonOptions { max_iterations: self.max_iterations, residual_tolerance: self.tolerance, damping, ..Default::default() };
        o.validate().map_err(newton_option_err)?;
        Ok(o)
    }
}

/// A Newton option outside its bound as bad input naming the flag, its value and the range.
pub fn newton_option_err(e: glidefish::equilibrium::NewtonError) -> CliError {
    match e {
        glidefish::equilibrium::NewtonError::InvalidOptions { field, value, allowed } => {
            let flag = match field {
                "max_iterations" => "--max-iterations",
                "residual_tolerance" => "--tolerance",
                f => f,
            };
            let shown = if value.fract() == 0.0 && value.abs() < 1e15 { format!("{value}") } else { format!("{value:e}") };
            CliError::bad(format!("{flag}: {shown} is outside the allowed range (from {allowed})"))
        }
        e => CliError::bad(e.to_string()),
    }
}

/// Exit code 2 for a request that cannot be right, 1 for a solve that failed.
pub fn map_err(e: EquilibriumError) -> CliError {
    match e {
        EquilibriumError::InvalidRequest(_) | EquilibriumError::GlideAngleUnreachable { .. } => CliError::bad(e.to_string()),
        _ => CliError::failed(e.to_string()),
    }
}

/// Under `--format json` an error is also printed as a JSON object on standard output.
pub fn report_json_error(format: Format, e: CliError) -> CliError {
    if format == Format::Json {
        let kind = if e.exit_code() == 2 { "bad_input" } else { "solve_failed" };
        // the error itself is what the exit code reports; a failure to print it too is moot
        let _ = crate::render::output::write_stdout(error_json(kind, &e.to_string()).as_bytes());
    }
    e
}

/// Print a command's output, or, when it failed under `--format json`, its JSON error object
/// (then return the error for the exit code).
pub fn print_output(format: Format, out: CliResult<String>) -> CliResult {
    let text = out.map_err(|e| report_json_error(format, e))?;
    crate::render::output::write_stdout(text.as_bytes())
}

/// A control value must lie inside the vehicle's actuator range (`which`: m0, r_p1 or tail;
/// the check is the library's [`Vehicle::check_control`]).
pub fn check_range(v: &Vehicle, which: &str, value: f64) -> CliResult {
    let c = match which {
        "m0" => Control::M0,
        "r_p1" => Control::RP1,
        _ => Control::Tail,
    };
    v.check_control(c, value).map_err(|e| CliError::bad(e.to_string()))
}

/// Six significant digits for messages.
pub use glidefish::units::round6 as round;
