//! The Lie derivatives of the yaw output that the equivalent-control form (7.17) of the
//! heading law needs, from the generic 6-DOF model by AD: the model's implementation of
//! [`YawLieDerivatives`](glidefish_control::heading::YawLieDerivatives).
//!
//! With y = ψ and the tail δ, ψ̈ = L_f²h + L_g L_f h·δ (relative degree 2, §7.2). Here
//! ψ̈ = ∇(L_f h)·f at the current δ is the derivative of L_f h along the field (one more dual
//! number around [`crate::heading::relative_degree`]'s L_f h), L_g L_f h = ∂ψ̈/∂δ comes from
//! [`yaw_relative_degree`], and L_f²h = ψ̈ − L_g L_f h·δ (exact when the model is affine in δ,
//! as Grace's is with C_D,δ = 0; otherwise the affine part about the current δ).

use num_dual::Dual64;

use glidefish_control::heading::YawLieDerivatives;

use crate::dynamics::{state_from_euler, Controls, Model, N};
use crate::heading::relative_degree::{lf_h, yaw_relative_degree};
use crate::scalar::c;

/// The model and the run's buoyancy and mass settings, as a source of the yaw's Lie
/// derivatives for (7.17).
#[derive(Debug, Clone, Copy)]
pub struct ModelYawLie<'a> {
    pub model: &'a Model,
    /// Net buoyancy m0 (kg).
    pub m0: f64,
    /// Movable-mass displacement r_p1 (m).
    pub r_p1: f64,
}

impl ModelYawLie<'_> {
    /// ψ̈ = ∇(L_f h)·f (rad/s²) at the state x of (7.1) (φ, θ, ψ, v1, v2, v3, ω1, ω2, ω3) with
    /// the tail at `tail` (rad); the position does not enter.
    pub fn yaw_acceleration(&self, x: &[f64; 9], tail: f64) -> f64 {
        let s = state_from_euler([0.0; 3], x[0], x[1], x[2], [x[3], x[4], x[5]], [x[6], x[7], x[8]]);
        let xs: [f64; N] = s.into();
        let u = Controls::new(self.m0, self.r_p1, tail);
        let f = self.model.field_generic(&xs, u);
        let xd: [Dual64; N] = std::array::from_fn(|i| Dual64::new(xs[i], f[i]));
        let ud = Controls { m0: c(u.m0), r_p1: c(u.r_p1), tail: c(u.tail) };
        lf_h(self.model, &xd, ud).eps
    }
}

impl YawLieDerivatives for ModelYawLie<'_> {
    fn yaw_lie_derivatives(&self, x: &[f64; 9], tail: f64) -> Option<(f64, f64)> {
        if !(x.iter().all(|v| v.is_finite()) && tail.is_finite()) {
            return None;
        }
        let s = state_from_euler([0.0; 3], x[0], x[1], x[2], [x[3], x[4], x[5]], [x[6], x[7], x[8]]);
        let u = Controls::new(self.m0, self.r_p1, tail);
        let lglfh = yaw_relative_degree(self.model, &s, &u).lg_lf_h;
        let psi_dd = self.yaw_acceleration(x, tail);
        let lf2h = psi_dd - lglfh * tail;
        (lf2h.is_finite() && lglfh.is_finite()).then_some((lf2h, lglfh))
    }
}
