//! Issue 15, defects 4–7 and 9–11: errors in solver terms, long runs streamed, bad paths
//! refused before any work, sweep order, figure presets that reproduce their figure, fits
//! that do not fit. Each test failed before its fix (see the commit messages).

use std::path::Path;
use std::process::Output;

mod common;
use common::{json, run, tmpdir};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn reference(file: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../glidefish/data/dissertation").join(file).display().to_string()
}

/// Defect 9: rows in the Cartesian order of the inputs (the first outermost), with an index,
/// although the continuation solves them in snake order.
#[test]
fn sweep_rows_come_in_cartesian_order_with_an_index() {
    let o = run(&["sweep", "glide", "--m0", "20g,30g", "--rp1", "0.3cm,0.5cm,0.7cm", "--format", "csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "index");
    let rp = header.iter().position(|h| *h == "r_p1_m").unwrap();
    let m0 = header.iter().position(|h| *h == "m0_kg").unwrap();
    let rows: Vec<Vec<String>> = lines.map(|l| l.split(',').map(str::to_string).collect()).collect();
    let col = |i: usize| rows.iter().map(|r| r[i].parse::<f64>().unwrap()).collect::<Vec<_>>();
    // the order is the point; the values carry the unit conversion's rounding (1 ulp; the
    // exact printing of grid values is defect 1's), so they are compared to 1e-15 m
    let same = |a: Vec<f64>, b: [f64; 6]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-15);
    assert_eq!(col(0), [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
    assert!(same(col(rp), [0.003, 0.005, 0.007, 0.003, 0.005, 0.007]), "{:?}", col(rp));
    assert!(same(col(m0), [0.02, 0.02, 0.02, 0.03, 0.03, 0.03]), "{:?}", col(m0));
}

/// Defect 6: an output that cannot be written, or a figure format that does not exist, is
/// refused with exit 2 before any work (before, `simulate --out nodir/x.csv` ran the whole
/// simulation and then exited 1, and `sweep --out` likewise).
#[test]
fn bad_paths_are_refused_before_any_work() {
    let d = tmpdir("paths");
    let nodir = d.join("nodir/x.csv");
    let cases: Vec<Vec<String>> = vec![
        vec!["simulate".into(), "--duration".into(), "100000s".into(), "--out".into(), nodir.display().to_string()],
        vec!["simulate".into(), "--duration".into(), "100000s".into(), "--plot".into(), d.join("run.jpg").display().to_string()],
        vec!["simulate".into(), "--plot".into(), d.join("nodir/run.svg").display().to_string()],
        vec!["sweep".into(), "glide".into(), "--m0".into(), "20g".into(), "--rp1".into(), "0.5cm".into(), "--out".into(), nodir.display().to_string()],
        vec!["sagittal".into(), "run".into(), "--out".into(), nodir.display().to_string()],
        vec!["sagittal".into(), "run".into(), "--out".into(), d.join("x.txt").display().to_string()],
        vec!["track".into(), "design".into(), "--out".into(), d.join("nodir/c.json").display().to_string()],
    ];
    for args in cases {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = run(&a);
        assert_eq!(o.status.code(), Some(2), "{a:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains("nodir") || e.contains("accepted: .svg, .png, .pdf") || e.contains(".csv"), "{a:?}: {e}");
    }
    // nothing was created
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0);
    let _ = std::fs::remove_dir_all(&d);
}

/// Defect 5: the samples are streamed to the file; the summary is computed online and says
/// how many samples were written; a run longer than the kept tail (100,000 samples) is
/// classified on that tail and says so; the figure is drawn from a decimated copy.
#[test]
fn long_runs_stream_and_summarise_their_tail() {
    let d = tmpdir("long");
    let (csv, svg) = (d.join("x.csv"), d.join("x.svg"));
    let o = run(&["simulate", "--duration", "1200s", "--sample", "0.01s", "--out", csv.to_str().unwrap(), "--plot", svg.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("(120001 samples)"), "{e}");
    assert!(e.contains("classified on the last 100000 samples, from t = 200.0 s"), "{e}");
    assert!(e.contains("steady spiral"), "{e}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 120_001);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let _ = std::fs::remove_dir_all(&d);
}

/// Defect 5: leaving the hydrodynamic model's domain is warned about (from the library's
/// monitor) and is in the JSON summary.
#[test]
fn leaving_the_model_domain_is_warned() {
    let o = run(&["simulate", "--speed0", "0.005m/s", "--duration", "3s", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("warning: the run leaves the hydrodynamic model's domain: speed V below 0.02 m/s from t = 0.00 s"), "{}", stderr(&o));
    let v = json(&o);
    assert!(v["domain_excursions"].as_array().unwrap().iter().any(|e| e["leaves"] == "low_speed"), "{}", v["domain_excursions"]);
    let quiet = run(&["simulate", "--duration", "3s", "--format", "json"]);
    assert!(json(&quiet).get("domain_excursions").is_none(), "the default start stays in the domain");
}

/// Defect 4: an unreachable helix is bad input with what is reachable at that speed and the
/// limit that binds, every number named (before: "line search failed at iteration 4 … x = [0.9258…]").
#[test]
fn an_unreachable_helix_states_what_is_reachable() {
    let o = run(&["spiral", "--curvature", "20/m", "--torsion", "1.07/m", "--speed", "0.264m/s"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("What it reaches:") && e.contains("at V = 0.264 m/s"), "{e}");
    assert!(e.contains("κ from ") && e.contains("τ from ") && e.contains("binds"), "{e}");
    assert!(!e.contains("x = ["), "no bare vectors: {e}");
    // a reachable helix still solves
    let ok = run(&["spiral", "--curvature", "1.2/m", "--torsion", "1.07/m", "--speed", "0.264m/s", "--format", "json"]);
    assert!(ok.status.success(), "{}", stderr(&ok));
}

/// Defect 10: the fig-6.2 preset reproduces Fig. 6.2's claim (passivity control settles the
/// glide) without --k-fd, and `sagittal run` takes `--out` like every other command.
#[test]
fn the_fig_6_2_preset_reproduces_the_figure_and_takes_out() {
    let d = tmpdir("fig62");
    let csv = d.join("fig62.csv");
    let o = run(&["sagittal", "run", "--scenario", "fig-6.2", "--format", "json", "--out", csv.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let pas = &v.as_array().unwrap()[1];
    assert_eq!(pas["k_fd_kg_m_rad"].as_f64(), Some(2.95));
    assert_eq!(pas["linear_stable"].as_bool(), Some(true));
    assert_eq!(pas["settled"].as_bool(), Some(true));
    assert!(!stderr(&o).contains("not locally stable"), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&csv).unwrap().lines().count() > 100);
    let _ = std::fs::remove_dir_all(&d);
}

/// Defect 11: Table 4.1's large wings fit converges with a reduced χ² far above 1: a poor
/// fit, in the report and as exit code 3; Table 5.2's fit is consistent (exit 0).
#[test]
fn a_fit_that_does_not_fit_is_flagged() {
    let o = run(&[
        "identify", &reference("table_4_1_steady_glide.csv"), "--select", "wings=large", "--fit", "CD0", "--fit", "zcg_mass", "--fit", "CMP_alpha",
        "--zcg-mass", "4.2kg", "--format", "json",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["verdict"], "poor_fit");
    assert!(v["chi_square_p_value"].as_f64().unwrap() < 1e-3);
    assert!(stderr(&o).starts_with("poor fit: chi-square"), "{}", stderr(&o));
    let table = run(&["identify", &reference("table_4_1_steady_glide.csv"), "--select", "wings=large", "--fit", "CD0", "--zcg-mass", "4.2kg", "--fit", "zcg_mass"]);
    assert_eq!(table.status.code(), Some(3));
    assert!(stdout(&table).contains("verdict: POOR FIT"), "{}", stdout(&table));
    let good = run(&["identify", &reference("table_5_2_steady_spiral.csv"), "--fit", "mw_rw3", "--format", "json"]);
    assert!(good.status.success(), "{}", stderr(&good));
    assert_eq!(json(&good)["verdict"], "consistent");
}

/// Defect 5, the depth rating: a vehicle file's `[limits]` sets the depth rating and the
/// fitted α range the warnings use; bad values are bad input naming the field.
#[test]
fn a_vehicle_depth_rating_warns_beyond_it() {
    let d = tmpdir("limits");
    let base = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../glidefish/vehicles/miniature-glider.toml")).unwrap();
    let file = |name: &str, limits: &str| {
        let p = d.join(name);
        std::fs::write(&p, format!("{base}\n[limits]\n{limits}\n")).unwrap();
        p.to_str().unwrap().to_string()
    };
    // the default run sinks to 8.8 m in 60 s
    let rated = file("rated.toml", "depth_rating = { value = \"5m\", provenance = \"assumed\", note = \"a test hull\" }");
    let o = run(&["simulate", "--vehicle", &rated, "--duration", "60s", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("depth beyond 5 m from t = "), "{}", stderr(&o));
    let v = json(&o);
    let depth = v["domain_excursions"].as_array().unwrap().iter().find(|e| e["leaves"] == "depth").expect("a depth excursion");
    assert_eq!(depth["limit_m"].as_f64(), Some(5.0));
    assert!(depth["worst_m"].as_f64().unwrap() > 8.0, "{depth}");
    // without the table the same run warns of nothing
    let plain = run(&["simulate", "--duration", "60s", "--format", "json"]);
    assert!(json(&plain).get("domain_excursions").is_none(), "{}", stderr(&plain));
    for (name, limits, field) in [
        ("negative.toml", "depth_rating = \"-3m\"", "limits.depth_rating"),
        ("unit.toml", "depth_rating = \"3kg\"", "limits.depth_rating"),
        ("alpha.toml", "fitted_alpha_max = \"120deg\"", "limits.fitted_alpha_max"),
        ("unknown.toml", "rating = \"3m\"", "limits.rating"),
    ] {
        let o = run(&["simulate", "--vehicle", &file(name, limits), "--duration", "1s"]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(field), "{name}: {}", stderr(&o));
    }
    let _ = std::fs::remove_dir_all(&d);
}
