//! The figures of heading runs (`heading run --plot`, Figs 7.1–7.7 of `reproduce figures`):
//! yaw, tail angle and sideslip against time, and the top view y against x, each a chart of
//! its own in one stacked figure (SVG or PNG, written atomically).

use std::path::Path;

use glidefish::dynamics::derived;
use glidefish::heading::run::HeadingOutcome;
use plotters::prelude::*;

use crate::render::lines::{Panel, Series};

/// One chart: its axes' labels and curves; `time` charts run over t ∈ [0, t_end], the others
/// (the top view) follow the data with equal scales on both axes.
pub struct Chart {
    pub x_label: String,
    pub panel: Panel,
    pub time: Option<f64>,
}

/// Yaw ψ (deg) against t.
pub fn yaw(o: &HeadingOutcome) -> Vec<(f64, f64)> {
    o.trajectory.samples.iter().zip(&o.yaw_error).map(|(s, e)| (s.t, e.to_degrees())).collect()
}

/// The tail angle acting (deg) against t.
pub fn tail(o: &HeadingOutcome) -> Vec<(f64, f64)> {
    o.trajectory.samples.iter().map(|s| (s.t, s.controls.tail.to_degrees())).collect()
}

/// The sideslip β (deg) against t.
pub fn sideslip(o: &HeadingOutcome) -> Vec<(f64, f64)> {
    o.trajectory.samples.iter().map(|s| (s.t, derived(&s.state).beta.to_degrees())).collect()
}

/// The top view: (x, y) in m.
pub fn path(o: &HeadingOutcome) -> Vec<(f64, f64)> {
    o.trajectory.samples.iter().map(|s| (s.state[0], s.state[1])).collect()
}

/// The three time charts (yaw error, tail, sideslip) of `runs` (label, outcome).
pub fn time_charts(runs: &[(String, &HeadingOutcome)], t_end: f64) -> Vec<Chart> {
    let mk = |y: &str, f: &dyn Fn(&HeadingOutcome) -> Vec<(f64, f64)>| Chart {
        x_label: "t (s)".into(),
        panel: Panel { y_label: y.into(), series: runs.iter().map(|(l, o)| Series { label: l.clone(), points: f(o) }).collect() },
        time: Some(t_end),
    };
    vec![mk("yaw error ψ − r (deg)", &yaw), mk("tail angle δ (deg)", &tail), mk("sideslip β (deg)", &sideslip)]
}

/// The top-view chart of `runs`.
pub fn top_view(runs: &[(String, &HeadingOutcome)]) -> Chart {
    Chart { x_label: "x (m)".into(), panel: Panel { y_label: "y (m)".into(), series: runs.iter().map(|(l, o)| Series { label: l.clone(), points: path(o) }).collect() }, time: None }
}

/// Draw `charts` top to bottom into `path` (.svg or .png) under `title`.
pub fn draw(file: &Path, title: &str, charts: &[Chart]) -> Result<(), String> {
    crate::render::plot::ensure_font()?;
    if charts.is_empty() {
        return Err("nothing to plot".into());
    }
    let size = (1100, 120 + 360 * charts.len() as u32);
    let ext = file.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).unwrap_or_default();
    if ext != "svg" && ext != "png" {
        return Err(format!("cannot write figure {}: unsupported format '.{ext}' (accepted: .svg, .png)", file.display()));
    }
    crate::render::render_atomic(file, |tmp| {
        if ext == "svg" {
            draw_all(SVGBackend::new(tmp, size).into_drawing_area(), title, charts)
        } else {
            draw_all(BitMapBackend::new(tmp, size).into_drawing_area(), title, charts)
        }
    })
}

fn draw_all<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, title: &str, charts: &[Chart]) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let (top, rest) = root.split_vertically(50);
    top.draw(&Text::new(title.to_string(), (20, 15), ("sans-serif", 22).into_font())).map_err(|x| e(&x))?;
    for (c, area) in charts.iter().zip(rest.split_evenly((charts.len(), 1)).iter()) {
        chart(area, c)?;
    }
    root.present().map_err(|x| e(&x))?;
    Ok(())
}

/// [lo, hi] widened by 5 % (by 1 when the span is nil).
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let d = if hi - lo < 1e-12 * lo.abs().max(1.0) { 1.0 } else { 0.05 * (hi - lo) };
    (lo - d, hi + d)
}

fn chart<DB: DrawingBackend>(area: &DrawingArea<DB, plotters::coord::Shift>, c: &Chart) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let curves: Vec<Vec<(f64, f64)>> = c.panel.series.iter().map(|s| s.points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect()).collect();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in curves.iter().flatten() {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let ((x0, x1), (y0, y1)) = match c.time {
        Some(t_end) => ((0.0, t_end.max(1e-9)), padded(y0, y1)),
        None => {
            // equal scales: widen the shorter span to the chart's aspect ratio
            let ((a0, a1), (b0, b1)) = (padded(x0, x1), padded(y0, y1));
            let (w, h) = area.dim_in_pixel();
            let aspect = (w.saturating_sub(100).max(1)) as f64 / (h.saturating_sub(70).max(1)) as f64;
            let (sx, sy) = (a1 - a0, b1 - b0);
            if sx / sy < aspect {
                let d = 0.5 * (sy * aspect - sx);
                ((a0 - d, a1 + d), (b0, b1))
            } else {
                let d = 0.5 * (sx / aspect - sy);
                ((a0, a1), (b0 - d, b1 + d))
            }
        }
    };
    let mut ch = ChartBuilder::on(area).margin(14).x_label_area_size(45).y_label_area_size(80).build_cartesian_2d(x0..x1, y0..y1).map_err(|x| e(&x))?;
    ch.configure_mesh()
        .x_desc(c.x_label.clone())
        .y_desc(c.panel.y_label.clone())
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(|x| e(&x))?;
    for (i, (s, p)) in c.panel.series.iter().zip(curves).enumerate() {
        let col = crate::render::PALETTE[i % crate::render::PALETTE.len()];
        ch.draw_series(LineSeries::new(p, col.stroke_width(1)))
            .map_err(|x| e(&x))?
            .label(s.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
    }
    if !c.panel.series.is_empty() {
        ch.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|x| e(&x))?;
    }
    Ok(())
}
