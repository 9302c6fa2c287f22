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
//! [output]
//! csv = "run.csv"                     # relative to the working directory
//! plot = "run.svg"
//! ```
//!
//! [`parse`] reads the text; it touches no file. Errors name the line and the field.

use std::path::PathBuf;

use serde::Deserialize;
use toml::Spanned;

use super::schedule::{Schedule, ScheduleError};
use super::{rate_about_vertical, ControlSchedule, InitialState, SimConfig};
use crate::dynamics::Controls;
use crate::units::{parse_quantity, Dimension, UnitError};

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
}

/// Why a scenario text was rejected. Lines count from 1.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// Not TOML, an unknown key, or a value of the wrong type.
    #[error("{source}")]
    Syntax {
        line: Option<usize>,
        #[source]
        source: toml::de::Error,
    },
    /// A quantity that does not parse or has the wrong unit.
    #[error("line {line}: {field}: {source}")]
    Quantity {
        line: usize,
        field: String,
        #[source]
        source: UnitError,
    },
    /// A schedule whose points are not in order.
    #[error("line {line}: {field}: {source}")]
    Schedule {
        line: usize,
        field: String,
        #[source]
        source: ScheduleError,
    },
    /// Two keys that exclude each other.
    #[error("line {line}: {field} and {other} both given; give one")]
    Conflict { line: usize, field: &'static str, other: &'static str },
    /// A number outside its range.
    #[error("line {line}: {field} = {value}: {allowed}")]
    OutOfRange { line: usize, field: &'static str, value: f64, allowed: &'static str },
}

impl ScenarioError {
    /// The line of the offending value (1-based), if known.
    pub fn line(&self) -> Option<usize> {
        match self {
            ScenarioError::Syntax { line, .. } => *line,
            ScenarioError::Quantity { line, .. } | ScenarioError::Schedule { line, .. } | ScenarioError::Conflict { line, .. } | ScenarioError::OutOfRange { line, .. } => Some(*line),
        }
    }

    /// The offending field (`initial.phi`, `controls.m0[1]`), if known.
    pub fn field(&self) -> Option<&str> {
        match self {
            ScenarioError::Syntax { .. } => None,
            ScenarioError::Quantity { field, .. } | ScenarioError::Schedule { field, .. } => Some(field),
            ScenarioError::Conflict { field, .. } | ScenarioError::OutOfRange { field, .. } => Some(field),
        }
    }
}

type Text = Spanned<String>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    vehicle: Option<String>,
    duration: Option<Text>,
    sample_interval: Option<Text>,
    integrator: Option<RawIntegrator>,
    initial: Option<RawInitial>,
    controls: Option<RawControls>,
    stop: Option<RawStop>,
    output: Option<RawOutput>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawIntegrator {
    rtol: Option<Spanned<f64>>,
    atol: Option<Spanned<f64>>,
    max_step: Option<Text>,
    max_steps: Option<u64>,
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
    csv: Option<PathBuf>,
    plot: Option<PathBuf>,
}

/// The controls when a file names none: m0 = 30 g, r_p1 = 0.5 cm, δ = 45°.
pub fn default_controls() -> ControlSchedule {
    ControlSchedule::constant(Controls::new(0.030, 0.005, 45f64.to_radians()))
}

/// Line (from 1) of byte `offset` of `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

struct Reader<'a> {
    text: &'a str,
}

impl Reader<'_> {
    fn line<T>(&self, s: &Spanned<T>) -> usize {
        line_of(self.text, s.span().start)
    }

    fn quantity(&self, field: &str, s: &Text, dim: Dimension) -> Result<f64, ScenarioError> {
        parse_quantity(s.get_ref(), dim).map_err(|source| ScenarioError::Quantity { line: self.line(s), field: field.to_string(), source })
    }

    fn schedule(&self, name: &str, raw: &Spanned<RawSchedule>, dim: Dimension) -> Result<Schedule, ScenarioError> {
        let field = format!("controls.{name}");
        let line = self.line(raw);
        let q = |f: String, s: &str, d| parse_quantity(s, d).map_err(|source| ScenarioError::Quantity { line, field: f, source });
        match raw.get_ref() {
            RawSchedule::Constant(s) => Ok(Schedule::constant(q(field.clone(), s, dim)?)),
            RawSchedule::Points(pts) => {
                let mut knots = Vec::with_capacity(pts.len());
                for (i, [t, v]) in pts.iter().enumerate() {
                    let f = format!("{field}[{i}]");
                    knots.push((q(f.clone(), t, Dimension::TIME)?, q(f, v, dim)?));
                }
                Schedule::piecewise_linear(knots).map_err(|source| ScenarioError::Schedule { line, field, source })
            }
        }
    }
}

/// Parse scenario text.
pub fn parse(text: &str) -> Result<Scenario, ScenarioError> {
    let raw: RawScenario = toml::from_str(text).map_err(|source| ScenarioError::Syntax { line: source.span().map(|s| line_of(text, s.start)), source })?;
    let rd = Reader { text };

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
                (Some(_), Some(s)) => return Err(ScenarioError::Conflict { line: rd.line(s), field: "initial.vertical_rate", other: "initial.rate" }),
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
        any_cfg = true;
    }
    if let Some(s) = &raw.sample_interval {
        cfg.sample_interval = rd.quantity("sample_interval", s, Dimension::TIME)?;
        any_cfg = true;
    }
    if let Some(i) = &raw.integrator {
        any_cfg = true;
        for (field, v) in [("integrator.rtol", &i.rtol), ("integrator.atol", &i.atol)] {
            if let Some(v) = v {
                if !(*v.get_ref() > 0.0 && v.get_ref().is_finite()) {
                    return Err(ScenarioError::OutOfRange { line: rd.line(v), field, value: *v.get_ref(), allowed: "must be positive and finite" });
                }
            }
        }
        if let Some(v) = &i.rtol {
            cfg.integrator.rtol = *v.get_ref();
        }
        if let Some(v) = &i.atol {
            cfg.integrator.atol = *v.get_ref();
        }
        if let Some(s) = &i.max_step {
            cfg.integrator.h_max = rd.quantity("integrator.max_step", s, Dimension::TIME)?;
        }
        if let Some(n) = i.max_steps {
            cfg.integrator.max_steps = n;
        }
    }
    if let Some(st) = &raw.stop {
        any_cfg = true;
        if let Some(s) = &st.depth_limit {
            cfg.stop.depth_limit = Some(rd.quantity("stop.depth_limit", s, Dimension::LENGTH)?);
        }
        cfg.stop.surfacing = st.surfacing.unwrap_or(false);
    }
    Ok(Scenario {
        vehicle: raw.vehicle,
        controls,
        initial,
        config: any_cfg.then_some(cfg),
        out: raw.output.as_ref().and_then(|o| o.csv.clone()),
        plot: raw.output.as_ref().and_then(|o| o.plot.clone()),
    })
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
        assert!(matches!(e, ScenarioError::Conflict { line: 3, .. }), "{e:?}");
        let s = parse("[initial]\ntheta = \"-20deg\"\nvertical_rate = \"0.2rad/s\"").unwrap().initial.unwrap();
        assert!((s.vertical_rate() - 0.2).abs() < 1e-15);
    }
}
