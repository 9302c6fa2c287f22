//! Reading quantities with units from the command line and from scenario files.

use glidefish::units::range::{self, Part, RangeError};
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

/// A list of values from one flag: `30g` (one value), `10g,20g,35g` (a list),
/// `10g..40g:5g` (from, to, step with a unit) or `-90deg..90deg:91` (from, to, number of
/// points, both ends included); at most 10,000,000 points. The grammar is the library's
/// ([`glidefish::units::range`]); `what` names the flag in the message.
pub fn values(what: &str, text: &str, dim: Dimension) -> CliResult<Vec<f64>> {
    range::values(text, dim).map_err(|e| match e {
        RangeError::Quantity { part: Part::Step, source } => CliError::bad(format!("{what} step: {source}")),
        e => CliError::bad(format!("{what}: {e}")),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_lists_and_ranges() {
        let v = values("--m0", "10g..40g:5g", Dimension::MASS).unwrap();
        assert_eq!(v.len(), 7);
        assert!((v[6] - 0.040).abs() < 1e-15);
        let v = values("--phi", "-90deg..90deg:91", Dimension::ANGLE).unwrap();
        assert_eq!(v.len(), 91);
        assert!((v[45]).abs() < 1e-15);
        assert_eq!(values("--m0", "10g,20g", Dimension::MASS).unwrap().len(), 2);
        assert!(values("--m0", "10..40:5", Dimension::MASS).is_err());
        assert!(values("--m0", "10g..40g", Dimension::MASS).is_err());
        assert!(values("--m0", "10g..40g:0g", Dimension::MASS).is_err());
        assert!(values("--m0", "10g..40g:1", Dimension::MASS).is_err());
    }
}
