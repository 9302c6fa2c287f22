//! Criterion benchmarks of the closed loop on the full model (issue 12).
//!
//! `cargo bench -p glidefish --bench closed_loop`
//!
//! - `heading_300s_ideal`: a 300 s heading run of Grace at 10 Hz (the §7.3 start, 40 g, 5 mm,
//!   the sliding-mode autopilot (7.26) with ε = 20 rad/s and a ±15° tail, which converges), on
//!   ideal instruments (the issue asks for under 5 ms);
//! - `heading_300s_grace_sensors`: the same on Grace's noisy 10 Hz instruments;
//! - `heading_300s_limit_cycle`: ε = 1 rad/s, which settles into the relay limit cycle.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use glidefish::heading::run::{run, HeadingRequest};
use glidefish::sim::sensors::SensorSuite;
use glidefish::vehicle::builtin;

fn benches(c: &mut Criterion) {
    let v = builtin::load("grace").unwrap();
    let mut ideal = HeadingRequest::section_7_3();
    ideal.duration = 300.0;
    ideal.settings.epsilon = 20.0;
    let mut noisy = ideal.clone();
    noisy.sensors = SensorSuite::grace();
    let mut cycle = ideal.clone();
    cycle.settings.epsilon = 1.0;
    let mut g = c.benchmark_group("closed_loop");
    g.measurement_time(Duration::from_secs(5)).sample_size(30);
    g.bench_function("heading_300s_ideal", |b| b.iter(|| run(&v, black_box(&ideal)).unwrap()));
    g.bench_function("heading_300s_grace_sensors", |b| b.iter(|| run(&v, black_box(&noisy)).unwrap()));
    g.bench_function("heading_300s_limit_cycle", |b| b.iter(|| run(&v, black_box(&cycle)).unwrap()));
    g.finish();
}

criterion_group!(closed_loop, benches);
criterion_main!(closed_loop);
