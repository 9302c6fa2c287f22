//! Criterion benchmarks of the model and the simulator (issue: foundation).
//!
//! `cargo bench -p glidefish --bench model`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use glidefish::dynamics::{self, Controls, Model};
use glidefish::sim::dopri::DopriOptions;
use glidefish::sim::{ControlSchedule, InitialState, SimConfig, Simulator};
use glidefish::vehicle::builtin;

fn benches(c: &mut Criterion) {
    let v = builtin::load("miniature-glider").unwrap();
    let model = Model::new(&v);
    let x = dynamics::state_from_euler([0.0, 0.0, 5.0], -0.6, -0.73, 0.4, [0.28, 0.02, -0.004], [-0.28, -0.23, 0.26]);
    let u = Controls::new(0.030, 0.005, 45f64.to_radians());
    c.bench_function("vector_field", |b| b.iter(|| model.field(black_box(&x), black_box(&u))));
    c.bench_function("jacobian_state_13x13", |b| b.iter(|| model.jacobian_state(black_box(&x), black_box(&u))));
    c.bench_function("jacobian_controls_13x3", |b| b.iter(|| model.jacobian_controls(black_box(&x), black_box(&u))));

    let sim = Simulator::new(&v);
    let sched = ControlSchedule::constant(u);
    let init = InitialState::dissertation_spiral_start();
    let cfg = SimConfig {
        duration: 60.0,
        sample_interval: 60.0,
        integrator: DopriOptions { rtol: 1e-8, atol: 1e-10, ..Default::default() },
        ..Default::default()
    };
    c.bench_function("trajectory_60s_rtol1e-8", |b| b.iter(|| sim.simulate(black_box(&init), &sched, &cfg).unwrap()));
}

criterion_group!(model_benches, benches);
criterion_main!(model_benches);
