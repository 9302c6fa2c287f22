//! `glidefish continue spiral|glide` end to end (issue 11, item 3): the fold of the miniature
//! glider's spiral branch at 15 g, 0.3 cm in the tail angle, exit codes, bad input, the CSV
//! and JSON shapes, and the bifurcation diagram.

mod common;
use common::{json, run, tmpdir};

const FOLD: [&str; 9] = ["continue", "spiral", "--vary", "tail=5deg..60deg", "--m0", "15g", "--rp1", "0.3cm", "--format"];

fn fold_json() -> serde_json::Value {
    let mut args = FOLD.to_vec();
    args.push("json");
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    json(&o)
}

fn f(v: &serde_json::Value, k: &str) -> f64 {
    v[k].as_f64().unwrap_or_else(|| panic!("{k} is not a number in {v}"))
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn the_spiral_branch_at_15g_0p3cm_folds_between_39_and_39_5_degrees() {
    let v = fold_json();
    assert_eq!(v["parameter"], "tail");
    assert_eq!(v["parameter_unit"], "deg");
    assert_eq!(v["end"]["reason"], "parameter_bound");
    let sp = v["special_points"].as_array().unwrap();
    let labels: Vec<&str> = sp.iter().map(|q| q["label"].as_str().unwrap()).collect();
    assert_eq!(labels, ["LP", "LP", "H"]);
    let (lp1, lp2, h) = (f(&sp[0], "tail_deg"), f(&sp[1], "tail_deg"), f(&sp[2], "tail_deg"));
    assert!((lp1 - 39.3515).abs() < 1e-4 && (lp2 - 39.0792).abs() < 1e-4 && (h - 50.6035).abs() < 1e-4, "{lp1} {lp2} {h}");
    // the checks are printed: a singular F_x at the folds, a critical pair on the axis at H
    for q in &sp[..2] {
        assert!(f(q, "fold_relative_eigenvalue") < 1e-8, "{q}");
        assert!(q["hopf_real_part_per_s"].is_null());
    }
    assert!(f(&sp[2], "hopf_real_part_per_s").abs() < 1e-8 && f(&sp[2], "hopf_frequency_rad_s") > 0.0);

    // the three parts of the S: stable up to the upper fold, unstable between the folds
    // (three spirals coexist on 39.0792°..39.3515°), stable again up to the Hopf point,
    // unstable beyond it
    let rows = v["branch"].as_array().unwrap();
    let after = |q: &serde_json::Value| q["after"].as_u64().unwrap() as usize;
    let (a1, a2, ah) = (after(&sp[0]), after(&sp[1]), after(&sp[2]));
    assert!(a1 < a2 && a2 < ah && ah + 1 < rows.len());
    for (i, r) in rows.iter().enumerate() {
        let stable = r["stable"].as_bool().unwrap();
        let expect = i <= a1 || (i > a2 && i <= ah);
        assert_eq!(stable, expect, "row {i} at {}°: {r}", f(r, "tail_deg"));
        assert_eq!(r["unstable_eigenvalues"].as_u64().unwrap() == 0, stable, "row {i}");
    }
    // θ on the upper part at 39° and on the lower part at 39.5°: about −31° and −54° (the
    // jump of the issue); both parts at 39.2°
    let theta_at = |from: usize, to: usize, tail: f64| -> Option<f64> {
        rows[from..=to].windows(2).find_map(|w| {
            let (p, q) = (f(&w[0], "tail_deg"), f(&w[1], "tail_deg"));
            ((p - tail) * (q - tail) <= 0.0 && p != q).then(|| {
                let s = (tail - p) / (q - p);
                f(&w[0], "theta_deg") + s * (f(&w[1], "theta_deg") - f(&w[0], "theta_deg"))
            })
        })
    };
    let upper = theta_at(0, a1, 39.0).unwrap();
    let lower = theta_at(a2 + 1, rows.len() - 1, 39.5).unwrap();
    assert!((upper + 31.0).abs() < 1.5, "θ at 39° on the upper part: {upper}");
    assert!((lower + 54.0).abs() < 1.5, "θ at 39.5° on the lower part: {lower}");
    let (u, m, l) = (theta_at(0, a1, 39.2).unwrap(), theta_at(a1 + 1, a2, 39.2).unwrap(), theta_at(a2 + 1, rows.len() - 1, 39.2).unwrap());
    assert!(u > m && m > l, "three spirals at 39.2°: {u} {m} {l}");
    // every row is a solved point
    assert!(rows.iter().all(|r| f(r, "residual_norm") < 1e-9));
    assert!((f(rows.last().unwrap(), "tail_deg") - 60.0).abs() < 1e-9);
    assert!(f(&v["diagnostics"], "accepted_steps") as usize + 1 >= rows.len());
}

#[test]
fn the_table_lists_the_points_and_the_special_points_with_their_checks() {
    let o = run(&FOLD[..8]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let t = String::from_utf8(o.stdout.clone()).unwrap();
    assert!(t.starts_with("miniature-glider: steady spiral branch in tail (deg), m0 = 15 g, r_p1 = 0.3 cm\n"), "{t}");
    assert!(t.lines().nth(3).unwrap().contains("tail (deg)") && t.contains("stable  unstable"));
    let special: Vec<&str> = t.lines().skip_while(|l| *l != "special points").skip(2).collect();
    assert_eq!(special.len(), 3, "{t}");
    assert!(special[0].trim_start().starts_with("LP") && special[0].contains("39.351498") && special[0].contains("|λ|min/|λ|max of F_x"));
    assert!(special[1].trim_start().starts_with("LP") && special[1].contains("39.079233"));
    assert!(special[2].trim_start().starts_with("H") && special[2].contains("50.603465") && special[2].contains("rad/s, period"));
    // the summary on standard error
    assert!(stderr(&o).contains("spiral branch in tail: ") && stderr(&o).contains("(LP 39.3515°, LP 39.0792°, H 50.6035°); reached the end"), "{}", stderr(&o));
}

#[test]
fn csv_has_one_row_per_point_and_the_special_points_in_place() {
    let d = tmpdir("csv");
    let out = d.join("branch.csv");
    let mut args = FOLD[..8].to_vec();
    let p = out.to_str().unwrap();
    args.extend(["--out", p]);
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "--out replaces standard output");
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for k in ["row", "parameter", "parameter_unit", "parameter_value", "index", "after", "tail_deg", "theta_deg", "phi_deg", "V_m_s", "w3_rad_s", "alpha_deg", "beta_deg", "stable", "unstable_eigenvalues", "fold_relative_eigenvalue", "hopf_frequency_rad_s", "end"] {
        assert!(header.contains(&k), "no column {k}: {header:?}");
    }
    let col = |k: &str| header.iter().position(|h| *h == k).unwrap();
    let rows: Vec<Vec<String>> = lines.map(common::csv_cells).collect();
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let kinds: Vec<&str> = rows.iter().map(|r| r[col("row")].as_str()).filter(|k| *k != "point").collect();
    assert_eq!(kinds, ["LP", "LP", "H"]);
    let v = fold_json();
    let n = v["branch"].as_array().unwrap().len();
    assert_eq!(rows.iter().filter(|r| r[col("row")] == "point").count(), n);
    // each special row follows the branch point it lies after, and carries its check
    for (i, r) in rows.iter().enumerate().filter(|(_, r)| r[col("row")] != "point") {
        assert_eq!(rows[i - 1][col("index")], r[col("after")], "{r:?}");
        assert!(r[col("index")].is_empty());
        assert_eq!(r[col("parameter")], "tail");
    }
    let lp = rows.iter().find(|r| r[col("row")] == "LP").unwrap();
    assert!(lp[col("fold_relative_eigenvalue")].parse::<f64>().unwrap() < 1e-8);
    assert!((lp[col("tail_deg")].parse::<f64>().unwrap() - 39.3515).abs() < 1e-4);
    // the end is on the last line only
    assert!(rows[..rows.len() - 1].iter().all(|r| r[col("end")].is_empty()));
    assert_eq!(rows.last().unwrap()[col("end")], "parameter_bound");
}

#[test]
fn json_has_the_branch_the_special_points_the_end_and_the_diagnostics() {
    let v = fold_json();
    for k in ["vehicle", "motion", "parameter", "parameter_unit", "branch", "special_points", "end", "diagnostics"] {
        assert!(v.get(k).is_some(), "no key {k}");
    }
    assert_eq!(v["motion"], "steady_spiral");
    let r = &v["branch"][0];
    for k in ["index", "arclength", "tail_deg", "parameter_value", "theta_deg", "phi_deg", "V_m_s", "w3_rad_s", "alpha_deg", "beta_deg", "stable", "unstable_eigenvalues", "eigenvalues"] {
        assert!(r.get(k).is_some(), "branch rows lack {k}");
    }
    assert_eq!(r["eigenvalues"].as_array().unwrap().len(), 8);
    assert!((f(r, "tail_deg") - 5.0).abs() < 1e-12 && f(r, "m0_kg") == 0.015);
    // --out with .json writes the same
    let d = tmpdir("json");
    let out = d.join("b.json");
    let o = run(&["continue", "spiral", "--vary", "tail=5deg..60deg", "--m0", "15g", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let w: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(w, v);
}

#[test]
fn a_glide_branch_in_m0() {
    let o = run(&["continue", "glide", "--vary", "m0=5g..40g", "--rp1", "0.5cm", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["motion"], "steady_glide");
    let rows = v["branch"].as_array().unwrap();
    assert!((f(&rows[0], "m0_kg") - 0.005).abs() < 1e-15 && (f(rows.last().unwrap(), "m0_kg") - 0.040).abs() < 1e-12);
    assert!(rows.iter().all(|r| f(r, "phi_deg") == 0.0 && f(r, "tail_deg") == 0.0));
    // a heavier glider glides faster
    assert!(f(rows.last().unwrap(), "V_m_s") > f(&rows[0], "V_m_s"));
}

#[test]
fn a_branch_in_a_vehicle_coefficient_runs_downward_from_its_first_end() {
    let o = run(&["continue", "spiral", "--vary", "mw_rw3=0.006kg*m..0.003kg*m", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["parameter"], "mw_rw3");
    let rows = v["branch"].as_array().unwrap();
    assert!((f(&rows[0], "parameter_value") - 0.006).abs() < 1e-15);
    assert!((f(rows.last().unwrap(), "parameter_value") - 0.003).abs() < 1e-12);
    // the defaults: 25 g, 0.3 cm, 45°
    assert!(f(&rows[0], "m0_kg") == 0.025 && f(&rows[0], "r_p1_m") == 0.003 && (f(&rows[0], "tail_deg") - 45.0).abs() < 1e-12);
}

#[test]
fn an_early_stop_is_exit_1_with_the_rows_traced_so_far() {
    let d = tmpdir("early");
    let out = d.join("b.csv");
    let o = run(&["continue", "spiral", "--vary", "tail=5deg..60deg", "--m0", "15g", "--max-points", "50", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("error: the branch stopped at tail = ") && e.contains("before reaching 60°") && e.contains("limit of 50 points") && e.contains("the 50 points traced so far are written"), "{e}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.lines().filter(|l| l.starts_with("point,")).count(), 50);
    assert!(text.lines().last().unwrap().ends_with(",max_points"), "{}", text.lines().last().unwrap());
    // JSON: the record with its end, no error object mixed in
    let o = run(&["continue", "spiral", "--vary", "tail=5deg..60deg", "--m0", "15g", "--max-points", "50", "--format", "json"]);
    assert_eq!(o.status.code(), Some(1));
    let v = json(&o);
    assert_eq!(v["end"]["reason"], "max_points");
    assert_eq!(v["branch"].as_array().unwrap().len(), 50);
}

#[test]
fn a_start_that_cannot_be_solved_starts_from_a_settled_simulation_or_a_guess() {
    // 15 g, 0.3 cm, 45°: the default starts fail there (the failing sweep point), but
    // the simulation from the dissertation's initial state settles: the branch starts there
    let o = run(&["continue", "spiral", "--vary", "tail=45deg..5deg", "--m0", "15g", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("simulation from the dissertation's initial state settled"), "{}", stderr(&o));
    let v = json(&o);
    assert!((f(&v["branch"][0], "theta_deg") + 61.974).abs() < 1e-3);
    // 17 g, 0.2 cm, 57.5°: no solve and the simulation tumbles: exit 1, saying both
    let o = run(&["continue", "spiral", "--vary", "tail=57.5deg..50deg", "--m0", "17g", "--rp1", "0.2cm"]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("no steady motion to start the branch from") && e.contains("it is tumbling") && e.contains("--guess"), "{e}");
    assert!(o.stdout.is_empty());
    // from the state the simulation settles on (the table), it runs down through both folds
    let o = run(&["continue", "spiral", "--vary", "tail=45deg..5deg", "--m0", "15g", "--guess", "theta=-62deg,phi=-48deg,w3=0.6rad/s,V=0.22m/s,alpha=-3deg,beta=7deg", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    let labels: Vec<&str> = v["special_points"].as_array().unwrap().iter().map(|q| q["label"].as_str().unwrap()).collect();
    assert_eq!(labels, ["LP", "LP"]);
    assert!((f(&v["special_points"][0], "tail_deg") - 39.0792).abs() < 1e-4);
}

#[test]
fn bad_input_is_exit_2_naming_the_field_and_writes_nothing() {
    let d = tmpdir("bad");
    let out = d.join("b.csv");
    let fig = d.join("b.svg");
    let (o_s, f_s) = (out.to_str().unwrap(), fig.to_str().unwrap());
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (vec!["--vary", "tail"], vec!["--vary", "NAME=FROM..TO"]),
        (vec!["--vary", "fins=1..2"], vec!["\"fins\"", "tail, m0, rp1", "KL_alpha"]),
        (vec!["--vary", "tail=5..60deg"], vec!["--vary tail", "\"5\""]),
        (vec!["--vary", "tail=5deg..100deg"], vec!["--vary tail", "100"]),
        (vec!["--vary", "tail=20deg..20deg"], vec!["empty"]),
        (vec!["--vary", "tail=5deg..60deg", "--tail", "30deg"], vec!["--tail", "varied"]),
        (vec!["--vary", "tail=5deg..60deg", "--m0", "15"], vec!["--m0", "\"15\""]),
        (vec!["--vary", "tail=5deg..60deg", "--y", "theta,gamma"], vec!["--y", "\"gamma\"", "theta, phi, w3, V, alpha, beta"]),
        (vec!["--vary", "tail=5deg..60deg", "--step", "0"], vec!["--step", "\"0\""]),
        (vec!["--vary", "tail=5deg..60deg", "--max-points", "1"], vec!["--max-points", "1", "2 to 1,000,000"]),
        (vec!["--vary", "tail=5deg..60deg", "--out", "b.txt"], vec!["--out", "\".txt\"", ".csv, .json"]),
        (vec!["--vary", "tail=5deg..60deg", "--out", o_s, "--format", "json"], vec!["--format json", "b.csv"]),
        (vec!["--vary", "tail=5deg..60deg", "--plot", "b.jpg"], vec!["--plot", ".svg, .png, .pdf"]),
        (vec!["--vary", "tail=5deg..60deg", "--guess", "theta=1"], vec!["--guess theta"]),
        (vec!["--vary", "tail=5deg..60deg", "--vehicle", "no-such-glider"], vec!["no-such-glider", "built-in vehicles"]),
    ];
    for (extra, needles) in cases {
        let mut args = vec!["continue", "spiral"];
        args.extend(&extra);
        if !extra.contains(&"--out") {
            args.extend(["--out", o_s]);
        }
        if !extra.contains(&"--plot") {
            args.extend(["--plot", f_s]);
        }
        let o = run(&args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        for n in needles {
            assert!(e.contains(n), "{args:?}: {e:?} lacks {n:?}");
        }
        assert!(!out.exists() && !fig.exists(), "{args:?} wrote a file");
    }
    // glides have no tail angle
    for extra in [vec!["--vary", "tail=5deg..60deg"], vec!["--vary", "m0=5g..40g", "--tail", "30deg"], vec!["--vary", "m0=5g..40g", "--y", "phi"]] {
        let mut args = vec!["continue", "glide"];
        args.extend(&extra);
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
    // --format json: the error is also a JSON object on standard output
    let o = run(&["continue", "spiral", "--vary", "wings=1..2", "--format", "json"]);
    assert_eq!(o.status.code(), Some(2));
    let v = json(&o);
    assert_eq!(v["kind"], "bad_input");
    assert!(v["error"].as_str().unwrap().contains("wings"));
}

/// Every `<tag …>` closed by its `</tag>` in order, or self-closed.
fn assert_well_formed(svg: &str) {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find('<') {
        let j = rest[i..].find('>').expect("a tag is closed") + i;
        let tag = &rest[i + 1..j];
        rest = &rest[j + 1..];
        if tag.starts_with('?') || tag.starts_with('!') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(stack.pop().as_deref(), Some(name.trim()), "mismatched </{name}>");
        } else if !tag.ends_with('/') {
            stack.push(tag.split_whitespace().next().unwrap().to_string());
        }
    }
    assert!(stack.is_empty(), "unclosed: {stack:?}");
}

#[test]
fn the_bifurcation_diagram_is_written_and_well_formed() {
    let d = tmpdir("plot");
    let svg = d.join("fold.svg");
    let o = run(&["continue", "spiral", "--vary", "tail=5deg..60deg", "--m0", "15g", "--rp1", "0.3cm", "--plot", svg.to_str().unwrap(), "--format", "csv"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.trim_start().starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    assert_well_formed(&text);
    for s in ["miniature-glider: steady spirals, m0 = 15 g, r_p1 = 0.3 cm", "tail angle δ (deg)", "θ (deg)", "φ (deg)", "V (m/s)", "LP 39.3515°", "LP 39.0792°", "H 50.6035°", "stable", "unstable", "LP fold", "H Hopf point"] {
        assert!(text.contains(s), "the figure lacks {s:?}");
    }
    // one panel with --y, as PNG
    let png = d.join("fold.PNG");
    let o = run(&["continue", "spiral", "--vary", "tail=5deg..60deg", "--m0", "15g", "--plot", png.to_str().unwrap(), "--y", "V", "--format", "csv"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert!(bytes.len() > 10_000);
    // an early stop still draws what was traced
    let early = d.join("early.svg");
    let o = run(&["continue", "spiral", "--vary", "tail=5deg..60deg", "--m0", "15g", "--max-points", "50", "--plot", early.to_str().unwrap(), "--format", "csv"]);
    assert_eq!(o.status.code(), Some(1));
    let text = std::fs::read_to_string(&early).unwrap();
    assert!(text.contains("LP 39.3515°") && !text.contains("H 50.6035°"));
    assert_well_formed(&text);
}
