//! Steady glides, forward and inverse, and equilibria as fixed points of the full model.

use glidefish::dynamics::{self, Controls, Model};
use glidefish::equilibrium::{glide, spiral, EquilibriumError, NewtonOptions};
use glidefish::vehicle::builtin;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn model() -> Model {
    Model::new(&builtin::load("miniature-glider").unwrap())
}

#[test]
fn forward_glide_is_a_fixed_point_of_the_full_model() {
    let m = model();
    let g = glide::solve(&m, Controls::new(0.030, 0.005, 0.0), None, &NewtonOptions::default()).unwrap();
    assert!(g.glide_angle < 0.0 && g.speed > 0.0);
    let x = dynamics::state_from_euler([0.0; 3], 0.0, g.theta, 0.3, [g.speed * g.alpha.cos(), 0.0, g.speed * g.alpha.sin()], [0.0; 3]);
    let f = m.field(&x, &Controls::new(0.030, 0.005, 0.0));
    // velocity and rate derivatives vanish; the quaternion derivative too (ω = 0)
    for i in 3..13 {
        assert!(f[i].abs() < 1e-12, "component {i}: {}", f[i]);
    }
    // depth rate equals the vertical speed
    assert!((f[2] - g.vertical_speed).abs() < 1e-12);
    assert!((g.horizontal_speed.powi(2) + g.vertical_speed.powi(2) - g.speed.powi(2)).abs() < 1e-12);
}

#[test]
fn spiral_is_a_relative_equilibrium_of_the_full_model() {
    let m = model();
    let s = spiral::solve(&m, Controls::new(0.030, 0.005, 45.0 * DEG), None, &NewtonOptions::default()).unwrap();
    let r = s.reduced_state();
    let x = dynamics::state_from_euler([0.0; 3], r[0], r[1], 1.0, [r[2], r[3], r[4]], [r[5], r[6], r[7]]);
    let f = m.field(&x, &s.controls);
    for i in 7..13 {
        assert!(f[i].abs() < 1e-12, "acceleration {i}: {}", f[i]);
    }
    assert!((f[2] - s.vertical_speed).abs() < 1e-12, "depth rate {} vs {}", f[2], s.vertical_speed);
    // horizontal speed is ω3·R
    let vh = (f[0] * f[0] + f[1] * f[1]).sqrt();
    assert!((vh - s.w3 * s.radius).abs() < 1e-12);
}

#[test]
fn inverse_glide_round_trip() {
    let m = model();
    let o = NewtonOptions::default();
    for &(m0, rp1) in &[(0.010, 0.003), (0.030, 0.005), (0.050, 0.007), (0.030, 0.003), (-0.030, -0.005), (-0.010, -0.003)] {
        let g = glide::solve(&m, Controls::new(m0, rp1, 0.0), None, &o).unwrap_or_else(|e| panic!("({m0}, {rp1}): {e}"));
        assert_eq!(g.glide_angle < 0.0, m0 > 0.0, "sinks with positive m0");
        let back = glide::solve_inverse(&m, g.glide_angle, g.speed, &o).unwrap_or_else(|e| panic!("inverse ({m0}, {rp1}): {e}"));
        assert!(((back.m0 - m0) / m0).abs() < 1e-8, "m0 {} vs {m0}", back.m0);
        assert!(((back.r_p1 - rp1) / rp1).abs() < 1e-8, "r_p1 {} vs {rp1}", back.r_p1);
        assert!((back.theta - g.theta).abs() < 1e-9 && (back.alpha - g.alpha).abs() < 1e-9);
    }
}

#[test]
fn unreachable_glide_angle_reports_the_range() {
    let m = model();
    let e = glide::solve_inverse(&m, -3.0 * DEG, 0.2, &NewtonOptions::default()).unwrap_err();
    match &e {
        EquilibriumError::GlideAngleUnreachable { min_deg, best_lift_to_drag, .. } => {
            // |cot γ_min| = (L/D)_max
            assert!(((1.0 / (min_deg * DEG).tan()) - best_lift_to_drag).abs() < 1e-9);
            assert!(*min_deg > 3.0);
        }
        other => panic!("unexpected {other}"),
    }
    assert!(e.to_string().contains("admissible range"));
    // just inside the range it is solvable
    let (ld, _) = glide::best_lift_to_drag(&m);
    let gmin = (1.0 / ld).atan();
    assert!(glide::solve_inverse(&m, -(gmin + 0.5 * DEG), 0.2, &NewtonOptions::default()).is_ok());
}

#[test]
fn bad_requests_are_errors_not_numbers() {
    let m = model();
    let o = NewtonOptions::default();
    assert!(matches!(glide::solve(&m, Controls::new(0.0, 0.005, 0.0), None, &o), Err(EquilibriumError::InvalidRequest(_))));
    assert!(matches!(glide::solve(&m, Controls::new(f64::NAN, 0.005, 0.0), None, &o), Err(EquilibriumError::InvalidRequest(_))));
    assert!(matches!(glide::solve_inverse(&m, -95.0 * DEG, 0.2, &o), Err(EquilibriumError::InvalidRequest(_))));
    assert!(matches!(glide::solve_inverse(&m, -30.0 * DEG, -0.2, &o), Err(EquilibriumError::InvalidRequest(_))));
    assert!(matches!(spiral::solve(&m, Controls::new(0.0, 0.005, 0.5), None, &o), Err(EquilibriumError::InvalidRequest(_))));
    assert!(matches!(spiral::solve(&m, Controls::new(0.03, 0.005, 0.0), None, &o), Err(EquilibriumError::InvalidRequest(_))));
    assert!(matches!(spiral::solve_inverse(&m, -1.0, 1.0, 0.2, 1.0, None, &o), Err(EquilibriumError::InvalidRequest(_))));
    // an asymmetric vehicle has no straight glide
    let mut asym = m.clone();
    asym.rp_fixed[0] = 0.002;
    assert!(matches!(glide::solve(&asym, Controls::new(0.03, 0.005, 0.0), None, &o), Err(EquilibriumError::InvalidRequest(_))));
}

#[test]
fn a_diverging_guess_is_reported_with_where_it_stopped() {
    let m = model();
    let o = NewtonOptions { max_iterations: 5, damping: glidefish::equilibrium::Damping::None, ..Default::default() };
    let e = spiral::solve_from(&m, Controls::new(0.03, 0.005, 45.0 * DEG), [1.4, 3.0, -2.0, 0.01, 2.0, -1.0], &o, glidefish::equilibrium::Start::UserGuess)
        .unwrap_err();
    let msg = e.to_string();
    // where it stopped, every unknown named with its unit (issue 15: no bare vectors)
    assert!(msg.contains("last iterate θ = ") && msg.contains("ω3 = ") && msg.contains(" rad/s") && !msg.contains("x = ["), "{msg}");
}

#[test]
fn negative_tail_mirrors_the_spiral() {
    let m = model();
    let o = NewtonOptions::default();
    let a = spiral::solve(&m, Controls::new(0.030, 0.005, 45.0 * DEG), None, &o).unwrap();
    let b = spiral::solve(&m, Controls::new(0.030, 0.005, -45.0 * DEG), None, &o).unwrap();
    assert!((a.theta - b.theta).abs() < 1e-9 && (a.phi + b.phi).abs() < 1e-9 && (a.w3 + b.w3).abs() < 1e-9);
    assert!((a.beta + b.beta).abs() < 1e-9 && (a.radius - b.radius).abs() < 1e-9);
}

/// Glide and spiral solves share one shape: controls in, a user guess tried first, every
/// failed start kept as a value.
#[test]
fn glides_and_spirals_try_the_users_guess_first_and_keep_every_failed_start() {
    use glidefish::equilibrium::{AttemptStart, Motion, Start};
    let m = model();
    let o = NewtonOptions::default();
    let u = Controls::new(0.030, 0.005, 0.0);
    let reference = glide::solve(&m, u, None, &o).unwrap();
    assert_eq!(reference.start, Start::DefaultGuess);
    let from_user = glide::solve(&m, u, Some([reference.theta, reference.speed, reference.alpha]), &o).unwrap();
    assert_eq!(from_user.start, Start::UserGuess);
    assert!((from_user.theta - reference.theta).abs() < 1e-12);
    // a tail angle is a spiral, not a glide
    assert!(matches!(glide::solve(&m, Controls::new(0.030, 0.005, 10.0 * DEG), None, &o), Err(EquilibriumError::InvalidRequest(_))));
    // a user guess that Newton cannot use is the first recorded attempt, then the defaults run
    let s = spiral::solve(&m, Controls::new(0.030, 0.005, 45.0 * DEG), Some([f64::NAN; 6]), &o).unwrap();
    assert_eq!(s.start, Start::DefaultGuess);
    // with one iteration every start fails: the attempts come back in order, as values
    let tight = NewtonOptions { max_iterations: 1, ..o };
    match spiral::solve(&m, Controls::new(0.030, 0.005, 45.0 * DEG), Some(spiral::DISSERTATION_GUESS), &tight) {
        Err(EquilibriumError::AllStartsFailed { what, attempts }) => {
            assert_eq!(what, Motion::SteadySpiral);
            let starts: Vec<AttemptStart> = attempts.iter().map(|a| a.start).collect();
            assert_eq!(starts, [AttemptStart::UserGuess, AttemptStart::DefaultGuess, AttemptStart::ContinuationFromGlide]);
            // continuation needs the straight glide first: its failure nests the glide's attempts
            assert!(matches!(&attempts[2].error, EquilibriumError::AllStartsFailed { what: Motion::SteadyGlide, .. }));
        }
        other => panic!("expected every start to fail, got {other:?}"),
    }
    match glide::solve(&m, u, None, &tight) {
        Err(EquilibriumError::AllStartsFailed { what, attempts }) => {
            assert_eq!(what, Motion::SteadyGlide);
            assert_eq!(attempts.iter().map(|a| a.start).collect::<Vec<_>>(), (1..=4).map(AttemptStart::Guess).collect::<Vec<_>>());
        }
        other => panic!("expected every start to fail, got {other:?}"),
    }
}
