//! Local stability of the closed loop with the PI baseline ([`crate::control::pid`]) on the
//! **full** model: the plant (6.6)–(6.9), the first-order actuator and the integrator state
//! of the PI law, linearised exactly by AD.
//!
//! The PI law is not memoryless, so [`super::closed_loop`] (which linearises u_δ = k(V, θ_g))
//! cannot take it; here the integrator z = ∫(θ_g − θ_g,ref) dt is a state of the loop:
//!
//! ```text
//! y = (V, θ_g, α, ω2, δ, z):  ẋ = f(x, δ)  (6.6)–(6.9),
//!                             δ̇ = (u − δ)/τ,   u = −K_p (θ_g − θ_g,ref) − K_i z,
//!                             ż = θ_g − θ_g,ref
//! ```
//!
//! (6 states; without the actuator u_δ = u and y has 5 states). The reference is the
//! glide angle of the equilibrium analysed, θ_g,ref = θ_ge, as in `sagittal run`; at the
//! equilibrium the error is zero and the integrator holds the value that keeps u_δ at its
//! equilibrium value, z_e = −u_δe/K_i (z_e = 0 about the open-loop equilibrium u_δe = 0).
//!
//! What is not in the linearisation: the saturation |u_δ| ≤ u_max and the conditional
//! integration (anti-windup) of [`PiController`](crate::control::pid::PiController). Both
//! are inactive in a neighbourhood of the equilibrium (u_δe = 0 lies strictly inside ±u_max,
//! and the integral is frozen only while the output is saturated), so they do not change
//! the local verdict; they do bound the motion far from it. The law is continuous here;
//! the simulated controller samples it (50 Hz by default), which this linearisation ignores,
//! as [`super::closed_loop`] does for the memoryless laws; [`super::sampled`] linearises the
//! sampled loop exactly. K_i must be positive: with K_i = 0
//! the integrator does not feed back and adds an eigenvalue 0 (analyse the P law instead).

use nalgebra::{SMatrix, SVector};
use num_dual::{jacobian, DualSVec64};

use super::closed_loop::{boundaries, Boundary, Criterion};
use super::model::{Equilibrium, SagittalModel, SagittalParams};
use super::SagittalError;
use crate::control::pid::PiLaw;
use crate::scalar::Scalar;
use crate::stability::{assess, Stability};

/// The closed loop with actuator and integrator, y = (V, θ_g, α, ω2, δ, z).
pub fn field_with_actuator<T: Scalar>(model: &SagittalModel, law: &PiLaw, tau: f64, y: &[T; 6]) -> [T; 6] {
    let f = model.field(&[y[0], y[1], y[2], y[3]], y[4]);
    let u = law.command(y[1], y[5]);
    [f[0], f[1], f[2], f[3], (u - y[4]) / tau, law.error(y[1])]
}

/// The closed loop with an ideal actuator, y = (V, θ_g, α, ω2, z): ẋ = f(x, u), ż = e.
pub fn field_without_actuator<T: Scalar>(model: &SagittalModel, law: &PiLaw, y: &[T; 5]) -> [T; 5] {
    let f = model.field(&[y[0], y[1], y[2], y[3]], law.command(y[1], y[4]));
    [f[0], f[1], f[2], f[3], law.error(y[1])]
}

/// The PI law about `eq`: reference θ_g,ref = θ_ge.
pub fn law_at(eq: &Equilibrium, k_p: f64, k_i: f64) -> PiLaw {
    PiLaw { k_p, k_i, reference: eq.x[1] }
}

/// The equilibrium of the loop with actuator: (x_e, δ_e = u_δe, z_e = −u_δe/K_i).
pub fn equilibrium_with_actuator(eq: &Equilibrium, law: &PiLaw) -> [f64; 6] {
    [eq.x[0], eq.x[1], eq.x[2], eq.x[3], eq.u_delta, -eq.u_delta / law.k_i]
}

/// The equilibrium of the loop without actuator: (x_e, z_e = −u_δe/K_i).
pub fn equilibrium_without_actuator(eq: &Equilibrium, law: &PiLaw) -> [f64; 5] {
    [eq.x[0], eq.x[1], eq.x[2], eq.x[3], -eq.u_delta / law.k_i]
}

/// Exact Jacobian (1/s) of [`field_with_actuator`] at its equilibrium.
pub fn jacobian_with_actuator(model: &SagittalModel, law: &PiLaw, tau: f64, eq: &Equilibrium) -> SMatrix<f64, 6, 6> {
    let (_, j) = jacobian(
        |yd: SVector<DualSVec64<6>, 6>| {
            let y: [DualSVec64<6>; 6] = yd.into();
            SVector::from(field_with_actuator(model, law, tau, &y))
        },
        &SVector::from(equilibrium_with_actuator(eq, law)),
    );
    j
}

/// Exact Jacobian (1/s) of [`field_without_actuator`] at its equilibrium.
pub fn jacobian_without_actuator(model: &SagittalModel, law: &PiLaw, eq: &Equilibrium) -> SMatrix<f64, 5, 5> {
    let (_, j) = jacobian(
        |yd: SVector<DualSVec64<5>, 5>| {
            let y: [DualSVec64<5>; 5] = yd.into();
            SVector::from(field_without_actuator(model, law, &y))
        },
        &SVector::from(equilibrium_without_actuator(eq, law)),
    );
    j
}

/// The PI closed loop linearised about one equilibrium.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PiLoopAnalysis {
    /// "PI (K_p = …, K_i = … 1/s)".
    pub law: String,
    pub k_p: f64,
    /// K_i (1/s).
    pub k_i: f64,
    pub params: SagittalParams,
    pub equilibrium: Equilibrium,
    /// Full model with the actuator lag and the integrator (6 states; 5 if τ = 0), 1/s.
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::stability"))]
    pub with_actuator: Stability,
    /// Full model, ideal actuator, with the integrator (5 states), 1/s.
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::stability"))]
    pub without_actuator: Stability,
}

impl PiLoopAnalysis {
    /// The spectral abscissa (1/s) a boundary search follows; the block tests of §6.2.2 are
    /// defined for the 4-state memoryless loop only.
    pub fn abscissa(&self, criterion: Criterion) -> Result<f64, SagittalError> {
        match criterion {
            Criterion::WithActuator => Ok(self.with_actuator.spectral_abscissa),
            Criterion::WithoutActuator => Ok(self.without_actuator.spectral_abscissa),
            Criterion::Blocks => Err(SagittalError::InvalidSetting {
                field: "criterion",
                value: f64::NAN,
                allowed: "the 2x2 block tests of §6.2.2 apply to memoryless laws only; use the full loop with or without actuator",
            }),
        }
    }
}

pub(super) fn check_gains(k_p: f64, k_i: f64) -> Result<(), SagittalError> {
    if !(k_p.is_finite() && k_p >= 0.0) {
        return Err(SagittalError::InvalidSetting { field: "k_p", value: k_p, allowed: "must be finite and ≥ 0 (rad/rad)" });
    }
    if !(k_i.is_finite() && k_i > 0.0) {
        return Err(SagittalError::InvalidSetting {
            field: "k_i",
            value: k_i,
            allowed: "must be positive and finite (1/s); with K_i = 0 the integrator adds an uncontrolled eigenvalue 0: analyse the P law",
        });
    }
    Ok(())
}

/// Analyse the PI law with gains `k_p` (rad/rad), `k_i` (1/s) on `model` about `eq`
/// (reference θ_ge).
pub fn analyse(model: &SagittalModel, eq: &Equilibrium, k_p: f64, k_i: f64) -> Result<PiLoopAnalysis, SagittalError> {
    check_gains(k_p, k_i)?;
    let law = law_at(eq, k_p, k_i);
    let tau = model.p.actuator_tau;
    let without = assess(&jacobian_without_actuator(model, &law, eq))?;
    let with = if tau > 0.0 { assess(&jacobian_with_actuator(model, &law, tau, eq))? } else { without.clone() };
    Ok(PiLoopAnalysis {
        law: format!("PI (K_p = {k_p}, K_i = {k_i} 1/s)"),
        k_p,
        k_i,
        params: model.p,
        equilibrium: *eq,
        with_actuator: with,
        without_actuator: without,
    })
}

/// [`analyse`] about the open-loop equilibrium of `params`.
pub fn analyse_params(params: &SagittalParams, k_p: f64, k_i: f64) -> Result<PiLoopAnalysis, SagittalError> {
    let model = SagittalModel::new(*params)?;
    let eq = model.equilibrium()?;
    analyse(&model, &eq, k_p, k_i)
}

/// Stability boundaries of the PI loop in K_i ∈ [lo, hi] (1/s, log-spaced scan then
/// bisection to 1e-10 relative) at proportional gain `k_p`.
pub fn ki_boundaries(params: &SagittalParams, k_p: f64, criterion: Criterion, lo: f64, hi: f64, n: usize) -> Result<Vec<Boundary>, SagittalError> {
    check_range("K_i range", lo, hi)?;
    let model = SagittalModel::new(*params)?;
    let eq = model.equilibrium()?;
    boundaries(|k_i| analyse(&model, &eq, k_p, k_i)?.abscissa(criterion), lo, hi, n, true, 1e-10)
}

/// Stability boundaries of the PI loop in K_p ∈ [lo, hi] (rad/rad) at integral gain `k_i`.
pub fn kp_boundaries(params: &SagittalParams, k_i: f64, criterion: Criterion, lo: f64, hi: f64, n: usize) -> Result<Vec<Boundary>, SagittalError> {
    if !(lo >= 0.0 && hi > lo && hi.is_finite()) {
        return Err(SagittalError::InvalidSetting { field: "K_p range", value: lo, allowed: "need 0 ≤ lo < hi < ∞" });
    }
    let model = SagittalModel::new(*params)?;
    let eq = model.equilibrium()?;
    boundaries(|k_p| analyse(&model, &eq, k_p, k_i)?.abscissa(criterion), lo, hi, n, lo > 0.0, 1e-10)
}

pub(super) fn check_range(field: &'static str, lo: f64, hi: f64) -> Result<(), SagittalError> {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Err(SagittalError::InvalidSetting { field, value: lo, allowed: "need 0 < lo < hi < ∞ (log-spaced scan)" });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_loop_is_at_rest_at_its_equilibrium_and_has_the_integrator_state() {
        let m = SagittalModel::chapter6();
        let eq = m.equilibrium().unwrap();
        let law = law_at(&eq, 0.5, 0.1);
        let y = equilibrium_with_actuator(&eq, &law);
        assert!(field_with_actuator(&m, &law, 0.01, &y).iter().all(|v| v.abs() < 1e-12));
        let j = jacobian_with_actuator(&m, &law, 0.01, &eq);
        // ż = θ_g − θ_ge: row 5 is e_θg; δ̇ depends on z through −K_i/τ
        assert_eq!(j.row(5).iter().copied().collect::<Vec<_>>(), vec![0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
        assert!((j[(4, 5)] + 0.1 / 0.01).abs() < 1e-12 && (j[(4, 1)] + 0.5 / 0.01).abs() < 1e-12);
        // K_i = 0 is refused, and Blocks is not a PI criterion
        assert!(analyse(&m, &eq, 0.5, 0.0).is_err());
        assert!(analyse(&m, &eq, 0.5, 0.1).unwrap().abscissa(Criterion::Blocks).is_err());
    }

    #[test]
    fn a_held_equilibrium_puts_the_integrator_where_it_holds_the_command() {
        // about an equilibrium held by u_δe ≠ 0 the integrator holds z_e = −u_δe/K_i
        let m = SagittalModel::chapter6();
        let eq = m.equilibrium_at(0.02, &Default::default()).unwrap();
        let law = law_at(&eq, 0.5, 0.1);
        let y = equilibrium_with_actuator(&eq, &law);
        assert!((law.command(y[1], y[5]) - 0.02).abs() < 1e-15);
        assert!(field_with_actuator(&m, &law, 0.01, &y).iter().all(|v| v.abs() < 1e-10));
    }
}
