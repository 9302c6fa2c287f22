//! Issue 16 end to end, "numerics that cannot hang" and the range grammar: every case runs
//! the binary with a wall-clock limit and kills it when the limit passes, so that a
//! regression to a hang fails the test instead of hanging the suite.

use std::io::Read;
use std::process::{Child, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{bin, tmpdir};

/// Exit code, stdout and stderr of `glidefish args…`, killed (and the test failed) after
/// `secs` seconds.
fn run_within(secs: u64, args: &[&str]) -> (i32, String, String) {
    let mut child: Child = bin().args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(secs) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("glidefish {} did not finish within {secs} s: a hang", args.join(" "));
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let (mut out, mut err) = (String::new(), String::new());
    child.stdout.take().unwrap().read_to_string(&mut out).unwrap();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    (status.code().unwrap_or(-1), out, err)
}

/// A copy of the built-in miniature glider with the line of `key` replaced.
fn vehicle_with(dir: &std::path::Path, key: &str, line: &str) -> String {
    let src = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../glidefish/vehicles/miniature-glider.toml")).unwrap();
    let text: Vec<String> = src.lines().map(|l| if l.split('=').next().unwrap().trim() == key { line.to_string() } else { l.to_string() }).collect();
    let p = dir.join(format!("{key}.toml"));
    std::fs::write(&p, text.join("\n") + "\n").unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn the_inverse_spiral_with_curvature_1e308_fails_without_hanging() {
    for damping in ["none", "line-search", "trust-region"] {
        let (code, _, err) = run_within(30, &["spiral", "--curvature", "1e308/m", "--torsion", "1.07/m", "--speed", "0.264m/s", "--damping", damping]);
        // an unreachable request is bad input (exit 2) that says what is reachable
        assert_eq!(code, 2, "{damping}: {err}");
        assert!(err.contains("non-finite residual or Jacobian") && err.contains("What it reaches"), "{damping}: {err}");
    }
}

#[test]
fn glides_of_a_subnormal_inertia_or_a_huge_mass_fail_without_hanging() {
    let d = tmpdir("vehicles");
    for (key, line) in [("J3", r#"J3 = { value = "1e-320 kg*m^2", provenance = "printed" }"#), ("m2", r#"m2 = { value = "1.7976931348623157e308 kg", provenance = "printed" }"#)] {
        let v = vehicle_with(&d, key, line);
        let (code, _, err) = run_within(30, &["glide", "--vehicle", &v, "--m0", "30g", "--rp1", "0.5cm"]);
        // exit 2 once vehicle files are validated for such values, exit 1 from the numerics
        assert!(code == 1 || code == 2, "{key}: exit {code}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn care_of_a_huge_matrix_is_an_answer_not_a_panic() {
    let d = tmpdir("care");
    let p = d.join("huge.json");
    std::fs::write(&p, r#"{"A":[[1e300,1e300],[1e300,1e300]],"B":[[1],[1]],"Q":[[1,0],[0,1]],"R":[[1]]}"#).unwrap();
    let (code, _, err) = run_within(30, &["lti", "care", p.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("not stabilisable") && !err.contains("panicked"), "{err}");
}

#[test]
fn care_of_a_controllable_pair_with_b_1e_minus_200_is_solved() {
    let d = tmpdir("care-scaled");
    let p = d.join("scaled.json");
    std::fs::write(&p, r#"{"A":[[0,1],[2,-1]],"B":[[0],[1e-200]],"Q":[[1,0],[0,1]],"R":[[1e-300]]}"#).unwrap();
    let (code, out, err) = run_within(30, &["lti", "care", p.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let k = v["K"][0].as_array().unwrap();
    assert!((k[0].as_f64().unwrap() / 4e200 - 1.0).abs() < 1e-9 && (k[1].as_f64().unwrap() / 2e200 - 1.0).abs() < 1e-9, "{out}");
}

#[test]
fn a_range_with_a_tiny_step_is_bad_input_in_every_format() {
    for format in ["table", "csv", "json"] {
        let (code, out, err) = run_within(30, &["sweep", "spiral", "--m0", "10g..40g:1e-30g", "--rp1", "5mm", "--tail", "45deg", "--format", format]);
        assert_eq!(code, 2, "{format}: {out} {err}");
        assert!(err.contains("--m0: range 10g..40g step 1e-30g gives 3e31 points; at most 10,000,000 allowed"), "{err}");
        assert!(!out.contains("0 points") && !err.contains("0 points,"), "{out} {err}");
    }
    let d = tmpdir("basin-range");
    let out = d.join("b.csv");
    let (code, _, err) = run_within(30, &["basin", "--vary", "phi=-20deg..20deg:1e-30deg", "--out", out.to_str().unwrap(), "-q"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--vary phi: range -20deg..20deg step 1e-30deg gives 4e31 points"), "{err}");
    assert!(!out.exists());
    // a grid whose point count overflows 64 bits
    let (code, _, err) = run_within(30, &["basin", "--vary", "phi=-80deg..80deg:10000000", "--vary", "theta=-80deg..80deg:10000000", "--vary", "v1=0.1m/s..0.2m/s:1000", "--out", out.to_str().unwrap(), "-q"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("at most 1,000,000,000 allowed"), "{err}");
}

#[test]
fn a_subnormal_check_interval_is_bad_input() {
    let d = tmpdir("basin-check");
    let out = d.join("b.csv");
    let (code, _, err) = run_within(30, &["basin", "--check-interval", "1e-320s", "--vary", "phi=-20deg..20deg:3", "--out", out.to_str().unwrap(), "-q"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--check-interval") && err.contains("1e-320"), "{err}");
}

#[test]
fn a_basin_summary_without_converged_starts_prints_no_nan() {
    let d = tmpdir("basin-none");
    let out = d.join("b.csv");
    // one second is too short to converge with a five-second dwell
    let (code, _, err) = run_within(60, &["basin", "--vary", "phi=-60deg..60deg:3", "--max-time", "1s", "--dwell", "1s", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let line = err.lines().find(|l| l.starts_with("basin:")).unwrap_or_else(|| panic!("{err}"));
    assert!(line.contains("0 of 3 starts converged") && line.contains("no convergence times") && !line.contains("NaN"), "{line}");
}

#[test]
fn newton_options_out_of_range_are_bad_input() {
    let (code, out, err) = run_within(30, &["spiral", "--m0", "30g", "--rp1", "5mm", "--tail", "45deg", "--tolerance", "1e308"]);
    assert_eq!(code, 2, "{out}");
    assert!(err.contains("--tolerance: 1e308 is outside the allowed range (from 1e-15 to 1e-3)"), "{err}");
    assert!(!out.contains("Newton iterations"), "{out}");
    let (code, _, err) = run_within(30, &["glide", "--m0", "30g", "--rp1", "5mm", "--max-iterations", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--max-iterations: 0 is outside the allowed range (from 1 to 10000)"), "{err}");
    let (code, _, err) = run_within(30, &["newton-region", "--vary", "phi=-20deg..20deg:3", "--max-iterations", "20000", "--out", std::env::temp_dir().join("glidefish-numerics-x.csv").to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--max-iterations: 20000"), "{err}");
}

#[test]
fn threads_are_bounded() {
    let (code, _, err) = run_within(30, &["--threads", "65535", "sweep", "glide", "--m0", "30g", "--rp1", "5mm"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("1..=256"), "{err}");
    let (code, _, err) = run_within(30, &["--threads", "256", "sweep", "glide", "--m0", "20g,30g", "--rp1", "4mm,5mm"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("4 points, 4 solved"), "{err}");
}

#[test]
fn a_negative_drag_simulation_fails_fast_with_the_collapse() {
    let d = tmpdir("negcd0");
    let v = vehicle_with(&d, "CD0", r#"CD0 = { value = "-0.45275", provenance = "printed" }"#);
    let out = d.join("run.csv");
    let t0 = Instant::now();
    let (code, _, err) = run_within(20, &["simulate", "--vehicle", &v, "--m0", "30g", "--rp1", "0.5cm", "--tail", "45deg", "--duration", "5s", "--out", out.to_str().unwrap()]);
    // exit 2 once vehicle files refuse a negative CD0; exit 1 from the integrator's collapse test
    assert!(code == 1 || code == 2, "{err}");
    if code == 1 {
        assert!(err.contains("step size collapsed") && !err.contains("gave up after"), "{err}");
    }
    assert!(t0.elapsed() < Duration::from_secs(10), "{:?}", t0.elapsed());
}
