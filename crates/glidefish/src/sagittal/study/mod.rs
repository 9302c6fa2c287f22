//! The studies of Chapter 6 as a front end runs them: typed requests in SI, typed results
//! out, rows that serialize with the keys `glidefish sagittal` prints.
//!
//! * [`equilibrium`]: the glide equilibrium, its scaling and open-loop eigenvalues
//!   (`glidefish sagittal equilibrium`).
//! * [`observer`]: the observer design of §6.3 at that equilibrium
//!   (`glidefish sagittal observer`).
//! * [`stability`]: the gain study over K_Fδ × laws × gains with its boundary searches
//!   (`glidefish sagittal stability`).
//! * [`run`]: the presets of Figs 6.2–6.6 and the P/PI comparison, the controller factory,
//!   the closed-loop runs and their metrics (`glidefish sagittal run`).

pub mod equilibrium;
pub mod observer;
pub mod run;
pub mod stability;

pub use run::{ControllerKind, ControllerRun, ControllerSpec, LinearVerdict, Preset, RunRecord, RunRequest, RunStudy};
pub use stability::{StabilityReport, StabilityRequest, StabilityRow, StabilityStudy};
