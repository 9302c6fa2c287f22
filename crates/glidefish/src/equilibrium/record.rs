//! Steady motions as flat records: display units, keys that carry the unit (`theta_deg`,
//! `V_m_s`, `w3_rad_s`), the shape every front end prints (JSON, CSV, tables, Python dicts).
//!
//! The keys are the public interface of `glidefish glide`, `spiral` and `sweep`; tests pin
//! them. Each record type lists its keys with a human label in [`Labelled::LABELS`], in the
//! order the fields serialize.

use nalgebra::Complex;

use super::glide::Glide;
use super::spiral::Spiral;
use super::NewtonReport;
use crate::stability::Stability;
use crate::units::decimal::snap;

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// Keys and human labels of a record's fields, in serialization order.
pub trait Labelled {
    const LABELS: &'static [(&'static str, &'static str)];
}

/// An eigenvalue (1/s).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Eigenvalue {
    pub re: f64,
    pub im: f64,
}

impl Eigenvalue {
    pub fn list(ev: &[Complex<f64>]) -> Vec<Eigenvalue> {
        ev.iter().map(|z| Eigenvalue { re: z.re, im: z.im }).collect()
    }
}

/// `[re, im]` pairs serialized as `{"re", "im"}` objects: the one JSON form of eigenvalues
/// and poles in every output (docs/output-conventions.md).
#[cfg(feature = "serde")]
pub fn pairs_as_objects<S: serde::Serializer>(v: &[[f64; 2]], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter().map(|z| Eigenvalue { re: z[0], im: z[1] }))
}

/// The stability fields of a steady-motion record.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StabilityFields {
    /// Eigenvalues of the true linearisation (1/s; 8 states φ, θ, v, ω).
    pub eigenvalues: Vec<Eigenvalue>,
    /// Locally asymptotically stable.
    pub stable: bool,
    /// −1/max Re λ (s); none when not stable (there is no decay to time).
    pub slowest_time_constant_s: Option<f64>,
}

impl From<&Stability> for StabilityFields {
    fn from(s: &Stability) -> Self {
        StabilityFields { eigenvalues: Eigenvalue::list(&s.eigenvalues), stable: s.stable, slowest_time_constant_s: s.stable.then_some(s.slowest_time_constant) }
    }
}

/// The Newton diagnostics of a steady-motion record.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SolveFields {
    pub iterations: usize,
    /// ‖f‖∞ at the solution.
    pub residual_norm: f64,
    pub jacobian_condition: f64,
    /// Which start succeeded, in words.
    pub start: String,
}

impl SolveFields {
    fn new<const N: usize>(r: &NewtonReport<N>, start: &super::Start) -> Self {
        SolveFields { iterations: r.iterations, residual_norm: r.residual_norm, jacobian_condition: r.jacobian_condition, start: start.to_string() }
    }
}

/// A steady spiral (§5.1–5.2) with its helix (§8.1), stability and diagnostics.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SpiralRecord {
    pub vehicle: String,
    pub m0_kg: f64,
    pub r_p1_m: f64,
    pub tail_deg: f64,
    pub theta_deg: f64,
    pub phi_deg: f64,
    pub w3_rad_s: f64,
    #[cfg_attr(feature = "serde", serde(rename = "V_m_s"))]
    pub speed_m_s: f64,
    pub alpha_deg: f64,
    pub beta_deg: f64,
    /// Positive descending, with the sideslip component.
    #[cfg_attr(feature = "serde", serde(rename = "V_vertical_m_s"))]
    pub vertical_speed_m_s: f64,
    #[cfg_attr(feature = "serde", serde(rename = "R_m"))]
    pub radius_m: f64,
    pub curvature_per_m: f64,
    pub torsion_per_m: f64,
    /// The dissertation's variant without v2 (Table 5.2, eq 5.5).
    #[cfg_attr(feature = "serde", serde(rename = "V_vertical_dissertation_m_s"))]
    pub vertical_speed_dissertation_m_s: f64,
    /// The dissertation's radius, eq (5.6).
    #[cfg_attr(feature = "serde", serde(rename = "R_dissertation_m"))]
    pub radius_dissertation_m: f64,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub stability: StabilityFields,
    /// Eigenvalues by the dissertation's recipe (5.24), when asked for: not a true Jacobian.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub eigenvalues_as_printed: Option<Vec<Eigenvalue>>,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub solve: SolveFields,
    /// Newton iterations of the inverse solve (§8.3.1), for an inverse spiral.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub inverse_iterations: Option<usize>,
}

impl SpiralRecord {
    pub fn new(vehicle: &str, s: &Spiral, st: &Stability, as_printed: Option<&Stability>) -> Self {
        SpiralRecord {
            vehicle: vehicle.to_string(),
            // the controls are the key columns: the decimals they were given as (units::decimal)
            m0_kg: snap(s.controls.m0),
            r_p1_m: snap(s.controls.r_p1),
            tail_deg: snap(s.controls.tail * DEG),
            theta_deg: s.theta * DEG,
            phi_deg: s.phi * DEG,
            w3_rad_s: s.w3,
            speed_m_s: s.speed,
            alpha_deg: s.alpha * DEG,
            beta_deg: s.beta * DEG,
            vertical_speed_m_s: s.vertical_speed,
            radius_m: s.radius,
            curvature_per_m: s.curvature,
            torsion_per_m: s.torsion,
            vertical_speed_dissertation_m_s: s.vertical_speed_dissertation,
            radius_dissertation_m: s.radius_dissertation,
            stability: st.into(),
            eigenvalues_as_printed: as_printed.map(|p| Eigenvalue::list(&p.eigenvalues)),
            solve: SolveFields::new(&s.newton, &s.start),
            inverse_iterations: None,
        }
    }
}

impl Labelled for SpiralRecord {
    const LABELS: &'static [(&'static str, &'static str)] = &[
        ("vehicle", "vehicle"),
        ("m0_kg", "m0 (kg)"),
        ("r_p1_m", "r_p1 (m)"),
        ("tail_deg", "tail angle (deg)"),
        ("theta_deg", "pitch θ (deg)"),
        ("phi_deg", "roll φ (deg)"),
        ("w3_rad_s", "ω3, rate about the vertical (rad/s)"),
        ("V_m_s", "speed V (m/s)"),
        ("alpha_deg", "angle of attack α (deg)"),
        ("beta_deg", "sideslip β (deg)"),
        ("V_vertical_m_s", "vertical speed (m/s, + descending)"),
        ("R_m", "turning radius (m)"),
        ("curvature_per_m", "curvature κ (1/m)"),
        ("torsion_per_m", "torsion τ (1/m)"),
        ("V_vertical_dissertation_m_s", "vertical speed, dissertation variant without v2 (m/s)"),
        ("R_dissertation_m", "turning radius, dissertation variant (m)"),
        ("eigenvalues", "eigenvalues (1/s, 8 states φ,θ,v,ω)"),
        ("stable", "locally asymptotically stable"),
        ("slowest_time_constant_s", "slowest time constant (s)"),
        ("eigenvalues_as_printed", "eigenvalues by recipe (5.24) — not a true Jacobian (1/s)"),
        ("iterations", "Newton iterations"),
        ("residual_norm", "residual ‖f‖∞"),
        ("jacobian_condition", "Jacobian condition number"),
        ("start", "start that succeeded"),
        ("inverse_iterations", "Newton iterations of the inverse solve"),
    ];
}

/// A steady glide in the sagittal plane (§4.1–4.2) with its stability and diagnostics.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct GlideRecord {
    pub vehicle: String,
    pub m0_kg: f64,
    pub r_p1_m: f64,
    #[cfg_attr(feature = "serde", serde(rename = "V_m_s"))]
    pub speed_m_s: f64,
    pub alpha_deg: f64,
    pub theta_deg: f64,
    /// θ − α, positive gliding up.
    pub glide_angle_deg: f64,
    #[cfg_attr(feature = "serde", serde(rename = "V_h_m_s"))]
    pub horizontal_speed_m_s: f64,
    /// Positive descending.
    #[cfg_attr(feature = "serde", serde(rename = "V_v_m_s"))]
    pub vertical_speed_m_s: f64,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub stability: StabilityFields,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub solve: SolveFields,
}

impl GlideRecord {
    pub fn new(vehicle: &str, g: &Glide, st: &Stability) -> Self {
        GlideRecord {
            vehicle: vehicle.to_string(),
            m0_kg: snap(g.m0),
            r_p1_m: snap(g.r_p1),
            speed_m_s: g.speed,
            alpha_deg: g.alpha * DEG,
            theta_deg: g.theta * DEG,
            glide_angle_deg: g.glide_angle * DEG,
            horizontal_speed_m_s: g.horizontal_speed,
            vertical_speed_m_s: g.vertical_speed,
            stability: st.into(),
            solve: SolveFields::new(&g.newton, &g.start),
        }
    }
}

impl Labelled for GlideRecord {
    const LABELS: &'static [(&'static str, &'static str)] = &[
        ("vehicle", "vehicle"),
        ("m0_kg", "m0 (kg)"),
        ("r_p1_m", "r_p1 (m)"),
        ("V_m_s", "speed V (m/s)"),
        ("alpha_deg", "angle of attack α (deg)"),
        ("theta_deg", "pitch θ (deg)"),
        ("glide_angle_deg", "glide angle θ−α (deg, + up)"),
        ("V_h_m_s", "horizontal speed (m/s)"),
        ("V_v_m_s", "vertical speed (m/s, + descending)"),
        ("eigenvalues", "eigenvalues (1/s, 8 states φ,θ,v,ω)"),
        ("stable", "locally asymptotically stable"),
        ("slowest_time_constant_s", "slowest time constant (s)"),
        ("iterations", "Newton iterations"),
        ("residual_norm", "residual ‖f‖∞"),
        ("jacobian_condition", "Jacobian condition number"),
        ("start", "start that succeeded"),
    ];
}

#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;
    use crate::dynamics::{Controls, Model};
    use crate::equilibrium::{glide, spiral, NewtonOptions};
    use crate::vehicle::builtin;

    /// The keys a record serializes, in order (serde_json's map sorts, so read them off the
    /// text).
    fn keys_in_order<T: serde::Serialize>(t: &T) -> Vec<String> {
        let text = serde_json::to_string(t).unwrap();
        let map: serde_json::Map<String, serde_json::Value> = serde_json::from_str(&text).unwrap();
        let mut keys: Vec<String> = map.keys().cloned().collect();
        keys.sort_by_key(|k| text.find(&format!("\"{k}\":")).unwrap());
        keys
    }

    fn labels<T: Labelled>() -> Vec<String> {
        T::LABELS.iter().map(|(k, _)| k.to_string()).collect()
    }

    #[test]
    fn labels_list_every_key_in_serialization_order() {
        let v = builtin::load("miniature-glider").unwrap();
        let model = Model::new(&v);
        let opts = NewtonOptions::default();
        let s = spiral::solve(&model, Controls::new(0.03, 0.005, 45f64.to_radians()), None, &opts).unwrap();
        let st = s.stability(&model).unwrap();
        let printed = s.stability_as_printed(&model).unwrap();
        let full = SpiralRecord { inverse_iterations: Some(3), ..SpiralRecord::new("m", &s, &st, Some(&printed)) };
        assert_eq!(keys_in_order(&full), labels::<SpiralRecord>());
        // the optional keys are left out when absent
        let plain = keys_in_order(&SpiralRecord::new("m", &s, &st, None));
        let expect: Vec<String> = labels::<SpiralRecord>().into_iter().filter(|k| k != "eigenvalues_as_printed" && k != "inverse_iterations").collect();
        assert_eq!(plain, expect);
        let g = glide::solve(&model, Controls::new(0.03, 0.005, 0.0), None, &opts).unwrap();
        assert_eq!(keys_in_order(&GlideRecord::new("m", &g, &g.stability(&model).unwrap())), labels::<GlideRecord>());
    }

    #[test]
    fn the_time_constant_of_an_unstable_motion_is_absent_not_infinite() {
        let unstable = Stability { eigenvalues: vec![Complex::new(0.1, 0.0)], stable: false, spectral_abscissa: 0.1, slowest_time_constant: f64::INFINITY };
        assert_eq!(StabilityFields::from(&unstable).slowest_time_constant_s, None);
        let stable = Stability { eigenvalues: vec![Complex::new(-0.5, 0.0)], stable: true, spectral_abscissa: -0.5, slowest_time_constant: 2.0 };
        assert_eq!(StabilityFields::from(&stable).slowest_time_constant_s, Some(2.0));
    }
}
