//! `glidefish identify`: least-squares fit of named vehicle parameters to observed steady
//! motions in a CSV file, with the fitted values, standard errors, per-row residuals and
//! convergence diagnostics, and optionally the updated vehicle file. The observation-file
//! format, the request and the fit are the library's ([`glidefish::identify::file`],
//! [`glidefish::identify::request`]); this module parses the arguments and renders.

mod report;

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use glidefish::identify::file::{output_dimension, sigma_rule, DataSpec, Vertical};
use glidefish::identify::request::{check_writable, identify, Identification, Request, RequestError};
use glidefish::identify::quality::{assess, FitQuality, Verdict};
use glidefish::identify::{FitOptions, IdentifyError, Parameter};
use glidefish::units::{format_number, parse_quantity, Dimension};
use glidefish::vehicle::writer::update_vehicle_source;
use glidefish::Vehicle;

pub use report::{summary, Summary, SummaryJson};

use super::args::quantity;
use super::steady::print_output;
use super::vehicle::{read_source, resolve};
use crate::error::{CliError, CliResult};
use crate::render::record::Format;
use crate::render::write_atomic;

/// Fit vehicle parameters to observed steady spirals or glides (least squares,
/// Levenberg–Marquardt; each prediction solves the steady-motion equations).
///
/// DATA is a CSV whose columns name quantity and unit, as the dissertation's tables in
/// crates/glidefish/data/dissertation/ do: m0_g, r_p1_cm, delta_deg (spirals; without it the rows are
/// glides), z_cg_cm, and observed outputs theta_deg, phi_deg, w3_rad_s, V_m_s, alpha_deg,
/// beta_deg, theta_g_deg, V_vertical_m_s, R_m. Each cell's standard deviation σ is half a unit
/// of its last printed digit unless a sigma_COLUMN column or --sigma gives it.
///
/// Every converged fit gets a verdict (`verdict:` line, JSON `verdict`): consistent with
/// the stated σ, or a poor fit when P(χ²_ν ≥ χ²) < 1e-3 or the signs of one output's
/// residuals along the rows form too few runs (runs test z < −3).
///
/// Exit codes: 0 a consistent fit (or one with no degrees of freedom to test), 3 a poor fit
/// (the report is printed in full first), 1 a fit that failed, 2 bad input.
///
/// Example: glidefish identify crates/glidefish/data/dissertation/table_5_2_steady_spiral.csv --fit mw_rw3
#[derive(Debug, Args)]
pub struct IdentifyArgs {
    /// Observations (CSV), e.g. crates/glidefish/data/dissertation/table_5_2_steady_spiral.csv.
    pub data: PathBuf,
    /// A parameter to fit, optionally with its starting value: mw_rw3, CD0, KD0, CMP_alpha,
    /// Kq2, g, J1, m1, zcg_mass, ... (repeat for several; `--fit mw_rw3=0.005kg*m`).
    #[arg(long = "fit", value_name = "NAME[=START]", allow_hyphen_values = true)]
    pub fit: Vec<String>,
    /// Built-in vehicle name or vehicle file the other parameters come from.
    #[arg(long, default_value = "miniature-glider")]
    pub vehicle: String,
    /// The outputs to fit, by column quantity (default: every state column present — theta,
    /// phi, w3, V, alpha, beta, theta_g — not the derived V_vertical and R), e.g. theta,V.
    #[arg(long, value_delimiter = ',', value_name = "NAME,...")]
    pub outputs: Vec<String>,
    /// σ of every cell of an output, with its unit: `--sigma theta=0.1deg` (repeatable).
    #[arg(long, value_name = "OUTPUT=VALUE")]
    pub sigma: Vec<String>,
    /// Keep only the rows whose text column has this value: `--select wings=large`.
    #[arg(long, value_name = "COLUMN=VALUE")]
    pub select: Vec<String>,
    /// What the file's V_vertical and R columns are: the physical ones, or the dissertation's
    /// variant without v2 (Table 5.2's).
    #[arg(long, value_enum, default_value = "physical")]
    pub vertical: VerticalArg,
    /// The mass M in m_w·r_w3 = z_cg·M (eq 4.10) for files with a z_cg column (Table 4.1),
    /// e.g. 4.2kg; the starting value when zcg_mass is fitted.
    #[arg(long, value_name = "MASS")]
    pub zcg_mass: Option<String>,
    /// Write the vehicle file with the fitted values (provenance "identified") to this path, e.g. my-glider.toml.
    #[arg(long, value_parser = crate::render::paths::file_arg, value_name = "OUT.toml")]
    pub write_vehicle: Option<PathBuf>,
    /// Most Levenberg–Marquardt steps.
    #[arg(long, default_value_t = 200)]
    pub max_iterations: usize,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

/// What a data file's `V_vertical_*` and `R_*` columns mean.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum VerticalArg {
    /// The physical vertical speed k·v (with the sideslip component v2) and its radius.
    #[default]
    Physical,
    /// The dissertation's variant without v2 (how Table 5.2's columns were computed).
    Dissertation,
}

impl From<VerticalArg> for Vertical {
    fn from(v: VerticalArg) -> Vertical {
        match v {
            VerticalArg::Physical => Vertical::Physical,
            VerticalArg::Dissertation => Vertical::Dissertation,
        }
    }
}

/// Exit code 2 for a request that cannot be right, 1 for a fit that failed.
pub fn map_request_err(e: RequestError) -> CliError {
    match e {
        RequestError::Fit(e) => map_identify_err(e),
        e => CliError::bad(e.to_string()),
    }
}

/// Exit code 2 for a request that cannot be right, 1 for a fit that failed.
pub fn map_identify_err(e: IdentifyError) -> CliError {
    if e.is_bad_input() {
        CliError::bad(e.to_string())
    } else {
        CliError::failed(format!("the fit failed: {e}"))
    }
}

/// Parse `NAME` or `NAME=START` (START with the parameter's unit).
pub fn parse_fit(flag: &str, vehicle: &Vehicle) -> CliResult<(Parameter, Option<f64>)> {
    let (name, start) = match flag.split_once('=') {
        Some((n, s)) => (n.trim(), Some(s.trim())),
        None => (flag.trim(), None),
    };
    let p = Parameter::parse(name, vehicle).map_err(map_identify_err)?;
    let start = match start {
        None => None,
        Some(s) => {
            let v = parse_quantity(s, p.dimension).map_err(|e| {
                let unit = if p.dimension == Dimension::DIMENSIONLESS { "no unit".to_string() } else { p.unit().to_string() };
                CliError::bad(format!("--fit {name}: start \"{s}\": {e} (the parameter is in {unit})"))
            })?;
            Some(v)
        }
    };
    Ok((p, start))
}

/// Parse `--sigma NAME=VALUE` flags (VALUE with the output's unit).
fn parse_sigma(flags: &[String]) -> CliResult<Vec<(String, f64)>> {
    flags
        .iter()
        .map(|f| {
            let (name, value) = f
                .split_once('=')
                .ok_or_else(|| CliError::bad(format!("--sigma: \"{f}\" is not OUTPUT=VALUE (e.g. theta=0.1deg, V=0.002m/s)")))?;
            let name = name.trim();
            let dim = output_dimension(name).map_err(|e| CliError::bad(e.to_string()))?;
            let v = quantity(&format!("--sigma {name}"), value, dim)?;
            sigma_rule(name, v, value).map_err(|e| CliError::bad(e.to_string()))
        })
        .collect()
}

/// Parse `--select COLUMN=VALUE` flags.
fn parse_select(flags: &[String]) -> CliResult<Vec<(String, String)>> {
    flags
        .iter()
        .map(|f| {
            f.split_once('=')
                .map(|(a, b)| (a.trim().to_string(), b.trim().to_string()))
                .ok_or_else(|| CliError::bad(format!("--select: \"{f}\" is not COLUMN=VALUE (e.g. wings=large)")))
        })
        .collect()
}

/// Print the fit; a fit that does not pass [`glidefish::identify::quality::assess`] is exit 3
/// after its report (the verdict is in the report too).
pub fn run(a: IdentifyArgs) -> CliResult {
    let format = a.format;
    let (text, quality) = match compute(a) {
        Ok(x) => x,
        Err(e) => return print_output(format, Err(e)),
    };
    print_output(format, Ok(text))?;
    if quality.verdict == Verdict::PoorFit {
        let why: Vec<String> = quality.reasons.iter().map(ToString::to_string).collect();
        return Err(CliError::PoorFit(format!("{} (exit code 3: the fit converged but does not explain the data within the stated σ)", why.join("; "))));
    }
    Ok(())
}

fn compute(a: IdentifyArgs) -> CliResult<(String, FitQuality)> {
    let vehicle = resolve(&a.vehicle)?;
    let csv = super::datafile::read(&a.data)?;
    let spec = DataSpec { outputs: a.outputs.clone(), sigma: parse_sigma(&a.sigma)?, select: parse_select(&a.select)?, vertical: a.vertical.into() };
    let zcg_mass = match &a.zcg_mass {
        Some(t) => {
            let m = quantity("--zcg-mass", t, Dimension::MASS)?;
            if !(m > 0.0) {
                return Err(CliError::bad(format!("--zcg-mass: must be positive (got {t})")));
            }
            Some(m)
        }
        None => None,
    };
    if a.max_iterations == 0 {
        return Err(CliError::bad("--max-iterations: must be at least 1"));
    }
    let fit = a.fit.iter().map(|f| parse_fit(f, &vehicle)).collect::<CliResult<Vec<_>>>()?;
    // Check what will be written before fitting, so that a bad request costs nothing.
    let source = match &a.write_vehicle {
        Some(out) => Some(check_write(out, &a.vehicle, &vehicle, &fit)?),
        None => None,
    };
    let options = FitOptions { max_iterations: a.max_iterations, ..Default::default() };
    let outcome = identify(&Request { vehicle: &vehicle, data: &csv, fit, spec, zcg_mass, options }).map_err(map_request_err)?;
    let mut written = None;
    if let (Some(out), Some((src, origin))) = (&a.write_vehicle, source) {
        let text = updated_vehicle(&src, &origin, &vehicle, &outcome)?;
        write_atomic(out, text.as_bytes())?;
        written = Some(out.clone());
    }
    let quality = assess(&outcome.fit);
    Ok((report::render(&outcome, &quality, a.format, written.as_deref()), quality))
}

/// The vehicle's text and origin, after checking that every fitted parameter (but
/// zcg_mass) has a field to go into and that the output is not the input.
fn check_write(out: &Path, vehicle_arg: &str, vehicle: &Vehicle, fit: &[(Parameter, Option<f64>)]) -> CliResult<(String, String)> {
    let (src, origin) = read_source(vehicle_arg)?;
    if Path::new(vehicle_arg).exists() && std::fs::canonicalize(vehicle_arg).ok() == std::fs::canonicalize(out).ok() {
        return Err(CliError::bad(format!("--write-vehicle {}: is the input vehicle file; write to a new file", out.display())));
    }
    check_writable(fit, vehicle, &origin).map_err(map_request_err)?;
    Ok((src, origin))
}

/// The vehicle file with the fitted values written in (provenance "identified").
fn updated_vehicle(src: &str, origin: &str, vehicle: &Vehicle, o: &Identification) -> CliResult<String> {
    let up = o.vehicle_updates(vehicle);
    for &i in &up.not_fields {
        let fp = &o.fit.parameters[i];
        eprintln!("note: {} = {} {} is not a vehicle-file field and is not written", fp.name, format_number(fp.value), fp.unit);
    }
    update_vehicle_source(src, origin, &up.updates).map_err(|e| CliError::failed(format!("cannot update the vehicle file: {e}")))
}
