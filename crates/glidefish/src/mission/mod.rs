//! Missions (Chapter 9 and §10.2): sampling plans made of surface swims, glides and spirals,
//! with their energy, run on the full model in the closed-loop simulator.
//!
//! Data flows one way:
//!
//! ```text
//!   mission file (TOML) ──► spec::Mission ──► plan ──► spec::Plan (segments, predictions)
//!   (lat/lon → local metres                       │
//!    by geodesy)                                  └──► execution in the closed loop ──► track, samples
//! ```
//!
//! [`spec`] holds the types every stage shares: the mission as a file states it (stations,
//! legs, limits, in the local north–east–down frame of the mission's origin, SI units) and the
//! plan the planner makes of it (a list of [`spec::Segment`]s, each a steady motion with its
//! controls and predicted duration, travel and energy).

pub mod file;
pub mod geodesy;
#[cfg(feature = "serde")]
pub mod geojson;
pub mod plan;
pub mod spec;
pub mod execute;
pub mod field;
pub mod compare;
