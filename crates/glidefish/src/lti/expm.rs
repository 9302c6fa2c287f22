//! The matrix exponential e^A by scaling and squaring with the [13/13] Padé approximant
//! (Higham, "The scaling and squaring method for the matrix exponential revisited", SIAM J.
//! Matrix Anal. Appl. 26 (2005), Algorithm 2.3, the m = 13 branch).
//!
//! A is scaled by 2^−s so that ‖2^−s A‖₁ ≤ θ13 = 5.37, where the Padé approximant r13 has a
//! backward error below the unit roundoff; then r13(2^−s A) is squared s times. The lower
//! Padé degrees of the full algorithm only save work for small norms; the matrices here
//! (discretisations of ≤ 10 states) are small, so the one branch is used throughout.

use nalgebra::DMatrix;

use super::care::norm1;
use super::check;
use super::LtiError;

/// Coefficients b_0..b_13 of the [13/13] Padé approximant of e^x (Higham 2005, Table 10.4).
const B13: [f64; 14] = [
    64_764_752_532_480_000.0,
    32_382_376_266_240_000.0,
    7_771_770_303_897_600.0,
    1_187_353_796_428_800.0,
    129_060_195_264_000.0,
    10_559_470_521_600.0,
    670_442_572_800.0,
    33_522_128_640.0,
    1_323_241_920.0,
    40_840_800.0,
    960_960.0,
    16_380.0,
    182.0,
    1.0,
];

/// θ13 of Higham 2005 (Table 2.3): the largest ‖A‖₁ for which r13 meets the unit roundoff.
const THETA13: f64 = 5.371_920_351_148_152;

/// e^A for a real square matrix A (finite entries).
///
/// ```
/// use nalgebra::dmatrix;
/// // a rotation: exp([[0, −t], [t, 0]]) = [[cos t, −sin t], [sin t, cos t]]
/// let e = glidefish::lti::expm(&dmatrix![0.0, -1.0; 1.0, 0.0]).unwrap();
/// assert!((e[(0, 0)] - 1f64.cos()).abs() < 1e-15 && (e[(1, 0)] - 1f64.sin()).abs() < 1e-15);
/// ```
pub fn expm(a: &DMatrix<f64>) -> Result<DMatrix<f64>, LtiError> {
    check::non_empty("A", a)?;
    check::square("A", a)?;
    check::finite("A", a)?;
    let n = a.nrows();
    let nrm = norm1(a);
    let s = if nrm > THETA13 { (nrm / THETA13).log2().ceil().max(0.0) as i32 } else { 0 };
    let a = a * 2f64.powi(-s);
    let id = DMatrix::<f64>::identity(n, n);
    let a2 = &a * &a;
    let a4 = &a2 * &a2;
    let a6 = &a4 * &a2;
    let b = &B13;
    let u_inner = &a6 * (&a6 * b[13] + &a4 * b[11] + &a2 * b[9]) + &a6 * b[7] + &a4 * b[5] + &a2 * b[3] + &id * b[1];
    let u = &a * u_inner;
    let v = &a6 * (&a6 * b[12] + &a4 * b[10] + &a2 * b[8]) + &a6 * b[6] + &a4 * b[4] + &a2 * b[2] + &id * b[0];
    let q = &v - &u;
    let p = &v + &u;
    let lu = q.lu();
    let mut r = lu.solve(&p).ok_or(LtiError::NotConverged {
        what: "matrix exponential (the Padé denominator is singular)",
        iterations: 0,
        measure: "‖A‖₁",
        residual: nrm,
        tolerance: THETA13,
    })?;
    for _ in 0..s {
        r = &r * &r;
    }
    if let Some(v) = r.iter().find(|v| !v.is_finite()) {
        return Err(LtiError::NonFinite { name: "e^A (overflow: ‖A‖ too large)", row: 0, col: 0, value: *v });
    }
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    fn max_rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
        (a - b).abs().max() / b.abs().max()
    }

    #[test]
    fn closed_forms() {
        // diagonal, across norms that need 0 to many squarings
        for &t in &[1e-8, 0.3, 5.0, 40.0, -60.0] {
            let a = DMatrix::from_diagonal(&nalgebra::dvector![t, -0.5 * t, 0.1 * t]);
            let e = expm(&a).unwrap();
            let want = DMatrix::from_diagonal(&nalgebra::dvector![t.exp(), (-0.5 * t).exp(), (0.1 * t).exp()]);
            // squaring s times amplifies the roundoff of r13 by about s·2^s·u relative to
            // the largest entry: at ‖A‖ = 60, s = 4
            assert!(max_rel(&e, &want) < 1e-13, "t = {t}: {}", max_rel(&e, &want));
        }
        // rotation: exp([[0, −ω], [ω, 0]] t) (‖A‖ = 12: two squarings)
        for &w in &[0.1, 2.0, 12.0] {
            let e = expm(&dmatrix![0.0, -w; w, 0.0]).unwrap();
            let want = dmatrix![w.cos(), -w.sin(); w.sin(), w.cos()];
            assert!((&e - &want).abs().max() < 1e-14, "ω = {w}");
        }
        // Jordan block J = λI + N: e^J = e^λ (I + N + N²/2 + N³/6)
        let l = -1.7;
        let j = dmatrix![l, 1.0, 0.0, 0.0; 0.0, l, 1.0, 0.0; 0.0, 0.0, l, 1.0; 0.0, 0.0, 0.0, l];
        let el = f64::exp(l);
        let want = dmatrix![el, el, el / 2.0, el / 6.0; 0.0, el, el, el / 2.0; 0.0, 0.0, el, el; 0.0, 0.0, 0.0, el];
        assert!(max_rel(&expm(&j).unwrap(), &want) < 1e-14);
        // the zero-order-hold block [[a, b], [0, 0]]: e = [[e^a, b (e^a − 1)/a], [0, 1]]
        let (a, b) = (-3.0, 2.0);
        let e = expm(&dmatrix![a, b; 0.0, 0.0]).unwrap();
        assert!((e[(0, 0)] - a.exp()).abs() < 1e-15 && (e[(0, 1)] - b * (a.exp() - 1.0) / a).abs() < 1e-15);
        assert!(e[(1, 0)] == 0.0 && (e[(1, 1)] - 1.0).abs() < 1e-15);
        // inputs are checked
        assert!(expm(&DMatrix::zeros(2, 3)).is_err());
        assert!(expm(&dmatrix![f64::NAN]).is_err());
    }

    #[test]
    fn agrees_with_integrating_the_linear_ode() {
        // a non-normal 8×8 matrix with spread eigenvalues; columns of e^{At} integrated by
        // RK4 with 20000 steps (global error ~ (h‖A‖)⁴ ≈ 1e-12 relative)
        let n = 8;
        let a = DMatrix::from_fn(n, n, |i, j| {
            let x = (i * 7 + j * 3) as f64;
            if i == j {
                -(1.0 + i as f64 * 3.0)
            } else {
                0.8 * (x * 0.7).sin()
            }
        });
        let t = 0.5;
        let e = expm(&(&a * t)).unwrap();
        let steps = 20_000;
        let h = t / steps as f64;
        let mut y = DMatrix::<f64>::identity(n, n);
        for _ in 0..steps {
            let k1 = &a * &y;
            let k2 = &a * (&y + &k1 * (h / 2.0));
            let k3 = &a * (&y + &k2 * (h / 2.0));
            let k4 = &a * (&y + &k3 * h);
            y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        assert!(max_rel(&e, &y) < 1e-11, "{}", max_rel(&e, &y));
        // e^{A(s+t)} = e^{As} e^{At}
        let e2 = expm(&(&a * (2.0 * t))).unwrap();
        assert!(max_rel(&e2, &(&e * &e)) < 1e-13);
    }
}
