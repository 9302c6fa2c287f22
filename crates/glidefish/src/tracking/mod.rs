//! Chapter 8: three-dimensional curve tracking by curvature, torsion and speed.
//!
//! The design (§8.3):
//! - [`plant`]: the spiral linearisation as a plant (8.39)–(8.42), inputs (r_p1, m0, δ) in SI,
//!   outputs (φ, θ, v1) or chosen ones.
//! - [`weights`]: the error weight W_e(s) (8.43)–(8.44) and the control weight W_u, as
//!   printed (§8.4) or a conventional low-pass design, and the generalised plant (8.45)–(8.48).
//! - [`analysis`]: the linear loop of the plant and a controller: poles, sensitivity, bandwidth.
//! - [`design`]: the H∞ synthesis on the generalised plant (11th order), the Hankel singular
//!   values and the balanced truncation (7th order), with their loops (§8.3.3–8.4).
//! - [`controller`]: a designed controller with its operating point, and its JSON file.
//!
//! The loop (§8.4):
//! - [`geometry`]: the measured κ, τ, V of a state (§8.1) and the Frenet–Serret values of a path;
//! - [`reference`]: the references κ(t), τ(t), V(t) (constant or sinusoidal, Figs 8.10–8.14);
//! - [`feedforward`]: the inverse spiral mapping (8.37) of the reference at every tick;
//! - [`laws`]: the autopilots (feedforward only, PI (8.50)–(8.52), 2-DOF u_ff + K(s)(y* − y));
//! - [`dc_inverse`]: a plain PI feedback through the spiral's inverse DC gain (a 2-DOF baseline);
//! - [`discrete`]: a continuous controller discretised at the controller period (ZOH);
//! - [`metrics`]: convergence time, steady-state error, control effort;
//! - [`run`]: one tracking run in the closed-loop simulator.
pub mod analysis;
pub mod controller;
pub mod dc_inverse;
pub mod design;
pub mod discrete;
pub mod feedforward;
pub mod geometry;
pub mod laws;
pub mod metrics;
pub mod plant;
pub mod reference;
pub mod run;
pub mod weights;
