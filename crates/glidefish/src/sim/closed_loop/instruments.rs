//! What the closed loop asks of the instruments, and perfect instruments.
//!
//! The loop integrates the plant from one sample instant to the next; at each instant it
//! hands the true state to the instruments, which keep the readings the flight computer
//! sees. [`crate::sim::sensors::SensorBank`] is the realistic implementation (rates, noise,
//! bias, quantisation); [`Perfect`] reads the true state exactly at every controller tick,
//! the reference against which sampled and noisy loops are compared.

use glidefish_control::Readings;

use crate::frames::{euler_from_rotation, rotation_from_quaternion};

/// The instruments as the closed loop drives them.
pub trait Instruments {
    /// The next instant (s) after the last sampled one at which an instrument with its own
    /// rate samples; `f64::INFINITY` if none.
    fn next_time(&self) -> f64;
    /// Sample the instruments with their own rate due at `t` from the true 13-state `x`.
    fn sample_due(&mut self, t: f64, x: &[f64; 13]);
    /// At a controller tick: [`Instruments::sample_due`], plus every instrument sampled at the
    /// controller's ticks.
    fn sample_tick(&mut self, t: f64, x: &[f64; 13]);
    /// The latest readings.
    fn readings(&self) -> Readings;
}

/// The exact readings of a state: Euler angles (ZYX, the simulator's), body rates, depth,
/// body velocity relative to the water, horizontal position.
pub fn true_readings(x: &[f64; 13]) -> Readings {
    let r = rotation_from_quaternion([x[3], x[4], x[5], x[6]]);
    let (phi, theta, psi) = euler_from_rotation(&r);
    Readings {
        attitude: [phi, theta, psi],
        rates: [x[10], x[11], x[12]],
        depth: x[2],
        velocity: Some([x[7], x[8], x[9]]),
        position: Some([x[0], x[1]]),
    }
}

/// Perfect instruments: the true state, read at every controller tick, nothing in between.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perfect {
    readings: Readings,
}

impl Default for Perfect {
    fn default() -> Self {
        Perfect { readings: true_readings(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]) }
    }
}

impl Instruments for Perfect {
    fn next_time(&self) -> f64 {
        f64::INFINITY
    }
    fn sample_due(&mut self, _t: f64, _x: &[f64; 13]) {}
    fn sample_tick(&mut self, _t: f64, x: &[f64; 13]) {
        self.readings = true_readings(x);
    }
    fn readings(&self) -> Readings {
        self.readings
    }
}

impl Instruments for crate::sim::sensors::SensorBank {
    fn next_time(&self) -> f64 {
        crate::sim::sensors::SensorBank::next_time(self)
    }
    fn sample_due(&mut self, t: f64, x: &[f64; 13]) {
        crate::sim::sensors::SensorBank::sample_due(self, t, x)
    }
    fn sample_tick(&mut self, t: f64, x: &[f64; 13]) {
        crate::sim::sensors::SensorBank::sample_tick(self, t, x)
    }
    fn readings(&self) -> Readings {
        crate::sim::sensors::SensorBank::readings(self)
    }
}
