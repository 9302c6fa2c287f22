//! The mission planner (issue 14, item 3): legs → segments, the energy accounting, the fit
//! check, the Wintergreen Lake glide of §9.2.

use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::{glide, spiral, NewtonOptions};
use glidefish::mission::plan::{self, PlanError, PlanOptions, Violation};
use glidefish::mission::spec::{GlideChoice, Leg, Limits, Mission, Motion, Point, SensorSpec, SpiralChoice, Station, Target};
use glidefish::sim::current::Current;
use glidefish::vehicle::{builtin, Vehicle};

/// A mission in code (the file reader is another module's). The one place that builds a
/// `Mission` literal in this file.
fn mission(stations: Vec<Station>, legs: Vec<Leg>) -> Mission {
    Mission {
        name: "test".into(),
        vehicle: "grace".into(),
        origin: None,
        start: Point::new(0.0, 0.0),
        stations,
        current: Current::Still,
        limits: Limits { battery_energy: 20.0 * 3600.0, max_depth: 10.0, max_time: 4.0 * 3600.0 },
        sensor: SensorSpec { rate: 1.0, depth_bin: 0.5 },
        area: None,
        resolution: None,
        area_water_depth: None,
        legs,
    }
}

fn station(name: &str, north: f64, east: f64, water_depth: f64) -> Station {
    Station { name: name.into(), position: Point::new(north, east), geo: None, sampling_depths: vec![1.0, 2.0], water_depth }
}

fn grace() -> Vehicle {
    builtin::load("grace").unwrap()
}

/// Grace with ideal pump and movable mass: transitions take no time.
fn grace_ideal() -> Vehicle {
    let mut v = grace();
    for a in [&mut v.actuators.m0, &mut v.actuators.r_p1, &mut v.actuators.tail] {
        a.rate_limit = f64::INFINITY;
        a.time_constant = 0.0;
    }
    v
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1e-12)
}

fn two_leg_mission() -> Mission {
    mission(
        vec![station("A", 30.0, 0.0, 6.0)],
        vec![
            Leg::Swim { to: Target::Station(0), speed: None },
            Leg::Yo { towards: None, dive_to: 2.0, climb_to: 0.0, cycles: 1, glide: GlideChoice::Controls { m0: 0.040, r_p1: 0.005 } },
        ],
    )
}

#[test]
fn energy_of_a_two_leg_mission_matches_the_hand_calculation() {
    let v = grace();
    let report = plan::plan(&two_leg_mission(), &v, &PlanOptions::default()).unwrap();
    let m = Model::new(&v);
    let o = NewtonOptions::default();
    let dive = glide::solve(&m, Controls::new(0.040, 0.005, 0.0), None, &o).unwrap();
    let climb = glide::solve(&m, Controls::new(-0.040, -0.005, 0.0), None, &o).unwrap();
    // Hand calculation, with the assumed [energy] defaults of Grace (e_pump = 3 J/g,
    // e_depth = 0.04 J/g/m, 2 J/cm, servo 4 W, hotel 1.5 W, surface 0.15 m/s at 6 W) and its
    // actuators (pump 2 g/s, τ 0.5 s; movable mass 1.5 cm/s, τ 0.2 s):
    //
    // Leg 1, swim 30 m at 0.15 m/s: T = 200 s; propulsion 6 W × 200 s = 1200 J, hotel
    //   1.5 W × 200 s = 300 J.
    // Leg 2, yo to 2 m at (40 g, 5 mm), climb at (−40 g, −5 mm):
    //   transition 1, (0, 0) → (40 g, 5 mm) at the surface: the pump is the slowest,
    //     T1 = 40 g / 2 g/s + 0.5 s = 20.5 s (the movable mass: 0.5/1.5 + 0.2 = 0.53 s);
    //     pump 0.040 kg × (3000 J/kg + 40 J/(kg·m) × 0 m) = 120 J; movable mass
    //     0.5 cm × 2 J/cm = 1 J; during it the vehicle sinks by ½ ż_dive T1.
    //   glide down to 2 m at ż_dive = 0.0762 m/s: T = (2 − ½ ż_dive T1) / ż_dive.
    //   transition 2, (40 g, 5 mm) → (−40 g, −5 mm) at 2 m: T2 = 80/2 + 0.5 = 40.5 s; pump
    //     0.080 kg × (3000 + 40 × 2) J/kg = 246.4 J; movable mass 1 cm × 2 J/cm = 2 J; the
    //     depth changes by ½ (ż_dive + ż_climb) T2.
    //   glide up to 0 at ż_climb = −0.0808 m/s.
    //   Tail: never moves: servo 0 J. Hotel: 1.5 W × the leg's duration.
    // Totals: pump 120 + 246.4 = 366.4 J; movable mass 3 J; propulsion 1200 J.
    let (zd, zc) = (dive.vertical_speed, climb.vertical_speed);
    let (t1, t2) = (20.5, 40.5);
    let z1 = 0.5 * zd * t1;
    let z2 = 2.0 + 0.5 * (zd + zc) * t2;
    let yo_time = t1 + (2.0 - z1) / zd + t2 + z2 / -zc;
    let hotel = 1.5 * (200.0 + yo_time);
    let e = report.plan.energy;
    println!("pump {} J, movable mass {} J, servo {} J, hotel {} J (hand {hotel}), propulsion {} J, total {} J", e.pump, e.movable_mass, e.servo, e.hotel, e.propulsion, e.total());
    assert!(close(e.pump, 366.4, 1e-12), "{}", e.pump);
    assert!(close(e.movable_mass, 3.0, 1e-12), "{}", e.movable_mass);
    assert_eq!(e.servo, 0.0);
    assert!(close(e.propulsion, 1200.0, 1e-12), "{}", e.propulsion);
    assert!(close(e.hotel, hotel, 1e-12), "{} vs {hotel}", e.hotel);
    assert!(close(report.plan.duration, 200.0 + yo_time, 1e-12));
    // per leg
    assert!(close(report.legs[0].energy.total(), 1500.0, 1e-12));
    assert!(close(report.legs[1].energy.total(), 366.4 + 3.0 + 1.5 * yo_time, 1e-12));
    // the segments of the yo, in order
    let kinds: Vec<&str> = report.plan.segments.iter().map(|s| match s.motion {
        Motion::Surface { .. } => "surface",
        Motion::Transition { .. } => "transition",
        Motion::Glide { .. } => "glide",
        Motion::Spiral { .. } => "spiral",
        Motion::Hold => "hold",
    }).collect();
    assert_eq!(kinds, ["surface", "transition", "glide", "transition", "glide"]);
    assert!(report.fits());
}

#[test]
fn a_mission_over_the_battery_budget_is_refused_naming_the_constraint() {
    let v = grace();
    let mut m = two_leg_mission();
    m.limits.battery_energy = 1000.0;
    m.limits.max_time = 100.0;
    let err = plan::plan(&m, &v, &PlanOptions::default()).unwrap_err();
    let msg = err.to_string();
    println!("{msg}");
    let PlanError::Infeasible(violations) = &err else { panic!("{err:?}") };
    assert_eq!(violations.iter().map(Violation::constraint).collect::<Vec<_>>(), ["battery", "max_time"]);
    assert!(matches!(violations[0], Violation::Battery { required, available } if required > 1800.0 && available == 1000.0));
    assert!(msg.contains("battery (limits.battery): the plan needs") && msg.contains("the battery holds 1000 J"), "{msg}");
    assert!(err.is_input_error());
    // make_plan still returns the plan, with the verdict
    let report = plan::make_plan(&m, &v, &PlanOptions::default()).unwrap();
    assert!(!report.fits());
    assert_eq!(report.plan.segments.len(), 5);
}

#[test]
fn a_yo_travels_twice_its_depth_over_the_tangent_of_the_glide_angle() {
    // Ideal actuators: no transitions, so the yo is two steady glides.
    let v = grace_ideal();
    let xi = 30f64.to_radians();
    let m = mission(vec![], vec![Leg::Yo { towards: Some(Target::Point(Point::new(0.0, 100.0))), dive_to: 3.0, climb_to: 0.0, cycles: 2, glide: GlideChoice::Path { glide_angle: xi, speed: 0.2 } }]);
    let r = plan::plan(&m, &v, &PlanOptions::default()).unwrap();
    let want = 2.0 * 2.0 * 3.0 / xi.tan();
    println!("travel {} m, 2 cycles × 2·3 m/tan 30° = {want} m", r.plan.travel);
    assert!(close(r.plan.travel, want, 1e-9), "{}", r.plan.travel);
    // heading east: the end is due east
    let end = r.plan.segments.last().unwrap().end;
    assert!(end.north.abs() < 1e-9 && close(end.east, want, 1e-9), "{end:?}");
    assert_eq!(r.plan.segments.len(), 4);
    // the controls are the inverse glide's, inside the ranges
    let Motion::Glide { controls, .. } = r.plan.segments[0].motion else { panic!() };
    let g = glide::solve_inverse(&Model::new(&v), -xi, 0.2, &NewtonOptions::default()).unwrap();
    assert!(close(controls.m0, g.m0, 1e-12) && close(controls.r_p1, g.r_p1, 1e-12));
}

#[test]
fn wintergreen_lake_glide_beside_the_14_m_between_the_logged_fixes() {
    // §9.2: a glide whose start and end GPS fixes are about 14 m apart. Fig. 9.6's depth is
    // not legible in the OCR; take 3.5 m (the deepest Hydrolab reading at that site is
    // 3.55 m), a dive from the surface and the climb back.
    let v = grace();
    let opts = PlanOptions::default();
    let base = mission(vec![], vec![]);
    // at the experiments' controls (40 g, 5 mm, §7.4)
    let mut m = base.clone();
    m.legs = vec![Leg::Yo { towards: None, dive_to: 3.5, climb_to: 0.0, cycles: 1, glide: GlideChoice::Controls { m0: 0.040, r_p1: 0.005 } }];
    let at_40g = plan::plan(&m, &v, &opts).unwrap();
    println!("at m0 = 40 g, r_p1 = 5 mm: planned travel {:.2} m in {:.1} s (the fixes: 14 m)", at_40g.plan.travel, at_40g.plan.duration);
    // the glide angle that gives 14 m at Grace's speed (0.18 m/s at 40 g)
    let (xi, r) = plan::glide_angle_for_travel(&base, &v, 3.5, 0.0, 0.18, 14.0, &opts).unwrap();
    let Motion::Glide { controls: dive, .. } = r.plan.segments[1].motion else { panic!() };
    let Motion::Glide { controls: climb, .. } = r.plan.segments[3].motion else { panic!() };
    println!(
        "14 m: glide angle {:.2}°, dive m0 = {:.2} g, r_p1 = {:.3} cm; climb m0 = {:.2} g, r_p1 = {:.3} cm; {:.1} s; without transitions 2·3.5/tan ξ = {:.2} m",
        xi.to_degrees(), dive.m0 * 1e3, dive.r_p1 * 100.0, climb.m0 * 1e3, climb.r_p1 * 100.0, r.plan.duration, 7.0 / xi.tan()
    );
    assert!(close(r.plan.travel, 14.0, 1e-6), "{}", r.plan.travel);
    assert!(xi > 20f64.to_radians() && xi < 60f64.to_radians());
    assert!(v.check_controls(&dive).is_ok() && v.check_controls(&climb).is_ok());
    // the 40 g glide is flatter than the one that fits 14 m
    assert!(at_40g.plan.travel > 14.0);
}

#[test]
fn out_of_range_controls_name_the_leg_the_control_and_the_range() {
    let v = grace();
    // 20° at 0.3 m/s needs m0 ≈ 138 g; Grace's pump holds ±100 g
    let m = mission(vec![], vec![Leg::Hold { duration: 5.0 }, Leg::Yo { towards: None, dive_to: 3.0, climb_to: 0.0, cycles: 1, glide: GlideChoice::Path { glide_angle: 20f64.to_radians(), speed: 0.3 } }]);
    let err = plan::plan(&m, &v, &PlanOptions::default()).unwrap_err();
    let msg = err.to_string();
    println!("{msg}");
    assert!(matches!(err, PlanError::OutOfRange { leg: 1, .. }), "{err:?}");
    assert!(msg.starts_with("leg 2: m0 = 138.") && msg.contains("[-100g, 100g]"), "{msg}");
    // a dive by controls outside the range, too
    let m = mission(vec![], vec![Leg::Yo { towards: None, dive_to: 3.0, climb_to: 0.0, cycles: 1, glide: GlideChoice::Controls { m0: 0.04, r_p1: 0.03 } }]);
    let msg = plan::plan(&m, &v, &PlanOptions::default()).unwrap_err().to_string();
    assert!(msg.starts_with("leg 1: r_p1 = 3cm is outside"), "{msg}");
}

#[test]
fn a_spiral_below_the_water_depth_less_the_clearance_is_refused() {
    let v = grace();
    let m = mission(
        vec![station("B", 10.0, 0.0, 3.0)],
        vec![Leg::Spiral { at: Some(Target::Station(0)), down_to: 2.8, up_to: 0.0, spiral: SpiralChoice::Auto }],
    );
    let err = plan::plan(&m, &v, &PlanOptions::default()).unwrap_err();
    let msg = err.to_string();
    println!("{msg}");
    let PlanError::Infeasible(vs) = &err else { panic!("{err:?}") };
    assert_eq!(vs.len(), 1);
    assert!(matches!(&vs[0], Violation::WaterDepth { station, leg: 0, water_depth, .. } if station == "B" && *water_depth == 3.0));
    assert!(msg.contains("water_depth (station B): leg 1 reaches"), "{msg}");
    // and max_depth
    let mut m = m;
    m.stations[0].water_depth = 20.0;
    m.limits.max_depth = 2.0;
    let msg = plan::plan(&m, &v, &PlanOptions::default()).unwrap_err().to_string();
    assert!(msg.contains("max_depth (limits.max_depth): leg 1 reaches"), "{msg}");
}

#[test]
fn a_spiral_leg_swims_to_its_station_and_solves_its_ascent() {
    let v = grace();
    let m = mission(
        vec![station("B", 20.0, 0.0, 6.0)],
        vec![Leg::Spiral { at: Some(Target::Station(0)), down_to: 4.0, up_to: 0.0, spiral: SpiralChoice::Controls(Controls::new(0.03, 0.006, 45f64.to_radians())) }],
    );
    let r = plan::plan(&m, &v, &PlanOptions::default()).unwrap();
    assert!(matches!(r.plan.segments[0].motion, Motion::Surface { .. }));
    let spirals: Vec<_> = r.plan.segments.iter().filter_map(|s| match s.motion { Motion::Spiral { controls, .. } => Some((controls, s)), _ => None }).collect();
    assert_eq!(spirals.len(), 2);
    let model = Model::new(&v);
    let o = NewtonOptions::default();
    let down = spiral::solve(&model, spirals[0].0, None, &o).unwrap();
    let up = spiral::solve(&model, spirals[1].0, None, &o).unwrap();
    // the ascent at (−m0, −r_p1, δ) is no mirror of the descent
    println!("down ż = {:.4} m/s, R = {:.3} m; up ż = {:.4} m/s, R = {:.3} m", down.vertical_speed, down.radius, up.vertical_speed, up.radius);
    assert!((up.vertical_speed + down.vertical_speed).abs() > 0.01);
    let s_up = spirals[1].1;
    assert!(close(s_up.duration, (s_up.start_depth - s_up.end_depth) / -up.vertical_speed, 1e-12));
    // samples: 1 Hz × the time in each 0.5 m bin
    let bins = &r.bins[0];
    assert_eq!(bins.station, Some(0));
    let under: f64 = r.plan.segments.iter().filter(|s| !matches!(s.motion, Motion::Surface { .. })).map(|s| s.duration).sum();
    let t: f64 = bins.bins.iter().map(|b| b.time).sum();
    assert!(close(t, under, 1e-9), "{t} vs {under}");
    for b in &bins.bins {
        assert_eq!(b.samples, b.time.floor() as u64);
    }
}

#[test]
fn a_swim_crabs_into_a_cross_current() {
    let v = grace();
    let mut m = mission(vec![station("A", 30.0, 0.0, 6.0)], vec![Leg::Swim { to: Target::Station(0), speed: Some(0.15) }]);
    m.current = Current::uniform([0.0, 0.05, 0.0]).unwrap();
    let r = plan::plan(&m, &v, &PlanOptions::default()).unwrap();
    let want = 30.0 / (0.15f64 * 0.15 - 0.05 * 0.05).sqrt();
    assert!(close(r.plan.duration, want, 1e-12), "{} vs {want}", r.plan.duration);
    let Motion::Surface { heading, .. } = r.plan.segments[0].motion else { panic!() };
    assert!(close(heading, -(0.05f64 / 0.15).asin(), 1e-12), "{heading}");
    // a current faster than the swim across the track
    m.current = Current::uniform([0.0, 0.2, 0.0]).unwrap();
    let err = plan::plan(&m, &v, &PlanOptions::default()).unwrap_err();
    assert!(matches!(err, PlanError::CurrentTooStrong { leg: 0, .. }), "{err:?}");
}

#[test]
fn bad_legs_are_named() {
    let v = grace();
    let cases: Vec<(Leg, &str)> = vec![
        (Leg::Yo { towards: None, dive_to: -1.0, climb_to: 0.0, cycles: 1, glide: GlideChoice::Auto }, "leg 1: dive_to = -1"),
        (Leg::Yo { towards: None, dive_to: 3.0, climb_to: 3.0, cycles: 1, glide: GlideChoice::Auto }, "leg 1: climb_to = 3"),
        (Leg::Yo { towards: None, dive_to: 3.0, climb_to: 0.0, cycles: 0, glide: GlideChoice::Auto }, "leg 1: cycles = 0"),
        (Leg::Yo { towards: None, dive_to: 3.0, climb_to: 0.0, cycles: u32::MAX, glide: GlideChoice::Auto }, "leg 1: cycles = 4294967295 is not allowed: a yo has 1 to 10000 cycles"),
        (Leg::Swim { to: Target::Station(4), speed: None }, "leg 1: there is no station 5"),
        (Leg::Hold { duration: f64::NAN }, "leg 1: duration = NaN"),
    ];
    for (leg, want) in cases {
        let err = plan::plan(&mission(vec![], vec![leg]), &v, &PlanOptions::default()).unwrap_err();
        assert!(err.to_string().starts_with(want), "{err}");
        assert!(err.is_input_error());
    }
}
