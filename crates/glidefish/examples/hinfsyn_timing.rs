//! Time one H∞ synthesis (`lti::hinfsyn`) on seeded random generalised plants of n = 12 and
//! n = 20 states (3 disturbances, 2 controls, 3 performance outputs, 2 measurements, D₁₁ and
//! D₂₂ ≠ 0), and print the plants, γ and the median times as JSON for
//! `bench/hinfsyn_vs_python.py`, which times python-control's `hinfsyn` on the same plants.
//!
//! With `--stdin` it also reads plants from standard input (a JSON array of objects with "A",
//! "B", "C", "D" (row lists), "nmeas", "ncon", and a "label") and times them the same way: the
//! bench sends python-control's `rss` plants so that both tools are timed on both sets.
//!
//! `cargo run --release -p glidefish --example hinfsyn_timing [-- REPEATS [--stdin]]`

use std::time::Instant;

use glidefish::lti::{hinfsyn, HinfOptions, StateSpace};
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

fn matrix(v: &serde_json::Value) -> DMatrix<f64> {
    let r: Vec<Vec<f64>> = serde_json::from_value(v.clone()).expect("a matrix is a list of rows of numbers");
    let (nr, nc) = (r.len(), r.first().map_or(0, Vec::len));
    DMatrix::from_fn(nr, nc, |i, j| r[i][j])
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let repeats: usize = args.iter().find(|a| !a.starts_with("--")).map_or(50, |a| a.parse().expect("REPEATS is a number"));
    let mut plants: Vec<(String, StateSpace, usize, usize)> =
        [(12usize, 12u64), (20, 20)].iter().map(|&(n, seed)| (format!("glidefish seed {seed}"), timing_plant(seed, n), 2, 2)).collect();
    if args.iter().any(|a| a == "--stdin") {
        let input: Vec<serde_json::Value> = serde_json::from_reader(std::io::stdin()).expect("stdin holds a JSON array of plants");
        for p in input {
            let g = StateSpace::new(matrix(&p["A"]), matrix(&p["B"]), matrix(&p["C"]), matrix(&p["D"])).expect("consistent plant shapes");
            let label = p["label"].as_str().unwrap_or("stdin").to_string();
            plants.push((label, g, p["nmeas"].as_u64().unwrap() as usize, p["ncon"].as_u64().unwrap() as usize));
        }
    }
    let mut out = Vec::new();
    for (label, p, nmeas, ncon) in plants {
        let plain = HinfOptions { closed_loop_norm: false, ..HinfOptions::default() };
        let time = |opts: &HinfOptions| {
            median(
                (0..repeats)
                    .map(|_| {
                        let t = Instant::now();
                        std::hint::black_box(hinfsyn(&p, nmeas, ncon, opts).unwrap());
                        t.elapsed().as_secs_f64()
                    })
                    .collect(),
            )
        };
        let syn = hinfsyn(&p, nmeas, ncon, &HinfOptions::default()).unwrap();
        let t_plain = time(&plain);
        let t_norm = time(&HinfOptions::default());
        out.push(serde_json::json!({
            "label": label, "n": p.states(), "nmeas": nmeas, "ncon": ncon,
            "A": rows(p.a()), "B": rows(p.b()), "C": rows(p.c()), "D": rows(p.d()),
            "gamma": syn.gamma, "closed_loop_norm": syn.closed_loop_norm, "iterations": syn.iterations,
            "seconds": t_plain, "seconds_with_norm": t_norm, "repeats": repeats,
        }));
    }
    println!("{}", serde_json::to_string(&out).unwrap());
}
