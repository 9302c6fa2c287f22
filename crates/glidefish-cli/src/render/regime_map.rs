//! The regime map of `glidefish heading sweep` as a figure: the regimes as categorical colours
//! over two of the four axes, one panel per combination of grid values of the other two
//! (columns: the faster-varying of them, rows: the slower). Each grid value gets an equal cell
//! (the values are a grid, often log-spaced), labelled with its value. The panels come from the
//! library's [`RegimeGrid::facets`]; this draws them in the figure style of [`super::style`]:
//! 3.5 in wide for one panel, 7 in for several (wider when more than four panels share a
//! row), or `--figure-width`; the legend of the regimes at the right, outside the panels.

use std::path::Path;

use glidefish::heading::map::{Facet, MapAxis, RegimeGrid, RegimeTag};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::Area;
use super::plot::{draw_err, draw_title, draw_title_in, title_lines, title_strip_pt};
use super::style::{Style, Text as Role, UNITS_PER_PT, WIDTH_RANGE_IN};

/// The colour of each regime, in the order of [`RegimeTag::ALL`]: converged green, steady
/// offset blue, limit cycle orange, diverged vermilion, not settled grey, failed black
/// (Okabe–Ito hues).
const REGIME_COLOURS: [RGBColor; 6] = [RGBColor(0, 158, 115), RGBColor(0, 114, 178), RGBColor(230, 159, 0), RGBColor(213, 94, 0), RGBColor(170, 170, 170), RGBColor(0, 0, 0)];
/// A point whose row has not arrived.
const NO_DATA: RGBColor = RGBColor(255, 255, 255);

/// The most panels a figure holds.
pub const MAX_PANELS: usize = 100;

/// An axis value as a short label: `0.1`, `15`, `1.07`.
pub fn short(v: f64) -> String {
    if v == v.round() && v.abs() < 1e6 {
        return format!("{v:.0}");
    }
    let digits = (2 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    s
}

/// The axis name with its unit, for labels: `boundary layer ε (rad/s)`, `tail limit (deg)`, `k1`.
pub fn axis_title(a: MapAxis) -> &'static str {
    match a {
        MapAxis::Epsilon => "boundary layer ε (rad/s)",
        MapAxis::TailLimit => "tail limit (deg)",
        MapAxis::K1 => "k1",
        MapAxis::K2 => "k2",
    }
}

/// The same, short, for a narrow panel: `ε (rad/s)`.
fn axis_title_short(a: MapAxis) -> &'static str {
    match a {
        MapAxis::Epsilon => "ε (rad/s)",
        a => axis_title(a),
    }
}

/// A panel's fixed value: `ε = 0.1 rad/s`, `tail limit = 15 deg`, `k1 = 30`.
fn fixed_value(a: MapAxis, v: f64) -> String {
    match a {
        MapAxis::Epsilon => format!("ε = {} rad/s", short(v)),
        MapAxis::TailLimit => format!("tail limit = {} deg", short(v)),
        MapAxis::K1 => format!("k1 = {}", short(v)),
        MapAxis::K2 => format!("k2 = {}", short(v)),
    }
}

/// Layout in points: the panels' strip for their captions, the axes' label areas, the
/// legend's swatch and row, and the narrowest panel the default width allows.
const CAPTION_PT: f64 = 12.0;
const X_AREA_PT: f64 = 22.0;
const Y_AREA_PT: f64 = 30.0;
const SWATCH_PT: f64 = 7.0;
const ROW_PT: f64 = 11.0;
const MIN_PANEL_PT: f64 = 110.0;
const MARGIN_PT: f64 = 3.0;

/// The style of a figure of `cols` panels a row whose legend is `side_pt` wide.
fn style_for(cols: usize, side_pt: f64) -> Style {
    if let Some(w) = super::style::chosen_width() {
        return Style::new(w);
    }
    if cols == 1 {
        // one panel, or panels in one column: a single-column figure
        return Style::single_column();
    }
    let need_in = (side_pt + cols as f64 * MIN_PANEL_PT) / 72.0;
    Style::new(need_in.clamp(super::style::DOUBLE_COLUMN_IN, WIDTH_RANGE_IN.1))
}

/// The legend's width (pt): the heading, or a swatch and the longest regime name.
fn side_pt(st: &Style) -> f64 {
    let widest = RegimeTag::ALL.iter().map(|t| st.text_width(t.label(), Role::Tick)).chain(std::iter::once(st.text_width("regime", Role::Panel))).max().unwrap_or(0) as f64 / UNITS_PER_PT;
    SWATCH_PT + 4.0 + widest + 8.0
}

/// Draw `facets` of `grid` to `out` (.svg, .png or .pdf), `cols` panels a row, under `title`.
pub fn draw(grid: &RegimeGrid, facets: &[Facet], cols: usize, title: &str, out: &Path) -> Result<(), String> {
    if facets.is_empty() {
        return Err("no panels to draw".into());
    }
    super::canvas::Format::of(out)?;
    let cols = cols.clamp(1, facets.len());
    let rows = facets.len().div_ceil(cols);
    let side = side_pt(&Style::default());
    let st = style_for(cols, side);
    let panel_w = (st.width_pt() - side) / cols as f64;
    // the plotting area 0.8 of its width high, with the axes, the caption and the margins
    let panel_h = (panel_w - Y_AREA_PT - 2.0 * MARGIN_PT) * 0.8 + X_AREA_PT + CAPTION_PT + 2.0 * MARGIN_PT + 2.0;
    let title_pt = title_strip_pt(&st, title, st.width_pt());
    let size = (st.width_u(), st.uu(title_pt + rows as f64 * panel_h + 4.0));
    super::canvas::write(out, size, |root| render(root, &st, (title_pt, side), grid, facets, cols, rows, title))
}

#[allow(clippy::too_many_arguments)]
fn render(root: &Area, st: &Style, (title_pt, side): (f64, f64), grid: &RegimeGrid, facets: &[Facet], cols: usize, rows: usize, title: &str) -> Result<(), String> {
    let (top, rest) = root.split_vertically(st.u(title_pt));
    draw_title(&top, st, title)?;
    let (area, legend) = rest.split_horizontally(rest.dim_in_pixel().0 as i32 - st.u(side));
    let cells = area.split_evenly((rows, cols));
    for (f, cell) in facets.iter().zip(cells.iter()) {
        let caption = f.fixed.iter().map(|&(a, k)| fixed_value(a, grid.axis(a)[k])).collect::<Vec<_>>().join(", ");
        let (xs, ys) = (grid.axis(f.x), grid.axis(f.y));
        let (cw, _) = cell.dim_in_pixel();
        let caption_u = st.u(CAPTION_PT * title_lines(st, &caption, cw as f64 / UNITS_PER_PT).1.len().max(1) as f64);
        let (head, body) = cell.split_vertically(caption_u);
        draw_title_in(&head, st, &caption, Role::Panel)?;
        let (bw, bh) = body.dim_in_pixel();
        let (pw, ph) = ((bw as i32 - st.u(Y_AREA_PT + 2.0 * MARGIN_PT)).max(st.u(20.0)), (bh as i32 - st.u(X_AREA_PT + 2.0 * MARGIN_PT)).max(st.u(20.0)));
        // label every k-th value when they would crowd (a label's width and a gap across, a
        // line up)
        let widest = xs.iter().map(|&v| st.text_width(&short(v), Role::Tick)).max().unwrap_or(0) + st.u(4.0);
        let kx = ((widest * f.nx as i32) as u32).div_ceil(pw as u32).max(1) as usize;
        let ky = ((st.u(Role::Tick.pt() + 2.0) * f.ny as i32) as u32).div_ceil(ph as u32).max(1) as usize;
        let pick = |a: MapAxis, room: i32| if st.text_width(axis_title(a), Role::Axis) <= room { axis_title(a) } else { axis_title_short(a) };
        let mut chart = ChartBuilder::on(&body)
            .margin(st.u(MARGIN_PT))
            .x_label_area_size(st.u(X_AREA_PT))
            .y_label_area_size(st.u(Y_AREA_PT))
            .build_cartesian_2d(-0.5..f.nx as f64 - 0.5, -0.5..f.ny as f64 - 0.5)
            .map_err(draw_err)?;
        // the key points fall on the integers (one per grid value): their labels are the values
        let label = |vals: &[f64], every: usize, v: &f64| {
            let i = v.round();
            if (v - i).abs() < 1e-9 && i >= 0.0 && (i as usize) < vals.len() && (i as usize).is_multiple_of(every) {
                short(vals[i as usize])
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(f.nx)
            .y_labels(f.ny)
            .x_desc(pick(f.x, pw))
            .y_desc(pick(f.y, ph))
            .x_label_formatter(&|v| label(xs, kx, v))
            .y_label_formatter(&|v| label(ys, ky, v))
            .axis_style(BLACK.mix(0.7).stroke_width(st.axis_line()))
            .set_all_tick_mark_size(st.u(2.0))
            .label_style(st.font(Role::Tick))
            .axis_desc_style(st.font(Role::Axis))
            .draw()
            .map_err(draw_err)?;
        chart
            .draw_series((0..f.ny).flat_map(|iy| {
                (0..f.nx).map(move |ix| {
                    let c = f.cells[iy * f.nx + ix].map_or(NO_DATA, |t| REGIME_COLOURS[t.code() as usize]);
                    let (x, y) = (ix as f64, iy as f64);
                    Rectangle::new([(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)], c.filled())
                })
            }))
            .map_err(draw_err)?;
        // thin white lines between the cells
        let seam = st.uu(0.5);
        chart
            .draw_series((0..f.ny).flat_map(|iy| {
                (0..f.nx).map(move |ix| {
                    let (x, y) = (ix as f64, iy as f64);
                    Rectangle::new([(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)], WHITE.stroke_width(seam))
                })
            }))
            .map_err(draw_err)?;
    }
    let y0 = st.u(CAPTION_PT + 4.0);
    let x0 = st.u(4.0);
    legend.draw(&Text::new("regime", (x0, y0), st.font(Role::Panel).pos(Pos::new(HPos::Left, VPos::Center)))).map_err(draw_err)?;
    for (i, t) in RegimeTag::ALL.iter().enumerate() {
        let cy = y0 + st.u(ROW_PT * (i as f64 + 1.2));
        let h = st.u(SWATCH_PT / 2.0);
        legend.draw(&Rectangle::new([(x0, cy - h), (x0 + 2 * h, cy + h)], REGIME_COLOURS[i].filled())).map_err(draw_err)?;
        legend.draw(&Rectangle::new([(x0, cy - h), (x0 + 2 * h, cy + h)], BLACK.mix(0.5).stroke_width(st.uu(0.3)))).map_err(draw_err)?;
        legend.draw(&Text::new(t.label().to_string(), (x0 + 2 * h + st.u(4.0), cy), st.font(Role::Tick).pos(Pos::new(HPos::Left, VPos::Center)))).map_err(draw_err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::short;

    #[test]
    fn axis_values_print_short() {
        assert_eq!(short(15.0), "15");
        assert_eq!(short(0.1), "0.1");
        assert_eq!(short(1.0666666666666667), "1.07");
        assert_eq!(short(0.17782794100389226), "0.178");
        assert_eq!(short(20.000000000000004), "20");
        assert_eq!(short(12.5), "12.5");
    }
}
