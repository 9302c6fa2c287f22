//! The ambient current v_c(z, t) (inertial frame, m/s; x north, y east, z down) as a
//! validated value: still water, a uniform constant current, a depth profile (shear), a time
//! series, or a tidal sinusoid.
//!
//! The model's state keeps v, the body velocity *relative to the local water*
//! (v = Rᵀ(ṗ − v_c(z, t)), z the depth of the body's origin, the centre of buoyancy). Then
//! ṗ = R v + v_c(z, t) replaces (3.2), and the water's acceleration along the body's path,
//!
//! ```text
//! a_c = d/dt v_c(z(t), t) = ∂v_c/∂t + (∂v_c/∂z)·ż,      ż = (R v)₃ + v_c,₃
//! ```
//!
//! enters (3.4)–(3.5) as an apparent gravity: g·Rᵀk becomes Rᵀ(g k − a_c) in both. For a
//! uniform flow v_c(t) this is exact (within the model's quasi-steady hydrodynamics). In the
//! frame translating with the water the fluid is at rest at infinity and every mass element
//! feels the inertial force −a_c; the fluid's extra body force −ρ a_c is a gradient and
//! becomes a pressure −ρ a_c·x, whose integral over the hull is the Froude–Krylov force
//! m_f·a_c acting at the centre of buoyancy (no moment about it). In the body's translation
//! the inertial force on the vehicle's mass m_v, the Froude–Krylov force and the added-mass
//! reaction M_a·a_c of (Du/Dt − dV/dt) against the body's own inertia (m_v + M_a)·a_c leave
//!
//! ```text
//! M v̇ = M v × ω + m0 Rᵀ(g k − a_c) + F_ext                                  (3.4 in a current)
//! J ω̇ = J ω × ω + M v × v + T_ext + (m_w r_w + m̄ r_p) × Rᵀ(g k − a_c)      (3.5 in a current)
//! ```
//!
//! (m0 = m_v − m_f), and the hydrodynamic loads F_ext, T_ext and the Munk moment M v × v depend
//! on the relative velocity only, as in still water. A neutrally buoyant body whose mass centre
//! is its centre of buoyancy (m0 = 0, m_w r_w + m̄ r_p = 0) is carried by any uniform flow.
//!
//! For a depth profile the same form is used with the along-path rate a_c. Neglected then:
//! - the difference between the fluid's material acceleration Du/Dt = ∂v_c/∂t + v_c,₃ ∂v_c/∂z
//!   and the along-path rate a_c, which adds −(m_f + M_a)·(ż − v_c,₃)·∂v_c/∂z, of the same order
//!   as the next item (both ∝ m_f |v| |∂v_c/∂z|), so neither is kept;
//! - the shear-induced lift and moment (Auton's lift C_L m_f (v_c − V) × (∇ × v_c)) and any
//!   effect of the flow's vorticity ω_c = ∇ × v_c on the rotation (the body rate is not taken
//!   relative to ½ω_c);
//! - the variation of the current across the body's length (the loads use the relative
//!   velocity at the origin only): a moment ∝ ∂v_c/∂z times the hull's length, and the
//!   curvature of the profile;
//! - the jump of ∂v_c/∂z at a profile knot is taken as it comes (the integrator's step
//!   control resolves it; the velocity itself is continuous).
//!
//! A horizontally uniform flow must be divergence-free, so the down component of a depth
//! profile cannot vary with depth (∂w/∂z = 0): a profile's rows share one v_down.

use std::f64::consts::PI;

/// The largest current speed a simulation accepts (m/s): far beyond any ocean current, so a
/// larger value is a units mistake.
pub const MAX_CURRENT: f64 = 10.0;

/// The most rows of a current table (a profile or a time series).
pub const MAX_ROWS: usize = 10_000;

/// What a table's first column is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum Axis {
    /// Depth z (m, positive down).
    Depth,
    /// Time t (s).
    Time,
}

impl Axis {
    fn describe(self) -> (&'static str, &'static str) {
        match self {
            Axis::Depth => ("depth", "m"),
            Axis::Time => ("time", "s"),
        }
    }
}

/// Why a current was refused. `row` counts from 0.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CurrentError {
    #[error("a current table needs at least one row")]
    Empty,
    #[error("{rows} rows; at most {MAX_ROWS} allowed")]
    TooManyRows { rows: usize },
    #[error("row {row}: {} = {value} {}: must be finite", axis.describe().0, axis.describe().1)]
    NonFiniteKey { row: usize, axis: Axis, value: f64 },
    #[error("row {row}: {} must increase strictly: {value} {} follows {previous} {}", axis.describe().0, axis.describe().1, axis.describe().1)]
    NotIncreasing { row: usize, axis: Axis, value: f64, previous: f64 },
    #[error("row {row}: velocity {velocity:?} m/s: each component finite and a speed of at most {MAX_CURRENT} m/s")]
    TooFast { row: usize, velocity: [f64; 3] },
    #[error("current {velocity:?} m/s: each component finite and a speed of at most {MAX_CURRENT} m/s")]
    UniformTooFast { velocity: [f64; 3] },
    #[error("row {row}: v_down = {value} m/s differs from row 0's {first} m/s; a depth profile's down component cannot vary with depth (a horizontally uniform flow is divergence-free: ∂w/∂z = 0)")]
    VerticalShear { row: usize, value: f64, first: f64 },
    #[error("tide: {field} = {value}: {allowed}")]
    Tide { field: &'static str, value: f64, allowed: String },
}

fn speed(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn check_speed(v: &[f64; 3]) -> bool {
    speed(v) <= MAX_CURRENT
}

/// A table key → velocity, interpolated linearly and held constant beyond its ends.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Table {
    axis: Axis,
    rows: Vec<(f64, [f64; 3])>,
}

impl Table {
    /// A validated table: keys finite and strictly increasing, velocities finite with a speed
    /// of at most [`MAX_CURRENT`], 1 to [`MAX_ROWS`] rows; a depth profile's v_down the same in
    /// every row.
    pub fn new(axis: Axis, rows: Vec<(f64, [f64; 3])>) -> Result<Self, CurrentError> {
        if rows.is_empty() {
            return Err(CurrentError::Empty);
        }
        if rows.len() > MAX_ROWS {
            return Err(CurrentError::TooManyRows { rows: rows.len() });
        }
        for (row, &(key, velocity)) in rows.iter().enumerate() {
            if !key.is_finite() {
                return Err(CurrentError::NonFiniteKey { row, axis, value: key });
            }
            if row > 0 && !(key > rows[row - 1].0) {
                return Err(CurrentError::NotIncreasing { row, axis, value: key, previous: rows[row - 1].0 });
            }
            if !check_speed(&velocity) {
                return Err(CurrentError::TooFast { row, velocity });
            }
            if axis == Axis::Depth && velocity[2] != rows[0].1[2] {
                return Err(CurrentError::VerticalShear { row, value: velocity[2], first: rows[0].1[2] });
            }
        }
        Ok(Table { axis, rows })
    }

    pub fn axis(&self) -> Axis {
        self.axis
    }

    /// The rows (key, velocity), SI.
    pub fn rows(&self) -> &[(f64, [f64; 3])] {
        &self.rows
    }

    /// The segment [i, i+1] holding `x` (right-continuous: a knot belongs to the segment it
    /// starts), or `None` beyond the ends.
    #[inline]
    fn segment(&self, x: f64) -> Option<usize> {
        let r = &self.rows;
        if r.len() < 2 || x < r[0].0 || x >= r[r.len() - 1].0 {
            return None;
        }
        // the first knot beyond x (bisection: a profile may have many rows)
        let j = r.partition_point(|&(k, _)| k <= x);
        Some(j - 1)
    }

    /// The velocity at `x` (linear between rows, the end rows' values beyond them).
    #[inline]
    pub fn at(&self, x: f64) -> [f64; 3] {
        let r = &self.rows;
        match self.segment(x) {
            Some(i) => {
                let ((x0, v0), (x1, v1)) = (r[i], r[i + 1]);
                let s = (x - x0) / (x1 - x0);
                std::array::from_fn(|c| v0[c] + s * (v1[c] - v0[c]))
            }
            None if x < r[0].0 => r[0].1,
            None => r[r.len() - 1].1,
        }
    }

    /// d velocity / d key at `x` (the slope of the segment holding x; 0 beyond the ends).
    #[inline]
    pub fn slope(&self, x: f64) -> [f64; 3] {
        match self.segment(x) {
            Some(i) => {
                let ((x0, v0), (x1, v1)) = (self.rows[i], self.rows[i + 1]);
                std::array::from_fn(|c| (v1[c] - v0[c]) / (x1 - x0))
            }
            None => [0.0; 3],
        }
    }
}

/// A tidal current v_c(t) = mean + amplitude·sin(2π t / period + phase).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Tide {
    /// Mean current (m/s).
    pub mean: [f64; 3],
    /// Amplitude of each component (m/s).
    pub amplitude: [f64; 3],
    /// Period (s): the semi-diurnal M2 tide is 12.42 h.
    pub period: f64,
    /// Phase at t = 0 (rad).
    pub phase: f64,
}

impl Tide {
    /// A validated tide: finite values, period > 0, and |mean| + |amplitude| at most
    /// [`MAX_CURRENT`] (a bound on the speed at every time).
    pub fn new(mean: [f64; 3], amplitude: [f64; 3], period: f64, phase: f64) -> Result<Self, CurrentError> {
        let bound = speed(&mean) + speed(&amplitude);
        if !(bound <= MAX_CURRENT) {
            return Err(CurrentError::Tide {
                field: "amplitude",
                value: speed(&amplitude),
                allowed: format!("|mean| + |amplitude| must be finite and at most {MAX_CURRENT} m/s (|mean| = {} m/s)", speed(&mean)),
            });
        }
        if !(period > 0.0 && period.is_finite()) {
            return Err(CurrentError::Tide { field: "period", value: period, allowed: "must be positive and finite".into() });
        }
        if !phase.is_finite() {
            return Err(CurrentError::Tide { field: "phase", value: phase, allowed: "must be finite".into() });
        }
        Ok(Tide { mean, amplitude, period, phase })
    }

    fn omega(&self) -> f64 {
        2.0 * PI / self.period
    }
}

/// The ambient current, inertial frame (m/s; see the module text for how it enters the model).
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum Current {
    /// Still water.
    #[default]
    Still,
    /// A uniform constant current: exact by Galilean invariance (only ṗ changes).
    Uniform([f64; 3]),
    /// v_c(z): a table depth → velocity ([`Axis::Depth`]).
    Profile(Table),
    /// v_c(t): a table time → velocity ([`Axis::Time`]).
    Series(Table),
    /// v_c(t): a tidal sinusoid.
    Tidal(Tide),
}

impl Current {
    /// A uniform constant current, validated (finite, at most [`MAX_CURRENT`]).
    pub fn uniform(v_c: [f64; 3]) -> Result<Self, CurrentError> {
        if !check_speed(&v_c) {
            return Err(CurrentError::UniformTooFast { velocity: v_c });
        }
        Ok(Current::Uniform(v_c))
    }

    /// A depth profile from rows (depth m, velocity m/s), see [`Table::new`].
    pub fn profile(rows: Vec<(f64, [f64; 3])>) -> Result<Self, CurrentError> {
        Table::new(Axis::Depth, rows).map(Current::Profile)
    }

    /// A time series from rows (time s, velocity m/s), see [`Table::new`].
    pub fn series(rows: Vec<(f64, [f64; 3])>) -> Result<Self, CurrentError> {
        Table::new(Axis::Time, rows).map(Current::Series)
    }

    /// `Some(v_c)` if the current is the same everywhere and always (still water gives 0):
    /// then the model needs nothing but ṗ = R v + v_c.
    #[inline]
    pub fn steady_uniform(&self) -> Option<[f64; 3]> {
        match self {
            Current::Still => Some([0.0; 3]),
            Current::Uniform(v) => Some(*v),
            _ => None,
        }
    }

    /// v_c at depth `z` (m) and time `t` (s).
    #[inline]
    pub fn velocity(&self, t: f64, z: f64) -> [f64; 3] {
        match self {
            Current::Still => [0.0; 3],
            Current::Uniform(v) => *v,
            Current::Profile(tab) => tab.at(z),
            Current::Series(tab) => tab.at(t),
            Current::Tidal(td) => {
                let s = (td.omega() * t + td.phase).sin();
                std::array::from_fn(|i| td.mean[i] + td.amplitude[i] * s)
            }
        }
    }

    /// The water's acceleration along the body's path, a_c = ∂v_c/∂t + (∂v_c/∂z)·ż (m/s²),
    /// at depth `z`, time `t` and depth rate `zdot` (m/s, positive down).
    #[inline]
    pub fn rate_along_path(&self, t: f64, z: f64, zdot: f64) -> [f64; 3] {
        match self {
            Current::Still | Current::Uniform(_) => [0.0; 3],
            Current::Profile(tab) => tab.slope(z).map(|s| s * zdot),
            Current::Series(tab) => tab.slope(t),
            Current::Tidal(td) => {
                let c = td.omega() * (td.omega() * t + td.phase).cos();
                td.amplitude.map(|a| a * c)
            }
        }
    }

    /// The times in (t0, t1) where ∂v_c/∂t jumps (a time series' rows): the integrator stops
    /// on them so that no step straddles one.
    pub fn time_knots_in(&self, t0: f64, t1: f64) -> Vec<f64> {
        match self {
            Current::Series(tab) => tab.rows.iter().map(|r| r.0).filter(|&t| t > t0 && t < t1).collect(),
            _ => Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_interpolate_and_hold_their_ends() {
        let c = Current::profile(vec![(0.0, [0.1, 0.0, 0.0]), (10.0, [0.0, 0.2, 0.0]), (20.0, [0.0, 0.0, 0.0])]).unwrap();
        assert_eq!(c.velocity(0.0, -5.0), [0.1, 0.0, 0.0]);
        assert_eq!(c.velocity(0.0, 25.0), [0.0; 3]);
        let v = c.velocity(0.0, 5.0);
        assert!((v[0] - 0.05).abs() < 1e-15 && (v[1] - 0.1).abs() < 1e-15);
        // right-continuous slope at a knot, zero beyond the ends
        assert_eq!(c.rate_along_path(0.0, 10.0, 1.0), [0.0, -0.02, 0.0]);
        assert_eq!(c.rate_along_path(0.0, 30.0, 1.0), [0.0; 3]);
        assert_eq!(c.rate_along_path(0.0, 5.0, 0.5), [-0.005, 0.01, 0.0]);
    }

    #[test]
    fn bad_tables_are_refused() {
        assert_eq!(Current::series(vec![]), Err(CurrentError::Empty));
        assert!(matches!(Current::series(vec![(1.0, [0.0; 3]), (1.0, [0.0; 3])]), Err(CurrentError::NotIncreasing { row: 1, .. })));
        assert!(matches!(Current::series(vec![(0.0, [0.0; 3]), (1.0, [11.0, 0.0, 0.0])]), Err(CurrentError::TooFast { row: 1, .. })));
        assert!(matches!(Current::series(vec![(f64::NAN, [0.0; 3])]), Err(CurrentError::NonFiniteKey { row: 0, .. })));
        assert!(matches!(Current::profile(vec![(0.0, [0.0; 3]), (5.0, [0.0, 0.0, 0.01])]), Err(CurrentError::VerticalShear { row: 1, .. })));
        let many = (0..=MAX_ROWS).map(|i| (i as f64, [0.0; 3])).collect();
        assert!(matches!(Current::series(many), Err(CurrentError::TooManyRows { .. })));
        assert!(Tide::new([9.0, 0.0, 0.0], [2.0, 0.0, 0.0], 100.0, 0.0).is_err());
        assert!(Tide::new([0.0; 3], [0.1, 0.0, 0.0], 0.0, 0.0).is_err());
    }

    #[test]
    fn the_tide_rate_is_the_derivative_of_its_velocity() {
        let c = Current::Tidal(Tide::new([0.05, 0.0, 0.0], [0.1, -0.05, 0.0], 600.0, 0.3).unwrap());
        let (t, h) = (123.0, 1e-3);
        let (a, b) = (c.velocity(t + h, 0.0), c.velocity(t - h, 0.0));
        let r = c.rate_along_path(t, 0.0, 0.0);
        for i in 0..3 {
            assert!(((a[i] - b[i]) / (2.0 * h) - r[i]).abs() < 1e-9);
        }
    }
}
