//! Where rows go: the [`Sink`] trait, an in-memory sink, a CSV sink on any writer, and
//! combinators (a pair of sinks, a borrowed sink).

use std::io::Write;

use super::table::TableRow;
use super::RunnerError;

/// Receives the rows of a run in index order, one block at a time.
pub trait Sink<R> {
    /// The rows `first..first + rows.len()`.
    fn write_block(&mut self, first: u64, rows: &[R]) -> Result<(), RunnerError>;
    /// Every row has been written (not called when a run stops early).
    fn finish(&mut self) -> Result<(), RunnerError> {
        Ok(())
    }
}

impl<R, S: Sink<R> + ?Sized> Sink<R> for &mut S {
    fn write_block(&mut self, first: u64, rows: &[R]) -> Result<(), RunnerError> {
        (**self).write_block(first, rows)
    }
    fn finish(&mut self) -> Result<(), RunnerError> {
        (**self).finish()
    }
}

/// Both sinks, the first first.
impl<R, A: Sink<R>, B: Sink<R>> Sink<R> for (A, B) {
    fn write_block(&mut self, first: u64, rows: &[R]) -> Result<(), RunnerError> {
        self.0.write_block(first, rows)?;
        self.1.write_block(first, rows)
    }
    fn finish(&mut self) -> Result<(), RunnerError> {
        self.0.finish()?;
        self.1.finish()
    }
}

/// Optionally a sink.
impl<R, S: Sink<R>> Sink<R> for Option<S> {
    fn write_block(&mut self, first: u64, rows: &[R]) -> Result<(), RunnerError> {
        self.as_mut().map_or(Ok(()), |s| s.write_block(first, rows))
    }
    fn finish(&mut self) -> Result<(), RunnerError> {
        self.as_mut().map_or(Ok(()), |s| s.finish())
    }
}

/// Discards the rows.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoSink;

impl<R> Sink<R> for NoSink {
    fn write_block(&mut self, _first: u64, _rows: &[R]) -> Result<(), RunnerError> {
        Ok(())
    }
}

/// Keeps every row, in index order (for the Python bindings, and tests).
#[derive(Debug, Clone, PartialEq)]
pub struct MemorySink<R> {
    pub rows: Vec<R>,
}

impl<R> Default for MemorySink<R> {
    fn default() -> Self {
        MemorySink { rows: Vec::new() }
    }
}

impl<R: Clone> Sink<R> for MemorySink<R> {
    fn write_block(&mut self, _first: u64, rows: &[R]) -> Result<(), RunnerError> {
        self.rows.extend_from_slice(rows);
        Ok(())
    }
}

/// The CSV lines of a block (each with its newline), appended to `buf`.
pub fn csv_block<R: TableRow>(rows: &[R], buf: &mut String) {
    for r in rows {
        r.write_csv(buf);
        buf.push('\n');
    }
}

/// The header line (with its newline).
pub fn csv_header<R: TableRow>(layout: &R::Layout) -> String {
    let mut h = R::columns(layout).join(",");
    h.push('\n');
    h
}

/// Writes the table as CSV (header, then a line per row) to any writer; no checkpoint (the
/// durable file output with checkpoints is [`super::file::run_to_file`]).
pub struct CsvSink<W: Write> {
    out: W,
    buf: String,
}

impl<W: Write> CsvSink<W> {
    /// Write the header for `layout` and return the sink.
    pub fn new<R: TableRow>(mut out: W, layout: &R::Layout) -> std::io::Result<Self> {
        out.write_all(csv_header::<R>(layout).as_bytes())?;
        Ok(CsvSink { out, buf: String::new() })
    }
    pub fn into_inner(self) -> W {
        self.out
    }
}

impl<R: TableRow, W: Write> Sink<R> for CsvSink<W> {
    fn write_block(&mut self, _first: u64, rows: &[R]) -> Result<(), RunnerError> {
        self.buf.clear();
        csv_block(rows, &mut self.buf);
        self.out.write_all(self.buf.as_bytes()).map_err(|e| RunnerError::Sink(Box::new(e)))
    }
    fn finish(&mut self) -> Result<(), RunnerError> {
        self.out.flush().map_err(|e| RunnerError::Sink(Box::new(e)))
    }
}
