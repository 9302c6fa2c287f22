//! Samples per depth bin: the sensor rate times the time a leg spends in each bin of
//! `SensorSpec::depth_bin`, the depth taken as linear in time over each segment.

use super::LegSummary;
use crate::mission::spec::{Motion, Plan, Segment, SensorSpec};

/// One depth bin: [top, bottom) m, the time spent in it (s) and the samples logged there.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DepthBin {
    pub top: f64,
    pub bottom: f64,
    pub time: f64,
    /// ⌊rate × time⌋.
    pub samples: u64,
}

/// The depth bins of one sampling leg (a yo or a spiral).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DepthBins {
    pub leg: usize,
    pub station: Option<usize>,
    pub bins: Vec<DepthBin>,
}

impl DepthBins {
    pub fn samples(&self) -> u64 {
        self.bins.iter().map(|b| b.samples).sum()
    }
}

/// Whether the sensor logs during this segment (under water: glides, spirals, transitions
/// off the surface).
fn under_water(s: &Segment) -> bool {
    match s.motion {
        Motion::Glide { .. } | Motion::Spiral { .. } => true,
        Motion::Transition { .. } => s.start_depth > 0.0 || s.end_depth > 0.0,
        Motion::Surface { .. } | Motion::Hold => false,
    }
}

/// The time (s) segment `s` spends between depths `top` and `bottom`.
pub fn time_in(s: &Segment, top: f64, bottom: f64) -> f64 {
    let (a, b) = (s.start_depth.min(s.end_depth), s.start_depth.max(s.end_depth));
    if b - a <= 0.0 {
        return if a >= top && a < bottom { s.duration } else { 0.0 };
    }
    let overlap = (b.min(bottom) - a.max(top)).max(0.0);
    s.duration * overlap / (b - a)
}

/// The depth bins of every sampling leg of `plan`.
pub fn depth_bins(plan: &Plan, legs: &[LegSummary], sensor: SensorSpec) -> Vec<DepthBins> {
    let h = sensor.depth_bin;
    let mut out = Vec::new();
    if !(h > 0.0 && h.is_finite()) {
        return out;
    }
    for leg in legs.iter().filter(|l| l.kind == "yo" || l.kind == "spiral") {
        let segs: Vec<&Segment> = plan.segments.iter().filter(|s| s.leg == leg.leg && under_water(s)).collect();
        let deepest = segs.iter().map(|s| s.start_depth.max(s.end_depth)).fold(0.0, f64::max);
        let n = ((deepest / h).ceil() as usize).max(1);
        let bins = (0..n)
            .map(|k| {
                let (top, bottom) = (k as f64 * h, (k + 1) as f64 * h);
                let time: f64 = segs.iter().map(|s| time_in(s, top, bottom)).sum();
                DepthBin { top, bottom, time, samples: (sensor.rate * time + 1e-9).floor().max(0.0) as u64 }
            })
            .collect();
        out.push(DepthBins { leg: leg.leg, station: leg.station, bins });
    }
    out
}
