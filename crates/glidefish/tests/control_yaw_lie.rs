//! The model's Lie derivatives for the equivalent-control heading law (7.17), by AD, against
//! finite differences of the Euler kinematics along the field, on Grace (m0 = 40 g,
//! r_p1 = 5 mm, §7.4).

use glidefish::control::heading::{equivalent_control, YawLieDerivatives};
use glidefish::control::yaw_lie::ModelYawLie;
use glidefish::dynamics::{state_from_euler, Controls, Model};
use glidefish::vehicle::builtin;

fn euler_yaw_rate(m: &Model, x: &[f64; 9], tail: f64, h: f64) -> f64 {
    // ψ̇ by (7.4) at the state moved by h along the field
    let s = state_from_euler([0.0; 3], x[0], x[1], x[2], [x[3], x[4], x[5]], [x[6], x[7], x[8]]);
    let f = m.field(&s, &Controls::new(0.040, 0.005, tail));
    let moved = s + f * h;
    let d = glidefish::dynamics::derived(&moved);
    let w = [moved[10], moved[11], moved[12]];
    (d.phi.sin() * w[1] + d.phi.cos() * w[2]) / d.theta.cos()
}

#[test]
fn yaw_acceleration_and_the_equivalent_control() {
    let v = builtin::load("grace").unwrap();
    let m = Model::new(&v);
    let lie = ModelYawLie { model: &m, m0: 0.040, r_p1: 0.005 };
    let x = [-0.2, -0.5, 0.3, 0.3, 0.01, 0.02, 0.01, -0.02, 0.05];
    let tail = 10f64.to_radians();
    let h = 1e-5;
    let fd = (euler_yaw_rate(&m, &x, tail, h) - euler_yaw_rate(&m, &x, tail, -h)) / (2.0 * h);
    let ad = lie.yaw_acceleration(&x, tail);
    assert!((ad - fd).abs() < 1e-7 * (1.0 + fd.abs()), "ψ̈ by AD {ad} vs central difference {fd}");
    let (lf2h, lglfh) = lie.yaw_lie_derivatives(&x, tail).unwrap();
    // affine in δ: ψ̈ at another tail angle is L_f²h + L_gL_fh·δ
    let other = -20f64.to_radians();
    let pred = lf2h + lglfh * other;
    let got = lie.yaw_acceleration(&x, other);
    assert!((pred - got).abs() < 1e-10 * (1.0 + got.abs()), "{pred} vs {got}");
    // the equivalent control (7.17) makes ṡ = ψ̈ + k0 ψ̇ equal to v
    let (k0, vcmd) = (10.0, -0.05);
    let psid = euler_yaw_rate(&m, &x, 0.0, 0.0);
    let u = equivalent_control(lf2h, lglfh, k0, psid, vcmd, 1e-9).unwrap();
    let sdot = lie.yaw_acceleration(&x, u) + k0 * psid;
    assert!((sdot - vcmd).abs() < 1e-9, "ṡ = {sdot}, v = {vcmd}");
    eprintln!("Grace, turning: L_f²h = {lf2h:.6e} rad/s², L_gL_fh = {lglfh:.6e} 1/s² per rad; equivalent control for v = {vcmd}: δ = {u:.6} rad");
}
