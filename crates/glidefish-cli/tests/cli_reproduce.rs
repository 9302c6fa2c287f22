//! `glidefish reproduce` end to end: every table runs and exits 0 in every format, JSON and
//! CSV parse, and the key numbers of docs/discrepancies.md hold.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn glidefish(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glidefish")).args(args).output().unwrap()
}

/// The repository's copy of the tables (the same files the library embeds).
fn reference_dir() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../glidefish/data/dissertation");
    assert!(p.join("table_5_2_steady_spiral.csv").exists(), "acceptance data {} is missing", p.display());
    p.display().to_string()
}

/// `reproduce WHAT --format FORMAT` with the tables built into glidefish (no --reference).
fn reproduce(what: &str, format: &str) -> Output {
    let o = glidefish(&["reproduce", what, "--format", format]);
    assert_eq!(o.status.code(), Some(0), "reproduce {what} --format {format}: {}", String::from_utf8_lossy(&o.stderr));
    o
}

fn json(what: &str) -> serde_json::Value {
    let o = reproduce(what, "json");
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(&o.stdout)))
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Split a CSV line with double-quoted cells (quotes doubled inside).
fn split_csv(line: &str) -> Vec<String> {
    let mut cells = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                cells.last_mut().unwrap().push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => cells.push(String::new()),
            (c, _) => cells.last_mut().unwrap().push(c),
        }
    }
    assert!(!quoted, "unbalanced quotes: {line}");
    cells
}

/// The CSV of one table: header and rows (comment lines skipped), all the same width.
fn csv_table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines().filter(|l| !l.starts_with('#') && !l.is_empty());
    let header = split_csv(lines.next().expect("a header"));
    let rows: Vec<Vec<String>> = lines.map(split_csv).collect();
    for r in &rows {
        assert_eq!(r.len(), header.len(), "row width: {r:?}");
    }
    (header, rows)
}

#[test]
fn every_table_runs_in_every_format() {
    for what in ["table-4.1", "table-4.2", "table-5.2"] {
        let t = reproduce(what, "table");
        let text = String::from_utf8_lossy(&t.stdout);
        assert!(text.starts_with(&format!("== {what} — ")), "{text}");
        assert!(text.contains("max |Δ|"));
        let j = json(what);
        assert_eq!(j["table"], what);
        assert!(j["failures"].as_array().unwrap().is_empty(), "{}", j["failures"]);
        assert!(!j["rows"].as_array().unwrap().is_empty());
        let c = reproduce(what, "csv");
        let (header, rows) = csv_table(&String::from_utf8_lossy(&c.stdout));
        assert_eq!(header.last().unwrap(), "flagged");
        // data rows, then the summary lines
        let n = j["rows"].as_array().unwrap().len();
        assert!(rows.len() > n);
        assert_eq!(rows[n][0], "max_abs_diff");
    }
    let all = json("all");
    let names: Vec<&str> = all["tables"].as_array().unwrap().iter().map(|t| t["table"].as_str().unwrap()).collect();
    assert_eq!(names, ["table-4.1", "table-4.2", "table-5.2"]);
    let c = reproduce("all", "csv");
    let text = String::from_utf8_lossy(&c.stdout).into_owned();
    let sections: Vec<&str> = text.split("\n# table-").skip(1).collect();
    assert_eq!(sections.len(), 2, "sections after the first");
    assert!(text.starts_with("# table-4.1: "));
    for part in text.split("\n\n") {
        csv_table(part);
    }
}

/// Table 5.2 against the tolerances (θ, φ 0.15°; ω3 0.002 rad/s; V 0.002 m/s; α 0.03°;
/// β 0.05°; the dissertation-variant V_vertical, R 0.005 m/s, 0.01 m except the typo row),
/// every spiral stable by both the true linearisation and the recipe (5.24), and the
/// identification of m_w·r_w3 within half a unit of the built-in value's last digit (0.0060).
#[test]
fn table_5_2_key_numbers() {
    let j = json("table-5.2");
    let s = &j["summary"];
    for (k, tol) in [
        ("max_abs_dtheta_deg", 0.15),
        ("max_abs_dphi_deg", 0.15),
        ("max_abs_dw3_rad_s", 0.002),
        ("max_abs_dV_m_s", 0.002),
        ("max_abs_dalpha_deg", 0.03),
        ("max_abs_dbeta_deg", 0.05),
        ("max_abs_dV_vertical_dissertation_m_s_without_flagged", 0.005),
        ("max_abs_dR_dissertation_m_without_flagged", 0.01),
    ] {
        assert!(f(&s[k]) <= tol, "{k} = {} > {tol}", s[k]);
    }
    // the physical vertical speed is smaller and the radius larger than the table's (v2 left
    // out there): the physically correct columns do not meet the dissertation's numbers
    assert!(f(&s["max_abs_dV_vertical_m_s_without_flagged"]) > 0.005);
    assert!(f(&s["max_abs_dR_m_without_flagged"]) > 0.01);
    // and the flagged typo row breaks even the dissertation's variant
    assert!(f(&s["max_abs_dV_vertical_dissertation_m_s"]) > 0.005);
    let rows = j["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 17);
    let flagged: Vec<(f64, f64, f64)> =
        rows.iter().filter(|r| r["flagged"] == true).map(|r| (f(&r["m0_kg"]), f(&r["r_p1_m"]), f(&r["delta_deg"]))).collect();
    // SI keys and values in JSON and CSV, exactly the decimals (issue 15, defect 2)
    assert_eq!(flagged, [(0.025, 0.007, 45.0)]);
    for r in rows {
        assert!(r["V_vertical_m_s"].as_f64().unwrap() < r["V_vertical_dissertation_m_s"].as_f64().unwrap(), "{r}");
        assert_eq!(r["stable"], true, "{r}");
        assert_eq!(r["stable_as_printed"], true, "{r}");
        assert!(f(&r["max_re_eigenvalue_per_s"]) < 0.0 && f(&r["slowest_time_constant_s"]) > 0.0);
    }
    let eig_note = j["notes"].as_array().unwrap().iter().find(|n| n.as_str().unwrap().starts_with("Eigenvalues at (25 g, 0.3 cm, 45°)"));
    assert!(eig_note.is_some(), "{}", j["notes"]);
    let id = &j["identification"].as_array().unwrap()[0];
    assert!(id["command"].as_str().unwrap().contains("--fit mw_rw3"));
    let p = &id["parameters"][0];
    assert_eq!(p["name"], "mw_rw3");
    assert_eq!(f(&p["vehicle_value"]), 0.006);
    assert!((f(&p["value"]) - 0.0060).abs() < 5e-5 && f(&p["standard_error"]) < 1e-6, "{p}");
}

/// Table 4.1: the printed coefficients do not reproduce it (degrees off), its own force
/// balance implies the printed C_L (except the flagged row) and a zero-angle drag of 0.583
/// (large) / 0.607 (small) — PARAMETERS.md's numbers, to their last digit (±0.0005) — and the
/// identification gives C_D0 near that while the pitch balance does not close.
#[test]
fn table_4_1_key_numbers() {
    let j = json("table-4.1");
    let rows = j["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 24);
    let s = &j["summary"];
    assert!(f(&s["max_abs_dtheta_g_deg"]) > 5.0, "the printed coefficients do not give Table 4.1");
    assert!(f(&s["max_abs_dCL_without_flagged"]) < 0.002, "the printed C_L law holds: {}", s["max_abs_dCL_without_flagged"]);
    for (wings, cd0) in [("large", 0.583), ("small", 0.607)] {
        let v: Vec<f64> = rows.iter().filter(|r| r["wings"] == wings && r["flagged"] == false).map(|r| f(&r["CD0_implied"])).collect();
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        assert!((mean - cd0).abs() <= 5e-4, "{wings}: implied C_D0 {mean}");
        let spread = v.iter().map(|x| (x - mean).abs()).fold(0.0, f64::max);
        assert!(spread < 0.002, "{wings}: the implied C_D0 is constant over the rows (spread {spread})");
    }
    let ids = j["identification"].as_array().unwrap();
    assert_eq!(ids.len(), 2);
    for (id, wings, cd0) in [(&ids[0], "large", 0.583), (&ids[1], "small", 0.607)] {
        assert!(id["command"].as_str().unwrap().contains(&format!("--select wings={wings}")));
        let p = id["parameters"].as_array().unwrap().iter().find(|p| p["name"] == "CD0").unwrap();
        assert!((f(&p["value"]) - cd0).abs() < 2.0 * f(&p["standard_error"]), "{wings}: {p}");
        assert!(f(&id["max_abs_residual_theta_g_deg"]) > 0.5, "{wings}: the pitch balance closes?");
    }
}

/// Table 4.2: the computed glide angle is scale-invariant (the same glide ratio at every
/// scale), the 1:1 row matches the table to its printed digits, and the table's index column
/// is V/(V_v·m0), not eq (4.14)'s V_h/(V_v·m0), at 1:1.
#[test]
fn table_4_2_key_numbers() {
    let j = json("table-4.2");
    let rows = j["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 6);
    let gr: Vec<f64> = rows.iter().map(|r| f(&r["glide_ratio"])).collect();
    assert!(gr.iter().all(|g| (g - gr[0]).abs() < 1e-9), "glide ratio depends on scale: {gr:?}");
    let one = rows.iter().find(|r| f(&r["scale"]) == 1.0).unwrap();
    assert!(f(&one["dV_h_m_s"]).abs() <= 0.005, "V_h printed 0.19: {}", one["dV_h_m_s"]);
    assert!(f(&one["dV_v_m_s"]).abs() <= 0.0005, "V_v printed 0.094: {}", one["dV_v_m_s"]);
    assert!(f(&one["dcost_index_as_printed_per_kg"]).abs() < 0.5, "{}", one["dcost_index_as_printed_per_kg"]);
    assert!(f(&one["dcost_index_per_kg"]).abs() > 5.0, "{}", one["dcost_index_per_kg"]);
    // the table's glide ratio falls with scale
    let gt: Vec<f64> = rows.iter().map(|r| f(&r["glide_ratio_table"])).collect();
    assert!(gt.windows(2).all(|w| w[1] < w[0]), "{gt:?}");
}

#[test]
fn figures_and_errors() {
    let d: PathBuf = std::env::temp_dir().join(format!("glidefish-cli-reproduce-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let o = glidefish(&["reproduce", "table-4.2", "--reference", &reference_dir(), "--plot", d.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for fig in ["fig_4_1_cost_index.svg", "fig_4_2_horizontal_speed.svg"] {
        let svg = std::fs::read_to_string(d.join(fig)).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("Table 4.2"), "{fig}");
    }
    let _ = std::fs::remove_dir_all(&d);
    let o = glidefish(&["reproduce", "all", "--reference", "/nonexistent-reference"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("reference directory not found"));
    let o = glidefish(&["reproduce", "table-4.1", "--reference", &reference_dir(), "--zcg-mass", "4.2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--zcg-mass"));
}

/// Without --reference the tables built into the library are used, and the identification's
/// equivalent command names the repository's copy; --reference DIR reads the CSVs in DIR
/// instead (a changed cell shows up in the output, a missing file is bad input).
#[test]
fn embedded_tables_and_reference_dir() {
    let embedded = String::from_utf8(reproduce("table-5.2", "csv").stdout).unwrap();
    assert!(embedded.contains("# identification: $ glidefish identify crates/glidefish/data/dissertation/table_5_2_steady_spiral.csv --fit mw_rw3"), "{embedded}");
    let dir = reference_dir();
    let o = glidefish(&["reproduce", "table-5.2", "--reference", &dir, "--format", "csv"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let copy = String::from_utf8(o.stdout).unwrap();
    assert_eq!(copy.replace(&dir, "crates/glidefish/data/dissertation"), embedded);

    let d: PathBuf = std::env::temp_dir().join(format!("glidefish-cli-reference-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let text = std::fs::read_to_string(Path::new(&dir).join("table_5_2_steady_spiral.csv")).unwrap();
    let changed = text.replacen("25,0.3,45,-44.5,", "25,0.3,45,-44.0,", 1);
    assert_ne!(changed, text);
    std::fs::write(d.join("table_5_2_steady_spiral.csv"), changed).unwrap();
    let o = glidefish(&["reproduce", "table-5.2", "--reference", d.to_str().unwrap(), "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(f(&j["rows"][0]["theta_deg_table"]), -44.0);
    let o = glidefish(&["reproduce", "table-4.1", "--reference", d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("table_4_1_steady_glide.csv"), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&d);
}
