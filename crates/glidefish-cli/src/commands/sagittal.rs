//! `glidefish sagittal`: Chapter 6 — the sagittal model (6.6)–(6.9), its equilibrium and
//! non-dimensional form, the stability of controller designs on the full closed loop, the
//! observer of §6.3, and closed-loop runs reproducing Figs 6.2–6.6 (in `sagittal/run.rs`).

pub mod run;

use std::fmt::Write;

use clap::{Args, Subcommand};
use glidefish::lti::eigenvalues;
use glidefish::sagittal::closed_loop::{analyse, kc_boundaries, passivity_design, kfd_boundaries, kp_boundaries, Boundary, ClosedLoopAnalysis, Criterion};
use glidefish::control::pid::PiGains;
use glidefish::sagittal::nondim::printed_jacobian_632;
use glidefish::sagittal::pi_loop::{self, PiLoopAnalysis};
use glidefish::sagittal::sampled::{self, SampledLoop};
use glidefish::stability::Stability;
use glidefish::sagittal::observer::{design, ObserverDesign, ObserverSettings, C0};
use glidefish::sagittal::{Equilibrium, SagittalError, SagittalModel, SagittalParams, Scaling};
use glidefish::units::Dimension;
use nalgebra::{Complex, DMatrix, SMatrix};

use super::args::quantity;
use super::steady::print_output;
use crate::error::{CliError, CliResult};
use crate::render::json;
use crate::render::record::{csv_header, csv_row, render, Format, Record, Value};

#[derive(Debug, Subcommand)]
pub enum SagittalCmd {
    /// The open-loop equilibrium (V_e, θ_ge, α_e, ω2e) of (6.6)–(6.9), unrounded, beside the
    /// values quoted in §6.2.3, with the scales T_s, ε1, ε2, μ of §6.1.2.
    Equilibrium(EquilibriumArgs),
    /// Closed-loop eigenvalues of the passivity law (6.30) on the FULL model (with and without
    /// the actuator lag) beside the 2×2 block tests of §6.2.2, and the stability boundaries
    /// in K_C, K_Fδ (and K_p for the P law; K_i and K_p for the PI law, whose integrator is a
    /// state of the linearised loop).
    Stability(StabilityArgs),
    /// The observer of §6.3: A0 (exact and as printed), C0, the filter Riccati equation (6.36),
    /// the gain H0 (6.37), observability and the error dynamics.
    Observer(ObserverArgs),
    /// Closed-loop runs (Figs 6.2–6.6, P/PI comparisons) with metrics, CSV and plots.
    Run(run::RunArgs),
}

pub fn run(c: SagittalCmd) -> CliResult {
    match c {
        SagittalCmd::Equilibrium(a) => print_output(a.format, equilibrium(a)),
        SagittalCmd::Stability(a) => print_output(a.format, stability(a)),
        SagittalCmd::Observer(a) => print_output(a.format, observer(a)),
        SagittalCmd::Run(a) => run::run(a),
    }
}

/// The model flags shared by the subcommands.
#[derive(Debug, Args, Clone)]
pub struct ModelArgs {
    /// Control-force coefficient K_Fδ of F_s = K_Fδ u_δ V² (6.3): 29.5kg/m/rad as printed in
    /// §6.2.3, or the misplaced-decimal variant 2.95kg/m/rad ("kg/m" is accepted too, u_δ
    /// being in rad). With the printed value the full closed loop is unstable for K_C < 5.75.
    #[arg(long = "k-fd", allow_hyphen_values = true, default_value = "29.5kg/m/rad")]
    pub k_fd: String,
    /// Time constant of the first-order control-surface actuator, e.g. 10ms (0s: ideal).
    #[arg(long, allow_hyphen_values = true, default_value = "10ms")]
    pub actuator_tau: String,
}

/// Parse a K_Fδ value: kg/m/rad, or kg/m (u_δ is in rad).
pub(crate) fn parse_kfd(what: &str, text: &str) -> CliResult<f64> {
    quantity(what, text, Dimension::MassPerLengthPerRad).or_else(|e| quantity(what, text, Dimension::MassPerLength).map_err(|_| e))
}

impl ModelArgs {
    /// The K_Fδ values given (a comma-separated list is allowed where the command says so).
    fn k_fd_list(&self) -> CliResult<Vec<f64>> {
        self.k_fd.split(',').map(|p| parse_kfd("--k-fd", p)).collect()
    }

    fn base(&self) -> CliResult<SagittalParams> {
        let tau = quantity("--actuator-tau", &self.actuator_tau, Dimension::Time)?;
        let p = SagittalParams::CHAPTER6.with_actuator_tau(tau);
        p.validate().map_err(|e| CliError::bad(format!("--actuator-tau: {e}")))?;
        Ok(p)
    }

    /// One model (one K_Fδ).
    pub(crate) fn params(&self) -> CliResult<SagittalParams> {
        let k = self.k_fd_list()?;
        if k.len() != 1 {
            return Err(CliError::bad(format!("--k-fd: give one value here (got {}: \"{}\")", k.len(), self.k_fd)));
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

pub(crate) fn solve(p: &SagittalParams) -> CliResult<(SagittalModel, Equilibrium)> {
    let m = SagittalModel::new(*p).map_err(map_sagittal)?;
    let eq = m.equilibrium().map_err(map_sagittal)?;
    Ok((m, eq))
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

/// The first fields of a row of `stability`: the model and the law.
fn law_record(p: &SagittalParams, law: &str) -> Record {
    let mut r = Record::new();
    r.num("k_fd_kg_m_rad", "K_Fδ (kg/m/rad)", p.k_fd);
    r.num("actuator_tau_s", "actuator τ (s)", p.actuator_tau);
    r.text("law", "law", law);
    r
}

fn params_record(r: &mut Record, p: &SagittalParams) {
    r.num("k_fd_kg_m_rad", "K_Fδ (kg/m/rad)", p.k_fd);
    r.num("actuator_tau_s", "actuator time constant (s)", p.actuator_tau);
    r.num("m0_kg", "excess mass m0 (kg)", p.m0);
    r.num("g_m_s2", "gravity g (m/s²)", p.g);
}

fn equilibrium(a: EquilibriumArgs) -> CliResult<String> {
    let p = a.model.params()?;
    let (m, eq) = solve(&p)?;
    let s = Scaling::new(&m, &eq);
    let (a0, _) = m.linearise(&eq.x, 0.0);
    let ev = eigenvalues(&DMatrix::from_fn(4, 4, |i, j| a0[(i, j)])).map_err(|e| CliError::failed(e.to_string()))?;
    let mut r = Record::new();
    params_record(&mut r, &p);
    r.num("V_e_m_s", "speed V_e (m/s)", eq.x[0]);
    r.num("theta_ge_deg", "glide angle θ_ge (deg)", eq.x[1].to_degrees());
    r.num("alpha_e_deg", "angle of attack α_e (deg)", eq.x[2].to_degrees());
    r.num("omega2e_rad_s", "pitch rate ω2e (rad/s)", eq.x[3]);
    r.num("pitch_e_deg", "pitch θ_e = θ_ge + α_e (deg)", eq.pitch().to_degrees());
    r.num("theta_ge_rad", "glide angle θ_ge (rad)", eq.x[1]);
    r.num("alpha_e_rad", "angle of attack α_e (rad)", eq.x[2]);
    r.num("quoted_V_e_m_s", "quoted in §6.2.3: V_e (m/s)", 0.24);
    r.num("quoted_theta_ge_deg", "quoted in §6.2.3: θ_ge (deg)", -22.5);
    r.num("quoted_alpha_e_deg", "quoted in §6.2.3: α_e (deg)", 1.52);
    r.num("K_De_kg_m", "K_De = K_D0 + K_D α_e² (kg/m)", eq.k_de);
    r.num("K_Le_kg_m", "K_Le = K_L0 + K_L α_e (kg/m)", eq.k_le);
    r.num("T_s_s", "time scale T_s = m/(K_De V_e) (s)", s.t_s);
    r.num("eps1", "ε1 = K_q/(K_M T_s)", s.eps1);
    r.num("eps2", "ε2 = −J2/(K_q V_e² T_s)", s.eps2);
    r.num("mu", "μ = max(ε1, ε2)", s.mu);
    r.eigen("eigenvalues_open_loop", "open-loop eigenvalues (1/s)", &ev);
    r.flag("stable", "open loop locally stable", ev.iter().all(|z| z.re < 0.0));
    r.int("iterations", "Newton iterations", eq.newton.iterations as u64);
    r.num("residual_norm", "residual ‖f‖∞", eq.newton.residual_norm);
    Ok(match a.format {
        Format::Table => full_table(&r),
        f => render(&r, f),
    })
}

// ---------------------------------------------------------------- stability

/// Stability of the passivity law (6.30) on the full closed loop.
///
/// For each K_Fδ (a comma-separated list is allowed) and each K_C: the eigenvalues of the
/// full closed loop with the actuator (5 states) and without it (4 states), the two 2×2
/// block tests of §6.2.2, the verdicts side by side, and whether the block argument
/// misleads (blocks Hurwitz, full loop not). Then the stability boundaries in K_C (over
/// --kc-range), in K_Fδ at each K_C (over --kfd-range), and optionally the P law (--kp)
/// and the PI law (--ki; plant, actuator and integrator: 6 states).
#[derive(Debug, Args)]
pub struct StabilityArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Passivity gains K_C (dimensionless), comma-separated.
    #[arg(long, allow_hyphen_values = true, default_value = "1,2,3,5,10")]
    pub kc: String,
    /// Range searched for the K_C boundary, FROM..TO (log-spaced scan, then bisection).
    #[arg(long, allow_hyphen_values = true, default_value = "0.01..1000")]
    pub kc_range: String,
    /// Range searched for the K_Fδ boundary at each K_C, FROM..TO with units.
    #[arg(long, allow_hyphen_values = true, default_value = "0.1kg/m/rad..300kg/m/rad")]
    pub kfd_range: String,
    /// Also analyse the P law u_δ = −K_p(θ_g − θ_ge) at these K_p (rad/rad), comma-separated,
    /// and search its K_p boundary over 0.01..100.
    #[arg(long, allow_hyphen_values = true)]
    pub kp: Option<String>,
    /// Also analyse the PI law u_δ = −K_p e − K_i∫e dt (e = θ_g − θ_ge; the integrator is a
    /// state of the loop) at these K_i, e.g. 0.05/s,0.1/s, for every --kp (default K_p 0.5);
    /// each PI row carries its K_i boundary (over --ki-range) and K_p boundary (0.01..100).
    #[arg(long, allow_hyphen_values = true)]
    pub ki: Option<String>,
    /// Range searched for the K_i boundary, FROM..TO in 1/s (log-spaced scan, then bisection).
    #[arg(long, allow_hyphen_values = true, default_value = "0.001/s..100/s")]
    pub ki_range: String,
    /// Also analyse the loop as `sagittal run` samples it, at this period (e.g. 20ms for
    /// 50 Hz): the exact one-period map (zero-order hold, the controllers' discrete updates),
    /// its spectral radius and verdict, and the boundaries in K_C, K_p and K_i at this period
    /// [default: the continuous loop only].
    #[arg(long, allow_hyphen_values = true)]
    pub sample_period: Option<String>,
    /// What the sampled law is fed (with --sample-period): the true state, or the estimate of
    /// the observer of §6.3, whose own sampled dynamics then enter the one-period map.
    #[arg(long, value_enum, default_value = "true-state")]
    pub feedback: run::FeedbackArg,
    #[command(flatten)]
    pub weights: ObserverWeights,
    /// Points of the scan before bisection.
    #[arg(long, default_value_t = 120)]
    pub scan_points: usize,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

/// A rate in 1/s written with its unit, "0.1/s" or "0.1 1/s" (≥ 0).
pub(crate) fn per_second(what: &str, text: &str) -> CliResult<f64> {
    let t = text.trim();
    let num = t.strip_suffix("/s").ok_or_else(|| CliError::bad(format!("{what}: \"{text}\" needs its unit 1/s, e.g. 0.1/s")))?;
    let num = num.trim_end();
    let num = num.strip_suffix(" 1").unwrap_or(num);
    num.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v >= 0.0)
        .ok_or_else(|| CliError::bad(format!("{what}: \"{text}\" is not a non-negative number per second")))
}

/// Integral gains for the PI analysis: positive rates in 1/s, comma-separated.
fn integral_gains(what: &str, text: &str) -> CliResult<Vec<f64>> {
    text.split(',')
        .map(|p| {
            let k = per_second(what, p)?;
            if k > 0.0 {
                Ok(k)
            } else {
                Err(CliError::bad(format!("{what}: \"{}\" must be positive (K_i = 0 is the P law: use --kp)", p.trim())))
            }
        })
        .collect()
}

fn numbers(what: &str, text: &str) -> CliResult<Vec<f64>> {
    text.split(',')
        .map(|p| {
            let p = p.trim();
            p.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .ok_or_else(|| CliError::bad(format!("{what}: \"{p}\" is not a positive number")))
        })
        .collect()
}

fn span(what: &str, text: &str, parse: impl Fn(&str) -> CliResult<f64>) -> CliResult<(f64, f64)> {
    let (a, b) = text.split_once("..").ok_or_else(|| CliError::bad(format!("{what}: \"{text}\" is not FROM..TO")))?;
    let (a, b) = (parse(a.trim())?, parse(b.trim())?);
    if !(a > 0.0 && b > a && b.is_finite()) {
        return Err(CliError::bad(format!("{what}: need 0 < FROM < TO (got {a}..{b})")));
    }
    Ok((a, b))
}

fn boundary_text(b: &[Boundary]) -> String {
    if b.is_empty() {
        return "none".into();
    }
    b.iter()
        .map(|x| format!("{:.6} (stable {})", x.value, if x.stable_above { "above" } else { "below" }))
        .collect::<Vec<_>>()
        .join("; ")
}

/// Boundaries as one text cell ("value:stable_above;…"), so that CSV keeps one row per K_C.
fn boundary_values(b: &[Boundary]) -> Value {
    Value::Text(b.iter().map(|x| format!("{:?}:{}", x.value, if x.stable_above { "stable_above" } else { "stable_below" })).collect::<Vec<_>>().join(";"))
}

fn full_loop_record(r: &mut Record, with: &Stability, without: &Stability) {
    r.flag("stable_with_actuator", "full closed loop with actuator: stable", with.stable);
    r.num("abscissa_with_actuator_1_s", "  largest Re λ (1/s)", with.spectral_abscissa);
    r.eigen("eig_with_actuator", "  eigenvalues (1/s)", &with.eigenvalues);
    r.flag("stable_without_actuator", "full closed loop, ideal actuator: stable", without.stable);
    r.num("abscissa_without_actuator_1_s", "  largest Re λ (1/s)", without.spectral_abscissa);
    r.eigen("eig_without_actuator", "  eigenvalues (1/s)", &without.eigenvalues);
}

fn analysis_record(r: &mut Record, a: &ClosedLoopAnalysis) {
    full_loop_record(r, &a.with_actuator, &a.without_actuator);
    match &a.blocks {
        Some(b) => {
            r.flag("fast_block_hurwitz", "block test A22 (fast α, ω2): Hurwitz", b.fast.stable);
            r.eigen("eig_fast_block", "  eigenvalues /T_s (1/s)", &b.fast.eigenvalues);
            r.flag("slow_block_hurwitz", "block test A11 − A12 A22⁻¹ A21 (slow V, θ_g): Hurwitz", b.slow.stable);
            r.eigen("eig_slow_block", "  eigenvalues /T_s (1/s)", &b.slow.eigenvalues);
        }
        None => {
            r.text("fast_block_hurwitz", "block test A22", "singular");
        }
    }
    r.flag("blocks_hurwitz", "§6.2.2 block argument says stable", a.blocks_hurwitz());
    r.flag("block_argument_misleads", "block argument says stable, full loop is not", a.block_argument_misleads());
}

/// A PI row: the same keys as a P row; the block tests of §6.2.2 concern the 4-state
/// memoryless loop and are "n/a" here.
fn pi_analysis_record(r: &mut Record, a: &PiLoopAnalysis) {
    full_loop_record(r, &a.with_actuator, &a.without_actuator);
    const NA: &str = "n/a (integrator state)";
    r.text("fast_block_hurwitz", "block test A22 (fast α, ω2)", NA);
    r.eigen("eig_fast_block", "  eigenvalues /T_s (1/s)", &[]);
    r.text("slow_block_hurwitz", "block test A11 − A12 A22⁻¹ A21 (slow V, θ_g)", NA);
    r.eigen("eig_slow_block", "  eigenvalues /T_s (1/s)", &[]);
    r.text("blocks_hurwitz", "§6.2.2 block argument says stable", NA);
    r.text("block_argument_misleads", "block argument says stable, full loop is not", NA);
}

/// The sampled loop's verdict (columns added with --sample-period).
fn sampled_record(r: &mut Record, s: &SampledLoop) {
    r.num("sample_period_s", "sample period T (s)", s.period);
    r.text("sampled_feedback", "sampled law fed", if s.states.contains(&"theta_g_hat") { "observer estimate" } else { "true state" });
    r.flag("sampled_stable", "sampled loop (ZOH, discrete controller): stable", s.stable);
    r.num("sampled_spectral_radius", "  spectral radius ρ of the one-period map", s.spectral_radius);
    r.num("sampled_max_rate_1_s", "  ln ρ / T (1/s)", s.max_rate);
    r.eigen("eig_sampled", "  eigenvalues z of the one-period map", &s.eigenvalues);
    r.eigen("sampled_rates_1_s", "  equivalent rates ln z / T (1/s)", &s.rates);
}

fn sampled_text(s: &SampledLoop) -> String {
    format!(
        "sampled at T = {} s{}: {} (ρ = {:.9}, ln ρ/T = {:.6} 1/s); ln z/T: {}",
        s.period,
        if s.states.contains(&"theta_g_hat") { ", observer feedback" } else { "" },
        if s.stable { "stable" } else { "UNSTABLE" },
        s.spectral_radius,
        s.max_rate,
        eigen_text(&s.rates)
    )
}

/// The boundaries every P and PI row carries: in K_i at the row's K_p, in K_p at the row's
/// K_i (for a P row, the P law's own K_p boundary).
fn gain_boundaries(r: &mut Record, ki_b: &[Boundary], kp_b: &[Boundary]) {
    r.fields.push(("ki_boundaries_1_s".into(), "K_i boundaries at this K_p (1/s)".into(), boundary_values(ki_b)));
    r.fields.push(("kp_boundaries".into(), "K_p boundaries at this K_i".into(), boundary_values(kp_b)));
}

/// The sampled loop's boundaries on a P or PI row.
fn sampled_boundaries(r: &mut Record, ki_b: &[Boundary], kp_b: &[Boundary]) {
    r.fields.push(("ki_boundaries_sampled_1_s".into(), "K_i boundaries at this K_p, sampled loop (1/s)".into(), boundary_values(ki_b)));
    r.fields.push(("kp_boundaries_sampled".into(), "K_p boundaries at this K_i, sampled loop".into(), boundary_values(kp_b)));
}

fn stability(a: StabilityArgs) -> CliResult<String> {
    let params = a.model.params_list()?;
    let kcs = numbers("--kc", &a.kc)?;
    let (kc_lo, kc_hi) = span("--kc-range", &a.kc_range, |t| numbers("--kc-range", t).map(|v| v[0]))?;
    let (kfd_lo, kfd_hi) = span("--kfd-range", &a.kfd_range, |t| parse_kfd("--kfd-range", t))?;
    let kps = a.kp.as_deref().map(|t| numbers("--kp", t)).transpose()?;
    let kis = a.ki.as_deref().map(|t| integral_gains("--ki", t)).transpose()?;
    let (ki_lo, ki_hi) = span("--ki-range", &a.ki_range, |t| per_second("--ki-range", t))?;
    if a.scan_points < 2 || a.scan_points > 100_000 {
        return Err(CliError::bad(format!("--scan-points: {} is outside 2..100000", a.scan_points)));
    }
    let period = match &a.sample_period {
        Some(t) => {
            let v = quantity("--sample-period", t, Dimension::Time)?;
            if !(v > 0.0 && v.is_finite()) {
                return Err(CliError::bad(format!("--sample-period: \"{t}\" must be a positive time, e.g. 20ms")));
            }
            Some(v)
        }
        None => None,
    };
    let fed = match a.feedback {
        run::FeedbackArg::Observer if period.is_none() => {
            return Err(CliError::bad("--feedback observer: needs --sample-period (the observer's sampled dynamics are analysed in the sampled loop; the continuous analysis is for true-state feedback)"))
        }
        run::FeedbackArg::Observer => sampled::Fed::Observer(a.weights.settings()?),
        run::FeedbackArg::TrueState if a.weights.observer_q.is_some() || a.weights.observer_r.is_some() => {
            return Err(CliError::bad("--observer-q/--observer-r need --feedback observer"))
        }
        run::FeedbackArg::TrueState => sampled::Fed::TrueState,
    };
    let fed_text = if fed == sampled::Fed::TrueState { "" } else { ", observer feedback" };
    let n = a.scan_points;
    let mut rows: Vec<Record> = Vec::new();
    let mut table = String::new();
    let mut summaries: Vec<Record> = Vec::new();
    for p in &params {
        let (m, eq) = solve(p)?;
        let sc = Scaling::new(&m, &eq);
        let kc_b: Vec<(Criterion, Vec<Boundary>)> = [Criterion::WithActuator, Criterion::WithoutActuator, Criterion::Blocks]
            .into_iter()
            .map(|c| kc_boundaries(p, c, kc_lo, kc_hi, n).map(|b| (c, b)))
            .collect::<Result<_, _>>()
            .map_err(map_sagittal)?;
        let _ = writeln!(
            table,
            "K_Fδ = {} kg/m/rad, actuator τ = {} s; equilibrium V_e = {:.6} m/s, θ_ge = {:.6}°, α_e = {:.6}°; T_s = {:.6} s, ε1 = {:.6}, ε2 = {:.6}, μ = {:.6}",
            p.k_fd,
            p.actuator_tau,
            eq.x[0],
            eq.x[1].to_degrees(),
            eq.x[2].to_degrees(),
            sc.t_s,
            sc.eps1,
            sc.eps2,
            sc.mu
        );
        let _ = writeln!(table, "{:>6}  {:>8} {:>13}  {:>8} {:>13}  {:>10} {:>10}  block argument", "K_C", "full", "max Re (1/s)", "no act.", "max Re (1/s)", "fast block", "slow block");
        let verdict = |s: bool| if s { "stable" } else { "UNSTABLE" };
        for &k_c in &kcs {
            // the model and equilibrium solved above, not again per K_C
            let design = passivity_design(&m, &eq, k_c).map_err(map_sagittal)?;
            let name = format!("passivity (K_C = {k_c})");
            let an = analyse(&m, &eq, &design, name.clone());
            let pj = printed_jacobian_632(&an.scaling, k_c);
            let dev = (an.nondim_jacobian - pj).abs().max() / an.nondim_jacobian.abs().max();
            let kfd_b = kfd_boundaries(p, k_c, Criterion::WithActuator, kfd_lo, kfd_hi, n).map_err(map_sagittal)?;
            let (fast, slow) = an.blocks.as_ref().map_or(("singular", "singular"), |b| (verdict(b.fast.stable), verdict(b.slow.stable)));
            let _ = writeln!(
                table,
                "{:>6}  {:>8} {:>13.6}  {:>8} {:>13.6}  {:>10} {:>10}  {}",
                k_c,
                verdict(an.with_actuator.stable),
                an.with_actuator.spectral_abscissa,
                verdict(an.without_actuator.stable),
                an.without_actuator.spectral_abscissa,
                fast,
                slow,
                if an.block_argument_misleads() { "MISLEADS (blocks Hurwitz, full loop unstable)" } else if an.blocks_hurwitz() { "holds" } else { "does not claim stability" }
            );
            let _ = writeln!(table, "        full-loop eigenvalues (1/s): {}", eigen_text(&an.with_actuator.eigenvalues));
            if let Some(b) = &an.blocks {
                let _ = writeln!(table, "        fast block: {};  slow block: {}", eigen_text(&b.fast.eigenvalues), eigen_text(&b.slow.eigenvalues));
            }
            let _ = writeln!(table, "        K_Fδ boundary at this K_C in [{kfd_lo}, {kfd_hi}] kg/m/rad: {}", boundary_text(&kfd_b));
            let samp = period.map(|t| sampled::analyse_memoryless_fed(&m, &eq, &design, &fed, t, name.clone())).transpose().map_err(map_sagittal)?;
            if let Some(sl) = &samp {
                let _ = writeln!(table, "        {}", sampled_text(sl));
            }
            let mut r = law_record(p, "passivity");
            r.num("k_c", "K_C", k_c);
            analysis_record(&mut r, &an);
            r.num("printed_632_max_rel_deviation", "(6.32) as printed vs AD Jacobian, max relative deviation", dev);
            r.fields.push(("kfd_boundaries_kg_m_rad".into(), "K_Fδ boundaries (kg/m/rad)".into(), boundary_values(&kfd_b)));
            r.num("mu", "μ", sc.mu);
            if let Some(sl) = &samp {
                sampled_record(&mut r, sl);
            }
            rows.push(r);
        }
        for (c, b) in &kc_b {
            let _ = writeln!(table, "K_C boundary ({}) in [{kc_lo}, {kc_hi}]: {}", c.name(), boundary_text(b));
        }
        let kc_sampled = period.map(|t| sampled::kc_boundaries(p, t, &fed, kc_lo, kc_hi, n)).transpose().map_err(map_sagittal)?;
        if let (Some(t), Some(b)) = (period, &kc_sampled) {
            let _ = writeln!(table, "K_C boundary (sampled loop, T = {t} s{fed_text}) in [{kc_lo}, {kc_hi}]: {}", boundary_text(b));
        }
        let mut s = Record::new();
        s.num("k_fd_kg_m_rad", "K_Fδ (kg/m/rad)", p.k_fd);
        for (c, b) in &kc_b {
            let key = match c {
                Criterion::WithActuator => "kc_boundaries_with_actuator",
                Criterion::WithoutActuator => "kc_boundaries_without_actuator",
                Criterion::Blocks => "kc_boundaries_blocks",
            };
            s.fields.push((key.into(), c.name().into(), boundary_values(b)));
        }
        if let (Some(t), Some(b)) = (period, &kc_sampled) {
            s.num("sample_period_s", "sample period T (s)", t);
            s.fields.push(("kc_boundaries_sampled".into(), "sampled loop at T".into(), boundary_values(b)));
        }
        // the K_p values whose K_i boundaries are reported (the P rows' and the PI rows'), each
        // searched once: continuous, and sampled when a period is given
        let gain_kps: Vec<f64> = match (&kps, &kis) {
            (Some(kps), _) => kps.clone(),
            (None, Some(_)) => vec![PiGains::default().k_p],
            (None, None) => Vec::new(),
        };
        let ki_bounds: Vec<(Vec<Boundary>, Option<Vec<Boundary>>)> = gain_kps
            .iter()
            .map(|&k_p| {
                let continuous = pi_loop::ki_boundaries(p, k_p, Criterion::WithActuator, ki_lo, ki_hi, n)?;
                let at_period = period.map(|t| sampled::pi_ki_boundaries(p, k_p, t, &fed, ki_lo, ki_hi, n)).transpose()?;
                Ok((continuous, at_period))
            })
            .collect::<Result<_, SagittalError>>()
            .map_err(map_sagittal)?;
        if let Some(kps) = &kps {
            let kp_b = kp_boundaries(p, Criterion::WithActuator, 0.01, 100.0, n).map_err(map_sagittal)?;
            let kp_sampled = period.map(|t| sampled::kp_boundaries(p, t, &fed, 0.01, 100.0, n)).transpose().map_err(map_sagittal)?;
            for (j, &k_p) in kps.iter().enumerate() {
                let law = sampled::p_law(&eq, k_p);
                let an = analyse(&m, &eq, &law, format!("P (K_p = {k_p})"));
                let _ = writeln!(
                    table,
                    "P law K_p = {k_p}: full loop {} (max Re {:.6} 1/s), no actuator {} (max Re {:.6} 1/s), blocks {}; eigenvalues {}",
                    verdict(an.with_actuator.stable),
                    an.with_actuator.spectral_abscissa,
                    verdict(an.without_actuator.stable),
                    an.without_actuator.spectral_abscissa,
                    if an.blocks_hurwitz() { "Hurwitz" } else { "not Hurwitz" },
                    eigen_text(&an.with_actuator.eigenvalues)
                );
                let (ki_b, ki_s) = &ki_bounds[j];
                let samp = period.map(|t| sampled::analyse_memoryless_fed(&m, &eq, &law, &fed, t, "")).transpose().map_err(map_sagittal)?;
                if let Some(sl) = &samp {
                    let _ = writeln!(table, "        {}", sampled_text(sl));
                }
                let mut r = law_record(p, "P");
                r.num("k_p", "K_p (rad/rad)", k_p);
                r.num("k_i_1_s", "K_i (1/s)", 0.0);
                analysis_record(&mut r, &an);
                gain_boundaries(&mut r, ki_b, &kp_b);
                if let (Some(sl), Some(ki_s), Some(kp_s)) = (&samp, ki_s, &kp_sampled) {
                    sampled_record(&mut r, sl);
                    sampled_boundaries(&mut r, ki_s, kp_s);
                }
                rows.push(r);
            }
            let _ = writeln!(table, "K_p boundary of the P law (full model with actuator) in [0.01, 100]: {}", boundary_text(&kp_b));
            if let (Some(t), Some(b)) = (period, &kp_sampled) {
                let _ = writeln!(table, "K_p boundary of the P law (sampled loop, T = {t} s{fed_text}) in [0.01, 100]: {}", boundary_text(b));
                s.fields.push(("kp_boundaries_sampled".into(), "K_p boundaries, sampled loop at T".into(), boundary_values(b)));
            }
            s.fields.push(("kp_boundaries_with_actuator".into(), "K_p boundaries".into(), boundary_values(&kp_b)));
        }
        if let Some(kis) = &kis {
            // the K_p boundaries of the PI law depend on K_i only: once per K_i
            let kp_bounds: Vec<(Vec<Boundary>, Option<Vec<Boundary>>)> = kis
                .iter()
                .map(|&k_i| {
                    let continuous = pi_loop::kp_boundaries(p, k_i, Criterion::WithActuator, 0.01, 100.0, n)?;
                    let at_period = period.map(|t| sampled::pi_kp_boundaries(p, k_i, t, &fed, 0.01, 100.0, n)).transpose()?;
                    Ok((continuous, at_period))
                })
                .collect::<Result<_, SagittalError>>()
                .map_err(map_sagittal)?;
            for (j, &k_p) in gain_kps.iter().enumerate() {
                let (ki_b, ki_s) = &ki_bounds[j];
                for (i, &k_i) in kis.iter().enumerate() {
                    let an = pi_loop::analyse(&m, &eq, k_p, k_i).map_err(map_sagittal)?;
                    let (kp_b, kp_s) = &kp_bounds[i];
                    let _ = writeln!(
                        table,
                        "PI law K_p = {k_p}, K_i = {k_i} 1/s (integrator as a state): full loop {} (max Re {:.6} 1/s), no actuator {} (max Re {:.6} 1/s), blocks n/a; eigenvalues {}",
                        verdict(an.with_actuator.stable),
                        an.with_actuator.spectral_abscissa,
                        verdict(an.without_actuator.stable),
                        an.without_actuator.spectral_abscissa,
                        eigen_text(&an.with_actuator.eigenvalues)
                    );
                    let _ = writeln!(table, "        K_p boundary of the PI law at K_i = {k_i} 1/s in [0.01, 100]: {}", boundary_text(kp_b));
                    let samp = period.map(|t| sampled::analyse_pi_fed(&m, &eq, k_p, k_i, &fed, t)).transpose().map_err(map_sagittal)?;
                    if let (Some(sl), Some(b)) = (&samp, kp_s) {
                        let _ = writeln!(table, "        {}", sampled_text(sl));
                        let _ = writeln!(table, "        K_p boundary of the sampled PI loop{fed_text} at K_i = {k_i} 1/s in [0.01, 100]: {}", boundary_text(b));
                    }
                    let mut r = law_record(p, "PI");
                    r.num("k_p", "K_p (rad/rad)", k_p);
                    r.num("k_i_1_s", "K_i (1/s)", k_i);
                    pi_analysis_record(&mut r, &an);
                    gain_boundaries(&mut r, ki_b, kp_b);
                    if let (Some(sl), Some(ki_s), Some(kp_s)) = (&samp, ki_s, kp_s) {
                        sampled_record(&mut r, sl);
                        sampled_boundaries(&mut r, ki_s, kp_s);
                    }
                    rows.push(r);
                }
                let _ = writeln!(table, "K_i boundary of the PI law at K_p = {k_p} (full model with actuator) in [{ki_lo}, {ki_hi}] 1/s: {}", boundary_text(ki_b));
                if let (Some(t), Some(b)) = (period, ki_s) {
                    let _ = writeln!(table, "K_i boundary of the PI law at K_p = {k_p} (sampled loop, T = {t} s{fed_text}) in [{ki_lo}, {ki_hi}] 1/s: {}", boundary_text(b));
                }
            }
        }
        summaries.push(s);
        table.push('\n');
    }
    Ok(match a.format {
        Format::Table => table,
        Format::Json => {
            #[derive(serde::Serialize)]
            struct Study<'a> {
                rows: &'a [Record],
                boundaries: &'a [Record],
            }
            json::to_string(&Study { rows: &rows, boundaries: &summaries }, json::Layout::Sections) + "\n"
        }
        Format::Csv => {
            // passivity rows share one shape; P and PI rows follow with their own header
            let mut s = String::new();
            let mut last_header = String::new();
            for r in &rows {
                let h = csv_header(r);
                if h != last_header {
                    if !s.is_empty() {
                        s.push('\n');
                    }
                    s += &h;
                    s.push('\n');
                    last_header = h;
                }
                s += &csv_row(r);
                s.push('\n');
            }
            s
        }
    })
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

fn matrix_value<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> String {
    let rows: Vec<String> = (0..R).map(|i| format!("[{}]", (0..C).map(|j| format!("{:?}", m[(i, j)])).collect::<Vec<_>>().join(", "))).collect();
    format!("[{}]", rows.join(", "))
}

fn observer_record(d: &ObserverDesign) -> Record {
    let mut r = Record::new();
    r.text("A0", "A0 = ∂f/∂x at the equilibrium (exact, row-major)", matrix_value(&d.a0));
    r.num("A0_printed_max_abs_deviation", "A0 as printed in §6.3 vs exact: max |difference|", (d.a0 - d.a0_printed).abs().max());
    r.text("C0", "C0 (measured pitch θ_g + α)", format!("{C0:?}"));
    r.text("Q", "Q diagonal ((m/s)²/s, rad²/s, rad²/s, (rad/s)²/s)", format!("{:?}", d.settings.q));
    r.num("R_rad2_s", "R (rad²·s)", d.settings.r);
    r.int("observability_rank", "rank of the observability matrix of (A0, C0)", d.observability.rank as u64);
    r.flag("observable", "observable from the pitch", d.observability.is_full());
    r.num(
        "observability_condition",
        "observability matrix σ_max/σ_min",
        d.observability.singular_values.first().copied().unwrap_or(f64::NAN) / d.observability.singular_values.last().copied().unwrap_or(f64::NAN),
    );
    r.text("P", "P, stabilising solution of (6.36) (row-major)", matrix_value(&d.p));
    r.num("H0_V_m_s_per_rad_s", "H0[V] ((m/s)/rad/s)", d.gain[0]);
    r.num("H0_theta_g_1_s", "H0[θ_g] (1/s)", d.gain[1]);
    r.num("H0_alpha_1_s", "H0[α] (1/s)", d.gain[2]);
    r.num("H0_omega2_1_s2", "H0[ω2] (1/s²)", d.gain[3]);
    r.num("riccati_relative_residual", "relative residual of (6.36)", d.residual.relative);
    r.eigen("eig_plant", "eigenvalues of A0 (1/s)", &d.eig_plant);
    r.eigen("eig_error", "eigenvalues of A0 − H0 C0 (1/s)", &d.eig_error);
    r
}

fn observer(a: ObserverArgs) -> CliResult<String> {
    let p = a.model.params()?;
    let (m, eq) = solve(&p)?;
    let d = design(&m, &eq, &a.weights.settings()?).map_err(map_sagittal)?;
    let mut r = Record::new();
    params_record(&mut r, &p);
    r.fields.extend(observer_record(&d).fields);
    Ok(match a.format {
        Format::Table => full_table(&r),
        f => render(&r, f),
    })
}
