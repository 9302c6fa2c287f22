//! Chapter 6, the sampled loop: the exact linearised one-period map of `sagittal::sampled`
//! against the simulator's own one-period map, its limit T → 0, and its verdicts and
//! boundaries at 50 Hz against simulation.

use glidefish::control::glide::GlideController;
use glidefish::control::passivity::PassivityController;
use glidefish::control::pid::{PiController, PiGains};
use glidefish::sagittal::closed_loop::{self, passivity_design};
use glidefish::sagittal::model::Equilibrium;
use glidefish::sagittal::observer::{design, ObserverSettings};
use glidefish::sagittal::sampled::{self, analyse_memoryless, analyse_memoryless_fed, analyse_pi, analyse_pi_fed, p_law, Fed, SampledLoop};
use glidefish::sagittal::simulate::{one_period, one_period_observed, simulate, Feedback, RunSettings, SampleState};
use glidefish::sagittal::{pi_loop, SagittalModel, SagittalParams};
use glidefish::sim::dopri::DopriOptions;
use nalgebra::{Complex, DMatrix};

const KC: [f64; 5] = [1.0, 2.0, 3.0, 5.0, 10.0];
const T50: f64 = 0.02;

fn model(k_fd: f64, tau: f64) -> (SagittalModel, Equilibrium) {
    let m = SagittalModel::new(SagittalParams::CHAPTER6.with_k_fd(k_fd).with_actuator_tau(tau)).unwrap();
    let eq = m.equilibrium().unwrap();
    (m, eq)
}

/// Tight tolerances, so that the integration error (~1e-13 of the state) divided by the
/// difference step (1e-6) stays far below the 1e-6 the test asks for.
fn tight() -> DopriOptions {
    DopriOptions { rtol: 1e-13, atol: 1e-16, ..Default::default() }
}

/// The controller whose one-period map is differentiated: a fresh one per evaluation,
/// put in the state the discrete model says (for PI: the integral z_{k−1}, last update
/// one period ago).
enum Ctl {
    Passivity(f64),
    P(f64),
    Pi(f64, f64),
}

/// The controller of `ctl`, fresh, in the state the discrete model says: for PI the integral
/// z_{k−1} (the last entry of `w`), last updated one period before `t`.
enum Made {
    Passivity(PassivityController),
    Pi(PiController),
}

impl Made {
    fn new(m: &SagittalModel, eq: &Equilibrium, ctl: &Ctl, w: &[f64], t: f64, period: f64) -> Self {
        match *ctl {
            Ctl::Passivity(k_c) => Made::Passivity(PassivityController::new(passivity_design(m, eq, k_c).unwrap())),
            Ctl::P(k_p) => Made::Pi(PiController::new(PiGains { k_p, k_i: 0.0, ..Default::default() }, eq.x[1]).unwrap()),
            Ctl::Pi(k_p, k_i) => {
                let mut pi = PiController::new(PiGains { k_p, k_i, ..Default::default() }, eq.x[1]).unwrap();
                pi.set_state(*w.last().unwrap(), Some(t - period));
                Made::Pi(pi)
            }
        }
    }

    fn controller(&mut self) -> &mut dyn GlideController {
        match self {
            Made::Passivity(c) => c,
            Made::Pi(c) => c,
        }
    }

    /// The discrete state after the period, appended to `out`: z_k for PI.
    fn push_state(&self, ctl: &Ctl, out: &mut Vec<f64>) {
        if let (Ctl::Pi(..), Made::Pi(pi)) = (ctl, self) {
            out.push(pi.integral());
        }
    }
}

/// The plant (and δ if τ > 0) of a sample state, and where the rest of `w` begins.
fn plant_part(m: &SagittalModel, w: &[f64]) -> (SampleState, usize) {
    let tau = m.p.actuator_tau;
    let state = SampleState { x: [w[0], w[1], w[2], w[3]], delta: if tau > 0.0 { w[4] } else { 0.0 } };
    (state, if tau > 0.0 { 5 } else { 4 })
}

fn plant_out(m: &SagittalModel, s1: &SampleState) -> Vec<f64> {
    let mut out = s1.x.to_vec();
    if m.p.actuator_tau > 0.0 {
        out.push(s1.delta);
    }
    out
}

/// The simulator's one-period map w_k → w_{k+1} in the coordinates of `sampled` (plant,
/// δ if τ > 0, z_{k−1} for PI), by `simulate::one_period`.
fn simulator_map(m: &SagittalModel, eq: &Equilibrium, ctl: &Ctl, w: &[f64], t: f64, period: f64) -> Vec<f64> {
    let (state, _) = plant_part(m, w);
    let mut c = Made::new(m, eq, ctl, w, t, period);
    let (s1, _) = one_period(m, eq, c.controller(), &state, t, period, tight()).unwrap();
    let mut out = plant_out(m, &s1);
    c.push_state(ctl, &mut out);
    out
}

fn sampled_loop(m: &SagittalModel, eq: &Equilibrium, ctl: &Ctl, period: f64) -> SampledLoop {
    match *ctl {
        Ctl::Passivity(k_c) => analyse_memoryless(m, eq, &passivity_design(m, eq, k_c).unwrap(), period, "").unwrap(),
        Ctl::P(k_p) => analyse_memoryless(m, eq, &p_law(eq, k_p), period, "").unwrap(),
        Ctl::Pi(k_p, k_i) => analyse_pi(m, eq, k_p, k_i, period).unwrap(),
    }
}

/// Check that `s.matrix` is the Jacobian of `map` at its fixed point `w0`: central
/// differences, step 1e-6 in every coordinate, each column to 1e-6 of its largest entry.
fn assert_is_the_jacobian(map: impl Fn(&[f64]) -> Vec<f64>, w0: &[f64], s: &SampledLoop, what: &str) {
    let n = s.matrix.nrows();
    assert_eq!(w0.len(), n, "{what}: {:?}", s.states);
    let f0 = map(w0);
    assert!(f0.iter().zip(w0).all(|(a, b)| (a - b).abs() < 1e-12), "{what}: the equilibrium is not a fixed point: {f0:?}");
    let h = 1e-6;
    let mut fd = DMatrix::zeros(n, n);
    for j in 0..n {
        let (mut wp, mut wm) = (w0.to_vec(), w0.to_vec());
        wp[j] += h;
        wm[j] -= h;
        let (fp, fm) = (map(&wp), map(&wm));
        for i in 0..n {
            fd[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    for j in 0..n {
        let col = s.matrix.column(j).abs().max();
        let dev = (fd.column(j) - s.matrix.column(j)).abs().max();
        assert!(dev <= 1e-6 * col, "{what}, column {j} ({}): deviation {dev:e} of {col:e}\nFD {fd}\nM {}", s.states[j], s.matrix);
    }
}

#[test]
fn the_discrete_matrix_is_the_linearisation_of_the_simulators_one_period_map() {
    // central differences of simulate::one_period (the code every sample of `simulate`
    // runs) about the equilibrium, step 1e-6 in every coordinate: truncation O(h²) ~ 1e-12,
    // integration error / h ~ 1e-13/1e-6 = 1e-7 of a column at worst.
    let cases = [
        (29.5, 0.01, Ctl::Passivity(2.0)),
        (2.95, 0.01, Ctl::Passivity(2.0)),
        (29.5, 0.01, Ctl::Passivity(10.0)),
        (29.5, 0.01, Ctl::P(0.5)),
        (29.5, 0.01, Ctl::Pi(0.5, 0.1)),
        (2.95, 0.01, Ctl::Pi(0.5, 0.56)),
        (29.5, 0.0, Ctl::Passivity(2.0)),
        (29.5, 0.0, Ctl::Pi(0.5, 0.1)),
    ];
    for (k_fd, tau, ctl) in &cases {
        let (m, eq) = model(*k_fd, *tau);
        for &period in &[T50, 0.1] {
            let s = sampled_loop(&m, &eq, ctl, period);
            let mut w0: Vec<f64> = eq.x.to_vec();
            if *tau > 0.0 {
                w0.push(0.0);
            }
            if matches!(ctl, Ctl::Pi(..)) {
                w0.push(0.0);
            }
            assert_is_the_jacobian(|w| simulator_map(&m, &eq, ctl, w, 3.0, period), &w0, &s, &format!("K_Fδ {k_fd}, τ {tau}, T {period}"));
        }
    }
}

/// max over continuous eigenvalues λ of min over sampled rates |ln z/T − λ| / max(|λ|, 1).
fn rate_error(rates: &[Complex<f64>], cont: &[Complex<f64>]) -> f64 {
    assert_eq!(rates.len(), cont.len());
    cont.iter().map(|l| rates.iter().map(|r| (r - l).norm()).fold(f64::INFINITY, f64::min) / l.norm().max(1.0)).fold(0.0, f64::max)
}

#[test]
fn as_the_period_shrinks_the_sampled_rates_tend_to_the_continuous_eigenvalues() {
    // Holding u_k = K y_k over [t_k, t_k + T) is the continuous law delayed by T/2 on
    // average, so ln z/T = λ + O(T): the error must halve with T (first order) and be small
    // at T = 1e-4 s, where λT ≤ 0.01 for the fastest (actuator) mode.
    let (m, eq) = model(2.95, 0.01);
    let d = passivity_design(&m, &eq, 2.0).unwrap();
    let cont_pass = closed_loop::analyse(&m, &eq, &d, "").with_actuator.eigenvalues;
    let cont_pi = pi_loop::analyse(&m, &eq, 0.5, 0.1).unwrap().with_actuator.eigenvalues;
    for (name, cont, f) in [
        ("passivity K_C = 2", &cont_pass, Box::new(|t: f64| analyse_memoryless(&m, &eq, &d, t, "").unwrap()) as Box<dyn Fn(f64) -> SampledLoop>),
        ("PI 0.5, 0.1/s", &cont_pi, Box::new(|t: f64| analyse_pi(&m, &eq, 0.5, 0.1, t).unwrap())),
    ] {
        let errs: Vec<f64> = [4e-4, 2e-4, 1e-4].iter().map(|&t| rate_error(&f(t).rates, cont)).collect();
        eprintln!("{name}: relative rate errors at T = 0.4, 0.2, 0.1 ms: {errs:?}");
        for w in errs.windows(2) {
            let ratio = w[1] / w[0];
            assert!((0.45..0.55).contains(&ratio), "{name}: not first order, errors {errs:?}");
        }
        assert!(errs[2] < 0.01, "{name}: {errs:?}");
        // the verdict agrees with the continuous one at a short period
        let s = f(1e-4);
        assert_eq!(s.stable, cont.iter().all(|l| l.re < 0.0), "{name}");
    }
}

#[test]
fn pinned_passivity_verdicts_at_50_hz() {
    // (K_Fδ, [stable at 50 Hz for K_C = 1, 2, 3, 5, 10])
    for (k_fd, want) in [(29.5, [false, false, false, false, true]), (2.95, [true; 5])] {
        let (m, eq) = model(k_fd, 0.01);
        for (k_c, w) in KC.iter().zip(want) {
            let s = analyse_memoryless(&m, &eq, &passivity_design(&m, &eq, *k_c).unwrap(), T50, "").unwrap();
            let c = closed_loop::analyse(&m, &eq, &passivity_design(&m, &eq, *k_c).unwrap(), "").with_actuator;
            eprintln!("K_Fδ {k_fd} K_C {k_c}: ρ = {:.9}, max rate {:.6} 1/s (continuous abscissa {:.6})", s.spectral_radius, s.max_rate, c.spectral_abscissa);
            assert_eq!(s.stable, w, "K_Fδ {k_fd}, K_C {k_c}: ρ = {}", s.spectral_radius);
        }
    }
}

#[test]
fn the_50_hz_ki_boundary_lies_in_the_simulation_bracket_and_simulation_agrees() {
    let p = SagittalParams::CHAPTER6;
    let cont = pi_loop::ki_boundaries(&p, 0.5, closed_loop::Criterion::WithActuator, 0.001, 100.0, 120).unwrap();
    let b = sampled::pi_ki_boundaries(&p, 0.5, T50, &Fed::TrueState, 0.001, 100.0, 120).unwrap();
    eprintln!("K_i boundary at K_p = 0.5: continuous {cont:?}, 50 Hz {b:?}");
    assert_eq!(b.len(), 1);
    let k = b[0].value;
    assert!(!b[0].stable_above);
    // docs/chapter6.md: at 50 Hz K_i = 0.55 decays and 0.57 grows
    assert!(k > 0.55 && k < 0.57, "{k}");
    assert!(k < cont[0].value);
    // just inside and just outside (±2 %), from 0.01° below θ_ge so that the motion stays
    // linear (from 1° the growing oscillation leaves the linear range within 200 s): the
    // envelope of the glide-angle error over the last 50 s shrinks / grows, by the factor
    // the spectral radius predicts (within 1 %: by then the other modes have decayed by
    // e^{−0.11·100}, and the sampled peak of a 2.2 rad/s oscillation is within
    // cos(2.2·0.01) ≈ 0.9998 of the true one)
    let (m, eq) = model(29.5, 0.01);
    for (k_i, grows) in [(0.98 * k, false), (1.02 * k, true)] {
        let mut s = RunSettings::dissertation();
        s.initial = [eq.x[0], eq.x[1] - 0.01f64.to_radians(), eq.x[2], 0.0];
        s.duration = 200.0;
        let mut c = PiController::new(PiGains { k_p: 0.5, k_i, ..Default::default() }, eq.x[1]).unwrap();
        let r = simulate(&m, &eq, &mut c, &s).unwrap();
        let env = |a: f64, b: f64| r.samples.iter().filter(|x| x.t >= a && x.t < b).map(|x| (x.x[1] - eq.x[1]).abs()).fold(0.0, f64::max);
        let ratio = env(150.0, 200.0) / env(100.0, 150.0);
        let sl = analyse_pi(&m, &eq, 0.5, k_i, T50).unwrap();
        let predicted = (sl.max_rate * 50.0).exp();
        eprintln!("K_i = {k_i}: envelope ratio over 50 s {ratio}, predicted {predicted}");
        assert_eq!(ratio > 1.0, grows, "K_i = {k_i}: {ratio}");
        assert_eq!(sl.stable, !grows);
        assert!((ratio / predicted - 1.0).abs() < 0.01, "K_i = {k_i}: {ratio} vs {predicted}");
    }
}

/// The simulator's one-period map with observer feedback, (plant, δ, x̂ [, z_{k−1}]) →
/// next, by `simulate::one_period_observed`.
fn observed_simulator_map(m: &SagittalModel, eq: &Equilibrium, ctl: &Ctl, gain: [f64; 4], w: &[f64], t: f64, period: f64) -> Vec<f64> {
    let (state, n) = plant_part(m, w);
    let estimate = [w[n], w[n + 1], w[n + 2], w[n + 3]];
    let mut c = Made::new(m, eq, ctl, w, t, period);
    let (s1, e1, _) = one_period_observed(m, eq, c.controller(), gain, &state, estimate, t, period, tight()).unwrap();
    let mut out = plant_out(m, &s1);
    out.extend(e1);
    c.push_state(ctl, &mut out);
    out
}

#[test]
fn with_observer_feedback_the_discrete_matrix_is_the_linearisation_of_the_simulators_map() {
    // as above, through the observer: its RK4 sub-steps are linear in the deviations up to
    // O(h²) of the difference step, so the same 1e-6 holds
    let cases = [(29.5, 0.01, Ctl::Passivity(2.0)), (2.95, 0.01, Ctl::Passivity(2.0)), (29.5, 0.01, Ctl::P(0.5)), (29.5, 0.01, Ctl::Pi(0.5, 0.1)), (29.5, 0.0, Ctl::Passivity(5.0))];
    let fed = Fed::Observer(ObserverSettings::default());
    for (k_fd, tau, ctl) in &cases {
        let (m, eq) = model(*k_fd, *tau);
        // the gain `Fed::Observer` designs with these weights, for the simulator's observer
        let gain = design(&m, &eq, &ObserverSettings::default()).unwrap().gain;
        for &period in &[T50, 0.1] {
            let s = match *ctl {
                Ctl::Passivity(k_c) => analyse_memoryless_fed(&m, &eq, &passivity_design(&m, &eq, k_c).unwrap(), &fed, period, "").unwrap(),
                Ctl::P(k_p) => analyse_memoryless_fed(&m, &eq, &p_law(&eq, k_p), &fed, period, "").unwrap(),
                Ctl::Pi(k_p, k_i) => analyse_pi_fed(&m, &eq, k_p, k_i, &fed, period).unwrap(),
            };
            let mut w0: Vec<f64> = eq.x.to_vec();
            if *tau > 0.0 {
                w0.push(0.0);
            }
            w0.extend(eq.x);
            if matches!(ctl, Ctl::Pi(..)) {
                w0.push(0.0);
            }
            assert_is_the_jacobian(|w| observed_simulator_map(&m, &eq, ctl, gain, w, 3.0, period), &w0, &s, &format!("observer feedback, K_Fδ {k_fd}, τ {tau}, T {period}"));
        }
    }
}

#[test]
fn observer_feedback_moves_the_50_hz_ki_boundary_and_simulation_agrees() {
    // With the law on the observer's estimate the PI loop at 50 Hz stays stable past the
    // true-state boundary (0.5649/s, above): search the observed map's boundary, then
    // simulate with observer feedback (no noise) just inside and just outside it, as above.
    let (m, eq) = model(29.5, 0.01);
    let fed = Fed::Observer(ObserverSettings::default());
    let b = sampled::pi_ki_boundaries(&SagittalParams::CHAPTER6, 0.5, T50, &fed, 0.001, 100.0, 120).unwrap();
    assert_eq!(b.len(), 1, "{b:?}");
    assert!(!b[0].stable_above);
    let k = b[0].value;
    // the boundary the scan found is where the analysed loop's spectral radius is 1
    assert!((analyse_pi_fed(&m, &eq, 0.5, k, &fed, T50).unwrap().spectral_radius - 1.0).abs() < 1e-8);
    eprintln!("50 Hz K_i boundary at K_p = 0.5 with observer feedback: {k}");
    let true_state = sampled::pi_ki_boundaries(&SagittalParams::CHAPTER6, 0.5, T50, &Fed::TrueState, 0.001, 100.0, 120).unwrap()[0].value;
    assert!(k > true_state + 0.02, "{k} vs {true_state}");
    for (k_i, grows) in [(0.98 * k, false), (1.02 * k, true)] {
        let mut s = RunSettings::dissertation();
        s.initial = [eq.x[0], eq.x[1] - 0.01f64.to_radians(), eq.x[2], 0.0];
        s.duration = 200.0;
        s.observer = Some(ObserverSettings::default());
        s.feedback = Feedback::Observer;
        s.noise_std = 0.0;
        let mut c = PiController::new(PiGains { k_p: 0.5, k_i, ..Default::default() }, eq.x[1]).unwrap();
        let r = simulate(&m, &eq, &mut c, &s).unwrap();
        let env = |a: f64, b: f64| r.samples.iter().filter(|x| x.t >= a && x.t < b).map(|x| (x.x[1] - eq.x[1]).abs()).fold(0.0, f64::max);
        let ratio = env(150.0, 200.0) / env(100.0, 150.0);
        let sl = analyse_pi_fed(&m, &eq, 0.5, k_i, &fed, T50).unwrap();
        let predicted = (sl.max_rate * 50.0).exp();
        eprintln!("K_i = {k_i}, observer feedback: envelope ratio over 50 s {ratio}, predicted {predicted}; true-state analysis says ρ = {}", analyse_pi(&m, &eq, 0.5, k_i, T50).unwrap().spectral_radius);
        assert_eq!(ratio > 1.0, grows, "K_i = {k_i}: {ratio}");
        assert_eq!(sl.stable, !grows);
        assert!((ratio / predicted - 1.0).abs() < 0.01, "K_i = {k_i}: {ratio} vs {predicted}");
    }
}
