//! `glidefish reproduce figures` end to end (at `--resolution quick`): every figure and its
//! CSV are written, the index lists them, the CSV columns carry units, and the key claims of
//! the figures hold in their data.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn glidefish(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glidefish")).args(args).output().unwrap()
}

fn reference_dir() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../glidefish/data/dissertation");
    assert!(p.join("table_4_2_scaling.csv").exists(), "acceptance data {} is missing", p.display());
    p.display().to_string()
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("glidefish-figures-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Every figure file, and unit-named columns its CSV must have.
const FILES: &[(&str, &[&str])] = &[
    ("fig_4_1_cost_index", &["scale", "cost_index_per_kg"]),
    ("fig_4_2_horizontal_speed", &["scale", "V_h_m_s"]),
    ("fig_5_1a_newton_region_phi_theta_V", &["phi_deg", "theta_deg", "V_m_s", "plain_outcome", "damped_outcome", "plain_theta_deg"]),
    ("fig_5_1b_newton_region_alpha_beta_w3", &["alpha_deg", "beta_deg", "w3_rad_s", "plain_outcome", "damped_outcome"]),
    ("fig_5_2_basin_phi_theta_v1", &["phi0_deg", "theta0_deg", "v10_m_s", "converged", "time_s"]),
    ("fig_5_3_basin_w1_w2_w3", &["w10_rad_s", "w20_rad_s", "w30_rad_s", "converged", "time_s"]),
    ("fig_5_5_radius_vs_tail", &["tail_deg", "R_m"]),
    ("fig_5_6_radius_vs_m0", &["m0_kg", "R_m"]),
    ("fig_6_2_open_loop_vs_passivity", &["t_s", "theta_g_deg", "u_command_deg"]),
    ("fig_6_3_6_4_passivity_gains", &["t_s", "theta_g_deg", "u_command_deg"]),
    ("fig_6_5_6_6_observer", &["t_s", "pitch_measured_deg", "theta_g_est_deg"]),
    ("fig_7_1_7_3_heading_k1", &["run", "k1", "k2", "t_s", "yaw_error_deg", "tail_deg", "beta_deg"]),
    ("fig_7_4_7_6_heading_k2", &["run", "k1", "k2", "t_s", "yaw_error_deg", "tail_deg", "beta_deg"]),
    ("fig_7_7_heading_top_view", &["run", "x_m", "y_m"]),
    ("fig_8_1_kappa_tau_V_vs_tail", &["tail_deg", "curvature_per_m", "torsion_per_m", "V_m_s"]),
    ("fig_8_2_kappa_tau_V_vs_m0", &["m0_kg", "curvature_per_m", "torsion_per_m", "V_m_s"]),
    ("fig_8_3_kappa_tau_V_vs_rp1", &["r_p1_m", "curvature_per_m", "torsion_per_m", "V_m_s"]),
    ("fig_8_10_8_11_tracking_spiral", &["law", "t_s", "curvature_per_m", "torsion_per_m", "speed_m_s", "u_r_p1_m", "u_m0_kg", "u_tail_deg"]),
    ("fig_8_12_tracking_path_3d", &["path", "t_s", "x_m", "y_m", "z_m"]),
    ("fig_8_13_8_14_tracking_speed_sinusoid", &["law", "t_s", "speed_ref_m_s", "speed_m_s", "u_m0_kg"]),
];

/// Split a CSV line with double-quoted cells.
fn split_csv(line: &str) -> Vec<String> {
    let mut cells = vec![String::new()];
    let mut quoted = false;
    for c in line.chars() {
        match (c, quoted) {
            ('"', _) => quoted = !quoted,
            (',', false) => cells.push(String::new()),
            (c, _) => cells.last_mut().unwrap().push(c),
        }
    }
    cells
}

struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Csv {
    fn read(path: &Path) -> Csv {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines();
        let header = split_csv(lines.next().expect("header"));
        let rows: Vec<Vec<String>> = lines.map(split_csv).collect();
        assert!(!rows.is_empty(), "{}: no rows", path.display());
        for r in &rows {
            assert_eq!(r.len(), header.len(), "{}: row width", path.display());
        }
        Csv { header, rows }
    }
    fn col(&self, name: &str) -> Vec<f64> {
        let c = self.header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name} in {:?}", self.header));
        self.rows.iter().map(|r| r[c].parse::<f64>().unwrap_or(f64::NAN)).collect()
    }
    fn text(&self, name: &str) -> Vec<String> {
        let c = self.header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|r| r[c].clone()).collect()
    }
}

#[test]
fn every_figure_is_written_and_indexed_and_its_claims_hold() {
    let d = temp("all");
    let o = glidefish(&["reproduce", "figures", "--out", d.to_str().unwrap(), "--reference", &reference_dir(), "--resolution", "quick"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    assert!(o.stdout.is_empty(), "figures print nothing on stdout");
    // one progress line per figure, with its time
    let progress: Vec<&str> = stderr.lines().filter(|l| l.starts_with('[')).collect();
    assert_eq!(progress.len(), 19, "{stderr}");
    assert!(progress.iter().all(|l| l.contains(" s  ")), "{stderr}");

    let index = std::fs::read_to_string(d.join("README.md")).unwrap();
    for (name, cols) in FILES {
        let svg = std::fs::read_to_string(d.join(format!("{name}.svg"))).unwrap_or_else(|e| panic!("{name}.svg: {e}"));
        assert!(svg.starts_with("<svg") && svg.len() > 1000, "{name}.svg");
        let csv = Csv::read(&d.join(format!("{name}.csv")));
        for c in *cols {
            assert!(csv.header.iter().any(|h| h == c), "{name}.csv lacks {c}: {:?}", csv.header);
        }
        for f in [format!("{name}.svg"), format!("{name}.csv")] {
            assert!(index.contains(&f), "the index does not list {f}");
        }
    }
    for fig in ["Figs 4.1–4.2", "Fig. 5.1a", "Fig. 5.1b", "Fig. 5.2", "Fig. 5.3", "Fig. 5.5", "Fig. 5.6", "Fig. 6.2", "Figs 6.3–6.4", "Figs 6.5–6.6", "Figs 7.1–7.3", "Figs 7.4–7.6", "Fig. 7.7", "Fig. 8.1", "Fig. 8.2", "Fig. 8.3", "Figs 8.10–8.11", "Fig. 8.12", "Figs 8.13–8.14"] {
        assert!(index.contains(&format!("## {fig} ")), "the index has no section for {fig}");
    }
    assert_eq!(index.matches("- command: `glidefish ").count(), 19);

    // Figs 7.1–7.3: every k1 run starts at 30° and ends within ±2° of the reference after 120 s
    let h = Csv::read(&d.join("fig_7_1_7_3_heading_k1.csv"));
    let (run, t, e) = (h.col("run"), h.col("t_s"), h.col("yaw_error_deg"));
    for k in 0..3 {
        let rows: Vec<usize> = (0..run.len()).filter(|&i| run[i] == k as f64).collect();
        let (a, b) = (rows[0], rows[rows.len() - 1]);
        assert!(t[a] == 0.0 && (e[a] - 30.0).abs() < 1e-9 && t[b] == 120.0 && e[b].abs() < 2.0, "run {k}: {} .. {}", e[a], e[b]);
    }

    // Fig 5.1a: from the dissertation's default guess (φ = θ = −10°, V = 0.3 m/s) both plain
    // and damped Newton reach the target spiral, θ = −42.1° in Table 5.2 (±0.05°: the printed
    // value's rounding).
    let n = Csv::read(&d.join("fig_5_1a_newton_region_phi_theta_V.csv"));
    let (phi, theta, v) = (n.col("phi_deg"), n.col("theta_deg"), n.col("V_m_s"));
    let i = (0..phi.len()).find(|&i| (phi[i] + 10.0).abs() < 1e-6 && (theta[i] + 10.0).abs() < 1e-6 && (v[i] - 0.3).abs() < 1e-9).expect("default guess on the grid");
    assert_eq!(n.col("plain_outcome")[i], 0.0);
    assert_eq!(n.col("damped_outcome")[i], 0.0);
    assert!((n.col("plain_theta_deg")[i] + 42.1).abs() < 0.05, "{}", n.col("plain_theta_deg")[i]);
    // the trust region converges from more guesses than plain Newton (its purpose, §5.2.2)
    let hits = |c: &str| n.col(c).iter().filter(|o| **o == 0.0).count();
    assert!(hits("damped_outcome") > hits("plain_outcome"), "{} vs {}", hits("damped_outcome"), hits("plain_outcome"));

    // Fig 5.5: "the turning radius of the spiral is smaller with a larger deflected tail angle"
    let r = Csv::read(&d.join("fig_5_5_radius_vs_tail.csv"));
    let (tail, radius) = (r.col("tail_deg"), r.col("R_m"));
    assert!(tail.windows(2).all(|w| w[1] > w[0]));
    assert!(radius.windows(2).all(|w| w[1] < w[0]), "{radius:?}");
    // Fig 5.6: "... and a smaller net buoyancy"
    let r = Csv::read(&d.join("fig_5_6_radius_vs_m0.csv"));
    let radius = r.col("R_m");
    assert!(radius.windows(2).all(|w| w[1] > w[0]), "{radius:?}");

    // Fig 5.2: the basin is large (§5.2.4: "from almost every state configuration"):
    // most of the quick grid's starts converge, each with a finite time.
    let b = Csv::read(&d.join("fig_5_2_basin_phi_theta_v1.csv"));
    let (conv, time) = (b.col("converged"), b.col("time_s"));
    let k = conv.iter().filter(|c| **c == 1.0).count();
    assert!(k * 4 > conv.len() * 3, "{k} of {}", conv.len());
    assert!(conv.iter().zip(&time).all(|(c, t)| (*c == 1.0) == t.is_finite()));

    // Fig 6.2: passivity control brings the glide angle to its equilibrium faster than the
    // open loop: 20 s in, its distance from the final value is smaller.
    let s = Csv::read(&d.join("fig_6_2_open_loop_vs_passivity.csv"));
    let (ctrl, t, tg) = (s.text("controller"), s.col("t_s"), s.col("theta_g_deg"));
    let error_at_20 = |name: &str| {
        let rows: Vec<usize> = (0..ctrl.len()).filter(|&i| ctrl[i].starts_with(name)).collect();
        let last = tg[*rows.last().unwrap()];
        let at = rows.iter().copied().find(|&i| t[i] >= 20.0).unwrap();
        (tg[at] - last).abs()
    };
    assert!(error_at_20("passivity") < error_at_20("open"), "{} vs {}", error_at_20("passivity"), error_at_20("open"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn all_with_out_writes_tables_and_selected_figures() {
    let d = temp("sel");
    let o = glidefish(&["reproduce", "all", "--out", d.to_str().unwrap(), "--reference", &reference_dir(), "--only", "5.5,fig-6.2", "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("Table 5.2") && stdout.contains("Table 4.1"), "the tables are printed");
    assert!(o.stderr.is_empty(), "--quiet: {}", String::from_utf8_lossy(&o.stderr));
    let mut names: Vec<String> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
    names.sort();
    assert_eq!(
        names,
        ["README.md", "fig_5_5_radius_vs_tail.csv", "fig_5_5_radius_vs_tail.svg", "fig_6_2_open_loop_vs_passivity.csv", "fig_6_2_open_loop_vs_passivity.svg"],
        "only the selected figures, and no temporary or checkpoint files"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_requests_exit_2_with_a_message() {
    let reference = reference_dir();
    let cases: Vec<(Vec<String>, &str)> = {
        let file = temp("file");
        std::fs::write(&file, b"x").unwrap();
        let under_file = file.join("figs");
        vec![
            (vec!["reproduce".into(), "figures".into(), "--reference".into(), reference.clone()], "--out DIR"),
            (vec!["reproduce".into(), "figures".into(), "--out".into(), under_file.display().to_string(), "--reference".into(), reference.clone()], "cannot create the directory"),
            (vec!["reproduce".into(), "figures".into(), "--out".into(), file.display().to_string(), "--reference".into(), reference.clone()], "not a directory"),
            (vec!["reproduce".into(), "figures".into(), "--out".into(), temp("x").display().to_string(), "--reference".into(), "/nonexistent-reference".into()], "reference directory not found"),
            (vec!["reproduce".into(), "figures".into(), "--out".into(), temp("y").display().to_string(), "--reference".into(), reference.clone(), "--only".into(), "5.4".into()], "no such figure"),
            (vec!["reproduce".into(), "table-5.2".into(), "--reference".into(), reference.clone(), "--only".into(), "5.5".into()], "--only"),
        ]
    };
    for (args, message) in &cases {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = glidefish(&a);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains(message), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{e}");
    }
    let _ = std::fs::remove_file(temp("file"));
}
