//! Output paths checked when the command line is parsed, before any work: the extension
//! (one list per kind of output, the only place that says which formats exist) and that the
//! path can be written ([`glidefish::files::output::check_writable`]: its directory exists
//! and takes a file). Used as clap `value_parser`s, so a bad path is a usage error (exit 2)
//! that names the flag; the same checks serve paths that come from scenario files.

use std::path::{Path, PathBuf};

use glidefish::files::output;

/// Figure formats, by extension (lower case). A format added to the renderer is added here.
pub const FIGURE_EXTENSIONS: &[&str] = &["svg", "png", "pdf"];

fn extension(path: &Path) -> Option<String> {
    path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase())
}

/// ".svg, .png"
pub fn listed(exts: &[&str]) -> String {
    exts.iter().map(|e| format!(".{e}")).collect::<Vec<_>>().join(", ")
}

/// `-` (standard output), a character device or a FIFO.
fn is_stream(path: &Path) -> bool {
    super::output::is_stream(path)
}

/// The path can be written (a stream always can); the reason otherwise.
pub fn writable(path: &Path) -> Result<(), String> {
    if is_stream(path) {
        return Ok(());
    }
    output::check_writable(path).map_err(|e| e.to_string())
}

/// A figure path: an extension of [`FIGURE_EXTENSIONS`] (any case) and writable.
pub fn figure(path: &Path) -> Result<(), String> {
    match extension(path) {
        Some(e) if FIGURE_EXTENSIONS.contains(&e.as_str()) => writable(path),
        Some(e) => Err(format!("{}: unsupported figure format \".{e}\" (accepted: {})", path.display(), listed(FIGURE_EXTENSIONS))),
        None => Err(format!("{}: no figure extension (accepted: {})", path.display(), listed(FIGURE_EXTENSIONS))),
    }
}

/// Any output file (JSON, TOML, GeoJSON, CSV of a report): writable.
pub fn file(path: &Path) -> Result<(), String> {
    writable(path)
}

/// clap value parser of a figure flag (`--plot`).
pub fn figure_arg(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    figure(&p).map(|_| p)
}

/// clap value parser of a CSV output flag (`--out`, `--csv`): `.csv`, a stream, or `-`, and writable.
pub fn csv_arg(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    match extension(&p) {
        Some(e) if e == "csv" => writable(&p).map(|_| p),
        _ if is_stream(&p) => Ok(p),
        e => Err(format!("{s}: this output is CSV; give a name ending in .csv (got {})", e.map_or("no extension".to_string(), |e| format!("\".{e}\"")))),
    }
}

/// clap value parser of a table output flag that may be Parquet (`simulate --out`, the ensembles' `--out`).
pub fn table_arg(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    super::check_output_path(&p).map(|_| p).map_err(|e| e.to_string())
}

/// clap value parser of any output file (JSON, TOML, GeoJSON): writable.
pub fn file_arg(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    file(&p).map(|_| p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_need_a_listed_extension_and_a_directory() {
        assert!(figure_arg("run.jpg").unwrap_err().contains("accepted: .svg, .png, .pdf"));
        assert!(figure_arg("run.pdf").is_ok());
        assert!(figure_arg("run").unwrap_err().contains("no figure extension"));
        let e = figure_arg("no-such-dir-glidefish/run.svg").unwrap_err();
        assert!(e.contains("no-such-dir-glidefish"), "{e}");
        assert!(csv_arg("no-such-dir-glidefish/x.csv").is_err());
        assert!(csv_arg("-").is_ok());
        assert!(csv_arg("x.txt").unwrap_err().contains(".csv"));
    }
}
