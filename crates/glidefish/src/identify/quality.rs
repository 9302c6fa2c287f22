//! Whether a converged fit is consistent with the stated uncertainties: the χ² test (the
//! upper-tail probability of χ² with m − n degrees of freedom) and a runs test on the signs of
//! each output's normalised residuals in row order (too few runs: a systematic pattern the
//! model does not follow). Levenberg–Marquardt converging says the minimum was found, not
//! that the model explains the data; this says the second.

use super::fit::Fit;
use super::observation::Output;

/// Below this χ² upper-tail probability the fit is poor: the residuals are larger than the
/// stated σ allow (σ understated, or the model cannot follow the data).
pub const POOR_FIT_P: f64 = 1e-3;

/// A runs test below this z-score (too few sign changes) is a systematic residual pattern.
pub const RUNS_Z: f64 = -3.0;

/// The fewest residuals of one output the runs test is done on.
pub const RUNS_MIN: usize = 10;

/// The verdict on a fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Verdict {
    /// χ² and the residual pattern agree with the stated σ.
    Consistent,
    /// χ² or the residual pattern does not ([`FitQuality::reasons`]).
    PoorFit,
    /// No degrees of freedom: nothing to test.
    NotAssessable,
}

/// Why a fit is poor.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "test", rename_all = "snake_case"))]
pub enum Reason {
    /// P(χ²_ν ≥ χ²) below [`POOR_FIT_P`].
    ChiSquare { chi_square: f64, degrees_of_freedom: usize, p_value: f64 },
    /// Too few sign runs in one output's residuals (row order); the output by name.
    Runs { output: &'static str, residuals: usize, runs: usize, expected: f64, z: f64 },
}

impl std::fmt::Display for Reason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Reason::ChiSquare { chi_square, degrees_of_freedom, p_value } => write!(
                f,
                "chi-square {chi_square:.4e} over {degrees_of_freedom} degrees of freedom (reduced {:.3e}) has probability {p_value:.1e} if the residuals had the stated σ (limit {POOR_FIT_P:e}): σ understated, or the model cannot follow the data",
                chi_square / *degrees_of_freedom as f64
            ),
            Reason::Runs { output, residuals, runs, expected, z } => write!(
                f,
                "the {residuals} residuals of {output} change sign in {runs} runs where {expected:.1} are expected (z = {z:.1}, limit {RUNS_Z}): a systematic pattern along the rows"
            ),
        }
    }
}

/// The assessment of a fit.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FitQuality {
    pub verdict: Verdict,
    /// P(χ²_ν ≥ χ²), `None` without degrees of freedom.
    pub chi_square_p_value: Option<f64>,
    pub reasons: Vec<Reason>,
}

/// Assess `fit` ([`Verdict`]).
pub fn assess(fit: &Fit) -> FitQuality {
    let nu = fit.degrees_of_freedom;
    if nu == 0 || !fit.chi_square.is_finite() {
        return FitQuality { verdict: Verdict::NotAssessable, chi_square_p_value: None, reasons: vec![] };
    }
    let p = chi_square_upper_tail(fit.chi_square, nu as f64);
    let mut reasons = Vec::new();
    if p < POOR_FIT_P {
        reasons.push(Reason::ChiSquare { chi_square: fit.chi_square, degrees_of_freedom: nu, p_value: p });
    }
    // runs of one sign, per output, in row order
    let mut outputs: Vec<Output> = Vec::new();
    for r in &fit.residuals {
        if !outputs.contains(&r.output) {
            outputs.push(r.output);
        }
    }
    for out in outputs {
        let signs: Vec<bool> = fit.residuals.iter().filter(|r| r.output == out && r.normalised != 0.0).map(|r| r.normalised > 0.0).collect();
        if let Some((runs, expected, z)) = runs_test(&signs) {
            if z < RUNS_Z {
                reasons.push(Reason::Runs { output: out.name(), residuals: signs.len(), runs, expected, z });
            }
        }
    }
    let verdict = if reasons.is_empty() { Verdict::Consistent } else { Verdict::PoorFit };
    FitQuality { verdict, chi_square_p_value: Some(p), reasons }
}

/// The Wald–Wolfowitz runs test on a sign sequence: (runs, expected runs, z), when the
/// sequence has at least [`RUNS_MIN`] entries of both signs.
pub fn runs_test(signs: &[bool]) -> Option<(usize, f64, f64)> {
    let n = signs.len();
    let pos = signs.iter().filter(|&&s| s).count() as f64;
    let neg = n as f64 - pos;
    if n < RUNS_MIN || pos == 0.0 || neg == 0.0 {
        return None;
    }
    let runs = 1 + signs.windows(2).filter(|w| w[0] != w[1]).count();
    let nf = n as f64;
    let mean = 2.0 * pos * neg / nf + 1.0;
    let var = 2.0 * pos * neg * (2.0 * pos * neg - nf) / (nf * nf * (nf - 1.0));
    if !(var > 0.0) {
        return None;
    }
    Some((runs, mean, (runs as f64 - mean) / var.sqrt()))
}

/// P(χ²_ν ≥ x): the regularised upper incomplete gamma function Q(ν/2, x/2).
pub fn chi_square_upper_tail(x: f64, nu: f64) -> f64 {
    if !(x > 0.0) {
        return 1.0;
    }
    gamma_q(0.5 * nu, 0.5 * x)
}

/// Q(a, x) = Γ(a, x)/Γ(a), by the series of P for x < a + 1 and Lentz's continued fraction
/// otherwise (Numerical Recipes §6.2), to relative 1e-14.
fn gamma_q(a: f64, x: f64) -> f64 {
    let ln_front = a * x.ln() - x - ln_gamma(a);
    if x < a + 1.0 {
        let (mut sum, mut term, mut ap) = (1.0 / a, 1.0 / a, a);
        for _ in 0..10_000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-15 {
                break;
            }
        }
        (1.0 - sum * ln_front.exp()).clamp(0.0, 1.0)
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-15 {
                break;
            }
        }
        (ln_front.exp() * h).clamp(0.0, 1.0)
    }
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, 9 terms; relative error below 1e-14).
fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // reflection
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, &c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Tabulated values (Abramowitz & Stegun Table 26.8 / any χ² table): P(χ²_1 ≥ 3.841) =
    /// 0.05, P(χ²_10 ≥ 23.209) = 0.01, P(χ²_100 ≥ 100) = 0.4812; the tables print 4 digits, so
    /// the tolerance is half a unit of the 4th (5e-5 relative to the table's rounding of x).
    #[test]
    fn chi_square_tail_matches_tables() {
        assert!((chi_square_upper_tail(3.841_458_820_694_124, 1.0) - 0.05).abs() < 1e-10);
        assert!((chi_square_upper_tail(23.209_251_158_954_36, 10.0) - 0.01).abs() < 1e-10);
        assert!((chi_square_upper_tail(100.0, 100.0) - 0.4812).abs() < 5e-5);
        // ν = 2: Q = exp(−x/2) exactly
        assert!((chi_square_upper_tail(7.0, 2.0) - (-3.5f64).exp()).abs() < 1e-14);
        assert_eq!(chi_square_upper_tail(8.8e7 * 50.0, 50.0), 0.0);
        // ln Γ(5) = ln 24, ln Γ(0.5) = ln √π
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-13);
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-13);
    }

    #[test]
    fn runs_test_sees_a_trend_and_not_alternation() {
        // 10 positive then 10 negative: 2 runs of an expected 11
        let trend: Vec<bool> = (0..20).map(|i| i < 10).collect();
        let (runs, mean, z) = runs_test(&trend).unwrap();
        assert_eq!(runs, 2);
        assert!((mean - 11.0).abs() < 1e-12);
        assert!(z < RUNS_Z, "{z}");
        let alternating: Vec<bool> = (0..20).map(|i| i % 2 == 0).collect();
        assert!(runs_test(&alternating).unwrap().2 > 0.0);
        assert!(runs_test(&[true; 5]).is_none());
    }
}
