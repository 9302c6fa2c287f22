//! The one way a figure reaches a file. plotters draws into an SVG string in drawing units
//! ([`super::style::UNITS_PER_PT`] to the point, so its whole-unit coordinates are a
//! quarter-point grid); the SVG's size is set in points with the drawing units as its
//! `viewBox`; then the file is that SVG, or a PNG rendered from it by resvg ([`PNG_DPI`]),
//! or a PDF converted from it by svg2pdf (vector, text embedded). Text is set in the
//! embedded DejaVu Sans in all three: the converters read no system font.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use plotters::coord::Shift;
use plotters::prelude::*;
use svg2pdf::usvg;

use super::style::UNITS_PER_PT;

/// The area a figure is drawn on.
pub type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// Resolution of PNG figures.
pub const PNG_DPI: f64 = 300.0;

/// The formats a figure is written in, by extension.
pub const FORMATS: &str = ".svg, .png, .pdf";

/// A figure file's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
    Pdf,
}

impl Format {
    /// The format `path` names by its extension (any case).
    pub fn of(path: &Path) -> Result<Format, String> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            Some("pdf") => Ok(Format::Pdf),
            Some(other) => Err(format!("cannot write figure {}: unsupported format '.{other}' (accepted: {FORMATS})", path.display())),
            None => Err(format!("cannot write figure {}: no file extension to choose the format from (accepted: {FORMATS})", path.display())),
        }
    }
}

/// Draw a figure of `size_u` drawing units with `draw` and write it to `path` in the format
/// its extension names. Nothing is written when drawing or conversion fails.
pub fn write(path: &Path, size_u: (u32, u32), draw: impl FnOnce(&Area) -> Result<(), String>) -> Result<(), String> {
    let format = Format::of(path)?;
    super::plot::ensure_font()?;
    let svg = svg_string(size_u, UNITS_PER_PT, draw)?;
    let bytes = encode(&svg, format).map_err(|e| format!("cannot write figure {}: {e}", path.display()))?;
    super::render_atomic(path, |tmp| std::fs::write(tmp, &bytes).map_err(|e| e.to_string()))
}

/// The figure as SVG text: drawn in units, sized in points.
pub fn svg_string(size_u: (u32, u32), units_per_pt: f64, draw: impl FnOnce(&Area) -> Result<(), String>) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size_u).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        draw(&root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    // plotters writes width and height in units, equal to the viewBox: size it in points
    let (w, h) = size_u;
    let from = format!("<svg width=\"{w}\" height=\"{h}\"");
    let to = format!("<svg width=\"{}pt\" height=\"{}pt\"", pt(w as f64 / units_per_pt), pt(h as f64 / units_per_pt));
    if !svg.contains(&from) {
        return Err("internal error: the SVG writer's header changed".into());
    }
    // cells of heat maps and colour bars meet edge to edge: drawn anti-aliased, every seam
    // would show as a faint line
    Ok(svg.replacen(&from, &to, 1).replace("<rect ", "<rect shape-rendering=\"crispEdges\" "))
}

fn pt(v: f64) -> String {
    format!("{}", (v * 100.0).round() / 100.0)
}

/// The file's bytes in `format`.
pub fn encode(svg: &str, format: Format) -> Result<Vec<u8>, String> {
    match format {
        Format::Svg => Ok(svg.as_bytes().to_vec()),
        Format::Png => png(svg),
        Format::Pdf => {
            let tree = tree(svg)?;
            svg2pdf::to_pdf(&tree, svg2pdf::ConversionOptions::default(), svg2pdf::PageOptions::default()).map_err(|e| format!("PDF conversion failed: {e}"))
        }
    }
}

/// Parse `svg` with the embedded font as the only font (`sans-serif` is DejaVu Sans).
pub fn tree(svg: &str) -> Result<usvg::Tree, String> {
    let options = usvg::Options { fontdb: fonts(), ..usvg::Options::default() };
    usvg::Tree::from_str(svg, &options).map_err(|e| format!("the figure's SVG does not parse: {e}"))
}

fn fonts() -> Arc<usvg::fontdb::Database> {
    static DB: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_data(include_bytes!("../../assets/DejaVuSans.ttf").to_vec());
        db.set_sans_serif_family("DejaVu Sans");
        Arc::new(db)
    })
    .clone()
}

fn png(svg: &str) -> Result<Vec<u8>, String> {
    let tree = tree(svg)?;
    // usvg sizes the tree in CSS pixels (96 to the inch)
    let scale = (PNG_DPI / 96.0) as f32;
    let size = tree.size();
    let (w, h) = ((size.width() * scale).ceil() as u32, (size.height() * scale).ceil() as u32);
    let mut pixmap = resvg::tiny_skia::Pixmap::new(w.max(1), h.max(1)).ok_or_else(|| format!("a {w} × {h} px image is too large"))?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(&tree, resvg::tiny_skia::Transform::from_scale(scale, scale), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| format!("PNG encoding failed: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(root: &Area) -> Result<(), String> {
        root.draw(&PathElement::new(vec![(10, 10), (300, 200)], BLUE.stroke_width(6))).map_err(|e| e.to_string())?;
        root.draw(&plotters::element::Text::new("θ (deg)", (20, 150), super::super::style::Style::default().font(super::super::style::Text::Axis)))
            .map_err(|e| e.to_string())
    }

    #[test]
    fn svg_is_sized_in_points_with_a_finer_view_box() {
        let svg = svg_string((400, 240), UNITS_PER_PT, line).unwrap();
        assert!(svg.contains("width=\"100pt\" height=\"60pt\" viewBox=\"0 0 400 240\""), "{}", &svg[..200]);
    }

    #[test]
    fn png_and_pdf_from_the_svg() {
        super::super::plot::ensure_font().unwrap();
        let svg = svg_string((400, 240), UNITS_PER_PT, line).unwrap();
        let png = encode(&svg, Format::Png).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        // 100 pt × 60 pt at 300 dpi: 417 × 250 px (IHDR, big-endian)
        let w = u32::from_be_bytes(png[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(png[20..24].try_into().unwrap());
        assert_eq!((w, h), (417, 250));
        let pdf = encode(&svg, Format::Pdf).unwrap();
        assert!(pdf.starts_with(b"%PDF-"));
        // the text is embedded as a font, not drawn as paths: the font's name is in the file
        assert!(pdf.windows(10).any(|w| w == b"DejaVuSans"), "no embedded DejaVu Sans");
    }

    #[test]
    fn formats_by_extension() {
        assert_eq!(Format::of(Path::new("a.PDF")), Ok(Format::Pdf));
        assert_eq!(Format::of(Path::new("a.png")), Ok(Format::Png));
        let e = Format::of(Path::new("a.jpg")).unwrap_err();
        assert!(e.contains(".jpg") && e.contains(".pdf"), "{e}");
    }
}
