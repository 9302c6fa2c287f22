//! Chapter 8: three-dimensional curve tracking.
//!
//! - [`plant`]: the spiral linearisation as a plant (8.39)–(8.42), inputs (r_p1, m0, δ) in SI,
//!   outputs (φ, θ, v1) or chosen ones.
//! - [`weights`]: the error weight W_e(s) (8.43)–(8.44) and the control weight W_u, as
//!   printed (§8.4) or a conventional low-pass design, and the generalised plant (8.45)–(8.48).
//! - [`analysis`]: the linear loop of the plant and a controller: poles, sensitivity, bandwidth.
//! - [`design`]: the H∞ synthesis on the generalised plant (11th order), the Hankel singular
//!   values and the balanced truncation (7th order), with their loops (§8.3.3–8.4).
//! - [`controller`]: a designed controller with its operating point, and its JSON file.
pub mod analysis;
pub mod controller;
pub mod design;
pub mod plant;
pub mod weights;
