//! `glidefish heading sweep`: the regime map of Chapter 7's heading controller over (ε, tail
//! limit, k1, k2) (issue 12, item 7), through the library's ensemble runner
//! (`glidefish::heading::map`): rows to `--out` with checkpoint and resume, progress on a
//! terminal, the tally of the regimes on standard output, and the map as a figure.

use std::path::PathBuf;

use clap::Args;
use glidefish::heading::map::{self, MapAxis, MapSpecError, RegimeGrid, RegimeMap, RegimeSummary, RegimeTag};
use glidefish::heading::regime::RegimeError;
use glidefish::heading::run::HeadingRequest;
use glidefish::units::Dimension;

use crate::commands::args::{quantity, values};
use crate::commands::ensemble_run::{report, runner_error, Bar, RunArgs};
use crate::commands::steady::print_output;
use crate::commands::vehicle::resolve;
use crate::error::{CliError, CliResult};
use crate::render::json::{to_string, Layout};
use crate::render::record::Format;

/// Map the regimes of the sliding-mode heading controller (§7.3) over a grid of the boundary
/// layer ε, the tail limit, k1 and k2.
///
/// Each grid point is one heading run of §7.3 on the vehicle (Grace: 40 g, 5 mm, from
/// ψ = 30°, θ = −30°, v1 = 0.27 m/s, the yaw-only law (7.26), k3 = 0.01, T = 0.1 s, ideal
/// instruments), classified by its regime report: converged, steady offset, limit cycle,
/// diverged, not settled (or failed). Row i is the same for any --threads, --block or
/// interruption. Standard output gets the count of each regime (and the fastest converged
/// run); the rows (index, the four parameters, regime, settling_time_s, steady_error_deg,
/// amplitude_deg, period_s, saturated_share, final_error_deg, peak_error_deg; an empty cell
/// where a number does not apply) go to --out.
#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub threads: crate::cli::Threads,
    /// Built-in vehicle name or vehicle file.
    #[arg(long, default_value = "grace")]
    pub vehicle: String,
    /// Boundary-layer widths ε of sat(s/ε): a list or range in rad/s (1/s and /s read as
    /// rad/s), e.g. 0.1rad/s,1rad/s,10rad/s or 0.1/s..2/s:5.
    #[arg(long, allow_hyphen_values = true, default_value = "0.1rad/s,1rad/s,10rad/s,30rad/s")]
    pub epsilon: String,
    /// Tail-angle limits, e.g. 10deg,15deg,30deg,60deg (at most the vehicle's tail range).
    #[arg(long, allow_hyphen_values = true, default_value = "15deg,30deg,60deg")]
    pub tail_limit: String,
    /// k1 of γ = k1·|e|^k2 + k3, e.g. 10,30,50.
    #[arg(long, allow_hyphen_values = true, default_value = "10,30,50")]
    pub k1: String,
    /// k2 of γ (the exponent), e.g. 0.8,1,1.2.
    #[arg(long, allow_hyphen_values = true, default_value = "0.8,1,1.2")]
    pub k2: String,
    /// k0 of the sliding surface s = ė + k0·e (7.16), in 1/s, e.g. 10 or 3/s.
    #[arg(long, allow_hyphen_values = true, default_value = "10")]
    pub k0: String,
    /// Length of each run (at least the regime report's 30 s window), e.g. 60s. The default, 120 s,
    /// lets the final window see a settled cycle beyond the glide's slow (~20 s) mode.
    #[arg(long, allow_hyphen_values = true, default_value = "120s")]
    pub duration: String,
    /// Output file of the rows (.csv, or .parquet with the `parquet` feature; `-` for standard
    /// output, the tally then on standard error), written as .NAME.partial beside it with a
    /// checkpoint after every block, renamed when complete. Without it the rows are only
    /// tallied (and drawn).
    #[arg(long, value_parser = crate::render::paths::table_arg)]
    pub out: Option<PathBuf>,
    /// Continue an interrupted run of the same --out.
    #[arg(long)]
    pub resume: bool,
    /// Discard an interrupted run of the same --out and start over.
    #[arg(long, conflicts_with = "resume")]
    pub fresh: bool,
    /// Runs per block (each block is computed in parallel, then written and checkpointed).
    #[arg(long, default_value_t = 2048)]
    pub block: u64,
    /// Stop (as if interrupted) once this many rows are written; for testing resume, e.g. 100.
    #[arg(long, hide = true)]
    pub stop_after_rows: Option<u64>,
    /// Fail at this step of the write path (1 = the first); for testing, e.g. 3.
    #[arg(long, hide = true)]
    pub fail_at_step: Option<u64>,
    /// The regime map as a figure (.svg, .png or .pdf): regimes as colours over the two --plot-axes,
    /// one panel per combination of the values of the other two, e.g. regimes.svg.
    #[arg(long, value_parser = crate::render::paths::figure_arg)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub figure: crate::cli::FigureArgs,
    /// The two axes of each panel (horizontal, vertical): two of epsilon, tail-limit, k1, k2.
    #[arg(long, default_value = "epsilon,tail-limit")]
    pub plot_axes: String,
    /// Draw only the panels with this axis at the grid value nearest to this one, e.g. k1=30
    /// or k2=1 (repeatable; one of the two axes that are not --plot-axes).
    #[arg(long, allow_hyphen_values = true)]
    pub plot_at: Vec<String>,
    /// Format of the tally on standard output.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// No progress bar and no closing line.
    #[arg(long, short)]
    pub quiet: bool,
}

/// A list of ε values: rad/s (or deg/s), or 1/s and /s read as rad/s (s is in rad/s).
fn epsilon_values(text: &str) -> CliResult<Vec<f64>> {
    let dim = Dimension::ANGULAR_RATE;
    glidefish::units::range::values(text, dim)
        .or_else(|e| glidefish::units::range::values(&per_second_as_rad(text), dim).map_err(|_| e))
        .map_err(|e| CliError::bad(format!("--epsilon: {e} (1/s and /s are read as rad/s)")))
}

/// `text` with every `/s` unit that is not `rad/s` or `deg/s` written `rad/s` (and the unit
/// `1/s` after a space, as in `3 1/s`, too).
fn per_second_as_rad(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 8);
    let mut rest = text;
    while let Some(k) = rest.find("/s") {
        out.push_str(&rest[..k]);
        if !(out.ends_with("rad") || out.ends_with("deg")) {
            // `3 1/s`: the unit 1/s after the number
            if out.ends_with(" 1") || out.ends_with("\t1") {
                out.pop();
            }
            out.push_str("rad");
        }
        out.push_str("/s");
        rest = &rest[k + 2..];
    }
    out.push_str(rest);
    out
}

/// `--k0`: a number, or a rate in 1/s.
fn k0_value(text: &str) -> CliResult<f64> {
    quantity("--k0", text, Dimension::DIMENSIONLESS).or_else(|e| quantity("--k0", text, Dimension::PER_TIME).map_err(|_| e))
}

/// The map's own refusal in the words of the flags.
fn spec_error(e: MapSpecError) -> CliError {
    match &e {
        MapSpecError::EmptyAxis { axis } | MapSpecError::Setting { axis, .. } => CliError::bad(format!("--{}: {e}", axis.name())),
        MapSpecError::TailRange { .. } => CliError::bad(format!("--tail-limit: {e}")),
        MapSpecError::TooManyPoints { .. } => CliError::bad(format!("--epsilon, --tail-limit, --k1, --k2: {e}")),
        MapSpecError::BaseSettings(_) => CliError::bad(format!("--k0: {e}")),
        MapSpecError::Regime(RegimeError::RunShorterThanWindow { window, .. }) => CliError::bad(format!("--duration: {e}: give at least {window} s")),
        MapSpecError::Request { field: "duration", .. } | MapSpecError::Regime(_) => CliError::bad(format!("--duration: {e}")),
        MapSpecError::Equilibrium { .. } => CliError::failed(e.to_string()),
        _ => CliError::bad(e.to_string()),
    }
}

fn parse_plot_axes(text: &str) -> CliResult<(MapAxis, MapAxis)> {
    let names: Vec<&str> = text.split(',').map(str::trim).collect();
    let axis = |n: &str| MapAxis::from_name(n).ok_or_else(|| CliError::bad(format!("--plot-axes \"{text}\": {n:?} is not an axis (epsilon, tail-limit, k1, k2)")));
    match names.as_slice() {
        [x, y] => {
            let (x, y) = (axis(x)?, axis(y)?);
            if x == y {
                return Err(CliError::bad(format!("--plot-axes \"{text}\": the two axes must differ")));
            }
            Ok((x, y))
        }
        _ => Err(CliError::bad(format!("--plot-axes \"{text}\": give two axes, e.g. epsilon,tail-limit"))),
    }
}

/// `--plot-at NAME=VALUE` as (axis, grid index nearest to VALUE).
fn parse_plot_at(items: &[String], m: &RegimeMap, panel: (MapAxis, MapAxis)) -> CliResult<Vec<(MapAxis, usize)>> {
    let mut out: Vec<(MapAxis, usize)> = Vec::new();
    for item in items {
        let (name, value) = item.split_once('=').ok_or_else(|| CliError::bad(format!("--plot-at \"{item}\": expected NAME=VALUE, e.g. k1=30")))?;
        let a = MapAxis::from_name(name).ok_or_else(|| CliError::bad(format!("--plot-at \"{item}\": {name:?} is not an axis (epsilon, tail-limit, k1, k2)")))?;
        if a == panel.0 || a == panel.1 {
            return Err(CliError::bad(format!("--plot-at \"{item}\": {} is an axis of the panels (--plot-axes); fix one of the other two", a.name())));
        }
        if out.iter().any(|f| f.0 == a) {
            return Err(CliError::bad(format!("--plot-at {}: given twice", a.name())));
        }
        let v = match a {
            MapAxis::Epsilon => epsilon_values(value).map_err(|e| CliError::bad(format!("--plot-at {e}")))?,
            MapAxis::TailLimit => values("--plot-at tail-limit", value, Dimension::ANGLE)?,
            _ => values(&format!("--plot-at {}", a.name()), value, Dimension::DIMENSIONLESS)?,
        };
        let [v] = v.as_slice() else {
            return Err(CliError::bad(format!("--plot-at \"{item}\": give one value")));
        };
        let grid = m.values(a);
        let k = (0..grid.len()).min_by(|&i, &j| (grid[i] - v).abs().total_cmp(&(grid[j] - v).abs())).unwrap_or(0);
        out.push((a, k));
    }
    Ok(out)
}

/// The tally as a table, CSV or JSON.
fn render_summary(s: &RegimeSummary, format: Format, head: &str) -> String {
    match format {
        Format::Json => to_string(s, Layout::Records) + "\n",
        Format::Csv => {
            let mut out = String::from("regime,runs,share_percent\n");
            for t in RegimeTag::ALL {
                out.push_str(&format!("{},{},{:?}\n", t.name(), s.count(t), s.percent(s.count(t))));
            }
            out
        }
        Format::Table => {
            let mut out = format!("{head}\n{:<15} {:>9} {:>8}\n", "regime", "runs", "share");
            for t in RegimeTag::ALL {
                out.push_str(&format!("{:<15} {:>9} {:>6.1} %\n", t.label(), s.count(t), s.percent(s.count(t))));
            }
            match &s.fastest {
                Some(f) => out.push_str(&format!(
                    "fastest converged: ε = {} rad/s, tail limit {}°, k1 = {}, k2 = {}: settled at {:.2} s (row {})\n",
                    f.epsilon_rad_s,
                    crate::render::regime_map::short(f.tail_limit_deg),
                    f.k1,
                    f.k2,
                    f.settling_time_s,
                    f.index
                )),
                None => out.push_str("no run converged\n"),
            }
            out
        }
    }
}

pub fn run(a: SweepArgs) -> CliResult {
    let format = a.format;
    print_output(format, compute(a))
}

fn compute(a: SweepArgs) -> CliResult<String> {
    let vehicle = resolve(&a.vehicle)?;
    let mut base = HeadingRequest::section_7_3();
    base.settings.k0 = k0_value(&a.k0)?;
    base.duration = quantity("--duration", &a.duration, Dimension::TIME)?;
    let m = RegimeMap {
        vehicle: &vehicle,
        base,
        epsilon: epsilon_values(&a.epsilon)?,
        tail_limit: values("--tail-limit", &a.tail_limit, Dimension::ANGLE)?,
        k1: values("--k1", &a.k1, Dimension::DIMENSIONLESS)?,
        k2: values("--k2", &a.k2, Dimension::DIMENSIONLESS)?,
    };
    m.validate().map_err(spec_error)?;
    if a.block == 0 {
        return Err(CliError::bad("--block: must be at least 1"));
    }
    if a.out.is_none() && (a.resume || a.fresh) {
        return Err(CliError::bad(format!("--{}: needs --out (the file of the run)", if a.resume { "resume" } else { "fresh" })));
    }
    // the figure: checked before any run
    let plot = match &a.plot {
        None => None,
        Some(p) => {
            crate::render::check_figure_path(p)?;
            let axes = parse_plot_axes(&a.plot_axes)?;
            let at = parse_plot_at(&a.plot_at, &m, axes)?;
            let grid = RegimeGrid::new(&m).map_err(|e| CliError::bad(format!("--plot {}: {e}", p.display())))?;
            let panels = grid.facets(axes.0, axes.1, &at).map_err(|e| CliError::bad(format!("--plot-at: {e}")))?.len();
            if panels > crate::render::regime_map::MAX_PANELS {
                return Err(CliError::bad(format!(
                    "--plot {}: {panels} panels (one per combination of the other two axes); at most {}: fix one with --plot-at, e.g. --plot-at k2=1",
                    p.display(),
                    crate::render::regime_map::MAX_PANELS
                )));
            }
            Some((p.clone(), axes, at, grid))
        }
    };
    let lens = m.lens();
    let head = format!(
        "heading sweep on {}: {} runs (ε {} × tail limit {} × k1 {} × k2 {}) of {} s, k0 = {}",
        vehicle.name,
        m.len(),
        lens[0],
        lens[1],
        lens[2],
        lens[3],
        m.base.duration,
        m.base.settings.k0
    );
    // the regime of every point, for the figure
    let mut grid: Option<RegimeGrid> = plot.as_ref().map(|p| p.3.clone());
    let mut bar = Bar::new("heading sweep", a.quiet);
    let summary = match &a.out {
        None => {
            let s = map::run(&m, &mut grid, &mut bar, a.block).map_err(runner_error)?;
            Some(s)
        }
        Some(out) => {
            let run_args = RunArgs { out: out.clone(), resume: a.resume, fresh: a.fresh, block: a.block, stop_after_rows: a.stop_after_rows, fail_at_step: a.fail_at_step, quiet: a.quiet };
            let opts = run_args.options()?;
            let fingerprint = m.fingerprint();
            let ran = map::run_to(&m, run_args.out_path(), &fingerprint, &mut grid, &mut bar, &opts);
            let mut got = None;
            report(ran, bar, &run_args, m.len(), |s| {
                got = Some(s);
                Ok(())
            })?;
            got
        }
    };
    let Some(summary) = summary else { return Err(CliError::failed("the run ended without a summary")) };
    if let (Some((p, axes, at, _)), Some(grid)) = (&plot, &grid) {
        let facets = grid.facets(axes.0, axes.1, at).map_err(|e| CliError::failed(e.to_string()))?;
        let others: Vec<MapAxis> = MapAxis::ALL.into_iter().filter(|x| *x != axes.0 && *x != axes.1).collect();
        let fixed_fast = at.iter().any(|f| f.0 == others[1]);
        let cols = if fixed_fast { facets.len().min(4) } else { m.values(others[1]).len() };
        let title = format!("{}: regimes of the sliding-mode heading control, {} s runs, k0 = {}", vehicle.name, m.base.duration, m.base.settings.k0);
        crate::render::regime_map::draw(grid, &facets, cols, &title, p).map_err(|e| CliError::failed(format!("plot {}: {e}", p.display())))?;
    }
    let text = render_summary(&summary, a.format, &head);
    if a.out.as_deref().is_some_and(crate::render::output::is_stdout) {
        // the rows are on standard output: the tally goes to standard error
        eprint!("{text}");
        return Ok(String::new());
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::per_second_as_rad;

    #[test]
    fn per_second_reads_as_radians_per_second() {
        assert_eq!(per_second_as_rad("0.1/s..2/s:5"), "0.1rad/s..2rad/s:5");
        assert_eq!(per_second_as_rad("0.1rad/s,20/s,3 1/s,5deg/s"), "0.1rad/s,20rad/s,3 rad/s,5deg/s");
        assert_eq!(per_second_as_rad("1"), "1");
    }
}
