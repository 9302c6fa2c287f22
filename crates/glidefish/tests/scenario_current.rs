//! Scenario `[current]` tables and `[disturbance]` (issue 12, item 2): what they read, and
//! errors that name the line, the field, the value and what is allowed.

use glidefish::sim::current::{Axis, CurrentError};
use glidefish::sim::disturbance::{DisturbanceError, RandomWalk};
use glidefish::sim::scenario::{parse, ScenarioError};
use glidefish::sim::{Current, Disturbance};

#[test]
fn tables_tides_and_disturbances_are_read_in_si() {
    let s = parse("[current]\nprofile = [[\"0m\", \"10cm/s\", \"0m/s\", \"0m/s\"], [\"50m\", \"0m/s\", \"5cm/s\", \"0m/s\"]]\n").unwrap();
    let Some(Current::Profile(t)) = s.current else { panic!("{:?}", s.current) };
    assert_eq!(t.axis(), Axis::Depth);
    assert_eq!(t.rows(), &[(0.0, [0.1, 0.0, 0.0]), (50.0, [0.0, 0.05, 0.0])]);
    let s = parse("[current]\nseries = [[\"0s\", \"0m/s\", \"0m/s\", \"0m/s\"], [\"2min\", \"0.1m/s\", \"0m/s\", \"0m/s\"]]\n").unwrap();
    let Some(Current::Series(t)) = s.current else { panic!() };
    assert_eq!(t.rows()[1].0, 120.0);
    let s = parse("[current.tide]\nmean = [\"0.02m/s\", \"0m/s\", \"0m/s\"]\namplitude = [\"0.1m/s\", \"0m/s\", \"0m/s\"]\nperiod = \"12.42h\"\nphase = \"90deg\"\n").unwrap();
    let Some(Current::Tidal(td)) = s.current else { panic!() };
    assert!((td.period - 12.42 * 3600.0).abs() < 1e-9 && (td.phase - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    let s = parse("[disturbance]\nyaw_moment = \"1e-4N*m\"\nrandom_walk = { intensity = \"2e-5N*m/sqrt(s)\", seed = 7 }\n").unwrap();
    assert_eq!(s.disturbance, Some(Disturbance { yaw_moment: 1e-4, random_walk: Some(RandomWalk { intensity: 2e-5, seed: 7 }) }));
    // the present uniform form is unchanged
    let s = parse("[current]\nvelocity = [\"0.05m/s\", \"0m/s\", \"0m/s\"]\n").unwrap();
    assert_eq!(s.current, Some(Current::Uniform([0.05, 0.0, 0.0])));
}

fn err(text: &str) -> ScenarioError {
    let e = parse(text).unwrap_err();
    eprintln!("{e}");
    e
}

#[test]
fn bad_currents_name_their_row() {
    // rows out of order: the second row, on line 4
    let e = err("duration = \"60s\"\n[current]\nprofile = [[\"10m\", \"0m/s\", \"0m/s\", \"0m/s\"],\n  [\"5m\", \"0m/s\", \"0m/s\", \"0m/s\"]]\n");
    assert_eq!((e.line(), e.field()), (Some(4), Some("current.profile[1]")), "{e}");
    assert!(matches!(e, ScenarioError::Current { source: CurrentError::NotIncreasing { row: 1, .. }, .. }));
    assert!(e.to_string().contains("depth must increase strictly: 5 m follows 10 m"), "{e}");
    // a speed beyond the bound
    let e = err("[current]\nseries = [[\"0s\", \"0m/s\", \"0m/s\", \"0m/s\"], [\"10s\", \"12m/s\", \"0m/s\", \"0m/s\"]]\n");
    assert_eq!(e.field(), Some("current.series[1]"));
    assert!(e.to_string().contains("at most 10 m/s"), "{e}");
    // a unit that is not a speed, and a depth written as a time
    let e = err("[current]\nseries = [[\"0s\", \"0.1m\", \"0m/s\", \"0m/s\"]]\n");
    assert!(matches!(e, ScenarioError::Quantity { .. }) && e.field() == Some("current.series[0]") && e.line() == Some(2), "{e:?}");
    let e = err("[current]\nprofile = [[\"0s\", \"0m/s\", \"0m/s\", \"0m/s\"]]\n");
    assert_eq!(e.field(), Some("current.profile[0]"));
    // a down component that varies with depth
    let e = err("[current]\nprofile = [[\"0m\", \"0m/s\", \"0m/s\", \"0m/s\"], [\"5m\", \"0m/s\", \"0m/s\", \"1cm/s\"]]\n");
    assert!(matches!(e, ScenarioError::Current { source: CurrentError::VerticalShear { .. }, .. }) && e.to_string().contains("divergence-free"), "{e}");
    // an empty table, a row of three, two forms at once
    let e = err("[current]\nseries = []\n");
    assert!(matches!(e, ScenarioError::Current { source: CurrentError::Empty, .. }) && e.field() == Some("current.series"), "{e:?}");
    let e = err("[current]\nseries = [[\"0s\", \"0m/s\", \"0m/s\"]]\n");
    assert!(matches!(e, ScenarioError::Syntax { .. }) && e.line() == Some(2), "{e:?}");
    let e = err("[current]\nvelocity = [\"0m/s\", \"0m/s\", \"0m/s\"]\nseries = [[\"0s\", \"0m/s\", \"0m/s\", \"0m/s\"]]\n");
    assert!(matches!(e, ScenarioError::Conflict { field: "current.series", other: "current.velocity", .. }) && e.line() == Some(3), "{e:?}");
    // a tide with no period
    let e = err("[current.tide]\namplitude = [\"0.1m/s\", \"0m/s\", \"0m/s\"]\nperiod = \"0s\"\n");
    assert_eq!((e.line(), e.field()), (Some(3), Some("current.tide.period")), "{e}");
}

#[test]
fn bad_disturbances_name_their_field() {
    let e = err("[disturbance]\nyaw_moment = \"3N*m\"\n");
    assert_eq!((e.line(), e.field()), (Some(2), Some("disturbance.yaw_moment")), "{e}");
    assert!(matches!(e, ScenarioError::Disturbance { source: DisturbanceError::YawMoment { .. }, .. }) && e.to_string().contains("at most 1 N*m"), "{e}");
    let e = err("[disturbance]\nyaw_moment = \"3deg\"\n");
    assert!(matches!(e, ScenarioError::Quantity { .. }) && e.field() == Some("disturbance.yaw_moment"), "{e:?}");
    let e = err("[disturbance]\nrandom_walk = { intensity = \"2e-5N*m\", seed = 1 }\n");
    assert_eq!(e.field(), Some("disturbance.random_walk.intensity"));
    assert!(e.to_string().contains("per square root of a second"), "{e}");
    let e = err("[disturbance]\nrandom_walk = { intensity = \"-2e-5N*m/sqrt(s)\", seed = 1 }\n");
    assert!(matches!(e, ScenarioError::Disturbance { source: DisturbanceError::Intensity { .. }, .. }), "{e:?}");
    let e = err("[disturbance]\nrandom_walk = { intensity = \"2e-5N*m/sqrt(s)\", seed = -1 }\n");
    assert_eq!(e.field(), Some("disturbance.random_walk.seed"));
    let e = err("[disturbance]\nrandom_walk = { intensity = \"2e-5N*m/sqrt(s)\" }\n");
    assert!(matches!(e, ScenarioError::Syntax { .. }) && e.to_string().contains("seed"), "{e}");
}
