//! Reading quantities with units from the command line and from scenario files.

use glidefish::units::{parse_quantity, Dimension};

use crate::error::{CliError, CliResult};

/// Parse `text` as a quantity of dimension `dim`; `what` names the flag or field in the
/// message (e.g. `--m0`, `controls.m0`).
pub fn quantity(what: &str, text: &str, dim: Dimension) -> CliResult<f64> {
    parse_quantity(text, dim).map_err(|e| CliError::bad(format!("{what}: {e}")))
}

/// A dimensionless positive number such as a tolerance.
pub fn positive_number(what: &str, text: &str) -> CliResult<f64> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(CliError::bad(format!("{what}: \"{text}\" is not a positive finite number (e.g. 1e-8)"))),
    }
}
