//! Reading a field log: the CSV ([`crate::datafile`]) through its [`Mapping`] into rows in SI
//! units (angles in rad, yaw unwrapped), with the surface GPS fixes and the logged controls.

use super::mapping::{ColumnMap, Mapping, Quantity};
use super::FieldLogError;
use crate::datafile::{parse_number, DataFile, Row};
use crate::dynamics::Controls;

/// One logged row, SI (angles in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogRow {
    /// Line in the CSV (1-based).
    pub line: usize,
    pub t: f64,
    /// Depth (m, positive down).
    pub depth: f64,
    pub pitch: f64,
    pub roll: f64,
    /// Yaw, unwrapped (continuous across ±180°).
    pub yaw: f64,
    /// A GPS fix (latitude, longitude in degrees), where the row has one.
    pub fix: Option<(f64, f64)>,
    pub sensor: Option<f64>,
    /// The logged controls (columns or `[[controls]]` ranges); `None` where the log and the
    /// mapping give none.
    pub controls: Option<Controls>,
}

/// An imported log.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldLog {
    /// The CSV's path or name.
    pub origin: String,
    pub rows: Vec<LogRow>,
    /// The sensor column's unit, if the log has a sensor.
    pub sensor_unit: Option<String>,
}

impl FieldLog {
    /// The rows that carry a GPS fix.
    pub fn fixes(&self) -> impl Iterator<Item = &LogRow> {
        self.rows.iter().filter(|r| r.fix.is_some())
    }
}

/// Read `data` through `map`. A mapped column that is missing, a cell that is not a number (an
/// empty cell is allowed only for lat/lon, sensor and control columns), a time that does not
/// increase, a latitude outside ±90° or a longitude outside ±180°, and a fix with only one of
/// lat/lon are errors naming the line and the column.
pub fn import(data: &DataFile, map: &Mapping) -> Result<FieldLog, FieldLogError> {
    // every mapped column present
    let mut index = Vec::new();
    for c in &map.columns {
        match data.header.iter().position(|h| *h == c.column) {
            Some(i) => index.push((c, i)),
            None => {
                return Err(FieldLogError::MissingColumn {
                    origin: data.origin.clone(),
                    column: c.column.clone(),
                    field: format!("{}:{}: columns.{}", map.origin, c.line, c.quantity.key()),
                    columns: data.header.clone(),
                })
            }
        }
    }
    let get = |q: Quantity| index.iter().find(|(c, _)| c.quantity == q).copied();
    let cell = |row: &Row, m: Option<(&ColumnMap, usize)>, optional: bool| -> Result<Option<f64>, FieldLogError> {
        let Some((c, i)) = m else { return Ok(None) };
        let text = row.cells[i].as_str();
        if text.is_empty() && optional {
            return Ok(None);
        }
        match parse_number(text) {
            Some(x) => Ok(Some(c.si(x))),
            None => Err(FieldLogError::Data(data.not_a_number(row, &c.column, text))),
        }
    };
    let (time, depth, pitch, roll, yaw) = (get(Quantity::Time), get(Quantity::Depth), get(Quantity::Pitch), get(Quantity::Roll), get(Quantity::Yaw));
    let (lat, lon, sensor) = (get(Quantity::Lat), get(Quantity::Lon), get(Quantity::Sensor));
    let (m0, rp1, tail) = (get(Quantity::M0), get(Quantity::Rp1), get(Quantity::Tail));
    let mut rows: Vec<LogRow> = Vec::with_capacity(data.rows.len());
    let mut yaw_offset = 0.0;
    let mut last_yaw: Option<f64> = None;
    for row in &data.rows {
        // a required quantity the mapping lacks (a Mapping built by hand, not by parse)
        let required = |m: Option<(&ColumnMap, usize)>, q: Quantity| {
            cell(row, m, false)?.ok_or_else(|| FieldLogError::MapMissing { origin: map.origin.clone(), line: 1, field: format!("columns.{}", q.key()) })
        };
        let t = required(time, Quantity::Time)?;
        if let Some(prev) = rows.last() {
            if !(t > prev.t) {
                return Err(FieldLogError::TimeNotIncreasing {
                    origin: data.origin.clone(),
                    line: row.line,
                    column: time.map(|(c, _)| c.column.clone()).unwrap_or_default(),
                    t,
                    previous: prev.t,
                    previous_line: prev.line,
                });
            }
        }
        let raw_yaw = required(yaw, Quantity::Yaw)?;
        // unwrap: a jump of more than half a turn between rows is a wrap
        if let Some(prev) = last_yaw {
            let two_pi = std::f64::consts::TAU;
            let d = raw_yaw - prev;
            yaw_offset -= (d / two_pi).round() * two_pi;
        }
        last_yaw = Some(raw_yaw);
        let fix = match (cell(row, lat, true)?, cell(row, lon, true)?) {
            (Some(la), Some(lo)) => {
                let (la, lo) = (la.to_degrees(), lo.to_degrees());
                for (v, limit, (c, _)) in [(la, 90.0, lat.unwrap()), (lo, 180.0, lon.unwrap())] {
                    if !(v.abs() <= limit) {
                        return Err(FieldLogError::OutOfRange {
                            origin: data.origin.clone(),
                            line: row.line,
                            column: c.column.clone(),
                            value: format!("{v}°"),
                            allowed: format!("{} within ±{limit}°", c.quantity.key()),
                        });
                    }
                }
                Some((la, lo))
            }
            (None, None) => None,
            (la, _) => {
                let (given, missing) = if la.is_some() { (lat, lon) } else { (lon, lat) };
                return Err(FieldLogError::HalfFix {
                    origin: data.origin.clone(),
                    line: row.line,
                    given: given.map(|(c, _)| c.column.clone()).unwrap_or_default(),
                    missing: missing.map(|(c, _)| c.column.clone()).unwrap_or_default(),
                });
            }
        };
        let controls = map.controls_at(t, [cell(row, m0, true)?, cell(row, rp1, true)?, cell(row, tail, true)?]);
        rows.push(LogRow {
            line: row.line,
            t,
            depth: required(depth, Quantity::Depth)?,
            pitch: required(pitch, Quantity::Pitch)?,
            roll: required(roll, Quantity::Roll)?,
            yaw: raw_yaw + yaw_offset,
            fix,
            sensor: cell(row, sensor, true)?,
            controls,
        });
    }
    Ok(FieldLog { origin: data.origin.clone(), rows, sensor_unit: map.column(Quantity::Sensor).map(|c| c.unit.clone()) })
}
