//! Reading data files ([`glidefish::datafile`]): the CLI reads the file (through the capped
//! reader [`glidefish::files::input`], at most 16 MiB) and the library parses its text. A
//! missing, unreadable or too large file, and a file the library rejects, are bad input
//! (exit 2), naming the file (and line).

use std::path::Path;

use glidefish::datafile::DataFile;

use crate::error::{CliError, CliResult};

/// Read and parse the data file at `path` (named in messages as given).
pub fn read(path: &Path) -> CliResult<DataFile> {
    let text = glidefish::files::input::read_text(path).map_err(|e| CliError::bad(e.to_string()))?;
    Ok(DataFile::parse(&text, &path.display().to_string())?)
}
