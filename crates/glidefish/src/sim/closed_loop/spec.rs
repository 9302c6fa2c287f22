//! What flies the vehicle in a closed-loop run, as a scenario's `[controller]` table gives
//! it: the kind of autopilot, its period, the servo's lag, and the autopilot's settings.

use glidefish_control::heading::HeadingSettings;

/// Grace's controller period (§7.4: the sensors are read every 100 ms).
pub const DEFAULT_CONTROLLER_PERIOD: f64 = 0.1;
/// The shortest controller period accepted (s): 1 kHz.
pub const MIN_CONTROLLER_PERIOD: f64 = 1e-3;
/// The longest controller period accepted (s).
pub const MAX_CONTROLLER_PERIOD: f64 = 60.0;
/// The longest servo lag accepted (s).
pub const MAX_SERVO_LAG: f64 = 10.0;

/// The autopilot of a closed-loop run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControllerLaw {
    /// No autopilot: the actuators follow the run's schedule, sampled at the ticks and held.
    None,
    /// Chapter 7's sliding-mode heading autopilot on the tail (`glidefish_control::heading`);
    /// m0 and r_p1 follow the schedule. With the full-state gain (7.25) and an all-zero
    /// equilibrium, the run's steady glide at the schedule's m0 and r_p1 at t = 0 is used.
    Heading(HeadingSettings),
}

/// A scenario's `[controller]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerSpec {
    /// The controller period T (s).
    pub period: f64,
    /// The tail servo's first-order lag (s), overriding the vehicle file's.
    pub servo_lag: Option<f64>,
    pub law: ControllerLaw,
}

impl Default for ControllerSpec {
    fn default() -> Self {
        ControllerSpec { period: DEFAULT_CONTROLLER_PERIOD, servo_lag: None, law: ControllerLaw::None }
    }
}
