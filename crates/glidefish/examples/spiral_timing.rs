//! Times steady-spiral solves of the built-in miniature glider and prints JSON with the
//! model's parameters, the controls, the default guess, our solutions and the timings, for
//! `bench/peer_spiral.py`, which solves the same six steady-spiral equations with
//! `scipy.optimize.fsolve` side by side.
//!
//! ```text
//! cargo run --release -p glidefish --example spiral_timing -- [repeats] [sweep_repeats] [rows]
//! ```
//! * `repeats` (default 2000): single solves timed per control point; the median is reported.
//! * `sweep_repeats` (default 5): repeats of the 1,000-point sweep (m0 10–40 g × tail 30–55°
//!   on a 25×40 grid, r_p1 = 0.5 cm) by the product's `equilibrium::sweep::spirals`, in
//!   serpentine order, each point started from its neighbour's solution, falling back to
//!   `spiral::solve`.
//! * `rows`: extra control points `m0_g,rp1_cm,tail_deg;…` (e.g. the rows of Table 5.2),
//!   each solved once from the default guess alone and once with `spiral::solve` (default
//!   guess, then continuation from the straight glide), the latter timed (repeats/10, ≥ 20).
//!
//! Timed solves are `spiral::solve` with `NewtonOptions::default()` (dogleg trust region),
//! and plain Newton (`Damping::None`) from the same guess via `spiral::solve_from`.

use std::time::Instant;

use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::spiral::{self, Spiral, DISSERTATION_GUESS};
use glidefish::equilibrium::{sweep as lib_sweep, Damping, NewtonOptions, Start};
use glidefish::vehicle::builtin;

const DEG: f64 = std::f64::consts::PI / 180.0;
const SWEEP_M0: (f64, f64, usize) = (0.010, 0.040, 25);
const SWEEP_TAIL: (f64, f64, usize) = (30.0 * DEG, 55.0 * DEG, 40);
const SWEEP_RP1: f64 = 0.005;

fn lin(r: (f64, f64, usize), i: usize) -> f64 {
    r.0 + (r.1 - r.0) * i as f64 / (r.2 - 1) as f64
}

fn fmt(x: &[f64]) -> String {
    format!("[{}]", x.iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(", "))
}

fn json_str(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

/// Median and minimum of `n` individually timed calls.
fn time<R>(n: usize, mut f: impl FnMut() -> R) -> (f64, f64) {
    let mut t = Vec::with_capacity(n);
    for _ in 0..n.max(1) {
        let t0 = Instant::now();
        std::hint::black_box(f());
        t.push(t0.elapsed().as_secs_f64());
    }
    t.sort_by(|a, b| a.partial_cmp(b).unwrap());
    (t[t.len() / 2], t[0])
}

struct Sweep {
    /// Solutions in grid order (m0 index major, tail index minor).
    x: Vec<[f64; 6]>,
    iterations: usize,
    fallbacks: usize,
}

/// The product's sweep (`equilibrium::sweep::spirals` over the serpentine order of the grid:
/// continuation from the previous point, falling back to `spiral::solve`), with the
/// solutions put back in grid order.
fn sweep(model: &Model, opts: &NewtonOptions) -> Sweep {
    let (ni, nj) = (SWEEP_M0.2, SWEEP_TAIL.2);
    let order = lib_sweep::snake_order(&[ni, nj]);
    let points: Vec<Controls> = order.iter().map(|ij| Controls::new(lin(SWEEP_M0, ij[0]), SWEEP_RP1, lin(SWEEP_TAIL, ij[1]))).collect();
    let results = lib_sweep::spirals(model, &points, opts);
    let (iterations, fallbacks) = lib_sweep::spiral_sweep_cost(&results);
    let mut x = vec![[f64::NAN; 6]; ni * nj];
    for (ij, r) in order.iter().zip(&results) {
        x[ij[0] * nj + ij[1]] = r.as_ref().expect("sweep point").state();
    }
    Sweep { x, iterations, fallbacks }
}

fn spiral_json(s: &Spiral) -> String {
    format!(
        "{{\"x\": {}, \"iterations\": {}, \"residual_norm\": {:e}, \"jacobian_condition\": {:e}, \"start\": {}}}",
        fmt(&s.state()),
        s.newton.iterations,
        s.newton.residual_norm,
        s.newton.jacobian_condition,
        json_str(&s.start.to_string())
    )
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let repeats = args.first().and_then(|s| s.parse::<usize>().ok()).unwrap_or(2000);
    let sweep_repeats = args.get(1).and_then(|s| s.parse::<usize>().ok()).unwrap_or(5);
    let rows: Vec<[f64; 3]> = args
        .get(2)
        .map(|s| {
            s.split(';')
                .filter(|r| !r.trim().is_empty())
                .map(|r| {
                    let v: Vec<f64> = r.split(',').map(|x| x.trim().parse().expect("rows: m0_g,rp1_cm,tail_deg;…")).collect();
                    [v[0], v[1], v[2]]
                })
                .collect()
        })
        .unwrap_or_default();

    let v = builtin::load("miniature-glider").unwrap();
    let m = Model::new(&v);
    let dogleg = NewtonOptions::default();
    let plain = NewtonOptions { damping: Damping::None, ..Default::default() };

    // single solves from the default guess
    let mut timed = Vec::new();
    for &(m0, rp1, tail) in &[(0.030, 0.005, 45.0 * DEG), (0.025, 0.003, 45.0 * DEG)] {
        let u = Controls::new(m0, rp1, tail);
        let s = spiral::solve(&m, u, None, &dogleg).expect("spiral from the default guess");
        let (med, min) = time(repeats, || spiral::solve(&m, u, None, &dogleg).unwrap());
        let plain_json = match spiral::solve_from(&m, u, DISSERTATION_GUESS, &plain, Start::DefaultGuess) {
            Ok(p) => {
                let (pmed, pmin) = time(repeats, || spiral::solve_from(&m, u, DISSERTATION_GUESS, &plain, Start::DefaultGuess).unwrap());
                format!("{{\"converged\": true, \"solution\": {}, \"median_s\": {pmed:e}, \"min_s\": {pmin:e}}}", spiral_json(&p))
            }
            Err(e) => format!("{{\"converged\": false, \"error\": {}}}", json_str(&e.to_string())),
        };
        timed.push(format!(
            "{{\"controls\": {}, \"solution\": {}, \"median_s\": {med:e}, \"min_s\": {min:e}, \"repeats\": {repeats}, \"plain_newton\": {plain_json}}}",
            fmt(&[m0, rp1, tail]),
            spiral_json(&s)
        ));
    }

    // the sweep
    let mut totals = Vec::new();
    let mut last = None;
    for _ in 0..sweep_repeats.max(1) {
        let t0 = Instant::now();
        let r = sweep(&m, &dogleg);
        totals.push(t0.elapsed().as_secs_f64());
        last = Some(r);
    }
    totals.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let sw = last.unwrap();
    let sweep_json = format!(
        "{{\"m0\": {}, \"tail\": {}, \"rp1\": {SWEEP_RP1:e}, \"order\": \"serpentine, m0 major\", \"median_s\": {:e}, \"min_s\": {:e}, \"repeats\": {}, \"iterations\": {}, \"fallbacks\": {}, \"x\": [{}]}}",
        fmt(&[SWEEP_M0.0, SWEEP_M0.1, SWEEP_M0.2 as f64]),
        fmt(&[SWEEP_TAIL.0, SWEEP_TAIL.1, SWEEP_TAIL.2 as f64]),
        totals[totals.len() / 2],
        totals[0],
        totals.len(),
        sw.iterations,
        sw.fallbacks,
        sw.x.iter().map(|x| fmt(x)).collect::<Vec<_>>().join(", ")
    );

    // extra rows: default guess alone, and the full strategy (timed)
    let row_repeats = (repeats / 10).max(20);
    let rows_json: Vec<String> = rows
        .iter()
        .map(|&[m0_g, rp_cm, d_deg]| {
            let u = Controls::new(m0_g * 1e-3, rp_cm * 1e-2, d_deg * DEG);
            let alone = match spiral::solve_from(&m, u, DISSERTATION_GUESS, &dogleg, Start::DefaultGuess) {
                Ok(s) => format!("{{\"converged\": true, \"solution\": {}}}", spiral_json(&s)),
                Err(e) => format!("{{\"converged\": false, \"error\": {}}}", json_str(&e.to_string())),
            };
            let full = match spiral::solve(&m, u, None, &dogleg) {
                Ok(s) => {
                    let (med, _) = time(row_repeats, || spiral::solve(&m, u, None, &dogleg).unwrap());
                    format!("{{\"converged\": true, \"solution\": {}, \"median_s\": {med:e}}}", spiral_json(&s))
                }
                Err(e) => format!("{{\"converged\": false, \"error\": {}}}", json_str(&e.to_string())),
            };
            format!("{{\"row\": {}, \"default_guess_only\": {alone}, \"solve\": {full}}}", fmt(&[m0_g, rp_cm, d_deg]))
        })
        .collect();

    let h = &m.hydro;
    println!(
        "{{\"m\": {}, \"j\": {}, \"movable\": {:e}, \"rp_fixed\": {}, \"mw_rw\": {}, \"g\": {:e},\n \
         \"hydro\": {{\"k_d0\": {:e}, \"k_d_alpha\": {:e}, \"k_d_delta\": {:e}, \"k_s_beta\": {:e}, \"k_s_delta\": {:e}, \"k_l0\": {:e}, \"k_l_alpha\": {:e}, \"k_mr_beta\": {:e}, \"k_m0\": {:e}, \"k_mp_alpha\": {:e}, \"k_my_beta\": {:e}, \"k_my_delta\": {:e}, \"k_q\": {}}},\n \
         \"guess\": {}, \"options\": {{\"damping\": \"{:?}\", \"residual_tolerance\": {:e}, \"max_iterations\": {}}},\n \
         \"timed\": [{}],\n \"rows\": [{}],\n \"sweep\": {}}}",
        fmt(&m.m), fmt(&m.j), m.movable, fmt(&m.rp_fixed), fmt(&m.mw_rw), m.g,
        h.k_d0, h.k_d_alpha, h.k_d_delta, h.k_s_beta, h.k_s_delta, h.k_l0, h.k_l_alpha, h.k_mr_beta, h.k_m0, h.k_mp_alpha, h.k_my_beta, h.k_my_delta, fmt(&h.k_q),
        fmt(&DISSERTATION_GUESS), dogleg.damping, dogleg.residual_tolerance, dogleg.max_iterations,
        timed.join(",\n  "), rows_json.join(",\n  "), sweep_json
    );
}
