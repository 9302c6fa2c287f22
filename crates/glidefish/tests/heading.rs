//! Chapter 7 (issue 12, in progress): the relative degree of the yaw output in the tail
//! angle, by AD on the generic model (7.4)–(7.7), at Grace's glide of §7.4 (m0 = 40 g,
//! r_p1 = 5 mm, δ = 0).

use glidefish::dynamics::{state_from_euler, Controls, Model};
use glidefish::equilibrium::{glide, NewtonOptions};
use glidefish::heading::relative_degree::yaw_relative_degree;
use glidefish::vehicle::builtin;

#[test]
fn the_yaw_has_relative_degree_two_in_the_tail_angle() {
    let v = builtin::load("grace").unwrap();
    let m = Model::new(&v);
    let u = Controls::new(0.040, 0.005, 0.0);
    let g = glide::solve(&m, u, None, &NewtonOptions::default()).unwrap();
    // at the glide, heading 30° (the value does not matter: ψ is cyclic)
    let psi = 30f64.to_radians();
    let x = state_from_euler([0.0; 3], 0.0, g.theta, psi, [g.speed * g.alpha.cos(), 0.0, g.speed * g.alpha.sin()], [0.0; 3]);
    let r = yaw_relative_degree(&m, &x, &u);
    assert_eq!(r.lg_h, 0.0, "{r:?}");
    assert!(r.lf_h.abs() < 1e-12, "a straight glide does not turn: {r:?}");
    assert_eq!(r.degree, Some(2), "{r:?}");
    // independently: ψ̇ = (sinφ ω2 + cosφ ω3)/cosθ, so at φ = 0, ω = 0 the tail enters ψ̈ only
    // through ω̇3: L_g L_f h = (∂ω̇3/∂δ)/cosθ
    let (_, ju) = m.jacobian_controls(&x, &u);
    let want = ju[(12, 2)] / g.theta.cos();
    assert!((r.lg_lf_h - want).abs() <= 1e-12 * want.abs(), "{} vs {want}", r.lg_lf_h);
    assert!(r.lg_lf_h.abs() > 1e-3, "{r:?}");
    eprintln!("Grace glide θ = {:.4}°, V = {:.4} m/s: L_g h = {}, L_g L_f h = {:.6e} 1/s² per rad", g.theta.to_degrees(), g.speed, r.lg_h, r.lg_lf_h);
}

#[test]
fn in_a_turn_the_lie_derivatives_follow_the_euler_kinematics() {
    // rolled and turning: ψ̇ = (sinφ ω2 + cosφ ω3)/cosθ and ∂ψ̈/∂δ = (sinφ ∂ω̇2/∂δ + cosφ ∂ω̇3/∂δ)/cosθ
    let v = builtin::load("grace").unwrap();
    let m = Model::new(&v);
    let u = Controls::new(0.040, 0.005, 10f64.to_radians());
    let (phi, theta) = (-0.2f64, -0.5f64);
    let w = [0.01, -0.02, 0.05];
    let x = state_from_euler([0.0; 3], phi, theta, 0.3, [0.3, 0.01, 0.02], w);
    let r = yaw_relative_degree(&m, &x, &u);
    let psid = (phi.sin() * w[1] + phi.cos() * w[2]) / theta.cos();
    assert!((r.lf_h - psid).abs() < 1e-14, "{} vs {psid}", r.lf_h);
    let (_, ju) = m.jacobian_controls(&x, &u);
    let want = (phi.sin() * ju[(11, 2)] + phi.cos() * ju[(12, 2)]) / theta.cos();
    assert!((r.lg_lf_h - want).abs() <= 1e-12 * want.abs(), "{} vs {want}", r.lg_lf_h);
    assert_eq!(r.degree, Some(2));
}
