//! The regime report of a heading run (issue 12, item 6): synthetic yaw-error series with known
//! answers, sampled at 10 Hz like Grace (§7.4), and bad inputs.

use glidefish::heading::regime::{classify, Divergence, Regime, RegimeError, RegimeReport, RegimeSettings, MIN_SAMPLES};

const DT: f64 = 0.1;

fn deg(x: f64) -> f64 {
    x.to_radians()
}

/// Samples 0, DT, … up to `duration`.
fn times(duration: f64) -> Vec<f64> {
    (0..=(duration / DT).round() as usize).map(|i| i as f64 * DT).collect()
}

/// A tail command that never saturates (limit 15°).
const LIMIT: f64 = 0.2617993877991494; // 15°

fn quiet_tail(n: usize) -> Vec<f64> {
    vec![0.1 * LIMIT; n]
}

fn run(duration: f64, f: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>, RegimeReport) {
    let t = times(duration);
    let e: Vec<f64> = t.iter().map(|&t| f(t)).collect();
    let r = classify(&t, &e, &quiet_tail(t.len()), LIMIT, &RegimeSettings::default()).unwrap();
    (t, e, r)
}

#[test]
fn a_damped_exponential_converges_at_the_analytic_entry_into_the_band() {
    // 30° e^{−t/3}: |e| = 2° at t = 3 ln 15
    let (_, e, r) = run(60.0, |t| deg(30.0) * (-t / 3.0).exp());
    let Regime::Converged { settling_time, steady_error } = r.regime else { panic!("{r:?}") };
    let want = 3.0 * 15f64.ln();
    assert!((settling_time - want).abs() <= DT, "settling {settling_time} s vs analytic {want} s");
    // the window is t ∈ [30, 60]: its time average, analytically 30°·3/30·(e^{−10} − e^{−20})
    let mean = deg(30.0) * 3.0 / 30.0 * ((-10f64).exp() - (-20f64).exp());
    assert!((steady_error - mean).abs() < 1e-3 * mean, "{steady_error} vs {mean}");
    assert_eq!(r.final_error, e[e.len() - 1]);
    assert_eq!(r.peak_error, deg(30.0));
    assert_eq!(r.overshoot, Some(0.0));
    assert_eq!(r.saturated_share, 0.0);
    eprintln!("damped exponential: settling {settling_time:.4} s (analytic {want:.4} s)");
}

#[test]
fn a_decaying_oscillation_converges_and_is_not_a_limit_cycle() {
    // 30° e^{−t/8} cos(2πt/5): it oscillates through the window, but dies away
    let (_, _, r) = run(60.0, |t| deg(30.0) * (-t / 8.0).exp() * (std::f64::consts::TAU * t / 5.0).cos());
    assert!(matches!(r.regime, Regime::Converged { .. }), "{r:?}");
    // it swings past the reference: the overshoot is the first trough, where
    // tan(ωt) = −1/(8ω), ω = 2π/5 (to within the sampling: the overshoot is a sample)
    let w = std::f64::consts::TAU / 5.0;
    let t1 = (std::f64::consts::PI - (1.0 / (8.0 * w)).atan()) / w;
    let first_trough = -deg(30.0) * (-t1 / 8.0).exp() * (w * t1).cos();
    assert!((r.overshoot.unwrap() - first_trough).abs() < 1e-3 * first_trough, "{r:?} vs {first_trough}");
}

#[test]
fn a_converged_run_with_sensor_noise_is_still_converged() {
    // ±0.3° of deterministic pseudo-random noise on the exponential: no sustained oscillation
    let mut state = 12345u64;
    let mut noise = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * deg(0.3)
    };
    let t = times(60.0);
    let e: Vec<f64> = t.iter().map(|&t| deg(30.0) * (-t / 3.0).exp() + noise()).collect();
    let r = classify(&t, &e, &quiet_tail(t.len()), LIMIT, &RegimeSettings::default()).unwrap();
    let Regime::Converged { settling_time, steady_error } = r.regime else { panic!("{r:?}") };
    assert!((settling_time - 3.0 * 15f64.ln()).abs() < 0.5, "{settling_time}");
    assert!(steady_error.abs() < deg(0.1), "{steady_error}");
}

#[test]
fn a_sinusoid_plus_decay_is_a_limit_cycle_with_its_amplitude_and_period() {
    // 3° + 8° sin(2πt/6.3) + 30° e^{−t/5}: period 6.3 s (not a multiple of the 0.1 s sample)
    let (a, p, c) = (deg(8.0), 6.3, deg(3.0));
    let (_, _, r) = run(120.0, |t| c + a * (std::f64::consts::TAU * t / p).sin() + deg(30.0) * (-t / 5.0).exp());
    let Regime::LimitCycle { amplitude, period, mean, cycles } = r.regime else { panic!("{r:?}") };
    assert!((amplitude - a).abs() <= 0.01 * a, "amplitude {} vs {}", amplitude.to_degrees(), a.to_degrees());
    assert!((period - p).abs() <= 0.01 * p, "period {period} vs {p}");
    assert!((mean - c).abs() <= 0.01 * a, "mean {} vs {}", mean.to_degrees(), c.to_degrees());
    assert_eq!(cycles, 4, "30 s of a 6.3 s cycle");
    eprintln!(
        "limit cycle: amplitude {:.5}° (8°), period {:.5} s (6.3 s), mean {:.5}° (3°), rel errors {:.1e}, {:.1e}",
        amplitude.to_degrees(),
        period,
        mean.to_degrees(),
        (amplitude - a).abs() / a,
        (period - p).abs() / p
    );
}

#[test]
fn a_noisy_relay_oscillation_is_a_limit_cycle() {
    // a relay loop's yaw: a triangle wave of 5° amplitude and 8 s period about −1°, with ±0.2°
    // of pseudo-random noise; the hysteresis keeps the noise from counting as crossings
    let mut state = 777u64;
    let mut noise = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * deg(0.2)
    };
    let tri = |t: f64| {
        let p = (t / 8.0).rem_euclid(1.0);
        deg(5.0) * if p < 0.5 { 4.0 * p - 1.0 } else { 3.0 - 4.0 * p }
    };
    let t = times(120.0);
    let e: Vec<f64> = t.iter().map(|&t| deg(-1.0) + tri(t) + noise()).collect();
    let settings = RegimeSettings::default(); // hysteresis 0.25°
    let r = classify(&t, &e, &quiet_tail(t.len()), LIMIT, &settings).unwrap();
    let Regime::LimitCycle { amplitude, period, mean, .. } = r.regime else { panic!("{r:?}") };
    assert!((period - 8.0).abs() < 0.01 * 8.0, "{period}");
    assert!((amplitude - deg(5.0)).abs() < deg(0.25), "{}", amplitude.to_degrees());
    assert!((mean - deg(-1.0)).abs() < deg(0.1), "{}", mean.to_degrees());
    // without the hysteresis the noise makes extra crossings near the mean: no consistent period
    let r = classify(&t, &e, &quiet_tail(t.len()), LIMIT, &RegimeSettings { hysteresis: 0.0, ..settings }).unwrap();
    assert!(!matches!(r.regime, Regime::LimitCycle { .. }), "{r:?}");
}

#[test]
fn a_sustained_oscillation_inside_the_band_is_a_limit_cycle() {
    // 1° sin(2πt/4): |e| ≤ band throughout, but it does not die out
    let (_, _, r) = run(60.0, |t| deg(1.0) * (std::f64::consts::TAU * t / 4.0).sin());
    let Regime::LimitCycle { amplitude, period, .. } = r.regime else { panic!("{r:?}") };
    assert!((amplitude - deg(1.0)).abs() < 1e-3 * deg(1.0), "{amplitude}");
    assert!((period - 4.0).abs() < 1e-3 * 4.0, "{period}");
    // below min_amplitude (0.5°) it is no oscillation: converged
    for a in [0.4, 0.05] {
        let (_, _, r) = run(60.0, |t| deg(a) * (std::f64::consts::TAU * t / 4.0).sin());
        assert!(matches!(r.regime, Regime::Converged { settling_time: 0.0, .. }), "{a}°: {r:?}");
    }
}

#[test]
fn a_ramp_diverges_when_it_turns_away() {
    // 30° + 2°/s·t reaches 180° at t = 75 s
    let (_, _, r) = run(120.0, |t| deg(30.0) + deg(2.0) * t);
    let Regime::Diverged { at, error, cause } = r.regime else { panic!("{r:?}") };
    assert_eq!(cause, Divergence::TurnedAway);
    assert!((at - 75.0).abs() <= DT, "{at}");
    assert_eq!(error, std::f64::consts::PI);
    assert_eq!(r.peak_error, r.final_error);
}

#[test]
fn a_yaw_turning_away_diverges_at_the_analytic_time() {
    // −30° e^{t/10} reaches −180° at t = 10 ln 6
    let (_, _, r) = run(60.0, |t| -deg(30.0) * (t / 10.0).exp());
    let Regime::Diverged { at, error, cause } = r.regime else { panic!("{r:?}") };
    let want = 10.0 * 6f64.ln();
    assert_eq!(cause, Divergence::TurnedAway);
    assert!((at - want).abs() <= DT, "{at} vs {want}");
    assert_eq!(error, -std::f64::consts::PI);
    eprintln!("turning away: diverged at {at:.4} s (analytic {want:.4} s)");
}

#[test]
fn a_growing_oscillation_below_the_turn_away_limit_diverges() {
    // 2° e^{t/30} sin(2πt/5) over 60 s: at most 15°, but larger at the end than ever before
    let (t, e, r) = run(60.0, |t| deg(2.0) * (t / 30.0).exp() * (std::f64::consts::TAU * t / 5.0).sin());
    let Regime::Diverged { at, error, cause } = r.regime else { panic!("{r:?}") };
    assert_eq!(cause, Divergence::Growing);
    // the threshold: twice the largest |e| before the window (t < 30 s)
    let before = t.iter().zip(&e).filter(|(&t, _)| t < 30.0 - 1e-9).fold(0.0f64, |m, (_, x)| m.max(x.abs()));
    assert!((error.abs() - 2.0 * before).abs() < 1e-12, "{error} vs 2·{before}");
    // |e| stays below the envelope 2° e^{t/30}, which passes that threshold at
    // t = 30 ln(2·before/2°); |e| follows within one period (5 s)
    let envelope = 30.0 * (2.0 * before / deg(2.0)).ln();
    assert!(envelope > 30.0);
    assert!(at >= envelope - 1e-9 && at <= envelope + 5.0, "{at} vs envelope {envelope}");
}

#[test]
fn a_slow_decay_that_misses_the_band_is_not_settled() {
    // 30° e^{−t/100}: 16.5° after 60 s
    let (_, e, r) = run(60.0, |t| deg(30.0) * (-t / 100.0).exp());
    let Regime::NotSettled { error, spread } = r.regime else { panic!("{r:?}") };
    assert_eq!(error, e[e.len() - 1]);
    let want = deg(30.0) * ((-0.3f64).exp() - (-0.6f64).exp());
    assert!((spread - want).abs() < 1e-12, "{spread} vs {want}");
    // slower still (τ = 1000 s): the window is within ±2° of its mean, but it drifts 0.85°
    let (_, _, r) = run(60.0, |t| deg(30.0) * (-t / 1000.0).exp());
    assert!(matches!(r.regime, Regime::NotSettled { .. }), "{r:?}");
}

#[test]
fn an_error_that_settles_off_the_reference_is_a_steady_offset() {
    // 10° + 20° e^{−t/3}: settles at 10°; within 10° ± 2° from t = 3 ln 10
    let (_, _, r) = run(60.0, |t| deg(10.0) + deg(20.0) * (-t / 3.0).exp());
    let Regime::SteadyOffset { settling_time, steady_error } = r.regime else { panic!("{r:?}") };
    let want = 3.0 * 10f64.ln();
    assert!((settling_time - want).abs() <= DT, "{settling_time} vs {want}");
    let mean = deg(10.0) + deg(20.0) * 3.0 / 30.0 * ((-10f64).exp() - (-20f64).exp());
    assert!((steady_error - mean).abs() < 1e-9, "{steady_error} vs {mean}");
}

#[test]
fn the_saturated_share_of_a_relay_tail_command_is_exact() {
    // a relay: 13 ticks at ±limit (the sign alternating every 20 ticks), 7 ticks at 0.4·limit
    let t = times(60.0);
    let n = t.len();
    let e: Vec<f64> = t.iter().map(|&t| deg(30.0) * (-t / 3.0).exp()).collect();
    let u: Vec<f64> = (0..n).map(|i| if i % 20 < 13 { LIMIT * if (i / 20) % 2 == 0 { 1.0 } else { -1.0 } } else { 0.4 * LIMIT }).collect();
    let want = (0..n).filter(|i| i % 20 < 13).count();
    assert_eq!(want, 30 * 13 + 1);
    let r = classify(&t, &e, &u, LIMIT, &RegimeSettings::default()).unwrap();
    assert_eq!(r.saturated_share, want as f64 / n as f64);
    // a command a rounding error below the limit, or beyond it, is saturated; 0.1 % below is not
    let mut u2 = u.clone();
    u2[0] = LIMIT * (1.0 - 1e-9);
    u2[20] = -1.5 * LIMIT;
    u2[40] = LIMIT * (1.0 - 1e-3);
    let r = classify(&t, &e, &u2, LIMIT, &RegimeSettings::default()).unwrap();
    assert_eq!(r.saturated_share, (want - 1) as f64 / n as f64);
    // all the time at the limit
    let r = classify(&t, &e, &vec![-LIMIT; n], LIMIT, &RegimeSettings::default()).unwrap();
    assert_eq!(r.saturated_share, 1.0);
}

#[test]
fn the_report_serializes_with_unit_suffixed_keys_and_a_regime_tag() {
    let (_, _, r) = run(60.0, |t| deg(30.0) * (-t / 3.0).exp());
    let v = serde_json::to_value(r).unwrap();
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["final_error_deg", "overshoot_deg", "peak_error_deg", "regime", "saturated_share", "settling_time_s", "steady_error_deg"]);
    assert_eq!(v["regime"], "converged");
    let (_, _, r) = run(120.0, |t| deg(8.0) * (t * 1.0).sin());
    let v = serde_json::to_value(r).unwrap();
    assert_eq!(v["regime"], "limit_cycle");
    for k in ["amplitude_deg", "period_s", "mean_deg", "cycles"] {
        assert!(v.get(k).is_some(), "{k} in {v}");
    }
    let (_, _, r) = run(60.0, |t| -deg(30.0) * (t / 10.0).exp());
    let v = serde_json::to_value(r).unwrap();
    assert_eq!((v["regime"].as_str(), v["cause"].as_str()), (Some("diverged"), Some("turned_away")));
    assert!(v.get("at_s").is_some() && v.get("error_deg").is_some(), "{v}");
    let (_, _, r) = run(60.0, |t| deg(30.0) * (-t / 100.0).exp());
    assert_eq!(serde_json::to_value(r).unwrap()["regime"], "not_settled");
    assert_eq!(r.regime.name(), "not_settled");
    let s = serde_json::to_value(RegimeSettings::default()).unwrap();
    // angles in degrees (docs/output-conventions.md); 1e-12: the rad → deg round trip
    assert!((s["band_deg"].as_f64().unwrap() - 2.0).abs() < 1e-12, "{s}");
    assert_eq!(s["window_s"], 30.0);
}

#[test]
fn bad_inputs_are_typed_errors() {
    let t = times(60.0);
    let n = t.len();
    let e = vec![0.1; n];
    let u = vec![0.0; n];
    let s = RegimeSettings::default();
    assert_eq!(classify(&t, &e[..n - 1], &u, LIMIT, &s), Err(RegimeError::LengthMismatch { series: "error", len: n - 1, expected: n }));
    assert_eq!(classify(&t, &e, &u[..3], LIMIT, &s), Err(RegimeError::LengthMismatch { series: "tail_command", len: 3, expected: n }));
    assert_eq!(classify(&t[..5], &e[..5], &u[..5], LIMIT, &s), Err(RegimeError::TooFewSamples { samples: 5, needed: MIN_SAMPLES }));
    assert_eq!(classify(&[], &[], &[], LIMIT, &s), Err(RegimeError::TooFewSamples { samples: 0, needed: MIN_SAMPLES }));
    let mut bad = e.clone();
    bad[7] = f64::NAN;
    assert!(matches!(classify(&t, &bad, &u, LIMIT, &s), Err(RegimeError::NonFinite { series: "error", index: 7, .. })));
    let mut bad = u.clone();
    bad[9] = f64::INFINITY;
    assert_eq!(classify(&t, &e, &bad, LIMIT, &s), Err(RegimeError::NonFinite { series: "tail_command", index: 9, value: f64::INFINITY }));
    let mut bad = t.clone();
    bad[4] = bad[3];
    assert_eq!(classify(&bad, &e, &u, LIMIT, &s), Err(RegimeError::NotIncreasing { index: 4, prev: t[3], t: t[3] }));
    let msg = classify(&bad, &e, &u, LIMIT, &s).unwrap_err().to_string();
    assert!(msg.contains("t[4]") && msg.contains("t[3]"), "{msg}");
    let mut huge = t.clone();
    huge[0] = -1e308;
    huge[n - 1] = 1e308;
    assert_eq!(classify(&huge, &e, &u, LIMIT, &s), Err(RegimeError::SpanOverflow { first: -1e308, last: 1e308 }));
    for limit in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert!(matches!(classify(&t, &e, &u, limit, &s), Err(RegimeError::InvalidTailLimit { .. })), "{limit}");
    }
    let short = times(20.0);
    let m = short.len();
    assert_eq!(classify(&short, &e[..m], &u[..m], LIMIT, &s), Err(RegimeError::RunShorterThanWindow { duration: 20.0, window: 30.0 }));
    let thin = RegimeSettings { window: 0.5, ..s };
    assert!(matches!(classify(&t, &e, &u, LIMIT, &thin), Err(RegimeError::TooFewInWindow { samples: 6, needed: MIN_SAMPLES, .. })));
    for (name, bad) in [
        ("band", RegimeSettings { band: -1.0, ..s }),
        ("window", RegimeSettings { window: f64::NAN, ..s }),
        ("turn_away", RegimeSettings { turn_away: 0.01, ..s }),
        ("growth_factor", RegimeSettings { growth_factor: 1.0, ..s }),
        ("min_cycles", RegimeSettings { min_cycles: 1, ..s }),
        ("min_amplitude", RegimeSettings { min_amplitude: 0.0, ..s }),
        ("hysteresis", RegimeSettings { hysteresis: -1e-3, ..s }),
        ("period_tolerance", RegimeSettings { period_tolerance: 1.0, ..s }),
        ("amplitude_tolerance", RegimeSettings { amplitude_tolerance: 0.0, ..s }),
        ("drift_tolerance", RegimeSettings { drift_tolerance: f64::INFINITY, ..s }),
        ("saturation_tolerance", RegimeSettings { saturation_tolerance: 1.0, ..s }),
    ] {
        match classify(&t, &e, &u, LIMIT, &bad) {
            Err(RegimeError::InvalidSetting { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{name}: {other:?}"),
        }
    }
}
