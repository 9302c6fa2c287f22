//! The defining systems of fold and Hopf curves in two controls (p, q): standard extended
//! systems (Govaerts, *Numerical Methods for Bifurcations of Dynamical Equilibria*, §4.1 and
//! §4.3; Kuznetsov, *Elements of Applied Bifurcation Theory*, §10.2), each a one-parameter
//! [`Family`] in the first control p with the second control q among the unknowns, so that
//! [`crate::continuation::arclength`]'s bordered corrector traces them.
//!
//! - Fold: z = (x, q, v) ∈ ℝ¹³; F(x; p, q) = 0 (the steady-spiral equations (5.7)–(5.8)),
//!   F_x v = 0, ‖v‖² = 1.
//! - Hopf: z = (x, q, v_r, v_i, ω) ∈ ℝ²⁴; F = 0, A v_r + ω v_i = 0, A v_i − ω v_r = 0 (the
//!   real form of A v = iω v, A the 8-state linearisation of the full dynamics),
//!   ‖v_r‖² + ‖v_i‖² = 1 and the phase condition ⟨ℓ, v_i⟩ = 0 (ℓ = v_r at the start).
//!
//! Derivatives are exact: F_x v and A v are the ε-parts of the model evaluated at x + εv in
//! a dual number, and the whole Jacobian of the defining system (second derivatives of the
//! model included) is one forward-mode pass with those duals nested inside `DualSVec64`.

use nalgebra::{SMatrix, SVector};
use num_dual::{jacobian, Dual, DualSVec64};

use crate::continuation::family::{Family, Linearised, SpiralFamily};
use crate::dynamics::{Controls, Model};
use crate::equilibrium::spiral;
use crate::scalar::{c, Scalar};
use crate::stability;
use crate::vehicle::Control;

/// The two controls of a two-parameter picture: p (the curve's parameter, the map's first
/// axis) and q (the one-parameter branches' parameter, the map's second axis).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Plane {
    pub first: Control,
    pub second: Control,
}

impl Plane {
    /// `controls` with the first control at p and the second at q.
    pub fn controls<T: Scalar>(&self, fixed: &Controls, p: T, q: T) -> Controls<T> {
        let mut u = Controls { m0: c(fixed.m0), r_p1: c(fixed.r_p1), tail: c(fixed.tail) };
        for (k, v) in [(self.first, p), (self.second, q)] {
            match k {
                Control::M0 => u.m0 = v,
                Control::RP1 => u.r_p1 = v,
                Control::Tail => u.tail = v,
            }
        }
        u
    }
}

/// The steady-spiral residual (5.7)–(5.8): the model's accelerations on the spiral ansatz.
pub(crate) fn spiral_residual<T: Scalar>(model: &Model, x: &[T; 6], u: Controls<T>) -> [T; 6] {
    let (k, v, w) = spiral::ansatz(x);
    let (vd, wd) = model.accelerations(k, v, w, u);
    [vd[0], vd[1], vd[2], wd[0], wd[1], wd[2]]
}

/// The 8-state (φ, θ, v, ω) of the steady spiral x (θ, φ, ω3, V, α, β).
pub(crate) fn eight_state<T: Scalar>(x: &[T; 6]) -> [T; 8] {
    let (_, v, w) = spiral::ansatz(x);
    [x[1], x[0], v[0], v[1], v[2], w[0], w[1], w[2]]
}

fn lift<T: Scalar>(u: Controls<T>) -> Controls<Dual<T>> {
    Controls { m0: Dual::from_re(u.m0), r_p1: Dual::from_re(u.r_p1), tail: Dual::from_re(u.tail) }
}

/// F_x v: the ε-part of F(x + εv).
fn steady_directional<T: Scalar>(model: &Model, x: &[T; 6], v: &[T; 6], u: Controls<T>) -> [T; 6]
where
    Dual<T>: Scalar,
{
    let xe: [Dual<T>; 6] = std::array::from_fn(|i| Dual::new(x[i], v[i]));
    spiral_residual(model, &xe, lift(u)).map(|r| r.eps)
}

/// A v: the ε-part of the 8-state field at s + εv (A the linearisation at s).
fn dynamics_directional<T: Scalar>(model: &Model, s: &[T; 8], v: &[T; 8], u: Controls<T>) -> [T; 8]
where
    Dual<T>: Scalar,
{
    let se: [Dual<T>; 8] = std::array::from_fn(|i| Dual::new(s[i], v[i]));
    stability::attitude_velocity_field(model, &se, lift(u)).map(|r| r.eps)
}

/// The 8-state linearisation A at the spiral x with controls u.
pub(crate) fn dynamics_jacobian(model: &Model, x: &[f64; 6], u: &Controls) -> SMatrix<f64, 8, 8> {
    stability::linearise(model, &eight_state(x), u)
}

/// The fold curve's extended system in z = (x, q, v), parameter p.
#[derive(Debug, Clone)]
pub struct FoldSystem {
    pub model: Model,
    pub fixed: Controls,
    pub plane: Plane,
}

impl FoldSystem {
    fn residual_generic<T: Scalar>(&self, z: &[T; 13], p: T) -> [T; 13]
    where
        Dual<T>: Scalar,
    {
        let x: [T; 6] = std::array::from_fn(|i| z[i]);
        let v: [T; 6] = std::array::from_fn(|i| z[7 + i]);
        let u = self.plane.controls(&self.fixed, p, z[6]);
        let f = spiral_residual(&self.model, &x, u);
        let fv = steady_directional(&self.model, &x, &v, u);
        let norm = v.iter().fold(c::<T>(-1.0), |s, vi| s + *vi * *vi);
        let mut out = [c(0.0); 13];
        out[..6].copy_from_slice(&f);
        out[6..12].copy_from_slice(&fv);
        out[12] = norm;
        out
    }

    /// (x, q) of a point of the curve.
    pub fn split(z: &[f64; 13]) -> ([f64; 6], f64) {
        (std::array::from_fn(|i| z[i]), z[6])
    }
}

fn one_pass<const N: usize, const M: usize>(f: impl Fn(&[DualSVec64<M>; N], DualSVec64<M>) -> [DualSVec64<M>; N], z: &[f64; N], p: f64) -> Linearised<N> {
    let mut y = SVector::<f64, M>::zeros();
    y.as_mut_slice()[..N].copy_from_slice(z);
    y[N] = p;
    let (f, j) = jacobian(
        |y: SVector<DualSVec64<M>, M>| {
            let a: [DualSVec64<M>; N] = std::array::from_fn(|i| y[i]);
            SVector::<DualSVec64<M>, N>::from(f(&a, y[N]))
        },
        &y,
    );
    Linearised { f, fx: j.fixed_view::<N, N>(0, 0).into_owned(), fp: j.column(N).into_owned() }
}

fn spiral_admissible(model: &Model, x: &[f64; 6]) -> Result<(), String> {
    // the physical region of the spiral family (V > 0, |α|, |β| ≤ 45°, |θ| < 89°)
    SpiralFamily { model: model.clone(), controls: Controls::new(0.0, 0.0, 0.0), parameter: crate::continuation::Parameter::Control(Control::Tail) }.admissible(x, 0.0)
}

impl Family<13> for FoldSystem {
    fn residual(&self, z: &[f64; 13], p: f64) -> [f64; 13] {
        self.residual_generic(z, p)
    }

    fn linearise(&self, z: &[f64; 13], p: f64) -> Linearised<13> {
        one_pass::<13, 14>(|a, p| self.residual_generic(a, p), z, p)
    }

    fn normalise(&self, _z: &mut [f64; 13]) {
        // angles stay continuous along a curve (no wrapping: v is tied to the representative)
    }

    fn dynamics_jacobian(&self, z: &[f64; 13], p: f64) -> SMatrix<f64, 8, 8> {
        let (x, q) = Self::split(z);
        dynamics_jacobian(&self.model, &x, &self.plane.controls(&self.fixed, p, q))
    }

    fn admissible(&self, z: &[f64; 13], _p: f64) -> Result<(), String> {
        spiral_admissible(&self.model, &Self::split(z).0)
    }

    fn unknowns(&self) -> &'static [&'static str] {
        &["theta", "phi", "w3", "V", "alpha", "beta", "q", "v1", "v2", "v3", "v4", "v5", "v6"]
    }
}

/// The Hopf curve's extended system in z = (x, q, v_r, v_i, ω), parameter p.
#[derive(Debug, Clone)]
pub struct HopfSystem {
    pub model: Model,
    pub fixed: Controls,
    pub plane: Plane,
    /// The phase condition's reference ⟨ℓ, v_i⟩ = 0.
    pub phase: [f64; 8],
}

impl HopfSystem {
    fn residual_generic<T: Scalar>(&self, z: &[T; 24], p: T) -> [T; 24]
    where
        Dual<T>: Scalar,
    {
        let x: [T; 6] = std::array::from_fn(|i| z[i]);
        let vr: [T; 8] = std::array::from_fn(|i| z[7 + i]);
        let vi: [T; 8] = std::array::from_fn(|i| z[15 + i]);
        let w = z[23];
        let u = self.plane.controls(&self.fixed, p, z[6]);
        let f = spiral_residual(&self.model, &x, u);
        let s = eight_state(&x);
        let avr = dynamics_directional(&self.model, &s, &vr, u);
        let avi = dynamics_directional(&self.model, &s, &vi, u);
        let mut out = [c(0.0); 24];
        out[..6].copy_from_slice(&f);
        for i in 0..8 {
            out[6 + i] = avr[i] + w * vi[i];
            out[14 + i] = avi[i] - w * vr[i];
        }
        out[22] = vr.iter().chain(vi.iter()).fold(c::<T>(-1.0), |a, b| a + *b * *b);
        out[23] = vi.iter().zip(self.phase.iter()).fold(c::<T>(0.0), |a, (b, l)| a + *b * *l);
        out
    }

    /// (x, q, ω) of a point of the curve.
    pub fn split(z: &[f64; 24]) -> ([f64; 6], f64, f64) {
        (std::array::from_fn(|i| z[i]), z[6], z[23])
    }
}

impl Family<24> for HopfSystem {
    fn residual(&self, z: &[f64; 24], p: f64) -> [f64; 24] {
        self.residual_generic(z, p)
    }

    fn linearise(&self, z: &[f64; 24], p: f64) -> Linearised<24> {
        one_pass::<24, 25>(|a, p| self.residual_generic(a, p), z, p)
    }

    fn dynamics_jacobian(&self, z: &[f64; 24], p: f64) -> SMatrix<f64, 8, 8> {
        let (x, q, _) = Self::split(z);
        dynamics_jacobian(&self.model, &x, &self.plane.controls(&self.fixed, p, q))
    }

    fn admissible(&self, z: &[f64; 24], _p: f64) -> Result<(), String> {
        spiral_admissible(&self.model, &Self::split(z).0)
    }

    fn unknowns(&self) -> &'static [&'static str] {
        &["theta", "phi", "w3", "V", "alpha", "beta", "q", "vr1", "vr2", "vr3", "vr4", "vr5", "vr6", "vr7", "vr8", "vi1", "vi2", "vi3", "vi4", "vi5", "vi6", "vi7", "vi8", "omega"]
    }
}
