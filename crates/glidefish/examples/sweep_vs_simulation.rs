//! Check a spiral sweep against simulation at every point: simulate the full model 600 s
//! from the dissertation's initial state at each grid point and compare where it ends with
//! the sweep's spiral (issue 11). Prints counts and the worst differences.
//!
//! `cargo run --release --example sweep_vs_simulation` (the 7,452-point grid).

use glidefish::continuation::grid::{spiral_grid, GridOptions};
use glidefish::dynamics::{derived, Controls};
use glidefish::sim::motion::{classify, ClassifyOptions, MotionClass};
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
    let g = spiral_grid(&v, &m0, &rp1, &tail, &GridOptions::default()).unwrap();
    let sim = Simulator::new(&v);
    let model = glidefish::dynamics::Model::new(&v);
    let cfg = SimConfig { duration: 600.0, ..SimConfig::default() };
    let results: Vec<_> = g
        .par_iter()
        .map(|p| {
            let t = sim.simulate(&InitialState::dissertation_spiral_start(), &ControlSchedule::constant(p.controls), &cfg).unwrap();
            let class = classify(&model, &t, &ClassifyOptions::default()).unwrap();
            let b = derived(&t.samples.last().unwrap().state);
            (p, class, b.theta / d, b.phi / d)
        })
        .collect();
    let (mut settled, mut matched, mut mismatched) = (0, 0, 0);
    let mut classes = std::collections::BTreeMap::new();
    let mut worst = 0.0f64;
    for (p, class, th, ph) in &results {
        *classes.entry(class.name()).or_insert(0) += 1;
        let MotionClass::SteadySpiral(s) = class else { continue };
        settled += 1;
        match &p.outcome {
            Ok(rec) => {
                let diff = (rec.theta_deg - s.theta / d).abs().max((rec.phi_deg - s.phi / d).abs());
                if diff < 0.01 {
                    matched += 1;
                    worst = worst.max(diff);
                } else {
                    mismatched += 1;
                    let u: Controls = p.controls;
                    println!("mismatch m0 {:.0} g r_p1 {:.1} cm tail {:.1}°: sweep θ {:.3} φ {:.3} (spirals {}, stable {}), simulation θ {th:.3} φ {ph:.3}", u.m0 * 1e3, u.r_p1 * 1e2, u.tail / d, rec.theta_deg, rec.phi_deg, p.spirals, p.stable_spirals);
                }
            }
            Err(e) => println!("settled but failed {:?}: {e}", p.controls),
        }
    }
    let failed = g.iter().filter(|p| p.outcome.is_err()).count();
    let unclassified_failures = g.iter().filter(|p| p.outcome.is_err() && p.motion.is_none()).count();
    println!("points {} failed {failed} (without a motion class {unclassified_failures}); simulated classes {classes:?}", g.len());
    println!("settled on a spiral {settled}: sweep matches {matched} (worst {worst:.2e}°), differs {mismatched}");
    println!("simulated by the sweep {}", g.iter().filter(|p| p.motion.is_some()).count());
}
