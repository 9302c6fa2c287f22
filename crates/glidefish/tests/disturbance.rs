//! Disturbances (issue 12, item 2): the random walk's increments and reproducibility, and a
//! constant yaw moment turning a glide at T/J3 at first.

use glidefish::dynamics::{idx, Controls};
use glidefish::sim::disturbance::{DisturbanceError, RandomWalk, RandomWalkSampler};
use glidefish::sim::{ControlSchedule, Disturbance, InitialState, SimConfig, SimError, Simulator};
use glidefish::vehicle::builtin;

fn path(seed: u64, sigma: f64, dt: f64, n: usize) -> Vec<f64> {
    let mut s = RandomWalkSampler::new(RandomWalk { intensity: sigma, seed });
    (0..=n).map(|k| s.at_tick(k as f64 * dt).unwrap()).collect()
}

#[test]
fn random_walk_increments_have_variance_sigma_squared_dt() {
    let (sigma, dt, n) = (2e-4, 0.1, 40_000);
    let w = path(11, sigma, dt, n);
    assert_eq!(w[0], 0.0);
    let inc: Vec<f64> = w.windows(2).map(|p| p[1] - p[0]).collect();
    let mean = inc.iter().sum::<f64>() / n as f64;
    let var = inc.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    let want = sigma * sigma * dt;
    // the sample variance of n normal increments has relative standard error √(2/n) = 0.7%: 4%
    // is more than 5 of them
    eprintln!("increment variance {var:e}, expected {want:e} (ratio {})", var / want);
    assert!((var / want - 1.0).abs() < 0.04, "{var:e} vs {want:e}");
    assert!(mean.abs() < 5.0 * (want / n as f64).sqrt(), "mean {mean:e}");
    // lag-1 correlation of the increments: independent, |ρ| < 5/√n
    let rho = inc.windows(2).map(|p| (p[0] - mean) * (p[1] - mean)).sum::<f64>() / ((n - 2) as f64 * var);
    assert!(rho.abs() < 5.0 / (n as f64).sqrt(), "lag-1 correlation {rho}");
    // uneven ticks: the increment over Δt has variance σ²Δt whatever the grid
    let mut s = RandomWalkSampler::new(RandomWalk { intensity: 1.0, seed: 5 });
    let (mut t, mut prev, mut acc) = (0.0, 0.0, 0.0);
    let m = 20_000;
    for k in 0..m {
        let d = if k % 2 == 0 { 0.05 } else { 0.45 };
        t += d;
        let x = s.at_tick(t).unwrap();
        acc += (x - prev).powi(2) / d;
        prev = x;
    }
    assert!((acc / m as f64 - 1.0).abs() < 0.05, "{}", acc / m as f64);
}

#[test]
fn the_same_seed_gives_the_same_path() {
    assert_eq!(path(3, 1e-4, 0.1, 1000), path(3, 1e-4, 0.1, 1000));
    assert_ne!(path(3, 1e-4, 0.1, 1000), path(4, 1e-4, 0.1, 1000));
    // a repeated tick holds the value; a tick back in time is refused
    let mut s = RandomWalkSampler::new(RandomWalk { intensity: 1e-4, seed: 3 });
    let a = s.at_tick(1.0).unwrap();
    assert_eq!(s.at_tick(1.0).unwrap(), a);
    assert!(matches!(s.at_tick(0.5), Err(DisturbanceError::TickBackwards { .. })));
    assert!(matches!(s.at_tick(f64::NAN), Err(DisturbanceError::TickNonFinite { .. })));
    // the whole disturbance adds the constant about the body 3-axis
    let d = Disturbance::new(1e-3, Some(RandomWalk { intensity: 1e-4, seed: 3 })).unwrap();
    let mut ds = d.sampler();
    let m = ds.at_tick(1.0).unwrap();
    assert_eq!(m, [0.0, 0.0, 1e-3 + a]);
}

#[test]
fn bad_disturbances_are_refused() {
    assert!(matches!(Disturbance::new(2.0, None), Err(DisturbanceError::YawMoment { .. })));
    assert!(matches!(Disturbance::new(f64::NAN, None), Err(DisturbanceError::YawMoment { .. })));
    assert!(matches!(Disturbance::new(0.0, Some(RandomWalk { intensity: -1e-4, seed: 0 })), Err(DisturbanceError::Intensity { .. })));
    // the open-loop simulator has no ticks for a random walk
    let v = builtin::load("grace").unwrap();
    let d = Disturbance::new(0.0, Some(RandomWalk { intensity: 1e-4, seed: 0 })).unwrap();
    let e = Simulator::new(&v)
        .with_disturbance(d)
        .simulate(&InitialState::dissertation_spiral_start(), &ControlSchedule::constant(Controls::new(0.04, 0.005, 0.0)), &SimConfig::default())
        .unwrap_err();
    assert!(matches!(e, SimError::InvalidConfig(_)), "{e}");
}

/// A constant yaw moment T about the body 3-axis adds T/J3 to ω̇3 (3.5, J diagonal): from a
/// symmetric glide (ω = 0, no sideslip) the difference to the undisturbed run starts as
/// Δω3 = T t / J3 and Δψ = T t² / (2 J3) (ψ̇ = ω3 at φ = 0, ω2 = 0, up to 1/cos θ).
#[test]
fn a_constant_yaw_moment_turns_a_glide_at_the_hand_calculated_rate() {
    let v = builtin::load("grace").unwrap();
    let torque = 1e-3;
    let plain = Simulator::new(&v);
    let pushed = Simulator::new(&v).with_disturbance(Disturbance::new(torque, None).unwrap());
    let j3 = plain.model.j[2];
    let theta = -20f64.to_radians();
    let init = InitialState { position: [0.0; 3], phi: 0.0, theta, psi: 0.0, velocity: [0.25, 0.0, 0.0], rate: [0.0; 3] };
    let sched = ControlSchedule::constant(Controls::new(0.040, 0.005, 0.0));
    let cfg = SimConfig { duration: 0.1, sample_interval: 0.005, ..SimConfig::default() };
    let a = plain.simulate(&init, &sched, &cfg).unwrap();
    let b = pushed.simulate(&init, &sched, &cfg).unwrap();
    // ω̇3 at t = 0 exactly
    let x0: [f64; 13] = init.to_state().into();
    let u = Controls::new(0.040, 0.005, 0.0);
    let f0 = plain.plant_field(0.0, &x0, u, [0.0; 3]);
    let f1 = pushed.plant_field(0.0, &x0, u, pushed.disturbance.constant_moment());
    assert!((f1[idx::RATE + 2] - f0[idx::RATE + 2] - torque / j3).abs() < 1e-15);
    for (p, q) in a.samples.iter().zip(&b.samples).skip(1) {
        let t = p.t;
        let dw3 = q.state[idx::RATE + 2] - p.state[idx::RATE + 2];
        let want = torque * t / j3;
        let dpsi = glidefish::dynamics::derived(&q.state).psi - glidefish::dynamics::derived(&p.state).psi;
        let want_psi = torque * t * t / (2.0 * j3 * theta.cos());
        eprintln!("t = {t:.3} s: Δω3 = {dw3:e} (T t/J3 = {want:e}); Δψ = {dpsi:e} ({want_psi:e})");
        // the prediction holds at first order: the yaw damping and the sideslip the turn builds
        // bend it by a relative O(t) (measured 0.2% at 5 ms, 2.1% at 50 ms, 4.8% at 0.1 s), so
        // the relative error must stay below t·(1/s) and vanish with t
        assert!((dw3 / want - 1.0).abs() < t, "t = {t}: {dw3:e} vs {want:e}");
        assert!((dpsi / want_psi - 1.0).abs() < t, "t = {t}: {dpsi:e} vs {want_psi:e}");
    }
}
