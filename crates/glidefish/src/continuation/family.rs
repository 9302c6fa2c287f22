//! One-parameter families of steady motions, F(x, p) = 0: the steady-spiral equations
//! (5.7)–(5.8) in x = (θ, φ, ω3, V, α, β) and the steady-glide equations (4.7)–(4.9) in
//! x = (θ, V, α), with one control or one vehicle coefficient as the parameter p.
//!
//! The residual is the model's own acceleration function on the motion's ansatz (the same
//! code as the simulation). For a control parameter the whole Jacobian (F_x | F_p) comes
//! from one forward-mode AD pass; for a vehicle coefficient F_x is exact by AD and F_p is a
//! central difference of the residual (the model's coefficients are plain `f64`), with the
//! step chosen for a relative error near ε^(2/3).

use nalgebra::{SMatrix, SVector};
use num_dual::{jacobian, DualSVec64};

use crate::dynamics::{Controls, Model};
use crate::equilibrium::{glide, spiral, wrap_angle};
use crate::identify::Parameter as Coefficient;
use crate::scalar::{c, Scalar};
use crate::stability;
use crate::vehicle::Control;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// What is varied along a branch.
#[derive(Debug, Clone, PartialEq)]
pub enum Parameter {
    /// A control: m0 (kg), r_p1 (m) or the tail angle δ (rad).
    Control(Control),
    /// A vehicle coefficient by its identify name (`KL_alpha`, `mw_rw3`, `J1`, …), in the SI
    /// unit of that name.
    Coefficient(Coefficient),
}

impl Parameter {
    /// The name in messages and column headers (`tail`, `m0`, `r_p1`, `KL_alpha`).
    pub fn name(&self) -> &str {
        match self {
            Parameter::Control(c) => c.name(),
            Parameter::Coefficient(p) => &p.name,
        }
    }

    /// The unit the parameter is shown in and the factor from SI to it (`deg`, `g`, `cm`;
    /// a coefficient's own SI unit with factor 1).
    pub fn display_unit(&self) -> (&'static str, f64) {
        match self {
            Parameter::Control(c) => c.display_unit(),
            Parameter::Coefficient(p) => (p.unit(), 1.0),
        }
    }

    /// The parameter's value in `controls` and `model` (SI).
    pub fn value(&self, model: &Model, controls: &Controls) -> f64 {
        match self {
            Parameter::Control(Control::M0) => controls.m0,
            Parameter::Control(Control::RP1) => controls.r_p1,
            Parameter::Control(Control::Tail) => controls.tail,
            Parameter::Coefficient(p) => p.get(model, None).unwrap_or(f64::NAN),
        }
    }
}

fn with_control<T: Scalar>(u: &Controls, which: Control, p: T) -> Controls<T> {
    let mut out = Controls { m0: c(u.m0), r_p1: c(u.r_p1), tail: c(u.tail) };
    match which {
        Control::M0 => out.m0 = p,
        Control::RP1 => out.r_p1 = p,
        Control::Tail => out.tail = p,
    }
    out
}

/// F, F_x and F_p at one point of a family.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linearised<const N: usize> {
    pub f: SVector<f64, N>,
    pub fx: SMatrix<f64, N, N>,
    pub fp: SVector<f64, N>,
}

/// A one-parameter family of steady motions.
pub trait Family<const N: usize> {
    /// F(x, p): the steady-state equations at parameter value p.
    fn residual(&self, x: &[f64; N], p: f64) -> [f64; N];
    /// F, the exact F_x and F_p at (x, p).
    fn linearise(&self, x: &[f64; N], p: f64) -> Linearised<N>;
    /// Bring x to its canonical representative (angles wrapped, V > 0).
    fn normalise(&self, _x: &mut [f64; N]) {}
    /// The 8-state linearisation (φ, θ, v, ω) of the full dynamics at (x, p), for stability.
    fn dynamics_jacobian(&self, x: &[f64; N], p: f64) -> SMatrix<f64, 8, 8>;
    /// `Err(why)` when (x, p) leaves the physical region (V ≤ 0, |α| or |β| > 45°, |θ| at 90°).
    fn admissible(&self, x: &[f64; N], p: f64) -> Result<(), String>;
    /// Names of the unknowns, in order.
    fn unknowns(&self) -> &'static [&'static str];
}

/// The model at parameter value p: `base` with the coefficient replaced.
fn model_at(base: &Model, coefficient: &Coefficient, p: f64) -> Model {
    let mut m = base.clone();
    coefficient.apply(&mut m, &mut None, p);
    m
}

/// Central-difference step for F_p at p.
fn fd_step(p: f64) -> f64 {
    f64::EPSILON.cbrt() * p.abs().max(1e-3)
}

/// Steady spirals as a one-parameter family (x = θ, φ, ω3, V, α, β).
#[derive(Debug, Clone)]
pub struct SpiralFamily {
    pub model: Model,
    /// The controls that stay fixed (the varied one is overwritten by p).
    pub controls: Controls,
    pub parameter: Parameter,
}

impl SpiralFamily {
    /// Controls and model at parameter value p.
    pub fn at(&self, p: f64) -> (Model, Controls) {
        match &self.parameter {
            Parameter::Control(k) => (self.model.clone(), with_control(&self.controls, *k, p)),
            Parameter::Coefficient(q) => (model_at(&self.model, q, p), self.controls),
        }
    }

    fn residual_generic<T: Scalar>(model: &Model, x: &[T; 6], u: Controls<T>) -> [T; 6] {
        let (k, v, w) = spiral::ansatz(x);
        let (vd, wd) = model.accelerations(k, v, w, u);
        [vd[0], vd[1], vd[2], wd[0], wd[1], wd[2]]
    }
}

impl Family<6> for SpiralFamily {
    fn residual(&self, x: &[f64; 6], p: f64) -> [f64; 6] {
        let (m, u) = self.at(p);
        Self::residual_generic(&m, x, u)
    }

    fn linearise(&self, x: &[f64; 6], p: f64) -> Linearised<6> {
        match &self.parameter {
            Parameter::Control(k) => {
                // one AD pass in the seven directions (x, p)
                let y = SVector::<f64, 7>::from([x[0], x[1], x[2], x[3], x[4], x[5], p]);
                let (f, j) = jacobian(
                    |y: SVector<DualSVec64<7>, 7>| {
                        let a = [y[0], y[1], y[2], y[3], y[4], y[5]];
                        SVector::from(Self::residual_generic(&self.model, &a, with_control(&self.controls, *k, y[6])))
                    },
                    &y,
                );
                Linearised { f, fx: j.fixed_view::<6, 6>(0, 0).into_owned(), fp: j.column(6).into_owned() }
            }
            Parameter::Coefficient(q) => {
                let m = model_at(&self.model, q, p);
                let eqs = spiral::SpiralEquations { model: &m, controls: self.controls };
                let (f, fx) = crate::numerics::newton::residual_and_jacobian(&eqs, x);
                let h = fd_step(p);
                let fp = (SVector::from(self.residual(x, p + h)) - SVector::from(self.residual(x, p - h))) / (2.0 * h);
                Linearised { f: SVector::from(f), fx, fp }
            }
        }
    }

    fn normalise(&self, x: &mut [f64; 6]) {
        spiral::normalise_state(x)
    }

    fn dynamics_jacobian(&self, x: &[f64; 6], p: f64) -> SMatrix<f64, 8, 8> {
        let (m, u) = self.at(p);
        let (_, v, w) = spiral::ansatz(x);
        stability::linearise(&m, &[x[1], x[0], v[0], v[1], v[2], w[0], w[1], w[2]], &u)
    }

    fn admissible(&self, x: &[f64; 6], _p: f64) -> Result<(), String> {
        admissible_common(x[0], x[3], x[4], x[5])
    }

    fn unknowns(&self) -> &'static [&'static str] {
        &["theta", "phi", "w3", "V", "alpha", "beta"]
    }
}

fn admissible_common(theta: f64, speed: f64, alpha: f64, beta: f64) -> Result<(), String> {
    if !(speed > 1e-6) {
        return Err(format!("the speed V = {speed:.3e} m/s reached zero"));
    }
    if alpha.abs() > 45.0 * DEG {
        return Err(format!("the angle of attack α = {:.2}° left the model's range |α| ≤ 45°", alpha / DEG));
    }
    if beta.abs() > 45.0 * DEG {
        return Err(format!("the sideslip β = {:.2}° left the model's range |β| ≤ 45°", beta / DEG));
    }
    if theta.abs() > 89.0 * DEG {
        return Err(format!("the pitch θ = {:.2}° reached the Euler-angle singularity at ±90°", theta / DEG));
    }
    Ok(())
}

/// Steady glides as a one-parameter family (x = θ, V, α); the parameter is m0, r_p1 or a
/// vehicle coefficient (a glide has no tail angle).
#[derive(Debug, Clone)]
pub struct GlideFamily {
    pub model: Model,
    pub controls: Controls,
    pub parameter: Parameter,
}

impl GlideFamily {
    fn at(&self, p: f64) -> (Model, Controls) {
        match &self.parameter {
            Parameter::Control(k) => (self.model.clone(), with_control(&Controls { tail: 0.0, ..self.controls }, *k, p)),
            Parameter::Coefficient(q) => (model_at(&self.model, q, p), Controls { tail: 0.0, ..self.controls }),
        }
    }

    fn residual_generic<T: Scalar>(model: &Model, x: &[T; 3], u: Controls<T>) -> [T; 3] {
        let (st, ct) = x[0].sin_cos();
        let (sa, ca) = x[2].sin_cos();
        let z: T = c(0.0);
        // (4.7)–(4.9): the v̇1, v̇3, ω̇2 components at k = (−sinθ, 0, cosθ), v = (V cosα, 0, V sinα)
        let (vd, wd) = model.accelerations([-st, z, ct], [x[1] * ca, z, x[1] * sa], [z, z, z], u);
        [vd[0], vd[2], wd[1]]
    }
}

impl Family<3> for GlideFamily {
    fn residual(&self, x: &[f64; 3], p: f64) -> [f64; 3] {
        let (m, u) = self.at(p);
        Self::residual_generic(&m, x, u)
    }

    fn linearise(&self, x: &[f64; 3], p: f64) -> Linearised<3> {
        match &self.parameter {
            Parameter::Control(k) => {
                let y = SVector::<f64, 4>::from([x[0], x[1], x[2], p]);
                let base = Controls { tail: 0.0, ..self.controls };
                let (f, j) = jacobian(
                    |y: SVector<DualSVec64<4>, 4>| SVector::from(Self::residual_generic(&self.model, &[y[0], y[1], y[2]], with_control(&base, *k, y[3]))),
                    &y,
                );
                Linearised { f, fx: j.fixed_view::<3, 3>(0, 0).into_owned(), fp: j.column(3).into_owned() }
            }
            Parameter::Coefficient(q) => {
                let m = model_at(&self.model, q, p);
                let eqs = glide::GlideEquations { model: &m, m0: self.controls.m0, r_p1: self.controls.r_p1 };
                let (f, fx) = crate::numerics::newton::residual_and_jacobian(&eqs, x);
                let h = fd_step(p);
                let fp = (SVector::from(self.residual(x, p + h)) - SVector::from(self.residual(x, p - h))) / (2.0 * h);
                Linearised { f: SVector::from(f), fx, fp }
            }
        }
    }

    fn normalise(&self, x: &mut [f64; 3]) {
        if x[1] < 0.0 {
            x[1] = -x[1];
            x[2] += std::f64::consts::PI;
        }
        x[0] = wrap_angle(x[0]);
        x[2] = wrap_angle(x[2]);
    }

    fn dynamics_jacobian(&self, x: &[f64; 3], p: f64) -> SMatrix<f64, 8, 8> {
        let (m, u) = self.at(p);
        let (sa, ca) = x[2].sin_cos();
        stability::linearise(&m, &[0.0, x[0], x[1] * ca, 0.0, x[1] * sa, 0.0, 0.0, 0.0], &u)
    }

    fn admissible(&self, x: &[f64; 3], _p: f64) -> Result<(), String> {
        admissible_common(x[0], x[1], x[2], 0.0)
    }

    fn unknowns(&self) -> &'static [&'static str] {
        &["theta", "V", "alpha"]
    }
}
