//! Chapter 7: sliding-mode heading (yaw) control with the tail, §7.2–§7.4.
//!
//! - [`law`]: the error e = wrap(ψ − r), the sliding surface s = ė + k0·e (7.16), the yaw
//!   rate from the gyro (7.4), the gains γ of (7.25) and (7.26), the boundary layer sat(s/ε)
//!   (7.24), the tail limit, and the equivalent-control form (7.17);
//! - [`settings`]: every setting, printed or not, with its documented default and its
//!   validation;
//! - [`autopilot`]: [`HeadingAutopilot`], the (7.27) low-pass on the yaw reading plus the law,
//!   as an [`Autopilot`](crate::Autopilot) that commands the tail.

pub mod autopilot;
pub mod law;
pub mod settings;

pub use autopilot::{HeadingAutopilot, HeadingTelemetry};
pub use law::{equivalent_control, sat, wrap_angle, yaw_rate_from_gyro, YawLieDerivatives};
pub use settings::{GainLaw, HeadingError, HeadingSettings, LawSign, YawRateSource};
