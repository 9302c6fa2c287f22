//! Steady glides in the sagittal plane (§4.1–4.2) and the inverse problem (Leonard–Graver).
//!
//! The full model restricted to ω = 0, φ = β = δ = 0 (so v2 = 0): the steady-glide
//! equations (4.7)–(4.9) are the v̇1, v̇3 and ω̇2 components of the model's own
//! accelerations at `k = (−sinθ, 0, cosθ)`, `v = (V cosα, 0, V sinα)`. Unknowns
//! `(θ, V, α)`; glide angle θ_g = θ − α (positive gliding up). The remaining three
//! accelerations vanish by symmetry when the vehicle is left–right symmetric (r_p2 = 0,
//! m_w r_w2 = 0); for an asymmetric vehicle there is no straight glide and the solve says so.

use super::newton::{self, NewtonOptions, NewtonReport, System};
use super::{wrap_angle, Attempt, AttemptStart, EquilibriumError, Motion, Start};
use crate::dynamics::{Controls, Model};
use crate::scalar::{c, Scalar};
use crate::stability::{self, Stability};

const DEG: f64 = std::f64::consts::PI / 180.0;

#[inline(always)]
fn sagittal<T: Scalar>(model: &Model, theta: T, speed: T, alpha: T, m0: T, r_p1: T) -> ([T; 3], [T; 3]) {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    let k = [-st, c(0.0), ct];
    let v = [speed * ca, c(0.0), speed * sa];
    let z = c(0.0);
    model.accelerations(k, v, [z, z, z], Controls { m0, r_p1, tail: z })
}

/// Equations (4.7)–(4.9) in unknowns (θ, V, α).
#[derive(Debug, Clone)]
pub struct GlideEquations<'a> {
    pub model: &'a Model,
    pub m0: f64,
    pub r_p1: f64,
}

impl System<3> for GlideEquations<'_> {
    fn residual<T: Scalar>(&self, x: &[T; 3]) -> [T; 3] {
        let (vd, wd) = sagittal(self.model, x[0], x[1], x[2], c(self.m0), c(self.r_p1));
        [vd[0], vd[2], wd[1]]
    }
    fn normalise(&self, x: &mut [f64; 3]) {
        if x[1] < 0.0 {
            x[1] = -x[1];
            x[2] += std::f64::consts::PI;
        }
        x[0] = wrap_angle(x[0]);
        x[2] = wrap_angle(x[2]);
    }
}

/// A solved steady glide.
#[derive(Debug, Clone, PartialEq)]
pub struct Glide {
    pub m0: f64,
    pub r_p1: f64,
    /// Pitch θ (rad), speed V (m/s), angle of attack α (rad).
    pub theta: f64,
    pub speed: f64,
    pub alpha: f64,
    /// Glide angle θ_g = θ − α (rad), positive gliding up.
    pub glide_angle: f64,
    /// Horizontal speed V cos θ_g (m/s).
    pub horizontal_speed: f64,
    /// Vertical speed −V sin θ_g (m/s), positive descending.
    pub vertical_speed: f64,
    /// Newton diagnostics of the solve (3 unknowns, or the inverse's 3).
    pub newton: NewtonReport<3>,
    pub start: Start,
}

impl Glide {
    fn new(m0: f64, r_p1: f64, theta: f64, speed: f64, alpha: f64, newton: NewtonReport<3>, start: Start) -> Self {
        let g = theta - alpha;
        Glide {
            m0,
            r_p1,
            theta,
            speed,
            alpha,
            glide_angle: g,
            horizontal_speed: speed * g.cos(),
            vertical_speed: -speed * g.sin(),
            newton,
            start,
        }
    }

    /// The 8 attitude–velocity states (φ, θ, v, ω) of the glide.
    pub fn reduced_state(&self) -> [f64; 8] {
        [0.0, self.theta, self.speed * self.alpha.cos(), 0.0, self.speed * self.alpha.sin(), 0.0, 0.0, 0.0]
    }

    /// Local stability from the true linearisation of the full dynamics (8 states: lateral
    /// modes included).
    pub fn stability(&self, model: &Model) -> Result<Stability, EquilibriumError> {
        let u = Controls { m0: self.m0, r_p1: self.r_p1, tail: 0.0 };
        stability::assess(&stability::linearise(model, &self.reduced_state(), &u)).map_err(|source| EquilibriumError::Stability { what: Motion::SteadyGlide, source })
    }
}

fn check_symmetric(model: &Model) -> Result<(), EquilibriumError> {
    if model.rp_fixed[0] != 0.0 || model.mw_rw[1] != 0.0 {
        return Err(EquilibriumError::InvalidRequest(format!(
            "the vehicle is not left–right symmetric (r_p2 = {} m, m_w r_w2 = {} kg·m): it has no straight glide in the sagittal plane; solve a spiral instead",
            model.rp_fixed[0], model.mw_rw[1]
        )));
    }
    Ok(())
}

fn physical_glide(m0: f64, theta: f64, speed: f64, alpha: f64) -> Result<(), String> {
    if !(speed > 1e-6) {
        return Err(format!("speed V = {speed:.3e} m/s"));
    }
    if alpha.abs() > 45.0 * DEG {
        return Err(format!("angle of attack α = {:.2}° (|α| > 45°)", alpha / DEG));
    }
    let g = theta - alpha;
    if m0 > 0.0 && g > 0.0 || m0 < 0.0 && g < 0.0 {
        return Err(format!(
            "glide angle {:.2}° points the wrong way for m0 = {:.2} g (positive m0 sinks)",
            g / DEG,
            m0 * 1e3
        ));
    }
    Ok(())
}

fn check_glide_controls(controls: &Controls) -> Result<(), EquilibriumError> {
    let Controls { m0, r_p1, tail } = *controls;
    if !(m0.is_finite() && r_p1.is_finite()) {
        return Err(EquilibriumError::InvalidRequest(format!("m0 and r_p1 must be finite (got {m0} kg, {r_p1} m)")));
    }
    if m0 == 0.0 {
        return Err(EquilibriumError::InvalidRequest("m0 = 0 (neutral buoyancy): there is no gliding equilibrium".into()));
    }
    if tail != 0.0 {
        return Err(EquilibriumError::InvalidRequest(format!(
            "tail angle {:.3}°: a straight glide has the tail at 0; solve a spiral instead",
            tail / DEG
        )));
    }
    Ok(())
}

/// Forward glide: controls (m0, r_p1, tail = 0) → (θ, V, α, …), with the same shape as
/// [`crate::equilibrium::spiral::solve`]: a user guess (θ, V, α) first if given, then
/// θ = ∓30°, α = ±2° and the speed of a drag-only balance (mirrored for an ascending glide,
/// m0 < 0), then three fall-back guesses. Every failed start is kept in
/// [`EquilibriumError::AllStartsFailed`].
pub fn solve(model: &Model, controls: Controls, user_guess: Option<[f64; 3]>, opts: &NewtonOptions) -> Result<Glide, EquilibriumError> {
    check_glide_controls(&controls)?;
    check_symmetric(model)?;
    let m0 = controls.m0;
    let mut attempts = Vec::new();
    if let Some(g) = user_guess {
        match solve_from(model, controls, g, opts, Start::UserGuess) {
            Ok(glide) => return Ok(glide),
            Err(error) => attempts.push(Attempt { start: AttemptStart::UserGuess, error }),
        }
    }
    let s = m0.signum();
    let v0 = (m0.abs() * model.g / (model.hydro.k_d0 + model.hydro.k_l0.abs() + 1e-12)).sqrt().clamp(0.02, 2.0);
    for (i, (th, al)) in [(-30.0, 2.0), (-45.0, 1.0), (-15.0, 5.0), (-60.0, 0.5)].iter().enumerate() {
        let guess = [s * th * DEG, v0, s * al * DEG];
        let start = if i == 0 { Start::DefaultGuess } else { Start::Continuation { from: format!("fall-back guess {}", i + 1), steps: 1 } };
        match solve_from(model, controls, guess, opts, start) {
            Ok(glide) => return Ok(glide),
            Err(error) => attempts.push(Attempt { start: AttemptStart::Guess(i + 1), error }),
        }
    }
    Err(EquilibriumError::AllStartsFailed { what: Motion::SteadyGlide, attempts })
}

/// Forward glide from one guess (θ, V, α), e.g. a neighbouring solution; `start` says where
/// the guess came from. The root must be physical (V > 0, |α| ≤ 45°, gliding the way m0
/// drives it).
pub fn solve_from(model: &Model, controls: Controls, guess: [f64; 3], opts: &NewtonOptions, start: Start) -> Result<Glide, EquilibriumError> {
    check_glide_controls(&controls)?;
    check_symmetric(model)?;
    let Controls { m0, r_p1, .. } = controls;
    let eqs = GlideEquations { model, m0, r_p1 };
    let what = Motion::SteadyGlide;
    let r = newton::solve(&eqs, guess, opts).map_err(|source| EquilibriumError::Newton { what, source })?;
    physical_glide(m0, r.x[0], r.x[1], r.x[2]).map_err(|why| EquilibriumError::NonPhysical { what, why, x: r.x.to_vec() })?;
    Ok(Glide::new(m0, r_p1, r.x[0], r.x[1], r.x[2], r, start))
}

/// The best lift-to-drag ratio of the vehicle and its angle of attack (rad), from
/// L/D = (K_L0 + K_Lα α)/(K_D0 + K_Dα α²) (eqs 3.9, 3.11 with δ = 0).
pub fn best_lift_to_drag(model: &Model) -> (f64, f64) {
    let h = &model.hydro;
    if h.k_d_alpha <= 0.0 || h.k_l_alpha == 0.0 {
        return (h.k_l0.abs() / h.k_d0.max(1e-300), 0.0);
    }
    // d/dα (L/D) = 0  ⇔  K_Lα K_Dα α² + 2 K_L0 K_Dα α − K_Lα K_D0 = 0
    let (a, b, cc) = (h.k_l_alpha * h.k_d_alpha, 2.0 * h.k_l0 * h.k_d_alpha, -h.k_l_alpha * h.k_d0);
    let disc = (b * b - 4.0 * a * cc).max(0.0).sqrt();
    let roots = [(-b + disc) / (2.0 * a), (-b - disc) / (2.0 * a)];
    let ld = |al: f64| (h.k_l0 + h.k_l_alpha * al) / (h.k_d0 + h.k_d_alpha * al * al);
    let best = roots.iter().copied().max_by(|x, y| ld(*x).partial_cmp(&ld(*y)).unwrap()).unwrap();
    (ld(best), best)
}

/// Equations of the inverse glide in unknowns (α, m0, r_p1) for a given glide angle γ and
/// speed V, with θ = γ + α.
#[derive(Debug, Clone)]
pub struct InverseGlideEquations<'a> {
    pub model: &'a Model,
    pub glide_angle: f64,
    pub speed: f64,
}

impl System<3> for InverseGlideEquations<'_> {
    fn residual<T: Scalar>(&self, y: &[T; 3]) -> [T; 3] {
        let theta = y[0] + self.glide_angle;
        let (vd, wd) = sagittal(self.model, theta, c(self.speed), y[0], y[1], y[2]);
        [vd[0], vd[2], wd[1]]
    }
    fn normalise(&self, y: &mut [f64; 3]) {
        y[0] = wrap_angle(y[0]);
    }
}

/// Inverse glide: (glide angle, speed) → (r_p1, m0, α, θ). Glide angles flatter than the
/// best lift-to-drag ratio allows are reported with the admissible range.
pub fn solve_inverse(model: &Model, glide_angle: f64, speed: f64, opts: &NewtonOptions) -> Result<Glide, EquilibriumError> {
    if !(speed > 0.0 && speed.is_finite()) {
        return Err(EquilibriumError::InvalidRequest(format!("speed must be positive (got {speed} m/s)")));
    }
    if !glide_angle.is_finite() || glide_angle.abs() >= 90.0 * DEG || glide_angle == 0.0 {
        return Err(EquilibriumError::InvalidRequest(format!(
            "glide angle must lie strictly between −90° and 90° and be non-zero (got {:.3}°)",
            glide_angle / DEG
        )));
    }
    check_symmetric(model)?;
    let (ld, al_best) = best_lift_to_drag(model);
    // Lift and drag balance the net weight: |cot γ| = L/D, so |γ| ≥ atan(1/(L/D)_max).
    let min_angle = (1.0 / ld).atan();
    if glide_angle.abs() < min_angle {
        return Err(EquilibriumError::GlideAngleUnreachable {
            requested_deg: glide_angle / DEG,
            min_deg: min_angle / DEG,
            best_lift_to_drag: ld,
            alpha_best_deg: al_best / DEG,
        });
    }
    let s = -glide_angle.signum(); // +1 descending
    let h = &model.hydro;
    let drag0 = h.k_d0 * speed * speed;
    let guess = [s * 2.0 * DEG, s * drag0 / (model.g * glide_angle.sin().abs()), 0.0];
    let eqs = InverseGlideEquations { model, glide_angle, speed };
    let what = Motion::InverseGlide;
    let r = newton::solve(&eqs, guess, opts).map_err(|source| EquilibriumError::Newton { what, source })?;
    let [alpha, m0, r_p1] = r.x;
    let theta = glide_angle + alpha;
    physical_glide(m0, theta, speed, alpha).map_err(|why| EquilibriumError::NonPhysical { what, why, x: r.x.to_vec() })?;
    Ok(Glide::new(m0, r_p1, theta, speed, alpha, r, Start::DefaultGuess))
}
