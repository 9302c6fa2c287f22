//! `glidefish reproduce figures --out DIR`: every figure of the dissertation the project
//! implements, as SVG with the CSV data behind it and an index `DIR/README.md`.
//!
//! Each figure is one of the project's own commands (`newton-region`, `basin`, `sweep spiral`,
//! `sagittal run`), built as the command line the index prints and run through the same
//! grammar and code, so that a figure here and the command a user types cannot drift apart.
//! Figs 4.1–4.2 are the scaling figures of `reproduce table-4.2 --plot`. The key number of
//! each caption is read back from the figure's own CSV.

use std::path::Path;
use std::time::Instant;

use clap::{Parser, ValueEnum};

use crate::cli::{Cli, Command};
use glidefish::datafile::DataFile;
use crate::commands::sagittal::SagittalCmd;
use crate::commands::sweep::SweepCmd;
use crate::error::{CliError, CliResult};
use crate::render::write_atomic;

/// How dense the maps and sweeps are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Resolution {
    /// Coarse grids (under a second in all; for tests and a first look).
    Quick,
    /// The grids of the index (Fig 5.2: 21×21×10 starts, Fig 5.3: 11×11×11): seconds on 2 cores.
    Default,
    /// About twice as dense along every axis (eight times the starts of the 3-D maps): tens of seconds.
    Fine,
}

impl Resolution {
    fn name(self) -> &'static str {
        match self {
            Resolution::Quick => "quick",
            Resolution::Default => "default",
            Resolution::Fine => "fine",
        }
    }
    /// Pick the count for this resolution.
    fn pick(self, quick: usize, default: usize, fine: usize) -> usize {
        match self {
            Resolution::Quick => quick,
            Resolution::Default => default,
            Resolution::Fine => fine,
        }
    }
}

/// The figures, in the order they are written: id (as `--only` takes it) and dissertation name.
pub const FIGURES: &[(&str, &str)] = &[
    ("4.1-4.2", "Figs 4.1–4.2"),
    ("5.1a", "Fig. 5.1a"),
    ("5.1b", "Fig. 5.1b"),
    ("5.2", "Fig. 5.2"),
    ("5.3", "Fig. 5.3"),
    ("5.5", "Fig. 5.5"),
    ("5.6", "Fig. 5.6"),
    ("6.2", "Fig. 6.2"),
    ("6.3-6.4", "Figs 6.3–6.4"),
    ("6.5-6.6", "Figs 6.5–6.6"),
    ("8.1", "Fig. 8.1"),
    ("8.2", "Fig. 8.2"),
    ("8.3", "Fig. 8.3"),
];

/// Check `--only` names against [`FIGURES`] ("5.1" selects 5.1a and 5.1b, "fig-6.2" = "6.2").
pub fn select(only: &[String]) -> CliResult<Vec<&'static str>> {
    if only.is_empty() {
        return Ok(FIGURES.iter().map(|f| f.0).collect());
    }
    let mut out = Vec::new();
    for o in only {
        let o = o.trim().trim_start_matches("fig-").trim_start_matches("fig");
        let hits: Vec<&str> = FIGURES.iter().map(|f| f.0).filter(|id| *id == o || (id.starts_with(o) && id[o.len()..].chars().all(|c| c.is_ascii_alphabetic()))).collect();
        if hits.is_empty() {
            return Err(CliError::bad(format!(
                "--only {o}: no such figure; choose from {}",
                FIGURES.iter().map(|f| f.0).collect::<Vec<_>>().join(", ")
            )));
        }
        for h in hits {
            if !out.contains(&h) {
                out.push(h);
            }
        }
    }
    Ok(FIGURES.iter().map(|f| f.0).filter(|id| out.contains(id)).collect())
}

/// What to write.
pub struct Request<'a> {
    pub dir: &'a Path,
    pub reference: &'a super::Reference,
    pub resolution: Resolution,
    pub figures: Vec<&'static str>,
    pub quiet: bool,
    pub scaling: super::Law,
}

/// One written figure, as the index lists it.
struct Entry {
    id: &'static str,
    title: String,
    files: Vec<String>,
    command: String,
    caption: String,
    notes: Vec<String>,
    seconds: f64,
}

/// Check that `dir` exists or can be made, and can be written (exit 2 otherwise).
pub fn prepare_dir(dir: &Path) -> CliResult {
    if dir.exists() && !dir.is_dir() {
        return Err(CliError::bad(format!("--out {}: exists and is not a directory", dir.display())));
    }
    std::fs::create_dir_all(dir).map_err(|e| CliError::bad(format!("--out {}: cannot create the directory: {e}", dir.display())))?;
    let probe = dir.join(format!(".glidefish-write-test-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| CliError::bad(format!("--out {}: cannot write into the directory: {e}", dir.display())))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Write the requested figures and the index. Figures that fail are reported together at the
/// end (exit 1), after every other figure and the index have been written.
pub fn write(r: &Request) -> CliResult {
    prepare_dir(r.dir)?;
    let started = Instant::now();
    let mut entries = Vec::new();
    let mut failures = Vec::new();
    let n = r.figures.len();
    for (k, id) in r.figures.iter().enumerate() {
        let t = Instant::now();
        match figure(r, id) {
            Ok(mut e) => {
                e.seconds = t.elapsed().as_secs_f64();
                if !r.quiet {
                    eprintln!("[{}/{n}] {:<13} {:>7.3} s  {}", k + 1, e.title, e.seconds, e.files.iter().map(|f| r.dir.join(f).display().to_string()).collect::<Vec<_>>().join(", "));
                }
                entries.push(e);
            }
            Err(e) => {
                if !r.quiet {
                    eprintln!("[{}/{n}] {:<13} failed: {e}", k + 1, title_of(id));
                }
                failures.push(format!("{}: {e}", title_of(id)));
            }
        }
    }
    let index = r.dir.join("README.md");
    write_atomic(&index, index_text(r, &entries, &failures).as_bytes())?;
    if !r.quiet {
        let n = entries.len();
        eprintln!("wrote {n} figure{} and {} in {:.1} s", if n == 1 { "" } else { "s" }, index.display(), started.elapsed().as_secs_f64());
    }
    if !failures.is_empty() {
        return Err(CliError::failed(format!("{} figure(s) failed: {}", failures.len(), failures.join("; "))));
    }
    Ok(())
}

fn title_of(id: &str) -> String {
    FIGURES.iter().find(|f| f.0 == id).map(|f| f.1.to_string()).unwrap_or_else(|| id.to_string())
}

fn index_text(r: &Request, entries: &[Entry], failures: &[String]) -> String {
    let mut s = String::from("# Figures of the dissertation, reproduced by glidefish\n\n");
    s += &format!(
        "Written by `glidefish reproduce figures --out {} --resolution {}` (glidefish {}). Each figure is an SVG with the CSV \
         data it is drawn from (every column names its unit); the command under it writes the same two files by itself. \
         What does not reproduce, and why: docs/discrepancies.md and docs/chapter6.md of the repository.\n\n",
        r.dir.display(),
        r.resolution.name(),
        env!("CARGO_PKG_VERSION")
    );
    s += "| figure | files | seconds |\n|---|---|---|\n";
    for e in entries {
        s += &format!("| {} | {} | {:.2} |\n", e.title, e.files.iter().map(|f| format!("[{f}]({f})")).collect::<Vec<_>>().join(", "), e.seconds);
    }
    s.push('\n');
    for e in entries {
        s += &format!("## {} (`--only {}`)\n\n", e.title, e.id);
        s += &format!("{}\n\n", e.caption);
        s += &format!("- files: {}\n", e.files.join(", "));
        s += &format!("- command: `{}`\n", e.command);
        for n in &e.notes {
            s += &format!("- note: {n}\n");
        }
        s.push('\n');
    }
    if !failures.is_empty() {
        s += "## Failed\n\n";
        for f in failures {
            s += &format!("- {f}\n");
        }
    }
    s
}

// ---------------------------------------------------------------------------------------
// Running a figure's command

/// Parse `glidefish ARGS…` with the real grammar (a failure here is a bug of this module).
fn parse(argv: &[String]) -> CliResult<Command> {
    Cli::try_parse_from(std::iter::once("glidefish".to_string()).chain(argv.iter().cloned()))
        .map(|c| c.command)
        .map_err(|e| CliError::failed(format!("internal error: `glidefish {}` does not parse: {e}", argv.join(" "))))
}

fn command_line(argv: &[String]) -> String {
    format!("glidefish {}", argv.join(" "))
}

fn argv(parts: &[&str]) -> Vec<String> {
    parts.iter().map(|s| s.to_string()).collect()
}

/// Run an ensemble (`newton-region` or `basin`) command.
/// The command line of an ensemble figure of Chapter 5: `command` at the Fig 5.1–5.3 controls
/// (miniature glider, 30 g, 0.5 cm, 45°), one `--vary` per entry of `vary`, then `extra`.
fn fig_5_ensemble(command: &str, vary: &[String], extra: &[&str]) -> Vec<String> {
    let mut a = argv(&[command, "--vehicle", "miniature-glider", "--m0", "30g", "--rp1", "0.5cm", "--tail", "45deg"]);
    for v in vary {
        a.push("--vary".into());
        a.push(v.clone());
    }
    a.extend(argv(extra));
    a
}

fn run_ensemble(argv: &[String]) -> CliResult {
    match parse(argv)? {
        Command::NewtonRegion(a) => super::super::ensemble::run_newton_region(a),
        Command::Basin(a) => super::super::ensemble::run_basin(a),
        _ => Err(CliError::failed("internal error: not an ensemble command")),
    }
}

/// Run a `sweep spiral` command; failed points make the figure fail.
fn run_sweep(argv: &[String]) -> CliResult {
    match parse(argv)? {
        Command::Sweep(SweepCmd::Spiral(a)) => {
            let c = super::super::sweep::run_spiral(a)?;
            if c.failures > 0 {
                return Err(CliError::failed(format!("{} of {} sweep points could not be solved (see the error column)", c.failures, c.points)));
            }
            Ok(())
        }
        _ => Err(CliError::failed("internal error: not a spiral sweep")),
    }
}

/// Run a `sagittal run` command; return its metrics CSV (it is given `--format csv`).
fn run_sagittal(argv: &[String]) -> CliResult<String> {
    match parse(argv)? {
        Command::Sagittal(SagittalCmd::Run(a)) => super::super::sagittal::run::execute(a),
        _ => Err(CliError::failed("internal error: not a sagittal run")),
    }
}

// ---------------------------------------------------------------------------------------
// Reading a figure's CSV back for its caption

/// A figure's own CSV, read back for its caption: a problem there is a failure of ours (exit 1),
/// not bad input.
fn read_data(path: &Path) -> CliResult<DataFile> {
    crate::commands::datafile::read(path).map_err(|e| CliError::failed(e.to_string()))
}

fn parse_data(text: &str, what: &str) -> CliResult<DataFile> {
    DataFile::parse(text, what).map_err(|e| CliError::failed(e.to_string()))
}

fn percent(k: usize, n: usize) -> f64 {
    100.0 * k as f64 / n.max(1) as f64
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

// ---------------------------------------------------------------------------------------
// The figures

fn figure(r: &Request, id: &'static str) -> CliResult<Entry> {
    let entry = |files: Vec<String>, command: String, caption: String, notes: Vec<String>| Entry { id, title: title_of(id), files, command, caption, notes, seconds: 0.0 };
    let path = |name: &str| r.dir.join(name).display().to_string();
    let res = r.resolution;
    match id {
        "4.1-4.2" => {
            let (t, curves) = super::table_4_2(r.reference, r.scaling)?;
            let (files, caption) = super::scaling_figures(r.dir, &t, &curves, r.scaling)?;
            Ok(entry(
                files,
                format!("glidefish reproduce table-4.2{} --plot {}", r.reference.flag(), r.dir.display()),
                format!("Cost performance index (Fig. 4.1) and horizontal speed (Fig. 4.2) of the scaled glider against scale, Table 4.2's points beside the computed curves; {caption}."),
                vec!["eq (4.14) defines the index with V_h; the printed column agrees with V/(V_v·m0), so both are drawn (docs/discrepancies.md)".into()],
            ))
        }
        "5.1a" | "5.1b" => {
            let b = id == "5.1b";
            let name = if b { "fig_5_1b_newton_region_alpha_beta_w3" } else { "fig_5_1a_newton_region_phi_theta_V" };
            let vary: Vec<String> = if b {
                vec![
                    format!("alpha=-10deg..10deg:{}", res.pick(5, 21, 41)),
                    format!("beta=-10deg..10deg:{}", res.pick(5, 21, 41)),
                    format!("w3=-0.9rad/s..1.1rad/s:{}", res.pick(3, 21, 41)),
                ]
            } else {
                vec![
                    format!("phi=-90deg..90deg:{}", res.pick(19, 37, 73)),
                    format!("theta=-90deg..90deg:{}", res.pick(19, 37, 73)),
                    format!("V=0.05m/s..0.55m/s:{}", res.pick(3, 11, 21)),
                ]
            };
            let (csv, svg) = (format!("{name}.csv"), format!("{name}.svg"));
            let a = fig_5_ensemble("newton-region", &vary, &["--method", "both", "--out", &path(&csv), "--plot", &path(&svg), "--fresh", "--quiet"]);
            run_ensemble(&a)?;
            let d = read_data(&r.dir.join(&csv))?;
            let (plain, damped) = (d.nums("plain_outcome")?, d.nums("damped_outcome")?);
            let n = plain.len();
            let hit = |v: &[f64]| v.iter().filter(|o| **o == 0.0).count();
            let at: Vec<(&str, f64)> = if b { vec![("alpha_deg", 0.0), ("beta_deg", 0.0), ("w3_rad_s", 0.1)] } else { vec![("phi_deg", -10.0), ("theta_deg", -10.0), ("V_m_s", 0.3)] };
            let verdict = |o: f64| match o as i64 {
                0 => "converges to the target",
                1 => "converges to another physical root",
                2 => "converges to a non-physical root",
                _ => "fails",
            };
            let default = match d.find(&at)? {
                Some(i) => format!(
                    "from the dissertation's default guess (θ = φ = −10°, ω3 = 0.1 rad/s, V = 0.3 m/s, α = β = 0) plain Newton {} in {} iterations, the trust region {} in {}",
                    verdict(plain[i]),
                    d.nums("plain_iterations")?[i],
                    verdict(damped[i]),
                    d.nums("damped_iterations")?[i]
                ),
                None => "the default guess is not on this grid".into(),
            };
            let target = match plain.iter().position(|o| *o == 0.0) {
                Some(i) => format!(" (θ = {:.4}°, φ = {:.4}°)", d.nums("plain_theta_deg")?[i], d.nums("plain_phi_deg")?[i]),
                None => String::new(),
            };
            let over = if b { "α, β and ω3 (φ = θ = −10°, V = 0.3 m/s)" } else { "φ, θ and V (α = β = 0, ω3 = 0.1 rad/s)" };
            Ok(entry(
                vec![svg, csv],
                command_line(&a),
                format!(
                    "Newton convergence region over initial guesses of {over} for m0 = 30 g, r_p1 = 0.5 cm, δ = 45°: plain Newton (the dissertation's) reaches the target spiral{target} from {:.1} % of the {n} guesses, our trust-region Newton from {:.1} %; {default}. Heat maps: three orthogonal slices through the grid point nearest the target (×), top row plain, bottom row damped; outcome 0 (dark) = the target, 1 another physical root, 2 a non-physical root, 3 failed.",
                    percent(hit(&plain), n),
                    percent(hit(&damped), n)
                ),
                vec![
                    if b { "ranges chosen (the axes of Fig. 5.1b are illegible in the OCR): α, β ∈ [−10°, 10°], ω3 ∈ [−0.9, 1.1] rad/s".into() } else { "ranges chosen (the axes of Fig. 5.1a are illegible in the OCR): φ, θ ∈ [−90°, 90°], V ∈ [0.05, 0.55] m/s".into() },
                    "§5.2.2 names δ = 30° in the text but the caption and its equilibrium are δ = 45°, used here".into(),
                ],
            ))
        }
        "5.2" | "5.3" => {
            let omega = id == "5.3";
            let name = if omega { "fig_5_3_basin_w1_w2_w3" } else { "fig_5_2_basin_phi_theta_v1" };
            let vary: Vec<String> = if omega {
                let k = res.pick(3, 11, 21);
                ["w1", "w2", "w3"].iter().map(|w| format!("{w}=-1rad/s..1rad/s:{k}")).collect()
            } else {
                vec![
                    format!("phi=-80deg..80deg:{}", res.pick(5, 21, 41)),
                    format!("theta=-80deg..80deg:{}", res.pick(5, 21, 41)),
                    format!("v1=0.05m/s..0.5m/s:{}", res.pick(3, 10, 20)),
                ]
            };
            let (csv, svg) = (format!("{name}.csv"), format!("{name}.svg"));
            let a = fig_5_ensemble("basin", &vary, &["--max-time", "200s", "--out", &path(&csv), "--plot", &path(&svg), "--fresh", "--quiet"]);
            run_ensemble(&a)?;
            let d = read_data(&r.dir.join(&csv))?;
            let conv = d.nums("converged")?;
            let time = d.nums("time_s")?;
            let n = conv.len();
            let mut times: Vec<f64> = time.iter().copied().filter(|t| t.is_finite()).collect();
            let k = times.len();
            let (lo, hi) = times.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), t| (a.min(*t), b.max(*t)));
            let med = median(&mut times);
            let axes: Vec<(&str, &str)> = if omega { vec![("w10_rad_s", "ω1"), ("w20_rad_s", "ω2"), ("w30_rad_s", "ω3")] } else { vec![("phi0_deg", "φ"), ("theta0_deg", "θ"), ("v10_m_s", "v1")] };
            // how much the mean convergence time changes along each axis
            let mut spread = Vec::new();
            for (c, sym) in &axes {
                let x = d.nums(c)?;
                let mut vals: Vec<f64> = x.clone();
                vals.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
                vals.dedup();
                let means: Vec<f64> = vals
                    .iter()
                    .map(|v| {
                        let ts: Vec<f64> = (0..n).filter(|&i| x[i] == *v && time[i].is_finite()).map(|i| time[i]).collect();
                        ts.iter().sum::<f64>() / ts.len().max(1) as f64
                    })
                    .collect();
                let (a, b) = means.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), t| (a.min(*t), b.max(*t)));
                spread.push(format!("{sym} {:.1} s", b - a));
            }
            let what = if omega { "ω1, ω2, ω3 (the other states at the spiral's)" } else { "φ, θ and v1 (the other states at the spiral's)" };
            Ok(entry(
                vec![svg, csv],
                command_line(&a),
                format!(
                    "Basin of attraction of the steady spiral (m0 = 30 g, r_p1 = 0.5 cm, δ = 45°) over initial {what}: {:.1} % of the {n} starts converge within 200 s, in {:.1}–{:.1} s (median {:.1} s); the mean convergence time changes across the range by {}. Heat maps: convergence time on three orthogonal slices through the grid point nearest the target (×); grey: not converged.",
                    percent(k, n),
                    lo,
                    hi,
                    med,
                    spread.join(", ")
                ),
                vec![
                    if omega { "range chosen: ω1, ω2, ω3 ∈ [−1, 1] rad/s (the spiral: ω = (0.284, −0.177, 0.259) rad/s)".into() } else { "ranges chosen: φ, θ ∈ [−80°, 80°], v1 ∈ [0.05, 0.5] m/s".into() },
                    "converged = within 0.5°, 0.005 m/s, 0.01 rad/s of the spiral for 5 s (basin's defaults); the dissertation does not print its criterion".into(),
                    if omega { "§5.2.4: of the three angular velocities only ω1 has a noticeable influence on the convergence time".into() } else { "§5.2.4: convergence is fast when pitch and roll are negative and the speed neither too high nor too low".into() },
                ],
            ))
        }
        "5.5" | "5.6" | "8.1" | "8.2" | "8.3" => sweep_figure(r, id, entry),
        "6.2" | "6.3-6.4" | "6.5-6.6" => sagittal_figure(r, id, entry),
        other => Err(CliError::failed(format!("internal error: unknown figure {other}"))),
    }
}

fn sweep_figure(r: &Request, id: &'static str, entry: impl Fn(Vec<String>, String, String, Vec<String>) -> Entry) -> CliResult<Entry> {
    let res = r.resolution;
    // (file name, vehicle, m0, r_p1, tail, x key, y keys, what, notes)
    let (name, vehicle, m0, rp1, tail, x, ys, what, notes): (&str, &str, String, String, String, &str, &str, &str, Vec<String>) = match id {
        "5.5" => (
            "fig_5_5_radius_vs_tail",
            "miniature-glider",
            "30g".into(),
            "0.5cm".into(),
            format!("30deg..60deg:{}", res.pick(4, 13, 61)),
            "tail_deg",
            "R_m",
            "Turning radius against the tail angle δ (m0 = 30 g, r_p1 = 0.5 cm)",
            vec!["range δ = 30°–60° as Table 5.2; R_m is the physical radius, the CSV also holds R_dissertation_m (without v2, as Table 5.2)".into()],
        ),
        "5.6" => (
            "fig_5_6_radius_vs_m0",
            "miniature-glider",
            format!("10g..50g:{}", res.pick(5, 17, 81)),
            "0.5cm".into(),
            "45deg".into(),
            "m0_kg",
            "R_m",
            "Turning radius against the excess mass m0 (r_p1 = 0.5 cm, δ = 45°)",
            vec!["the caption of Fig. 5.6 is lost in the OCR: r_p1 = 0.5 cm and δ = 45° (as Table 5.2's m0 rows) and m0 = 10–50 g are chosen".into()],
        ),
        "8.1" => (
            "fig_8_1_kappa_tau_V_vs_tail",
            "grace",
            "30g".into(),
            "0.6cm".into(),
            format!("5deg..60deg:{}", res.pick(4, 12, 56)),
            "tail_deg",
            "curvature_per_m,torsion_per_m,V_m_s",
            "Curvature κ, torsion τ and speed V of Grace's steady spiral against the tail angle δ (m0 = 30 g, r_p1 = 0.6 cm)",
            vec!["§8.2 fixes m0 and r_p1 at \"30 g and 6 cm\" (OCR); 6 cm is outside Grace's ±2 cm rail, read as 0.6 cm; δ = 5°–60° chosen".into()],
        ),
        "8.2" => (
            "fig_8_2_kappa_tau_V_vs_m0",
            "grace",
            format!("10g..100g:{}", res.pick(4, 19, 91)),
            "0.6cm".into(),
            "45deg".into(),
            "m0_kg",
            "curvature_per_m,torsion_per_m,V_m_s",
            "Curvature κ, torsion τ and speed V of Grace's steady spiral against the excess mass m0 (r_p1 = 0.6 cm, δ = 45°)",
            vec!["the fixed controls of Figs 8.2–8.3 are not legible: r_p1 = 0.6 cm (as Fig. 8.1), δ = 45° and m0 = 10–100 g are chosen".into()],
        ),
        _ => (
            "fig_8_3_kappa_tau_V_vs_rp1",
            "grace",
            "30g".into(),
            format!("0.2cm..1.9cm:{}", res.pick(4, 18, 86)),
            "45deg".into(),
            "r_p1_m",
            "curvature_per_m,torsion_per_m,V_m_s",
            "Curvature κ, torsion τ and speed V of Grace's steady spiral against the movable-mass position r_p1 (m0 = 30 g, δ = 45°)",
            vec!["the fixed controls of Figs 8.2–8.3 are not legible: m0 = 30 g (as Fig. 8.1), δ = 45° and r_p1 = 0.2–1.9 cm (inside Grace's rail, assumed ±2 cm) are chosen".into()],
        ),
    };
    let (csv, svg) = (format!("{name}.csv"), format!("{name}.svg"));
    let (pc, ps) = (r.dir.join(&csv).display().to_string(), r.dir.join(&svg).display().to_string());
    let a = argv(&["sweep", "spiral", "--vehicle", vehicle, "--m0", &m0, "--rp1", &rp1, "--tail", &tail, "--format", "csv", "--out", &pc, "--plot", &ps, "--x", x, "--y", ys]);
    run_sweep(&a)?;
    let d = read_data(&r.dir.join(&csv))?;
    let xs = d.nums(x)?;
    let (x_unit, x_scale, x_sym) = match x {
        "tail_deg" => ("°", 1.0, "δ"),
        "m0_kg" => (" g", 1000.0, "m0"),
        _ => (" cm", 100.0, "r_p1"),
    };
    let (i0, i1) = (0, xs.len() - 1);
    let mut parts = Vec::new();
    for y in ys.split(',') {
        let v = d.nums(y)?;
        let (sym, unit) = match y {
            "R_m" => ("R", "m"),
            "curvature_per_m" => ("κ", "1/m"),
            "torsion_per_m" => ("τ", "1/m"),
            _ => ("V", "m/s"),
        };
        let mono = if v.windows(2).all(|w| w[1] < w[0]) {
            "falling throughout"
        } else if v.windows(2).all(|w| w[1] > w[0]) {
            "rising throughout"
        } else {
            "not monotonic"
        };
        parts.push(format!("{sym} from {:.3} {unit} to {:.3} {unit} ({mono})", v[i0], v[i1]));
    }
    let caption = format!(
        "{what}: as {x_sym} goes from {}{x_unit} to {}{x_unit}, {}.",
        super::super::steady::round(xs[i0] * x_scale),
        super::super::steady::round(xs[i1] * x_scale),
        parts.join("; ")
    );
    Ok(entry(vec![svg, csv], command_line(&a), caption, notes))
}

fn sagittal_figure(r: &Request, id: &'static str, entry: impl Fn(Vec<String>, String, String, Vec<String>) -> Entry) -> CliResult<Entry> {
    let (name, scenario) = match id {
        "6.2" => ("fig_6_2_open_loop_vs_passivity", "fig-6.2"),
        "6.3-6.4" => ("fig_6_3_6_4_passivity_gains", "fig-6.3-6.4"),
        _ => ("fig_6_5_6_6_observer", "fig-6.5-6.6"),
    };
    let (csv, svg) = (format!("{name}.csv"), format!("{name}.svg"));
    let (pc, ps) = (r.dir.join(&csv).display().to_string(), r.dir.join(&svg).display().to_string());
    let a = argv(&["sagittal", "run", "--scenario", scenario, "--k-fd", "2.95kg/m/rad", "--csv", &pc, "--plot", &ps, "--format", "csv"]);
    let metrics = parse_data(&run_sagittal(&a)?, "sagittal run metrics")?;
    let ctrl = metrics.texts("controller")?;
    let settle = metrics.nums("settling_time_s")?;
    let peak = metrics.nums("peak_command_deg")?;
    let st = |i: usize| if settle[i].is_finite() { format!("{:.2} s", settle[i]) } else { "does not settle".into() };
    let kfd_note = "K_Fδ = 2.95 kg/m/rad, the misplaced-decimal reading of §6.2.3: with the printed 29.5 the dissertation's K_C = 2 loop is unstable on the full model (docs/chapter6.md; `--k-fd 29.5kg/m/rad` shows it)".to_string();
    let (caption, mut notes) = match id {
        "6.2" => (
            format!(
                "Glide angle and control of the sagittal model from θ_g = −35° (V = 0.2 m/s): the open loop settles to θ_ge within 2 % of the initial error in {}, passivity control (6.30) with K_C = 2 in {} (peak |u_δ| {:.2}°).",
                st(0),
                st(1),
                peak[1]
            ),
            vec![],
        ),
        "6.3-6.4" => {
            let rows: Vec<String> = (0..ctrl.len()).map(|i| format!("{}: peak |u_δ| {:.2}°, settles in {}", ctrl[i], peak[i], st(i))).collect();
            (format!("Control effort u_δ (Fig. 6.3) and glide angle (Fig. 6.4) of passivity control for several K_C: {}.", rows.join("; ")), vec![])
        }
        _ => {
            let rms = metrics.nums("observer_rms_theta_g_deg")?;
            let noise = metrics.nums("noise_std_deg")?;
            (
                format!(
                    "Measured (noisy) and true pitch (Fig. 6.5) and the observer's glide-angle estimate beside the true one (Fig. 6.6), passivity K_C = 2 on the true state, pitch noise variance 0.1 rad² per sample (σ = {:.1}°): the estimate's RMS error after 10 s is {:.2}°.",
                    noise[0], rms[0]
                ),
                vec!["the dissertation's \"variance R = 0.1\" has no unit; rad² is used here, `--noise-var 0.1deg^2` gives the other reading (docs/chapter6.md)".into()],
            )
        }
    };
    notes.push(kfd_note);
    Ok(entry(vec![svg, csv], command_line(&a), caption, notes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selection_and_csv_reading() {
        assert_eq!(select(&[]).unwrap().len(), FIGURES.len());
        assert_eq!(select(&["5.1".into()]).unwrap(), ["5.1a", "5.1b"]);
        assert_eq!(select(&["fig-6.2".into(), "4.1-4.2".into()]).unwrap(), ["4.1-4.2", "6.2"]);
        assert!(select(&["5.4".into()]).unwrap_err().to_string().contains("no such figure"));
        let d = parse_data("a,b,c\n1,\"x, y\",NaN\n2,z,3\n", "t").unwrap();
        assert_eq!(d.texts("b").unwrap(), ["x, y", "z"]);
        assert!(d.nums("c").unwrap()[0].is_nan());
        assert_eq!(d.find(&[("a", 2.0)]).unwrap(), Some(1));
        assert_eq!(median(&mut [3.0, 1.0, 2.0, 10.0]), 2.5);
    }

    #[test]
    fn every_figure_command_parses() {
        // the commands are built from strings: check the grammar accepts each of them
        for a in [
            argv(&["newton-region", "--vary", "phi=-90deg..90deg:3", "--out", "x.csv"]),
            argv(&["basin", "--vary", "w1=-1rad/s..1rad/s:3", "--max-time", "200s", "--out", "x.csv", "--fresh", "--quiet"]),
            argv(&["sweep", "spiral", "--m0", "30g", "--rp1", "0.5cm", "--tail", "45deg", "--format", "csv", "--x", "tail_deg", "--y", "R_m"]),
            argv(&["sagittal", "run", "--scenario", "fig-6.5-6.6", "--k-fd", "2.95kg/m/rad", "--format", "csv"]),
        ] {
            parse(&a).unwrap_or_else(|e| panic!("{a:?}: {e}"));
        }
    }
}
