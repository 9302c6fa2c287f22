//! Field logs: the synthetic Grace logs of examples/logs (made by examples/make_log.rs from the
//! open-loop simulator) through the mapping, the steady-segment detector, the comparison with
//! the model and the calibration by `identify`.

use glidefish::dynamics::Model;
use glidefish::equilibrium::NewtonOptions;
use glidefish::fieldlog::{self, calibrate, compare, mapping, FieldLogError, SegmentKind};
use glidefish::identify::{FitOptions, Parameter};
use glidefish::vehicle::builtin;

const MAP: &str = include_str!("../../../examples/logs/synthetic-grace.toml");
const LOG: &str = include_str!("../../../examples/logs/synthetic-grace.csv");
const LOG_DRAG: &str = include_str!("../../../examples/logs/synthetic-grace-drag.csv");

fn read(log: &str) -> (fieldlog::FieldLog, Vec<fieldlog::Segment>) {
    let (_, l, s) = fieldlog::read(log, "synthetic-grace.csv", MAP, "synthetic-grace.toml").unwrap();
    (l, s)
}

/// The times at which the logged command changes, and the first row at the surface after each
/// leg: the ends of the simulated constant-control runs.
fn run_ends(log: &fieldlog::FieldLog) -> Vec<f64> {
    let mut ends = Vec::new();
    for w in log.rows.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let changed = a.controls != b.controls;
        let surfaced = a.depth >= 0.3 && b.depth < 0.3 && a.t > 30.0;
        if changed || surfaced {
            ends.push(a.t);
        }
    }
    ends
}

#[test]
fn the_detector_finds_the_simulated_segments() {
    let (log, segs) = read(LOG);
    for s in &segs {
        eprintln!(
            "{} {:?} {:.1}-{:.1} pitch {:.3}±{:.3} roll {:.3}±{:.3} zdot {:.5}±{:.5} yawdot {:.5}±{:.5} fixes {:?}",
            s.index,
            s.kind,
            s.t_start,
            s.t_end,
            s.pitch.mean.to_degrees(),
            s.pitch.std.to_degrees(),
            s.roll.mean.to_degrees(),
            s.roll.std.to_degrees(),
            s.depth_rate.mean,
            s.depth_rate.std,
            s.yaw_rate.mean,
            s.yaw_rate.std,
            s.fixes
        );
    }
    let kinds: Vec<SegmentKind> = segs.iter().map(|s| s.kind).collect();
    assert_eq!(kinds, [SegmentKind::GlideDown, SegmentKind::GlideUp, SegmentKind::SpiralDown, SegmentKind::SpiralUp]);
    // the simulated runs: commands change at these times (and each climb ends at the surface)
    let ends = run_ends(&log);
    eprintln!("run ends {ends:?}");
    for s in &segs {
        // each segment ends where its run ends (within one logger row) ...
        let end = ends.iter().copied().find(|e| *e >= s.t_end - 1e-9).unwrap();
        assert!(end - s.t_end <= 1.0 + 1e-9, "segment {} ends at {} s, its run at {end} s", s.index, s.t_end);
        // ... and starts after the transient, at most 100 s after the controls were set (the
        // slowest mode of Grace's glides and spirals has a time constant of 9-15 s)
        let begin = log.rows.iter().rev().find(|r| r.t < s.t_start && (r.controls != Some(s.controls) || r.depth < 0.3)).map_or(0.0, |r| r.t);
        let settle = s.t_start - begin;
        assert!(settle <= 100.0, "segment {} starts {settle} s after its controls were set", s.index);
        // a switch in mid-dive (glide up, spiral up): the command steps, the pump moves the
        // 80 g at 2 g/s (40 s); a segment that began before the pump got there would be wrong
        if matches!(s.kind, SegmentKind::GlideUp | SegmentKind::SpiralUp) {
            assert!(settle >= 40.0, "segment {} starts {settle} s after the switch, before the pump is done", s.index);
        }
        assert!(s.duration() >= 80.0, "segment {} lasts {} s", s.index, s.duration());
    }
    // the glides are bracketed by surface fixes
    assert!(segs[0].fixes.is_some() && segs[1].fixes.is_some());
}

#[test]
fn the_same_vehicle_agrees_with_the_log_at_the_noise_level() {
    let (_, segs) = read(LOG);
    let grace = builtin::load("grace").unwrap();
    let cmp = compare(&Model::new(&grace), &segs, &NewtonOptions::default()).unwrap();
    for c in &cmp {
        for q in &c.quantities {
            eprintln!("segment {} {} {}: model {:.5} log {:.5} diff {:.2e} = {:.3} std", c.segment, c.kind, q.quantity, q.model, q.log, q.difference, q.in_std);
            if q.quantity == "horizontal_speed" {
                continue; // a mean over the whole yo between the fixes (transients, surface time)
            }
            assert!(q.in_std.abs() < 0.5, "segment {} {}: {} std", c.segment, q.quantity, q.in_std);
        }
    }
}

#[test]
fn a_log_with_20_percent_more_drag_gives_it_back() {
    let (_, segs) = read(LOG_DRAG);
    let grace = builtin::load("grace").unwrap();
    // the nominal model is off by many standard deviations in the depth rate
    let cmp = compare(&Model::new(&grace), &segs, &NewtonOptions::default()).unwrap();
    let worst = cmp.iter().flat_map(|c| &c.quantities).filter(|q| q.quantity == "depth_rate").map(|q| q.in_std.abs()).fold(0.0, f64::max);
    eprintln!("nominal model vs the drag log: worst depth rate {worst:.2} std");
    assert!(worst > 2.0);
    let params = vec![(Parameter::parse("CD0", &grace).unwrap(), None)];
    let cal = calibrate(&grace, &segs, "synthetic-grace-drag.csv", &params, &FitOptions::default()).unwrap();
    let p = &cal.fit.parameters[0];
    let truth = 0.45 * 1.2;
    eprintln!("CD0 {} ± {} (true {truth}), chi2 {} / {}", p.value, p.standard_error, cal.fit.chi_square, cal.fit.degrees_of_freedom);
    assert!((p.value - truth).abs() / truth < 0.01, "CD0 = {}", p.value);
    // and the written vehicle carries it with provenance identified
    let ups = cal.vehicle_updates(&grace);
    assert_eq!(ups[0].path, "hydrodynamics.CD0");
    assert!((ups[0].si_value - truth).abs() / truth < 0.01);
}

#[test]
fn the_same_vehicle_calibrates_to_itself() {
    let (_, segs) = read(LOG);
    let grace = builtin::load("grace").unwrap();
    let params = vec![(Parameter::parse("CD0", &grace).unwrap(), Some(0.3)), (Parameter::parse("mw_rw3", &grace).unwrap(), Some(0.02))];
    let cal = calibrate(&grace, &segs, "synthetic-grace.csv", &params, &FitOptions::default()).unwrap();
    let (cd0, mw) = (cal.fit.parameters[0].value, cal.fit.parameters[1].value);
    eprintln!("CD0 {cd0} mw_rw3 {mw}");
    assert!((cd0 - 0.45).abs() / 0.45 < 0.01 && (mw - 0.015).abs() / 0.015 < 0.01, "CD0 {cd0}, mw_rw3 {mw}");
}

fn err(log: &str, map: &str) -> FieldLogError {
    fieldlog::read(log, "t.csv", map, "m.toml").unwrap_err()
}

const SMALL_MAP: &str = "[columns]\ntime = { column = \"t\", unit = \"s\" }\ndepth = { column = \"z\", unit = \"m\" }\npitch = { column = \"p\", unit = \"deg\" }\nroll = { column = \"r\", unit = \"deg\" }\nyaw = { column = \"y\", unit = \"deg\" }\nlat = { column = \"la\", unit = \"deg\" }\nlon = { column = \"lo\", unit = \"deg\" }\n\n[[controls]]\nfrom = \"0 s\"\nto = \"100 s\"\nm0 = \"40 g\"\nr_p1 = \"5 mm\"\ntail = \"0 deg\"\n";

#[test]
fn controls_per_time_range_and_yaw_unwrapping() {
    let log = "t,z,p,r,y,la,lo\n0,0,0,0,350,42.1,-85.1\n1,1,-20,0,10,,\n2,2,-20,0,30,,\n150,3,-20,0,30,,\n";
    let map = mapping::parse(SMALL_MAP, "m.toml").unwrap();
    let data = glidefish::datafile::DataFile::parse(log, "t.csv").unwrap();
    let l = fieldlog::import(&data, &map).unwrap();
    assert_eq!(l.rows[0].fix, Some((42.1, -85.1)));
    assert!((l.rows[1].yaw.to_degrees() - 370.0).abs() < 1e-9 && (l.rows[2].yaw.to_degrees() - 390.0).abs() < 1e-9);
    let u = l.rows[1].controls.unwrap();
    assert!((u.m0 - 0.040).abs() < 1e-12 && (u.r_p1 - 0.005).abs() < 1e-12);
    assert_eq!(l.rows[3].controls, None); // outside every range
}

#[test]
fn bad_logs_and_mappings_are_named() {
    let good = "t,z,p,r,y,la,lo\n0,0,0,0,0,42.1,-85.1\n1,1,-20,0,0,,\n";
    assert!(fieldlog::read(good, "t.csv", SMALL_MAP, "m.toml").is_ok());
    let cases: [(&str, &str, &str); 9] = [
        ("t,z,p,r,y,la,lo\n0,0,0,0,0,,\n0,1,-20,0,0,,\n", SMALL_MAP, "t.csv:3: column t: time 0 s does not increase (line 2 has 0 s)"),
        ("t,z,p,r,y,la\n0,0,0,0,0,\n", SMALL_MAP, "t.csv: no column \"lo\" (mapped by m.toml:8: columns.lon)"),
        ("t,z,p,r,y,la,lo\n0,0,0,0,0,91,-85\n", SMALL_MAP, "t.csv:2: column la: 91° is out of range: lat within ±90°"),
        ("t,z,p,r,y,la,lo\n0,0,0,0,0,42,\n", SMALL_MAP, "t.csv:2: column la has a GPS fix but column lo is empty"),
        ("t,z,p,r,y,la,lo\n0,x,0,0,0,,\n", SMALL_MAP, "t.csv:2: column z: \"x\" is not a number"),
        (good, &SMALL_MAP.replace("unit = \"m\" }", "unit = \"deg\" }"), "m.toml:3: columns.depth.unit = \"deg\""),
        (good, &SMALL_MAP.replace("pitch = ", "pitchh = "), "m.toml:4: unknown field `pitchh`"),
        (good, &SMALL_MAP.replace("m0 = \"40 g\"", "m0 = \"40\""), "m.toml:13: controls[1].m0"),
        (good, &SMALL_MAP.replace("tail = \"0 deg\"\n", ""), "columns.tail (or tail in a [[controls]] range"),
    ];
    for (log, map, want) in cases {
        let e = err(log, map);
        assert!(e.is_bad_input(), "{e}");
        assert!(e.to_string().contains(want), "{e}\n  wanted: {want}");
    }
    let conflict = SMALL_MAP.replace("lat = ", "m0 = { column = \"m\", unit = \"g\" }\nlat = ");
    let e = mapping::parse(&conflict, "m.toml").unwrap_err().to_string();
    assert!(e.contains("controls[1].m0 and columns.m0 both given"), "{e}");
}

#[test]
fn a_mapping_built_by_hand_without_a_required_column_is_an_error_not_a_panic() {
    let mut map = mapping::parse(SMALL_MAP, "m.toml").unwrap();
    map.columns.retain(|c| c.quantity != fieldlog::Quantity::Pitch);
    let data = glidefish::datafile::DataFile::parse("t,z,p,r,y,la,lo\n0,0,0,0,0,,\n", "t.csv").unwrap();
    let e = fieldlog::import(&data, &map).unwrap_err().to_string();
    assert!(e.contains("columns.pitch is missing"), "{e}");
}
