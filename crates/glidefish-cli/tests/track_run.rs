//! `glidefish track run` (issue 13, item 3): the three laws on the §8.4 reference as the
//! command reports them, its files, and its errors.

mod common;

use common::{json_ok, run, tmpdir};

fn text(o: &std::process::Output) -> String {
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn fails(args: &[&str], code: i32, want: &str) {
    let o = run(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "{args:?}: {err}");
    assert!(err.contains(want), "{args:?}: {err}");
}

#[test]
fn all_three_laws_on_the_constant_spiral() {
    let out = text(&run(&["track", "run"]));
    eprintln!("{out}");
    // the feedforward converges in 29.0 s (5 %) and 37.9 s (2 %): the dissertation's 30–40 s
    assert!(out.contains("feedforward: converged (all three) 5 % 29.0 s, 2 % 37.9 s"), "{out}");
    assert!(out.contains("pi: converged (all three) 5 % not converged"), "{out}");
    assert!(out.contains("2-DOF feedback     dc-inverse"), "{out}");
    let j = json_ok(&run(&["track", "run", "--format", "json"]));
    let runs = j["runs"].as_array().unwrap();
    let laws: Vec<&str> = runs.iter().map(|r| r["law"].as_str().unwrap()).collect();
    assert_eq!(laws, ["two-dof", "feedforward", "pi"]);
    assert_eq!(j["reference"]["curvature_per_m"].as_f64(), Some(0.95));
    let ff = &runs[1]["metrics"];
    let t5 = ff["convergence_time_s"][0].as_f64().unwrap();
    assert!((28.9..29.1).contains(&t5), "{t5}");
    assert!(runs[2]["metrics"]["convergence_time_s"][0].is_null());
    // arrays of mixed meaning are objects keyed with their units, angles in degrees
    // (docs/output-conventions.md)
    let tick = &runs[0]["final_tick"];
    for (k, keys) in [("u", ["r_p1_m", "m0_kg", "tail_deg"]), ("u_ff", ["r_p1_m", "m0_kg", "tail_deg"]), ("y", ["phi_deg", "theta_deg", "v1_m_s"]), ("y_star", ["phi_deg", "theta_deg", "v1_m_s"])] {
        for key in keys {
            assert!(tick[k][key].is_f64(), "{k}.{key} in {tick}");
        }
    }
    // the feedforward's tail ends at the operating spiral's 45°: degrees, not radians
    let tail = runs[1]["final_tick"]["u_ff"]["tail_deg"].as_f64().unwrap();
    assert!((30.0..60.0).contains(&tail), "{tail}");
    for key in ["travel_r_p1_m", "travel_m0_kg", "travel_tail_deg", "deviation_integral_tail_deg_s"] {
        assert!(ff["effort"][key].is_f64(), "{key} in {}", ff["effort"]);
    }
    assert!(j["initial_theta_deg"].as_f64().is_some_and(|t| (t + 7.2).abs() < 1e-9), "{}", j["initial_theta_deg"]);
}

#[test]
fn sinusoidal_speed_reports_the_delay_and_files_are_written() {
    let dir = tmpdir("track_run_files");
    let csv = dir.join("ticks.csv");
    let png = dir.join("fig.png");
    let out = text(&run(&["track", "run", "--law", "feedforward", "--vary", "speed:0.02m/s:60s", "--duration", "180s", "--out", csv.to_str().unwrap(), "--plot", png.to_str().unwrap()]));
    eprintln!("{out}");
    assert!(out.contains("sinusoid   delay 6.35 s, amplitude ratio 0.715"), "{out}");
    let rows = std::fs::read_to_string(&csv).unwrap();
    let mut lines = rows.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("law,t_s,curvature_ref_per_m,curvature_per_m"), "{header}");
    assert_eq!(lines.count(), 1800);
    assert!(std::fs::metadata(&png).unwrap().len() > 10_000);
}

#[test]
fn bad_input_is_exit_2_and_an_unreachable_reference_exit_1() {
    fails(&["track", "run", "--vary", "speed:0.5m/s:60s"], 2, "--vary: amplitude = 0.5");
    fails(&["track", "run", "--vary", "depth:1m:60s"], 2, "channel \"depth\"");
    fails(&["track", "run", "--curvature", "-1/m"], 2, "--curvature: curvature = -1");
    fails(&["track", "run", "--torsion", "0/m"], 2, "--torsion");
    fails(&["track", "run", "--speed", "3"], 2, "--speed");
    fails(&["track", "run", "--duration", "0s"], 2, "--duration");
    fails(&["track", "run", "--period", "20s"], 2, "--period");
    fails(&["track", "run", "--out", "x.txt"], 2, "must end in .csv");
    // a reference whose controls leave the actuators' range, and one with no spiral: named, exit 1
    fails(&["track", "run", "--law", "feedforward", "--speed", "2m/s"], 1, "at t = 0 s the reference (κ = 0.95 1/m, τ = 0.73 1/m, V = 2 m/s) needs m0 = 0.99");
    fails(&["track", "run", "--law", "feedforward", "--curvature", "20/m"], 1, "has no steady spiral");
}
