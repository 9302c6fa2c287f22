//! `glidefish newton-region` (§5.2.2, Fig. 5.1) and `glidefish basin` (§5.2.4, Figs 5.2–5.3).

use std::path::PathBuf;

use clap::Args;
use glidefish::dynamics::{Controls, Model};
use glidefish::ensemble::basin::{Band, BasinSpec};
use glidefish::ensemble::basin_map::{self, BasinMap, BasinRow, BasinSummary};
use glidefish::ensemble::component::{Component, GuessComponent, StartComponent};
use glidefish::ensemble::heatmap::HeatMapSink;
use glidefish::ensemble::region_map::{self, Method as NewtonMethod, RegionMap, RegionRow};
use glidefish::ensemble::{Axis, Sampling};
use glidefish::equilibrium::{spiral, NewtonOptions};
use glidefish::sim::dopri::DopriOptions;
use glidefish::units::{range, Dimension};

use super::args::{positive_number, quantity, values};
use super::ensemble_run::{report, Bar, RunArgs};
use super::steady::check_range;
use super::vehicle::resolve;
use crate::error::{CliError, CliResult};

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
    let m0 = quantity("--m0", &c.m0, Dimension::MASS)?;
    let rp1 = quantity("--rp1", &c.rp1, Dimension::LENGTH)?;
    let tail = quantity("--tail", &c.tail, Dimension::ANGLE)?;
    check_range(&vehicle, "m0", m0)?;
    check_range(&vehicle, "r_p1", rp1)?;
    check_range(&vehicle, "tail", tail)?;
    let model = Model::new(&vehicle);
    let controls = Controls::new(m0, rp1, tail);
    let target = spiral::solve(&model, controls, None, &NewtonOptions::default()).map_err(super::steady::map_err)?;
    Ok(Resolved { vehicle, model, controls, target })
}

/// Parse `--vary NAME=FROM..TO:COUNT` flags into grid axes (SI values) of components `C`.
fn parse_vary<C: Component>(vary: &[String]) -> CliResult<Vec<(Axis, C)>> {
    if vary.is_empty() || vary.len() > 3 {
        return Err(CliError::bad(format!("--vary: give one to three components (got {})", vary.len())));
    }
    let mut axes: Vec<(Axis, C)> = Vec::new();
    for v in vary {
        let (name, range) = v
            .split_once('=')
            .ok_or_else(|| CliError::bad(format!("--vary \"{v}\": expected NAME=FROM..TO:COUNT, e.g. phi=-90deg..90deg:91")))?;
        let c = C::from_name(name.trim()).map_err(|e| CliError::bad(format!("--vary {e}")))?;
        if axes.iter().any(|(_, d)| *d == c) {
            return Err(CliError::bad(format!("--vary {}: given twice", c.name())));
        }
        let vals = values(&format!("--vary {}", c.name()), range, c.dimension())?;
        axes.push((Axis { name: c.name().to_string(), values: vals }, c));
    }
    let lens: Vec<usize> = axes.iter().map(|(a, _)| a.values.len()).collect();
    if let Err(n) = range::product_within(&lens, range::MAX_GRID_POINTS) {
        let shown = if n == u64::MAX { "more than 18,446,744,073,709,551,615".to_string() } else { range::thousands(n) };
        return Err(CliError::bad(format!("--vary: the grid has {shown} points; at most {} allowed", range::thousands(range::MAX_GRID_POINTS))));
    }
    Ok(axes)
}

/// The heat maps' axes: name with display unit, values in display units.
fn axes_meta<C: Component>(axes: &[(Axis, C)]) -> Vec<(String, Vec<f64>)> {
    axes.iter().map(|(a, c)| (format!("{}_{}", a.name, c.unit()), a.values.iter().map(|v| v * c.display_factor()).collect())).collect()
}

/// The heat-map sink for `plot` (if any), refused before the run if the grid cannot be mapped.
fn heat_sink<R, F: FnMut(&R, &mut Vec<f64>) -> u64>(plot: &Option<PathBuf>, axes: &[(String, Vec<f64>)], n_values: usize, options: &crate::render::heatmap::MapOptions, f: F) -> CliResult<Option<HeatMapSink<F>>> {
    match plot {
        Some(p) => {
            let map = crate::render::heatmap::grid(axes, n_values, options).map_err(|e| CliError::bad(format!("--plot {}: {e}", p.display())))?;
            Ok(Some(HeatMapSink::new(map, f)))
        }
        None => Ok(None),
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
    #[command(flatten)]
    pub threads: crate::cli::Threads,
    /// A component of the initial guess and its values, e.g. phi=-90deg..90deg:91 (repeat, up to 3;
    /// at most 10,000,000 values each and 1,000,000,000 grid points).
    #[arg(long, allow_hyphen_values = true)]
    pub vary: Vec<String>,
    /// Which solver(s).
    #[arg(long, value_enum, default_value = "both")]
    pub method: Method,
    /// Newton iteration limit (1 to 10000).
    #[arg(long, default_value_t = 50)]
    pub max_iterations: usize,
    /// Heat map of the plain-Newton outcome (and damped, side by side) (.svg or .png; 2-D grids, or three orthogonal slices of a 3-D grid), with the target spiral marked ×, e.g. map.png.
    #[arg(long, value_parser = crate::render::paths::figure_arg)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub figure: crate::cli::FigureArgs,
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

pub fn run_newton_region(a: NewtonRegionArgs) -> CliResult {
    NewtonOptions { max_iterations: a.max_iterations, ..Default::default() }.validate().map_err(super::steady::newton_option_err)?;
    let r = resolve_controls(&a.controls)?;
    let axes = parse_vary::<GuessComponent>(&a.vary)?;
    if let Some(p) = &a.plot {
        crate::render::check_figure_path(p)?;
    }
    let methods = match a.method {
        Method::Plain => vec![NewtonMethod::Plain],
        Method::Damped => vec![NewtonMethod::Damped],
        Method::Both => vec![NewtonMethod::Plain, NewtonMethod::Damped],
    };
    let target = r.target.state();
    let map = RegionMap {
        model: &r.model,
        controls: r.controls,
        target,
        components: axes.iter().map(|x| x.1).collect(),
        sampling: Sampling::Grid(axes.iter().map(|(ax, _)| ax.clone()).collect()),
        methods,
        max_iterations: a.max_iterations,
    };
    let fingerprint = map.fingerprint(&r.vehicle);
    let cols: Vec<String> = map.methods.iter().map(|m| format!("{}_outcome", m.name())).collect();
    let title = format!("{}: Newton convergence region, m0 = {}, r_p1 = {}, tail = {}", r.vehicle.name, a.controls.m0, a.controls.rp1, a.controls.tail);
    let mut options = map_options(a.slices, axes.iter().map(|(_, c)| target[c.index()] * c.display_factor()).collect());
    options.categories = ["target", "other physical root", "non-physical root", "failed"].map(String::from).to_vec();
    let meta = axes_meta(&axes);
    let outcomes = |row: &RegionRow, out: &mut Vec<f64>| {
        out.extend(row.results.iter().map(|(_, m)| m.outcome as f64));
        row.index
    };
    let mut heat = heat_sink(&a.plot, &meta, cols.len(), &options, outcomes)?;
    let opts = a.run.options()?;
    let mut bar = Bar::new("newton-region", a.run.quiet);
    let ran = region_map::run_to(&map, a.run.out_path(), &fingerprint, &mut heat, &mut bar, &opts);
    report(ran, bar, &a.run, map.sampling.len(), |()| match (&a.plot, &heat) {
        (Some(p), Some(h)) => crate::render::heatmap::draw_map(&h.map, p, &meta, &cols, "Newton outcome", &title, &options).map_err(|e| CliError::failed(format!("plot {}: {e}", p.display()))),
        _ => Ok(()),
    })
}

/// One line on a finished basin map: how many starts converged (and the median and 90th
/// percentile of their convergence times), reached the time limit, or failed.
fn basin_summary(s: &BasinSummary, max_time: f64) -> String {
    if s.starts == 0 {
        return "basin: no trajectories".to_string();
    }
    let times = match (s.median_time_s, s.p90_time_s) {
        (Some(m), Some(p)) => format!("median time {m:.1} s, 90th percentile {p:.1} s"),
        _ => "no convergence times".to_string(),
    };
    format!(
        "basin: {} of {} starts converged ({:.1} %), {times}; {} reached the {max_time} s limit ({:.1} %); {} failed",
        s.converged,
        s.starts,
        s.percent(s.converged),
        s.time_limit,
        s.percent(s.time_limit),
        s.failed
    )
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
    #[command(flatten)]
    pub threads: crate::cli::Threads,
    /// A component of the initial state and its values, e.g. phi=-80deg..80deg:100 (repeat, up to 3;
    /// at most 10,000,000 values each and 1,000,000,000 grid points).
    /// Components: phi, theta, psi, v1, v2, v3, w1, w2, w3. With --random, FROM..TO:2 gives the box.
    #[arg(long, allow_hyphen_values = true)]
    pub vary: Vec<String>,
    /// Instead of the grid, this many points drawn uniformly in the box of the --vary ranges
    /// (1 to 1,000,000,000), e.g. 100000.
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
    /// Interval of the band checks (the convergence time's resolution), e.g. 0.1s; at most
    /// 10,000,000 checks up to --max-time.
    #[arg(long, allow_hyphen_values = true, default_value = "0.1s")]
    pub check_interval: String,
    /// Relative tolerance of the integrator.
    #[arg(long, allow_hyphen_values = true, default_value = "1e-6")]
    pub rtol: String,
    /// Absolute tolerance of the integrator.
    #[arg(long, allow_hyphen_values = true, default_value = "1e-9")]
    pub atol: String,
    /// Heat map of the convergence time (.svg or .png; 2-D grids, or three orthogonal slices of a 3-D grid), with the target spiral marked ×, e.g. map.png.
    #[arg(long, value_parser = crate::render::paths::figure_arg)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub figure: crate::cli::FigureArgs,
    /// Where the slices of a 3-D grid lie: through the grid point nearest the target, or the grid's middle.
    #[arg(long, value_enum, default_value = "target")]
    pub slices: Slices,
    #[command(flatten)]
    pub run: RunArgs,
}

fn parse_band(s: &str) -> CliResult<Band> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(CliError::bad(format!("--band \"{s}\": expected ANGLE,SPEED,RATE, e.g. 0.5deg,0.005m/s,0.01rad/s")));
    }
    let b = Band {
        angle: quantity("--band angle", parts[0], Dimension::ANGLE)?,
        speed: quantity("--band speed", parts[1], Dimension::SPEED)?,
        rate: quantity("--band rate", parts[2], Dimension::ANGULAR_RATE)?,
    };
    if !(b.angle > 0.0 && b.speed > 0.0 && b.rate > 0.0) {
        return Err(CliError::bad(format!("--band \"{s}\": every half-width must be positive")));
    }
    Ok(b)
}

pub fn run_basin(a: BasinArgs) -> CliResult {
    let r = resolve_controls(&a.controls)?;
    let axes = parse_vary::<StartComponent>(&a.vary)?;
    let grid: Vec<Axis> = axes.iter().map(|(ax, _)| ax.clone()).collect();
    let sampling = match a.random {
        None => Sampling::Grid(grid),
        Some(0) => return Err(CliError::bad("--random: must be at least 1")),
        Some(n) if n > range::MAX_GRID_POINTS => return Err(CliError::bad(format!("--random: {n} is more than the limit of {}", range::thousands(range::MAX_GRID_POINTS)))),
        Some(n) => Sampling::random_in_box(&grid, n, a.seed),
    };
    if let Some(p) = &a.plot {
        if a.random.is_some() {
            return Err(CliError::bad("--plot: heat maps need a grid; drop --random"));
        }
        crate::render::check_figure_path(p)?;
    }
    let max_time = quantity("--max-time", &a.max_time, Dimension::TIME)?;
    let dwell = quantity("--dwell", &a.dwell, Dimension::TIME)?;
    let check = quantity("--check-interval", &a.check_interval, Dimension::TIME)?;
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
    spec.validate().map_err(|e| {
        let flag = match &e {
            glidefish::ensemble::basin::BasinSpecError::OutOfRange { field: "check_interval", .. } => "--check-interval",
            glidefish::ensemble::basin::BasinSpecError::OutOfRange { field: "dwell", .. } => "--dwell",
            _ => "--max-time",
        };
        CliError::bad(format!("{flag}: {e}"))
    })?;
    let map = BasinMap { spec, components: axes.iter().map(|x| x.1).collect(), sampling };
    let fingerprint = map.fingerprint(&r.vehicle);
    let title = format!("{}: basin of the steady spiral, m0 = {}, r_p1 = {}, tail = {}", r.vehicle.name, a.controls.m0, a.controls.rp1, a.controls.tail);
    let base = map.base();
    let options = map_options(a.slices, axes.iter().map(|(_, c)| base[c.index()] * c.display_factor()).collect());
    let meta = axes_meta(&axes);
    let time = |row: &BasinRow, out: &mut Vec<f64>| {
        out.push(row.time_s);
        row.index
    };
    let mut heat = heat_sink(&a.plot, &meta, 1, &options, time)?;
    let opts = a.run.options()?;
    let mut bar = Bar::new("basin", a.run.quiet);
    let ran = basin_map::run_to(&map, a.run.out_path(), &fingerprint, &mut heat, &mut bar, &opts);
    report(ran, bar, &a.run, map.sampling.len(), |summary| {
        if !a.run.quiet {
            eprintln!("{}", basin_summary(&summary, max_time));
        }
        match (&a.plot, &heat) {
            (Some(p), Some(h)) => crate::render::heatmap::draw_map(&h.map, p, &meta, &["time_s".to_string()], "convergence time (s); grey: not converged; ×: target", &title, &options)
                .map_err(|e| CliError::failed(format!("plot {}: {e}", p.display()))),
            _ => Ok(()),
        }
    })
}
