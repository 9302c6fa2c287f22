//! The long-time motion class at the issue-11 points, and the time `settle` and `classify`
//! take (median of repeats, one thread); or a scan over a grid of controls.
//!
//! `cargo run --release -p glidefish --example motion_classes -- [repeats]`
//! `cargo run --release -p glidefish --example motion_classes -- scan VEHICLE DURATION_S M0_G,… RP1_CM,… TAIL_DEG,…`

use std::time::Instant;

use glidefish::dynamics::Controls;
use glidefish::sim::motion::{classify, settle, ClassifyOptions, MotionClass};
use glidefish::sim::{ControlSchedule, InitialState, SimConfig, Simulator};
use glidefish::vehicle::builtin;

fn controls(m0_g: f64, rp1_cm: f64, tail_deg: f64) -> Controls {
    Controls::new(m0_g * 1e-3, rp1_cm * 1e-2, tail_deg.to_radians())
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

fn list(s: &str) -> Vec<f64> {
    s.split(',').map(|x| x.parse().expect("a number")).collect()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let o = ClassifyOptions::default();
    if args.first().map(String::as_str) == Some("scan") {
        let sim = Simulator::new(&builtin::load(&args[1]).expect("a built-in vehicle"));
        let duration: f64 = args[2].parse().expect("a duration");
        for &m0 in &list(&args[3]) {
            for &rp in &list(&args[4]) {
                for &tail in &list(&args[5]) {
                    let c = settle(&sim, controls(m0, rp, tail), None, duration, &o);
                    let name = match &c {
                        Ok(c) => c.name().to_string(),
                        Err(e) => format!("error: {e}"),
                    };
                    println!("{m0} g, {rp} cm, {tail} deg: {name}");
                }
            }
        }
        return;
    }
    let repeats: usize = args.first().map_or(20, |s| s.parse().expect("a count"));
    let sim = Simulator::new(&builtin::load("miniature-glider").unwrap());
    let cfg = SimConfig { duration: 600.0, ..SimConfig::default() };
    println!("point (600 s from the dissertation's start) | class | simulate ms | classify ms | settle ms");
    for (m0, rp, tail) in [(15.0, 0.3, 45.0), (7.0, 0.4, 50.0), (27.0, 0.2, 52.5), (17.0, 0.2, 57.5), (-10.0, 0.0, 30.0)] {
        let u = controls(m0, rp, tail);
        let (mut ts, mut tc, mut tt) = (Vec::new(), Vec::new(), Vec::new());
        let mut class = None;
        for _ in 0..repeats {
            let t = Instant::now();
            let traj = sim.simulate(&InitialState::dissertation_spiral_start(), &ControlSchedule::constant(u), &cfg).unwrap();
            ts.push(t.elapsed().as_secs_f64() * 1e3);
            let t = Instant::now();
            let c = classify(&sim.model, &traj, &o).unwrap();
            tc.push(t.elapsed().as_secs_f64() * 1e3);
            let t = Instant::now();
            let c2 = settle(&sim, u, None, 600.0, &o).unwrap();
            tt.push(t.elapsed().as_secs_f64() * 1e3);
            assert_eq!(c, c2);
            class = Some(c);
        }
        let name = match class.unwrap() {
            MotionClass::Periodic(p) => format!("periodic, T = {:.3} s, orbit {}", p.period, if p.orbit.is_some() { "found" } else { "not found" }),
            c => c.name().to_string(),
        };
        println!("{m0} g, {rp} cm, {tail} deg | {name} | {:.2} | {:.2} | {:.2}", median(ts), median(tc), median(tt));
    }
}
