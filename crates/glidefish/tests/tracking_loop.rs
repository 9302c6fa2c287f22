//! Chapter 8 curve tracking in the closed-loop simulator (issue 13, item 3): the three laws on
//! the constant reference of §8.4 and on the sinusoidal-speed reference, measured numbers
//! printed (run with `--nocapture`) and pinned with stated tolerances.

use glidefish::lti::StateSpace;
use glidefish::tracking::dc_inverse::dc_inverse_pi;
use glidefish::tracking::laws::PiGains;
use glidefish::tracking::metrics::Metrics;
use glidefish::tracking::reference::Reference;
use glidefish::tracking::run::{run, Law, TrackOutcome, TrackRequest};
use glidefish::vehicle::builtin;

fn grace() -> glidefish::Vehicle {
    builtin::load("grace").unwrap()
}

fn fly(law: Law, reference: Reference, duration: f64) -> TrackOutcome {
    let mut req = TrackRequest::section_8_4(law);
    req.reference = reference;
    req.duration = duration;
    run(&grace(), &req).unwrap()
}

fn describe(name: &str, m: &Metrics) -> String {
    let c = |x: Option<f64>| x.map_or("never".to_string(), |v| format!("{v:.1} s"));
    format!(
        "{name:<12} conv 5 % {} (κ {}, τ {}, V {}), 2 % {}; steady rel err κ {:+.4} τ {:+.4} V {:+.4}; rms κ {:.4} τ {:.4} V {:.4}; travel rp {:.4} m, m0 {:.4} kg, δ {:.3} rad; sat {:.2}",
        c(m.convergence_time[0]),
        c(m.curvature.convergence_time[0]),
        c(m.torsion.convergence_time[0]),
        c(m.speed.convergence_time[0]),
        c(m.convergence_time[1]),
        m.curvature.steady_relative_error,
        m.torsion.steady_relative_error,
        m.speed.steady_relative_error,
        m.curvature.rms_relative_error,
        m.torsion.rms_relative_error,
        m.speed.rms_relative_error,
        m.effort[0].travel,
        m.effort[1].travel,
        m.effort[2].travel,
        m.saturated_share
    )
}

fn dc_inverse_controller(u0: [f64; 3], ki: f64, kp: f64) -> StateSpace {
    let model = glidefish::dynamics::Model::new(&grace());
    dc_inverse_pi(&model, &u0, kp, ki).unwrap()
}

#[test]
fn constant_spiral_three_laws() {
    let r = Reference::section_8_4();
    let ff = fly(Law::Feedforward, r, 60.0);
    println!("{}", describe("feedforward", &ff.metrics));
    let pi = fly(Law::Pi(PiGains::printed()), r, 60.0);
    println!("{}", describe("pi", &pi.metrics));
    let u0 = ff.plan[0].controls;
    let k = dc_inverse_controller(u0, 0.2, 0.5);
    let two = fly(Law::TwoDof(k), r, 60.0);
    println!("{}", describe("2-dof (own)", &two.metrics));
    // the dissertation: feedforward converges in 30–40 s. Measured 29.0 s (5 %), 37.9 s (2 %)
    let c = ff.metrics.convergence_time;
    assert!(c[0].is_some_and(|t| (20.0..40.0).contains(&t)) && c[1].is_some_and(|t| (30.0..45.0).contains(&t)), "{c:?}");
    for m in [&ff.metrics.curvature, &ff.metrics.torsion, &ff.metrics.speed] {
        assert!(m.steady_relative_error.abs() < 0.01, "{m:?}");
    }
    // the feedforward never leaves its plan: no travel on a constant reference
    assert!(ff.metrics.effort.iter().all(|e| e.travel == 0.0));
    // the printed PI gains in SI: the r_p1 ← τ loop (0.05 m per 1/m: loop gain ≈ 5 at
    // ∂τ/∂r_p1 ≈ 108 1/m²) drives r_p1 from rail to rail; not converged, clamped most of the time
    assert!(pi.metrics.convergence_time[0].is_none() && pi.metrics.saturated_share > 0.3, "{:?}", pi.metrics);
    // the 2-DOF machinery with a controller of our own converges (5 %) within the run
    assert!(two.metrics.convergence_time[0].is_some_and(|t| t < 50.0), "{:?}", two.metrics.convergence_time);
    assert!(two.metrics.effort[1].travel > ff.metrics.effort[1].travel);
}

/// Which PI loop breaks with the printed gains (SI): without the r_p1 ← τ loop, or with its
/// gains read in cm (K^rp/100 in SI), the PI settles (with the steady errors §8.4 mentions).
#[test]
fn pi_gain_readings() {
    let r = Reference::section_8_4();
    let p = PiGains::printed();
    let alone = fly(Law::Pi(PiGains { with_feedforward: false, ..p }), r, 60.0);
    let no_rp = fly(Law::Pi(PiGains { kp_rp1: 0.0, ki_rp1: 0.0, ..p }), r, 60.0);
    let rp_cm = fly(Law::Pi(PiGains { kp_rp1: 0.0005, ki_rp1: 0.00005, ..p }), r, 60.0);
    for (name, o) in [("pi alone", &alone), ("pi no rp", &no_rp), ("pi rp in cm", &rp_cm)] {
        println!("{}", describe(name, &o.metrics));
    }
    // the printed form without the feedforward: not converged in 60 s
    assert!(alone.metrics.convergence_time[0].is_none());
    // measured: 52.7 s to 5 %; steady errors κ +2.6 %, τ +1.9 %, V +4.8 %
    assert!(no_rp.metrics.convergence_time[0].is_some_and(|t| t < 60.0) && no_rp.metrics.saturated_share == 0.0);
    assert!(rp_cm.metrics.saturated_share == 0.0 && rp_cm.metrics.curvature.convergence_time[0].is_some());
}

/// The instantaneous κ, τ of §8.1 equal the Frenet–Serret curvature and torsion of the flown
/// path on a steady spiral, and differ from them in the transient.
#[test]
fn instantaneous_geometry_against_frenet_serret() {
    use glidefish::tracking::geometry::{from_state, path_frenet_serret};
    let o = fly(Law::Feedforward, Reference::section_8_4(), 300.0);
    let s = &o.trajectory.samples;
    let pos: Vec<[f64; 3]> = s.iter().map(|x| [x.state[0], x.state[1], x.state[2]]).collect();
    let fs = path_frenet_serret(&pos, 0.1);
    let mut worst_steady: f64 = 0.0;
    // in the transient, differences relative to the reference's κ, τ (the FS τ passes through 0):
    // [max κ, max τ, mean κ, mean τ] over 0–10 s and 10–40 s
    let mut tr = [[0.0f64; 4]; 2];
    let mut count = [0usize; 2];
    for (i, smp) in s.iter().enumerate() {
        let Some((k, t)) = fs[i] else { continue };
        let g = from_state(&smp.state);
        if smp.t > 250.0 && smp.t < 299.0 {
            worst_steady = worst_steady.max((g.curvature - k).abs() / k).max((g.torsion - t).abs() / t.abs());
        }
        let w = if smp.t < 10.0 { 0 } else if smp.t < 40.0 { 1 } else { continue };
        let (rk, rt) = ((g.curvature - k).abs() / 0.95, (g.torsion - t).abs() / 0.73);
        tr[w][0] = tr[w][0].max(rk);
        tr[w][1] = tr[w][1].max(rt);
        tr[w][2] += rk;
        tr[w][3] += rt;
        count[w] += 1;
    }
    println!("steady spiral (250–299 s): largest relative difference instantaneous vs Frenet–Serret {worst_steady:.2e}");
    for (w, name) in [(0, "0–10 s"), (1, "10–40 s")] {
        let n = count[w] as f64;
        println!("transient {name}: |Δκ|/κ_ref max {:.3} mean {:.3}; |Δτ|/τ_ref max {:.3} mean {:.3}", tr[w][0], tr[w][2] / n, tr[w][1], tr[w][3] / n);
    }
    // five-point differences at h = 0.1 s: O((ω h)²) ≈ 1e-4 in p⃛
    assert!(worst_steady < 1e-3, "{worst_steady}");
    // measured: 0–10 s, FS τ up to 195× the reference (the path is nearly straight); 10–40 s, mean 5.5 % of τ, 1.0 % of κ
    assert!(tr[0][1] > 1.0 && tr[1][3] / count[1] as f64 > 0.02, "{tr:?}");
}

#[test]
fn sinusoidal_speed_three_laws() {
    let r = Reference::section_8_4_varying_speed();
    let ff = fly(Law::Feedforward, r, 180.0);
    let pi = fly(Law::Pi(PiGains::printed()), r, 180.0);
    let u0 = ff.plan[0].controls;
    let two = fly(Law::TwoDof(dc_inverse_controller(u0, 0.2, 0.5)), r, 180.0);
    for (name, o) in [("feedforward", &ff), ("pi", &pi), ("2-dof (own)", &two)] {
        let s = o.metrics.sinusoid.unwrap();
        println!("{name:<12} V: delay {:.2} s, amplitude ratio {:.3}, mean error {:+.5} m/s (from {} s); rms rel err V {:.4}, κ {:.4}, τ {:.4}", s.delay, s.amplitude_ratio, s.mean_error, s.from, o.metrics.speed.rms_relative_error, o.metrics.curvature.rms_relative_error, o.metrics.torsion.rms_relative_error);
    }
    // §8.4: "a large time/phase delay in the tracking of velocity for the feedforward".
    // Measured 6.35 s at a 60 s period, amplitude ratio 0.715
    let s = ff.metrics.sinusoid.unwrap();
    assert!((5.0..8.0).contains(&s.delay) && (0.6..0.8).contains(&s.amplitude_ratio), "{s:?}");
    // the PI (printed gains, SI) tracks V with a large error: rms 7 % against the feedforward's 2 %
    assert!(pi.metrics.speed.rms_relative_error > 2.0 * ff.metrics.speed.rms_relative_error);
    // feedback on (φ, θ, v1) cuts the delay
    assert!(two.metrics.sinusoid.unwrap().delay < 0.6 * s.delay);
}

/// What a run refuses, by name: instruments without a velocity log, a controller of the
/// wrong shape, a reference the actuators cannot reach (with the time and the reference).
#[test]
fn refused_requests_say_why() {
    use glidefish::sim::sensors::SensorSuite;
    use glidefish::tracking::feedforward::FeedforwardError;
    use glidefish::tracking::run::TrackRunError;
    let v = grace();
    let mut req = TrackRequest::section_8_4(Law::Feedforward);
    req.sensors = SensorSuite::grace();
    assert_eq!(run(&v, &req).unwrap_err(), TrackRunError::NoVelocityReading);
    let k = StateSpace::gain(nalgebra::DMatrix::zeros(3, 2)).unwrap();
    let req = TrackRequest::section_8_4(Law::TwoDof(k));
    assert!(matches!(run(&v, &req), Err(TrackRunError::ControllerShape { inputs: 2, outputs: 3 })));
    let mut req = TrackRequest::section_8_4(Law::Feedforward);
    req.reference = Reference { variation: Some(glidefish::tracking::reference::Variation { channel: glidefish::tracking::reference::Channel::Speed, amplitude: 0.2, period: 40.0 }), ..Reference::section_8_4() };
    req.reference.speed = 0.25;
    // V(t) = 0.25 + 0.2 sin(2πt/40 s) loses its spiral on the way up (measured: at t = 2.1 s,
    // V = 0.315 m/s, Newton stalls at ‖f‖ = 1.6e-5 with φ = −53°), not at t = 0
    match run(&v, &req) {
        Err(TrackRunError::Feedforward(FeedforwardError::NoSpiral { t, target, .. })) => {
            assert!(t > 0.0 && t < 10.0 && target.speed > 0.25, "{t} {target:?}");
        }
        other => panic!("{other:?}"),
    }
}
