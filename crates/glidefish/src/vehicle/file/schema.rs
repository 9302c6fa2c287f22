//! The vehicle-file format: its tables and fields, the unit and rule of each value, and the
//! types that describe what a file said ([`Provenance`], [`FieldInfo`], [`HydroForm`],
//! [`VehicleDocument`]).

use std::fmt;

use crate::vehicle::Vehicle;
use crate::units::Dimension;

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

// ---------------------------------------------------------------------------------------
// The format: tables and fields.

/// Top-level tables, in the order a file should write them.
pub(super) const TABLES: [&str; 7] = [
    "vehicle",
    "environment",
    "mass",
    "hydrodynamics",
    "actuators.m0",
    "actuators.rp1",
    "actuators.tail",
];
pub(super) const ROOT_KEYS: [&str; 5] = [
    "vehicle",
    "environment",
    "mass",
    "hydrodynamics",
    "actuators",
];
pub(super) const VEHICLE_KEYS: [&str; 3] = ["name", "description", "reference"];
pub(super) const VALUE_KEYS: [&str; 3] = ["value", "provenance", "note"];
pub(super) const ACTUATOR_NAMES: [&str; 3] = ["m0", "rp1", "tail"];
pub(super) const ACTUATOR_KEYS: [&str; 4] = ["min", "max", "rate_limit", "time_constant"];

#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Rule {
    Any,
    Positive,
    NonNegative,
}

pub(super) struct Spec {
    pub(super) key: &'static str,
    pub(super) dim: Dimension,
    pub(super) rule: Rule,
    pub(super) description: &'static str,
}

pub(super) const fn spec(key: &'static str, dim: Dimension, rule: Rule, description: &'static str) -> Spec {
    Spec {
        key,
        dim,
        rule,
        description,
    }
}

use Dimension as D;

#[rustfmt::skip]
pub(super) const ENVIRONMENT: [Spec; 2] = [
    spec("g", D::ACCELERATION, Rule::Positive, "gravitational acceleration g"),
    spec("rho", D::DENSITY, Rule::Positive, "water density ρ"),
];

#[rustfmt::skip]
pub(super) const MASS: [Spec; 12] = [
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
pub(super) const HYDRO_DIMENSIONLESS: [Spec; 16] = [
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
pub(super) const HYDRO_DIMENSIONAL: [Spec; 15] = [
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

pub(super) struct ActuatorSpec {
    pub(super) name: &'static str,
    pub(super) min: Spec,
    pub(super) max: Spec,
    pub(super) rate_limit: Spec,
    pub(super) time_constant: Spec,
}

pub(super) const fn actuator_spec(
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

pub(super) const ACTUATORS: [ActuatorSpec; 3] = [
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

pub(super) fn keys_of(specs: &[Spec]) -> Vec<&'static str> {
    specs.iter().map(|s| s.key).collect()
}

/// Every (table, key) of the format, for "this belongs in [...]" suggestions.
pub(super) fn all_known_keys() -> Vec<(&'static str, &'static str)> {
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
pub(super) fn example(dim: Dimension) -> String {
    match dim {
        Dimension::DIMENSIONLESS => "0.45".to_string(),
        _ => format!("1 {}", dim.accepted()[0]),
    }
}

/// `[vehicle], [environment], ...`: the tables of a file, for messages.
pub(super) fn table_list() -> String {
    TABLES
        .iter()
        .map(|t| format!("[{t}]"))
        .collect::<Vec<_>>()
        .join(", ")
}
