//! Reading data files ([`glidefish::datafile`]): the CLI reads the file and the library parses
//! its text. A missing or unreadable file, and a file the library rejects, are bad input
//! (exit 2), naming the file (and line).

use std::path::Path;

use glidefish::datafile::DataFile;

use crate::error::{CliError, CliResult};

/// Read and parse the data file at `path` (named in messages as given).
pub fn read(path: &Path) -> CliResult<DataFile> {
    let text = std::fs::read_to_string(path).map_err(|e| CliError::bad(format!("cannot read {}: {e}", path.display())))?;
    Ok(DataFile::parse(&text, &path.display().to_string())?)
}
