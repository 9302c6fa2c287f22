//! The spirals of a spiral leg: down and up, from the leg's [`SpiralChoice`] by the steady
//! spiral (Chapter 5) or the inverse spiral (κ, τ, V) → controls (§8.3.1, eq 8.37).

use super::{PlanError, PlanOptions};
use crate::dynamics::{Controls, Model};
use crate::equilibrium::spiral::{self, Spiral};
use crate::mission::spec::SpiralChoice;
use crate::vehicle::Vehicle;

/// The steady spirals down and up.
#[derive(Debug, Clone, PartialEq)]
pub struct SpiralPair {
    pub down: Spiral,
    pub up: Spiral,
}

/// Solve the descending and the ascending spiral of `choice`, and check their controls
/// against the actuator ranges.
///
/// - `Controls(u)`: down at u, up at the mirror (−m0, −r_p1, same tail), each solved forward
///   (`spiral::solve`): the ascent is solved, not assumed to mirror the descent.
/// - `Path { κ, τ, V }`: the inverse spiral at (κ, |τ|, V) down and (κ, −|τ|, V) up, turning
///   the same way (eq 8.37).
/// - `Auto`: the controls of [`PlanOptions::auto_spiral`].
pub fn resolve(model: &Model, vehicle: &Vehicle, leg: usize, choice: &SpiralChoice, opts: &PlanOptions) -> Result<SpiralPair, PlanError> {
    let err = |source| PlanError::Spiral { leg, source };
    let pair = match *choice {
        SpiralChoice::Controls(u) => by_controls(model, vehicle, leg, u, opts)?,
        SpiralChoice::Auto => by_controls(model, vehicle, leg, opts.auto_spiral, opts)?,
        SpiralChoice::Path { curvature, torsion, speed } => {
            let t = torsion.abs();
            let down = spiral::solve_inverse(model, curvature, t, speed, 1.0, None, &opts.newton).map_err(err)?.spiral;
            let up = spiral::solve_inverse(model, curvature, -t, speed, 1.0, None, &opts.newton).map_err(err)?.spiral;
            for s in [&down, &up] {
                vehicle.check_controls(&s.controls).map_err(|source| PlanError::OutOfRange { leg, source })?;
            }
            SpiralPair { down, up }
        }
    };
    if !(pair.down.vertical_speed > 0.0 && pair.up.vertical_speed < 0.0) {
        return Err(PlanError::NoYo { leg, dive_vertical_speed: pair.down.vertical_speed, climb_vertical_speed: pair.up.vertical_speed });
    }
    Ok(pair)
}

fn by_controls(model: &Model, vehicle: &Vehicle, leg: usize, u: Controls, opts: &PlanOptions) -> Result<SpiralPair, PlanError> {
    if !(u.m0 > 0.0) {
        return Err(PlanError::InvalidLeg { leg, field: "m0", value: u.m0, allowed: "the descending spiral's excess mass must be positive (the ascent uses −m0)" });
    }
    let up_u = Controls::new(-u.m0, -u.r_p1, u.tail);
    vehicle.check_controls(&u).map_err(|source| PlanError::OutOfRange { leg, source })?;
    vehicle.check_controls(&up_u).map_err(|source| PlanError::OutOfRange { leg, source })?;
    let down = spiral::solve(model, u, None, &opts.newton).map_err(|source| PlanError::Spiral { leg, source })?;
    let up = spiral::solve(model, up_u, None, &opts.newton).map_err(|source| PlanError::Spiral { leg, source })?;
    Ok(SpiralPair { down, up })
}
