//! A run whose rows go to a file, durably: the rows streamed to `DIR/.NAME.partial` (CSV) in
//! index order, fsynced and checkpointed after every block (see [`super::checkpoint`]), and
//! the output `DIR/NAME` appearing only when every row is written — the partial file renamed
//! (CSV), or a Parquet file written from the typed rows (feature `parquet`; the partial CSV
//! is then only the record a resume continues from, and is removed at the end).
//!
//! **The output.** `DIR/NAME` is an output as [`crate::files::output`] defines it: a symbolic
//! link is followed (the partial file, checkpoint and lock sit beside its target); a
//! character device or FIFO (`/dev/null`, `/dev/stdout` on a pipe) gets the rows streamed
//! straight into it, with no partial file, checkpoint or lock, and cannot be resumed
//! ([`RunnerError::StreamResume`]).
//!
//! **The lock.** A run holds `DIR/.NAME.lock` ([`super::lock`]) from its first step to its
//! last: a second run on the same output — also one with [`Resume::Fresh`] — is refused
//! ([`RunnerError::Locked`], naming the holder) before it reads or writes anything.
//!
//! **Resume.** The checkpoint records the rows done, the partial file's length and the
//! CRC-32 of those bytes. A resume ([`Resume::Continue`]) refuses a checkpoint of other
//! inputs (its fingerprint) and a partial file that is shorter or whose first bytes do not
//! match the checksum ([`RunnerError::PartialChanged`]: a resume never continues from rows
//! it cannot verify; `Fresh` starts over), cuts the partial file back to the checkpoint (a
//! torn block after it), reads those rows back through the typed reader
//! ([`TableRow::parse_csv`]) into the sinks (so summaries, heat maps and a Parquet output
//! see every row) and continues from the checkpoint's row count: the finished file has
//! exactly the bytes of an uninterrupted run.
//!
//! **Every stop is recoverable.** The steps are ordered so that a run killed at any of them
//! ([`super::fault::Step`]) leaves a state that a resume or a plain rerun accepts and
//! finishes with the uninterrupted output:
//!
//! | killed | left | `Continue` | `New` |
//! |---|---|---|---|
//! | before the first checkpoint | a partial file, no checkpoint | starts at row 0 | starts over |
//! | after a checkpoint | checkpoint, partial file (maybe a torn block after it) | continues | refused: interrupted |
//! | CSV: after the final rename | checkpoint of every row, the output (its length and CRC match), no partial | finishes (replays the output into the sinks) | starts over |
//! | Parquet: after the output's rename | checkpoint of every row, partial file, output | rewrites the output | refused: interrupted |
//! | Parquet: after the checkpoint's removal | a partial file, the output | starts at row 0 | starts over |
//!
//! Temporary files `.NAME.tmpPID` of killed processes are removed when a run starts.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Read, Seek, Write};
use std::path::Path;

use super::checkpoint::{Checkpoint, RunFiles};
use super::fault::{Faults, Step};
use super::lock::Lock;
use super::sink::{csv_block, csv_header, Sink};
use super::table::{ParseError, TableRow};
use super::{run_range, Finished, Progress, RunnerError};
use crate::files::output::{self, OutputFile, Target};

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
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileOptions {
    /// Points per block: each block is evaluated in parallel, then written and checkpointed.
    pub block: u64,
    pub resume: Resume,
    /// Stop (as if interrupted) once this many rows are written; for testing resume.
    pub stop_after_rows: Option<u64>,
    /// Who runs, written into the lock file after `pid PID; ` and shown to a second run that
    /// is refused (e.g. the start time and the command line).
    pub holder: String,
    /// Fail with [`RunnerError::Injected`] at this write-path step (1 = the first), leaving
    /// the files as a kill there would; for testing that every stop is recoverable.
    pub fail_at_step: Option<u64>,
}

impl Default for FileOptions {
    fn default() -> Self {
        FileOptions { block: 2048, resume: Resume::New, stop_after_rows: None, holder: String::new(), fail_at_step: None }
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

/// The partial CSV file: written, fsynced and checkpointed block by block.
struct Store<'a> {
    file: File,
    files: &'a RunFiles,
    fingerprint: &'a str,
    bytes: u64,
    crc: crc32fast::Hasher,
    buf: String,
    faults: &'a Faults,
}

impl<R: TableRow> Sink<R> for Store<'_> {
    fn write_block(&mut self, first: u64, rows: &[R]) -> Result<(), RunnerError> {
        self.buf.clear();
        csv_block(rows, &mut self.buf);
        let path = &self.files.partial;
        if let Err(e) = self.faults.fails(Step::WriteRows) {
            // a torn block: half of it written
            let _ = self.file.write_all(&self.buf.as_bytes()[..self.buf.len() / 2]);
            return Err(e);
        }
        self.file.write_all(self.buf.as_bytes()).map_err(|e| RunnerError::io("write", path, e))?;
        self.faults.fails(Step::SyncRows)?;
        self.file.sync_data().map_err(|e| RunnerError::io("fsync", path, e))?;
        self.bytes += self.buf.len() as u64;
        self.crc.update(self.buf.as_bytes());
        let c = Checkpoint { fingerprint: self.fingerprint.to_string(), rows: first + rows.len() as u64, bytes: self.bytes, crc32: self.crc.clone().finalize() };
        c.write(&self.files.checkpoint, self.faults)
    }
}

/// A sink whose `finish` waits: the Parquet output is finished after the partial file's
/// last checkpoint, as its own step.
struct Later<S>(S);

impl<R, S: Sink<R>> Sink<R> for Later<S> {
    fn write_block(&mut self, first: u64, rows: &[R]) -> Result<(), RunnerError> {
        self.0.write_block(first, rows)
    }
}

/// The length and CRC-32 of the first `bytes` bytes of `path` (fewer if it is shorter).
fn checksum(path: &Path, bytes: u64) -> std::io::Result<(u64, crc32fast::Hasher)> {
    let mut f = File::open(path)?.take(bytes);
    let mut h = crc32fast::Hasher::new();
    let mut buf = vec![0u8; 1 << 16];
    let mut n = 0u64;
    loop {
        let k = f.read(&mut buf)?;
        if k == 0 {
            return Ok((n, h));
        }
        h.update(&buf[..k]);
        n += k as u64;
    }
}

/// Check that the first `c.bytes` bytes of `path` are the ones the checkpoint recorded;
/// their running checksum, to continue.
fn verify(path: &Path, c: &Checkpoint) -> Result<crc32fast::Hasher, RunnerError> {
    let (n, h) = checksum(path, c.bytes).map_err(|e| RunnerError::Partial { path: path.to_path_buf(), source: e })?;
    let found = h.clone().finalize();
    if n != c.bytes || found != c.crc32 {
        return Err(RunnerError::PartialChanged { path: path.to_path_buf(), bytes: n, expected_bytes: c.bytes, crc32: found, expected_crc32: c.crc32 });
    }
    Ok(h)
}

/// Whether `out` is the complete output of the run the checkpoint `c` recorded: every row,
/// and the very bytes (length and CRC-32) of the partial file that was renamed to it.
fn completed(c: &Checkpoint, files: &RunFiles, fingerprint: &str, rows: u64, format: Format) -> bool {
    format == Format::Csv
        && c.fingerprint == fingerprint
        && c.rows == rows
        && !files.partial.exists()
        && std::fs::metadata(&files.out).is_ok_and(|m| m.is_file() && m.len() == c.bytes)
        && checksum(&files.out, c.bytes).is_ok_and(|(n, h)| n == c.bytes && h.finalize() == c.crc32)
}

/// Open the partial file of an interrupted run at its checkpoint (verified, and cut back to
/// it).
fn reopen(files: &RunFiles, c: &Checkpoint, faults: &Faults) -> Result<(File, crc32fast::Hasher), RunnerError> {
    let crc = verify(&files.partial, c)?;
    let mut f = OpenOptions::new().read(true).write(true).open(&files.partial).map_err(|e| RunnerError::Partial { path: files.partial.clone(), source: e })?;
    faults.fails(Step::TruncatePartial)?;
    f.set_len(c.bytes).map_err(|e| RunnerError::io("truncate", &files.partial, e))?;
    f.seek(std::io::SeekFrom::End(0)).map_err(|e| RunnerError::io("seek in", &files.partial, e))?;
    Ok((f, crc))
}

/// Hand the rows of the CSV file `path` (its first `c.bytes` bytes: the header and `c.rows`
/// rows) to `sink`, `block` rows at a time.
fn replay<R: TableRow, S: Sink<R> + ?Sized>(path: &Path, layout: &R::Layout, c: &Checkpoint, block: u64, sink: &mut S) -> Result<(), RunnerError> {
    let f = File::open(path).map_err(|e| RunnerError::io("read", path, e))?;
    let mut lines = BufReader::new(f.take(c.bytes)).lines();
    let header = lines.next().transpose().map_err(|e| RunnerError::io("read", path, e))?.unwrap_or_default();
    let want = R::columns(layout).join(",");
    if header != want {
        return Err(RunnerError::PartialRow { path: path.to_path_buf(), line: 1, source: ParseError::Header { found: header, expected: want } });
    }
    let mut rows = Vec::with_capacity(block.min(c.rows) as usize);
    let mut first = 0u64;
    for (line_no, line) in (2u64..).zip(lines) {
        let line = line.map_err(|e| RunnerError::io("read", path, e))?;
        rows.push(R::parse_csv(layout, &line).map_err(|source| RunnerError::PartialRow { path: path.to_path_buf(), line: line_no, source })?);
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
        return Err(RunnerError::Partial { path: path.to_path_buf(), source: e });
    }
    Ok(())
}

/// How a run starts, from what an earlier run left.
enum Start {
    /// From row 0, with a new partial file.
    New,
    /// From the checkpoint.
    Continue(Checkpoint),
    /// The earlier run was complete but for removing its checkpoint.
    Done(Checkpoint),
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
    let real = match output::target(job.out)? {
        Target::Stream(p) => return run_to_stream(job, &p, format, eval, sink, progress, options),
        Target::File(p) => p,
    };
    let files = RunFiles::for_output(&real);
    let _lock = Lock::acquire(&files.lock, job.out, &options.holder)?;
    output::clean_stale_temporaries(&files.out);
    output::clean_stale_temporaries(&files.checkpoint);
    let faults = Faults::new(options.fail_at_step);

    let start = if files.checkpoint.exists() {
        let read = || Checkpoint::read(&files.checkpoint).map_err(|source| RunnerError::Checkpoint { path: files.checkpoint.clone(), source });
        match options.resume {
            Resume::Fresh => Start::New,
            Resume::New => match read() {
                Ok(c) if completed(&c, &files, job.fingerprint, job.rows, format) => Start::New,
                _ => return Err(RunnerError::Interrupted { checkpoint: files.checkpoint.clone(), out: files.out.clone() }),
            },
            Resume::Continue => {
                let c = read()?;
                if c.fingerprint != job.fingerprint {
                    return Err(RunnerError::DifferentRun { checkpoint: files.checkpoint.clone() });
                }
                if completed(&c, &files, job.fingerprint, job.rows, format) {
                    Start::Done(c)
                } else {
                    Start::Continue(c)
                }
            }
        }
    } else if options.resume == Resume::Continue && !files.partial.exists() {
        return Err(RunnerError::NothingToResume { checkpoint: files.checkpoint.clone(), out: files.out.clone() });
    } else {
        // a partial file without a checkpoint holds nothing checkpointed: start at row 0
        Start::New
    };

    if let Start::Done(c) = &start {
        // killed between the final rename and the checkpoint's removal: the output is verified
        replay::<R, _>(&files.out, job.layout, c, options.block, sink)?;
        progress.started(job.rows);
        progress.advanced(job.rows);
        sink.finish()?;
        progress.finished();
        remove_checkpoint(&files, &faults)?;
        return Ok(Finished::Complete);
    }

    let (resumed, file, bytes, crc) = match start {
        Start::Continue(c) => {
            let (f, crc) = reopen(&files, &c, &faults)?;
            let bytes = c.bytes;
            (Some(c), f, bytes, crc)
        }
        _ => {
            faults.fails(Step::CreatePartial)?;
            let mut f = File::create(&files.partial).map_err(|e| RunnerError::io("create", &files.partial, e))?;
            let head = csv_header::<R>(job.layout);
            f.write_all(head.as_bytes()).and_then(|_| f.sync_data()).map_err(|e| RunnerError::io("write", &files.partial, e))?;
            let mut crc = crc32fast::Hasher::new();
            crc.update(head.as_bytes());
            let c = Checkpoint { fingerprint: job.fingerprint.to_string(), rows: 0, bytes: head.len() as u64, crc32: crc.clone().finalize() };
            c.write(&files.checkpoint, &faults)?;
            (None, f, c.bytes, crc)
        }
    };

    #[cfg(feature = "parquet")]
    let mut parquet = match format {
        Format::Parquet => Some(super::parquet::ParquetSink::<R>::create(&files.out, job.layout)?),
        Format::Csv => None,
    };
    #[cfg(not(feature = "parquet"))]
    let mut parquet: Option<super::NoSink> = None;

    let done = match &resumed {
        Some(c) => {
            replay::<R, _>(&files.partial, job.layout, c, options.block, &mut (&mut parquet, &mut *sink))?;
            c.rows
        }
        None => 0,
    };
    progress.started(job.rows);
    if done > 0 {
        progress.advanced(done);
    }
    let mut store = Store { file, files: &files, fingerprint: job.fingerprint, bytes, crc, buf: String::new(), faults: &faults };
    let finished = run_range(done, job.rows, options.block, eval, &mut (&mut store, (Later(&mut parquet), &mut *sink)), progress, options.stop_after_rows)?;
    if finished != Finished::Complete {
        return Ok(finished);
    }
    drop(store);
    match format {
        Format::Parquet => {
            faults.fails(Step::FinishParquet)?;
            Sink::<R>::finish(&mut parquet)?;
            remove_checkpoint(&files, &faults)?;
            faults.fails(Step::RemovePartial)?;
            let _ = std::fs::remove_file(&files.partial);
        }
        Format::Csv => {
            faults.fails(Step::RenameOutput)?;
            output::rename_durably(&files.partial, &files.out)?;
            remove_checkpoint(&files, &faults)?;
        }
    }
    Ok(Finished::Complete)
}

/// The run is complete: remove its checkpoint.
fn remove_checkpoint(files: &RunFiles, faults: &Faults) -> Result<(), RunnerError> {
    faults.fails(Step::RemoveCheckpoint)?;
    let _ = std::fs::remove_file(&files.checkpoint);
    let _ = output::sync_dir(output::parent_dir(&files.checkpoint));
    Ok(())
}

/// The CSV rows written straight into a device or FIFO.
struct Stream {
    file: OutputFile,
    buf: String,
}

impl<R: TableRow> Sink<R> for Stream {
    fn write_block(&mut self, _first: u64, rows: &[R]) -> Result<(), RunnerError> {
        self.buf.clear();
        csv_block(rows, &mut self.buf);
        Ok(self.file.write_bytes(self.buf.as_bytes())?)
    }
}

/// A run into a character device or FIFO: the rows streamed straight into it, no partial
/// file, checkpoint or lock; not resumable.
fn run_to_stream<R, E, S, P>(job: &FileJob<R::Layout>, path: &Path, format: Format, eval: E, sink: &mut S, progress: &mut P, options: &FileOptions) -> Result<Finished, RunnerError>
where
    R: TableRow,
    E: Fn(u64) -> R + Sync + Send,
    S: Sink<R> + ?Sized,
    P: Progress + ?Sized,
{
    if options.resume == Resume::Continue {
        return Err(RunnerError::StreamResume { out: job.out.to_path_buf() });
    }
    #[cfg(feature = "parquet")]
    let mut parquet = match format {
        Format::Parquet => Some(super::parquet::ParquetSink::<R>::create(path, job.layout)?),
        Format::Csv => None,
    };
    #[cfg(not(feature = "parquet"))]
    let mut parquet: Option<super::NoSink> = None;
    let mut csv = match format {
        Format::Csv => {
            let mut file = OutputFile::create(path)?;
            file.write_bytes(csv_header::<R>(job.layout).as_bytes())?;
            Some(Stream { file, buf: String::new() })
        }
        Format::Parquet => None,
    };
    progress.started(job.rows);
    let finished = run_range(0, job.rows, options.block, eval, &mut (&mut csv, (&mut parquet, &mut *sink)), progress, options.stop_after_rows)?;
    if let Some(s) = csv {
        s.file.commit()?;
    }
    Ok(finished)
}
