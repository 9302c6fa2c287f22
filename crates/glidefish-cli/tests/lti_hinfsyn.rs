//! `glidefish lti hinfsyn` end to end: SLICOT's SB10FD/SB10AD example (examples/lti/
//! hinfsyn-example.json), a fixed γ below the optimum (exit 1), and bad input (exit 2, named).

use std::process::Output;

mod common;
use common::{bin, json_ok, tmpdir};

fn example() -> String {
    format!("{}/../../examples/lti/hinfsyn-example.json", env!("CARGO_MANIFEST_DIR"))
}

fn run(text: &str, name: &str, extra: &[&str]) -> Output {
    let dir = tmpdir(&format!("hinfsyn-{name}"));
    let path = dir.join("plant.json");
    std::fs::write(&path, text).unwrap();
    bin().args(["lti", "hinfsyn"]).arg(&path).args(extra).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn the_slicot_example_reaches_its_published_optimum() {
    // SB10AD's optimum on this plant is γ = 10.184256; the iteration stops within 1e-4 of it
    // and builds the controller 1e-3 above (the defaults), so γ ∈ [10.184256, 10.184256·1.0011].
    let o = bin().args(["lti", "hinfsyn", &example()]).output().unwrap();
    let v = json_ok(&o);
    let g = v["gamma"].as_f64().unwrap();
    assert!((10.184256..=10.184256 * (1.0 + 1.1e-3)).contains(&g), "γ = {g}");
    assert!(v["closed_loop_norm"].as_f64().unwrap() < g);
    assert_eq!(v["controller"]["A"].as_array().unwrap().len(), 6);
    assert!(v["closed_loop_poles"].as_array().unwrap().iter().all(|z| z["re"].as_f64().unwrap() < 0.0));
}

#[test]
fn a_fixed_gamma_and_the_table() {
    // SB10FD's documentation runs the example at γ = 15
    let o = bin().args(["lti", "hinfsyn", &example(), "--gamma", "15", "--format", "table"]).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let t = String::from_utf8(o.stdout).unwrap();
    assert!(t.contains("γ                    1.5000000000e1"), "{t}");
    assert!(t.contains("controller u = K y: 6 states, 2 inputs, 2 outputs"), "{t}");
    // below the optimum there is no controller: exit 1, with the condition that failed
    let o = bin().args(["lti", "hinfsyn", &example(), "--gamma", "10"]).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no H∞ controller achieves γ = 1.000000e1"), "{}", stderr(&o));
}

#[test]
fn bad_input_is_named_with_exit_2() {
    let o = run(r#"{"A": [[-1]], "B": [[1, 1]], "C": [[1], [1]], "nmeas": 1}"#, "missing", &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("\"ncon\""), "{}", stderr(&o));
    // D12 = 0: the control does not reach the performance output
    let o = run(r#"{"A": [[-1]], "B": [[1, 1]], "C": [[1], [1]], "D": [[0, 0], [1, 0]], "nmeas": 1, "ncon": 1}"#, "d12", &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("D12"), "{}", stderr(&o));
    let o = bin().args(["lti", "hinfsyn", &example(), "--tolerance", "-1"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--tolerance -1: must be positive and finite"), "{}", stderr(&o));
}
