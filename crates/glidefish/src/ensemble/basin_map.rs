//! A basin map (§5.2.4, Figs 5.2–5.3): the basin trajectory ([`super::basin`]) from every
//! initial state of a sampling, as typed rows, and the summary of a map.
//!
//! Each point is an initial state: the varied components take the sampled values, the others
//! the steady spiral's own (φ*, θ*, v*, ω*), ψ = 0.

use std::fmt::Write;

use super::basin::{self, BasinSpec, Ending};
use super::component::{Component, StartComponent, Values};
use super::runner::file::{run_to_file, FileJob, FileOptions};
use super::runner::table::{push_cell_f64, push_cell_u64, Cells};
use super::runner::{self, Finished, ParseError, Progress, Ran, RunnerError, Sink, TableRow};
use super::Sampling;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// A basin map: the rule and target, the varied components and their sampling (SI, in the
/// order of `components`).
#[derive(Debug, Clone)]
pub struct BasinMap<'a> {
    pub spec: BasinSpec<'a>,
    pub components: Vec<StartComponent>,
    pub sampling: Sampling,
}

/// One row of a basin map (display units, as in the table's columns).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BasinRow {
    pub index: u64,
    /// The varied components of the initial state (`phi0_deg`, `v10_m_s`, …).
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub start: Values<StartComponent>,
    /// 1 if converged, else 0.
    pub converged: u8,
    /// [`Ending::code`]: 0 converged, 1 time limit, 2 integration failed.
    pub ending: u8,
    /// Convergence time; NaN unless converged.
    pub time_s: f64,
    pub final_phi_deg: f64,
    pub final_theta_deg: f64,
    pub final_v1_m_s: f64,
    pub final_v2_m_s: f64,
    pub final_v3_m_s: f64,
    pub final_w1_rad_s: f64,
    pub final_w2_rad_s: f64,
    pub final_w3_rad_s: f64,
    /// Accepted integrator steps.
    pub steps: u64,
}

impl BasinRow {
    pub fn ending(&self) -> Ending {
        match self.ending {
            0 => Ending::Converged,
            1 => Ending::TimeLimit,
            _ => Ending::Failed,
        }
    }
    fn finals(&self) -> [f64; 8] {
        [self.final_phi_deg, self.final_theta_deg, self.final_v1_m_s, self.final_v2_m_s, self.final_v3_m_s, self.final_w1_rad_s, self.final_w2_rad_s, self.final_w3_rad_s]
    }
}

const BASIN_COLUMNS: [&str; 12] = ["converged", "ending", "time_s", "final_phi_deg", "final_theta_deg", "final_v1_m_s", "final_v2_m_s", "final_v3_m_s", "final_w1_rad_s", "final_w2_rad_s", "final_w3_rad_s", "steps"];

impl TableRow for BasinRow {
    /// The varied components.
    type Layout = Vec<StartComponent>;
    fn columns(layout: &Self::Layout) -> Vec<String> {
        std::iter::once("index").chain(layout.iter().map(|c| c.column())).chain(BASIN_COLUMNS).map(String::from).collect()
    }
    fn write_csv(&self, out: &mut String) {
        let _ = write!(out, "{}", self.index);
        for (_, v) in &self.start.0 {
            push_cell_f64(out, *v);
        }
        push_cell_u64(out, self.converged as u64);
        push_cell_u64(out, self.ending as u64);
        push_cell_f64(out, self.time_s);
        for v in self.finals() {
            push_cell_f64(out, v);
        }
        push_cell_u64(out, self.steps);
    }
    fn write_values(&self, out: &mut Vec<f64>) {
        out.push(self.index as f64);
        out.extend(self.start.0.iter().map(|(_, v)| *v));
        out.extend([self.converged as f64, self.ending as f64, self.time_s]);
        out.extend(self.finals());
        out.push(self.steps as f64);
    }
    fn parse_csv(layout: &Self::Layout, line: &str) -> Result<Self, ParseError> {
        let mut c = Cells::new(line, 1 + layout.len() + BASIN_COLUMNS.len())?;
        let index = c.u64()?;
        let start = Values(layout.iter().map(|k| Ok((*k, c.f64()?))).collect::<Result<_, ParseError>>()?);
        let (converged, ending, time_s) = (c.code(2)?, c.code(3)?, c.f64()?);
        let mut f = [0.0; 8];
        for v in &mut f {
            *v = c.f64()?;
        }
        let steps = c.u64()?;
        Ok(BasinRow {
            index,
            start,
            converged,
            ending,
            time_s,
            final_phi_deg: f[0],
            final_theta_deg: f[1],
            final_v1_m_s: f[2],
            final_v2_m_s: f[3],
            final_v3_m_s: f[4],
            final_w1_rad_s: f[5],
            final_w2_rad_s: f[6],
            final_w3_rad_s: f[7],
            steps,
        })
    }
}

impl BasinMap<'_> {
    /// The initial state (φ, θ, ψ, v1, v2, v3, ω1, ω2, ω3) of the unvaried components: the
    /// spiral's own, ψ = 0.
    pub fn base(&self) -> [f64; 9] {
        let t = self.spec.target;
        [t[0], t[1], 0.0, t[2], t[3], t[4], t[5], t[6], t[7]]
    }

    /// The initial state of point `i`.
    pub fn start(&self, i: u64) -> ([f64; 9], Vec<f64>) {
        let p = self.sampling.point(i);
        let mut s0 = self.base();
        for (c, x) in self.components.iter().zip(&p) {
            s0[c.index()] = *x;
        }
        (s0, p)
    }

    /// Simulate point `i`.
    pub fn row(&self, i: u64) -> BasinRow {
        let (s0, p) = self.start(i);
        let o = basin::run(&self.spec, s0[0], s0[1], s0[2], [s0[3], s0[4], s0[5]], [s0[6], s0[7], s0[8]]);
        let f = o.final_state;
        BasinRow {
            index: i,
            start: Values::at(&self.components, &p),
            converged: (o.ending == Ending::Converged) as u8,
            ending: o.ending.code(),
            // a multiple of the check interval, as the decimal it is (units::decimal)
            time_s: crate::units::decimal::snap(o.time),
            final_phi_deg: f[0] / DEG,
            final_theta_deg: f[1] / DEG,
            final_v1_m_s: f[2],
            final_v2_m_s: f[3],
            final_v3_m_s: f[4],
            final_w1_rad_s: f[5],
            final_w2_rad_s: f[6],
            final_w3_rad_s: f[7],
            steps: o.steps,
        }
    }

    /// Every input that determines the rows, as text (a checkpoint's identity); `vehicle`
    /// identifies the vehicle the model was built from.
    pub fn fingerprint(&self, vehicle: &impl std::fmt::Debug) -> String {
        let s = &self.spec;
        format!(
            "basin v1; vehicle {vehicle:?}; controls {:?}; target {:?}; sampling {:?}; band {:?}; dwell {}; max_time {}; check {}; integrator {:?}",
            s.controls, s.target, self.sampling, s.band, s.dwell, s.max_time, s.check_interval, s.integrator
        )
    }
}

/// The summary of a basin map: how many starts converged (and the median and 90th
/// percentile of their convergence times), reached the time limit, or failed.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BasinSummary {
    pub starts: usize,
    pub converged: usize,
    pub time_limit: usize,
    pub failed: usize,
    /// Of the converged starts; `None` if none converged (JSON null).
    pub median_time_s: Option<f64>,
    pub p90_time_s: Option<f64>,
}

impl BasinSummary {
    /// `k` as a percentage of the starts.
    pub fn percent(&self, k: usize) -> f64 {
        100.0 * k as f64 / self.starts.max(1) as f64
    }
}

/// A sink counting the endings of a basin map's rows.
#[derive(Debug, Clone, Default)]
pub struct BasinTally {
    times: Vec<f64>,
    time_limit: usize,
    failed: usize,
}

impl Sink<BasinRow> for BasinTally {
    fn write_block(&mut self, _first: u64, rows: &[BasinRow]) -> Result<(), RunnerError> {
        for r in rows {
            match r.ending() {
                Ending::Converged => self.times.push(r.time_s),
                Ending::TimeLimit => self.time_limit += 1,
                Ending::Failed => self.failed += 1,
            }
        }
        Ok(())
    }
}

impl BasinTally {
    pub fn summary(&self) -> BasinSummary {
        let mut times = self.times.clone();
        times.sort_by(f64::total_cmp);
        let q = |p: f64| if times.is_empty() { None } else { times.get(((times.len() as f64 - 1.0) * p).round() as usize).copied() };
        BasinSummary {
            starts: times.len() + self.time_limit + self.failed,
            converged: times.len(),
            time_limit: self.time_limit,
            failed: self.failed,
            median_time_s: q(0.5),
            p90_time_s: q(0.9),
        }
    }
}

/// The summary of the rows of a basin map.
pub fn summarize(rows: &[BasinRow]) -> BasinSummary {
    let mut t = BasinTally::default();
    let _ = t.write_block(0, rows);
    t.summary()
}

/// Map the basin in memory: every row into `sink`, in index order.
pub fn run(map: &BasinMap, sink: &mut (impl Sink<BasinRow> + ?Sized), progress: &mut (impl Progress + ?Sized), block: u64) -> Result<BasinSummary, RunnerError> {
    map.spec.validate().map_err(super::SpecError::from)?;
    let mut tally = BasinTally::default();
    runner::run(map.sampling.len(), block, |i| map.row(i), &mut (&mut tally, sink), progress)?;
    Ok(tally.summary())
}

/// Map the rows `start..end` of the basin in memory into `sink`, in index order (a part of a
/// map, e.g. one task of a distributed run; the parts of a split map are the whole map's rows,
/// since a row is a function of its index alone); the summary of these rows.
pub fn run_range(map: &BasinMap, start: u64, end: u64, sink: &mut (impl Sink<BasinRow> + ?Sized), progress: &mut (impl Progress + ?Sized), block: u64) -> Result<BasinSummary, RunnerError> {
    map.spec.validate().map_err(super::SpecError::from)?;
    let end = end.min(map.sampling.len());
    let mut tally = BasinTally::default();
    // progress counts rows by index, as a resumed run does: from `start` to `end`
    progress.started(end);
    progress.advanced(start.min(end));
    runner::run_range(start.min(end), end, block, |i| map.row(i), &mut (&mut tally, sink), progress, None)?;
    Ok(tally.summary())
}

/// Map the basin into the file `out` (CSV, or Parquet with the `parquet` feature) with
/// checkpoints and resume ([`run_to_file`]), and into `sink`; the summary when complete.
pub fn run_to(map: &BasinMap, out: &std::path::Path, fingerprint: &str, sink: &mut (impl Sink<BasinRow> + ?Sized), progress: &mut (impl Progress + ?Sized), options: &FileOptions) -> Result<Ran<BasinSummary>, RunnerError> {
    map.spec.validate().map_err(super::SpecError::from)?;
    let mut tally = BasinTally::default();
    let job = FileJob { out, fingerprint, rows: map.sampling.len(), layout: &map.components };
    Ok(match run_to_file(&job, |i| map.row(i), &mut (&mut tally, sink), progress, options)? {
        Finished::Complete => Ran::Complete(tally.summary()),
        Finished::Stopped { rows } => Ran::Stopped { rows },
    })
}
