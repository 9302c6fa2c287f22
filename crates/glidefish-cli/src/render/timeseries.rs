//! Time histories in stacked panels sharing the time axis (SVG or PNG), for the sagittal
//! figures (Figs 6.2–6.6): each panel holds several labelled curves, drawn as lines without
//! markers. Long series are thinned evenly to at most [`MAX_POINTS`] points per curve.
//! The file is rendered to a temporary sibling and renamed, so a failed render never leaves a
//! half-written figure.

use std::path::Path;

use plotters::prelude::*;

/// Most points drawn per curve.
const MAX_POINTS: usize = 4000;

/// One curve of a panel.
pub struct Curve {
    pub label: String,
    /// (t, value) pairs; non-finite values are skipped.
    pub points: Vec<(f64, f64)>,
}

/// One panel: a y-axis label (with its unit) and its curves.
pub struct Panel {
    pub y_label: String,
    pub curves: Vec<Curve>,
}

fn thin(p: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let p: Vec<(f64, f64)> = p.iter().copied().filter(|q| q.0.is_finite() && q.1.is_finite()).collect();
    if p.len() <= MAX_POINTS {
        return p;
    }
    let step = (p.len() - 1) as f64 / (MAX_POINTS - 1) as f64;
    (0..MAX_POINTS).map(|i| p[((i as f64 * step).round() as usize).min(p.len() - 1)]).collect()
}

fn range(panel: &Panel) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for c in &panel.curves {
        for &(_, y) in &c.points {
            if y.is_finite() {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let d = if hi - lo < 1e-12 { lo.abs().max(1.0) * 0.05 } else { 0.05 * (hi - lo) };
    (lo - d, hi + d)
}

/// Draw `panels` (top to bottom) over t ∈ [0, t_end] into `path` (.svg or .png).
pub fn time_figure(path: &Path, title: &str, t_end: f64, panels: &[Panel]) -> Result<(), String> {
    super::plot::ensure_font()?;
    let ext = path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).unwrap_or_default();
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}.{ext}", std::process::id()));
    let h = 120 + 330 * panels.len().max(1) as u32;
    let drawn = match ext.as_str() {
        "svg" => draw(SVGBackend::new(&tmp, (1100, h)).into_drawing_area(), title, t_end, panels),
        "png" => draw(BitMapBackend::new(&tmp, (1100, h)).into_drawing_area(), title, t_end, panels),
        other => return Err(format!("cannot write figure {}: unsupported format '.{other}' (accepted: .svg, .png)", path.display())),
    };
    let result = drawn.and_then(|()| std::fs::rename(&tmp, path).map_err(|e| e.to_string()));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(|e| format!("cannot write figure {}: {e}", path.display()))
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, title: &str, t_end: f64, panels: &[Panel]) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let root = root.titled(title, ("sans-serif", 24)).map_err(|x| e(&x))?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        let (y0, y1) = range(panel);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_end.max(1e-9), y0..y1)
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(panel.y_label.as_str())
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .draw()
            .map_err(|x| e(&x))?;
        for (i, c) in panel.curves.iter().enumerate() {
            let col = super::PALETTE[i % super::PALETTE.len()];
            // width 1: plotters joins thicker polylines with mitres, which shoot far past
            // the data at the sharp corners of a noisy signal
            chart
                .draw_series(LineSeries::new(thin(&c.points), col.stroke_width(1)))
                .map_err(|x| e(&x))?
                .label(c.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
        }
        if !panel.curves.is_empty() {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 14))
                .draw()
                .map_err(|x| e(&x))?;
        }
    }
    root.present().map_err(|x| e(&x))?;
    Ok(())
}
