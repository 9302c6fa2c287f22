//! Heat-map grids of ensemble results (Figs 5.1–5.3): the values of a 2-D grid, or of three
//! orthogonal slices of a 3-D grid through a chosen grid point, filled from the typed rows
//! as they are produced (only the cells that are drawn are kept). The front end draws them.

use super::runner::{RunnerError, Sink};

/// Where the slices of a 3-D grid lie.
#[derive(Debug, Clone, PartialEq)]
pub enum SliceAt {
    /// Each axis at its middle grid value (index n / 2).
    Middle,
    /// Each axis at the grid value nearest to this (one value per axis, in the axes' units).
    Nearest(Vec<f64>),
}

/// A grid that cannot be mapped.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum HeatMapError {
    #[error("heat maps need a grid over two or three components")]
    Dimensions,
    #[error("slice point and marker need one value per axis ({0})")]
    SlicePoint(usize),
}

/// One panel: `values[iy * nx + ix]` of value column `value` over axes `x` (horizontal) and
/// `y`; for a 3-D grid, `fixed` is the axis held at its slice index.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub value: usize,
    pub fixed: Option<usize>,
    pub x: usize,
    pub y: usize,
    pub nx: usize,
    pub ny: usize,
    /// NaN where no row has arrived.
    pub values: Vec<f64>,
}

/// The panels of a heat map, filled row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    lens: Vec<usize>,
    /// The slice index of each axis.
    slice: Vec<usize>,
    pub panels: Vec<Panel>,
}

/// The index of the grid value nearest to `x`.
pub fn nearest(values: &[f64], x: f64) -> usize {
    (0..values.len()).min_by(|&i, &j| (values[i] - x).abs().total_cmp(&(values[j] - x).abs())).unwrap_or(0)
}

impl HeatMap {
    /// The panels for `n_values` value columns over the grid `axes` (the values of each axis,
    /// in the grid's order: the last axis varies fastest). For 2 axes one panel per value
    /// column (x = axis 1, y = axis 0); for 3 axes, per value column three slices: axis 0,
    /// axis 1, axis 2 held at the slice index.
    pub fn new(axes: &[Vec<f64>], n_values: usize, at: &SliceAt) -> Result<Self, HeatMapError> {
        if axes.len() < 2 || axes.len() > 3 {
            return Err(HeatMapError::Dimensions);
        }
        let lens: Vec<usize> = axes.iter().map(Vec::len).collect();
        let slice: Vec<usize> = match at {
            SliceAt::Nearest(p) if p.len() != axes.len() => return Err(HeatMapError::SlicePoint(axes.len())),
            SliceAt::Nearest(p) => axes.iter().zip(p).map(|(a, x)| nearest(a, *x)).collect(),
            SliceAt::Middle => lens.iter().map(|n| n / 2).collect(),
        };
        let mut panels = Vec::new();
        for value in 0..n_values {
            let fixes: Vec<Option<usize>> = if axes.len() == 2 { vec![None] } else { vec![Some(0), Some(1), Some(2)] };
            for fixed in fixes {
                let (x, y) = Self::pair(axes.len(), fixed);
                panels.push(Panel { value, fixed, x, y, nx: lens[x], ny: lens[y], values: vec![f64::NAN; lens[x] * lens[y]] });
            }
        }
        Ok(HeatMap { lens, slice, panels })
    }

    /// The (x, y) axes of a panel.
    fn pair(n: usize, fixed: Option<usize>) -> (usize, usize) {
        match (n, fixed) {
            (3, Some(0)) => (2, 1),
            (3, Some(1)) => (2, 0),
            _ => (1, 0),
        }
    }

    /// The slice index of each axis.
    pub fn slice(&self) -> &[usize] {
        &self.slice
    }

    /// Put the values (one per value column) of grid point `index`.
    pub fn put(&mut self, index: u64, values: &[f64]) {
        // mixed radix, last axis fastest
        let mut rem = index as usize;
        let mut ix = [0usize; 3];
        for k in (0..self.lens.len()).rev() {
            ix[k] = rem % self.lens[k];
            rem /= self.lens[k];
        }
        for p in &mut self.panels {
            if let Some(k) = p.fixed {
                if ix[k] != self.slice[k] {
                    continue;
                }
            }
            p.values[ix[p.y] * p.nx + ix[p.x]] = values.get(p.value).copied().unwrap_or(f64::NAN);
        }
    }
}

/// A sink filling a [`HeatMap`] with the values `f` takes from each row (its grid index and
/// one value per value column).
pub struct HeatMapSink<F> {
    pub map: HeatMap,
    f: F,
    buf: Vec<f64>,
}

impl<F> HeatMapSink<F> {
    pub fn new(map: HeatMap, f: F) -> Self {
        HeatMapSink { map, f, buf: Vec::new() }
    }
}

impl<R, F: FnMut(&R, &mut Vec<f64>) -> u64> Sink<R> for HeatMapSink<F> {
    fn write_block(&mut self, _first: u64, rows: &[R]) -> Result<(), RunnerError> {
        for r in rows {
            self.buf.clear();
            let i = (self.f)(r, &mut self.buf);
            self.map.put(i, &self.buf);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slices_of_a_3d_grid_hold_the_rows_through_the_slice_point() {
        let axes = vec![vec![0.0, 1.0], vec![0.0, 1.0, 2.0], vec![5.0, 6.0, 7.0, 8.0]];
        let mut m = HeatMap::new(&axes, 1, &SliceAt::Nearest(vec![0.9, 0.2, 7.4])).unwrap();
        assert_eq!(m.slice(), &[1, 0, 2]);
        for i in 0..24u64 {
            m.put(i, &[i as f64]);
        }
        // panel 0 holds axis 0 at 1: x = axis 2, y = axis 1; point (1, iy, ix) = 12 + 4 iy + ix
        let p = &m.panels[0];
        assert_eq!((p.x, p.y, p.nx, p.ny), (2, 1, 4, 3));
        assert_eq!(p.values[2 * 4 + 3], 23.0);
        // panel 2 holds axis 2 at 2: x = axis 1, y = axis 0; point (iy, ix, 2) = 12 iy + 4 ix + 2
        assert_eq!(m.panels[2].values[3 + 2], 22.0); // (iy, ix) = (1, 2)
        assert_eq!(HeatMap::new(&axes[..1], 1, &SliceAt::Middle), Err(HeatMapError::Dimensions));
        let m = HeatMap::new(&axes[..2], 2, &SliceAt::Middle).unwrap();
        assert_eq!(m.panels.len(), 2);
        assert!(m.panels[1].values.iter().all(|v| v.is_nan()));
    }
}
