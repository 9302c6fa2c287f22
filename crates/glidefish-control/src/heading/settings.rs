//! The settings of the heading autopilot: the printed gains of §7.3 and every unprinted
//! quantity as an explicit input with a documented default, and their validation.

use core::f64::consts::FRAC_PI_2;
use core::fmt;

use crate::filters::{FilterError, FirstOrderLowPass};

/// Which gain γ multiplies sat(s/ε).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum GainLaw {
    /// The simplified law (7.26): γ = k1·|e|^k2 + k3 (needs the yaw only).
    YawOnly,
    /// The full switching law (7.21), (7.24), (7.25): γ = k1·‖x − x_e‖₂^k2 + k3 over
    /// x = (φ, θ, ψ, v1, v2, v3, ω1, ω2, ω3) (rad, m/s, rad/s), with x_e the steady glide
    /// (its yaw entry is ignored: the yaw deviation is the wrapped error e). The body velocity
    /// comes from `Readings.velocity`; when the readings lack it, its three components are
    /// taken at their equilibrium values (contributing 0 to the norm) and the telemetry
    /// says so ([`HeadingTelemetry::velocity_missing`](super::HeadingTelemetry)).
    FullState { equilibrium: [f64; 9] },
}

/// The sign the law is applied with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum LawSign {
    /// u = −γ·sat(s/ε), as printed in (7.24) and (7.26): the sign that brings yaw back on
    /// Grace according to the reference notes on Chapter 7 (CH6_CH7.md). Caution: on
    /// glidefish's model L_g L_f h < 0 at Grace's glide (−0.535 1/s² per rad of tail, m0 = 40 g,
    /// r_p1 = 5 mm, `glidefish/tests/heading.rs`), and with the pure switching law
    /// ṡ ≈ L_g L_f h·u then has the sign of s; which sign brings yaw back is for the closed
    /// loop on the full model to show.
    #[default]
    Printed,
    /// u = +γ·sat(s/ε): the opposite sign, which drives yaw away (for the test that shows it).
    Opposite,
}

impl LawSign {
    /// +1 for the printed sign, −1 for the opposite.
    pub fn factor(self) -> f64 {
        match self {
            LawSign::Printed => 1.0,
            LawSign::Opposite => -1.0,
        }
    }
}

/// Where ė = ψ̇ comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum YawRateSource {
    /// From the gyro and the attitude by (7.4): ψ̇ = (sin φ·ω2 + cos φ·ω3)/cos θ.
    #[default]
    Gyro,
    /// The backward difference of the filtered yaw, (ψ_f(n) − ψ_f(n−1))/(t_n − t_{n−1})
    /// (0 at the first tick).
    FilteredDifference,
}

/// Everything the heading autopilot needs. [`HeadingSettings::default`] holds the gains of
/// Figs 7.1–7.7 (k0 = 10, k1 = 10, k2 = 1, k3 = 0.01) and the defaults chosen for what the
/// dissertation does not print.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct HeadingSettings {
    /// The yaw reference r (rad). Default 0.
    #[cfg_attr(feature = "serde", serde(rename = "reference_deg", serialize_with = "deg"))]
    pub reference: f64,
    /// k0 of the sliding surface s = ė + k0·e (7.16) (1/s, > 0). Default 10 (§7.3).
    #[cfg_attr(feature = "serde", serde(rename = "k0_per_s"))]
    pub k0: f64,
    /// k1 of γ (rad of tail per unit of ‖·‖^k2, ≥ 0). Default 10 (§7.3 uses 10, 30, 50).
    pub k1: f64,
    /// k2 of γ (the exponent, ≥ 0). Default 1 (§7.3 uses 0.8, 1, 1.2).
    pub k2: f64,
    /// k3 of γ (rad, ≥ 0). Default 0.01 (§7.3).
    pub k3: f64,
    /// The gain law: (7.26) or (7.25). Default (7.26), [`GainLaw::YawOnly`].
    pub gain: GainLaw,
    /// The boundary-layer width ε of sat(s/ε) (rad/s, > 0). Not printed; default 1 rad/s
    /// (a yaw error of 0.1 rad at k0 = 10 and ė = 0 is at the layer's edge).
    #[cfg_attr(feature = "serde", serde(rename = "epsilon_rad_s"))]
    pub epsilon: f64,
    /// The tail-angle limit: the command is clamped to ±`tail_limit` (rad, in (0, π/2]).
    /// Not printed; default 15° (the "tight" limit of `CH6_CH7.md`).
    #[cfg_attr(feature = "serde", serde(rename = "tail_limit_deg", serialize_with = "deg"))]
    pub tail_limit: f64,
    /// The sign of the law. Default: as printed.
    pub sign: LawSign,
    /// Where ė comes from. Default: the gyro (7.4).
    pub yaw_rate: YawRateSource,
    /// α of the (7.27) low-pass on the yaw reading ((0, 1], 1 = no filter). Default
    /// [`FirstOrderLowPass::SECTION_7_4_ALPHA_READING`] = 0.8, the likely reading of the
    /// OCR's ".B" (unconfirmed).
    pub alpha: f64,
}

impl Default for HeadingSettings {
    fn default() -> Self {
        HeadingSettings {
            reference: 0.0,
            k0: 10.0,
            k1: 10.0,
            k2: 1.0,
            k3: 0.01,
            gain: GainLaw::YawOnly,
            epsilon: 1.0,
            tail_limit: 15f64.to_radians(),
            sign: LawSign::Printed,
            yaw_rate: YawRateSource::Gyro,
            alpha: FirstOrderLowPass::SECTION_7_4_ALPHA_READING,
        }
    }
}

/// A heading-autopilot setting out of range.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum HeadingError {
    /// `field` = `value` is not allowed; `allowed` says what is.
    InvalidSetting { field: &'static str, value: f64, allowed: &'static str },
    /// The yaw filter's setting (α).
    Filter(FilterError),
}

impl fmt::Display for HeadingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HeadingError::InvalidSetting { field, value, allowed } => {
                write!(f, "invalid heading setting {field} = {value}: {allowed}")
            }
            HeadingError::Filter(e) => write!(f, "invalid heading yaw filter: {e}"),
        }
    }
}

impl core::error::Error for HeadingError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            HeadingError::Filter(e) => Some(e),
            HeadingError::InvalidSetting { .. } => None,
        }
    }
}

impl From<FilterError> for HeadingError {
    fn from(e: FilterError) -> Self {
        HeadingError::Filter(e)
    }
}

impl HeadingSettings {
    /// Every setting in range, or the first that is not.
    pub fn validate(&self) -> Result<(), HeadingError> {
        let bad = |field, value, allowed| Err(HeadingError::InvalidSetting { field, value, allowed });
        if !self.reference.is_finite() {
            return bad("reference", self.reference, "must be finite (rad)");
        }
        if !(self.k0.is_finite() && self.k0 > 0.0) {
            return bad("k0", self.k0, "must be positive and finite (1/s)");
        }
        for (field, v) in [("k1", self.k1), ("k2", self.k2), ("k3", self.k3)] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(field, v, "must be finite and ≥ 0");
            }
        }
        if !(self.epsilon.is_finite() && self.epsilon > 0.0) {
            return bad("epsilon", self.epsilon, "the boundary layer ε must be positive and finite (rad/s)");
        }
        if !(self.tail_limit > 0.0 && self.tail_limit <= FRAC_PI_2) {
            return bad("tail_limit", self.tail_limit, "must lie in (0, π/2] (rad)");
        }
        if let GainLaw::FullState { equilibrium } = &self.gain {
            if let Some(&v) = equilibrium.iter().find(|v| !v.is_finite()) {
                return bad("equilibrium", v, "every entry of x_e must be finite");
            }
        }
        FirstOrderLowPass::new(self.alpha)?;
        Ok(())
    }
}

/// An angle held in rad, written in degrees (glidefish's output convention: angles in deg,
/// under keys ending `_deg`; the law's coefficients k1, k2, k3 stay as printed).
#[cfg(feature = "serde")]
fn deg<S: serde::Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64(x.to_degrees())
}
