//! The 6-DOF model of a gliding robotic fish, eqs (3.2)–(3.5), generic over the scalar.
//!
//! State (13): inertial position b = (x, y, z) [m], attitude quaternion q (scalar first,
//! body → inertial), body velocity v = (v1, v2, v3) [m/s], body angular velocity
//! ω = (ω1, ω2, ω3) [rad/s]. Controls: excess mass m0 [kg], movable-mass position r_p1 [m],
//! tail angle δ [rad].
//!
//! ```text
//! ḃ = R v                                                                  (3.2)
//! q̇ = ½ q ⊗ (0, ω)                           (quaternion form of Ṙ = R ω̂, 3.3)
//! M v̇ = M v × ω + m0 g Rᵀk + F_ext                                          (3.4)
//! J ω̇ = J ω × ω + M v × v + T_ext + g (m_w r_w) × Rᵀk + m̄ g r_p × Rᵀk       (3.5)
//! ```
//! with `M = diag(m1+m̄, m2+m̄, m3+m̄)` and `r_p = (r_p1, r_p2, r_p3)` (PARAMETERS.md: the
//! OCR's leading "−Jω" in (3.5) is an artefact).

use nalgebra::{SMatrix, SVector};
use num_dual::{jacobian, DualSVec64};

use crate::frames::{self, cross, gravity_direction_body, quaternion_rate, rotation_from_quaternion, V3};
use crate::hydro::body_loads;
use crate::scalar::{c, Scalar};
use crate::vehicle::{Hydrodynamics, Vehicle};

/// Number of states of the full model.
pub const N: usize = 13;
/// The full state as a fixed-size vector.
pub type State = SVector<f64, N>;

/// Index of the first component of each block in [`State`].
pub mod idx {
    pub const POS: usize = 0;
    pub const QUAT: usize = 3;
    pub const VEL: usize = 7;
    pub const RATE: usize = 10;
}

/// The three controls, SI (kg, m, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Controls<T = f64> {
    /// Excess mass m0 (kg); positive sinks.
    pub m0: T,
    /// Movable-mass position r_p1 (m).
    pub r_p1: T,
    /// Tail angle δ (rad).
    pub tail: T,
}

impl Controls<f64> {
    pub fn new(m0: f64, r_p1: f64, tail: f64) -> Self {
        Controls { m0, r_p1, tail }
    }
    fn lift<T: Scalar>(&self) -> Controls<T> {
        Controls { m0: c(self.m0), r_p1: c(self.r_p1), tail: c(self.tail) }
    }
}

/// The model of one vehicle: the parameters the equations need, SI, copied out of a
/// [`Vehicle`] so that evaluation touches one small struct.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Diagonal of M (kg), the movable mass included.
    pub m: [f64; 3],
    /// Diagonal of J (kg·m²).
    pub j: [f64; 3],
    /// Movable mass m̄ (kg).
    pub movable: f64,
    /// Fixed offsets r_p2, r_p3 (m).
    pub rp_fixed: [f64; 2],
    /// m_w·r_w (kg·m).
    pub mw_rw: [f64; 3],
    /// g (m/s²).
    pub g: f64,
    /// Dimensional hydrodynamic coefficients.
    pub hydro: Hydrodynamics,
}

impl Model {
    pub fn new(v: &Vehicle) -> Self {
        Model {
            m: v.mass_matrix_diag(),
            j: v.mass.inertia,
            movable: v.mass.movable,
            rp_fixed: v.mass.rp_fixed,
            mw_rw: v.mass.mw_rw,
            g: v.environment.g,
            hydro: v.hydro.clone(),
        }
    }

    /// The same body with every hydrodynamic force and moment removed.
    pub fn without_hydrodynamics(mut self) -> Self {
        self.hydro = Hydrodynamics::none();
        self
    }

    /// Accelerations (v̇, ω̇) of eqs (3.4)–(3.5) for gravity direction `k = Rᵀk` in the body
    /// frame. Attitude enters the dynamics only through `k`, which the steady-motion
    /// equations (Chapter 5) exploit.
    #[inline(always)]
    pub fn accelerations<T: Scalar>(&self, k: V3<T>, v: V3<T>, w: V3<T>, u: Controls<T>) -> (V3<T>, V3<T>) {
        let (f_ext, t_ext) = body_loads(&self.hydro, v, w, u.tail);
        let mv = [v[0] * self.m[0], v[1] * self.m[1], v[2] * self.m[2]];
        let jw = [w[0] * self.j[0], w[1] * self.j[1], w[2] * self.j[2]];
        // (3.4): M v̇ = M v × ω + m0 g Rᵀk + F_ext
        let mvxw = cross(mv, w);
        let mg = u.m0 * self.g;
        let vdot = [
            (mvxw[0] + mg * k[0] + f_ext[0]) / self.m[0],
            (mvxw[1] + mg * k[1] + f_ext[1]) / self.m[1],
            (mvxw[2] + mg * k[2] + f_ext[2]) / self.m[2],
        ];
        // (3.5): J ω̇ = J ω × ω + M v × v + T_ext + g m_w r_w × Rᵀk + m̄ g r_p × Rᵀk
        let jwxw = cross(jw, w);
        let mvxv = cross(mv, v);
        let g = self.g;
        let rw: V3<T> = [c(self.mw_rw[0] * g), c(self.mw_rw[1] * g), c(self.mw_rw[2] * g)];
        let mbg = self.movable * g;
        let rp: V3<T> = [u.r_p1 * mbg, c(self.rp_fixed[0] * mbg), c(self.rp_fixed[1] * mbg)];
        let gw = cross(rw, k);
        let gp = cross(rp, k);
        let mut wdot = [c::<T>(0.0); 3];
        for i in 0..3 {
            wdot[i] = (jwxw[i] + mvxv[i] + t_ext[i] + gw[i] + gp[i]) / self.j[i];
        }
        (vdot, wdot)
    }

    /// The vector field of the full model on raw arrays, any scalar.
    #[inline(always)]
    pub fn field_generic<T: Scalar>(&self, x: &[T; N], u: Controls<T>) -> [T; N] {
        let q = [x[3], x[4], x[5], x[6]];
        let v = [x[7], x[8], x[9]];
        let w = [x[10], x[11], x[12]];
        let r = rotation_from_quaternion(q);
        let bdot = frames::mat_vec(&r, v); // (3.2)
        let qdot = quaternion_rate(q, w); // (3.3)
        let k = [r[2][0], r[2][1], r[2][2]];
        let (vdot, wdot) = self.accelerations(k, v, w, u);
        [
            bdot[0], bdot[1], bdot[2], qdot[0], qdot[1], qdot[2], qdot[3], vdot[0], vdot[1], vdot[2], wdot[0],
            wdot[1], wdot[2],
        ]
    }

    /// The vector field ẋ = f(x, u) in f64.
    #[inline]
    pub fn field(&self, x: &State, u: &Controls) -> State {
        let a: [f64; N] = (*x).into();
        State::from(self.field_generic(&a, *u))
    }

    /// f(x, u) and the exact Jacobian ∂f/∂x (forward-mode AD).
    pub fn jacobian_state(&self, x: &State, u: &Controls) -> (State, SMatrix<f64, N, N>) {
        let uu: Controls<DualSVec64<N>> = u.lift();
        jacobian(
            |xd: SVector<DualSVec64<N>, N>| {
                let a: [DualSVec64<N>; N] = xd.into();
                SVector::from(self.field_generic(&a, uu))
            },
            x,
        )
    }

    /// f(x, u) and the exact Jacobian ∂f/∂u with u = (m0, r_p1, δ).
    pub fn jacobian_controls(&self, x: &State, u: &Controls) -> (State, SMatrix<f64, N, 3>) {
        let xs: [f64; N] = (*x).into();
        jacobian(
            |ud: SVector<DualSVec64<3>, 3>| {
                let a: [DualSVec64<3>; N] = xs.map(c);
                let uu = Controls { m0: ud[0], r_p1: ud[1], tail: ud[2] };
                SVector::from(self.field_generic(&a, uu))
            },
            &SVector::from([u.m0, u.r_p1, u.tail]),
        )
    }

    /// Kinetic energy ½vᵀMv + ½ωᵀJω (J), conserved by Kirchhoff's equations.
    pub fn kinetic_energy(&self, x: &State) -> f64 {
        let mut e = 0.0;
        for i in 0..3 {
            e += 0.5 * self.m[i] * x[idx::VEL + i].powi(2) + 0.5 * self.j[i] * x[idx::RATE + i].powi(2);
        }
        e
    }
}

/// Put the quaternion of a simulated state (slots `idx::QUAT..idx::QUAT + 4` of `y`, which may
/// be longer than the model's state) back on the unit sphere, and scale the same slots of its
/// derivative `dy` by the same factor. The field depends on q only through q/|q| except
/// q̇ = ½q⊗ω (3.3), which is linear in q; so the scaled derivative is exactly the field at the
/// projected state and need not be re-evaluated. Used after each accepted integrator step.
#[inline]
pub fn project_quaternion<const M: usize>(y: &mut SVector<f64, M>, dy: &mut SVector<f64, M>) {
    let q = idx::QUAT;
    let inv = 1.0 / (y[q] * y[q] + y[q + 1] * y[q + 1] + y[q + 2] * y[q + 2] + y[q + 3] * y[q + 3]).sqrt();
    for i in q..q + 4 {
        y[i] *= inv;
        dy[i] *= inv;
    }
}

/// Build a state from position (m), Euler angles (rad), body velocity (m/s), body rate (rad/s).
pub fn state_from_euler(pos: [f64; 3], phi: f64, theta: f64, psi: f64, v: [f64; 3], w: [f64; 3]) -> State {
    let q = frames::quaternion_from_euler(phi, theta, psi);
    State::from([pos[0], pos[1], pos[2], q[0], q[1], q[2], q[3], v[0], v[1], v[2], w[0], w[1], w[2]])
}

/// Quantities people read off a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derived {
    /// Roll φ, pitch θ, yaw ψ (rad).
    pub phi: f64,
    pub theta: f64,
    pub psi: f64,
    /// Angle of attack α, sideslip β (rad), speed V (m/s).
    pub alpha: f64,
    pub beta: f64,
    pub speed: f64,
    /// Glide angle (rad), positive gliding up: asin(−ż/V).
    pub glide_angle: f64,
    /// Depth rate ż (m/s), positive descending.
    pub depth_rate: f64,
    /// Yaw rate ψ̇ = (sinφ ω2 + cosφ ω3)/cosθ (rad/s).
    pub yaw_rate: f64,
}

/// Derived quantities of a state.
pub fn derived(x: &State) -> Derived {
    let q = [x[3], x[4], x[5], x[6]];
    let r = rotation_from_quaternion(q);
    let (phi, theta, psi) = frames::euler_from_rotation(&r);
    let v = [x[7], x[8], x[9]];
    let fl = frames::flow(v);
    let bdot = frames::mat_vec(&r, v);
    let glide_angle = if fl.speed > 0.0 { (-bdot[2] / fl.speed).clamp(-1.0, 1.0).asin() } else { 0.0 };
    let yaw_rate = (phi.sin() * x[11] + phi.cos() * x[12]) / theta.cos();
    Derived {
        phi,
        theta,
        psi,
        alpha: fl.alpha,
        beta: fl.beta,
        speed: fl.speed,
        glide_angle,
        depth_rate: bdot[2],
        yaw_rate,
    }
}

/// The gravity direction in the body frame of a state (eq 5.1).
pub fn gravity_direction(x: &State) -> [f64; 3] {
    gravity_direction_body([x[3], x[4], x[5], x[6]])
}
