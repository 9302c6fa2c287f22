//! The glide equilibrium of the sagittal model (§6.1.1, after (6.9)) with its
//! non-dimensional scaling (6.10)–(6.19) and open-loop eigenvalues, as one record
//! (`glidefish sagittal equilibrium`).

use crate::equilibrium::record::{Eigenvalue, Labelled};
use crate::lti::eigenvalues;
use crate::sagittal::{SagittalError, SagittalModel, SagittalParams, Scaling};

/// The values §6.2.3 quotes for the equilibrium, printed beside the computed ones.
pub const QUOTED: (f64, f64, f64) = (0.24, -22.5, 1.52);

/// The equilibrium record; keys carry their units.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[allow(non_snake_case)]
pub struct EquilibriumRecord {
    pub k_fd_kg_m_rad: f64,
    pub actuator_tau_s: f64,
    pub m0_kg: f64,
    pub g_m_s2: f64,
    pub V_e_m_s: f64,
    pub theta_ge_deg: f64,
    pub alpha_e_deg: f64,
    pub omega2e_rad_s: f64,
    pub pitch_e_deg: f64,
    pub theta_ge_rad: f64,
    pub alpha_e_rad: f64,
    pub quoted_V_e_m_s: f64,
    pub quoted_theta_ge_deg: f64,
    pub quoted_alpha_e_deg: f64,
    pub K_De_kg_m: f64,
    pub K_Le_kg_m: f64,
    pub T_s_s: f64,
    pub eps1: f64,
    pub eps2: f64,
    pub mu: f64,
    /// Eigenvalues of the open-loop linearisation A0 (1/s).
    pub eigenvalues_open_loop: Vec<Eigenvalue>,
    pub stable: bool,
    pub iterations: usize,
    pub residual_norm: f64,
}

impl EquilibriumRecord {
    /// Solve the equilibrium of `p` and describe it.
    pub fn compute(p: &SagittalParams) -> Result<Self, SagittalError> {
        let m = SagittalModel::new(*p)?;
        let eq = m.equilibrium()?;
        let s = Scaling::new(&m, &eq);
        let (a0, _) = m.linearise(&eq.x, 0.0);
        let ev = eigenvalues(&nalgebra::DMatrix::from_fn(4, 4, |i, j| a0[(i, j)])).map_err(SagittalError::Eigenvalues)?;
        Ok(EquilibriumRecord {
            k_fd_kg_m_rad: p.k_fd,
            actuator_tau_s: p.actuator_tau,
            m0_kg: p.m0,
            g_m_s2: p.g,
            V_e_m_s: eq.x[0],
            theta_ge_deg: eq.x[1].to_degrees(),
            alpha_e_deg: eq.x[2].to_degrees(),
            omega2e_rad_s: eq.x[3],
            pitch_e_deg: eq.pitch().to_degrees(),
            theta_ge_rad: eq.x[1],
            alpha_e_rad: eq.x[2],
            quoted_V_e_m_s: QUOTED.0,
            quoted_theta_ge_deg: QUOTED.1,
            quoted_alpha_e_deg: QUOTED.2,
            K_De_kg_m: eq.k_de,
            K_Le_kg_m: eq.k_le,
            T_s_s: s.t_s,
            eps1: s.eps1,
            eps2: s.eps2,
            mu: s.mu,
            stable: ev.iter().all(|z| z.re < 0.0),
            eigenvalues_open_loop: Eigenvalue::list(&ev),
            iterations: eq.newton.iterations,
            residual_norm: eq.newton.residual_norm,
        })
    }
}

impl Labelled for EquilibriumRecord {
    const LABELS: &'static [(&'static str, &'static str)] = &[
        ("k_fd_kg_m_rad", "K_Fδ (kg/m/rad)"),
        ("actuator_tau_s", "actuator time constant (s)"),
        ("m0_kg", "excess mass m0 (kg)"),
        ("g_m_s2", "gravity g (m/s²)"),
        ("V_e_m_s", "speed V_e (m/s)"),
        ("theta_ge_deg", "glide angle θ_ge (deg)"),
        ("alpha_e_deg", "angle of attack α_e (deg)"),
        ("omega2e_rad_s", "pitch rate ω2e (rad/s)"),
        ("pitch_e_deg", "pitch θ_e = θ_ge + α_e (deg)"),
        ("theta_ge_rad", "glide angle θ_ge (rad)"),
        ("alpha_e_rad", "angle of attack α_e (rad)"),
        ("quoted_V_e_m_s", "quoted in §6.2.3: V_e (m/s)"),
        ("quoted_theta_ge_deg", "quoted in §6.2.3: θ_ge (deg)"),
        ("quoted_alpha_e_deg", "quoted in §6.2.3: α_e (deg)"),
        ("K_De_kg_m", "K_De = K_D0 + K_D α_e² (kg/m)"),
        ("K_Le_kg_m", "K_Le = K_L0 + K_L α_e (kg/m)"),
        ("T_s_s", "time scale T_s = m/(K_De V_e) (s)"),
        ("eps1", "ε1 = K_q/(K_M T_s)"),
        ("eps2", "ε2 = −J2/(K_q V_e² T_s)"),
        ("mu", "μ = max(ε1, ε2)"),
        ("eigenvalues_open_loop", "open-loop eigenvalues (1/s)"),
        ("stable", "open loop locally stable"),
        ("iterations", "Newton iterations"),
        ("residual_norm", "residual ‖f‖∞"),
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_chapter_6_equilibrium_is_the_quoted_one_to_its_printed_digits() {
        let r = EquilibriumRecord::compute(&SagittalParams::CHAPTER6).unwrap();
        // §6.2.3 prints V_e = 0.24 m/s, θ_ge = −22.5°, α_e = 1.52° (rounded to the digits shown)
        assert!((r.V_e_m_s - 0.24).abs() < 0.005, "{}", r.V_e_m_s);
        assert!((r.theta_ge_deg + 22.5).abs() < 0.1, "{}", r.theta_ge_deg);
        assert!((r.alpha_e_deg - 1.52).abs() < 0.005, "{}", r.alpha_e_deg);
        assert_eq!(r.eigenvalues_open_loop.len(), 4);
        assert!(r.stable && r.residual_norm < 1e-10);
        assert!((r.mu - r.eps1.max(r.eps2)).abs() < 1e-15);
    }
}
