//! Heat maps of ensemble results: 2-D grids, and three orthogonal slices of a 3-D grid (as
//! in Figs 5.1–5.3; through a chosen point, by default the grid's middle), each with a
//! colour bar and optionally a marker at the target. The values come from the library's
//! grid ([`glidefish::ensemble::heatmap::HeatMap`]), filled from the typed rows of the run.

use std::path::Path;

use glidefish::ensemble::heatmap::{HeatMap, SliceAt};

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::Area;
use super::plot::{axis_decimals, draw_title, draw_title_in, tick_label, title_lines, title_strip_pt};
use super::style::{number, Style, Text as Role, UNITS_PER_PT};

/// Viridis-like colour map on [0, 1] (5 anchor colours, linear in between).
fn colour(t: f64) -> RGBColor {
    const A: [(f64, f64, f64); 5] = [(68.0, 1.0, 84.0), (59.0, 82.0, 139.0), (33.0, 145.0, 140.0), (94.0, 201.0, 98.0), (253.0, 231.0, 37.0)];
    let t = t.clamp(0.0, 1.0) * 4.0;
    let i = (t.floor() as usize).min(3);
    let f = t - i as f64;
    let (a, b) = (A[i], A[i + 1]);
    let m = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
}

const MISSING: RGBColor = RGBColor(200, 200, 200);

struct Panel {
    title: String,
    /// The target's (x, y) in this panel, if one is marked.
    marker: Option<(f64, f64)>,
    xl: String,
    yl: String,
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// values[iy * xs.len() + ix]
    values: Vec<f64>,
}

/// A value column as a panel title: `time_s` → "convergence time (s)", `plain_outcome` →
/// "plain Newton"; other names as [`super::axis_label`] writes them.
pub fn value_label_of(col: &str) -> String {
    match col {
        "time_s" => "convergence time (s)".into(),
        c => match c.strip_suffix("_outcome") {
            Some(method) => format!("{} Newton", method.replace('_', " ")),
            None => super::axis_label(c),
        },
    }
}

/// Where the slices of a 3-D grid lie, what is marked (in display units per axis), and
/// whether the values are categories.
#[derive(Debug, Clone, Default)]
pub struct MapOptions {
    /// Slice each axis at the grid value nearest to this; `None`: at the grid's middle.
    pub at: Option<Vec<f64>>,
    /// Mark this point (e.g. the target equilibrium) on every panel where it falls.
    pub marker: Option<Vec<f64>>,
    /// The values are the codes 0, 1, … of these categories: one distinct colour each and a
    /// legend instead of a colour bar. Empty: a continuous colour scale.
    pub categories: Vec<String>,
}

/// A curve drawn over a 2-D map (vertices in the display units of its axes), labelled a
/// third along it and listed once per distinct (label, dash) in the legend.
#[derive(Debug, Clone, Default)]
pub struct OverlayCurve {
    pub vertices: Vec<(f64, f64)>,
    pub dashed: bool,
    /// Drawn beside the curve (e.g. `LP`, `H`) …
    pub label: String,
    /// … and in the legend (e.g. `fold curve (LP)`).
    pub legend: String,
}

/// Curves and labelled points drawn over a 2-D map.
#[derive(Debug, Clone, Default)]
pub struct Overlay {
    pub curves: Vec<OverlayCurve>,
    /// A dot and its label (e.g. a cusp `CP`).
    pub marks: Vec<((f64, f64), String)>,
}

/// Distinct colours for categorical maps (the first, for code 0, is the darkest).
const CATEGORY_COLOURS: [RGBColor; 6] = [RGBColor(38, 24, 95), RGBColor(33, 145, 140), RGBColor(240, 160, 40), RGBColor(200, 60, 50), RGBColor(120, 120, 120), RGBColor(150, 90, 190)];

fn category_colour(v: f64, n: usize) -> RGBColor {
    if v >= 0.0 && v.fract() == 0.0 && (v as usize) < n {
        CATEGORY_COLOURS[v as usize % CATEGORY_COLOURS.len()]
    } else {
        MISSING
    }
}

/// The grid to fill for `n_values` value columns over `axes` (names with units, values in
/// display units, in the grid's order: last axis fastest), sliced as `options` says.
pub fn grid(axes: &[(String, Vec<f64>)], n_values: usize, options: &MapOptions) -> Result<HeatMap, String> {
    if options.marker.as_ref().is_some_and(|v| v.len() != axes.len()) {
        return Err(format!("slice point and marker need one value per axis ({})", axes.len()));
    }
    let at = match &options.at {
        Some(p) => SliceAt::Nearest(p.clone()),
        None => SliceAt::Middle,
    };
    let values: Vec<Vec<f64>> = axes.iter().map(|a| a.1.clone()).collect();
    HeatMap::new(&values, n_values, &at).map_err(|e| e.to_string())
}

/// Draw the filled `map` (made by [`grid`] from the same `axes` and `options`); one row of
/// panels per name in `value_cols`.
pub fn draw_map(map: &HeatMap, out: &Path, axes: &[(String, Vec<f64>)], value_cols: &[String], value_label: &str, title: &str, options: &MapOptions) -> Result<(), String> {
    let mid = map.slice();
    let panels: Vec<Panel> = map
        .panels
        .iter()
        .map(|g| {
            let vc = &value_label_of(&value_cols[g.value]);
            let t = match g.fixed {
                None => vc.clone(),
                Some(k) => {
                    let (name, unit) = super::split_unit(&axes[k].0);
                    let mut slice = format!("slice {name} = {} {unit}", number(axes[k].1[mid[k]], 3));
                    if let Some(m) = &options.marker {
                        slice.push_str(&format!(" (target {})", number(m[k], 3)));
                    }
                    // several value columns: say which one each row of slices shows
                    if value_cols.len() > 1 {
                        format!("{vc}: {slice}")
                    } else {
                        slice
                    }
                }
            };
            Panel {
                title: t,
                marker: options.marker.as_ref().map(|m| (m[g.x], m[g.y])),
                xl: super::axis_label(&axes[g.x].0),
                yl: super::axis_label(&axes[g.y].0),
                xs: axes[g.x].1.clone(),
                ys: axes[g.y].1.clone(),
                values: g.values.clone(),
            }
        })
        .collect();
    draw(out, title, value_label, &options.categories, &panels, &Overlay::default())
}

/// Draw a 2-D `map` as [`draw_map`] does, with `overlay`'s curves and marks on top.
#[allow(clippy::too_many_arguments)]
pub fn draw_map_with_overlay(map: &HeatMap, out: &Path, axes: &[(String, Vec<f64>)], value_col: &str, value_label: &str, title: &str, options: &MapOptions, overlay: &Overlay) -> Result<(), String> {
    if axes.len() != 2 || map.panels.len() != 1 {
        return Err("an overlay is drawn on a single 2-D map".into());
    }
    let g = &map.panels[0];
    let panel = Panel {
        title: value_label_of(value_col),
        marker: options.marker.as_ref().map(|m| (m[g.x], m[g.y])),
        xl: super::axis_label(&axes[g.x].0),
        yl: super::axis_label(&axes[g.y].0),
        xs: axes[g.x].1.clone(),
        ys: axes[g.y].1.clone(),
        values: g.values.clone(),
    };
    draw(out, title, value_label, &options.categories, &[panel], overlay)
}

fn draw(out: &Path, title: &str, value_label: &str, categories: &[String], panels: &[Panel], overlay: &Overlay) -> Result<(), String> {
    super::canvas::Format::of(out)?;
    let n = panels.len().max(1);
    let cols = n.min(3);
    let rows = n.div_ceil(cols);
    let st = super::style::chosen_width().map(Style::new).unwrap_or(if cols == 1 { Style::single_column() } else { Style::default() });
    let side = side_pt(&st, value_label, categories, overlay);
    let panel_w = (st.width_pt() - side) / cols as f64;
    // the captions' strip: as many lines as the longest caption needs at the panel's width
    let caption_pt = panels.iter().map(|p| title_lines(&st, &p.title, panel_w).1.len()).max().unwrap_or(1) as f64 * 10.0 + 2.0;
    let panel_h = panel_w * 0.92 + caption_pt;
    let title_pt = title_strip_pt(&st, title, st.width_pt());
    let size = (st.width_u(), st.uu(title_pt + rows as f64 * panel_h + 2.0));
    super::canvas::write(out, size, |root| render(root, &st, (title_pt, caption_pt), side, title, value_label, categories, panels, cols, rows, overlay))
}

const CAPTION_PT: f64 = 12.0;
const SWATCH_PT: f64 = 7.0;
const LEGEND_ROW_PT: f64 = 10.0;

/// The width of the colour bar or legend at the right, in points.
fn side_pt(st: &Style, value_label: &str, categories: &[String], overlay: &Overlay) -> f64 {
    let (label, notes) = split_label(value_label);
    let widest = |texts: &mut dyn Iterator<Item = String>| texts.map(|t| st.text_width(&t, Role::Tick)).max().unwrap_or(0) as f64 / UNITS_PER_PT;
    if categories.is_empty() {
        // bar, tick labels, the rotated label; the notes below the bar
        (6.0 + 10.0 + 24.0 + 14.0_f64).max(widest(&mut notes.iter().map(|s| s.to_string())) + 10.0)
    } else {
        let mut texts = std::iter::once(label.to_string())
            .chain(categories.iter().enumerate().map(|(i, c)| format!("{i} {c}")))
            .chain(overlay.curves.iter().map(|c| c.legend.clone()))
            .chain(notes.iter().map(|s| s.to_string()));
        widest(&mut texts) + SWATCH_PT + 14.0
    }
}

/// "convergence time (s); grey: not converged; ×: target" → the label and its notes.
fn split_label(value_label: &str) -> (&str, Vec<&str>) {
    let mut parts = value_label.split("; ");
    let label = parts.next().unwrap_or("");
    (label, parts.collect())
}

fn edges(v: &[f64]) -> Vec<f64> {
    let n = v.len();
    if n == 1 {
        return vec![v[0] - 0.5, v[0] + 0.5];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(v[0] - 0.5 * (v[1] - v[0]));
    for i in 0..n - 1 {
        e.push(0.5 * (v[i] + v[i + 1]));
    }
    e.push(v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]));
    e
}

#[allow(clippy::too_many_arguments)]
fn render(root: &Area, st: &Style, (title_pt, caption_pt): (f64, f64), side: f64, title: &str, value_label: &str, categories: &[String], panels: &[Panel], cols: usize, rows: usize, overlay: &Overlay) -> Result<(), String> {
    let er = |e: &dyn std::fmt::Display| e.to_string();
    let (top, rest) = root.split_vertically(st.u(title_pt));
    draw_title(&top, st, title)?;
    let (grid, bar_area) = rest.split_horizontally(rest.dim_in_pixel().0 - st.uu(side));
    let font = st.font(Role::Tick);
    // common colour range over all finite values
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in panels {
        for v in p.values.iter().filter(|v| v.is_finite()) {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
    }
    if !lo.is_finite() {
        lo = 0.0;
        hi = 1.0;
    }
    if hi <= lo {
        hi = lo + 1.0;
    }
    let cells = grid.split_evenly((rows, cols));
    for (p, area) in panels.iter().zip(cells.iter()) {
        let (xe, ye) = (edges(&p.xs), edges(&p.ys));
        let (caption, plot_area) = area.split_vertically(st.u(caption_pt));
        draw_title_in(&caption, st, &p.title, Role::Panel)?;
        let mut chart = ChartBuilder::on(&plot_area)
            .margin(st.u(3.0))
            .margin_top(st.u(1.0))
            .x_label_area_size(st.u(20.0))
            .y_label_area_size(st.u(30.0))
            .build_cartesian_2d(xe[0]..xe[xe.len() - 1], ye[0]..ye[ye.len() - 1])
            .map_err(|e| er(&e))?;
        let (dx, dy) = (axis_decimals(&(xe[0]..xe[xe.len() - 1]), 5), axis_decimals(&(ye[0]..ye[ye.len() - 1]), 5));
        let fx = move |v: &f64| tick_label(*v, dx);
        let fy = move |v: &f64| tick_label(*v, dy);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .x_labels(5)
            .y_labels(5)
            .axis_style(BLACK.mix(0.7).stroke_width(st.axis_line()))
            .set_all_tick_mark_size(st.u(2.0))
            .x_desc(&p.xl)
            .y_desc(&p.yl)
            .label_style(font.clone())
            .axis_desc_style(st.font(Role::Axis))
            .draw()
            .map_err(|e| er(&e))?;
        let nx = p.xs.len();
        chart
            .draw_series((0..p.ys.len()).flat_map(|iy| {
                let (xe, ye) = (&xe, &ye);
                (0..nx).map(move |ix| {
                    let v = p.values[iy * nx + ix];
                    let c = if !categories.is_empty() {
                        category_colour(v, categories.len())
                    } else if v.is_finite() {
                        colour((v - lo) / (hi - lo))
                    } else {
                        MISSING
                    };
                    Rectangle::new([(xe[ix], ye[iy]), (xe[ix + 1], ye[iy + 1])], c.filled())
                })
            }))
            .map_err(|e| er(&e))?;
        for c in &overlay.curves {
            let style = BLACK.stroke_width(st.line());
            if c.dashed {
                chart.draw_series(DashedLineSeries::new(c.vertices.iter().copied(), st.uu(3.0), st.uu(1.8), style)).map_err(|e| er(&e))?;
            } else {
                chart.draw_series(LineSeries::new(c.vertices.iter().copied(), style)).map_err(|e| er(&e))?;
            }
            if let Some(&(x, y)) = c.vertices.get(c.vertices.len() / 3) {
                // the label on a white box beside the vertex a third along the curve
                let w = st.text_width(&c.label, Role::Tick) + st.u(3.0);
                let label = EmptyElement::at((x, y))
                    + Rectangle::new([(st.u(2.0), -st.u(9.0)), (st.u(2.0) + w, -st.u(1.0))], WHITE.mix(0.85).filled())
                    + Text::new(c.label.clone(), (st.u(3.5), -st.u(5.0)), font.clone().pos(Pos::new(HPos::Left, VPos::Center)));
                chart.draw_series(std::iter::once(label)).map_err(|e| er(&e))?;
            }
        }
        for ((x, y), label) in &overlay.marks {
            let w = st.text_width(label, Role::Tick) + st.u(3.0);
            let mark = EmptyElement::at((*x, *y))
                + Circle::new((0, 0), st.u(2.0), BLACK.filled())
                + Rectangle::new([(st.u(3.0), st.u(1.0)), (st.u(3.0) + w, st.u(9.0))], WHITE.mix(0.85).filled())
                + Text::new(label.clone(), (st.u(4.5), st.u(5.0)), font.clone().pos(Pos::new(HPos::Left, VPos::Center)));
            chart.draw_series(std::iter::once(mark)).map_err(|e| er(&e))?;
        }
        if let Some((mx, my)) = p.marker {
            let inside = |x: f64, e: &[f64]| x >= e[0].min(e[e.len() - 1]) && x <= e[0].max(e[e.len() - 1]);
            if inside(mx, &xe) && inside(my, &ye) {
                // a white cross with a dark outline, legible on any colour of the map
                for (style, size) in [(BLACK.stroke_width(st.uu(2.2)), st.u(3.6)), (WHITE.stroke_width(st.uu(1.0)), st.u(3.2))] {
                    chart.draw_series(std::iter::once(Cross::new((mx, my), size, style))).map_err(|e| er(&e))?;
                }
            }
        }
    }
    let (label, notes) = split_label(value_label);
    let left = st.u(6.0);
    let text_at = |area: &Area, text: &str, (x, y): (i32, i32)| area.draw(&Text::new(text.to_string(), (x, y), font.clone().pos(Pos::new(HPos::Left, VPos::Center)))).map_err(|e| er(&e));
    if !categories.is_empty() {
        // legend: the value label, a swatch and a label per category, the curves, the notes
        let row = st.u(LEGEND_ROW_PT);
        let mut y = st.u(CAPTION_PT + 4.0);
        bar_area.draw(&Text::new(label.to_string(), (left, y), st.font(Role::Axis).pos(Pos::new(HPos::Left, VPos::Center)))).map_err(|e| er(&e))?;
        let sw = st.u(SWATCH_PT);
        let swatch = |y: i32, c: RGBColor| bar_area.draw(&Rectangle::new([(left, y - sw / 2), (left + sw, y + sw / 2)], c.filled())).map_err(|e| er(&e));
        for (i, name) in categories.iter().enumerate() {
            y += row;
            swatch(y, CATEGORY_COLOURS[i % CATEGORY_COLOURS.len()])?;
            text_at(&bar_area, &format!("{i} {name}"), (left + sw + st.u(3.0), y))?;
        }
        if overlay.curves.is_empty() {
            y += row;
            swatch(y, MISSING)?;
            text_at(&bar_area, "no data", (left + sw + st.u(3.0), y))?;
        }
        // one legend line per distinct curve legend
        let mut seen: Vec<(&str, bool)> = Vec::new();
        for c in &overlay.curves {
            if seen.contains(&(c.legend.as_str(), c.dashed)) {
                continue;
            }
            seen.push((c.legend.as_str(), c.dashed));
            y += row;
            let pts = vec![(left, y), (left + sw, y)];
            if c.dashed {
                bar_area.draw(&plotters::element::DashedPathElement::new(pts, st.uu(2.0), st.uu(1.2), BLACK.stroke_width(st.line()))).map_err(|e| er(&e))?;
            } else {
                bar_area.draw(&PathElement::new(pts, BLACK.stroke_width(st.line()))).map_err(|e| er(&e))?;
            }
            text_at(&bar_area, &c.legend, (left + sw + st.u(3.0), y))?;
        }
        for note in notes {
            y += row;
            text_at(&bar_area, note, (left, y))?;
        }
        return Ok(());
    }
    // colour bar: ticks on its right, the label rotated beside them, the notes below
    let (bw, bh) = bar_area.dim_in_pixel();
    let notes_h = st.u(LEGEND_ROW_PT * notes.len() as f64 + 4.0);
    let top_pad = st.u(CAPTION_PT + 4.0);
    let bar_h = (bh as i32 - top_pad - notes_h - st.u(20.0)).max(st.u(20.0));
    let bar_box = bar_area.clone().shrink((left, top_pad), (bw - left as u32, bar_h as u32));
    let mut bar = ChartBuilder::on(&bar_box)
        .margin_right(st.u(16.0))
        .y_label_area_size(0)
        .right_y_label_area_size(st.u(24.0))
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|e| er(&e))?;
    let db = axis_decimals(&(lo..hi), 6);
    let fb = move |v: &f64| tick_label(*v, db);
    bar.configure_mesh()
        .disable_mesh()
        .y_label_formatter(&fb)
        .disable_x_axis()
        .y_labels(6)
        .axis_style(BLACK.mix(0.7).stroke_width(st.axis_line()))
        .set_all_tick_mark_size(st.u(2.0))
        .label_style(font.clone())
        .draw()
        .map_err(|e| er(&e))?;
    let steps = 100;
    bar.draw_series((0..steps).map(|k| {
        let a = lo + (hi - lo) * k as f64 / steps as f64;
        let b = lo + (hi - lo) * (k + 1) as f64 / steps as f64;
        Rectangle::new([(0.0, a), (1.0, b)], colour(k as f64 / (steps - 1) as f64).filled())
    }))
    .map_err(|e| er(&e))?;
    let (bx, _) = bar_box.get_pixel_range();
    let (ox, _) = bar_area.get_base_pixel();
    bar_area
        .draw(&Text::new(label.to_string(), (bx.end - ox - st.u(5.0), top_pad + bar_h / 2), st.font(Role::Axis).pos(Pos::new(HPos::Center, VPos::Center)).transform(FontTransform::Rotate270)))
        .map_err(|e| er(&e))?;
    for (i, note) in notes.iter().enumerate() {
        text_at(&bar_area, note, (left, top_pad + bar_h + st.u(10.0 + LEGEND_ROW_PT * i as f64)))?;
    }
    Ok(())
}
