//! The non-dimensional singular-perturbation form of §6.1.2, eqs (6.10)–(6.20), the
//! Lyapunov function and passivity output of §6.2.1 (6.21)–(6.25), and the closed-loop
//! Jacobian (6.32) as printed.
//!
//! New states (6.10)–(6.13), about the open-loop equilibrium (V_e, θ_ge, α_e, 0):
//! `V̄ = (V − V_e)/V_e`, `θ̄_g = θ_g − θ_ge`, `ᾱ = α − α_e`, `ω̄2 = (K_q/K_M) ω2`, and
//! non-dimensional time `t_s = t/T_s` with
//!
//! * `T_s = m/(K_De V_e)` (s),
//! * `ε1 = K_q/(K_M T_s)` (the α equation's small parameter),
//! * `ε2 = −J2/(K_q V_e² T_s)` (the ω̄2 equation's),
//! * `μ = max(ε1, ε2)`.
//!
//! The OCR of the definitions of ε1, ε2 and ω̄2 is garbled; the forms above are the only
//! ones for which (6.12)–(6.13) as printed follow from (6.8)–(6.9) (checked in
//! `tests/sagittal.rs` against the dimensional model at random states to 1e-12).

use nalgebra::{SMatrix, SVector};
use num_dual::{jacobian, DualSVec64};

use super::model::{Equilibrium, SagittalModel, SagittalParams};
use crate::scalar::{c, Scalar};

/// The scaling of §6.1.2 about an open-loop equilibrium, with the small parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Scaling {
    pub p: SagittalParams,
    /// Equilibrium speed (m/s), glide angle (rad), angle of attack (rad).
    pub v_e: f64,
    pub theta_ge: f64,
    pub alpha_e: f64,
    /// K_De = K_D0 + K_D α_e², K_Le = K_L0 + K_L α_e (kg/m).
    pub k_de: f64,
    pub k_le: f64,
    /// Time scale T_s = m/(K_De V_e) (s).
    pub t_s: f64,
    /// ε1 = K_q/(K_M T_s), ε2 = −J2/(K_q V_e² T_s), μ = max(ε1, ε2) (dimensionless).
    pub eps1: f64,
    pub eps2: f64,
    pub mu: f64,
}

impl Scaling {
    /// The scaling about `eq` (normally the open-loop equilibrium, u_δ = 0).
    pub fn new(model: &SagittalModel, eq: &Equilibrium) -> Self {
        let p = model.p;
        let (v_e, theta_ge, alpha_e) = (eq.x[0], eq.x[1], eq.x[2]);
        let (k_de, k_le) = (eq.k_de, eq.k_le);
        let t_s = p.m / (k_de * v_e);
        let eps1 = p.k_q / (p.k_m * t_s);
        let eps2 = -p.j2 / (p.k_q * v_e * v_e * t_s);
        Scaling { p, v_e, theta_ge, alpha_e, k_de, k_le, t_s, eps1, eps2, mu: eps1.max(eps2) }
    }

    /// Dimensional state (V, θ_g, α, ω2) → (V̄, θ̄_g, ᾱ, ω̄2), eq (6.13)'s definitions.
    pub fn to_nondim(&self, x: &[f64; 4]) -> [f64; 4] {
        [(x[0] - self.v_e) / self.v_e, x[1] - self.theta_ge, x[2] - self.alpha_e, x[3] * self.p.k_q / self.p.k_m]
    }

    /// (V̄, θ̄_g, ᾱ, ω̄2) → (V, θ_g, α, ω2).
    pub fn to_dim<T: Scalar>(&self, z: &[T; 4]) -> [T; 4] {
        [(z[0] + 1.0) * self.v_e, z[1] + self.theta_ge, z[2] + self.alpha_e, z[3] * (self.p.k_m / self.p.k_q)]
    }

    /// A dimensional time derivative ẋ → dz/dt_s.
    pub fn rate_to_nondim(&self, xdot: &[f64; 4]) -> [f64; 4] {
        let ts = self.t_s;
        [ts * xdot[0] / self.v_e, ts * xdot[1], ts * xdot[2], ts * xdot[3] * self.p.k_q / self.p.k_m]
    }

    /// Hydrodynamic loads in the scaled variables, (6.14)–(6.17): (D, L, F_s).
    #[inline(always)]
    fn loads<T: Scalar>(&self, z: &[T; 4], u: T) -> [T; 3] {
        let p = &self.p;
        let s2 = (z[0] + 1.0) * (z[0] + 1.0) * (self.v_e * self.v_e);
        let a = z[2] + self.alpha_e;
        let d = s2 * (a * a * p.k_d + p.k_d0); // (6.14)
        let l = s2 * (a * p.k_l + p.k_l0); // (6.15)
        let fs = s2 * u * p.k_fd; // (6.17)
        [d, l, fs]
    }

    /// The path equations f(ξ, η, u_δ) of (6.18): (dV̄/dt_s, dθ̄_g/dt_s), eqs (6.10)–(6.11).
    #[inline(always)]
    pub fn slow<T: Scalar>(&self, z: &[T; 4], u: T) -> [T; 2] {
        let p = &self.p;
        let [d, l, fs] = self.loads(z, u);
        let (sg, cg) = (z[1] + self.theta_ge).sin_cos();
        let (sa, ca) = (z[2] + self.alpha_e).sin_cos();
        let w = c::<T>(p.m0 * p.g);
        let kv2 = self.k_de * self.v_e * self.v_e;
        let dv = -(w * sg + d - fs * sa) / kv2; // (6.10)
        let dtg = (-(w * cg) + l + fs * ca) / ((z[0] + 1.0) * kv2); // (6.11)
        [dv, dtg]
    }

    /// The fast right-hand sides g(ξ, η, ε, u_δ) of (6.19):
    /// `ε1 dᾱ/dt_s = g1 = ω̄2 − ε1 dθ̄_g/dt_s` (6.12) and
    /// `ε2 dω̄2/dt_s = g2 = −(ᾱ + ω̄2 − u_δ)(1 + V̄)²` (6.13).
    ///
    /// (6.13) as printed uses K_M0 + K_M α_e = 0, which holds at the u_δ = 0 equilibrium;
    /// the residual `(K_M0 + K_M α_e)/K_M` of the solved equilibrium (≈ 1e-17) is kept in g2
    /// so that the form is exact.
    #[inline(always)]
    pub fn fast<T: Scalar>(&self, z: &[T; 4], u: T) -> [T; 2] {
        let p = &self.p;
        let [_, dtg] = self.slow(z, u);
        let offset = (p.k_m0 + p.k_m * self.alpha_e) / p.k_m;
        let g1 = z[3] - dtg * self.eps1; // (6.12)
        let g2 = -((z[2] + z[3] - u + offset) * (z[0] + 1.0) * (z[0] + 1.0)); // (6.13)
        [g1, g2]
    }

    /// The full non-dimensional field dz/dt_s for z = (V̄, θ̄_g, ᾱ, ω̄2), (6.10)–(6.13).
    #[inline(always)]
    pub fn field<T: Scalar>(&self, z: &[T; 4], u: T) -> [T; 4] {
        let [dv, dtg] = self.slow(z, u);
        let [g1, g2] = self.fast(z, u);
        [dv, dtg, g1 / self.eps1, g2 / self.eps2]
    }

    /// Λ = diag(μ/ε1, μ/ε2) of (6.19): μ dη/dt_s = Λ g.
    pub fn lambda(&self) -> [f64; 2] {
        [self.mu / self.eps1, self.mu / self.eps2]
    }

    /// The reduced model (μ = 0 in (6.19), with ε → 0 in g): the fast states at their
    /// quasi-steady values ᾱ = u_δ, ω̄2 = 0, substituted into (6.10)–(6.11).
    pub fn reduced_field<T: Scalar>(&self, xi: &[T; 2], u: T) -> [T; 2] {
        self.slow(&[xi[0], xi[1], u, c(0.0)], u)
    }

    /// The approximated reduced model (6.20), dξ/dt_s = f(ξ, 0, u_δ): the fast states at the
    /// equilibrium (ᾱ = 0, ω̄2 = 0), so u_δ acts only through the control force F_s. This is
    /// the design model of §6.2: it is affine in u_δ, (6.22), with g_r of (6.23).
    pub fn approximated_reduced_field<T: Scalar>(&self, xi: &[T; 2], u: T) -> [T; 2] {
        self.slow(&[xi[0], xi[1], c(0.0), c(0.0)], u)
    }

    /// g_r(ξ) of (6.23): `(K_Fδ(1+V̄)² sinα_e/K_De, K_Fδ(1+V̄) cosα_e/K_De)`.
    pub fn g_r<T: Scalar>(&self, xi: &[T; 2]) -> [T; 2] {
        let k = self.p.k_fd / self.k_de;
        let s = xi[0] + 1.0;
        [s * s * (k * self.alpha_e.sin()), s * (k * self.alpha_e.cos())]
    }

    /// The Lyapunov function (6.21) of Bhatta & Leonard:
    /// `Φ = 2/3 − (1+V̄) cos θ̄_g + (1+V̄)³/3`.
    pub fn lyapunov<T: Scalar>(&self, xi: &[T; 2]) -> T {
        let s = xi[0] + 1.0;
        -(s * xi[1].cos()) + s * s * s * (1.0 / 3.0) + 2.0 / 3.0
    }

    /// ∂Φ/∂ξ, (6.25): `(−cos θ̄_g + (1+V̄)², (1+V̄) sin θ̄_g)`.
    pub fn lyapunov_gradient<T: Scalar>(&self, xi: &[T; 2]) -> [T; 2] {
        let s = xi[0] + 1.0;
        [s * s - xi[1].cos(), s * xi[1].sin()]
    }

    /// The passive output y_r = (∂Φ/∂ξ) g_r(ξ), (6.24).
    pub fn passivity_output<T: Scalar>(&self, xi: &[T; 2]) -> T {
        let dp = self.lyapunov_gradient(xi);
        let gr = self.g_r(xi);
        dp[0] * gr[0] + dp[1] * gr[1]
    }

    /// Exact Jacobian of [`Self::field`] in z at (z, u), by AD (1/t_s units).
    pub fn linearise(&self, z: &[f64; 4], u: f64) -> SMatrix<f64, 4, 4> {
        let (_, a) = jacobian(
            |zd: SVector<DualSVec64<4>, 4>| {
                let za: [DualSVec64<4>; 4] = zd.into();
                SVector::from(self.field(&za, c(u)))
            },
            &SVector::from(*z),
        );
        a
    }
}

/// The Jacobian A of the non-dimensional closed loop (6.31) at the origin, entries (6.32)
/// typed in as printed (rows/columns (V̄, θ̄_g, ᾱ, ω̄2), 1/t_s units), for the passivity
/// law (6.30) with gain `k_c`:
///
/// ```text
/// a11 = −2 − 2K_Fδ² sin²α_e/(K_C K_De²)
/// a12 = −m0 g cosθ_ge/(K_De V_e²) − K_Fδ² sinα_e cosα_e/(K_C K_De²)
/// a13 = −2K_D α_e/K_De,                      a14 = 0
/// a21 = m0 g cosθ_ge/(K_De V_e²) + K_L α_e/K_De − 2K_Fδ² sinα_e cosα_e/(K_C K_De²)
/// a22 = m0 g sinθ_ge/(K_De V_e²) − K_Fδ² cos²α_e/(K_C K_De²)
/// a23 = K_L/K_De,                            a24 = 0
/// a31 = −a21, a32 = −a22, a33 = −a23,        a34 = 1/ε1
/// a41 = −(1/ε2)·2K_Fδ sinα_e/(K_C K_De),     a42 = −(1/ε2)·K_Fδ cosα_e/(K_C K_De)
/// a43 = −1/ε2,                               a44 = −1/ε2
/// ```
///
/// The OCR dropped the denominators of a12 and the signs of a31–a33; the forms above are
/// the readable ones (a12's denominator as in a21 and a22, a3j = −a2j because
/// dᾱ/dt_s = ω̄2/ε1 − dθ̄_g/dt_s). a21 is printed with the term m0 g cosθ_ge/(K_De V_e²)
/// from differentiating the 1/(1+V̄) factor of (6.11); at the equilibrium it equals
/// K_Le/K_De, so a21 = 2K_Le/K_De − … as the AD Jacobian gives. (With K_L0 = 0, K_L α_e
/// is K_Le.)
pub fn printed_jacobian_632(s: &Scaling, k_c: f64) -> SMatrix<f64, 4, 4> {
    let p = &s.p;
    let (sa, ca) = s.alpha_e.sin_cos();
    let kf = p.k_fd;
    let kde2 = s.k_de * s.k_de;
    let w = p.m0 * p.g;
    let kv2 = s.k_de * s.v_e * s.v_e;
    let a11 = -2.0 - 2.0 * kf * kf * sa * sa / (k_c * kde2);
    let a12 = -w * s.theta_ge.cos() / kv2 - kf * kf * sa * ca / (k_c * kde2);
    let a13 = -2.0 * p.k_d * s.alpha_e / s.k_de;
    let a21 = w * s.theta_ge.cos() / kv2 + p.k_l * s.alpha_e / s.k_de - 2.0 * kf * kf * sa * ca / (k_c * kde2);
    let a22 = w * s.theta_ge.sin() / kv2 - kf * kf * ca * ca / (k_c * kde2);
    let a23 = p.k_l / s.k_de;
    let a41 = -(1.0 / s.eps2) * 2.0 * kf * sa / (k_c * s.k_de);
    let a42 = -(1.0 / s.eps2) * kf * ca / (k_c * s.k_de);
    SMatrix::<f64, 4, 4>::from_row_slice(&[
        a11, a12, a13, 0.0, //
        a21, a22, a23, 0.0, //
        -a21, -a22, -a23, 1.0 / s.eps1, //
        a41, a42, -1.0 / s.eps2, -1.0 / s.eps2,
    ])
}

/// The observer's linearisation A0 of §6.3 typed in as printed (dimensional, (V, θ_g, α,
/// ω2), at the equilibrium), with ∂L/∂α = K_L V², ∂L/∂V = 2V(K_L0 + K_L α),
/// ∂D/∂α = 2K_D V² α, ∂D/∂V = 2V(K_D0 + K_D α²):
///
/// ```text
/// [ −(1/m)∂D/∂V        −m0 g cosθ_g/m      −(1/m)∂D/∂α       0 ]
/// [ (1/(mV))∂L/∂V      m0 g sinθ_g/(mV)    (1/(mV))∂L/∂α     0 ]
/// [ −(1/(mV))∂L/∂V     −m0 g sinθ_g/(mV)   −(1/(mV))∂L/∂α    1 ]
/// [ 2V(K_M0+K_M α)/J2  0                   K_M V²/J2         K_q V²/J2 ]
/// ```
pub fn printed_observer_a0(p: &SagittalParams, eq: &Equilibrium) -> SMatrix<f64, 4, 4> {
    let (v, tg, a) = (eq.x[0], eq.x[1], eq.x[2]);
    let dl_da = p.k_l * v * v;
    let dl_dv = 2.0 * v * (p.k_l0 + p.k_l * a);
    let dd_da = 2.0 * p.k_d * v * v * a;
    let dd_dv = 2.0 * v * (p.k_d0 + p.k_d * a * a);
    let w = p.m0 * p.g;
    let mv = p.m * v;
    SMatrix::<f64, 4, 4>::from_row_slice(&[
        -dd_dv / p.m, -w * tg.cos() / p.m, -dd_da / p.m, 0.0, //
        dl_dv / mv, w * tg.sin() / mv, dl_da / mv, 0.0, //
        -dl_dv / mv, -w * tg.sin() / mv, -dl_da / mv, 1.0, //
        2.0 * v * (p.k_m0 + p.k_m * a) / p.j2, 0.0, p.k_m * v * v / p.j2, p.k_q * v * v / p.j2,
    ])
}
