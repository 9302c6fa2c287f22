//! The interface between the flight computer and everything else: what it reads
//! ([`Readings`]), what it commands ([`Commands`]) and the state machine that turns one into
//! the other at each tick ([`Autopilot`]).
//!
//! The closed-loop simulator calls [`Autopilot::step`] at the controller's sample instants
//! with the latest value each sensor has delivered (held since its own last sample), and holds
//! the returned commands until the next tick (zero-order hold). On the robot the same call is
//! made from the control loop's timer.

/// The latest sensor values the flight computer has, in SI units (rad, rad/s, m, m/s).
///
/// Each value is the last sample of its sensor (noise, bias and quantisation included) held
/// since that sensor's last sample instant. Instruments a vehicle may lack are `None`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Readings {
    /// Roll φ, pitch θ, yaw ψ (rad), from the compass/IMU (ZYX Euler angles).
    pub attitude: [f64; 3],
    /// Body angular rates (ω1, ω2, ω3) (rad/s), from the gyro.
    pub rates: [f64; 3],
    /// Depth (m, positive down), from the pressure sensor.
    pub depth: f64,
    /// Body velocity relative to the water (m/s), from a Doppler log or an estimator, if fitted.
    pub velocity: Option<[f64; 3]>,
    /// Horizontal position (north x, east y) (m), from GNSS at the surface or a navigation
    /// filter, if fitted.
    pub position: Option<[f64; 2]>,
}

impl Readings {
    /// Roll φ (rad).
    pub fn roll(&self) -> f64 {
        self.attitude[0]
    }
    /// Pitch θ (rad).
    pub fn pitch(&self) -> f64 {
        self.attitude[1]
    }
    /// Yaw ψ (rad).
    pub fn yaw(&self) -> f64 {
        self.attitude[2]
    }
}

/// Actuator commands for the next sample period (SI: kg, m, rad). `None` leaves that actuator
/// to the run's open-loop schedule (for example the buoyancy and mass settings of a glide
/// while a heading controller moves only the tail).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Commands {
    /// Net buoyancy m0 (kg).
    pub m0: Option<f64>,
    /// Movable-mass displacement r_p1 (m).
    pub r_p1: Option<f64>,
    /// Tail angle δ (rad).
    pub tail: Option<f64>,
}

impl Commands {
    /// Commands that move the tail only.
    pub fn tail(delta: f64) -> Self {
        Commands { m0: None, r_p1: None, tail: Some(delta) }
    }
}

/// A flight computer as a state machine: called once per controller tick with the time (s)
/// and the latest readings, it returns the commands to hold until the next tick.
pub trait Autopilot {
    /// The commands for this tick.
    fn step(&mut self, t: f64, readings: &Readings) -> Commands;
    /// Forget internal state (filters, integrators, last time), as at power-up.
    fn reset(&mut self) {}
}
