//! `glidefish track run`: curve tracking runs of §8.4 ([`glidefish::tracking::run`]): one law
//! or all three on the same reference; the report (convergence times, steady-state errors,
//! control effort, the sinusoid's delay) as a table, JSON or CSV; `--out` writes every tick
//! (reference and measured κ, τ, V, y*, y, u_ff, u, position), `--plot` a figure of κ, τ, V
//! against the reference and the three controls.

use std::fmt::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use glidefish::tracking::feedforward::FeedforwardError;
use glidefish::tracking::laws::PiGains;
use glidefish::tracking::metrics::{ChannelMetrics, Metrics};
use glidefish::tracking::reference::{Channel, Reference, ReferenceError, Variation};
use glidefish::tracking::run::{self as lib, Feedback, Law, TrackOutcome, TrackRequest, TrackRunError};
use glidefish::units::Dimension;
use glidefish::Vehicle;
use serde::Serialize;

use crate::commands::args::quantity;
use crate::commands::vehicle::resolve;
use crate::error::{CliError, CliResult};
use crate::render::json::{self, Layout};
use crate::render::lines::{self, Look, Panel, Series};
use crate::render::record::Format;
use crate::render::write_atomic;

/// Which law(s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LawArg {
    /// u = u_ff(t) + K(y* − y): feedforward plus feedback on (φ, θ, v1).
    TwoDof,
    /// u = u_ff(t): the inverse spiral mapping alone.
    Feedforward,
    /// (8.50)–(8.52) with the printed gains (SI), added to the feedforward.
    Pi,
    /// The three, on the same reference.
    All,
}

/// The 2-DOF feedback K(s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FeedbackArg {
    /// (k_p + k_i/s)·G0⁻¹ through the spiral's inverse DC gain (k_p = 0.5, k_i = 0.2 1/s).
    DcInverse,
    /// The H∞ design of §8.3.3 at the reference spiral with the printed weights, reduced to 7th order (`track design`).
    HinfPrinted,
    /// The H∞ design with the low-pass error weight, reduced to 7th order.
    HinfLowPass,
    /// The H∞ design with the low-pass error weight, full order (11 states, not reduced).
    HinfLowPassFull,
}

impl FeedbackArg {
    fn lib(self) -> Feedback {
        match self {
            FeedbackArg::DcInverse => Feedback::DcInverse,
            FeedbackArg::HinfPrinted => Feedback::HinfPrinted,
            FeedbackArg::HinfLowPass => Feedback::HinfLowPass,
            FeedbackArg::HinfLowPassFull => Feedback::HinfLowPassFull,
        }
    }
}

/// The turning direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TurnArg {
    /// ω3 > 0.
    Positive,
    /// ω3 < 0.
    Negative,
}

/// Curve tracking on the full model (§8.4): from the §8.4 initial state (θ = −7.2°, read from
/// the OCR's "−72°"; v1 = 0.1 m/s, v3 = 0.04 m/s), follow a reference helix given by its
/// curvature, torsion and speed. The reference of Figs 8.10–8.12 is not printed: the default
/// (κ = 0.95/m, τ = 0.73/m, V = 0.22 m/s, the steady spiral of Grace at 30 g, 0.6 cm, 45°) is
/// assumed. Instruments are perfect (the body velocity is needed).
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Built-in vehicle name or vehicle file.
    #[arg(long, default_value = "grace")]
    pub vehicle: String,
    /// The law.
    #[arg(long, value_enum, default_value = "all")]
    pub law: LawArg,
    /// The 2-DOF loop's feedback.
    #[arg(long, value_enum, default_value = "dc-inverse")]
    pub feedback: FeedbackArg,
    /// Reference curvature [default: 0.95/m, assumed].
    #[arg(long, allow_hyphen_values = true)]
    pub curvature: Option<String>,
    /// Reference torsion (positive: descending with a positive yaw rate) [default: 0.73/m, assumed].
    #[arg(long, allow_hyphen_values = true)]
    pub torsion: Option<String>,
    /// Reference speed [default: 0.22m/s, assumed].
    #[arg(long, allow_hyphen_values = true)]
    pub speed: Option<String>,
    /// Turning direction (the sign of the rate about the vertical).
    #[arg(long, value_enum, default_value = "positive")]
    pub turn: TurnArg,
    /// A sinusoid on one channel, CHANNEL:AMPLITUDE:PERIOD with CHANNEL curvature, torsion or
    /// speed, e.g. speed:0.02m/s:60s (Figs 8.13–8.14; amplitude and period assumed).
    #[arg(long, allow_hyphen_values = true)]
    pub vary: Option<String>,
    /// Run the PI as printed (8.50)–(8.52), without the feedforward.
    #[arg(long)]
    pub pi_alone: bool,
    /// Run length.
    #[arg(long, allow_hyphen_values = true, default_value = "60s")]
    pub duration: String,
    /// Controller period.
    #[arg(long, allow_hyphen_values = true, default_value = "100ms")]
    pub period: String,
    /// Write every tick of every run to this CSV file, e.g. track.csv.
    #[arg(long, value_parser = crate::render::paths::file_arg)]
    pub out: Option<PathBuf>,
    /// Write a figure (.svg, .png or .pdf): κ, τ, V against the reference and the three controls, e.g. track.svg.
    #[arg(long, value_parser = crate::render::paths::figure_arg)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub figure: crate::cli::FigureArgs,
    /// Write the 3-D paths (.svg, .png or .pdf) against the reference helix placed through the end
    /// of the first run's path (Fig. 8.12), e.g. paths.svg.
    #[arg(long, value_parser = crate::render::paths::figure_arg)]
    pub plot3d: Option<PathBuf>,
    /// Format of the report on standard output.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

/// CHANNEL:AMPLITUDE:PERIOD.
fn variation(text: &str) -> CliResult<Variation> {
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    let usage = "give CHANNEL:AMPLITUDE:PERIOD, e.g. speed:0.02m/s:60s or curvature:0.1/m:40s";
    if parts.len() != 3 {
        return Err(CliError::bad(format!("--vary: \"{text}\": {usage}")));
    }
    let (channel, dim) = match parts[0] {
        "curvature" => (Channel::Curvature, Dimension::PER_LENGTH),
        "torsion" => (Channel::Torsion, Dimension::PER_LENGTH),
        "speed" => (Channel::Speed, Dimension::SPEED),
        other => return Err(CliError::bad(format!("--vary: channel \"{other}\": one of curvature, torsion, speed ({usage})"))),
    };
    let amplitude = quantity("--vary (amplitude)", parts[1], dim)?;
    let period = quantity("--vary (period)", parts[2], Dimension::TIME)?;
    Ok(Variation { channel, amplitude, period })
}

fn reference(a: &RunArgs) -> CliResult<Reference> {
    let mut r = Reference::section_8_4();
    if let Some(t) = &a.curvature {
        r.curvature = quantity("--curvature", t, Dimension::PER_LENGTH)?;
    }
    if let Some(t) = &a.torsion {
        r.torsion = quantity("--torsion", t, Dimension::PER_LENGTH)?;
    }
    if let Some(t) = &a.speed {
        r.speed = quantity("--speed", t, Dimension::SPEED)?;
    }
    r.turn = if a.turn == TurnArg::Negative { -1.0 } else { 1.0 };
    if let Some(t) = &a.vary {
        r.variation = Some(variation(t)?);
    }
    r.validate().map_err(|e| match e {
        ReferenceError::Invalid { field, value, allowed } => {
            let flag = match field {
                "curvature" => "--curvature",
                "torsion" => "--torsion",
                "speed" => "--speed",
                _ => "--vary",
            };
            CliError::bad(format!("{flag}: {field} = {value}: {allowed}"))
        }
        e => CliError::bad(e.to_string()),
    })?;
    Ok(r)
}

fn map_run(e: TrackRunError) -> CliError {
    match e {
        TrackRunError::InvalidRequest { field, value, allowed } => CliError::bad(format!("--{field}: {value}: {allowed}")),
        e @ (TrackRunError::Reference(_) | TrackRunError::NoVelocityReading | TrackRunError::ControllerShape { .. }) => CliError::bad(e.to_string()),
        e @ TrackRunError::Feedforward(FeedforwardError::OutOfRange { .. } | FeedforwardError::NoSpiral { .. }) => CliError::failed(e.to_string()),
        e => CliError::failed(e.to_string()),
    }
}

/// The runs: (law name, outcome).
struct Runs {
    reference: Reference,
    duration: f64,
    period: f64,
    runs: Vec<(&'static str, TrackOutcome)>,
    /// The 2-DOF feedback used, if any.
    feedback: Option<&'static str>,
}

fn laws(a: &RunArgs, vehicle: &Vehicle, req: &TrackRequest) -> CliResult<Vec<Law>> {
    let pi = Law::Pi(PiGains { with_feedforward: !a.pi_alone, ..PiGains::printed() });
    let two_dof = || -> CliResult<Law> { Ok(Law::TwoDof(lib::feedback(vehicle, &req.reference, a.feedback.lib()).map_err(map_run)?)) };
    Ok(match a.law {
        LawArg::TwoDof => vec![two_dof()?],
        LawArg::Feedforward => vec![Law::Feedforward],
        LawArg::Pi => vec![pi],
        LawArg::All => vec![two_dof()?, Law::Feedforward, pi],
    })
}

pub fn run(a: RunArgs) -> CliResult {
    crate::commands::steady::print_output(a.format, execute(a))
}

/// The report in `--format`, after writing `--out` and `--plot`.
pub fn execute(a: RunArgs) -> CliResult<String> {
    for p in [&a.plot, &a.plot3d].into_iter().flatten() {
        crate::render::check_figure_path(p)?;
    }
    if let Some(p) = &a.out {
        if !p.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv")) {
            return Err(CliError::bad(format!("--out {}: the file name must end in .csv", p.display())));
        }
    }
    let vehicle = resolve(&a.vehicle)?;
    let mut req = TrackRequest::section_8_4(Law::Feedforward);
    req.reference = reference(&a)?;
    req.duration = quantity("--duration", &a.duration, Dimension::TIME)?;
    req.period = quantity("--period", &a.period, Dimension::TIME)?;
    if !(req.duration > 0.0 && req.duration <= 1e5) {
        return Err(CliError::bad(format!("--duration: \"{}\": more than 0 and at most 1e5 s", a.duration)));
    }
    if !(req.period > 0.0 && req.period <= 10.0 && req.duration / req.period <= 1e6) {
        return Err(CliError::bad(format!("--period: \"{}\": more than 0, at most 10 s and at most 1e6 ticks per run", a.period)));
    }
    let mut runs = Vec::new();
    let mut feedback = None;
    for law in laws(&a, &vehicle, &req)? {
        let name = law.name();
        if name == "two-dof" {
            feedback = Some(a.feedback.lib().name());
        }
        let r = TrackRequest { law, ..req.clone() };
        runs.push((name, lib::run(&vehicle, &r).map_err(map_run)?));
    }
    let all = Runs { reference: req.reference, duration: req.duration, period: req.period, runs, feedback };
    let labelled: Vec<(String, &TrackOutcome)> = all.runs.iter().map(|(n, o)| (n.to_string(), o)).collect();
    if let Some(path) = &a.out {
        write_atomic(path, ticks_csv(&labelled).as_bytes())?;
    }
    if let Some(path) = &a.plot {
        let r = &all.reference;
        let mut title = format!("curve tracking (§8.4): κ = {} 1/m, τ = {} 1/m, V = {} m/s", r.curvature, r.torsion, r.speed);
        if let Some(v) = r.variation {
            title += &format!("; {} ± {}, period {} s", v.channel.name(), v.amplitude, v.period);
        }
        figure(path, &title, all.duration, &labelled).map_err(CliError::failed)?;
    }
    if let (Some(path), Some((_, o))) = (&a.plot3d, all.runs.first()) {
        let last = o.trajectory.samples.last().ok_or_else(|| CliError::failed("the run has no samples"))?;
        let times: Vec<f64> = o.trajectory.samples.iter().map(|s| s.t).collect();
        let helix = glidefish::tracking::geometry::helix_through(&all.reference.at(last.t), all.reference.turn, [last.state[0], last.state[1], last.state[2]], glidefish::tracking::geometry::course(&last.state), last.t, &times);
        path3d(path, "curve tracking (§8.4): the paths against the reference helix", &labelled, &helix).map_err(CliError::failed)?;
    }
    Ok(match a.format {
        Format::Table => table(&all),
        Format::Json => json::to_string(&JsonReport::of(&all, &vehicle.name), Layout::Pretty) + "\n",
        Format::Csv => summary_csv(&all),
    })
}

fn opt_s(x: Option<f64>) -> String {
    x.map_or("not converged".to_string(), |v| format!("{v:.1} s"))
}

fn reference_line(r: &Reference) -> String {
    let mut s = format!("κ = {} 1/m, τ = {} 1/m, V = {} m/s, turn {}", r.curvature, r.torsion, r.speed, if r.turn > 0.0 { "ω3 > 0" } else { "ω3 < 0" });
    if let Some(v) = r.variation {
        let unit = if v.channel == Channel::Speed { "m/s" } else { "1/m" };
        let _ = write!(s, "; {} + {} {unit}·sin(2πt/{} s)", v.channel.name(), v.amplitude, v.period);
    }
    s
}

fn table(all: &Runs) -> String {
    let mut t = String::new();
    let _ = writeln!(t, "curve tracking (§8.4) on the full model: reference {}", reference_line(&all.reference));
    let _ = writeln!(t, "  run                from θ = −7.2°, v = (0.1, 0, 0.04) m/s (§8.4, OCR \"−72°\" read as −7.2°) for {} s, controller every {} ms, perfect instruments", all.duration, all.period * 1e3);
    if let Some(f) = all.feedback {
        let what = match f {
            "dc-inverse" => "(k_p + k_i/s)·G0⁻¹, k_p = 0.5, k_i = 0.2 1/s",
            "hinf-printed" => "the H∞ design (printed weights), 7th order",
            "hinf-low-pass-full" => "the H∞ design (low-pass weights), full order (not reduced)",
            _ => "the H∞ design (low-pass weights), 7th order",
        };
        let _ = writeln!(t, "  2-DOF feedback     {f}: {what}, discretised by ZOH");
    }
    let ch = |name: &str, m: &ChannelMetrics, unit: &str| {
        format!(
            "    {name:<10} converged 5 % {:>14}, 2 % {:>14}; steady error {:+.3e} {unit} ({:+.3} %), rms {:.3} % over the last {} s\n",
            opt_s(m.convergence_time[0]),
            opt_s(m.convergence_time[1]),
            m.steady_error,
            100.0 * m.steady_relative_error,
            100.0 * m.rms_relative_error,
            0
        )
    };
    for (name, o) in &all.runs {
        let m: &Metrics = &o.metrics;
        let _ = writeln!(t, "{name}: converged (all three) 5 % {}, 2 % {}; commands clamped at {:.1} % of the ticks", opt_s(m.convergence_time[0]), opt_s(m.convergence_time[1]), 100.0 * m.saturated_share);
        let w = m.settings.window;
        t.push_str(&ch("curvature", &m.curvature, "1/m").replace("last 0 s", &format!("last {w} s")));
        t.push_str(&ch("torsion", &m.torsion, "1/m").replace("last 0 s", &format!("last {w} s")));
        t.push_str(&ch("speed", &m.speed, "m/s").replace("last 0 s", &format!("last {w} s")));
        let e = &m.effort;
        let _ = writeln!(
            t,
            "    effort     travel r_p1 {:.3} cm, m0 {:.3} g, δ {:.2}°; ∫|u − u_end| dt r_p1 {:.3} cm·s, m0 {:.3} g·s, δ {:.2}°·s",
            e[0].travel * 100.0,
            e[1].travel * 1e3,
            e[2].travel.to_degrees(),
            e[0].deviation_integral * 100.0,
            e[1].deviation_integral * 1e3,
            e[2].deviation_integral.to_degrees()
        );
        if let Some(s) = m.sinusoid {
            let _ = writeln!(t, "    sinusoid   delay {:.2} s, amplitude ratio {:.3}, mean error {:+.3e} (fit from {:.1} s)", s.delay, s.amplitude_ratio, s.mean_error, s.from);
        }
        if let Some(last) = o.ticks.last() {
            let _ = writeln!(t, "    final u    r_p1 {:.4} cm, m0 {:.4} g, δ {:.3}° (feedforward {:.4} cm, {:.4} g, {:.3}°)", last.u[0] * 100.0, last.u[1] * 1e3, last.u[2].to_degrees(), last.u_ff[0] * 100.0, last.u_ff[1] * 1e3, last.u_ff[2].to_degrees());
        }
    }
    t
}

#[derive(Serialize)]
struct JsonRun<'a> {
    law: &'static str,
    metrics: &'a Metrics,
    final_tick: Option<&'a glidefish::tracking::laws::TrackTick>,
}

#[derive(Serialize)]
struct JsonReport<'a> {
    vehicle: &'a str,
    reference: &'a Reference,
    duration_s: f64,
    period_s: f64,
    feedback: Option<&'static str>,
    initial_theta_deg: f64,
    /// The unprinted choices.
    assumed: Vec<&'static str>,
    runs: Vec<JsonRun<'a>>,
}

impl<'a> JsonReport<'a> {
    fn of(all: &'a Runs, vehicle: &'a str) -> Self {
        JsonReport {
            vehicle,
            reference: &all.reference,
            duration_s: all.duration,
            period_s: all.period,
            feedback: all.feedback,
            initial_theta_deg: lib::section_8_4_initial_state().theta.to_degrees(),
            assumed: vec!["reference helix of Figs 8.10-8.12", "sinusoid amplitude and period of Figs 8.13-8.14", "initial pitch -7.2 deg (OCR -72)", "PI gains in SI, added to the feedforward"],
            runs: all.runs.iter().map(|(law, o)| JsonRun { law, metrics: &o.metrics, final_tick: o.ticks.last() }).collect(),
        }
    }
}

fn summary_csv(all: &Runs) -> String {
    let mut s = String::from("law,convergence_5pct_s,convergence_2pct_s,steady_rel_error_curvature,steady_rel_error_torsion,steady_rel_error_speed,rms_rel_error_curvature,rms_rel_error_torsion,rms_rel_error_speed,travel_r_p1_m,travel_m0_kg,travel_tail_deg,saturated_share,sinusoid_delay_s,sinusoid_amplitude_ratio\n");
    let o = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:?}"));
    for (law, r) in &all.runs {
        let m = &r.metrics;
        let _ = writeln!(
            s,
            "{law},{},{},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{},{}",
            o(m.convergence_time[0]),
            o(m.convergence_time[1]),
            m.curvature.steady_relative_error,
            m.torsion.steady_relative_error,
            m.speed.steady_relative_error,
            m.curvature.rms_relative_error,
            m.torsion.rms_relative_error,
            m.speed.rms_relative_error,
            m.effort[0].travel,
            m.effort[1].travel,
            m.effort[2].travel.to_degrees(),
            m.saturated_share,
            o(m.sinusoid.map(|x| x.delay)),
            o(m.sinusoid.map(|x| x.amplitude_ratio))
        );
    }
    s
}

/// The columns of `--out`.
pub const TICK_COLUMNS: [&str; 24] = [
    "law", "t_s", "curvature_ref_per_m", "curvature_per_m", "torsion_ref_per_m", "torsion_per_m", "speed_ref_m_s", "speed_m_s", "phi_star_deg", "phi_deg", "theta_star_deg", "theta_deg", "v1_star_m_s",
    "v1_m_s", "u_ff_r_p1_m", "u_ff_m0_kg", "u_ff_tail_deg", "u_r_p1_m", "u_m0_kg", "u_tail_deg", "x_m", "y_m", "z_m", "saturated",
];

/// Every tick of `runs` (label, outcome), one row per run and tick (long format).
pub fn ticks_csv(runs: &[(String, &TrackOutcome)]) -> String {
    let mut s = TICK_COLUMNS.join(",");
    s.push('\n');
    for (law, o) in runs {
        for (k, smp) in o.ticks.iter().zip(&o.trajectory.samples) {
            let p = &smp.state;
            let _ = writeln!(
                s,
                "{law},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{}",
                k.t,
                k.reference.curvature,
                k.measured.curvature,
                k.reference.torsion,
                k.measured.torsion,
                k.reference.speed,
                k.measured.speed,
                k.y_star[0].to_degrees(),
                k.y[0].to_degrees(),
                k.y_star[1].to_degrees(),
                k.y[1].to_degrees(),
                k.y_star[2],
                k.y[2],
                k.u_ff[0],
                k.u_ff[1],
                k.u_ff[2].to_degrees(),
                k.u[0],
                k.u[1],
                k.u[2].to_degrees(),
                p[0],
                p[1],
                p[2],
                u8::from(k.saturated.iter().any(|&b| b))
            );
        }
    }
    s
}

/// κ, τ, V against the reference and r_p1 (cm), m0 (g), δ (deg), one curve per run
/// (label, outcome), over [0, `duration`].
pub fn figure(path: &std::path::Path, title: &str, duration: f64, runs: &[(String, &TrackOutcome)]) -> Result<(), String> {
    let panel = |label: &str, f: &dyn Fn(&glidefish::tracking::laws::TrackTick) -> f64, reference: Option<&dyn Fn(&glidefish::tracking::laws::TrackTick) -> f64>| {
        let mut series: Vec<Series> = runs.iter().map(|(law, o)| Series { label: law.clone(), points: o.ticks.iter().map(|k| (k.t, f(k))).collect() }).collect();
        if let (Some(r), Some((_, o))) = (reference, runs.first()) {
            series.push(Series { label: "reference".into(), points: o.ticks.iter().map(|k| (k.t, r(k))).collect() });
        }
        Panel { y_label: label.into(), series }
    };
    let panels = vec![
        panel("curvature κ (1/m)", &|k| k.measured.curvature, Some(&|k| k.reference.curvature)),
        panel("torsion τ (1/m)", &|k| k.measured.torsion, Some(&|k| k.reference.torsion)),
        panel("speed V (m/s)", &|k| k.measured.speed, Some(&|k| k.reference.speed)),
        panel("r_p1 (cm)", &|k| k.u[0] * 100.0, None),
        panel("m₀ (g)", &|k| k.u[1] * 1e3, None),
        panel("tail δ (deg)", &|k| k.u[2].to_degrees(), None),
    ];
    lines::stacked(path, title, "t (s)", Look::TimeHistory { t_end: duration }, &panels)
}

/// The 3-D paths of `runs` and the reference `helix` (dashed), depth down (Fig. 8.12).
pub fn path3d(path: &std::path::Path, title: &str, runs: &[(String, &TrackOutcome)], helix: &[[f64; 3]]) -> Result<(), String> {
    use crate::render::path3d::{path_figure, PathSeries};
    let mut series: Vec<PathSeries> = runs.iter().map(|(l, o)| PathSeries { label: l.clone(), points: o.trajectory.samples.iter().map(|s| [s.state[0], s.state[1], s.state[2]]).collect(), dashed: false }).collect();
    series.push(PathSeries { label: "reference helix".into(), points: helix.to_vec(), dashed: true });
    path_figure(path, title, &series)
}
