//! The `glidefish simulate` command end to end: outputs, units, exit codes.


mod common;
use common::{bin, tmpdir};

#[test]
fn main_job_writes_csv_with_units_and_a_figure() {
    let d = tmpdir("main");
    let (csv, svg) = (d.join("run.csv"), d.join("run.svg"));
    let out = bin()
        .args(["simulate", "--vehicle", "miniature-glider", "--m0", "30g", "--rp1", "0.5cm", "--tail", "45deg", "--duration", "120s"])
        .arg("--out")
        .arg(&csv)
        .arg("--plot")
        .arg(&svg)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in ["t_s", "x_m", "z_m", "phi_deg", "theta_deg", "psi_deg", "v1_m_s", "w3_rad_s", "alpha_deg", "beta_deg", "V_m_s", "m0_kg", "r_p1_m", "tail_deg"] {
        assert!(header.contains(&col), "missing column {col}");
    }
    // every column names its unit (or is a quaternion component)
    for h in &header {
        assert!(h.contains('_') || h.starts_with('q'), "column {h} has no unit");
    }
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 1201, "0.1 s samples over 120 s");
    let last = rows.last().unwrap();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    assert_eq!(last[col("t_s")], 120.0);
    assert!((last[col("theta_deg")] + 42.1).abs() < 0.2 && (last[col("phi_deg")] + 34.3).abs() < 0.2);
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.starts_with("<svg") || svg_text.contains("<svg"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("wrote") && stderr.contains("theta"), "{stderr}");
}

fn expect_bad(args: &[&str], needle: &str) {
    let out = bin().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "args {args:?}: {err}");
    assert!(err.contains(needle), "args {args:?}: expected {needle:?} in {err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_quantities_exit_2_naming_the_flag() {
    expect_bad(&["simulate", "--m0", "30"], "--m0");
    expect_bad(&["simulate", "--m0", "30"], "g");
    expect_bad(&["simulate", "--rp1", "0.5kg"], "--rp1");
    expect_bad(&["simulate", "--tail", "forty-five"], "--tail");
    expect_bad(&["simulate", "--duration", "-5s"], "duration");
    expect_bad(&["simulate", "--rtol", "0"], "--rtol");
    expect_bad(&["simulate", "--tail", "90deg"], "outside the actuator range");
    expect_bad(&["simulate", "--vehicle", "no-such-vehicle"], "no-such-vehicle");
}

#[test]
fn scenario_file_runs_with_schedules_and_stop_rules() {
    let d = tmpdir("scenario");
    let sc = d.join("s.toml");
    std::fs::write(
        &sc,
        r#"
vehicle = "miniature-glider"
duration = "600s"
sample_interval = "1s"
[initial]
theta = "-20deg"
phi = "0deg"
velocity = ["0.25m/s", "0m/s", "0m/s"]
vertical_rate = "0rad/s"
[controls]
m0 = "30g"
r_p1 = [["0s", "0.5cm"], ["20s", "0.5cm"], ["30s", "0.7cm"]]
tail = [["0s", "0deg"], ["10s", "30deg"]]
[stop]
depth_limit = "5m"
[output]
csv = "s.csv"
"#,
    )
    .unwrap();
    let out = bin().current_dir(&d).arg("simulate").arg(&sc).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("depth limit"), "{err}");
    let text = std::fs::read_to_string(d.join("s.csv")).unwrap();
    let last: Vec<f64> = text.lines().last().unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    assert!((last[3] - 5.0).abs() < 1e-6, "stopped at the depth limit, z = {}", last[3]);
    assert!(last[0] < 600.0);
}

#[test]
fn malformed_scenarios_exit_2() {
    let d = tmpdir("bad-scenario");
    for (i, (body, needle)) in [
        ("durashun = \"5s\"", "durashun"),
        ("duration = \"5\"", "duration"),
        ("[controls]\nm0 = \"30cm\"", "controls.m0"),
        ("[controls]\ntail = [[\"10s\", \"10deg\"], [\"5s\", \"20deg\"]]", "controls.tail"),
        ("[initial]\nrate = [\"0rad/s\",\"0rad/s\",\"0rad/s\"]\nvertical_rate = \"0.1rad/s\"", "vertical_rate"),
        ("[integrator]\nrtol = -1.0", "rtol"),
    ]
    .iter()
    .enumerate()
    {
        let p = d.join(format!("bad{i}.toml"));
        std::fs::write(&p, body).unwrap();
        let out = bin().arg("simulate").arg(&p).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{body}: {err}");
        assert!(err.contains(needle), "{body}: expected {needle:?} in {err}");
    }
}
