//! Chapter 8: three-dimensional curve tracking by curvature, torsion and speed.
//!
//! - [`geometry`]: the measured κ, τ, V of a state (§8.1) and the Frenet–Serret values of a path;
//! - [`reference`]: the references κ(t), τ(t), V(t) (constant or sinusoidal, Figs 8.10–8.14);
//! - [`feedforward`]: the inverse spiral mapping (8.37) of the reference at every tick;
//! - [`laws`]: the autopilots (feedforward only, PI (8.50)–(8.52), 2-DOF u_ff + K(s)(y* − y));
//! - [`dc_inverse`]: a plain PI feedback through the spiral's inverse DC gain (a 2-DOF baseline);
//! - [`discrete`]: a continuous controller discretised at the controller period (ZOH);
//! - [`metrics`]: convergence time, steady-state error, control effort;
//! - [`run`]: one tracking run in the closed-loop simulator.

pub mod dc_inverse;
pub mod discrete;
pub mod feedforward;
pub mod geometry;
pub mod laws;
pub mod metrics;
pub mod reference;
pub mod run;
