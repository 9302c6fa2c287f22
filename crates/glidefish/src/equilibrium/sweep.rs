//! Sweeps of steady motions over lists of controls, each solve continued from its solved
//! neighbour (the previous point), falling back to the full start strategy.

use super::glide::{self, Glide};
use super::spiral::{self, Spiral};
use super::{EquilibriumError, NewtonOptions, Start};
use crate::dynamics::{Controls, Model};

/// Order a Cartesian product so that consecutive points differ in one control by one step
/// ("snake" order), which keeps continuation steps short. `axes` are the value lists of the
/// controls in nesting order (outermost first); the result lists index tuples.
pub fn snake_order(lens: &[usize]) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = vec![vec![]];
    for &n in lens {
        let mut next = Vec::with_capacity(out.len() * n);
        for (k, prefix) in out.iter().enumerate() {
            for j in 0..n {
                let jj = if k % 2 == 0 { j } else { n - 1 - j };
                let mut p = prefix.clone();
                p.push(jj);
                next.push(p);
            }
        }
        out = next;
    }
    out
}

/// Solve spirals at each controls in order. Point i starts from point i−1's solution when
/// that one succeeded; otherwise (and if that fails) from the full strategy of
/// [`spiral::solve`]. Results are in the input order.
pub fn spirals(model: &Model, points: &[Controls], opts: &NewtonOptions) -> Vec<Result<Spiral, EquilibriumError>> {
    let mut out = Vec::with_capacity(points.len());
    let mut prev: Option<[f64; 6]> = None;
    for &u in points {
        let r = match prev {
            Some(x) => spiral::solve_from(model, u, x, opts, Start::Continuation { from: "the previous sweep point".into(), steps: 1 })
                .or_else(|_| spiral::solve(model, u, None, opts)),
            None => spiral::solve(model, u, None, opts),
        };
        prev = r.as_ref().ok().map(|s| s.state());
        out.push(r);
    }
    out
}

/// What a spiral sweep cost: Newton iterations over all points, and how many points fell
/// back from their neighbour's solution to the full start strategy (the first point, which
/// has no neighbour, is not counted).
pub fn spiral_sweep_cost(results: &[Result<Spiral, EquilibriumError>]) -> (usize, usize) {
    let iterations = results.iter().filter_map(|r| r.as_ref().ok()).map(|s| s.newton.iterations).sum();
    let fallbacks = results.iter().skip(1).filter(|r| r.as_ref().is_ok_and(|s| !matches!(s.start, Start::Continuation { .. }))).count();
    (iterations, fallbacks)
}

/// Solve glides at each (m0, r_p1) in order, continuing from the previous solution.
pub fn glides(model: &Model, points: &[(f64, f64)], opts: &NewtonOptions) -> Vec<Result<Glide, EquilibriumError>> {
    let mut out = Vec::with_capacity(points.len());
    let mut prev: Option<Glide> = None;
    for &(m0, rp1) in points {
        let r = match &prev {
            Some(g) if g.m0.signum() == m0.signum() => glide::solve_from(model, m0, rp1, [g.theta, g.speed, g.alpha], opts)
                .or_else(|_| glide::solve(model, m0, rp1, opts)),
            _ => glide::solve(model, m0, rp1, opts),
        };
        prev = r.as_ref().ok().cloned();
        out.push(r);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snake_visits_every_point_once_with_unit_steps() {
        let o = snake_order(&[3, 4, 2]);
        assert_eq!(o.len(), 24);
        let mut seen = std::collections::HashSet::new();
        for w in o.windows(2) {
            let d: usize = w[0].iter().zip(&w[1]).map(|(a, b)| a.abs_diff(*b)).sum();
            assert_eq!(d, 1, "{w:?}");
        }
        for p in &o {
            assert!(seen.insert(p.clone()));
        }
    }
}
