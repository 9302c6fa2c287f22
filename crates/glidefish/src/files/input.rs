//! Capped reads of input files (vehicle and scenario TOML, observation CSV, LTI JSON, standard
//! input, the runner's checkpoint): at most [`INPUT_CAP`] bytes, so that `/dev/zero` or a
//! runaway file is an error naming the file and the cap instead of a read until memory runs
//! out.

use std::io::Read;
use std::path::Path;

/// The largest input file read: 16 MiB (the largest file the project ships is a few
/// hundred kB; an observation CSV of 16 MiB holds about 150,000 rows).
pub const INPUT_CAP: u64 = 16 * 1024 * 1024;

/// An input that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    #[error("cannot read {name}: {source}")]
    Io { name: String, source: std::io::Error },
    #[error("{name}: larger than the {} MiB limit of an input file", cap / (1024 * 1024))]
    TooLarge { name: String, cap: u64 },
    #[error("{name}: not UTF-8 text (invalid byte at offset {offset})")]
    NotText { name: String, offset: usize },
}

impl InputError {
    /// The underlying I/O error, if the read itself failed (e.g. to tell a missing file).
    pub fn io_kind(&self) -> Option<std::io::ErrorKind> {
        match self {
            InputError::Io { source, .. } => Some(source.kind()),
            _ => None,
        }
    }
}

/// Read all of `reader` (named `name` in messages), at most `cap` bytes.
pub fn read_capped(reader: impl Read, name: &str, cap: u64) -> Result<Vec<u8>, InputError> {
    let mut bytes = Vec::new();
    reader
        .take(cap.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|source| InputError::Io { name: name.to_string(), source })?;
    if bytes.len() as u64 > cap {
        return Err(InputError::TooLarge { name: name.to_string(), cap });
    }
    Ok(bytes)
}

/// The bytes as UTF-8 text.
pub fn text(bytes: Vec<u8>, name: &str) -> Result<String, InputError> {
    String::from_utf8(bytes).map_err(|e| InputError::NotText { name: name.to_string(), offset: e.utf8_error().valid_up_to() })
}

/// The bytes of the file at `path`, at most [`INPUT_CAP`].
pub fn read_file(path: &Path) -> Result<Vec<u8>, InputError> {
    let name = path.display().to_string();
    let f = std::fs::File::open(path).map_err(|source| InputError::Io { name: name.clone(), source })?;
    read_capped(f, &name, INPUT_CAP)
}

/// The text of the file at `path`, at most [`INPUT_CAP`] bytes of UTF-8.
pub fn read_text(path: &Path) -> Result<String, InputError> {
    text(read_file(path)?, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_stop_at_the_cap() {
        assert_eq!(read_capped(&b"abc"[..], "x", 3).unwrap(), b"abc");
        let e = read_capped(std::io::repeat(0), "zeros", 1024).unwrap_err();
        assert!(matches!(e, InputError::TooLarge { cap: 1024, .. }), "{e}");
        assert_eq!(read_capped(std::io::repeat(0), "/dev/zero", INPUT_CAP).unwrap_err().to_string(), "/dev/zero: larger than the 16 MiB limit of an input file");
        assert!(text(vec![b'a', 0xff], "f").unwrap_err().to_string().contains("offset 1"));
    }
}
