//! Parameters: the named fields of the model a fit can vary (m_w·r_w3, hydrodynamic
//! coefficients in dimensional or dimensionless form, g, masses, inertias, zcg_mass).

use crate::dynamics::Model;
use crate::units::Dimension;
use crate::vehicle::{Hydrodynamics, Vehicle};

use super::*;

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

pub(super) fn hydro_mut(h: &mut Hydrodynamics, i: usize) -> &mut f64 {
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
pub(super) const BODY: [(&str, Target, Dimension, &str); 13] = [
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
pub(super) fn hydro_area(vehicle: &Vehicle) -> Option<f64> {
    vehicle.fields.iter().find(|f| f.path == "hydrodynamics.S").map(|f| f.si_value)
}
