//! The report of `glidefish identify` as a table for people, JSON or CSV.
//!
//! Parameters are in the SI unit of their name (`mw_rw3` in kg*m, `KD0` in kg/m, `CD0`
//! dimensionless). Residuals are predicted − observed in the display unit of the output
//! (angles in degrees, ω3 in rad/s, speeds in m/s, lengths in m), named with it
//! (`theta_deg`), and normalised by σ.

use std::fmt::Write as _;
use std::path::Path;

use glidefish::identify::request::Identification as Outcome;
use glidefish::identify::quality::{assess, FitQuality, Verdict};
use glidefish::identify::{Convergence, MotionKind, Output};
use glidefish::units::{format_number, Dimension};
use serde::Serialize;

use crate::render::json::{self, Layout};
use crate::render::record::Format;

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// (factor from SI, key suffix, unit for people) of an output.
pub fn display_unit(o: Output) -> (f64, &'static str, &'static str) {
    match o.dimension() {
        Dimension::ANGLE => (DEG, "deg", "deg"),
        Dimension::ANGULAR_RATE => (1.0, "rad_s", "rad/s"),
        Dimension::SPEED => (1.0, "m_s", "m/s"),
        _ => (1.0, "m", "m"),
    }
}

/// `theta_deg`, `w3_rad_s`, ...
pub fn output_key(o: Output) -> String {
    format!("{}_{}", o.name(), display_unit(o).1)
}

/// A short code of the convergence reason.
pub fn convergence_code(c: Convergence) -> &'static str {
    match c {
        Convergence::Gradient => "gradient",
        Convergence::Step => "step",
        Convergence::ChiSquare => "chi_square",
        Convergence::ExactFit => "exact_fit",
    }
}

/// `value` with the digits its standard error justifies (two significant digits of the error).
pub fn with_error(value: f64, se: f64) -> String {
    if !(se > 0.0 && se.is_finite()) {
        return format_number(value);
    }
    let d = (1 - se.log10().floor() as i32).clamp(0, 15) as usize;
    format!("{value:.d$}")
}

fn sci(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.2e}")
    } else {
        "—".into()
    }
}

/// Three significant digits.
fn sig3(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format_number(x);
    }
    let e = x.abs().log10().floor() as i32;
    if (-4..6).contains(&e) {
        let d = (2 - e).max(0) as usize;
        format!("{x:.d$}")
    } else {
        format!("{x:.2e}")
    }
}

fn unit_or_dash(u: &str) -> &str {
    if u.is_empty() {
        "-"
    } else {
        u
    }
}

pub fn render(o: &Outcome, q: &FitQuality, f: Format, written: Option<&Path>) -> String {
    match f {
        Format::Table => table(o, q, written),
        Format::Json => json::to_string(&to_json(o, q, written), Layout::PrettyNested) + "\n",
        Format::Csv => csv(o, q, written),
    }
}

/// The verdict in words: "consistent with the stated σ (P(χ² ≥ …) = …)", "POOR FIT: …".
pub fn verdict_text(q: &FitQuality) -> String {
    match q.verdict {
        Verdict::Consistent => format!("consistent with the stated σ (P(χ²_ν ≥ χ²) = {:.3})", q.chi_square_p_value.unwrap_or(f64::NAN)),
        Verdict::NotAssessable => "not assessable (no degrees of freedom)".to_string(),
        Verdict::PoorFit => format!("POOR FIT: {}", q.reasons.iter().map(ToString::to_string).collect::<Vec<_>>().join("; ")),
    }
}

/// The verdict's code in JSON and CSV.
fn verdict_code(v: Verdict) -> &'static str {
    match v {
        Verdict::Consistent => "consistent",
        Verdict::PoorFit => "poor_fit",
        Verdict::NotAssessable => "not_assessable",
    }
}

fn aligned(lines: &[Vec<String>], right: &[bool]) -> String {
    let n = lines.iter().map(Vec::len).max().unwrap_or(0);
    let mut w = vec![0usize; n];
    for l in lines {
        for (i, c) in l.iter().enumerate() {
            w[i] = w[i].max(c.chars().count());
        }
    }
    let mut s = String::new();
    for l in lines {
        let mut out = String::new();
        for (i, c) in l.iter().enumerate() {
            if i > 0 {
                out.push_str("  ");
            }
            let pad = w[i] - c.chars().count();
            if right.get(i).copied().unwrap_or(false) {
                out.push_str(&" ".repeat(pad));
                out.push_str(c);
            } else {
                out.push_str(c);
                out.push_str(&" ".repeat(pad));
            }
        }
        let _ = writeln!(s, "{}", out.trim_end());
    }
    s
}

fn table(o: &Outcome, q: &FitQuality, written: Option<&Path>) -> String {
    let fit = &o.fit;
    let ds = &o.dataset;
    let mut s = String::new();
    let kind = match ds.kind {
        MotionKind::Spiral => "steady spirals",
        MotionKind::Glide => "steady glides",
    };
    let rows = if ds.observations.len() == ds.total_rows {
        format!("all {} rows", ds.total_rows)
    } else {
        format!("{} of {} rows", ds.observations.len(), ds.total_rows)
    };
    let _ = writeln!(s, "identify: {} {kind} from {} ({rows}), vehicle {}", ds.observations.len(), o.origin, o.vehicle_name);
    let cols: Vec<&str> = ds.fitted.iter().map(|(_, c)| c.as_str()).collect();
    let _ = writeln!(s, "fitted outputs: {} ({} residuals)", cols.join(", "), fit.residuals.len());
    if ds.sigma_sources.iter().all(|x| x.ends_with("half a unit of each cell's last printed digit")) {
        let _ = writeln!(s, "σ: half a unit of each cell's last printed digit (its rounding)");
    } else {
        let _ = writeln!(s, "σ: {}", ds.sigma_sources.join("; "));
    }
    if !ds.not_fitted.is_empty() {
        let _ = writeln!(s, "not fitted: {} (derived; name them with --outputs)", ds.not_fitted.join(", "));
    }
    if ds.has_zcg {
        let m = fit.zcg_mass.map(format_number).unwrap_or_default();
        let how = if o.problem.parameters.iter().any(|p| p.name == "zcg_mass") { "fitted" } else { "given" };
        let _ = writeln!(s, "m_w·r_w3 = z_cg × M row by row (eq 4.10), M = {m} kg ({how})");
    }

    // parameters
    let mut lines = vec![["parameter", "unit", "vehicle", "start", "fitted", "s.e.", "s.e. (σ as given)", "(fitted − vehicle)/s.e.", "what"]
        .map(String::from)
        .to_vec()];
    for (p, v) in fit.parameters.iter().zip(&o.vehicle_values) {
        lines.push(vec![
            p.name.clone(),
            unit_or_dash(p.unit).to_string(),
            format_number(*v),
            format_number(p.initial),
            with_error(p.value, p.standard_error),
            sci(p.standard_error),
            sci(p.standard_error_unscaled),
            if p.standard_error > 0.0 { format!("{:.1}", (p.value - v) / p.standard_error) } else { "—".into() },
            p.description.to_string(),
        ]);
    }
    s.push('\n');
    s.push_str(&aligned(&lines, &[false, false, true, true, true, true, true, true, false]));

    // diagnostics
    let _ = writeln!(
        s,
        "\nconverged: {} after {} Levenberg–Marquardt steps ({} accepted), {} equilibrium solves",
        fit.convergence, fit.iterations, fit.accepted_steps, fit.equilibrium_solves
    );
    let _ = writeln!(
        s,
        "chi-square {} (at the start {}), {} degrees of freedom, reduced chi-square s² = {}",
        format_number(fit.chi_square),
        format_number(fit.initial_chi_square),
        fit.degrees_of_freedom,
        format_number(fit.reduced_chi_square)
    );
    let _ = writeln!(s, "verdict: {}", verdict_text(q));
    let _ = writeln!(
        s,
        "s.e. = √(s²·C_ii) with C = (JᵀJ)⁻¹ of the σ-weighted residuals; \"σ as given\": √C_ii (σ taken as the true standard deviations); condition of the scaled JᵀJ {}",
        sci(fit.condition)
    );
    if fit.parameters.len() > 1 {
        let mut lines = vec![std::iter::once("correlation".to_string()).chain(fit.parameters.iter().map(|p| p.name.clone())).collect::<Vec<_>>()];
        for (i, p) in fit.parameters.iter().enumerate() {
            lines.push(std::iter::once(p.name.clone()).chain(fit.correlation[i].iter().map(|c| format!("{c:+.4}"))).collect());
        }
        s.push('\n');
        let right: Vec<bool> = (0..=fit.parameters.len()).map(|i| i > 0).collect();
        s.push_str(&aligned(&lines, &right));
    }
    if let Some(w) = written {
        let _ = writeln!(s, "\nwrote {} (fitted fields with provenance \"identified\")", w.display());
    }

    // residuals, one line per row
    let spiral = ds.kind == MotionKind::Spiral;
    let mut head = vec!["line".to_string(), "m0 g".into(), "r_p1 cm".into()];
    if spiral {
        head.push("δ deg".into());
    }
    if ds.has_zcg {
        head.push("z_cg cm".into());
    }
    let outputs: Vec<Output> = ds.fitted.iter().map(|(o, _)| *o).collect();
    for out in &outputs {
        head.push(format!("Δ{} {}", out.name(), display_unit(*out).2));
    }
    head.push("max |Δ/σ|".into());
    // decimals per output: one more than the smallest σ shows
    let decimals: Vec<usize> = outputs
        .iter()
        .map(|out| {
            let f = display_unit(*out).0;
            let smin = fit.residuals.iter().filter(|r| r.output == *out).map(|r| r.sigma * f).fold(f64::INFINITY, f64::min);
            if smin.is_finite() && smin > 0.0 {
                (1 - smin.log10().floor() as i32).clamp(0, 12) as usize
            } else {
                4
            }
        })
        .collect();
    let mut lines = vec![head];
    for (i, obs) in ds.observations.iter().enumerate() {
        let u = obs.controls;
        let mut l = vec![ds.lines[i].to_string(), format_number(u.m0 * 1e3), format_number(u.r_p1 * 1e2)];
        if spiral {
            l.push(format_number(u.tail * DEG));
        }
        if ds.has_zcg {
            l.push(obs.z_cg.map(|z| format_number(z * 1e2)).unwrap_or_default());
        }
        let mut worst = 0.0f64;
        for (k, out) in outputs.iter().enumerate() {
            match fit.residuals.iter().find(|r| r.observation == i && r.output == *out) {
                Some(r) => {
                    let d = decimals[k];
                    l.push(format!("{:+.d$}", r.normalised * r.sigma * display_unit(*out).0));
                    worst = worst.max(r.normalised.abs());
                }
                None => l.push("—".into()),
            }
        }
        l.push(format!("{worst:.2}"));
        lines.push(l);
    }
    let _ = writeln!(s, "\nresiduals (predicted − observed, in the unit shown; |Δ/σ| the largest of the row):");
    let right: Vec<bool> = (0..lines[0].len()).map(|_| true).collect();
    s.push_str(&aligned(&lines, &right));
    s
}

fn residual_rows(o: &Outcome) -> Vec<(usize, String, [f64; 4], Option<f64>, Output, f64, f64, f64, f64, f64)> {
    o.fit
        .residuals
        .iter()
        .map(|r| {
            let obs = &o.dataset.observations[r.observation];
            let f = display_unit(r.output).0;
            (
                o.dataset.lines[r.observation],
                r.label.clone(),
                [obs.controls.m0, obs.controls.r_p1, obs.controls.tail * DEG, 0.0],
                obs.z_cg,
                r.output,
                r.observed * f,
                r.predicted * f,
                r.normalised * r.sigma * f,
                r.sigma * f,
                r.normalised,
            )
        })
        .collect()
}

// The JSON report. Keys in alphabetical order (the order the report has always had);
// non-finite numbers are null.

#[derive(Serialize)]
struct ParameterJson<'a> {
    description: &'a str,
    name: &'a str,
    standard_error: f64,
    standard_error_unscaled: f64,
    start: f64,
    unit: &'a str,
    value: f64,
    vehicle_value: f64,
}

#[derive(Serialize)]
struct ResidualJson {
    label: String,
    line: usize,
    m0_kg: f64,
    normalised: f64,
    observed: f64,
    output: String,
    predicted: f64,
    r_p1_m: f64,
    residual: f64,
    sigma: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    tail_deg: Option<f64>,
    unit: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    z_cg_m: Option<f64>,
}

#[derive(Serialize)]
struct ReportJson<'a> {
    accepted_steps: usize,
    chi_square: f64,
    /// P(χ²_ν ≥ χ²) (`glidefish::identify::quality`).
    chi_square_p_value: Option<f64>,
    condition: f64,
    convergence: &'static str,
    convergence_reason: String,
    correlation: &'a [Vec<f64>],
    data: &'a str,
    degrees_of_freedom: usize,
    equilibrium_solves: usize,
    fitted_columns: Vec<&'a str>,
    fitted_outputs: Vec<String>,
    initial_chi_square: f64,
    iterations: usize,
    kind: &'static str,
    not_fitted_columns: &'a [String],
    parameters: Vec<ParameterJson<'a>>,
    poor_fit_reasons: Vec<String>,
    reduced_chi_square: f64,
    residuals: Vec<ResidualJson>,
    rows: usize,
    rows_in_file: usize,
    sigma: &'a [String],
    vehicle: &'a str,
    /// consistent, poor_fit or not_assessable.
    verdict: &'static str,
    written_vehicle: Option<String>,
    /// Only for files with a z_cg column.
    #[serde(skip_serializing_if = "Option::is_none")]
    zcg_mass_kg: Option<Option<f64>>,
}

fn to_json<'a>(o: &'a Outcome, q: &FitQuality, written: Option<&Path>) -> ReportJson<'a> {
    let fit = &o.fit;
    let ds = &o.dataset;
    let parameters = fit
        .parameters
        .iter()
        .zip(&o.vehicle_values)
        .map(|(p, v)| ParameterJson {
            description: p.description,
            name: &p.name,
            standard_error: p.standard_error,
            standard_error_unscaled: p.standard_error_unscaled,
            start: p.initial,
            unit: p.unit,
            value: p.value,
            vehicle_value: *v,
        })
        .collect();
    let residuals = residual_rows(o)
        .into_iter()
        .map(|(line, label, u, z, out, obs, pred, res, sigma, norm)| ResidualJson {
            label,
            line,
            m0_kg: u[0],
            normalised: norm,
            observed: obs,
            output: output_key(out),
            predicted: pred,
            r_p1_m: u[1],
            residual: res,
            sigma,
            tail_deg: (ds.kind == MotionKind::Spiral).then_some(u[2]),
            unit: display_unit(out).2,
            z_cg_m: z,
        })
        .collect();
    ReportJson {
        accepted_steps: fit.accepted_steps,
        chi_square: fit.chi_square,
        condition: fit.condition,
        convergence: convergence_code(fit.convergence),
        convergence_reason: fit.convergence.to_string(),
        correlation: &fit.correlation,
        data: &o.origin,
        degrees_of_freedom: fit.degrees_of_freedom,
        equilibrium_solves: fit.equilibrium_solves,
        fitted_columns: ds.fitted.iter().map(|(_, c)| c.as_str()).collect(),
        fitted_outputs: ds.fitted.iter().map(|(o, _)| output_key(*o)).collect(),
        initial_chi_square: fit.initial_chi_square,
        iterations: fit.iterations,
        kind: ds.kind.as_str(),
        not_fitted_columns: &ds.not_fitted,
        parameters,
        reduced_chi_square: fit.reduced_chi_square,
        residuals,
        rows: ds.observations.len(),
        rows_in_file: ds.total_rows,
        sigma: &ds.sigma_sources,
        vehicle: &o.vehicle_name,
        written_vehicle: written.map(|p| p.display().to_string()),
        verdict: verdict_code(q.verdict),
        chi_square_p_value: q.chi_square_p_value,
        poor_fit_reasons: q.reasons.iter().map(ToString::to_string).collect(),
        zcg_mass_kg: ds.has_zcg.then_some(fit.zcg_mass),
    }
}

fn csv_text(t: &str) -> String {
    if t.contains(',') || t.contains('"') {
        format!("\"{}\"", t.replace('"', "\"\""))
    } else {
        t.to_string()
    }
}

fn csv_num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else {
        String::new()
    }
}

/// Three sections, each `# name`, a header and rows, separated by a blank line.
fn csv(o: &Outcome, q: &FitQuality, written: Option<&Path>) -> String {
    let fit = &o.fit;
    let mut s = String::from("# parameters\nname,unit,vehicle_value,start,value,standard_error,standard_error_unscaled\n");
    for (p, v) in fit.parameters.iter().zip(&o.vehicle_values) {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            p.name,
            csv_text(p.unit),
            csv_num(*v),
            csv_num(p.initial),
            csv_num(p.value),
            csv_num(p.standard_error),
            csv_num(p.standard_error_unscaled)
        );
    }
    s.push_str("\n# fit\nrows,residuals,chi_square,initial_chi_square,degrees_of_freedom,reduced_chi_square,iterations,accepted_steps,equilibrium_solves,convergence,condition,written_vehicle,verdict,chi_square_p_value\n");
    let _ = writeln!(
        s,
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
        o.dataset.observations.len(),
        fit.residuals.len(),
        csv_num(fit.chi_square),
        csv_num(fit.initial_chi_square),
        fit.degrees_of_freedom,
        csv_num(fit.reduced_chi_square),
        fit.iterations,
        fit.accepted_steps,
        fit.equilibrium_solves,
        convergence_code(fit.convergence),
        csv_num(fit.condition),
        written.map(|p| csv_text(&p.display().to_string())).unwrap_or_default(),
        verdict_code(q.verdict),
        q.chi_square_p_value.map(csv_num).unwrap_or_default()
    );
    s.push_str("\n# residuals\nline,label,m0_kg,r_p1_m,tail_deg,z_cg_m,output,observed,predicted,residual,sigma,normalised\n");
    let spiral = o.dataset.kind == MotionKind::Spiral;
    for (line, label, u, z, out, obs, pred, res, sigma, norm) in residual_rows(o) {
        let _ = writeln!(
            s,
            "{line},{},{},{},{},{},{},{},{},{},{},{}",
            csv_text(&label),
            csv_num(u[0]),
            csv_num(u[1]),
            if spiral { csv_num(u[2]) } else { String::new() },
            z.map(csv_num).unwrap_or_default(),
            output_key(out),
            csv_num(obs),
            csv_num(pred),
            csv_num(res),
            csv_num(sigma),
            csv_num(norm)
        );
    }
    s
}

/// A short account of a fit, for `glidefish reproduce`: the equivalent command, the fitted
/// values beside the vehicle's, the reduced chi-square and the largest residual per output.
#[derive(Debug, Clone)]
pub struct Summary {
    pub lines: Vec<String>,
    pub json: SummaryJson,
}

#[derive(Debug, Clone, Serialize)]
pub struct SummaryParameterJson {
    name: String,
    standard_error: f64,
    standard_error_unscaled: f64,
    unit: &'static str,
    value: f64,
    vehicle_value: f64,
}

/// The summary as JSON: keys in alphabetical order, the largest residual of each output as
/// `max_abs_residual_<output key>`.
#[derive(Debug, Clone, Serialize)]
pub struct SummaryJson {
    command: String,
    convergence: &'static str,
    degrees_of_freedom: usize,
    fitted_outputs: Vec<String>,
    iterations: usize,
    max_abs_normalised_residual: f64,
    #[serde(flatten)]
    max_abs_residual: std::collections::BTreeMap<String, f64>,
    parameters: Vec<SummaryParameterJson>,
    reduced_chi_square: f64,
    rows: usize,
    verdict: &'static str,
}

pub fn summary(o: &Outcome, command: &str) -> Summary {
    let fit = &o.fit;
    let ds = &o.dataset;
    let mut lines = vec![format!("$ {command}")];
    let cols: Vec<&str> = ds.fitted.iter().map(|(_, c)| c.as_str()).collect();
    lines.push(format!(
        "fitted to {} of {} rows ({} steady {}s), outputs {}; σ = half a unit of each cell's last printed digit",
        ds.observations.len(),
        ds.total_rows,
        ds.observations.len(),
        ds.kind.as_str(),
        cols.join(", ")
    ));
    let mut params = Vec::new();
    for (p, v) in fit.parameters.iter().zip(&o.vehicle_values) {
        let unit = if p.unit.is_empty() { String::new() } else { format!(" {}", p.unit) };
        let apart = if p.standard_error > 0.0 { format!("; {:.1} s.e. apart", (p.value - v) / p.standard_error) } else { String::new() };
        lines.push(format!(
            "{} = {} ± {}{unit} (vehicle {}: {}{unit}{apart})",
            p.name,
            with_error(p.value, p.standard_error),
            sci(p.standard_error),
            o.vehicle_name,
            format_number(*v),
        ));
        params.push(SummaryParameterJson {
            name: p.name.clone(),
            standard_error: p.standard_error,
            standard_error_unscaled: p.standard_error_unscaled,
            unit: p.unit,
            value: p.value,
            vehicle_value: *v,
        });
    }
    let mut worst = std::collections::BTreeMap::new();
    let mut parts = Vec::new();
    for (out, _) in &ds.fitted {
        let (f, _, unit) = display_unit(*out);
        let m = fit.residuals.iter().filter(|r| r.output == *out).map(|r| (r.normalised * r.sigma * f).abs()).fold(0.0, f64::max);
        worst.insert(format!("max_abs_residual_{}", output_key(*out)), m);
        parts.push(format!("{} {} {unit}", out.name(), sig3(m)));
    }
    let max_norm = fit.residuals.iter().map(|r| r.normalised.abs()).fold(0.0, f64::max);
    lines.push(format!(
        "reduced chi-square {} ({} degrees of freedom); largest |predicted − observed|: {} (largest {} σ)",
        sig3(fit.reduced_chi_square),
        fit.degrees_of_freedom,
        parts.join(", "),
        sig3(max_norm)
    ));
    lines.push(format!(
        "converged ({}) after {} Levenberg–Marquardt steps, {} equilibrium solves",
        convergence_code(fit.convergence),
        fit.iterations,
        fit.equilibrium_solves
    ));
    let q = assess(fit);
    lines.push(format!("verdict: {}", verdict_text(&q)));
    let json = SummaryJson {
        command: command.to_string(),
        convergence: convergence_code(fit.convergence),
        degrees_of_freedom: fit.degrees_of_freedom,
        fitted_outputs: ds.fitted.iter().map(|(o, _)| output_key(*o)).collect(),
        iterations: fit.iterations,
        max_abs_normalised_residual: max_norm,
        max_abs_residual: worst,
        parameters: params,
        reduced_chi_square: fit.reduced_chi_square,
        rows: ds.observations.len(),
        verdict: verdict_code(q.verdict),
    };
    Summary { lines, json }
}
