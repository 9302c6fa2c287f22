//! Chapter 7: heading control of the gliding robotic fish with the tail fin (issue 12).
//!
//! - [`relative_degree`]: the Lie derivatives of the yaw in the tail angle by nested AD,
//!   (7.4)–(7.7);
//! - [`run`]: one heading run on the full model in the closed loop, with the sliding-mode
//!   autopilot of `glidefish-control` ((7.16)–(7.27)) and its regime report;
//! - [`map`]: the regime map over (ε, tail limit, k1, k2), through the ensemble runner;
//! - [`regime`]: converged / steady offset / limit cycle / diverged / not settled, and the
//!   tail's saturated share, from the sampled yaw error and tail command.
//!
//! The laws themselves are flight code, in `glidefish_control::heading`.

pub mod map;
pub mod regime;
pub mod relative_degree;
pub mod run;
