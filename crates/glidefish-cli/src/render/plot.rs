//! Trajectory figures: a 3-D view of the path next to a grid of time histories.
//!
//! One call, [`trajectory_figure`], writes one file; the format follows the extension
//! (`.svg` or `.png`). Text uses the DejaVu Sans font embedded in the binary, so a figure
//! renders the same on a machine without any system fonts.

use std::ops::Range;
use std::path::Path;
use std::sync::OnceLock;

use glidefish::dynamics;
use glidefish::sim::Trajectory;
use plotters::coord::ranged1d::BoldPoints;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle};

/// Figure size in pixels (also the SVG viewport).
const WIDTH: u32 = 1600;
const HEIGHT: u32 = 1000;
/// Height of the title strip.
const TITLE_H: u32 = 48;
/// Width of the 3-D view on the left.
const LEFT_W: u32 = 610;
/// Font family name the embedded font is registered under.
pub(crate) const FONT: &str = "sans-serif";
/// Longest series drawn; longer trajectories are thinned evenly (first and last kept).
const MAX_POINTS: usize = 4000;

/// Accepted file extensions.
const FORMATS: &str = ".svg, .png";

// Colour-blind-safe palette (Okabe–Ito).
const C_BLUE: RGBColor = RGBColor(0, 114, 178);
const C_ORANGE: RGBColor = RGBColor(230, 159, 0);
const C_GREEN: RGBColor = RGBColor(0, 158, 115);
const C_VERMILION: RGBColor = RGBColor(213, 94, 0);
const C_PURPLE: RGBColor = RGBColor(204, 121, 167);
const C_GREY: RGBColor = RGBColor(150, 150, 150);
pub(crate) const C_TEXT: RGBColor = RGBColor(30, 30, 30);

/// Render `traj` as a figure titled `title` into `path` (`.svg` or `.png`).
///
/// Left: the 3-D path (x, y, depth z in m; depth increases downward), start and end marked,
/// with its ground track on the floor of the box. Right: time histories on a shared time
/// axis — depth, speed, Euler angles (ψ unwrapped), angle of attack and sideslip, body
/// rates, and the acting controls (m0 in g, δ in deg, r_p1 in cm on a second axis).
pub fn trajectory_figure(traj: &Trajectory, title: &str, path: &Path) -> Result<(), String> {
    let format = Format::from_path(path)?;
    if traj.samples.is_empty() {
        return Err(format!("cannot plot {}: the trajectory has no samples", path.display()));
    }
    ensure_font()?;
    let data = Data::from_trajectory(traj);
    super::render_atomic(path, |tmp| render(&data, title, tmp, format))
}

fn render(data: &Data, title: &str, file: &Path, format: Format) -> Result<(), String> {
    match format {
        Format::Svg => {
            let root = SVGBackend::new(file, (WIDTH, HEIGHT)).into_drawing_area();
            draw_figure(&root, data, title, Pen::Vector)?;
            root.present().map_err(|e| e.to_string())
        }
        Format::Png => {
            let root = BitMapBackend::new(file, (WIDTH, HEIGHT)).into_drawing_area();
            draw_figure(&root, data, title, Pen::Raster)?;
            root.present().map_err(|e| e.to_string())
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Svg,
    Png,
}

impl Format {
    fn from_path(path: &Path) -> Result<Self, String> {
        let ext = path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase());
        match ext.as_deref() {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            Some(other) => Err(format!(
                "cannot write figure {}: unsupported format '.{other}' (accepted: {FORMATS})",
                path.display()
            )),
            None => Err(format!(
                "cannot write figure {}: no file extension to choose the format from (accepted: {FORMATS})",
                path.display()
            )),
        }
    }
}

/// Register the embedded DejaVu Sans under [`FONT`] (once per process).
pub(crate) fn ensure_font() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            register_font(FONT, FontStyle::Normal, include_bytes!("../../assets/DejaVuSans.ttf"))
                .map_err(|_| "the embedded font DejaVuSans.ttf could not be loaded".to_string())
        })
        .clone()
}

/// The plotted quantities, in display units, one vector per series.
struct Data {
    t: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    phi: Vec<f64>,
    theta: Vec<f64>,
    psi: Vec<f64>,
    speed: Vec<f64>,
    alpha: Vec<f64>,
    beta: Vec<f64>,
    w: [Vec<f64>; 3],
    m0_g: Vec<f64>,
    rp1_cm: Vec<f64>,
    tail_deg: Vec<f64>,
}

impl Data {
    fn from_trajectory(traj: &Trajectory) -> Self {
        let n = traj.samples.len();
        let picks: Vec<usize> = if n <= MAX_POINTS {
            (0..n).collect()
        } else {
            // evenly spaced indices, first and last included
            let mut v: Vec<usize> = (0..MAX_POINTS).map(|k| k * (n - 1) / (MAX_POINTS - 1)).collect();
            v.dedup();
            v
        };
        let deg = 180.0 / std::f64::consts::PI;
        let mut d = Data {
            t: Vec::with_capacity(picks.len()),
            x: Vec::with_capacity(picks.len()),
            y: Vec::with_capacity(picks.len()),
            z: Vec::with_capacity(picks.len()),
            phi: Vec::with_capacity(picks.len()),
            theta: Vec::with_capacity(picks.len()),
            psi: Vec::with_capacity(picks.len()),
            speed: Vec::with_capacity(picks.len()),
            alpha: Vec::with_capacity(picks.len()),
            beta: Vec::with_capacity(picks.len()),
            w: [Vec::with_capacity(picks.len()), Vec::with_capacity(picks.len()), Vec::with_capacity(picks.len())],
            m0_g: Vec::with_capacity(picks.len()),
            rp1_cm: Vec::with_capacity(picks.len()),
            tail_deg: Vec::with_capacity(picks.len()),
        };
        // ψ is unwrapped over *all* samples so that thinning cannot hide a wrap.
        let mut psi_unwrapped = Vec::with_capacity(n);
        let mut prev: Option<(f64, f64)> = None; // (raw, unwrapped)
        for s in &traj.samples {
            let raw = dynamics::derived(&s.state).psi;
            let u = match prev {
                None => raw,
                Some((p_raw, p_u)) => p_u + wrap_pi(raw - p_raw),
            };
            prev = Some((raw, u));
            psi_unwrapped.push(u);
        }
        for &i in &picks {
            let s = &traj.samples[i];
            let x = &s.state;
            let dv = dynamics::derived(x);
            d.t.push(s.t);
            d.x.push(x[0]);
            d.y.push(x[1]);
            d.z.push(x[2]);
            d.phi.push(dv.phi * deg);
            d.theta.push(dv.theta * deg);
            d.psi.push(psi_unwrapped[i] * deg);
            d.speed.push(dv.speed);
            d.alpha.push(dv.alpha * deg);
            d.beta.push(dv.beta * deg);
            for k in 0..3 {
                d.w[k].push(x[10 + k]);
            }
            d.m0_g.push(s.controls.m0 * 1e3);
            d.rp1_cm.push(s.controls.r_p1 * 1e2);
            d.tail_deg.push(s.controls.tail * deg);
        }
        d
    }
}

/// An angle wrapped into (−π, π].
fn wrap_pi(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let r = a - two_pi * (a / two_pi).round();
    if r <= -std::f64::consts::PI {
        r + two_pi
    } else {
        r
    }
}

/// The points of a polyline worth drawing at pixel resolution. Drawing every sample of a
/// dense series puts consecutive points on the same or neighbouring pixels, and plotters'
/// thick-line joins then sprout little spikes. So: drop points closer than `min_px` to
/// the previously kept one, then drop the points that deviate less than `tol_px` from the
/// chord of their neighbours (Douglas–Peucker). First and last points are always kept.
pub(crate) fn thin_px<P: Copy>(pts: &[P], px: impl Fn(&P) -> (i32, i32), min_px: f64, tol_px: f64) -> Vec<P> {
    if pts.len() <= 2 {
        return pts.to_vec();
    }
    let pixel = |p: &P| {
        let (x, y) = px(p);
        (x as f64, y as f64)
    };
    // 1. spacing
    let mut kept: Vec<(P, (f64, f64))> = vec![(pts[0], pixel(&pts[0]))];
    for p in &pts[1..pts.len() - 1] {
        let q = pixel(p);
        let l = kept[kept.len() - 1].1;
        if (q.0 - l.0).hypot(q.1 - l.1) >= min_px {
            kept.push((*p, q));
        }
    }
    let end = pts[pts.len() - 1];
    let qe = pixel(&end);
    let l = kept[kept.len() - 1].1;
    if kept.len() > 1 && (qe.0 - l.0).hypot(qe.1 - l.1) < min_px {
        kept.pop();
    }
    kept.push((end, qe));
    // 2. Douglas–Peucker (iterative)
    let n = kept.len();
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let mut stack = vec![(0usize, n - 1)];
    while let Some((i, j)) = stack.pop() {
        if j <= i + 1 {
            continue;
        }
        let (a, b) = (kept[i].1, kept[j].1);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = dx.hypot(dy);
        let (mut worst, mut k_worst) = (-1.0, i);
        for (k, item) in kept.iter().enumerate().take(j).skip(i + 1) {
            let q = item.1;
            let d = if len > 0.0 {
                ((q.0 - a.0) * dy - (q.1 - a.1) * dx).abs() / len
            } else {
                (q.0 - a.0).hypot(q.1 - a.1)
            };
            if d > worst {
                worst = d;
                k_worst = k;
            }
        }
        if worst > tol_px {
            keep[k_worst] = true;
            stack.push((i, k_worst));
            stack.push((k_worst, j));
        }
    }
    kept.into_iter().zip(keep).filter(|(_, k)| *k).map(|((p, _), _)| p).collect()
}

/// A backend pixel position.
pub(crate) type Px = (i32, i32);

/// Minimum pixel spacing of drawn polyline points, and the largest deviation (px) a
/// dropped point may have from the drawn line.
pub(crate) const MIN_PX: f64 = 2.0;
pub(crate) const TOL_PX: f64 = 0.6;

/// The finite extent of some series, or `None`.
fn extent<'a>(series: impl IntoIterator<Item = &'a [f64]>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in series {
        for &v in s {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// An axis range around `[lo, hi]`: 5 % padding, and a non-zero width for constant data.
pub(crate) fn padded(ext: Option<(f64, f64)>) -> Range<f64> {
    let Some((lo, hi)) = ext else { return -1.0..1.0 };
    let span = hi - lo;
    if !(span.is_finite() && lo.abs() < 1e15 && hi.abs() < 1e15) {
        // absurd magnitudes: nothing sensible to show, but never hang the tick search
        return -1.0..1.0;
    }
    let mid = 0.5 * (lo + hi);
    if span <= 1e-9 * mid.abs().max(1e-3) {
        let half = if mid.abs() > 1e-12 { 0.1 * mid.abs() } else { 1.0 };
        return (mid - half)..(mid + half);
    }
    (lo - 0.05 * span)..(hi + 0.05 * span)
}

/// The time axis: the sampled span, or one second for a single sample.
fn time_range(t: &[f64]) -> Range<f64> {
    match extent([t]) {
        Some((a, b)) if b > a => a..b,
        Some((a, _)) => a..(a + 1.0),
        None => 0.0..1.0,
    }
}

/// Decimals for the tick labels of an axis over `range` with at most `n` labels: as many
/// as the ticks plotters will place there need (the same key-point computation), so all
/// labels of one axis share one format.
pub(crate) fn axis_decimals(range: &Range<f64>, n: usize) -> usize {
    let span = (range.end - range.start).abs();
    if !(span > 0.0 && span.is_finite()) {
        return 2;
    }
    let ticks = RangedCoordf64::from(range.clone()).key_points(BoldPoints(n));
    let tol = 1e-6 * span;
    ticks
        .iter()
        .map(|&v| (0..=9usize).find(|&d| (v - round_to(v, d)).abs() <= tol).unwrap_or(9))
        .max()
        .unwrap_or(0)
}

fn round_to(v: f64, decimals: usize) -> f64 {
    let k = 10f64.powi(decimals as i32);
    (v * k).round() / k
}

/// A tick label with a fixed number of decimals, a true minus sign, and no "−0".
pub(crate) fn tick_label(v: f64, decimals: usize) -> String {
    let s = format!("{:.*}", decimals, v);
    let is_zero = s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.');
    if is_zero {
        format!("{:.*}", decimals, 0.0)
    } else if let Some(rest) = s.strip_prefix('-') {
        format!("\u{2212}{rest}")
    } else {
        s
    }
}

pub(crate) fn draw_err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> String {
    e.to_string()
}

pub(crate) fn text_style(size: u32, color: RGBColor) -> TextStyle<'static> {
    let mut style = TextStyle::from((FONT, size).into_font());
    style.color = color.to_backend_color();
    style
}

fn draw_figure<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &Data, title: &str, pen: Pen) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let (head, body) = root.split_vertically(TITLE_H);
    head.draw(&Text::new(
        title.to_string(),
        (WIDTH as i32 / 2, TITLE_H as i32 / 2 + 2),
        text_style(24, C_TEXT).pos(Pos::new(HPos::Center, VPos::Center)),
    ))
    .map_err(draw_err)?;
    let (left, right) = body.split_horizontally(LEFT_W);
    draw_3d(root, &left, d, pen)?;
    draw_time_panels(root, &right.margin(0, 8, 4, 12), d, pen)
}

/// How series lines are stroked.
///
/// plotters fills a polygon for a raster line wider than one pixel, and its edges come
/// out notched on slanted lines; its one-pixel lines are anti-aliased and clean. So on a
/// bitmap a thick line is drawn as one-pixel lines side by side; SVG gets real strokes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Pen {
    Vector,
    Raster,
}

impl Pen {
    /// Stroke the polyline `px` (backend pixels; `root` must be the whole figure).
    pub(crate) fn stroke<DB: DrawingBackend>(self, root: &DrawingArea<DB, Shift>, px: &[(i32, i32)], color: RGBColor, width: u32, dashed: bool) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        if px.len() < 2 {
            return Ok(());
        }
        let passes: Vec<((i32, i32), u32)> = match (self, width) {
            (Pen::Vector, w) => vec![((0, 0), w)],
            (Pen::Raster, 0 | 1) => vec![((0, 0), 1)],
            (Pen::Raster, _) => vec![((0, 0), 1), ((1, 0), 1), ((0, 1), 1)],
        };
        for ((ox, oy), w) in passes {
            let pts: Vec<(i32, i32)> = px.iter().map(|&(x, y)| (x + ox, y + oy)).collect();
            let style = color.stroke_width(w);
            if dashed {
                root.draw(&plotters::element::DashedPathElement::new(pts, 9, 5, style)).map_err(draw_err)?;
            } else {
                root.draw(&PathElement::new(pts, style)).map_err(draw_err)?;
            }
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------
// 3-D view

fn draw_3d<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, area: &DrawingArea<DB, Shift>, d: &Data, pen: Pen) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    // Legend strip on top, the box below.
    let (legend_area, plot_area) = area.split_vertically(58);
    legend_area
        .draw(&Text::new("(a)", (14, 8), text_style(16, C_TEXT)))
        .map_err(draw_err)?;
    let entries = [
        LegendEntry::line("path", C_BLUE),
        LegendEntry::line("ground track (floor projection)", C_GREY),
        LegendEntry::marker("start", C_GREEN, Marker::Circle),
        LegendEntry::marker("end", C_VERMILION, Marker::Triangle),
    ];
    draw_legend_row(&legend_area, (52, 8), &entries[..2])?;
    draw_legend_row(&legend_area, (52, 30), &entries[2..])?;

    // Equal scale on x and y; depth with its own scale.
    let hx = padded(extent([&d.x[..]]));
    let hy = padded(extent([&d.y[..]]));
    let half = 0.5 * (hx.end - hx.start).max(hy.end - hy.start);
    let (cx, cy) = (0.5 * (hx.start + hx.end), 0.5 * (hy.start + hy.end));
    let xr = (cx - half)..(cx + half);
    let yr = (cy - half)..(cy + half);
    let zr = padded(extent([&d.z[..]]));
    // Plotted vertical coordinate is −z, so depth increases downward.
    let vr = (-zr.end)..(-zr.start);

    let mut chart = ChartBuilder::on(&plot_area)
        .build_cartesian_3d(xr.clone(), vr.clone(), yr.clone())
        .map_err(draw_err)?;

    // Box proportions: true vertical/horizontal aspect, kept within [0.7, 1.5]; then
    // scaled so that the projected box leaves room for tick labels and axis titles.
    let aspect = ((zr.end - zr.start) / (2.0 * half)).clamp(0.7, 1.5);
    let projection = |mut pb: plotters::coord::ranged3d::ProjectionMatrixBuilder| {
        pb.yaw = 0.65;
        pb.pitch = 0.35;
        pb.scale = 1.0;
        pb.into_matrix()
    };
    let (pw, ph) = plot_area.dim_in_pixel();
    let (avail_w, avail_h) = ((pw as f64 - 2.0 * 85.0).max(50.0), (ph as f64 - 2.0 * 60.0).max(50.0));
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
        let fit = (avail_w / (x1 - x0).max(1) as f64).min(avail_h / (y1 - y0).max(1) as f64);
        side *= fit;
    }

    const N_H: usize = 6;
    const N_V: usize = 7;
    let (dx, dv, dy) = (axis_decimals(&xr, N_H), axis_decimals(&vr, N_V), axis_decimals(&yr, N_H));
    let fx = move |v: &f64| tick_label(*v, dx);
    let fv = move |v: &f64| tick_label(-*v, dv);
    let fy = move |v: &f64| tick_label(*v, dy);
    chart
        .configure_axes()
        .label_style(text_style(12, C_TEXT))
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

    let floor = vr.start;
    let pts: Vec<(f64, f64, f64)> = (0..d.t.len()).map(|i| (d.x[i], -d.z[i], d.y[i])).collect();
    let coord = chart.as_coord_spec().clone();
    let ground: Vec<(f64, f64, f64)> = pts.iter().map(|p| (p.0, floor, p.2)).collect();
    let ground = thin_px(&ground, |q| coord.translate(q), MIN_PX, TOL_PX);
    let path = thin_px(&pts, |q| coord.translate(q), MIN_PX, TOL_PX);
    let to_px = |v: Vec<(f64, f64, f64)>| -> Vec<(i32, i32)> { v.iter().map(|q| coord.translate(q)).collect() };
    pen.stroke(root, &to_px(ground), C_GREY, 1, false)?;
    pen.stroke(root, &to_px(path), C_BLUE, 2, false)?;
    // Drop lines from start and end to the floor help read the depth.
    for p in [pts[0], pts[pts.len() - 1]] {
        chart
            .draw_series(LineSeries::new([p, (p.0, floor, p.2)], C_GREY.mix(0.8).stroke_width(1)))
            .map_err(draw_err)?;
    }
    let start = pts[0];
    let end = pts[pts.len() - 1];
    chart
        .draw_series(std::iter::once(Circle::new(start, 6, C_GREEN.filled())))
        .map_err(draw_err)?;
    chart
        .draw_series(std::iter::once(TriangleMarker::new(end, 8, C_VERMILION.filled())))
        .map_err(draw_err)?;

    // Axis titles. plotters draws no 3-D axis descriptions, so place them next to the tick
    // labels: at the middle of the edge that carries them, pushed outward.
    let coord = chart.as_coord_spec();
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
        let off = 44.0;
        let pos = ((mid.0 + nrm.0 * off) as i32, (mid.1 + nrm.1 * off) as i32);
        let vertical = dir.1.abs() > 2.0 * dir.0.abs();
        let style = text_style(14, C_TEXT).pos(Pos::new(HPos::Center, VPos::Center));
        let style = if vertical { style.transform(FontTransform::Rotate270) } else { style };
        root.draw(&Text::new(text.to_string(), pos, style)).map_err(draw_err)?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Time histories

/// One plotted series of a panel.
struct Line<'a> {
    label: String,
    color: RGBColor,
    data: &'a [f64],
    /// Drawn against the panel's right-hand axis.
    secondary: bool,
}

impl<'a> Line<'a> {
    fn left(label: &str, color: RGBColor, data: &'a [f64]) -> Self {
        Line { label: label.to_string(), color, data, secondary: false }
    }
    fn right(label: &str, color: RGBColor, data: &'a [f64]) -> Self {
        Line { label: label.to_string(), color, data, secondary: true }
    }
}

/// One time-history panel.
struct Panel<'a> {
    tag: &'static str,
    y_desc: String,
    /// Right-hand axis description (only if some line is secondary).
    y2_desc: Option<String>,
    /// Plot the negated values with negated tick labels: the axis grows downward.
    downward: bool,
    lines: Vec<Line<'a>>,
}

fn draw_time_panels<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, area: &DrawingArea<DB, Shift>, d: &Data, pen: Pen) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let panels = [
        Panel { tag: "(b)", y_desc: "depth z (m)".into(), y2_desc: None, downward: true, lines: vec![Line::left("depth z (m)", C_BLUE, &d.z)] },
        Panel { tag: "(c)", y_desc: "speed V (m/s)".into(), y2_desc: None, downward: false, lines: vec![Line::left("speed V (m/s)", C_BLUE, &d.speed)] },
        Panel {
            tag: "(d)",
            y_desc: "φ, θ (deg)".into(),
            y2_desc: Some("ψ (deg)".into()),
            downward: false,
            lines: vec![
                Line::left("roll φ (deg)", C_BLUE, &d.phi),
                Line::left("pitch θ (deg)", C_VERMILION, &d.theta),
                Line::right("yaw ψ, unwrapped (deg, right)", C_GREEN, &d.psi),
            ],
        },
        Panel {
            tag: "(e)",
            y_desc: "angle (deg)".into(),
            y2_desc: None,
            downward: false,
            lines: vec![
                Line::left("angle of attack α (deg)", C_BLUE, &d.alpha),
                Line::left("sideslip β (deg)", C_VERMILION, &d.beta),
            ],
        },
        Panel {
            tag: "(f)",
            y_desc: "body rate (rad/s)".into(),
            y2_desc: None,
            downward: false,
            lines: vec![
                Line::left("ω₁ (rad/s)", C_BLUE, &d.w[0]),
                Line::left("ω₂ (rad/s)", C_VERMILION, &d.w[1]),
                Line::left("ω₃ (rad/s)", C_GREEN, &d.w[2]),
            ],
        },
        Panel {
            tag: "(g)",
            y_desc: "m₀ (g), δ (deg)".into(),
            y2_desc: Some("r_p1 (cm)".into()),
            downward: false,
            lines: vec![
                Line::left("m₀ (g)", C_BLUE, &d.m0_g),
                Line::left("tail δ (deg)", C_ORANGE, &d.tail_deg),
                Line::right("r_p1 (cm, right)", C_PURPLE, &d.rp1_cm),
            ],
        },
    ];

    let (w, h) = area.dim_in_pixel();
    let x_axis_h: u32 = 46;
    let row_h = (h.saturating_sub(x_axis_h) / 3).max(1) as i32;
    let cells = area.split_by_breakpoints([(w / 2) as i32], [row_h, 2 * row_h]);
    let t_range = time_range(&d.t);
    for (k, (cell, panel)) in cells.iter().zip(panels.iter()).enumerate() {
        let bottom = k >= 4;
        // a gutter between the columns keeps a right-hand axis title off its neighbour
        let cell = if k % 2 == 0 { cell.margin(0, 0, 0, 14) } else { cell.margin(0, 0, 14, 0) };
        draw_panel(root, &cell, &d.t, t_range.clone(), panel, bottom, pen)?;
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Shift>,
    t: &[f64],
    t_range: Range<f64>,
    p: &Panel<'_>,
    bottom: bool,
    pen: Pen,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    const Y_AREA: u32 = 66;
    const X_LABELS: usize = 8;
    const Y_LABELS: usize = 6;
    const Y2_AREA: u32 = 62;
    let (head, body) = area.split_vertically(40);
    head.draw(&Text::new(p.tag, (Y_AREA as i32 - 40, 14), text_style(16, C_TEXT))).map_err(draw_err)?;
    let entries: Vec<LegendEntry> = p
        .lines
        .iter()
        .map(|l| if l.secondary { LegendEntry::marker(&l.label, l.color, Marker::Dashed) } else { LegendEntry::line(&l.label, l.color) })
        .collect();
    if p.lines.len() > 1 {
        draw_legend_wrapped(&head, (Y_AREA as i32, 4), area.dim_in_pixel().0 as i32 - 20, &entries)?;
    }

    let sign = if p.downward { -1.0 } else { 1.0 };
    let primary: Vec<&[f64]> = p.lines.iter().filter(|l| !l.secondary).map(|l| l.data).collect();
    let secondary: Vec<&[f64]> = p.lines.iter().filter(|l| l.secondary).map(|l| l.data).collect();
    let yr = {
        let r = padded(extent(primary.iter().copied()));
        if p.downward {
            (-r.end)..(-r.start)
        } else {
            r
        }
    };
    let y2r = padded(extent(secondary.iter().copied()));
    let (dt, dy, dy2) = (axis_decimals(&t_range, X_LABELS), axis_decimals(&yr, Y_LABELS), axis_decimals(&y2r, Y_LABELS));

    let mut chart = ChartBuilder::on(&body)
        .margin_top(2)
        .margin_bottom(if bottom { 0 } else { 6 })
        .margin_right(4)
        .x_label_area_size(if bottom { 46 } else { 0 })
        .y_label_area_size(Y_AREA)
        .right_y_label_area_size(Y2_AREA)
        .build_cartesian_2d(t_range.clone(), yr.clone())
        .map_err(draw_err)?
        .set_secondary_coord(t_range.clone(), y2r.clone());

    let fx = move |v: &f64| tick_label(*v, dt);
    let fy = move |v: &f64| tick_label(sign * *v, dy);
    let fy2 = move |v: &f64| tick_label(*v, dy2);
    let no_label = |_: &f64| String::new();
    {
        let mut mesh = chart.configure_mesh();
        mesh.x_labels(X_LABELS)
            .y_labels(Y_LABELS)
            .light_line_style(BLACK.mix(0.04))
            .bold_line_style(BLACK.mix(0.12))
            .axis_style(BLACK.mix(0.7))
            .label_style(text_style(12, C_TEXT))
            .axis_desc_style(text_style(14, C_TEXT))
            .y_desc(p.y_desc.clone())
            .y_label_formatter(&fy);
        if bottom {
            mesh.x_desc("time t (s)").x_label_formatter(&fx);
        } else {
            mesh.x_label_formatter(&no_label);
        }
        mesh.draw().map_err(draw_err)?;
    }
    if let Some(desc) = &p.y2_desc {
        chart
            .configure_secondary_axes()
            .y_labels(Y_LABELS)
            .axis_style(BLACK.mix(0.7))
            .label_style(text_style(12, C_TEXT))
            .y_label_formatter(&fy2)
            .draw()
            .map_err(draw_err)?;
        // plotters centres a right-hand description on the area's outer edge (half of it
        // spills into the neighbour); place it inside, reading upward like the left one.
        let (bx, by) = body.get_pixel_range();
        let (_, py) = chart.plotting_area().get_pixel_range();
        let pos = (bx.end - bx.start - 4 - 2, (py.start + py.end) / 2 - by.start);
        body.draw(&Text::new(
            desc.clone(),
            pos,
            text_style(14, C_TEXT).pos(Pos::new(HPos::Center, VPos::Bottom)).transform(FontTransform::Rotate270),
        ))
        .map_err(draw_err)?;
    }

    for l in &p.lines {
        // secondary-axis series are dashed: the reader's cue for "read this on the right"
        let (px, single): (Vec<Px>, Option<Px>) = if l.secondary {
            let all: Vec<(f64, f64)> = t.iter().zip(l.data).map(|(&ti, &v)| (ti, v)).collect();
            let coord = chart.secondary_plotting_area().as_coord_spec();
            let px: Vec<_> = thin_px(&all, |q| coord.translate(q), MIN_PX, TOL_PX).iter().map(|q| coord.translate(q)).collect();
            (px, all.first().filter(|_| all.len() == 1).map(|q| coord.translate(q)))
        } else {
            let all: Vec<(f64, f64)> = t.iter().zip(l.data).map(|(&ti, &v)| (ti, sign * v)).collect();
            let coord = chart.plotting_area().as_coord_spec();
            let px: Vec<_> = thin_px(&all, |q| coord.translate(q), MIN_PX, TOL_PX).iter().map(|q| coord.translate(q)).collect();
            (px, all.first().filter(|_| all.len() == 1).map(|q| coord.translate(q)))
        };
        pen.stroke(root, &px, l.color, 2, l.secondary)?;
        if let Some(q) = single {
            root.draw(&Circle::new(q, 3, l.color.filled())).map_err(draw_err)?;
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Legends (drawn outside the data area so they never hide a curve)

#[derive(Clone, Copy)]
enum Marker {
    Line,
    Dashed,
    Circle,
    Triangle,
}

struct LegendEntry {
    label: String,
    color: RGBColor,
    marker: Marker,
}

impl LegendEntry {
    fn line(label: &str, color: RGBColor) -> Self {
        LegendEntry { label: label.to_string(), color, marker: Marker::Line }
    }
    fn marker(label: &str, color: RGBColor, marker: Marker) -> Self {
        LegendEntry { label: label.to_string(), color, marker }
    }
}

const LEGEND_FONT: u32 = 13;
const LEGEND_KEY_W: i32 = 22;
const LEGEND_GAP: i32 = 18;
const LEGEND_LINE_H: i32 = 18;

fn legend_entry_width(e: &LegendEntry) -> i32 {
    let style = text_style(LEGEND_FONT, C_TEXT);
    let w = style.font.box_size(&e.label).map(|(w, _)| w as i32).unwrap_or(7 * e.label.chars().count() as i32);
    LEGEND_KEY_W + 6 + w
}

fn draw_legend_entry<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, (x, y): (i32, i32), e: &LegendEntry) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let cy = y + LEGEND_LINE_H / 2;
    match e.marker {
        Marker::Line => area
            .draw(&PathElement::new(vec![(x, cy), (x + LEGEND_KEY_W, cy)], e.color.stroke_width(3)))
            .map_err(draw_err)?,
        Marker::Dashed => {
            for (a, b) in [(0, 8), (13, LEGEND_KEY_W)] {
                area.draw(&PathElement::new(vec![(x + a, cy), (x + b, cy)], e.color.stroke_width(3))).map_err(draw_err)?;
            }
        }
        Marker::Circle => area.draw(&Circle::new((x + LEGEND_KEY_W / 2, cy), 6, e.color.filled())).map_err(draw_err)?,
        Marker::Triangle => area
            .draw(&TriangleMarker::new((x + LEGEND_KEY_W / 2, cy), 8, e.color.filled()))
            .map_err(draw_err)?,
    }
    area.draw(&Text::new(
        e.label.clone(),
        (x + LEGEND_KEY_W + 6, cy),
        text_style(LEGEND_FONT, C_TEXT).pos(Pos::new(HPos::Left, VPos::Center)),
    ))
    .map_err(draw_err)
}

fn draw_legend_row<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, (x0, y0): (i32, i32), entries: &[LegendEntry]) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let mut x = x0;
    for e in entries {
        draw_legend_entry(area, (x, y0), e)?;
        x += legend_entry_width(e) + LEGEND_GAP;
    }
    Ok(())
}

/// Entries left to right, wrapping to a new row before `x_max`.
fn draw_legend_wrapped<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x0, y0): (i32, i32),
    x_max: i32,
    entries: &[LegendEntry],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (mut x, mut y) = (x0, y0);
    for e in entries {
        let w = legend_entry_width(e);
        if x > x0 && x + w > x_max {
            x = x0;
            y += LEGEND_LINE_H;
        }
        draw_legend_entry(area, (x, y), e)?;
        x += w + LEGEND_GAP;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glidefish::dynamics::{state_from_euler, Controls};
    use glidefish::sim::dopri::DopriStats;
    use glidefish::sim::{Sample, StopReason};

    /// A descending helix: turning at 0.1 rad/s for 80 s (ψ passes ±180°), sinking
    /// 0.03 m/s, with slowly varying controls.
    fn helix(n: usize) -> Trajectory {
        let d = std::f64::consts::PI / 180.0;
        let samples = (0..n)
            .map(|i| {
                let t = if n > 1 { 80.0 * i as f64 / (n - 1) as f64 } else { 0.0 };
                let psi = wrap_pi(0.1 * t);
                let r = 2.0;
                let pos = [r * (0.1 * t).sin(), r * (1.0 - (0.1 * t).cos()), 0.03 * t];
                let phi = -10.0 * d + 2.0 * d * (0.2 * t).sin();
                let theta = -20.0 * d;
                let state = state_from_euler(pos, phi, theta, psi, [0.3, 0.01, 0.02], [0.01, 0.02, 0.1]);
                let controls = Controls { m0: 0.03 + 0.005 * (0.05 * t).sin(), r_p1: 0.005, tail: 30.0 * d };
                Sample { t, state, controls, commanded: controls }
            })
            .collect();
        Trajectory { samples, stop: StopReason::Duration, stats: DopriStats::default() }
    }

    fn tmp(name: &str) -> std::path::PathBuf {
        std::env::temp_dir().join(format!("glidefish-plot-test-{}-{name}", std::process::id()))
    }

    #[test]
    fn renders_svg_with_labels() {
        let p = tmp("helix.svg");
        trajectory_figure(&helix(400), "Test helix", &p).expect("svg renders");
        let text = std::fs::read_to_string(&p).expect("svg readable");
        assert!(text.len() > 10_000, "svg too small: {} bytes", text.len());
        assert!(text.starts_with("<svg") || text.contains("<svg"));
        for label in ["depth z (m)", "time t (s)", "speed V (m/s)", "Test helix", "x (m)", "r_p1 (cm"] {
            assert!(text.contains(label), "svg lacks {label:?}");
        }
        let _ = std::fs::remove_file(&p);
    }

    #[test]
    fn renders_png() {
        let p = tmp("helix.png");
        trajectory_figure(&helix(400), "Test helix", &p).expect("png renders");
        let bytes = std::fs::read(&p).expect("png readable");
        assert!(bytes.len() > 20_000, "png too small: {} bytes", bytes.len());
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        // 1600 × 1000 (IHDR width and height, big-endian)
        assert_eq!(&bytes[16..24], &[0, 0, 0x06, 0x40, 0, 0, 0x03, 0xe8]);
        let _ = std::fs::remove_file(&p);
        // no temporary sibling left behind
        let leftovers: Vec<_> = std::fs::read_dir(std::env::temp_dir())
            .expect("temp dir readable")
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().starts_with(&format!(".glidefish-plot-test-{}-helix.png.tmp", std::process::id())))
            .collect();
        assert!(leftovers.is_empty(), "{leftovers:?}");
    }

    #[test]
    fn extension_is_case_insensitive() {
        let p = tmp("upper.PNG");
        trajectory_figure(&helix(50), "upper", &p).expect("png renders");
        assert!(p.exists());
        let _ = std::fs::remove_file(&p);
    }

    #[test]
    fn degenerate_trajectories_render() {
        // one sample: every series constant, time span zero
        let p = tmp("single.svg");
        trajectory_figure(&helix(1), "", &p).expect("single sample renders, empty title");
        assert!(std::fs::metadata(&p).map(|m| m.len() > 1000).unwrap_or(false));
        let _ = std::fs::remove_file(&p);

        // two identical states: constant series over a real time span
        let mut traj = helix(1);
        let mut s = traj.samples[0];
        s.t = 10.0;
        traj.samples.push(s);
        let p = tmp("constant.png");
        trajectory_figure(&traj, "constant", &p).expect("constant renders");
        assert!(std::fs::metadata(&p).map(|m| m.len() > 1000).unwrap_or(false));
        let _ = std::fs::remove_file(&p);
    }

    #[test]
    fn long_trajectories_are_thinned() {
        let traj = helix(3 * MAX_POINTS + 7);
        let d = Data::from_trajectory(&traj);
        assert!(d.t.len() <= MAX_POINTS);
        assert_eq!(d.t[0], traj.samples[0].t);
        assert_eq!(*d.t.last().unwrap(), traj.samples.last().unwrap().t);
    }

    #[test]
    fn empty_trajectory_is_an_error() {
        let traj = Trajectory { samples: vec![], stop: StopReason::Duration, stats: DopriStats::default() };
        let p = tmp("empty.svg");
        let e = trajectory_figure(&traj, "empty", &p).unwrap_err();
        assert!(e.contains("no samples"), "{e}");
        assert!(!p.exists());
    }

    #[test]
    fn unknown_extension_is_an_error() {
        let p = tmp("figure.pdf");
        let e = trajectory_figure(&helix(10), "x", &p).unwrap_err();
        assert!(e.contains(".pdf") && e.contains(".svg") && e.contains(".png"), "{e}");
        assert!(!p.exists());
        let e = trajectory_figure(&helix(10), "x", &tmp("noext")).unwrap_err();
        assert!(e.contains("extension"), "{e}");
    }

    #[test]
    fn unwritable_path_is_an_error_not_a_panic() {
        for ext in ["png", "svg"] {
            let p = std::env::temp_dir().join("glidefish-no-such-dir-xyz").join(format!("f.{ext}"));
            let e = trajectory_figure(&helix(10), "x", &p).unwrap_err();
            assert!(e.contains("f.") && e.contains("cannot write figure"), "{e}");
        }
    }

    #[test]
    fn thinning_keeps_shape_and_ends() {
        let id = |p: &(i32, i32)| *p;
        // a straight dense line collapses to its ends
        let line: Vec<(i32, i32)> = (0..500).map(|i| (i, i / 2)).collect();
        let t = thin_px(&line, id, 2.0, 0.6);
        assert_eq!(t.first(), Some(&(0, 0)));
        assert_eq!(t.last(), Some(&(499, 249)));
        assert!(t.len() < 10, "{}", t.len());
        // a corner survives (to within the 2-px spacing)
        let corner: Vec<(i32, i32)> = (0..100).map(|i| (i, 0)).chain((1..100).map(|i| (99, i))).collect();
        let t = thin_px(&corner, id, 2.0, 0.6);
        assert!(t.len() <= 4, "{t:?}");
        assert!(t.iter().any(|p| (p.0 - 99).abs() + p.1.abs() <= 2), "{t:?}");
        // tiny inputs come back unchanged
        assert_eq!(thin_px(&[(1, 1)], id, 2.0, 0.6), vec![(1, 1)]);
        assert_eq!(thin_px(&[(1, 1), (1, 1)], id, 2.0, 0.6).len(), 2);
    }

    #[test]
    fn psi_is_unwrapped() {
        let d = Data::from_trajectory(&helix(400));
        let max_jump = d.psi.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max);
        assert!(max_jump < 10.0, "ψ jumps by {max_jump}°");
        assert!(*d.psi.last().unwrap() > 400.0, "ψ should exceed 360° after 80 s at 0.1 rad/s");
    }

    #[test]
    fn tick_labels() {
        assert_eq!(tick_label(-0.0001, 1), "0.0");
        assert_eq!(tick_label(-2.0, 0), "\u{2212}2");
        assert_eq!(axis_decimals(&(0.0..40.0), 6), 0);
        assert_eq!(axis_decimals(&(-0.1..3.1), 6), 0);
        assert_eq!(axis_decimals(&(0.0..0.2), 6), 2);
        assert_eq!(axis_decimals(&(0.0..2.0), 6), 1);
        assert_eq!(axis_decimals(&(5.0..5.0), 6), 2);
        let r = padded(Some((0.0, 0.0)));
        assert!(r.end > r.start);
        let r = padded(Some((0.3, 0.3)));
        assert!(r.start < 0.3 && r.end > 0.3);
    }
}
