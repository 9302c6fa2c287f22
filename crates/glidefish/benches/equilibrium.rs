//! Criterion benchmarks of the steady-motion solvers (issue: equilibria and local stability).
//!
//! `cargo bench -p glidefish --bench equilibrium` (about a minute; short measurement times).
//!
//! Top-level numbers: one spiral solve from the dissertation's default guess (dogleg trust
//! region, the default), plain Newton from the same guess, one glide, one inverse spiral, the
//! stability eigenvalues of a spiral, and a 1,000-point spiral sweep with continuation (by
//! hand, and through the library's `equilibrium::sweep::spirals`).
//! The `spiral_parts/*` group times the pieces of one Newton iteration (residual, residual
//! with the AD Jacobian, the 6×6 LU solve, the SVD condition number) so that a slow solve
//! can be attributed; `bench/README.md` reports and interprets them.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::newton::{self, System};
use glidefish::equilibrium::spiral::{self, SpiralEquations, DISSERTATION_GUESS};
use glidefish::equilibrium::{glide, sweep as lib_sweep, Damping, NewtonOptions, Start};
use glidefish::stability;
use glidefish::vehicle::builtin;
use nalgebra::SVector;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The sweep grid: m0 10–40 g (25 values) × tail 30–55° (40 values) at r_p1 = 0.5 cm.
const SWEEP_M0: (f64, f64, usize) = (0.010, 0.040, 25);
const SWEEP_TAIL: (f64, f64, usize) = (30.0 * DEG, 55.0 * DEG, 40);
const SWEEP_RP1: f64 = 0.005;

fn lin(r: (f64, f64, usize), i: usize) -> f64 {
    r.0 + (r.1 - r.0) * i as f64 / (r.2 - 1) as f64
}

/// The sweep's points in serpentine order (each the grid neighbour of the previous one).
fn sweep_points() -> Vec<Controls> {
    lib_sweep::snake_order(&[SWEEP_M0.2, SWEEP_TAIL.2]).iter().map(|ij| Controls::new(lin(SWEEP_M0, ij[0]), SWEEP_RP1, lin(SWEEP_TAIL, ij[1]))).collect()
}

/// The product's sweep (`equilibrium::sweep::spirals`: continuation from the previous point,
/// falling back to `spiral::solve`). Returns (sum of iterations, number of fall-backs).
fn sweep(model: &Model, points: &[Controls], opts: &NewtonOptions) -> (usize, usize) {
    let results = lib_sweep::spirals(model, points, opts);
    assert!(results.iter().all(|r| r.is_ok()), "a sweep point failed");
    lib_sweep::spiral_sweep_cost(&results)
}

fn benches(c: &mut Criterion) {
    let v = builtin::load("miniature-glider").unwrap();
    let model = Model::new(&v);
    let dogleg = NewtonOptions::default();
    let plain = NewtonOptions { damping: Damping::None, ..Default::default() };
    let u30 = Controls::new(0.030, 0.005, 45.0 * DEG);
    let u25 = Controls::new(0.025, 0.003, 45.0 * DEG);

    // context for the numbers (printed once, to stderr)
    let s30 = spiral::solve(&model, u30, None, &dogleg).unwrap();
    let s25 = spiral::solve(&model, u25, None, &dogleg).unwrap();
    let p30 = spiral::solve_from(&model, u30, DISSERTATION_GUESS, &plain, Start::DefaultGuess).unwrap();
    let points = sweep_points();
    let (sw_it, sw_fb) = sweep(&model, &points, &dogleg);
    eprintln!(
        "iterations: dogleg (30 g, 0.5 cm, 45°) {} [{}], dogleg (25 g, 0.3 cm, 45°) {} [{}], plain Newton (30 g) {}; \
         sweep: {sw_it} iterations over 1000 points, {sw_fb} fall-backs",
        s30.newton.iterations, s30.start, s25.newton.iterations, s25.start, p30.newton.iterations
    );

    {
        let mut g = c.benchmark_group("spiral");
        g.bench_function("solve_default_guess_dogleg/30g_0.5cm_45deg", |b| {
            b.iter(|| spiral::solve(&model, black_box(u30), None, &dogleg).unwrap())
        });
        g.bench_function("solve_default_guess_dogleg/25g_0.3cm_45deg", |b| {
            b.iter(|| spiral::solve(&model, black_box(u25), None, &dogleg).unwrap())
        });
        g.bench_function("solve_from_default_guess_plain_newton/30g_0.5cm_45deg", |b| {
            b.iter(|| spiral::solve_from(&model, black_box(u30), DISSERTATION_GUESS, &plain, Start::DefaultGuess).unwrap())
        });
        g.bench_function("stability_eigenvalues/30g_0.5cm_45deg", |b| b.iter(|| black_box(&s30).stability(&model).unwrap()));
        g.finish();
    }

    c.bench_function("glide/solve/30g_0.5cm", |b| b.iter(|| glide::solve(&model, Controls::new(black_box(0.030), 0.005, 0.0), None, &dogleg).unwrap()));
    c.bench_function("spiral/solve_inverse/30g_0.5cm_45deg", |b| {
        b.iter(|| spiral::solve_inverse(&model, black_box(s30.curvature), s30.torsion, s30.speed, 1.0, None, &dogleg).unwrap())
    });

    {
        let mut g = c.benchmark_group("spiral_sweep");
        g.sample_size(10);
        g.measurement_time(Duration::from_secs(4));
        // the library's sweep, what `glidefish sweep` runs
        g.bench_function("1000_points_m0x_tail_continuation", |b| b.iter(|| sweep(&model, black_box(&points), black_box(&dogleg))));
        g.finish();
    }

    // The pieces of one iteration, at the default guess and at the solution.
    {
        let eqs = SpiralEquations { model: &model, controls: u30 };
        let x0 = DISSERTATION_GUESS;
        let xs = s30.state();
        let (f0, j0) = newton::residual_and_jacobian(&eqs, &x0);
        let (_, js) = newton::residual_and_jacobian(&eqs, &xs);
        let rhs = -SVector::from(f0);
        let mut g = c.benchmark_group("spiral_parts");
        g.bench_function("residual_f64", |b| b.iter(|| eqs.residual(black_box(&x0))));
        g.bench_function("residual_and_ad_jacobian_6x6", |b| b.iter(|| newton::residual_and_jacobian(&eqs, black_box(&x0))));
        g.bench_function("lu_solve_6x6", |b| b.iter(|| newton::lu_solve(black_box(&j0), black_box(&rhs))));
        g.bench_function("condition_number_svd_6x6", |b| b.iter(|| newton::condition_number(black_box(&js))));
        g.bench_function("solve_from_at_solution_0_iterations", |b| {
            // started at the root: one residual+Jacobian, the SVD, the physical check and the
            // derived quantities; the fixed cost of every solve
            b.iter(|| spiral::solve_from(&model, u30, black_box(xs), &dogleg, Start::UserGuess).unwrap())
        });
        let red = s30.reduced_state();
        g.bench_function("stability_linearise_ad_8x8", |b| b.iter(|| stability::linearise(&model, black_box(&red), &u30)));
        let a = stability::linearise(&model, &red, &u30);
        g.bench_function("stability_eigenvalues_8x8", |b| b.iter(|| stability::assess(black_box(&a)).unwrap()));
        g.finish();
    }
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_millis(1500))
        .sample_size(50)
}

criterion_group! {
    name = equilibrium_benches;
    config = config();
    targets = benches
}
criterion_main!(equilibrium_benches);
