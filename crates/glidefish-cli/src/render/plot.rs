//! Trajectory figures: a 3-D view of the path next to a grid of time histories (the
//! dashboard), or any of its panels alone (`--panels 3d,depth`).
//!
//! One call, [`trajectory_figure`], writes one file in the format its extension names
//! (`.svg`, `.png`, `.pdf`, through [`super::canvas`]), sized and styled by
//! [`super::style`]. Text uses the DejaVu Sans font embedded in the binary, so a figure
//! renders the same on a machine without any system fonts.

use std::ops::Range;
use std::path::Path;
use std::sync::OnceLock;

use glidefish::dynamics;
use glidefish::sim::Trajectory;
use plotters::coord::ranged1d::BoldPoints;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle};

use super::canvas::Area;
use super::style::{Style, Text as Role, GREY, MIN_FONT_PT, PALETTE};

/// Font family name the embedded font is registered under.
pub(crate) const FONT: &str = "sans-serif";
/// Longest series drawn; longer trajectories are thinned evenly (first and last kept).
const MAX_POINTS: usize = 4000;

const C_BLUE: RGBColor = PALETTE[0];
const C_VERMILION: RGBColor = PALETTE[1];
const C_GREEN: RGBColor = PALETTE[2];
const C_PURPLE: RGBColor = PALETTE[3];
const C_ORANGE: RGBColor = PALETTE[4];

/// One panel of the trajectory figure, as `--panels` names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PanelId {
    /// The 3-D path with its ground track.
    ThreeD,
    Depth,
    Speed,
    /// φ, θ and ψ (right axis).
    Attitude,
    /// α and β.
    Incidence,
    /// ω₁, ω₂, ω₃.
    Rates,
    /// m₀ (g) and r_p1 (cm, right axis).
    Ballast,
    /// The tail angle δ.
    Tail,
}

impl PanelId {
    /// Every panel, in the dashboard's order.
    pub const ALL: [PanelId; 8] = [PanelId::ThreeD, PanelId::Depth, PanelId::Speed, PanelId::Attitude, PanelId::Incidence, PanelId::Rates, PanelId::Ballast, PanelId::Tail];

    pub fn name(self) -> &'static str {
        match self {
            PanelId::ThreeD => "3d",
            PanelId::Depth => "depth",
            PanelId::Speed => "speed",
            PanelId::Attitude => "attitude",
            PanelId::Incidence => "incidence",
            PanelId::Rates => "rates",
            PanelId::Ballast => "ballast",
            PanelId::Tail => "tail",
        }
    }

    /// The panels a comma-separated list names (`3d,depth`), in its order; `all` is the dashboard.
    pub fn parse_list(s: &str) -> Result<Vec<PanelId>, String> {
        let names = || PanelId::ALL.iter().map(|p| p.name()).collect::<Vec<_>>().join(", ");
        if s.trim() == "all" {
            return Ok(PanelId::ALL.to_vec());
        }
        let mut out = Vec::new();
        for part in s.split(',').map(str::trim) {
            let p = PanelId::ALL.iter().copied().find(|p| p.name() == part).ok_or_else(|| format!("--panels {s}: unknown panel {part:?}; choose from {} (comma-separated), or all", names()))?;
            if !out.contains(&p) {
                out.push(p);
            }
        }
        if out.is_empty() {
            return Err(format!("--panels {s:?}: name at least one panel: {}", names()));
        }
        Ok(out)
    }
}

/// How a trajectory figure is laid out: its style (width) and panels.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    pub style: Style,
    pub panels: Vec<PanelId>,
}

impl Default for Layout {
    fn default() -> Self {
        Layout { style: super::style::chosen_width().map(Style::new).unwrap_or_default(), panels: PanelId::ALL.to_vec() }
    }
}

/// Render `traj` as a figure titled `title` into `path` (`.svg`, `.png` or `.pdf`).
///
/// The 3-D path (x, y, depth z in m; depth increases downward), start and end marked, with
/// its ground track on the floor of the box; time histories on a shared time axis — depth,
/// speed, Euler angles (ψ unwrapped), angle of attack and sideslip, body rates, m₀ (g) with
/// r_p1 (cm) on a second axis, and the tail angle δ (deg) — as `layout` picks them.
pub fn trajectory_figure(traj: &Trajectory, title: &str, path: &Path, layout: &Layout) -> Result<(), String> {
    super::canvas::Format::of(path)?;
    if traj.samples.is_empty() {
        return Err(format!("cannot plot {}: the trajectory has no samples", path.display()));
    }
    if layout.panels.is_empty() {
        return Err("no panels to draw".into());
    }
    let data = Data::from_trajectory(traj);
    let mut plan = Plan::new(layout);
    let title_u = layout.style.uu(title_strip_pt(&layout.style, title, layout.style.width_pt()));
    plan.size.1 += title_u;
    super::canvas::write(path, plan.size, |root| draw_figure(root, &data, title, title_u, &plan))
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

/// The lines of `title` set in a strip `room_pt` wide: one line in the title font, or smaller
/// (down to [`MIN_FONT_PT`]); a title too long even then breaks after its commas (or between
/// words) onto more lines. Returns the font size (pt) and the lines.
pub(crate) fn title_lines(st: &Style, title: &str, room_pt: f64) -> (f64, Vec<String>) {
    let room = st.u(room_pt - 8.0);
    let width = |pt: f64, t: &str| st.font_pt(pt).font.box_size(t).map(|(w, _)| w as i32).unwrap_or(0);
    let mut pt = Role::Title.pt();
    while pt > MIN_FONT_PT && width(pt, title) > room {
        pt -= 0.5;
    }
    if width(pt, title) <= room {
        return (pt, vec![title.to_string()]);
    }
    // greedy: as many comma-separated parts a line as fit, or words where a part is too long
    let parts: Vec<&str> = title.split_inclusive(", ").flat_map(|p| if width(pt, p.trim_end()) > room { p.split_inclusive(' ').collect::<Vec<_>>() } else { vec![p] }).collect();
    let mut lines: Vec<String> = Vec::new();
    for part in parts {
        match lines.last_mut() {
            Some(l) if width(pt, format!("{l}{part}").trim_end()) <= room => l.push_str(part),
            _ => lines.push(part.to_string()),
        }
    }
    (pt, lines.into_iter().map(|l| l.trim_end().trim_end_matches(',').to_string()).collect())
}

/// The height (pt) of the strip [`draw_title`] needs for `title` at `room_pt` wide.
pub(crate) fn title_strip_pt(st: &Style, title: &str, room_pt: f64) -> f64 {
    let (pt, lines) = title_lines(st, title, room_pt);
    7.0 + 1.25 * pt * lines.len() as f64
}

/// A title centred in `area` (as [`title_lines`] sets it).
pub(crate) fn draw_title(area: &Area, st: &Style, title: &str) -> Result<(), String> {
    draw_title_in(area, st, title, Role::Title)
}

/// A title in `role`'s font (or smaller, to fit), centred in `area`.
pub(crate) fn draw_title_in(area: &Area, st: &Style, title: &str, role: Role) -> Result<(), String> {
    let (w, h) = area.dim_in_pixel();
    let (mut pt, lines) = title_lines(st, title, w as f64 / super::style::UNITS_PER_PT);
    pt = pt.min(role.pt());
    let line_h = st.u(1.25 * pt);
    let top = h as i32 / 2 - line_h * (lines.len() as i32 - 1) / 2;
    for (k, line) in lines.into_iter().enumerate() {
        area.draw(&Text::new(line, (w as i32 / 2, top + k as i32 * line_h), st.font_pt(pt).pos(Pos::new(HPos::Center, VPos::Center)))).map_err(draw_err)?;
    }
    Ok(())
}

/// Stroke the polyline `px` (drawing units of `root`, the whole figure).
pub(crate) fn stroke(root: &Area, st: &Style, px: &[(i32, i32)], color: RGBColor, width: u32, dashed: bool) -> Result<(), String> {
    if px.len() < 2 {
        return Ok(());
    }
    let style = color.stroke_width(width);
    if dashed {
        root.draw(&plotters::element::DashedPathElement::new(px.to_vec(), st.uu(3.0), st.uu(1.8), style)).map_err(draw_err)?;
    } else {
        root.draw(&PathElement::new(px.to_vec(), style)).map_err(draw_err)?;
    }
    Ok(())
}

/// The figure's layout in drawing units.
struct Plan {
    style: Style,
    size: (u32, u32),
    three_d: bool,
    times: Vec<PanelId>,
    /// Width of the 3-D view (when there are time panels beside it).
    left_w: u32,
    /// A narrow figure: the 3-D view above the time panels, this high (units), not beside them.
    stacked_3d: Option<u32>,
    cols: usize,
    row_h: u32,
}

/// Height of the time axis under the bottom panels.
const X_AXIS_PT: f64 = 20.0;

impl Plan {
    fn new(layout: &Layout) -> Plan {
        let st = layout.style;
        let w = st.width_pt();
        let three_d = layout.panels.contains(&PanelId::ThreeD);
        let times: Vec<PanelId> = layout.panels.iter().copied().filter(|p| *p != PanelId::ThreeD).collect();
        let n = times.len();
        // narrower than 5 in, a 3-D view beside time panels would be too small to read
        let stack = three_d && !times.is_empty() && w < 5.0 * 72.0;
        let left_w = if times.is_empty() || stack { w } else if three_d { 0.38 * w } else { 0.0 };
        let right_w = if stack { w } else { w - left_w };
        // two columns where each is still 1.7 in wide
        let cols = if n > 3 && right_w >= 2.0 * 1.7 * 72.0 { 2 } else { 1 };
        let rows = n.div_ceil(cols.max(1));
        let col_w = right_w / cols as f64;
        let row_h = if n == 0 { 0.0 } else { (0.42 * col_w).clamp(70.0, 150.0) };
        let body = if n == 0 {
            0.85 * w
        } else if stack {
            0.85 * w + rows as f64 * row_h + X_AXIS_PT
        } else {
            (rows as f64 * row_h + X_AXIS_PT).max(if three_d { 1.1 * left_w } else { 0.0 })
        };
        let stacked_3d = stack.then(|| st.uu(0.85 * w));
        Plan { style: st, size: (st.width_u(), st.uu(body)), three_d, times, left_w: st.uu(left_w), stacked_3d, cols, row_h: st.uu(row_h) }
    }
}

fn draw_figure(root: &Area, d: &Data, title: &str, title_u: u32, plan: &Plan) -> Result<(), String> {
    let st = &plan.style;
    let (head, body) = root.split_vertically(title_u);
    draw_title(&head, st, title)?;
    let mut tag = 0;
    let (left, right) = match plan.stacked_3d {
        Some(h) => body.split_vertically(h),
        None => body.split_horizontally(plan.left_w),
    };
    if plan.three_d {
        draw_3d(root, &left, st, d, &next_tag(&mut tag))?;
    }
    if !plan.times.is_empty() {
        draw_time_panels(&right.margin(0, st.u(4.0), st.u(2.0), st.u(4.0)), st, d, plan, &mut tag)?;
    }
    Ok(())
}

fn next_tag(k: &mut usize) -> String {
    let t = format!("({})", (b'a' + (*k % 26) as u8) as char);
    *k += 1;
    t
}

// ---------------------------------------------------------------------------------------
// 3-D view

fn draw_3d(root: &Area, area: &Area, st: &Style, d: &Data, tag: &str) -> Result<(), String> {
    // legend strip on top, the box below
    let (legend_area, plot_area) = area.split_vertically(st.u(22.0));
    legend_area.draw(&Text::new(tag.to_string(), (st.u(4.0), st.u(2.0)), st.font(Role::Panel))).map_err(draw_err)?;
    let entries = [
        LegendEntry::line("path", C_BLUE),
        LegendEntry::line("ground track", GREY),
        LegendEntry::marker("start", C_GREEN, Marker::Circle),
        LegendEntry::marker("end", C_VERMILION, Marker::Triangle),
    ];
    let x0 = st.u(20.0);
    draw_legend_wrapped(&legend_area, st, (x0, st.u(1.0)), legend_area.dim_in_pixel().0 as i32 - st.u(2.0), &entries)?;

    let pts: Vec<[f64; 3]> = (0..d.t.len()).map(|i| [d.x[i], d.y[i], d.z[i]]).collect();
    let b = super::path3d::draw_box(root, &plot_area, st, pts.iter())?;
    let floor_z = -b.floor;
    let ground: Vec<[f64; 3]> = pts.iter().map(|p| [p[0], p[1], floor_z]).collect();
    b.stroke(root, st, &ground, GREY, st.uu(0.8), false)?;
    b.stroke(root, st, &pts, C_BLUE, st.line(), false)?;
    // drop lines from start and end to the floor help read the depth
    let (start, end) = (pts[0], pts[pts.len() - 1]);
    for p in [start, end] {
        stroke(root, st, &[b.at(p), b.at([p[0], p[1], floor_z])], GREY, st.uu(0.6), false)?;
    }
    root.draw(&Circle::new(b.at(start), st.u(2.5), C_GREEN.filled())).map_err(draw_err)?;
    root.draw(&TriangleMarker::new(b.at(end), st.u(3.2), C_VERMILION.filled())).map_err(draw_err)?;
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
    /// What it shows, after its tag when it has one line (several lines: a legend instead).
    name: &'static str,
    y_desc: String,
    /// Right-hand axis description (only if some line is secondary).
    y2_desc: Option<String>,
    /// Plot the negated values with negated tick labels: the axis grows downward.
    downward: bool,
    lines: Vec<Line<'a>>,
}

fn time_panel(id: PanelId, d: &Data) -> Panel<'_> {
    let one = |name: &'static str, y: &str, c: RGBColor, v| Panel { name, y_desc: y.into(), y2_desc: None, downward: false, lines: vec![Line::left(y, c, v)] };
    match id {
        PanelId::ThreeD => unreachable!("the 3-D view is not a time panel"),
        PanelId::Depth => Panel { downward: true, ..one("depth", "depth z (m)", C_BLUE, &d.z) },
        PanelId::Speed => one("speed", "V (m/s)", C_BLUE, &d.speed),
        PanelId::Attitude => Panel {
            name: "attitude",
            y_desc: "φ, θ (deg)".into(),
            y2_desc: Some("ψ (deg)".into()),
            downward: false,
            lines: vec![Line::left("roll φ", C_BLUE, &d.phi), Line::left("pitch θ", C_VERMILION, &d.theta), Line::right("yaw ψ (right)", C_GREEN, &d.psi)],
        },
        PanelId::Incidence => Panel {
            name: "incidence",
            y_desc: "α, β (deg)".into(),
            y2_desc: None,
            downward: false,
            lines: vec![Line::left("attack α", C_BLUE, &d.alpha), Line::left("sideslip β", C_VERMILION, &d.beta)],
        },
        PanelId::Rates => Panel {
            name: "body rates",
            y_desc: "ω (rad/s)".into(),
            y2_desc: None,
            downward: false,
            lines: vec![Line::left("ω₁", C_BLUE, &d.w[0]), Line::left("ω₂", C_VERMILION, &d.w[1]), Line::left("ω₃", C_GREEN, &d.w[2])],
        },
        PanelId::Ballast => Panel {
            name: "ballast",
            y_desc: "m₀ (g)".into(),
            y2_desc: Some("r_p1 (cm)".into()),
            downward: false,
            lines: vec![Line::left("m₀", C_ORANGE, &d.m0_g), Line::right("r_p1 (right)", C_PURPLE, &d.rp1_cm)],
        },
        PanelId::Tail => one("tail angle", "δ (deg)", C_GREEN, &d.tail_deg),
    }
}

fn draw_time_panels(area: &Area, st: &Style, d: &Data, plan: &Plan, tag: &mut usize) -> Result<(), String> {
    let (w, _) = area.dim_in_pixel();
    let n = plan.times.len();
    let rows = n.div_ceil(plan.cols);
    let col_w = w / plan.cols as u32;
    let t_range = time_range(&d.t);
    for (k, id) in plan.times.iter().enumerate() {
        let (r, c) = (k / plan.cols, k % plan.cols);
        // the last panel of each column carries the time axis
        let bottom = r == rows - 1 || (r == rows - 2 && k + plan.cols >= n);
        let h = plan.row_h + if bottom { st.uu(X_AXIS_PT) } else { 0 };
        let x0 = c as i32 * col_w as i32;
        let y0 = r as i32 * plan.row_h as i32;
        let cell = area.clone().shrink((x0, y0), (col_w, h));
        // a gutter between the columns keeps a right-hand axis title off its neighbour
        let cell = if plan.cols > 1 && c == 0 { cell.margin(0, 0, 0, st.u(6.0)) } else if plan.cols > 1 { cell.margin(0, 0, st.u(6.0), 0) } else { cell };
        draw_panel(&cell, st, &d.t, t_range.clone(), &time_panel(*id, d), bottom, &next_tag(tag))?;
    }
    Ok(())
}

fn draw_panel(area: &Area, st: &Style, t: &[f64], t_range: Range<f64>, p: &Panel<'_>, bottom: bool, tag: &str) -> Result<(), String> {
    const X_LABELS: usize = 6;
    const Y_LABELS: usize = 5;
    let y_area = st.uu(34.0);
    let y2_area = if p.y2_desc.is_some() { st.uu(32.0) } else { st.uu(4.0) };
    let entries: Vec<LegendEntry> = p
        .lines
        .iter()
        .map(|l| if l.secondary { LegendEntry::marker(&l.label, l.color, Marker::Dashed) } else { LegendEntry::line(&l.label, l.color) })
        .collect();
    let legend_x = (st.u(18.0), area.dim_in_pixel().0 as i32 - st.u(2.0));
    let rows = if p.lines.len() > 1 { legend_rows(st, &entries, legend_x.0, legend_x.1) } else { 1 };
    let (head, body) = area.split_vertically(st.u(2.0 + ROW_PT * rows as f64));
    let tag = if p.lines.len() == 1 { format!("{tag} {}", p.name) } else { tag.to_string() };
    head.draw(&Text::new(tag, (st.u(2.0), st.u(1.5)), st.font(Role::Panel))).map_err(draw_err)?;
    if p.lines.len() > 1 {
        draw_legend_wrapped(&head, st, (legend_x.0, st.u(1.0)), legend_x.1, &entries)?;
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
        .margin_top(st.u(1.0))
        .margin_bottom(if bottom { 0 } else { st.u(3.0) })
        .margin_right(st.u(2.0))
        .x_label_area_size(if bottom { st.u(X_AXIS_PT) } else { 0 })
        .y_label_area_size(y_area)
        .right_y_label_area_size(y2_area)
        .build_cartesian_2d(t_range.clone(), yr.clone())
        .map_err(draw_err)?
        .set_secondary_coord(t_range.clone(), y2r.clone());

    let fx = move |v: &f64| tick_label(*v, dt);
    let fy = move |v: &f64| tick_label(sign * *v, dy);
    let fy2 = move |v: &f64| tick_label(*v, dy2);
    let no_label = |_: &f64| String::new();
    {
        let mut mesh = chart.configure_mesh();
        st.mesh(&mut mesh)
            .x_labels(X_LABELS)
            .y_labels(Y_LABELS)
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
            .axis_style(BLACK.mix(0.7).stroke_width(st.axis_line()))
            .label_style(st.font(Role::Tick))
            .y_label_formatter(&fy2)
            .draw()
            .map_err(draw_err)?;
        // plotters centres a right-hand description on the area's outer edge (half of it
        // spills into the neighbour); place it inside, reading upward like the left one.
        let (bx, by) = body.get_pixel_range();
        let (_, py) = chart.plotting_area().get_pixel_range();
        let pos = (bx.end - bx.start - st.u(1.5), (py.start + py.end) / 2 - by.start);
        body.draw(&Text::new(desc.clone(), pos, st.font(Role::Axis).pos(Pos::new(HPos::Center, VPos::Bottom)).transform(FontTransform::Rotate270))).map_err(draw_err)?;
    }

    let root_px = |q: (i32, i32)| q;
    for l in &p.lines {
        // secondary-axis series are dashed: the reader's cue for "read this on the right"
        let (px, single): (Vec<(i32, i32)>, Option<(i32, i32)>) = if l.secondary {
            let all: Vec<(f64, f64)> = t.iter().zip(l.data).map(|(&ti, &v)| (ti, v)).collect();
            let coord = chart.secondary_plotting_area().as_coord_spec();
            let px: Vec<_> = thin_px(&all, |q| coord.translate(q), st.u(0.5) as f64, st.u(0.15) as f64).iter().map(|q| root_px(coord.translate(q))).collect();
            (px, all.first().filter(|_| all.len() == 1).map(|q| coord.translate(q)))
        } else {
            let all: Vec<(f64, f64)> = t.iter().zip(l.data).map(|(&ti, &v)| (ti, sign * v)).collect();
            let coord = chart.plotting_area().as_coord_spec();
            let px: Vec<_> = thin_px(&all, |q| coord.translate(q), st.u(0.5) as f64, st.u(0.15) as f64).iter().map(|q| root_px(coord.translate(q))).collect();
            (px, all.first().filter(|_| all.len() == 1).map(|q| coord.translate(q)))
        };
        let plot = chart.plotting_area().strip_coord_spec();
        let (ox, oy) = plot.get_base_pixel();
        let local: Vec<(i32, i32)> = px.iter().map(|&(x, y)| (x - ox, y - oy)).collect();
        stroke(&plot, st, &local, l.color, st.line(), l.secondary)?;
        if let Some(q) = single {
            plot.draw(&Circle::new((q.0 - ox, q.1 - oy), st.u(1.5), l.color.filled())).map_err(draw_err)?;
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Legends (drawn outside the data area so they never hide a curve)

/// The key of a legend entry.
#[derive(Clone, Copy)]
pub(crate) enum Marker {
    Line,
    Dashed,
    Circle,
    Triangle,
}

pub(crate) struct LegendEntry {
    label: String,
    color: RGBColor,
    marker: Marker,
}

impl LegendEntry {
    pub(crate) fn line(label: &str, color: RGBColor) -> Self {
        LegendEntry { label: label.to_string(), color, marker: Marker::Line }
    }
    pub(crate) fn marker(label: &str, color: RGBColor, marker: Marker) -> Self {
        LegendEntry { label: label.to_string(), color, marker }
    }
}

/// Legend geometry in points: key length, gap after an entry, row height.
const KEY_PT: f64 = 12.0;
const GAP_PT: f64 = 7.0;
pub(crate) const ROW_PT: f64 = 9.0;

fn legend_entry_width(st: &Style, e: &LegendEntry) -> i32 {
    st.u(KEY_PT + 3.0) + st.text_width(&e.label, Role::Tick)
}

/// Draw a legend key of `marker` at `(x, y)` (top left of a row) in `area`.
pub(crate) fn legend_key(area: &Area, st: &Style, (x, y): (i32, i32), color: RGBColor, marker: Marker) -> Result<(), String> {
    let cy = y + st.u(ROW_PT / 2.0);
    let kw = st.u(KEY_PT);
    match marker {
        Marker::Line => area.draw(&PathElement::new(vec![(x, cy), (x + kw, cy)], color.stroke_width(st.line()))).map_err(draw_err),
        Marker::Dashed => {
            for (a, b) in [(0, kw * 2 / 5), (kw * 3 / 5, kw)] {
                area.draw(&PathElement::new(vec![(x + a, cy), (x + b, cy)], color.stroke_width(st.line()))).map_err(draw_err)?;
            }
            Ok(())
        }
        Marker::Circle => area.draw(&Circle::new((x + kw / 2, cy), st.u(2.5), color.filled())).map_err(draw_err),
        Marker::Triangle => area.draw(&TriangleMarker::new((x + kw / 2, cy), st.u(3.2), color.filled())).map_err(draw_err),
    }
}

fn draw_legend_entry(area: &Area, st: &Style, (x, y): (i32, i32), e: &LegendEntry) -> Result<(), String> {
    legend_key(area, st, (x, y), e.color, e.marker)?;
    let cy = y + st.u(ROW_PT / 2.0);
    area.draw(&Text::new(e.label.clone(), (x + st.u(KEY_PT + 3.0), cy), st.font(Role::Tick).pos(Pos::new(HPos::Left, VPos::Center)))).map_err(draw_err)
}

/// The rows [`draw_legend_wrapped`] takes for `entries` between `x0` and `x_max`.
pub(crate) fn legend_rows(st: &Style, entries: &[LegendEntry], x0: i32, x_max: i32) -> usize {
    let (mut x, mut rows) = (x0, 1);
    for e in entries {
        let w = legend_entry_width(st, e);
        if x > x0 && x + w > x_max {
            x = x0;
            rows += 1;
        }
        x += w + st.u(GAP_PT);
    }
    rows
}

/// Entries left to right, wrapping to a new row before `x_max`.
pub(crate) fn draw_legend_wrapped(area: &Area, st: &Style, (x0, y0): (i32, i32), x_max: i32, entries: &[LegendEntry]) -> Result<(), String> {
    let (mut x, mut y) = (x0, y0);
    for e in entries {
        let w = legend_entry_width(st, e);
        if x > x0 && x + w > x_max {
            x = x0;
            y += st.u(ROW_PT);
        }
        draw_legend_entry(area, st, (x, y), e)?;
        x += w + st.u(GAP_PT);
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
        trajectory_figure(&helix(400), "Test helix", &p, &Layout::default()).expect("svg renders");
        let text = std::fs::read_to_string(&p).expect("svg readable");
        assert!(text.len() > 10_000, "svg too small: {} bytes", text.len());
        assert!(text.starts_with("<svg") || text.contains("<svg"));
        for label in ["depth z (m)", "time t (s)", "V (m/s)", "Test helix", "x (m)", "r_p1 (cm", "m₀ (g)", "δ (deg)"] {
            assert!(text.contains(label), "svg lacks {label:?}");
        }
        let _ = std::fs::remove_file(&p);
    }

    #[test]
    fn renders_png() {
        let p = tmp("helix.png");
        trajectory_figure(&helix(400), "Test helix", &p, &Layout::default()).expect("png renders");
        let bytes = std::fs::read(&p).expect("png readable");
        assert!(bytes.len() > 20_000, "png too small: {} bytes", bytes.len());
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        // 7 in at 300 dpi: 2100 px wide (IHDR width, big-endian)
        assert_eq!(u32::from_be_bytes(bytes[16..20].try_into().unwrap()), 2100);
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
        trajectory_figure(&helix(50), "upper", &p, &Layout::default()).expect("png renders");
        assert!(p.exists());
        let _ = std::fs::remove_file(&p);
    }

    #[test]
    fn degenerate_trajectories_render() {
        // one sample: every series constant, time span zero
        let p = tmp("single.svg");
        trajectory_figure(&helix(1), "", &p, &Layout::default()).expect("single sample renders, empty title");
        assert!(std::fs::metadata(&p).map(|m| m.len() > 1000).unwrap_or(false));
        let _ = std::fs::remove_file(&p);

        // two identical states: constant series over a real time span
        let mut traj = helix(1);
        let mut s = traj.samples[0];
        s.t = 10.0;
        traj.samples.push(s);
        let p = tmp("constant.png");
        trajectory_figure(&traj, "constant", &p, &Layout::default()).expect("constant renders");
        assert!(std::fs::metadata(&p).map(|m| m.len() > 1000).unwrap_or(false));
        let _ = std::fs::remove_file(&p);
    }

    #[test]
    fn m0_and_the_tail_are_on_separate_axes() {
        // issue 15: "m0 (g) and δ (deg) share one y-axis"
        let d = Data::from_trajectory(&helix(10));
        for id in PanelId::ALL.into_iter().filter(|p| *p != PanelId::ThreeD) {
            let p = time_panel(id, &d);
            let axes = [Some(p.y_desc.as_str()), p.y2_desc.as_deref()];
            let on_m0 = axes.iter().flatten().any(|a| a.contains("m₀"));
            let on_tail = axes.iter().flatten().any(|a| a.contains("δ"));
            assert!(!(on_m0 && on_tail), "{id:?}: {axes:?}");
        }
    }

    #[test]
    fn panel_lists() {
        assert_eq!(PanelId::parse_list("3d,depth"), Ok(vec![PanelId::ThreeD, PanelId::Depth]));
        assert_eq!(PanelId::parse_list("all").unwrap().len(), 8);
        let e = PanelId::parse_list("3d,wings").unwrap_err();
        assert!(e.contains("\"wings\"") && e.contains("attitude"), "{e}");
    }

    #[test]
    fn pdf_renders() {
        let p = tmp("helix.pdf");
        let layout = Layout { style: Style::single_column(), panels: vec![PanelId::Depth] };
        trajectory_figure(&helix(100), "pdf", &p, &layout).expect("pdf renders");
        assert!(std::fs::read(&p).unwrap().starts_with(b"%PDF-"));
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
        let e = trajectory_figure(&traj, "empty", &p, &Layout::default()).unwrap_err();
        assert!(e.contains("no samples"), "{e}");
        assert!(!p.exists());
    }

    #[test]
    fn unknown_extension_is_an_error() {
        let p = tmp("figure.jpg");
        let e = trajectory_figure(&helix(10), "x", &p, &Layout::default()).unwrap_err();
        assert!(e.contains(".jpg") && e.contains(".pdf") && e.contains(".svg") && e.contains(".png"), "{e}");
        assert!(!p.exists());
        let e = trajectory_figure(&helix(10), "x", &tmp("noext"), &Layout::default()).unwrap_err();
        assert!(e.contains("extension"), "{e}");
    }

    #[test]
    fn unwritable_path_is_an_error_not_a_panic() {
        for ext in ["png", "svg"] {
            let p = std::env::temp_dir().join("glidefish-no-such-dir-xyz").join(format!("f.{ext}"));
            let e = trajectory_figure(&helix(10), "x", &p, &Layout::default()).unwrap_err();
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
