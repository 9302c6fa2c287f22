//! `glidefish spiral` at one set of controls reports every spiral the branches through it
//! find, with its stability, and which one a simulation from the dissertation's initial
//! state reaches (issue 11, item 4).

mod common;
use common::{json_ok, run};

#[test]
fn three_spirals_between_the_folds() {
    let o = run(&["spiral", "--m0", "15g", "--rp1", "0.3cm", "--tail", "39.2deg"]);
    assert!(o.status.success());
    let t = String::from_utf8_lossy(&o.stdout);
    assert!(t.contains("spirals at these controls: 3 (2 stable)"), "{t}");
    let j = json_ok(&run(&["spiral", "--m0", "15g", "--rp1", "0.3cm", "--tail", "39.2deg", "--format", "json"]));
    let s = j["spirals"].as_array().unwrap();
    assert_eq!(s.len(), 3);
    assert_eq!(j["stable_spirals"], 2);
    assert_eq!(s.iter().map(|x| x["stable"].as_bool().unwrap()).collect::<Vec<_>>(), [true, false, true]);
    // the top-level spiral is the multi-start solve's, also the first of the list
    assert_eq!(j["theta_deg"], s[0]["theta_deg"]);
    assert_eq!(j["simulation"]["duration_s"], 600.0);
    assert_eq!(j["branches"].as_array().unwrap().len(), 3);
}

#[test]
fn where_the_multi_start_solve_fails_the_branch_finds_the_settled_spiral() {
    // the issue: at 15 g, 0.3 cm, 45° Newton fails from every guess; the simulation settles
    let j = json_ok(&run(&["spiral", "--m0", "15g", "--rp1", "0.3cm", "--tail", "45deg", "--format", "json"]));
    let theta = j["theta_deg"].as_f64().unwrap();
    assert!((theta + 61.974).abs() < 1e-3, "{theta}");
    assert_eq!(j["simulation"]["motion"]["class"], "steady_spiral");
    assert_eq!(j["simulation"]["reached_spiral"], 0);
    assert!(j["start"].as_str().unwrap().starts_with("arclength continuation"), "{}", j["start"]);
    // the multi-start solve alone still fails there
    let o = run(&["spiral", "--m0", "15g", "--rp1", "0.3cm", "--tail", "45deg", "--single"]);
    assert_eq!(o.status.code(), Some(1));
}

#[test]
fn csv_has_a_row_per_spiral_and_bad_settle_times_are_refused() {
    let o = run(&["spiral", "--m0", "15g", "--rp1", "0.3cm", "--tail", "39.2deg", "--format", "csv"]);
    let t = String::from_utf8_lossy(&o.stdout);
    assert_eq!(t.lines().count(), 4, "{t}");
    assert!(t.lines().next().unwrap().ends_with(",reached_by_simulation"));
    let o = run(&["spiral", "--m0", "15g", "--rp1", "0.3cm", "--tail", "39.2deg", "--settle-time", "-1s"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--settle-time"));
}
