//! Scenario files for a simulation (TOML; the format is in `docs/scenario-file.md`):
//! vehicle, initial state, control schedules, integrator, stop rules and outputs, every
//! quantity with its unit.
//!
//! ```toml
//! vehicle = "miniature-glider"        # built-in name, or a path relative to this file
//! duration = "300s"
//! sample_interval = "0.1s"
//!
//! [integrator]
//! rtol = 1e-8
//! atol = 1e-10
//! max_step = "1s"
//!
//! [initial]                           # every key optional; defaults: §5.2.1 spiral start
//! position = ["0m", "0m", "0m"]
//! phi = "-10deg"
//! theta = "-10deg"
//! psi = "0deg"
//! velocity = ["0.3m/s", "0m/s", "0m/s"]  # body frame
//! vertical_rate = "0.1rad/s"          # ω_b = r·Rᵀk; or `rate = [...]` in the body frame
//!
//! [controls]                          # a constant, or [[time, value], ...] piecewise linear
//! m0 = "30g"
//! r_p1 = [["0s", "0.5cm"], ["60s", "0.5cm"], ["70s", "0.3cm"]]
//! tail = "45deg"
//!
//! [stop]
//! depth_limit = "50m"
//! surfacing = true
//!
//! [current]                           # one of velocity, profile, series, tide
//! profile = [["0m", "0.1m/s", "0m/s", "0m/s"], ["50m", "0m/s", "0m/s", "0m/s"]]
//!
//! [disturbance]
//! yaw_moment = "1e-4N*m"              # about the body 3-axis
//! random_walk = { intensity = "2e-5N*m/sqrt(s)", seed = 7 }
//!
//! [sensors]                           # the instruments of the closed loop
//! preset = "grace"                    # or "ideal" (the default)
//! seed = 7
//! attitude = { rate = "10 Hz", noise = "0.5 deg", bias = "0 deg", quantum = "0.1 deg" }
//!
//! [output]
//! csv = "run.csv"                     # relative to the working directory
//! plot = "run.svg"
//! ```
//!
//! [`parse_str`] reads the text (with the origin used in messages, a path); it touches no
//! file. Every error names the origin, the line and the field, the value and what is allowed.

use crate::files::toml_text::line_of;
use std::collections::BTreeMap;
use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

use glidefish_control::heading::{GainLaw, HeadingError, HeadingSettings, LawSign, YawRateSource};

use super::closed_loop::spec::{ControllerLaw, ControllerSpec, DEFAULT_CONTROLLER_PERIOD, MAX_CONTROLLER_PERIOD, MAX_SERVO_LAG, MIN_CONTROLLER_PERIOD};
use super::current::{Current, CurrentError, Tide};
use super::disturbance::{Disturbance, DisturbanceError, RandomWalk};
use super::schedule::{Schedule, ScheduleError};
use super::sensors::{Instrument, Parameter, Sensor, SensorError, SensorSetup, SensorSuite};
use super::{rate_about_vertical, ControlSchedule, InitialState, SimConfig};
use crate::dynamics::Controls;
use crate::units::{format_number, parse_quantity, Dimension, UnitError};
use crate::vehicle::{Control, OutOfRange, Vehicle};

// ---------------------------------------------------------------------------------------
// Limits of the values a scenario may give (each documented in docs/scenario-file.md).

/// Longest `duration`: 10⁷ s (about 116 days, longer than any glider mission).
pub const MAX_DURATION: f64 = 1e7;
/// Most output samples, `duration / sample_interval` (a CSV of 10⁸ rows is about 20 GB).
pub const MAX_SAMPLES: f64 = 1e8;
/// Smallest `rtol`: 1e-14, what f64 arithmetic can deliver (the integrator refuses less).
pub const MIN_RTOL: f64 = 1e-14;
/// Largest `rtol`: 1 (a relative error of 100% checks nothing).
pub const MAX_RTOL: f64 = 1.0;
/// Smallest `atol`: 1e-20 (below it, a state near zero is asked for less than its rounding).
pub const MIN_ATOL: f64 = 1e-20;
/// Largest `atol`: 1 (SI units of each state: beyond, a quaternion component goes unchecked).
pub const MAX_ATOL: f64 = 1.0;
/// Smallest `max_step`: 1 µs (the model's fastest motions take tenths of a second).
pub const MIN_MAX_STEP: f64 = 1e-6;
/// Largest `max_steps`: 10⁸ (minutes of computation; the default is 10⁷).
pub const MAX_MAX_STEPS: i64 = 100_000_000;

/// A scenario as read from a file; `None` where the file says nothing.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Scenario {
    /// The vehicle as written: a built-in name, or a path (relative to the scenario file).
    pub vehicle: Option<String>,
    pub controls: Option<ControlSchedule>,
    pub initial: Option<InitialState>,
    pub config: Option<SimConfig>,
    /// `[output] csv` (relative to the working directory).
    pub out: Option<PathBuf>,
    /// `[output] plot`.
    pub plot: Option<PathBuf>,
    /// `[current]`: a uniform constant current (`velocity`), a depth profile (`profile`), a
    /// time series (`series`) or a tide (`tide`), inertial frame (m/s; x north, y east,
    /// z down), see [`super::Simulator`].
    pub current: Option<Current>,
    /// `[disturbance]`: a constant yaw moment and a random walk.
    pub disturbance: Option<Disturbance>,
    /// `[sensors]`: the instruments and the seed of their noise, for the closed loop (the
    /// open-loop `simulate` does not use them); `None` if the file has no such table.
    pub sensors: Option<SensorSetup>,
    /// `[controller]`: the flight computer of a closed-loop run (`glidefish control run`);
    /// `None` if the file has no such table.
    pub controller: Option<ControllerSpec>,
    /// Where the scenario came from (a path; "" if not given), for messages.
    pub origin: String,
    /// The line (from 1) of every field the file gives, by dotted path: `vehicle`,
    /// `controls.m0`, `controls.r_p1[2]` (a schedule point), `output.csv`, ...
    pub lines: BTreeMap<String, usize>,
}

/// `origin:line` (or `line N` without an origin).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct At {
    pub origin: String,
    pub line: Option<usize>,
}

impl fmt::Display for At {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.origin.is_empty(), self.line) {
            (false, Some(l)) => write!(f, "{}:{l}", self.origin),
            (false, None) => f.write_str(&self.origin),
            (true, Some(l)) => write!(f, "line {l}"),
            (true, None) => f.write_str("scenario"),
        }
    }
}

/// Why a scenario was rejected. Every variant names the origin, the line (from 1) and the
/// field; the message gives the value and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// Not TOML, an unknown key, or a value of the wrong type. `field` is the innermost key
    /// at the error, where the text has one.
    #[error("{at}: {}{}", field.as_deref().map(|f| format!("{f}: ")).unwrap_or_default(), source.message().trim())]
    Syntax {
        at: At,
        field: Option<String>,
        #[source]
        source: Box<toml::de::Error>,
    },
    /// A quantity that does not parse or has the wrong unit.
    #[error("{at}: {field}: {source}")]
    Quantity {
        at: At,
        field: String,
        #[source]
        source: UnitError,
    },
    /// A schedule whose points are not in order.
    #[error("{at}: {field}: {source}")]
    Schedule {
        at: At,
        field: String,
        #[source]
        source: ScheduleError,
    },
    /// Two keys that exclude each other.
    #[error("{at}: {field} and {other} both given; give one")]
    Conflict { at: At, field: &'static str, other: &'static str },
    /// A value outside its range (`written` as the file gives it).
    #[error("{at}: {field} = {written}: {allowed}")]
    OutOfRange { at: At, field: &'static str, written: String, allowed: String },
    /// A schedule value outside the vehicle's actuator range.
    #[error("{at}: {field}: {source}")]
    Actuator {
        at: At,
        field: String,
        #[source]
        source: Box<OutOfRange>,
    },
    /// A current the simulator cannot take (a table out of order, too fast, ...).
    #[error("{at}: {field}: {source}")]
    Current {
        at: At,
        field: String,
        #[source]
        source: CurrentError,
    },
    /// A disturbance out of its range.
    #[error("{at}: {field}: {source}")]
    Disturbance {
        at: At,
        field: String,
        #[source]
        source: DisturbanceError,
    },
    /// An output file name whose extension names no format.
    #[error("{at}: {field} = \"{written}\": unknown extension; accepted: {allowed}")]
    Extension { at: At, field: &'static str, written: String, allowed: &'static str },
}

impl ScenarioError {
    /// Where the error is.
    pub fn at(&self) -> &At {
        match self {
            ScenarioError::Syntax { at, .. }
            | ScenarioError::Quantity { at, .. }
            | ScenarioError::Schedule { at, .. }
            | ScenarioError::Conflict { at, .. }
            | ScenarioError::OutOfRange { at, .. }
            | ScenarioError::Actuator { at, .. }
            | ScenarioError::Current { at, .. }
            | ScenarioError::Disturbance { at, .. }
            | ScenarioError::Extension { at, .. } => at,
        }
    }

    /// The line of the offending value (1-based), if known.
    pub fn line(&self) -> Option<usize> {
        self.at().line
    }

    /// The offending field (`initial.phi`, `controls.m0[1]`), if known.
    pub fn field(&self) -> Option<&str> {
        match self {
            ScenarioError::Syntax { field, .. } => field.as_deref(),
            ScenarioError::Quantity { field, .. } | ScenarioError::Schedule { field, .. } | ScenarioError::Actuator { field, .. } => Some(field),
            ScenarioError::Current { field, .. } | ScenarioError::Disturbance { field, .. } => Some(field),
            ScenarioError::Conflict { field, .. } | ScenarioError::OutOfRange { field, .. } | ScenarioError::Extension { field, .. } => Some(field),
        }
    }
}

type Text = Spanned<String>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    vehicle: Option<Text>,
    duration: Option<Text>,
    sample_interval: Option<Text>,
    integrator: Option<RawIntegrator>,
    initial: Option<RawInitial>,
    controls: Option<RawControls>,
    stop: Option<RawStop>,
    current: Option<RawCurrent>,
    disturbance: Option<RawDisturbance>,
    sensors: Option<RawSensors>,
    controller: Option<RawController>,
    output: Option<RawOutput>,
}

/// `[controller]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawController {
    kind: Text,
    period: Option<Text>,
    servo_lag: Option<Text>,
    reference: Option<Text>,
    k0: Option<Spanned<f64>>,
    k1: Option<Spanned<f64>>,
    k2: Option<Spanned<f64>>,
    k3: Option<Spanned<f64>>,
    law: Option<Text>,
    boundary_layer: Option<Text>,
    tail_limit: Option<Text>,
    sign: Option<Text>,
    filter_alpha: Option<Spanned<f64>>,
    yaw_rate: Option<Text>,
}

/// A current table: rows [key, v_north, v_east, v_down].
type RawTable = Spanned<Vec<[Text; 4]>>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSensors {
    preset: Option<Text>,
    seed: Option<Spanned<i64>>,
    attitude: Option<RawSensor>,
    rates: Option<RawSensor>,
    depth: Option<RawSensor>,
    velocity: Option<RawSensor>,
    position: Option<RawSensor>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSensor {
    fitted: Option<Spanned<bool>>,
    rate: Option<Text>,
    noise: Option<Text>,
    bias: Option<Text>,
    quantum: Option<Text>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCurrent {
    velocity: Option<[Text; 3]>,
    profile: Option<RawTable>,
    series: Option<RawTable>,
    tide: Option<Spanned<RawTide>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTide {
    mean: Option<[Text; 3]>,
    amplitude: [Text; 3],
    period: Text,
    phase: Option<Text>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDisturbance {
    yaw_moment: Option<Text>,
    random_walk: Option<Spanned<RawWalk>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWalk {
    intensity: Text,
    seed: Spanned<i64>,
}

/// A moment (N·m).
const MOMENT: Dimension = Dimension::new([1, 2, -2, 0], "moment", "N*m", &["N*m"]);
/// How a random-walk intensity's unit ends: a moment per square root of a second.
const PER_ROOT_SECOND: [&str; 4] = ["/sqrt(s)", "/√s", "/s^0.5", "/s^(1/2)"];

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawIntegrator {
    rtol: Option<Spanned<f64>>,
    atol: Option<Spanned<f64>>,
    max_step: Option<Text>,
    max_steps: Option<Spanned<i64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInitial {
    position: Option<[Text; 3]>,
    phi: Option<Text>,
    theta: Option<Text>,
    psi: Option<Text>,
    velocity: Option<[Text; 3]>,
    rate: Option<Spanned<[Text; 3]>>,
    vertical_rate: Option<Text>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum RawSchedule {
    Constant(String),
    Points(Vec<[String; 2]>),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawControls {
    m0: Option<Spanned<RawSchedule>>,
    r_p1: Option<Spanned<RawSchedule>>,
    tail: Option<Spanned<RawSchedule>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStop {
    depth_limit: Option<Text>,
    surfacing: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    csv: Option<Text>,
    plot: Option<Text>,
}

/// The keys of `[sensors.<instrument>]`, per instrument (in [`Instrument::ALL`] order):
/// rate, noise, bias, quantum, fitted.
const SENSOR_FIELDS: [[&str; 5]; 5] = [
    ["sensors.attitude.rate", "sensors.attitude.noise", "sensors.attitude.bias", "sensors.attitude.quantum", "sensors.attitude.fitted"],
    ["sensors.rates.rate", "sensors.rates.noise", "sensors.rates.bias", "sensors.rates.quantum", "sensors.rates.fitted"],
    ["sensors.depth.rate", "sensors.depth.noise", "sensors.depth.bias", "sensors.depth.quantum", "sensors.depth.fitted"],
    ["sensors.velocity.rate", "sensors.velocity.noise", "sensors.velocity.bias", "sensors.velocity.quantum", "sensors.velocity.fitted"],
    ["sensors.position.rate", "sensors.position.noise", "sensors.position.bias", "sensors.position.quantum", "sensors.position.fitted"],
];

/// The unit of an instrument's noise, bias and quantum in a file.
fn sensor_dimension(i: Instrument) -> Dimension {
    match i {
        Instrument::Attitude => Dimension::ANGLE,
        Instrument::Rates => Dimension::ANGULAR_RATE,
        Instrument::Depth | Instrument::Position => Dimension::LENGTH,
        Instrument::Velocity => Dimension::SPEED,
    }
}

/// The controls when a file names none: m0 = 30 g, r_p1 = 0.5 cm, δ = 45°.
pub fn default_controls() -> ControlSchedule {
    ControlSchedule::constant(Controls::new(0.030, 0.005, 45f64.to_radians()))
}


/// Every field of a TOML document by dotted path (`controls.r_p1[2]` for array elements),
/// with the byte range from its key (or element) to the end of its value.
fn field_spans(text: &str) -> Vec<(String, Range<usize>)> {
    fn walk(prefix: &str, v: &Spanned<DeValue<'_>>, start: usize, out: &mut Vec<(String, Range<usize>)>) {
        out.push((prefix.to_string(), start..v.span().end.max(start)));
        match v.get_ref() {
            DeValue::Table(t) => {
                for (k, v) in t.iter() {
                    walk(&format!("{prefix}.{}", k.get_ref()), v, k.span().start, out);
                }
            }
            DeValue::Array(a) => {
                for (i, e) in a.iter().enumerate() {
                    walk(&format!("{prefix}[{i}]"), e, e.span().start, out);
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    if let Ok(root) = DeTable::parse(text) {
        for (k, v) in root.get_ref().iter() {
            walk(k.get_ref(), v, k.span().start, &mut out);
        }
    }
    out
}

/// The innermost field whose text holds byte `offset` (or, failing that, whose key is on
/// the same line).
fn field_at(text: &str, spans: &[(String, Range<usize>)], offset: usize) -> Option<String> {
    let depth = |p: &str| p.matches(['.', '[']).count();
    spans
        .iter()
        .filter(|(_, r)| r.start <= offset && offset < r.end.max(r.start + 1))
        .max_by_key(|(p, _)| depth(p))
        .or_else(|| spans.iter().filter(|(_, r)| line_of(text, r.start) == line_of(text, offset)).max_by_key(|(p, _)| depth(p)))
        .map(|(p, _)| p.clone())
}

/// A string value as the file writes it, in quotes.
fn quoted(s: &Text) -> String {
    format!("\"{}\"", s.get_ref())
}

/// `true` if `path`'s extension is one of `allowed` (any case).
fn has_extension(path: &str, allowed: &[&str]) -> bool {
    Path::new(path).extension().and_then(|e| e.to_str()).is_some_and(|e| allowed.iter().any(|a| e.eq_ignore_ascii_case(a)))
}

struct Reader<'a> {
    text: &'a str,
    origin: &'a str,
    lines: BTreeMap<String, usize>,
}

impl Reader<'_> {
    fn at<T>(&self, s: &Spanned<T>) -> At {
        self.at_line(line_of(self.text, s.span().start))
    }

    fn at_line(&self, line: usize) -> At {
        At { origin: self.origin.to_string(), line: Some(line) }
    }

    fn quantity(&self, field: &str, s: &Text, dim: Dimension) -> Result<f64, ScenarioError> {
        parse_quantity(s.get_ref(), dim).map_err(|source| ScenarioError::Quantity { at: self.at(s), field: field.to_string(), source })
    }

    fn out_of_range<T>(&self, field: &'static str, s: &Spanned<T>, written: impl fmt::Display, allowed: String) -> ScenarioError {
        ScenarioError::OutOfRange { at: self.at(s), field, written: written.to_string(), allowed }
    }

    /// `[sensors]`: a preset (`ideal`, the default, or `grace`), per-instrument overrides
    /// and the seed (default 0). Every value is checked with [`Sensor::validate`].
    fn sensors(&self, raw: &RawSensors) -> Result<SensorSetup, ScenarioError> {
        let mut suite = match &raw.preset {
            None => SensorSuite::ideal(),
            Some(p) => match p.get_ref().as_str() {
                "ideal" => SensorSuite::ideal(),
                "grace" => SensorSuite::grace(),
                _ => return Err(self.out_of_range("sensors.preset", p, quoted(p), "must be one of \"ideal\" (perfect, at every controller tick), \"grace\" (the robot of §7.4: 10 Hz)".into())),
            },
        };
        let seed = match &raw.seed {
            None => 0,
            Some(n) => u64::try_from(*n.get_ref()).map_err(|_| self.out_of_range("sensors.seed", n, n.get_ref(), format!("must be a whole number from 0 to {}", i64::MAX)))?,
        };
        let groups = [&raw.attitude, &raw.rates, &raw.depth, &raw.velocity, &raw.position];
        for (k, (instrument, group)) in Instrument::ALL.into_iter().zip(groups).enumerate() {
            let Some(g) = group else { continue };
            let fields = SENSOR_FIELDS[k];
            let slot_optional = matches!(instrument, Instrument::Velocity | Instrument::Position);
            if let Some(f) = g.fitted.as_ref().filter(|f| !*f.get_ref()) {
                if !slot_optional {
                    return Err(self.out_of_range(fields[4], f, "false", format!("{instrument} is always fitted; only velocity and position may be removed")));
                }
                if g.rate.is_some() || g.noise.is_some() || g.bias.is_some() || g.quantum.is_some() {
                    return Err(self.out_of_range(fields[4], f, "false", format!("false removes the {instrument} instrument: give no rate, noise, bias or quantum with it")));
                }
                match instrument {
                    Instrument::Velocity => suite.velocity = None,
                    _ => suite.position = None,
                }
                continue;
            }
            // an override starts from the preset's sensor, or from a perfect one sampled at
            // every controller tick if the preset has none
            let mut sensor = suite.get(instrument).copied().unwrap_or(Sensor::ideal());
            if let Some(r) = &g.rate {
                sensor.rate_hz = if r.get_ref().trim() == "tick" { None } else { Some(self.quantity(fields[0], r, Dimension::FREQUENCY)?) };
            }
            let dim = sensor_dimension(instrument);
            for (text, field, slot) in [(&g.noise, fields[1], &mut sensor.noise_sd), (&g.bias, fields[2], &mut sensor.bias), (&g.quantum, fields[3], &mut sensor.quantum)] {
                if let Some(t) = text {
                    *slot = self.quantity(field, t, dim)?;
                }
            }
            if let Err(SensorError::OutOfRange { parameter, value, allowed, .. }) = sensor.validate(instrument) {
                let (field, text) = match parameter {
                    Parameter::RateHz => (fields[0], &g.rate),
                    Parameter::NoiseSd => (fields[1], &g.noise),
                    Parameter::Bias => (fields[2], &g.bias),
                    Parameter::Quantum => (fields[3], &g.quantum),
                };
                let allowed = match parameter {
                    Parameter::RateHz => format!("must be greater than 0 Hz and at most {} Hz, or \"tick\" (sampled at every controller tick)", format_number(super::sensors::MAX_RATE_HZ)),
                    _ => format!("must be {allowed}"),
                };
                // a preset's values are valid, so the offending value is the file's
                let (at, written) = match text {
                    Some(t) => (self.at(t), quoted(t)),
                    None => (self.at_line(self.lines.get(&format!("sensors.{instrument}")).copied().unwrap_or(1)), format_number(value)),
                };
                return Err(ScenarioError::OutOfRange { at, field, written, allowed });
            }
            match instrument {
                Instrument::Attitude => suite.attitude = sensor,
                Instrument::Rates => suite.rates = sensor,
                Instrument::Depth => suite.depth = sensor,
                Instrument::Velocity => suite.velocity = Some(sensor),
                Instrument::Position => suite.position = Some(sensor),
            }
        }
        Ok(SensorSetup { suite, seed })
    }

    fn schedule(&self, name: &str, raw: &Spanned<RawSchedule>, dim: Dimension) -> Result<Schedule, ScenarioError> {
        let field = format!("controls.{name}");
        let line = line_of(self.text, raw.span().start);
        let q = |f: String, s: &str, d| {
            let at = self.at_line(self.lines.get(&f).copied().unwrap_or(line));
            parse_quantity(s, d).map_err(|source| ScenarioError::Quantity { at, field: f, source })
        };
        match raw.get_ref() {
            RawSchedule::Constant(s) => Ok(Schedule::constant(q(field.clone(), s, dim)?)),
            RawSchedule::Points(pts) => {
                let mut knots = Vec::with_capacity(pts.len());
                for (i, [t, v]) in pts.iter().enumerate() {
                    let f = format!("{field}[{i}]");
                    knots.push((q(f.clone(), t, Dimension::TIME)?, q(f, v, dim)?));
                }
                Schedule::piecewise_linear(knots).map_err(|source| ScenarioError::Schedule { at: self.at_line(line), field, source })
            }
        }
    }
}

impl Reader<'_> {
    /// `[current]`: at most one of `velocity`, `profile`, `series`, `tide`.
    fn current(&self, c: &RawCurrent) -> Result<Option<Current>, ScenarioError> {
        let given: Vec<(&'static str, usize)> = [
            ("current.velocity", c.velocity.as_ref().map(|v| v[0].span().start)),
            ("current.profile", c.profile.as_ref().map(|v| v.span().start)),
            ("current.series", c.series.as_ref().map(|v| v.span().start)),
            ("current.tide", c.tide.as_ref().map(|v| v.span().start)),
        ]
        .into_iter()
        .filter_map(|(f, o)| o.map(|o| (f, o)))
        .collect();
        if given.len() > 1 {
            let (first, second) = (given[0], given[1]);
            return Err(ScenarioError::Conflict { at: self.at_line(line_of(self.text, second.1)), field: second.0, other: first.0 });
        }
        if let Some(v) = &c.velocity {
            let vc = self.velocity3("current.velocity", v)?;
            let speed = (vc[0] * vc[0] + vc[1] * vc[1] + vc[2] * vc[2]).sqrt();
            if !(speed <= super::MAX_CURRENT) {
                return Err(self.out_of_range(
                    "current.velocity",
                    &v[0],
                    format!("[{}, {}, {}]", quoted(&v[0]), quoted(&v[1]), quoted(&v[2])),
                    format!("a current of at most {} m/s (this one is {} m/s)", super::MAX_CURRENT, format_number(speed)),
                ));
            }
            return Current::uniform(vc).map(Some).map_err(|source| ScenarioError::Current { at: self.at(&v[0]), field: "current.velocity".into(), source });
        }
        for (name, table, key_dim) in [("profile", &c.profile, Dimension::LENGTH), ("series", &c.series, Dimension::TIME)] {
            let Some(table) = table else { continue };
            let field = format!("current.{name}");
            let mut rows = Vec::with_capacity(table.get_ref().len());
            for (i, row) in table.get_ref().iter().enumerate() {
                let f = format!("{field}[{i}]");
                let key = self.quantity(&f, &row[0], key_dim)?;
                let mut v = [0.0; 3];
                for j in 0..3 {
                    v[j] = self.quantity(&f, &row[1 + j], Dimension::SPEED)?;
                }
                rows.push((key, v));
            }
            let built = if name == "profile" { Current::profile(rows) } else { Current::series(rows) };
            return built.map(Some).map_err(|e| {
                let f = match &e {
                    CurrentError::NonFiniteKey { row, .. }
                    | CurrentError::NotIncreasing { row, .. }
                    | CurrentError::TooFast { row, .. }
                    | CurrentError::VerticalShear { row, .. } => format!("{field}[{row}]"),
                    _ => field.clone(),
                };
                let at = self.at_line(self.lines.get(&f).or(self.lines.get(&field)).copied().unwrap_or(line_of(self.text, table.span().start)));
                ScenarioError::Current { at, field: f, source: e }
            });
        }
        if let Some(t) = &c.tide {
            let r = t.get_ref();
            let mean = match &r.mean {
                Some(m) => self.velocity3("current.tide.mean", m)?,
                None => [0.0; 3],
            };
            let amplitude = self.velocity3("current.tide.amplitude", &r.amplitude)?;
            let period = self.quantity("current.tide.period", &r.period, Dimension::TIME)?;
            let phase = r.phase.as_ref().map(|p| self.quantity("current.tide.phase", p, Dimension::ANGLE)).transpose()?.unwrap_or(0.0);
            return Tide::new(mean, amplitude, period, phase).map(|td| Some(Current::Tidal(td))).map_err(|e| {
                let f = match &e {
                    CurrentError::Tide { field, .. } => format!("current.tide.{field}"),
                    _ => "current.tide".into(),
                };
                let at = self.at_line(self.lines.get(&f).copied().unwrap_or(line_of(self.text, t.span().start)));
                ScenarioError::Current { at, field: f, source: e }
            });
        }
        Ok(None)
    }

    fn velocity3(&self, field: &str, v: &[Text; 3]) -> Result<[f64; 3], ScenarioError> {
        let mut c = [0.0; 3];
        for i in 0..3 {
            c[i] = self.quantity(&format!("{field}[{i}]"), &v[i], Dimension::SPEED)?;
        }
        Ok(c)
    }

    /// `[disturbance]`: `yaw_moment` (N·m) and `random_walk = { intensity, seed }`.
    /// `[controller]`: the kind (`heading`, or `none` for the schedule alone), the period
    /// and servo lag, and the heading autopilot's settings, each checked by
    /// [`HeadingSettings::validate`] and reported at its own line.
    fn controller(&self, c: &RawController) -> Result<ControllerSpec, ScenarioError> {
        let choice = |field: &'static str, t: &Text, allowed: &[&'static str]| -> Result<&'static str, ScenarioError> {
            let w = t.get_ref().trim();
            allowed.iter().copied().find(|a| *a == w).ok_or_else(|| self.out_of_range(field, t, quoted(t), format!("one of {}", allowed.iter().map(|a| format!("\"{a}\"")).collect::<Vec<_>>().join(", "))))
        };
        let kind = choice("controller.kind", &c.kind, &["heading", "none"])?;
        let period = match &c.period {
            None => DEFAULT_CONTROLLER_PERIOD,
            Some(t) => {
                let p = self.quantity("controller.period", t, Dimension::TIME)?;
                if !(p >= MIN_CONTROLLER_PERIOD && p <= MAX_CONTROLLER_PERIOD) {
                    return Err(self.out_of_range("controller.period", t, quoted(t), format!("from {MIN_CONTROLLER_PERIOD} s to {MAX_CONTROLLER_PERIOD} s")));
                }
                p
            }
        };
        let servo_lag = match &c.servo_lag {
            None => None,
            Some(t) => {
                let l = self.quantity("controller.servo_lag", t, Dimension::TIME)?;
                if !(0.0..=MAX_SERVO_LAG).contains(&l) {
                    return Err(self.out_of_range("controller.servo_lag", t, quoted(t), format!("from 0 s to {MAX_SERVO_LAG} s")));
                }
                Some(l)
            }
        };
        let mut h = HeadingSettings::default();
        // where each setting was written, for the validation message
        let mut at: Vec<(&'static str, &'static str, At, String)> = Vec::new();
        let mut num = |field: &'static str, key: &'static str, v: &Option<Spanned<f64>>, slot: &mut f64| {
            if let Some(v) = v {
                *slot = *v.get_ref();
                at.push((field, key, self.at(v), v.get_ref().to_string()));
            }
        };
        num("k0", "controller.k0", &c.k0, &mut h.k0);
        num("k1", "controller.k1", &c.k1, &mut h.k1);
        num("k2", "controller.k2", &c.k2, &mut h.k2);
        num("k3", "controller.k3", &c.k3, &mut h.k3);
        num("alpha", "controller.filter_alpha", &c.filter_alpha, &mut h.alpha);
        let mut q = |field: &'static str, key: &'static str, t: &Option<Text>, dim: Dimension, slot: &mut f64| -> Result<(), ScenarioError> {
            if let Some(t) = t {
                *slot = self.quantity(key, t, dim)?;
                at.push((field, key, self.at(t), quoted(t)));
            }
            Ok(())
        };
        q("reference", "controller.reference", &c.reference, Dimension::ANGLE, &mut h.reference)?;
        q("epsilon", "controller.boundary_layer", &c.boundary_layer, Dimension::ANGULAR_RATE, &mut h.epsilon)?;
        q("tail_limit", "controller.tail_limit", &c.tail_limit, Dimension::ANGLE, &mut h.tail_limit)?;
        if let Some(t) = &c.law {
            h.gain = match choice("controller.law", t, &["yaw-only", "full-state"])? {
                "yaw-only" => GainLaw::YawOnly,
                // the equilibrium x_e is the run's steady glide, found when the run starts
                _ => GainLaw::FullState { equilibrium: [0.0; 9] },
            };
        }
        if let Some(t) = &c.sign {
            h.sign = if choice("controller.sign", t, &["printed", "opposite"])? == "printed" { LawSign::Printed } else { LawSign::Opposite };
        }
        if let Some(t) = &c.yaw_rate {
            h.yaw_rate = if choice("controller.yaw_rate", t, &["gyro", "difference"])? == "gyro" { YawRateSource::Gyro } else { YawRateSource::FilteredDifference };
        }
        if let Err(e) = h.validate() {
            let (field, value, allowed) = match &e {
                HeadingError::InvalidSetting { field, value, allowed } => (*field, *value, allowed.to_string()),
                other => ("alpha", h.alpha, other.to_string()),
            };
            let (key, place, written) = at
                .iter()
                .find(|(f, ..)| *f == field)
                .map(|(_, k, a, w)| (*k, a.clone(), w.clone()))
                .unwrap_or(("controller", At { origin: self.origin.to_string(), line: None }, value.to_string()));
            return Err(ScenarioError::OutOfRange { at: place, field: key, written, allowed });
        }
        let law = if kind == "heading" { ControllerLaw::Heading(h) } else { ControllerLaw::None };
        Ok(ControllerSpec { period, servo_lag, law })
    }

    fn disturbance(&self, d: &RawDisturbance) -> Result<Disturbance, ScenarioError> {
        let err = |field: &str, s: &Text, source: DisturbanceError| ScenarioError::Disturbance { at: self.at(s), field: field.to_string(), source };
        let yaw = match &d.yaw_moment {
            Some(s) => {
                let m = self.quantity("disturbance.yaw_moment", s, MOMENT)?;
                Disturbance::new(m, None).map_err(|e| err("disturbance.yaw_moment", s, e))?;
                m
            }
            None => 0.0,
        };
        let walk = match &d.random_walk {
            None => None,
            Some(w) => {
                let w = w.get_ref();
                let field = "disturbance.random_walk.intensity";
                let text = w.intensity.get_ref().trim();
                let Some(moment) = PER_ROOT_SECOND.iter().find_map(|suffix| text.strip_suffix(suffix)) else {
                    return Err(self.out_of_range(field, &w.intensity, quoted(&w.intensity), "give a moment per square root of a second, e.g. \"2e-5N*m/sqrt(s)\"".into()));
                };
                let sigma = parse_quantity(moment, MOMENT).map_err(|source| ScenarioError::Quantity { at: self.at(&w.intensity), field: field.into(), source })?;
                let seed = *w.seed.get_ref();
                if seed < 0 {
                    return Err(self.out_of_range("disturbance.random_walk.seed", &w.seed, seed, format!("must lie in [0, {}]", i64::MAX)));
                }
                let walk = RandomWalk { intensity: sigma, seed: seed as u64 };
                Disturbance::new(0.0, Some(walk)).map_err(|e| err(field, &w.intensity, e))?;
                Some(walk)
            }
        };
        // both parts were checked above
        Ok(Disturbance { yaw_moment: yaw, random_walk: walk })
    }
}

/// The `[current]` table of another file in `text` (the mission file, `mission::file`): the
/// keys, checks and messages of a scenario's `[current]`, lines counted in `text`; every other
/// key of `text` is ignored here. `None` when `text` has no `[current]`.
pub(crate) fn parse_current(text: &str, origin: &str) -> Result<Option<Current>, ScenarioError> {
    #[derive(Deserialize)]
    struct OnlyCurrent {
        current: Option<RawCurrent>,
    }
    let raw: OnlyCurrent = toml::from_str(text).map_err(|source| ScenarioError::Syntax {
        at: At { origin: origin.to_string(), line: source.span().map(|s| line_of(text, s.start)) },
        field: Some("current".into()),
        source: Box::new(source),
    })?;
    let rd = Reader { text, origin, lines: BTreeMap::new() };
    Ok(raw.current.as_ref().map(|c| rd.current(c)).transpose()?.flatten())
}

/// Parse scenario text; `origin` (a path, or "" for none) names it in messages. Touches no
/// file: a vehicle path stays as written. Every value is checked against its limit (see the
/// constants of this module); schedules against a vehicle's actuators with
/// [`Scenario::check_control`] once the vehicle is known.
pub fn parse_str(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
    let spans = field_spans(text);
    let raw: RawScenario = toml::from_str(text).map_err(|source| {
        let offset = source.span().map(|s| s.start);
        ScenarioError::Syntax {
            at: At { origin: origin.to_string(), line: offset.map(|o| line_of(text, o)) },
            field: offset.and_then(|o| field_at(text, &spans, o)),
            source: Box::new(source),
        }
    })?;
    let lines: BTreeMap<String, usize> = spans.iter().map(|(p, r)| (p.clone(), line_of(text, r.start))).collect();
    let rd = Reader { text, origin, lines };

    let controls = match &raw.controls {
        None => None,
        Some(c) => {
            let d = default_controls();
            Some(ControlSchedule {
                m0: c.m0.as_ref().map(|r| rd.schedule("m0", r, Dimension::MASS)).transpose()?.unwrap_or(d.m0),
                r_p1: c.r_p1.as_ref().map(|r| rd.schedule("r_p1", r, Dimension::LENGTH)).transpose()?.unwrap_or(d.r_p1),
                tail: c.tail.as_ref().map(|r| rd.schedule("tail", r, Dimension::ANGLE)).transpose()?.unwrap_or(d.tail),
            })
        }
    };

    let initial = match &raw.initial {
        None => None,
        Some(r) => {
            let mut init = InitialState::dissertation_spiral_start();
            let vr = init.vertical_rate();
            if let Some(p) = &r.position {
                for i in 0..3 {
                    init.position[i] = rd.quantity(&format!("initial.position[{i}]"), &p[i], Dimension::LENGTH)?;
                }
            }
            if let Some(s) = &r.phi {
                init.phi = rd.quantity("initial.phi", s, Dimension::ANGLE)?;
            }
            if let Some(s) = &r.theta {
                init.theta = rd.quantity("initial.theta", s, Dimension::ANGLE)?;
            }
            if let Some(s) = &r.psi {
                init.psi = rd.quantity("initial.psi", s, Dimension::ANGLE)?;
            }
            if let Some(v) = &r.velocity {
                for i in 0..3 {
                    init.velocity[i] = rd.quantity(&format!("initial.velocity[{i}]"), &v[i], Dimension::SPEED)?;
                }
            }
            match (&r.rate, &r.vertical_rate) {
                (Some(_), Some(s)) => return Err(ScenarioError::Conflict { at: rd.at(s), field: "initial.vertical_rate", other: "initial.rate" }),
                (Some(w), None) => {
                    for i in 0..3 {
                        init.rate[i] = rd.quantity(&format!("initial.rate[{i}]"), &w.get_ref()[i], Dimension::ANGULAR_RATE)?;
                    }
                }
                (None, Some(s)) => init.rate = rate_about_vertical(init.phi, init.theta, rd.quantity("initial.vertical_rate", s, Dimension::ANGULAR_RATE)?),
                (None, None) => init.rate = rate_about_vertical(init.phi, init.theta, vr),
            }
            Some(init)
        }
    };

    let mut cfg = SimConfig::default();
    let mut any_cfg = false;
    if let Some(s) = &raw.duration {
        cfg.duration = rd.quantity("duration", s, Dimension::TIME)?;
        if !(cfg.duration > 0.0 && cfg.duration <= MAX_DURATION) {
            return Err(rd.out_of_range("duration", s, quoted(s), format!("must be greater than 0 s and at most {} s", format_number(MAX_DURATION))));
        }
        any_cfg = true;
    }
    if let Some(s) = &raw.sample_interval {
        cfg.sample_interval = rd.quantity("sample_interval", s, Dimension::TIME)?;
        if !(cfg.sample_interval > 0.0) {
            return Err(rd.out_of_range("sample_interval", s, quoted(s), "must be greater than 0 s".into()));
        }
        any_cfg = true;
    }
    if cfg.duration / cfg.sample_interval > MAX_SAMPLES {
        let (field, s) = match (&raw.sample_interval, &raw.duration) {
            (Some(s), _) => ("sample_interval", s),
            (None, Some(s)) => ("duration", s),
            (None, None) => unreachable!("the defaults give 1200 samples"),
        };
        return Err(rd.out_of_range(
            field,
            s,
            quoted(s),
            format!(
                "{} s every {} s is {} samples; at most {} (raise sample_interval or shorten duration)",
                format_number(cfg.duration),
                format_number(cfg.sample_interval),
                format_number((cfg.duration / cfg.sample_interval).floor()),
                format_number(MAX_SAMPLES)
            ),
        ));
    }
    if let Some(i) = &raw.integrator {
        any_cfg = true;
        let limits = [("integrator.rtol", &i.rtol, MIN_RTOL, MAX_RTOL), ("integrator.atol", &i.atol, MIN_ATOL, MAX_ATOL)];
        for (field, v, min, max) in limits {
            if let Some(v) = v {
                let x = *v.get_ref();
                if !(x >= min && x <= max) {
                    let written = text.get(v.span()).unwrap_or("").trim().to_string();
                    return Err(rd.out_of_range(field, v, written, format!("must lie in [{min:e}, {max}]")));
                }
            }
        }
        if let Some(v) = &i.rtol {
            cfg.integrator.rtol = *v.get_ref();
        }
        if let Some(v) = &i.atol {
            cfg.integrator.atol = *v.get_ref();
        }
        if let Some(n) = &i.max_steps {
            if !(1..=MAX_MAX_STEPS).contains(n.get_ref()) {
                return Err(rd.out_of_range("integrator.max_steps", n, n.get_ref(), format!("must lie in [1, {MAX_MAX_STEPS}]")));
            }
            cfg.integrator.max_steps = *n.get_ref() as u64;
        }
        if let Some(s) = &i.max_step {
            let h = rd.quantity("integrator.max_step", s, Dimension::TIME)?;
            if !(h >= MIN_MAX_STEP) {
                return Err(rd.out_of_range("integrator.max_step", s, quoted(s), format!("must be at least {} s (leave max_step out for no limit)", format_number(MIN_MAX_STEP))));
            }
            let needed = (cfg.duration / h).ceil();
            if needed > cfg.integrator.max_steps as f64 {
                return Err(rd.out_of_range(
                    "integrator.max_step",
                    s,
                    quoted(s),
                    format!(
                        "{} s in steps of at most {} s needs {} steps, more than max_steps = {}; raise max_step or max_steps",
                        format_number(cfg.duration),
                        format_number(h),
                        format_number(needed),
                        cfg.integrator.max_steps
                    ),
                ));
            }
            cfg.integrator.h_max = h;
        }
    }
    if let Some(st) = &raw.stop {
        any_cfg = true;
        if let Some(s) = &st.depth_limit {
            let zl = rd.quantity("stop.depth_limit", s, Dimension::LENGTH)?;
            // the rule fires when the depth crosses the limit going down: a limit at or
            // above the starting depth would never fire, and is refused rather than ignored
            let z0 = initial.as_ref().map_or(0.0, |i| i.position[2]);
            if !(zl > z0) {
                return Err(rd.out_of_range(
                    "stop.depth_limit",
                    s,
                    quoted(s),
                    format!("must be deeper than the starting depth {} m (depth is positive down; the rule stops the run when the vehicle descends through it)", format_number(z0)),
                ));
            }
            cfg.stop.depth_limit = Some(zl);
        }
        cfg.stop.surfacing = st.surfacing.unwrap_or(false);
    }
    let current = raw.current.as_ref().map(|c| rd.current(c)).transpose()?.flatten();
    let disturbance = raw.disturbance.as_ref().map(|d| rd.disturbance(d)).transpose()?;
    let sensors = raw.sensors.as_ref().map(|r| rd.sensors(r)).transpose()?;
    let controller = raw.controller.as_ref().map(|c| rd.controller(c)).transpose()?;
    let output = |field: &'static str, s: &Option<Text>, allowed: &[&str], list: &'static str| -> Result<Option<PathBuf>, ScenarioError> {
        match s {
            None => Ok(None),
            Some(s) if s.get_ref() == "-" && field == "output.csv" => Ok(Some(PathBuf::from("-"))),
            Some(s) if has_extension(s.get_ref(), allowed) => Ok(Some(PathBuf::from(s.get_ref()))),
            Some(s) => Err(ScenarioError::Extension { at: rd.at(s), field, written: s.get_ref().clone(), allowed: list }),
        }
    };
    let (out, plot) = match &raw.output {
        None => (None, None),
        Some(o) => (
            output("output.csv", &o.csv, &["csv", "parquet"], ".csv, .parquet (or \"-\" for standard output)")?,
            output("output.plot", &o.plot, &["svg", "png", "pdf"], ".svg, .png, .pdf")?,
        ),
    };
    if let Some(v) = &raw.vehicle {
        if v.get_ref().trim().is_empty() {
            return Err(rd.out_of_range("vehicle", v, "\"\"", "give a built-in vehicle name or a vehicle file path".into()));
        }
    }
    Ok(Scenario {
        vehicle: raw.vehicle.map(|v| v.into_inner()),
        controls,
        initial,
        config: any_cfg.then_some(cfg),
        out,
        plot,
        current,
        disturbance,
        sensors,
        controller,
        origin: origin.to_string(),
        lines: rd.lines,
    })
}

/// [`parse_str`] with no origin: messages say `line N` instead of `path:N`.
pub fn parse(text: &str) -> Result<Scenario, ScenarioError> {
    parse_str(text, "")
}

impl Scenario {
    /// Where the field at `path` is (the line is `None` if the file does not give it).
    pub fn at(&self, path: &str) -> At {
        At { origin: self.origin.clone(), line: self.lines.get(path).copied() }
    }

    /// Check the file's schedule of control `c` (if the file gives one) against the actuator
    /// range of `vehicle`: commands outside it are bad input, never silently clamped. The
    /// error names the schedule point (`controls.m0[2]`) and its line.
    pub fn check_control(&self, vehicle: &Vehicle, c: Control) -> Result<(), ScenarioError> {
        let key = match c {
            Control::M0 => "m0",
            Control::RP1 => "r_p1",
            Control::Tail => "tail",
        };
        let field = format!("controls.{key}");
        let Some(sched) = self.controls.as_ref().filter(|_| self.lines.contains_key(&field)) else {
            return Ok(());
        };
        let s = match c {
            Control::M0 => &sched.m0,
            Control::RP1 => &sched.r_p1,
            Control::Tail => &sched.tail,
        };
        let points = self.lines.contains_key(&format!("{field}[0]"));
        for (i, &(_, u)) in s.knots().iter().enumerate() {
            if let Err(source) = vehicle.check_control(c, u) {
                let f = if points { format!("{field}[{i}]") } else { field.clone() };
                let at = At { origin: self.origin.clone(), line: self.lines.get(&f).or(self.lines.get(&field)).copied() };
                return Err(ScenarioError::Actuator { at, field: f, source: Box::new(source) });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_quantity_names_its_line_and_field() {
        let e = parse("duration = \"60s\"\n\n[initial]\nphi = \"-10deg\"\ntheta = \"5m\"\n").unwrap_err();
        assert_eq!((e.line(), e.field()), (Some(5), Some("initial.theta")), "{e}");
        assert!(matches!(e, ScenarioError::Quantity { source: UnitError::WrongUnit { .. }, .. }), "{e:?}");
        assert!(e.to_string().starts_with("line 5: initial.theta: "), "{e}");
    }

    #[test]
    fn an_unknown_key_is_a_syntax_error_with_its_line() {
        let e = parse("vehicle = \"miniature-glider\"\ndurashun = \"5s\"\n").unwrap_err();
        assert_eq!(e.line(), Some(2), "{e}");
        assert!(e.to_string().contains("durashun"), "{e}");
    }

    #[test]
    fn schedules_and_defaults() {
        let s = parse("[controls]\nr_p1 = [[\"0s\", \"0.5cm\"], [\"10s\", \"0.3cm\"]]\n").unwrap();
        let c = s.controls.unwrap();
        assert_eq!(c.m0, default_controls().m0);
        assert!((c.r_p1.at(5.0) - 0.004).abs() < 1e-15);
        assert!(s.initial.is_none() && s.config.is_none() && s.vehicle.is_none());
        let e = parse("[controls]\n\ntail = [[\"10s\", \"10deg\"], [\"5s\", \"20deg\"]]").unwrap_err();
        assert_eq!((e.line(), e.field()), (Some(3), Some("controls.tail")), "{e}");
    }

    #[test]
    fn rate_and_vertical_rate_exclude_each_other() {
        let e = parse("[initial]\nrate = [\"0rad/s\",\"0rad/s\",\"0rad/s\"]\nvertical_rate = \"0.1rad/s\"").unwrap_err();
        assert!(matches!(e, ScenarioError::Conflict { .. }) && e.line() == Some(3), "{e:?}");
        let s = parse("[initial]\ntheta = \"-20deg\"\nvertical_rate = \"0.2rad/s\"").unwrap().initial.unwrap();
        assert!((s.vertical_rate() - 0.2).abs() < 1e-15);
    }
}
