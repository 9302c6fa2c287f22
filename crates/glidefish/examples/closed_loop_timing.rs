//! Time one 300 s closed-loop run of Grace at 10 Hz (issue 12 asks for under 5 ms): a yaw PD
//! law on perfect instruments, the §7.3 initial state, 40 g and 5 mm.
//!
//! `cargo run --release -p glidefish --example closed_loop_timing`

use std::time::Instant;

use glidefish::dynamics::Controls;
use glidefish::sim::closed_loop::{self, Autopilot, Commands, LoopConfig, Perfect, Readings};
use glidefish::sim::{ControlSchedule, InitialState, Simulator};
use glidefish::vehicle::builtin;

struct Pd;
impl Autopilot for Pd {
    fn step(&mut self, _t: f64, r: &Readings) -> Commands {
        let [phi, theta, psi] = r.attitude;
        let yaw_rate = (phi.sin() * r.rates[1] + phi.cos() * r.rates[2]) / theta.cos();
        Commands::tail((-0.8 * psi - 2.0 * yaw_rate).clamp(-0.5, 0.5))
    }
}

fn main() {
    field_cost();
    let d = std::f64::consts::PI / 180.0;
    let sim = Simulator::new(&builtin::load("grace").unwrap());
    let init = InitialState { position: [0.0; 3], phi: 0.0, theta: -30.0 * d, psi: 30.0 * d, velocity: [0.27, 0.0, 0.0], rate: [0.0; 3] };
    let sched = ControlSchedule::constant(Controls::new(0.040, 0.005, 0.0));
    let cfg = LoopConfig { duration: 300.0, period: 0.1, ..Default::default() };
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..20 {
        let t0 = Instant::now();
        let run = closed_loop::run(&sim, &init, &sched, &mut Pd, &mut Perfect::default(), &cfg).unwrap();
        best = best.min(t0.elapsed().as_secs_f64());
        last = Some(run);
    }
    let run = last.unwrap();
    println!(
        "300 s at 10 Hz: {:.3} ms (best of 20); {} ticks, {} segments, {} steps, {} field evaluations",
        best * 1e3,
        run.tick_count,
        run.segments,
        run.trajectory.stats.accepted + run.trajectory.stats.rejected,
        run.trajectory.stats.evaluations
    );
}

#[allow(dead_code)]
fn field_cost() {
    let sim = Simulator::new(&builtin::load("grace").unwrap());
    let x0: [f64; 13] = InitialState { position: [0.0; 3], phi: 0.1, theta: -0.4, psi: 0.3, velocity: [0.27, 0.01, 0.02], rate: [0.01, 0.02, 0.03] }.to_state().into();
    let u = Controls::new(0.04, 0.005, 0.1);
    let n = 2_000_000;
    let t0 = Instant::now();
    let mut acc = 0.0;
    let mut x = x0;
    for i in 0..n {
        x[7] = 0.27 + (i % 7) as f64 * 1e-6;
        let f = sim.plant_field(0.0, std::hint::black_box(&x), u, [0.0; 3]);
        acc += f[8];
    }
    println!("plant_field: {:.1} ns per evaluation ({acc:e})", t0.elapsed().as_secs_f64() / n as f64 * 1e9);
}
