//! The H∞ tracking design of Chapter 8 (issue 13, items 2 and 4): the printed weights give
//! γ = the feedthrough bound 0.1 whatever the (stable, strictly proper) plant; the low-pass
//! weights give a meaningful γ; the 11th-order controller and its balanced truncation.

use glidefish::dynamics::{Controls, Model};
use glidefish::lti::StateSpace;
use glidefish::tracking::design::{design, DesignError, DesignOptions};
use glidefish::tracking::plant::{spiral_plant, Coordinates, SpiralPlant, DEFAULT_OUTPUTS};
use glidefish::tracking::weights::{self, LowPassOptions};
use nalgebra::DMatrix;

fn grace() -> (glidefish::Vehicle, SpiralPlant) {
    let v = glidefish::vehicle::builtin::load("grace").unwrap();
    let model = Model::new(&v);
    let s = glidefish::equilibrium::spiral::solve(&model, Controls::new(0.030, 0.006, 45f64.to_radians()), None, &Default::default()).unwrap();
    let p = spiral_plant(&model, &s, &DEFAULT_OUTPUTS, Coordinates::BodyVelocity).unwrap();
    (v, p)
}

/// A seeded random stable, strictly proper plant with 8 states, 3 inputs, 3 outputs.
fn random_plant(seed: u64) -> StateSpace {
    let mut s = seed;
    let mut r = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let n = 8;
    let mut a = DMatrix::from_fn(n, n, |_, _| r());
    let shift = a.complex_eigenvalues().iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max) + 0.5;
    for i in 0..n {
        a[(i, i)] -= shift.max(0.0);
    }
    StateSpace::new(a, DMatrix::from_fn(n, 3, |_, _| r()), DMatrix::from_fn(3, n, |_, _| r()), DMatrix::zeros(3, 3)).unwrap()
}

#[test]
fn the_printed_weights_give_the_feedthrough_bound_0_1() {
    let (_, plant) = grace();
    let d = design(plant, weights::printed(), &DesignOptions::default()).unwrap();
    let g = d.synthesis.gamma;
    eprintln!("printed: γ = {g}, bracket {:?}, full ‖T_zw‖∞ = {:?}, reduced {:?}", d.synthesis.bracket, d.full.closed_loop_norm, d.reduced.closed_loop_norm);
    assert!((d.feedthrough_bound - 0.1).abs() < 1e-15);
    // within the iteration's tolerance of the bound, and built `backoff` above it (docs/lti.md)
    let opts = DesignOptions::default().hinf;
    let most = 0.1 * (1.0 + opts.tolerance) * (1.0 + opts.backoff);
    assert!(g >= 0.1 && g <= most, "γ = {g} (at most {most})");
    assert_eq!(d.full.controller.states(), 11, "8 plant states + 3 weight states");
    assert_eq!(d.reduced.controller.states(), 7);
    assert_eq!(d.hankel_singular_values.len(), 11);
    assert!(d.full.report.stable && d.reduced.report.stable);
    let full = d.full.closed_loop_norm.unwrap();
    assert!(full <= g * (1.0 + 1e-2), "‖T_zw‖∞ = {full} > γ = {g}");
    let reduced = d.reduced.closed_loop_norm.unwrap();
    assert!(reduced <= g * (1.0 + 1e-2), "reduced ‖T_zw‖∞ = {reduced}");
}

#[test]
fn the_printed_weights_give_0_1_for_a_random_plant_too() {
    let g = random_plant(7);
    assert!(g.is_stable().unwrap());
    let gp = weights::generalised_plant(&g, &weights::printed()).unwrap();
    let opts = glidefish::lti::HinfOptions::default();
    let s = glidefish::lti::hinfsyn(&gp, 3, 3, &opts).unwrap();
    eprintln!("random plant: γ = {}", s.gamma);
    // within the iteration's tolerance of the bound, and built `backoff` above it (docs/lti.md)
    let most = 0.1 * (1.0 + opts.tolerance) * (1.0 + opts.backoff);
    assert!(s.gamma >= 0.1 && s.gamma <= most, "γ = {} (at most {most})", s.gamma);
}

#[test]
fn the_low_pass_weights_give_a_meaningful_gamma() {
    let (v, plant) = grace();
    let w = weights::low_pass(&plant, &v.actuators, &LowPassOptions::default()).unwrap();
    let wb = w.low_pass.as_ref().unwrap().bandwidth;
    let d = design(plant, w, &DesignOptions::default()).unwrap();
    let g = d.synthesis.gamma;
    eprintln!(
        "low-pass: ω_b = {wb}, γ = {g}, full loop {:?}, reduced loop {:?}, HSV {:?}",
        d.full.report, d.reduced.report, d.hankel_singular_values
    );
    // python-control/slycot hinfsyn on the same generalised plant: γ = 0.76762
    assert!((g - 0.76762).abs() < 1e-2 * 0.76762, "γ = {g}");
    assert!((d.feedthrough_bound - 0.5).abs() < 1e-12, "1/M");
    assert!(d.full.report.stable);
    let bw = d.full.report.sensitivity_bandwidth.unwrap();
    assert!(bw > 0.1 * wb, "bandwidth {bw} vs ω_b {wb}");
}

#[test]
fn an_order_above_the_full_one_is_refused() {
    let (_, plant) = grace();
    let e = design(plant, weights::printed(), &DesignOptions { order: Some(12), ..Default::default() }).unwrap_err();
    assert!(matches!(e, DesignError::Order { order: 12, full: 11 }));
    assert!(e.is_input_error());
    assert_eq!(e.to_string(), "order 12: allowed 0 to 11 (the full controller's order)");
}
