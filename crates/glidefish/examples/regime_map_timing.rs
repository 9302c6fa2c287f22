//! Times a regime map of Chapter 7's heading controller (issue 12: "a 10⁴-run regime map takes
//! under 1 minute on 2 cores"): an n×n×n×n grid over ε (log-spaced 0.1..20 rad/s), the tail
//! limit (10°..60°), k1 (10..50) and k2 (0.8..1.2), everything else §7.3's run
//! (`HeadingRequest::section_7_3`, 60 s unless given), on every core rayon gives (set
//! RAYON_NUM_THREADS to choose), through the ensemble runner in memory. Prints the runs per
//! second, the tally, and what one run's time is spent on (the run's glide and relative-degree
//! set-up against the whole run, on one thread).
//!
//! `cargo run --release -p glidefish --example regime_map_timing -- [n per axis = 10] [duration_s = 60]`

use std::time::Instant;

use glidefish::dynamics::{state_from_euler, Controls, Model};
use glidefish::ensemble::runner::{NoProgress, NoSink};
use glidefish::heading::map::{self, RegimeMap, RegimeTag};
use glidefish::heading::relative_degree::yaw_relative_degree;
use glidefish::heading::run::{self as heading_run, glide_equilibrium, HeadingRequest};
use glidefish::vehicle::builtin;

fn spaced(n: usize, lo: f64, hi: f64, log: bool) -> Vec<f64> {
    if n == 1 {
        return vec![lo];
    }
    (0..n)
        .map(|i| {
            let f = i as f64 / (n - 1) as f64;
            if log {
                lo * (hi / lo).powf(f)
            } else {
                lo + (hi - lo) * f
            }
        })
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n = args.first().and_then(|s| s.parse::<usize>().ok()).unwrap_or(10).max(1);
    let duration = args.get(1).and_then(|s| s.parse::<f64>().ok()).unwrap_or(60.0);
    let vehicle = builtin::load("grace").expect("the built-in Grace");
    let base = HeadingRequest { duration, ..HeadingRequest::section_7_3() };
    let m = RegimeMap {
        vehicle: &vehicle,
        base: base.clone(),
        epsilon: spaced(n, 0.1, 20.0, true),
        tail_limit: spaced(n, 10.0, 60.0, false).into_iter().map(f64::to_radians).collect(),
        k1: spaced(n, 10.0, 50.0, false),
        k2: spaced(n, 0.8, 1.2, false),
    };
    let threads = rayon::current_num_threads();
    let t0 = Instant::now();
    let summary = map::run(&m, &mut NoSink, &mut NoProgress, 2048).expect("a valid map");
    let wall = t0.elapsed().as_secs_f64();
    let runs = m.len();

    // one thread: the set-up every run repeats (the glide x_e of (7.25), L_g L_f h) against
    // a whole run, over the same grid points
    let k = 50u64.min(runs);
    let model = Model::new(&vehicle);
    let t1 = Instant::now();
    for _ in 0..k {
        let (g, x_e) = glide_equilibrium(&model, base.m0, base.r_p1, 0.0).expect("the glide");
        let x = state_from_euler([0.0; 3], 0.0, g.theta, 0.0, [x_e[3], x_e[4], x_e[5]], [0.0; 3]);
        std::hint::black_box(yaw_relative_degree(&model, &x, &Controls::new(base.m0, base.r_p1, 0.0)));
    }
    let setup = t1.elapsed().as_secs_f64() / k as f64;
    let t2 = Instant::now();
    let mut ticks = 0usize;
    for i in 0..k {
        let o = heading_run::run(&vehicle, &m.request(i * (runs / k))).expect("a run");
        ticks += o.ticks.len();
    }
    let one = t2.elapsed().as_secs_f64() / k as f64;

    println!("regime map {n}×{n}×{n}×{n} = {runs} runs of {duration} s (T = {} s) on {threads} threads", base.period);
    println!("  wall {wall:.2} s, {:.0} runs/s, {:.2} ms per run per thread", runs as f64 / wall, 1e3 * wall * threads as f64 / runs as f64);
    println!("  one thread: {:.3} ms per run ({:.0} controller ticks), of which {:.3} ms ({:.1} %) the glide x_e and L_gL_fh", 1e3 * one, ticks as f64 / k as f64, 1e3 * setup, 100.0 * setup / one);
    for t in RegimeTag::ALL {
        println!("  {:<14} {:>7} ({:.1} %)", t.label(), summary.count(t), summary.percent(summary.count(t)));
    }
    if let Some(f) = summary.fastest {
        println!("  fastest converged: ε = {} rad/s, limit {:.1}°, k1 = {}, k2 = {}: settled at {:.2} s", f.epsilon_rad_s, f.tail_limit_deg, f.k1, f.k2, f.settling_time_s);
    }
}
