//! Table 5.2 reproduced: every printed steady spiral of the miniature glider beside the one
//! [`spiral::solve`] computes (eqs 5.7–5.8), with the differences, the vertical speed and
//! radius computed physically and as the dissertation computed them (without v2,
//! PARAMETERS.md), and the local stability of §5.2.3 — the true linearisation of the 8 states
//! and the recipe (5.24) as printed.
//!
//! ```
//! let v = glidefish::vehicle::builtin::load("miniature-glider").unwrap();
//! let rows = glidefish::reference::table_5_2().unwrap();
//! let t = glidefish::study::table_5_2::compare(&v, &rows[..1], &Default::default());
//! let c = t.rows[0].computed.as_ref().unwrap();
//! assert!(c.difference[0].abs() < 0.15); // θ in degrees
//! ```

use nalgebra::Complex;

use crate::dynamics::{Controls, Model};
use crate::equilibrium::{spiral, NewtonOptions};
use crate::reference::SpiralRow;
use crate::Vehicle;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The states compared, in [`SpiralRow`]'s order: (key, unit of the printed value).
pub const STATES: [&str; 6] = ["theta_deg", "phi_deg", "w3_rad_s", "V_m_s", "alpha_deg", "beta_deg"];

/// A stability verdict: stable, the largest and the smallest real part of the eigenvalues
/// (1/s), and the slowest time constant (s; the true linearisation only).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Verdict {
    pub stable: bool,
    pub max_re_eigenvalue_per_s: f64,
    pub fastest_eigenvalue_per_s: f64,
    pub slowest_time_constant_s: f64,
}

/// The computed spiral of a row.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ComputedSpiral {
    /// θ, φ (deg), ω3 (rad/s), V (m/s), α, β (deg), as [`STATES`].
    pub states: [f64; 6],
    /// Computed − printed, per state.
    pub difference: [f64; 6],
    /// Vertical speed (m/s) and turning radius (m) with v2 (physical) and without it (as
    /// the dissertation computed them).
    pub vertical_speed_m_s: f64,
    pub vertical_speed_dissertation_m_s: f64,
    pub radius_m: f64,
    pub radius_dissertation_m: f64,
    /// Which start the solver used.
    pub start: String,
    /// The true linearisation (8 states).
    pub stability: Verdict,
    /// The recipe (5.24) as printed (not a true Jacobian); `None` if it could not be
    /// evaluated (the reason is among the failures).
    pub stability_as_printed: Option<Verdict>,
}

/// One row of Table 5.2 beside the computation.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Comparison {
    pub table: SpiralRow,
    /// `None` if the spiral could not be solved (the reason is among the failures).
    pub computed: Option<ComputedSpiral>,
    /// The typo row (25 g, 0.7 cm, 45°): its V_vertical and R are inconsistent with its own
    /// states.
    pub flagged: bool,
}

/// Table 5.2 reproduced: rows, notes, and what could not be computed.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Reproduction {
    pub rows: Vec<Comparison>,
    pub notes: Vec<String>,
    pub failures: Vec<String>,
}

/// One row of Table 5.2 reproduced, flat: what `glidefish reproduce table-5.2` writes per row
/// (CSV and JSON) and the Python bindings' `table_5_2()` returns, one record for both. The
/// printed controls under SI keys (snapped to the printed decimal, `units::decimal::snap`),
/// then per state the printed value (`…_table`), the computed one and computed − printed
/// (`d…`); `None` where the spiral could not be solved.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FlatRow {
    pub m0_kg: f64,
    pub r_p1_m: f64,
    pub delta_deg: f64,
    pub theta_deg_table: f64,
    pub theta_deg: Option<f64>,
    pub dtheta_deg: Option<f64>,
    pub phi_deg_table: f64,
    pub phi_deg: Option<f64>,
    pub dphi_deg: Option<f64>,
    pub w3_rad_s_table: f64,
    pub w3_rad_s: Option<f64>,
    pub dw3_rad_s: Option<f64>,
    pub V_m_s_table: f64,
    pub V_m_s: Option<f64>,
    pub dV_m_s: Option<f64>,
    pub alpha_deg_table: f64,
    pub alpha_deg: Option<f64>,
    pub dalpha_deg: Option<f64>,
    pub beta_deg_table: f64,
    pub beta_deg: Option<f64>,
    pub dbeta_deg: Option<f64>,
    /// Vertical speed: printed; computed with v2 (physical) and its difference; computed
    /// without v2 (as the dissertation did) and its difference.
    pub V_vertical_table_m_s: f64,
    pub V_vertical_m_s: Option<f64>,
    pub dV_vertical_m_s: Option<f64>,
    pub V_vertical_dissertation_m_s: Option<f64>,
    pub dV_vertical_dissertation_m_s: Option<f64>,
    /// Turning radius, likewise.
    pub R_table_m: f64,
    pub R_m: Option<f64>,
    pub dR_m: Option<f64>,
    pub R_dissertation_m: Option<f64>,
    pub dR_dissertation_m: Option<f64>,
    /// The start the solver used, or "failed".
    pub start: String,
    /// "typo in the table (V_vert, R)" on the flagged row, else "".
    pub note: String,
    /// The true linearisation (8 states).
    pub stable: Option<bool>,
    pub max_re_eigenvalue_per_s: Option<f64>,
    pub fastest_eigenvalue_per_s: Option<f64>,
    pub slowest_time_constant_s: Option<f64>,
    /// The recipe (5.24) as printed.
    pub stable_as_printed: Option<bool>,
    pub max_re_eigenvalue_as_printed_per_s: Option<f64>,
    pub fastest_eigenvalue_as_printed_per_s: Option<f64>,
    pub flagged: bool,
}

impl Comparison {
    /// The row flat ([`FlatRow`]).
    pub fn flat(&self) -> FlatRow {
        use crate::units::decimal::snap;
        let t = &self.table;
        let c = self.computed.as_ref();
        let state = |i: usize| c.map(|c| c.states[i]);
        let diff = |i: usize| c.map(|c| c.difference[i]);
        let (vz, r) = (t.v_vertical_m_s, t.r_m);
        let st = c.map(|c| c.stability);
        let pr = c.and_then(|c| c.stability_as_printed);
        FlatRow {
            m0_kg: snap(t.m0_g * 1e-3),
            r_p1_m: snap(t.r_p1_cm * 1e-2),
            delta_deg: t.delta_deg,
            theta_deg_table: t.theta_deg,
            theta_deg: state(0),
            dtheta_deg: diff(0),
            phi_deg_table: t.phi_deg,
            phi_deg: state(1),
            dphi_deg: diff(1),
            w3_rad_s_table: t.w3_rad_s,
            w3_rad_s: state(2),
            dw3_rad_s: diff(2),
            V_m_s_table: t.v_m_s,
            V_m_s: state(3),
            dV_m_s: diff(3),
            alpha_deg_table: t.alpha_deg,
            alpha_deg: state(4),
            dalpha_deg: diff(4),
            beta_deg_table: t.beta_deg,
            beta_deg: state(5),
            dbeta_deg: diff(5),
            V_vertical_table_m_s: vz,
            V_vertical_m_s: c.map(|c| c.vertical_speed_m_s),
            dV_vertical_m_s: c.map(|c| c.vertical_speed_m_s - vz),
            V_vertical_dissertation_m_s: c.map(|c| c.vertical_speed_dissertation_m_s),
            dV_vertical_dissertation_m_s: c.map(|c| c.vertical_speed_dissertation_m_s - vz),
            R_table_m: r,
            R_m: c.map(|c| c.radius_m),
            dR_m: c.map(|c| c.radius_m - r),
            R_dissertation_m: c.map(|c| c.radius_dissertation_m),
            dR_dissertation_m: c.map(|c| c.radius_dissertation_m - r),
            start: c.map_or_else(|| "failed".to_string(), |c| c.start.clone()),
            note: if self.flagged { "typo in the table (V_vert, R)".into() } else { String::new() },
            stable: st.map(|s| s.stable),
            max_re_eigenvalue_per_s: st.map(|s| s.max_re_eigenvalue_per_s),
            fastest_eigenvalue_per_s: st.map(|s| s.fastest_eigenvalue_per_s),
            slowest_time_constant_s: st.map(|s| s.slowest_time_constant_s),
            stable_as_printed: pr.map(|s| s.stable),
            max_re_eigenvalue_as_printed_per_s: pr.map(|s| s.max_re_eigenvalue_per_s),
            fastest_eigenvalue_as_printed_per_s: pr.map(|s| s.fastest_eigenvalue_per_s),
            flagged: self.flagged,
        }
    }
}

/// Whether a row is the typo row of Table 5.2 (25 g, 0.7 cm, 45°).
pub fn is_typo_row(m0: f64, r_p1: f64, tail: f64) -> bool {
    (m0 - 0.025).abs() < 1e-9 && (r_p1 - 0.007).abs() < 1e-9 && (tail - 45.0 * DEG).abs() < 1e-9
}

fn verdict(st: &crate::stability::Stability, tau: f64) -> Verdict {
    let min_re = st.eigenvalues.iter().map(|z| z.re).fold(f64::INFINITY, f64::min);
    Verdict { stable: st.stable, max_re_eigenvalue_per_s: st.spectral_abscissa, fastest_eigenvalue_per_s: min_re, slowest_time_constant_s: tau }
}

/// Eigenvalues for a note: "−6.377, −1.127±4.136i, …" (conjugate pairs once).
pub fn eigen_list(ev: &[Complex<f64>]) -> String {
    ev.iter()
        .filter(|z| z.im >= 0.0)
        .map(|z| if z.im.abs() < 1e-12 { format!("{:.3}", z.re) } else { format!("{:.3}±{:.3}i", z.re, z.im) })
        .collect::<Vec<_>>()
        .join(", ")
        .replace('-', "−")
}

/// Compute every row of Table 5.2 with `vehicle` (the built-in miniature glider reproduces it).
pub fn compare(vehicle: &Vehicle, rows: &[SpiralRow], opts: &NewtonOptions) -> Reproduction {
    let model = Model::new(vehicle);
    let mut out = Reproduction {
        rows: Vec::new(),
        notes: vec![
            "Angles in degrees, ω3 in rad/s, V and V_vert in m/s, R in m. 'diss' = the body velocity projected without its v2 component, as Table 5.2 was computed (PARAMETERS.md).".into(),
            "The row (25 g, 0.7 cm, 45°) is flagged: its V_vertical and R are inconsistent with its own states (a typo in the table).".into(),
        ],
        failures: Vec::new(),
    };
    for r in rows {
        let m0 = r.m0_g * 1e-3;
        let rp = r.r_p1_cm * 1e-2;
        let delta = r.delta_deg * DEG;
        let tab = [r.theta_deg, r.phi_deg, r.w3_rad_s, r.v_m_s, r.alpha_deg, r.beta_deg];
        let flagged = is_typo_row(m0, rp, delta);
        let solved = spiral::solve(&model, Controls { m0, r_p1: rp, tail: delta }, None, opts).and_then(|sp| sp.stability(&model).map(|st| (sp, st)));
        let computed = match solved {
            Ok((sp, st)) => {
                let states = [sp.theta / DEG, sp.phi / DEG, sp.w3, sp.speed, sp.alpha / DEG, sp.beta / DEG];
                let difference = std::array::from_fn(|i| states[i] - tab[i]);
                let as_printed = sp.stability_as_printed(&model);
                if let Err(e) = &as_printed {
                    out.failures.push(format!("{}g {}cm {}deg, recipe (5.24): {e}", m0 * 1e3, rp * 1e2, delta / DEG));
                }
                if (m0 - 0.025).abs() < 1e-9 && (rp - 0.003).abs() < 1e-9 && (delta - 45.0 * DEG).abs() < 1e-9 {
                    let p = as_printed.as_ref().map(|p| eigen_list(&p.eigenvalues)).unwrap_or_else(|e| e.to_string());
                    out.notes.push(format!(
                        "Eigenvalues at (25 g, 0.3 cm, 45°): §5.2.3 quotes −6.69, −2.09, −0.91±5.02i, −0.42±0.090i (recipe 5.24); the recipe here gives {p}; the true linearisation (8 states) gives {}.",
                        eigen_list(&st.eigenvalues)
                    ));
                }
                Some(ComputedSpiral {
                    states,
                    difference,
                    vertical_speed_m_s: sp.vertical_speed,
                    vertical_speed_dissertation_m_s: sp.vertical_speed_dissertation,
                    radius_m: sp.radius,
                    radius_dissertation_m: sp.radius_dissertation,
                    start: sp.start.to_string(),
                    stability: verdict(&st, st.slowest_time_constant),
                    stability_as_printed: as_printed.ok().map(|p| verdict(&p, f64::NAN)),
                })
            }
            Err(e) => {
                out.failures.push(format!("{}g {}cm {}deg: {e}", m0 * 1e3, rp * 1e2, delta / DEG));
                None
            }
        };
        out.rows.push(Comparison { table: r.clone(), computed, flagged });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_5_2_reproduces_and_flags_the_typo_row() {
        let v = crate::vehicle::builtin::load("miniature-glider").unwrap();
        let t = compare(&v, &crate::reference::table_5_2().unwrap(), &NewtonOptions::default());
        assert!(t.failures.is_empty(), "{:?}", t.failures);
        assert_eq!(t.rows.len(), 17);
        let flagged: Vec<_> = t.rows.iter().filter(|r| r.flagged).map(|r| (r.table.m0_g, r.table.r_p1_cm)).collect();
        assert_eq!(flagged, [(25.0, 0.7)]);
        for r in &t.rows {
            let c = r.computed.as_ref().unwrap();
            assert!(c.difference[0].abs() < 0.15 && c.difference[3].abs() < 0.002, "{r:?}");
            assert!(c.stability.stable && c.stability_as_printed.unwrap().stable);
            assert!(c.vertical_speed_m_s < c.vertical_speed_dissertation_m_s);
        }
        assert!(t.notes[2].starts_with("Eigenvalues at (25 g, 0.3 cm, 45°)"));
        // the flat row: SI keys that compare equal to the printed decimals, the differences
        let f: Vec<FlatRow> = t.rows.iter().map(Comparison::flat).collect();
        assert!(f.iter().any(|r| r.m0_kg == 0.025 && r.r_p1_m == 0.007 && r.delta_deg == 45.0 && r.flagged && !r.note.is_empty()));
        for (r, c) in f.iter().zip(&t.rows) {
            assert_eq!(r.dtheta_deg, Some(c.computed.as_ref().unwrap().difference[0]));
            assert_eq!(r.dR_m, r.R_m.map(|x| x - r.R_table_m));
        }
    }
}
