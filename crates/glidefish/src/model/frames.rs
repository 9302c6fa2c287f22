//! Reference frames and rotations (Chapter 3, eqs 3.1, 3.3, 3.6).
//!
//! Conventions (DESIGN.md): body frame x forward, z down; inertial z along gravity;
//! Euler angles roll φ, pitch θ, yaw ψ with `R = Rz(ψ)·Ry(θ)·Rx(φ)` mapping body to
//! inertial coordinates (eq 3.1). Attitude is integrated as a unit quaternion
//! `q = (q0, q1, q2, q3)` (scalar first); see ARCHITECTURE.md for why.
//! All functions are generic over the scalar so that they differentiate exactly.

use crate::scalar::{c, Scalar};

/// A 3-vector of any scalar.
pub type V3<T> = [T; 3];
/// A 3×3 matrix, row-major.
pub type M3<T> = [[T; 3]; 3];

#[inline(always)]
pub fn cross<T: Scalar>(a: V3<T>, b: V3<T>) -> V3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
pub fn dot<T: Scalar>(a: V3<T>, b: V3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub fn mat_vec<T: Scalar>(m: &M3<T>, v: V3<T>) -> V3<T> {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

#[inline(always)]
pub fn mat_t_vec<T: Scalar>(m: &M3<T>, v: V3<T>) -> V3<T> {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// Rotation matrix body → inertial from Euler angles, eq (3.1).
pub fn rotation_from_euler<T: Scalar>(phi: T, theta: T, psi: T) -> M3<T> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    [
        [ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
        [ct * sp, cf * cp + sf * st * sp, -(sf * cp) + cf * st * sp],
        [-st, sf * ct, cf * ct],
    ]
}

/// Euler angles (φ, θ, ψ) from a rotation matrix (inverse of eq 3.1), θ in [−π/2, π/2].
pub fn euler_from_rotation<T: Scalar>(r: &M3<T>) -> (T, T, T) {
    let s = r[2][0];
    let st = if s > c::<T>(1.0) {
        c(1.0)
    } else if s < c::<T>(-1.0) {
        c(-1.0)
    } else {
        s
    };
    let theta = -st.asin();
    let phi = r[2][1].atan2(r[2][2]);
    let psi = r[1][0].atan2(r[0][0]);
    (phi, theta, psi)
}

/// Rotation matrix body → inertial of a quaternion. The homogeneous form divides by |q|²,
/// so the result is an exact rotation for any non-zero q.
pub fn rotation_from_quaternion<T: Scalar>(q: [T; 4]) -> M3<T> {
    let [w, x, y, z] = q;
    let n = w * w + x * x + y * y + z * z;
    let s = c::<T>(2.0) / n;
    let one = c::<T>(1.0);
    [
        [one - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y)],
        [s * (x * y + w * z), one - s * (x * x + z * z), s * (y * z - w * x)],
        [s * (x * z - w * y), s * (y * z + w * x), one - s * (x * x + y * y)],
    ]
}

/// Third row of R: the inertial vertical k expressed in the body frame, `Rᵀk` (eq 5.1).
pub fn gravity_direction_body<T: Scalar>(q: [T; 4]) -> V3<T> {
    let [w, x, y, z] = q;
    let n = w * w + x * x + y * y + z * z;
    let s = c::<T>(2.0) / n;
    [s * (x * z - w * y), s * (y * z + w * x), c::<T>(1.0) - s * (x * x + y * y)]
}

/// Unit quaternion of the Euler angles (φ, θ, ψ), ZYX sequence, scalar first.
pub fn quaternion_from_euler(phi: f64, theta: f64, psi: f64) -> [f64; 4] {
    let (sf, cf) = (0.5 * phi).sin_cos();
    let (st, ct) = (0.5 * theta).sin_cos();
    let (sp, cp) = (0.5 * psi).sin_cos();
    [
        cf * ct * cp + sf * st * sp,
        sf * ct * cp - cf * st * sp,
        cf * st * cp + sf * ct * sp,
        cf * ct * sp - sf * st * cp,
    ]
}

/// Quaternion kinematics `q̇ = ½ q ⊗ (0, ω)`, the quaternion form of eq (3.3) `Ṙ = R ω̂`.
#[inline(always)]
pub fn quaternion_rate<T: Scalar>(q: [T; 4], w: V3<T>) -> [T; 4] {
    let h = c::<T>(0.5);
    [
        -(q[1] * w[0] + q[2] * w[1] + q[3] * w[2]) * h,
        (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]) * h,
        (q[0] * w[1] + q[3] * w[0] - q[1] * w[2]) * h,
        (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]) * h,
    ]
}

/// Rotation from the velocity frame to the body frame, eq (3.6).
pub fn rotation_body_from_velocity<T: Scalar>(alpha: T, beta: T) -> M3<T> {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    rotation_body_from_velocity_trig(sa, ca, sb, cb)
}

/// Eq (3.6) from the sines and cosines of α and β.
#[inline(always)]
pub fn rotation_body_from_velocity_trig<T: Scalar>(sa: T, ca: T, sb: T, cb: T) -> M3<T> {
    [
        [ca * cb, -(ca * sb), -sa],
        [sb, cb, c(0.0)],
        [sa * cb, -(sa * sb), ca],
    ]
}

/// Flow angles with their sines and cosines, computed from the body velocity without
/// evaluating trigonometric functions of the angles.
#[derive(Debug, Clone, Copy)]
pub struct Flow<T> {
    pub alpha: T,
    pub beta: T,
    pub speed: T,
    pub sin_alpha: T,
    pub cos_alpha: T,
    pub sin_beta: T,
    pub cos_beta: T,
}

/// The flow seen by the body: α, β, V and their trigonometric functions. At rest the angles
/// are zero and V = 0.
#[inline(always)]
pub fn flow<T: Scalar>(v: V3<T>) -> Flow<T> {
    let vxz2 = v[0] * v[0] + v[2] * v[2];
    let vsq = vxz2 + v[1] * v[1];
    if vsq.re() == 0.0 {
        let (z, o) = (c(0.0), c(1.0));
        return Flow { alpha: z, beta: z, speed: z, sin_alpha: z, cos_alpha: o, sin_beta: z, cos_beta: o };
    }
    let speed = vsq.sqrt();
    let vxz = vxz2.sqrt();
    let sin_beta = v[1] / speed;
    let (sin_alpha, cos_alpha) = if vxz.re() == 0.0 { (c(0.0), c(1.0)) } else { (v[2] / vxz, v[0] / vxz) };
    Flow {
        alpha: v[2].atan2(v[0]),
        beta: sin_beta.asin(),
        speed,
        sin_alpha,
        cos_alpha,
        sin_beta,
        cos_beta: vxz / speed,
    }
}

/// Angle of attack α = arctan(v3/v1) (as atan2, so that it is defined for v1 ≤ 0),
/// sideslip β = arcsin(v2/|v|) and speed |v| (§3.2.1). At rest all three are zero.
pub fn flow_angles<T: Scalar>(v: V3<T>) -> (T, T, T) {
    let vsq = dot(v, v);
    if vsq.re() == 0.0 {
        return (c(0.0), c(0.0), c(0.0));
    }
    let speed = vsq.sqrt();
    let alpha = v[2].atan2(v[0]);
    let beta = (v[1] / speed).asin();
    (alpha, beta, speed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_and_euler_rotations_agree() {
        for &(phi, theta, psi) in &[(0.1, -0.7, 2.0), (-1.2, 0.4, -3.0), (0.0, 0.0, 0.0), (3.0, 1.5, 0.3)] {
            let r1 = rotation_from_euler(phi, theta, psi);
            let r2 = rotation_from_quaternion(quaternion_from_euler(phi, theta, psi));
            for i in 0..3 {
                for j in 0..3 {
                    assert!((r1[i][j] - r2[i][j]).abs() < 1e-14, "{i}{j}");
                }
            }
            let (p, t, s) = euler_from_rotation(&r1);
            let r3 = rotation_from_euler(p, t, s);
            for i in 0..3 {
                for j in 0..3 {
                    assert!((r1[i][j] - r3[i][j]).abs() < 1e-13);
                }
            }
        }
    }

    #[test]
    fn gravity_direction_is_third_row() {
        let (phi, theta) = (0.3_f64, -0.5_f64);
        let k = gravity_direction_body(quaternion_from_euler(phi, theta, 1.0));
        let expect = [-theta.sin(), phi.sin() * theta.cos(), phi.cos() * theta.cos()]; // eq 5.1
        for i in 0..3 {
            assert!((k[i] - expect[i]).abs() < 1e-15);
        }
    }

    #[test]
    fn velocity_frame_maps_speed_to_body_velocity() {
        let (a, b, v) = (0.05_f64, -0.1_f64, 0.3_f64);
        let r = rotation_body_from_velocity(a, b);
        let vb = mat_vec(&r, [v, 0.0, 0.0]);
        let (a2, b2, v2) = flow_angles(vb);
        assert!((a - a2).abs() < 1e-15 && (b - b2).abs() < 1e-15 && (v - v2).abs() < 1e-15);
    }
}
