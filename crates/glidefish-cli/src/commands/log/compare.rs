//! `glidefish log compare LOG.csv --map MAP.toml --vehicle grace [--identify CD0,mw_rw3]`: the
//! model's steady motions at the logged controls beside the log, and the calibration.

use std::path::{Path, PathBuf};

use clap::Args;
use glidefish::dynamics::Model;
use glidefish::equilibrium::NewtonOptions;
use glidefish::fieldlog::{calibrate, compare, Calibration, CalibrationReport, CompareReport, Compared, SegmentComparison};
use glidefish::identify::FitOptions;
use glidefish::vehicle::writer::update_vehicle_source;

use super::{fixed, log_error, read, LogFiles};
use crate::commands::identify::parse_fit;
use crate::commands::steady::print_output;
use crate::commands::vehicle::{read_source, resolve};
use crate::error::{CliError, CliResult};
use crate::render::json::{self, Layout};
use crate::render::record::Format;
use crate::render::write_atomic;

#[derive(Debug, Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub files: LogFiles,
    /// Built-in vehicle name or vehicle file of the model.
    #[arg(long, default_value = "grace")]
    pub vehicle: String,
    /// Calibrate these parameters from the segments, each optionally with a starting value:
    /// `--identify CD0,mw_rw3=0.02kg*m` (the names of `glidefish identify --fit`).
    #[arg(long, value_delimiter = ',', value_name = "NAME[=START],...", allow_hyphen_values = true)]
    pub identify: Vec<String>,
    /// Write the vehicle file with the calibrated values (provenance "identified") here, e.g. calibrated.toml.
    #[arg(long, value_parser = crate::render::paths::file_arg, value_name = "OUT.toml", requires = "identify")]
    pub write_vehicle: Option<PathBuf>,
    /// Most Levenberg–Marquardt steps of the calibration.
    #[arg(long, default_value_t = 200)]
    pub max_iterations: usize,
    /// Output format (table or json).
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

pub fn run(a: CompareArgs) -> CliResult {
    print_output(a.format, compute(&a))
}

fn compute(a: &CompareArgs) -> CliResult<String> {
    if a.format == Format::Csv {
        return Err(CliError::bad("--format csv: log compare prints a table or json (log import --out writes the segments as CSV)"));
    }
    if a.max_iterations == 0 {
        return Err(CliError::bad("--max-iterations: must be at least 1"));
    }
    let vehicle = resolve(&a.vehicle)?;
    let params = a.identify.iter().map(|f| parse_fit(f, &vehicle)).collect::<CliResult<Vec<_>>>()?;
    let source = match &a.write_vehicle {
        Some(out) => {
            let (src, origin) = read_source(&a.vehicle)?;
            if Path::new(&a.vehicle).exists() && std::fs::canonicalize(&a.vehicle).ok() == std::fs::canonicalize(out).ok() {
                return Err(CliError::bad(format!("--write-vehicle {}: is the input vehicle file; write to a new file", out.display())));
            }
            glidefish::identify::request::check_writable(&params, &vehicle, &origin).map_err(|e| CliError::bad(e.to_string()))?;
            Some((src, origin))
        }
        None => None,
    };
    let (_, log, segments) = read(&a.files)?;
    let comparisons = compare(&Model::new(&vehicle), &segments, &NewtonOptions::default()).map_err(log_error)?;
    let calibration = if params.is_empty() {
        None
    } else {
        let opts = FitOptions { max_iterations: a.max_iterations, ..Default::default() };
        Some(calibrate(&vehicle, &segments, &log.origin, &params, &opts).map_err(log_error)?)
    };
    let mut written = None;
    if let (Some(out), Some((src, origin)), Some(cal)) = (&a.write_vehicle, &source, &calibration) {
        let text = update_vehicle_source(src, origin, &cal.vehicle_updates(&vehicle)).map_err(|e| CliError::failed(format!("cannot update the vehicle file: {e}")))?;
        write_atomic(out, text.as_bytes())?;
        written = Some(out.clone());
    }
    let report = CompareReport { log: log.origin.clone(), vehicle: vehicle.name.clone(), segments: comparisons, calibration: calibration.as_ref().map(Calibration::report) };
    Ok(match a.format {
        Format::Json => json::to_string(&report, Layout::PrettyNested) + "\n",
        _ => table(&report, written.as_deref()),
    })
}

/// A quantity in the units people read (degrees for angles).
fn shown(q: &Compared) -> (f64, f64, f64, f64, &'static str, usize) {
    let k = match q.unit {
        "rad" | "rad/s" => 180.0 / std::f64::consts::PI,
        _ => 1.0,
    };
    let unit = match q.unit {
        "rad" => "°",
        "rad/s" => "°/s",
        u => u,
    };
    let decimals = if k > 1.0 { 3 } else { 5 };
    (q.model * k, q.log * k, q.difference * k, q.std * k, unit, decimals)
}

fn segment_table(c: &SegmentComparison) -> String {
    let mut out = format!("segment {} ({}): model V = {} m/s, α = {}°\n", c.segment, c.kind, fixed(c.speed, 4), fixed(c.alpha.to_degrees(), 3));
    out += &format!("  {:<17} {:>5} {:>11} {:>11} {:>11} {:>10} {:>12}\n", "quantity", "unit", "model", "log", "model−log", "log std", "(m−l)/std");
    for q in &c.quantities {
        let (m, l, d, s, unit, n) = shown(q);
        out += &format!("  {:<17} {:>5} {:>11} {:>11} {:>11} {:>10} {:>12}\n", q.quantity, unit, fixed(m, n), fixed(l, n), fixed(d, n), if q.std > 0.0 { fixed(s, n) } else { "-".into() }, fixed(q.in_std, 2));
    }
    out
}

fn calibration_table(c: &CalibrationReport) -> String {
    let mut out = format!("calibration from the {} segments of {}:\n", c.segments, c.log);
    out += &format!("  {:<10} {:>14} {:>14} {:>14} {:>14}  {}\n", "parameter", "vehicle", "start", "fitted", "std error", "unit");
    for p in &c.parameters {
        let g = |v: f64| glidefish::units::format_number(glidefish::units::round6(v));
        out += &format!("  {:<10} {:>14} {:>14} {:>14} {:>14}  {}\n", p.name, g(p.vehicle), g(p.initial), g(p.value), g(p.standard_error), p.unit);
    }
    out += &format!(
        "  chi-square {} → {} ({} degrees of freedom, reduced {}); {} iterations; converged on {}\n",
        fixed(c.initial_chi_square, 3),
        fixed(c.chi_square, 3),
        c.degrees_of_freedom,
        fixed(c.reduced_chi_square, 3),
        c.iterations,
        c.convergence
    );
    let worst = c.residuals.iter().map(|r| r.normalised.abs()).fold(0.0, f64::max);
    out += &format!("  largest residual {} σ\n", fixed(worst, 2));
    out
}

fn table(r: &CompareReport, written: Option<&Path>) -> String {
    let mut out = format!("vehicle {} against the steady segments of {}\n", r.vehicle, r.log);
    if r.segments.is_empty() {
        out += "no steady segments found\n";
    }
    for c in &r.segments {
        out += &segment_table(c);
    }
    if let Some(c) = &r.calibration {
        out += &calibration_table(c);
    }
    if let Some(w) = written {
        out += &format!("wrote the calibrated vehicle to {}\n", w.display());
    }
    out
}
