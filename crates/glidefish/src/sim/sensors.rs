//! The robot's instruments in the closed loop (issue 12, item 3): what each sensor reads of
//! the true state, with its noise, bias, quantisation and its own sample rate.
//!
//! A [`SensorSuite`] is the specification (plain, validated values in SI units); a
//! [`SensorBank`] is its runtime: a seeded noise stream per channel, the next sample instant
//! of every sensor that has its own rate, and the readings each sensor holds since its last
//! sample (zero-order hold). The closed-loop simulator integrates the plant up to
//! [`SensorBank::next_time`] (or to the next controller tick, whichever comes first), calls
//! [`SensorBank::sample_due`] there (or [`SensorBank::sample_tick`] at a tick), and hands
//! [`SensorBank::readings`] to the flight computer.
//!
//! ```
//! use glidefish::sim::sensors::{SensorBank, SensorSuite};
//! let mut bank = SensorBank::new(&SensorSuite::grace(), 7).unwrap();
//! let mut x = [0.0; 13];
//! x[3] = 1.0; // level, heading north
//! x[2] = 1.5; // 1.5 m deep
//! bank.sample_tick(0.0, &x);
//! assert_eq!(bank.next_time(), 0.1); // Grace's instruments sample at 10 Hz (§7.4)
//! let r = bank.readings();
//! assert!((r.depth - 1.5).abs() < 0.05 && r.velocity.is_none());
//! ```
//!
//! **A reading** of a channel with true value x is (noise n ~ N(0, 1), a new draw per sample)
//!
//! ```text
//! reading = quantise(x + bias + noise_sd·n),   quantise(y) = quantum·round(y/quantum)  (quantum > 0)
//! ```
//!
//! and roll and yaw readings are then wrapped into (−π, π] (they are atan2 angles; pitch, an
//! asin angle in [−π/2, π/2], is not wrapped). The true attitude is the ZYX Euler angles of
//! the state's quaternion (inverse of eq 3.1, [`frames::euler_from_rotation`]); the rates are
//! ω = x[10..13], the depth z = x[2], the velocity (relative to the water) v = x[7..10] and
//! the horizontal position (x, y) = x[0..2].
//!
//! **Reproducibility.** Channel c (0–2 roll, pitch, yaw; 3–5 ω1..ω3; 6 depth; 7–9 v1..v3;
//! 10–11 x, y) draws from its own [`GaussianNoise`] stream seeded with
//! `splitmix64(seed ^ splitmix64(c))`, one draw per sample, so the same seed gives the same
//! readings, and the channels are independent. A channel with `noise_sd = 0` draws nothing.

use std::f64::consts::PI;
use std::fmt;

use glidefish_control::Readings;

use crate::ensemble::splitmix64;
use crate::frames;
use crate::sagittal::noise::GaussianNoise;
use crate::units::format_number;

/// The fastest sample rate a sensor may have (Hz): 1 kHz, faster than any instrument of a
/// glider needs, and every sample instant restarts the closed loop's integrator.
pub const MAX_RATE_HZ: f64 = 1000.0;

/// One instrument channel group's error model and rate (every channel of the group — the
/// three angles of the attitude, the three gyro rates — shares it).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Sensor {
    /// Sample rate (Hz): samples at the instants k/rate_hz, k = 0, 1, 2, …; `None`: sampled
    /// at every controller tick.
    pub rate_hz: Option<f64>,
    /// Standard deviation of the white Gaussian noise, SI (rad, rad/s, m, m/s).
    pub noise_sd: f64,
    /// Constant bias, SI, added before quantisation.
    pub bias: f64,
    /// Quantisation step, SI; 0 = none. reading = quantum·round(x/quantum).
    pub quantum: f64,
}

impl Sensor {
    /// A perfect sensor sampled at every controller tick: the reading is the truth.
    pub const fn ideal() -> Self {
        Sensor { rate_hz: None, noise_sd: 0.0, bias: 0.0, quantum: 0.0 }
    }

    /// Check the values against the limits for `instrument` (see [`Instrument::max_error`]):
    /// `rate_hz` in (0, [`MAX_RATE_HZ`]], `noise_sd` and `quantum` in [0, max], |bias| ≤ max,
    /// all finite. The error names the parameter, the value and what is allowed.
    pub fn validate(&self, instrument: Instrument) -> Result<(), SensorError> {
        let bad = |parameter, value, allowed: String| Err(SensorError::OutOfRange { instrument, parameter, value, allowed });
        if let Some(r) = self.rate_hz {
            if !(r > 0.0 && r <= MAX_RATE_HZ) {
                return bad(Parameter::RateHz, r, format!("a rate greater than 0 Hz and at most {} Hz (or none: sampled at every controller tick)", format_number(MAX_RATE_HZ)));
            }
        }
        let max = instrument.max_error();
        let limit = instrument.limit_text();
        if !(self.noise_sd >= 0.0 && self.noise_sd <= max) {
            return bad(Parameter::NoiseSd, self.noise_sd, format!("a standard deviation from 0 to {limit} ({})", instrument.why_max()));
        }
        if !(self.bias.abs() <= max) {
            return bad(Parameter::Bias, self.bias, format!("a bias from -{limit} to {limit} ({})", instrument.why_max()));
        }
        if !(self.quantum >= 0.0 && self.quantum <= max) {
            return bad(Parameter::Quantum, self.quantum, format!("a step from 0 (none) to {limit} ({})", instrument.why_max()));
        }
        Ok(())
    }
}

/// The instruments of a [`SensorSuite`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Instrument {
    /// Compass/IMU: roll, pitch, yaw (rad).
    Attitude,
    /// Gyro: ω1, ω2, ω3 (rad/s).
    Rates,
    /// Pressure sensor: depth z (m).
    Depth,
    /// Doppler log: body velocity relative to the water (m/s).
    Velocity,
    /// GNSS/navigation: horizontal position (x, y) (m).
    Position,
}

impl Instrument {
    /// Every instrument, in channel order.
    pub const ALL: [Instrument; 5] = [Instrument::Attitude, Instrument::Rates, Instrument::Depth, Instrument::Velocity, Instrument::Position];

    /// The field name in [`SensorSuite`] (and the table name in a scenario's `[sensors]`).
    pub fn name(self) -> &'static str {
        match self {
            Instrument::Attitude => "attitude",
            Instrument::Rates => "rates",
            Instrument::Depth => "depth",
            Instrument::Velocity => "velocity",
            Instrument::Position => "position",
        }
    }

    /// How many channels it has (3, 3, 1, 3, 2).
    pub fn channels(self) -> usize {
        match self {
            Instrument::Attitude | Instrument::Rates | Instrument::Velocity => 3,
            Instrument::Depth => 1,
            Instrument::Position => 2,
        }
    }

    /// Index of its first channel in the noise-stream numbering (0, 3, 6, 7, 10).
    pub fn first_channel(self) -> u64 {
        match self {
            Instrument::Attitude => 0,
            Instrument::Rates => 3,
            Instrument::Depth => 6,
            Instrument::Velocity => 7,
            Instrument::Position => 10,
        }
    }

    /// The SI unit of its readings (and of noise_sd, bias, quantum).
    pub fn unit(self) -> &'static str {
        match self {
            Instrument::Attitude => "rad",
            Instrument::Rates => "rad/s",
            Instrument::Depth | Instrument::Position => "m",
            Instrument::Velocity => "m/s",
        }
    }

    /// The largest noise sd, |bias| and quantum it accepts (SI); a larger value is a units
    /// mistake: π rad (half a turn: an angle error beyond it carries no information),
    /// 2000 °/s (the widest full-scale range of MEMS gyros), 11,000 m (the deepest ocean),
    /// 10 m/s (the largest current accepted, [`super::MAX_CURRENT`]), 10⁴ m.
    pub fn max_error(self) -> f64 {
        match self {
            Instrument::Attitude => PI,
            Instrument::Rates => 2000.0 * PI / 180.0,
            Instrument::Depth => 11_000.0,
            Instrument::Velocity => super::MAX_CURRENT,
            Instrument::Position => 1e4,
        }
    }

    fn why_max(self) -> &'static str {
        match self {
            Instrument::Attitude => "half a turn: a larger angle error carries no information",
            Instrument::Rates => "the widest full-scale range of MEMS gyros",
            Instrument::Depth => "the deepest ocean",
            Instrument::Velocity => "the largest current a simulation accepts",
            Instrument::Position => "10 km, beyond any navigation error of a glider",
        }
    }

    fn limit_text(self) -> String {
        match self {
            Instrument::Attitude => "3.14159 rad (180 deg)".to_string(),
            Instrument::Rates => "34.9066 rad/s (2000 deg/s)".to_string(),
            i => format!("{} {}", format_number(i.max_error()), i.unit()),
        }
    }
}

impl fmt::Display for Instrument {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The parameters of a [`Sensor`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    RateHz,
    NoiseSd,
    Bias,
    Quantum,
}

impl Parameter {
    /// The field name in [`Sensor`].
    pub fn name(self) -> &'static str {
        match self {
            Parameter::RateHz => "rate_hz",
            Parameter::NoiseSd => "noise_sd",
            Parameter::Bias => "bias",
            Parameter::Quantum => "quantum",
        }
    }
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A sensor specification that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SensorError {
    /// A value outside its range; the message names the field (`attitude.noise_sd`), the
    /// value (SI) and what is allowed.
    #[error("sensor {instrument}.{parameter} = {} {}: must be {allowed}", format_number(*.value), if *.parameter == Parameter::RateHz { "Hz" } else { .instrument.unit() })]
    OutOfRange { instrument: Instrument, parameter: Parameter, value: f64, allowed: String },
}

impl SensorError {
    /// The offending field, as `instrument.parameter` (`attitude.noise_sd`).
    pub fn field(&self) -> String {
        match self {
            SensorError::OutOfRange { instrument, parameter, .. } => format!("{instrument}.{parameter}"),
        }
    }
}

/// The robot's instruments. `velocity` and `position` are `None` when the vehicle has no
/// such instrument (its [`Readings`] then say `None`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SensorSuite {
    /// Compass/IMU: roll, pitch, yaw (ZYX Euler, [`frames::euler_from_rotation`]).
    pub attitude: Sensor,
    /// Gyro ω1..ω3 (state x[10..13]).
    pub rates: Sensor,
    /// Pressure sensor, z = x[2].
    pub depth: Sensor,
    /// Doppler log: body velocity x[7..10] (relative to the water).
    pub velocity: Option<Sensor>,
    /// GNSS/navigation: x[0..2].
    pub position: Option<Sensor>,
}

impl SensorSuite {
    /// Every instrument fitted and perfect, sampled at every controller tick: the flight
    /// computer sees the true state (at its ticks).
    pub fn ideal() -> Self {
        let s = Sensor::ideal();
        SensorSuite { attitude: s, rates: s, depth: s, velocity: Some(s), position: Some(s) }
    }

    /// The instruments of the robot "Grace" (§7.4): compass/accelerometer attitude, gyro
    /// rates and a pressure sensor, each sampled every 100 ms (10 Hz, as printed); no
    /// velocity log and no position fix under water (in the tank, position came from a
    /// camera, offline).
    ///
    /// The noise, bias and quantum are **not printed in the dissertation; these are
    /// assumed** values for the instruments of a small glider, chosen as follows:
    /// - attitude (a tilt-compensated compass, HMC6343 class): noise sd 0.5°, the
    ///   repeatability such modules specify (their 1–2° accuracy is mostly calibration
    ///   error, a bias); quantum 0.1°, their output resolution; bias 0 (a heading bias only
    ///   shifts the regulated heading; set it to study that);
    /// - rates (a MEMS gyro): noise sd 0.1 °/s, the white noise of a MEMS gyro
    ///   (0.01–0.03 °/s/√Hz) over a 10–50 Hz bandwidth; quantum 0.061 °/s, one count of a
    ///   16-bit converter at ±2000 °/s full scale; bias 0 (calibrated at rest before the
    ///   dive);
    /// - depth (a piezo-resistive pressure sensor, MS5803-14BA class): noise sd 5 mm of
    ///   water (0.5 mbar); quantum 2 mm (its 0.2 mbar resolution); bias 0 (zeroed at the
    ///   surface).
    pub fn grace() -> Self {
        let d = PI / 180.0;
        let at = |noise_sd, quantum| Sensor { rate_hz: Some(10.0), noise_sd, bias: 0.0, quantum };
        SensorSuite { attitude: at(0.5 * d, 0.1 * d), rates: at(0.1 * d, 2000.0 / 32768.0 * d), depth: at(0.005, 0.002), velocity: None, position: None }
    }

    /// The sensor of `instrument`, `None` if not fitted.
    pub fn get(&self, instrument: Instrument) -> Option<&Sensor> {
        match instrument {
            Instrument::Attitude => Some(&self.attitude),
            Instrument::Rates => Some(&self.rates),
            Instrument::Depth => Some(&self.depth),
            Instrument::Velocity => self.velocity.as_ref(),
            Instrument::Position => self.position.as_ref(),
        }
    }

    /// Check every fitted sensor ([`Sensor::validate`]); the first error is returned.
    pub fn validate(&self) -> Result<(), SensorError> {
        for i in Instrument::ALL {
            if let Some(s) = self.get(i) {
                s.validate(i)?;
            }
        }
        Ok(())
    }
}

/// A suite with the seed of its noise: what a scenario's `[sensors]` table gives.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SensorSetup {
    pub suite: SensorSuite,
    pub seed: u64,
}

impl SensorSetup {
    /// The runtime of this setup.
    pub fn bank(&self) -> Result<SensorBank, SensorError> {
        SensorBank::new(&self.suite, self.seed)
    }
}

/// `y` wrapped into (−π, π].
pub fn wrap_angle(y: f64) -> f64 {
    if y > -PI && y <= PI {
        return y;
    }
    let mut w = y - 2.0 * PI * ((y - PI) / (2.0 * PI)).ceil();
    if w > PI {
        w -= 2.0 * PI;
    } else if w <= -PI {
        w += 2.0 * PI;
    }
    w
}

/// quantum·round(y/quantum); `y` itself when quantum = 0 or when y/quantum is beyond the
/// integers f64 resolves (2⁵², where rounding does nothing).
fn quantise(y: f64, quantum: f64) -> f64 {
    if quantum == 0.0 {
        return y;
    }
    let n = y / quantum;
    if !(n.abs() < 4_503_599_627_370_496.0) {
        return y;
    }
    quantum * n.round()
}

/// The true values an instrument reads from the 13-state x.
fn truth(instrument: Instrument, x: &[f64; 13]) -> [f64; 3] {
    match instrument {
        Instrument::Attitude => {
            // ZYX Euler angles of the quaternion (inverse of eq 3.1)
            let r = frames::rotation_from_quaternion([x[3], x[4], x[5], x[6]]);
            let (phi, theta, psi) = frames::euler_from_rotation(&r);
            [phi, theta, psi]
        }
        Instrument::Rates => [x[10], x[11], x[12]],
        Instrument::Depth => [x[2], 0.0, 0.0],
        Instrument::Velocity => [x[7], x[8], x[9]],
        Instrument::Position => [x[0], x[1], 0.0],
    }
}

/// One instrument at run time.
#[derive(Debug, Clone)]
struct Unit {
    instrument: Instrument,
    spec: Sensor,
    /// Index k of its next own-rate instant k/rate_hz.
    next_k: u64,
    samples: u64,
    last_t: Option<f64>,
    noise: [GaussianNoise; 3],
    held: [f64; 3],
}

impl Unit {
    fn new(instrument: Instrument, spec: Sensor, seed: u64) -> Self {
        let noise = std::array::from_fn(|i| {
            let c = instrument.first_channel() + i as u64;
            GaussianNoise::new(splitmix64(seed ^ splitmix64(c)), spec.noise_sd)
        });
        Unit { instrument, spec, next_k: 0, samples: 0, last_t: None, noise, held: [0.0; 3] }
    }

    fn next_time(&self) -> Option<f64> {
        self.spec.rate_hz.map(|r| self.next_k as f64 / r)
    }

    fn read(&mut self, t: f64, x: &[f64; 13]) {
        let truth = truth(self.instrument, x);
        for i in 0..self.instrument.channels() {
            let y = quantise(truth[i] + self.spec.bias + self.noise[i].sample(), self.spec.quantum);
            let wraps = self.instrument == Instrument::Attitude && i != 1;
            self.held[i] = if wraps { wrap_angle(y) } else { y };
        }
        self.samples += 1;
        self.last_t = Some(t);
    }

    /// Sample if its next own-rate instant is ≤ t (within `tol`), then move the next instant
    /// past t + tol. If the caller skipped instants, one sample is taken (at t).
    fn sample_if_due(&mut self, t: f64, tol: f64, x: &[f64; 13]) {
        let Some(r) = self.spec.rate_hz else { return };
        let lim = t + tol;
        if !(self.next_k as f64 / r <= lim) {
            return;
        }
        self.read(t, x);
        // the first k with k/r > lim: floor(lim·r) + 1 up to rounding, corrected both ways
        // (bounded loops: never a hang, whatever t is)
        let old = self.next_k;
        let est = (lim * r).floor();
        let mut k = if est >= 0.0 { (est as u64).max(old) } else { old };
        for _ in 0..4 {
            if k as f64 / r <= lim {
                k = k.saturating_add(1);
            } else {
                break;
            }
        }
        for _ in 0..4 {
            if k > old + 1 && (k - 1) as f64 / r > lim {
                k -= 1;
            } else {
                break;
            }
        }
        self.next_k = k.max(old + 1);
    }
}

/// The runtime of a [`SensorSuite`]: one independent seeded noise stream per channel, the
/// sample instants of the sensors with their own rate, and the held readings.
///
/// Before the first sample every reading is 0. The first call (of [`Self::sample_due`] or
/// [`Self::sample_tick`], at t = 0) samples every sensor, those sampled at controller ticks
/// included. A sensor with its own rate samples at k/rate_hz exactly (k = 0, 1, …, computed
/// from k, never accumulated); the loop is meant to visit each instant ([`Self::next_time`]),
/// and if it skips some, the sensor samples once, at the time of the call, and resumes at
/// its first instant after it. A non-finite t samples nothing.
#[derive(Debug, Clone)]
pub struct SensorBank {
    suite: SensorSuite,
    units: [Option<Unit>; 5],
    started: bool,
}

impl SensorBank {
    /// The runtime of `suite` (validated) with the noise streams of `seed`.
    pub fn new(suite: &SensorSuite, seed: u64) -> Result<Self, SensorError> {
        suite.validate()?;
        let units = Instrument::ALL.map(|i| suite.get(i).map(|s| Unit::new(i, *s, seed)));
        Ok(SensorBank { suite: *suite, units, started: false })
    }

    /// The suite it runs.
    pub fn suite(&self) -> &SensorSuite {
        &self.suite
    }

    /// The next instant (s) > the last sampled one at which a sensor with its own rate
    /// samples; ∞ if none has its own rate. Before the first call, 0.
    /// Sample instants are k/rate_hz exactly (computed from k, never accumulated).
    pub fn next_time(&self) -> f64 {
        self.units.iter().flatten().filter_map(Unit::next_time).fold(f64::INFINITY, f64::min)
    }

    /// Sample every own-rate sensor due at t (its next instant ≤ t within 1e-9·max(1, t)),
    /// from the true 13-state x (position, quaternion, velocity, rate).
    pub fn sample_due(&mut self, t: f64, x: &[f64; 13]) {
        self.sample(t, x, false);
    }

    /// At a controller tick: [`Self::sample_due`], plus every sensor with rate `None`.
    pub fn sample_tick(&mut self, t: f64, x: &[f64; 13]) {
        self.sample(t, x, true);
    }

    fn sample(&mut self, t: f64, x: &[f64; 13], tick: bool) {
        if !t.is_finite() {
            return;
        }
        let first = !self.started;
        self.started = true;
        let tol = 1e-9 * t.abs().max(1.0);
        for u in self.units.iter_mut().flatten() {
            if u.spec.rate_hz.is_some() {
                u.sample_if_due(t, tol, x);
            } else if tick || first {
                u.read(t, x);
            }
        }
    }

    /// The latest held readings.
    pub fn readings(&self) -> Readings {
        let held = |i: Instrument| self.units[i as usize].as_ref().map(|u| u.held);
        let [a, r, d] = [Instrument::Attitude, Instrument::Rates, Instrument::Depth].map(|i| held(i).unwrap_or([0.0; 3]));
        Readings {
            attitude: a,
            rates: r,
            depth: d[0],
            velocity: held(Instrument::Velocity),
            position: held(Instrument::Position).map(|p| [p[0], p[1]]),
        }
    }

    /// How many samples `instrument` has taken (`None` if not fitted).
    pub fn sample_count(&self, instrument: Instrument) -> Option<u64> {
        self.units[instrument as usize].as_ref().map(|u| u.samples)
    }

    /// The time of `instrument`'s last sample (`None` if not fitted or not sampled yet).
    pub fn last_sample_time(&self, instrument: Instrument) -> Option<f64> {
        self.units[instrument as usize].as_ref().and_then(|u| u.last_t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_and_quantise() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert_eq!(wrap_angle(0.3), 0.3);
        assert!((wrap_angle(PI + 0.1) - (-PI + 0.1)).abs() < 1e-15);
        assert!((wrap_angle(-PI - 0.1) - (PI - 0.1)).abs() < 1e-15);
        assert!((wrap_angle(7.0 * PI + 0.2) - (-PI + 0.2)).abs() < 1e-13);
        for k in -50..50 {
            let w = wrap_angle(k as f64 * 0.37);
            assert!(w > -PI && w <= PI, "{k}: {w}");
        }
        assert_eq!(quantise(0.26, 0.1), 0.30000000000000004);
        assert_eq!(quantise(-0.24, 0.1), -0.2);
        assert_eq!(quantise(1e300, 1e-300), 1e300);
        assert_eq!(quantise(0.123, 0.0), 0.123);
    }

    #[test]
    fn instants_are_counted_not_accumulated() {
        let s = Sensor { rate_hz: Some(3.0), ..Sensor::ideal() };
        let mut u = Unit::new(Instrument::Depth, s, 1);
        let x = [0.0; 13];
        for k in 0..3000u64 {
            let t = u.next_time().unwrap();
            assert_eq!(t, k as f64 / 3.0);
            u.sample_if_due(t, 1e-9 * t.max(1.0), &x);
        }
        // a skip samples once and resumes after t
        u.sample_if_due(2000.0, 1e-9 * 2000.0, &x);
        assert_eq!((u.samples, u.next_k), (3001, 6001));
    }
}
