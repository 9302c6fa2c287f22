//! Observation files: which columns of a data file ([`crate::datafile`]) mean what, and the
//! rows as [`Observation`]s (SI units, angles in rad).
//!
//! A column is named `QUANTITY_UNIT`, the unit written with `_` for `/` (`m0_g`, `r_p1_cm`,
//! `theta_deg`, `w3_rad_s`, `V_m_s`), exactly as the dissertation's tables in
//! [`crate::reference`] are (Table 5.2: `m0_g, r_p1_cm, delta_deg, theta_deg, phi_deg,
//! w3_rad_s, V_m_s, alpha_deg, beta_deg, V_vertical_m_s, R_m`; Table 4.1: `wings, z_cg_cm,
//! r_p1_cm, m0_g, V_m_s, alpha_deg, theta_g_deg`). A file with a tail-angle column holds
//! steady spirals, one without holds steady glides. `sigma_COLUMN` gives a cell's standard
//! deviation in the column's unit; otherwise it is half a unit of the cell's last printed digit
//! ([`printed_rounding`]). Text columns: `wings`, `label`, and any `note…`.
//!
//! ```
//! use glidefish::identify::file::{observations, DataSpec};
//! let data = glidefish::reference::TABLE_5_2.data().unwrap();
//! let ds = observations(&data, &DataSpec::default()).unwrap();
//! assert_eq!(ds.observations.len(), 17);
//! assert_eq!(ds.not_fitted, ["V_vertical_m_s", "R_m"]);
//! ```

use std::collections::BTreeSet;

use super::{printed_rounding, Measurement, MotionKind, Observation, Output};
use crate::datafile::{parse_number, DataFile, DataFileError, Row};
use crate::dynamics::Controls;
use crate::units::{format_number, parse_quantity, Dimension, UnitError};

/// What a data file's `V_vertical_*` and `R_*` columns mean.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Vertical {
    /// The physical vertical speed k·v (with the sideslip component v2) and its radius.
    #[default]
    Physical,
    /// The dissertation's variant without v2 (how Table 5.2's columns were computed).
    Dissertation,
}

/// How to read a data file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DataSpec {
    /// Column quantities to fit (`theta`, `V`, `theta_g`, ...); empty: every state column
    /// present (θ, φ, ω3, V, α, β, θ_g), not the derived V_vertical and R.
    pub outputs: Vec<String>,
    /// σ for every cell of an output, SI: (`theta`, 0.1°); see [`sigma_rule`].
    pub sigma: Vec<(String, f64)>,
    /// Keep only rows whose text column equals a value: (`wings`, `large`).
    pub select: Vec<(String, String)>,
    pub vertical: Vertical,
}

/// What is wrong with an observation file or with how it is to be read. Messages name the
/// file (and line), the column and what is allowed; the request fields are named as the
/// command-line options that set them (`--outputs`, `--sigma`, `--select`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ObservationFileError {
    #[error(transparent)]
    Data(#[from] DataFileError),
    #[error("{origin}: column \"{column}\" needs its unit, e.g. {column}_{example}")]
    NeedsUnit { origin: String, column: String, example: &'static str },
    #[error("{origin}: column \"{column}\": the unit \"{unit}\" is wrong for {quantity}: {source}")]
    WrongUnit { origin: String, column: String, unit: String, quantity: &'static str, source: UnitError },
    #[error("{origin}: columns \"{first}\" and \"{second}\" give the same quantity")]
    SameQuantity { origin: String, first: String, second: String },
    #[error("{origin}: unknown column \"{column}\"; accepted columns: {}", accepted_columns())]
    UnknownColumn { origin: String, column: String },
    #[error("{origin}: column \"sigma_{column}\" has no column \"{column}\" beside it")]
    SigmaWithoutColumn { origin: String, column: String },
    #[error("{origin}: \"sigma_{column}\": {column} is a control, which is taken as exact")]
    SigmaOfControl { origin: String, column: String },
    #[error("{origin}: no {quantity} column (e.g. {example}); columns: {}", columns.join(", "))]
    MissingControl { origin: String, quantity: &'static str, example: &'static str, columns: Vec<String> },
    #[error("{origin}: no observed outputs; accepted columns: {}", accepted_columns())]
    NoOutputs { origin: String },
    #[error("{origin}: column \"{column}\": a steady {} has no {quantity} (a file with a tail-angle column holds spirals, one without holds glides)", kind.as_str())]
    NotAnOutputOf { origin: String, column: String, kind: MotionKind, quantity: &'static str },
    #[error("--outputs: {origin} has no column for \"{name}\" (its outputs: {})", present.join(", "))]
    OutputNotInFile { origin: String, name: String, present: Vec<&'static str> },
    #[error("--outputs: \"{name}\" is given twice")]
    OutputTwice { name: String },
    #[error("--sigma {name}: {name} is not a fitted output of {origin}")]
    SigmaNotFitted { origin: String, name: String },
    #[error("--sigma: unknown output \"{name}\" (outputs: {})", output_names().join(", "))]
    UnknownOutput { name: String },
    #[error("--sigma: {name} is a control, not a fitted output (outputs: {})", output_names().join(", "))]
    SigmaOfControlName { name: String },
    #[error("--sigma {name}: must be positive (got {value})")]
    SigmaNotPositive { name: String, value: String },
    /// A σ outside [`SIGMA_RANGE`] (SI): 1/σ² of a tiny one overflows and χ² becomes inf.
    #[error("--sigma {name}: {value} is {si:e} {unit}, outside the range of a standard deviation, {:e} to {:e} {unit} (a smaller σ makes 1/σ² overflow)", SIGMA_RANGE.0, SIGMA_RANGE.1)]
    SigmaOutOfRange { name: String, value: String, si: f64, unit: &'static str },
    #[error("--select: {0}")]
    SelectColumn(DataFileError),
    #[error("--select {}: no row of {origin} matches", select.iter().map(|(c, v)| format!("{c}={v}")).collect::<Vec<_>>().join(" "))]
    NoRowSelected { origin: String, select: Vec<(String, String)> },
    #[error("{origin}: the rows are of {} vehicles (wings = {}); fit one at a time with --select wings=VALUE and the matching --vehicle", values.len(), values.join(", "))]
    SeveralVehicles { origin: String, values: Vec<String> },
    #[error("{at}: tail angle 0 is a straight glide, not a spiral; put glides in a file without a tail-angle column")]
    ZeroTail { at: String },
    #[error("{at}: m0 = 0 (neutral buoyancy) has no steady glide or spiral")]
    ZeroM0 { at: String },
    #[error("{at}: column {column}: \"{text}\" is not a positive number")]
    SigmaCell { at: String, column: String, text: String },
    /// A cell's σ (from a sigma column or the cell's rounding) outside [`SIGMA_RANGE`] (SI).
    #[error("{at}: column {column}: the standard deviation {si:e} {unit} is outside {:e} to {:e} {unit} (a smaller σ makes 1/σ² overflow)", SIGMA_RANGE.0, SIGMA_RANGE.1)]
    SigmaCellOutOfRange { at: String, column: String, si: f64, unit: &'static str },
    #[error("{at}: column {column}: cannot tell the rounding of \"{text}\"; give its standard deviation in a column sigma_{column} or with --sigma {quantity}=VALUE")]
    UnknownRounding { at: String, column: String, text: String, quantity: &'static str },
    #[error("{at}: no fitted output is given in this row")]
    NoMeasurement { at: String },
}

/// The dimension of an output named by its column quantity (`theta`, `V`, `w3`, ...), for
/// reading a σ with its unit; an error if the name is not an output.
pub fn output_dimension(name: &str) -> Result<Dimension, ObservationFileError> {
    let q = quantity_of(name).ok_or_else(|| ObservationFileError::UnknownOutput { name: name.to_string() })?;
    let Role::Output(_) = q.role else {
        return Err(ObservationFileError::SigmaOfControlName { name: name.to_string() });
    };
    Ok(q.dim)
}

/// The allowed standard deviations, in SI units (rad, m/s, m, rad/s): 1/σ² stays below
/// 10²⁰⁰, so that χ² = Σ((predicted − observed)/σ)² is finite for any difference below 10⁵⁰.
pub const SIGMA_RANGE: (f64, f64) = (1e-100, 1e100);

fn sigma_in_range(sigma: f64) -> bool {
    (SIGMA_RANGE.0..=SIGMA_RANGE.1).contains(&sigma)
}

/// A σ rule (`theta` = 0.1° for every cell of the output), checked: the name is an output and
/// σ is positive and within [`SIGMA_RANGE`] (`written` is the value as the user wrote it, for
/// the message).
pub fn sigma_rule(name: &str, sigma: f64, written: &str) -> Result<(String, f64), ObservationFileError> {
    let dim = output_dimension(name)?;
    if !(sigma > 0.0) {
        return Err(ObservationFileError::SigmaNotPositive { name: name.to_string(), value: written.to_string() });
    }
    if !sigma_in_range(sigma) {
        return Err(ObservationFileError::SigmaOutOfRange { name: name.to_string(), value: written.to_string(), si: sigma, unit: dim.si_unit() });
    }
    Ok((name.to_string(), sigma))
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
    Quantity { base: "V_vertical_dissertation", role: Role::Output(Output::VerticalSpeedDissertation), dim: Dimension::SPEED },
    Quantity { base: "R_dissertation", role: Role::Output(Output::RadiusDissertation), dim: Dimension::LENGTH },
    Quantity { base: "V_vertical", role: Role::Output(Output::VerticalSpeed), dim: Dimension::SPEED },
    Quantity { base: "theta_g", role: Role::Output(Output::GlideAngle), dim: Dimension::ANGLE },
    Quantity { base: "theta", role: Role::Output(Output::Theta), dim: Dimension::ANGLE },
    Quantity { base: "alpha", role: Role::Output(Output::Alpha), dim: Dimension::ANGLE },
    Quantity { base: "delta", role: Role::Tail, dim: Dimension::ANGLE },
    Quantity { base: "r_p1", role: Role::Rp1, dim: Dimension::LENGTH },
    Quantity { base: "z_cg", role: Role::Zcg, dim: Dimension::LENGTH },
    Quantity { base: "beta", role: Role::Output(Output::Beta), dim: Dimension::ANGLE },
    Quantity { base: "tail", role: Role::Tail, dim: Dimension::ANGLE },
    Quantity { base: "phi", role: Role::Output(Output::Phi), dim: Dimension::ANGLE },
    Quantity { base: "rp1", role: Role::Rp1, dim: Dimension::LENGTH },
    Quantity { base: "zcg", role: Role::Zcg, dim: Dimension::LENGTH },
    Quantity { base: "m0", role: Role::M0, dim: Dimension::MASS },
    Quantity { base: "w3", role: Role::Output(Output::W3), dim: Dimension::ANGULAR_RATE },
    Quantity { base: "V", role: Role::Output(Output::Speed), dim: Dimension::SPEED },
    Quantity { base: "R", role: Role::Output(Output::Radius), dim: Dimension::LENGTH },
];

/// The derived outputs: fitted only when named in `--outputs`.
const DERIVED: [&str; 4] = ["V_vertical", "R", "V_vertical_dissertation", "R_dissertation"];

fn quantity_of(base: &str) -> Option<Quantity> {
    QUANTITIES.iter().copied().find(|q| q.base == base)
}

pub fn output_names() -> Vec<&'static str> {
    QUANTITIES.iter().filter(|q| matches!(q.role, Role::Output(_))).map(|q| q.base).collect()
}

/// The accepted column forms, for messages.
pub fn accepted_columns() -> String {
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
fn recognise(origin: &str, name: &str) -> Result<Option<(Quantity, f64)>, ObservationFileError> {
    let mut candidates: Vec<Quantity> = QUANTITIES.to_vec();
    candidates.sort_by_key(|q| std::cmp::Reverse(q.base.len()));
    for q in candidates {
        if name == q.base {
            return Err(ObservationFileError::NeedsUnit { origin: origin.to_string(), column: name.to_string(), example: example_unit(q.dim) });
        }
        let Some(unit) = name.strip_prefix(q.base).and_then(|r| r.strip_prefix('_')) else { continue };
        let unit_text = unit.replace('_', "/");
        let factor = parse_quantity(&format!("1 {unit_text}"), q.dim).map_err(|source| ObservationFileError::WrongUnit {
            origin: origin.to_string(),
            column: name.to_string(),
            unit: unit_text.clone(),
            quantity: q.base,
            source,
        })?;
        return Ok(Some((q, factor)));
    }
    Ok(None)
}

fn example_unit(d: Dimension) -> &'static str {
    match d {
        Dimension::MASS => "g",
        Dimension::LENGTH => "cm",
        Dimension::ANGLE => "deg",
        Dimension::ANGULAR_RATE => "rad_s",
        Dimension::SPEED => "m_s",
        _ => "SI",
    }
}

fn is_text_column(name: &str) -> bool {
    name == "wings" || name == "label" || name.starts_with("note")
}

/// The rows of a data file as observations, with what was read.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// The file's path or name.
    pub origin: String,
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
    /// Rows in the file, before the selection.
    pub total_rows: usize,
}

/// Read the observations of a data file.
pub fn observations(csv: &DataFile, spec: &DataSpec) -> Result<Dataset, ObservationFileError> {
    use ObservationFileError as E;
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
                    return Err(E::SameQuantity { origin: path, first: other.name.clone(), second: h.clone() });
                }
                numeric.push(Column { index: i, name: h.clone(), q, factor, sigma: None });
            }
            None => return Err(E::UnknownColumn { origin: path, column: h.clone() }),
        }
    }
    for (i, target) in sigma_cols {
        let Some(c) = numeric.iter_mut().find(|c| c.name == target) else {
            return Err(E::SigmaWithoutColumn { origin: path, column: target });
        };
        if !matches!(c.q.role, Role::Output(_)) {
            return Err(E::SigmaOfControl { origin: path, column: target });
        }
        c.sigma = Some(i);
    }
    let find = |r: Role| numeric.iter().find(|c| c.q.role == r).cloned();
    let missing = |quantity, example| E::MissingControl { origin: path.clone(), quantity, example, columns: csv.header.clone() };
    let m0 = find(Role::M0).ok_or_else(|| missing("m0", "m0_g"))?;
    let rp1 = find(Role::Rp1).ok_or_else(|| missing("r_p1", "r_p1_cm"))?;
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
        return Err(E::NoOutputs { origin: path });
    }
    for (o, c) in &outputs {
        if !o.applies_to(kind) {
            return Err(E::NotAnOutputOf { origin: path, column: c.name.clone(), kind, quantity: c.q.base });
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
            let Some(found) = outputs.iter().find(|(_, c)| c.q.base == name) else {
                let present: Vec<&'static str> = outputs.iter().map(|(_, c)| c.q.base).collect();
                return Err(E::OutputNotInFile { origin: path, name: name.to_string(), present });
            };
            if fitted.iter().any(|(o, _)| *o == found.0) {
                return Err(E::OutputTwice { name: name.to_string() });
            }
            fitted.push(found.clone());
        }
        fitted.sort_by_key(|(_, c)| c.index);
    }
    for (name, _) in &spec.sigma {
        if !fitted.iter().any(|(_, c)| c.q.base == name) {
            return Err(E::SigmaNotFitted { origin: path, name: name.clone() });
        }
    }
    let not_fitted: Vec<String> =
        outputs.iter().filter(|(o, _)| !fitted.iter().any(|(f, _)| f == o)).map(|(_, c)| c.name.clone()).collect();
    let sigma_sources: Vec<String> = fitted
        .iter()
        .map(|(_, c)| {
            if let Some((_, v)) = spec.sigma.iter().find(|(n, _)| n == c.q.base) {
                format!("{}: {} {} (--sigma)", c.name, format_number(*v), c.q.dim.si_unit())
            } else if let Some(s) = c.sigma {
                format!("{}: column {}", c.name, csv.header[s])
            } else {
                format!("{}: half a unit of each cell's last printed digit", c.name)
            }
        })
        .collect();

    // row selection
    for (col, _) in &spec.select {
        csv.col(col).map_err(E::SelectColumn)?;
    }
    let selected: Vec<&Row> =
        csv.rows.iter().filter(|r| spec.select.iter().all(|(col, v)| csv.text(r, col).is_ok_and(|t| t == v))).collect();
    if selected.is_empty() {
        return Err(E::NoRowSelected { origin: path, select: spec.select.clone() });
    }
    if let Ok(w) = csv.col("wings") {
        let values: BTreeSet<&str> = selected.iter().map(|r| r.cells[w].as_str()).collect();
        if values.len() > 1 {
            return Err(E::SeveralVehicles { origin: path, values: values.into_iter().map(String::from).collect() });
        }
    }

    let cell = |r: &Row, c: &Column| -> Result<f64, ObservationFileError> {
        let s = &r.cells[c.index];
        parse_number(s).map(|v| v * c.factor).ok_or_else(|| csv.not_a_number(r, &c.name, s).into())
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
            return Err(E::ZeroTail { at: csv.at(r) });
        }
        if controls.m0 == 0.0 {
            return Err(E::ZeroM0 { at: csv.at(r) });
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
                    _ => return Err(E::SigmaCell { at: csv.at(r), column: csv.header[si].clone(), text: s.clone() }),
                }
            } else {
                printed_rounding(text).map(|v| v * c.factor).ok_or_else(|| E::UnknownRounding {
                    at: csv.at(r),
                    column: c.name.clone(),
                    text: text.to_string(),
                    quantity: c.q.base,
                })?
            };
            if !sigma_in_range(sigma) {
                return Err(E::SigmaCellOutOfRange { at: csv.at(r), column: c.name.clone(), si: sigma, unit: c.q.dim.si_unit() });
            }
            measurements.push(Measurement { output: *o, value, sigma });
        }
        if measurements.is_empty() {
            return Err(E::NoMeasurement { at: csv.at(r) });
        }
        let mut label = format!("{}:{}", csv.file_name(), r.line);
        if let Some(l) = label_col.filter(|l| !r.cells[*l].is_empty()) {
            label = format!("{label} ({})", r.cells[l]);
        }
        observations.push(Observation { label, kind, controls, z_cg, measurements });
        lines.push(r.line);
    }
    Ok(Dataset {
        origin: path,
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

    fn csv(text: &str) -> DataFile {
        DataFile::parse(text, "d.csv").unwrap()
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
        let spec = DataSpec { sigma: vec![sigma_rule("V", 0.01, "1cm/s").unwrap()], ..Default::default() };
        let e = observations(&d, &spec).unwrap_err().to_string();
        assert!(e.starts_with("d.csv:3: column sigma_theta_deg"), "{e}");
        let d = csv("m0_g,r_p1_cm,theta_deg,sigma_theta_deg,V_m_s\n30,0.5,-40,0.2,0.2\n30,0.5,,,0.21\n");
        let ds = observations(&d, &spec).unwrap();
        let o = &ds.observations[0].measurements;
        assert!((o[0].sigma - 0.2f64.to_radians()).abs() < 1e-15);
        assert!((o[1].sigma - 0.01).abs() < 1e-15);
        assert_eq!(ds.observations[1].measurements.len(), 1, "an empty cell is not measured");
        assert!(output_dimension("m0").unwrap_err().to_string().contains("control"));
        assert_eq!(output_dimension("w3").unwrap(), Dimension::ANGULAR_RATE);
        assert!(output_dimension("thetta").unwrap_err().to_string().contains("unknown output"));
        assert_eq!(sigma_rule("theta", -1.0, "-1deg").unwrap_err().to_string(), "--sigma theta: must be positive (got -1deg)");
    }
}
