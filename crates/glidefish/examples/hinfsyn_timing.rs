//! Time one H∞ synthesis (`lti::hinfsyn`) on seeded random generalised plants of n = 12 and
//! n = 20 states (3 disturbances, 2 controls, 3 performance outputs, 2 measurements, D₁₁ and
//! D₂₂ ≠ 0), and print the plants, γ and the median times as JSON for
//! `bench/hinfsyn_vs_python.py`, which times python-control's `hinfsyn` on the same plants.
//!
//! `cargo run --release -p glidefish --example hinfsyn_timing [-- REPEATS]`

use std::time::Instant;

use glidefish::lti::{hinfsyn, HinfOptions, StateSpace};
use nalgebra::DMatrix;

/// xorshift64*, the generator of the oracle test (`tests/hinfsyn_oracle.rs`).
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

/// The oracle test's random plant: A in ±1.5/√n, B, C in ±1, D in ±0.3 with identity blocks
/// in D₁₂ and D₂₁.
fn random_plant(rng: &mut Rng, n: usize, m1: usize, m2: usize, p1: usize, p2: usize) -> StateSpace {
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

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let repeats: usize = std::env::args().nth(1).map_or(50, |a| a.parse().expect("REPEATS is a number"));
    let mut out = Vec::new();
    for (n, seed) in [(12usize, 12u64), (20, 20)] {
        let mut rng = Rng(0x0b5e_55ed_0000_0000 + seed);
        let p = random_plant(&mut rng, n, 3, 2, 3, 2);
        let plain = HinfOptions { closed_loop_norm: false, ..HinfOptions::default() };
        let time = |opts: &HinfOptions| {
            median(
                (0..repeats)
                    .map(|_| {
                        let t = Instant::now();
                        std::hint::black_box(hinfsyn(&p, 2, 2, opts).unwrap());
                        t.elapsed().as_secs_f64()
                    })
                    .collect(),
            )
        };
        let syn = hinfsyn(&p, 2, 2, &HinfOptions::default()).unwrap();
        let t_plain = time(&plain);
        let t_norm = time(&HinfOptions::default());
        out.push(serde_json::json!({
            "n": n, "nmeas": 2, "ncon": 2,
            "A": rows(p.a()), "B": rows(p.b()), "C": rows(p.c()), "D": rows(p.d()),
            "gamma": syn.gamma, "closed_loop_norm": syn.closed_loop_norm, "iterations": syn.iterations,
            "seconds": t_plain, "seconds_with_norm": t_norm, "repeats": repeats,
        }));
    }
    println!("{}", serde_json::to_string(&out).unwrap());
}
