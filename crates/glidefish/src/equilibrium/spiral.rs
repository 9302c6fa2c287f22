//! Steady spirals (§5.1–5.2), their geometry (§8.1) and the inverse problem (§8.3.1).
//!
//! A steady spiral has constant roll and pitch, body velocity `v = R_bv(α,β)(V,0,0)ᵀ`
//! (eq 5.4) and angular velocity `ω = ω3·Rᵀk` about the inertial vertical (eq 5.3). Setting
//! v̇ = ω̇ = 0 in (3.4)–(3.5) gives the six steady-state equations (5.7)–(5.8), expanded in
//! the dissertation as (5.9)–(5.14). Here they are *not* typed in expanded form: the residual
//! is the model's own acceleration function evaluated on the spiral ansatz, so the equations
//! are the same code as the simulation, and the Jacobian (5.17)–(5.23) is exact by AD.
//!
//! Unknowns `x = (θ, φ, ω3, V, α, β)`, controls `u = (m0, r_p1, δ)` (§5.2.1).

use nalgebra::{SMatrix, SVector};
use num_dual::{jacobian, DualSVec64};

use super::newton::{self, NewtonOptions, NewtonReport, System};
use super::{glide, wrap_angle, Attempt, AttemptStart, EquilibriumError, Motion, Start};
use crate::dynamics::{Controls, Model};
use crate::scalar::{c, Scalar};
use crate::stability::{self, Stability};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The dissertation's initial guess (§5.2.1): θ = −10°, φ = −10°, ω3 = 0.1 rad/s,
/// V = 0.3 m/s, α = β = 0.
pub const DISSERTATION_GUESS: [f64; 6] = [-10.0 * DEG, -10.0 * DEG, 0.1, 0.3, 0.0, 0.0];

/// The spiral unknowns (θ, φ, ω3, V, α, β) of an 8-state reduced point (φ, θ, v, ω) of
/// [`crate::stability::attitude_velocity_field`] (e.g. a settled simulation): V = |v|,
/// α = atan2(v3, v1), β = asin(v2/V) (3.6), ω3 = ω·Rᵀk (5.3). A start for Newton.
pub fn state_from_reduced(s: &[f64; 8]) -> [f64; 6] {
    let (phi, theta) = (s[0], s[1]);
    let (v1, v2, v3) = (s[2], s[3], s[4]);
    let speed = (v1 * v1 + v2 * v2 + v3 * v3).sqrt();
    let k = [-theta.sin(), phi.sin() * theta.cos(), phi.cos() * theta.cos()];
    let w3 = s[5] * k[0] + s[6] * k[1] + s[7] * k[2];
    let beta = if speed > 0.0 { (v2 / speed).clamp(-1.0, 1.0).asin() } else { 0.0 };
    [theta, phi, w3, speed, v3.atan2(v1), beta]
}

/// Spiral ansatz: gravity direction k, body velocity and rate from (θ, φ, ω3, V, α, β).
#[inline(always)]
pub fn ansatz<T: Scalar>(x: &[T; 6]) -> ([T; 3], [T; 3], [T; 3]) {
    let (th, ph, w3, v, a, b) = (x[0], x[1], x[2], x[3], x[4], x[5]);
    let (st, ct) = th.sin_cos();
    let (sf, cf) = ph.sin_cos();
    let k = [-st, sf * ct, cf * ct]; // (5.1)
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = b.sin_cos();
    let vb = [v * ca * cb, v * sb, v * sa * cb]; // (5.4) with (3.6)
    let w = [w3 * k[0], w3 * k[1], w3 * k[2]]; // (5.3)
    (k, vb, w)
}

/// The steady-spiral equations (5.7)–(5.8) as accelerations (m/s², rad/s²).
#[derive(Debug, Clone)]
pub struct SpiralEquations<'a> {
    pub model: &'a Model,
    pub controls: Controls,
}

/// Canonical representative of a spiral state: V > 0, θ ∈ [−90°, 90°], angles in (−180°, 180°].
pub fn normalise_state(x: &mut [f64; 6]) {
    use std::f64::consts::PI;
    if x[3] < 0.0 {
        // (V, α, β) → (−V, α+π, −β) gives the same body velocity
        x[3] = -x[3];
        x[4] += PI;
        x[5] = -x[5];
    }
    x[0] = wrap_angle(x[0]);
    if x[0] > PI / 2.0 || x[0] < -PI / 2.0 {
        // (θ, φ) → (π−θ, φ+π) gives the same gravity direction Rᵀk
        x[0] = wrap_angle(PI - x[0]);
        x[1] += PI;
    }
    x[1] = wrap_angle(x[1]);
    x[4] = wrap_angle(x[4]);
    x[5] = wrap_angle(x[5]);
}

impl System<6> for SpiralEquations<'_> {
    fn residual<T: Scalar>(&self, x: &[T; 6]) -> [T; 6] {
        let (k, v, w) = ansatz(x);
        let u = Controls { m0: c(self.controls.m0), r_p1: c(self.controls.r_p1), tail: c(self.controls.tail) };
        let (vd, wd) = self.model.accelerations(k, v, w, u);
        [vd[0], vd[1], vd[2], wd[0], wd[1], wd[2]]
    }
    fn normalise(&self, x: &mut [f64; 6]) {
        normalise_state(x)
    }
}

/// Helix geometry of a spiral (§8.1): radius r, pitch parameter c = V_vertical/ω3,
/// curvature κ = r/(r²+c²), torsion τ = c/(r²+c²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Helix {
    pub radius: f64,
    pub curvature: f64,
    pub torsion: f64,
}

impl Helix {
    pub fn new(radius: f64, vertical_speed: f64, w3: f64) -> Self {
        let cc = vertical_speed / w3;
        let d = radius * radius + cc * cc;
        Helix { radius, curvature: radius / d, torsion: cc / d }
    }
}

/// A solved steady spiral with everything derived from it.
#[derive(Debug, Clone, PartialEq)]
pub struct Spiral {
    pub controls: Controls,
    /// Pitch θ, roll φ (rad).
    pub theta: f64,
    pub phi: f64,
    /// Angular rate about the inertial vertical ω3 (rad/s) = yaw rate.
    pub w3: f64,
    /// Speed V (m/s), angle of attack α and sideslip β (rad).
    pub speed: f64,
    pub alpha: f64,
    pub beta: f64,
    /// Vertical speed ż = k·v (m/s, positive descending), with the sideslip component.
    pub vertical_speed: f64,
    /// Turning radius √(V² − ż²)/|ω3| (m).
    pub radius: f64,
    /// The dissertation's variant (Table 5.2, eq 5.5 as computed there): the body velocity
    /// projected without its v2 component, `(V cosα cosβ, 0, V sinα cosβ)·Rᵀk` (m/s).
    pub vertical_speed_dissertation: f64,
    /// The dissertation's radius √(V² − V_vertical_dissertation²)/|ω3| (m), eq (5.6).
    pub radius_dissertation: f64,
    /// Curvature κ (1/m) and torsion τ (1/m) of the (physically correct) helix.
    pub curvature: f64,
    pub torsion: f64,
    /// Newton diagnostics.
    pub newton: NewtonReport<6>,
    /// Which start succeeded.
    pub start: Start,
}

impl Spiral {
    /// The unknown vector (θ, φ, ω3, V, α, β).
    pub fn state(&self) -> [f64; 6] {
        [self.theta, self.phi, self.w3, self.speed, self.alpha, self.beta]
    }

    fn from_solution(controls: Controls, r: NewtonReport<6>, start: Start) -> Self {
        let x = r.x;
        let (k, v, _) = ansatz(&x);
        let vz = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
        let vz_d = k[0] * v[0] + k[2] * v[2];
        let (speed, w3) = (x[3], x[2]);
        let radius = (speed * speed - vz * vz).max(0.0).sqrt() / w3.abs();
        let radius_d = (speed * speed - vz_d * vz_d).max(0.0).sqrt() / w3.abs();
        let h = Helix::new(radius, vz, w3);
        Spiral {
            controls,
            theta: x[0],
            phi: x[1],
            w3,
            speed,
            alpha: x[4],
            beta: x[5],
            vertical_speed: vz,
            radius,
            vertical_speed_dissertation: vz_d,
            radius_dissertation: radius_d,
            curvature: h.curvature,
            torsion: h.torsion,
            newton: r,
            start,
        }
    }

    /// The 8 attitude–velocity states (φ, θ, v, ω) of the spiral, for [`crate::stability`].
    pub fn reduced_state(&self) -> [f64; 8] {
        let (_, v, w) = ansatz(&self.state());
        [self.phi, self.theta, v[0], v[1], v[2], w[0], w[1], w[2]]
    }

    /// Local stability from the true linearisation of the full dynamics (8 states).
    pub fn stability(&self, model: &Model) -> Result<Stability, EquilibriumError> {
        stability::assess(&stability::linearise(model, &self.reduced_state(), &self.controls)).map_err(|source| EquilibriumError::Stability { what: Motion::SteadySpiral, source })
    }

    /// The dissertation's recipe (5.24), **not a true Jacobian of the dynamics**: the 6×6
    /// Jacobian of the steady-state equations with respect to (θ, φ, ω3, V, α, β), mapped
    /// to (v, ω) coordinates with the inverse of d(v, ω)/dx. It imposes ω ∥ Rᵀk. Offered to
    /// reproduce the eigenvalues quoted in §5.2.3.
    pub fn stability_as_printed(&self, model: &Model) -> Result<Stability, EquilibriumError> {
        let eqs = SpiralEquations { model, controls: self.controls };
        let (_, j) = newton::residual_and_jacobian(&eqs, &self.state());
        let (_, h) = jacobian(
            |x: SVector<DualSVec64<6>, 6>| {
                let a: [DualSVec64<6>; 6] = x.into();
                let (_, v, w) = ansatz(&a);
                SVector::from([v[0], v[1], v[2], w[0], w[1], w[2]])
            },
            &SVector::from(self.state()),
        );
        let hinv: SMatrix<f64, 6, 6> = h.try_inverse().ok_or_else(|| {
            EquilibriumError::InvalidRequest("d(v, ω)/dx of (5.24) is singular at this spiral".into())
        })?;
        stability::assess(&(j * hinv)).map_err(|source| EquilibriumError::Stability { what: Motion::SteadySpiral, source })
    }
}

fn physical(x: &[f64; 6]) -> Result<(), String> {
    if !(x[3] > 1e-6) {
        return Err(format!("speed V = {:.3e} m/s", x[3]));
    }
    if x[4].abs() > 45.0 * DEG {
        return Err(format!("angle of attack α = {:.2}° (|α| > 45°)", x[4] / DEG));
    }
    if x[5].abs() > 45.0 * DEG {
        return Err(format!("sideslip β = {:.2}° (|β| > 45°)", x[5] / DEG));
    }
    Ok(())
}

/// Solve for the spiral from one guess; the root must be physical (V > 0, |α|, |β| ≤ 45°).
pub fn solve_from(model: &Model, controls: Controls, guess: [f64; 6], opts: &NewtonOptions, start: Start) -> Result<Spiral, EquilibriumError> {
    let eqs = SpiralEquations { model, controls };
    let what = Motion::SteadySpiral;
    let r = newton::solve(&eqs, guess, opts).map_err(|source| EquilibriumError::Newton { what, source })?;
    physical(&r.x).map_err(|why| EquilibriumError::NonPhysical { what, why, x: r.x.to_vec() })?;
    Ok(Spiral::from_solution(controls, r, start))
}

fn check_controls(controls: &Controls) -> Result<(), EquilibriumError> {
    if !(controls.m0.is_finite() && controls.r_p1.is_finite() && controls.tail.is_finite()) {
        return Err(EquilibriumError::InvalidRequest(format!("controls must be finite: {controls:?}")));
    }
    if controls.m0 == 0.0 {
        return Err(EquilibriumError::InvalidRequest(
            "m0 = 0 (neutral buoyancy): there is no gliding or spiralling equilibrium".into(),
        ));
    }
    if controls.tail == 0.0 {
        return Err(EquilibriumError::InvalidRequest(
            "tail angle 0: the steady motion is a straight glide (ω3 = 0); solve a glide instead".into(),
        ));
    }
    Ok(())
}

/// Continuation in the tail angle: from a small tail angle, where the spiral is close to the
/// straight glide of the same (m0, r_p1), to the requested one, each step starting from the
/// previous solution.
pub fn continuation_from_glide(model: &Model, controls: Controls, opts: &NewtonOptions) -> Result<Spiral, EquilibriumError> {
    let g = glide::solve(model, Controls { tail: 0.0, ..controls }, None, opts)?;
    let target = controls.tail;
    let step = 2.5 * DEG;
    let n = ((target.abs() / step).ceil() as usize).max(2);
    // first point: tail tiny; spiral ≈ glide with a slow turn
    let mut x = [g.theta, 0.0, 0.0, g.speed, g.alpha, 0.0];
    let mut last: Option<Spiral> = None;
    for i in 1..=n {
        let u = Controls { tail: target * i as f64 / n as f64, ..controls };
        let s = solve_from(model, u, x, opts, Start::Continuation { from: "the straight glide".into(), steps: n })?;
        x = s.state();
        last = Some(s);
    }
    Ok(last.expect("n ≥ 2"))
}

/// Solve the steady spiral for `controls`: a user guess first if given, then the
/// dissertation's guess, then continuation in the tail angle from the straight glide. The
/// error of every start that failed is kept, in order, in
/// [`EquilibriumError::AllStartsFailed`].
pub fn solve(model: &Model, controls: Controls, user_guess: Option<[f64; 6]>, opts: &NewtonOptions) -> Result<Spiral, EquilibriumError> {
    check_controls(&controls)?;
    let mut attempts = Vec::new();
    if let Some(ug) = user_guess {
        match solve_from(model, controls, ug, opts, Start::UserGuess) {
            Ok(s) => return Ok(s),
            Err(error) => attempts.push(Attempt { start: AttemptStart::UserGuess, error }),
        }
    }
    // mirror the default guess for a negative tail angle (turn the other way)
    let mut g = DISSERTATION_GUESS;
    if controls.tail < 0.0 {
        g[1] = -g[1];
        g[2] = -g[2];
    }
    match solve_from(model, controls, g, opts, Start::DefaultGuess) {
        Ok(s) => return Ok(s),
        Err(error) => attempts.push(Attempt { start: AttemptStart::DefaultGuess, error }),
    }
    match continuation_from_glide(model, controls, opts) {
        Ok(s) => return Ok(s),
        Err(error) => attempts.push(Attempt { start: AttemptStart::ContinuationFromGlide, error }),
    }
    Err(EquilibriumError::AllStartsFailed { what: Motion::SteadySpiral, attempts })
}

/// Inverse spiral (§8.3.1, eq 8.37): the controls and states that give a helix of
/// curvature κ, torsion τ at speed V.
///
/// Unknowns `(θ, φ, α, β, m0, r_p1, δ)`; equations: the six steady-state equations with
/// ω3 = s·V·√(κ²+τ²) and the vertical-speed condition k·v = s·V·τ/√(κ²+τ²), where s = ±1 is
/// the sign of ω3 (the turning direction).
#[derive(Debug, Clone)]
pub struct InverseSpiralEquations<'a> {
    pub model: &'a Model,
    pub w3: f64,
    pub speed: f64,
    pub vertical_speed: f64,
}

impl System<7> for InverseSpiralEquations<'_> {
    fn residual<T: Scalar>(&self, y: &[T; 7]) -> [T; 7] {
        let x = [y[0], y[1], c(self.w3), c(self.speed), y[2], y[3]];
        let (k, v, w) = ansatz(&x);
        let u = Controls { m0: y[4], r_p1: y[5], tail: y[6] };
        let (vd, wd) = self.model.accelerations(k, v, w, u);
        let vz = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
        [vd[0], vd[1], vd[2], wd[0], wd[1], wd[2], vz - self.vertical_speed]
    }
    fn normalise(&self, y: &mut [f64; 7]) {
        let mut x = [y[0], y[1], self.w3, self.speed, y[2], y[3]];
        normalise_state(&mut x);
        y[0] = x[0];
        y[1] = x[1];
        y[2] = x[4];
        y[3] = x[5];
        y[6] = wrap_angle(y[6]);
    }
}

/// Result of the inverse spiral: the spiral (with its forward diagnostics) and the inverse
/// solve's own Newton report.
#[derive(Debug, Clone, PartialEq)]
pub struct InverseSpiral {
    pub spiral: Spiral,
    pub inverse_newton: NewtonReport<7>,
}

/// Solve the inverse spiral. `turn` is the sign of ω3 (+1: positive yaw rate).
pub fn solve_inverse(
    model: &Model,
    curvature: f64,
    torsion: f64,
    speed: f64,
    turn: f64,
    guess: Option<[f64; 7]>,
    opts: &NewtonOptions,
) -> Result<InverseSpiral, EquilibriumError> {
    if !(curvature > 0.0 && curvature.is_finite()) {
        return Err(EquilibriumError::InvalidRequest(format!("curvature must be positive (got {curvature} 1/m)")));
    }
    if !torsion.is_finite() || torsion == 0.0 {
        return Err(EquilibriumError::InvalidRequest(format!(
            "torsion must be non-zero and finite (got {torsion} 1/m; zero torsion is a level circle, which a glider cannot hold)"
        )));
    }
    if !(speed > 0.0 && speed.is_finite()) {
        return Err(EquilibriumError::InvalidRequest(format!("speed must be positive (got {speed} m/s)")));
    }
    let s = if turn < 0.0 { -1.0 } else { 1.0 };
    let n = (curvature * curvature + torsion * torsion).sqrt();
    let w3 = s * speed * n;
    let vz = s * speed * torsion / n;
    let eqs = InverseSpiralEquations { model, w3, speed, vertical_speed: vz };
    // default guess: a moderate descending (or ascending) spiral of the built-in kind
    let dir = vz.signum();
    let g = guess.unwrap_or([-40.0 * DEG * dir, -30.0 * DEG * s * dir, -DEG * dir, 4.0 * DEG * s, 0.025 * dir, 0.005, 45.0 * DEG * s]);
    let start = if guess.is_some() { Start::UserGuess } else { Start::DefaultGuess };
    let what = Motion::InverseSpiral;
    let r = newton::solve(&eqs, g, opts).map_err(|source| EquilibriumError::Newton { what, source })?;
    let y = r.x;
    let x = [y[0], y[1], w3, speed, y[2], y[3]];
    physical(&x).map_err(|why| EquilibriumError::NonPhysical { what, why, x: y.to_vec() })?;
    let controls = Controls { m0: y[4], r_p1: y[5], tail: y[6] };
    // Re-solve forward at the found controls for the forward diagnostics; it starts at the
    // inverse solution, so it is a polish of at most a few iterations.
    let spiral = solve_from(model, controls, x, opts, start)?;
    Ok(InverseSpiral { spiral, inverse_newton: r })
}
