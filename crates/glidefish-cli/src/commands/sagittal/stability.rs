//! `glidefish sagittal stability`: the arguments of the gain study and its table, CSV and
//! JSON; the study itself is [`glidefish::sagittal::study::stability`].

use std::fmt::Write;

use clap::Args;
use glidefish::sagittal::closed_loop::{Boundary, Criterion};
use glidefish::sagittal::sampled::{Fed, SampledLoop};
use glidefish::sagittal::study::stability::{self, ModelStudy, StabilityRequest, StabilityStudy};
use glidefish::units::Dimension;

use super::run::FeedbackArg;
use super::{eigen_text, map_sagittal, parse_kfd, per_second, ModelArgs, ObserverWeights};
use crate::commands::args::quantity;
use crate::error::{CliError, CliResult};
use crate::render::record::Record;
use crate::render::json;
use crate::render::record::{csv_header, csv_row, Format};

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
    /// and search its K_p boundary over 0.01..100, e.g. 0.5,2.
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
    pub feedback: FeedbackArg,
    #[command(flatten)]
    pub weights: ObserverWeights,
    /// Points of the scan before bisection.
    #[arg(long, default_value_t = 120)]
    pub scan_points: usize,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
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

/// The request the arguments describe.
fn request(a: &StabilityArgs) -> CliResult<StabilityRequest> {
    let params = a.model.params_list()?;
    let kcs = numbers("--kc", &a.kc)?;
    let kc_range = span("--kc-range", &a.kc_range, |t| numbers("--kc-range", t).map(|v| v[0]))?;
    let kfd_range = span("--kfd-range", &a.kfd_range, |t| parse_kfd("--kfd-range", t))?;
    let kps = a.kp.as_deref().map(|t| numbers("--kp", t)).transpose()?;
    let kis = a.ki.as_deref().map(|t| integral_gains("--ki", t)).transpose()?;
    let ki_range = span("--ki-range", &a.ki_range, |t| per_second("--ki-range", t))?;
    if a.scan_points < 2 || a.scan_points > 100_000 {
        return Err(CliError::bad(format!("--scan-points: {} is outside 2..100000", a.scan_points)));
    }
    let period = match &a.sample_period {
        Some(t) => {
            let v = quantity("--sample-period", t, Dimension::TIME)?;
            if !(v > 0.0 && v.is_finite()) {
                return Err(CliError::bad(format!("--sample-period: \"{t}\" must be a positive time, e.g. 20ms")));
            }
            Some(v)
        }
        None => None,
    };
    let fed = match a.feedback {
        FeedbackArg::Observer if period.is_none() => {
            return Err(CliError::bad("--feedback observer: needs --sample-period (the observer's sampled dynamics are analysed in the sampled loop; the continuous analysis is for true-state feedback)"))
        }
        FeedbackArg::Observer => Fed::Observer(a.weights.settings()?),
        FeedbackArg::TrueState if a.weights.observer_q.is_some() || a.weights.observer_r.is_some() => {
            return Err(CliError::bad("--observer-q/--observer-r need --feedback observer"))
        }
        FeedbackArg::TrueState => Fed::TrueState,
    };
    Ok(StabilityRequest {
        k_fd: params.iter().map(|p| p.k_fd).collect(),
        actuator_tau: params[0].actuator_tau,
        k_c: kcs,
        kc_range,
        kfd_range,
        k_p: kps,
        k_i: kis,
        ki_range,
        sample_period: period,
        fed,
        scan_points: a.scan_points,
        ..StabilityRequest::default()
    })
}

pub(super) fn stability(a: StabilityArgs) -> CliResult<String> {
    let study = stability::run(&request(&a)?).map_err(map_sagittal)?;
    Ok(match a.format {
        Format::Table => study.models.iter().map(|m| table(&study, m)).collect(),
        Format::Json => json::to_string(&study.report(), json::Layout::Sections) + "\n",
        Format::Csv => {
            // passivity rows share one shape; P and PI rows follow with their own header
            let mut s = String::new();
            let mut last_header = String::new();
            for row in &study.report().rows {
                let r = Record::of_row(row);
                let h = csv_header(&r);
                if h != last_header {
                    if !s.is_empty() {
                        s.push('\n');
                    }
                    s += &h;
                    s.push('\n');
                    last_header = h;
                }
                s += &csv_row(&r);
                s.push('\n');
            }
            s
        }
    })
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

fn sampled_text(s: &SampledLoop) -> String {
    format!(
        "sampled at T = {} s{}: {} (ρ = {:.9}, ln ρ/T = {:.6} 1/s); ln z/T: {}",
        s.period,
        if s.observer_fed() { ", observer feedback" } else { "" },
        if s.stable { "stable" } else { "UNSTABLE" },
        s.spectral_radius,
        s.max_rate,
        eigen_text(&s.rates)
    )
}

fn verdict(s: bool) -> &'static str {
    if s {
        "stable"
    } else {
        "UNSTABLE"
    }
}

/// The table of one model.
fn table(study: &StabilityStudy, m: &ModelStudy) -> String {
    let (p, eq, sc) = (&m.params, &m.equilibrium, &m.scaling);
    let ((kc_lo, kc_hi), (kfd_lo, kfd_hi), (ki_lo, ki_hi), (kp_lo, kp_hi)) = (study.kc_range, study.kfd_range, study.ki_range, study.kp_range);
    let fed_text = if study.fed == Fed::TrueState { "" } else { ", observer feedback" };
    let mut table = String::new();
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
    for c in &m.passivity {
        let an = &c.analysis;
        let (fast, slow) = an.blocks.as_ref().map_or(("singular", "singular"), |b| (verdict(b.fast.stable), verdict(b.slow.stable)));
        let _ = writeln!(
            table,
            "{:>6}  {:>8} {:>13.6}  {:>8} {:>13.6}  {:>10} {:>10}  {}",
            c.k_c,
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
        let _ = writeln!(table, "        K_Fδ boundary at this K_C in [{kfd_lo}, {kfd_hi}] kg/m/rad: {}", boundary_text(&c.kfd_boundaries));
        if let Some(sl) = &c.sampled {
            let _ = writeln!(table, "        {}", sampled_text(sl));
        }
    }
    for (c, b) in &m.kc_boundaries {
        let _ = writeln!(table, "K_C boundary ({}) in [{kc_lo}, {kc_hi}]: {}", c.name(), boundary_text(b));
    }
    if let (Some(t), Some(b)) = (study.sample_period, &m.kc_boundaries_sampled) {
        let _ = writeln!(table, "K_C boundary (sampled loop, T = {t} s{fed_text}) in [{kc_lo}, {kc_hi}]: {}", boundary_text(b));
    }
    if let Some(pl) = &m.p_law {
        for c in &pl.cases {
            let an = &c.analysis;
            let _ = writeln!(
                table,
                "P law K_p = {}: full loop {} (max Re {:.6} 1/s), no actuator {} (max Re {:.6} 1/s), blocks {}; eigenvalues {}",
                c.k_p,
                verdict(an.with_actuator.stable),
                an.with_actuator.spectral_abscissa,
                verdict(an.without_actuator.stable),
                an.without_actuator.spectral_abscissa,
                if an.blocks_hurwitz() { "Hurwitz" } else { "not Hurwitz" },
                eigen_text(&an.with_actuator.eigenvalues)
            );
            if let Some(sl) = &c.sampled {
                let _ = writeln!(table, "        {}", sampled_text(sl));
            }
        }
        let _ = writeln!(table, "K_p boundary of the P law ({}) in [{kp_lo}, {kp_hi}]: {}", Criterion::WithActuator.name(), boundary_text(&pl.kp_boundaries.continuous));
        if let (Some(t), Some(b)) = (study.sample_period, &pl.kp_boundaries.sampled) {
            let _ = writeln!(table, "K_p boundary of the P law (sampled loop, T = {t} s{fed_text}) in [{kp_lo}, {kp_hi}]: {}", boundary_text(b));
        }
    }
    for g in m.pi_law.iter().flatten() {
        let k_p = g.k_p;
        for c in &g.cases {
            let (an, k_i) = (&c.analysis, c.k_i);
            let _ = writeln!(
                table,
                "PI law K_p = {k_p}, K_i = {k_i} 1/s (integrator as a state): full loop {} (max Re {:.6} 1/s), no actuator {} (max Re {:.6} 1/s), blocks n/a; eigenvalues {}",
                verdict(an.with_actuator.stable),
                an.with_actuator.spectral_abscissa,
                verdict(an.without_actuator.stable),
                an.without_actuator.spectral_abscissa,
                eigen_text(&an.with_actuator.eigenvalues)
            );
            let _ = writeln!(table, "        K_p boundary of the PI law at K_i = {k_i} 1/s in [{kp_lo}, {kp_hi}]: {}", boundary_text(&c.kp_boundaries.continuous));
            if let (Some(sl), Some(b)) = (&c.sampled, &c.kp_boundaries.sampled) {
                let _ = writeln!(table, "        {}", sampled_text(sl));
                let _ = writeln!(table, "        K_p boundary of the sampled PI loop{fed_text} at K_i = {k_i} 1/s in [{kp_lo}, {kp_hi}]: {}", boundary_text(b));
            }
        }
        let _ = writeln!(table, "K_i boundary of the PI law at K_p = {k_p} ({}) in [{ki_lo}, {ki_hi}] 1/s: {}", Criterion::WithActuator.name(), boundary_text(&g.ki_boundaries.continuous));
        if let (Some(t), Some(b)) = (study.sample_period, &g.ki_boundaries.sampled) {
            let _ = writeln!(table, "K_i boundary of the PI law at K_p = {k_p} (sampled loop, T = {t} s{fed_text}) in [{ki_lo}, {ki_hi}] 1/s: {}", boundary_text(b));
        }
    }
    table.push('\n');
    table
}
