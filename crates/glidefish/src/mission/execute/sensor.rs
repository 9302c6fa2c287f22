//! The virtual sensor: it reads the field at its own rate along the simulated track, as the
//! robot would log it (time, position, depth, attitude, reading).
//!
//! The sensor's k-th reading is at t_k = k/f, k = 1, 2, … up to the track's end (its first
//! reading one period after power-up), so a run of length T logs ⌊f·T⌋ readings. Between
//! track points (one per controller tick) position, depth and attitude are linear in time
//! (the yaw through the shorter way round).

use glidefish_control::heading::wrap_angle;

use super::report::{DepthBin, SensorSample, TrackPoint};
use crate::mission::field::Field;
use crate::mission::spec::SensorSpec;

/// The readings along `track` at `spec.rate`.
pub fn sample_track(track: &[TrackPoint], field: &Field, spec: &SensorSpec) -> Vec<SensorSample> {
    let (Some(first), Some(last)) = (track.first(), track.last()) else {
        return Vec::new();
    };
    let n = ((last.t - first.t) * spec.rate * (1.0 + 1e-12)).floor().max(0.0) as usize;
    let mut out = Vec::with_capacity(n);
    let mut j = 0usize;
    for k in 1..=n {
        let t = first.t + k as f64 / spec.rate;
        while j + 2 < track.len() && track[j + 1].t < t {
            j += 1;
        }
        let (a, b) = if track.len() == 1 { (&track[0], &track[0]) } else { (&track[j], &track[j + 1]) };
        let w = if b.t > a.t { ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0) } else { 0.0 };
        let lerp = |p: f64, q: f64| p + w * (q - p);
        let (north, east, depth) = (lerp(a.north, b.north), lerp(a.east, b.east), lerp(a.depth, b.depth));
        let s = field.sample(north, east, depth);
        out.push(SensorSample {
            t,
            north,
            east,
            depth,
            phi: lerp(a.phi, b.phi),
            theta: lerp(a.theta, b.theta),
            psi: wrap_angle(a.psi + w * wrap_angle(b.psi - a.psi)),
            reading: s.value,
            outside: s.outside,
            // a track point carries the segment flown over the tick that ends there
            segment: b.segment,
        });
    }
    out
}

/// The underwater samples (depth > 0) counted in bins of `height` from the surface down,
/// through the deepest bin with a sample.
pub fn depth_bins(samples: &[SensorSample], height: f64) -> Vec<DepthBin> {
    if !(height > 0.0 && height.is_finite()) {
        return Vec::new();
    }
    let mut counts: Vec<usize> = Vec::new();
    for s in samples.iter().filter(|s| s.depth > 0.0) {
        let i = (s.depth / height).floor() as usize;
        if i >= counts.len() {
            counts.resize(i + 1, 0);
        }
        counts[i] += 1;
    }
    counts.iter().enumerate().map(|(i, &c)| DepthBin { top: i as f64 * height, bottom: (i + 1) as f64 * height, samples: c }).collect()
}
