//! Time one 300 s closed-loop run of Grace at 10 Hz (issue 12 asks for under 5 ms): the
//! Chapter 7 heading autopilot ((7.26), the defaults of `HeadingRequest::section_7_3` with a
//! wide boundary layer, ε = 20 rad/s, that converges) from the §7.3 initial state, 40 g and
//! 5 mm, on ideal and on Grace's instruments.
//!
//! `cargo run --release -p glidefish --example closed_loop_timing`

use std::time::Instant;

use glidefish::heading::run::{run, HeadingRequest};
use glidefish::sim::sensors::SensorSuite;
use glidefish::vehicle::builtin;

fn main() {
    let v = builtin::load("grace").unwrap();
    for (name, sensors, eps) in [("ideal instruments, ε = 20 rad/s (converges)", SensorSuite::ideal(), 20.0), ("Grace's instruments, ε = 20 rad/s", SensorSuite::grace(), 20.0), ("ideal instruments, ε = 1 rad/s (limit cycle)", SensorSuite::ideal(), 1.0)] {
        let mut req = HeadingRequest::section_7_3();
        req.duration = std::env::args().nth(1).map_or(300.0, |a| a.parse().unwrap());
        req.regime.window = req.regime.window.min(req.duration);
        req.sensors = sensors;
        req.settings.epsilon = eps;
        let mut best = f64::INFINITY;
        let mut last = None;
        for _ in 0..20 {
            let t0 = Instant::now();
            let out = run(&v, &req).unwrap();
            best = best.min(t0.elapsed().as_secs_f64());
            last = Some(out);
        }
        let out = last.unwrap();
        let st = out.trajectory.stats;
        println!(
            "300 s at 10 Hz, {name}: {:.3} ms (best of 20); {} samples, {} steps, {} field evaluations; regime {}",
            best * 1e3,
            out.trajectory.samples.len(),
            st.accepted + st.rejected,
            st.evaluations,
            out.regime.regime.name()
        );
    }
}
