//! The nonlinear output-injection observer of §6.3, eqs (6.34)–(6.35), as a state machine:
//!
//! ```text
//! dx̂/dt = f(x̂, u_δ) + H0 (θ_m − h(x̂)),     h(x̂) = θ̂_g + α̂  (the pitch)
//! ```
//!
//! with a constant gain H0 (designed once, e.g. from the filter Riccati equation (6.36) by
//! `crate::sagittal::observer::design`). The observer is generic over the model it runs
//! ([`ObserverModel`]): it is given the model's vector field and output function, the
//! measurements and the time, and returns estimates. It never sees the true state.
//!
//! **Sampling.** Measurements arrive at discrete times t_k. [`OutputObserver::update`] at
//! t_k integrates the observer ODE over [t_{k−1}, t_k] with the new measurement θ_m(t_k) and
//! the command u_{k−1} that was applied over that interval held constant (classical
//! 4th-order Runge–Kutta, sub-steps no longer than `max_step`), and returns x̂(t_k). Using
//! the newest measurement over the whole past interval avoids a one-sample delay in the
//! innovation; it is causal, because x̂(t_k) is produced only once θ_m(t_k) is known.

use crate::glide::ControlError;
use crate::real::math;

/// The model an observer runs: a vector field with a scalar input and a scalar output.
pub trait ObserverModel<const N: usize> {
    /// dx/dt at state `x` with input `u`.
    fn field(&self, x: &[f64; N], u: f64) -> [f64; N];
    /// The measured output h(x).
    fn output(&self, x: &[f64; N]) -> f64;
}

/// The observer (6.34)–(6.35) with a constant output-injection gain.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputObserver<M, const N: usize> {
    model: M,
    gain: [f64; N],
    x0: [f64; N],
    x: [f64; N],
    t: Option<f64>,
    max_step: f64,
}

impl<M: ObserverModel<N>, const N: usize> OutputObserver<M, N> {
    /// An observer of `model` with gain H0 = `gain`, initial estimate `x0` and RK4 sub-steps
    /// no longer than `max_step` (s).
    pub fn new(model: M, gain: [f64; N], x0: [f64; N], max_step: f64) -> Result<Self, ControlError> {
        if let Some(&g) = gain.iter().find(|g| !g.is_finite()) {
            return Err(ControlError::InvalidSetting { field: "observer gain", value: g, allowed: "must be finite" });
        }
        if let Some(&v) = x0.iter().find(|v| !v.is_finite()) {
            return Err(ControlError::InvalidSetting { field: "observer initial estimate", value: v, allowed: "must be finite" });
        }
        if !(max_step > 0.0 && max_step.is_finite()) {
            return Err(ControlError::InvalidSetting { field: "observer max_step", value: max_step, allowed: "must be positive and finite (s)" });
        }
        Ok(OutputObserver { model, gain, x0, x: x0, t: None, max_step })
    }

    /// The current estimate x̂.
    pub fn estimate(&self) -> [f64; N] {
        self.x
    }

    /// The time of the last update (s), if any.
    pub fn time(&self) -> Option<f64> {
        self.t
    }

    /// The gain H0.
    pub fn gain(&self) -> [f64; N] {
        self.gain
    }

    /// Back to the initial estimate, no time yet.
    pub fn reset(&mut self) {
        self.x = self.x0;
        self.t = None;
    }

    fn rate(&self, x: &[f64; N], u: f64, y: f64) -> [f64; N] {
        let mut d = self.model.field(x, u);
        let innov = y - self.model.output(x);
        for (di, hi) in d.iter_mut().zip(self.gain.iter()) {
            *di += hi * innov;
        }
        d
    }

    /// Take the measurement `measured` (the model's output, e.g. pitch in rad) at time `t`
    /// (s), with `u_applied` the input that acted since the previous update, and return the
    /// estimate at `t`. The first call only fixes the time origin and returns the initial
    /// estimate. A time earlier than the previous one, or a non-finite value, is an error
    /// and leaves the observer unchanged.
    pub fn update(&mut self, t: f64, measured: f64, u_applied: f64) -> Result<[f64; N], ControlError> {
        if !t.is_finite() {
            return Err(ControlError::InvalidSetting { field: "observer time", value: t, allowed: "must be finite (s)" });
        }
        if !(measured.is_finite() && u_applied.is_finite()) {
            let v = if measured.is_finite() { u_applied } else { measured };
            return Err(ControlError::InvalidSetting { field: "observer measurement/input", value: v, allowed: "must be finite" });
        }
        let Some(t0) = self.t else {
            self.t = Some(t);
            return Ok(self.x);
        };
        if t < t0 {
            return Err(ControlError::InvalidSetting { field: "observer time", value: t, allowed: "must not decrease between updates" });
        }
        let span = t - t0;
        let n = math::ceil(span / self.max_step).max(1.0) as usize;
        let h = span / n as f64;
        let mut x = self.x;
        if span > 0.0 {
            for _ in 0..n {
                let k1 = self.rate(&x, u_applied, measured);
                let k2 = self.rate(&axpy(&x, 0.5 * h, &k1), u_applied, measured);
                let k3 = self.rate(&axpy(&x, 0.5 * h, &k2), u_applied, measured);
                let k4 = self.rate(&axpy(&x, h, &k3), u_applied, measured);
                for i in 0..N {
                    x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
        }
        if let Some(&v) = x.iter().find(|v| !v.is_finite()) {
            return Err(ControlError::InvalidSetting { field: "observer estimate", value: v, allowed: "diverged (non-finite): reduce max_step or the gain" });
        }
        self.x = x;
        self.t = Some(t);
        Ok(x)
    }
}

fn axpy<const N: usize>(x: &[f64; N], a: f64, d: &[f64; N]) -> [f64; N] {
    let mut out = *x;
    for i in 0..N {
        out[i] += a * d[i];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ẋ = −x + u, y = x: with gain h the error decays like exp(−(1+h)t).
    struct Scalar1;
    impl ObserverModel<1> for Scalar1 {
        fn field(&self, x: &[f64; 1], u: f64) -> [f64; 1] {
            [-x[0] + u]
        }
        fn output(&self, x: &[f64; 1]) -> f64 {
            x[0]
        }
    }

    #[test]
    fn error_decays_at_the_designed_rate() {
        // true state x ≡ 1 with u = 1 (an equilibrium); estimate starts at 0; gain 3.
        let mut o = OutputObserver::new(Scalar1, [3.0], [0.0], 1e-3).unwrap();
        assert_eq!(o.update(0.0, 1.0, 1.0).unwrap(), [0.0]);
        let x = o.update(1.0, 1.0, 1.0).unwrap();
        // x̂' = −x̂ + 1 + 3(1 − x̂) → 1 − x̂ = exp(−4t)
        // RK4 global error ≈ t·(λh)⁴/120 ≈ 2e-12 for λ = 4, h = 1e-3
        assert!((1.0 - x[0] - libm::exp(-4.0)).abs() < 1e-10, "{}", x[0]);
        assert!(o.update(0.5, 1.0, 1.0).is_err());
        assert!(o.update(2.0, f64::NAN, 1.0).is_err());
        assert_eq!(o.estimate(), x);
        o.reset();
        assert_eq!(o.estimate(), [0.0]);
        assert!(OutputObserver::new(Scalar1, [f64::INFINITY], [0.0], 1e-3).is_err());
        assert!(OutputObserver::new(Scalar1, [1.0], [0.0], 0.0).is_err());
    }
}
