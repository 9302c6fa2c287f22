//! H∞ output-feedback synthesis (`lti::hinfsyn`): published examples, a closed-form optimum,
//! the closed-loop bound on seeded random plants (checked by a dense frequency sweep that
//! does not use the library's norm), and each assumption violation by name.

use glidefish::lti::hinfsyn::hinfsyn_at;
use glidefish::lti::{hinfsyn, HinfAssumption, HinfOptions, LtiError, StateSpace};
use nalgebra::{dmatrix, DMatrix};

/// SLICOT's SB10FD documentation example (SLICOT-Reference doc/SB10FD.html, "Program
/// Data"): n = 6, m = 5, p = 5, ncon = 2, nmeas = 2, with D₁₁ ≠ 0 and D₂₂ ≠ 0.
fn slicot_example() -> StateSpace {
    let a = DMatrix::from_row_slice(6, 6, &[
        -1.0, 0.0, 4.0, 5.0, -3.0, -2.0, //
        -2.0, 4.0, -7.0, -2.0, 0.0, 3.0, //
        -6.0, 9.0, -5.0, 0.0, 2.0, -1.0, //
        -8.0, 4.0, 7.0, -1.0, -3.0, 0.0, //
        2.0, 5.0, 8.0, -9.0, 1.0, -4.0, //
        3.0, -5.0, 8.0, 0.0, 2.0, -6.0,
    ]);
    let b = DMatrix::from_row_slice(6, 5, &[
        -3.0, -4.0, -2.0, 1.0, 0.0, //
        2.0, 0.0, 1.0, -5.0, 2.0, //
        -5.0, -7.0, 0.0, 7.0, -2.0, //
        4.0, -6.0, 1.0, 1.0, -2.0, //
        -3.0, 9.0, -8.0, 0.0, 5.0, //
        1.0, -2.0, 3.0, -6.0, -2.0,
    ]);
    let c = DMatrix::from_row_slice(5, 6, &[
        1.0, -1.0, 2.0, -4.0, 0.0, -3.0, //
        -3.0, 0.0, 5.0, -1.0, 1.0, 1.0, //
        -7.0, 5.0, 0.0, -8.0, 2.0, -2.0, //
        9.0, -3.0, 4.0, 0.0, 3.0, 7.0, //
        0.0, 1.0, -2.0, 1.0, -6.0, -2.0,
    ]);
    let d = DMatrix::from_row_slice(5, 5, &[
        1.0, -2.0, -3.0, 0.0, 0.0, //
        0.0, 4.0, 0.0, 1.0, 0.0, //
        5.0, -3.0, -4.0, 0.0, 1.0, //
        0.0, 1.0, 0.0, 1.0, -3.0, //
        0.0, 0.0, 1.0, 7.0, 1.0,
    ]);
    StateSpace::new(a, b, c, d).unwrap()
}

/// The largest singular value of G(jω) on a dense logarithmic grid (independent of the
/// library's H∞ norm), refined by golden-section search around the best grid point.
fn sweep_norm(g: &StateSpace) -> f64 {
    let s = |w: f64| g.frequency_response(w).singular_values().max();
    let mut best = (s(0.0), 0.0);
    let k = 4000;
    for i in 0..=k {
        let w = 10f64.powf(-4.0 + 9.0 * i as f64 / k as f64);
        let v = s(w);
        if v > best.0 {
            best = (v, w);
        }
    }
    if best.1 > 0.0 {
        let (mut lo, mut hi) = (best.1 / 10f64.powf(9.0 / k as f64), best.1 * 10f64.powf(9.0 / k as f64));
        for _ in 0..80 {
            let m1 = lo + 0.382 * (hi - lo);
            let m2 = lo + 0.618 * (hi - lo);
            if s(m1) > s(m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        best.0 = best.0.max(s(0.5 * (lo + hi)));
    }
    best.0
}

#[test]
fn slicot_sb10fd_example_controller_at_gamma_15() {
    // SB10FD "Program Results" at γ = 15 (printed to 4 decimals)
    let ak = DMatrix::from_row_slice(6, 6, &[
        -2.8043, 14.7367, 4.6658, 8.1596, 0.0848, 2.5290, //
        4.6609, 3.2756, -3.5754, -2.8941, 0.2393, 8.2920, //
        -15.3127, 23.5592, -7.1229, 2.7599, 5.9775, -2.0285, //
        -22.0691, 16.4758, 12.5523, -16.3602, 4.4300, -3.3168, //
        30.6789, -3.9026, -1.3868, 26.2357, -8.8267, 10.4860, //
        -5.7429, 0.0577, 10.8216, -11.2275, 1.5074, -10.7244,
    ]);
    let bk = DMatrix::from_row_slice(6, 2, &[
        -0.1581, -0.0793, -0.9237, -0.5718, 0.7984, 0.6627, 0.1145, 0.1496, -0.6743, -0.2376, 0.0196, -0.7598,
    ]);
    let ck = DMatrix::from_row_slice(2, 6, &[
        -0.2480, -0.1713, -0.0880, 0.1534, 0.5016, -0.0730, //
        2.8810, -0.3658, 1.3007, 0.3945, 1.2244, 2.5690,
    ]);
    let dk = dmatrix![0.0554, 0.1334; -0.3195, 0.0333];
    let pole_re = [
        -0.10731e3, -0.66556e2, -0.38269e2, -0.38269e2, -0.20089e2, -0.62557e1, -0.62557e1, -0.32405e1, -0.32405e1, -0.17178e1,
        -0.41466e1, -0.76437e1,
    ];
    let syn = hinfsyn_at(&slicot_example(), 2, 2, 15.0, &HinfOptions::default()).unwrap();
    let k = &syn.controller;
    // SB10FD's controller state differs from ours by a change of coordinates (its formulas
    // of Petkov–Gu–Konstantinov 1998 place Z∞ differently), so compare what does not depend
    // on them: D_K, the transfer function K(jω) and the closed-loop poles. The printed
    // entries carry ±5e-5 of rounding, which moves K(jω) by up to ~1e-3 relative.
    assert!((k.d() - &dk).amax() <= 5.1e-5, "DK = {}", k.d());
    let printed = StateSpace::new(ak, bk, ck, dk).unwrap();
    for w in [0.0, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0] {
        let (ours, theirs) = (k.frequency_response(w), printed.frequency_response(w));
        let rel = (&ours - &theirs).norm() / theirs.norm();
        assert!(rel < 2e-3, "K(j{w}) differs by {rel:.2e} (relative)");
    }
    let mut ours: Vec<f64> = syn.closed_loop_poles.iter().map(|z| z.re).collect();
    let mut published = pole_re.to_vec();
    ours.sort_by(f64::total_cmp);
    published.sort_by(f64::total_cmp);
    for (o, p) in ours.iter().zip(&published) {
        assert!((o - p).abs() <= 5e-5 * p.abs().max(1.0), "closed-loop pole real part {o} vs SB10FD's {p}");
    }
    let norm = syn.closed_loop_norm.unwrap();
    assert!(norm < 15.0, "‖T_zw‖∞ = {norm}");
    eprintln!("SB10FD example at γ = 15: controller matches to 5e-5, ‖T_zw‖∞ = {norm:.6}");
}

#[test]
fn slicot_example_optimal_gamma() {
    // SB10AD (through python-control 0.10.2 / slycot 0.7.1 `hinfsyn`) on the same plant
    // gives γ = 10.184256361981983.
    let syn = hinfsyn(&slicot_example(), 2, 2, &HinfOptions::default()).unwrap();
    let rel = (syn.gamma - 10.184256361981983).abs() / 10.184256361981983;
    assert!(rel < 2e-4, "γ = {} ({} iterations)", syn.gamma, syn.iterations);
    let norm = syn.closed_loop_norm.unwrap();
    assert!(norm <= syn.gamma * (1.0 + 1e-6), "‖T_zw‖∞ = {norm} above γ = {}", syn.gamma);
    assert!(syn.bracket.lower < syn.gamma && syn.gamma - syn.bracket.lower <= 1e-4 * syn.gamma);
    assert!(syn.bracket.feedthrough_bound <= syn.bracket.lower);
    let sweep = sweep_norm(&syn.closed_loop);
    assert!(sweep <= norm * (1.0 + 1e-8) && sweep >= norm * (1.0 - 1e-6), "sweep {sweep} vs BBBS {norm}");
    eprintln!("SLICOT example: γ_opt = {:.8} in {} iterations, ‖T_zw‖∞ = {norm:.8}", syn.gamma, syn.iterations);
}

/// ẋ = ax + w₁ + u, z = (x, u), y = x + w₂. The Riccati equations of ZDG Thm 16.4 are both
/// 2aX − (1 − γ⁻²)X² + 1 = 0, so X∞ = Y∞ and the coupling condition ρ(X∞Y∞) = X∞² < γ² is
/// active at the optimum: X∞ = γ there, 2aγ − γ² + 2 = 0, γ_opt = a + √(a² + 2)
/// (√2 for the integrator a = 0; SB10AD gives 1.4142136, 2.7320508 and 0.7320508 for a = 0, 1, −1).
#[test]
fn scalar_problem_has_the_closed_form_optimum() {
    for a in [-1.0, 0.0, 1.0, 2.5] {
        let p = StateSpace::new(
            dmatrix![a],
            dmatrix![1.0, 0.0, 1.0],
            dmatrix![1.0; 0.0; 1.0],
            dmatrix![0.0, 0.0, 0.0; 0.0, 0.0, 1.0; 0.0, 1.0, 0.0],
        )
        .unwrap();
        let syn = hinfsyn(&p, 1, 1, &HinfOptions::default()).unwrap();
        let exact = a + (a * a + 2.0f64).sqrt();
        assert!(syn.gamma >= exact * (1.0 - 1e-9) && syn.gamma <= exact * (1.0 + 1.01e-4), "a = {a}: γ = {} vs {exact}", syn.gamma);
        assert!(syn.closed_loop_norm.unwrap() <= syn.gamma);
        assert!(syn.iterations <= 14, "a = {a}: {} iterations", syn.iterations);
    }
}

#[test]
fn python_control_test_example_controller() {
    // python-control's robust_test.py `testHinfsyn` (values from Octave, also SB10AD):
    // P = ss(-1, [1 1], [1; 1], [0 1; 1 0]) gives K = (-3, 1, -1, 0); the infimum γ is 0
    // (X∞ = Y∞ = 0 for every γ), so the returned γ is tiny.
    let p = StateSpace::new(dmatrix![-1.0], dmatrix![1.0, 1.0], dmatrix![1.0; 1.0], dmatrix![0.0, 1.0; 1.0, 0.0]).unwrap();
    let syn = hinfsyn(&p, 1, 1, &HinfOptions::default()).unwrap();
    let k = &syn.controller;
    assert!((k.a()[(0, 0)] + 3.0).abs() < 1e-9 && (k.b()[(0, 0)] - 1.0).abs() < 1e-9);
    assert!((k.c()[(0, 0)] + 1.0).abs() < 1e-9 && k.d()[(0, 0)].abs() < 1e-9, "{k:?}");
    assert!(syn.gamma < 1e-10, "γ = {}", syn.gamma);
    assert!(syn.closed_loop_norm.unwrap() < 1e-9);
}

/// xorshift64*: a small seeded generator for the random plants.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let v = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (v >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    fn matrix(&mut self, r: usize, c: usize) -> DMatrix<f64> {
        DMatrix::from_fn(r, c, |_, _| self.next())
    }
}

/// A random generalised plant: n states, (m1, m2) inputs, (p1, p2) outputs, D₁₁ and D₂₂ ≠ 0.
fn random_plant(rng: &mut Rng, n: usize, m1: usize, m2: usize, p1: usize, p2: usize) -> StateSpace {
    let a = rng.matrix(n, n) * 1.5;
    let b = rng.matrix(n, m1 + m2);
    let c = rng.matrix(p1 + p2, n);
    let mut d = rng.matrix(p1 + p2, m1 + m2) * 0.3;
    // make D12, D21 comfortably full rank
    for i in 0..m2.min(p1) {
        d[(p1 - 1 - i, m1 + i)] += 1.0;
    }
    for i in 0..p2.min(m1) {
        d[(p1 + i, m1 - 1 - i)] += 1.0;
    }
    StateSpace::new(a, b, c, d).unwrap()
}

#[test]
fn random_plants_give_stable_loops_below_gamma() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let shapes = [(2, 1, 1, 1, 1), (3, 2, 1, 2, 1), (4, 2, 2, 3, 1), (5, 3, 1, 2, 2), (6, 2, 2, 2, 2), (8, 3, 2, 3, 2), (10, 2, 1, 2, 1)];
    let mut count = 0;
    for (i, &(n, m1, m2, p1, p2)) in shapes.iter().cycle().take(21).enumerate() {
        let p = random_plant(&mut rng, n, m1, m2, p1, p2);
        let syn = match hinfsyn(&p, p2, m2, &HinfOptions::default()) {
            Ok(s) => s,
            Err(LtiError::HinfAssumption(a)) => {
                eprintln!("plant {i}: skipped, {a}");
                continue;
            }
            Err(e) => panic!("plant {i} (n = {n}): {e}"),
        };
        assert!(syn.closed_loop_poles.iter().all(|z| z.re < 0.0));
        let norm = syn.closed_loop_norm.unwrap();
        let sweep = sweep_norm(&syn.closed_loop);
        assert!(norm <= syn.gamma * (1.0 + 1e-2), "plant {i}: ‖T‖∞ = {norm} vs γ = {}", syn.gamma);
        assert!(sweep <= syn.gamma * (1.0 + 1e-2), "plant {i}: sweep {sweep} vs γ = {}", syn.gamma);
        assert!((sweep - norm).abs() <= 1e-5 * norm + 1e-12, "plant {i}: sweep {sweep} vs BBBS {norm}");
        // γ is near-optimal: 1% below it there is no controller
        let below = hinfsyn_at(&p, p2, m2, syn.bracket.lower * (1.0 - 1e-3), &HinfOptions::default());
        assert!(matches!(below, Err(LtiError::NoHinfController { .. })), "plant {i}: γ below the bracket is feasible");
        count += 1;
    }
    assert!(count >= 18, "only {count} of 21 random plants were admissible");
}

#[test]
fn each_assumption_violation_is_named() {
    let base = || {
        (
            dmatrix![-1.0, 1.0; 0.0, -2.0],
            dmatrix![1.0, 0.0, 1.0; 0.0, 1.0, 1.0],
            dmatrix![1.0, 0.0; 0.0, 0.0; 1.0, 1.0],
            dmatrix![0.0, 0.0, 0.0; 0.0, 0.0, 1.0; 0.0, 1.0, 0.0],
        )
    };
    let run = |a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>, d: DMatrix<f64>| {
        hinfsyn(&StateSpace::new(a, b, c, d).unwrap(), 1, 1, &HinfOptions::default())
    };
    let (a, b, c, d) = base();
    assert!(run(a, b, c, d).is_ok());

    // D12 = 0
    let (a, b, c, mut d) = base();
    d[(1, 2)] = 0.0;
    let e = run(a, b, c, d).unwrap_err();
    assert!(matches!(e, LtiError::HinfAssumption(HinfAssumption::D12FullColumnRank { .. })), "{e}");
    assert!(e.to_string().contains("D12 full column rank") && e.is_input_error(), "{e}");

    // D21 = 0
    let (a, b, c, mut d) = base();
    d[(2, 1)] = 0.0;
    let e = run(a, b, c, d).unwrap_err();
    assert!(matches!(e, LtiError::HinfAssumption(HinfAssumption::D21FullRowRank { .. })), "{e}");
    assert!(e.to_string().contains("D21 full row rank"), "{e}");

    // an unstable mode that u does not reach
    let (mut a, mut b, c, d) = base();
    a[(1, 1)] = 2.0;
    a[(0, 1)] = 0.0;
    b[(1, 2)] = 0.0;
    let e = run(a, b, c, d).unwrap_err();
    match &e {
        LtiError::HinfAssumption(HinfAssumption::Stabilisable { modes }) => assert!((modes[0].re - 2.0).abs() < 1e-12, "{modes:?}"),
        other => panic!("expected Stabilisable, got {other}"),
    }
    assert!(e.to_string().contains("(A, B2) stabilisable") && e.to_string().contains("2.000000"), "{e}");

    // an unstable mode that y does not see
    let (mut a, b, mut c, d) = base();
    a[(0, 0)] = 3.0;
    a[(0, 1)] = 0.0;
    c[(2, 0)] = 0.0;
    let e = run(a, b, c, d).unwrap_err();
    assert!(matches!(e, LtiError::HinfAssumption(HinfAssumption::Detectable { .. })), "{e}");
    assert!(e.to_string().contains("(C2, A) detectable"), "{e}");

    // [A − jωI, B2; C1, D12] loses rank at ω = 2: an undamped mode at ±2j that z does not see
    let a = dmatrix![0.0, 2.0, 0.0; -2.0, 0.0, 0.0; 0.0, 0.0, -1.0];
    let b = dmatrix![1.0, 1.0; 0.0, 1.0; 1.0, 1.0];
    let c = dmatrix![0.0, 0.0, 1.0; 0.0, 0.0, 0.0; 1.0, 0.0, 1.0];
    let d = dmatrix![0.0, 0.0; 0.0, 1.0; 1.0, 0.0];
    let e = hinfsyn(&StateSpace::new(a.clone(), b.clone(), c.clone(), d.clone()).unwrap(), 1, 1, &HinfOptions::default()).unwrap_err();
    assert!(matches!(e, LtiError::HinfAssumption(HinfAssumption::ControlZeroOnAxis { .. })), "{e}");
    assert!(e.to_string().contains("ω = 2.000000 rad/s"), "{e}");

    // dual: the undamped mode is not excited by w
    let e = hinfsyn(&StateSpace::new(a.transpose(), c.transpose(), b.transpose(), d.transpose()).unwrap(), 1, 1, &HinfOptions::default())
        .unwrap_err();
    assert!(matches!(e, LtiError::HinfAssumption(HinfAssumption::MeasurementZeroOnAxis { .. })), "{e}");
    assert!(e.to_string().contains("[A − jωI, B1; C2, D21] full row rank") && e.to_string().contains("ω = 2.000000"), "{e}");

    // partition out of range
    let (a, b, c, d) = base();
    let p = StateSpace::new(a, b, c, d).unwrap();
    let e = hinfsyn(&p, 3, 1, &HinfOptions::default()).unwrap_err();
    assert!(matches!(e, LtiError::OutOfRange { name: "n_meas", value: 3, .. }) && e.is_input_error(), "{e}");
    assert_eq!(e.to_string(), "n_meas = 3 is out of range: the plant has 3 outputs, so 1 ≤ n_meas ≤ 2 (at least one performance output must remain)");
    let e = hinfsyn(&p, 1, 0, &HinfOptions::default()).unwrap_err();
    assert!(matches!(e, LtiError::OutOfRange { name: "n_con", value: 0, .. }), "{e}");
}
