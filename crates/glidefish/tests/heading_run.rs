//! Chapter 7 heading runs on Grace (issue 12, "What it must show"): one closed-loop run each of
//! `glidefish::heading::run`, from the §7.3 initial state (ψ = 30°) at the 40 g / 5 mm glide,
//! with the regime report asserted and the measured numbers printed (run with `--nocapture`).

use glidefish::heading::regime::{Divergence, Regime};
use glidefish::heading::run::{run, HeadingOutcome, HeadingRequest};
use glidefish::sim::current::Current;
use glidefish::vehicle::builtin;
use glidefish_control::heading::LawSign;

fn deg(x: f64) -> f64 {
    x.to_radians()
}

fn grace_run(req: &HeadingRequest) -> HeadingOutcome {
    run(&builtin::load("grace").unwrap(), req).unwrap()
}

/// §7.3 with the tail limit `limit_deg`, boundary layer ε (rad/s) and k0.
fn request(k0: f64, epsilon: f64, limit_deg: f64, duration: f64) -> HeadingRequest {
    let mut r = HeadingRequest::section_7_3();
    r.settings.k0 = k0;
    r.settings.epsilon = epsilon;
    r.settings.tail_limit = deg(limit_deg);
    r.duration = duration;
    r
}

fn describe(o: &HeadingOutcome) -> String {
    let r = &o.regime;
    let what = match r.regime {
        Regime::Converged { settling_time, steady_error } => format!("converged, settling {settling_time:.2} s, steady error {:.4}°", steady_error.to_degrees()),
        Regime::SteadyOffset { settling_time, steady_error } => format!("steady offset {:.3}° from {settling_time:.2} s", steady_error.to_degrees()),
        Regime::LimitCycle { amplitude, period, mean, cycles } => format!("limit cycle, amplitude {:.3}°, period {period:.3} s, mean {:.3}°, {cycles} cycles", amplitude.to_degrees(), mean.to_degrees()),
        Regime::Diverged { at, error, cause } => format!("diverged ({cause:?}) at {at:.2} s, error {:.1}°", error.to_degrees()),
        Regime::NotSettled { error, spread } => format!("not settled, last error {:.3}°, spread {:.3}°", error.to_degrees(), spread.to_degrees()),
    };
    format!("{what}; tail saturated {:.1} % of ticks; overshoot {:?}°", 100.0 * r.saturated_share, r.overshoot.map(|v| (v.to_degrees() * 1000.0).round() / 1000.0))
}

/// The first time |e| ≤ 2° for good (the last sample outside the band, then the next).
fn settled_after(o: &HeadingOutcome, band: f64) -> f64 {
    let s = &o.trajectory.samples;
    match o.yaw_error.iter().rposition(|e| e.abs() > band) {
        Some(i) if i + 1 < s.len() => s[i + 1].t,
        Some(_) => f64::INFINITY,
        None => 0.0,
    }
}

#[test]
fn tight_limit_and_a_wide_layer_bring_yaw_back_within_2_degrees_in_under_15_s() {
    // ±15°, ε = 10 rad/s, k0 = 3 (k1 = 10, k2 = 1, k3 = 0.01): the "under 15 s"
    let o = grace_run(&request(3.0, 10.0, 15.0, 60.0));
    eprintln!("k0 = 3, ε = 10 rad/s, ±15°: {}", describe(&o));
    let Regime::Converged { settling_time, steady_error } = o.regime.regime else { panic!("{:?}", o.regime) };
    assert!(settling_time < 15.0, "settling {settling_time} s");
    assert!(steady_error.abs() < deg(1.0), "the window mean: {steady_error}");
    assert!((settled_after(&o, deg(2.0)) - settling_time).abs() <= 0.1 + 1e-9);
    // the yaw starts at 30°, the tail saturates at once
    assert!((o.yaw_error[0] - deg(30.0)).abs() < 1e-12);
    assert!(o.ticks[0].saturated);

    // with the printed k0 = 10 the same layer converges too, but settles only after ~22 s:
    // the overshoot on Grace's lightly damped slow mode leaves the band again
    let o10 = grace_run(&request(10.0, 20.0, 15.0, 60.0));
    eprintln!("k0 = 10, ε = 20 rad/s, ±15°: {}", describe(&o10));
    let Regime::Converged { settling_time: st10, .. } = o10.regime.regime else { panic!("{:?}", o10.regime) };
    let first_entry = o10.yaw_error.iter().position(|e| e.abs() <= deg(2.0)).map(|i| o10.trajectory.samples[i].t).unwrap();
    eprintln!("   first entry into ±2° at {first_entry:.2} s, settled for good at {st10:.2} s");
    assert!(first_entry < 15.0 && st10 > 15.0, "{first_entry} {st10}");
}

#[test]
fn wide_limits_and_a_thin_layer_give_a_limit_cycle_with_its_amplitude_and_period() {
    // ±30°, ε = 1 rad/s (the default), k0 = 10: the relay-like cycle
    let o = grace_run(&request(10.0, 1.0, 30.0, 90.0));
    eprintln!("k0 = 10, ε = 1 rad/s, ±30°: {}", describe(&o));
    let Regime::LimitCycle { amplitude, period, mean, cycles } = o.regime.regime else { panic!("{:?}", o.regime) };
    assert!(amplitude > deg(5.0) && amplitude < deg(45.0), "{amplitude}");
    assert!(period > 1.0 && period < 10.0, "{period}");
    assert!(mean.abs() < deg(5.0), "{mean}");
    assert!(cycles >= 3);
    assert!(o.regime.saturated_share > 0.5, "a relay: {}", o.regime.saturated_share);
    // the period by a second route: the spacing of the upward zero crossings of the yaw error
    // over the last 30 s
    let s = &o.trajectory.samples;
    let ups: Vec<f64> = (1..s.len()).filter(|&i| s[i].t >= 60.0 && o.yaw_error[i - 1] < mean && o.yaw_error[i] >= mean).map(|i| s[i].t).collect();
    let p2 = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    assert!((p2 - period).abs() < 0.1 * period, "{p2} vs {period}");
    // the peak-to-peak by a second route
    let tail: Vec<f64> = o.yaw_error.iter().zip(s).filter(|(_, s)| s.t >= 60.0).map(|(e, _)| *e).collect();
    let (lo, hi) = tail.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &e| (a.min(e), b.max(e)));
    assert!(((hi - lo) / 2.0 - amplitude).abs() < 0.1 * amplitude, "{} vs {amplitude}", (hi - lo) / 2.0);
    // a thin layer with the tight limit cycles too, smaller
    let o15 = grace_run(&request(10.0, 1.0, 15.0, 90.0));
    eprintln!("k0 = 10, ε = 1 rad/s, ±15°: {}", describe(&o15));
    let Regime::LimitCycle { amplitude: a15, .. } = o15.regime.regime else { panic!("{:?}", o15.regime) };
    assert!(a15 < amplitude);
}

#[test]
fn the_opposite_sign_of_7_26_diverges_and_the_printed_one_does_not() {
    let mut r = request(10.0, 20.0, 15.0, 60.0);
    let printed = grace_run(&r);
    r.settings.sign = LawSign::Opposite;
    let opposite = grace_run(&r);
    eprintln!("printed sign: {}", describe(&printed));
    eprintln!("opposite sign: {}", describe(&opposite));
    assert!(matches!(printed.regime.regime, Regime::Converged { .. }), "{:?}", printed.regime);
    let Regime::Diverged { at, cause, .. } = opposite.regime.regime else { panic!("{:?}", opposite.regime) };
    assert_eq!(cause, Divergence::TurnedAway);
    assert!(at < 60.0);
    // the instantaneous response: L_g L_f h < 0 on this model, yet the printed sign is the one
    // that brings yaw back (through the side force of the turn)
    assert!(printed.relative_degree.lg_lf_h < 0.0);
}

#[test]
fn the_relative_degree_at_the_glide_is_two_with_the_numbers() {
    let o = grace_run(&request(10.0, 20.0, 15.0, 30.0));
    let (rd, g) = (&o.relative_degree, &o.equilibrium);
    eprintln!(
        "glide at 40 g, 5 mm: θ = {:.4}°, V = {:.5} m/s, α = {:.4}°; L_g h = {}, L_f h = {:e}, L_g L_f h = {:.6} 1/s² per rad",
        g.theta.to_degrees(),
        g.speed,
        g.alpha.to_degrees(),
        rd.lg_h,
        rd.lf_h,
        rd.lg_lf_h
    );
    assert_eq!(rd.lg_h, 0.0);
    assert_eq!(rd.degree, Some(2));
    assert!(rd.lf_h.abs() < 1e-12);
    // the lead's value on main 982bcb1: −0.5348 (printed to 4 digits)
    assert!((rd.lg_lf_h - -0.5348).abs() < 5e-5, "{}", rd.lg_lf_h);
    assert!((g.theta.to_degrees() - -21.34).abs() < 0.005 && (g.speed - 0.1847).abs() < 5e-5, "{g:?}");
}

/// A 120 s run from heading 30° in a 0.05 m/s current across the reference heading (inertial
/// y), with the controller (k0 = 3, ε = 10 rad/s, ±15°) or without it (k1 = k3 = 0: γ = 0,
/// the tail held straight): the last yaw error and the cross-track position y.
fn cross_current(controlled: bool) -> (f64, f64, HeadingOutcome) {
    let mut r = request(3.0, 10.0, 15.0, 120.0);
    r.current = Current::uniform([0.0, 0.05, 0.0]).unwrap();
    if !controlled {
        r.settings.k1 = 0.0;
        r.settings.k3 = 0.0;
    }
    let o = grace_run(&r);
    let last = o.trajectory.samples.last().unwrap();
    (o.yaw_error[o.yaw_error.len() - 1], last.state[1], o)
}

#[test]
fn heading_hold_in_a_cross_current_with_and_without_the_controller() {
    let (e_on, y_on, on) = cross_current(true);
    let (e_off, y_off, off) = cross_current(false);
    let x_on = on.trajectory.samples.last().unwrap().state[0];
    let x_off = off.trajectory.samples.last().unwrap().state[0];
    eprintln!("0.05 m/s cross current, 120 s from ψ = 30°:");
    eprintln!("  with the controller:    heading error {:.4}°, cross-track y = {y_on:.3} m (along-track x = {x_on:.3} m); {}", e_on.to_degrees(), describe(&on));
    eprintln!("  without (tail straight): heading error {:.4}°, cross-track y = {y_off:.3} m (along-track x = {x_off:.3} m); {}", e_off.to_degrees(), describe(&off));
    assert!(matches!(on.regime.regime, Regime::Converged { .. }), "{:?}", on.regime);
    assert!(e_on.abs() < deg(0.5), "{e_on}");
    assert!(e_off.abs() > 20.0 * e_on.abs() && e_off.abs() > deg(10.0), "{e_off} vs {e_on}");
    // a uniform current cannot turn the vehicle (Galilean invariance): the yaw history is the
    // still-water one, and the current only carries the path 0.05 m/s × 120 s = 6 m sideways
    let still = grace_run(&request(3.0, 10.0, 15.0, 120.0));
    for (a, b) in on.yaw_error.iter().zip(&still.yaw_error) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
    let y_still = still.trajectory.samples.last().unwrap().state[1];
    assert!((y_on - y_still - 6.0).abs() < 1e-6, "{y_on} − {y_still}");
    // the heading controller does not reject the cross-track drift, but it stops the sideways
    // leg of the 30° heading: less drift than the uncontrolled run
    assert!(y_on.abs() < y_off.abs(), "{y_on} vs {y_off}");
}

#[test]
fn figs_7_1_to_7_7_carry_every_runs_regime_report_and_the_assumed_values() {
    use glidefish::figures::{self, FigureData};
    for (id, n) in [("7.1-7.3", 3), ("7.4-7.6", 3), ("7.7", 5)] {
        let f = figures::spec(id).unwrap().compute(figures::Resolution::Quick, &mut glidefish::ensemble::runner::NoProgress).unwrap();
        let FigureData::Heading(h) = &f.data else { panic!("{id}") };
        assert_eq!(h.runs.len(), n);
        for r in &h.runs {
            let s = &r.outcome.trajectory.samples;
            assert!((s[0].t, s[s.len() - 1].t) == (0.0, 120.0));
            assert!((r.outcome.yaw_error[0] - deg(30.0)).abs() < 1e-12);
            assert!(f.caption.contains(&format!("{}: converged", r.label)), "{id}: {}", f.caption);
            eprintln!("Fig {id} {}: {}", r.label, describe(&r.outcome));
        }
        let notes = f.notes.join(" ");
        for want in ["ε = 20 rad/s", "tail limit ±15°", "m0 = 40 g", "r_p1 = 5 mm", "m_w·r_w3 = 0.015 kg·m"] {
            assert!(notes.contains(want), "{id}: {want} in {notes}");
        }
    }
}
