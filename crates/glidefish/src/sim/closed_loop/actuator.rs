//! An actuator over one sample period, in closed form.
//!
//! The open-loop simulator integrates each lagged actuator as a state,
//! ẋ = clamp((u − x)/τ, ±r) (first-order lag τ with rate limit r). In the closed loop the
//! command u is held constant over a sample period (zero-order hold), and then that ODE has
//! an exact solution: from x₀ with d = u − x₀,
//!
//! * if |d|/τ ≤ r the lag is never rate-limited: x(t) = u − d·e^{−t/τ};
//! * otherwise x first slews at the rate limit, x(t) = x₀ + r·sgn(d)·t, until the remaining
//!   distance is r·τ (at t_r = (|d| − r·τ)/r), and then decays exponentially:
//!   x(t) = u − sgn(d)·r·τ·e^{−(t − t_r)/τ}.
//!
//! So the plant integrated between samples has the model's 13 states only: the servo's 10 ms
//! lag, which would make the integrator take steps of a few ms, costs nothing.

use crate::vehicle::Actuator;

/// One actuator's motion over a hold period: where it started, what it was commanded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold {
    /// The command held over the period (clamped into the actuator's range).
    pub command: f64,
    start: f64,
    tau: f64,
    rate: f64,
}

impl Hold {
    /// The actuator `a` starting the period at `start`, commanded `command` (clamped).
    pub fn new(a: &Actuator, start: f64, command: f64) -> Self {
        Hold { command: a.clamp(command), start, tau: a.time_constant, rate: a.rate_limit }
    }

    /// Its value `dt` seconds (≥ 0) into the period.
    #[inline]
    pub fn at(&self, dt: f64) -> f64 {
        if !(self.tau > 0.0) {
            return self.command;
        }
        let d = self.command - self.start;
        if d == 0.0 {
            // at rest on its command (the buoyancy and mass actuators of a steady glide)
            return self.command;
        }
        let slew_distance = self.rate * self.tau;
        if d.abs() <= slew_distance {
            // x₀ + d·(1 − e^{−t/τ}), by expm1: exactly x₀ at t = 0
            return self.start - d * (-dt / self.tau).exp_m1();
        }
        let t_r = (d.abs() - slew_distance) / self.rate;
        if dt <= t_r {
            self.start + self.rate * d.signum() * dt
        } else {
            self.command - d.signum() * slew_distance * (-(dt - t_r) / self.tau).exp()
        }
    }

    /// The instant (s into the period) where the slew ends and the exponential begins: a
    /// kink in the actuator's path, where the integrator should stop. `None` when there is
    /// no kink inside (0, `length`).
    pub fn kink(&self, length: f64) -> Option<f64> {
        if !(self.tau > 0.0) {
            return None;
        }
        let d = (self.command - self.start).abs();
        let slew_distance = self.rate * self.tau;
        if d <= slew_distance {
            return None;
        }
        let t_r = (d - slew_distance) / self.rate;
        (t_r > 0.0 && t_r < length).then_some(t_r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::dopri::{Dopri5, DopriOptions};
    use nalgebra::SVector;

    /// The closed form equals the open-loop simulator's actuator ODE, integrated tightly.
    #[test]
    fn closed_form_matches_the_ode() {
        let a = Actuator { min: -1.0, max: 1.0, rate_limit: 4.0, time_constant: 0.05 };
        for &(x0, u) in &[(0.0, 0.1), (0.0, 0.9), (0.5, -0.8), (0.3, 0.3), (-0.2, 5.0)] {
            let h = Hold::new(&a, x0, u);
            let c = h.command;
            let f = |_t: f64, y: &SVector<f64, 1>| SVector::<f64, 1>::new(((c - y[0]) / a.time_constant).clamp(-a.rate_limit, a.rate_limit));
            let opts = DopriOptions { rtol: 1e-12, atol: 1e-14, ..Default::default() };
            let mut s = Dopri5::new(&f, 0.0, SVector::<f64, 1>::new(x0), opts).unwrap();
            let mut stops: Vec<f64> = h.kink(0.5).into_iter().collect();
            stops.push(0.5);
            for t_end in stops {
                while s.t() < t_end {
                    s.step(&f, t_end).unwrap();
                    let err = (s.y()[0] - h.at(s.t())).abs();
                    assert!(err < 1e-10, "x0 {x0} u {u}: t {} ode {} closed form {}", s.t(), s.y()[0], h.at(s.t()));
                }
            }
        }
    }

    #[test]
    fn ideal_actuator_jumps_and_range_clamps() {
        let ideal = Actuator { min: -0.5, max: 0.5, rate_limit: f64::INFINITY, time_constant: 0.0 };
        let h = Hold::new(&ideal, 0.0, 2.0);
        assert_eq!(h.at(0.0), 0.5);
        assert_eq!(h.kink(1.0), None);
        let lag = Actuator { min: -0.5, max: 0.5, rate_limit: f64::INFINITY, time_constant: 0.1 };
        let h = Hold::new(&lag, 0.0, 0.4);
        assert_eq!(h.kink(1.0), None);
        assert!((h.at(0.1) - 0.4 * (1.0 - (-1.0f64).exp())).abs() < 1e-15);
    }
}
