//! What an executed plan reports: the track, the samples, per segment the plan against the
//! simulation, per station the arrival error, and the actuators' usage.

use crate::mission::spec::{Motion, Plan, Point};

/// Which motion a segment is (for tables and figures).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum SegmentKind {
    Surface,
    Glide,
    Spiral,
    Transition,
    Hold,
}

impl SegmentKind {
    pub fn of(m: &Motion) -> Self {
        match m {
            Motion::Surface { .. } => SegmentKind::Surface,
            Motion::Glide { .. } => SegmentKind::Glide,
            Motion::Spiral { .. } => SegmentKind::Spiral,
            Motion::Transition { .. } => SegmentKind::Transition,
            Motion::Hold => SegmentKind::Hold,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            SegmentKind::Surface => "surface",
            SegmentKind::Glide => "glide",
            SegmentKind::Spiral => "spiral",
            SegmentKind::Transition => "transition",
            SegmentKind::Hold => "hold",
        }
    }
}

/// One point of the simulated track (one per controller tick).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TrackPoint {
    /// Mission time (s).
    #[cfg_attr(feature = "serde", serde(rename = "t_s"))]
    pub t: f64,
    #[cfg_attr(feature = "serde", serde(rename = "north_m"))]
    pub north: f64,
    #[cfg_attr(feature = "serde", serde(rename = "east_m"))]
    pub east: f64,
    #[cfg_attr(feature = "serde", serde(rename = "depth_m"))]
    pub depth: f64,
    /// Roll, pitch, yaw (rad).
    #[cfg_attr(feature = "serde", serde(rename = "phi_deg", serialize_with = "crate::units::serial::deg"))]
    pub phi: f64,
    #[cfg_attr(feature = "serde", serde(rename = "theta_deg", serialize_with = "crate::units::serial::deg"))]
    pub theta: f64,
    #[cfg_attr(feature = "serde", serde(rename = "psi_deg", serialize_with = "crate::units::serial::deg"))]
    pub psi: f64,
    /// Speed through the water (m/s).
    #[cfg_attr(feature = "serde", serde(rename = "speed_m_s"))]
    pub speed: f64,
    /// The acting controls (after the actuators' lag and rate limit): kg, m, rad.
    #[cfg_attr(feature = "serde", serde(rename = "m0_kg"))]
    pub m0: f64,
    #[cfg_attr(feature = "serde", serde(rename = "r_p1_m"))]
    pub r_p1: f64,
    #[cfg_attr(feature = "serde", serde(rename = "tail_deg", serialize_with = "crate::units::serial::deg"))]
    pub tail: f64,
    /// The plan segment being flown.
    pub segment: usize,
}

/// One reading of the virtual sensor: what the robot would log.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SensorSample {
    #[cfg_attr(feature = "serde", serde(rename = "t_s"))]
    pub t: f64,
    #[cfg_attr(feature = "serde", serde(rename = "north_m"))]
    pub north: f64,
    #[cfg_attr(feature = "serde", serde(rename = "east_m"))]
    pub east: f64,
    #[cfg_attr(feature = "serde", serde(rename = "depth_m"))]
    pub depth: f64,
    #[cfg_attr(feature = "serde", serde(rename = "phi_deg", serialize_with = "crate::units::serial::deg"))]
    pub phi: f64,
    #[cfg_attr(feature = "serde", serde(rename = "theta_deg", serialize_with = "crate::units::serial::deg"))]
    pub theta: f64,
    #[cfg_attr(feature = "serde", serde(rename = "psi_deg", serialize_with = "crate::units::serial::deg"))]
    pub psi: f64,
    /// The field's value there (the field's unit).
    pub reading: f64,
    /// Whether the point lay outside a gridded field's box (the reading is the nearest face's).
    pub outside: bool,
    pub segment: usize,
}

/// Samples counted in one depth bin [top, bottom) (m).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DepthBin {
    #[cfg_attr(feature = "serde", serde(rename = "top_m"))]
    pub top: f64,
    #[cfg_attr(feature = "serde", serde(rename = "bottom_m"))]
    pub bottom: f64,
    pub samples: usize,
}

/// A depth-triggered end: the tick at which the depth reading crossed the segment's target.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Trigger {
    #[cfg_attr(feature = "serde", serde(rename = "t_s"))]
    pub t: f64,
    /// The depth reading that fired it (m).
    #[cfg_attr(feature = "serde", serde(rename = "depth_m"))]
    pub depth: f64,
}

/// One segment, planned against simulated.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SegmentReport {
    pub index: usize,
    pub leg: usize,
    pub kind: SegmentKind,
    #[cfg_attr(feature = "serde", serde(rename = "planned_duration_s"))]
    pub planned_duration: f64,
    #[cfg_attr(feature = "serde", serde(rename = "start_s"))]
    pub start_time: f64,
    #[cfg_attr(feature = "serde", serde(rename = "duration_s"))]
    pub duration: f64,
    pub planned_end: Point,
    #[cfg_attr(feature = "serde", serde(rename = "planned_end_depth_m"))]
    pub planned_end_depth: f64,
    pub start: Point,
    pub end: Point,
    #[cfg_attr(feature = "serde", serde(rename = "end_depth_m"))]
    pub end_depth: f64,
    /// The deepest depth reached in the segment (m).
    #[cfg_attr(feature = "serde", serde(rename = "deepest_m"))]
    pub deepest: f64,
    /// The simulated displacement minus the planned one (m): in a current that the plan
    /// ignores, the current's drift (plus the transients' share).
    pub drift: Point,
    /// For a depth-ended glide or spiral: the tick that ended it.
    pub trigger: Option<Trigger>,
}

/// Where a surface swim ended against where it was going.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Arrival {
    pub segment: usize,
    /// The station of the mission the swim went to, when its end is one.
    pub station: Option<usize>,
    pub target: Point,
    pub reached: Point,
    /// Horizontal distance from the target when the swim ended (m).
    #[cfg_attr(feature = "serde", serde(rename = "error_m"))]
    pub error: f64,
}

/// What the actuators did over the run, for an energy model to price (mplan's).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Usage {
    /// Ballast moved by the pump, Σ|Δm0| (kg).
    #[cfg_attr(feature = "serde", serde(rename = "ballast_moved_kg"))]
    pub ballast_moved: f64,
    /// Movable-mass travel, Σ|Δr_p1| (m).
    #[cfg_attr(feature = "serde", serde(rename = "movable_mass_travel_m"))]
    pub movable_mass_travel: f64,
    /// Tail servo travel, Σ|Δδ| (rad) (surface flapping not included: that is propulsion).
    #[cfg_attr(feature = "serde", serde(rename = "tail_travel_deg", serialize_with = "crate::units::serial::deg"))]
    pub tail_travel: f64,
    /// Time each actuator was moving (s).
    #[cfg_attr(feature = "serde", serde(rename = "pump_time_s"))]
    pub pump_time: f64,
    #[cfg_attr(feature = "serde", serde(rename = "movable_mass_time_s"))]
    pub movable_mass_time: f64,
    #[cfg_attr(feature = "serde", serde(rename = "servo_time_s"))]
    pub servo_time: f64,
    /// Time swimming on the surface (s).
    #[cfg_attr(feature = "serde", serde(rename = "surface_swim_time_s"))]
    pub surface_time: f64,
    /// The mission's time (s).
    #[cfg_attr(feature = "serde", serde(rename = "total_time_s"))]
    pub total_time: f64,
}

/// An executed plan.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MissionRun {
    pub segments: Vec<SegmentReport>,
    pub arrivals: Vec<Arrival>,
    #[cfg_attr(feature = "serde", serde(rename = "planned_duration_s"))]
    pub planned_duration: f64,
    #[cfg_attr(feature = "serde", serde(rename = "duration_s"))]
    pub duration: f64,
    /// The deepest depth reached (m).
    #[cfg_attr(feature = "serde", serde(rename = "deepest_m"))]
    pub deepest: f64,
    /// The simulated end position minus the plan's (still-water) end (m).
    pub drift: Point,
    pub usage: Usage,
    pub track: Vec<TrackPoint>,
    pub samples: Vec<SensorSample>,
    /// Underwater samples per depth bin (the sensor's bin height), shallow first.
    pub bins: Vec<DepthBin>,
}

/// A point of the planned track: the plan's segment ends on its time line.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PlannedPoint {
    #[cfg_attr(feature = "serde", serde(rename = "t_s"))]
    pub t: f64,
    #[cfg_attr(feature = "serde", serde(rename = "north_m"))]
    pub north: f64,
    #[cfg_attr(feature = "serde", serde(rename = "east_m"))]
    pub east: f64,
    #[cfg_attr(feature = "serde", serde(rename = "depth_m"))]
    pub depth: f64,
    pub segment: usize,
}

/// The planned track: the first segment's start, then every segment's end, at the plan's
/// cumulative times (a spiral's helix is not drawn: its start and end only).
pub fn planned_track(plan: &Plan) -> Vec<PlannedPoint> {
    let mut out = Vec::with_capacity(plan.segments.len() + 1);
    let mut t = 0.0;
    if let Some(s) = plan.segments.first() {
        out.push(PlannedPoint { t, north: s.start.north, east: s.start.east, depth: s.start_depth, segment: 0 });
    }
    for (i, s) in plan.segments.iter().enumerate() {
        t += s.duration;
        out.push(PlannedPoint { t, north: s.end.north, east: s.end.east, depth: s.end_depth, segment: i });
    }
    out
}
