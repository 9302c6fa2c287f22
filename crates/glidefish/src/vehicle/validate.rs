//! Plausibility of a [`Vehicle`] as a whole: every number finite and inside a wide physical
//! bound, the mass matrix positive definite and well conditioned, the actuators consistent.
//!
//! The vehicle-file parser runs [`Vehicle::validate`] on every file it reads (and reports a
//! failure at the line of the field it is about); a vehicle built or changed in code can call
//! it too. The bounds are deliberately wide: nothing a buoyancy-driven vehicle could be is
//! excluded, but every value that would make the model's arithmetic overflow, underflow or
//! turn stiff beyond use is (a drag coefficient of 1e308, an inertia of 1e-320 kg·m², a
//! negative drag). Inside each hard bound sits a narrower *usual* band; a value outside it is
//! allowed, and reported as [`Unusual`] (a warning), because it is more often a typo (a unit
//! off by 1000) than a real vehicle.
//!
//! Every bound is documented where it is defined, with the reason for it; the same table is
//! in `docs/vehicle-file.md`.

use std::fmt;

use super::{Actuator, Vehicle};
use crate::units::format_number;

/// A hard range and a usual band for one quantity (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    /// Smallest allowed value (inclusive).
    pub min: f64,
    /// Largest allowed value (inclusive).
    pub max: f64,
    /// The usual band `[usual_min, usual_max]` inside `[min, max]`.
    pub usual_min: f64,
    pub usual_max: f64,
    /// The SI unit of the values ("" for a number).
    pub unit: &'static str,
    /// Why the bound is where it is (shown in messages).
    pub why: &'static str,
}

const fn bound(min: f64, max: f64, usual: [f64; 2], unit: &'static str, why: &'static str) -> Bound {
    Bound { min, max, usual_min: usual[0], usual_max: usual[1], unit, why }
}

impl Bound {
    /// Inside the hard bound (false for NaN).
    pub fn contains(&self, x: f64) -> bool {
        x >= self.min && x <= self.max
    }
    /// Inside the usual band (false for NaN).
    pub fn usual(&self, x: f64) -> bool {
        x >= self.usual_min && x <= self.usual_max
    }
}

fn with_unit(x: f64, unit: &str) -> String {
    if unit.is_empty() {
        format_number(x)
    } else {
        format!("{} {unit}", format_number(x))
    }
}

// ---------------------------------------------------------------------------------------
// The bounds, SI. (The dimensionless hydrodynamic coefficients of a file have their own,
// in `file::schema`; they are chosen so that every file inside them gives K inside these.)

/// g: hard 0.01–100 m/s², from Enceladus (0.11 m/s²) to ten times Earth's; usual 9.7–9.9
/// m/s² (Earth's surface gravity is 9.78–9.83 m/s²).
pub const G: Bound = bound(0.01, 100.0, [9.7, 9.9], "m/s^2", "from a small icy moon (0.1 m/s²) to ten times Earth's");
/// ρ: hard 100–20,000 kg/m³, from liquid methane (≈ 450 kg/m³) to mercury (13,500 kg/m³);
/// usual 990–1060 kg/m³ (fresh to sea water).
pub const RHO: Bound = bound(100.0, 2e4, [990.0, 1060.0], "kg/m^3", "any liquid, from liquid methane (450 kg/m³) to mercury (13,500 kg/m³)");
/// m1, m2, m3 (body plus added mass): hard 0.1 g – 100 t. Below or above, nothing swims,
/// and M v̇ = … (3.4) loses every digit or overflows; usual 10 g – 5 t.
pub const MASS: Bound = bound(1e-4, 1e5, [0.01, 5000.0], "kg", "from 0.1 g to 100 t (body plus added mass)");
/// m̄ (movable mass): hard 1 mg – 100 t; usual 1 g – 1 t.
pub const MOVABLE: Bound = bound(1e-6, 1e5, [1e-3, 1000.0], "kg", "from 1 mg to 100 t");
/// r_p2, r_p3: hard ±100 m (the offset lies inside the hull); usual ±1 m.
pub const OFFSET: Bound = bound(-100.0, 100.0, [-1.0, 1.0], "m", "an offset inside the hull, at most 100 m");
/// m_w·r_w: hard ±10⁵ kg·m (100 t at 1 m); usual ±100 kg·m.
pub const MASS_LENGTH: Bound = bound(-1e5, 1e5, [-100.0, 100.0], "kg*m", "at most 100 t at 1 m");
/// J1, J2, J3 (body plus added inertia): hard 10⁻⁹ – 10⁶ kg·m². A 1 g body 3 mm across has
/// about 10⁻⁹ kg·m²; below it (or subnormal), ω̇ = …/J (3.5) overflows. Usual 10⁻⁵ – 10⁴.
pub const INERTIA: Bound = bound(1e-9, 1e6, [1e-5, 1e4], "kg*m^2", "from 1e-9 kg*m² (a 1 g body 3 mm across) to 1e6 kg*m²");
/// Largest allowed condition number (largest over smallest diagonal element) of the
/// translational mass matrix M = diag(m1+m̄, m2+m̄, m3+m̄) and of J = diag(J1, J2, J3):
/// the eigenvalues of the linearised model spread by about this factor, and beyond 10⁶ the
/// stability and Newton computations lose more digits than the tolerances allow.
pub const CONDITION_MAX: f64 = 1e6;
/// The usual condition number of M or J: at most 10³ (the built-in vehicles: 2.3 and 16).
pub const CONDITION_USUAL: f64 = 1e3;

/// A force or moment coefficient K of (3.9)–(3.14): hard |K| ≤ 10⁹ (½ρS·C with ρ, S and C at
/// their file bounds); usual |K| ≤ 10⁵.
pub const K: Bound = bound(-1e9, 1e9, [-1e5, 1e5], "", "½ρS·C with ρ, S and C at their bounds");
/// A drag coefficient K_Dα, K_Dδ: drag never pulls forward, so K ≥ 0; usual ≤ 10⁵.
pub const K_DRAG: Bound = bound(0.0, 1e9, [0.0, 1e5], "", "drag is never negative (a negative drag accelerates the vehicle without bound)");
/// K_D0: as [`K_DRAG`], and a zero-angle drag of zero is unusual (usual 10⁻⁴ – 10⁵).
pub const K_D0: Bound = bound(0.0, 1e9, [1e-4, 1e5], "", "drag is never negative (a negative drag accelerates the vehicle without bound)");
/// Rotational damping K_q: hard |K_q| ≤ 10⁹; usual −10⁵ – 0 (a positive K_q feeds rotation
/// instead of damping it).
pub const K_Q: Bound = bound(-1e9, 1e9, [-1e5, 0.0], "", "½ρS·Kq with ρ, S and Kq at their bounds");

/// m0 range ends: hard ±10⁴ kg; usual ±100 kg.
pub const M0: Bound = bound(-1e4, 1e4, [-100.0, 100.0], "kg", "at most 10 t of excess mass either way");
/// r_p1 range ends: hard ±100 m; usual ±1 m.
pub const RP1: Bound = bound(-100.0, 100.0, [-1.0, 1.0], "m", "inside the hull, at most 100 m");
/// Tail range ends: hard ±π (an angle beyond ±180° repeats one inside); usual ±90°.
pub const TAIL: Bound = bound(-std::f64::consts::PI, std::f64::consts::PI, [-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2], "rad", "within ±180° (beyond, the angle repeats one inside)");
/// Actuator time constant τ: 0 (ideal) or 10⁻⁴ – 10⁴ s. A lag faster than 0.1 ms makes the
/// simulation stiff (the integrator's steps shrink to about τ); usual 0 or 1 ms – 100 s.
pub const TIME_CONSTANT: Bound = bound(0.0, 1e4, [0.0, 100.0], "s", "0 for an ideal actuator; a lag of more than 1e4 s (almost 3 h) is no actuator");
/// The smallest non-zero actuator time constant (see [`TIME_CONSTANT`]).
pub const TIME_CONSTANT_MIN: f64 = 1e-4;

// The [energy] table (issue 14). Hard bounds exclude the absurd; the usual bands hold small
// robots (Grace's assumed values sit well inside).
/// Pump energy per mass moved: 0 to 1e8 J/kg (100 kJ/g); usual at most 1e5 J/kg (100 J/g).
pub const PUMP_ENERGY: Bound = bound(0.0, 1e8, [0.0, 1e5], "J/kg", "energy is never negative; 100 kJ per gram pumped is no pump");
/// The pressure term: 0 to 1e6 J/(kg·m); usual at most 1e3 (the hydrostatic work is g = 9.8
/// J/(kg·m): a pump of 1 % efficiency).
pub const PUMP_DEPTH_ENERGY: Bound = bound(0.0, 1e6, [0.0, 1e3], "J/kg/m", "energy is never negative; the hydrostatic work is 9.8 J/(kg·m) at 100 % efficiency");
/// Movable-mass actuator energy per travel: 0 to 1e7 J/m; usual at most 1e4 J/m (100 J/cm).
pub const MOVABLE_ENERGY: Bound = bound(0.0, 1e7, [0.0, 1e4], "J/m", "energy is never negative; 100 kJ per centimetre is no actuator");
/// A power: 0 to 100 kW; usual at most 1 kW.
pub const POWER: Bound = bound(0.0, 1e5, [0.0, 1e3], "W", "power is never negative; 100 kW is no small robot");
/// The surface swimming speed: 1 mm/s to 20 m/s; usual 1 cm/s to 3 m/s.
pub const SURFACE_SPEED: Bound = bound(1e-3, 20.0, [0.01, 3.0], "m/s", "from 1 mm/s to 20 m/s");
// The [limits] table (issue 15).
/// A depth rating: 1 cm to 11,000 m (the deepest ocean); usual 0.5 m to 6,000 m.
pub const DEPTH_RATING: Bound = bound(0.01, 11_000.0, [0.5, 6_000.0], "m", "from 1 cm to 11,000 m, the deepest ocean");
/// The fitted α range: up to 90°; usual 5° to 30° (below stall).
pub const FITTED_ALPHA: Bound = bound(1e-3, std::f64::consts::FRAC_PI_2, [5.0 * std::f64::consts::PI / 180.0, 30.0 * std::f64::consts::PI / 180.0], "rad", "an angle of attack from 0 to 90°");
/// The smallest usual non-zero actuator time constant.
pub const TIME_CONSTANT_USUAL_MIN: f64 = 1e-3;

// ---------------------------------------------------------------------------------------

/// What is wrong with one value.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Problem {
    /// Infinite or NaN.
    NotFinite,
    /// Outside its hard bound (`subnormal`: the value is a subnormal number).
    OutOfBounds { bound: Bound, subnormal: bool },
    /// A non-zero actuator lag faster than [`TIME_CONSTANT_MIN`].
    LagTooFast,
    /// M or J not positive definite, or too badly conditioned; `diag` its diagonal.
    MassMatrix { matrix: &'static str, diag: [f64; 3], unit: &'static str, condition: f64 },
    /// An actuator range with min > max (or NaN ends).
    RangeOrder { min: f64, max: f64 },
    /// A rate limit that is not positive, or finite on an ideal actuator.
    RateLimit { rate_limit: f64, time_constant: f64 },
    /// A derived coefficient (`K_D0 = ½ρS·CD0`) with its own problem.
    Derived { derived: &'static str, value: f64, unit: &'static str, problem: Box<Problem> },
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::NotFinite => f.write_str("not a finite number; allowed: a finite value"),
            Problem::OutOfBounds { bound, subnormal } => write!(
                f,
                "{}outside the allowed range [{}, {}]: {}",
                if *subnormal { "a subnormal number, " } else { "" },
                format_number(bound.min),
                with_unit(bound.max, bound.unit),
                bound.why
            ),
            Problem::LagTooFast => write!(
                f,
                "a first-order lag faster than {} s makes the simulation stiff (steps of about τ); allowed: 0 (an ideal actuator) or {} s to {} s",
                format_number(TIME_CONSTANT_MIN),
                format_number(TIME_CONSTANT_MIN),
                format_number(TIME_CONSTANT.max)
            ),
            Problem::MassMatrix { matrix, diag, unit, condition } => {
                let d: Vec<String> = diag.iter().map(|x| format_number(*x)).collect();
                if diag.iter().all(|x| *x > 0.0) {
                    write!(
                        f,
                        "the mass matrix {matrix} = diag({}) {unit} has condition number {} (largest over smallest element); allowed: at most {} (beyond, the linearised model's eigenvalues spread too far for the solvers' tolerances)",
                        d.join(", "),
                        format_number(*condition),
                        format_number(CONDITION_MAX)
                    )
                } else {
                    write!(f, "the mass matrix {matrix} = diag({}) {unit} is not positive definite; every element must be greater than 0", d.join(", "))
                }
            }
            Problem::RangeOrder { min, max } => write!(
                f,
                "the range [{}, {}] needs finite ends with min ≤ max",
                format_number(*min),
                format_number(*max)
            ),
            Problem::RateLimit { rate_limit, time_constant } => {
                if *time_constant == 0.0 {
                    write!(f, "rate limit {} on an ideal actuator (time constant 0); an ideal actuator cannot be rate-limited (rate limit must be infinite)", format_number(*rate_limit))
                } else {
                    write!(f, "rate limit {} must be greater than 0 (infinite for none)", format_number(*rate_limit))
                }
            }
            Problem::Derived { derived, value, unit, problem } => {
                write!(f, "gives {derived} = {}, {problem}", with_unit(*value, unit))
            }
        }
    }
}

/// A vehicle that fails [`Vehicle::validate`]: the field (named by its vehicle-file path,
/// the hydrodynamics in the dimensional form: `mass.J3`, `hydrodynamics.KD0`,
/// `actuators.tail.max`), its value and the problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path} = {}: {problem}", with_unit(*value, unit))]
pub struct ValidationError {
    pub path: &'static str,
    /// The value (SI).
    pub value: f64,
    pub unit: &'static str,
    pub problem: Problem,
}

/// A value inside its hard bound but outside the usual band: allowed, worth a warning.
#[derive(Debug, Clone, PartialEq)]
pub struct Unusual {
    /// The field, as in [`ValidationError::path`].
    pub path: &'static str,
    /// The value (SI).
    pub value: f64,
    /// What is usual, in words with numbers ("usual 9.7–9.9 m/s²").
    pub usual: String,
}

impl fmt::Display for Unusual {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} is unusual (allowed, but check it): {}", self.path, self.usual)
    }
}

/// The usual band of a bound, in words.
pub(crate) fn usual_text(b: &Bound) -> String {
    format!("usual values lie in [{}, {}]", format_number(b.usual_min), with_unit(b.usual_max, b.unit))
}

/// The hydrodynamic coefficients in the order of the dimensional file form, with their
/// bounds: (path, value, bound).
fn hydro_values(v: &Vehicle) -> [(&'static str, f64, Bound); 15] {
    let h = &v.hydro;
    let u = |b: Bound, unit: &'static str| Bound { unit, ..b };
    [
        ("hydrodynamics.KD0", h.k_d0, u(K_D0, "kg/m")),
        ("hydrodynamics.KD_alpha", h.k_d_alpha, u(K_DRAG, "kg/m/rad^2")),
        ("hydrodynamics.KD_delta", h.k_d_delta, u(K_DRAG, "kg/m/rad^2")),
        ("hydrodynamics.KS_beta", h.k_s_beta, u(K, "kg/m/rad")),
        ("hydrodynamics.KS_delta", h.k_s_delta, u(K, "kg/m/rad")),
        ("hydrodynamics.KL0", h.k_l0, u(K, "kg/m")),
        ("hydrodynamics.KL_alpha", h.k_l_alpha, u(K, "kg/m/rad")),
        ("hydrodynamics.KM0", h.k_m0, u(K, "kg")),
        ("hydrodynamics.KMP_alpha", h.k_mp_alpha, u(K, "kg/rad")),
        ("hydrodynamics.KMR_beta", h.k_mr_beta, u(K, "kg/rad")),
        ("hydrodynamics.KMY_beta", h.k_my_beta, u(K, "kg/rad")),
        ("hydrodynamics.KMY_delta", h.k_my_delta, u(K, "kg/rad")),
        ("hydrodynamics.Kq1", h.k_q[0], u(K_Q, "kg*s/rad")),
        ("hydrodynamics.Kq2", h.k_q[1], u(K_Q, "kg*s/rad")),
        ("hydrodynamics.Kq3", h.k_q[2], u(K_Q, "kg*s/rad")),
    ]
}

/// Every bounded scalar of a vehicle: (path, value, bound).
fn values(v: &Vehicle) -> Vec<(&'static str, f64, Bound)> {
    let m = &v.mass;
    let a = &v.actuators;
    let mut out = vec![
        ("environment.g", v.environment.g, G),
        ("environment.rho", v.environment.rho, RHO),
        ("mass.m1", m.m[0], MASS),
        ("mass.m2", m.m[1], MASS),
        ("mass.m3", m.m[2], MASS),
        ("mass.movable", m.movable, MOVABLE),
        ("mass.rp2", m.rp_fixed[0], OFFSET),
        ("mass.rp3", m.rp_fixed[1], OFFSET),
        ("mass.mw_rw1", m.mw_rw[0], MASS_LENGTH),
        ("mass.mw_rw2", m.mw_rw[1], MASS_LENGTH),
        ("mass.mw_rw3", m.mw_rw[2], MASS_LENGTH),
        ("mass.J1", m.inertia[0], INERTIA),
        ("mass.J2", m.inertia[1], INERTIA),
        ("mass.J3", m.inertia[2], INERTIA),
    ];
    out.extend(hydro_values(v));
    out.extend([
        ("actuators.m0.min", a.m0.min, M0),
        ("actuators.m0.max", a.m0.max, M0),
        ("actuators.rp1.min", a.r_p1.min, RP1),
        ("actuators.rp1.max", a.r_p1.max, RP1),
        ("actuators.tail.min", a.tail.min, TAIL),
        ("actuators.tail.max", a.tail.max, TAIL),
        ("actuators.m0.time_constant", a.m0.time_constant, TIME_CONSTANT),
        ("actuators.rp1.time_constant", a.r_p1.time_constant, TIME_CONSTANT),
        ("actuators.tail.time_constant", a.tail.time_constant, TIME_CONSTANT),
        ("energy.pump", v.energy.pump, PUMP_ENERGY),
        ("energy.pump_per_depth", v.energy.pump_per_depth, PUMP_DEPTH_ENERGY),
        ("energy.movable_mass", v.energy.movable_mass, MOVABLE_ENERGY),
        ("energy.servo_power", v.energy.servo_power, POWER),
        ("energy.hotel_power", v.energy.hotel_power, POWER),
        ("energy.surface_speed", v.energy.surface_speed, SURFACE_SPEED),
        ("energy.surface_power", v.energy.surface_power, POWER),
    ]);
    out.extend(v.limits.depth_rating.map(|d| ("limits.depth_rating", d, DEPTH_RATING)));
    out.extend(v.limits.fitted_alpha_max.map(|a| ("limits.fitted_alpha_max", a, FITTED_ALPHA)));
    out
}

/// Check one value against its bound: `Ok(true)` if usual, `Ok(false)` if unusual.
pub(crate) fn check_bound(path: &'static str, value: f64, b: &Bound) -> Result<bool, ValidationError> {
    let err = |problem| ValidationError { path, value, unit: b.unit, problem };
    if !value.is_finite() {
        return Err(err(Problem::NotFinite));
    }
    if !b.contains(value) {
        return Err(err(Problem::OutOfBounds { bound: *b, subnormal: value.is_subnormal() }));
    }
    Ok(b.usual(value))
}

/// Condition number of a positive diagonal (largest over smallest element), or `None` if an
/// element is not positive.
fn condition(d: [f64; 3]) -> Option<f64> {
    if d.iter().all(|x| *x > 0.0 && x.is_finite()) {
        let max = d.iter().cloned().fold(f64::MIN, f64::max);
        let min = d.iter().cloned().fold(f64::MAX, f64::min);
        Some(max / min)
    } else {
        None
    }
}

fn smallest(d: [f64; 3]) -> usize {
    (0..3).min_by(|&i, &j| d[i].total_cmp(&d[j])).unwrap_or(0)
}

impl Vehicle {
    /// Check the vehicle as a whole (see the [module](self) docs for the bounds): every value
    /// finite and inside its bound, the mass matrices M and J positive definite with a
    /// condition number of at most [`CONDITION_MAX`], actuator ranges ordered, rate limits
    /// only on lagged actuators and no lag faster than [`TIME_CONSTANT_MIN`]. Returns the
    /// values outside their usual band (allowed, worth a warning), or the first error.
    ///
    /// ```
    /// let mut v = glidefish::vehicle::builtin::load("miniature-glider").unwrap();
    /// assert!(v.validate().unwrap().is_empty());
    /// v.mass.inertia[2] = 1e-320;
    /// let e = v.validate().unwrap_err();
    /// assert_eq!(e.path, "mass.J3");
    /// assert!(e.to_string().contains("subnormal"), "{e}");
    /// ```
    pub fn validate(&self) -> Result<Vec<Unusual>, ValidationError> {
        let mut unusual = Vec::new();
        for (path, value, b) in values(self) {
            let usual = check_bound(path, value, &b)?;
            if path.ends_with(".time_constant") && value > 0.0 && value < TIME_CONSTANT_MIN {
                return Err(ValidationError { path, value, unit: "s", problem: Problem::LagTooFast });
            }
            if path.ends_with(".time_constant") {
                if !(value == 0.0 || (value >= TIME_CONSTANT_USUAL_MIN && usual)) {
                    let usual = format!("usual values are 0 (ideal) or in [{}, {}]", format_number(TIME_CONSTANT_USUAL_MIN), with_unit(b.usual_max, b.unit));
                    unusual.push(Unusual { path, value, usual });
                }
            } else if !usual {
                unusual.push(Unusual { path, value, usual: usual_text(&b) });
            }
        }
        let a = &self.actuators;
        for (name, act) in [("m0", &a.m0), ("rp1", &a.r_p1), ("tail", &a.tail)] {
            check_actuator(name, act)?;
        }
        // M = diag(m1+m̄, m2+m̄, m3+m̄) (3.4) and J = diag(J1, J2, J3) (3.5), rigid plus added.
        let blocks: [(&'static str, [f64; 3], &'static str, [&'static str; 3]); 2] = [
            ("M = diag(m1+m̄, m2+m̄, m3+m̄)", self.mass_matrix_diag(), "kg", ["mass.m1", "mass.m2", "mass.m3"]),
            ("J = diag(J1, J2, J3)", self.mass.inertia, "kg*m^2", ["mass.J1", "mass.J2", "mass.J3"]),
        ];
        for (matrix, diag, unit, paths) in blocks {
            let i = smallest(diag);
            let err = |condition| ValidationError {
                path: paths[i],
                value: diag[i],
                unit,
                problem: Problem::MassMatrix { matrix, diag, unit, condition },
            };
            match condition(diag) {
                None => return Err(err(f64::INFINITY)),
                Some(c) if c > CONDITION_MAX => return Err(err(c)),
                Some(c) if c > CONDITION_USUAL => unusual.push(Unusual {
                    path: paths[i],
                    value: diag[i],
                    usual: format!(
                        "the mass matrix {matrix} = diag({}) {unit} has condition number {}; usual at most {}",
                        diag.map(format_number).join(", "),
                        format_number(c),
                        format_number(CONDITION_USUAL)
                    ),
                }),
                Some(_) => {}
            }
        }
        Ok(unusual)
    }
}

fn check_actuator(name: &'static str, a: &Actuator) -> Result<(), ValidationError> {
    let path = |key: &str| -> &'static str {
        match (name, key) {
            ("m0", "min") => "actuators.m0.min",
            ("rp1", "min") => "actuators.rp1.min",
            ("tail", "min") => "actuators.tail.min",
            ("m0", _) => "actuators.m0.rate_limit",
            ("rp1", _) => "actuators.rp1.rate_limit",
            _ => "actuators.tail.rate_limit",
        }
    };
    if !(a.min <= a.max) {
        return Err(ValidationError { path: path("min"), value: a.min, unit: "", problem: Problem::RangeOrder { min: a.min, max: a.max } });
    }
    let rate_ok = if a.has_lag() { a.rate_limit > 0.0 } else { a.rate_limit == f64::INFINITY };
    if !rate_ok {
        return Err(ValidationError {
            path: path("rate_limit"),
            value: a.rate_limit,
            unit: "",
            problem: Problem::RateLimit { rate_limit: a.rate_limit, time_constant: a.time_constant },
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::builtin;

    #[test]
    fn builtins_are_valid_and_usual() {
        for name in builtin::names() {
            let v = builtin::load(name).unwrap();
            assert_eq!(v.validate().unwrap(), vec![], "{name}");
        }
    }

    #[test]
    fn bounds_hold_their_usual_bands() {
        for b in [G, RHO, MASS, MOVABLE, OFFSET, MASS_LENGTH, INERTIA, K, K_DRAG, K_D0, K_Q, M0, RP1, TAIL, TIME_CONSTANT] {
            assert!(b.min <= b.usual_min && b.usual_min <= b.usual_max && b.usual_max <= b.max, "{b:?}");
        }
    }

    #[test]
    fn overflowing_coefficient_and_bad_matrices() {
        let base = builtin::load("miniature-glider").unwrap();
        let mut v = base.clone();
        v.hydro.k_d0 = f64::INFINITY;
        let e = v.validate().unwrap_err();
        assert_eq!((e.path, &e.problem), ("hydrodynamics.KD0", &Problem::NotFinite), "{e}");
        let mut v = base.clone();
        v.hydro.k_d0 = -1.0;
        assert_eq!(v.validate().unwrap_err().path, "hydrodynamics.KD0");
        let mut v = base.clone();
        v.mass.m = [1e-4, 1e5, 1.0];
        v.mass.movable = 1e-6;
        let e = v.validate().unwrap_err();
        assert_eq!(e.path, "mass.m1", "{e}");
        assert!(e.to_string().contains("condition number"), "{e}");
        let mut v = base.clone();
        v.actuators.tail.time_constant = 1e-9;
        v.actuators.tail.rate_limit = 1.0;
        assert_eq!(v.validate().unwrap_err().problem, Problem::LagTooFast);
        let mut v = base;
        v.actuators.tail.rate_limit = 1.0; // ideal actuator with a rate limit
        assert_eq!(v.validate().unwrap_err().path, "actuators.tail.rate_limit");
    }
}
