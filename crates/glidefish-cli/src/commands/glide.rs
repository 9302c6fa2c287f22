//! `glidefish glide`: steady glides in the sagittal plane, forward or inverse.

use clap::Args;
use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::glide;
use glidefish::units::Dimension;

use glidefish::equilibrium::record::GlideRecord;

use super::args::quantity;
use super::steady::{check_range, map_err, print_output, SolverArgs};
use super::vehicle::resolve;
use crate::error::{CliError, CliResult};
use crate::render::record::{render_typed, Format, Record, Typed};

/// Solve a steady glide in the sagittal plane (§4.1–4.2): give the controls (--rp1, --m0)
/// or, for the inverse problem, the glide angle and the speed (--glide-angle, --speed).
#[derive(Debug, Args)]
pub struct GlideArgs {
    /// Built-in vehicle name or vehicle file.
    #[arg(long, default_value = "miniature-glider")]
    pub vehicle: String,
    /// Movable-mass position, e.g. 0.5cm.
    #[arg(long, allow_hyphen_values = true)]
    pub rp1: Option<String>,
    /// Excess mass, e.g. 30g (positive sinks).
    #[arg(long, allow_hyphen_values = true)]
    pub m0: Option<String>,
    /// Inverse problem: glide angle θ−α, positive gliding up, e.g. -30deg.
    #[arg(long, allow_hyphen_values = true)]
    pub glide_angle: Option<String>,
    /// Inverse problem: speed, e.g. 0.2m/s.
    #[arg(long, allow_hyphen_values = true)]
    pub speed: Option<String>,
    #[command(flatten)]
    pub solver: SolverArgs,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

pub fn run(a: GlideArgs) -> CliResult {
    print_output(a.format, compute(a))
}

fn compute(a: GlideArgs) -> CliResult<String> {
    let vehicle = resolve(&a.vehicle)?;
    let model = Model::new(&vehicle);
    let opts = a.solver.options()?;
    let forward = a.m0.is_some() || a.rp1.is_some();
    let inverse = a.glide_angle.is_some() || a.speed.is_some();
    let g = match (forward, inverse) {
        (true, true) => return Err(CliError::bad("give either --rp1 and --m0, or --glide-angle and --speed, not both")),
        (false, false) => {
            return Err(CliError::bad("give --rp1 0.5cm --m0 30g (forward) or --glide-angle -30deg --speed 0.2m/s (inverse)"))
        }
        (true, false) => {
            let rp1 = quantity("--rp1", a.rp1.as_deref().ok_or_else(|| CliError::bad("--rp1 is required with --m0"))?, Dimension::LENGTH)?;
            let m0 = quantity("--m0", a.m0.as_deref().ok_or_else(|| CliError::bad("--m0 is required with --rp1"))?, Dimension::MASS)?;
            check_range(&vehicle, "m0", m0)?;
            check_range(&vehicle, "r_p1", rp1)?;
            glide::solve(&model, Controls::new(m0, rp1, 0.0), None, &opts).map_err(map_err)?
        }
        (false, true) => {
            let ga = quantity(
                "--glide-angle",
                a.glide_angle.as_deref().ok_or_else(|| CliError::bad("--glide-angle is required with --speed"))?,
                Dimension::ANGLE,
            )?;
            let v = quantity("--speed", a.speed.as_deref().ok_or_else(|| CliError::bad("--speed is required with --glide-angle"))?, Dimension::SPEED)?;
            let g = glide::solve_inverse(&model, ga, v, &opts).map_err(map_err)?;
            check_range(&vehicle, "m0", g.m0).map_err(|e| CliError::failed(format!("this glide needs {e}")))?;
            check_range(&vehicle, "r_p1", g.r_p1).map_err(|e| CliError::failed(format!("this glide needs {e}")))?;
            g
        }
    };
    let st = g.stability(&model).map_err(map_err)?;
    // the table shows the controls in the units they were typed in
    let typed = Typed::of(&[("m0_kg", a.m0.as_deref().unwrap_or(""), Dimension::MASS), ("r_p1_m", a.rp1.as_deref().unwrap_or(""), Dimension::LENGTH)]);
    Ok(render_typed(&Record::of(&GlideRecord::new(&vehicle.name, &g, &st)), a.format, &typed))
}
