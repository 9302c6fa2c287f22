//! The column mapping of a field log: a small TOML that says which CSV column is which
//! quantity, in which unit, with an optional linear calibration, and where the logged controls
//! come from (columns, or constant values per time range). The format is in
//! `docs/field-log.md`.
//!
//! ```toml
//! [columns]
//! time   = { column = "t_ms", unit = "ms" }
//! depth  = { column = "pressure_V", unit = "m", scale = 2.5, offset = -0.3 }  # m = 2.5·V − 0.3
//! pitch  = { column = "pitch", unit = "deg" }
//! roll   = { column = "roll", unit = "deg" }
//! yaw    = { column = "yaw", unit = "deg" }
//! lat    = { column = "gps_lat", unit = "deg" }       # only at surface fixes; empty elsewhere
//! lon    = { column = "gps_lon", unit = "deg" }
//! sensor = { column = "oil", unit = "V" }             # any unit: kept as a label
//! m0     = { column = "m0_cmd", unit = "g" }
//!
//! [[controls]]                                        # what the log lacks, per time range
//! from = "0 s"
//! to = "600 s"
//! r_p1 = "5 mm"
//! tail = "0 deg"
//!
//! [detector]                                          # optional; see DetectorOptions
//! min_duration = "40 s"
//! ```
//!
//! A value is read as `cell × scale + offset` in the column's unit, then converted to SI.

use crate::files::toml_text::line_of;
use serde::Deserialize;
use toml::Spanned;

use super::segments::DetectorOptions;
use super::FieldLogError;
use crate::dynamics::Controls;
use crate::units::{parse_quantity, Dimension};

/// The logged quantities, in the order of the `[columns]` table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum Quantity {
    Time,
    Depth,
    Pitch,
    Roll,
    Yaw,
    Lat,
    Lon,
    Sensor,
    M0,
    Rp1,
    Tail,
}

impl Quantity {
    pub const ALL: [Quantity; 11] = [
        Quantity::Time,
        Quantity::Depth,
        Quantity::Pitch,
        Quantity::Roll,
        Quantity::Yaw,
        Quantity::Lat,
        Quantity::Lon,
        Quantity::Sensor,
        Quantity::M0,
        Quantity::Rp1,
        Quantity::Tail,
    ];

    /// The key in `[columns]`.
    pub fn key(self) -> &'static str {
        match self {
            Quantity::Time => "time",
            Quantity::Depth => "depth",
            Quantity::Pitch => "pitch",
            Quantity::Roll => "roll",
            Quantity::Yaw => "yaw",
            Quantity::Lat => "lat",
            Quantity::Lon => "lon",
            Quantity::Sensor => "sensor",
            Quantity::M0 => "m0",
            Quantity::Rp1 => "r_p1",
            Quantity::Tail => "tail",
        }
    }

    /// The dimension the column's unit must have (`None`: the sensor, any unit).
    pub fn dimension(self) -> Option<Dimension> {
        match self {
            Quantity::Time => Some(Dimension::TIME),
            Quantity::Depth | Quantity::Rp1 => Some(Dimension::LENGTH),
            Quantity::Pitch | Quantity::Roll | Quantity::Yaw | Quantity::Lat | Quantity::Lon | Quantity::Tail => Some(Dimension::ANGLE),
            Quantity::M0 => Some(Dimension::MASS),
            Quantity::Sensor => None,
        }
    }

    /// Whether a log must map it.
    pub fn required(self) -> bool {
        matches!(self, Quantity::Time | Quantity::Depth | Quantity::Pitch | Quantity::Roll | Quantity::Yaw)
    }
}

/// One mapped column: SI value = (cell × scale + offset) × factor.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnMap {
    pub quantity: Quantity,
    /// The CSV header name.
    pub column: String,
    /// The unit as written.
    pub unit: String,
    /// SI per unit (1 for the sensor).
    pub factor: f64,
    pub scale: f64,
    pub offset: f64,
    /// Line of the entry in the mapping file.
    pub line: usize,
}

impl ColumnMap {
    /// The SI value of a cell's number.
    pub fn si(&self, cell: f64) -> f64 {
        (cell * self.scale + self.offset) * self.factor
    }
}

/// Controls held constant over a time range `[from, to)` (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct ControlRange {
    pub from: f64,
    pub to: f64,
    /// m0, r_p1, tail; `None` where a column gives that control.
    pub m0: Option<f64>,
    pub r_p1: Option<f64>,
    pub tail: Option<f64>,
    pub line: usize,
}

/// A parsed mapping file.
#[derive(Debug, Clone, PartialEq)]
pub struct Mapping {
    pub origin: String,
    pub columns: Vec<ColumnMap>,
    pub controls: Vec<ControlRange>,
    pub detector: DetectorOptions,
}

impl Mapping {
    /// The column mapped to `q`, if any.
    pub fn column(&self, q: Quantity) -> Option<&ColumnMap> {
        self.columns.iter().find(|c| c.quantity == q)
    }

    /// The controls at time `t` from the `[[controls]]` ranges and the row's control columns
    /// (`None` where a control has neither).
    pub fn controls_at(&self, t: f64, columns: [Option<f64>; 3]) -> Option<Controls> {
        let range = self.controls.iter().find(|r| t >= r.from && t < r.to);
        let pick = |i: usize| columns[i].or_else(|| range.and_then(|r| [r.m0, r.r_p1, r.tail][i]));
        Some(Controls::new(pick(0)?, pick(1)?, pick(2)?))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMapping {
    columns: Spanned<RawColumns>,
    #[serde(default)]
    controls: Vec<Spanned<RawControls>>,
    detector: Option<Spanned<RawDetector>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawColumns {
    time: Option<Spanned<RawColumn>>,
    depth: Option<Spanned<RawColumn>>,
    pitch: Option<Spanned<RawColumn>>,
    roll: Option<Spanned<RawColumn>>,
    yaw: Option<Spanned<RawColumn>>,
    lat: Option<Spanned<RawColumn>>,
    lon: Option<Spanned<RawColumn>>,
    sensor: Option<Spanned<RawColumn>>,
    m0: Option<Spanned<RawColumn>>,
    r_p1: Option<Spanned<RawColumn>>,
    tail: Option<Spanned<RawColumn>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawColumn {
    column: String,
    unit: Spanned<String>,
    scale: Option<Spanned<f64>>,
    offset: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawControls {
    from: Spanned<String>,
    to: Spanned<String>,
    m0: Option<Spanned<String>>,
    r_p1: Option<Spanned<String>>,
    tail: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDetector {
    min_duration: Option<Spanned<String>>,
    window: Option<Spanned<String>>,
    pitch_band: Option<Spanned<String>>,
    roll_band: Option<Spanned<String>>,
    depth_rate_band: Option<Spanned<String>>,
    yaw_rate_band: Option<Spanned<String>>,
    spiral_yaw_rate: Option<Spanned<String>>,
    min_depth_rate: Option<Spanned<String>>,
    surface_depth: Option<Spanned<String>>,
    m0_tolerance: Option<Spanned<String>>,
    r_p1_tolerance: Option<Spanned<String>>,
    tail_tolerance: Option<Spanned<String>>,
}


/// Parse a mapping file's text; `origin` names it in messages. Every error names the
/// origin, the line and the field.
pub fn parse(text: &str, origin: &str) -> Result<Mapping, FieldLogError> {
    let at = |span: std::ops::Range<usize>| line_of(text, span.start);
    let raw: RawMapping = toml::from_str(text).map_err(|e| FieldLogError::MapSyntax {
        origin: origin.into(),
        line: e.span().map(|s| line_of(text, s.start)),
        message: e.message().trim().to_string(),
    })?;
    let cols_line = at(raw.columns.span());
    let c = raw.columns.into_inner();
    let entries = [c.time, c.depth, c.pitch, c.roll, c.yaw, c.lat, c.lon, c.sensor, c.m0, c.r_p1, c.tail];
    let mut columns = Vec::new();
    for (q, entry) in Quantity::ALL.into_iter().zip(entries) {
        let Some(entry) = entry else {
            if q.required() {
                return Err(FieldLogError::MapMissing { origin: origin.into(), line: cols_line, field: format!("columns.{}", q.key()) });
            }
            continue;
        };
        let line = at(entry.span());
        let e = entry.into_inner();
        let field = format!("columns.{}", q.key());
        let unit_line = at(e.unit.span());
        let unit = e.unit.into_inner();
        let factor = match q.dimension() {
            None => 1.0,
            Some(dim) => parse_quantity(&format!("1 {unit}"), dim).map_err(|source| FieldLogError::MapUnit {
                origin: origin.into(),
                line: unit_line,
                field: format!("{field}.unit"),
                unit: unit.clone(),
                source,
            })?,
        };
        let number = |v: Option<Spanned<f64>>, name: &str, default: f64| -> Result<f64, FieldLogError> {
            let Some(v) = v else { return Ok(default) };
            let l = at(v.span());
            let x = v.into_inner();
            if !x.is_finite() || (name == "scale" && x == 0.0) {
                return Err(FieldLogError::MapValue {
                    origin: origin.into(),
                    line: l,
                    field: format!("{field}.{name}"),
                    written: x.to_string(),
                    allowed: if name == "scale" { "a finite nonzero number" } else { "a finite number" }.into(),
                });
            }
            Ok(x)
        };
        let scale = number(e.scale, "scale", 1.0)?;
        let offset = number(e.offset, "offset", 0.0)?;
        if let Some(other) = columns.iter().find(|o: &&ColumnMap| o.column == e.column) {
            return Err(FieldLogError::MapValue {
                origin: origin.into(),
                line,
                field: format!("{field}.column"),
                written: e.column.clone(),
                allowed: format!("a column not mapped already (columns.{} maps it)", other.quantity.key()),
            });
        }
        columns.push(ColumnMap { quantity: q, column: e.column, unit, factor, scale, offset, line });
    }
    let has = |q: Quantity| columns.iter().any(|c| c.quantity == q);
    if has(Quantity::Lat) != has(Quantity::Lon) {
        let (given, missing) = if has(Quantity::Lat) { ("lat", "lon") } else { ("lon", "lat") };
        return Err(FieldLogError::MapMissing { origin: origin.into(), line: cols_line, field: format!("columns.{missing} (columns.{given} is given; a fix needs both)") });
    }

    let mut controls = Vec::new();
    for (i, r) in raw.controls.into_iter().enumerate() {
        let line = at(r.span());
        let r = r.into_inner();
        let name = |k: &str| format!("controls[{}].{k}", i + 1);
        let q = |v: Spanned<String>, k: &str, dim: Dimension| -> Result<f64, FieldLogError> {
            let l = at(v.span());
            parse_quantity(v.get_ref(), dim).map_err(|source| FieldLogError::MapQuantity { origin: origin.into(), line: l, field: name(k), source })
        };
        let from = q(r.from, "from", Dimension::TIME)?;
        let to = q(r.to, "to", Dimension::TIME)?;
        if !(to > from) {
            return Err(FieldLogError::MapValue { origin: origin.into(), line, field: name("to"), written: crate::units::format_si(to, Dimension::TIME), allowed: format!("a time after from = {}", crate::units::format_si(from, Dimension::TIME)) });
        }
        let control = |v: Option<Spanned<String>>, quantity: Quantity, dim: Dimension| -> Result<Option<f64>, FieldLogError> {
            match v {
                None => Ok(None),
                Some(v) => {
                    if has(quantity) {
                        return Err(FieldLogError::MapConflict { origin: origin.into(), line: at(v.span()), field: name(quantity.key()), other: format!("columns.{}", quantity.key()) });
                    }
                    q(v, quantity.key(), dim).map(Some)
                }
            }
        };
        let m0 = control(r.m0, Quantity::M0, Dimension::MASS)?;
        let r_p1 = control(r.r_p1, Quantity::Rp1, Dimension::LENGTH)?;
        let tail = control(r.tail, Quantity::Tail, Dimension::ANGLE)?;
        if let Some(prev) = controls.iter().find(|p: &&ControlRange| from < p.to && p.from < to) {
            return Err(FieldLogError::MapValue {
                origin: origin.into(),
                line,
                field: name("from"),
                written: crate::units::format_si(from, Dimension::TIME),
                allowed: format!("a range that does not overlap the one at line {}", prev.line),
            });
        }
        controls.push(ControlRange { from, to, m0, r_p1, tail, line });
    }
    // every control from a column or from some range
    for q in [Quantity::M0, Quantity::Rp1, Quantity::Tail] {
        let in_ranges = controls.iter().any(|r| match q {
            Quantity::M0 => r.m0.is_some(),
            Quantity::Rp1 => r.r_p1.is_some(),
            _ => r.tail.is_some(),
        });
        if !has(q) && !in_ranges {
            return Err(FieldLogError::MapMissing {
                origin: origin.into(),
                line: cols_line,
                field: format!("columns.{k} (or {k} in a [[controls]] range: the logged controls are needed)", k = q.key()),
            });
        }
    }

    let mut detector = DetectorOptions::default();
    if let Some(d) = raw.detector {
        let d = d.into_inner();
        let set = |v: Option<Spanned<String>>, k: &str, dim: Dimension, target: &mut f64| -> Result<(), FieldLogError> {
            let Some(v) = v else { return Ok(()) };
            let l = at(v.span());
            let x = parse_quantity(v.get_ref(), dim).map_err(|source| FieldLogError::MapQuantity { origin: origin.into(), line: l, field: format!("detector.{k}"), source })?;
            if !(x > 0.0) {
                return Err(FieldLogError::MapValue { origin: origin.into(), line: l, field: format!("detector.{k}"), written: v.into_inner(), allowed: "a positive value".into() });
            }
            *target = x;
            Ok(())
        };
        let o = &mut detector;
        set(d.min_duration, "min_duration", Dimension::TIME, &mut o.min_duration)?;
        set(d.window, "window", Dimension::TIME, &mut o.window)?;
        set(d.pitch_band, "pitch_band", Dimension::ANGLE, &mut o.pitch_band)?;
        set(d.roll_band, "roll_band", Dimension::ANGLE, &mut o.roll_band)?;
        set(d.depth_rate_band, "depth_rate_band", Dimension::SPEED, &mut o.depth_rate_band)?;
        set(d.yaw_rate_band, "yaw_rate_band", Dimension::ANGULAR_RATE, &mut o.yaw_rate_band)?;
        set(d.spiral_yaw_rate, "spiral_yaw_rate", Dimension::ANGULAR_RATE, &mut o.spiral_yaw_rate)?;
        set(d.min_depth_rate, "min_depth_rate", Dimension::SPEED, &mut o.min_depth_rate)?;
        set(d.surface_depth, "surface_depth", Dimension::LENGTH, &mut o.surface_depth)?;
        set(d.m0_tolerance, "m0_tolerance", Dimension::MASS, &mut o.m0_tolerance)?;
        set(d.r_p1_tolerance, "r_p1_tolerance", Dimension::LENGTH, &mut o.r_p1_tolerance)?;
        set(d.tail_tolerance, "tail_tolerance", Dimension::ANGLE, &mut o.tail_tolerance)?;
        if o.window * 2.0 > o.min_duration {
            return Err(FieldLogError::MapValue {
                origin: origin.into(),
                line: cols_line,
                field: "detector.window".into(),
                written: crate::units::format_si(o.window, Dimension::TIME),
                allowed: format!("at most half of detector.min_duration ({})", crate::units::format_si(o.min_duration, Dimension::TIME)),
            });
        }
    }
    Ok(Mapping { origin: origin.into(), columns, controls, detector })
}
