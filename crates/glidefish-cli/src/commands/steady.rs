//! Shared pieces of the steady-motion commands (`glide`, `spiral`, `sweep`): solver flags,
//! control-range checks, error mapping, and the records they print.

use clap::Args;
use glidefish::equilibrium::glide::Glide;
use glidefish::equilibrium::spiral::Spiral;
use glidefish::equilibrium::{Damping, EquilibriumError, NewtonOptions};
use glidefish::stability::Stability;
use glidefish::Vehicle;

use crate::error::{CliError, CliResult};
use crate::render::record::{error_json, Format, Record};

/// Newton settings shared by the steady-motion commands.
#[derive(Debug, Args, Clone)]
pub struct SolverArgs {
    /// Plain Newton steps (as in the dissertation, eq 5.16) instead of the damped line search.
    #[arg(long)]
    pub plain_newton: bool,
    /// Most Newton iterations per solve.
    #[arg(long, default_value_t = 60)]
    pub max_iterations: usize,
    /// Converged when the largest residual (m/s², rad/s²) is below this.
    #[arg(long, default_value_t = 1e-11)]
    pub tolerance: f64,
}

impl SolverArgs {
    pub fn options(&self) -> CliResult<NewtonOptions> {
        if !(self.tolerance > 0.0 && self.tolerance.is_finite()) {
            return Err(CliError::bad(format!("--tolerance: must be positive (got {})", self.tolerance)));
        }
        Ok(NewtonOptions {
            max_iterations: self.max_iterations,
            residual_tolerance: self.tolerance,
            damping: if self.plain_newton { Damping::None } else { Damping::LineSearch },
            ..Default::default()
        })
    }
}

/// Exit code 2 for a request that cannot be right, 1 for a solve that failed.
pub fn map_err(e: EquilibriumError) -> CliError {
    match e {
        EquilibriumError::InvalidRequest(_) | EquilibriumError::GlideAngleUnreachable { .. } => CliError::bad(e.to_string()),
        _ => CliError::failed(e.to_string()),
    }
}

/// Under `--format json` an error is also printed as a JSON object on standard output.
pub fn report_json_error(format: Format, e: CliError) -> CliError {
    if format == Format::Json {
        let kind = if e.exit_code() == 2 { "bad_input" } else { "solve_failed" };
        print!("{}", error_json(kind, &e.to_string()));
    }
    e
}

/// Print a command's output, or, when it failed under `--format json`, its JSON error object
/// (then return the error for the exit code).
pub fn print_output(format: Format, out: CliResult<String>) -> CliResult {
    print!("{}", out.map_err(|e| report_json_error(format, e))?);
    Ok(())
}

/// A control value must lie inside the vehicle's actuator range.
pub fn check_range(v: &Vehicle, which: &str, value: f64) -> CliResult {
    let (a, k, unit) = match which {
        "m0" => (&v.actuators.m0, 1e3, "g"),
        "r_p1" => (&v.actuators.r_p1, 1e2, "cm"),
        _ => (&v.actuators.tail, 180.0 / std::f64::consts::PI, "deg"),
    };
    if value < a.min || value > a.max {
        return Err(CliError::bad(format!(
            "{which} = {}{unit} is outside the actuator range of {} [{}{unit}, {}{unit}] (vehicle file [actuators])",
            round(value * k),
            v.name,
            round(a.min * k),
            round(a.max * k)
        )));
    }
    Ok(())
}

/// Six significant digits for messages.
pub fn round(x: f64) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    let d = 6 - x.abs().log10().ceil() as i32;
    let p = 10f64.powi(d);
    (x * p).round() / p
}

fn stability_fields(r: &mut Record, s: &Stability) {
    r.eigen("eigenvalues", "eigenvalues (1/s, 8 states φ,θ,v,ω)", &s.eigenvalues);
    r.flag("stable", "locally asymptotically stable", s.stable);
    r.num("slowest_time_constant_s", "slowest time constant (s)", s.slowest_time_constant);
}

/// The record of a spiral.
pub fn spiral_record(vehicle: &str, s: &Spiral, st: &Stability, as_printed: Option<&Stability>) -> Record {
    let d = 180.0 / std::f64::consts::PI;
    let mut r = Record::new();
    r.text("vehicle", "vehicle", vehicle)
        .num("m0_kg", "m0 (kg)", s.controls.m0)
        .num("r_p1_m", "r_p1 (m)", s.controls.r_p1)
        .num("tail_deg", "tail angle (deg)", s.controls.tail * d)
        .num("theta_deg", "pitch θ (deg)", s.theta * d)
        .num("phi_deg", "roll φ (deg)", s.phi * d)
        .num("w3_rad_s", "ω3, rate about the vertical (rad/s)", s.w3)
        .num("V_m_s", "speed V (m/s)", s.speed)
        .num("alpha_deg", "angle of attack α (deg)", s.alpha * d)
        .num("beta_deg", "sideslip β (deg)", s.beta * d)
        .num("V_vertical_m_s", "vertical speed (m/s, + descending)", s.vertical_speed)
        .num("R_m", "turning radius (m)", s.radius)
        .num("curvature_per_m", "curvature κ (1/m)", s.curvature)
        .num("torsion_per_m", "torsion τ (1/m)", s.torsion)
        .num("V_vertical_dissertation_m_s", "vertical speed, dissertation variant without v2 (m/s)", s.vertical_speed_dissertation)
        .num("R_dissertation_m", "turning radius, dissertation variant (m)", s.radius_dissertation);
    stability_fields(&mut r, st);
    if let Some(p) = as_printed {
        r.eigen("eigenvalues_as_printed", "eigenvalues by recipe (5.24) — not a true Jacobian (1/s)", &p.eigenvalues);
    }
    r.int("iterations", "Newton iterations", s.newton.iterations as u64)
        .num("residual_norm", "residual ‖f‖∞", s.newton.residual_norm)
        .num("jacobian_condition", "Jacobian condition number", s.newton.jacobian_condition)
        .text("start", "start that succeeded", s.start.to_string());
    r
}

/// The record of a glide.
pub fn glide_record(vehicle: &str, g: &Glide, st: &Stability) -> Record {
    let d = 180.0 / std::f64::consts::PI;
    let mut r = Record::new();
    r.text("vehicle", "vehicle", vehicle)
        .num("m0_kg", "m0 (kg)", g.m0)
        .num("r_p1_m", "r_p1 (m)", g.r_p1)
        .num("V_m_s", "speed V (m/s)", g.speed)
        .num("alpha_deg", "angle of attack α (deg)", g.alpha * d)
        .num("theta_deg", "pitch θ (deg)", g.theta * d)
        .num("glide_angle_deg", "glide angle θ−α (deg, + up)", g.glide_angle * d)
        .num("V_h_m_s", "horizontal speed (m/s)", g.horizontal_speed)
        .num("V_v_m_s", "vertical speed (m/s, + descending)", g.vertical_speed);
    stability_fields(&mut r, st);
    r.int("iterations", "Newton iterations", g.newton.iterations as u64)
        .num("residual_norm", "residual ‖f‖∞", g.newton.residual_norm)
        .num("jacobian_condition", "Jacobian condition number", g.newton.jacobian_condition)
        .text("start", "start that succeeded", g.start.to_string());
    r
}
