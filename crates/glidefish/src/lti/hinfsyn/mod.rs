//! H∞ sub-optimal output-feedback synthesis (continuous time) by the Glover–Doyle
//! two-Riccati formulas with γ-iteration, for general D₁₁ and D₂₂.
//!
//! The generalised plant P = (A, [B₁ B₂], [C₁; C₂], [D₁₁ D₁₂; D₂₁ D₂₂]) maps (w, u) to
//! (z, y); as in python-control's `hinfsyn`, its last `n_meas` outputs are the measurements
//! y and its last `n_con` inputs the controls u. [`hinfsyn`] returns the central controller
//! u = Ky at (about) the smallest γ for which a stabilising K with ‖F_l(P, K)‖∞ < γ exists.
//!
//! Steps (files of this folder):
//! 1. `assumptions`: D₁₂ full column rank, D₂₁ full row rank, (A, B₂) stabilisable,
//!    (C₂, A) detectable, no invariant zeros of the two off-diagonal channels on the
//!    imaginary axis; a violation is [`LtiError::HinfAssumption`] naming it.
//! 2. `normalise`: orthogonal/invertible changes of z, w, u, y bring D₁₂ to [0; I] and D₂₁
//!    to [0 I] (undone on the controller at the end).
//! 3. `gamma`: the γ-iteration from the feedthrough lower bound; `formulas` tests one γ
//!    (two Riccati equations with indefinite quadratic terms, solved in `riccati`, and the
//!    coupling condition ρ(X∞Y∞) < γ²) and builds the central controller (ZDG Thm 17.13).
//! 4. D₂₂ ≠ 0: the controller K₀ of the plant with D₂₂ = 0 becomes K = K₀(I + D₂₂K₀)⁻¹
//!    (loop shifting, Safonov–Limebeer–Chiang 1989).
//! 5. `closed_loop`: F_l(P, K) of the original plant, its poles and its H∞ norm.

mod assumptions;
mod closed_loop;
mod formulas;
mod gamma;
mod normalise;
mod riccati;
#[cfg(feature = "serde")]
mod serial;

use nalgebra::DMatrix;

pub use assumptions::{HinfAssumption, AXIS_TOLERANCE, RANK_TOLERANCE};

use super::{check, LtiError, StateSpace};
use normalise::Plant;

/// Options of [`hinfsyn`].
#[derive(Debug, Clone, PartialEq)]
pub struct HinfOptions {
    /// The γ-iteration stops when the bracket [γ_lo, γ_hi] satisfies γ_hi − γ_lo ≤
    /// tolerance·γ_hi (default 1e-4): the returned γ is within that relative distance of the
    /// optimum (to the accuracy of the feasibility tests).
    pub tolerance: f64,
    /// At most this many γ values are tested (default 100).
    pub max_iterations: usize,
    /// Compute ‖F_l(P, K)‖∞ of the result (default true); off, `closed_loop_norm` is `None`
    /// (the synthesis alone, as python-control's `hinfsyn` does).
    pub closed_loop_norm: bool,
}

impl Default for HinfOptions {
    fn default() -> Self {
        HinfOptions { tolerance: 1e-4, max_iterations: 100, closed_loop_norm: true }
    }
}

/// One tested γ of the iteration.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct GammaStep {
    pub gamma: f64,
    pub feasible: bool,
    /// For an infeasible γ: `feedthrough`, `x_riccati`, `x_semidefinite`, `y_riccati`,
    /// `y_semidefinite` or `coupling` (ρ(X∞Y∞) ≥ γ²).
    pub failed_condition: Option<&'static str>,
    /// ρ(X∞Y∞), when both Riccati solutions exist.
    pub rho: Option<f64>,
}

/// The γ bracket at the end of the iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct GammaBracket {
    /// The largest γ found infeasible (or the feedthrough bound, or 0).
    pub lower: f64,
    /// The smallest γ found feasible: the γ of the controller.
    pub upper: f64,
    /// max(σ̄[D₁₁₁₁ D₁₁₁₂], σ̄[D₁₁₁₁ᵀ D₁₁₂₁ᵀ]) of the normalised plant: no controller gets
    /// below it.
    pub feedthrough_bound: f64,
}

/// The result of [`hinfsyn`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct HinfSynthesis {
    /// The central controller u = Ky (n states, n_meas inputs, n_con outputs).
    #[cfg_attr(feature = "serde", serde(serialize_with = "serial::system"))]
    pub controller: StateSpace,
    /// The γ at which the controller was built (‖F_l(P, K)‖∞ < γ).
    pub gamma: f64,
    /// F_l(P, K): from w to z, 2n states.
    #[cfg_attr(feature = "serde", serde(serialize_with = "serial::system"))]
    pub closed_loop: StateSpace,
    /// ‖F_l(P, K)‖∞, computed (BBBS, relative accuracy 1e-8), if asked for.
    pub closed_loop_norm: Option<f64>,
    /// The closed-loop poles, sorted by real part (all in the open left half plane).
    #[cfg_attr(feature = "serde", serde(serialize_with = "serial::complex_pairs"))]
    pub closed_loop_poles: Vec<nalgebra::Complex<f64>>,
    pub bracket: GammaBracket,
    /// The number of γ values tested.
    pub iterations: usize,
    /// Each tested γ, in order.
    pub steps: Vec<GammaStep>,
    /// X∞ and Y∞ at γ, of the normalised plant.
    #[cfg_attr(feature = "serde", serde(serialize_with = "serial::matrix"))]
    pub x_inf: DMatrix<f64>,
    #[cfg_attr(feature = "serde", serde(serialize_with = "serial::matrix"))]
    pub y_inf: DMatrix<f64>,
    /// ρ(X∞Y∞) at γ (< γ²).
    pub spectral_radius: f64,
}

/// H∞ sub-optimal output-feedback synthesis (module text): the central controller at the
/// smallest γ found to relative tolerance `options.tolerance`.
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::{hinfsyn, HinfOptions, StateSpace};
/// // ẋ = x + w₁ + u, z = (x, u), y = x + w₂: the optimal γ is 1 + √3
/// let p = StateSpace::new(
///     dmatrix![1.0],
///     dmatrix![1.0, 0.0, 1.0],
///     dmatrix![1.0; 0.0; 1.0],
///     dmatrix![0.0, 0.0, 0.0; 0.0, 0.0, 1.0; 0.0, 1.0, 0.0],
/// ).unwrap();
/// let syn = hinfsyn(&p, 1, 1, &HinfOptions::default()).unwrap();
/// assert!((syn.gamma / (1.0 + 3f64.sqrt()) - 1.0).abs() < 2e-4);
/// assert!(syn.closed_loop_norm.unwrap() < syn.gamma);
/// ```
pub fn hinfsyn(plant: &StateSpace, n_meas: usize, n_con: usize, options: &HinfOptions) -> Result<HinfSynthesis, LtiError> {
    synthesise(plant, n_meas, n_con, options, None)
}

/// The central controller at a given γ (no γ-iteration), as SLICOT's SB10FD computes it;
/// [`LtiError::NoHinfController`] if γ is not achievable. `options.tolerance` is unused.
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::{hinfsyn::hinfsyn_at, HinfOptions, LtiError, StateSpace};
/// let p = StateSpace::new(
///     dmatrix![1.0],
///     dmatrix![1.0, 0.0, 1.0],
///     dmatrix![1.0; 0.0; 1.0],
///     dmatrix![0.0, 0.0, 0.0; 0.0, 0.0, 1.0; 0.0, 1.0, 0.0],
/// ).unwrap();
/// let syn = hinfsyn_at(&p, 1, 1, 3.0, &HinfOptions::default()).unwrap();
/// assert!(syn.closed_loop_norm.unwrap() < 3.0);
/// // below the optimum 1 + √3 ≈ 2.732 there is no controller
/// let e = hinfsyn_at(&p, 1, 1, 2.7, &HinfOptions::default()).unwrap_err();
/// assert!(matches!(e, LtiError::NoHinfController { .. }), "{e}");
/// ```
pub fn hinfsyn_at(plant: &StateSpace, n_meas: usize, n_con: usize, gamma: f64, options: &HinfOptions) -> Result<HinfSynthesis, LtiError> {
    synthesise(plant, n_meas, n_con, options, Some(gamma))
}

fn synthesise(plant: &StateSpace, n_meas: usize, n_con: usize, options: &HinfOptions, fixed: Option<f64>) -> Result<HinfSynthesis, LtiError> {
    let (m, p) = (plant.inputs(), plant.outputs());
    check::non_empty("A", plant.a())?;
    if n_meas == 0 || n_meas >= p {
        return Err(LtiError::OutOfRange {
            name: "n_meas",
            value: n_meas,
            allowed: format!("the plant has {p} outputs, so 1 ≤ n_meas ≤ {} (at least one performance output must remain)", p.saturating_sub(1)),
        });
    }
    if n_con == 0 || n_con >= m {
        return Err(LtiError::OutOfRange {
            name: "n_con",
            value: n_con,
            allowed: format!("the plant has {m} inputs, so 1 ≤ n_con ≤ {} (at least one exogenous input must remain)", m.saturating_sub(1)),
        });
    }
    if !(options.tolerance > 0.0 && options.tolerance < 1.0) {
        return Err(LtiError::NotConverged {
            what: "γ-iteration (the tolerance must lie in (0, 1))",
            iterations: 0,
            measure: "tolerance",
            residual: options.tolerance,
            tolerance: options.tolerance,
        });
    }
    let orig = Plant::split(plant.a(), plant.b(), plant.c(), plant.d(), n_meas, n_con);
    assumptions::check_feedthrough_ranks(&orig)?;
    assumptions::check_stabilisable_detectable(&orig)?;
    let nz = normalise::normalise(&orig)?;
    assumptions::check_axis_zeros(&nz.plant)?;

    let it = match fixed {
        Some(g) => gamma::fixed(&nz.plant, g)?,
        None => gamma::iterate(&nz.plant, options.tolerance, options.max_iterations.max(2))?,
    };
    let [ak, bk, ck, dk] = formulas::central_controller(&nz.plant, &it.best).ok_or_else(|| LtiError::NotConverged {
        what: "central controller formulas (I − γ⁻²Y∞X∞ numerically singular)",
        iterations: it.steps.len(),
        measure: "ρ(X∞Y∞)/γ²",
        residual: it.best.rho / (it.best.gamma * it.best.gamma),
        tolerance: 1.0,
    })?;
    // D22: K̃ = K̃₀(I + D̃₂₂K̃₀)⁻¹ for the normalised plant, then K = T_u K̃ T_y.
    let d22 = &nz.plant.d22;
    let mut mm = &dk * d22;
    for i in 0..mm.nrows() {
        mm[(i, i)] += 1.0;
    }
    let mm = mm.try_inverse().filter(|x| x.iter().all(|v| v.is_finite())).ok_or_else(|| LtiError::NotConverged {
        what: "D22 loop shift (I + D_k D22 singular)",
        iterations: it.steps.len(),
        measure: "determinant",
        residual: 0.0,
        tolerance: f64::EPSILON,
    })?;
    let ck_s = &mm * &ck;
    let dk_s = &mm * &dk;
    let ak_s = &ak - &bk * d22 * &ck_s;
    let bk_s = &bk - &bk * d22 * &dk_s;
    let controller = StateSpace::new(ak_s, &bk_s * &nz.t_y, &nz.t_u * ck_s, &nz.t_u * dk_s * &nz.t_y)?;

    let closed_loop = closed_loop::lft(&orig, &controller).ok_or_else(|| LtiError::NotConverged {
        what: "closed loop (I − D22 D_k singular)",
        iterations: it.steps.len(),
        measure: "determinant",
        residual: 0.0,
        tolerance: f64::EPSILON,
    })?;
    let closed_loop_poles = closed_loop.poles()?;
    if let Some(z) = closed_loop_poles.iter().find(|z| !(z.re < 0.0)) {
        return Err(LtiError::NotConverged {
            what: "H∞ synthesis (the computed closed loop is not stable)",
            iterations: it.steps.len(),
            measure: "largest closed-loop pole real part",
            residual: z.re,
            tolerance: 0.0,
        });
    }
    let closed_loop_norm = if options.closed_loop_norm { Some(closed_loop::hinf_norm(&closed_loop, 1e-8)?.0) } else { None };
    let Iteration { best, lower, feedthrough_bound, steps } = it;
    Ok(HinfSynthesis {
        controller,
        gamma: best.gamma,
        closed_loop,
        closed_loop_norm,
        closed_loop_poles,
        bracket: GammaBracket { lower, upper: best.gamma, feedthrough_bound },
        iterations: steps.len(),
        steps,
        x_inf: best.x,
        y_inf: best.y,
        spectral_radius: best.rho,
    })
}

use gamma::Iteration;
