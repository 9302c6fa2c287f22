//! Identification: a least-squares fit of named vehicle parameters to observed steady
//! motions (spirals, §5.2, or glides, §4.1).
//!
//! An [`Observation`] is one steady motion: its controls (m0, r_p1, δ; δ = 0 for a glide)
//! and the outputs that were measured (θ, φ, ω3, V, α, β, ... see [`Output`]), each with a
//! standard deviation σ. A [`Parameter`] is a named field of the model: `mw_rw3`, a
//! hydrodynamic coefficient in dimensional form (`KD0`, `KL_alpha`, ..., `Kq2`) or in the
//! dissertation's dimensionless form (`CD0`, `CMP_alpha`, ..., converted with the vehicle's
//! ½ρS), `g`, a mass or inertia, or `zcg_mass` (see [`Observation::z_cg`]).
//!
//! [`fit`] minimises χ² = Σ ((predicted − observed)/σ)² with Levenberg–Marquardt, where each
//! prediction solves the steady-motion equations ([`crate::equilibrium`]) for the current
//! parameters, warm-started from the same row's solution at the previous accepted iterate
//! (and falling back to the solvers' own strategies: the dissertation's guess, continuation
//! from the straight glide). The Jacobian of the predictions with respect to the parameters
//! comes from the implicit-function theorem at each solved equilibrium x*(p):
//!
//! ```text
//! f(x*(p), p) = 0   ⇒   dx*/dp = −(∂f/∂x)⁻¹ ∂f/∂p,     dy/dp = (∂y/∂x) dx*/dp
//! ```
//!
//! with ∂f/∂x and ∂y/∂x exact (forward-mode AD, the same Jacobian Newton uses) and ∂f/∂p by
//! central differences of the residual at fixed x (relative step 10⁻⁶, see
//! [`FitOptions::parameter_step`]; most parameters enter the residual linearly, so the
//! difference is exact up to rounding). No equilibrium is re-solved for the Jacobian.
//!
//! The result ([`Fit`]) holds the fitted values, the covariance (JᵀJ)⁻¹ with standard errors
//! both unscaled (σ taken as the true standard deviations) and scaled by the reduced
//! chi-square s² = χ²/(m − n), the correlation matrix, every residual, χ², the iterations and
//! why the iteration stopped. A failure is an [`IdentifyError`] that names what went wrong (a
//! row whose equilibrium cannot be solved names the row).
//!
//! [`file`] reads observation files (CSV with units in the column names) into observations;
//! [`request`] runs a whole identification from a request (vehicle, file, parameters, σ rules,
//! row selection) and gives the fitted values as updates of the vehicle file, which
//! [`crate::vehicle::writer::update_vehicle_source`] writes back into the file's text.
//!
//! ```
//! use glidefish::dynamics::{Controls, Model};
//! use glidefish::equilibrium::{spiral, NewtonOptions};
//! use glidefish::identify::{fit, FitOptions, Measurement, MotionKind, Observation, Output, Parameter, Problem};
//!
//! let vehicle = glidefish::vehicle::builtin::load("miniature-glider").unwrap();
//! let mut truth = Model::new(&vehicle);
//! truth.mw_rw[2] = 0.0063;
//! // two synthetic spirals
//! let mut observations = Vec::new();
//! for (i, tail) in [40.0_f64, 50.0].iter().enumerate() {
//!     let u = Controls::new(0.025, 0.005, tail.to_radians());
//!     let s = spiral::solve(&truth, u, None, &NewtonOptions::default()).unwrap();
//!     observations.push(Observation {
//!         label: format!("row {}", i + 1),
//!         kind: MotionKind::Spiral,
//!         controls: u,
//!         z_cg: None,
//!         measurements: vec![
//!             Measurement { output: Output::Theta, value: s.theta, sigma: 1e-3 },
//!             Measurement { output: Output::Speed, value: s.speed, sigma: 1e-3 },
//!         ],
//!     });
//! }
//! let problem = Problem {
//!     model: Model::new(&vehicle), // starts from the built-in 0.0060 kg·m
//!     parameters: vec![Parameter::parse("mw_rw3", &vehicle).unwrap()],
//!     observations,
//!     zcg_mass: None,
//! };
//! let f = fit(&problem, None, &FitOptions::default()).unwrap();
//! assert!((f.parameters[0].value - 0.0063).abs() < 1e-9);
//! ```

pub mod file;
pub mod request;

use std::fmt;

use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use num_dual::{jacobian, DualSVec64};

use crate::dynamics::{Controls, Model};
use crate::equilibrium::glide::{self, GlideEquations};
use crate::equilibrium::newton::{self, System};
use crate::equilibrium::spiral::{self, SpiralEquations};
use crate::equilibrium::{wrap_angle, EquilibriumError, NewtonOptions, Start};
use crate::scalar::Scalar;
use crate::units::Dimension;
use crate::vehicle::{Hydrodynamics, Vehicle};

// ---------------------------------------------------------------------------------------
// Observations.

/// Which steady motion an observation is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotionKind {
    /// A steady spiral (§5.1–5.2), unknowns (θ, φ, ω3, V, α, β).
    Spiral,
    /// A steady glide in the sagittal plane (§4.1), unknowns (θ, V, α), tail angle 0.
    Glide,
}

impl MotionKind {
    pub fn as_str(self) -> &'static str {
        match self {
            MotionKind::Spiral => "spiral",
            MotionKind::Glide => "glide",
        }
    }
}

/// An observable output of a steady motion, in SI units (angles in rad).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Output {
    /// Pitch θ (rad).
    Theta,
    /// Roll φ (rad); spirals only.
    Phi,
    /// Rate about the inertial vertical ω3 (rad/s); spirals only.
    W3,
    /// Speed V (m/s).
    Speed,
    /// Angle of attack α (rad).
    Alpha,
    /// Sideslip β (rad); spirals only.
    Beta,
    /// Vertical speed k·v with the sideslip component (m/s, positive descending); spirals.
    VerticalSpeed,
    /// Turning radius √(V² − ż²)/|ω3| (m); spirals.
    Radius,
    /// The dissertation's vertical speed without the v2 component (Table 5.2, m/s); spirals.
    VerticalSpeedDissertation,
    /// The dissertation's radius from that vertical speed (Table 5.2, m); spirals.
    RadiusDissertation,
    /// Glide angle θ_g = θ − α (rad, positive gliding up); glides only.
    GlideAngle,
}

impl Output {
    /// Every output, in report order.
    pub const ALL: [Output; 11] = [
        Output::Theta,
        Output::Phi,
        Output::W3,
        Output::Speed,
        Output::Alpha,
        Output::Beta,
        Output::VerticalSpeed,
        Output::Radius,
        Output::VerticalSpeedDissertation,
        Output::RadiusDissertation,
        Output::GlideAngle,
    ];

    /// Short name: `theta`, `phi`, `w3`, `V`, `alpha`, `beta`, `V_vertical`, `R`,
    /// `V_vertical_dissertation`, `R_dissertation`, `theta_g`.
    pub fn name(self) -> &'static str {
        match self {
            Output::Theta => "theta",
            Output::Phi => "phi",
            Output::W3 => "w3",
            Output::Speed => "V",
            Output::Alpha => "alpha",
            Output::Beta => "beta",
            Output::VerticalSpeed => "V_vertical",
            Output::Radius => "R",
            Output::VerticalSpeedDissertation => "V_vertical_dissertation",
            Output::RadiusDissertation => "R_dissertation",
            Output::GlideAngle => "theta_g",
        }
    }

    /// The output of a short name (see [`Output::name`]).
    pub fn from_name(name: &str) -> Option<Output> {
        Output::ALL.iter().copied().find(|o| o.name() == name)
    }

    /// The dimension of the output.
    pub fn dimension(self) -> Dimension {
        match self {
            Output::Theta | Output::Phi | Output::Alpha | Output::Beta | Output::GlideAngle => Dimension::ANGLE,
            Output::W3 => Dimension::ANGULAR_RATE,
            Output::Speed | Output::VerticalSpeed | Output::VerticalSpeedDissertation => Dimension::SPEED,
            Output::Radius | Output::RadiusDissertation => Dimension::LENGTH,
        }
    }

    /// Whether the output is an angle (residuals are wrapped to (−π, π]).
    pub fn is_angle(self) -> bool {
        self.dimension() == Dimension::ANGLE
    }

    /// Whether a motion of `kind` has this output.
    pub fn applies_to(self, kind: MotionKind) -> bool {
        match kind {
            MotionKind::Spiral => self != Output::GlideAngle,
            MotionKind::Glide => matches!(self, Output::Theta | Output::Speed | Output::Alpha | Output::GlideAngle),
        }
    }
}

impl fmt::Display for Output {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One measured output: value and standard deviation σ, SI (angles in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    pub output: Output,
    pub value: f64,
    pub sigma: f64,
}

/// One observed steady motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Names the row in messages and reports (e.g. `"table_5_2.csv:7"`).
    pub label: String,
    pub kind: MotionKind,
    /// Controls, SI; `tail` = 0 for a glide.
    pub controls: Controls,
    /// The centre of gravity below the geometric centre (m), if the data give it per row
    /// (Table 4.1). The row's model then has m_w·r_w3 = z_cg · M with M the problem's
    /// [`Problem::zcg_mass`] (or the fitted `zcg_mass` parameter); `mw_rw3` itself cannot
    /// then be fitted.
    pub z_cg: Option<f64>,
    pub measurements: Vec<Measurement>,
}

/// Half a unit of the last printed digit of a number as written (`"-44.5"` → 0.05,
/// `"0.0698"` → 0.00005, `"25"` → 0.5, `"1.5e-3"` → 0.00005): the largest error that
/// rounding to the printed digits can make, in the cell's own units. `None` if the text is
/// not a plain decimal number.
///
/// This is the default σ of a transcribed table value. It is an upper bound of the rounding
/// error; the standard deviation of a rounding error uniformly spread over that interval is
/// 1/√3 of it, so a fit whose only error is rounding has an expected reduced chi-square of
/// about 1/3.
pub fn printed_rounding(cell: &str) -> Option<f64> {
    let t = cell.trim().replace('\u{2212}', "-");
    t.parse::<f64>().ok().filter(|v| v.is_finite())?;
    let (mantissa, exponent) = match t.find(['e', 'E']) {
        Some(i) => (&t[..i], t[i + 1..].parse::<i32>().ok()?),
        None => (&t[..], 0),
    };
    let mantissa = mantissa.trim_start_matches(['+', '-']);
    if mantissa.is_empty() || !mantissa.chars().all(|c| c.is_ascii_digit() || c == '.') {
        return None;
    }
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    Some(0.5 * 10f64.powi(exponent - decimals))
}

// ---------------------------------------------------------------------------------------
// Parameters.

/// What a parameter changes in the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// m1, m2, m3 (body + added mass, excluding the movable mass): index 0..3.
    Mass(usize),
    /// The movable mass m̄ (also enters M = diag(m_i + m̄)).
    Movable,
    /// r_p2, r_p3: index 0..2.
    MovableOffset(usize),
    /// m_w·r_w1..3: index 0..3.
    MwRw(usize),
    /// J1..J3: index 0..3.
    Inertia(usize),
    /// Gravitational acceleration g.
    Gravity,
    /// A dimensional hydrodynamic coefficient, index into [`HYDRO`] (KD0, ..., Kq3).
    Hydro(usize),
    /// The mass M in m_w·r_w3 = z_cg·M of rows that give z_cg (Table 4.1). Not a vehicle
    /// field.
    ZcgMass,
}

/// The hydrodynamic coefficients: (dimensional name, dimensionless name, dimension of K,
/// dimension of C, what). Dimensional order as in `[hydrodynamics] form = "dimensional"`.
/// `Kq1..3` have one name: the dimensional K_q (kg·s/rad); a dimensionless-form file
/// stores K_q/(½ρS) in m·s/rad under the same name.
pub const HYDRO: [(&str, &str, Dimension, Dimension, &str); 15] = [
    ("KD0", "CD0", Dimension::MASS_PER_LENGTH, Dimension::DIMENSIONLESS, "drag at zero angle (3.9)"),
    ("KD_alpha", "CD_alpha", Dimension::MASS_PER_LENGTH_PER_RAD2, Dimension::PER_RAD2, "drag growth with α² (3.9)"),
    ("KD_delta", "CD_delta", Dimension::MASS_PER_LENGTH_PER_RAD2, Dimension::PER_RAD2, "drag growth with δ² (3.9)"),
    ("KS_beta", "CS_beta", Dimension::MASS_PER_LENGTH_PER_RAD, Dimension::PER_RAD, "side force per sideslip (3.10)"),
    ("KS_delta", "CS_delta", Dimension::MASS_PER_LENGTH_PER_RAD, Dimension::PER_RAD, "side force per tail angle (3.10)"),
    ("KL0", "CL0", Dimension::MASS_PER_LENGTH, Dimension::DIMENSIONLESS, "lift at zero angle (3.11)"),
    ("KL_alpha", "CL_alpha", Dimension::MASS_PER_LENGTH_PER_RAD, Dimension::PER_RAD, "lift slope (3.11)"),
    ("KM0", "CM0", Dimension::MASS_MOMENT, Dimension::LENGTH, "pitch moment at zero angle (3.13)"),
    ("KMP_alpha", "CMP_alpha", Dimension::MASS_PER_RAD, Dimension::LENGTH_PER_RAD, "pitch moment slope (3.13)"),
    ("KMR_beta", "CMR_beta", Dimension::MASS_PER_RAD, Dimension::LENGTH_PER_RAD, "roll moment per sideslip (3.12)"),
    ("KMY_beta", "CMY_beta", Dimension::MASS_PER_RAD, Dimension::LENGTH_PER_RAD, "yaw moment per sideslip (3.14)"),
    ("KMY_delta", "CMY_delta", Dimension::MASS_PER_RAD, Dimension::LENGTH_PER_RAD, "yaw moment per tail angle (3.14)"),
    ("Kq1", "Kq1", Dimension::MASS_TIME_PER_RAD, Dimension::LENGTH_TIME_PER_RAD, "roll damping (3.12)"),
    ("Kq2", "Kq2", Dimension::MASS_TIME_PER_RAD, Dimension::LENGTH_TIME_PER_RAD, "pitch damping (3.13)"),
    ("Kq3", "Kq3", Dimension::MASS_TIME_PER_RAD, Dimension::LENGTH_TIME_PER_RAD, "yaw damping (3.14)"),
];

fn hydro_mut(h: &mut Hydrodynamics, i: usize) -> &mut f64 {
    match i {
        0 => &mut h.k_d0,
        1 => &mut h.k_d_alpha,
        2 => &mut h.k_d_delta,
        3 => &mut h.k_s_beta,
        4 => &mut h.k_s_delta,
        5 => &mut h.k_l0,
        6 => &mut h.k_l_alpha,
        7 => &mut h.k_m0,
        8 => &mut h.k_mp_alpha,
        9 => &mut h.k_mr_beta,
        10 => &mut h.k_my_beta,
        11 => &mut h.k_my_delta,
        12 => &mut h.k_q[0],
        13 => &mut h.k_q[1],
        _ => &mut h.k_q[2],
    }
}

/// (name, target, dimension, what) of the mass and environment parameters.
const BODY: [(&str, Target, Dimension, &str); 13] = [
    ("m1", Target::Mass(0), Dimension::MASS, "body + added mass along x"),
    ("m2", Target::Mass(1), Dimension::MASS, "body + added mass along y"),
    ("m3", Target::Mass(2), Dimension::MASS, "body + added mass along z"),
    ("movable", Target::Movable, Dimension::MASS, "movable mass m̄"),
    ("rp2", Target::MovableOffset(0), Dimension::LENGTH, "y offset of the movable mass"),
    ("rp3", Target::MovableOffset(1), Dimension::LENGTH, "z offset of the movable mass"),
    ("mw_rw1", Target::MwRw(0), Dimension::MASS_LENGTH, "m_w·r_w1"),
    ("mw_rw2", Target::MwRw(1), Dimension::MASS_LENGTH, "m_w·r_w2"),
    ("mw_rw3", Target::MwRw(2), Dimension::MASS_LENGTH, "m_w·r_w3 (bottom-heaviness)"),
    ("J1", Target::Inertia(0), Dimension::INERTIA, "roll inertia"),
    ("J2", Target::Inertia(1), Dimension::INERTIA, "pitch inertia"),
    ("J3", Target::Inertia(2), Dimension::INERTIA, "yaw inertia"),
    ("g", Target::Gravity, Dimension::ACCELERATION, "gravitational acceleration"),
];

/// A named parameter of the fit. Its value is in SI units of its own name: `CD0` is the
/// dimensionless C_D0, `KD0` the dimensional K_D0 in kg/m; the model gets `scale × value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The canonical name (`mw_rw3`, `KD0`, `CD0`, `g`, `zcg_mass`).
    pub name: String,
    pub target: Target,
    /// Model value = scale × parameter value: ½ρS for a dimensionless coefficient, else 1.
    pub scale: f64,
    pub dimension: Dimension,
    pub description: &'static str,
}

impl Parameter {
    /// Every accepted name, for messages.
    pub fn names() -> Vec<&'static str> {
        let mut v: Vec<&'static str> = BODY.iter().map(|b| b.0).collect();
        v.extend(HYDRO.iter().map(|h| h.0));
        v.extend(HYDRO.iter().take(12).map(|h| h.1));
        v.push("zcg_mass");
        v
    }

    /// A parameter by name: `mw_rw3` (or `mass.mw_rw3`), `g` (`environment.g`), `KD0`,
    /// `CD0` (`hydrodynamics.CD0`), `zcg_mass`. A dimensionless coefficient needs the
    /// vehicle's ρ and S (a vehicle file in the dimensionless form of `[hydrodynamics]`).
    pub fn parse(name: &str, vehicle: &Vehicle) -> Result<Parameter, IdentifyError> {
        let key = name.trim();
        let key = ["mass.", "environment.", "hydrodynamics."]
            .iter()
            .find_map(|p| key.strip_prefix(p))
            .unwrap_or(key);
        if key == "zcg_mass" {
            return Ok(Parameter::zcg_mass());
        }
        if let Some((n, t, d, what)) = BODY.iter().find(|b| b.0 == key) {
            return Ok(Parameter { name: n.to_string(), target: *t, scale: 1.0, dimension: *d, description: what });
        }
        if let Some(i) = HYDRO.iter().position(|h| h.0 == key) {
            let h = HYDRO[i];
            return Ok(Parameter { name: h.0.into(), target: Target::Hydro(i), scale: 1.0, dimension: h.2, description: h.4 });
        }
        if let Some(i) = HYDRO.iter().take(12).position(|h| h.1 == key) {
            let h = HYDRO[i];
            let Some(area) = hydro_area(vehicle) else {
                return Err(IdentifyError::UnknownParameter {
                    name: name.to_string(),
                    reason: format!(
                        "{key} is a dimensionless coefficient, but the vehicle {} gives no characteristic area S (its [hydrodynamics] is in the dimensional form); fit {} instead",
                        vehicle.name, h.0
                    ),
                });
            };
            let scale = 0.5 * vehicle.environment.rho * area;
            return Ok(Parameter { name: h.1.into(), target: Target::Hydro(i), scale, dimension: h.3, description: h.4 });
        }
        let reason = if key == "rho" || key == "S" {
            format!("{key} only scales the hydrodynamic coefficients (K = ½ρS·C); fit the coefficients themselves")
        } else {
            format!("allowed: {}", Parameter::names().join(", "))
        };
        Err(IdentifyError::UnknownParameter { name: name.to_string(), reason })
    }

    /// The mass M in m_w·r_w3 = z_cg·M (rows with z_cg, Table 4.1).
    pub fn zcg_mass() -> Parameter {
        Parameter {
            name: "zcg_mass".into(),
            target: Target::ZcgMass,
            scale: 1.0,
            dimension: Dimension::MASS,
            description: "mass M in m_w·r_w3 = z_cg·M of rows that give z_cg",
        }
    }

    /// The SI unit of the parameter's value.
    pub fn unit(&self) -> &'static str {
        self.dimension.si_unit()
    }

    /// The value in `model` (or `zcg_mass` for [`Target::ZcgMass`]).
    pub fn get(&self, model: &Model, zcg_mass: Option<f64>) -> Option<f64> {
        let v = match self.target {
            Target::Mass(i) => model.m[i] - model.movable,
            Target::Movable => model.movable,
            Target::MovableOffset(i) => model.rp_fixed[i],
            Target::MwRw(i) => model.mw_rw[i],
            Target::Inertia(i) => model.j[i],
            Target::Gravity => model.g,
            Target::Hydro(i) => *hydro_mut(&mut model.hydro.clone(), i),
            Target::ZcgMass => return zcg_mass,
        };
        Some(v / self.scale)
    }

    /// Put `value` into the model (or into `zcg_mass`).
    pub fn apply(&self, model: &mut Model, zcg_mass: &mut Option<f64>, value: f64) {
        let v = value * self.scale;
        match self.target {
            Target::Mass(i) => model.m[i] = v + model.movable,
            Target::Movable => {
                // M = diag(m_i + m̄): the m_i stay, the diagonal moves with m̄.
                let d = v - model.movable;
                for m in &mut model.m {
                    *m += d;
                }
                model.movable = v;
            }
            Target::MovableOffset(i) => model.rp_fixed[i] = v,
            Target::MwRw(i) => model.mw_rw[i] = v,
            Target::Inertia(i) => model.j[i] = v,
            Target::Gravity => model.g = v,
            Target::Hydro(i) => *hydro_mut(&mut model.hydro, i) = v,
            Target::ZcgMass => *zcg_mass = Some(v),
        }
    }

    /// The vehicle-file field that holds this parameter and the value to write there (SI
    /// units of that field), for a vehicle whose `[hydrodynamics]` has area `area` (the
    /// dimensionless form) or none (the dimensional form). `None` for `zcg_mass`.
    pub fn file_field(&self, value: f64, vehicle: &Vehicle) -> Option<(String, f64)> {
        match self.target {
            Target::ZcgMass => None,
            Target::Hydro(i) => {
                let k = value * self.scale;
                match hydro_area(vehicle) {
                    Some(area) => Some((format!("hydrodynamics.{}", HYDRO[i].1), k / (0.5 * vehicle.environment.rho * area))),
                    None => Some((format!("hydrodynamics.{}", HYDRO[i].0), k)),
                }
            }
            Target::Gravity => Some(("environment.g".into(), value)),
            _ => Some((format!("mass.{}", self.name), value)),
        }
    }
}

/// S of a vehicle whose file is in the dimensionless form.
fn hydro_area(vehicle: &Vehicle) -> Option<f64> {
    vehicle.fields.iter().find(|f| f.path == "hydrodynamics.S").map(|f| f.si_value)
}

// ---------------------------------------------------------------------------------------
// Problem, options, result, errors.

/// What to fit: a base model, the parameters to vary, the observations.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// The model every other parameter comes from.
    pub model: Model,
    pub parameters: Vec<Parameter>,
    pub observations: Vec<Observation>,
    /// M in m_w·r_w3 = z_cg·M for rows that give z_cg (kg); required when any row does
    /// (it is the starting value when `zcg_mass` is fitted).
    pub zcg_mass: Option<f64>,
}

/// Settings of [`fit`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Settings of every equilibrium solve.
    pub newton: NewtonOptions,
    /// Most Levenberg–Marquardt steps (accepted or rejected).
    pub max_iterations: usize,
    /// Converged when every column of J is nearly orthogonal to the residual vector:
    /// max_j |J_jᵀr| / (‖J_j‖‖r‖) ≤ this (MINPACK's `gtol`).
    pub gradient_tolerance: f64,
    /// Converged when a step changes no parameter by more than this relative to the
    /// parameters' size, measured in the scaled variables ‖D δ‖ ≤ tol·(‖D p‖ + tol),
    /// D = √diag(JᵀJ) (MINPACK's `xtol`).
    pub step_tolerance: f64,
    /// Converged when an accepted step reduces χ² by less than this fraction and predicts no
    /// more (MINPACK's `ftol`).
    pub chi_square_tolerance: f64,
    /// Relative step h of the central differences ∂f/∂p ≈ (f(p+h) − f(p−h))/2h at fixed
    /// x; a parameter that is 0 is stepped by this value in SI units.
    pub parameter_step: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            newton: NewtonOptions::default(),
            max_iterations: 200,
            gradient_tolerance: 1e-10,
            step_tolerance: 1e-10,
            chi_square_tolerance: 1e-12,
            parameter_step: 1e-6,
        }
    }
}

/// Why the iteration stopped (successfully).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Convergence {
    /// The residuals are orthogonal to every column of the Jacobian (gradient test).
    Gradient,
    /// The last step was below the step tolerance.
    Step,
    /// χ² stopped decreasing (relative reduction below the tolerance).
    ChiSquare,
    /// χ² ≤ 10⁻²⁰·m (rms residual below 10⁻¹⁰ σ): the predictions equal the observations
    /// to the equilibrium solver's precision.
    ExactFit,
}

impl fmt::Display for Convergence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Convergence::Gradient => "gradient: residuals orthogonal to every Jacobian column",
            Convergence::Step => "step: the last step was below the step tolerance",
            Convergence::ChiSquare => "chi-square: relative reduction below the tolerance",
            Convergence::ExactFit => "exact fit: rms residual below 1e-10 standard deviations",
        })
    }
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedParameter {
    pub name: String,
    /// SI unit of `initial`, `value` and the standard errors.
    pub unit: &'static str,
    pub description: &'static str,
    pub initial: f64,
    pub value: f64,
    /// √(s² C_ii): scaled by the reduced chi-square (the spread of the residuals).
    pub standard_error: f64,
    /// √C_ii: the σ of the data taken as the true standard deviations.
    pub standard_error_unscaled: f64,
}

/// One residual of the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Residual {
    /// Index into [`Problem::observations`] and its label.
    pub observation: usize,
    pub label: String,
    pub output: Output,
    /// SI (angles in rad).
    pub observed: f64,
    pub predicted: f64,
    pub sigma: f64,
    /// (predicted − observed)/σ, angles wrapped to (−π, π].
    pub normalised: f64,
}

/// The result of [`fit`].
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    pub parameters: Vec<FittedParameter>,
    /// (JᵀJ)⁻¹ in the parameters' SI units, unscaled.
    pub covariance: Vec<Vec<f64>>,
    /// C_ij/√(C_ii C_jj).
    pub correlation: Vec<Vec<f64>>,
    /// Condition number of the correlation-scaled JᵀJ (large: nearly unidentifiable).
    pub condition: f64,
    pub residuals: Vec<Residual>,
    pub chi_square: f64,
    pub initial_chi_square: f64,
    /// m − n (number of residuals minus parameters).
    pub degrees_of_freedom: usize,
    /// s² = χ²/(m − n) (NaN when m = n).
    pub reduced_chi_square: f64,
    /// Levenberg–Marquardt steps tried (accepted and rejected).
    pub iterations: usize,
    pub accepted_steps: usize,
    /// Equilibrium solves done (one per row per evaluation).
    pub equilibrium_solves: usize,
    pub convergence: Convergence,
    /// The base model with the fitted values.
    pub model: Model,
    pub zcg_mass: Option<f64>,
    /// Each observation's solved unknowns at the fit: (θ, φ, ω3, V, α, β) or (θ, V, α).
    pub states: Vec<Vec<f64>>,
}

/// Why a fit failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IdentifyError {
    #[error("unknown parameter `{name}`: {reason}")]
    UnknownParameter { name: String, reason: String },
    #[error("parameter `{0}` is given twice (or under two names)")]
    DuplicateParameter(String),
    #[error("nothing to fit: give at least one parameter")]
    NoParameters,
    #[error("no observations to fit")]
    NoObservations,
    #[error("{row}: {message}")]
    InvalidObservation { row: String, message: String },
    #[error("{residuals} residuals cannot determine {parameters} parameters")]
    TooFewResiduals { residuals: usize, parameters: usize },
    #[error("{0}")]
    Conflict(String),
    #[error("{row}: the steady {kind} cannot be solved at {at}: {source}")]
    RowFailed { row: String, kind: &'static str, at: String, source: EquilibriumError },
    #[error("parameter `{0}` does not change any fitted output at the starting values (its Jacobian column is zero): these data cannot determine it")]
    Insensitive(String),
    #[error("the parameters are not identifiable from these data: the combination {combination} is undetermined (condition number of the scaled JᵀJ {condition:.3e})")]
    NotIdentifiable { combination: String, condition: f64 },
    #[error("Levenberg–Marquardt did not converge: {reason} after {iterations} steps, chi-square {chi_square:.6e} at {at}")]
    NotConverged { reason: String, iterations: usize, chi_square: f64, at: String },
}

// ---------------------------------------------------------------------------------------
// Predictions.

/// Outputs of a spiral state (θ, φ, ω3, V, α, β), in [`Output::ALL`] order (the glide angle
/// slot is 0).
fn spiral_outputs<T: Scalar>(x: &[T; 6]) -> [T; 11] {
    let (k, v, _) = spiral::ansatz(x);
    let vz = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    let vz_d = k[0] * v[0] + k[2] * v[2]; // Table 5.2's variant without v2 (PARAMETERS.md)
    let (speed, w3) = (x[3], x[2]);
    let w = (w3 * w3).sqrt();
    let r = (speed * speed - vz * vz).sqrt() / w; // (5.6)
    let r_d = (speed * speed - vz_d * vz_d).sqrt() / w;
    let z = T::from(0.0);
    [x[0], x[1], x[2], x[3], x[4], x[5], vz, r, vz_d, r_d, z]
}

/// Outputs of a glide state (θ, V, α), in [`Output::ALL`] order (spiral-only slots 0).
fn glide_outputs<T: Scalar>(x: &[T; 3]) -> [T; 11] {
    let z = T::from(0.0);
    [x[0], z, z, x[1], x[2], z, z, z, z, z, x[0] - x[2]] // θ_g = θ − α (§4.1)
}

fn out_index(o: Output) -> usize {
    Output::ALL.iter().position(|p| *p == o).expect("listed")
}

/// Parameter values formatted for messages: "mw_rw3 = 0.0063 kg*m, KD0 = 2.7 kg/m".
fn describe(params: &[Parameter], p: &[f64]) -> String {
    params
        .iter()
        .zip(p)
        .map(|(q, v)| format!("{} = {} {}", q.name, crate::units::format_number(*v), q.unit()).trim_end().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Predictions of every measurement and their derivatives at one parameter vector.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Predicted outputs, one per measurement in observation order (SI).
    pub predictions: Vec<f64>,
    /// Normalised residuals (predicted − observed)/σ.
    pub residuals: Vec<f64>,
    /// d(prediction)/d(parameter), one row per measurement (SI per parameter unit).
    pub jacobian: DMatrix<f64>,
    /// The solved unknowns of every observation.
    pub states: Vec<Vec<f64>>,
}

impl Problem {
    /// The model and zcg mass of row `obs` at parameters `p`.
    fn row_model(&self, p: &[f64], obs: &Observation) -> Model {
        let mut m = self.model.clone();
        let mut zm = self.zcg_mass;
        for (q, v) in self.parameters.iter().zip(p) {
            q.apply(&mut m, &mut zm, *v);
        }
        if let (Some(z), Some(mass)) = (obs.z_cg, zm) {
            m.mw_rw[2] = z * mass; // m_w r_w3 = z_cg · M
        }
        m
    }

    /// The parameters' values in the base model.
    pub fn initial_values(&self) -> Vec<f64> {
        self.parameters
            .iter()
            .map(|q| q.get(&self.model, self.zcg_mass).unwrap_or(f64::NAN))
            .collect()
    }

    /// Number of residuals (measurements).
    pub fn residual_count(&self) -> usize {
        self.observations.iter().map(|o| o.measurements.len()).sum()
    }

    /// Check names, outputs and σ before fitting.
    pub fn validate(&self) -> Result<(), IdentifyError> {
        if self.parameters.is_empty() {
            return Err(IdentifyError::NoParameters);
        }
        if self.observations.is_empty() {
            return Err(IdentifyError::NoObservations);
        }
        for (i, a) in self.parameters.iter().enumerate() {
            for b in &self.parameters[..i] {
                if a.target == b.target {
                    let name = if a.name == b.name { a.name.clone() } else { format!("{} (= {})", a.name, b.name) };
                    return Err(IdentifyError::DuplicateParameter(name));
                }
            }
        }
        let has_zcg = self.observations.iter().any(|o| o.z_cg.is_some());
        let fits_zcg_mass = self.parameters.iter().any(|q| q.target == Target::ZcgMass);
        if has_zcg {
            if self.parameters.iter().any(|q| q.target == Target::MwRw(2)) {
                return Err(IdentifyError::Conflict(
                    "mw_rw3 is set row by row from z_cg (m_w·r_w3 = z_cg·M) and cannot also be fitted; fit zcg_mass (the mass M) instead".into(),
                ));
            }
            match self.zcg_mass {
                Some(m) if m.is_finite() && m > 0.0 => {}
                Some(m) => return Err(IdentifyError::Conflict(format!("the mass M of m_w·r_w3 = z_cg·M must be positive (got {m} kg)"))),
                None => {
                    return Err(IdentifyError::Conflict(
                        "rows give z_cg, which needs the mass M of m_w·r_w3 = z_cg·M (e.g. 4.2 kg)".into(),
                    ))
                }
            }
        } else if fits_zcg_mass {
            return Err(IdentifyError::Conflict(
                "zcg_mass can only be fitted to rows that give z_cg (m_w·r_w3 = z_cg·M)".into(),
            ));
        }
        for o in &self.observations {
            let bad = |message: String| IdentifyError::InvalidObservation { row: o.label.clone(), message };
            let u = o.controls;
            if !(u.m0.is_finite() && u.r_p1.is_finite() && u.tail.is_finite()) {
                return Err(bad(format!("controls must be finite: {u:?}")));
            }
            if o.kind == MotionKind::Glide && u.tail != 0.0 {
                return Err(bad("a glide has tail angle 0".into()));
            }
            if let Some(z) = o.z_cg {
                if !z.is_finite() {
                    return Err(bad(format!("z_cg must be finite (got {z})")));
                }
            }
            if o.measurements.is_empty() {
                return Err(bad("no measured outputs".into()));
            }
            for (j, m) in o.measurements.iter().enumerate() {
                if !m.output.applies_to(o.kind) {
                    return Err(bad(format!("a steady {} has no output {}", o.kind.as_str(), m.output)));
                }
                if o.measurements[..j].iter().any(|n| n.output == m.output) {
                    return Err(bad(format!("output {} is given twice", m.output)));
                }
                if !m.value.is_finite() {
                    return Err(bad(format!("{} = {} is not finite", m.output, m.value)));
                }
                if !(m.sigma > 0.0 && m.sigma.is_finite()) {
                    return Err(bad(format!("{}: the standard deviation must be positive and finite (got {})", m.output, m.sigma)));
                }
            }
        }
        let (m, n) = (self.residual_count(), self.parameters.len());
        if m < n {
            return Err(IdentifyError::TooFewResiduals { residuals: m, parameters: n });
        }
        Ok(())
    }

    /// Solve every row at parameters `p` (warm-started from `warm`, one state per row, when
    /// given) and return predictions, normalised residuals and the Jacobian.
    pub fn evaluate(&self, p: &[f64], warm: Option<&[Vec<f64>]>, opts: &FitOptions) -> Result<Evaluation, IdentifyError> {
        let m = self.residual_count();
        let n = self.parameters.len();
        let mut predictions = Vec::with_capacity(m);
        let mut residuals = Vec::with_capacity(m);
        let mut jac = DMatrix::zeros(m, n);
        let mut states = Vec::with_capacity(self.observations.len());
        let mut r = 0;
        for (i, obs) in self.observations.iter().enumerate() {
            let model = self.row_model(p, obs);
            let guess = warm.and_then(|w| w.get(i));
            let fail = |source: EquilibriumError| IdentifyError::RowFailed {
                row: obs.label.clone(),
                kind: obs.kind.as_str(),
                at: describe(&self.parameters, p),
                source,
            };
            // dy/dp for every output of this row (11 × n), from the implicit-function theorem.
            let (y, dy) = match obs.kind {
                MotionKind::Spiral => {
                    let x = solve_spiral(&model, obs.controls, guess, &opts.newton).map_err(fail)?;
                    let (_, jx) = newton::residual_and_jacobian(&SpiralEquations { model: &model, controls: obs.controls }, &x);
                    let res = |m: &Model| SpiralEquations { model: m, controls: obs.controls }.residual::<f64>(&x);
                    let dxdp = self.implicit_dxdp(p, obs, &jx, res, opts);
                    let (y, dydx) = jacobian(
                        |xd: SVector<DualSVec64<6>, 6>| {
                            let a: [DualSVec64<6>; 6] = xd.into();
                            SVector::from(spiral_outputs(&a))
                        },
                        &SVector::from(x),
                    );
                    states.push(x.to_vec());
                    (y, dxdp.map(|d| mul_dense(&dydx, &d)))
                }
                MotionKind::Glide => {
                    let x = solve_glide(&model, obs.controls, guess, &opts.newton).map_err(fail)?;
                    let (m0, r_p1) = (obs.controls.m0, obs.controls.r_p1);
                    let (_, jx) = newton::residual_and_jacobian(&GlideEquations { model: &model, m0, r_p1 }, &x);
                    let res = |m: &Model| GlideEquations { model: m, m0, r_p1 }.residual::<f64>(&x);
                    let dxdp = self.implicit_dxdp(p, obs, &jx, res, opts);
                    let (y, dydx) = jacobian(
                        |xd: SVector<DualSVec64<3>, 3>| {
                            let a: [DualSVec64<3>; 3] = xd.into();
                            SVector::from(glide_outputs(&a))
                        },
                        &SVector::from(x),
                    );
                    states.push(x.to_vec());
                    (y, dxdp.map(|d| mul_dense(&dydx, &d)))
                }
            };
            let dy = dy.ok_or_else(|| {
                fail(EquilibriumError::InvalidRequest(
                    "the Jacobian of the steady-motion equations is singular at the solution (no implicit derivative)".into(),
                ))
            })?;
            for meas in &obs.measurements {
                let k = out_index(meas.output);
                let pred = y[k];
                let mut diff = pred - meas.value;
                if meas.output.is_angle() {
                    diff = wrap_angle(diff);
                }
                predictions.push(pred);
                residuals.push(diff / meas.sigma);
                for j in 0..n {
                    jac[(r, j)] = dy[(k, j)];
                }
                r += 1;
            }
        }
        Ok(Evaluation { predictions, residuals, jacobian: jac, states })
    }

    /// dx*/dp = −(∂f/∂x)⁻¹ ∂f/∂p at a solved row: `jx` = ∂f/∂x (exact, AD), ∂f/∂p by
    /// central differences of `residual` (the row's residual at the solved x, as a function
    /// of the row model). `None` if ∂f/∂x is singular.
    fn implicit_dxdp<const N: usize>(
        &self,
        p: &[f64],
        obs: &Observation,
        jx: &SMatrix<f64, N, N>,
        residual: impl Fn(&Model) -> [f64; N],
        opts: &FitOptions,
    ) -> Option<DMatrix<f64>> {
        let n = p.len();
        let mut out = DMatrix::zeros(N, n);
        let mut pp = p.to_vec();
        for j in 0..n {
            let h = if p[j] != 0.0 { opts.parameter_step * p[j].abs() } else { opts.parameter_step };
            pp[j] = p[j] + h;
            let fp = residual(&self.row_model(&pp, obs));
            pp[j] = p[j] - h;
            let fm = residual(&self.row_model(&pp, obs));
            pp[j] = p[j];
            let dfdp: SVector<f64, N> = SVector::from_fn(|i, _| (fp[i] - fm[i]) / (2.0 * h));
            let dx = newton::lu_solve(jx, &(-dfdp))?;
            for i in 0..N {
                out[(i, j)] = dx[i];
            }
        }
        Some(out)
    }
}

/// (11 × N) · (N × n) into a dense matrix.
fn mul_dense<const N: usize>(dydx: &SMatrix<f64, 11, N>, dxdp: &DMatrix<f64>) -> DMatrix<f64> {
    let n = dxdp.ncols();
    DMatrix::from_fn(11, n, |r, c| (0..N).map(|k| dydx[(r, k)] * dxdp[(k, c)]).sum())
}

/// A spiral for `controls`: from the warm start if given, else (or if that fails) by
/// [`spiral::solve`]'s strategies (the dissertation's guess, the warm start as user guess,
/// continuation from the straight glide).
fn solve_spiral(model: &Model, controls: Controls, warm: Option<&Vec<f64>>, opts: &NewtonOptions) -> Result<[f64; 6], EquilibriumError> {
    let guess: Option<[f64; 6]> = warm.and_then(|w| w.as_slice().try_into().ok());
    if let Some(g) = guess {
        if let Ok(s) = spiral::solve_from(model, controls, g, opts, Start::UserGuess) {
            return Ok(s.state());
        }
    }
    spiral::solve(model, controls, guess, opts).map(|s| s.state())
}

/// A glide for (m0, r_p1): from the warm start if given (Newton on (4.7)–(4.9), the root
/// checked as physical), else by [`glide::solve`]'s guesses.
fn solve_glide(model: &Model, controls: Controls, warm: Option<&Vec<f64>>, opts: &NewtonOptions) -> Result<[f64; 3], EquilibriumError> {
    let guess: Option<[f64; 3]> = warm.and_then(|w| w.as_slice().try_into().ok());
    // from the warm start when it gives a physical glide, else from the default start
    let warm_solved = guess.and_then(|g| glide::solve_from(model, controls.m0, controls.r_p1, g, opts).ok());
    warm_solved.map_or_else(|| glide::solve(model, controls.m0, controls.r_p1, opts), Ok).map(|g| [g.theta, g.speed, g.alpha])
}

// ---------------------------------------------------------------------------------------
// Levenberg–Marquardt.

fn chi2(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// Fit the problem's parameters by Levenberg–Marquardt, starting from `initial` (default:
/// the parameters' values in [`Problem::model`]).
///
/// The step solves (JᵀJ + μD)δ = −Jᵀr with D = diag(JᵀJ), kept non-decreasing (Marquardt's
/// scaling, as in MINPACK `lmder`, so that parameters of any unit are treated alike); μ is
/// updated by the gain ratio ρ of actual to predicted reduction (Nielsen's rule: μ ←
/// μ·max(1/3, 1 − (2ρ − 1)³) after an accepted step, μ ← μν, ν ← 2ν after a rejected one).
/// A trial step at which some row's equilibrium cannot be solved is rejected like a step
/// that increases χ²; at the starting values it is an error naming the row.
pub fn fit(problem: &Problem, initial: Option<&[f64]>, opts: &FitOptions) -> Result<Fit, IdentifyError> {
    problem.validate()?;
    let n = problem.parameters.len();
    let p0: Vec<f64> = match initial {
        Some(v) if v.len() == n => v.to_vec(),
        Some(v) => {
            return Err(IdentifyError::Conflict(format!("{} starting values for {n} parameters", v.len())));
        }
        None => problem.initial_values(),
    };
    if let Some((q, v)) = problem.parameters.iter().zip(&p0).find(|(_, v)| !v.is_finite()) {
        return Err(IdentifyError::Conflict(format!("parameter {} has no finite starting value (got {v})", q.name)));
    }
    let mut p = p0.clone();
    let mut eval = problem.evaluate(&p, None, opts)?;
    let mut solves = problem.observations.len();
    let m = eval.residuals.len();
    let weighted = |e: &Evaluation| -> DMatrix<f64> {
        // J of the normalised residuals: rows divided by σ.
        let mut j = e.jacobian.clone();
        let mut r = 0;
        for o in &problem.observations {
            for meas in &o.measurements {
                for c in 0..n {
                    j[(r, c)] /= meas.sigma;
                }
                r += 1;
            }
        }
        j
    };
    let mut jac = weighted(&eval);
    for c in 0..n {
        if jac.column(c).iter().all(|v| *v == 0.0) {
            return Err(IdentifyError::Insensitive(problem.parameters[c].name.clone()));
        }
    }
    let initial_chi_square = chi2(&eval.residuals);
    let mut f = initial_chi_square;
    let mut d = DVector::<f64>::zeros(n);
    let mut mu = 1e-3; // relative to D = diag(JᵀJ): dimensionless
    let mut nu = 2.0;
    let mut iterations = 0;
    let mut accepted = 0;
    let convergence;
    'outer: loop {
        let r = DVector::from_vec(eval.residuals.clone());
        let a = jac.transpose() * &jac;
        let g = jac.transpose() * &r;
        for c in 0..n {
            d[c] = d[c].max(a[(c, c)]);
        }
        // rms residual below 1e-10 σ: the equilibria's own solve tolerance is the floor
        if f <= 1e-20 * m as f64 {
            convergence = Convergence::ExactFit;
            break;
        }
        // gradient test (cosine of the angle between r and each column of J)
        let rn = r.norm();
        let gmax = (0..n).map(|c| g[c].abs() / (a[(c, c)].sqrt() * rn).max(f64::MIN_POSITIVE)).fold(0.0, f64::max);
        if gmax <= opts.gradient_tolerance {
            convergence = Convergence::Gradient;
            break;
        }
        loop {
            if iterations >= opts.max_iterations {
                return Err(IdentifyError::NotConverged {
                    reason: format!("the iteration limit ({}) was reached", opts.max_iterations),
                    iterations,
                    chi_square: f,
                    at: describe(&problem.parameters, &p),
                });
            }
            iterations += 1;
            let mut lhs = a.clone();
            for c in 0..n {
                lhs[(c, c)] += mu * d[c];
            }
            let delta = match lhs.clone().cholesky() {
                Some(ch) => ch.solve(&(-&g)),
                None => match lhs.lu().solve(&(-&g)) {
                    Some(s) => s,
                    None => {
                        mu *= nu;
                        nu *= 2.0;
                        continue;
                    }
                },
            };
            let dsq: DVector<f64> = d.map(f64::sqrt);
            let step_scaled = delta.component_mul(&dsq).norm();
            let p_scaled = DVector::from_vec(p.clone()).component_mul(&dsq).norm();
            if step_scaled <= opts.step_tolerance * (p_scaled + opts.step_tolerance) {
                convergence = Convergence::Step;
                break 'outer;
            }
            let trial: Vec<f64> = p.iter().zip(delta.iter()).map(|(a, b)| a + b).collect();
            // predicted reduction of ½χ²: ½ δᵀ(μDδ − g)
            let predicted = 0.5 * delta.dot(&(delta.component_mul(&d) * mu - &g));
            solves += problem.observations.len();
            let trial_eval = match problem.evaluate(&trial, Some(&eval.states), opts) {
                Ok(e) => Some(e),
                Err(IdentifyError::RowFailed { .. }) => None,
                Err(e) => return Err(e),
            };
            let gain = trial_eval.as_ref().map(|e| {
                let fnew = chi2(&e.residuals);
                (fnew, if predicted > 0.0 { 0.5 * (f - fnew) / predicted } else { -1.0 })
            });
            match gain {
                Some((fnew, rho)) if rho > 0.0 && fnew.is_finite() => {
                    let small = (f - fnew) <= opts.chi_square_tolerance * f && 2.0 * predicted <= opts.chi_square_tolerance * f;
                    p = trial;
                    eval = trial_eval.expect("some");
                    jac = weighted(&eval);
                    f = fnew;
                    accepted += 1;
                    mu *= (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
                    nu = 2.0;
                    if small {
                        convergence = Convergence::ChiSquare;
                        break 'outer;
                    }
                    continue 'outer;
                }
                Some((fnew, _)) if fnew.is_finite()
                    && (fnew - f).abs() <= opts.chi_square_tolerance * f
                    && 2.0 * predicted <= opts.chi_square_tolerance * f =>
                {
                    // MINPACK's ftol test on a rejected step: neither the actual nor the
                    // predicted change of χ² is significant.
                    convergence = Convergence::ChiSquare;
                    break 'outer;
                }
                _ => {
                    mu *= nu;
                    nu *= 2.0;
                    if !mu.is_finite() || mu > 1e300 {
                        return Err(IdentifyError::NotConverged {
                            reason: "no step reduces chi-square (damping overflowed)".into(),
                            iterations,
                            chi_square: f,
                            at: describe(&problem.parameters, &p),
                        });
                    }
                }
            }
        }
    }

    // Covariance (JᵀJ)⁻¹ through the correlation-scaled matrix, which shows identifiability.
    let a = jac.transpose() * &jac;
    let s: DVector<f64> = DVector::from_fn(n, |i, _| 1.0 / a[(i, i)].sqrt());
    let scaled = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * s[i] * s[j]);
    let eig = scaled.clone().symmetric_eigen();
    let (mut lo, mut hi, mut lo_i) = (f64::INFINITY, 0.0f64, 0);
    for (i, v) in eig.eigenvalues.iter().enumerate() {
        if *v < lo {
            lo = *v;
            lo_i = i;
        }
        hi = hi.max(*v);
    }
    let condition = if lo > 0.0 { hi / lo } else { f64::INFINITY };
    if !(condition < 1e12) {
        let v = eig.eigenvectors.column(lo_i);
        let combination = problem
            .parameters
            .iter()
            .enumerate()
            .filter(|(i, _)| v[*i].abs() > 0.05)
            .map(|(i, q)| format!("{:+.3}·{}", v[i], q.name))
            .collect::<Vec<_>>()
            .join(" ");
        return Err(IdentifyError::NotIdentifiable { combination: format!("{combination} (in units of each parameter's standard error)"), condition });
    }
    let inv_scaled = eig.eigenvectors.clone() * DMatrix::from_diagonal(&eig.eigenvalues.map(|l| 1.0 / l)) * eig.eigenvectors.transpose();
    let cov = DMatrix::from_fn(n, n, |i, j| inv_scaled[(i, j)] * s[i] * s[j]);
    let dof = m - n;
    let reduced = if dof > 0 { f / dof as f64 } else { f64::NAN };
    let parameters = problem
        .parameters
        .iter()
        .enumerate()
        .map(|(i, q)| FittedParameter {
            name: q.name.clone(),
            unit: q.unit(),
            description: q.description,
            initial: p0[i],
            value: p[i],
            standard_error: (cov[(i, i)] * reduced).sqrt(),
            standard_error_unscaled: cov[(i, i)].sqrt(),
        })
        .collect();
    let correlation = (0..n)
        .map(|i| (0..n).map(|j| cov[(i, j)] / (cov[(i, i)] * cov[(j, j)]).sqrt()).collect())
        .collect();
    let mut residuals = Vec::with_capacity(m);
    let mut r = 0;
    for (i, o) in problem.observations.iter().enumerate() {
        for meas in &o.measurements {
            residuals.push(Residual {
                observation: i,
                label: o.label.clone(),
                output: meas.output,
                observed: meas.value,
                predicted: eval.predictions[r],
                sigma: meas.sigma,
                normalised: eval.residuals[r],
            });
            r += 1;
        }
    }
    let mut model = problem.model.clone();
    let mut zcg_mass = problem.zcg_mass;
    for (q, v) in problem.parameters.iter().zip(&p) {
        q.apply(&mut model, &mut zcg_mass, *v);
    }
    Ok(Fit {
        parameters,
        covariance: (0..n).map(|i| (0..n).map(|j| cov[(i, j)]).collect()).collect(),
        correlation,
        condition,
        residuals,
        chi_square: f,
        initial_chi_square,
        degrees_of_freedom: dof,
        reduced_chi_square: reduced,
        iterations,
        accepted_steps: accepted,
        equilibrium_solves: solves,
        convergence,
        model,
        zcg_mass,
        states: eval.states,
    })
}
