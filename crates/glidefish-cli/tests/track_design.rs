//! `glidefish track design` (issue 13, items 2 and 4): the H∞ tracking feedback at the
//! operating spiral, with the printed and the low-pass weights, its file, and its errors.

mod common;

use common::{json, json_ok, run, tmpdir};

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn the_printed_design_has_gamma_0_1_an_11th_order_controller_and_a_7th_order_reduction() {
    let dir = tmpdir("track-design-printed");
    let file = dir.join("k.json");
    let j = json_ok(&run(&["track", "design", "--out", file.to_str().unwrap()]));
    let g = j["gamma"].as_f64().unwrap();
    // the bound, within the γ tolerance (1e-4), and the controller built 1e-3 above it (docs/lti.md)
    assert!((0.1..=0.1 * (1.0 + 1e-4) * (1.0 + 1e-3)).contains(&g), "γ = {g}");
    assert_eq!(j["feedthrough_bound"].as_f64(), Some(0.1));
    assert_eq!(j["full_order"].as_u64(), Some(11));
    assert_eq!(j["reduced_order"].as_u64(), Some(7));
    assert_eq!(j["hankel_singular_values"].as_array().unwrap().len(), 11);
    assert_eq!(j["weights"], "printed");
    assert_eq!(j["outputs"], serde_json::json!(["phi", "theta", "v1"]));
    assert!((j["m0_kg"].as_f64().unwrap() - 0.03).abs() < 1e-15);
    assert_eq!(j["reduced_controller"]["A"].as_array().unwrap().len(), 7);
    assert_eq!(j["full_loop"]["stable"], true);
    // the controller file loads back
    let text = std::fs::read_to_string(&file).unwrap();
    let k = glidefish::tracking::controller::TrackingController::from_json(&text).unwrap();
    assert_eq!((k.controller.states(), k.controller.inputs(), k.controller.outputs()), (7, 3, 3));
    assert_eq!(k.nominal_inputs, [0.006, 0.03, 45f64.to_radians()]);
    // one key per line
    let o = run(&["track", "design"]);
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(out.lines().any(|l| l.starts_with("  \"gamma\": ")), "{out}");
}

#[test]
fn the_table_names_gamma_the_bound_and_the_controllers() {
    let o = run(&["track", "design", "--format", "table"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    for want in ["γ = 0.100", "feedthrough bound σ̄(D_w D_r) = 0.100000", "Hankel singular values", "full controller (order 11)", "reduced controller (order 7)", "m0 = 30.0000 g"] {
        assert!(out.contains(want), "{want}: {out}");
    }
}

#[test]
fn bad_input_is_named_and_exits_2() {
    for (args, want) in [
        (vec!["track", "design", "--outputs", "phi,gamma"], "--outputs: unknown output \"gamma\""),
        (vec!["track", "design", "--outputs", "phi,theta"], "the printed weights are for the outputs phi,theta,v1"),
        (vec!["track", "design", "--order", "12"], "--order 12: order 12: allowed 0 to 11"),
        (vec!["track", "design", "--m0", "300g"], "m0 = 300g is outside the actuator range"),
        (vec!["track", "design", "--m0", "30g", "--curvature", "1/m"], "not both"),
        (vec!["track", "design", "--curvature", "1/m"], "--torsion is required with the helix"),
        (vec!["track", "design", "--bandwidth", "1rad/s"], "give them with --weights low-pass"),
        (vec!["track", "design", "--weights", "low-pass", "--peak", "0.5"], "peak M = 0.5: allowed finite and above 1"),
        (vec!["track", "design", "--out", "k.txt"], "the controller file is JSON"),
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    }
    // under --format json the error is also a JSON object on standard output
    let o = run(&["track", "design", "--order", "12"]);
    assert_eq!(json(&o)["kind"], "bad_input");
}

#[test]
fn the_low_pass_design_is_a_real_one() {
    let j = json_ok(&run(&["track", "design", "--weights", "low-pass", "--order", "10"]));
    let g = j["gamma"].as_f64().unwrap();
    assert!((g - 0.76762).abs() < 1e-2 * 0.76762, "γ = {g} (python-control: 0.76762)");
    assert_eq!(j["feedthrough_bound"].as_f64(), Some(0.5));
    let lp = &j["low_pass"];
    assert_eq!(lp["peak"].as_f64(), Some(2.0));
    // the loop tracks up to about the asked ω_b = 4 × 0.0932 rad/s
    let asked = lp["bandwidth"].as_f64().unwrap();
    let got = j["full_loop"]["sensitivity_bandwidth"].as_f64().unwrap();
    assert!(got > 0.8 * asked && got < 1.5 * asked, "{got} vs {asked}");
    assert_eq!(j["reduced_loop"]["stable"], true);
}

#[test]
fn the_operating_spiral_by_its_helix() {
    // the default spiral's own helix gives the same controls back
    let j = json_ok(&run(&["track", "design", "--curvature", "0.9475961345097056/m", "--torsion", "0.7332648003704626/m", "--speed", "0.22381452235747473m/s"]));
    assert!((j["m0_kg"].as_f64().unwrap() - 0.03).abs() < 1e-9, "{}", j["m0_kg"]);
    assert!((j["tail_deg"].as_f64().unwrap() - 45.0).abs() < 1e-6, "{}", j["tail_deg"]);
    assert_eq!(j["output_units"], serde_json::json!(["rad", "rad", "m/s"]));
}
