//! The `[area]` polygon of a coverage mission: the checks that make it a simple polygon, and
//! whether a point lies inside it. Vertices are in the local frame, in order, not closed (the
//! last joins the first).

use crate::mission::spec::Point;

/// Why a list of vertices is not a simple polygon.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PolygonProblem {
    #[error("a polygon needs at least 3 vertices, {0} given")]
    TooFewVertices(usize),
    #[error("vertices {0} and {1} coincide")]
    RepeatedVertex(usize, usize),
    #[error("the polygon encloses no area (its vertices are on one line)")]
    Degenerate,
    #[error("edge {0}–{1} crosses edge {2}–{3}: the polygon intersects itself")]
    SelfIntersecting(usize, usize, usize, usize),
}

/// Check that `v` is a simple polygon: at least 3 vertices, none repeated, a non-zero area,
/// no two edges that cross or touch other than neighbours at their shared vertex.
pub fn check_simple(v: &[Point]) -> Result<(), PolygonProblem> {
    let n = v.len();
    if n < 3 {
        return Err(PolygonProblem::TooFewVertices(n));
    }
    for i in 0..n {
        for j in i + 1..n {
            if v[i] == v[j] {
                return Err(PolygonProblem::RepeatedVertex(i, j));
            }
        }
    }
    let scale = v.iter().fold(0.0f64, |m, p| m.max(p.north.abs()).max(p.east.abs())).max(1.0);
    if v.iter().all(|&p| cross(v[0], v[1], p).abs() <= 1e-12 * scale * scale) {
        return Err(PolygonProblem::Degenerate);
    }
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        for j in i + 1..n {
            let (c, d) = (v[j], v[(j + 1) % n]);
            let neighbours = j == i + 1 || (i == 0 && j == n - 1);
            if neighbours {
                // adjacent edges share one vertex; they must not fold back over each other
                let shared = if j == i + 1 { b } else { a };
                let (p, q) = if j == i + 1 { (a, d) } else { (b, c) };
                if cross(shared, p, q) == 0.0 && dot(shared, p, q) > 0.0 {
                    return Err(PolygonProblem::SelfIntersecting(i, (i + 1) % n, j, (j + 1) % n));
                }
            } else if segments_meet(a, b, c, d) {
                return Err(PolygonProblem::SelfIntersecting(i, (i + 1) % n, j, (j + 1) % n));
            }
        }
    }
    // not collinear and not crossing itself, it encloses an area; this catches only rounding
    if signed_area(v).abs() <= 1e-12 * scale * scale {
        return Err(PolygonProblem::Degenerate);
    }
    Ok(())
}

/// The signed area (m², positive when the vertices run counter-clockwise in (east, north)).
pub fn signed_area(v: &[Point]) -> f64 {
    let n = v.len();
    (0..n)
        .map(|i| {
            let (a, b) = (v[i], v[(i + 1) % n]);
            a.east * b.north - b.east * a.north
        })
        .sum::<f64>()
        / 2.0
}

/// Whether `p` lies inside the polygon or on its boundary (even–odd rule).
pub fn contains(v: &[Point], p: Point) -> bool {
    let n = v.len();
    if n < 3 {
        return false;
    }
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        if on_segment(a, b, p) {
            return true;
        }
        if (a.north > p.north) != (b.north > p.north) {
            let east_at = a.east + (p.north - a.north) * (b.east - a.east) / (b.north - a.north);
            if p.east < east_at {
                inside = !inside;
            }
        }
    }
    inside
}

/// (q − o) × (r − o) in (east, north).
fn cross(o: Point, q: Point, r: Point) -> f64 {
    (q.east - o.east) * (r.north - o.north) - (q.north - o.north) * (r.east - o.east)
}

fn dot(o: Point, q: Point, r: Point) -> f64 {
    (q.east - o.east) * (r.east - o.east) + (q.north - o.north) * (r.north - o.north)
}

fn on_segment(a: Point, b: Point, p: Point) -> bool {
    let len = a.distance(&b);
    let tol = 1e-9 * len.max(1.0);
    cross(a, b, p).abs() <= tol * len && p.east >= a.east.min(b.east) - tol && p.east <= a.east.max(b.east) + tol && p.north >= a.north.min(b.north) - tol && p.north <= a.north.max(b.north) + tol
}

/// Whether the closed segments ab and cd share a point.
fn segments_meet(a: Point, b: Point, c: Point, d: Point) -> bool {
    let (d1, d2) = (cross(a, b, c), cross(a, b, d));
    let (d3, d4) = (cross(c, d, a), cross(c, d, b));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    on_segment(a, b, c) || on_segment(a, b, d) || on_segment(c, d, a) || on_segment(c, d, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[(f64, f64)]) -> Vec<Point> {
        v.iter().map(|&(n, e)| Point::new(n, e)).collect()
    }

    #[test]
    fn rectangle_is_simple_and_contains_its_inside() {
        let r = pts(&[(0.0, 0.0), (0.0, 200.0), (100.0, 200.0), (100.0, 0.0)]);
        assert_eq!(check_simple(&r), Ok(()));
        assert!((signed_area(&r).abs() - 20_000.0).abs() < 1e-9);
        assert!(contains(&r, Point::new(50.0, 100.0)));
        assert!(contains(&r, Point::new(0.0, 100.0)), "the boundary is inside");
        assert!(!contains(&r, Point::new(101.0, 100.0)));
        assert!(!contains(&r, Point::new(50.0, -0.5)));
    }

    #[test]
    fn bow_tie_and_degenerate_polygons_are_refused() {
        let bow = pts(&[(0.0, 0.0), (100.0, 100.0), (0.0, 100.0), (100.0, 0.0)]);
        assert!(matches!(check_simple(&bow), Err(PolygonProblem::SelfIntersecting(..))));
        assert_eq!(check_simple(&pts(&[(0.0, 0.0), (1.0, 1.0)])), Err(PolygonProblem::TooFewVertices(2)));
        assert_eq!(check_simple(&pts(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)])), Err(PolygonProblem::Degenerate));
        assert_eq!(check_simple(&pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 0.0)])), Err(PolygonProblem::RepeatedVertex(0, 3)));
        // a spike folding back along its own edge
        let spike = pts(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (10.0, 5.0), (0.0, 10.0)]);
        assert!(matches!(check_simple(&spike), Err(PolygonProblem::SelfIntersecting(..))), "{:?}", check_simple(&spike));
    }

    #[test]
    fn concave_polygon_contains() {
        // an L shape
        let l = pts(&[(0.0, 0.0), (0.0, 20.0), (10.0, 20.0), (10.0, 10.0), (20.0, 10.0), (20.0, 0.0)]);
        assert_eq!(check_simple(&l), Ok(()));
        assert!(contains(&l, Point::new(15.0, 5.0)));
        assert!(!contains(&l, Point::new(15.0, 15.0)));
    }
}
