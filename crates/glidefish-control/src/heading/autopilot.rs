//! [`HeadingAutopilot`]: the (7.27) low-pass on the yaw reading, the sliding-mode law of
//! §7.2 and the tail limit, as an [`Autopilot`] that commands the tail.
//!
//! **Yaw filter and wrap-around.** The compass yaw jumps by 2π when the heading crosses ±180°;
//! filtering that jump would sweep the filtered yaw through every heading in between. The
//! reading is therefore *unwrapped before filtering*: each new reading is taken as the
//! previous unwrapped yaw plus the wrapped change wrap(ψ_n − ψ_{n−1}), filtered by (7.27),
//! and the error is e = wrap(ψ_f − r). The filter is linear, so when its output leaves
//! (−π, π] both its state and the unwrapped yaw are shifted by the same multiple of 2π,
//! which keeps them bounded without changing any later output. At the first tick the filter
//! starts in steady state at the first reading (no start-up transient from 0).
//!
//! **One tick.** e = wrap(ψ_f − r); ė from the gyro (7.4) or the difference of ψ_f; s = ė +
//! k0·e (7.16); γ from (7.26) or (7.25); u = −γ·sat(s/ε) (the sign a setting); δ = u clamped
//! to ±tail_limit. A tick whose readings (those the law uses) are not finite, or whose time
//! is not finite, holds the previous command and is flagged in the telemetry.

use super::law::{gain_full_state, gain_yaw_only, surface, switching, wrap_angle, yaw_rate_from_gyro};
use super::settings::{GainLaw, HeadingError, HeadingSettings, YawRateSource};
use crate::autopilot::{Autopilot, Commands, Readings};
use crate::filters::FirstOrderLowPass;

/// What the last tick computed, for telemetry.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct HeadingTelemetry {
    /// The error e = wrap(ψ_f − r) (rad).
    pub e: f64,
    /// ė (rad/s).
    pub e_dot: f64,
    /// The sliding variable s (rad/s).
    pub s: f64,
    /// γ (rad).
    pub gamma: f64,
    /// The law's command before the limit (rad).
    pub unlimited: f64,
    /// The tail command δ (rad).
    pub tail: f64,
    /// Whether the limit clipped the command this tick.
    pub saturated: bool,
    /// (7.25) only: the readings lacked the body velocity (taken at equilibrium).
    pub velocity_missing: bool,
    /// The readings or the time were not finite: the previous command was held.
    pub rejected: bool,
}

/// The heading autopilot of Chapter 7.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadingAutopilot {
    settings: HeadingSettings,
    filter: FirstOrderLowPass,
    /// the last raw reading and the unwrapped yaw it corresponds to
    last_reading: Option<(f64, f64)>,
    /// the filtered yaw and the time of the last accepted tick
    last_filtered: Option<(f64, f64)>,
    last_tail: f64,
    telemetry: HeadingTelemetry,
}

impl HeadingAutopilot {
    /// An autopilot with validated `settings`.
    pub fn new(settings: HeadingSettings) -> Result<Self, HeadingError> {
        settings.validate()?;
        let filter = FirstOrderLowPass::new(settings.alpha)?;
        Ok(HeadingAutopilot { settings, filter, last_reading: None, last_filtered: None, last_tail: 0.0, telemetry: HeadingTelemetry::default() })
    }

    pub fn settings(&self) -> &HeadingSettings {
        &self.settings
    }

    /// What the last tick computed.
    pub fn telemetry(&self) -> &HeadingTelemetry {
        &self.telemetry
    }

    /// The filtered yaw of the last tick (rad, in (−π, π]), if any.
    pub fn filtered_yaw(&self) -> Option<f64> {
        self.last_filtered.map(|(y, _)| wrap_angle(y))
    }

    /// One tick: the tail command (rad) for the readings at time `t` (s).
    pub fn tail_command(&mut self, t: f64, r: &Readings) -> f64 {
        let cfg = self.settings;
        let [phi, theta, psi] = r.attitude;
        let [_, w2, w3] = r.rates;
        let needs_gyro = cfg.yaw_rate == YawRateSource::Gyro || matches!(cfg.gain, GainLaw::FullState { .. });
        let finite = t.is_finite() && psi.is_finite() && (!needs_gyro || (phi.is_finite() && theta.is_finite() && r.rates.iter().all(|w| w.is_finite())));
        if !finite {
            self.telemetry = HeadingTelemetry { rejected: true, tail: self.last_tail, ..self.telemetry };
            return self.last_tail;
        }
        // unwrap, then the (7.27) low-pass
        let unwrapped = match self.last_reading {
            None => {
                self.filter.reset_to(psi);
                psi
            }
            Some((raw, unw)) => unw + wrap_angle(psi - raw),
        };
        let mut filtered = self.filter.step(unwrapped);
        let mut unwrapped = unwrapped;
        let shift = filtered - wrap_angle(filtered);
        if shift != 0.0 {
            filtered -= shift;
            unwrapped -= shift;
            self.filter.reset_to(filtered);
        }
        let previous = self.last_filtered;
        self.last_reading = Some((psi, unwrapped));
        self.last_filtered = Some((filtered, t));

        let e = wrap_angle(filtered - cfg.reference);
        let e_dot = match cfg.yaw_rate {
            YawRateSource::Gyro => yaw_rate_from_gyro(phi, theta, w2, w3), // (7.4)
            YawRateSource::FilteredDifference => match previous {
                Some((y0, t0)) if t > t0 => wrap_angle(filtered - y0) / (t - t0),
                _ => 0.0,
            },
        };
        let s = surface(e, e_dot, cfg.k0); // (7.16)
        let mut velocity_missing = false;
        let gamma = match &cfg.gain {
            GainLaw::YawOnly => gain_yaw_only(e, cfg.k1, cfg.k2, cfg.k3), // (7.26)
            GainLaw::FullState { equilibrium: xe } => {
                let v = r.velocity.filter(|v| v.iter().all(|c| c.is_finite()));
                velocity_missing = v.is_none();
                let v = v.unwrap_or([xe[3], xe[4], xe[5]]);
                let x = [phi, theta, 0.0, v[0], v[1], v[2], r.rates[0], w2, w3];
                let mut d = [0.0; 9];
                for i in 0..9 {
                    d[i] = x[i] - xe[i];
                }
                d[2] = e;
                gain_full_state(&d, cfg.k1, cfg.k2, cfg.k3) // (7.25)
            }
        };
        let u = switching(gamma, s, cfg.epsilon, cfg.sign.factor()); // (7.24)/(7.26)
        let tail = u.clamp(-cfg.tail_limit, cfg.tail_limit);
        let (tail, saturated) = if tail.is_finite() { (tail, u.abs() > cfg.tail_limit) } else { (self.last_tail, false) };
        self.last_tail = tail;
        self.telemetry = HeadingTelemetry { e, e_dot, s, gamma, unlimited: u, tail, saturated, velocity_missing, rejected: false };
        tail
    }
}

impl Autopilot for HeadingAutopilot {
    fn step(&mut self, t: f64, readings: &Readings) -> Commands {
        Commands::tail(self.tail_command(t, readings))
    }

    fn reset(&mut self) {
        self.filter.reset();
        self.last_reading = None;
        self.last_filtered = None;
        self.last_tail = 0.0;
        self.telemetry = HeadingTelemetry::default();
    }
}
