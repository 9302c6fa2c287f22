//! Criterion benchmarks of the LTI toolkit (issue 13): the H∞ norm (Hamiltonian level sets)
//! and balanced truncation (Hammarling factors, square root) at n = 12, 20, 50 on seeded random
//! stable systems with 3 inputs and 3 outputs.
//!
//! `cargo bench -p glidefish --bench lti`

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use glidefish::lti::{balanced_truncation, hinf_norm, StateSpace};

#[allow(dead_code)]
mod systems {
    include!("../src/lti/test_systems.rs");
}

fn system(n: usize) -> StateSpace {
    let mut rng = systems::Rng::new(1300 + n as u64);
    StateSpace::new(rng.stable_matrix(n), rng.matrix(n, 3), rng.matrix(3, n), rng.matrix(3, 3) * 0.1).unwrap()
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("lti");
    g.measurement_time(Duration::from_secs(5)).sample_size(20);
    for n in [12, 20, 50] {
        let sys = system(n);
        g.bench_with_input(BenchmarkId::new("hinf_norm", n), &sys, |b, s| b.iter(|| hinf_norm(black_box(s)).unwrap()));
        g.bench_with_input(BenchmarkId::new("balred_half", n), &sys, |b, s| b.iter(|| balanced_truncation(black_box(s), n / 2).unwrap()));
    }
    g.finish();
}

criterion_group!(lti, benches);
criterion_main!(lti);
