//! Hydrodynamic forces and moments, eqs (3.7)–(3.14).
//!
//! Forces and moments are defined in the velocity frame and rotated to the body frame with
//! `R_bv(α, β)` (eq 3.6). Coefficients are dimensional (`K = ½ρS·C`), see
//! [`crate::vehicle::Hydrodynamics`]. The tail thrust is neglected (`F_T = 0`, §3.2.1).

use crate::frames::{flow, mat_vec, rotation_body_from_velocity_trig, Flow, V3};
use crate::scalar::{c, Scalar};
use crate::vehicle::Hydrodynamics;

/// Lift, drag, side force and the three moments in the velocity frame.
#[derive(Debug, Clone, Copy)]
pub struct FlowLoads<T> {
    pub drag: T,
    pub side: T,
    pub lift: T,
    pub moment: V3<T>,
}

/// Loads in the velocity frame for body velocity `v`, body rate `w` and tail angle `tail`
/// (rad). Returns the loads and the flow angles.
#[inline(always)]
pub fn flow_loads<T: Scalar>(h: &Hydrodynamics, v: V3<T>, w: V3<T>, tail: T) -> (FlowLoads<T>, Flow<T>) {
    let fl = flow(v);
    let (alpha, beta) = (fl.alpha, fl.beta);
    let v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    let drag = v2 * (alpha * alpha * h.k_d_alpha + tail * tail * h.k_d_delta + h.k_d0); // (3.9)
    let side = v2 * (beta * h.k_s_beta + tail * h.k_s_delta); // (3.10)
    let lift = v2 * (alpha * h.k_l_alpha + h.k_l0); // (3.11)
    let m1 = v2 * (beta * h.k_mr_beta + w[0] * h.k_q[0]); // (3.12)
    let m2 = v2 * (alpha * h.k_mp_alpha + w[1] * h.k_q[1] + h.k_m0); // (3.13)
    let m3 = v2 * (beta * h.k_my_beta + w[2] * h.k_q[2] + tail * h.k_my_delta); // (3.14)
    (
        FlowLoads { drag, side, lift, moment: [m1, m2, m3] },
        fl,
    )
}

/// External force and moment in the body frame, eqs (3.7)–(3.8):
/// `F_ext = R_bv (−D, F_S, −L)ᵀ`, `T_ext = R_bv (M1, M2, M3)ᵀ`.
#[inline(always)]
pub fn body_loads<T: Scalar>(h: &Hydrodynamics, v: V3<T>, w: V3<T>, tail: T) -> (V3<T>, V3<T>) {
    let (loads, fl) = flow_loads(h, v, w, tail);
    if fl.speed.re() == 0.0 {
        return ([c(0.0); 3], [c(0.0); 3]);
    }
    let rbv = rotation_body_from_velocity_trig(fl.sin_alpha, fl.cos_alpha, fl.sin_beta, fl.cos_beta);
    let f = mat_vec(&rbv, [-loads.drag, loads.side, -loads.lift]);
    let m = mat_vec(&rbv, loads.moment);
    (f, m)
}
