//! The ensemble runner: every point of a [`Sampling`](super::Sampling) evaluated into a typed
//! row, block by block (each block in parallel with rayon), the rows handed in index order to
//! a [`Sink`], progress reported through a [`Progress`].
//!
//! - [`run`] evaluates in memory (no files): sinks such as [`MemorySink`] or a tally.
//! - [`file::run_to_file`] adds the durable output of the command line: the rows streamed to
//!   a partial CSV file, a checkpoint after every block, resume after an interruption, and
//!   the final CSV (or Parquet, feature `parquet`) file appearing only when complete.
//!
//! Rows are a pure function of their index, so the output does not depend on the number of
//! threads, on the block size, or on how often the run was interrupted and resumed.
//!
//! The pure parts (block planning [`plan`], row formatting and parsing [`table`]) are apart
//! from the file I/O ([`checkpoint`], [`file`], [`lock`], [`sink`]'s file sinks, [`parquet`],
//! all writing through [`crate::files::output`]); [`fault`] injects failures into the write
//! path for the tests.

pub mod checkpoint;
pub mod fault;
pub mod file;
pub mod lock;
#[cfg(feature = "parquet")]
pub mod parquet;
pub mod plan;
pub mod sink;
pub mod table;

use std::path::PathBuf;

pub use sink::{CsvSink, MemorySink, NoSink, Sink};
pub use table::{ParseError, TableRow};

/// Progress of a run, for a progress bar. The library calls it; it never prints.
pub trait Progress {
    /// The run has `total` rows.
    fn started(&mut self, total: u64);
    /// `done` rows are complete (written, and checkpointed when there is a checkpoint);
    /// also called once after [`started`](Self::started) when a resumed run starts past 0.
    fn advanced(&mut self, done: u64);
    /// Every row is done. Not called when a run stops early ([`Finished::Stopped`]).
    fn finished(&mut self);
    /// A counter the worker threads call as each point of a block finishes, with the number
    /// of points finished in the run so far (not yet written: [`advanced`](Self::advanced)
    /// says that), so that a bar moves point by point rather than once per block. `None`
    /// (the default): progress per block only.
    fn per_point(&self) -> Option<&(dyn Fn(u64) + Sync)> {
        None
    }
}

/// No progress reporting.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn started(&mut self, _total: u64) {}
    fn advanced(&mut self, _done: u64) {}
    fn finished(&mut self) {}
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Finished {
    /// Every row was evaluated and handed to the sinks (and the output is at its final name).
    Complete,
    /// Stopped on request (`stop_after_rows`) after this many rows; resumable from its
    /// checkpoint.
    Stopped { rows: u64 },
}

/// How a study's file run ended, with its result when complete.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ran<T> {
    Complete(T),
    /// Stopped on request after this many rows; resumable.
    Stopped { rows: u64 },
}

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum RunnerError {
    /// Zero points per block.
    #[error("the block size must be at least 1")]
    ZeroBlock,
    /// A checkpoint of an interrupted run exists, and neither resume nor fresh was asked for.
    #[error("{} holds an interrupted run of {}", checkpoint.display(), out.display())]
    Interrupted { checkpoint: PathBuf, out: PathBuf },
    /// Resume was asked for but there is no checkpoint.
    #[error("no interrupted run of {} (no {})", out.display(), checkpoint.display())]
    NothingToResume { checkpoint: PathBuf, out: PathBuf },
    /// The checkpoint was written by a run with other inputs.
    #[error("the checkpoint {} belongs to a different run", checkpoint.display())]
    DifferentRun { checkpoint: PathBuf },
    /// The checkpoint cannot be read or parsed.
    #[error("checkpoint {}: {source}", path.display())]
    Checkpoint { path: PathBuf, source: checkpoint::CheckpointError },
    /// The partial results of the interrupted run cannot be opened or read.
    #[error("cannot continue from {}: {source}", path.display())]
    Partial { path: PathBuf, source: std::io::Error },
    /// The partial results are not what the checkpoint recorded (shorter, or other bytes).
    #[error(
        "cannot continue from {}: its first {expected_bytes} bytes are not those the checkpoint recorded ({bytes} bytes with CRC-32 {crc32:08x}, the checkpoint says {expected_bytes} bytes with CRC-32 {expected_crc32:08x})",
        path.display()
    )]
    PartialChanged { path: PathBuf, bytes: u64, expected_bytes: u64, crc32: u32, expected_crc32: u32 },
    /// Another run holds the lock of this output.
    #[error("{} is being written by another run ({holder}; lock {})", out.display(), lock.display())]
    Locked { out: PathBuf, lock: PathBuf, holder: String },
    /// Resume was asked for an output that is a device or FIFO (no checkpoint there).
    #[error("{}: a device or FIFO gets its rows streamed, with no checkpoint to resume from", out.display())]
    StreamResume { out: PathBuf },
    /// The output cannot be written.
    #[error(transparent)]
    Output(#[from] crate::files::output::OutputError),
    /// A fault injected for testing ([`file::FileOptions::fail_at_step`]).
    #[error("injected fault at write-path step {n} ({step:?})")]
    Injected { step: fault::Step, n: u64 },
    /// The map's own settings are outside their bounds (checked once, before any work).
    #[error("{0}")]
    Spec(#[from] crate::ensemble::SpecError),
    /// A row of the partial results does not parse.
    #[error("{}, line {line}: {source}", path.display())]
    PartialRow { path: PathBuf, line: u64, source: ParseError },
    /// Reading or writing a file failed.
    #[error("cannot {action} {}: {source}", path.display())]
    Io { action: &'static str, path: PathBuf, source: std::io::Error },
    /// Writing the Parquet output failed.
    #[cfg(feature = "parquet")]
    #[error(transparent)]
    Parquet(#[from] parquet::ParquetFileError),
    /// Parquet output was asked for, but the library was built without the `parquet` feature.
    #[cfg(not(feature = "parquet"))]
    #[error("{}: Parquet output needs the `parquet` feature", out.display())]
    ParquetUnavailable { out: PathBuf },
    /// A caller's sink failed.
    #[error("{0}")]
    Sink(Box<dyn std::error::Error + Send + Sync>),
}

impl RunnerError {
    pub(crate) fn io(action: &'static str, path: &std::path::Path, source: std::io::Error) -> Self {
        RunnerError::Io { action, path: path.to_path_buf(), source }
    }
}

/// Evaluate rows `start..total` in blocks of `block` points (each block in parallel), handing
/// each block's rows in index order to `sink` and reporting to `progress`; stop early once
/// `stop_after` rows are done (if given and less than `total`).
pub fn run_range<R, E, S, P>(start: u64, total: u64, block: u64, eval: E, sink: &mut S, progress: &mut P, stop_after: Option<u64>) -> Result<Finished, RunnerError>
where
    R: Send,
    E: Fn(u64) -> R + Sync + Send,
    S: Sink<R> + ?Sized,
    P: Progress + ?Sized,
{
    if block == 0 {
        return Err(RunnerError::ZeroBlock);
    }
    for range in plan::blocks(start, total, block) {
        let end = range.end;
        let rows = match progress.per_point() {
            Some(tick) => {
                let done = std::sync::atomic::AtomicU64::new(range.start);
                super::map_range(range.clone(), |i| {
                    let r = eval(i);
                    tick(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1);
                    r
                })
            }
            None => super::map_range(range.clone(), &eval),
        };
        sink.write_block(range.start, &rows)?;
        progress.advanced(end);
        if stop_after.is_some_and(|n| end >= n && end < total) {
            return Ok(Finished::Stopped { rows: end });
        }
    }
    sink.finish()?;
    progress.finished();
    Ok(Finished::Complete)
}

/// Evaluate every row `0..total` in blocks (in parallel) into `sink`, in index order.
pub fn run<R, E, S, P>(total: u64, block: u64, eval: E, sink: &mut S, progress: &mut P) -> Result<Finished, RunnerError>
where
    R: Send,
    E: Fn(u64) -> R + Sync + Send,
    S: Sink<R> + ?Sized,
    P: Progress + ?Sized,
{
    progress.started(total);
    run_range(0, total, block, eval, sink, progress, None)
}
