//! `glidefish mission check FILE.toml`, run as a process: the example missions pass with their
//! summary; every kind of bad input exits 2 with the field named; nothing panics.

mod common;

use std::path::{Path, PathBuf};

use common::{json_ok, run, tmpdir};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/missions")
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const BASE: &str = r#"name = "test"
vehicle = "grace"
start = { station = "A" }

[origin]
lat = 42.3987
lon = -85.38334

[limits]
battery = "20Wh"
max_depth = "5m"
max_time = "2h"

[[station]]
name = "A"
lat = 42.3987
lon = -85.38334
sampling_depths = ["1m", "2.5m"]
water_depth = "4m"

[[station]]
name = "B"
north = "30m"
east = "-10m"
water_depth = "3m"

[[leg]]
kind = "swim"
to = "B"

[[leg]]
kind = "spiral"
down_to = "2.5m"
"#;

/// Write `text` as a mission file and check it: exit 2, the field (and the value) named, no panic.
fn bad(name: &str, text: &str, field: &str, words: &[&str]) {
    let dir = tmpdir(name);
    let path = dir.join("m.toml");
    std::fs::write(&path, text).unwrap();
    let o = run(&["mission", "check", path.to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{name}: {err}");
    assert!(err.contains(field), "{name}: field {field} not named: {err}");
    assert!(err.contains("m.toml:"), "{name}: no file:line: {err}");
    for w in words {
        assert!(err.contains(w), "{name}: `{w}` not in: {err}");
    }
    println!("{name}: {}", err.trim());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_examples_pass() {
    for n in ["wintergreen-lake.toml", "kalamazoo-river.toml", "coverage.toml"] {
        let p = examples().join(n);
        let o = run(&["mission", "check", p.to_str().unwrap()]);
        assert!(o.status.success(), "{n}: {}", stderr(&o));
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(out.starts_with("mission: "), "{out}");
    }
    let p = examples().join("wintergreen-lake.toml");
    let o = run(&["mission", "check", p.to_str().unwrap()]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("glide end") && out.contains("14.7885"), "{out}");
}

#[test]
fn json_summary_gives_local_coordinates_and_distances() {
    let p = examples().join("kalamazoo-river.toml");
    let v = json_ok(&run(&["mission", "check", p.to_str().unwrap(), "--format", "json"]));
    let st = v["stations"].as_array().unwrap();
    assert_eq!(st.len(), 3);
    assert_eq!(st[1]["lat_deg"].as_f64(), Some(42.26156167));
    let ab = st[1]["from_previous_m"].as_f64().unwrap();
    let bc = st[2]["from_previous_m"].as_f64().unwrap();
    assert!((ab - 3753.24).abs() < 0.01 && (bc - 8104.05).abs() < 0.01, "{ab} {bc}");
    assert!(st[2]["east_m"].as_f64().unwrap() > 11_000.0);
    assert_eq!(v["battery_J"].as_f64(), Some(72_000.0));
    assert_eq!(v["legs"][0]["kind"], "swim");
}

#[test]
fn geojson_is_written_lon_first() {
    let dir = tmpdir("geojson");
    let out = dir.join("w.geojson");
    let p = examples().join("wintergreen-lake.toml");
    let o = run(&["mission", "check", p.to_str().unwrap(), "--geojson", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["type"], "FeatureCollection");
    let a = v["features"].as_array().unwrap().iter().find(|f| f["properties"]["name"] == "A").unwrap();
    assert_eq!(a["geometry"]["coordinates"][0].as_f64(), Some(-85.38334));
    assert_eq!(a["geometry"]["coordinates"][1].as_f64(), Some(42.3987));
    let _ = std::fs::remove_dir_all(dir);
    // a local-only mission has no GeoJSON: exit 2, saying why
    let dir = tmpdir("geojson-local");
    let m = dir.join("m.toml");
    std::fs::write(&m, "vehicle = \"grace\"\n[limits]\nbattery = \"1Wh\"\nmax_depth = \"1m\"\nmax_time = \"1h\"\n[[station]]\nname = \"A\"\nnorth = \"0m\"\neast = \"0m\"\nwater_depth = \"2m\"\n").unwrap();
    let o = run(&["mission", "check", m.to_str().unwrap(), "--geojson", dir.join("x.geojson").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("[origin]"));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_latitude_of_91_exits_2() {
    bad("lat91", &BASE.replacen("lat = 42.3987\nlon = -85.38334\nsampling", "lat = 91\nlon = -85.38334\nsampling", 1), "station[0].lat", &["91", "-90 to 90"]);
    bad("lon200", &BASE.replacen("[origin]\nlat = 42.3987\nlon = -85.38334", "[origin]\nlat = 42.3987\nlon = -200", 1), "origin.lon", &["-200"]);
}

#[test]
fn a_depth_below_the_bottom_exits_2() {
    bad("below-bottom", &BASE.replacen("[\"1m\", \"2.5m\"]", "[\"1m\", \"4.5m\"]", 1), "station[0].sampling_depths[1]", &["below the bottom"]);
    bad("spiral-below-bottom", &BASE.replacen("down_to = \"2.5m\"", "down_to = \"3.5m\"", 1), "leg[1].down_to", &["below the bottom", "\"B\""]);
    bad("beyond-limit", &BASE.replacen("max_depth = \"5m\"", "max_depth = \"2m\"", 1), "station[0].sampling_depths[1]", &["limits.max_depth"]);
}

#[test]
fn a_missing_unit_exits_2() {
    bad("no-unit", &BASE.replacen("water_depth = \"3m\"", "water_depth = \"3\"", 1), "station[1].water_depth", &["\"3\" has no unit", "m, cm, mm"]);
    bad("bare-number", &BASE.replacen("max_time = \"2h\"", "max_time = 2", 1), "limits.max_time", &["has no unit"]);
}

#[test]
fn unknown_keys_and_stations_exit_2() {
    bad("unknown-key", &BASE.replacen("kind = \"swim\"", "kind = \"swim\"\nfast = true", 1), "leg[0]", &["\"fast\"", "kind, to, speed"]);
    bad("unknown-station", &BASE.replacen("to = \"B\"", "to = \"Q\"", 1), "leg[0].to", &["\"Q\"", "A, B"]);
    bad("duplicate", &BASE.replacen("name = \"B\"", "name = \"A\"", 1), "station[1].name", &["station[0]"]);
    bad("empty", "vehicle = \"grace\"\n[limits]\nbattery = \"1Wh\"\nmax_depth = \"1m\"\nmax_time = \"1h\"\n", "no [[station]]", &[]);
    bad("unknown-vehicle", &BASE.replacen("vehicle = \"grace\"", "vehicle = \"gracie\"", 1), "gracie", &["built-in vehicles"]);
}

#[test]
fn the_area_is_checked() {
    let area = "\n[area]\nvertices = [{ north = \"-20m\", east = \"-20m\" }, { north = \"-20m\", east = \"20m\" }, { north = \"20m\", east = \"20m\" }, { north = \"20m\", east = \"-20m\" }]\nresolution = { horizontal = \"20m\", vertical = \"0.5m\" }\nwater_depth = \"4m\"\n";
    bad("outside", &format!("{BASE}{area}"), "station[1]", &["\"B\"", "outside the [area]"]);
    let bow = area.replacen("{ north = \"20m\", east = \"20m\" }, { north = \"20m\", east = \"-20m\" }", "{ north = \"20m\", east = \"-20m\" }, { north = \"20m\", east = \"20m\" }", 1);
    bad("bow-tie", &format!("{BASE}{bow}"), "area.vertices", &["intersects itself"]);
}

#[test]
fn broken_files_never_panic() {
    let dir = tmpdir("broken");
    let path = dir.join("m.toml");
    for (i, text) in ["", "[[leg]]\nkind = 3", "vehicle = [", "\u{feff}vehicle = \"grace\"", &BASE[..BASE.len() / 2], &BASE[..BASE.len() / 3]].iter().enumerate() {
        std::fs::write(&path, text).unwrap();
        let o = run(&["mission", "check", path.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "case {i}: {}", stderr(&o));
        assert!(stderr(&o).starts_with("error: "), "case {i}: {}", stderr(&o));
    }
    let o = run(&["mission", "check", dir.join("missing.toml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(dir);
}
