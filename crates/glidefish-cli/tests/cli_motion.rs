//! `glidefish simulate` reports the long-time motion class (issue 11, item 6) in its text
//! summary and in `--format json`.

mod common;
use common::{bin, json_ok, run};

fn stderr_of(args: &[&str]) -> String {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{args:?}: {err}");
    err
}

fn simulate(m0: &str, rp1: &str, tail: &str) -> String {
    stderr_of(&["simulate", "--m0", m0, "--rp1", rp1, "--tail", tail, "--duration", "600s"])
}

#[test]
fn steady_spiral_is_reported_with_its_settling_time() {
    let err = simulate("15g", "0.3cm", "45deg");
    // the existing lines are unchanged, the class follows them
    let lines: Vec<&str> = err.lines().collect();
    assert!(lines[0].starts_with("miniature-glider: simulated 600.000 s (duration reached);"), "{err}");
    assert!(lines[1].starts_with("final: depth 104.7997 m, theta -61.9741 deg, phi -48.4743 deg, V 0.22032 m/s"), "{err}");
    assert_eq!(lines[2], "long-time motion: steady spiral (theta -61.97 deg, phi -48.47 deg, V 0.2203 m/s, w3 0.5519 rad/s, settled by t = 256.3 s)");
    let err = simulate("27g", "0.2cm", "52.5deg");
    assert!(err.contains("long-time motion: steady spiral (theta -42.93 deg, phi -38.51 deg, V 0.2701 m/s"), "{err}");
}

#[test]
fn tumbling_and_not_settled_are_named() {
    let err = simulate("17g", "0.2cm", "57.5deg");
    assert!(err.contains("long-time motion: tumbling: rolls over at t = 444.5 s, 27 roll-overs, 0 pitch-overs, mean speed 0.0724 m/s"), "{err}");
    let err = simulate("7g", "0.4cm", "50deg");
    assert!(err.contains("long-time motion: not settled within 600.0 s (still changing: angle spread 1.39e-1 deg (tolerance 5.730e-3 deg)"), "{err}");
}

#[test]
fn limit_cycle_is_reported_with_its_shooting_orbit() {
    let err = simulate("-10g", "0cm", "30deg");
    assert!(err.contains("long-time motion: periodic (period 24.413 s; amplitude phi 8.823 deg, theta 5.860 deg, V 0.00395 m/s;"), "{err}");
    assert!(err.contains("periodic orbit by shooting: period 24.41287 s, Floquet multipliers |mu| <= 0.7215 besides the trivial 1"), "{err}");
    assert!(err.contains("orbitally stable"), "{err}");
}

#[test]
fn json_summary_carries_the_final_sample_and_the_class() {
    let out = run(&["simulate", "--m0", "15g", "--rp1", "0.3cm", "--tail", "45deg", "--duration", "600s", "--format", "json"]);
    let j = json_ok(&out);
    assert_eq!(j["vehicle"], "miniature-glider");
    assert_eq!(j["simulated_s"], 600.0);
    assert!((j["final"]["theta_deg"].as_f64().unwrap() + 61.9741).abs() < 1e-4, "{j}");
    assert_eq!(j["motion"]["class"], "steady_spiral");
    assert!((j["motion"]["phi_deg"].as_f64().unwrap() + 48.4743).abs() < 1e-4, "{j}");
    assert_eq!(j["motion"]["settled_at_s"], 256.3);
    // the text summary is still on standard error
    assert!(String::from_utf8_lossy(&out.stderr).contains("long-time motion: steady spiral"));

    let j = json_ok(&run(&["simulate", "--m0", "-10g", "--rp1", "0cm", "--tail", "30deg", "--duration", "600s", "--format", "json", "--quiet"]));
    assert_eq!(j["motion"]["class"], "periodic");
    assert_eq!(j["motion"]["orbit"]["stable"], true);
    assert_eq!(j["motion"]["orbit"]["floquet_multipliers"].as_array().unwrap().len(), 8);
}

#[test]
fn scheduled_controls_are_not_classified() {
    let d = common::tmpdir("motion_schedule");
    let sc = d.join("step.toml");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/scenarios/rp1-step.toml")).unwrap();
    // outputs into the temporary folder
    let text: String = text.lines().filter(|l| !l.trim_start().starts_with("csv") && !l.trim_start().starts_with("plot")).collect::<Vec<_>>().join("\n");
    std::fs::write(&sc, text).unwrap();
    let out = bin().arg("simulate").arg(&sc).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("long-time motion: controls change: not classified"), "{err}");
    let out = bin().arg("simulate").arg(&sc).args(["--format", "json", "--quiet"]).output().unwrap();
    let j = json_ok(&out);
    assert_eq!(j["motion"]["class"], "not_classified");
    assert_eq!(j["motion"]["reason"], "controls change");
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn too_short_runs_say_why_and_json_to_stdout_twice_is_refused() {
    let err = stderr_of(&["simulate", "--duration", "1s"]);
    assert!(err.contains("long-time motion: not classified: the trajectory is too short to classify"), "{err}");
    let out = run(&["simulate", "--format", "json", "--out", "-"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--format json"));
}
