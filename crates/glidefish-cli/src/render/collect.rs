//! A serde serializer that collects one flat result row straight into `(key, Value)` pairs,
//! in the order the fields serialize, with no JSON tree in between (sweeps render 10⁵ rows:
//! `serde_json::to_value` per row cost ~15 % of a 91,805-point sweep).
//!
//! Scalars become [`Value`]s directly; a non-finite number becomes [`Value::Missing`], as
//! serde_json would make it `null`. A compound field (a list of eigenvalues, a nested object)
//! goes through `serde_json::Value` once, exactly as before.

use serde::ser::{self, Impossible, Serialize, SerializeMap, SerializeStruct, Serializer};

use super::record::Value;

/// Why a row could not be collected (a row is always a flat struct or map of named fields).
#[derive(Debug)]
pub struct NotARow(String);

impl std::fmt::Display for NotARow {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NotARow {}

impl ser::Error for NotARow {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        NotARow(msg.to_string())
    }
}

/// The fields of `row`, in serialization order.
pub fn fields<T: Serialize + ?Sized>(row: &T) -> Result<Vec<(String, Value)>, NotARow> {
    row.serialize(RowSerializer)
}

struct RowSerializer;

/// Collects the entries of the row's struct or map.
pub struct Entries {
    out: Vec<(String, Value)>,
    pending_key: Option<String>,
}

fn field_value<T: Serialize + ?Sized>(value: &T) -> Result<Value, NotARow> {
    match value.serialize(ScalarSerializer) {
        Ok(v) => Ok(v),
        Err(Scalar::Compound) => {
            let json = serde_json::to_value(value).map_err(|e| NotARow(e.to_string()))?;
            Ok(Value::from_json(json))
        }
        Err(Scalar::Failed(m)) => Err(NotARow(m)),
    }
}

impl SerializeStruct for Entries {
    type Ok = Vec<(String, Value)>;
    type Error = NotARow;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), NotARow> {
        self.out.push((key.to_string(), field_value(value)?));
        Ok(())
    }
    fn skip_field(&mut self, _key: &'static str) -> Result<(), NotARow> {
        Ok(())
    }
    fn end(self) -> Result<Self::Ok, NotARow> {
        Ok(self.out)
    }
}

impl SerializeMap for Entries {
    type Ok = Vec<(String, Value)>;
    type Error = NotARow;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), NotARow> {
        match field_value(key)? {
            Value::Text(k) => {
                self.pending_key = Some(k);
                Ok(())
            }
            other => Err(NotARow(format!("a row's keys are names, not {other:?}"))),
        }
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), NotARow> {
        let key = self.pending_key.take().ok_or_else(|| NotARow("a map value without its key".into()))?;
        self.out.push((key, field_value(value)?));
        Ok(())
    }
    fn end(self) -> Result<Self::Ok, NotARow> {
        Ok(self.out)
    }
}

macro_rules! not_a_row {
    ($($name:ident($($arg:ty),*)),* $(,)?) => {
        $(fn $name(self, $(_: $arg),*) -> Result<Self::Ok, NotARow> {
            Err(NotARow(concat!("a result row is a struct or map, not ", stringify!($name)).into()))
        })*
    };
}

impl Serializer for RowSerializer {
    type Ok = Vec<(String, Value)>;
    type Error = NotARow;
    type SerializeSeq = Impossible<Self::Ok, NotARow>;
    type SerializeTuple = Impossible<Self::Ok, NotARow>;
    type SerializeTupleStruct = Impossible<Self::Ok, NotARow>;
    type SerializeTupleVariant = Impossible<Self::Ok, NotARow>;
    type SerializeMap = Entries;
    type SerializeStruct = Entries;
    type SerializeStructVariant = Impossible<Self::Ok, NotARow>;

    fn serialize_struct(self, _name: &'static str, len: usize) -> Result<Entries, NotARow> {
        Ok(Entries { out: Vec::with_capacity(len), pending_key: None })
    }
    fn serialize_map(self, len: Option<usize>) -> Result<Entries, NotARow> {
        Ok(Entries { out: Vec::with_capacity(len.unwrap_or(0)), pending_key: None })
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<Self::Ok, NotARow> {
        value.serialize(self)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _name: &'static str, value: &T) -> Result<Self::Ok, NotARow> {
        value.serialize(self)
    }
    not_a_row!(
        serialize_bool(bool), serialize_i8(i8), serialize_i16(i16), serialize_i32(i32), serialize_i64(i64),
        serialize_u8(u8), serialize_u16(u16), serialize_u32(u32), serialize_u64(u64), serialize_f32(f32),
        serialize_f64(f64), serialize_char(char), serialize_str(&str), serialize_bytes(&[u8]), serialize_none(),
        serialize_unit(), serialize_unit_struct(&'static str), serialize_unit_variant(&'static str, u32, &'static str),
    );
    fn serialize_newtype_variant<T: Serialize + ?Sized>(self, _: &'static str, _: u32, _: &'static str, _: &T) -> Result<Self::Ok, NotARow> {
        Err(NotARow("a result row is a struct or map, not an enum variant".into()))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, NotARow> {
        Err(NotARow("a result row is a struct or map, not a sequence".into()))
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, NotARow> {
        Err(NotARow("a result row is a struct or map, not a tuple".into()))
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeTupleStruct, NotARow> {
        Err(NotARow("a result row is a struct or map, not a tuple".into()))
    }
    fn serialize_tuple_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Self::SerializeTupleVariant, NotARow> {
        Err(NotARow("a result row is a struct or map, not an enum variant".into()))
    }
    fn serialize_struct_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Self::SerializeStructVariant, NotARow> {
        Err(NotARow("a result row is a struct or map, not an enum variant".into()))
    }
}

/// A field that is not a scalar is handed to serde_json instead.
#[derive(Debug)]
enum Scalar {
    Compound,
    Failed(String),
}

impl std::fmt::Display for Scalar {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Scalar::Compound => f.write_str("compound value"),
            Scalar::Failed(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Scalar {}

impl ser::Error for Scalar {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        Scalar::Failed(msg.to_string())
    }
}

struct ScalarSerializer;

/// Numbers as serde_json would read them back: unsigned integers stay integers, every other
/// number is an `f64`, and a non-finite one is absent.
fn num(x: f64) -> Value {
    if x.is_finite() {
        Value::Num(x)
    } else {
        Value::Missing
    }
}

fn signed(x: i64) -> Value {
    if x >= 0 {
        Value::Int(x as u64)
    } else {
        Value::Num(x as f64)
    }
}

impl Serializer for ScalarSerializer {
    type Ok = Value;
    type Error = Scalar;
    type SerializeSeq = Impossible<Value, Scalar>;
    type SerializeTuple = Impossible<Value, Scalar>;
    type SerializeTupleStruct = Impossible<Value, Scalar>;
    type SerializeTupleVariant = Impossible<Value, Scalar>;
    type SerializeMap = Impossible<Value, Scalar>;
    type SerializeStruct = Impossible<Value, Scalar>;
    type SerializeStructVariant = Impossible<Value, Scalar>;

    fn serialize_bool(self, v: bool) -> Result<Value, Scalar> {
        Ok(Value::Bool(v))
    }
    fn serialize_i8(self, v: i8) -> Result<Value, Scalar> {
        Ok(signed(v.into()))
    }
    fn serialize_i16(self, v: i16) -> Result<Value, Scalar> {
        Ok(signed(v.into()))
    }
    fn serialize_i32(self, v: i32) -> Result<Value, Scalar> {
        Ok(signed(v.into()))
    }
    fn serialize_i64(self, v: i64) -> Result<Value, Scalar> {
        Ok(signed(v))
    }
    fn serialize_u8(self, v: u8) -> Result<Value, Scalar> {
        Ok(Value::Int(v.into()))
    }
    fn serialize_u16(self, v: u16) -> Result<Value, Scalar> {
        Ok(Value::Int(v.into()))
    }
    fn serialize_u32(self, v: u32) -> Result<Value, Scalar> {
        Ok(Value::Int(v.into()))
    }
    fn serialize_u64(self, v: u64) -> Result<Value, Scalar> {
        Ok(Value::Int(v))
    }
    fn serialize_f32(self, v: f32) -> Result<Value, Scalar> {
        Ok(num(v.into()))
    }
    fn serialize_f64(self, v: f64) -> Result<Value, Scalar> {
        Ok(num(v))
    }
    fn serialize_char(self, v: char) -> Result<Value, Scalar> {
        Ok(Value::Text(v.to_string()))
    }
    fn serialize_str(self, v: &str) -> Result<Value, Scalar> {
        Ok(Value::Text(v.to_string()))
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<Value, Scalar> {
        Err(Scalar::Compound)
    }
    fn serialize_none(self) -> Result<Value, Scalar> {
        Ok(Value::Missing)
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<Value, Scalar> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<Value, Scalar> {
        Ok(Value::Missing)
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<Value, Scalar> {
        Ok(Value::Missing)
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, variant: &'static str) -> Result<Value, Scalar> {
        Ok(Value::Text(variant.to_string()))
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, value: &T) -> Result<Value, Scalar> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(self, _: &'static str, _: u32, _: &'static str, _: &T) -> Result<Value, Scalar> {
        Err(Scalar::Compound)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, Scalar> {
        Err(Scalar::Compound)
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, Scalar> {
        Err(Scalar::Compound)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeTupleStruct, Scalar> {
        Err(Scalar::Compound)
    }
    fn serialize_tuple_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Self::SerializeTupleVariant, Scalar> {
        Err(Scalar::Compound)
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, Scalar> {
        Err(Scalar::Compound)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeStruct, Scalar> {
        Err(Scalar::Compound)
    }
    fn serialize_struct_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Self::SerializeStructVariant, Scalar> {
        Err(Scalar::Compound)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;

    #[derive(Serialize)]
    struct Inner {
        a: f64,
        b: Option<u32>,
    }

    #[derive(Serialize)]
    struct Row {
        x: f64,
        inf: f64,
        neg: i32,
        n: u64,
        s: &'static str,
        #[serde(skip_serializing_if = "Option::is_none")]
        skipped: Option<f64>,
        none: Option<f64>,
        #[serde(flatten)]
        inner: Inner,
        list: Vec<f64>,
    }

    /// The direct collector gives what the JSON tree gave, field by field.
    #[test]
    fn agrees_with_the_json_tree() {
        let row = Row { x: 0.1 + 0.2, inf: f64::INFINITY, neg: -3, n: 7, s: "a,b", skipped: None, none: None, inner: Inner { a: 1.5, b: None }, list: vec![1.0] };
        let got = fields(&row).unwrap();
        let keys: Vec<&str> = got.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, ["x", "inf", "neg", "n", "s", "none", "a", "b", "list"]);
        let tree = match serde_json::to_value(&row).unwrap() {
            serde_json::Value::Object(m) => m,
            _ => unreachable!(),
        };
        for (k, v) in &got {
            assert_eq!(format!("{v:?}"), format!("{:?}", Value::from_json(tree[k].clone())), "field {k}");
        }
    }

    #[test]
    fn a_scalar_is_not_a_row() {
        assert!(fields(&3.0).is_err());
    }
}
