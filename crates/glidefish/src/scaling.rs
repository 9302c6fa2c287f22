//! Scaling analysis (§4.3): scaled models of a glider, the horizontal travel and energy of
//! one dive (eqs 4.11–4.13), the cost performance index (4.14) and the glide ratio; and the
//! inversions of the steady-glide equations used to read the dissertation's printed glides
//! (Tables 4.1 and 4.2).
//!
//! # The scaling laws
//!
//! §4.3 says: "CFD simulation shows that the drag coefficient C_D and lift coefficient C_L
//! stay almost the same at different scales we considered (from 0.25:1 to 8:1), while the
//! pitch moment coefficient C_M scales linearly with the characteristic dimension l of the
//! glider. All related masses of the glider will scale [exponent illegible in the OCR],
//! including the movable mass m̄ and the negative net buoyancy m0. Taking the total length
//! of the glider as l, the scale 1:1 would imply l = 50 cm." The caption of Table 4.2 adds:
//! "r_p1 = 5 mm is used for the original scale model (1:1) while the value is scaled
//! linearly with dimension for other models."
//!
//! The scale `s` is the length ratio to the 1:1 model. A [`ScalingLaw`] fixes how masses
//! and the characteristic area follow it; everything else is derived by dimensions:
//!
//! | quantity | factor |
//! |---|---|
//! | lengths: r_p1, r_p2, r_p3 (and the moment coefficients C_M0, C_MP^α, C_MR^β, C_MY^β, C_MY^δ, in m) | s |
//! | masses: m1, m2, m3, m̄, m0, the m0 actuator range and rate | s^mass_exponent |
//! | m_w·r_w (mass × length) | s^(mass_exponent+1) |
//! | inertias J1–J3 (mass × length²) | s^(mass_exponent+2) |
//! | characteristic area S | s^area_exponent |
//! | C_D, C_L, C_S (dimensionless) | 1 |
//! | damping K_q (m·s/rad, a moment coefficient like C_M; does not enter steady motion) | s |
//! | g, ρ, the tail actuator, actuator time constants | 1 |
//!
//! Two laws are offered. [`ScalingLaw::table_4_2`] is the one Table 4.2's printed columns
//! show: its "mass" and m0 columns are exactly linear in the scale (1, 2, 4, 8, 16, 32 kg;
//! 7.5 … 240 g), and its force balance closes at every scale with the 1:1 area S = 0.012 m²
//! (see [`glide_from_force_balance`] and `docs/discrepancies.md`), so mass ∝ s and S fixed.
//! [`ScalingLaw::geometric`] is geometric similarity (mass ∝ s³, S ∝ s²).
//!
//! Under *either* law every term of the pitch balance (4.9) scales by the same power of s
//! (hydrodynamic moment ∝ m0·C_M, gravity moments ∝ m̄ r_p1 and m_w r_w3, the Munk term
//! ∝ (m3−m1)·m0/S), so the angle of attack, the pitch and the glide angle do not change
//! with scale and the speed grows as √s. Table 4.2's falling glide ratio (3.5 → 0.94) does
//! not follow from the laws the text states; `docs/discrepancies.md` has the numbers.

use crate::dynamics::{Controls, Model};
use crate::equilibrium::glide::{self, Glide};
use crate::equilibrium::{EquilibriumError, NewtonOptions};
use crate::vehicle::{FieldInfo, Vehicle};

/// Standard atmospheric pressure (Pa), for the equivalent water depth h0 of eq (4.12).
pub const ATMOSPHERIC_PRESSURE: f64 = 101_325.0;

/// The miniature glider's weight, Table 4.3 (kg): the mass m of eq (4.10),
/// z_cg = m_w r_w3 / m, used to turn Table 4.1's z_cg into m_w·r_w3.
pub const MINIATURE_GLIDER_MASS: f64 = 4.2;

/// Why a scaling computation failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScalingError {
    #[error("invalid scaling request: {0}")]
    InvalidRequest(String),
    #[error("glide angle {glide_angle_deg:.4}° is flatter than the vehicle's best lift-to-drag ratio allows (no α gives |L/D| = |cot γ| = {required_lift_to_drag:.4})")]
    GlideAngleUnreachable { glide_angle_deg: f64, required_lift_to_drag: f64 },
    #[error("scale {scale}: {source}")]
    Glide { scale: f64, source: EquilibriumError },
}

// ---------------------------------------------------------------------------------------
// Scaling laws and scaled vehicles

/// How masses and the characteristic area follow the length ratio s (lengths ∝ s by
/// definition of the scale). See the module documentation for the derived factors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScalingLaw {
    /// Masses (m1–m3, m̄, m0) ∝ s^mass_exponent.
    pub mass_exponent: f64,
    /// Characteristic area S ∝ s^area_exponent.
    pub area_exponent: f64,
}

impl ScalingLaw {
    /// The law Table 4.2's printed columns show: masses and m0 ∝ s (its "mass" column is
    /// 4 kg·s, its m0 column 30 g·s), S unchanged (its force balance closes with
    /// S = 0.012 m² at every scale); C_D, C_L unchanged, C_M and r_p1 ∝ s (§4.3 text).
    pub fn table_4_2() -> Self {
        ScalingLaw { mass_exponent: 1.0, area_exponent: 0.0 }
    }

    /// Geometric similarity: masses ∝ s³, areas ∝ s², lengths ∝ s.
    pub fn geometric() -> Self {
        ScalingLaw { mass_exponent: 3.0, area_exponent: 2.0 }
    }

    /// The factors applied at length ratio `s`.
    pub fn factors(&self, s: f64) -> ScaleFactors {
        let mass = s.powf(self.mass_exponent);
        let area = s.powf(self.area_exponent);
        ScaleFactors { length: s, mass, area, mass_length: mass * s, inertia: mass * s * s }
    }
}

/// The multiplicative factors of one scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaleFactors {
    /// Lengths, dimensional-form moment coefficients (m): s.
    pub length: f64,
    /// Masses: s^mass_exponent.
    pub mass: f64,
    /// Characteristic area: s^area_exponent.
    pub area: f64,
    /// m_w·r_w: mass × length.
    pub mass_length: f64,
    /// Inertias: mass × length².
    pub inertia: f64,
}

fn check_scale(s: f64) -> Result<(), ScalingError> {
    if !(s.is_finite() && s > 0.0) {
        return Err(ScalingError::InvalidRequest(format!("the scale must be a positive finite length ratio (got {s})")));
    }
    Ok(())
}

/// The factor for one field of the vehicle file (by its dotted path), or `None` for a field
/// the law leaves unchanged.
fn field_factor(path: &str, f: &ScaleFactors, dimensionless_hydro: bool) -> Option<f64> {
    let (table, key) = path.rsplit_once('.').unwrap_or(("", path));
    let k = match (table, key) {
        ("mass", "m1" | "m2" | "m3" | "movable") => f.mass,
        ("mass", "rp2" | "rp3") => f.length,
        ("mass", k) if k.starts_with("mw_rw") => f.mass_length,
        ("mass", k) if k.starts_with('J') => f.inertia,
        ("hydrodynamics", "S") => f.area,
        // dimensionless form: C_D, C_L, C_S unchanged; moment coefficients (m) and K_q ∝ l
        ("hydrodynamics", k) if dimensionless_hydro && (k.starts_with("CM") || k.starts_with("Kq")) => f.length,
        ("hydrodynamics", k) if dimensionless_hydro && k.starts_with('C') => return None,
        // dimensional form K = ½ρS·C: forces ∝ S, moments ∝ S·l
        ("hydrodynamics", k) if k.starts_with("KM") || k.starts_with("Kq") => f.area * f.length,
        ("hydrodynamics", k) if k.starts_with('K') => f.area,
        ("actuators.m0", "min" | "max" | "rate_limit") => f.mass,
        ("actuators.rp1", "min" | "max" | "rate_limit") => f.length,
        _ => return None,
    };
    (k != 1.0).then_some(k)
}

/// The vehicle scaled to length ratio `s` under `law` (s = 1 returns it unchanged).
///
/// The display fields (`Vehicle::fields`) are rescaled too, with a note saying by how much.
pub fn scale_vehicle(v: &Vehicle, s: f64, law: &ScalingLaw) -> Result<Vehicle, ScalingError> {
    check_scale(s)?;
    if s == 1.0 {
        return Ok(v.clone());
    }
    let f = law.factors(s);
    let mut out = v.clone();
    out.name = format!("{} scaled {}:1", v.name, s);
    out.description = format!(
        "{} — scaled to {}:1 (§4.3; masses ×{:.6}, lengths ×{}, S ×{:.6})",
        v.description, s, f.mass, s, f.area
    );
    let m = &mut out.mass;
    for x in &mut m.m {
        *x *= f.mass;
    }
    m.movable *= f.mass;
    for x in &mut m.rp_fixed {
        *x *= f.length;
    }
    for x in &mut m.mw_rw {
        *x *= f.mass_length;
    }
    for x in &mut m.inertia {
        *x *= f.inertia;
    }
    // Dimensional coefficients K = ½ρS·C: force coefficients follow S, moment coefficients
    // S·C_M with C_M ∝ l (§4.3), damping like the moment coefficients.
    let h = &mut out.hydro;
    for k in [&mut h.k_d0, &mut h.k_d_alpha, &mut h.k_d_delta, &mut h.k_s_beta, &mut h.k_s_delta, &mut h.k_l0, &mut h.k_l_alpha] {
        *k *= f.area;
    }
    for k in [&mut h.k_mr_beta, &mut h.k_m0, &mut h.k_mp_alpha, &mut h.k_my_beta, &mut h.k_my_delta] {
        *k *= f.area * f.length;
    }
    for k in &mut h.k_q {
        *k *= f.area * f.length;
    }
    let a = &mut out.actuators;
    a.m0.min *= f.mass;
    a.m0.max *= f.mass;
    a.m0.rate_limit *= f.mass;
    a.r_p1.min *= f.length;
    a.r_p1.max *= f.length;
    a.r_p1.rate_limit *= f.length;
    let dimensionless = v.fields.iter().any(|fi| fi.path == "hydrodynamics.S");
    out.fields = v
        .fields
        .iter()
        .map(|fi| match field_factor(&fi.path, &f, dimensionless) {
            None => fi.clone(),
            Some(k) => FieldInfo {
                written: format!("{} {}", fi.si_value * k, fi.si_unit).trim_end().to_string(),
                si_value: fi.si_value * k,
                note: format!("{} [scaled ×{k:.6} for {s}:1, §4.3]", fi.note),
                ..fi.clone()
            },
        })
        .collect();
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// Performance of a glide: eqs (4.11)–(4.14)

/// Glide ratio V_h / V_v (Table 4.2's last column).
pub fn glide_ratio(horizontal_speed: f64, vertical_speed: f64) -> f64 {
    horizontal_speed / vertical_speed
}

/// Cost performance index V_h / (V_v·m0) (1/kg), eq (4.14): proportional to the horizontal
/// travel per unit energy at a fixed depth.
pub fn cost_index(horizontal_speed: f64, vertical_speed: f64, m0: f64) -> f64 {
    horizontal_speed / (vertical_speed * m0)
}

/// The index as Table 4.2's column was evidently computed: V / (V_v·m0) = 1/(m0·|sin γ|),
/// with the speed along the path in place of the horizontal speed of eq (4.14). Only this
/// variant agrees with the table's own V_h, V_v and m0 to their printed rounding
/// (`docs/discrepancies.md`).
pub fn cost_index_as_printed(speed: f64, vertical_speed: f64, m0: f64) -> f64 {
    speed / (vertical_speed * m0)
}

/// Equivalent water depth of the atmosphere h0 = p_atm/(ρ g) (m), eq (4.12).
pub fn atmosphere_depth(rho: f64, g: f64) -> f64 {
    ATMOSPHERIC_PRESSURE / (rho * g)
}

/// One dive (descent and ascent) to depth h, eqs (4.11)–(4.13).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dive {
    /// Horizontal travel D_d = 2h·V_h/V_v (m), eq (4.11).
    pub horizontal_travel: f64,
    /// Travel time t_d = 2h/V_v (s).
    pub duration: f64,
    /// Pumping energy E_d = 2 m0 g (2h0 + h) (J), eq (4.12) with m0 = ½ρS_p l_p.
    pub energy: f64,
    /// D_d/E_d = V_h/(V_v m0) · h/(g(2h0 + h)) (m/J), eq (4.13).
    pub travel_per_energy: f64,
}

/// The dive of a glide with speeds V_h, V_v (m/s) and excess mass m0 (kg) to depth h (m),
/// in water of density ρ under gravity g, with the atmosphere's equivalent depth
/// h0 = [`atmosphere_depth`].
pub fn dive(horizontal_speed: f64, vertical_speed: f64, m0: f64, depth: f64, rho: f64, g: f64) -> Dive {
    let h0 = atmosphere_depth(rho, g);
    let m0 = m0.abs();
    let vv = vertical_speed.abs();
    let horizontal_travel = 2.0 * depth * horizontal_speed.abs() / vv; // (4.11)
    let energy = 2.0 * m0 * g * (2.0 * h0 + depth); // (4.12), simplified as in §4.3
    Dive {
        horizontal_travel,
        duration: 2.0 * depth / vv,
        energy,
        travel_per_energy: cost_index(horizontal_speed.abs(), vv, m0) * depth / (g * (2.0 * h0 + depth)), // (4.13)
    }
}

/// The §4.3 performance figures of one glide.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Performance {
    /// Horizontal and vertical (positive descending) speed (m/s).
    pub horizontal_speed: f64,
    pub vertical_speed: f64,
    /// V_h/V_v.
    pub glide_ratio: f64,
    /// V_h/(V_v m0) (1/kg), eq (4.14), with |m0|.
    pub cost_index: f64,
    /// V/(V_v m0) (1/kg), Table 4.2's variant.
    pub cost_index_as_printed: f64,
}

/// The performance of a solved glide.
pub fn performance(g: &Glide) -> Performance {
    let (vh, vv) = (g.horizontal_speed, g.vertical_speed.abs());
    Performance {
        horizontal_speed: vh,
        vertical_speed: g.vertical_speed,
        glide_ratio: glide_ratio(vh, vv),
        cost_index: cost_index(vh, vv, g.m0.abs()),
        cost_index_as_printed: cost_index_as_printed(g.speed, vv, g.m0.abs()),
    }
}

// ---------------------------------------------------------------------------------------
// The scaling study of Table 4.2

/// The 1:1 design a scaling study starts from: the operating point and the reported mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Design {
    /// Excess mass m0 at 1:1 (kg).
    pub m0: f64,
    /// Movable-mass position r_p1 at 1:1 (m).
    pub r_p1: f64,
    /// Total mass at 1:1 (kg), only reported (Table 4.2's "mass" column).
    pub total_mass: f64,
}

impl Design {
    /// Table 4.2's 1:1 row: m0 = 30 g, r_p1 = 5 mm (caption), mass 4 kg.
    pub fn table_4_2() -> Self {
        Design { m0: 0.030, r_p1: 0.005, total_mass: 4.0 }
    }
}

/// The steady glide of one scaled model.
#[derive(Debug, Clone, PartialEq)]
pub struct ScaledGlide {
    /// Length ratio to the 1:1 model.
    pub scale: f64,
    /// Total mass (kg), m0 (kg) and r_p1 (m) at this scale.
    pub total_mass: f64,
    pub m0: f64,
    pub r_p1: f64,
    /// The scaled vehicle.
    pub vehicle: Vehicle,
    /// Its steady glide, eqs (4.7)–(4.9).
    pub glide: Glide,
    pub performance: Performance,
}

/// Scale `base` to `s` under `law`, move the operating point of `design` with it, and solve
/// the steady glide (eqs 4.7–4.9).
pub fn scaled_glide(base: &Vehicle, law: &ScalingLaw, design: &Design, s: f64, opts: &NewtonOptions) -> Result<ScaledGlide, ScalingError> {
    check_scale(s)?;
    let f = law.factors(s);
    let vehicle = scale_vehicle(base, s, law)?;
    let model = Model::new(&vehicle);
    let (m0, r_p1) = (design.m0 * f.mass, design.r_p1 * f.length);
    let g = glide::solve(&model, Controls::new(m0, r_p1, 0.0), None, opts).map_err(|source| ScalingError::Glide { scale: s, source })?;
    let performance = performance(&g);
    Ok(ScaledGlide { scale: s, total_mass: design.total_mass * f.mass, m0, r_p1, vehicle, glide: g, performance })
}

// ---------------------------------------------------------------------------------------
// Reading printed glides: the steady-glide equations inverted

/// Drag and lift coefficients of a steady glide, eqs (4.7)–(4.8) solved for them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceCoefficients {
    /// C_D = −2 m0 g sin γ / (ρ V² S).
    pub drag: f64,
    /// C_L = 2 m0 g cos γ / (ρ V² S).
    pub lift: f64,
}

/// The coefficients a steady glide of speed V and glide angle γ = θ − α (rad, positive up)
/// at excess mass m0 implies: in the velocity frame (4.7)–(4.8) read D = −m0 g sin γ and
/// L = m0 g cos γ, with D = ½ρV²S·C_D, L = ½ρV²S·C_L (3.9, 3.11). α does not enter.
pub fn implied_force_coefficients(m0: f64, g: f64, rho: f64, area: f64, speed: f64, glide_angle: f64) -> ForceCoefficients {
    let q = 0.5 * rho * speed * speed * area;
    ForceCoefficients { drag: -m0 * g * glide_angle.sin() / q, lift: m0 * g * glide_angle.cos() / q }
}

/// A glide from the force balance alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceBalanceGlide {
    /// Angle of attack α (rad), pitch θ = γ + α (rad), speed V (m/s).
    pub alpha: f64,
    pub theta: f64,
    pub speed: f64,
    /// Horizontal and vertical (positive descending) speed (m/s).
    pub horizontal_speed: f64,
    pub vertical_speed: f64,
}

/// For a given glide angle γ (rad, positive up) and excess mass m0: the angle of attack at
/// which the model's |L|/D equals |cot γ| (the root on the attached-flow branch, nearer zero)
/// and the speed that balances drag, eqs (4.7)–(4.8) without the pitch balance (4.9).
///
/// Used to ask whether a printed (γ, V) pair follows from the force coefficients at all.
pub fn glide_from_force_balance(model: &Model, m0: f64, glide_angle: f64) -> Result<ForceBalanceGlide, ScalingError> {
    if !(m0.is_finite() && m0 != 0.0 && glide_angle.is_finite() && glide_angle != 0.0 && glide_angle.abs() < std::f64::consts::FRAC_PI_2) {
        return Err(ScalingError::InvalidRequest(format!(
            "need m0 ≠ 0 and 0 < |γ| < 90° (got m0 = {m0} kg, γ = {} rad)",
            glide_angle
        )));
    }
    if (m0 > 0.0) != (glide_angle < 0.0) {
        return Err(ScalingError::InvalidRequest("a heavy glider (m0 > 0) glides down (γ < 0), a light one up".into()));
    }
    let h = &model.hydro;
    // s·(K_L0 + K_Lα α) = c·(K_D0 + K_Dα α²), c = |cot γ|, s = +1 descending (lift up).
    let s = if m0 > 0.0 { 1.0 } else { -1.0 };
    let c = 1.0 / glide_angle.abs().tan();
    let (qa, qb, qc) = (c * h.k_d_alpha, -s * h.k_l_alpha, c * h.k_d0 - s * h.k_l0);
    let alpha = if qa.abs() < 1e-300 {
        -qc / qb
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            return Err(ScalingError::GlideAngleUnreachable { glide_angle_deg: glide_angle.to_degrees(), required_lift_to_drag: c });
        }
        // the root of smaller magnitude, in the cancellation-free form
        let q = -0.5 * (qb + qb.signum() * disc.sqrt());
        let (r1, r2) = (q / qa, qc / q);
        if r1.abs() < r2.abs() { r1 } else { r2 }
    };
    let drag_coeff = h.k_d0 + h.k_d_alpha * alpha * alpha;
    let speed = (m0.abs() * model.g * glide_angle.sin().abs() / drag_coeff).sqrt();
    Ok(ForceBalanceGlide {
        alpha,
        theta: glide_angle + alpha,
        speed,
        horizontal_speed: speed * glide_angle.cos(),
        vertical_speed: -speed * glide_angle.sin(),
    })
}

/// The bottom-heaviness m_w·r_w3 (kg·m) that makes the pitch balance (4.9) hold at the glide
/// state (θ, V, α) with controls (m0, r_p1), every other parameter taken from `model`.
///
/// (4.9): 0 = M2 + (m3 − m1) v1 v3 − m_w g r_w3 sin θ − m̄ g r_p1 cos θ is linear in m_w r_w3.
pub fn implied_mw_rw3(model: &Model, m0: f64, r_p1: f64, theta: f64, speed: f64, alpha: f64) -> f64 {
    let mut m = model.clone();
    m.mw_rw[2] = 0.0;
    let k = [-theta.sin(), 0.0, theta.cos()];
    let v = [speed * alpha.cos(), 0.0, speed * alpha.sin()];
    let (_, wdot) = m.accelerations(k, v, [0.0; 3], Controls { m0, r_p1, tail: 0.0 });
    // J2 ω̇2 = (rest) + g m_w r_w3 k1 with k1 = −sin θ  ⇒  m_w r_w3 = J2 ω̇2|₀ / (g sin θ)
    m.j[1] * wdot[1] / (m.g * theta.sin())
}

/// The sagittal-plane force laws of a model in dimensionless form (3.9), (3.11):
/// C_D = C_D0 + C_Dα α², C_L = C_L0 + C_Lα α, the model's K coefficients divided by ½ρS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SagittalCoefficients {
    pub cd0: f64,
    pub cd_alpha: f64,
    pub cl0: f64,
    pub cl_alpha: f64,
}

impl SagittalCoefficients {
    /// The coefficients of `model` for water density ρ (kg/m³) and reference area S (m²).
    pub fn of(model: &Model, rho: f64, area: f64) -> Self {
        let q = 0.5 * rho * area;
        let h = &model.hydro;
        SagittalCoefficients { cd0: h.k_d0 / q, cd_alpha: h.k_d_alpha / q, cl0: h.k_l0 / q, cl_alpha: h.k_l_alpha / q }
    }

    /// C_L at angle of attack α (rad).
    pub fn lift(&self, alpha: f64) -> f64 {
        self.cl0 + self.cl_alpha * alpha
    }
}

/// `model` with its zero-angle drag coefficient set to C_D0 (K_D0 = ½ρS·C_D0).
pub fn with_cd0(model: &Model, cd0: f64, rho: f64, area: f64) -> Model {
    let mut m = model.clone();
    m.hydro.k_d0 = 0.5 * rho * area * cd0;
    m
}

/// What one printed steady glide implies when read through a model's balances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlideReading {
    /// C_D and C_L from the force balance (4.7)–(4.8).
    pub forces: ForceCoefficients,
    /// C_D0 = C_D − C_Dα α², with the model's C_Dα.
    pub cd0: f64,
    /// The model's lift law C_L0 + C_Lα α at the printed α.
    pub lift_law: f64,
    /// How far C_L can move within the printing of V: δC_L = 2 C_L δV / V.
    pub lift_rounding: f64,
    /// The bottom-heaviness m_w·r_w3 (kg·m) the pitch balance (4.9) needs, [`implied_mw_rw3`].
    pub mw_rw3: f64,
}

impl GlideReading {
    /// Does the printed α contradict the row's own force balance, i.e. is the implied C_L off
    /// the model's lift law by more than `factor` times what the rounding of V allows?
    pub fn lift_inconsistent(&self, factor: f64) -> bool {
        (self.forces.lift - self.lift_law).abs() > factor * self.lift_rounding
    }
}

/// Read a printed steady glide (controls m0, r_p1; speed V printed to ±`speed_rounding`;
/// angle of attack α and glide angle γ in rad) through `model`'s force balance (4.7)–(4.8)
/// and pitch balance (4.9), with water density ρ and reference area S. Table 4.1 is read
/// this way (`docs/discrepancies.md`).
#[allow(clippy::too_many_arguments)]
pub fn read_glide(model: &Model, rho: f64, area: f64, m0: f64, r_p1: f64, speed: f64, speed_rounding: f64, alpha: f64, glide_angle: f64) -> GlideReading {
    let laws = SagittalCoefficients::of(model, rho, area);
    let forces = implied_force_coefficients(m0, model.g, rho, area, speed, glide_angle);
    GlideReading {
        forces,
        cd0: forces.drag - laws.cd_alpha * alpha * alpha,
        lift_law: laws.lift(alpha),
        lift_rounding: forces.lift * 2.0 * speed_rounding / speed,
        mw_rw3: implied_mw_rw3(model, m0, r_p1, glide_angle + alpha, speed, alpha),
    }
}

/// The descending glide-path angle γ (rad, negative) that a cost index computed as printed in
/// Table 4.2, V/(V_v·m0) = 1/(m0·|sin γ|), stands for ([`cost_index_as_printed`]).
pub fn glide_angle_from_printed_index(index: f64, m0: f64) -> f64 {
    -(1.0 / (index * m0)).clamp(-1.0, 1.0).asin()
}

/// m_w·r_w3 from the centre-of-gravity offset z_cg below the geometric centre and the mass
/// m it refers to, eq (4.10): z_cg = m_w r_w3 / m.
pub fn mw_rw3_from_zcg(z_cg: f64, mass: f64) -> f64 {
    mass * z_cg
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::builtin;

    #[test]
    fn force_balance_roundtrip() {
        let v = builtin::load("miniature-glider").unwrap();
        let model = Model::new(&v);
        let g = glide::solve(&model, Controls::new(0.03, 0.005, 0.0), None, &NewtonOptions::default()).unwrap();
        let fb = glide_from_force_balance(&model, 0.03, g.glide_angle).unwrap();
        assert!((fb.alpha - g.alpha).abs() < 1e-9, "{} vs {}", fb.alpha, g.alpha);
        assert!((fb.speed - g.speed).abs() < 1e-9);
        let mw = implied_mw_rw3(&model, 0.03, 0.005, g.theta, g.speed, g.alpha);
        assert!((mw - model.mw_rw[2]).abs() < 1e-10, "{mw}");
        // ascending mirror
        let up = glide_from_force_balance(&model, -0.03, -g.glide_angle).unwrap();
        assert!(up.alpha < 0.0 && (up.speed - fb.speed).abs() < 0.05 * fb.speed);
    }

    /// A glide the model itself computes reads back as consistent: the implied C_D0, C_L law
    /// and m_w·r_w3 are the model's own.
    #[test]
    fn a_computed_glide_reads_back_as_the_model() {
        let v = builtin::load("miniature-glider").unwrap();
        let model = Model::new(&v);
        let (rho, area) = (v.environment.rho, 0.02);
        let g = glide::solve(&model, Controls::new(0.03, 0.005, 0.0), None, &NewtonOptions::default()).unwrap();
        let r = read_glide(&model, rho, area, 0.03, 0.005, g.speed, 0.5e-4, g.alpha, g.glide_angle);
        let c = SagittalCoefficients::of(&model, rho, area);
        assert!((r.cd0 - c.cd0).abs() < 1e-9 * c.cd0, "{} vs {}", r.cd0, c.cd0);
        assert!((r.forces.lift - r.lift_law).abs() < 1e-9 * r.lift_law.abs());
        assert!(!r.lift_inconsistent(1.0));
        assert!((r.mw_rw3 - model.mw_rw[2]).abs() < 1e-10);
        // a printed α off by 1° is flagged
        let off = read_glide(&model, rho, area, 0.03, 0.005, g.speed, 0.5e-4, g.alpha + 1f64.to_radians(), g.glide_angle);
        assert!(off.lift_inconsistent(3.0));
        // C_D0 set through with_cd0 reads back
        let m2 = with_cd0(&model, 0.6, rho, area);
        assert!((SagittalCoefficients::of(&m2, rho, area).cd0 - 0.6).abs() < 1e-12);
        // the printed index of a 30 g glide at γ = −20° gives γ back
        let gamma = -20f64.to_radians();
        let idx = cost_index_as_printed(1.0, gamma.sin().abs(), 0.03);
        assert!((glide_angle_from_printed_index(idx, 0.03) - gamma).abs() < 1e-12);
    }
}
