//! Small helpers shared by the TOML readers (vehicle, scenario, mission, field-log mapping):
//! where a span is in the text, and what kind of value a field holds, for error messages.

use toml::de::DeValue;

/// The 1-based line of byte `offset` of `text` (an offset past the end is the last line).
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// "a string", "an integer", …: the kind of a TOML value, for "expected …, found …".
pub(crate) fn type_name(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date-time",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}
