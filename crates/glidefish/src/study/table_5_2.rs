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
    }
}
