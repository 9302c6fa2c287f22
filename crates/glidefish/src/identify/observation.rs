//! Observations: one steady motion (spiral or glide) with its controls and the outputs that
//! were measured, each with its standard deviation.

use std::fmt;

use crate::dynamics::Controls;
use crate::units::Dimension;

/// Which steady motion an observation is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotionKind {
    /// A steady spiral (§5.1–5.2), unknowns (θ, φ, ω3, V, α, β).
    Spiral,
    /// A steady glide in the sagittal plane (§4.1), unknowns (θ, V, α), tail angle 0.
    Glide,
}

impl MotionKind {
    pub fn as_str(self) -> &'static str {
        match self {
            MotionKind::Spiral => "spiral",
            MotionKind::Glide => "glide",
        }
    }
}

/// An observable output of a steady motion, in SI units (angles in rad).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Output {
    /// Pitch θ (rad).
    Theta,
    /// Roll φ (rad); spirals only.
    Phi,
    /// Rate about the inertial vertical ω3 (rad/s); spirals only.
    W3,
    /// Speed V (m/s).
    Speed,
    /// Angle of attack α (rad).
    Alpha,
    /// Sideslip β (rad); spirals only.
    Beta,
    /// Vertical speed k·v with the sideslip component (m/s, positive descending); spirals,
    /// and glides (−V sin θ_g, the depth rate a field log measures).
    VerticalSpeed,
    /// Turning radius √(V² − ż²)/|ω3| (m); spirals.
    Radius,
    /// The dissertation's vertical speed without the v2 component (Table 5.2, m/s); spirals.
    VerticalSpeedDissertation,
    /// The dissertation's radius from that vertical speed (Table 5.2, m); spirals.
    RadiusDissertation,
    /// Glide angle θ_g = θ − α (rad, positive gliding up); glides only.
    GlideAngle,
}

impl Output {
    /// Every output, in report order.
    pub const ALL: [Output; 11] = [
        Output::Theta,
        Output::Phi,
        Output::W3,
        Output::Speed,
        Output::Alpha,
        Output::Beta,
        Output::VerticalSpeed,
        Output::Radius,
        Output::VerticalSpeedDissertation,
        Output::RadiusDissertation,
        Output::GlideAngle,
    ];

    /// Short name: `theta`, `phi`, `w3`, `V`, `alpha`, `beta`, `V_vertical`, `R`,
    /// `V_vertical_dissertation`, `R_dissertation`, `theta_g`.
    pub fn name(self) -> &'static str {
        match self {
            Output::Theta => "theta",
            Output::Phi => "phi",
            Output::W3 => "w3",
            Output::Speed => "V",
            Output::Alpha => "alpha",
            Output::Beta => "beta",
            Output::VerticalSpeed => "V_vertical",
            Output::Radius => "R",
            Output::VerticalSpeedDissertation => "V_vertical_dissertation",
            Output::RadiusDissertation => "R_dissertation",
            Output::GlideAngle => "theta_g",
        }
    }

    /// The output of a short name (see [`Output::name`]).
    pub fn from_name(name: &str) -> Option<Output> {
        Output::ALL.iter().copied().find(|o| o.name() == name)
    }

    /// The dimension of the output.
    pub fn dimension(self) -> Dimension {
        match self {
            Output::Theta | Output::Phi | Output::Alpha | Output::Beta | Output::GlideAngle => Dimension::ANGLE,
            Output::W3 => Dimension::ANGULAR_RATE,
            Output::Speed | Output::VerticalSpeed | Output::VerticalSpeedDissertation => Dimension::SPEED,
            Output::Radius | Output::RadiusDissertation => Dimension::LENGTH,
        }
    }

    /// Whether the output is an angle (residuals are wrapped to (−π, π]).
    pub fn is_angle(self) -> bool {
        self.dimension() == Dimension::ANGLE
    }

    /// Whether a motion of `kind` has this output.
    pub fn applies_to(self, kind: MotionKind) -> bool {
        match kind {
            MotionKind::Spiral => self != Output::GlideAngle,
            MotionKind::Glide => matches!(self, Output::Theta | Output::Speed | Output::Alpha | Output::GlideAngle | Output::VerticalSpeed),
        }
    }
}

impl fmt::Display for Output {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One measured output: value and standard deviation σ, SI (angles in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    pub output: Output,
    pub value: f64,
    pub sigma: f64,
}

/// One observed steady motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Names the row in messages and reports (e.g. `"table_5_2.csv:7"`).
    pub label: String,
    pub kind: MotionKind,
    /// Controls, SI; `tail` = 0 for a glide.
    pub controls: Controls,
    /// The centre of gravity below the geometric centre (m), if the data give it per row
    /// (Table 4.1). The row's model then has m_w·r_w3 = z_cg · M with M the problem's
    /// [`Problem::zcg_mass`] (or the fitted `zcg_mass` parameter); `mw_rw3` itself cannot
    /// then be fitted.
    pub z_cg: Option<f64>,
    pub measurements: Vec<Measurement>,
}

/// Half a unit of the last printed digit of a number as written (`"-44.5"` → 0.05,
/// `"0.0698"` → 0.00005, `"25"` → 0.5, `"1.5e-3"` → 0.00005): the largest error that
/// rounding to the printed digits can make, in the cell's own units. `None` if the text is
/// not a plain decimal number.
///
/// This is the default σ of a transcribed table value. It is an upper bound of the rounding
/// error; the standard deviation of a rounding error uniformly spread over that interval is
/// 1/√3 of it, so a fit whose only error is rounding has an expected reduced chi-square of
/// about 1/3.
pub fn printed_rounding(cell: &str) -> Option<f64> {
    let t = cell.trim().replace('\u{2212}', "-");
    t.parse::<f64>().ok().filter(|v| v.is_finite())?;
    let (mantissa, exponent) = match t.find(['e', 'E']) {
        Some(i) => (&t[..i], t[i + 1..].parse::<i32>().ok()?),
        None => (&t[..], 0),
    };
    let mantissa = mantissa.trim_start_matches(['+', '-']);
    if mantissa.is_empty() || !mantissa.chars().all(|c| c.is_ascii_digit() || c == '.') {
        return None;
    }
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    Some(0.5 * 10f64.powi(exponent - decimals))
}
