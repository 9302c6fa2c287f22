//! Rendering of results: CSV, tables, plots, and safe file writing.

pub mod csv;
pub mod plot;

use std::path::Path;

use crate::error::{CliError, CliResult};

/// Write a file so that it never exists half-written under its final name: write a
/// temporary sibling, then rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> CliResult {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().ok_or_else(|| CliError::bad(format!("{}: not a file name", path.display())))?;
    let tmp = dir.join(format!(".{}.tmp{}", name.to_string_lossy(), std::process::id()));
    std::fs::write(&tmp, bytes)
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            CliError::failed(format!("cannot write {}: {e}", path.display()))
        })
}
