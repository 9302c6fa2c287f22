//! General numerics that know nothing of gliders: Newton's method with AD Jacobians,
//! dogleg trust region and line search ([`newton`]), Levenberg–Marquardt for least squares
//! ([`levenberg_marquardt`]), and the Dormand–Prince 5(4) integrator with dense output
//! ([`dopri`]). Small fixed-size linear algebra is nalgebra's stack matrices and
//! decompositions, always through the capped `try_*` forms on finite input; the design-time
//! matrix equations (Riccati, Lyapunov, expm) are in [`crate::lti`].
//!
//! Their public paths are where they are used: `glidefish::equilibrium::newton` and
//! `glidefish::sim::dopri`.

pub mod dopri;
pub mod levenberg_marquardt;
pub mod newton;
