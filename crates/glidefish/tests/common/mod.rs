//! Shared by the Python oracle tests: whether python3 with the needed packages is there, the
//! round trip of a JSON document through a Python script, and matrices as JSON row lists.
#![allow(dead_code)] // each test binary uses some of these

use std::io::Write;
use std::process::{Command, Stdio};

use nalgebra::DMatrix;

/// Why `python3 -c "import <imports>"` cannot run, if it cannot (`imports` e.g.
/// `"numpy, scipy.linalg"`). The oracle tests print this and skip.
pub fn python_unavailable(imports: &str) -> Option<String> {
    match Command::new("python3").args(["-c", &format!("import {imports}")]).output() {
        Err(e) => Some(format!("python3 not found ({e})")),
        Ok(o) if !o.status.success() => Some(format!(
            "python3 cannot import {imports} ({})",
            String::from_utf8_lossy(&o.stderr).trim().lines().last().unwrap_or("")
        )),
        Ok(_) => None,
    }
}

/// Run `python3 -c script` with `input` as JSON on its standard input and read the JSON it
/// prints (panics with the script's stderr, naming `what`, when it fails).
pub fn python_json(script: &str, input: &serde_json::Value, what: &str) -> serde_json::Value {
    let mut child = Command::new("python3")
        .args(["-c", script])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("python3 runs");
    child.stdin.take().unwrap().write_all(serde_json::to_string(input).unwrap().as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "the {what} script failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// A matrix as a JSON list of rows.
pub fn rows(m: &DMatrix<f64>) -> serde_json::Value {
    serde_json::Value::Array(m.row_iter().map(|r| serde_json::json!(r.iter().copied().collect::<Vec<f64>>())).collect())
}

/// A `nrows` × `ncols` matrix from a JSON list of rows (empty shapes allowed).
pub fn from_rows(v: &serde_json::Value, nrows: usize, ncols: usize) -> DMatrix<f64> {
    let r: Vec<Vec<f64>> =
        v.as_array().unwrap().iter().map(|row| row.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()).collect();
    if nrows == 0 || ncols == 0 {
        return DMatrix::zeros(nrows, ncols);
    }
    DMatrix::from_fn(nrows, ncols, |i, j| r[i][j])
}
