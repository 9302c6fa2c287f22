//! A typed result row (a library type deriving `Serialize`) as a [`Record`], so that its CSV
//! cells come from the same keys, in the same order, as its JSON.
//!
//! Values map as the JSON does: numbers (`null`, i.e. NaN or a missing `Option`, becomes NaN
//! again, printed `NaN` in CSV), booleans, text, and lists of `{"re", "im"}` objects as
//! eigenvalues. The labels are the keys.

use std::fmt;

use nalgebra::Complex;
use serde::de::{Deserializer, IgnoredAny, MapAccess, Visitor};
use serde::Serialize;

use super::record::{Record, Value};

/// `row` (serializing as one flat object) as a record.
pub fn record<T: Serialize + ?Sized>(row: &T) -> Record {
    // the values exactly (no text round trip for the numbers), the key order from the text
    let serde_json::Value::Object(mut values) = serde_json::to_value(row).expect("a result row serializes") else {
        panic!("a result row is one object")
    };
    let text = serde_json::to_string(row).expect("a result row serializes to JSON");
    let keys = serde_json::Deserializer::from_str(&text).deserialize_map(Keys).expect("a result row is one JSON object");
    Record { fields: keys.into_iter().map(|k| (k.clone(), k.clone(), value(values.remove(&k).unwrap_or_default()))).collect() }
}

fn value(v: serde_json::Value) -> Value {
    use serde_json::Value as J;
    match v {
        J::Null => Value::Num(f64::NAN),
        J::Bool(b) => Value::Bool(b),
        J::Number(n) => match n.as_u64() {
            Some(u) => Value::Int(u),
            None => Value::Num(n.as_f64().unwrap_or(f64::NAN)),
        },
        J::String(s) => Value::Text(s),
        J::Array(a) => Value::Eigen(
            a.iter()
                .map(|z| Complex::new(z["re"].as_f64().unwrap_or(f64::NAN), z["im"].as_f64().unwrap_or(f64::NAN)))
                .collect(),
        ),
        o @ J::Object(_) => Value::Text(o.to_string()),
    }
}

/// A JSON object's keys in their order.
struct Keys;

impl<'de> Visitor<'de> for Keys {
    type Value = Vec<String>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON object")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut out = Vec::new();
        while let Some((k, IgnoredAny)) = map.next_entry::<String, IgnoredAny>()? {
            out.push(k);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::record::{csv_header, csv_row};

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
        let r = record(&Row { z_first: x, missing: Some(-0.19173749395094614), n: 0, ok: false, name: "", ev: vec![] });
        assert_eq!(csv_row(&r), format!("{x:?},{:?},0,false,,\"\"", -0.19173749395094614));
    }

    #[test]
    fn keys_keep_their_order_and_cells_print_as_records_do() {
        let r = record(&Row { z_first: 3.0, missing: None, n: 7, ok: true, name: "a,b", ev: vec![serde_json::json!({"re": -1.0, "im": 0.5})] });
        assert_eq!(csv_header(&r), "z_first,missing,n,ok,name,ev");
        assert_eq!(csv_row(&r), "3.0,NaN,7,true,\"a,b\",\"-1.00000+0.50000i\"");
    }
}
