//! Ensembles: Newton convergence maps and basins of attraction (issue: ensembles at scale).

use glidefish::dynamics::{Controls, Model};
use glidefish::ensemble::basin::{self, Band, BasinSpec, Ending};
use glidefish::ensemble::newton_region::{classify, Outcome};
use glidefish::ensemble::{map_range, Axis, Sampling};
use glidefish::equilibrium::{spiral, Damping, NewtonOptions};
use glidefish::sim::dopri::DopriOptions;
use glidefish::vehicle::builtin;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn setup() -> (Model, Controls, spiral::Spiral) {
    let m = Model::new(&builtin::load("miniature-glider").unwrap());
    let u = Controls::new(0.030, 0.005, 45.0 * DEG);
    let s = spiral::solve(&m, u, None, &NewtonOptions::default()).unwrap();
    (m, u, s)
}

fn spec<'a>(m: &'a Model, u: Controls, s: &spiral::Spiral) -> BasinSpec<'a> {
    BasinSpec {
        model: m,
        controls: u,
        target: s.reduced_state(),
        band: Band::default(),
        dwell: 5.0,
        max_time: 200.0,
        check_interval: 0.1,
        integrator: DopriOptions { rtol: 1e-6, atol: 1e-9, ..Default::default() },
    }
}

#[test]
fn basin_target_is_the_newton_solution_and_starting_there_converges_at_time_zero() {
    let (m, u, s) = setup();
    let sp = spec(&m, u, &s);
    // the basin's reduction of a full state (quaternion → φ, θ) gives back the Newton
    // solution's attitude–velocity state, so the target and the trajectories are comparable
    let t = s.reduced_state();
    let x = glidefish::dynamics::state_from_euler([0.0; 3], t[0], t[1], 0.7, [t[2], t[3], t[4]], [t[5], t[6], t[7]]);
    let r = basin::reduced(&x);
    for i in 0..8 {
        assert!((r[i] - t[i]).abs() < 1e-14, "component {i}: {} vs {}", r[i], t[i]);
    }
    let o = basin::run(&sp, t[0], t[1], 0.7, [t[2], t[3], t[4]], [t[5], t[6], t[7]]);
    assert_eq!(o.ending, Ending::Converged);
    assert_eq!(o.time, 0.0);
}

#[test]
fn the_dissertation_start_converges_in_a_finite_time() {
    let (m, u, s) = setup();
    let sp = spec(&m, u, &s);
    let phi: f64 = -10.0 * DEG;
    let theta: f64 = -10.0 * DEG;
    let kb = [-theta.sin(), phi.sin() * theta.cos(), phi.cos() * theta.cos()];
    let o = basin::run(&sp, phi, theta, 0.0, [0.3, 0.0, 0.0], [0.1 * kb[0], 0.1 * kb[1], 0.1 * kb[2]]);
    assert_eq!(o.ending, Ending::Converged);
    // the start (θ = φ = −10°) is 30° and more from the spiral: it cannot be in the band at once
    assert!(o.time > 0.0, "convergence time {}", o.time);
    // the final state is in the band
    let (f, t, b) = (o.final_state, sp.target, sp.band);
    assert!(glidefish::equilibrium::wrap_angle(f[0] - t[0]).abs() <= b.angle && (f[1] - t[1]).abs() <= b.angle);
    assert!((2..5).all(|i| (f[i] - t[i]).abs() <= b.speed) && (5..8).all(|i| (f[i] - t[i]).abs() <= b.rate), "{f:?} vs {t:?}");
}

#[test]
fn newton_region_classifies_target_elsewhere_and_failures() {
    let (m, u, s) = setup();
    let target = s.state();
    let plain = NewtonOptions { damping: Damping::None, max_iterations: 50, ..Default::default() };
    let p = classify(&m, u, &target, spiral::DISSERTATION_GUESS, &plain, 1e-6);
    assert_eq!(p.outcome, Outcome::Target, "{p:?}");
    let p = classify(&m, u, &target, target, &plain, 1e-6);
    assert_eq!(p.outcome, Outcome::Target);
    assert_eq!(p.iterations, 0);
    // a far guess either fails or lands elsewhere, never silently "target"
    let far = [80.0 * DEG, 170.0 * DEG, -2.0, 0.01, 80.0 * DEG, -80.0 * DEG];
    let p = classify(&m, u, &target, far, &plain, 1e-6);
    assert!(!matches!(p.outcome, Outcome::Target), "{p:?}");
}

#[test]
fn ensemble_results_do_not_depend_on_threads_or_chunking() {
    let (m, u, s) = setup();
    let sp = spec(&m, u, &s);
    let grid = Sampling::Grid(vec![
        Axis { name: "phi".into(), values: vec![-40.0 * DEG, 0.0, 40.0 * DEG] },
        Axis { name: "theta".into(), values: vec![-40.0 * DEG, 20.0 * DEG] },
    ]);
    let eval = |i: u64| {
        let p = grid.point(i);
        let o = basin::run(&sp, p[0], p[1], 0.0, [0.25, 0.0, 0.0], [0.0; 3]);
        (o.ending, o.time.to_bits(), o.final_state.map(f64::to_bits))
    };
    let serial: Vec<_> = (0..grid.len()).map(eval).collect();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| map_range(0..grid.len(), eval));
    let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap().install(|| map_range(0..grid.len(), eval));
    let mut chunked = map_range(0..2, eval);
    chunked.extend(map_range(2..grid.len(), eval));
    assert_eq!(serial, one);
    assert_eq!(serial, two);
    assert_eq!(serial, chunked);
}

/// Mean convergence time (s) of the converged starts, and how many did not converge.
fn mean_time(sp: &BasinSpec, starts: &[[f64; 9]]) -> (f64, usize) {
    let o: Vec<_> = map_range(0..starts.len() as u64, |i| {
        let s = starts[i as usize];
        basin::run(sp, s[0], s[1], s[2], [s[3], s[4], s[5]], [s[6], s[7], s[8]])
    });
    let conv: Vec<f64> = o.iter().filter(|o| o.ending == Ending::Converged).map(|o| o.time).collect();
    (conv.iter().sum::<f64>() / conv.len() as f64, o.len() - conv.len())
}

/// Fig 5.2 and its text: "when the pitch angle and roll angle are negative, and the speed is
/// neither too high nor too low, the convergence time is relatively short". A coarse version
/// of the (φ, θ, v1) map: the quadrant φ, θ < 0 converges faster on average than φ, θ > 0,
/// and a moderate initial speed (0.3 m/s) faster than a low (0.1) or high (0.5) one.
/// (On the 100³ map the quadrant means are 32 s and 48 s; see the issue note.)
#[test]
fn negative_pitch_and_roll_and_moderate_speed_converge_fastest() {
    let (m, u, s) = setup();
    let sp = spec(&m, u, &s);
    let t = sp.target;
    let start = |phi: f64, theta: f64, v1: f64| [phi * DEG, theta * DEG, 0.0, v1, t[3], t[4], t[5], t[6], t[7]];
    let quadrant = |sign: f64| -> Vec<[f64; 9]> {
        let mut v = Vec::new();
        for a in [20.0, 40.0, 60.0] {
            for b in [20.0, 40.0, 60.0] {
                v.push(start(sign * a, sign * b, 0.3));
            }
        }
        v
    };
    let (neg, _) = mean_time(&sp, &quadrant(-1.0));
    let (pos, _) = mean_time(&sp, &quadrant(1.0));
    eprintln!("mean convergence time: φ, θ < 0 {neg:.1} s, φ, θ > 0 {pos:.1} s");
    assert!(neg + 5.0 < pos, "mean convergence time: φ, θ < 0 {neg:.1} s, φ, θ > 0 {pos:.1} s");
    let speeds = |v1: f64| -> Vec<[f64; 9]> {
        let mut v = Vec::new();
        for a in [-60.0, -30.0, 0.0, 30.0, 60.0] {
            for b in [-60.0, -30.0, 0.0, 30.0, 60.0] {
                v.push(start(a, b, v1));
            }
        }
        v
    };
    // a start that has not converged by the time limit counts as the time limit
    let charged = |v1: f64| {
        let starts = speeds(v1);
        let (mean, failed) = mean_time(&sp, &starts);
        let n = starts.len() as f64;
        (mean * (n - failed as f64) + sp.max_time * failed as f64) / n
    };
    let (slow, mid, fast) = (charged(0.1), charged(0.3), charged(0.5));
    eprintln!("mean convergence time (time limit if not converged) at v1 = 0.1, 0.3, 0.5 m/s: {slow:.1}, {mid:.1}, {fast:.1} s");
    assert!(mid + 5.0 < slow && mid + 5.0 < fast, "at v1 = 0.1, 0.3, 0.5 m/s: {slow:.1}, {mid:.1}, {fast:.1} s");
}

/// Fig 5.3 and its text: "among all three angular velocity states, only the initial condition
/// of ω1 takes a noticeable influence on the convergence time". Over initial body rates
/// ω_i up to 0.8 rad/s (attitude and velocity those of the spiral), the spread of the mean convergence time across the ω1
/// values is more than three times that across ω2 or ω3 (ω1 over {−0.8, −0.4, 0, 0.4, 0.8},
/// the other two over {−0.8, 0, 0.8}).
#[test]
fn only_the_initial_roll_rate_changes_convergence_time_noticeably() {
    let (m, u, s) = setup();
    let sp = spec(&m, u, &s);
    let t = sp.target;
    let values = [-0.8, 0.0, 0.8];
    let spread = |axis: usize| -> f64 {
        let means: Vec<f64> = [-0.8, -0.4, 0.0, 0.4, 0.8]
            .iter()
            .map(|&w| {
                let mut starts = Vec::new();
                for a in values {
                    for b in values {
                        let dw = [a, b];
                        let mut x = [t[0], t[1], 0.0, t[2], t[3], t[4], t[5], t[6], t[7]];
                        let others: Vec<usize> = (0..3).filter(|&k| k != axis).collect();
                        x[6 + axis] = w;
                        x[6 + others[0]] = dw[0];
                        x[6 + others[1]] = dw[1];
                        starts.push(x);
                    }
                }
                let (mean, failed) = mean_time(&sp, &starts);
                assert_eq!(failed, 0, "every start with |ω| ≤ 0.8 rad/s converges");
                mean
            })
            .collect();
        means.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - means.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    let (s1, s2, s3) = (spread(0), spread(1), spread(2));
    eprintln!("spread of the mean convergence time over ω1, ω2, ω3: {s1:.1}, {s2:.1}, {s3:.1} s");
    assert!(s1 > 3.0 * s2 && s1 > 3.0 * s3, "spread of the mean convergence time over ω1, ω2, ω3: {s1:.1}, {s2:.1}, {s3:.1} s");
}
