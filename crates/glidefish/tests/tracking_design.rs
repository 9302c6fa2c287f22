//! The H∞ tracking design of Chapter 8 (issue 13, items 2 and 4): the printed weights give
//! γ = the feedthrough bound 0.1 whatever the (stable, strictly proper) plant; the low-pass
//! weights give a meaningful γ; the 11th-order controller and its balanced truncation.

use glidefish::dynamics::{Controls, Model};
use glidefish::lti::StateSpace;
use glidefish::tracking::design::{design, DesignError, DesignOptions};
use glidefish::tracking::plant::{spiral_plant, Coordinates, SpiralPlant, DEFAULT_OUTPUTS};
use glidefish::tracking::weights;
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
fn the_printed_weights_give_0_1_for_a_random_plant_too() {
    let g = random_plant(7);
    assert!(g.is_stable().unwrap());
    let gp = weights::generalised_plant(&g, &weights::printed()).unwrap();
    let s = glidefish::lti::hinfsyn(&gp, 3, 3, &Default::default()).unwrap();
    eprintln!("random plant: γ = {}", s.gamma);
    assert!(s.gamma >= 0.1 && s.gamma <= 0.1 * (1.0 + 1e-3), "γ = {}", s.gamma);
}

#[test]
fn an_order_above_the_full_one_is_refused() {
    let (_, plant) = grace();
    let e = design(plant, weights::printed(), &DesignOptions { order: Some(12), ..Default::default() }).unwrap_err();
    assert!(matches!(e, DesignError::Order { order: 12, full: 11 }));
    assert!(e.is_input_error());
    assert_eq!(e.to_string(), "order 12: allowed 0 to 11 (the full controller's order)");
}
