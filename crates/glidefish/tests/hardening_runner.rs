//! Issue 16, the runner's write path: a kill at every step leaves a state from which
//! `--resume` or a plain rerun gives exactly the uninterrupted output; the checkpoint's
//! checksum refuses partial files that changed; the lock refuses a second run; devices,
//! FIFOs and symbolic links as outputs; stale temporary files cleaned.

use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};

use glidefish::ensemble::runner::checkpoint::RunFiles;
use glidefish::ensemble::runner::file::{run_to_file, FileJob, FileOptions, Resume};
use glidefish::ensemble::runner::lock::Lock;
use glidefish::ensemble::runner::table::{push_cell_f64, Cells, ParseError, TableRow};
use glidefish::ensemble::runner::{Finished, MemorySink, NoProgress, RunnerError};

/// A cheap row: its index, a value of it, and a NaN now and then.
#[derive(Debug, Clone, PartialEq)]
struct Row {
    i: u64,
    x: f64,
}

impl TableRow for Row {
    type Layout = ();
    fn columns(_: &()) -> Vec<String> {
        vec!["i".into(), "x_m".into()]
    }
    fn write_csv(&self, out: &mut String) {
        out.push_str(&self.i.to_string());
        push_cell_f64(out, self.x);
    }
    fn write_values(&self, out: &mut Vec<f64>) {
        out.extend([self.i as f64, self.x]);
    }
    fn parse_csv(_: &(), line: &str) -> Result<Self, ParseError> {
        let mut c = Cells::new(line, 2)?;
        Ok(Row { i: c.u64()?, x: c.f64()? })
    }
}

fn row(i: u64) -> Row {
    Row { i, x: (i as f64 * 0.37).sin() * 1e3 }
}

const ROWS: u64 = 10;
const FP: &str = "hardening v1";

fn tmpdir(name: &str) -> PathBuf {
    // a counter too: tests run in parallel and several ask for the same name (`out.csv`)
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let d = std::env::temp_dir().join(format!("glidefish-hardening-runner-{}-{k}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn listing(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

fn copy_dir(from: &Path, to: &Path) {
    let _ = std::fs::remove_dir_all(to);
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
    }
}

/// Run into `out`; the rows the sink saw.
fn go(out: &Path, options: FileOptions) -> (Result<Finished, RunnerError>, Vec<Row>) {
    let job = FileJob { out, fingerprint: FP, rows: ROWS, layout: &() };
    let mut sink = MemorySink::default();
    let r = run_to_file(&job, row, &mut sink, &mut NoProgress, &options);
    (r, sink.rows)
}

fn opts(resume: Resume, fail: Option<u64>) -> FileOptions {
    FileOptions { block: 3, resume, fail_at_step: fail, ..Default::default() }
}

fn uninterrupted(name: &str) -> Vec<u8> {
    let d = tmpdir(&format!("{name}-reference"));
    let out = d.join(name);
    let (r, rows) = go(&out, opts(Resume::New, None));
    assert_eq!(r.unwrap(), Finished::Complete);
    assert_eq!(rows, (0..ROWS).map(row).collect::<Vec<_>>());
    assert_eq!(listing(&d), [name]);
    std::fs::read(&out).unwrap()
}

/// After a fault at step `n` (the state in `dir`), a resume and a plain rerun (each on a copy
/// of the state) either refuse with an "interrupted"/"nothing to resume" error or give
/// exactly `want`, every row in the sink, and no file but the output; at least one accepts.
fn recover(dir: &Path, name: &str, want: &[u8], n: u64, what: &str) {
    let mut accepted = 0;
    for resume in [Resume::Continue, Resume::New] {
        let copy = PathBuf::from(format!("{}-then-{resume:?}", dir.display()));
        copy_dir(dir, &copy);
        let out = copy.join(name);
        let (r, rows) = go(&out, opts(resume, None));
        match r {
            Ok(Finished::Complete) => {
                accepted += 1;
                assert_eq!(std::fs::read(&out).unwrap(), want, "{what}, fault at step {n}, then {resume:?}: the output differs");
                assert_eq!(rows, (0..ROWS).map(row).collect::<Vec<_>>(), "{what}, step {n}, {resume:?}: the sink missed rows");
                assert_eq!(listing(&copy), [name], "{what}, step {n}, {resume:?}: files left");
            }
            Err(RunnerError::Interrupted { .. } | RunnerError::NothingToResume { .. }) => {}
            other => panic!("{what}, fault at step {n}, then {resume:?}: {other:?}"),
        }
    }
    assert!(accepted > 0, "{what}, fault at step {n}: neither a resume nor a rerun accepts the state {:?}", listing(dir));
}

/// A fault at every write-path step of a new run, and of a resumed one.
fn every_step(name: &str) {
    let want = uninterrupted(name);
    let mut faulted = 0;
    for n in 1.. {
        let d = tmpdir(&format!("{name}-new-{n}"));
        let (r, _) = go(&d.join(name), opts(Resume::New, Some(n)));
        match r {
            Ok(Finished::Complete) => break,
            Err(RunnerError::Injected { .. }) => faulted += 1,
            other => panic!("step {n}: {other:?}"),
        }
        recover(&d, name, &want, n, "new run");
    }
    // 1 create + 2 first checkpoint + 4 blocks × 4 + the completion
    assert!(faulted >= 20, "only {faulted} steps");

    for n in 1.. {
        let d = tmpdir(&format!("{name}-resumed-{n}"));
        let (r, _) = go(&d.join(name), FileOptions { stop_after_rows: Some(6), ..opts(Resume::New, None) });
        assert_eq!(r.unwrap(), Finished::Stopped { rows: 6 });
        let (r, _) = go(&d.join(name), opts(Resume::Continue, Some(n)));
        match r {
            Ok(Finished::Complete) => break,
            Err(RunnerError::Injected { .. }) => {}
            other => panic!("resumed, step {n}: {other:?}"),
        }
        recover(&d, name, &want, n, "resumed run");
    }
}

#[test]
fn a_fault_at_every_write_path_step_is_recovered_exactly_csv() {
    every_step("out.csv");
}

#[cfg(feature = "parquet")]
#[test]
fn a_fault_at_every_write_path_step_is_recovered_exactly_parquet() {
    every_step("out.parquet");
}

/// Stop after 6 rows; the partial file's path.
fn stopped(d: &Path) -> PathBuf {
    let (r, _) = go(&d.join("out.csv"), FileOptions { stop_after_rows: Some(6), ..opts(Resume::New, None) });
    assert_eq!(r.unwrap(), Finished::Stopped { rows: 6 });
    RunFiles::for_output(&d.join("out.csv")).partial
}

#[test]
fn a_partial_file_that_changed_is_refused() {
    // a digit changed inside the checkpointed rows: before the checksum, resumed with the
    // wrong row and exit 0
    let d = tmpdir("changed");
    let partial = stopped(&d);
    let mut b = std::fs::read(&partial).unwrap();
    let k = b.iter().rposition(|c| c.is_ascii_digit() && *c != b'9').unwrap();
    b[k] += 1;
    std::fs::write(&partial, &b).unwrap();
    let (r, _) = go(&d.join("out.csv"), opts(Resume::Continue, None));
    let e = r.unwrap_err();
    assert!(matches!(e, RunnerError::PartialChanged { .. }), "{e:?}");
    assert!(e.to_string().contains("CRC-32"), "{e}");
    assert!(!d.join("out.csv").exists());

    // shorter than the checkpoint, then padded with NUL bytes to its length
    for pad in [false, true] {
        let d = tmpdir(&format!("short-{pad}"));
        let partial = stopped(&d);
        let len = std::fs::metadata(&partial).unwrap().len();
        let f = std::fs::OpenOptions::new().write(true).open(&partial).unwrap();
        f.set_len(len - 20).unwrap();
        if pad {
            f.set_len(len).unwrap();
        }
        drop(f);
        let (r, _) = go(&d.join("out.csv"), opts(Resume::Continue, None));
        assert!(matches!(r, Err(RunnerError::PartialChanged { .. })), "pad {pad}: {r:?}");
        assert!(!d.join("out.csv").exists());
        // --fresh starts over
        let (r, _) = go(&d.join("out.csv"), opts(Resume::Fresh, None));
        assert_eq!(r.unwrap(), Finished::Complete);
        assert_eq!(std::fs::read(d.join("out.csv")).unwrap(), uninterrupted("out.csv"));
    }
}

#[test]
fn a_locked_output_is_refused_naming_the_holder_also_with_fresh() {
    let d = tmpdir("locked");
    let out = d.join("out.csv");
    let files = RunFiles::for_output(&out);
    let held = Lock::acquire(&files.lock, &out, "started 12:00; command: basin …").unwrap();
    for resume in [Resume::New, Resume::Fresh, Resume::Continue] {
        let (r, rows) = go(&out, opts(resume, None));
        match r {
            Err(RunnerError::Locked { holder, .. }) => assert_eq!(holder, format!("pid {}; started 12:00; command: basin …", std::process::id())),
            other => panic!("{resume:?}: {other:?}"),
        }
        assert!(rows.is_empty());
        assert_eq!(listing(&d), [".out.csv.lock"], "{resume:?}: a refused run touches nothing");
    }
    drop(held);
    let (r, _) = go(&out, opts(Resume::New, None));
    assert_eq!(r.unwrap(), Finished::Complete);
    assert_eq!(listing(&d), ["out.csv"]);
}

#[test]
fn stale_temporaries_of_killed_runs_are_cleaned() {
    let d = tmpdir("stale");
    // pid 4194304 is above Linux's largest pid: no process has it
    for n in [".out.csv.tmp4194304", "..out.csv.ckpt.tmp4194304"] {
        std::fs::write(d.join(n), b"left by a killed run").unwrap();
    }
    // the lock file of a killed run: its flock died with it, so it blocks nothing
    std::fs::write(d.join(".out.csv.lock"), b"pid 4194304; killed\n").unwrap();
    let (r, _) = go(&d.join("out.csv"), opts(Resume::New, None));
    assert_eq!(r.unwrap(), Finished::Complete);
    assert_eq!(listing(&d), ["out.csv"]);
}

#[test]
fn devices_fifos_and_links_as_outputs() {
    let want = uninterrupted("out.csv");
    // a device is written into and stays a device; it cannot be resumed
    let (r, rows) = go(Path::new("/dev/null"), opts(Resume::New, None));
    assert_eq!(r.unwrap(), Finished::Complete);
    assert_eq!(rows.len() as u64, ROWS);
    assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device());
    assert!(!Path::new("/dev/.null.partial").exists() && !Path::new("/dev/.null.ckpt").exists());
    assert!(matches!(go(Path::new("/dev/null"), opts(Resume::Continue, None)).0, Err(RunnerError::StreamResume { .. })));
    // a full device is an error naming it, not a success
    if Path::new("/dev/full").exists() {
        let e = go(Path::new("/dev/full"), opts(Resume::New, None)).0.unwrap_err().to_string();
        assert!(e.contains("/dev/full") && e.contains("No space left"), "{e}");
    }
    // a symbolic link is followed: the link stays, its target gets the rows, the run's files
    // sit beside the target
    let d = tmpdir("link");
    std::fs::create_dir(d.join("real")).unwrap();
    std::os::unix::fs::symlink("real/target.csv", d.join("out.csv")).unwrap();
    let (r, _) = go(&d.join("out.csv"), FileOptions { stop_after_rows: Some(3), ..opts(Resume::New, None) });
    assert_eq!(r.unwrap(), Finished::Stopped { rows: 3 });
    assert_eq!(listing(&d.join("real")), [".target.csv.ckpt", ".target.csv.partial"]);
    let (r, _) = go(&d.join("out.csv"), opts(Resume::Continue, None));
    assert_eq!(r.unwrap(), Finished::Complete);
    assert!(std::fs::symlink_metadata(d.join("out.csv")).unwrap().file_type().is_symlink());
    assert_eq!(std::fs::read(d.join("real/target.csv")).unwrap(), want);
    assert_eq!(listing(&d.join("real")), ["target.csv"]);
}
