//! Times one trajectory of the built-in miniature glider and prints JSON with the model's
//! parameters, the initial and final states and the timing, for `bench/peer_simulate.py`,
//! which runs the same trajectory with scipy side by side.
//!
//! `cargo run --release -p glidefish --example trajectory_timing -- [duration_s] [rtol] [atol] [repeats]`

use std::time::Instant;

use glidefish::dynamics::Controls;
use glidefish::sim::dopri::DopriOptions;
use glidefish::sim::{ControlSchedule, InitialState, SimConfig, Simulator};
use glidefish::vehicle::builtin;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, d: f64| args.get(i).and_then(|s| s.parse::<f64>().ok()).unwrap_or(d);
    let (duration, rtol, atol) = (num(0, 60.0), num(1, 1e-8), num(2, 1e-10));
    let repeats = num(3, 200.0) as usize;
    let v = builtin::load("miniature-glider").unwrap();
    let sim = Simulator::new(&v);
    let u = Controls::new(0.030, 0.005, 45f64.to_radians());
    let sched = ControlSchedule::constant(u);
    let init = InitialState::dissertation_spiral_start();
    let cfg = SimConfig {
        duration,
        sample_interval: duration, // only the end point: measure integration, not output
        integrator: DopriOptions { rtol, atol, ..Default::default() },
        ..Default::default()
    };
    let mut times = Vec::with_capacity(repeats);
    let mut last = None;
    for _ in 0..repeats.max(1) {
        let t0 = Instant::now();
        let tr = sim.simulate(&init, &sched, &cfg).expect("simulation");
        times.push(t0.elapsed().as_secs_f64());
        last = Some(tr);
    }
    times.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let tr = last.unwrap();
    let m = &sim.model;
    let h = &m.hydro;
    let fmt = |x: &[f64]| format!("[{}]", x.iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(", "));
    let x0: Vec<f64> = init.to_state().iter().copied().collect();
    let xf: Vec<f64> = tr.samples.last().unwrap().state.iter().copied().collect();
    println!(
        "{{\"m\": {}, \"j\": {}, \"movable\": {:e}, \"rp_fixed\": {}, \"mw_rw\": {}, \"g\": {:e},\n \
         \"hydro\": {{\"k_d0\": {:e}, \"k_d_alpha\": {:e}, \"k_d_delta\": {:e}, \"k_s_beta\": {:e}, \"k_s_delta\": {:e}, \"k_l0\": {:e}, \"k_l_alpha\": {:e}, \"k_mr_beta\": {:e}, \"k_m0\": {:e}, \"k_mp_alpha\": {:e}, \"k_my_beta\": {:e}, \"k_my_delta\": {:e}, \"k_q\": {}}},\n \
         \"controls\": [{:e}, {:e}, {:e}], \"duration\": {duration}, \"rtol\": {rtol:e}, \"atol\": {atol:e},\n \
         \"x0\": {}, \"x_final\": {},\n \"median_s\": {:e}, \"min_s\": {:e}, \"repeats\": {}, \"accepted\": {}, \"rejected\": {}, \"evaluations\": {}}}",
        fmt(&m.m), fmt(&m.j), m.movable, fmt(&m.rp_fixed), fmt(&m.mw_rw), m.g,
        h.k_d0, h.k_d_alpha, h.k_d_delta, h.k_s_beta, h.k_s_delta, h.k_l0, h.k_l_alpha, h.k_mr_beta, h.k_m0, h.k_mp_alpha, h.k_my_beta, h.k_my_delta, fmt(&h.k_q),
        u.m0, u.r_p1, u.tail, fmt(&x0), fmt(&xf),
        times[times.len() / 2], times[0], times.len(), tr.stats.accepted, tr.stats.rejected, tr.stats.evaluations
    );
}
