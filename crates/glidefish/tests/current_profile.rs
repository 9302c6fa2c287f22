//! Non-uniform currents (issue 12, item 2): the uniform constant case unchanged bit for bit,
//! the apparent gravity Rᵀ(g k − a_c) of a uniformly accelerating flow against closed forms
//! (Kirchhoff's body), and a glide through a linear shear drifting by ∫ v_c(z(t)) dt.

use glidefish::dynamics::{idx, Controls};
use glidefish::frames::{mat_vec, rotation_from_quaternion};
use glidefish::sim::current::Tide;
use glidefish::sim::{ControlSchedule, Current, InitialState, SimConfig, Simulator, Trajectory};
use glidefish::vehicle::builtin;

fn at_rest_level() -> InitialState {
    InitialState { position: [0.0; 3], phi: 0.0, theta: 0.0, psi: 0.0, velocity: [0.0; 3], rate: [0.0; 3] }
}

fn run(sim: &Simulator, init: &InitialState, u: Controls, duration: f64, dt: f64) -> Trajectory {
    let cfg = SimConfig { duration, sample_interval: dt, ..SimConfig::default() };
    sim.simulate(init, &ControlSchedule::constant(u), &cfg).unwrap()
}

/// [`run`] at tight tolerances (rtol 1e-12, atol 1e-14), for comparisons with closed forms.
fn run_tight(sim: &Simulator, init: &InitialState, u: Controls, duration: f64, dt: f64) -> Trajectory {
    let mut cfg = SimConfig { duration, sample_interval: dt, ..SimConfig::default() };
    cfg.integrator.rtol = 1e-12;
    cfg.integrator.atol = 1e-14;
    sim.simulate(init, &ControlSchedule::constant(u), &cfg).unwrap()
}

#[test]
fn the_uniform_and_still_cases_are_the_still_water_field_bit_for_bit() {
    let v = builtin::load("grace").unwrap();
    let still = Simulator::new(&v);
    let v_c = [0.05, -0.02, 0.01];
    let uniform = Simulator::new(&v).with_current(v_c).unwrap();
    // a one-row profile is uniform too, but goes through the apparent-gravity path with a_c = 0
    let one_row = Simulator::new(&v).in_current(Current::profile(vec![(3.0, v_c)]).unwrap());
    let u = Controls::new(0.040, 0.005, 0.2);
    let x0 = InitialState::dissertation_spiral_start().to_state();
    let mut x: [f64; 13] = x0.into();
    x[idx::POS + 2] = 7.0;
    let base = still.model.field_generic(&x, u);
    let a = still.plant_field(1.0, &x, u, [0.0; 3]);
    let b = uniform.plant_field(1.0, &x, u, [0.0; 3]);
    let c = one_row.plant_field(1.0, &x, u, [0.0; 3]);
    for i in 0..13 {
        let want = base[i] + if i < 3 { v_c[i] } else { 0.0 };
        assert_eq!(a[i].to_bits(), (base[i] + 0.0).to_bits(), "still, component {i}");
        assert_eq!(b[i].to_bits(), want.to_bits(), "uniform, component {i}");
        assert_eq!(c[i].to_bits(), want.to_bits(), "one-row profile, component {i}");
    }
    // and a whole run in the uniform current through `in_current` equals `with_current`'s
    let init = InitialState::dissertation_spiral_start();
    let p = run(&uniform, &init, u, 30.0, 1.0);
    let q = run(&Simulator::new(&v).in_current(Current::uniform(v_c).unwrap()), &init, u, 30.0, 1.0);
    assert_eq!(p, q);
}

/// Grace without hydrodynamics, level and at rest, r_p1 = 0: the gravity moment (m_w r_w +
/// m̄ r_p) × Rᵀk is zero (r_w and r_p along the body 3-axis), so nothing turns it while the
/// relative velocity stays along that axis.
#[test]
fn a_vertically_accelerating_flow_changes_the_apparent_gravity_of_kirchhoffs_body() {
    let v = builtin::load("grace").unwrap();
    let (m0, a, t_end) = (0.040, 0.02, 10.0);
    // v_c = (0, 0, a t) for t in [0, T], held after
    let c = Current::series(vec![(0.0, [0.0; 3]), (t_end, [0.0, 0.0, a * t_end])]).unwrap();
    let sim = Simulator::new(&v).without_hydrodynamics().in_current(c);
    let (m3, g) = (sim.model.m[2], sim.model.g);
    let tr = run_tight(&sim, &at_rest_level(), Controls::new(m0, 0.0, 0.0), t_end, 0.5);
    let mut worst = 0.0f64;
    for s in &tr.samples {
        let t = s.t;
        // M3 v̇3 = m0 (g − a): the relative velocity; ż = v3 + a t
        let v3 = m0 * (g - a) * t / m3;
        let z = m0 * (g - a) * t * t / (2.0 * m3) + 0.5 * a * t * t;
        worst = worst.max((s.state[idx::VEL + 2] - v3).abs()).max((s.state[idx::POS + 2] - z).abs());
        assert!(s.state[idx::VEL].abs() < 1e-12 && s.state[idx::RATE + 1].abs() < 1e-12, "{:?}", s.state);
    }
    // at rtol 1e-12 on states of order 0.3 m/s and 1 m
    assert!(worst < 1e-10, "largest error {worst:e}");
    // without the apparent gravity the body would sink faster: m0 a T²/(2 M3) = 3.2 mm deeper
    let still_model_z = m0 * g * t_end * t_end / (2.0 * m3) + 0.5 * a * t_end * t_end;
    let z_end = tr.samples.last().unwrap().state[idx::POS + 2];
    assert!((still_model_z - z_end - m0 * a * t_end * t_end / (2.0 * m3)).abs() < 1e-8);
    eprintln!("vertical ramp: largest error {worst:e}; z(T) = {z_end} m vs {still_model_z} m without the term");
}

/// Kirchhoff's body with an isotropic M and no gravity moment: a horizontally accelerating
/// flow a north gives v̇ = (m0/M)(−a, 0, g) exactly, and the body falls behind the water by
/// m0 a t²/(2M) (a neutrally buoyant one would be carried exactly).
#[test]
fn a_horizontally_accelerating_flow_leaves_a_heavy_body_behind() {
    let v = builtin::load("grace").unwrap();
    let (m0, a, t_end) = (0.040, 0.01, 20.0);
    let c = Current::series(vec![(0.0, [0.0; 3]), (t_end, [a * t_end, 0.0, 0.0])]).unwrap();
    let mut sim = Simulator::new(&v).without_hydrodynamics().in_current(c);
    let m = 12.0;
    sim.model.m = [m; 3];
    sim.model.mw_rw = [0.0; 3];
    let g = sim.model.g;
    let tr = run_tight(&sim, &at_rest_level(), Controls::new(m0, 0.0, 0.0), t_end, 0.5);
    let mut worst = 0.0f64;
    for s in &tr.samples {
        let t = s.t;
        let want_v = [-m0 * a * t / m, 0.0, m0 * g * t / m];
        let want_p = [0.5 * a * t * t - m0 * a * t * t / (2.0 * m), 0.0, m0 * g * t * t / (2.0 * m)];
        for i in 0..3 {
            worst = worst.max((s.state[idx::VEL + i] - want_v[i]).abs()).max((s.state[idx::POS + i] - want_p[i]).abs());
        }
    }
    assert!(worst < 1e-8, "largest error {worst:e}");
    eprintln!("horizontal ramp: largest error {worst:e}");
}

/// The same vertical setting in a tide v_c,3 = A sin(ω t): v3 = m0 (g t − A sin ω t)/M3, a
/// smooth closed form through the tide's own rate.
#[test]
fn a_tide_is_integrated_through_its_rate() {
    let v = builtin::load("grace").unwrap();
    let (m0, amp, period) = (0.040, 0.05, 8.0);
    let w = 2.0 * std::f64::consts::PI / period;
    let sim = Simulator::new(&v).without_hydrodynamics().in_current(Current::Tidal(Tide::new([0.0; 3], [0.0, 0.0, amp], period, 0.0).unwrap()));
    let (m3, g) = (sim.model.m[2], sim.model.g);
    let tr = run_tight(&sim, &at_rest_level(), Controls::new(m0, 0.0, 0.0), 20.0, 0.5);
    let mut worst = 0.0f64;
    for s in &tr.samples {
        let t = s.t;
        let v3 = m0 * (g * t - amp * (w * t).sin()) / m3;
        let z = m0 * (0.5 * g * t * t + amp * ((w * t).cos() - 1.0) / w) / m3 + amp * (1.0 - (w * t).cos()) / w;
        worst = worst.max((s.state[idx::VEL + 2] - v3).abs()).max((s.state[idx::POS + 2] - z).abs());
    }
    assert!(worst < 1e-10, "largest error {worst:e}");
}

/// Simpson's rule on equally spaced samples (an even number of intervals).
fn simpson(h: f64, f: &[f64]) -> f64 {
    let n = f.len() - 1;
    assert!(n.is_multiple_of(2) && n >= 2);
    let mut s = f[0] + f[n];
    for (i, y) in f.iter().enumerate().take(n).skip(1) {
        s += if !i.is_multiple_of(2) { 4.0 * y } else { 2.0 * y };
    }
    s * h / 3.0
}

#[test]
fn a_glide_through_a_linear_shear_drifts_by_the_current_along_its_depth_history() {
    let v = builtin::load("grace").unwrap();
    // v_c = (s z, 0, 0) for z in [0, 200] m
    let s_shear = 0.002;
    let c = Current::profile(vec![(0.0, [0.0; 3]), (200.0, [s_shear * 200.0, 0.0, 0.0])]).unwrap();
    let sim = Simulator::new(&v).in_current(c);
    let init = InitialState { position: [0.0, 0.0, 1.0], phi: 0.0, theta: -25f64.to_radians(), psi: 0.0, velocity: [0.25, 0.0, 0.0], rate: [0.0; 3] };
    let h = 0.02;
    let tr = run(&sim, &init, Controls::new(0.040, 0.005, 0.0), 100.0, h);
    assert_eq!(tr.samples.len(), 5001);
    // ẋ = (R v)₁ + s z: integrate both parts over the run's own samples
    let (mut rv1, mut vc1) = (Vec::new(), Vec::new());
    for smp in &tr.samples {
        let st = smp.state;
        let r = rotation_from_quaternion([st[3], st[4], st[5], st[6]]);
        rv1.push(mat_vec(&r, [st[7], st[8], st[9]])[0]);
        vc1.push(s_shear * st[idx::POS + 2]);
    }
    let last = tr.samples.last().unwrap().state;
    let drift = simpson(h, &vc1);
    let dx = last[0] - init.position[0];
    let err = dx - simpson(h, &rv1) - drift;
    eprintln!("shear drift ∫ v_c(z(t)) dt = {drift} m (depth {} m at the end); x(T) − [∫(Rv)₁ + ∫v_c] = {err:e}", last[2]);
    assert!(last[2] > 5.0 && drift > 0.5, "the glide descends and drifts: z = {}, drift = {drift}", last[2]);
    // Simpson at h = 0.02 s on a smooth history: error ~ h⁴ (1e-7 m is generous)
    assert!(err.abs() < 1e-7, "{err:e}");
}
