//! Issue 16, outputs, concurrency, resume and input caps at the command line: devices, FIFOs,
//! `-` and symbolic links as outputs; a full device is exit 1 naming it; a bad plot extension
//! is exit 2 before anything is written; two runs on one output; a fault at every write-path
//! step of `basin`, then `--resume` or a plain rerun; stale temporaries; capped inputs.

use std::os::unix::fs::FileTypeExt;
use std::path::Path;
use std::process::{Command, Output, Stdio};

mod common;
use common::{bin, run, tmpdir};

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn listing(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

/// A small basin map (8 starts, short horizon) into `out`, with extra flags.
fn basin(out: &Path, extra: &[&str]) -> Output {
    bin().args(["basin", "--vary", "phi=-20deg..20deg:8", "--max-time", "20s", "--block", "2", "-q", "--out"]).arg(out).args(extra).output().unwrap()
}

const SIM: [&str; 4] = ["simulate", "--duration", "2s", "--quiet"];

#[test]
fn dev_null_stays_a_device_and_dev_full_is_exit_1_naming_it() {
    let sweep = ["sweep", "spiral", "--m0", "20g,30g", "--rp1", "0.5cm", "--tail", "45deg", "--format", "csv", "--out"];
    let cases: Vec<Vec<&str>> = vec![
        SIM.iter().copied().chain(["--out"]).collect(),
        sweep.to_vec(),
        vec!["basin", "--vary", "phi=-20deg..20deg:4", "--max-time", "20s", "-q", "--out"],
    ];
    for args in &cases {
        let o = bin().args(args).arg("/dev/null").output().unwrap();
        assert!(o.status.success(), "{args:?} /dev/null: {}", err(&o));
        assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device(), "{args:?} replaced /dev/null");
        // before: exit 0, the bytes lost without a word
        let o = bin().args(args).arg("/dev/full").output().unwrap();
        assert_eq!(o.status.code(), Some(1), "{args:?} /dev/full: {}", err(&o));
        assert!(err(&o).contains("/dev/full") && err(&o).contains("No space left"), "{args:?}: {}", err(&o));
        assert!(std::fs::metadata("/dev/full").unwrap().file_type().is_char_device());
    }
}

#[test]
fn a_fifo_is_written_into_and_dash_is_standard_output() {
    let d = tmpdir("fifo");
    let reference = d.join("ref.csv");
    assert!(basin(&reference, &[]).status.success());
    let want = std::fs::read(&reference).unwrap();
    let fifo = d.join("rows.fifo");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let o = basin(&fifo, &[]);
    assert!(o.status.success(), "{}", err(&o));
    assert_eq!(reader.join().unwrap(), want);
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    assert_eq!(listing(&d), ["ref.csv", "rows.fifo"]);

    // `-`: the same rows on standard output, nothing written beside
    let o = bin().current_dir(&d).args(["basin", "--vary", "phi=-20deg..20deg:8", "--max-time", "20s", "--block", "2", "-q", "--out", "-"]).output().unwrap();
    assert!(o.status.success(), "{}", err(&o));
    assert_eq!(o.stdout, want);
    let o = bin().args(["sweep", "spiral", "--m0", "20g,30g", "--rp1", "0.5cm", "--tail", "45deg", "--format", "csv", "--out", "-"]).output().unwrap();
    assert!(o.status.success() && o.stdout.starts_with(b"index,vehicle,m0_kg,"), "{}", err(&o));
    assert_eq!(listing(&d), ["ref.csv", "rows.fifo"]);
}

#[test]
fn a_symbolic_link_is_followed_to_its_target() {
    let d = tmpdir("link");
    std::fs::create_dir(d.join("real")).unwrap();
    for (name, target, args) in [("sim.csv", "real/sim.csv", SIM.to_vec()), ("map.csv", "real/map.csv", vec![])] {
        std::os::unix::fs::symlink(target, d.join(name)).unwrap();
        let o = if args.is_empty() { basin(&d.join(name), &[]) } else { bin().args(&args).arg("--out").arg(d.join(name)).output().unwrap() };
        assert!(o.status.success(), "{name}: {}", err(&o));
        // before: the link was replaced by a regular file
        assert!(std::fs::symlink_metadata(d.join(name)).unwrap().file_type().is_symlink(), "{name}");
        assert!(std::fs::read(d.join(target)).unwrap().len() > 100, "{name}");
    }
    assert_eq!(listing(&d.join("real")), ["map.csv", "sim.csv"]);
}

#[test]
fn a_bad_plot_extension_is_exit_2_before_the_csv_is_written() {
    let d = tmpdir("plot");
    let o = bin().args(SIM).arg("--out").arg(d.join("run.csv")).arg("--plot").arg(d.join("run.xyz")).output().unwrap();
    // before: exit 1 after run.csv was written
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("run.xyz") && err(&o).contains(".svg"), "{}", err(&o));
    let o = bin()
        .args(["sweep", "spiral", "--m0", "20g,30g", "--rp1", "0.5cm", "--tail", "45deg", "--format", "csv", "--out"])
        .arg(d.join("sweep.csv"))
        .arg("--plot")
        .arg(d.join("sweep.xyz"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    for args in [["basin", "--vary", "phi=-20deg..20deg:4"], ["newton-region", "--vary", "phi=-20deg..20deg:4"]] {
        let o = bin().args(args).arg("--out").arg(d.join("map.csv")).arg("--plot").arg(d.join("map.xyz")).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", err(&o));
    }
    assert!(listing(&d).is_empty(), "{:?}", listing(&d));
}

#[test]
fn a_second_run_on_one_output_is_refused_and_the_first_completes() {
    let d = tmpdir("concurrent");
    let args = ["basin", "--vary", "phi=-40deg..40deg:24", "--vary", "theta=-40deg..0deg:12", "--max-time", "60s", "--block", "16", "-q", "--out"];
    let reference = d.join("ref.csv");
    let o = bin().args(args).arg(&reference).output().unwrap();
    assert!(o.status.success(), "{}", err(&o));
    let out = d.join("map.csv");
    let mut first = bin().args(args).arg(&out).stderr(Stdio::piped()).spawn().unwrap();
    let lock = d.join(".map.csv.lock");
    let t0 = std::time::Instant::now();
    while !std::fs::read_to_string(&lock).is_ok_and(|t| t.ends_with('\n')) {
        assert!(t0.elapsed().as_secs() < 30, "the first run never took the lock");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    for extra in [&[][..], &["--fresh"], &["--resume"]] {
        let o = bin().args(args).arg(&out).args(extra).output().unwrap();
        // before: both ran, and one exited 0 with the other's rows in the file
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", err(&o));
        let e = err(&o);
        assert!(e.contains("another run") && e.contains(&format!("pid {}", first.id())) && e.contains("command: ") && e.contains("started "), "{extra:?}: {e}");
    }
    let status = first.wait().unwrap();
    assert!(status.success(), "the first run failed");
    assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&reference).unwrap());
    assert_eq!(listing(&d), ["map.csv", "ref.csv"]);
}

#[test]
fn a_fault_at_every_write_path_step_then_resume_or_rerun_gives_the_uninterrupted_output() {
    let d = tmpdir("faults");
    assert!(basin(&d.join("ref.csv"), &[]).status.success());
    let want = std::fs::read(d.join("ref.csv")).unwrap();
    let mut n = 1;
    loop {
        let s = tmpdir(&format!("fault-{n}"));
        let o = basin(&s.join("map.csv"), &["--fail-at-step", &n.to_string()]);
        if o.status.success() {
            break;
        }
        assert!(err(&o).contains("injected fault"), "step {n}: {}", err(&o));
        // the resume first; where it refuses, a plain rerun
        let r = basin(&s.join("map.csv"), &["--resume"]);
        if !r.status.success() {
            assert_eq!(r.status.code(), Some(2), "step {n}, --resume: {}", err(&r));
            let r = basin(&s.join("map.csv"), &[]);
            assert!(r.status.success(), "step {n}: neither --resume nor a rerun: {}", err(&r));
        }
        assert_eq!(std::fs::read(s.join("map.csv")).unwrap(), want, "step {n}");
        assert_eq!(listing(&s), ["map.csv"], "step {n}");
        n += 1;
    }
    assert!(n > 20, "only {n} steps");
}

#[test]
fn a_kill_before_the_first_checkpoint_is_resumable_and_stale_temporaries_are_cleaned() {
    let d = tmpdir("first");
    assert!(basin(&d.join("ref.csv"), &[]).status.success());
    // step 2 writes the first checkpoint: a partial file, no checkpoint
    let o = basin(&d.join("map.csv"), &["--fail-at-step", "2"]);
    assert_eq!(o.status.code(), Some(1), "{}", err(&o));
    assert_eq!(listing(&d), [".map.csv.partial", "ref.csv"]);
    // temporaries of a process that is gone
    let mut dead = Command::new("true").spawn().unwrap();
    let pid = dead.id();
    dead.wait().unwrap();
    for n in [format!(".map.csv.tmp{pid}"), format!("..map.csv.ckpt.tmp{pid}")] {
        std::fs::write(d.join(n), b"left by a killed run").unwrap();
    }
    // before: "no interrupted run"
    let o = basin(&d.join("map.csv"), &["--resume"]);
    assert!(o.status.success(), "{}", err(&o));
    assert_eq!(std::fs::read(d.join("map.csv")).unwrap(), std::fs::read(d.join("ref.csv")).unwrap());
    assert_eq!(listing(&d), ["map.csv", "ref.csv"]);
}

#[test]
fn input_files_are_read_with_a_cap() {
    for args in [
        vec!["simulate", "--duration", "1s", "--vehicle", "/dev/zero"],
        vec!["lti", "care", "/dev/zero"],
        vec!["simulate", "/dev/zero"],
        vec!["identify", "/dev/zero", "--fit", "mw_rw3"],
        vec!["vehicle", "check", "/dev/zero"],
    ] {
        // before: read until memory ran out
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", err(&o));
        assert!(err(&o).contains("/dev/zero") && err(&o).contains("16 MiB"), "{args:?}: {}", err(&o));
    }
    let mut child = bin().args(["lti", "care", "-"]).stdin(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let feeder = std::thread::spawn(move || {
        use std::io::Write;
        let block = vec![b' '; 1 << 20];
        for _ in 0..17 {
            if stdin.write_all(&block).is_err() {
                break;
            }
        }
    });
    let o = child.wait_with_output().unwrap();
    feeder.join().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("standard input") && err(&o).contains("16 MiB"), "{}", err(&o));
}

/// With `strace -e inject=SYSCALL:signal=KILL:when=N` (where strace can trace): the run
/// killed by SIGKILL at each call of each file-system call of its write path, then
/// `--resume` (or, where it refuses, a plain rerun) gives exactly the uninterrupted output
/// and leaves no other file.
#[test]
fn a_sigkill_at_every_system_call_of_the_write_path_is_recovered_exactly() {
    let traced = Command::new("strace").args(["-qq", "-o", "/dev/null", "true"]).status().is_ok_and(|s| s.success());
    if !traced {
        eprintln!("strace cannot trace here: skipped (the --fail-at-step test covers every step)");
        return;
    }
    let d = tmpdir("sigkill");
    assert!(basin(&d.join("ref.csv"), &[]).status.success());
    let want = std::fs::read(d.join("ref.csv")).unwrap();
    let exe = env!("CARGO_BIN_EXE_glidefish");
    let args = ["basin", "--vary", "phi=-20deg..20deg:8", "--max-time", "20s", "--block", "2", "-q", "--out", "map.csv"];
    let mut kills = 0;
    for call in ["openat", "write", "fdatasync", "fsync", "ftruncate", "rename", "unlink"] {
        // how many times the run makes this call
        let s = tmpdir(&format!("count-{call}"));
        let o = Command::new("strace").current_dir(&s).args(["-f", "-qq", "-o", "trace", "-e", &format!("trace={call}"), exe]).args(args).output().unwrap();
        assert!(o.status.success(), "{}", err(&o));
        let calls = std::fs::read_to_string(s.join("trace")).unwrap().lines().filter(|l| l.contains(&format!("{call}("))).count();
        for n in 1..=calls {
            let s = tmpdir(&format!("kill-{call}-{n}"));
            let o = Command::new("strace")
                .current_dir(&s)
                .args(["-f", "-qq", "-o", "/dev/null", "-e", &format!("inject={call}:signal=KILL:when={n}"), exe])
                .args(args)
                .output()
                .unwrap();
            if o.status.success() {
                continue; // that call was not made this time
            }
            kills += 1;
            let r = bin().current_dir(&s).args(args).arg("--resume").output().unwrap();
            if !r.status.success() {
                assert_eq!(r.status.code(), Some(2), "{call} #{n}, --resume: {}", err(&r));
                let r = bin().current_dir(&s).args(args).output().unwrap();
                assert!(r.status.success(), "{call} #{n}: neither --resume nor a rerun: {}", err(&r));
            }
            assert_eq!(std::fs::read(s.join("map.csv")).unwrap(), want, "{call} #{n}");
            assert_eq!(listing(&s), ["map.csv"], "{call} #{n}");
        }
    }
    assert!(kills > 30, "only {kills} kills");
}

/// Results printed to a standard output that cannot take them (a full device) are exit 1
/// with the reason, not a panic (exit 101) or a silent success.
#[test]
fn a_full_standard_output_is_exit_1_not_a_panic() {
    let cases: [&[&str]; 4] = [
        &["spiral", "--m0", "25g", "--rp1", "0.3cm", "--tail", "45deg"],
        &["spiral", "--m0", "25g", "--rp1", "0.3cm", "--tail", "45deg", "--format", "json"],
        &["sweep", "spiral", "--m0", "10g..20g:5g", "--rp1", "0.5cm", "--tail", "30deg", "--format", "csv"],
        &["glide", "--m0", "30g", "--rp1", "0.5cm"],
    ];
    for args in cases {
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let o = bin().args(args).stdout(Stdio::from(full)).output().unwrap();
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", err(&o));
        assert!(err(&o).contains("cannot write standard output"), "{args:?}: {}", err(&o));
    }
}
