//! `glidefish heading sweep` (issue 12, items 7–8): the regime map through the ensemble
//! runner from the command line — the same file for one or two threads, a resumed run gives
//! the file of an uninterrupted one, the tally and the figure, and bad flags exit 2 naming
//! the flag before any run.

mod common;

use std::path::Path;
use std::process::Output;

use common::{json_ok, run, tmpdir};

/// A 2 × 2 × 1 × 2 map of 60 s runs.
const SMALL: [&str; 10] = ["--epsilon", "0.1rad/s,20/s", "--tail-limit", "15deg,60deg", "--k1", "10", "--k2", "1,1.2", "--duration", "60s"];

fn sweep(extra: &[&str]) -> Output {
    let mut args = vec!["heading", "sweep"];
    args.extend(SMALL);
    args.extend(extra);
    run(&args)
}

fn ok(o: &Output) {
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), String::from_utf8_lossy(&o.stderr));
}

#[test]
fn one_or_two_threads_write_the_same_file_and_a_resumed_run_too() {
    let d = tmpdir("threads");
    let path = |n: &str| d.join(n).to_string_lossy().into_owned();
    let (a, b, c) = (path("one.csv"), path("two.csv"), path("resumed.csv"));
    ok(&sweep(&["--threads", "1", "--out", &a, "-q"]));
    ok(&sweep(&["--threads", "2", "--block", "3", "--out", &b, "-q"]));
    let rows = std::fs::read_to_string(&a).unwrap();
    assert_eq!(rows, std::fs::read_to_string(&b).unwrap());
    assert_eq!(rows.lines().count(), 9, "{rows}");
    assert!(rows.starts_with("index,epsilon_rad_s,tail_limit_deg,k1,k2,regime,settling_time_s,"), "{rows}");
    assert!(!rows.contains("NaN") && !rows.contains("inf"), "{rows}");
    // stopped after a block, refused without --resume, then continued
    let o = sweep(&["--block", "2", "--stop-after-rows", "3", "--out", &c, "-q"]);
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("continue with --resume"));
    assert!(!Path::new(&c).exists());
    let o = sweep(&["--out", &c, "-q"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--resume"), "{}", String::from_utf8_lossy(&o.stderr));
    let o = sweep(&["--resume", "--out", &c, "--format", "json", "-q"]);
    let j = json_ok(&o);
    assert_eq!(std::fs::read_to_string(&c).unwrap(), rows);
    // the tally of a resumed run counts every row, also those read back
    assert_eq!(j["runs"], 8, "{j}");
    let total: u64 = ["converged", "steady_offset", "limit_cycle", "diverged", "not_settled", "failed"].iter().map(|k| j[k].as_u64().unwrap()).sum();
    assert_eq!(total, 8, "{j}");
    assert_eq!(j["fastest"]["epsilon_rad_s"], 20.0, "{j}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_tally_table_and_the_figure() {
    let d = tmpdir("figure");
    let png = d.join("map.png");
    let o = sweep(&["--plot", png.to_str().unwrap(), "-q"]);
    ok(&o);
    let t = String::from_utf8_lossy(&o.stdout);
    assert!(t.starts_with("heading sweep on grace: 8 runs (ε 2 × tail limit 2 × k1 1 × k2 2) of 60 s, k0 = 10\n"), "{t}");
    for label in ["converged", "steady offset", "limit cycle", "diverged", "not settled", "failed", "fastest converged: ε = 20 rad/s"] {
        assert!(t.contains(label), "{label}: {t}");
    }
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    // CSV tally; panels over k1 × k2 with ε fixed
    let svg = d.join("map.svg");
    let o = sweep(&["--format", "csv", "--plot", svg.to_str().unwrap(), "--plot-axes", "k2,tail-limit", "--plot-at", "epsilon=20rad/s", "-q"]);
    ok(&o);
    let t = String::from_utf8_lossy(&o.stdout);
    assert!(t.starts_with("regime,runs,share_percent\nconverged,"), "{t}");
    assert_eq!(t.lines().count(), 7, "{t}");
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(s.contains("ε = 20") && !s.contains("ε = 0.1"), "one panel, at ε = 20");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_flags_exit_2_naming_the_flag_before_any_run() {
    let d = tmpdir("bad");
    let out = d.join("m.csv");
    let out = out.to_str().unwrap();
    let cases: [(&[&str], &str); 16] = [
        (&["--epsilon", "0rad/s"], "--epsilon"),
        (&["--epsilon", "1m"], "--epsilon"),
        (&["--epsilon", "1rad/s..2rad/s"], "--epsilon"),
        (&["--tail-limit", "70deg"], "--tail-limit"),
        (&["--tail-limit", "15"], "--tail-limit"),
        (&["--k1", "-1"], "--k1"),
        (&["--k2", "1deg"], "--k2"),
        (&["--k0", "0"], "--k0"),
        (&["--duration", "10s"], "--duration"),
        (&["--duration", "-5s"], "--duration"),
        (&["--plot", "map.gif"], "--plot"),
        (&["--plot", "m.png", "--plot-axes", "k1,k1"], "--plot-axes"),
        (&["--plot", "m.png", "--plot-at", "epsilon=1rad/s"], "--plot-at"),
        (&["--resume"], "--resume"),
        (&["--out", "m.txt"], "m.txt"),
        (&["--block", "0", "--out", out], "--block"),
    ];
    for (extra, flag) in cases {
        let mut args = vec!["heading", "sweep", "--k2", "1", "--k1", "10", "--epsilon", "1rad/s", "--tail-limit", "15deg"];
        args.extend(extra);
        let o = run(&args);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains(flag), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{e}");
    }
    assert!(!Path::new(out).exists());
    let _ = std::fs::remove_dir_all(&d);
}
