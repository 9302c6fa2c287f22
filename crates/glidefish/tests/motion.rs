//! Long-time motion classes (issue 11, item 6) at the issue's controls, and the periodic
//! orbit by shooting checked independently.

use glidefish::dynamics::Controls;
use glidefish::sim::dopri::{Dopri5, DopriOptions};
use glidefish::sim::motion::{classify, long_time_motion, settle, ClassifyOptions, LongTimeMotion, MotionClass, MotionError, Periodic, Steady};
use glidefish::sim::periodic::{shoot, ShootingError, ShootingOptions};
use glidefish::sim::{ControlSchedule, InitialState, Schedule, SimConfig, Simulator};
use glidefish::stability::attitude_velocity_field;
use glidefish::vehicle::builtin;
use nalgebra::SVector;

fn mini() -> Simulator {
    Simulator::new(&builtin::load("miniature-glider").unwrap())
}

fn controls(m0_g: f64, rp1_cm: f64, tail_deg: f64) -> Controls {
    Controls::new(m0_g * 1e-3, rp1_cm * 1e-2, tail_deg.to_radians())
}

fn settled(m0_g: f64, rp1_cm: f64, tail_deg: f64, duration: f64) -> MotionClass {
    settle(&mini(), controls(m0_g, rp1_cm, tail_deg), None, duration, &ClassifyOptions::default()).unwrap()
}

fn spiral(c: MotionClass) -> Steady {
    match c {
        MotionClass::SteadySpiral(s) => s,
        other => panic!("expected a steady spiral, got {other:?}"),
    }
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

/// The issue's table: `simulate --duration 600s` ends on these spirals; the class says so,
/// with the settling time.
#[test]
fn issue_points_settle_on_their_spirals() {
    let s = spiral(settled(15.0, 0.3, 45.0, 600.0));
    assert!((deg(s.theta) + 61.97).abs() < 0.005 && (deg(s.phi) + 48.47).abs() < 0.005 && (s.speed - 0.2203).abs() < 5e-5, "{s:?}");
    assert!(s.settled_at > 200.0 && s.settled_at < 300.0, "{s:?}");
    assert!(s.spread.angle < 1e-6 && s.field_norm < 1e-9, "{s:?}");
    // the settled state is an equilibrium of the reduced field
    assert!(s.w3 > 0.5 && s.w3 < 0.6);

    let s = spiral(settled(27.0, 0.2, 52.5, 600.0));
    assert!((deg(s.theta) + 42.93).abs() < 0.005 && (deg(s.phi) + 38.51).abs() < 0.005 && (s.speed - 0.2701).abs() < 5e-5, "{s:?}");
    assert!(s.settled_at > 200.0 && s.settled_at < 300.0, "{s:?}");
}

/// 7 g, 0.4 cm, 50°: the spiral is a weakly damped focus (eigenvalues −0.00288 ± 0.748i, a
/// Hopf point lies near 52.1°). At 600 s the glider still oscillates about it with period
/// 8.4 s and ±0.05° in roll — the issue's −44.52° is the mean, the last sample is −44.48° —
/// and the amplitude decays across the window: not settled, not periodic. By 3000 s it has
/// settled on the spiral.
#[test]
fn weakly_damped_spiral_is_not_settled_at_600_s_and_settles_later() {
    match settled(7.0, 0.4, 50.0, 600.0) {
        MotionClass::NotSettled(n) => {
            let angle = n.changing.iter().find(|c| c.quantity == "angle").expect("the angles still change");
            assert!(angle.value > 1e-3 && angle.value < 5e-3, "{n:?}");
            assert!(n.crossings > 30, "an oscillation of period 8.4 s: {n:?}");
            assert!(n.period_spread.unwrap() < 1e-3, "regular period: {n:?}");
            assert!(n.amplitude_spread.unwrap() > 0.1, "but a decaying amplitude: {n:?}");
        }
        other => panic!("expected not settled, got {other:?}"),
    }
    let s = spiral(settled(7.0, 0.4, 50.0, 3000.0));
    // the spiral Newton finds from this start (glidefish spiral --guess …): θ −75.454°, φ −44.525°
    assert!((deg(s.theta) + 75.454).abs() < 0.001 && (deg(s.phi) + 44.525).abs() < 0.001 && (s.speed - 0.1557).abs() < 5e-5, "{s:?}");
    assert!(s.settled_at > 1000.0, "{s:?}");
}

/// 17 g, 0.2 cm, 57.5°: the glider rolls over (the unwrapped roll passes −180°) and keeps
/// tumbling.
#[test]
fn tumbling_point_rolls_over() {
    match settled(17.0, 0.2, 57.5, 600.0) {
        MotionClass::Tumbling(t) => {
            assert!((t.first_roll_over - 444.5).abs() < 0.5, "{t:?}");
            assert_eq!(t.roll_overs, 27, "{t:?}");
            assert_eq!(t.pitch_overs, 0, "{t:?}");
            assert_eq!(t.overs_in_window, 27, "{t:?}");
            // from the first roll-over on (the speed keeps falling as it tumbles: 0.034 m/s by 1200 s)
            assert!((t.mean_speed - 0.0724).abs() < 1e-3, "{t:?}");
        }
        other => panic!("expected tumbling, got {other:?}"),
    }
}

#[test]
fn zero_tail_settles_on_a_straight_glide() {
    match settled(30.0, 0.5, 0.0, 600.0) {
        MotionClass::SteadyGlide(s) => assert!(s.phi.abs() < 1e-3 && s.w3.abs() < 1e-4 && s.theta < 0.0, "{s:?}"),
        other => panic!("expected a steady glide, got {other:?}"),
    }
}

fn periodic_point() -> Periodic {
    // the buoyant miniature glider (m0 = −10 g, r_p1 = 0, δ = 30°) rises in a limit cycle
    match settled(-10.0, 0.0, 30.0, 600.0) {
        MotionClass::Periodic(p) => *p,
        other => panic!("expected periodic, got {other:?}"),
    }
}

/// A genuine limit cycle of the built-in miniature glider: m0 = −10 g (rising), r_p1 = 0,
/// δ = 30°. Period, amplitudes, Floquet multipliers; and the shooting orbit closes when
/// integrated independently for one period with tight tolerances.
#[test]
fn limit_cycle_of_the_rising_glider_by_shooting() {
    let p = periodic_point();
    assert!((p.period - 24.4129).abs() < 2e-3, "{p:?}");
    assert!((deg(p.amplitude.phi) - 8.82).abs() < 0.02 && (deg(p.amplitude.theta) - 5.86).abs() < 0.02, "{:?}", p.amplitude);
    assert!((p.amplitude.speed - 0.00395).abs() < 2e-5 && (p.mean.speed - 0.0321).abs() < 1e-4, "{:?} {:?}", p.amplitude, p.mean);
    assert!(p.cycles >= 10 && p.section == "phi", "{p:?}");
    let o = p.orbit.as_ref().unwrap_or_else(|| panic!("shooting failed: {:?}", p.shooting_failure));
    assert!(p.shooting_failure.is_none());
    assert!((o.period - p.period).abs() < 1e-3 * p.period, "{} vs {}", o.period, p.period);
    assert!((o.period - 24.41287).abs() < 1e-4, "{}", o.period);
    assert!(o.residual_norm < 1e-10 && o.iterations <= 10, "{o:?}");
    // Floquet multipliers: one is 1, the others inside the unit circle (orbitally stable)
    assert_eq!(o.floquet_multipliers.len(), 8);
    assert!(o.trivial_multiplier_error < 1e-8, "{}", o.trivial_multiplier_error);
    assert!(o.stable && (o.largest_nontrivial_modulus - 0.7215).abs() < 1e-3, "{:?}", o.floquet_multipliers);
    let nontrivial: Vec<f64> = o.floquet_multipliers.iter().map(|z| z.norm()).filter(|m| (m - 1.0).abs() > 1e-6).collect();
    assert_eq!(nontrivial.len(), 7);

    // independent closure: the plain 8-state field, rtol 1e-12, one period
    let sim = mini();
    let u = controls(-10.0, 0.0, 30.0);
    let f = |_t: f64, y: &SVector<f64, 8>| -> SVector<f64, 8> {
        let a: [f64; 8] = (*y).into();
        SVector::from(attitude_velocity_field(&sim.model, &a, u))
    };
    let tight = DopriOptions { rtol: 1e-12, atol: 1e-14, ..DopriOptions::default() };
    let mut d = Dopri5::new(&f, 0.0, SVector::from(o.initial), tight).unwrap();
    while d.t() < o.period {
        d.step(&f, o.period).unwrap();
    }
    let closure = (d.y() - SVector::from(o.initial)).amax();
    assert!(closure < 1e-8, "the orbit does not close: {closure:e}");
    // the orbit is not an equilibrium: the field is far from zero on it
    assert!(SVector::from(attitude_velocity_field(&sim.model, &o.initial, u)).amax() > 1e-3);

    // the monodromy maps the flow direction to itself (the trivial multiplier's eigenvector)
    let f0 = SVector::from(attitude_velocity_field(&sim.model, &o.initial, u));
    let mf = o.monodromy * f0;
    assert!((mf - f0).amax() < 1e-6 * f0.amax(), "M f ≠ f: {:e}", (mf - f0).amax());
}

#[test]
fn classification_is_deterministic() {
    let sim = mini();
    let u = controls(17.0, 0.2, 57.5);
    let cfg = SimConfig { duration: 600.0, ..SimConfig::default() };
    let traj = sim.simulate(&InitialState::dissertation_spiral_start(), &ControlSchedule::constant(u), &cfg).unwrap();
    let o = ClassifyOptions::default();
    assert_eq!(classify(&sim.model, &traj, &o).unwrap(), classify(&sim.model, &traj, &o).unwrap());
}

#[test]
fn options_are_validated_with_the_field_named() {
    let sim = mini();
    let u = controls(15.0, 0.3, 45.0);
    let check = |o: ClassifyOptions, name: &str| match settle(&sim, u, None, 100.0, &o) {
        Err(MotionError::InvalidOption { name: n, .. }) => assert_eq!(n, name),
        Err(MotionError::Shooting(ShootingError::InvalidOption { name: n, .. })) => assert_eq!(n, name),
        other => panic!("expected an invalid {name}, got {other:?}"),
    };
    check(ClassifyOptions { window_fraction: 0.0, ..Default::default() }, "window_fraction");
    check(ClassifyOptions { cycle_fraction: 1.5, ..Default::default() }, "cycle_fraction");
    check(ClassifyOptions { angle_tolerance: f64::NAN, ..Default::default() }, "angle_tolerance");
    check(ClassifyOptions { min_cycles: 1, ..Default::default() }, "min_cycles");
    check(ClassifyOptions { shooting: ShootingOptions { max_iterations: 0, ..Default::default() }, ..Default::default() }, "max_iterations");
    check(ClassifyOptions { shooting: ShootingOptions { period_factor: 1.0, ..Default::default() }, ..Default::default() }, "period_factor");
}

#[test]
fn short_runs_scheduled_controls_and_failed_simulations_are_typed_errors() {
    let sim = mini();
    let u = controls(15.0, 0.3, 45.0);
    let o = ClassifyOptions::default();
    // 1 s of 0.1 s samples: 3 samples in the final window
    assert!(matches!(settle(&sim, u, None, 1.0, &o), Err(MotionError::TooShort { .. })));
    assert!(matches!(settle(&sim, u, None, f64::NAN, &o), Err(MotionError::Simulation(_))));
    // a tail schedule that moves during the run
    let mut sched = ControlSchedule::constant(u);
    sched.tail = Schedule::piecewise_linear(vec![(0.0, 0.5), (90.0, 0.8)]).unwrap();
    let cfg = SimConfig { duration: 100.0, ..SimConfig::default() };
    let traj = sim.simulate(&InitialState::dissertation_spiral_start(), &sched, &cfg).unwrap();
    assert!(matches!(classify(&sim.model, &traj, &o), Err(MotionError::ControlsChange { control: "tail", .. })));
    assert_eq!(long_time_motion(&sim.model, &traj, &sched, &o), LongTimeMotion::ControlsChange);
}

#[test]
fn shooting_fails_with_a_reason_never_a_panic() {
    let sim = mini();
    let o = ShootingOptions::default();
    // at the steady spiral the field vanishes: not a point of a cycle
    let s = spiral(settled(15.0, 0.3, 45.0, 600.0));
    let u = controls(15.0, 0.3, 45.0);
    assert!(matches!(shoot(&sim.model, &u, &s.state, 10.0, &o), Err(ShootingError::BadGuess(_))));
    assert!(matches!(shoot(&sim.model, &u, &[f64::NAN; 8], 10.0, &o), Err(ShootingError::BadGuess(_))));
    assert!(matches!(shoot(&sim.model, &u, &s.state, -1.0, &o), Err(ShootingError::BadGuess(_))));
    // near the spiral (a focus, no cycle) Newton has nothing to converge to
    let mut near = s.state;
    near[0] += 0.01;
    let e = shoot(&sim.model, &u, &near, 10.0, &ShootingOptions { max_iterations: 5, ..o }).unwrap_err();
    assert!(
        matches!(e, ShootingError::NotConverged { .. } | ShootingError::PeriodOutOfRange { .. } | ShootingError::LineSearch { .. }),
        "{e:?}"
    );
    // one Newton iteration from a point of the cycle is not enough at this tolerance
    let p = periodic_point();
    let uc = controls(-10.0, 0.0, 30.0);
    let mut guess = p.orbit.unwrap().initial;
    guess[0] += 0.02;
    let e = shoot(&sim.model, &uc, &guess, p.period, &ShootingOptions { max_iterations: 1, tolerance: 1e-14, ..o }).unwrap_err();
    assert!(matches!(e, ShootingError::NotConverged { iterations: 1, .. }), "{e:?}");
}

#[cfg(feature = "serde")]
#[test]
fn classes_serialize_with_their_tag_and_units() {
    let j = serde_json::to_value(settled(15.0, 0.3, 45.0, 600.0)).unwrap();
    assert_eq!(j["class"], "steady_spiral");
    assert!((j["theta_deg"].as_f64().unwrap() + 61.97).abs() < 0.005, "{j}");
    assert!(j["settled_at_s"].as_f64().is_some() && j["V_m_s"].as_f64().is_some(), "{j}");
    let j = serde_json::to_value(MotionClass::Periodic(Box::new(periodic_point()))).unwrap();
    assert_eq!(j["class"], "periodic");
    assert!((j["period_s"].as_f64().unwrap() - 24.4129).abs() < 2e-3, "{j}");
    assert_eq!(j["orbit"]["floquet_multipliers"].as_array().unwrap().len(), 8);
    assert!(j["orbit"]["floquet_multipliers"][0]["re"].as_f64().is_some());
    assert!(j["shooting_failure"].is_null());
    let j = serde_json::to_value(settled(17.0, 0.2, 57.5, 600.0)).unwrap();
    assert_eq!(j["class"], "tumbling");
    assert_eq!(j["roll_overs"], 27);
    let j = serde_json::to_value(LongTimeMotion::ControlsChange).unwrap();
    assert_eq!(j["class"], "not_classified");
}

/// Past the Hopf point at 14 g, 0.2 cm the spiral is a weakly unstable focus (largest
/// Re λ ≈ +0.0058 1/s): a 600 s run rests near it within the steady tolerances, but it is not
/// a steady motion — the class says so, with the growth rate.
#[test]
fn a_run_resting_near_an_unstable_spiral_is_not_settled() {
    let MotionClass::NotSettled(n) = settled(14.0, 0.2, 50.0, 600.0) else { panic!("expected not settled") };
    let g = n.changing.iter().find(|c| c.quantity == "growth").expect("a growth entry");
    assert!(g.value > 0.005 && g.value < 0.007, "{}", g.value);
    assert_eq!(n.changing.len(), 1, "{:?}", n.changing);
}
