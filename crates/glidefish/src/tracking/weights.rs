//! The weights of the H∞ tracking design and the generalised plant, (8.43)–(8.48).
//!
//! The error weight W_e(s) is diagonal, one first-order filter per tracked output, in state
//! space ẋ_w = A_w x_w + B_w e, z_e = C_w x_w + D_w e (8.43)–(8.44); the control weight W_u is
//! static, z_u = W_u u. Two sets:
//!
//! - [`printed`]: §8.4's A_w = diag(−500, −100, −200), B_w = diag(9, 9, 9),
//!   C_w = diag(−1, −1, −1), D_w = diag(0.1, 0.1, 0.1), W_u = diag(0.2, 0.05, 0.2). Per channel
//!   W_e(s) = 0.1 − 9/(s + a): 0.082, 0.01 and 0.055 at DC, rising to 0.1 at high frequency,
//!   and never above 0.1. For a strictly proper plant the closed loop tends to D_w at high
//!   frequency whatever the controller, so γ ≥ ‖D_w‖ = 0.1; and the controller K = 0 already
//!   achieves ‖T_zw‖∞ = sup|W_e| = 0.1 on a stable plant. The optimum is the feedthrough
//!   bound, γ = 0.1, for any plant of this kind: γ says nothing about the plant or the loop.
//! - [`low_pass`]: a conventional mixed-sensitivity weight. Per channel
//!   W_e(s) = (s/M + ω_b)/(s + ω_b·A) with M = 2 (at most 6 dB of sensitivity peak), A = 10⁻³
//!   (at most 0.1 % steady error relative to the reference) and ω_b the wanted sensitivity
//!   bandwidth, by default 4× the magnitude of the plant's slowest pole (a loop four times
//!   faster than the open loop; see [`LowPassOptions`]). The signals are normalised so the
//!   channels are comparable: the reference of output i is measured in its typical range
//!   ([`typical_range`]: 5° for angles, 5 cm/s for speeds, 0.1 rad/s for rates), r = D_r r̃,
//!   z_e = W_e D_r⁻¹ e; and W_u = diag(1/half-range) of the vehicle's actuators, so
//!   |z_u| = 1 is a control deviation of the whole half range. Then γ < 1 means: the
//!   normalised sensitivity lies under 1/|W_e| (integral-like tracking below ω_b, peak ≤ M)
//!   while a typical reference uses less than the actuator half range.
//!
//! The generalised plant (8.45)–(8.48) has inputs (w = r̃, u), outputs (z = (z_e, z_u),
//! η = r − y) and states (x_p, x_w); its last p outputs are the measurements and its last 3
//! inputs the controls, as [`crate::lti`]'s H∞ synthesis expects.

use nalgebra::DMatrix;

use super::plant::{Output, SpiralPlant};
use crate::lti::{LtiError, StateSpace};
use crate::vehicle::Actuators;

/// Which weights.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum WeightKind {
    /// The dissertation's (§8.4).
    Printed,
    /// The conventional low-pass error weight of [`low_pass`].
    LowPass,
}

/// The parameters of the low-pass weight as chosen.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LowPassChoice {
    /// High-frequency gain 1/M: M bounds the sensitivity peak.
    pub peak: f64,
    /// DC gain ratio A: |S(0)| ≲ γ·A.
    pub dc: f64,
    /// ω_b (rad/s): where |W_e| crosses 1.
    pub bandwidth: f64,
    /// The typical range of each output (SI), D_r.
    pub output_ranges: Vec<f64>,
    /// Half the actuator range of (r_p1, m0, δ) (SI): W_u = diag(1/half-range).
    pub actuator_half_ranges: [f64; 3],
}

/// A set of weights.
#[derive(Debug, Clone, PartialEq)]
pub struct Weights {
    pub kind: WeightKind,
    /// W_e(s), p×p and diagonal, with A_w, B_w, C_w, D_w of (8.43)–(8.44).
    pub error: StateSpace,
    /// W_u (static, 3×3).
    pub control: DMatrix<f64>,
    /// D_r: the reference r = D_r r̃ (all 1 for the printed weights).
    pub reference_scale: Vec<f64>,
    /// The low-pass parameters ([`WeightKind::LowPass`] only).
    pub low_pass: Option<LowPassChoice>,
}

impl Weights {
    /// Number of error channels (tracked outputs).
    pub fn channels(&self) -> usize {
        self.error.outputs()
    }
}

/// Why the weights or the generalised plant could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WeightError {
    #[error("the {kind} weights have {weights} error channels but the plant has {outputs} outputs{}", if *kind == "printed" { " (the printed weights are for the outputs phi, theta, v1)" } else { "" })]
    ChannelMismatch { kind: &'static str, weights: usize, outputs: usize },
    #[error("the control weight W_u is {rows}×{cols} but the plant has {inputs} inputs")]
    ControlMismatch { rows: usize, cols: usize, inputs: usize },
    #[error("{name} = {value}: allowed {allowed}")]
    InvalidOption { name: &'static str, value: f64, allowed: &'static str },
    /// The actuator range of a control is empty (min ≥ max).
    #[error("the actuator range of {control} is empty ([{min}, {max}] in SI)")]
    EmptyActuatorRange { control: &'static str, min: f64, max: f64 },
    #[error("the plant has no stable pole to set the bandwidth from; give ω_b")]
    NoBandwidth,
    #[error(transparent)]
    Lti(#[from] LtiError),
}

/// A diagonal first-order weight: channel i is c_i/(s − a_i)·b_i + d_i (a_i < 0).
pub fn diagonal_weight(a: &[f64], b: &[f64], c: &[f64], d: &[f64]) -> Result<StateSpace, LtiError> {
    let diag = |x: &[f64]| DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(x));
    StateSpace::new(diag(a), diag(b), diag(c), diag(d))
}

/// The printed weights of §8.4 (three channels: φ, θ, v1).
pub fn printed() -> Weights {
    let error = diagonal_weight(&[-500.0, -100.0, -200.0], &[9.0; 3], &[-1.0; 3], &[0.1; 3]).expect("finite, consistent");
    Weights {
        kind: WeightKind::Printed,
        error,
        control: DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&[0.2, 0.05, 0.2])),
        reference_scale: vec![1.0; 3],
        low_pass: None,
    }
}

/// The typical range of an output, its normalisation in the low-pass design: 5° for
/// angles, 5 cm/s for speeds, 0.1 rad/s for rates.
pub fn typical_range(o: Output) -> f64 {
    match o.unit() {
        "rad" => 5f64.to_radians(),
        "m/s" => 0.05,
        _ => 0.1,
    }
}

/// Options of [`low_pass`].
#[derive(Debug, Clone, PartialEq)]
pub struct LowPassOptions {
    /// M (> 1): the high-frequency gain of W_e is 1/M.
    pub peak: f64,
    /// A (0 < A < 1): the DC gain of W_e is 1/A.
    pub dc: f64,
    /// ω_b (rad/s); `None`: [`BANDWIDTH_FACTOR`] × the magnitude of the plant's slowest pole.
    pub bandwidth: Option<f64>,
}

/// The default ω_b is this many times the magnitude of the slowest stable pole of the plant.
pub const BANDWIDTH_FACTOR: f64 = 4.0;

impl Default for LowPassOptions {
    fn default() -> Self {
        LowPassOptions { peak: 2.0, dc: 1e-3, bandwidth: None }
    }
}

/// The conventional low-pass weights for `plant`, W_u from the actuator ranges (see the
/// module documentation for the choice).
pub fn low_pass(plant: &SpiralPlant, actuators: &Actuators, opts: &LowPassOptions) -> Result<Weights, WeightError> {
    if !(opts.peak > 1.0 && opts.peak.is_finite()) {
        return Err(WeightError::InvalidOption { name: "peak M", value: opts.peak, allowed: "finite and above 1" });
    }
    if !(opts.dc > 0.0 && opts.dc < 1.0) {
        return Err(WeightError::InvalidOption { name: "DC ratio A", value: opts.dc, allowed: "between 0 and 1 (exclusive)" });
    }
    let wb = match opts.bandwidth {
        Some(w) if w > 0.0 && w.is_finite() => w,
        Some(w) => return Err(WeightError::InvalidOption { name: "bandwidth ω_b", value: w, allowed: "positive and finite (rad/s)" }),
        None => {
            let slowest = plant.system.poles()?.iter().filter(|z| z.re < 0.0).map(|z| z.norm()).fold(f64::INFINITY, f64::min);
            if !slowest.is_finite() {
                return Err(WeightError::NoBandwidth);
            }
            BANDWIDTH_FACTOR * slowest
        }
    };
    let ranges: Vec<f64> = plant.outputs.iter().map(|o| typical_range(*o)).collect();
    let p = ranges.len();
    // (s/M + ω_b)/(s + ω_b A) = 1/M + ω_b (1 − A/M)/(s + ω_b A), on the normalised error e/range
    let a = vec![-wb * opts.dc; p];
    let b = vec![1.0; p];
    let c: Vec<f64> = ranges.iter().map(|r| wb * (1.0 - opts.dc / opts.peak) / r).collect();
    let d: Vec<f64> = ranges.iter().map(|r| 1.0 / (opts.peak * r)).collect();
    let error = diagonal_weight(&a, &b, &c, &d)?;
    let half = |name: &'static str, a: &crate::vehicle::Actuator| {
        if a.max > a.min {
            Ok(0.5 * (a.max - a.min))
        } else {
            Err(WeightError::EmptyActuatorRange { control: name, min: a.min, max: a.max })
        }
    };
    let halves = [half("r_p1", &actuators.r_p1)?, half("m0", &actuators.m0)?, half("tail", &actuators.tail)?];
    Ok(Weights {
        kind: WeightKind::LowPass,
        error,
        control: DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(3, halves.iter().map(|h| 1.0 / h))),
        reference_scale: ranges.clone(),
        low_pass: Some(LowPassChoice { peak: opts.peak, dc: opts.dc, bandwidth: wb, output_ranges: ranges, actuator_half_ranges: halves }),
    })
}

/// The generalised plant (8.45)–(8.48) of the plant G = (A_p, B_p, C_p, D_p) and the weights:
///
/// ```text
/// ẋ_p = A_p x_p                    + B_p u
/// ẋ_w = −B_w C_p x_p + A_w x_w + B_w D_r r̃ − B_w D_p u
/// z_e = −D_w C_p x_p + C_w x_w + D_w D_r r̃ − D_w D_p u
/// z_u =                                       W_u u
/// η   = −C_p x_p              +     D_r r̃ −     D_p u        (η = r − y)
/// ```
///
/// Inputs (r̃ (p), u (m)), outputs (z_e (p), z_u (rows of W_u), η (p)), states (x_p, x_w).
pub fn generalised_plant(plant: &StateSpace, w: &Weights) -> Result<StateSpace, WeightError> {
    let (n, m, p) = (plant.states(), plant.inputs(), plant.outputs());
    let kind = match w.kind {
        WeightKind::Printed => "printed",
        WeightKind::LowPass => "low-pass",
    };
    if w.error.inputs() != p || w.error.outputs() != p || w.reference_scale.len() != p {
        return Err(WeightError::ChannelMismatch { kind, weights: w.error.outputs(), outputs: p });
    }
    if w.control.ncols() != m {
        return Err(WeightError::ControlMismatch { rows: w.control.nrows(), cols: w.control.ncols(), inputs: m });
    }
    let q = w.control.nrows();
    let nw = w.error.states();
    let (ap, bp, cp, dp) = (plant.a(), plant.b(), plant.c(), plant.d());
    let (aw, bw, cw, dw) = (w.error.a(), w.error.b(), w.error.c(), w.error.d());
    let dr = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&w.reference_scale));
    let nt = n + nw;
    let (ni, no) = (p + m, p + q + p);
    let mut a = DMatrix::zeros(nt, nt);
    a.view_mut((0, 0), (n, n)).copy_from(ap);
    a.view_mut((n, 0), (nw, n)).copy_from(&(-bw * cp));
    a.view_mut((n, n), (nw, nw)).copy_from(aw);
    let mut b = DMatrix::zeros(nt, ni);
    b.view_mut((0, p), (n, m)).copy_from(bp);
    b.view_mut((n, 0), (nw, p)).copy_from(&(bw * &dr));
    b.view_mut((n, p), (nw, m)).copy_from(&(-bw * dp));
    let mut c = DMatrix::zeros(no, nt);
    c.view_mut((0, 0), (p, n)).copy_from(&(-dw * cp));
    c.view_mut((0, n), (p, nw)).copy_from(cw);
    c.view_mut((p + q, 0), (p, n)).copy_from(&(-cp));
    let mut d = DMatrix::zeros(no, ni);
    d.view_mut((0, 0), (p, p)).copy_from(&(dw * &dr));
    d.view_mut((0, p), (p, m)).copy_from(&(-dw * dp));
    d.view_mut((p, p), (q, m)).copy_from(&w.control);
    d.view_mut((p + q, 0), (p, p)).copy_from(&dr);
    d.view_mut((p + q, p), (p, m)).copy_from(&(-dp));
    Ok(StateSpace::new(a, b, c, d)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    fn random_plant(n: usize, m: usize, p: usize, seed: u64) -> StateSpace {
        // a small LCG: reproducible, no dependency
        let mut s = seed;
        let mut r = move || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut a = DMatrix::from_fn(n, n, |_, _| r());
        for i in 0..n {
            a[(i, i)] -= 3.0;
        }
        StateSpace::new(a, DMatrix::from_fn(n, m, |_, _| r()), DMatrix::from_fn(p, n, |_, _| r()), DMatrix::from_fn(p, m, |_, _| 0.3 * r())).unwrap()
    }

    #[test]
    fn the_printed_error_weight_is_0_1_minus_9_over_s_plus_a() {
        let w = printed();
        for (i, a) in [500.0, 100.0, 200.0].into_iter().enumerate() {
            for om in [0.0, 1.0, 50.0, 1e4] {
                let s = Complex::new(0.0, om);
                let want = Complex::new(0.1, 0.0) - Complex::new(9.0, 0.0) / (s + a);
                let got = w.error.frequency_response(om)[(i, i)];
                assert!((got - want).norm() < 1e-14, "channel {i}, ω = {om}: {got} vs {want}");
                assert!(got.norm() <= 0.1 + 1e-15);
            }
        }
        assert_eq!(w.error.frequency_response(3.0)[(0, 1)], Complex::new(0.0, 0.0));
    }

    /// The block matrices of (8.45)–(8.48) against the transfer-function algebra
    /// z_e = W_e(D_r r̃ − G u), z_u = W_u u, η = D_r r̃ − G u, at a few frequencies.
    #[test]
    fn the_generalised_plant_is_the_weighted_interconnection() {
        for (seed, weights) in [(1, printed()), (2, printed())] {
            let g = random_plant(5, 3, 3, seed);
            let mut w = weights;
            if seed == 2 {
                w.reference_scale = vec![0.5, 2.0, 0.1];
            }
            let pg = generalised_plant(&g, &w).unwrap();
            assert_eq!((pg.states(), pg.inputs(), pg.outputs()), (8, 6, 9));
            for om in [0.0, 0.3, 2.0, 40.0] {
                let big = pg.frequency_response(om);
                let (gg, we) = (g.frequency_response(om), w.error.frequency_response(om));
                let dr = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&w.reference_scale)).map(|x| Complex::new(x, 0.0));
                let wu = w.control.map(|x| Complex::new(x, 0.0));
                let blocks: [(usize, usize, DMatrix<Complex<f64>>); 6] = [
                    (0, 0, &we * &dr),
                    (0, 3, -(&we * &gg)),
                    (3, 0, DMatrix::zeros(3, 3)),
                    (3, 3, wu),
                    (6, 0, dr.clone()),
                    (6, 3, -gg.clone()),
                ];
                for (r0, c0, want) in blocks {
                    let got = big.view((r0, c0), (3, 3)).into_owned();
                    let err = (&got - &want).map(|z| z.norm()).max();
                    assert!(err < 1e-12 * (1.0 + want.map(|z| z.norm()).max()), "seed {seed}, ω = {om}, block ({r0}, {c0}): {err:e}");
                }
            }
        }
    }

    #[test]
    fn the_low_pass_weight_follows_the_plant_and_the_actuators() {
        use crate::dynamics::{Controls, Model};
        use crate::tracking::plant::{spiral_plant, Coordinates, DEFAULT_OUTPUTS};
        let v = crate::vehicle::builtin::load("grace").unwrap();
        let model = Model::new(&v);
        let s = crate::equilibrium::spiral::solve(&model, Controls::new(0.030, 0.006, 45f64.to_radians()), None, &Default::default()).unwrap();
        let plant = spiral_plant(&model, &s, &DEFAULT_OUTPUTS, Coordinates::BodyVelocity).unwrap();
        let w = low_pass(&plant, &v.actuators, &LowPassOptions::default()).unwrap();
        let lp = w.low_pass.clone().unwrap();
        // ω_b = 4 × the slowest pole (−0.0932 1/s at this spiral)
        let slowest = plant.system.poles().unwrap().iter().map(|z| z.norm()).fold(f64::INFINITY, f64::min);
        assert!((lp.bandwidth - 4.0 * slowest).abs() < 1e-12 && (slowest - 0.0932).abs() < 1e-3, "{slowest}");
        // grace: r_p1 ±2 cm, m0 ±100 g, tail ±60°
        assert_eq!(lp.actuator_half_ranges, [0.02, 0.1, 60f64.to_radians()]);
        assert!((w.control[(0, 0)] - 50.0).abs() < 1e-12 && (w.control[(1, 1)] - 10.0).abs() < 1e-12);
        for (i, r) in [5f64.to_radians(), 5f64.to_radians(), 0.05].into_iter().enumerate() {
            let at = |om: f64| w.error.frequency_response(om)[(i, i)].norm() * r;
            assert!((at(0.0) - 1e3).abs() < 1e-9, "DC gain 1/A");
            assert!((at(1e9) - 0.5).abs() < 1e-6, "high-frequency gain 1/M");
            // |W_e(jω_b)| ≈ 1 (exactly √((1 + 1/M²)/(1 + A²)))
            assert!((at(lp.bandwidth) - (1.25f64 / (1.0 + 1e-6)).sqrt()).abs() < 1e-9, "{}", at(lp.bandwidth));
        }
        assert!(matches!(
            low_pass(&plant, &v.actuators, &LowPassOptions { peak: 0.5, ..Default::default() }),
            Err(WeightError::InvalidOption { name: "peak M", .. })
        ));
    }

    #[test]
    fn mismatched_weights_are_named() {
        let g = random_plant(4, 3, 2, 3);
        let e = generalised_plant(&g, &printed()).unwrap_err();
        assert_eq!(e.to_string(), "the printed weights have 3 error channels but the plant has 2 outputs (the printed weights are for the outputs phi, theta, v1)");
        let g = random_plant(4, 2, 3, 4);
        assert!(matches!(generalised_plant(&g, &printed()), Err(WeightError::ControlMismatch { rows: 3, cols: 3, inputs: 2 })));
    }
}
