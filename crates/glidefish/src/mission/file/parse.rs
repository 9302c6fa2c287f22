//! The mission TOML → [`Mission`]: a walk over the spanned TOML tree, so that every message
//! names the line and the field (`station[2].lat`), the value as written and what is allowed.
//! The keys, units and defaults are in docs/mission-file.md.

use std::collections::BTreeMap;

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use super::errors::MissionFileError as E;
use super::polygon;
use crate::files::toml_text::{line_of, type_name};
use crate::dynamics::Controls;
use crate::mission::geodesy::{from_degrees, LocalFrame};
use crate::mission::spec::{GeoPoint, GlideChoice, Leg, Limits, Mission, Point, Resolution, SensorSpec, SpiralChoice, Station, Target};
use crate::sim::current::Current;
use crate::sim::scenario::{parse_current, At};
use crate::units::{format_number, parse_quantity, Dimension, UnitError};

// ---------------------------------------------------------------------------------------
// Bounds (each in docs/mission-file.md).

/// Deepest `limits.max_depth`: 1000 m (beyond any underwater glider's rating).
pub const MAX_MAX_DEPTH: f64 = 1000.0;
/// Largest `limits.battery`: 10 kWh (a Slocum's lithium pack is about 8 kWh).
pub const MAX_BATTERY: f64 = 3.6e7;
/// Longest `limits.max_time`: 30 days.
pub const MAX_MISSION_TIME: f64 = 30.0 * 86_400.0;
/// Fastest sensor `rate`: 1 kHz.
pub const MAX_SENSOR_RATE: f64 = 1000.0;
/// Fastest commanded speed (swim, glide, spiral): 2 m/s.
pub const MAX_SPEED: f64 = 2.0;
/// Most yo `cycles`: 1000.
pub const MAX_CYCLES: i64 = 1000;
/// Most stations, legs or area vertices: 100 000 each.
pub const MAX_ITEMS: usize = 100_000;
/// Default sensor rate (1 Hz) and depth bin (0.5 m).
pub const DEFAULT_SENSOR: SensorSpec = SensorSpec { rate: 1.0, depth_bin: 0.5 };

/// A mission file, read: the [`Mission`] and what the file says beyond it.
#[derive(Debug, Clone)]
pub struct MissionDocument {
    pub mission: Mission,
    /// Each station's `readings` (name, value; names in alphabetical order), in the order of `mission.stations`: the
    /// field readings a file may quote (Tables 9.1–9.2), carried to the GeoJSON.
    pub readings: Readings,
}

const TOP_KEYS: &[&str] = &["name", "vehicle", "origin", "start", "limits", "sensor", "current", "area", "station", "leg"];
const ORIGIN_KEYS: &[&str] = &["lat", "lon"];
const START_KEYS: &[&str] = &["station", "north", "east", "lat", "lon"];
const POINT_KEYS: &[&str] = &["north", "east", "lat", "lon"];
const LIMIT_KEYS: &[&str] = &["battery", "max_depth", "max_time"];
const SENSOR_KEYS: &[&str] = &["rate", "depth_bin"];
const AREA_KEYS: &[&str] = &["vertices", "resolution", "water_depth"];
const RESOLUTION_KEYS: &[&str] = &["horizontal", "vertical"];
const STATION_KEYS: &[&str] = &["name", "lat", "lon", "north", "east", "sampling_depths", "water_depth", "readings"];
const SWIM_KEYS: &[&str] = &["kind", "to", "speed"];
const YO_KEYS: &[&str] = &["kind", "towards", "dive_to", "climb_to", "cycles", "glide_angle", "speed", "m0", "r_p1"];
const SPIRAL_KEYS: &[&str] = &["kind", "at", "down_to", "up_to", "m0", "r_p1", "tail", "curvature", "torsion", "speed"];
const HOLD_KEYS: &[&str] = &["kind", "duration"];
const LEG_KINDS: &str = "\"swim\", \"yo\", \"spiral\", \"hold\"";

type Value<'a> = Spanned<DeValue<'a>>;

/// Each station's (name, value) readings.
type Readings = Vec<Vec<(String, f64)>>;

/// Parse mission text; `origin` (a path, or "" for none) names it in messages. Touches no
/// file: the vehicle stays as written. Never panics.
pub fn parse_str(text: &str, origin: &str) -> Result<MissionDocument, E> {
    let root = DeTable::parse(text).map_err(|source| E::Syntax {
        at: At { origin: origin.to_string(), line: source.span().map(|s| line_of(text, s.start)) },
        source: Box::new(source),
    })?;
    let rd = Reader { text, origin };
    rd.mission(root.get_ref(), root.span().start)
}



/// A number as TOML wrote it (integer or float), or None for any other type.
fn number(v: &DeValue<'_>) -> Option<(f64, String)> {
    match v {
        DeValue::Integer(i) => {
            let x = i64::from_str_radix(i.as_str(), i.radix()).map(|x| x as f64).or_else(|_| i.as_str().parse::<f64>()).ok()?;
            Some((x, i.to_string()))
        }
        DeValue::Float(f) => Some((f.as_str().parse::<f64>().ok()?, f.as_str().to_string())),
        _ => None,
    }
}

/// Where the vehicle is between legs, for the bottom check: at a station, or somewhere else.
#[derive(Clone, Copy)]
enum Whereabouts {
    Station(usize),
    Elsewhere,
}

struct Reader<'a> {
    text: &'a str,
    origin: &'a str,
}

impl Reader<'_> {
    fn at(&self, offset: usize) -> At {
        At { origin: self.origin.to_string(), line: Some(line_of(self.text, offset)) }
    }

    fn at_v(&self, v: &Value<'_>) -> At {
        self.at(v.span().start)
    }

    /// Refuse keys of `t` outside `allowed`.
    fn keys(&self, t: &DeTable<'_>, field: &str, allowed: &'static [&'static str]) -> Result<(), E> {
        for (k, _) in t.iter() {
            if !allowed.contains(&k.get_ref().as_ref()) {
                return Err(E::UnknownKey { at: self.at(k.span().start), field: field.to_string(), key: k.get_ref().to_string(), allowed });
            }
        }
        Ok(())
    }

    fn table<'v, 'i>(&self, v: &'v Value<'i>, field: &str) -> Result<&'v DeTable<'i>, E> {
        match v.get_ref() {
            DeValue::Table(t) => Ok(t),
            other => Err(E::WrongType { at: self.at_v(v), field: field.to_string(), found: type_name(other), expected: "a table".into() }),
        }
    }

    fn array<'v, 'i>(&self, v: &'v Value<'i>, field: &str) -> Result<&'v [Value<'i>], E> {
        match v.get_ref() {
            DeValue::Array(a) => {
                if a.len() > MAX_ITEMS {
                    return Err(E::OutOfRange { at: self.at_v(v), field: field.to_string(), written: format!("{} entries", a.len()), allowed: format!("at most {MAX_ITEMS}") });
                }
                Ok(&a[..])
            }
            other => Err(E::WrongType { at: self.at_v(v), field: field.to_string(), found: type_name(other), expected: "an array".into() }),
        }
    }

    fn string<'v>(&self, v: &'v Value<'_>, field: &str, expected: &str) -> Result<&'v str, E> {
        match v.get_ref() {
            DeValue::String(s) => Ok(s.as_ref()),
            other => Err(E::WrongType { at: self.at_v(v), field: field.to_string(), found: type_name(other), expected: expected.to_string() }),
        }
    }

    /// A quantity written as a string with its unit (`"3.5m"`). A bare TOML number is refused
    /// as a missing unit.
    fn quantity(&self, v: &Value<'_>, field: &str, dim: Dimension) -> Result<f64, E> {
        match v.get_ref() {
            DeValue::String(s) => parse_quantity(s, dim).map_err(|source| E::Quantity { at: self.at_v(v), field: field.to_string(), source: Box::new(source) }),
            other => match number(other) {
                Some((_, written)) => Err(E::Quantity { at: self.at_v(v), field: field.to_string(), source: Box::new(UnitError::MissingUnit { text: written, expected: dim }) }),
                None => Err(E::WrongType {
                    at: self.at_v(v),
                    field: field.to_string(),
                    found: type_name(other),
                    expected: format!("{} as a string with its unit, e.g. \"1 {}\"", dim.name(), dim.accepted()[0]),
                }),
            },
        }
    }

    /// A quantity that must be positive and at most `max` (SI).
    fn positive(&self, v: &Value<'_>, field: &str, dim: Dimension, max: f64, what: &str) -> Result<f64, E> {
        let x = self.quantity(v, field, dim)?;
        if !(x > 0.0 && x <= max) {
            return Err(self.range(v, field, format!("{what} is positive and at most {} {}", format_number(max), dim.si_unit())));
        }
        Ok(x)
    }

    /// A depth (m, positive down) from 0 to `max`.
    fn depth(&self, v: &Value<'_>, field: &str, max: f64, max_name: &str) -> Result<f64, E> {
        let x = self.quantity(v, field, Dimension::LENGTH)?;
        if !(x >= 0.0) {
            return Err(self.range(v, field, "a depth is 0 (the surface) or more, positive down".into()));
        }
        if x > max {
            return Err(self.range(v, field, format!("deeper than {max_name} = {} m", format_number(max))));
        }
        Ok(x)
    }

    fn range(&self, v: &Value<'_>, field: &str, allowed: String) -> E {
        E::OutOfRange { at: self.at_v(v), field: field.to_string(), written: self.written(v), allowed }
    }

    /// The value as the file writes it (strings quoted).
    fn written(&self, v: &Value<'_>) -> String {
        let span = v.span();
        self.text.get(span.start..span.end).map(|s| s.trim().to_string()).filter(|s| !s.is_empty() && s.len() < 80).unwrap_or_else(|| type_name(v.get_ref()).to_string())
    }

    /// Degrees: a bare number, or a string with an angle unit (`"42.3987deg"`).
    fn degrees(&self, v: &Value<'_>, field: &str) -> Result<f64, E> {
        match v.get_ref() {
            DeValue::String(s) => parse_quantity(s, Dimension::ANGLE).map(f64::to_degrees).map_err(|source| E::Quantity { at: self.at_v(v), field: field.to_string(), source: Box::new(source) }),
            other => match number(other) {
                Some((x, _)) if x.is_finite() => Ok(x),
                Some(_) => Err(self.range(v, field, "a finite number of degrees".into())),
                None => Err(E::WrongType { at: self.at_v(v), field: field.to_string(), found: type_name(other), expected: "decimal degrees (a number, or a string such as \"42.3987deg\")".into() }),
            },
        }
    }

    /// A WGS84 latitude/longitude pair, checked.
    fn geo(&self, lat: &Value<'_>, lon: &Value<'_>, field: &str) -> Result<GeoPoint, E> {
        let (fl, fo) = (format!("{field}.lat"), format!("{field}.lon"));
        let la = self.degrees(lat, &fl)?;
        if !(-90.0..=90.0).contains(&la) {
            return Err(self.range(lat, &fl, "a latitude is from -90 to 90 degrees (WGS84 decimal degrees, north positive)".into()));
        }
        let lo = self.degrees(lon, &fo)?;
        if !(-180.0..=180.0).contains(&lo) {
            return Err(self.range(lon, &fo, "a longitude is from -180 to 180 degrees (WGS84 decimal degrees, east positive)".into()));
        }
        Ok(from_degrees(la, lo))
    }

    /// A position in `t` given by `lat`/`lon` or by `north`/`east` (one pair, whole).
    /// `whole` is the span to blame when neither is given.
    fn position(&self, t: &DeTable<'_>, field: &str, whole: usize, frame: Option<&LocalFrame>) -> Result<(Point, Option<GeoPoint>), E> {
        let lat = get(t, "lat");
        let lon = get(t, "lon");
        let north = get(t, "north");
        let east = get(t, "east");
        let has_geo = lat.is_some() || lon.is_some();
        let has_local = north.is_some() || east.is_some();
        if has_geo && has_local {
            let (a, b) = if lat.is_some() { ("lat", if north.is_some() { "north" } else { "east" }) } else { ("lon", if north.is_some() { "north" } else { "east" }) };
            let v = lat.or(lon).expect("has_geo");
            return Err(E::Conflict { at: self.at_v(v), field: format!("{field}.{a}"), other: format!("{field}.{b}") });
        }
        if has_geo {
            let (lat, lon) = match (lat, lon) {
                (Some(a), Some(b)) => (a, b),
                (Some(a), None) => return Err(E::Missing { at: self.at_v(a), field: format!("{field}.lon"), what: "a latitude needs its longitude (WGS84 decimal degrees)".into() }),
                (None, Some(b)) => return Err(E::Missing { at: self.at_v(b), field: format!("{field}.lat"), what: "a longitude needs its latitude (WGS84 decimal degrees)".into() }),
                (None, None) => unreachable!("has_geo"),
            };
            let g = self.geo(lat, lon, field)?;
            let frame = frame.ok_or_else(|| E::NoOrigin { at: self.at_v(lat), field: format!("{field}.lat") })?;
            return Ok((frame.to_local(g), Some(g)));
        }
        if has_local {
            let (n, e) = match (north, east) {
                (Some(a), Some(b)) => (a, b),
                (Some(a), None) => return Err(E::Missing { at: self.at_v(a), field: format!("{field}.east"), what: "a local position needs north and east (m)".into() }),
                (None, Some(b)) => return Err(E::Missing { at: self.at_v(b), field: format!("{field}.north"), what: "a local position needs north and east (m)".into() }),
                (None, None) => unreachable!("has_local"),
            };
            let n = self.local(n, &format!("{field}.north"))?;
            let e = self.local(e, &format!("{field}.east"))?;
            return Ok((Point::new(n, e), None));
        }
        Err(E::Missing { at: self.at(whole), field: field.to_string(), what: "a position: lat and lon (WGS84 decimal degrees) or north and east (m, from the origin)".into() })
    }

    /// A local coordinate (m), within 100 km of the origin (the tangent plane's reach).
    fn local(&self, v: &Value<'_>, field: &str) -> Result<f64, E> {
        let x = self.quantity(v, field, Dimension::LENGTH)?;
        if !(x.abs() <= 1e5) {
            return Err(self.range(v, field, "a local coordinate is within 100 km of the origin".into()));
        }
        Ok(x)
    }

    fn mission(&self, root: &DeTable<'_>, root_at: usize) -> Result<MissionDocument, E> {
        self.keys(root, "mission", TOP_KEYS)?;
        let name = match get(root, "name") {
            Some(v) => self.string(v, "name", "a string")?.to_string(),
            None => String::new(),
        };
        let vehicle = match get(root, "vehicle") {
            Some(v) => {
                let s = self.string(v, "vehicle", "a built-in vehicle name or a vehicle-file path (a string)")?;
                if s.trim().is_empty() {
                    return Err(self.range(v, "vehicle", "a built-in vehicle name (e.g. \"grace\") or a vehicle-file path".into()));
                }
                s.to_string()
            }
            None => return Err(E::Missing { at: self.at(root_at), field: "vehicle".into(), what: "a built-in vehicle name (e.g. \"grace\") or a vehicle-file path relative to the mission file".into() }),
        };

        let origin = match get(root, "origin") {
            None => None,
            Some(v) => {
                let t = self.table(v, "origin")?;
                self.keys(t, "origin", ORIGIN_KEYS)?;
                match (get(t, "lat"), get(t, "lon")) {
                    (Some(a), Some(b)) => Some(self.geo(a, b, "origin")?),
                    (None, _) => return Err(E::Missing { at: self.at_v(v), field: "origin.lat".into(), what: "the origin's latitude (WGS84 decimal degrees)".into() }),
                    (_, None) => return Err(E::Missing { at: self.at_v(v), field: "origin.lon".into(), what: "the origin's longitude (WGS84 decimal degrees)".into() }),
                }
            }
        };
        let frame = origin.map(LocalFrame::new);

        let limits = match get(root, "limits") {
            None => return Err(E::Missing { at: self.at(root_at), field: "limits".into(), what: "a [limits] table with battery (e.g. \"20Wh\"), max_depth (e.g. \"5m\") and max_time (e.g. \"2h\")".into() }),
            Some(v) => {
                let t = self.table(v, "limits")?;
                self.keys(t, "limits", LIMIT_KEYS)?;
                let need = |k: &str, example: &str| get(t, k).ok_or_else(|| E::Missing { at: self.at_v(v), field: format!("limits.{k}"), what: format!("e.g. {k} = \"{example}\"") });
                Limits {
                    battery_energy: self.positive(need("battery", "20Wh")?, "limits.battery", Dimension::ENERGY, MAX_BATTERY, "the usable battery energy")?,
                    max_depth: self.positive(need("max_depth", "5m")?, "limits.max_depth", Dimension::LENGTH, MAX_MAX_DEPTH, "the deepest allowed depth")?,
                    max_time: self.positive(need("max_time", "2h")?, "limits.max_time", Dimension::TIME, MAX_MISSION_TIME, "the longest allowed mission time")?,
                }
            }
        };

        let sensor = match get(root, "sensor") {
            None => DEFAULT_SENSOR,
            Some(v) => {
                let t = self.table(v, "sensor")?;
                self.keys(t, "sensor", SENSOR_KEYS)?;
                SensorSpec {
                    rate: get(t, "rate").map(|r| self.positive(r, "sensor.rate", Dimension::FREQUENCY, MAX_SENSOR_RATE, "a sample rate")).transpose()?.unwrap_or(DEFAULT_SENSOR.rate),
                    depth_bin: get(t, "depth_bin").map(|r| self.positive(r, "sensor.depth_bin", Dimension::LENGTH, limits.max_depth, "a depth bin (at most limits.max_depth)")).transpose()?.unwrap_or(DEFAULT_SENSOR.depth_bin),
                }
            }
        };

        let (stations, readings) = self.stations(root, frame.as_ref(), &limits)?;

        let (area, resolution, area_water_depth) = match get(root, "area") {
            None => (None, None, None),
            Some(v) => {
                let (a, r, wd) = self.area(v, frame.as_ref(), &limits)?;
                if let Some(sv) = get(root, "station") {
                    let items = self.array(sv, "station")?;
                    for (i, s) in stations.iter().enumerate() {
                        if !polygon::contains(&a, s.position) {
                            return Err(E::OutsideArea {
                                at: self.at_v(&items[i]),
                                field: format!("station[{i}]"),
                                name: s.name.clone(),
                                north: s.position.north,
                                east: s.position.east,
                            });
                        }
                    }
                }
                (Some(a), Some(r), Some(wd))
            }
        };

        let (start, mut here) = match get(root, "start") {
            None => (Point::default(), Whereabouts::Elsewhere),
            Some(v) => {
                let t = self.table(v, "start")?;
                self.keys(t, "start", START_KEYS)?;
                if let Some(s) = get(t, "station") {
                    if let Some((k, _)) = t.iter().find(|(k, _)| k.get_ref().as_ref() != "station") {
                        return Err(E::Conflict { at: self.at(k.span().start), field: "start.station".into(), other: format!("start.{}", k.get_ref()) });
                    }
                    let i = self.station_ref(s, "start.station", &stations)?;
                    (stations[i].position, Whereabouts::Station(i))
                } else {
                    (self.position(t, "start", v.span().start, frame.as_ref())?.0, Whereabouts::Elsewhere)
                }
            }
        };

        let mut legs = Vec::new();
        if let Some(v) = get(root, "leg") {
            for (i, item) in self.array(v, "leg")?.iter().enumerate() {
                legs.push(self.leg(item, &format!("leg[{i}]"), &stations, frame.as_ref(), &limits, &mut here)?);
            }
        }
        if stations.is_empty() && legs.is_empty() && area.is_none() {
            return Err(E::Empty { at: self.at(root_at) });
        }

        let current = match get(root, "current") {
            None => None,
            Some(v) => {
                self.table(v, "current")?;
                parse_current(self.text, self.origin).map_err(|source| E::Current { source: Box::new(source) })?
            }
        };
        let current = current.unwrap_or(Current::Still);

        Ok(MissionDocument { mission: Mission { name, vehicle, origin, start, stations, current, limits, sensor, legs, area, resolution, area_water_depth }, readings })
    }

    fn stations(&self, root: &DeTable<'_>, frame: Option<&LocalFrame>, limits: &Limits) -> Result<(Vec<Station>, Readings), E> {
        let mut stations: Vec<Station> = Vec::new();
        let mut readings = Vec::new();
        let Some(v) = get(root, "station") else {
            return Ok((stations, readings));
        };
        let mut first: BTreeMap<String, usize> = BTreeMap::new();
        for (i, item) in self.array(v, "station")?.iter().enumerate() {
            let field = format!("station[{i}]");
            let t = self.table(item, &field)?;
            self.keys(t, &field, STATION_KEYS)?;
            let name_v = get(t, "name").ok_or_else(|| E::Missing { at: self.at_v(item), field: format!("{field}.name"), what: "a station's name (a string, e.g. \"A\")".into() })?;
            let name = self.string(name_v, &format!("{field}.name"), "a string")?.to_string();
            if name.trim().is_empty() {
                return Err(self.range(name_v, &format!("{field}.name"), "a name that is not empty".into()));
            }
            if let Some(&j) = first.get(&name) {
                return Err(E::DuplicateStation { at: self.at_v(name_v), field: format!("{field}.name"), name, first: j });
            }
            first.insert(name.clone(), i);
            let (position, geo) = self.position(t, &field, item.span().start, frame)?;
            let wd_field = format!("{field}.water_depth");
            let wd_v = get(t, "water_depth").ok_or_else(|| E::Missing { at: self.at_v(item), field: wd_field.clone(), what: "the water depth at the station, e.g. water_depth = \"6m\"".into() })?;
            let water_depth = self.positive(wd_v, &wd_field, Dimension::LENGTH, 11_000.0, "a water depth")?;
            let mut sampling_depths = Vec::new();
            if let Some(sd) = get(t, "sampling_depths") {
                let f = format!("{field}.sampling_depths");
                for (k, d) in self.array(sd, &f)?.iter().enumerate() {
                    let fk = format!("{f}[{k}]");
                    let z = self.depth(d, &fk, limits.max_depth, "limits.max_depth")?;
                    if z > water_depth {
                        return Err(self.range(d, &fk, format!("below the bottom: the station's water_depth is {} m", format_number(water_depth))));
                    }
                    if let Some(&prev) = sampling_depths.last() {
                        if !(z > prev) {
                            return Err(self.range(d, &fk, format!("sampling depths run shallow to deep, each deeper than the one before ({} m)", format_number(prev))));
                        }
                    }
                    sampling_depths.push(z);
                }
            }
            let mut rs = Vec::new();
            if let Some(r) = get(t, "readings") {
                let f = format!("{field}.readings");
                let rt = self.table(r, &f)?;
                for (k, x) in rt.iter() {
                    let fk = format!("{f}.{}", k.get_ref());
                    match number(x.get_ref()) {
                        Some((val, _)) if val.is_finite() => rs.push((k.get_ref().to_string(), val)),
                        Some(_) => return Err(self.range(x, &fk, "a finite number".into())),
                        None => return Err(E::WrongType { at: self.at_v(x), field: fk, found: type_name(x.get_ref()), expected: "a number (the reading; its unit in the key's name, e.g. sensor_V = 0.25)".into() }),
                    }
                }
            }
            stations.push(Station { name, position, geo, sampling_depths, water_depth });
            readings.push(rs);
        }
        Ok((stations, readings))
    }

    fn area(&self, v: &Value<'_>, frame: Option<&LocalFrame>, limits: &Limits) -> Result<(Vec<Point>, Resolution, f64), E> {
        let t = self.table(v, "area")?;
        self.keys(t, "area", AREA_KEYS)?;
        let vv = get(t, "vertices").ok_or_else(|| E::Missing { at: self.at_v(v), field: "area.vertices".into(), what: "the polygon's vertices, e.g. vertices = [{ north = \"0m\", east = \"0m\" }, ...] or [{ lat = .., lon = .. }, ...]".into() })?;
        let mut pts = Vec::new();
        for (i, p) in self.array(vv, "area.vertices")?.iter().enumerate() {
            let f = format!("area.vertices[{i}]");
            let pt = self.table(p, &f)?;
            self.keys(pt, &f, POINT_KEYS)?;
            pts.push(self.position(pt, &f, p.span().start, frame)?.0);
        }
        polygon::check_simple(&pts).map_err(|problem| E::Polygon { at: self.at_v(vv), field: "area.vertices".into(), problem: problem.to_string() })?;
        let rv = get(t, "resolution").ok_or_else(|| E::Missing { at: self.at_v(v), field: "area.resolution".into(), what: "the coverage resolution, e.g. resolution = { horizontal = \"20m\", vertical = \"0.5m\" }".into() })?;
        let rt = self.table(rv, "area.resolution")?;
        self.keys(rt, "area.resolution", RESOLUTION_KEYS)?;
        let need = |k: &str| get(rt, k).ok_or_else(|| E::Missing { at: self.at_v(rv), field: format!("area.resolution.{k}"), what: format!("the {k} spacing (m)") });
        let horizontal = self.positive(need("horizontal")?, "area.resolution.horizontal", Dimension::LENGTH, 1e5, "a station spacing")?;
        let vertical = self.positive(need("vertical")?, "area.resolution.vertical", Dimension::LENGTH, limits.max_depth, "a depth spacing (at most limits.max_depth)")?;
        let wv = get(t, "water_depth").ok_or_else(|| E::Missing { at: self.at_v(v), field: "area.water_depth".into(), what: "the water depth over the area, e.g. water_depth = \"6m\"".into() })?;
        let water_depth = self.positive(wv, "area.water_depth", Dimension::LENGTH, 11_000.0, "a water depth")?;
        if vertical > water_depth {
            return Err(self.range(get(rt, "vertical").expect("read above"), "area.resolution.vertical", format!("a depth spacing of at most the area's water_depth ({} m)", format_number(water_depth))));
        }
        Ok((pts, Resolution { horizontal, vertical }, water_depth))
    }

    /// A station name → its index.
    fn station_ref(&self, v: &Value<'_>, field: &str, stations: &[Station]) -> Result<usize, E> {
        let name = self.string(v, field, "a station name (a string)")?;
        stations.iter().position(|s| s.name == name).ok_or_else(|| E::UnknownStation { at: self.at_v(v), field: field.to_string(), name: name.to_string(), known: stations.iter().map(|s| s.name.clone()).collect() })
    }

    /// A leg's target: a station name, or a table { north, east } / { lat, lon }.
    fn target(&self, v: &Value<'_>, field: &str, stations: &[Station], frame: Option<&LocalFrame>) -> Result<Target, E> {
        match v.get_ref() {
            DeValue::String(_) => Ok(Target::Station(self.station_ref(v, field, stations)?)),
            DeValue::Table(t) => {
                self.keys(t, field, POINT_KEYS)?;
                Ok(Target::Point(self.position(t, field, v.span().start, frame)?.0))
            }
            other => Err(E::WrongType { at: self.at_v(v), field: field.to_string(), found: type_name(other), expected: "a station name, or { north = .., east = .. } or { lat = .., lon = .. }".into() }),
        }
    }

    /// Refuse `depth` below the bottom at `place` (a station with a water depth).
    fn above_bottom(&self, v: &Value<'_>, field: &str, depth: f64, place: Whereabouts, stations: &[Station], role: &str) -> Result<(), E> {
        if let Whereabouts::Station(i) = place {
            let s = &stations[i];
            if depth > s.water_depth {
                return Err(self.range(v, field, format!("below the bottom: {role} station \"{}\" has water_depth {} m", s.name, format_number(s.water_depth))));
            }
        }
        Ok(())
    }

    fn leg(&self, item: &Value<'_>, field: &str, stations: &[Station], frame: Option<&LocalFrame>, limits: &Limits, here: &mut Whereabouts) -> Result<Leg, E> {
        let t = self.table(item, field)?;
        let kind_v = get(t, "kind").ok_or_else(|| E::Missing { at: self.at_v(item), field: format!("{field}.kind"), what: format!("the leg's kind, one of {LEG_KINDS}") })?;
        let kind = self.string(kind_v, &format!("{field}.kind"), "a string")?;
        let f = |k: &str| format!("{field}.{k}");
        let speed = |max_what: &str| -> Result<Option<f64>, E> { get(t, "speed").map(|v| self.positive(v, &f("speed"), Dimension::SPEED, MAX_SPEED, max_what)).transpose() };
        let max_depth = limits.max_depth;
        match kind {
            "swim" => {
                self.keys(t, field, SWIM_KEYS)?;
                let to_v = get(t, "to").ok_or_else(|| E::Missing { at: self.at_v(item), field: f("to"), what: "where to swim: a station name, or { north, east } or { lat, lon }".into() })?;
                let to = self.target(to_v, &f("to"), stations, frame)?;
                *here = match to {
                    Target::Station(i) => Whereabouts::Station(i),
                    Target::Point(_) => Whereabouts::Elsewhere,
                };
                Ok(Leg::Swim { to, speed: speed("a swimming speed")? })
            }
            "yo" => {
                self.keys(t, field, YO_KEYS)?;
                let towards = get(t, "towards").map(|v| self.target(v, &f("towards"), stations, frame)).transpose()?;
                let dive_v = get(t, "dive_to").ok_or_else(|| E::Missing { at: self.at_v(item), field: f("dive_to"), what: "the depth each dive reaches, e.g. dive_to = \"3.5m\"".into() })?;
                let dive_to = self.depth(dive_v, &f("dive_to"), max_depth, "limits.max_depth")?;
                let climb_to = match get(t, "climb_to") {
                    Some(v) => {
                        let c = self.depth(v, &f("climb_to"), max_depth, "limits.max_depth")?;
                        if !(c < dive_to) {
                            return Err(self.range(v, &f("climb_to"), format!("each climb ends shallower than dive_to = {} m", format_number(dive_to))));
                        }
                        c
                    }
                    None => 0.0,
                };
                if !(dive_to > 0.0) {
                    return Err(self.range(dive_v, &f("dive_to"), "a dive goes below the surface (more than 0 m)".into()));
                }
                self.above_bottom(dive_v, &f("dive_to"), dive_to, *here, stations, "the starting")?;
                if let Some(Target::Station(i)) = towards {
                    self.above_bottom(dive_v, &f("dive_to"), dive_to, Whereabouts::Station(i), stations, "the target")?;
                }
                let cycles = match get(t, "cycles") {
                    None => 1,
                    Some(v) => match v.get_ref() {
                        DeValue::Integer(_) => match number(v.get_ref()) {
                            Some((n, _)) if n >= 1.0 && n <= MAX_CYCLES as f64 => n as u32,
                            _ => return Err(self.range(v, &f("cycles"), format!("a whole number of dives from 1 to {MAX_CYCLES}"))),
                        },
                        other => return Err(E::WrongType { at: self.at_v(v), field: f("cycles"), found: type_name(other), expected: "an integer (the number of dive-climb cycles)".into() }),
                    },
                };
                let (angle_v, speed_v) = (get(t, "glide_angle"), get(t, "speed"));
                let (m0_v, rp_v) = (get(t, "m0"), get(t, "r_p1"));
                if let (Some(p), Some(c)) = (angle_v.map(|_| "glide_angle").or(speed_v.map(|_| "speed")), m0_v.map(|_| "m0").or(rp_v.map(|_| "r_p1"))) {
                    let v = get(t, p).expect("given");
                    return Err(E::Conflict { at: self.at_v(v), field: f(p), other: f(c) });
                }
                let glide = match ((angle_v, speed_v), (m0_v, rp_v)) {
                    ((Some(a), Some(s)), _) => {
                        let angle = self.quantity(a, &f("glide_angle"), Dimension::ANGLE)?;
                        if !(angle > 0.0 && angle < std::f64::consts::FRAC_PI_2) {
                            return Err(self.range(a, &f("glide_angle"), "a glide angle is the magnitude below the horizontal, more than 0 and less than 90 deg".into()));
                        }
                        GlideChoice::Path { glide_angle: angle, speed: self.positive(s, &f("speed"), Dimension::SPEED, MAX_SPEED, "a glide speed")? }
                    }
                    ((Some(a), None), _) => return Err(E::Missing { at: self.at_v(a), field: f("speed"), what: "a glide given by its path needs glide_angle and speed".into() }),
                    ((None, Some(s)), _) => return Err(E::Missing { at: self.at_v(s), field: f("glide_angle"), what: "a glide given by its path needs glide_angle and speed".into() }),
                    ((None, None), (Some(m), Some(r))) => {
                        let m0 = self.quantity(m, &f("m0"), Dimension::MASS)?;
                        if !(m0 > 0.0) {
                            return Err(self.range(m, &f("m0"), "the dive's excess mass is positive (heavier than the water it displaces); the climb mirrors it".into()));
                        }
                        GlideChoice::Controls { m0, r_p1: self.quantity(r, &f("r_p1"), Dimension::LENGTH)? }
                    }
                    ((None, None), (Some(m), None)) => return Err(E::Missing { at: self.at_v(m), field: f("r_p1"), what: "a glide given by its controls needs m0 and r_p1".into() }),
                    ((None, None), (None, Some(r))) => return Err(E::Missing { at: self.at_v(r), field: f("m0"), what: "a glide given by its controls needs m0 and r_p1".into() }),
                    ((None, None), (None, None)) => GlideChoice::Auto,
                };
                // a yo travels (towards its target, or on the heading it holds): afterwards the
                // vehicle is at no station, and a later leg's depth cannot be checked against one
                *here = Whereabouts::Elsewhere;
                Ok(Leg::Yo { towards, dive_to, climb_to, cycles, glide })
            }
            "spiral" => {
                self.keys(t, field, SPIRAL_KEYS)?;
                let at = get(t, "at").map(|v| self.target(v, &f("at"), stations, frame)).transpose()?;
                let place = match at {
                    Some(Target::Station(i)) => Whereabouts::Station(i),
                    Some(Target::Point(_)) => Whereabouts::Elsewhere,
                    None => *here,
                };
                let down_v = get(t, "down_to").ok_or_else(|| E::Missing { at: self.at_v(item), field: f("down_to"), what: "the depth the spiral descends to, e.g. down_to = \"4m\"".into() })?;
                let down_to = self.depth(down_v, &f("down_to"), max_depth, "limits.max_depth")?;
                if !(down_to > 0.0) {
                    return Err(self.range(down_v, &f("down_to"), "a spiral goes below the surface (more than 0 m)".into()));
                }
                self.above_bottom(down_v, &f("down_to"), down_to, place, stations, "the spiral's")?;
                let up_to = match get(t, "up_to") {
                    Some(v) => {
                        let u = self.depth(v, &f("up_to"), max_depth, "limits.max_depth")?;
                        if !(u < down_to) {
                            return Err(self.range(v, &f("up_to"), format!("the climb ends shallower than down_to = {} m", format_number(down_to))));
                        }
                        u
                    }
                    None => 0.0,
                };
                let ctl = [get(t, "m0"), get(t, "r_p1"), get(t, "tail")];
                let path = [get(t, "curvature"), get(t, "torsion"), get(t, "speed")];
                let ctl_names = ["m0", "r_p1", "tail"];
                let path_names = ["curvature", "torsion", "speed"];
                let any = |xs: &[Option<&Value<'_>>; 3]| xs.iter().position(|x| x.is_some());
                let spiral = match (any(&ctl), any(&path)) {
                    (Some(i), Some(j)) => return Err(E::Conflict { at: self.at_v(ctl[i].expect("given")), field: f(ctl_names[i]), other: f(path_names[j]) }),
                    (Some(_), None) => {
                        let need = |k: usize| ctl[k].ok_or_else(|| E::Missing { at: self.at_v(item), field: f(ctl_names[k]), what: "a spiral given by its controls needs m0, r_p1 and tail".into() });
                        let m0 = self.quantity(need(0)?, &f("m0"), Dimension::MASS)?;
                        if !(m0 > 0.0) {
                            return Err(self.range(need(0)?, &f("m0"), "a descending spiral's excess mass is positive (heavier than the water it displaces); the ascent mirrors it".into()));
                        }
                        SpiralChoice::Controls(Controls::new(m0, self.quantity(need(1)?, &f("r_p1"), Dimension::LENGTH)?, self.quantity(need(2)?, &f("tail"), Dimension::ANGLE)?))
                    }
                    (None, Some(_)) => {
                        let need = |k: usize| path[k].ok_or_else(|| E::Missing { at: self.at_v(item), field: f(path_names[k]), what: "a spiral given by its path needs curvature, torsion and speed".into() });
                        let curvature = self.positive(need(0)?, &f("curvature"), Dimension::PER_LENGTH, 100.0, "a curvature")?;
                        let torsion = self.quantity(need(1)?, &f("torsion"), Dimension::PER_LENGTH)?;
                        SpiralChoice::Path { curvature, torsion, speed: self.positive(need(2)?, &f("speed"), Dimension::SPEED, MAX_SPEED, "a spiral speed")? }
                    }
                    (None, None) => SpiralChoice::Auto,
                };
                if let Whereabouts::Station(_) = place {
                    *here = place;
                } else if at.is_some() {
                    *here = Whereabouts::Elsewhere;
                }
                Ok(Leg::Spiral { at, down_to, up_to, spiral })
            }
            "hold" => {
                self.keys(t, field, HOLD_KEYS)?;
                let d = get(t, "duration").ok_or_else(|| E::Missing { at: self.at_v(item), field: f("duration"), what: "how long to hold, e.g. duration = \"60s\"".into() })?;
                let duration = self.positive(d, &f("duration"), Dimension::TIME, limits.max_time, "a hold (at most limits.max_time)")?;
                Ok(Leg::Hold { duration })
            }
            _ => Err(self.range(kind_v, &format!("{field}.kind"), format!("one of {LEG_KINDS}"))),
        }
    }
}

fn get<'t, 'i>(t: &'t DeTable<'i>, key: &str) -> Option<&'t Value<'i>> {
    t.iter().find(|(k, _)| k.get_ref().as_ref() == key).map(|(_, v)| v)
}
