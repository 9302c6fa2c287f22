//! The vehicle-file format: its tables and fields, the unit and rule of each value, and the
//! types that describe what a file said ([`Provenance`], [`FieldInfo`], [`HydroForm`],
//! [`VehicleDocument`]).

use std::fmt;

use super::error::VehicleWarning;
use crate::units::Dimension;
use crate::vehicle::validate::{self, Bound};
use crate::vehicle::Vehicle;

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

/// Everything a vehicle file says: the [`Vehicle`] plus the bibliographic header and the
/// values outside their usual band.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleDocument {
    pub vehicle: Vehicle,
    /// `[vehicle] reference` ("" if absent).
    pub reference: String,
    /// The form `[hydrodynamics]` was written in.
    pub hydro_form: HydroForm,
    /// Values inside their hard bound but outside the usual band (allowed; worth a warning),
    /// in file order.
    pub warnings: Vec<VehicleWarning>,
}

// ---------------------------------------------------------------------------------------
// The format: tables and fields.

/// Top-level tables, in the order a file should write them.
pub(super) const TABLES: [&str; 9] = [
    "vehicle",
    "environment",
    "mass",
    "hydrodynamics",
    "actuators.m0",
    "actuators.rp1",
    "actuators.tail",
    "energy",
    "limits",
];
pub(super) const ROOT_KEYS: [&str; 7] = [
    "vehicle",
    "environment",
    "mass",
    "hydrodynamics",
    "actuators",
    "energy",
    "limits",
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
    /// The hard bound and usual band checked at this field (SI), if any. The hydrodynamic
    /// coefficients are bounded here, in the form the file uses; everything else is bounded
    /// by [`Vehicle::validate`] on the parsed vehicle (`vehicle::validate`).
    pub(super) bound: Option<Bound>,
}

pub(super) const fn spec(key: &'static str, dim: Dimension, rule: Rule, description: &'static str) -> Spec {
    Spec {
        key,
        dim,
        rule,
        description,
        bound: None,
    }
}

/// `s` with a bound (the parser gives it the SI unit of `s` for messages).
const fn bounded(s: Spec, b: Bound) -> Spec {
    Spec { bound: Some(b), ..s }
}

// The bounds of the dimensionless form (force = ½ρV²S·C, eqs 3.9–3.14). The hard bounds
// are chosen so that K = ½ρS·C stays within the dimensional bound |K| ≤ 1e9 of
// `vehicle::validate::K` for every ρ and S inside their bounds: ½ · 2e4 kg/m³ · 100 m² ·
// 1e3 = 1e9. The usual bands hold every coefficient printed in the dissertation with a
// margin of ten or more.

/// S: 1 mm² to 100 m² (a wing area; usual 1 cm² to 10 m²).
const AREA: Bound = bound(1e-6, 100.0, [1e-4, 10.0], "characteristic area from 1 mm² to 100 m²");
/// C_D0: drag is never negative (a negative drag accelerates the vehicle without bound, and
/// makes the integrator crawl); at most 1e3 (a bluff body referred to a small wing area is
/// 10 at most). Usual 1e-3 to 10.
const CD0: Bound = bound(0.0, 1e3, [1e-3, 10.0], "drag is never negative (a negative drag accelerates the vehicle without bound)");
/// C_D^α, C_D^δ: drag grows with α² and δ², never falls: 0 to 1e3 per rad²; usual at most
/// 200 (the dissertation: 17.6).
const CD_GROWTH: Bound = bound(0.0, 1e3, [0.0, 200.0], "drag grows with the angle squared, it never falls");
/// Force slopes C_S^β, C_S^δ, C_L^α: |C| ≤ 1e3 per rad (thin-airfoil theory gives 2π per rad
/// of wing area; a small S raises it); usual |C| ≤ 100 (the dissertation: 19.6).
const FORCE_SLOPE: Bound = bound(-1e3, 1e3, [-100.0, 100.0], "thin-airfoil lift is 2π per rad of wing area; a small reference area S raises the coefficient, but not a thousandfold");
/// C_L0: |C| ≤ 1e3; usual |C| ≤ 10 (the dissertation: 0.075).
const LIFT0: Bound = bound(-1e3, 1e3, [-10.0, 10.0], "a lift coefficient beyond 1e3 at zero angle is no wing");
/// Moment coefficients C_M0, C_MP^α, C_MR^β, C_MY^β, C_MY^δ carry the moment arm (m):
/// |C| ≤ 1e3 m; usual |C| ≤ 50 m (the dissertation: 5 m/rad).
const MOMENT: Bound = bound(-1e3, 1e3, [-50.0, 50.0], "a force coefficient times a moment arm inside the hull");
/// Rotational damping K_q (m·s/rad): |C| ≤ 1e3; usual −50 to 0 (damping opposes rotation;
/// a positive value feeds it; the dissertation: −0.8 to −0.1).
const DAMPING: Bound = bound(-1e3, 1e3, [-50.0, 0.0], "a force coefficient times a moment arm and a time");

const fn bound(min: f64, max: f64, usual: [f64; 2], why: &'static str) -> Bound {
    Bound { min, max, usual_min: usual[0], usual_max: usual[1], unit: "", why }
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
    bounded(spec("S", D::AREA, Rule::Positive, "characteristic area S"), AREA),
    bounded(spec("CD0", D::DIMENSIONLESS, Rule::Any, "drag at zero angle C_D0 (3.9)"), CD0),
    bounded(spec("CD_alpha", D::PER_RAD2, Rule::Any, "drag growth with α², C_D^α (3.9)"), CD_GROWTH),
    bounded(spec("CD_delta", D::PER_RAD2, Rule::Any, "drag growth with δ², C_D^δ (3.9)"), CD_GROWTH),
    bounded(spec("CS_beta", D::PER_RAD, Rule::Any, "side force per sideslip, C_S^β (3.10)"), FORCE_SLOPE),
    bounded(spec("CS_delta", D::PER_RAD, Rule::Any, "side force per tail angle, C_S^δ (3.10)"), FORCE_SLOPE),
    bounded(spec("CL0", D::DIMENSIONLESS, Rule::Any, "lift at zero angle C_L0 (3.11)"), LIFT0),
    bounded(spec("CL_alpha", D::PER_RAD, Rule::Any, "lift slope C_L^α (3.11)"), FORCE_SLOPE),
    bounded(spec("CM0", D::LENGTH, Rule::Any, "pitch moment at zero angle C_M0 (3.13)"), MOMENT),
    bounded(spec("CMP_alpha", D::LENGTH_PER_RAD, Rule::Any, "pitch moment slope C_MP^α (3.13)"), MOMENT),
    bounded(spec("CMR_beta", D::LENGTH_PER_RAD, Rule::Any, "roll moment per sideslip C_MR^β (3.12)"), MOMENT),
    bounded(spec("CMY_beta", D::LENGTH_PER_RAD, Rule::Any, "yaw moment per sideslip C_MY^β (3.14)"), MOMENT),
    bounded(spec("CMY_delta", D::LENGTH_PER_RAD, Rule::Any, "yaw moment per tail angle C_MY^δ (3.14)"), MOMENT),
    bounded(spec("Kq1", D::LENGTH_TIME_PER_RAD, Rule::Any, "roll damping K_q1 (3.12)"), DAMPING),
    bounded(spec("Kq2", D::LENGTH_TIME_PER_RAD, Rule::Any, "pitch damping K_q2 (3.13)"), DAMPING),
    bounded(spec("Kq3", D::LENGTH_TIME_PER_RAD, Rule::Any, "yaw damping K_q3 (3.14)"), DAMPING),
];

#[rustfmt::skip]
pub(super) const HYDRO_DIMENSIONAL: [Spec; 15] = [
    bounded(spec("KD0", D::MASS_PER_LENGTH, Rule::Any, "drag at zero angle K_D0 (3.9)"), validate::K_D0),
    bounded(spec("KD_alpha", D::MASS_PER_LENGTH_PER_RAD2, Rule::Any, "drag growth with α², K_Dα (3.9)"), validate::K_DRAG),
    bounded(spec("KD_delta", D::MASS_PER_LENGTH_PER_RAD2, Rule::Any, "drag growth with δ², K_Dδ (3.9)"), validate::K_DRAG),
    bounded(spec("KS_beta", D::MASS_PER_LENGTH_PER_RAD, Rule::Any, "side force per sideslip K_Sβ (3.10)"), validate::K),
    bounded(spec("KS_delta", D::MASS_PER_LENGTH_PER_RAD, Rule::Any, "side force per tail angle K_Sδ (3.10)"), validate::K),
    bounded(spec("KL0", D::MASS_PER_LENGTH, Rule::Any, "lift at zero angle K_L0 (3.11)"), validate::K),
    bounded(spec("KL_alpha", D::MASS_PER_LENGTH_PER_RAD, Rule::Any, "lift slope K_Lα (3.11)"), validate::K),
    bounded(spec("KM0", D::MASS_MOMENT, Rule::Any, "pitch moment at zero angle K_M0 (3.13)"), validate::K),
    bounded(spec("KMP_alpha", D::MASS_PER_RAD, Rule::Any, "pitch moment slope K_MPα (3.13)"), validate::K),
    bounded(spec("KMR_beta", D::MASS_PER_RAD, Rule::Any, "roll moment per sideslip K_MRβ (3.12)"), validate::K),
    bounded(spec("KMY_beta", D::MASS_PER_RAD, Rule::Any, "yaw moment per sideslip K_MYβ (3.14)"), validate::K),
    bounded(spec("KMY_delta", D::MASS_PER_RAD, Rule::Any, "yaw moment per tail angle K_MYδ (3.14)"), validate::K),
    bounded(spec("Kq1", D::MASS_TIME_PER_RAD, Rule::Any, "roll damping K_q1 (3.12)"), validate::K_Q),
    bounded(spec("Kq2", D::MASS_TIME_PER_RAD, Rule::Any, "pitch damping K_q2 (3.13)"), validate::K_Q),
    bounded(spec("Kq3", D::MASS_TIME_PER_RAD, Rule::Any, "yaw damping K_q3 (3.14)"), validate::K_Q),
];

/// How each K of [`HYDRO_DIMENSIONAL`] is derived from the dimensionless form (same order).
pub(super) const HYDRO_DERIVED: [&str; 15] = [
    "K_D0 = ½ρS·CD0",
    "K_Dα = ½ρS·CD_alpha",
    "K_Dδ = ½ρS·CD_delta",
    "K_Sβ = ½ρS·CS_beta",
    "K_Sδ = ½ρS·CS_delta",
    "K_L0 = ½ρS·CL0",
    "K_Lα = ½ρS·CL_alpha",
    "K_M0 = ½ρS·CM0",
    "K_MPα = ½ρS·CMP_alpha",
    "K_MRβ = ½ρS·CMR_beta",
    "K_MYβ = ½ρS·CMY_beta",
    "K_MYδ = ½ρS·CMY_delta",
    "K_q1 = ½ρS·Kq1",
    "K_q2 = ½ρS·Kq2",
    "K_q3 = ½ρS·Kq3",
];

/// The optional `[energy]` table (issue 14): what the consumers cost. Every field is optional;
/// an absent one takes the assumed default of [`crate::vehicle::EnergyModel::default`]. The
/// bounds are checked by [`Vehicle::validate`].
#[rustfmt::skip]
pub(super) const ENERGY: [Spec; 7] = [
    spec("pump", D::ENERGY_PER_MASS, Rule::NonNegative, "pump energy per mass of ballast moved at the surface, e_pump (eq 4.12)"),
    spec("pump_per_depth", D::ENERGY_PER_MASS_DEPTH, Rule::NonNegative, "pump energy per mass moved per metre of depth, e_depth (the pressure term of eq 4.12)"),
    spec("movable_mass", D::ENERGY_PER_LENGTH, Rule::NonNegative, "movable-mass actuator energy per travel"),
    spec("servo_power", D::POWER, Rule::NonNegative, "tail-servo power while it moves"),
    spec("hotel_power", D::POWER, Rule::NonNegative, "hotel load (electronics, sensors), always on"),
    spec("surface_speed", D::SPEED, Rule::Positive, "surface swimming speed by tail flapping"),
    spec("surface_power", D::POWER, Rule::NonNegative, "power drawn while swimming on the surface"),
];

/// The optional `[limits]` table (issue 15): where the vehicle and its model may be used; a
/// simulation beyond them warns. Bounds in [`Vehicle::validate`].
#[rustfmt::skip]
pub(super) const LIMITS: [Spec; 2] = [
    spec("depth_rating", D::LENGTH, Rule::Positive, "the depth the hull is rated for; a simulation deeper warns"),
    spec("fitted_alpha_max", D::ANGLE, Rule::Positive, "the largest |α| the hydrodynamic coefficients were fitted for (15° assumed when absent); a simulation beyond it warns"),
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
    v.extend(ENERGY.iter().map(|s| ("energy", s.key)));
    v.extend(LIMITS.iter().map(|s| ("limits", s.key)));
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
