//! Check a spiral sweep against simulation at every point: simulate the full model 600 s
//! from the dissertation's initial state at each grid point and compare where it ends with
//! the sweep's spiral (issue 11). Prints counts and the worst differences.
//!
//! `cargo run --release --example sweep_vs_simulation` (the 7,452-point grid).

use glidefish::continuation::grid::spiral_grid;
use glidefish::continuation::ContinuationOptions;
use glidefish::dynamics::{derived, Controls};
use glidefish::equilibrium::NewtonOptions;
use glidefish::sim::{ControlSchedule, InitialState, SimConfig, Simulator};
use glidefish::vehicle::builtin;
use rayon::prelude::*;

fn range(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let n = ((hi - lo) / step).round() as usize;
    (0..=n).map(|i| lo + step * i as f64).collect()
}

fn main() {
    let v = builtin::load("miniature-glider").unwrap();
    let d = std::f64::consts::PI / 180.0;
    let (m0, rp1, tail) = (range(0.005, 0.040, 0.001), range(0.001, 0.009, 0.001), range(5.0 * d, 60.0 * d, 2.5 * d));
    let g = spiral_grid(&v, &m0, &rp1, &tail, &NewtonOptions::default(), &ContinuationOptions::default()).unwrap();
    let sim = Simulator::new(&v);
    let cfg = SimConfig { duration: 600.0, sample_interval: 1.0, ..SimConfig::default() };
    let results: Vec<_> = g
        .par_iter()
        .map(|p| {
            let t = sim.simulate(&InitialState::dissertation_spiral_start(), &ControlSchedule::constant(p.controls), &cfg);
            let t = match t {
                Ok(t) => t,
                Err(e) => return (p, None, format!("sim error {e}")),
            };
            // settled: the last 100 s change by less than 1e-4 rad and 1e-5 m/s
            let n = t.samples.len();
            let a = derived(&t.samples[n - 101].state);
            let b = derived(&t.samples[n - 1].state);
            let settled = (a.theta - b.theta).abs() < 1e-4 && (a.phi - b.phi).abs() < 1e-4 && (a.speed - b.speed).abs() < 1e-5;
            (p, Some((settled, b.theta / d, b.phi / d, b.speed)), String::new())
        })
        .collect();
    let (mut settled, mut matched, mut mismatched, mut unsettled) = (0, 0, 0, 0);
    let mut worst = 0.0f64;
    for (p, r, e) in &results {
        let Some((ok, th, ph, sp)) = r else {
            println!("{:?}: {e}", p.controls);
            continue;
        };
        if !ok {
            unsettled += 1;
            continue;
        }
        settled += 1;
        match &p.outcome {
            Ok(rec) => {
                let diff = (rec.theta_deg - th).abs().max((rec.phi_deg - ph).abs());
                if diff < 0.01 {
                    matched += 1;
                    worst = worst.max(diff);
                } else {
                    mismatched += 1;
                    let u: Controls = p.controls;
                    println!("mismatch m0 {:.0} g r_p1 {:.1} cm tail {:.1}°: sweep θ {:.3} φ {:.3} (spirals {}, stable {}), simulation θ {th:.3} φ {ph:.3} V {sp:.4}", u.m0 * 1e3, u.r_p1 * 1e2, u.tail / d, rec.theta_deg, rec.phi_deg, p.spirals, p.stable_spirals);
                }
            }
            Err(e) => println!("settled but failed {:?}: {e}", p.controls),
        }
    }
    println!("points {} settled {settled} matched {matched} (worst {worst:.2e}°) mismatched {mismatched} not settled {unsettled}", g.len());
}
