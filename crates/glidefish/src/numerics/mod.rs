//! General numerics that know nothing of gliders: Newton's method with AD Jacobians,
//! dogleg trust region and line search ([`newton`]), and the Dormand–Prince 5(4) integrator
//! with dense output ([`dopri`]). Small fixed-size linear algebra is nalgebra's stack
//! matrices and decompositions; the design-time matrix equations (Riccati, Lyapunov, expm)
//! are in [`crate::lti`], the Levenberg–Marquardt fit in [`crate::identify::fit`].
//!
//! Their public paths are where they are used: `glidefish::equilibrium::newton` and
//! `glidefish::sim::dopri`.

pub mod dopri;
pub mod levenberg_marquardt;
pub mod newton;
