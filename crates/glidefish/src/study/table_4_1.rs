//! Table 4.1 reproduced: every printed steady glide of the miniature glider (both wing sets)
//! beside the glide computed with the built-in vehicles (eqs 4.7–4.9, m_w·r_w3 from z_cg by
//! eq 4.10), the table's own states read through the force balance (4.7)–(4.8) and the pitch
//! balance (4.9), and the glide computed again with C_D0 replaced by the mean the force
//! balance implies. Rows whose α contradicts their own force balance are flagged as typos
//! ([`CL_TYPO_FACTOR`]) and left out of that mean.

use crate::dynamics::{Controls, Model};
use crate::equilibrium::{glide, NewtonOptions};
use crate::reference::{GlideRow, Wings};
use crate::scaling::{self, GlideReading};
use crate::Vehicle;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Rows whose α contradicts their own force balance (implied C_L off the printed law by
/// more than 20 times its rounding): probable typos.
pub const CL_TYPO_FACTOR: f64 = 20.0;

/// The speed rounding of Table 4.1 (V is printed to 4 decimals), m/s.
pub const SPEED_ROUNDING: f64 = 0.5e-4;

/// A glide computed for a row, with computed − printed.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ComputedGlide {
    #[cfg_attr(feature = "serde", serde(rename = "V_m_s"))]
    pub speed_m_s: f64,
    #[cfg_attr(feature = "serde", serde(rename = "dV_m_s"))]
    pub dspeed_m_s: f64,
    pub alpha_deg: f64,
    pub dalpha_deg: f64,
    pub theta_g_deg: f64,
    pub dtheta_g_deg: f64,
}

/// One row of Table 4.1 beside the computations.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    pub table: GlideRow,
    /// With the printed §3.2.2 coefficients (`None`: not solved; the reason is a failure).
    pub printed_coefficients: Option<ComputedGlide>,
    /// The row's own states through the force and pitch balances.
    pub reading: GlideReading,
    /// C_D0 of the vehicle (printed, §3.2.2).
    pub cd0_printed: f64,
    /// With C_D0 replaced by the wing set's mean implied C_D0.
    pub fitted_cd0: Option<ComputedGlide>,
    /// α inconsistent with the row's own C_L (a probable typo).
    pub flagged: bool,
}

/// Table 4.1 reproduced.
#[derive(Debug, Clone, PartialEq)]
pub struct Reproduction {
    pub rows: Vec<Comparison>,
    /// Mean implied C_D0 of the unflagged rows, large and small wings.
    pub cd0_large: f64,
    pub cd0_small: f64,
    pub failures: Vec<String>,
}

/// Why the table cannot be computed at all.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Table41Error {
    #[error("{vehicle}: no characteristic area S (dimensional hydrodynamics)")]
    NoReferenceArea { vehicle: String },
}

/// The characteristic area S of a vehicle written in the dimensionless form.
pub fn reference_area(v: &Vehicle) -> Result<f64, Table41Error> {
    v.fields
        .iter()
        .find(|f| f.path == "hydrodynamics.S")
        .map(|f| f.si_value)
        .ok_or_else(|| Table41Error::NoReferenceArea { vehicle: v.name.clone() })
}

/// Compute every row with the large- and small-wing vehicles; `zcg_mass` is the mass M of
/// eq (4.10), m_w·r_w3 = z_cg·M.
pub fn compare(large: &Vehicle, small: &Vehicle, rows: &[GlideRow], zcg_mass: f64, opts: &NewtonOptions) -> Result<Reproduction, Table41Error> {
    let vehicle = |w: Wings| if w == Wings::Large { large } else { small };
    let si = |r: &GlideRow| (r.z_cg_cm * 1e-2, r.r_p1_cm * 1e-2, r.m0_g * 1e-3, r.v_m_s, r.alpha_deg * DEG, r.theta_g_deg * DEG);
    // The force balance of every row, read in the dimensionless coefficients of the vehicle.
    let mut readings = Vec::new();
    for r in rows {
        let v = vehicle(r.wings);
        let (_, rp, m0, speed, alpha, tg) = si(r);
        readings.push(scaling::read_glide(&Model::new(v), v.environment.rho, reference_area(v)?, m0, rp, speed, SPEED_ROUNDING, alpha, tg));
    }
    let typo = |rd: &GlideReading| rd.lift_inconsistent(CL_TYPO_FACTOR);
    let mean_cd0 = |w: Wings| {
        let xs: Vec<f64> = rows.iter().zip(&readings).filter(|(r, rd)| r.wings == w && !typo(rd)).map(|(_, rd)| rd.cd0).collect();
        xs.iter().sum::<f64>() / xs.len().max(1) as f64
    };
    let (cd0_large, cd0_small) = (mean_cd0(Wings::Large), mean_cd0(Wings::Small));
    let mut failures = Vec::new();
    let mut out = Vec::new();
    for (r, rd) in rows.iter().zip(&readings) {
        let v = vehicle(r.wings);
        let (zcg, rp, m0, speed, alpha, tg) = si(r);
        let mut model = Model::new(v);
        model.mw_rw[2] = scaling::mw_rw3_from_zcg(zcg, zcg_mass);
        let (rho, area) = (v.environment.rho, reference_area(v)?);
        let cd0_printed = scaling::SagittalCoefficients::of(&model, rho, area).cd0;
        let fit = scaling::with_cd0(&model, if r.wings == Wings::Large { cd0_large } else { cd0_small }, rho, area);
        let id = format!("{} {}cm {}cm {}g", r.wings.as_str(), zcg * 1e2, rp * 1e2, m0 * 1e3);
        let mut solved = |m: &Model, what: &str| match glide::solve(m, Controls::new(m0, rp, 0.0), None, opts) {
            Ok(g) => Some(ComputedGlide {
                speed_m_s: g.speed,
                dspeed_m_s: g.speed - speed,
                alpha_deg: g.alpha / DEG,
                dalpha_deg: (g.alpha - alpha) / DEG,
                theta_g_deg: g.glide_angle / DEG,
                dtheta_g_deg: (g.glide_angle - tg) / DEG,
            }),
            Err(e) => {
                failures.push(format!("{id} ({what}): {e}"));
                None
            }
        };
        let printed_coefficients = solved(&model, "printed coefficients");
        let fitted_cd0 = solved(&fit, "fitted C_D0");
        out.push(Comparison { table: r.clone(), printed_coefficients, reading: *rd, cd0_printed, fitted_cd0, flagged: typo(rd) });
    }
    Ok(Reproduction { rows: out, cd0_large, cd0_small, failures })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::builtin;

    /// PARAMETERS.md: the force balance implies the printed C_L but C_D0 ≈ 0.583 (large) and
    /// 0.607 (small), and the printed coefficients do not give the table.
    #[test]
    fn implied_drag_and_typo_rows() {
        let large = builtin::load("miniature-glider").unwrap();
        let small = builtin::load("miniature-glider-small-wings").unwrap();
        let t = compare(&large, &small, &crate::reference::table_4_1().unwrap(), 4.2, &NewtonOptions::default()).unwrap();
        assert!(t.failures.is_empty(), "{:?}", t.failures);
        assert!((t.cd0_large - 0.583).abs() <= 5e-4 && (t.cd0_small - 0.607).abs() <= 5e-4, "{} {}", t.cd0_large, t.cd0_small);
        assert!(t.rows.iter().any(|r| r.flagged) && t.rows.iter().filter(|r| r.flagged).count() < 4);
        let worst = t.rows.iter().map(|r| r.printed_coefficients.unwrap().dtheta_g_deg.abs()).fold(0.0, f64::max);
        assert!(worst > 5.0, "{worst}");
    }
}
