//! `glidefish sagittal run`: closed-loop runs of the Chapter 6 model with metrics, CSV and
//! figures (Figs 6.2–6.6, P/PI comparisons).

use std::fmt::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use glidefish::control::pid::PiGains;
use glidefish::sagittal::sampled::Fed;
use glidefish::sagittal::simulate::{Feedback, Run, RunSample, RunSettings, SettleBand};
use glidefish::sagittal::study::run::{self as study, ControllerKind, ControllerRun, ControllerSpec, Preset, RunRequest, RunStudy};
use glidefish::units::Dimension;

use super::{map_sagittal, per_second, ModelArgs, ObserverWeights};
use crate::commands::args::quantity;
use crate::error::{CliError, CliResult};
use crate::render::record::Record;
use crate::render::json::{self, Layout};
use crate::render::lines::{stacked, Look, Panel, Series};
use crate::render::record::{csv_header, csv_row, Format};
use crate::render::write_atomic;

/// Preset runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Scenario {
    /// Fig. 6.2: open loop against passivity control (K_C = 2).
    #[value(name = "fig-6.2")]
    Fig62,
    /// Figs 6.3–6.4: passivity control for several K_C (--kc, default 1,2,3,5,10): command and glide angle.
    #[value(name = "fig-6.3-6.4", alias = "fig-6.3", alias = "fig-6.4")]
    Fig6364,
    /// Figs 6.5–6.6: passivity control (K_C = 2, full-state feedback) with noisy pitch (variance 0.1 rad² per sample unless --noise-var) and the observer beside it.
    #[value(name = "fig-6.5-6.6", alias = "fig-6.5", alias = "fig-6.6")]
    Fig6566,
    /// Open loop, passivity (K_C = 2), P and PI side by side.
    #[value(name = "p-pi")]
    PPi,
    /// The controllers of --controllers.
    Custom,
}

/// What the controller is fed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FeedbackArg {
    /// The true speed and glide angle (full-state feedback).
    TrueState,
    /// The observer's estimates (needs the observer; implied --observer).
    Observer,
}

/// Closed-loop runs of the sagittal model (6.6)–(6.9) with the first-order actuator,
/// sampled measurements and the controllers of Chapter 6, from V = 0.2 m/s, θ_g = −35°,
/// α = 1°, ω2 = 0 over 60 s by default (§6.2.3).
///
/// Prints per run: settling time of the glide angle (band: --settle-band, default 2 % of the
/// initial error), overshoot, peak control effort |u_δ|, integrated absolute error
/// ∫|θ_g − θ_ge| dt, the linear verdict of the full closed loop, and with the observer its
/// glide-angle RMS error after --transient. --csv writes every sample of every run (long
/// format, one row per run and time), --plot a figure (.svg, .png or .pdf).
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Preset runs (they set --controllers, --kc, noise and observer defaults).
    #[arg(long, value_enum, default_value = "custom")]
    pub scenario: Scenario,
    /// Controllers for --scenario custom, comma-separated: open, passivity (one run per --kc), p, pi.
    #[arg(long, allow_hyphen_values = true, default_value = "open,passivity")]
    pub controllers: String,
    /// Passivity gains K_C, comma-separated [default: 2; 1,2,3,5,10 for fig-6.3-6.4].
    #[arg(long, allow_hyphen_values = true)]
    pub kc: Option<String>,
    /// P/PI proportional gain K_p (rad of u_δ per rad of glide-angle error).
    #[arg(long, default_value_t = 0.5)]
    pub kp: f64,
    /// PI integral gain K_i, e.g. 0.1/s.
    #[arg(long, allow_hyphen_values = true, default_value = "0.1/s")]
    pub ki: String,
    /// P/PI saturation |u_δ| ≤ u_max, e.g. 45deg.
    #[arg(long, allow_hyphen_values = true, default_value = "45deg")]
    pub u_max: String,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Initial speed.
    #[arg(long, allow_hyphen_values = true, default_value = "0.2m/s")]
    pub v0: String,
    /// Initial glide angle (positive gliding up).
    #[arg(long, allow_hyphen_values = true, default_value = "-35deg")]
    pub theta_g0: String,
    /// Initial angle of attack.
    #[arg(long, allow_hyphen_values = true, default_value = "1deg")]
    pub alpha0: String,
    /// Initial pitch rate.
    #[arg(long = "omega2-0", allow_hyphen_values = true, default_value = "0rad/s")]
    pub omega2_0: String,
    /// Duration.
    #[arg(long, allow_hyphen_values = true, default_value = "60s")]
    pub duration: String,
    /// Sample period of measurement, observer and controller (50 Hz: the robot's rate, §6.4.1).
    #[arg(long, allow_hyphen_values = true, default_value = "20ms")]
    pub sample_period: String,
    /// Variance of the Gaussian noise added to each pitch sample, with its unit: 0.1rad^2 or 0.1deg^2 [default: none; 0.1rad^2 for fig-6.5-6.6].
    #[arg(long, allow_hyphen_values = true)]
    pub noise_var: Option<String>,
    /// Seed of the noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Run the observer of §6.3 beside the controller (implied by fig-6.5-6.6 and --feedback observer).
    #[arg(long)]
    pub observer: bool,
    /// What the controller is fed.
    #[arg(long, value_enum, default_value = "true-state")]
    pub feedback: FeedbackArg,
    #[command(flatten)]
    pub weights: ObserverWeights,
    /// Settling band on |θ_g − θ_ge|: a percentage of the initial error (2%) or an angle (0.25deg).
    #[arg(long, allow_hyphen_values = true, default_value = "2%")]
    pub settle_band: String,
    /// Observer errors are summarised after this time.
    #[arg(long, allow_hyphen_values = true, default_value = "10s")]
    pub transient: String,
    /// Write every sample of every run to this CSV file, e.g. fig62.csv (`--csv` is an old name of it).
    #[arg(long = "out", alias = "csv", value_name = "FILE.csv", value_parser = crate::render::paths::csv_arg)]
    pub csv: Option<PathBuf>,
    /// Write a figure (.svg, .png or .pdf), e.g. fig62.svg.
    #[arg(long, value_parser = crate::render::paths::figure_arg)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub figure: crate::cli::FigureArgs,
    /// Format of the metrics printed on standard output.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

/// A variance with its unit (0.1rad^2, 0.1deg^2, 0.1rad²), returned as a standard deviation in rad.
fn noise_std(text: &str) -> CliResult<f64> {
    let v = quantity("--noise-var", text, Dimension::ANGLE_SQUARED)?;
    if v < 0.0 {
        return Err(CliError::bad(format!("--noise-var: \"{text}\" is negative; a variance is ≥ 0, e.g. 0.1rad^2")));
    }
    Ok(v.sqrt())
}

fn settle_band(text: &str) -> CliResult<SettleBand> {
    let t = text.trim();
    if let Some(p) = t.strip_suffix('%') {
        let v: f64 = p.trim().parse().map_err(|_| CliError::bad(format!("--settle-band: \"{text}\" is not a percentage")))?;
        if !(v > 0.0 && v.is_finite()) {
            return Err(CliError::bad(format!("--settle-band: {v}% must be positive")));
        }
        return Ok(SettleBand::Relative(v / 100.0));
    }
    let b = quantity("--settle-band", t, Dimension::ANGLE)?;
    if !(b > 0.0) {
        return Err(CliError::bad("--settle-band: the band must be positive"));
    }
    Ok(SettleBand::Absolute(b))
}

impl Scenario {
    fn preset(self) -> Preset {
        match self {
            Scenario::Fig62 => Preset::Fig62,
            Scenario::Fig6364 => Preset::Fig6364,
            Scenario::Fig6566 => Preset::Fig6566,
            Scenario::PPi => Preset::PPi,
            Scenario::Custom => Preset::Custom,
        }
    }
}

/// The controllers of the run: the preset's, or --controllers for a custom run.
fn controllers(a: &RunArgs, preset: Preset) -> CliResult<Vec<ControllerSpec>> {
    let mut kinds = Vec::new();
    if preset == Preset::Custom {
        for name in a.controllers.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            match ControllerKind::from_name(name) {
                Some(k) => kinds.push(k),
                None => return Err(CliError::bad(format!("--controllers: unknown controller \"{name}\" (allowed: open, passivity, p, pi)"))),
            }
        }
        if kinds.is_empty() {
            return Err(CliError::bad("--controllers: name at least one of open, passivity, p, pi"));
        }
    }
    let kcs = match &a.kc {
        Some(t) if preset.uses_k_c(&kinds) => Some(
            t.split(',')
                .map(|p| {
                    p.trim().parse::<f64>().ok().filter(|v| v.is_finite() && *v > 0.0).ok_or_else(|| CliError::bad(format!("--kc: \"{}\" is not a positive number", p.trim())))
                })
                .collect::<CliResult<Vec<f64>>>()?,
        ),
        _ => None,
    };
    Ok(preset.controllers(kcs.as_deref(), &kinds))
}

/// The request the arguments describe.
fn request(a: &RunArgs) -> CliResult<RunRequest> {
    let preset = a.scenario.preset();
    // a preset named after a figure reproduces it: its K_Fδ unless --k-fd is given
    let mut req = RunRequest::preset(preset, a.model.params_or(preset.figure_k_fd())?);
    req.controllers = controllers(a, preset)?;
    req.gains = PiGains { k_p: a.kp, k_i: per_second("--ki", &a.ki)?, u_max: quantity("--u-max", &a.u_max, Dimension::ANGLE)? };
    req.gains.validate().map_err(|e| CliError::bad(e.to_string()))?;
    let s = &mut req.settings;
    s.initial = [
        quantity("--v0", &a.v0, Dimension::SPEED)?,
        quantity("--theta-g0", &a.theta_g0, Dimension::ANGLE)?,
        quantity("--alpha0", &a.alpha0, Dimension::ANGLE)?,
        quantity("--omega2-0", &a.omega2_0, Dimension::ANGULAR_RATE)?,
    ];
    s.duration = quantity("--duration", &a.duration, Dimension::TIME)?;
    s.sample_period = quantity("--sample-period", &a.sample_period, Dimension::TIME)?;
    s.transient = quantity("--transient", &a.transient, Dimension::TIME)?;
    s.settle_band = settle_band(&a.settle_band)?;
    s.seed = a.seed;
    if let Some(t) = &a.noise_var {
        s.noise_std = noise_std(t)?;
    }
    s.feedback = match a.feedback {
        FeedbackArg::TrueState => Feedback::TrueState,
        FeedbackArg::Observer => Feedback::Observer,
    };
    let with_observer = a.observer || preset.with_observer() || s.feedback == Feedback::Observer;
    if with_observer {
        s.observer = Some(a.weights.settings()?);
    } else if a.weights.observer_q.is_some() || a.weights.observer_r.is_some() {
        return Err(CliError::bad("--observer-q/--observer-r need the observer: add --observer"));
    }
    s.validate().map_err(map_sagittal)?;
    Ok(req)
}

pub fn run(a: RunArgs) -> CliResult {
    crate::commands::steady::print_output(a.format, execute(a))
}

/// Run the scenario, write its --csv and --plot files, and return the metrics in --format
/// (what `run` prints). The runs
/// themselves are [`glidefish::sagittal::study::run::run`].
pub fn execute(a: RunArgs) -> CliResult<String> {
    let req = request(&a)?;
    if let Some(path) = &a.plot {
        crate::render::check_figure_path(path)?;
    }
    let st = study::run(&req).map_err(map_sagittal)?;
    for r in &st.runs {
        if let Some(n) = note(&st, r) {
            eprintln!("{n}");
        }
    }
    let records = st.records();
    let out = match a.format {
        Format::Table => table(&st),
        Format::Json => json::to_string(&records, Layout::Records) + "\n",
        Format::Csv => {
            let rows: Vec<_> = records.iter().map(Record::of_row).collect();
            let mut t = csv_header(&rows[0]) + "\n";
            for r in &rows {
                t += &csv_row(r);
                t.push('\n');
            }
            t
        }
    };
    if let Some(path) = &a.csv {
        write_atomic(path, samples_csv(&st.runs).as_bytes())?;
    }
    if let Some(path) = &a.plot {
        figure(path, &st).map_err(CliError::failed)?;
    }
    Ok(out)
}

/// A note on a run whose linear loop is unstable (continuous, or as sampled).
pub fn note(st: &RunStudy, r: &ControllerRun) -> Option<String> {
    let (lin, p, s) = (&r.linear, &st.params, &st.settings);
    let name = &r.run.controller;
    if !lin.stable {
        let ab = lin.abscissa;
        let hint = match r.spec {
            ControllerSpec::Passivity(_) if (p.k_fd - 29.5).abs() < 1e-9 => "; the K_Fδ = 2.95 variant (--k-fd 2.95kg/m/rad) makes K_C ∈ (1, 10) stable",
            ControllerSpec::Pi if st.gains.k_i > 0.0 => "; see `glidefish sagittal stability --kp K_p --ki K_i` for the K_i and K_p boundaries",
            _ => "",
        };
        Some(format!("note: {name} with K_Fδ = {} kg/m/rad: the full closed loop is not locally stable (largest Re λ = {ab:.4} 1/s){hint}", p.k_fd))
    } else if !lin.sampled_stable {
        Some(format!(
            "note: {name} with K_Fδ = {} kg/m/rad: the continuous loop is stable, but sampled every {} s{} it is not (spectral radius {:.6}, ln ρ/T = {:.4} 1/s); see `glidefish sagittal stability --sample-period`",
            p.k_fd,
            s.sample_period,
            if st.fed != Fed::TrueState { " with observer feedback" } else { "" },
            lin.sampled_radius,
            lin.sampled_rate
        ))
    } else {
        None
    }
}

/// The metrics table of `sagittal run` for people.
pub fn table(st: &RunStudy) -> String {
    let (scenario, p, eq, s) = (st.preset.name(), &st.params, &st.equilibrium, &st.settings);
    let mut t = String::new();
    let band = match s.settle_band {
        SettleBand::Relative(r) => format!("{}% of the initial error", r * 100.0),
        SettleBand::Absolute(b) => format!("{:.4}°", b.to_degrees()),
    };
    let _ = writeln!(
        t,
        "scenario {scenario}: K_Fδ = {} kg/m/rad, actuator τ = {} s; from V = {} m/s, θ_g = {:.4}°, α = {:.4}°, ω2 = {} rad/s for {} s, samples every {} s",
        p.k_fd,
        p.actuator_tau,
        s.initial[0],
        s.initial[1].to_degrees(),
        s.initial[2].to_degrees(),
        s.initial[3],
        s.duration,
        s.sample_period
    );
    let _ = writeln!(
        t,
        "equilibrium θ_ge = {:.6}°; settling band: |θ_g − θ_ge| ≤ {band}; pitch noise σ = {:.6}° (variance {:.6} rad²), feedback: {}",
        eq.x[1].to_degrees(),
        s.noise_std.to_degrees(),
        s.noise_std * s.noise_std,
        if s.feedback == Feedback::Observer { "observer estimate" } else { "true state" }
    );
    let obs = st.runs.iter().any(|r| r.run.observer_metrics.is_some());
    let _ = write!(t, "{:<30} {:>11} {:>10} {:>9} {:>11} {:>11} {:>13} {:>13}", "controller", "settle (s)", "overshoot", "(%)", "peak u (°)", "IAE (°·s)", "linear loop", "sampled loop");
    if obs {
        let _ = write!(t, " {:>16} {:>14}", "obs. RMS θ_g (°)", "obs. max (°)");
    }
    t.push('\n');
    for ControllerRun { run: r, linear: lin, .. } in &st.runs {
        let m = &r.metrics;
        let settle = m.settling_time.map_or("not settled".to_string(), |v| format!("{v:.3}"));
        let verdict = if lin.stable { "stable" } else { "UNSTABLE" };
        let sampled_verdict = if lin.sampled_stable { "stable" } else { "UNSTABLE" };
        let _ = write!(
            t,
            "{:<30} {:>11} {:>9.3}° {:>9.2} {:>11.4} {:>11.3} {:>13} {:>13}",
            r.controller,
            settle,
            m.overshoot.to_degrees(),
            m.overshoot_percent,
            m.peak_command.to_degrees(),
            m.iae.to_degrees(),
            verdict,
            sampled_verdict
        );
        if let Some(o) = &r.observer_metrics {
            let _ = write!(t, " {:>16.5} {:>14.5}", o.rms_glide_angle.to_degrees(), o.max_glide_angle.to_degrees());
        }
        t.push('\n');
    }
    if obs {
        let _ = writeln!(t, "observer errors over t ≥ {} s", s.transient);
    }
    t
}

/// Every sample of every run, long format (`--csv`).
pub fn samples_csv(runs: &[ControllerRun]) -> String {
    let mut t = String::from(
        "run,controller,t_s,V_m_s,theta_g_deg,alpha_deg,omega2_deg_s,pitch_deg,u_command_deg,u_actuator_deg,pitch_measured_deg,V_est_m_s,theta_g_est_deg,alpha_est_deg,omega2_est_deg_s\n",
    );
    for (i, r) in runs.iter().map(|r| &r.run).enumerate() {
        let name = if r.controller.contains(',') { format!("\"{}\"", r.controller) } else { r.controller.clone() };
        for smp in &r.samples {
            let x = smp.x;
            let _ = write!(
                t,
                "{i},{name},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
                smp.t,
                x[0],
                x[1].to_degrees(),
                x[2].to_degrees(),
                x[3].to_degrees(),
                (x[1] + x[2]).to_degrees(),
                smp.u_command.to_degrees(),
                smp.u_actual.to_degrees(),
                smp.pitch_measured.to_degrees()
            );
            match smp.estimate {
                Some(e) => {
                    let _ = writeln!(t, ",{:?},{:?},{:?},{:?}", e[0], e[1].to_degrees(), e[2].to_degrees(), e[3].to_degrees());
                }
                None => t.push_str(",,,,\n"),
            }
        }
    }
    t
}

/// The figure of the runs (`--plot`): pitch (with noise), glide angle and command.
pub fn figure(path: &std::path::Path, st: &RunStudy) -> Result<(), String> {
    let (scenario, p, eq, s): (_, _, _, &RunSettings) = (st.preset.name(), &st.params, &st.equilibrium, &st.settings);
    let series = |r: &Run, f: &dyn Fn(&RunSample) -> f64| r.samples.iter().map(|x| (x.t, f(x))).collect::<Vec<_>>();
    let mut glide = Panel { y_label: "glide angle θ_g (deg)".into(), series: Vec::new() };
    let mut command = Panel { y_label: "u_δ command (deg)".into(), series: Vec::new() };
    let mut pitch = Panel { y_label: "pitch θ (deg)".into(), series: Vec::new() };
    for r in st.runs.iter().map(|r| &r.run) {
        glide.series.push(Series { label: format!("{} (true)", r.controller), points: series(r, &|x| x.x[1].to_degrees()) });
        if r.observer_metrics.is_some() {
            glide.series.push(Series { label: format!("{} (observer estimate)", r.controller), points: series(r, &|x| x.estimate.map_or(f64::NAN, |e| e[1].to_degrees())) });
        }
        command.series.push(Series { label: r.controller.clone(), points: series(r, &|x| x.u_command.to_degrees()) });
        if s.noise_std > 0.0 {
            pitch.series.push(Series { label: format!("{} measured", r.controller), points: series(r, &|x| x.pitch_measured.to_degrees()) });
            pitch.series.push(Series { label: format!("{} true", r.controller), points: series(r, &|x| (x.x[1] + x.x[2]).to_degrees()) });
        }
    }
    // the reference line first, so that the runs are drawn over it once they settle on it
    glide.series.insert(0, Series { label: "equilibrium θ_ge".into(), points: vec![(0.0, eq.x[1].to_degrees()), (s.duration, eq.x[1].to_degrees())] });
    let mut panels = Vec::new();
    if s.noise_std > 0.0 {
        panels.push(pitch);
    }
    panels.push(glide);
    panels.push(command);
    let title = format!("sagittal {scenario}: K_Fδ = {} kg/m/rad, τ = {} s, samples every {} s", p.k_fd, p.actuator_tau, s.sample_period);
    stacked(path, &title, "t (s)", Look::TimeHistory { t_end: s.duration }, &panels)
}
