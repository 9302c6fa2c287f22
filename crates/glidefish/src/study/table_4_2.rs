//! Table 4.2 reproduced: every printed scale of the large-wing glider (§4.3) beside the
//! steady glide of the scaled model (eqs 4.7–4.9) under a scaling [`Law`], the cost
//! performance index (4.14) both as defined and as printed, and the table's own columns read
//! back through the index formula and the force balance (4.7)–(4.8) at the glide angle the
//! printed index stands for. [`curve`] is the dense computed curve of Figs 4.1–4.2
//! ([`crate::figures::scaling`]).
//!
//! ```
//! use glidefish::study::table_4_2::{compare, Law};
//! let v = glidefish::vehicle::builtin::load("miniature-glider").unwrap();
//! let rows = glidefish::reference::table_4_2().unwrap();
//! let t = compare(&v, &rows, Law::Table42, &Default::default()).unwrap();
//! let one = t.rows.iter().find(|r| r.table.scale == 1.0).unwrap();
//! assert!(one.computed.as_ref().unwrap().dhorizontal_speed_m_s.abs() < 0.01);
//! ```

use crate::dynamics::Model;
use crate::equilibrium::NewtonOptions;
use crate::reference::ScalingRow;
use crate::scaling::{self, Design, ScalingLaw};
use crate::Vehicle;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The scaling law of the study.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Law {
    /// Masses and m0 ∝ scale, S unchanged, C_M and r_p1 ∝ scale (Table 4.2's columns,
    /// [`ScalingLaw::table_4_2`]).
    #[cfg_attr(feature = "serde", serde(rename = "table-4.2"))]
    Table42,
    /// Geometric similarity: masses ∝ scale³, S ∝ scale², lengths ∝ scale
    /// ([`ScalingLaw::geometric`]).
    Geometric,
}

impl Law {
    /// The exponents of the law.
    pub fn law(self) -> ScalingLaw {
        match self {
            Law::Table42 => ScalingLaw::table_4_2(),
            Law::Geometric => ScalingLaw::geometric(),
        }
    }

    /// What the law does, for the table's heading.
    pub fn describe(self) -> &'static str {
        match self {
            Law::Table42 => "masses and m0 ∝ scale, S = 0.012 m² fixed, C_M and r_p1 ∝ scale (as Table 4.2's columns show)",
            Law::Geometric => "geometric similarity: masses ∝ scale³, S ∝ scale², lengths and C_M ∝ scale",
        }
    }

    /// The computed curves' label in Figs 4.1–4.2.
    pub fn curve_label(self) -> &'static str {
        match self {
            Law::Table42 => "computed (masses ∝ scale, S fixed)",
            Law::Geometric => "computed (geometric similarity)",
        }
    }
}

/// The steady glide of the scaled model at a row's scale, with computed − printed.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ScaledRow {
    pub mass_kg: f64,
    pub m0_kg: f64,
    #[cfg_attr(feature = "serde", serde(rename = "V_h_m_s"))]
    pub horizontal_speed_m_s: f64,
    #[cfg_attr(feature = "serde", serde(rename = "dV_h_m_s"))]
    pub dhorizontal_speed_m_s: f64,
    /// Positive descending.
    #[cfg_attr(feature = "serde", serde(rename = "V_v_m_s"))]
    pub vertical_speed_m_s: f64,
    #[cfg_attr(feature = "serde", serde(rename = "dV_v_m_s"))]
    pub dvertical_speed_m_s: f64,
    /// V_h/(V_v·m0), eq (4.14).
    pub cost_index_per_kg: f64,
    pub dcost_index_per_kg: f64,
    /// V/(V_v·m0), as the table's column was computed.
    pub cost_index_as_printed_per_kg: f64,
    pub dcost_index_as_printed_per_kg: f64,
    pub glide_ratio: f64,
    pub dglide_ratio: f64,
    pub alpha_deg: f64,
}

/// The force balance (4.7)–(4.8) at the glide angle of a row's printed index, with the 1:1
/// coefficients and S, and the m_w·r_w3 the pitch balance (4.9) needs there.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ForceBalanceRow {
    pub alpha_deg: f64,
    #[cfg_attr(feature = "serde", serde(rename = "V_h_m_s"))]
    pub horizontal_speed_m_s: f64,
    #[cfg_attr(feature = "serde", serde(rename = "dV_h_m_s"))]
    pub dhorizontal_speed_m_s: f64,
    #[cfg_attr(feature = "serde", serde(rename = "V_v_m_s"))]
    pub vertical_speed_m_s: f64,
    #[cfg_attr(feature = "serde", serde(rename = "dV_v_m_s"))]
    pub dvertical_speed_m_s: f64,
    /// m_w·r_w3 (kg·m) for (4.9) at the force-balance state of the scaled model.
    pub mw_rw3_needed_kg_m: f64,
    /// m_w·r_w3 (kg·m) of the scaled model under the law.
    pub mw_rw3_law_kg_m: f64,
}

/// A row's own columns: the index formula applied to its V_h, V_v, m0, and the glide angle
/// γ = −asin(1/(index·m0)) its printed index stands for.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct OwnColumns {
    #[cfg_attr(feature = "serde", serde(rename = "index_from_own_Vh_Vv"))]
    pub index_from_own_vh_vv: f64,
    pub index_as_printed_from_own: f64,
    pub glide_ratio_from_own: f64,
    pub gamma_from_index_deg: f64,
    /// `None` if the force balance has no solution there (the reason is among the failures).
    pub force_balance: Option<ForceBalanceRow>,
}

/// One row of Table 4.2 beside the computations.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Comparison {
    pub table: ScalingRow,
    /// `None` if the scaled glide could not be solved (the reason is among the failures).
    pub computed: Option<ScaledRow>,
    pub own: OwnColumns,
}

/// Table 4.2 reproduced.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Reproduction {
    pub law: Law,
    pub rows: Vec<Comparison>,
    pub notes: Vec<String>,
    pub failures: Vec<String>,
}

/// One point of the dense computed curve of Figs 4.1–4.2.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct CurvePoint {
    pub scale: f64,
    #[cfg_attr(feature = "serde", serde(rename = "V_h_m_s"))]
    pub horizontal_speed_m_s: f64,
    /// Eq (4.14).
    pub cost_index_per_kg: f64,
    pub cost_index_as_printed_per_kg: f64,
}

/// Why the table cannot be computed at all.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Table42Error {
    /// A row's scale is not positive (`line` of the table's file).
    #[error("line {line}: scale must be positive (got {scale})")]
    NonPositiveScale { line: usize, scale: f64 },
    #[error(transparent)]
    Scaling(#[from] scaling::ScalingError),
}

/// Compute every row of Table 4.2 from the 1:1 vehicle `base` (the built-in miniature glider,
/// m0 = 30 g, r_p1 = 5 mm: [`Design::table_4_2`]) scaled under `law`.
pub fn compare(base: &Vehicle, rows: &[ScalingRow], law: Law, opts: &NewtonOptions) -> Result<Reproduction, Table42Error> {
    let (scaling_law, design) = (law.law(), Design::table_4_2());
    let mut out = Reproduction {
        law,
        rows: Vec::new(),
        notes: vec![
            "Index: eq (4.14) defines V_h/(V_v·m0); the printed column agrees only with V/(V_v·m0) (speed along the path) to the rounding of the table's own V_h, V_v.".into(),
            "Under any consistent scaling of the §4.3 laws the glide angle is scale-invariant (all terms of 4.9 scale alike), so the falling glide ratio of the table is not reproduced; see docs/discrepancies.md.".into(),
        ],
        failures: Vec::new(),
    };
    // the 1:1 model with S fixed, for the force-balance reading of every row
    let base_model = Model::new(base);
    for r in rows {
        let (s, m0_t, vh_t, vv_t, idx_t, gr_t) = (r.scale, r.m0_kg, r.v_h_m_s, r.v_v_m_s, r.cost_index_per_kg, r.glide_ratio);
        if !(s > 0.0) {
            return Err(Table42Error::NonPositiveScale { line: r.line, scale: s });
        }
        let computed = match scaling::scaled_glide(base, &scaling_law, &design, s, opts) {
            Ok(g) => {
                let p = g.performance;
                Some(ScaledRow {
                    mass_kg: g.total_mass,
                    m0_kg: g.m0,
                    horizontal_speed_m_s: p.horizontal_speed,
                    dhorizontal_speed_m_s: p.horizontal_speed - vh_t,
                    vertical_speed_m_s: p.vertical_speed,
                    dvertical_speed_m_s: p.vertical_speed - vv_t,
                    cost_index_per_kg: p.cost_index,
                    dcost_index_per_kg: p.cost_index - idx_t,
                    cost_index_as_printed_per_kg: p.cost_index_as_printed,
                    dcost_index_as_printed_per_kg: p.cost_index_as_printed - idx_t,
                    glide_ratio: p.glide_ratio,
                    dglide_ratio: p.glide_ratio - gr_t,
                    alpha_deg: g.glide.alpha / DEG,
                })
            }
            Err(e) => {
                out.failures.push(format!("scale {s}: {e}"));
                None
            }
        };
        // the table's own columns
        let v_t = vh_t.hypot(vv_t);
        let gamma = scaling::glide_angle_from_printed_index(idx_t, m0_t);
        let force_balance = match scaling::glide_from_force_balance(&base_model, m0_t, gamma) {
            Ok(fb) => {
                let scaled = scaling::scale_vehicle(base, s, &scaling_law)?;
                let sm = Model::new(&scaled);
                let r_p1 = design.r_p1 * s; // r_p1 ∝ length under every law
                Some(ForceBalanceRow {
                    alpha_deg: fb.alpha / DEG,
                    horizontal_speed_m_s: fb.horizontal_speed,
                    dhorizontal_speed_m_s: fb.horizontal_speed - vh_t,
                    vertical_speed_m_s: fb.vertical_speed,
                    dvertical_speed_m_s: fb.vertical_speed - vv_t,
                    mw_rw3_needed_kg_m: scaling::implied_mw_rw3(&sm, m0_t, r_p1, fb.theta, fb.speed, fb.alpha),
                    mw_rw3_law_kg_m: sm.mw_rw[2],
                })
            }
            Err(e) => {
                out.failures.push(format!("scale {s} (force balance): {e}"));
                None
            }
        };
        let own = OwnColumns {
            index_from_own_vh_vv: scaling::cost_index(vh_t, vv_t, m0_t),
            index_as_printed_from_own: scaling::cost_index_as_printed(v_t, vv_t, m0_t),
            glide_ratio_from_own: scaling::glide_ratio(vh_t, vv_t),
            gamma_from_index_deg: gamma / DEG,
            force_balance,
        };
        out.rows.push(Comparison { table: r.clone(), computed, own });
    }
    Ok(out)
}

/// The computed curve of Figs 4.1–4.2: the scaled glide at 49 scales spaced evenly on a log
/// axis from 0.25 to 8 (scales whose glide cannot be solved are left out).
pub fn curve(base: &Vehicle, law: Law, opts: &NewtonOptions) -> Vec<CurvePoint> {
    let (scaling_law, design) = (law.law(), Design::table_4_2());
    let n = 48;
    let (lo, hi) = (0.25f64.ln(), 8f64.ln());
    (0..=n)
        .filter_map(|i| {
            let s = (lo + (hi - lo) * i as f64 / n as f64).exp();
            scaling::scaled_glide(base, &scaling_law, &design, s, opts).ok().map(|g| CurvePoint {
                scale: s,
                horizontal_speed_m_s: g.performance.horizontal_speed,
                cost_index_per_kg: g.performance.cost_index,
                cost_index_as_printed_per_kg: g.performance.cost_index_as_printed,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_4_2_rows_and_curve() {
        let v = crate::vehicle::builtin::load("miniature-glider").unwrap();
        let rows = crate::reference::table_4_2().unwrap();
        let t = compare(&v, &rows, Law::Table42, &NewtonOptions::default()).unwrap();
        assert!(t.failures.is_empty(), "{:?}", t.failures);
        assert_eq!(t.rows.len(), rows.len());
        for r in &t.rows {
            let c = r.computed.unwrap();
            // masses and m0 ∝ scale reproduce the table's mass and m0 columns
            assert!((c.m0_kg - r.table.m0_kg).abs() < 1e-3 * r.table.m0_kg, "{r:?}");
            // the printed index is V/(V_v·m0) of the table's own columns
            assert!((r.own.index_as_printed_from_own - r.table.cost_index_per_kg).abs() < 0.05 * r.table.cost_index_per_kg, "{r:?}");
            assert!(r.own.force_balance.is_some());
        }
        let c = curve(&v, Law::Table42, &NewtonOptions::default());
        assert_eq!(c.len(), 49);
        assert!((c[0].scale - 0.25).abs() < 1e-12 && (c[48].scale - 8.0).abs() < 1e-9);
        let mut bad = rows[0].clone();
        bad.scale = 0.0;
        assert_eq!(compare(&v, &[bad], Law::Geometric, &NewtonOptions::default()).unwrap_err(), Table42Error::NonPositiveScale { line: rows[0].line, scale: 0.0 });
    }
}
