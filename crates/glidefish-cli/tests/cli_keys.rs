//! Issue 15, defects 1, 2, 3 and 8: key columns that compare equal to the decimals the user
//! typed, human output in the units typed, one form of eigenvalues per format, hints that
//! do not guess a unit, and `--threads` only where it does something.
//!
//! Exact equality (`==`) is the point of defect 1: a pandas user writes
//! `df[df.tail_deg == 30]`, so every comparison of a key cell below is exact, no tolerance.

mod common;

use common::{bin, csv_cells, run, tmpdir};

/// A CSV text as a header and rows of cells (quoted cells may hold commas).
fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines().filter(|l| !l.is_empty());
    let header = csv_cells(lines.next().expect("a header line"));
    (header, lines.map(csv_cells).collect())
}

/// The cells of `column` read as numbers (empty cells left out).
fn column(text: &str, name: &str) -> Vec<f64> {
    let (header, rows) = parse_csv(text);
    let i = header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    rows.iter().filter(|r| !r[i].is_empty()).map(|r| r[i].parse::<f64>().unwrap_or_else(|e| panic!("{name} = {:?}: {e}", r[i]))).collect()
}

fn ok_stdout(args: &[&str]) -> String {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: exit {:?}: {}", o.status.code(), String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

/// Defect 1: `sweep` wrote tail_deg 29.999999999999996 and 49.99999999999999.
#[test]
fn sweep_keys_are_the_decimals_typed() {
    let csv = ok_stdout(&["sweep", "spiral", "--m0", "25g", "--rp1", "0.5cm", "--tail", "20deg..60deg:10deg", "--simulate", "never", "--format", "csv"]);
    assert_eq!(column(&csv, "tail_deg"), vec![20.0, 30.0, 40.0, 50.0, 60.0]);
    assert!(column(&csv, "m0_kg").iter().all(|&m| m == 0.025));
    assert!(column(&csv, "r_p1_m").iter().all(|&r| r == 0.005));
    let csv = ok_stdout(&["sweep", "glide", "--m0", "10g..40g:5g", "--rp1", "0.3cm..0.7cm:0.1cm", "--format", "csv"]);
    let m0 = column(&csv, "m0_kg");
    for want in [0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04] {
        assert_eq!(m0.iter().filter(|&&m| m == want).count(), 5, "m0_kg == {want}");
    }
    let rp1 = column(&csv, "r_p1_m");
    for want in [0.003, 0.004, 0.005, 0.006, 0.007] {
        assert_eq!(rp1.iter().filter(|&&r| r == want).count(), 7, "r_p1_m == {want}");
    }
}

/// Defect 1: `simulate` wrote t_s 0.30000000000000004.
#[test]
fn simulate_times_are_decimals() {
    let d = tmpdir("sim");
    let out = d.join("run.csv");
    let o = bin().args(["simulate", "--m0", "30g", "--rp1", "0.5cm", "--tail", "45deg", "--duration", "3s", "--out"]).arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(&out).unwrap();
    let t = column(&csv, "t_s");
    assert_eq!(t.len(), 31);
    for (i, t) in t.iter().enumerate() {
        // the decimal i/10 as Rust reads it from text: 0.3, not 3 × 0.1
        assert_eq!(*t, format!("{}.{}", i / 10, i % 10).parse::<f64>().unwrap(), "row {i}");
    }
    assert!(column(&csv, "tail_deg").iter().all(|&x| x == 45.0));
}

/// Defect 1: `newton-region` wrote phi_deg -30.000000000000004 (and -59.99999999999999).
#[test]
fn newton_region_grid_keys_are_decimals() {
    let d = tmpdir("nr");
    let out = d.join("nr.csv");
    let o = bin().args(["newton-region", "--vary", "phi=-80deg..80deg:5deg", "--vary", "theta=-20deg", "--quiet", "--out"]).arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(&out).unwrap();
    let phi = column(&csv, "phi_deg");
    assert_eq!(phi, (0..33).map(|i| (-80 + 5 * i) as f64).collect::<Vec<_>>());
    assert!(column(&csv, "theta_deg").iter().all(|&x| x == -20.0));
}

/// Defect 1: `basin` wrote time_s 38.300000000000004 (and phi0_deg -29.999999999999996): the
/// convergence time is a multiple of the 0.1 s check interval, written as that decimal.
#[test]
fn basin_times_and_keys_are_decimals() {
    let d = tmpdir("basin");
    let out = d.join("basin.csv");
    let o = bin().args(["basin", "--vary", "phi=-40deg..40deg:9", "--vary", "theta=-40deg", "--max-time", "150s", "--quiet", "--out"]).arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(&out).unwrap();
    assert_eq!(column(&csv, "phi0_deg"), vec![-40.0, -30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 40.0]);
    let times = column(&csv, "time_s");
    assert!(!times.is_empty());
    for t in times {
        // at most one decimal in the text, i.e. the nearest double to k/10
        assert_eq!(t, format!("{t:.1}").parse::<f64>().unwrap(), "time_s {t:?}");
    }
}

/// Defect 2: a human table shows the inputs in the units typed (it showed "m0 (kg) 0.025000");
/// CSV keeps the SI key.
#[test]
fn tables_show_the_units_typed() {
    let t = ok_stdout(&["glide", "--m0", "25g", "--rp1", "0.5cm"]);
    assert!(t.lines().any(|l| l.starts_with("m0 (g)") && l.trim_end().ends_with("25.000000")), "{t}");
    assert!(t.lines().any(|l| l.starts_with("r_p1 (cm)") && l.trim_end().ends_with("0.500000")), "{t}");
    let t = ok_stdout(&["spiral", "--m0", "25g", "--rp1", "3mm", "--tail", "45deg", "--single"]);
    assert!(t.lines().any(|l| l.starts_with("r_p1 (mm)") && l.trim_end().ends_with("3.000000")), "{t}");
    let csv = ok_stdout(&["glide", "--m0", "25g", "--rp1", "0.5cm", "--format", "csv"]);
    assert_eq!(column(&csv, "m0_kg"), vec![0.025]);
    let t = ok_stdout(&["sweep", "glide", "--m0", "10g,20g", "--rp1", "0.5cm"]);
    let head = t.lines().next().unwrap();
    assert!(head.contains("m0_g") && head.contains("r_p1_cm"), "{head}");
    assert!(t.lines().nth(1).unwrap().trim_start().starts_with("10.000000"), "{t}");
}

/// Defect 2: eigenvalues are `{"re", "im"}` in every JSON (lti wrote `[re, im]` pairs), and
/// exact in CSV (the cell had five decimals).
#[test]
fn eigenvalues_have_one_form_per_format() {
    let care = ok_stdout(&["lti", "care", "../../examples/lti/care-example.json"]);
    let v: serde_json::Value = serde_json::from_str(&care).unwrap();
    for z in v["eig_closed"].as_array().unwrap() {
        assert!(z["re"].is_f64() && z["im"].is_f64(), "{z}");
    }
    let spiral: serde_json::Value = serde_json::from_str(&ok_stdout(&["spiral", "--m0", "25g", "--rp1", "3mm", "--tail", "45deg", "--single", "--format", "json"])).unwrap();
    let ev = spiral["eigenvalues"].as_array().unwrap();
    assert!(ev.iter().all(|z| z["re"].is_f64() && z["im"].is_f64()));
    let csv = ok_stdout(&["spiral", "--m0", "25g", "--rp1", "3mm", "--tail", "45deg", "--single", "--format", "csv"]);
    let (header, rows) = parse_csv(&csv);
    let cell = &rows[0][header.iter().position(|h| h == "eigenvalues").unwrap()];
    // the first eigenvalue's real part, as JSON gives it, appears digit for digit in the cell
    let re = ev[0]["re"].as_f64().unwrap();
    assert!(cell.starts_with(&format!("{re:?}")), "{cell} vs {re:?}");
    // `lti care --help` names the keys the output has
    let help = ok_stdout(&["lti", "care", "--help"]);
    assert!(help.contains("sign_iterations") && help.contains("newton_steps"), "{help}");
    for key in ["sign_iterations", "newton_steps"] {
        assert!(v[key].is_u64(), "{key} in {v}");
    }
}

/// Defect 3: a bare number lists every unit instead of guessing one ("10 kg", "-80 rad").
#[test]
fn hints_list_the_choices() {
    let o = run(&["glide", "--m0", "10", "--rp1", "0.5cm"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("\"10kg\", \"10g\" or \"10mg\""), "{err}");
    assert!(!err.contains("e.g. \"10 kg\""), "{err}");
    let d = tmpdir("hint");
    let o = bin().args(["basin", "--vary", "phi=-80..80:5", "--out"]).arg(d.join("b.csv")).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("\"-80rad\" or \"-80deg\""), "{err}");
}

/// Defect 8: the range syntax is in the help, and `--threads` only on commands that use it.
#[test]
fn help_has_the_range_syntax_and_threads_only_where_used() {
    let h = ok_stdout(&["sweep", "spiral", "--help"]);
    // the long help puts each description on the lines below its flag
    let lines: Vec<&str> = h.lines().collect();
    for flag in ["--m0", "--rp1", "--tail", "--vehicle"] {
        let at = lines.iter().position(|l| l.trim_start().starts_with(flag)).unwrap_or_else(|| panic!("{flag} in {h}"));
        let text = lines[at + 1].trim();
        assert!(!text.is_empty() && !text.starts_with('-'), "{flag} has no description: {:?}", &lines[at..at + 2]);
        assert!(lines[at + 1..at + 4].join(" ").contains("e.g."), "{flag} has no example: {:?}", &lines[at..at + 4]);
    }
    assert!(h.contains("FROM..TO:STEP") && h.contains("10g..40g:5g"), "{h}");
    assert!(h.contains("--threads"), "{h}");
    for cmd in [&["simulate", "--help"][..], &["glide", "--help"], &["spiral", "--help"], &["lti", "care", "--help"]] {
        let h = ok_stdout(cmd);
        assert!(!h.contains("--threads"), "{cmd:?} offers --threads: {h}");
    }
    let o = run(&["--threads", "2", "glide", "--m0", "30g", "--rp1", "0.5cm"]);
    assert_eq!(o.status.code(), Some(2), "--threads on a one-thread command is refused");
    assert!(String::from_utf8_lossy(&o.stderr).contains("--threads"));
    let o = run(&["sweep", "glide", "--threads", "2", "--m0", "30g", "--rp1", "0.5cm", "--format", "csv"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Every key of a JSON value, with its path.
fn keys(v: &serde_json::Value, path: &str, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                out.push(format!("{path}.{k}"));
                keys(x, &format!("{path}.{k}"), out);
            }
        }
        serde_json::Value::Array(a) => a.iter().for_each(|x| keys(x, &format!("{path}[]"), out)),
        _ => {}
    }
}

/// Defect 2 (convention: angles in degrees): `heading run`, `track design`, `track run` and
/// `simulate` wrote angles in radians (`psi0_rad`, `steady_error_rad`, `tail_rad`,
/// `initial_theta_rad`, the spread's `angle_rad`) and keyless unit-less settings
/// (`epsilon`, `tail_limit`). No JSON key of theirs ends in `_rad` now (rates `_rad_s` do).
#[test]
fn json_reports_give_angles_in_degrees() {
    for args in [
        &["heading", "run", "--duration", "40s", "--format", "json"][..],
        &["track", "design", "--format", "json"],
        &["track", "run", "--law", "feedforward", "--duration", "20s", "--format", "json"],
        &["simulate", "--duration", "400s", "--format", "json"],
    ] {
        let v: serde_json::Value = serde_json::from_str(&ok_stdout(args)).unwrap_or_else(|e| panic!("{args:?}: {e}"));
        let mut all = Vec::new();
        keys(&v, "", &mut all);
        let rad: Vec<&String> = all.iter().filter(|k| k.ends_with("_rad")).collect();
        assert!(rad.is_empty(), "{args:?}: keys in radians: {rad:?}");
        for bare in [".settings.epsilon", ".settings.tail_limit", ".settings.reference"] {
            assert!(!all.iter().any(|k| k == bare), "{args:?}: {bare} without its unit");
        }
    }
}
