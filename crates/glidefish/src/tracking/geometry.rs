//! The curvature, torsion and speed the tracking loop measures (§8.1), and the Frenet–Serret
//! curvature and torsion of a path, to compare them with.
//!
//! **The instantaneous matching spiral.** §8.1 decomposes a curve into "continuously evolving
//! spirals": at each instant the vehicle is taken to be on the steady spiral that has its
//! present speed, its present rate of turn about the vertical and its present vertical speed.
//! From the state (attitude, body velocity v, body rate ω):
//!
//! - the rate about the inertial vertical ω_k = ω·Rᵀk, Rᵀk = (−sinθ, sinφ cosθ, cosφ cosθ) (8.3)–(8.4);
//! - the speed V = |v| and the vertical speed ż = (Rᵀk)·v (positive descending);
//! - (8.11) inverted: √(κ² + τ²) = |ω_k|/V;
//! - (8.12) inverted: τ = ż·ω_k/V² (its sign: positive for a descending spiral turning with
//!   ω_k > 0, the convention of `equilibrium::spiral::solve_inverse`);
//! - then κ = |ω_k|·V_h/V² with the horizontal speed V_h = √(V² − ż²) (8.6)–(8.10).
//!
//! On a steady spiral these are the helix's curvature and torsion exactly (tested against
//! the Frenet–Serret values of the simulated path). Away from it they are not the path's
//! geometry: they ignore the body's rate about horizontal axes (ω minus its vertical part),
//! the sideslip's rotation and the acceleration of the body. They are what a steady spiral
//! with the same V, ω_k, ż would have — the quantity the inverse mapping of §8.3.1 inverts,
//! which is why the loop measures it. The Frenet–Serret values |ṗ×p̈|/|ṗ|³ and
//! (ṗ×p̈)·p⃛/|ṗ×p̈|² of the path differ from them in transients (docs/tracking.md gives
//! the measured difference on the §8.4 run).

use glidefish_control::Readings;

use crate::dynamics::{derived, State};

/// The geometry of the instantaneous matching spiral.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SpiralGeometry {
    /// Curvature κ (1/m).
    #[cfg_attr(feature = "serde", serde(rename = "curvature_per_m"))]
    pub curvature: f64,
    /// Torsion τ (1/m).
    #[cfg_attr(feature = "serde", serde(rename = "torsion_per_m"))]
    pub torsion: f64,
    /// Speed V (m/s).
    #[cfg_attr(feature = "serde", serde(rename = "speed_m_s"))]
    pub speed: f64,
    /// Rate about the inertial vertical ω_k (rad/s).
    #[cfg_attr(feature = "serde", serde(rename = "rate_about_vertical_rad_s"))]
    pub rate_about_vertical: f64,
    /// Vertical speed ż (m/s, positive descending).
    #[cfg_attr(feature = "serde", serde(rename = "vertical_speed_m_s"))]
    pub vertical_speed: f64,
}

/// The instantaneous κ, τ, V from roll φ, pitch θ (rad), body velocity v (m/s) and body rate
/// ω (rad/s), by (8.3), (8.4), (8.11), (8.12) inverted. At V = 0 every value is 0.
pub fn instantaneous(phi: f64, theta: f64, v: [f64; 3], w: [f64; 3]) -> SpiralGeometry {
    let (st, ct) = theta.sin_cos();
    let (sf, cf) = phi.sin_cos();
    let k = [-st, sf * ct, cf * ct]; // (8.3)
    let wk = w[0] * k[0] + w[1] * k[1] + w[2] * k[2]; // (8.4)
    let zdot = v[0] * k[0] + v[1] * k[1] + v[2] * k[2];
    let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if !(speed > 0.0) {
        return SpiralGeometry { curvature: 0.0, torsion: 0.0, speed: 0.0, rate_about_vertical: wk, vertical_speed: zdot };
    }
    let v2 = speed * speed;
    let horizontal = (v2 - zdot * zdot).max(0.0).sqrt();
    SpiralGeometry {
        curvature: wk.abs() * horizontal / v2, // (8.6), (8.8)–(8.11)
        torsion: zdot * wk / v2,               // (8.12)
        speed,
        rate_about_vertical: wk,
        vertical_speed: zdot,
    }
}

/// The instantaneous geometry of what the flight computer reads; `None` without a velocity
/// reading (the body velocity is needed: V, ż).
pub fn from_readings(r: &Readings) -> Option<SpiralGeometry> {
    r.velocity.map(|v| instantaneous(r.attitude[0], r.attitude[1], v, r.rates))
}

/// The instantaneous geometry of a model state.
pub fn from_state(x: &State) -> SpiralGeometry {
    let d = derived(x);
    instantaneous(d.phi, d.theta, [x[7], x[8], x[9]], [x[10], x[11], x[12]])
}

/// The Frenet–Serret curvature |ṗ×p̈|/|ṗ|³ and torsion (ṗ×p̈)·p⃛/|ṗ×p̈|² of a path with
/// derivatives ṗ, p̈, p⃛ (inertial, z down). The torsion's sign is that of the right-handed
/// frame in (x north, y east, z down) coordinates: positive for a helix descending with a
/// positive yaw rate, as [`instantaneous`]. `None` where the path is straight (ṗ×p̈ = 0).
pub fn frenet_serret(d1: [f64; 3], d2: [f64; 3], d3: [f64; 3]) -> Option<(f64, f64)> {
    let c = [d1[1] * d2[2] - d1[2] * d2[1], d1[2] * d2[0] - d1[0] * d2[2], d1[0] * d2[1] - d1[1] * d2[0]];
    let c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    let s = (d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2]).sqrt();
    if !(c2 > 0.0 && s > 0.0) {
        return None;
    }
    Some((c2.sqrt() / (s * s * s), (c[0] * d3[0] + c[1] * d3[1] + c[2] * d3[2]) / c2))
}

/// The Frenet–Serret curvature and torsion of a path sampled at equal intervals `h` (s), by
/// five-point central differences of the positions (errors O(h⁴) in ṗ, p̈ and O(h²) in p⃛).
/// One entry per sample; `None` within two samples of either end and where the path is straight.
pub fn path_frenet_serret(positions: &[[f64; 3]], h: f64) -> Vec<Option<(f64, f64)>> {
    let n = positions.len();
    (0..n)
        .map(|i| {
            if i < 2 || i + 2 >= n || !(h > 0.0) {
                return None;
            }
            let p = |j: usize, c: usize| positions[j][c];
            let mut d1 = [0.0; 3];
            let mut d2 = [0.0; 3];
            let mut d3 = [0.0; 3];
            for c in 0..3 {
                let (m2, m1, z, p1, p2) = (p(i - 2, c), p(i - 1, c), p(i, c), p(i + 1, c), p(i + 2, c));
                d1[c] = (m2 - 8.0 * m1 + 8.0 * p1 - p2) / (12.0 * h);
                d2[c] = (-m2 + 16.0 * m1 - 30.0 * z + 16.0 * p1 - p2) / (12.0 * h * h);
                d3[c] = (-m2 + 2.0 * m1 - 2.0 * p1 + p2) / (2.0 * h * h * h);
            }
            frenet_serret(d1, d2, d3)
        })
        .collect()
}

/// The reference helix of curvature κ, torsion τ, speed V (`target`) and turn (±1) placed
/// through the position `p_end` (m, z down) at time `t_end` with horizontal course `course`
/// (rad, from x towards y), at the times `times` (s): the path the vehicle would have flown
/// had it been on the reference spiral all along, matched to where it ends (the tracking
/// follows κ, τ, V, not a position, so this is one placement of the reference).
///
/// With n = √(κ² + τ²): the rate about the vertical ω = turn·V·n (8.11), the vertical speed
/// ż = turn·V·τ/n (8.12), the horizontal speed V_h = V·κ/n and the radius κ/n² (8.6).
pub fn helix_through(target: &super::reference::Target, turn: f64, p_end: [f64; 3], course: f64, t_end: f64, times: &[f64]) -> Vec<[f64; 3]> {
    let (k, t, v) = (target.curvature, target.torsion, target.speed);
    let n = k.hypot(t);
    let w = turn * v * n;
    let zdot = turn * v * t / n;
    let rho = v * k / n / w; // V_h/ω, signed
    let xc = p_end[0] - rho * course.sin();
    let yc = p_end[1] + rho * course.cos();
    times
        .iter()
        .map(|&ti| {
            let chi = course + w * (ti - t_end);
            [xc + rho * chi.sin(), yc - rho * chi.cos(), p_end[2] + zdot * (ti - t_end)]
        })
        .collect()
}

/// The horizontal course atan2(ẏ, ẋ) (rad) of a model state: its inertial velocity's direction.
pub fn course(x: &State) -> f64 {
    let r = crate::frames::rotation_from_quaternion([x[3], x[4], x[5], x[6]]);
    let p = crate::frames::mat_vec(&r, [x[7], x[8], x[9]]);
    p[1].atan2(p[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helix_by_hand() {
        // a helix of radius r, pitch parameter c: κ = r/(r²+c²), τ = c/(r²+c²); the vehicle
        // level (φ = θ = 0) turning at ω3 = 0.2 rad/s with ż = 0.1 m/s, V = 0.3 m/s
        let (w, vz, v) = (0.2, 0.1, 0.3f64);
        let vh = (v * v - vz * vz).sqrt();
        let g = instantaneous(0.0, 0.0, [vh, 0.0, vz], [0.0, 0.0, w]);
        let (r, c) = (vh / w, vz / w);
        assert!((g.curvature - r / (r * r + c * c)).abs() < 1e-12);
        assert!((g.torsion - c / (r * r + c * c)).abs() < 1e-12);
        assert!((g.speed - v).abs() < 1e-15);
        // (8.11): √(κ²+τ²) = |ω|/V
        assert!(((g.curvature.hypot(g.torsion)) - w / v).abs() < 1e-12);
        // and the Frenet–Serret formulas on the same helix, p = (r sin ωt, r(1 − cos ωt), c ωt)
        let d1 = [r * w, 0.0, c * w];
        let d2 = [0.0, r * w * w, 0.0];
        let d3 = [-r * w * w * w, 0.0, 0.0];
        let (k, t) = frenet_serret(d1, d2, d3).unwrap();
        assert!((k - g.curvature).abs() < 1e-12 && (t - g.torsion).abs() < 1e-12, "{k} {t} vs {g:?}");
    }

    #[test]
    fn reference_helix_has_the_reference_geometry() {
        let target = super::super::reference::Target { curvature: 0.95, torsion: 0.73, speed: 0.22 };
        for turn in [1.0, -1.0] {
            let times: Vec<f64> = (0..200).map(|i| i as f64 * 0.1).collect();
            let p = helix_through(&target, turn, [1.0, 2.0, 3.0], 0.4, 10.0, &times);
            // passes through p_end at t_end with the course given
            assert!((p[100][0] - 1.0).abs() < 1e-12 && (p[100][1] - 2.0).abs() < 1e-12 && (p[100][2] - 3.0).abs() < 1e-12);
            let course = (p[101][1] - p[99][1]).atan2(p[101][0] - p[99][0]);
            assert!((course - 0.4).abs() < 1e-3, "{course}");
            // τ > 0 with turn −1 ascends: the mirror image in both senses, the same handedness
            for (k, t) in path_frenet_serret(&p, 0.1).into_iter().flatten() {
                assert!((k - 0.95).abs() < 1e-3 && (t - 0.73).abs() < 1e-3, "{k} {t}");
            }
        }
    }

    #[test]
    fn straight_path_has_no_frenet_frame() {
        assert_eq!(frenet_serret([1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0; 3]), None);
        assert_eq!(instantaneous(0.0, 0.0, [0.0; 3], [0.0; 3]).curvature, 0.0);
    }
}
