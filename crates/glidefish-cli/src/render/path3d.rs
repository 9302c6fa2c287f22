//! Three-dimensional paths in a box: Fig. 8.12 (the tracked path against the reference
//! helix) and the 3-D view of a trajectory (`simulate --plot`, [`super::plot`]); SVG, PNG or
//! PDF through [`super::canvas`], sized by [`super::style`].
//!
//! Each series is a labelled list of inertial positions (x, y, z) in metres with z down
//! (depth), drawn with plotters' 3-D coordinates (`build_cartesian_3d`) so that depth
//! increases downward; x and y share one scale, depth has its own. A legend names every
//! series; the start of the first series is marked.

use std::ops::Range;
use std::path::Path;

use plotters::coord::ranged3d::Cartesian3d;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::Area;
use super::plot::{axis_decimals, draw_err, padded, stroke, thin_px, tick_label};
use super::style::{SeriesColours, Style, Text as Role};

/// One path: a legend label, its points (x, y, z) in m with z the depth, and its look.
#[derive(Debug, Clone)]
pub struct PathSeries {
    pub label: String,
    pub points: Vec<[f64; 3]>,
    /// Dashed (e.g. the reference) or solid.
    pub dashed: bool,
}

fn extent<'a>(points: impl Iterator<Item = &'a [f64; 3]>, k: usize) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for p in points {
        if p.iter().all(|v| v.is_finite()) {
            lo = lo.min(p[k]);
            hi = hi.max(p[k]);
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// The box's coordinates: (x, −z, y) to drawing units.
pub type Coord3 = Cartesian3d<RangedCoordf64, RangedCoordf64, RangedCoordf64>;

/// A 3-D box drawn in `area`: its coordinates (plotted as (x, −z, y)) and the floor's −z.
pub struct Box3 {
    pub coord: Coord3,
    pub floor: f64,
}

impl Box3 {
    /// The drawing position of the inertial point `p` (x, y, z down).
    pub fn at(&self, p: [f64; 3]) -> (i32, i32) {
        self.coord.translate(&(p[0], -p[2], p[1]))
    }

    /// Stroke the finite points of `pts` onto `root`.
    pub fn stroke(&self, root: &Area, st: &Style, pts: &[[f64; 3]], colour: RGBColor, width: u32, dashed: bool) -> Result<(), String> {
        let pts: Vec<[f64; 3]> = pts.iter().copied().filter(|p| p.iter().all(|v| v.is_finite())).collect();
        let kept = thin_px(&pts, |q| self.at(*q), st.u(0.5) as f64, st.u(0.15) as f64);
        let px: Vec<(i32, i32)> = kept.iter().map(|q| self.at(*q)).collect();
        stroke(root, st, &px, colour, width, dashed)
    }
}

/// Draw the axes of a box holding every point of `points` into `area` (titles placed on
/// `root`, the whole figure): x and y on one scale, depth on its own, downward.
pub fn draw_box<'p>(root: &Area, area: &Area, st: &Style, points: impl Iterator<Item = &'p [f64; 3]> + Clone) -> Result<Box3, String> {
    let hx = padded(extent(points.clone(), 0));
    let hy = padded(extent(points.clone(), 1));
    let half = 0.5 * (hx.end - hx.start).max(hy.end - hy.start);
    let (cx, cy) = (0.5 * (hx.start + hx.end), 0.5 * (hy.start + hy.end));
    let xr = (cx - half)..(cx + half);
    let yr = (cy - half)..(cy + half);
    let zr = padded(extent(points, 2));
    // the plotted vertical is −z, so depth increases downward
    let vr: Range<f64> = (-zr.end)..(-zr.start);

    let mut chart = ChartBuilder::on(area).build_cartesian_3d(xr.clone(), vr.clone(), yr.clone()).map_err(draw_err)?;
    // box proportions: the true vertical/horizontal aspect, kept within [0.7, 1.5]
    let aspect = ((zr.end - zr.start) / (2.0 * half)).clamp(0.7, 1.5);
    let projection = |mut pb: plotters::coord::ranged3d::ProjectionMatrixBuilder| {
        pb.yaw = 0.65;
        pb.pitch = 0.35;
        pb.scale = 1.0;
        pb.into_matrix()
    };
    // fit the projected box into the area with room for the tick labels and axis titles
    let (pw, ph) = area.dim_in_pixel();
    let (avail_w, avail_h) = ((pw as f64 - 2.0 * st.u(27.0) as f64).max(50.0), (ph as f64 - 2.0 * st.u(15.0) as f64).max(50.0));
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
    const N_H: usize = 5;
    const N_V: usize = 6;
    let (dx, dv, dy) = (axis_decimals(&xr, N_H), axis_decimals(&vr, N_V), axis_decimals(&yr, N_H));
    let fx = move |v: &f64| tick_label(*v, dx);
    let fv = move |v: &f64| tick_label(-*v, dv);
    let fy = move |v: &f64| tick_label(*v, dy);
    chart
        .configure_axes()
        .label_style(st.font(Role::Tick))
        .tick_size(st.u(2.0))
        .x_labels(N_H)
        .y_labels(N_V)
        .z_labels(N_H)
        .max_light_lines(1)
        .bold_grid_style(BLACK.mix(0.12).stroke_width(st.uu(0.4)))
        .axis_panel_style(RGBColor(245, 247, 250).filled())
        .x_formatter(&fx)
        .y_formatter(&fv)
        .z_formatter(&fy)
        .draw()
        .map_err(draw_err)?;
    let coord = chart.as_coord_spec().clone();

    // axis titles with units: plotters draws no 3-D axis descriptions, so place them at the
    // middle of the edge that carries the tick labels, pushed outward past the labels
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
        let vertical = dir.1.abs() > 2.0 * dir.0.abs();
        let off = st.u(if vertical { 20.0 } else { 17.0 }) as f64;
        let pos = ((mid.0 + nrm.0 * off) as i32, (mid.1 + nrm.1 * off) as i32);
        let style = st.font(Role::Axis).pos(Pos::new(HPos::Center, VPos::Center));
        let style = if vertical { style.transform(FontTransform::Rotate270) } else { style };
        root.draw(&Text::new(text.to_string(), pos, style)).map_err(draw_err)?;
    }
    let floor = vr.start;
    Ok(Box3 { coord, floor })
}

/// Draw `series` into `path` (.svg, .png or .pdf) under `title`. Non-finite points are skipped.
pub fn path_figure(path: &Path, title: &str, series: &[PathSeries]) -> Result<(), String> {
    super::canvas::Format::of(path)?;
    if !series.iter().any(|s| s.points.iter().any(|p| p.iter().all(|v| v.is_finite()))) {
        return Err(format!("cannot plot {}: no finite points", path.display()));
    }
    let st = super::style::chosen_width().map(Style::new).unwrap_or_else(Style::single_column);
    let legend_h = st.uu(6.0 + 10.0 * (series.len() + 1) as f64);
    let title_u = st.uu(super::plot::title_strip_pt(&st, title, st.width_pt()));
    let size = (st.width_u(), st.uu(st.width_pt() * 0.9) + legend_h + title_u);
    super::canvas::write(path, size, |root| draw(root, &st, title, title_u, series, legend_h))
}

fn draw(root: &Area, st: &Style, title: &str, title_u: u32, series: &[PathSeries], legend_h: u32) -> Result<(), String> {
    let (top, rest) = root.split_vertically(title_u);
    super::plot::draw_title(&top, st, title)?;
    let (legend_area, plot_area) = rest.split_vertically(legend_h);
    let mut colours = SeriesColours::default();
    let cols: Vec<RGBColor> = series.iter().map(|s| colours.get(&s.label)).collect();
    // legend: one line per series, then the start marker
    for (i, s) in series.iter().enumerate() {
        let y = st.u(4.0 + 10.0 * i as f64);
        super::plot::legend_key(&legend_area, st, (st.u(10.0), y), cols[i], if s.dashed { super::plot::Marker::Dashed } else { super::plot::Marker::Line })?;
        legend_area.draw(&Text::new(s.label.clone(), (st.u(28.0), y + st.u(4.0)), st.font(Role::Tick).pos(Pos::new(HPos::Left, VPos::Center)))).map_err(draw_err)?;
    }
    if let Some(first) = series.first() {
        let y = st.u(4.0 + 10.0 * series.len() as f64);
        super::plot::legend_key(&legend_area, st, (st.u(10.0), y), cols[0], super::plot::Marker::Circle)?;
        legend_area.draw(&Text::new(format!("start of {}", first.label), (st.u(28.0), y + st.u(4.0)), st.font(Role::Tick).pos(Pos::new(HPos::Left, VPos::Center)))).map_err(draw_err)?;
    }
    let b = draw_box(root, &plot_area, st, series.iter().flat_map(|s| s.points.iter()))?;
    for (i, s) in series.iter().enumerate() {
        b.stroke(root, st, &s.points, cols[i], st.line(), s.dashed)?;
        if i == 0 {
            if let Some(p) = s.points.iter().find(|p| p.iter().all(|v| v.is_finite())) {
                root.draw(&Circle::new(b.at(*p), st.u(2.5), cols[0].filled())).map_err(draw_err)?;
            }
        }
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
        assert!(path_figure(&tmp("p.pdf"), "t", &helix_and_path()).is_ok());
        let _ = std::fs::remove_file(tmp("p.pdf"));
        let empty = vec![PathSeries { label: "none".into(), points: vec![[f64::NAN, 0.0, 0.0]], dashed: false }];
        assert!(path_figure(&tmp("e.png"), "t", &empty).unwrap_err().contains("no finite points"));
    }
}
