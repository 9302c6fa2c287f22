//! Bifurcation diagrams: one or more output quantities against a continuation parameter,
//! SVG, PNG or PDF ([`super::canvas`]), in the figure style of [`super::style`].
//!
//! The input is a render-level [`Diagram`], independent of the library's types: branches
//! (one palette colour each, the same in every panel) made of polyline [`Segment`]s, each
//! stable (solid) or unstable (dashed), and [`Special`] points (folds, Hopf points, branch
//! points, real eigenvalue crossings) drawn with one marker shape per kind and labelled
//! beside the marker, at the candidate position that covers the least of the curves and of
//! the other labels. Panels (one per y quantity) are stacked over the shared parameter axis;
//! the legend sits in a strip above them, so it never hides a curve. Sizes are in points
//! (drawn in quarter points): 7 in wide with several panels, 3.5 in with one, unless
//! `--figure-width` says.

use std::ops::Range;
use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::Area;
use super::plot::{axis_decimals, draw_err, draw_title, padded, stroke, thin_px, tick_label, title_strip_pt};
use super::style::{Style, Text as Role, UNITS_PER_PT};

/// A drawing position (drawing units of the whole figure).
type Px = (i32, i32);
/// Minimum spacing of drawn polyline points, and the largest deviation a dropped point may
/// have from the drawn line (drawing units: half and a sixth of a point).
const MIN_PX: f64 = 2.0;
const TOL_PX: f64 = 0.6;

/// What a diagram shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagram {
    /// Title above everything.
    pub title: String,
    /// The horizontal axis: the parameter with its unit, written for people
    /// ("tail angle δ (deg)").
    pub x_label: String,
    /// One panel per vertical quantity, top to bottom, each with its unit ("θ (deg)").
    pub y_labels: Vec<String>,
    pub branches: Vec<Branch>,
}

/// One branch: a legend label, its pieces in order along the branch, its special points.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    pub label: String,
    pub segments: Vec<Segment>,
    pub special: Vec<Special>,
}

/// A polyline of constant stability. Each point carries one y value per panel; a
/// non-finite coordinate breaks the line there.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    pub stable: bool,
    pub points: Vec<Point>,
}

/// A point of a branch: the parameter and one value per panel (display units).
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub x: f64,
    pub y: Vec<f64>,
}

/// The kinds of special points, each with its own marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A fold (limit point): the parameter turns. Square.
    Fold,
    /// A Hopf point: a complex pair crosses the imaginary axis. Diamond.
    Hopf,
    /// A branch point: branches cross. Triangle.
    BranchPoint,
    /// A real eigenvalue crosses zero away from a fold. Cross.
    RealCrossing,
}

impl Kind {
    /// The short code printed in labels: LP, H, BP, ZC.
    pub fn code(self) -> &'static str {
        match self {
            Kind::Fold => "LP",
            Kind::Hopf => "H",
            Kind::BranchPoint => "BP",
            Kind::RealCrossing => "ZC",
        }
    }
    /// What the code means, for the legend.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Fold => "fold",
            Kind::Hopf => "Hopf point",
            Kind::BranchPoint => "branch point",
            Kind::RealCrossing => "real eigenvalue crossing",
        }
    }
    const ALL: [Kind; 4] = [Kind::Fold, Kind::Hopf, Kind::BranchPoint, Kind::RealCrossing];
}

/// A special point: its kind, its label ("LP 39.27°") and where it is (one y per panel).
#[derive(Debug, Clone, PartialEq)]
pub struct Special {
    pub kind: Kind,
    pub label: String,
    pub point: Point,
}

/// Panel heights (pt): one panel of several, and a single panel, as fractions of the width
/// with a floor that keeps a narrow figure readable.
const PANEL_FRAC: f64 = 0.27;
const PANEL_MIN_PT: f64 = 100.0;
const SINGLE_FRAC: f64 = 0.62;
const SINGLE_MIN_PT: f64 = 150.0;
/// The bottom panel's horizontal axis (tick labels and description), the others' (ticks).
const X_AREA_PT: f64 = 22.0;
const X_TICKS_PT: f64 = 11.0;
const Y_AREA_PT: f64 = 36.0;
const X_LABELS: usize = 8;
const Y_LABELS: usize = 6;
/// A marker's half size (pt).
const MARKER_PT: f64 = 3.0;
/// Legend geometry (pt): key length, gap after an entry, row height.
const KEY_PT: f64 = 12.0;
const GAP_PT: f64 = 8.0;
const ROW_PT: f64 = 10.0;
const C_KEY: RGBColor = RGBColor(70, 70, 70);
const C_LEADER: RGBColor = RGBColor(110, 110, 110);

/// The figure's style: `--figure-width`, else double column for several panels and
/// single column for one.
fn style_for(panels: usize) -> Style {
    super::style::chosen_width().map(Style::new).unwrap_or(if panels > 1 { Style::default() } else { Style::single_column() })
}

/// The heights (pt) of the title strip, the legend strip and one panel, and the figure's
/// size in drawing units.
struct Layout {
    title_pt: f64,
    legend_pt: f64,
    panel_pt: f64,
    size: (u32, u32),
}

fn layout(st: &Style, d: &Diagram) -> Layout {
    let n = d.y_labels.len();
    let w = st.width_pt();
    let title_pt = title_strip_pt(st, &d.title, w);
    let rows = legend_rows(st, &legend_entries(d), st.width_u() as i32);
    let legend_pt = ROW_PT * rows as f64 + 4.0;
    let panel_pt = if n == 1 { (SINGLE_FRAC * w).max(SINGLE_MIN_PT) } else { (PANEL_FRAC * w).max(PANEL_MIN_PT) };
    let body = panel_pt * n as f64 + X_AREA_PT - X_TICKS_PT + 4.0;
    Layout { title_pt, legend_pt, panel_pt, size: (st.width_u(), st.uu(title_pt + legend_pt + body)) }
}

/// Draw `d` into `path` (.svg, .png or .pdf, any case).
pub fn diagram(path: &Path, d: &Diagram) -> Result<(), String> {
    super::canvas::Format::of(path)?;
    if d.y_labels.is_empty() {
        return Err("a bifurcation diagram needs at least one quantity to plot".into());
    }
    let n = d.y_labels.len();
    let bad = d.branches.iter().flat_map(|b| b.segments.iter().flat_map(|s| s.points.iter()).chain(b.special.iter().map(|s| &s.point))).any(|p| p.y.len() != n);
    if bad {
        return Err(format!("every point of a bifurcation diagram needs {n} values, one per panel"));
    }
    if !d.branches.iter().flat_map(|b| &b.segments).flat_map(|s| &s.points).any(|p| p.x.is_finite() && p.y.iter().any(|y| y.is_finite())) {
        return Err("nothing to plot: the branches have no finite point".into());
    }
    let st = style_for(n);
    let lay = layout(&st, d);
    super::canvas::write(path, lay.size, |root| draw_all(root, &st, &lay, d))
}

/// The colour of branch `i` (in every panel).
fn colour(i: usize) -> RGBColor {
    super::PALETTE[i % super::PALETTE.len()]
}

fn draw_all(root: &Area, st: &Style, lay: &Layout, d: &Diagram) -> Result<(), String> {
    let (head, rest) = root.split_vertically(st.u(lay.title_pt));
    draw_title(&head, st, &d.title)?;
    let (legend, body) = rest.split_vertically(st.u(lay.legend_pt));
    draw_legend(&legend, st, d)?;

    let xr = padded(extent(d, |p| Some(p.x)));
    let n = d.y_labels.len();
    let zoom = zoom_window(d, &xr);
    let mut rest = body;
    for k in 0..n {
        let bottom = k + 1 == n;
        let h = st.u(lay.panel_pt + if bottom { X_AREA_PT - X_TICKS_PT } else { 0.0 });
        let (area, below) = rest.split_vertically(h);
        draw_panel(root, &area, st, d, k, xr.clone(), zoom.clone(), bottom)?;
        rest = below;
    }
    Ok(())
}

/// The finite extent of `f` over every point of `d`, special points included.
fn extent(d: &Diagram, f: impl Fn(&Point) -> Option<f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let pts = d.branches.iter().flat_map(|b| b.segments.iter().flat_map(|s| s.points.iter()).chain(b.special.iter().map(|s| &s.point)));
    for p in pts {
        if let Some(v) = f(p).filter(|v| v.is_finite() && p.x.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// A rectangle [x0, x1) × [y0, y1) in drawing units.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rect {
    x0: i32,
    y0: i32,
    x1: i32,
    y1: i32,
}

impl Rect {
    fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    fn contains(&self, (x, y): Px) -> bool {
        x >= self.x0 && x < self.x1 && y >= self.y0 && y < self.y1
    }
    fn inside(&self, o: &Rect) -> bool {
        self.x0 >= o.x0 && self.x1 <= o.x1 && self.y0 >= o.y0 && self.y1 <= o.y1
    }
    fn grow(&self, by: i32) -> Rect {
        Rect { x0: self.x0 - by, y0: self.y0 - by, x1: self.x1 + by, y1: self.y1 + by }
    }
}

#[allow(clippy::too_many_arguments)]
fn draw_panel(root: &Area, area: &Area, st: &Style, d: &Diagram, k: usize, xr: Range<f64>, zoom: Option<Range<f64>>, bottom: bool) -> Result<(), String> {
    let yr = padded(extent(d, |p| Some(p.y[k])));
    let (dx, dy) = (axis_decimals(&xr, X_LABELS), axis_decimals(&yr, Y_LABELS));
    let mut chart = ChartBuilder::on(area)
        .margin_top(st.u(4.0))
        .margin_left(st.u(2.0))
        .margin_right(st.u(8.0))
        .x_label_area_size(st.u(if bottom { X_AREA_PT } else { X_TICKS_PT }))
        .y_label_area_size(st.u(Y_AREA_PT))
        .build_cartesian_2d(xr.clone(), yr.clone())
        .map_err(draw_err)?;
    let fx = move |v: &f64| tick_label(*v, dx);
    let fy = move |v: &f64| tick_label(*v, dy);
    {
        let mut mesh = chart.configure_mesh();
        st.mesh(&mut mesh)
            .x_labels(X_LABELS)
            .y_labels(Y_LABELS)
            .y_desc(d.y_labels[k].clone())
            .x_label_formatter(&fx)
            .y_label_formatter(&fy);
        if bottom {
            mesh.x_desc(d.x_label.clone());
        }
        mesh.draw().map_err(draw_err)?;
    }
    let coord = chart.plotting_area().as_coord_spec().clone();
    let (px_range, py_range) = chart.plotting_area().get_pixel_range();
    let plot_rect = Rect { x0: px_range.start, y0: py_range.start, x1: px_range.end, y1: py_range.end };
    let to_px = |p: &(f64, f64)| coord.translate(p);
    let r = st.u(MARKER_PT);

    // the curves, and the drawing units they cover (obstacles for the labels)
    let mut covered: Vec<Px> = Vec::new();
    for (i, b) in d.branches.iter().enumerate() {
        for s in &b.segments {
            for run in finite_runs(&s.points, k) {
                let px: Vec<Px> = thin_px(&run, to_px, MIN_PX, TOL_PX).iter().map(to_px).collect();
                densify(&px, &mut covered);
                if px.len() == 1 {
                    root.draw(&Circle::new(px[0], st.u(1.0), colour(i).filled())).map_err(draw_err)?;
                }
                stroke(root, st, &px, colour(i), st.line(), !s.stable)?;
            }
        }
    }

    // markers, then their labels placed around them
    let mut taken: Vec<Rect> = Vec::new();
    let marks: Vec<(Px, Kind, RGBColor, &str)> = d
        .branches
        .iter()
        .enumerate()
        .flat_map(|(i, b)| b.special.iter().map(move |s| (s, i)))
        .filter(|(s, _)| s.point.x.is_finite() && s.point.y[k].is_finite())
        .map(|(s, i)| (to_px(&(s.point.x, s.point.y[k])), s.kind, colour(i), s.label.as_str()))
        .collect();
    taken.extend(marks.iter().map(|m| Rect { x0: m.0 .0 - r, y0: m.0 .1 - r, x1: m.0 .0 + r + 1, y1: m.0 .1 + r + 1 }));
    // the labels first, then the inset where it hides no marker and no label if it can; a
    // label the inset still covers moves
    let size = |label: &str| (st.text_width(label, Role::Tick) + st.u(3.0), st.u(Role::Tick.pt() + 2.0));
    let mut boxes: Vec<Option<(Rect, bool)>> = Vec::new();
    for &(at, _, _, label) in &marks {
        let placed = (!label.is_empty()).then(|| place_label(at, r, size(label), &covered, &taken, &plot_rect));
        if let Some((bx, _)) = placed {
            taken.push(bx);
        }
        boxes.push(placed);
    }
    if let Some(zx) = zoom {
        if let Some(inset) = draw_inset(root, st, d, k, zx, &coord, &plot_rect, &covered, &taken)? {
            for i in 0..marks.len() {
                let Some((bx, _)) = boxes[i] else { continue };
                if bx.overlaps(&inset) {
                    let others: Vec<Rect> = taken.iter().copied().filter(|t| *t != bx).chain(std::iter::once(inset)).collect();
                    let moved = place_label(marks[i].0, r, size(marks[i].3), &covered, &others, &plot_rect);
                    taken.retain(|t| *t != bx);
                    taken.push(moved.0);
                    boxes[i] = Some(moved);
                }
            }
        }
    }
    for &(at, kind, c, _) in &marks {
        draw_marker(root, st, at, kind, c, r)?;
    }
    let font = st.font(Role::Tick);
    for (&(at, _, _, label), placed) in marks.iter().zip(&boxes) {
        let Some((bx, lead)) = *placed else { continue };
        if lead {
            let centre = ((bx.x0 + bx.x1) / 2, (bx.y0 + bx.y1) / 2);
            let end = nearest_on(&bx, at);
            let start = toward(at, centre, r + st.u(1.0));
            root.draw(&PathElement::new(vec![start, end], C_LEADER.stroke_width(st.uu(0.5)))).map_err(draw_err)?;
        }
        root.draw(&Rectangle::new([(bx.x0, bx.y0), (bx.x1, bx.y1)], WHITE.mix(0.85).filled())).map_err(draw_err)?;
        root.draw(&Text::new(label.to_string(), ((bx.x0 + bx.x1) / 2, (bx.y0 + bx.y1) / 2), font.pos(Pos::new(HPos::Center, VPos::Center)))).map_err(draw_err)?;
    }
    Ok(())
}

/// Special points closer together than this fraction of the parameter axis get a
/// magnified inset (the two folds of a narrow S, a few hundredths of a degree apart).
const ZOOM_SPAN: f64 = 0.02;

/// The parameter interval worth a magnified inset: the largest cluster of at least two
/// special points within [`ZOOM_SPAN`] of the axis, widened on both sides; `None` if none.
fn zoom_window(d: &Diagram, xr: &Range<f64>) -> Option<Range<f64>> {
    let span = xr.end - xr.start;
    let mut xs: Vec<f64> = d.branches.iter().flat_map(|b| &b.special).map(|s| s.point.x).filter(|x| x.is_finite()).collect();
    xs.sort_by(f64::total_cmp);
    let mut best: Option<(usize, f64, f64)> = None;
    for i in 0..xs.len() {
        let j = (i..xs.len()).take_while(|&j| xs[j] - xs[i] < ZOOM_SPAN * span).last().unwrap_or(i);
        let n = j - i + 1;
        if n >= 2 && best.is_none_or(|b| n > b.0) {
            best = Some((n, xs[i], xs[j]));
        }
    }
    let (_, lo, hi) = best?;
    let w = (hi - lo).max(1e-3 * span);
    Some((lo - 0.75 * w)..(hi + 0.75 * w))
}

/// The segment a–b clipped to the box xr × yr (Liang–Barsky), or `None` outside it.
fn clip(a: (f64, f64), b: (f64, f64), xr: &Range<f64>, yr: &Range<f64>) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0 - xr.start), (dx, xr.end - a.0), (-dy, a.1 - yr.start), (dy, yr.end - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| if t == 0.0 { a } else if t == 1.0 { b } else { (a.0 + t * dx, a.1 + t * dy) };
    Some((at(t0), at(t1)))
}

/// The parts of the polyline `run` inside xr × yr, each a polyline.
fn clipped_runs(run: &[(f64, f64)], xr: &Range<f64>, yr: &Range<f64>) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for w in run.windows(2) {
        match clip(w[0], w[1], xr, yr) {
            Some((p, q)) => {
                if cur.last() != Some(&p) {
                    if cur.len() >= 2 {
                        out.push(std::mem::take(&mut cur));
                    }
                    cur = vec![p];
                }
                cur.push(q);
            }
            None => {
                if cur.len() >= 2 {
                    out.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
    }
    if cur.len() >= 2 {
        out.push(cur);
    }
    out
}

/// A magnified view of the parameter interval `zx` of panel `k`, in the corner of the plot
/// that hides the least of the curves and none of the markers, with a box in the main
/// chart showing what it magnifies. Returns the inset's rectangle, or `None` when the
/// interval holds no finite point.
#[allow(clippy::too_many_arguments)]
fn draw_inset(
    root: &Area,
    st: &Style,
    d: &Diagram,
    k: usize,
    zx: Range<f64>,
    main: &plotters::coord::cartesian::Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    plot: &Rect,
    covered: &[Px],
    taken: &[Rect],
) -> Result<Option<Rect>, String> {
    let wide = -f64::MAX..f64::MAX;
    // (branch, stable, polyline) inside the interval
    type Run = (usize, bool, Vec<(f64, f64)>);
    let runs: Vec<Run> = d
        .branches
        .iter()
        .enumerate()
        .flat_map(|(i, b)| b.segments.iter().map(move |s| (i, s)))
        .flat_map(|(i, s)| finite_runs(&s.points, k).into_iter().flat_map(|r| clipped_runs(&r, &zx, &wide)).map(move |r| (i, s.stable, r)))
        .collect();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(_, y) in runs.iter().flat_map(|r| &r.2) {
        lo = lo.min(y);
        hi = hi.max(y);
    }
    if lo > hi {
        return Ok(None);
    }
    let zy = padded(Some((lo, hi)));
    let zy = {
        // a little more room above and below than the main axes have
        let h = 0.08 * (zy.end - zy.start);
        (zy.start - h)..(zy.end + h)
    };
    let thin = st.uu(0.5);
    // the magnified region, outlined in the main chart
    let (a, b) = (main.translate(&(zx.start, zy.end)), main.translate(&(zx.end, zy.start)));
    let outline = Rect { x0: a.0.min(b.0) - st.u(1.0), y0: a.1.max(plot.y0), x1: a.0.max(b.0) + st.u(1.0), y1: b.1.min(plot.y1) };
    root.draw(&Rectangle::new([(outline.x0, outline.y0), (outline.x1, outline.y1)], C_LEADER.mix(0.8).stroke_width(thin))).map_err(draw_err)?;

    let (w, h) = (((plot.x1 - plot.x0) as f64 * 0.36) as i32, ((plot.y1 - plot.y0) as f64 * 0.55) as i32);
    let m = st.u(4.0);
    let corners = [(plot.x1 - w - m, plot.y0 + m), (plot.x1 - w - m, plot.y1 - h - m), (plot.x0 + m, plot.y0 + m), (plot.x0 + m, plot.y1 - h - m)];
    let (x0, y0) = corners
        .iter()
        .copied()
        .min_by_key(|&(x0, y0)| {
            let r = Rect { x0, y0, x1: x0 + w, y1: y0 + h };
            let hidden = covered.iter().filter(|&&p| r.contains(p)).count();
            let clashes = taken.iter().chain(std::iter::once(&outline)).filter(|t| t.overlaps(&r)).count();
            clashes * 1_000_000 + hidden
        })
        .expect("four corners");
    let frame = Rect { x0, y0, x1: x0 + w, y1: y0 + h };
    root.draw(&Rectangle::new([(frame.x0, frame.y0), (frame.x1, frame.y1)], WHITE.filled())).map_err(draw_err)?;
    root.draw(&Rectangle::new([(frame.x0, frame.y0), (frame.x1, frame.y1)], C_LEADER.stroke_width(thin))).map_err(draw_err)?;
    let area = root.clone().shrink((frame.x0 + 1, frame.y0 + 1), ((w - 2) as u32, (h - 2) as u32));
    // as many parameter ticks as their labels fit side by side (two to four)
    let (y_area, margins) = (st.u(24.0), st.u(8.0));
    let label_w = st.text_width(&tick_label(zx.end, axis_decimals(&zx, 4)), Role::Tick) + st.u(6.0);
    let nx = ((w - y_area - margins) / label_w.max(1)).clamp(2, 4) as usize;
    let (dx, dy) = (axis_decimals(&zx, nx), axis_decimals(&zy, 4));
    let mut chart = ChartBuilder::on(&area)
        .margin(st.u(2.0))
        .margin_right(st.u(6.0))
        .x_label_area_size(st.u(10.0))
        .y_label_area_size(y_area)
        .build_cartesian_2d(zx.clone(), zy.clone())
        .map_err(draw_err)?;
    let fx = move |v: &f64| tick_label(*v, dx);
    let fy = move |v: &f64| tick_label(*v, dy);
    chart
        .configure_mesh()
        .x_labels(nx)
        .y_labels(4)
        .light_line_style(TRANSPARENT)
        .bold_line_style(BLACK.mix(0.08).stroke_width(st.uu(0.3)))
        .axis_style(BLACK.mix(0.6).stroke_width(st.axis_line()))
        .set_all_tick_mark_size(st.u(1.5))
        .label_style(st.font(Role::Tick))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(draw_err)?;
    let coord = chart.plotting_area().as_coord_spec().clone();
    let to_px = |p: &(f64, f64)| coord.translate(p);
    for (i, stable, run) in &runs {
        for part in clipped_runs(run, &zx, &zy) {
            let px: Vec<Px> = thin_px(&part, to_px, MIN_PX, TOL_PX).iter().map(to_px).collect();
            stroke(root, st, &px, colour(*i), st.line(), !stable)?;
        }
    }
    for (i, b) in d.branches.iter().enumerate() {
        for s in &b.special {
            let q = (s.point.x, s.point.y[k]);
            if zx.contains(&q.0) && zy.contains(&q.1) {
                draw_marker(root, st, to_px(&q), s.kind, colour(i), st.u(MARKER_PT * 0.8))?;
            }
        }
    }
    Ok(Some(frame))
}

/// The runs of consecutive finite (x, y_k) points of `pts`.
fn finite_runs(pts: &[Point], k: usize) -> Vec<Vec<(f64, f64)>> {
    let mut runs = vec![Vec::new()];
    for p in pts {
        let q = (p.x, p.y[k]);
        if q.0.is_finite() && q.1.is_finite() {
            runs.last_mut().expect("never empty").push(q);
        } else if !runs.last().expect("never empty").is_empty() {
            runs.push(Vec::new());
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

/// Every pixel step along the polyline `px`, appended to `out`.
fn densify(px: &[Px], out: &mut Vec<Px>) {
    if let Some(&p) = px.first() {
        out.push(p);
    }
    for w in px.windows(2) {
        let (a, b) = (w[0], w[1]);
        let n = (b.0 - a.0).abs().max((b.1 - a.1).abs()).min(100_000);
        for s in 1..=n {
            let t = s as f64 / n as f64;
            out.push(((a.0 as f64 + t * (b.0 - a.0) as f64).round() as i32, (a.1 as f64 + t * (b.1 - a.1) as f64).round() as i32));
        }
    }
}

/// Where a `(w, h)` label of the marker of half size `r` at `at` goes: the candidate box
/// (eight directions, four distances) that covers the fewest curve points, overlaps no
/// other label or marker and stays in the plot, nearer ones preferred. Also whether it is
/// far enough from the marker to need a leader line. All in drawing units.
fn place_label(at: Px, r: i32, (w, h): (i32, i32), covered: &[Px], taken: &[Rect], plot: &Rect) -> (Rect, bool) {
    const DIRS: [(i32, i32); 8] = [(1, -1), (1, 1), (-1, -1), (-1, 1), (1, 0), (-1, 0), (0, -1), (0, 1)];
    /// Gaps between marker and label, in points.
    const GAPS_PT: [f64; 4] = [2.0, 8.0, 17.0, 30.0];
    let clear = UNITS_PER_PT as i32;
    let mut best: Option<(f64, Rect, bool)> = None;
    for (gi, &gap) in GAPS_PT.iter().enumerate() {
        for (di, &(sx, sy)) in DIRS.iter().enumerate() {
            let r = r + (gap * UNITS_PER_PT) as i32;
            let x0 = match sx {
                1 => at.0 + r,
                -1 => at.0 - r - w,
                _ => at.0 - w / 2,
            };
            let y0 = match sy {
                1 => at.1 + r,
                -1 => at.1 - r - h,
                _ => at.1 - h / 2,
            };
            let bx = Rect { x0, y0, x1: x0 + w, y1: y0 + h };
            // covered points are a quarter point apart: 10 a unit of curve length is 40 a point
            let hits = covered.iter().filter(|&&p| bx.grow(clear).contains(p)).count() as f64;
            let clashes = taken.iter().filter(|t| t.overlaps(&bx.grow(clear))).count() as f64;
            let outside = if bx.inside(plot) { 0.0 } else { 1.0 };
            let cost = 1e6 * outside + 1e4 * clashes + 10.0 * hits + 30.0 * gi as f64 + di as f64;
            if best.as_ref().is_none_or(|b| cost < b.0) {
                best = Some((cost, bx, gi >= 1));
            }
        }
    }
    let (_, bx, lead) = best.expect("candidates are never empty");
    (bx, lead)
}

/// The point of `r` nearest to `p`.
fn nearest_on(r: &Rect, p: Px) -> Px {
    (p.0.clamp(r.x0, r.x1), p.1.clamp(r.y0, r.y1))
}

/// The point `dist` pixels from `a` toward `b`.
fn toward(a: Px, b: Px, dist: i32) -> Px {
    let (dx, dy) = ((b.0 - a.0) as f64, (b.1 - a.1) as f64);
    let len = dx.hypot(dy).max(1.0);
    ((a.0 as f64 + dx / len * dist as f64).round() as i32, (a.1 as f64 + dy / len * dist as f64).round() as i32)
}

/// The marker of `kind` at `at`, half size `r`: filled with the branch colour, outlined in
/// black.
fn draw_marker(area: &Area, st: &Style, (x, y): Px, kind: Kind, c: RGBColor, r: i32) -> Result<(), String> {
    let outline = BLACK.stroke_width(st.uu(0.5));
    let e = st.u(0.5);
    let polygon = |pts: Vec<Px>| -> Result<(), String> {
        area.draw(&Polygon::new(pts.clone(), c.filled())).map_err(draw_err)?;
        let mut ring = pts.clone();
        ring.push(pts[0]);
        area.draw(&PathElement::new(ring, outline)).map_err(draw_err)
    };
    match kind {
        Kind::Fold => polygon(vec![(x - r + e, y - r + e), (x + r - e, y - r + e), (x + r - e, y + r - e), (x - r + e, y + r - e)]),
        Kind::Hopf => polygon(vec![(x, y - r - e), (x + r + e, y), (x, y + r + e), (x - r - e, y)]),
        Kind::BranchPoint => polygon(vec![(x, y - r - e), (x + r + e, y + r), (x - r - e, y + r)]),
        Kind::RealCrossing => {
            for (a, b) in [((x - r, y - r), (x + r, y + r)), ((x - r, y + r), (x + r, y - r))] {
                area.draw(&PathElement::new(vec![a, b], BLACK.stroke_width(st.uu(2.5)))).map_err(draw_err)?;
                area.draw(&PathElement::new(vec![a, b], c.stroke_width(st.line()))).map_err(draw_err)?;
            }
            Ok(())
        }
    }
}

/// One legend entry's key.
enum Key {
    Line(RGBColor),
    Dashed(RGBColor),
    Mark(Kind),
}

/// The legend's entries: the branches by colour (when there are several or they are
/// named), solid = stable, dashed = unstable, and the marker of each kind of special point
/// that occurs.
fn legend_entries(d: &Diagram) -> Vec<(Key, String)> {
    let mut entries: Vec<(Key, String)> = Vec::new();
    if d.branches.len() > 1 || d.branches.iter().any(|b| !b.label.is_empty()) {
        entries.extend(d.branches.iter().enumerate().map(|(i, b)| (Key::Line(colour(i)), b.label.clone())));
    }
    entries.push((Key::Line(C_KEY), "stable".into()));
    entries.push((Key::Dashed(C_KEY), "unstable".into()));
    for kind in Kind::ALL {
        if d.branches.iter().flat_map(|b| &b.special).any(|s| s.kind == kind) {
            entries.push((Key::Mark(kind), format!("{} {}", kind.code(), kind.name())));
        }
    }
    entries
}

fn entry_width(st: &Style, text: &str) -> i32 {
    st.u(KEY_PT + 3.0) + st.text_width(text, Role::Tick)
}

/// The rows of entries, each as (first, end) indices, in a strip `width` units wide.
fn legend_row_spans(st: &Style, entries: &[(Key, String)], width: i32) -> Vec<(usize, usize)> {
    let room = width - st.u(8.0);
    let mut rows: Vec<(usize, usize)> = Vec::new();
    let mut used = 0;
    for (i, (_, t)) in entries.iter().enumerate() {
        let w = entry_width(st, t);
        match rows.last_mut() {
            Some(r) if used + st.u(GAP_PT) + w <= room => {
                r.1 = i + 1;
                used += st.u(GAP_PT) + w;
            }
            _ => {
                rows.push((i, i + 1));
                used = w;
            }
        }
    }
    rows
}

fn legend_rows(st: &Style, entries: &[(Key, String)], width: i32) -> usize {
    legend_row_spans(st, entries, width).len().max(1)
}

/// The legend strip, each row centred.
fn draw_legend(area: &Area, st: &Style, d: &Diagram) -> Result<(), String> {
    let entries = legend_entries(d);
    let width = area.dim_in_pixel().0 as i32;
    let font = st.font(Role::Tick);
    let kw = st.u(KEY_PT);
    for (row, &(a, b)) in legend_row_spans(st, &entries, width).iter().enumerate() {
        let total: i32 = entries[a..b].iter().map(|(_, t)| entry_width(st, t)).sum::<i32>() + st.u(GAP_PT) * (b - a - 1) as i32;
        let mut x = (width - total) / 2;
        let cy = st.u(2.0 + ROW_PT * (row as f64 + 0.5));
        for (key, text) in &entries[a..b] {
            match key {
                Key::Line(c) => area.draw(&PathElement::new(vec![(x, cy), (x + kw, cy)], c.stroke_width(st.line()))).map_err(draw_err)?,
                Key::Dashed(c) => {
                    for (p, q) in [(0, kw * 2 / 5), (kw * 3 / 5, kw)] {
                        area.draw(&PathElement::new(vec![(x + p, cy), (x + q, cy)], c.stroke_width(st.line()))).map_err(draw_err)?;
                    }
                }
                Key::Mark(kind) => draw_marker(area, st, (x + kw / 2, cy), *kind, RGBColor(200, 200, 200), st.u(MARKER_PT))?,
            }
            area.draw(&Text::new(text.clone(), (x + kw + st.u(3.0), cy), font.pos(Pos::new(HPos::Left, VPos::Center)))).map_err(draw_err)?;
            x += entry_width(st, text) + st.u(GAP_PT);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cut a branch into segments of constant stability sharing their boundary points.
    fn split(points: &[Point], stable: &[bool]) -> Vec<Segment> {
        let mut out: Vec<Segment> = Vec::new();
        for (p, &s) in points.iter().zip(stable) {
            match out.last_mut() {
                Some(seg) if seg.stable == s => seg.points.push(p.clone()),
                Some(seg) => {
                    let joint = seg.points.last().cloned();
                    out.push(Segment { stable: s, points: joint.into_iter().chain(std::iter::once(p.clone())).collect() });
                }
                None => out.push(Segment { stable: s, points: vec![p.clone()] }),
            }
        }
        out
    }

    fn p(x: f64, y: &[f64]) -> Point {
        Point { x, y: y.to_vec() }
    }

    /// An S-shaped branch in x (two folds), parametrised by s, with θ and V: the middle part
    /// unstable; and a second, separate branch.
    pub(crate) fn made_up(panels: usize) -> Diagram {
        let n = 200;
        let pts: Vec<Point> = (0..n)
            .map(|i| {
                let s = -1.6 + 3.2 * i as f64 / (n - 1) as f64;
                let x = 35.0 + 8.0 * (s * s * s - 1.5 * s);
                let theta = -42.0 - 14.0 * s;
                let v = 0.25 - 0.03 * s;
                p(x, &[theta, v][..panels])
            })
            .collect();
        let s_of = |i: usize| -1.6 + 3.2 * i as f64 / (n - 1) as f64;
        let stable: Vec<bool> = (0..n).map(|i| s_of(i).abs() > std::f64::consts::FRAC_1_SQRT_2).collect();
        let fold = |s: f64| p(35.0 + 8.0 * (s * s * s - 1.5 * s), &[-42.0 - 14.0 * s, 0.25 - 0.03 * s][..panels]);
        let r = std::f64::consts::FRAC_1_SQRT_2;
        let (f1, f2) = (fold(-r), fold(r));
        let other: Vec<Point> = (0..60).map(|i| 10.0 + 50.0 * i as f64 / 59.0).map(|x| p(x, &[-20.0 - 0.2 * x, 0.32 - 0.001 * x][..panels])).collect();
        let other_stable: Vec<bool> = other.iter().map(|q| q.x < 48.0).collect();
        let h = p(48.0, &[-29.6, 0.272][..panels]);
        Diagram {
            title: "Made-up spiral branches".into(),
            x_label: "tail angle δ (deg)".into(),
            y_labels: ["θ (deg)", "V (m/s)"][..panels].iter().map(|s| s.to_string()).collect(),
            branches: vec![
                Branch {
                    label: "branch 1".into(),
                    segments: split(&pts, &stable),
                    special: vec![
                        Special { kind: Kind::Fold, label: format!("LP {:.2}°", f1.x), point: f1 },
                        Special { kind: Kind::Fold, label: format!("LP {:.2}°", f2.x), point: f2 },
                    ],
                },
                Branch {
                    label: "branch 2".into(),
                    segments: split(&other, &other_stable),
                    special: vec![
                        Special { kind: Kind::Hopf, label: "H 48.00°".into(), point: h },
                        Special { kind: Kind::BranchPoint, label: "BP 20.00°".into(), point: p(20.0, &[-24.0, 0.30][..panels]) },
                        Special { kind: Kind::RealCrossing, label: "ZC 55.00°".into(), point: p(55.0, &[-31.0, 0.265][..panels]) },
                    ],
                },
            ],
        }
    }

    fn tmp(name: &str) -> std::path::PathBuf {
        std::env::temp_dir().join(format!("glidefish-bif-test-{}-{name}", std::process::id()))
    }

    #[test]
    fn renders_svg_with_labels_legend_and_dashes() {
        let path = tmp("two.svg");
        diagram(&path, &made_up(2)).expect("svg renders");
        let text = std::fs::read_to_string(&path).expect("svg readable");
        for s in ["Made-up spiral branches", "tail angle δ (deg)", "θ (deg)", "V (m/s)", "LP 29.34°", "LP 40.66°", "H 48.00°", "BP 20.00°", "ZC 55.00°", "stable", "unstable", "LP fold", "H Hopf point", "branch 2"] {
            assert!(text.contains(s), "svg lacks {s:?}");
        }
        let _ = std::fs::remove_file(&path);
    }

    #[test]
    fn dashes_only_where_unstable() {
        // an all-stable branch draws a few long polylines; the same branch unstable is cut
        // into many dashes
        let pts: Vec<Point> = (0..50).map(|i| p(i as f64, &[(i as f64 * 0.1).sin()])).collect();
        let mut d = Diagram { title: "t".into(), x_label: "x".into(), y_labels: vec!["y".into()], branches: vec![Branch { label: String::new(), segments: split(&pts, &[true; 50]), special: vec![] }] };
        let count = |d: &Diagram, name: &str| {
            let path = tmp(name);
            diagram(&path, d).expect("renders");
            let n = std::fs::read_to_string(&path).unwrap().matches("<polyline").count();
            let _ = std::fs::remove_file(&path);
            n
        };
        let solid = count(&d, "solid.svg");
        d.branches[0].segments = split(&pts, &[false; 50]);
        let dashed = count(&d, "dashed.svg");
        assert!(dashed > solid + 20, "solid {solid}, dashed {dashed}");
    }

    #[test]
    fn renders_png() {
        let path = tmp("one.png");
        diagram(&path, &made_up(1)).expect("png renders");
        let bytes = std::fs::read(&path).expect("png readable");
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        // sized in points (single column: one panel), rendered at 300 dpi
        let lay = layout(&style_for(1), &made_up(1));
        let (w, h) = lay.size;
        assert_eq!(w, 1008, "3.5 in = 252 pt = 1008 quarter points");
        let px = |v: u32| (v as f64 / UNITS_PER_PT * super::super::canvas::PNG_DPI / 72.0).ceil() as u32;
        assert_eq!(&bytes[16..24], [px(w).to_be_bytes(), px(h).to_be_bytes()].concat().as_slice());
        let _ = std::fs::remove_file(&path);
    }

    #[test]
    fn bad_diagrams_are_errors_not_panics() {
        let mut d = made_up(2);
        d.y_labels.pop();
        assert!(diagram(&tmp("x.svg"), &d).unwrap_err().contains("values, one per panel"));
        let d = Diagram { title: String::new(), x_label: "x".into(), y_labels: vec![], branches: vec![] };
        assert!(diagram(&tmp("x.svg"), &d).is_err());
        let d = Diagram { title: String::new(), x_label: "x".into(), y_labels: vec!["y".into()], branches: vec![Branch { label: String::new(), segments: vec![Segment { stable: true, points: vec![p(f64::NAN, &[1.0])] }], special: vec![] }] };
        assert!(diagram(&tmp("x.svg"), &d).unwrap_err().contains("no finite point"));
        assert!(diagram(&tmp("x.jpg"), &made_up(1)).unwrap_err().contains(".jpg"));
        assert!(!tmp("x.svg").exists());
        // a single point and NaN gaps still render
        let d = Diagram {
            title: String::new(),
            x_label: "x".into(),
            y_labels: vec!["y".into()],
            branches: vec![Branch {
                label: String::new(),
                segments: vec![Segment { stable: false, points: vec![p(1.0, &[1.0]), p(2.0, &[f64::NAN]), p(3.0, &[2.0]), p(4.0, &[3.0])] }],
                special: vec![Special { kind: Kind::Fold, label: "LP".into(), point: p(1.0, &[1.0]) }],
            }],
        };
        let path = tmp("gaps.png");
        diagram(&path, &d).expect("renders");
        let _ = std::fs::remove_file(&path);
    }

    #[test]
    fn labels_avoid_curves_and_each_other() {
        // a horizontal line through the marker: the label goes above or below it, clear of it
        // (drawing units: a 400 pt plot, a 60 × 16 pt label, a 6 pt marker)
        let covered: Vec<Px> = (0..1600).map(|x| (x, 800)).collect();
        let plot = Rect { x0: 0, y0: 0, x1: 1600, y1: 1600 };
        let (b, _) = place_label((800, 800), 24, (240, 64), &covered, &[], &plot);
        assert!(!covered.iter().any(|&q| b.grow(4).contains(q)), "{b:?}");
        // a second label at the same marker does not land on the first
        let (c, _) = place_label((800, 800), 24, (240, 64), &covered, &[b], &plot);
        assert!(!c.overlaps(&b), "{b:?} {c:?}");
        // near the plot's corner the label stays inside
        let (e, _) = place_label((1580, 20), 24, (240, 64), &[], &[], &plot);
        assert!(e.inside(&plot), "{e:?}");
    }

    /// A narrow S: folds 0.27 apart on an axis from 5 to 60, as the miniature glider's
    /// spiral branch at 15 g, 0.3 cm.
    fn narrow() -> Diagram {
        let n = 300;
        let pts: Vec<Point> = (0..n)
            .map(|i| {
                let s = -3.0 + 6.0 * i as f64 / (n - 1) as f64;
                // x(s) = 39.215 + c (s³/3 − s) − odd growth away from the folds, folds at s = ±1
                let x = 39.215 + 0.2 * (s * s * s / 3.0 - s) + if s.abs() > 1.0 { 2.5 * (s - s.signum()).powi(3) } else { 0.0 };
                p(x.clamp(5.0, 60.0), &[-42.0 - 12.0 * s])
            })
            .collect();
        let stable: Vec<bool> = (0..n).map(|i| (-3.0 + 6.0 * i as f64 / (n - 1) as f64).abs() > 1.0).collect();
        let fold = |s: f64| p(39.215 + 0.2 * (s * s * s / 3.0 - s), &[-42.0 - 12.0 * s]);
        Diagram {
            title: "narrow S".into(),
            x_label: "tail angle δ (deg)".into(),
            y_labels: vec!["θ (deg)".into()],
            branches: vec![Branch {
                label: String::new(),
                segments: split(&pts, &stable),
                special: vec![
                    Special { kind: Kind::Fold, label: format!("LP {:.4}°", fold(-1.0).x), point: fold(-1.0) },
                    Special { kind: Kind::Fold, label: format!("LP {:.4}°", fold(1.0).x), point: fold(1.0) },
                ],
            }],
        }
    }

    #[test]
    fn crowded_special_points_get_a_magnified_inset() {
        let d = narrow();
        let xr = padded(extent(&d, |p| Some(p.x)));
        let z = zoom_window(&d, &xr).expect("the folds crowd");
        assert!(z.start < 39.08 && z.end > 39.35 && z.end - z.start < 1.0, "{z:?}");
        // spread-out special points get none
        assert_eq!(zoom_window(&made_up(1), &padded(extent(&made_up(1), |p| Some(p.x)))), None);
        // the inset draws the curve a second time: more polylines than without it
        let path = tmp("narrow.svg");
        diagram(&path, &d).expect("renders");
        let with = std::fs::read_to_string(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        assert_eq!(with.matches("LP 39.").count(), 2, "labels once, in the main chart");
        let mut spread = d.clone();
        spread.branches[0].special[1].point.x = 50.0;
        diagram(&path, &spread).expect("renders");
        let without = std::fs::read_to_string(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        assert!(with.matches("<polyline").count() > without.matches("<polyline").count() + 5);
    }

    #[test]
    fn clipping() {
        let (xr, yr) = (0.0..1.0, 0.0..1.0);
        assert_eq!(clip((0.2, 0.2), (0.8, 0.8), &xr, &yr), Some(((0.2, 0.2), (0.8, 0.8))));
        assert_eq!(clip((-1.0, 0.5), (2.0, 0.5), &xr, &yr), Some(((0.0, 0.5), (1.0, 0.5))));
        assert_eq!(clip((2.0, 2.0), (3.0, 3.0), &xr, &yr), None);
        assert_eq!(clip((-1.0, 0.5), (-0.5, 0.5), &xr, &yr), None);
        // in, out, in again: two runs
        let runs = clipped_runs(&[(0.1, 0.5), (0.5, 0.5), (0.5, 2.0), (0.9, 0.5), (0.95, 0.5)], &xr, &yr);
        assert_eq!(runs.len(), 2, "{runs:?}");
        assert_eq!(runs[0], vec![(0.1, 0.5), (0.5, 0.5), (0.5, 1.0)]);
        assert_eq!(runs[1].last(), Some(&(0.95, 0.5)));
    }

}
