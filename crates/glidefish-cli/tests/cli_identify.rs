//! `glidefish identify` end to end: Table 5.2 gives m_w·r_w3, Table 4.1 gives its drag, a
//! synthetic data set is recovered, the vehicle file is written, and bad requests get a clear
//! message and the right exit code.

use std::path::Path;
use std::process::{Command, Output};

mod common;
use common::{json_ok, tmpdir};

fn glidefish(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glidefish")).args(args).output().unwrap()
}

fn reference(file: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../glidefish/data/dissertation").join(file);
    assert!(p.exists(), "acceptance data {} is missing", p.display());
    p.display().to_string()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn param<'a>(v: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    v["parameters"].as_array().unwrap().iter().find(|p| p["name"] == name).unwrap_or_else(|| panic!("no parameter {name}"))
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The issue's acceptance: m_w·r_w3 from Table 5.2's states, compared with the built-in 0.0060.
/// Measured: 0.00600124 ± 1.3e-7 kg·m, reduced chi-square 0.70 over 101 degrees of freedom.
/// Tolerance: the built-in value is printed as 0.0060, so agreement means within half a unit
/// of its last digit (5e-5 kg·m); the standard error counts only the table's rounding, so it is
/// asserted small (< 1e-6) rather than used as the tolerance; a reduced chi-square of order one
/// (rounding alone gives about 1/3) says the model explains the table to its printed digits.
#[test]
fn table_5_2_recovers_mw_rw3_and_reports_the_built_in_value() {
    let v = json_ok(&glidefish(&["identify", &reference("table_5_2_steady_spiral.csv"), "--fit", "mw_rw3", "--format", "json"]));
    let p = param(&v, "mw_rw3");
    assert_eq!(p["unit"], "kg*m");
    assert_eq!(f(&p["vehicle_value"]), 0.006, "the built-in value is reported beside the fit");
    let value = f(&p["value"]);
    assert!((value - 0.0060).abs() < 5e-5, "fitted {value}");
    let se = f(&p["standard_error"]);
    assert!(se > 0.0 && se < 1e-6, "s.e. {se}");
    assert!(f(&p["standard_error_unscaled"]) > 0.0);
    let s2 = f(&v["reduced_chi_square"]);
    assert!(s2 > 0.2 && s2 < 2.0, "reduced chi-square {s2}");
    assert_eq!(v["degrees_of_freedom"], 101);
    assert_eq!(v["rows"], 17);
    assert_eq!(v["kind"], "spiral");
    assert_eq!(v["fitted_outputs"], serde_json::json!(["theta_deg", "phi_deg", "w3_rad_s", "V_m_s", "alpha_deg", "beta_deg"]));
    assert_eq!(v["not_fitted_columns"], serde_json::json!(["V_vertical_m_s", "R_m"]));
    assert!(["gradient", "step", "chi_square", "exact_fit"].contains(&v["convergence"].as_str().unwrap()));
    assert!(v["iterations"].as_u64().unwrap() <= 20);
    let res = v["residuals"].as_array().unwrap();
    assert_eq!(res.len(), 102);
    for r in res {
        // residual = (predicted − observed) in the output's display unit, and = normalised·σ
        let (o, p, r_, s, n) = (f(&r["observed"]), f(&r["predicted"]), f(&r["residual"]), f(&r["sigma"]), f(&r["normalised"]));
        assert!((p - o - r_).abs() < 1e-9 * (1.0 + o.abs()), "{r}");
        assert!((n * s - r_).abs() < 1e-12 + 1e-9 * r_.abs(), "{r}");
        assert!(r["line"].as_u64().unwrap() >= 7 && r.get("tail_deg").is_some() && r.get("m0_kg").is_some());
        assert!(n.abs() < 10.0, "no residual of the states is extreme: {r}");
    }
    let first = &res[0];
    assert_eq!(first["output"], "theta_deg");
    assert_eq!(first["unit"], "deg");
    assert_eq!(f(&first["observed"]), -44.5);
    assert!((f(&first["sigma"]) - 0.05).abs() < 1e-12);

    // the table format shows both values and the residuals per row
    let o = glidefish(&["identify", &reference("table_5_2_steady_spiral.csv"), "--fit", "mw_rw3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t = String::from_utf8_lossy(&o.stdout);
    let line = t.lines().find(|l| l.starts_with("mw_rw3")).unwrap();
    assert!(line.contains("kg*m") && line.contains("0.006 ") && line.contains("0.00600"), "{line}");
    assert!(t.contains("reduced chi-square") && t.contains("converged:"), "{t}");
    assert_eq!(t.lines().filter(|l| l.trim_start().starts_with(|c: char| c.is_ascii_digit())).count(), 17, "{t}");
}

/// CSV output: three `#` sections, each a header and rows of the same width.
#[test]
fn csv_format_has_parameters_fit_and_residuals() {
    let o = glidefish(&["identify", &reference("table_5_2_steady_spiral.csv"), "--fit", "mw_rw3", "--fit", "CMY_beta", "--format", "csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let sections: Vec<&str> = text.split("\n\n").collect();
    assert_eq!(sections.len(), 3, "{text}");
    let parse = |s: &str| -> (String, Vec<String>, Vec<Vec<String>>) {
        let mut lines = s.lines();
        let name = lines.next().unwrap().to_string();
        let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
        let rows: Vec<Vec<String>> = lines.filter(|l| !l.is_empty()).map(|l| l.split(',').map(String::from).collect()).collect();
        for r in &rows {
            assert_eq!(r.len(), header.len(), "{s}");
        }
        (name, header, rows)
    };
    let (n, h, rows) = parse(sections[0]);
    assert_eq!(n, "# parameters");
    assert_eq!(h, ["name", "unit", "vehicle_value", "start", "value", "standard_error", "standard_error_unscaled"]);
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0][0], "mw_rw3");
    assert_eq!(rows[1][0], "CMY_beta");
    assert_eq!(rows[1][1], "m/rad");
    assert!((rows[0][4].parse::<f64>().unwrap() - 0.006).abs() < 5e-5);
    let (n, h, rows) = parse(sections[1]);
    assert_eq!(n, "# fit");
    assert_eq!(rows.len(), 1);
    let dof = h.iter().position(|c| c == "degrees_of_freedom").unwrap();
    assert_eq!(rows[0][dof], "100");
    let (n, h, rows) = parse(sections[2]);
    assert_eq!(n, "# residuals");
    assert_eq!(rows.len(), 102);
    let out = h.iter().position(|c| c == "output").unwrap();
    assert_eq!(rows[5][out], "beta_deg");
}

/// What Table 4.1 implies, one wing set at a time. Fitting C_D0 with the pitch balance's free
/// constants (M of eq 4.10, C_MP^α) gives the zero-angle drag that the table's own force balance
/// implies (`reproduce table-4.1`, column CD0_implied), far from the printed §3.2.2 value; and
/// even at the best fit the pitch balance does not close (glide-angle residuals of degrees).
/// Measured: large 0.580 ± 0.021 (force balance 0.5829), small 0.610 ± 0.012 (0.6073); largest
/// |Δθ_g| 1.61° and 1.06°. Tolerances: agreement within 2 standard errors (scaled by the misfit
/// s², so they include the model error), the printed value more than 5 away; "does not close"
/// = a largest glide-angle residual above 0.5°, 10⁴ times the table's rounding.
#[test]
fn table_4_1_implies_more_drag_and_no_closing_pitch_balance() {
    let table = reference("table_4_1_steady_glide.csv");
    let repro = json_ok(&glidefish(&["reproduce", "table-4.1", "--reference", &reference(""), "--format", "json"]));
    for (wings, vehicle, printed) in [("large", "miniature-glider", 0.45275), ("small", "miniature-glider-small-wings", 0.44724)] {
        let rows: Vec<&serde_json::Value> =
            repro["rows"].as_array().unwrap().iter().filter(|r| r["wings"] == wings && r["flagged"] == false).collect();
        let implied = rows.iter().map(|r| f(&r["CD0_implied"])).sum::<f64>() / rows.len() as f64;
        let o = glidefish(&[
            "identify", &table, "--select", &format!("wings={wings}"), "--vehicle", vehicle, "--fit", "CD0", "--fit", "zcg_mass", "--fit",
            "CMP_alpha", "--zcg-mass", "4.2kg", "--format", "json",
        ]);
        // the pitch balance does not close: a poor fit, exit 3 after the full report
        assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["verdict"], "poor_fit");
        assert_eq!(v["rows"], 12);
        assert_eq!(v["kind"], "glide");
        assert_eq!(v["fitted_outputs"], serde_json::json!(["V_m_s", "alpha_deg", "theta_g_deg"]));
        let cd0 = param(&v, "CD0");
        assert_eq!(f(&cd0["vehicle_value"]), printed);
        let (value, se) = (f(&cd0["value"]), f(&cd0["standard_error"]));
        assert!((value - implied).abs() < 2.0 * se, "{wings}: fit {value} ± {se}, force balance {implied}");
        assert!(value - printed > 5.0 * se, "{wings}: fit {value} ± {se}, printed {printed}");
        let worst = v["residuals"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|r| r["output"] == "theta_g_deg")
            .map(|r| f(&r["residual"]).abs())
            .fold(0.0, f64::max);
        assert!(worst > 0.5, "{wings}: largest glide-angle residual {worst}°");
        assert!(v["residuals"].as_array().unwrap().iter().all(|r| r.get("z_cg_m").is_some()));
        assert!((f(&v["zcg_mass_kg"]) - f(&param(&v, "zcg_mass")["value"])).abs() < 1e-12);
    }
}

/// A synthetic data set written by `glidefish spiral` for a glider with m_w·r_w3 = 0.0063 kg·m
/// (columns in other units and σ columns) is fitted from the built-in 0.0060 and gives 0.0063
/// back to 1e-6 relative (the spirals are printed with 17 digits, σ = 1e-4 of each unit).
#[test]
fn synthetic_spirals_are_recovered_through_the_cli() {
    let d = tmpdir("synthetic");
    let src = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../glidefish/vehicles/miniature-glider.toml")).unwrap();
    assert!(src.contains(r#"value = "0.0060 kg*m""#));
    let truth = d.join("truth.toml");
    std::fs::write(&truth, src.replace(r#"value = "0.0060 kg*m""#, r#"value = "0.0063 kg*m""#)).unwrap();
    let mut csv = String::from("# synthetic\nlabel,m0_kg,r_p1_mm,tail_rad,theta_rad,sigma_theta_rad,V_cm_s,sigma_V_cm_s,w3_deg_s,sigma_w3_deg_s\n");
    for (m0, rp1, tail) in [(20.0f64, 0.4f64, 40.0f64), (30.0, 0.5, 45.0), (35.0, 0.6, 50.0), (25.0, 0.5, 55.0)] {
        let v = json_ok(&glidefish(&[
            "spiral", "--vehicle", truth.to_str().unwrap(), "--m0", &format!("{m0}g"), "--rp1", &format!("{rp1}cm"), "--tail",
            &format!("{tail}deg"), "--format", "json",
        ]));
        csv.push_str(&format!(
            "run {m0},{:?},{:?},{:?},{:?},1e-4,{:?},1e-4,{:?},1e-4\n",
            m0 * 1e-3,
            rp1 * 10.0,
            tail.to_radians(),
            f(&v["theta_deg"]).to_radians(),
            f(&v["V_m_s"]) * 100.0,
            f(&v["w3_rad_s"]).to_degrees()
        ));
    }
    let data = d.join("spirals.csv");
    std::fs::write(&data, csv).unwrap();
    let v = json_ok(&glidefish(&["identify", data.to_str().unwrap(), "--fit", "mw_rw3=0.005kg*m", "--format", "json"]));
    let p = param(&v, "mw_rw3");
    assert_eq!(f(&p["start"]), 0.005);
    assert_eq!(f(&p["vehicle_value"]), 0.006);
    assert!((f(&p["value"]) - 0.0063).abs() < 1e-6 * 0.0063, "{}", p["value"]);
    assert_eq!(v["fitted_outputs"], serde_json::json!(["theta_deg", "V_m_s", "w3_rad_s"]));
    assert_eq!(v["residuals"][0]["label"], "spirals.csv:3 (run 20)");
    assert!(v["sigma"].as_array().unwrap().iter().any(|s| s.as_str().unwrap().contains("column sigma_theta_rad")));
    let _ = std::fs::remove_dir_all(&d);
}

/// --write-vehicle: the fitted field becomes `provenance = "identified"` with the value
/// rounded to two digits of its standard error; every other line is unchanged; the file is
/// written atomically (no temporary left) and reads back.
#[test]
fn write_vehicle_updates_the_fitted_field_only() {
    let d = tmpdir("write");
    let out = d.join("fitted.toml");
    let o = glidefish(&[
        "identify", &reference("table_5_2_steady_spiral.csv"), "--fit", "mw_rw3", "--write-vehicle", out.to_str().unwrap(), "--format",
        "json",
    ]);
    let v = json_ok(&o);
    assert_eq!(v["written_vehicle"], out.to_str().unwrap());
    let text = std::fs::read_to_string(&out).unwrap();
    let src = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../glidefish/vehicles/miniature-glider.toml")).unwrap();
    let changed: Vec<(&str, &str)> = src.lines().zip(text.lines()).filter(|(a, b)| a != b).collect();
    assert_eq!(src.lines().count(), text.lines().count());
    assert_eq!(changed.len(), 1, "{changed:#?}");
    let line = changed[0].1;
    assert!(line.starts_with("mw_rw3") && line.contains(r#"provenance = "identified""#) && line.contains("table_5_2_steady_spiral.csv"), "{line}");
    // the value as written: fitted, rounded to 2 digits of the s.e. (1.3e-7 → 1e-8)
    let fitted = f(&param(&v, "mw_rw3")["value"]);
    let written: f64 = line.split("value = \"").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    assert!((written - fitted).abs() <= 5e-9, "written {written}, fitted {fitted}");
    let check = glidefish(&["vehicle", "check", out.to_str().unwrap()]);
    assert!(check.status.success(), "{}", stderr(&check));
    let names: Vec<String> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names, ["fitted.toml"], "no temporary file is left");

    // only zcg_mass: nothing to write, exit 2 before fitting, no file
    let none = d.join("none.toml");
    let o = glidefish(&[
        "identify", &reference("table_4_1_steady_glide.csv"), "--select", "wings=large", "--fit", "zcg_mass", "--zcg-mass", "4.2kg",
        "--write-vehicle", none.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("nothing to write"), "{}", stderr(&o));
    assert!(!none.exists());
    // an unwritable place: refused before the fit (issue 15), exit 2
    let o = glidefish(&["identify", &reference("table_5_2_steady_spiral.csv"), "--fit", "mw_rw3", "--write-vehicle", "/nonexistent-dir/x.toml"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("/nonexistent-dir/x.toml") && stderr(&o).contains("directory /nonexistent-dir"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_requests_exit_2_with_a_clear_message() {
    let t52 = reference("table_5_2_steady_spiral.csv");
    let t41 = reference("table_4_1_steady_glide.csv");
    let d = tmpdir("bad");
    let write = |name: &str, text: &str| {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let no_m0 = write("no_m0.csv", "r_p1_cm,delta_deg,theta_deg\n0.5,45,-48.3\n");
    let bad_row = write("bad_row.csv", "m0_g,r_p1_cm,delta_deg,theta_deg\n25,0.5,45,-48.3\n25,0.5,45,x\n");
    let outside = write("outside.csv", "m0_g,r_p1_cm,delta_deg,theta_deg\n25,0.5,45,-48.3\n25,0.5,80,-40\n");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec![&t52, "--fit", "KD9"], "unknown parameter `KD9`: allowed: m1, m2, m3"),
        (vec![&t52], "give at least one parameter to fit with --fit NAME (allowed: m1"),
        (vec![&t52, "--fit", "mw_rw3=5"], "--fit mw_rw3: start \"5\""),
        (vec![&t52, "--fit", "rho"], "fit the coefficients themselves"),
        (vec![&no_m0, "--fit", "mw_rw3"], "no m0 column (e.g. m0_g)"),
        (vec![&bad_row, "--fit", "mw_rw3"], "bad_row.csv:3: column theta_deg: \"x\" is not a number"),
        (vec![&outside, "--fit", "mw_rw3"], "outside.csv:3: tail = 80deg is outside the actuator range"),
        (vec![&t41, "--fit", "CD0"], "--select wings=VALUE"),
        (vec![&t41, "--select", "wings=large", "--fit", "CD0"], "give it with --zcg-mass"),
        (vec![&t41, "--select", "wings=large", "--fit", "mw_rw3", "--zcg-mass", "4.2kg"], "fit zcg_mass"),
        (vec![&t52, "--fit", "mw_rw3", "--outputs", "theta_g"], "no column for \"theta_g\""),
        (vec![&t52, "--fit", "mw_rw3", "--sigma", "theta=0.1"], "--sigma theta"),
        (vec!["/nonexistent.csv", "--fit", "mw_rw3"], "cannot read /nonexistent.csv"),
        (vec![&t52, "--fit", "mw_rw3", "--vehicle", "nope"], "built-in vehicles: miniature-glider"),
    ];
    for (args, expect) in cases {
        let mut a = vec!["identify"];
        a.extend(args.iter().copied());
        let o = glidefish(&a);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(expect), "{args:?}: expected «{expect}» in {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
    // under --format json the error is also a JSON object on stdout
    let o = glidefish(&["identify", &t52, "--fit", "KD9", "--format", "json"]);
    assert_eq!(o.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["kind"], "bad_input");
    assert!(v["error"].as_str().unwrap().contains("allowed:"));
    let _ = std::fs::remove_dir_all(&d);
}

/// A fit that cannot succeed exits 1 and says why: two parameters of which the data see only
/// a combination (in a glide only m3 − m1 enters), and the iteration limit.
#[test]
fn fit_failures_exit_1() {
    let o = glidefish(&[
        "identify", &reference("table_4_1_steady_glide.csv"), "--select", "wings=large", "--fit", "m1", "--fit", "m3", "--zcg-mass", "4.2kg",
        "--format", "json",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("not identifiable") && stderr(&o).contains("m1") && stderr(&o).contains("m3"), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["kind"], "solve_failed");
    let o = glidefish(&["identify", &reference("table_5_2_steady_spiral.csv"), "--fit", "mw_rw3=0.001kg*m", "--max-iterations", "1"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("iteration limit (1)"), "{}", stderr(&o));
}
