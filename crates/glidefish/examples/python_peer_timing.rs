//! The Rust side of `bench/python_vs_rust.py`: the same work as the Python bindings' calls,
//! timed in-process, printed as JSON.
//!
//! ```text
//! cargo run --release -p glidefish --example python_peer_timing -- [repeats] [sweep_repeats] [sim_repeats]
//! ```
//! * `spiral_s`: median of `repeats` (default 3000) `spiral::solve` + `stability` +
//!   `SpiralRecord::new` at (30 g, 0.5 cm, 45°) — what `Vehicle.spiral` computes.
//! * `sweep_s`: median of `sweep_repeats` (default 5) `equilibrium::sweep::spiral_grid` over
//!   100 m0 (10–40 g) × 100 tail (20–60°) at r_p1 = 0.5 cm, 10⁴ points on all cores — what
//!   `sweep_spiral(..., grid=True)` computes.
//! * `simulate_s`: median of `sim_repeats` (default 5) runs of the README's main job (120 s
//!   from the dissertation's spiral start at 30 g, 0.5 cm, 45°, samples every 0.1 s), its
//!   rows (`SampleRecord`) and its summary (`RunSummary`, the long-time motion) — the CLI's
//!   `simulate` without process start, file writing and plotting.

use std::time::Instant;

use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::record::SpiralRecord;
use glidefish::equilibrium::{spiral, sweep, NewtonOptions};
use glidefish::sim::motion::ClassifyOptions;
use glidefish::sim::summary::RunSummary;
use glidefish::sim::{ControlSchedule, InitialState, SimConfig, Simulator};
use glidefish::vehicle::builtin;

/// Median and minimum of `n` timed calls (the minimum is the robust figure on a busy machine).
fn median<R>(n: usize, mut f: impl FnMut() -> R) -> (f64, f64) {
    let mut t = Vec::with_capacity(n);
    for _ in 0..n.max(1) {
        let t0 = Instant::now();
        std::hint::black_box(f());
        t.push(t0.elapsed().as_secs_f64());
    }
    t.sort_by(f64::total_cmp);
    (t[t.len() / 2], t[0])
}

fn main() {
    let args: Vec<usize> = std::env::args().skip(1).map(|a| a.parse().expect("counts are integers")).collect();
    let (repeats, sweep_repeats, sim_repeats) = (args.first().copied().unwrap_or(3000), args.get(1).copied().unwrap_or(5), args.get(2).copied().unwrap_or(5));
    let v = builtin::load("miniature-glider").expect("built-in vehicle");
    let model = Model::new(&v);
    let opts = NewtonOptions::default();
    let u = Controls::new(0.030, 0.005, 45f64.to_radians());
    let spiral_s = median(repeats, || {
        let s = spiral::solve(&model, u, None, &opts).expect("the spiral of Table 5.2");
        let st = s.stability(&model).expect("its stability");
        SpiralRecord::new(&v.name, &s, &st, None)
    });
    let m0: Vec<f64> = (0..100).map(|i| 0.010 + 0.030 * i as f64 / 99.0).collect();
    let tail: Vec<f64> = (0..100).map(|i| (20.0 + 40.0 * i as f64 / 99.0).to_radians()).collect();
    let mut converged = 0;
    let sweep_s = median(sweep_repeats, || {
        let rows = sweep::spiral_grid(&v, &m0, &[0.005], &tail, &opts).expect("in range");
        converged = rows.iter().filter(|p| p.outcome.is_ok()).count();
        rows
    });
    let sim = Simulator::new(&v);
    let sched = ControlSchedule::constant(u);
    let cfg = SimConfig { duration: 120.0, ..SimConfig::default() };
    let init = InitialState::dissertation_spiral_start();
    let mut samples = 0;
    let simulate_s = median(sim_repeats, || {
        let traj = sim.simulate(&init, &sched, &cfg).expect("the main job");
        let rows = traj.records();
        samples = rows.len();
        let rs = RunSummary::new(&v.name, &sim.model, &traj, &sched, &ClassifyOptions::default());
        (rows, rs)
    });
    println!(
        "{{\"spiral_s\": {:e}, \"spiral_min_s\": {:e}, \"spiral_repeats\": {repeats}, \"sweep_s\": {:e}, \"sweep_min_s\": {:e}, \"sweep_points\": {}, \"sweep_converged\": {converged}, \"sweep_repeats\": {sweep_repeats}, \"simulate_s\": {:e}, \"simulate_min_s\": {:e}, \"simulate_samples\": {samples}, \"sim_repeats\": {sim_repeats}, \"threads\": {}}}",
        spiral_s.0,
        spiral_s.1,
        sweep_s.0,
        sweep_s.1,
        m0.len() * tail.len(),
        simulate_s.0,
        simulate_s.1,
        rayon::current_num_threads()
    );
}
