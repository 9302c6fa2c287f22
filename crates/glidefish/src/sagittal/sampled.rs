//! Local stability of the closed loop **as the simulator samples it**: the exact linearised
//! one-period map of [`super::simulate`] at a sample period T, its eigenvalues, spectral
//! radius and stability boundaries.
//!
//! [`super::closed_loop`] and [`super::pi_loop`] linearise the continuous loop, in which the
//! law acts at every instant. [`super::simulate`] does not: at t_k = kT it measures the true
//! (V, θ_g), the controller returns u_k, and u_k is held over [t_k, t_{k+1}) while plant and
//! actuator δ̇ = (u_k − δ)/τ are integrated ([`super::simulate::one_period`]). Linearised
//! about the equilibrium this is, exactly (zero-order hold),
//!
//! ```text
//! y = (x, δ) (or x if τ = 0):   ẏ = F y + G u,    [Φ Γ; 0 1] = exp([F G; 0 0]·T),
//! y_{k+1} = Φ y_k + Γ u_k
//! ```
//!
//! with F, G the AD Jacobians of (6.6)–(6.9) and the actuator (the same field the simulator
//! integrates), and the matrix exponential of [`crate::lti::expm`]. The controller's update
//! is taken as [`PiController`](crate::control::pid::PiController) and
//! [`PassivityController`](crate::control::passivity::PassivityController) execute it:
//!
//! * memoryless laws (passivity (6.30), P): u_k = k(V_k, θ_g,k), no delay — the command
//!   computed from the sample at t_k acts from t_k on: M = Φ + Γ ∂k/∂y;
//! * PI: the integral is updated *before* the command, with the sample's own error and the
//!   elapsed time T (rectangle rule on the right end point): z_k = z_{k−1} + T e_k,
//!   u_k = −K_p e_k − K_i z_k, e_k = θ_g,k − θ_ge. The discrete state is w_k = (y_k, z_{k−1}):
//!   ```text
//!   M = [ Φ + Γ ∂u/∂y   Γ ∂u/∂z ]     ∂u/∂y = −(K_p + K_i T) e_θᵀ,  ∂u/∂z = −K_i,
//!       [   T e_θᵀ          1   ]
//!   ```
//!   (the very first update integrates nothing, dt = 0: a one-off difference in the initial
//!   condition, not in the recurrence). Saturation and anti-windup are inactive about the
//!   equilibrium, as in [`super::pi_loop`].
//!
//! The loop is stable at T when the spectral radius ρ(M) < 1. The equivalent continuous
//! rates ln z / T (1/s) compare with the continuous eigenvalues; as T → 0 they tend to them
//! (first order in T).
//!
//! **Observer feedback** (`Fed::Observer`, e.g. `analyse_memoryless_fed`): the law acts
//! on the estimate (V̂, θ̂_g) of the observer of §6.3, which the simulator advances between
//! samples by n RK4 sub-steps h = T/n on x̂' = f(x̂, u_k) + H0 (m_{k+1} − C0 x̂), with the
//! command u_k and the pitch m_{k+1} measured at the period's end held. Linearised about the
//! equilibrium this is RK4 on a linear system with constant inputs, so exactly
//! x̂_{k+1} = R_x x̂_k + R_u u_k + R_m m_{k+1} with [R_x R_u R_m] the first rows of
//! P(hA)ⁿ, A = [A0 − H0C0, B0, H0; 0], P(X) = I + X + X²/2 + X³/6 + X⁴/24. With m_{k+1} =
//! C_y y_{k+1} and u_k = K x̂_k (+ K_z z_{k−1} for PI), the discrete state is (y_k, x̂_k
//! [, z_{k−1}]):
//! ```text
//! M = [ Φ           Γ K                     (Γ K_z)          ]
//!     [ R_m C_y Φ   R_x + (R_u + R_m C_y Γ) K   ((R_u + R_m C_y Γ) K_z) ]
//!     [ 0           T ∂e/∂θ̂ e_θᵀ            1                ]
//! ```
//! Measurement noise is not modelled (it does not change the linear verdict).

use nalgebra::{Complex, DMatrix, DVector, SVector};
use num_dual::{jacobian, DualSVec64};

use super::closed_loop::{boundaries, passivity_design, Boundary, SmoothLaw};
use super::model::{Equilibrium, SagittalModel, SagittalParams};
use super::observer::{design, ObserverSettings, C0};
use super::simulate::observer_max_step;
use super::pi_loop::law_at;
use super::SagittalError;
use crate::lti::expm;

/// The linearised plant with its actuator over one sample period with the command held.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldPlant {
    /// Sample period T (s).
    pub period: f64,
    /// Continuous Jacobian F = ∂ẏ/∂y (1/s), y = (V, θ_g, α, ω2, δ), or (V, θ_g, α, ω2) if τ = 0.
    pub f: DMatrix<f64>,
    /// Continuous input column G = ∂ẏ/∂u.
    pub g: DVector<f64>,
    /// Φ = e^{FT}.
    pub phi: DMatrix<f64>,
    /// Γ = ∫₀ᵀ e^{Fs} ds G.
    pub gamma: DVector<f64>,
}

fn check_period(period: f64) -> Result<(), SagittalError> {
    if !(period > 0.0 && period.is_finite()) {
        return Err(SagittalError::InvalidSetting { field: "sample_period", value: period, allowed: "must be positive and finite (s)" });
    }
    Ok(())
}

/// The continuous Jacobians (F, G) of plant (6.6)–(6.9) and actuator δ̇ = (u − δ)/τ at the
/// equilibrium `eq` (δ_e = u_δe); with τ = 0 the surface follows the command at once and
/// y = x, F = ∂f/∂x, G = ∂f/∂u_δ.
pub fn continuous_plant(model: &SagittalModel, eq: &Equilibrium) -> (DMatrix<f64>, DVector<f64>) {
    let (a, b) = model.linearise(&eq.x, eq.u_delta);
    let tau = model.p.actuator_tau;
    if tau > 0.0 {
        let mut f = DMatrix::zeros(5, 5);
        f.view_mut((0, 0), (4, 4)).copy_from(&a);
        f.view_mut((0, 4), (4, 1)).copy_from(&b);
        f[(4, 4)] = -1.0 / tau;
        let mut g = DVector::zeros(5);
        g[4] = 1.0 / tau;
        (f, g)
    } else {
        (DMatrix::from_fn(4, 4, |i, j| a[(i, j)]), DVector::from_fn(4, |i, _| b[i]))
    }
}

/// Exact zero-order-hold discretisation: [Φ Γ; 0 1] = exp([F G; 0 0] T).
pub fn hold_discretisation(f: &DMatrix<f64>, g: &DVector<f64>, period: f64) -> Result<(DMatrix<f64>, DVector<f64>), SagittalError> {
    check_period(period)?;
    let n = f.nrows();
    let mut aug = DMatrix::zeros(n + 1, n + 1);
    aug.view_mut((0, 0), (n, n)).copy_from(&(f * period));
    aug.view_mut((0, n), (n, 1)).copy_from(&(g * period));
    let e = expm(&aug).map_err(SagittalError::Discretisation)?;
    Ok((e.view((0, 0), (n, n)).into_owned(), e.view((0, n), (n, 1)).column(0).into_owned()))
}

/// [`continuous_plant`] discretised with the command held over `period` (s).
pub fn held_plant(model: &SagittalModel, eq: &Equilibrium, period: f64) -> Result<HeldPlant, SagittalError> {
    let (f, g) = continuous_plant(model, eq);
    let (phi, gamma) = hold_discretisation(&f, &g, period)?;
    Ok(HeldPlant { period, f, g, phi, gamma })
}

/// The sampled closed loop linearised about the equilibrium: its one-period map and verdict.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SampledLoop {
    /// Which law.
    pub law: String,
    /// Sample period T (s).
    pub period: f64,
    /// Names of the discrete states, in the order of `matrix`.
    pub states: Vec<&'static str>,
    /// The one-period map M: w_{k+1} = M w_k (deviations from the equilibrium).
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::matrix"))]
    pub matrix: DMatrix<f64>,
    /// Eigenvalues z of M, by decreasing |z| (then imaginary part).
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::eigenvalues"))]
    pub eigenvalues: Vec<Complex<f64>>,
    /// Equivalent continuous rates ln z / T (1/s, principal logarithm), in the same order.
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::sagittal::serial::eigenvalues"))]
    pub rates: Vec<Complex<f64>>,
    /// ρ(M) = max |z|.
    pub spectral_radius: f64,
    /// ln ρ / T (1/s): the sampled counterpart of the continuous spectral abscissa.
    pub max_rate: f64,
    /// ρ(M) < 1.
    pub stable: bool,
}

impl SampledLoop {
    /// The law is fed the observer's estimate (the observer's states are in the map).
    pub fn observer_fed(&self) -> bool {
        self.states.contains(&"theta_g_hat")
    }

    /// The loop's eigenvalues come from the capped real Schur form on a finite matrix
    /// ([`crate::lti::eigenvalues`]): never an uncapped QR iteration (issue 16).
    fn new(law: String, period: f64, states: Vec<&'static str>, matrix: DMatrix<f64>) -> Result<Self, SagittalError> {
        let mut ev: Vec<Complex<f64>> = crate::lti::eigenvalues(&matrix).map_err(SagittalError::Eigenvalues)?;
        ev.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
        let rho = ev.iter().map(|z| z.norm()).fold(0.0, f64::max);
        let rates = ev.iter().map(|z| Complex::new(z.norm().ln(), z.im.atan2(z.re)) / period).collect();
        Ok(SampledLoop { law, period, states, matrix, eigenvalues: ev, rates, spectral_radius: rho, max_rate: rho.ln() / period, stable: rho < 1.0 })
    }
}

fn plant_states(tau: f64) -> Vec<&'static str> {
    let mut s = vec!["V", "theta_g", "alpha", "omega2"];
    if tau > 0.0 {
        s.push("delta");
    }
    s
}

/// The sampled loop with a memoryless law u_k = k(V_k, θ_g,k) (passivity (6.30), P, open
/// loop) at sample period `period` (s), about `eq`, with true-state feedback.
pub fn analyse_memoryless<L: SmoothLaw>(model: &SagittalModel, eq: &Equilibrium, law: &L, period: f64, name: impl Into<String>) -> Result<SampledLoop, SagittalError> {
    analyse_memoryless_fed(model, eq, law, &Fed::TrueState, period, name)
}

/// The sampled loop with the PI law (gains `k_p` rad/rad, `k_i` 1/s, reference θ_ge) as
/// [`PiController`](crate::control::pid::PiController) runs it, at `period` (s), with
/// true-state feedback. The discrete state is (y_k, z_{k−1}): the integral before the
/// sample's update.
pub fn analyse_pi(model: &SagittalModel, eq: &Equilibrium, k_p: f64, k_i: f64, period: f64) -> Result<SampledLoop, SagittalError> {
    analyse_pi_fed(model, eq, k_p, k_i, &Fed::TrueState, period)
}

/// ∂u/∂(V, θ_g) of a memoryless law at the equilibrium (AD).
fn law_gain<L: SmoothLaw>(eq: &Equilibrium, law: &L) -> [f64; 2] {
    let (_, k) = jacobian(|vd: SVector<DualSVec64<2>, 2>| SVector::from([law.command(vd[0], vd[1])]), &SVector::from([eq.x[0], eq.x[1]]));
    [k[(0, 0)], k[(0, 1)]]
}

/// The PI update linearised at the equilibrium: z_k = z_{k−1} + T e_k, u_k = −K_p e_k − K_i z_k,
/// e_k = θ_g,k − θ_ge, as functions of (θ_g,k, z_{k−1}).
struct PiUpdate {
    du_dtheta: f64,
    du_dz: f64,
    dz_dtheta: f64,
}

fn pi_update(eq: &Equilibrium, k_p: f64, k_i: f64, period: f64) -> Result<PiUpdate, SagittalError> {
    // the gain checks of the continuous analysis (K_i > 0, K_p ≥ 0)
    super::pi_loop::check_gains(k_p, k_i)?;
    let law = law_at(eq, k_p, k_i);
    let z_e = -eq.u_delta / k_i;
    let (_, du) = jacobian(
        |v: SVector<DualSVec64<2>, 2>| SVector::from([law.command(v[0], v[1] + law.error(v[0]) * period)]),
        &SVector::from([eq.x[1], z_e]),
    );
    let de_dtheta = law.error(num_dual::Dual64::new(eq.x[1], 1.0)).eps;
    Ok(PiUpdate { du_dtheta: du[(0, 0)], du_dz: du[(0, 1)], dz_dtheta: period * de_dtheta })
}

/// The one-period map with true-state feedback, u_k = kx·(V_k, θ_g,k) (+ kz z_{k−1} for PI,
/// whose integral row is z_k = z_{k−1} + dz_dθ·θ_g,k).
fn true_state_matrix(h: &HeldPlant, kx: [f64; 2], pi: Option<(f64, f64)>) -> DMatrix<f64> {
    let n = h.phi.nrows();
    let dim = n + pi.is_some() as usize;
    let mut m = DMatrix::zeros(dim, dim);
    m.view_mut((0, 0), (n, n)).copy_from(&h.phi);
    for i in 0..n {
        m[(i, 0)] += h.gamma[i] * kx[0];
        m[(i, 1)] += h.gamma[i] * kx[1];
    }
    if let Some((kz, dz_dtheta)) = pi {
        for i in 0..n {
            m[(i, n)] = h.gamma[i] * kz;
        }
        m[(n, 1)] = dz_dtheta;
        m[(n, n)] = 1.0;
    }
    m
}

/// The observer's one-period map, linearised about the equilibrium (see the module text):
/// x̂_{k+1} = R_x x̂_k + R_u u_k + R_m m_{k+1}.
#[derive(Debug, Clone, PartialEq)]
pub struct ObserverPeriod {
    pub rx: DMatrix<f64>,
    pub ru: DVector<f64>,
    pub rm: DVector<f64>,
}

/// [`ObserverPeriod`] of the observer with gain `gain` (H0) as the simulator runs it at
/// `period` (s): RK4 sub-steps of at most [`observer_max_step`] on the model linearised at `eq`.
pub fn observer_period(model: &SagittalModel, eq: &Equilibrium, gain: [f64; 4], period: f64) -> Result<ObserverPeriod, SagittalError> {
    check_period(period)?;
    let (a0, b0) = model.linearise(&eq.x, eq.u_delta);
    let n = (period / observer_max_step(period)).ceil().max(1.0) as usize;
    let h = period / n as f64;
    // augmented linear system in (x̂, u, m), u and m constant
    let mut a = DMatrix::zeros(6, 6);
    for i in 0..4 {
        for j in 0..4 {
            a[(i, j)] = a0[(i, j)] - gain[i] * C0[j];
        }
        a[(i, 4)] = b0[i];
        a[(i, 5)] = gain[i];
    }
    // one RK4 step on ż = A z is z ↦ P(hA) z
    let x = &a * h;
    let x2 = &x * &x;
    let x3 = &x2 * &x;
    let x4 = &x3 * &x;
    let step = DMatrix::identity(6, 6) + &x + &x2 * 0.5 + &x3 * (1.0 / 6.0) + &x4 * (1.0 / 24.0);
    let mut r = DMatrix::identity(6, 6);
    for _ in 0..n {
        r = &step * r;
    }
    Ok(ObserverPeriod { rx: r.view((0, 0), (4, 4)).into_owned(), ru: r.view((0, 4), (4, 1)).column(0).into_owned(), rm: r.view((0, 5), (4, 1)).column(0).into_owned() })
}

/// The discrete states of a loop with observer feedback.
fn observed_states(tau: f64, pi: bool) -> Vec<&'static str> {
    let mut s = plant_states(tau);
    s.extend(["V_hat", "theta_g_hat", "alpha_hat", "omega2_hat"]);
    if pi {
        s.push("z_prev");
    }
    s
}

/// The one-period map with observer feedback, u_k = kx·(V̂, θ̂_g) (+ kz z_{k−1} for PI, whose
/// integral row is z_k = z_{k−1} + dz_dθ·θ̂_g,k), see the module text.
fn observed_matrix(h: &HeldPlant, o: &ObserverPeriod, kx: [f64; 2], pi: Option<(f64, f64)>) -> DMatrix<f64> {
    let n = h.phi.nrows();
    let dim = n + 4 + pi.is_some() as usize;
    let mut k = DMatrix::zeros(1, 4);
    k[(0, 0)] = kx[0];
    k[(0, 1)] = kx[1];
    // m = C_y y: the pitch θ_g + α of the plant's first four states
    let mut cy = DMatrix::zeros(1, n);
    for j in 0..4 {
        cy[(0, j)] = C0[j];
    }
    let ru_eff = &o.ru + &o.rm * (&cy * &h.gamma)[(0, 0)];
    let mut m = DMatrix::zeros(dim, dim);
    m.view_mut((0, 0), (n, n)).copy_from(&h.phi);
    m.view_mut((0, n), (n, 4)).copy_from(&(&h.gamma * &k));
    m.view_mut((n, 0), (4, n)).copy_from(&(&o.rm * (&cy * &h.phi)));
    m.view_mut((n, n), (4, 4)).copy_from(&(&o.rx + &ru_eff * &k));
    if let Some((kz, dz_dtheta)) = pi {
        let z = n + 4;
        m.view_mut((0, z), (n, 1)).copy_from(&(&h.gamma * kz));
        m.view_mut((n, z), (4, 1)).copy_from(&(&ru_eff * kz));
        m[(z, n + 1)] = dz_dtheta;
        m[(z, z)] = 1.0;
    }
    m
}

/// What the sampled law is fed: the true (V, θ_g), or the estimate of the observer of §6.3
/// designed with these weights (at the open-loop equilibrium, as `simulate` designs it).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum Fed {
    TrueState,
    Observer(ObserverSettings),
}

/// The parts of a sampled loop that do not depend on the law's gains: the held plant and,
/// with observer feedback, the observer's one-period map.
struct Discretised {
    plant: HeldPlant,
    observer: Option<ObserverPeriod>,
}

fn discretise(model: &SagittalModel, eq: &Equilibrium, period: f64, fed: &Fed) -> Result<Discretised, SagittalError> {
    let plant = held_plant(model, eq, period)?;
    let observer = match fed {
        Fed::TrueState => None,
        Fed::Observer(settings) => Some(observer_period(model, eq, design(model, eq, settings)?.gain, period)?),
    };
    Ok(Discretised { plant, observer })
}

fn memoryless_fed<L: SmoothLaw>(model: &SagittalModel, eq: &Equilibrium, d: &Discretised, law: &L, name: impl Into<String>) -> Result<SampledLoop, SagittalError> {
    let kx = law_gain(eq, law);
    let tau = model.p.actuator_tau;
    let (states, m) = match &d.observer {
        None => (plant_states(tau), true_state_matrix(&d.plant, kx, None)),
        Some(o) => (observed_states(tau, false), observed_matrix(&d.plant, o, kx, None)),
    };
    SampledLoop::new(name.into(), d.plant.period, states, m)
}

fn pi_fed(model: &SagittalModel, eq: &Equilibrium, d: &Discretised, k_p: f64, k_i: f64) -> Result<SampledLoop, SagittalError> {
    let u = pi_update(eq, k_p, k_i, d.plant.period)?;
    let (kx, pi) = ([0.0, u.du_dtheta], Some((u.du_dz, u.dz_dtheta)));
    let tau = model.p.actuator_tau;
    let (name, states, m) = match &d.observer {
        None => {
            let mut states = plant_states(tau);
            states.push("z_prev");
            (format!("PI (K_p = {k_p}, K_i = {k_i} 1/s)"), states, true_state_matrix(&d.plant, kx, pi))
        }
        Some(o) => (format!("PI (K_p = {k_p}, K_i = {k_i} 1/s), observer feedback"), observed_states(tau, true), observed_matrix(&d.plant, o, kx, pi)),
    };
    SampledLoop::new(name, d.plant.period, states, m)
}

/// A memoryless law's sampled loop at `period` (s), the law fed as `fed`.
pub fn analyse_memoryless_fed<L: SmoothLaw>(model: &SagittalModel, eq: &Equilibrium, law: &L, fed: &Fed, period: f64, name: impl Into<String>) -> Result<SampledLoop, SagittalError> {
    memoryless_fed(model, eq, &discretise(model, eq, period, fed)?, law, name)
}

/// The PI law's sampled loop at `period` (s), the law fed as `fed`.
pub fn analyse_pi_fed(model: &SagittalModel, eq: &Equilibrium, k_p: f64, k_i: f64, fed: &Fed, period: f64) -> Result<SampledLoop, SagittalError> {
    pi_fed(model, eq, &discretise(model, eq, period, fed)?, k_p, k_i)
}

/// The passivity law (6.30) with gain `k_c` on `params`, sampled at `period` (s).
pub fn analyse_passivity(params: &SagittalParams, k_c: f64, period: f64) -> Result<SampledLoop, SagittalError> {
    let model = SagittalModel::new(*params)?;
    let eq = model.equilibrium()?;
    let d = passivity_design(&model, &eq, k_c)?;
    analyse_memoryless(&model, &eq, &d, period, format!("passivity (K_C = {k_c})"))
}

pub use super::closed_loop::p_law;

/// Where ρ(M) − 1 changes sign for the passivity law in K_C ∈ [lo, hi] at `period` (log scan
/// of `n` points, bisection to 1e-10 relative), the law fed as `fed`.
pub fn kc_boundaries(params: &SagittalParams, period: f64, fed: &Fed, lo: f64, hi: f64, n: usize) -> Result<Vec<Boundary>, SagittalError> {
    let model = SagittalModel::new(*params)?;
    let eq = model.equilibrium()?;
    let d = discretise(&model, &eq, period, fed)?;
    boundaries(
        |k_c| Ok(memoryless_fed(&model, &eq, &d, &passivity_design(&model, &eq, k_c)?, "")?.spectral_radius - 1.0),
        lo,
        hi,
        n,
        true,
        1e-10,
    )
}

/// The same for the P law in K_p ∈ [lo, hi].
pub fn kp_boundaries(params: &SagittalParams, period: f64, fed: &Fed, lo: f64, hi: f64, n: usize) -> Result<Vec<Boundary>, SagittalError> {
    let model = SagittalModel::new(*params)?;
    let eq = model.equilibrium()?;
    let d = discretise(&model, &eq, period, fed)?;
    boundaries(|k_p| Ok(memoryless_fed(&model, &eq, &d, &p_law(&eq, k_p), "")?.spectral_radius - 1.0), lo, hi, n, lo > 0.0, 1e-10)
}

/// The PI law's boundaries in K_i ∈ [lo, hi] (1/s, log scan) at proportional gain `k_p`.
pub fn pi_ki_boundaries(params: &SagittalParams, k_p: f64, period: f64, fed: &Fed, lo: f64, hi: f64, n: usize) -> Result<Vec<Boundary>, SagittalError> {
    super::pi_loop::check_range("K_i range", lo, hi)?;
    let model = SagittalModel::new(*params)?;
    let eq = model.equilibrium()?;
    let d = discretise(&model, &eq, period, fed)?;
    boundaries(|k_i| Ok(pi_fed(&model, &eq, &d, k_p, k_i)?.spectral_radius - 1.0), lo, hi, n, true, 1e-10)
}

/// The PI law's boundaries in K_p ∈ [lo, hi] at integral gain `k_i` (1/s).
pub fn pi_kp_boundaries(params: &SagittalParams, k_i: f64, period: f64, fed: &Fed, lo: f64, hi: f64, n: usize) -> Result<Vec<Boundary>, SagittalError> {
    if !(lo >= 0.0 && hi > lo && hi.is_finite()) {
        return Err(SagittalError::InvalidSetting { field: "K_p range", value: lo, allowed: "need 0 ≤ lo < hi < ∞" });
    }
    let model = SagittalModel::new(*params)?;
    let eq = model.equilibrium()?;
    let d = discretise(&model, &eq, period, fed)?;
    boundaries(|k_p| Ok(pi_fed(&model, &eq, &d, k_p, k_i)?.spectral_radius - 1.0), lo, hi, n, lo > 0.0, 1e-10)
}
