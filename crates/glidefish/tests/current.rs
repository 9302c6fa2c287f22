//! A uniform constant current (issue 12, first piece): the motion relative to the water is the
//! still-water motion, and the position drifts with the current (Galilean invariance).

use glidefish::dynamics::Controls;
use glidefish::sim::{ControlSchedule, CurrentError, InitialState, SimConfig, SimError, Simulator};
use glidefish::vehicle::builtin;

#[test]
fn a_uniform_current_carries_the_still_water_motion() {
    let v = builtin::load("grace").unwrap();
    let still = Simulator::new(&v);
    let v_c = [0.05, -0.02, 0.0];
    let moving = Simulator::new(&v).with_current(v_c).unwrap();
    let sched = ControlSchedule::constant(Controls::new(0.040, 0.005, 20f64.to_radians()));
    let cfg = SimConfig { duration: 120.0, sample_interval: 1.0, ..SimConfig::default() };
    let init = InitialState::dissertation_spiral_start();
    let a = still.simulate(&init, &sched, &cfg).unwrap();
    let b = moving.simulate(&init, &sched, &cfg).unwrap();
    assert_eq!(a.samples.len(), b.samples.len());
    // The two runs take different steps (the error norm weighs the position by |p|, and the
    // positions differ), so they agree to the integrator's tolerance (rtol 1e-8, atol 1e-10
    // per step), not bit for bit: 1e-8 absolute (measured 6e-11).
    let mut worst = 0.0f64;
    for (p, q) in a.samples.iter().zip(&b.samples) {
        assert_eq!(p.t, q.t);
        for i in 0..13 {
            let want = p.state[i] + if i < 3 { v_c[i] * p.t } else { 0.0 };
            worst = worst.max((q.state[i] - want).abs());
        }
    }
    assert!(worst < 1e-8, "largest difference {worst:e}");
    // 120 s at 0.05 m/s east: 6 m of drift
    let (pa, pb) = (a.samples.last().unwrap().state, b.samples.last().unwrap().state);
    assert!((pb[0] - pa[0] - 6.0).abs() < 1e-8);
    eprintln!("largest difference from the shifted still-water run: {worst:e}");
}

#[test]
fn an_impossible_current_is_refused() {
    let v = builtin::load("grace").unwrap();
    for bad in [[f64::NAN, 0.0, 0.0], [11.0, 0.0, 0.0], [0.0, f64::INFINITY, 0.0]] {
        let e = Simulator::new(&v).with_current(bad).unwrap_err();
        assert!(matches!(e, SimError::Current(CurrentError::UniformTooFast { .. })) && e.to_string().contains("at most 10 m/s"), "{e}");
    }
}
