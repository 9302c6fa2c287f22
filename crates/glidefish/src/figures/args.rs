//! A figure's arguments, held as the text of its command line (`30g`,
//! `phi=-90deg..90deg:37`) and turned into SI values with [`crate::units::parse_quantity`],
//! exactly as the command line does: the index's command and the computation share one
//! source.

use crate::units::{parse_quantity, Dimension, UnitError};

/// An argument that does not parse (a bug of a figure's definition).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("figure argument \"{text}\": {source}")]
pub struct ArgError {
    pub text: String,
    pub source: UnitError,
}

/// One quantity, `45deg`.
pub fn quantity(text: &str, dim: Dimension) -> Result<f64, ArgError> {
    parse_quantity(text, dim).map_err(|source| ArgError { text: text.to_string(), source })
}

/// A value or a range with a count of points (both ends included), as text.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    One(&'static str),
    Range { from: &'static str, to: &'static str, count: usize },
}

impl Values {
    pub fn range(from: &'static str, to: &'static str, count: usize) -> Self {
        Values::Range { from, to, count }
    }

    /// As the command line writes it: `30g`, `30deg..60deg:13`.
    pub fn text(&self) -> String {
        match self {
            Values::One(t) => t.to_string(),
            Values::Range { from, to, count } => format!("{from}..{to}:{count}"),
        }
    }

    /// The values (SI): `from + (to − from)·i/(count − 1)`.
    pub fn values(&self, dim: Dimension) -> Result<Vec<f64>, ArgError> {
        match self {
            Values::One(t) => Ok(vec![quantity(t, dim)?]),
            Values::Range { from, to, count } => {
                let (a, b) = (quantity(from, dim)?, quantity(to, dim)?);
                let n = *count;
                Ok((0..n).map(|i| a + (b - a) * i as f64 / (n - 1).max(1) as f64).collect())
            }
        }
    }
}

/// One varied component of an ensemble and its range, `phi=-90deg..90deg:37`.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    pub name: &'static str,
    pub range: Values,
}

impl Vary {
    pub fn new(name: &'static str, from: &'static str, to: &'static str, count: usize) -> Self {
        Vary { name, range: Values::range(from, to, count) }
    }
    /// `NAME=FROM..TO:COUNT`.
    pub fn text(&self) -> String {
        format!("{}={}", self.name, self.range.text())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_include_both_ends() {
        let v = Values::range("-90deg", "90deg", 37);
        assert_eq!(v.text(), "-90deg..90deg:37");
        let x = v.values(Dimension::ANGLE).unwrap();
        assert_eq!(x.len(), 37);
        assert_eq!(x[0], -std::f64::consts::FRAC_PI_2);
        assert_eq!(x[36], std::f64::consts::FRAC_PI_2);
        assert_eq!(Values::One("30g").values(Dimension::MASS).unwrap(), [0.03]);
        assert_eq!(Vary::new("V", "0.05m/s", "0.55m/s", 11).text(), "V=0.05m/s..0.55m/s:11");
    }
}
