//! The regime of a heading-control run (issue 12, item 6): from the sampled yaw error and tail
//! command of a closed-loop run, say whether the loop converged, settled at an offset, fell
//! into a limit cycle, diverged, or had not settled when the run ended — and for how much of
//! the run the tail command sat at its limit.
//!
//! A pure function of the time series: [`classify`] takes the controller's sample times `t`
//! (s), the unwrapped yaw error `e = ψ − r` (rad) and the tail command (rad) per tick, the tail
//! limit (rad) and [`RegimeSettings`]. The final **window** is the samples with
//! `t ≥ t_end − window`; "band" is [`RegimeSettings::band`]. The rules, tried in this order:
//!
//! 1. **Diverged** ([`Regime::Diverged`]):
//!    - *turned away*: |e| reaches [`RegimeSettings::turn_away`] (default 180°: the fish turned
//!      its back on the reference) anywhere in the run; `at` is the first such time,
//!      interpolated linearly between the samples, and the run is diverged even if it comes
//!      back later;
//!    - *growing*: the largest |e| in the window exceeds both the band and
//!      [`RegimeSettings::growth_factor`] times the largest |e| before the window (the error
//!      is larger at the end than it ever was before: an unstable loop); `at` is the first time
//!      |e| passed that threshold.
//! 2. **Limit cycle** ([`Regime::LimitCycle`]): in the window, the error crosses its window
//!    mean m upward and downward (a crossing counts once the error has gone from below
//!    m − [`RegimeSettings::hysteresis`] to above m + hysteresis, or back: noise does not
//!    count; its time is the linear interpolation of the last pass through m), spanning at
//!    least [`RegimeSettings::min_cycles`] full cycles (2·min_cycles + 1 crossings). Each
//!    spacing of like crossings (up to up, down to down) is a period, and each cycle between
//!    like crossings has an amplitude, half the distance from its largest to its smallest
//!    value (the extreme samples refined by the parabola through their neighbours). The
//!    oscillation is sustained when the periods agree within
//!    [`RegimeSettings::period_tolerance`] and the amplitudes within
//!    [`RegimeSettings::amplitude_tolerance`] (relative spread (max − min)/mean), and the mean
//!    amplitude is at least [`RegimeSettings::min_amplitude`]. A decaying or growing
//!    oscillation fails the amplitude test. A sustained oscillation is reported even when it
//!    stays inside the band: it is a limit cycle, and its amplitude says how large.
//! 3. **Converged** ([`Regime::Converged`]): every window sample has |e| ≤ band. The settling
//!    time is the last entry into the band (interpolated between the last sample outside and
//!    the next), counted from the first sample; 0 if the run never left the band. The steady
//!    error is the time average of e over the window.
//! 4. **Steady offset** ([`Regime::SteadyOffset`]): the window mean m lies outside the band,
//!    every window sample is within ±band of m, and the least-squares line through the window
//!    changes by at most [`RegimeSettings::drift_tolerance`] over the window (the error
//!    settled, but not on the reference: a constant disturbance the controller does not
//!    reject, a tail saturated against a moment). Settling time: last entry into m ± band.
//! 5. **Not settled** ([`Regime::NotSettled`]): none of the above within the run (a slow
//!    decay still outside the band, an irregular or noisy oscillation): the last error and the
//!    window's spread say what was left.
//!
//! The **saturated share** is the fraction of controller ticks whose |tail command| is at the
//! limit: |u| ≥ limit·(1 − [`RegimeSettings::saturation_tolerance`]) (a command beyond the
//! limit, before the clamp, counts as saturated).
//!
//! Every time reported is a time of the series (s), every error a signed unwrapped error (rad).
//! Deterministic; no printing, no clock; it allocates only the lists of crossings, periods and
//! amplitudes of the window.

use std::f64::consts::PI;

/// The fewest samples a series must have, and the final window must hold.
pub const MIN_SAMPLES: usize = 10;

/// The thresholds of [`classify`]; every one has a default ([`Default`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RegimeSettings {
    /// Half-width of the error band around the reference (rad). Default 2° (0.0349 rad), the
    /// "within 2° of 0" of issue 12.
    #[cfg_attr(feature = "serde", serde(rename = "band_deg", serialize_with = "crate::units::serial::deg"))]
    pub band: f64,
    /// Length of the final window judged (s). Default 30 s. The run must be at least this long.
    #[cfg_attr(feature = "serde", serde(rename = "window_s"))]
    pub window: f64,
    /// Diverged when |e| reaches this (rad), greater than `band`. Default π (180°).
    #[cfg_attr(feature = "serde", serde(rename = "turn_away_deg", serialize_with = "crate::units::serial::deg"))]
    pub turn_away: f64,
    /// Diverged when the largest |e| in the window exceeds this many times the largest |e|
    /// before it (and the band); greater than 1. Default 2.
    pub growth_factor: f64,
    /// Limit cycle: the fewest full cycles in the window, 2 to 1000. Default 3.
    pub min_cycles: usize,
    /// Limit cycle: the smallest amplitude (half peak-to-peak, rad) that counts as an
    /// oscillation, positive. Default 0.5° (8.73e-3 rad).
    #[cfg_attr(feature = "serde", serde(rename = "min_amplitude_deg", serialize_with = "crate::units::serial::deg"))]
    pub min_amplitude: f64,
    /// Limit cycle: a crossing of the window mean counts after the error has gone this far
    /// (rad) beyond the mean on both sides, so that sensor noise about the mean does not
    /// count; ≥ 0. Default 0.25° (4.36e-3 rad).
    #[cfg_attr(feature = "serde", serde(rename = "hysteresis_deg", serialize_with = "crate::units::serial::deg"))]
    pub hysteresis: f64,
    /// Limit cycle: largest (max − min)/mean of the periods, in (0, 1). Default 0.05.
    pub period_tolerance: f64,
    /// Limit cycle: largest (max − min)/mean of the cycle amplitudes, in (0, 1). Default 0.1.
    pub amplitude_tolerance: f64,
    /// Steady offset: largest change (rad) of the least-squares line through the window over
    /// the window, positive. Default 0.5° (8.73e-3 rad).
    #[cfg_attr(feature = "serde", serde(rename = "drift_tolerance_deg", serialize_with = "crate::units::serial::deg"))]
    pub drift_tolerance: f64,
    /// Saturated: |u| ≥ limit·(1 − this), in [0, 1). Default 1e-6.
    pub saturation_tolerance: f64,
}

impl Default for RegimeSettings {
    fn default() -> Self {
        RegimeSettings {
            band: 2f64.to_radians(),
            window: 30.0,
            turn_away: PI,
            growth_factor: 2.0,
            min_cycles: 3,
            min_amplitude: 0.5f64.to_radians(),
            hysteresis: 0.25f64.to_radians(),
            period_tolerance: 0.05,
            amplitude_tolerance: 0.1,
            drift_tolerance: 0.5f64.to_radians(),
            saturation_tolerance: 1e-6,
        }
    }
}

impl RegimeSettings {
    /// Check the settings: a typed error naming the field, its value and what is allowed.
    pub fn validate(&self) -> Result<(), RegimeError> {
        let bad = |name: &'static str, value: f64, allowed: &'static str| Err(RegimeError::InvalidSetting { name, value, allowed });
        for (name, v) in [("band", self.band), ("window", self.window), ("min_amplitude", self.min_amplitude), ("drift_tolerance", self.drift_tolerance)] {
            if !(v > 0.0 && v.is_finite()) {
                return bad(name, v, "a positive finite number");
            }
        }
        if !(self.turn_away > self.band && self.turn_away.is_finite()) {
            return bad("turn_away", self.turn_away, "a finite number greater than band");
        }
        if !(self.growth_factor > 1.0 && self.growth_factor.is_finite()) {
            return bad("growth_factor", self.growth_factor, "a finite number greater than 1");
        }
        if !(2..=1000).contains(&self.min_cycles) {
            return bad("min_cycles", self.min_cycles as f64, "an integer from 2 to 1000");
        }
        if !(self.hysteresis >= 0.0 && self.hysteresis.is_finite()) {
            return bad("hysteresis", self.hysteresis, "a finite number ≥ 0");
        }
        for (name, v) in [("period_tolerance", self.period_tolerance), ("amplitude_tolerance", self.amplitude_tolerance)] {
            if !(v > 0.0 && v < 1.0) {
                return bad(name, v, "a number in (0, 1)");
            }
        }
        if !(self.saturation_tolerance >= 0.0 && self.saturation_tolerance < 1.0) {
            return bad("saturation_tolerance", self.saturation_tolerance, "a number in [0, 1)");
        }
        Ok(())
    }
}

/// How a run diverged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(rename_all = "snake_case"))]
pub enum Divergence {
    /// |e| reached [`RegimeSettings::turn_away`].
    TurnedAway,
    /// The error in the window grew past [`RegimeSettings::growth_factor`] times its earlier peak.
    Growing,
}

/// What the loop does, by the rules of the [module documentation](self).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(tag = "regime", rename_all = "snake_case"))]
pub enum Regime {
    /// |e| ≤ band over the whole window.
    Converged {
        /// Last entry into ±band for good, from the first sample (s).
        #[cfg_attr(feature = "serde", serde(rename = "settling_time_s"))]
        settling_time: f64,
        /// Time average of e over the window (rad).
        #[cfg_attr(feature = "serde", serde(rename = "steady_error_deg", serialize_with = "crate::units::serial::deg"))]
        steady_error: f64,
    },
    /// Settled within ±band of a mean outside the band, without drift.
    SteadyOffset {
        /// Last entry into mean ± band for good, from the first sample (s).
        #[cfg_attr(feature = "serde", serde(rename = "settling_time_s"))]
        settling_time: f64,
        /// Time average of e over the window (rad).
        #[cfg_attr(feature = "serde", serde(rename = "steady_error_deg", serialize_with = "crate::units::serial::deg"))]
        steady_error: f64,
    },
    /// A sustained oscillation in the window.
    LimitCycle {
        /// Mean half peak-to-peak of the cycles (rad).
        #[cfg_attr(feature = "serde", serde(rename = "amplitude_deg", serialize_with = "crate::units::serial::deg"))]
        amplitude: f64,
        /// Mean spacing of like crossings of the window mean (s).
        #[cfg_attr(feature = "serde", serde(rename = "period_s"))]
        period: f64,
        /// Time average of e over the complete cycles (rad).
        #[cfg_attr(feature = "serde", serde(rename = "mean_deg", serialize_with = "crate::units::serial::deg"))]
        mean: f64,
        /// Full cycles seen in the window (like crossings − 1, the more of up and down).
        cycles: usize,
    },
    /// The error passed the turn-away limit, or grew.
    Diverged {
        /// When (s, a time of the series, interpolated).
        #[cfg_attr(feature = "serde", serde(rename = "at_s"))]
        at: f64,
        /// The error then (rad).
        #[cfg_attr(feature = "serde", serde(rename = "error_deg", serialize_with = "crate::units::serial::deg"))]
        error: f64,
        /// Which rule fired.
        cause: Divergence,
    },
    /// None of the above decided within the run.
    NotSettled {
        /// The error at the last sample (rad).
        #[cfg_attr(feature = "serde", serde(rename = "error_deg", serialize_with = "crate::units::serial::deg"))]
        error: f64,
        /// Max − min of e over the window (rad).
        #[cfg_attr(feature = "serde", serde(rename = "spread_deg", serialize_with = "crate::units::serial::deg"))]
        spread: f64,
    },
}

impl Regime {
    /// The tag: "converged", "steady_offset", "limit_cycle", "diverged", "not_settled".
    pub fn name(&self) -> &'static str {
        match self {
            Regime::Converged { .. } => "converged",
            Regime::SteadyOffset { .. } => "steady_offset",
            Regime::LimitCycle { .. } => "limit_cycle",
            Regime::Diverged { .. } => "diverged",
            Regime::NotSettled { .. } => "not_settled",
        }
    }
}

/// The regime of a run and the numbers every run gets. Serialized flat: the regime's
/// `regime` tag and fields, then the rest.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RegimeReport {
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub regime: Regime,
    /// Fraction of the controller ticks with the tail command at its limit, in [0, 1].
    pub saturated_share: f64,
    /// The error of largest magnitude over the run (rad, signed).
    #[cfg_attr(feature = "serde", serde(rename = "peak_error_deg", serialize_with = "crate::units::serial::deg"))]
    pub peak_error: f64,
    /// The error at the last sample (rad).
    #[cfg_attr(feature = "serde", serde(rename = "final_error_deg", serialize_with = "crate::units::serial::deg"))]
    pub final_error: f64,
    /// The largest excursion past the reference, opposite in sign to the initial error (rad,
    /// ≥ 0); `None` when the initial error is 0.
    #[cfg_attr(feature = "serde", serde(rename = "overshoot_deg", serialize_with = "crate::units::serial::deg_opt"))]
    pub overshoot: Option<f64>,
}

/// Why a run could not be classified.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RegimeError {
    #[error("invalid regime setting {name} = {value}: must be {allowed}")]
    InvalidSetting { name: &'static str, value: f64, allowed: &'static str },
    #[error("the tail limit is {value} rad: must be a positive finite angle")]
    InvalidTailLimit { value: f64 },
    #[error("the {series} series has {len} samples, the time series {expected}: they must be equal")]
    LengthMismatch { series: &'static str, len: usize, expected: usize },
    #[error("the run has {samples} samples: at least {needed} are needed")]
    TooFewSamples { samples: usize, needed: usize },
    #[error("{series}[{index}] = {value} is not finite")]
    NonFinite { series: &'static str, index: usize, value: f64 },
    #[error("the times must increase: t[{index}] = {t} s follows t[{prev_index}] = {prev} s", prev_index = .index - 1)]
    NotIncreasing { index: usize, prev: f64, t: f64 },
    #[error("the run from t = {first} s to {last} s spans more than the largest number")]
    SpanOverflow { first: f64, last: f64 },
    #[error("the run lasts {duration} s, shorter than the {window} s window judged")]
    RunShorterThanWindow { duration: f64, window: f64 },
    #[error("the final {window} s window holds {samples} samples: at least {needed} are needed")]
    TooFewInWindow { window: f64, samples: usize, needed: usize },
}

/// Time of the crossing of `level` between samples `i − 1` and `i` (linear interpolation).
fn crossing_time(t: &[f64], x: &[f64], i: usize, level: f64) -> f64 {
    let f = ((level - x[i - 1]) / (x[i] - x[i - 1])).clamp(0.0, 1.0);
    t[i - 1] + f * (t[i] - t[i - 1])
}

/// Trapezoidal time average of `x` over samples `a..=b` (`x[a]` if a single sample).
fn time_average(t: &[f64], x: &[f64], a: usize, b: usize) -> f64 {
    if b <= a {
        return x[a];
    }
    let area: f64 = (a + 1..=b).map(|i| 0.5 * (x[i] + x[i - 1]) * (t[i] - t[i - 1])).sum();
    area / (t[b] - t[a])
}

/// The extreme value near sample `j`, a largest (`is_max`) or smallest sample: the vertex of
/// the parabola through samples j − 1, j, j + 1 when it is a maximum (minimum) lying between
/// them, else `x[j]`.
fn refined_extreme(t: &[f64], x: &[f64], j: usize, is_max: bool) -> f64 {
    if j == 0 || j + 1 >= x.len() {
        return x[j];
    }
    let (h0, h2) = (t[j - 1] - t[j], t[j + 1] - t[j]);
    let (d0, d2) = (x[j - 1] - x[j], x[j + 1] - x[j]);
    let det = h0 * h2 * (h0 - h2);
    let a = (d0 * h2 - d2 * h0) / det;
    let b = (h0 * h0 * d2 - h2 * h2 * d0) / det;
    if !(if is_max { a < 0.0 } else { a > 0.0 }) {
        return x[j];
    }
    let s = -b / (2.0 * a);
    if s >= h0 && s <= h2 {
        x[j] - b * b / (4.0 * a)
    } else {
        x[j]
    }
}

/// Crossings of `level` with hysteresis `h` between samples `from..`: `(time, index of the
/// sample after the crossing, upward)`. A crossing counts once `x` has gone from below
/// `level − h` to above `level + h` (or back); its time is the last pass through `level`
/// before that.
fn crossings(t: &[f64], x: &[f64], from: usize, level: f64, h: f64) -> Vec<(f64, usize, bool)> {
    let mut out = Vec::new();
    // side: Some(true) above level + h, Some(false) below level − h
    let mut side: Option<bool> = None;
    let mut last_pass: Option<(f64, usize, bool)> = None;
    for i in from..x.len() {
        if i > from {
            let (a, b) = (x[i - 1], x[i]);
            if a < level && b >= level {
                last_pass = Some((crossing_time(t, x, i, level), i, true));
            } else if a >= level && b < level {
                last_pass = Some((crossing_time(t, x, i, level), i, false));
            }
        }
        let now = if x[i] > level + h {
            Some(true)
        } else if x[i] < level - h {
            Some(false)
        } else {
            None
        };
        if let Some(up) = now {
            if side == Some(!up) {
                if let Some(p) = last_pass.filter(|p| p.2 == up) {
                    out.push(p);
                }
            }
            side = Some(up);
        }
    }
    out
}

fn relative_spread(v: &[f64]) -> f64 {
    let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    (hi - lo) / mean.abs()
}

/// A sustained oscillation in samples `from..`, by rule 2.
fn limit_cycle(t: &[f64], e: &[f64], from: usize, s: &RegimeSettings) -> Option<Regime> {
    let n = e.len();
    let m = time_average(t, e, from, n - 1);
    let cr = crossings(t, e, from, m, s.hysteresis);
    if cr.len() < 2 * s.min_cycles + 1 {
        return None;
    }
    let mut periods = Vec::new();
    let mut amplitudes = Vec::new();
    let mut cycles = 0usize;
    for up in [true, false] {
        let like: Vec<&(f64, usize, bool)> = cr.iter().filter(|c| c.2 == up).collect();
        cycles = cycles.max(like.len().saturating_sub(1));
        for w in like.windows(2) {
            periods.push(w[1].0 - w[0].0);
            // the extreme samples of the cycle, refined
            let (a, b) = (w[0].1, w[1].1);
            let imax = (a..b).max_by(|&i, &j| e[i].total_cmp(&e[j]))?;
            let imin = (a..b).min_by(|&i, &j| e[i].total_cmp(&e[j]))?;
            amplitudes.push(0.5 * (refined_extreme(t, e, imax, true) - refined_extreme(t, e, imin, false)));
        }
    }
    let period = periods.iter().sum::<f64>() / periods.len() as f64;
    let amplitude = amplitudes.iter().sum::<f64>() / amplitudes.len() as f64;
    if amplitude < s.min_amplitude || relative_spread(&periods) > s.period_tolerance || relative_spread(&amplitudes) > s.amplitude_tolerance {
        return None;
    }
    // the mean over the complete cycles, from the first to the last upward crossing
    let ups: Vec<&(f64, usize, bool)> = cr.iter().filter(|c| c.2).collect();
    let (a, b) = (ups[0].1, ups[ups.len() - 1].1);
    let mean = time_average(t, e, a, b);
    Some(Regime::LimitCycle { amplitude, period, mean, cycles })
}

/// The last entry of `e` into `[centre − band, centre + band]` for good, from `t[0]` (s);
/// 0 if it never left.
fn settling_time(t: &[f64], e: &[f64], centre: f64, band: f64) -> f64 {
    match (0..e.len()).rev().find(|&i| (e[i] - centre).abs() > band) {
        None => 0.0,
        Some(i) => {
            // i < n − 1: the window is inside the band
            let level = centre + band * (e[i] - centre).signum();
            crossing_time(t, e, i + 1, level) - t[0]
        }
    }
}

/// Change over the window of the least-squares line through samples `from..`.
fn drift(t: &[f64], e: &[f64], from: usize) -> f64 {
    let (ts, es) = (&t[from..], &e[from..]);
    let k = ts.len() as f64;
    let (tm, em) = (ts.iter().sum::<f64>() / k, es.iter().sum::<f64>() / k);
    let (mut stt, mut ste) = (0.0, 0.0);
    for (&ti, &ei) in ts.iter().zip(es) {
        stt += (ti - tm) * (ti - tm);
        ste += (ti - tm) * (ei - em);
    }
    ste / stt * (ts[ts.len() - 1] - ts[0])
}

/// Check the series: equal lengths, enough samples, finite, increasing time.
fn check_inputs(t: &[f64], error: &[f64], tail_command: &[f64], tail_limit: f64) -> Result<(), RegimeError> {
    if !(tail_limit > 0.0 && tail_limit.is_finite()) {
        return Err(RegimeError::InvalidTailLimit { value: tail_limit });
    }
    for (series, x) in [("error", error), ("tail_command", tail_command)] {
        if x.len() != t.len() {
            return Err(RegimeError::LengthMismatch { series, len: x.len(), expected: t.len() });
        }
    }
    if t.len() < MIN_SAMPLES {
        return Err(RegimeError::TooFewSamples { samples: t.len(), needed: MIN_SAMPLES });
    }
    for (series, x) in [("t", t), ("error", error), ("tail_command", tail_command)] {
        if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(RegimeError::NonFinite { series, index, value });
        }
    }
    if let Some(i) = (1..t.len()).find(|&i| !(t[i] > t[i - 1])) {
        return Err(RegimeError::NotIncreasing { index: i, prev: t[i - 1], t: t[i] });
    }
    let (first, last) = (t[0], t[t.len() - 1]);
    if !(last - first).is_finite() {
        return Err(RegimeError::SpanOverflow { first, last });
    }
    Ok(())
}

/// Classify a heading-control run: `t` the controller's sample times (s, increasing), `error`
/// the unwrapped yaw error ψ − r at those times (rad), `tail_command` the tail angle commanded
/// at those ticks (rad), `tail_limit` its limit (rad, > 0). The rules are those of the
/// [module documentation](self).
///
/// ```
/// use glidefish::heading::regime::{classify, Regime, RegimeSettings};
/// // 30° decaying with a 3 s time constant, sampled at 10 Hz for 60 s
/// let t: Vec<f64> = (0..=600).map(|i| i as f64 * 0.1).collect();
/// let e: Vec<f64> = t.iter().map(|&t| 30f64.to_radians() * (-t / 3.0).exp()).collect();
/// let u: Vec<f64> = e.iter().map(|&e| (-2.0 * e).clamp(-0.26, 0.26)).collect();
/// let r = classify(&t, &e, &u, 0.26, &RegimeSettings::default()).unwrap();
/// let Regime::Converged { settling_time, .. } = r.regime else { panic!("{r:?}") };
/// assert!((settling_time - 3.0 * 15f64.ln()).abs() < 0.1); // 30° → 2°: τ ln 15
/// ```
pub fn classify(t: &[f64], error: &[f64], tail_command: &[f64], tail_limit: f64, settings: &RegimeSettings) -> Result<RegimeReport, RegimeError> {
    settings.validate()?;
    check_inputs(t, error, tail_command, tail_limit)?;
    let s = settings;
    let e = error;
    let n = t.len();
    let (t0, t_end) = (t[0], t[n - 1]);
    if t_end - t0 < s.window {
        return Err(RegimeError::RunShorterThanWindow { duration: t_end - t0, window: s.window });
    }
    let from = t.partition_point(|&ti| ti < t_end - s.window);
    if n - from < MIN_SAMPLES {
        return Err(RegimeError::TooFewInWindow { window: s.window, samples: n - from, needed: MIN_SAMPLES });
    }

    // the numbers every run gets
    let limit = tail_limit * (1.0 - s.saturation_tolerance);
    let saturated_share = tail_command.iter().filter(|u| u.abs() >= limit).count() as f64 / n as f64;
    let i_peak = (0..n).max_by(|&i, &j| e[i].abs().total_cmp(&e[j].abs())).unwrap_or(0);
    let sign0 = e[0].signum();
    let overshoot = (e[0] != 0.0).then(|| e.iter().fold(0.0f64, |m, &x| m.max(-sign0 * x)));
    let report = |regime| RegimeReport { regime, saturated_share, peak_error: e[i_peak], final_error: e[n - 1], overshoot };

    // 1. diverged: turned away
    if let Some(i) = (0..n).find(|&i| e[i].abs() >= s.turn_away) {
        let (at, error) = if i == 0 {
            (t0, e[0])
        } else {
            let level = s.turn_away * e[i].signum();
            (crossing_time(t, e, i, level), level)
        };
        return Ok(report(Regime::Diverged { at, error, cause: Divergence::TurnedAway }));
    }
    // ... or grew
    let before = e[..from].iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let threshold = (s.growth_factor * before).max(s.band);
    if from > 0 {
        if let Some(i) = (from..n).find(|&i| e[i].abs() > threshold) {
            let level = threshold * e[i].signum();
            let at = crossing_time(t, e, i, level);
            return Ok(report(Regime::Diverged { at, error: level, cause: Divergence::Growing }));
        }
    }
    // 2. limit cycle
    if let Some(lc) = limit_cycle(t, e, from, s) {
        return Ok(report(lc));
    }
    // 3. converged
    let mean = time_average(t, e, from, n - 1);
    let win = &e[from..];
    if win.iter().all(|x| x.abs() <= s.band) {
        return Ok(report(Regime::Converged { settling_time: settling_time(t, e, 0.0, s.band), steady_error: mean }));
    }
    // 4. steady offset
    if win.iter().all(|x| (x - mean).abs() <= s.band) && drift(t, e, from).abs() <= s.drift_tolerance {
        return Ok(report(Regime::SteadyOffset { settling_time: settling_time(t, e, mean, s.band), steady_error: mean }));
    }
    // 5. not settled
    let (lo, hi) = win.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    Ok(report(Regime::NotSettled { error: e[n - 1], spread: hi - lo }))
}
