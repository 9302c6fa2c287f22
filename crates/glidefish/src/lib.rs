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
//!
//! ```
//! use glidefish::dynamics::{Controls, Model};
//! use glidefish::equilibrium::{spiral, NewtonOptions};
//! use glidefish::sim::{ControlSchedule, InitialState, SimConfig, Simulator};
//! use glidefish::vehicle::builtin;
//!
//! // The miniature glider of Chapter 5 (Table 5.1), built in.
//! let vehicle = builtin::load("miniature-glider").unwrap();
//! let model = Model::new(&vehicle);
//!
//! // Its steady spiral at m0 = 30 g, r_p1 = 0.5 cm, tail 45° (Table 5.2), with diagnostics.
//! let controls = Controls::new(0.030, 0.005, 45f64.to_radians());
//! let s = spiral::solve(&model, controls, None, &NewtonOptions::default())?;
//! assert!((s.theta.to_degrees() + 42.12).abs() < 0.01 && s.newton.residual_norm < 1e-11);
//! assert!(s.stability(&model)?.stable);
//!
//! // 60 s of the 6-DOF model from the dissertation's initial state, at the same controls.
//! let cfg = SimConfig { duration: 60.0, ..SimConfig::default() };
//! let run = Simulator::new(&vehicle).simulate(&InitialState::dissertation_spiral_start(), &ControlSchedule::constant(controls), &cfg)?;
//! let last = run.samples.last().unwrap();
//! assert_eq!(last.t, 60.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod continuation;
pub mod control;
pub mod datafile;
pub mod ensemble;
pub mod equilibrium;
pub mod fieldlog;
pub mod figures;
pub mod files;
pub mod heading;
pub mod identify;
pub mod lti;
pub mod mission;
pub mod model;
pub mod numerics;
pub mod reference;
pub mod sagittal;
pub mod scaling;
pub mod sim;
pub mod stability;
pub mod study;
pub mod tracking;
pub mod units;
pub mod vehicle;

// The model (model/) and the general numerics (numerics/) are folders of their own; their
// modules keep their public paths at the crate root and where they are used.
pub use model::{dynamics, frames, hydro, scalar};
pub use scalar::Scalar;
pub use vehicle::Vehicle;

/// The README's library example, compiled and run as a doctest (`cargo test --doc`).
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
