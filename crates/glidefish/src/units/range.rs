//! Value lists and ranges of quantities, as written on the command line and in files:
//! `30g` (one value), `10g,20g,35g` (a list), `10g..40g:5g` (from, to and a step with its
//! unit) or `-90deg..90deg:91` (from, to and a number of points, both ends included).
//!
//! A range never has fewer than one point nor more than [`MAX_POINTS`]. The number of
//! points floor(|b − a| / h) + 1 of a stepped range is computed in floating point and
//! compared with the limit before it becomes an integer, so that a tiny step is refused
//! with the count it would give (3e31 points) instead of wrapping around. A step below the
//! resolution of the end points (consecutive values that would be equal) is refused too.
//!
//! ```
//! use glidefish::units::{range, Dimension};
//! let v = range::values("10g..40g:5g", Dimension::MASS).unwrap();
//! assert_eq!(v.len(), 7);
//! let e = range::values("10g..40g:1e-30g", Dimension::MASS).unwrap_err();
//! assert_eq!(e.to_string(), "range 10g..40g step 1e-30g gives 3e31 points; at most 10,000,000 allowed");
//! ```

use super::decimal::{decimals, round_to, snap};
use super::{parse_in_unit, Dimension, UnitError};

/// The most points of one range (and of one list).
pub const MAX_POINTS: u64 = 10_000_000;

/// The most points of a Cartesian product of ranges in an ensemble (basin and Newton-region
/// grids, random samples): 10⁹.
pub const MAX_GRID_POINTS: u64 = 1_000_000_000;

/// Which part of a value list or range a quantity error is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// The first end of a range, the last end, or an item of a list.
    Value,
    /// The step of `FROM..TO:STEP`.
    Step,
}

/// Why a value list or range cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RangeError {
    /// `text` has `:` but not the shape `FROM..TO:STEP` or `FROM..TO:COUNT`.
    #[error("\"{text}\" is not FROM..TO:STEP or FROM..TO:COUNT (e.g. 10g..40g:5g or 10g..40g:7)")]
    NotARange { text: String },
    /// `FROM..TO` without a step or count.
    #[error("\"{text}\" needs a step or count: FROM..TO:STEP or FROM..TO:COUNT")]
    NoStep { text: String },
    /// A quantity of the list or range is not readable.
    #[error("{source}")]
    Quantity { part: Part, source: UnitError },
    /// `FROM..TO:COUNT` with a count below 2.
    #[error("a range needs at least 2 points (got {count})")]
    TooFewPoints { count: u64 },
    /// A step that is zero or negative.
    #[error("the step must be positive (got \"{step}\")")]
    StepNotPositive { step: String },
    /// More points than [`MAX_POINTS`]; `points` is the count the range would give.
    #[error("range {from}..{to} step {step} gives {} points; at most {} allowed", show_count(*.points), thousands(MAX_POINTS))]
    TooManyPoints { from: String, to: String, step: String, points: f64 },
    /// `FROM..TO:COUNT` with more than [`MAX_POINTS`] points, or a list that long.
    #[error("{count} points is more than the limit of {}", thousands(MAX_POINTS))]
    TooManyValues { count: u64 },
    /// The step is below the resolution of the end points: consecutive values would be equal.
    #[error("range {from}..{to} step {step}: the step is below the resolution of the end points (consecutive values would be equal)")]
    StepBelowResolution { from: String, to: String, step: String },
    /// `FROM..TO:COUNT` with equal ends: every point would be the same value.
    #[error("range {from}..{to}: the ends are equal, so its {count} points would all be the same value; give the single value instead")]
    EqualEnds { from: String, to: String, count: u64 },
    /// TO − FROM overflows.
    #[error("range {from}..{to}: the span is too large to represent")]
    SpanOverflow { from: String, to: String },
}

/// A point count as text: an integer while it is one exactly, else one significant digit
/// in scientific notation (3e31).
fn show_count(points: f64) -> String {
    if points < 1e15 {
        format!("{}", points as u64)
    } else {
        format!("{points:.0e}")
    }
}

/// `n` with thousands separators: 10,000,000.
pub fn thousands(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, ch) in s.chars().enumerate() {
        if i > 0 && (s.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(ch);
    }
    out
}

/// The values (SI) of a list or range of quantities of dimension `dim` (module text).
///
/// A range is expanded in the unit of its FROM value, as the decimals the user means: point
/// i of `FROM..TO:STEP` is FROM + i·STEP rounded to the decimals of FROM and STEP, a point of
/// `FROM..TO:COUNT` is FROM + i·(TO − FROM)/(COUNT − 1) to 15 significant digits
/// ([`super::decimal`]); then it is converted to SI exactly as the single value written with
/// that number would be (`30deg..50deg:10deg` gives the SI values of `30deg`, `40deg`, `50deg`).
pub fn values(text: &str, dim: Dimension) -> Result<Vec<f64>, RangeError> {
    let text = text.trim();
    let q = |part: Part, t: &str| parse_in_unit(t, dim).map_err(|source| RangeError::Quantity { part, source });
    if let Some((range, step)) = text.split_once(':') {
        let (a_text, b_text) = range.split_once("..").ok_or_else(|| RangeError::NotARange { text: text.to_string() })?;
        let ((a_n, unit), (b_n, b_unit)) = (q(Part::Value, a_text)?, q(Part::Value, b_text)?);
        let (a, b) = (a_n * unit, b_n * b_unit);
        // the ends in FROM's unit
        let b_u = if b_unit == unit { b_n } else { snap(b / unit) };
        let (a_text, b_text) = (a_text.trim(), b_text.trim());
        let step = step.trim();
        let span = b - a;
        if !span.is_finite() || !(b_u - a_n).is_finite() {
            return Err(RangeError::SpanOverflow { from: a_text.into(), to: b_text.into() });
        }
        if let Ok(n) = step.parse::<u64>() {
            if n < 2 {
                return Err(RangeError::TooFewPoints { count: n });
            }
            if n > MAX_POINTS {
                return Err(RangeError::TooManyValues { count: n });
            }
            if span == 0.0 {
                return Err(RangeError::EqualEnds { from: a_text.into(), to: b_text.into(), count: n });
            }
            if span.abs() / (n - 1) as f64 <= 4.0 * f64::EPSILON * a.abs().max(b.abs()) {
                return Err(RangeError::StepBelowResolution { from: a_text.into(), to: b_text.into(), step: format!("{:e} (SI) for {n} points", span.abs() / (n - 1) as f64) });
            }
            let span_u = b_u - a_n;
            return Ok((0..n)
                .map(|i| {
                    let x = match i {
                        0 => a_n,
                        i if i == n - 1 => b_u,
                        i => snap(a_n + span_u * i as f64 / (n - 1) as f64),
                    };
                    x * unit
                })
                .collect());
        }
        let (h_n, h_unit) = q(Part::Step, step)?;
        let h = h_n * h_unit;
        if !(h > 0.0) {
            return Err(RangeError::StepNotPositive { step: step.to_string() });
        }
        // floor(|b − a| / h) + 1 in floating point, checked before it becomes an integer
        let points = (span.abs() / h + 1e-9).floor() + 1.0;
        if !(points <= MAX_POINTS as f64) {
            return Err(RangeError::TooManyPoints { from: a_text.into(), to: b_text.into(), step: step.into(), points });
        }
        let n = points as u64;
        if n > 1 && h <= 4.0 * f64::EPSILON * a.abs().max(b.abs()) {
            return Err(RangeError::StepBelowResolution { from: a_text.into(), to: b_text.into(), step: step.into() });
        }
        // FROM + i·STEP in FROM's unit, to the decimals of FROM and STEP
        let h_u = if h_unit == unit { h_n } else { snap(h / unit) };
        let s = if b_u >= a_n { h_u } else { -h_u };
        let places = decimals(a_n).zip(decimals(h_u)).map(|(x, y)| x.max(y));
        return Ok((0..n)
            .map(|i| {
                let x = a_n + s * i as f64;
                let x = match places {
                    Some(d) => round_to(x, d),
                    None => snap(x),
                };
                x * unit
            })
            .collect());
    }
    if text.contains("..") {
        return Err(RangeError::NoStep { text: text.to_string() });
    }
    let items: Vec<&str> = text.split(',').collect();
    if items.len() as u64 > MAX_POINTS {
        return Err(RangeError::TooManyValues { count: items.len() as u64 });
    }
    items.into_iter().map(|p| q(Part::Value, p).map(|(x, unit)| x * unit)).collect()
}

/// The unit a value list or range is written in (that of its first value) and its SI factor:
/// `"10g..40g:5g"` → ("g", 0.001). Human output shows the quantity in it.
pub fn unit_of(text: &str, dim: Dimension) -> Option<(String, f64)> {
    let first = text.split(':').next()?.split("..").next()?.split(',').next()?;
    super::written_unit(first, dim)
}

/// The number of points of the Cartesian product of axes with `lens` points each, if it is
/// at most `limit` (an overflowing product is over any limit).
pub fn product_within(lens: &[usize], limit: u64) -> Result<u64, u64> {
    let mut n: u64 = 1;
    for &k in lens {
        n = match n.checked_mul(k as u64) {
            Some(m) => m,
            None => return Err(u64::MAX),
        };
    }
    if n > limit {
        Err(n)
    } else {
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_lists_and_ranges() {
        let v = values("10g..40g:5g", Dimension::MASS).unwrap();
        assert_eq!(v.len(), 7);
        assert!((v[6] - 0.040).abs() < 1e-15);
        let v = values("-90deg..90deg:91", Dimension::ANGLE).unwrap();
        assert_eq!(v.len(), 91);
        assert!((v[45]).abs() < 1e-15);
        assert_eq!(values("10g,20g", Dimension::MASS).unwrap().len(), 2);
        let si = |t: &str| super::super::parse_quantity(t, Dimension::MASS).unwrap();
        assert_eq!(values("40g..10g:10g", Dimension::MASS).unwrap(), ["40g", "30g", "20g", "10g"].map(si));
        assert_eq!(values("10g..10g:5g", Dimension::MASS).unwrap(), vec![0.01]);
        assert!(values("10..40:5", Dimension::MASS).is_err());
        assert!(matches!(values("10g..40g", Dimension::MASS), Err(RangeError::NoStep { .. })));
        assert!(matches!(values("10g..40g:0g", Dimension::MASS), Err(RangeError::StepNotPositive { .. })));
        assert!(matches!(values("10g..40g:1", Dimension::MASS), Err(RangeError::TooFewPoints { count: 1 })));
        assert!(matches!(values("10g-40g:1", Dimension::MASS), Err(RangeError::NotARange { .. })));
    }

    #[test]
    fn tiny_steps_and_huge_counts_are_refused_with_the_count() {
        let e = values("10g..40g:1e-30g", Dimension::MASS).unwrap_err();
        assert_eq!(e.to_string(), "range 10g..40g step 1e-30g gives 3e31 points; at most 10,000,000 allowed");
        let e = values("-20deg..20deg:1e-30deg", Dimension::ANGLE).unwrap_err();
        assert!(matches!(e, RangeError::TooManyPoints { points, .. } if points > 1e31), "{e}");
        // just over the limit: an exact count
        let e = values("0g..10000000g:1g", Dimension::MASS).unwrap_err();
        assert_eq!(e.to_string(), "range 0g..10000000g step 1g gives 10000001 points; at most 10,000,000 allowed");
        assert_eq!(values("0g..9999999g:1g", Dimension::MASS).unwrap().len(), 10_000_000);
        assert!(matches!(values("0g..1g:20000000", Dimension::MASS), Err(RangeError::TooManyValues { count: 20_000_000 })));
        // a step below the end points' resolution
        assert!(matches!(values("1e12g..1.000000000000001e12g:1e-6g", Dimension::MASS), Err(RangeError::StepBelowResolution { .. })));
        // a span that overflows
        assert!(matches!(values("-1.7e308kg..1.7e308kg:1kg", Dimension::MASS), Err(RangeError::SpanOverflow { .. })));
        // found by fuzz/range: a count between equal ends gave 3 million copies of one value
        let e = values("0g..0g:3055082", Dimension::MASS).unwrap_err();
        assert!(matches!(e, RangeError::EqualEnds { count: 3_055_082, .. }), "{e}");
        assert!(matches!(values("1g..1.0000000000000002g:1000", Dimension::MASS), Err(RangeError::StepBelowResolution { .. })));
    }

    /// Issue 15, defect 1: a range point is the SI value of the decimal the user means
    /// (FROM + i·STEP in the user's unit), exactly as that single value would be read, and it
    /// converts back to the decimal (exact equality: the point of the defect).
    #[test]
    fn range_points_are_the_decimals_the_user_means() {
        use super::super::{decimal::snap, parse_quantity};
        let deg = 180.0 / std::f64::consts::PI;
        let v = values("0deg..90deg:2.5deg", Dimension::ANGLE).unwrap();
        assert_eq!(v.len(), 37);
        for (i, x) in v.iter().enumerate() {
            let text = format!("{}deg", 2.5 * i as f64);
            assert_eq!(*x, parse_quantity(&text, Dimension::ANGLE).unwrap(), "{text}");
            assert_eq!(snap(x * deg), 2.5 * i as f64, "{text}");
        }
        // 0.1 s steps: 0.3, not 0.30000000000000004
        let t = values("0s..2s:0.1s", Dimension::TIME).unwrap();
        assert_eq!(t[3], 0.3);
        assert_eq!(t[17], 1.7);
        // a negative start and a step in another unit: the points are in FROM's unit
        let p = values("-80deg..80deg:5deg", Dimension::ANGLE).unwrap();
        assert_eq!(snap(p[10] * deg), -30.0);
        let m = values("1kg..1.5kg:100g", Dimension::MASS).unwrap();
        assert_eq!(m, vec![1.0, 1.1, 1.2, 1.3, 1.4, 1.5]);
        // a count: 30, 35, …, 60 deg
        let c = values("30deg..60deg:7", Dimension::ANGLE).unwrap();
        for (i, x) in c.iter().enumerate() {
            assert_eq!(*x, parse_quantity(&format!("{}deg", 30 + 5 * i), Dimension::ANGLE).unwrap());
        }
        // grams to kilograms: the kg value snaps to the decimal
        let g = values("10g..40g:5g", Dimension::MASS).unwrap();
        assert_eq!(g.iter().map(|x| snap(*x)).collect::<Vec<_>>(), vec![0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04]);
    }

    #[test]
    fn products_are_checked_without_overflow() {
        assert_eq!(product_within(&[3, 4, 5], 100), Ok(60));
        assert_eq!(product_within(&[3, 4, 5], 50), Err(60));
        assert_eq!(product_within(&[usize::MAX, usize::MAX], u64::MAX), Err(u64::MAX));
        // 10⁷ × 10⁷ × 10⁷ = 10²¹ does not fit in 64 bits
        assert_eq!(product_within(&[10_000_000; 3], u64::MAX), Err(u64::MAX));
    }
}
