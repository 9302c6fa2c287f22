//! What the inverse spiral (§8.3.1, eq 8.37) can reach at a given speed, for a request it
//! cannot meet: continuation of the inverse solution in (κ, τ, V) from a helix the vehicle
//! flies at its mid controls, stopped where a control meets its actuator limit or the inverse
//! equations lose their solution.
//!
//! How: the forward spiral at the centre controls (δ and r_p1 at half their limit on the
//! requested side, m0 at half its limit scaled by (V/V₁)², the speed growing about as √m0,
//! within 10–90 % of the limit) gives (κ₁, τ₁, V₁). Its (κ₁, τ₁) is carried from V₁ to the
//! requested speed V; from there, at V, four rays give the reachable κ at τ = τ₁ (towards
//! smaller and larger κ) and τ at κ = κ₁, and a fifth goes straight towards the request. Each
//! ray is natural continuation (the previous solution as the guess, the step halved on a failed
//! solve, down to 1e-4 of the ray); a control crossing its limit is located by bisection on
//! the ray to 1e-3 of its length. This is a cross-section of the reachable set through the
//! centre helix, not its whole boundary.

use super::spiral::{self, Spiral};
use super::{EquilibriumError, NewtonOptions};
use crate::dynamics::{Controls, Model};
use crate::vehicle::{Control, Vehicle};

/// Which end of an actuator's range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(rename_all = "snake_case"))]
pub enum Bound {
    Min,
    Max,
}

/// Why a ray stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// The end of the ray was reached.
    Reached,
    /// A control meets its actuator limit (SI value).
    Actuator { control: Control, bound: Bound, limit: f64 },
    /// The inverse equations have no solution beyond (a fold of the inverse map, or the
    /// solution leaves the physical branch).
    NoSolution,
}

/// A helix: curvature κ, torsion τ (1/m) at speed V (m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    pub curvature: f64,
    pub torsion: f64,
    pub speed: f64,
}

impl Target {
    fn along(&self, to: &Target, s: f64) -> Target {
        Target {
            curvature: self.curvature + s * (to.curvature - self.curvature),
            torsion: self.torsion + s * (to.torsion - self.torsion),
            speed: self.speed + s * (to.speed - self.speed),
        }
    }
}

/// One continuation ray: from where to where, how far it got, the spiral there and why it stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct Ray {
    pub from: Target,
    pub to: Target,
    /// The part of the ray reached, in [0, 1].
    pub reached: f64,
    /// The furthest helix reached and its spiral (controls, states).
    pub last: Target,
    pub spiral: Spiral,
    pub stop: Stop,
}

/// The reachable helices at one speed around the centre helix ([`reach`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Reach {
    pub speed: f64,
    /// The centre controls' spiral, at its own speed.
    pub centre: Spiral,
    /// Carrying the centre's (κ₁, τ₁) to the requested speed.
    pub to_speed: Ray,
    /// At the requested speed (when `to_speed` got there): κ towards 0 and towards large, at τ₁.
    pub curvature: Option<(Ray, Ray)>,
    /// τ towards 0 and towards large |τ|, at κ₁.
    pub torsion: Option<(Ray, Ray)>,
    /// Straight towards the request.
    pub towards_request: Option<Ray>,
}

/// The largest curvature and |torsion| a ray aims at (1/m): a helix of radius 2 cm.
pub const FAR: f64 = 50.0;

const MIN_STEP: f64 = 1e-4;

fn y_of(s: &Spiral) -> [f64; 7] {
    [s.theta, s.phi, s.alpha, s.beta, s.controls.m0, s.controls.r_p1, s.controls.tail]
}

/// The first control outside its range, with the bound it crossed.
fn outside(v: &Vehicle, u: &Controls) -> Option<(Control, Bound, f64)> {
    for (c, x) in [(Control::M0, u.m0), (Control::RP1, u.r_p1), (Control::Tail, u.tail)] {
        let a = v.actuators.of(c);
        if x < a.min {
            return Some((c, Bound::Min, a.min));
        }
        if x > a.max {
            return Some((c, Bound::Max, a.max));
        }
    }
    None
}

/// Natural continuation of the inverse spiral from `start` (solved at `from`) along the
/// straight line to `to` (module text).
pub fn ray(vehicle: &Vehicle, model: &Model, start: &Spiral, from: Target, to: Target, turn: f64, opts: &NewtonOptions) -> Ray {
    let solve = |t: &Target, guess: &Spiral| spiral::solve_inverse(model, t.curvature, t.torsion, t.speed, turn, Some(y_of(guess)), opts).map(|i| i.spiral);
    let (mut s, mut h) = (0.0f64, 0.05f64);
    let mut last = start.clone();
    while s < 1.0 {
        let next = (s + h).min(1.0);
        match solve(&from.along(&to, next), &last) {
            Ok(sp) => {
                if let Some((c, b, limit)) = outside(vehicle, &sp.controls) {
                    // bisect between s (inside) and next (outside)
                    let (mut lo, mut hi) = (s, next);
                    while hi - lo > 1e-3 {
                        let mid = 0.5 * (lo + hi);
                        match solve(&from.along(&to, mid), &last) {
                            Ok(m) if outside(vehicle, &m.controls).is_none() => {
                                lo = mid;
                                last = m;
                            }
                            _ => hi = mid,
                        }
                    }
                    return Ray { from, to, reached: lo, last: from.along(&to, lo), spiral: last, stop: Stop::Actuator { control: c, bound: b, limit } };
                }
                s = next;
                last = sp;
                h = (2.0 * h).min(0.1);
            }
            Err(_) => {
                h *= 0.5;
                if h < MIN_STEP {
                    return Ray { from, to, reached: s, last: from.along(&to, s), spiral: last, stop: Stop::NoSolution };
                }
            }
        }
    }
    Ray { from, to, reached: 1.0, last: to, spiral: last, stop: Stop::Reached }
}

/// The reachable helices at `speed` through the centre helix, and the ray towards the
/// request (κ, τ) (module text). `turn` is the sign of ω3.
pub fn reach(vehicle: &Vehicle, curvature: f64, torsion: f64, speed: f64, turn: f64, opts: &NewtonOptions) -> Result<Reach, EquilibriumError> {
    let model = Model::new(vehicle);
    let a = &vehicle.actuators;
    let s = if turn < 0.0 { -1.0 } else { 1.0 };
    // descending (τ > 0 with a positive turn) sinks: m0 > 0
    let descending = torsion * s > 0.0;
    let limit = if descending { a.m0.max } else { a.m0.min };
    let r_p1 = 0.5 * if a.r_p1.max > 0.0 { a.r_p1.max } else { a.r_p1.min };
    let tail = 0.5 * if s > 0.0 { a.tail.max } else { a.tail.min };
    let first = spiral::solve(&model, Controls::new(0.5 * limit, r_p1, tail), None, opts)?;
    // the speed grows about as √m0 (the weight balances drag ∝ V²): start nearer the request
    let (lo, hi) = if limit > 0.0 { (0.1 * limit, 0.9 * limit) } else { (0.9 * limit, 0.1 * limit) };
    let m0 = (0.5 * limit * (speed / first.speed).powi(2)).clamp(lo, hi);
    let centre = spiral::solve(&model, Controls::new(m0, r_p1, tail), None, opts).unwrap_or(first);
    let c = Target { curvature: centre.curvature, torsion: centre.torsion, speed: centre.speed };
    let at_speed = Target { speed, ..c };
    let to_speed = ray(vehicle, &model, &centre, c, at_speed, s, opts);
    let (mut curvature_rays, mut torsion_rays, mut towards) = (None, None, None);
    if to_speed.stop == Stop::Reached {
        let base = &to_speed.spiral;
        let go = |to: Target| ray(vehicle, &model, base, at_speed, to, s, opts);
        curvature_rays = Some((go(Target { curvature: 1e-3 * c.curvature, ..at_speed }), go(Target { curvature: FAR, ..at_speed })));
        torsion_rays = Some((go(Target { torsion: 1e-3 * c.torsion, ..at_speed }), go(Target { torsion: FAR.copysign(c.torsion), ..at_speed })));
        towards = Some(go(Target { curvature, torsion, speed }));
    }
    Ok(Reach { speed, centre, to_speed, curvature: curvature_rays, torsion: torsion_rays, towards_request: towards })
}

fn control_text(c: Control, x: f64) -> String {
    match c {
        Control::M0 => format!("m0 = {:.1} g", x * 1e3),
        Control::RP1 => format!("r_p1 = {:.2} cm", x * 1e2),
        Control::Tail => format!("tail = {:.1}°", x.to_degrees()),
    }
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stop::Reached => f.write_str("reached"),
            Stop::Actuator { control, bound, limit } => {
                write!(f, "{} limit {} binds", if *bound == Bound::Min { "lower" } else { "upper" }, control_text(*control, *limit))
            }
            Stop::NoSolution => f.write_str("the inverse equations have no solution beyond (a fold of the inverse map)"),
        }
    }
}

impl std::fmt::Display for Reach {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let c = &self.centre;
        write!(
            f,
            "at the centre controls ({}, {}, {}) the vehicle flies κ = {:.4} 1/m, τ = {:.4} 1/m at V = {:.4} m/s",
            control_text(Control::M0, c.controls.m0),
            control_text(Control::RP1, c.controls.r_p1),
            control_text(Control::Tail, c.controls.tail),
            c.curvature,
            c.torsion,
            c.speed
        )?;
        let t = &self.to_speed;
        if t.stop != Stop::Reached {
            return write!(f, "; carrying that helix to V = {} m/s stops at V = {:.4} m/s: {}", self.speed, t.last.speed, t.stop);
        }
        write!(f, "; at V = {} m/s (continuation of the inverse spiral from there, a cross-section of the reachable set):", self.speed)?;
        if let Some((lo, hi)) = &self.curvature {
            write!(f, " κ from {:.4} ({}) to {:.4} 1/m ({}) at τ = {:.4} 1/m;", lo.last.curvature, lo.stop, hi.last.curvature, hi.stop, lo.last.torsion)?;
        }
        if let Some((lo, hi)) = &self.torsion {
            write!(f, " τ from {:.4} ({}) to {:.4} 1/m ({}) at κ = {:.4} 1/m;", lo.last.torsion, lo.stop, hi.last.torsion, hi.stop, lo.last.curvature)?;
        }
        if let Some(r) = &self.towards_request {
            match r.stop {
                Stop::Reached => write!(f, " the request itself is reachable along the straight path")?,
                _ => write!(
                    f,
                    " towards the request the furthest reachable helix is κ = {:.4} 1/m, τ = {:.4} 1/m ({:.0}% of the way; {})",
                    r.last.curvature,
                    r.last.torsion,
                    100.0 * r.reached,
                    r.stop
                )?,
            }
        }
        Ok(())
    }
}
