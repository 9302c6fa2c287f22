//! Invariants of the 6-DOF model and the simulator (issue: foundation).

use glidefish::dynamics::{self, derived, Controls, Model, State};
use glidefish::sim::dopri::DopriOptions;
use glidefish::sim::{ControlSchedule, InitialState, SimConfig, Simulator};
use glidefish::vehicle::builtin;
use glidefish::Vehicle;

fn miniature() -> Vehicle {
    builtin::load("miniature-glider").expect("the built-in vehicle parses")
}

/// A small deterministic generator (xorshift64*), so the tests need no RNG crate.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545F4914F6CDD1D);
        lo + (hi - lo) * ((r >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn deg(x: f64) -> f64 {
    x.to_radians()
}

#[test]
fn quaternion_stays_unit_and_attitude_converges_over_600s() {
    let v = miniature();
    let sim = Simulator::new(&v);
    let sched = ControlSchedule::constant(Controls::new(0.030, 0.005, deg(45.0)));
    let mut cfg = SimConfig { duration: 600.0, sample_interval: 1.0, ..Default::default() };
    let a = sim.simulate(&InitialState::dissertation_spiral_start(), &sched, &cfg).unwrap();
    let mut worst: f64 = 0.0;
    for s in &a.samples {
        let q = &s.state;
        let n = (q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]).sqrt();
        worst = worst.max((n - 1.0).abs());
        // R from the quaternion, orthonormality RᵀR = I
        let r = glidefish::frames::rotation_from_quaternion([q[3], q[4], q[5], q[6]]);
        for i in 0..3 {
            for j in 0..3 {
                let dotij: f64 = (0..3).map(|k| r[k][i] * r[k][j]).sum();
                let e = if i == j { 1.0 } else { 0.0 };
                worst = worst.max((dotij - e).abs());
            }
        }
    }
    assert!(worst < 1e-9, "orthonormality defect {worst:e}");
    // The projected integration converges: 100× tighter tolerances change the final
    // attitude by less than 1e-6 rad.
    cfg.integrator = DopriOptions { rtol: 1e-10, atol: 1e-12, ..Default::default() };
    let b = sim.simulate(&InitialState::dissertation_spiral_start(), &sched, &cfg).unwrap();
    let (da, db) = (derived(&a.samples.last().unwrap().state), derived(&b.samples.last().unwrap().state));
    assert!((da.theta - db.theta).abs() < 1e-6 && (da.phi - db.phi).abs() < 1e-6, "{da:?} vs {db:?}");
}

fn kirchhoff_simulator() -> Simulator {
    let mut sim = Simulator::new(&miniature()).without_hydrodynamics();
    sim.model.mw_rw = [0.0; 3]; // centre of gravity at the centre of buoyancy
    sim
}

#[test]
fn kirchhoff_energy_is_conserved_over_600s() {
    let sim = kirchhoff_simulator();
    let init = InitialState {
        position: [0.0; 3],
        phi: deg(20.0),
        theta: deg(-30.0),
        psi: deg(10.0),
        velocity: [0.3, 0.05, -0.02],
        rate: [0.2, -0.1, 0.3],
    };
    let sched = ControlSchedule::constant(Controls::new(0.0, 0.0, 0.0));
    let cfg = SimConfig {
        duration: 600.0,
        sample_interval: 5.0,
        integrator: DopriOptions { rtol: 1e-12, atol: 1e-14, ..Default::default() },
        ..Default::default()
    };
    let tr = sim.simulate(&init, &sched, &cfg).unwrap();
    let e0 = sim.model.kinetic_energy(&tr.samples[0].state);
    let worst = tr
        .samples
        .iter()
        .map(|s| ((sim.model.kinetic_energy(&s.state) - e0) / e0).abs())
        .fold(0.0, f64::max);
    assert!(tr.samples.last().unwrap().t == 600.0);
    assert!(worst < 1e-8, "relative energy drift {worst:e}");
}

#[test]
fn body_at_rest_stays_at_rest() {
    let sim = kirchhoff_simulator();
    let init = InitialState { position: [1.0, 2.0, 3.0], phi: deg(5.0), theta: deg(-7.0), psi: 0.3, velocity: [0.0; 3], rate: [0.0; 3] };
    let sched = ControlSchedule::constant(Controls::new(0.0, 0.0, 0.0));
    let cfg = SimConfig { duration: 600.0, sample_interval: 10.0, ..Default::default() };
    let tr = sim.simulate(&init, &sched, &cfg).unwrap();
    let x0 = tr.samples[0].state;
    for s in &tr.samples {
        assert!((s.state - x0).norm() < 1e-14, "moved: {:?}", s.state - x0);
    }
}

fn random_state(rng: &mut Rng) -> (State, Controls) {
    let v = [rng.uniform(0.05, 0.5), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.1)];
    let w = [rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)];
    let x = dynamics::state_from_euler(
        [rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0), rng.uniform(0.0, 20.0)],
        rng.uniform(-1.2, 1.2),
        rng.uniform(-1.2, 1.2),
        rng.uniform(-3.0, 3.0),
        v,
        w,
    );
    let u = Controls::new(rng.uniform(-0.05, 0.05), rng.uniform(-0.01, 0.01), rng.uniform(-1.0, 1.0));
    (x, u)
}

#[test]
fn ad_jacobians_match_central_differences_at_100_random_states() {
    let model = Model::new(&miniature());
    let mut rng = Rng(0x9E3779B97F4A7C15);
    for case in 0..100 {
        let (x, u) = random_state(&mut rng);
        let (f, jx) = model.jacobian_state(&x, &u);
        assert!((f - model.field(&x, &u)).norm() <= 1e-15 * f.norm().max(1.0));
        let mut jfd = jx * 0.0;
        for j in 0..dynamics::N {
            let h = 1e-6 * x[j].abs().max(1.0);
            let (mut xp, mut xm) = (x, x);
            xp[j] += h;
            xm[j] -= h;
            let col = (model.field(&xp, &u) - model.field(&xm, &u)) / (2.0 * h);
            jfd.set_column(j, &col);
        }
        let rel = (jx - jfd).norm() / jx.norm();
        assert!(rel < 1e-6, "case {case}: state Jacobian relative difference {rel:e}");

        let (_, ju) = model.jacobian_controls(&x, &u);
        let mut jufd = ju * 0.0;
        for j in 0..3 {
            let h = 1e-7;
            let mut up = [u.m0, u.r_p1, u.tail];
            let mut um = up;
            up[j] += h;
            um[j] -= h;
            let c = |a: [f64; 3]| Controls::new(a[0], a[1], a[2]);
            jufd.set_column(j, &((model.field(&x, &c(up)) - model.field(&x, &c(um))) / (2.0 * h)));
        }
        let rel = (ju - jufd).norm() / ju.norm();
        assert!(rel < 1e-6, "case {case}: control Jacobian relative difference {rel:e}");
    }
}

/// Table 5.2 of the dissertation, one row (m0, r_p1, δ, θ, φ, ω3, V, ...), from the copy
/// built into the library.
fn table_5_2_row(m0_g: f64, rp1_cm: f64, delta_deg: f64) -> Vec<f64> {
    glidefish::reference::table_5_2()
        .unwrap()
        .into_iter()
        .find(|r| r.m0_g == m0_g && r.r_p1_cm == rp1_cm && r.delta_deg == delta_deg)
        .map(|r| vec![r.m0_g, r.r_p1_cm, r.delta_deg, r.theta_deg, r.phi_deg, r.w3_rad_s, r.v_m_s])
        .expect("row present")
}

/// From the dissertation's spiral initial state (§5.2.1) the simulated glider settles into
/// the steady spiral of Table 5.2's row (30 g, 0.5 cm, 45°). Tolerances: the 0.2°,
/// 0.002 m/s, 0.003 rad/s, wider than the table's printed rounding (0.05°, 0.0005).
#[test]
fn simulation_settles_into_table_5_2_spiral() {
    let row = table_5_2_row(30.0, 0.5, 45.0);
    let (theta, phi, w3, speed) = (row[3], row[4], row[5], row[6]);
    let sim = Simulator::new(&miniature());
    let sched = ControlSchedule::constant(Controls::new(0.030, 0.005, deg(45.0)));
    let cfg = SimConfig { duration: 300.0, sample_interval: 1.0, ..Default::default() };
    let tr = sim.simulate(&InitialState::dissertation_spiral_start(), &sched, &cfg).unwrap();
    let d = derived(&tr.samples.last().unwrap().state);
    assert!((d.theta.to_degrees() - theta).abs() < 0.2, "theta {} vs {theta}", d.theta.to_degrees());
    assert!((d.phi.to_degrees() - phi).abs() < 0.2, "phi {} vs {phi}", d.phi.to_degrees());
    assert!((d.speed - speed).abs() < 0.002, "V {} vs {speed}", d.speed);
    assert!((d.yaw_rate - w3).abs() < 0.003, "yaw rate {} vs {w3}", d.yaw_rate);
}

/// A model that blows up in finite time (drag turned into a thrust growing with V², so
/// V̇ ≈ 10 V² and V → ∞ near t ≈ 0.3 s) is an error that gives the time and the state, not
/// a silently wrong trajectory.
#[test]
fn blow_up_is_an_error_with_time_and_state() {
    let mut sim = Simulator::new(&miniature());
    sim.model.hydro.k_d0 = -50.0;
    sim.model.hydro.k_q = [0.0; 3]; // no rotational damping: keeps the blow-up non-stiff, so it is reached fast
    let sched = ControlSchedule::constant(Controls::new(0.030, 0.005, deg(45.0)));
    let cfg = SimConfig { duration: 1e6, sample_interval: 1e3, ..Default::default() };
    let e = sim.simulate(&InitialState::dissertation_spiral_start(), &sched, &cfg).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("t = ") && msg.contains("v1="), "{msg}");
    let t = match &e {
        glidefish::sim::SimError::NonFinite { t, .. } | glidefish::sim::SimError::StepSizeUnderflow { t, .. } => *t,
        _ => f64::NAN,
    };
    assert!(t > 0.1 && t < 1.0, "blow-up time {t} s");
    assert!(matches!(e, glidefish::sim::SimError::NonFinite { .. } | glidefish::sim::SimError::StepSizeUnderflow { .. }), "{msg}");
}

#[test]
fn trajectory_records_carry_the_csv_columns_and_serialize_with_them() {
    use glidefish::sim::record::SampleRecord;
    let sim = Simulator::new(&miniature());
    let sched = ControlSchedule::constant(Controls::new(0.030, 0.005, deg(45.0)));
    let init = InitialState::dissertation_spiral_start();
    let cfg = SimConfig { duration: 5.0, sample_interval: 1.0, ..Default::default() };
    let t = sim.simulate(&init, &sched, &cfg).unwrap();
    let rec = t.records();
    assert_eq!(rec.len(), t.samples.len());
    let r0 = rec[0];
    assert_eq!(r0.t_s, 0.0);
    assert!((r0.theta_deg + 10.0).abs() < 1e-12 && (r0.phi_deg + 10.0).abs() < 1e-12, "{r0:?}");
    assert!((r0.V_m_s - 0.3).abs() < 1e-12 && (r0.tail_deg - 45.0).abs() < 1e-12);
    // the vertical component of the initial body rate is the 0.1 rad/s of §5.2.1
    assert!((init.vertical_rate() - 0.1).abs() < 1e-15);
    assert!((r0.yaw_rate_rad_s - 0.1).abs() < 1e-12, "{r0:?}");
    let v = serde_json::to_value(&t).unwrap();
    let s0 = &v["samples"][0];
    for (k, x) in SampleRecord::COLUMNS.iter().zip(r0.values()) {
        assert_eq!(s0[k].as_f64(), Some(x), "{k}");
    }
    assert_eq!(v["samples"].as_array().unwrap().len(), rec.len());
    assert_eq!(v["stop"], "Duration");
    assert!(v["stats"]["accepted"].as_u64().unwrap() > 0);
}
