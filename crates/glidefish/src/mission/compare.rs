//! The plan against the simulation: what `mission run` reports (issue 14, item 4).
//!
//! The simulated energy applies the planner's energy model ([`super::plan::energy`], the
//! vehicle's `[energy]` table) to what the actuators did in the simulation:
//!
//! ```text
//! pump          Σ |Δm0_k| (e_pump + e_depth z_k)   over the track's samples k (pumping at depth z_k)
//! movable mass  Σ |Δr_p1_k| e_mass
//! tail servo    P_servo × (time the tail moved)     (Usage::servo_time)
//! hotel         P_hotel × (mission time)
//! propulsion    P_swim × (time swimming on the surface)
//! ```
//!
//! so the two sides differ only by what the simulation does differently from the plan's
//! steady-state bookkeeping (transients, the time actuators take, the current, the heading
//! autopilot's tail motion).

use super::execute::{Arrival, MissionRun};
use super::plan::PlanReport;
use super::spec::{EnergyUse, Point};
use crate::vehicle::Vehicle;

/// The plan beside its simulation.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Comparison {
    /// Mission time (s): planned, simulated, and (simulated − planned)/planned.
    #[cfg_attr(feature = "serde", serde(rename = "planned_duration_s"))]
    pub planned_duration: f64,
    #[cfg_attr(feature = "serde", serde(rename = "simulated_duration_s"))]
    pub simulated_duration: f64,
    pub duration_error: f64,
    /// Energy by consumer (J), planned and simulated, and the relative difference of the totals.
    #[cfg_attr(feature = "serde", serde(rename = "planned_energy_J"))]
    pub planned_energy: EnergyUse,
    #[cfg_attr(feature = "serde", serde(rename = "simulated_energy_J"))]
    pub simulated_energy: EnergyUse,
    pub energy_error: f64,
    /// The deepest depth planned (the planner's estimate, with the sink while the actuators
    /// reverse at an inflection) and reached (m).
    #[cfg_attr(feature = "serde", serde(rename = "planned_deepest_m"))]
    pub planned_deepest: f64,
    #[cfg_attr(feature = "serde", serde(rename = "deepest_m"))]
    pub deepest: f64,
    /// The horizontal distance from each station (or point) a surface swim ended at.
    pub arrivals: Vec<Arrival>,
    /// The largest arrival error (m), 0 with no arrival.
    #[cfg_attr(feature = "serde", serde(rename = "worst_arrival_m"))]
    pub worst_arrival: f64,
    /// The simulated end position minus the plan's end position (m): the drift in the current.
    #[cfg_attr(feature = "serde", serde(rename = "drift_m"))]
    pub drift: Point,
}

/// The energy of a simulated mission by consumer (J), by the vehicle's energy model.
pub fn run_energy(vehicle: &Vehicle, run: &MissionRun) -> EnergyUse {
    let e = &vehicle.energy;
    let (mut pump, mut mass) = (0.0, 0.0);
    for w in run.track.windows(2) {
        let z = 0.5 * (w[0].depth + w[1].depth);
        pump += (w[1].m0 - w[0].m0).abs() * (e.pump + e.pump_per_depth * z.max(0.0));
        mass += (w[1].r_p1 - w[0].r_p1).abs() * e.movable_mass;
    }
    EnergyUse {
        pump,
        movable_mass: mass,
        servo: e.servo_power * run.usage.servo_time,
        hotel: e.hotel_power * run.usage.total_time,
        propulsion: e.surface_power * run.usage.surface_time,
    }
}

/// Set the plan beside its simulation.
pub fn compare(vehicle: &Vehicle, report: &PlanReport, run: &MissionRun) -> Comparison {
    let plan = &report.plan;
    let simulated_energy = run_energy(vehicle, run);
    let relative = |sim: f64, planned: f64| if planned != 0.0 { (sim - planned) / planned } else { 0.0 };
    Comparison {
        planned_duration: plan.duration,
        simulated_duration: run.duration,
        duration_error: relative(run.duration, plan.duration),
        planned_energy: plan.energy,
        simulated_energy,
        energy_error: relative(simulated_energy.total(), plan.energy.total()),
        planned_deepest: report.deepest,
        deepest: run.deepest,
        arrivals: run.arrivals.clone(),
        worst_arrival: run.arrivals.iter().map(|a| a.error).fold(0.0, f64::max),
        drift: run.drift,
    }
}
