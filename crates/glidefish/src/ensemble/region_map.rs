//! A Newton convergence map (§5.2.2, Fig. 5.1): Newton's method from every initial guess of
//! a grid, classified by [`super::newton_region::classify`], as typed rows.
//!
//! Each point of the grid over one to three of the six unknowns (θ, φ, ω3, V, α, β) is the
//! initial guess, the others fixed at the dissertation's guess (θ = −10°, φ = −10°,
//! ω3 = 0.1 rad/s, V = 0.3 m/s, α = β = 0).

use std::fmt::Write;

use super::component::{Component, GuessComponent, Values};
use super::newton_region::{classify, Outcome};
use super::runner::file::{run_to_file, FileJob, FileOptions};
use super::runner::table::{push_cell_f64, push_cell_u64, Cells};
use super::runner::{self, Finished, ParseError, Progress, Ran, RunnerError, Sink, TableRow};
use super::Sampling;
use crate::dynamics::{Controls, Model};
use crate::equilibrium::{spiral, Damping, NewtonOptions};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Which Newton method a map runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The dissertation's undamped Newton (eq 5.16).
    Plain,
    /// Our trust region.
    Damped,
}

impl Method {
    /// The prefix of its columns.
    pub fn name(self) -> &'static str {
        match self {
            Method::Plain => "plain",
            Method::Damped => "damped",
        }
    }
    pub fn damping(self) -> Damping {
        match self {
            Method::Plain => Damping::None,
            Method::Damped => Damping::TrustRegion,
        }
    }
}

/// A Newton map.
#[derive(Debug, Clone)]
pub struct RegionMap<'a> {
    pub model: &'a Model,
    pub controls: Controls,
    /// The target spiral's (θ, φ, ω3, V, α, β).
    pub target: [f64; 6],
    pub components: Vec<GuessComponent>,
    /// The grid over `components` (SI).
    pub sampling: Sampling,
    /// One or both methods, in column order.
    pub methods: Vec<Method>,
    pub max_iterations: usize,
}

/// What one method made of one guess (display units).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MethodResult {
    /// 0 converged to the target, 1 to another physical root, 2 to a non-physical root,
    /// 3 failed.
    pub outcome: u8,
    /// 0 none, else [`super::newton_region::FailReason::code`].
    pub reason: u8,
    pub iterations: u64,
    pub residual: f64,
    /// The root found (NaN unless converged: an empty cell in CSV, a null in Parquet).
    pub theta_deg: f64,
    pub phi_deg: f64,
    pub w3_rad_s: f64,
    #[cfg_attr(feature = "serde", serde(rename = "V_m_s"))]
    pub v_m_s: f64,
    pub alpha_deg: f64,
    pub beta_deg: f64,
}

const METHOD_COLUMNS: [&str; 10] = ["outcome", "reason", "iterations", "residual", "theta_deg", "phi_deg", "w3_rad_s", "V_m_s", "alpha_deg", "beta_deg"];

impl MethodResult {
    fn root(&self) -> [f64; 6] {
        [self.theta_deg, self.phi_deg, self.w3_rad_s, self.v_m_s, self.alpha_deg, self.beta_deg]
    }
}

/// One row of a Newton map: the guess and each method's result (columns `plain_…`,
/// `damped_…`).
#[derive(Debug, Clone, PartialEq)]
pub struct RegionRow {
    pub index: u64,
    /// The varied components of the guess (`phi_deg`, `V_m_s`, …).
    pub guess: Values<GuessComponent>,
    /// Per method of the map, in its order.
    pub results: Vec<(Method, MethodResult)>,
}

#[cfg(feature = "serde")]
impl serde::Serialize for RegionRow {
    /// `index`, the guess's columns, then `plain_outcome`, … per method: the CSV's columns.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("index", &self.index)?;
        for (c, v) in &self.guess.0 {
            m.serialize_entry(c.column(), v)?;
        }
        for (method, r) in &self.results {
            let p = method.name();
            m.serialize_entry(&format!("{p}_outcome"), &r.outcome)?;
            m.serialize_entry(&format!("{p}_reason"), &r.reason)?;
            m.serialize_entry(&format!("{p}_iterations"), &r.iterations)?;
            m.serialize_entry(&format!("{p}_residual"), &r.residual)?;
            for (name, v) in METHOD_COLUMNS[4..].iter().zip(r.root()) {
                m.serialize_entry(&format!("{p}_{name}"), &v)?;
            }
        }
        m.end()
    }
}

/// The columns of a Newton map: the varied components and the methods.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RegionLayout {
    pub components: Vec<GuessComponent>,
    pub methods: Vec<Method>,
}

impl TableRow for RegionRow {
    type Layout = RegionLayout;
    fn columns(layout: &RegionLayout) -> Vec<String> {
        let mut h: Vec<String> = vec!["index".into()];
        h.extend(layout.components.iter().map(|c| c.column().to_string()));
        for m in &layout.methods {
            h.extend(METHOD_COLUMNS.iter().map(|c| format!("{}_{c}", m.name())));
        }
        h
    }
    fn write_csv(&self, out: &mut String) {
        let _ = write!(out, "{}", self.index);
        for (_, v) in &self.guess.0 {
            push_cell_f64(out, *v);
        }
        for (_, r) in &self.results {
            push_cell_u64(out, r.outcome as u64);
            push_cell_u64(out, r.reason as u64);
            push_cell_u64(out, r.iterations);
            push_cell_f64(out, r.residual);
            for v in r.root() {
                push_cell_f64(out, v);
            }
        }
    }
    fn write_values(&self, out: &mut Vec<f64>) {
        out.push(self.index as f64);
        out.extend(self.guess.0.iter().map(|(_, v)| *v));
        for (_, r) in &self.results {
            out.extend([r.outcome as f64, r.reason as f64, r.iterations as f64, r.residual]);
            out.extend(r.root());
        }
    }
    fn parse_csv(layout: &RegionLayout, line: &str) -> Result<Self, ParseError> {
        let mut c = Cells::new(line, 1 + layout.components.len() + METHOD_COLUMNS.len() * layout.methods.len())?;
        let index = c.u64()?;
        let guess = Values(layout.components.iter().map(|k| Ok((*k, c.f64()?))).collect::<Result<_, ParseError>>()?);
        let mut results = Vec::with_capacity(layout.methods.len());
        for m in &layout.methods {
            let (outcome, reason, iterations, residual) = (c.code(4)?, c.code(6)?, c.u64()?, c.f64()?);
            let mut x = [0.0; 6];
            for v in &mut x {
                *v = c.f64()?;
            }
            let r = MethodResult { outcome, reason, iterations, residual, theta_deg: x[0], phi_deg: x[1], w3_rad_s: x[2], v_m_s: x[3], alpha_deg: x[4], beta_deg: x[5] };
            results.push((*m, r));
        }
        Ok(RegionRow { index, guess, results })
    }
}

impl RegionMap<'_> {
    /// The Newton settings of one method. The map shows where the bare iteration converges
    /// within its iteration budget (Figs 5.1a–b), so the trust region runs bare: no
    /// line-search fallback, and no progress test (with the default 20 slow steps, 100 of the
    /// 8,083 Fig 5.1a starts that reach the target would be cut short).
    pub fn newton_options(&self, m: Method) -> NewtonOptions {
        NewtonOptions { damping: m.damping(), max_iterations: self.max_iterations, max_slow_steps: 0, line_search_fallback: false, ..Default::default() }
    }

    /// Every method's settings inside their bounds.
    fn validate(&self) -> Result<(), super::SpecError> {
        self.methods.iter().try_for_each(|m| self.newton_options(*m).validate().map_err(super::SpecError::from))
    }

    pub fn layout(&self) -> RegionLayout {
        RegionLayout { components: self.components.clone(), methods: self.methods.clone() }
    }

    /// Run each method from guess `i`.
    pub fn row(&self, i: u64) -> RegionRow {
        let p = self.sampling.point(i);
        let mut guess = spiral::DISSERTATION_GUESS;
        for (c, x) in self.components.iter().zip(&p) {
            guess[c.index()] = *x;
        }
        let results = self
            .methods
            .iter()
            .map(|m| {
                let o = self.newton_options(*m);
                let pt = classify(self.model, self.controls, &self.target, guess, &o, 1e-6);
                let (outcome, reason, root) = match &pt.outcome {
                    Outcome::Target => (0, 0, self.target),
                    Outcome::Elsewhere { root, physical } => (if *physical { 1 } else { 2 }, 0, *root),
                    Outcome::Failed(fr) => (3, fr.code(), [f64::NAN; 6]),
                };
                let d = |j: usize| root[j] / DEG;
                let r = MethodResult { outcome, reason, iterations: pt.iterations as u64, residual: pt.residual, theta_deg: d(0), phi_deg: d(1), w3_rad_s: root[2], v_m_s: root[3], alpha_deg: d(4), beta_deg: d(5) };
                (*m, r)
            })
            .collect();
        RegionRow { index: i, guess: Values::at(&self.components, &p), results }
    }

    /// Every input that determines the rows, as text (a checkpoint's identity); `vehicle`
    /// identifies the vehicle the model was built from.
    pub fn fingerprint(&self, vehicle: &impl std::fmt::Debug) -> String {
        let axes: Vec<&super::Axis> = match &self.sampling {
            Sampling::Grid(axes) => axes.iter().collect(),
            Sampling::Random { .. } => Vec::new(),
        };
        let methods: Vec<(&str, Damping)> = self.methods.iter().map(|m| (m.name(), m.damping())).collect();
        format!(
            "newton-region v1; vehicle {vehicle:?}; controls {:?}; target {:?}; axes {:?}; methods {:?}; max_iterations {}",
            self.controls, self.target, axes, methods, self.max_iterations
        )
    }
}

/// Run the map in memory: every row into `sink`, in index order.
pub fn run(map: &RegionMap, sink: &mut (impl Sink<RegionRow> + ?Sized), progress: &mut (impl Progress + ?Sized), block: u64) -> Result<(), RunnerError> {
    map.validate()?;
    runner::run(map.sampling.len(), block, |i| map.row(i), sink, progress).map(|_| ())
}

/// Run the rows `start..end` of the map in memory into `sink`, in index order (a part of a
/// map, e.g. one task of a distributed run).
pub fn run_range(map: &RegionMap, start: u64, end: u64, sink: &mut (impl Sink<RegionRow> + ?Sized), progress: &mut (impl Progress + ?Sized), block: u64) -> Result<(), RunnerError> {
    map.validate()?;
    let end = end.min(map.sampling.len());
    // progress counts rows by index, as a resumed run does: from `start` to `end`
    progress.started(end);
    progress.advanced(start.min(end));
    runner::run_range(start.min(end), end, block, |i| map.row(i), sink, progress, None).map(|_| ())
}

/// Run the map into the file `out` (CSV, or Parquet with the `parquet` feature) with
/// checkpoints and resume ([`run_to_file`]), and into `sink`.
pub fn run_to(map: &RegionMap, out: &std::path::Path, fingerprint: &str, sink: &mut (impl Sink<RegionRow> + ?Sized), progress: &mut (impl Progress + ?Sized), options: &FileOptions) -> Result<Ran<()>, RunnerError> {
    map.validate()?;
    let layout = map.layout();
    let job = FileJob { out, fingerprint, rows: map.sampling.len(), layout: &layout };
    Ok(match run_to_file(&job, |i| map.row(i), sink, progress, options)? {
        Finished::Complete => Ran::Complete(()),
        Finished::Stopped { rows } => Ran::Stopped { rows },
    })
}
