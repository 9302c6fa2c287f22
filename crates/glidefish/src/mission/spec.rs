//! The mission and the plan, as data: what a mission file states (after parsing, geodesy and
//! unit conversion) and what the planner makes of it.
//!
//! **Frame.** Positions are in the mission's local frame, the simulator's: x north, y east,
//! z down (m), from the mission's origin on the surface. A mission file may give its origin
//! and stations as WGS84 latitude/longitude; the file reader converts them (the `geodesy`
//! module), so nothing past the reader sees angles.
//!
//! **Units.** SI throughout: m, s, kg, rad, J, W.

use crate::dynamics::Controls;
use crate::sim::current::Current;

/// A horizontal position in the mission's local frame (m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Point {
    /// North of the origin (m).
    pub north: f64,
    /// East of the origin (m).
    pub east: f64,
}

impl Point {
    pub fn new(north: f64, east: f64) -> Self {
        Point { north, east }
    }
    /// Horizontal distance to `other` (m).
    pub fn distance(&self, other: &Point) -> f64 {
        (other.north - self.north).hypot(other.east - self.east)
    }
    /// The heading from `self` to `other` (rad, clockwise from north: the model's yaw ψ).
    pub fn bearing_to(&self, other: &Point) -> f64 {
        (other.east - self.east).atan2(other.north - self.north)
    }
}

/// WGS84 latitude and longitude (rad), as a file gives them.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct GeoPoint {
    /// Latitude (rad), −π/2..π/2.
    pub lat: f64,
    /// Longitude (rad), −π..π.
    pub lon: f64,
}

/// A sampling station.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Station {
    /// Its name in the file ("A").
    pub name: String,
    pub position: Point,
    /// Where the file gave latitude/longitude, those.
    pub geo: Option<GeoPoint>,
    /// The depths to sample (m, positive down), shallow first.
    pub sampling_depths: Vec<f64>,
    /// The water depth at the station (m): no motion may go below it (less a clearance the
    /// planner states).
    pub water_depth: f64,
}

/// How a glide is chosen: by its controls, by its path (the inverse glide), or by the planner.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum GlideChoice {
    /// The controls of the dive (m0 > 0, r_p1, tail 0); the climb uses the mirror
    /// (−m0, −r_p1) unless the planner says otherwise.
    Controls { m0: f64, r_p1: f64 },
    /// The glide path: glide angle (rad, magnitude, below the horizontal for the dive) and
    /// speed (m/s), solved for the controls by the inverse glide.
    Path { glide_angle: f64, speed: f64 },
    /// The planner chooses (for example by energy per sample).
    Auto,
}

/// How a spiral is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum SpiralChoice {
    /// The controls m0, r_p1, tail (kg, m, rad).
    Controls(Controls),
    /// The path: curvature κ (1/m), torsion τ (1/m), speed V (m/s), by the inverse spiral
    /// (eq 8.37).
    Path { curvature: f64, torsion: f64, speed: f64 },
    Auto,
}

/// Where a leg goes: a station of the mission (by index into [`Mission::stations`]) or a
/// point.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum Target {
    Station(usize),
    Point(Point),
}

/// One leg of a mission, as a file writes it or the planner produces it.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum Leg {
    /// Swim on the surface (tail-fin propulsion) to a target; speed (m/s) or the vehicle's
    /// surface speed.
    Swim { to: Target, speed: Option<f64> },
    /// A glide yo: dive to `dive_to`, climb to `climb_to` (m, positive down), `cycles` times,
    /// heading towards `towards` (or holding the current heading if `None`).
    Yo { towards: Option<Target>, dive_to: f64, climb_to: f64, cycles: u32, glide: GlideChoice },
    /// A spiral at a station (or where the vehicle is) down to `down_to`, then up to `up_to`.
    Spiral { at: Option<Target>, down_to: f64, up_to: f64, spiral: SpiralChoice },
    /// Drift (nothing moves but the current) or hold at the surface for `duration` (s).
    Hold { duration: f64 },
}

/// The limits a plan must respect.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Limits {
    /// Usable battery energy (J).
    pub battery_energy: f64,
    /// Deepest allowed depth (m).
    pub max_depth: f64,
    /// Longest allowed mission time (s).
    pub max_time: f64,
}

/// The virtual sensor: its sample rate and the depth bins samples are counted in.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SensorSpec {
    /// Samples per second (Hz).
    pub rate: f64,
    /// Height of a depth bin (m).
    pub depth_bin: f64,
}

/// The sampling resolution of a coverage plan: the spacing of stations (horizontal) and of
/// sampling depths (vertical), m.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Resolution {
    pub horizontal: f64,
    pub vertical: f64,
}

/// A mission, parsed and in local SI coordinates.
#[derive(Debug, Clone)]
pub struct Mission {
    pub name: String,
    /// The vehicle's name or file, as the mission file gave it.
    pub vehicle: String,
    /// The origin of the local frame, if the file gave one as latitude/longitude.
    pub origin: Option<GeoPoint>,
    /// Where the vehicle starts, on the surface.
    pub start: Point,
    pub stations: Vec<Station>,
    pub current: Current,
    pub limits: Limits,
    pub sensor: SensorSpec,
    pub legs: Vec<Leg>,
    /// The lake or river polygon of the coverage mode (vertices in the local frame, in file
    /// order, not closed: the last vertex joins the first), if the file gave an `[area]`.
    pub area: Option<Vec<Point>>,
    /// The coverage resolution, given with the `[area]`.
    pub resolution: Option<Resolution>,
    /// The water depth over the `[area]` (m), given with it: coverage stations are sampled
    /// down to it (less the planner's clearance).
    pub area_water_depth: Option<f64>,
}

/// What one segment of a plan does: a steady (or transitional) motion between two
/// instants, with the controls that hold it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum Motion {
    /// Surface swim at `speed` on `heading` (rad from north).
    Surface { speed: f64, heading: f64 },
    /// A steady glide at `controls` (tail 0) on `heading`, from depth `from` to depth `to`
    /// (down when `to > from`).
    Glide { controls: Controls, heading: f64, from: f64, to: f64 },
    /// A steady spiral at `controls` from depth `from` to depth `to`.
    Spiral { controls: Controls, from: f64, to: f64 },
    /// The actuators move from one set of controls to the next (the pump, the movable mass):
    /// the vehicle coasts while they do.
    Transition { from: Controls, to: Controls },
    /// Drift at the surface, actuators still.
    Hold,
}

/// The energy of a segment by consumer (J).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct EnergyUse {
    /// Ballast pump.
    pub pump: f64,
    /// Movable-mass actuator.
    pub movable_mass: f64,
    /// Tail servo.
    pub servo: f64,
    /// Hotel load (electronics, sensors) over the segment's time.
    pub hotel: f64,
    /// Surface propulsion.
    pub propulsion: f64,
}

impl EnergyUse {
    pub fn total(&self) -> f64 {
        self.pump + self.movable_mass + self.servo + self.hotel + self.propulsion
    }
}

/// One segment of a plan, with what the planner predicts of it.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Segment {
    /// Index of the mission leg this segment belongs to.
    pub leg: usize,
    pub motion: Motion,
    /// Where the segment starts and is predicted to end (horizontal, m; depth z, m).
    pub start: Point,
    pub start_depth: f64,
    pub end: Point,
    pub end_depth: f64,
    /// Predicted duration (s).
    pub duration: f64,
    pub energy: EnergyUse,
}

/// A plan: the segments in order, with totals.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Plan {
    pub segments: Vec<Segment>,
    /// Total time (s), horizontal travel (m) and energy (J).
    pub duration: f64,
    pub travel: f64,
    pub energy: EnergyUse,
}
