//! The Glover–Doyle conditions and central controller at a fixed γ, for general D₁₁.
//!
//! For the normalised plant (D₁₂ = [0; I], D₂₁ = [0 I], D₂₂ taken as 0), Zhou–Doyle–Glover
//! Theorem 17.13 (Glover & Doyle 1988): with D₁• = [D₁₁ D₁₂], D•₁ = [D₁₁; D₂₁],
//!
//!   R = D₁•ᵀD₁• − diag(γ²I_{m₁}, 0),   R̃ = D•₁D•₁ᵀ − diag(γ²I_{p₁}, 0),
//!
//!   X∞ = Ric[A − BR⁻¹D₁•ᵀC₁, −BR⁻¹Bᵀ; −C₁ᵀ(I − D₁•R⁻¹D₁•ᵀ)C₁, −(A − BR⁻¹D₁•ᵀC₁)ᵀ],
//!   Y∞ = Ric[(A − B₁D•₁ᵀR̃⁻¹C)ᵀ, −CᵀR̃⁻¹C; −B₁(I − D•₁ᵀR̃⁻¹D•₁)B₁ᵀ, −(A − B₁D•₁ᵀR̃⁻¹C)],
//!
//! a controller with ‖T_zw‖∞ < γ exists iff γ > max(σ̄[D₁₁₁₁ D₁₁₁₂], σ̄[D₁₁₁₁ᵀ D₁₁₂₁ᵀ]),
//! X∞ ≥ 0 and Y∞ ≥ 0 exist (stabilising) and ρ(X∞Y∞) < γ². With
//! F = −R⁻¹(D₁•ᵀC₁ + BᵀX∞) = [F₁₁; F₁₂; F₂], L = −(B₁D•₁ᵀ + Y∞Cᵀ)R̃⁻¹ = [L₁₁ L₁₂ L₂],
//! Z∞ = (I − γ⁻²Y∞X∞)⁻¹ and
//!
//!   D̂₁₁ = −D₁₁₂₁D₁₁₁₁ᵀ(γ²I − D₁₁₁₁D₁₁₁₁ᵀ)⁻¹D₁₁₁₂ − D₁₁₂₂,
//!
//! the central controller (Q = 0 in the parametrisation of all controllers) is
//!
//!   B̂₁ = −Z∞L₂ + Z∞(B₂ + L₁₂)D̂₁₁,   Ĉ₁ = F₂ − D̂₁₁(C₂ + F₁₂),
//!   Â = A + BF − B̂₁(C₂ + F₁₂),   K = (Â, B̂₁, Ĉ₁, D̂₁₁)
//!
//! (the theorem's B̂₁D̂₂₁⁻¹Ĉ₂ and D̂₁₁D̂₂₁⁻¹Ĉ₂ with Ĉ₂ = −D̂₂₁(C₂ + F₁₂) simplify so that D̂₁₂,
//! D̂₂₁ are not needed). The partitions: D₁₁ rows (p₁ − m₂, m₂), columns (m₁ − p₂, p₂).

use nalgebra::DMatrix;

use super::normalise::Plant;
use super::riccati::{stabilising_solution, RiccatiFailure};

/// X∞, Y∞ ≥ 0 are accepted down to a smallest eigenvalue of −this·max(1, ‖·‖₂).
const SEMIDEFINITE_TOLERANCE: f64 = 1e-9;

/// Why γ is not achievable.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Infeasible {
    /// γ is not above the feedthrough bound of D₁₁.
    Feedthrough { bound: f64 },
    /// No stabilising X∞.
    X(RiccatiFailure),
    /// X∞ is not positive semidefinite (smallest eigenvalue).
    XIndefinite(f64),
    /// No stabilising Y∞.
    Y(RiccatiFailure),
    /// Y∞ is not positive semidefinite.
    YIndefinite(f64),
    /// ρ(X∞Y∞) ≥ γ².
    Coupling { rho: f64 },
}

impl std::fmt::Display for Infeasible {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Infeasible::Feedthrough { bound } => write!(f, "γ is not above the feedthrough bound {bound:.6e} of D11"),
            Infeasible::X(e) => write!(f, "the X∞ Riccati equation has no stabilising solution ({e})"),
            Infeasible::XIndefinite(l) => write!(f, "X∞ is not positive semidefinite (smallest eigenvalue {l:.3e})"),
            Infeasible::Y(e) => write!(f, "the Y∞ Riccati equation has no stabilising solution ({e})"),
            Infeasible::YIndefinite(l) => write!(f, "Y∞ is not positive semidefinite (smallest eigenvalue {l:.3e})"),
            Infeasible::Coupling { rho } => write!(f, "ρ(X∞Y∞) = {rho:.6e} is not below γ²"),
        }
    }
}

impl Infeasible {
    /// A short name of the failed condition, for the iteration log.
    pub fn condition(&self) -> &'static str {
        match self {
            Infeasible::Feedthrough { .. } => "feedthrough",
            Infeasible::X(_) => "x_riccati",
            Infeasible::XIndefinite(_) => "x_semidefinite",
            Infeasible::Y(_) => "y_riccati",
            Infeasible::YIndefinite(_) => "y_semidefinite",
            Infeasible::Coupling { .. } => "coupling",
        }
    }
}

/// The Riccati solutions at a feasible γ, and what the controller formulas need.
#[derive(Debug, Clone)]
pub(crate) struct Feasible {
    pub gamma: f64,
    pub x: DMatrix<f64>,
    pub y: DMatrix<f64>,
    /// ρ(X∞Y∞).
    pub rho: f64,
    f: DMatrix<f64>,
    l: DMatrix<f64>,
}

/// The feedthrough lower bound max(σ̄[D₁₁₁₁ D₁₁₁₂], σ̄[D₁₁₁₁ᵀ D₁₁₂₁ᵀ]) of the normalised plant:
/// no controller changes these blocks of D₁₁.
pub(crate) fn feedthrough_bound(p: &Plant) -> f64 {
    let (p1, m1, m2, p2) = (p.p1(), p.m1(), p.m2(), p.p2());
    let rows = p.d11.view((0, 0), (p1 - m2, m1)).into_owned();
    let cols = p.d11.view((0, 0), (p1, m1 - p2)).into_owned();
    spectral_norm(&rows).max(spectral_norm(&cols))
}

fn spectral_norm(m: &DMatrix<f64>) -> f64 {
    if m.nrows() == 0 || m.ncols() == 0 {
        return 0.0;
    }
    m.singular_values().max()
}

/// The Cholesky factor of X + τI with τ = [`SEMIDEFINITE_TOLERANCE`]·max(1, ‖X‖_F), or the
/// smallest eigenvalue of X if that fails (X is then not positive semidefinite).
fn semidefinite_factor(x: &DMatrix<f64>) -> Result<DMatrix<f64>, f64> {
    let tau = SEMIDEFINITE_TOLERANCE * x.norm().max(1.0);
    let mut shifted = x.clone();
    for i in 0..x.nrows() {
        shifted[(i, i)] += tau;
    }
    match shifted.cholesky() {
        Some(ch) => Ok(ch.unpack()),
        None => Err(x.clone().symmetric_eigenvalues().min()),
    }
}

/// Spectral radius of XY for X, Y ≥ 0: the largest eigenvalue of the symmetric LᵀXL with
/// LLᵀ = Y + τI (the Cholesky factor of the semidefiniteness test; the shift τ ≤ 1e-9‖Y‖
/// raises ρ by at most that relative amount: the test errs on the safe side).
fn coupling_radius(x: &DMatrix<f64>, ly: &DMatrix<f64>) -> f64 {
    let m = ly.transpose() * x * ly;
    let m = (&m + m.transpose()) * 0.5;
    m.symmetric_eigenvalues().max().max(0.0)
}

/// The stacked matrices B = [B₁ B₂], C = [C₁; C₂], D₁• = [D₁₁ D₁₂], D•₁ = [D₁₁; D₂₁].
struct Stacked {
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d1: DMatrix<f64>,
    d_1: DMatrix<f64>,
}

fn stack(p: &Plant) -> Stacked {
    let (n, m1, m2, p1, p2) = (p.n(), p.m1(), p.m2(), p.p1(), p.p2());
    let (m, pp) = (m1 + m2, p1 + p2);
    let mut b = DMatrix::<f64>::zeros(n, m);
    b.view_mut((0, 0), (n, m1)).copy_from(&p.b1);
    b.view_mut((0, m1), (n, m2)).copy_from(&p.b2);
    let mut c = DMatrix::<f64>::zeros(pp, n);
    c.view_mut((0, 0), (p1, n)).copy_from(&p.c1);
    c.view_mut((p1, 0), (p2, n)).copy_from(&p.c2);
    let mut d1 = DMatrix::<f64>::zeros(p1, m);
    d1.view_mut((0, 0), (p1, m1)).copy_from(&p.d11);
    d1.view_mut((0, m1), (p1, m2)).copy_from(&p.d12);
    let mut d_1 = DMatrix::<f64>::zeros(pp, m1);
    d_1.view_mut((0, 0), (p1, m1)).copy_from(&p.d11);
    d_1.view_mut((p1, 0), (p2, m1)).copy_from(&p.d21);
    Stacked { b, c, d1, d_1 }
}

/// X∞ and F = −R⁻¹(D₁•ᵀC₁ + BᵀX∞).
fn x_part(p: &Plant, st: &Stacked, g2: f64, bound: f64, verify: bool) -> Result<(DMatrix<f64>, DMatrix<f64>), Infeasible> {
    let (m1, p1) = (p.m1(), p.p1());
    let mut r = st.d1.transpose() * &st.d1;
    for i in 0..m1 {
        r[(i, i)] -= g2;
    }
    let r_lu = r.lu();
    let solve_r = |rhs: &DMatrix<f64>| r_lu.solve(rhs).filter(|s| s.iter().all(|v| v.is_finite())).ok_or(Infeasible::Feedthrough { bound });
    let rinv_d1t_c1 = solve_r(&(st.d1.transpose() * &p.c1))?; // R⁻¹D1•ᵀC1
    let rinv_bt = solve_r(&st.b.transpose())?; // R⁻¹Bᵀ
    let rinv_d1t = solve_r(&st.d1.transpose())?;
    let ax = &p.a - &st.b * &rinv_d1t_c1;
    let gx = sym(&(&st.b * &rinv_bt));
    let mut mid = -(&st.d1 * &rinv_d1t);
    for i in 0..p1 {
        mid[(i, i)] += 1.0;
    }
    let qx = sym(&(p.c1.transpose() * mid * &p.c1));
    let x = stabilising_solution(&ax, &gx, &qx, verify).map_err(Infeasible::X)?;
    semidefinite_factor(&x).map_err(Infeasible::XIndefinite)?;
    let f = -(rinv_d1t_c1 + &rinv_bt * &x);
    Ok((x, f))
}

/// Y∞ and L = −(B₁D•₁ᵀ + Y∞Cᵀ)R̃⁻¹ (the dual equation: A_y = (A − B₁D•₁ᵀR̃⁻¹C)ᵀ,
/// G_y = CᵀR̃⁻¹C, Q_y = B₁(I − D•₁ᵀR̃⁻¹D•₁)B₁ᵀ).
fn y_part(p: &Plant, st: &Stacked, g2: f64, bound: f64, verify: bool) -> Result<(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>), Infeasible> {
    let (m1, p1) = (p.m1(), p.p1());
    let mut rt = &st.d_1 * st.d_1.transpose();
    for i in 0..p1 {
        rt[(i, i)] -= g2;
    }
    let rt_lu = rt.lu();
    let solve_rt = |rhs: &DMatrix<f64>| rt_lu.solve(rhs).filter(|s| s.iter().all(|v| v.is_finite())).ok_or(Infeasible::Feedthrough { bound });
    let rtinv_c = solve_rt(&st.c)?; // R̃⁻¹C
    let rtinv_d1 = solve_rt(&st.d_1)?; // R̃⁻¹D•1
    let ay = (&p.a - &p.b1 * st.d_1.transpose() * &rtinv_c).transpose();
    let gy = sym(&(st.c.transpose() * &rtinv_c));
    let mut mid = -(st.d_1.transpose() * &rtinv_d1);
    for i in 0..m1 {
        mid[(i, i)] += 1.0;
    }
    let qy = sym(&(&p.b1 * mid * p.b1.transpose()));
    let y = stabilising_solution(&ay, &gy, &qy, verify).map_err(Infeasible::Y)?;
    let ly = semidefinite_factor(&y).map_err(Infeasible::YIndefinite)?;
    // L = −(R̃⁻¹(D•1B1ᵀ + CY))ᵀ (R̃ symmetric)
    let l = -(rtinv_d1 * p.b1.transpose() + rtinv_c * &y).transpose();
    Ok((y, l, ly))
}

/// Tests γ (module text). `bound` is [`feedthrough_bound`]. `y_first`: solve the Y∞
/// equation first (when it is the one that failed last, an infeasible γ costs one Riccati
/// solve instead of two). `verify`: Newton-refine the Riccati solutions and check
/// stability by eigenvalues (for the γ of the controller).
pub(crate) fn test_gamma(p: &Plant, gamma: f64, bound: f64, y_first: bool, verify: bool) -> Result<Feasible, Infeasible> {
    if !(gamma > bound * (1.0 + 1e-12)) || !gamma.is_finite() {
        return Err(Infeasible::Feedthrough { bound });
    }
    let g2 = gamma * gamma;
    let st = stack(p);
    let ((x, f), (y, l, ly)) = if y_first {
        let yl = y_part(p, &st, g2, bound, verify)?;
        (x_part(p, &st, g2, bound, verify)?, yl)
    } else {
        let xf = x_part(p, &st, g2, bound, verify)?;
        (xf, y_part(p, &st, g2, bound, verify)?)
    };
    let rho = coupling_radius(&x, &ly);
    if !(rho < g2) {
        return Err(Infeasible::Coupling { rho });
    }
    Ok(Feasible { gamma, x, y, rho, f, l })
}

fn sym(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

/// The central controller (Â, B̂₁, Ĉ₁, D̂₁₁) at a feasible γ (module text), or `None` if
/// I − γ⁻²Y∞X∞ or γ²I − D₁₁₁₁D₁₁₁₁ᵀ is numerically singular.
pub(crate) fn central_controller(p: &Plant, s: &Feasible) -> Option<[DMatrix<f64>; 4]> {
    let (n, m1, m2, p1, p2) = (p.n(), p.m1(), p.m2(), p.p1(), p.p2());
    let g2 = s.gamma * s.gamma;
    let (q1, r1) = (p1 - m2, m1 - p2); // sizes of D1111
    let d1111 = p.d11.view((0, 0), (q1, r1)).into_owned();
    let d1112 = p.d11.view((0, r1), (q1, p2)).into_owned();
    let d1121 = p.d11.view((q1, 0), (m2, r1)).into_owned();
    let d1122 = p.d11.view((q1, r1), (m2, p2)).into_owned();
    let d11_hat = if q1 > 0 && r1 > 0 {
        let mut gmat = -(&d1111 * d1111.transpose());
        for i in 0..q1 {
            gmat[(i, i)] += g2;
        }
        let sol = gmat.lu().solve(&d1112)?; // (γ²I − D1111D1111ᵀ)⁻¹D1112
        -(&d1121 * d1111.transpose() * sol) - &d1122
    } else {
        -d1122
    };
    let mut zinv = -(&s.y * &s.x) / g2;
    for i in 0..n {
        zinv[(i, i)] += 1.0;
    }
    let zlu = zinv.lu();
    let f12 = s.f.view((r1, 0), (p2, n)).into_owned(); // rows m1−p2.. m1 of F (F1 = [F11; F12])
    let f2 = s.f.view((m1, 0), (m2, n)).into_owned();
    let l12 = s.l.view((0, q1), (n, m2)).into_owned(); // columns p1−m2.. p1 of L (L1 = [L11 L12])
    let l2 = s.l.view((0, p1), (n, p2)).into_owned();
    let b1_hat = zlu.solve(&(-&l2 + (&p.b2 + &l12) * &d11_hat))?;
    let c2f = &p.c2 + &f12;
    let c1_hat = &f2 - &d11_hat * &c2f;
    let mut b = DMatrix::<f64>::zeros(n, m1 + m2);
    b.view_mut((0, 0), (n, m1)).copy_from(&p.b1);
    b.view_mut((0, m1), (n, m2)).copy_from(&p.b2);
    let a_hat = &p.a + &b * &s.f - &b1_hat * &c2f;
    let all_finite = [&a_hat, &b1_hat, &c1_hat, &d11_hat].iter().all(|m| m.iter().all(|v| v.is_finite()));
    all_finite.then_some([a_hat, b1_hat, c1_hat, d11_hat])
}
