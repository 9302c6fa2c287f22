//! `glidefish mission plan|run` (issue 14, items 3–5): the Wintergreen Lake example planned and
//! run on the full model in the closed loop, in still water and in a 0.05 m/s current — the
//! simulated time within 5 % of the plan's (the bar), the arrival error at every
//! station reported — and the run's files. The example's vehicle is Grace and its vehicle file
//! is built in, so the numbers are the library's; the run takes about 0.3 s.

mod common;

use std::path::{Path, PathBuf};

use common::{json_ok, run, tmpdir};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/missions").join(name)
}

/// The Wintergreen example with a uniform current (north, east, down) added.
fn with_current(dir: &Path, east: &str) -> PathBuf {
    let text = std::fs::read_to_string(example("wintergreen-lake.toml")).unwrap();
    assert!(!text.contains("\n[current]"), "the example has no current of its own");
    let text = text.replacen("\n[limits]", &format!("\n[current]\nvelocity = [\"0m/s\", \"{east}\", \"0m/s\"]\n\n[limits]"), 1);
    let p = dir.join("wintergreen-current.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn check_run(file: &Path, what: &str) -> serde_json::Value {
    let j = json_ok(&run(&["mission", "run", file.to_str().unwrap(), "--format", "json"]));
    let c = &j["comparison"];
    let err = c["duration_error"].as_f64().unwrap();
    let arrivals = c["arrivals"].as_array().unwrap();
    eprintln!(
        "{what}: planned {:.1} s, simulated {:.1} s ({:+.2} %), energy {:+.2} %, worst arrival {:.2} m over {} arrivals, drift ({:.2}, {:.2}) m",
        c["planned_duration_s"].as_f64().unwrap(),
        c["simulated_duration_s"].as_f64().unwrap(),
        100.0 * err,
        100.0 * c["energy_error"].as_f64().unwrap(),
        c["worst_arrival_m"].as_f64().unwrap(),
        arrivals.len(),
        c["drift_m"]["north"].as_f64().unwrap(),
        c["drift_m"]["east"].as_f64().unwrap()
    );
    // the bar: time within 5 %
    assert!(err.abs() < 0.05, "{what}: time off by {:.2} %", 100.0 * err);
    // an arrival at each of the six Table 9.2 spots after A, the glide start and the spiral centre
    assert_eq!(arrivals.len(), 7, "{what}");
    for a in arrivals {
        let e = a["error_m"].as_f64().unwrap();
        // a swim ends within the surface model's 1 m arrival radius (docs/mission-run.md)
        assert!(e.is_finite() && e <= 1.0 + 1e-6, "{what}: arrival error {e} m");
    }
    j
}

#[test]
fn wintergreen_in_still_water_and_in_a_current() {
    let still = check_run(&example("wintergreen-lake.toml"), "still water");
    let dir = tmpdir("mission-run-current");
    let current = check_run(&with_current(&dir, "0.05m/s"), "0.05 m/s east");
    // the current is felt: a longer mission and a drift of the end point
    let t = |j: &serde_json::Value| j["comparison"]["simulated_duration_s"].as_f64().unwrap();
    assert!(t(&current) > t(&still), "still {} s, current {} s", t(&still), t(&current));
    let drift = |j: &serde_json::Value| j["comparison"]["drift_m"]["east"].as_f64().unwrap();
    assert!(drift(&current) > drift(&still), "eastward drift: still {} m, current {} m", drift(&still), drift(&current));
}

#[test]
fn the_run_writes_its_csv_geojson_and_figures() {
    let dir = tmpdir("mission-run-out");
    let o = run(&["mission", "run", example("wintergreen-lake.toml").to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8(o.stdout).unwrap();
    for want in ["time: planned", "energy simulated:", "arrivals:", "deepest: planned"] {
        assert!(table.contains(want), "{want}: {table}");
    }
    for f in ["track.csv", "samples.csv", "mission.geojson", "map.png", "depth.png", "profile.png"] {
        let len = std::fs::metadata(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}")).len();
        assert!(len > 100, "{f}: {len} bytes");
    }
    let g: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("mission.geojson")).unwrap()).unwrap();
    assert_eq!(g["type"], "FeatureCollection");
    let kinds: Vec<&str> = g["features"].as_array().unwrap().iter().filter_map(|f| f["properties"]["kind"].as_str()).collect();
    assert!(kinds.contains(&"simulated") && kinds.contains(&"sample"), "{kinds:?}");
    let track = std::fs::read_to_string(dir.join("track.csv")).unwrap();
    assert!(track.lines().count() > 1000, "track rows");
}

#[test]
fn plan_fits_and_an_over_budget_plan_exits_2_naming_the_battery() {
    let o = run(&["mission", "plan", example("wintergreen-lake.toml").to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("fit: the plan fits"));
    // the Kalamazoo example asks for 11.9 km of surface swimming on 20 Wh: refused, the battery named
    let o = run(&["mission", "plan", example("kalamazoo-river.toml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("battery (limits.battery)"), "{err}");
    let o = run(&["mission", "run", example("kalamazoo-river.toml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "run refuses a plan that does not fit");
}
