//! What every glide controller shares: the measurement it is given, the state-machine trait,
//! the memoryless-law trait used for exact linearisation, and the error type.
//!
//! Nothing here knows the plant or the simulator: a controller sees only what a robot would
//! give it (a speed and a glide angle, true or estimated) and the time.

use core::fmt;

use crate::real::Real;

/// What a sagittal glide controller is given at each tick: the speed and the glide angle,
/// either the true ones (full-state feedback) or an observer's estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlideMeasurement {
    /// Speed V (m/s).
    pub speed: f64,
    /// Glide angle θ_g (rad, positive gliding up).
    pub glide_angle: f64,
}

/// A glide-stabilising controller as a plain state machine: it is called once per sample
/// with the measurement and the time (s) and returns the commanded `u_δ` (rad, the control
/// surface's effective angle of attack, eq 6.3). It never sees the simulator.
pub trait GlideController {
    /// The command for this tick.
    fn update(&mut self, m: &GlideMeasurement, t: f64) -> f64;
    /// Forget internal state (integrators, last time).
    fn reset(&mut self) {}
    /// The kind of controller, for reports ("P", "PI", "open loop", "passivity").
    fn name(&self) -> &'static str;
    /// The name with the settings, for reports (e.g. "P (K_p = 0.5)"), written without
    /// allocating; `glidefish::control::description` collects it into a String.
    fn describe(&self, out: &mut dyn fmt::Write) -> fmt::Result {
        out.write_str(self.name())
    }
}

/// A memoryless feedback law u_δ = k(V, θ_g), generic over the scalar so that a closed loop
/// can be linearised exactly (by AD) with the code that runs in simulation.
pub trait SmoothLaw {
    /// The command (rad) at speed `v` (m/s) and glide angle `theta_g` (rad).
    fn command<T: Real>(&self, v: T, theta_g: T) -> T;
}

/// A setting of a controller or observer that is out of range.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ControlError {
    /// `field` = `value` is not allowed; `allowed` says what is.
    InvalidSetting { field: &'static str, value: f64, allowed: &'static str },
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::InvalidSetting { field, value, allowed } => {
                write!(f, "invalid controller setting {field} = {value}: {allowed}")
            }
        }
    }
}

impl core::error::Error for ControlError {}
