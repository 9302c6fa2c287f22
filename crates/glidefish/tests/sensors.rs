//! The sensor models of the closed loop (issue 12, item 3): ideal readings, noise moments,
//! bias, quantisation, sample rates and holding, seeds and channel independence, the yaw
//! wrap, validation, and the scenario's `[sensors]` table.

use std::f64::consts::PI;

use glidefish::frames::{euler_from_rotation, quaternion_from_euler, rotation_from_quaternion};
use glidefish::sim::scenario::{parse, parse_str, ScenarioError};
use glidefish::sim::sensors::{Instrument, Parameter, Sensor, SensorBank, SensorError, SensorSuite};

const DEG: f64 = PI / 180.0;

/// A 13-state with these Euler angles and made-up position, velocity and rates.
fn state(phi: f64, theta: f64, psi: f64, s: f64) -> [f64; 13] {
    let q = quaternion_from_euler(phi, theta, psi);
    [1.0 + s, -2.0 * s, 3.0 + 0.5 * s, q[0], q[1], q[2], q[3], 0.3 - 0.01 * s, 0.02 * s, 0.05, 0.1 * s, -0.03, 0.07 + 0.002 * s]
}

fn truth_attitude(x: &[f64; 13]) -> [f64; 3] {
    let (p, t, s) = euler_from_rotation(&rotation_from_quaternion([x[3], x[4], x[5], x[6]]));
    [p, t, s]
}

/// A suite with every instrument ideal except `attitude`, `rates` and `depth` as given.
fn suite(attitude: Sensor, rates: Sensor, depth: Sensor) -> SensorSuite {
    SensorSuite { attitude, rates, depth, ..SensorSuite::ideal() }
}

fn noisy(rate: f64, noise_sd: f64, bias: f64) -> Sensor {
    Sensor { rate_hz: Some(rate), noise_sd, bias, quantum: 0.0 }
}

/// `n` samples of the 7 channels (roll, pitch, yaw, ω1..ω3, depth) at 10 Hz from a fixed state.
fn record(suite: &SensorSuite, seed: u64, x: &[f64; 13], n: usize) -> Vec<[f64; 7]> {
    let mut bank = SensorBank::new(suite, seed).unwrap();
    (0..n)
        .map(|_| {
            let t = bank.next_time();
            bank.sample_due(t, x);
            let r = bank.readings();
            [r.attitude[0], r.attitude[1], r.attitude[2], r.rates[0], r.rates[1], r.rates[2], r.depth]
        })
        .collect()
}

fn mean_sd(xs: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = xs.clone().count() as f64;
    let m = xs.clone().sum::<f64>() / n;
    let v = xs.map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

#[test]
fn the_ideal_suite_returns_the_truth_exactly_at_every_tick() {
    let mut bank = SensorBank::new(&SensorSuite::ideal(), 42).unwrap();
    // nothing has its own rate: no own instants
    assert_eq!(bank.next_time(), f64::INFINITY);
    for k in 0..50 {
        let s = k as f64 * 0.37;
        let x = state(0.3 * (s).sin(), -0.4 + 0.01 * s, 2.5 * (0.7 * s).cos(), s);
        let t = 0.05 * k as f64;
        bank.sample_tick(t, &x);
        let r = bank.readings();
        assert_eq!(r.attitude, truth_attitude(&x), "tick {k}");
        assert_eq!(r.rates, [x[10], x[11], x[12]]);
        assert_eq!(r.depth, x[2]);
        assert_eq!(r.velocity, Some([x[7], x[8], x[9]]));
        assert_eq!(r.position, Some([x[0], x[1]]));
        // sample_due between ticks changes nothing for sensors read at ticks
        let y = state(0.1, 0.1, 0.1, s + 1.0);
        bank.sample_due(t + 0.01, &y);
        assert_eq!(bank.readings(), r);
    }
    assert_eq!(bank.sample_count(Instrument::Depth), Some(50));
}

#[test]
fn noise_and_bias_have_the_specified_moments() {
    // n = 20000 samples per channel. Standard errors: of the mean σ/√n, of the sample sd
    // σ/√(2n) (Gaussian noise); tested at 4 standard errors (two-sided p ≈ 6e-5 each).
    let n = 20_000;
    let (sa, ba) = (0.5 * DEG, 0.2 * DEG);
    let (sr, br) = (0.1 * DEG, -0.05 * DEG);
    let (sd, bd) = (0.005, 0.01);
    let s = suite(noisy(10.0, sa, ba), noisy(10.0, sr, br), noisy(10.0, sd, bd));
    let x = state(5.0 * DEG, -30.0 * DEG, 30.0 * DEG, 0.5);
    let rows = record(&s, 7, &x, n);
    let truth = truth_attitude(&x);
    let want = [(truth[0], sa, ba), (truth[1], sa, ba), (truth[2], sa, ba), (x[10], sr, br), (x[11], sr, br), (x[12], sr, br), (x[2], sd, bd)];
    for (c, &(t, sigma, bias)) in want.iter().enumerate() {
        let (m, sdev) = mean_sd(rows.iter().map(|r| r[c]));
        let se_mean = sigma / (n as f64).sqrt();
        let se_sd = sigma / (2.0 * n as f64).sqrt();
        assert!((m - t - bias).abs() < 4.0 * se_mean, "channel {c}: mean error {:e}, bias {bias:e}, se {se_mean:e}", m - t);
        assert!((sdev - sigma).abs() < 4.0 * se_sd, "channel {c}: sd {sdev:e}, want {sigma:e} (se {se_sd:e})");
        eprintln!("channel {c}: (mean − truth − bias)/se = {:+.2}, (sd − σ)/se = {:+.2}", (m - t - bias) / se_mean, (sdev - sigma) / se_sd);
    }
}

#[test]
fn readings_are_quantised_to_the_step() {
    let q = 0.1 * DEG;
    // without noise: exactly quantum·round(x/quantum), within half a step of the truth
    let s = suite(Sensor { rate_hz: Some(10.0), noise_sd: 0.0, bias: 0.0, quantum: q }, Sensor::ideal(), Sensor { quantum: 0.002, ..Sensor::ideal() });
    let mut bank = SensorBank::new(&s, 1).unwrap();
    for k in 0..200 {
        let x = state(0.013 * k as f64, -0.2 + 0.0017 * k as f64, -3.0 + 0.031 * k as f64, 0.1 * k as f64);
        let t = bank.next_time();
        bank.sample_tick(t, &x);
        let r = bank.readings();
        let truth = truth_attitude(&x);
        for i in 0..3 {
            assert_eq!(r.attitude[i], q * (truth[i] / q).round(), "sample {k} channel {i}");
            assert!((r.attitude[i] - truth[i]).abs() <= 0.5 * q * (1.0 + 1e-12));
        }
        assert_eq!(r.depth, 0.002 * (x[2] / 0.002).round());
    }
    // with noise and bias every reading is still on the grid
    let s = suite(Sensor { rate_hz: Some(10.0), noise_sd: 0.5 * DEG, bias: 0.3 * DEG, quantum: q }, Sensor::ideal(), Sensor::ideal());
    let x = state(0.1, 0.2, 0.3, 0.0);
    for row in record(&s, 3, &x, 2000) {
        for &y in &row[..3] {
            let n = y / q;
            assert!((n - n.round()).abs() < 1e-9, "{y} is not a multiple of {q}");
        }
    }
}

#[test]
fn a_10_hz_sensor_samples_101_times_in_10_s_and_holds_between() {
    let mut bank = SensorBank::new(&SensorSuite::grace(), 5).unwrap();
    assert_eq!(bank.next_time(), 0.0);
    let mut k = 0u64;
    loop {
        let t = bank.next_time();
        if t > 10.0 {
            break;
        }
        // the instants are k/10 exactly
        assert_eq!(t, k as f64 / 10.0);
        let x = state(0.0, -0.5, 0.0, t);
        bank.sample_due(t, &x);
        let held = bank.readings();
        assert_eq!(bank.last_sample_time(Instrument::Depth), Some(t));
        // between instants (a controller tick at 40 Hz, say) the readings are held even
        // though the state moves
        for j in 1..4 {
            let tj = t + 0.025 * j as f64;
            if tj < t + 0.1 - 1e-9 {
                bank.sample_tick(tj, &state(0.3, 0.3, 0.3, tj + 100.0));
                assert_eq!(bank.readings(), held, "held at {tj}");
            }
        }
        k += 1;
    }
    for i in [Instrument::Attitude, Instrument::Rates, Instrument::Depth] {
        assert_eq!(bank.sample_count(i), Some(101), "{i}");
    }
    assert_eq!(bank.sample_count(Instrument::Velocity), None);
    assert_eq!(bank.last_sample_time(Instrument::Attitude), Some(10.0));
    assert_eq!(bank.next_time(), 101.0 / 10.0);
    // a call within the tolerance 1e-9·max(1, t) of an instant samples it
    bank.sample_due(10.1 - 5e-9, &state(0.0, 0.0, 0.0, 0.0));
    assert_eq!(bank.sample_count(Instrument::Depth), Some(102));
    bank.sample_due(10.2 - 5e-8, &state(0.0, 0.0, 0.0, 0.0));
    assert_eq!(bank.sample_count(Instrument::Depth), Some(102));
}

#[test]
fn a_sensor_without_a_rate_samples_only_at_ticks() {
    // attitude at 10 Hz, depth at every controller tick
    let s = suite(noisy(10.0, 0.0, 0.0), Sensor::ideal(), Sensor::ideal());
    let mut bank = SensorBank::new(&s, 0).unwrap();
    bank.sample_tick(0.0, &state(0.0, 0.0, 0.0, 0.0));
    assert_eq!(bank.readings().depth, 3.0);
    // an own-rate instant is not a tick: the depth is held
    bank.sample_due(0.1, &state(0.0, 0.0, 0.0, 2.0));
    assert_eq!(bank.readings().depth, 3.0);
    assert_eq!(bank.sample_count(Instrument::Attitude), Some(2));
    // a tick between own-rate instants samples the depth, not the attitude
    bank.sample_tick(0.15, &state(0.2, 0.0, 0.0, 4.0));
    let r = bank.readings();
    assert_eq!(r.depth, 5.0);
    assert_eq!(r.attitude[0], 0.0);
    assert_eq!((bank.sample_count(Instrument::Depth), bank.sample_count(Instrument::Attitude)), (Some(2), Some(2)));
    // the first call samples every sensor, whichever call it is
    let mut bank = SensorBank::new(&s, 0).unwrap();
    bank.sample_due(0.0, &state(0.0, 0.0, 0.0, 2.0));
    assert_eq!(bank.readings().depth, 4.0);
    assert_eq!(bank.sample_count(Instrument::Depth), Some(1));
}

#[test]
fn the_same_seed_gives_the_same_readings_and_channels_are_independent() {
    let n = 20_000;
    let s = suite(noisy(10.0, 0.5 * DEG, 0.0), noisy(10.0, 0.1 * DEG, 0.0), noisy(10.0, 0.005, 0.0));
    let x = state(0.0, -0.3, 1.0, 0.0);
    let a = record(&s, 11, &x, n);
    assert_eq!(a, record(&s, 11, &x, n));
    let b = record(&s, 12, &x, n);
    assert_ne!(a[0], b[0]);
    // correlations: for independent channels the sample correlation has standard error
    // 1/√n ≈ 0.0071; tested below 4/√n
    let bound = 4.0 / (n as f64).sqrt();
    let corr = |u: &[f64], v: &[f64]| {
        let (mu, su) = mean_sd(u.iter().copied());
        let (mv, sv) = mean_sd(v.iter().copied());
        u.iter().zip(v).map(|(p, q)| (p - mu) * (q - mv)).sum::<f64>() / ((n as f64 - 1.0) * su * sv)
    };
    let col = |rows: &[[f64; 7]], c: usize| rows.iter().map(|r| r[c]).collect::<Vec<_>>();
    let mut worst = 0.0f64;
    for c in 0..7 {
        for d in 0..c {
            let r = corr(&col(&a, c), &col(&a, d));
            assert!(r.abs() < bound, "channels {c} and {d}: correlation {r}");
            worst = worst.max(r.abs());
        }
        // the same channel under another seed, and at the next sample (whiteness)
        let r = corr(&col(&a, c), &col(&b, c));
        assert!(r.abs() < bound, "channel {c}, seeds 11 and 12: correlation {r}");
        let u = col(&a, c);
        let r = corr(&u[1..], &u[..n - 1]);
        assert!(r.abs() < bound * (n as f64 / (n as f64 - 1.0)).sqrt() * 1.001, "channel {c}, lag 1: correlation {r}");
    }
    eprintln!("largest cross-channel correlation {worst:.4} (bound {bound:.4})");
}

#[test]
fn yaw_readings_wrap_into_minus_pi_to_pi() {
    let s = suite(noisy(10.0, 0.0, 0.5 * DEG), Sensor::ideal(), Sensor::ideal());
    let mut bank = SensorBank::new(&s, 0).unwrap();
    bank.sample_tick(0.0, &state(0.0, 0.0, 179.8 * DEG, 0.0));
    let y = bank.readings().yaw();
    assert!((y - (-179.7 * DEG)).abs() < 1e-9, "{}", y / DEG);
    let s = suite(noisy(10.0, 0.0, -0.5 * DEG), Sensor::ideal(), Sensor::ideal());
    let mut bank = SensorBank::new(&s, 0).unwrap();
    bank.sample_tick(0.0, &state(0.0, 0.0, -179.8 * DEG, 0.0));
    let y = bank.readings().yaw();
    assert!((y - 179.7 * DEG).abs() < 1e-9, "{}", y / DEG);
    // noisy and quantised readings about ψ = 180°: all in (−π, π], on both sides
    let s = suite(Sensor { rate_hz: Some(10.0), noise_sd: 2.0 * DEG, bias: 0.0, quantum: 0.1 * DEG }, Sensor::ideal(), Sensor::ideal());
    let rows = record(&s, 9, &state(0.0, 0.0, PI, 0.0), 2000);
    assert!(rows.iter().all(|r| r[2] > -PI && r[2] <= PI));
    assert!(rows.iter().any(|r| r[2] > 0.0) && rows.iter().any(|r| r[2] < 0.0));
}

#[test]
fn grace_samples_at_10_hz_with_small_errors() {
    let g = SensorSuite::grace();
    g.validate().unwrap();
    for i in [Instrument::Attitude, Instrument::Rates, Instrument::Depth] {
        assert_eq!(g.get(i).unwrap().rate_hz, Some(10.0), "{i}: §7.4 samples every 100 ms");
    }
    assert!(g.velocity.is_none() && g.position.is_none());
    assert_eq!(g.attitude.quantum, 0.1 * DEG);
    SensorSuite::ideal().validate().unwrap();
}

#[test]
fn validation_names_the_field_the_value_and_the_limit() {
    let cases: [(SensorSuite, &str); 7] = [
        (SensorSuite { attitude: Sensor { noise_sd: -0.01, ..Sensor::ideal() }, ..SensorSuite::ideal() }, "attitude.noise_sd"),
        (SensorSuite { rates: Sensor { rate_hz: Some(0.0), ..Sensor::ideal() }, ..SensorSuite::ideal() }, "rates.rate_hz"),
        (SensorSuite { rates: Sensor { rate_hz: Some(f64::INFINITY), ..Sensor::ideal() }, ..SensorSuite::ideal() }, "rates.rate_hz"),
        (SensorSuite { depth: Sensor { bias: f64::NAN, ..Sensor::ideal() }, ..SensorSuite::ideal() }, "depth.bias"),
        (SensorSuite { attitude: Sensor { quantum: 4.0, ..Sensor::ideal() }, ..SensorSuite::ideal() }, "attitude.quantum"),
        (SensorSuite { velocity: Some(Sensor { noise_sd: 20.0, ..Sensor::ideal() }), ..SensorSuite::ideal() }, "velocity.noise_sd"),
        (SensorSuite { position: Some(Sensor { rate_hz: Some(5000.0), ..Sensor::ideal() }), ..SensorSuite::ideal() }, "position.rate_hz"),
    ];
    for (s, field) in cases {
        let e = s.validate().unwrap_err();
        assert_eq!(e.field(), field);
        let msg = e.to_string();
        assert!(msg.contains(field) && msg.contains("must be"), "{msg}");
        assert_eq!(SensorBank::new(&s, 0).unwrap_err().to_string(), msg);
    }
    let e = SensorSuite { attitude: Sensor { noise_sd: 4.0, ..Sensor::ideal() }, ..SensorSuite::ideal() }.validate().unwrap_err();
    assert_eq!(e.to_string(), "sensor attitude.noise_sd = 4 rad: must be a standard deviation from 0 to 3.14159 rad (180 deg) (half a turn: a larger angle error carries no information)");
    assert!(matches!(e, SensorError::OutOfRange { instrument: Instrument::Attitude, parameter: Parameter::NoiseSd, value, .. } if value == 4.0));
    // an instrument that is not fitted is not checked
    SensorSuite { velocity: None, ..SensorSuite::ideal() }.validate().unwrap();
}

#[test]
fn odd_call_times_never_hang_or_break_the_schedule() {
    let mut bank = SensorBank::new(&SensorSuite::grace(), 1).unwrap();
    let x = state(0.0, 0.0, 0.0, 0.0);
    bank.sample_due(f64::NAN, &x);
    bank.sample_due(f64::INFINITY, &x);
    assert_eq!(bank.sample_count(Instrument::Depth), Some(0));
    bank.sample_due(0.0, &x);
    // a jump over many instants samples once and resumes after it
    bank.sample_due(1234.56, &x);
    assert_eq!(bank.sample_count(Instrument::Depth), Some(2));
    assert_eq!(bank.next_time(), 12346.0 / 10.0);
    bank.sample_due(1e300, &x);
    assert_eq!(bank.sample_count(Instrument::Depth), Some(3));
    // time going backwards samples nothing
    bank.sample_due(1.0, &x);
    assert_eq!(bank.sample_count(Instrument::Depth), Some(3));
    let r = bank.readings();
    assert!(r.attitude.iter().chain(&r.rates).chain([&r.depth]).all(|v| v.is_finite()));
}

// ---------------------------------------------------------------------------------------
// The scenario's [sensors] table

#[test]
fn a_scenario_sensors_table_gives_the_suite_and_the_seed() {
    assert!(parse("duration = \"10s\"\n").unwrap().sensors.is_none());
    let s = parse("[sensors]\n").unwrap().sensors.unwrap();
    assert_eq!((s.suite, s.seed), (SensorSuite::ideal(), 0));
    let text = "[sensors]\npreset = \"grace\"\nseed = 17\nattitude = { noise = \"1 deg\", bias = \"2 deg\" }\n[sensors.rates]\nrate = \"20 Hz\"\nquantum = \"0 deg/s\"\n[sensors.depth]\nrate = \"tick\"\n[sensors.velocity]\nnoise = \"1 cm/s\"\n";
    let s = parse(text).unwrap().sensors.unwrap();
    let g = SensorSuite::grace();
    assert_eq!(s.seed, 17);
    assert_eq!(s.suite.attitude, Sensor { noise_sd: 1.0 * DEG, bias: 2.0 * DEG, ..g.attitude });
    assert_eq!(s.suite.rates, Sensor { rate_hz: Some(20.0), quantum: 0.0, ..g.rates });
    assert_eq!(s.suite.depth, Sensor { rate_hz: None, ..g.depth });
    // an instrument the preset lacks starts from a perfect one read at every tick
    assert_eq!(s.suite.velocity, Some(Sensor { noise_sd: 0.01, ..Sensor::ideal() }));
    assert_eq!(s.suite.position, None);
    // the ideal preset's optional instruments can be removed
    let s = parse("[sensors.position]\nfitted = false\n").unwrap().sensors.unwrap();
    assert_eq!(s.suite, SensorSuite { position: None, ..SensorSuite::ideal() });
    s.bank().unwrap();
}

/// The error of `text`, which must name `field` at `line`, and contain each of `needles`.
fn bad(text: &str, line: usize, field: &str, needles: &[&str]) -> ScenarioError {
    let e = parse_str(text, "run.toml").unwrap_err();
    let msg = e.to_string();
    eprintln!("{msg}");
    assert_eq!((e.line(), e.field()), (Some(line), Some(field)), "{msg}");
    assert!(msg.starts_with(&format!("run.toml:{line}: ")), "{msg}");
    for n in needles {
        assert!(msg.contains(n), "{msg} lacks {n}");
    }
    e
}

#[test]
fn bad_sensor_values_name_the_file_line_field_value_and_limit() {
    let e = bad("vehicle = \"grace\"\n[sensors]\npreset = \"grace\"\n[sensors.attitude]\nnoise = \"-0.5 deg\"\n", 5, "sensors.attitude.noise", &["\"-0.5 deg\"", "from 0 to 3.14159 rad (180 deg)"]);
    assert!(matches!(e, ScenarioError::OutOfRange { .. }));
    let e = bad("[sensors]\nattitude = { rate = \"100 ms\" }\n", 2, "sensors.attitude.rate", &["a frequency needs one of: Hz"]);
    assert!(matches!(e, ScenarioError::Quantity { .. }));
    bad("[sensors]\n\nrates = { rate = \"0 Hz\" }\n", 3, "sensors.rates.rate", &["\"0 Hz\"", "at most 1000 Hz", "\"tick\""]);
    bad("[sensors.depth]\nquantum = \"2 deg\"\n", 2, "sensors.depth.quantum", &["\"2 deg\"", "a length needs one of: m"]);
    bad("[sensors.depth]\nbias = \"-20 km\"\n", 2, "sensors.depth.bias", &["\"-20 km\"", "from -11000 m to 11000 m"]);
    bad("[sensors.rates]\nnoise = \"3000 deg/s\"\n", 2, "sensors.rates.noise", &["2000 deg/s"]);
    bad("[sensors]\npreset = \"alvin\"\n", 2, "sensors.preset", &["\"alvin\"", "\"ideal\"", "\"grace\""]);
    bad("[sensors]\nseed = -3\n", 2, "sensors.seed", &["-3", "from 0 to"]);
    bad("[sensors.attitude]\nfitted = false\n", 2, "sensors.attitude.fitted", &["always fitted"]);
    bad("[sensors.velocity]\nfitted = false\nnoise = \"1 cm/s\"\n", 2, "sensors.velocity.fitted", &["give no rate, noise"]);
    bad("[sensors.attitude]\nrate = \"10 Hz\"\nnoize = \"1 deg\"\n", 3, "sensors.attitude.noize", &["unknown field `noize`"]);
    bad("[sensors]\ncompass = { noise = \"1 deg\" }\n", 2, "sensors.compass", &["unknown field `compass`"]);
}
