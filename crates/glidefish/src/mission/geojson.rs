//! GeoJSON (RFC 7946) of a mission, so that it opens in QGIS or on a web map: the stations
//! (Points with name, depths and the field readings the file quotes), the `[area]` polygon,
//! the planned track (one LineString per plan segment, with its leg, motion, duration and
//! energy), and, from a run, the simulated track (a LineString) and the sample points.
//!
//! Positions are WGS84 `[longitude, latitude]` in decimal degrees (RFC 7946 §3.1.1: longitude
//! first), converted back from the mission's local frame by [`super::geodesy`]; tracks and
//! samples carry a third coordinate, the elevation (m, = −depth), and their depth as a
//! property. A mission without an `[origin]` has no WGS84 positions: GeoJSON is refused
//! ([`GeoJsonError::NoOrigin`]).

use serde::Serialize;
use serde_json::{Map, Value};

use super::file::polygon;
use super::geodesy::{to_degrees, LocalFrame};
use super::spec::{Mission, Motion, Plan, Point};

/// One point of a simulated track: time (s), local position (m) and depth (m, positive down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackPoint {
    pub t: f64,
    pub north: f64,
    pub east: f64,
    pub depth: f64,
}

/// One logged sample of the virtual sensor: where, when, and the value read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SamplePoint {
    pub t: f64,
    pub north: f64,
    pub east: f64,
    pub depth: f64,
    pub value: f64,
}

/// Why GeoJSON cannot be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GeoJsonError {
    /// The mission is local-only: it gives no `[origin]`.
    #[error("the mission has no [origin] (WGS84 lat, lon): its positions are local metres only, and GeoJSON needs latitude/longitude; add [origin] to the mission file")]
    NoOrigin,
    /// A position that is not finite (a failed prediction or run).
    #[error("{what}: position north {north}, east {east}, depth {depth} is not finite; GeoJSON takes finite coordinates only")]
    NonFinite { what: String, north: f64, east: f64, depth: f64 },
}

/// A GeoJSON FeatureCollection.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FeatureCollection {
    #[serde(rename = "type")]
    pub kind: &'static str,
    pub features: Vec<Feature>,
}

/// A GeoJSON Feature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Feature {
    #[serde(rename = "type")]
    pub kind: &'static str,
    pub geometry: Geometry,
    pub properties: Map<String, Value>,
}

/// The geometries used here; coordinates are `[lon, lat]` or `[lon, lat, elevation]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type")]
pub enum Geometry {
    Point { coordinates: Vec<f64> },
    LineString { coordinates: Vec<Vec<f64>> },
    Polygon { coordinates: Vec<Vec<Vec<f64>>> },
}

/// Builds the FeatureCollection of a mission, part by part.
#[derive(Debug, Clone)]
pub struct GeoJsonBuilder {
    frame: LocalFrame,
    features: Vec<Feature>,
}

fn props(pairs: Vec<(&str, Value)>) -> Map<String, Value> {
    pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
}

fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map(Value::Number).unwrap_or(Value::Null)
}

fn motion_name(m: &Motion) -> &'static str {
    match m {
        Motion::Surface { .. } => "surface",
        Motion::Glide { .. } => "glide",
        Motion::Spiral { .. } => "spiral",
        Motion::Transition { .. } => "transition",
        Motion::Hold => "hold",
    }
}

impl GeoJsonBuilder {
    /// A builder in the mission's frame; refused for a mission without an origin.
    pub fn new(mission: &Mission) -> Result<Self, GeoJsonError> {
        let origin = mission.origin.ok_or(GeoJsonError::NoOrigin)?;
        Ok(GeoJsonBuilder { frame: LocalFrame::new(origin), features: Vec::new() })
    }

    /// `[lon, lat]` of a local point, or `[lon, lat, −depth]` with a depth.
    fn coords(&self, what: &str, p: Point, depth: Option<f64>) -> Result<Vec<f64>, GeoJsonError> {
        let z = depth.unwrap_or(0.0);
        if !(p.north.is_finite() && p.east.is_finite() && z.is_finite()) {
            return Err(GeoJsonError::NonFinite { what: what.to_string(), north: p.north, east: p.east, depth: z });
        }
        let (lat, lon) = to_degrees(self.frame.to_geo(p));
        Ok(match depth {
            Some(d) => vec![lon, lat, if d == 0.0 { 0.0 } else { -d }],
            None => vec![lon, lat],
        })
    }

    /// The start point and the stations (Points), with `readings[i]` (name, value) as
    /// properties of station i where given, and the `[area]` polygon if the mission has one.
    pub fn mission(mut self, mission: &Mission, readings: &[Vec<(String, f64)>]) -> Result<Self, GeoJsonError> {
        let start = self.coords("start", mission.start, None)?;
        self.features.push(Feature { kind: "Feature", geometry: Geometry::Point { coordinates: start }, properties: props(vec![("kind", "start".into()), ("north_m", num(mission.start.north)), ("east_m", num(mission.start.east))]) });
        for (i, s) in mission.stations.iter().enumerate() {
            let coordinates = match s.geo {
                // the file's own latitude/longitude, unrounded by the frame
                Some(g) => {
                    let (lat, lon) = to_degrees(g);
                    vec![lon, lat]
                }
                None => self.coords(&format!("station {}", s.name), s.position, None)?,
            };
            let mut p = props(vec![
                ("kind", "station".into()),
                ("name", s.name.clone().into()),
                ("north_m", num(s.position.north)),
                ("east_m", num(s.position.east)),
                ("water_depth_m", num(s.water_depth)),
                ("sampling_depths_m", Value::Array(s.sampling_depths.iter().map(|&d| num(d)).collect())),
            ]);
            for (k, v) in readings.get(i).map(|r| &r[..]).unwrap_or(&[]) {
                p.insert(k.clone(), num(*v));
            }
            self.features.push(Feature { kind: "Feature", geometry: Geometry::Point { coordinates }, properties: p });
        }
        if let Some(area) = &mission.area {
            // RFC 7946 §3.1.6: the exterior ring counter-clockwise, closed
            let mut ring: Vec<Point> = area.clone();
            if polygon::signed_area(&ring) < 0.0 {
                ring.reverse();
            }
            if let Some(&first) = ring.first() {
                ring.push(first);
            }
            let coords = ring.iter().map(|&p| self.coords("area vertex", p, None)).collect::<Result<Vec<_>, _>>()?;
            let mut p = props(vec![("kind", "area".into())]);
            if let Some(r) = mission.resolution {
                p.insert("horizontal_resolution_m".into(), num(r.horizontal));
                p.insert("vertical_resolution_m".into(), num(r.vertical));
            }
            self.features.push(Feature { kind: "Feature", geometry: Geometry::Polygon { coordinates: vec![coords] }, properties: p });
        }
        Ok(self)
    }

    /// The planned track: one LineString per segment, from its start to its predicted end.
    pub fn planned(mut self, plan: &Plan) -> Result<Self, GeoJsonError> {
        for (i, s) in plan.segments.iter().enumerate() {
            let what = format!("plan segment {i}");
            let a = self.coords(&what, s.start, Some(s.start_depth))?;
            let b = self.coords(&what, s.end, Some(s.end_depth))?;
            let p = props(vec![
                ("kind", "planned".into()),
                ("segment", i.into()),
                ("leg", s.leg.into()),
                ("motion", motion_name(&s.motion).into()),
                ("duration_s", num(s.duration)),
                ("energy_J", num(s.energy.total())),
                ("start_depth_m", num(s.start_depth)),
                ("end_depth_m", num(s.end_depth)),
            ]);
            self.features.push(Feature { kind: "Feature", geometry: Geometry::LineString { coordinates: vec![a, b] }, properties: p });
        }
        Ok(self)
    }

    /// The simulated track as one LineString (nothing for fewer than two points).
    pub fn simulated(mut self, track: &[TrackPoint]) -> Result<Self, GeoJsonError> {
        if track.len() < 2 {
            return Ok(self);
        }
        let coords = track.iter().map(|q| self.coords(&format!("track at t = {} s", q.t), Point::new(q.north, q.east), Some(q.depth))).collect::<Result<Vec<_>, _>>()?;
        let (t0, t1) = (track[0].t, track[track.len() - 1].t);
        let deepest = track.iter().fold(0.0f64, |m, q| m.max(q.depth));
        let p = props(vec![("kind", "simulated".into()), ("start_s", num(t0)), ("end_s", num(t1)), ("max_depth_m", num(deepest))]);
        self.features.push(Feature { kind: "Feature", geometry: Geometry::LineString { coordinates: coords }, properties: p });
        Ok(self)
    }

    /// The sample points (Points with time, depth and value).
    pub fn samples(mut self, samples: &[SamplePoint]) -> Result<Self, GeoJsonError> {
        for s in samples {
            let coordinates = self.coords(&format!("sample at t = {} s", s.t), Point::new(s.north, s.east), Some(s.depth))?;
            let p = props(vec![("kind", "sample".into()), ("t_s", num(s.t)), ("depth_m", num(s.depth)), ("value", num(s.value))]);
            self.features.push(Feature { kind: "Feature", geometry: Geometry::Point { coordinates }, properties: p });
        }
        Ok(self)
    }

    pub fn finish(self) -> FeatureCollection {
        FeatureCollection { kind: "FeatureCollection", features: self.features }
    }
}

/// The whole collection in one call: the mission (stations, area), the plan if given, the
/// simulated track and the samples (either may be empty).
pub fn mission_geojson(mission: &Mission, readings: &[Vec<(String, f64)>], plan: Option<&Plan>, track: &[TrackPoint], samples: &[SamplePoint]) -> Result<FeatureCollection, GeoJsonError> {
    let mut b = GeoJsonBuilder::new(mission)?.mission(mission, readings)?;
    if let Some(p) = plan {
        b = b.planned(p)?;
    }
    Ok(b.simulated(track)?.samples(samples)?.finish())
}
