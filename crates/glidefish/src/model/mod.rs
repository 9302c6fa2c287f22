//! The model of Chapter 3, written once and generic over the scalar: the [`scalar::Scalar`]
//! trait (f64 or num-dual dual numbers), rotations and velocity-frame angles ([`frames`]),
//! hydrodynamic forces and moments ([`hydro`]) and the 6-DOF dynamics with exact Jacobians
//! ([`dynamics`]). Everything above it (equilibria, stability, simulation, identification)
//! calls this code; nothing here knows about solvers or files.
//!
//! The modules are also reachable at the crate root (`glidefish::dynamics`, …), their
//! public paths.

pub mod dynamics;
pub mod frames;
pub mod hydro;
pub mod scalar;
