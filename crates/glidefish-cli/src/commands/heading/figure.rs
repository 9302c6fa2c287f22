//! The figures of heading runs (`heading run --plot`, Figs 7.1–7.7 of `reproduce figures`):
//! yaw, tail angle and sideslip against time, and the top view y against x, each a chart of
//! its own in one stacked figure (SVG, PNG or PDF; [`crate::render::lines`]).

use std::path::Path;

use glidefish::dynamics::derived;
use glidefish::heading::run::HeadingOutcome;

use crate::render::lines::{Panel, Series};

/// One chart: its axes' labels and curves; `time` charts run over t ∈ [0, t_end], the others
/// (the top view) follow the data with equal scales on both axes.
pub struct Chart {
    pub x_label: String,
    pub panel: Panel,
    pub time: Option<f64>,
}

/// Yaw ψ (deg) against t.
pub fn yaw(o: &HeadingOutcome) -> Vec<(f64, f64)> {
    o.trajectory.samples.iter().zip(&o.yaw_error).map(|(s, e)| (s.t, e.to_degrees())).collect()
}

/// The tail angle acting (deg) against t.
pub fn tail(o: &HeadingOutcome) -> Vec<(f64, f64)> {
    o.trajectory.samples.iter().map(|s| (s.t, s.controls.tail.to_degrees())).collect()
}

/// The sideslip β (deg) against t.
pub fn sideslip(o: &HeadingOutcome) -> Vec<(f64, f64)> {
    o.trajectory.samples.iter().map(|s| (s.t, derived(&s.state).beta.to_degrees())).collect()
}

/// The top view: (x, y) in m.
pub fn path(o: &HeadingOutcome) -> Vec<(f64, f64)> {
    o.trajectory.samples.iter().map(|s| (s.state[0], s.state[1])).collect()
}

/// The three time charts (yaw error, tail, sideslip) of `runs` (label, outcome).
pub fn time_charts(runs: &[(String, &HeadingOutcome)], t_end: f64) -> Vec<Chart> {
    let mk = |y: &str, f: &dyn Fn(&HeadingOutcome) -> Vec<(f64, f64)>| Chart {
        x_label: "t (s)".into(),
        panel: Panel { y_label: y.into(), series: runs.iter().map(|(l, o)| Series { label: l.clone(), points: f(o) }).collect() },
        time: Some(t_end),
    };
    vec![mk("yaw error ψ − r (deg)", &yaw), mk("tail angle δ (deg)", &tail), mk("sideslip β (deg)", &sideslip)]
}

/// The top-view chart of `runs`.
pub fn top_view(runs: &[(String, &HeadingOutcome)]) -> Chart {
    Chart { x_label: "x (m)".into(), panel: Panel { y_label: "y (m)".into(), series: runs.iter().map(|(l, o)| Series { label: l.clone(), points: path(o) }).collect() }, time: None }
}

/// Draw `charts` top to bottom into `path` (.svg, .png or .pdf) under `title`.
pub fn draw(file: &Path, title: &str, charts: &[Chart]) -> Result<(), String> {
    use crate::render::lines::{draw_charts, Chart as LineChart, XRange};
    let charts: Vec<LineChart> = charts
        .iter()
        .map(|c| LineChart { x_label: &c.x_label, panel: &c.panel, x: c.time.map_or(XRange::EqualScale, |t| XRange::Span(0.0, t.max(1e-9))), markers: false })
        .collect();
    draw_charts(file, title, &charts)
}
