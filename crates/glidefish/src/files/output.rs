//! Output files, written so that they never clobber what they should not:
//!
//! - a **regular file, or a name that does not exist yet**, is written under a temporary
//!   sibling `DIR/.NAME.tmpPID` (figures: `DIR/.NAME.tmpPID.EXT`, the encoder goes by the
//!   extension), flushed and fsynced, renamed over `DIR/NAME`, and the directory fsynced: the
//!   file never exists half-written under its name;
//! - a **character device or FIFO** (`/dev/null`, `/dev/stdout` on a terminal or pipe, a
//!   named pipe) is written straight into: no temporary file, no rename, so the device node
//!   stays what it is;
//! - a **symbolic link is followed** to its target (through every link of a chain), and the
//!   target is written as above: the link stays a link;
//! - a directory, a block device or a socket is refused ([`OutputError::Unsupported`]).
//!
//! Every `write`, `flush` and `fsync` result is checked, so that a full disk (or `/dev/full`)
//! is an error naming the path, not a success. Opening an output also removes the temporary
//! siblings `DIR/.NAME.tmpPID*` that processes which no longer run left behind
//! ([`clean_stale_temporaries`]).

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// An output that cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The path names something that is not written into (a directory, a block device, a
    /// socket): bad input.
    #[error("{}: cannot write into {what} (an output is a regular file, a character device or a FIFO)", path.display())]
    Unsupported { path: PathBuf, what: &'static str },
    /// A system call failed (no space, no permission, no such directory, …).
    #[error("cannot {action} {}: {source}", path.display())]
    Io { action: &'static str, path: PathBuf, source: std::io::Error },
}

impl OutputError {
    fn io(action: &'static str, path: &Path) -> impl FnOnce(std::io::Error) -> OutputError {
        let path = path.to_path_buf();
        move |source| OutputError::Io { action, path, source }
    }
}

/// What an output path names, once symbolic links are followed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// A regular file, or nothing yet, at this path (links resolved): written through a
    /// temporary sibling and a rename.
    File(PathBuf),
    /// A character device or FIFO: written straight into.
    Stream(PathBuf),
}

impl Target {
    /// Where the bytes end up.
    pub fn path(&self) -> &Path {
        match self {
            Target::File(p) | Target::Stream(p) => p,
        }
    }
}

/// The most links followed in a chain (as Linux's `ELOOP` limit).
const MAX_LINKS: usize = 40;

/// Follow the symbolic links of `path` (the last component, through a chain of links) to
/// what they name; a path that is not a link comes back as it is.
pub fn resolve_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&p)?;
                p = if link.is_absolute() { link } else { p.parent().unwrap_or(Path::new("")).join(link) };
            }
            Ok(_) => return Ok(p),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(p),
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::other(format!("more than {MAX_LINKS} symbolic links")))
}

/// Classify the output `path`: follow its links, then a regular file or nothing is a
/// [`Target::File`], a character device or FIFO a [`Target::Stream`]; anything else is
/// refused.
pub fn target(path: &Path) -> Result<Target, OutputError> {
    use std::os::unix::fs::FileTypeExt;
    let unsupported = |what| Err(OutputError::Unsupported { path: path.to_path_buf(), what });
    // what the path names, the kernel following the links (also the magic links of
    // /proc/self/fd, which name pipes and sockets rather than paths)
    match std::fs::metadata(path) {
        Ok(m) => {
            let t = m.file_type();
            if t.is_char_device() || t.is_fifo() {
                return Ok(Target::Stream(path.to_path_buf()));
            } else if t.is_dir() {
                return unsupported("a directory");
            } else if t.is_block_device() {
                return unsupported("a block device");
            } else if t.is_socket() {
                return unsupported("a socket");
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(OutputError::io("inspect", path)(e)),
    }
    // a regular file or nothing yet (maybe behind a dangling link): the path to rename onto
    let p = resolve_links(path).map_err(OutputError::io("follow the link", path))?;
    Ok(Target::File(p))
}

/// Check, before any work, that `path` can be written: what it names is an output
/// ([`target`]), and for a regular file its directory exists and takes a new file (a
/// temporary sibling is created and removed again, so permissions, a read-only file system
/// and a missing directory are found now, not after a long run). A stream is only classified.
pub fn check_writable(path: &Path) -> Result<(), OutputError> {
    match target(path)? {
        Target::Stream(_) => Ok(()),
        Target::File(p) => {
            let dir = parent_dir(&p);
            match std::fs::metadata(dir) {
                Ok(m) if m.is_dir() => {}
                Ok(_) => {
                    return Err(OutputError::Io { action: "write", path: path.to_path_buf(), source: std::io::Error::other(format!("{} is not a directory", dir.display())) })
                }
                Err(e) => return Err(OutputError::Io { action: "write", path: path.to_path_buf(), source: std::io::Error::new(e.kind(), format!("directory {}: {e}", dir.display())) }),
            }
            let probe = temp_sibling(&p, Some("probe"));
            File::create(&probe).map_err(OutputError::io("write", path))?;
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
    }
}

/// The directory of `path` (`.` for a bare name).
pub fn parent_dir(path: &Path) -> &Path {
    path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."))
}

/// `DIR/.NAME.tmpPID` for `DIR/NAME` (with `.EXT` appended if given).
pub fn temp_sibling(path: &Path, ext: Option<&str>) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let mut t = format!(".{name}.tmp{}", std::process::id());
    if let Some(e) = ext {
        t.push('.');
        t.push_str(e);
    }
    parent_dir(path).join(t)
}

/// Whether process `pid` runs (Linux: `/proc/PID` exists). Without a `/proc`, every process
/// counts as running (nothing is cleaned).
fn running(pid: u32) -> bool {
    !Path::new("/proc/self").exists() || Path::new("/proc").join(pid.to_string()).exists()
}

/// Remove the temporary siblings `DIR/.NAME.tmpPID` and `DIR/.NAME.tmpPID.EXT` of `path`
/// whose process `PID` no longer runs (a killed writer's leftovers); those of running
/// processes (and of this one) are kept. Returns how many were removed. Best effort: a
/// directory that cannot be listed cleans nothing.
pub fn clean_stale_temporaries(path: &Path) -> usize {
    let Some(name) = path.file_name() else { return 0 };
    let prefix = format!(".{}.tmp", name.to_string_lossy());
    let Ok(entries) = std::fs::read_dir(parent_dir(path)) else { return 0 };
    let mut removed = 0;
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let Some(rest) = file_name.to_str().and_then(|n| n.strip_prefix(&prefix)) else { continue };
        let digits = rest.bytes().take_while(u8::is_ascii_digit).count();
        let (pid, tail) = rest.split_at(digits);
        let Ok(pid) = pid.parse::<u32>() else { continue };
        if !(tail.is_empty() || tail.starts_with('.')) || pid == std::process::id() || running(pid) {
            continue;
        }
        if entry.file_type().is_ok_and(|t| t.is_file()) && std::fs::remove_file(entry.path()).is_ok() {
            removed += 1;
        }
    }
    removed
}

/// Fsync the directory `dir` (after a rename or a removal in it, so that the change is on
/// disk). A file system that cannot fsync a directory (`EINVAL`) is not an error.
pub fn sync_dir(dir: &Path) -> Result<(), OutputError> {
    let d = File::open(dir).map_err(OutputError::io("open the directory", dir))?;
    match d.sync_all() {
        Err(e) if e.kind() != std::io::ErrorKind::InvalidInput => Err(OutputError::io("fsync the directory", dir)(e)),
        _ => Ok(()),
    }
}

/// Rename `from` over `to` and fsync their directory.
pub fn rename_durably(from: &Path, to: &Path) -> Result<(), OutputError> {
    std::fs::rename(from, to).map_err(OutputError::io("rename into", to))?;
    sync_dir(parent_dir(to))
}

/// An output being written: a temporary sibling renamed into place by [`commit`](Self::commit)
/// (a [`Target::File`]), or the device or FIFO itself (a [`Target::Stream`]). Dropped without
/// `commit`, it removes its temporary file.
#[derive(Debug)]
pub struct OutputFile {
    file: Option<File>,
    /// The path as given, for messages.
    path: PathBuf,
    target: Target,
    /// Where the bytes go now: the temporary sibling, or the stream.
    writing: PathBuf,
}

/// Where a renderer that opens files itself (the figure encoders) writes: [`prepare`].
#[derive(Debug)]
pub struct Prepared {
    path: PathBuf,
    target: Target,
    writing: PathBuf,
    done: bool,
}

/// Prepare an output that a renderer writes by path: the path to hand it
/// ([`Prepared::writing`]) and the [`Prepared::commit`] that puts the file in place. `ext` is
/// kept at the end of the temporary name (encoders choose the format by it).
pub fn prepare(path: &Path, ext: Option<&str>) -> Result<Prepared, OutputError> {
    let target = target(path)?;
    let writing = match &target {
        Target::File(p) => {
            clean_stale_temporaries(p);
            temp_sibling(p, ext)
        }
        Target::Stream(p) => p.clone(),
    };
    Ok(Prepared { path: path.to_path_buf(), target, writing, done: false })
}

impl Prepared {
    /// The path to write.
    pub fn writing(&self) -> &Path {
        &self.writing
    }
    pub fn target(&self) -> &Target {
        &self.target
    }
    /// The renderer is done: fsync the temporary file, rename it into place, fsync the
    /// directory (nothing to do for a stream).
    pub fn commit(mut self) -> Result<(), OutputError> {
        if let Target::File(to) = &self.target {
            let f = File::open(&self.writing).map_err(OutputError::io("reopen", &self.path))?;
            f.sync_all().map_err(OutputError::io("fsync", &self.path))?;
            drop(f);
            rename_durably(&self.writing, to)?;
        }
        self.done = true;
        Ok(())
    }
}

impl Drop for Prepared {
    fn drop(&mut self) {
        if !self.done && matches!(self.target, Target::File(_)) {
            let _ = std::fs::remove_file(&self.writing);
        }
    }
}

impl OutputFile {
    /// Open the output `path` for writing (see the module's rules).
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        let target = target(path)?;
        let (file, writing) = match &target {
            Target::File(p) => {
                clean_stale_temporaries(p);
                let tmp = temp_sibling(p, None);
                (File::create(&tmp).map_err(OutputError::io("write", path))?, tmp)
            }
            Target::Stream(p) => (OpenOptions::new().write(true).open(p).map_err(OutputError::io("write", path))?, p.clone()),
        };
        Ok(OutputFile { file: Some(file), path: path.to_path_buf(), target, writing })
    }

    /// The path as given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn target(&self) -> &Target {
        &self.target
    }

    /// Write all of `bytes`, naming the path on failure.
    pub fn write_bytes(&mut self, bytes: &[u8]) -> Result<(), OutputError> {
        let path = self.path.clone();
        self.write_all(bytes).map_err(OutputError::io("write", &path))
    }

    /// Every byte is written: fsync and rename the temporary file into place, fsync the
    /// directory (a regular file), or flush (a stream: nothing is buffered, devices and
    /// FIFOs have no fsync).
    pub fn commit(mut self) -> Result<(), OutputError> {
        let file = self.file.take().expect("an output file is open until commit");
        match &self.target {
            Target::File(to) => {
                file.sync_all().map_err(OutputError::io("fsync", &self.path))?;
                drop(file);
                rename_durably(&self.writing, to)?;
            }
            Target::Stream(_) => {
                let mut file = file;
                file.flush().map_err(OutputError::io("write", &self.path))?;
            }
        }
        Ok(())
    }
}

impl Write for OutputFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.file.as_mut().expect("an output file is open until commit").write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.as_mut().expect("an output file is open until commit").flush()
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        // not committed: close and remove the temporary file
        if self.file.take().is_some() && matches!(self.target, Target::File(_)) {
            let _ = std::fs::remove_file(&self.writing);
        }
    }
}

/// Write `bytes` to the output `path` (see the module's rules).
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut f = OutputFile::create(path)?;
    f.write_bytes(bytes)?;
    f.commit()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::FileTypeExt;

    fn tmpdir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("glidefish-output-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn listing(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        v.sort();
        v
    }

    #[test]
    fn regular_files_are_renamed_into_place_and_links_followed() {
        let d = tmpdir("regular");
        let p = d.join("a.csv");
        write(&p, b"one\n").unwrap();
        write(&p, b"two\n").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two\n");
        assert_eq!(listing(&d), ["a.csv"]);
        // a link (relative, through a chain) stays a link; its target gets the bytes
        std::fs::create_dir(d.join("real")).unwrap();
        std::os::unix::fs::symlink("real/t.csv", d.join("l1")).unwrap();
        std::os::unix::fs::symlink("l1", d.join("l2.csv")).unwrap();
        write(&d.join("l2.csv"), b"through\n").unwrap();
        assert!(std::fs::symlink_metadata(d.join("l2.csv")).unwrap().file_type().is_symlink());
        assert!(std::fs::symlink_metadata(d.join("l1")).unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read(d.join("real/t.csv")).unwrap(), b"through\n");
        assert_eq!(listing(&d.join("real")), ["t.csv"]);
        // a loop is an error, not a hang
        std::os::unix::fs::symlink("loop2", d.join("loop1")).unwrap();
        std::os::unix::fs::symlink("loop1", d.join("loop2")).unwrap();
        assert!(write(&d.join("loop1"), b"x").unwrap_err().to_string().contains("symbolic links"));
        // a directory is refused
        assert!(matches!(write(&d.join("real"), b"x"), Err(OutputError::Unsupported { .. })));
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn devices_are_written_into_and_a_full_one_is_an_error() {
        write(Path::new("/dev/null"), b"nothing\n").unwrap();
        assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device());
        if Path::new("/dev/full").exists() {
            let e = write(Path::new("/dev/full"), b"x").unwrap_err().to_string();
            assert!(e.starts_with("cannot write /dev/full:"), "{e}");
        }
    }

    #[test]
    fn stale_temporaries_of_dead_processes_are_removed() {
        let d = tmpdir("stale");
        let p = d.join("x.csv");
        // pid 4194304 is above Linux's largest pid: never running
        for n in [".x.csv.tmp4194304", ".x.csv.tmp4194304.svg", ".x.csv.tmp1", ".x.csv.tmpabc", ".y.csv.tmp4194304"] {
            std::fs::write(d.join(n), b"").unwrap();
        }
        write(&p, b"x\n").unwrap();
        // removed: those of no running process; kept: pid 1 (runs), "abc" (no pid), .y.csv (another output)
        let left = listing(&d);
        assert!(!left.contains(&".x.csv.tmp4194304".to_string()) && !left.contains(&".x.csv.tmp4194304.svg".to_string()), "{left:?}");
        assert!(left.contains(&".x.csv.tmp1".to_string()) && left.contains(&".y.csv.tmp4194304".to_string()), "{left:?}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
