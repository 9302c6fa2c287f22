//! Time the fold and Hopf curves and the region map of the miniature glider in (m0, δ) at
//! fixed r_p1, and print what they found:
//! `cargo run --release --example two_parameter_timing -- [rp1_cm nx ny vehicle]`.

use std::time::Instant;

use glidefish::continuation::two_parameter::{self as tp, Plane, RegionRequest};
use glidefish::continuation::ContinuationOptions;
use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::NewtonOptions;
use glidefish::vehicle::{builtin, Control};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let rp1: f64 = a.first().map(|s| s.parse().expect("r_p1 in cm")).unwrap_or(0.3);
    let nx: usize = a.get(1).map(|s| s.parse().expect("nx")).unwrap_or(36);
    let ny: usize = a.get(2).map(|s| s.parse().expect("ny")).unwrap_or(56);
    let name = a.get(3).cloned().unwrap_or_else(|| "miniature-glider".into());
    let v = builtin::load(&name).expect("built-in vehicle");
    let model = Model::new(&v);
    let d = std::f64::consts::PI / 180.0;
    let (m_lo, m_hi, t_lo, t_hi) = if name == "miniature-glider" { (0.005, 0.040, 5.0 * d, 60.0 * d) } else { (a[4].parse::<f64>().unwrap(), a[5].parse::<f64>().unwrap(), a[6].parse::<f64>().unwrap() * d, a[7].parse::<f64>().unwrap() * d) };
    let lin = |lo: f64, hi: f64, n: usize| (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect::<Vec<f64>>();
    let req = RegionRequest { fixed: Controls::new(0.015, rp1 * 1e-2, 30.0 * d), plane: Plane { first: Control::M0, second: Control::Tail }, first: lin(m_lo, m_hi, nx), second: lin(t_lo, t_hi, ny) };
    let opts = ContinuationOptions { max_step: 0.02, ..Default::default() };
    let t = Instant::now();
    let map = tp::region_map(&model, &req, &opts, &NewtonOptions::default()).expect("map");
    let el = t.elapsed().as_secs_f64();
    println!("region map {}x{} in {:.3} s; {} curves, {} failures", nx, ny, el, map.curves.len(), map.curve_failures.len());
    for f in &map.curve_failures {
        println!("  failure {:?} at m0 {:.4} g tail {:.4}°: {}", f.seed.kind, f.seed.first * 1e3, f.seed.second / d, f.error);
    }
    for (k, c) in map.curves.iter().enumerate() {
        let (p0, p1) = c.points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.first), b.max(p.first)));
        let (q0, q1) = c.points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.second), b.max(p.second)));
        println!("curve {k} {:?}: {} points, m0 {:.4}..{:.4} g, tail {:.4}..{:.4}°, ends {:?} / {:?}, stats {:?}", c.kind, c.points.len(), p0 * 1e3, p1 * 1e3, q0 / d, q1 / d, c.start_end, c.end, c.stats);
        for q in &c.codim2 {
            println!("   {:?} at m0 {:.6} g tail {:.6}° θ {:.3}° ω {:?} test {:e} iters {}", q.kind, q.first * 1e3, q.second / d, q.x[0] / d, q.frequency, q.test, q.locate_iterations);
        }
        for p in c.points.iter().step_by((c.points.len() / 12).max(1)) {
            println!("   m0 {:8.4} g tail {:8.4}° θ {:8.3}° ω {:?}", p.first * 1e3, p.second / d, p.x[0] / d, p.frequency);
        }
    }
    // the curves alone, from the fold and Hopf points of the 15 g branch (median of 5)
    let b15 = glidefish::continuation::spiral_branch(&model, &glidefish::continuation::BranchRequest { controls: Controls::new(0.015, rp1 * 1e-2, t_lo), parameter: glidefish::continuation::Parameter::Control(Control::Tail), range: (t_lo, t_hi), direction: glidefish::continuation::Direction::Increasing }, None, &ContinuationOptions::default(), &NewtonOptions::default());
    if let Ok(b15) = b15 {
        let bounds = tp::Bounds { first: (m_lo, m_hi), second: (t_lo, t_hi) };
        let curve_opts = ContinuationOptions { max_step: tp::region::CURVE_MAX_STEP, ..Default::default() };
        for q in b15.special.iter().filter(|q| matches!(q.kind, glidefish::continuation::SpecialKind::Fold | glidefish::continuation::SpecialKind::Hopf)) {
            let kind = if q.kind == glidefish::continuation::SpecialKind::Fold { tp::CurveKind::Fold } else { tp::CurveKind::Hopf };
            let seed = tp::Seed { kind, first: 0.015, second: q.parameter, x: q.x.clone().try_into().unwrap() };
            let mut times = Vec::new();
            let mut n = 0;
            for _ in 0..5 {
                let t = Instant::now();
                let c = tp::curve(&model, &req.fixed, req.plane, &seed, &bounds, &curve_opts).expect("curve");
                times.push(t.elapsed().as_secs_f64());
                n = c.points.len();
            }
            times.sort_by(|a, b| a.total_cmp(b));
            println!("{kind:?} curve from 15 g, {:.4}°: {n} points in {:.1} ms ({:.1} µs per point)", q.parameter / d, times[2] * 1e3, times[2] / n as f64 * 1e6);
        }
    }
    let mut counts = [0usize; 5];
    for c in &map.cells {
        counts[c.class.code()] += 1;
    }
    println!("classes {:?}", counts);
    let un = map.unexplained_changes();
    println!("unexplained changes {}", un.len());
    for u in un.iter().take(10) {
        println!("  {:?} -> {:?}", u.a, u.b);
    }
    // coexistence range in m0
    let co: Vec<f64> = map.cells.iter().filter(|c| c.spirals >= 2).map(|c| c.first).collect();
    if !co.is_empty() {
        println!("coexisting spirals for m0 in {:.3}..{:.3} g (grid)", co.iter().cloned().fold(f64::INFINITY, f64::min) * 1e3, co.iter().cloned().fold(f64::NEG_INFINITY, f64::max) * 1e3);
    }
}

