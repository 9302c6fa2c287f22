//! Interconnections of state-space systems: series, parallel, block-diagonal append, feedback
//! and the lower linear-fractional transformation (the closed loop of H∞ synthesis).
//!
//! State order: the first system's states, then the second's (python-control's convention).
//! The algebraic loops of [`feedback`] and [`lft`] are solved through the loop matrix
//! (I − s·D_g·D_k, resp. I − D₂₂·D_k); a loop whose matrix is singular to working precision
//! (σ_min/σ_max ≤ [`WELL_POSED_TOLERANCE`]) is reported as [`LtiError::IllPosed`].

use nalgebra::DMatrix;

use super::{LtiError, StateSpace};

/// The reciprocal condition number (σ_min/σ_max) below which a loop matrix I ± D₁D₂ counts as
/// singular: the algebraic loop has no (well-defined) solution.
pub const WELL_POSED_TOLERANCE: f64 = 1e-12;

/// The sign of the feedback: u = r − y_k (negative, the default of control texts) or r + y_k.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FeedbackSign {
    #[default]
    Negative,
    Positive,
}

impl FeedbackSign {
    fn value(self) -> f64 {
        match self {
            FeedbackSign::Negative => -1.0,
            FeedbackSign::Positive => 1.0,
        }
    }
}

fn incompatible(operation: &'static str, detail: String) -> LtiError {
    LtiError::IncompatibleSystems { operation, detail }
}

/// Block-diagonal A of two systems.
fn diag(a1: &DMatrix<f64>, a2: &DMatrix<f64>) -> DMatrix<f64> {
    let (r1, c1, r2, c2) = (a1.nrows(), a1.ncols(), a2.nrows(), a2.ncols());
    let mut a = DMatrix::zeros(r1 + r2, c1 + c2);
    a.view_mut((0, 0), (r1, c1)).copy_from(a1);
    a.view_mut((r1, c1), (r2, c2)).copy_from(a2);
    a
}

/// `[top; bottom]`.
fn stack(top: &DMatrix<f64>, bottom: &DMatrix<f64>) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(top.nrows() + bottom.nrows(), top.ncols());
    m.view_mut((0, 0), top.shape()).copy_from(top);
    m.view_mut((top.nrows(), 0), bottom.shape()).copy_from(bottom);
    m
}

/// `[left right]`.
fn side(left: &DMatrix<f64>, right: &DMatrix<f64>) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(left.nrows(), left.ncols() + right.ncols());
    m.view_mut((0, 0), left.shape()).copy_from(left);
    m.view_mut((0, left.ncols()), right.shape()).copy_from(right);
    m
}

/// The series connection u → g1 → g2 (transfer matrix G₂G₁): g1's outputs feed g2's inputs.
///
/// x = [x₁; x₂], A = [A₁ 0; B₂C₁ A₂], B = [B₁; B₂D₁], C = [D₂C₁ C₂], D = D₂D₁.
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::{interconnect::series, StateSpace};
/// let g1 = StateSpace::new(dmatrix![-1.0], dmatrix![1.0], dmatrix![1.0], dmatrix![0.0]).unwrap(); // 1/(s+1)
/// let g2 = StateSpace::new(dmatrix![-2.0], dmatrix![1.0], dmatrix![2.0], dmatrix![0.0]).unwrap(); // 2/(s+2)
/// let g = series(&g1, &g2).unwrap();
/// assert!((g.dc_gain().unwrap()[(0, 0)] - 1.0).abs() < 1e-15);
/// ```
pub fn series(g1: &StateSpace, g2: &StateSpace) -> Result<StateSpace, LtiError> {
    if g1.outputs() != g2.inputs() {
        return Err(incompatible(
            "series",
            format!("the first system has {} outputs but the second has {} inputs; they must be equal", g1.outputs(), g2.inputs()),
        ));
    }
    let (n1, n2) = (g1.states(), g2.states());
    let mut a = diag(g1.a(), g2.a());
    a.view_mut((n1, 0), (n2, n1)).copy_from(&(g2.b() * g1.c()));
    let b = stack(g1.b(), &(g2.b() * g1.d()));
    let c = side(&(g2.d() * g1.c()), g2.c());
    let d = g2.d() * g1.d();
    StateSpace::new(a, b, c, d)
}

/// The parallel connection G₁ + G₂ (same input to both, outputs added).
///
/// A = diag(A₁, A₂), B = [B₁; B₂], C = [C₁ C₂], D = D₁ + D₂.
pub fn parallel(g1: &StateSpace, g2: &StateSpace) -> Result<StateSpace, LtiError> {
    if g1.inputs() != g2.inputs() || g1.outputs() != g2.outputs() {
        return Err(incompatible(
            "parallel",
            format!(
                "the systems are {}×{} and {}×{} (outputs × inputs); they must be the same size",
                g1.outputs(),
                g1.inputs(),
                g2.outputs(),
                g2.inputs()
            ),
        ));
    }
    StateSpace::new(diag(g1.a(), g2.a()), stack(g1.b(), g2.b()), side(g1.c(), g2.c()), g1.d() + g2.d())
}

/// The block-diagonal system diag(G₁, G₂): inputs [u₁; u₂], outputs [y₁; y₂], no coupling.
pub fn append(g1: &StateSpace, g2: &StateSpace) -> Result<StateSpace, LtiError> {
    StateSpace::new(diag(g1.a(), g2.a()), diag(g1.b(), g2.b()), diag(g1.c(), g2.c()), diag(g1.d(), g2.d()))
}

/// The inverse of a loop matrix, or [`LtiError::IllPosed`] when it is singular to working
/// precision.
fn loop_inverse(m: DMatrix<f64>, operation: &'static str, matrix: &'static str) -> Result<DMatrix<f64>, LtiError> {
    let k = m.nrows();
    if k == 0 {
        return Ok(m);
    }
    let sv = m.clone().singular_values();
    let (smax, smin) = (sv.max(), sv.min());
    let rcond = if smax > 0.0 { smin / smax } else { 0.0 };
    if !(rcond > WELL_POSED_TOLERANCE) {
        return Err(LtiError::IllPosed { operation, matrix, rcond, tolerance: WELL_POSED_TOLERANCE });
    }
    m.lu().try_inverse().ok_or(LtiError::IllPosed { operation, matrix, rcond, tolerance: WELL_POSED_TOLERANCE })
}

/// The feedback loop of `g` with `k` in its return path: u_g = r + s·y_k, y_k = K y_g, output
/// y = y_g; s = −1 for [`FeedbackSign::Negative`]. Transfer matrix (I − s·G K)⁻¹ G.
///
/// With E = (I − s·D_g D_k)⁻¹ (well-posedness: I − s·D_g D_k invertible, else
/// [`LtiError::IllPosed`]): y = E(C_g x_g + s·D_g C_k x_k + D_g r), u_g = r + s(C_k x_k + D_k y).
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::{interconnect::{feedback, FeedbackSign}, StateSpace};
/// // 1/s with unit negative feedback: 1/(s+1)
/// let g = StateSpace::new(dmatrix![0.0], dmatrix![1.0], dmatrix![1.0], dmatrix![0.0]).unwrap();
/// let k = StateSpace::gain(dmatrix![1.0]).unwrap();
/// let t = feedback(&g, &k, FeedbackSign::Negative).unwrap();
/// assert_eq!(t.a()[(0, 0)], -1.0);
/// ```
pub fn feedback(g: &StateSpace, k: &StateSpace, sign: FeedbackSign) -> Result<StateSpace, LtiError> {
    let (m, p) = (g.inputs(), g.outputs());
    if k.inputs() != p || k.outputs() != m {
        return Err(incompatible(
            "feedback",
            format!(
                "the system has {m} inputs and {p} outputs, so the feedback system must have {p} inputs and {m} outputs, but it has {} inputs and {} outputs",
                k.inputs(),
                k.outputs()
            ),
        ));
    }
    let s = sign.value();
    let (ng, nk) = (g.states(), k.states());
    let matrix = match sign {
        FeedbackSign::Negative => "I + D_g D_k",
        FeedbackSign::Positive => "I − D_g D_k",
    };
    let e = loop_inverse(DMatrix::identity(p, p) - g.d() * k.d() * s, "feedback", matrix)?;
    // y = Y·[x_g; x_k; r]
    let ed = &e * g.d();
    let y_x = side(&(&e * g.c()), &(&ed * k.c() * s));
    let y_r = ed.clone();
    // u_g = U·[x_g; x_k; r] = s·D_k·Y + [0 s·C_k I]
    let mut u_x = k.d() * &y_x * s;
    {
        let mut v = u_x.view_mut((0, ng), (m, nk));
        v += k.c() * s;
    }
    let u_r = k.d() * &y_r * s + DMatrix::identity(m, m);
    // ẋ_g = A_g x_g + B_g u_g, ẋ_k = A_k x_k + B_k y
    let mut a = diag(g.a(), k.a());
    a += stack(&(g.b() * &u_x), &(k.b() * &y_x));
    let b = stack(&(g.b() * &u_r), &(k.b() * &y_r));
    StateSpace::new(a, b, y_x, y_r)
}

/// The lower linear-fractional transformation F_l(P, K): P's last `n_meas` outputs (y) feed K,
/// and K's outputs are P's last `n_con` inputs (u); the result maps P's other inputs (w) to its
/// other outputs (z). Transfer matrix P₁₁ + P₁₂K(I − P₂₂K)⁻¹P₂₁; the closed loop of H∞
/// synthesis (python-control's `lft` convention for the partition).
///
/// Well-posedness: I − D_k D₂₂ invertible, else [`LtiError::IllPosed`]. With
/// R = (I − D_k D₂₂)⁻¹: u = R(D_k C₂ x + C_k x_k + D_k D₂₁ w), y = C₂x + D₂₁w + D₂₂u.
pub fn lft(p: &StateSpace, k: &StateSpace, n_meas: usize, n_con: usize) -> Result<StateSpace, LtiError> {
    if n_meas > p.outputs() || n_con > p.inputs() {
        return Err(incompatible(
            "lft",
            format!(
                "the plant has {} outputs and {} inputs, so it cannot have {n_meas} measurements and {n_con} controls",
                p.outputs(),
                p.inputs()
            ),
        ));
    }
    if k.inputs() != n_meas || k.outputs() != n_con {
        return Err(incompatible(
            "lft",
            format!(
                "with {n_meas} measurements and {n_con} controls the controller must have {n_meas} inputs and {n_con} outputs, but it has {} inputs and {} outputs",
                k.inputs(),
                k.outputs()
            ),
        ));
    }
    let (n, nk) = (p.states(), k.states());
    let (m1, p1) = (p.inputs() - n_con, p.outputs() - n_meas);
    let (m2, p2) = (n_con, n_meas);
    let b1 = p.b().columns(0, m1).clone_owned();
    let b2 = p.b().columns(m1, m2).clone_owned();
    let c1 = p.c().rows(0, p1).clone_owned();
    let c2 = p.c().rows(p1, p2).clone_owned();
    let d11 = p.d().view((0, 0), (p1, m1)).clone_owned();
    let d12 = p.d().view((0, m1), (p1, m2)).clone_owned();
    let d21 = p.d().view((p1, 0), (p2, m1)).clone_owned();
    let d22 = p.d().view((p1, m1), (p2, m2)).clone_owned();
    let r = loop_inverse(DMatrix::identity(m2, m2) - k.d() * &d22, "lft", "I − D_k D₂₂")?;
    // u = U·[x; x_k; w]
    let u_x = side(&(&r * k.d() * &c2), &(&r * k.c()));
    let u_w = &r * k.d() * &d21;
    // y = [C₂ 0]·[x; x_k] + D₂₁ w + D₂₂ u
    let y_x = side(&c2, &DMatrix::zeros(p2, nk)) + &d22 * &u_x;
    let y_w = &d21 + &d22 * &u_w;
    let mut a = diag(p.a(), k.a());
    {
        let mut top = a.view_mut((0, 0), (n, n + nk));
        top += &b2 * &u_x;
    }
    {
        let mut bottom = a.view_mut((n, 0), (nk, n + nk));
        bottom += k.b() * &y_x;
    }
    let b = stack(&(&b1 + &b2 * &u_w), &(k.b() * &y_w));
    let c = side(&c1, &DMatrix::zeros(p1, nk)) + &d12 * &u_x;
    let d = &d11 + &d12 * &u_w;
    StateSpace::new(a, b, c, d)
}

#[cfg(test)]
mod tests {
    use super::super::test_systems::Rng;
    use super::*;
    use nalgebra::Complex;

    type CMat = DMatrix<Complex<f64>>;

    fn random(rng: &mut Rng, n: usize, p: usize, m: usize) -> StateSpace {
        StateSpace::new(rng.stable_matrix(n), rng.matrix(n, m), rng.matrix(p, n), rng.matrix(p, m) * 0.5).unwrap()
    }

    fn close(x: &CMat, y: &CMat) -> bool {
        (x - y).norm() <= 1e-10 * (1.0 + y.norm())
    }

    const OMEGAS: [f64; 6] = [0.0, 0.1, 0.7, 1.3, 4.0, 25.0];

    #[test]
    fn series_parallel_append_match_the_frequency_response_algebra() {
        let mut rng = Rng::new(131);
        for &(n1, n2, m, q, p) in &[(1, 1, 1, 1, 1), (3, 2, 2, 3, 1), (4, 5, 1, 2, 3), (6, 0, 2, 2, 2)] {
            let g1 = random(&mut rng, n1, q, m);
            let g2 = if n2 == 0 { StateSpace::gain(rng.matrix(p, q)).unwrap() } else { random(&mut rng, n2, p, q) };
            let s = series(&g1, &g2).unwrap();
            assert_eq!(s.states(), n1 + n2);
            let h1 = random(&mut rng, n2.max(1), q, m);
            let par = parallel(&g1, &h1).unwrap();
            let app = append(&g1, &g2).unwrap();
            for &w in &OMEGAS {
                let (f1, f2, fh) = (g1.frequency_response(w), g2.frequency_response(w), h1.frequency_response(w));
                assert!(close(&s.frequency_response(w), &(&f2 * &f1)), "series at ω = {w}");
                assert!(close(&par.frequency_response(w), &(&f1 + &fh)), "parallel at ω = {w}");
                let fa = app.frequency_response(w);
                assert!(close(&fa.view((0, 0), (q, m)).clone_owned(), &f1));
                assert!(close(&fa.view((q, m), (p, q)).clone_owned(), &f2));
                assert!(fa.view((0, m), (q, q)).norm() == 0.0 && fa.view((q, 0), (p, m)).norm() == 0.0);
            }
        }
    }

    #[test]
    fn feedback_matches_the_frequency_response_algebra() {
        let mut rng = Rng::new(132);
        for &(ng, nk, m, p) in &[(1, 1, 1, 1), (3, 2, 2, 3), (5, 4, 3, 2), (4, 0, 2, 2)] {
            let g = random(&mut rng, ng, p, m);
            let k = if nk == 0 { StateSpace::gain(rng.matrix(m, p) * 0.3).unwrap() } else { random(&mut rng, nk, m, p) };
            for sign in [FeedbackSign::Negative, FeedbackSign::Positive] {
                let t = feedback(&g, &k, sign).unwrap();
                assert_eq!((t.states(), t.inputs(), t.outputs()), (ng + nk, m, p));
                let s = sign.value();
                for &w in &OMEGAS {
                    let (fg, fk) = (g.frequency_response(w), k.frequency_response(w));
                    let loop_m = CMat::identity(p, p) - &fg * &fk * Complex::new(s, 0.0);
                    let expect = loop_m.lu().solve(&fg).unwrap();
                    assert!(close(&t.frequency_response(w), &expect), "feedback {sign:?} at ω = {w}");
                }
            }
        }
    }

    #[test]
    fn lft_matches_the_frequency_response_algebra() {
        let mut rng = Rng::new(133);
        for &(n, nk, m1, m2, p1, p2) in &[(2, 1, 1, 1, 1, 1), (4, 3, 2, 1, 2, 2), (6, 5, 1, 2, 3, 1), (3, 0, 2, 2, 1, 2)] {
            let plant = random(&mut rng, n, p1 + p2, m1 + m2);
            let k = if nk == 0 { StateSpace::gain(rng.matrix(m2, p2) * 0.3).unwrap() } else { random(&mut rng, nk, m2, p2) };
            let t = lft(&plant, &k, p2, m2).unwrap();
            assert_eq!((t.states(), t.inputs(), t.outputs()), (n + nk, m1, p1));
            for &w in &OMEGAS {
                let f = plant.frequency_response(w);
                let fk = k.frequency_response(w);
                let p11 = f.view((0, 0), (p1, m1)).clone_owned();
                let p12 = f.view((0, m1), (p1, m2)).clone_owned();
                let p21 = f.view((p1, 0), (p2, m1)).clone_owned();
                let p22 = f.view((p1, m1), (p2, m2)).clone_owned();
                let inner = (CMat::identity(p2, p2) - &p22 * &fk).lu().solve(&p21).unwrap();
                let expect = p11 + p12 * fk * inner;
                assert!(close(&t.frequency_response(w), &expect), "lft at ω = {w}");
            }
        }
    }

    #[test]
    fn mismatched_sizes_and_ill_posed_loops_are_named() {
        let g = StateSpace::new(DMatrix::from_element(1, 1, -1.0), DMatrix::from_element(1, 2, 1.0), DMatrix::from_element(1, 1, 1.0), DMatrix::zeros(1, 2))
            .unwrap();
        let e = series(&g, &g).unwrap_err();
        assert_eq!(e.to_string(), "series: the first system has 1 outputs but the second has 2 inputs; they must be equal");
        assert!(e.is_input_error());
        assert!(matches!(parallel(&g, &StateSpace::gain(DMatrix::zeros(1, 1)).unwrap()), Err(LtiError::IncompatibleSystems { operation: "parallel", .. })));
        // unit feedthrough with unit positive feedback: I − D_g D_k = 0
        let one = StateSpace::gain(DMatrix::from_element(1, 1, 1.0)).unwrap();
        let e = feedback(&one, &one, FeedbackSign::Positive).unwrap_err();
        assert!(matches!(e, LtiError::IllPosed { matrix: "I − D_g D_k", .. }), "{e}");
        assert!(feedback(&one, &one, FeedbackSign::Negative).is_ok());
        let e = lft(&g, &one, 2, 1).unwrap_err();
        assert!(e.to_string().starts_with("lft: the plant has 1 outputs and 2 inputs"), "{e}");
        let e = lft(&g, &StateSpace::gain(DMatrix::zeros(2, 1)).unwrap(), 1, 1).unwrap_err();
        assert!(e.to_string().contains("the controller must have 1 inputs and 1 outputs"), "{e}");
    }
}
