//! Three-dimensional paths in one box (Fig. 8.12: the tracked path against the reference
//! helix), SVG or PNG, written atomically ([`super::render_atomic`]).
//!
//! Each series is a labelled list of inertial positions (x, y, z) in metres with z down
//! (depth), drawn with plotters' 3-D coordinates (`build_cartesian_3d`) so that depth
//! increases downward; x and y share one scale, depth has its own. A legend names every
//! series; the start of the first series is marked.

use std::ops::Range;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::plot::{axis_decimals, draw_err, ensure_font, padded, text_style, thin_px, tick_label, Pen, C_TEXT, MIN_PX, TOL_PX};

const WIDTH: u32 = 1200;
const HEIGHT: u32 = 1000;

/// One path: a legend label, its points (x, y, z) in m with z the depth, and its look.
#[derive(Debug, Clone)]
pub struct PathSeries {
    pub label: String,
    pub points: Vec<[f64; 3]>,
    /// Dashed (e.g. the reference) or solid.
    pub dashed: bool,
}

fn extent(series: &[PathSeries], k: usize) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for p in series.iter().flat_map(|s| &s.points) {
        if p.iter().all(|v| v.is_finite()) {
            lo = lo.min(p[k]);
            hi = hi.max(p[k]);
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// Draw `series` into `path` (.svg or .png) under `title`. Non-finite points are skipped.
pub fn path_figure(path: &Path, title: &str, series: &[PathSeries]) -> Result<(), String> {
    let ext = path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).unwrap_or_default();
    if ext != "svg" && ext != "png" {
        return Err(format!("cannot write figure {}: unsupported format '.{ext}' (accepted: .svg, .png)", path.display()));
    }
    if !series.iter().any(|s| s.points.iter().any(|p| p.iter().all(|v| v.is_finite()))) {
        return Err(format!("cannot plot {}: no finite points", path.display()));
    }
    ensure_font()?;
    super::render_atomic(path, |tmp| {
        if ext == "svg" {
            let root = SVGBackend::new(tmp, (WIDTH, HEIGHT)).into_drawing_area();
            draw(&root, title, series, Pen::Vector)?;
            root.present().map_err(|e| e.to_string())
        } else {
            let root = BitMapBackend::new(tmp, (WIDTH, HEIGHT)).into_drawing_area();
            draw(&root, title, series, Pen::Raster)?;
            root.present().map_err(|e| e.to_string())
        }
    })
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, title: &str, series: &[PathSeries], pen: Pen) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let (top, rest) = root.split_vertically(48);
    top.draw(&Text::new(title.to_string(), (20, 12), text_style(22, C_TEXT))).map_err(draw_err)?;
    let (legend_area, plot_area) = rest.split_vertically(52 + 22 * series.len() as u32);
    // legend: one line per series
    for (i, s) in series.iter().enumerate() {
        let c = super::PALETTE[i % super::PALETTE.len()];
        let y = 8 + 22 * i as i32;
        let key = vec![(24, y + 8), (60, y + 8)];
        if s.dashed {
            legend_area.draw(&plotters::element::DashedPathElement::new(key, 7, 4, c.stroke_width(2))).map_err(draw_err)?;
        } else {
            legend_area.draw(&PathElement::new(key, c.stroke_width(2))).map_err(draw_err)?;
        }
        legend_area.draw(&Text::new(s.label.clone(), (70, y), text_style(15, C_TEXT))).map_err(draw_err)?;
    }
    if let Some(first) = series.first() {
        let y = 8 + 22 * series.len() as i32;
        legend_area.draw(&Circle::new((42, y + 8), 6, super::PALETTE[0].filled())).map_err(draw_err)?;
        legend_area.draw(&Text::new(format!("start of {}", first.label), (70, y), text_style(15, C_TEXT))).map_err(draw_err)?;
    }

    // Equal scale on x and y; depth with its own. The plotted vertical is −z (depth down).
    let hx = padded(extent(series, 0));
    let hy = padded(extent(series, 1));
    let half = 0.5 * (hx.end - hx.start).max(hy.end - hy.start);
    let (cx, cy) = (0.5 * (hx.start + hx.end), 0.5 * (hy.start + hy.end));
    let xr = (cx - half)..(cx + half);
    let yr = (cy - half)..(cy + half);
    let zr = padded(extent(series, 2));
    let vr: Range<f64> = (-zr.end)..(-zr.start);

    let mut chart = ChartBuilder::on(&plot_area).build_cartesian_3d(xr.clone(), vr.clone(), yr.clone()).map_err(draw_err)?;
    let aspect = ((zr.end - zr.start) / (2.0 * half)).clamp(0.7, 1.5);
    let projection = |mut pb: plotters::coord::ranged3d::ProjectionMatrixBuilder| {
        pb.yaw = 0.65;
        pb.pitch = 0.35;
        pb.scale = 1.0;
        pb.into_matrix()
    };
    // fit the projected box into the area with room for the tick labels and axis titles
    let (pw, ph) = plot_area.dim_in_pixel();
    let (avail_w, avail_h) = ((pw as f64 - 2.0 * 95.0).max(50.0), (ph as f64 - 2.0 * 65.0).max(50.0));
    let mut side = 100.0;
    for _ in 0..2 {
        chart.set_3d_pixel_range((side as i32, (side * aspect) as i32, side as i32));
        chart.with_projection(projection);
        let coord = chart.as_coord_spec();
        let (mut x0, mut x1, mut y0, mut y1) = (i32::MAX, i32::MIN, i32::MAX, i32::MIN);
        for &a in &[xr.start, xr.end] {
            for &b in &[vr.start, vr.end] {
                for &c in &[yr.start, yr.end] {
                    let (px, py) = coord.translate(&(a, b, c));
                    (x0, x1, y0, y1) = (x0.min(px), x1.max(px), y0.min(py), y1.max(py));
                }
            }
        }
        side *= (avail_w / (x1 - x0).max(1) as f64).min(avail_h / (y1 - y0).max(1) as f64);
    }
    const N_H: usize = 6;
    const N_V: usize = 7;
    let (dx, dv, dy) = (axis_decimals(&xr, N_H), axis_decimals(&vr, N_V), axis_decimals(&yr, N_H));
    let fx = move |v: &f64| tick_label(*v, dx);
    let fv = move |v: &f64| tick_label(-*v, dv);
    let fy = move |v: &f64| tick_label(*v, dy);
    chart
        .configure_axes()
        .label_style(text_style(13, C_TEXT))
        .tick_size(5)
        .x_labels(N_H)
        .y_labels(N_V)
        .z_labels(N_H)
        .max_light_lines(1)
        .bold_grid_style(BLACK.mix(0.12))
        .axis_panel_style(RGBColor(245, 247, 250).filled())
        .x_formatter(&fx)
        .y_formatter(&fv)
        .z_formatter(&fy)
        .draw()
        .map_err(draw_err)?;

    let coord = chart.as_coord_spec().clone();
    for (i, s) in series.iter().enumerate() {
        let c = super::PALETTE[i % super::PALETTE.len()];
        let pts: Vec<(f64, f64, f64)> = s.points.iter().filter(|p| p.iter().all(|v| v.is_finite())).map(|p| (p[0], -p[2], p[1])).collect();
        let pts = thin_px(&pts, |q| coord.translate(q), MIN_PX, TOL_PX);
        let px: Vec<(i32, i32)> = pts.iter().map(|q| coord.translate(q)).collect();
        pen.stroke(root, &px, c, 2, s.dashed)?;
        if i == 0 {
            if let Some(p) = pts.first() {
                chart.draw_series(std::iter::once(Circle::new(*p, 6, c.filled()))).map_err(draw_err)?;
            }
        }
    }

    // axis titles with units, next to the edges that carry the tick labels
    let centre = coord.translate(&(0.5 * (xr.start + xr.end), 0.5 * (vr.start + vr.end), 0.5 * (yr.start + yr.end)));
    type P3 = (f64, f64, f64);
    let titles: [(&str, P3, P3); 3] = [
        ("x (m)", (xr.start, vr.start, yr.end), (xr.end, vr.start, yr.end)),
        ("y (m)", (xr.end, vr.start, yr.start), (xr.end, vr.start, yr.end)),
        ("depth z (m)", (xr.start, vr.start, yr.end), (xr.start, vr.end, yr.end)),
    ];
    for (text, a, b) in titles {
        let (pa, pb) = (coord.translate(&a), coord.translate(&b));
        let mid = ((pa.0 + pb.0) as f64 / 2.0, (pa.1 + pb.1) as f64 / 2.0);
        let dir = ((pb.0 - pa.0) as f64, (pb.1 - pa.1) as f64);
        let len = (dir.0 * dir.0 + dir.1 * dir.1).sqrt().max(1.0);
        let mut nrm = (-dir.1 / len, dir.0 / len);
        if nrm.0 * (mid.0 - centre.0 as f64) + nrm.1 * (mid.1 - centre.1 as f64) < 0.0 {
            nrm = (-nrm.0, -nrm.1);
        }
        let pos = ((mid.0 + nrm.0 * 48.0) as i32, (mid.1 + nrm.1 * 48.0) as i32);
        let vertical = dir.1.abs() > 2.0 * dir.0.abs();
        let style = text_style(15, C_TEXT).pos(Pos::new(HPos::Center, VPos::Center));
        let style = if vertical { style.transform(FontTransform::Rotate270) } else { style };
        root.draw(&Text::new(text.to_string(), pos, style)).map_err(draw_err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A descending helix of radius 0.66 m and a path spiralling in onto it from a glide.
    fn helix_and_path() -> Vec<PathSeries> {
        let n = 600;
        let (r, w, vz) = (0.66, 0.27, 0.137);
        let reference = (0..n)
            .map(|i| {
                let t = 80.0 * i as f64 / (n - 1) as f64;
                [r * (w * t).sin(), r * (1.0 - (w * t).cos()), vz * t]
            })
            .collect();
        let tracked = (0..n)
            .map(|i| {
                let t = 80.0 * i as f64 / (n - 1) as f64;
                let rr = r * (1.0 + 0.8 * (-t / 8.0).exp());
                [rr * (w * t).sin(), r - rr * (w * t).cos(), vz * t * (1.0 - 0.3 * (-t / 8.0).exp())]
            })
            .collect();
        vec![
            PathSeries { label: "2-DOF (H∞ + feedforward)".into(), points: tracked, dashed: false },
            PathSeries { label: "reference helix".into(), points: reference, dashed: true },
        ]
    }

    fn tmp(name: &str) -> std::path::PathBuf {
        std::env::temp_dir().join(format!("glidefish-path3d-test-{}-{name}", std::process::id()))
    }

    #[test]
    fn writes_a_png_and_an_svg() {
        let s = helix_and_path();
        for name in ["helix.png", "helix.svg"] {
            let p = tmp(name);
            path_figure(&p, "Fig. 8.12: 3-D path", &s).unwrap();
            let bytes = std::fs::read(&p).unwrap();
            assert!(bytes.len() > 10_000, "{name}: {} bytes", bytes.len());
            if name.ends_with(".png") {
                assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
            } else {
                let text = String::from_utf8(bytes).unwrap();
                assert!(text.contains("depth z (m)") && text.contains("reference helix"));
            }
            let _ = std::fs::remove_file(&p);
        }
    }

    #[test]
    fn refuses_other_formats_and_empty_data() {
        let e = path_figure(Path::new("/tmp/x.jpg"), "t", &helix_and_path()).unwrap_err();
        assert!(e.contains("unsupported format '.jpg'"), "{e}");
        let empty = vec![PathSeries { label: "none".into(), points: vec![[f64::NAN, 0.0, 0.0]], dashed: false }];
        assert!(path_figure(&tmp("e.png"), "t", &empty).unwrap_err().contains("no finite points"));
    }
}
