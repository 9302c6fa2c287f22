//! How well a run tracked: convergence time, steady-state error and control effort, from the
//! autopilot's log ([`super::laws::TrackTick`]), one value per controller tick.
//!
//! - **Convergence time** of a channel (κ, τ or V) for a band b: the time of the first tick
//!   after which the relative error |measured − reference|/|reference| stays within b to the
//!   end of the run (0 if it never left the band; `None` if the last tick is outside it: not
//!   converged). The run's convergence time is the largest of the three. Reported for
//!   b = 5 % and 2 %.
//! - **Steady-state error** of a channel: the mean of measured − reference over the last
//!   `window` seconds (default 10 s), absolute and relative to the mean reference there; and
//!   the RMS of the relative error over the same window (what a sinusoidal reference leaves).
//! - **Control effort** of each control (r_p1, m0, δ): its travel Σ|u_k − u_{k−1}| (how far
//!   the actuator is driven: pumped water, moved battery, swept tail) and ∫|u − u_end| dt
//!   (how far and how long it is held away from its final value), in SI.

use super::laws::TrackTick;
use super::reference::{Channel, Variation};

/// What the metrics look at.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MetricSettings {
    /// The bands of the convergence times (relative), default (0.05, 0.02).
    pub bands: [f64; 2],
    /// The window of the steady-state errors at the end of the run (s), default 10 s.
    #[cfg_attr(feature = "serde", serde(rename = "window_s"))]
    pub window: f64,
}

impl Default for MetricSettings {
    fn default() -> Self {
        MetricSettings { bands: [0.05, 0.02], window: 10.0 }
    }
}

/// One geometric channel's metrics.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ChannelMetrics {
    /// Convergence time (s) for each band of [`MetricSettings::bands`]; `None`: not converged.
    #[cfg_attr(feature = "serde", serde(rename = "convergence_time_s"))]
    pub convergence_time: [Option<f64>; 2],
    /// Mean of measured − reference over the window (the channel's unit).
    pub steady_error: f64,
    /// The same relative to the mean reference over the window.
    pub steady_relative_error: f64,
    /// RMS of the relative error over the window.
    pub rms_relative_error: f64,
}

/// One control's effort.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Effort {
    /// Σ|u_k − u_{k−1}| (SI: m, kg or rad).
    pub travel: f64,
    /// ∫|u − u_end| dt (SI·s).
    pub deviation_integral: f64,
}

/// How a channel followed a sinusoidal reference: least-squares fits of
/// c + a·sin(2πt/P) + b·cos(2πt/P) to the measured and the reference values over the whole
/// periods at the end of the run (after the first period).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SinusoidResponse {
    /// Measured amplitude / reference amplitude.
    pub amplitude_ratio: f64,
    /// How far the measured sinusoid lags the reference (s), in (−P/2, P/2].
    #[cfg_attr(feature = "serde", serde(rename = "delay_s"))]
    pub delay: f64,
    /// Mean of measured − reference over the fit (the channel's unit).
    pub mean_error: f64,
    /// Start of the fit window (s).
    #[cfg_attr(feature = "serde", serde(rename = "from_s"))]
    pub from: f64,
}

/// Fit c + a sin(ωt) + b cos(ωt) by least squares; (c, a, b).
fn fit(t: &[f64], x: &[f64], omega: f64) -> Option<(f64, f64, f64)> {
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut r = nalgebra::Vector3::<f64>::zeros();
    for (ti, xi) in t.iter().zip(x) {
        let f = nalgebra::Vector3::new(1.0, (omega * ti).sin(), (omega * ti).cos());
        m += f * f.transpose();
        r += f * *xi;
    }
    let c = m.try_inverse()? * r;
    Some((c[0], c[1], c[2]))
}

/// The response of one channel to a sinusoid of `period` (s): over the whole periods after
/// the first, ending at the last tick. `None` if the run is shorter than two periods.
pub fn sinusoid_response(t: &[f64], meas: &[f64], reference: &[f64], period: f64) -> Option<SinusoidResponse> {
    let t_end = *t.last()?;
    let whole = ((t_end - period) / period).floor();
    if !(whole >= 1.0) {
        return None;
    }
    let from = t_end - whole * period;
    let idx: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= from).collect();
    let tt: Vec<f64> = idx.iter().map(|&i| t[i]).collect();
    let w = 2.0 * std::f64::consts::PI / period;
    let (cm, am, bm) = fit(&tt, &idx.iter().map(|&i| meas[i]).collect::<Vec<_>>(), w)?;
    let (cr, ar, br) = fit(&tt, &idx.iter().map(|&i| reference[i]).collect::<Vec<_>>(), w)?;
    let amp_r = ar.hypot(br);
    if !(amp_r > 0.0) {
        return None;
    }
    // a sin + b cos = A sin(ωt + φ), φ = atan2(b, a); delay = (φ_ref − φ_meas)/ω
    let mut dphi = br.atan2(ar) - bm.atan2(am);
    let pi = std::f64::consts::PI;
    while dphi > pi {
        dphi -= 2.0 * pi;
    }
    while dphi <= -pi {
        dphi += 2.0 * pi;
    }
    Some(SinusoidResponse { amplitude_ratio: am.hypot(bm) / amp_r, delay: dphi / w, mean_error: cm - cr, from })
}

/// A run's metrics.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Metrics {
    pub settings: MetricSettings,
    pub curvature: ChannelMetrics,
    pub torsion: ChannelMetrics,
    pub speed: ChannelMetrics,
    /// The largest of the channels' convergence times per band (`None` if any is not converged).
    #[cfg_attr(feature = "serde", serde(rename = "convergence_time_s"))]
    pub convergence_time: [Option<f64>; 2],
    /// Effort of (r_p1, m0, δ), SI (written as one object: `travel_r_p1_m`, `travel_m0_kg`,
    /// `travel_tail_deg`, `deviation_integral_r_p1_m_s`, `…_m0_kg_s`, `…_tail_deg_s`).
    #[cfg_attr(feature = "serde", serde(serialize_with = "effort_keyed"))]
    pub effort: [Effort; 3],
    /// Share of the ticks at which any command was clamped.
    pub saturated_share: f64,
    /// With a sinusoidal reference: how its channel followed it.
    pub sinusoid: Option<SinusoidResponse>,
}

fn channel(t: &[f64], meas: &[f64], reference: &[f64], s: &MetricSettings) -> ChannelMetrics {
    let n = t.len();
    let rel: Vec<f64> = (0..n).map(|i| (meas[i] - reference[i]).abs() / reference[i].abs()).collect();
    let conv = s.bands.map(|b| {
        match (0..n).rev().find(|&i| !(rel[i] <= b)) {
            None => Some(t.first().copied().unwrap_or(0.0)),
            Some(i) if i + 1 < n => Some(t[i + 1]),
            Some(_) => None,
        }
    });
    let t_end = t.last().copied().unwrap_or(0.0);
    let idx: Vec<usize> = (0..n).filter(|&i| t[i] >= t_end - s.window).collect();
    let m = idx.len().max(1) as f64;
    let steady_error = idx.iter().map(|&i| meas[i] - reference[i]).sum::<f64>() / m;
    let mean_ref = idx.iter().map(|&i| reference[i]).sum::<f64>() / m;
    let rms = (idx.iter().map(|&i| rel[i] * rel[i]).sum::<f64>() / m).sqrt();
    ChannelMetrics { convergence_time: conv, steady_error, steady_relative_error: steady_error / mean_ref.abs(), rms_relative_error: rms }
}

/// The metrics of a log of ticks at `period` (s).
/// `variation`: the reference's sinusoid, if any.
pub fn measure(log: &[TrackTick], period: f64, settings: &MetricSettings, variation: Option<&Variation>) -> Metrics {
    let t: Vec<f64> = log.iter().map(|k| k.t).collect();
    let pick = |f: &dyn Fn(&TrackTick) -> f64| -> Vec<f64> { log.iter().map(f).collect() };
    let curvature = channel(&t, &pick(&|k| k.measured.curvature), &pick(&|k| k.reference.curvature), settings);
    let torsion = channel(&t, &pick(&|k| k.measured.torsion), &pick(&|k| k.reference.torsion), settings);
    let speed = channel(&t, &pick(&|k| k.measured.speed), &pick(&|k| k.reference.speed), settings);
    let convergence_time: [Option<f64>; 2] = std::array::from_fn(|b| {
        let c = [curvature.convergence_time[b], torsion.convergence_time[b], speed.convergence_time[b]];
        if c.iter().any(Option::is_none) {
            None
        } else {
            c.iter().flatten().copied().reduce(f64::max)
        }
    });
    let effort = std::array::from_fn(|i| {
        let end = log.last().map_or(0.0, |k| k.u[i]);
        let travel = log.windows(2).map(|w| (w[1].u[i] - w[0].u[i]).abs()).sum();
        let deviation_integral = log.iter().map(|k| (k.u[i] - end).abs() * period).sum();
        Effort { travel, deviation_integral }
    });
    let saturated_share = if log.is_empty() { 0.0 } else { log.iter().filter(|k| k.saturated.iter().any(|&s| s)).count() as f64 / log.len() as f64 };
    let sinusoid = variation.and_then(|v| {
        let (m, r) = match v.channel {
            Channel::Curvature => (pick(&|k| k.measured.curvature), pick(&|k| k.reference.curvature)),
            Channel::Torsion => (pick(&|k| k.measured.torsion), pick(&|k| k.reference.torsion)),
            Channel::Speed => (pick(&|k| k.measured.speed), pick(&|k| k.reference.speed)),
        };
        sinusoid_response(&t, &m, &r, v.period)
    });
    Metrics { settings: *settings, curvature, torsion, speed, convergence_time, effort, saturated_share, sinusoid }
}

/// [`Metrics::effort`] as one object with the unit in each key, the tail's in degrees.
#[cfg(feature = "serde")]
fn effort_keyed<S: serde::Serializer>(e: &[Effort; 3], s: S) -> Result<S::Ok, S::Error> {
    let d = 1f64.to_degrees();
    crate::units::serial::keyed(
        s,
        &[
            ("travel_r_p1_m", e[0].travel),
            ("travel_m0_kg", e[1].travel),
            ("travel_tail_deg", e[2].travel * d),
            ("deviation_integral_r_p1_m_s", e[0].deviation_integral),
            ("deviation_integral_m0_kg_s", e[1].deviation_integral),
            ("deviation_integral_tail_deg_s", e[2].deviation_integral * d),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn convergence_time_is_the_last_exit_from_the_band() {
        let t: Vec<f64> = (0..10).map(|i| i as f64).collect();
        let r = vec![1.0; 10];
        let m = vec![0.5, 0.9, 0.97, 1.06, 1.01, 1.03, 0.99, 1.0, 1.0, 1.0];
        let c = channel(&t, &m, &r, &MetricSettings { bands: [0.05, 0.02], window: 2.0 });
        // last outside 5 %: t = 3 (1.06) → converged at 4; last outside 2 %: t = 5 (1.03) → 6
        assert_eq!(c.convergence_time, [Some(4.0), Some(6.0)]);
        assert_eq!(c.steady_error, 0.0);
        let bad = vec![1.0, 1.0, 1.1];
        let c = channel(&t[..3], &bad, &r[..3], &MetricSettings::default());
        assert_eq!(c.convergence_time, [None, None]);
    }

    #[test]
    fn sinusoid_fit_recovers_delay_and_amplitude() {
        let p = 20.0;
        let w = 2.0 * std::f64::consts::PI / p;
        let t: Vec<f64> = (0..=600).map(|i| i as f64 * 0.1).collect();
        let r: Vec<f64> = t.iter().map(|t| 1.0 + 0.1 * (w * t).sin()).collect();
        let m: Vec<f64> = t.iter().map(|t| 1.01 + 0.05 * (w * (t - 3.0)).sin()).collect();
        let s = sinusoid_response(&t, &m, &r, p).unwrap();
        assert!((s.delay - 3.0).abs() < 1e-9 && (s.amplitude_ratio - 0.5).abs() < 1e-9 && (s.mean_error - 0.01).abs() < 1e-9, "{s:?}");
        assert_eq!(s.from, 20.0);
    }
}

