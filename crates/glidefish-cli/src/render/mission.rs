//! An executed mission as files: the track and the samples as CSV, and three figures — the
//! map view (planned and simulated track, stations, samples coloured by reading), depth
//! against time (planned and simulated), and the sample profile at each station (reading
//! against depth). SVG or PNG by extension, written atomically, text in the embedded font.
//!
//! `glidefish mission run` (wired after issue 14's parts merge) calls these; until then the
//! tests below run a hand-made plan and write the figures.


use std::fmt::Write;
use std::path::Path;

use glidefish::mission::execute::{planned_track, MissionRun, SegmentKind};
use glidefish::mission::spec::{Plan, Point};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::plot::FONT;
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

/// Render with `$draw(&root, args…)` into the format `$path`'s extension names (laid out in
/// pixels of 1/96 in, [`super::canvas::write_px`]).
macro_rules! render_both {
    ($path:expr, $size:expr, $draw:ident ( $($arg:expr),* )) => {{
        super::canvas::write_px($path, $size, |root| $draw(root, $($arg),*))
    }};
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

/// The map view: east across, north up, equal scales; the planned track dashed, the
/// simulated solid, the stations as labelled triangles, the samples as dots coloured by
/// reading (the colour bar on the right, labelled `quantity`).
pub fn map_figure(path: &Path, title: &str, plan: &Plan, run: &MissionRun, stations: &[(String, Point)], quantity: &str) -> Result<(), String> {
    render_both!(path, (1200, 1000), draw_map(title, plan, run, stations, quantity))
}

fn draw_map<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, title: &str, plan: &Plan, run: &MissionRun, stations: &[(String, Point)], quantity: &str) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let planned = planned_track(plan);
    let (e0, e1) = span(planned.iter().map(|p| p.east).chain(run.track.iter().map(|p| p.east)).chain(stations.iter().map(|s| s.1.east)));
    let (n0, n1) = span(planned.iter().map(|p| p.north).chain(run.track.iter().map(|p| p.north)).chain(stations.iter().map(|s| s.1.north)));
    // equal scales in a 900 × 900 plot area
    let half = 0.5 * (e1 - e0).max(n1 - n0) * 1.1 + 1.0;
    let (ce, cn) = (0.5 * (e0 + e1), 0.5 * (n0 + n1));
    let (r0, r1) = span(run.samples.iter().map(|s| s.reading));
    {
        root.fill(&WHITE).map_err(err)?;
        let (main, bar) = root.split_horizontally(1000);
        let mut chart = ChartBuilder::on(&main)
            .caption(title, (FONT, 24))
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(ce - half..ce + half, cn - half..cn + half)
            .map_err(err)?;
        chart.configure_mesh().x_desc("east (m)").y_desc("north (m)").label_style((FONT, 15)).axis_desc_style((FONT, 17)).draw().map_err(err)?;
        let grey = RGBColor(120, 120, 120);
        chart
            .draw_series(DashedLineSeries::new(planned.iter().map(|p| (p.east, p.north)), 8, 5, grey.stroke_width(2)))
            .map_err(err)?
            .label("planned")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(2)));
        let blue = PALETTE[0];
        let track: Vec<(f64, f64)> = thin(&run.track.iter().map(|p| (p.east, p.north)).collect::<Vec<_>>());
        chart.draw_series(LineSeries::new(track, blue.stroke_width(2))).map_err(err)?.label("simulated").legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], blue.stroke_width(2)));
        chart
            .draw_series(run.samples.iter().filter(|s| s.depth > 0.0).map(|s| Circle::new((s.east, s.north), 3, ramp((s.reading - r0) / (r1 - r0)).filled())))
            .map_err(err)?;
        for (name, p) in stations {
            chart.draw_series(std::iter::once(TriangleMarker::new((p.east, p.north), 9, BLACK.filled()))).map_err(err)?;
            chart.draw_series(std::iter::once(Text::new(name.clone(), (p.east, p.north), (FONT, 16).into_font()))).map_err(err)?;
        }
        if let (Some(a), Some(b)) = (run.track.first(), run.track.last()) {
            chart.draw_series([(a, "start"), (b, "end")].into_iter().map(|(p, _)| Circle::new((p.east, p.north), 6, blue.filled()))).map_err(err)?;
        }
        chart.configure_series_labels().position(SeriesLabelPosition::UpperLeft).background_style(WHITE.mix(0.85)).border_style(BLACK).label_font((FONT, 14)).draw().map_err(err)?;
        colour_bar(&bar, r0, r1, quantity)
    }
}

fn colour_bar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, lo: f64, hi: f64, quantity: &str) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let mut c = ChartBuilder::on(area).margin_top(80).margin_bottom(70).margin_right(10).y_label_area_size(90).build_cartesian_2d(0.0..1.0, lo..hi).map_err(err)?;
    c.configure_mesh().disable_x_mesh().disable_x_axis().disable_y_mesh().y_desc(quantity).label_style((FONT, 14)).axis_desc_style((FONT, 15)).draw().map_err(err)?;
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
    render_both!(path, (1100, 600), draw_depth(title, plan, run))
}

fn draw_depth<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, title: &str, plan: &Plan, run: &MissionRun) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let planned = planned_track(plan);
    let t1 = planned.last().map_or(0.0, |p| p.t).max(run.duration).max(1e-9);
    let (d0, d1) = pad(span(planned.iter().map(|p| p.depth).chain(run.track.iter().map(|p| p.depth)).chain(std::iter::once(0.0))), 0.05);
    {
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(root).caption(title, (FONT, 24)).margin(20).x_label_area_size(50).y_label_area_size(70).build_cartesian_2d(0.0..t1, d1..d0).map_err(err)?;
        chart.configure_mesh().x_desc("t (s)").y_desc("depth (m)").label_style((FONT, 15)).axis_desc_style((FONT, 17)).draw().map_err(err)?;
        let grey = RGBColor(120, 120, 120);
        chart
            .draw_series(DashedLineSeries::new(planned.iter().map(|p| (p.t, p.depth)), 8, 5, grey.stroke_width(2)))
            .map_err(err)?
            .label("planned")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(2)));
        let blue = PALETTE[0];
        let track: Vec<(f64, f64)> = thin(&run.track.iter().map(|p| (p.t, p.depth)).collect::<Vec<_>>());
        chart.draw_series(LineSeries::new(track, blue.stroke_width(2))).map_err(err)?.label("simulated").legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], blue.stroke_width(2)));
        chart.configure_series_labels().position(SeriesLabelPosition::LowerRight).background_style(WHITE.mix(0.85)).border_style(BLACK).label_font((FONT, 14)).draw().map_err(err)?;
        Ok(())
    }
}

/// The sample profile at each station: reading against depth (down), one colour per station
/// (samples taken away from any station under "en route").
pub fn profile_figure(path: &Path, title: &str, run: &MissionRun, stations: &[(String, Point)], quantity: &str) -> Result<(), String> {
    if !run.samples.iter().any(|s| s.depth > 0.0) {
        return Err(format!("cannot plot {}: no samples under water", path.display()));
    }
    render_both!(path, (800, 900), draw_profile(title, run, stations, quantity))
}

fn draw_profile<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, title: &str, run: &MissionRun, stations: &[(String, Point)], quantity: &str) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let at = sample_stations(run);
    let under: Vec<(usize, Option<usize>)> = run.samples.iter().enumerate().filter(|(_, s)| s.depth > 0.0).map(|(i, _)| (i, at[i])).collect();
    let (r0, r1) = pad(span(under.iter().map(|&(i, _)| run.samples[i].reading)), 0.05);
    let (d0, d1) = pad(span(under.iter().map(|&(i, _)| run.samples[i].depth).chain(std::iter::once(0.0))), 0.05);
    let mut groups: Vec<Option<usize>> = under.iter().map(|g| g.1).collect();
    groups.sort();
    groups.dedup();
    {
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(root).caption(title, (FONT, 24)).margin(20).x_label_area_size(50).y_label_area_size(70).build_cartesian_2d(r0..r1, d1..d0).map_err(err)?;
        chart.configure_mesh().x_desc(quantity).y_desc("depth (m)").label_style((FONT, 15)).axis_desc_style((FONT, 17)).draw().map_err(err)?;
        for (k, g) in groups.iter().enumerate() {
            let c = PALETTE[k % PALETTE.len()];
            let label = match g {
                Some(s) => stations.get(*s).map_or_else(|| format!("station {s}"), |st| st.0.clone()),
                None => "en route".to_string(),
            };
            let pts: Vec<(f64, f64)> = under.iter().filter(|u| u.1 == *g).map(|&(i, _)| (run.samples[i].reading, run.samples[i].depth)).collect();
            chart
                .draw_series(thin(&pts).into_iter().map(|p| Circle::new(p, 3, c.filled())))
                .map_err(err)?
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, c.filled()));
        }
        chart.configure_series_labels().position(SeriesLabelPosition::UpperRight).background_style(WHITE.mix(0.85)).border_style(BLACK).label_font((FONT, 14)).draw().map_err(err)?;
        Ok(())
    }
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
