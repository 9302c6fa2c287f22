//! Writing new values into a vehicle file's text ([`update_vehicle_source`]), keeping every
//! comment and the order of the fields: each updated field becomes
//! `{ value = "...", provenance = "identified", note = "..." }` in the unit it was written in.
//! `glidefish identify --write-vehicle` writes fitted values with it.

use std::ops::Range;

use super::file::{field_value_span, parse_vehicle_document};
use super::VehicleError;
use crate::units::{parse_quantity, Dimension};

/// A new value for one field of a vehicle file.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldUpdate {
    /// Dotted path, as in [`crate::vehicle::FieldInfo::path`]: `"mass.mw_rw3"`.
    pub path: String,
    /// The new value in the field's SI unit (see `FieldInfo::si_unit`).
    pub si_value: f64,
    /// Goes into `note = "..."`; say what the value was fitted to.
    pub note: String,
}

/// Why a vehicle file could not be updated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UpdateError {
    /// The original text is not a valid vehicle file.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    #[error("{path}: the vehicle file has no such field")]
    NoSuchField { path: String },
    #[error("{path}: the new value {value} is not finite")]
    NonFinite { path: String, value: f64 },
    #[error("{path}: the updated file does not read back ({message}); this is a bug")]
    RoundTrip { path: String, message: String },
}

/// Split a written quantity into its number and unit text (`"0.0060 kg*m"` → ("0.0060",
/// "kg*m"), `"30g"` → ("30", "g")).
fn split_written(written: &str) -> (String, String) {
    let t = written.trim().replace('\u{2212}', "-");
    let b = t.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.' || b[i] == b'_') {
        i += 1;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut k = i + 1;
        if k < b.len() && (b[k] == b'+' || b[k] == b'-') {
            k += 1;
        }
        if k < b.len() && b[k].is_ascii_digit() {
            while k < b.len() && b[k].is_ascii_digit() {
                k += 1;
            }
            i = k;
        }
    }
    (t[..i].to_string(), t[i..].trim().to_string())
}

/// `x` to `sig` significant digits, without trailing zeros; scientific outside
/// 1e-4 ≤ |x| < 1e6.
fn format_significant(x: f64, sig: usize) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs();
    let trim = |s: String| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if (1e-4..1e6).contains(&mag) {
        let e = mag.log10().floor() as i32;
        let decimals = (sig as i32 - 1 - e).clamp(0, 20) as usize;
        trim(format!("{x:.decimals$}"))
    } else {
        let s = format!("{x:.*e}", sig.saturating_sub(1));
        match s.split_once('e') {
            Some((mant, exp)) => format!("{}e{exp}", trim(mant.to_string())),
            None => s,
        }
    }
}

fn toml_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for ch in s.chars() {
        match ch {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if (c as u32) < 0x20 || c as u32 == 0x7f => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Rewrite a vehicle file's text with new values: each updated field becomes
/// `{ value = "<number> <unit>", provenance = "identified", note = "<note>" }`, the unit
/// being the one the file wrote (the number converted to it) or none for a dimensionless
/// value; the number has up to 10 significant digits (round the SI value first to the
/// precision the fit justifies). Everything else — comments, blank lines, the order and the
/// spelling of every other field — is kept byte for byte. The result is parsed again and
/// checked to give the new values.
///
/// ```
/// use glidefish::vehicle::writer::{update_vehicle_source, FieldUpdate};
/// let src = glidefish::vehicle::builtin::source("miniature-glider").unwrap();
/// let up = FieldUpdate { path: "mass.mw_rw3".into(), si_value: 0.00612, note: "fit of Table 5.2".into() };
/// let new = update_vehicle_source(src, "builtin:miniature-glider", &[up]).unwrap();
/// assert!(new.contains(r#"mw_rw3  = { value = "0.00612 kg*m", provenance = "identified", note = "fit of Table 5.2" }"#));
/// let v = glidefish::vehicle::parse_vehicle(&new, "new").unwrap();
/// assert_eq!(v.mass.mw_rw[2], 0.00612);
/// ```
pub fn update_vehicle_source(source: &str, origin: &str, updates: &[FieldUpdate]) -> Result<String, UpdateError> {
    let doc = parse_vehicle_document(source, origin)?;
    let mut edits: Vec<(Range<usize>, String, &FieldUpdate)> = Vec::new();
    for up in updates {
        let field = doc
            .vehicle
            .fields
            .iter()
            .find(|f| f.path == up.path)
            .ok_or_else(|| UpdateError::NoSuchField { path: up.path.clone() })?;
        if !up.si_value.is_finite() {
            return Err(UpdateError::NonFinite { path: up.path.clone(), value: up.si_value });
        }
        let span = field_value_span(source, &up.path).ok_or_else(|| UpdateError::NoSuchField { path: up.path.clone() })?;
        let (_, unit) = split_written(&field.written);
        let value_text = if unit.is_empty() || unit == "1" {
            format_significant(up.si_value, 10)
        } else {
            // the unit's factor (any dimension with the field's SI unit reads it alike)
            match parse_quantity(&format!("1 {unit}"), dimension_of(field.si_unit)) {
                Ok(factor) if factor.is_finite() && factor != 0.0 => {
                    format!("{} {unit}", format_significant(up.si_value / factor, 10))
                }
                _ => format!("{} {}", format_significant(up.si_value, 10), field.si_unit),
            }
        };
        let text = format!(
            "{{ value = {}, provenance = \"identified\", note = {} }}",
            toml_string(&value_text),
            toml_string(&up.note)
        );
        edits.push((span, text, up));
    }
    edits.sort_by_key(|(span, _, _)| std::cmp::Reverse(span.start));
    let mut out = source.to_string();
    for (span, text, _) in &edits {
        out.replace_range(span.clone(), text);
    }
    // Read it back: every updated field must hold the new value (to the written digits).
    let back = parse_vehicle_document(&out, origin).map_err(|e| UpdateError::RoundTrip {
        path: updates.first().map(|u| u.path.clone()).unwrap_or_default(),
        message: e.to_string(),
    })?;
    for up in updates {
        let f = back.vehicle.fields.iter().find(|f| f.path == up.path);
        let ok = f.is_some_and(|f| {
            (f.si_value - up.si_value).abs() <= 1e-9 * up.si_value.abs().max(1e-300)
                && f.provenance == crate::vehicle::Provenance::Identified
        });
        if !ok {
            return Err(UpdateError::RoundTrip {
                path: up.path.clone(),
                message: format!("reads back as {:?}, expected {}", f.map(|f| f.si_value), up.si_value),
            });
        }
    }
    Ok(out)
}

fn dimension_of(si_unit: &str) -> Dimension {
    Dimension::ALL.iter().copied().find(|d| d.si_unit() == si_unit).unwrap_or(Dimension::DIMENSIONLESS)
}
