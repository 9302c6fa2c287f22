//! A branch as flat records: one row per branch point and one per special point, in
//! display units with the unit in the key (`tail_deg`, `theta_deg`, `V_m_s`), the shape every
//! front end prints. Labels in the order the fields serialize ([`Labelled`]).

use super::branch::{Branch, BranchEnd, BranchPoint, BranchStats, SpecialCheck, SpecialKind, SpecialPoint};
use super::family::Parameter;
use crate::dynamics::Controls;
use crate::equilibrium::record::{Eigenvalue, Labelled};
use crate::equilibrium::spiral;
use crate::units::decimal::snap;
use crate::vehicle::Control;

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// Which motion a branch follows (the unknowns of its rows).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(rename_all = "snake_case"))]
pub enum BranchMotion {
    SteadySpiral,
    SteadyGlide,
}

/// The steady motion at one point of a branch (spiral or glide; a glide has φ = ω3 = β = 0).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MotionFields {
    pub m0_kg: f64,
    pub r_p1_m: f64,
    pub tail_deg: f64,
    /// The varied parameter's value in its display unit (the control's column repeats it).
    pub parameter_value: f64,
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
    /// Turning radius √(V² − ż²)/|ω3| (m); none for a straight glide.
    #[cfg_attr(feature = "serde", serde(rename = "R_m"))]
    pub radius_m: Option<f64>,
    pub stable: bool,
    /// Eigenvalues of the 8-state linearisation with positive real part.
    pub unstable_eigenvalues: usize,
    /// Largest real part (1/s).
    pub spectral_abscissa_per_s: f64,
    pub eigenvalues: Vec<Eigenvalue>,
}

/// One row per branch point.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BranchRow {
    pub index: usize,
    /// Scaled arclength from the start.
    pub arclength: f64,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub motion: MotionFields,
    /// Parameter component of the unit tangent (changes sign at a fold).
    pub tangent_parameter: f64,
    pub corrector_iterations: usize,
    pub residual_norm: f64,
}

/// One row per special point.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SpecialRow {
    pub kind: SpecialKind,
    /// LP, H, BP, ZC.
    pub label: &'static str,
    /// Between branch rows `after` and `after + 1`.
    pub after: usize,
    pub arclength: f64,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub motion: MotionFields,
    /// Fold: |λ|min/|λ|max of the steady-state Jacobian F_x (0 at an exact fold).
    pub fold_relative_eigenvalue: Option<f64>,
    /// Hopf: real part of the critical pair (1/s; 0 at an exact Hopf point) …
    pub hopf_real_part_per_s: Option<f64>,
    /// … and its imaginary part (rad/s), the frequency of the oscillation born there …
    pub hopf_frequency_rad_s: Option<f64>,
    /// … and the period 2π/ω (s).
    pub hopf_period_s: Option<f64>,
    /// Branch point or real crossing: the real eigenvalue nearest zero (1/s).
    pub zero_eigenvalue_per_s: Option<f64>,
    pub locate_iterations: usize,
}

/// A whole branch as records.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BranchRecord {
    pub vehicle: String,
    pub motion: BranchMotion,
    /// The varied parameter's name (`tail`, `m0`, `r_p1`, `KL_alpha`) and display unit.
    pub parameter: String,
    pub parameter_unit: &'static str,
    pub branch: Vec<BranchRow>,
    pub special_points: Vec<SpecialRow>,
    pub end: BranchEnd,
    /// How the decreasing side ended, for a branch traced both ways.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub start_end: Option<BranchEnd>,
    pub diagnostics: BranchStats,
}

fn motion_fields(b: &Branch, motion: BranchMotion, fixed: &Controls, p: f64, x: &[f64], st: &crate::stability::Stability) -> MotionFields {
    let mut u = *fixed;
    match b.parameter {
        Parameter::Control(Control::M0) => u.m0 = p,
        Parameter::Control(Control::RP1) => u.r_p1 = p,
        Parameter::Control(Control::Tail) => u.tail = p,
        Parameter::Coefficient(_) => {}
    }
    let s = match motion {
        BranchMotion::SteadySpiral => [x[0], x[1], x[2], x[3], x[4], x[5]],
        BranchMotion::SteadyGlide => [x[0], 0.0, 0.0, x[1], x[2], 0.0],
    };
    let (k, v, _) = spiral::ansatz(&s);
    let vz = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    let radius = (s[2] != 0.0).then(|| (s[3] * s[3] - vz * vz).max(0.0).sqrt() / s[2].abs());
    MotionFields {
        // the controls as the decimals they were given as (units::decimal)
        m0_kg: snap(u.m0),
        r_p1_m: snap(u.r_p1),
        tail_deg: snap(u.tail * DEG),
        parameter_value: p * b.parameter.display_unit().1,
        theta_deg: s[0] * DEG,
        phi_deg: s[1] * DEG,
        w3_rad_s: s[2],
        speed_m_s: s[3],
        alpha_deg: s[4] * DEG,
        beta_deg: s[5] * DEG,
        vertical_speed_m_s: vz,
        radius_m: radius,
        stable: st.stable,
        unstable_eigenvalues: st.eigenvalues.iter().filter(|z| z.re > 0.0).count(),
        spectral_abscissa_per_s: st.spectral_abscissa,
        eigenvalues: Eigenvalue::list(&st.eigenvalues),
    }
}

impl BranchRecord {
    /// The records of `branch` traced with the other controls at `fixed`.
    pub fn new(vehicle: &str, motion: BranchMotion, fixed: &Controls, branch: &Branch) -> Self {
        let row = |i: usize, p: &BranchPoint| BranchRow {
            index: i,
            arclength: p.arclength,
            motion: motion_fields(branch, motion, fixed, p.parameter, &p.x, &p.stability),
            tangent_parameter: p.tangent_parameter,
            corrector_iterations: p.corrector_iterations,
            residual_norm: p.residual,
        };
        let special = |q: &SpecialPoint| {
            let (mut fold, mut re, mut freq, mut zero) = (None, None, None, None);
            match q.check {
                SpecialCheck::Fold { relative, .. } => fold = Some(relative),
                SpecialCheck::Hopf { real_part, frequency } => {
                    re = Some(real_part);
                    freq = Some(frequency);
                }
                SpecialCheck::ZeroEigenvalue { eigenvalue } => zero = eigenvalue.is_finite().then_some(eigenvalue),
            }
            SpecialRow {
                kind: q.kind,
                label: q.kind.label(),
                after: q.after,
                arclength: q.arclength,
                motion: motion_fields(branch, motion, fixed, q.parameter, &q.x, &q.stability),
                fold_relative_eigenvalue: fold,
                hopf_real_part_per_s: re,
                hopf_frequency_rad_s: freq,
                hopf_period_s: freq.filter(|w| *w > 0.0).map(|w| 2.0 * std::f64::consts::PI / w),
                zero_eigenvalue_per_s: zero,
                locate_iterations: q.locate_iterations,
            }
        };
        BranchRecord {
            vehicle: vehicle.to_string(),
            motion,
            parameter: branch.parameter.name().to_string(),
            parameter_unit: branch.parameter.display_unit().0,
            branch: branch.points.iter().enumerate().map(|(i, p)| row(i, p)).collect(),
            special_points: branch.special.iter().map(special).collect(),
            end: branch.end.clone(),
            start_end: branch.start_end.clone(),
            diagnostics: branch.stats,
        }
    }
}

impl Labelled for BranchRow {
    const LABELS: &'static [(&'static str, &'static str)] = &[
        ("index", "point"),
        ("arclength", "arclength (scaled)"),
        ("m0_kg", "m0 (kg)"),
        ("r_p1_m", "r_p1 (m)"),
        ("tail_deg", "tail angle (deg)"),
        ("parameter_value", "parameter (display unit)"),
        ("theta_deg", "pitch θ (deg)"),
        ("phi_deg", "roll φ (deg)"),
        ("w3_rad_s", "ω3 (rad/s)"),
        ("V_m_s", "speed V (m/s)"),
        ("alpha_deg", "angle of attack α (deg)"),
        ("beta_deg", "sideslip β (deg)"),
        ("V_vertical_m_s", "vertical speed (m/s, + descending)"),
        ("R_m", "turning radius (m)"),
        ("stable", "locally asymptotically stable"),
        ("unstable_eigenvalues", "eigenvalues with Re > 0"),
        ("spectral_abscissa_per_s", "largest Re λ (1/s)"),
        ("eigenvalues", "eigenvalues (1/s, 8 states φ,θ,v,ω)"),
        ("tangent_parameter", "tangent's parameter component"),
        ("corrector_iterations", "corrector iterations"),
        ("residual_norm", "residual ‖F‖∞"),
    ];
}

impl Labelled for SpecialRow {
    const LABELS: &'static [(&'static str, &'static str)] = &[
        ("kind", "kind"),
        ("label", "label"),
        ("after", "after point"),
        ("arclength", "arclength (scaled)"),
        ("m0_kg", "m0 (kg)"),
        ("r_p1_m", "r_p1 (m)"),
        ("tail_deg", "tail angle (deg)"),
        ("parameter_value", "parameter (display unit)"),
        ("theta_deg", "pitch θ (deg)"),
        ("phi_deg", "roll φ (deg)"),
        ("w3_rad_s", "ω3 (rad/s)"),
        ("V_m_s", "speed V (m/s)"),
        ("alpha_deg", "angle of attack α (deg)"),
        ("beta_deg", "sideslip β (deg)"),
        ("V_vertical_m_s", "vertical speed (m/s, + descending)"),
        ("R_m", "turning radius (m)"),
        ("stable", "locally asymptotically stable"),
        ("unstable_eigenvalues", "eigenvalues with Re > 0"),
        ("spectral_abscissa_per_s", "largest Re λ (1/s)"),
        ("eigenvalues", "eigenvalues (1/s, 8 states φ,θ,v,ω)"),
        ("fold_relative_eigenvalue", "fold: |λ|min/|λ|max of F_x"),
        ("hopf_real_part_per_s", "Hopf: Re λ of the critical pair (1/s)"),
        ("hopf_frequency_rad_s", "Hopf: frequency (rad/s)"),
        ("hopf_period_s", "Hopf: period (s)"),
        ("zero_eigenvalue_per_s", "zero eigenvalue (1/s)"),
        ("locate_iterations", "locating iterations"),
    ];
}
