//! The two-parameter picture (issue 11): fold and Hopf curves of steady spirals traced in
//! the plane of two controls (e.g. m0 and the tail angle δ at fixed r_p1), the
//! codimension-two points on them (cusps, Bogdanov–Takens and zero-Hopf points), and the
//! map of regions with no spiral, one stable spiral, coexisting spirals or only unstable
//! ones, which those curves bound.
//!
//! ```text
//! one-parameter branch in q at each grid p ──special points──▶ seeds
//!    seeds ──systems::{FoldSystem, HopfSystem} + arclength──▶ curves (codim-2 points, typed ends)
//!    branch crossings at each grid q ──▶ cells (spirals, stable, class)
//! ```

pub mod curve;
pub mod record;
pub mod region;
pub mod systems;

pub use curve::{curve, fold_curve, hopf_curve, Bounds, Codim2Kind, Codim2Point, Curve, CurveEnd, CurveKind, CurvePoint, Seed};
pub use record::{CellRow, CurveRow};
pub use region::{region_map, RegionCell, RegionClass, RegionColumn, RegionMap, RegionRequest, UnexplainedChange};
pub use systems::Plane;
