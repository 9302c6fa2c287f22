//! `glidefish sagittal` end to end: the equilibrium, stability verdicts, the observer design,
//! closed-loop runs with CSV and figures, and exit codes.

use std::process::Command;

mod common;
use common::{json, run, tmpdir};

#[test]
fn equilibrium_is_printed_unrounded_beside_the_quoted_values() {
    let o = run(&["sagittal", "equilibrium", "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    // tolerances of the issue: the printed rounding of §6.2.3
    assert!((v["V_e_m_s"].as_f64().unwrap() - 0.24).abs() < 0.01);
    assert!((v["theta_ge_deg"].as_f64().unwrap() + 22.5).abs() < 0.1);
    assert!((v["alpha_e_deg"].as_f64().unwrap() - 1.52).abs() < 0.01);
    assert_eq!(v["omega2e_rad_s"].as_f64().unwrap(), 0.0);
    assert_eq!(v["k_fd_kg_m_rad"].as_f64().unwrap(), 29.5);
    for k in ["T_s_s", "eps1", "eps2", "mu", "K_De_kg_m", "eigenvalues_open_loop", "quoted_theta_ge_deg"] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    // the table shows the unrounded value (shortest round-trip form)
    let t = run(&["sagittal", "equilibrium"]);
    let text = String::from_utf8_lossy(&t.stdout);
    let theta = v["theta_ge_deg"].as_f64().unwrap();
    assert!(text.contains(&format!("{theta:?}")), "{text}");
    // the variant, in kg/m
    let o = run(&["sagittal", "equilibrium", "--k-fd", "2.95kg/m", "--format", "csv"]);
    assert!(o.status.success());
    let csv = String::from_utf8_lossy(&o.stdout);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header.iter().position(|h| *h == "k_fd_kg_m_rad").unwrap();
    assert_eq!(lines.next().unwrap().split(',').nth(i).unwrap(), "2.95");
}

#[test]
fn stability_shows_the_block_argument_misleading_with_the_printed_kfd() {
    let o = run(&["sagittal", "stability", "--k-fd", "29.5kg/m/rad,2.95kg/m/rad", "--scan-points", "40", "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 10);
    for r in rows {
        let kfd = r["k_fd_kg_m_rad"].as_f64().unwrap();
        let kc = r["k_c"].as_f64().unwrap();
        let stable = r["stable_with_actuator"].as_bool().unwrap();
        let expect = kfd < 10.0 || kc > 5.0;
        assert_eq!(stable, expect, "K_Fδ {kfd}, K_C {kc}");
        assert_eq!(r["blocks_hurwitz"].as_bool(), Some(true));
        assert_eq!(r["block_argument_misleads"].as_bool(), Some(!expect));
        assert_eq!(r["eig_with_actuator"].as_array().unwrap().len(), 5);
        assert!(r["printed_632_max_rel_deviation"].as_f64().unwrap() < 1e-12);
    }
    let b = v["boundaries"].as_array().unwrap();
    let printed = b[0]["kc_boundaries_with_actuator"].as_str().unwrap();
    // "0.0359…:stable_below;5.7469…:stable_above"
    let upper: f64 = printed.split(';').next_back().unwrap().split(':').next().unwrap().parse().unwrap();
    assert!((upper - 5.7469).abs() < 1e-3, "{printed}");
    assert_eq!(b[0]["kc_boundaries_blocks"].as_str(), Some(""));
    // table and CSV render
    let t = run(&["sagittal", "stability", "--kc", "2", "--scan-points", "20"]);
    let text = String::from_utf8_lossy(&t.stdout);
    assert!(text.contains("MISLEADS") && text.contains("K_C boundary"), "{text}");
    let c = run(&["sagittal", "stability", "--kc", "2,10", "--scan-points", "20", "--format", "csv"]);
    assert_eq!(String::from_utf8_lossy(&c.stdout).lines().count(), 3);
}

#[test]
fn stability_analyses_the_pi_loop_with_its_integrator_state() {
    let o = run(&["sagittal", "stability", "--k-fd", "29.5kg/m/rad,2.95kg/m/rad", "--kc", "2", "--kp", "0.5", "--ki", "0.1/s,1.2/s", "--scan-points", "40", "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    let rows = v["rows"].as_array().unwrap();
    let pi: Vec<&serde_json::Value> = rows.iter().filter(|r| r["law"].as_str() == Some("PI")).collect();
    let p: Vec<&serde_json::Value> = rows.iter().filter(|r| r["law"].as_str() == Some("P")).collect();
    assert_eq!((pi.len(), p.len()), (4, 2));
    for r in &pi {
        let k_i = r["k_i_1_s"].as_f64().unwrap();
        // plant 4 + actuator + integrator; the default K_i is stable, 1.2/s (twice the boundary) is not
        assert_eq!(r["eig_with_actuator"].as_array().unwrap().len(), 6);
        assert_eq!(r["eig_without_actuator"].as_array().unwrap().len(), 5);
        assert_eq!(r["stable_with_actuator"].as_bool(), Some(k_i < 0.5), "K_i {k_i}");
        assert_eq!(r["blocks_hurwitz"].as_str(), Some("n/a (integrator state)"));
        // "0.5903…:stable_below" at K_p = 0.5 (0.5930… for K_Fδ = 2.95)
        let b = r["ki_boundaries_1_s"].as_str().unwrap();
        let (val, side) = b.split_once(':').unwrap();
        let val: f64 = val.parse().unwrap();
        let want = if r["k_fd_kg_m_rad"].as_f64() == Some(29.5) { 0.590346 } else { 0.593033 };
        assert!((val - want).abs() < 1e-5 && side == "stable_below", "{b}");
    }
    // P and PI rows have the same keys
    let keys = |r: &serde_json::Value| r.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(p[0]), keys(pi[0]));
    // CSV, per K_Fδ: the passivity header, then one header shared by the P and PI rows
    // (4 headers in all; P and PI rows of different shape would make 6)
    let c = run(&["sagittal", "stability", "--k-fd", "29.5kg/m/rad,2.95kg/m/rad", "--kc", "2", "--kp", "0.5", "--ki", "0.1/s", "--scan-points", "20", "--format", "csv"]);
    let text = String::from_utf8_lossy(&c.stdout);
    let headers = text.lines().filter(|l| l.starts_with("k_fd_kg_m_rad")).count();
    assert!(headers == 4 && text.contains(",PI,0.5,0.1,"), "{text}");
    // the table names the PI rows and the K_i boundary; --ki alone uses K_p = 0.5
    let t = run(&["sagittal", "stability", "--kc", "2", "--ki", "0.1/s", "--scan-points", "20"]);
    let text = String::from_utf8_lossy(&t.stdout);
    assert!(text.contains("PI law K_p = 0.5, K_i = 0.1 1/s") && text.contains("K_i boundary of the PI law at K_p = 0.5"), "{text}");
    assert!(!text.contains("P law K_p"), "{text}");
}

#[test]
fn pi_runs_print_their_linear_verdict() {
    let o = run(&["sagittal", "run", "--controllers", "p,pi", "--duration", "20s", "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    for r in v.as_array().unwrap() {
        assert_eq!(r["linear_stable"].as_bool(), Some(true), "{r}");
        assert!(r["abscissa_1_s"].as_f64().unwrap() < 0.0);
    }
    let o = run(&["sagittal", "run", "--controllers", "pi", "--ki", "1.2/s", "--duration", "20s", "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r = &json(&o)[0];
    assert_eq!(r["linear_stable"].as_bool(), Some(false));
    assert!((r["abscissa_1_s"].as_f64().unwrap() - 0.40069).abs() < 1e-4);
    assert!(String::from_utf8_lossy(&o.stderr).contains("not locally stable"));
    let t = run(&["sagittal", "run", "--controllers", "pi", "--duration", "5s"]);
    let text = String::from_utf8_lossy(&t.stdout);
    assert!(!text.contains("n/a") && text.contains("stable"), "{text}");
}

#[test]
fn observer_design_reports_gain_and_error_dynamics() {
    let o = run(&["sagittal", "observer", "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v["observable"].as_bool(), Some(true));
    assert_eq!(v["observability_rank"].as_u64(), Some(4));
    assert!(v["riccati_relative_residual"].as_f64().unwrap() < 1e-10);
    assert!(v["A0_printed_max_abs_deviation"].as_f64().unwrap() < 1e-12);
    assert!(v["eig_error"].as_array().unwrap().iter().all(|z| z["re"].as_f64().unwrap() < 0.0));
    assert!(v["H0_theta_g_1_s"].as_f64().unwrap() > 0.0);
    // other weights change the gain; bad weights are exit 2
    let w = json(&run(&["sagittal", "observer", "--observer-q", "1e-2,1e-1,1e-1,1", "--observer-r", "0.1", "--format", "json"]));
    assert!(w["H0_theta_g_1_s"].as_f64().unwrap() > v["H0_theta_g_1_s"].as_f64().unwrap());
    assert_eq!(run(&["sagittal", "observer", "--observer-q", "1,2,3"]).status.code(), Some(2));
    assert_eq!(run(&["sagittal", "observer", "--observer-r", "-1"]).status.code(), Some(2));
}

#[test]
fn fig_6_2_run_writes_csv_and_figure_and_metrics() {
    let d = tmpdir("fig62");
    let (csv, svg) = (d.join("fig62.csv"), d.join("fig62.svg"));
    let o = Command::new(env!("CARGO_BIN_EXE_glidefish"))
        .args(["sagittal", "run", "--scenario", "fig-6.2", "--k-fd", "2.95kg/m/rad", "--format", "json", "--csv"])
        .arg(&csv)
        .arg("--plot")
        .arg(&svg)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    let runs = v.as_array().unwrap();
    assert_eq!(runs.len(), 2);
    let open = &runs[0];
    let pas = &runs[1];
    assert_eq!(open["controller"].as_str(), Some("open loop"));
    let (t0, t1) = (open["settling_time_s"].as_f64().unwrap(), pas["settling_time_s"].as_f64().unwrap());
    assert!(t1 < t0 / 3.0, "passivity {t1} s vs open loop {t0} s");
    assert!(pas["peak_command_deg"].as_f64().unwrap() > 0.0 && pas["peak_command_deg"].as_f64().unwrap() < 45.0);
    for k in ["overshoot_deg", "overshoot_percent", "iae_deg_s", "settle_band_deg", "linear_stable", "abscissa_1_s"] {
        assert!(pas.get(k).is_some(), "missing {k}");
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in ["run", "controller", "t_s", "V_m_s", "theta_g_deg", "alpha_deg", "u_command_deg", "u_actuator_deg", "pitch_measured_deg", "theta_g_est_deg"] {
        assert!(header.contains(&col), "missing column {col}");
    }
    // 60 s at 50 Hz, both ends: 3001 samples per run
    assert_eq!(lines.count(), 2 * 3001);
    let fig = std::fs::read_to_string(&svg).unwrap();
    assert!(fig.starts_with("<svg") || fig.contains("<svg"));
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn printed_kfd_run_is_flagged_unstable_and_does_not_settle() {
    let o = run(&["sagittal", "run", "--scenario", "fig-6.2", "--k-fd", "29.5kg/m/rad", "--duration", "30s", "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    let pas = &v.as_array().unwrap()[1];
    assert_eq!(pas["linear_stable"].as_bool(), Some(false));
    assert_eq!(pas["settled"].as_bool(), Some(false));
    assert!(pas["settling_time_s"].is_null());
    assert!(String::from_utf8_lossy(&o.stderr).contains("not locally stable"));
}

#[test]
fn kc_comparison_costs_more_effort_for_smaller_kc() {
    let o = run(&["sagittal", "run", "--scenario", "fig-6.3-6.4", "--k-fd", "2.95kg/m/rad", "--format", "csv"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header.iter().position(|h| *h == "peak_command_deg").unwrap();
    // controller names contain no commas, so splitting the rows on commas is safe here
    let peaks: Vec<f64> = lines.map(|l| l.split(',').nth(i).unwrap().parse().unwrap()).collect();
    assert_eq!(peaks.len(), 5);
    assert!(peaks.windows(2).all(|w| w[0] > w[1]), "{peaks:?}");
}

#[test]
fn observer_scenario_reports_rms_error_with_stated_noise() {
    let o = run(&["sagittal", "run", "--scenario", "fig-6.5-6.6", "--k-fd", "2.95kg/m/rad", "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    let r = &v.as_array().unwrap()[0];
    assert!((r["noise_var_rad2"].as_f64().unwrap() - 0.1).abs() < 1e-12);
    assert_eq!(r["sample_period_s"].as_f64(), Some(0.02));
    let rms = r["observer_rms_theta_g_deg"].as_f64().unwrap();
    assert!(rms > 0.0 && rms < 2.5, "{rms}");
    // without noise the estimate is much better; observer feedback also works
    let o = run(&["sagittal", "run", "--scenario", "fig-6.5-6.6", "--k-fd", "2.95kg/m/rad", "--noise-var", "0rad^2", "--feedback", "observer", "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let w = json(&o);
    let r = &w.as_array().unwrap()[0];
    assert!(r["observer_rms_theta_g_deg"].as_f64().unwrap() < rms / 10.0);
    assert_eq!(r["feedback"].as_str(), Some("observer"));
    assert_eq!(r["settled"].as_bool(), Some(true));
}

fn boundary(cell: &serde_json::Value) -> Vec<(f64, String)> {
    let t = cell.as_str().unwrap();
    if t.is_empty() {
        return vec![];
    }
    t.split(';').map(|b| { let (v, s) = b.split_once(':').unwrap(); (v.parse().unwrap(), s.to_string()) }).collect()
}

#[test]
fn stability_at_a_sample_period_adds_the_sampled_verdicts_and_boundaries() {
    let args = ["sagittal", "stability", "--k-fd", "29.5kg/m/rad,2.95kg/m/rad", "--kp", "0.5", "--ki", "0.1/s,0.575/s", "--scan-points", "40", "--format", "json"];
    let plain = json(&run(&args));
    let o = run(&[&args[..], &["--sample-period", "20ms"]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    let rows = v["rows"].as_array().unwrap();
    // the continuous keys are all still there, with the same values
    for (a, b) in plain["rows"].as_array().unwrap().iter().zip(rows) {
        for (k, val) in a.as_object().unwrap() {
            assert_eq!(&b[k], val, "{k}");
        }
    }
    for r in rows {
        assert_eq!(r["sample_period_s"].as_f64(), Some(0.02));
        let rho = r["sampled_spectral_radius"].as_f64().unwrap();
        assert_eq!(r["sampled_stable"].as_bool(), Some(rho < 1.0));
        assert!((r["sampled_max_rate_1_s"].as_f64().unwrap() - rho.ln() / 0.02).abs() < 1e-9);
        let n = r["eig_with_actuator"].as_array().unwrap().len();
        assert_eq!(r["eig_sampled"].as_array().unwrap().len(), n);
        let kfd = r["k_fd_kg_m_rad"].as_f64().unwrap();
        match r["law"].as_str().unwrap() {
            // the continuous verdicts hold at 50 Hz for these K_C (docs/chapter6.md)
            "passivity" => assert_eq!(r["sampled_stable"], r["stable_with_actuator"], "{r}"),
            "PI" => {
                let k_i = r["k_i_1_s"].as_f64().unwrap();
                // K_i = 0.575/s: stable continuously (boundary 0.590), not at 50 Hz (0.565)
                if k_i > 0.5 && kfd == 29.5 {
                    assert_eq!((r["stable_with_actuator"].as_bool(), r["sampled_stable"].as_bool()), (Some(true), Some(false)));
                }
                let b = boundary(&r["ki_boundaries_sampled_1_s"]);
                let want = if kfd == 29.5 { 0.564917 } else { 0.568778 };
                assert!(b.len() == 1 && (b[0].0 - want).abs() < 1e-5 && b[0].1 == "stable_below", "{b:?}");
            }
            "P" => {
                let b = boundary(&r["kp_boundaries_sampled"]);
                let want = if kfd == 29.5 { 1.395068 } else { 1.318560 };
                assert!(b.len() == 1 && (b[0].0 - want).abs() < 1e-5, "{b:?}");
            }
            l => panic!("{l}"),
        }
    }
    // K_C boundaries at T: with the printed K_Fδ the sampled loop needs K_C > 6.24 (5.75
    // continuously), and the continuous low-gain window K_C < 0.036 closes
    let sums = v["boundaries"].as_array().unwrap();
    let b = boundary(&sums[0]["kc_boundaries_sampled"]);
    assert!(b.len() == 1 && (b[0].0 - 6.241988).abs() < 1e-5 && b[0].1 == "stable_above", "{b:?}");
    assert_eq!(boundary(&sums[0]["kc_boundaries_with_actuator"]).len(), 2);
    let b = boundary(&sums[1]["kc_boundaries_sampled"]);
    assert!(b.len() == 1 && (b[0].0 - 0.662294).abs() < 1e-5, "{b:?}");
    // the table says it
    let t = run(&["sagittal", "stability", "--kc", "2", "--ki", "0.1/s", "--scan-points", "20", "--sample-period", "20ms"]);
    let text = String::from_utf8_lossy(&t.stdout);
    assert!(text.contains("sampled at T = 0.02 s: UNSTABLE") && text.contains("K_i boundary of the PI law at K_p = 0.5 (sampled loop, T = 0.02 s)"), "{text}");
    // without --sample-period nothing sampled is printed
    let t = run(&["sagittal", "stability", "--kc", "2", "--scan-points", "20"]);
    assert!(!String::from_utf8_lossy(&t.stdout).contains("sampled"));
}

#[test]
fn runs_report_the_sampled_verdict_next_to_the_continuous_one() {
    // K_i = 0.575/s at K_p = 0.5: continuously stable, unstable at 50 Hz, stable at 500 Hz
    let base = ["sagittal", "run", "--controllers", "pi", "--ki", "0.575/s", "--duration", "5s", "--format", "json"];
    let o = run(&base);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r = &json(&o)[0];
    assert_eq!((r["linear_stable"].as_bool(), r["sampled_stable"].as_bool()), (Some(true), Some(false)), "{r}");
    assert!(r["sampled_spectral_radius"].as_f64().unwrap() > 1.0);
    assert!(String::from_utf8_lossy(&o.stderr).contains("sampled every 0.02 s it is not"));
    let o = run(&[&base[..], &["--sample-period", "2ms"]].concat());
    let r = &json(&o)[0];
    assert_eq!(r["sampled_stable"].as_bool(), Some(true), "{r}");
    assert!(o.stderr.is_empty(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = run(&["sagittal", "run", "--controllers", "pi", "--ki", "0.575/s", "--duration", "5s"]);
    let text = String::from_utf8_lossy(&t.stdout);
    assert!(text.contains("sampled loop") && text.contains("stable      UNSTABLE"), "{text}");
}

#[test]
fn bad_input_exits_2_with_a_message() {
    for args in [
        &["sagittal", "equilibrium", "--k-fd", "29.5"][..],
        &["sagittal", "equilibrium", "--k-fd", "29.5m"],
        &["sagittal", "equilibrium", "--actuator-tau", "-1ms"],
        &["sagittal", "stability", "--kc", "0"],
        &["sagittal", "stability", "--kc-range", "10..1"],
        &["sagittal", "stability", "--ki", "0.1"],
        &["sagittal", "stability", "--ki", "0/s"],
        &["sagittal", "stability", "--ki-range", "1/s..0.1/s"],
        &["sagittal", "run", "--controllers", "pid"],
        &["sagittal", "run", "--noise-var", "0.1"],
        &["sagittal", "run", "--ki", "0.1"],
        &["sagittal", "run", "--sample-period", "0s"],
        &["sagittal", "run", "--settle-band", "-2%"],
        &["sagittal", "run", "--v0", "0m/s"],
        &["sagittal", "run", "--plot", "x.jpg"],
        &["sagittal", "run", "--observer-r", "0.1"],
        &["sagittal", "stability", "--sample-period", "0s"],
        &["sagittal", "stability", "--sample-period", "20"],
        &["sagittal", "stability", "--sample-period", "-20ms"],
    ] {
        let o = run(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(!o.stderr.is_empty());
    }
    // JSON errors are JSON too
    let o = run(&["sagittal", "run", "--controllers", "pid", "--format", "json"]);
    assert_eq!(json(&o)["kind"].as_str(), Some("bad_input"));
}

#[test]
fn stability_with_observer_feedback_puts_the_observer_in_the_sampled_map() {
    let args = ["sagittal", "stability", "--kc", "2", "--kp", "0.5", "--ki", "0.1/s", "--scan-points", "40", "--sample-period", "20ms", "--format", "json"];
    let o = run(&[&args[..], &["--feedback", "observer"]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    for r in v["rows"].as_array().unwrap() {
        assert_eq!(r["sampled_feedback"].as_str(), Some("observer estimate"), "{r}");
        // plant + actuator + four estimates (+ the integral for PI)
        let n = r["eig_sampled"].as_array().unwrap().len();
        assert_eq!(n, if r["law"] == "PI" { 10 } else { 9 }, "{r}");
        if r["law"] == "PI" {
            // docs/chapter6.md: the 50 Hz K_i boundary moves from 0.564917 to 0.593607 1/s
            let b = boundary(&r["ki_boundaries_sampled_1_s"]);
            assert!(b.len() == 1 && (b[0].0 - 0.593607).abs() < 1e-5, "{b:?}");
        }
    }
    let b = boundary(&v["boundaries"][0]["kc_boundaries_sampled"]);
    assert!(b.len() == 1 && (b[0].0 - 5.746735).abs() < 1e-5, "{b:?}");
    // the observer needs the sampled analysis, and weights need the observer
    for (extra, needle) in [(vec!["sagittal", "stability", "--feedback", "observer"], "needs --sample-period"), (vec!["sagittal", "stability", "--observer-r", "0.2"], "need --feedback observer")] {
        let o = run(&extra);
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains(needle), "{}", String::from_utf8_lossy(&o.stderr));
    }
}
