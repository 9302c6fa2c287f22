//! Criterion benchmarks of the arclength continuation (issue 11).
//!
//! `cargo bench -p glidefish --bench continuation`
//!
//! - `branch_500`: the miniature glider's spiral branch at m0 = 15 g, r_p1 = 0.3 cm over
//!   tail angles 5°–60° with the largest step cut to 0.0045 so that it has about 530 points,
//!   with the stability of every point and its two folds and Hopf point located (the issue
//!   asks for under 50 ms);
//! - `branch_default`: the same branch with the default steps (about 120 points);
//! - `spirals_at`: every spiral at 15 g, 0.3 cm, 39.2° (three branches traced).

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use glidefish::continuation::coexisting::spirals_at;
use glidefish::continuation::{spiral_branch, BranchRequest, ContinuationOptions, Direction, Parameter};
use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::NewtonOptions;
use glidefish::vehicle::{builtin, Control};

const DEG: f64 = std::f64::consts::PI / 180.0;

fn benches(c: &mut Criterion) {
    let v = builtin::load("miniature-glider").unwrap();
    let m = Model::new(&v);
    let newton = NewtonOptions::default();
    let request = BranchRequest { controls: Controls::new(0.015, 0.003, 5.0 * DEG), parameter: Parameter::Control(Control::Tail), range: (5.0 * DEG, 60.0 * DEG), direction: Direction::Increasing };
    let fine = ContinuationOptions { initial_step: 0.002, max_step: 0.0045, ..Default::default() };
    let b = spiral_branch(&m, &request, None, &fine, &newton).unwrap();
    eprintln!("branch_500: {} points, {} special points", b.points.len(), b.special.len());
    let mut g = c.benchmark_group("continuation");
    g.measurement_time(Duration::from_secs(5)).sample_size(30);
    g.bench_function("branch_500", |bch| bch.iter(|| spiral_branch(&m, black_box(&request), None, &fine, &newton).unwrap()));
    let default = ContinuationOptions::default();
    g.bench_function("branch_default", |bch| bch.iter(|| spiral_branch(&m, black_box(&request), None, &default, &newton).unwrap()));
    g.bench_function("spirals_at", |bch| bch.iter(|| spirals_at(&v, black_box(Controls::new(0.015, 0.003, 39.2 * DEG)), &newton, &default).unwrap()));
    g.finish();
}

criterion_group!(group, benches);
criterion_main!(group);
