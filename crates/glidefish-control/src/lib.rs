//! The flight code of glidefish: controllers, observers and filters as plain state machines
//! that run unchanged on the robot's microcontroller and in the library's closed-loop
//! simulator (`glidefish::sim::closed_loop`).
//!
//! `#![no_std]`, no allocation, math from `libm`. Nothing here knows the plant or the
//! simulator: a controller is given what a robot's sensors give (sampled, noisy, filtered
//! readings) and the time, and returns actuator commands.
//!
//! - [`filters`]: the Butterworth filter of §6.4.1 (6.58)–(6.60) and the first-order
//!   low-pass (7.27);
//! - [`glide`], [`pid`], [`passivity`], [`observer`]: Chapter 6's glide stabilisation;
//! - [`heading`]: Chapter 7's sliding-mode heading control (7.16)–(7.27), [`HeadingAutopilot`];
//! - [`mission`]: a mission's dive sequence (glides, spirals, transitions, depth-triggered
//!   inflections), [`mission::MissionAutopilot`];
//! - [`autopilot`]: the interface to the flight computer ([`Readings`], [`Commands`],
//!   [`Autopilot`]);
//! - [`real`]: the scalar [`Real`] the laws are generic over (feature `dual`: num-dual's dual
//!   numbers, for exact linearisation in glidefish).
//!
//! Features: none for the robot (no_std); `dual` (num-dual, std) and `serde` (Serialize on
//! the settings) for glidefish. Documentation for firmware authors: `docs/control.md`.
#![no_std]
#![forbid(unsafe_code)]

pub mod autopilot;
pub mod filters;
pub mod glide;
pub mod heading;
pub mod mission;
pub mod observer;
pub mod passivity;
pub mod pid;
pub mod real;

pub use autopilot::{Autopilot, Commands, Readings};
pub use heading::{HeadingAutopilot, HeadingError, HeadingSettings};
pub use real::Real;
