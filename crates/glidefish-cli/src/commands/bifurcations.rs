//! `glidefish bifurcations spiral`: the two-parameter picture of steady spirals — the region
//! map (no spiral, one stable spiral, coexisting spirals, only unstable spirals) over a grid
//! of two controls, with the fold and Hopf curves that bound its regions.

use std::path::PathBuf;

use clap::{Args, Subcommand};
use glidefish::continuation::two_parameter::{self as tp, CellRow, CurveEnd, CurveKind, CurveRow, Plane, RegionClass, RegionMap, RegionRequest};
use glidefish::continuation::ContinuationOptions;
use glidefish::dynamics::Controls;
use glidefish::units::{parse_quantity, Dimension};
use glidefish::vehicle::Control;

use super::args::quantity;
use super::steady::SolverArgs;
use super::vehicle::resolve;
use crate::error::{CliError, CliResult};
use crate::render::heatmap::{self, MapOptions, Overlay, OverlayCurve};
use crate::render::json::{self, Layout};
use crate::render::record::{csv_header, csv_row, Record};

#[derive(Debug, Subcommand)]
pub enum BifurcationsCmd {
    /// Steady spirals over two controls: the region map and its fold and Hopf curves.
    Spiral(BifurcationsSpiralArgs),
}

/// The two-parameter picture of steady spirals.
///
/// At each grid value of the --x control the branch of spirals in the --y control is traced
/// by arclength continuation; its crossings of each grid value of --y are the spirals that
/// coexist there, each with its stability. The folds and Hopf points of those branches are
/// continued in both controls as fold curves (the number of spirals changes across them)
/// and Hopf curves (a spiral loses stability across them), with their cusps and
/// Bogdanov–Takens points. The third control is fixed by its own flag.
///
/// Example: `glidefish bifurcations spiral --x m0=5g..40g --y tail=5deg..60deg --rp1 0.3cm
/// --out regions.csv --curves curves.csv --plot regions.svg`.
#[derive(Debug, Args)]
pub struct BifurcationsSpiralArgs {
    #[command(flatten)]
    pub threads: crate::cli::Threads,
    /// Built-in vehicle name or path to a vehicle TOML file.
    #[arg(long, default_value = "miniature-glider")]
    pub vehicle: String,
    /// Horizontal axis: a control and its interval, `m0=5g..40g`, `rp1=0.1cm..0.9cm` or
    /// `tail=5deg..60deg`.
    #[arg(long, allow_hyphen_values = true)]
    pub x: String,
    /// Vertical axis (the control the branches are traced in), as --x, e.g. tail=5deg..60deg.
    #[arg(long, allow_hyphen_values = true)]
    pub y: String,
    /// The fixed movable mass, when m0 is not an axis (e.g. 15g).
    #[arg(long, allow_hyphen_values = true)]
    pub m0: Option<String>,
    /// The fixed movable-mass position, when r_p1 is not an axis (e.g. 0.3cm).
    #[arg(long, allow_hyphen_values = true)]
    pub rp1: Option<String>,
    /// The fixed tail angle, when the tail is not an axis (e.g. 30deg).
    #[arg(long, allow_hyphen_values = true)]
    pub tail: Option<String>,
    /// Grid points along x and y, both ends included: `NXxNY`, each 2 to 2000.
    #[arg(long, default_value = "120x110")]
    pub grid: String,
    /// The grid cells (one row per cell: controls, spirals, stable spirals, class) to this
    /// file; `-` or absent: standard output.
    #[arg(long, value_parser = crate::render::paths::file_arg)]
    pub out: Option<PathBuf>,
    /// The fold and Hopf curves (one row per curve point, then one per cusp /
    /// Bogdanov–Takens / zero-Hopf point) to this file, e.g. curves.csv.
    #[arg(long, value_parser = crate::render::paths::file_arg)]
    pub curves: Option<PathBuf>,
    /// Format of --out and --curves.
    #[arg(long, value_enum, default_value = "csv")]
    pub format: FileFormat,
    /// The region map with the curves on top (.svg, .png or .pdf), e.g. regions.svg.
    #[arg(long, value_parser = crate::render::paths::figure_arg)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub figure: crate::cli::FigureArgs,
    #[command(flatten)]
    pub solver: SolverArgs,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FileFormat {
    Csv,
    Json,
}

/// The most grid points along one axis.
const MAX_GRID: usize = 2000;

/// `NAME=FROM..TO` as the control and its interval (SI).
fn axis(flag: &str, text: &str) -> CliResult<(Control, f64, f64)> {
    let allowed = "m0, rp1 (or r_p1) or tail";
    let (name, range) = text.split_once('=').ok_or_else(|| CliError::bad(format!("{flag} {text}: expected NAME=FROM..TO with NAME {allowed}, e.g. m0=5g..40g")))?;
    let control = match name.trim() {
        "m0" => Control::M0,
        "rp1" | "r_p1" => Control::RP1,
        "tail" => Control::Tail,
        other => return Err(CliError::bad(format!("{flag}: unknown control \"{other}\"; allowed: {allowed}"))),
    };
    let dim = match control {
        Control::M0 => Dimension::MASS,
        Control::RP1 => Dimension::LENGTH,
        Control::Tail => Dimension::ANGLE,
    };
    let (a, b) = range.split_once("..").ok_or_else(|| CliError::bad(format!("{flag} {text}: expected an interval FROM..TO with units, e.g. {}=5g..40g", name.trim())))?;
    let lo = parse_quantity(a, dim).map_err(|e| CliError::bad(format!("{flag} (from): {e}")))?;
    let hi = parse_quantity(b, dim).map_err(|e| CliError::bad(format!("{flag} (to): {e}")))?;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(CliError::bad(format!("{flag} {text}: the interval must run from a lower to a higher value")));
    }
    Ok((control, lo, hi))
}

fn grid(text: &str) -> CliResult<(usize, usize)> {
    let bad = || CliError::bad(format!("--grid {text}: expected NXxNY with each count 2 to {MAX_GRID}, e.g. 120x110"));
    let (a, b) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let (nx, ny) = (a.trim().parse::<usize>().map_err(|_| bad())?, b.trim().parse::<usize>().map_err(|_| bad())?);
    if !(2..=MAX_GRID).contains(&nx) || !(2..=MAX_GRID).contains(&ny) {
        return Err(bad());
    }
    Ok((nx, ny))
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| if i + 1 == n { hi } else { lo + (hi - lo) * i as f64 / (n - 1) as f64 }).collect()
}

/// The name of a control's column in display units (`m0_g`, `r_p1_cm`, `tail_deg`).
fn column(c: Control) -> String {
    format!("{}_{}", c.name(), c.display_unit().0)
}

fn show(c: Control, v: f64) -> String {
    let (unit, f) = c.display_unit();
    format!("{} {unit}", super::steady::round(v * f))
}

pub fn run(cmd: BifurcationsCmd) -> CliResult {
    match cmd {
        BifurcationsCmd::Spiral(a) => run_spiral(a),
    }
}

fn run_spiral(a: BifurcationsSpiralArgs) -> CliResult {
    let (cx, x0, x1) = axis("--x", &a.x)?;
    let (cy, y0, y1) = axis("--y", &a.y)?;
    if cx == cy {
        return Err(CliError::bad(format!("--x and --y: both are {}; the axes must be two different controls", cx.name())));
    }
    let third = [Control::M0, Control::RP1, Control::Tail].into_iter().find(|c| *c != cx && *c != cy).expect("three controls");
    let fixed_flags = [(Control::M0, "--m0", &a.m0, Dimension::MASS), (Control::RP1, "--rp1", &a.rp1, Dimension::LENGTH), (Control::Tail, "--tail", &a.tail, Dimension::ANGLE)];
    let mut fixed = Controls::new(0.0, 0.0, 0.0);
    for (c, flag, value, dim) in fixed_flags {
        match (c == third, value) {
            (true, Some(v)) => {
                let q = quantity(flag, v, dim)?;
                match c {
                    Control::M0 => fixed.m0 = q,
                    Control::RP1 => fixed.r_p1 = q,
                    Control::Tail => fixed.tail = q,
                }
            }
            (true, None) => return Err(CliError::bad(format!("{flag} is needed: {} is neither --x nor --y, so its fixed value must be given", c.name()))),
            (false, Some(_)) => return Err(CliError::bad(format!("{flag}: {} is already an axis (--x or --y); give its interval there only", c.name()))),
            (false, None) => {}
        }
    }
    let (nx, ny) = grid(&a.grid)?;
    if let Some(p) = &a.plot {
        crate::render::check_figure_path(p)?;
    }
    let vehicle = resolve(&a.vehicle)?;
    let newton = a.solver.options()?;
    let model = glidefish::dynamics::Model::new(&vehicle);
    let req = RegionRequest { fixed, plane: Plane { first: cx, second: cy }, first: linspace(x0, x1, nx), second: linspace(y0, y1, ny) };
    let map = tp::region_map(&model, &req, &ContinuationOptions::default(), &newton).map_err(|e| if e.is_input_error() { CliError::bad(e.to_string()) } else { CliError::failed(e.to_string()) })?;

    let cells = CellRow::rows(&map);
    let text = match a.format {
        FileFormat::Csv => csv(cells.iter().map(Record::of)),
        FileFormat::Json => json::to_string(&cells, Layout::Records) + "\n",
    };
    match &a.out {
        Some(p) if !crate::render::output::is_stdout(p) => crate::render::write_atomic(p, text.as_bytes())?,
        _ => crate::render::output::write_stdout(text.as_bytes())?,
    }
    if let Some(p) = &a.curves {
        let rows = CurveRow::rows(&map.curves, &map.fixed);
        let text = match a.format {
            FileFormat::Csv => csv(rows.iter().map(Record::of)),
            FileFormat::Json => json::to_string(&rows, Layout::Records) + "\n",
        };
        crate::render::write_atomic(p, text.as_bytes())?;
    }
    if let Some(p) = &a.plot {
        plot(&map, &vehicle.name, third, p).map_err(|e| CliError::failed(format!("plot {}: {e}", p.display())))?;
    }
    eprint!("{}", summary(&map, &vehicle.name, third));
    let failed_columns = map.columns.iter().filter(|c| c.branch.is_err()).count();
    if failed_columns > 0 || !map.curve_failures.is_empty() {
        return Err(CliError::failed(format!("{failed_columns} of {nx} branches and {} curves could not be traced (the summary says where)", map.curve_failures.len())));
    }
    Ok(())
}

fn csv(mut rows: impl Iterator<Item = Record>) -> String {
    let Some(first) = rows.next() else { return String::new() };
    let mut s = csv_header(&first) + "\n" + &csv_row(&first) + "\n";
    for r in rows {
        s += &csv_row(&r);
        s.push('\n');
    }
    s
}

fn describe_end(plane: Plane, e: &CurveEnd) -> String {
    match e {
        CurveEnd::FirstBound { value } => format!("{} = {}", plane.first.name(), show(plane.first, *value)),
        CurveEnd::SecondBound { value } => format!("{} = {}", plane.second.name(), show(plane.second, *value)),
        CurveEnd::BogdanovTakens { first, second } => format!("Bogdanov–Takens point at {} = {}, {} = {}", plane.first.name(), show(plane.first, *first), plane.second.name(), show(plane.second, *second)),
        other => other.to_string(),
    }
}

/// What the map found, for people (standard error).
fn summary(map: &RegionMap, vehicle: &str, third: Control) -> String {
    let p = map.plane;
    let fixed = p.controls(&map.fixed, 0.0, 0.0);
    let third_value = match third {
        Control::M0 => fixed.m0,
        Control::RP1 => fixed.r_p1,
        Control::Tail => fixed.tail,
    };
    let (nx, ny) = (map.first.len(), map.second.len());
    let mut s = format!(
        "{vehicle}: steady spirals over {} {}..{} × {} {}..{} at {} = {} ({nx} × {ny} grid)\n",
        p.first.name(),
        show(p.first, map.first[0]),
        show(p.first, map.first[nx - 1]),
        p.second.name(),
        show(p.second, map.second[0]),
        show(p.second, map.second[ny - 1]),
        third.name(),
        show(third, third_value)
    );
    let counts: Vec<String> = RegionClass::ALL.iter().map(|c| (c, map.cells.iter().filter(|x| x.class == *c).count())).filter(|(_, n)| *n > 0).map(|(c, n)| format!("{} {n}", c.describe())).collect();
    s += &format!("cells: {}\n", counts.join(", "));
    let most = map.cells.iter().map(|c| c.spirals).max().unwrap_or(0);
    if most > 1 {
        let co: Vec<f64> = map.cells.iter().filter(|c| c.spirals > 1).map(|c| c.first).collect();
        let (lo, hi) = (co.iter().copied().fold(f64::INFINITY, f64::min), co.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        s += &format!("up to {most} coexisting spirals, at grid values of {} from {} to {}\n", p.first.name(), show(p.first, lo), show(p.first, hi));
    }
    for (k, c) in map.curves.iter().enumerate() {
        let name = match c.kind {
            CurveKind::Fold => "fold curve",
            CurveKind::Hopf => "Hopf curve",
        };
        let (a0, a1) = c.points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| (a.min(q.first), b.max(q.first)));
        let (b0, b1) = c.points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| (a.min(q.second), b.max(q.second)));
        s += &format!(
            "{name} {k} ({}): {} points over {} {}..{}, {} {}..{}; ends: {} / {}\n",
            c.kind.label(),
            c.points.len(),
            p.first.name(),
            show(p.first, a0),
            show(p.first, a1),
            p.second.name(),
            show(p.second, b0),
            show(p.second, b1),
            describe_end(p, &c.start_end),
            describe_end(p, &c.end)
        );
        for q in &c.codim2 {
            s += &format!("  {} ({}) at {} = {}, {} = {}\n", q.kind.describe(), q.kind.label(), p.first.name(), show(p.first, q.first), p.second.name(), show(p.second, q.second));
        }
    }
    if map.curves.is_empty() {
        s += "no folds or Hopf points on the branches: no curves\n";
    }
    for c in map.columns.iter().filter(|c| c.branch.is_err()) {
        if let Err(e) = &c.branch {
            s += &format!("branch at {} = {} not traced: {e}\n", p.first.name(), show(p.first, c.first));
        }
    }
    for f in &map.curve_failures {
        s += &format!("{:?} curve from {} = {}, {} = {} not traced: {}\n", f.seed.kind, p.first.name(), show(p.first, f.seed.first), p.second.name(), show(p.second, f.seed.second), f.error);
    }
    let unexplained = map.unexplained_changes().len();
    if unexplained > 0 {
        s += &format!("{unexplained} neighbouring cells differ with no curve between them (a branch leaving the model's region, or a curve not seeded)\n");
    }
    s
}

fn plot(map: &RegionMap, vehicle: &str, third: Control, out: &std::path::Path) -> Result<(), String> {
    let p = map.plane;
    let (fx, fy) = (p.first.display_unit().1, p.second.display_unit().1);
    // the heat map's axes in grid order (last fastest): y (second) then x (first)
    let axes = vec![(column(p.second), map.second.iter().map(|v| v * fy).collect::<Vec<f64>>()), (column(p.first), map.first.iter().map(|v| v * fx).collect::<Vec<f64>>())];
    let options = MapOptions { at: None, marker: None, categories: ["no spiral", "one, stable", "coexisting", "only unstable", "not traced"].map(String::from).to_vec() };
    let mut hm = heatmap::grid(&axes, 1, &options)?;
    for (i, c) in map.cells.iter().enumerate() {
        hm.put(i as u64, &[c.class.code() as f64]);
    }
    let mut overlay = Overlay::default();
    for c in &map.curves {
        let (label, legend, dashed) = match c.kind {
            CurveKind::Fold => ("LP", "fold (LP)", false),
            CurveKind::Hopf => ("H", "Hopf (H)", true),
        };
        overlay.curves.push(OverlayCurve { vertices: c.points.iter().map(|q| (q.first * fx, q.second * fy)).collect(), dashed, label: label.into(), legend: legend.into() });
        for q in &c.codim2 {
            overlay.marks.push(((q.first * fx, q.second * fy), q.kind.label().to_string()));
        }
    }
    let fixed = p.controls(&map.fixed, 0.0, 0.0);
    let third_value = match third {
        Control::M0 => fixed.m0,
        Control::RP1 => fixed.r_p1,
        Control::Tail => fixed.tail,
    };
    let title = format!("{vehicle}: steady spirals at {} = {}", third.name(), show(third, third_value));
    heatmap::draw_map_with_overlay(&hm, out, &axes, "regions: fold curves solid, Hopf curves dashed", "region", &title, &options, &overlay)
}
