//! `glidefish log import|compare` end to end on the synthetic Grace logs of examples/logs
//! (made by crates/glidefish/examples/make_log.rs), and bad input: exit 2 naming the field.

use std::path::Path;
use std::process::Output;

mod common;
use common::{json_ok, run, tmpdir};

fn example(file: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/logs").join(file);
    assert!(p.exists(), "example {} is missing", p.display());
    p.display().to_string()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn import_prints_the_four_simulated_segments() {
    let (log, map) = (example("synthetic-grace.csv"), example("synthetic-grace.toml"));
    let o = run(&["log", "import", &log, "--map", &map]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t = stdout(&o);
    assert!(t.contains("4 steady segments"), "{t}");
    for k in ["glide down", "glide up", "spiral down", "spiral up"] {
        assert!(t.contains(k), "{k} missing:\n{t}");
    }
    let dir = tmpdir("log_import");
    let out = dir.join("segments.csv");
    let o = run(&["log", "import", &log, "--map", &map, "--format", "json", "--out", out.to_str().unwrap()]);
    let v = json_ok(&o);
    let segs = v["segments"].as_array().unwrap();
    assert_eq!(segs.len(), 4);
    assert_eq!(segs[2]["kind"], "spiral_down");
    assert!(segs[2]["yaw_rate_rad_s"]["mean"].as_f64().unwrap() > 0.1);
    let csv = std::fs::read_to_string(&out).unwrap();
    assert_eq!(csv.lines().count(), 5);
    assert!(csv.starts_with("segment,kind,t_start_s,t_end_s"));
}

#[test]
fn compare_and_calibrate_the_drag_log() {
    let (log, map) = (example("synthetic-grace-drag.csv"), example("synthetic-grace.toml"));
    let dir = tmpdir("log_compare");
    let written = dir.join("grace-calibrated.toml");
    let o = run(&["log", "compare", &log, "--map", &map, "--vehicle", "grace", "--identify", "CD0", "--write-vehicle", written.to_str().unwrap(), "--format", "json"]);
    let v = json_ok(&o);
    assert_eq!(v["segments"].as_array().unwrap().len(), 4);
    let cd0 = v["calibration"]["parameters"][0]["value"].as_f64().unwrap();
    assert!((cd0 - 0.54).abs() < 0.0054, "CD0 {cd0}");
    let text = std::fs::read_to_string(&written).unwrap();
    let line = text.lines().find(|l| l.starts_with("CD0")).unwrap();
    assert!(line.contains("identified") && line.contains("0.54"), "{line}");
    // the written vehicle reproduces the log
    let o = run(&["log", "compare", &log, "--map", &map, "--vehicle", written.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("depth_rate"));
}

#[test]
fn bad_input_is_exit_2_naming_the_field() {
    let (log, map) = (example("synthetic-grace.csv"), example("synthetic-grace.toml"));
    let dir = tmpdir("log_bad");
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let map_text = std::fs::read_to_string(&map).unwrap();
    let log_text = std::fs::read_to_string(&log).unwrap();
    let bad_unit = write("unit.toml", &map_text.replace("column = \"depth_m\", unit = \"m\"", "column = \"depth_m\", unit = \"g\""));
    let no_unit = write("nounit.toml", &map_text.replace("column = \"pitch_deg\", unit = \"deg\"", "column = \"pitch_deg\""));
    let renamed = write("renamed.csv", &log_text.replace("t_s,depth_m", "time,depth_m"));
    // the 30th data row's time goes back
    let mut lines: Vec<String> = log_text.lines().map(String::from).collect();
    let back = lines.iter().position(|l| l.starts_with("30.0,")).unwrap();
    lines[back] = lines[back].replacen("30.0,", "3.0,", 1);
    let backwards = write("backwards.csv", &(lines.join("\n") + "\n"));
    let mut lines: Vec<String> = log_text.lines().map(String::from).collect();
    let i = lines.iter().position(|l| l.starts_with("5.0,")).unwrap();
    lines[i] = lines[i].replacen(",42.39", ",91.39", 1);
    let lat91 = write("lat91.csv", &(lines.join("\n") + "\n"));
    let cases: [(Vec<&str>, String); 7] = [
        (vec!["log", "import", &log, "--map", &bad_unit], "columns.depth.unit = \"g\"".into()),
        (vec!["log", "import", &log, "--map", &no_unit], "missing field `unit`".into()),
        (vec!["log", "import", &renamed, "--map", &map], "no column \"t_s\" (mapped by".into()),
        (vec!["log", "import", &backwards, "--map", &map], format!("backwards.csv:{}: column t_s: time 3 s does not increase", back + 1)),
        (vec!["log", "import", &lat91, "--map", &map], "column gps_lat: 91.39".into()),
        (vec!["log", "compare", &log, "--map", &map, "--identify", "CDX"], "unknown parameter `CDX`".into()),
        (vec!["log", "import", "/nonexistent/log.csv", "--map", &map], "/nonexistent/log.csv".into()),
    ];
    for (args, want) in cases {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(&want), "{args:?}: {}\n  wanted: {want}", stderr(&o));
    }
}
