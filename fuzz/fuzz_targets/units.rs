//! `units::parse_quantity` with every named dimension: the first byte picks the dimension,
//! the rest is the text. A value read must be finite and must survive `format_si` →
//! `parse_quantity` (to the 6 significant digits `format_si` writes).
#![no_main]

use glidefish::units::{format_si, parse_quantity, Dimension};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&pick, rest)) = data.split_first() else { return };
    let Ok(text) = std::str::from_utf8(rest) else { return };
    let dim = Dimension::ALL[pick as usize % Dimension::ALL.len()];
    if let Ok(v) = parse_quantity(text, dim) {
        assert!(v.is_finite(), "{text:?} read as {v}");
        let written = format_si(v, dim);
        let back = parse_quantity(&written, dim).unwrap_or_else(|e| panic!("{text:?} → {v} → {written:?} does not read back: {e}"));
        assert!((back - v).abs() <= 5e-6 * v.abs() + f64::MIN_POSITIVE, "{text:?} → {v} → {written:?} → {back}");
    }
});
