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

/// A list of values from one flag: `30g` (one value), `10g,20g,35g` (a list),
/// `10g..40g:5g` (from, to, step with a unit) or `-90deg..90deg:91` (from, to, number of
/// points, both ends included).
pub fn values(what: &str, text: &str, dim: Dimension) -> CliResult<Vec<f64>> {
    let text = text.trim();
    if let Some((range, step)) = text.split_once(':') {
        let (a, b) = range.split_once("..").ok_or_else(|| {
            CliError::bad(format!("{what}: \"{text}\" is not FROM..TO:STEP or FROM..TO:COUNT (e.g. 10g..40g:5g or 10g..40g:7)"))
        })?;
        let (a, b) = (quantity(what, a, dim)?, quantity(what, b, dim)?);
        let step = step.trim();
        if let Ok(n) = step.parse::<usize>() {
            if n < 2 {
                return Err(CliError::bad(format!("{what}: a range needs at least 2 points (got {n})")));
            }
            if n > 10_000_000 {
                return Err(CliError::bad(format!("{what}: {n} points is more than the limit of 10,000,000")));
            }
            return Ok((0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect());
        }
        let h = quantity(&format!("{what} step"), step, dim)?;
        if !(h > 0.0) {
            return Err(CliError::bad(format!("{what}: the step must be positive (got \"{step}\")")));
        }
        let n = ((b - a).abs() / h + 1e-9).floor() as usize + 1;
        if n > 10_000_000 {
            return Err(CliError::bad(format!("{what}: {n} points is more than the limit of 10,000,000")));
        }
        let s = if b >= a { h } else { -h };
        return Ok((0..n).map(|i| a + s * i as f64).collect());
    }
    if text.contains("..") {
        return Err(CliError::bad(format!("{what}: \"{text}\" needs a step or count: FROM..TO:STEP or FROM..TO:COUNT")));
    }
    text.split(',').map(|p| quantity(what, p, dim)).collect()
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
