//! The command-line side of the library's ensemble runner (`glidefish::ensemble::runner`)
//! for `newton-region` and `basin`: the run flags, the progress bar on a terminal, and the
//! runner's errors in the words of the flags.

use std::io::IsTerminal;
use std::path::PathBuf;

use glidefish::ensemble::runner::file::{FileOptions, Resume};
use glidefish::ensemble::runner::{Progress, Ran, RunnerError};
use indicatif::{ProgressBar, ProgressStyle};

use crate::error::{CliError, CliResult};

/// Run settings from the command line.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Output file (.csv, or .parquet with the `parquet` feature).
    #[arg(long)]
    pub out: PathBuf,
    /// Continue an interrupted run of the same output.
    #[arg(long)]
    pub resume: bool,
    /// Discard an interrupted run of the same output and start over.
    #[arg(long, conflicts_with = "resume")]
    pub fresh: bool,
    /// Points per block (each block is computed in parallel, then written and checkpointed).
    #[arg(long, default_value_t = 2048)]
    pub block: u64,
    /// Stop (as if interrupted) once this many rows are written; for testing resume.
    #[arg(long, hide = true)]
    pub stop_after_rows: Option<u64>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

impl RunArgs {
    /// The runner's options; the output path is checked first.
    pub fn options(&self) -> CliResult<FileOptions> {
        crate::render::check_output_path(&self.out)?;
        let resume = match (self.resume, self.fresh) {
            (true, _) => Resume::Continue,
            (false, true) => Resume::Fresh,
            (false, false) => Resume::New,
        };
        Ok(FileOptions { block: self.block, resume, stop_after_rows: self.stop_after_rows })
    }
}

/// The progress bar: shown on a terminal unless `--quiet`.
pub struct Bar {
    bar: ProgressBar,
    what: &'static str,
    quiet: bool,
}

impl Bar {
    pub fn new(what: &'static str, quiet: bool) -> Self {
        Bar { bar: ProgressBar::hidden(), what, quiet }
    }
}

impl Progress for Bar {
    fn started(&mut self, total: u64) {
        if self.quiet || !std::io::stderr().is_terminal() {
            return;
        }
        let b = ProgressBar::new(total);
        b.set_style(
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({per_sec}, ETA {eta})")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        b.set_message(self.what.to_string());
        self.bar = b;
    }
    fn advanced(&mut self, done: u64) {
        self.bar.set_position(done);
    }
    fn finished(&mut self) {
        self.bar.finish_and_clear();
    }
}

/// The runner's error in the words of the command line.
pub fn runner_error(e: RunnerError) -> CliError {
    match e {
        RunnerError::ZeroBlock => CliError::bad("--block: must be at least 1"),
        RunnerError::Interrupted { checkpoint, out } => CliError::bad(format!(
            "{} holds an interrupted run of {}: pass --resume to continue it or --fresh to start over",
            checkpoint.display(),
            out.display()
        )),
        RunnerError::NothingToResume { checkpoint, out } => CliError::bad(format!("--resume: no interrupted run of {} (no {})", out.display(), checkpoint.display())),
        RunnerError::DifferentRun { checkpoint } => CliError::bad(format!(
            "--resume: the checkpoint {} belongs to a different run (its inputs differ from this command's); use --fresh to start over",
            checkpoint.display()
        )),
        e @ (RunnerError::Checkpoint { .. } | RunnerError::Partial { .. } | RunnerError::PartialRow { .. }) => CliError::bad(format!("--resume: {e}; use --fresh")),
        e => CliError::failed(e.to_string()),
    }
}

/// The end of a run: on a stop, the bar left as it is and exit 1 (resumable); when complete,
/// `done` (summary and figure), then the line naming the output.
pub fn report<T>(ran: Result<Ran<T>, RunnerError>, bar: Bar, a: &RunArgs, rows: u64, done: impl FnOnce(T) -> CliResult) -> CliResult {
    match ran.map_err(runner_error)? {
        Ran::Complete(t) => {
            done(t)?;
            if !a.quiet {
                eprintln!("wrote {} ({rows} rows)", a.out.display());
            }
            Ok(())
        }
        Ran::Stopped { rows: written } => {
            bar.bar.abandon();
            Err(CliError::failed(format!("stopped after {written} of {rows} rows as requested; continue with --resume")))
        }
    }
}
