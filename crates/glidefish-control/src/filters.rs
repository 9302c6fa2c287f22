//! Discrete-time low-pass filters for measurements, as plain state machines (`step(x) -> y`):
//! the second-order Butterworth filter of §6.4.1 (eqs 6.58–6.60), used on the robot to smooth
//! the pitch angle, and the first-order filter of §7.4 (eq 7.27), used on the yaw reading.
//!
//! **Butterworth (6.58)–(6.60).** The transfer function (6.58) is
//!
//! ```text
//! H(z) = (a0 + a1 z⁻¹ + a2 z⁻²) / (1 + b1 z⁻¹ + b2 z⁻²)
//! ```
//!
//! and with f_r = f_s/f_c (6.59) the dissertation gives the coefficients (read from the OCR,
//! whose formula block is mangled; they are the standard bilinear-transform design of the
//! analogue prototype Ω²/(s² + √2 Ω s + Ω²) with the cut-off prewarped, and that is what the
//! tests check them against):
//!
//! ```text
//! ω_c' = tan(π / f_r),   c = 1 + 2 cos(π/4) ω_c' + ω_c'²
//! a0 = ω_c'² / c,   a1 = 2 a0,   a2 = a0,
//! b1 = 2 (ω_c'² − 1) / c,   b2 = (1 − 2 cos(π/4) ω_c' + ω_c'²) / c
//! ```
//!
//! Prewarping (ω_c' = tan(π f_c/f_s) rather than π f_c/f_s) places the −3 dB point exactly
//! at f_c: |H(e^{j2πf_c/f_s})| = 1/√2, and the DC gain is 1. The recursion (6.60) is
//! y(n) = a0 x(n) + a1 x(n−1) + a2 x(n−2) − b1 y(n−1) − b2 y(n−2).
//! For f_s = 50 Hz and f_c = 10 Hz the dissertation prints a0 = a2 = 0.20644, a1 = 0.41289,
//! b1 = −0.3702, b2 = 0.19597 ([`ButterworthCoefficients::DISSERTATION_50HZ_10HZ`]); the
//! formulas give 0.206572, 0.413144, −0.369527, 0.195816: the printed constants are rounded
//! intermediates, up to 6.7e-4 away (b1). [`Butterworth2::new`] uses the formulas.
//!
//! **First-order low-pass (7.27).** y(n) = α x(n) + (1 − α) y(n−1), α ∈ (0, 1]. The value of
//! α used in §7.4 (sampling period 100 ms) is printed as ".B" in the OCR text; 0.8 is the
//! likely reading ([`FirstOrderLowPass::SECTION_7_4_ALPHA_READING`], unconfirmed).
//!
//! Frequency responses and poles (complex numbers) are in `glidefish::control::response`;
//! this crate has only what runs on the robot.
//!
//! Both filters start from zero state (as a difference equation with zero initial
//! conditions); `reset_to(x)` starts them in steady state at x instead, which avoids the
//! start-up transient when the first measurement is far from zero (a pitch angle of −30°).
//! Nothing here depends on the simulator.

use core::f64::consts::{FRAC_PI_4, PI};
use core::fmt;

use crate::real::math;

/// An invalid filter setting: which one, its value, and what is allowed.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum FilterError {
    InvalidSetting {
        /// The setting (`sample_hz`, `alpha`, `time_constant_s`, …).
        field: &'static str,
        value: f64,
        /// What values are allowed, with units.
        allowed: &'static str,
    },
    /// The cut-off `value` (Hz) is not in (0, f_s/2); `nyquist_hz` is f_s/2.
    CutoffOutOfRange { value: f64, nyquist_hz: f64 },
}

impl fmt::Display for FilterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FilterError::InvalidSetting { field, value, allowed } => write!(f, "{field} = {value}: {allowed}"),
            FilterError::CutoffOutOfRange { value, nyquist_hz } => {
                write!(f, "cutoff_hz = {value}: the cut-off frequency must lie in (0, f_s/2) = (0, {nyquist_hz}) Hz")
            }
        }
    }
}

impl core::error::Error for FilterError {}

fn invalid(field: &'static str, value: f64, allowed: &'static str) -> FilterError {
    FilterError::InvalidSetting { field, value, allowed }
}

/// Coefficients of a second-order section H(z) = (a0 + a1 z⁻¹ + a2 z⁻²)/(1 + b1 z⁻¹ + b2 z⁻²)
/// (eq 6.58).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ButterworthCoefficients {
    pub a0: f64,
    pub a1: f64,
    pub a2: f64,
    pub b1: f64,
    pub b2: f64,
}

impl ButterworthCoefficients {
    /// The constants printed in §6.4.1 for f_s = 50 Hz, f_c = 10 Hz (rounded; see the module
    /// documentation). Kept for comparison; [`ButterworthCoefficients::design`] is exact.
    pub const DISSERTATION_50HZ_10HZ: ButterworthCoefficients =
        ButterworthCoefficients { a0: 0.20644, a1: 0.41289, a2: 0.20644, b1: -0.3702, b2: 0.19597 };

    /// The second-order Butterworth low-pass for sample frequency `sample_hz` and cut-off
    /// `cutoff_hz` (both in Hz), eqs (6.59)–(6.60) of the dissertation: bilinear transform
    /// with the cut-off prewarped. Requires f_s > 0 and 0 < f_c < f_s/2 (the Nyquist
    /// frequency, where tan(π f_c/f_s) is infinite).
    ///
    /// ```
    /// use glidefish_control::filters::ButterworthCoefficients;
    /// let c = ButterworthCoefficients::design(50.0, 10.0).unwrap();
    /// assert!((c.a0 - 0.206572).abs() < 1e-6 && (c.b1 + 0.369527).abs() < 1e-6);
    /// assert!((c.dc_gain() - 1.0).abs() < 1e-15);
    /// assert!(ButterworthCoefficients::design(50.0, 25.0).is_err()); // f_c must be below 25 Hz
    /// ```
    pub fn design(sample_hz: f64, cutoff_hz: f64) -> Result<Self, FilterError> {
        if !(sample_hz.is_finite() && sample_hz > 0.0) {
            return Err(invalid("sample_hz", sample_hz, "the sample frequency must be positive and finite (Hz)"));
        }
        if !(cutoff_hz.is_finite() && cutoff_hz > 0.0 && cutoff_hz < 0.5 * sample_hz) {
            return Err(FilterError::CutoffOutOfRange { value: cutoff_hz, nyquist_hz: 0.5 * sample_hz });
        }
        let f_r = sample_hz / cutoff_hz; // (6.59)
        let w = math::tan(PI / f_r); // ω_c', the prewarped cut-off
        let w2 = w * w;
        let k = 2.0 * math::cos(FRAC_PI_4) * w;
        let c = 1.0 + k + w2;
        let a0 = w2 / c;
        Ok(ButterworthCoefficients { a0, a1: 2.0 * a0, a2: a0, b1: 2.0 * (w2 - 1.0) / c, b2: (1.0 - k + w2) / c })
    }

    /// H(1) = (a0 + a1 + a2)/(1 + b1 + b2).
    pub fn dc_gain(&self) -> f64 {
        (self.a0 + self.a1 + self.a2) / (1.0 + self.b1 + self.b2)
    }
}

/// The second-order Butterworth low-pass (6.58)–(6.60) as a state machine.
///
/// ```
/// use glidefish_control::filters::Butterworth2;
/// let mut f = Butterworth2::new(50.0, 10.0).unwrap(); // 50 Hz samples, 10 Hz cut-off
/// let mut y = 0.0;
/// for _ in 0..100 {
///     y = f.step(1.0); // unit step
/// }
/// assert!((y - 1.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Butterworth2 {
    coefficients: ButterworthCoefficients,
    sample_hz: f64,
    cutoff_hz: f64,
    /// x(n−1), x(n−2), y(n−1), y(n−2)
    x1: f64,
    x2: f64,
    y1: f64,
    y2: f64,
}

impl Butterworth2 {
    /// Design for sample frequency and cut-off in Hz (see [`ButterworthCoefficients::design`]);
    /// zero initial state.
    pub fn new(sample_hz: f64, cutoff_hz: f64) -> Result<Self, FilterError> {
        let coefficients = ButterworthCoefficients::design(sample_hz, cutoff_hz)?;
        Ok(Butterworth2 { coefficients, sample_hz, cutoff_hz, x1: 0.0, x2: 0.0, y1: 0.0, y2: 0.0 })
    }

    /// One sample: returns y(n) for input x(n), eq (6.60).
    pub fn step(&mut self, x: f64) -> f64 {
        let c = &self.coefficients;
        let y = c.a0 * x + c.a1 * self.x1 + c.a2 * self.x2 - c.b1 * self.y1 - c.b2 * self.y2;
        self.x2 = self.x1;
        self.x1 = x;
        self.y2 = self.y1;
        self.y1 = y;
        y
    }

    /// Back to zero state.
    pub fn reset(&mut self) {
        self.reset_to(0.0);
    }

    /// Steady state at the value `x` (as if x had been the input for ever; DC gain is 1).
    pub fn reset_to(&mut self, x: f64) {
        (self.x1, self.x2, self.y1, self.y2) = (x, x, x, x);
    }

    pub fn coefficients(&self) -> &ButterworthCoefficients {
        &self.coefficients
    }
    pub fn sample_hz(&self) -> f64 {
        self.sample_hz
    }
    pub fn cutoff_hz(&self) -> f64 {
        self.cutoff_hz
    }
}

/// The first-order low-pass of §7.4, y(n) = α x(n) + (1 − α) y(n−1) (eq 7.27).
///
/// ```
/// use glidefish_control::filters::FirstOrderLowPass;
/// let mut f = FirstOrderLowPass::new(0.8).unwrap();
/// assert_eq!(f.step(1.0), 0.8);
/// assert!((f.step(1.0) - 0.96).abs() < 1e-15);
/// assert!(FirstOrderLowPass::new(0.0).is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FirstOrderLowPass {
    alpha: f64,
    /// y(n−1)
    y1: f64,
}

impl FirstOrderLowPass {
    /// α of the yaw filter in §7.4 as read from the OCR text, which prints ".B" (0.8 is the
    /// likely reading of a dropped "0" and an 8 read as B; not confirmed by another source).
    pub const SECTION_7_4_ALPHA_READING: f64 = 0.8;

    /// Filter with smoothing parameter α ∈ (0, 1] (α = 1 passes the input through); zero
    /// initial state.
    pub fn new(alpha: f64) -> Result<Self, FilterError> {
        if !(alpha.is_finite() && alpha > 0.0 && alpha <= 1.0) {
            return Err(invalid("alpha", alpha, "the filter parameter α of (7.27) must lie in (0, 1]"));
        }
        Ok(FirstOrderLowPass { alpha, y1: 0.0 })
    }

    /// The exact sampled (zero-order-hold) version of τẏ = x − y with sample period T:
    /// α = 1 − exp(−T/τ). Both in seconds, positive. (Not in the dissertation: a way to choose
    /// α from a time constant.)
    pub fn from_time_constant(time_constant_s: f64, sample_period_s: f64) -> Result<Self, FilterError> {
        if !(sample_period_s.is_finite() && sample_period_s > 0.0) {
            return Err(invalid("sample_period_s", sample_period_s, "the sample period must be positive and finite (s)"));
        }
        if !(time_constant_s.is_finite() && time_constant_s > 0.0) {
            return Err(invalid("time_constant_s", time_constant_s, "the time constant must be positive and finite (s)"));
        }
        Self::new(-math::exp_m1(-sample_period_s / time_constant_s))
    }

    /// One sample: y(n) for input x(n), eq (7.27).
    pub fn step(&mut self, x: f64) -> f64 {
        let y = self.alpha * x + (1.0 - self.alpha) * self.y1;
        self.y1 = y;
        y
    }

    /// Back to zero state.
    pub fn reset(&mut self) {
        self.y1 = 0.0;
    }

    /// Steady state at the value `x`.
    pub fn reset_to(&mut self, x: f64) {
        self.y1 = x;
    }

    pub fn alpha(&self) -> f64 {
        self.alpha
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::vec;
    use std::string::ToString;
    use std::vec::Vec;

    /// Polynomials in z⁻¹, lowest power first.
    fn mul(p: &[f64], q: &[f64]) -> Vec<f64> {
        let mut r = vec![0.0; p.len() + q.len() - 1];
        for (i, a) in p.iter().enumerate() {
            for (j, b) in q.iter().enumerate() {
                r[i + j] += a * b;
            }
        }
        r
    }

    fn add(p: &[f64], q: &[f64]) -> Vec<f64> {
        (0..p.len().max(q.len())).map(|i| p.get(i).unwrap_or(&0.0) + q.get(i).unwrap_or(&0.0)).collect()
    }

    fn scale(p: &[f64], k: f64) -> Vec<f64> {
        p.iter().map(|x| x * k).collect()
    }

    /// Independent design: the analogue Butterworth prototype Ω²/(s² + √2Ωs + Ω²) with the
    /// prewarped cut-off Ω = (2/T) tan(π f_c/f_s), and the bilinear substitution
    /// s = (2/T)(1 − z⁻¹)/(1 + z⁻¹), multiplied out as polynomials in z⁻¹ and normalised.
    fn bilinear_design(fs: f64, fc: f64) -> ButterworthCoefficients {
        let t = 1.0 / fs;
        let k = 2.0 / t;
        let omega = k * (PI * fc * t).tan();
        let minus = [1.0, -1.0]; // 1 − z⁻¹
        let plus = [1.0, 1.0]; // 1 + z⁻¹
        let num = scale(&mul(&plus, &plus), omega * omega);
        let den = add(
            &add(&scale(&mul(&minus, &minus), k * k), &scale(&mul(&minus, &plus), 2f64.sqrt() * omega * k)),
            &scale(&mul(&plus, &plus), omega * omega),
        );
        let d0 = den[0];
        ButterworthCoefficients { a0: num[0] / d0, a1: num[1] / d0, a2: num[2] / d0, b1: den[1] / d0, b2: den[2] / d0 }
    }

    fn max_diff(a: &ButterworthCoefficients, b: &ButterworthCoefficients) -> f64 {
        [a.a0 - b.a0, a.a1 - b.a1, a.a2 - b.a2, a.b1 - b.b1, a.b2 - b.b2].iter().fold(0.0, |m, d| m.max(d.abs()))
    }

    #[test]
    fn coefficients_for_50_hz_and_10_hz() {
        let c = ButterworthCoefficients::design(50.0, 10.0).unwrap();
        // the bilinear-transform design, computed independently: to rounding (1e-12)
        let d = max_diff(&c, &bilinear_design(50.0, 10.0));
        assert!(d < 1e-12, "closed form (6.59)–(6.60) vs bilinear transform: {d:e}");
        // the dissertation's printed constants are rounded intermediates: within 1e-3
        let printed = ButterworthCoefficients::DISSERTATION_50HZ_10HZ;
        let d = max_diff(&c, &printed);
        assert!(d < 1e-3, "vs the printed a0 = 0.20644, a1 = 0.41289, b1 = −0.3702, b2 = 0.19597: {d:e}");
        assert!(d > 1e-4, "the printed constants are not the exact design (they differ by 6.7e-4 in b1): {d:e}");
        // the values themselves, to the digits quoted in the module documentation
        for (got, want) in [(c.a0, 0.206572), (c.a1, 0.413144), (c.a2, 0.206572), (c.b1, -0.369527), (c.b2, 0.195816)] {
            assert!((got - want).abs() < 5e-7, "{got} vs {want}");
        }
    }

    #[test]
    fn other_designs_match_the_bilinear_transform() {
        for &(fs, fc) in &[(100.0, 1.0), (10.0, 4.9), (1000.0, 50.0), (50.0, 0.01), (2.0, 0.5)] {
            let c = ButterworthCoefficients::design(fs, fc).unwrap();
            let d = max_diff(&c, &bilinear_design(fs, fc));
            assert!(d < 1e-12, "fs = {fs}, fc = {fc}: {d:e}");
            // 1 + b1 + b2 ≈ 4ω_c'²/c is a cancellation when f_c ≪ f_s (1.6e-6 for f_c/f_s = 2e-4):
            // the rounding of b1 ≈ −2 and b2 ≈ 1 (a few ε) is amplified by 1/(1 + b1 + b2).
            let tol = 1e-12 + 8.0 * f64::EPSILON / (1.0 + c.b1 + c.b2);
            assert!((c.dc_gain() - 1.0).abs() < tol, "fs = {fs}, fc = {fc}: DC gain {}", c.dc_gain());
        }
    }

    #[test]
    fn unit_dc_gain_and_step_response() {
        let mut f = Butterworth2::new(50.0, 10.0).unwrap();
        assert!((f.coefficients().dc_gain() - 1.0).abs() < 1e-15);
        let ys: Vec<f64> = (0..200).map(|_| f.step(1.0)).collect();
        assert_eq!(ys[0], f.coefficients().a0, "first output of a zero-state filter is a0·x(0)");
        assert!((ys[199] - 1.0).abs() < 1e-14, "step response converges to 1: {}", ys[199]);
        // a Butterworth step response overshoots a little (second order, ζ = 1/√2)
        let peak = ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        assert!(peak > 1.0 && peak < 1.1, "overshoot {peak}");
        // reset returns to the zero state
        f.reset();
        assert_eq!(f.step(1.0), ys[0]);
        // starting in steady state: no transient
        f.reset_to(-0.5);
        for _ in 0..10 {
            assert!((f.step(-0.5) + 0.5).abs() < 1e-15);
        }
    }

    #[test]
    fn invalid_designs_are_errors() {
        let msg = |r: Result<ButterworthCoefficients, FilterError>| r.unwrap_err().to_string();
        assert_eq!(msg(ButterworthCoefficients::design(50.0, 25.0)), "cutoff_hz = 25: the cut-off frequency must lie in (0, f_s/2) = (0, 25) Hz");
        assert!(msg(ButterworthCoefficients::design(50.0, 30.0)).starts_with("cutoff_hz = 30"));
        assert!(msg(ButterworthCoefficients::design(50.0, 0.0)).starts_with("cutoff_hz = 0"));
        assert!(msg(ButterworthCoefficients::design(50.0, -1.0)).starts_with("cutoff_hz = -1"));
        assert!(msg(ButterworthCoefficients::design(50.0, f64::NAN)).starts_with("cutoff_hz = NaN"));
        assert!(msg(ButterworthCoefficients::design(0.0, 10.0)).starts_with("sample_hz = 0: the sample frequency must be positive"));
        assert!(msg(ButterworthCoefficients::design(-50.0, 10.0)).starts_with("sample_hz = -50"));
        assert!(msg(ButterworthCoefficients::design(f64::INFINITY, 10.0)).starts_with("sample_hz = inf"));
        assert!(Butterworth2::new(50.0, 25.0).is_err());
        for a in [0.0, -0.1, 1.5, f64::NAN] {
            let e = FirstOrderLowPass::new(a).unwrap_err().to_string();
            assert!(e.contains("alpha") && e.contains("(0, 1]"), "{e}");
        }
        assert!(FirstOrderLowPass::from_time_constant(0.0, 0.1).is_err());
        assert!(FirstOrderLowPass::from_time_constant(1.0, -0.1).is_err());
    }

    #[test]
    fn first_order_filter_is_eq_7_27() {
        let alpha = FirstOrderLowPass::SECTION_7_4_ALPHA_READING;
        let mut f = FirstOrderLowPass::new(alpha).unwrap();
        // y(n) = 1 − (1 − α)^(n+1) for a unit step from zero state
        for n in 0..60 {
            let y = f.step(1.0);
            let want = 1.0 - (1.0 - alpha).powi(n + 1);
            assert!((y - want).abs() < 1e-15, "n = {n}: {y} vs {want}");
        }
        // (its frequency response: glidefish::control::response)
        f.reset_to(3.0);
        assert_eq!(f.step(3.0), 3.0);
        // α = 1 − exp(−T/τ) from a time constant; T = τ·ln 2 halves the distance per sample
        let g = FirstOrderLowPass::from_time_constant(1.0, 2f64.ln()).unwrap();
        assert!((g.alpha() - 0.5).abs() < 1e-15);
        assert_eq!(FirstOrderLowPass::new(1.0).unwrap().step(0.7), 0.7);
    }
}
