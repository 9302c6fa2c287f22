//! The flight code of glidefish: controllers, observers and filters as plain state machines
//! that run unchanged on the robot's microcontroller and in the library's closed-loop
//! simulator (`glidefish::sim::closed_loop`).
//!
//! `#![no_std]`, no allocation, math from `libm`. Nothing here knows the plant or the
//! simulator: a controller is given what a robot's sensors give (sampled, noisy, filtered
//! readings) and the time, and returns actuator commands.
#![no_std]
#![forbid(unsafe_code)]

pub mod autopilot;

pub use autopilot::{Autopilot, Commands, Readings};
