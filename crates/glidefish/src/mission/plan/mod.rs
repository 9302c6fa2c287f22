//! The planner (issue 14, item 3): a [`Mission`] and its [`Vehicle`] → a [`Plan`] of
//! steady segments with their predicted duration, travel, energy and samples, and whether
//! the plan fits the mission's limits.
//!
//! **Legs → segments.**
//! - swim: one [`Motion::Surface`] segment at the leg's (or the vehicle's surface) speed;
//! - yo: `[transition to the dive controls, glide down to dive_to, transition to the climb
//!   controls, glide up to climb_to] × cycles`;
//! - spiral: `[transition, spiral down to down_to, transition, spiral up to up_to]`, after a
//!   surface swim to the station if the vehicle is not there yet;
//! - hold: one [`Motion::Hold`] segment.
//!
//! The controls come from the steady solutions ([`glide::resolve`], [`spiral::resolve`]) and
//! must lie inside the actuator ranges. The vehicle starts on the surface at rest with the
//! controls at zero (neutral trim); each leg starts from the controls the previous one left.
//!
//! **Transitions** last as long as the slowest actuator needs ([`energy::transition_time`]:
//! the rate-limited travel plus one time constant). During a transition the vehicle's
//! velocity is taken to change linearly from the previous steady motion's to the next one's,
//! so it moves by the mean of the two velocities times the duration (on the surface and
//! after a hold the previous velocity is zero). That estimate gives the overshoot below a
//! dive's target depth while the pump reverses (counted in the deepest depth the fit check
//! uses); the true transient (the vehicle pitches over while it slows) is left to the
//! closed-loop run to measure.
//!
//! **Currents.** A surface swim crabs into the current so that it tracks the straight line
//! to its target (its ground speed is solved; a current faster than the swim across the
//! track is an error). Under water and during holds the vehicle drifts with the current at
//! the segment's mid-time and mid-depth.
//!
//! **Samples.** The sensor logs at `mission.sensor.rate` under water (glides, spirals,
//! transitions); the samples per depth bin are the rate times the time spent in each bin,
//! with the depth taken as linear in time over each segment ([`bins`]).
//!
//! **Fit.** The plan must fit the battery, `limits.max_time`, `limits.max_depth` and every
//! station's water depth less a clearance ([`PlanOptions::clearance`], 0.5 m by default:
//! about Grace's length, so that a pitched-over vehicle at the inflection keeps its nose off
//! the bottom) — [`fit`].

pub mod bins;
pub mod coverage;
pub mod energy;
pub mod fit;
pub mod glide;
pub mod spiral;

use crate::dynamics::{Controls, Model};
use crate::equilibrium::{EquilibriumError, NewtonOptions};
use crate::mission::spec::{EnergyUse, Leg, Mission, Motion, Plan, Point, Segment, Target};
use crate::vehicle::{OutOfRange, Vehicle};

pub use bins::{DepthBin, DepthBins};
pub use fit::Violation;

/// The most cycles a yo may have (a bound against a runaway plan, far above any mission).
pub const MAX_CYCLES: u32 = 10_000;

/// Choices of the planner.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanOptions {
    /// Clearance above the bottom (m) every motion keeps at a station.
    pub clearance: f64,
    /// The glide path of a yo whose glide is `Auto`: (glide angle magnitude rad, speed m/s).
    pub auto_glide: (f64, f64),
    /// The descending spiral of a spiral leg whose spiral is `Auto` (the ascent mirrors m0
    /// and r_p1).
    pub auto_spiral: Controls,
    /// A target closer than this (m) counts as reached: no swim is inserted before a spiral.
    pub arrival: f64,
    pub newton: NewtonOptions,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            clearance: 0.5,
            auto_glide: (30f64.to_radians(), 0.2),
            auto_spiral: Controls::new(0.030, 0.006, 45f64.to_radians()),
            arrival: 1.0,
            newton: NewtonOptions::default(),
        }
    }
}

/// Why a mission could not be planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    #[error("leg {}: {field} = {value} is not allowed: {allowed}", leg + 1)]
    InvalidLeg { leg: usize, field: &'static str, value: f64, allowed: &'static str },
    #[error("leg {}: there is no station {} (the mission has {count})", leg + 1, index + 1)]
    UnknownStation { leg: usize, index: usize, count: usize },
    #[error("leg {}: the steady glide: {source}", leg + 1)]
    Glide { leg: usize, source: EquilibriumError },
    #[error("leg {}: the steady spiral: {source}", leg + 1)]
    Spiral { leg: usize, source: EquilibriumError },
    #[error("leg {}: {source}", leg + 1)]
    OutOfRange { leg: usize, source: OutOfRange },
    #[error("leg {}: the descent does not descend or the ascent does not ascend (vertical speeds {dive_vertical_speed} m/s and {climb_vertical_speed} m/s, positive down)", leg + 1)]
    NoYo { leg: usize, dive_vertical_speed: f64, climb_vertical_speed: f64 },
    #[error("leg {}: the current ({current} m/s across the track) is as fast as the swim ({speed} m/s): the target cannot be reached", leg + 1)]
    CurrentTooStrong { leg: usize, current: f64, speed: f64 },
    #[error("leg {}: a surface swim starts at {depth} m depth after a motion that does not climb: end the previous leg at the surface", leg + 1)]
    NotAtSurface { leg: usize, depth: f64 },
    #[error("no glide angle gives a yo of {travel} m: between the steepest (at most 45°) and the flattest glide the yo travels {shortest} m to {longest} m")]
    TravelUnreachable { travel: f64, shortest: f64, longest: f64 },
    #[error("the plan does not fit: {}", .0.iter().map(|v| v.to_string()).collect::<Vec<_>>().join("; "))]
    Infeasible(Vec<Violation>),
}

impl PlanError {
    /// Whether the error is a property of the input (the mission or the vehicle): every
    /// variant but a steady solve that failed to converge.
    pub fn is_input_error(&self) -> bool {
        match self {
            PlanError::Glide { source, .. } | PlanError::Spiral { source, .. } => {
                matches!(source, EquilibriumError::InvalidRequest(_) | EquilibriumError::GlideAngleUnreachable { .. })
            }
            _ => true,
        }
    }
}

/// What one leg comes to.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LegSummary {
    pub leg: usize,
    /// "swim", "yo", "spiral", "hold".
    pub kind: &'static str,
    /// The station the leg goes to or samples at.
    pub station: Option<usize>,
    pub duration: f64,
    /// Horizontal distance between the leg's segment ends, summed (m).
    pub travel: f64,
    pub energy: EnergyUse,
    /// The deepest depth of the leg (m).
    pub deepest: f64,
}

/// A plan with what the planner predicts of it and its verdict.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PlanReport {
    pub plan: Plan,
    pub legs: Vec<LegSummary>,
    /// Samples per depth bin, per leg that samples (yo, spiral).
    pub bins: Vec<DepthBins>,
    /// The deepest depth of the plan (m).
    pub deepest: f64,
    /// The clearance above the bottom that was required (m).
    pub clearance: f64,
    /// The constraints the plan breaks (empty: it fits).
    pub violations: Vec<Violation>,
}

impl PlanReport {
    pub fn fits(&self) -> bool {
        self.violations.is_empty()
    }
}

/// Plan `mission` and refuse it, naming every constraint it breaks, if it does not fit.
pub fn plan(mission: &Mission, vehicle: &Vehicle, opts: &PlanOptions) -> Result<PlanReport, PlanError> {
    let report = make_plan(mission, vehicle, opts)?;
    if !report.fits() {
        return Err(PlanError::Infeasible(report.violations));
    }
    Ok(report)
}

/// Plan `mission` and report the fit (the plan is returned even when it does not fit).
pub fn make_plan(mission: &Mission, vehicle: &Vehicle, opts: &PlanOptions) -> Result<PlanReport, PlanError> {
    let model = Model::new(vehicle);
    let mut b = Builder {
        mission,
        vehicle,
        opts,
        model: &model,
        segments: Vec::new(),
        pos: mission.start,
        depth: 0.0,
        t: 0.0,
        controls: Controls::new(0.0, 0.0, 0.0),
        heading: 0.0,
        velocity: [0.0; 3],
        station: None,
        peaks: Vec::new(),
    };
    let mut legs = Vec::with_capacity(mission.legs.len());
    let mut stations_of_legs = Vec::with_capacity(mission.legs.len());
    for (i, leg) in mission.legs.iter().enumerate() {
        let first = b.segments.len();
        let (kind, station) = b.leg(i, leg)?;
        let segs = &b.segments[first..];
        let mut energy = EnergyUse::default();
        for s in segs {
            energy = energy::add(&energy, &s.energy);
        }
        legs.push(LegSummary {
            leg: i,
            kind,
            station,
            duration: segs.iter().map(|s| s.duration).sum(),
            travel: segs.iter().map(|s| s.start.distance(&s.end)).sum(),
            energy,
            deepest: segs.iter().map(|s| s.start_depth.max(s.end_depth)).fold(0.0, f64::max).max(b.overshoot_of(first)),
        });
        stations_of_legs.push((station, b.station));
    }
    let mut total = EnergyUse::default();
    for s in &b.segments {
        total = energy::add(&total, &s.energy);
    }
    let plan = Plan {
        duration: b.segments.iter().map(|s| s.duration).sum(),
        travel: b.segments.iter().map(|s| s.start.distance(&s.end)).sum(),
        energy: total,
        segments: b.segments,
    };
    let bins = bins::depth_bins(&plan, &legs, mission.sensor);
    let deepest = legs.iter().map(|l| l.deepest).fold(0.0, f64::max);
    let violations = fit::check(mission, &plan, &legs, &stations_of_legs, opts.clearance);
    Ok(PlanReport { plan, legs, bins, deepest, clearance: opts.clearance, violations })
}

/// The glide angle (rad, magnitude) at which one yo of `base`'s vehicle — from the surface at
/// rest, dive to `dive_to`, climb to `climb_to`, at `speed` (m/s) by the inverse glide —
/// travels `travel` metres horizontally, transitions included, in still water; with the plan
/// of that yo. Bisection on the planned travel, which falls as the glide steepens.
pub fn glide_angle_for_travel(
    base: &Mission,
    vehicle: &Vehicle,
    dive_to: f64,
    climb_to: f64,
    speed: f64,
    travel: f64,
    opts: &PlanOptions,
) -> Result<(f64, PlanReport), PlanError> {
    let mut m = base.clone();
    m.current = crate::sim::current::Current::Still;
    m.stations.clear();
    let model = Model::new(vehicle);
    let (ld, _) = crate::equilibrium::glide::best_lift_to_drag(&model);
    let plan_at = |angle: f64, m: &mut Mission| -> Result<PlanReport, PlanError> {
        m.legs = vec![Leg::Yo { towards: None, dive_to, climb_to, cycles: 1, glide: crate::mission::spec::GlideChoice::Path { glide_angle: angle, speed } }];
        make_plan(m, vehicle, opts)
    };
    // The bracket: from the flattest glide the vehicle holds to 45°, each end moved inwards
    // by 1° steps while the inverse glide has no solution there.
    let step = 1f64.to_radians();
    let (mut lo, mut hi) = ((1.0 / ld).atan() + 0.1f64.to_radians(), 45f64.to_radians());
    let mut t_lo = plan_at(lo, &mut m);
    while t_lo.is_err() && lo + step < hi {
        lo += step;
        t_lo = plan_at(lo, &mut m);
    }
    let mut t_hi = plan_at(hi, &mut m);
    while t_hi.is_err() && hi - step > lo {
        hi -= step;
        t_hi = plan_at(hi, &mut m);
    }
    let (t_lo, t_hi) = (t_lo?.plan.travel, t_hi?.plan.travel);
    if !(travel <= t_lo && travel >= t_hi) {
        return Err(PlanError::TravelUnreachable { travel, shortest: t_hi, longest: t_lo });
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if plan_at(mid, &mut m)?.plan.travel > travel {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-12 {
            break;
        }
    }
    let angle = 0.5 * (lo + hi);
    Ok((angle, plan_at(angle, &mut m)?))
}

/// The planner's running state.
struct Builder<'a> {
    mission: &'a Mission,
    vehicle: &'a Vehicle,
    opts: &'a PlanOptions,
    model: &'a Model,
    segments: Vec<Segment>,
    pos: Point,
    depth: f64,
    t: f64,
    controls: Controls,
    heading: f64,
    /// The velocity of the last steady motion (north, east, down; m/s, through the water).
    velocity: [f64; 3],
    /// The station the vehicle is at (the last one swum to or sampled at).
    station: Option<usize>,
    /// (segment index, deepest depth) of the transitions that reverse a descent.
    peaks: Vec<(usize, f64)>,
}

impl Builder<'_> {
    fn target(&self, leg: usize, t: &Target) -> Result<(Point, Option<usize>), PlanError> {
        match *t {
            Target::Point(p) => Ok((p, None)),
            Target::Station(i) => match self.mission.stations.get(i) {
                Some(s) => Ok((s.position, Some(i))),
                None => Err(PlanError::UnknownStation { leg, index: i, count: self.mission.stations.len() }),
            },
        }
    }

    /// The deepest point of the transitions from segment `first` on (the overshoot while the
    /// pump reverses), m.
    fn overshoot_of(&self, first: usize) -> f64 {
        self.peaks.iter().filter(|(k, _)| *k >= first).map(|(_, p)| *p).fold(0.0, f64::max)
    }

    /// The current's horizontal velocity at time `t`, depth `z`.
    fn current(&self, t: f64, z: f64) -> [f64; 2] {
        let c = self.mission.current.velocity(t, z);
        [c[0], c[1]]
    }

    fn push(&mut self, leg: usize, motion: Motion, end: Point, end_depth: f64, duration: f64, energy: EnergyUse) {
        self.segments.push(Segment { leg, motion, start: self.pos, start_depth: self.depth, end, end_depth, duration, energy });
        self.pos = end;
        self.depth = end_depth;
        self.t += duration;
    }

    fn leg(&mut self, i: usize, leg: &Leg) -> Result<(&'static str, Option<usize>), PlanError> {
        match leg {
            Leg::Swim { to, speed } => {
                let (p, st) = self.target(i, to)?;
                let speed = speed.unwrap_or(self.vehicle.energy.surface_speed);
                if !(speed > 0.0 && speed.is_finite()) {
                    return Err(PlanError::InvalidLeg { leg: i, field: "speed", value: speed, allowed: "a swim speed must be positive" });
                }
                self.surface(i)?;
                self.swim(i, p, speed)?;
                if st.is_some() {
                    self.station = st;
                }
                Ok(("swim", st))
            }
            Leg::Yo { towards, dive_to, climb_to, cycles, glide } => {
                let (dive_to, climb_to) = (*dive_to, *climb_to);
                if !(dive_to > 0.0 && dive_to.is_finite()) {
                    return Err(PlanError::InvalidLeg { leg: i, field: "dive_to", value: dive_to, allowed: "the dive depth must be positive" });
                }
                if !(climb_to >= 0.0 && climb_to < dive_to) {
                    return Err(PlanError::InvalidLeg { leg: i, field: "climb_to", value: climb_to, allowed: "the climb depth must be at least 0 and shallower than dive_to" });
                }
                if *cycles == 0 || *cycles > MAX_CYCLES {
                    return Err(PlanError::InvalidLeg { leg: i, field: "cycles", value: f64::from(*cycles), allowed: "a yo has 1 to 10000 cycles" });
                }
                let (heading, st) = match towards {
                    Some(t) => {
                        let (p, st) = self.target(i, t)?;
                        (if p.distance(&self.pos) > 0.0 { self.pos.bearing_to(&p) } else { self.heading }, st)
                    }
                    None => (self.heading, None),
                };
                let pair = glide::resolve(self.model, self.vehicle, i, glide, self.opts)?;
                let (du, cu) = (pair.dive_controls(), pair.climb_controls());
                let vel = |g: &crate::equilibrium::glide::Glide| [g.horizontal_speed * heading.cos(), g.horizontal_speed * heading.sin(), g.vertical_speed];
                let (vd, vc) = (vel(&pair.dive), vel(&pair.climb));
                self.heading = heading;
                for _ in 0..*cycles {
                    self.transition(i, du, vd);
                    self.steady(i, Motion::Glide { controls: du, heading, from: self.depth, to: dive_to }, vd, dive_to);
                    self.transition(i, cu, vc);
                    self.steady(i, Motion::Glide { controls: cu, heading, from: self.depth, to: climb_to }, vc, climb_to);
                }
                Ok(("yo", st))
            }
            Leg::Spiral { at, down_to, up_to, spiral } => {
                let (down_to, up_to) = (*down_to, *up_to);
                if !(down_to > 0.0 && down_to.is_finite()) {
                    return Err(PlanError::InvalidLeg { leg: i, field: "down_to", value: down_to, allowed: "the spiral's depth must be positive" });
                }
                if !(up_to >= 0.0 && up_to < down_to) {
                    return Err(PlanError::InvalidLeg { leg: i, field: "up_to", value: up_to, allowed: "the ascent's depth must be at least 0 and shallower than down_to" });
                }
                let st = match at {
                    Some(t) => {
                        let (p, st) = self.target(i, t)?;
                        if p.distance(&self.pos) > self.opts.arrival {
                            self.surface(i)?;
                            self.swim(i, p, self.vehicle.energy.surface_speed)?;
                        }
                        if st.is_some() {
                            self.station = st;
                        }
                        st
                    }
                    None => self.station,
                };
                let pair = spiral::resolve(self.model, self.vehicle, i, spiral, self.opts)?;
                // Net horizontal motion of a helix: none (it circles its axis).
                let (vd, vu) = ([0.0, 0.0, pair.down.vertical_speed], [0.0, 0.0, pair.up.vertical_speed]);
                let (du, uu) = (pair.down.controls, pair.up.controls);
                self.transition(i, du, vd);
                self.steady(i, Motion::Spiral { controls: du, from: self.depth, to: down_to }, vd, down_to);
                self.transition(i, uu, vu);
                self.steady(i, Motion::Spiral { controls: uu, from: self.depth, to: up_to }, vu, up_to);
                Ok(("spiral", st))
            }
            Leg::Hold { duration } => {
                let d = *duration;
                if !(d >= 0.0 && d.is_finite()) {
                    return Err(PlanError::InvalidLeg { leg: i, field: "duration", value: d, allowed: "a hold lasts 0 s or more" });
                }
                let c = self.current(self.t + d / 2.0, self.depth);
                let end = Point::new(self.pos.north + c[0] * d, self.pos.east + c[1] * d);
                let e = energy::steady_energy(self.vehicle, d);
                let depth = self.depth;
                self.push(i, Motion::Hold, end, depth, d, e);
                self.velocity = [0.0; 3];
                Ok(("hold", None))
            }
        }
    }

    /// Before a surface swim: climb the rest of the way to the surface at the last steady
    /// motion if it climbs; a vehicle left below by a motion that does not climb is an error.
    fn surface(&mut self, i: usize) -> Result<(), PlanError> {
        if self.depth <= 1e-9 {
            return Ok(());
        }
        let v = self.velocity;
        if !(v[2] < 0.0) {
            return Err(PlanError::NotAtSurface { leg: i, depth: self.depth });
        }
        let motion = match self.segments.iter().rev().map(|s| s.motion).find(|m| !matches!(m, Motion::Transition { .. })) {
            Some(Motion::Glide { controls, heading, .. }) => Motion::Glide { controls, heading, from: self.depth, to: 0.0 },
            Some(Motion::Spiral { controls, .. }) => Motion::Spiral { controls, from: self.depth, to: 0.0 },
            _ => return Err(PlanError::NotAtSurface { leg: i, depth: self.depth }),
        };
        self.steady(i, motion, v, 0.0);
        Ok(())
    }

    /// A surface swim to `p` at `speed` through the water, crabbing into the current.
    fn swim(&mut self, i: usize, p: Point, speed: f64) -> Result<(), PlanError> {
        let d = self.pos.distance(&p);
        if d == 0.0 {
            return Ok(());
        }
        let bearing = self.pos.bearing_to(&p);
        let b = [bearing.cos(), bearing.sin()];
        // Ground speed g along the track: |g b − c| = speed (the current c at the surface,
        // at the start of the swim).
        let c = self.current(self.t, 0.0);
        let along = c[0] * b[0] + c[1] * b[1];
        let across = c[0] * b[1] - c[1] * b[0];
        let disc = speed * speed - across * across;
        let g = along + disc.max(0.0).sqrt();
        if !(disc > 0.0 && g > 0.0) {
            return Err(PlanError::CurrentTooStrong { leg: i, current: across.abs().max(-along), speed });
        }
        let duration = d / g;
        // The heading through the water: w = g b − c.
        let w = [g * b[0] - c[0], g * b[1] - c[1]];
        let heading = w[1].atan2(w[0]);
        let e = energy::swim_energy(self.vehicle, duration);
        self.push(i, Motion::Surface { speed, heading }, p, 0.0, duration, e);
        self.heading = bearing;
        // It stops on arrival.
        self.velocity = [0.0; 3];
        Ok(())
    }

    /// The actuators move to `to`; the velocity changes linearly to `v_next`.
    fn transition(&mut self, i: usize, to: Controls, v_next: [f64; 3]) {
        let from = self.controls;
        let dt = energy::transition_time(self.vehicle, &from, &to);
        if dt == 0.0 {
            self.controls = to;
            self.velocity = v_next;
            return;
        }
        let v0 = self.velocity;
        let mean: [f64; 3] = std::array::from_fn(|k| 0.5 * (v0[k] + v_next[k]));
        let end_depth = (self.depth + mean[2] * dt).max(0.0);
        let c = self.current(self.t + dt / 2.0, 0.5 * (self.depth + end_depth));
        let end = Point::new(self.pos.north + (mean[0] + c[0]) * dt, self.pos.east + (mean[1] + c[1]) * dt);
        let e = energy::transition_energy(self.vehicle, &from, &to, self.depth, dt);
        self.push(i, Motion::Transition { from, to }, end, end_depth, dt, e);
        self.controls = to;
        self.velocity = v_next;
        // the peak depth of a reversing transition, for the fit check
        // (ż falls linearly from v0 > 0 to v_next < 0: it is zero at dt·v0/(v0 − v_next))
        if v0[2] > 0.0 && v_next[2] < 0.0 {
            let start_depth = self.segments.last().map_or(self.depth, |s| s.start_depth);
            let peak = start_depth + v0[2] * v0[2] * dt / (2.0 * (v0[2] - v_next[2]));
            self.peaks.push((self.segments.len() - 1, peak));
        }
    }

    /// A steady motion at velocity `v` (north, east, down) from the current depth to `to`.
    /// Nothing if the depth is already at or past `to` (a transition overshot it).
    fn steady(&mut self, i: usize, motion: Motion, v: [f64; 3], to: f64) {
        let dz = to - self.depth;
        if v[2] == 0.0 || dz * v[2] <= 0.0 {
            return;
        }
        let duration = dz / v[2];
        let c = self.current(self.t + duration / 2.0, 0.5 * (self.depth + to));
        let end = Point::new(self.pos.north + (v[0] + c[0]) * duration, self.pos.east + (v[1] + c[1]) * duration);
        let e = energy::steady_energy(self.vehicle, duration);
        self.push(i, motion, end, to, duration, e);
        self.velocity = v;
    }
}
