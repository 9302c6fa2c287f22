//! The files of a run with output `DIR/NAME` and its checkpoint record.
//!
//! - `DIR/.NAME.partial` — the rows written so far (CSV, header first);
//! - `DIR/.NAME.ckpt` — `{"fingerprint": …, "rows": …, "bytes": …}` after the last complete
//!   block, written atomically (temporary file + rename) after the rows are flushed to disk.

use std::path::{Path, PathBuf};

/// The paths of a run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunFiles {
    /// The final output.
    pub out: PathBuf,
    /// The rows written so far (CSV).
    pub partial: PathBuf,
    /// The checkpoint record.
    pub checkpoint: PathBuf,
}

/// `DIR/.NAME.SUFFIX` for `DIR/NAME`.
pub fn sibling(out: &Path, suffix: &str) -> PathBuf {
    let dir = out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = out.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    dir.join(format!(".{name}.{suffix}"))
}

impl RunFiles {
    pub fn for_output(out: &Path) -> Self {
        RunFiles { out: out.to_path_buf(), partial: sibling(out, "partial"), checkpoint: sibling(out, "ckpt") }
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
}

/// A checkpoint that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("{0}")]
    Read(#[from] std::io::Error),
    #[error("damaged ({0})")]
    Damaged(#[from] serde_json::Error),
}

impl Checkpoint {
    /// The record as written: one JSON line.
    pub fn to_json(&self) -> String {
        format!(
            "{{\"fingerprint\": {}, \"rows\": {}, \"bytes\": {}}}\n",
            serde_json::to_string(&self.fingerprint).unwrap_or_default(),
            self.rows,
            self.bytes
        )
    }

    /// Write atomically: a temporary sibling, then a rename over `path`.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let tmp = sibling(path, &format!("tmp{}", std::process::id()));
        std::fs::write(&tmp, self.to_json().as_bytes()).and_then(|_| std::fs::rename(&tmp, path)).inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })
    }

    pub fn read(path: &Path) -> Result<Self, CheckpointError> {
        let text = std::fs::read_to_string(path)?;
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
        assert_eq!(RunFiles::for_output(Path::new("b.csv")).checkpoint, Path::new("./.b.csv.ckpt"));
        let c = Checkpoint { fingerprint: "basin v1; \"quoted\"".into(), rows: 7, bytes: 123 };
        assert_eq!(c.to_json(), "{\"fingerprint\": \"basin v1; \\\"quoted\\\"\", \"rows\": 7, \"bytes\": 123}\n");
        let d = std::env::temp_dir().join(format!("glidefish-ckpt-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join(".x.csv.ckpt");
        c.write(&p).unwrap();
        assert_eq!(Checkpoint::read(&p).unwrap(), c);
        std::fs::write(&p, "{\"rows\": 1}").unwrap();
        assert!(matches!(Checkpoint::read(&p), Err(CheckpointError::Damaged(_))));
        std::fs::remove_dir_all(&d).unwrap();
    }
}
