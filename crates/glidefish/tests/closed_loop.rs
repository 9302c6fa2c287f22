//! The closed loop on the full model (issue 12): the sampled loop against the open-loop
//! simulator and against its continuous-time limit.

use glidefish::dynamics::Controls;
use glidefish::sim::closed_loop::{self, continuous::run_continuous, Autopilot, Commands, LoopConfig, Perfect, Readings};
use glidefish::sim::{ControlSchedule, InitialState, SimConfig, Simulator};
use glidefish::vehicle::builtin;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn grace() -> Simulator {
    Simulator::new(&builtin::load("grace").unwrap())
}

/// §7.3's initial state: φ = 0, θ = −30°, ψ = 30°, v1 = 0.27 m/s, all else 0.
fn start() -> InitialState {
    InitialState { position: [0.0; 3], phi: 0.0, theta: -30.0 * DEG, psi: 30.0 * DEG, velocity: [0.27, 0.0, 0.0], rate: [0.0; 3] }
}

fn glide_40g_5mm() -> ControlSchedule {
    ControlSchedule::constant(Controls::new(0.040, 0.005, 0.0))
}

/// A smooth yaw law for the convergence test: δ = −k_p ψ − k_d ψ̇ (ψ̇ by (7.4)), clamped.
fn pd(r: &Readings) -> Commands {
    let [phi, theta, psi] = r.attitude;
    let yaw_rate = (phi.sin() * r.rates[1] + phi.cos() * r.rates[2]) / theta.cos();
    Commands::tail((-0.8 * psi - 2.0 * yaw_rate).clamp(-0.5, 0.5))
}

struct Pd;
impl Autopilot for Pd {
    fn step(&mut self, _t: f64, r: &Readings) -> Commands {
        pd(r)
    }
}

struct Idle;
impl Autopilot for Idle {
    fn step(&mut self, _t: f64, _r: &Readings) -> Commands {
        Commands::default()
    }
}

fn yaw(s: &glidefish::sim::Sample) -> f64 {
    glidefish::dynamics::derived(&s.state).psi
}

fn yaw_at_end(samples: &[glidefish::sim::Sample]) -> f64 {
    yaw(samples.last().unwrap())
}

/// An autopilot that leaves every command to the schedule gives the open-loop run: the
/// integrator restarts every 0.1 s, so the two agree to the integrator's tolerance.
#[test]
fn idle_autopilot_is_the_open_loop_run() {
    let sim = grace();
    let sched = glide_40g_5mm();
    let cfg = LoopConfig { duration: 30.0, ..Default::default() };
    let run = closed_loop::run(&sim, &start(), &sched, &mut Idle, &mut Perfect::default(), &cfg).unwrap();
    let open = sim.simulate(&start(), &sched, &SimConfig { duration: 30.0, sample_interval: 0.1, ..Default::default() }).unwrap();
    assert_eq!(run.trajectory.samples.len(), open.samples.len());
    assert_eq!(run.tick_count, 300);
    let mut worst: f64 = 0.0;
    for (a, b) in run.trajectory.samples.iter().zip(&open.samples) {
        assert!((a.t - b.t).abs() < 1e-12, "{} vs {}", a.t, b.t);
        for i in 0..13 {
            worst = worst.max((a.state[i] - b.state[i]).abs());
        }
    }
    println!("closed loop (idle) vs open loop, 30 s: largest state difference {worst:.2e}");
    assert!(worst < 1e-6, "{worst}");
}

/// With perfect instruments the sampled loop tends to the continuous one as T → 0, at first
/// order in T: halving T halves the error.
#[test]
fn sampled_loop_converges_to_the_continuous_loop_at_first_order() {
    let sim = grace();
    let sched = glide_40g_5mm();
    let duration = 20.0;
    let tight = SimConfig { duration, sample_interval: 0.5, integrator: glidefish::sim::dopri::DopriOptions { rtol: 1e-11, atol: 1e-13, ..Default::default() }, ..Default::default() };
    let cont = run_continuous(&sim, &start(), &sched, &|_t, r| pd(r), &tight).unwrap();
    let psi_c = yaw_at_end(&cont.samples);
    let mut errs = Vec::new();
    for &period in &[0.04, 0.02, 0.01, 0.005] {
        let cfg = LoopConfig { duration, period, sample_interval: Some(0.5), integrator: tight.integrator, record_ticks: false, ..Default::default() };
        let run = closed_loop::run(&sim, &start(), &sched, &mut Pd, &mut Perfect::default(), &cfg).unwrap();
        assert_eq!(run.trajectory.samples.len(), cont.samples.len());
        let e = run.trajectory.samples.iter().zip(&cont.samples).map(|(a, b)| (yaw(a) - yaw(b)).abs()).fold(0.0, f64::max);
        println!("T = {period} s: max over [0, 20 s] of |ψ − ψ_continuous| = {e:.3e} rad");
        errs.push(e);
    }
    println!("ψ_continuous(20 s) = {:.6}°", psi_c / DEG);
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        // first order: the ratio tends to 2 (1.6–2.4 allows the next-order term at T = 0.08 s)
        assert!((1.6..2.4).contains(&ratio), "error ratio {ratio} for halving T: {errs:?}");
    }
}

/// A noisy run is a function of its seed: the same seed gives the same run bit for bit, another
/// seed another run.
#[test]
fn noisy_runs_are_reproducible_by_seed() {
    use glidefish::heading::run::{run, HeadingRequest};
    let v = builtin::load("grace").unwrap();
    let mut req = HeadingRequest::section_7_3();
    req.duration = 30.0;
    req.sensors = glidefish::sim::sensors::SensorSuite::grace();
    req.settings.epsilon = 20.0;
    let a = run(&v, &req).unwrap();
    let b = run(&v, &req).unwrap();
    req.seed = 2;
    let c = run(&v, &req).unwrap();
    assert_eq!(a.trajectory, b.trajectory);
    assert_eq!(a.ticks, b.ticks);
    assert_ne!(a.trajectory.samples.last().unwrap().state, c.trajectory.samples.last().unwrap().state);
}

/// Each instrument samples at its own rate and is held between its samples: a 5 Hz compass
/// read by a 10 Hz controller gives each yaw twice; a 20 Hz one restarts the integrator between
/// ticks (two segments per tick).
#[test]
fn each_instrument_keeps_its_own_rate() {
    use glidefish::sim::sensors::{SensorBank, SensorSuite};
    let sim = grace();
    let sched = glide_40g_5mm();
    let cfg = LoopConfig { duration: 4.0, period: 0.1, ..Default::default() };
    let mut slow = SensorSuite::ideal();
    slow.attitude.rate_hz = Some(5.0);
    let mut bank = SensorBank::new(&slow, 1).unwrap();
    let r = closed_loop::run(&sim, &start(), &sched, &mut Pd, &mut bank, &cfg).unwrap();
    assert_eq!(r.ticks.len(), 40);
    for k in (0..40).step_by(2) {
        assert_eq!(r.ticks[k].readings.attitude, r.ticks[k + 1].readings.attitude, "tick {k}");
        if k + 2 < 40 {
            assert_ne!(r.ticks[k].readings.attitude, r.ticks[k + 2].readings.attitude, "tick {k}");
        }
        // the gyro (read at every tick) moves on
        assert_ne!(r.ticks[k].readings.rates, r.ticks[k + 1].readings.rates, "tick {k}");
    }
    let mut fast = SensorSuite::ideal();
    fast.depth.rate_hz = Some(20.0);
    let mut bank = SensorBank::new(&fast, 1).unwrap();
    let r20 = closed_loop::run(&sim, &start(), &sched, &mut Pd, &mut bank, &cfg).unwrap();
    let r10 = closed_loop::run(&sim, &start(), &sched, &mut Pd, &mut Perfect::default(), &cfg).unwrap();
    assert!(r20.segments >= r10.segments + 39, "20 Hz: {} segments, 10 Hz: {}", r20.segments, r10.segments);
}
