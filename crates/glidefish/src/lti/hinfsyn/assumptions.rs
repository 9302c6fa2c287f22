//! The assumptions of the Glover–Doyle H∞ output-feedback synthesis, checked on the plant.
//!
//! (A1) (A, B₂) stabilisable and (C₂, A) detectable; (A2) D₁₂ full column rank and D₂₁ full
//! row rank; (A3) [A − jωI, B₂; C₁, D₁₂] full column rank and (A4) [A − jωI, B₁; C₂, D₂₁]
//! full row rank for every real ω (Zhou–Doyle–Glover §17.1; SLICOT SB10FD INFO = 1–4).
//!
//! (A3) is checked on the normalised plant (D₁₂ = [0; I], C₁ = [C₁₁; C₁₂]): the column ops
//! [A − sI, B₂; C₁₁, 0; C₁₂, I]·[I 0; −C₁₂ I] = [A − B₂C₁₂ − sI, B₂; C₁₁, 0; 0, I] show that
//! the matrix loses rank exactly at the unobservable modes of (C₁₁, A − B₂C₁₂) (all
//! eigenvalues of A − B₂C₁₂ if C₁₁ is empty). (A4) is the dual: the uncontrollable modes of
//! (A − B₁₂C₂, B₁₁). A mode counts as on the axis if |Re λ| ≤ 1e-8·(‖M‖_F + |λ|) with M the
//! matrix whose modes they are.

use nalgebra::{Complex, DMatrix};

use super::super::lyapunov::eigenvalues;
use super::super::structure::pbh_modes;
use super::super::LtiError;
use super::normalise::Plant;

/// Relative rank tolerance of D₁₂ and D₂₁: σ_min/σ_max below √ε (SLICOT's default TOL).
pub const RANK_TOLERANCE: f64 = 1.4901161193847656e-8;
/// Relative distance of a mode from the imaginary axis below which it counts as on it.
pub const AXIS_TOLERANCE: f64 = 1e-8;

/// A violated assumption of the H∞ synthesis, with the evidence.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "assumption", rename_all = "snake_case"))]
pub enum HinfAssumption {
    /// (A, B₂) is not stabilisable: these modes of A (Re λ ≥ 0) are uncontrollable from u.
    Stabilisable {
        #[cfg_attr(feature = "serde", serde(serialize_with = "super::serial::complex_pairs"))]
        modes: Vec<Complex<f64>>,
    },
    /// (C₂, A) is not detectable: these modes of A (Re λ ≥ 0) are unobservable from y.
    Detectable {
        #[cfg_attr(feature = "serde", serde(serialize_with = "super::serial::complex_pairs"))]
        modes: Vec<Complex<f64>>,
    },
    /// D₁₂ (p₁×m₂) does not have full column rank m₂: its singular values (largest first).
    D12FullColumnRank { rows: usize, cols: usize, singular_values: Vec<f64> },
    /// D₂₁ (p₂×m₁) does not have full row rank p₂: its singular values (largest first).
    D21FullRowRank { rows: usize, cols: usize, singular_values: Vec<f64> },
    /// [A − jωI, B₂; C₁, D₁₂] loses column rank at these s = σ + jω (invariant zeros of
    /// (A, B₂, C₁, D₁₂) on the imaginary axis).
    ControlZeroOnAxis {
        #[cfg_attr(feature = "serde", serde(serialize_with = "super::serial::complex_pairs"))]
        zeros: Vec<Complex<f64>>,
    },
    /// [A − jωI, B₁; C₂, D₂₁] loses row rank at these s (invariant zeros of
    /// (A, B₁, C₂, D₂₁) on the imaginary axis).
    MeasurementZeroOnAxis {
        #[cfg_attr(feature = "serde", serde(serialize_with = "super::serial::complex_pairs"))]
        zeros: Vec<Complex<f64>>,
    },
}

fn fmt_list(zs: &[Complex<f64>]) -> String {
    zs.iter()
        .map(|z| if z.im == 0.0 { format!("{:.6}", z.re) } else { format!("{:.6}{:+.6}i", z.re, z.im) })
        .collect::<Vec<_>>()
        .join(", ")
}

fn fmt_omegas(zs: &[Complex<f64>]) -> String {
    let mut w: Vec<f64> = zs.iter().map(|z| z.im.abs()).collect();
    w.sort_by(f64::total_cmp);
    w.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs().max(1.0));
    w.iter().map(|w| format!("{w:.6}")).collect::<Vec<_>>().join(", ")
}

impl std::fmt::Display for HinfAssumption {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HinfAssumption::Stabilisable { modes } => write!(
                f,
                "\"(A, B2) stabilisable\": the eigenvalue(s) {} of A (real part ≥ 0) are uncontrollable from the control inputs (PBH test)",
                fmt_list(modes)
            ),
            HinfAssumption::Detectable { modes } => write!(
                f,
                "\"(C2, A) detectable\": the eigenvalue(s) {} of A (real part ≥ 0) are unobservable from the measurements (PBH test)",
                fmt_list(modes)
            ),
            HinfAssumption::D12FullColumnRank { rows, cols, singular_values } => write!(
                f,
                "\"D12 full column rank\": D12 is {rows}×{cols}, its singular values are [{}] (σ_min/σ_max must exceed {RANK_TOLERANCE:.1e}{}); every control input must reach the performance outputs directly",
                singular_values.iter().map(|s| format!("{s:.3e}")).collect::<Vec<_>>().join(", "),
                if rows < cols { ", and it needs at least as many rows as columns" } else { "" }
            ),
            HinfAssumption::D21FullRowRank { rows, cols, singular_values } => write!(
                f,
                "\"D21 full row rank\": D21 is {rows}×{cols}, its singular values are [{}] (σ_min/σ_max must exceed {RANK_TOLERANCE:.1e}{}); every measurement must carry direct noise from the exogenous inputs",
                singular_values.iter().map(|s| format!("{s:.3e}")).collect::<Vec<_>>().join(", "),
                if cols < rows { ", and it needs at least as many columns as rows" } else { "" }
            ),
            HinfAssumption::ControlZeroOnAxis { zeros } => write!(
                f,
                "\"[A − jωI, B2; C1, D12] full column rank for all ω\": it loses rank at ω = {} rad/s (zeros {} of the control-to-performance channel on the imaginary axis)",
                fmt_omegas(zeros),
                fmt_list(zeros)
            ),
            HinfAssumption::MeasurementZeroOnAxis { zeros } => write!(
                f,
                "\"[A − jωI, B1; C2, D21] full row rank for all ω\": it loses rank at ω = {} rad/s (zeros {} of the disturbance-to-measurement channel on the imaginary axis)",
                fmt_omegas(zeros),
                fmt_list(zeros)
            ),
        }
    }
}

/// Singular values of `m`, largest first (empty for an empty matrix).
fn singular_values(m: &DMatrix<f64>) -> Result<Vec<f64>, LtiError> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return Ok(Vec::new());
    }
    let mut sv: Vec<f64> = m.clone().try_svd(false, false, f64::EPSILON, super::super::structure::SVD_MAX_ITERATIONS)
        .ok_or(LtiError::NotConverged {
            what: "singular value decomposition of D12/D21",
            iterations: super::super::structure::SVD_MAX_ITERATIONS,
            measure: "iterations",
            residual: f64::NAN,
            tolerance: f64::EPSILON,
        })?
        .singular_values
        .iter()
        .copied()
        .collect();
    sv.sort_by(|a, b| b.total_cmp(a));
    Ok(sv)
}

fn full_rank(sv: &[f64], needed: usize) -> bool {
    sv.len() >= needed && sv.first().is_some_and(|&smax| smax > 0.0 && sv[needed - 1] > RANK_TOLERANCE * smax)
}

/// (A2): the rank of D₁₂ and D₂₁.
pub(crate) fn check_feedthrough_ranks(p: &Plant) -> Result<(), LtiError> {
    let sv = singular_values(&p.d12)?;
    if p.p1() < p.m2() || !full_rank(&sv, p.m2()) {
        return Err(LtiError::HinfAssumption(HinfAssumption::D12FullColumnRank { rows: p.p1(), cols: p.m2(), singular_values: sv }));
    }
    let sv = singular_values(&p.d21)?;
    if p.m1() < p.p2() || !full_rank(&sv, p.p2()) {
        return Err(LtiError::HinfAssumption(HinfAssumption::D21FullRowRank { rows: p.p2(), cols: p.m1(), singular_values: sv }));
    }
    Ok(())
}

/// (A1): stabilisability of (A, B₂) and detectability of (C₂, A) by the PBH test.
pub(crate) fn check_stabilisable_detectable(p: &Plant) -> Result<(), LtiError> {
    let modes = pbh_modes(&p.a, &p.b2, false)?;
    if !modes.is_empty() {
        return Err(LtiError::HinfAssumption(HinfAssumption::Stabilisable { modes }));
    }
    let modes = pbh_modes(&p.a.transpose(), &p.c2.transpose(), false)?;
    if !modes.is_empty() {
        return Err(LtiError::HinfAssumption(HinfAssumption::Detectable { modes }));
    }
    Ok(())
}

/// Modes of `m` that are unobservable through `c` (all eigenvalues if c has no rows) and lie
/// on the imaginary axis.
fn unobservable_on_axis(m: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, LtiError> {
    let scale = m.norm();
    let on_axis = |z: &Complex<f64>| z.re.abs() <= AXIS_TOLERANCE * (scale + z.norm());
    let candidates: Vec<Complex<f64>> = eigenvalues(m)?.into_iter().filter(on_axis).collect();
    if candidates.is_empty() || c.nrows() == 0 {
        return Ok(candidates);
    }
    // the PBH rank test only when some mode is on the axis
    Ok(pbh_modes(&m.transpose(), &c.transpose(), true)?.into_iter().filter(on_axis).collect())
}

/// (A3), (A4) on the normalised plant (module text).
pub(crate) fn check_axis_zeros(nz: &Plant) -> Result<(), LtiError> {
    let (p1, m1, m2, p2) = (nz.p1(), nz.m1(), nz.m2(), nz.p2());
    let c11 = nz.c1.view((0, 0), (p1 - m2, nz.n())).into_owned();
    let c12 = nz.c1.view((p1 - m2, 0), (m2, nz.n())).into_owned();
    let zeros = unobservable_on_axis(&(&nz.a - &nz.b2 * &c12), &c11)?;
    if !zeros.is_empty() {
        return Err(LtiError::HinfAssumption(HinfAssumption::ControlZeroOnAxis { zeros }));
    }
    let b11 = nz.b1.view((0, 0), (nz.n(), m1 - p2)).into_owned();
    let b12 = nz.b1.view((0, m1 - p2), (nz.n(), p2)).into_owned();
    let zeros = unobservable_on_axis(&(&nz.a - &b12 * &nz.c2).transpose(), &b11.transpose())?;
    if !zeros.is_empty() {
        return Err(LtiError::HinfAssumption(HinfAssumption::MeasurementZeroOnAxis { zeros }));
    }
    Ok(())
}
