//! `glidefish heading run`: one Chapter 7 heading run on Grace ([`glidefish::heading::run`]):
//! the settings (each unprinted quantity marked "(assumed)" with its default), L_g h and
//! L_g L_f h at the glide, the regime report in degrees and seconds; `--out` writes the
//! trajectory (the columns of `simulate`) with the autopilot's telemetry, `--plot` a figure of
//! yaw, tail angle, sideslip and the top view.

use std::fmt::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use glidefish::heading::regime::{Regime, RegimeError, RegimeReport};
use glidefish::heading::relative_degree::RelativeDegree;
use glidefish::heading::run::{self as lib, HeadingOutcome, HeadingRequest, HeadingRunError};
use glidefish::sim::current::Current;
use glidefish::sim::disturbance::Disturbance;
use glidefish::sim::sensors::SensorSuite;
use glidefish::units::Dimension;
use glidefish::vehicle::builtin;
use glidefish::control::heading::{GainLaw, HeadingError, HeadingSettings, LawSign, YawRateSource};
use serde::Serialize;

use super::figure;
use crate::commands::args::quantity;
use crate::error::{CliError, CliResult};
use crate::render::csv::{trajectory_row, TRAJECTORY_COLUMNS};
use crate::render::json::{self, Layout};
use crate::render::record::Format;
use crate::render::write_atomic;

/// Which gain law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LawArg {
    /// (7.26): γ = k1·|e|^k2 + k3.
    YawOnly,
    /// (7.21)–(7.25): γ = k1·‖x − x_e‖₂^k2 + k3 about the steady glide.
    FullState,
}

/// The sign of the switching term.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SignArg {
    /// As printed in (7.24), (7.26): u = −γ·sat(s/ε).
    Printed,
    /// u = +γ·sat(s/ε).
    Opposite,
}

/// Where ė comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum YawRateArg {
    /// The gyro through (7.4).
    Gyro,
    /// The backward difference of the filtered yaw.
    Difference,
}

/// The instruments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SensorsArg {
    /// Exact readings at every tick (the dissertation's simulation).
    Ideal,
    /// Grace's instruments: 10 Hz, with noise and quantisation.
    Grace,
}

/// One heading run of Chapter 7 on Grace, from the §7.3 initial state (φ = 0, θ = −30°,
/// ψ = --psi0, v1 = 0.27 m/s), with the gains of §7.3 by default (k0 = 10, k1 = 10, k2 = 1,
/// k3 = 0.01). The boundary layer, the tail limit, m0 and r_p1 are not printed for §7.3: the
/// defaults are marked "(assumed)". The regime report judges the last 30 s (the run must be at
/// least that long) with a ±2° band.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// k0 of the sliding surface s = ė + k0·e (7.16), in 1/s.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub k0: f64,
    /// k1 of γ (rad of tail).
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub k1: f64,
    /// k2 of γ (the exponent).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub k2: f64,
    /// k3 of γ (rad of tail).
    #[arg(long, default_value_t = 0.01, allow_hyphen_values = true)]
    pub k3: f64,
    /// The boundary layer ε of sat(s/ε), e.g. 1/s or 20rad/s [default: 1/s, assumed].
    #[arg(long, allow_hyphen_values = true)]
    pub epsilon: Option<String>,
    /// The tail-angle limit ±L, e.g. 15deg [default: 15deg, assumed].
    #[arg(long, allow_hyphen_values = true)]
    pub tail_limit: Option<String>,
    /// The gain law.
    #[arg(long, value_enum, default_value = "yaw-only")]
    pub law: LawArg,
    /// The sign of the switching term.
    #[arg(long, value_enum, default_value = "printed")]
    pub sign: SignArg,
    /// α of the yaw low-pass (7.27), in (0, 1] [default: 0.8, the likely reading of the OCR's ".B"].
    #[arg(long, allow_hyphen_values = true)]
    pub alpha: Option<f64>,
    /// Where ė comes from.
    #[arg(long, value_enum, default_value = "gyro")]
    pub yaw_rate: YawRateArg,
    /// Net buoyancy held through the run [default: 40g, the experiment's (§7.4), assumed].
    #[arg(long, allow_hyphen_values = true)]
    pub m0: Option<String>,
    /// Movable-mass displacement [default: 5mm, the experiment's (§7.4), assumed].
    #[arg(long, allow_hyphen_values = true)]
    pub rp1: Option<String>,
    /// Initial yaw (the reference is 0).
    #[arg(long, allow_hyphen_values = true, default_value = "30deg")]
    pub psi0: String,
    /// Run length (at least 30 s: the regime report judges the last 30 s).
    #[arg(long, allow_hyphen_values = true, default_value = "60s")]
    pub duration: String,
    /// Controller period T (100 ms: Grace's sensors, §7.4).
    #[arg(long, allow_hyphen_values = true, default_value = "100ms")]
    pub period: String,
    /// The tail servo's first-order lag [default: the vehicle file's, 10ms, assumed].
    #[arg(long, allow_hyphen_values = true)]
    pub servo_lag: Option<String>,
    /// The instruments.
    #[arg(long, value_enum, default_value = "ideal")]
    pub sensors: SensorsArg,
    /// Seed of the instruments' noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// A uniform current (inertial x, y, z), e.g. 0m/s,0.05m/s,0 (still water by default).
    #[arg(long, allow_hyphen_values = true)]
    pub current: Option<String>,
    /// A constant yaw moment about the body 3-axis, e.g. 1e-4N*m.
    #[arg(long, allow_hyphen_values = true)]
    pub yaw_moment: Option<String>,
    /// Write the trajectory with the autopilot's telemetry to this CSV file, e.g. heading.csv.
    #[arg(long, value_parser = crate::render::paths::file_arg)]
    pub out: Option<PathBuf>,
    /// Write a figure (.svg, .png or .pdf): yaw, tail angle, sideslip against time and the top view, e.g. heading.svg.
    #[arg(long, value_parser = crate::render::paths::figure_arg)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub figure: crate::cli::FigureArgs,
    /// Format of the report on standard output.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

const MOMENT: Dimension = Dimension::new([1, 2, -2, 0], "moment", "N*m", &["N*m"]);

/// A rate ε: rad/s or 1/s.
fn rate(what: &str, text: &str) -> CliResult<f64> {
    quantity(what, text, Dimension::ANGULAR_RATE).or_else(|e| quantity(what, text, Dimension::PER_TIME).map_err(|_| e))
}

/// Three comma-separated speeds (a bare 0 allowed).
fn current(text: &str) -> CliResult<[f64; 3]> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(CliError::bad(format!("--current: \"{text}\": give three comma-separated speeds (inertial x, y, z), e.g. 0m/s,0.05m/s,0")));
    }
    let mut v = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        v[k] = if p.parse::<f64>() == Ok(0.0) { 0.0 } else { quantity("--current", p, Dimension::SPEED)? };
    }
    Ok(v)
}

/// Which settings the user gave, and the request.
struct Parsed {
    req: HeadingRequest,
    /// (name, shown value, default, given by the user)
    assumed: Vec<(&'static str, String, &'static str, bool)>,
    current: [f64; 3],
    yaw_moment: f64,
    mw_rw3: f64,
}

fn flag_of(field: &str) -> &'static str {
    match field {
        "k0" => "--k0",
        "k1" => "--k1",
        "k2" => "--k2",
        "k3" => "--k3",
        "epsilon" => "--epsilon",
        "tail_limit" => "--tail-limit",
        "servo_lag" => "--servo-lag",
        "duration" => "--duration",
        "reference" => "--psi0",
        _ => "the settings",
    }
}

fn request(a: &RunArgs) -> CliResult<Parsed> {
    let mut req = HeadingRequest::section_7_3();
    let s = &mut req.settings;
    (s.k0, s.k1, s.k2, s.k3) = (a.k0, a.k1, a.k2, a.k3);
    if let Some(t) = &a.epsilon {
        s.epsilon = rate("--epsilon", t)?;
    }
    if let Some(t) = &a.tail_limit {
        s.tail_limit = quantity("--tail-limit", t, Dimension::ANGLE)?;
    }
    if let Some(al) = a.alpha {
        s.alpha = al;
    }
    s.gain = match a.law {
        LawArg::YawOnly => GainLaw::YawOnly,
        // zeros: the run fills in the steady glide
        LawArg::FullState => GainLaw::FullState { equilibrium: [0.0; 9] },
    };
    s.sign = match a.sign {
        SignArg::Printed => LawSign::Printed,
        SignArg::Opposite => LawSign::Opposite,
    };
    s.yaw_rate = match a.yaw_rate {
        YawRateArg::Gyro => YawRateSource::Gyro,
        YawRateArg::Difference => YawRateSource::FilteredDifference,
    };
    s.validate().map_err(|e| match e {
        HeadingError::InvalidSetting { field, value, allowed } => CliError::bad(format!("{}: {value}: {allowed}", flag_of(field))),
        HeadingError::Filter(f) => CliError::bad(format!("--alpha: {f}")),
        e => CliError::bad(e.to_string()),
    })?;
    if let Some(t) = &a.m0 {
        req.m0 = quantity("--m0", t, Dimension::MASS)?;
    }
    if let Some(t) = &a.rp1 {
        req.r_p1 = quantity("--rp1", t, Dimension::LENGTH)?;
    }
    req.initial.psi = quantity("--psi0", &a.psi0, Dimension::ANGLE)?;
    if !(req.initial.psi.abs() <= std::f64::consts::PI) {
        return Err(CliError::bad(format!("--psi0: \"{}\": the initial yaw must lie in [−180°, 180°]", a.psi0)));
    }
    req.duration = quantity("--duration", &a.duration, Dimension::TIME)?;
    req.period = quantity("--period", &a.period, Dimension::TIME)?;
    if !(req.period > 0.0 && req.period <= 10.0) {
        return Err(CliError::bad(format!("--period: \"{}\": the controller period must lie in (0, 10 s]", a.period)));
    }
    if let Some(t) = &a.servo_lag {
        req.servo_lag = Some(quantity("--servo-lag", t, Dimension::TIME)?);
    }
    req.sensors = match a.sensors {
        SensorsArg::Ideal => SensorSuite::ideal(),
        SensorsArg::Grace => SensorSuite::grace(),
    };
    req.seed = a.seed;
    let mut cur = [0.0; 3];
    if let Some(t) = &a.current {
        cur = current(t)?;
        req.current = Current::uniform(cur).map_err(|e| CliError::bad(format!("--current: {e}")))?;
    }
    let mut yaw_moment = 0.0;
    if let Some(t) = &a.yaw_moment {
        yaw_moment = quantity("--yaw-moment", t, MOMENT)?;
        req.disturbance = Disturbance::new(yaw_moment, None).map_err(|e| CliError::bad(format!("--yaw-moment: {e}")))?;
    }
    let vehicle = builtin::load("grace")?;
    let lag = req.servo_lag.unwrap_or(vehicle.actuators.tail.time_constant);
    let s = &req.settings;
    let assumed = vec![
        ("boundary layer ε", format!("{} rad/s", s.epsilon), "1 rad/s", a.epsilon.is_some()),
        ("tail limit", format!("±{}°", round(s.tail_limit.to_degrees())), "±15°", a.tail_limit.is_some()),
        ("m0", format!("{} g", round(req.m0 * 1e3)), "40 g, §7.4's", a.m0.is_some()),
        ("r_p1", format!("{} mm", round(req.r_p1 * 1e3)), "5 mm, §7.4's", a.rp1.is_some()),
        ("m_w·r_w3 (Grace)", format!("{} kg·m", vehicle.mass.mw_rw[2]), "the vehicle file's", false),
        ("filter α (7.27)", format!("{}", s.alpha), "0.8, the OCR's \".B\"", a.alpha.is_some()),
        ("servo lag", format!("{} ms", round(lag * 1e3)), "10 ms, the vehicle file's", a.servo_lag.is_some()),
    ];
    Ok(Parsed { req, assumed, current: cur, yaw_moment, mw_rw3: vehicle.mass.mw_rw[2] })
}

/// `x` to 12 significant digits (unit conversions print as typed).
fn round(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let p = 10f64.powi(11 - x.abs().log10().floor() as i32);
    (x * p).round() / p
}

fn map_run(e: HeadingRunError) -> CliError {
    match e {
        HeadingRunError::Settings(HeadingError::InvalidSetting { field, value, allowed }) => CliError::bad(format!("{}: {value}: {allowed}", flag_of(field))),
        HeadingRunError::InvalidRequest { field, value, allowed } => CliError::bad(format!("{}: {value}: {allowed}", flag_of(field))),
        HeadingRunError::Regime(RegimeError::RunShorterThanWindow { duration, window }) => {
            CliError::bad(format!("--duration: {duration} s: the regime report judges the last {window} s; give at least {window}s"))
        }
        HeadingRunError::Sensors(e) => CliError::bad(format!("--sensors: {e}")),
        e => CliError::failed(e.to_string()),
    }
}

pub fn run(a: RunArgs) -> CliResult {
    crate::commands::steady::print_output(a.format, execute(a))
}

/// The run's report in `--format`, after writing `--out` and `--plot`.
pub fn execute(a: RunArgs) -> CliResult<String> {
    if let Some(p) = &a.plot {
        crate::render::check_figure_path(p)?;
    }
    if let Some(p) = &a.out {
        if !p.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv")) {
            return Err(CliError::bad(format!("--out {}: the file name must end in .csv", p.display())));
        }
    }
    let p = request(&a)?;
    let vehicle = builtin::load("grace")?;
    let o = lib::run(&vehicle, &p.req).map_err(map_run)?;
    if let Some(path) = &a.out {
        write_atomic(path, samples_csv(&o).as_bytes())?;
    }
    if let Some(path) = &a.plot {
        let runs = vec![(format!("k0 = {}, k1 = {}, k2 = {}", p.req.settings.k0, p.req.settings.k1, p.req.settings.k2), &o)];
        let mut charts = figure::time_charts(&runs, p.req.duration);
        charts.push(figure::top_view(&runs));
        let title = format!(
            "heading run on Grace: ε = {} rad/s, tail ±{}°, ψ0 = {}°; {}",
            p.req.settings.epsilon,
            round(p.req.settings.tail_limit.to_degrees()),
            round(p.req.initial.psi.to_degrees()),
            o.regime.regime.name().replace('_', " ")
        );
        figure::draw(path, &title, &charts).map_err(CliError::failed)?;
    }
    Ok(match a.format {
        Format::Table => table(&p, &o),
        Format::Json => json::to_string(&JsonReport::of(&p, &o), Layout::Pretty) + "\n",
        Format::Csv => summary_csv(&p, &o),
    })
}

/// The regime in words, degrees and seconds.
pub fn regime_line(r: &RegimeReport) -> String {
    match r.regime {
        Regime::Converged { settling_time, steady_error } => format!("converged: settling time {settling_time:.2} s (within ±2° for good), steady error {:.4}°", steady_error.to_degrees()),
        Regime::SteadyOffset { settling_time, steady_error } => format!("steady offset: {:.4}° (settled from {settling_time:.2} s)", steady_error.to_degrees()),
        Regime::LimitCycle { amplitude, period, mean, cycles } => format!("limit cycle: amplitude {:.3}°, period {period:.3} s, mean {:.3}° ({cycles} cycles in the last 30 s)", amplitude.to_degrees(), mean.to_degrees()),
        Regime::Diverged { at, error, cause } => format!("diverged at {at:.2} s ({}, error {:.1}°)", match cause {
            glidefish::heading::regime::Divergence::TurnedAway => "turned away",
            glidefish::heading::regime::Divergence::Growing => "growing",
        }, error.to_degrees()),
        Regime::NotSettled { error, spread } => format!("not settled: last error {:.3}°, spread {:.3}° over the last 30 s", error.to_degrees(), spread.to_degrees()),
    }
}

fn table(p: &Parsed, o: &HeadingOutcome) -> String {
    let (s, r) = (&p.req.settings, &p.req);
    let mut t = String::new();
    let law = match s.gain {
        GainLaw::YawOnly => "(7.26), γ = k1·|e|^k2 + k3",
        GainLaw::FullState { .. } => "(7.21)–(7.25), γ = k1·‖x − x_e‖^k2 + k3",
    };
    let _ = writeln!(t, "heading run on Grace: law {law}, sign {}", if s.sign == LawSign::Printed { "as printed (u = −γ·sat(s/ε))" } else { "opposite to the printed (u = +γ·sat(s/ε))" });
    let _ = writeln!(t, "  gains              k0 = {} 1/s, k1 = {}, k2 = {}, k3 = {} (§7.3: 10, 10/30/50, 0.8/1/1.2, 0.01)", s.k0, s.k1, s.k2, s.k3);
    for (name, value, default, given) in &p.assumed {
        let _ = writeln!(t, "  {name:<18} {value} {}", if *given { format!("(given; assumed default {default})") } else { format!("(assumed; default {default})") });
    }
    let _ = writeln!(
        t,
        "  run                from ψ = {}° (θ = {}°, v1 = {} m/s) for {} s, controller every {} ms, yaw rate from {}, instruments {}",
        round(r.initial.psi.to_degrees()),
        round(r.initial.theta.to_degrees()),
        r.initial.velocity[0],
        round(r.duration),
        round(r.period * 1e3),
        if s.yaw_rate == YawRateSource::Gyro { "the gyro (7.4)" } else { "the filtered yaw's difference" },
        if r.sensors == SensorSuite::ideal() { "ideal".to_string() } else { format!("Grace's (seed {})", r.seed) }
    );
    if p.current != [0.0; 3] || p.yaw_moment != 0.0 {
        let _ = writeln!(t, "  disturbances       current ({}, {}, {}) m/s, yaw moment {} N·m", p.current[0], p.current[1], p.current[2], p.yaw_moment);
    }
    let e = &o.equilibrium;
    let _ = writeln!(t, "glide (δ = 0)        θ = {:.4}°, V = {:.5} m/s, α = {:.4}°", e.theta.to_degrees(), e.speed, e.alpha.to_degrees());
    let rd: &RelativeDegree = &o.relative_degree;
    let _ = writeln!(
        t,
        "relative degree      L_g h = {} 1/s per rad, L_g L_f h = {:.6} 1/s² per rad: {}",
        rd.lg_h,
        rd.lg_lf_h,
        rd.degree.map_or("none".to_string(), |d| d.to_string())
    );
    let rep = &o.regime;
    let _ = writeln!(t, "regime               {}", regime_line(rep));
    let _ = writeln!(t, "tail saturated       {:.1} % of the controller ticks", 100.0 * rep.saturated_share);
    let _ = writeln!(
        t,
        "yaw error            peak {:.3}°, final {:.4}°, overshoot {}",
        rep.peak_error.to_degrees(),
        rep.final_error.to_degrees(),
        rep.overshoot.map_or("none".to_string(), |v| format!("{:.3}°", v.to_degrees()))
    );
    t
}

/// The report as JSON (keys with units: SI, angles in degrees; docs/output-conventions.md).
#[derive(Serialize)]
struct JsonReport<'a> {
    vehicle: &'static str,
    settings: &'a HeadingSettings,
    m0_kg: f64,
    r_p1_m: f64,
    mw_rw3_kg_m: f64,
    psi0_deg: f64,
    duration_s: f64,
    period_s: f64,
    servo_lag_s: Option<f64>,
    sensors: &'static str,
    seed: u64,
    current_m_s: [f64; 3],
    yaw_moment_n_m: f64,
    /// The unprinted quantities the user left at their defaults.
    assumed: Vec<&'static str>,
    glide: GlideJson,
    relative_degree: &'a RelativeDegree,
    regime: &'a RegimeReport,
}

#[derive(Serialize)]
struct GlideJson {
    theta_deg: f64,
    speed_m_s: f64,
    alpha_deg: f64,
}

impl<'a> JsonReport<'a> {
    fn of(p: &'a Parsed, o: &'a HeadingOutcome) -> Self {
        let r = &p.req;
        JsonReport {
            vehicle: "grace",
            settings: &r.settings,
            m0_kg: r.m0,
            r_p1_m: r.r_p1,
            mw_rw3_kg_m: p.mw_rw3,
            psi0_deg: r.initial.psi.to_degrees(),
            duration_s: r.duration,
            period_s: r.period,
            servo_lag_s: r.servo_lag,
            sensors: if r.sensors == SensorSuite::ideal() { "ideal" } else { "grace" },
            seed: r.seed,
            current_m_s: p.current,
            yaw_moment_n_m: p.yaw_moment,
            assumed: p.assumed.iter().filter(|a| !a.3).map(|a| a.0).collect(),
            glide: GlideJson { theta_deg: o.equilibrium.theta.to_degrees(), speed_m_s: o.equilibrium.speed, alpha_deg: o.equilibrium.alpha.to_degrees() },
            relative_degree: &o.relative_degree,
            regime: &o.regime,
        }
    }
}

/// The report as one CSV row.
fn summary_csv(p: &Parsed, o: &HeadingOutcome) -> String {
    let s = &p.req.settings;
    let rep = &o.regime;
    let (settle, steady, amp, per, at) = match rep.regime {
        Regime::Converged { settling_time, steady_error } | Regime::SteadyOffset { settling_time, steady_error } => (Some(settling_time), Some(steady_error.to_degrees()), None, None, None),
        Regime::LimitCycle { amplitude, period, .. } => (None, None, Some(amplitude.to_degrees()), Some(period), None),
        Regime::Diverged { at, .. } => (None, None, None, None, Some(at)),
        Regime::NotSettled { .. } => (None, None, None, None, None),
    };
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:?}"));
    format!(
        "k0_per_s,k1,k2,k3,epsilon_rad_s,tail_limit_deg,sign,m0_kg,r_p1_m,lg_h,lg_lf_h_per_s2,regime,settling_time_s,steady_error_deg,amplitude_deg,period_s,diverged_at_s,saturated_share,peak_error_deg,final_error_deg\n\
         {:?},{:?},{:?},{:?},{:?},{:?},{},{:?},{:?},{:?},{:?},{},{},{},{},{},{},{:?},{:?},{:?}\n",
        s.k0,
        s.k1,
        s.k2,
        s.k3,
        s.epsilon,
        s.tail_limit.to_degrees(),
        if s.sign == LawSign::Printed { "printed" } else { "opposite" },
        p.req.m0,
        p.req.r_p1,
        o.relative_degree.lg_h,
        o.relative_degree.lg_lf_h,
        rep.regime.name(),
        opt(settle),
        opt(steady),
        opt(amp),
        opt(per),
        opt(at),
        rep.saturated_share,
        rep.peak_error.to_degrees(),
        rep.final_error.to_degrees()
    )
}

/// The telemetry columns after the trajectory's.
pub const TELEMETRY_COLUMNS: [&str; 7] = ["yaw_error_deg", "e_deg", "e_dot_deg_s", "s_rad_s", "gamma_deg", "tail_law_deg", "saturated"];

/// The trajectory (the columns of `simulate`) with the autopilot's telemetry at each tick
/// (empty cells at the final sample, which is not a tick).
pub fn samples_csv(o: &HeadingOutcome) -> String {
    let mut s = String::with_capacity(o.trajectory.samples.len() * 400);
    s.push_str(&TRAJECTORY_COLUMNS.join(","));
    for c in TELEMETRY_COLUMNS {
        s.push(',');
        s.push_str(c);
    }
    s.push('\n');
    let mut k = 0;
    for (smp, yaw_error) in o.trajectory.samples.iter().zip(&o.yaw_error) {
        for (i, v) in trajectory_row(smp).iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            let _ = write!(s, "{v:?}");
        }
        let _ = write!(s, ",{:?}", yaw_error.to_degrees());
        while k < o.ticks.len() && o.ticks[k].t < smp.t {
            k += 1;
        }
        match o.ticks.get(k).filter(|tk| tk.t == smp.t) {
            Some(tk) => {
                let _ = write!(s, ",{:?},{:?},{:?},{:?},{:?},{}", tk.e.to_degrees(), tk.e_dot.to_degrees(), tk.s, tk.gamma.to_degrees(), tk.tail.to_degrees(), u8::from(tk.saturated));
            }
            None => s.push_str(",,,,,,"),
        }
        s.push('\n');
    }
    s
}
