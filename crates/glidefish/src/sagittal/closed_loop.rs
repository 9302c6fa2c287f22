//! Local stability of the closed loop (§6.2.2), on the **full** model, beside the
//! time-scale argument of the dissertation.
//!
//! §6.2.2 argues that the 4×4 closed-loop Jacobian A of (6.32) (non-dimensional, no
//! actuator) is Hurwitz "for sufficiently small μ" because two 2×2 matrices are: the fast
//! block A22 and the slow Schur complement A11 − A12 A22⁻¹ A21. That is a statement about
//! μ → 0; for the Chapter 6 numbers μ ≈ 0.14 is not small, so this module computes, for any
//! memoryless law u_δ = k(V, θ_g) ([`SmoothLaw`]):
//!
//! * the Jacobian of the full closed loop **with the actuator lag** (5 states
//!   (V, θ_g, α, ω2, δ), δ̇ = (k(V, θ_g) − δ)/τ), its eigenvalues and Hurwitz verdict;
//! * the same without the actuator (4 states, what (6.32) linearises);
//! * the two block tests of §6.2.2;
//!
//! side by side ([`ClosedLoopAnalysis`]), so that a user sees when the block argument holds
//! and the full system does not ([`ClosedLoopAnalysis::block_argument_misleads`]), and
//! sweeps in K_C and K_Fδ with bisection for the stability boundary ([`boundaries`]).
//! All eigenvalues are reported in 1/s (the non-dimensional ones divided by T_s).

use nalgebra::{Complex, SMatrix, SVector};
use num_dual::{jacobian, DualSVec64};

use super::model::{Equilibrium, SagittalModel, SagittalParams};
use super::nondim::Scaling;
use super::SagittalError;
pub use crate::control::glide::SmoothLaw;
use crate::control::passivity::PassivityDesign;
use crate::scalar::Scalar;
use crate::stability::{assess, Stability};

/// The closed loop with a first-order actuator, y = (V, θ_g, α, ω2, δ):
/// ẋ = (6.6)–(6.9) with u_δ = δ, δ̇ = (k(V, θ_g) − δ)/τ.
pub fn field_with_actuator<T: Scalar, L: SmoothLaw>(model: &SagittalModel, law: &L, tau: f64, y: &[T; 5]) -> [T; 5] {
    let x = [y[0], y[1], y[2], y[3]];
    let f = model.field(&x, y[4]);
    let u = law.command(y[0], y[1]);
    [f[0], f[1], f[2], f[3], (u - y[4]) / tau]
}

/// The closed loop without actuator: ẋ = f(x, k(V, θ_g)).
pub fn field_without_actuator<T: Scalar, L: SmoothLaw>(model: &SagittalModel, law: &L, x: &[T; 4]) -> [T; 4] {
    model.field(x, law.command(x[0], x[1]))
}

/// Exact Jacobian (1/s) of [`field_with_actuator`] at the equilibrium (δ = k(V_e, θ_ge)).
pub fn jacobian_with_actuator<L: SmoothLaw>(model: &SagittalModel, law: &L, tau: f64, eq: &Equilibrium) -> SMatrix<f64, 5, 5> {
    let u0 = law.command(eq.x[0], eq.x[1]);
    let y0 = [eq.x[0], eq.x[1], eq.x[2], eq.x[3], u0];
    let (_, j) = jacobian(
        |yd: SVector<DualSVec64<5>, 5>| {
            let y: [DualSVec64<5>; 5] = yd.into();
            SVector::from(field_with_actuator(model, law, tau, &y))
        },
        &SVector::from(y0),
    );
    j
}

/// Exact Jacobian (1/s) of [`field_without_actuator`] at the equilibrium.
pub fn jacobian_without_actuator<L: SmoothLaw>(model: &SagittalModel, law: &L, eq: &Equilibrium) -> SMatrix<f64, 4, 4> {
    let (_, j) = jacobian(
        |xd: SVector<DualSVec64<4>, 4>| {
            let x: [DualSVec64<4>; 4] = xd.into();
            SVector::from(field_without_actuator(model, law, &x))
        },
        &SVector::from(eq.x),
    );
    j
}

/// The Jacobian A of the non-dimensional closed loop (6.31) at the origin (1/t_s), by AD of
/// (6.10)–(6.13) with u_δ = k(V, θ_g) — what (6.32) prints.
pub fn nondim_jacobian<L: SmoothLaw>(s: &Scaling, law: &L) -> SMatrix<f64, 4, 4> {
    let (_, j) = jacobian(
        |zd: SVector<DualSVec64<4>, 4>| {
            let z: [DualSVec64<4>; 4] = zd.into();
            let x = s.to_dim(&z);
            let u = law.command(x[0], x[1]);
            SVector::from(s.field(&z, u))
        },
        &SVector::from([0.0; 4]),
    );
    j
}

fn scaled(st: &Stability, k: f64) -> Stability {
    let ev: Vec<Complex<f64>> = st.eigenvalues.iter().map(|z| z * k).collect();
    let ab = st.spectral_abscissa * k;
    Stability {
        eigenvalues: ev,
        stable: st.stable,
        spectral_abscissa: ab,
        slowest_time_constant: if st.stable { -1.0 / ab } else { f64::INFINITY },
    }
}

/// The two 2×2 tests of §6.2.2 on A = [[A11, A12], [A21, A22]] (ξ = (V̄, θ̄_g) first,
/// η = (ᾱ, ω̄2) second), eigenvalues in 1/s.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BlockTest {
    /// A22 (1/t_s).
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::matrix"))]
    pub a22: SMatrix<f64, 2, 2>,
    /// A11 − A12 A22⁻¹ A21 (1/t_s).
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::matrix"))]
    pub schur: SMatrix<f64, 2, 2>,
    /// Eigenvalues of A22 / T_s (1/s): the fast (α, ω2) modes as μ → 0.
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::stability"))]
    pub fast: Stability,
    /// Eigenvalues of the Schur complement / T_s (1/s): the slow (phugoid) modes as μ → 0.
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::stability"))]
    pub slow: Stability,
}

impl BlockTest {
    pub fn new(a: &SMatrix<f64, 4, 4>, t_s: f64) -> Option<Self> {
        let a11: SMatrix<f64, 2, 2> = a.fixed_view::<2, 2>(0, 0).into_owned();
        let a12: SMatrix<f64, 2, 2> = a.fixed_view::<2, 2>(0, 2).into_owned();
        let a21: SMatrix<f64, 2, 2> = a.fixed_view::<2, 2>(2, 0).into_owned();
        let a22: SMatrix<f64, 2, 2> = a.fixed_view::<2, 2>(2, 2).into_owned();
        let inv = a22.try_inverse()?;
        let schur = a11 - a12 * inv * a21;
        Some(BlockTest { a22, schur, fast: scaled(&assess_or_unknown(&a22), 1.0 / t_s), slow: scaled(&assess_or_unknown(&schur), 1.0 / t_s) })
    }
    /// Both blocks Hurwitz.
    pub fn hurwitz(&self) -> bool {
        self.fast.stable && self.slow.stable
    }
}

/// The full closed loop beside the time-scale argument, for one law.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ClosedLoopAnalysis {
    /// Which law ("passivity (K_C = 2)", ...).
    pub law: String,
    pub params: SagittalParams,
    pub equilibrium: Equilibrium,
    pub scaling: Scaling,
    /// Full model with the actuator lag τ = `params.actuator_tau` (5 states; 4 if τ = 0), 1/s.
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::stability"))]
    pub with_actuator: Stability,
    /// Full model, ideal actuator (4 states), 1/s.
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::stability"))]
    pub without_actuator: Stability,
    /// The non-dimensional Jacobian A of (6.32) (1/t_s).
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::matrix"))]
    pub nondim_jacobian: SMatrix<f64, 4, 4>,
    /// The two 2×2 tests of §6.2.2 (`None` if A22 is singular).
    pub blocks: Option<BlockTest>,
}

impl ClosedLoopAnalysis {
    /// Both 2×2 blocks Hurwitz.
    pub fn blocks_hurwitz(&self) -> bool {
        self.blocks.as_ref().is_some_and(|b| b.hurwitz())
    }
    /// The §6.2.2 block argument says "stable" but the full model with actuator is not.
    pub fn block_argument_misleads(&self) -> bool {
        self.blocks_hurwitz() && !self.with_actuator.stable
    }
}

/// [`assess`], or, when the eigenvalues cannot be computed (a non-finite Jacobian, or an
/// eigenvalue iteration at its cap), the verdict "not shown stable": no eigenvalues, spectral
/// abscissa and slowest time constant infinite (the representation of an unstable verdict).
fn assess_or_unknown<const N: usize>(a: &nalgebra::SMatrix<f64, N, N>) -> Stability {
    assess(a).unwrap_or(Stability { eigenvalues: Vec::new(), stable: false, spectral_abscissa: f64::INFINITY, slowest_time_constant: f64::INFINITY })
}

/// Analyse a memoryless law on `model` about its open-loop equilibrium `eq`.
pub fn analyse<L: SmoothLaw>(model: &SagittalModel, eq: &Equilibrium, law: &L, name: impl Into<String>) -> ClosedLoopAnalysis {
    let scaling = Scaling::new(model, eq);
    let tau = model.p.actuator_tau;
    let a4 = jacobian_without_actuator(model, law, eq);
    let without = assess_or_unknown(&a4);
    let with = if tau > 0.0 { assess_or_unknown(&jacobian_with_actuator(model, law, tau, eq)) } else { without.clone() };
    let an = nondim_jacobian(&scaling, law);
    ClosedLoopAnalysis {
        law: name.into(),
        params: model.p,
        equilibrium: *eq,
        scaling,
        with_actuator: with,
        without_actuator: without,
        nondim_jacobian: an,
        blocks: BlockTest::new(&an, scaling.t_s),
    }
}

/// The passivity design (6.30) with gain `k_c` for `model` about its open-loop equilibrium
/// `eq` (the design assumes the model's K_Fδ).
pub fn passivity_design(model: &SagittalModel, eq: &Equilibrium, k_c: f64) -> Result<PassivityDesign, SagittalError> {
    Ok(PassivityDesign::new(k_c, model.p.k_fd, eq.k_de, eq.x[0], eq.x[1], eq.x[2])?)
}

/// The passivity law (6.30) with gain `k_c` on the model `params` (the controller assumes
/// the plant's K_Fδ).
pub fn analyse_passivity(params: &SagittalParams, k_c: f64) -> Result<ClosedLoopAnalysis, SagittalError> {
    let model = SagittalModel::new(*params)?;
    let eq = model.equilibrium()?;
    let d = passivity_design(&model, &eq, k_c)?;
    Ok(analyse(&model, &eq, &d, format!("passivity (K_C = {k_c})")))
}

/// The P law u_δ = −K_p(θ_g − θ_ge) about `eq`, for linearisation (the saturation is
/// inactive about the equilibrium).
pub fn p_law(eq: &Equilibrium, k_p: f64) -> crate::control::pid::ProportionalLaw {
    crate::control::pid::ProportionalLaw { k_p, u_max: f64::INFINITY, reference: eq.x[1] }
}

/// Which verdict a boundary search follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum Criterion {
    /// Largest real part of the full closed loop with actuator.
    WithActuator,
    /// Largest real part of the full closed loop without actuator.
    WithoutActuator,
    /// The larger of the two block tests' largest real parts (the §6.2.2 argument).
    Blocks,
}

impl Criterion {
    /// The spectral abscissa (1/s) this criterion looks at.
    pub fn abscissa(self, a: &ClosedLoopAnalysis) -> f64 {
        match self {
            Criterion::WithActuator => a.with_actuator.spectral_abscissa,
            Criterion::WithoutActuator => a.without_actuator.spectral_abscissa,
            Criterion::Blocks => a.blocks.as_ref().map_or(f64::INFINITY, |b| b.fast.spectral_abscissa.max(b.slow.spectral_abscissa)),
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Criterion::WithActuator => "full model with actuator",
            Criterion::WithoutActuator => "full model without actuator",
            Criterion::Blocks => "2x2 block tests of §6.2.2",
        }
    }
}

/// A change of the stability verdict along a parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Boundary {
    /// Where the largest real part crosses zero (bisection to `tol` relative).
    pub value: f64,
    /// Stable just above `value` (and unstable just below), or the reverse.
    pub stable_above: bool,
}

/// Scan `f` (a largest real part, 1/s) on `n` points between `lo` and `hi` (log-spaced if
/// `log`), and bisect every sign change to relative tolerance `tol`.
pub fn boundaries<E>(mut f: impl FnMut(f64) -> Result<f64, E>, lo: f64, hi: f64, n: usize, log: bool, tol: f64) -> Result<Vec<Boundary>, E> {
    let n = n.max(2);
    let at = |i: usize| {
        let s = i as f64 / (n - 1) as f64;
        if log {
            (lo.ln() + s * (hi.ln() - lo.ln())).exp()
        } else {
            lo + s * (hi - lo)
        }
    };
    let mut out = Vec::new();
    let mut a = at(0);
    let mut fa = f(a)?;
    for i in 1..n {
        let b = at(i);
        let fb = f(b)?;
        if (fa < 0.0) != (fb < 0.0) {
            let (mut l, mut r, mut fl) = (a, b, fa);
            while (r - l).abs() > tol * l.abs().max(r.abs()).max(1e-300) {
                let m = 0.5 * (l + r);
                let fm = f(m)?;
                if (fm < 0.0) == (fl < 0.0) {
                    l = m;
                    fl = fm;
                } else {
                    r = m;
                }
            }
            out.push(Boundary { value: 0.5 * (l + r), stable_above: fb < 0.0 });
        }
        a = b;
        fa = fb;
    }
    Ok(out)
}

/// Stability boundaries of the passivity loop in K_C ∈ [lo, hi] for `params`.
pub fn kc_boundaries(params: &SagittalParams, criterion: Criterion, lo: f64, hi: f64, n: usize) -> Result<Vec<Boundary>, SagittalError> {
    let model = SagittalModel::new(*params)?;
    let eq = model.equilibrium()?;
    boundaries(
        |k_c| {
            let d = passivity_design(&model, &eq, k_c)?;
            Ok(criterion.abscissa(&analyse(&model, &eq, &d, "")))
        },
        lo,
        hi,
        n,
        true,
        1e-10,
    )
}

/// Stability boundaries of the passivity loop in K_Fδ ∈ [lo, hi] (plant and design change
/// together) at gain `k_c`.
pub fn kfd_boundaries(params: &SagittalParams, k_c: f64, criterion: Criterion, lo: f64, hi: f64, n: usize) -> Result<Vec<Boundary>, SagittalError> {
    boundaries(|k_fd| Ok(criterion.abscissa(&analyse_passivity(&params.with_k_fd(k_fd), k_c)?)), lo, hi, n, lo > 0.0, 1e-10)
}


/// Stability boundaries of the P law u_δ = sat(−K_p(θ_g − θ_ge)) in K_p ∈ [lo, hi] (linear,
/// so the saturation does not enter) for `params`.
pub fn kp_boundaries(params: &SagittalParams, criterion: Criterion, lo: f64, hi: f64, n: usize) -> Result<Vec<Boundary>, SagittalError> {
    let model = SagittalModel::new(*params)?;
    let eq = model.equilibrium()?;
    boundaries(
        |k_p| {
            let law = p_law(&eq, k_p);
            Ok(criterion.abscissa(&analyse(&model, &eq, &law, "")))
        },
        lo,
        hi,
        n,
        lo > 0.0,
        1e-10,
    )
}
