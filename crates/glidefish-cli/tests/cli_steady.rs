//! `glidefish glide`, `spiral` and `sweep` end to end: formats, keys with units, exit codes.

use std::process::Command;

mod common;
use common::{json, run};

#[test]
fn spiral_json_has_the_keys_with_units() {
    let o = run(&["spiral", "--vehicle", "miniature-glider", "--m0", "30g", "--rp1", "0.5cm", "--tail", "45deg", "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    for k in [
        "theta_deg", "phi_deg", "w3_rad_s", "V_m_s", "alpha_deg", "beta_deg", "V_vertical_m_s", "R_m", "curvature_per_m",
        "torsion_per_m", "m0_kg", "r_p1_m", "tail_deg", "eigenvalues", "stable", "iterations", "residual_norm",
        "V_vertical_dissertation_m_s", "R_dissertation_m", "jacobian_condition", "start",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert!((v["theta_deg"].as_f64().unwrap() + 42.1281).abs() < 0.01);
    assert_eq!(v["stable"], serde_json::Value::Bool(true));
    let ev = v["eigenvalues"].as_array().unwrap();
    assert_eq!(ev.len(), 8);
    assert!(ev.iter().all(|z| z["re"].as_f64().unwrap() < 0.0 && z.get("im").is_some()));
}

#[test]
fn inverse_spiral_from_the_issue_example() {
    let o = run(&["spiral", "--curvature", "1.2/m", "--torsion", "1.07/m", "--speed", "0.264m/s", "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert!((v["curvature_per_m"].as_f64().unwrap() - 1.2).abs() < 1e-9);
    assert!((v["torsion_per_m"].as_f64().unwrap() - 1.07).abs() < 1e-9);
    assert!((v["V_m_s"].as_f64().unwrap() - 0.264).abs() < 1e-12);
    // near Table 5.2's first row (25 g, 0.3 cm, 45°), whose helix this roughly is
    assert!((v["m0_kg"].as_f64().unwrap() - 0.025).abs() < 0.003);
    assert!((v["tail_deg"].as_f64().unwrap() - 45.0).abs() < 3.0);
}

#[test]
fn glide_forward_inverse_and_csv() {
    let o = run(&["glide", "--vehicle", "miniature-glider", "--rp1", "0.5cm", "--m0", "30g", "--format", "json"]);
    assert!(o.status.success());
    let v = json(&o);
    for k in ["V_m_s", "alpha_deg", "theta_deg", "glide_angle_deg", "V_h_m_s", "V_v_m_s", "m0_kg", "r_p1_m", "eigenvalues", "stable", "iterations", "residual_norm"] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    let ga = v["glide_angle_deg"].as_f64().unwrap();
    let sp = v["V_m_s"].as_f64().unwrap();
    let o2 = run(&["glide", "--glide-angle", &format!("{ga}deg"), "--speed", &format!("{sp}m/s"), "--format", "json"]);
    assert!(o2.status.success(), "{}", String::from_utf8_lossy(&o2.stderr));
    let w = json(&o2);
    assert!((w["m0_kg"].as_f64().unwrap() - 0.030).abs() < 1e-9 && (w["r_p1_m"].as_f64().unwrap() - 0.005).abs() < 1e-9);
    let o3 = run(&["glide", "--rp1", "0.5cm", "--m0", "30g", "--format", "csv"]);
    let text = String::from_utf8_lossy(&o3.stdout);
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("vehicle,m0_kg,r_p1_m,V_m_s"));
    assert_eq!(lines.count(), 1);
}

#[test]
fn bad_requests_exit_2_and_failed_solves_exit_1() {
    // unreachable glide angle: JSON error object, exit 2
    let o = run(&["glide", "--glide-angle", "-3deg", "--speed", "0.2m/s", "--format", "json"]);
    assert_eq!(o.status.code(), Some(2));
    let v = json(&o);
    assert!(v["error"].as_str().unwrap().contains("admissible range"));
    assert_eq!(v["kind"], "bad_input");
    // tail angle outside the actuator range
    let o = run(&["spiral", "--m0", "30g", "--rp1", "0.5cm", "--tail", "80deg"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("actuator range"));
    // bare number
    let o = run(&["spiral", "--m0", "30", "--rp1", "0.5cm", "--tail", "45deg"]);
    assert_eq!(o.status.code(), Some(2));
    // neutral buoyancy
    let o = run(&["glide", "--m0", "0g", "--rp1", "0.5cm"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("neutral"));
    // a solve that cannot converge in one plain Newton step: exit 1 with the reason
    let o = run(&["spiral", "--m0", "30g", "--rp1", "0.5cm", "--tail", "45deg", "--plain-newton", "--max-iterations", "1", "--format", "json"]);
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v["kind"], "solve_failed");
    assert!(v["error"].as_str().unwrap().contains("did not converge"));
    {
        let o = &o;
        assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));
    }
}

#[test]
fn sweep_writes_every_point_and_a_plot() {
    let d = std::env::temp_dir().join(format!("glidefish-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let (csv, svg) = (d.join("s.csv"), d.join("s.svg"));
    let o = Command::new(env!("CARGO_BIN_EXE_glidefish"))
        .args(["sweep", "spiral", "--m0", "10g..40g:5g", "--rp1", "0.5cm", "--tail", "30deg..60deg:5deg", "--format", "csv"])
        .arg("--out")
        .arg(&csv)
        .arg("--plot")
        .arg(&svg)
        .args(["--x", "tail_deg", "--y", "R_m"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 49);
    // the chart labels its axes with symbol and unit
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.contains("R (m)") && svg_text.contains("tail angle δ (deg)"), "axis labels missing");
    let o = run(&["sweep", "glide", "--m0", "10g..50g:20g", "--rp1", "0.3cm..0.7cm:3", "--format", "json"]);
    assert!(o.status.success());
    assert_eq!(json(&o).as_array().unwrap().len(), 9);
    let o = run(&["sweep", "spiral", "--m0", "10..40:5", "--rp1", "0.5cm", "--tail", "45deg"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_sweep_longer_than_one_chain_is_the_same_for_any_thread_count() {
    // 1,100 points: two continuation chains of sweep::CHAIN = 1024, solved in parallel
    let args = ["sweep", "spiral", "--m0", "10g..40g:0.3g", "--rp1", "0.5cm", "--tail", "30deg..50deg:2deg", "--format", "csv"];
    let out = |threads: &str| common::bin().env("RAYON_NUM_THREADS", threads).args(args).output().unwrap();
    let (a, b) = (out("1"), out("2"));
    assert!(a.status.code() == b.status.code(), "{}", String::from_utf8_lossy(&b.stderr));
    assert_eq!(String::from_utf8_lossy(&a.stdout).lines().count(), 1 + 101 * 11);
    assert_eq!(a.stdout, b.stdout);
    // the same through the global --threads option
    let c = common::bin().args(["--threads", "2"]).args(args).output().unwrap();
    assert_eq!(a.stdout, c.stdout);
    let bad = common::bin().args(["--threads", "0"]).args(args).output().unwrap();
    assert_eq!(bad.status.code(), Some(2));
}

/// An unstable spiral has no slowest time constant: an empty CSV cell, JSON null and "none"
/// in the table, never "inf".
#[test]
fn an_unstable_spiral_has_no_time_constant() {
    let args = ["sweep", "spiral", "--m0", "10g", "--rp1", "0.5cm", "--tail", "55deg"];
    let csv = run(&[&args[..], &["--format", "csv"]].concat());
    assert!(csv.status.success(), "{}", String::from_utf8_lossy(&csv.stderr));
    let text = String::from_utf8(csv.stdout).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row = lines.next().unwrap();
    // the eigenvalue cell is quoted and holds commas: split around it
    let (before, after) = (row[..row.find('"').unwrap()].split(',').count() - 1, row[row.rfind('"').unwrap() + 2..].split(',').collect::<Vec<_>>());
    let i_eig = header.iter().position(|k| *k == "eigenvalues").unwrap();
    assert_eq!(before, i_eig);
    assert_eq!(header[i_eig + 1], "stable");
    assert_eq!(header[i_eig + 2], "slowest_time_constant_s");
    assert_eq!(after[0], "false", "this spiral is unstable: {row}");
    assert_eq!(after[1], "", "no time constant for an unstable spiral: {row}");
    let j = run(&["spiral", "--m0", "10g", "--rp1", "0.5cm", "--tail", "55deg", "--format", "json"]);
    let v = json(&j);
    assert_eq!(v["stable"], serde_json::Value::Bool(false));
    assert!(v["slowest_time_constant_s"].is_null());
    let t = run(&["spiral", "--m0", "10g", "--rp1", "0.5cm", "--tail", "55deg"]);
    let table = String::from_utf8(t.stdout).unwrap();
    let line = table.lines().find(|l| l.starts_with("slowest time constant")).unwrap();
    assert!(line.ends_with("none") && !table.contains("inf"), "{line}");
}
