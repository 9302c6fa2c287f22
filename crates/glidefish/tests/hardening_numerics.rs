//! Issue 16, "numerics that cannot hang" and the range grammar: each case ran for ever,
//! panicked or returned a wrong "success" before; every test body runs under a wall-clock
//! limit, so that a regression fails instead of hanging the suite.

use std::sync::mpsc;
use std::time::Duration;

use glidefish::dynamics::{Controls, Model};
use glidefish::ensemble::basin::{self, Band, BasinSpec, BasinSpecError, Ending};
use glidefish::ensemble::basin_map;
use glidefish::equilibrium::{glide, spiral, sweep, Damping, EquilibriumError, NewtonError, NewtonOptions};
use glidefish::lti;
use glidefish::sim::dopri::{Dopri5, DopriError, DopriOptions};
use glidefish::sim::{ControlSchedule, InitialState, SimConfig, SimError, Simulator};
use glidefish::stability::{self, StabilityError};
use glidefish::units::range::{self, RangeError};
use glidefish::units::Dimension;
use glidefish::vehicle::builtin;
use nalgebra::{dmatrix, SMatrix, SVector};

/// Run `f` on its own thread and fail if it does not finish within `secs` seconds.
fn within<T: Send + 'static>(secs: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(secs)).unwrap_or_else(|e| panic!("did not finish within {secs} s ({e:?}): a hang"))
}

#[test]
fn the_inverse_spiral_with_a_huge_curvature_is_a_typed_error_not_a_hang() {
    // `glidefish spiral --curvature 1e308/m --torsion 1.07/m --speed 0.264m/s --damping none`
    // hung in the condition number's SVD of a non-finite Jacobian.
    for damping in [Damping::None, Damping::LineSearch, Damping::TrustRegion] {
        let e = within(30, move || {
            let v = builtin::load("miniature-glider").unwrap();
            let model = Model::new(&v);
            let o = NewtonOptions { damping, ..Default::default() };
            spiral::solve_inverse(&model, 1e308, 1.07, 0.264, 1.0, None, &o).unwrap_err()
        });
        assert!(matches!(e, EquilibriumError::Newton { source: NewtonError::NonFinite { .. }, .. }), "{damping:?}: {e}");
    }
}

#[test]
fn the_condition_number_of_non_finite_or_huge_matrices_returns() {
    let nan = SMatrix::<f64, 3, 3>::from_fn(|r, c| if r == c { f64::NAN } else { 1.0 });
    assert_eq!(within(10, move || glidefish::equilibrium::newton::condition_number(&nan)), f64::INFINITY);
    let huge = SMatrix::<f64, 2, 2>::new(1.7e308, 1e308, -1e308, 1.7e308);
    let c = within(10, move || glidefish::equilibrium::newton::condition_number(&huge));
    assert!(c.is_finite() && c >= 1.0, "{c}");
}

#[test]
fn a_glide_of_a_vehicle_with_a_subnormal_inertia_or_a_huge_mass_reports_its_stability_failure() {
    // J3 = 1e-320 kg·m² and m2 = f64::MAX kg: `glidefish glide` hung in complex_eigenvalues.
    for (name, set) in [("J3 = 1e-320", 0usize), ("m2 = f64::MAX", 1)] {
        let r = within(30, move || {
            let mut v = builtin::load("miniature-glider").unwrap();
            match set {
                0 => v.mass.inertia[2] = 1e-320,
                _ => v.mass.m[1] = f64::MAX,
            }
            let model = Model::new(&v);
            let g = glide::solve(&model, Controls::new(0.03, 0.005, 0.0), None, &NewtonOptions::default()).unwrap();
            g.stability(&model)
        });
        match r {
            Err(EquilibriumError::Stability { source: StabilityError::NonFinite { .. } | StabilityError::NotConverged { .. }, .. }) => {}
            other => panic!("{name}: expected a stability error, got {other:?}"),
        }
    }
}

#[test]
fn assess_refuses_non_finite_matrices_and_caps_the_iteration() {
    let mut a = SMatrix::<f64, 4, 4>::identity();
    a[(2, 1)] = f64::INFINITY;
    assert_eq!(within(10, move || stability::assess(&a)), Err(StabilityError::NonFinite { row: 3, col: 2, value: f64::INFINITY }));
    // entries at the overflow limit: a result or a capped failure, never a hang
    let b = SMatrix::<f64, 4, 4>::from_fn(|r, c| if (r + c) % 2 == 0 { f64::MAX } else { -f64::MAX / 3.0 });
    match within(10, move || stability::assess(&b)) {
        Ok(s) => assert!(s.eigenvalues.iter().all(|z| z.re.is_finite() && z.im.is_finite())),
        Err(e) => assert!(matches!(e, StabilityError::NotConverged { iterations, .. } if iterations == stability::eigen_iteration_cap(4)), "{e}"),
    }
    // an ordinary matrix as before
    let c = SMatrix::<f64, 2, 2>::new(0.0, 1.0, -2.0, -3.0);
    let s = stability::assess(&c).unwrap();
    assert!(s.stable && (s.spectral_abscissa + 1.0).abs() < 1e-12);
}

#[test]
fn care_with_entries_near_the_overflow_limit_is_an_error_not_a_panic() {
    // `lti care {"A":[[1e300,1e300],[1e300,1e300]],"B":[[1],[1]],...}` panicked with
    // "Singular value was NaN" in the PBH test. A = 1e300·[1 1; 1 1] has the eigenvalue 0
    // with left eigenvector (1, −1), which B = (1, 1) does not reach: not stabilisable.
    let e = within(30, || {
        let a = dmatrix![1e300, 1e300; 1e300, 1e300];
        lti::care(&a, &dmatrix![1.0; 1.0], &dmatrix![1.0, 0.0; 0.0, 1.0], &dmatrix![1.0], None).unwrap_err()
    });
    match e {
        lti::LtiError::NoStabilisingSolution { reason } => assert!(reason.contains("not stabilisable") && reason.contains("0.000000"), "{reason}"),
        e => panic!("{e}"),
    }
    let modes = lti::uncontrollable_modes(&dmatrix![1e300, 1e300; 1e300, 1e300], &dmatrix![1.0; 1.0], false).unwrap();
    assert_eq!(modes.len(), 1);
    assert!(modes[0].norm() < 1e290, "{modes:?}");
}

#[test]
fn a_controllable_pair_with_b_1e_minus_200_is_stabilisable_and_solved() {
    // A = [0 1; 2 −1] (eigenvalues 1 and −2), B = 1e-200·(0, 1), Q = I, R = 1e-300: G = BR⁻¹Bᵀ
    // = 1e-100·e₂e₂ᵀ, so P ≈ P₀/1e-100 with P₀ = [8 4; 4 2] the minimal-energy solution of the
    // pair with G₀ = e₂e₂ᵀ (Q negligible), K ≈ (4, 2)·1e200, and the closed loop mirrors the
    // unstable eigenvalue: {−1, −2}. Before, the PBH test compared B with ‖A‖ and called the
    // pair "not stabilisable".
    let a = dmatrix![0.0, 1.0; 2.0, -1.0];
    let b = dmatrix![0.0; 1e-200];
    assert!(lti::is_stabilisable(&a, &b).unwrap());
    assert!(lti::uncontrollable_modes(&a, &b, true).unwrap().is_empty());
    let sol = within(30, move || lti::care(&a, &b, &dmatrix![1.0, 0.0; 0.0, 1.0], &dmatrix![1e-300], None)).unwrap();
    let p0 = &sol.p * 1e-100;
    assert!((p0 - dmatrix![8.0, 4.0; 4.0, 2.0]).norm() < 1e-9, "{}", sol.p);
    assert!((&sol.gain * 1e-200 - dmatrix![4.0, 2.0]).norm() < 1e-9, "{}", sol.gain);
    assert!(sol.residual.relative < 1e-12, "{:?}", sol.residual);
    let re: Vec<f64> = sol.eig_closed.iter().map(|z| z.re).collect();
    assert!((re[0] + 2.0).abs() < 1e-9 && (re[1] + 1.0).abs() < 1e-9, "{re:?}");
    // the same system in well-scaled units gives the same gain direction
    let nice = lti::care(&dmatrix![0.0, 1.0; 2.0, -1.0], &dmatrix![0.0; 1.0], &dmatrix![1e-200, 0.0; 0.0, 1e-200], &dmatrix![1.0], None).unwrap();
    assert!((&nice.gain - dmatrix![4.0, 2.0]).norm() < 1e-9, "{}", nice.gain);
}

#[test]
fn kalman_ranks_of_overflowing_powers_are_errors() {
    let a = dmatrix![1e200, 0.0, 0.0; 0.0, 1e200, 0.0; 0.0, 0.0, 1.0];
    let e = within(10, move || lti::controllability_rank(&a, &dmatrix![1.0; 1.0; 1.0])).unwrap_err();
    assert!(matches!(e, lti::LtiError::NonFinite { name: "the controllability matrix", .. }), "{e}");
}

#[test]
fn a_negative_drag_simulation_stops_early_at_the_step_size_collapse() {
    // CD0 < 0: a 5 s simulation ran 20–30 s to "gave up after 10000000 steps" at t = 4.4 s.
    let r = within(20, || {
        let mut v = builtin::load("miniature-glider").unwrap();
        v.hydro.k_d0 = -v.hydro.k_d0;
        let cfg = SimConfig { duration: 5.0, ..SimConfig::default() };
        let u = Controls::new(0.030, 0.005, 45f64.to_radians());
        let t0 = std::time::Instant::now();
        let r = Simulator::new(&v).simulate(&InitialState::dissertation_spiral_start(), &ControlSchedule::constant(u), &cfg);
        (r.map(|_| ()), t0.elapsed())
    });
    match r.0 {
        Err(SimError::StepSizeCollapse { t, window, remaining, t_end, ref state, .. }) => {
            assert!(t > 0.0 && t < 5.0 && t_end == 5.0 && window == 100_000 && remaining < 10_000_000, "{:?}", r.0);
            assert_eq!(state.len(), 16);
        }
        ref e => panic!("expected a step-size collapse, got {e:?}"),
    }
    assert!(r.1 < Duration::from_secs(10), "took {:?}", r.1);
}

#[test]
fn the_integrator_refuses_a_step_that_does_not_advance_time_and_bounds_its_step_count() {
    // at t = 1e17 s a step the solution needs (≈ 1e-6 s) does not change t
    let f = |_t: f64, y: &SVector<f64, 1>| SVector::from([-1e6 * y[0]]);
    let mut s = Dopri5::new(&f, 1e17, SVector::from([1.0]), DopriOptions::default()).unwrap();
    let e = within(10, move || loop {
        if let Err(e) = s.step(&f, 2e17) {
            break e;
        }
    });
    assert!(matches!(e, DopriError::StepSizeUnderflow { t, .. } if t == 1e17), "{e}");
    let o = DopriOptions { max_steps: 0, ..Default::default() };
    assert!(matches!(Dopri5::new(&f, 0.0, SVector::from([1.0]), o), Err(DopriError::InvalidOptions(_))));
}

fn spec(model: &Model, check_interval: f64) -> BasinSpec<'_> {
    BasinSpec {
        model,
        controls: Controls::new(0.03, 0.005, 45f64.to_radians()),
        target: [0.0; 8],
        band: Band::default(),
        dwell: 5.0,
        max_time: 200.0,
        check_interval,
        integrator: DopriOptions { rtol: 1e-6, atol: 1e-9, ..Default::default() },
    }
}

#[test]
fn a_subnormal_check_interval_is_refused_and_a_basin_run_returns() {
    // `basin --check-interval 1e-320s` never advanced time.
    let v = builtin::load("miniature-glider").unwrap();
    let model = Model::new(&v);
    let s = spec(&model, 1e-320);
    match s.validate() {
        Err(BasinSpecError::OutOfRange { field: "check_interval", value, .. }) => assert_eq!(value, 1e-320),
        other => panic!("{other:?}"),
    }
    assert!(spec(&model, 0.1).validate().is_ok());
    assert!(spec(&model, 2e-5).validate().is_ok());
    assert!(spec(&model, 1.9e-5).validate().is_err());
    let o = within(10, move || {
        let v = builtin::load("miniature-glider").unwrap();
        let model = Model::new(&v);
        basin::run(&spec(&model, 1e-320), 0.1, -0.2, 0.0, [0.3, 0.0, 0.0], [0.0; 3])
    });
    assert_eq!(o.ending, Ending::Failed);
}

#[test]
fn newton_options_outside_their_bounds_are_typed_errors() {
    // `--tolerance 1e308` returned the initial guess as "converged".
    let v = builtin::load("miniature-glider").unwrap();
    let model = Model::new(&v);
    let o = NewtonOptions { residual_tolerance: 1e308, ..Default::default() };
    match spiral::solve(&model, Controls::new(0.03, 0.005, 45f64.to_radians()), None, &o) {
        Err(e) => {
            let s = e.to_string();
            assert!(s.contains("residual_tolerance") && s.contains("1e-15 to 1e-3"), "{s}");
        }
        Ok(s) => panic!("converged with tolerance 1e308 in {} iterations", s.newton.iterations),
    }
    for (o, field) in [
        (NewtonOptions { residual_tolerance: f64::NAN, ..Default::default() }, "residual_tolerance"),
        (NewtonOptions { residual_tolerance: 0.0, ..Default::default() }, "residual_tolerance"),
        (NewtonOptions { max_iterations: 0, ..Default::default() }, "max_iterations"),
        (NewtonOptions { max_iterations: 1_000_000, ..Default::default() }, "max_iterations"),
        (NewtonOptions { max_condition: 0.5, ..Default::default() }, "max_condition"),
    ] {
        assert!(matches!(o.validate(), Err(NewtonError::InvalidOptions { field: f, .. }) if f == field), "{o:?}");
    }
    assert!(NewtonOptions::default().validate().is_ok());
}

#[test]
fn range_counts_do_not_wrap_and_grids_are_never_empty() {
    // `sweep spiral --m0 10g..40g:1e-30g`: floor((b−a)/h)+1 saturated and wrapped to 0.
    let e = range::values("10g..40g:1e-30g", Dimension::MASS).unwrap_err();
    assert_eq!(e.to_string(), "range 10g..40g step 1e-30g gives 3e31 points; at most 10,000,000 allowed");
    assert!(matches!(range::values("-20deg..20deg:1e-30deg", Dimension::ANGLE), Err(RangeError::TooManyPoints { .. })));
    assert!(range::values("10g..40g:5g", Dimension::MASS).unwrap().len() == 7);
    let v = builtin::load("miniature-glider").unwrap();
    let e = sweep::spiral_grid(&v, &[], &[0.005], &[0.7], &NewtonOptions::default()).unwrap_err();
    assert_eq!(e.to_string(), "no values of m0: a sweep needs at least one point");
}

#[test]
fn a_summary_of_no_converged_rows_has_no_times_not_nan() {
    let s = basin_map::summarize(&[]);
    assert_eq!((s.starts, s.converged, s.median_time_s, s.p90_time_s), (0, 0, None, None));
}
