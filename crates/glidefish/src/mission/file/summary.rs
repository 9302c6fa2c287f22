//! What `glidefish mission check` prints of a valid mission: the stations with their local
//! coordinates and the distance from the one before, the legs, the limits, the area. Numbers in
//! the units their keys name (`_m`, `_s`, `_J`, `_deg`).

use super::parse::MissionDocument;
use super::polygon;
use crate::mission::geodesy::to_degrees;
use crate::mission::spec::{GlideChoice, Leg, Mission, SpiralChoice, Target};
use crate::sim::current::Current;

/// A mission, summarised.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Summary {
    pub name: String,
    pub vehicle: String,
    /// `[lat, lon]` of the origin (degrees), if the file gives one.
    pub origin_deg: Option<[f64; 2]>,
    pub start: LocalPoint,
    pub battery_J: f64,
    pub battery_Wh: f64,
    pub max_depth_m: f64,
    pub max_time_s: f64,
    pub sensor_rate_Hz: f64,
    pub depth_bin_m: f64,
    /// "still water", "uniform", "depth profile", "time series", "tide".
    pub current: &'static str,
    /// The velocity (north, east, down; m/s) of a uniform current.
    pub current_velocity_m_s: Option<[f64; 3]>,
    pub stations: Vec<StationSummary>,
    /// The sum of the distances between consecutive stations (m).
    pub station_path_m: f64,
    pub legs: Vec<LegSummary>,
    pub area: Option<AreaSummary>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LocalPoint {
    pub north_m: f64,
    pub east_m: f64,
}

#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StationSummary {
    pub name: String,
    /// As the file gives them (degrees), if it does.
    pub lat_deg: Option<f64>,
    pub lon_deg: Option<f64>,
    pub north_m: f64,
    pub east_m: f64,
    pub water_depth_m: f64,
    pub sampling_depths_m: Vec<f64>,
    /// The horizontal distance from the station before it in the file (m); none for the first.
    pub from_previous_m: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LegSummary {
    /// "swim", "yo", "spiral", "hold".
    pub kind: &'static str,
    /// The station's name, or "north N m, east E m"; none where the leg starts where the vehicle is.
    pub target: Option<String>,
    /// The shallow and deep ends of a yo or spiral (m).
    pub depths_m: Option<[f64; 2]>,
    pub cycles: Option<u32>,
    pub speed_m_s: Option<f64>,
    pub duration_s: Option<f64>,
    /// How the motion is chosen: "planner", "path" or "controls".
    pub choice: Option<&'static str>,
    /// The path given: glide angle (deg) for a yo; curvature, torsion (1/m) for a spiral.
    pub glide_angle_deg: Option<f64>,
    pub curvature_per_m: Option<f64>,
    pub torsion_per_m: Option<f64>,
    /// The controls given (kg, m, deg).
    pub m0_kg: Option<f64>,
    pub r_p1_m: Option<f64>,
    pub tail_deg: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct AreaSummary {
    pub vertices: usize,
    pub area_m2: f64,
    pub horizontal_resolution_m: f64,
    pub vertical_resolution_m: f64,
    pub water_depth_m: f64,
}

fn target_text(m: &Mission, t: &Target) -> String {
    match t {
        Target::Station(i) => m.stations.get(*i).map_or_else(|| format!("station {i}"), |s| s.name.clone()),
        Target::Point(p) => format!("north {} m, east {} m", crate::units::format_number(p.north), crate::units::format_number(p.east)),
    }
}

fn leg_summary(m: &Mission, leg: &Leg) -> LegSummary {
    let mut s = LegSummary { kind: "", target: None, depths_m: None, cycles: None, speed_m_s: None, duration_s: None, choice: None, glide_angle_deg: None, curvature_per_m: None, torsion_per_m: None, m0_kg: None, r_p1_m: None, tail_deg: None };
    match leg {
        Leg::Swim { to, speed } => {
            s.kind = "swim";
            s.target = Some(target_text(m, to));
            s.speed_m_s = *speed;
        }
        Leg::Yo { towards, dive_to, climb_to, cycles, glide } => {
            s.kind = "yo";
            s.target = towards.as_ref().map(|t| target_text(m, t));
            s.depths_m = Some([*climb_to, *dive_to]);
            s.cycles = Some(*cycles);
            match glide {
                GlideChoice::Auto => s.choice = Some("planner"),
                GlideChoice::Path { glide_angle, speed } => {
                    s.choice = Some("path");
                    s.glide_angle_deg = Some(glide_angle.to_degrees());
                    s.speed_m_s = Some(*speed);
                }
                GlideChoice::Controls { m0, r_p1 } => {
                    s.choice = Some("controls");
                    s.m0_kg = Some(*m0);
                    s.r_p1_m = Some(*r_p1);
                }
            }
        }
        Leg::Spiral { at, down_to, up_to, spiral } => {
            s.kind = "spiral";
            s.target = at.as_ref().map(|t| target_text(m, t));
            s.depths_m = Some([*up_to, *down_to]);
            match spiral {
                SpiralChoice::Auto => s.choice = Some("planner"),
                SpiralChoice::Path { curvature, torsion, speed } => {
                    s.choice = Some("path");
                    s.curvature_per_m = Some(*curvature);
                    s.torsion_per_m = Some(*torsion);
                    s.speed_m_s = Some(*speed);
                }
                SpiralChoice::Controls(c) => {
                    s.choice = Some("controls");
                    s.m0_kg = Some(c.m0);
                    s.r_p1_m = Some(c.r_p1);
                    s.tail_deg = Some(c.tail.to_degrees());
                }
            }
        }
        Leg::Hold { duration } => {
            s.kind = "hold";
            s.duration_s = Some(*duration);
        }
    }
    s
}

impl Summary {
    pub fn of(doc: &MissionDocument) -> Summary {
        let m = &doc.mission;
        let stations: Vec<StationSummary> = m
            .stations
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let deg = s.geo.map(to_degrees);
                StationSummary {
                    name: s.name.clone(),
                    lat_deg: deg.map(|d| d.0),
                    lon_deg: deg.map(|d| d.1),
                    north_m: s.position.north,
                    east_m: s.position.east,
                    water_depth_m: s.water_depth,
                    sampling_depths_m: s.sampling_depths.clone(),
                    from_previous_m: (i > 0).then(|| m.stations[i - 1].position.distance(&s.position)),
                }
            })
            .collect();
        let station_path_m = stations.iter().filter_map(|s| s.from_previous_m).sum();
        let (current, current_velocity_m_s) = match &m.current {
            Current::Still => ("still water", None),
            Current::Uniform(v) if v.iter().all(|&x| x == 0.0) => ("still water", Some(*v)),
            Current::Uniform(v) => ("uniform", Some(*v)),
            Current::Profile(_) => ("depth profile", None),
            Current::Series(_) => ("time series", None),
            Current::Tidal(_) => ("tide", None),
        };
        let area = match (&m.area, m.resolution, m.area_water_depth) {
            (Some(a), Some(r), Some(wd)) => Some(AreaSummary { vertices: a.len(), area_m2: polygon::signed_area(a).abs(), horizontal_resolution_m: r.horizontal, vertical_resolution_m: r.vertical, water_depth_m: wd }),
            _ => None,
        };
        Summary {
            name: m.name.clone(),
            vehicle: m.vehicle.clone(),
            origin_deg: m.origin.map(|o| {
                let d = to_degrees(o);
                [d.0, d.1]
            }),
            start: LocalPoint { north_m: m.start.north, east_m: m.start.east },
            battery_J: m.limits.battery_energy,
            battery_Wh: m.limits.battery_energy / 3600.0,
            max_depth_m: m.limits.max_depth,
            max_time_s: m.limits.max_time,
            sensor_rate_Hz: m.sensor.rate,
            depth_bin_m: m.sensor.depth_bin,
            current,
            current_velocity_m_s,
            stations,
            station_path_m,
            legs: m.legs.iter().map(|l| leg_summary(m, l)).collect(),
            area,
        }
    }
}
