//! Decimal values through binary floating point (issue 15, defect 1).
//!
//! A value the user wrote as a short decimal (`30deg`, `0.3s`, `15g`) is not exactly a binary
//! number, and every conversion or step adds a few units in the last place: 30° → rad → °
//! is 29.999999999999996, 3 × 0.1 s is 0.30000000000000004. Key columns (the controls and
//! grid values a row is looked up by, and sample times) are written as the decimal they were
//! meant to be, so that `df[df.tail_deg == 30]` finds its rows:
//!
//! - [`snap`] rounds to 15 significant digits. One or two multiplications by a unit factor
//!   move a value by at most a few parts in 10¹⁶, so a value that was a decimal of at most
//!   15 significant digits before the conversion is that decimal again after [`snap`].
//! - Ranges (`FROM..TO:STEP`) are expanded in the unit the user gave, each point rounded to
//!   the decimals of FROM and STEP ([`decimals`], [`round_to`]) before it is converted to SI
//!   ([`super::range`]).
//!
//! ```
//! use glidefish::units::decimal::snap;
//! assert_eq!(snap(30f64.to_radians().to_degrees()), 30.0);
//! assert_eq!(snap(3.0 * 0.1), 0.3);
//! ```

/// Significant digits kept by [`snap`].
pub const SIGNIFICANT: usize = 15;

/// `x` rounded to [`SIGNIFICANT`] significant digits: the decimal a converted value was meant
/// to be (module text). Zero and non-finite values are returned unchanged.
pub fn snap(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{:.*e}", SIGNIFICANT - 1, x).parse().unwrap_or(x)
}

/// The number of digits after the decimal point of `x`'s shortest round-trip decimal form
/// (`0.25` → 2, `30` → 0), or `None` beyond 15 (a value that is not a short decimal).
pub fn decimals(x: f64) -> Option<u32> {
    if !x.is_finite() {
        return None;
    }
    let s = format!("{x}");
    let d = s.split_once('.').map_or(0, |(_, f)| f.len());
    (d <= 15).then_some(d as u32)
}

/// `x` rounded to `decimals` digits after the decimal point (the nearest binary number to
/// that decimal); [`snap`] where the scaled value is beyond 2⁵³.
pub fn round_to(x: f64, decimals: u32) -> f64 {
    if !x.is_finite() || decimals > 15 {
        return snap(x);
    }
    let p = 10f64.powi(decimals as i32);
    let m = (x * p).round();
    if m.abs() < 9_007_199_254_740_992.0 {
        // an integer divided by an exact power of ten: correctly rounded
        m / p
    } else {
        snap(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converted_values_come_back_as_their_decimal() {
        // the four keys of issue 15
        assert_eq!(snap(30f64.to_radians() * (180.0 / std::f64::consts::PI)), 30.0);
        assert_eq!(snap(0.30000000000000004), 0.3);
        assert_eq!(snap(-30.000000000000004), -30.0);
        assert_eq!(snap(38.300000000000004), 38.3);
        // already exact values are untouched, whatever their size
        for x in [0.025, 1e-300, 6.02214076e23, -0.005, 123456.789] {
            assert_eq!(snap(x), x);
        }
        assert!(snap(f64::NAN).is_nan());
        assert_eq!(snap(f64::INFINITY), f64::INFINITY);
    }

    #[test]
    fn decimals_and_rounding() {
        assert_eq!(decimals(30.0), Some(0));
        assert_eq!(decimals(0.25), Some(2));
        assert_eq!(decimals(-0.005), Some(3));
        assert_eq!(decimals(1.0 / 3.0), None);
        assert_eq!(round_to(0.1 + 0.2, 1), 0.3);
        assert_eq!(round_to(-80.0 + 7.0 * 5.0, 0), -45.0);
        assert_eq!(round_to(10.0 + 29.0 * 0.1, 1), 12.9);
    }
}
