//! `glidefish lti care` end to end: control form (with and without cross term), filter form,
//! stdin, table output, and the exit codes and messages for bad input and unsolvable problems.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Output, Stdio};

mod common;
use common::{bin};

/// Write `json` to a fresh file in the target dir and run `glidefish lti care FILE extra…`.
fn care(name: &str, json: &str, extra: &[&str]) -> Output {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_lti");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, json).unwrap();
    bin().args(["lti", "care"]).arg(&path).args(extra).output().unwrap()
}

fn stdout_json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(&o.stdout)))
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn matrix(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()).collect()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

#[test]
fn double_integrator_from_the_example_file() {
    // A = [0 1; 0 0], B = [0; 1], Q = I, R = 1: P = [√3 1; 1 √3], K = [1 √3],
    // eig(A − BK) = −√3/2 ± i/2 (closed form).
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/lti/care-example.json");
    let o = bin().args(["lti", "care", path]).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let v = stdout_json(&o);
    let s3 = 3f64.sqrt();
    let p = matrix(&v["P"]);
    assert_eq!((p.len(), p[0].len()), (2, 2));
    for (got, want) in [(p[0][0], s3), (p[0][1], 1.0), (p[1][0], 1.0), (p[1][1], s3)] {
        assert!(close(got, want, 1e-13), "P: {got} vs {want}");
    }
    let k = matrix(&v["K"]);
    assert_eq!((k.len(), k[0].len()), (1, 2));
    assert!(close(k[0][0], 1.0, 1e-13) && close(k[0][1], s3, 1e-13), "K = {k:?}");
    assert!(v["residual"].as_f64().unwrap() < 1e-12);
    let ev = v["eig_closed"].as_array().unwrap();
    assert_eq!(ev.len(), 2);
    let mut ims: Vec<f64> = ev
        .iter()
        .map(|z| {
            let z = z.as_object().unwrap();
            assert_eq!(z.len(), 2, "{{\"re\", \"im\"}} objects");
            assert!(close(z["re"].as_f64().unwrap(), -s3 / 2.0, 1e-13));
            z["im"].as_f64().unwrap()
        })
        .collect();
    ims.sort_by(f64::total_cmp);
    assert!(close(ims[0], -0.5, 1e-13) && close(ims[1], 0.5, 1e-13), "{ims:?}");
    assert_eq!(v["mode"], "control");
    assert!(v.get("H").is_none());
}

#[test]
fn cross_term_matches_the_scalar_closed_form() {
    // 2ap − (pb + s)²/r + q = 0, stabilising root p = (ar − bs + √((ar − bs)² + b²(qr − s²)))/b².
    let (a, b, q, r, s) = (0.7f64, -1.3f64, 2.0f64, 0.4f64, 0.5f64);
    let p = (a * r - b * s + ((a * r - b * s).powi(2) + b * b * (q * r - s * s)).sqrt()) / (b * b);
    let k = (b * p + s) / r;
    let o = care("cross", &format!(r#"{{"A": [[{a}]], "B": [[{b}]], "Q": [[{q}]], "R": {r}, "S": [[{s}]]}}"#), &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = stdout_json(&o);
    assert!(close(matrix(&v["P"])[0][0], p, 1e-13));
    assert!(close(matrix(&v["K"])[0][0], k, 1e-13));
    assert!(close(v["eig_closed"][0]["re"].as_f64().unwrap(), a - b * k, 1e-13));
    assert_eq!(v["eig_closed"][0]["im"].as_f64().unwrap(), 0.0);
}

#[test]
fn filter_mode_matches_the_closed_form_and_reads_stdin() {
    // scalar filter form 2ap − p²c²/r + q = 0 → p = r(a + √(a² + c²q/r))/c², H = pc/r.
    let (a, c, q, r) = (1.0f64, 2.0f64, 3.0f64, 0.5f64);
    let p = r * (a + (a * a + c * c * q / r).sqrt()) / (c * c);
    let json = format!(r#"{{"mode": "filter", "A": [[{a}]], "C": [[{c}]], "Q": [[{q}]], "R": [[{r}]]}}"#);
    let mut child =
        bin().args(["lti", "care", "-"]).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    child.stdin.take().unwrap().write_all(json.as_bytes()).unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let v = stdout_json(&o);
    assert_eq!(v["mode"], "filter");
    assert!(close(matrix(&v["P"])[0][0], p, 1e-13));
    assert!(close(matrix(&v["H"])[0][0], p * c / r, 1e-13));
    assert!(close(v["eig_closed"][0]["re"].as_f64().unwrap(), a - p * c * c / r, 1e-13));
    assert!(v.get("K").is_none());
}

#[test]
fn filter_mode_gain_has_one_column_per_output() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/lti/care-filter-example.json");
    let o = bin().args(["lti", "care", path]).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let v = stdout_json(&o);
    let h = matrix(&v["H"]);
    assert_eq!((h.len(), h[0].len()), (4, 1), "H is n×p");
    assert_eq!(v["eig_closed"].as_array().unwrap().len(), 4);
    assert!(v["eig_closed"].as_array().unwrap().iter().all(|z| z["re"].as_f64().unwrap() < 0.0));
    assert!(v["residual"].as_f64().unwrap() < 1e-10);
}

#[test]
fn table_format_is_for_people() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/lti/care-example.json");
    let o = bin().args(["lti", "care", path, "--format", "table"]).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let t = String::from_utf8_lossy(&o.stdout);
    assert!(t.contains("P =") && t.contains("K = R⁻¹(B'P+S') =") && t.contains("eigenvalues of A − BK"), "{t}");
    assert!(t.contains("1.732051"), "{t}");
    assert!(t.contains("-0.866025 + 0.500000i") || t.contains("-0.866025 - 0.500000i"), "{t}");
    let o = bin().args(["lti", "care", path, "--format", "csv"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "csv is not offered for matrices");
}

#[test]
fn no_stabilising_solution_exits_1_and_says_why() {
    // the unstable mode 1 of A is not reached by B
    let o = care("unstab", r#"{"A": [[1, 0], [0, -1]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": [[1]]}"#, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("no stabilising solution") && e.contains("not stabilisable"), "{e}");
    // JSON format also prints the error as JSON on stdout
    let v = stdout_json(&o);
    assert_eq!(v["kind"], "solve_failed");
    // filter form: undetectable unstable mode
    let o = care(
        "undet",
        r#"{"mode": "filter", "A": [[1, 0], [0, -1]], "C": [[0, 1]], "Q": [[1, 0], [0, 1]], "R": [[1]]}"#,
        &["--format", "table"],
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("not detectable"), "{}", stderr(&o));
    // Hamiltonian eigenvalues on the imaginary axis
    let o = care("axis", r#"{"A": [[0, 1], [-1, 0]], "B": [[0], [1]], "Q": [[0, 0], [0, 0]], "R": [[1]]}"#, &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("imaginary axis"), "{}", stderr(&o));
}

#[test]
fn bad_matrices_exit_2_naming_key_and_shape() {
    let cases: &[(&str, &str, &[&str])] = &[
        // wrong shapes, reported by the solver with both shapes
        ("b_rows", r#"{"A": [[1, 0], [0, 1]], "B": [[1], [0], [0]], "Q": [[1, 0], [0, 1]], "R": [[1]]}"#, &["B is 3×1", "must have 2 rows"]),
        ("q_shape", r#"{"A": [[1, 0], [0, 1]], "B": [[1], [0]], "Q": [[1]], "R": [[1]]}"#, &["Q is 1×1", "must be 2×2"]),
        ("r_shape", r#"{"A": [[1, 0], [0, 1]], "B": [[1], [0]], "Q": [[1, 0], [0, 1]], "R": [[1, 0], [0, 1]]}"#, &["R is 2×2", "must be 1×1"]),
        ("s_shape", r#"{"A": [[1, 0], [0, 1]], "B": [[1], [0]], "Q": [[1, 0], [0, 1]], "R": 1, "S": [[1, 0]]}"#, &["S is 1×2", "must be 2×1"]),
        ("a_square", r#"{"A": [[1, 0]], "B": [[1]], "Q": [[1]], "R": [[1]]}"#, &["A is 1×2", "must be square"]),
        ("c_cols", r#"{"mode": "filter", "A": [[1, 0], [0, 1]], "C": [[1, 0, 0]], "Q": [[1, 0], [0, 1]], "R": [[1]]}"#, &["C is 1×3", "must have 2 columns"]),
        ("empty", r#"{"A": [], "B": [[1]], "Q": [[1]], "R": [[1]]}"#, &["A is 0×0"]),
        // malformed matrices, reported by the reader with key, row and column
        ("missing", r#"{"A": [[1]], "B": [[1]], "Q": [[1]]}"#, &["\"R\" is missing"]),
        ("non_numeric", r#"{"A": [[1, 2], [3, "four"]], "B": [[1], [0]], "Q": [[1, 0], [0, 1]], "R": [[1]]}"#, &["\"A\"", "row 2, column 2", "not a number"]),
        ("ragged", r#"{"A": [[1, 2], [3]], "B": [[1], [0]], "Q": [[1, 0], [0, 1]], "R": [[1]]}"#, &["\"A\" is not rectangular", "row 2 has 1 entries but row 1 has 2"]),
        ("flat", r#"{"A": [[1]], "B": [1], "Q": [[1]], "R": [[1]]}"#, &["\"B\" is a flat array"]),
        ("null", r#"{"A": [[1]], "B": [[1]], "Q": null, "R": [[1]]}"#, &["\"Q\" is null, not a matrix"]),
        ("unknown", r#"{"A": [[1]], "B": [[1]], "Q": [[1]], "R": [[1]], "C": [[1]]}"#, &["unknown key \"C\"", "\"mode\": \"filter\""]),
        ("filter_b", r#"{"mode": "filter", "A": [[1]], "B": [[1]], "C": [[1]], "Q": [[1]], "R": [[1]]}"#, &["unknown key \"B\""]),
        ("mode", r#"{"mode": "kalman", "A": [[1]], "B": [[1]], "Q": [[1]], "R": [[1]]}"#, &["\"mode\" is \"kalman\"", "\"filter\""]),
        ("not_json", r#"{"A": [[1]], "#, &["not valid JSON"]),
        ("array", r#"[[1]]"#, &["expected a JSON object"]),
        ("huge", r#"{"A": [[1e999]], "B": [[1]], "Q": [[1]], "R": [[1]]}"#, &["not valid JSON"]),
        // weights that are not allowed
        ("r_indef", r#"{"A": [[1]], "B": [[1]], "Q": [[1]], "R": [[-1]]}"#, &["R must be positive definite"]),
        ("q_asym", r#"{"A": [[1, 0], [0, 1]], "B": [[1], [1]], "Q": [[1, 0.5], [0, 1]], "R": [[1]]}"#, &["Q must be symmetric"]),
    ];
    for (name, json, needles) in cases {
        let o = care(name, json, &["--format", "table"]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains(&format!("{name}.json")), "{name}: the message names the file: {e}");
        for n in *needles {
            assert!(e.contains(n), "{name}: expected {n:?} in {e}");
        }
        assert!(o.stdout.is_empty(), "{name}: nothing on stdout in table format");
    }
    // JSON format: the error is also a JSON object on stdout
    let o = care("json_err", r#"{"A": [[1]], "B": [[1]], "Q": [[1]]}"#, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stdout_json(&o)["kind"], "bad_input");
    let o = bin().args(["lti", "care", "/nonexistent/care.json"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("/nonexistent/care.json"));
}
