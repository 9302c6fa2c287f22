//! Vehicle parameter sets: the SI description of one gliding robot.
//!
//! A [`Vehicle`] is what the model consumes: plain SI numbers, validated. It is produced by
//! parsing a vehicle file (TOML with units and provenance, see [`file`]) or taken from the
//! built-in set ([`builtin`]). Hydrodynamic coefficients are stored in the *dimensional*
//! form `force = K·V²` (Leonard & Graver; Chapter 6); a file written in the dissertation's
//! dimensionless form `force = ½ρV²S·C` (eqs 3.9–3.14) is converted with `K = ½ρS·C` on load.

pub mod builtin;
pub mod file;
pub mod validate;
pub mod writer;

pub use file::{parse_vehicle, FieldInfo, Provenance, VehicleError, VehicleWarning};
pub use validate::{Unusual, ValidationError};

/// Mass and inertia properties (Chapter 3, Fig. 3.1), all SI.
#[derive(Debug, Clone, PartialEq)]
pub struct MassProperties {
    /// Body plus added mass along body x, y, z (kg), **excluding** the movable mass.
    /// The model's mass matrix is `M = diag(m1+m̄, m2+m̄, m3+m̄)` (PARAMETERS.md).
    pub m: [f64; 3],
    /// Movable (sliding) mass m̄ (kg).
    pub movable: f64,
    /// Fixed offsets r_p2, r_p3 of the movable mass from the geometric centre (m);
    /// r_p1 is a control.
    pub rp_fixed: [f64; 2],
    /// Stationary point mass times its position, m_w·r_w (kg·m), body frame
    /// (bottom-heaviness is a positive third component: z points down).
    pub mw_rw: [f64; 3],
    /// Diagonal inertia J1, J2, J3 (kg·m²), body plus added inertia.
    pub inertia: [f64; 3],
}

/// Surroundings.
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    /// Gravitational acceleration g (m/s²).
    pub g: f64,
    /// Water density ρ (kg/m³).
    pub rho: f64,
}

/// Hydrodynamic coefficients in dimensional form (eqs 3.9–3.14 with K = ½ρS·C):
///
/// ```text
/// D  = V² (K_D0 + K_Dα α² + K_Dδ δ²)          (3.9)
/// F_S = V² (K_Sβ β + K_Sδ δ)                   (3.10)
/// L  = V² (K_L0 + K_Lα α)                      (3.11)
/// M1 = V² (K_MRβ β + K_q1 ω1)                  (3.12)
/// M2 = V² (K_M0 + K_MPα α + K_q2 ω2)           (3.13)
/// M3 = V² (K_MYβ β + K_q3 ω3 + K_MYδ δ)        (3.14)
/// ```
/// Forces in N with V in m/s, so force coefficients are kg/m (per rad or rad² where an angle
/// multiplies them); moment coefficients are kg (per rad); damping K_q is kg·s/rad.
/// All angles, the tail angle δ included, in radians.
#[derive(Debug, Clone, PartialEq)]
pub struct Hydrodynamics {
    pub k_d0: f64,
    pub k_d_alpha: f64,
    pub k_d_delta: f64,
    pub k_s_beta: f64,
    pub k_s_delta: f64,
    pub k_l0: f64,
    pub k_l_alpha: f64,
    pub k_mr_beta: f64,
    pub k_m0: f64,
    pub k_mp_alpha: f64,
    pub k_my_beta: f64,
    pub k_my_delta: f64,
    /// Rotational damping K_q1, K_q2, K_q3 (kg·s/rad).
    pub k_q: [f64; 3],
}

impl Hydrodynamics {
    /// All coefficients zero: no hydrodynamic forces or moments (Kirchhoff's equations).
    pub fn none() -> Self {
        Hydrodynamics {
            k_d0: 0.0,
            k_d_alpha: 0.0,
            k_d_delta: 0.0,
            k_s_beta: 0.0,
            k_s_delta: 0.0,
            k_l0: 0.0,
            k_l_alpha: 0.0,
            k_mr_beta: 0.0,
            k_m0: 0.0,
            k_mp_alpha: 0.0,
            k_my_beta: 0.0,
            k_my_delta: 0.0,
            k_q: [0.0; 3],
        }
    }
}

/// One actuator: an admissible range, and optionally a first-order lag with a rate limit.
///
/// With `time_constant = 0` the actuator is ideal: the command (clamped to the range) acts
/// at once, and `rate_limit` must be infinite. With `time_constant > 0` the actuator state
/// obeys `ẋ = clamp((u − x)/τ, −rate, +rate)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator {
    /// Lower end of the range (SI).
    pub min: f64,
    /// Upper end of the range (SI).
    pub max: f64,
    /// Largest |ẋ| (SI per second); `f64::INFINITY` for none.
    pub rate_limit: f64,
    /// First-order lag time constant τ (s); 0 for an ideal actuator.
    pub time_constant: f64,
}

impl Actuator {
    /// Clamp a command into the range.
    pub fn clamp(&self, u: f64) -> f64 {
        u.clamp(self.min, self.max)
    }
    /// Whether the actuator has its own state (a lag).
    pub fn has_lag(&self) -> bool {
        self.time_constant > 0.0
    }
}

/// The three controls of a gliding robotic fish.
#[derive(Debug, Clone, PartialEq)]
pub struct Actuators {
    /// Excess mass m0 = m_s + m̄ − m (kg): positive sinks (net buoyancy −m0·g).
    pub m0: Actuator,
    /// Movable-mass position r_p1 along body x (m).
    pub r_p1: Actuator,
    /// Tail angle δ (rad), positive about body z.
    pub tail: Actuator,
}

/// One of the three controls, for messages and range checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    M0,
    RP1,
    Tail,
}

impl Control {
    /// The name in messages (`m0`, `r_p1`, `tail`).
    pub fn name(self) -> &'static str {
        match self {
            Control::M0 => "m0",
            Control::RP1 => "r_p1",
            Control::Tail => "tail",
        }
    }
    /// The unit it is shown in, and the factor from SI to that unit.
    pub fn display_unit(self) -> (&'static str, f64) {
        match self {
            Control::M0 => ("g", 1e3),
            Control::RP1 => ("cm", 1e2),
            Control::Tail => ("deg", 180.0 / std::f64::consts::PI),
        }
    }
}

use crate::units::round6;

/// A control value outside the vehicle's actuator range (values SI; shown in g, cm, deg to
/// six significant digits).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{} = {}{unit} is outside the actuator range of {vehicle} [{}{unit}, {}{unit}] (vehicle file [actuators])", control.name(), round6(*value * control.display_unit().1), round6(*min * control.display_unit().1), round6(*max * control.display_unit().1), unit = control.display_unit().0)]
pub struct OutOfRange {
    pub vehicle: String,
    pub control: Control,
    pub value: f64,
    pub min: f64,
    pub max: f64,
}

impl Actuators {
    /// The actuator of one control.
    pub fn of(&self, c: Control) -> &Actuator {
        match c {
            Control::M0 => &self.m0,
            Control::RP1 => &self.r_p1,
            Control::Tail => &self.tail,
        }
    }
}

impl Vehicle {
    /// Check that `value` (SI) lies inside the actuator range of control `c`; commands
    /// outside it are bad input, never silently clamped.
    pub fn check_control(&self, c: Control, value: f64) -> Result<(), OutOfRange> {
        let a = self.actuators.of(c);
        // `!(inside)` rejects NaN too
        if !(value >= a.min && value <= a.max) {
            return Err(OutOfRange { vehicle: self.name.clone(), control: c, value, min: a.min, max: a.max });
        }
        Ok(())
    }

    /// [`Vehicle::check_control`] for all three controls.
    pub fn check_controls(&self, u: &crate::dynamics::Controls) -> Result<(), OutOfRange> {
        self.check_control(Control::M0, u.m0)?;
        self.check_control(Control::RP1, u.r_p1)?;
        self.check_control(Control::Tail, u.tail)
    }
}

/// What the vehicle's consumers cost (the optional `[energy]` table of a vehicle file; SI).
///
/// The dissertation prints none of these numbers: the defaults ([`EnergyModel::default`])
/// are assumed for Grace's hardware (Table 2.1) and documented in docs/vehicle-file.md.
/// The pump term follows eq (4.12): moving ballast Δm at depth z costs
/// `|Δm| (e_pump + e_depth z)`, where `e_depth` carries the hydrostatic work ρ g z ΔV
/// (= g z Δm) divided by the pump's efficiency.
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyModel {
    /// Pump energy per mass of ballast moved at the surface, e_pump (J/kg).
    pub pump: f64,
    /// Pump energy per mass moved per metre of depth, e_depth (J/(kg·m)): the pressure term.
    pub pump_per_depth: f64,
    /// Movable-mass actuator energy per travel (J/m).
    pub movable_mass: f64,
    /// Tail-servo power while it moves (W).
    pub servo_power: f64,
    /// Hotel load: electronics and sensors, always on (W).
    pub hotel_power: f64,
    /// Surface swimming speed by tail flapping (m/s).
    pub surface_speed: f64,
    /// Power drawn while swimming on the surface (W), the flapping tail included.
    pub surface_power: f64,
}

impl Default for EnergyModel {
    /// The assumed values for Grace (docs/vehicle-file.md says how each was chosen).
    fn default() -> Self {
        EnergyModel {
            pump: 3.0e3,           // 3 J/g
            pump_per_depth: 40.0,  // 0.04 J/g/m
            movable_mass: 200.0,   // 2 J/cm
            servo_power: 4.0,
            hotel_power: 1.5,
            surface_speed: 0.15,
            surface_power: 6.0,
        }
    }
}

/// Where the vehicle and its model may be used (the optional `[limits]` table): a simulation
/// that goes beyond them warns (`sim::domain`); nothing is clamped.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OperatingLimits {
    /// The depth the hull is rated for (m, positive down); `None`: not known.
    pub depth_rating: Option<f64>,
    /// The largest |α| the hydrodynamic coefficients were fitted for (rad); `None`: not
    /// known, and the simulation assumes 15° (`sim::domain::ASSUMED_FITTED_ALPHA`).
    pub fitted_alpha_max: Option<f64>,
}

/// A validated vehicle, SI throughout.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    pub name: String,
    pub description: String,
    pub mass: MassProperties,
    pub environment: Environment,
    pub hydro: Hydrodynamics,
    pub actuators: Actuators,
    /// The energy of the consumers (the `[energy]` table; the assumed defaults when absent).
    pub energy: EnergyModel,
    /// Depth rating and the fitted α range (the `[limits]` table; unknown when absent).
    pub limits: OperatingLimits,
    /// Every parameter as written in the file, with unit and provenance (for display).
    pub fields: Vec<FieldInfo>,
}

impl Vehicle {
    /// Diagonal of the translational mass matrix M = diag(m1+m̄, m2+m̄, m3+m̄).
    pub fn mass_matrix_diag(&self) -> [f64; 3] {
        let mb = self.mass.movable;
        [self.mass.m[0] + mb, self.mass.m[1] + mb, self.mass.m[2] + mb]
    }
}
