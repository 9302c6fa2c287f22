//! `glidefish sweep spiral` completed by arclength continuation and checked by simulation
//! (issue 11, item 5): coexisting spirals counted, the long-time motion named.

mod common;
use common::run;

fn rows(o: &std::process::Output) -> Vec<std::collections::HashMap<String, String>> {
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout.clone()).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            // the eigenvalue and motion cells may hold commas inside quotes
            header.iter().cloned().zip(common::csv_cells(l)).collect()
        })
        .collect()
}

#[test]
fn three_spirals_between_the_folds_and_the_columns_of_the_grid() {
    let o = run(&["sweep", "spiral", "--m0", "15g", "--rp1", "0.3cm", "--tail", "30deg,39.2deg,45deg", "--format", "csv"]);
    let r = rows(&o);
    let counts: Vec<(&str, &str)> = r.iter().map(|x| (x["spirals"].as_str(), x["stable_spirals"].as_str())).collect();
    assert_eq!(counts, [("1", "1"), ("3", "2"), ("1", "1")]);
    // the doubtful point (several spirals) was simulated, and its neighbours too (their
    // spirals lie more than 10° away in θ)
    assert!(r.iter().all(|x| !x["motion"].is_empty()), "{r:?}");
    assert_eq!(r[0]["reached_by_simulation"], "true");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("1 point with coexisting spirals, 0 points without a stable spiral; 3 points simulated"), "{err}");
}

#[test]
fn where_no_stable_spiral_exists_the_row_names_the_motion() {
    // the issue: at 17 g, 0.2 cm, 57.5° the glider rolls over and tumbles
    let r = rows(&run(&["sweep", "spiral", "--m0", "17g", "--rp1", "0.2cm", "--tail", "57.5deg", "--format", "csv"]));
    assert_eq!(r[0]["stable"], "false");
    assert_eq!(r[0]["stable_spirals"], "0");
    assert!(r[0]["motion"].starts_with("tumbling: rolls over at t = "), "{}", r[0]["motion"]);
    assert_eq!(r[0]["reached_by_simulation"], "false");
}

#[test]
fn a_point_natural_continuation_loses_is_found_on_the_branch() {
    // 15 g, 0.3 cm, 45° was one of the 207 failures of the sweep
    let r = rows(&run(&["sweep", "spiral", "--m0", "15g", "--rp1", "0.3cm", "--tail", "45deg", "--format", "csv"]));
    assert!(r[0]["start"].starts_with("arclength continuation from the spiral at tail"), "{}", r[0]["start"]);
    let theta: f64 = r[0]["theta_deg"].parse().unwrap();
    assert!((theta + 61.974).abs() < 1e-3, "{theta}");
}

#[test]
fn never_simulating_drops_the_motion_columns_and_bad_settle_times_are_refused() {
    let r = rows(&run(&["sweep", "spiral", "--m0", "15g", "--rp1", "0.3cm", "--tail", "39.2deg", "--format", "csv", "--simulate", "never"]));
    assert!(!r[0].contains_key("motion") && r[0]["spirals"] == "3");
    for bad in ["0s", "-5s", "2e6s", "5m"] {
        let o = run(&["sweep", "spiral", "--m0", "15g", "--rp1", "0.3cm", "--tail", "39.2deg", "--settle-time", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(String::from_utf8_lossy(&o.stderr).contains("--settle-time"), "{bad}");
    }
}

#[test]
fn a_point_with_no_spiral_has_empty_cells_not_nan() {
    // tail 0 is a straight glide: the row says so and its outputs are absent (never NaN)
    let o = run(&["sweep", "spiral", "--m0", "15g", "--rp1", "0.3cm", "--tail", "0deg,10deg", "--format", "csv"]);
    assert_eq!(o.status.code(), Some(1));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    let failed = text.lines().nth(1).unwrap();
    assert!(failed.contains(",0.0,,,") && failed.ends_with("solve a glide instead"), "{failed}");
    let j = common::json(&run(&["sweep", "spiral", "--m0", "15g", "--rp1", "0.3cm", "--tail", "0deg", "--format", "json"]));
    assert!(j[0]["theta_deg"].is_null() && j[0]["stable"].is_null(), "{j}");
}

#[test]
fn a_branch_that_starts_where_no_steady_motion_exists_is_bad_input() {
    let o = run(&["continue", "spiral", "--vary", "m0=0g..40g", "--tail", "45deg"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("neutral buoyancy"));
}
