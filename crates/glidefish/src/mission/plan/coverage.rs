//! Coverage (§10.2): a lake or river polygon sampled at a horizontal and a vertical
//! resolution by a boustrophedon (lawn-mower) grid of stations, each column sampled either
//! by a spiral at the station or by yos that join the stations of a row; both plans are made
//! and the one with the lower energy per sample is chosen.
//!
//! **Stations.** Rows run along the longer side of the polygon's bounding box, `horizontal`
//! apart, and stations along each row `horizontal` apart, at the centres of the grid's cells;
//! those inside the polygon (even–odd rule) are kept. Every other row is reversed, so the
//! order is a boustrophedon.
//!
//! **Spiral plan.** At each station: a surface swim to it, a spiral down and up to the
//! surface. **Yo plan.** Along each row, between consecutive stations, one yo (dive, climb to
//! the surface) at the glide angle whose planned yo to the usable depth spans the spacing
//! ([`super::glide_angle_for_travel`]; about tan ξ = 2 d / horizontal), followed by a
//! surface swim that closes what the yo leaves (the overshoot correction, the current); between
//! rows a surface swim. In both, the depth `d` triggering the inflection is the water depth
//! less the clearance less the overshoot the planner predicts while the pump reverses.
//!
//! **A sample** is one layer of height `vertical` crossed by one monotone pass (a glide or
//! a spiral, down or up): the resolution the survey asks for. The sensor's own records
//! (rate × time under water) are reported as well.

use super::{make_plan, PlanError, PlanOptions, PlanReport};
use crate::dynamics::Controls;
use crate::mission::spec::{GlideChoice, Leg, Mission, Motion, Plan, Point, SpiralChoice, Station, Target};
use crate::vehicle::Vehicle;

/// What to cover.
#[derive(Debug, Clone, PartialEq)]
pub struct CoverageRequest {
    /// The polygon (local frame), simple, at least 3 vertices, either orientation.
    pub polygon: Vec<Point>,
    /// Horizontal resolution: the station spacing (m).
    pub horizontal: f64,
    /// Vertical resolution: the layer height (m).
    pub vertical: f64,
    /// The water depth everywhere in the polygon (m).
    pub water_depth: f64,
}

/// Why a coverage plan could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CoverageError {
    #[error("area: the polygon has {0} vertices; it needs at least 3")]
    TooFewVertices(usize),
    #[error("area: vertex {} is not finite", .0 + 1)]
    NotFinite(usize),
    #[error("area: edges {} and {} cross: the polygon must be simple", .0 + 1, .1 + 1)]
    SelfIntersecting(usize, usize),
    #[error("area: the polygon encloses no area")]
    Degenerate,
    #[error("resolution.{field} = {value} m is not allowed: {allowed}")]
    Resolution { field: &'static str, value: f64, allowed: &'static str },
    #[error("water depth {water_depth} m less the clearance {clearance} m leaves less than one layer of {vertical} m")]
    TooShallow { water_depth: f64, clearance: f64, vertical: f64 },
    #[error("a {spacing} m grid over the polygon's {north} m × {east} m bounding box has more than {MAX_CELLS} cells: coarsen resolution.horizontal")]
    TooManyCells { spacing: f64, north: f64, east: f64 },
    #[error("no station of the {spacing} m grid falls inside the polygon")]
    NoStation { spacing: f64 },
    #[error("{method} plan: {source}")]
    Plan { method: &'static str, source: PlanError },
    #[error("{method} plan: no candidate motion could be planned; the last error: {source}")]
    NoCandidate { method: &'static str, source: PlanError },
}

/// The most grid cells a coverage plan lays out (a bound against a runaway plan).
pub const MAX_CELLS: usize = 100_000;

/// Which way the columns are sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum Method {
    Spiral,
    Yo,
}

/// One coverage plan.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct CoveragePlan {
    pub method: Method,
    /// The descending motion's controls (the ascent mirrors m0, r_p1).
    pub controls: Controls,
    /// For the yo plan: glide angle (rad) and speed (m/s).
    pub glide_path: Option<(f64, f64)>,
    /// The inflection depth (m).
    pub depth: f64,
    pub report: PlanReport,
    /// Layer samples (see the module text).
    pub samples: u64,
    /// Sensor records under water (rate × time).
    pub records: u64,
    /// Total energy / samples (J).
    pub energy_per_sample: f64,
}

/// Both plans over the same stations, and the choice.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Coverage {
    pub stations: Vec<Point>,
    /// The stations of each row, in visiting order (indices into `stations`).
    pub rows: Vec<Vec<usize>>,
    pub spiral: CoveragePlan,
    pub yo: CoveragePlan,
    /// The plan with the lower energy per sample.
    pub chosen: Method,
}

impl Coverage {
    pub fn chosen_plan(&self) -> &CoveragePlan {
        match self.chosen {
            Method::Spiral => &self.spiral,
            Method::Yo => &self.yo,
        }
    }
}

/// Whether `p` lies inside `polygon` (even–odd rule).
pub fn contains(polygon: &[Point], p: &Point) -> bool {
    let n = polygon.len();
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (polygon[i], polygon[j]);
        if (a.north > p.north) != (b.north > p.north) {
            let east = a.east + (p.north - a.north) * (b.east - a.east) / (b.north - a.north);
            if p.east < east {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

fn cross(o: &Point, a: &Point, b: &Point) -> f64 {
    (a.north - o.north) * (b.east - o.east) - (a.east - o.east) * (b.north - o.north)
}

fn segments_cross(p1: &Point, p2: &Point, q1: &Point, q2: &Point) -> bool {
    let d1 = cross(q1, q2, p1);
    let d2 = cross(q1, q2, p2);
    let d3 = cross(p1, p2, q1);
    let d4 = cross(p1, p2, q2);
    (d1 * d2 < 0.0) && (d3 * d4 < 0.0)
}

/// Check that the polygon is usable: ≥ 3 finite vertices, simple, with area.
pub fn check_polygon(polygon: &[Point]) -> Result<(), CoverageError> {
    let n = polygon.len();
    if n < 3 {
        return Err(CoverageError::TooFewVertices(n));
    }
    if let Some(i) = polygon.iter().position(|p| !(p.north.is_finite() && p.east.is_finite())) {
        return Err(CoverageError::NotFinite(i));
    }
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue; // neighbours through the closing edge
            }
            if segments_cross(&polygon[i], &polygon[(i + 1) % n], &polygon[j], &polygon[(j + 1) % n]) {
                return Err(CoverageError::SelfIntersecting(i, j));
            }
        }
    }
    let area: f64 = (0..n).map(|i| cross(&Point::default(), &polygon[i], &polygon[(i + 1) % n])).sum::<f64>() / 2.0;
    if !(area.abs() > 0.0) {
        return Err(CoverageError::Degenerate);
    }
    Ok(())
}

/// The boustrophedon grid of stations inside `polygon` at `spacing`: (stations in visiting
/// order, the rows as index lists).
pub fn boustrophedon(polygon: &[Point], spacing: f64) -> (Vec<Point>, Vec<Vec<usize>>) {
    let (mut n0, mut n1, mut e0, mut e1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for p in polygon {
        n0 = n0.min(p.north);
        n1 = n1.max(p.north);
        e0 = e0.min(p.east);
        e1 = e1.max(p.east);
    }
    // rows along the longer side
    let rows_along_east = e1 - e0 >= n1 - n0;
    let (across0, across1, along0, along1) = if rows_along_east { (n0, n1, e0, e1) } else { (e0, e1, n0, n1) };
    let count = |a: f64, b: f64| (((b - a) / spacing).floor() as usize).max(1);
    let (n_rows, n_cols) = (count(across0, across1), count(along0, along1));
    // centre the grid in the box
    let off_across = across0 + 0.5 * ((across1 - across0) - (n_rows as f64 - 1.0) * spacing);
    let off_along = along0 + 0.5 * ((along1 - along0) - (n_cols as f64 - 1.0) * spacing);
    let mut stations = Vec::new();
    let mut rows = Vec::new();
    for r in 0..n_rows {
        let across = off_across + r as f64 * spacing;
        let mut row: Vec<Point> = (0..n_cols)
            .map(|c| {
                let along = off_along + c as f64 * spacing;
                if rows_along_east { Point::new(across, along) } else { Point::new(along, across) }
            })
            .filter(|p| contains(polygon, p))
            .collect();
        if row.is_empty() {
            continue;
        }
        if rows.len() % 2 == 1 {
            row.reverse();
        }
        let first = stations.len();
        stations.extend(row);
        rows.push((first..stations.len()).collect());
    }
    (stations, rows)
}

/// Layer samples of a plan: for each glide or spiral, the layers of height `vertical` its
/// depth interval covers whole.
pub fn layer_samples(plan: &Plan, vertical: f64) -> u64 {
    plan.segments
        .iter()
        .filter(|s| matches!(s.motion, Motion::Glide { .. } | Motion::Spiral { .. }))
        .map(|s| {
            let (a, b) = (s.start_depth.min(s.end_depth), s.start_depth.max(s.end_depth));
            let eps = 1e-9 * vertical;
            let first = ((a - eps) / vertical).ceil().max(0.0);
            let last = ((b + eps) / vertical).floor();
            (last - first).max(0.0) as u64
        })
        .sum()
}

/// The descending spirals tried by the spiral plan (the ascent mirrors m0 and r_p1).
pub const SPIRAL_CANDIDATES: [(f64, f64, f64); 6] = [
    (0.020, 0.006, 45.0),
    (0.030, 0.006, 45.0),
    (0.050, 0.006, 45.0),
    (0.030, 0.006, 30.0),
    (0.030, 0.006, 60.0),
    (0.030, 0.010, 45.0),
];

/// The glide speeds tried by the yo plan (m/s).
pub const YO_SPEEDS: [f64; 5] = [0.1, 0.15, 0.2, 0.25, 0.3];

/// Plan the coverage of `req` with the vehicle, limits, sensor, current and start of `base`
/// (its stations and legs are ignored), by spirals and by yos.
pub fn plan_coverage(base: &Mission, vehicle: &Vehicle, req: &CoverageRequest, opts: &PlanOptions) -> Result<Coverage, CoverageError> {
    check_polygon(&req.polygon)?;
    for (field, value) in [("horizontal", req.horizontal), ("vertical", req.vertical)] {
        if !(value > 0.0 && value.is_finite()) {
            return Err(CoverageError::Resolution { field, value, allowed: "a resolution must be positive" });
        }
    }
    let usable = req.water_depth - opts.clearance;
    if !(usable >= req.vertical) {
        return Err(CoverageError::TooShallow { water_depth: req.water_depth, clearance: opts.clearance, vertical: req.vertical });
    }
    let (n0, n1) = req.polygon.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.north), b.max(p.north)));
    let (e0, e1) = req.polygon.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.east), b.max(p.east)));
    let cells = ((n1 - n0) / req.horizontal + 1.0) * ((e1 - e0) / req.horizontal + 1.0);
    if !(cells <= MAX_CELLS as f64) {
        return Err(CoverageError::TooManyCells { spacing: req.horizontal, north: n1 - n0, east: e1 - e0 });
    }
    let (points, rows) = boustrophedon(&req.polygon, req.horizontal);
    if points.is_empty() {
        return Err(CoverageError::NoStation { spacing: req.horizontal });
    }
    let mut mission = base.clone();
    mission.stations = points
        .iter()
        .enumerate()
        .map(|(k, p)| Station { name: format!("C{}", k + 1), position: *p, geo: None, sampling_depths: vec![], water_depth: req.water_depth })
        .collect();

    // spirals
    let mut best: Option<CoveragePlan> = None;
    let mut last_err = None;
    for (m0, r_p1, tail) in SPIRAL_CANDIDATES {
        let u = Controls::new(m0, r_p1, tail.to_radians());
        let legs = |d: f64| -> Vec<Leg> {
            (0..points.len())
                .flat_map(|k| [Leg::Swim { to: Target::Station(k), speed: None }, Leg::Spiral { at: Some(Target::Station(k)), down_to: d, up_to: 0.0, spiral: SpiralChoice::Controls(u) }])
                .collect()
        };
        match candidate(&mut mission, vehicle, opts, req, legs, Method::Spiral, u, None) {
            Ok(c) => {
                if best.as_ref().is_none_or(|b| c.energy_per_sample < b.energy_per_sample) {
                    best = Some(c);
                }
            }
            Err(e) => last_err = Some(e),
        }
    }
    let spiral = best.ok_or_else(|| CoverageError::NoCandidate { method: "spiral", source: last_err.clone().expect("a candidate failed") })?;

    // yos
    let mut best: Option<CoveragePlan> = None;
    for speed in YO_SPEEDS {
        // the yo spans the spacing (transitions included; 2 d / tan ξ without them)
        let xi = match super::glide_angle_for_travel(base, vehicle, usable, 0.0, speed, req.horizontal, opts) {
            Ok((xi, _)) => xi,
            Err(_) => (2.0 * usable / req.horizontal).atan(),
        };
        let legs = |d: f64| -> Vec<Leg> {
            let mut legs = Vec::new();
            for row in &rows {
                legs.push(Leg::Swim { to: Target::Station(row[0]), speed: None });
                for w in row.windows(2) {
                    legs.push(Leg::Yo { towards: Some(Target::Station(w[1])), dive_to: d, climb_to: 0.0, cycles: 1, glide: GlideChoice::Path { glide_angle: xi, speed } });
                    legs.push(Leg::Swim { to: Target::Station(w[1]), speed: None });
                }
            }
            legs
        };
        match candidate(&mut mission, vehicle, opts, req, legs, Method::Yo, Controls::new(0.0, 0.0, 0.0), Some((xi, speed))) {
            Ok(c) => {
                if best.as_ref().is_none_or(|b| c.energy_per_sample < b.energy_per_sample) {
                    best = Some(c);
                }
            }
            Err(e) => last_err = Some(e),
        }
    }
    let yo = best.ok_or_else(|| CoverageError::NoCandidate { method: "yo", source: last_err.expect("a candidate failed") })?;
    let chosen = if yo.energy_per_sample < spiral.energy_per_sample { Method::Yo } else { Method::Spiral };
    Ok(Coverage { stations: points, rows, spiral, yo, chosen })
}

/// Plan one candidate: first with the inflection at the usable depth, then again with it
/// raised by the predicted overshoot (the plan is linear in it).
#[allow(clippy::too_many_arguments)]
fn candidate(
    mission: &mut Mission,
    vehicle: &Vehicle,
    opts: &PlanOptions,
    req: &CoverageRequest,
    legs: impl Fn(f64) -> Vec<Leg>,
    method: Method,
    controls: Controls,
    glide_path: Option<(f64, f64)>,
) -> Result<CoveragePlan, PlanError> {
    let usable = req.water_depth - opts.clearance;
    mission.legs = legs(usable);
    let first = make_plan(mission, vehicle, opts)?;
    let overshoot = (first.deepest - usable).max(0.0);
    let depth = usable - overshoot;
    if !(depth >= req.vertical) {
        return Err(PlanError::InvalidLeg { leg: 0, field: "down_to", value: depth, allowed: "the overshoot at the inflection leaves less than one layer" });
    }
    mission.legs = legs(depth);
    let report = make_plan(mission, vehicle, opts)?;
    // the first steady motion's controls (the descent's)
    let controls = report
        .plan
        .segments
        .iter()
        .find_map(|s| match s.motion {
            Motion::Glide { controls, .. } | Motion::Spiral { controls, .. } => Some(controls),
            _ => None,
        })
        .unwrap_or(controls);
    let samples = layer_samples(&report.plan, req.vertical);
    let records = report.bins.iter().map(|b| b.samples()).sum();
    let energy_per_sample = report.plan.energy.total() / (samples.max(1) as f64);
    Ok(CoveragePlan { method, controls, glide_path, depth, report, samples, records, energy_per_sample })
}
