//! The ensemble runner shared by `newton-region` and `basin` (and future sweeps):
//! data-parallel evaluation in blocks, rows streamed to disk in index order, a checkpoint
//! after every block, `--resume`, and a progress bar on a terminal.
//!
//! Files for an output `DIR/NAME`:
//! - `DIR/.NAME.partial` — the rows written so far (CSV); renamed to `DIR/NAME` when done;
//! - `DIR/.NAME.ckpt` — `{"fingerprint", "rows", "bytes"}` after the last complete block,
//!   written atomically (temporary file + rename) after the rows are flushed to disk.
//!
//! A run killed at any moment leaves at most one incomplete block after the checkpoint;
//! `--resume` truncates the partial file to the checkpoint's byte count and continues from
//! its row count, so the finished file has exactly the rows of an uninterrupted run. The
//! fingerprint (every input of the run) must match, or the resume is refused.

use std::fs::{File, OpenOptions};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use glidefish::ensemble::map_range;
use indicatif::{ProgressBar, ProgressStyle};

use crate::error::{CliError, CliResult};

/// What a run is: its identity, its size and its columns.
pub struct Job {
    /// Every input that determines the rows, as text.
    pub fingerprint: String,
    /// Number of rows.
    pub rows: u64,
    /// CSV header (column names with units).
    pub header: String,
}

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

fn sibling(out: &Path, suffix: &str) -> PathBuf {
    let dir = out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = out.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    dir.join(format!(".{name}.{suffix}"))
}

fn write_checkpoint(path: &Path, fingerprint: &str, rows: u64, bytes: u64) -> CliResult {
    let text = format!(
        "{{\"fingerprint\": {}, \"rows\": {rows}, \"bytes\": {bytes}}}\n",
        serde_json::to_string(fingerprint).unwrap_or_default()
    );
    crate::render::write_atomic(path, text.as_bytes())
}

fn read_checkpoint(path: &Path) -> CliResult<(String, u64, u64)> {
    let text = std::fs::read_to_string(path).map_err(|e| CliError::bad(format!("checkpoint {}: {e}", path.display())))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| CliError::bad(format!("checkpoint {} is damaged ({e}); use --fresh", path.display())))?;
    let fp = v["fingerprint"].as_str().unwrap_or_default().to_string();
    let rows = v["rows"].as_u64();
    let bytes = v["bytes"].as_u64();
    match (rows, bytes) {
        (Some(r), Some(b)) => Ok((fp, r, b)),
        _ => Err(CliError::bad(format!("checkpoint {} is damaged; use --fresh", path.display()))),
    }
}

/// How a run ended.
pub enum Finished {
    /// All rows written; the output is at its final name.
    Complete,
    /// Stopped on purpose (`--stop-after-rows`), resumable.
    Stopped { rows: u64 },
}

/// Run `eval` for every row index and stream the CSV lines it returns (without newline).
/// When every row is written, `finish` is given the complete results as CSV (the output
/// itself, or for Parquet output the CSV it is converted from, before conversion) — for
/// figures drawn from the results.
pub fn run<F, G>(job: &Job, a: &RunArgs, what: &str, eval: F, finish: G) -> CliResult<Finished>
where
    F: Fn(u64) -> String + Sync + Send,
    G: FnOnce(&Path) -> CliResult,
{
    crate::render::check_output_path(&a.out)?;
    let ext = a.out.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    if a.block == 0 {
        return Err(CliError::bad("--block: must be at least 1"));
    }
    let partial = sibling(&a.out, "partial");
    let ckpt = sibling(&a.out, "ckpt");
    let (mut done, mut file) = if ckpt.exists() && !a.fresh {
        if !a.resume {
            return Err(CliError::bad(format!(
                "{} holds an interrupted run of {}: pass --resume to continue it or --fresh to start over",
                ckpt.display(),
                a.out.display()
            )));
        }
        let (fp, rows, bytes) = read_checkpoint(&ckpt)?;
        if fp != job.fingerprint {
            return Err(CliError::bad(format!(
                "--resume: the checkpoint {} belongs to a different run (its inputs differ from this command's); use --fresh to start over",
                ckpt.display()
            )));
        }
        let f = OpenOptions::new()
            .write(true)
            .open(&partial)
            .map_err(|e| CliError::bad(format!("--resume: cannot open {}: {e}; use --fresh", partial.display())))?;
        f.set_len(bytes).map_err(|e| CliError::failed(format!("cannot truncate {}: {e}", partial.display())))?;
        let mut f = f;
        use std::io::Seek;
        f.seek(std::io::SeekFrom::End(0)).map_err(|e| CliError::failed(e.to_string()))?;
        (rows, f)
    } else {
        if a.resume {
            return Err(CliError::bad(format!("--resume: no interrupted run of {} (no {})", a.out.display(), ckpt.display())));
        }
        let mut f = File::create(&partial).map_err(|e| CliError::failed(format!("cannot create {}: {e}", partial.display())))?;
        let head = format!("{}\n", job.header);
        f.write_all(head.as_bytes()).and_then(|_| f.sync_data()).map_err(|e| CliError::failed(e.to_string()))?;
        write_checkpoint(&ckpt, &job.fingerprint, 0, head.len() as u64)?;
        (0, f)
    };
    let mut bytes = file.metadata().map(|m| m.len()).unwrap_or(0);

    let bar = if a.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(job.rows);
        b.set_style(
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({per_sec}, ETA {eta})")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        b.set_message(what.to_string());
        b
    };
    bar.set_position(done);
    while done < job.rows {
        let end = (done + a.block).min(job.rows);
        let lines = map_range(done..end, &eval);
        let mut buf = String::with_capacity(lines.iter().map(|l| l.len() + 1).sum());
        for l in &lines {
            buf.push_str(l);
            buf.push('\n');
        }
        file.write_all(buf.as_bytes())
            .and_then(|_| file.sync_data())
            .map_err(|e| CliError::failed(format!("cannot write {}: {e}", partial.display())))?;
        bytes += buf.len() as u64;
        done = end;
        write_checkpoint(&ckpt, &job.fingerprint, done, bytes)?;
        bar.set_position(done);
        if let Some(n) = a.stop_after_rows {
            if done >= n && done < job.rows {
                bar.abandon();
                return Ok(Finished::Stopped { rows: done });
            }
        }
    }
    bar.finish_and_clear();
    drop(file);
    if ext == "parquet" {
        finish(&partial)?;
        finish_parquet(&partial, &a.out)?;
        let _ = std::fs::remove_file(&partial);
    } else {
        std::fs::rename(&partial, &a.out).map_err(|e| CliError::failed(format!("cannot rename {} to {}: {e}", partial.display(), a.out.display())))?;
        finish(&a.out)?;
    }
    let _ = std::fs::remove_file(&ckpt);
    Ok(Finished::Complete)
}

#[cfg(feature = "parquet")]
fn finish_parquet(partial: &Path, out: &Path) -> CliResult {
    crate::render::parquet::csv_to_parquet(partial, out).map_err(CliError::failed)
}

#[cfg(not(feature = "parquet"))]
fn finish_parquet(_partial: &Path, _out: &Path) -> CliResult {
    Err(CliError::bad("Parquet output needs the `parquet` feature"))
}
