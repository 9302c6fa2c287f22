//! The printed design of §8.4 on Grace itself: the generalised plant's exogenous input r is
//! measured exactly (η = r − y, D₂₁ = I), so the Y∞ Riccati equation's constant term cancels
//! to rounding and its stabilising solution is Y∞ = 0. The H∞ Riccati solver judged that
//! solution against ‖Q‖ alone and refused it at every γ (relative residual 0.69, "no H∞
//! controller achieves γ = 2e15"); python-control/slycot `hinfsyn` finds γ = 0.1000000007 on
//! the same plant. The tolerance: the γ-iteration stops at 1e-4 relative above the bound.

use glidefish::dynamics::{Controls, Model};
use glidefish::tracking::plant::{spiral_plant, Coordinates, DEFAULT_OUTPUTS};
use glidefish::tracking::weights;

#[test]
fn the_printed_weights_on_grace_give_the_feedthrough_bound() {
    let v = glidefish::vehicle::builtin::load("grace").unwrap();
    let model = Model::new(&v);
    let s = glidefish::equilibrium::spiral::solve(&model, Controls::new(0.030, 0.006, 45f64.to_radians()), None, &Default::default()).unwrap();
    let p = spiral_plant(&model, &s, &DEFAULT_OUTPUTS, Coordinates::BodyVelocity).unwrap();
    let gp = weights::generalised_plant(&p.system, &weights::printed()).unwrap();
    let syn = glidefish::lti::hinfsyn(&gp, 3, 3, &Default::default()).unwrap();
    assert_eq!(syn.controller.states(), 11);
    assert!(syn.gamma >= 0.1 && syn.gamma <= 0.1 * (1.0 + 1e-4), "γ = {}", syn.gamma);
}
