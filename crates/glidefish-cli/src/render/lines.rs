//! Line charts stacked over a shared horizontal axis, SVG or PNG, written atomically
//! ([`super::render_atomic`]). Two looks: [`Look::Sweep`] (a few points per curve, drawn with
//! markers; the axis range follows the data) for sweeps, and [`Look::TimeHistory`] (long
//! sampled signals, thin lines without markers, thinned evenly to at most [`MAX_POINTS`]
//! points per curve, t from 0) for the sagittal figures (Figs 6.2–6.6).

use std::path::Path;

use plotters::prelude::*;

/// Most points drawn per curve of a time history.
pub const MAX_POINTS: usize = 4000;

/// One curve: a legend label and its points; non-finite points are skipped.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// One chart of the stack: its vertical axis label (with unit) and its curves.
pub struct Panel {
    pub y_label: String,
    pub series: Vec<Series>,
}

/// How the figure looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Look {
    /// Sweeps: markers on lines of width 2; both ranges follow the data.
    Sweep,
    /// Time histories over t ∈ [0, t_end] (s): lines of width 1, no markers, thinned.
    TimeHistory { t_end: f64 },
}

fn finite(p: &[(f64, f64)]) -> Vec<(f64, f64)> {
    p.iter().copied().filter(|q| q.0.is_finite() && q.1.is_finite()).collect()
}

fn thin(p: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    if p.len() <= MAX_POINTS {
        return p;
    }
    let step = (p.len() - 1) as f64 / (MAX_POINTS - 1) as f64;
    (0..MAX_POINTS).map(|i| p[((i as f64 * step).round() as usize).min(p.len() - 1)]).collect()
}

/// [lo, hi] widened by 5 % (or by 5 % of |lo|, at least 1, when the span is nil).
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * lo.abs().max(1.0) {
        let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.05 };
        return (lo - d, hi + d);
    }
    let d = 0.05 * (hi - lo);
    (lo - d, hi + d)
}

/// Draw `panels` (top to bottom) into `path` (.svg or .png) under one title.
pub fn stacked(path: &Path, title: &str, x_label: &str, look: Look, panels: &[Panel]) -> Result<(), String> {
    super::plot::ensure_font()?;
    if panels.is_empty() {
        return Err("nothing to plot".into());
    }
    let n = panels.len() as u32;
    let size = match look {
        Look::Sweep => (1000, if n == 1 { 700 } else { 60 + 420 * n }),
        Look::TimeHistory { .. } => (1100, 120 + 330 * n),
    };
    let ext = path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).unwrap_or_default();
    if ext != "svg" && ext != "png" {
        return Err(format!("cannot write figure {}: unsupported format '.{ext}' (accepted: .svg, .png)", path.display()));
    }
    super::render_atomic(path, |tmp| {
        if ext == "svg" {
            draw_all(SVGBackend::new(tmp, size).into_drawing_area(), title, x_label, look, panels)
        } else {
            draw_all(BitMapBackend::new(tmp, size).into_drawing_area(), title, x_label, look, panels)
        }
    })
}

fn draw_all<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, title: &str, xl: &str, look: Look, panels: &[Panel]) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    if panels.len() == 1 && look == Look::Sweep {
        draw(&root, Some(title), xl, look, &panels[0])?;
    } else {
        let (top, rest) = root.split_vertically(50);
        top.draw(&Text::new(title.to_string(), (20, 15), ("sans-serif", 24).into_font())).map_err(|x| e(&x))?;
        for (p, area) in panels.iter().zip(rest.split_evenly((panels.len(), 1)).iter()) {
            draw(area, None, xl, look, p)?;
        }
    }
    root.present().map_err(|x| e(&x))?;
    Ok(())
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, plotters::coord::Shift>, title: Option<&str>, xl: &str, look: Look, panel: &Panel) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let curves: Vec<Vec<(f64, f64)>> = panel
        .series
        .iter()
        .map(|s| match look {
            Look::Sweep => finite(&s.points),
            Look::TimeHistory { .. } => thin(finite(&s.points)),
        })
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in curves.iter().flatten() {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let (x0, x1) = match look {
        Look::Sweep => padded(x0, x1),
        Look::TimeHistory { t_end } => (0.0, t_end.max(1e-9)),
    };
    let (y0, y1) = padded(y0, y1);
    let mut builder = ChartBuilder::on(root);
    if let Some(t) = title {
        builder.caption(t, ("sans-serif", 24));
    }
    let mut chart = builder.margin(16).x_label_area_size(50).y_label_area_size(80).build_cartesian_2d(x0..x1, y0..y1).map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_desc(super::axis_label(xl))
        .y_desc(super::axis_label(&panel.y_label))
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(|x| e(&x))?;
    for (i, (s, p)) in panel.series.iter().zip(curves).enumerate() {
        let c = super::PALETTE[i % super::PALETTE.len()];
        // time histories in width 1: plotters joins thicker polylines with mitres, which shoot
        // far past the data at the sharp corners of a noisy signal
        let width = if look == Look::Sweep { 2 } else { 1 };
        let markers = if look == Look::Sweep { p.clone() } else { Vec::new() };
        chart
            .draw_series(LineSeries::new(p, c.stroke_width(width)))
            .map_err(|x| e(&x))?
            .label(s.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        chart.draw_series(markers.into_iter().map(|q| Circle::new(q, 3, c.filled()))).map_err(|x| e(&x))?;
    }
    if panel.series.len() > 1 || panel.series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(if look == Look::Sweep { SeriesLabelPosition::UpperLeft } else { SeriesLabelPosition::UpperRight })
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|x| e(&x))?;
    }
    Ok(())
}
