//! `glidefish spiral`: steady spirals, forward (controls → spiral) or inverse (helix → controls).

use clap::Args;
use glidefish::dynamics::{Controls, Model};
use glidefish::equilibrium::spiral;
use glidefish::units::Dimension;

use super::args::quantity;
use glidefish::equilibrium::record::SpiralRecord;

use super::steady::{check_range, map_err, print_output, SolverArgs};
use super::vehicle::resolve;
use crate::error::{CliError, CliResult};
use crate::render::record::{render_typed, Format, Record};

/// Solve a steady spiral (§5.1–5.2): give the controls (--m0, --rp1, --tail), or the helix
/// (--curvature, --torsion, --speed) for the inverse problem (§8.3.1).
///
/// Prints the spiral states, the physically correct vertical speed and radius, the
/// dissertation's variant that omits v2, helix curvature and torsion, the eigenvalues of
/// the true linearisation (8 states: φ, θ, v, ω; position and heading are cyclic) and the
/// Newton diagnostics.
#[derive(Debug, Args)]
pub struct SpiralArgs {
    /// Built-in vehicle name or vehicle file.
    #[arg(long, default_value = "miniature-glider")]
    pub vehicle: String,
    /// Excess mass, e.g. 25g.
    #[arg(long, allow_hyphen_values = true)]
    pub m0: Option<String>,
    /// Movable-mass position, e.g. 0.3cm.
    #[arg(long, allow_hyphen_values = true)]
    pub rp1: Option<String>,
    /// Tail angle, e.g. 45deg.
    #[arg(long, allow_hyphen_values = true)]
    pub tail: Option<String>,
    /// Inverse problem: helix curvature, e.g. 1.2/m.
    #[arg(long, allow_hyphen_values = true)]
    pub curvature: Option<String>,
    /// Inverse problem: helix torsion, e.g. 1.07/m (positive: descending with a positive yaw rate).
    #[arg(long, allow_hyphen_values = true)]
    pub torsion: Option<String>,
    /// Inverse problem: speed, e.g. 0.264m/s.
    #[arg(long, allow_hyphen_values = true)]
    pub speed: Option<String>,
    /// Inverse problem: turning direction, the sign of the yaw rate.
    #[arg(long, value_enum, default_value = "positive")]
    pub turn: Turn,
    /// Initial guess for the forward solve, tried first (then the default guess, then
    /// continuation from the straight glide):
    /// e.g. "theta=-40deg,phi=-30deg,w3=0.4rad/s,V=0.27m/s,alpha=-1deg,beta=4deg".
    #[arg(long, allow_hyphen_values = true)]
    pub guess: Option<String>,
    /// Also print the eigenvalues of the dissertation's recipe (5.24) (not a true Jacobian).
    #[arg(long)]
    pub as_printed: bool,
    /// Only the multi-start solve: do not look for coexisting spirals along the branches in
    /// the tail angle, m0 and r_p1, nor simulate (implied by --guess and --as-printed).
    #[arg(long)]
    pub single: bool,
    /// Simulated time of the run from the dissertation's initial state that says which
    /// spiral the glider reaches, e.g. 600s.
    #[arg(long, default_value = "600s", allow_hyphen_values = true)]
    pub settle_time: String,
    #[command(flatten)]
    pub solver: SolverArgs,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Turn {
    /// Positive yaw rate ω3 > 0.
    Positive,
    /// Negative yaw rate ω3 < 0.
    Negative,
}

/// Parse "theta=-40deg,phi=..." into the six spiral unknowns.
pub fn parse_guess(text: &str) -> CliResult<[f64; 6]> {
    let mut g = spiral::DISSERTATION_GUESS;
    let names = ["theta", "phi", "w3", "V", "alpha", "beta"];
    let dims = [Dimension::ANGLE, Dimension::ANGLE, Dimension::ANGULAR_RATE, Dimension::SPEED, Dimension::ANGLE, Dimension::ANGLE];
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (k, v) = part
            .split_once('=')
            .ok_or_else(|| CliError::bad(format!("--guess: \"{part}\" is not NAME=VALUE (names: {})", names.join(", "))))?;
        let i = names
            .iter()
            .position(|n| *n == k.trim())
            .ok_or_else(|| CliError::bad(format!("--guess: unknown name \"{k}\" (names: {})", names.join(", "))))?;
        g[i] = quantity(&format!("--guess {k}"), v, dims[i])?;
    }
    Ok(g)
}

pub fn run(a: SpiralArgs) -> CliResult {
    print_output(a.format, compute(a))
}

fn compute(a: SpiralArgs) -> CliResult<String> {
    let vehicle = resolve(&a.vehicle)?;
    let model = Model::new(&vehicle);
    let opts = a.solver.options()?;
    let forward = a.m0.is_some() || a.rp1.is_some() || a.tail.is_some();
    let inverse = a.curvature.is_some() || a.torsion.is_some() || a.speed.is_some();
    let mut inverse_iterations = None;
    let s = match (forward, inverse) {
        (true, true) => {
            return Err(CliError::bad(
                "give either the controls (--m0, --rp1, --tail) or the helix (--curvature, --torsion, --speed), not both",
            ))
        }
        (false, false) => {
            return Err(CliError::bad(
                "give the controls (--m0 25g --rp1 0.3cm --tail 45deg) or the helix (--curvature 1.2/m --torsion 1.07/m --speed 0.264m/s)",
            ))
        }
        (true, false) => {
            let need = |o: &Option<String>, f: &str| o.clone().ok_or_else(|| CliError::bad(format!("{f} is required with the controls")));
            let m0 = quantity("--m0", &need(&a.m0, "--m0")?, Dimension::MASS)?;
            let rp1 = quantity("--rp1", &need(&a.rp1, "--rp1")?, Dimension::LENGTH)?;
            let tail = quantity("--tail", &need(&a.tail, "--tail")?, Dimension::ANGLE)?;
            check_range(&vehicle, "m0", m0)?;
            check_range(&vehicle, "r_p1", rp1)?;
            check_range(&vehicle, "tail", tail)?;
            let guess = a.guess.as_deref().map(parse_guess).transpose()?;
            if !(a.single || guess.is_some() || a.as_printed) {
                let duration = quantity("--settle-time", &a.settle_time, Dimension::TIME)?;
                if !(duration > 0.0 && duration <= glidefish::continuation::grid::MAX_DURATION) {
                    return Err(CliError::bad(format!("--settle-time {}: allowed more than 0 s and at most 1000000 s", a.settle_time)));
                }
                return coexisting(&vehicle, Controls::new(m0, rp1, tail), opts, duration, a.format, &typed(&a));
            }
            spiral::solve(&model, Controls::new(m0, rp1, tail), guess, &opts).map_err(map_err)?
        }
        (false, true) => {
            let need = |o: &Option<String>, f: &str| o.clone().ok_or_else(|| CliError::bad(format!("{f} is required with the helix")));
            let k = quantity("--curvature", &need(&a.curvature, "--curvature")?, Dimension::PER_LENGTH)?;
            let t = quantity("--torsion", &need(&a.torsion, "--torsion")?, Dimension::PER_LENGTH)?;
            let v = quantity("--speed", &need(&a.speed, "--speed")?, Dimension::SPEED)?;
            let turn = if a.turn == Turn::Negative { -1.0 } else { 1.0 };
            let why = match spiral::solve_inverse(&model, k, t, v, turn, None, &opts) {
                Ok(inv) => match vehicle.check_controls(&inv.spiral.controls) {
                    Ok(()) => {
                        inverse_iterations = Some(inv.inverse_newton.iterations);
                        return finish(&vehicle, &model, inv.spiral, inverse_iterations, &a);
                    }
                    Err(e) => format!("the helix needs {e}"),
                },
                Err(e @ glidefish::equilibrium::EquilibriumError::InvalidRequest(_)) => return Err(map_err(e)),
                Err(e) => format!("the inverse solve from the default guess failed ({e})"),
            };
            // the admissible range at this speed, by continuation from the centre helix; a
            // request it reaches is solved on the way
            let r = glidefish::equilibrium::reach::reach(&vehicle, k, t, v, turn, &opts).map_err(map_err)?;
            match &r.towards_request {
                Some(ray) if ray.stop == glidefish::equilibrium::reach::Stop::Reached => ray.spiral.clone(),
                _ => {
                    return Err(CliError::bad(format!(
                        "no steady spiral of {} gives κ = {} 1/m, τ = {} 1/m at V = {} m/s within its actuator ranges: {why}. What it reaches: {r}",
                        vehicle.name,
                        glidefish::units::format_number(k),
                        glidefish::units::format_number(t),
                        glidefish::units::format_number(v)
                    )))
                }
            }
        }
    };
    finish(&vehicle, &model, s, inverse_iterations, &a)
}

/// The spiral's record with its stability, rendered.
fn finish(vehicle: &glidefish::Vehicle, model: &Model, s: spiral::Spiral, inverse_iterations: Option<usize>, a: &SpiralArgs) -> CliResult<String> {
    let st = s.stability(model).map_err(map_err)?;
    let printed = if a.as_printed { Some(s.stability_as_printed(model).map_err(map_err)?) } else { None };
    let rec = SpiralRecord { inverse_iterations, ..SpiralRecord::new(&vehicle.name, &s, &st, printed.as_ref()) };
    Ok(render_typed(&Record::of(&rec), a.format, &typed(a)))
}

/// Every spiral the branches through the controls find, and which one a simulation from the
/// dissertation's initial state reaches (issue 11).
/// The units the controls were typed in, for the table.
fn typed(a: &SpiralArgs) -> crate::render::record::Typed {
    let t = |o: &Option<String>| o.clone().unwrap_or_default();
    crate::render::record::Typed::of(&[("m0_kg", &t(&a.m0), Dimension::MASS), ("r_p1_m", &t(&a.rp1), Dimension::LENGTH), ("tail_deg", &t(&a.tail), Dimension::ANGLE)])
}

fn coexisting(vehicle: &glidefish::Vehicle, u: Controls, newton: glidefish::equilibrium::NewtonOptions, duration: f64, format: Format, typed: &crate::render::record::Typed) -> CliResult<String> {
    use glidefish::continuation::coexisting::{check_by_simulation, spirals_at, SpiralsReport};
    use glidefish::continuation::grid::GridOptions;
    let grid = GridOptions { newton, duration, ..GridOptions::default() };
    let mut found = spirals_at(vehicle, u, &grid.newton, &grid.continuation).map_err(map_err)?;
    let check = check_by_simulation(vehicle, &mut found, &grid).map_err(map_err)?;
    let report = SpiralsReport::new(&vehicle.name, &found, Some(&check), found.solved);
    let reached = report.simulation.as_ref().and_then(|s| s.reached_spiral);
    let settled = report.simulation.as_ref().is_some_and(|s| matches!(s.motion, Some(glidefish::sim::motion::MotionClass::SteadySpiral(_) | glidefish::sim::motion::MotionClass::SteadyGlide(_))));
    Ok(match format {
        Format::Json => crate::render::json::to_string(&report, crate::render::json::Layout::Pretty) + "\n",
        Format::Csv => {
            let rows: Vec<Record> = report
                .spirals
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    let mut rec = Record::of(r);
                    rec.fields.push(("reached_by_simulation".into(), "the spiral a simulation from the dissertation's initial state reaches".into(), crate::render::record::Value::Bool(reached == Some(i))));
                    rec
                })
                .collect();
            let mut s = crate::render::record::csv_header(&rows[0]) + "\n";
            for r in &rows {
                s += &(crate::render::record::csv_row(r) + "\n");
            }
            s
        }
        Format::Table => {
            let mut s = crate::render::record::render_typed(&Record::of(&report.spiral), Format::Table, typed);
            s += &format!(
                "\nspirals at these controls: {} ({} stable), found along the branches in {}\n",
                report.spirals.len(),
                report.stable_spirals,
                report.branches.iter().map(|b| format!("{} ({})", b.parameter, b.end)).collect::<Vec<_>>().join(", ")
            );
            s += &format!("{:>3} {:>10} {:>10} {:>9} {:>11} {:>7}  found by\n", "#", "θ (deg)", "φ (deg)", "V (m/s)", "ω3 (rad/s)", "stable");
            for (i, r) in report.spirals.iter().enumerate() {
                s += &format!(
                    "{:>3} {:>10.4} {:>10.4} {:>9.5} {:>11.5} {:>7}  {}{}\n",
                    i + 1,
                    r.theta_deg,
                    r.phi_deg,
                    r.speed_m_s,
                    r.w3_rad_s,
                    if r.stability.stable { "yes" } else { "no" },
                    r.solve.start,
                    match (reached == Some(i), settled) {
                        (true, true) => "  <- reached by the simulation",
                        (true, false) => "  <- the simulation approaches it",
                        _ => "",
                    }
                );
            }
            if let Some(sim) = &report.simulation {
                let motion = match (&sim.motion, &sim.error) {
                    (Some(m), _) => super::simulate::class_text(m, sim.duration_s),
                    (None, Some(e)) => format!("failed: {e}"),
                    (None, None) => String::new(),
                };
                s += &format!("simulation from the dissertation's initial state ({} s): {motion}\n", sim.duration_s);
            }
            s
        }
    })
}
