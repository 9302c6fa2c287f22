//! Does the plan fit? The battery, the longest mission time, the deepest allowed depth, and
//! every station's water depth less the clearance.

use std::fmt;

use super::LegSummary;
use crate::mission::spec::{Mission, Plan};
use crate::units::round6;

/// A constraint the plan breaks, and by how much.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum Violation {
    /// The plan needs `required` J; the battery holds `available` J (limits.battery).
    Battery { required: f64, available: f64 },
    /// The plan lasts `required` s; limits.max_time allows `allowed` s.
    MaxTime { required: f64, allowed: f64 },
    /// Leg `leg` reaches `reached` m; limits.max_depth allows `allowed` m.
    MaxDepth { leg: usize, reached: f64, allowed: f64 },
    /// Leg `leg` reaches `reached` m at station `station` (its name), whose water depth is
    /// `water_depth` m; with the clearance the deepest allowed is `water_depth − clearance`.
    WaterDepth { leg: usize, station: String, reached: f64, water_depth: f64, clearance: f64 },
}

impl Violation {
    /// The constraint's name: "battery", "max_time", "max_depth", "water_depth".
    pub fn constraint(&self) -> &'static str {
        match self {
            Violation::Battery { .. } => "battery",
            Violation::MaxTime { .. } => "max_time",
            Violation::MaxDepth { .. } => "max_depth",
            Violation::WaterDepth { .. } => "water_depth",
        }
    }
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::Battery { required, available } => write!(
                f,
                "battery (limits.battery): the plan needs {} J ({} Wh), the battery holds {} J ({} Wh): over by {} J ({} %)",
                round6(*required),
                round6(required / 3600.0),
                round6(*available),
                round6(available / 3600.0),
                round6(required - available),
                round6(100.0 * (required - available) / available.max(f64::MIN_POSITIVE)),
            ),
            Violation::MaxTime { required, allowed } => write!(
                f,
                "max_time (limits.max_time): the plan lasts {} s, at most {} s are allowed: over by {} s",
                round6(*required),
                round6(*allowed),
                round6(required - allowed)
            ),
            Violation::MaxDepth { leg, reached, allowed } => write!(
                f,
                "max_depth (limits.max_depth): leg {} reaches {} m, at most {} m is allowed: deeper by {} m",
                leg + 1,
                round6(*reached),
                round6(*allowed),
                round6(reached - allowed)
            ),
            Violation::WaterDepth { leg, station, reached, water_depth, clearance } => write!(
                f,
                "water_depth (station {station}): leg {} reaches {} m where the water is {} m deep; with {} m clearance at most {} m: deeper by {} m",
                leg + 1,
                round6(*reached),
                round6(*water_depth),
                round6(*clearance),
                round6(water_depth - clearance),
                round6(reached - (water_depth - clearance))
            ),
        }
    }
}

/// The constraints `plan` breaks. `stations[k]` is (the station leg k goes to or samples at,
/// the station the vehicle is at after leg k); a yo is checked against both its start and its
/// target station.
pub fn check(mission: &Mission, plan: &Plan, legs: &[LegSummary], stations: &[(Option<usize>, Option<usize>)], clearance: f64) -> Vec<Violation> {
    let mut out = Vec::new();
    let total = plan.energy.total();
    if total > mission.limits.battery_energy {
        out.push(Violation::Battery { required: total, available: mission.limits.battery_energy });
    }
    if plan.duration > mission.limits.max_time {
        out.push(Violation::MaxTime { required: plan.duration, allowed: mission.limits.max_time });
    }
    for (k, leg) in legs.iter().enumerate() {
        if leg.deepest > mission.limits.max_depth {
            out.push(Violation::MaxDepth { leg: leg.leg, reached: leg.deepest, allowed: mission.limits.max_depth });
        }
        if leg.kind != "yo" && leg.kind != "spiral" {
            continue;
        }
        // the station before the leg, the station of the leg
        let before = if k == 0 { None } else { stations[k - 1].1 };
        let mut at: Vec<usize> = [before, stations[k].0, stations[k].1].into_iter().flatten().collect();
        at.dedup();
        if leg.kind == "spiral" {
            // a spiral is at one station: the one it is at after the leg
            at = stations[k].1.into_iter().collect();
        }
        for i in at {
            let s = &mission.stations[i];
            if leg.deepest > s.water_depth - clearance {
                out.push(Violation::WaterDepth { leg: leg.leg, station: s.name.clone(), reached: leg.deepest, water_depth: s.water_depth, clearance });
            }
        }
    }
    out
}
