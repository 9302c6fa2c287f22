//! The seeded random generalised plants of the H∞ synthesis oracle test, its timing example
//! and its benchmark (one generator, so that the three see the same plants). Included by
//! `#[path]` from `tests/hinfsyn_oracle.rs`, `examples/hinfsyn_timing.rs` and
//! `benches/hinfsyn.rs`.

use glidefish::lti::StateSpace;
use nalgebra::DMatrix;

/// xorshift64*: the seeded generator of the plants, uniform in ±1.
pub struct Rng(pub u64);
impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let v = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (v >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    pub fn matrix(&mut self, r: usize, c: usize) -> DMatrix<f64> {
        DMatrix::from_fn(r, c, |_, _| self.next())
    }
}

/// A random plant: A with entries in ±1.5/√n (eigenvalues of order 1, some unstable), B, C
/// in ±1, D₁₁ and D₂₂ in ±0.3, D₁₂ and D₂₁ ±0.3 plus identity blocks (full rank).
pub fn random_plant(rng: &mut Rng, n: usize, m1: usize, m2: usize, p1: usize, p2: usize) -> StateSpace {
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

/// The timing plants of n states (3 disturbances, 2 controls, 3 performance outputs, 2
/// measurements), seeded by `seed`.
#[allow(dead_code)]
pub fn timing_plant(seed: u64, n: usize) -> StateSpace {
    random_plant(&mut Rng(0x0b5e_55ed_0000_0000 + seed), n, 3, 2, 3, 2)
}
