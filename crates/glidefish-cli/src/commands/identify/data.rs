//! Observation files of `glidefish identify`: which columns mean what, and the rows as
//! [`Observation`]s (SI units, angles in rad).
//!
//! A column is named `QUANTITY_UNIT`, the unit written with `_` for `/` (`m0_g`, `r_p1_cm`,
//! `theta_deg`, `w3_rad_s`, `V_m_s`), exactly as the dissertation's tables in
//! `crates/glidefish/data/dissertation/` are (Table 5.2: `m0_g, r_p1_cm, delta_deg, theta_deg, phi_deg,
//! w3_rad_s, V_m_s, alpha_deg, beta_deg, V_vertical_m_s, R_m`; Table 4.1: `wings, z_cg_cm,
//! r_p1_cm, m0_g, V_m_s, alpha_deg, theta_g_deg`). A file with a tail-angle column holds
//! steady spirals, one without holds steady glides. `sigma_COLUMN` gives a cell's standard
//! deviation in the column's unit; otherwise it is half a unit of the cell's last printed digit
//! ([`printed_rounding`]). Text columns: `wings`, `label`, and any `note…`.

use std::collections::BTreeSet;

use clap::ValueEnum;
use glidefish::dynamics::Controls;
use glidefish::identify::{printed_rounding, Measurement, MotionKind, Observation, Output};
use glidefish::units::{parse_quantity, Dimension};

use super::super::args::quantity;
use glidefish::datafile::{parse_number, DataFile as DataCsv, Row};
use crate::error::{CliError, CliResult};

/// What a data file's `V_vertical_*` and `R_*` columns mean.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Vertical {
    /// The physical vertical speed k·v (with the sideslip component v2) and its radius.
    #[default]
    Physical,
    /// The dissertation's variant without v2 (how Table 5.2's columns were computed).
    Dissertation,
}

/// How to read a data file.
#[derive(Debug, Clone, Default)]
pub struct DataSpec {
    /// Column quantities to fit (`theta`, `V`, `theta_g`, ...); empty: every state column
    /// present (θ, φ, ω3, V, α, β, θ_g), not the derived V_vertical and R.
    pub outputs: Vec<String>,
    /// σ for every cell of an output, SI: (`theta`, 0.1°).
    pub sigma: Vec<(String, f64)>,
    /// Keep only rows whose text column equals a value: (`wings`, `large`).
    pub select: Vec<(String, String)>,
    pub vertical: Vertical,
}

impl DataSpec {
    /// Parse `--sigma NAME=VALUE` flags (VALUE with the output's unit).
    pub fn parse_sigma(flags: &[String]) -> CliResult<Vec<(String, f64)>> {
        flags
            .iter()
            .map(|f| {
                let (name, value) = f
                    .split_once('=')
                    .ok_or_else(|| CliError::bad(format!("--sigma: \"{f}\" is not OUTPUT=VALUE (e.g. theta=0.1deg, V=0.002m/s)")))?;
                let name = name.trim();
                let q = quantity_of(name).ok_or_else(|| {
                    CliError::bad(format!("--sigma: unknown output \"{name}\" (outputs: {})", output_names().join(", ")))
                })?;
                let Role::Output(_) = q.role else {
                    return Err(CliError::bad(format!("--sigma: {name} is a control, not a fitted output (outputs: {})", output_names().join(", "))));
                };
                let v = quantity(&format!("--sigma {name}"), value, q.dim)?;
                if !(v > 0.0) {
                    return Err(CliError::bad(format!("--sigma {name}: must be positive (got {value})")));
                }
                Ok((name.to_string(), v))
            })
            .collect()
    }

    /// Parse `--select COLUMN=VALUE` flags.
    pub fn parse_select(flags: &[String]) -> CliResult<Vec<(String, String)>> {
        flags
            .iter()
            .map(|f| {
                f.split_once('=')
                    .map(|(a, b)| (a.trim().to_string(), b.trim().to_string()))
                    .ok_or_else(|| CliError::bad(format!("--select: \"{f}\" is not COLUMN=VALUE (e.g. wings=large)")))
            })
            .collect()
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    M0,
    Rp1,
    Tail,
    Zcg,
    Output(Output),
}

#[derive(Debug, Clone, Copy)]
struct Quantity {
    base: &'static str,
    role: Role,
    dim: Dimension,
}

/// Every column quantity (matched longest name first, so that `theta_g_deg` is θ_g, not θ).
const QUANTITIES: [Quantity; 18] = [
    Quantity { base: "V_vertical_dissertation", role: Role::Output(Output::VerticalSpeedDissertation), dim: Dimension::Speed },
    Quantity { base: "R_dissertation", role: Role::Output(Output::RadiusDissertation), dim: Dimension::Length },
    Quantity { base: "V_vertical", role: Role::Output(Output::VerticalSpeed), dim: Dimension::Speed },
    Quantity { base: "theta_g", role: Role::Output(Output::GlideAngle), dim: Dimension::Angle },
    Quantity { base: "theta", role: Role::Output(Output::Theta), dim: Dimension::Angle },
    Quantity { base: "alpha", role: Role::Output(Output::Alpha), dim: Dimension::Angle },
    Quantity { base: "delta", role: Role::Tail, dim: Dimension::Angle },
    Quantity { base: "r_p1", role: Role::Rp1, dim: Dimension::Length },
    Quantity { base: "z_cg", role: Role::Zcg, dim: Dimension::Length },
    Quantity { base: "beta", role: Role::Output(Output::Beta), dim: Dimension::Angle },
    Quantity { base: "tail", role: Role::Tail, dim: Dimension::Angle },
    Quantity { base: "phi", role: Role::Output(Output::Phi), dim: Dimension::Angle },
    Quantity { base: "rp1", role: Role::Rp1, dim: Dimension::Length },
    Quantity { base: "zcg", role: Role::Zcg, dim: Dimension::Length },
    Quantity { base: "m0", role: Role::M0, dim: Dimension::Mass },
    Quantity { base: "w3", role: Role::Output(Output::W3), dim: Dimension::AngularRate },
    Quantity { base: "V", role: Role::Output(Output::Speed), dim: Dimension::Speed },
    Quantity { base: "R", role: Role::Output(Output::Radius), dim: Dimension::Length },
];

/// The derived outputs: fitted only when named in `--outputs`.
const DERIVED: [&str; 4] = ["V_vertical", "R", "V_vertical_dissertation", "R_dissertation"];

fn quantity_of(base: &str) -> Option<Quantity> {
    QUANTITIES.iter().copied().find(|q| q.base == base)
}

fn output_names() -> Vec<&'static str> {
    QUANTITIES.iter().filter(|q| matches!(q.role, Role::Output(_))).map(|q| q.base).collect()
}

/// The accepted column forms, for messages.
fn accepted_columns() -> String {
    "m0_g, r_p1_cm, delta_deg (or tail_deg; spirals), z_cg_cm, theta_deg, phi_deg, w3_rad_s, V_m_s, alpha_deg, beta_deg, \
     V_vertical_m_s, R_m, V_vertical_dissertation_m_s, R_dissertation_m, theta_g_deg (any unit of the quantity, `_` for `/`), \
     sigma_<column>, and text columns wings, label, note*"
        .into()
}

/// One recognised numeric column.
#[derive(Debug, Clone)]
struct Column {
    index: usize,
    name: String,
    q: Quantity,
    /// SI per unit of the column.
    factor: f64,
    sigma: Option<usize>,
}

/// Split `theta_g_deg` into its quantity and unit factor; `None` if no quantity matches.
fn recognise(path: &str, name: &str) -> CliResult<Option<(Quantity, f64)>> {
    let mut candidates: Vec<Quantity> = QUANTITIES.to_vec();
    candidates.sort_by_key(|q| std::cmp::Reverse(q.base.len()));
    for q in candidates {
        if name == q.base {
            return Err(CliError::bad(format!(
                "{path}: column \"{name}\" needs its unit, e.g. {name}_{}",
                example_unit(q.dim)
            )));
        }
        let Some(unit) = name.strip_prefix(q.base).and_then(|r| r.strip_prefix('_')) else { continue };
        let unit_text = unit.replace('_', "/");
        let factor = parse_quantity(&format!("1 {unit_text}"), q.dim).map_err(|e| {
            CliError::bad(format!("{path}: column \"{name}\": the unit \"{unit_text}\" is wrong for {}: {e}", q.base))
        })?;
        return Ok(Some((q, factor)));
    }
    Ok(None)
}

fn example_unit(d: Dimension) -> &'static str {
    match d {
        Dimension::Mass => "g",
        Dimension::Length => "cm",
        Dimension::Angle => "deg",
        Dimension::AngularRate => "rad_s",
        Dimension::Speed => "m_s",
        _ => "SI",
    }
}

fn is_text_column(name: &str) -> bool {
    name == "wings" || name == "label" || name.starts_with("note")
}

/// The rows of a data file as observations, with what was read.
#[derive(Debug, Clone)]
pub struct Dataset {
    pub kind: MotionKind,
    pub observations: Vec<Observation>,
    /// Line number of each observation.
    pub lines: Vec<usize>,
    /// The fitted outputs, in file order, with their column names.
    pub fitted: Vec<(Output, String)>,
    /// Output columns present but not fitted.
    pub not_fitted: Vec<String>,
    /// How σ was obtained, one phrase per fitted column.
    pub sigma_sources: Vec<String>,
    /// Whether rows give z_cg.
    pub has_zcg: bool,
    /// Rows in the file, before `--select`.
    pub total_rows: usize,
}

/// Read the observations of a data file.
pub fn observations(csv: &DataCsv, spec: &DataSpec) -> CliResult<Dataset> {
    let path = csv.origin.clone();
    // columns
    let mut numeric: Vec<Column> = Vec::new();
    let mut sigma_cols: Vec<(usize, String)> = Vec::new();
    for (i, h) in csv.header.iter().enumerate() {
        if is_text_column(h) {
            continue;
        }
        if let Some(rest) = h.strip_prefix("sigma_") {
            sigma_cols.push((i, rest.to_string()));
            continue;
        }
        match recognise(&path, h)? {
            Some((q, factor)) => {
                if let Some(other) = numeric.iter().find(|c| c.q.role == q.role) {
                    return Err(CliError::bad(format!("{path}: columns \"{}\" and \"{h}\" give the same quantity", other.name)));
                }
                numeric.push(Column { index: i, name: h.clone(), q, factor, sigma: None });
            }
            None => {
                return Err(CliError::bad(format!(
                    "{path}: unknown column \"{h}\"; accepted columns: {}",
                    accepted_columns()
                )))
            }
        }
    }
    for (i, target) in sigma_cols {
        let c = numeric.iter_mut().find(|c| c.name == target).ok_or_else(|| {
            CliError::bad(format!("{path}: column \"sigma_{target}\" has no column \"{target}\" beside it"))
        })?;
        if !matches!(c.q.role, Role::Output(_)) {
            return Err(CliError::bad(format!("{path}: \"sigma_{target}\": {target} is a control, which is taken as exact")));
        }
        c.sigma = Some(i);
    }
    let find = |r: Role| numeric.iter().find(|c| c.q.role == r).cloned();
    let m0 = find(Role::M0).ok_or_else(|| CliError::bad(format!("{path}: no m0 column (e.g. m0_g); columns: {}", csv.header.join(", "))))?;
    let rp1 = find(Role::Rp1).ok_or_else(|| CliError::bad(format!("{path}: no r_p1 column (e.g. r_p1_cm); columns: {}", csv.header.join(", "))))?;
    let tail = find(Role::Tail);
    let zcg = find(Role::Zcg);
    let kind = if tail.is_some() { MotionKind::Spiral } else { MotionKind::Glide };

    // the output columns, mapped to the library's outputs
    let map = |o: Output| match (spec.vertical, o) {
        (Vertical::Dissertation, Output::VerticalSpeed) => Output::VerticalSpeedDissertation,
        (Vertical::Dissertation, Output::Radius) => Output::RadiusDissertation,
        _ => o,
    };
    let outputs: Vec<(Output, Column)> = numeric
        .iter()
        .filter_map(|c| match c.q.role {
            Role::Output(o) => Some((map(o), c.clone())),
            _ => None,
        })
        .collect();
    if outputs.is_empty() {
        return Err(CliError::bad(format!("{path}: no observed outputs; accepted columns: {}", accepted_columns())));
    }
    for (o, c) in &outputs {
        if !o.applies_to(kind) {
            return Err(CliError::bad(format!(
                "{path}: column \"{}\": a steady {} has no {} (a file with a tail-angle column holds spirals, one without holds glides)",
                c.name,
                kind.as_str(),
                c.q.base
            )));
        }
    }
    let mut fitted: Vec<(Output, Column)> = Vec::new();
    if spec.outputs.is_empty() {
        fitted.extend(outputs.iter().filter(|(_, c)| !DERIVED.contains(&c.q.base)).cloned());
        if fitted.is_empty() {
            fitted = outputs.clone();
        }
    } else {
        for name in &spec.outputs {
            let name = name.trim();
            let found = outputs.iter().find(|(_, c)| c.q.base == name).ok_or_else(|| {
                let present: Vec<&str> = outputs.iter().map(|(_, c)| c.q.base).collect();
                CliError::bad(format!("--outputs: {path} has no column for \"{name}\" (its outputs: {})", present.join(", ")))
            })?;
            if fitted.iter().any(|(o, _)| *o == found.0) {
                return Err(CliError::bad(format!("--outputs: \"{name}\" is given twice")));
            }
            fitted.push(found.clone());
        }
        fitted.sort_by_key(|(_, c)| c.index);
    }
    for (name, _) in &spec.sigma {
        if !fitted.iter().any(|(_, c)| c.q.base == name) {
            return Err(CliError::bad(format!("--sigma {name}: {name} is not a fitted output of {path}")));
        }
    }
    let not_fitted: Vec<String> =
        outputs.iter().filter(|(o, _)| !fitted.iter().any(|(f, _)| f == o)).map(|(_, c)| c.name.clone()).collect();
    let sigma_sources: Vec<String> = fitted
        .iter()
        .map(|(_, c)| {
            if let Some((_, v)) = spec.sigma.iter().find(|(n, _)| n == c.q.base) {
                format!("{}: {} {} (--sigma)", c.name, glidefish::units::format_number(*v), c.q.dim.si_unit())
            } else if let Some(s) = c.sigma {
                format!("{}: column {}", c.name, csv.header[s])
            } else {
                format!("{}: half a unit of each cell's last printed digit", c.name)
            }
        })
        .collect();

    // row selection
    for (col, _) in &spec.select {
        csv.col(col).map_err(|e| CliError::bad(format!("--select: {e}")))?;
    }
    let selected: Vec<&Row> = csv
        .rows
        .iter()
        .filter(|r| spec.select.iter().all(|(col, v)| csv.text(r, col).is_ok_and(|t| t == v)))
        .collect();
    if selected.is_empty() {
        let sel: Vec<String> = spec.select.iter().map(|(c, v)| format!("{c}={v}")).collect();
        return Err(CliError::bad(format!("--select {}: no row of {path} matches", sel.join(" "))));
    }
    if let Ok(w) = csv.col("wings") {
        let values: BTreeSet<&str> = selected.iter().map(|r| r.cells[w].as_str()).collect();
        if values.len() > 1 {
            return Err(CliError::bad(format!(
                "{path}: the rows are of {} vehicles (wings = {}); fit one at a time with --select wings=VALUE and the matching --vehicle",
                values.len(),
                values.into_iter().collect::<Vec<_>>().join(", ")
            )));
        }
    }

    let cell = |r: &Row, c: &Column| -> CliResult<f64> {
        let s = &r.cells[c.index];
        parse_number(s)
            .map(|v| v * c.factor)
            .ok_or_else(|| CliError::bad(format!("{}: column {}: \"{s}\" is not a number", csv.at(r), c.name)))
    };
    let label_col = csv.col("label").ok();
    let mut observations = Vec::new();
    let mut lines = Vec::new();
    for r in selected {
        let controls = Controls::new(cell(r, &m0)?, cell(r, &rp1)?, match &tail {
            Some(t) => cell(r, t)?,
            None => 0.0,
        });
        if tail.is_some() && controls.tail == 0.0 {
            return Err(CliError::bad(format!(
                "{}: tail angle 0 is a straight glide, not a spiral; put glides in a file without a tail-angle column",
                csv.at(r)
            )));
        }
        if controls.m0 == 0.0 {
            return Err(CliError::bad(format!("{}: m0 = 0 (neutral buoyancy) has no steady glide or spiral", csv.at(r))));
        }
        let z_cg = zcg.as_ref().map(|c| cell(r, c)).transpose()?;
        let mut measurements = Vec::new();
        for (o, c) in &fitted {
            let text = r.cells[c.index].as_str();
            if text.is_empty() {
                continue; // not measured in this row
            }
            let value = cell(r, c)?;
            let sigma = if let Some((_, v)) = spec.sigma.iter().find(|(n, _)| n == c.q.base) {
                *v
            } else if let Some(si) = c.sigma {
                let s = &r.cells[si];
                match parse_number(s) {
                    Some(v) if v > 0.0 => v * c.factor,
                    _ => {
                        return Err(CliError::bad(format!(
                            "{}: column {}: \"{s}\" is not a positive number",
                            csv.at(r),
                            csv.header[si]
                        )))
                    }
                }
            } else {
                printed_rounding(text).map(|v| v * c.factor).ok_or_else(|| {
                    CliError::bad(format!(
                        "{}: column {}: cannot tell the rounding of \"{text}\"; give its standard deviation in a column sigma_{} or with --sigma {}=VALUE",
                        csv.at(r),
                        c.name,
                        c.name,
                        c.q.base
                    ))
                })?
            };
            measurements.push(Measurement { output: *o, value, sigma });
        }
        if measurements.is_empty() {
            return Err(CliError::bad(format!("{}: no fitted output is given in this row", csv.at(r))));
        }
        let file = csv.file_name();
        let mut label = format!("{file}:{}", r.line);
        if let Some(l) = label_col.filter(|l| !r.cells[*l].is_empty()) {
            label = format!("{label} ({})", r.cells[l]);
        }
        observations.push(Observation { label, kind, controls, z_cg, measurements });
        lines.push(r.line);
    }
    Ok(Dataset {
        kind,
        observations,
        lines,
        fitted: fitted.into_iter().map(|(o, c)| (o, c.name)).collect(),
        not_fitted,
        sigma_sources,
        has_zcg: zcg.is_some(),
        total_rows: csv.rows.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn csv(text: &str) -> DataCsv {
        DataCsv::parse(text, "d.csv").unwrap()
    }

    #[test]
    fn table_5_2_layout() {
        let d = csv("m0_g,r_p1_cm,delta_deg,theta_deg,phi_deg,w3_rad_s,V_m_s,alpha_deg,beta_deg,V_vertical_m_s,R_m\n25,0.3,45,-44.5,-31.0,0.425,0.264,-0.914,4.10,0.182,0.450\n");
        let ds = observations(&d, &DataSpec::default()).unwrap();
        assert_eq!(ds.kind, MotionKind::Spiral);
        assert_eq!(ds.not_fitted, ["V_vertical_m_s", "R_m"]);
        let o = &ds.observations[0];
        assert!((o.controls.m0 - 0.025).abs() < 1e-15 && (o.controls.r_p1 - 0.003).abs() < 1e-15);
        assert_eq!(o.measurements.len(), 6);
        let th = o.measurements[0];
        assert_eq!(th.output, Output::Theta);
        assert!((th.value - (-44.5f64).to_radians()).abs() < 1e-12);
        assert!((th.sigma - 0.05f64.to_radians()).abs() < 1e-15);
        assert!((o.measurements[5].sigma - 0.005f64.to_radians()).abs() < 1e-15, "beta 4.10 → ±0.005°");
        assert_eq!(o.label, "d.csv:2");
        // the dissertation's V_vertical/R on request
        let spec = DataSpec { outputs: vec!["V_vertical".into(), "R".into()], vertical: Vertical::Dissertation, ..Default::default() };
        let ds = observations(&d, &spec).unwrap();
        assert_eq!(ds.observations[0].measurements[0].output, Output::VerticalSpeedDissertation);
        assert_eq!(ds.observations[0].measurements[1].output, Output::RadiusDissertation);
    }

    #[test]
    fn table_4_1_layout_needs_one_wing_set() {
        let text = "wings,z_cg_cm,r_p1_cm,m0_g,V_m_s,alpha_deg,theta_g_deg\nlarge,0.1,0.3,10,0.1129,3.0470,-29.5522\nsmall,0.1,0.3,10,0.1221,4.0658,-37.0187\n";
        let d = csv(text);
        let e = observations(&d, &DataSpec::default()).unwrap_err().to_string();
        assert!(e.contains("--select wings="), "{e}");
        let spec = DataSpec { select: vec![("wings".into(), "large".into())], ..Default::default() };
        let ds = observations(&d, &spec).unwrap();
        assert_eq!(ds.kind, MotionKind::Glide);
        assert!(ds.has_zcg);
        assert_eq!(ds.observations.len(), 1);
        assert!((ds.observations[0].z_cg.unwrap() - 0.001).abs() < 1e-15);
        assert_eq!(ds.fitted.iter().map(|f| f.0).collect::<Vec<_>>(), [Output::Speed, Output::Alpha, Output::GlideAngle]);
    }

    #[test]
    fn bad_files_name_the_column_or_line() {
        let e = |t: &str| observations(&csv(t), &DataSpec::default()).unwrap_err().to_string();
        assert!(e("m0_g,r_p1_cm,thetta_deg\n1,2,3\n").contains("unknown column \"thetta_deg\""));
        assert!(e("m0_g,r_p1_cm,theta\n1,2,3\n").contains("needs its unit, e.g. theta_deg"));
        assert!(e("m0_g,r_p1_cm,theta_m\n1,2,3\n").contains("the unit \"m\" is wrong for theta"));
        assert!(e("r_p1_cm,theta_deg\n1,2\n").contains("no m0 column"));
        assert!(e("m0_g,r_p1_cm,theta_deg\n1,2,x\n").starts_with("d.csv:2: column theta_deg: \"x\" is not a number"));
        assert!(e("m0_g,r_p1_cm,phi_deg\n1,2,3\n").contains("a steady glide has no phi"));
        assert!(e("m0_g,r_p1_cm,delta_deg,theta_deg\n1,2,0,3\n").contains("d.csv:2: tail angle 0"));
        assert!(e("m0_g,r_p1_cm,theta_deg,sigma_V_m_s\n1,2,3,4\n").contains("no column \"V_m_s\""));
    }

    #[test]
    fn sigma_columns_and_flags() {
        let d = csv("m0_g,r_p1_cm,theta_deg,sigma_theta_deg,V_m_s\n30,0.5,-40,0.2,0.2\n30,0.5,-40,,0.2\n");
        let spec = DataSpec { sigma: DataSpec::parse_sigma(&["V=1cm/s".into()]).unwrap(), ..Default::default() };
        let e = observations(&d, &spec).unwrap_err().to_string();
        assert!(e.starts_with("d.csv:3: column sigma_theta_deg"), "{e}");
        let d = csv("m0_g,r_p1_cm,theta_deg,sigma_theta_deg,V_m_s\n30,0.5,-40,0.2,0.2\n30,0.5,,,0.21\n");
        let ds = observations(&d, &spec).unwrap();
        let o = &ds.observations[0].measurements;
        assert!((o[0].sigma - 0.2f64.to_radians()).abs() < 1e-15);
        assert!((o[1].sigma - 0.01).abs() < 1e-15);
        assert_eq!(ds.observations[1].measurements.len(), 1, "an empty cell is not measured");
        assert!(DataSpec::parse_sigma(&["m0=1g".into()]).unwrap_err().to_string().contains("control"));
        assert!(DataSpec::parse_sigma(&["theta=1".into()]).is_err());
    }
}
