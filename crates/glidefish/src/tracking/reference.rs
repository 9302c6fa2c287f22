//! The references of a tracking run: curvature κ(t), torsion τ(t) and speed V(t), constant
//! (Figs 8.10–8.12) or with one of them varying as a sinusoid (Figs 8.13–8.14).
//!
//! The dissertation prints neither the reference spiral of Figs 8.10–8.12 nor the amplitude
//! and period of the sinusoid of Figs 8.13–8.14 (the figures are not legible in the text).
//! **Assumed here:** the constant reference is the steady spiral of Grace at m0 = 30 g,
//! r_p1 = 0.6 cm, δ = 45° (the operating point of Fig. 8.1), rounded: κ = 0.95 1/m,
//! τ = 0.73 1/m, V = 0.22 m/s, turning with ω3 > 0 ([`Reference::section_8_4`]); the
//! sinusoid is V(t) = 0.22 m/s + 0.02 m/s·sin(2πt/60 s) ([`Reference::section_8_4_varying_speed`]).

/// Which geometric parameter a sinusoid varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(rename_all = "snake_case"))]
pub enum Channel {
    Curvature,
    Torsion,
    Speed,
}

impl Channel {
    pub fn name(self) -> &'static str {
        match self {
            Channel::Curvature => "curvature",
            Channel::Torsion => "torsion",
            Channel::Speed => "speed",
        }
    }
}

/// A sinusoidal variation x(t) = x0 + amplitude·sin(2πt/period) of one channel.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Variation {
    pub channel: Channel,
    /// Amplitude, in the channel's unit (1/m or m/s).
    pub amplitude: f64,
    /// Period (s).
    #[cfg_attr(feature = "serde", serde(rename = "period_s"))]
    pub period: f64,
}

/// κ, τ, V at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Target {
    #[cfg_attr(feature = "serde", serde(rename = "curvature_per_m"))]
    pub curvature: f64,
    #[cfg_attr(feature = "serde", serde(rename = "torsion_per_m"))]
    pub torsion: f64,
    #[cfg_attr(feature = "serde", serde(rename = "speed_m_s"))]
    pub speed: f64,
}

impl Target {
    /// The three as an array in the order (κ, τ, V).
    pub fn array(&self) -> [f64; 3] {
        [self.curvature, self.torsion, self.speed]
    }
}

/// A reference: the mean values, the turning direction and an optional sinusoid.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Reference {
    #[cfg_attr(feature = "serde", serde(rename = "curvature_per_m"))]
    pub curvature: f64,
    /// Torsion (1/m): positive descending with ω3 > 0 (the sign convention of
    /// `equilibrium::spiral::solve_inverse`).
    #[cfg_attr(feature = "serde", serde(rename = "torsion_per_m"))]
    pub torsion: f64,
    #[cfg_attr(feature = "serde", serde(rename = "speed_m_s"))]
    pub speed: f64,
    /// The sign of the rate about the vertical ω3 (+1 or −1).
    pub turn: f64,
    pub variation: Option<Variation>,
}

/// A reference that cannot be tracked as given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReferenceError {
    #[error("reference {field} = {value}: {allowed}")]
    Invalid { field: &'static str, value: f64, allowed: &'static str },
}

impl Reference {
    /// The constant reference of Figs 8.10–8.12 (assumed; see the module doc).
    pub fn section_8_4() -> Self {
        Reference { curvature: 0.95, torsion: 0.73, speed: 0.22, turn: 1.0, variation: None }
    }

    /// The varying-speed reference of Figs 8.13–8.14 (assumed amplitude 0.02 m/s, period 60 s).
    pub fn section_8_4_varying_speed() -> Self {
        Reference { variation: Some(Variation { channel: Channel::Speed, amplitude: 0.02, period: 60.0 }), ..Self::section_8_4() }
    }

    /// The reference at time t (s).
    pub fn at(&self, t: f64) -> Target {
        let mut x = Target { curvature: self.curvature, torsion: self.torsion, speed: self.speed };
        if let Some(v) = self.variation {
            let d = v.amplitude * (2.0 * std::f64::consts::PI * t / v.period).sin();
            match v.channel {
                Channel::Curvature => x.curvature += d,
                Channel::Torsion => x.torsion += d,
                Channel::Speed => x.speed += d,
            }
        }
        x
    }

    /// Check the values: κ > 0 and V > 0 throughout (the amplitude below the mean), τ ≠ 0 and
    /// of one sign throughout, the turn ±1, the period positive.
    pub fn validate(&self) -> Result<(), ReferenceError> {
        let bad = |field, value, allowed| Err(ReferenceError::Invalid { field, value, allowed });
        if !(self.curvature > 0.0 && self.curvature.is_finite()) {
            return bad("curvature", self.curvature, "positive and finite (1/m)");
        }
        if !(self.torsion != 0.0 && self.torsion.is_finite()) {
            return bad("torsion", self.torsion, "non-zero and finite (1/m); zero torsion is a level circle, which a glider cannot hold");
        }
        if !(self.speed > 0.0 && self.speed.is_finite()) {
            return bad("speed", self.speed, "positive and finite (m/s)");
        }
        if !(self.turn == 1.0 || self.turn == -1.0) {
            return bad("turn", self.turn, "+1 or -1 (the sign of the rate about the vertical)");
        }
        if let Some(v) = self.variation {
            if !(v.period > 0.0 && v.period.is_finite()) {
                return bad("period", v.period, "positive and finite (s)");
            }
            let mean = match v.channel {
                Channel::Curvature => self.curvature,
                Channel::Torsion => self.torsion.abs(),
                Channel::Speed => self.speed,
            };
            if !(v.amplitude.is_finite() && v.amplitude.abs() < mean) {
                return bad("amplitude", v.amplitude, "finite and smaller in size than the channel's mean (the channel must keep its sign)");
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sinusoid_and_checks() {
        let r = Reference::section_8_4_varying_speed();
        r.validate().unwrap();
        assert_eq!(r.at(0.0).speed, 0.22);
        assert!((r.at(15.0).speed - 0.24).abs() < 1e-15);
        assert_eq!(r.at(15.0).curvature, 0.95);
        let big = Reference { variation: Some(Variation { channel: Channel::Speed, amplitude: 0.3, period: 10.0 }), ..r };
        assert!(matches!(big.validate(), Err(ReferenceError::Invalid { field: "amplitude", .. })));
        assert!(Reference { torsion: 0.0, ..r }.validate().is_err());
    }
}
