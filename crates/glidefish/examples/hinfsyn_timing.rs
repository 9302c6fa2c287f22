//! Time one H∞ synthesis (`lti::hinfsyn`) on seeded random generalised plants of n = 12 and
//! n = 20 states (3 disturbances, 2 controls, 3 performance outputs, 2 measurements, D₁₁ and
//! D₂₂ ≠ 0), and print the plants, γ and the median times as JSON for
//! `bench/hinfsyn_vs_python.py`, which times python-control's `hinfsyn` on the same plants.
//!
//! `cargo run --release -p glidefish --example hinfsyn_timing [-- REPEATS]`

use std::time::Instant;

use glidefish::lti::{hinfsyn, HinfOptions};
use nalgebra::DMatrix;

#[path = "../tests/support/hinf_plants.rs"]
mod hinf_plants;
use hinf_plants::timing_plant;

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
        let p = timing_plant(seed, n);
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
