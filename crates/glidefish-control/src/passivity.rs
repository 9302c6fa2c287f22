//! The passivity-based glide stabiliser of §6.2.1, eqs (6.21)–(6.30).
//!
//! For the approximated reduced model (6.22), dξ/dt_s = f(ξ,0,0) + g_r(ξ)u_δ, the output
//! y_r = (∂Φ/∂ξ) g_r(ξ) (6.24) makes the system passive with storage Φ (6.21); the law
//! u_δ = −φ(y_r) with φ(y) = (1/K_C) arctan(y) (6.27)–(6.28) adds −(1/K_C) y_r arctan(y_r)
//! to Φ̇ (6.29). Written out in the path states this is (6.30):
//!
//! ```text
//! u_δ = −(1/K_C) arctan( (K_Fδ/K_De) [ cosα_e sinθ̄_g (1+V̄)² + sinα_e (1+V̄)² ((1+V̄)² − cosθ̄_g) ] )
//! ```
//!
//! The minus sign of (6.27) is lost in the OCR of (6.30); with it a glide steeper than the
//! equilibrium (θ̄_g < 0) commands u_δ > 0, which raises α and the lift and pulls the path up.
//! |u_δ| < π/(2K_C): K_C ∈ (1, 10) bounds the command between 9° and 90° (§6.2.2).
//!
//! The law is generic over the scalar, so `crate::sagittal::closed_loop` linearises the
//! closed loop exactly with the same code that runs in simulation.
//!
//! **Warning.** The design model keeps u_δ only in the control force F_s and leaves out
//! its dominant effect through the angle of attack (α → α_e + u_δ, lift K_L u_δ V²). Whether
//! the full closed loop is stable depends on K_Fδ and K_C and must be checked on the full
//! model: with the printed K_Fδ = 29.5 it is not (see `docs/chapter6.md`).

use super::glide::{ControlError, GlideController, GlideMeasurement, SmoothLaw};
use core::fmt;

use crate::real::{math, Real};

/// The constants of (6.30): gain K_C, the model's K_Fδ and K_De, and the equilibrium.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PassivityDesign {
    /// K_C (dimensionless, > 0): larger means a smaller, gentler command.
    pub k_c: f64,
    /// K_Fδ the design assumes (kg/m/rad).
    pub k_fd: f64,
    /// K_De = K_D0 + K_D α_e² (kg/m).
    pub k_de: f64,
    /// Equilibrium speed (m/s), glide angle (rad) and angle of attack (rad).
    pub v_e: f64,
    pub theta_ge: f64,
    pub alpha_e: f64,
}

impl PassivityDesign {
    /// The design with gain `k_c` for a model with control-force coefficient `k_fd` (kg/m/rad)
    /// about an open-loop equilibrium (speed `v_e` m/s, glide angle `theta_ge` rad, angle of
    /// attack `alpha_e` rad, K_De = `k_de` kg/m). `crate::sagittal::closed_loop::passivity_design`
    /// fills these in from a solved sagittal model.
    pub fn new(k_c: f64, k_fd: f64, k_de: f64, v_e: f64, theta_ge: f64, alpha_e: f64) -> Result<Self, ControlError> {
        let bad = |field, value, allowed| Err(ControlError::InvalidSetting { field, value, allowed });
        if !(k_c > 0.0 && k_c.is_finite()) {
            return bad("k_c", k_c, "must be positive and finite");
        }
        if !k_fd.is_finite() {
            return bad("k_fd", k_fd, "must be finite (kg/m/rad)");
        }
        if !(k_de > 0.0 && k_de.is_finite()) {
            return bad("k_de", k_de, "must be positive (kg/m)");
        }
        if !(v_e > 0.0 && v_e.is_finite()) {
            return bad("v_e", v_e, "must be positive (m/s)");
        }
        if !(theta_ge.is_finite() && alpha_e.is_finite()) {
            return bad("theta_ge/alpha_e", if theta_ge.is_finite() { alpha_e } else { theta_ge }, "must be finite (rad)");
        }
        Ok(PassivityDesign { k_c, k_fd, k_de, v_e, theta_ge, alpha_e })
    }

    /// y_r of (6.24)/(6.30) at speed `v` (m/s) and glide angle `theta_g` (rad).
    pub fn passive_output<T: Real>(&self, v: T, theta_g: T) -> T {
        let s = v / self.v_e; // 1 + V̄
        let tb = theta_g - self.theta_ge; // θ̄_g
        let s2 = s * s;
        let (sa, ca) = (math::sin(self.alpha_e), math::cos(self.alpha_e));
        (tb.sin() * s2 * ca + s2 * (s2 - tb.cos()) * sa) * (self.k_fd / self.k_de)
    }

    /// The command u_δ (rad), eq (6.30).
    pub fn command<T: Real>(&self, v: T, theta_g: T) -> T {
        -(self.passive_output(v, theta_g).atan() / self.k_c)
    }

    /// The bound π/(2K_C) of |u_δ| (rad).
    pub fn max_command(&self) -> f64 {
        core::f64::consts::FRAC_PI_2 / self.k_c
    }
}

impl SmoothLaw for PassivityDesign {
    fn command<T: Real>(&self, v: T, theta_g: T) -> T {
        PassivityDesign::command(self, v, theta_g)
    }
}

/// The passivity law as a sampled controller (stateless between ticks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassivityController {
    pub design: PassivityDesign,
}

impl PassivityController {
    pub fn new(design: PassivityDesign) -> Self {
        PassivityController { design }
    }
}

impl GlideController for PassivityController {
    fn update(&mut self, m: &GlideMeasurement, _t: f64) -> f64 {
        self.design.command(m.speed, m.glide_angle)
    }
    fn name(&self) -> &'static str {
        "passivity"
    }
    fn describe(&self, out: &mut dyn fmt::Write) -> fmt::Result {
        write!(out, "passivity (K_C = {})", self.design.k_c)
    }
}
