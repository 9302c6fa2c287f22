//! Criterion benchmarks of the H∞ synthesis (issue 13): one `lti::hinfsyn` on the seeded
//! random plants of `examples/hinfsyn_timing.rs` (n = 12 and n = 20; 3 disturbances, 2
//! controls, 3 performance outputs, 2 measurements), without and with the closed-loop H∞
//! norm. The side-by-side with python-control is `bench/hinfsyn_vs_python.py`.
//!
//! `cargo bench -p glidefish --bench hinfsyn`

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use glidefish::lti::{hinfsyn, HinfOptions, StateSpace};
use nalgebra::DMatrix;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let v = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (v >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    fn matrix(&mut self, r: usize, c: usize) -> DMatrix<f64> {
        DMatrix::from_fn(r, c, |_, _| self.next())
    }
}

fn random_plant(seed: u64, n: usize) -> StateSpace {
    let mut rng = Rng(0x0b5e_55ed_0000_0000 + seed);
    let (m1, m2, p1, p2) = (3, 2, 3, 2);
    let a = rng.matrix(n, n) * (1.5 / (n as f64).sqrt());
    let b = rng.matrix(n, m1 + m2);
    let c = rng.matrix(p1 + p2, n);
    let mut d = rng.matrix(p1 + p2, m1 + m2) * 0.3;
    for i in 0..m2 {
        d[(p1 - 1 - i, m1 + i)] += 1.0;
    }
    for i in 0..p2 {
        d[(p1 + i, m1 - 1 - i)] += 1.0;
    }
    StateSpace::new(a, b, c, d).unwrap()
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("hinfsyn");
    g.measurement_time(Duration::from_secs(5)).sample_size(30);
    let plain = HinfOptions { closed_loop_norm: false, ..HinfOptions::default() };
    for n in [12usize, 20] {
        let p = random_plant(n as u64, n);
        g.bench_function(format!("n{n}"), |b| b.iter(|| hinfsyn(black_box(&p), 2, 2, &plain).unwrap()));
        g.bench_function(format!("n{n}_with_norm"), |b| b.iter(|| hinfsyn(black_box(&p), 2, 2, &HinfOptions::default()).unwrap()));
    }
    g.finish();
}

criterion_group!(hinfsyn_benches, benches);
criterion_main!(hinfsyn_benches);
