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
    let m = Model::new(&builtin::load("miniature-glider").unwrap().unwrap());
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
    // the target of the basin map is the reduced state of the Newton solution
    assert_eq!(sp.target, s.reduced_state());
    let t = sp.target;
    let o = basin::run(&sp, t[0], t[1], 0.7, [t[2], t[3], t[4]], [t[5], t[6], t[7]]);
    assert_eq!(o.ending, Ending::Converged);
    assert_eq!(o.time, 0.0);
}

#[test]
fn the_dissertation_start_converges_in_a_finite_time() {
    let (m, u, s) = setup();
    let sp = spec(&m, u, &s);
    let k = [10f64.to_radians().sin(), 0.0, 0.0];
    let _ = k;
    let phi: f64 = -10.0 * DEG;
    let theta: f64 = -10.0 * DEG;
    let kb = [-theta.sin(), phi.sin() * theta.cos(), phi.cos() * theta.cos()];
    let o = basin::run(&sp, phi, theta, 0.0, [0.3, 0.0, 0.0], [0.1 * kb[0], 0.1 * kb[1], 0.1 * kb[2]]);
    assert_eq!(o.ending, Ending::Converged);
    assert!(o.time > 10.0 && o.time < 200.0, "convergence time {}", o.time);
    // the final state is in the band
    for i in 0..8 {
        assert!((o.final_state[i] - sp.target[i]).abs() < 0.01, "{i}");
    }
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
