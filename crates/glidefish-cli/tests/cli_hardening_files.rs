//! Issue 16, vehicle and scenario files through the command: every case is bad input, exit
//! code 2, with a message naming the file, the line and the field (and the value and what is
//! allowed). Each case gives the exact file content.

mod common;

use std::path::Path;

use common::{bin, run, tmpdir};

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn builtin_text() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../glidefish/vehicles/miniature-glider.toml")).unwrap()
}

/// The built-in miniature glider with one value replaced; and the line of that value.
fn vehicle_with(old: &str, new: &str) -> (String, usize) {
    let b = builtin_text();
    assert_eq!(b.matches(old).count(), 1, "{old:?}");
    let at = b.find(old).unwrap();
    (b.replacen(old, new, 1), b[..at].matches('\n').count() + 1)
}

/// (name, subcommand, old text, new text, field, further parts of the message).
const VEHICLE_CASES: &[(&str, &str, &str, &str, &str, &[&str])] = &[
    ("j3-subnormal", "check", r#""0.08 kg*m^2""#, r#""1e-320 kg*m^2""#, "mass.J3", &["1e-320 kg*m^2", "subnormal", "[1e-9, 1e6 kg*m^2]"]),
    ("m2-max-f64", "check", r#""9.9 kg""#, r#""1.7976931348623157e308 kg""#, "mass.m2", &["[0.0001, 100000 kg]"]),
    ("cd0-1e308", "check", r#"value = "0.45275""#, r#"value = "1e308""#, "hydrodynamics.CD0", &["\"1e308\"", "[0, 1000]"]),
    ("cd0-negative", "check", r#"value = "0.45275""#, r#"value = "-0.45""#, "hydrodynamics.CD0", &["\"-0.45\"", "never negative"]),
    // `vehicle show` printed K_MYβ = inf for this file
    ("cmy-beta-overflow", "show", r#""5 m/rad""#, r#""1e308 m/rad""#, "hydrodynamics.CMY_beta", &["\"1e308 m/rad\"", "[-1000, 1000 m/rad]"]),
    ("s-overflow", "show", r#""0.012 m^2""#, r#""1e300 m^2""#, "hydrodynamics.S", &["\"1e300 m^2\"", "[1e-6, 100 m^2]"]),
];

#[test]
fn implausible_vehicle_files_exit_2_at_their_line() {
    let d = tmpdir("vehicles");
    for (name, sub, old, new, field, parts) in VEHICLE_CASES {
        let (text, line) = vehicle_with(old, new);
        let p = d.join(format!("{name}.toml"));
        std::fs::write(&p, &text).unwrap();
        let path = p.to_str().unwrap();
        let o = run(&["vehicle", sub, path]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: stdout {} stderr {err}", stdout(&o));
        assert!(err.contains(&format!("{path}:{line}: {field} = ")), "{name}: expected {path}:{line}: {field} in {err}");
        for part in *parts {
            assert!(err.contains(part), "{name}: expected {part:?} in {err}");
        }
        assert!(!stdout(&o).contains("inf"), "{name}: {}", stdout(&o));
    }
    // the commands that load a vehicle refuse it alike (no hang, no crawl)
    let (text, line) = vehicle_with(r#"value = "0.45275""#, r#"value = "-0.45""#);
    let p = d.join("negative-drag.toml");
    std::fs::write(&p, text).unwrap();
    let o = run(&["simulate", "--vehicle", p.to_str().unwrap(), "--duration", "5s"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains(&format!("negative-drag.toml:{line}: hydrodynamics.CD0")), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&d);
}

/// A value inside its hard bound but outside the usual band: `vehicle check` passes and
/// reports it; other commands warn on stderr and run.
#[test]
fn unusual_values_are_warnings() {
    let d = tmpdir("unusual");
    let (text, line) = vehicle_with(r#""9.8 m/s^2""#, r#""9.6 m/s^2""#);
    let p = d.join("low-g.toml");
    std::fs::write(&p, text).unwrap();
    let path = p.to_str().unwrap();
    let o = run(&["vehicle", "check", path]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.starts_with(&format!("ok: {path} (miniature-glider)\n")), "{out}");
    assert!(out.contains(&format!("warning: {path}:{line}: environment.g = \"9.6 m/s^2\" is unusual")), "{out}");
    assert!(out.contains("[9.7, 9.9 m/s^2]"), "{out}");
    let o = run(&["glide", "--vehicle", path, "--m0", "30g", "--rp1", "0.5cm"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains(&format!("warning: {path}:{line}: environment.g")), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&d);
}

/// The built-in vehicles and a vehicle file written by `identify` load with no warning.
#[test]
fn repository_vehicles_load_without_warning() {
    for name in ["miniature-glider", "miniature-glider-small-wings", "grace"] {
        let o = run(&["vehicle", "check", name]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert_eq!(stdout(&o), format!("ok: {name} ({name})\n"));
        let o = run(&["vehicle", "show", name]);
        assert!(o.status.success() && stderr(&o).is_empty(), "{name}: {}", stderr(&o));
    }
    let d = tmpdir("identified");
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../glidefish/data/dissertation");
    for (i, args) in [
        vec![data.join("table_5_2_steady_spiral.csv").display().to_string(), "--fit".into(), "mw_rw3".into()],
        vec![
            data.join("table_4_1_steady_glide.csv").display().to_string(),
            "--select".into(),
            "wings=large".into(),
            "--fit".into(),
            "CD0".into(),
            "--fit".into(),
            "zcg_mass".into(),
            "--fit".into(),
            "CMP_alpha".into(),
            "--zcg-mass".into(),
            "4.2kg".into(),
        ],
    ]
    .into_iter()
    .enumerate()
    {
        let out = d.join(format!("identified{i}.toml"));
        let o = bin().arg("identify").args(&args).arg("--write-vehicle").arg(&out).output().unwrap();
        // a poor fit (exit 3, e.g. Table 4.1's large wings) still writes its vehicle file
        assert!(matches!(o.status.code(), Some(0 | 3)), "{}", stderr(&o));
        let o = run(&["vehicle", "check", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(!stdout(&o).contains("warning"), "{}", stdout(&o));
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// (name, exact scenario file, field, line, further parts of the message).
const SCENARIO_CASES: &[(&str, &str, &str, usize, &[&str])] = &[
    // exited 1 with no file, line or field
    ("max-step-negative", "duration = \"5s\"\n\n[integrator]\nmax_step = \"-1s\"\n", "integrator.max_step", 4, &["\"-1s\"", "at least 1e-6 s"]),
    ("rtol-1e-300", "duration = \"5s\"\n[integrator]\nrtol = 1e-300\n", "integrator.rtol", 3, &["1e-300", "[1e-14, 1]"]),
    ("rtol-above-1", "[integrator]\nrtol = 2.0\n", "integrator.rtol", 2, &["[1e-14, 1]"]),
    ("atol-zero", "[integrator]\natol = 0.0\n", "integrator.atol", 2, &["[1e-20, 1]"]),
    ("max-steps-huge", "[integrator]\nmax_steps = 1000000000000\n", "integrator.max_steps", 2, &["[1, 100000000]"]),
    ("max-steps-negative", "[integrator]\nmax_steps = -5\n", "integrator.max_steps", 2, &["[1, 100000000]"]),
    ("max-step-too-small-for-max-steps", "duration = \"100s\"\n[integrator]\nmax_step = \"1e-5s\"\nmax_steps = 1000\n", "integrator.max_step", 3, &["\"1e-5s\"", "needs 1e7 steps", "max_steps = 1000"]),
    // named neither line nor field
    ("duration-negative", "vehicle = \"miniature-glider\"\nduration = \"-5s\"\n", "duration", 2, &["\"-5s\"", "greater than 0 s"]),
    ("duration-huge", "duration = \"1e9s\"\n", "duration", 1, &["at most 1e7 s"]),
    ("sample-interval-zero", "\nsample_interval = \"0s\"\n", "sample_interval", 2, &["\"0s\"", "greater than 0 s"]),
    ("sample-interval-too-fine", "duration = \"100s\"\nsample_interval = \"1e-9s\"\n", "sample_interval", 2, &["at most 1e8"]),
    ("schedule-outside-actuator-range", "duration = \"5s\"\n[controls]\nm0 = [[\"0s\", \"30g\"],\n      [\"2s\", \"80g\"]]\n", "controls.m0[1]", 4, &["m0 = 80g is outside the actuator range", "[-50g, 50g]"]),
    ("constant-outside-actuator-range", "duration = \"5s\"\n[controls]\n\ntail = \"90deg\"\n", "controls.tail", 4, &["tail = 90deg is outside the actuator range"]),
    ("output-extension", "duration = \"5s\"\n[output]\ncsv = \"run.txt\"\n", "output.csv", 3, &["\"run.txt\"", ".csv, .parquet"]),
    ("plot-extension", "duration = \"5s\"\n[output]\nplot = \"run.jpg\"\n", "output.plot", 3, &["\"run.jpg\"", ".svg, .png, .pdf"]),
    ("vehicle-name", "duration = \"5s\"\nvehicle = \"no-such-glider\"\n", "vehicle", 2, &["\"no-such-glider\"", "built-in vehicles: miniature-glider"]),
    // accepted and ignored
    ("depth-limit-zero", "duration = \"5s\"\n[stop]\ndepth_limit = \"0m\"\n", "stop.depth_limit", 3, &["\"0m\"", "deeper than the starting depth 0 m"]),
    ("depth-limit-above-start", "[initial]\nposition = [\"0m\", \"0m\", \"10m\"]\n[stop]\ndepth_limit = \"5m\"\n", "stop.depth_limit", 4, &["deeper than the starting depth 10 m"]),
    // a wrong type names its field too
    ("wrong-type", "[integrator]\nrtol = \"tight\"\n", "integrator.rtol", 2, &["invalid type"]),
];

#[test]
fn bad_scenarios_exit_2_naming_file_line_and_field() {
    let d = tmpdir("scenarios");
    let mut failures = Vec::new();
    for (name, text, field, line, parts) in SCENARIO_CASES {
        let p = d.join(format!("{name}.toml"));
        std::fs::write(&p, text).unwrap();
        let path = p.to_str().unwrap();
        let o = bin().current_dir(&d).args(["simulate", path, "--quiet"]).output().unwrap();
        let err = stderr(&o);
        let mut bad = Vec::new();
        if o.status.code() != Some(2) {
            bad.push(format!("exit {:?}", o.status.code()));
        }
        if !err.contains(&format!("{path}:{line}: {field}")) {
            bad.push(format!("no {path}:{line}: {field}"));
        }
        for part in *parts {
            if !err.contains(part) {
                bad.push(format!("no {part:?}"));
            }
        }
        if !bad.is_empty() {
            failures.push(format!("{name}: {} in: {err}", bad.join("; ")));
        }
    }
    assert!(failures.is_empty(), "{} of {} cases:\n{}", failures.len(), SCENARIO_CASES.len(), failures.join("\n"));
    let _ = std::fs::remove_dir_all(&d);
}

/// The same limits for the flags.
#[test]
fn bad_simulate_flags_exit_2() {
    for (args, needle) in [
        (&["simulate", "--rtol", "1e-300", "--duration", "1s"][..], "--rtol 1e-300: must lie in [1e-14, 1]"),
        (&["simulate", "--atol", "10", "--duration", "1s"][..], "--atol 10: must lie in [1e-20, 1]"),
        (&["simulate", "--depth-limit", "0m", "--duration", "1s"][..], "--depth-limit 0m: must be deeper than the starting depth 0 m"),
        (&["simulate", "--plot", "run.jpg", "--duration", "1s"][..], "'--plot <PLOT>': run.jpg: unsupported figure format"),
    ] {
        let o = run(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
}
