//! `glidefish lti lyap | hinfnorm | balred` end to end: the example files against closed forms,
//! stdin, the table format, and the exit codes and messages for bad input (exit 2, naming the
//! key or matrix) and for problems without a solution (exit 1).

use std::io::Write;
use std::process::{Output, Stdio};

mod common;
use common::{bin, json, json_ok, tmpdir};

fn example(name: &str) -> String {
    format!("{}/../../examples/lti/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Run `glidefish lti CMD FILE extra…` on `text` written to a fresh file.
fn lti(cmd: &str, name: &str, text: &str, extra: &[&str]) -> Output {
    let dir = tmpdir(&format!("{cmd}-{name}"));
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, text).unwrap();
    bin().args(["lti", cmd]).arg(&path).args(extra).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn matrix(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()).collect()
}

fn exit(o: &Output) -> Option<i32> {
    o.status.code()
}

#[test]
fn lyap_example_has_its_closed_form() {
    // A = [−1 1; 0 −2], Q = I: AᵀX + XA + I = 0 gives X = [1/2 1/6; 1/6 1/3]
    let o = bin().args(["lti", "lyap", &example("lyap-example.json")]).output().unwrap();
    let v = json_ok(&o);
    assert_eq!(v["equation"], "A'X + XA + Q = 0");
    let x = matrix(&v["X"]);
    for (got, want) in [(x[0][0], 0.5), (x[0][1], 1.0 / 6.0), (x[1][0], 1.0 / 6.0), (x[1][1], 1.0 / 3.0)] {
        assert!((got - want).abs() < 1e-15, "X: {got} vs {want}");
    }
    assert!(v["residual"].as_f64().unwrap() < 1e-15);
    // one key per line, like lti care
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 6);
    let t = bin().args(["lti", "lyap", &example("lyap-example.json"), "--format", "table"]).output().unwrap();
    assert!(t.status.success());
    assert!(String::from_utf8_lossy(&t.stdout).contains("relative residual"));
}

#[test]
fn lyap_errors() {
    let o = lti("lyap", "singular", r#"{"A": [[1, 0], [0, -1]], "Q": [[1, 0], [0, 1]]}"#, &[]);
    assert_eq!(exit(&o), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("Sylvester equation"), "{}", stderr(&o));
    assert_eq!(json(&o)["kind"], "solve_failed");
    let o = lti("lyap", "key", r#"{"A": -1, "W": 1}"#, &[]);
    assert_eq!(exit(&o), Some(2));
    assert!(stderr(&o).contains(r#"unknown key "W": lti lyap reads "A", "Q""#), "{}", stderr(&o));
    let o = lti("lyap", "asym", r#"{"A": [[-1, 0], [0, -1]], "Q": [[1, 2], [0, 1]]}"#, &[]);
    assert_eq!(exit(&o), Some(2));
    assert!(stderr(&o).contains("Q must be symmetric"), "{}", stderr(&o));
}

#[test]
fn hinfnorm_example_is_the_resonance_peak() {
    // 4/(s² + 0.2s + 4): ω = 2, ζ = 0.05; peak 1/(2ζ√(1 − ζ²)) at ω√(1 − 2ζ²); ‖G‖₂² = ω/(4ζ)
    let v = json_ok(&bin().args(["lti", "hinfnorm", &example("hinfnorm-example.json")]).output().unwrap());
    let z: f64 = 0.05;
    let peak = 1.0 / (2.0 * z * (1.0 - z * z).sqrt());
    let h = v["hinf_norm"].as_f64().unwrap();
    assert!((h - peak).abs() <= 1e-10 * peak, "{h} vs {peak}");
    let w = v["peak_frequency_rad_s"].as_f64().unwrap();
    assert!((w - 2.0 * (1.0 - 2.0 * z * z).sqrt()).abs() < 1e-6, "{w}");
    assert!(v["lower_bound"].as_f64().unwrap() <= h && v["upper_bound"].as_f64().unwrap() >= h);
    assert!((v["h2_norm"].as_f64().unwrap() - 10f64.sqrt()).abs() < 1e-13);
    assert_eq!(v["poles"].as_array().unwrap().len(), 2);
    let t = bin().args(["lti", "hinfnorm", &example("hinfnorm-example.json"), "--format", "table"]).output().unwrap();
    assert!(String::from_utf8_lossy(&t.stdout).contains("H∞ norm"));
}

#[test]
fn hinfnorm_reads_stdin_and_reports_feedthrough() {
    // 1/(s+1) + 2: D ≠ 0, the H2 norm is infinite (null); the H∞ norm 3 at DC; D omitted is zero
    let mut child = bin().args(["lti", "hinfnorm", "-"]).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    child.stdin.take().unwrap().write_all(br#"{"A": -1, "B": 1, "C": 1, "D": 2}"#).unwrap();
    let v = json_ok(&child.wait_with_output().unwrap());
    assert!((v["hinf_norm"].as_f64().unwrap() - 3.0).abs() < 1e-12);
    assert!(v["h2_norm"].is_null());
    // supremum at ω → ∞: peak frequency null, never inf
    let o = lti("hinfnorm", "hf", r#"{"A": -1, "B": 1, "C": 1, "D": -2}"#, &[]);
    let v = json_ok(&o);
    assert!(v["peak_frequency_rad_s"].is_null() && (v["hinf_norm"].as_f64().unwrap() - 2.0).abs() < 1e-12);
}

#[test]
fn hinfnorm_errors() {
    let o = lti("hinfnorm", "unstable", r#"{"A": [[-1, 0], [0, 0.5]], "B": [[1], [1]], "C": [[1, 1]]}"#, &[]);
    assert_eq!(exit(&o), Some(1));
    let e = stderr(&o);
    assert!(e.contains("the H∞ norm needs a stable system") && e.contains("0.500000") && e.contains("infinite norm"), "{e}");
    assert_eq!(json(&o)["kind"], "solve_failed");
    let o = lti("hinfnorm", "shape", r#"{"A": [[-1, 0], [0, -2]], "B": [[1]], "C": [[1, 1]]}"#, &[]);
    assert_eq!(exit(&o), Some(2));
    assert!(stderr(&o).contains("B is 1×1 but A is 2×2, so B must have 2 rows"), "{}", stderr(&o));
    let o = lti("hinfnorm", "missing", r#"{"A": -1, "B": 1}"#, &[]);
    assert_eq!(exit(&o), Some(2));
    assert!(stderr(&o).contains(r#""C" is missing: lti hinfnorm reads "A", "B", "C" and optionally "D""#), "{}", stderr(&o));
    let o = lti("hinfnorm", "entry", r#"{"A": -1, "B": [[1, "x"]], "C": 1}"#, &[]);
    assert_eq!(exit(&o), Some(2));
    assert!(stderr(&o).contains(r#""B": the entry at row 1, column 2 is a string"#), "{}", stderr(&o));
    assert_eq!(json(&o)["kind"], "bad_input");
}

#[test]
fn balred_example_meets_its_bound() {
    // G = Σ 1/(s + aᵢ), a = 1, 2, 5, 20: G(0) = 1.75; the reduced model's DC gain is within the bound
    let v = json_ok(&bin().args(["lti", "balred", &example("balred-example.json")]).output().unwrap());
    assert_eq!((v["states"].as_u64(), v["order"].as_u64(), v["unstable_states"].as_u64()), (Some(4), Some(2), Some(0)));
    let hsv: Vec<f64> = v["hankel_singular_values"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert_eq!(hsv.len(), 4);
    assert!(hsv.windows(2).all(|w| w[0] > w[1]));
    let bound = v["error_bound"].as_f64().unwrap();
    assert!((bound - 2.0 * (hsv[2] + hsv[3])).abs() < 1e-15);
    let (a, b, c) = (matrix(&v["A"]), matrix(&v["B"]), matrix(&v["C"]));
    // −C A⁻¹ B for the 2×2 reduced A
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let inv = [[a[1][1] / det, -a[0][1] / det], [-a[1][0] / det, a[0][0] / det]];
    let x = [inv[0][0] * b[0][0] + inv[0][1] * b[1][0], inv[1][0] * b[0][0] + inv[1][1] * b[1][0]];
    let dc = -(c[0][0] * x[0] + c[0][1] * x[1]);
    assert!((dc - 1.75).abs() <= bound, "DC gain {dc} vs 1.75 (bound {bound})");
    let t = bin().args(["lti", "balred", &example("balred-example.json"), "--format", "table"]).output().unwrap();
    assert!(String::from_utf8_lossy(&t.stdout).contains("discarded"));
}

#[test]
fn balred_keeps_unstable_modes_and_names_bad_orders() {
    let unstable = r#"{"A": [[-1, 0, 0], [0, -3, 0], [0, 0, 0.5]], "B": [[1], [1], [1]], "C": [[1, 1, 1]], "order": 2}"#;
    let v = json_ok(&lti("balred", "unstable", unstable, &[]));
    assert_eq!((v["order"].as_u64(), v["unstable_states"].as_u64()), (Some(2), Some(1)));
    assert_eq!(v["hankel_singular_values"].as_array().unwrap().len(), 2);
    let o = lti("balred", "too-low", &unstable.replace("\"order\": 2", "\"order\": 0"), &[]);
    assert_eq!(exit(&o), Some(2));
    assert!(stderr(&o).contains("order 0 is not possible: the system has 1 unstable modes, which are kept whole; choose an order from 1 to 3"), "{}", stderr(&o));
    let o = lti("balred", "too-high", &unstable.replace("\"order\": 2", "\"order\": 4"), &[]);
    assert_eq!(exit(&o), Some(2));
    assert!(stderr(&o).contains("choose an order from 0 to 3"), "{}", stderr(&o));
    let o = lti("balred", "not-int", &unstable.replace("\"order\": 2", "\"order\": 1.5"), &[]);
    assert_eq!(exit(&o), Some(2));
    assert!(stderr(&o).contains(r#""order" is 1.5 (a number), not a non-negative integer"#), "{}", stderr(&o));
    let o = lti("balred", "no-order", r#"{"A": -1, "B": 1, "C": 1}"#, &[]);
    assert_eq!(exit(&o), Some(2));
    assert!(stderr(&o).contains(r#""order" is missing: lti balred reads "A", "B", "C", "order" and optionally "D""#), "{}", stderr(&o));
    let o = lti("balred", "axis", r#"{"A": [[0, 1], [-1, 0]], "B": [[0], [1]], "C": [[1, 0]], "order": 1}"#, &[]);
    assert_eq!(exit(&o), Some(1));
    assert!(stderr(&o).contains("on the imaginary axis"), "{}", stderr(&o));
}
