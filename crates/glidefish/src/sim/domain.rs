//! Where the hydrodynamic model of §3.2 can be trusted, and a monitor that notes when a run
//! leaves it: the angle of attack beyond the range the coefficients were fitted on, a speed
//! near zero (the loads (3.9)–(3.14) scale with V² and α, β lose their meaning), a depth
//! beyond the vehicle's rating when one is known. The monitor only records; a front end
//! prints its [`Excursion`]s as warnings.
//!
//! The dissertation does not print the α range of its CFD runs (§3.2.2: drag quadratic and
//! lift and pitch moment linear in α, fitted to Fluent runs "with different angles of
//! attack"); fits of this form hold below stall, taken here as |α| ≤ 15°
//! ([`ASSUMED_FITTED_ALPHA`]). A vehicle file that knows better says so in its `[limits]`
//! table (`fitted_alpha_max`, and `depth_rating`), which [`ModelDomain::of`] reads.

use super::Sample;
use crate::dynamics::derived;
use crate::vehicle::Vehicle;

/// The |α| up to which the coefficients are taken to hold (rad): 15°, an assumption (module text).
pub const ASSUMED_FITTED_ALPHA: f64 = 15.0 * std::f64::consts::PI / 180.0;

/// Below this speed (m/s) the hydrodynamic loads are negligible and α, β undefined.
pub const LOW_SPEED: f64 = 0.02;

/// The domain of the hydrodynamic model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelDomain {
    /// Largest |α| the coefficients were fitted for (rad), if known; `None`: the assumption
    /// [`ASSUMED_FITTED_ALPHA`] ([`ModelDomain::alpha_max`]).
    pub fitted_alpha_max: Option<f64>,
    /// Smallest speed the model is used at (m/s).
    pub speed_min: f64,
    /// The vehicle's depth rating (m, positive down), if known.
    pub depth_rating: Option<f64>,
}

impl Default for ModelDomain {
    fn default() -> Self {
        ModelDomain { fitted_alpha_max: None, speed_min: LOW_SPEED, depth_rating: None }
    }
}

impl ModelDomain {
    /// The domain of `vehicle`: its `[limits]` (depth rating, fitted α range) where the file
    /// gives them, the assumptions of [`Default`] otherwise.
    pub fn of(vehicle: &Vehicle) -> Self {
        let l = &vehicle.limits;
        ModelDomain { fitted_alpha_max: l.fitted_alpha_max, depth_rating: l.depth_rating, ..ModelDomain::default() }
    }

    /// The |α| limit watched (rad): the fitted range if known, else the assumption.
    pub fn alpha_max(&self) -> f64 {
        self.fitted_alpha_max.unwrap_or(ASSUMED_FITTED_ALPHA)
    }
}

/// What left the domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Leaves {
    AngleOfAttack,
    LowSpeed,
    Depth,
}

/// One way a run left the domain: when first, how far at worst, for how many samples.
/// Serialized with the unit in the keys: `limit_deg`/`worst_deg` (α), `limit_m_s`/`worst_m_s`
/// (speed), `limit_m`/`worst_m` (depth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Excursion {
    pub leaves: Leaves,
    /// The limit crossed (rad for α, m/s for the speed, m for the depth).
    pub limit: f64,
    /// First sample outside (s).
    pub first_t_s: f64,
    /// The worst value (|α| in rad, the lowest speed in m/s, the greatest depth in m) and its time (s).
    pub worst: f64,
    pub worst_t_s: f64,
    /// Samples outside the domain.
    pub samples: u64,
    /// Whether the limit is an assumption (α without the vehicle's `fitted_alpha_max`).
    pub assumed: bool,
}

impl std::fmt::Display for Excursion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (what, worst, limit, why) = match self.leaves {
            Leaves::AngleOfAttack => (
                "angle of attack |α|",
                format!("{:.1}°", self.worst.to_degrees()),
                format!("{:.1}°", self.limit.to_degrees()),
                if self.assumed {
                    "the hydrodynamic coefficients are fitted for smaller angles (assumed range; §3.2.2 does not print it, a vehicle file may give it as [limits] fitted_alpha_max)"
                } else {
                    "the hydrodynamic coefficients are fitted for smaller angles (the vehicle file's [limits] fitted_alpha_max)"
                },
            ),
            Leaves::LowSpeed => (
                "speed V",
                format!("{:.4} m/s", self.worst),
                format!("{} m/s", self.limit),
                "near V = 0 the hydrodynamic loads vanish and α, β are undefined",
            ),
            Leaves::Depth => ("depth", format!("{:.2} m", self.worst), format!("{} m", self.limit), "beyond the vehicle's depth rating"),
        };
        let beyond = if self.leaves == Leaves::LowSpeed { "below" } else { "beyond" };
        write!(
            f,
            "{what} {beyond} {limit} from t = {:.2} s ({} samples; worst {worst} at t = {:.2} s): {why}",
            self.first_t_s, self.samples, self.worst_t_s
        )
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for Excursion {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let (unit, k) = match self.leaves {
            Leaves::AngleOfAttack => ("deg", 1f64.to_degrees()),
            Leaves::LowSpeed => ("m_s", 1.0),
            Leaves::Depth => ("m", 1.0),
        };
        let mut m = s.serialize_map(Some(7))?;
        m.serialize_entry("leaves", &self.leaves)?;
        m.serialize_entry(&format!("limit_{unit}"), &(self.limit * k))?;
        m.serialize_entry("first_t_s", &self.first_t_s)?;
        m.serialize_entry(&format!("worst_{unit}"), &(self.worst * k))?;
        m.serialize_entry("worst_t_s", &self.worst_t_s)?;
        m.serialize_entry("samples", &self.samples)?;
        m.serialize_entry("limit_assumed", &self.assumed)?;
        m.end()
    }
}

/// Watches samples for [`ModelDomain`] excursions.
#[derive(Debug, Clone, PartialEq)]
pub struct DomainMonitor {
    pub domain: ModelDomain,
    found: [Option<Excursion>; 3],
}

impl DomainMonitor {
    pub fn new(domain: ModelDomain) -> Self {
        DomainMonitor { domain, found: [None; 3] }
    }

    /// Look at one sample.
    pub fn observe(&mut self, s: &Sample) {
        let d = derived(&s.state);
        let depth = s.state[2];
        let checks = [
            (Leaves::AngleOfAttack, self.domain.alpha_max(), d.alpha.abs(), d.speed >= self.domain.speed_min && d.alpha.abs() > self.domain.alpha_max(), true, self.domain.fitted_alpha_max.is_none()),
            (Leaves::LowSpeed, self.domain.speed_min, d.speed, d.speed < self.domain.speed_min, false, false),
            (Leaves::Depth, self.domain.depth_rating.unwrap_or(f64::INFINITY), depth, self.domain.depth_rating.is_some_and(|r| depth > r), true, false),
        ];
        for (k, (leaves, limit, value, outside, larger_is_worse, assumed)) in checks.into_iter().enumerate() {
            if !outside {
                continue;
            }
            let e = self.found[k].get_or_insert(Excursion { leaves, limit, first_t_s: s.t, worst: value, worst_t_s: s.t, samples: 0, assumed });
            e.samples += 1;
            if (larger_is_worse && value > e.worst) || (!larger_is_worse && value < e.worst) {
                e.worst = value;
                e.worst_t_s = s.t;
            }
        }
    }

    /// The excursions seen so far, in the order α, speed, depth.
    pub fn excursions(&self) -> Vec<Excursion> {
        self.found.iter().flatten().copied().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::Controls;
    use crate::sim::InitialState;

    fn sample(t: f64, v: [f64; 3], z: f64) -> Sample {
        let mut init = InitialState::dissertation_spiral_start();
        init.velocity = v;
        init.position[2] = z;
        let c = Controls::new(0.03, 0.005, 0.0);
        Sample { t, state: init.to_state(), controls: c, commanded: c }
    }

    #[test]
    fn the_monitor_records_first_worst_and_count() {
        let mut m = DomainMonitor::new(ModelDomain { depth_rating: Some(10.0), ..ModelDomain::default() });
        // level attitude only matters for the depth; α = atan(v3/v1)
        m.observe(&sample(0.0, [0.3, 0.0, 0.0], 0.0));
        assert!(m.excursions().is_empty());
        m.observe(&sample(1.0, [0.3, 0.0, 0.3 * 20f64.to_radians().tan()], 11.0));
        m.observe(&sample(2.0, [0.3, 0.0, 0.3 * 40f64.to_radians().tan()], 12.0));
        m.observe(&sample(3.0, [0.001, 0.0, 0.0], 9.0));
        let e = m.excursions();
        assert_eq!(e.len(), 3);
        assert_eq!((e[0].leaves, e[0].first_t_s, e[0].worst_t_s, e[0].samples), (Leaves::AngleOfAttack, 1.0, 2.0, 2));
        // atan of the tangent: exact to rounding (1e-12 rad)
        assert!((e[0].worst - 40f64.to_radians()).abs() < 1e-12);
        assert_eq!((e[1].leaves, e[1].samples, e[1].worst), (Leaves::LowSpeed, 1, 0.001));
        assert_eq!((e[2].leaves, e[2].worst, e[2].samples), (Leaves::Depth, 12.0, 2));
        assert!(e[0].to_string().starts_with("angle of attack |α| beyond 15.0° from t = 1.00 s (2 samples; worst 40.0° at t = 2.00 s)"), "{}", e[0]);
        assert!(e[0].assumed && e[0].to_string().contains("assumed range"), "{}", e[0]);
    }

    #[test]
    fn the_vehicle_limits_set_the_domain() {
        let mut v = crate::vehicle::builtin::load("grace").unwrap();
        assert_eq!(ModelDomain::of(&v), ModelDomain::default());
        v.limits = crate::vehicle::OperatingLimits { depth_rating: Some(5.0), fitted_alpha_max: Some(25f64.to_radians()) };
        let d = ModelDomain::of(&v);
        assert_eq!((d.depth_rating, d.alpha_max(), d.fitted_alpha_max.is_some()), (Some(5.0), 25f64.to_radians(), true));
        let mut m = DomainMonitor::new(d);
        // α = 20°: inside the vehicle's 25°, outside the assumed 15°
        m.observe(&sample(1.0, [0.3, 0.0, 0.3 * 20f64.to_radians().tan()], 6.0));
        let e = m.excursions();
        assert_eq!(e.iter().map(|e| e.leaves).collect::<Vec<_>>(), [Leaves::Depth]);
        assert!(e[0].to_string().contains("depth beyond 5 m"), "{}", e[0]);
    }
}
