//! The heading autopilot of Chapter 7: defaults, validation, the filter's wrap-around, the
//! sign, the limit and the telemetry.

use std::f64::consts::PI;

use glidefish_control::filters::FirstOrderLowPass;
use glidefish_control::heading::{wrap_angle, GainLaw, HeadingAutopilot, HeadingError, HeadingSettings, LawSign, YawRateSource};
use glidefish_control::{Autopilot, Commands, Readings};

fn yaw(psi: f64) -> Readings {
    Readings { attitude: [0.0, -0.5, psi], rates: [0.0; 3], depth: 1.0, velocity: None, position: None }
}

#[test]
fn defaults_are_the_documented_ones() {
    let s = HeadingSettings::default();
    assert_eq!((s.k0, s.k1, s.k2, s.k3), (10.0, 10.0, 1.0, 0.01));
    assert_eq!(s.alpha, FirstOrderLowPass::SECTION_7_4_ALPHA_READING);
    assert_eq!(s.alpha, 0.8);
    assert_eq!(s.epsilon, 1.0);
    assert!((s.tail_limit - 15f64.to_radians()).abs() < 1e-16);
    assert_eq!(s.sign, LawSign::Printed);
    assert_eq!(s.yaw_rate, YawRateSource::Gyro);
    assert_eq!(s.gain, GainLaw::YawOnly);
    assert!(s.validate().is_ok());
}

#[test]
fn out_of_range_settings_name_the_field_value_and_what_is_allowed() {
    let d = HeadingSettings::default();
    let cases: [(HeadingSettings, &str); 9] = [
        (HeadingSettings { epsilon: 0.0, ..d }, "invalid heading setting epsilon = 0: the boundary layer ε must be positive and finite (rad/s)"),
        (HeadingSettings { epsilon: f64::NAN, ..d }, "invalid heading setting epsilon = NaN: the boundary layer ε must be positive and finite (rad/s)"),
        (HeadingSettings { tail_limit: 2.0, ..d }, "invalid heading setting tail_limit = 2: must lie in (0, π/2] (rad)"),
        (HeadingSettings { tail_limit: -0.1, ..d }, "invalid heading setting tail_limit = -0.1: must lie in (0, π/2] (rad)"),
        (HeadingSettings { k0: 0.0, ..d }, "invalid heading setting k0 = 0: must be positive and finite (1/s)"),
        (HeadingSettings { k1: -1.0, ..d }, "invalid heading setting k1 = -1: must be finite and ≥ 0"),
        (HeadingSettings { k2: f64::INFINITY, ..d }, "invalid heading setting k2 = inf: must be finite and ≥ 0"),
        (HeadingSettings { alpha: 1.5, ..d }, "invalid heading yaw filter: alpha = 1.5: the filter parameter α of (7.27) must lie in (0, 1]"),
        (
            HeadingSettings { gain: GainLaw::FullState { equilibrium: [0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0] }, ..d },
            "invalid heading setting equilibrium = NaN: every entry of x_e must be finite",
        ),
    ];
    for (s, msg) in cases {
        let e = HeadingAutopilot::new(s).unwrap_err();
        assert_eq!(e.to_string(), msg);
    }
    assert!(matches!(HeadingAutopilot::new(HeadingSettings { alpha: 0.0, ..d }), Err(HeadingError::Filter(_))));
}

#[test]
fn printed_sign_turns_the_tail_against_the_error_and_the_limit_clamps() {
    // yaw 30° right of the reference, no rate: s = k0·e = 5.2 ≫ ε, γ = k1·e + k3 = 5.25
    let mut ap = HeadingAutopilot::new(HeadingSettings::default()).unwrap();
    let c = ap.step(0.0, &yaw(30f64.to_radians()));
    let lim = 15f64.to_radians();
    assert_eq!(c, Commands::tail(-lim));
    let t = *ap.telemetry();
    assert!(t.saturated);
    assert!((t.e - 30f64.to_radians()).abs() < 1e-15);
    assert!((t.s - 10.0 * 30f64.to_radians()).abs() < 1e-14);
    assert!((t.unlimited + (10.0 * 30f64.to_radians() + 0.01)).abs() < 1e-14);
    // the opposite sign commands the other way
    let mut op = HeadingAutopilot::new(HeadingSettings { sign: LawSign::Opposite, ..Default::default() }).unwrap();
    assert_eq!(op.step(0.0, &yaw(30f64.to_radians())), Commands::tail(lim));
    // inside the boundary layer and the limit: u = −(k1|e| + k3)·s/ε, not saturated
    let mut small = HeadingAutopilot::new(HeadingSettings { alpha: 1.0, ..Default::default() }).unwrap();
    let e = 0.01;
    let u = small.step(0.0, &yaw(e)).tail.unwrap();
    let want = -(10.0 * e + 0.01) * (10.0 * e / 1.0);
    assert!((u - want).abs() < 1e-16, "{u} vs {want}");
    assert!(!small.telemetry().saturated);
}

#[test]
fn the_error_is_wrapped_and_the_filter_follows_the_yaw_across_180_degrees() {
    // reference 170°, yaw reading −170°: the error is +20°, not −340°
    let s = HeadingSettings { reference: 170f64.to_radians(), ..Default::default() };
    let mut ap = HeadingAutopilot::new(s).unwrap();
    ap.step(0.0, &yaw(-170f64.to_radians()));
    assert!((ap.telemetry().e - 20f64.to_radians()).abs() < 1e-12, "{}", ap.telemetry().e);
    // a yaw turning steadily through ±180°: the filtered yaw stays within a few degrees of the
    // reading (a filter on the raw reading would swing through 0°)
    let mut ap = HeadingAutopilot::new(HeadingSettings::default()).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..200 {
        let psi = wrap_angle(170f64.to_radians() + 0.01 * k as f64);
        ap.step(0.1 * k as f64, &yaw(psi));
        let f = ap.filtered_yaw().unwrap();
        assert!(f > -PI && f <= PI);
        worst = worst.max(wrap_angle(f - psi).abs());
    }
    // the lag of (7.27) on a ramp of 0.01 rad/sample is (1 − α)/α · 0.01 = 0.0025 rad
    assert!(worst < 0.0026, "worst filter lag {worst} rad");
}

#[test]
fn filter_is_7_27_on_the_yaw_from_steady_state() {
    let mut ap = HeadingAutopilot::new(HeadingSettings::default()).unwrap();
    ap.step(0.0, &yaw(0.2));
    assert_eq!(ap.filtered_yaw(), Some(0.2)); // starts in steady state at the first reading
    ap.step(0.1, &yaw(0.4));
    assert!((ap.filtered_yaw().unwrap() - (0.8 * 0.4 + 0.2 * 0.2)).abs() < 1e-15);
}

#[test]
fn yaw_rate_from_the_gyro_or_from_the_filtered_difference() {
    // gyro (7.4): φ = 0, θ = −0.5, ω3 = 0.1 → ψ̇ = 0.1 / cos 0.5
    let mut r = yaw(0.0);
    r.rates = [0.0, 0.0, 0.1];
    let mut ap = HeadingAutopilot::new(HeadingSettings::default()).unwrap();
    ap.step(0.0, &r);
    assert!((ap.telemetry().e_dot - 0.1 / 0.5f64.cos()).abs() < 1e-15);
    // difference of the filtered yaw (α = 1: of the reading), across the ±180° seam
    let s = HeadingSettings { yaw_rate: YawRateSource::FilteredDifference, alpha: 1.0, ..Default::default() };
    let mut ap = HeadingAutopilot::new(s).unwrap();
    ap.step(0.0, &yaw(179f64.to_radians()));
    assert_eq!(ap.telemetry().e_dot, 0.0);
    ap.step(0.5, &yaw(-179f64.to_radians()));
    assert!((ap.telemetry().e_dot - 2f64.to_radians() / 0.5).abs() < 1e-12, "{}", ap.telemetry().e_dot);
}

#[test]
fn full_state_gain_uses_the_velocity_or_says_it_fell_back() {
    let xe = [0.0, -0.5, 0.0, 0.27, 0.0, 0.02, 0.0, 0.0, 0.0];
    let s = HeadingSettings { gain: GainLaw::FullState { equilibrium: xe }, alpha: 1.0, k2: 1.0, ..Default::default() };
    let mut ap = HeadingAutopilot::new(s).unwrap();
    let mut r = yaw(0.3);
    r.velocity = Some([0.27 + 0.4, 0.0, 0.02]);
    ap.step(0.0, &r);
    // ‖(e, Δv1)‖ = ‖(0.3, 0.4)‖ = 0.5
    assert!((ap.telemetry().gamma - (10.0 * 0.5 + 0.01)).abs() < 1e-14, "{}", ap.telemetry().gamma);
    assert!(!ap.telemetry().velocity_missing);
    ap.reset();
    ap.step(0.0, &yaw(0.3));
    assert!((ap.telemetry().gamma - (10.0 * 0.3 + 0.01)).abs() < 1e-14);
    assert!(ap.telemetry().velocity_missing);
}

#[test]
fn non_finite_readings_hold_the_last_command() {
    let mut ap = HeadingAutopilot::new(HeadingSettings::default()).unwrap();
    let c0 = ap.step(0.0, &yaw(0.05));
    let c1 = ap.step(0.1, &yaw(f64::NAN));
    assert_eq!(c0, c1);
    assert!(ap.telemetry().rejected);
    let mut r = yaw(0.05);
    r.rates[2] = f64::INFINITY;
    assert_eq!(ap.step(0.2, &r), c0);
    assert_eq!(ap.step(f64::NAN, &yaw(0.05)), c0);
    assert!(!ap.step(0.3, &yaw(0.05)).tail.unwrap().is_nan());
    assert!(!ap.telemetry().rejected);
}
