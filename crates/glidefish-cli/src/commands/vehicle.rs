//! `glidefish vehicle list | show NAME|FILE | check FILE`.

use std::io::Write;

use glidefish::units::format_number;
use glidefish::vehicle::builtin;
use glidefish::vehicle::file::{parse_vehicle_document, VehicleDocument};
use glidefish::vehicle::{Actuator, Hydrodynamics};
use glidefish::Vehicle;

use crate::cli::VehicleCmd;
use crate::error::{CliError, CliResult};

pub fn run(cmd: VehicleCmd) -> CliResult {
    let text = match cmd {
        VehicleCmd::List => list()?,
        VehicleCmd::Show { vehicle } => show(&vehicle)?,
        VehicleCmd::Check { file } => check(&file)?,
    };
    emit(&text)
}

/// A built-in vehicle name, else a path to a vehicle file. A missing file is bad input
/// (exit 2) naming the path and listing the built-in names. Values outside their usual band
/// are reported on standard error as warnings; the vehicle is used.
pub fn resolve(name_or_path: &str) -> CliResult<Vehicle> {
    let (doc, _) = resolve_document(name_or_path)?;
    warn(&doc);
    Ok(doc.vehicle)
}

/// Print the file's warnings on standard error.
fn warn(doc: &VehicleDocument) {
    for w in &doc.warnings {
        eprintln!("warning: {w}");
    }
}

/// Like [`resolve`], keeping the file header and the origin used in messages.
fn resolve_document(name_or_path: &str) -> CliResult<(VehicleDocument, String)> {
    let (source, origin) = read_source(name_or_path)?;
    let doc = parse_vehicle_document(&source, &origin)?;
    Ok((doc, origin))
}

/// The text of a built-in vehicle or of a vehicle file, and its origin for messages
/// (`builtin:NAME` or the path).
pub fn read_source(name_or_path: &str) -> CliResult<(String, String)> {
    if let Some(source) = builtin::source(name_or_path) {
        return Ok((source.to_string(), builtin::origin(name_or_path)));
    }
    let bytes = glidefish::files::input::read_file(std::path::Path::new(name_or_path)).map_err(|e| {
        let builtins = builtin::names().join(", ");
        if e.io_kind() == Some(std::io::ErrorKind::NotFound) {
            CliError::bad(format!(
                "no vehicle file `{name_or_path}` and no built-in vehicle of that name; built-in vehicles: {builtins}"
            ))
        } else if let glidefish::files::input::InputError::Io { source, .. } = e {
            CliError::bad(format!(
                "cannot read vehicle file `{name_or_path}`: {source} (built-in vehicles: {builtins})"
            ))
        } else {
            CliError::bad(format!("vehicle file {e}"))
        }
    })?;
    let source = String::from_utf8(bytes).map_err(|e| {
        CliError::bad(format!(
            "{name_or_path}: not UTF-8 text (invalid byte at offset {}); a vehicle file is TOML",
            e.utf8_error().valid_up_to()
        ))
    })?;
    Ok((source, name_or_path.to_string()))
}

fn list() -> CliResult<String> {
    let mut rows = Vec::new();
    for name in builtin::names() {
        let description = match builtin::load(name) {
            Ok(v) => v.description,
            Err(e) => format!("(does not parse: {e})"),
        };
        rows.push(vec![name.to_string(), description]);
    }
    let mut out = table(&["name", "description"], &rows);
    out.push_str(
        "\nShow one with `glidefish vehicle show NAME`; any vehicle file can be given by path.\n",
    );
    Ok(out)
}

/// `ok: FILE (NAME)`, then one line per value outside its usual band (still exit 0).
fn check(file: &str) -> CliResult<String> {
    let (doc, _) = resolve_document(file)?;
    let mut out = format!("ok: {file} ({})\n", doc.vehicle.name);
    for w in &doc.warnings {
        out.push_str(&format!("warning: {w}\n"));
    }
    Ok(out)
}

fn show(name_or_path: &str) -> CliResult<String> {
    let (doc, origin) = resolve_document(name_or_path)?;
    warn(&doc);
    let v = &doc.vehicle;
    let mut out = String::new();
    out.push_str(&format!("vehicle:     {}\n", v.name));
    if !v.description.is_empty() {
        out.push_str(&format!("description: {}\n", v.description));
    }
    if !doc.reference.is_empty() {
        out.push_str(&format!("reference:   {}\n", doc.reference));
    }
    out.push_str(&format!("source:      {origin}\n\n"));

    let rows: Vec<Vec<String>> = v
        .fields
        .iter()
        .map(|f| {
            let section = f
                .path
                .rsplit_once('.')
                .map_or(String::new(), |(s, _)| s.to_string());
            let si = if f.si_unit.is_empty() {
                format_number(f.si_value)
            } else {
                format!("{} {}", format_number(f.si_value), f.si_unit)
            };
            vec![
                section,
                f.symbol.clone(),
                f.written.clone(),
                si,
                f.provenance.to_string(),
                f.note.clone(),
            ]
        })
        .collect();
    out.push_str(&table(
        &["section", "symbol", "value", "SI", "provenance", "note"],
        &rows,
    ));

    out.push_str(&format!(
        "\nderived hydrodynamic coefficients (force = K·V², K = ½ρS·C; file form: {}):\n",
        doc.hydro_form.as_str()
    ));
    out.push_str(&table(
        &["coefficient", "value", "equation"],
        &hydro_rows(&v.hydro),
    ));

    let m = v.mass_matrix_diag();
    out.push_str(&format!(
        "\nmass matrix M = diag(m1+m̄, m2+m̄, m3+m̄) = diag({}, {}, {}) kg\n",
        format_number(m[0]),
        format_number(m[1]),
        format_number(m[2])
    ));
    out.push_str("actuators:\n");
    out.push_str(&table(
        &["actuator", "range", "dynamics"],
        &[
            actuator_row("m0", &v.actuators.m0, "kg", "kg/s"),
            actuator_row("r_p1", &v.actuators.r_p1, "m", "m/s"),
            actuator_row("tail δ", &v.actuators.tail, "rad", "rad/s"),
        ],
    ));
    Ok(out)
}

fn hydro_rows(h: &Hydrodynamics) -> Vec<Vec<String>> {
    let rows: [(&str, f64, &str, &str); 15] = [
        ("K_D0", h.k_d0, "kg/m", "(3.9)"),
        ("K_Dα", h.k_d_alpha, "kg/m/rad^2", "(3.9)"),
        ("K_Dδ", h.k_d_delta, "kg/m/rad^2", "(3.9)"),
        ("K_Sβ", h.k_s_beta, "kg/m/rad", "(3.10)"),
        ("K_Sδ", h.k_s_delta, "kg/m/rad", "(3.10)"),
        ("K_L0", h.k_l0, "kg/m", "(3.11)"),
        ("K_Lα", h.k_l_alpha, "kg/m/rad", "(3.11)"),
        ("K_MRβ", h.k_mr_beta, "kg/rad", "(3.12)"),
        ("K_q1", h.k_q[0], "kg*s/rad", "(3.12)"),
        ("K_M0", h.k_m0, "kg", "(3.13)"),
        ("K_MPα", h.k_mp_alpha, "kg/rad", "(3.13)"),
        ("K_q2", h.k_q[1], "kg*s/rad", "(3.13)"),
        ("K_MYβ", h.k_my_beta, "kg/rad", "(3.14)"),
        ("K_MYδ", h.k_my_delta, "kg/rad", "(3.14)"),
        ("K_q3", h.k_q[2], "kg*s/rad", "(3.14)"),
    ];
    rows.iter()
        .map(|(name, value, unit, eq)| {
            vec![
                name.to_string(),
                format!("{} {unit}", format_number(*value)),
                eq.to_string(),
            ]
        })
        .collect()
}

fn actuator_row(name: &str, a: &Actuator, unit: &str, rate_unit: &str) -> Vec<String> {
    let range = format!(
        "[{}, {}] {unit}",
        format_number(a.min),
        format_number(a.max)
    );
    let dynamics = if a.has_lag() {
        let rate = if a.rate_limit.is_finite() {
            format!(", rate ≤ {} {rate_unit}", format_number(a.rate_limit))
        } else {
            String::new()
        };
        format!(
            "first-order lag τ = {} s{rate}",
            format_number(a.time_constant)
        )
    } else {
        "ideal (acts at once)".to_string()
    };
    vec![name.to_string(), range, dynamics]
}

/// Left-aligned columns separated by two spaces; the last column is not padded.
fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let width = |s: &str| s.chars().count();
    let mut widths: Vec<usize> = header.iter().map(|h| width(h)).collect();
    for row in rows {
        for (i, cell) in row.iter().enumerate() {
            if i < widths.len() {
                widths[i] = widths[i].max(width(cell));
            }
        }
    }
    let mut out = String::new();
    let mut line = |cells: &[&str]| {
        let mut s = String::new();
        for (i, cell) in cells.iter().enumerate() {
            if i + 1 == cells.len() {
                s.push_str(cell);
            } else {
                s.push_str(cell);
                s.push_str(&" ".repeat(widths[i].saturating_sub(width(cell)) + 2));
            }
        }
        out.push_str(s.trim_end());
        out.push('\n');
    };
    line(header);
    let rule: Vec<String> = widths.iter().map(|w| "-".repeat(*w)).collect();
    let rule_refs: Vec<&str> = rule.iter().map(|s| s.as_str()).collect();
    line(&rule_refs);
    for row in rows {
        let cells: Vec<&str> = row.iter().map(|s| s.as_str()).collect();
        line(&cells);
    }
    out
}

/// Write to stdout; a closed pipe (`| head`) is not an error.
fn emit(text: &str) -> CliResult {
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|_| stdout.flush())
    {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::failed(format!(
            "cannot write to standard output: {e}"
        ))),
    }
}
