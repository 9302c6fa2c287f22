//! `glidefish sagittal`: Chapter 6 — the sagittal model (6.6)–(6.9), its equilibrium and
//! non-dimensional form, the stability of controller designs on the full closed loop, the
//! observer of §6.3, and closed-loop runs reproducing Figs 6.2–6.6 (in `sagittal/run.rs`).

pub mod run;
pub mod stability;

use std::fmt::Write;

use clap::{Args, Subcommand};
use glidefish::sagittal::observer::ObserverSettings;
use glidefish::sagittal::study::equilibrium::EquilibriumRecord;
use glidefish::sagittal::study::observer::ObserverRecord;
use glidefish::sagittal::{SagittalError, SagittalParams};
use glidefish::units::Dimension;
use nalgebra::Complex;

use super::args::quantity;
use super::steady::print_output;
use crate::error::{CliError, CliResult};
use crate::render::record::{render, Format, Record, Value};

#[derive(Debug, Subcommand)]
pub enum SagittalCmd {
    /// The open-loop equilibrium (V_e, θ_ge, α_e, ω2e) of (6.6)–(6.9), unrounded, beside the
    /// values quoted in §6.2.3, with the scales T_s, ε1, ε2, μ of §6.1.2.
    Equilibrium(EquilibriumArgs),
    /// Closed-loop eigenvalues of the passivity law (6.30) on the FULL model (with and without
    /// the actuator lag) beside the 2×2 block tests of §6.2.2, and the stability boundaries
    /// in K_C, K_Fδ (and K_p for the P law; K_i and K_p for the PI law, whose integrator is a
    /// state of the linearised loop).
    Stability(stability::StabilityArgs),
    /// The observer of §6.3: A0 (exact and as printed), C0, the filter Riccati equation (6.36),
    /// the gain H0 (6.37), observability and the error dynamics.
    Observer(ObserverArgs),
    /// Closed-loop runs (Figs 6.2–6.6, P/PI comparisons) with metrics, CSV and plots.
    Run(Box<run::RunArgs>),
}

pub fn run(c: SagittalCmd) -> CliResult {
    match c {
        SagittalCmd::Equilibrium(a) => print_output(a.format, equilibrium(a)),
        SagittalCmd::Stability(a) => print_output(a.format, stability::stability(a)),
        SagittalCmd::Observer(a) => print_output(a.format, observer(a)),
        SagittalCmd::Run(a) => run::run(*a),
    }
}

/// The model flags shared by the subcommands.
#[derive(Debug, Args, Clone)]
pub struct ModelArgs {
    /// Control-force coefficient K_Fδ of F_s = K_Fδ u_δ V² (6.3): 29.5kg/m/rad as printed in
    /// §6.2.3, or the misplaced-decimal variant 2.95kg/m/rad ("kg/m" is accepted too, u_δ
    /// being in rad). With the printed value the full closed loop is unstable for K_C < 5.75.
    /// [default: 29.5kg/m/rad; `sagittal run` with a figure's --scenario: 2.95kg/m/rad, the
    /// value that reproduces the figure]
    #[arg(long = "k-fd", allow_hyphen_values = true)]
    pub k_fd: Option<String>,
    /// Time constant of the first-order control-surface actuator, e.g. 10ms (0s: ideal).
    #[arg(long, allow_hyphen_values = true, default_value = "10ms")]
    pub actuator_tau: String,
}

/// Parse a K_Fδ value: kg/m/rad, or kg/m (u_δ is in rad).
pub(crate) fn parse_kfd(what: &str, text: &str) -> CliResult<f64> {
    quantity(what, text, Dimension::MASS_PER_LENGTH_PER_RAD).or_else(|e| quantity(what, text, Dimension::MASS_PER_LENGTH).map_err(|_| e))
}

impl ModelArgs {
    /// The K_Fδ values given (a comma-separated list is allowed where the command says so).
    fn k_fd_list(&self) -> CliResult<Vec<f64>> {
        match &self.k_fd {
            Some(text) => text.split(',').map(|p| parse_kfd("--k-fd", p)).collect(),
            None => Ok(vec![SagittalParams::CHAPTER6.k_fd]),
        }
    }

    fn base(&self) -> CliResult<SagittalParams> {
        let tau = quantity("--actuator-tau", &self.actuator_tau, Dimension::TIME)?;
        let p = SagittalParams::CHAPTER6.with_actuator_tau(tau);
        p.validate().map_err(|e| CliError::bad(format!("--actuator-tau: {e}")))?;
        Ok(p)
    }

    /// One model (one K_Fδ).
    pub(crate) fn params(&self) -> CliResult<SagittalParams> {
        self.params_or(None)
    }

    /// One model, with K_Fδ `default` (kg/m/rad) when --k-fd is not given (else as printed).
    pub(crate) fn params_or(&self, default: Option<f64>) -> CliResult<SagittalParams> {
        let k = match (&self.k_fd, default) {
            (None, Some(d)) => vec![d],
            _ => self.k_fd_list()?,
        };
        if k.len() != 1 {
            return Err(CliError::bad(format!("--k-fd: give one value here (got {}: \"{}\")", k.len(), self.k_fd.as_deref().unwrap_or_default())));
        }
        Ok(self.base()?.with_k_fd(k[0]))
    }

    fn params_list(&self) -> CliResult<Vec<SagittalParams>> {
        let base = self.base()?;
        Ok(self.k_fd_list()?.into_iter().map(|k| base.with_k_fd(k)).collect())
    }
}

/// Map a library error: settings are the user's (exit 2), the rest failed computations (1).
pub(crate) fn map_sagittal(e: SagittalError) -> CliError {
    match e {
        SagittalError::InvalidParameter { .. } | SagittalError::InvalidSetting { .. } | SagittalError::Control(_) => CliError::bad(e.to_string()),
        _ => CliError::failed(e.to_string()),
    }
}

/// A table that prints numbers unrounded (shortest round-trip form).
fn full_table(r: &Record) -> String {
    let w = r.fields.iter().map(|(_, l, _)| l.chars().count()).max().unwrap_or(0);
    let mut s = String::new();
    for (_, label, v) in &r.fields {
        let val = match v {
            Value::Num(x) => format!("{x:?}"),
            Value::Int(x) => x.to_string(),
            Value::Bool(b) => if *b { "yes" } else { "no" }.to_string(),
            Value::Text(t) => t.clone(),
            Value::Eigen(ev) => eigen_text(ev),
            Value::Missing => "none".to_string(),
        };
        let _ = writeln!(s, "{label:<w$}  {val}");
    }
    s
}

fn eigen_text(ev: &[Complex<f64>]) -> String {
    ev.iter()
        .map(|z| if z.im.abs() < 1e-12 { format!("{:.6}", z.re) } else { format!("{:.6}{:+.6}i", z.re, z.im) })
        .collect::<Vec<_>>()
        .join(", ")
}

// ---------------------------------------------------------------- equilibrium

/// The open-loop equilibrium of the Chapter 6 model.
#[derive(Debug, Args)]
pub struct EquilibriumArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

fn equilibrium(a: EquilibriumArgs) -> CliResult<String> {
    let p = a.model.params()?;
    let r = Record::of(&EquilibriumRecord::compute(&p).map_err(map_sagittal)?);
    Ok(match a.format {
        Format::Table => full_table(&r),
        f => render(&r, f),
    })
}

/// A non-negative rate in 1/s written with its unit: "0.1/s", "0.1 1/s", "6/min".
pub(crate) fn per_second(what: &str, text: &str) -> CliResult<f64> {
    let v = quantity(what, text, Dimension::PER_TIME)?;
    if v < 0.0 {
        return Err(CliError::bad(format!("{what}: \"{text}\" is negative; give a rate ≥ 0, e.g. 0.1/s")));
    }
    Ok(v)
}

// ---------------------------------------------------------------- observer

/// The observer design of §6.3 at the open-loop equilibrium.
#[derive(Debug, Args)]
pub struct ObserverArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub weights: ObserverWeights,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

/// Q and R of the filter Riccati equation (6.36).
#[derive(Debug, Args, Clone)]
pub struct ObserverWeights {
    /// Diagonal of Q: process-noise intensities of (V, θ_g, α, ω2) in SI,
    /// ((m/s)²/s, rad²/s, rad²/s, (rad/s)²/s), four comma-separated numbers
    /// [default: 1e-3,1e-2,1e-2,1e-1, this project's choice; the dissertation prints no Q].
    #[arg(long, allow_hyphen_values = true)]
    pub observer_q: Option<String>,
    /// R: intensity of the pitch measurement noise (rad²·s) [default: 0.1, the R of §6.3].
    #[arg(long)]
    pub observer_r: Option<f64>,
}

impl ObserverWeights {
    pub(crate) fn settings(&self) -> CliResult<ObserverSettings> {
        let mut s = ObserverSettings::default();
        if let Some(q) = &self.observer_q {
            let v: Vec<f64> = q
                .split(',')
                .map(|p| p.trim().parse::<f64>().map_err(|_| CliError::bad(format!("--observer-q: \"{}\" is not a number", p.trim()))))
                .collect::<CliResult<_>>()?;
            if v.len() != 4 {
                return Err(CliError::bad(format!("--observer-q: give 4 comma-separated numbers (Q's diagonal for V, θ_g, α, ω2); got {}", v.len())));
            }
            s.q = [v[0], v[1], v[2], v[3]];
        }
        if let Some(r) = self.observer_r {
            s.r = r;
        }
        s.validate().map_err(map_sagittal)?;
        Ok(s)
    }
}

fn observer(a: ObserverArgs) -> CliResult<String> {
    let p = a.model.params()?;
    let r = Record::of(&ObserverRecord::compute(&p, &a.weights.settings()?).map_err(map_sagittal)?);
    Ok(match a.format {
        Format::Table => full_table(&r),
        f => render(&r, f),
    })
}
