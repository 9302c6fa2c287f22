//! `glidefish newton-region` (§5.2.2, Fig. 5.1) and `glidefish basin` (§5.2.4, Figs 5.2–5.3).

use std::path::PathBuf;

use clap::Args;
use glidefish::dynamics::{Controls, Model};
use glidefish::ensemble::basin::{self, Band, BasinSpec, Ending};
use glidefish::ensemble::newton_region::{classify, Outcome};
use glidefish::ensemble::{Axis, Sampling};
use glidefish::equilibrium::{spiral, Damping, NewtonOptions};
use glidefish::sim::dopri::DopriOptions;
use glidefish::units::Dimension;

use super::args::{positive_number, quantity, values};
use super::ensemble_run::{self, Finished, Job, RunArgs};
use super::steady::check_range;
use super::vehicle::resolve;
use crate::error::{CliError, CliResult};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The controls of the steady spiral whose region or basin is mapped.
#[derive(Debug, Args, Clone)]
pub struct SpiralControls {
    /// Built-in vehicle name or vehicle file.
    #[arg(long, allow_hyphen_values = true, default_value = "miniature-glider")]
    pub vehicle: String,
    /// Excess mass, e.g. 30g.
    #[arg(long, allow_hyphen_values = true, default_value = "30g")]
    pub m0: String,
    /// Movable-mass position, e.g. 0.5cm.
    #[arg(long, allow_hyphen_values = true, default_value = "0.5cm")]
    pub rp1: String,
    /// Tail angle, e.g. 45deg.
    #[arg(long, allow_hyphen_values = true, default_value = "45deg")]
    pub tail: String,
}

struct Resolved {
    vehicle: glidefish::Vehicle,
    model: Model,
    controls: Controls,
    target: spiral::Spiral,
}

fn resolve_controls(c: &SpiralControls) -> CliResult<Resolved> {
    let vehicle = resolve(&c.vehicle)?;
    let m0 = quantity("--m0", &c.m0, Dimension::Mass)?;
    let rp1 = quantity("--rp1", &c.rp1, Dimension::Length)?;
    let tail = quantity("--tail", &c.tail, Dimension::Angle)?;
    check_range(&vehicle, "m0", m0)?;
    check_range(&vehicle, "r_p1", rp1)?;
    check_range(&vehicle, "tail", tail)?;
    let model = Model::new(&vehicle);
    let controls = Controls::new(m0, rp1, tail);
    let target = spiral::solve(&model, controls, None, &NewtonOptions::default()).map_err(super::steady::map_err)?;
    Ok(Resolved { vehicle, model, controls, target })
}

/// A component that can be varied: its name, dimension, display unit and factor SI → display.
fn component(name: &str, allowed: &[(&'static str, Dimension, &'static str, f64)]) -> CliResult<(&'static str, Dimension, &'static str, f64)> {
    allowed.iter().copied().find(|c| c.0 == name).ok_or_else(|| {
        CliError::bad(format!(
            "--vary {name}: unknown component; choose from {}",
            allowed.iter().map(|c| c.0).collect::<Vec<_>>().join(", ")
        ))
    })
}

/// Parse `--vary NAME=FROM..TO:COUNT` flags into grid axes (SI values).
fn parse_vary(vary: &[String], allowed: &[(&'static str, Dimension, &'static str, f64)]) -> CliResult<Vec<(Axis, &'static str, f64)>> {
    if vary.is_empty() || vary.len() > 3 {
        return Err(CliError::bad(format!("--vary: give one to three components (got {})", vary.len())));
    }
    let mut axes = Vec::new();
    for v in vary {
        let (name, range) = v
            .split_once('=')
            .ok_or_else(|| CliError::bad(format!("--vary \"{v}\": expected NAME=FROM..TO:COUNT, e.g. phi=-90deg..90deg:91")))?;
        let (n, dim, unit, k) = component(name.trim(), allowed)?;
        if axes.iter().any(|(a, _, _): &(Axis, &str, f64)| a.name == n) {
            return Err(CliError::bad(format!("--vary {n}: given twice")));
        }
        let vals = values(&format!("--vary {n}"), range, dim)?;
        axes.push((Axis { name: n.to_string(), values: vals }, unit, k));
    }
    Ok(axes)
}

fn fmt(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else {
        format!("{x:?}")
    }
}

// ───────────────────────────── newton-region ─────────────────────────────

/// Map from which initial guesses Newton's method reaches the steady spiral (§5.2.2).
///
/// Each point of the grid over one to three of the six unknowns (theta, phi, w3, V, alpha,
/// beta) is used as the initial guess, the others fixed at the dissertation's guess
/// (θ = −10°, φ = −10°, ω3 = 0.1 rad/s, V = 0.3 m/s, α = β = 0) or `--base`. Columns per
/// method (`plain_` = the dissertation's undamped Newton, `damped_` = our trust region):
/// `outcome` 0 = converged to the target, 1 = converged to another physical root,
/// 2 = converged to a non-physical root, 3 = failed; `reason` 0 = none, 1 = iteration
/// limit, 2 = singular Jacobian, 3 = line search, 4 = trust region collapsed,
/// 5 = non-finite; `iterations`; `residual`; and the root found (NaN unless converged).
#[derive(Debug, Args)]
pub struct NewtonRegionArgs {
    #[command(flatten)]
    pub controls: SpiralControls,
    /// A component of the initial guess and its values, e.g. phi=-90deg..90deg:91 (repeat, up to 3).
    #[arg(long, allow_hyphen_values = true)]
    pub vary: Vec<String>,
    /// Which solver(s).
    #[arg(long, value_enum, default_value = "both")]
    pub method: Method,
    /// Newton iteration limit.
    #[arg(long, default_value_t = 50)]
    pub max_iterations: usize,
    /// Heat map of the plain-Newton outcome (and damped, side by side) (.svg or .png; 2-D grids, or three orthogonal slices of a 3-D grid), with the target spiral marked ×.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Where the slices of a 3-D grid lie: through the grid point nearest the target, or the grid's middle.
    #[arg(long, value_enum, default_value = "target")]
    pub slices: Slices,
    #[command(flatten)]
    pub run: RunArgs,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Slices {
    Target,
    Middle,
}

/// The heat maps' options for a target whose varied components are `target` (display units):
/// marked, and sliced through (or the grid's middle).
fn map_options(slices: Slices, target: Vec<f64>) -> crate::render::heatmap::MapOptions {
    crate::render::heatmap::MapOptions { at: (slices == Slices::Target).then(|| target.clone()), marker: Some(target), categories: Vec::new() }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    Plain,
    Damped,
    Both,
}

fn guess_components() -> Vec<(&'static str, Dimension, &'static str, f64)> {
    vec![
        ("theta", Dimension::Angle, "deg", 1.0 / DEG),
        ("phi", Dimension::Angle, "deg", 1.0 / DEG),
        ("w3", Dimension::AngularRate, "rad_s", 1.0),
        ("V", Dimension::Speed, "m_s", 1.0),
        ("alpha", Dimension::Angle, "deg", 1.0 / DEG),
        ("beta", Dimension::Angle, "deg", 1.0 / DEG),
    ]
}

pub fn run_newton_region(a: NewtonRegionArgs) -> CliResult {
    let r = resolve_controls(&a.controls)?;
    let comps = guess_components();
    let axes = parse_vary(&a.vary, &comps)?;
    if let Some(p) = &a.plot {
        crate::render::check_figure_path(p)?;
    }
    let idx: Vec<usize> = axes.iter().map(|(ax, _, _)| comps.iter().position(|c| c.0 == ax.name).unwrap()).collect();
    let grid = Sampling::Grid(axes.iter().map(|(ax, _, _)| ax.clone()).collect());
    let methods: Vec<(&str, Damping)> = match a.method {
        Method::Plain => vec![("plain", Damping::None)],
        Method::Damped => vec![("damped", Damping::TrustRegion)],
        Method::Both => vec![("plain", Damping::None), ("damped", Damping::TrustRegion)],
    };
    let mut header: Vec<String> = vec!["index".into()];
    for (ax, unit, _) in &axes {
        header.push(format!("{}_{unit}", ax.name));
    }
    for (m, _) in &methods {
        for c in ["outcome", "reason", "iterations", "residual", "theta_deg", "phi_deg", "w3_rad_s", "V_m_s", "alpha_deg", "beta_deg"] {
            header.push(format!("{m}_{c}"));
        }
    }
    let target = r.target.state();
    let fingerprint = format!(
        "newton-region v1; vehicle {:?}; controls {:?}; target {:?}; axes {:?}; methods {:?}; max_iterations {}",
        r.vehicle, r.controls, target, axes.iter().map(|a| &a.0).collect::<Vec<_>>(), methods, a.max_iterations
    );
    let job = Job { fingerprint, rows: grid.len(), header: header.join(",") };
    let (model, controls) = (&r.model, r.controls);
    let eval = |i: u64| {
        let p = grid.point(i);
        let mut guess = spiral::DISSERTATION_GUESS;
        for (k, &j) in idx.iter().enumerate() {
            guess[j] = p[k];
        }
        let mut cells = vec![i.to_string()];
        for (k, (_, _, f)) in axes.iter().enumerate() {
            cells.push(fmt(p[k] * f));
        }
        for (_, damping) in &methods {
            let o = NewtonOptions { damping: *damping, max_iterations: a.max_iterations, ..Default::default() };
            let pt = classify(model, controls, &target, guess, &o, 1e-6);
            let (code, reason, root) = match &pt.outcome {
                Outcome::Target => (0, 0, Some(target)),
                Outcome::Elsewhere { root, physical } => (if *physical { 1 } else { 2 }, 0, Some(*root)),
                Outcome::Failed(fr) => (3, fr.code(), None),
            };
            cells.push(code.to_string());
            cells.push(reason.to_string());
            cells.push(pt.iterations.to_string());
            cells.push(fmt(pt.residual));
            let root = root.unwrap_or([f64::NAN; 6]);
            for (j, v) in root.iter().enumerate() {
                cells.push(fmt(if matches!(j, 0 | 1 | 4 | 5) { v / DEG } else { *v }));
            }
        }
        cells.join(",")
    };
    let cols: Vec<String> = methods.iter().map(|(m, _)| format!("{m}_outcome")).collect();
    let title = format!("{}: Newton convergence region, m0 = {}, r_p1 = {}, tail = {}", r.vehicle.name, a.controls.m0, a.controls.rp1, a.controls.tail);
    let mut options = map_options(a.slices, idx.iter().zip(&axes).map(|(&j, (_, _, k))| target[j] * k).collect());
    options.categories = ["target", "other physical root", "non-physical root", "failed"].map(String::from).to_vec();
    let finish = |csv: &std::path::Path| match &a.plot {
        Some(p) => crate::render::heatmap::from_csv(csv, p, &axes_meta(&axes), &cols, "Newton outcome", &title, &options)
            .map_err(|e| CliError::failed(format!("plot {}: {e}", p.display()))),
        None => Ok(()),
    };
    report(ensemble_run::run(&job, &a.run, "newton-region", eval, finish)?, &a.run, &job)
}

/// One line on a finished basin map, read back from its results: how many starts converged
/// (and the median and 90th percentile of their convergence times), reached the time limit,
/// or failed.
fn basin_summary(csv: &std::path::Path, max_time: f64) -> Result<String, String> {
    use std::io::BufRead;
    let f = std::fs::File::open(csv).map_err(|e| e.to_string())?;
    let mut lines = std::io::BufReader::new(f).lines();
    let header = lines.next().ok_or("empty results")?.map_err(|e| e.to_string())?;
    let col = |name: &str| header.split(',').position(|h| h == name).ok_or(format!("no column {name}"));
    let (ie, it) = (col("ending")?, col("time_s")?);
    let (mut times, mut limit, mut failed) = (Vec::new(), 0usize, 0usize);
    for line in lines {
        let line = line.map_err(|e| e.to_string())?;
        let cells: Vec<&str> = line.split(',').collect();
        match cells.get(ie).copied() {
            Some("0") => times.push(cells.get(it).and_then(|c| c.parse::<f64>().ok()).unwrap_or(f64::NAN)),
            Some("1") => limit += 1,
            _ => failed += 1,
        }
    }
    let n = times.len() + limit + failed;
    let pct = |k: usize| 100.0 * k as f64 / n.max(1) as f64;
    times.sort_by(f64::total_cmp);
    let q = |p: f64| times.get(((times.len() as f64 - 1.0) * p).round() as usize).copied().unwrap_or(f64::NAN);
    Ok(format!(
        "basin: {} of {n} starts converged ({:.1} %), median time {:.1} s, 90th percentile {:.1} s; {limit} reached the {max_time} s limit ({:.1} %); {failed} failed",
        times.len(),
        pct(times.len()),
        q(0.5),
        q(0.9),
        pct(limit)
    ))
}

fn axes_meta(axes: &[(Axis, &'static str, f64)]) -> Vec<(String, Vec<f64>)> {
    axes.iter().map(|(a, unit, k)| (format!("{}_{unit}", a.name), a.values.iter().map(|v| v * k).collect())).collect()
}

fn report(f: Finished, a: &RunArgs, job: &Job) -> CliResult {
    match f {
        Finished::Complete => {
            if !a.quiet {
                eprintln!("wrote {} ({} rows)", a.out.display(), job.rows);
            }
            Ok(())
        }
        Finished::Stopped { rows } => Err(CliError::failed(format!(
            "stopped after {rows} of {} rows as requested; continue with --resume",
            job.rows
        ))),
    }
}

// ───────────────────────────── basin ─────────────────────────────

/// Map the basin of attraction of the steady spiral with convergence times (§5.2.4).
///
/// Each point is an initial state: the varied components take the grid (or random) values,
/// the others the steady spiral's own (φ*, θ*, v*, ω*), ψ = 0. The trajectory is simulated
/// until it has stayed within the band (default 0.5°, 0.005 m/s, 0.01 rad/s of the spiral,
/// heading and position excluded) for the dwell time — converged, with the convergence time
/// the start of that stay — or until the time limit. Columns: the initial values,
/// `converged` (1/0), `ending` (0 converged, 1 time limit, 2 integration failed), `time_s`
/// (NaN unless converged), the final state and the number of steps.
#[derive(Debug, Args)]
pub struct BasinArgs {
    #[command(flatten)]
    pub controls: SpiralControls,
    /// A component of the initial state and its values, e.g. phi=-80deg..80deg:100 (repeat, up to 3).
    /// Components: phi, theta, psi, v1, v2, v3, w1, w2, w3. With --random, FROM..TO:2 gives the box.
    #[arg(long, allow_hyphen_values = true)]
    pub vary: Vec<String>,
    /// Instead of the grid, this many points drawn uniformly in the box of the --vary ranges.
    #[arg(long)]
    pub random: Option<u64>,
    /// Seed of the random sample.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Time limit per trajectory, e.g. 200s.
    #[arg(long, allow_hyphen_values = true, default_value = "200s")]
    pub max_time: String,
    /// Time the state must stay in the band, e.g. 5s.
    #[arg(long, allow_hyphen_values = true, default_value = "5s")]
    pub dwell: String,
    /// Band half-widths: angle, speed, rate, e.g. 0.5deg,0.005m/s,0.01rad/s.
    #[arg(long, allow_hyphen_values = true, default_value = "0.5deg,0.005m/s,0.01rad/s")]
    pub band: String,
    /// Interval of the band checks (the convergence time's resolution), e.g. 0.1s.
    #[arg(long, allow_hyphen_values = true, default_value = "0.1s")]
    pub check_interval: String,
    /// Relative tolerance of the integrator.
    #[arg(long, allow_hyphen_values = true, default_value = "1e-6")]
    pub rtol: String,
    /// Absolute tolerance of the integrator.
    #[arg(long, allow_hyphen_values = true, default_value = "1e-9")]
    pub atol: String,
    /// Heat map of the convergence time (.svg or .png; 2-D grids, or three orthogonal slices of a 3-D grid), with the target spiral marked ×.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Where the slices of a 3-D grid lie: through the grid point nearest the target, or the grid's middle.
    #[arg(long, value_enum, default_value = "target")]
    pub slices: Slices,
    #[command(flatten)]
    pub run: RunArgs,
}

fn state_components() -> Vec<(&'static str, Dimension, &'static str, f64)> {
    vec![
        ("phi", Dimension::Angle, "deg", 1.0 / DEG),
        ("theta", Dimension::Angle, "deg", 1.0 / DEG),
        ("psi", Dimension::Angle, "deg", 1.0 / DEG),
        ("v1", Dimension::Speed, "m_s", 1.0),
        ("v2", Dimension::Speed, "m_s", 1.0),
        ("v3", Dimension::Speed, "m_s", 1.0),
        ("w1", Dimension::AngularRate, "rad_s", 1.0),
        ("w2", Dimension::AngularRate, "rad_s", 1.0),
        ("w3", Dimension::AngularRate, "rad_s", 1.0),
    ]
}

fn parse_band(s: &str) -> CliResult<Band> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(CliError::bad(format!("--band \"{s}\": expected ANGLE,SPEED,RATE, e.g. 0.5deg,0.005m/s,0.01rad/s")));
    }
    let b = Band {
        angle: quantity("--band angle", parts[0], Dimension::Angle)?,
        speed: quantity("--band speed", parts[1], Dimension::Speed)?,
        rate: quantity("--band rate", parts[2], Dimension::AngularRate)?,
    };
    if !(b.angle > 0.0 && b.speed > 0.0 && b.rate > 0.0) {
        return Err(CliError::bad(format!("--band \"{s}\": every half-width must be positive")));
    }
    Ok(b)
}

pub fn run_basin(a: BasinArgs) -> CliResult {
    let r = resolve_controls(&a.controls)?;
    let comps = state_components();
    let axes = parse_vary(&a.vary, &comps)?;
    let idx: Vec<usize> = axes.iter().map(|(ax, _, _)| comps.iter().position(|c| c.0 == ax.name).unwrap()).collect();
    let sampling = match a.random {
        None => Sampling::Grid(axes.iter().map(|(ax, _, _)| ax.clone()).collect()),
        Some(n) => {
            if n == 0 {
                return Err(CliError::bad("--random: must be at least 1"));
            }
            let lo = axes.iter().map(|(ax, _, _)| ax.values.iter().cloned().fold(f64::INFINITY, f64::min)).collect();
            let hi = axes.iter().map(|(ax, _, _)| ax.values.iter().cloned().fold(f64::NEG_INFINITY, f64::max)).collect();
            Sampling::Random { names: axes.iter().map(|(ax, _, _)| ax.name.clone()).collect(), lo, hi, n, seed: a.seed }
        }
    };
    if let Some(p) = &a.plot {
        if a.random.is_some() {
            return Err(CliError::bad("--plot: heat maps need a grid; drop --random"));
        }
        crate::render::check_figure_path(p)?;
    }
    let max_time = quantity("--max-time", &a.max_time, Dimension::Time)?;
    let dwell = quantity("--dwell", &a.dwell, Dimension::Time)?;
    let check = quantity("--check-interval", &a.check_interval, Dimension::Time)?;
    if !(max_time > 0.0 && dwell >= 0.0 && check > 0.0) || dwell > max_time {
        return Err(CliError::bad("--max-time and --check-interval must be positive, and --dwell between 0 and --max-time"));
    }
    let spec = BasinSpec {
        model: &r.model,
        controls: r.controls,
        target: r.target.reduced_state(),
        band: parse_band(&a.band)?,
        dwell,
        max_time,
        check_interval: check,
        integrator: DopriOptions { rtol: positive_number("--rtol", &a.rtol)?, atol: positive_number("--atol", &a.atol)?, ..Default::default() },
    };
    let t = spec.target;
    // base initial state (φ, θ, ψ, v1, v2, v3, ω1, ω2, ω3) = the spiral's own
    let base = [t[0], t[1], 0.0, t[2], t[3], t[4], t[5], t[6], t[7]];
    let mut header: Vec<String> = vec!["index".into()];
    for (ax, unit, _) in &axes {
        header.push(format!("{}0_{unit}", ax.name));
    }
    for c in ["converged", "ending", "time_s", "final_phi_deg", "final_theta_deg", "final_v1_m_s", "final_v2_m_s", "final_v3_m_s", "final_w1_rad_s", "final_w2_rad_s", "final_w3_rad_s", "steps"] {
        header.push(c.into());
    }
    let fingerprint = format!(
        "basin v1; vehicle {:?}; controls {:?}; target {:?}; sampling {:?}; band {:?}; dwell {dwell}; max_time {max_time}; check {check}; integrator {:?}",
        r.vehicle, r.controls, t, sampling, spec.band, spec.integrator
    );
    let job = Job { fingerprint, rows: sampling.len(), header: header.join(",") };
    let eval = |i: u64| {
        let p = sampling.point(i);
        let mut s0 = base;
        for (k, &j) in idx.iter().enumerate() {
            s0[j] = p[k];
        }
        let o = basin::run(&spec, s0[0], s0[1], s0[2], [s0[3], s0[4], s0[5]], [s0[6], s0[7], s0[8]]);
        let mut cells = vec![i.to_string()];
        for (k, (_, _, f)) in axes.iter().enumerate() {
            cells.push(fmt(p[k] * f));
        }
        let code = o.ending.code();
        cells.push(((o.ending == Ending::Converged) as u8).to_string());
        cells.push(code.to_string());
        cells.push(fmt(o.time));
        let f = o.final_state;
        cells.push(fmt(f[0] / DEG));
        cells.push(fmt(f[1] / DEG));
        for v in &f[2..8] {
            cells.push(fmt(*v));
        }
        cells.push(o.steps.to_string());
        cells.join(",")
    };
    let title = format!("{}: basin of the steady spiral, m0 = {}, r_p1 = {}, tail = {}", r.vehicle.name, a.controls.m0, a.controls.rp1, a.controls.tail);
    let options = map_options(a.slices, idx.iter().zip(&axes).map(|(&j, (_, _, k))| base[j] * k).collect());
    let finish = |csv: &std::path::Path| {
        if !a.run.quiet {
            eprintln!("{}", basin_summary(csv, max_time).map_err(|e| CliError::failed(format!("summary of {}: {e}", csv.display())))?);
        }
        match &a.plot {
            Some(p) => crate::render::heatmap::from_csv(csv, p, &axes_meta(&axes), &["time_s".to_string()], "convergence time (s); grey: not converged; ×: target", &title, &options)
                .map_err(|e| CliError::failed(format!("plot {}: {e}", p.display()))),
            None => Ok(()),
        }
    };
    report(ensemble_run::run(&job, &a.run, "basin", eval, finish)?, &a.run, &job)
}
