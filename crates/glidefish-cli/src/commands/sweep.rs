//! `glidefish sweep glide|spiral`: steady motions over Cartesian products of controls.

use std::path::PathBuf;

use clap::{Args, Subcommand};
use glidefish::continuation::grid::{GridOptions, Simulate};
use glidefish::equilibrium::sweep;
use glidefish::units::Dimension;

use super::args::values;
use super::steady::SolverArgs;
use super::vehicle::resolve;
use super::ensemble_run::SweepBar;
use crate::error::{CliError, CliResult};
use crate::render::json::{self, Layout};
use crate::render::record::{csv_header, csv_row, Format, Record, Typed, Value};
use rayon::prelude::*;

use crate::render::lines::{stacked, Look, Panel, Series};

#[derive(Debug, Subcommand)]
pub enum SweepCmd {
    /// Sweep steady spirals over m0 × r_p1 × tail.
    Spiral(SweepSpiralArgs),
    /// Sweep steady glides over m0 × r_p1.
    Glide(SweepGlideArgs),
}

/// Output options shared by both sweeps.
#[derive(Debug, Args)]
pub struct SweepOutput {
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Write the results to this file instead of standard output (`-`: standard output; a
    /// device or FIFO is written into, a symbolic link followed to its target).
    #[arg(long, value_parser = crate::render::paths::file_arg)]
    pub out: Option<PathBuf>,
    /// Plot an output against an input (.svg, .png or .pdf); one curve per value of the other inputs, e.g. R.svg.
    #[arg(long, value_parser = crate::render::paths::figure_arg)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub figure: crate::cli::FigureArgs,
    /// Horizontal axis of the plot: an input key (m0_kg, r_p1_m, tail_deg) [default: the input with most values].
    #[arg(long)]
    pub x: Option<String>,
    /// Vertical axis of the plot: any output key, e.g. R_m, V_m_s, curvature_per_m, torsion_per_m, theta_deg;
    /// several keys, comma-separated, give charts stacked over the same horizontal axis.
    #[arg(long)]
    pub y: Option<String>,
    /// The units the inputs were typed in: the table and the legends show them (CSV and JSON
    /// keep the SI keys).
    #[arg(skip)]
    pub typed: Typed,
}

/// Steady spirals over a grid of controls: each solve continued from its neighbour, every
/// line in the tail angle traced as a branch by arclength continuation (through folds; the
/// `spirals` and `stable_spirals` columns count the spirals that coexist at a point), and
/// doubtful points checked by simulating the full model (`--simulate`; the `motion` column
/// names what the glider does: steady spiral, periodic, tumbling, not settled).
///
/// Values: `30g`, a list `10g,20g,35g`, a range with a step `10g..40g:5g` or with a count
/// `30deg..60deg:7`. A point that cannot be solved is reported in its row (column `error`)
/// and makes the exit code 1 once every point has been tried.
#[derive(Debug, Args)]
pub struct SweepSpiralArgs {
    /// Built-in vehicle name or path to a vehicle TOML file, e.g. grace or my-glider.toml
    /// (`glidefish vehicle list` shows the built-ins).
    #[arg(long, default_value = "miniature-glider")]
    pub vehicle: String,
    /// Net buoyancy mass m0: one value, a list or a range (FROM..TO:STEP, or FROM..TO:COUNT
    /// with both ends included), e.g. 30g, 10g,20g,35g, 10g..40g:5g or 10g..40g:7.
    #[arg(long, allow_hyphen_values = true)]
    pub m0: String,
    /// Movable-mass position r_p1: one value, a list or a range (FROM..TO:STEP or
    /// FROM..TO:COUNT), e.g. 0.5cm, 3mm,5mm,7mm or 0.3cm..0.7cm:0.1cm.
    #[arg(long, allow_hyphen_values = true)]
    pub rp1: String,
    /// Tail angle δ: one value, a list or a range (FROM..TO:STEP or FROM..TO:COUNT), e.g.
    /// 45deg, 30deg,45deg or 5deg..60deg:5deg.
    #[arg(long, allow_hyphen_values = true)]
    pub tail: String,
    /// Which points are checked by simulating the full model from the dissertation's initial
    /// state: `doubtful` (no spiral found, several, no stable one, or one far from a grid
    /// neighbour's; then the neighbours of any point whose spiral changed), `all`, or `never`
    /// (the branches only: no `motion` column).
    #[arg(long, value_enum, default_value = "doubtful")]
    pub simulate: SimulatePolicy,
    /// Simulated time of each checking run, e.g. 600s.
    #[arg(long, default_value = "600s", allow_hyphen_values = true)]
    pub settle_time: String,
    #[command(flatten)]
    pub solver: SolverArgs,
    #[command(flatten)]
    pub output: SweepOutput,
    #[command(flatten)]
    pub threads: crate::cli::Threads,
    /// No progress bar (one is drawn on a terminal, stage by stage: solving points, tracing
    /// branches, simulating), e.g. -q.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SimulatePolicy {
    Doubtful,
    All,
    Never,
}

/// Steady glides over a grid of (m0, r_p1), each solve continued from its neighbour.
#[derive(Debug, Args)]
pub struct SweepGlideArgs {
    /// Built-in vehicle name or path to a vehicle TOML file, e.g. grace or my-glider.toml
    /// (`glidefish vehicle list` shows the built-ins).
    #[arg(long, default_value = "miniature-glider")]
    pub vehicle: String,
    /// Net buoyancy mass m0: one value, a list or a range (FROM..TO:STEP, or FROM..TO:COUNT
    /// with both ends included), e.g. 30g, 10g,20g,35g, 10g..40g:5g or 10g..40g:7.
    #[arg(long, allow_hyphen_values = true)]
    pub m0: String,
    /// Movable-mass position r_p1: one value, a list or a range (FROM..TO:STEP or
    /// FROM..TO:COUNT), e.g. 0.5cm, 3mm,5mm,7mm or 0.3cm..0.7cm:0.1cm.
    #[arg(long, allow_hyphen_values = true)]
    pub rp1: String,
    #[command(flatten)]
    pub solver: SolverArgs,
    #[command(flatten)]
    pub output: SweepOutput,
    #[command(flatten)]
    pub threads: crate::cli::Threads,
    /// No progress bar (one is drawn on a terminal, stage by stage: solving points, tracing
    /// branches, simulating), e.g. -q.
    #[arg(long, short)]
    pub quiet: bool,
}

pub fn run(cmd: SweepCmd) -> CliResult {
    // a figure that cannot be written is refused before anything is computed or written
    if let Some(p) = match &cmd {
        SweepCmd::Spiral(a) => &a.output.plot,
        SweepCmd::Glide(a) => &a.output.plot,
    } {
        crate::render::check_figure_path(p)?;
    }
    let (kind, c) = match cmd {
        SweepCmd::Spiral(a) => ("spiral", run_spiral(a)?),
        SweepCmd::Glide(a) => ("glide", run_glide(a)?),
    };
    eprintln!("{kind} sweep: {} points, {} solved, {} failed", c.points, c.points - c.failures, c.failures);
    if let Some(g) = &c.grid {
        eprintln!(
            "  {} with coexisting spirals, {} without a stable spiral; {} simulated ({})",
            points(g.coexisting),
            points(g.no_stable),
            points(g.simulated),
            if g.classes.is_empty() { "none".to_string() } else { g.classes.iter().map(|(k, n)| format!("{n} {k}")).collect::<Vec<_>>().join(", ") }
        );
    }
    if c.failures > 0 {
        return Err(CliError::failed(format!("{} of {} points could not be solved; see the `error` column", c.failures, c.points)));
    }
    Ok(())
}

/// "1 point", "3 points".
fn points(n: usize) -> String {
    if n == 1 { "1 point".into() } else { format!("{n} points") }
}

/// How many points a sweep had and how many could not be solved (their rows say why).
#[derive(Debug, Clone)]
pub struct Counts {
    pub points: usize,
    pub failures: usize,
    /// For a spiral grid: coexistence and the simulated motion classes.
    pub grid: Option<GridCounts>,
}

/// What a spiral grid found beyond the spirals themselves.
#[derive(Debug, Clone, Default)]
pub struct GridCounts {
    pub coexisting: usize,
    pub no_stable: usize,
    pub simulated: usize,
    /// Simulated points per motion class name, in name order.
    pub classes: std::collections::BTreeMap<&'static str, usize>,
}

/// Run a spiral sweep and write its output; failed points are in the output, not an error.
pub fn run_spiral(mut a: SweepSpiralArgs) -> CliResult<Counts> {
    a.output.typed = Typed::of(&[("m0_kg", &a.m0, Dimension::MASS), ("r_p1_m", &a.rp1, Dimension::LENGTH), ("tail_deg", &a.tail, Dimension::ANGLE)]);
    let vehicle = resolve(&a.vehicle)?;
    let opts = a.solver.options()?;
    let axes = [
        ("m0_kg", values("--m0", &a.m0, Dimension::MASS)?),
        ("r_p1_m", values("--rp1", &a.rp1, Dimension::LENGTH)?),
        ("tail_deg", values("--tail", &a.tail, Dimension::ANGLE)?),
    ];
    let duration = super::args::quantity("--settle-time", &a.settle_time, Dimension::TIME)?;
    if !(duration > 0.0 && duration <= glidefish::continuation::grid::MAX_DURATION) {
        return Err(CliError::bad(format!("--settle-time {}: allowed more than 0 s and at most 1000000 s", a.settle_time)));
    }
    let simulate = match a.simulate {
        SimulatePolicy::Doubtful => Simulate::Doubtful,
        SimulatePolicy::All => Simulate::All,
        SimulatePolicy::Never => Simulate::Never,
    };
    let bar = SweepBar::new(a.quiet);
    let points = glidefish::continuation::grid::spiral_grid_with(&vehicle, &axes[0].1, &axes[1].1, &axes[2].1, &GridOptions { newton: opts, duration, simulate, ..GridOptions::default() }, &bar).map_err(sweep_err)?;
    drop(bar);
    let rows: Vec<SpiralRow> = points
        .iter()
        .map(|p| {
            let motion = (simulate != Simulate::Never).then(|| match &p.motion {
                Some(Ok(c)) => (super::simulate::class_text(c, duration), p.reached_by_simulation),
                Some(Err(e)) => (format!("simulation failed: {e}"), false),
                None => (String::new(), false),
            });
            (p.controls, &p.outcome, Some(Found { spirals: p.spirals, stable: p.stable_spirals, motion }))
        })
        .collect();
    let mut counts = write_spiral_rows(&vehicle.name, &axes, &rows, &a.output)?;
    let mut g = GridCounts::default();
    for p in &points {
        g.coexisting += usize::from(p.spirals > 1);
        g.no_stable += usize::from(p.stable_spirals == 0);
        if let Some(m) = &p.motion {
            g.simulated += 1;
            *g.classes.entry(m.as_ref().map_or("failed simulations", |c| c.name())).or_default() += 1;
        }
    }
    counts.grid = Some(g);
    Ok(counts)
}

/// What a grid completed by arclength continuation and simulation adds to a row: the
/// numbers of spirals and stable spirals found, and (when simulated) the motion class in
/// words with whether the reported spiral is the one the simulation reached.
#[derive(Debug, Clone)]
struct Found {
    spirals: usize,
    stable: usize,
    motion: Option<(String, bool)>,
}

/// A spiral sweep point for output: controls, record or error, and the grid's additions.
type SpiralRow<'a> = (glidefish::dynamics::Controls, &'a Result<glidefish::equilibrium::record::SpiralRecord, glidefish::equilibrium::EquilibriumError>, Option<Found>);

/// Write a spiral sweep's points as `--format`, `--out` and `--plot` say (also the sweep
/// figures of `reproduce figures`); failed points are in the output, not an error.
pub fn write_spiral(vehicle: &str, axes: &[(&str, Vec<f64>)], points: &[sweep::SweepPoint<glidefish::equilibrium::record::SpiralRecord>], output: &SweepOutput) -> CliResult<Counts> {
    let rows: Vec<SpiralRow> = points.iter().map(|p| (p.controls, &p.outcome, None)).collect();
    write_spiral_rows(vehicle, axes, &rows, output)
}

fn write_spiral_rows(vehicle: &str, axes: &[(&str, Vec<f64>)], points: &[SpiralRow], output: &SweepOutput) -> CliResult<Counts> {
    let recs: Vec<Row> = points
        .par_iter()
        .map(|(u, outcome, found)| {
            let mut row = match outcome {
                Ok(r) => Record::of(r),
                Err(e) => {
                    let why = match found.as_ref().and_then(|f| f.motion.as_ref()).filter(|m| !m.0.is_empty()) {
                        Some((m, _)) => format!("no steady spiral found; the simulation from the dissertation's initial state: {m} ({e})"),
                        None => e.to_string(),
                    };
                    let key = glidefish::units::decimal::snap;
                    return Err((vec![key(u.m0), key(u.r_p1), key(u.tail.to_degrees())], why, found.clone()));
                }
            };
            if let Some(f) = found {
                add_found(&mut row, f);
            }
            Ok(solved_row(row))
        })
        .collect();
    let (template, failures) = template_and_failures(&recs);
    finish(vehicle, "spiral", axes, recs, template, failures, output, "R_m")
}

/// Run a glide sweep and write its output; failed points are in the output, not an error.
pub fn run_glide(mut a: SweepGlideArgs) -> CliResult<Counts> {
    a.output.typed = Typed::of(&[("m0_kg", &a.m0, Dimension::MASS), ("r_p1_m", &a.rp1, Dimension::LENGTH)]);
    let vehicle = resolve(&a.vehicle)?;
    let opts = a.solver.options()?;
    let axes = [("m0_kg", values("--m0", &a.m0, Dimension::MASS)?), ("r_p1_m", values("--rp1", &a.rp1, Dimension::LENGTH)?)];
    let bar = SweepBar::new(a.quiet);
    let points = sweep::glide_grid_with(&vehicle, &axes[0].1, &axes[1].1, &opts, &bar).map_err(sweep_err)?;
    drop(bar);
    let recs: Vec<Row> = points
        .par_iter()
        .map(|p| match &p.outcome {
            Ok(r) => Ok(solved_row(Record::of(r))),
            Err(e) => Err((vec![glidefish::units::decimal::snap(p.controls.m0), glidefish::units::decimal::snap(p.controls.r_p1)], e.to_string(), None)),
        })
        .collect();
    let (template, failures) = template_and_failures(&recs);
    finish(&vehicle.name, "glide", &axes, recs, template, failures, &a.output, "V_m_s")
}

/// A sweep that cannot start is bad input (a value outside the actuator range, too many points).
fn sweep_err(e: sweep::SweepError) -> CliError {
    CliError::bad(e.to_string())
}

/// A solved point's row: its record and an empty `error` column.
fn solved_row(mut rec: Record) -> Record {
    rec.text("error", "error", "");
    rec
}

type Row = Result<Record, (Vec<f64>, String, Option<Found>)>;

/// The grid's columns: spirals, stable_spirals and (when simulated) motion, reached_by_simulation.
fn add_found(row: &mut Record, f: &Found) {
    row.int("spirals", "steady spirals found at these controls", f.spirals as u64);
    row.int("stable_spirals", "stable ones among them", f.stable as u64);
    if let Some((m, reached)) = &f.motion {
        row.text("motion", "long-time motion of the simulation from the dissertation's initial state", m.clone());
        row.fields.push(("reached_by_simulation".into(), "the spiral is the one that simulation reached".into(), Value::Bool(*reached)));
    }
}

/// The first solved point's record (the shape of a failed point's row) and the number of
/// failed points.
fn template_and_failures(rows: &[Row]) -> (Option<Record>, usize) {
    (rows.iter().find_map(|r| r.as_ref().ok().cloned()), rows.iter().filter(|r| r.is_err()).count())
}

/// A failed point as a record of the same shape as the successful ones: inputs filled in,
/// outputs missing (empty CSV cells, JSON null), the reason in `error`.
fn failed_record(vehicle: &str, template: &Option<Record>, keys: &[&str], inputs: &[f64], why: &str) -> Record {
    let mut r = Record::new();
    match template {
        Some(t) => {
            for (k, l, v) in &t.fields {
                let nv = if let Some(i) = keys.iter().position(|kk| kk == k) {
                    Value::Num(inputs[i])
                } else {
                    match (k.as_str(), v) {
                        ("vehicle", _) => Value::Text(vehicle.into()),
                        ("error", _) => Value::Text(why.into()),
                        (_, Value::Text(_)) => Value::Text(String::new()),
                        (_, Value::Eigen(_)) => Value::Eigen(vec![]),
                        // a point with no solution has no value here: an empty CSV cell,
                        // JSON null, "none" in a table (never NaN)
                        _ => Value::Missing,
                    }
                };
                r.fields.push((k.clone(), l.clone(), nv));
            }
        }
        None => {
            r.text("vehicle", "vehicle", vehicle);
            for (k, v) in keys.iter().zip(inputs) {
                r.num(k, k, *v);
            }
            r.text("error", "error", why);
        }
    }
    r
}

fn value_of(r: &Record, key: &str) -> Option<f64> {
    r.fields.iter().find(|f| f.0 == key).and_then(|f| match f.2 {
        Value::Num(x) => Some(x),
        Value::Int(x) => Some(x as f64),
        _ => None,
    })
}

#[allow(clippy::too_many_arguments)]
fn finish(vehicle: &str, kind: &str, axes: &[(&str, Vec<f64>)], rows: Vec<Row>, template: Option<Record>, failures: usize, o: &SweepOutput, default_y: &str) -> CliResult<Counts> {
    let keys: Vec<&str> = axes.iter().map(|a| a.0).collect();
    let mut recs: Vec<Record> = rows
        .into_par_iter()
        .map(|r| match r {
            Ok(rec) => rec,
            Err((inputs, why, found)) => {
                let mut r = failed_record(vehicle, &template, &keys, &inputs, &why);
                // the grid's columns of a failed point are known, not absent
                if let Some(f) = found {
                    let mut extra = Record::new();
                    add_found(&mut extra, &f);
                    for (k, l, v) in extra.fields {
                        match r.fields.iter_mut().find(|x| x.0 == k) {
                            Some(x) => x.2 = v,
                            None => r.fields.push((k, l, v)),
                        }
                    }
                }
                r
            }
        })
        .collect();
    // rows come in the Cartesian order of the inputs (the first input outermost), whatever
    // order the continuation solved them in; `index` is the row's place in it
    for (k, r) in recs.iter_mut().enumerate() {
        r.fields.insert(0, ("index".into(), "point index (Cartesian order, the first input outermost)".into(), Value::Int(k as u64)));
    }
    let text = match o.format {
        Format::Csv => {
            let rows: Vec<String> = recs.par_iter().map(csv_row).collect();
            csv_header(&recs[0]) + "\n" + &rows.join("\n") + "\n"
        }
        Format::Json => json::to_string(&recs, Layout::Records) + "\n",
        Format::Table => table(&recs, kind, &o.typed),
    };
    match &o.out {
        Some(p) => crate::render::write_atomic(p, text.as_bytes())?,
        None => crate::render::output::write_stdout(text.as_bytes())?,
    }
    if let Some(p) = &o.plot {
        let x = o.x.clone().unwrap_or_else(|| axes.iter().max_by_key(|a| a.1.len()).unwrap().0.to_string());
        let xi = keys.iter().position(|k| *k == x).ok_or_else(|| {
            CliError::bad(format!("--x {x}: not a swept input; choose one of {}", keys.join(", ")))
        })?;
        let ys: Vec<String> = o.y.as_deref().unwrap_or(default_y).split(',').map(|y| y.trim().to_string()).collect();
        let mut panels = Vec::new();
        for y in &ys {
            if recs.iter().all(|r| value_of(r, y).is_none()) {
                return Err(CliError::bad(format!(
                    "--y {y}: not an output of this sweep; numeric keys: {}",
                    template.as_ref().map(|t| t.fields.iter().filter(|f| matches!(f.2, Value::Num(_))).map(|f| f.0.as_str()).collect::<Vec<_>>().join(", ")).unwrap_or_default()
                )));
            }
            panels.push(Panel { y_label: crate::render::axis_label(y), series: series_against(&recs, &keys, xi, y, &o.typed) });
        }
        // the horizontal axis in the unit its input was typed in: m₀ (g) for --m0 10g..40g:10g
        let x_name = crate::render::split_unit(&x).0;
        let x_label = match o.typed.show(&x, 1.0) {
            Some((_, unit)) => format!("{} ({unit})", crate::render::symbol(&x_name)),
            None => crate::render::axis_label(&x),
        };
        let names: Vec<String> = ys.iter().map(|y| crate::render::symbol(&crate::render::split_unit(y).0)).collect();
        let title = format!("{vehicle}: steady {kind}s, {} against {}", names.join(", "), crate::render::symbol(&x_name));
        stacked(p, &title, &x_label, Look::Sweep, &panels).map_err(|e| CliError::failed(format!("plot {}: {e}", p.display())))?;
    }
    Ok(Counts { points: recs.len(), failures, grid: None })
}

/// The points (x = input `keys[xi]`, y = output `y`) as one series per combination of the
/// other inputs, sorted by x.
fn series_against(recs: &[Record], keys: &[&str], xi: usize, y: &str, typed: &Typed) -> Vec<Series> {
    let mut series: Vec<Series> = Vec::new();
    for r in recs {
        let label: Vec<String> = keys
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != xi)
            .map(|(_, k)| {
                let (name, unit) = crate::render::split_unit(k);
                let x = value_of(r, k).unwrap_or(f64::NAN);
                // in the unit the input was typed in: "m0 = 10 g"
                let (x, unit) = typed.show(k, x).map_or((x, unit), |(y, u)| (y, u.to_string()));
                format!("{} = {} {unit}", crate::render::symbol(&name), super::steady::round(x)).trim_end().to_string()
            })
            .collect();
        let label = label.join(", ");
        // x in the unit its input was typed in (as the axis says)
        let x = value_of(r, keys[xi]).unwrap_or(f64::NAN);
        let x = typed.show(keys[xi], x).map_or(x, |(v, _)| v);
        let pt = (x, value_of(r, y).unwrap_or(f64::NAN));
        match series.iter_mut().find(|s| s.label == label) {
            Some(s) => s.points.push(pt),
            None => series.push(Series { label, points: vec![pt] }),
        }
    }
    for s in &mut series {
        s.points.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
    }
    series
}

fn table(recs: &[Record], kind: &str, typed: &Typed) -> String {
    let cols: &[&str] = if kind == "spiral" {
        &["m0_kg", "r_p1_m", "tail_deg", "theta_deg", "phi_deg", "w3_rad_s", "V_m_s", "alpha_deg", "beta_deg", "V_vertical_m_s", "R_m", "curvature_per_m", "torsion_per_m", "stable", "spirals", "stable_spirals"]
    } else {
        &["m0_kg", "r_p1_m", "V_m_s", "alpha_deg", "theta_deg", "glide_angle_deg", "V_h_m_s", "V_v_m_s", "stable"]
    };
    let mut s = String::new();
    for c in cols {
        // an input in the unit it was typed in: m0_g for --m0 10g..40g:5g
        let head = match typed.show(c, 1.0) {
            Some((_, unit)) => format!("{}_{}", crate::render::split_unit(c).0, unit.replace('/', "_")),
            None => c.to_string(),
        };
        s += &format!("{head:>16}");
    }
    s += if kind == "spiral" { "  error / simulated motion\n" } else { "  error\n" };
    for r in recs {
        for c in cols {
            let cell = match r.fields.iter().find(|f| f.0 == *c).map(|f| &f.2) {
                Some(Value::Num(x)) => format!("{:.6}", typed.show(c, *x).map_or(*x, |(y, _)| y)),
                Some(Value::Bool(b)) => if *b { "yes" } else { "no" }.into(),
                Some(Value::Int(n)) => n.to_string(),
                _ => String::new(),
            };
            s += &format!("{cell:>16}");
        }
        if let Some((_, _, Value::Text(e))) = r.fields.iter().find(|f| f.0 == "error") {
            s += &format!("  {e}");
        }
        if let Some((_, _, Value::Text(m))) = r.fields.iter().find(|f| f.0 == "motion") {
            if !m.is_empty() {
                s += &format!("  simulated: {m}");
            }
        }
        s.push('\n');
    }
    s
}
