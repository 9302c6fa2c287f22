//! The one figure style: sizes in points for a given figure width, fonts, line widths and
//! the colour-blind-safe palette with a fixed colour per series.
//!
//! Figures are drawn in *drawing units*, [`UNITS_PER_PT`] to the point: plotters places
//! everything on whole units, so a quarter-point grid, which no reader sees (the SVG's
//! `viewBox` is 4× its size in points; [`super::canvas`]). Text sizes do not grow with the
//! figure: a single-column figure (3.5 in) and a double-column one (7 in) carry the same
//! 7–9 pt text, as a journal sets it.

use plotters::chart::MeshStyle;
use plotters::coord::ranged1d::Ranged;
use plotters::prelude::*;
use plotters::style::{FontDesc, FontFamily};

/// Drawing units per point (1/72 in).
pub const UNITS_PER_PT: f64 = 4.0;
/// A journal's single column, in inches.
pub const SINGLE_COLUMN_IN: f64 = 3.5;
/// A journal's double column (full page width), in inches.
pub const DOUBLE_COLUMN_IN: f64 = 7.0;
/// The narrowest and widest figure `--figure-width` accepts, in inches.
pub const WIDTH_RANGE_IN: (f64, f64) = (2.0, 20.0);
/// The smallest text of any figure, in points.
pub const MIN_FONT_PT: f64 = 7.0;
/// Series lines, in points.
pub const LINE_PT: f64 = 1.5;

/// plotters' font size is 1.24 × the SVG `font-size` it writes (plotters-svg's `draw_text`).
const PLOTTERS_FONT_FACTOR: f64 = 1.24;

/// The role of a piece of text; each has one size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Text {
    /// The figure's title.
    Title,
    /// A panel's title or tag, "(a)".
    Panel,
    /// An axis description, "θ (deg)".
    Axis,
    /// Tick labels, legends, notes.
    Tick,
}

impl Text {
    /// The size in points.
    pub fn pt(self) -> f64 {
        match self {
            Text::Title => 9.0,
            Text::Panel => 8.0,
            Text::Axis => 8.0,
            Text::Tick => MIN_FONT_PT,
        }
    }
}

/// Near-black for text and axes.
pub const INK: RGBColor = RGBColor(30, 30, 30);
/// Grey for secondary things (ground tracks, missing data).
pub const GREY: RGBColor = RGBColor(150, 150, 150);

/// The Okabe–Ito colours (Okabe & Ito 2008, "Color universal design"), in the order series
/// take them; yellow is left out (it cannot be read on white).
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermilion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
];

static CHOSEN_WIDTH: std::sync::OnceLock<f64> = std::sync::OnceLock::new();

/// Set the width every figure of this run is drawn at (`--figure-width`, inches; once).
pub fn choose_width(width_in: f64) {
    let _ = CHOSEN_WIDTH.set(width_in);
}

/// The width `--figure-width` chose, if it was given.
pub fn chosen_width() -> Option<f64> {
    CHOSEN_WIDTH.get().copied()
}

/// The `--figure-width` value `s` in inches: `3.5in`, `7in`, `single`, `double`, `17.8cm`,
/// `504pt`, within [`WIDTH_RANGE_IN`].
pub fn parse_width(s: &str) -> Result<f64, String> {
    let t = s.trim();
    let inches = match t {
        "single" => Some(SINGLE_COLUMN_IN),
        "double" => Some(DOUBLE_COLUMN_IN),
        _ => [("in", 1.0), ("cm", 1.0 / 2.54), ("mm", 1.0 / 25.4), ("pt", 1.0 / 72.0)]
            .iter()
            .find_map(|(u, k)| t.strip_suffix(u).and_then(|n| n.trim().parse::<f64>().ok()).map(|v| v * k)),
    };
    match inches {
        Some(w) if w >= WIDTH_RANGE_IN.0 && w <= WIDTH_RANGE_IN.1 => Ok(w),
        Some(w) => Err(format!("--figure-width {s}: {w:.3} in is outside {}–{} in", WIDTH_RANGE_IN.0, WIDTH_RANGE_IN.1)),
        None => Err(format!("--figure-width {s}: give a width with its unit (3.5in, 7in, 17.8cm, 504pt) or single (3.5 in) / double (7 in)")),
    }
}

/// A figure's style: its width, and everything sized from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Style {
    width_in: f64,
}

impl Default for Style {
    fn default() -> Self {
        Style { width_in: DOUBLE_COLUMN_IN }
    }
}

impl Style {
    /// A figure `width_in` inches wide (checked by the CLI against [`WIDTH_RANGE_IN`]).
    pub fn new(width_in: f64) -> Self {
        Style { width_in }
    }

    /// Single column (3.5 in).
    pub fn single_column() -> Self {
        Style::new(SINGLE_COLUMN_IN)
    }

    /// The width in points.
    pub fn width_pt(&self) -> f64 {
        72.0 * self.width_in
    }

    /// The width in drawing units.
    pub fn width_u(&self) -> u32 {
        self.u(self.width_pt()) as u32
    }

    /// A length of `pt` points in drawing units.
    pub fn u(&self, pt: f64) -> i32 {
        (pt * UNITS_PER_PT).round() as i32
    }

    /// The same, unsigned (sizes of areas).
    pub fn uu(&self, pt: f64) -> u32 {
        self.u(pt).max(0) as u32
    }

    /// The series line width in drawing units.
    pub fn line(&self) -> u32 {
        self.uu(LINE_PT)
    }

    /// Axis lines and frames.
    pub fn axis_line(&self) -> u32 {
        self.uu(0.6)
    }

    /// The font of `role`, in [`INK`].
    pub fn font(&self, role: Text) -> TextStyle<'static> {
        self.font_pt(role.pt())
    }

    /// The font at `pt` points (never below [`MIN_FONT_PT`]).
    pub fn font_pt(&self, pt: f64) -> TextStyle<'static> {
        let size = pt.max(MIN_FONT_PT) * UNITS_PER_PT * PLOTTERS_FONT_FACTOR;
        let mut style = TextStyle::from(FontDesc::new(FontFamily::Name(super::plot::FONT), size, FontStyle::Normal));
        style.color = INK.to_backend_color();
        style
    }

    /// The figure style on a chart's mesh: faint grid lines, 0.6 pt axes, 2 pt ticks, tick
    /// labels and axis descriptions in their fonts.
    pub fn mesh<'m, 'a, 'b, X: Ranged, Y: Ranged, DB: DrawingBackend>(&self, mesh: &'m mut MeshStyle<'a, 'b, X, Y, DB>) -> &'m mut MeshStyle<'a, 'b, X, Y, DB> {
        mesh.max_light_lines(1)
            .light_line_style(BLACK.mix(0.04).stroke_width(self.uu(0.3)))
            .bold_line_style(BLACK.mix(0.12).stroke_width(self.uu(0.4)))
            .axis_style(BLACK.mix(0.7).stroke_width(self.axis_line()))
            .set_all_tick_mark_size(self.u(2.0))
            .label_style(self.font(Text::Tick))
            .axis_desc_style(self.font(Text::Axis))
    }

    /// The width of `text` in `role`'s font, in drawing units (measured with the embedded
    /// font, as the converters set it).
    pub fn text_width(&self, text: &str, role: Text) -> i32 {
        self.font(role).font.box_size(text).map(|(w, _)| w as i32).unwrap_or((role.pt() * 0.6 * UNITS_PER_PT) as i32 * text.chars().count() as i32)
    }
}

/// Colours by series key: the first key seen takes the palette's first colour, and a key keeps
/// its colour in every panel of the figure.
#[derive(Debug, Clone, Default)]
pub struct SeriesColours {
    keys: Vec<String>,
}

impl SeriesColours {
    /// The colour of `key` (assigned on first sight).
    pub fn get(&mut self, key: &str) -> RGBColor {
        let i = match self.keys.iter().position(|k| k == key) {
            Some(i) => i,
            None => {
                self.keys.push(key.to_string());
                self.keys.len() - 1
            }
        };
        PALETTE[i % PALETTE.len()]
    }
}

/// A number for a title or legend: at most `sig` significant digits, no trailing zeros,
/// a true minus sign, and never "−0".
pub fn number(v: f64, sig: usize) -> String {
    if !v.is_finite() {
        return "none".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    let decimals = (sig as i32 - 1 - mag).max(0) as usize;
    let s = format!("{:.*}", decimals, v);
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => "0".into(),
        Some(rest) => format!("\u{2212}{rest}"),
        None => s,
    }
}

/// `v` with `decimals` decimals, and "0.0000" where it would read "-0.0000" (a value that
/// rounds to zero has no sign).
pub fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn no_negative_zero() {
        // defect 12 of issue 15: "depth -0.0000 m"
        assert_eq!(fixed(-0.00001, 4), "0.0000");
        assert_eq!(fixed(-0.0, 4), "0.0000");
        assert_eq!(fixed(-0.00006, 4), "-0.0001");
        assert_eq!(fixed(12.5, 1), "12.5");
    }

    use super::*;

    #[test]
    fn numbers_for_titles() {
        assert_eq!(number(-0.00001, 3), "\u{2212}0.00001");
        assert_eq!(number(-0.0, 3), "0");
        assert_eq!(number(45.0, 3), "45");
        assert_eq!(number(0.30000000000000004, 3), "0.3");
        assert_eq!(number(-34.2745, 3), "\u{2212}34.3");
        assert_eq!(number(1234.4, 3), "1234");
        assert_eq!(number(f64::NAN, 3), "none");
    }

    #[test]
    fn a_key_keeps_its_colour() {
        let mut c = SeriesColours::default();
        let a = c.get("K_C = 1");
        let b = c.get("K_C = 2");
        assert_ne!(a, b);
        assert_eq!(c.get("K_C = 1"), a);
    }

    #[test]
    fn widths() {
        assert_eq!(parse_width("3.5in"), Ok(3.5));
        assert_eq!(parse_width("single"), Ok(3.5));
        assert_eq!(parse_width("504pt"), Ok(7.0));
        assert!((parse_width("17.78cm").unwrap() - 7.0).abs() < 1e-12);
        let e = parse_width("7").unwrap_err();
        assert!(e.contains("--figure-width 7") && e.contains("3.5in"), "{e}");
        let e = parse_width("100in").unwrap_err();
        assert!(e.contains("outside 2–20 in"), "{e}");
    }

    #[test]
    fn sizes_in_units() {
        let s = Style::new(DOUBLE_COLUMN_IN);
        assert_eq!(s.width_u(), 2016);
        assert_eq!(s.line(), 6);
        assert!(s.line() as f64 / UNITS_PER_PT >= 1.5);
    }
}
