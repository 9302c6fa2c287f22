//! Writing output files from the command line, through the library's one output writer
//! ([`glidefish::files::output`]): a regular file (or a new name) through a temporary sibling
//! renamed into place, a character device or FIFO written straight into, a symbolic link
//! followed to its target, every write and fsync checked. `-` is standard output.
//!
//! A path that cannot be an output (a directory, a block device) is bad input (exit 2); a
//! write that fails (a full disk, `/dev/full`, no permission) is exit 1 naming the path.

use std::io::Write;
use std::path::Path;

use glidefish::files::output::{self, OutputError};

use crate::error::{CliError, CliResult};

/// Whether `path` is `-`, standard output.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// The output writer's error in the command line's terms.
pub fn output_error(e: OutputError) -> CliError {
    match e {
        e @ OutputError::Unsupported { .. } => CliError::bad(e.to_string()),
        e @ OutputError::Io { .. } => CliError::failed(e.to_string()),
    }
}

/// Write `bytes` to standard output, checking the write and the flush.
pub fn write_stdout(bytes: &[u8]) -> CliResult {
    let mut out = std::io::stdout().lock();
    out.write_all(bytes).and_then(|_| out.flush()).map_err(|e| CliError::failed(format!("cannot write standard output: {e}")))
}

/// Write `bytes` to the output `path` (`-`: standard output).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> CliResult {
    if is_stdout(path) {
        return write_stdout(bytes);
    }
    output::write(path, bytes).map_err(output_error)
}

/// Render a figure to `path` with a renderer that writes by path (the figure encoders):
/// through a temporary sibling with the same extension (the PNG encoder goes by it), renamed
/// into place only when `render` succeeded, so that a failed render never leaves a
/// half-written figure under `path`; a device or FIFO is rendered into directly.
pub fn render_atomic(path: &Path, render: impl FnOnce(&Path) -> Result<(), String>) -> Result<(), String> {
    let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
    let prepared = output::prepare(path, ext.as_deref()).map_err(|e| e.to_string())?;
    render(prepared.writing()).map_err(|e| format!("cannot write figure {}: {e}", path.display()))?;
    prepared.commit().map_err(|e| e.to_string())
}

/// Whether `path` names a character device or FIFO (after links), or standard output: a
/// stream, which takes CSV whatever its name.
pub fn is_stream(path: &Path) -> bool {
    is_stdout(path) || matches!(output::target(path), Ok(output::Target::Stream(_)))
}
