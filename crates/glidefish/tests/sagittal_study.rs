//! The studies of Chapter 6 through the library's typed API (what `glidefish sagittal
//! stability` and `sagittal run` print, without the CLI).

use glidefish::sagittal::closed_loop::Criterion;
use glidefish::sagittal::sampled::Fed;
use glidefish::sagittal::study::run::{self, ControllerKind, ControllerSpec, Preset, RunRequest};
use glidefish::sagittal::study::stability::{self, StabilityRequest, StabilityRow, Verdict, INTEGRATOR_STATE};
use glidefish::sagittal::{SagittalError, SagittalParams};

fn request(k_c: &[f64]) -> StabilityRequest {
    StabilityRequest { k_c: k_c.to_vec(), scan_points: 40, ..StabilityRequest::default() }
}

#[test]
fn the_gain_study_finds_the_kc_boundary_of_the_printed_model() {
    let study = stability::run(&request(&[2.0, 10.0])).unwrap();
    assert_eq!(study.models.len(), 1);
    let m = &study.models[0];
    assert_eq!(m.params.k_fd, 29.5);
    // the full loop with actuator is unstable below K_C ≈ 5.7469 (as the CLI prints it)
    let b = m.kc_boundaries_of(Criterion::WithActuator);
    let upper = b.last().unwrap();
    assert!(upper.stable_above && (upper.value - 5.746913).abs() < 1e-5, "{b:?}");
    assert!(m.kc_boundaries_of(Criterion::Blocks).is_empty());
    let report = study.report();
    assert_eq!(report.rows.len(), 2);
    let StabilityRow::Passivity(r2) = &report.rows[0] else { panic!("a passivity row") };
    let StabilityRow::Passivity(r10) = &report.rows[1] else { panic!("a passivity row") };
    assert!(!r2.full_loop.stable_with_actuator && r10.full_loop.stable_with_actuator);
    assert_eq!(r2.blocks.blocks_hurwitz, Verdict::Known(true));
    assert_eq!(r2.blocks.block_argument_misleads, Verdict::Known(true));
    assert_eq!(r10.blocks.block_argument_misleads, Verdict::Known(false));
    assert!(r2.printed_632_max_rel_deviation < 1e-12);
    assert!(r2.sampled.is_none());
}

#[test]
fn rows_serialize_with_the_printed_keys_in_order() {
    let study = stability::run(&StabilityRequest { k_p: Some(vec![0.5]), k_i: Some(vec![0.1]), ..request(&[2.0]) }).unwrap();
    let report = study.report();
    let text = serde_json::to_string(&report).unwrap();
    assert!(text.starts_with(r#"{"rows":[{"k_fd_kg_m_rad":29.5,"actuator_tau_s":0.01,"law":"passivity","k_c":2.0,"stable_with_actuator":false,"abscissa_with_actuator_1_s":"#), "{text}");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    assert_eq!((rows[1]["law"].as_str(), rows[1]["k_i_1_s"].as_f64()), (Some("P"), Some(0.0)));
    assert_eq!(rows[1]["fast_block_hurwitz"].as_bool(), Some(true));
    assert_eq!(rows[2]["law"], "PI");
    assert_eq!(rows[2]["blocks_hurwitz"], INTEGRATOR_STATE);
    assert_eq!(rows[2]["eig_fast_block"].as_array().map(Vec::len), Some(0));
    assert_eq!(rows[2]["eig_with_actuator"].as_array().map(Vec::len), Some(6), "plant, actuator and integrator");
    let kc = v["boundaries"][0]["kc_boundaries_with_actuator"].as_str().unwrap();
    assert!(kc.ends_with(":stable_above") && kc.contains(";5.7469"), "{kc}");
    assert!(v["boundaries"][0]["kp_boundaries_with_actuator"].is_string());
    assert!(v["boundaries"][0].get("sample_period_s").is_none());
}

#[test]
fn the_sampled_study_adds_the_one_period_map() {
    let study = stability::run(&StabilityRequest { sample_period: Some(0.02), ..request(&[10.0]) }).unwrap();
    let report = study.report();
    let StabilityRow::Passivity(r) = &report.rows[0] else { panic!("a passivity row") };
    let s = r.sampled.as_ref().unwrap();
    assert_eq!((s.sample_period_s, s.sampled_feedback), (0.02, "true state"));
    assert!(s.sampled_stable && s.sampled_spectral_radius < 1.0);
    // the sampled rate tends to the continuous abscissa for a short period
    assert!((s.sampled_max_rate_1_s - r.full_loop.abscissa_with_actuator_1_s).abs() < 0.05, "{s:?}");
    let b = &report.boundaries[0];
    assert_eq!(b.sample_period_s, Some(0.02));
    let kc = b.kc_boundaries_sampled.as_ref().unwrap();
    // the hold delays the command: sampled at 50 Hz the loop needs a larger K_C (6.24)
    assert!(kc.len() == 1 && kc[0].stable_above && kc[0].value > 6.0 && kc[0].value < 6.5, "{kc:?}");
}

#[test]
fn bad_requests_are_setting_errors() {
    let e = stability::run(&StabilityRequest { scan_points: 1, ..request(&[2.0]) }).unwrap_err();
    assert!(matches!(e, SagittalError::InvalidSetting { field: "scan_points", .. }), "{e}");
    let e = stability::run(&StabilityRequest { fed: Fed::Observer(Default::default()), ..request(&[2.0]) }).unwrap_err();
    assert!(matches!(e, SagittalError::InvalidSetting { field: "feedback", .. }), "{e}");
    let e = stability::run(&StabilityRequest { k_i: Some(vec![0.0]), ..request(&[2.0]) }).unwrap_err();
    assert!(matches!(e, SagittalError::InvalidSetting { field: "k_i", .. }), "{e}");
}

#[test]
fn presets_expand_into_their_controllers() {
    use ControllerSpec::*;
    assert_eq!(Preset::Fig62.controllers(None, &[]), vec![Open, Passivity(2.0)]);
    assert_eq!(Preset::Fig6364.controllers(None, &[]).len(), 5);
    assert_eq!(Preset::PPi.controllers(Some(&[3.0, 4.0]), &[]), vec![Open, Passivity(3.0), P, Pi]);
    let kinds = [ControllerKind::Open, ControllerKind::Passivity, ControllerKind::P];
    assert_eq!(Preset::Custom.controllers(Some(&[1.0, 3.0]), &kinds), vec![Open, Passivity(1.0), Passivity(3.0), P]);
    assert!(Preset::Custom.uses_k_c(&kinds) && !Preset::Custom.uses_k_c(&[ControllerKind::Pi]));
    assert_eq!(Preset::ALL.map(Preset::name), ["fig-6.2", "fig-6.3-6.4", "fig-6.5-6.6", "p-pi", "custom"]);
    assert_eq!(ControllerKind::from_name("pi"), Some(ControllerKind::Pi));
}

#[test]
fn fig_6_2_runs_as_the_cli_runs_it() {
    let req = RunRequest::preset(Preset::Fig62, SagittalParams::CHAPTER6.with_k_fd(2.95));
    let st = run::run(&req).unwrap();
    let rec = st.records();
    assert_eq!(rec.len(), 2);
    assert_eq!((rec[0].scenario, rec[0].controller.as_str()), ("fig-6.2", "open loop"));
    assert_eq!(rec[1].controller, "passivity (K_C = 2)");
    // `glidefish sagittal run --scenario fig-6.2 --k-fd 2.95kg/m/rad --format json` prints
    // settling times 45.83361640887957 s and 8.045337888086207 s
    let (t0, t1) = (rec[0].settling_time_s.unwrap(), rec[1].settling_time_s.unwrap());
    assert!((t0 - 45.83361640887957).abs() < 1e-9 && (t1 - 8.045337888086207).abs() < 1e-9, "{t0} {t1}");
    assert!(rec.iter().all(|r| r.linear_stable && r.sampled_stable && r.observer.is_none()));
    let v = serde_json::to_value(&rec[1]).unwrap();
    assert_eq!(v["feedback"], "true-state");
    assert!((v["peak_command_deg"].as_f64().unwrap() - 4.193819081128562).abs() < 1e-9);
}

#[test]
fn fig_6_5_runs_the_observer_on_noisy_pitch() {
    let mut req = RunRequest::preset(Preset::Fig6566, SagittalParams::CHAPTER6.with_k_fd(2.95));
    req.settings.duration = 20.0;
    assert!((req.settings.noise_std.powi(2) - 0.1).abs() < 1e-15 && req.settings.observer.is_some());
    let st = run::run(&req).unwrap();
    let rec = st.records();
    assert_eq!(rec.len(), 1);
    let o = rec[0].observer.as_ref().expect("observer metrics");
    assert!(o.observer_rms_theta_g_deg > 0.0 && o.observer_rms_theta_g_deg < 5.0, "{o:?}");
    let v = serde_json::to_value(&rec[0]).unwrap();
    assert!(v["observer_rms_V_m_s"].is_number() && v["noise_rms_deg"].is_number());
    assert!(st.runs[0].run.samples.iter().all(|s| s.estimate.is_some()));
}

#[test]
fn bad_run_requests_are_errors_before_any_run() {
    let mut req = RunRequest::preset(Preset::Custom, SagittalParams::CHAPTER6);
    assert!(matches!(run::run(&req), Err(SagittalError::InvalidSetting { field: "controllers", .. })));
    req.controllers = vec![ControllerSpec::Pi];
    req.gains.k_i = -1.0;
    assert!(matches!(run::run(&req), Err(SagittalError::Control(_))));
    req.gains.k_i = 0.1;
    req.settings.sample_period = 0.0;
    assert!(matches!(run::run(&req), Err(SagittalError::InvalidSetting { field: "sample_period", .. })));
}
