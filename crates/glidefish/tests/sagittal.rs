//! Chapter 6: the sagittal model, its equilibrium and non-dimensional form, the printed
//! Jacobians, the closed-loop stability of the passivity law on the full model, closed-loop
//! simulation and the observer.

use glidefish::control::passivity::PassivityController;
use glidefish::control::pid::{OpenLoop, PiController, PiGains};
use glidefish::control::glide::GlideController;
use glidefish::sagittal::closed_loop::{
    analyse_passivity, kc_boundaries, kfd_boundaries, kp_boundaries, nondim_jacobian, passivity_design, Criterion,
};
use glidefish::sagittal::nondim::{printed_jacobian_632, printed_observer_a0};
use glidefish::sagittal::observer::{design, ObserverSettings, C0};
use glidefish::sagittal::simulate::{metrics, simulate, Feedback, RunSample, RunSettings, SettleBand};
use glidefish::sagittal::{SagittalModel, SagittalParams, Scaling};

const KC: [f64; 5] = [1.0, 2.0, 3.0, 5.0, 10.0];

fn model(k_fd: f64) -> SagittalModel {
    SagittalModel::new(SagittalParams::CHAPTER6.with_k_fd(k_fd)).unwrap()
}

#[test]
fn equilibrium_matches_the_quoted_one() {
    for k_fd in [SagittalParams::K_FD_PRINTED, SagittalParams::K_FD_DECIMAL_VARIANT] {
        let m = model(k_fd);
        let eq = m.equilibrium().unwrap();
        // Quoted in §6.2.3 to 2 (V), 1 (θ_g) and 2 (α) decimals: the tolerances are the
        // issue's 0.01 m/s, 0.1°, 0.01°, i.e. the printed rounding.
        assert!((eq.x[0] - 0.24).abs() < 0.01, "V_e = {}", eq.x[0]);
        assert!((eq.x[1].to_degrees() + 22.5).abs() < 0.1, "θ_ge = {}°", eq.x[1].to_degrees());
        assert!((eq.x[2].to_degrees() - 1.52).abs() < 0.01, "α_e = {}°", eq.x[2].to_degrees());
        assert!(eq.x[3].abs() < 1e-12);
        // Newton agrees with the closed form printed after (6.9) to rounding.
        let cf = m.closed_form_equilibrium();
        for i in 0..4 {
            assert!((eq.x[i] - cf[i]).abs() < 1e-12, "state {i}: {} vs {}", eq.x[i], cf[i]);
        }
        let f = m.field_f64(&eq.x, 0.0);
        assert!(f.iter().all(|v| v.abs() < 1e-12), "{f:?}");
    }
}

/// Deterministic test states: the library's counter-based uniform numbers, drawn in turn.
struct Draws {
    seed: u64,
    next: u64,
}
impl Draws {
    fn new(seed: u64) -> Self {
        Draws { seed, next: 0 }
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.next += 1;
        lo + (hi - lo) * glidefish::ensemble::uniform(self.seed, self.next, 0)
    }
}

#[test]
fn nondimensional_model_agrees_with_the_dimensional_one() {
    let m = model(SagittalParams::K_FD_PRINTED);
    let eq = m.equilibrium().unwrap();
    let s = Scaling::new(&m, &eq);
    let mut g = Draws::new(42);
    for _ in 0..1000 {
        let z = [g.uniform(-0.5, 0.5), g.uniform(-0.5, 0.5), g.uniform(-0.2, 0.2), g.uniform(-0.5, 0.5)];
        let u = g.uniform(-0.3, 0.3);
        let nd = s.field(&z, u);
        let x = s.to_dim(&z);
        let dim = s.rate_to_nondim(&m.field_f64(&x, u));
        for i in 0..4 {
            // 1e-12 relative to the size of the rate (the bound): both sides are the
            // same physics in different units, so only rounding separates them.
            let scale = nd[i].abs().max(dim[i].abs()).max(1.0);
            assert!((nd[i] - dim[i]).abs() <= 1e-12 * scale, "z = {z:?}, u = {u}, component {i}: {} vs {}", nd[i], dim[i]);
        }
        let back = s.to_nondim(&x);
        for i in 0..4 {
            assert!((back[i] - z[i]).abs() < 1e-14);
        }
    }
    // the slow time scale is the speed's own: ∂V̇/∂V at the equilibrium is −2 K_De V_e / m
    // = −2 / T_s (lift, weight and, at u_δ = 0, the control force do not depend on V there)
    let (a, _) = m.linearise(&eq.x, 0.0);
    assert!((a[(0, 0)] + 2.0 / s.t_s).abs() < 1e-12 * a[(0, 0)].abs(), "∂V̇/∂V = {}, −2/T_s = {}", a[(0, 0)], -2.0 / s.t_s);
    assert!(s.mu == s.eps2 && s.eps1 < s.eps2, "eps1 {} eps2 {}", s.eps1, s.eps2);
}

#[test]
fn printed_jacobian_632_equals_the_ad_jacobian() {
    for k_fd in [SagittalParams::K_FD_PRINTED, SagittalParams::K_FD_DECIMAL_VARIANT] {
        let m = model(k_fd);
        let eq = m.equilibrium().unwrap();
        let s = Scaling::new(&m, &eq);
        for k_c in KC {
            let d = passivity_design(&m, &eq, k_c).unwrap();
            let ad = nondim_jacobian(&s, &d);
            let pr = printed_jacobian_632(&s, k_c);
            for i in 0..4 {
                for j in 0..4 {
                    // the printed entries are exact derivatives at the equilibrium: agreement
                    // to rounding, 1e-12 relative to the largest entry
                    assert!((ad[(i, j)] - pr[(i, j)]).abs() < 1e-12 * pr.amax(), "K_Fδ {k_fd}, K_C {k_c}, a{}{}: AD {} printed {}", i + 1, j + 1, ad[(i, j)], pr[(i, j)]);
                }
            }
        }
    }
}

#[test]
fn printed_observer_a0_equals_the_ad_linearisation() {
    let m = model(SagittalParams::K_FD_PRINTED);
    let eq = m.equilibrium().unwrap();
    let (a, b) = m.linearise(&eq.x, 0.0);
    let pr = printed_observer_a0(&m.p, &eq);
    assert!((a - pr).norm() < 1e-12 * a.norm(), "{a}\n{pr}");
    // the input acts through F_s and the moment (6.5): ∂ω̇2/∂u_δ = −K_M V²/J2
    assert!((b[3] + m.p.k_m * eq.x[0] * eq.x[0] / m.p.j2).abs() < 1e-12);
}

/// The verdicts found for the full closed loop with the 10 ms actuator, and the largest real
/// part (1/s), kept as a regression to 1e-6 relative.
#[test]
fn closed_loop_eigenvalue_verdicts() {
    // K_Fδ = 29.5 as printed: unstable for K_C = 1, 2, 3, 5; stable for 10; the block tests
    // of §6.2.2 pass for all five, so the time-scale argument misleads for the first four.
    let printed = [(1.0, 0.984430651619), (2.0, 0.643671663642), (3.0, 0.399346455285), (5.0, 0.0839514532947), (10.0, -0.142789278075)];
    for (k_c, abscissa) in printed {
        let a = analyse_passivity(&SagittalParams::CHAPTER6, k_c).unwrap();
        assert!(a.blocks_hurwitz(), "K_C {k_c}: blocks");
        assert_eq!(a.with_actuator.stable, k_c > 5.0, "K_C {k_c}: {:?}", a.with_actuator.eigenvalues);
        assert_eq!(a.without_actuator.stable, k_c > 5.0, "K_C {k_c} without actuator");
        assert_eq!(a.block_argument_misleads(), k_c < 10.0);
        assert_eq!(a.with_actuator.eigenvalues.len(), 5);
        let got = a.with_actuator.spectral_abscissa;
        assert!((got - abscissa).abs() < 1e-6 * abscissa.abs(), "K_C {k_c}: abscissa {got}");
    }
    // K_Fδ = 2.95: stable for all five.
    let variant = SagittalParams::CHAPTER6.with_k_fd(SagittalParams::K_FD_DECIMAL_VARIANT);
    let expect = [(1.0, -0.141408806150), (2.0, -0.152947806639), (3.0, -0.165017586282), (5.0, -0.191737493951), (10.0, -0.315459996284)];
    for (k_c, abscissa) in expect {
        let a = analyse_passivity(&variant, k_c).unwrap();
        assert!(a.with_actuator.stable && a.without_actuator.stable && a.blocks_hurwitz(), "K_C {k_c}");
        assert!(!a.block_argument_misleads());
        let got = a.with_actuator.spectral_abscissa;
        assert!((got - abscissa).abs() < 1e-6 * abscissa.abs(), "K_C {k_c}: abscissa {got}");
    }
}

#[test]
fn stability_boundaries_in_kc_and_kfd() {
    let printed = SagittalParams::CHAPTER6;
    let b = kc_boundaries(&printed, Criterion::WithActuator, 1.0, 10.0, 40).unwrap();
    assert_eq!(b.len(), 1, "{b:?}");
    assert!(b[0].stable_above && (b[0].value - 5.746913).abs() < 1e-5, "{b:?}");
    let b = kc_boundaries(&printed, Criterion::WithoutActuator, 1.0, 10.0, 40).unwrap();
    assert!(b.len() == 1 && b[0].stable_above && (b[0].value - 5.246605).abs() < 1e-5, "{b:?}");
    // the block tests never change verdict
    assert!(kc_boundaries(&printed, Criterion::Blocks, 0.01, 1000.0, 100).unwrap().is_empty());
    // the variant: no boundary in the claimed range (1, 10); the loop loses stability only
    // below K_C ≈ 0.617
    let variant = printed.with_k_fd(SagittalParams::K_FD_DECIMAL_VARIANT);
    assert!(kc_boundaries(&variant, Criterion::WithActuator, 1.0, 10.0, 40).unwrap().is_empty());
    let b = kc_boundaries(&variant, Criterion::WithActuator, 0.1, 10.0, 60).unwrap();
    assert!(b.len() == 1 && b[0].stable_above && (b[0].value - 0.617456).abs() < 1e-5, "{b:?}");
    // in K_Fδ at K_C = 2: stable below the boundary, unstable above; 2.95 and 29.5 on opposite sides
    let b = kfd_boundaries(&printed, 2.0, Criterion::WithActuator, 1.0, 40.0, 60).unwrap();
    assert_eq!(b.len(), 1, "{b:?}");
    assert!(!b[0].stable_above && b[0].value > 2.95 && b[0].value < 29.5, "{b:?}");
    // P law in K_p
    let b = kp_boundaries(&variant, Criterion::WithActuator, 0.05, 5.0, 60).unwrap();
    assert!(b.len() == 1 && !b[0].stable_above && b[0].value > 1.0 && b[0].value < 1.5, "{b:?}");
}

fn run(m: &SagittalModel, c: &mut dyn GlideController, s: &RunSettings) -> glidefish::sagittal::simulate::Run {
    let eq = m.equilibrium().unwrap();
    simulate(m, &eq, c, s).unwrap()
}

#[test]
fn closed_loop_settles_faster_and_smaller_kc_costs_more_effort() {
    let m = model(SagittalParams::K_FD_DECIMAL_VARIANT);
    let eq = m.equilibrium().unwrap();
    let s = RunSettings::dissertation();
    let open = run(&m, &mut OpenLoop { u_delta: 0.0 }, &s);
    let t_open = open.metrics.settling_time.expect("open loop settles within 60 s");
    assert_eq!(open.metrics.peak_command, 0.0);
    let mut peaks = Vec::new();
    for k_c in KC {
        let mut c = PassivityController::new(passivity_design(&m, &eq, k_c).unwrap());
        let r = run(&m, &mut c, &s);
        let t = r.metrics.settling_time.expect("closed loop settles");
        // several times faster: every K_C settles in less than a third of the open-loop time
        assert!(t < t_open / 3.0, "K_C {k_c}: {t} s vs open loop {t_open} s");
        assert!(r.metrics.iae < open.metrics.iae / 3.0);
        // the command respects the bound π/(2K_C) of the arctan law
        assert!(r.metrics.peak_command < std::f64::consts::FRAC_PI_2 / k_c);
        assert!(r.metrics.peak_actual <= r.metrics.peak_command + 1e-12);
        assert!(r.metrics.final_error.abs() < 1e-4);
        peaks.push(r.metrics.peak_command);
    }
    for w in peaks.windows(2) {
        assert!(w[0] > w[1], "peak control effort must fall as K_C grows: {peaks:?}");
    }
    // P and PI (defaults) are stable and settle too
    for g in [PiGains::default(), PiGains::default_pi()] {
        let mut c = PiController::new(g, eq.x[1]).unwrap();
        let r = run(&m, &mut c, &s);
        assert!(r.metrics.settling_time.is_some_and(|t| t < t_open), "{}", r.controller);
    }
}

#[test]
fn printed_kfd_does_not_settle_at_kc_2() {
    // The linear verdict shows in simulation: with K_Fδ = 29.5 and K_C = 2 the glide angle
    // keeps oscillating (bounded by the arctan saturation) instead of settling.
    let m = model(SagittalParams::K_FD_PRINTED);
    let eq = m.equilibrium().unwrap();
    let mut c = PassivityController::new(passivity_design(&m, &eq, 2.0).unwrap());
    let r = run(&m, &mut c, &RunSettings::dissertation());
    assert!(r.metrics.settling_time.is_none());
    let late = r.samples.iter().filter(|s| s.t > 50.0).map(|s| (s.x[1] - eq.x[1]).abs()).fold(0.0, f64::max);
    assert!(late > 5f64.to_radians(), "late glide-angle error {}°", late.to_degrees());
    // K_C = 10 is stable with the printed value and settles
    let mut c = PassivityController::new(passivity_design(&m, &eq, 10.0).unwrap());
    assert!(run(&m, &mut c, &RunSettings::dissertation()).metrics.settling_time.is_some());
}

#[test]
fn observer_design_solves_the_filter_riccati_equation() {
    let m = model(SagittalParams::K_FD_PRINTED);
    let eq = m.equilibrium().unwrap();
    let o = ObserverSettings::default();
    let d = design(&m, &eq, &o).unwrap();
    assert!(d.observability.is_full());
    assert!(d.residual.relative < 1e-10, "{:?}", d.residual);
    // (6.36) by hand
    let q = nalgebra::SMatrix::<f64, 4, 4>::from_diagonal(&nalgebra::SVector::from(o.q));
    let c = nalgebra::SMatrix::<f64, 1, 4>::from_row_slice(&C0);
    let res = d.a0 * d.p + d.p * d.a0.transpose() + q - d.p * c.transpose() * c * d.p / o.r;
    assert!(res.norm() < 1e-10 * (d.a0 * d.p).norm(), "{res}");
    // P symmetric positive definite; H0 = P C0ᵀ / R (6.37)
    assert!((d.p - d.p.transpose()).norm() < 1e-14 * d.p.norm());
    assert!(d.p.symmetric_eigenvalues().iter().all(|&l| l > 0.0));
    let h = d.p * c.transpose() / o.r;
    for i in 0..4 {
        assert!((h[i] - d.gain[i]).abs() < 1e-12 * h.norm());
    }
    assert!(d.eig_error.iter().all(|z| z.re < 0.0));
    // the designed error dynamics are faster than the plant's phugoid
    let slow_plant = d.eig_plant.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    let slow_err = d.eig_error.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    assert!(slow_err < 2.0 * slow_plant, "plant {slow_plant}, error {slow_err}");
    // bad settings are errors, not panics
    assert!(design(&m, &eq, &ObserverSettings { r: 0.0, ..o }).is_err());
    assert!(design(&m, &eq, &ObserverSettings { q: [1.0, -1.0, 0.0, 0.0], ..o }).is_err());
}

#[test]
fn observer_tracks_the_glide_angle_with_and_without_noise() {
    let m = model(SagittalParams::K_FD_DECIMAL_VARIANT);
    let eq = m.equilibrium().unwrap();
    let mut s = RunSettings::dissertation();
    s.observer = Some(ObserverSettings::default());
    let mut rms = Vec::new();
    // noise-free; σ² = 0.1 deg²; σ² = 0.1 rad² (the two readings of "R = 0.1" in §6.3)
    for std in [0.0, 0.1f64.sqrt().to_radians(), 0.1f64.sqrt()] {
        s.noise_std = std;
        for fb in [Feedback::TrueState, Feedback::Observer] {
            s.feedback = fb;
            let mut c = PassivityController::new(passivity_design(&m, &eq, 2.0).unwrap());
            let r = run(&m, &mut c, &s);
            let o = r.observer_metrics.unwrap();
            assert_eq!(o.samples, 2501);
            if std > 0.0 {
                // the drawn noise has the asked size (2 % = 3.5 standard errors of 2501 samples)
                assert!((o.rms_noise / std - 1.0).abs() < 0.05, "noise rms {} vs σ {std}", o.rms_noise);
            }
            if fb == Feedback::TrueState {
                rms.push(o.rms_glide_angle);
            } else {
                // observer-based feedback still stabilises the glide
                assert!(r.metrics.final_error.abs() < 2f64.to_radians(), "{}", r.metrics.final_error);
            }
        }
    }
    // measured: 0.0078°, 0.025°, 1.35° (see docs/chapter6.md); bounds at about twice that
    assert!(rms[0] < 0.02f64.to_radians(), "noise-free RMS {}°", rms[0].to_degrees());
    assert!(rms[1] < 0.05f64.to_radians(), "0.1 deg² RMS {}°", rms[1].to_degrees());
    assert!(rms[2] < 2.5f64.to_radians(), "0.1 rad² RMS {}°", rms[2].to_degrees());
    assert!(rms[0] < rms[1] && rms[1] < rms[2]);
}

#[test]
fn settling_time_and_overshoot_from_samples() {
    // error −1, −0.5, 0.1, 0.3, 0.01, 0.0 at t = 0..5: band 0.02 relative = 0.02
    let errs = [-1.0, -0.5, 0.1, 0.3, 0.01, 0.0];
    let samples: Vec<RunSample> = errs
        .iter()
        .enumerate()
        .map(|(i, &e)| RunSample { t: i as f64, x: [0.2, e, 0.0, 0.0], u_command: -(i as f64), u_actual: 0.5, pitch_measured: 0.0, estimate: None })
        .collect();
    let m = metrics(&samples, 0.0, SettleBand::Relative(0.02), 1.5);
    assert!((m.band - 0.02).abs() < 1e-15);
    // last outside at t = 3 (0.3), inside at t = 4 (0.01): crossing at 3 + (0.3 − 0.02)/0.29
    assert!((m.settling_time.unwrap() - (3.0 + 0.28 / 0.29)).abs() < 1e-12);
    assert!((m.overshoot - 0.3).abs() < 1e-15 && (m.overshoot_percent - 30.0).abs() < 1e-12);
    assert_eq!(m.peak_command, 5.0);
    assert_eq!(m.iae, 1.5);
    let m = metrics(&samples[..4], 0.0, SettleBand::Absolute(0.2), 0.0);
    assert!(m.settling_time.is_none());
}

#[test]
fn passivity_law_sign_and_bound() {
    let m = model(SagittalParams::K_FD_DECIMAL_VARIANT);
    let eq = m.equilibrium().unwrap();
    let d = passivity_design(&m, &eq, 2.0).unwrap();
    // zero at the equilibrium; positive (nose up) for a glide steeper than θ_ge
    assert!(d.command(eq.x[0], eq.x[1]).abs() < 1e-15);
    assert!(d.command(eq.x[0], eq.x[1] - 0.1) > 0.0);
    assert!(d.command(100.0f64, -1.5).abs() < d.max_command());
    assert!(passivity_design(&m, &eq, 0.0).is_err());
    assert!(passivity_design(&m, &eq, f64::NAN).is_err());
}

#[test]
fn reduced_models_lyapunov_function_and_passive_output() {
    let m = model(SagittalParams::K_FD_DECIMAL_VARIANT);
    let eq = m.equilibrium().unwrap();
    let s = Scaling::new(&m, &eq);
    let d = passivity_design(&m, &eq, 2.0).unwrap();
    // the origin is an equilibrium of both reduced models (6.20) at u_δ = 0
    for f in [s.reduced_field::<f64>(&[0.0, 0.0], 0.0), s.approximated_reduced_field::<f64>(&[0.0, 0.0], 0.0)] {
        assert!(f.iter().all(|v| v.abs() < 1e-12), "{f:?}");
    }
    let mut g = Draws::new(7);
    for _ in 0..200 {
        let xi = [g.uniform(-0.3, 0.3), g.uniform(-0.3, 0.3)];
        // Φ (6.21) positive off the origin, its gradient (6.25) equal to finite differences
        assert!(s.lyapunov(&xi) > 0.0);
        let grad = s.lyapunov_gradient(&xi);
        for i in 0..2 {
            let h = 1e-6;
            let (mut a, mut b) = (xi, xi);
            a[i] += h;
            b[i] -= h;
            let fd = (s.lyapunov(&a) - s.lyapunov(&b)) / (2.0 * h);
            assert!((fd - grad[i]).abs() < 1e-8, "{fd} vs {}", grad[i]);
        }
        // the approximated reduced model is affine in u_δ with g_r of (6.23)
        let u = g.uniform(-0.2, 0.2);
        let f0 = s.approximated_reduced_field(&xi, 0.0);
        let fu = s.approximated_reduced_field(&xi, u);
        let gr = s.g_r(&xi);
        for i in 0..2 {
            assert!((fu[i] - f0[i] - gr[i] * u).abs() < 1e-12, "component {i}");
        }
        // y_r of (6.24) is what the law (6.30) saturates
        let y = s.passivity_output(&xi);
        let x = s.to_dim(&[xi[0], xi[1], 0.0, 0.0]);
        assert!((d.passive_output(x[0], x[1]) - y).abs() < 1e-12 * y.abs().max(1.0));
        assert!((d.command(x[0], x[1]) + y.atan() / 2.0).abs() < 1e-14);
        // passivity (6.26): dΦ/dt_s = ∂Φ/∂ξ f(ξ,0,0) + y_r u_δ, and the first term is ≤ 0
        // near the origin (the open-loop reduced model is exponentially stable)
        let dphi_u = grad[0] * fu[0] + grad[1] * fu[1];
        let dphi_0 = grad[0] * f0[0] + grad[1] * f0[1];
        assert!((dphi_u - dphi_0 - y * u).abs() < 1e-12);
        assert!(dphi_0 <= 1e-15, "dΦ/dt at u = 0 is {dphi_0} at {xi:?}");
    }
}

// ------------------------------------------------------------- the PI loop (sagittal::pi_loop)

/// Central differences of a closed-loop field at `y0`, step 1e-6 scaled to each state.
fn fd_jacobian<const N: usize>(f: impl Fn(&[f64; N]) -> [f64; N], y0: &[f64; N]) -> nalgebra::SMatrix<f64, N, N> {
    let mut j = nalgebra::SMatrix::<f64, N, N>::zeros();
    for k in 0..N {
        let h = 1e-6 * y0[k].abs().max(1.0);
        let (mut a, mut b) = (*y0, *y0);
        a[k] += h;
        b[k] -= h;
        let (fa, fb) = (f(&a), f(&b));
        for i in 0..N {
            j[(i, k)] = (fa[i] - fb[i]) / (2.0 * h);
        }
    }
    j
}

/// Every eigenvalue of `got` has one of `want` within `rel` of its modulus.
fn same_spectrum(got: &[nalgebra::Complex<f64>], want: &[nalgebra::Complex<f64>], rel: f64) -> Result<(), String> {
    if got.len() != want.len() {
        return Err(format!("{} vs {} eigenvalues", got.len(), want.len()));
    }
    for z in want {
        let d = got.iter().map(|w| (w - z).norm()).fold(f64::INFINITY, f64::min);
        if d > rel * z.norm() {
            return Err(format!("eigenvalue {z} has no match within {rel} relative in {got:?} (nearest {d})"));
        }
    }
    Ok(())
}

#[test]
fn pi_loop_eigenvalues_agree_with_finite_differences_of_the_closed_loop_field() {
    use glidefish::sagittal::pi_loop;
    use glidefish::stability::assess;
    for k_fd in [SagittalParams::K_FD_PRINTED, SagittalParams::K_FD_DECIMAL_VARIANT] {
        let m = model(k_fd);
        let eq = m.equilibrium().unwrap();
        let tau = m.p.actuator_tau;
        // the default, a gain past the K_i boundary, and a stiffer K_p
        for (k_p, k_i) in [(0.5, 0.1), (0.5, 1.2), (1.0, 0.3)] {
            let a = pi_loop::analyse(&m, &eq, k_p, k_i).unwrap();
            let law = pi_loop::law_at(&eq, k_p, k_i);
            let y6 = pi_loop::equilibrium_with_actuator(&eq, &law);
            let j6 = fd_jacobian(|y| pi_loop::field_with_actuator(&m, &law, tau, y), &y6);
            let y5 = pi_loop::equilibrium_without_actuator(&eq, &law);
            let j5 = fd_jacobian(|y| pi_loop::field_without_actuator(&m, &law, y), &y5);
            // 1e-6 relative: central differences with h = 1e-6 are accurate to ~1e-10 here
            // (truncation h², rounding ε/h), so 1e-6 leaves room but catches a wrong term.
            same_spectrum(&assess(&j6).unwrap().eigenvalues, &a.with_actuator.eigenvalues, 1e-6).unwrap_or_else(|e| panic!("K_Fδ {k_fd}, K_p {k_p}, K_i {k_i}, with actuator: {e}"));
            same_spectrum(&assess(&j5).unwrap().eigenvalues, &a.without_actuator.eigenvalues, 1e-6).unwrap_or_else(|e| panic!("K_Fδ {k_fd}, K_p {k_p}, K_i {k_i}, no actuator: {e}"));
            assert_eq!(a.with_actuator.eigenvalues.len(), 6);
            assert_eq!(a.without_actuator.eigenvalues.len(), 5);
        }
    }
}

/// The default PI baseline (K_p = 0.5, K_i = 0.1 1/s) is locally stable with either K_Fδ;
/// the largest real part and the oscillatory pair are kept as a regression to 1e-6 relative.
#[test]
fn pi_loop_verdicts_for_the_default_gains() {
    use glidefish::sagittal::pi_loop::analyse_params;
    let g = PiGains::default_pi();
    // (K_Fδ, largest Re λ, Re and Im of the oscillatory pair), full loop with actuator (1/s)
    for (k_fd, abscissa, re, im) in [(29.5, -0.1173076320231504, -0.4992289846618507, 2.3074027956023784), (2.95, -0.11444234119933633, -0.5284853523846754, 2.262312241246421)] {
        let a = analyse_params(&SagittalParams::CHAPTER6.with_k_fd(k_fd), g.k_p, g.k_i).unwrap();
        assert!(a.with_actuator.stable && a.without_actuator.stable, "K_Fδ {k_fd}: {:?}", a.with_actuator.eigenvalues);
        let got = a.with_actuator.spectral_abscissa;
        assert!((got - abscissa).abs() < 1e-6 * abscissa.abs(), "K_Fδ {k_fd}: abscissa {got}");
        let pair = a.with_actuator.eigenvalues.iter().find(|z| z.im > 0.0).unwrap();
        assert!((pair.re - re).abs() < 1e-6 * re.abs() && (pair.im - im).abs() < 1e-6 * im, "K_Fδ {k_fd}: pair {pair}");
    }
}

#[test]
fn pi_loop_ki_boundary_is_where_the_eigenvalues_cross() {
    use glidefish::sagittal::pi_loop::{analyse_params, ki_boundaries, kp_boundaries};
    // (K_Fδ, K_i boundary at K_p = 0.5 (1/s), K_p boundaries at K_i = 0.1 1/s)
    for (k_fd, ki_b, kp_lo, kp_hi) in [(29.5, 0.5903460906, 0.0478917577, 1.4501869701), (2.95, 0.5930326050, 0.0468215409, 1.3574325987)] {
        let p = SagittalParams::CHAPTER6.with_k_fd(k_fd);
        let b = ki_boundaries(&p, 0.5, Criterion::WithActuator, 0.01, 10.0, 60).unwrap();
        assert_eq!(b.len(), 1, "K_Fδ {k_fd}: {b:?}");
        assert!(!b[0].stable_above && (b[0].value - ki_b).abs() < 1e-6, "K_Fδ {k_fd}: {b:?}");
        // both sides by the eigenvalues: an oscillatory pair (ω ≈ 2.2 rad/s) crosses
        let below = analyse_params(&p, 0.5, b[0].value * (1.0 - 1e-4)).unwrap().with_actuator;
        let above = analyse_params(&p, 0.5, b[0].value * (1.0 + 1e-4)).unwrap().with_actuator;
        assert!(below.stable && !above.stable, "below {:?} above {:?}", below.eigenvalues, above.eigenvalues);
        let crossing = above.eigenvalues.iter().find(|z| z.re > 0.0).unwrap();
        assert!(crossing.re < 1e-3 && (crossing.im.abs() - 2.2).abs() < 0.1, "{crossing}");
        // in K_p at K_i = 0.1: unstable for too little K_p and for too much
        let b = kp_boundaries(&p, 0.1, Criterion::WithActuator, 0.01, 10.0, 60).unwrap();
        assert_eq!(b.len(), 2, "K_Fδ {k_fd}: {b:?}");
        assert!(b[0].stable_above && (b[0].value - kp_lo).abs() < 1e-6, "{b:?}");
        assert!(!b[1].stable_above && (b[1].value - kp_hi).abs() < 1e-6, "{b:?}");
        assert!(!analyse_params(&p, b[0].value * 0.99, 0.1).unwrap().with_actuator.stable);
        assert!(analyse_params(&p, b[0].value * 1.01, 0.1).unwrap().with_actuator.stable);
        assert!(!analyse_params(&p, b[1].value * 1.01, 0.1).unwrap().with_actuator.stable);
    }
    // the block tests are not a PI criterion
    assert!(ki_boundaries(&SagittalParams::CHAPTER6, 0.5, Criterion::Blocks, 0.01, 10.0, 10).is_err());
}

/// The linear verdict shows in the sampled nonlinear loop: from 1° off the equilibrium,
/// K_i at half the boundary settles and K_i at twice the boundary does not. (Near the
/// boundary the 50 Hz sampling matters: the sampled loop loses stability between
/// K_i = 0.55 and 0.57 1/s, before the continuous 0.590, so the test stays a factor 2 away.)
#[test]
fn pi_loop_verdicts_show_in_simulation() {
    use glidefish::sagittal::pi_loop::analyse;
    for k_fd in [SagittalParams::K_FD_PRINTED, SagittalParams::K_FD_DECIMAL_VARIANT] {
        let m = model(k_fd);
        let eq = m.equilibrium().unwrap();
        let mut s = RunSettings::dissertation();
        s.initial = [eq.x[0], eq.x[1] - 1f64.to_radians(), eq.x[2], 0.0];
        for (k_i, stable) in [(0.3, true), (1.2, false)] {
            assert_eq!(analyse(&m, &eq, 0.5, k_i).unwrap().with_actuator.stable, stable);
            let mut c = PiController::new(PiGains { k_p: 0.5, k_i, ..PiGains::default() }, eq.x[1]).unwrap();
            let r = run(&m, &mut c, &s);
            let late = r.samples.iter().filter(|x| x.t > 50.0).map(|x| (x.x[1] - eq.x[1]).abs()).fold(0.0, f64::max);
            if stable {
                assert!(r.metrics.settling_time.is_some_and(|t| t < 30.0), "K_Fδ {k_fd}, K_i {k_i}: {:?}", r.metrics);
                assert!(late < 1e-3 * 1f64.to_radians(), "late error {}°", late.to_degrees());
            } else {
                // the 1° error grows until the ±45° saturation bounds it
                assert!(r.metrics.settling_time.is_none(), "K_Fδ {k_fd}, K_i {k_i}");
                assert!(late > 10f64.to_radians(), "late error {}°", late.to_degrees());
                assert!((r.metrics.peak_command - 45f64.to_radians()).abs() < 1e-12);
            }
        }
    }
}
