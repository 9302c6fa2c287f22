//! The glides of a yo: the dive and the climb, from the leg's [`GlideChoice`] by the steady
//! glide (§4.1, eqs 4.7–4.9) or the inverse glide (glide angle, speed) → (m0, r_p1).

use super::{PlanError, PlanOptions};
use crate::dynamics::{Controls, Model};
use crate::equilibrium::glide::{self, Glide};
use crate::mission::spec::GlideChoice;
use crate::vehicle::Vehicle;

/// The steady dive and climb of a yo.
#[derive(Debug, Clone, PartialEq)]
pub struct GlidePair {
    pub dive: Glide,
    pub climb: Glide,
}

impl GlidePair {
    pub fn dive_controls(&self) -> Controls {
        Controls::new(self.dive.m0, self.dive.r_p1, 0.0)
    }
    pub fn climb_controls(&self) -> Controls {
        Controls::new(self.climb.m0, self.climb.r_p1, 0.0)
    }
}

/// Solve the dive and the climb of `choice`, and check both against the actuator ranges.
///
/// - `Controls { m0, r_p1 }`: the dive at (m0, r_p1), the climb at the mirror (−m0, −r_p1),
///   each solved forward (`glide::solve`): the climb is not assumed to mirror the dive.
/// - `Path { glide_angle, speed }`: the inverse glide at −glide_angle (down) and +glide_angle
///   (up) at the same speed.
/// - `Auto`: the path of [`PlanOptions::auto_glide`].
pub fn resolve(model: &Model, vehicle: &Vehicle, leg: usize, choice: &GlideChoice, opts: &PlanOptions) -> Result<GlidePair, PlanError> {
    let solve_err = |source| PlanError::Glide { leg, source };
    let pair = match *choice {
        GlideChoice::Controls { m0, r_p1 } => {
            if !(m0 > 0.0) {
                return Err(PlanError::InvalidLeg { leg, field: "m0", value: m0, allowed: "the dive's excess mass must be positive (the climb uses −m0)" });
            }
            let dive_u = Controls::new(m0, r_p1, 0.0);
            let climb_u = Controls::new(-m0, -r_p1, 0.0);
            vehicle.check_controls(&dive_u).map_err(|source| PlanError::OutOfRange { leg, source })?;
            vehicle.check_controls(&climb_u).map_err(|source| PlanError::OutOfRange { leg, source })?;
            let dive = glide::solve(model, dive_u, None, &opts.newton).map_err(solve_err)?;
            let climb = glide::solve(model, climb_u, None, &opts.newton).map_err(solve_err)?;
            GlidePair { dive, climb }
        }
        GlideChoice::Path { glide_angle, speed } => path(model, vehicle, leg, glide_angle, speed, opts)?,
        GlideChoice::Auto => path(model, vehicle, leg, opts.auto_glide.0, opts.auto_glide.1, opts)?,
    };
    if !(pair.dive.vertical_speed > 0.0 && pair.climb.vertical_speed < 0.0) {
        return Err(PlanError::NoYo { leg, dive_vertical_speed: pair.dive.vertical_speed, climb_vertical_speed: pair.climb.vertical_speed });
    }
    Ok(pair)
}

fn path(model: &Model, vehicle: &Vehicle, leg: usize, glide_angle: f64, speed: f64, opts: &PlanOptions) -> Result<GlidePair, PlanError> {
    let a = glide_angle.abs();
    let dive = glide::solve_inverse(model, -a, speed, &opts.newton).map_err(|source| PlanError::Glide { leg, source })?;
    let climb = glide::solve_inverse(model, a, speed, &opts.newton).map_err(|source| PlanError::Glide { leg, source })?;
    for g in [&dive, &climb] {
        vehicle.check_controls(&Controls::new(g.m0, g.r_p1, 0.0)).map_err(|source| PlanError::OutOfRange { leg, source })?;
    }
    Ok(GlidePair { dive, climb })
}
