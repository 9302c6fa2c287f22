//! The H∞ and H2 norms of a stable continuous-time system.
//!
//! **H∞** (‖G‖∞ = sup_ω σ̄(G(jω))): the level-set (Hamiltonian) iteration of Boyd–Balakrishnan
//! with the midpoint rule of Bruinsma–Steinbuch (1990). For a level γ > σ̄(D), with
//! R = DᵀD − γ²I and S = DDᵀ − γ²I, γ is a singular value of G(jω) exactly when jω is an
//! eigenvalue of the Hamiltonian matrix
//!
//! ```text
//!     H(γ) = [ A − B R⁻¹ Dᵀ C        −γ B R⁻¹ Bᵀ        ]
//!            [ γ Cᵀ S⁻¹ C            −Aᵀ + Cᵀ D R⁻¹ Bᵀ  ].
//! ```
//!
//! 1. Lower bound γ_lb = max σ̄(G(jω)) over ω ∈ {∞ (σ̄(D)), 0, |λᵢ|, |Im λᵢ|} (λᵢ the poles).
//! 2. γ = (1 + 2·tol)·γ_lb. The eigenvalues of H(γ) with |Re λ| ≤ [`IMAGINARY_AXIS_TOLERANCE`]·‖H‖_F
//!    count as imaginary; their frequencies ω₁ < … < ω_k (≥ 0) cut the axis into intervals,
//!    and σ̄ is evaluated at every ωᵢ and every midpoint (ωᵢ + ωᵢ₊₁)/2.
//!    The largest value is the new γ_lb (an attained value, so always a lower bound).
//! 3. Stop when no eigenvalue is imaginary, or when the new values do not exceed
//!    (1 + tol)·γ_lb: then σ̄(G(jω)) < γ for all ω (no crossing of the level γ, or only spurious
//!    ones within the tolerance), so γ is an upper bound. The iteration converges
//!    quadratically (Bruinsma–Steinbuch); 3–8 iterations are usual.
//!
//! A spuriously imaginary eigenvalue only adds a frequency at which σ̄ is evaluated; it cannot
//! make the result wrong. A truly imaginary one missed by the tolerance is a near-tangency
//! (two crossings within √ε of each other), where σ̄ exceeds γ by O(ε) at most.
//!
//! **H2** (‖G‖₂² = trace(C W_c Cᵀ), W_c the controllability Gramian): finite only for D = 0.
//!
//! Both need a stable system ([`LtiError::Unstable`] names the pole otherwise: the norm is
//! infinite).

use nalgebra::{Complex, DMatrix};

use super::gramian::{controllability_gramian, require_stable};
use super::lyapunov::eigenvalues;
use super::{LtiError, StateSpace};

/// Default relative gap between the returned lower and upper bounds of the H∞ norm:
/// upper = (1 + 2·tol)·lower.
pub const HINF_TOLERANCE: f64 = 1e-10;

/// An eigenvalue λ of the Hamiltonian H(γ) counts as imaginary when
/// |Re λ| ≤ `IMAGINARY_AXIS_TOLERANCE`·‖H(γ)‖_F.
pub const IMAGINARY_AXIS_TOLERANCE: f64 = 1e-8;

/// Iteration cap of the level-set iteration (it converges quadratically; ~3–8 are taken).
pub const HINF_MAX_ITERATIONS: usize = 60;

/// The H∞ norm of a stable system and where it is attained.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct HinfNorm {
    /// ‖G‖∞, the largest σ̄(G(jω)) found (an attained value; equals `lower`).
    #[cfg_attr(feature = "serde", serde(rename = "hinf_norm"))]
    pub value: f64,
    /// The frequency (rad/s) at which `value` is attained, or `None` when the supremum is
    /// approached as ω → ∞ (it is then σ̄(D)).
    #[cfg_attr(feature = "serde", serde(rename = "peak_frequency_rad_s"))]
    pub peak_frequency: Option<f64>,
    /// A certified lower bound (= `value`).
    #[cfg_attr(feature = "serde", serde(rename = "lower_bound"))]
    pub lower: f64,
    /// An upper bound: no frequency has σ̄(G(jω)) above it (up to the imaginary-axis test).
    #[cfg_attr(feature = "serde", serde(rename = "upper_bound"))]
    pub upper: f64,
    /// Hamiltonian eigenvalue problems solved.
    pub iterations: usize,
}

/// σ̄(G(jω)), the largest singular value of the frequency response.
pub fn max_singular_value(sys: &StateSpace, omega: f64) -> f64 {
    sigma_max(&sys.frequency_response(omega))
}

fn sigma_max(g: &DMatrix<Complex<f64>>) -> f64 {
    if g.is_empty() {
        return 0.0;
    }
    if g.len() == 1 {
        return g[(0, 0)].norm();
    }
    g.clone().singular_values().max()
}

fn sigma_max_real(m: &DMatrix<f64>) -> f64 {
    if m.is_empty() {
        return 0.0;
    }
    m.clone().singular_values().max()
}

/// The H∞ norm with the default tolerance [`HINF_TOLERANCE`]; see the [module documentation](self).
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::{norms::hinf_norm, StateSpace};
/// // 1/(s+2): the peak is the DC gain 1/2
/// let g = StateSpace::new(dmatrix![-2.0], dmatrix![1.0], dmatrix![1.0], dmatrix![0.0]).unwrap();
/// let h = hinf_norm(&g).unwrap();
/// assert!((h.value - 0.5).abs() < 1e-12 && h.peak_frequency == Some(0.0));
/// ```
pub fn hinf_norm(sys: &StateSpace) -> Result<HinfNorm, LtiError> {
    hinf_norm_with_tolerance(sys, HINF_TOLERANCE)
}

/// [`hinf_norm`] with a relative tolerance `tol` (upper = (1 + 2·tol)·lower); `tol` is
/// clamped to [1e-14, 0.1].
pub fn hinf_norm_with_tolerance(sys: &StateSpace, tol: f64) -> Result<HinfNorm, LtiError> {
    let tol = if tol.is_finite() { tol.clamp(1e-14, 0.1) } else { HINF_TOLERANCE };
    require_stable(sys, "the H∞ norm")?;
    let d_norm = sigma_max_real(sys.d());
    let n = sys.states();
    if n == 0 || sys.inputs() == 0 || sys.outputs() == 0 {
        return Ok(HinfNorm { value: d_norm, peak_frequency: None, lower: d_norm, upper: d_norm, iterations: 0 });
    }
    // 1. lower bound from a few frequencies
    let mut best = d_norm;
    let mut peak: Option<f64> = None;
    let consider = |w: f64, best: &mut f64, peak: &mut Option<f64>| {
        let s = max_singular_value(sys, w);
        if s.is_finite() && s > *best {
            *best = s;
            *peak = Some(w);
        }
    };
    consider(0.0, &mut best, &mut peak);
    for z in sys.poles()? {
        if z.im >= 0.0 {
            consider(z.norm(), &mut best, &mut peak);
            if z.im > 0.0 {
                consider(z.im, &mut best, &mut peak);
            }
        }
    }
    if !(best > 0.0) {
        // G ≡ 0 at every frequency tried and D = 0: check the zero system honestly below
        // with γ small but positive
        if sys.b().norm() == 0.0 || sys.c().norm() == 0.0 {
            return Ok(HinfNorm { value: 0.0, peak_frequency: Some(0.0), lower: 0.0, upper: 0.0, iterations: 0 });
        }
        best = f64::MIN_POSITIVE.sqrt();
    }
    // 2.–3. level-set iteration
    let mut iterations = 0;
    loop {
        if iterations >= HINF_MAX_ITERATIONS {
            return Err(LtiError::NotConverged {
                what: "H∞ norm (Hamiltonian level-set iteration)",
                iterations,
                measure: "relative gap",
                residual: 2.0 * tol,
                tolerance: tol,
            });
        }
        iterations += 1;
        let gamma = (1.0 + 2.0 * tol) * best;
        let freqs = imaginary_frequencies(sys, gamma)?;
        if freqs.is_empty() {
            return Ok(HinfNorm { value: best, peak_frequency: peak, lower: best, upper: gamma, iterations });
        }
        let mut candidates = freqs.clone();
        candidates.extend(freqs.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        let before = best;
        for w in candidates {
            consider(w, &mut best, &mut peak);
        }
        if !(best > (1.0 + tol) * before) {
            // only spurious crossings: γ bounds σ̄ from above
            return Ok(HinfNorm { value: best, peak_frequency: peak, lower: best, upper: gamma.max(best), iterations });
        }
    }
}

/// The frequencies ω ≥ 0 (sorted, deduplicated) at which H(γ) has an eigenvalue jω.
fn imaginary_frequencies(sys: &StateSpace, gamma: f64) -> Result<Vec<f64>, LtiError> {
    let (a, b, c, d) = (sys.a(), sys.b(), sys.c(), sys.d());
    let (n, m, p) = (sys.states(), sys.inputs(), sys.outputs());
    let g2 = gamma * gamma;
    let r = d.transpose() * d - DMatrix::identity(m, m) * g2; // negative definite for γ > σ̄(D)
    let s = d * d.transpose() - DMatrix::identity(p, p) * g2;
    let not_invertible = || LtiError::NotConverged {
        what: "H∞ norm (Hamiltonian level-set iteration)",
        iterations: 0,
        measure: "level γ against σ̄(D)",
        residual: gamma,
        tolerance: 0.0,
    };
    let rlu = r.lu();
    let rinv_dt_c = rlu.solve(&(d.transpose() * c)).ok_or_else(not_invertible)?; // R⁻¹DᵀC
    let rinv_bt = rlu.solve(&b.transpose()).ok_or_else(not_invertible)?; // R⁻¹Bᵀ
    let sinv_c = s.lu().solve(c).ok_or_else(not_invertible)?; // S⁻¹C
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    let a11 = a - b * &rinv_dt_c;
    h.view_mut((0, 0), (n, n)).copy_from(&a11);
    h.view_mut((0, n), (n, n)).copy_from(&(b * &rinv_bt * (-gamma)));
    h.view_mut((n, 0), (n, n)).copy_from(&(c.transpose() * &sinv_c * gamma));
    h.view_mut((n, n), (n, n)).copy_from(&(-a11.transpose()));
    let hn = h.norm();
    let ev = eigenvalues(&h)?;
    let tol = IMAGINARY_AXIS_TOLERANCE * hn;
    let mut w: Vec<f64> = ev.iter().filter(|z| z.re.abs() <= tol && z.im >= 0.0).map(|z| z.im).collect();
    // a real eigenvalue pair ±x near 0 is the crossing at ω = 0
    w.sort_by(f64::total_cmp);
    w.dedup_by(|x, y| (*x - *y).abs() <= 1e-14 * y.abs().max(1e-300));
    Ok(w)
}

/// The H2 norm ‖G‖₂ = √trace(C W_c Cᵀ) of a stable, strictly proper system (D = 0).
///
/// ```
/// use nalgebra::dmatrix;
/// use glidefish::lti::{norms::h2_norm, StateSpace};
/// // 1/(s+a): 1/√(2a)
/// let g = StateSpace::new(dmatrix![-3.0], dmatrix![1.0], dmatrix![1.0], dmatrix![0.0]).unwrap();
/// assert!((h2_norm(&g).unwrap() - 1.0 / 6f64.sqrt()).abs() < 1e-15);
/// ```
pub fn h2_norm(sys: &StateSpace) -> Result<f64, LtiError> {
    let d = sys.d();
    if let Some((k, v)) = d.iter().enumerate().filter(|(_, v)| **v != 0.0).max_by(|x, y| x.1.abs().total_cmp(&y.1.abs())) {
        let rows = d.nrows();
        return Err(LtiError::H2Infinite { largest: v.abs(), row: k % rows + 1, col: k / rows + 1 });
    }
    require_stable(sys, "the H2 norm")?;
    if sys.states() == 0 {
        return Ok(0.0);
    }
    let wc = controllability_gramian(sys)?;
    let t = (sys.c() * wc * sys.c().transpose()).trace();
    Ok(t.max(0.0).sqrt())
}

#[cfg(test)]
mod tests {
    use super::super::test_systems::Rng;
    use super::*;
    use nalgebra::dmatrix;

    /// Dense sweep of σ̄(G(jω)) on a log grid (plus ω = 0 and the pole frequencies), refined by
    /// golden-section search around the best grid points: an independent estimate of ‖G‖∞.
    fn sweep(sys: &StateSpace) -> (f64, f64) {
        let mut grid: Vec<f64> = (0..=4000).map(|k| 10f64.powf(-4.0 + 8.0 * k as f64 / 4000.0)).collect();
        grid.push(0.0);
        for z in sys.poles().unwrap() {
            grid.push(z.im.abs());
            grid.push(z.norm());
        }
        grid.sort_by(f64::total_cmp);
        let vals: Vec<f64> = grid.iter().map(|&w| max_singular_value(sys, w)).collect();
        let mut best = (sigma_max_real(sys.d()), f64::INFINITY);
        // refine around the 5 best local maxima
        let mut idx: Vec<usize> = (0..grid.len()).collect();
        idx.sort_by(|&i, &j| vals[j].total_cmp(&vals[i]));
        for &i in idx.iter().take(8) {
            let (mut lo, mut hi) = (grid[i.saturating_sub(1)], grid[(i + 1).min(grid.len() - 1)]);
            let phi = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..200 {
                let x1 = hi - phi * (hi - lo);
                let x2 = lo + phi * (hi - lo);
                if max_singular_value(sys, x1) > max_singular_value(sys, x2) {
                    hi = x2;
                } else {
                    lo = x1;
                }
            }
            for w in [lo, grid[i]] {
                let v = max_singular_value(sys, w);
                if v > best.0 {
                    best = (v, w);
                }
            }
        }
        best
    }

    fn random_system(rng: &mut Rng, n: usize, p: usize, m: usize, with_d: bool, light: bool) -> StateSpace {
        let mut a = rng.stable_matrix(n);
        if light && n >= 2 {
            // a lightly damped mode (ζ = 0.002 at ω = 3), hidden by a random similarity
            let (w, z) = (3.0, 0.002);
            a.view_mut((0, 0), (2, 2)).copy_from(&dmatrix![-z * w, w; -w, -z * w]);
            for j in 0..2 {
                for i in 2..n {
                    a[(i, j)] = 0.0;
                }
            }
            let t = rng.matrix(n, n) + DMatrix::identity(n, n) * 3.0;
            a = &t * a * t.clone().try_inverse().unwrap();
        }
        let d = if with_d { rng.matrix(p, m) * 0.3 } else { DMatrix::zeros(p, m) };
        StateSpace::new(a, rng.matrix(n, m), rng.matrix(p, n), d).unwrap()
    }

    #[test]
    fn matches_a_dense_frequency_sweep_on_random_systems() {
        let mut rng = Rng::new(301);
        let mut worst = 0.0f64;
        let mut count = 0;
        for &(n, p, m) in &[(1, 1, 1), (2, 1, 1), (3, 2, 1), (4, 2, 2), (6, 1, 3), (8, 3, 2), (10, 2, 2), (12, 3, 3), (16, 2, 2), (20, 2, 3)] {
            for with_d in [false, true] {
                for light in [false, true] {
                    let sys = random_system(&mut rng, n, p, m, with_d, light);
                    let h = hinf_norm(&sys).unwrap();
                    let (s, _) = sweep(&sys);
                    let rel = (h.value - s) / s;
                    // the sweep can only find attained values: ours is never below it (up to rounding)
                    assert!(rel >= -1e-9, "n = {n}, D: {with_d}, light: {light}: {} below the sweep {s}", h.value);
                    assert!(rel.abs() <= 1e-6, "n = {n}, D: {with_d}, light: {light}: {} vs sweep {s} ({rel:e})", h.value);
                    assert!(h.upper >= h.lower && h.upper <= h.lower * (1.0 + 3.0 * HINF_TOLERANCE));
                    if let Some(w) = h.peak_frequency {
                        assert!((max_singular_value(&sys, w) - h.value).abs() <= 1e-14 * h.value);
                    }
                    worst = worst.max(rel.abs());
                    count += 1;
                }
            }
        }
        eprintln!("H∞ norm vs dense sweep on {count} random systems: worst relative difference {worst:.2e}");
    }

    #[test]
    fn first_order_and_resonance_closed_forms() {
        for a in [0.1, 1.0, 7.0] {
            let g = StateSpace::new(dmatrix![-a], dmatrix![1.0], dmatrix![1.0], dmatrix![0.0]).unwrap();
            let h = hinf_norm(&g).unwrap();
            assert!((h.value - 1.0 / a).abs() <= 1e-12 / a, "a = {a}: {}", h.value);
            assert!((h2_norm(&g).unwrap() - 1.0 / (2.0 * a).sqrt()).abs() <= 1e-14 / a.sqrt());
        }
        // ω²/(s² + 2ζωs + ω²): peak 1/(2ζ√(1−ζ²)) at ω√(1 − 2ζ²)
        for &(w, z) in &[(1.0, 0.05), (2.0, 0.3), (10.0, 0.001), (0.5, 0.6)] {
            let g = StateSpace::new(dmatrix![0.0, 1.0; -w * w, -2.0 * z * w], dmatrix![0.0; 1.0], dmatrix![w * w, 0.0], dmatrix![0.0]).unwrap();
            let h = hinf_norm(&g).unwrap();
            let peak = 1.0 / (2.0 * z * (1.0 - z * z).sqrt());
            assert!((h.value - peak).abs() <= 1e-9 * peak, "ζ = {z}: {} vs {peak}", h.value);
            let wr = w * (1.0 - 2.0 * z * z).sqrt();
            assert!((h.peak_frequency.unwrap() - wr).abs() <= 1e-4 * wr, "ζ = {z}: at {:?} vs {wr}", h.peak_frequency);
        }
        // a feedthrough: 1/(s+1) + 0.5 peaks at DC (1.5); (s−1)/(s+1) is all-pass (1 everywhere)
        let g = StateSpace::new(dmatrix![-1.0], dmatrix![1.0], dmatrix![1.0], dmatrix![0.5]).unwrap();
        assert!((hinf_norm(&g).unwrap().value - 1.5).abs() < 1e-12);
        let ap = StateSpace::new(dmatrix![-1.0], dmatrix![1.0], dmatrix![-2.0], dmatrix![1.0]).unwrap();
        assert!((hinf_norm(&ap).unwrap().value - 1.0).abs() < 1e-9);
        // 1/(s+1) − 2: the supremum 2 is approached as ω → ∞
        let hf = StateSpace::new(dmatrix![-1.0], dmatrix![1.0], dmatrix![1.0], dmatrix![-2.0]).unwrap();
        let h = hinf_norm(&hf).unwrap();
        assert!((h.value - 2.0).abs() < 1e-12 && h.peak_frequency.is_none(), "{h:?}");
    }

    #[test]
    fn unstable_and_improper_cases_are_errors() {
        let g = StateSpace::new(dmatrix![-1.0, 2.0; 0.0, 0.25], dmatrix![1.0; 1.0], dmatrix![1.0, 0.0], dmatrix![0.0]).unwrap();
        let e = hinf_norm(&g).unwrap_err();
        assert!(e.to_string().starts_with("the H∞ norm needs a stable system"), "{e}");
        assert!(e.to_string().contains("0.250000") && !e.is_input_error(), "{e}");
        let g = StateSpace::new(dmatrix![-1.0], dmatrix![1.0], dmatrix![1.0], dmatrix![0.3]).unwrap();
        let e = h2_norm(&g).unwrap_err();
        assert_eq!(e.to_string(), "the H2 norm is infinite: D is not zero (largest |entry| 3.000e-1 at row 1, column 1)");
    }

    #[test]
    fn h2_equals_the_observability_form() {
        let mut rng = Rng::new(302);
        for n in [1, 3, 7, 15] {
            let sys = random_system(&mut rng, n, 2, 3, false, false);
            let wo = super::super::gramian::observability_gramian(&sys).unwrap();
            let alt = (sys.b().transpose() * wo * sys.b()).trace().sqrt();
            let h2 = h2_norm(&sys).unwrap();
            assert!((h2 - alt).abs() <= 1e-11 * alt, "n = {n}: {h2} vs {alt}");
        }
    }
}
