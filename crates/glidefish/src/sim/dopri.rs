//! Dormand–Prince 5(4) with error control and dense output, on fixed-size vectors.
//!
//! The tableau, the error estimator, the PI step-size controller and the 4th-order
//! continuous extension follow Hairer, Nørsett & Wanner, *Solving ODEs I* (the `DOPRI5`
//! code). It lives in-crate because the maintained Rust ODE crates either pin another
//! nalgebra (ode_solvers: 0.34, which would duplicate `SVector` in our tree) or bring a much
//! larger dependency tree for implicit methods we do not need here (diffsol); on stack
//! vectors it allocates nothing per step. It is tested against closed-form solutions in
//! this file and in `tests/integrator.rs`.

use nalgebra::SVector;

/// Tolerances and limits of the integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DopriOptions {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Initial step (s); `None` picks one (Hairer's `HINIT`).
    pub h_init: Option<f64>,
    /// Largest step (s).
    pub h_max: f64,
    /// Most accepted + rejected steps before giving up.
    pub max_steps: u64,
}

impl Default for DopriOptions {
    fn default() -> Self {
        DopriOptions { rtol: 1e-8, atol: 1e-10, h_init: None, h_max: f64::INFINITY, max_steps: 10_000_000 }
    }
}

/// Counters of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DopriStats {
    pub accepted: u64,
    pub rejected: u64,
    pub evaluations: u64,
}

/// Why an integration stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DopriError {
    #[error("the state became non-finite at t = {t} s (last finite state: {state:?})")]
    NonFinite { t: f64, state: Vec<f64> },
    #[error("step size underflow at t = {t} s (h = {h:e} s): the solution varies too fast to follow at rtol {rtol:e}, atol {atol:e}; state: {state:?}")]
    StepSizeUnderflow { t: f64, h: f64, rtol: f64, atol: f64, state: Vec<f64> },
    #[error("more than {max_steps} steps before t = {t} s; state: {state:?}")]
    TooManySteps { t: f64, max_steps: u64, state: Vec<f64> },
    #[error("invalid integrator options: {0}")]
    InvalidOptions(String),
}

// Dormand–Prince coefficients.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// Step-size controller (Hairer's defaults).
const SAFE: f64 = 0.9;
const FAC_MIN: f64 = 0.2; // largest decrease 1/5
const FAC_MAX: f64 = 10.0; // largest increase
const BETA: f64 = 0.04; // PI stabilisation
const EXPO1: f64 = 0.2 - BETA * 0.75;

/// A Dormand–Prince integrator positioned at (t, y), advancing one accepted step at a time.
///
/// ```
/// use glidefish::sim::dopri::{Dopri5, DopriOptions};
/// use nalgebra::SVector;
/// // y' = -y, y(0) = 1
/// let f = |_t: f64, y: &SVector<f64, 1>| -y;
/// let mut s = Dopri5::new(&f, 0.0, SVector::from([1.0]), DopriOptions::default()).unwrap();
/// while s.t() < 1.0 { s.step(&f, 1.0).unwrap(); }
/// assert!((s.y()[0] - (-1.0f64).exp()).abs() < 1e-8);
/// ```
#[derive(Debug, Clone)]
pub struct Dopri5<const N: usize> {
    opts: DopriOptions,
    t: f64,
    y: SVector<f64, N>,
    k1: SVector<f64, N>,
    h: f64,
    fac_old: f64,
    last_rejected: bool,
    // Dense output of the last accepted step [t_old, t].
    t_old: f64,
    h_old: f64,
    rcont: [SVector<f64, N>; 5],
    pub stats: DopriStats,
}

fn rms_norm<const N: usize>(e: &SVector<f64, N>, y0: &SVector<f64, N>, y1: &SVector<f64, N>, o: &DopriOptions) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let sk = o.atol + o.rtol * y0[i].abs().max(y1[i].abs());
        let r = e[i] / sk;
        s += r * r;
    }
    (s / N as f64).sqrt()
}

fn all_finite<const N: usize>(y: &SVector<f64, N>) -> bool {
    y.iter().all(|v| v.is_finite())
}

impl<const N: usize> Dopri5<N> {
    /// Start at (t0, y0).
    pub fn new<F>(f: &F, t0: f64, y0: SVector<f64, N>, opts: DopriOptions) -> Result<Self, DopriError>
    where
        F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        if !(opts.rtol > 0.0 && opts.rtol.is_finite()) || !(opts.atol > 0.0 && opts.atol.is_finite()) {
            return Err(DopriError::InvalidOptions(format!(
                "rtol and atol must be positive and finite (got rtol = {}, atol = {})",
                opts.rtol, opts.atol
            )));
        }
        if opts.rtol < 1e-14 {
            return Err(DopriError::InvalidOptions(format!("rtol = {:e} is below what f64 arithmetic can deliver (use ≥ 1e-14)", opts.rtol)));
        }
        if !(opts.h_max > 0.0) {
            return Err(DopriError::InvalidOptions(format!("h_max must be positive (got {})", opts.h_max)));
        }
        if !all_finite(&y0) || !t0.is_finite() {
            return Err(DopriError::NonFinite { t: t0, state: y0.iter().copied().collect() });
        }
        let k1 = f(t0, &y0);
        let mut s = Dopri5 {
            opts,
            t: t0,
            y: y0,
            k1,
            h: 0.0,
            fac_old: 1e-4,
            last_rejected: false,
            t_old: t0,
            h_old: 0.0,
            rcont: [y0; 5],
            stats: DopriStats { evaluations: 1, ..Default::default() },
        };
        if !all_finite(&k1) {
            return Err(DopriError::NonFinite { t: t0, state: y0.iter().copied().collect() });
        }
        s.h = match opts.h_init {
            Some(h) if h > 0.0 => h.min(opts.h_max),
            _ => s.initial_step(f),
        };
        Ok(s)
    }

    /// Hairer's starting step heuristic (HINIT).
    fn initial_step<F>(&mut self, f: &F) -> f64
    where
        F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        let o = self.opts;
        let mut dnf = 0.0;
        let mut dny = 0.0;
        for i in 0..N {
            let sk = o.atol + o.rtol * self.y[i].abs();
            dnf += (self.k1[i] / sk).powi(2);
            dny += (self.y[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 { 1e-6 } else { (dny / dnf).sqrt() * 0.01 };
        h = h.min(o.h_max);
        let y1 = self.y + self.k1 * h;
        let f1 = f(self.t + h, &y1);
        self.stats.evaluations += 1;
        let mut der2 = 0.0;
        for i in 0..N {
            let sk = o.atol + o.rtol * self.y[i].abs();
            der2 += ((f1[i] - self.k1[i]) / sk).powi(2);
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 { (h * 1e-3).max(1e-6) } else { (0.01 / der12).powf(0.2) };
        let h = (100.0 * h).min(h1).min(o.h_max);
        if h.is_finite() && h > 0.0 {
            h
        } else {
            1e-6
        }
    }

    pub fn t(&self) -> f64 {
        self.t
    }
    pub fn y(&self) -> &SVector<f64, N> {
        &self.y
    }
    /// Derivative at the current point (FSAL stage).
    pub fn dy(&self) -> &SVector<f64, N> {
        &self.k1
    }
    /// The step size the next step will try.
    pub fn next_step_size(&self) -> f64 {
        self.h
    }
    /// Start of the last accepted step.
    pub fn t_previous(&self) -> f64 {
        self.t_old
    }

    /// Dense output (4th order) anywhere in the last accepted step [t_previous, t].
    pub fn dense(&self, t: f64) -> SVector<f64, N> {
        if self.h_old == 0.0 {
            return self.y;
        }
        let th = (t - self.t_old) / self.h_old;
        let th1 = 1.0 - th;
        let r = &self.rcont;
        r[0] + (r[1] + (r[2] + (r[3] + r[4] * th1) * th) * th1) * th
    }

    /// Modify the current state and its derivative in place, e.g. to project a quaternion
    /// back to unit length. The caller must keep `dy` equal to f(t, y): for a projection
    /// that leaves f invariant up to a known scaling, adjust `dy` accordingly instead of
    /// paying for a new evaluation.
    pub fn project(&mut self, p: impl FnOnce(&mut SVector<f64, N>, &mut SVector<f64, N>)) {
        p(&mut self.y, &mut self.k1);
    }

    /// Advance by one accepted step, never beyond `t_limit`. Returns the new time.
    pub fn step<F>(&mut self, f: &F, t_limit: f64) -> Result<f64, DopriError>
    where
        F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        let o = self.opts;
        loop {
            if self.stats.accepted + self.stats.rejected >= o.max_steps {
                return Err(DopriError::TooManySteps { t: self.t, max_steps: o.max_steps, state: self.y.iter().copied().collect() });
            }
            let mut h = self.h.min(o.h_max);
            let mut last = false;
            if self.t + h * 1.01 >= t_limit {
                h = t_limit - self.t;
                last = true;
            }
            if h <= 0.0 {
                return Ok(self.t);
            }
            if h < 1e-14 * self.t.abs().max(1.0) && !last {
                return Err(DopriError::StepSizeUnderflow {
                    t: self.t,
                    h,
                    rtol: o.rtol,
                    atol: o.atol,
                    state: self.y.iter().copied().collect(),
                });
            }
            let (t, y, k1) = (self.t, self.y, self.k1);
            let k2 = f(t + C2 * h, &(y + k1 * (A21 * h)));
            let k3 = f(t + C3 * h, &(y + (k1 * A31 + k2 * A32) * h));
            let k4 = f(t + C4 * h, &(y + (k1 * A41 + k2 * A42 + k3 * A43) * h));
            let k5 = f(t + C5 * h, &(y + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h));
            let y6 = y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h;
            let k6 = f(t + h, &y6);
            let y_new = y + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * h;
            let k7 = f(t + h, &y_new);
            self.stats.evaluations += 6;
            let e = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
            let err = if all_finite(&y_new) && all_finite(&k7) { rms_norm(&e, &y, &y_new, &o) } else { f64::INFINITY };
            if err.is_nan() || err == f64::INFINITY {
                // A stage left the finite numbers: shrink hard and retry; if the step cannot
                // shrink any further this becomes an underflow with the last finite state.
                self.stats.rejected += 1;
                self.h = h * FAC_MIN;
                self.last_rejected = true;
                if self.h < 1e-14 * self.t.abs().max(1.0) {
                    return Err(DopriError::NonFinite { t: self.t, state: self.y.iter().copied().collect() });
                }
                continue;
            }
            let fac11 = err.powf(EXPO1);
            let fac = (fac11 / self.fac_old.powf(BETA) / SAFE).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
            if err <= 1.0 {
                // accepted
                self.fac_old = err.max(1e-4);
                self.stats.accepted += 1;
                let ydiff = y_new - y;
                let bspl = k1 * h - ydiff;
                self.rcont = [
                    y,
                    ydiff,
                    bspl,
                    ydiff - k7 * h - bspl,
                    (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h,
                ];
                self.t_old = t;
                self.h_old = h;
                self.t = if last { t_limit } else { t + h };
                self.y = y_new;
                self.k1 = k7;
                let mut h_new = h / fac;
                if self.last_rejected {
                    h_new = h_new.min(h);
                }
                self.last_rejected = false;
                if !last || h_new > self.h {
                    self.h = h_new.min(o.h_max);
                }
                return Ok(self.t);
            } else {
                self.stats.rejected += 1;
                self.last_rejected = true;
                self.h = h / (1.0 / FAC_MIN).min(fac11 / SAFE);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_oscillator_matches_closed_form_and_dense_output() {
        let f = |_t: f64, y: &SVector<f64, 2>| SVector::from([y[1], -y[0]]);
        let o = DopriOptions { rtol: 1e-10, atol: 1e-12, ..Default::default() };
        let mut s = Dopri5::new(&f, 0.0, SVector::from([1.0, 0.0]), o).unwrap();
        let mut worst_dense: f64 = 0.0;
        while s.t() < 20.0 {
            s.step(&f, 20.0).unwrap();
            let tm = 0.5 * (s.t_previous() + s.t());
            let d = s.dense(tm);
            worst_dense = worst_dense.max((d[0] - tm.cos()).abs());
        }
        assert_eq!(s.t(), 20.0);
        assert!((s.y()[0] - 20f64.cos()).abs() < 1e-8, "{}", s.y()[0] - 20f64.cos());
        assert!(worst_dense < 1e-8, "dense output error {worst_dense}");
    }

    #[test]
    fn blow_up_is_reported_with_time() {
        // y' = y², y(0) = 1 blows up at t = 1.
        let f = |_t: f64, y: &SVector<f64, 1>| SVector::from([y[0] * y[0]]);
        let mut s = Dopri5::new(&f, 0.0, SVector::from([1.0]), DopriOptions::default()).unwrap();
        let err = loop {
            match s.step(&f, 2.0) {
                Ok(_) => continue,
                Err(e) => break e,
            }
        };
        match err {
            DopriError::StepSizeUnderflow { t, .. } | DopriError::NonFinite { t, .. } => {
                assert!((t - 1.0).abs() < 1e-3, "t = {t}")
            }
            e => panic!("unexpected {e}"),
        }
    }

    #[test]
    fn rejects_bad_tolerances() {
        let f = |_t: f64, y: &SVector<f64, 1>| -y;
        let o = DopriOptions { rtol: -1.0, ..Default::default() };
        assert!(matches!(Dopri5::new(&f, 0.0, SVector::from([1.0]), o), Err(DopriError::InvalidOptions(_))));
    }
}
