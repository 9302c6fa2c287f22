//! `glidefish heading run` (issue 12, items 5, 6 and 8): the regimes of Chapter 7 on Grace as
//! the command reports them, its files, and its errors.

mod common;

use common::{json_ok, run, tmpdir};

fn text(o: &std::process::Output) -> String {
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).unwrap()
}

#[test]
fn a_tight_limit_and_a_wide_layer_converge_within_15_s_and_the_table_says_so() {
    let out = text(&run(&["heading", "run", "--k0", "3", "--epsilon", "10rad/s", "--tail-limit", "15deg"]));
    eprintln!("{out}");
    assert!(out.contains("regime               converged: settling time 13.01 s"), "{out}");
    // every unprinted quantity is shown with its default
    for want in ["boundary layer ε   10 rad/s (given; assumed default 1 rad/s)", "tail limit         ±15° (given; assumed default ±15°)", "m0                 40 g (assumed; default 40 g, §7.4's)", "r_p1               5 mm (assumed", "m_w·r_w3 (Grace)   0.015 kg·m (assumed", "filter α (7.27)    0.8 (assumed"] {
        assert!(out.contains(want), "{want}: {out}");
    }
    assert!(out.contains("L_g h = 0 1/s per rad, L_g L_f h = -0.534798 1/s² per rad: 2"), "{out}");
    let j = json_ok(&run(&["heading", "run", "--k0", "3", "--epsilon", "10/s", "--format", "json"]));
    assert_eq!(j["regime"]["regime"], "converged");
    let st = j["regime"]["settling_time_s"].as_f64().unwrap();
    assert!(st < 15.0, "{st}");
    assert_eq!(j["relative_degree"]["lg_h"].as_f64(), Some(0.0));
    assert_eq!(j["relative_degree"]["degree"].as_u64(), Some(2));
    assert_eq!(j["settings"]["epsilon_rad_s"].as_f64(), Some(10.0));
    assert_eq!(j["settings"]["tail_limit_deg"].as_f64().map(|x| (x * 1e9).round() / 1e9), Some(15.0));
    assert_eq!(j["psi0_deg"].as_f64().map(|x| (x * 1e9).round() / 1e9), Some(30.0));
    let assumed: Vec<&str> = j["assumed"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert!(assumed.contains(&"m0") && !assumed.contains(&"boundary layer ε"), "{assumed:?}");
}

#[test]
fn a_thin_layer_with_wide_limits_reports_the_limit_cycle_amplitude_and_period() {
    let o = run(&["heading", "run", "--epsilon", "1/s", "--tail-limit", "30deg", "--duration", "90s"]);
    let out = text(&o);
    eprintln!("{out}");
    let line = out.lines().find(|l| l.starts_with("regime")).unwrap();
    assert!(line.contains("limit cycle: amplitude 20.") && line.contains("period 3.2"), "{line}");
    let csv = text(&run(&["heading", "run", "--epsilon", "1/s", "--tail-limit", "30deg", "--duration", "90s", "--format", "csv"]));
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 2);
    let (head, val): (Vec<&str>, Vec<&str>) = (rows[0].split(',').collect(), rows[1].split(',').collect());
    let at = |k: &str| val[head.iter().position(|h| *h == k).unwrap()];
    assert_eq!(at("regime"), "limit_cycle");
    let (amp, per): (f64, f64) = (at("amplitude_deg").parse().unwrap(), at("period_s").parse().unwrap());
    assert!((15.0..25.0).contains(&amp) && (2.5..4.0).contains(&per), "{amp} {per}");
}

#[test]
fn the_opposite_sign_diverges() {
    let out = text(&run(&["heading", "run", "--epsilon", "20rad/s", "--sign", "opposite"]));
    let line = out.lines().find(|l| l.starts_with("regime")).unwrap().to_string();
    eprintln!("{line}");
    assert!(line.contains("diverged at 38.") && line.contains("turned away"), "{line}");
    let ok = text(&run(&["heading", "run", "--epsilon", "20rad/s"]));
    assert!(ok.contains("regime               converged"), "{ok}");
}

#[test]
fn the_csv_holds_the_trajectory_and_the_telemetry_and_the_plot_is_written() {
    let d = tmpdir("files");
    let (csv, png) = (d.join("run.csv"), d.join("run.png"));
    let args = ["heading", "run", "--k0", "3", "--epsilon", "10rad/s", "--duration", "40s", "--out", csv.to_str().unwrap(), "--plot", png.to_str().unwrap()];
    text(&run(&args));
    let t = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = t.lines().collect();
    let head: Vec<&str> = lines[0].split(',').collect();
    // the columns of `simulate`, then the telemetry
    let sim_head = "t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg";
    assert!(lines[0].starts_with(sim_head), "{}", lines[0]);
    for c in ["beta_deg", "tail_cmd_deg", "q3", "yaw_error_deg", "e_deg", "s_rad_s", "gamma_deg", "tail_law_deg", "saturated"] {
        assert!(head.contains(&c), "{c}");
    }
    // ticks at 0, 0.1, …, 39.9 s and the end sample at 40 s, which is not a tick
    assert_eq!(lines.len(), 1 + 401);
    assert!(lines[401].starts_with("40.0,") && lines[401].ends_with(",,,,,,"), "{}", lines[401]);
    assert!(!lines[400].ends_with(','), "{}", lines[400]);
    let first: Vec<&str> = lines[1].split(',').collect();
    let col = |r: &Vec<&str>, k: &str| r[head.iter().position(|h| *h == k).unwrap()].to_string();
    assert_eq!(col(&first, "saturated"), "1", "the tail saturates at once");
    assert!((col(&first, "psi_deg").parse::<f64>().unwrap() - 30.0).abs() < 1e-9);
    let png_bytes = std::fs::read(&png).unwrap();
    assert_eq!(&png_bytes[1..4], b"PNG");
}

#[test]
fn a_cross_current_and_a_yaw_moment_are_taken_and_shown() {
    let out = text(&run(&["heading", "run", "--k0", "3", "--epsilon", "10rad/s", "--duration", "120s", "--current", "0m/s,0.05m/s,0", "--psi0", "0deg"]));
    assert!(out.contains("current (0, 0.05, 0) m/s"), "{out}");
    assert!(out.contains("regime               converged: settling time 0.00 s"), "a uniform current does not turn Grace: {out}");
    let j = json_ok(&run(&["heading", "run", "--k0", "3", "--epsilon", "10rad/s", "--yaw-moment", "1e-4N*m", "--format", "json"]));
    assert_eq!(j["yaw_moment_n_m"].as_f64(), Some(1e-4));
    eprintln!("yaw moment 1e-4 N·m: {}", j["regime"]);
}

#[test]
fn bad_flags_exit_2_naming_the_flag() {
    for (args, want) in [
        (vec!["--k0", "0"], "--k0"),
        (vec!["--k0", "nan"], "--k0"),
        (vec!["--k1", "-1"], "--k1"),
        (vec!["--epsilon", "0/s"], "--epsilon"),
        (vec!["--epsilon", "3m"], "--epsilon"),
        (vec!["--tail-limit", "120deg"], "--tail-limit"),
        (vec!["--tail-limit", "70deg"], "--tail-limit"),
        (vec!["--alpha", "1.5"], "--alpha"),
        (vec!["--m0", "40"], "--m0"),
        (vec!["--duration", "10s"], "--duration"),
        (vec!["--period", "0s"], "--period"),
        (vec!["--servo-lag", "-1s"], "--servo-lag"),
        (vec!["--current", "0.05m/s"], "--current"),
        (vec!["--yaw-moment", "1N"], "--yaw-moment"),
        (vec!["--law", "pid"], "--law"),
        (vec!["--psi0", "400deg"], "--psi0"),
        (vec!["--plot", "x.jpg"], "--plot"),
        (vec!["--out", "x.txt"], "--out"),
    ] {
        let mut a = vec!["heading", "run"];
        a.extend(&args);
        let o = run(&a);
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "{args:?}");
    }
}
