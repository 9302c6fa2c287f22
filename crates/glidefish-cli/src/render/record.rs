//! One result as an ordered list of named fields, rendered as an aligned table, JSON or CSV.
//! Field names carry their unit (`V_m_s`, `theta_deg`), as the JSON and CSV keys do.

use std::fmt::Write;

use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

use glidefish::equilibrium::record::Labelled;

use super::collect;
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
    pub(crate) fn from_json(v: serde_json::Value) -> Value {
        use serde_json::Value as J;
        match v {
            J::Null => Value::Missing,
            J::Bool(b) => Value::Bool(b),
            J::Number(n) => match n.as_u64() {
                Some(u) if !n.is_f64() => Value::Int(u),
                _ => Value::Num(n.as_f64().unwrap_or(f64::NAN)),
            },
            J::String(s) => Value::Text(s),
            J::Array(items) => Value::Eigen(
                items
                    .iter()
                    .map(|z| Complex::new(z["re"].as_f64().unwrap_or(f64::NAN), z["im"].as_f64().unwrap_or(f64::NAN)))
                    .collect(),
            ),
            o @ J::Object(_) => Value::Text(o.to_string()),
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
    /// A typed result row (a library type serializing as one flat object) as a record: its
    /// keys in the order they serialize, each its own label, the values exactly as serde
    /// gives them (no text round trip for numbers); a JSON `null` (an absent quantity, or a
    /// non-finite number) is [`Value::Missing`].
    pub fn of_row<T: Serialize + ?Sized>(row: &T) -> Record {
        let fields = collect::fields(row).unwrap_or_else(|e| unreachable!("a result row serializes as named fields: {e}"));
        Record { fields: fields.into_iter().map(|(k, v)| (k.clone(), k, v)).collect() }
    }

    /// A typed library record with the human labels of `T::LABELS` (for tables), in the
    /// order the fields serialize (the library tests that it is the labels' order); an
    /// absent optional field is left out. The fields are collected straight from serde (no
    /// JSON tree per row: it matters in sweeps of 10⁵ rows).
    pub fn of<T: Serialize + Labelled>(t: &T) -> Record {
        let values = collect::fields(t).unwrap_or_else(|e| unreachable!("a record serializes as named fields: {e}"));
        let fields = values
            .into_iter()
            .map(|(key, v)| {
                let label = T::LABELS.iter().find(|(k, _)| *k == key).map(|(_, l)| l.to_string());
                debug_assert!(label.is_some(), "key without a label: {key}");
                let label = label.unwrap_or_else(|| key.clone());
                (key, label, v)
            })
            .collect();
        Record { fields }
    }
    pub fn num(&mut self, key: &str, label: &str, v: f64) -> &mut Self {
        self.fields.push((key.into(), label.into(), Value::Num(v)));
        self
    }
    pub fn int(&mut self, key: &str, label: &str, v: u64) -> &mut Self {
        self.fields.push((key.into(), label.into(), Value::Int(v)));
        self
    }
    pub fn text(&mut self, key: &str, label: &str, v: impl Into<String>) -> &mut Self {
        self.fields.push((key.into(), label.into(), Value::Text(v.into())));
        self
    }
}

/// Eigenvalues in one CSV cell (1/s): `re` for a real one, `re+imi` otherwise, each number
/// exact (shortest round trip), joined by ", " (docs/output-conventions.md).
fn eigen_csv(ev: &[Complex<f64>]) -> String {
    ev.iter().map(|z| if z.im == 0.0 { format!("{:?}", z.re) } else { format!("{:?}{:+?}i", z.re, z.im) }).collect::<Vec<_>>().join(", ")
}

/// Eigenvalues for people: five decimals.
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
        Value::Eigen(ev) => format!("\"{}\"", eigen_csv(ev)),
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

/// The units the user typed the inputs in, by key (issue 15, defect 2): human output (tables,
/// legends) shows `m0 (g) 25` for `--m0 25g`, where CSV and JSON keep the SI key `m0_kg`
/// (docs/output-conventions.md).
#[derive(Debug, Clone, Default)]
pub struct Typed {
    /// (key, unit as typed, its SI factor)
    units: Vec<(String, String, f64)>,
}

impl Typed {
    /// The units of `(key, text as typed, dimension)`; a text without a readable unit keeps
    /// the key's own unit.
    pub fn of(inputs: &[(&str, &str, glidefish::units::Dimension)]) -> Typed {
        let units = inputs
            .iter()
            .filter_map(|(key, text, dim)| glidefish::units::range::unit_of(text, *dim).map(|(u, f)| (key.to_string(), u, f)))
            .collect();
        Typed { units }
    }
    /// `x` (in the key's unit: SI, or degrees for a `_deg` key) in the typed unit, and that
    /// unit, if the user typed one for `key`.
    pub fn show(&self, key: &str, x: f64) -> Option<(f64, &str)> {
        let (_, unit, factor) = self.units.iter().find(|(k, _, _)| k == key)?;
        let si = if key.ends_with("_deg") { x.to_radians() } else { x };
        Some((glidefish::units::decimal::snap(si / factor), unit.as_str()))
    }
    /// The record with the typed inputs in their typed units, labelled so: `m0 (g)`.
    pub fn apply(&self, r: &Record) -> Record {
        let mut out = r.clone();
        for (key, label, v) in &mut out.fields {
            if let Value::Num(x) = v {
                if let Some((y, unit)) = self.show(key, *x) {
                    let name = label.split(" (").next().unwrap_or(label).to_string();
                    *label = format!("{name} ({unit})");
                    *v = Value::Num(y);
                }
            }
        }
        out
    }
}

/// Render one record, the table in the units the user typed.
pub fn render_typed(r: &Record, f: Format, typed: &Typed) -> String {
    match f {
        Format::Table => to_table(&typed.apply(r)),
        f => render(r, f),
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Row {
        z_first: f64,
        missing: Option<f64>,
        n: u64,
        ok: bool,
        name: &'static str,
        ev: Vec<serde_json::Value>,
    }

    #[test]
    fn numbers_are_exact() {
        let x = 0.16908521453163639;
        let r = Record::of_row(&Row { z_first: x, missing: Some(-0.19173749395094614), n: 0, ok: false, name: "", ev: vec![] });
        assert_eq!(csv_row(&r), format!("{x:?},{:?},0,false,,\"\"", -0.19173749395094614));
    }

    /// Eigenvalues in CSV are exact: every digit of both parts, a real one without "+0i".
    #[test]
    fn eigenvalues_in_csv_are_exact() {
        let (re, im) = (-0.12345678901234567, 2.0 / 3.0);
        let cell = eigen_csv(&[Complex::new(re, -im), Complex::new(-3.0, 0.0)]);
        assert_eq!(cell, format!("{re:?}-{im:?}i, -3.0"));
        let first = cell.split(", ").next().unwrap();
        let (a, b) = first.trim_end_matches('i').split_at(first[1..].find('-').unwrap() + 1);
        assert_eq!((a.parse::<f64>().unwrap(), b.parse::<f64>().unwrap()), (re, -im));
    }

    #[test]
    fn keys_keep_their_order_and_absent_values_are_missing() {
        let r = Record::of_row(&Row { z_first: 3.0, missing: None, n: 7, ok: true, name: "a,b", ev: vec![serde_json::json!({"re": -1.0, "im": 0.5})] });
        assert_eq!(csv_header(&r), "z_first,missing,n,ok,name,ev");
        assert_eq!(csv_row(&r), "3.0,,7,true,\"a,b\",\"-1.0+0.5i\"");
        assert!(to_table(&r).lines().any(|l| l.starts_with("missing") && l.ends_with("none")));
        assert_eq!(to_json(&r), "{\"z_first\": 3.0, \"missing\": null, \"n\": 7, \"ok\": true, \"name\": \"a,b\", \"ev\": [{\"re\": -1.0, \"im\": 0.5}]}");
    }
}
