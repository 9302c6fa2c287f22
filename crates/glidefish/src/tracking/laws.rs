//! The tracking autopilots of §8.4, as [`Autopilot`]s of the closed-loop simulator. Each tick
//! they read the attitude, rates and body velocity, look up the tick's feedforward (the
//! inverse mapping of the reference, [`super::feedforward`]) and command u = (r_p1, m0, δ):
//!
//! - **feedforward only**: u = u_ff(t) (the open-loop inverse mapping of §8.3.1);
//! - **PI** (8.50)–(8.52): each control from one geometric error, u = u_ff(t) + PI:
//!   δ = u_ff,δ + s_δ(K_P^δ Δκ + K_I^δ ∫Δκ), r_p1 = u_ff,rp + s_rp(K_P^rp Δτ + K_I^rp ∫Δτ),
//!   m0 = u_ff,m0 + s_m0(K_P^m0 ΔV + K_I^m0 ∫ΔV), Δ = reference − measured (the
//!   instantaneous κ, τ, V of [`super::geometry`]). The printed (8.50)–(8.52) have no
//!   feedforward term; §8.4 calls the PI a baseline beside "pure inverse mapping" and reports
//!   convergence in 30–40 s, which a PI from zero controls cannot give with these gains (δ
//!   would grow at K_I^δ·Δκ ≈ 0.01 rad/s from a straight glide): the default adds the PI to the
//!   feedforward; [`PiGains::with_feedforward`] = false runs the printed form alone. The
//!   signs s make each gain act the way its control moves its parameter at the spiral
//!   (s_δ = s_rp = the turn's sign, s_m0 = the sign of m0: |δ| raises κ, r_p1·turn raises τ,
//!   |m0| raises V; measured by finite differences at the reference spiral, docs/tracking.md).
//!   The gains are SI (rad per 1/m, m per 1/m, kg per m/s; integral gains per second):
//!   the only units in which they make every loop act at all.
//!   Anti-wind-up: conditional integration — a channel's integral does not grow while its
//!   command is clamped at a limit and the error pushes further into it.
//! - **2-DOF** (§8.3.3, Fig. 8.8): u = u_ff(t) + K(y*(t) − y), with y = (φ, θ, v1) measured,
//!   y* the feedforward spiral's, K a continuous controller (3 in, 3 out in the order
//!   (r_p1, m0, δ)) discretised by ZOH at the controller period ([`super::discrete`]). The
//!   commands are clamped; K's state is not altered by the clamp (a stable K cannot wind up
//!   without bound; the share of clamped ticks is reported).
//!
//! Every command is clamped to the vehicle's actuator ranges before it leaves the autopilot
//! (the actuators clamp too).

use glidefish_control::{Autopilot, Commands, Readings};

use super::discrete::DiscreteController;
use super::feedforward::FeedforwardPoint;
use super::geometry::{self, SpiralGeometry};
use super::reference::Target;

/// The PI gains of (8.50)–(8.52), SI.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PiGains {
    /// K_P^δ, K_I^δ: tail (rad) from the curvature error (1/m).
    pub kp_tail: f64,
    pub ki_tail: f64,
    /// K_P^rp, K_I^rp: movable mass (m) from the torsion error (1/m).
    pub kp_rp1: f64,
    pub ki_rp1: f64,
    /// K_P^m0, K_I^m0: net buoyancy (kg) from the speed error (m/s).
    pub kp_m0: f64,
    pub ki_m0: f64,
    /// Add the PI to the feedforward (the default; see the module doc).
    pub with_feedforward: bool,
}

impl PiGains {
    /// §8.4: K_P^δ = 0.1, K_I^δ = 0.01, K_P^rp = 0.05, K_I^rp = 0.005, K_P^m0 = 0.1,
    /// K_I^m0 = 0.01, added to the feedforward.
    pub fn printed() -> Self {
        PiGains { kp_tail: 0.1, ki_tail: 0.01, kp_rp1: 0.05, ki_rp1: 0.005, kp_m0: 0.1, ki_m0: 0.01, with_feedforward: true }
    }
}

/// What a tracking autopilot saw and did at one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TrackTick {
    #[cfg_attr(feature = "serde", serde(rename = "t_s"))]
    pub t: f64,
    pub reference: Target,
    /// The instantaneous κ, τ, V of the readings.
    pub measured: SpiralGeometry,
    /// y* = (φ*, θ*, v1*) of the feedforward spiral and y = (φ, θ, v1) read (rad, m/s;
    /// written as objects `{"phi_deg", "theta_deg", "v1_m_s"}`).
    #[cfg_attr(feature = "serde", serde(serialize_with = "tick_serial::outputs"))]
    pub y_star: [f64; 3],
    #[cfg_attr(feature = "serde", serde(serialize_with = "tick_serial::outputs"))]
    pub y: [f64; 3],
    /// u_ff and the command u (after the clamp), (r_p1, m0, δ) in m, kg, rad (written as
    /// objects `{"r_p1_m", "m0_kg", "tail_deg"}`).
    #[cfg_attr(feature = "serde", serde(serialize_with = "tick_serial::controls"))]
    pub u_ff: [f64; 3],
    #[cfg_attr(feature = "serde", serde(serialize_with = "tick_serial::controls"))]
    pub u: [f64; 3],
    /// Which commands the clamp cut (written as `{"r_p1", "m0", "tail"}`).
    #[cfg_attr(feature = "serde", serde(serialize_with = "tick_serial::flags"))]
    pub saturated: [bool; 3],
}

/// The keyed JSON of a [`TrackTick`]'s arrays (docs/output-conventions.md).
#[cfg(feature = "serde")]
mod tick_serial {
    use crate::units::serial::keyed;
    use serde::Serializer;

    pub fn outputs<S: Serializer>(y: &[f64; 3], s: S) -> Result<S::Ok, S::Error> {
        keyed(s, &[("phi_deg", y[0].to_degrees()), ("theta_deg", y[1].to_degrees()), ("v1_m_s", y[2])])
    }

    pub fn controls<S: Serializer>(u: &[f64; 3], s: S) -> Result<S::Ok, S::Error> {
        keyed(s, &[("r_p1_m", u[0]), ("m0_kg", u[1]), ("tail_deg", u[2].to_degrees())])
    }

    pub fn flags<S: Serializer>(b: &[bool; 3], s: S) -> Result<S::Ok, S::Error> {
        keyed(s, &[("r_p1", b[0]), ("m0", b[1]), ("tail", b[2])])
    }
}

/// The law's own state.
#[derive(Debug, Clone, PartialEq)]
pub enum LawState {
    Feedforward,
    Pi { gains: PiGains, integral: [f64; 3], signs: [f64; 3] },
    TwoDof(DiscreteController),
}

/// A tracking autopilot: the feedforward plan, the law, the actuator ranges, and its log.
#[derive(Debug, Clone)]
pub struct TrackingAutopilot<'a> {
    plan: &'a [FeedforwardPoint],
    period: f64,
    /// (min, max) of (r_p1, m0, δ).
    ranges: [(f64, f64); 3],
    law: LawState,
    initial: LawState,
    pub log: Vec<TrackTick>,
}

impl<'a> TrackingAutopilot<'a> {
    /// `plan` at ticks k·`period` (its last point serves any later tick).
    pub fn new(plan: &'a [FeedforwardPoint], period: f64, ranges: [(f64, f64); 3], law: LawState) -> Self {
        TrackingAutopilot { plan, period, ranges, initial: law.clone(), law, log: Vec::new() }
    }

    fn point(&self, t: f64) -> &FeedforwardPoint {
        let k = (t / self.period).round().max(0.0) as usize;
        &self.plan[k.min(self.plan.len() - 1)]
    }
}

fn clamp(u: [f64; 3], ranges: &[(f64, f64); 3]) -> ([f64; 3], [bool; 3]) {
    let mut out = u;
    let mut sat = [false; 3];
    for i in 0..3 {
        let c = u[i].clamp(ranges[i].0, ranges[i].1);
        sat[i] = c != u[i];
        out[i] = c;
    }
    (out, sat)
}

impl Autopilot for TrackingAutopilot<'_> {
    fn step(&mut self, t: f64, r: &Readings) -> Commands {
        let p = *self.point(t);
        let v = r.velocity.unwrap_or([0.0; 3]);
        // the run requires a velocity reading (TrackRunError::NoVelocityReading)
        let measured = geometry::instantaneous(r.attitude[0], r.attitude[1], v, r.rates);
        let y = [r.attitude[0], r.attitude[1], v[0]];
        let u_ff = p.controls;
        let (u, saturated) = match &mut self.law {
            LawState::Feedforward => clamp(u_ff, &self.ranges),
            LawState::Pi { gains, integral, signs } => {
                // errors in the order of u: r_p1 ← τ, m0 ← V, δ ← κ
                let e = [p.target.torsion - measured.torsion, p.target.speed - measured.speed, p.target.curvature - measured.curvature];
                let kp = [gains.kp_rp1, gains.kp_m0, gains.kp_tail];
                let ki = [gains.ki_rp1, gains.ki_m0, gains.ki_tail];
                let base = if gains.with_feedforward { u_ff } else { [0.0; 3] };
                let raw: [f64; 3] = std::array::from_fn(|i| base[i] + signs[i] * (kp[i] * e[i] + ki[i] * integral[i])); // (8.50)–(8.52)
                let (u, sat) = clamp(raw, &self.ranges);
                for i in 0..3 {
                    // conditional integration: hold the integral while clamped and pushed outward
                    let push = signs[i] * ki[i] * e[i];
                    let outward = (raw[i] > self.ranges[i].1 && push > 0.0) || (raw[i] < self.ranges[i].0 && push < 0.0);
                    if !outward {
                        integral[i] += e[i] * self.period;
                    }
                }
                (u, sat)
            }
            LawState::TwoDof(k) => {
                let e = [p.outputs[0] - y[0], p.outputs[1] - y[1], p.outputs[2] - y[2]];
                let du = k.step(&e);
                clamp([u_ff[0] + du[0], u_ff[1] + du[1], u_ff[2] + du[2]], &self.ranges)
            }
        };
        self.log.push(TrackTick { t, reference: p.target, measured, y_star: p.outputs, y, u_ff, u, saturated });
        Commands { m0: Some(u[1]), r_p1: Some(u[0]), tail: Some(u[2]) }
    }

    fn reset(&mut self) {
        self.law = self.initial.clone();
        self.log.clear();
    }
}
