//! `units::range::values` (the `--m0 10g..40g:5g` grammar of sweeps, basins and Newton maps)
//! with every named dimension: the first byte picks the dimension, the rest is the text. A
//! grid read is never empty, holds at most `MAX_POINTS` values, all finite, and a range's
//! values run from its first end towards its second.
#![no_main]

use glidefish::units::range::{values, MAX_POINTS};
use glidefish::units::Dimension;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&pick, rest)) = data.split_first() else { return };
    let Ok(text) = std::str::from_utf8(rest) else { return };
    let dim = Dimension::ALL[pick as usize % Dimension::ALL.len()];
    if let Ok(v) = values(text, dim) {
        assert!(!v.is_empty(), "{text:?} gave no values");
        assert!(v.len() as u64 <= MAX_POINTS, "{text:?} gave {} values", v.len());
        assert!(v.iter().all(|x| x.is_finite()), "{text:?} gave a non-finite value");
        if text.contains("..") && v.len() > 1 {
            let up = v[1] > v[0];
            let bad = v.windows(2).position(|w| if up { w[1] <= w[0] } else { w[1] >= w[0] });
            assert!(bad.is_none(), "{text:?}: {} values, not strictly monotone at index {bad:?}", v.len());
        }
    }
});
