//! The surface: swims, holds and actuator transitions at the surface, as an explicit
//! kinematic model (the 6-DOF model has no thrust from tail flapping and no free surface).
//!
//! **Swim.** Each controller tick T the heading turns towards the target,
//! ψ̇ = clamp(k_ψ·wrap(bearing − ψ), ±ψ̇_max), and the position moves at the swim speed along
//! the new heading plus the surface current: ṗ = V·(cos ψ, sin ψ) + v_c(t, 0) (semi-implicit
//! Euler over T). The swim ends at the first tick within the arrival radius of its end point.
//! Defaults ([`SurfaceModel::default`], **assumed**, not printed): ψ̇_max = 15°/s (a turn of
//! radius V/ψ̇_max ≈ 0.8 m at 0.2 m/s, inside the arrival radius, so the swim cannot circle its
//! target), k_ψ = 0.5 1/s (a 30° error turns at the limit), arrival radius 1 m (a GPS fix is
//! good to a few metres; the simulation can do better, and the arrival error reported is the
//! residual distance).
//!
//! **Hold.** The vehicle drifts with the surface current, heading fixed, for the planned time
//! (rounded up to whole ticks).
//!
//! **Transition at the surface.** The pump and the movable mass move to the next motion's
//! controls (their lag and rate limit in closed form, [`crate::sim::closed_loop::actuator`]);
//! the vehicle floats and drifts.

use glidefish_control::heading::wrap_angle;

use crate::dynamics::Controls;
use crate::mission::spec::Point;
use crate::sim::closed_loop::actuator::Hold;
use crate::sim::current::Current;
use crate::vehicle::Actuator;

/// The surface swim's kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SurfaceModel {
    /// Largest turn rate ψ̇_max (rad/s).
    pub turn_rate: f64,
    /// Heading gain k_ψ (1/s).
    pub heading_gain: f64,
    /// A swim ends within this distance of its end point (m).
    pub arrival_radius: f64,
}

impl Default for SurfaceModel {
    fn default() -> Self {
        SurfaceModel { turn_rate: 15f64.to_radians(), heading_gain: 0.5, arrival_radius: 1.0 }
    }
}

impl SurfaceModel {
    pub fn validate(&self) -> Result<(), (&'static str, f64, &'static str)> {
        if !(self.turn_rate > 0.0 && self.turn_rate.is_finite()) {
            return Err(("surface.turn_rate", self.turn_rate, "must be positive and finite (rad/s)"));
        }
        if !(self.heading_gain > 0.0 && self.heading_gain.is_finite()) {
            return Err(("surface.heading_gain", self.heading_gain, "must be positive and finite (1/s)"));
        }
        if !(self.arrival_radius > 0.0 && self.arrival_radius.is_finite()) {
            return Err(("surface.arrival_radius", self.arrival_radius, "must be positive and finite (m)"));
        }
        Ok(())
    }
}

/// The vehicle on the surface: position, heading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Afloat {
    pub position: Point,
    pub heading: f64,
}

/// One tick of a swim towards `target` at `speed` from `t` over `dt`.
pub fn swim_tick(m: &SurfaceModel, a: &mut Afloat, target: &Point, speed: f64, current: &Current, t: f64, dt: f64) {
    let bearing = a.position.bearing_to(target);
    let turn = (m.heading_gain * wrap_angle(bearing - a.heading)).clamp(-m.turn_rate, m.turn_rate);
    a.heading = wrap_angle(a.heading + turn * dt);
    let c = current.velocity(t, 0.0);
    a.position.north += (speed * a.heading.cos() + c[0]) * dt;
    a.position.east += (speed * a.heading.sin() + c[1]) * dt;
}

/// One tick of drift in the surface current.
pub fn drift_tick(a: &mut Afloat, current: &Current, t: f64, dt: f64) {
    let c = current.velocity(t, 0.0);
    a.position.north += c[0] * dt;
    a.position.east += c[1] * dt;
}

/// The actuators `dt` after being commanded `to` from `from`.
pub fn actuators_after(acts: &[Actuator; 3], from: &Controls, to: &Controls, dt: f64) -> Controls {
    let h = |i: usize, a: f64, c: f64| Hold::new(&acts[i], a, c).at(dt);
    Controls { m0: h(0, from.m0, to.m0), r_p1: h(1, from.r_p1, to.r_p1), tail: h(2, from.tail, to.tail) }
}

/// How long the actuators take from `from` to within `fraction` of their range of `to`
/// (s): the slew at the rate limit, then the lag's exponential, ln(remaining/tolerance)·τ.
pub fn settle_time(acts: &[Actuator; 3], from: &Controls, to: &Controls, fraction: f64) -> f64 {
    let f = [from.m0, from.r_p1, from.tail];
    let g = [to.m0, to.r_p1, to.tail];
    (0..3)
        .map(|i| {
            let a = &acts[i];
            let d = (a.clamp(g[i]) - f[i]).abs();
            let tol = fraction * (a.max - a.min);
            if d <= tol || !a.has_lag() {
                return 0.0;
            }
            let slew = a.rate_limit * a.time_constant;
            if d <= slew {
                a.time_constant * (d / tol).ln()
            } else {
                (d - slew) / a.rate_limit + if slew > tol { a.time_constant * (slew / tol).ln() } else { 0.0 }
            }
        })
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settle_time_meets_the_closed_form() {
        let acts = [
            Actuator { min: -0.1, max: 0.1, rate_limit: 0.002, time_constant: 0.5 },
            Actuator { min: -0.02, max: 0.02, rate_limit: 0.015, time_constant: 0.2 },
            Actuator { min: -1.0, max: 1.0, rate_limit: 4.0, time_constant: 0.01 },
        ];
        let from = Controls::new(0.04, 0.005, 0.0);
        let to = Controls::new(-0.04, -0.005, 0.0);
        let t = settle_time(&acts, &from, &to, 0.01);
        // 80 g at 2 g/s less the last r·τ = 1 g, then τ·ln(1 g / 2 g) < 0: the slew ends inside
        // the tolerance band
        assert!((t - 39.5).abs() < 1e-9, "{t}");
        let at = actuators_after(&acts, &from, &to, t);
        assert!((at.m0 - to.m0).abs() <= 0.002 + 1e-12, "{at:?}");
        let before = actuators_after(&acts, &from, &to, t - 1.0);
        assert!((before.m0 - to.m0).abs() > 0.002);
    }

    #[test]
    fn a_swim_reaches_its_target_in_a_cross_current() {
        let m = SurfaceModel::default();
        let mut a = Afloat { position: Point::new(0.0, 0.0), heading: std::f64::consts::PI };
        let target = Point::new(30.0, 0.0);
        let c = Current::uniform([0.0, 0.05, 0.0]).unwrap();
        let mut t = 0.0;
        while a.position.distance(&target) > m.arrival_radius {
            swim_tick(&m, &mut a, &target, 0.2, &c, t, 0.1);
            t += 0.1;
            assert!(t < 1000.0);
        }
        // pure pursuit: the path bows east with the current and the heading ends pointing back
        // west of north at the target (measured −46.6°)
        assert!(a.heading < -0.25 && a.heading > -std::f64::consts::FRAC_PI_2, "{}", a.heading);
        assert!(a.position.east.abs() <= m.arrival_radius + 0.05, "{:?}", a.position);
        assert!(t > 150.0 && t < 220.0, "{t}");
    }
}
