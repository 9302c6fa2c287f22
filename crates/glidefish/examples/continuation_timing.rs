//! Time a spiral branch in the tail angle with stability and special points, and print
//! what it found: `cargo run --release --example continuation_timing -- [m0_g rp1_cm repeats]`.

use std::time::Instant;

use glidefish::continuation::{self, BranchRequest, ContinuationOptions, Direction, Parameter};
use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::NewtonOptions;
use glidefish::vehicle::{builtin, Control};

fn main() {
    let a: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().expect("numbers")).collect();
    let (m0, rp1, reps) = (a.first().copied().unwrap_or(15.0), a.get(1).copied().unwrap_or(0.3), a.get(2).copied().unwrap_or(20.0) as usize);
    let v = builtin::load("miniature-glider").expect("built-in vehicle");
    let model = Model::new(&v);
    let d = std::f64::consts::PI / 180.0;
    let u = Controls::new(m0 * 1e-3, rp1 * 1e-2, 5.0 * d);
    let opts = ContinuationOptions::default();
    let newton = NewtonOptions::default();
    let run = || continuation::spiral_branch(&model, &BranchRequest { controls: u, parameter: Parameter::Control(Control::Tail), range: (5.0 * d, 60.0 * d), direction: Direction::Increasing }, None, &opts, &newton).expect("branch");
    let b = run();
    let mut times = Vec::new();
    for _ in 0..reps {
        let t = Instant::now();
        let b = run();
        times.push(t.elapsed().as_secs_f64());
        std::hint::black_box(b);
    }
    times.sort_by(|x, y| x.partial_cmp(y).unwrap());
    println!("points {} end {:?} stats {:?}", b.points.len(), b.end, b.stats);
    for q in &b.special {
        println!("{:?} tail {:.10}° θ {:.4}° φ {:.4}° check {:?} iters {} stable {}", q.kind, q.parameter / d, q.x[0] / d, q.x[1] / d, q.check, q.locate_iterations, q.stability.stable);
    }
    for p in b.points.iter().step_by((b.points.len() / 25).max(1)) {
        println!("tail {:8.4}° θ {:8.3}° φ {:8.3}° V {:.4} unstable {} abscissa {:+.3e}", p.parameter / d, p.x[0] / d, p.x[1] / d, p.x[3], p.unstable_eigenvalues, p.stability.spectral_abscissa);
    }
    println!("median_s {:.6} per_point_us {:.2}", times[times.len() / 2], times[times.len() / 2] / b.points.len() as f64 * 1e6);
}
