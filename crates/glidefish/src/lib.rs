//! # glidefish
//!
//! Modelling, equilibria and simulation of gliding robotic fish, after F. Zhang,
//! *Modeling, Design and Control of Gliding Robotic Fish* (dissertation).
//!
//! Data flows one way: a vehicle file is parsed into a [`vehicle::Vehicle`] (SI, validated);
//! the [`dynamics`] module evaluates the 6-DOF model of Chapter 3 for any scalar type
//! (f64 or dual numbers, so Jacobians are exact); [`sim`] integrates it into a
//! [`sim::Trajectory`]; the CLI renders results. The library never prints, never exits and
//! never reads the clock.

pub mod control;
pub mod datafile;
pub mod dynamics;
pub mod ensemble;
pub mod equilibrium;
pub mod frames;
pub mod hydro;
pub mod identify;
pub mod lti;
pub mod reference;
pub mod sagittal;
pub mod scalar;
pub mod scaling;
pub mod sim;
pub mod stability;
pub mod study;
pub mod units;
pub mod vehicle;

pub use scalar::Scalar;
pub use vehicle::Vehicle;
