//! The one JSON writer of the CLI: every JSON the command prints is a `serde::Serialize` value
//! written by serde_json through [`Layout`], never assembled by hand.
//!
//! The layout is the one the commands have always printed, so that scripts reading it line by
//! line keep working: objects on one line with `", "` and `": "` separators, numbers in their
//! shortest round-trip form (`0.1`, `1e-7`; NaN and ±inf as `null`), and an array of objects
//! of rows (a sweep's, a gain study's) with one object per line. `Pretty`
//! additionally breaks the top-level object into one key per line (`lti care`).

use std::io;

use serde::Serialize;
use serde_json::ser::Formatter;

/// Where line breaks go.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// Objects inline; a top-level array of objects one element per line.
    Records,
    /// As `Records`, and also the arrays of objects that are values of the top-level object
    /// (`{"rows": [...], "boundaries": [...]}`).
    Sections,
    /// As `Records`, and the top-level object one key per line, indented by two spaces.
    Pretty,
    /// serde_json's pretty printer: every object and array broken, one element per line,
    /// indented by two spaces per level (`identify`'s report, as it has always been printed).
    PrettyNested,
}

/// `value` as JSON in `layout`, without a trailing newline.
pub fn to_string<T: Serialize + ?Sized>(value: &T, layout: Layout) -> String {
    let mut out = Vec::with_capacity(256);
    if layout == Layout::PrettyNested {
        let mut ser = serde_json::Serializer::pretty(&mut out);
        value.serialize(&mut ser).expect("a result type serializes to JSON");
        return String::from_utf8(out).expect("serde_json writes UTF-8");
    }
    let mut ser = serde_json::Serializer::with_formatter(&mut out, GlideFormatter::new(layout));
    // Serializing our own result types into memory cannot fail: they have string keys only.
    value.serialize(&mut ser).expect("a result type serializes to JSON");
    String::from_utf8(out).expect("serde_json writes UTF-8")
}

/// `value` as one JSON line in the records layout, with a trailing newline.
pub fn line<T: Serialize + ?Sized>(value: &T) -> String {
    to_string(value, Layout::Records) + "\n"
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Container {
    Object,
    /// An array, and whether its elements go one per line.
    Array { lines: bool },
}

/// serde_json formatter for [`Layout`].
struct GlideFormatter {
    layout: Layout,
    stack: Vec<Container>,
    /// An array element is about to be written: `Some(first)` until its first token decides
    /// the array's mode (objects near the top go one per line).
    pending: Option<bool>,
}

impl GlideFormatter {
    fn new(layout: Layout) -> Self {
        GlideFormatter { layout, stack: Vec::new(), pending: None }
    }

    /// Write the separator owed before an array element, now that we know whether the
    /// element is an object.
    fn flush<W: ?Sized + io::Write>(&mut self, w: &mut W, is_object: bool) -> io::Result<()> {
        let Some(first) = self.pending.take() else { return Ok(()) };
        let depth = self.stack.len() - 1; // the array's own depth
        let Some(Container::Array { lines }) = self.stack.last_mut() else { return Ok(()) };
        if first {
            let max_depth = if self.layout == Layout::Sections { 1 } else { 0 };
            *lines = is_object && depth <= max_depth;
        }
        match (first, *lines) {
            (true, true) => w.write_all(b"\n"),
            (true, false) => Ok(()),
            (false, true) => w.write_all(b",\n"),
            (false, false) => w.write_all(b", "),
        }
    }

    fn pretty_top(&self) -> bool {
        self.layout == Layout::Pretty && self.stack.len() == 1 && self.stack[0] == Container::Object
    }
}

macro_rules! scalar {
    ($name:ident, $t:ty) => {
        fn $name<W: ?Sized + io::Write>(&mut self, w: &mut W, v: $t) -> io::Result<()> {
            self.flush(w, false)?;
            serde_json::ser::CompactFormatter.$name(w, v)
        }
    };
}

impl Formatter for GlideFormatter {
    fn write_null<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.flush(w, false)?;
        w.write_all(b"null")
    }
    fn write_bool<W: ?Sized + io::Write>(&mut self, w: &mut W, v: bool) -> io::Result<()> {
        self.flush(w, false)?;
        w.write_all(if v { b"true" } else { b"false" })
    }
    scalar!(write_i8, i8);
    scalar!(write_i16, i16);
    scalar!(write_i32, i32);
    scalar!(write_i64, i64);
    scalar!(write_u8, u8);
    scalar!(write_u16, u16);
    scalar!(write_u32, u32);
    scalar!(write_u64, u64);
    scalar!(write_i128, i128);
    scalar!(write_u128, u128);
    /// Rust's shortest round-trip form (`0.1`, `1e-7`, `3.0`); serde_json writes `null` for
    /// NaN and ±inf before it reaches here.
    fn write_f64<W: ?Sized + io::Write>(&mut self, w: &mut W, v: f64) -> io::Result<()> {
        self.flush(w, false)?;
        write!(w, "{v:?}")
    }
    fn write_f32<W: ?Sized + io::Write>(&mut self, w: &mut W, v: f32) -> io::Result<()> {
        self.write_f64(w, f64::from(v))
    }
    fn write_number_str<W: ?Sized + io::Write>(&mut self, w: &mut W, v: &str) -> io::Result<()> {
        self.flush(w, false)?;
        w.write_all(v.as_bytes())
    }
    fn begin_string<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.flush(w, false)?;
        w.write_all(b"\"")
    }
    fn begin_array<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.flush(w, false)?;
        self.stack.push(Container::Array { lines: false });
        w.write_all(b"[")
    }
    fn end_array<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.pending = None;
        let lines = matches!(self.stack.pop(), Some(Container::Array { lines: true }));
        w.write_all(if lines { b"\n]" } else { b"]" })
    }
    fn begin_array_value<W: ?Sized + io::Write>(&mut self, _w: &mut W, first: bool) -> io::Result<()> {
        self.pending = Some(first);
        Ok(())
    }
    fn end_array_value<W: ?Sized + io::Write>(&mut self, _w: &mut W) -> io::Result<()> {
        Ok(())
    }
    fn begin_object<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.flush(w, true)?;
        self.stack.push(Container::Object);
        w.write_all(b"{")
    }
    fn end_object<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        let pretty = self.pretty_top();
        self.stack.pop();
        w.write_all(if pretty { b"\n}" } else { b"}" })
    }
    fn begin_object_key<W: ?Sized + io::Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        match (self.pretty_top(), first) {
            (true, true) => w.write_all(b"\n  "),
            (true, false) => w.write_all(b",\n  "),
            (false, true) => Ok(()),
            (false, false) => w.write_all(b", "),
        }
    }
    fn begin_object_value<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        w.write_all(b": ")
    }
}

/// An error under `--format json`: `{"error": MESSAGE, "kind": KIND}`.
#[derive(Debug, Serialize)]
pub struct ErrorObject<'a> {
    pub error: &'a str,
    pub kind: &'a str,
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn records_layout_breaks_only_arrays_of_objects_near_the_top() {
        let v = json!([{"a": 1.0, "e": [{"re": 0.1, "im": -1e-7}], "s": ["x", "y"]}, {"a": f64::NAN}]);
        assert_eq!(
            to_string(&v, Layout::Records),
            "[\n{\"a\": 1.0, \"e\": [{\"im\": -1e-7, \"re\": 0.1}], \"s\": [\"x\", \"y\"]},\n{\"a\": null}\n]"
        );
        let one = json!({"eigenvalues": [{"re": 1.0, "im": 0.0}]});
        assert_eq!(to_string(&one, Layout::Records), "{\"eigenvalues\": [{\"im\": 0.0, \"re\": 1.0}]}");
        let rows = json!({"boundaries": [{"k": 2}], "notes": ["n"], "rows": []});
        assert_eq!(to_string(&rows, Layout::Sections), "{\"boundaries\": [\n{\"k\": 2}\n], \"notes\": [\"n\"], \"rows\": []}");
    }

    #[test]
    fn pretty_layout_breaks_the_top_object() {
        let v = json!({"P": [[1.0, 2.5]], "mode": "control"});
        assert_eq!(to_string(&v, Layout::Pretty), "{\n  \"P\": [[1.0, 2.5]],\n  \"mode\": \"control\"\n}");
    }

    #[test]
    fn pretty_nested_layout_breaks_everything() {
        let v = json!({"a": [[1.0], []], "b": {"c": f64::NAN}});
        assert_eq!(to_string(&v, Layout::PrettyNested), "{\n  \"a\": [\n    [\n      1.0\n    ],\n    []\n  ],\n  \"b\": {\n    \"c\": null\n  }\n}");
    }

    #[test]
    fn non_finite_numbers_are_null() {
        assert_eq!(to_string(&[f64::INFINITY, -0.0, 1e300], Layout::Records), "[null, -0.0, 1e300]");
    }
}
