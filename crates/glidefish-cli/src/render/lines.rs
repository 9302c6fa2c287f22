//! Line charts stacked over one another, each with its own horizontal axis description:
//! sweeps ([`Look::Sweep`]: a few points per curve, with markers; the ranges follow the
//! data), time histories ([`Look::TimeHistory`]: long sampled signals without markers,
//! thinned evenly to at most [`MAX_POINTS`] points per curve, t from 0; Figs 6.2–6.6, 8.10–8.14)
//! and charts of their own ([`Chart`]: the heading figures' top view on equal scales).
//! Written as SVG, PNG or PDF through [`super::canvas`], styled by [`super::style`].
//!
//! A series keeps one colour in every panel of a figure: the colour follows its *key*, the
//! label without a qualifier of the signal ("K_C = 1 (observer estimate)" is keyed
//! "K_C = 1", [`QUALIFIERS`]); a second series of one key in a panel is dashed. Reference curves (labels
//! starting "reference" or "equilibrium") are drawn dashed in ink. Legends sit above each
//! chart, outside the data.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::Area;
use super::plot::{axis_decimals, draw_err, draw_title, legend_key, tick_label, title_strip_pt, Marker};
use super::style::{SeriesColours, Style, Text as Role, INK};

/// Most points drawn per curve of a time history.
pub const MAX_POINTS: usize = 4000;

/// One curve: a legend label and its points; non-finite points are skipped.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// The key its colour follows: the label without a trailing qualifier of what is shown
    /// of the run ([`QUALIFIERS`]).
    pub fn key(&self) -> &str {
        QUALIFIERS.iter().find_map(|q| self.label.strip_suffix(q)).unwrap_or(&self.label).trim_end()
    }

    /// A reference curve (drawn dashed, in ink).
    pub fn is_reference(&self) -> bool {
        self.label.starts_with("reference") || self.label.starts_with("equilibrium")
    }
}

/// Trailing words of a label that say which signal of a run a curve is, not which run.
pub const QUALIFIERS: [&str; 5] = [" (true)", " (observer estimate)", " (estimate)", " measured", " true"];

/// One chart of the stack: its vertical axis label (with unit) and its curves.
#[derive(Debug, Clone)]
pub struct Panel {
    pub y_label: String,
    pub series: Vec<Series>,
}

/// How the figure looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Look {
    /// Sweeps: markers on the lines; both ranges follow the data.
    Sweep,
    /// Time histories over t ∈ [0, t_end] (s): no markers, thinned.
    TimeHistory { t_end: f64 },
}

/// The horizontal range of a chart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum XRange {
    /// The data's, padded by 5 %.
    Data,
    /// This span (a time axis from 0).
    Span(f64, f64),
    /// The data's, on the vertical axis's scale (a map view).
    EqualScale,
}

/// One chart of a figure.
#[derive(Debug, Clone)]
pub struct Chart<'a> {
    pub x_label: &'a str,
    pub panel: &'a Panel,
    pub x: XRange,
    /// Markers at the points (sweeps); otherwise thinned lines.
    pub markers: bool,
}

/// The style of a figure of `n` stacked charts: single column unless `--figure-width` says.
pub fn style() -> Style {
    super::style::chosen_width().map(Style::new).unwrap_or_else(Style::single_column)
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

/// Draw `panels` (top to bottom) into `path` (.svg, .png or .pdf) under one title.
pub fn stacked(path: &Path, title: &str, x_label: &str, look: Look, panels: &[Panel]) -> Result<(), String> {
    let (x, markers) = match look {
        Look::Sweep => (XRange::Data, true),
        Look::TimeHistory { t_end } => (XRange::Span(0.0, t_end.max(1e-9)), false),
    };
    let charts: Vec<Chart> = panels.iter().map(|panel| Chart { x_label, panel, x, markers }).collect();
    draw_charts(path, title, &charts)
}

/// The colour and dash of every series of `charts`, in order: one colour per key across
/// the figure (the figure-level check of "same series, same colour").
pub fn series_looks(charts: &[Chart]) -> Vec<Vec<(RGBColor, bool)>> {
    let mut colours = SeriesColours::default();
    charts
        .iter()
        .map(|c| {
            let mut seen: Vec<&str> = Vec::new();
            c.panel
                .series
                .iter()
                .map(|s| {
                    if s.is_reference() {
                        return (INK, true);
                    }
                    let dashed = seen.contains(&s.key());
                    seen.push(s.key());
                    (colours.get(s.key()), dashed)
                })
                .collect()
        })
        .collect()
}

/// Draw `charts` top to bottom into `path` under `title`.
pub fn draw_charts(path: &Path, title: &str, charts: &[Chart]) -> Result<(), String> {
    super::canvas::Format::of(path)?;
    if charts.is_empty() {
        return Err("nothing to plot".into());
    }
    let st = style();
    let looks = series_looks(charts);
    let legend_rows: Vec<usize> = charts.iter().map(|c| legend_layout(&st, c.panel, st.width_u() as i32).1).collect();
    let chart_h = |c: &Chart, rows: usize| st.uu(0.52 * st.width_pt() * if c.x == XRange::EqualScale { 1.5 } else { 1.0 } + ROW_PT * rows as f64 + 2.0);
    let heights: Vec<u32> = charts.iter().zip(&legend_rows).map(|(c, &r)| chart_h(c, r)).collect();
    let title_u = st.uu(title_strip_pt(&st, title, st.width_pt()));
    let size = (st.width_u(), title_u + heights.iter().sum::<u32>());
    super::canvas::write(path, size, |root| {
        let (top, mut rest) = root.split_vertically(title_u);
        draw_title(&top, &st, title)?;
        for ((c, look), h) in charts.iter().zip(&looks).zip(&heights) {
            let (area, below) = rest.split_vertically(*h);
            draw(&area, &st, c, look)?;
            rest = below;
        }
        Ok(())
    })
}

const ROW_PT: f64 = 9.0;
const KEY_PT: f64 = 12.0;
const GAP_PT: f64 = 7.0;
/// Left edge of the legend: past the vertical axis's label area.
const Y_AREA_PT: f64 = 36.0;

/// Where each legend entry of `panel` goes in a strip `width` units wide: (x, row) per
/// entry, and the number of rows.
fn legend_layout(st: &Style, panel: &Panel, width: i32) -> (Vec<(i32, usize)>, usize) {
    let labelled: Vec<&Series> = panel.series.iter().filter(|s| !s.label.is_empty()).collect();
    if labelled.len() <= 1 && panel.series.len() <= 1 {
        return (Vec::new(), 0);
    }
    let x0 = st.u(Y_AREA_PT);
    let (mut x, mut row) = (x0, 0);
    let mut at = Vec::new();
    for s in &panel.series {
        let w = st.u(KEY_PT + 3.0) + st.text_width(&s.label, Role::Tick);
        if x > x0 && x + w > width - st.u(4.0) {
            x = x0;
            row += 1;
        }
        at.push((x, row));
        x += w + st.u(GAP_PT);
    }
    (at, row + 1)
}

fn draw(area: &Area, st: &Style, c: &Chart, looks: &[(RGBColor, bool)]) -> Result<(), String> {
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let (at, rows) = legend_layout(st, c.panel, area.dim_in_pixel().0 as i32);
    let (head, body) = area.split_vertically(st.u(ROW_PT * rows as f64 + 2.0));
    for ((s, &(x, row)), &(col, dashed)) in c.panel.series.iter().zip(&at).zip(looks) {
        let y = st.u(1.0 + ROW_PT * row as f64);
        legend_key(&head, st, (x, y), col, if dashed { Marker::Dashed } else { Marker::Line })?;
        head.draw(&Text::new(s.label.clone(), (x + st.u(KEY_PT + 3.0), y + st.u(ROW_PT / 2.0)), st.font(Role::Tick).pos(Pos::new(HPos::Left, VPos::Center)))).map_err(draw_err)?;
    }
    let curves: Vec<Vec<(f64, f64)>> = c.panel.series.iter().map(|s| if c.markers { finite(&s.points) } else { thin(finite(&s.points)) }).collect();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in curves.iter().flatten() {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let (x_area, y_area, margin) = (st.u(22.0), st.u(Y_AREA_PT), st.u(6.0));
    let ((x0, x1), (y0, y1)) = match c.x {
        XRange::Data => (padded(x0, x1), padded(y0, y1)),
        XRange::Span(a, b) => ((a, b), padded(y0, y1)),
        XRange::EqualScale => {
            // equal scales: widen the shorter span to the plotting area's aspect ratio
            let ((a0, a1), (b0, b1)) = (padded(x0, x1), padded(y0, y1));
            let (w, h) = body.dim_in_pixel();
            let aspect = (w as f64 - (y_area + 2 * margin) as f64).max(1.0) / (h as f64 - (x_area + 2 * margin) as f64).max(1.0);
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
    let (dx, dy) = (axis_decimals(&(x0..x1), 6), axis_decimals(&(y0..y1), 6));
    let fx = move |v: &f64| tick_label(*v, dx);
    let fy = move |v: &f64| tick_label(*v, dy);
    let mut chart = ChartBuilder::on(&body)
        .margin(margin)
        .margin_right(st.u(12.0))
        .margin_top(st.u(2.0))
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|x| e(&x))?;
    st.mesh(&mut chart.configure_mesh())
        .x_labels(6)
        .y_labels(6)
        .x_desc(super::axis_label(c.x_label))
        .y_desc(super::axis_label(&c.panel.y_label))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(|x| e(&x))?;
    for (p, &(col, dashed)) in curves.into_iter().zip(looks) {
        let width = st.line();
        if dashed {
            chart.draw_series(DashedLineSeries::new(p.clone(), st.uu(3.0), st.uu(1.8), col.stroke_width(width))).map_err(|x| e(&x))?;
        } else {
            chart.draw_series(LineSeries::new(p.clone(), col.stroke_width(width))).map_err(|x| e(&x))?;
        }
        if c.markers {
            chart.draw_series(p.into_iter().map(|q| Circle::new(q, st.u(1.6), col.filled()))).map_err(|x| e(&x))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(label: &str) -> Series {
        Series { label: label.into(), points: vec![(0.0, 1.0), (1.0, 2.0)] }
    }

    #[test]
    fn a_series_keeps_its_colour_across_panels() {
        // Fig 6.2's panels: the reference first in one, the runs in both (issue 15: "K_C = 1
        // is orange above and blue below")
        let a = Panel { y_label: "θ_g (deg)".into(), series: vec![s("equilibrium θ_ge"), s("open loop (true)"), s("K_C = 1 (true)"), s("K_C = 1 (observer estimate)")] };
        let b = Panel { y_label: "u (deg)".into(), series: vec![s("K_C = 1"), s("open loop")] };
        let charts = [Chart { x_label: "t (s)", panel: &a, x: XRange::Data, markers: false }, Chart { x_label: "t (s)", panel: &b, x: XRange::Data, markers: false }];
        let looks = series_looks(&charts);
        assert_eq!(looks[0][0], (INK, true), "the reference is dashed ink");
        assert_eq!(looks[0][2].0, looks[1][0].0, "K_C = 1 has one colour in both panels");
        assert_eq!(looks[0][1].0, looks[1][1].0, "open loop has one colour in both panels");
        assert_ne!(looks[0][1].0, looks[0][2].0);
        assert_eq!(looks[0][3], (looks[0][2].0, true), "the estimate of a run: its colour, dashed");
    }
}
