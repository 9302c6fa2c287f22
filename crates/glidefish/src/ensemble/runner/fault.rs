//! Fault injection for the runner's write path: a run told to fail at its `N`th write-path
//! step ([`FileOptions::fail_at_step`](super::file::FileOptions::fail_at_step)) stops there
//! with [`RunnerError::Injected`], leaving the files as a process killed at that moment
//! would (a torn block of rows, an unrenamed checkpoint, …). The tests kill a run at every
//! step and check that `--resume` or a plain rerun gives exactly the uninterrupted output.

use std::cell::Cell;

use super::RunnerError;

/// A step of the write path, in the order a run takes them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// Create the partial file and write its header.
    CreatePartial,
    /// Cut the partial file of a resumed run back to its checkpoint.
    TruncatePartial,
    /// Append a block of rows to the partial file (an injected fault here writes half of
    /// them: a torn block).
    WriteRows,
    /// Fsync the partial file.
    SyncRows,
    /// Write and fsync the checkpoint's temporary file.
    WriteCheckpoint,
    /// Rename the checkpoint into place (and fsync the directory).
    RenameCheckpoint,
    /// Write the Parquet output and rename it into place.
    FinishParquet,
    /// Rename the complete partial CSV file to the output.
    RenameOutput,
    /// Remove the checkpoint of the complete run.
    RemoveCheckpoint,
    /// Remove the partial CSV file after a Parquet output.
    RemovePartial,
}

/// Counts the steps of a run and fails the chosen one.
#[derive(Debug, Default)]
pub struct Faults {
    count: Cell<u64>,
    fail_at: Option<u64>,
}

impl Faults {
    pub fn new(fail_at: Option<u64>) -> Self {
        Faults { count: Cell::new(0), fail_at }
    }

    /// Whether the next step is the one to fail (counting it).
    pub fn fails(&self, step: Step) -> Result<(), RunnerError> {
        let n = self.count.get() + 1;
        self.count.set(n);
        if self.fail_at == Some(n) {
            return Err(RunnerError::Injected { step, n });
        }
        Ok(())
    }

    /// Steps taken so far.
    pub fn count(&self) -> u64 {
        self.count.get()
    }
}
