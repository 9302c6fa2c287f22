//! The energy model: what each segment costs, by consumer.
//!
//! With `e = vehicle.energy` ([`EnergyModel`], the vehicle file's `[energy]` table):
//!
//! ```text
//! pump          E_p = |Δm0| (e_pump + e_depth z)     at the depth z where it pumps (after eq 4.12)
//! movable mass  E_m = |Δr_p1| e_mass
//! tail servo    E_s = P_servo t_servo,   t_servo = |Δδ| / rate_δ + τ_δ   (while it moves)
//! hotel         E_h = P_hotel T                        (every segment, T its duration)
//! propulsion    E_w = P_swim T                         (surface swims)
//! ```
//!
//! Eq (4.12) of the dissertation prices a dive by the hydrostatic work of pumping alone,
//! `E_d = ρ g h0 S_p l_p + ρ g (h0 + h) S_p l_p = 2 m0 g (2 h0 + h)`, and neglects the movable
//! mass. Here the pump's fixed cost per gram `e_pump` stands for its work at the surface
//! (ρ g h0 per unit volume, with the pump's losses) and `e_depth` for the pressure term
//! ρ g z ΔV = g z Δm divided by the pump's efficiency.
//!
//! Not modelled: the servo's work holding a heading during glides (the autopilot's small
//! corrections), the actuators' holding current, the battery's own losses.

use crate::dynamics::Controls;
use crate::mission::spec::EnergyUse;
use crate::vehicle::{Actuator, EnergyModel, Vehicle};

/// How long an actuator takes to move by `delta` (s): the rate-limited travel plus one time
/// constant of its lag (0 if it does not move, or if it is ideal).
pub fn actuator_time(a: &Actuator, delta: f64) -> f64 {
    if delta == 0.0 {
        return 0.0;
    }
    let travel = if a.rate_limit.is_finite() { delta.abs() / a.rate_limit } else { 0.0 };
    travel + a.time_constant
}

/// The duration of a transition between two sets of controls: the slowest actuator (they
/// move together).
pub fn transition_time(vehicle: &Vehicle, from: &Controls, to: &Controls) -> f64 {
    let a = &vehicle.actuators;
    actuator_time(&a.m0, to.m0 - from.m0)
        .max(actuator_time(&a.r_p1, to.r_p1 - from.r_p1))
        .max(actuator_time(&a.tail, to.tail - from.tail))
}

/// The energy of a transition from `from` to `to` lasting `duration` (s), pumping at depth
/// `depth` (m).
pub fn transition_energy(vehicle: &Vehicle, from: &Controls, to: &Controls, depth: f64, duration: f64) -> EnergyUse {
    let e: &EnergyModel = &vehicle.energy;
    let dm = (to.m0 - from.m0).abs();
    let dr = (to.r_p1 - from.r_p1).abs();
    let servo_time = actuator_time(&vehicle.actuators.tail, to.tail - from.tail);
    EnergyUse {
        pump: dm * (e.pump + e.pump_per_depth * depth.max(0.0)),
        movable_mass: dr * e.movable_mass,
        servo: e.servo_power * servo_time,
        hotel: e.hotel_power * duration,
        propulsion: 0.0,
    }
}

/// The energy of a steady segment (a glide, a spiral, a hold) of `duration` (s): the hotel
/// load only.
pub fn steady_energy(vehicle: &Vehicle, duration: f64) -> EnergyUse {
    EnergyUse { hotel: vehicle.energy.hotel_power * duration, ..EnergyUse::default() }
}

/// The energy of a surface swim of `duration` (s): propulsion and the hotel load.
pub fn swim_energy(vehicle: &Vehicle, duration: f64) -> EnergyUse {
    EnergyUse { hotel: vehicle.energy.hotel_power * duration, propulsion: vehicle.energy.surface_power * duration, ..EnergyUse::default() }
}

/// `a + b`, consumer by consumer.
pub fn add(a: &EnergyUse, b: &EnergyUse) -> EnergyUse {
    EnergyUse {
        pump: a.pump + b.pump,
        movable_mass: a.movable_mass + b.movable_mass,
        servo: a.servo + b.servo,
        hotel: a.hotel + b.hotel,
        propulsion: a.propulsion + b.propulsion,
    }
}
