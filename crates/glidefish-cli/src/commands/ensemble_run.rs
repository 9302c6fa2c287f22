//! The command-line side of the library's ensemble runner (`glidefish::ensemble::runner`)
//! for `newton-region` and `basin`: the run flags, the progress bar on a terminal, and the
//! runner's errors in the words of the flags.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use glidefish::ensemble::runner::file::{FileOptions, Resume};
use glidefish::ensemble::runner::{Progress, Ran, RunnerError};
use indicatif::{ProgressBar, ProgressStyle};

use crate::error::{CliError, CliResult};

/// Run settings from the command line.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Output file (.csv, or .parquet with the `parquet` feature), written as .NAME.partial
    /// beside it and renamed when complete; a symbolic link is followed to its target. A
    /// character device or FIFO (/dev/null, a named pipe), or `-` for standard output, gets
    /// the CSV rows streamed straight in (no checkpoint, no --resume). One run at a time per
    /// output: a second one is refused while the first holds .NAME.lock.
    #[arg(long, value_parser = crate::render::paths::table_arg)]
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
    /// Stop (as if interrupted) once this many rows are written; for testing resume, e.g. 100.
    #[arg(long, hide = true)]
    pub stop_after_rows: Option<u64>,
    /// Fail at this step of the write path (1 = the first), leaving the files as a kill
    /// there would; for testing that every stop can be resumed or rerun, e.g. 3.
    #[arg(long, hide = true)]
    pub fail_at_step: Option<u64>,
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
        Ok(FileOptions { block: self.block, resume, stop_after_rows: self.stop_after_rows, holder: holder(), fail_at_step: self.fail_at_step })
    }

    /// The path the runner writes: `-` is standard output (`/dev/stdout`).
    pub fn out_path(&self) -> &Path {
        if crate::render::output::is_stdout(&self.out) {
            Path::new("/dev/stdout")
        } else {
            &self.out
        }
    }
}

/// Who runs, for the lock file: the start time (UTC) and the command line.
fn holder() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
    let command: Vec<String> = std::env::args().collect();
    format!("started {}; command: {}", utc(secs), command.join(" "))
}

/// Seconds since 1970 as `YYYY-MM-DD HH:MM:SS UTC` (the proleptic Gregorian calendar; days
/// to a civil date after H. Hinnant's `civil_from_days`).
fn utc(secs: u64) -> String {
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02} UTC", rem / 3600, rem / 60 % 60, rem % 60)
}

/// The progress bar: shown on a terminal unless `--quiet`; it moves as points finish.
pub struct Bar {
    bar: ProgressBar,
    what: &'static str,
    quiet: bool,
    /// The bar's position set from the worker threads, as points finish.
    tick: Option<Box<dyn Fn(u64) + Sync + Send>>,
}

impl Bar {
    pub fn new(what: &'static str, quiet: bool) -> Self {
        Bar { bar: ProgressBar::hidden(), what, quiet, tick: None }
    }
}

/// The bar's style: "5,090 points/s" (whole points per second with thousands separators).
pub fn points_style(template: &str) -> ProgressStyle {
    rate_style(template, "points")
}

/// The bar's style with the rate in `items` per second ("12 runs/s").
pub fn rate_style(template: &str, items: &'static str) -> ProgressStyle {
    ProgressStyle::with_template(template)
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .with_key("rate", move |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
            let _ = w.write_str(&rate_text_of(s.per_sec(), items));
        })
        .progress_chars("=> ")
}

/// A rate of items per second for people: whole items with thousands separators.
fn rate_text_of(per_sec: f64, items: &str) -> String {
    let r = if per_sec.is_finite() { per_sec.max(0.0).round() as u64 } else { 0 };
    format!("{} {items}/s", glidefish::units::range::thousands(r))
}

/// Move `bar` to `done` unless it is already past: positions from several threads arrive out
/// of order, and a bar only moves forward.
fn forward(bar: &ProgressBar, done: u64) {
    if done > bar.position() {
        bar.set_position(done);
    }
}

/// The progress bar of a sweep (`glidefish::equilibrium::sweep::SweepProgress`): one bar per
/// stage ("solving points", "tracing tail-angle branches", "simulating doubtful points"),
/// moving as the worker threads finish items; on a terminal unless `--quiet`.
pub struct SweepBar {
    bar: std::sync::RwLock<Option<ProgressBar>>,
    shown: bool,
}

impl SweepBar {
    pub fn new(quiet: bool) -> Self {
        SweepBar { bar: std::sync::RwLock::new(None), shown: !quiet && std::io::stderr().is_terminal() }
    }
}

impl glidefish::equilibrium::sweep::SweepProgress for SweepBar {
    fn stage(&self, stage: glidefish::equilibrium::sweep::Stage, total: u64) {
        if !self.shown {
            return;
        }
        use glidefish::equilibrium::sweep::Stage;
        let items = match stage {
            Stage::Continuation => "points",
            Stage::Branches => "lines",
            Stage::Simulation { .. } => "runs",
        };
        let b = ProgressBar::new(total);
        b.set_style(rate_style("{msg} [{bar:40}] {human_pos}/{human_len} ({rate}, ETA {eta})", items));
        b.set_message(stage.describe());
        if let Ok(mut slot) = self.bar.write() {
            if let Some(old) = slot.replace(b) {
                old.finish_and_clear();
            }
        }
    }
    fn done(&self, done: u64) {
        if let Ok(slot) = self.bar.read() {
            if let Some(b) = slot.as_ref() {
                forward(b, done);
            }
        }
    }
}

impl Drop for SweepBar {
    fn drop(&mut self) {
        if let Ok(mut slot) = self.bar.write() {
            if let Some(b) = slot.take() {
                b.finish_and_clear();
            }
        }
    }
}

impl Progress for Bar {
    fn started(&mut self, total: u64) {
        if self.quiet || !std::io::stderr().is_terminal() {
            return;
        }
        let b = ProgressBar::new(total);
        b.set_style(points_style("{msg} [{bar:40}] {human_pos}/{human_len} ({rate}, ETA {eta})"));
        b.set_message(self.what.to_string());
        let shared = b.clone();
        self.tick = Some(Box::new(move |done| forward(&shared, done)));
        self.bar = b;
    }
    fn advanced(&mut self, done: u64) {
        forward(&self.bar, done);
    }
    fn finished(&mut self) {
        self.bar.finish_and_clear();
    }
    fn per_point(&self) -> Option<&(dyn Fn(u64) + Sync)> {
        self.tick.as_deref().map(|f| f as &(dyn Fn(u64) + Sync))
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
        e @ (RunnerError::Checkpoint { .. } | RunnerError::Partial { .. } | RunnerError::PartialChanged { .. } | RunnerError::PartialRow { .. }) => {
            CliError::bad(format!("--resume: {e}; use --fresh"))
        }
        RunnerError::Locked { out, lock, holder } => CliError::bad(format!(
            "--out {}: another run is writing it ({holder}; it holds {}): wait for it to finish, or choose another --out",
            out.display(),
            lock.display()
        )),
        e @ RunnerError::StreamResume { .. } => CliError::bad(format!("--resume: {e}")),
        RunnerError::Output(e) => crate::render::output::output_error(e),
        e @ RunnerError::Spec(_) => CliError::bad(e.to_string()),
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

#[cfg(test)]
mod tests {
    #[test]
    fn rates_are_whole_points_per_second() {
        assert_eq!(super::rate_text_of(5_090.0848, "points"), "5,090 points/s");
        assert_eq!(super::rate_text_of(0.4, "runs"), "0 runs/s");
        assert_eq!(super::rate_text_of(f64::NAN, "points"), "0 points/s");
    }
}
