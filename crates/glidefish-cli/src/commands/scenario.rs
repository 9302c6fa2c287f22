//! Scenario files for `glidefish simulate` (TOML). Format: docs/scenario-file.md.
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

use std::path::{Path, PathBuf};

use glidefish::sim::{ControlSchedule, InitialState, Schedule, SimConfig};
use glidefish::units::Dimension;
use serde::Deserialize;

use super::args::quantity;
use crate::error::{CliError, CliResult};

/// A scenario as read from a file; `None` where the file says nothing.
#[derive(Debug, Default, Clone)]
pub struct Scenario {
    pub vehicle: Option<String>,
    pub controls: Option<ControlSchedule>,
    pub initial: Option<InitialState>,
    pub config: Option<SimConfig>,
    pub out: Option<PathBuf>,
    pub plot: Option<PathBuf>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    vehicle: Option<String>,
    duration: Option<String>,
    sample_interval: Option<String>,
    integrator: Option<RawIntegrator>,
    initial: Option<RawInitial>,
    controls: Option<RawControls>,
    stop: Option<RawStop>,
    output: Option<RawOutput>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawIntegrator {
    rtol: Option<f64>,
    atol: Option<f64>,
    max_step: Option<String>,
    max_steps: Option<u64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInitial {
    position: Option<[String; 3]>,
    phi: Option<String>,
    theta: Option<String>,
    psi: Option<String>,
    velocity: Option<[String; 3]>,
    rate: Option<[String; 3]>,
    vertical_rate: Option<String>,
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
    m0: Option<RawSchedule>,
    r_p1: Option<RawSchedule>,
    tail: Option<RawSchedule>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStop {
    depth_limit: Option<String>,
    surfacing: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    csv: Option<PathBuf>,
    plot: Option<PathBuf>,
}

/// Body rate for a rotation `r` about the inertial vertical at attitude (φ, θ): r·Rᵀk.
pub fn rate_about_vertical(phi: f64, theta: f64, r: f64) -> [f64; 3] {
    [-r * theta.sin(), r * phi.sin() * theta.cos(), r * phi.cos() * theta.cos()]
}

/// The component of an initial body rate along the inertial vertical.
pub fn vertical_rate_of(init: &InitialState) -> f64 {
    let k = rate_about_vertical(init.phi, init.theta, 1.0);
    init.rate[0] * k[0] + init.rate[1] * k[1] + init.rate[2] * k[2]
}

fn schedule(file: &str, name: &str, raw: &RawSchedule, dim: Dimension) -> CliResult<Schedule> {
    let field = format!("{file}: controls.{name}");
    match raw {
        RawSchedule::Constant(s) => Ok(Schedule::constant(quantity(&field, s, dim)?)),
        RawSchedule::Points(pts) => {
            let mut knots = Vec::with_capacity(pts.len());
            for (i, [t, v]) in pts.iter().enumerate() {
                let f = format!("{field}[{i}]");
                knots.push((quantity(&f, t, Dimension::Time)?, quantity(&f, v, dim)?));
            }
            Schedule::piecewise_linear(knots).map_err(|e| CliError::bad(format!("{field}: {e}")))
        }
    }
}

/// Read and check a scenario file.
pub fn load(path: &Path) -> CliResult<Scenario> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::bad(format!("scenario {}: cannot read: {e}", path.display())))?;
    parse(&text, path)
}

/// Parse scenario text; `path` locates relative vehicle paths and names the file in errors.
pub fn parse(text: &str, path: &Path) -> CliResult<Scenario> {
    let file = path.display().to_string();
    let raw: RawScenario = toml::from_str(text).map_err(|e| CliError::bad(format!("scenario {file}: {e}")))?;
    let q = |field: &str, s: &str, d: Dimension| quantity(&format!("{file}: {field}"), s, d);

    let vehicle = raw.vehicle.map(|v| {
        let candidate = path.parent().unwrap_or(Path::new(".")).join(&v);
        if v.ends_with(".toml") && candidate.exists() {
            candidate.display().to_string()
        } else {
            v
        }
    });

    let controls = match &raw.controls {
        None => None,
        Some(c) => {
            let d = ControlSchedule::constant(glidefish::dynamics::Controls::new(0.030, 0.005, 45f64.to_radians()));
            Some(ControlSchedule {
                m0: c.m0.as_ref().map(|r| schedule(&file, "m0", r, Dimension::Mass)).transpose()?.unwrap_or(d.m0),
                r_p1: c.r_p1.as_ref().map(|r| schedule(&file, "r_p1", r, Dimension::Length)).transpose()?.unwrap_or(d.r_p1),
                tail: c.tail.as_ref().map(|r| schedule(&file, "tail", r, Dimension::Angle)).transpose()?.unwrap_or(d.tail),
            })
        }
    };

    let initial = match &raw.initial {
        None => None,
        Some(r) => {
            let mut init = InitialState::dissertation_spiral_start();
            let vr = vertical_rate_of(&init);
            if let Some(p) = &r.position {
                for i in 0..3 {
                    init.position[i] = q(&format!("initial.position[{i}]"), &p[i], Dimension::Length)?;
                }
            }
            if let Some(s) = &r.phi {
                init.phi = q("initial.phi", s, Dimension::Angle)?;
            }
            if let Some(s) = &r.theta {
                init.theta = q("initial.theta", s, Dimension::Angle)?;
            }
            if let Some(s) = &r.psi {
                init.psi = q("initial.psi", s, Dimension::Angle)?;
            }
            if let Some(v) = &r.velocity {
                for i in 0..3 {
                    init.velocity[i] = q(&format!("initial.velocity[{i}]"), &v[i], Dimension::Speed)?;
                }
            }
            match (&r.rate, &r.vertical_rate) {
                (Some(_), Some(_)) => {
                    return Err(CliError::bad(format!(
                        "scenario {file}: initial.rate and initial.vertical_rate both given; give one"
                    )))
                }
                (Some(w), None) => {
                    for i in 0..3 {
                        init.rate[i] = q(&format!("initial.rate[{i}]"), &w[i], Dimension::AngularRate)?;
                    }
                }
                (None, Some(s)) => {
                    init.rate = rate_about_vertical(init.phi, init.theta, q("initial.vertical_rate", s, Dimension::AngularRate)?)
                }
                (None, None) => init.rate = rate_about_vertical(init.phi, init.theta, vr),
            }
            Some(init)
        }
    };

    let mut cfg = SimConfig::default();
    let mut any_cfg = false;
    if let Some(s) = &raw.duration {
        cfg.duration = q("duration", s, Dimension::Time)?;
        any_cfg = true;
    }
    if let Some(s) = &raw.sample_interval {
        cfg.sample_interval = q("sample_interval", s, Dimension::Time)?;
        any_cfg = true;
    }
    if let Some(i) = &raw.integrator {
        any_cfg = true;
        for (name, v) in [("integrator.rtol", i.rtol), ("integrator.atol", i.atol)] {
            if let Some(v) = v {
                if !(v > 0.0 && v.is_finite()) {
                    return Err(CliError::bad(format!("scenario {file}: {name} = {v}: must be positive and finite")));
                }
            }
        }
        if let Some(v) = i.rtol {
            cfg.integrator.rtol = v;
        }
        if let Some(v) = i.atol {
            cfg.integrator.atol = v;
        }
        if let Some(s) = &i.max_step {
            cfg.integrator.h_max = q("integrator.max_step", s, Dimension::Time)?;
        }
        if let Some(n) = i.max_steps {
            cfg.integrator.max_steps = n;
        }
    }
    if let Some(st) = &raw.stop {
        any_cfg = true;
        if let Some(s) = &st.depth_limit {
            cfg.stop.depth_limit = Some(q("stop.depth_limit", s, Dimension::Length)?);
        }
        cfg.stop.surfacing = st.surfacing.unwrap_or(false);
    }
    Ok(Scenario {
        vehicle,
        controls,
        initial,
        config: any_cfg.then_some(cfg),
        out: raw.output.as_ref().and_then(|o| o.csv.clone()),
        plot: raw.output.as_ref().and_then(|o| o.plot.clone()),
    })
}
