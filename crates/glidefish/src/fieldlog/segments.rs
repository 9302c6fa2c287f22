//! Steady-segment detection: the stretches of a log where the logged controls are constant
//! and the motion has settled into a steady glide or spiral.
//!
//! 1. **Runs.** Consecutive rows below `surface_depth` whose controls equal the run's first
//!    row's within the tolerances (`m0_tolerance`, `r_p1_tolerance`, `tail_tolerance`).
//! 2. **Windows.** Each run is cut into windows of `window` seconds (from the run's end
//!    backwards, so the last window is whole). A window's statistics are the means of pitch
//!    and roll and the least-squares slopes of depth and (unwrapped) yaw against time.
//! 3. **Settling.** From the run's last window backwards, a window joins the segment while each
//!    of its four statistics is within its band (`pitch_band`, `roll_band`, `depth_rate_band`,
//!    `yaw_rate_band`) of the mean over the windows already in. The first window that is not
//!    is the transient: the segment starts after it.
//! 4. **Kind.** |yaw rate| ≥ `spiral_yaw_rate`: a spiral, else a glide; down or up by the sign
//!    of the depth rate. A segment whose |depth rate| is below `min_depth_rate` (a hold) or
//!    that lasts less than `min_duration` is dropped.
//!
//! Per segment: pitch and roll mean and standard deviation over its rows; depth and yaw rate
//! as the least-squares slope over the whole segment, with the standard deviation of the
//! windows' slopes; each also with the standard error of its mean (std/√n, n rows for the
//! angles and n windows for the rates). Where GPS fixes bracket the segment (the last fix at or
//! before its start and the first at or after its end), the horizontal speed is the geodesic
//! distance between the two fixes (WGS84, Karney's algorithm via `geographiclib-rs`) over the
//! time between them: a mean over everything the vehicle did between the fixes.

use geographiclib_rs::{Geodesic, InverseGeodesic};

use super::import::{FieldLog, LogRow};
use crate::dynamics::Controls;
use crate::identify::MotionKind;

/// Thresholds of the detector (SI). The defaults suit a Grace-sized glider logging at
/// about 1 Hz with attitude noise of a fraction of a degree (docs/field-log.md says why).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DetectorOptions {
    /// Shortest steady segment (s); default 40 s (four windows).
    pub min_duration: f64,
    /// Window length (s); default 10 s.
    pub window: f64,
    /// Default 1.5° (rad).
    pub pitch_band: f64,
    /// Default 1.5° (rad).
    pub roll_band: f64,
    /// Default 0.01 m/s.
    pub depth_rate_band: f64,
    /// Default 0.01 rad/s (0.57°/s).
    pub yaw_rate_band: f64,
    /// |yaw rate| from which a segment is a spiral; default 0.03 rad/s (1.7°/s).
    pub spiral_yaw_rate: f64,
    /// Smallest |depth rate| of a glide or spiral; default 0.01 m/s.
    pub min_depth_rate: f64,
    /// Rows shallower than this are at the surface, in no segment; default 0.3 m.
    pub surface_depth: f64,
    /// Default 0.5 g (kg).
    pub m0_tolerance: f64,
    /// Default 0.5 mm (m).
    pub r_p1_tolerance: f64,
    /// Default 0.5° (rad).
    pub tail_tolerance: f64,
}

impl Default for DetectorOptions {
    fn default() -> Self {
        DetectorOptions {
            min_duration: 40.0,
            window: 10.0,
            pitch_band: 1.5f64.to_radians(),
            roll_band: 1.5f64.to_radians(),
            depth_rate_band: 0.01,
            yaw_rate_band: 0.01,
            spiral_yaw_rate: 0.03,
            min_depth_rate: 0.01,
            surface_depth: 0.3,
            m0_tolerance: 0.5e-3,
            r_p1_tolerance: 0.5e-3,
            tail_tolerance: 0.5f64.to_radians(),
        }
    }
}

/// What a segment is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum SegmentKind {
    GlideDown,
    GlideUp,
    SpiralDown,
    SpiralUp,
}

impl SegmentKind {
    pub fn as_str(self) -> &'static str {
        match self {
            SegmentKind::GlideDown => "glide down",
            SegmentKind::GlideUp => "glide up",
            SegmentKind::SpiralDown => "spiral down",
            SegmentKind::SpiralUp => "spiral up",
        }
    }

    /// The steady motion the model compares it with.
    pub fn motion(self) -> MotionKind {
        match self {
            SegmentKind::GlideDown | SegmentKind::GlideUp => MotionKind::Glide,
            _ => MotionKind::Spiral,
        }
    }
}

/// Mean, standard deviation and standard error of the mean of a logged quantity (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Stat {
    pub mean: f64,
    pub std: f64,
    /// std/√n.
    pub sem: f64,
}

/// Horizontal travel between the GPS fixes that bracket a segment.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FixTravel {
    #[cfg_attr(feature = "serde", serde(rename = "t_from_s"))]
    pub t_from: f64,
    #[cfg_attr(feature = "serde", serde(rename = "t_to_s"))]
    pub t_to: f64,
    /// Geodesic distance (m).
    #[cfg_attr(feature = "serde", serde(rename = "distance_m"))]
    pub distance: f64,
    /// distance / (t_to − t_from) (m/s).
    #[cfg_attr(feature = "serde", serde(rename = "speed_m_s"))]
    pub speed: f64,
}

/// A steady segment of the log.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Segment {
    /// 1-based, in time order.
    pub index: usize,
    pub kind: SegmentKind,
    #[cfg_attr(feature = "serde", serde(rename = "t_start_s"))]
    pub t_start: f64,
    #[cfg_attr(feature = "serde", serde(rename = "t_end_s"))]
    pub t_end: f64,
    /// CSV lines of the first and last row.
    pub line_start: usize,
    pub line_end: usize,
    pub samples: usize,
    pub windows: usize,
    #[cfg_attr(feature = "serde", serde(rename = "depth_start_m"))]
    pub depth_start: f64,
    #[cfg_attr(feature = "serde", serde(rename = "depth_end_m"))]
    pub depth_end: f64,
    /// The logged controls (those of the segment's first row).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub controls: Controls,
    #[cfg_attr(feature = "serde", serde(rename = "m0_kg"))]
    pub m0: f64,
    #[cfg_attr(feature = "serde", serde(rename = "r_p1_m"))]
    pub r_p1: f64,
    #[cfg_attr(feature = "serde", serde(rename = "tail_rad"))]
    pub tail: f64,
    #[cfg_attr(feature = "serde", serde(rename = "pitch_rad"))]
    pub pitch: Stat,
    #[cfg_attr(feature = "serde", serde(rename = "roll_rad"))]
    pub roll: Stat,
    /// Positive descending (m/s).
    #[cfg_attr(feature = "serde", serde(rename = "depth_rate_m_s"))]
    pub depth_rate: Stat,
    #[cfg_attr(feature = "serde", serde(rename = "yaw_rate_rad_s"))]
    pub yaw_rate: Stat,
    pub fixes: Option<FixTravel>,
}

impl Segment {
    pub fn duration(&self) -> f64 {
        self.t_end - self.t_start
    }
}

fn same_controls(a: &Controls, b: &Controls, o: &DetectorOptions) -> bool {
    (a.m0 - b.m0).abs() <= o.m0_tolerance && (a.r_p1 - b.r_p1).abs() <= o.r_p1_tolerance && (a.tail - b.tail).abs() <= o.tail_tolerance
}

/// The least-squares slope of y against t (NaN with fewer than two distinct times).
fn slope(rows: &[LogRow], y: impl Fn(&LogRow) -> f64) -> f64 {
    let n = rows.len() as f64;
    let tm = rows.iter().map(|r| r.t).sum::<f64>() / n;
    let ym = rows.iter().map(&y).sum::<f64>() / n;
    let (mut sty, mut stt) = (0.0, 0.0);
    for r in rows {
        sty += (r.t - tm) * (y(r) - ym);
        stt += (r.t - tm) * (r.t - tm);
    }
    if stt > 0.0 {
        sty / stt
    } else {
        f64::NAN
    }
}

fn stat(values: &[f64]) -> Stat {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = if values.len() > 1 { values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0) } else { 0.0 };
    Stat { mean, std: var.sqrt(), sem: var.sqrt() / n.sqrt() }
}

/// A window's (pitch, roll, depth rate, yaw rate).
fn window_stats(rows: &[LogRow]) -> [f64; 4] {
    let n = rows.len() as f64;
    [rows.iter().map(|r| r.pitch).sum::<f64>() / n, rows.iter().map(|r| r.roll).sum::<f64>() / n, slope(rows, |r| r.depth), slope(rows, |r| r.yaw)]
}

/// The steady segments of `log`.
pub fn detect(log: &FieldLog, opts: &DetectorOptions) -> Vec<Segment> {
    let rows = &log.rows;
    let mut segments = Vec::new();
    let mut i = 0;
    while i < rows.len() {
        let Some(u) = rows[i].controls.filter(|_| rows[i].depth >= opts.surface_depth) else {
            i += 1;
            continue;
        };
        let mut j = i + 1;
        while j < rows.len() && rows[j].depth >= opts.surface_depth && rows[j].controls.is_some_and(|c| same_controls(&c, &u, opts)) {
            j += 1;
        }
        if let Some(s) = settled(&rows[i..j], u, opts) {
            segments.push(s);
        }
        i = j;
    }
    for (k, s) in segments.iter_mut().enumerate() {
        s.index = k + 1;
        s.fixes = bracket(log, s.t_start, s.t_end);
    }
    segments
}

/// The settled tail of one run of constant controls, as a segment.
fn settled(run: &[LogRow], u: Controls, opts: &DetectorOptions) -> Option<Segment> {
    let t_end = run.last()?.t;
    if t_end - run[0].t < opts.min_duration {
        return None;
    }
    // windows from the end backwards: rows with t in (t_end − (k+1)w, t_end − kw]
    let mut windows: Vec<&[LogRow]> = Vec::new();
    let mut hi = run.len();
    let mut k = 1.0;
    while hi > 0 {
        let edge = t_end - k * opts.window;
        let lo = run[..hi].iter().rposition(|r| r.t <= edge).map_or(0, |p| p + 1);
        if run[lo].t - edge > 0.5 * opts.window && lo == 0 {
            break; // a partial window at the run's start: part of the transient
        }
        if hi - lo >= 3 {
            windows.push(&run[lo..hi]);
        } else {
            break; // a gap in the log: the segment does not reach across it
        }
        hi = lo;
        k += 1.0;
    }
    let bands = [opts.pitch_band, opts.roll_band, opts.depth_rate_band, opts.yaw_rate_band];
    let mut sum = [0.0; 4];
    let mut taken = 0;
    for w in &windows {
        let s = window_stats(w);
        if taken > 0 && (0..4).any(|q| !((s[q] - sum[q] / taken as f64).abs() <= bands[q])) {
            break;
        }
        for q in 0..4 {
            sum[q] += s[q];
        }
        taken += 1;
    }
    if taken == 0 {
        return None;
    }
    let first = windows[taken - 1];
    let start = run.len() - windows[..taken].iter().map(|w| w.len()).sum::<usize>();
    debug_assert_eq!(first.as_ptr(), run[start..].as_ptr());
    let seg = &run[start..];
    let duration = seg.last()?.t - seg[0].t;
    if duration < opts.min_duration {
        return None;
    }
    let per_window: Vec<[f64; 4]> = windows[..taken].iter().map(|w| window_stats(w)).collect();
    let rate_stat = |q: usize, whole: f64| {
        let s = stat(&per_window.iter().map(|w| w[q]).collect::<Vec<_>>());
        Stat { mean: whole, ..s }
    };
    let depth_rate = rate_stat(2, slope(seg, |r| r.depth));
    let yaw_rate = rate_stat(3, slope(seg, |r| r.yaw));
    if !(depth_rate.mean.abs() >= opts.min_depth_rate) {
        return None;
    }
    let down = depth_rate.mean > 0.0;
    let kind = match (yaw_rate.mean.abs() >= opts.spiral_yaw_rate, down) {
        (false, true) => SegmentKind::GlideDown,
        (false, false) => SegmentKind::GlideUp,
        (true, true) => SegmentKind::SpiralDown,
        (true, false) => SegmentKind::SpiralUp,
    };
    let last = seg.last()?;
    Some(Segment {
        index: 0,
        kind,
        t_start: seg[0].t,
        t_end: last.t,
        line_start: seg[0].line,
        line_end: last.line,
        samples: seg.len(),
        windows: taken,
        depth_start: seg[0].depth,
        depth_end: last.depth,
        controls: u,
        m0: u.m0,
        r_p1: u.r_p1,
        tail: u.tail,
        pitch: stat(&seg.iter().map(|r| r.pitch).collect::<Vec<_>>()),
        roll: stat(&seg.iter().map(|r| r.roll).collect::<Vec<_>>()),
        depth_rate,
        yaw_rate,
        fixes: None,
    })
}

/// The travel between the last fix at or before `t0` and the first at or after `t1`.
fn bracket(log: &FieldLog, t0: f64, t1: f64) -> Option<FixTravel> {
    let before = log.fixes().filter(|r| r.t <= t0).last()?;
    let after = log.fixes().find(|r| r.t >= t1)?;
    let ((la1, lo1), (la2, lo2)) = (before.fix?, after.fix?);
    let distance = geodesic_distance(la1, lo1, la2, lo2);
    let dt = after.t - before.t;
    Some(FixTravel { t_from: before.t, t_to: after.t, distance, speed: distance / dt })
}

/// The geodesic distance (m) between two WGS84 points given in degrees (Karney).
pub fn geodesic_distance(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> f64 {
    let s12: f64 = Geodesic::wgs84().inverse(lat1, lon1, lat2, lon2);
    s12
}
