//! The 4-state sagittal model (6.1)–(6.9), the Chapter 6 parameters, the equilibrium and the
//! exact linearisation.
//!
//! State `x = (V, θ_g, α, ω2)` (m/s, rad, rad, rad/s); input `u_δ`, the effective angle of
//! attack the control surface contributes (rad; `u_δ = K_uδ δ` with a scale K_uδ the
//! dissertation does not print, so the tail angle δ itself never appears here).

use nalgebra::{SMatrix, SVector};
use num_dual::{jacobian, DualSVec64};

use super::SagittalError;
use crate::equilibrium::newton::{self, NewtonOptions, NewtonReport, System};
use crate::scalar::{c, Scalar};

/// Parameters of the sagittal model, SI. Hydrodynamic coefficients are dimensional
/// (force = K·V², moment = K·V²), as in §6.1.1.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SagittalParams {
    /// m = m1 = m3: body plus added mass, equal along Ox_b and Oz_b (kg).
    pub m: f64,
    /// J2: inertia about Oy_b including added inertia (kg·m²).
    pub j2: f64,
    /// Lift coefficients, L = (K_L0 + K_L α)V² (6.1) (kg/m, kg/m/rad).
    pub k_l0: f64,
    pub k_l: f64,
    /// Drag coefficients, D = (K_D0 + K_D α²)V² (6.2) (kg/m, kg/m/rad²).
    pub k_d0: f64,
    pub k_d: f64,
    /// Pitch damping K_q in M2 = (K_M0 + K_M α + K_q ω2)V² (6.4) (kg·s).
    pub k_q: f64,
    /// Pitch-moment coefficients K_M0, K_M (6.4) (kg, kg/rad). The control moment (6.5) is
    /// M_δ = −K_M u_δ V², so that the quasi-steady angle of attack is α_e + u_δ.
    pub k_m0: f64,
    pub k_m: f64,
    /// Control-force coefficient K_Fδ in F_s = K_Fδ u_δ V² (6.3) (kg/m/rad).
    pub k_fd: f64,
    /// Excess mass m0 = m − m_v (negative buoyancy) (kg).
    pub m0: f64,
    /// Gravity (m/s²).
    pub g: f64,
    /// Time constant of the first-order control-surface actuator (s); 0 = ideal.
    pub actuator_tau: f64,
}

impl SagittalParams {
    /// The simulation parameters of §6.2.3 with the OCR's lost decimal points restored:
    /// the OCR prints K_L = 3036 and K_D = 2828; only K_L = 303.6 with K_D = 282.8
    /// reproduces the quoted equilibrium (V_e ≈ 0.24 m/s, θ_ge ≈ −22.5°, α_e ≈ 1.52°).
    /// K_Fδ = 29.5 as printed ("& = 29.5"): with it the full closed loop is **not** locally
    /// stable for the K_C the dissertation simulates (see [`super::closed_loop`]);
    /// [`Self::K_FD_DECIMAL_VARIANT`] is the misplaced-decimal candidate 2.95.
    /// g is not printed: 9.81 m/s² reproduces the quoted equilibrium. The actuator is the
    /// first-order 10 ms lag of §6.2.3.
    pub const CHAPTER6: SagittalParams = SagittalParams {
        m: 10.0,
        j2: 0.08,
        k_l0: 0.0,
        k_l: 303.6,
        k_d0: 3.15,
        k_d: 282.8,
        k_q: -0.8,
        k_m0: 0.39,
        k_m: -14.7,
        k_fd: Self::K_FD_PRINTED,
        m0: 0.05,
        g: 9.81,
        actuator_tau: 0.010,
    };

    /// K_Fδ as printed in §6.2.3 (kg/m).
    pub const K_FD_PRINTED: f64 = 29.5;
    /// The misplaced-decimal variant of K_Fδ (kg/m): with it the K_C range (1, 10) of §6.2.2
    /// gives a stable full closed loop.
    pub const K_FD_DECIMAL_VARIANT: f64 = 2.95;

    /// The same parameters with another K_Fδ.
    pub fn with_k_fd(mut self, k_fd: f64) -> Self {
        self.k_fd = k_fd;
        self
    }

    /// The same parameters with another actuator time constant (s).
    pub fn with_actuator_tau(mut self, tau: f64) -> Self {
        self.actuator_tau = tau;
        self
    }

    /// Check signs and finiteness.
    pub fn validate(&self) -> Result<(), SagittalError> {
        let checks: [(&'static str, f64, bool, &'static str); 13] = [
            ("m", self.m, self.m > 0.0, "must be positive (kg)"),
            ("j2", self.j2, self.j2 > 0.0, "must be positive (kg·m²)"),
            ("k_l0", self.k_l0, true, "must be finite (kg/m)"),
            ("k_l", self.k_l, self.k_l > 0.0, "must be positive (kg/m/rad)"),
            ("k_d0", self.k_d0, self.k_d0 > 0.0, "must be positive (kg/m)"),
            ("k_d", self.k_d, self.k_d >= 0.0, "must be non-negative (kg/m/rad²)"),
            ("k_q", self.k_q, self.k_q < 0.0, "must be negative: pitch damping (kg·s)"),
            ("k_m0", self.k_m0, true, "must be finite (kg)"),
            ("k_m", self.k_m, self.k_m < 0.0, "must be negative: statically stable pitch (kg/rad)"),
            ("k_fd", self.k_fd, true, "must be finite (kg/m/rad)"),
            ("m0", self.m0, self.m0 != 0.0, "must be non-zero: a glider needs net buoyancy (kg)"),
            ("g", self.g, self.g > 0.0, "must be positive (m/s²)"),
            ("actuator_tau", self.actuator_tau, self.actuator_tau >= 0.0, "must be non-negative (s)"),
        ];
        for (field, value, ok, allowed) in checks {
            if !value.is_finite() || !ok {
                return Err(SagittalError::InvalidParameter { field, value, allowed });
            }
        }
        Ok(())
    }
}

impl Default for SagittalParams {
    fn default() -> Self {
        Self::CHAPTER6
    }
}

/// A validated sagittal model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SagittalModel {
    pub p: SagittalParams,
}

/// A solved equilibrium of (6.6)–(6.9) at a constant `u_δ`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Equilibrium {
    /// (V_e, θ_ge, α_e, ω2e) (m/s, rad, rad, rad/s).
    pub x: [f64; 4],
    /// The constant input it holds at (rad).
    pub u_delta: f64,
    /// K_De = K_D0 + K_D α_e², K_Le = K_L0 + K_L α_e (kg/m).
    pub k_de: f64,
    pub k_le: f64,
    /// Newton diagnostics.
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::newton"))]
    pub newton: NewtonReport<4>,
}

impl Equilibrium {
    pub fn speed(&self) -> f64 {
        self.x[0]
    }
    pub fn glide_angle(&self) -> f64 {
        self.x[1]
    }
    pub fn alpha(&self) -> f64 {
        self.x[2]
    }
    /// Pitch θ_e = θ_ge + α_e (rad).
    pub fn pitch(&self) -> f64 {
        self.x[1] + self.x[2]
    }
}

struct EquilibriumEquations<'a> {
    model: &'a SagittalModel,
    u: f64,
}

impl System<4> for EquilibriumEquations<'_> {
    fn residual<T: Scalar>(&self, x: &[T; 4]) -> [T; 4] {
        self.model.field(x, c(self.u))
    }
    fn normalise(&self, x: &mut [f64; 4]) {
        x[1] = crate::equilibrium::wrap_angle(x[1]);
        x[2] = crate::equilibrium::wrap_angle(x[2]);
    }
}

impl SagittalModel {
    pub fn new(p: SagittalParams) -> Result<Self, SagittalError> {
        p.validate()?;
        Ok(SagittalModel { p })
    }

    /// The Chapter 6 model with K_Fδ as printed.
    pub fn chapter6() -> Self {
        SagittalModel { p: SagittalParams::CHAPTER6 }
    }

    /// Lift (6.1), drag (6.2), control force (6.3) and hydrodynamic plus control pitch
    /// moment (6.4)+(6.5) at speed `v`, angle of attack `alpha`, pitch rate `w2`, input `u`.
    #[inline(always)]
    pub fn loads<T: Scalar>(&self, v: T, alpha: T, w2: T, u: T) -> [T; 4] {
        let p = &self.p;
        let v2 = v * v;
        let lift = v2 * (alpha * p.k_l + p.k_l0); // (6.1)
        let drag = v2 * (alpha * alpha * p.k_d + p.k_d0); // (6.2)
        let fs = v2 * u * p.k_fd; // (6.3)
        let m2 = v2 * (alpha * p.k_m + w2 * p.k_q + p.k_m0); // (6.4)
        let md = -(v2 * u * p.k_m); // (6.5)
        [lift, drag, fs, m2 + md]
    }

    /// The vector field (6.6)–(6.9): ẋ for `x = (V, θ_g, α, ω2)` and input `u_δ`.
    #[inline(always)]
    pub fn field<T: Scalar>(&self, x: &[T; 4], u: T) -> [T; 4] {
        let p = &self.p;
        let (v, tg, alpha, w2) = (x[0], x[1], x[2], x[3]);
        let [lift, drag, fs, moment] = self.loads(v, alpha, w2, u);
        let (sg, cg) = tg.sin_cos();
        let (sa, ca) = alpha.sin_cos();
        let w = c::<T>(p.m0 * p.g);
        let vdot = -(w * sg + drag - fs * sa) / p.m; // (6.6)
        let tgdot = (-(w * cg) + lift + fs * ca) / (v * p.m); // (6.7)
        let adot = w2 - tgdot; // (6.8)
        let wdot = moment / p.j2; // (6.9)
        [vdot, tgdot, adot, wdot]
    }

    /// ẋ in f64.
    pub fn field_f64(&self, x: &[f64; 4], u: f64) -> [f64; 4] {
        self.field(x, u)
    }

    /// The equilibrium relations printed after (6.9) for u_δ = 0:
    /// α_e = −K_M0/K_M, θ_ge = −arctan(K_De/K_Le), ω2e = 0,
    /// V_e = (m0 g / √(K_De² + K_Le²))^½.
    pub fn closed_form_equilibrium(&self) -> [f64; 4] {
        let p = &self.p;
        let alpha = -p.k_m0 / p.k_m;
        let k_de = p.k_d0 + p.k_d * alpha * alpha;
        let k_le = p.k_l0 + p.k_l * alpha;
        // m0 g sinθ_g = −K_De V², m0 g cosθ_g = K_Le V² (the V̇ = 0 and θ̇_g = 0 balances).
        let theta_g = (-k_de * p.m0.signum()).atan2(k_le * p.m0.signum());
        let v = (p.m0.abs() * p.g / k_de.hypot(k_le)).sqrt();
        [v, theta_g, alpha, 0.0]
    }

    /// The open-loop equilibrium (u_δ = 0), solved by Newton from the closed form.
    pub fn equilibrium(&self) -> Result<Equilibrium, SagittalError> {
        self.equilibrium_at(0.0, &NewtonOptions::default())
    }

    /// The equilibrium held by a constant input `u_δ` (rad).
    pub fn equilibrium_at(&self, u_delta: f64, opts: &NewtonOptions) -> Result<Equilibrium, SagittalError> {
        let mut x0 = self.closed_form_equilibrium();
        x0[2] += u_delta;
        let r = newton::solve(&EquilibriumEquations { model: self, u: u_delta }, x0, opts)?;
        if !(r.x[0] > 0.0) {
            return Err(SagittalError::NotGliding { speed: r.x[0] });
        }
        let a = r.x[2];
        let p = &self.p;
        Ok(Equilibrium {
            x: r.x,
            u_delta,
            k_de: p.k_d0 + p.k_d * a * a,
            k_le: p.k_l0 + p.k_l * a,
            newton: r,
        })
    }

    /// Exact Jacobians ∂f/∂x (4×4) and ∂f/∂u_δ (4×1) at (x, u), by forward-mode AD.
    pub fn linearise(&self, x: &[f64; 4], u: f64) -> (SMatrix<f64, 4, 4>, SVector<f64, 4>) {
        let (_, a) = jacobian(
            |xd: SVector<DualSVec64<4>, 4>| {
                let xa: [DualSVec64<4>; 4] = xd.into();
                SVector::from(self.field(&xa, c(u)))
            },
            &SVector::from(*x),
        );
        let (_, b) = jacobian(
            |ud: SVector<DualSVec64<1>, 1>| {
                let xa: [DualSVec64<1>; 4] = x.map(c);
                SVector::from(self.field(&xa, ud[0]))
            },
            &SVector::from([u]),
        );
        (a, SVector::from(b.column(0).into_owned()))
    }
}
