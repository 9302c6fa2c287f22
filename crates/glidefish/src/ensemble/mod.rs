//! Ensembles: many independent evaluations (Newton convergence maps §5.2.2, basins of
//! attraction §5.2.4, sweeps), data-parallel and deterministic.
//!
//! Points are numbered 0..n. Point i's inputs are a pure function of i (a grid in mixed
//! radix, or a counter-based random draw from (seed, i)), and its result is a pure function
//! of its inputs, so results do not depend on the number of threads or on how the range is
//! chunked: [`map_range`] returns them in index order.
//!
//! - [`basin`] and [`newton_region`]: one point (a trajectory, a Newton run);
//! - [`basin_map`] and [`region_map`]: the maps, as typed rows ([`basin_map::BasinRow`],
//!   [`region_map::RegionRow`]) with the summary of a basin map;
//! - [`component`]: the components that can be varied, by name;
//! - [`runner`]: blocks evaluated in parallel, rows in index order to sinks (in memory, CSV,
//!   Parquet), progress, and for file output checkpoints and resume (the only file I/O of
//!   the library, in [`runner::file`], [`runner::checkpoint`] and [`runner::parquet`]);
//! - [`heatmap`]: the grids of the heat maps, filled from the rows.

pub mod basin;
pub mod basin_map;
pub mod component;
pub mod heatmap;
pub mod newton_region;
pub mod region_map;
pub mod runner;

pub use component::{Component, GuessComponent, StartComponent, UnknownComponent};

use rayon::prelude::*;


/// A map whose settings are outside their documented bounds: refused by `run`/`run_to`
/// before any row is computed (a point would otherwise fail for a reason that is not its own).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpecError {
    #[error("basin map: {0}")]
    Basin(#[from] basin::BasinSpecError),
    #[error("Newton map: {0}")]
    Newton(#[from] crate::equilibrium::NewtonError),
    #[error("heading regime map: {0}")]
    Heading(#[from] crate::heading::map::MapSpecError),
}

/// One axis of a grid: a named component and its values (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub name: String,
    pub values: Vec<f64>,
}

/// How the points of an ensemble are chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum Sampling {
    /// The Cartesian product of the axes; the last axis varies fastest.
    Grid(Vec<Axis>),
    /// `n` points drawn uniformly in the box `[lo, hi]` of each named component, point i
    /// from a counter-based generator seeded by (seed, i).
    Random { names: Vec<String>, lo: Vec<f64>, hi: Vec<f64>, n: u64, seed: u64 },
}

/// SplitMix64 finaliser: a counter-based, well-mixed 64-bit hash.
#[inline]
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E3779B97F4A7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
    z ^ (z >> 31)
}

/// A uniform number in [0, 1) from (seed, i, k): independent of evaluation order.
#[inline]
pub fn uniform(seed: u64, i: u64, k: u64) -> f64 {
    let h = splitmix64(splitmix64(seed ^ splitmix64(i)) ^ k.wrapping_mul(0xD1B54A32D192ED03));
    (h >> 11) as f64 / (1u64 << 53) as f64
}

impl Sampling {
    /// Number of points.
    pub fn len(&self) -> u64 {
        match self {
            Sampling::Grid(axes) => axes.iter().map(|a| a.values.len() as u64).product(),
            Sampling::Random { n, .. } => *n,
        }
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Names of the components, in order.
    pub fn names(&self) -> Vec<String> {
        match self {
            Sampling::Grid(axes) => axes.iter().map(|a| a.name.clone()).collect(),
            Sampling::Random { names, .. } => names.clone(),
        }
    }
    /// The inputs of point i.
    pub fn point(&self, i: u64) -> Vec<f64> {
        match self {
            Sampling::Grid(axes) => {
                let mut rem = i;
                let mut out = vec![0.0; axes.len()];
                for (k, a) in axes.iter().enumerate().rev() {
                    let n = a.values.len() as u64;
                    out[k] = a.values[(rem % n) as usize];
                    rem /= n;
                }
                out
            }
            Sampling::Random { lo, hi, seed, .. } => {
                (0..lo.len()).map(|k| lo[k] + (hi[k] - lo[k]) * uniform(*seed, i, k as u64)).collect()
            }
        }
    }
}

impl Sampling {
    /// `n` points drawn uniformly in the box spanned by the values of each axis (from the
    /// smallest to the largest), point i from (seed, i).
    pub fn random_in_box(axes: &[Axis], n: u64, seed: u64) -> Sampling {
        let lo = axes.iter().map(|ax| ax.values.iter().cloned().fold(f64::INFINITY, f64::min)).collect();
        let hi = axes.iter().map(|ax| ax.values.iter().cloned().fold(f64::NEG_INFINITY, f64::max)).collect();
        Sampling::Random { names: axes.iter().map(|ax| ax.name.clone()).collect(), lo, hi, n, seed }
    }
}

/// Evaluate `f` on every index of `range`, in parallel, results in index order.
pub fn map_range<R, F>(range: std::ops::Range<u64>, f: F) -> Vec<R>
where
    R: Send,
    F: Fn(u64) -> R + Sync + Send,
{
    range.into_par_iter().map(f).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_points_in_mixed_radix_and_random_points_reproducible() {
        let g = Sampling::Grid(vec![
            Axis { name: "a".into(), values: vec![1.0, 2.0] },
            Axis { name: "b".into(), values: vec![10.0, 20.0, 30.0] },
        ]);
        assert_eq!(g.len(), 6);
        assert_eq!(g.point(0), vec![1.0, 10.0]);
        assert_eq!(g.point(1), vec![1.0, 20.0]);
        assert_eq!(g.point(5), vec![2.0, 30.0]);
        let r = Sampling::Random { names: vec!["x".into()], lo: vec![-1.0], hi: vec![1.0], n: 1000, seed: 7 };
        let a: Vec<f64> = (0..1000).map(|i| r.point(i)[0]).collect();
        let b = map_range(0..1000, |i| r.point(i)[0]);
        assert_eq!(a, b);
        let mean = a.iter().sum::<f64>() / 1000.0;
        assert!(mean.abs() < 0.1 && a.iter().all(|x| (-1.0..1.0).contains(x)));
    }
}
