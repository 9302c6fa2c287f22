//! Criterion benchmarks of the H∞ synthesis (issue 13): one `lti::hinfsyn` on the seeded
//! random plants of `examples/hinfsyn_timing.rs` (n = 12 and n = 20; 3 disturbances, 2
//! controls, 3 performance outputs, 2 measurements), without and with the closed-loop H∞
//! norm. The side-by-side with python-control is `bench/hinfsyn_vs_python.py`.
//!
//! `cargo bench -p glidefish --bench hinfsyn`

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use glidefish::lti::{hinfsyn, HinfOptions};

#[path = "../tests/support/hinf_plants.rs"]
mod hinf_plants;
use hinf_plants::timing_plant;

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("hinfsyn");
    g.measurement_time(Duration::from_secs(5)).sample_size(30);
    let plain = HinfOptions { closed_loop_norm: false, ..HinfOptions::default() };
    for n in [12usize, 20] {
        let p = timing_plant(n as u64, n);
        g.bench_function(format!("n{n}"), |b| b.iter(|| hinfsyn(black_box(&p), 2, 2, &plain).unwrap()));
        g.bench_function(format!("n{n}_with_norm"), |b| b.iter(|| hinfsyn(black_box(&p), 2, 2, &HinfOptions::default()).unwrap()));
    }
    g.finish();
}

criterion_group!(hinfsyn_benches, benches);
criterion_main!(hinfsyn_benches);
