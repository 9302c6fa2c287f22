//! WGS84 latitude/longitude ↔ the mission's local frame (north, east in metres about the
//! mission's origin on the surface).
//!
//! The frame is the local tangent plane (east–north–up, ENU) at the origin, computed by the
//! `map_3d` crate through Earth-centred Earth-fixed coordinates on the WGS84 ellipsoid
//! (`geodetic2enu`, `enu2geodetic`). The simulator's frame is north–east–down: x = n, y = e,
//! z = −u. A point on the water surface away from the origin lies below the tangent plane
//! (u < 0, the Earth's curvature: about d²/2R, 1 mm at 100 m, 9.5 m at 11 km); the mission
//! keeps only its horizontal coordinates (n, e) and measures depth from the surface, so the
//! drop is not a depth. [`LocalFrame::to_geo`] inverts exactly that: it finds the point of
//! the plane's normal through (n, e) that lies on the ellipsoid.
//!
//! How far the plane departs from the geodesic: over the Kalamazoo River spots of Table 9.1
//! (A to C, 11.85 km apart) the tangent-plane distances are shorter than Karney's geodesic by
//! at most 1.3 parts in 10⁶ (6.8 mm over A–C; measured in `tests/mission_geodesy.rs`,
//! docs/mission-file.md); between the Wintergreen Lake spots (≤ 130 m) by less than 1 mm.

use map_3d::{enu2geodetic, geodetic2enu, Ellipsoid};

use super::spec::{GeoPoint, Point};

/// A WGS84 position from decimal degrees.
pub fn from_degrees(lat_deg: f64, lon_deg: f64) -> GeoPoint {
    GeoPoint { lat: lat_deg.to_radians(), lon: lon_deg.to_radians() }
}

/// (latitude, longitude) of `p` in decimal degrees.
pub fn to_degrees(p: GeoPoint) -> (f64, f64) {
    (p.lat.to_degrees(), p.lon.to_degrees())
}

/// The local frame of a mission: the tangent plane at `origin` (on the ellipsoid, height 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFrame {
    origin: GeoPoint,
}

/// Newton steps of [`LocalFrame::to_geo`]: each divides the height error by about 10⁶
/// (the slope of height along the normal differs from 1 by the angle d/R).
const SURFACE_STEPS: usize = 4;

impl LocalFrame {
    pub fn new(origin: GeoPoint) -> Self {
        LocalFrame { origin }
    }

    pub fn origin(&self) -> GeoPoint {
        self.origin
    }

    /// The local horizontal position (north, east; m) of a point on the surface.
    pub fn to_local(&self, p: GeoPoint) -> Point {
        let (e, n, _u) = geodetic2enu(p.lat, p.lon, 0.0, self.origin.lat, self.origin.lon, 0.0, Ellipsoid::WGS84);
        Point { north: n, east: e }
    }

    /// The point on the surface (height 0) whose local horizontal position is `p`: the
    /// inverse of [`Self::to_local`] (to 10⁻¹² degrees over tens of kilometres).
    pub fn to_geo(&self, p: Point) -> GeoPoint {
        let (o, e, n) = (self.origin, p.east, p.north);
        // start from the sphere's drop below the plane, then cancel the height left over
        let mut u = -(e * e + n * n) / (2.0 * 6_371_000.0);
        let (mut lat, mut lon) = (o.lat, o.lon);
        for _ in 0..SURFACE_STEPS {
            let (la, lo, h) = enu2geodetic(e, n, u, o.lat, o.lon, 0.0, Ellipsoid::WGS84);
            lat = la;
            lon = lo;
            if !h.is_finite() {
                break;
            }
            u -= h;
        }
        GeoPoint { lat, lon: wrap_longitude(lon) }
    }

    /// The horizontal distance (m) in the tangent plane between two surface points.
    pub fn plane_distance(&self, a: GeoPoint, b: GeoPoint) -> f64 {
        self.to_local(a).distance(&self.to_local(b))
    }
}

/// `lon` in (−π, π].
fn wrap_longitude(lon: f64) -> f64 {
    use std::f64::consts::PI;
    if lon > PI || lon <= -PI {
        let w = (lon + PI).rem_euclid(2.0 * PI) - PI;
        if w == -PI {
            PI
        } else {
            w
        }
    } else {
        lon
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn origin_maps_to_zero_and_north_is_north() {
        let f = LocalFrame::new(from_degrees(42.3987, -85.38334));
        let o = f.to_local(from_degrees(42.3987, -85.38334));
        assert!(o.north.abs() < 1e-9 && o.east.abs() < 1e-9);
        // 0.001° of latitude is 111.07 m north here; 0.001° of longitude N cos φ · Δλ = 82.33 m east
        // (a parallel bends north of the tangent plane's east axis: 0.5 mm over 82 m)
        let n = f.to_local(from_degrees(42.3997, -85.38334));
        assert!((n.north - 111.07).abs() < 0.05 && n.east.abs() < 1e-6, "{n:?}");
        let e = f.to_local(from_degrees(42.3987, -85.38234));
        assert!((e.east - 82.33).abs() < 0.01 && e.north.abs() < 1e-3, "{e:?}");
    }

    #[test]
    fn to_geo_inverts_to_local() {
        let f = LocalFrame::new(from_degrees(42.258655, -84.99888333));
        for p in [Point::new(0.0, 0.0), Point::new(300.0, -14.0), Point::new(-2000.0, 11_900.0), Point::new(25_000.0, 25_000.0)] {
            let back = f.to_local(f.to_geo(p));
            assert!((back.north - p.north).abs() < 1e-6 && (back.east - p.east).abs() < 1e-6, "{p:?} → {back:?}");
        }
    }

    #[test]
    fn longitudes_wrap() {
        use std::f64::consts::PI;
        assert!((wrap_longitude(PI + 0.1) - (-PI + 0.1)).abs() < 1e-15);
        assert_eq!(wrap_longitude(PI), PI);
        assert!((wrap_longitude(-PI - 0.1) - (PI - 0.1)).abs() < 1e-15);
    }
}
