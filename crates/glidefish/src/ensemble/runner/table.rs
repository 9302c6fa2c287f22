//! Rows as table lines: the column names, the CSV line of a row (numbers as Rust prints them
//! with `{:?}`, shortest round-trip; an empty cell where a quantity does not exist, such as
//! the convergence time of a start that did not converge), the row as numbers (Parquet),
//! and the typed reader of the runner's own CSV lines (for rows written by an earlier,
//! interrupted process). Pure: no I/O.

use std::fmt::Write;

/// A row of an ensemble's table.
pub trait TableRow: Sized + Send + Sync {
    /// What the columns depend on (e.g. the varied components), the same for every row of
    /// a run.
    type Layout: Sync + Send;
    /// The column names, with units.
    fn columns(layout: &Self::Layout) -> Vec<String>;
    /// Append the row's CSV line, without the newline.
    fn write_csv(&self, out: &mut String);
    /// Append the row's values, one per column, as numbers (codes and counts as f64).
    fn write_values(&self, out: &mut Vec<f64>);
    /// Parse a line written by [`write_csv`](Self::write_csv).
    fn parse_csv(layout: &Self::Layout, line: &str) -> Result<Self, ParseError>;
}

/// A CSV line that is not a row of the expected table.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ParseError {
    #[error("header {found:?}, expected {expected:?}")]
    Header { found: String, expected: String },
    #[error("{found} values for {expected} columns")]
    Count { found: usize, expected: usize },
    #[error("column {column}: {text:?} is not {expected}")]
    Cell { column: usize, text: String, expected: &'static str },
}

/// Append a number as the tables print it: `{:?}` (shortest representation that reads back
/// to the same bits). A row's NaN means "does not exist here" (no root, no convergence
/// time): it is an empty cell, never the text `NaN` or `inf` (issue 16: no inf or NaN passed
/// off as a result); a non-finite number is absent too.
#[inline]
pub fn push_f64(out: &mut String, x: f64) {
    if x.is_finite() {
        let _ = write!(out, "{x:?}");
    }
}

/// Append a comma and a number.
#[inline]
pub fn push_cell_f64(out: &mut String, x: f64) {
    out.push(',');
    push_f64(out, x);
}

/// Append a comma and an integer.
#[inline]
pub fn push_cell_u64(out: &mut String, x: u64) {
    out.push(',');
    let _ = write!(out, "{x}");
}

/// The cells of a CSV line, read in order.
pub struct Cells<'a> {
    cells: Vec<&'a str>,
    next: usize,
}

impl<'a> Cells<'a> {
    /// Split `line` and check it has `expected` cells.
    pub fn new(line: &'a str, expected: usize) -> Result<Self, ParseError> {
        let cells: Vec<&str> = line.trim_end_matches('\r').split(',').collect();
        if cells.len() != expected {
            return Err(ParseError::Count { found: cells.len(), expected });
        }
        Ok(Cells { cells, next: 0 })
    }
    fn take(&mut self) -> (usize, &'a str) {
        let k = self.next;
        self.next += 1;
        (k, self.cells[k])
    }
    /// A number; an empty cell (an absent quantity) reads as NaN.
    pub fn f64(&mut self) -> Result<f64, ParseError> {
        let (column, t) = self.take();
        if t.is_empty() {
            return Ok(f64::NAN);
        }
        t.parse().map_err(|_| ParseError::Cell { column, text: t.to_string(), expected: "a number" })
    }
    pub fn u64(&mut self) -> Result<u64, ParseError> {
        let (column, t) = self.take();
        t.parse().map_err(|_| ParseError::Cell { column, text: t.to_string(), expected: "a count" })
    }
    /// A code, one of `0..n`.
    pub fn code(&mut self, n: u8) -> Result<u8, ParseError> {
        let (column, t) = self.take();
        t.parse::<u8>().ok().filter(|c| *c < n).ok_or_else(|| ParseError::Cell { column, text: t.to_string(), expected: "a code" })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_and_read_back_bit_for_bit() {
        let mut s = String::new();
        for x in [0.1, -0.0, 1e-300, f64::NAN, -1.5e22, 3.0, f64::MAX] {
            s.clear();
            push_f64(&mut s, x);
            let mut c = Cells::new(&s, 1).unwrap();
            let y = c.f64().unwrap();
            assert!(x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()), "{s}");
        }
        // absent quantities are empty cells, never `NaN` or `inf`
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            s.clear();
            push_cell_f64(&mut s, x);
            assert_eq!(s, ",");
        }
        assert_eq!(Cells::new("1,2", 3).err(), Some(ParseError::Count { found: 2, expected: 3 }));
        let mut c = Cells::new("7,x", 2).unwrap();
        assert_eq!(c.code(3).unwrap_err().to_string(), "column 0: \"7\" is not a code");
        assert!(c.f64().is_err());
    }
}
