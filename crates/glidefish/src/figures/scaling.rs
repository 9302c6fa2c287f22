//! Figs 4.1–4.2: the scaling study of Table 4.2 ([`crate::study::table_4_2`]) — the cost
//! performance index and the horizontal speed against the scale, the table's points beside
//! the computed curve — with the caption's statistics at scale 1.

use super::{Figure, FigureData, FigureError};
use crate::equilibrium::NewtonOptions;
use crate::reference::ScalingRow;
use crate::study::table_4_2::{self, CurvePoint, Law, Reproduction};

/// What Figs 4.1–4.2 are computed from: Table 4.2's rows and the scaling law.
#[derive(Debug, Clone, Copy)]
pub struct ScalingInputs<'a> {
    pub rows: &'a [ScalingRow],
    pub law: Law,
}

/// One printed row of Table 4.2 as the figures draw it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TablePoint {
    pub scale: f64,
    pub cost_index_per_kg: f64,
    #[cfg_attr(feature = "serde", serde(rename = "V_h_m_s"))]
    pub horizontal_speed_m_s: f64,
}

/// The data of Figs 4.1–4.2.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ScalingFigure {
    pub law: Law,
    /// The dissertation's points (Table 4.2).
    pub table: Vec<TablePoint>,
    /// The computed curve ([`table_4_2::curve`]).
    pub curve: Vec<CurvePoint>,
}

/// The caption's statistics: the computed and printed index (eq 4.14) and V_h at scale 1, or
/// the number of scales when the table has no 1:1 row.
pub fn statistics(study: &Reproduction) -> String {
    let one = study.rows.iter().find(|r| (r.table.scale - 1.0).abs() < 1e-9);
    match one {
        Some(r) => {
            let (ci, vh) = r.computed.map_or((f64::NAN, f64::NAN), |c| (c.cost_index_per_kg, c.horizontal_speed_m_s));
            format!(
                "at scale 1: cost index {ci:.3} 1/kg computed by eq (4.14) against {:.3} 1/kg printed; V_h {vh:.4} m/s computed against {:.4} m/s printed",
                r.table.cost_index_per_kg, r.table.v_h_m_s
            )
        }
        None => format!("{} scales of Table 4.2 beside the computed curve", study.rows.len()),
    }
}

/// The data of the figures: the table's points of a computed study beside `curve`.
pub fn data(study: &Reproduction, curve: Vec<CurvePoint>) -> ScalingFigure {
    let table = study
        .rows
        .iter()
        .map(|r| TablePoint { scale: r.table.scale, cost_index_per_kg: r.table.cost_index_per_kg, horizontal_speed_m_s: r.table.v_h_m_s })
        .collect();
    ScalingFigure { law: study.law, table, curve }
}

/// The figure (data, caption, notes) of a computed study and its curve.
pub fn figure(study: &Reproduction, curve: Vec<CurvePoint>) -> Figure {
    Figure {
        data: FigureData::Scaling(data(study, curve)),
        caption: super::scaling_caption(&statistics(study)),
        notes: vec!["eq (4.14) defines the index with V_h; the printed column agrees with V/(V_v·m0), so both are drawn (docs/discrepancies.md)".into()],
    }
}

/// Figs 4.1–4.2 from `inputs`, with the built-in miniature glider as the 1:1 model.
pub fn compute(inputs: &ScalingInputs) -> Result<Figure, FigureError> {
    let base = crate::vehicle::builtin::load("miniature-glider")?;
    let opts = NewtonOptions::default();
    let study = table_4_2::compare(&base, inputs.rows, inputs.law, &opts)?;
    Ok(figure(&study, table_4_2::curve(&base, inputs.law, &opts)))
}
