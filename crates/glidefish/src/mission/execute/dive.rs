//! A dive sequence (consecutive glides, spirals and submerged transitions) on the full 6-DOF
//! model in the closed-loop simulator, under [`MissionAutopilot`].
//!
//! **Steps.** Each plan segment becomes one autopilot [`Step`]: a glide commands its m0, r_p1
//! and holds its heading with the heading autopilot, ending when the depth reading crosses
//! its `to` (down: at least; up: at most — `to` = 0 is the surface); a spiral holds its tail
//! and ends the same way; a transition commands its `to`, holds the heading of the glide
//! beside it (the tail straight otherwise) and ends after the actuators' settle time.
//!
//! **Ticks.** The executor calls [`closed_loop::run`] for one controller period at a time,
//! from the state (and the acting actuator positions) the last call ended with, the
//! autopilot's and the instruments' clocks shifted to mission time: the same integration as
//! one long run (the closed loop restarts its integrator at every tick anyway), with the
//! executor free to end the sequence at the tick where the last step ends and to check the
//! vehicle between ticks (grounding, stall, time cap, non-finite state). A time-varying
//! current (a series or a tide) is shifted to mission time for each call. The plant has no
//! random disturbance (its stream would restart at each call).

use std::ops::Range;

use glidefish_control::mission::{EndCondition, MissionAutopilot, Step, TailMode};
use glidefish_control::{Autopilot, Commands, Readings};

use super::report::{SegmentKind, SegmentReport, TrackPoint, Trigger};
use super::{surface, time_cap, Craft, Environment, ExecuteError, ExecuteOptions, Open};
use crate::dynamics::{self, Controls};
use crate::mission::spec::{Motion, Plan};
use crate::sim::closed_loop::{self, Instruments, LoopConfig, Perfect};
use crate::sim::current::{Current, Table};
use crate::sim::sensors::SensorBank;
use crate::sim::{ControlSchedule, InitialState, Simulator};
use crate::vehicle::Vehicle;

/// The autopilot seen at mission time.
struct Shifted<'a, 'b> {
    inner: &'a mut MissionAutopilot<'b>,
    offset: f64,
}

impl Autopilot for Shifted<'_, '_> {
    fn step(&mut self, t: f64, r: &Readings) -> Commands {
        self.inner.step(t + self.offset, r)
    }
}

/// The instruments at mission time.
struct ShiftedInstruments<'a> {
    inner: &'a mut dyn Instruments,
    offset: f64,
}

impl Instruments for ShiftedInstruments<'_> {
    fn next_time(&self) -> f64 {
        self.inner.next_time() - self.offset
    }
    fn sample_due(&mut self, t: f64, x: &[f64; 13]) {
        self.inner.sample_due(t + self.offset, x)
    }
    fn sample_tick(&mut self, t: f64, x: &[f64; 13]) {
        self.inner.sample_tick(t + self.offset, x)
    }
    fn readings(&self) -> Readings {
        self.inner.readings()
    }
}

/// `c` with its clock started at `offset` (s): v_shifted(t) = v(t + offset).
fn shifted_current(c: &Current, offset: f64) -> Current {
    match c {
        Current::Series(tab) => {
            let rows: Vec<(f64, [f64; 3])> = tab.rows().iter().map(|(t, v)| (t - offset, *v)).collect();
            Table::new(tab.axis(), rows).map(Current::Series).unwrap_or_else(|_| c.clone())
        }
        Current::Tidal(td) => {
            let mut td = *td;
            td.phase += 2.0 * std::f64::consts::PI * offset / td.period;
            Current::Tidal(td)
        }
        _ => c.clone(),
    }
}

/// The closed-loop machinery of a mission: the plant, the instruments, the settings.
pub(crate) struct Flight<'e> {
    plant: Simulator,
    env: &'e Environment,
    opts: ExecuteOptions,
    instruments: Box<dyn Instruments>,
    time_varying: bool,
}

impl<'e> Flight<'e> {
    pub fn new(vehicle: &Vehicle, env: &'e Environment, opts: &ExecuteOptions) -> Result<Self, ExecuteError> {
        let plant = Simulator::new(vehicle).in_current(env.current.clone());
        let instruments: Box<dyn Instruments> = if opts.instruments == crate::sim::sensors::SensorSuite::ideal() {
            Box::new(Perfect::default())
        } else {
            Box::new(SensorBank::new(&opts.instruments, opts.seed)?)
        };
        let time_varying = matches!(env.current, Current::Series(_) | Current::Tidal(_));
        Ok(Flight { plant, env, opts: opts.clone(), instruments, time_varying })
    }

    fn steps(&self, plan: &Plan, range: Range<usize>, start: Controls) -> Vec<Step> {
        let acts = &self.plant.actuators;
        let mut commanded = start;
        let segs = &plan.segments[range.clone()];
        let mut out = Vec::with_capacity(segs.len());
        for (n, s) in segs.iter().enumerate() {
            let depth_end = |from: f64, to: f64| if to > from { EndCondition::DepthAtLeast(to) } else { EndCondition::DepthAtMost(to) };
            let step = match s.motion {
                Motion::Glide { controls, heading, from, to } => Step { m0: controls.m0, r_p1: controls.r_p1, tail: TailMode::Heading(heading), end: depth_end(from, to) },
                Motion::Spiral { controls, from, to } => Step { m0: controls.m0, r_p1: controls.r_p1, tail: TailMode::Hold(controls.tail), end: depth_end(from, to) },
                Motion::Transition { to, .. } => {
                    // the heading of the glide beside it: the one before, else the one after
                    let beside = segs[..n].iter().rev().chain(segs[n + 1..].iter()).find_map(|g| match g.motion {
                        Motion::Glide { heading, .. } => Some(heading),
                        _ => None,
                    });
                    let tail = beside.map_or(TailMode::Hold(to.tail), TailMode::Heading);
                    Step { m0: to.m0, r_p1: to.r_p1, tail, end: EndCondition::After(surface::settle_time(acts, &commanded, &to, self.opts.settle_fraction)) }
                }
                Motion::Surface { .. } | Motion::Hold => unreachable!("surface segments run on the surface model"),
            };
            commanded = Controls::new(step.m0, step.r_p1, if let TailMode::Hold(d) = step.tail { d } else { 0.0 });
            out.push(step);
        }
        out
    }

    /// Fly segments `range` of `plan` from `craft`, appending to `track` and `reports`.
    pub fn fly(&mut self, plan: &Plan, range: Range<usize>, craft: &mut Craft, track: &mut Vec<TrackPoint>, reports: &mut Vec<SegmentReport>) -> Result<(), ExecuteError> {
        let first = range.start;
        let steps = self.steps(plan, range.clone(), craft.acting);
        let mut ap = MissionAutopilot::new(&steps, self.opts.heading)?;
        if craft.afloat {
            // a dive from the surface: level, at the last swim's speed along the heading
            let psi = craft.heading();
            craft.x = dynamics::state_from_euler([craft.x[0], craft.x[1], 0.0], 0.0, 0.0, psi, [craft.surface_speed, 0.0, 0.0], [0.0; 3]);
            craft.afloat = false;
        }
        let period = self.opts.period;
        let mut cfg = LoopConfig { duration: period, period, sample_interval: None, record_ticks: false, ..Default::default() };
        let mut open = Open::new(first, craft);
        let mut stall = (craft.t(), craft.depth());
        let kind_of = |i: usize| SegmentKind::of(&plan.segments[i].motion);
        loop {
            let t = craft.t();
            let index_before = ap.index();
            if self.time_varying {
                self.plant.current = shifted_current(&self.env.current, t);
            }
            let d = dynamics::derived(&craft.x);
            let init = InitialState {
                position: [craft.x[0], craft.x[1], craft.x[2]],
                phi: d.phi,
                theta: d.theta,
                psi: d.psi,
                velocity: [craft.x[7], craft.x[8], craft.x[9]],
                rate: [craft.x[10], craft.x[11], craft.x[12]],
            };
            let schedule = ControlSchedule::constant(craft.acting);
            let result = {
                let mut sap = Shifted { inner: &mut ap, offset: t };
                let mut ins = ShiftedInstruments { inner: self.instruments.as_mut(), offset: t };
                closed_loop::run(&self.plant, &init, &schedule, &mut sap, &mut ins, &cfg)
            };
            // the steps that ended at this tick end at t, in the state at t
            for done in index_before..ap.index() {
                let seg = first + done;
                let trigger = match steps[done].end {
                    EndCondition::After(_) => None,
                    _ => ap.last_switch().map(|s| Trigger { t: s.t, depth: s.depth }),
                };
                let next = Open::new(seg + 1, craft);
                reports.push(std::mem::replace(&mut open, next).close(plan, craft, trigger));
                stall = (t, craft.depth());
            }
            if ap.is_done() {
                return Ok(());
            }
            let seg = first + ap.index();
            let run = result.map_err(|source| ExecuteError::Simulation { at: craft.at(seg, kind_of(seg)), source })?;
            let Some(last) = run.trajectory.samples.last() else {
                return Err(ExecuteError::NonFinite { at: craft.at(seg, kind_of(seg)) });
            };
            if !last.state.iter().all(|v| v.is_finite()) {
                return Err(ExecuteError::NonFinite { at: craft.at(seg, kind_of(seg)) });
            }
            craft.x = last.state;
            craft.acting = last.controls;
            craft.k += 1;
            let accepted = run.trajectory.stats.accepted.max(1);
            cfg.integrator.h_init = Some(period / accepted as f64);
            track.push(craft.track_point(seg));
            open.deepest = open.deepest.max(craft.depth());
            // the checks between ticks
            let at = craft.at(seg, kind_of(seg));
            let water = self.env.bottom.water_depth(&at.position);
            if at.depth > water {
                return Err(ExecuteError::Grounded { at, water_depth: water });
            }
            let planned = plan.segments[seg].duration;
            let cap = time_cap(&self.opts, planned);
            if at.t - open.start_time > cap + 1e-9 {
                return Err(ExecuteError::TimeCap { at, cap, planned });
            }
            let target = match steps[ap.index()].end {
                EndCondition::DepthAtLeast(z) => Some((z, 1.0)),
                EndCondition::DepthAtMost(z) => Some((z, -1.0)),
                EndCondition::After(_) => None,
            };
            if let Some((z, dir)) = target {
                if at.t - stall.0 >= self.opts.stall_window - 1e-9 {
                    let moved = (at.depth - stall.1) * dir;
                    if moved < self.opts.stall_progress {
                        return Err(ExecuteError::Stalled { at, target: z, moved, window: self.opts.stall_window });
                    }
                    stall = (at.t, at.depth);
                }
            } else {
                stall = (at.t, at.depth);
            }
        }
    }
}
