//! Reading matrices from a JSON object: each a nested row-major array (`[[1, 2], [3, 4]]`),
//! or a bare number for a 1×1 matrix. Every message names the key, and where it applies the
//! row, the column and the shape.

use nalgebra::DMatrix;
use serde_json::{Map, Value};

/// Short description of a JSON value's type for messages.
pub fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

const FORM: &str = "write a matrix as an array of rows, e.g. [[1, 0], [0, 1]]; a row vector as [[1, 2, 3]], a column as [[1], [2], [3]]";

/// The matrix under `key`, or a message naming the key (and row and column) if it is not a
/// rectangular array of numbers. Rows and columns in messages count from 1.
pub fn matrix(obj: &Map<String, Value>, key: &str) -> Result<DMatrix<f64>, String> {
    let v = obj.get(key).ok_or_else(|| format!("\"{key}\" is missing"))?;
    if let Value::Number(x) = v {
        return Ok(DMatrix::from_element(1, 1, number(x, key, 1, 1)?));
    }
    let rows = v.as_array().ok_or_else(|| format!("\"{key}\" is {}, not a matrix: {FORM}", kind(v)))?;
    let mut data: Vec<Vec<f64>> = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        let entries = match row {
            Value::Array(r) => r,
            Value::Number(_) => {
                return Err(format!("\"{key}\" is a flat array of {} numbers, not an array of rows: {FORM}", rows.len()))
            }
            other => return Err(format!("\"{key}\": row {} is {}, not an array of numbers: {FORM}", i + 1, kind(other))),
        };
        let mut out = Vec::with_capacity(entries.len());
        for (j, e) in entries.iter().enumerate() {
            match e {
                Value::Number(x) => out.push(number(x, key, i + 1, j + 1)?),
                other => {
                    return Err(format!(
                        "\"{key}\": the entry at row {}, column {} is {} ({}), not a number",
                        i + 1,
                        j + 1,
                        kind(other),
                        other
                    ))
                }
            }
        }
        if let Some(first) = data.first() {
            if out.len() != first.len() {
                return Err(format!(
                    "\"{key}\" is not rectangular: row {} has {} entries but row 1 has {}",
                    i + 1,
                    out.len(),
                    first.len()
                ));
            }
        }
        data.push(out);
    }
    let ncols = data.first().map_or(0, Vec::len);
    Ok(DMatrix::from_fn(data.len(), ncols, |i, j| data[i][j]))
}

fn number(x: &serde_json::Number, key: &str, row: usize, col: usize) -> Result<f64, String> {
    match x.as_f64() {
        Some(v) if v.is_finite() => Ok(v),
        _ => Err(format!("\"{key}\": the entry at row {row}, column {col} ({x}) is not a finite number")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obj(text: &str) -> Map<String, Value> {
        serde_json::from_str(text).unwrap()
    }

    #[test]
    fn shapes_and_messages() {
        let o = obj(r#"{"A": [[1, 2, 3], [4, 5, 6]], "r": 2.5, "col": [[1], [2]], "e": [], "flat": [1, 2],
            "ragged": [[1, 2], [3]], "str": [[1, "x"]], "obj": {"a": 1}, "rowstr": [[1], "2"]}"#);
        let a = matrix(&o, "A").unwrap();
        assert_eq!((a.nrows(), a.ncols()), (2, 3));
        assert_eq!(a[(1, 0)], 4.0);
        assert_eq!(a[(0, 2)], 3.0);
        assert_eq!(matrix(&o, "r").unwrap(), DMatrix::from_element(1, 1, 2.5));
        assert_eq!(matrix(&o, "col").unwrap().shape(), (2, 1));
        assert_eq!(matrix(&o, "e").unwrap().shape(), (0, 0));
        assert_eq!(matrix(&o, "missing").unwrap_err(), "\"missing\" is missing");
        assert!(matrix(&o, "flat").unwrap_err().starts_with("\"flat\" is a flat array of 2 numbers"));
        assert_eq!(matrix(&o, "ragged").unwrap_err(), "\"ragged\" is not rectangular: row 2 has 1 entries but row 1 has 2");
        assert_eq!(matrix(&o, "str").unwrap_err(), "\"str\": the entry at row 1, column 2 is a string (\"x\"), not a number");
        assert!(matrix(&o, "obj").unwrap_err().starts_with("\"obj\" is an object, not a matrix"));
        assert!(matrix(&o, "rowstr").unwrap_err().starts_with("\"rowstr\": row 2 is a string"));
    }
}
