//! Frequency responses and poles of the filters of `glidefish_control::filters` (complex
//! numbers, so here rather than in the no_std crate).

use std::f64::consts::PI;

use nalgebra::Complex;

use super::filters::{ButterworthCoefficients, FirstOrderLowPass};

/// H(e^{jω}) of the second-order section (6.58) at frequency `f_hz` for sample frequency
/// `sample_hz` (ω = 2π f/f_s).
pub fn butterworth_response(c: &ButterworthCoefficients, f_hz: f64, sample_hz: f64) -> Complex<f64> {
    let w = 2.0 * PI * f_hz / sample_hz;
    let z1 = Complex::from_polar(1.0, -w); // z⁻¹
    let z2 = z1 * z1;
    (z1 * c.a1 + z2 * c.a2 + c.a0) / (z1 * c.b1 + z2 * c.b2 + 1.0)
}

/// Poles of H(z) of (6.58), the roots of z² + b1 z + b2.
pub fn butterworth_poles(c: &ButterworthCoefficients) -> [Complex<f64>; 2] {
    let disc = Complex::new(c.b1 * c.b1 - 4.0 * c.b2, 0.0).sqrt();
    [(-disc - c.b1) * 0.5, (disc - c.b1) * 0.5]
}

/// H(e^{jω}) = α / (1 − (1 − α) e^{−jω}) of the low-pass (7.27) at `f_hz` for sample
/// frequency `sample_hz`.
pub fn first_order_response(f: &FirstOrderLowPass, f_hz: f64, sample_hz: f64) -> Complex<f64> {
    let z1 = Complex::from_polar(1.0, -2.0 * PI * f_hz / sample_hz);
    Complex::new(f.alpha(), 0.0) / (-z1 * (1.0 - f.alpha()) + 1.0)
}

#[cfg(test)]
mod tests {
    use super::super::filters::Butterworth2;
    use super::*;

    #[test]
    fn designs_have_stable_poles_and_minus_3_db_at_the_cutoff() {
        for &(fs, fc) in &[(100.0, 1.0), (10.0, 4.9), (1000.0, 50.0), (50.0, 0.01), (2.0, 0.5)] {
            let c = ButterworthCoefficients::design(fs, fc).unwrap();
            assert!(butterworth_poles(&c).iter().all(|p| p.norm() < 1.0), "stable poles for fs = {fs}, fc = {fc}");
            // see the DC-gain tolerance in glidefish_control::filters' tests
            let tol = 1e-12 + 8.0 * f64::EPSILON / (1.0 + c.b1 + c.b2);
            let h = butterworth_response(&c, fc, fs).norm();
            assert!((h - 0.5f64.sqrt()).abs() < tol, "fs = {fs}, fc = {fc}: −3 dB at f_c: |H| = {h}");
        }
    }

    #[test]
    fn minus_3_db_at_the_cutoff_and_the_state_machine_has_that_response() {
        let (fs, fc) = (50.0, 10.0);
        let c = ButterworthCoefficients::design(fs, fc).unwrap();
        let h = butterworth_response(&c, fc, fs);
        assert!((h.norm() - 0.5f64.sqrt()).abs() < 1e-12, "|H(f_c)| = {}", h.norm());
        // Butterworth: |H|² = 1/(1 + (tan(πf/f_s)/tan(πf_c/f_s))⁴), maximally flat, monotone
        for f in [0.0, 1.0, 5.0, 15.0, 24.0] {
            let r = (PI * f / fs).tan() / (PI * fc / fs).tan();
            let want = (1.0 / (1.0 + r.powi(4))).sqrt();
            assert!((butterworth_response(&c, f, fs).norm() - want).abs() < 1e-12, "f = {f}");
        }
        // a sinusoid at f_c through step(): after the transient (pole radius √b2 ≈ 0.44, so
        // 0.44^300 is far below rounding) the output is |H| cos(ωn + arg H)
        let mut filt = Butterworth2::new(fs, fc).unwrap();
        let w = 2.0 * PI * fc / fs;
        for n in 0..400 {
            let y = filt.step((w * n as f64).cos());
            if n >= 300 {
                let want = h.norm() * (w * n as f64 + h.arg()).cos();
                assert!((y - want).abs() < 1e-12, "n = {n}: {y} vs {want}");
            }
        }
    }

    #[test]
    fn first_order_response_is_what_a_sinusoid_sees() {
        let mut f = FirstOrderLowPass::new(FirstOrderLowPass::SECTION_7_4_ALPHA_READING).unwrap();
        // unit DC gain
        assert!((first_order_response(&f, 0.0, 10.0) - Complex::new(1.0, 0.0)).norm() < 1e-15);
        let (fs, fx) = (10.0, 1.3);
        let h = first_order_response(&f, fx, fs);
        let w = 2.0 * PI * fx / fs;
        for n in 0..200 {
            let y = f.step((w * n as f64).cos());
            if n >= 150 {
                assert!((y - h.norm() * (w * n as f64 + h.arg()).cos()).abs() < 1e-12);
            }
        }
    }
}
