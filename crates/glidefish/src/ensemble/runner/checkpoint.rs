//! The files of a run with output `DIR/NAME` and its checkpoint record.
//!
//! - `DIR/.NAME.partial` — the rows written so far (CSV, header first);
//! - `DIR/.NAME.ckpt` — `{"fingerprint": …, "rows": …, "bytes": …, "crc32": …}` after the
//!   last complete block: the rows done, the length of the partial file holding them, and
//!   the CRC-32 of those bytes. Written atomically (a temporary sibling, fsynced, renamed,
//!   the directory fsynced) after the rows are fsynced;
//! - `DIR/.NAME.lock` — the exclusive lock of the run ([`super::lock`]), naming its holder.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::fault::{Faults, Step};
use super::RunnerError;
use crate::files::{input, output};

/// The paths of a run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunFiles {
    /// The final output.
    pub out: PathBuf,
    /// The rows written so far (CSV).
    pub partial: PathBuf,
    /// The checkpoint record.
    pub checkpoint: PathBuf,
    /// The lock held while the run writes.
    pub lock: PathBuf,
}

/// `DIR/.NAME.SUFFIX` for `DIR/NAME`.
pub fn sibling(out: &Path, suffix: &str) -> PathBuf {
    let name = out.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    output::parent_dir(out).join(format!(".{name}.{suffix}"))
}

impl RunFiles {
    pub fn for_output(out: &Path) -> Self {
        RunFiles { out: out.to_path_buf(), partial: sibling(out, "partial"), checkpoint: sibling(out, "ckpt"), lock: sibling(out, "lock") }
    }
}

/// What the checkpoint records: the run's identity, and how much of the partial file is
/// complete.
#[derive(Debug, Clone, PartialEq, Eq, serde::Deserialize)]
pub struct Checkpoint {
    /// Every input that determines the rows, as text.
    pub fingerprint: String,
    /// Rows complete.
    pub rows: u64,
    /// Bytes of the partial file holding the header and those rows.
    pub bytes: u64,
    /// CRC-32 (IEEE) of those bytes.
    pub crc32: u32,
}

/// A checkpoint that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("{0}")]
    Read(#[from] input::InputError),
    #[error("damaged ({0})")]
    Damaged(#[from] serde_json::Error),
}

impl Checkpoint {
    /// The record as written: one JSON line.
    pub fn to_json(&self) -> String {
        format!(
            "{{\"fingerprint\": {}, \"rows\": {}, \"bytes\": {}, \"crc32\": {}}}\n",
            serde_json::to_string(&self.fingerprint).unwrap_or_default(),
            self.rows,
            self.bytes,
            self.crc32
        )
    }

    /// Write atomically: a temporary sibling `.NAME.tmpPID`, fsynced, then renamed over
    /// `path` and the directory fsynced. A fault injected at the rename leaves the temporary
    /// file, as a kill would.
    pub fn write(&self, path: &Path, faults: &Faults) -> Result<(), RunnerError> {
        faults.fails(Step::WriteCheckpoint)?;
        let tmp = output::temp_sibling(path, None);
        let io = |e| RunnerError::io("write", path, e);
        let mut f = std::fs::File::create(&tmp).map_err(io)?;
        f.write_all(self.to_json().as_bytes()).and_then(|_| f.sync_all()).map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            io(e)
        })?;
        drop(f);
        faults.fails(Step::RenameCheckpoint)?;
        output::rename_durably(&tmp, path).map_err(RunnerError::Output)
    }

    pub fn read(path: &Path) -> Result<Self, CheckpointError> {
        let text = input::read_text(path)?;
        Ok(serde_json::from_str(&text)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_checkpoint_reads_back_and_sits_beside_the_output() {
        let f = RunFiles::for_output(Path::new("out/b.csv"));
        assert_eq!(f.partial, Path::new("out/.b.csv.partial"));
        assert_eq!(f.lock, Path::new("out/.b.csv.lock"));
        assert_eq!(RunFiles::for_output(Path::new("b.csv")).checkpoint, Path::new("./.b.csv.ckpt"));
        let c = Checkpoint { fingerprint: "basin v1; \"quoted\"".into(), rows: 7, bytes: 123, crc32: 4_000_000_000 };
        assert_eq!(c.to_json(), "{\"fingerprint\": \"basin v1; \\\"quoted\\\"\", \"rows\": 7, \"bytes\": 123, \"crc32\": 4000000000}\n");
        let d = std::env::temp_dir().join(format!("glidefish-ckpt-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join(".x.csv.ckpt");
        c.write(&p, &Faults::default()).unwrap();
        assert_eq!(Checkpoint::read(&p).unwrap(), c);
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1, "no temporary file left");
        std::fs::write(&p, "{\"rows\": 1}").unwrap();
        assert!(matches!(Checkpoint::read(&p), Err(CheckpointError::Damaged(_))));
        std::fs::remove_dir_all(&d).unwrap();
    }
}
