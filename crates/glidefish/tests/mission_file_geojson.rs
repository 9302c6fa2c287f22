//! GeoJSON of missions (glidefish::mission::geojson): RFC 7946 order [lon, lat], the round trip
//! lat/lon → local → lat/lon, and the refusal of a local-only mission.

use glidefish::dynamics::Controls;
use glidefish::mission::file::parse_str;
use glidefish::mission::geojson::{mission_geojson, GeoJsonError, Geometry, SamplePoint, TrackPoint};
use glidefish::mission::spec::{EnergyUse, Motion, Plan, Point, Segment};

fn example(name: &str) -> String {
    std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/missions").join(name)).unwrap()
}

#[test]
fn stations_are_lon_lat_and_round_trip_to_1e_9_degrees() {
    let doc = parse_str(&example("wintergreen-lake.toml"), "w").unwrap();
    let m = &doc.mission;
    // a plan of one segment from each station to the next, so that every station's local
    // position goes back through the frame
    let segments: Vec<Segment> = m
        .stations
        .windows(2)
        .enumerate()
        .map(|(i, w)| Segment { leg: i, motion: Motion::Surface { speed: 0.1, heading: 0.0 }, start: w[0].position, start_depth: 0.0, end: w[1].position, end_depth: 0.0, duration: 10.0, energy: EnergyUse { hotel: 1.0, ..Default::default() } })
        .collect();
    let plan = Plan { segments, duration: 0.0, travel: 0.0, energy: EnergyUse::default() };
    let fc = mission_geojson(m, &doc.readings, Some(&plan), &[], &[]).unwrap();
    let json = serde_json::to_value(&fc).unwrap();
    assert_eq!(json["type"], "FeatureCollection");
    // station A: [lon, lat] as in the file (Table 9.2)
    let a = &json["features"][1];
    assert_eq!(a["properties"]["name"], "A");
    assert_eq!(a["geometry"]["type"], "Point");
    assert_eq!(a["geometry"]["coordinates"][0].as_f64().unwrap(), -85.38334, "longitude first");
    assert_eq!(a["geometry"]["coordinates"][1].as_f64().unwrap(), 42.3987);
    assert_eq!(a["properties"]["sensor_V"].as_f64().unwrap(), 0.252979);
    // every planned segment's ends, back through the frame, land on the stations' lat/lon
    let mut worst = 0.0f64;
    let planned: Vec<_> = fc.features.iter().filter(|f| f.properties["kind"] == "planned").collect();
    assert_eq!(planned.len(), m.stations.len() - 1);
    for (i, f) in planned.iter().enumerate() {
        let Geometry::LineString { coordinates } = &f.geometry else { panic!() };
        for (k, c) in coordinates.iter().enumerate() {
            let g = m.stations[i + k].geo.unwrap();
            worst = worst.max((c[0] - g.lon.to_degrees()).abs()).max((c[1] - g.lat.to_degrees()).abs());
            assert_eq!(c.len(), 3, "[lon, lat, elevation]");
        }
        assert_eq!(f.properties["energy_J"].as_f64(), Some(1.0));
        assert_eq!(f.properties["motion"], "surface");
    }
    println!("worst lat/lon round trip {worst:e} deg");
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn tracks_and_samples_carry_depth_as_negative_elevation() {
    let doc = parse_str(&example("wintergreen-lake.toml"), "w").unwrap();
    let track = [TrackPoint { t: 0.0, north: 0.0, east: 0.0, depth: 0.0 }, TrackPoint { t: 10.0, north: 5.0, east: 1.0, depth: 2.0 }];
    let samples = [SamplePoint { t: 10.0, north: 5.0, east: 1.0, depth: 2.0, value: 0.3 }];
    let fc = mission_geojson(&doc.mission, &doc.readings, None, &track, &samples).unwrap();
    let sim = fc.features.iter().find(|f| f.properties["kind"] == "simulated").unwrap();
    let Geometry::LineString { coordinates } = &sim.geometry else { panic!() };
    assert_eq!(coordinates[1][2], -2.0);
    // 5 m north of spot A is a larger latitude, 1 m east a larger (less negative) longitude
    assert!(coordinates[1][1] > 42.3987 && coordinates[1][0] > -85.38334);
    let s = fc.features.iter().find(|f| f.properties["kind"] == "sample").unwrap();
    assert_eq!(s.properties["value"].as_f64(), Some(0.3));
    assert_eq!(s.properties["depth_m"].as_f64(), Some(2.0));
}

#[test]
fn the_area_is_a_closed_counter_clockwise_polygon() {
    let doc = parse_str(&example("coverage.toml"), "c").unwrap();
    let fc = mission_geojson(&doc.mission, &doc.readings, None, &[], &[]).unwrap();
    let area = fc.features.iter().find(|f| f.properties["kind"] == "area").unwrap();
    let Geometry::Polygon { coordinates } = &area.geometry else { panic!() };
    let ring = &coordinates[0];
    assert_eq!(ring.len(), 5);
    assert_eq!(ring[0], ring[4]);
    // shoelace in (lon, lat): positive = counter-clockwise (RFC 7946 §3.1.6)
    let a: f64 = ring.windows(2).map(|w| w[0][0] * w[1][1] - w[1][0] * w[0][1]).sum();
    assert!(a > 0.0);
}

#[test]
fn a_local_only_mission_has_no_geojson() {
    let text = "vehicle = \"grace\"\n[limits]\nbattery = \"1Wh\"\nmax_depth = \"1m\"\nmax_time = \"1h\"\n[[station]]\nname = \"A\"\nnorth = \"0m\"\neast = \"5m\"\nwater_depth = \"2m\"\n";
    let doc = parse_str(text, "t").unwrap();
    let e = mission_geojson(&doc.mission, &doc.readings, None, &[], &[]).unwrap_err();
    assert_eq!(e, GeoJsonError::NoOrigin);
    assert!(e.to_string().contains("[origin]"));
}

#[test]
fn a_non_finite_plan_is_refused() {
    let doc = parse_str(&example("wintergreen-lake.toml"), "w").unwrap();
    let c = Controls::new(0.03, 0.006, 0.0);
    let seg = Segment { leg: 0, motion: Motion::Glide { controls: c, heading: 0.0, from: 0.0, to: 2.0 }, start: Point::default(), start_depth: 0.0, end: Point::new(f64::NAN, 0.0), end_depth: 2.0, duration: 1.0, energy: EnergyUse::default() };
    let plan = Plan { segments: vec![seg], duration: 1.0, travel: 0.0, energy: EnergyUse::default() };
    let e = mission_geojson(&doc.mission, &doc.readings, Some(&plan), &[], &[]).unwrap_err();
    assert!(matches!(e, GeoJsonError::NonFinite { .. }), "{e}");
}
