//! The regime map of Chapter 7's heading controller (issue 12, item 7): one heading run
//! ([`super::run`]) at every point of the Cartesian grid of the boundary layer ε, the tail
//! limit, k1 and k2 (everything else from a base [`HeadingRequest`]), each classified by the
//! regime report ([`super::regime`]), as typed rows through the ensemble runner
//! ([`crate::ensemble::runner`]: blocks in parallel, rows in index order, checkpoint, resume,
//! progress).
//!
//! **Row i.** The grid is in mixed radix with k2 fastest, then k1, the tail limit, ε:
//! `i = ((i_ε·n_limit + i_limit)·n_k1 + i_k1)·n_k2 + i_k2`. Row i is a pure function of i
//! and the map (the run is deterministic: its instruments' noise is seeded by the base
//! request's seed, the same for every row), so the output does not depend on the number of
//! threads, on the block size or on interruptions.
//!
//! **Before any row** the map is checked ([`RegimeMap::validate`]): every axis value is a
//! valid setting of the autopilot and within the vehicle's tail range, the base request's run
//! length, period, servo lag and regime settings are valid and the run is at least the regime
//! window long, and the steady glide of (7.25) exists at the base's m0, r_p1. A row whose run
//! still fails (the simulation) is the point's own failure: regime `failed`, the numbers empty.

use std::fmt::Write;

use super::regime::{Regime, RegimeSettings};
use super::run::{self as heading_run, glide_equilibrium, HeadingRequest};
use crate::dynamics::Model;
use crate::ensemble::runner::file::{run_to_file, FileJob, FileOptions};
use crate::ensemble::runner::table::{push_cell_f64, ParseError};
use crate::ensemble::runner::{self, Finished, Progress, Ran, RunnerError, Sink, TableRow};
use crate::ensemble::SpecError;
use crate::equilibrium::EquilibriumError;
use crate::units::range;
use crate::vehicle::Vehicle;
use glidefish_control::heading::{HeadingError, HeadingSettings};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// One of the four axes of the map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MapAxis {
    /// The boundary layer ε of sat(s/ε) (rad/s).
    Epsilon,
    /// The tail-angle limit (rad; shown in deg).
    TailLimit,
    /// k1 of γ.
    K1,
    /// k2 of γ (the exponent).
    K2,
}

impl MapAxis {
    /// In the grid's order (the last varies fastest).
    pub const ALL: [MapAxis; 4] = [MapAxis::Epsilon, MapAxis::TailLimit, MapAxis::K1, MapAxis::K2];

    /// The name on the command line: `epsilon`, `tail-limit`, `k1`, `k2`.
    pub fn name(self) -> &'static str {
        match self {
            MapAxis::Epsilon => "epsilon",
            MapAxis::TailLimit => "tail-limit",
            MapAxis::K1 => "k1",
            MapAxis::K2 => "k2",
        }
    }
    /// The column of the rows, with its display unit.
    pub fn column(self) -> &'static str {
        match self {
            MapAxis::Epsilon => "epsilon_rad_s",
            MapAxis::TailLimit => "tail_limit_deg",
            MapAxis::K1 => "k1",
            MapAxis::K2 => "k2",
        }
    }
    /// SI value × this = the display value of [`column`](Self::column).
    pub fn display_factor(self) -> f64 {
        match self {
            MapAxis::TailLimit => 1.0 / DEG,
            _ => 1.0,
        }
    }
    /// Position in [`ALL`](Self::ALL).
    pub fn index(self) -> usize {
        self as usize
    }
    /// The axis of a name ([`name`](Self::name), or its column, or `tail_limit`).
    pub fn from_name(name: &str) -> Option<MapAxis> {
        let n = name.trim().to_ascii_lowercase().replace('_', "-");
        MapAxis::ALL.into_iter().find(|a| a.name() == n || a.column().replace('_', "-") == n || (n == "eps" && *a == MapAxis::Epsilon))
    }
}

/// The regime of one row: the regime report's tag, or `failed` when the run itself failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(rename_all = "snake_case"))]
pub enum RegimeTag {
    Converged,
    SteadyOffset,
    LimitCycle,
    Diverged,
    NotSettled,
    /// The run failed (the simulation did not complete); no numbers.
    Failed,
}

impl RegimeTag {
    /// Every tag, in the order of their codes 0..6.
    pub const ALL: [RegimeTag; 6] = [RegimeTag::Converged, RegimeTag::SteadyOffset, RegimeTag::LimitCycle, RegimeTag::Diverged, RegimeTag::NotSettled, RegimeTag::Failed];

    /// `converged`, `steady_offset`, `limit_cycle`, `diverged`, `not_settled`, `failed` (the
    /// names of [`Regime::name`], and `failed`).
    pub fn name(self) -> &'static str {
        match self {
            RegimeTag::Converged => "converged",
            RegimeTag::SteadyOffset => "steady_offset",
            RegimeTag::LimitCycle => "limit_cycle",
            RegimeTag::Diverged => "diverged",
            RegimeTag::NotSettled => "not_settled",
            RegimeTag::Failed => "failed",
        }
    }
    /// For people: `converged`, `steady offset`, …
    pub fn label(self) -> &'static str {
        match self {
            RegimeTag::SteadyOffset => "steady offset",
            RegimeTag::LimitCycle => "limit cycle",
            RegimeTag::NotSettled => "not settled",
            t => t.name(),
        }
    }
    /// 0 converged, 1 steady offset, 2 limit cycle, 3 diverged, 4 not settled, 5 failed (the
    /// number a Parquet output and the heat map carry).
    pub fn code(self) -> u8 {
        self as u8
    }
    pub fn from_code(c: u8) -> Option<RegimeTag> {
        RegimeTag::ALL.get(c as usize).copied()
    }
    pub fn from_name(name: &str) -> Option<RegimeTag> {
        RegimeTag::ALL.into_iter().find(|t| t.name() == name)
    }
    fn of(r: &Regime) -> RegimeTag {
        match r {
            Regime::Converged { .. } => RegimeTag::Converged,
            Regime::SteadyOffset { .. } => RegimeTag::SteadyOffset,
            Regime::LimitCycle { .. } => RegimeTag::LimitCycle,
            Regime::Diverged { .. } => RegimeTag::Diverged,
            Regime::NotSettled { .. } => RegimeTag::NotSettled,
        }
    }
}

/// A regime map: the vehicle, the base request and the values of the four axes (SI: ε in
/// rad/s, the tail limit in rad).
#[derive(Debug, Clone)]
pub struct RegimeMap<'a> {
    pub vehicle: &'a Vehicle,
    /// Everything but the four axes (their values in `base.settings` are not used).
    pub base: HeadingRequest,
    pub epsilon: Vec<f64>,
    pub tail_limit: Vec<f64>,
    pub k1: Vec<f64>,
    pub k2: Vec<f64>,
}

/// One row of a regime map (display units, as in the columns). A number that does not apply
/// to the row's regime is `None`: an empty CSV cell, JSON `null`; never NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RegimeRow {
    pub index: u64,
    pub epsilon_rad_s: f64,
    pub tail_limit_deg: f64,
    pub k1: f64,
    pub k2: f64,
    pub regime: RegimeTag,
    /// Converged or steady offset: the last entry into the band (s).
    pub settling_time_s: Option<f64>,
    /// Converged or steady offset: the mean error over the final window (deg).
    pub steady_error_deg: Option<f64>,
    /// Limit cycle: half peak-to-peak (deg).
    pub amplitude_deg: Option<f64>,
    /// Limit cycle: its period (s).
    pub period_s: Option<f64>,
    /// The fraction of controller ticks with the tail at its limit, in [0, 1] (every run
    /// that completed).
    pub saturated_share: Option<f64>,
    /// The error at the end of the run (deg).
    pub final_error_deg: Option<f64>,
    /// The error of largest magnitude (deg, signed).
    pub peak_error_deg: Option<f64>,
}

/// The columns of a regime map's rows.
pub const COLUMNS: [&str; 13] = [
    "index",
    "epsilon_rad_s",
    "tail_limit_deg",
    "k1",
    "k2",
    "regime",
    "settling_time_s",
    "steady_error_deg",
    "amplitude_deg",
    "period_s",
    "saturated_share",
    "final_error_deg",
    "peak_error_deg",
];

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

impl RegimeRow {
    fn numbers(&self) -> [Option<f64>; 7] {
        [self.settling_time_s, self.steady_error_deg, self.amplitude_deg, self.period_s, self.saturated_share, self.final_error_deg, self.peak_error_deg]
    }
    /// The value of an axis in this row (display units).
    pub fn axis(&self, a: MapAxis) -> f64 {
        match a {
            MapAxis::Epsilon => self.epsilon_rad_s,
            MapAxis::TailLimit => self.tail_limit_deg,
            MapAxis::K1 => self.k1,
            MapAxis::K2 => self.k2,
        }
    }
}

impl TableRow for RegimeRow {
    type Layout = ();
    fn columns(_: &()) -> Vec<String> {
        COLUMNS.map(String::from).to_vec()
    }
    /// `regime` is written as its tag (`converged`, …).
    fn write_csv(&self, out: &mut String) {
        let _ = write!(out, "{}", self.index);
        for v in [self.epsilon_rad_s, self.tail_limit_deg, self.k1, self.k2] {
            push_cell_f64(out, v);
        }
        out.push(',');
        out.push_str(self.regime.name());
        for v in self.numbers() {
            push_cell_f64(out, v.unwrap_or(f64::NAN));
        }
    }
    /// `regime` as its code ([`RegimeTag::code`]); an absent number as NaN.
    fn write_values(&self, out: &mut Vec<f64>) {
        out.extend([self.index as f64, self.epsilon_rad_s, self.tail_limit_deg, self.k1, self.k2, self.regime.code() as f64]);
        out.extend(self.numbers().map(|v| v.unwrap_or(f64::NAN)));
    }
    fn parse_csv(_: &(), line: &str) -> Result<Self, ParseError> {
        let cells: Vec<&str> = line.trim_end_matches('\r').split(',').collect();
        if cells.len() != COLUMNS.len() {
            return Err(ParseError::Count { found: cells.len(), expected: COLUMNS.len() });
        }
        let bad = |column: usize, expected: &'static str| ParseError::Cell { column, text: cells[column].to_string(), expected };
        let index = cells[0].parse::<u64>().map_err(|_| bad(0, "a count"))?;
        let num = |k: usize| -> Result<f64, ParseError> { cells[k].parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| bad(k, "a number")) };
        let opt = |k: usize| -> Result<Option<f64>, ParseError> {
            if cells[k].is_empty() {
                Ok(None)
            } else {
                num(k).map(Some)
            }
        };
        let regime = RegimeTag::from_name(cells[5]).ok_or_else(|| bad(5, "a regime tag"))?;
        Ok(RegimeRow {
            index,
            epsilon_rad_s: num(1)?,
            tail_limit_deg: num(2)?,
            k1: num(3)?,
            k2: num(4)?,
            regime,
            settling_time_s: opt(6)?,
            steady_error_deg: opt(7)?,
            amplitude_deg: opt(8)?,
            period_s: opt(9)?,
            saturated_share: opt(10)?,
            final_error_deg: opt(11)?,
            peak_error_deg: opt(12)?,
        })
    }
}

/// A regime map that cannot be run: refused before any row.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MapSpecError {
    /// An axis without values.
    #[error("the {} axis has no values", axis.name())]
    EmptyAxis { axis: MapAxis },
    /// More grid points than the ensembles allow.
    #[error("the grid has {} points; at most {} allowed", shown(*points), range::thousands(range::MAX_GRID_POINTS))]
    TooManyPoints { points: u64 },
    /// An axis value the autopilot refuses (ε ≤ 0, a tail limit outside (0, 90°], k1 < 0, …).
    #[error("{source}")]
    Setting { axis: MapAxis, value: f64, source: HeadingError },
    /// A tail limit beyond the vehicle's tail range.
    #[error("tail-limit = {value} rad ({:.3} deg): beyond the vehicle's tail range of ±{max} rad ({:.3} deg)", value / DEG, max / DEG)]
    TailRange { value: f64, max: f64 },
    /// The base request's autopilot settings (k0, k3, α, …) are invalid.
    #[error("base settings: {0}")]
    BaseSettings(HeadingError),
    /// A field of the base request out of range.
    #[error("{field} = {value}: {allowed}")]
    Request { field: &'static str, value: f64, allowed: &'static str },
    /// The regime rules are invalid, or the run is shorter than their window.
    #[error("{0}")]
    Regime(#[from] super::regime::RegimeError),
    /// No steady glide (the x_e of (7.25)) at the base's m0, r_p1.
    #[error("no steady glide at m0 = {m0} kg, r_p1 = {r_p1} m: {source}")]
    Equilibrium { m0: f64, r_p1: f64, source: EquilibriumError },
}

fn shown(n: u64) -> String {
    if n == u64::MAX {
        "more than 18,446,744,073,709,551,615".to_string()
    } else {
        range::thousands(n)
    }
}

impl RegimeMap<'_> {
    /// The values (SI) of an axis.
    pub fn values(&self, a: MapAxis) -> &[f64] {
        match a {
            MapAxis::Epsilon => &self.epsilon,
            MapAxis::TailLimit => &self.tail_limit,
            MapAxis::K1 => &self.k1,
            MapAxis::K2 => &self.k2,
        }
    }
    /// The number of values of each axis, in [`MapAxis::ALL`]'s order.
    pub fn lens(&self) -> [usize; 4] {
        MapAxis::ALL.map(|a| self.values(a).len())
    }
    /// The number of rows (0 if an axis is empty; saturating).
    pub fn len(&self) -> u64 {
        self.lens().iter().fold(1u64, |n, &k| n.saturating_mul(k as u64))
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The grid indices (ε, tail limit, k1, k2) of row `i`.
    pub fn grid_index(&self, i: u64) -> [usize; 4] {
        grid_index(&self.lens(), i)
    }

    /// The request of row `i`: the base with the row's ε, tail limit, k1, k2.
    pub fn request(&self, i: u64) -> HeadingRequest {
        let [a, b, c, d] = self.grid_index(i);
        let mut req = self.base.clone();
        req.settings.epsilon = self.epsilon[a];
        req.settings.tail_limit = self.tail_limit[b];
        req.settings.k1 = self.k1[c];
        req.settings.k2 = self.k2[d];
        req
    }

    /// Run point `i` and classify it.
    pub fn row(&self, i: u64) -> RegimeRow {
        let req = self.request(i);
        let s = &req.settings;
        let mut row = RegimeRow {
            index: i,
            epsilon_rad_s: s.epsilon,
            tail_limit_deg: s.tail_limit / DEG,
            k1: s.k1,
            k2: s.k2,
            regime: RegimeTag::Failed,
            settling_time_s: None,
            steady_error_deg: None,
            amplitude_deg: None,
            period_s: None,
            saturated_share: None,
            final_error_deg: None,
            peak_error_deg: None,
        };
        let Ok(outcome) = heading_run::run(self.vehicle, &req) else {
            return row;
        };
        let r = outcome.regime;
        row.regime = RegimeTag::of(&r.regime);
        match r.regime {
            Regime::Converged { settling_time, steady_error } | Regime::SteadyOffset { settling_time, steady_error } => {
                row.settling_time_s = finite(settling_time);
                row.steady_error_deg = finite(steady_error / DEG);
            }
            Regime::LimitCycle { amplitude, period, .. } => {
                row.amplitude_deg = finite(amplitude / DEG);
                row.period_s = finite(period);
            }
            Regime::Diverged { .. } | Regime::NotSettled { .. } => {}
        }
        row.saturated_share = finite(r.saturated_share);
        row.final_error_deg = finite(r.final_error / DEG);
        row.peak_error_deg = finite(r.peak_error / DEG);
        row
    }

    /// Check the map before any row is run (module documentation).
    pub fn validate(&self) -> Result<(), MapSpecError> {
        for a in MapAxis::ALL {
            if self.values(a).is_empty() {
                return Err(MapSpecError::EmptyAxis { axis: a });
            }
        }
        let lens = self.lens();
        if let Err(points) = range::product_within(&lens, range::MAX_GRID_POINTS) {
            return Err(MapSpecError::TooManyPoints { points });
        }
        let b = &self.base;
        b.settings.validate().map_err(MapSpecError::BaseSettings)?;
        for a in MapAxis::ALL {
            for &value in self.values(a) {
                let mut s: HeadingSettings = b.settings;
                match a {
                    MapAxis::Epsilon => s.epsilon = value,
                    MapAxis::TailLimit => s.tail_limit = value,
                    MapAxis::K1 => s.k1 = value,
                    MapAxis::K2 => s.k2 = value,
                }
                s.validate().map_err(|source| MapSpecError::Setting { axis: a, value, source })?;
            }
        }
        let tail = &self.vehicle.actuators.tail;
        let max = tail.max.min(-tail.min);
        if let Some(&value) = self.tail_limit.iter().find(|&&v| !(v <= max * (1.0 + 1e-12))) {
            return Err(MapSpecError::TailRange { value, max });
        }
        let bad = |field, value, allowed| Err(MapSpecError::Request { field, value, allowed });
        if !(b.duration > 0.0 && b.duration <= 1e6) {
            return bad("duration", b.duration, "more than 0 and at most 1e6 s");
        }
        if !(b.period > 0.0 && b.period.is_finite() && b.duration / b.period <= 1e7) {
            return bad("period", b.period, "positive, and at most 1e7 controller ticks in the run");
        }
        if let Some(lag) = b.servo_lag {
            if !(0.0..=10.0).contains(&lag) {
                return bad("servo_lag", lag, "from 0 to 10 s");
            }
        }
        let regime: &RegimeSettings = &b.regime;
        regime.validate()?;
        if b.duration < regime.window {
            return Err(super::regime::RegimeError::RunShorterThanWindow { duration: b.duration, window: regime.window }.into());
        }
        glide_equilibrium(&Model::new(self.vehicle), b.m0, b.r_p1, b.settings.reference).map_err(|source| MapSpecError::Equilibrium { m0: b.m0, r_p1: b.r_p1, source })?;
        Ok(())
    }

    /// Every input that determines the rows, as text (a checkpoint's identity).
    pub fn fingerprint(&self) -> String {
        format!(
            "heading regime map v1; vehicle {:?}; base {:?}; epsilon {:?}; tail_limit {:?}; k1 {:?}; k2 {:?}",
            self.vehicle, self.base, self.epsilon, self.tail_limit, self.k1, self.k2
        )
    }
}

/// The grid indices of row `i` for axes of `lens` values (last fastest).
fn grid_index(lens: &[usize; 4], i: u64) -> [usize; 4] {
    let mut rem = i;
    let mut ix = [0usize; 4];
    for k in (0..4).rev() {
        let n = lens[k].max(1) as u64;
        ix[k] = (rem % n) as usize;
        rem /= n;
    }
    ix
}

/// The fastest converged run of a map.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FastestRun {
    pub index: u64,
    pub epsilon_rad_s: f64,
    pub tail_limit_deg: f64,
    pub k1: f64,
    pub k2: f64,
    pub settling_time_s: f64,
}

/// The tally of a regime map: the runs per regime, and the fastest converged run.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RegimeSummary {
    pub runs: u64,
    pub converged: u64,
    pub steady_offset: u64,
    pub limit_cycle: u64,
    pub diverged: u64,
    pub not_settled: u64,
    pub failed: u64,
    /// The converged run that settled first (the lowest index among equals); `None` (JSON
    /// null) if none converged.
    pub fastest: Option<FastestRun>,
}

impl RegimeSummary {
    /// The runs of a regime.
    pub fn count(&self, t: RegimeTag) -> u64 {
        match t {
            RegimeTag::Converged => self.converged,
            RegimeTag::SteadyOffset => self.steady_offset,
            RegimeTag::LimitCycle => self.limit_cycle,
            RegimeTag::Diverged => self.diverged,
            RegimeTag::NotSettled => self.not_settled,
            RegimeTag::Failed => self.failed,
        }
    }
    /// `k` as a percentage of the runs.
    pub fn percent(&self, k: u64) -> f64 {
        100.0 * k as f64 / self.runs.max(1) as f64
    }
}

/// A sink counting the regimes of a map's rows.
#[derive(Debug, Clone, Default)]
pub struct RegimeTally {
    counts: [u64; 6],
    fastest: Option<FastestRun>,
}

impl RegimeTally {
    pub fn add(&mut self, r: &RegimeRow) {
        self.counts[r.regime.code() as usize] += 1;
        if let (RegimeTag::Converged, Some(t)) = (r.regime, r.settling_time_s) {
            if self.fastest.is_none_or(|f| t < f.settling_time_s) {
                self.fastest = Some(FastestRun { index: r.index, epsilon_rad_s: r.epsilon_rad_s, tail_limit_deg: r.tail_limit_deg, k1: r.k1, k2: r.k2, settling_time_s: t });
            }
        }
    }
    pub fn summary(&self) -> RegimeSummary {
        let c = self.counts;
        RegimeSummary {
            runs: c.iter().sum(),
            converged: c[0],
            steady_offset: c[1],
            limit_cycle: c[2],
            diverged: c[3],
            not_settled: c[4],
            failed: c[5],
            fastest: self.fastest,
        }
    }
}

impl Sink<RegimeRow> for RegimeTally {
    fn write_block(&mut self, _first: u64, rows: &[RegimeRow]) -> Result<(), RunnerError> {
        rows.iter().for_each(|r| self.add(r));
        Ok(())
    }
}

/// The summary of the rows of a regime map.
pub fn summarize(rows: &[RegimeRow]) -> RegimeSummary {
    let mut t = RegimeTally::default();
    rows.iter().for_each(|r| t.add(r));
    t.summary()
}

/// The regime of every grid point, kept for the heat map (one byte a point), filled from the
/// rows as they arrive.
#[derive(Debug, Clone, PartialEq)]
pub struct RegimeGrid {
    lens: [usize; 4],
    /// Display values of each axis.
    axes: [Vec<f64>; 4],
    /// Regime codes by row index; 255 where no row has arrived.
    codes: Vec<u8>,
}

/// One panel of a faceted regime map: the regimes over axes `x` (horizontal) and `y`, at
/// the grid values `fixed` of the other two axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Facet {
    pub x: MapAxis,
    pub y: MapAxis,
    /// The other axes and their grid indices.
    pub fixed: Vec<(MapAxis, usize)>,
    pub nx: usize,
    pub ny: usize,
    /// `cells[iy * nx + ix]`; `None` where no row has arrived.
    pub cells: Vec<Option<RegimeTag>>,
}

/// Why a regime grid cannot be made or faceted.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GridError {
    #[error("a regime heat map keeps every point: the grid has {points} points, at most {max} can be drawn")]
    TooLarge { points: u64, max: u64 },
    #[error("the two axes of the panels must differ (both {})", .0.name())]
    SameAxis(MapAxis),
    #[error("{} is fixed at grid index {index}, but has {len} values", axis.name())]
    FixedIndex { axis: MapAxis, index: usize, len: usize },
    #[error("{} is an axis of the panels and cannot be fixed", .0.name())]
    FixedPanelAxis(MapAxis),
}

impl RegimeGrid {
    /// The most points a grid keeps.
    pub const MAX_POINTS: u64 = 4_000_000;

    pub fn new(map: &RegimeMap) -> Result<Self, GridError> {
        let points = map.len();
        if points > Self::MAX_POINTS {
            return Err(GridError::TooLarge { points, max: Self::MAX_POINTS });
        }
        let axes = MapAxis::ALL.map(|a| map.values(a).iter().map(|v| v * a.display_factor()).collect());
        Ok(RegimeGrid { lens: map.lens(), axes, codes: vec![u8::MAX; points as usize] })
    }
    /// The display values of an axis.
    pub fn axis(&self, a: MapAxis) -> &[f64] {
        &self.axes[a.index()]
    }
    /// The regime at grid indices `ix` (ε, tail limit, k1, k2), if its row has arrived.
    pub fn at(&self, ix: [usize; 4]) -> Option<RegimeTag> {
        let i = ix.iter().zip(&self.lens).fold(0usize, |n, (&k, &len)| n * len + k);
        self.codes.get(i).and_then(|&c| RegimeTag::from_code(c))
    }
    /// The panels over `x`, `y`: one per combination of the grid values of the other two
    /// axes (the slower-varying first, then the faster), except those given a single grid
    /// index in `fixed`.
    pub fn facets(&self, x: MapAxis, y: MapAxis, fixed: &[(MapAxis, usize)]) -> Result<Vec<Facet>, GridError> {
        if x == y {
            return Err(GridError::SameAxis(x));
        }
        for &(axis, index) in fixed {
            if axis == x || axis == y {
                return Err(GridError::FixedPanelAxis(axis));
            }
            if index >= self.lens[axis.index()] {
                return Err(GridError::FixedIndex { axis, index, len: self.lens[axis.index()] });
            }
        }
        let others: Vec<MapAxis> = MapAxis::ALL.into_iter().filter(|a| *a != x && *a != y).collect();
        let choices = |a: MapAxis| -> Vec<usize> {
            match fixed.iter().rev().find(|f| f.0 == a) {
                Some(&(_, k)) => vec![k],
                None => (0..self.lens[a.index()]).collect(),
            }
        };
        let (nx, ny) = (self.lens[x.index()], self.lens[y.index()]);
        let mut out = Vec::new();
        for i in choices(others[0]) {
            for j in choices(others[1]) {
                let mut ix = [0usize; 4];
                ix[others[0].index()] = i;
                ix[others[1].index()] = j;
                let mut cells = Vec::with_capacity(nx * ny);
                for iy in 0..ny {
                    for jx in 0..nx {
                        ix[y.index()] = iy;
                        ix[x.index()] = jx;
                        cells.push(self.at(ix));
                    }
                }
                out.push(Facet { x, y, fixed: vec![(others[0], i), (others[1], j)], nx, ny, cells });
            }
        }
        Ok(out)
    }
}

impl Sink<RegimeRow> for RegimeGrid {
    fn write_block(&mut self, _first: u64, rows: &[RegimeRow]) -> Result<(), RunnerError> {
        for r in rows {
            if let Some(c) = self.codes.get_mut(r.index as usize) {
                *c = r.regime.code();
            }
        }
        Ok(())
    }
}

fn checked(map: &RegimeMap) -> Result<(), RunnerError> {
    map.validate().map_err(|e| RunnerError::Spec(SpecError::from(e)))
}

/// Run the map in memory: every row into `sink`, in index order, in blocks of `block` rows.
pub fn run(map: &RegimeMap, sink: &mut (impl Sink<RegimeRow> + ?Sized), progress: &mut (impl Progress + ?Sized), block: u64) -> Result<RegimeSummary, RunnerError> {
    checked(map)?;
    let mut tally = RegimeTally::default();
    runner::run(map.len(), block, |i| map.row(i), &mut (&mut tally, sink), progress)?;
    Ok(tally.summary())
}

/// Run the map into the file `out` (CSV, or Parquet with the `parquet` feature) with
/// checkpoints and resume ([`run_to_file`]), and into `sink`; the summary when complete.
/// `fingerprint` is [`RegimeMap::fingerprint`] (or more).
pub fn run_to(map: &RegimeMap, out: &std::path::Path, fingerprint: &str, sink: &mut (impl Sink<RegimeRow> + ?Sized), progress: &mut (impl Progress + ?Sized), options: &FileOptions) -> Result<Ran<RegimeSummary>, RunnerError> {
    checked(map)?;
    let mut tally = RegimeTally::default();
    let job = FileJob { out, fingerprint, rows: map.len(), layout: &() };
    Ok(match run_to_file(&job, |i| map.row(i), &mut (&mut tally, sink), progress, options)? {
        Finished::Complete => Ran::Complete(tally.summary()),
        Finished::Stopped { rows } => Ran::Stopped { rows },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_print_and_read_back_with_empty_cells() {
        let r = RegimeRow {
            index: 7,
            epsilon_rad_s: 0.1,
            tail_limit_deg: 15.000000000000002,
            k1: 30.0,
            k2: 0.8,
            regime: RegimeTag::LimitCycle,
            settling_time_s: None,
            steady_error_deg: None,
            amplitude_deg: Some(11.2),
            period_s: Some(3.25),
            saturated_share: Some(0.9),
            final_error_deg: Some(-3.0),
            peak_error_deg: Some(30.0),
        };
        let mut s = String::new();
        r.write_csv(&mut s);
        assert_eq!(s, "7,0.1,15.000000000000002,30.0,0.8,limit_cycle,,,11.2,3.25,0.9,-3.0,30.0");
        assert_eq!(RegimeRow::parse_csv(&(), &s), Ok(r));
        assert_eq!(RegimeRow::columns(&()).len(), s.split(',').count());
        let mut v = Vec::new();
        r.write_values(&mut v);
        assert_eq!(v.len(), COLUMNS.len());
        assert_eq!(v[5], 2.0);
        assert!(v[6].is_nan());
        let e = RegimeRow::parse_csv(&(), "7,0.1,15,30,0.8,wobbly,,,1,1,1,1,1").unwrap_err();
        assert_eq!(e.to_string(), "column 5: \"wobbly\" is not a regime tag");
        assert!(RegimeRow::parse_csv(&(), "7,0.1,15,30,0.8,failed,,,,,,").is_err());
    }

    #[test]
    fn grid_indices_run_k2_fastest_and_tags_round_trip() {
        assert_eq!(grid_index(&[2, 3, 4, 5], 0), [0, 0, 0, 0]);
        assert_eq!(grid_index(&[2, 3, 4, 5], 1), [0, 0, 0, 1]);
        assert_eq!(grid_index(&[2, 3, 4, 5], 5), [0, 0, 1, 0]);
        assert_eq!(grid_index(&[2, 3, 4, 5], 119), [1, 2, 3, 4]);
        for t in RegimeTag::ALL {
            assert_eq!(RegimeTag::from_code(t.code()), Some(t));
            assert_eq!(RegimeTag::from_name(t.name()), Some(t));
        }
        assert_eq!(MapAxis::from_name("tail_limit"), Some(MapAxis::TailLimit));
        assert_eq!(MapAxis::from_name("epsilon_rad_s"), Some(MapAxis::Epsilon));
        assert_eq!(MapAxis::from_name("k3"), None);
    }
}
