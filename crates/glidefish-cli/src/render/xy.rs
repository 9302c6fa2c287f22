//! Line charts of one or more quantities against another (sweeps), SVG or PNG: one chart,
//! or several stacked over the same horizontal axis.

use std::path::Path;

use plotters::prelude::*;

/// One curve: a legend label and its points.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if (hi - lo).abs() < 1e-300 {
        let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.05 };
        return (lo - d, hi + d);
    }
    let d = 0.05 * (hi - lo);
    (lo - d, hi + d)
}

/// One chart of a stacked figure: its vertical axis and its curves.
pub struct Panel {
    pub y_label: String,
    pub series: Vec<Series>,
}

/// Charts stacked vertically over a shared horizontal quantity (one title for all), e.g.
/// curvature, torsion and speed against a control; NaN points are skipped.
pub fn stacked_charts(path: &Path, title: &str, x_label: &str, panels: &[Panel]) -> Result<(), String> {
    super::plot::ensure_font()?;
    if panels.is_empty() {
        return Err("nothing to plot".into());
    }
    let h = if panels.len() == 1 { 700 } else { 60 + 420 * panels.len() as u32 };
    let ext = path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).unwrap_or_default();
    match ext.as_str() {
        "svg" => draw_all(SVGBackend::new(path, (1000, h)).into_drawing_area(), title, x_label, panels),
        "png" => draw_all(BitMapBackend::new(path, (1000, h)).into_drawing_area(), title, x_label, panels),
        other => Err(format!("unsupported figure format '.{other}' (accepted: .svg, .png)")),
    }
}

fn draw_all<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, title: &str, xl: &str, panels: &[Panel]) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    if panels.len() == 1 {
        draw(&root, Some(title), xl, &panels[0].y_label, &panels[0].series)?;
    } else {
        let (top, rest) = root.split_vertically(50);
        top.draw(&Text::new(title.to_string(), (20, 15), ("sans-serif", 24).into_font())).map_err(|x| e(&x))?;
        for (p, area) in panels.iter().zip(rest.split_evenly((panels.len(), 1)).iter()) {
            draw(area, None, xl, &p.y_label, &p.series)?;
        }
    }
    root.present().map_err(|x| e(&x))?;
    Ok(())
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, plotters::coord::Shift>, title: Option<&str>, xl: &str, yl: &str, series: &[Series]) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let pts = series.iter().flat_map(|s| s.points.iter()).filter(|p| p.0.is_finite() && p.1.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let (x0, x1) = padded(x0, x1);
    let (y0, y1) = padded(y0, y1);
    let mut builder = ChartBuilder::on(root);
    if let Some(t) = title {
        builder.caption(t, ("sans-serif", 24));
    }
    let mut chart = builder
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_desc(super::axis_label(xl))
        .y_desc(super::axis_label(yl))
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .draw()
        .map_err(|x| e(&x))?;
    for (i, s) in series.iter().enumerate() {
        let c = super::PALETTE[i % super::PALETTE.len()];
        let p: Vec<(f64, f64)> = s.points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
        chart
            .draw_series(LineSeries::new(p.clone(), c.stroke_width(2)))
            .map_err(|x| e(&x))?
            .label(s.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        chart.draw_series(p.iter().map(|&q| Circle::new(q, 3, c.filled()))).map_err(|x| e(&x))?;
    }
    if series.len() > 1 || series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()
            .map_err(|x| e(&x))?;
    }
    Ok(())
}
