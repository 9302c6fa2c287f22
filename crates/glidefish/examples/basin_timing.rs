//! Times the basin trajectories of `bench/peer_basin.py`: N initial states drawn (seeded,
//! uniformly, as `glidefish basin --random N --seed S`) in the (φ, θ, v1) box of Fig 5.2,
//! each simulated with the basin convergence rule of [`glidefish::ensemble::basin`] on one
//! thread. Prints JSON with the model's parameters, the target spiral, the rule, the initial
//! states, every outcome and the per-trajectory time. (How the time divides between the
//! vector field and the integrator is measured by `examples/integrator_overhead.rs`.)
//!
//! `cargo run --release -p glidefish --example basin_timing -- [n] [seed] [repeats] [max_time_s]`

use std::hint::black_box;
use std::time::Instant;

use glidefish::ensemble::basin::{self, Ending};

mod common;

fn list(x: &[f64]) -> String {
    format!("[{}]", x.iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(", "))
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, d: f64| args.get(i).and_then(|s| s.parse::<f64>().ok()).unwrap_or(d);
    let n = num(0, 200.0) as u64;
    let seed = num(1, 1.0) as u64;
    let repeats = num(2, 5.0).max(1.0) as usize;
    let max_time = num(3, 200.0);

    let bench = common::BasinBench::new();
    let (model, u) = (&bench.model, bench.controls);
    let spec = bench.spec(max_time);
    let starts = bench.starts(n, seed);
    let go = |s: &[f64; 9]| basin::run(&spec, s[0], s[1], s[2], [s[3], s[4], s[5]], [s[6], s[7], s[8]]);

    // the ensemble, `repeats` times on one thread; the fastest repeat counts (least disturbed)
    let mut best = f64::INFINITY;
    let mut outcomes = Vec::new();
    for _ in 0..repeats {
        let t0 = Instant::now();
        let o: Vec<_> = starts.iter().map(|s| black_box(go(black_box(s)))).collect();
        best = best.min(t0.elapsed().as_secs_f64());
        outcomes = o;
    }
    let evaluations: u64 = outcomes.iter().map(|o| o.evaluations).sum();
    let steps: u64 = outcomes.iter().map(|o| o.steps).sum();

    let rows: Vec<String> = outcomes
        .iter()
        .zip(&starts)
        .map(|(o, s)| {
            format!(
                "{{\"x0\": {}, \"converged\": {}, \"time_s\": {}, \"final_time_s\": {:e}, \"steps\": {}, \"evaluations\": {}}}",
                list(s),
                o.ending == Ending::Converged,
                if o.time.is_finite() { format!("{:e}", o.time) } else { "null".into() },
                o.final_time,
                o.steps,
                o.evaluations
            )
        })
        .collect();
    let m = model;
    let h = &m.hydro;
    println!(
        "{{\"m\": {}, \"j\": {}, \"movable\": {:e}, \"rp_fixed\": {}, \"mw_rw\": {}, \"g\": {:e},\n \
         \"hydro\": {{\"k_d0\": {:e}, \"k_d_alpha\": {:e}, \"k_d_delta\": {:e}, \"k_s_beta\": {:e}, \"k_s_delta\": {:e}, \"k_l0\": {:e}, \"k_l_alpha\": {:e}, \"k_mr_beta\": {:e}, \"k_m0\": {:e}, \"k_mp_alpha\": {:e}, \"k_my_beta\": {:e}, \"k_my_delta\": {:e}, \"k_q\": {}}},\n \
         \"controls\": [{:e}, {:e}, {:e}],\n \"target\": {}, \"band\": [{:e}, {:e}, {:e}], \"dwell_s\": {:e}, \"max_time_s\": {:e}, \"check_interval_s\": {:e}, \"rtol\": {:e}, \"atol\": {:e},\n \
         \"n\": {n}, \"seed\": {seed}, \"repeats\": {repeats}, \"total_s\": {best:e}, \"per_trajectory_s\": {:e}, \"steps\": {steps}, \"evaluations\": {evaluations},\n \
         \"runs\": [\n  {}\n ]}}",
        list(&m.m), list(&m.j), m.movable, list(&m.rp_fixed), list(&m.mw_rw), m.g,
        h.k_d0, h.k_d_alpha, h.k_d_delta, h.k_s_beta, h.k_s_delta, h.k_l0, h.k_l_alpha, h.k_mr_beta, h.k_m0, h.k_mp_alpha, h.k_my_beta, h.k_my_delta, list(&h.k_q),
        u.m0, u.r_p1, u.tail,
        list(&spec.target), spec.band.angle, spec.band.speed, spec.band.rate, spec.dwell, spec.max_time, spec.check_interval, spec.integrator.rtol, spec.integrator.atol,
        best / n as f64,
        rows.join(",\n  ")
    );
}
