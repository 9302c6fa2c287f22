//! Block planning: which rows each block holds.

use std::ops::Range;

/// The blocks of at most `block` rows (≥ 1) covering `start..total`, in order.
pub fn blocks(start: u64, total: u64, block: u64) -> impl Iterator<Item = Range<u64>> {
    let block = block.max(1);
    let mut at = start;
    std::iter::from_fn(move || {
        if at >= total {
            return None;
        }
        let end = (at + block).min(total);
        let r = at..end;
        at = end;
        Some(r)
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn blocks_cover_the_range_in_order() {
        let b: Vec<_> = super::blocks(3, 20, 7).collect();
        assert_eq!(b, vec![3..10, 10..17, 17..20]);
        assert_eq!(super::blocks(5, 5, 7).count(), 0);
        assert_eq!(super::blocks(0, 4, 1).count(), 4);
    }
}
