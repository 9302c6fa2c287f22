//! An executed mission as files: the track and the samples as CSV, and three figures — the
//! map view (planned and simulated track, stations, samples coloured by reading), depth
//! against time (planned and simulated), and the sample profile at each station (reading
//! against depth). SVG, PNG or PDF by extension ([`super::canvas`]), in the figure style of
//! [`super::style`]: single column (3.5 in) unless `--figure-width` says, legends in a strip
//! above the data.
//!
//! `glidefish mission run --out DIR` calls these; the tests below also run a hand-made plan
//! and write the figures.

use std::fmt::Write;
use std::ops::Range;
use std::path::Path;

use glidefish::mission::execute::{planned_track, MissionRun, SegmentKind};
use glidefish::mission::spec::{Plan, Point};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::Area;
use super::plot::{axis_decimals, draw_legend_wrapped, draw_title, legend_rows, tick_label, title_strip_pt, LegendEntry, Marker, ROW_PT as LEGEND_ROW_PT};
use super::style::{Style, Text as Role, GREY, INK};
use super::PALETTE;

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// The track as CSV: one row per controller tick; SI keys, angles in degrees
/// (docs/output-conventions.md).
pub fn track_csv(run: &MissionRun) -> String {
    let mut s = String::with_capacity(run.track.len() * 120 + 200);
    s.push_str("t_s,north_m,east_m,depth_m,phi_deg,theta_deg,psi_deg,speed_m_s,m0_kg,r_p1_m,tail_deg,segment\n");
    for p in &run.track {
        let _ = writeln!(
            s,
            "{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{}",
            p.t,
            p.north,
            p.east,
            p.depth,
            p.phi * DEG,
            p.theta * DEG,
            p.psi * DEG,
            p.speed,
            glidefish::units::decimal::snap(p.m0),
            glidefish::units::decimal::snap(p.r_p1),
            glidefish::units::decimal::snap(p.tail * DEG),
            p.segment
        );
    }
    s
}

/// The virtual sensor's log as CSV; `quantity` names the reading's column (with its unit).
pub fn samples_csv(run: &MissionRun, quantity: &str) -> String {
    let mut s = String::with_capacity(run.samples.len() * 110 + 200);
    let _ = writeln!(s, "t_s,north_m,east_m,depth_m,phi_deg,theta_deg,psi_deg,{quantity},outside,segment");
    for p in &run.samples {
        let _ = writeln!(s, "{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{},{}", p.t, p.north, p.east, p.depth, p.phi * DEG, p.theta * DEG, p.psi * DEG, p.reading, p.outside, p.segment);
    }
    s
}

/// The station each sample was taken at: the station of the last swim that arrived at one
/// before the sample's segment (`None` before any, or after a swim to a point).
pub fn sample_stations(run: &MissionRun) -> Vec<Option<usize>> {
    let mut at: Vec<Option<usize>> = Vec::with_capacity(run.segments.len());
    let mut current = None;
    for s in &run.segments {
        if s.kind == SegmentKind::Surface {
            current = run.arrivals.iter().find(|a| a.segment == s.index).and_then(|a| a.station);
        }
        at.push(current);
    }
    run.samples.iter().map(|p| at.get(p.segment).copied().flatten()).collect()
}

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// A colour ramp for readings (viridis anchors), `f` in [0, 1].
fn ramp(f: f64) -> RGBColor {
    const A: [(u8, u8, u8); 5] = [(68, 1, 84), (59, 82, 139), (33, 145, 140), (94, 201, 98), (253, 231, 37)];
    let f = if f.is_finite() { f.clamp(0.0, 1.0) } else { 0.0 } * 4.0;
    let i = (f.floor() as usize).min(3);
    let w = f - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + w * (b as f64 - a as f64)).round() as u8;
    RGBColor(mix(A[i].0, A[i + 1].0), mix(A[i].1, A[i + 1].1), mix(A[i].2, A[i + 1].2))
}

fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !(lo <= hi) {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-9 {
        return (lo - 0.5, hi + 0.5);
    }
    (lo, hi)
}

fn pad((lo, hi): (f64, f64), f: f64) -> (f64, f64) {
    let d = f * (hi - lo);
    (lo - d, hi + d)
}

/// Most points drawn per line (thinned evenly).
const MAX_POINTS: usize = 4000;

fn thin<T: Copy>(p: &[T]) -> Vec<T> {
    if p.len() <= MAX_POINTS {
        return p.to_vec();
    }
    let step = (p.len() - 1) as f64 / (MAX_POINTS - 1) as f64;
    (0..MAX_POINTS).map(|i| p[((i as f64 * step).round() as usize).min(p.len() - 1)]).collect()
}

/// Layout in points: the axes' label areas, the margin, the colour bar's strip.
const X_AREA_PT: f64 = 22.0;
const Y_AREA_PT: f64 = 34.0;
const MARGIN_PT: f64 = 4.0;
const BAR_PT: f64 = 52.0;

/// The style of a mission figure: single column unless `--figure-width` says.
fn style() -> Style {
    super::style::chosen_width().map(Style::new).unwrap_or_else(Style::single_column)
}

/// The reading's label from its column name: `chlorophyll_ug_L` → `chlorophyll (µg/L)`.
pub fn quantity_label(quantity: &str) -> String {
    super::axis_label(quantity)
}

/// The title strip and the legend strip (pt) of a figure `st` wide whose legend holds
/// `entries` (starting past the vertical axis's labels).
fn strips(st: &Style, title: &str, entries: &[LegendEntry]) -> (f64, f64) {
    let rows = legend_rows(st, entries, st.u(Y_AREA_PT), st.width_u() as i32 - st.u(4.0));
    (title_strip_pt(st, title, st.width_pt()), LEGEND_ROW_PT * rows as f64 + 3.0)
}

/// Title, then legend; returns the area below them.
fn head<'a>(root: &Area<'a>, st: &Style, (title_pt, legend_pt): (f64, f64), title: &str, entries: &[LegendEntry]) -> Result<Area<'a>, String> {
    let (top, rest) = root.split_vertically(st.u(title_pt));
    draw_title(&top, st, title)?;
    let (legend, body) = rest.split_vertically(st.u(legend_pt));
    draw_legend_wrapped(&legend, st, (st.u(Y_AREA_PT), st.u(1.0)), legend.dim_in_pixel().0 as i32 - st.u(4.0), entries)?;
    Ok(body)
}

/// Tick formatters for the ranges `x` and `y` (one format per axis, a true minus sign).
fn formats(x: &Range<f64>, y: &Range<f64>) -> (impl Fn(&f64) -> String, impl Fn(&f64) -> String) {
    let (dx, dy) = (axis_decimals(x, 6), axis_decimals(y, 6));
    (move |v: &f64| tick_label(*v, dx), move |v: &f64| tick_label(*v, dy))
}

/// The map view: east across, north up, equal scales; the planned track dashed, the
/// simulated solid, the stations as labelled triangles, the samples as dots coloured by
/// reading (the colour bar on the right, labelled `quantity`).
pub fn map_figure(path: &Path, title: &str, plan: &Plan, run: &MissionRun, stations: &[(String, Point)], quantity: &str) -> Result<(), String> {
    super::canvas::Format::of(path)?;
    let st = style();
    let entries = [
        LegendEntry::marker("planned", INK, Marker::Dashed),
        LegendEntry::line("simulated", PALETTE[0]),
        LegendEntry::marker("station", INK, Marker::Triangle),
        LegendEntry::marker("start, end", PALETTE[0], Marker::Circle),
    ];
    let strips = strips(&st, title, &entries);
    // a square plotting area beside the colour bar
    let plot_pt = st.width_pt() - BAR_PT - Y_AREA_PT - 2.0 * MARGIN_PT;
    let h = strips.0 + strips.1 + plot_pt + X_AREA_PT + 2.0 * MARGIN_PT;
    super::canvas::write(path, (st.width_u(), st.uu(h)), |root| {
        let body = head(root, &st, strips, title, &entries)?;
        draw_map(&body, &st, plan, run, stations, quantity)
    })
}

fn draw_map(body: &Area, st: &Style, plan: &Plan, run: &MissionRun, stations: &[(String, Point)], quantity: &str) -> Result<(), String> {
    let planned = planned_track(plan);
    let (e0, e1) = span(planned.iter().map(|p| p.east).chain(run.track.iter().map(|p| p.east)).chain(stations.iter().map(|s| s.1.east)));
    let (n0, n1) = span(planned.iter().map(|p| p.north).chain(run.track.iter().map(|p| p.north)).chain(stations.iter().map(|s| s.1.north)));
    // equal scales on the square plotting area
    let half = 0.5 * (e1 - e0).max(n1 - n0) * 1.1 + 1.0;
    let (ce, cn) = (0.5 * (e0 + e1), 0.5 * (n0 + n1));
    let (r0, r1) = span(run.samples.iter().map(|s| s.reading));
    let (main, bar) = body.split_horizontally(body.dim_in_pixel().0 as i32 - st.u(BAR_PT));
    let (xr, yr) = ((ce - half)..(ce + half), (cn - half)..(cn + half));
    let (fx, fy) = formats(&xr, &yr);
    let mut chart = ChartBuilder::on(&main)
        .margin(st.u(MARGIN_PT))
        .x_label_area_size(st.u(X_AREA_PT))
        .y_label_area_size(st.u(Y_AREA_PT))
        .build_cartesian_2d(xr, yr)
        .map_err(err)?;
    st.mesh(&mut chart.configure_mesh()).x_labels(6).y_labels(6).x_label_formatter(&fx).y_label_formatter(&fy).x_desc("east (m)").y_desc("north (m)").draw().map_err(err)?;
    chart.draw_series(DashedLineSeries::new(planned.iter().map(|p| (p.east, p.north)), st.uu(3.0), st.uu(1.8), INK.stroke_width(st.uu(0.8)))).map_err(err)?;
    let blue = PALETTE[0];
    let track: Vec<(f64, f64)> = thin(&run.track.iter().map(|p| (p.east, p.north)).collect::<Vec<_>>());
    chart.draw_series(LineSeries::new(track, blue.stroke_width(st.line()))).map_err(err)?;
    chart
        .draw_series(run.samples.iter().filter(|s| s.depth > 0.0).map(|s| Circle::new((s.east, s.north), st.u(1.2), ramp((s.reading - r0) / (r1 - r0)).filled())))
        .map_err(err)?;
    if let (Some(a), Some(b)) = (run.track.first(), run.track.last()) {
        chart.draw_series([a, b].into_iter().map(|p| Circle::new((p.east, p.north), st.u(2.5), blue.filled()))).map_err(err)?;
    }
    let coord = chart.plotting_area().as_coord_spec().clone();
    let at: Vec<(i32, i32)> = stations.iter().map(|(_, p)| coord.translate(&(p.east, p.north))).collect();
    let r = st.u(3.2);
    chart.draw_series(stations.iter().map(|(_, p)| TriangleMarker::new((p.east, p.north), r, INK.filled()))).map_err(err)?;
    // each name beside its triangle, inside the plot, at the corner that overlaps no
    // triangle and no name placed before it (the fewest, when every corner does)
    let (px, py) = chart.plotting_area().get_pixel_range();
    let mut taken: Vec<[i32; 4]> = at.iter().map(|&(x, y)| [x - r, y - r, x + r, y + r]).collect();
    let (gx, gy) = (st.u(3.5), st.u(2.5));
    for ((name, _), &(x, y)) in stations.iter().zip(&at) {
        let (w, h) = (st.text_width(name, Role::Tick), st.u(Role::Tick.pt()));
        // top-left corners: beside the triangle's four corners, then farther up and down
        let mut boxes: Vec<(i32, i32)> = Vec::new();
        for k in [1, 3, 5] {
            let dy = gy * k + if k > 1 { h } else { 0 };
            boxes.extend([(x + gx, y - dy - h), (x + gx, y + dy), (x - gx - w, y - dy - h), (x - gx - w, y + dy)]);
        }
        boxes.extend([(x - w / 2, y - r - gy - h), (x - w / 2, y + r + gy)]);
        let outside = |x0: i32, y0: i32| x0 < px.start || x0 + w > px.end || y0 < py.start || y0 + h > py.end;
        let cost = |(i, &(x0, y0)): (usize, &(i32, i32))| 100_000 * outside(x0, y0) as usize + 1000 * taken.iter().filter(|t| x0 < t[2] && t[0] < x0 + w && y0 < t[3] && t[1] < y0 + h).count() + i;
        let (i, (x0, y0)) = boxes.iter().enumerate().min_by_key(|&(i, b)| cost((i, b))).map(|(i, b)| (i, *b)).expect("candidates");
        taken.push([x0, y0, x0 + w, y0 + h]);
        if i >= 4 {
            // away from its triangle: a thin leader line to the name's nearest edge
            let end = (x.clamp(x0, x0 + w), y.clamp(y0, y0 + h));
            let area = chart.plotting_area().strip_coord_spec();
            let (ox, oy) = area.get_base_pixel();
            area.draw(&PathElement::new(vec![(x - ox, y - oy), (end.0 - ox, end.1 - oy)], GREY.stroke_width(st.uu(0.5)))).map_err(err)?;
        }
        root_text(&chart, st, name, (x0, y0), Pos::new(HPos::Left, VPos::Top))?;
    }
    colour_bar(&bar, st, r0, r1, &quantity_label(quantity))
}

/// `text` at the drawing position `at` of the chart's plotting area.
fn root_text(chart: &ChartContext<'_, SVGBackend<'_>, plotters::coord::cartesian::Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>, st: &Style, text: &str, at: (i32, i32), pos: Pos) -> Result<(), String> {
    let area = chart.plotting_area().strip_coord_spec();
    let (ox, oy) = area.get_base_pixel();
    area.draw(&Text::new(text.to_string(), (at.0 - ox, at.1 - oy), st.font(Role::Tick).pos(pos))).map_err(err)
}

fn colour_bar(area: &Area, st: &Style, lo: f64, hi: f64, quantity: &str) -> Result<(), String> {
    let yr = lo..hi;
    let (fx, fy) = formats(&(0.0..1.0), &yr);
    let mut c = ChartBuilder::on(area)
        .margin_top(st.u(MARGIN_PT))
        .margin_bottom(st.u(MARGIN_PT + X_AREA_PT))
        .margin_left(st.u(3.0))
        .margin_right(st.u(3.0))
        .right_y_label_area_size(st.u(BAR_PT - 19.0))
        .build_cartesian_2d(0.0..1.0, yr)
        .map_err(err)?;
    c.configure_mesh()
        .disable_x_mesh()
        .disable_x_axis()
        .disable_y_mesh()
        .y_labels(5)
        .axis_style(BLACK.mix(0.7).stroke_width(st.axis_line()))
        .set_all_tick_mark_size(st.u(2.0))
        .label_style(st.font(Role::Tick))
        .axis_desc_style(st.font(Role::Axis))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .y_desc(quantity)
        .draw()
        .map_err(err)?;
    let n = 64;
    c.draw_series((0..n).map(|i| {
        let a = lo + (hi - lo) * i as f64 / n as f64;
        let b = lo + (hi - lo) * (i + 1) as f64 / n as f64;
        Rectangle::new([(0.0, a), (1.0, b)], ramp((i as f64 + 0.5) / n as f64).filled())
    }))
    .map_err(err)?;
    Ok(())
}

/// Depth against time, planned (the segment ends on the plan's time line, dashed) and
/// simulated; depth increases downwards.
pub fn depth_figure(path: &Path, title: &str, plan: &Plan, run: &MissionRun) -> Result<(), String> {
    super::canvas::Format::of(path)?;
    let st = style();
    let entries = [LegendEntry::marker("planned", INK, Marker::Dashed), LegendEntry::line("simulated", PALETTE[0])];
    let strips = strips(&st, title, &entries);
    let h = strips.0 + strips.1 + 0.55 * st.width_pt();
    super::canvas::write(path, (st.width_u(), st.uu(h)), |root| {
        let body = head(root, &st, strips, title, &entries)?;
        draw_depth(&body, &st, plan, run)
    })
}

fn draw_depth(body: &Area, st: &Style, plan: &Plan, run: &MissionRun) -> Result<(), String> {
    let planned = planned_track(plan);
    let t1 = planned.last().map_or(0.0, |p| p.t).max(run.duration).max(1e-9);
    let (d0, d1) = pad(span(planned.iter().map(|p| p.depth).chain(run.track.iter().map(|p| p.depth)).chain(std::iter::once(0.0))), 0.05);
    let (fx, fy) = formats(&(0.0..t1), &(d0..d1));
    let mut chart = ChartBuilder::on(body)
        .margin(st.u(MARGIN_PT))
        .margin_right(st.u(10.0))
        .x_label_area_size(st.u(X_AREA_PT))
        .y_label_area_size(st.u(Y_AREA_PT))
        .build_cartesian_2d(0.0..t1, d1..d0)
        .map_err(err)?;
    st.mesh(&mut chart.configure_mesh()).x_labels(6).y_labels(6).x_label_formatter(&fx).y_label_formatter(&fy).x_desc("time t (s)").y_desc("depth z (m)").draw().map_err(err)?;
    chart.draw_series(DashedLineSeries::new(planned.iter().map(|p| (p.t, p.depth)), st.uu(3.0), st.uu(1.8), INK.stroke_width(st.uu(0.8)))).map_err(err)?;
    let track: Vec<(f64, f64)> = thin(&run.track.iter().map(|p| (p.t, p.depth)).collect::<Vec<_>>());
    chart.draw_series(LineSeries::new(track, PALETTE[0].stroke_width(st.line()))).map_err(err)?;
    Ok(())
}

/// The sample profile at each station: reading against depth (down), one colour per station
/// (samples taken away from any station under "en route").
pub fn profile_figure(path: &Path, title: &str, run: &MissionRun, stations: &[(String, Point)], quantity: &str) -> Result<(), String> {
    super::canvas::Format::of(path)?;
    if !run.samples.iter().any(|s| s.depth > 0.0) {
        return Err(format!("cannot plot {}: no samples under water", path.display()));
    }
    let st = style();
    let at = sample_stations(run);
    let under: Vec<(usize, Option<usize>)> = run.samples.iter().enumerate().filter(|(_, s)| s.depth > 0.0).map(|(i, _)| (i, at[i])).collect();
    let mut groups: Vec<Option<usize>> = under.iter().map(|g| g.1).collect();
    groups.sort();
    groups.dedup();
    let names: Vec<String> = groups
        .iter()
        .map(|g| match g {
            Some(s) => stations.get(*s).map_or_else(|| format!("station {s}"), |st| st.0.clone()),
            None => "en route".to_string(),
        })
        .collect();
    let entries: Vec<LegendEntry> = names.iter().enumerate().map(|(k, n)| LegendEntry::marker(n, PALETTE[k % PALETTE.len()], Marker::Circle)).collect();
    let strips = strips(&st, title, &entries);
    let h = strips.0 + strips.1 + 0.8 * st.width_pt();
    super::canvas::write(path, (st.width_u(), st.uu(h)), |root| {
        let body = head(root, &st, strips, title, &entries)?;
        draw_profile(&body, &st, run, &under, &groups, quantity)
    })
}

fn draw_profile(body: &Area, st: &Style, run: &MissionRun, under: &[(usize, Option<usize>)], groups: &[Option<usize>], quantity: &str) -> Result<(), String> {
    let (r0, r1) = pad(span(under.iter().map(|&(i, _)| run.samples[i].reading)), 0.05);
    let (d0, d1) = pad(span(under.iter().map(|&(i, _)| run.samples[i].depth).chain(std::iter::once(0.0))), 0.05);
    let (fx, fy) = formats(&(r0..r1), &(d0..d1));
    let mut chart = ChartBuilder::on(body)
        .margin(st.u(MARGIN_PT))
        .margin_right(st.u(10.0))
        .x_label_area_size(st.u(X_AREA_PT))
        .y_label_area_size(st.u(Y_AREA_PT))
        .build_cartesian_2d(r0..r1, d1..d0)
        .map_err(err)?;
    st.mesh(&mut chart.configure_mesh()).x_labels(6).y_labels(6).x_label_formatter(&fx).y_label_formatter(&fy).x_desc(quantity_label(quantity)).y_desc("depth z (m)").draw().map_err(err)?;
    for (k, g) in groups.iter().enumerate() {
        let c = PALETTE[k % PALETTE.len()];
        let pts: Vec<(f64, f64)> = under.iter().filter(|u| u.1 == *g).map(|&(i, _)| (run.samples[i].reading, run.samples[i].depth)).collect();
        chart.draw_series(thin(&pts).into_iter().map(|p| Circle::new(p, st.u(1.2), c.filled()))).map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glidefish::dynamics::{Controls, Model};
    use glidefish::equilibrium::{glide, spiral, NewtonOptions};
    use glidefish::mission::execute::{execute, Environment, ExecuteOptions};
    use glidefish::mission::field::{Bloom, Field};
    use glidefish::mission::spec::{EnergyUse, Motion, Segment};

    fn seg(motion: Motion, start: Point, start_depth: f64, end: Point, end_depth: f64, duration: f64) -> Segment {
        Segment { leg: 0, motion, start, start_depth, end, end_depth, duration, energy: EnergyUse::default() }
    }

    /// Two stations: swim to A, a yo towards B, swim to B, a spiral there, swim home.
    fn mission() -> (Plan, Vec<(String, Point)>) {
        let v = glidefish::vehicle::builtin::load("grace").unwrap();
        let m = Model::new(&v);
        let (a, b) = (Point::new(20.0, 0.0), Point::new(40.0, 25.0));
        let dive = Controls::new(0.04, 0.005, 0.0);
        let climb = Controls::new(-0.04, -0.005, 0.0);
        let gd = glide::solve(&m, dive, None, &NewtonOptions::default()).unwrap();
        let gu = glide::solve(&m, climb, None, &NewtonOptions::default()).unwrap();
        let h = a.bearing_to(&b);
        let at = |p: Point, d: f64| Point::new(p.north + d * h.cos(), p.east + d * h.sin());
        let t_d = 4.0 / gd.vertical_speed;
        let t_u = 4.0 / -gu.vertical_speed;
        let p1 = at(a, gd.horizontal_speed * t_d);
        let p2 = at(p1, gu.horizontal_speed * t_u);
        let su = Controls::new(0.03, 0.006, 45f64.to_radians());
        let sp = spiral::solve(&m, su, None, &NewtonOptions::default()).unwrap();
        let segments = vec![
            seg(Motion::Surface { speed: 0.2, heading: 0.0 }, Point::new(0.0, 0.0), 0.0, a, 0.0, 100.0),
            seg(Motion::Glide { controls: dive, heading: h, from: 0.0, to: 4.0 }, a, 0.0, p1, 4.0, t_d),
            seg(Motion::Transition { from: dive, to: climb }, p1, 4.0, p1, 4.0, 39.5),
            seg(Motion::Glide { controls: climb, heading: h, from: 4.0, to: 0.0 }, p1, 4.0, p2, 0.0, t_u),
            seg(Motion::Surface { speed: 0.2, heading: h }, p2, 0.0, b, 0.0, p2.distance(&b) / 0.2),
            seg(Motion::Transition { from: climb, to: su }, b, 0.0, b, 0.0, 40.0),
            seg(Motion::Spiral { controls: su, from: 0.0, to: 4.0 }, b, 0.0, b, 4.0, 4.0 / sp.vertical_speed),
            seg(Motion::Transition { from: su, to: Controls::new(-0.03, -0.006, 45f64.to_radians()) }, b, 4.0, b, 4.0, 35.0),
            seg(Motion::Spiral { controls: Controls::new(-0.03, -0.006, 45f64.to_radians()), from: 4.0, to: 0.0 }, b, 4.0, b, 0.0, 4.0 / sp.vertical_speed),
            seg(Motion::Surface { speed: 0.2, heading: 0.0 }, b, 0.0, Point::new(0.0, 0.0), 0.0, b.distance(&Point::new(0.0, 0.0)) / 0.2),
        ];
        let duration = segments.iter().map(|s| s.duration).sum();
        let plan = Plan { segments, duration, travel: 0.0, energy: EnergyUse::default() };
        (plan, vec![("A".into(), a), ("B".into(), b)])
    }

    #[test]
    fn a_hand_made_mission_renders_its_csv_and_figures() {
        let v = glidefish::vehicle::builtin::load("grace").unwrap();
        let (plan, stations) = mission();
        let env = Environment {
            current: glidefish::sim::current::Current::uniform([0.0, 0.02, 0.0]).unwrap(),
            stations: stations.iter().map(|s| s.1).collect(),
            field: Some(Field::Bloom(Bloom::wintergreen(Point::new(30.0, 10.0)))),
            ..Default::default()
        };
        let run = execute(&v, &plan, &env, &ExecuteOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        let dir = std::env::var_os("GLIDEFISH_MISSION_FIGURES").map(std::path::PathBuf::from).unwrap_or_else(|| std::env::temp_dir().join(format!("glidefish-mission-{}", std::process::id())));
        std::fs::create_dir_all(&dir).unwrap();
        let q = "chlorophyll (µg/L)";
        for ext in ["png", "svg"] {
            map_figure(&dir.join(format!("map.{ext}")), "Mission: map view", &plan, &run, &stations, q).unwrap();
            depth_figure(&dir.join(format!("depth.{ext}")), "Mission: depth against time", &plan, &run).unwrap();
            profile_figure(&dir.join(format!("profile.{ext}")), "Mission: sample profiles", &run, &stations, q).unwrap();
        }
        for f in ["map.png", "depth.png", "profile.png", "map.svg"] {
            assert!(std::fs::metadata(dir.join(f)).unwrap().len() > 1000, "{f}");
        }
        let csv = track_csv(&run);
        assert_eq!(csv.lines().count(), run.track.len() + 1);
        assert!(csv.starts_with("t_s,north_m,east_m,depth_m,phi_deg,theta_deg,psi_deg,speed_m_s,m0_kg,r_p1_m,tail_deg,segment\n0.0,"));
        let s = samples_csv(&run, "chlorophyll_ug_L");
        assert_eq!(s.lines().count(), run.samples.len() + 1);
        // the spiral's samples are at station B, the yo's at A
        let at = sample_stations(&run);
        let seg_of = |k: usize| run.samples.iter().zip(&at).find(|(p, _)| p.segment == k).map(|(_, s)| *s);
        assert_eq!(seg_of(1), Some(Some(0)));
        assert_eq!(seg_of(6), Some(Some(1)));
        if std::env::var_os("GLIDEFISH_MISSION_FIGURES").is_none() {
            std::fs::remove_dir_all(&dir).unwrap();
        }
    }
}
