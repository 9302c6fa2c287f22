//! Heat maps of ensemble results: 2-D grids, and three orthogonal slices of a 3-D grid (as
//! in Figs 5.1–5.3; through a chosen point, by default the grid's middle), each with a
//! colour bar and optionally a marker at the target. The values come from the library's
//! grid ([`glidefish::ensemble::heatmap::HeatMap`]), filled from the typed rows of the run.

use std::path::Path;

use glidefish::ensemble::heatmap::{HeatMap, SliceAt};

use plotters::prelude::*;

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
            let vc = &value_cols[g.value];
            let t = match g.fixed {
                None => vc.clone(),
                Some(k) => {
                    let (name, unit) = super::split_unit(&axes[k].0);
                    let mut slice = format!("slice {name} = {:.4} {unit}", axes[k].1[mid[k]]);
                    if let Some(m) = &options.marker {
                        slice.push_str(&format!(" (target {:.4})", m[k]));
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
        title: value_col.to_string(),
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
    super::plot::ensure_font()?;
    let n = panels.len();
    let cols = n.min(3);
    let rows = n.div_ceil(cols);
    let (w, h) = (520 * cols as u32 + 140, 470 * rows as u32 + 70);
    let ext = out.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).unwrap_or_default();
    match ext.as_str() {
        "svg" => super::render_atomic(out, |tmp| render(SVGBackend::new(tmp, (w, h)).into_drawing_area(), title, value_label, categories, panels, cols, rows, overlay)),
        "png" => super::render_atomic(out, |tmp| render(BitMapBackend::new(tmp, (w, h)).into_drawing_area(), title, value_label, categories, panels, cols, rows, overlay)),
        other => Err(format!("unsupported figure format '.{other}' (accepted: .svg, .png)")),
    }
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
fn render<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, title: &str, value_label: &str, categories: &[String], panels: &[Panel], cols: usize, rows: usize, overlay: &Overlay) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let er = |e: &dyn std::fmt::Display| e.to_string();
    root.fill(&WHITE).map_err(|e| er(&e))?;
    let (top, rest) = root.split_vertically(50);
    top.draw(&Text::new(title.to_string(), (20, 15), ("sans-serif", 22).into_font())).map_err(|e| er(&e))?;
    let (grid, bar_area) = rest.split_horizontally(rest.dim_in_pixel().0 - 140);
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
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(xe[0]..xe[xe.len() - 1], ye[0]..ye[ye.len() - 1])
            .map_err(|e| er(&e))?;
        chart.configure_mesh().disable_mesh().x_desc(&p.xl).y_desc(&p.yl).label_style(("sans-serif", 13)).draw().map_err(|e| er(&e))?;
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
            let style = BLACK.stroke_width(2);
            if c.dashed {
                chart.draw_series(DashedLineSeries::new(c.vertices.iter().copied(), 8, 5, style)).map_err(|e| er(&e))?;
            } else {
                chart.draw_series(LineSeries::new(c.vertices.iter().copied(), style)).map_err(|e| er(&e))?;
            }
            if let Some(&(x, y)) = c.vertices.get(c.vertices.len() / 3) {
                // the label on a white box beside the vertex a third along the curve
                let w = 9 * c.label.chars().count() as i32 + 6;
                let font = ("sans-serif", 14).into_font();
                let label = EmptyElement::at((x, y)) + Rectangle::new([(6, -22), (6 + w, -4)], WHITE.mix(0.85).filled()) + Text::new(c.label.clone(), (9, -20), font);
                chart.draw_series(std::iter::once(label)).map_err(|e| er(&e))?;
            }
        }
        for ((x, y), label) in &overlay.marks {
            let font = ("sans-serif", 14).into_font();
            let w = 9 * label.chars().count() as i32 + 6;
            let mark = EmptyElement::at((*x, *y)) + Circle::new((0, 0), 5, BLACK.filled()) + Rectangle::new([(7, 2), (7 + w, 20)], WHITE.mix(0.85).filled()) + Text::new(label.clone(), (10, 4), font);
            chart.draw_series(std::iter::once(mark)).map_err(|e| er(&e))?;
        }
        if let Some((mx, my)) = p.marker {
            let inside = |x: f64, e: &[f64]| x >= e[0].min(e[e.len() - 1]) && x <= e[0].max(e[e.len() - 1]);
            if inside(mx, &xe) && inside(my, &ye) {
                // a white cross with a dark outline, legible on any colour of the map
                for (style, size) in [(BLACK.stroke_width(4), 9), (WHITE.stroke_width(2), 8)] {
                    chart.draw_series(std::iter::once(Cross::new((mx, my), size, style))).map_err(|e| er(&e))?;
                }
            }
        }
    }
    if !categories.is_empty() {
        // legend: a swatch and a label per category, under the value label
        let font = ("sans-serif", 13).into_font();
        bar_area.draw(&Text::new(value_label.to_string(), (0, 40), font.clone())).map_err(|e| er(&e))?;
        for (i, label) in categories.iter().enumerate() {
            let y = 64 + 24 * i as i32;
            let c = CATEGORY_COLOURS[i % CATEGORY_COLOURS.len()];
            bar_area.draw(&Rectangle::new([(0, y), (16, y + 16)], c.filled())).map_err(|e| er(&e))?;
            bar_area.draw(&Text::new(format!("{i} {label}"), (22, y + 2), font.clone())).map_err(|e| er(&e))?;
        }
        let mut y = 64 + 24 * categories.len() as i32;
        if overlay.curves.is_empty() {
            bar_area.draw(&Rectangle::new([(0, y), (16, y + 16)], MISSING.filled())).map_err(|e| er(&e))?;
            bar_area.draw(&Text::new("no data", (22, y + 2), font.clone())).map_err(|e| er(&e))?;
        }
        // one legend line per distinct curve legend
        let mut seen: Vec<(&str, bool)> = Vec::new();
        for c in &overlay.curves {
            if seen.contains(&(c.legend.as_str(), c.dashed)) {
                continue;
            }
            seen.push((c.legend.as_str(), c.dashed));
            y += 24;
            let pts = vec![(0, y + 8), (18, y + 8)];
            if c.dashed {
                bar_area.draw(&plotters::element::DashedPathElement::new(pts, 5, 3, BLACK.stroke_width(2))).map_err(|e| er(&e))?;
            } else {
                bar_area.draw(&PathElement::new(pts, BLACK.stroke_width(2))).map_err(|e| er(&e))?;
            }
            bar_area.draw(&Text::new(c.legend.clone(), (22, y + 2), font.clone())).map_err(|e| er(&e))?;
        }
        root.present().map_err(|e| er(&e))?;
        return Ok(());
    }
    // colour bar
    let mut bar = ChartBuilder::on(&bar_area)
        .margin_top(40)
        .margin_bottom(60)
        .margin_right(70)
        .y_label_area_size(0)
        .right_y_label_area_size(50)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|e| er(&e))?;
    bar.configure_mesh().disable_mesh().disable_x_axis().y_desc(value_label).label_style(("sans-serif", 13)).draw().map_err(|e| er(&e))?;
    let steps = 100;
    bar.draw_series((0..steps).map(|k| {
        let a = lo + (hi - lo) * k as f64 / steps as f64;
        let b = lo + (hi - lo) * (k + 1) as f64 / steps as f64;
        Rectangle::new([(0.0, a), (1.0, b)], colour(k as f64 / (steps - 1) as f64).filled())
    }))
    .map_err(|e| er(&e))?;
    root.present().map_err(|e| er(&e))?;
    Ok(())
}
