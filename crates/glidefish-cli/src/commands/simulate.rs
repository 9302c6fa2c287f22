//! `glidefish simulate`: integrate the 6-DOF model and write CSV and plots.

use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use glidefish::dynamics::derived;
use glidefish::sim::motion::{ClassifyOptions, LongTimeMotion, MotionClass};
use glidefish::sim::summary::RunSummary;
use glidefish::sim::scenario::{default_controls, At, Scenario, MAX_ATOL, MAX_DURATION, MAX_RTOL, MAX_SAMPLES, MIN_ATOL, MIN_RTOL};
use glidefish::files::output::OutputFile;
use glidefish::sim::domain::{DomainMonitor, ModelDomain};
use glidefish::sim::keep::{Decimated, Tail};
use glidefish::sim::{rate_about_vertical, ControlSchedule, Current, Disturbance, InitialState, Sample, SimConfig, Simulator, StopReason, StreamError, Trajectory};
use indicatif::{ProgressBar, ProgressStyle};
use glidefish::units::Dimension;
use glidefish::vehicle::Control;

use super::args::{positive_number, quantity};
use super::scenario;
use super::vehicle::resolve;
use crate::error::{CliError, CliResult};
use crate::render;

/// Simulate a vehicle from an initial state under constant or scheduled controls.
///
/// Without a scenario file the run starts from the dissertation's spiral initial state
/// (θ = −10°, φ = −10°, V = 0.3 m/s along the body, 0.1 rad/s about the vertical) with the
/// controls given by the flags. A scenario file (TOML) can give schedules, the initial
/// state, tolerances, stop rules and outputs; flags given on the command line override it.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Scenario file (TOML; docs/scenario-file.md), e.g. examples/scenarios/rp1-step.toml.
    pub scenario: Option<PathBuf>,
    /// Built-in vehicle name or vehicle file [default: miniature-glider].
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Excess mass m0, e.g. 30g (positive sinks) [default: 30g].
    #[arg(long, allow_hyphen_values = true)]
    pub m0: Option<String>,
    /// Movable-mass position r_p1, e.g. 0.5cm [default: 0.5cm].
    #[arg(long, allow_hyphen_values = true)]
    pub rp1: Option<String>,
    /// Tail angle δ, e.g. 45deg [default: 45deg].
    #[arg(long, allow_hyphen_values = true)]
    pub tail: Option<String>,
    /// Simulated time, e.g. 120s [default: 120s].
    #[arg(long, allow_hyphen_values = true)]
    pub duration: Option<String>,
    /// Output sample interval, e.g. 0.1s [default: 0.1s].
    #[arg(long, allow_hyphen_values = true)]
    pub sample: Option<String>,
    /// Relative tolerance of the integrator [default: 1e-8].
    #[arg(long, allow_hyphen_values = true)]
    pub rtol: Option<String>,
    /// Absolute tolerance of the integrator [default: 1e-10].
    #[arg(long, allow_hyphen_values = true)]
    pub atol: Option<String>,
    /// Initial pitch θ, e.g. -10deg.
    #[arg(long, allow_hyphen_values = true)]
    pub theta0: Option<String>,
    /// Initial roll φ, e.g. -10deg.
    #[arg(long, allow_hyphen_values = true)]
    pub phi0: Option<String>,
    /// Initial speed along the body x axis, e.g. 0.3m/s.
    #[arg(long, allow_hyphen_values = true)]
    pub speed0: Option<String>,
    /// Initial angular rate about the inertial vertical, e.g. 0.1rad/s.
    #[arg(long, allow_hyphen_values = true)]
    pub yaw_rate0: Option<String>,
    /// Stop when the depth reaches this value, e.g. 50m.
    #[arg(long, allow_hyphen_values = true)]
    pub depth_limit: Option<String>,
    /// Stop when the vehicle comes back to the surface.
    #[arg(long)]
    pub stop_at_surface: bool,
    /// CSV output file (every column names its unit); `-` for standard output.
    #[arg(long, value_parser = crate::render::paths::table_arg)]
    pub out: Option<PathBuf>,
    /// Figure: 3-D trajectory and time series (.svg, .png or .pdf), e.g. run.pdf.
    #[arg(long, value_parser = crate::render::paths::figure_arg)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub figure: crate::cli::FigureArgs,
    /// The figure's panels, comma-separated, e.g. 3d,depth (one panel: 3d): 3d, depth, speed,
    /// attitude, incidence, rates, ballast, tail; or all (the dashboard, the default).
    #[arg(long, value_name = "LIST")]
    pub panels: Option<String>,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
    /// Summary format: text on standard error, or one JSON object on standard output (the
    /// final sample and the long-time motion class).
    #[arg(long, value_enum, default_value = "text")]
    pub format: SummaryFormat,
}

/// How the run's summary is printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SummaryFormat {
    Text,
    Json,
}

/// Everything a run needs, resolved from scenario and flags.
struct Run {
    vehicle: glidefish::Vehicle,
    init: InitialState,
    schedule: ControlSchedule,
    config: SimConfig,
    out: Option<PathBuf>,
    plot: Option<PathBuf>,
    /// Where the scenario file names `out` (`None`: from a flag, or no file).
    out_at: Option<At>,
    /// The scenario's current (m/s, inertial frame) and disturbance.
    current: Current,
    disturbance: Disturbance,
}

fn resolve_run(a: &SimulateArgs) -> CliResult<Run> {
    let sc = match &a.scenario {
        Some(p) => scenario::load(p)?,
        None => Scenario::default(),
    };
    let vehicle = match (&a.vehicle, &sc.vehicle) {
        (Some(v), _) => resolve(v)?,
        // a vehicle the scenario names: its errors say where the scenario names it
        (None, Some(v)) => resolve(v).map_err(|e| CliError::bad(format!("{}: vehicle = \"{v}\": {e}", sc.at("vehicle"))))?,
        (None, None) => resolve("miniature-glider")?,
    };

    let mut schedule = sc.controls.clone().unwrap_or_else(default_controls);
    let flags = [(Control::M0, &a.m0), (Control::RP1, &a.rp1), (Control::Tail, &a.tail)];
    if let Some(s) = &a.m0 {
        schedule.m0 = glidefish::sim::Schedule::constant(quantity("--m0", s, Dimension::MASS)?);
    }
    if let Some(s) = &a.rp1 {
        schedule.r_p1 = glidefish::sim::Schedule::constant(quantity("--rp1", s, Dimension::LENGTH)?);
    }
    if let Some(s) = &a.tail {
        schedule.tail = glidefish::sim::Schedule::constant(quantity("--tail", s, Dimension::ANGLE)?);
    }
    for (c, flag) in flags {
        if flag.is_none() {
            // a schedule of the file: the error names its line and point
            sc.check_control(&vehicle, c).map_err(|e| CliError::bad(e.to_string()))?;
        }
    }
    check_ranges(&vehicle, &schedule)?;

    let mut init = sc.initial.unwrap_or_else(InitialState::dissertation_spiral_start);
    if let Some(s) = &a.theta0 {
        init.theta = quantity("--theta0", s, Dimension::ANGLE)?;
    }
    if let Some(s) = &a.phi0 {
        init.phi = quantity("--phi0", s, Dimension::ANGLE)?;
    }
    if let Some(s) = &a.speed0 {
        init.velocity = [quantity("--speed0", s, Dimension::SPEED)?, 0.0, 0.0];
    }
    if a.yaw_rate0.is_some() || a.theta0.is_some() || a.phi0.is_some() {
        // keep the rate about the vertical consistent with the (possibly new) attitude
        let r = match &a.yaw_rate0 {
            Some(s) => quantity("--yaw-rate0", s, Dimension::ANGULAR_RATE)?,
            None => init.vertical_rate(),
        };
        init.rate = rate_about_vertical(init.phi, init.theta, r);
    }

    let mut config = sc.config.clone().unwrap_or_default();
    if let Some(s) = &a.duration {
        config.duration = quantity("--duration", s, Dimension::TIME)?;
    }
    if let Some(s) = &a.sample {
        config.sample_interval = quantity("--sample", s, Dimension::TIME)?;
    }
    if let Some(s) = &a.rtol {
        config.integrator.rtol = bounded_number("--rtol", s, MIN_RTOL, MAX_RTOL)?;
    }
    if let Some(s) = &a.atol {
        config.integrator.atol = bounded_number("--atol", s, MIN_ATOL, MAX_ATOL)?;
    }
    if let Some(s) = &a.depth_limit {
        let zl = quantity("--depth-limit", s, Dimension::LENGTH)?;
        let z0 = init.position[2];
        if !(zl > z0) {
            return Err(CliError::bad(format!(
                "--depth-limit {s}: must be deeper than the starting depth {} m (depth is positive down; the rule stops the run when the vehicle descends through it)",
                glidefish::units::format_number(z0)
            )));
        }
        config.stop.depth_limit = Some(zl);
    }
    config.stop.surfacing |= a.stop_at_surface;
    if !(config.duration > 0.0 && config.duration <= MAX_DURATION) {
        return Err(CliError::bad(format!("duration: must be greater than 0 s and at most {MAX_DURATION:e} s (got {} s)", config.duration)));
    }
    if !(config.sample_interval > 0.0) || config.duration / config.sample_interval > MAX_SAMPLES {
        return Err(CliError::bad(format!(
            "sample interval: {} s gives too many samples for {} s (at most {MAX_SAMPLES:e})",
            config.sample_interval, config.duration
        )));
    }
    if sc.disturbance.is_some_and(|d| d.random_walk.is_some()) {
        return Err(CliError::bad(format!(
            "{}: disturbance.random_walk: a random walk is sampled at the ticks of a closed loop; `glidefish simulate` runs open loop and applies the constant yaw_moment only",
            sc.at("disturbance.random_walk")
        )));
    }
    let out_at = a.out.is_none().then(|| sc.at("output.csv"));
    // the scenario's plot name was checked with its line by the parser; a flag's here,
    // before any work is done
    if let Some(p) = &a.plot {
        render::check_figure_path(p)?;
    }
    Ok(Run {
        vehicle,
        init,
        schedule,
        config,
        out: a.out.clone().or(sc.out),
        plot: a.plot.clone().or(sc.plot),
        out_at,
        current: sc.current.unwrap_or_default(),
        disturbance: sc.disturbance.unwrap_or_default(),
    })
}

/// A number from the command line within `[min, max]`.
fn bounded_number(flag: &str, s: &str, min: f64, max: f64) -> CliResult<f64> {
    let x = positive_number(flag, s)?;
    if !(x >= min && x <= max) {
        return Err(CliError::bad(format!("{flag} {s}: must lie in [{min:e}, {max}]")));
    }
    Ok(x)
}

/// Commands outside an actuator's range are bad input, not silently clamped.
fn check_ranges(v: &glidefish::Vehicle, s: &ControlSchedule) -> CliResult {
    for (c, sched) in [(Control::M0, &s.m0), (Control::RP1, &s.r_p1), (Control::Tail, &s.tail)] {
        for &(t, u) in sched.knots() {
            v.check_control(c, u).map_err(|e| CliError::bad(format!("{e}, commanded at t = {t} s")))?;
        }
    }
    Ok(())
}

/// Samples kept at full rate for the long-time motion: the last 100,000 (10,000 s at the
/// default 0.1 s). A longer run is classified on them (the summary says so).
const TAIL_SAMPLES: usize = 100_000;

/// Samples kept for the figure: between 50,000 and 100,000, evenly spaced over the run (a
/// spiral of period 15 s keeps several samples per turn over 100,000 s).
const FIGURE_SAMPLES: usize = 50_000;

/// Where the samples of a run go as they are computed.
enum Rows {
    None,
    Stdout(BufWriter<std::io::Stdout>),
    /// A CSV file, through its temporary sibling (renamed into place when the run is done).
    File(BufWriter<OutputFile>, PathBuf),
    /// Parquet is written from the whole run at the end (`write_trajectory`).
    Collect(Vec<Sample>, PathBuf),
}

impl Rows {
    /// Open the output before the run, so that a path that cannot be written costs nothing.
    fn open(out: Option<&Path>) -> CliResult<Rows> {
        let Some(p) = out else { return Ok(Rows::None) };
        if render::output::is_stdout(p) {
            let mut w = BufWriter::with_capacity(1 << 16, std::io::stdout());
            w.write_all(render::csv::trajectory_header().as_bytes()).map_err(|e| CliError::failed(format!("cannot write standard output: {e}")))?;
            return Ok(Rows::Stdout(w));
        }
        if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("parquet")) && !render::output::is_stream(p) {
            return Ok(Rows::Collect(Vec::new(), p.to_path_buf()));
        }
        let f = OutputFile::create(p).map_err(render::output::output_error)?;
        let mut w = BufWriter::with_capacity(1 << 16, f);
        w.write_all(render::csv::trajectory_header().as_bytes()).map_err(|e| CliError::failed(format!("cannot write {}: {e}", p.display())))?;
        Ok(Rows::File(w, p.to_path_buf()))
    }

    fn push(&mut self, s: &Sample, line: &mut String) -> CliResult {
        let w: &mut dyn Write = match self {
            Rows::None => return Ok(()),
            Rows::Collect(v, _) => {
                v.push(*s);
                return Ok(());
            }
            Rows::Stdout(w) => w,
            Rows::File(w, _) => w,
        };
        line.clear();
        render::csv::push_trajectory_line(line, s);
        w.write_all(line.as_bytes()).map_err(|e| self.error(e))
    }

    fn error(&self, e: std::io::Error) -> CliError {
        match self {
            Rows::File(_, p) | Rows::Collect(_, p) => CliError::failed(format!("cannot write {}: {e}", p.display())),
            _ => CliError::failed(format!("cannot write standard output: {e}")),
        }
    }

    /// Every row is written: flush, and put the file in place.
    fn finish(self, stop: StopReason, stats: glidefish::sim::dopri::DopriStats) -> CliResult {
        match self {
            Rows::None => Ok(()),
            Rows::Stdout(mut w) => w.flush().map_err(|e| CliError::failed(format!("cannot write standard output: {e}"))),
            Rows::File(w, p) => {
                let f = w.into_inner().map_err(|e| CliError::failed(format!("cannot write {}: {}", p.display(), e.error())))?;
                f.commit().map_err(render::output::output_error)
            }
            Rows::Collect(samples, p) => render::write_trajectory(&Trajectory { samples, stop, stats }, &p),
        }
    }
}

/// The progress bar of a run: simulated seconds, on a terminal only (and not with --quiet).
fn progress_bar(quiet: bool, duration: f64) -> Option<ProgressBar> {
    if quiet || !std::io::stderr().is_terminal() {
        return None;
    }
    let b = ProgressBar::new(duration.ceil() as u64);
    b.set_style(
        ProgressStyle::with_template("simulating [{bar:40}] {pos}/{len} s ({elapsed} elapsed, ETA {eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    Some(b)
}

/// The figure's layout from `--figure-width` (checked when parsed) and `--panels` (bad
/// input: exit 2).
pub fn figure_layout(width_in: Option<f64>, panels: Option<&str>) -> CliResult<render::plot::Layout> {
    let mut layout = render::plot::Layout::default();
    if let Some(inches) = width_in {
        layout.style = render::style::Style::new(inches);
    }
    if let Some(p) = panels {
        layout.panels = render::plot::PanelId::parse_list(p).map_err(CliError::bad)?;
    }
    Ok(layout)
}

pub fn run(a: SimulateArgs) -> CliResult {
    let layout = figure_layout(a.figure.figure_width, a.panels.as_deref())?;
    let run = resolve_run(&a)?;
    if a.format == SummaryFormat::Json && run.out.as_deref().is_some_and(|p| p.as_os_str() == "-") {
        return Err(CliError::bad("--format json prints the summary on standard output: write the CSV to a file (--out FILE), not to `-`"));
    }
    if let Some(p) = run.out.as_deref().filter(|p| p.as_os_str() != "-") {
        render::check_output_path(p).map_err(|e| match &run.out_at {
            Some(at) => CliError::bad(format!("{at}: output.csv: {e}")),
            None => e,
        })?;
    }
    // a figure that cannot be written is refused before the CSV is written
    if let Some(p) = &run.plot {
        render::check_figure_path(p)?;
    }
    // the parser validated the current and the disturbance already (scenario [current], [disturbance])
    let sim = Simulator::new(&run.vehicle).in_current(run.current.clone()).with_disturbance(run.disturbance);

    // the samples are streamed to the output as they are computed; memory holds only a
    // decimated copy for the figure and the last samples for the summary
    let mut rows = Rows::open(run.out.as_deref())?;
    let bar = progress_bar(a.quiet, run.config.duration);
    let mut monitor = DomainMonitor::new(ModelDomain::of(&run.vehicle));
    let mut figure = run.plot.as_ref().map(|_| Decimated::new(FIGURE_SAMPLES));
    let mut tail = Tail::new(TAIL_SAMPLES);
    let mut line = String::with_capacity(512);
    let mut each = |s: &Sample| -> CliResult {
        rows.push(s, &mut line)?;
        monitor.observe(s);
        if let Some(f) = &mut figure {
            f.push(s);
        }
        tail.push(s);
        if let Some(b) = &bar {
            b.set_position(s.t as u64);
        }
        Ok(())
    };
    let streamed = sim.simulate_streaming(&run.init, &run.schedule, &run.config, &mut each);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let end = match streamed {
        Ok(end) => end,
        Err(StreamError::Sim(e)) => return Err(CliError::failed(format!("{}: {e}", run.vehicle.name))),
        Err(StreamError::Sink(e)) => return Err(e),
    };
    rows.finish(end.stop, end.stats)?;
    let whole = tail.is_whole();
    let traj = tail.into_trajectory(end.stop, end.stats);

    if let (Some(p), Some(f)) = (&run.plot, figure) {
        let title = format!("{}: {}", run.vehicle.name, render::title::controls(&run.schedule));
        let shown = Trajectory { samples: f.into_samples(), stop: end.stop, stats: end.stats };
        render::plot::trajectory_figure(&shown, &title, p, &layout).map_err(|e| CliError::failed(format!("plot {}: {e}", p.display())))?;
    }
    let excursions = monitor.excursions();
    if !a.quiet {
        for e in &excursions {
            eprintln!("warning: the run leaves the hydrodynamic model's domain: {e}");
        }
    }
    let json = a.format == SummaryFormat::Json;
    if json || !a.quiet {
        let mut rs = RunSummary::new(&run.vehicle.name, &sim.model, &traj, &run.schedule, &ClassifyOptions::default());
        rs.domain_excursions = excursions;
        if json {
            render::output::write_stdout((render::json::to_string(&rs, render::json::Layout::Records) + "\n").as_bytes())?;
        }
        if !a.quiet {
            eprint!("{}", summary(&run.vehicle.name, &traj, end.samples, whole, run.out.as_deref(), run.plot.as_deref(), &rs.motion));
        }
    }
    Ok(())
}

/// The summary lines; `t` holds the run's last samples (all of them when `whole`), `samples` the run's count.
fn summary(name: &str, t: &Trajectory, samples: u64, whole: bool, out: Option<&Path>, plot: Option<&Path>, motion: &LongTimeMotion) -> String {
    use render::style::fixed;
    let last = t.samples.last().expect("a trajectory has at least its initial sample");
    let d = derived(&last.state);
    let why = match t.stop {
        StopReason::Duration => "duration reached".to_string(),
        StopReason::DepthLimit { depth } => format!("depth limit {depth} m reached"),
        StopReason::Surfaced => "surfaced".to_string(),
    };
    let mut s = format!(
        "{name}: simulated {:.3} s ({why}); {} steps accepted, {} rejected, {} field evaluations\n\
         final: depth {} m, theta {} deg, phi {} deg, V {} m/s, alpha {} deg, beta {} deg, yaw rate {} rad/s\n",
        last.t,
        t.stats.accepted,
        t.stats.rejected,
        t.stats.evaluations,
        fixed(last.state[2], 4),
        fixed(d.theta.to_degrees(), 4),
        fixed(d.phi.to_degrees(), 4),
        fixed(d.speed, 5),
        fixed(d.alpha.to_degrees(), 4),
        fixed(d.beta.to_degrees(), 4),
        fixed(d.yaw_rate, 5)
    );
    let first = t.samples.first().map_or(0.0, |f| f.t);
    let over = if whole { String::new() } else { format!(" (classified on the last {} samples, from t = {first:.1} s)", t.samples.len()) };
    s += &format!("long-time motion: {}{over}\n", motion_text(motion, last.t - first));
    if let Some(p) = out {
        if p.as_os_str() != "-" {
            s += &format!("wrote {} ({samples} samples)\n", p.display());
        }
    }
    if let Some(p) = plot {
        s += &format!("wrote {}\n", p.display());
    }
    s
}

/// The long-time motion in words, for the summary's `long-time motion:` line.
fn motion_text(m: &LongTimeMotion, simulated: f64) -> String {
    let c = match m {
        LongTimeMotion::Classified(c) => c,
        LongTimeMotion::ControlsChange => return "controls change: not classified".to_string(),
        LongTimeMotion::Failed(e) => return format!("not classified: {e}"),
    };
    class_text(c, simulated)
}

/// A motion class in words (the summary's `long-time motion:` line, the sweep's `motion` column).
pub(crate) fn class_text(c: &MotionClass, simulated: f64) -> String {
    let d = |x: f64| x.to_degrees();
    match c {
        MotionClass::SteadySpiral(s) => format!(
            "steady spiral (theta {:.2} deg, phi {:.2} deg, V {:.4} m/s, w3 {:.4} rad/s, settled by t = {:.1} s)",
            d(s.theta),
            d(s.phi),
            s.speed,
            s.w3,
            s.settled_at
        ),
        MotionClass::SteadyGlide(s) => format!("steady glide (theta {:.2} deg, V {:.4} m/s, settled by t = {:.1} s)", d(s.theta), s.speed, s.settled_at),
        MotionClass::Periodic(p) => {
            let mut t = format!(
                "periodic (period {:.3} s; amplitude phi {:.3} deg, theta {:.3} deg, V {:.5} m/s; mean phi {:.2} deg, theta {:.2} deg, V {:.4} m/s)",
                p.period,
                d(p.amplitude.phi),
                d(p.amplitude.theta),
                p.amplitude.speed,
                d(p.mean.phi),
                d(p.mean.theta),
                p.mean.speed
            );
            match (&p.orbit, &p.shooting_failure) {
                (Some(o), _) => {
                    t += &format!(
                        "; periodic orbit by shooting: period {:.5} s, Floquet multipliers |mu| <= {:.4} besides the trivial 1 (off by {:.1e}): {}",
                        o.period,
                        o.largest_nontrivial_modulus,
                        o.trivial_multiplier_error,
                        if o.stable { "orbitally stable" } else { "unstable" }
                    );
                }
                (None, Some(e)) => t += &format!("; no periodic orbit by shooting: {e}"),
                (None, None) => {}
            }
            t
        }
        MotionClass::Tumbling(t) => format!(
            "tumbling: {} over at t = {:.1} s, {} roll-overs, {} pitch-overs, mean speed {:.4} m/s",
            if t.roll_overs > 0 { "rolls" } else { "pitches" },
            t.first_roll_over,
            t.roll_overs,
            t.pitch_overs,
            t.mean_speed
        ),
        MotionClass::NotSettled(n) => {
            let parts: Vec<String> = n
                .changing
                .iter()
                .map(|c| {
                    if c.quantity == "growth" {
                        return format!("rests near an unstable steady motion, largest Re λ {:+.2e} 1/s", c.value);
                    }
                    let (unit, k) = c.unit();
                    let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
                    let what = if c.quantity == "field" { "field norm".to_string() } else { format!("{} spread", c.quantity) };
                    // the tolerance to three digits in degrees, exactly as given otherwise
                    let tol = if k == 1.0 { format!("{:e}", c.tolerance) } else { format!("{:.3e}", c.tolerance * k) };
                    format!("{what} {:.2e}{unit} (tolerance {tol}{unit})", c.value * k)
                })
                .collect();
            let mut t = format!("not settled within {simulated:.1} s");
            if !parts.is_empty() {
                t += &format!(" (still changing: {})", parts.join(", "));
            }
            t
        }
    }
}
