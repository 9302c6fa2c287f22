//! `glidefish continue spiral|glide`: a branch of steady motions traced in one parameter by
//! pseudo-arclength continuation (the library's [`glidefish::continuation`]), with its
//! stability and special points, as a table, CSV or JSON, and as a bifurcation diagram.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use glidefish::continuation::{self, Branch, BranchMotion, BranchRecord, BranchRequest, ContinuationError, ContinuationOptions, Direction, Parameter, SpecialKind};
use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::NewtonOptions;
use glidefish::identify::parameter::Parameter as Coefficient;
use glidefish::units::{format_number, parse_quantity, Dimension};
use glidefish::vehicle::Control;
use glidefish::Vehicle;

use super::args::quantity;
use super::steady::{check_range, report_json_error};
use super::vehicle::resolve;
use crate::error::{CliError, CliResult};
use crate::render::bifurcation::{self, Diagram, Kind, Point, Segment, Special};
use crate::render::json::{self, Layout};
use crate::render::record::{csv_row, Format, Record, Value};

#[derive(Debug, Subcommand)]
pub enum ContinueCmd {
    /// Continue steady spirals (5.7)–(5.8) in one parameter: the tail angle, m0, r_p1 or a
    /// vehicle coefficient.
    ///
    /// Exit status: 0 when the branch was traced to the end of the interval (or closed on
    /// itself); 1 when it stopped early (the points traced so far are still written) or no
    /// spiral could be solved at its start; 2 for bad input. See docs/continuation.md.
    Spiral(ContinueArgs),
    /// Continue steady glides (4.7)–(4.9) in one parameter: m0, r_p1 or a vehicle
    /// coefficient (the glide is sagittal: no tail angle).
    ///
    /// Exit status: 0 when the branch was traced to the end of the interval; 1 when it
    /// stopped early (the points traced so far are still written) or no glide could be
    /// solved at its start; 2 for bad input. See docs/continuation.md.
    Glide(ContinueArgs),
}

/// Trace a branch of steady motions through folds, with the stability of every point and
/// its special points (LP fold, H Hopf point, BP branch point, ZC real eigenvalue crossing).
///
/// Exit status: 0 when the branch was traced to the end of the interval (or closed on
/// itself), 1 when it stopped early (the rows traced so far are still written, the message
/// says where and why), 2 for bad input.
#[derive(Debug, Args)]
pub struct ContinueArgs {
    /// What to vary and over which interval: NAME=FROM..TO with units, e.g. tail=5deg..60deg,
    /// m0=5g..40g, rp1=0.1cm..0.9cm, or a vehicle coefficient (the names of `identify`, e.g.
    /// CL_alpha=19.58/rad..12/rad, mw_rw3=6e-3kg*m..3e-3kg*m). The branch starts at FROM.
    #[arg(long, allow_hyphen_values = true)]
    pub vary: String,
    /// Built-in vehicle name or vehicle file.
    #[arg(long, default_value = "miniature-glider")]
    pub vehicle: String,
    /// Excess mass while it is not varied [default: 25g; with 0.3cm and 45deg Table 5.2's
    /// first spiral].
    #[arg(long, allow_hyphen_values = true)]
    pub m0: Option<String>,
    /// Movable-mass position while it is not varied [default: 0.3cm].
    #[arg(long, allow_hyphen_values = true)]
    pub rp1: Option<String>,
    /// Tail angle of a spiral while it is not varied [default: 45deg].
    #[arg(long, allow_hyphen_values = true)]
    pub tail: Option<String>,
    /// Output format on standard output, or of --out when its extension does not say
    /// (.csv, .json).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Write the branch to this file instead of standard output (.csv or .json; `-`:
    /// standard output).
    #[arg(long, value_parser = crate::render::paths::file_arg)]
    pub out: Option<PathBuf>,
    /// Draw the bifurcation diagram (.svg, .png or .pdf): the --y quantities against the
    /// parameter, stable parts solid, unstable dashed, special points marked, e.g. branch.svg.
    #[arg(long, value_parser = crate::render::paths::figure_arg)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub figure: crate::cli::FigureArgs,
    /// The quantities of the diagram, comma-separated, one panel each: theta, phi, w3, V,
    /// alpha, beta (a glide: theta, V, alpha) [default: theta,phi,V; a glide: theta,V].
    #[arg(long)]
    pub y: Option<String>,
    /// Most points of the branch (2 to 1000000).
    #[arg(long, default_value_t = 20_000)]
    pub max_points: usize,
    /// Start of a spiral branch: a guess of the spiral at FROM, polished by Newton, instead
    /// of the default starts (e.g. the state a simulation settled on):
    /// "theta=-62deg,phi=-48deg,w3=0.6rad/s,V=0.22m/s,alpha=-3deg,beta=7deg".
    #[arg(long, allow_hyphen_values = true)]
    pub guess: Option<String>,
    /// Largest arclength step, in the scaled variables (the unknowns in SI, the parameter
    /// as a fraction of the interval), from 1e-6 to 1 [default: 0.05].
    #[arg(long, allow_hyphen_values = true)]
    pub step: Option<String>,
}

/// Which motion is continued.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    Spiral,
    Glide,
}

impl Motion {
    fn name(self) -> &'static str {
        match self {
            Motion::Spiral => "spiral",
            Motion::Glide => "glide",
        }
    }
    /// The plottable quantities: (name, column key, label, factor from SI).
    fn quantities(self) -> &'static [Quantity] {
        match self {
            Motion::Spiral => &SPIRAL_QUANTITIES,
            Motion::Glide => &GLIDE_QUANTITIES,
        }
    }
    fn default_y(self) -> &'static str {
        match self {
            Motion::Spiral => "theta,phi,V",
            Motion::Glide => "theta,V",
        }
    }
}

/// A quantity of a branch point: its `--y` name, its index in the family's unknowns, its
/// column key and the factor from SI to the column's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantity {
    pub name: &'static str,
    pub index: usize,
    pub key: &'static str,
    pub factor: f64,
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// The spiral's unknowns x = (θ, φ, ω3, V, α, β).
const SPIRAL_QUANTITIES: [Quantity; 6] = [
    Quantity { name: "theta", index: 0, key: "theta_deg", factor: DEG },
    Quantity { name: "phi", index: 1, key: "phi_deg", factor: DEG },
    Quantity { name: "w3", index: 2, key: "w3_rad_s", factor: 1.0 },
    Quantity { name: "V", index: 3, key: "V_m_s", factor: 1.0 },
    Quantity { name: "alpha", index: 4, key: "alpha_deg", factor: DEG },
    Quantity { name: "beta", index: 5, key: "beta_deg", factor: DEG },
];

/// The glide's unknowns x = (θ, V, α).
const GLIDE_QUANTITIES: [Quantity; 3] = [
    Quantity { name: "theta", index: 0, key: "theta_deg", factor: DEG },
    Quantity { name: "V", index: 1, key: "V_m_s", factor: 1.0 },
    Quantity { name: "alpha", index: 2, key: "alpha_deg", factor: DEG },
];

/// What `--vary` names.
#[derive(Debug, Clone, PartialEq)]
pub enum Varied {
    Control(Control),
    Coefficient(Coefficient),
}

impl Varied {
    /// The column name's stem and the unit shown, with the factor from SI to it.
    pub fn display(&self) -> (String, &'static str, f64) {
        match self {
            Varied::Control(c) => {
                let (unit, f) = c.display_unit();
                (c.name().to_string(), unit, f)
            }
            Varied::Coefficient(p) => (p.name.clone(), p.unit(), 1.0),
        }
    }
}

/// A parsed `--vary NAME=FROM..TO`: what, and the interval's ends (SI), the branch starting
/// at `from`.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    pub what: Varied,
    pub from: f64,
    pub to: f64,
}

/// The control names `--vary` accepts, with their aliases.
const CONTROL_NAMES: [(&str, Control); 6] =
    [("tail", Control::Tail), ("delta", Control::Tail), ("m0", Control::M0), ("rp1", Control::RP1), ("r_p1", Control::RP1), ("rp_1", Control::RP1)];

fn control_dimension(c: Control) -> Dimension {
    match c {
        Control::M0 => Dimension::MASS,
        Control::RP1 => Dimension::LENGTH,
        Control::Tail => Dimension::ANGLE,
    }
}

fn allowed_names(motion: Motion) -> String {
    let controls = match motion {
        Motion::Spiral => "tail, m0, rp1",
        Motion::Glide => "m0, rp1",
    };
    format!("{controls}, or a vehicle coefficient: {}", Coefficient::names().into_iter().filter(|n| *n != "zcg_mass").collect::<Vec<_>>().join(", "))
}

/// Read `--vary NAME=FROM..TO` for `motion` on `vehicle`: a control (inside the vehicle's
/// actuator range) or a vehicle coefficient, the ends with units, and distinct.
pub fn parse_vary(text: &str, motion: Motion, vehicle: &Vehicle) -> CliResult<Vary> {
    let shape = || CliError::bad(format!("--vary: \"{text}\" is not NAME=FROM..TO (e.g. tail=5deg..60deg)"));
    let (name, range) = text.split_once('=').ok_or_else(shape)?;
    let (a, b) = range.split_once("..").ok_or_else(shape)?;
    let name = name.trim();
    let what = match CONTROL_NAMES.iter().find(|(n, _)| *n == name) {
        Some((_, Control::Tail)) if motion == Motion::Glide => {
            return Err(CliError::bad(format!("--vary {name}: a glide is sagittal and has no tail angle; vary {}", allowed_names(Motion::Glide))))
        }
        Some((_, c)) => Varied::Control(*c),
        None if name == "zcg_mass" => return Err(CliError::bad(format!("--vary zcg_mass: not a vehicle coefficient (it belongs to identify's observations); vary {}", allowed_names(motion)))),
        None => match Coefficient::parse(name, vehicle) {
            Ok(p) => Varied::Coefficient(p),
            Err(glidefish::identify::IdentifyError::UnknownParameter { reason, .. }) if reason.starts_with("allowed:") => {
                return Err(CliError::bad(format!("--vary: unknown name \"{name}\"; vary {}", allowed_names(motion))))
            }
            Err(e) => return Err(CliError::bad(format!("--vary {name}: {e}"))),
        },
    };
    let dim = match &what {
        Varied::Control(c) => control_dimension(*c),
        Varied::Coefficient(p) => p.dimension,
    };
    let end = |t: &str| parse_quantity(t, dim).map_err(|e| CliError::bad(format!("--vary {name}: {e}")));
    let (from, to) = (end(a)?, end(b)?);
    if from == to {
        return Err(CliError::bad(format!("--vary {name}: the interval {}..{} is empty; give two different ends", a.trim(), b.trim())));
    }
    if let Varied::Control(c) = what {
        for v in [from, to] {
            vehicle.check_control(c, v).map_err(|e| CliError::bad(format!("--vary {name}: {e}")))?;
        }
    }
    Ok(Vary { what, from, to })
}

/// The controls held fixed: `--m0`, `--rp1`, `--tail` or their defaults (25 g, 0.3 cm,
/// 45°: Table 5.2's first spiral; a glide's tail is 0), each inside the vehicle's actuator range. The varied control
/// may not be given as well; it is set from `--vary` by the continuation.
pub fn fixed_controls(a: &ContinueArgs, motion: Motion, varied: &Varied, vehicle: &Vehicle) -> CliResult<glidefish::dynamics::Controls> {
    let given = |o: &Option<String>, flag: &str, c: Control| -> CliResult<Option<String>> {
        if o.is_some() && *varied == Varied::Control(c) {
            return Err(CliError::bad(format!("{flag}: {} is varied (--vary {}); give only its interval", c.name(), a.vary.trim())));
        }
        Ok(o.clone())
    };
    let m0 = given(&a.m0, "--m0", Control::M0)?;
    let rp1 = given(&a.rp1, "--rp1", Control::RP1)?;
    let tail = given(&a.tail, "--tail", Control::Tail)?;
    if motion == Motion::Glide && tail.is_some() {
        return Err(CliError::bad("--tail: a glide is sagittal and has no tail angle; drop --tail"));
    }
    let read = |o: Option<String>, flag: &str, default: &str, c: Control| -> CliResult<f64> {
        let v = match &o {
            Some(t) => quantity(flag, t, control_dimension(c))?,
            None => parse_quantity(default, control_dimension(c)).expect("the defaults are well formed"),
        };
        if *varied != Varied::Control(c) {
            check_range(vehicle, c.name(), v).map_err(|e| match o {
                Some(_) => CliError::bad(format!("{flag}: {e}")),
                None => CliError::bad(format!("{flag} (default {default}): {e}; give {flag}")),
            })?;
        }
        Ok(v)
    };
    let m0 = read(m0, "--m0", "25g", Control::M0)?;
    let rp1 = read(rp1, "--rp1", "0.3cm", Control::RP1)?;
    let tail = match motion {
        Motion::Spiral => read(tail, "--tail", "45deg", Control::Tail)?,
        Motion::Glide => 0.0,
    };
    Ok(glidefish::dynamics::Controls::new(m0, rp1, tail))
}

/// The `--y` quantities for `motion`, in order, each once.
pub fn parse_y(text: Option<&str>, motion: Motion) -> CliResult<Vec<Quantity>> {
    let text = text.unwrap_or(motion.default_y());
    let all = motion.quantities();
    let names = || all.iter().map(|q| q.name).collect::<Vec<_>>().join(", ");
    let mut out: Vec<Quantity> = Vec::new();
    for part in text.split(',').map(str::trim) {
        let q = all
            .iter()
            .find(|q| q.name == part || q.key == part)
            .ok_or_else(|| CliError::bad(format!("--y: \"{part}\" is not a quantity of a {}; choose from {}", motion.name(), names())))?;
        if !out.contains(q) {
            out.push(*q);
        }
    }
    Ok(out)
}

/// Where the branch goes and in which format.
#[derive(Debug, Clone, PartialEq)]
pub struct Destination {
    pub format: Format,
    /// `None`: standard output.
    pub file: Option<PathBuf>,
}

/// `--out` and `--format`: a file's format from its extension (.csv, .json; a stream or `-`
/// takes `--format`); an explicit `--format` that contradicts the extension is bad input.
pub fn destination(out: Option<&Path>, format: Option<Format>) -> CliResult<Destination> {
    let Some(path) = out else { return Ok(Destination { format: format.unwrap_or_default(), file: None }) };
    let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
    let by_ext = match ext.as_deref() {
        Some("csv") => Some(Format::Csv),
        Some("json") => Some(Format::Json),
        _ if crate::render::output::is_stream(path) => None,
        _ => {
            return Err(CliError::bad(format!(
                "--out {}: unknown output extension {}; accepted: .csv, .json (or `-` for standard output)",
                path.display(),
                ext.map_or("(none)".to_string(), |e| format!("\".{e}\""))
            )))
        }
    };
    let format = match (by_ext, format) {
        (Some(e), Some(f)) if e != f => {
            return Err(CliError::bad(format!("--format {} contradicts --out {} (its extension says {})", format_name(f), path.display(), format_name(e))))
        }
        (Some(e), _) => e,
        (None, f) => f.unwrap_or_default(),
    };
    let file = (!crate::render::output::is_stdout(path)).then(|| path.to_path_buf());
    Ok(Destination { format, file })
}

fn format_name(f: Format) -> &'static str {
    match f {
        Format::Table => "table",
        Format::Json => "json",
        Format::Csv => "csv",
    }
}

/// `--step`: a positive number from 1e-6 to 1.
pub fn parse_step(text: Option<&str>) -> CliResult<Option<f64>> {
    let Some(t) = text else { return Ok(None) };
    match t.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && (1e-6..=1.0).contains(&v) => Ok(Some(v)),
        _ => Err(CliError::bad(format!("--step: \"{t}\" is not a number from 1e-6 to 1 (the largest arclength step, scaled)"))),
    }
}

/// The continuation options of `--max-points` and `--step`, checked against the library's
/// bounds ([`ContinuationOptions::validate`]); a value outside them is bad input naming the flag.
pub fn options(max_points: usize, step: Option<f64>) -> CliResult<ContinuationOptions> {
    let d = ContinuationOptions::default();
    let o = match step {
        Some(h) => ContinuationOptions { max_points, max_step: h, initial_step: d.initial_step.min(h), min_step: d.min_step.min(h * 1e-3), ..d },
        None => ContinuationOptions { max_points, ..d },
    };
    o.validate().map_err(|e| match e {
        ContinuationError::InvalidOptions { field, value, allowed } => {
            let flag = match field {
                "max_points" => "--max-points",
                "max_step" | "initial_step" | "min_step" => "--step",
                f => f,
            };
            let shown = if value.fract() == 0.0 && value.abs() < 1e15 { format!("{value}") } else { format_number(value) };
            CliError::bad(format!("{flag}: {shown} is outside the allowed range ({allowed})"))
        }
        e => CliError::bad(e.to_string()),
    })?;
    Ok(o)
}

/// A continuation that could not start: bad input (exit 2) or a failed computation (exit 1).
fn continuation_err(e: ContinuationError) -> CliError {
    if e.is_input_error() {
        CliError::bad(e.to_string())
    } else {
        CliError::failed(e.to_string())
    }
}

pub fn run(cmd: ContinueCmd) -> CliResult {
    let (motion, a) = match cmd {
        ContinueCmd::Spiral(a) => (Motion::Spiral, a),
        ContinueCmd::Glide(a) => (Motion::Glide, a),
    };
    let dest = destination(a.out.as_deref(), a.format);
    let format = dest.as_ref().map(|d| d.format).unwrap_or(a.format.unwrap_or_default());
    let outcome = dest.and_then(|d| trace_and_write(&a, motion, &d));
    match outcome {
        Ok(Some(early)) => Err(early),
        Ok(None) => Ok(()),
        Err(e) => Err(report_json_error(format, e)),
    }
}

/// The request of `a`: the vehicle, the varied parameter, the controls at the branch's
/// start, and the library's branch request.
pub struct Request {
    pub vehicle: Vehicle,
    pub model: Model,
    pub vary: Vary,
    /// The controls at the start (the varied control at FROM).
    pub controls: Controls,
    pub branch: BranchRequest,
}

/// Read and check every flag of `a` (before anything is computed).
pub fn request(a: &ContinueArgs, motion: Motion) -> CliResult<Request> {
    let vehicle = resolve(&a.vehicle)?;
    let vary = parse_vary(&a.vary, motion, &vehicle)?;
    let mut controls = fixed_controls(a, motion, &vary.what, &vehicle)?;
    let mut model = Model::new(&vehicle);
    let parameter = match &vary.what {
        Varied::Control(c) => {
            match c {
                Control::M0 => controls.m0 = vary.from,
                Control::RP1 => controls.r_p1 = vary.from,
                Control::Tail => controls.tail = vary.from,
            }
            Parameter::Control(*c)
        }
        Varied::Coefficient(p) => {
            p.apply(&mut model, &mut None, vary.from);
            Parameter::Coefficient(p.clone())
        }
    };
    let direction = if vary.to > vary.from { Direction::Increasing } else { Direction::Decreasing };
    let range = (vary.from.min(vary.to), vary.from.max(vary.to));
    let branch = BranchRequest { controls, parameter, range, direction };
    Ok(Request { vehicle, model, vary, controls, branch })
}

/// Trace the branch and write it (output, figure); `Some(error)` when it stopped early
/// (exit 1, after everything traced was written).
fn trace_and_write(a: &ContinueArgs, motion: Motion, dest: &Destination) -> CliResult<Option<CliError>> {
    if let Some(p) = &a.plot {
        crate::render::check_figure_path(p)?;
    }
    let ys = parse_y(a.y.as_deref(), motion)?;
    let opts = options(a.max_points, parse_step(a.step.as_deref())?)?;
    let req = request(a, motion)?;
    let guess = match (&a.guess, motion) {
        (Some(g), Motion::Spiral) => Some(super::spiral::parse_guess(g)?),
        (Some(_), Motion::Glide) => return Err(CliError::bad("--guess: only a spiral branch takes a start guess (a glide starts from its own solve)")),
        (None, _) => None,
    };
    let newton = NewtonOptions::default();
    let traced = match motion {
        Motion::Spiral => continuation::spiral_branch(&req.model, &req.branch, guess, &opts, &newton),
        Motion::Glide => continuation::glide_branch(&req.model, &req.branch, &opts, &newton),
    };
    // no spiral solved at the start: start from a simulation that settles there
    let mut start_note = None;
    let traced = match traced {
        // controls with no steady motion at all (m0 = 0) are bad input, not a failed solve
        Err(ContinuationError::StartSolve(e @ glidefish::equilibrium::EquilibriumError::InvalidRequest(_))) => return Err(CliError::bad(format!("--vary {}: at its start {e}", a.vary))),
        Err(ContinuationError::StartSolve(first)) if motion == Motion::Spiral && guess.is_none() => {
            let mut sim = glidefish::sim::Simulator::new(&req.vehicle);
            sim.model = req.model.clone();
            let grid = glidefish::continuation::grid::GridOptions::default();
            match continuation::settled_start(&sim, req.branch.controls, &grid) {
                Ok(x) => {
                    start_note = Some(format!("start: no spiral solved from the usual guesses; a {} s simulation from the dissertation's initial state settled, polished by Newton", grid.duration));
                    continuation::spiral_branch(&req.model, &req.branch, Some(x), &opts, &newton)
                }
                Err(ContinuationError::NoSettledStart { why }) => {
                    return Err(CliError::failed(format!(
                        "{}; nor does a {} s simulation from the dissertation's initial state give one ({why}); start the branch where the motion can be solved (from the other end of the interval), or give a start with --guess",
                        ContinuationError::StartSolve(first),
                        grid.duration
                    )))
                }
                Err(e) => Err(e),
            }
        }
        other => other,
    };
    if let Some(n) = &start_note {
        eprintln!("{n}");
    }
    let branch = traced.map_err(|e| match e {
        e @ ContinuationError::StartSolve(_) => CliError::failed(format!(
            "{e}; start the branch where the motion can be solved (from the other end of the interval){}",
            if motion == Motion::Spiral { ", or give a start with --guess" } else { "" }
        )),
        e => continuation_err(e),
    })?;
    let kind = match motion {
        Motion::Spiral => BranchMotion::SteadySpiral,
        Motion::Glide => BranchMotion::SteadyGlide,
    };
    let rec = BranchRecord::new(&req.vehicle.name, kind, &req.controls, &branch);
    let text = match dest.format {
        Format::Json => json::to_string(&rec, Layout::Sections) + "\n",
        Format::Csv => csv(&rec),
        Format::Table => table(&rec, &req, motion),
    };
    match &dest.file {
        Some(p) => crate::render::write_atomic(p, text.as_bytes())?,
        None => crate::render::output::write_stdout(text.as_bytes())?,
    }
    if let Some(p) = &a.plot {
        let d = diagram(&branch, &req, motion, &ys);
        bifurcation::diagram(p, &d).map_err(|e| CliError::failed(format!("plot {}: {e}", p.display())))?;
    }
    eprintln!("{}", summary(&branch, &req, motion));
    Ok((!branch.end.is_complete()).then(|| early_end(&branch, &req)))
}

/// A parameter value (SI) in its display unit, for people: `39.3515°`, `15 g`, `0.0021 kg*m`.
fn show_parameter(v: &Varied, si: f64) -> String {
    let (_, unit, f) = v.display();
    match unit {
        "deg" => format!("{}°", format_number(glidefish::units::round6(si * f))),
        "" => format_number(si * f),
        u => format!("{} {u}", format_number(si * f)),
    }
}

/// The fixed controls as text: `m0 = 15 g, r_p1 = 0.3 cm` (the varied one left out).
fn fixed_text(req: &Request, motion: Motion) -> String {
    let mut parts = Vec::new();
    let u = &req.controls;
    for (c, v) in [(Control::M0, u.m0), (Control::RP1, u.r_p1), (Control::Tail, u.tail)] {
        if req.vary.what == Varied::Control(c) || (c == Control::Tail && motion == Motion::Glide) {
            continue;
        }
        let (unit, f) = c.display_unit();
        let unit = if unit == "deg" { "°".to_string() } else { format!(" {unit}") };
        parts.push(format!("{} = {}{unit}", c.name(), format_number(glidefish::units::round6(v * f))));
    }
    parts.join(", ")
}

fn summary(b: &Branch, req: &Request, motion: Motion) -> String {
    let specials: Vec<String> = b.special.iter().map(|q| format!("{} {}", q.kind.label(), show_parameter(&req.vary.what, q.parameter))).collect();
    format!(
        "{} branch in {}: {} points, {} special point{}{}; {}",
        motion.name(),
        req.branch.parameter.name(),
        b.points.len(),
        b.special.len(),
        if b.special.len() == 1 { "" } else { "s" },
        if specials.is_empty() { String::new() } else { format!(" ({})", specials.join(", ")) },
        b.end
    )
}

/// Why and where a branch stopped before the end of its interval.
fn early_end(b: &Branch, req: &Request) -> CliError {
    let last = b.points.last().map(|p| p.parameter).unwrap_or(req.vary.from);
    let at = match &b.end {
        continuation::BranchEnd::StepTooSmall { parameter, .. } | continuation::BranchEnd::Inadmissible { parameter, .. } => *parameter,
        _ => last,
    };
    CliError::failed(format!(
        "the branch stopped at {} = {} before reaching {}: {}; the {} points traced so far are written",
        req.branch.parameter.name(),
        show_parameter(&req.vary.what, at),
        show_parameter(&req.vary.what, req.vary.to),
        b.end,
        b.points.len()
    ))
}

/// The CSV columns, in order: the row's kind and the parameter first, then the branch
/// rows' and the special rows' keys (a key a row does not have is an empty cell).
const CSV_COLUMNS: [&str; 32] = [
    "row",
    "parameter",
    "parameter_unit",
    "parameter_value",
    "index",
    "after",
    "arclength",
    "m0_kg",
    "r_p1_m",
    "tail_deg",
    "theta_deg",
    "phi_deg",
    "w3_rad_s",
    "V_m_s",
    "alpha_deg",
    "beta_deg",
    "V_vertical_m_s",
    "R_m",
    "stable",
    "unstable_eigenvalues",
    "spectral_abscissa_per_s",
    "eigenvalues",
    "tangent_parameter",
    "corrector_iterations",
    "residual_norm",
    "fold_relative_eigenvalue",
    "hopf_real_part_per_s",
    "hopf_frequency_rad_s",
    "hopf_period_s",
    "zero_eigenvalue_per_s",
    "locate_iterations",
    "end",
];

/// One CSV of the whole branch: a row per branch point (`row` = `point`) and, after the
/// branch point it follows, a row per special point (`row` = LP, H, BP or ZC), in the order
/// along the branch; the last line's `end` says how the branch ended.
pub fn csv(rec: &BranchRecord) -> String {
    let mut rows: Vec<(String, Record)> = Vec::with_capacity(rec.branch.len() + rec.special_points.len());
    for (i, r) in rec.branch.iter().enumerate() {
        rows.push(("point".into(), Record::of_row(r)));
        for q in rec.special_points.iter().filter(|q| q.after == i) {
            rows.push((q.label.into(), Record::of_row(q)));
        }
    }
    // the reason's tag as JSON has it (`parameter_bound`, `max_points`, ...)
    let end = serde_json::to_value(&rec.end).ok().and_then(|v| v["reason"].as_str().map(str::to_string)).unwrap_or_default();
    let n = rows.len();
    let mut out = CSV_COLUMNS.join(",") + "\n";
    for (k, (row, r)) in rows.into_iter().enumerate() {
        let mut line = Record::new();
        for col in CSV_COLUMNS {
            let v = match col {
                "row" => Value::Text(row.clone()),
                "parameter" => Value::Text(rec.parameter.clone()),
                "parameter_unit" => Value::Text(rec.parameter_unit.to_string()),
                "end" => Value::Text(if k + 1 == n { end.clone() } else { String::new() }),
                c => r.fields.iter().find(|f| f.0 == c).map(|f| f.2.clone()).unwrap_or(Value::Missing),
            };
            line.fields.push((col.to_string(), col.to_string(), v));
        }
        out += &csv_row(&line);
        out.push('\n');
    }
    out
}

/// The parameter and state cells of a table row (parameter column `pw` wide).
fn motion_cells(m: &glidefish::continuation::record::MotionFields, pw: usize) -> String {
    format!(
        "{:>pw$}  {:>10}  {:>10}  {:>9}  {:>10}  {:>10}  {:>10}",
        cell(m.parameter_value, 6),
        cell(m.theta_deg, 4),
        cell(m.phi_deg, 4),
        cell(m.speed_m_s, 5),
        cell(m.w3_rad_s, 5),
        cell(m.alpha_deg, 4),
        cell(m.beta_deg, 4)
    )
}

fn cell(x: f64, decimals: usize) -> String {
    if x.is_finite() {
        format!("{x:.decimals$}")
    } else {
        "none".into()
    }
}

/// The table for people: the branch points, then the special points with their checks.
fn table(rec: &BranchRecord, req: &Request, motion: Motion) -> String {
    let (name, unit, _) = req.vary.what.display();
    let mut s = String::new();
    let fixed = fixed_text(req, motion);
    let _ = writeln!(s, "{}: steady {} branch in {name} ({unit}){}", rec.vehicle, motion.name(), if fixed.is_empty() { String::new() } else { format!(", {fixed}") });
    let _ = writeln!(s, "{} points, {} special points; {}", rec.branch.len(), rec.special_points.len(), req_end_text(rec));
    let _ = writeln!(s);
    let pcol = format!("{name} ({unit})");
    let pw = pcol.chars().count().max(12);
    let _ = writeln!(s, "{:>6}  {pcol:>pw$}  {:>10}  {:>10}  {:>9}  {:>10}  {:>10}  {:>10}  {:>6}  {:>8}", "point", "θ (deg)", "φ (deg)", "V (m/s)", "ω3 (rad/s)", "α (deg)", "β (deg)", "stable", "unstable");
    for r in &rec.branch {
        let m = &r.motion;
        let _ = writeln!(
            s,
            "{:>6}  {}  {:>6}  {:>8}",
            r.index,
            motion_cells(m, pw),
            if m.stable { "yes" } else { "no" },
            m.unstable_eigenvalues
        );
    }
    let _ = writeln!(s);
    if rec.special_points.is_empty() {
        let _ = writeln!(s, "special points: none");
        return s;
    }
    let _ = writeln!(s, "special points");
    let _ = writeln!(s, "{:>4}  {:>6}  {pcol:>pw$}  {:>10}  {:>10}  {:>9}  {:>10}  {:>10}  {:>10}  check", "kind", "after", "θ (deg)", "φ (deg)", "V (m/s)", "ω3 (rad/s)", "α (deg)", "β (deg)");
    for q in &rec.special_points {
        let m = &q.motion;
        let check = match q.kind {
            SpecialKind::Fold => format!("|λ|min/|λ|max of F_x = {:.3e}", q.fold_relative_eigenvalue.unwrap_or(f64::NAN)),
            SpecialKind::Hopf => format!(
                "Re λ = {:.3e} 1/s, ω = {} rad/s, period {} s",
                q.hopf_real_part_per_s.unwrap_or(f64::NAN),
                format_number(q.hopf_frequency_rad_s.unwrap_or(f64::NAN)),
                q.hopf_period_s.map_or("none".to_string(), format_number)
            ),
            SpecialKind::BranchPoint | SpecialKind::RealCrossing => format!("λ = {} 1/s", q.zero_eigenvalue_per_s.map_or("none".to_string(), |v| format!("{v:.3e}"))),
        };
        let _ = writeln!(
            s,
            "{:>4}  {:>6}  {}  {check}",
            q.label,
            q.after,
            motion_cells(m, pw)
        );
    }
    s
}

fn req_end_text(rec: &BranchRecord) -> String {
    match &rec.start_end {
        Some(e) => format!("{} (the other side: {e})", rec.end),
        None => rec.end.to_string(),
    }
}

/// The bifurcation diagram of `b`: the `ys` against the parameter in display units, the
/// library's stability segments, the special points labelled with their parameter.
fn diagram(b: &Branch, req: &Request, motion: Motion, ys: &[Quantity]) -> Diagram {
    let (name, unit, f) = req.vary.what.display();
    let point = |p: f64, x: &[f64]| Point { x: p * f, y: ys.iter().map(|q| x[q.index] * q.factor).collect() };
    let segments = b.segments().into_iter().map(|s| Segment { stable: s.stable, points: s.vertices.iter().map(|(p, x)| point(*p, x)).collect() }).collect();
    let special = b
        .special
        .iter()
        .map(|q| Special {
            kind: match q.kind {
                SpecialKind::Fold => Kind::Fold,
                SpecialKind::Hopf => Kind::Hopf,
                SpecialKind::BranchPoint => Kind::BranchPoint,
                SpecialKind::RealCrossing => Kind::RealCrossing,
            },
            label: format!("{} {}", q.kind.label(), show_parameter(&req.vary.what, q.parameter)),
            point: point(q.parameter, &q.x),
        })
        .collect();
    let x_label = crate::render::axis_label(&format!("{name}_{unit}"));
    let x_label = if x_label.contains('(') { x_label } else { format!("{name} ({unit})") };
    let fixed = fixed_text(req, motion);
    Diagram {
        title: format!("{}: steady {}s{}", req.vehicle.name, motion.name(), if fixed.is_empty() { String::new() } else { format!(", {fixed}") }),
        x_label,
        y_labels: ys.iter().map(|q| crate::render::axis_label(q.key)).collect(),
        branches: vec![bifurcation::Branch { label: String::new(), segments, special }],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glider() -> Vehicle {
        glidefish::vehicle::builtin::load("miniature-glider").unwrap()
    }

    fn bad(r: CliResult<impl std::fmt::Debug>) -> String {
        match r {
            Err(e) => {
                assert_eq!(e.exit_code(), 2, "{e}");
                e.to_string()
            }
            Ok(v) => panic!("accepted: {v:?}"),
        }
    }

    #[test]
    fn vary_controls_and_coefficients() {
        let v = glider();
        let t = parse_vary("tail=5deg..60deg", Motion::Spiral, &v).unwrap();
        assert_eq!(t.what, Varied::Control(Control::Tail));
        assert!((t.from - 5f64.to_radians()).abs() < 1e-15 && (t.to - 60f64.to_radians()).abs() < 1e-15);
        let m = parse_vary(" m0 = 40g..5g ", Motion::Glide, &v).unwrap();
        assert_eq!(m.what, Varied::Control(Control::M0));
        assert!((m.from - 0.04).abs() < 1e-15 && (m.to - 0.005).abs() < 1e-15);
        assert_eq!(parse_vary("r_p1=0.1cm..0.5cm", Motion::Spiral, &v).unwrap().what, Varied::Control(Control::RP1));
        let k = parse_vary("mw_rw3=1e-4kg*m..2e-4kg*m", Motion::Spiral, &v).unwrap();
        assert!(matches!(&k.what, Varied::Coefficient(p) if p.name == "mw_rw3"));
        assert_eq!(k.what.display(), ("mw_rw3".to_string(), "kg*m", 1.0));
        assert_eq!(t.what.display(), ("tail".to_string(), "deg", DEG));
    }

    #[test]
    fn bad_vary_names_the_field_value_and_what_is_allowed() {
        let v = glider();
        let e = bad(parse_vary("tail 5deg..60deg", Motion::Spiral, &v));
        assert!(e.contains("NAME=FROM..TO") && e.contains("tail 5deg..60deg"), "{e}");
        let e = bad(parse_vary("tail=5deg", Motion::Spiral, &v));
        assert!(e.contains("NAME=FROM..TO"), "{e}");
        let e = bad(parse_vary("wings=1..2", Motion::Spiral, &v));
        assert!(e.contains("\"wings\"") && e.contains("tail, m0, rp1") && e.contains("KL_alpha"), "{e}");
        let e = bad(parse_vary("tail=5..60deg", Motion::Spiral, &v));
        assert!(e.contains("--vary tail") && e.contains("\"5\""), "{e}");
        let e = bad(parse_vary("tail=5g..60deg", Motion::Spiral, &v));
        assert!(e.contains("--vary tail") && e.contains("5g"), "{e}");
        let e = bad(parse_vary("tail=30deg..30deg", Motion::Spiral, &v));
        assert!(e.contains("empty"), "{e}");
        let e = bad(parse_vary("tail=5deg..120deg", Motion::Spiral, &v));
        assert!(e.contains("--vary tail") && e.contains("120"), "{e}");
        let e = bad(parse_vary("tail=5deg..60deg", Motion::Glide, &v));
        assert!(e.contains("no tail angle") && e.contains("m0, rp1"), "{e}");
        let e = bad(parse_vary("zcg_mass=1g..2g", Motion::Spiral, &v));
        assert!(e.contains("zcg_mass"), "{e}");
        let e = bad(parse_vary("m0=10g..nang", Motion::Spiral, &v));
        assert!(e.contains("--vary m0"), "{e}");
    }

    fn args(vary: &str) -> ContinueArgs {
        ContinueArgs {
            vary: vary.into(),
            vehicle: "miniature-glider".into(),
            m0: None,
            rp1: None,
            tail: None,
            format: None,
            out: None,
            plot: None,
            figure: Default::default(),
            y: None,
            guess: None,
            max_points: 20_000,
            step: None,
        }
    }

    #[test]
    fn fixed_controls_take_flags_or_defaults() {
        let v = glider();
        let a = args("tail=5deg..60deg");
        let u = fixed_controls(&a, Motion::Spiral, &Varied::Control(Control::Tail), &v).unwrap();
        assert!((u.m0 - 0.025).abs() < 1e-15 && (u.r_p1 - 0.003).abs() < 1e-15 && (u.tail - 45f64.to_radians()).abs() < 1e-15);
        let a = ContinueArgs { m0: Some("20g".into()), ..args("rp1=0.1cm..0.5cm") };
        let u = fixed_controls(&a, Motion::Glide, &Varied::Control(Control::RP1), &v).unwrap();
        assert!((u.m0 - 0.02).abs() < 1e-15 && u.tail == 0.0);
        let a = ContinueArgs { tail: Some("30deg".into()), ..args("tail=5deg..60deg") };
        let e = bad(fixed_controls(&a, Motion::Spiral, &Varied::Control(Control::Tail), &v));
        assert!(e.contains("--tail") && e.contains("varied"), "{e}");
        let a = ContinueArgs { tail: Some("30deg".into()), ..args("m0=5g..40g") };
        let e = bad(fixed_controls(&a, Motion::Glide, &Varied::Control(Control::M0), &v));
        assert!(e.contains("--tail") && e.contains("glide"), "{e}");
        let a = ContinueArgs { m0: Some("15kg".into()), ..args("tail=5deg..60deg") };
        let e = bad(fixed_controls(&a, Motion::Spiral, &Varied::Control(Control::Tail), &v));
        assert!(e.contains("--m0") && e.contains("15"), "{e}");
        let a = ContinueArgs { rp1: Some("0.3".into()), ..args("tail=5deg..60deg") };
        let e = bad(fixed_controls(&a, Motion::Spiral, &Varied::Control(Control::Tail), &v));
        assert!(e.contains("--rp1") && e.contains("\"0.3\""), "{e}");
    }

    #[test]
    fn y_quantities() {
        let y = parse_y(None, Motion::Spiral).unwrap();
        assert_eq!(y.iter().map(|q| q.name).collect::<Vec<_>>(), ["theta", "phi", "V"]);
        let y = parse_y(Some("V, theta_deg,V"), Motion::Glide).unwrap();
        assert_eq!(y.iter().map(|q| (q.name, q.index)).collect::<Vec<_>>(), [("V", 1), ("theta", 0)]);
        let e = bad(parse_y(Some("phi"), Motion::Glide));
        assert!(e.contains("\"phi\"") && e.contains("theta, V, alpha"), "{e}");
        let e = bad(parse_y(Some(""), Motion::Spiral));
        assert!(e.contains("\"\""), "{e}");
    }

    #[test]
    fn destinations() {
        assert_eq!(destination(None, None).unwrap(), Destination { format: Format::Table, file: None });
        assert_eq!(destination(None, Some(Format::Csv)).unwrap().format, Format::Csv);
        let d = destination(Some(Path::new("b.JSON")), None).unwrap();
        assert_eq!(d, Destination { format: Format::Json, file: Some("b.JSON".into()) });
        assert_eq!(destination(Some(Path::new("b.csv")), Some(Format::Csv)).unwrap().format, Format::Csv);
        assert_eq!(destination(Some(Path::new("-")), Some(Format::Json)).unwrap(), Destination { format: Format::Json, file: None });
        let e = bad(destination(Some(Path::new("b.csv")), Some(Format::Json)));
        assert!(e.contains("--format json") && e.contains("b.csv"), "{e}");
        let e = bad(destination(Some(Path::new("b.txt")), None));
        assert!(e.contains("\".txt\"") && e.contains(".csv, .json"), "{e}");
    }

    #[test]
    fn steps_and_point_limits() {
        assert_eq!(parse_step(None).unwrap(), None);
        assert_eq!(parse_step(Some("0.01")).unwrap(), Some(0.01));
        for t in ["0", "-1", "2", "nan", "1e-9", "x"] {
            assert!(bad(parse_step(Some(t))).contains(&format!("\"{t}\"")));
        }
        assert_eq!(options(500, None).unwrap().max_points, 500);
        let o = options(500, Some(1e-6)).unwrap();
        assert!(o.max_step == 1e-6 && o.initial_step <= 1e-6 && o.min_step < 1e-6);
        assert!(bad(options(1, None)).contains("--max-points: 1 "));
        assert!(bad(options(2_000_000, None)).contains("--max-points: 2000000 "));
    }
}
