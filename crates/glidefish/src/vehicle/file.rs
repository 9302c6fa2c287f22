//! The vehicle file: TOML with units and provenance, and its validating parser.
//!
//! The format is documented field by field in `docs/vehicle-file.md`; in short:
//!
//! ```toml
//! [vehicle]
//! name = "miniature-glider"
//! description = "Lab miniature underwater glider (Table 5.1)"
//! reference = "F. Zhang, dissertation, Table 5.1"
//!
//! [environment]
//! g = "9.8 m/s^2"
//! rho = "1000 kg/m^3"
//!
//! [mass]
//! m1 = { value = "3.88 kg", provenance = "printed", note = "Table 5.1" }
//! # ... m2, m3, movable, rp2, rp3, mw_rw1, mw_rw2, mw_rw3, J1, J2, J3
//!
//! [hydrodynamics]
//! form = "dimensionless"          # or "dimensional"
//! S = "0.012 m^2"
//! CD0 = 0.45275
//! # ... CD_alpha, CD_delta, CS_beta, CS_delta, CL0, CL_alpha, CM0, CMP_alpha,
//! #     CMR_beta, CMY_beta, CMY_delta, Kq1, Kq2, Kq3
//!
//! [actuators.m0]
//! min = "-50 g"
//! max = "50 g"
//! rate_limit = "2 g/s"            # optional; needs time_constant > 0
//! time_constant = "0.5 s"         # optional; absent = ideal actuator
//! # [actuators.rp1], [actuators.tail] alike
//! ```
//!
//! Every dimensional value carries its unit. A value is a string (`"3.88 kg"`) or an inline
//! table `{ value = "3.88 kg", provenance = "printed", note = "Table 5.1" }`; dimensionless
//! coefficients may also be plain TOML numbers. The parser walks the TOML document with its
//! byte spans (`toml::de::DeTable`), so every error names the origin, the line, the field path,
//! the offending value and what is allowed. It never panics.

use std::fmt;
use std::ops::Range;

use toml::de::{DeString, DeTable, DeValue};
use toml::Spanned;

use super::{Actuator, Actuators, Environment, Hydrodynamics, MassProperties, Vehicle};
use crate::units::{self, Dimension, UnitError};

/// Where a parameter value comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Provenance {
    /// Printed in the dissertation (`"printed"`).
    Printed,
    /// The unrounded CFD value of §3.2.2 (`"cfd-unrounded"`).
    CfdUnrounded,
    /// Identified from data, e.g. by a least-squares fit of a table (`"identified"`).
    Identified,
    /// Not printed anywhere: chosen, with the reason in the note (`"assumed"`).
    Assumed,
    /// The file gave no provenance (a plain string value).
    Unspecified,
}

impl Provenance {
    /// The spellings a file may use, in order.
    pub const FILE_SPELLINGS: [&'static str; 4] =
        ["printed", "cfd-unrounded", "identified", "assumed"];

    /// The file spelling (`"unspecified"` for [`Provenance::Unspecified`]).
    pub fn as_str(self) -> &'static str {
        match self {
            Provenance::Printed => "printed",
            Provenance::CfdUnrounded => "cfd-unrounded",
            Provenance::Identified => "identified",
            Provenance::Assumed => "assumed",
            Provenance::Unspecified => "unspecified",
        }
    }

    /// Read a file spelling.
    pub fn from_file(text: &str) -> Option<Provenance> {
        match text {
            "printed" => Some(Provenance::Printed),
            "cfd-unrounded" => Some(Provenance::CfdUnrounded),
            "identified" => Some(Provenance::Identified),
            "assumed" => Some(Provenance::Assumed),
            _ => None,
        }
    }
}

impl fmt::Display for Provenance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One parameter as the file wrote it, for display (`glidefish vehicle show`).
#[derive(Debug, Clone, PartialEq)]
pub struct FieldInfo {
    /// Dotted path in the file: `"mass.m1"`, `"actuators.tail.max"`.
    pub path: String,
    /// The key: `"m1"`, `"max"`.
    pub symbol: String,
    /// The value as written: `"3.88 kg"` (for a plain TOML number, its literal).
    pub written: String,
    /// The value in SI units.
    pub si_value: f64,
    /// The SI unit of `si_value` ("" for a dimensionless number).
    pub si_unit: &'static str,
    pub provenance: Provenance,
    pub note: String,
    /// What the parameter is.
    pub description: &'static str,
}

/// Which hydrodynamic form a file used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HydroForm {
    /// `force = ½ρV²S·C` (eqs 3.9–3.14): S and the C coefficients.
    Dimensionless,
    /// `force = K·V²`: the K coefficients directly.
    Dimensional,
}

impl HydroForm {
    /// The file spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            HydroForm::Dimensionless => "dimensionless",
            HydroForm::Dimensional => "dimensional",
        }
    }
}

/// Everything a vehicle file says: the [`Vehicle`] plus the bibliographic header.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleDocument {
    pub vehicle: Vehicle,
    /// `[vehicle] reference` ("" if absent).
    pub reference: String,
    /// The form `[hydrodynamics]` was written in.
    pub hydro_form: HydroForm,
}

/// Where in which file something went wrong: displayed as `origin:line` (or `origin`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// File path, or `builtin:NAME`.
    pub origin: String,
    /// 1-based line, where known.
    pub line: Option<usize>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}", self.origin, line),
            None => f.write_str(&self.origin),
        }
    }
}

/// A vehicle file that cannot be used. The message names the origin and line
/// (`path/to/file.toml:12:`), the field path, the offending value and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VehicleError {
    /// No built-in vehicle has this name.
    #[error("no built-in vehicle `{name}`; built-in vehicles: {}", known.join(", "))]
    UnknownBuiltin { at: Location, name: String, known: Vec<&'static str> },
    /// The text is not TOML.
    #[error("{at}: TOML syntax error: {message}")]
    Syntax { at: Location, message: String },
    /// Nothing (or only comments) in the file.
    #[error(
        "{at}: the file is empty; a vehicle file needs the tables {} (see docs/vehicle-file.md)",
        table_list()
    )]
    Empty { at: Location },
    /// A key or table the format does not have.
    #[error("{at}: unknown {kind} `{path}`; {allowed}")]
    UnknownField {
        at: Location,
        path: String,
        /// "field" or "table".
        kind: &'static str,
        /// The names allowed there (and a suggestion, if one is close).
        allowed: String,
    },
    /// A required key or table is absent.
    #[error("{at}: missing {kind} `{path}`: {expected}")]
    MissingField {
        at: Location,
        path: String,
        kind: &'static str,
        expected: String,
    },
    /// A value of the wrong TOML type (a boolean where a quantity belongs, ...).
    #[error("{at}: {path}: expected {expected}, found {found}")]
    WrongType {
        at: Location,
        path: String,
        expected: String,
        found: String,
    },
    /// The value's number or unit cannot be read (see [`UnitError`]).
    #[error("{at}: {path}: {error}")]
    Unit {
        at: Location,
        path: String,
        /// Boxed to keep the error small.
        error: Box<UnitError>,
    },
    /// A plain TOML number where a dimensional quantity belongs.
    #[error("{at}: {path} = {written} has no unit; {} needs one of: {}, written inside a string, e.g. {} = \"{written} {}\"",
        article(*.expected), .expected.accepted().join(", "), last_key(.path), .expected.accepted()[0])]
    BareNumber {
        at: Location,
        path: String,
        written: String,
        expected: Dimension,
    },
    /// A readable value outside the allowed range (a negative mass, g ≤ 0, ...).
    #[error("{at}: {path} = \"{written}\": {allowed}")]
    OutOfRange {
        at: Location,
        path: String,
        written: String,
        allowed: String,
    },
    /// `provenance = "..."` with a spelling the format does not know.
    #[error("{at}: {path}: unknown provenance \"{written}\"; allowed: {}", Provenance::FILE_SPELLINGS.join(", "))]
    UnknownProvenance {
        at: Location,
        path: String,
        written: String,
    },
    /// A coefficient of the other hydrodynamic form.
    #[error("{at}: {path} belongs to the {other} form of [hydrodynamics], but this file says form = \"{form}\"; the {form} form takes: {allowed}")]
    OtherForm {
        at: Location,
        path: String,
        form: &'static str,
        other: &'static str,
        allowed: String,
    },
    /// Values that are fine one by one but not together (min > max, a rate limit on an
    /// ideal actuator).
    #[error("{at}: {path}: {message}")]
    Inconsistent {
        at: Location,
        path: String,
        message: String,
    },
}

impl VehicleError {
    /// Where the error is.
    pub fn location(&self) -> &Location {
        match self {
            VehicleError::Syntax { at, .. }
            | VehicleError::UnknownBuiltin { at, .. }
            | VehicleError::Empty { at }
            | VehicleError::UnknownField { at, .. }
            | VehicleError::MissingField { at, .. }
            | VehicleError::WrongType { at, .. }
            | VehicleError::Unit { at, .. }
            | VehicleError::BareNumber { at, .. }
            | VehicleError::OutOfRange { at, .. }
            | VehicleError::UnknownProvenance { at, .. }
            | VehicleError::OtherForm { at, .. }
            | VehicleError::Inconsistent { at, .. } => at,
        }
    }

    /// The 1-based line, where known.
    pub fn line(&self) -> Option<usize> {
        self.location().line
    }

    /// The dotted field path the error is about, if it is about one.
    pub fn path(&self) -> Option<&str> {
        match self {
            VehicleError::Syntax { .. } | VehicleError::Empty { .. } | VehicleError::UnknownBuiltin { .. } => None,
            VehicleError::UnknownField { path, .. }
            | VehicleError::MissingField { path, .. }
            | VehicleError::WrongType { path, .. }
            | VehicleError::Unit { path, .. }
            | VehicleError::BareNumber { path, .. }
            | VehicleError::OutOfRange { path, .. }
            | VehicleError::UnknownProvenance { path, .. }
            | VehicleError::OtherForm { path, .. }
            | VehicleError::Inconsistent { path, .. } => Some(path),
        }
    }
}

fn article(d: Dimension) -> String {
    let name = d.name();
    let a = if name.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    };
    format!("{a} {name}")
}

fn last_key(path: &str) -> &str {
    let key = path.rsplit('.').next().unwrap_or(path);
    if key == "value" {
        // `mass.m1.value` inside an inline table: the example is `value = "..."`.
        "value"
    } else {
        key
    }
}

fn table_list() -> String {
    TABLES
        .iter()
        .map(|t| format!("[{t}]"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Parse a vehicle file. `origin` (a path, or `builtin:NAME`) is used in messages.
pub fn parse_vehicle(source: &str, origin: &str) -> Result<Vehicle, VehicleError> {
    parse_vehicle_document(source, origin).map(|d| d.vehicle)
}

/// Parse a vehicle file, keeping the header fields that [`Vehicle`] does not hold.
pub fn parse_vehicle_document(source: &str, origin: &str) -> Result<VehicleDocument, VehicleError> {
    Parser { source, origin }.document()
}

/// The byte range, in `source`, of the value of the field at the dotted `path`
/// (`"mass.mw_rw3"`, `"actuators.tail.max"`): the value exactly as written — a quoted string,
/// a number, or an inline table `{ value = ..., ... }`. `None` if the text is not TOML or has
/// no such field. For editing a vehicle file in place, keeping its comments and order
/// (`glidefish::vehicle::writer::update_vehicle_source`).
///
/// ```
/// let src = "[mass]\nmw_rw3 = { value = \"0.006 kg*m\" } # bottom-heavy\n";
/// let span = glidefish::vehicle::file::field_value_span(src, "mass.mw_rw3").unwrap();
/// assert_eq!(&src[span], "{ value = \"0.006 kg*m\" }");
/// ```
pub fn field_value_span(source: &str, path: &str) -> Option<Range<usize>> {
    let bom = if source.starts_with('\u{feff}') { '\u{feff}'.len_utf8() } else { 0 };
    let text = &source[bom..];
    let root = DeTable::parse(text).ok()?;
    let mut table: &DeTable<'_> = root.get_ref();
    let mut keys = path.split('.').peekable();
    while let Some(key) = keys.next() {
        let (_, v) = find(table, key)?;
        if keys.peek().is_none() {
            let span = v.span();
            return Some(span.start + bom..span.end + bom);
        }
        match v.get_ref() {
            DeValue::Table(t) => table = t,
            _ => return None,
        }
    }
    None
}

// ---------------------------------------------------------------------------------------
// The format: tables and fields.

/// Top-level tables, in the order a file should write them.
const TABLES: [&str; 7] = [
    "vehicle",
    "environment",
    "mass",
    "hydrodynamics",
    "actuators.m0",
    "actuators.rp1",
    "actuators.tail",
];
const ROOT_KEYS: [&str; 5] = [
    "vehicle",
    "environment",
    "mass",
    "hydrodynamics",
    "actuators",
];
const VEHICLE_KEYS: [&str; 3] = ["name", "description", "reference"];
const VALUE_KEYS: [&str; 3] = ["value", "provenance", "note"];
const ACTUATOR_NAMES: [&str; 3] = ["m0", "rp1", "tail"];
const ACTUATOR_KEYS: [&str; 4] = ["min", "max", "rate_limit", "time_constant"];

#[derive(Clone, Copy, PartialEq, Eq)]
enum Rule {
    Any,
    Positive,
    NonNegative,
}

struct Spec {
    key: &'static str,
    dim: Dimension,
    rule: Rule,
    description: &'static str,
}

const fn spec(key: &'static str, dim: Dimension, rule: Rule, description: &'static str) -> Spec {
    Spec {
        key,
        dim,
        rule,
        description,
    }
}

use Dimension as D;

#[rustfmt::skip]
const ENVIRONMENT: [Spec; 2] = [
    spec("g", D::ACCELERATION, Rule::Positive, "gravitational acceleration g"),
    spec("rho", D::DENSITY, Rule::Positive, "water density ρ"),
];

#[rustfmt::skip]
const MASS: [Spec; 12] = [
    spec("m1", D::MASS, Rule::Positive, "body + added mass along body x, excluding the movable mass"),
    spec("m2", D::MASS, Rule::Positive, "body + added mass along body y, excluding the movable mass"),
    spec("m3", D::MASS, Rule::Positive, "body + added mass along body z, excluding the movable mass"),
    spec("movable", D::MASS, Rule::Positive, "movable (sliding) mass m̄"),
    spec("rp2", D::LENGTH, Rule::Any, "fixed y offset r_p2 of the movable mass from the geometric centre"),
    spec("rp3", D::LENGTH, Rule::Any, "fixed z offset r_p3 of the movable mass (positive down)"),
    spec("mw_rw1", D::MASS_LENGTH, Rule::Any, "stationary point mass times its x position, m_w·r_w1"),
    spec("mw_rw2", D::MASS_LENGTH, Rule::Any, "stationary point mass times its y position, m_w·r_w2"),
    spec("mw_rw3", D::MASS_LENGTH, Rule::Any, "stationary point mass times its z position, m_w·r_w3 (positive: bottom-heavy)"),
    spec("J1", D::INERTIA, Rule::Positive, "roll inertia J1 (body + added)"),
    spec("J2", D::INERTIA, Rule::Positive, "pitch inertia J2 (body + added)"),
    spec("J3", D::INERTIA, Rule::Positive, "yaw inertia J3 (body + added)"),
];

#[rustfmt::skip]
const HYDRO_DIMENSIONLESS: [Spec; 16] = [
    spec("S", D::AREA, Rule::Positive, "characteristic area S"),
    spec("CD0", D::DIMENSIONLESS, Rule::Any, "drag at zero angle C_D0 (3.9)"),
    spec("CD_alpha", D::PER_RAD2, Rule::Any, "drag growth with α², C_D^α (3.9)"),
    spec("CD_delta", D::PER_RAD2, Rule::Any, "drag growth with δ², C_D^δ (3.9)"),
    spec("CS_beta", D::PER_RAD, Rule::Any, "side force per sideslip, C_S^β (3.10)"),
    spec("CS_delta", D::PER_RAD, Rule::Any, "side force per tail angle, C_S^δ (3.10)"),
    spec("CL0", D::DIMENSIONLESS, Rule::Any, "lift at zero angle C_L0 (3.11)"),
    spec("CL_alpha", D::PER_RAD, Rule::Any, "lift slope C_L^α (3.11)"),
    spec("CM0", D::LENGTH, Rule::Any, "pitch moment at zero angle C_M0 (3.13)"),
    spec("CMP_alpha", D::LENGTH_PER_RAD, Rule::Any, "pitch moment slope C_MP^α (3.13)"),
    spec("CMR_beta", D::LENGTH_PER_RAD, Rule::Any, "roll moment per sideslip C_MR^β (3.12)"),
    spec("CMY_beta", D::LENGTH_PER_RAD, Rule::Any, "yaw moment per sideslip C_MY^β (3.14)"),
    spec("CMY_delta", D::LENGTH_PER_RAD, Rule::Any, "yaw moment per tail angle C_MY^δ (3.14)"),
    spec("Kq1", D::LENGTH_TIME_PER_RAD, Rule::Any, "roll damping K_q1 (3.12)"),
    spec("Kq2", D::LENGTH_TIME_PER_RAD, Rule::Any, "pitch damping K_q2 (3.13)"),
    spec("Kq3", D::LENGTH_TIME_PER_RAD, Rule::Any, "yaw damping K_q3 (3.14)"),
];

#[rustfmt::skip]
const HYDRO_DIMENSIONAL: [Spec; 15] = [
    spec("KD0", D::MASS_PER_LENGTH, Rule::Any, "drag at zero angle K_D0 (3.9)"),
    spec("KD_alpha", D::MASS_PER_LENGTH_PER_RAD2, Rule::Any, "drag growth with α², K_Dα (3.9)"),
    spec("KD_delta", D::MASS_PER_LENGTH_PER_RAD2, Rule::Any, "drag growth with δ², K_Dδ (3.9)"),
    spec("KS_beta", D::MASS_PER_LENGTH_PER_RAD, Rule::Any, "side force per sideslip K_Sβ (3.10)"),
    spec("KS_delta", D::MASS_PER_LENGTH_PER_RAD, Rule::Any, "side force per tail angle K_Sδ (3.10)"),
    spec("KL0", D::MASS_PER_LENGTH, Rule::Any, "lift at zero angle K_L0 (3.11)"),
    spec("KL_alpha", D::MASS_PER_LENGTH_PER_RAD, Rule::Any, "lift slope K_Lα (3.11)"),
    spec("KM0", D::MASS_MOMENT, Rule::Any, "pitch moment at zero angle K_M0 (3.13)"),
    spec("KMP_alpha", D::MASS_PER_RAD, Rule::Any, "pitch moment slope K_MPα (3.13)"),
    spec("KMR_beta", D::MASS_PER_RAD, Rule::Any, "roll moment per sideslip K_MRβ (3.12)"),
    spec("KMY_beta", D::MASS_PER_RAD, Rule::Any, "yaw moment per sideslip K_MYβ (3.14)"),
    spec("KMY_delta", D::MASS_PER_RAD, Rule::Any, "yaw moment per tail angle K_MYδ (3.14)"),
    spec("Kq1", D::MASS_TIME_PER_RAD, Rule::Any, "roll damping K_q1 (3.12)"),
    spec("Kq2", D::MASS_TIME_PER_RAD, Rule::Any, "pitch damping K_q2 (3.13)"),
    spec("Kq3", D::MASS_TIME_PER_RAD, Rule::Any, "yaw damping K_q3 (3.14)"),
];

struct ActuatorSpec {
    name: &'static str,
    min: Spec,
    max: Spec,
    rate_limit: Spec,
    time_constant: Spec,
}

const fn actuator_spec(
    name: &'static str,
    dim: Dimension,
    rate: Dimension,
    texts: [&'static str; 3],
) -> ActuatorSpec {
    ActuatorSpec {
        name,
        min: spec("min", dim, Rule::Any, texts[0]),
        max: spec("max", dim, Rule::Any, texts[1]),
        rate_limit: spec("rate_limit", rate, Rule::Positive, texts[2]),
        time_constant: spec(
            "time_constant",
            D::TIME,
            Rule::NonNegative,
            "first-order lag τ of the actuator (0 or absent: ideal)",
        ),
    }
}

const ACTUATORS: [ActuatorSpec; 3] = [
    actuator_spec(
        "m0",
        D::MASS,
        D::MASS_RATE,
        [
            "least excess mass m0 (negative: positively buoyant, ascends)",
            "largest excess mass m0 (positive: sinks)",
            "largest pumping rate |dm0/dt|",
        ],
    ),
    actuator_spec(
        "rp1",
        D::LENGTH,
        D::SPEED,
        [
            "rearmost movable-mass position r_p1 (negative: aft)",
            "foremost movable-mass position r_p1",
            "largest movable-mass speed |dr_p1/dt|",
        ],
    ),
    actuator_spec(
        "tail",
        D::ANGLE,
        D::ANGULAR_RATE,
        [
            "least tail angle δ (about body z)",
            "largest tail angle δ",
            "largest tail rate |dδ/dt|",
        ],
    ),
];

fn keys_of(specs: &[Spec]) -> Vec<&'static str> {
    specs.iter().map(|s| s.key).collect()
}

/// Every (table, key) of the format, for "this belongs in [...]" suggestions.
fn all_known_keys() -> Vec<(&'static str, &'static str)> {
    let mut v = Vec::new();
    v.extend(VEHICLE_KEYS.iter().map(|k| ("vehicle", *k)));
    v.extend(ENVIRONMENT.iter().map(|s| ("environment", s.key)));
    v.extend(MASS.iter().map(|s| ("mass", s.key)));
    v.extend(HYDRO_DIMENSIONLESS.iter().map(|s| ("hydrodynamics", s.key)));
    v.extend(HYDRO_DIMENSIONAL.iter().map(|s| ("hydrodynamics", s.key)));
    v.push(("hydrodynamics", "form"));
    for a in &ACTUATOR_NAMES {
        let table: &'static str = match *a {
            "m0" => "actuators.m0",
            "rp1" => "actuators.rp1",
            _ => "actuators.tail",
        };
        v.extend(ACTUATOR_KEYS.iter().map(|k| (table, *k)));
    }
    v
}

/// Levenshtein distance (small strings only).
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let cost = usize::from(ca != cb);
            cur[j + 1] = (prev[j] + cost).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// " (did you mean `CD0`?)" or " (`CD0` belongs in [hydrodynamics])" or "".
fn suggestion(key: &str, table: &str, allowed: &[&str]) -> String {
    let lower = key.to_lowercase();
    if let Some(best) = allowed
        .iter()
        .filter(|a| a.to_lowercase() == lower || (key.len() > 2 && edit_distance(key, a) <= 2))
        .min_by_key(|a| edit_distance(&lower, &a.to_lowercase()))
    {
        return format!(" (did you mean `{best}`?)");
    }
    if let Some((t, _)) = all_known_keys()
        .into_iter()
        .find(|(t, k)| *k == key && *t != table)
    {
        return format!(" (`{key}` belongs in [{t}])");
    }
    String::new()
}

// ---------------------------------------------------------------------------------------
// The parser.

type Entry<'a, 'i> = (&'a Spanned<DeString<'i>>, &'a Spanned<DeValue<'i>>);

struct Parser<'s> {
    source: &'s str,
    origin: &'s str,
}

/// A quantity read from the file, with where its key starts (for file order).
struct Read {
    si: f64,
    key_start: usize,
    info: FieldInfo,
}

fn type_name(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date-time",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

/// Entries of a table in file order.
fn entries<'a, 'i>(table: &'a DeTable<'i>) -> Vec<Entry<'a, 'i>> {
    let mut v: Vec<Entry<'a, 'i>> = table.iter().collect();
    v.sort_by_key(|(k, _)| k.span().start);
    v
}

fn find<'a, 'i>(table: &'a DeTable<'i>, key: &str) -> Option<Entry<'a, 'i>> {
    table.iter().find(|(k, _)| k.get_ref().as_ref() == key)
}

const QUANTITY_EXPECTED: &str = "a quantity with its unit as a string (e.g. \"3.88 kg\") or an inline table { value = \"3.88 kg\", provenance = \"printed\", note = \"...\" }";

impl<'s> Parser<'s> {
    fn at(&self, span: Range<usize>) -> Location {
        let end = span.start.min(self.source.len());
        let line = self.source.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        Location {
            origin: self.origin.to_string(),
            line: Some(line),
        }
    }

    fn nowhere(&self) -> Location {
        Location {
            origin: self.origin.to_string(),
            line: None,
        }
    }

    fn literal(&self, span: Range<usize>) -> String {
        self.source.get(span).unwrap_or("").trim().to_string()
    }

    fn document(&self) -> Result<VehicleDocument, VehicleError> {
        // A byte-order mark holds no newline: line numbers are unaffected by dropping it.
        let text = self.source.strip_prefix('\u{feff}').unwrap_or(self.source);
        let parser = Parser {
            source: text,
            origin: self.origin,
        };
        if text.trim().is_empty() {
            return Err(VehicleError::Empty { at: self.nowhere() });
        }
        let root = match DeTable::parse(text) {
            Ok(root) => root,
            Err(e) => {
                let at = match e.span() {
                    Some(span) => parser.at(span),
                    None => self.nowhere(),
                };
                return Err(VehicleError::Syntax {
                    at,
                    message: e.message().trim().to_string(),
                });
            }
        };
        let root = root.get_ref();
        if root.is_empty() {
            return Err(VehicleError::Empty { at: self.nowhere() });
        }
        parser.root(root)
    }

    fn unknown(
        &self,
        path: String,
        key_span: Range<usize>,
        kind: &'static str,
        table: &str,
        allowed: &[&str],
    ) -> VehicleError {
        let key = path.rsplit('.').next().unwrap_or(&path).to_string();
        let candidates: &[&str] = if table.is_empty() {
            &ROOT_KEYS
        } else {
            allowed
        };
        let hint = suggestion(&key, table, candidates);
        let listed = if table.is_empty() {
            format!("the tables {}", table_list())
        } else if table == "actuators" {
            let t: Vec<String> = allowed.iter().map(|a| format!("[actuators.{a}]")).collect();
            format!("the tables {}", t.join(", "))
        } else {
            allowed.join(", ")
        };
        let place = if table.is_empty() {
            "at the top level".to_string()
        } else {
            format!("in [{table}]")
        };
        VehicleError::UnknownField {
            at: self.at(key_span),
            path,
            kind,
            allowed: format!("allowed {place}: {listed}{hint}"),
        }
    }

    /// Check that every key of `table` is in `allowed`.
    fn only_keys(
        &self,
        table_path: &str,
        table: &DeTable<'_>,
        allowed: &[&str],
    ) -> Result<(), VehicleError> {
        for (k, _) in entries(table) {
            let key = k.get_ref().as_ref();
            if !allowed.contains(&key) {
                return Err(self.unknown(
                    format!("{table_path}.{key}"),
                    k.span(),
                    "field",
                    table_path,
                    allowed,
                ));
            }
        }
        Ok(())
    }

    /// The sub-table `name` of `parent`, required.
    fn table<'a, 'i>(
        &self,
        parent: &'a DeTable<'i>,
        parent_path: &str,
        name: &str,
        holds: &str,
    ) -> Result<(&'a DeTable<'i>, Range<usize>), VehicleError> {
        let path = if parent_path.is_empty() {
            name.to_string()
        } else {
            format!("{parent_path}.{name}")
        };
        match find(parent, name) {
            None => Err(VehicleError::MissingField {
                at: self.nowhere(),
                path: path.clone(),
                kind: "table",
                expected: format!("add a [{path}] table with {holds}"),
            }),
            Some((k, v)) => match v.get_ref() {
                DeValue::Table(t) => Ok((t, k.span())),
                other => Err(VehicleError::WrongType {
                    at: self.at(v.span()),
                    path: path.clone(),
                    expected: format!("a table [{path}] holding {holds}"),
                    found: type_name(other).to_string(),
                }),
            },
        }
    }

    fn root(&self, root: &DeTable<'_>) -> Result<VehicleDocument, VehicleError> {
        for (k, v) in entries(root) {
            let key = k.get_ref().as_ref();
            if !ROOT_KEYS.contains(&key) {
                let kind = if matches!(v.get_ref(), DeValue::Table(_)) {
                    "table"
                } else {
                    "field"
                };
                return Err(self.unknown(key.to_string(), k.span(), kind, "", &TABLES));
            }
        }
        let mut fields: Vec<(usize, FieldInfo)> = Vec::new();

        // [vehicle]
        let (vt, vspan) = self.table(root, "", "vehicle", "name, description, reference")?;
        self.only_keys("vehicle", vt, &VEHICLE_KEYS)?;
        let name = match self.text(vt, "vehicle", "name")? {
            Some((name, span)) => {
                if name.trim().is_empty() {
                    return Err(VehicleError::OutOfRange {
                        at: self.at(span),
                        path: "vehicle.name".into(),
                        written: name,
                        allowed: "the name must not be empty".into(),
                    });
                }
                name
            }
            None => {
                return Err(VehicleError::MissingField {
                    at: self.at(vspan),
                    path: "vehicle.name".into(),
                    kind: "field",
                    expected: "name = \"...\" (a short identifier for the vehicle)".into(),
                })
            }
        };
        let description = self
            .text(vt, "vehicle", "description")?
            .map(|t| t.0)
            .unwrap_or_default();
        let reference = self
            .text(vt, "vehicle", "reference")?
            .map(|t| t.0)
            .unwrap_or_default();

        // [environment]
        let (et, espan) = self.table(root, "", "environment", "g, rho")?;
        let env = self.quantities(et, espan, "environment", &ENVIRONMENT, &mut fields)?;
        let environment = Environment {
            g: env[0],
            rho: env[1],
        };

        // [mass]
        let (mt, mspan) = self.table(root, "", "mass", &keys_of(&MASS).join(", "))?;
        let m = self.quantities(mt, mspan, "mass", &MASS, &mut fields)?;
        let mass = MassProperties {
            m: [m[0], m[1], m[2]],
            movable: m[3],
            rp_fixed: [m[4], m[5]],
            mw_rw: [m[6], m[7], m[8]],
            inertia: [m[9], m[10], m[11]],
        };

        // [hydrodynamics]
        let (ht, hspan) = self.table(
            root,
            "",
            "hydrodynamics",
            "form = \"dimensionless\" or \"dimensional\" and its coefficients",
        )?;
        let (hydro_form, hydro) = self.hydrodynamics(ht, hspan, &environment, &mut fields)?;

        // [actuators.*]
        let (at, _) = self.table(
            root,
            "",
            "actuators",
            "the tables [actuators.m0], [actuators.rp1], [actuators.tail]",
        )?;
        for (k, v) in entries(at) {
            let key = k.get_ref().as_ref();
            if !ACTUATOR_NAMES.contains(&key) {
                let kind = if matches!(v.get_ref(), DeValue::Table(_)) {
                    "table"
                } else {
                    "field"
                };
                return Err(self.unknown(
                    format!("actuators.{key}"),
                    k.span(),
                    kind,
                    "actuators",
                    &ACTUATOR_NAMES,
                ));
            }
        }
        let m0 = self.actuator(at, &ACTUATORS[0], &mut fields)?;
        let r_p1 = self.actuator(at, &ACTUATORS[1], &mut fields)?;
        let tail = self.actuator(at, &ACTUATORS[2], &mut fields)?;

        fields.sort_by_key(|(start, _)| *start);
        let vehicle = Vehicle {
            name,
            description,
            mass,
            environment,
            hydro,
            actuators: Actuators { m0, r_p1, tail },
            fields: fields.into_iter().map(|(_, f)| f).collect(),
        };
        Ok(VehicleDocument {
            vehicle,
            reference,
            hydro_form,
        })
    }

    /// An optional string field of `[vehicle]`.
    fn text(
        &self,
        table: &DeTable<'_>,
        table_path: &str,
        key: &str,
    ) -> Result<Option<(String, Range<usize>)>, VehicleError> {
        match find(table, key) {
            None => Ok(None),
            Some((_, v)) => match v.get_ref() {
                DeValue::String(s) => Ok(Some((s.to_string(), v.span()))),
                other => Err(VehicleError::WrongType {
                    at: self.at(v.span()),
                    path: format!("{table_path}.{key}"),
                    expected: "a string".into(),
                    found: type_name(other).to_string(),
                }),
            },
        }
    }

    /// Read every field of `specs` from `table` (all required, no others allowed).
    fn quantities(
        &self,
        table: &DeTable<'_>,
        table_span: Range<usize>,
        table_path: &str,
        specs: &[Spec],
        fields: &mut Vec<(usize, FieldInfo)>,
    ) -> Result<Vec<f64>, VehicleError> {
        self.only_keys(table_path, table, &keys_of(specs))?;
        let mut values = Vec::with_capacity(specs.len());
        for spec in specs {
            let read = self.required(table, table_span.clone(), table_path, spec)?;
            values.push(read.si);
            fields.push((read.key_start, read.info));
        }
        Ok(values)
    }

    fn required(
        &self,
        table: &DeTable<'_>,
        table_span: Range<usize>,
        table_path: &str,
        spec: &Spec,
    ) -> Result<Read, VehicleError> {
        match self.optional(table, table_path, spec)? {
            Some(read) => Ok(read),
            None => Err(VehicleError::MissingField {
                at: self.at(table_span),
                path: format!("{table_path}.{}", spec.key),
                kind: "field",
                expected: format!(
                    "{} ({}, e.g. {} = \"{}\") in [{table_path}]",
                    spec.description,
                    article(spec.dim),
                    spec.key,
                    example(spec.dim)
                ),
            }),
        }
    }

    fn optional(
        &self,
        table: &DeTable<'_>,
        table_path: &str,
        spec: &Spec,
    ) -> Result<Option<Read>, VehicleError> {
        let Some((k, v)) = find(table, spec.key) else {
            return Ok(None);
        };
        let path = format!("{table_path}.{}", spec.key);
        let (written, value_span, provenance, note) = match v.get_ref() {
            DeValue::Table(t) => self.value_table(t, &path, v.span(), spec.dim)?,
            other => {
                let w = self.scalar(other, v.span(), &path, spec.dim)?;
                (w, v.span(), Provenance::Unspecified, String::new())
            }
        };
        let si = units::parse_quantity(&written, spec.dim).map_err(|error| VehicleError::Unit {
            at: self.at(value_span.clone()),
            path: path.clone(),
            error: Box::new(error),
        })?;
        let bad = match spec.rule {
            Rule::Any => None,
            Rule::Positive if si <= 0.0 => Some("must be greater than 0"),
            Rule::NonNegative if si < 0.0 => Some("must be 0 or greater"),
            _ => None,
        };
        if let Some(allowed) = bad {
            let allowed = match spec.key {
                "rate_limit" => format!("{allowed} (leave rate_limit out for an unlimited rate)"),
                "time_constant" => format!("{allowed} (0 or absent: an ideal actuator)"),
                _ => format!("{allowed} ({})", spec.description),
            };
            return Err(VehicleError::OutOfRange {
                at: self.at(value_span),
                path,
                written,
                allowed,
            });
        }
        Ok(Some(Read {
            si,
            key_start: k.span().start,
            info: FieldInfo {
                path,
                symbol: spec.key.to_string(),
                written,
                si_value: si,
                si_unit: spec.dim.si_unit(),
                provenance,
                note,
                description: spec.description,
            },
        }))
    }

    /// A string or number value: its text as written.
    fn scalar(
        &self,
        v: &DeValue<'_>,
        span: Range<usize>,
        path: &str,
        dim: Dimension,
    ) -> Result<String, VehicleError> {
        match v {
            DeValue::String(s) => Ok(s.to_string()),
            DeValue::Integer(_) | DeValue::Float(_) => {
                let lit = self.literal(span.clone());
                if dim != Dimension::DIMENSIONLESS {
                    return Err(VehicleError::BareNumber {
                        at: self.at(span),
                        path: path.to_string(),
                        written: lit,
                        expected: dim,
                    });
                }
                // A TOML number for a dimensionless value: normalise the literal so that
                // parse_quantity reads it (underscores, hex integers, inf/nan).
                let value = match v {
                    DeValue::Integer(i) => {
                        i64::from_str_radix(&i.as_str().replace('_', ""), i.radix())
                            .map(|x| x as f64)
                            .unwrap_or(f64::NAN)
                    }
                    DeValue::Float(f) => f
                        .as_str()
                        .replace('_', "")
                        .parse::<f64>()
                        .unwrap_or(f64::NAN),
                    _ => f64::NAN,
                };
                if value.is_finite() {
                    // Keep the file's spelling when it reads back to the same number.
                    if lit.parse::<f64>().ok() == Some(value) {
                        Ok(lit)
                    } else {
                        Ok(format!("{value}"))
                    }
                } else {
                    Err(VehicleError::Unit {
                        at: self.at(span),
                        path: path.to_string(),
                        error: Box::new(UnitError::NonFinite { text: lit }),
                    })
                }
            }
            other => Err(VehicleError::WrongType {
                at: self.at(span),
                path: path.to_string(),
                expected: QUANTITY_EXPECTED.to_string(),
                found: type_name(other).to_string(),
            }),
        }
    }

    /// `{ value = "...", provenance = "...", note = "..." }`.
    fn value_table(
        &self,
        t: &DeTable<'_>,
        path: &str,
        span: Range<usize>,
        dim: Dimension,
    ) -> Result<(String, Range<usize>, Provenance, String), VehicleError> {
        for (k, _) in entries(t) {
            let key = k.get_ref().as_ref();
            if !VALUE_KEYS.contains(&key) {
                let hint = suggestion(key, "", &VALUE_KEYS);
                return Err(VehicleError::UnknownField {
                    at: self.at(k.span()),
                    path: format!("{path}.{key}"),
                    kind: "field",
                    allowed: format!("a value table takes: value, provenance, note{hint}"),
                });
            }
        }
        let (written, vspan) = match find(t, "value") {
            None => {
                return Err(VehicleError::MissingField {
                    at: self.at(span),
                    path: format!("{path}.value"),
                    kind: "field",
                    expected: format!(
                        "the table needs value = \"{}\" (provenance and note are optional)",
                        example(dim)
                    ),
                })
            }
            Some((_, v)) => match v.get_ref() {
                DeValue::Table(_) => {
                    return Err(VehicleError::WrongType {
                        at: self.at(v.span()),
                        path: format!("{path}.value"),
                        expected: "a quantity with its unit as a string (e.g. \"3.88 kg\")".into(),
                        found: "a table".into(),
                    })
                }
                other => (
                    self.scalar(other, v.span(), &format!("{path}.value"), dim)?,
                    v.span(),
                ),
            },
        };
        let provenance = match find(t, "provenance") {
            None => Provenance::Unspecified,
            Some((_, v)) => match v.get_ref() {
                DeValue::String(s) => {
                    Provenance::from_file(s).ok_or_else(|| VehicleError::UnknownProvenance {
                        at: self.at(v.span()),
                        path: format!("{path}.provenance"),
                        written: s.to_string(),
                    })?
                }
                other => {
                    return Err(VehicleError::WrongType {
                        at: self.at(v.span()),
                        path: format!("{path}.provenance"),
                        expected: format!(
                            "a string, one of: {}",
                            Provenance::FILE_SPELLINGS.join(", ")
                        ),
                        found: type_name(other).to_string(),
                    })
                }
            },
        };
        let note = match find(t, "note") {
            None => String::new(),
            Some((_, v)) => match v.get_ref() {
                DeValue::String(s) => s.to_string(),
                other => {
                    return Err(VehicleError::WrongType {
                        at: self.at(v.span()),
                        path: format!("{path}.note"),
                        expected: "a string".into(),
                        found: type_name(other).to_string(),
                    })
                }
            },
        };
        Ok((written, vspan, provenance, note))
    }

    fn hydrodynamics(
        &self,
        table: &DeTable<'_>,
        table_span: Range<usize>,
        env: &Environment,
        fields: &mut Vec<(usize, FieldInfo)>,
    ) -> Result<(HydroForm, Hydrodynamics), VehicleError> {
        let form = match find(table, "form") {
            None => {
                return Err(VehicleError::MissingField {
                    at: self.at(table_span),
                    path: "hydrodynamics.form".into(),
                    kind: "field",
                    expected: "form = \"dimensionless\" (S and the C coefficients of eqs 3.9–3.14) or form = \"dimensional\" (the K coefficients, force = K·V²)".into(),
                })
            }
            Some((_, v)) => match v.get_ref() {
                DeValue::String(s) if s.as_ref() == "dimensionless" => HydroForm::Dimensionless,
                DeValue::String(s) if s.as_ref() == "dimensional" => HydroForm::Dimensional,
                DeValue::String(s) => {
                    return Err(VehicleError::OutOfRange {
                        at: self.at(v.span()),
                        path: "hydrodynamics.form".into(),
                        written: s.to_string(),
                        allowed: "must be \"dimensionless\" or \"dimensional\"".into(),
                    })
                }
                other => {
                    return Err(VehicleError::WrongType {
                        at: self.at(v.span()),
                        path: "hydrodynamics.form".into(),
                        expected: "the string \"dimensionless\" or \"dimensional\"".into(),
                        found: type_name(other).to_string(),
                    })
                }
            },
        };
        let (specs, other_specs, other_name): (&[Spec], &[Spec], &'static str) = match form {
            HydroForm::Dimensionless => (&HYDRO_DIMENSIONLESS, &HYDRO_DIMENSIONAL, "dimensional"),
            HydroForm::Dimensional => (&HYDRO_DIMENSIONAL, &HYDRO_DIMENSIONLESS, "dimensionless"),
        };
        let mut allowed = vec!["form"];
        allowed.extend(keys_of(specs));
        for (k, _) in entries(table) {
            let key = k.get_ref().as_ref();
            if allowed.contains(&key) {
                continue;
            }
            if other_specs.iter().any(|s| s.key == key) {
                return Err(VehicleError::OtherForm {
                    at: self.at(k.span()),
                    path: format!("hydrodynamics.{key}"),
                    form: form.as_str(),
                    other: other_name,
                    allowed: keys_of(specs).join(", "),
                });
            }
            return Err(self.unknown(
                format!("hydrodynamics.{key}"),
                k.span(),
                "field",
                "hydrodynamics",
                &allowed,
            ));
        }
        let mut c = Vec::with_capacity(specs.len());
        for spec in specs {
            let read = self.required(table, table_span.clone(), "hydrodynamics", spec)?;
            c.push(read.si);
            fields.push((read.key_start, read.info));
        }
        let hydro = match form {
            // K = ½ρS·C (eqs 3.9–3.14 written as force = K·V²).
            HydroForm::Dimensionless => {
                let h = 0.5 * env.rho * c[0];
                Hydrodynamics {
                    k_d0: h * c[1],
                    k_d_alpha: h * c[2],
                    k_d_delta: h * c[3],
                    k_s_beta: h * c[4],
                    k_s_delta: h * c[5],
                    k_l0: h * c[6],
                    k_l_alpha: h * c[7],
                    k_m0: h * c[8],
                    k_mp_alpha: h * c[9],
                    k_mr_beta: h * c[10],
                    k_my_beta: h * c[11],
                    k_my_delta: h * c[12],
                    k_q: [h * c[13], h * c[14], h * c[15]],
                }
            }
            HydroForm::Dimensional => Hydrodynamics {
                k_d0: c[0],
                k_d_alpha: c[1],
                k_d_delta: c[2],
                k_s_beta: c[3],
                k_s_delta: c[4],
                k_l0: c[5],
                k_l_alpha: c[6],
                k_m0: c[7],
                k_mp_alpha: c[8],
                k_mr_beta: c[9],
                k_my_beta: c[10],
                k_my_delta: c[11],
                k_q: [c[12], c[13], c[14]],
            },
        };
        Ok((form, hydro))
    }

    fn actuator(
        &self,
        actuators: &DeTable<'_>,
        spec: &ActuatorSpec,
        fields: &mut Vec<(usize, FieldInfo)>,
    ) -> Result<Actuator, VehicleError> {
        let path = format!("actuators.{}", spec.name);
        let (t, tspan) = self.table(
            actuators,
            "actuators",
            spec.name,
            "min, max and optionally rate_limit, time_constant",
        )?;
        self.only_keys(&path, t, &ACTUATOR_KEYS)?;
        let min = self.required(t, tspan.clone(), &path, &spec.min)?;
        let max = self.required(t, tspan.clone(), &path, &spec.max)?;
        let rate = self.optional(t, &path, &spec.rate_limit)?;
        let tau = self.optional(t, &path, &spec.time_constant)?;
        if min.si > max.si {
            return Err(VehicleError::Inconsistent {
                at: self.at(min.key_start..min.key_start),
                path: path.clone(),
                message: format!(
                    "min = \"{}\" is greater than max = \"{}\"; the range needs min ≤ max",
                    min.info.written, max.info.written
                ),
            });
        }
        let time_constant = tau.as_ref().map_or(0.0, |r| r.si);
        if let Some(rate) = &rate {
            if time_constant == 0.0 {
                return Err(VehicleError::Inconsistent {
                    at: self.at(rate.key_start..rate.key_start),
                    path: format!("{path}.rate_limit"),
                    message: format!(
                        "rate_limit = \"{}\" is given but the actuator is ideal (time_constant {}): an ideal actuator follows its command at once and cannot be rate-limited; give time_constant > 0 (e.g. time_constant = \"0.1 s\") or remove rate_limit",
                        rate.info.written,
                        if tau.is_some() { "= 0" } else { "absent" }
                    ),
                });
            }
        }
        let actuator = Actuator {
            min: min.si,
            max: max.si,
            rate_limit: rate.as_ref().map_or(f64::INFINITY, |r| r.si),
            time_constant,
        };
        for read in [Some(min), Some(max), rate, tau].into_iter().flatten() {
            fields.push((read.key_start, read.info));
        }
        Ok(actuator)
    }
}

fn example(dim: Dimension) -> String {
    match dim {
        Dimension::DIMENSIONLESS => "0.45".to_string(),
        _ => format!("1 {}", dim.accepted()[0]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINI: &str = include_str!("../../vehicles/miniature-glider.toml");

    #[test]
    fn miniature_glider_converts_to_dimensional() {
        let v = parse_vehicle(MINI, "builtin:miniature-glider").unwrap();
        // K_D0 = ½·1000·0.012·0.45275 = 2.7165 kg/m.
        assert!((v.hydro.k_d0 - 2.7165).abs() < 1e-12, "{}", v.hydro.k_d0);
        assert!((v.hydro.k_q[1] - 0.5 * 1000.0 * 0.012 * -0.5).abs() < 1e-12);
        assert_eq!(v.mass.m, [3.88, 9.9, 5.32]);
        assert_eq!(v.mass.movable, 0.8);
        assert_eq!(v.mass.mw_rw[2], 0.006);
        assert_eq!(v.environment.g, 9.8);
    }

    #[test]
    fn fields_are_in_file_order_and_complete() {
        let v = parse_vehicle(MINI, "x").unwrap();
        let paths: Vec<&str> = v.fields.iter().map(|f| f.path.as_str()).collect();
        assert_eq!(paths[0], "environment.g");
        assert_eq!(paths[2], "mass.m1");
        let pos = |p: &str| paths.iter().position(|q| *q == p).unwrap();
        assert!(pos("mass.J3") < pos("hydrodynamics.S"));
        assert!(pos("hydrodynamics.Kq3") < pos("actuators.m0.min"));
        // 2 environment + 12 mass + 16 hydrodynamics + actuators (2..4 each).
        assert!(v.fields.len() >= 2 + 12 + 16 + 6);
        let m1 = &v.fields[pos("mass.m1")];
        assert_eq!(m1.symbol, "m1");
        assert_eq!(m1.written, "3.88 kg");
        assert_eq!(m1.si_unit, "kg");
        assert_eq!(m1.provenance, Provenance::Printed);
    }

    #[test]
    fn line_numbers_are_one_based() {
        let src = "[vehicle]\nname = \"x\"\n\n[environment]\ng = \"-9.8 m/s^2\"\n";
        let e = parse_vehicle(src, "f.toml").unwrap_err();
        assert_eq!(e.line(), Some(5), "{e}");
        assert_eq!(e.path(), Some("environment.g"));
        assert!(e.to_string().starts_with("f.toml:5: environment.g"), "{e}");
    }

    #[test]
    fn garbage_never_panics() {
        let mut state = 0x1234_5678_9abc_def0_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let lines: Vec<&str> = MINI.lines().collect();
        for _ in 0..300 {
            // Drop, duplicate and mangle lines of a valid file.
            let mut text = String::new();
            for line in &lines {
                match next() % 23 {
                    0 => {}
                    1 => {
                        text.push_str(line);
                        text.push('\n');
                        text.push_str(line);
                    }
                    2 => text.push_str(&line.replace('"', "")),
                    3 => text.push_str(&line.replace("kg", "cm")),
                    4 => text.push_str(&line.replace('=', "")),
                    5 => text.push_str(&line.replace('[', "")),
                    _ => text.push_str(line),
                }
                text.push('\n');
            }
            if let Err(e) = parse_vehicle(&text, "fuzz") {
                assert!(e.to_string().starts_with("fuzz"), "{e}");
            }
        }
    }
}
