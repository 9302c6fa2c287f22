//! One result as an ordered list of named fields, rendered as an aligned table, JSON or CSV.
//! Field names carry their unit (`V_m_s`, `theta_deg`), as the JSON and CSV keys do.

use std::fmt::Write;

use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

use glidefish::equilibrium::record::Labelled;

use super::json::{self, Layout};

use clap::ValueEnum;
use nalgebra::Complex;

/// Output format of analysis commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Format {
    /// Aligned table for people.
    #[default]
    Table,
    /// One JSON object (keys carry units).
    Json,
    /// A header line and one row per result.
    Csv,
}

/// A field value.
#[derive(Debug, Clone)]
pub enum Value {
    Num(f64),
    Int(u64),
    Bool(bool),
    Text(String),
    /// Eigenvalues in 1/s.
    Eigen(Vec<Complex<f64>>),
    /// A quantity that does not exist here (the time constant of an unstable motion): JSON
    /// `null`, an empty CSV cell, "none" in tables.
    Missing,
}

impl Value {
    fn from_json(v: &serde_json::Value) -> Value {
        use serde_json::Value as J;
        match v {
            J::Null => Value::Missing,
            J::Bool(b) => Value::Bool(*b),
            J::Number(n) if !n.is_f64() && n.as_u64().is_some() => Value::Int(n.as_u64().unwrap_or_default()),
            J::Number(n) => Value::Num(n.as_f64().unwrap_or(f64::NAN)),
            J::String(s) => Value::Text(s.clone()),
            J::Array(items) => Value::Eigen(
                items
                    .iter()
                    .map(|z| Complex::new(z["re"].as_f64().unwrap_or(f64::NAN), z["im"].as_f64().unwrap_or(f64::NAN)))
                    .collect(),
            ),
            J::Object(_) => Value::Text(v.to_string()),
        }
    }
}

/// An ordered record: (key with unit, human label, value).
#[derive(Debug, Clone, Default)]
pub struct Record {
    pub fields: Vec<(String, String, Value)>,
}

impl Record {
    pub fn new() -> Self {
        Record::default()
    }
    /// A typed library record, its fields in the order of `T::LABELS` (the order they
    /// serialize in), each with its label; an absent optional field is left out, a JSON
    /// `null` (a non-finite number) becomes NaN.
    pub fn of<T: Serialize + Labelled>(t: &T) -> Record {
        let map = match serde_json::to_value(t) {
            Ok(serde_json::Value::Object(map)) => map,
            other => unreachable!("a record serializes to a JSON object, not {other:?}"),
        };
        debug_assert!(map.keys().all(|k| T::LABELS.iter().any(|(key, _)| key == k)), "a key without a label: {:?}", map.keys());
        let fields = T::LABELS
            .iter()
            .filter_map(|(key, label)| map.get(*key).map(|v| (key.to_string(), label.to_string(), Value::from_json(v))))
            .collect();
        Record { fields }
    }
    /// Add a number; `label` is the human-readable name for the table.
    pub fn num(&mut self, key: &str, label: &str, v: f64) -> &mut Self {
        self.fields.push((key.into(), label.into(), Value::Num(v)));
        self
    }
    pub fn int(&mut self, key: &str, label: &str, v: u64) -> &mut Self {
        self.fields.push((key.into(), label.into(), Value::Int(v)));
        self
    }
    pub fn flag(&mut self, key: &str, label: &str, v: bool) -> &mut Self {
        self.fields.push((key.into(), label.into(), Value::Bool(v)));
        self
    }
    pub fn text(&mut self, key: &str, label: &str, v: impl Into<String>) -> &mut Self {
        self.fields.push((key.into(), label.into(), Value::Text(v.into())));
        self
    }
    pub fn eigen(&mut self, key: &str, label: &str, v: &[Complex<f64>]) -> &mut Self {
        self.fields.push((key.into(), label.into(), Value::Eigen(v.to_vec())));
        self
    }
}

fn eigen_text(ev: &[Complex<f64>]) -> String {
    ev.iter()
        .map(|z| if z.im.abs() < 1e-12 { format!("{:.5}", z.re) } else { format!("{:.5}{:+.5}i", z.re, z.im) })
        .collect::<Vec<_>>()
        .join(", ")
}

/// A record serializes as a JSON object with its keys in order (eigenvalues as
/// `[{"re", "im"}]` in 1/s); [`crate::render::json`] writes it.
impl Serialize for Record {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        let mut map = ser.serialize_map(Some(self.fields.len()))?;
        for (k, _, v) in &self.fields {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

impl Serialize for Value {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        match self {
            Value::Num(x) => ser.serialize_f64(*x),
            Value::Int(x) => ser.serialize_u64(*x),
            Value::Bool(b) => ser.serialize_bool(*b),
            Value::Text(t) => ser.serialize_str(t),
            Value::Eigen(ev) => ser.collect_seq(ev.iter().map(|z| Eigenvalue { re: z.re, im: z.im })),
            Value::Missing => ser.serialize_none(),
        }
    }
}

/// An eigenvalue in JSON (1/s).
#[derive(Serialize)]
struct Eigenvalue {
    re: f64,
    im: f64,
}

/// JSON object with keys in order (one line).
pub fn to_json(r: &Record) -> String {
    json::to_string(r, Layout::Records)
}

fn csv_cell(v: &Value) -> String {
    match v {
        Value::Num(x) => format!("{x:?}"),
        Value::Int(x) => x.to_string(),
        Value::Bool(b) => b.to_string(),
        Value::Text(t) => {
            if t.contains(',') || t.contains('"') {
                format!("\"{}\"", t.replace('"', "\"\""))
            } else {
                t.clone()
            }
        }
        Value::Eigen(ev) => format!("\"{}\"", eigen_text(ev)),
        Value::Missing => String::new(),
    }
}

/// CSV header line for records of this shape.
pub fn csv_header(r: &Record) -> String {
    r.fields.iter().map(|(k, _, _)| k.as_str()).collect::<Vec<_>>().join(",")
}

/// CSV data line.
pub fn csv_row(r: &Record) -> String {
    r.fields.iter().map(|(_, _, v)| csv_cell(v)).collect::<Vec<_>>().join(",")
}

/// Aligned two-column table for people.
pub fn to_table(r: &Record) -> String {
    let w = r.fields.iter().map(|(_, l, _)| l.chars().count()).max().unwrap_or(0);
    let mut s = String::new();
    for (_, label, v) in &r.fields {
        let val = match v {
            Value::Num(x) => {
                if x.abs() >= 1e-3 && x.abs() < 1e5 || *x == 0.0 {
                    format!("{x:.6}")
                } else {
                    format!("{x:.6e}")
                }
            }
            Value::Int(x) => x.to_string(),
            Value::Bool(b) => if *b { "yes" } else { "no" }.to_string(),
            Value::Text(t) => t.clone(),
            Value::Eigen(ev) => eigen_text(ev),
            Value::Missing => "none".to_string(),
        };
        let _ = writeln!(s, "{label:<w$}  {val}");
    }
    s
}

/// Render one record.
pub fn render(r: &Record, f: Format) -> String {
    match f {
        Format::Table => to_table(r),
        Format::Json => to_json(r) + "\n",
        Format::Csv => format!("{}\n{}\n", csv_header(r), csv_row(r)),
    }
}

/// An error as a JSON object (for `--format json`).
pub fn error_json(kind: &str, message: &str) -> String {
    json::line(&json::ErrorObject { error: message, kind })
}
