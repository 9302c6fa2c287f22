//! The model beside the log: for each steady segment, the vehicle's steady glide
//! ([`glide::solve`], §4.1, eqs 4.7–4.9) or spiral ([`spiral::solve`], §5.1) at the logged
//! controls, and per quantity the model value, the logged mean, their difference and the
//! difference in the log's own noise units (difference / the segment's standard deviation).
//!
//! Quantities: pitch θ, roll φ, depth rate (glide: −V sin θ_g, θ_g = θ − α; spiral: the
//! vertical component k·v of the velocity, eq 5.5's ansatz), yaw rate (glide 0; spiral ω3, the
//! rate about the inertial vertical), and, where GPS fixes bracket the segment, the
//! horizontal speed (glide: V cos θ_g; a spiral's mean horizontal speed over a turn is 0 and
//! is not compared).

use super::segments::{Segment, Stat};
use super::FieldLogError;
use crate::dynamics::{Controls, Model};
use crate::equilibrium::{glide, spiral, NewtonOptions};
use crate::identify::MotionKind;

/// One quantity of one segment, SI (angles in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Compared {
    pub quantity: &'static str,
    /// The SI unit of `model`, `log`, `difference`, `std`.
    pub unit: &'static str,
    pub model: f64,
    pub log: f64,
    /// model − log.
    pub difference: f64,
    /// The log's standard deviation of the quantity in the segment.
    pub std: f64,
    /// difference / std (NaN where std is 0).
    pub in_std: f64,
}

/// The model against one segment.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SegmentComparison {
    pub segment: usize,
    pub kind: &'static str,
    /// The model's speed V (m/s) and angle of attack α (rad) at the logged controls.
    #[cfg_attr(feature = "serde", serde(rename = "model_speed_m_s"))]
    pub speed: f64,
    #[cfg_attr(feature = "serde", serde(rename = "model_alpha_rad"))]
    pub alpha: f64,
    pub quantities: Vec<Compared>,
    /// The model's solved unknowns ((θ, V, α) or (θ, φ, ω3, V, α, β)), the warm start of the
    /// calibration.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub state: Vec<f64>,
}

fn compared(quantity: &'static str, unit: &'static str, model: f64, log: Stat) -> Compared {
    let difference = model - log.mean;
    Compared { quantity, unit, model, log: log.mean, difference, std: log.std, in_std: if log.std > 0.0 { difference / log.std } else { f64::NAN } }
}

/// The model at the logged controls of each segment.
pub fn compare(model: &Model, segments: &[Segment], opts: &NewtonOptions) -> Result<Vec<SegmentComparison>, FieldLogError> {
    segments.iter().map(|s| compare_one(model, s, opts)).collect()
}

fn compare_one(model: &Model, s: &Segment, opts: &NewtonOptions) -> Result<SegmentComparison, FieldLogError> {
    let failed = |source| FieldLogError::Equilibrium { segment: s.index, kind: s.kind.as_str(), controls: describe_controls(&s.controls), source };
    match s.kind.motion() {
        MotionKind::Glide => {
            let g = glide::solve(model, Controls { tail: 0.0, ..s.controls }, None, opts).map_err(failed)?;
            let mut q = vec![
                compared("pitch", "rad", g.theta, s.pitch),
                compared("roll", "rad", 0.0, s.roll),
                compared("depth_rate", "m/s", g.vertical_speed, s.depth_rate),
                compared("yaw_rate", "rad/s", 0.0, s.yaw_rate),
            ];
            if let Some(f) = s.fixes {
                // one travel over the fix interval: no spread to compare against
                q.push(compared("horizontal_speed", "m/s", g.horizontal_speed, Stat { mean: f.speed, std: 0.0, sem: 0.0 }));
            }
            Ok(SegmentComparison { segment: s.index, kind: s.kind.as_str(), speed: g.speed, alpha: g.alpha, quantities: q, state: vec![g.theta, g.speed, g.alpha] })
        }
        MotionKind::Spiral => {
            let p = spiral::solve(model, s.controls, None, opts).map_err(failed)?;
            let q = vec![
                compared("pitch", "rad", p.theta, s.pitch),
                compared("roll", "rad", p.phi, s.roll),
                compared("depth_rate", "m/s", p.vertical_speed, s.depth_rate),
                compared("yaw_rate", "rad/s", p.w3, s.yaw_rate),
            ];
            Ok(SegmentComparison { segment: s.index, kind: s.kind.as_str(), speed: p.speed, alpha: p.alpha, quantities: q, state: p.state().to_vec() })
        }
    }
}

/// "m0 = 40 g, r_p1 = 5 mm, tail = 30°", for messages.
pub fn describe_controls(u: &Controls) -> String {
    use crate::units::format_number;
    format!("m0 = {} g, r_p1 = {} mm, tail = {}°", format_number(u.m0 * 1e3), format_number(u.r_p1 * 1e3), format_number(u.tail.to_degrees()))
}
