//! A mission's dive sequence as a flight-computer state machine: glides under the heading
//! autopilot, spirals with the tail held, actuator transitions, each step ended by a depth
//! threshold crossed in the pressure reading (a depth-triggered inflection) or by a time.
//!
//! [`MissionAutopilot`] holds a borrowed list of [`Step`]s (no allocation: the firmware keeps
//! the list in a static array, the simulator in a `Vec`). At each tick it first tests the
//! current step's end condition on the tick's readings; if it holds, the step ends at this
//! tick ([`Switch`] records when and at which depth reading) and the next step begins and
//! commands at once, in the same tick. So an inflection fires at the first tick whose depth
//! reading is past the threshold: at most one controller period T after the true crossing
//! (plus the pressure sensor's own delay, if it samples slower than the controller).
//!
//! Commands: every step commands m0 and r_p1 (the pump and the movable mass) and the tail:
//! [`TailMode::Heading`] runs Chapter 7's [`HeadingAutopilot`] with the step's reference
//! (a fresh one at each step: its yaw filter starts at the step's first reading),
//! [`TailMode::Hold`] holds an angle. After the last step ends, the last step's commands are
//! held and [`MissionAutopilot::is_done`] is true.

use core::fmt;

use crate::autopilot::{Autopilot, Commands, Readings};
use crate::heading::{HeadingAutopilot, HeadingError, HeadingSettings};

/// What the tail does during a step.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum TailMode {
    /// Hold the tail at this angle (rad): a spiral's tail, or straight.
    Hold(f64),
    /// Hold this heading (rad from north) with the sliding-mode heading autopilot.
    Heading(f64),
}

/// When a step ends.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum EndCondition {
    /// When the depth reading is at least this (m, positive down): the bottom of a dive.
    DepthAtLeast(f64),
    /// When the depth reading is at most this (m): the top of a climb (0: the surface).
    DepthAtMost(f64),
    /// This long (s) after the step's first tick: an actuator transition, a timed hold.
    After(f64),
}

/// One step of a dive sequence: the buoyancy and mass commands, the tail, the end.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Step {
    /// Net buoyancy command m0 (kg).
    pub m0: f64,
    /// Movable-mass command r_p1 (m).
    pub r_p1: f64,
    pub tail: TailMode,
    pub end: EndCondition,
}

/// A step ended: which, at which tick, at which depth reading.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Switch {
    /// Index of the step that ended.
    pub step: usize,
    /// The tick's time (s).
    pub t: f64,
    /// The depth reading that ended it (m).
    pub depth: f64,
}

/// A step that cannot be flown.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum MissionError {
    /// Step `step`'s `field` = `value` is not allowed.
    InvalidStep { step: usize, field: &'static str, value: f64, allowed: &'static str },
    /// The heading autopilot refused step `step`'s settings.
    Heading { step: usize, source: HeadingError },
}

impl fmt::Display for MissionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MissionError::InvalidStep { step, field, value, allowed } => write!(f, "mission step {step}: {field} = {value}: {allowed}"),
            MissionError::Heading { step, source } => write!(f, "mission step {step}: {source}"),
        }
    }
}

impl core::error::Error for MissionError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            MissionError::Heading { source, .. } => Some(source),
            MissionError::InvalidStep { .. } => None,
        }
    }
}

/// The dive-sequence autopilot.
#[derive(Debug, Clone)]
pub struct MissionAutopilot<'a> {
    steps: &'a [Step],
    base: HeadingSettings,
    index: usize,
    /// the first tick of the current step
    started: Option<f64>,
    heading: Option<HeadingAutopilot>,
    last_switch: Option<Switch>,
    switches: usize,
}

impl<'a> MissionAutopilot<'a> {
    /// An autopilot for `steps` (at least one), the heading steps flown with `base` (its
    /// reference replaced by each step's heading). Every step is validated here.
    pub fn new(steps: &'a [Step], base: HeadingSettings) -> Result<Self, MissionError> {
        if steps.is_empty() {
            return Err(MissionError::InvalidStep { step: 0, field: "steps", value: 0.0, allowed: "a dive sequence needs at least one step" });
        }
        for (i, s) in steps.iter().enumerate() {
            let bad = |field, value, allowed| Err(MissionError::InvalidStep { step: i, field, value, allowed });
            if !s.m0.is_finite() {
                return bad("m0", s.m0, "must be finite (kg)");
            }
            if !s.r_p1.is_finite() {
                return bad("r_p1", s.r_p1, "must be finite (m)");
            }
            match s.tail {
                TailMode::Hold(d) if !d.is_finite() => return bad("tail", d, "must be finite (rad)"),
                TailMode::Heading(r) => {
                    HeadingSettings { reference: r, ..base }.validate().map_err(|source| MissionError::Heading { step: i, source })?;
                }
                TailMode::Hold(_) => {}
            }
            match s.end {
                EndCondition::DepthAtLeast(d) | EndCondition::DepthAtMost(d) if !d.is_finite() => return bad("end depth", d, "must be finite (m)"),
                EndCondition::After(d) if !(d >= 0.0 && d.is_finite()) => return bad("end time", d, "must be finite and ≥ 0 (s)"),
                _ => {}
            }
        }
        let mut ap = MissionAutopilot { steps, base, index: 0, started: None, heading: None, last_switch: None, switches: 0 };
        ap.enter(0);
        Ok(ap)
    }

    fn enter(&mut self, i: usize) {
        self.index = i;
        self.started = None;
        self.heading = match self.steps.get(i).map(|s| s.tail) {
            // validated in `new`
            Some(TailMode::Heading(r)) => HeadingAutopilot::new(HeadingSettings { reference: r, ..self.base }).ok(),
            _ => None,
        };
    }

    /// The index of the step being flown (`steps.len()` once the last has ended).
    pub fn index(&self) -> usize {
        self.index
    }

    /// Whether every step has ended.
    pub fn is_done(&self) -> bool {
        self.index >= self.steps.len()
    }

    /// The last step end, if any.
    pub fn last_switch(&self) -> Option<Switch> {
        self.last_switch
    }

    /// How many steps have ended.
    pub fn switch_count(&self) -> usize {
        self.switches
    }

    fn ended(step: &Step, started: f64, t: f64, depth: f64) -> bool {
        match step.end {
            EndCondition::DepthAtLeast(d) => depth >= d,
            EndCondition::DepthAtMost(d) => depth <= d,
            // a relative tolerance: ticks at k·T meet the end time to rounding
            EndCondition::After(d) => t - started >= d - 1e-9 * d.max(1.0),
        }
    }
}

impl Autopilot for MissionAutopilot<'_> {
    fn step(&mut self, t: f64, r: &Readings) -> Commands {
        // a non-finite depth reading ends nothing (the heading law rejects it too)
        while let Some(step) = self.steps.get(self.index) {
            let started = *self.started.get_or_insert(t);
            if r.depth.is_finite() && t.is_finite() && Self::ended(step, started, t, r.depth) {
                self.last_switch = Some(Switch { step: self.index, t, depth: r.depth });
                self.switches += 1;
                self.enter(self.index + 1);
                continue;
            }
            break;
        }
        let Some(step) = self.steps.get(self.index).or(self.steps.last()) else {
            return Commands::default();
        };
        let tail = match (step.tail, self.heading.as_mut()) {
            (TailMode::Hold(d), _) => d,
            (TailMode::Heading(_), Some(h)) => h.tail_command(t, r),
            // done, last step a heading step: tail straight
            (TailMode::Heading(_), None) => 0.0,
        };
        Commands { m0: Some(step.m0), r_p1: Some(step.r_p1), tail: Some(tail) }
    }

    fn reset(&mut self) {
        self.last_switch = None;
        self.switches = 0;
        self.enter(0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn readings(depth: f64) -> Readings {
        Readings { attitude: [0.0, -0.5, 0.2], rates: [0.0; 3], depth, velocity: None, position: None }
    }

    #[test]
    fn steps_end_on_depth_and_time() {
        let steps = [
            Step { m0: 0.04, r_p1: 0.005, tail: TailMode::Heading(0.2), end: EndCondition::DepthAtLeast(2.0) },
            Step { m0: -0.04, r_p1: -0.005, tail: TailMode::Hold(0.0), end: EndCondition::After(1.0) },
            Step { m0: -0.04, r_p1: -0.005, tail: TailMode::Hold(0.1), end: EndCondition::DepthAtMost(0.0) },
        ];
        let mut ap = MissionAutopilot::new(&steps, HeadingSettings::default()).unwrap();
        let c = ap.step(0.0, &readings(0.0));
        assert_eq!((c.m0, c.r_p1), (Some(0.04), Some(0.005)));
        assert_eq!(ap.index(), 0);
        ap.step(0.1, &readings(1.99));
        assert_eq!(ap.index(), 0);
        // crossing: the next step commands in the same tick
        let c = ap.step(0.2, &readings(2.01));
        assert_eq!(ap.index(), 1);
        assert_eq!(c.m0, Some(-0.04));
        assert_eq!(ap.last_switch(), Some(Switch { step: 0, t: 0.2, depth: 2.01 }));
        ap.step(1.1, &readings(2.5));
        assert_eq!(ap.index(), 1);
        let c = ap.step(1.2, &readings(2.5));
        assert_eq!(ap.index(), 2);
        assert_eq!(c.tail, Some(0.1));
        ap.step(5.0, &readings(-0.01));
        assert!(ap.is_done());
        assert_eq!(ap.switch_count(), 3);
        // done: the last step's commands held
        let c = ap.step(5.1, &readings(-0.01));
        assert_eq!((c.m0, c.tail), (Some(-0.04), Some(0.1)));
        // a NaN depth ends nothing
        ap.reset();
        ap.step(0.0, &readings(f64::NAN));
        assert_eq!(ap.index(), 0);
    }

    #[test]
    fn bad_steps_are_refused() {
        let s = |end| [Step { m0: 0.04, r_p1: 0.0, tail: TailMode::Hold(0.0), end }];
        assert!(matches!(MissionAutopilot::new(&s(EndCondition::After(-1.0)), HeadingSettings::default()), Err(MissionError::InvalidStep { field: "end time", .. })));
        assert!(matches!(MissionAutopilot::new(&s(EndCondition::DepthAtLeast(f64::NAN)), HeadingSettings::default()), Err(MissionError::InvalidStep { field: "end depth", .. })));
        let h = [Step { m0: 0.0, r_p1: 0.0, tail: TailMode::Heading(f64::INFINITY), end: EndCondition::After(1.0) }];
        assert!(matches!(MissionAutopilot::new(&h, HeadingSettings::default()), Err(MissionError::Heading { step: 0, .. })));
        assert!(MissionAutopilot::new(&[], HeadingSettings::default()).is_err());
    }
}
