//! The exclusive lock of a run on its output: `DIR/.NAME.lock`, locked with `flock` (through
//! [`std::fs::File::try_lock`]) for as long as the run writes, and holding a line that names
//! the holder (its pid, and what the caller adds: start time, command). A second run on the
//! same output — also one asked to start afresh — is refused with that line
//! ([`RunnerError::Locked`]) and touches nothing. The kernel releases the lock when the
//! holder dies, so a killed run never blocks the next one; the file itself is removed when
//! the run ends.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Write};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

use super::RunnerError;

/// A held lock; released (and its file removed) when dropped.
#[derive(Debug)]
pub struct Lock {
    file: Option<File>,
    path: PathBuf,
}

/// The longest holder line read back from a lock file.
const HOLDER_CAP: u64 = 4096;

impl Lock {
    /// Take the lock at `path` for the output `out`, writing `pid PID; HOLDER` into it, or
    /// fail with [`RunnerError::Locked`] naming who holds it.
    pub fn acquire(path: &Path, out: &Path, holder: &str) -> Result<Lock, RunnerError> {
        let io = |e| RunnerError::io("lock", path, e);
        // A holder that finishes removes the file: if the file we locked is no longer the
        // one at `path`, the lock guards nothing; take the new one.
        for _ in 0..16 {
            let mut f = OpenOptions::new().read(true).write(true).create(true).truncate(false).open(path).map_err(io)?;
            match f.try_lock() {
                Ok(()) => {}
                Err(TryLockError::WouldBlock) => {
                    let mut text = String::new();
                    let _ = (&mut f).take(HOLDER_CAP).read_to_string(&mut text);
                    let text = text.trim();
                    let holder = if text.is_empty() { "a process that has not written its name yet".to_string() } else { text.to_string() };
                    return Err(RunnerError::Locked { out: out.to_path_buf(), lock: path.to_path_buf(), holder });
                }
                Err(TryLockError::Error(e)) => return Err(io(e)),
            }
            let ours = f.metadata().map_err(io)?;
            let same = std::fs::metadata(path).is_ok_and(|m| m.ino() == ours.ino() && m.dev() == ours.dev());
            if !same {
                continue;
            }
            let line = if holder.is_empty() { format!("pid {}\n", std::process::id()) } else { format!("pid {}; {holder}\n", std::process::id()) };
            f.set_len(0).and_then(|_| f.write_all(line.as_bytes())).map_err(io)?;
            return Ok(Lock { file: Some(f), path: path.to_path_buf() });
        }
        Err(io(std::io::Error::other("the lock file keeps being replaced")))
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        // remove while still locked, then unlock by closing
        let _ = std::fs::remove_file(&self.path);
        self.file = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_is_refused_with_the_holder_and_free_after_release() {
        let d = std::env::temp_dir().join(format!("glidefish-lock-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join(".x.csv.lock");
        let first = Lock::acquire(&p, Path::new("x.csv"), "started at noon; command: basin").unwrap();
        let e = Lock::acquire(&p, Path::new("x.csv"), "second").unwrap_err();
        match e {
            RunnerError::Locked { holder, .. } => assert_eq!(holder, format!("pid {}; started at noon; command: basin", std::process::id())),
            e => panic!("{e}"),
        }
        drop(first);
        assert!(!p.exists());
        let again = Lock::acquire(&p, Path::new("x.csv"), "").unwrap();
        drop(again);
        std::fs::remove_dir_all(&d).unwrap();
    }
}
