//! A plan executed on the full model in the closed loop (issue 14, item 4): hand-made plans
//! (a yo at Grace's 40 g / 5 mm, a spiral at 30 g / 0.6 cm / 45°) with the steady values of
//! `equilibrium::glide::solve` / `spiral::solve` in their segments.

use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::{glide, spiral, NewtonOptions};
use glidefish::mission::execute::{execute, Bottom, Environment, ExecuteError, ExecuteOptions, MissionRun, SegmentKind};
use glidefish::mission::field::{Bloom, Field};
use glidefish::mission::spec::{EnergyUse, Motion, Plan, Point, Segment, SensorSpec};
use glidefish::sim::current::Current;
use glidefish::vehicle::{builtin, Vehicle};

fn grace() -> Vehicle {
    builtin::load("grace").unwrap()
}

fn seg(leg: usize, motion: Motion, start: Point, start_depth: f64, end: Point, end_depth: f64, duration: f64) -> Segment {
    Segment { leg, motion, start, start_depth, end, end_depth, duration, energy: EnergyUse::default() }
}

fn plan(segments: Vec<Segment>) -> Plan {
    let duration = segments.iter().map(|s| s.duration).sum();
    let travel = segments.iter().map(|s| s.start.distance(&s.end)).sum();
    Plan { segments, duration, travel, energy: EnergyUse::default() }
}

/// A steady glide segment at `u` on `heading` from depth `from` to `to`, from `start`.
fn glide_segment(model: &Model, u: Controls, heading: f64, start: Point, from: f64, to: f64) -> (Segment, glide::Glide) {
    let g = glide::solve(model, u, None, &NewtonOptions::default()).unwrap();
    let dz = (to - from).abs();
    let duration = dz / g.vertical_speed.abs();
    let run = g.horizontal_speed * duration;
    let end = Point::new(start.north + run * heading.cos(), start.east + run * heading.sin());
    (seg(0, Motion::Glide { controls: u, heading, from, to }, start, from, end, to, duration), g)
}

const DIVE: Controls = Controls { m0: 0.040, r_p1: 0.005, tail: 0.0 };
const CLIMB: Controls = Controls { m0: -0.040, r_p1: -0.005, tail: 0.0 };

/// Grace's pump swings 80 g at 2 g/s (its vehicle file): 39.5 s to within 1 % of its range.
const SWING: f64 = 39.5;

/// One yo: dive from the surface to 4 m, swing the ballast and the mass (the vehicle coasts,
/// planned as standing still), climb back to the surface, heading 30° east of north.
fn yo(model: &Model) -> (Plan, glide::Glide, glide::Glide) {
    let h = 30f64.to_radians();
    let (down, gd) = glide_segment(model, DIVE, h, Point::new(0.0, 0.0), 0.0, 4.0);
    let swing = seg(0, Motion::Transition { from: DIVE, to: CLIMB }, down.end, 4.0, down.end, 4.0, SWING);
    let (up, gu) = glide_segment(model, CLIMB, h, down.end, 4.0, 0.0);
    (plan(vec![down, swing, up]), gd, gu)
}

fn run(p: &Plan, current: Current) -> MissionRun {
    let env = Environment { current, ..Default::default() };
    execute(&grace(), p, &env, &ExecuteOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_yo_in_still_water_ends_near_the_steady_prediction() {
    let v = grace();
    let model = Model::new(&v);
    let (p, gd, gu) = yo(&model);
    let r = run(&p, Current::Still);
    let travel = r.segments.last().unwrap().end.distance(&Point::new(0.0, 0.0));
    println!("dive: V {:.4} m/s, glide angle {:.2}°, vertical {:.4} m/s; climb: V {:.4}, angle {:.2}°", gd.speed, gd.glide_angle.to_degrees(), gd.vertical_speed, gu.speed, gu.glide_angle.to_degrees());
    for s in &r.segments {
        println!("{:?}: planned {:.1} s, simulated {:.1} s; end ({:.2}, {:.2}) planned ({:.2}, {:.2}); end depth {:.3}, deepest {:.3}; trigger {:?}", s.kind, s.planned_duration, s.duration, s.end.north, s.end.east, s.planned_end.north, s.planned_end.east, s.end_depth, s.deepest, s.trigger);
    }
    println!("time: planned {:.1} s, simulated {:.1} s; travel planned {:.2} m, simulated {:.2} m; deepest {:.3} m; usage {:?}", r.planned_duration, r.duration, p.travel, travel, r.deepest, r.usage);
    // the transients cost time and travel: the dive starts from rest, the vehicle coasts on
    // (deeper, further) while the ballast swings, and the climb starts slow. Stated
    // tolerance: 15 % on the time, 20 % on the travel
    let dt = (r.duration - r.planned_duration) / r.planned_duration;
    let dx = (travel - p.travel) / p.travel;
    println!("transients: time {:+.1} s ({:+.1} %), travel {:+.2} m ({:+.1} %)", r.duration - r.planned_duration, 100.0 * dt, travel - p.travel, 100.0 * dx);
    assert!(dt.abs() < 0.15, "time {:.1} s vs planned {:.1} s ({:+.1} %)", r.duration, r.planned_duration, 100.0 * dt);
    assert!(dx.abs() < 0.20, "travel {:.2} m vs planned {:.2} m ({:+.1} %)", travel, p.travel, 100.0 * dx);
    // the dive alone (from rest): within 10 % of its steady time and travel
    let d = &r.segments[0];
    assert!((d.duration - d.planned_duration).abs() < 0.1 * d.planned_duration, "{d:?}");
    assert!(d.end.distance(&d.planned_end) < 0.1 * p.segments[0].start.distance(&d.planned_end), "{d:?}");
    // the dive ends at 4 m, the swing after its settle time, the climb at the surface
    assert_eq!(r.segments.len(), 3);
    assert!(r.segments[0].trigger.is_some() && r.segments[2].trigger.is_some());
    assert!(r.segments[1].trigger.is_none());
    assert!((r.segments[1].duration - SWING).abs() < 0.1 + 1e-9, "{:?}", r.segments[1]);
    assert!(r.segments[2].end_depth <= 0.0);
    // the heading is held: the track stays within 1 m of the planned line at 30°
    let h = 30f64.to_radians();
    let off = r.track.iter().map(|q| (-q.north * h.sin() + q.east * h.cos()).abs()).fold(0.0, f64::max);
    assert!(off < 1.0, "off the 30° line by {off:.2} m");
    // ballast: 40 g → −40 g once; mass 5 mm → −5 mm
    assert!((r.usage.ballast_moved - 0.080).abs() < 0.002, "{:?}", r.usage);
    assert!((r.usage.movable_mass_travel - 0.010).abs() < 0.0005, "{:?}", r.usage);
    assert_eq!(r.usage.total_time, r.duration);
}

#[test]
fn a_yo_in_a_cross_current_drifts_by_current_times_time() {
    let model = Model::new(&grace());
    let (p, _, _) = yo(&model);
    let still = run(&p, Current::Still);
    // 0.05 m/s across the 30° track (towards 120°)
    let c = 120f64.to_radians();
    let v = [0.05 * c.cos(), 0.05 * c.sin(), 0.0];
    let moving = run(&p, Current::uniform(v).unwrap());
    let t = moving.duration;
    let d = [moving.drift.north - still.drift.north, moving.drift.east - still.drift.east];
    let want = [v[0] * t, v[1] * t];
    let err = (d[0] - want[0]).hypot(d[1] - want[1]);
    println!("drift in the current minus still water: ({:.3}, {:.3}) m; current × time ({:.3}, {:.3}) m over {t:.1} s (still {:.1} s); |error| {err:.3} m", d[0], d[1], want[0], want[1], still.duration);
    // a uniform current changes nothing but ṗ (Galilean invariance): drift = v_c·t to the
    // tick at which the climb ends (1 tick = 0.1 s → 5 mm); stated tolerance 5 % of the drift
    assert!(err < 0.05 * (0.05 * t), "drift error {err:.3} m");
    assert!((moving.duration - still.duration).abs() <= 0.1 + 1e-9);
}

#[test]
fn a_spiral_segment_reaches_its_depth_and_the_trigger_fires_within_a_tick() {
    let v = grace();
    let model = Model::new(&v);
    let u = Controls::new(0.030, 0.006, 45f64.to_radians());
    let s = spiral::solve(&model, u, None, &NewtonOptions::default()).unwrap();
    let duration = 5.0 / s.vertical_speed;
    let p = plan(vec![seg(0, Motion::Spiral { controls: u, from: 0.0, to: 5.0 }, Point::new(0.0, 0.0), 0.0, Point::new(0.0, 0.0), 5.0, duration)]);
    let r = run(&p, Current::Still);
    let sr = &r.segments[0];
    println!("spiral: vertical {:.4} m/s, radius {:.2} m; planned {:.1} s, simulated {:.1} s; end depth {:.4}; trigger {:?}", s.vertical_speed, s.radius, duration, sr.duration, sr.end_depth, sr.trigger);
    assert_eq!(sr.kind, SegmentKind::Spiral);
    let trig = sr.trigger.expect("depth-ended");
    assert!(trig.depth >= 5.0 && sr.end_depth >= 5.0);
    // the true crossing: between the last track point above 5 m and the first below
    let k = r.track.iter().position(|q| q.depth >= 5.0).unwrap();
    let (a, b) = (&r.track[k - 1], &r.track[k]);
    let crossing = a.t + (5.0 - a.depth) / (b.depth - a.depth) * (b.t - a.t);
    println!("crossing at {crossing:.3} s, trigger at {:.3} s", trig.t);
    assert!(trig.t >= crossing && trig.t - crossing <= 0.1 + 1e-9, "trigger {} s, crossing {crossing} s", trig.t);
    // from rest the spiral takes longer than its steady time to spin up, but reaches 5 m
    assert!(sr.duration < 2.0 * duration);
}

#[test]
fn a_plan_below_the_water_depth_is_an_error_naming_the_segment() {
    let model = Model::new(&grace());
    let (p, _, _) = yo(&model);
    let env = Environment { bottom: Bottom::Flat(3.0), ..Default::default() };
    let e = execute(&grace(), &p, &env, &ExecuteOptions::default()).unwrap_err();
    println!("{e}");
    match &e {
        ExecuteError::Grounded { at, water_depth } => {
            assert_eq!(at.segment, 0);
            assert_eq!(*water_depth, 3.0);
            assert!(at.depth > 3.0 && at.depth < 3.05);
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().starts_with("segment 0 (glide) at t = "), "{e}");
}

#[test]
fn a_glide_that_cannot_reach_its_depth_is_stuck() {
    // neutral buoyancy: no depth progress
    let model = Model::new(&grace());
    let (mut down, _) = glide_segment(&model, DIVE, 0.0, Point::new(0.0, 0.0), 0.0, 4.0);
    if let Motion::Glide { controls, .. } = &mut down.motion {
        controls.m0 = 0.0;
    }
    let p = plan(vec![down]);
    let e = execute(&grace(), &p, &Environment::default(), &ExecuteOptions::default()).unwrap_err();
    println!("{e}");
    assert!(matches!(e, ExecuteError::Stalled { at, .. } if at.segment == 0 && (at.t - 60.0).abs() < 1e-6), "{e}");
}

#[test]
fn the_virtual_sensor_logs_rate_times_time_samples() {
    let model = Model::new(&grace());
    let (mut p, _, _) = yo(&model);
    // a swim first, so the log covers the surface too
    let start = Point::new(-20.0, 0.0);
    p.segments.insert(0, seg(0, Motion::Surface { speed: 0.2, heading: 0.0 }, start, 0.0, Point::new(0.0, 0.0), 0.0, 100.0));
    let env = Environment { field: Some(Field::Bloom(Bloom::wintergreen(Point::new(5.0, 5.0)))), stations: vec![Point::new(0.0, 0.0)], ..Default::default() };
    let opts = ExecuteOptions { sensor: SensorSpec { rate: 2.0, depth_bin: 0.5 }, ..Default::default() };
    let r = execute(&grace(), &p, &env, &opts).unwrap();
    let n = r.samples.len();
    println!("{n} samples over {:.1} s at 2 Hz; bins {:?}; arrival {:?}", r.duration, r.bins, r.arrivals);
    assert_eq!(n as f64, (2.0 * r.duration).floor());
    assert!((r.samples[0].t - 0.5).abs() < 1e-12);
    // the swim is the first segment; the arrival is at station 0 within the radius
    assert_eq!(r.arrivals.len(), 1);
    assert_eq!(r.arrivals[0].station, Some(0));
    assert!(r.arrivals[0].error <= 1.0);
    // the bins count the underwater samples, 8 bins of 0.5 m to 4 m and a few past it
    let under = r.samples.iter().filter(|s| s.depth > 0.0).count();
    assert_eq!(r.bins.iter().map(|b| b.samples).sum::<usize>(), under);
    assert!(r.bins.len() >= 8);
    // the readings rise with depth towards the bloom's 4.5 m maximum
    let deepest = r.samples.iter().max_by(|a, b| a.depth.total_cmp(&b.depth)).unwrap();
    let surface = r.samples.first().unwrap();
    assert!(deepest.reading > surface.reading + 3.0, "{} vs {}", deepest.reading, surface.reading);
}

#[test]
fn a_segment_over_its_time_cap_is_an_error() {
    let model = Model::new(&grace());
    let (mut down, _) = glide_segment(&model, DIVE, 0.0, Point::new(0.0, 0.0), 0.0, 8.0);
    // planned 5 s: the cap is max(3 × 5 s, 5 s + 60 s) = 65 s; the dive needs about 110 s
    down.duration = 5.0;
    let e = execute(&grace(), &plan(vec![down]), &Environment::default(), &ExecuteOptions::default()).unwrap_err();
    println!("{e}");
    assert!(matches!(e, ExecuteError::TimeCap { at, cap, .. } if at.segment == 0 && cap == 65.0 && (at.t - 65.1).abs() < 1e-6), "{e}");
}

#[test]
fn grace_instruments_and_a_time_series_current_run_on_mission_time() {
    let model = Model::new(&grace());
    let (p, _, _) = yo(&model);
    // Grace's noisy 10 Hz instruments: the yo still ends at the surface, the dive's trigger
    // within a tick of the true crossing of 4 m (the pressure sensor's noise aside)
    let opts = ExecuteOptions { instruments: glidefish::sim::sensors::SensorSuite::grace(), ..Default::default() };
    let r = execute(&grace(), &p, &Environment::default(), &opts).unwrap_or_else(|e| panic!("{e}"));
    let still = run(&p, Current::Still);
    println!("Grace's instruments: {:.1} s (ideal {:.1} s), dive trigger {:?}", r.duration, still.duration, r.segments[0].trigger);
    assert!((r.duration - still.duration).abs() < 0.05 * still.duration);
    let trig = r.segments[0].trigger.unwrap();
    assert!((trig.depth - 4.0).abs() < 0.1, "{trig:?}");
    // a time series that is constant is the uniform current, whatever the mission time
    let v = [0.03, -0.02, 0.0];
    let uniform = run(&p, Current::uniform(v).unwrap());
    let series = run(&p, Current::series(vec![(0.0, v), (50.0, v), (1000.0, v)]).unwrap());
    assert_eq!(uniform.duration, series.duration);
    let d = (uniform.drift.north - series.drift.north).hypot(uniform.drift.east - series.drift.east);
    assert!(d < 1e-6, "{d}");
    // a series that turns on at 100 s: the dive (57 s) is in still water, the climb is not
    let late = run(&p, Current::series(vec![(0.0, [0.0; 3]), (100.0, [0.0; 3]), (100.1, v), (1000.0, v)]).unwrap());
    let dive = (late.segments[0].drift.north - still.segments[0].drift.north).hypot(late.segments[0].drift.east - still.segments[0].drift.east);
    assert!(dive < 1e-9, "the dive drifted {dive} m in a current not yet on");
    let climb = late.segments[2].drift.east - still.segments[2].drift.east;
    println!("late current: the climb drifts {climb:.3} m east more than in still water");
    assert!(climb < -0.5);
}
