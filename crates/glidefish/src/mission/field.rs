//! A scalar field c(north, east, depth) for the virtual sensor to sample: a regular grid read
//! from CSV (trilinear interpolation), or a built-in analytic algae bloom.
//!
//! **Grid.** A CSV (the house reader, [`crate::datafile`]) with columns `north_m`, `east_m`,
//! `depth_m` and a value column, one row per node of a regular grid: every combination of
//! the distinct north, east and depth values must appear exactly once (rows in any order).
//! Between nodes the value is trilinear; an axis with one value is constant along it.
//! **Outside the grid's box the point is clamped onto the box** (the nearest face's value)
//! and the sample says so ([`Sample::outside`]): a track that dips a few centimetres above
//! the surface or past the last column should still log, and the flag shows where the field
//! was extrapolated. A missing or repeated node, or a cell that is not a finite number, is an
//! error naming the line.
//!
//! **Bloom.** c = c_b + (c_p − c_b)·exp(−r²/(2σ_h²))·exp(−(z − z_p)²/(2σ_z²)), r the
//! horizontal distance from the bloom's centre: a patch of subsurface chlorophyll maximum.
//! [`Bloom::wintergreen`] sets the parameters loosely after §9.2's Hydrolab profiles at
//! Wintergreen Lake (chlorophyll 3.11 at 1.26 m, 5.69 at 2.45 m, 8.73 at 3.55 m; 2.89 at
//! 0.97 m, 10.26 at 4.05 m): c_b = 2.5, c_p = 10.6 at z_p = 4.5 m, σ_z = 1.5 m (which gives
//! 3.29, 5.68, 9.13, 10.24 at 1.26, 2.45, 3.55, 4.05 m at the centre); σ_h = 60 m is **assumed**
//! (the dissertation maps no horizontal extent).

use std::collections::HashMap;

use crate::datafile::{DataFile, DataFileError};
use crate::mission::spec::Point;

/// A field's value at a point, and whether the point was outside a grid's box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub value: f64,
    pub outside: bool,
}

/// A regular grid over (north, east, depth), m.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub north: Vec<f64>,
    pub east: Vec<f64>,
    pub depth: Vec<f64>,
    /// values[(i·n_east + j)·n_depth + k] at (north[i], east[j], depth[k]).
    values: Vec<f64>,
    /// The value column's name (with its unit, as the file writes it).
    pub quantity: String,
}

/// The built-in bloom (see the module text).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Bloom {
    pub centre: Point,
    /// Horizontal e-folding scale σ_h (m).
    pub radius: f64,
    /// Background c_b and peak c_p (µg/L chlorophyll).
    pub background: f64,
    pub peak: f64,
    /// Depth z_p (m) and thickness σ_z (m) of the subsurface maximum.
    pub peak_depth: f64,
    pub thickness: f64,
}

impl Bloom {
    /// §9.2's Wintergreen Lake profile, centred at `centre` (parameters in the module text).
    pub fn wintergreen(centre: Point) -> Self {
        Bloom { centre, radius: 60.0, background: 2.5, peak: 10.6, peak_depth: 4.5, thickness: 1.5 }
    }

    pub fn validate(&self) -> Result<(), FieldError> {
        let bad = |field, value, allowed| Err(FieldError::Bloom { field, value, allowed });
        if !(self.centre.north.is_finite() && self.centre.east.is_finite()) {
            return bad("centre", f64::NAN, "must be finite (m)");
        }
        if !(self.radius > 0.0 && self.radius.is_finite()) {
            return bad("radius", self.radius, "must be positive and finite (m)");
        }
        if !(self.thickness > 0.0 && self.thickness.is_finite()) {
            return bad("thickness", self.thickness, "must be positive and finite (m)");
        }
        for (f, v) in [("background", self.background), ("peak", self.peak), ("peak_depth", self.peak_depth)] {
            if !v.is_finite() {
                return bad(f, v, "must be finite");
            }
        }
        Ok(())
    }

    pub fn at(&self, north: f64, east: f64, depth: f64) -> f64 {
        let r2 = (north - self.centre.north).powi(2) + (east - self.centre.east).powi(2);
        let h = (-r2 / (2.0 * self.radius * self.radius)).exp();
        let v = (-(depth - self.peak_depth).powi(2) / (2.0 * self.thickness * self.thickness)).exp();
        self.background + (self.peak - self.background) * h * v
    }
}

/// A scalar field.
#[derive(Debug, Clone, PartialEq)]
pub enum Field {
    Grid(Grid),
    Bloom(Bloom),
}

impl Field {
    /// The value at (north, east, depth) (m).
    pub fn sample(&self, north: f64, east: f64, depth: f64) -> Sample {
        match self {
            Field::Bloom(b) => Sample { value: b.at(north, east, depth), outside: false },
            Field::Grid(g) => g.sample(north, east, depth),
        }
    }

    /// What the field measures, for labels.
    pub fn quantity(&self) -> &str {
        match self {
            Field::Grid(g) => &g.quantity,
            Field::Bloom(_) => "chlorophyll_ug_L",
        }
    }
}

/// What is wrong with a field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FieldError {
    #[error(transparent)]
    Data(#[from] DataFileError),
    #[error("{origin}:{line}: grid node (north {north} m, east {east} m, depth {depth} m) repeats line {first}")]
    Duplicate { origin: String, line: usize, first: usize, north: f64, east: f64, depth: f64 },
    #[error("{origin}: the grid is not regular: no row for node (north {north} m, east {east} m, depth {depth} m) ({rows} rows for {n_north} × {n_east} × {n_depth} nodes)")]
    Missing { origin: String, north: f64, east: f64, depth: f64, rows: usize, n_north: usize, n_east: usize, n_depth: usize },
    #[error("bloom {field} = {value}: {allowed}")]
    Bloom { field: &'static str, value: f64, allowed: &'static str },
}

fn axis(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(|a, b| a.total_cmp(b));
    v.dedup();
    v
}

/// Position of `x` on `axis`: the cell index i and the fraction in [0, 1] between axis[i]
/// and axis[i+1] (clamped), and whether x was outside.
fn locate(axis: &[f64], x: f64) -> (usize, f64, bool) {
    let n = axis.len();
    if n == 1 {
        return (0, 0.0, x != axis[0]);
    }
    if x <= axis[0] {
        return (0, 0.0, x < axis[0]);
    }
    if x >= axis[n - 1] {
        return (n - 2, 1.0, x > axis[n - 1]);
    }
    // first node > x
    let j = axis.partition_point(|&a| a <= x);
    let i = j - 1;
    (i, (x - axis[i]) / (axis[j] - axis[i]), false)
}

impl Grid {
    /// The grid of a parsed CSV: columns `north_m`, `east_m`, `depth_m` and `value_column`.
    pub fn from_datafile(d: &DataFile, value_column: &str) -> Result<Grid, FieldError> {
        let cols = ["north_m", "east_m", "depth_m", value_column];
        for c in cols {
            d.col(c)?;
        }
        let mut rows: Vec<([f64; 4], usize)> = Vec::with_capacity(d.rows.len());
        for r in &d.rows {
            let mut v = [0.0; 4];
            for (k, c) in cols.iter().enumerate() {
                // the house reader takes finite numbers only
                v[k] = d.num(r, c)?;
            }
            rows.push((v, r.line));
        }
        let north = axis(rows.iter().map(|r| r.0[0]));
        let east = axis(rows.iter().map(|r| r.0[1]));
        let depth = axis(rows.iter().map(|r| r.0[2]));
        let (ne, nd) = (east.len(), depth.len());
        let pos = |a: &[f64], x: f64| a.binary_search_by(|p| p.total_cmp(&x)).unwrap_or(0);
        let mut values = vec![f64::NAN; north.len() * ne * nd];
        let mut first: HashMap<usize, usize> = HashMap::new();
        for (v, line) in &rows {
            let k = (pos(&north, v[0]) * ne + pos(&east, v[1])) * nd + pos(&depth, v[2]);
            if let Some(&f) = first.get(&k) {
                return Err(FieldError::Duplicate { origin: d.origin.clone(), line: *line, first: f, north: v[0], east: v[1], depth: v[2] });
            }
            first.insert(k, *line);
            values[k] = v[3];
        }
        if let Some(k) = values.iter().position(|v| v.is_nan()) {
            let (i, rest) = (k / (ne * nd), k % (ne * nd));
            return Err(FieldError::Missing {
                origin: d.origin.clone(),
                north: north[i],
                east: east[rest / nd],
                depth: depth[rest % nd],
                rows: rows.len(),
                n_north: north.len(),
                n_east: ne,
                n_depth: nd,
            });
        }
        Ok(Grid { north, east, depth, values, quantity: value_column.to_string() })
    }

    fn node(&self, i: usize, j: usize, k: usize) -> f64 {
        let (ne, nd) = (self.east.len(), self.depth.len());
        let i = i.min(self.north.len() - 1);
        let j = j.min(ne - 1);
        let k = k.min(nd - 1);
        self.values[(i * ne + j) * nd + k]
    }

    /// Trilinear interpolation, clamped onto the box outside it.
    pub fn sample(&self, north: f64, east: f64, depth: f64) -> Sample {
        let (i, fx, ox) = locate(&self.north, north);
        let (j, fy, oy) = locate(&self.east, east);
        let (k, fz, oz) = locate(&self.depth, depth);
        let mut value = 0.0;
        for (di, wx) in [(0, 1.0 - fx), (1, fx)] {
            for (dj, wy) in [(0, 1.0 - fy), (1, fy)] {
                for (dk, wz) in [(0, 1.0 - fz), (1, fz)] {
                    let w = wx * wy * wz;
                    if w != 0.0 {
                        value += w * self.node(i + di, j + dj, k + dk);
                    }
                }
            }
        }
        Sample { value, outside: ox || oy || oz }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn linear(n: f64, e: f64, z: f64) -> f64 {
        1.5 + 0.02 * n - 0.03 * e + 0.7 * z
    }

    fn grid_text(skip_last: bool, duplicate: bool) -> String {
        let mut s = String::from("# a linear field\nnorth_m,east_m,depth_m,chl_ug_L\n");
        // rows in a scrambled order
        for &z in &[2.0, 0.0, 5.0] {
            for &e in &[10.0, -10.0] {
                for &n in &[0.0, 50.0, 20.0] {
                    s.push_str(&format!("{n},{e},{z},{}\n", linear(n, e, z)));
                }
            }
        }
        if duplicate {
            s.push_str(&format!("20,10,2,{}\n", linear(20.0, 10.0, 2.0)));
        }
        if skip_last {
            let mut lines: Vec<&str> = s.lines().collect();
            lines.pop();
            s = lines.join("\n") + "\n";
        }
        s
    }

    #[test]
    fn trilinear_is_exact_on_a_linear_field_and_clamps_outside() {
        let d = DataFile::parse(&grid_text(false, false), "field.csv").unwrap();
        let g = Grid::from_datafile(&d, "chl_ug_L").unwrap();
        assert_eq!(g.north, vec![0.0, 20.0, 50.0]);
        for &(n, e, z) in &[(3.0, 1.0, 0.3), (49.9, -9.0, 4.9), (20.0, 10.0, 2.0), (35.0, 0.0, 3.3)] {
            let s = g.sample(n, e, z);
            assert!(!s.outside);
            assert!((s.value - linear(n, e, z)).abs() < 1e-12, "{n} {e} {z}: {} vs {}", s.value, linear(n, e, z));
        }
        // above the surface and past the last column: the face's value, flagged
        let s = g.sample(60.0, 0.0, -0.2);
        assert!(s.outside);
        assert!((s.value - linear(50.0, 0.0, 0.0)).abs() < 1e-12);
    }

    #[test]
    fn ragged_and_repeated_grids_are_refused() {
        let d = DataFile::parse(&grid_text(true, false), "field.csv").unwrap();
        let e = Grid::from_datafile(&d, "chl_ug_L").unwrap_err();
        assert!(matches!(e, FieldError::Missing { .. }), "{e}");
        assert!(e.to_string().contains("not regular"), "{e}");
        let d = DataFile::parse(&grid_text(false, true), "field.csv").unwrap();
        let e = Grid::from_datafile(&d, "chl_ug_L").unwrap_err();
        assert!(e.to_string().starts_with("field.csv:21: grid node (north 20 m, east 10 m, depth 2 m) repeats line"), "{e}");
        let d = DataFile::parse("north_m,east_m,depth_m,v\n0,0,0,inf\n", "f.csv").unwrap();
        assert!(matches!(Grid::from_datafile(&d, "v"), Err(FieldError::Data(DataFileError::NotANumber { line: 2, .. }))));
        let d = DataFile::parse("north_m,east_m,v\n0,0,1\n", "f.csv").unwrap();
        assert!(matches!(Grid::from_datafile(&d, "v"), Err(FieldError::Data(DataFileError::NoColumn { .. }))));
    }

    #[test]
    fn the_bloom_follows_the_hydrolab_profile() {
        let b = Bloom::wintergreen(Point::new(0.0, 0.0));
        b.validate().unwrap();
        // §9.2: 3.11 at 1.26 m, 5.69 at 2.45 m, 8.73 at 3.55 m, 10.26 at 4.05 m
        for &(z, c) in &[(1.26, 3.11), (2.45, 5.69), (3.55, 8.73), (4.05, 10.26)] {
            assert!((b.at(0.0, 0.0, z) - c).abs() < 0.5, "{z} m: {} vs {c}", b.at(0.0, 0.0, z));
        }
        assert!(b.at(200.0, 0.0, 4.5) < 2.6);
        assert!(Bloom { radius: 0.0, ..b }.validate().is_err());
    }
}
