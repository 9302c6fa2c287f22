//! Criterion benchmarks of the mission planner (issue 14).
//!
//! `cargo bench -p glidefish --bench mission_plan`
//!
//! - `coverage_200x100_20m_0.5m`: the coverage planner on a 200 m × 100 m rectangle at 20 m
//!   horizontal and 0.5 m vertical resolution, 6 m of water, Grace (50 stations; six spiral
//!   candidates and five yo speeds, each planned twice; the issue asks for under 1 s);
//! - `two_leg`: a surface swim and one yo (the energy test's mission).

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use glidefish::mission::plan::coverage::{plan_coverage, CoverageRequest};
use glidefish::mission::plan::{make_plan, PlanOptions};
use glidefish::mission::spec::{GlideChoice, Leg, Limits, Mission, Point, SensorSpec, Station, Target};
use glidefish::sim::current::Current;
use glidefish::vehicle::builtin;

fn mission(stations: Vec<Station>, legs: Vec<Leg>) -> Mission {
    Mission {
        name: "bench".into(),
        vehicle: "grace".into(),
        origin: None,
        start: Point::new(0.0, 0.0),
        stations,
        current: Current::Still,
        limits: Limits { battery_energy: 200.0 * 3600.0, max_depth: 10.0, max_time: 48.0 * 3600.0 },
        sensor: SensorSpec { rate: 1.0, depth_bin: 0.5 },
        area: None,
        resolution: None,
        area_water_depth: None,
        legs,
    }
}

fn benches(c: &mut Criterion) {
    let v = builtin::load("grace").unwrap();
    let opts = PlanOptions::default();
    let rect = vec![Point::new(0.0, 0.0), Point::new(0.0, 200.0), Point::new(100.0, 200.0), Point::new(100.0, 0.0)];
    let req = CoverageRequest { polygon: rect, horizontal: 20.0, vertical: 0.5, water_depth: 6.0 };
    let base = mission(vec![], vec![]);
    let two = mission(
        vec![Station { name: "A".into(), position: Point::new(30.0, 0.0), geo: None, sampling_depths: vec![], water_depth: 6.0 }],
        vec![
            Leg::Swim { to: Target::Station(0), speed: None },
            Leg::Yo { towards: None, dive_to: 2.0, climb_to: 0.0, cycles: 1, glide: GlideChoice::Controls { m0: 0.040, r_p1: 0.005 } },
        ],
    );
    let mut g = c.benchmark_group("mission_plan");
    g.measurement_time(Duration::from_secs(10)).sample_size(10);
    g.bench_function("coverage_200x100_20m_0.5m", |b| b.iter(|| plan_coverage(&base, &v, black_box(&req), &opts).unwrap()));
    g.bench_function("two_leg", |b| b.iter(|| make_plan(black_box(&two), &v, &opts).unwrap()));
    g.finish();
}

criterion_group!(mission_plan, benches);
criterion_main!(mission_plan);
