//! The region map and its curves as flat records (display units in the keys, as in
//! [`crate::continuation::record`]): one row per grid cell, and one row per curve point
//! followed by one per codimension-two point of that curve.

use super::curve::{Codim2Kind, Curve, CurveKind};
use super::region::{RegionClass, RegionMap};
use super::systems::Plane;
use crate::dynamics::Controls;
use crate::equilibrium::record::Labelled;

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// One grid cell.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct CellRow {
    pub m0_kg: f64,
    pub r_p1_m: f64,
    pub tail_deg: f64,
    pub spirals: usize,
    pub stable_spirals: usize,
    pub class: RegionClass,
    /// 0 no spiral, 1 one stable, 2 coexisting, 3 only unstable, 4 not traced.
    pub class_code: usize,
}

impl CellRow {
    pub fn rows(map: &RegionMap) -> Vec<CellRow> {
        map.cells
            .iter()
            .map(|c| {
                let u = map.plane.controls(&map.fixed, c.first, c.second);
                CellRow { m0_kg: u.m0, r_p1_m: u.r_p1, tail_deg: u.tail * DEG, spirals: c.spirals, stable_spirals: c.stable, class: c.class, class_code: c.class.code() }
            })
            .collect()
    }
}

/// One point of a curve, or one codimension-two point on it.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct CurveRow {
    /// Which curve (0, 1, … in the order traced).
    pub curve: usize,
    pub kind: CurveKind,
    /// LP or H for a curve point; CP, BT or ZH for a codimension-two point.
    pub label: &'static str,
    /// The point's index on its curve (a codimension-two point: the point before it).
    pub index: usize,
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
    /// Hopf curves: the critical pair's frequency ω (rad/s).
    pub hopf_frequency_rad_s: Option<f64>,
    /// Codimension-two points: the test function there (0 at the exact point).
    pub test_value: Option<f64>,
}

fn fields(plane: Plane, fixed: &Controls, p: f64, q: f64, x: &[f64; 6]) -> (Controls, [f64; 6]) {
    (plane.controls(fixed, p, q), [x[0] * DEG, x[1] * DEG, x[2], x[3], x[4] * DEG, x[5] * DEG])
}

impl CurveRow {
    /// The rows of `curves` (traced with the third control at its value in `fixed`).
    pub fn rows(curves: &[Curve], fixed: &Controls) -> Vec<CurveRow> {
        let mut out = Vec::new();
        for (k, c) in curves.iter().enumerate() {
            let row = |label: &'static str, index: usize, p: f64, q: f64, x: &[f64; 6], freq: Option<f64>, test: Option<f64>| {
                let (u, s) = fields(c.plane, fixed, p, q, x);
                CurveRow { curve: k, kind: c.kind, label, index, m0_kg: u.m0, r_p1_m: u.r_p1, tail_deg: u.tail * DEG, theta_deg: s[0], phi_deg: s[1], w3_rad_s: s[2], speed_m_s: s[3], alpha_deg: s[4], beta_deg: s[5], hopf_frequency_rad_s: freq, test_value: test }
            };
            out.extend(c.points.iter().enumerate().map(|(i, pt)| row(c.kind.label(), i, pt.first, pt.second, &pt.x, pt.frequency, None)));
            out.extend(c.codim2.iter().map(|q| row(q.kind.label(), q.after, q.first, q.second, &q.x, q.frequency, Some(q.test))));
        }
        out
    }
}

impl Codim2Kind {
    pub fn describe(self) -> &'static str {
        match self {
            Codim2Kind::Cusp => "cusp",
            Codim2Kind::BogdanovTakens => "Bogdanov–Takens point",
            Codim2Kind::ZeroHopf => "zero-Hopf point",
        }
    }
}

impl Labelled for CellRow {
    const LABELS: &'static [(&'static str, &'static str)] = &[
        ("m0_kg", "m0 (kg)"),
        ("r_p1_m", "r_p1 (m)"),
        ("tail_deg", "tail angle (deg)"),
        ("spirals", "steady spirals"),
        ("stable_spirals", "stable steady spirals"),
        ("class", "region"),
        ("class_code", "region code"),
    ];
}

impl Labelled for CurveRow {
    const LABELS: &'static [(&'static str, &'static str)] = &[
        ("curve", "curve"),
        ("kind", "kind"),
        ("label", "label"),
        ("index", "point"),
        ("m0_kg", "m0 (kg)"),
        ("r_p1_m", "r_p1 (m)"),
        ("tail_deg", "tail angle (deg)"),
        ("theta_deg", "pitch θ (deg)"),
        ("phi_deg", "roll φ (deg)"),
        ("w3_rad_s", "ω3 (rad/s)"),
        ("V_m_s", "speed V (m/s)"),
        ("alpha_deg", "angle of attack α (deg)"),
        ("beta_deg", "sideslip β (deg)"),
        ("hopf_frequency_rad_s", "Hopf: frequency (rad/s)"),
        ("test_value", "codim-2 test function"),
    ];
}
