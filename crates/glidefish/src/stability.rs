//! Local stability of steady motions (§5.2.3): the true linearisation of the full dynamics,
//! and the dissertation's recipe (5.24) as an explicitly labelled variant.
//!
//! Position and heading ψ are cyclic (the dynamics do not depend on them), so a steady
//! glide or spiral is an equilibrium of the 8 states
//! `s = (φ, θ, v1, v2, v3, ω1, ω2, ω3)` with the Euler-angle kinematics
//! `φ̇ = ω1 + (ω2 sinφ + ω3 cosφ) tanθ`, `θ̇ = ω2 cosφ − ω3 sinφ` and the dynamics (3.4)–(3.5).
//! Its Jacobian comes from automatic differentiation of the same model code.

use nalgebra::{Complex, SMatrix, SVector};
use num_dual::{jacobian, DualSVec64};

use crate::dynamics::{Controls, Model};
use crate::scalar::{c, Scalar};

/// Names of the states of [`attitude_velocity_field`], in order.
pub const STATE_NAMES: [&str; 8] = ["phi", "theta", "v1", "v2", "v3", "w1", "w2", "w3"];

/// The reduced vector field on (φ, θ, v, ω): the full model with position and heading
/// dropped.
pub fn attitude_velocity_field<T: Scalar>(model: &Model, s: &[T; 8], u: Controls<T>) -> [T; 8] {
    let (phi, theta) = (s[0], s[1]);
    let v = [s[2], s[3], s[4]];
    let w = [s[5], s[6], s[7]];
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let k = [-st, sf * ct, cf * ct]; // Rᵀk, eq (5.1)
    let (vd, wd) = model.accelerations(k, v, w, u);
    let phid = w[0] + (w[1] * sf + w[2] * cf) * (st / ct);
    let thetad = w[1] * cf - w[2] * sf;
    [phid, thetad, vd[0], vd[1], vd[2], wd[0], wd[1], wd[2]]
}

/// Exact Jacobian of [`attitude_velocity_field`] at s.
pub fn linearise(model: &Model, s: &[f64; 8], u: &Controls) -> SMatrix<f64, 8, 8> {
    let uu = Controls { m0: c(u.m0), r_p1: c(u.r_p1), tail: c(u.tail) };
    let (_, j) = jacobian(
        |x: SVector<DualSVec64<8>, 8>| {
            let a: [DualSVec64<8>; 8] = x.into();
            SVector::from(attitude_velocity_field(model, &a, uu))
        },
        &SVector::from(*s),
    );
    j
}

/// Eigenvalues and the verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Stability {
    /// Eigenvalues (1/s), sorted by decreasing real part.
    pub eigenvalues: Vec<Complex<f64>>,
    /// All real parts negative (Hurwitz).
    pub stable: bool,
    /// Largest real part (1/s).
    pub spectral_abscissa: f64,
    /// Time constant of the slowest mode, −1/max Re λ (s); infinite if not stable.
    pub slowest_time_constant: f64,
}

/// Why the eigenvalues of a linearisation could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StabilityError {
    /// The matrix has a NaN or infinite entry (checked before any decomposition: the
    /// eigenvalue iteration would never end on it).
    #[error("the linearisation has a non-finite entry {value} at row {row}, column {col} (counting from 1)")]
    NonFinite { row: usize, col: usize, value: f64 },
    /// The Schur (Francis QR) iteration did not converge within its cap, or gave non-finite
    /// eigenvalues (entries so large that the iteration overflows).
    #[error("the eigenvalues of the {n}×{n} linearisation did not converge in {iterations} QR iterations (largest entry {largest:e})")]
    NotConverged { n: usize, iterations: usize, largest: f64 },
}

/// Iteration cap of the eigenvalue computation of an n×n matrix: 100·max(n, 4) Francis QR
/// steps (a converging matrix takes two to four per eigenvalue).
pub fn eigen_iteration_cap(n: usize) -> usize {
    100 * n.max(4)
}

/// Eigenvalues of a square matrix and the Hurwitz verdict. The matrix must be finite, and
/// the eigenvalue iteration is capped ([`eigen_iteration_cap`]).
pub fn assess<const N: usize>(a: &SMatrix<f64, N, N>) -> Result<Stability, StabilityError> {
    let mut largest = 0.0f64;
    for c in 0..N {
        for r in 0..N {
            let v = a[(r, c)];
            if !v.is_finite() {
                return Err(StabilityError::NonFinite { row: r + 1, col: c + 1, value: v });
            }
            largest = largest.max(v.abs());
        }
    }
    let d = nalgebra::DMatrix::from_fn(N, N, |r, c| a[(r, c)]);
    let cap = eigen_iteration_cap(N);
    let not_converged = StabilityError::NotConverged { n: N, iterations: cap, largest };
    let schur = nalgebra::linalg::Schur::try_new(d, f64::EPSILON, cap).ok_or_else(|| not_converged.clone())?;
    let mut ev: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
    if !ev.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
        return Err(not_converged);
    }
    ev.sort_by(|x, y| y.re.partial_cmp(&x.re).unwrap_or(std::cmp::Ordering::Equal).then(y.im.partial_cmp(&x.im).unwrap_or(std::cmp::Ordering::Equal)));
    let abscissa = ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    let stable = abscissa < 0.0;
    Ok(Stability {
        eigenvalues: ev,
        stable,
        spectral_abscissa: abscissa,
        slowest_time_constant: if stable { -1.0 / abscissa } else { f64::INFINITY },
    })
}
