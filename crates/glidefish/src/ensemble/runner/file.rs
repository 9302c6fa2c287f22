//! A run whose rows go to a file, durably: the rows streamed to `DIR/.NAME.partial` (CSV) in
//! index order, flushed to disk and checkpointed after every block (see [`super::checkpoint`]), and
//! the output `DIR/NAME` appearing only when every row is written — the partial file renamed
//! (CSV), or a Parquet file written directly from the typed rows (feature `parquet`; the
//! partial CSV is then only the record a resume continues from, and is removed at the end).
//!
//! A run killed at any moment leaves at most one incomplete block after the checkpoint. A
//! resume ([`Resume::Continue`]) refuses a checkpoint of other inputs (its fingerprint),
//! truncates the partial file to the checkpoint's byte count, reads those rows back through
//! the typed reader ([`TableRow::parse_csv`]) into the sinks (so summaries, heat maps and a
//! Parquet output see every row, not only the new ones) and continues from the checkpoint's
//! row count: the finished file has exactly the bytes of an uninterrupted run.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Read, Seek, Write};
use std::path::Path;

use super::checkpoint::{Checkpoint, RunFiles};
use super::sink::{csv_block, csv_header, Sink};
use super::table::{ParseError, TableRow};
use super::{run_range, Finished, Progress, RunnerError};

/// What to do with the checkpoint of an interrupted run of the same output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Resume {
    /// Start a new run; refuse if an interrupted one exists ([`RunnerError::Interrupted`]).
    #[default]
    New,
    /// Continue the interrupted run ([`RunnerError::NothingToResume`] if there is none).
    Continue,
    /// Discard an interrupted run, if any, and start over.
    Fresh,
}

/// How a file run proceeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FileOptions {
    /// Points per block: each block is evaluated in parallel, then written and checkpointed.
    pub block: u64,
    pub resume: Resume,
    /// Stop (as if interrupted) once this many rows are written; for testing resume.
    pub stop_after_rows: Option<u64>,
}

impl Default for FileOptions {
    fn default() -> Self {
        FileOptions { block: 2048, resume: Resume::New, stop_after_rows: None }
    }
}

/// The output format, by the output's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Csv,
    /// Parquet: every column DOUBLE, REQUIRED, with the CSV's names; Snappy (feature `parquet`).
    Parquet,
}

impl Format {
    /// `.parquet` (any case) is Parquet, anything else CSV.
    pub fn of(out: &Path) -> Format {
        match out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("parquet") => Format::Parquet,
            _ => Format::Csv,
        }
    }
}

/// A run of `rows` rows into the file `out`, identified by `fingerprint` (every input that
/// determines the rows, as text), with the columns of `layout`.
#[derive(Debug)]
pub struct FileJob<'a, L> {
    pub out: &'a Path,
    pub fingerprint: &'a str,
    pub rows: u64,
    pub layout: &'a L,
}

/// The partial CSV file: written, flushed to disk and checkpointed block by block.
struct Store<'a> {
    file: File,
    files: &'a RunFiles,
    fingerprint: &'a str,
    bytes: u64,
    buf: String,
}

impl<R: TableRow> Sink<R> for Store<'_> {
    fn write_block(&mut self, first: u64, rows: &[R]) -> Result<(), RunnerError> {
        self.buf.clear();
        csv_block(rows, &mut self.buf);
        self.file
            .write_all(self.buf.as_bytes())
            .and_then(|_| self.file.sync_data())
            .map_err(|e| RunnerError::io("write", &self.files.partial, e))?;
        self.bytes += self.buf.len() as u64;
        let c = Checkpoint { fingerprint: self.fingerprint.to_string(), rows: first + rows.len() as u64, bytes: self.bytes };
        c.write(&self.files.checkpoint).map_err(|e| RunnerError::io("write", &self.files.checkpoint, e))
    }
}

/// Open the partial file of an interrupted run at its checkpoint: (rows done, file).
fn reopen(files: &RunFiles, fingerprint: &str) -> Result<(Checkpoint, File), RunnerError> {
    let c = Checkpoint::read(&files.checkpoint).map_err(|source| RunnerError::Checkpoint { path: files.checkpoint.clone(), source })?;
    if c.fingerprint != fingerprint {
        return Err(RunnerError::DifferentRun { checkpoint: files.checkpoint.clone() });
    }
    let partial = |e| RunnerError::Partial { path: files.partial.clone(), source: e };
    let mut f = OpenOptions::new().read(true).write(true).open(&files.partial).map_err(partial)?;
    let len = f.metadata().map_err(partial)?.len();
    if len < c.bytes {
        return Err(partial(std::io::Error::new(std::io::ErrorKind::UnexpectedEof, format!("{len} bytes, the checkpoint says {}", c.bytes))));
    }
    f.set_len(c.bytes).map_err(|e| RunnerError::io("truncate", &files.partial, e))?;
    f.seek(std::io::SeekFrom::End(0)).map_err(|e| RunnerError::io("seek in", &files.partial, e))?;
    Ok((c, f))
}

/// Hand the rows of the partial file (its first `bytes` bytes: the header and `rows` rows)
/// to `sink`, `block` rows at a time.
fn replay<R: TableRow, S: Sink<R> + ?Sized>(files: &RunFiles, layout: &R::Layout, c: &Checkpoint, block: u64, sink: &mut S) -> Result<(), RunnerError> {
    let path = &files.partial;
    let f = File::open(path).map_err(|e| RunnerError::io("read", path, e))?;
    let mut lines = BufReader::new(f.take(c.bytes)).lines();
    let header = lines.next().transpose().map_err(|e| RunnerError::io("read", path, e))?.unwrap_or_default();
    let want = R::columns(layout).join(",");
    if header != want {
        return Err(RunnerError::PartialRow { path: path.clone(), line: 1, source: ParseError::Header { found: header, expected: want } });
    }
    let mut rows = Vec::with_capacity(block.min(c.rows) as usize);
    let mut first = 0u64;
    for (line_no, line) in (2u64..).zip(lines) {
        let line = line.map_err(|e| RunnerError::io("read", path, e))?;
        rows.push(R::parse_csv(layout, &line).map_err(|source| RunnerError::PartialRow { path: path.clone(), line: line_no, source })?);
        if rows.len() as u64 == block {
            sink.write_block(first, &rows)?;
            first += rows.len() as u64;
            rows.clear();
        }
    }
    if !rows.is_empty() {
        sink.write_block(first, &rows)?;
        first += rows.len() as u64;
    }
    if first != c.rows {
        let e = std::io::Error::new(std::io::ErrorKind::InvalidData, format!("{first} rows, the checkpoint says {}", c.rows));
        return Err(RunnerError::Partial { path: path.clone(), source: e });
    }
    Ok(())
}

/// Evaluate every row of `job` (in parallel, block by block) into the file `job.out` and into
/// `sink` (every row in index order, also those read back on a resume), reporting to
/// `progress`.
pub fn run_to_file<R, E, S, P>(job: &FileJob<R::Layout>, eval: E, sink: &mut S, progress: &mut P, options: &FileOptions) -> Result<Finished, RunnerError>
where
    R: TableRow,
    E: Fn(u64) -> R + Sync + Send,
    S: Sink<R> + ?Sized,
    P: Progress + ?Sized,
{
    if options.block == 0 {
        return Err(RunnerError::ZeroBlock);
    }
    let format = Format::of(job.out);
    #[cfg(not(feature = "parquet"))]
    if format == Format::Parquet {
        return Err(RunnerError::ParquetUnavailable { out: job.out.to_path_buf() });
    }
    let files = RunFiles::for_output(job.out);
    let resuming = files.checkpoint.exists() && options.resume != Resume::Fresh;
    let (resumed, file) = if resuming {
        if options.resume != Resume::Continue {
            return Err(RunnerError::Interrupted { checkpoint: files.checkpoint.clone(), out: files.out.clone() });
        }
        let (c, f) = reopen(&files, job.fingerprint)?;
        (Some(c), f)
    } else {
        if options.resume == Resume::Continue {
            return Err(RunnerError::NothingToResume { checkpoint: files.checkpoint.clone(), out: files.out.clone() });
        }
        let mut f = File::create(&files.partial).map_err(|e| RunnerError::io("create", &files.partial, e))?;
        let head = csv_header::<R>(job.layout);
        f.write_all(head.as_bytes()).and_then(|_| f.sync_data()).map_err(|e| RunnerError::io("write", &files.partial, e))?;
        let c = Checkpoint { fingerprint: job.fingerprint.to_string(), rows: 0, bytes: head.len() as u64 };
        c.write(&files.checkpoint).map_err(|e| RunnerError::io("write", &files.checkpoint, e))?;
        (None, f)
    };
    let bytes = file.metadata().map(|m| m.len()).unwrap_or(0);

    #[cfg(feature = "parquet")]
    let mut parquet = match format {
        Format::Parquet => Some(super::parquet::ParquetSink::<R>::create(job.out, job.layout)?),
        Format::Csv => None,
    };
    #[cfg(not(feature = "parquet"))]
    let mut parquet: Option<super::NoSink> = None;

    let done = match &resumed {
        Some(c) => {
            replay::<R, _>(&files, job.layout, c, options.block, &mut (&mut parquet, &mut *sink))?;
            c.rows
        }
        None => 0,
    };
    progress.started(job.rows);
    if done > 0 {
        progress.advanced(done);
    }
    let mut store = Store { file, files: &files, fingerprint: job.fingerprint, bytes, buf: String::new() };
    let finished = run_range(done, job.rows, options.block, eval, &mut (&mut store, (&mut parquet, &mut *sink)), progress, options.stop_after_rows)?;
    if finished != Finished::Complete {
        return Ok(finished);
    }
    drop(store);
    match format {
        // the Parquet file was written and renamed into place by its sink's finish
        Format::Parquet => {
            let _ = std::fs::remove_file(&files.partial);
        }
        Format::Csv => std::fs::rename(&files.partial, &files.out).map_err(|e| RunnerError::io("rename the results to", &files.out, e))?,
    }
    let _ = std::fs::remove_file(&files.checkpoint);
    Ok(Finished::Complete)
}
