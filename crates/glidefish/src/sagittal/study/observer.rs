//! The observer design of §6.3 at the open-loop equilibrium as one record (`glidefish
//! sagittal observer`): A0 exact and its deviation from the printed one, C0, the weights Q and
//! R of the filter Riccati equation (6.36), observability, the solution P, the gain H0 (6.37),
//! the residual of (6.36) and the eigenvalues of the plant and of the error dynamics (6.41).

use nalgebra::SMatrix;

use crate::equilibrium::record::{Eigenvalue, Labelled};
use crate::sagittal::observer::{design, ObserverSettings, C0};
use crate::sagittal::{SagittalError, SagittalModel, SagittalParams};

/// A matrix that serializes as its row-major text "[[a, b], [c, d]]" (numbers in their
/// shortest round-trip form), the key's value since the record was first printed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatrixText<const R: usize, const C: usize>(pub SMatrix<f64, R, C>);

impl<const R: usize, const C: usize> std::fmt::Display for MatrixText<R, C> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let rows: Vec<String> = (0..R).map(|i| format!("[{}]", (0..C).map(|j| format!("{:?}", self.0[(i, j)])).collect::<Vec<_>>().join(", "))).collect();
        write!(f, "[{}]", rows.join(", "))
    }
}

/// A vector that serializes as its text "[a, b, c]".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VectorText<const N: usize>(pub [f64; N]);

impl<const N: usize> std::fmt::Display for VectorText<N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}", self.0)
    }
}

#[cfg(feature = "serde")]
impl<const R: usize, const C: usize> serde::Serialize for MatrixText<R, C> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

#[cfg(feature = "serde")]
impl<const N: usize> serde::Serialize for VectorText<N> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// The observer record; keys carry their units.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[allow(non_snake_case)]
pub struct ObserverRecord {
    pub k_fd_kg_m_rad: f64,
    pub actuator_tau_s: f64,
    pub m0_kg: f64,
    pub g_m_s2: f64,
    /// A0 = ∂f/∂x at the equilibrium, exact (AD).
    pub A0: MatrixText<4, 4>,
    /// max |A0 − A0 as printed in §6.3|.
    pub A0_printed_max_abs_deviation: f64,
    pub C0: VectorText<4>,
    /// Diagonal of Q ((m/s)²/s, rad²/s, rad²/s, (rad/s)²/s).
    pub Q: VectorText<4>,
    pub R_rad2_s: f64,
    pub observability_rank: usize,
    pub observable: bool,
    /// σ_max/σ_min of the observability matrix.
    pub observability_condition: f64,
    /// The stabilising solution of (6.36).
    pub P: MatrixText<4, 4>,
    /// H0 = P C0ᵀ R⁻¹ (6.37).
    pub H0_V_m_s_per_rad_s: f64,
    pub H0_theta_g_1_s: f64,
    pub H0_alpha_1_s: f64,
    pub H0_omega2_1_s2: f64,
    pub riccati_relative_residual: f64,
    /// Eigenvalues of A0 (1/s).
    pub eig_plant: Vec<Eigenvalue>,
    /// Eigenvalues of A0 − H0 C0 (1/s), the error dynamics (6.41).
    pub eig_error: Vec<Eigenvalue>,
}

impl ObserverRecord {
    /// Solve the open-loop equilibrium of `p`, design the observer with `settings` and
    /// describe it.
    pub fn compute(p: &SagittalParams, settings: &ObserverSettings) -> Result<Self, SagittalError> {
        let m = SagittalModel::new(*p)?;
        let eq = m.equilibrium()?;
        let d = design(&m, &eq, settings)?;
        let sv = &d.observability.singular_values;
        Ok(ObserverRecord {
            k_fd_kg_m_rad: p.k_fd,
            actuator_tau_s: p.actuator_tau,
            m0_kg: p.m0,
            g_m_s2: p.g,
            A0: MatrixText(d.a0),
            A0_printed_max_abs_deviation: (d.a0 - d.a0_printed).abs().max(),
            C0: VectorText(C0),
            Q: VectorText(d.settings.q),
            R_rad2_s: d.settings.r,
            observability_rank: d.observability.rank,
            observable: d.observability.is_full(),
            observability_condition: sv.first().copied().unwrap_or(f64::NAN) / sv.last().copied().unwrap_or(f64::NAN),
            P: MatrixText(d.p),
            H0_V_m_s_per_rad_s: d.gain[0],
            H0_theta_g_1_s: d.gain[1],
            H0_alpha_1_s: d.gain[2],
            H0_omega2_1_s2: d.gain[3],
            riccati_relative_residual: d.residual.relative,
            eig_plant: Eigenvalue::list(&d.eig_plant),
            eig_error: Eigenvalue::list(&d.eig_error),
        })
    }
}

impl Labelled for ObserverRecord {
    const LABELS: &'static [(&'static str, &'static str)] = &[
        ("k_fd_kg_m_rad", "K_Fδ (kg/m/rad)"),
        ("actuator_tau_s", "actuator time constant (s)"),
        ("m0_kg", "excess mass m0 (kg)"),
        ("g_m_s2", "gravity g (m/s²)"),
        ("A0", "A0 = ∂f/∂x at the equilibrium (exact, row-major)"),
        ("A0_printed_max_abs_deviation", "A0 as printed in §6.3 vs exact: max |difference|"),
        ("C0", "C0 (measured pitch θ_g + α)"),
        ("Q", "Q diagonal ((m/s)²/s, rad²/s, rad²/s, (rad/s)²/s)"),
        ("R_rad2_s", "R (rad²·s)"),
        ("observability_rank", "rank of the observability matrix of (A0, C0)"),
        ("observable", "observable from the pitch"),
        ("observability_condition", "observability matrix σ_max/σ_min"),
        ("P", "P, stabilising solution of (6.36) (row-major)"),
        ("H0_V_m_s_per_rad_s", "H0[V] ((m/s)/rad/s)"),
        ("H0_theta_g_1_s", "H0[θ_g] (1/s)"),
        ("H0_alpha_1_s", "H0[α] (1/s)"),
        ("H0_omega2_1_s2", "H0[ω2] (1/s²)"),
        ("riccati_relative_residual", "relative residual of (6.36)"),
        ("eig_plant", "eigenvalues of A0 (1/s)"),
        ("eig_error", "eigenvalues of A0 − H0 C0 (1/s)"),
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_chapter_6_observer_is_observable_and_its_error_dynamics_stable() {
        let r = ObserverRecord::compute(&SagittalParams::CHAPTER6, &ObserverSettings::default()).unwrap();
        assert!(r.observable && r.observability_rank == 4);
        assert!(r.A0_printed_max_abs_deviation < 1e-12, "{}", r.A0_printed_max_abs_deviation);
        assert_eq!(r.C0.to_string(), "[0.0, 1.0, 1.0, 0.0]");
        assert!(r.A0.to_string().starts_with("[[-0.15883") && r.A0.to_string().matches('[').count() == 5);
        assert_eq!(r.eig_error.len(), 4);
        assert!(r.eig_error.iter().all(|z| z.re < 0.0));
        assert!(r.riccati_relative_residual < 1e-12);
    }

    #[cfg(feature = "serde")]
    #[test]
    fn the_labels_follow_the_serialized_keys() {
        let r = ObserverRecord::compute(&SagittalParams::CHAPTER6, &ObserverSettings::default()).unwrap();
        let text = serde_json::to_string(&r).unwrap();
        let mut at = 0;
        for (k, _) in ObserverRecord::LABELS {
            let i = text[at..].find(&format!("\"{k}\":")).unwrap_or_else(|| panic!("{k} missing or out of order"));
            at += i;
        }
        assert!(text.contains("\"A0\":\"[[") && text.contains("\"Q\":\"[0.001, 0.01, 0.01, 0.1]\""));
    }
}
