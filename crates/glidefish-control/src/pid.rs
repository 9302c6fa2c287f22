//! Baselines for glide stabilisation (§6.4.3): open loop, and P and PI laws on the
//! glide-angle error with saturation and anti-windup.
//!
//! The dissertation compares P and PI controllers experimentally (Figs 6.17–6.20, K_p = 2
//! and 3) but prints neither the law nor the units of the gains. Here, with the error
//! `e = θ_g − θ_g,ref` (rad),
//!
//! ```text
//! P:   u_δ = sat(−K_p e)
//! PI:  u_δ = sat(−K_p e − K_i ∫e dt)
//! ```
//!
//! with `sat` clipping to ±u_max (rad). The minus sign makes a glide steeper than the
//! reference (e < 0) command u_δ > 0, the direction that raises the path (as the
//! passivity law does). Anti-windup is conditional integration: the integral is frozen while
//! the output is saturated and integrating would drive it further into saturation.
//! Defaults ([`PiGains::default`]): K_p = 0.5 rad/rad, K_i = 0 for P; [`PiGains::default_pi`]
//! K_i = 0.1 1/s; u_max = 45° (the passivity law's bound at K_C = 2, so that comparisons share
//! the same authority). The experiments' K_p = 2 and 3 (Figs 6.17–6.20) act on the tail angle
//! δ in units the dissertation does not give (u_δ = K_uδ δ with K_uδ unprinted); as a gain on
//! u_δ, K_p = 2 makes the full Chapter 6 closed loop unstable (the linear boundary is near
//! K_p ≈ 1.4 with K_Fδ = 2.95, see `sagittal::closed_loop::kp_boundaries`), so the default
//! is a stable gain whose small-signal slope is close to the passivity law's at K_C = 2 with
//! K_Fδ = 2.95 (K_Fδ cosα_e/(K_C K_De) ≈ 0.44).

use super::glide::{ControlError, GlideController, GlideMeasurement, SmoothLaw};
use core::fmt;

use crate::real::Real;

/// Gains and limit of the P/PI laws.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PiGains {
    /// Proportional gain K_p (rad of u_δ per rad of glide-angle error).
    pub k_p: f64,
    /// Integral gain K_i (1/s).
    pub k_i: f64,
    /// Saturation |u_δ| ≤ u_max (rad).
    pub u_max: f64,
}

impl Default for PiGains {
    /// The P baseline: K_p = 0.5, K_i = 0, u_max = 45°.
    fn default() -> Self {
        PiGains { k_p: 0.5, k_i: 0.0, u_max: 45f64.to_radians() }
    }
}

impl PiGains {
    /// The PI baseline: K_p = 0.5, K_i = 0.1 1/s, u_max = 45°.
    pub fn default_pi() -> Self {
        PiGains { k_i: 0.1, ..Default::default() }
    }

    pub fn validate(&self) -> Result<(), ControlError> {
        if !(self.k_p.is_finite() && self.k_p >= 0.0) {
            return Err(ControlError::InvalidSetting { field: "k_p", value: self.k_p, allowed: "must be finite and ≥ 0" });
        }
        if !(self.k_i.is_finite() && self.k_i >= 0.0) {
            return Err(ControlError::InvalidSetting { field: "k_i", value: self.k_i, allowed: "must be finite and ≥ 0 (1/s)" });
        }
        if !(self.u_max.is_finite() && self.u_max > 0.0) {
            return Err(ControlError::InvalidSetting { field: "u_max", value: self.u_max, allowed: "must be positive (rad)" });
        }
        Ok(())
    }
}

fn sat<T: Real>(x: T, lim: f64) -> T {
    if x.value() > lim {
        T::lift(lim)
    } else if x.value() < -lim {
        T::lift(-lim)
    } else {
        x
    }
}

/// The memoryless P law `u_δ = sat(−K_p (θ_g − θ_g,ref))`, generic so that the closed loop
/// can be linearised exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProportionalLaw {
    pub k_p: f64,
    pub u_max: f64,
    /// θ_g,ref (rad).
    pub reference: f64,
}

impl SmoothLaw for ProportionalLaw {
    fn command<T: Real>(&self, _v: T, theta_g: T) -> T {
        sat(-((theta_g - self.reference) * self.k_p), self.u_max)
    }
}

/// The PI law without its limits, `u_δ = −K_p (θ_g − θ_g,ref) − K_i z` with the integrator
/// state `z = ∫(θ_g − θ_g,ref) dt`, generic over the scalar: [`PiController`] evaluates it at
/// every sample, and `sagittal::pi_loop` differentiates it (by AD) to linearise the closed
/// loop with the integrator as a state. Saturation and anti-windup are not part of it: they
/// are inactive about an equilibrium inside ±u_max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiLaw {
    /// K_p (rad/rad).
    pub k_p: f64,
    /// K_i (1/s).
    pub k_i: f64,
    /// θ_g,ref (rad).
    pub reference: f64,
}

impl PiLaw {
    /// ż = e = θ_g − θ_g,ref (rad), what the integrator integrates.
    pub fn error<T: Real>(&self, theta_g: T) -> T {
        theta_g - self.reference
    }
    /// The unsaturated command −K_p e − K_i z (rad) for the integrator state `z` (rad·s).
    pub fn command<T: Real>(&self, theta_g: T, z: T) -> T {
        -(self.error(theta_g) * self.k_p + z * self.k_i)
    }
}

/// P or PI controller on the glide-angle error, sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct PiController {
    pub gains: PiGains,
    /// θ_g,ref (rad), normally the open-loop equilibrium glide angle.
    pub reference: f64,
    integral: f64,
    last_t: Option<f64>,
}

impl PiController {
    pub fn new(gains: PiGains, reference: f64) -> Result<Self, ControlError> {
        gains.validate()?;
        Ok(PiController { gains, reference, integral: 0.0, last_t: None })
    }

    /// ∫e dt so far (rad·s).
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// Put the controller in a given state: the integral (rad·s) and the time of the last
    /// update (s; `None`: the next update is the first, which does not integrate). With
    /// `last_t = Some(t − T)` the next update at t integrates e·T, as every update after the
    /// first does.
    pub fn set_state(&mut self, integral: f64, last_t: Option<f64>) {
        self.integral = integral;
        self.last_t = last_t;
    }
}

impl GlideController for PiController {
    fn update(&mut self, m: &GlideMeasurement, t: f64) -> f64 {
        let g = self.gains;
        let law = PiLaw { k_p: g.k_p, k_i: g.k_i, reference: self.reference };
        let e = law.error(m.glide_angle);
        let dt = self.last_t.map_or(0.0, |t0| (t - t0).max(0.0));
        self.last_t = Some(t);
        let unsat = |i: f64| law.command(m.glide_angle, i);
        let candidate = self.integral + e * dt;
        let u_new = unsat(candidate);
        // conditional integration: do not integrate further into saturation
        let winding = u_new.abs() > g.u_max && (u_new.signum() == (-g.k_i * e).signum());
        if !winding {
            self.integral = candidate;
        }
        unsat(self.integral).clamp(-g.u_max, g.u_max)
    }
    fn reset(&mut self) {
        self.integral = 0.0;
        self.last_t = None;
    }
    fn name(&self) -> &'static str {
        if self.gains.k_i == 0.0 {
            "P"
        } else {
            "PI"
        }
    }
    fn describe(&self, out: &mut dyn fmt::Write) -> fmt::Result {
        if self.gains.k_i == 0.0 {
            write!(out, "P (K_p = {})", self.gains.k_p)
        } else {
            write!(out, "PI (K_p = {}, K_i = {} 1/s)", self.gains.k_p, self.gains.k_i)
        }
    }
}

/// Open loop: a constant command (rad), normally 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OpenLoop {
    pub u_delta: f64,
}

impl GlideController for OpenLoop {
    fn update(&mut self, _m: &GlideMeasurement, _t: f64) -> f64 {
        self.u_delta
    }
    fn name(&self) -> &'static str {
        "open loop"
    }
    fn describe(&self, out: &mut dyn fmt::Write) -> fmt::Result {
        if self.u_delta == 0.0 {
            out.write_str("open loop")
        } else {
            write!(out, "open loop (u_δ = {:.3}°)", self.u_delta.to_degrees())
        }
    }
}

impl SmoothLaw for OpenLoop {
    fn command<T: Real>(&self, _v: T, _theta_g: T) -> T {
        T::lift(self.u_delta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(tg: f64) -> GlideMeasurement {
        GlideMeasurement { speed: 0.24, glide_angle: tg }
    }

    #[test]
    fn p_law_sign_and_saturation() {
        let mut p = PiController::new(PiGains { k_p: 2.0, ..Default::default() }, 0.0).unwrap();
        assert!((p.update(&m(-0.1), 0.0) - 0.2).abs() < 1e-15);
        assert!((p.update(&m(-2.0), 0.1) - 45f64.to_radians()).abs() < 1e-15);
    }

    #[test]
    fn pi_integrates_and_does_not_wind_up() {
        let g = PiGains { k_p: 1.0, k_i: 1.0, u_max: 0.5 };
        let mut pi = PiController::new(g, 0.0).unwrap();
        // small constant error: integral grows linearly
        for k in 0..=10 {
            pi.update(&m(-0.01), k as f64 * 0.1);
        }
        assert!((pi.integral() + 0.01).abs() < 1e-12, "{}", pi.integral());
        // large error saturates; the integral stays frozen
        let i0 = pi.integral();
        for k in 11..100 {
            assert_eq!(pi.update(&m(-1.0), k as f64 * 0.1), 0.5);
        }
        assert_eq!(pi.integral(), i0);
        // back inside: integrates again
        pi.update(&m(0.01), 10.0);
        assert!(pi.integral() > i0);
        pi.reset();
        assert_eq!(pi.integral(), 0.0);
    }
}
