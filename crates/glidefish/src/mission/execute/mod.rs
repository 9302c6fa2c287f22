//! A plan executed in simulation: surface segments on a kinematic model ([`surface`]),
//! glides, spirals and submerged transitions on the full 6-DOF model in the closed-loop
//! simulator ([`dive`], [`crate::sim::closed_loop`]) under the mission autopilot of
//! `glidefish-control` ([`glidefish_control::mission::MissionAutopilot`]: the heading
//! autopilot on glides, depth-triggered inflections), the end state of one segment the start
//! of the next; then the virtual sensor along the track ([`sensor`]).
//!
//! **Time.** Everything runs on the controller's ticks t_k = k·T (T = 0.1 s, Grace's), from
//! t = 0 at the first segment's start: a surface swim ends at the first tick within the
//! arrival radius, a dive segment at the first tick whose depth reading is past its target.
//!
//! **Starting state.** The vehicle starts at the first segment's start, on the surface (or
//! at its start depth), still, heading towards the first glide's heading (north if none), its
//! actuators at the first underwater motion's controls (a [`Motion::Transition`]'s `from`).
//! A dive from the surface starts level (φ = θ = 0) at the speed of the swim before it (0
//! after a hold or a transition) along its heading. A dive sequence that ends below the
//! surface (a climb to 1 m, then a swim) hands over to the surface model at the surface: the
//! vehicle floats up (not simulated).
//!
//! **Which transitions are underwater.** A [`Motion::Transition`] planned to start deeper than
//! [`SURFACE_DEPTH`] runs on the 6-DOF model, the vehicle coasting while the actuators move;
//! one at the surface runs on the surface model (the 6-DOF model has no free surface: a
//! buoyant body would fly out of the water). A transition lasts until every actuator is within
//! 1 % of its range of the new controls, as the actuators' closed form gives
//! ([`surface::settle_time`]) — not the plan's duration, which the report sets beside it.
//!
//! **Failures.** Each segment may run at most [`ExecuteOptions::time_cap_factor`] × its planned
//! duration, and at least [`ExecuteOptions::time_cap_margin`] more than planned; a depth-ended
//! segment whose depth has not moved [`ExecuteOptions::stall_progress`] towards its target in
//! [`ExecuteOptions::stall_window`] is stuck; a depth below the water depth is grounding; an
//! integration failure is the simulator's error. Each names the segment, the time, the
//! position and the depth ([`ExecuteError`]).

pub mod dive;
pub mod report;
pub mod sensor;
pub mod surface;

use glidefish_control::heading::HeadingSettings;
use glidefish_control::mission::MissionError;

pub use report::{planned_track, Arrival, DepthBin, MissionRun, PlannedPoint, SegmentKind, SegmentReport, SensorSample, TrackPoint, Trigger, Usage};
pub use surface::SurfaceModel;

use crate::dynamics::{self, Controls, State};
use crate::mission::field::Field;
use crate::mission::spec::{Motion, Plan, Point, SensorSpec};
use crate::sim::current::Current;
use crate::sim::sensors::{SensorError, SensorSuite};
use crate::sim::SimError;
use crate::vehicle::Vehicle;

/// A transition planned to start at most this deep (m) runs at the surface.
pub const SURFACE_DEPTH: f64 = 0.05;

/// How deep the water is.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Bottom {
    /// No bottom.
    #[default]
    Unlimited,
    /// The same water depth everywhere (m).
    Flat(f64),
    /// The water depth of the nearest of these stations (position, water depth m).
    Stations(Vec<(Point, f64)>),
}

impl Bottom {
    /// The water depth at `p` (m; infinite when unlimited).
    pub fn water_depth(&self, p: &Point) -> f64 {
        match self {
            Bottom::Unlimited => f64::INFINITY,
            Bottom::Flat(d) => *d,
            Bottom::Stations(s) => s.iter().min_by(|a, b| a.0.distance(p).total_cmp(&b.0.distance(p))).map_or(f64::INFINITY, |s| s.1),
        }
    }
}

/// Where the plan runs: the current, the bottom, the stations (to name arrivals) and the field
/// the sensor reads.
#[derive(Debug, Clone, Default)]
pub struct Environment {
    pub current: Current,
    pub bottom: Bottom,
    /// The mission's stations, in its order: a swim ending within 1 cm of one is its arrival.
    pub stations: Vec<Point>,
    /// The field the virtual sensor reads; `None`: no samples.
    pub field: Option<Field>,
}

/// How the plan is executed. Every default is documented on its field.
#[derive(Debug, Clone, PartialEq)]
pub struct ExecuteOptions {
    /// The controller period T (s). Default 0.1 s (§7.4).
    pub period: f64,
    /// The heading autopilot on glides (its reference is each glide's heading). Default
    /// k0 = 3, ε = 10 rad/s, tail ±15°, otherwise [`HeadingSettings::default`]: the settings
    /// `docs/heading.md` measures to converge (within ±2° in 13 s) without the thin-layer
    /// limit cycle of the default ε = 1 rad/s.
    pub heading: HeadingSettings,
    /// The flight computer's instruments (default ideal: the true state at every tick) and
    /// their noise seed.
    pub instruments: SensorSuite,
    pub seed: u64,
    pub surface: SurfaceModel,
    /// The virtual sensor: rate and depth bins. Default 1 Hz, 0.5 m.
    pub sensor: SensorSpec,
    /// A segment may run this many times its planned duration. Default 3.
    pub time_cap_factor: f64,
    /// … and at least this long past it (s). Default 60 s (a short segment's transients).
    pub time_cap_margin: f64,
    /// The stall test of a depth-ended segment: in every window of this length (s) the depth
    /// must move at least `stall_progress` (m) towards the target. Defaults 60 s and 0.05 m
    /// (Grace glides at about 0.1 m/s vertically).
    pub stall_window: f64,
    pub stall_progress: f64,
    /// A transition ends when every actuator is within this fraction of its range of its new
    /// command. Default 0.01.
    pub settle_fraction: f64,
}

impl Default for ExecuteOptions {
    fn default() -> Self {
        ExecuteOptions {
            period: 0.1,
            heading: HeadingSettings { k0: 3.0, epsilon: 10.0, ..HeadingSettings::default() },
            instruments: SensorSuite::ideal(),
            seed: 1,
            surface: SurfaceModel::default(),
            sensor: SensorSpec { rate: 1.0, depth_bin: 0.5 },
            time_cap_factor: 3.0,
            time_cap_margin: 60.0,
            stall_window: 60.0,
            stall_progress: 0.05,
            settle_fraction: 0.01,
        }
    }
}

/// Where and when something went wrong.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Where {
    /// The plan segment (index into [`Plan::segments`]) and its motion.
    pub segment: usize,
    pub kind: SegmentKind,
    /// Mission time (s).
    pub t: f64,
    pub position: Point,
    /// Depth (m).
    pub depth: f64,
}

impl std::fmt::Display for Where {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "segment {} ({}) at t = {:.1} s, north {:.2} m, east {:.2} m, depth {:.3} m", self.segment, self.kind.name(), self.t, self.position.north, self.position.east, self.depth)
    }
}

/// Why a plan could not be executed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ExecuteError {
    /// The plan or the options hold a value that cannot be flown.
    #[error("cannot execute the plan: {field} = {value}: {allowed}")]
    Invalid { field: String, value: f64, allowed: &'static str },
    /// The mission autopilot refused a step (its index is within the dive sequence).
    #[error("cannot execute the plan: the mission autopilot refused a step: {0}")]
    Autopilot(#[from] MissionError),
    #[error(transparent)]
    Instruments(#[from] SensorError),
    #[error("{at}: the simulation failed: {source}")]
    Simulation { at: Where, source: SimError },
    #[error("{at}: grounded: below the water depth {water_depth:.2} m")]
    Grounded { at: Where, water_depth: f64 },
    #[error("{at}: stuck: the depth moved {moved:.3} m towards the target {target:.2} m in the last {window:.0} s")]
    Stalled { at: Where, target: f64, moved: f64, window: f64 },
    #[error("{at}: over the segment's time cap of {cap:.1} s (planned {planned:.1} s)")]
    TimeCap { at: Where, cap: f64, planned: f64 },
    #[error("{at}: the state is not finite")]
    NonFinite { at: Where },
}

/// The vehicle as the executor carries it from segment to segment.
#[derive(Debug, Clone)]
pub(crate) struct Craft {
    /// Ticks done: the time is k·T.
    pub k: u64,
    pub period: f64,
    /// The model's 13 states (on the surface: position, level attitude at the heading,
    /// velocity along the heading).
    pub x: State,
    /// The acting controls.
    pub acting: Controls,
    /// Whether the vehicle is at the surface (the surface model has it).
    pub afloat: bool,
    /// The speed of the last surface motion (m/s).
    pub surface_speed: f64,
}

impl Craft {
    pub fn t(&self) -> f64 {
        self.k as f64 * self.period
    }
    pub fn position(&self) -> Point {
        Point::new(self.x[0], self.x[1])
    }
    pub fn depth(&self) -> f64 {
        self.x[2]
    }
    pub fn heading(&self) -> f64 {
        dynamics::derived(&self.x).psi
    }
    /// Put the craft on the surface at `p`, level, heading `psi`, moving at `speed` (m/s).
    pub fn set_afloat(&mut self, p: Point, psi: f64, speed: f64) {
        self.x = dynamics::state_from_euler([p.north, p.east, 0.0], 0.0, 0.0, psi, [speed, 0.0, 0.0], [0.0; 3]);
        self.afloat = true;
    }
    pub fn track_point(&self, segment: usize) -> TrackPoint {
        let d = dynamics::derived(&self.x);
        TrackPoint {
            t: self.t(),
            north: self.x[0],
            east: self.x[1],
            depth: self.x[2],
            phi: d.phi,
            theta: d.theta,
            psi: d.psi,
            speed: d.speed,
            m0: self.acting.m0,
            r_p1: self.acting.r_p1,
            tail: self.acting.tail,
            segment,
        }
    }
    pub fn at(&self, segment: usize, kind: SegmentKind) -> Where {
        Where { segment, kind, t: self.t(), position: self.position(), depth: self.depth() }
    }
}

/// The controls a motion holds (or moves to).
pub(crate) fn controls_of(m: &Motion) -> Option<Controls> {
    match m {
        Motion::Glide { controls, .. } | Motion::Spiral { controls, .. } => Some(*controls),
        Motion::Transition { to, .. } => Some(*to),
        Motion::Surface { .. } | Motion::Hold => None,
    }
}

/// Whether segment `s` runs on the 6-DOF model.
pub(crate) fn underwater(s: &crate::mission::spec::Segment) -> bool {
    match s.motion {
        Motion::Glide { .. } | Motion::Spiral { .. } => true,
        Motion::Transition { .. } => s.start_depth > SURFACE_DEPTH,
        Motion::Surface { .. } | Motion::Hold => false,
    }
}

fn validate(plan: &Plan, opts: &ExecuteOptions, vehicle: &Vehicle) -> Result<(), ExecuteError> {
    let bad = |field: String, value: f64, allowed| Err(ExecuteError::Invalid { field, value, allowed });
    if plan.segments.is_empty() {
        return bad("plan.segments".into(), 0.0, "a plan needs at least one segment");
    }
    if !(opts.period >= 1e-3 && opts.period <= 10.0) {
        return bad("period".into(), opts.period, "from 1 ms to 10 s");
    }
    for (f, v) in [("time_cap_factor", opts.time_cap_factor), ("time_cap_margin", opts.time_cap_margin), ("stall_window", opts.stall_window), ("stall_progress", opts.stall_progress), ("settle_fraction", opts.settle_fraction)] {
        if !(v > 0.0 && v.is_finite()) {
            return bad(f.into(), v, "must be positive and finite");
        }
    }
    if !(opts.time_cap_factor >= 1.0) {
        return bad("time_cap_factor".into(), opts.time_cap_factor, "must be at least 1");
    }
    if !(opts.sensor.rate > 0.0 && opts.sensor.rate <= 1000.0) {
        return bad("sensor.rate".into(), opts.sensor.rate, "must be in (0, 1000] Hz");
    }
    if let Err((f, v, a)) = opts.surface.validate() {
        return bad(f.into(), v, a);
    }
    let tail = &vehicle.actuators.tail;
    if !(opts.heading.tail_limit <= tail.max.min(-tail.min) * (1.0 + 1e-12)) {
        return bad("heading.tail_limit".into(), opts.heading.tail_limit, "at most the vehicle's tail range (its actuators.tail min and max)");
    }
    for (i, s) in plan.segments.iter().enumerate() {
        let f = |name: &str| format!("plan.segments[{i}].{name}");
        for (name, v) in [("start.north", s.start.north), ("start.east", s.start.east), ("start_depth", s.start_depth), ("end.north", s.end.north), ("end.east", s.end.east), ("end_depth", s.end_depth)] {
            if !v.is_finite() {
                return bad(f(name), v, "must be finite (m)");
            }
        }
        if !(s.duration >= 0.0 && s.duration <= 1e6) {
            return bad(f("duration"), s.duration, "must be from 0 to 1e6 s");
        }
        match s.motion {
            Motion::Surface { speed, heading } => {
                if !(speed > 0.0 && speed <= 5.0) {
                    return bad(f("motion.speed"), speed, "a surface swim's speed must be in (0, 5] m/s");
                }
                if !heading.is_finite() {
                    return bad(f("motion.heading"), heading, "must be finite (rad)");
                }
            }
            Motion::Glide { heading, from, to, .. } => {
                if !heading.is_finite() {
                    return bad(f("motion.heading"), heading, "must be finite (rad)");
                }
                if !(from.is_finite() && to.is_finite() && from != to) {
                    return bad(f("motion.to"), to, "a glide must go from one finite depth to another");
                }
            }
            Motion::Spiral { from, to, .. } => {
                if !(from.is_finite() && to.is_finite() && from != to) {
                    return bad(f("motion.to"), to, "a spiral must go from one finite depth to another");
                }
            }
            Motion::Transition { .. } | Motion::Hold => {}
        }
        if let Some(c) = controls_of(&s.motion) {
            for (name, v, a) in [("m0", c.m0, &vehicle.actuators.m0), ("r_p1", c.r_p1, &vehicle.actuators.r_p1), ("tail", c.tail, &vehicle.actuators.tail)] {
                if !(v >= a.min && v <= a.max) {
                    return bad(f(&format!("motion.controls.{name}")), v, "outside the vehicle's actuator range");
                }
            }
        }
    }
    Ok(())
}

/// The acting controls at the start: the first underwater motion's (a transition's `from`).
fn initial_controls(plan: &Plan) -> Controls {
    for s in &plan.segments {
        match s.motion {
            Motion::Transition { from, .. } => return from,
            Motion::Glide { controls, .. } | Motion::Spiral { controls, .. } => return controls,
            _ => {}
        }
    }
    Controls::new(0.0, 0.0, 0.0)
}

fn initial_heading(plan: &Plan) -> f64 {
    for s in &plan.segments {
        match s.motion {
            Motion::Glide { heading, .. } => return heading,
            Motion::Surface { .. } => return s.start.bearing_to(&s.end),
            _ => {}
        }
    }
    0.0
}

/// The per-segment bookkeeping while it runs.
pub(crate) struct Open {
    pub index: usize,
    pub start_time: f64,
    pub start: Point,
    pub deepest: f64,
}

impl Open {
    pub fn new(index: usize, craft: &Craft) -> Self {
        Open { index, start_time: craft.t(), start: craft.position(), deepest: craft.depth().max(0.0) }
    }
    pub fn close(self, plan: &Plan, craft: &Craft, trigger: Option<Trigger>) -> SegmentReport {
        let s = &plan.segments[self.index];
        let end = craft.position();
        let planned = Point::new(s.end.north - s.start.north, s.end.east - s.start.east);
        SegmentReport {
            index: self.index,
            leg: s.leg,
            kind: SegmentKind::of(&s.motion),
            planned_duration: s.duration,
            start_time: self.start_time,
            duration: craft.t() - self.start_time,
            planned_end: s.end,
            planned_end_depth: s.end_depth,
            start: self.start,
            end,
            end_depth: craft.depth(),
            deepest: self.deepest.max(craft.depth()),
            drift: Point::new(end.north - self.start.north - planned.north, end.east - self.start.east - planned.east),
            trigger,
        }
    }
}

/// The time cap of a segment planned to last `planned` (s).
pub(crate) fn time_cap(opts: &ExecuteOptions, planned: f64) -> f64 {
    (opts.time_cap_factor * planned).max(planned + opts.time_cap_margin)
}

/// Execute `plan` on `vehicle` in `env` (see the module text).
pub fn execute(vehicle: &Vehicle, plan: &Plan, env: &Environment, opts: &ExecuteOptions) -> Result<MissionRun, ExecuteError> {
    validate(plan, opts, vehicle)?;
    let first = &plan.segments[0];
    let mut craft = Craft {
        k: 0,
        period: opts.period,
        x: State::zeros(),
        acting: initial_controls(plan),
        afloat: true,
        surface_speed: 0.0,
    };
    craft.set_afloat(first.start, initial_heading(plan), 0.0);
    craft.x[2] = first.start_depth;
    craft.afloat = first.start_depth <= SURFACE_DEPTH;
    let mut flight = dive::Flight::new(vehicle, env, opts)?;
    let mut track = vec![craft.track_point(0)];
    let mut segments: Vec<SegmentReport> = Vec::with_capacity(plan.segments.len());
    let mut arrivals = Vec::new();
    let mut usage = Usage::default();
    let acts = [vehicle.actuators.m0.clone(), vehicle.actuators.r_p1.clone(), vehicle.actuators.tail.clone()];
    let mut i = 0;
    while i < plan.segments.len() {
        let s = &plan.segments[i];
        if underwater(s) {
            let mut j = i;
            while j < plan.segments.len() && underwater(&plan.segments[j]) {
                j += 1;
            }
            flight.fly(plan, i..j, &mut craft, &mut track, &mut segments)?;
            i = j;
            continue;
        }
        // a surface segment: on the surface now (floating up if a climb ended below it)
        if !craft.afloat {
            craft.set_afloat(craft.position(), craft.heading(), 0.0);
        }
        let kind = SegmentKind::of(&s.motion);
        let open = Open::new(i, &craft);
        let cap = time_cap(opts, s.duration);
        let mut a = surface::Afloat { position: craft.position(), heading: craft.heading() };
        let dt = opts.period;
        match s.motion {
            Motion::Surface { speed, .. } => {
                while a.position.distance(&s.end) > opts.surface.arrival_radius {
                    if craft.t() - open.start_time > cap {
                        return Err(ExecuteError::TimeCap { at: craft.at(i, kind), cap, planned: s.duration });
                    }
                    surface::swim_tick(&opts.surface, &mut a, &s.end, speed, &env.current, craft.t(), dt);
                    craft.k += 1;
                    craft.set_afloat(a.position, a.heading, speed);
                    usage.surface_time += dt;
                    track.push(craft.track_point(i));
                }
                craft.surface_speed = speed;
                let station = env.stations.iter().position(|p| p.distance(&s.end) <= 0.01);
                arrivals.push(Arrival { segment: i, station, target: s.end, reached: a.position, error: a.position.distance(&s.end) });
            }
            Motion::Hold => {
                let n = (s.duration / dt - 1e-9).ceil().max(0.0) as u64;
                for _ in 0..n {
                    surface::drift_tick(&mut a, &env.current, craft.t(), dt);
                    craft.k += 1;
                    craft.set_afloat(a.position, a.heading, 0.0);
                    track.push(craft.track_point(i));
                }
                craft.surface_speed = 0.0;
            }
            Motion::Transition { to, .. } => {
                let from = craft.acting;
                let settle = surface::settle_time(&acts, &from, &to, opts.settle_fraction);
                let n = (settle / dt - 1e-9).ceil().max(0.0) as u64;
                let t0 = craft.t();
                for _ in 0..n {
                    surface::drift_tick(&mut a, &env.current, craft.t(), dt);
                    craft.k += 1;
                    craft.acting = surface::actuators_after(&acts, &from, &to, craft.t() - t0);
                    craft.set_afloat(a.position, a.heading, 0.0);
                    track.push(craft.track_point(i));
                }
                craft.surface_speed = 0.0;
            }
            Motion::Glide { .. } | Motion::Spiral { .. } => unreachable!("underwater segments run in the dive"),
        }
        segments.push(open.close(plan, &craft, None));
        i += 1;
    }
    // the actuators' usage from the track's acting controls
    for w in track.windows(2) {
        let dt = w[1].t - w[0].t;
        for (d, range, travel, time) in [
            ((w[1].m0 - w[0].m0).abs(), vehicle.actuators.m0.max - vehicle.actuators.m0.min, &mut usage.ballast_moved, 0usize),
            ((w[1].r_p1 - w[0].r_p1).abs(), vehicle.actuators.r_p1.max - vehicle.actuators.r_p1.min, &mut usage.movable_mass_travel, 1),
            ((w[1].tail - w[0].tail).abs(), vehicle.actuators.tail.max - vehicle.actuators.tail.min, &mut usage.tail_travel, 2),
        ] {
            *travel += d;
            if d > 1e-9 * range {
                match time {
                    0 => usage.pump_time += dt,
                    1 => usage.movable_mass_time += dt,
                    _ => usage.servo_time += dt,
                }
            }
        }
    }
    let duration = craft.t();
    usage.total_time = duration;
    let deepest = track.iter().map(|p| p.depth).fold(0.0, f64::max);
    let last = plan.segments.last().map_or(Point::default(), |s| s.end);
    let end = craft.position();
    let samples = match &env.field {
        Some(f) => sensor::sample_track(&track, f, &opts.sensor),
        None => Vec::new(),
    };
    let bins = sensor::depth_bins(&samples, opts.sensor.depth_bin);
    Ok(MissionRun {
        segments,
        arrivals,
        planned_duration: plan.segments.iter().map(|s| s.duration).sum(),
        duration,
        deepest,
        drift: Point::new(end.north - last.north, end.east - last.east),
        usage,
        track,
        samples,
        bins,
    })
}
