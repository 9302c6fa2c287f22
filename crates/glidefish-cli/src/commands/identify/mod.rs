//! `glidefish identify`: least-squares fit of named vehicle parameters to observed steady
//! motions in a CSV file ([`glidefish::identify`]), with the fitted values, standard errors,
//! per-row residuals and convergence diagnostics, and optionally the updated vehicle file.

mod data;
mod report;

use std::path::{Path, PathBuf};

use clap::Args;
use glidefish::dynamics::Model;
use glidefish::identify::{fit, update_vehicle_source, FieldUpdate, Fit, FitOptions, IdentifyError, Parameter, Problem, Target};
use glidefish::units::{parse_quantity, Dimension};
use glidefish::Vehicle;

pub use data::{DataSpec, Dataset, Vertical};
pub use report::{summary, Summary};

use super::args::quantity;
use glidefish::datafile::DataFile as DataCsv;
use super::steady::{check_range, print_output};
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
/// Example: glidefish identify crates/glidefish/data/dissertation/table_5_2_steady_spiral.csv --fit mw_rw3
#[derive(Debug, Args)]
pub struct IdentifyArgs {
    /// Observations (CSV).
    pub data: PathBuf,
    /// A parameter to fit, optionally with its starting value: mw_rw3, CD0, KD0, CMP_alpha,
    /// Kq2, g, J1, m1, zcg_mass, ... (repeat for several; `--fit mw_rw3=0.005kg*m`).
    #[arg(long = "fit", value_name = "NAME[=START]", allow_hyphen_values = true)]
    pub fit: Vec<String>,
    /// Built-in vehicle name or vehicle file the other parameters come from.
    #[arg(long, default_value = "miniature-glider")]
    pub vehicle: String,
    /// The outputs to fit, by column quantity (default: every state column present — theta,
    /// phi, w3, V, alpha, beta, theta_g — not the derived V_vertical and R).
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
    pub vertical: Vertical,
    /// The mass M in m_w·r_w3 = z_cg·M (eq 4.10) for files with a z_cg column (Table 4.1),
    /// e.g. 4.2kg; the starting value when zcg_mass is fitted.
    #[arg(long, value_name = "MASS")]
    pub zcg_mass: Option<String>,
    /// Write the vehicle file with the fitted values (provenance "identified") to this path.
    #[arg(long, value_name = "OUT.toml")]
    pub write_vehicle: Option<PathBuf>,
    /// Most Levenberg–Marquardt steps.
    #[arg(long, default_value_t = 200)]
    pub max_iterations: usize,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

/// A fit request, independent of the command line (also used by `glidefish reproduce`).
pub struct Request<'a> {
    pub vehicle: &'a Vehicle,
    pub data: &'a DataCsv,
    /// `NAME` or `NAME=START`.
    pub fit: &'a [String],
    pub spec: DataSpec,
    pub zcg_mass: Option<f64>,
    pub options: FitOptions,
}

/// A finished fit with everything the report needs.
pub struct Outcome {
    pub data_path: PathBuf,
    pub vehicle_name: String,
    pub dataset: Dataset,
    pub problem: Problem,
    /// Each parameter's value in the vehicle (for zcg_mass: the given mass).
    pub vehicle_values: Vec<f64>,
    pub fit: Fit,
}

/// Exit code 2 for a request that cannot be right, 1 for a fit that failed.
pub fn map_identify_err(e: IdentifyError) -> CliError {
    match e {
        IdentifyError::UnknownParameter { .. }
        | IdentifyError::DuplicateParameter(_)
        | IdentifyError::NoParameters
        | IdentifyError::NoObservations
        | IdentifyError::InvalidObservation { .. }
        | IdentifyError::TooFewResiduals { .. }
        | IdentifyError::Conflict(_)
        | IdentifyError::Insensitive(_) => CliError::bad(e.to_string()),
        _ => CliError::failed(format!("the fit failed: {e}")),
    }
}

/// Parse `NAME` or `NAME=START` (START with the parameter's unit).
fn parse_fit(flag: &str, vehicle: &Vehicle) -> CliResult<(Parameter, Option<f64>)> {
    let (name, start) = match flag.split_once('=') {
        Some((n, s)) => (n.trim(), Some(s.trim())),
        None => (flag.trim(), None),
    };
    let p = Parameter::parse(name, vehicle).map_err(map_identify_err)?;
    let start = match start {
        None => None,
        Some(s) => {
            let v = parse_quantity(s, p.dimension).map_err(|e| {
                let unit = if p.dimension == Dimension::Dimensionless { "no unit".to_string() } else { p.unit().to_string() };
                CliError::bad(format!("--fit {name}: start \"{s}\": {e} (the parameter is in {unit})"))
            })?;
            Some(v)
        }
    };
    Ok((p, start))
}

/// Read the observations, build the problem and fit it.
pub fn identify(req: Request) -> CliResult<Outcome> {
    if req.fit.is_empty() {
        return Err(CliError::bad(format!(
            "give at least one parameter to fit with --fit NAME (allowed: {})",
            Parameter::names().join(", ")
        )));
    }
    let dataset = data::observations(req.data, &req.spec)?;
    // every row's controls inside the vehicle's actuator ranges, as for `spiral` and `glide`
    for (o, line) in dataset.observations.iter().zip(&dataset.lines) {
        let at = |e: CliError| CliError::bad(format!("{}:{line}: {e}", req.data.origin));
        check_range(req.vehicle, "m0", o.controls.m0).map_err(at)?;
        check_range(req.vehicle, "r_p1", o.controls.r_p1).map_err(at)?;
        if o.kind == glidefish::identify::MotionKind::Spiral {
            check_range(req.vehicle, "tail", o.controls.tail).map_err(at)?;
        }
    }
    let mut parameters = Vec::new();
    let mut starts = Vec::new();
    for f in req.fit {
        let (p, s) = parse_fit(f, req.vehicle)?;
        parameters.push(p);
        starts.push(s);
    }
    let fits_zcg_mass = parameters.iter().any(|p| p.target == Target::ZcgMass);
    if dataset.has_zcg && req.zcg_mass.is_none() {
        let what = if fits_zcg_mass { "its starting value" } else { "it" };
        return Err(CliError::bad(format!(
            "{}: the rows give z_cg, and m_w·r_w3 = z_cg·M (eq 4.10) needs the mass M: give {what} with --zcg-mass (e.g. 4.2kg, the glider's weight in Table 4.3)",
            req.data.origin
        )));
    }
    if !dataset.has_zcg && req.zcg_mass.is_some() && !fits_zcg_mass {
        return Err(CliError::bad(format!("--zcg-mass: {} has no z_cg column, so the mass is not used", req.data.origin)));
    }
    let model = Model::new(req.vehicle);
    let problem = Problem { model, parameters, observations: dataset.observations.clone(), zcg_mass: req.zcg_mass };
    let vehicle_values: Vec<f64> = problem.initial_values();
    let initial: Vec<f64> = starts.iter().zip(&vehicle_values).map(|(s, v)| s.unwrap_or(*v)).collect();
    let fit = fit(&problem, Some(&initial), &req.options).map_err(map_identify_err)?;
    Ok(Outcome {
        data_path: PathBuf::from(&req.data.origin),
        vehicle_name: req.vehicle.name.clone(),
        dataset,
        problem,
        vehicle_values,
        fit,
    })
}

pub fn run(a: IdentifyArgs) -> CliResult {
    print_output(a.format, compute(a))
}

fn compute(a: IdentifyArgs) -> CliResult<String> {
    let vehicle = resolve(&a.vehicle)?;
    let csv = super::datafile::read(&a.data)?;
    let spec = DataSpec {
        outputs: a.outputs.clone(),
        sigma: DataSpec::parse_sigma(&a.sigma)?,
        select: DataSpec::parse_select(&a.select)?,
        vertical: a.vertical,
    };
    let zcg_mass = match &a.zcg_mass {
        Some(t) => {
            let m = quantity("--zcg-mass", t, Dimension::Mass)?;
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
    // Check what will be written before fitting, so that a bad request costs nothing.
    let source = match &a.write_vehicle {
        Some(out) => Some(check_write(out, &a, &vehicle)?),
        None => None,
    };
    let options = FitOptions { max_iterations: a.max_iterations, ..Default::default() };
    let outcome = identify(Request { vehicle: &vehicle, data: &csv, fit: &a.fit, spec, zcg_mass, options })?;
    let mut written = None;
    if let (Some(out), Some((src, origin))) = (&a.write_vehicle, source) {
        let text = updated_vehicle(&src, &origin, &vehicle, &outcome)?;
        write_atomic(out, text.as_bytes())?;
        written = Some(out.clone());
    }
    Ok(report::render(&outcome, a.format, written.as_deref()))
}

/// The vehicle's text and origin, after checking that every fitted parameter (but
/// zcg_mass) has a field to go into and that the output is not the input.
fn check_write(out: &Path, a: &IdentifyArgs, vehicle: &Vehicle) -> CliResult<(String, String)> {
    let (src, origin) = read_source(&a.vehicle)?;
    if Path::new(&a.vehicle).exists() && std::fs::canonicalize(&a.vehicle).ok() == std::fs::canonicalize(out).ok() {
        return Err(CliError::bad(format!("--write-vehicle {}: is the input vehicle file; write to a new file", out.display())));
    }
    let mut writable = 0;
    for f in &a.fit {
        let (p, _) = parse_fit(f, vehicle)?;
        if let Some((path, _)) = p.file_field(1.0, vehicle) {
            if !vehicle.fields.iter().any(|fi| fi.path == path) {
                return Err(CliError::bad(format!(
                    "--write-vehicle: the vehicle file {origin} has no field {path} to hold the fitted {}; add it to the file first",
                    p.name
                )));
            }
            writable += 1;
        }
    }
    if writable == 0 && !a.fit.is_empty() {
        return Err(CliError::bad(
            "--write-vehicle: zcg_mass is not a field of a vehicle file (m_w·r_w3 is set row by row from z_cg); nothing to write",
        ));
    }
    Ok((src, origin))
}

/// Round `value` to two significant digits of its standard error (all digits if the error
/// is not a positive finite number).
fn round_to_error(value: f64, se: f64) -> f64 {
    if !(se > 0.0 && se.is_finite()) || value == 0.0 {
        return value;
    }
    let step = 10f64.powi(se.log10().floor() as i32 - 1);
    let r = (value / step).round() * step;
    // drop the binary noise of the multiplication: 10 significant digits at most
    format!("{r:.9e}").parse().unwrap_or(r)
}

/// The vehicle file with the fitted values written in (provenance "identified").
fn updated_vehicle(src: &str, origin: &str, vehicle: &Vehicle, o: &Outcome) -> CliResult<String> {
    let outputs: Vec<&str> = o.dataset.fitted.iter().map(|(_, c)| c.as_str()).collect();
    let file = o.data_path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    let mut updates = Vec::new();
    for (i, (p, fp)) in o.problem.parameters.iter().zip(&o.fit.parameters).enumerate() {
        let Some((path, file_value)) = p.file_field(fp.value, vehicle) else {
            eprintln!("note: {} = {} {} is not a vehicle-file field and is not written", fp.name, glidefish::units::format_number(fp.value), fp.unit);
            continue;
        };
        // the field's value is linear in the parameter: the field of a unit value is the factor
        // that converts the error too (also when the fitted value is 0)
        let factor = p.file_field(1.0, vehicle).map_or(1.0, |(_, f)| f);
        let se = (fp.standard_error * factor).abs();
        let si_value = round_to_error(file_value, se);
        let unit = vehicle.fields.iter().find(|f| f.path == path).map(|f| f.si_unit).unwrap_or("");
        let with_unit = |x: f64| {
            let n = if x.is_finite() && x != 0.0 { format!("{x:.2e}") } else { glidefish::units::format_number(x) };
            if unit.is_empty() { n } else { format!("{n} {unit}") }
        };
        let note = format!(
            "glidefish identify: fitted to {file} ({} {}s; outputs {}); standard error {}; before: {}",
            o.dataset.observations.len(),
            o.dataset.kind.as_str(),
            outputs.join(" "),
            with_unit(se),
            glidefish::units::format_si(o.vehicle_values[i] * factor, dimension_of(unit)),
        );
        updates.push(FieldUpdate { path, si_value, note });
    }
    update_vehicle_source(src, origin, &updates).map_err(|e| CliError::failed(format!("cannot update the vehicle file: {e}")))
}

fn dimension_of(si_unit: &str) -> Dimension {
    Dimension::ALL.iter().copied().find(|d| d.si_unit() == si_unit).unwrap_or(Dimension::Dimensionless)
}

#[cfg(test)]
mod tests {
    use super::round_to_error;

    #[test]
    fn rounding_keeps_two_digits_of_the_error() {
        assert_eq!(round_to_error(0.006001204, 1.3e-7), 0.00600120);
        assert_eq!(round_to_error(0.58289123, 0.0042), 0.5829);
        assert_eq!(round_to_error(12.345, f64::NAN), 12.345);
        assert_eq!(round_to_error(-1.23456, 0.05), -1.235);
    }
}
