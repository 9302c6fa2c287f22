//! issue 16: `identify --sigma theta=1e-320deg` exited 0, "converged" with χ² inf, and wrote
//! "standard error NaN" into a vehicle file marked identified. Now a σ whose 1/σ² overflows
//! is bad input (exit 2) naming the option or the file, line and column, the value and the
//! allowed range, and no vehicle file is written.

use std::path::Path;

mod common;
use common::{run, tmpdir};

fn table_5_2() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../glidefish/data/dissertation/table_5_2_steady_spiral.csv").display().to_string()
}

#[test]
fn a_tiny_sigma_flag_is_exit_2_and_writes_no_vehicle_file() {
    let dir = tmpdir("identify_tiny_sigma");
    let out = dir.join("fitted.toml");
    let o = run(&["identify", &table_5_2(), "--fit", "mw_rw3", "--sigma", "theta=1e-320deg", "--write-vehicle", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stdout: {}\nstderr: {err}", String::from_utf8_lossy(&o.stdout));
    assert!(err.contains("--sigma theta: 1e-320deg is") && err.contains("outside the range of a standard deviation, 1e-100 to 1e100 rad"), "{err}");
    assert!(o.stdout.is_empty(), "no report");
    assert!(!out.exists(), "no vehicle file");
    // JSON too: the error object, no result
    let o = run(&["identify", &table_5_2(), "--fit", "mw_rw3", "--sigma", "theta=1e-320deg", "--format", "json"]);
    assert_eq!(o.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["kind"], "bad_input", "{v}");
    assert!(v.get("chi_square").is_none() && v.get("parameters").is_none(), "{v}");
}

#[test]
fn a_tiny_sigma_column_names_the_file_line_and_column() {
    let dir = tmpdir("identify_tiny_sigma_column");
    let data = dir.join("obs.csv");
    std::fs::write(&data, "m0_g,r_p1_cm,delta_deg,theta_deg,sigma_theta_deg,V_m_s\n25,0.3,45,-44.5,0.05,0.264\n25,0.4,45,-46.8,1e-320,0.267\n").unwrap();
    let o = run(&["identify", data.to_str().unwrap(), "--fit", "mw_rw3"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("obs.csv:3: column theta_deg: the standard deviation") && err.contains("outside 1e-100 to 1e100 rad"), "{err}");
}

#[test]
fn an_ordinary_sigma_still_fits_with_finite_numbers() {
    let o = run(&["identify", &table_5_2(), "--fit", "mw_rw3", "--sigma", "theta=0.05deg", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
}
