//! `glidefish control run SCENARIO.toml` (issue 12): a closed loop described by a scenario
//! file, its regime report, its outputs and its errors.

mod common;
use common::{run, tmpdir};

const HEADING: &str = r#"vehicle = "grace"
duration = "60s"

[controls]
m0 = "40g"
r_p1 = "5mm"
tail = "0deg"

[controller]
kind = "heading"
period = "100ms"
k0 = 10
k1 = 10
k2 = 1
k3 = 0.01
boundary_layer = "20rad/s"
tail_limit = "15deg"

[sensors]
preset = "grace"
seed = 3
"#;

#[test]
fn a_heading_scenario_runs_and_reports_its_regime() {
    let d = tmpdir("control_run");
    let f = d.join("heading.toml");
    std::fs::write(&f, HEADING).unwrap();
    let csv = d.join("run.csv");
    let o = run(&["control", "run", f.to_str().unwrap(), "--out", csv.to_str().unwrap()]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{e}");
    println!("{e}");
    assert!(e.contains("L_g L_f h = -0.5347"), "{e}");
    assert!(e.contains("regime: converged"), "{e}");
    // one sample per controller tick: 60 s at 10 Hz
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count() - 1;
    assert_eq!(rows, 601);
    // JSON: the same run as one object, with the regime tag and its numbers
    let o = run(&["control", "run", f.to_str().unwrap(), "--format", "json", "-q"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["controller"], "heading");
    assert_eq!(v["regime"]["regime"], "converged");
    assert!(v["regime"]["settling_time_s"].as_f64().unwrap() > 0.0);
    assert_eq!(v["final"]["t_s"], 60.0);
    // the same seed gives the same run, bit for bit
    let again = run(&["control", "run", f.to_str().unwrap(), "--format", "json", "-q"]);
    assert_eq!(o.stdout, again.stdout);
}

#[test]
fn bad_controller_settings_exit_2_naming_the_line_and_field() {
    let d = tmpdir("control_bad");
    for (from, to, want) in [
        ("kind = \"heading\"", "kind = \"pid\"", "controller.kind = \"pid\": one of \"heading\", \"none\""),
        ("k0 = 10", "k0 = -1", ":12: controller.k0 = -1: must be positive"),
        ("tail_limit = \"15deg\"", "tail_limit = \"75deg\"", "controller.tail_limit = 75.0000 deg: at most the vehicle's tail range ±60.0000 deg"),
        ("boundary_layer = \"20rad/s\"", "boundary_layer = \"20m\"", "controller.boundary_layer"),
        ("period = \"100ms\"", "period = \"0.1us\"", "controller.period"),
        ("period = \"100ms\"", "period = \"2min\"", "controller.period = \"2min\": from 0.001 s to 60 s"),
    ] {
        let f = d.join("bad.toml");
        std::fs::write(&f, HEADING.replace(from, to)).unwrap();
        let o = run(&["control", "run", f.to_str().unwrap()]);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{to}: {e}");
        assert!(e.contains(want), "{to}: {e}");
    }
}

#[test]
fn without_a_controller_the_schedule_is_flown_through_the_sampled_loop() {
    let d = tmpdir("control_none");
    let f = d.join("none.toml");
    std::fs::write(&f, "vehicle = \"grace\"\nduration = \"10s\"\n[controller]\nkind = \"none\"\n").unwrap();
    let o = run(&["control", "run", f.to_str().unwrap(), "--format", "json", "-q"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["controller"], "none");
    assert!(v["regime"].is_null());
}

/// The README's example scenario: Grace's heading held through a 0.05 m/s cross current on
/// noisy instruments.
#[test]
fn the_example_scenario_converges() {
    let f = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/scenarios/heading-cross-current.toml");
    let o = run(&["control", "run", f, "--format", "json", "-q"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    println!("{}", serde_json::to_string_pretty(&v["regime"]).unwrap());
    assert_eq!(v["regime"]["regime"], "converged");
    // carried east by the current: 120 s × 0.05 m/s = 6 m, plus the start's turn
    let y = v["final"]["y_m"].as_f64().unwrap();
    assert!(y > 6.0, "y = {y} m");
}
