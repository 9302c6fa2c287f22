//! serde helpers for the output convention (docs/output-conventions.md): the library holds
//! angles in radians, and its results write them in degrees, under keys ending `_deg`
//! (angular rates stay rad/s).

use serde::Serializer;

/// An angle held in rad, written in degrees.
pub fn deg<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64(x.to_degrees())
}

/// An optional angle held in rad, written in degrees (`None` as null).
pub fn deg_opt<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match x {
        Some(v) => s.serialize_f64(v.to_degrees()),
        None => s.serialize_none(),
    }
}

/// Values written as one JSON object, under the keys given (each key with its unit), for a
/// fixed-order array whose entries have different meanings and units.
pub fn keyed<S: Serializer, T: serde::Serialize>(s: S, entries: &[(&str, T)]) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeMap;
    let mut m = s.serialize_map(Some(entries.len()))?;
    for (k, v) in entries {
        m.serialize_entry(k, v)?;
    }
    m.end()
}
