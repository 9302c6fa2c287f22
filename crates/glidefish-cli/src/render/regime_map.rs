//! The regime map of `glidefish heading sweep` as a figure: the regimes as categorical colours
//! over two of the four axes, one panel per combination of grid values of the other two
//! (columns: the faster-varying of them, rows: the slower). Each grid value gets an equal cell
//! (the values are a grid, often log-spaced), labelled with its value. The panels come from the
//! library's [`RegimeGrid::facets`]; this draws them.

use std::path::Path;

use glidefish::heading::map::{Facet, MapAxis, RegimeGrid, RegimeTag};
use plotters::prelude::*;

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

/// The axis name with its unit, for labels: `ε (rad/s)`, `tail limit (deg)`, `k1`.
pub fn axis_title(a: MapAxis) -> &'static str {
    match a {
        MapAxis::Epsilon => "boundary layer ε (rad/s)",
        MapAxis::TailLimit => "tail limit (deg)",
        MapAxis::K1 => "k1",
        MapAxis::K2 => "k2",
    }
}

fn symbol(a: MapAxis) -> &'static str {
    match a {
        MapAxis::Epsilon => "ε",
        MapAxis::TailLimit => "limit",
        MapAxis::K1 => "k1",
        MapAxis::K2 => "k2",
    }
}

/// Draw `facets` of `grid` to `out` (.svg, .png or .pdf), `cols` panels a row, under `title`.
pub fn draw(grid: &RegimeGrid, facets: &[Facet], cols: usize, title: &str, out: &Path) -> Result<(), String> {
    if facets.is_empty() {
        return Err("no panels to draw".into());
    }
    super::canvas::Format::of(out)?;
    let cols = cols.clamp(1, facets.len());
    let rows = facets.len().div_ceil(cols);
    // smaller panels when there are many
    let (pw, ph) = if cols * rows > 16 { (300u32, 270u32) } else if cols * rows > 4 { (380, 340) } else { (520, 460) };
    let (w, h) = (pw * cols as u32 + 190, ph * rows as u32 + 60);
    super::canvas::write_px(out, (w, h), |root| render(root.clone(), grid, facets, cols, rows, title))
}

fn render<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, grid: &RegimeGrid, facets: &[Facet], cols: usize, rows: usize, title: &str) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let er = |e: &dyn std::fmt::Display| e.to_string();
    root.fill(&WHITE).map_err(|e| er(&e))?;
    let (top, rest) = root.split_vertically(50);
    top.draw(&Text::new(title.to_string(), (20, 15), ("sans-serif", 20).into_font())).map_err(|e| er(&e))?;
    let (area, legend) = rest.split_horizontally(rest.dim_in_pixel().0 - 190);
    let cells = area.split_evenly((rows, cols));
    for (f, cell) in facets.iter().zip(cells.iter()) {
        let caption = f.fixed.iter().map(|&(a, k)| format!("{} = {}", symbol(a), short(grid.axis(a)[k]))).collect::<Vec<_>>().join(", ");
        let (xs, ys) = (grid.axis(f.x), grid.axis(f.y));
        // label every k-th value when they would crowd (about 34 px a label across, 20 up)
        let pw = cell.dim_in_pixel().0.saturating_sub(90).max(40) as usize;
        let ph = cell.dim_in_pixel().1.saturating_sub(80).max(40) as usize;
        let (kx, ky) = ((f.nx * 34).div_ceil(pw).max(1), (f.ny * 20).div_ceil(ph).max(1));
        let mut chart = ChartBuilder::on(cell)
            .caption(&caption, ("sans-serif", 15))
            .margin(8)
            .x_label_area_size(38)
            .y_label_area_size(52)
            .build_cartesian_2d(-0.5..f.nx as f64 - 0.5, -0.5..f.ny as f64 - 0.5)
            .map_err(|e| er(&e))?;
        // the key points fall on the integers (one per grid value): their labels are the values
        let label = |vals: &[f64], every: usize, v: &f64| {
            let i = v.round();
            if (v - i).abs() < 1e-9 && i >= 0.0 && (i as usize) < vals.len() && (i as usize) % every == 0 {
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
            .x_desc(axis_title(f.x))
            .y_desc(axis_title(f.y))
            .x_label_formatter(&|v| label(xs, kx, v))
            .y_label_formatter(&|v| label(ys, ky, v))
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(|e| er(&e))?;
        chart
            .draw_series((0..f.ny).flat_map(|iy| {
                (0..f.nx).map(move |ix| {
                    let c = f.cells[iy * f.nx + ix].map_or(NO_DATA, |t| REGIME_COLOURS[t.code() as usize]);
                    let (x, y) = (ix as f64, iy as f64);
                    Rectangle::new([(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)], c.filled())
                })
            }))
            .map_err(|e| er(&e))?;
        // thin white lines between the cells
        chart
            .draw_series((0..f.ny).flat_map(|iy| {
                (0..f.nx).map(move |ix| {
                    let (x, y) = (ix as f64, iy as f64);
                    Rectangle::new([(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)], WHITE.stroke_width(1))
                })
            }))
            .map_err(|e| er(&e))?;
    }
    let font = ("sans-serif", 14).into_font();
    legend.draw(&Text::new("regime", (10, 40), font.clone())).map_err(|e| er(&e))?;
    for (i, t) in RegimeTag::ALL.iter().enumerate() {
        let y = 66 + 26 * i as i32;
        legend.draw(&Rectangle::new([(10, y), (28, y + 18)], REGIME_COLOURS[i].filled())).map_err(|e| er(&e))?;
        legend.draw(&Text::new(t.label().to_string(), (36, y + 2), font.clone())).map_err(|e| er(&e))?;
    }
    root.present().map_err(|e| er(&e))?;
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
