//! Relative degree of the yaw output y = h(x) = ψ with the tail angle δ as the input
//! (§7.2, (7.4)–(7.7)), by automatic differentiation of the generic model — nothing typed in.
//!
//! With ẋ = f(x, δ) and g = ∂f/∂δ (the model is affine in δ when C_D,δ = 0, as for Grace;
//! otherwise g is the input direction at the current δ):
//!
//! - L_g h = ∇h · g — zero: the tail acts on forces and moments, not on the attitude;
//! - L_f h = ∇h · f — the yaw rate ψ̇, here the derivative of h along f by a dual number;
//! - L_g L_f h = ∇(L_f h) · g — non-zero when the tail turns the vehicle: relative degree 2.
//!
//! The gradient of L_f h nests two forward-mode duals: the inner one (`Dual64`-like,
//! [`num_dual::Dual`]) differentiates h along f, the outer one (`DualSVec64<13>`) takes the
//! gradient in the 13 states.

use nalgebra::SVector;
use num_dual::{gradient, Dual, DualSVec64};

use crate::dynamics::{Controls, Model, State, N};
use crate::frames::{euler_from_rotation, rotation_from_quaternion};
use crate::scalar::{c, Scalar};

/// The Lie derivatives of the yaw at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RelativeDegree {
    /// L_g h = ∇h · ∂f/∂δ (1/s: rad/s of yaw rate per rad of tail angle); zero, as the tail
    /// does not enter the attitude kinematics.
    pub lg_h: f64,
    /// L_f h = ψ̇ (rad/s).
    pub lf_h: f64,
    /// L_g L_f h = ∂ψ̈/∂δ (1/s² per rad of tail angle).
    pub lg_lf_h: f64,
    /// The relative degree: 1 if L_g h ≠ 0, 2 if L_g h = 0 and L_g L_f h ≠ 0, none otherwise
    /// (zero meaning below `1e-12` of the scale of the terms).
    pub degree: Option<usize>,
}

/// The yaw ψ of a state (the generic Euler-angle extraction the simulator reports).
fn yaw<T: Scalar>(x: &[T; N]) -> T {
    let r = rotation_from_quaternion([x[3], x[4], x[5], x[6]]);
    euler_from_rotation(&r).2
}

/// L_f h at x: the derivative of ψ along the field, by one inner dual number.
pub(crate) fn lf_h<T: Scalar>(model: &Model, x: &[T; N], u: Controls<T>) -> T {
    let f = model.field_generic(x, u);
    let eps: Dual<T> = Dual::new(T::zero(), T::one());
    let xs: [Dual<T>; N] = std::array::from_fn(|i| Dual::from_re(x[i]) + eps * Dual::from_re(f[i]));
    yaw(&xs).eps
}

/// The Lie derivatives of y = ψ in the input δ at state `x` and controls `u` (SI).
pub fn yaw_relative_degree(model: &Model, x: &State, u: &Controls) -> RelativeDegree {
    let xs: [f64; N] = (*x).into();
    // g = ∂f/∂δ
    let (_, ju) = model.jacobian_controls(x, u);
    let g: SVector<f64, N> = ju.column(2).into_owned();
    let lift = || Controls { m0: c(u.m0), r_p1: c(u.r_p1), tail: c(u.tail) };
    let (_, grad_h) = gradient(|v: SVector<DualSVec64<N>, N>| yaw(&<[DualSVec64<N>; N]>::from(v)), &SVector::from(xs));
    let (lf, grad_lf) = gradient(|v: SVector<DualSVec64<N>, N>| lf_h(model, &<[DualSVec64<N>; N]>::from(v), lift()), &SVector::from(xs));
    let lg_h = grad_h.dot(&g);
    let lg_lf_h = grad_lf.dot(&g);
    let scale = grad_h.amax() * g.amax();
    let tiny = 1e-12 * scale.max(f64::MIN_POSITIVE);
    let degree = if lg_h.abs() > tiny {
        Some(1)
    } else if lg_lf_h.abs() > 1e-12 * (grad_lf.amax() * g.amax()).max(f64::MIN_POSITIVE) {
        Some(2)
    } else {
        None
    };
    RelativeDegree { lg_h, lf_h: lf, lg_lf_h, degree }
}
