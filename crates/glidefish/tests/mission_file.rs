//! The mission file reader (glidefish::mission::file): the example missions parse; every kind of
//! bad input is refused with the field named; no input panics.

use glidefish::mission::file::{parse_str, MissionFileError};
use glidefish::mission::spec::{GlideChoice, Leg, SpiralChoice, Target};
use glidefish::units::{parse_quantity, Dimension, UnitError};

fn examples_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/missions")
}

fn example(name: &str) -> String {
    std::fs::read_to_string(examples_dir().join(name)).unwrap()
}

/// A small valid mission, edited by the bad-input cases.
const BASE: &str = r#"
name = "test"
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
speed = "0.1m/s"

[[leg]]
kind = "spiral"
down_to = "2.5m"
m0 = "30g"
r_p1 = "0.6cm"
tail = "45deg"

[[leg]]
kind = "hold"
duration = "60s"
"#;

fn err(text: &str) -> MissionFileError {
    match parse_str(text, "test.toml") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

/// `text` refused with `field` named in the error and the message containing `words`.
fn refused(text: &str, field: &str, words: &[&str]) -> MissionFileError {
    let e = err(text);
    let msg = e.to_string();
    assert_eq!(e.field(), Some(field), "{msg}");
    assert!(msg.contains(field), "{msg}");
    assert!(msg.starts_with("test.toml:"), "no line: {msg}");
    for w in words {
        assert!(msg.contains(w), "`{w}` not in: {msg}");
    }
    println!("{msg}");
    e
}

#[test]
fn the_base_mission_reads() {
    let doc = parse_str(BASE, "test.toml").unwrap();
    let m = &doc.mission;
    assert_eq!(m.stations.len(), 2);
    assert_eq!(m.stations[0].position.north.abs() < 1e-9, true);
    assert_eq!(m.stations[1].position.north, 30.0);
    assert_eq!(m.stations[1].position.east, -10.0);
    assert!(m.stations[0].geo.is_some() && m.stations[1].geo.is_none());
    assert_eq!(m.stations[0].sampling_depths, vec![1.0, 2.5]);
    assert_eq!(m.limits.battery_energy, 72_000.0);
    assert_eq!(m.limits.max_time, 7200.0);
    assert_eq!(m.sensor.rate, 1.0);
    assert_eq!(m.legs[0], Leg::Swim { to: Target::Station(1), speed: Some(0.1) });
    match &m.legs[1] {
        Leg::Spiral { at: None, down_to, up_to, spiral: SpiralChoice::Controls(c) } => {
            assert_eq!((*down_to, *up_to), (2.5, 0.0));
            assert!((c.m0 - 0.03).abs() < 1e-15 && (c.r_p1 - 0.006).abs() < 1e-15 && (c.tail - 45f64.to_radians()).abs() < 1e-15);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(m.legs[2], Leg::Hold { duration: 60.0 });
    assert_eq!(m.current.steady_uniform(), Some([0.0; 3]));
    assert!(m.area.is_none() && m.resolution.is_none() && m.area_water_depth.is_none());
}

#[test]
fn every_example_mission_parses() {
    let mut n = 0;
    for entry in std::fs::read_dir(examples_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let doc = parse_str(&text, &path.display().to_string()).unwrap_or_else(|e| panic!("{e}"));
        assert!(doc.mission.origin.is_some(), "{}", path.display());
        n += 1;
    }
    assert!(n >= 3, "{n} examples");
}

#[test]
fn wintergreen_example_has_the_six_spots_the_glide_and_the_spiral() {
    let doc = parse_str(&example("wintergreen-lake.toml"), "wintergreen-lake.toml").unwrap();
    let m = &doc.mission;
    let names: Vec<&str> = m.stations.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["A", "B", "C", "D", "E", "F", "glide start", "glide end", "spiral centre"]);
    // spot B of Table 9.2, and its readings (in key order)
    assert_eq!(doc.readings[1], vec![("hydrolab_chl".to_string(), 2.45), ("sensor_V".to_string(), 0.336768)]);
    let gs = m.stations[6].position;
    let ge = m.stations[7].position;
    let d = gs.distance(&ge);
    assert!((d - 14.8).abs() < 0.05, "glide fixes {d} m apart");
    assert!(m.legs.iter().any(|l| matches!(l, Leg::Yo { towards: Some(Target::Station(7)), glide: GlideChoice::Auto, .. })));
    assert!(m.legs.iter().any(|l| matches!(l, Leg::Spiral { at: Some(Target::Station(8)), .. })));
}

#[test]
fn coverage_example_has_its_polygon() {
    let m = parse_str(&example("coverage.toml"), "coverage.toml").unwrap().mission;
    let a = m.area.unwrap();
    assert_eq!(a.len(), 4);
    let r = m.resolution.unwrap();
    assert_eq!((r.horizontal, r.vertical), (20.0, 0.5));
    assert_eq!(m.area_water_depth, Some(6.0));
}

#[test]
fn kalamazoo_example_spots_are_km_apart() {
    let m = parse_str(&example("kalamazoo-river.toml"), "kalamazoo-river.toml").unwrap().mission;
    let d: Vec<f64> = m.stations.windows(2).map(|w| w[0].position.distance(&w[1].position)).collect();
    println!("A-B {:.1} m, B-C {:.1} m", d[0], d[1]);
    assert!((d[0] - 3753.2).abs() < 0.1 && (d[1] - 8104.0).abs() < 0.1, "{d:?}");
}

#[test]
fn energy_and_power_units() {
    assert_eq!(parse_quantity("20Wh", Dimension::ENERGY).unwrap(), 72_000.0);
    assert_eq!(parse_quantity("20 W*h", Dimension::ENERGY).unwrap(), 72_000.0);
    assert_eq!(parse_quantity("1.5 kJ", Dimension::ENERGY).unwrap(), 1500.0);
    assert_eq!(parse_quantity("0.5 kWh", Dimension::ENERGY).unwrap(), 1.8e6);
    assert_eq!(parse_quantity("2 N*m", Dimension::ENERGY).unwrap(), 2.0);
    assert_eq!(parse_quantity("250 mW", Dimension::POWER).unwrap(), 0.25);
    assert_eq!(parse_quantity("3 J/s", Dimension::POWER).unwrap(), 3.0);
    assert_eq!(parse_quantity("2 J/g", Dimension::ENERGY_PER_MASS).unwrap(), 2000.0);
    assert_eq!(parse_quantity("0.4 J/cm", Dimension::ENERGY_PER_LENGTH).unwrap(), 40.0);
    assert!(matches!(parse_quantity("20W", Dimension::ENERGY), Err(UnitError::WrongUnit { .. })));
    assert!(matches!(parse_quantity("20", Dimension::ENERGY), Err(UnitError::MissingUnit { .. })));
    let e = parse_quantity("20 Wh", Dimension::POWER).unwrap_err().to_string();
    assert!(e.contains("an energy unit") && e.contains("W, mW"), "{e}");
}

#[test]
fn latitude_of_91_is_refused() {
    let t = BASE.replacen("lat = 42.3987\nlon = -85.38334\nsampling", "lat = 91\nlon = -85.38334\nsampling", 1);
    refused(&t, "station[0].lat", &["91", "-90 to 90"]);
    let t = BASE.replacen("[origin]\nlat = 42.3987", "[origin]\nlat = -90.5", 1);
    refused(&t, "origin.lat", &["-90.5"]);
    let t = BASE.replacen("lon = -85.38334\nsampling", "lon = 181\nsampling", 1);
    refused(&t, "station[0].lon", &["181", "-180 to 180"]);
    let t = BASE.replacen("lat = 42.3987\nlon = -85.38334\nsampling", "lat = \"91deg\"\nlon = -85.38334\nsampling", 1);
    refused(&t, "station[0].lat", &["-90 to 90"]);
}

#[test]
fn a_depth_below_the_bottom_is_refused() {
    // a sampling depth below the station's water depth
    let t = BASE.replacen("[\"1m\", \"2.5m\"]", "[\"1m\", \"4.5m\"]", 1);
    refused(&t, "station[0].sampling_depths[1]", &["4.5m", "below the bottom", "4 m"]);
    // a spiral at station B (water 3 m) down to 3.5 m
    let t = BASE.replacen("down_to = \"2.5m\"", "down_to = \"3.5m\"", 1);
    refused(&t, "leg[1].down_to", &["below the bottom", "\"B\"", "3 m"]);
    // a yo from B down to 3.2 m
    let t = BASE.replacen("[[leg]]\nkind = \"hold\"", "[[leg]]\nkind = \"yo\"\ndive_to = \"3.2m\"\n\n[[leg]]\nkind = \"hold\"", 1);
    refused(&t, "leg[2].dive_to", &["below the bottom"]);
}

#[test]
fn after_a_yo_the_vehicle_is_at_no_station() {
    // a yo from B (water 3 m) to 2 m, then a spiral (no `at`) to 3.5 m: the yo travelled, so the
    // spiral is no longer at B and the reader cannot hold it to B's water depth (the planner's
    // and the run's bottom checks judge it where it happens); it was refused as below B's bottom
    let t = BASE.replacen(
        "[[leg]]\nkind = \"spiral\"\ndown_to = \"2.5m\"",
        "[[leg]]\nkind = \"yo\"\ndive_to = \"2m\"\n\n[[leg]]\nkind = \"spiral\"\ndown_to = \"3.5m\"",
        1,
    );
    assert!(t.contains("dive_to = \"2m\""));
    let m = parse_str(&t, "test.toml").unwrap_or_else(|e| panic!("{e}")).mission;
    assert_eq!(m.legs.len(), 4);
}

#[test]
fn a_depth_beyond_the_limit_is_refused() {
    let t = BASE.replacen("max_depth = \"5m\"", "max_depth = \"2m\"", 1);
    refused(&t, "station[0].sampling_depths[1]", &["2.5m", "limits.max_depth = 2 m"]);
    let t = BASE.replacen("down_to = \"2.5m\"", "down_to = \"6m\"", 1);
    refused(&t, "leg[1].down_to", &["limits.max_depth = 5 m"]);
}

#[test]
fn a_missing_unit_is_named() {
    let t = BASE.replacen("max_depth = \"5m\"", "max_depth = \"5\"", 1);
    let e = refused(&t, "limits.max_depth", &["\"5\" has no unit", "m, cm, mm"]);
    assert!(matches!(&e, MissionFileError::Quantity { source, .. } if matches!(**source, UnitError::MissingUnit { .. })));
    // a bare TOML number where a quantity is meant
    let t = BASE.replacen("water_depth = \"3m\"", "water_depth = 3", 1);
    refused(&t, "station[1].water_depth", &["has no unit"]);
    let t = BASE.replacen("battery = \"20Wh\"", "battery = \"20W\"", 1);
    refused(&t, "limits.battery", &["an energy"]);
}

#[test]
fn unknown_keys_list_the_allowed_ones() {
    let t = BASE.replacen("speed = \"0.1m/s\"", "sped = \"0.1m/s\"", 1);
    refused(&t, "leg[0]", &["\"sped\"", "kind, to, speed"]);
    let t = BASE.replacen("[limits]", "[limits]\nbatery = \"1Wh\"", 1);
    refused(&t, "limits", &["\"batery\"", "battery, max_depth, max_time"]);
    let t = format!("colour = \"red\"\n{BASE}");
    refused(&t, "mission", &["\"colour\"", "vehicle"]);
}

#[test]
fn station_names_are_checked() {
    let t = BASE.replacen("to = \"B\"", "to = \"Q\"", 1);
    refused(&t, "leg[0].to", &["\"Q\"", "no such station", "A, B"]);
    let t = BASE.replacen("name = \"B\"", "name = \"A\"", 1);
    refused(&t, "station[1].name", &["\"A\"", "station[0]"]);
    let t = BASE.replacen("start = { station = \"A\" }", "start = { station = \"Z\" }", 1);
    refused(&t, "start.station", &["\"Z\""]);
}

#[test]
fn an_empty_mission_is_refused() {
    let t = "vehicle = \"grace\"\n[limits]\nbattery = \"1Wh\"\nmax_depth = \"1m\"\nmax_time = \"1h\"\n";
    let e = err(t);
    assert!(matches!(e, MissionFileError::Empty { .. }), "{e}");
    assert!(e.to_string().contains("[[station]]"));
}

#[test]
fn lat_lon_without_an_origin_is_refused() {
    let t = BASE.replacen("[origin]\nlat = 42.3987\nlon = -85.38334\n", "", 1);
    refused(&t, "station[0].lat", &["[origin]"]);
}

#[test]
fn half_a_position_and_two_positions_are_refused() {
    let t = BASE.replacen("east = \"-10m\"\n", "", 1);
    refused(&t, "station[1].east", &["north and east"]);
    let t = BASE.replacen("north = \"30m\"", "north = \"30m\"\nlat = 42.4", 1);
    let e = err(&t);
    assert!(matches!(e, MissionFileError::Conflict { .. }), "{e}");
}

#[test]
fn depths_and_glides_are_checked() {
    let t = BASE.replacen("[\"1m\", \"2.5m\"]", "[\"2.5m\", \"1m\"]", 1);
    refused(&t, "station[0].sampling_depths[1]", &["shallow to deep"]);
    let yo = |body: &str| BASE.replacen("[[leg]]\nkind = \"hold\"", &format!("[[leg]]\nkind = \"yo\"\n{body}\n\n[[leg]]\nkind = \"hold\""), 1);
    refused(&yo("dive_to = \"2m\"\nclimb_to = \"2m\""), "leg[2].climb_to", &["shallower"]);
    refused(&yo("dive_to = \"2m\"\nglide_angle = \"95deg\"\nspeed = \"0.2m/s\""), "leg[2].glide_angle", &["90 deg"]);
    refused(&yo("dive_to = \"2m\"\nglide_angle = \"30deg\""), "leg[2].speed", &["glide_angle and speed"]);
    refused(&yo("dive_to = \"2m\"\ncycles = 0"), "leg[2].cycles", &["1 to 1000"]);
    let e = err(&yo("dive_to = \"2m\"\nglide_angle = \"30deg\"\nspeed = \"0.2m/s\"\nm0 = \"30g\""));
    assert!(matches!(e, MissionFileError::Conflict { .. }), "{e}");
    let ok = parse_str(&yo("dive_to = \"2m\"\nclimb_to = \"0.3m\"\ncycles = 3\nglide_angle = \"30deg\"\nspeed = \"0.2m/s\""), "t").unwrap();
    match &ok.mission.legs[2] {
        Leg::Yo { dive_to, climb_to, cycles, glide: GlideChoice::Path { glide_angle, speed }, towards: None } => {
            assert_eq!((*dive_to, *climb_to, *cycles, *speed), (2.0, 0.3, 3, 0.2));
            assert!((glide_angle - 30f64.to_radians()).abs() < 1e-15);
        }
        other => panic!("{other:?}"),
    }
    refused(&BASE.replacen("kind = \"hold\"", "kind = \"hover\"", 1), "leg[2].kind", &["\"hover\"", "\"swim\", \"yo\", \"spiral\", \"hold\""]);
    refused(&BASE.replacen("tail = \"45deg\"\n", "", 1), "leg[1].tail", &["m0, r_p1 and tail"]);
}

const AREA: &str = "\n[area]\nvertices = [{ north = \"-50m\", east = \"-50m\" }, { north = \"-50m\", east = \"50m\" }, { north = \"50m\", east = \"50m\" }, { north = \"50m\", east = \"-50m\" }]\nresolution = { horizontal = \"20m\", vertical = \"0.5m\" }\nwater_depth = \"4m\"\n";

#[test]
fn the_area_polygon_is_checked() {
    let ok = parse_str(&format!("{BASE}{AREA}"), "t").unwrap().mission;
    assert_eq!(ok.area.as_ref().map(Vec::len), Some(4));
    // station B (30 m north, 10 m west) outside a smaller square
    let small = AREA.replace("50m", "20m");
    refused(&format!("{BASE}{small}"), "station[1]", &["\"B\"", "outside the [area]"]);
    // a bow tie
    let bow = AREA.replacen("{ north = \"50m\", east = \"50m\" }, { north = \"50m\", east = \"-50m\" }", "{ north = \"50m\", east = \"-50m\" }, { north = \"50m\", east = \"50m\" }", 1);
    refused(&format!("{BASE}{bow}"), "area.vertices", &["intersects itself"]);
    // two vertices
    let two = "\n[area]\nvertices = [{ north = \"0m\", east = \"0m\" }, { north = \"1m\", east = \"0m\" }]\nresolution = { horizontal = \"20m\", vertical = \"0.5m\" }\nwater_depth = \"4m\"\n";
    refused(&format!("{BASE}{two}"), "area.vertices", &["at least 3 vertices"]);
    refused(&format!("{BASE}{}", AREA.replace("water_depth = \"4m\"\n", "")), "area.water_depth", &["missing"]);
}

#[test]
fn the_current_is_read_as_a_scenario_current() {
    let t = format!("{BASE}\n[current]\nvelocity = [\"0m/s\", \"0.05m/s\", \"0m/s\"]\n");
    let m = parse_str(&t, "t").unwrap().mission;
    assert_eq!(m.current.steady_uniform(), Some([0.0, 0.05, 0.0]));
    let bad = format!("{BASE}\n[current]\nvelocity = [\"0m/s\", \"0.05\", \"0m/s\"]\n");
    let e = err(&bad);
    assert!(e.to_string().contains("current.velocity") && e.to_string().contains("has no unit"), "{e}");
    assert!(e.line().is_some());
}

#[test]
fn errors_carry_the_line() {
    let t = BASE.replacen("to = \"B\"", "to = \"Q\"", 1);
    let e = err(&t);
    let line = BASE.lines().position(|l| l == "to = \"B\"").unwrap() + 1;
    assert_eq!(e.line(), Some(line), "{e}");
}

/// Fuzz-like: every truncation of each example, and wrong types in every value slot, give an
/// error or a mission, never a panic.
#[test]
fn no_input_panics() {
    let mut texts = vec![BASE.to_string(), format!("{BASE}{AREA}")];
    for n in ["wintergreen-lake.toml", "kalamazoo-river.toml", "coverage.toml"] {
        texts.push(example(n));
    }
    let mut tried = 0;
    for t in &texts {
        let mut cut = 0;
        while cut < t.len() {
            if t.is_char_boundary(cut) {
                let _ = parse_str(&t[..cut], "fuzz");
                tried += 1;
            }
            cut += 7;
        }
        // every `= value` replaced by values of other types
        for (i, _) in t.match_indices(" = ").take(200) {
            let end = t[i..].find('\n').map_or(t.len(), |e| i + e);
            for v in ["[]", "{}", "true", "1", "-1e400", "nan", "\"\"", "[1, 2]", "{ a = 1 }", "\"inf m\"", "1979-05-27"] {
                let mutated = format!("{}{v}{}", &t[..i + 3], &t[end..]);
                let _ = parse_str(&mutated, "fuzz");
                tried += 1;
            }
        }
    }
    for junk in ["", "\u{0}", "[[leg]]", "[[station]]\n[[station]]", "leg = 3", "station = [1]", "[area]\nvertices = 5", "vehicle = \"g\"\n[[leg]]\nkind = \"swim\"\nto = {}"] {
        let _ = parse_str(junk, "fuzz");
    }
    println!("{tried} mutated inputs");
    assert!(tried > 1000);
}
