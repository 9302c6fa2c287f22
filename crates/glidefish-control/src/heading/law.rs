//! The pieces of Chapter 7's sliding-mode law, as pure functions generic over the scalar
//! ([`Real`]) so that glidefish can linearise them exactly by AD.
//!
//! With the yaw output y = ψ and the reference r, the error is e = ψ − r wrapped into
//! (−π, π] (a heading error of 350° is one of −10°), and the sliding surface is (7.16)
//!
//! ```text
//! s = ė + k0·e,     ė = ψ̇ = (sin φ·ω2 + cos φ·ω3) / cos θ        (7.4)
//! ```
//!
//! (for a constant reference). The switching component (7.24) with the gain (7.25) is
//!
//! ```text
//! v = −γ(x)·sat(s/ε),   γ(x) = k1·‖x − x_e‖₂^k2 + k3,   x = (φ, θ, ψ, v1, v2, v3, ω1, ω2, ω3)
//! ```
//!
//! taken as the whole command (the pure switching controller (7.21), u = v), and the
//! simplified law (7.26) replaces ‖x − x_e‖₂ by |e|: u = −(k1·|e|^k2 + k3)·sat(s/ε).
//! sat(z) = z for |z| ≤ 1, sign(z) otherwise (the boundary layer of width ε).
//! With the equivalent control (7.17), u = (−L_f²h − k0·ė + v)/(L_g L_f h), the Lie
//! derivatives come from a model ([`YawLieDerivatives`], implemented in glidefish by AD).

use core::f64::consts::PI;

use crate::real::{math, Real};

/// `x` wrapped into (−π, π] (rad).
pub fn wrap_angle(x: f64) -> f64 {
    if x > -PI && x <= PI {
        return x;
    }
    let two_pi = 2.0 * PI;
    // x − 2π·round(x/2π), then the end points put on the (−π, π] side
    let k = math::ceil((x - PI) / two_pi);
    let w = x - two_pi * k;
    if w <= -PI {
        w + two_pi
    } else if w > PI {
        w - two_pi
    } else {
        w
    }
}

/// The yaw rate ψ̇ (rad/s) from the attitude (φ, θ) (rad) and the body rates ω2, ω3 (rad/s),
/// the ZYX Euler kinematics (7.4): ψ̇ = (sin φ·ω2 + cos φ·ω3) / cos θ. Singular at θ = ±90°.
pub fn yaw_rate_from_gyro<T: Real>(phi: T, theta: T, omega2: T, omega3: T) -> T {
    (phi.sin() * omega2 + phi.cos() * omega3) / theta.cos()
}

/// The boundary-layer saturation of (7.24): z clamped to [−1, 1].
pub fn sat<T: Real>(z: T) -> T {
    if z.value() > 1.0 {
        T::lift(1.0)
    } else if z.value() < -1.0 {
        T::lift(-1.0)
    } else {
        z
    }
}

/// The sliding surface (7.16), s = ė + k0·e.
pub fn surface<T: Real>(e: T, e_dot: T, k0: f64) -> T {
    e_dot + e * k0
}

/// The gain of the simplified law (7.26), γ = k1·|e|^k2 + k3.
pub fn gain_yaw_only<T: Real>(e: T, k1: f64, k2: f64, k3: f64) -> T {
    e.abs().powf(k2) * k1 + k3
}

/// The gain (7.25), γ(x) = k1·‖x − x_e‖₂^k2 + k3 over the state of (7.1); `deviation` is
/// x − x_e (its yaw component the wrapped error e).
pub fn gain_full_state<T: Real>(deviation: &[T; 9], k1: f64, k2: f64, k3: f64) -> T {
    let mut sq = T::lift(0.0);
    for d in deviation {
        sq = sq + *d * *d;
    }
    // ‖·‖^k2 = (‖·‖²)^(k2/2): no square root to differentiate at 0
    if sq.value() == 0.0 {
        return T::lift(if k2 == 0.0 { k1 + k3 } else { k3 });
    }
    sq.powf(0.5 * k2) * k1 + k3
}

/// The switching component (7.24), v = −γ·sat(s/ε), times `sign` (+1 for the printed law,
/// −1 for its opposite).
pub fn switching<T: Real>(gamma: T, s: T, epsilon: f64, sign: f64) -> T {
    -(gamma * sat(s / epsilon)) * sign
}

/// The Lie derivatives of the yaw output along the model at the state x of (7.1) with the
/// tail at `tail` (rad): (L_f²h, L_g L_f h), for the equivalent control (7.17). `None` if the
/// model cannot give them there.
pub trait YawLieDerivatives {
    fn yaw_lie_derivatives(&self, x: &[f64; 9], tail: f64) -> Option<(f64, f64)>;
}

/// The equivalent-control law (7.17): u = (−L_f²h − k0·ė + v) / (L_g L_f h), which makes
/// ṡ = v on the model. `None` when |L_g L_f h| ≤ `min_lglfh` (the relative degree is lost).
pub fn equivalent_control(lf2h: f64, lglfh: f64, k0: f64, e_dot: f64, v: f64, min_lglfh: f64) -> Option<f64> {
    if !(lglfh.abs() > min_lglfh) {
        return None;
    }
    Some((-lf2h - k0 * e_dot + v) / lglfh)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_into_minus_pi_pi() {
        for (x, want) in [
            (0.0, 0.0),
            (PI, PI),
            (-PI, PI),
            (3.0 * PI, PI),
            (-3.0 * PI, PI),
            (0.5, 0.5),
            (2.0 * PI + 0.5, 0.5),
            (-2.0 * PI - 0.5, -0.5),
            (350f64.to_radians(), -10f64.to_radians()),
            (-190f64.to_radians(), 170f64.to_radians()),
            (1e3, 1e3 - 2.0 * PI * 159.0),
        ] {
            let w = wrap_angle(x);
            assert!(w > -PI && w <= PI, "{x} → {w}");
            assert!((w - want).abs() < 1e-12, "{x} → {w}, want {want}");
        }
    }

    #[test]
    fn sat_is_the_boundary_layer() {
        assert_eq!(sat(0.3), 0.3);
        assert_eq!(sat(-0.3), -0.3);
        assert_eq!(sat(1.0), 1.0);
        assert_eq!(sat(7.0), 1.0);
        assert_eq!(sat(-7.0), -1.0);
        // inside the layer the law is linear in s, outside it is γ·sign
        assert_eq!(switching(2.0, 0.5, 1.0, 1.0), -1.0);
        assert_eq!(switching(2.0, 5.0, 1.0, 1.0), -2.0);
        assert_eq!(switching(2.0, 5.0, 1.0, -1.0), 2.0);
    }

    #[test]
    fn gains_of_7_25_and_7_26() {
        // γ = k1 |e|^k2 + k3
        assert!((gain_yaw_only(-0.5, 10.0, 1.2, 0.01) - (10.0 * libm::pow(0.5, 1.2) + 0.01)).abs() < 1e-14);
        assert_eq!(gain_yaw_only(0.0, 10.0, 0.8, 0.01), 0.01);
        // ‖(3, 4, 0, …)‖ = 5
        let mut d = [0.0; 9];
        d[0] = 3.0;
        d[8] = 4.0;
        assert!((gain_full_state(&d, 2.0, 1.0, 0.5) - 10.5).abs() < 1e-14);
        assert!((gain_full_state(&d, 2.0, 2.0, 0.0) - 50.0).abs() < 1e-12);
        assert_eq!(gain_full_state(&[0.0; 9], 2.0, 1.0, 0.5), 0.5);
        // with only the yaw deviation the two gains agree
        let mut y = [0.0; 9];
        y[2] = -0.3;
        assert!((gain_full_state(&y, 30.0, 0.8, 0.01) - gain_yaw_only(-0.3, 30.0, 0.8, 0.01)).abs() < 1e-13);
    }

    #[test]
    fn gyro_yaw_rate_matches_a_finite_difference_of_the_euler_angles() {
        // rotate with constant body rates; integrate R' = R [ω]× finely, read ZYX Euler
        // angles, and compare ψ̇ by central difference with (7.4)
        let w = [0.2, -0.3, 0.5];
        let mut r = rot_zyx(0.3, -0.5, 0.7);
        let h = 1e-5;
        let mut psi = [0.0; 3];
        let mut att = (0.0, 0.0);
        for k in 0..3 {
            if k > 0 {
                r = step_rotation(&r, &w, h);
            }
            let (phi, theta, p) = euler_zyx(&r);
            psi[k] = p;
            if k == 1 {
                att = (phi, theta);
            }
        }
        let fd = (psi[2] - psi[0]) / (2.0 * h);
        let formula = yaw_rate_from_gyro(att.0, att.1, w[1], w[2]);
        assert!((fd - formula).abs() < 1e-6, "finite difference {fd} vs (7.4) {formula}");
    }

    fn rot_zyx(phi: f64, theta: f64, psi: f64) -> [[f64; 3]; 3] {
        let (sf, cf, st, ct, sp, cp) = (libm::sin(phi), libm::cos(phi), libm::sin(theta), libm::cos(theta), libm::sin(psi), libm::cos(psi));
        [
            [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
            [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
            [-st, ct * sf, ct * cf],
        ]
    }

    fn euler_zyx(r: &[[f64; 3]; 3]) -> (f64, f64, f64) {
        (libm::atan2(r[2][1], r[2][2]), libm::asin(-r[2][0]), libm::atan2(r[1][0], r[0][0]))
    }

    /// R(t+h) = R(t)·exp([ω]× h) by Rodrigues' formula (exact for constant ω).
    fn step_rotation(r: &[[f64; 3]; 3], w: &[f64; 3], h: f64) -> [[f64; 3]; 3] {
        let n = libm::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        let a = n * h;
        let k = [w[0] / n, w[1] / n, w[2] / n];
        let kx = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
        let mut e = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let mut kk = 0.0;
                for l in 0..3 {
                    kk += kx[i][l] * kx[l][j];
                }
                e[i][j] = if i == j { 1.0 } else { 0.0 } + libm::sin(a) * kx[i][j] + (1.0 - libm::cos(a)) * kk;
            }
        }
        let mut out = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                for l in 0..3 {
                    out[i][j] += r[i][l] * e[l][j];
                }
            }
        }
        out
    }

    #[test]
    fn equivalent_control_makes_s_dot_equal_v() {
        // ṡ = L_f²h + k0 ė + L_gL_fh u must come out as v
        let (lf2h, lglfh, k0, e_dot, v) = (0.7, -0.2, 10.0, 0.05, -0.3);
        let u = equivalent_control(lf2h, lglfh, k0, e_dot, v, 1e-9).unwrap();
        assert!((lf2h + k0 * e_dot + lglfh * u - v).abs() < 1e-14);
        assert_eq!(equivalent_control(lf2h, 0.0, k0, e_dot, v, 1e-9), None);
        assert_eq!(equivalent_control(lf2h, f64::NAN, k0, e_dot, v, 1e-9), None);
    }
}
