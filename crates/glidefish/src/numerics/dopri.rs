//! Dormand–Prince 5(4) with error control and dense output, on fixed-size vectors.
//!
//! The tableau, the error estimator, the PI step-size controller and the 4th-order
//! continuous extension follow Hairer, Nørsett & Wanner, *Solving ODEs I* (the `DOPRI5`
//! code). It lives in-crate because the maintained Rust ODE crates either pin another
//! nalgebra (ode_solvers: 0.34, which would duplicate `SVector` in our tree) or bring a much
//! larger dependency tree for implicit methods we do not need here (diffsol); on stack
//! vectors it allocates nothing per step. It is tested against closed-form solutions in
//! this file and in `tests/integrator.rs`.
//!
//! Cost. An ensemble of basin trajectories spends most of its time in the vector field, and
//! the step is written so that the rest stays small (`examples/integrator_overhead.rs`
//! measures the split): the stage sums are whole-vector operations with the coefficients
//! pre-multiplied by h; the error norm uses weights computed before the last stage, so no
//! division or square root lies between the last evaluation and the next step; the PI
//! controller works in logarithms (one `ln`, one `exp` per step); a projection of the
//! accepted state ([`Dopri5::step_projected`]) is applied inside the step; and on x86-64
//! with AVX2 the step runs from a copy compiled for AVX2. None of these changes the method:
//! the same tableau, error estimate, controller and continuous extension, and the AVX2 and
//! baseline copies give the same bits.

use nalgebra::SVector;

/// Tolerances and limits of the integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DopriOptions {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Initial step (s); `None` picks one (Hairer's `HINIT`).
    pub h_init: Option<f64>,
    /// Largest step (s).
    pub h_max: f64,
    /// Most accepted + rejected steps before giving up: 1 to [`MAX_STEPS`]. The steps are
    /// also watched in windows of max_steps / 100 (at least [`MIN_WINDOW`]): when
    /// [`COLLAPSE_WINDOWS`] windows in a row each advanced time more slowly than the one
    /// before, and so little that at that rate the remaining steps cannot reach the end of
    /// the step call's interval, the integration stops there
    /// ([`DopriError::StepSizeCollapse`]) instead of spending the whole budget.
    pub max_steps: u64,
}

/// The largest `max_steps`.
pub const MAX_STEPS: u64 = 1_000_000_000;
/// The smallest window of the step-size collapse test.
pub const MIN_WINDOW: u64 = 1_000;
/// Consecutive slowing windows that make a step-size collapse.
pub const COLLAPSE_WINDOWS: u32 = 3;

impl Default for DopriOptions {
    fn default() -> Self {
        DopriOptions { rtol: 1e-8, atol: 1e-10, h_init: None, h_max: f64::INFINITY, max_steps: 10_000_000 }
    }
}

/// Counters of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DopriStats {
    pub accepted: u64,
    pub rejected: u64,
    pub evaluations: u64,
}

/// Why an integration stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DopriError {
    #[error("the state became non-finite at t = {t} s (the last finite state is in the error value)")]
    NonFinite { t: f64, state: Vec<f64> },
    #[error("step size underflow at t = {t} s (h = {h:e} s): the solution varies too fast to follow at rtol {rtol:e}, atol {atol:e}")]
    StepSizeUnderflow { t: f64, h: f64, rtol: f64, atol: f64, state: Vec<f64> },
    #[error("more than {max_steps} steps before t = {t} s")]
    TooManySteps { t: f64, max_steps: u64, state: Vec<f64> },
    /// The step size collapsed: the last `window` steps advanced time by only `advanced`
    /// seconds, so that at that rate the remaining steps of the budget cannot reach `t_end`.
    #[error("step size collapse at t = {t} s (h = {h:e} s): the last {window} steps advanced time by {advanced:e} s, so the {remaining} steps left of {max_steps} cannot reach t = {t_end} s")]
    StepSizeCollapse { t: f64, h: f64, window: u64, advanced: f64, remaining: u64, max_steps: u64, t_end: f64, state: Vec<f64> },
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
/// Safety factor on the predicted step. The controller uses its logarithm, [`LN_SAFE`]
/// (f64::ln is not `const`; a test checks the typed value).
#[cfg_attr(not(test), allow(dead_code))]
const SAFE: f64 = 0.9;
/// The smallest fac_old, used as its logarithm [`LN_FAC_OLD_MIN`].
#[cfg_attr(not(test), allow(dead_code))]
const FAC_OLD_MIN: f64 = 1e-4;
const FAC_MIN: f64 = 0.2; // largest decrease 1/5
const FAC_MAX: f64 = 10.0; // largest increase
const BETA: f64 = 0.04; // PI stabilisation
const EXPO1: f64 = 0.2 - BETA * 0.75;
/// ln 1e-4, the smallest fac_old.
const LN_FAC_OLD_MIN: f64 = -9.210340371976182;
/// ln SAFE.
const LN_SAFE: f64 = -0.10536051565782628;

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
    /// ln(SAFE·fac_old^β) of the PI controller (fac_old = max(err, 1e-4) of the last accepted step).
    ln_safe_fac_old_beta: f64,
    last_rejected: bool,
    // Dense output of the last accepted step [t_old, t].
    t_old: f64,
    h_old: f64,
    rcont: [SVector<f64, N>; 5],
    /// Steps (accepted + rejected) and time at the start of the current collapse-test window.
    window_start: (u64, f64),
    /// Consecutive windows that failed the collapse test, and the time the last one advanced.
    slow_windows: (u32, f64),
    pub stats: DopriStats,
}

/// Hairer's error weights 1 / (atol + rtol·max(|y0|, |y1|)), each divided by √N so that the
/// sum of the squared weighted errors is the squared RMS norm. They depend only on the step's
/// end points, so they are ready before the last stage: the norm then needs no division
/// on the step's critical path.
#[inline(always)]
fn inverse_weights<const N: usize>(y0: &SVector<f64, N>, y1: &SVector<f64, N>, o: &DopriOptions) -> SVector<f64, N> {
    let sqrt_n = (N as f64).sqrt();
    y0.zip_map(y1, |a, b| 1.0 / (sqrt_n * (o.atol + o.rtol * a.abs().max(b.abs()))))
}

/// The squared RMS norm Σ (eᵢwᵢ)² of the error estimate, summed four elements at a time into
/// two sets of partial sums (even and odd blocks of four), in a fixed order, so that it
/// vectorises and the additions form a short tree; infinite if y1 or k7 is not finite.
#[inline(always)]
fn rms_norm_squared<const N: usize>(e: &SVector<f64, N>, w: &SVector<f64, N>, y1: &SVector<f64, N>, k7: &SVector<f64, N>) -> f64 {
    let r = e.component_mul(w);
    let mut acc = [[0.0f64; 4]; 2];
    for (b, c) in r.as_slice().chunks(4).enumerate() {
        for (a, v) in acc[b % 2].iter_mut().zip(c) {
            *a += v * v;
        }
    }
    // 0·x is 0 for finite x and NaN otherwise: a branch-free finiteness test
    let mut z = [0.0f64; 4];
    for (c, d) in y1.as_slice().chunks(4).zip(k7.as_slice().chunks(4)) {
        for ((a, v), w) in z.iter_mut().zip(c).zip(d) {
            *a += 0.0 * v + 0.0 * w;
        }
    }
    if ((z[0] + z[1]) + (z[2] + z[3])).is_nan() {
        return f64::INFINITY;
    }
    let l: [f64; 4] = std::array::from_fn(|i| acc[0][i] + acc[1][i]);
    (l[0] + l[1]) + (l[2] + l[3])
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
        Self::start(f, t0, y0, None, opts)
    }

    /// Start at (t0, y0) with the field's value there already known (`dy0 = f(t0, y0)`):
    /// a restart at an instant where the field is continuous (the closed loop's sample
    /// instants, when the actuators' paths and the disturbance do not jump) costs no
    /// evaluation. `opts.h_init` should then be given (the heuristic start would evaluate f).
    pub fn new_with_derivative<F>(f: &F, t0: f64, y0: SVector<f64, N>, dy0: SVector<f64, N>, opts: DopriOptions) -> Result<Self, DopriError>
    where
        F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        Self::start(f, t0, y0, Some(dy0), opts)
    }

    fn start<F>(f: &F, t0: f64, y0: SVector<f64, N>, dy0: Option<SVector<f64, N>>, opts: DopriOptions) -> Result<Self, DopriError>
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
        if !(1..=MAX_STEPS).contains(&opts.max_steps) {
            return Err(DopriError::InvalidOptions(format!("max_steps must be from 1 to {MAX_STEPS} (got {})", opts.max_steps)));
        }
        if !all_finite(&y0) || !t0.is_finite() {
            return Err(DopriError::NonFinite { t: t0, state: y0.iter().copied().collect() });
        }
        let evaluated = dy0.is_none();
        let k1 = dy0.unwrap_or_else(|| f(t0, &y0));
        let mut s = Dopri5 {
            opts,
            t: t0,
            y: y0,
            k1,
            h: 0.0,
            ln_safe_fac_old_beta: LN_SAFE + BETA * LN_FAC_OLD_MIN,
            last_rejected: false,
            t_old: t0,
            h_old: 0.0,
            rcont: [y0; 5],
            window_start: (0, t0),
            slow_windows: (0, f64::INFINITY),
            stats: DopriStats { evaluations: evaluated as u64, ..Default::default() },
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
    #[inline]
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
    ///
    /// On x86-64 processors with AVX2 this runs a copy of the step compiled for AVX2;
    /// otherwise the baseline build. Both compute the same IEEE operations in the same order
    /// (no fused multiply–adds, no reassociation), so the results are bit-identical on either
    /// path (tested in this module).
    #[inline]
    pub fn step<F>(&mut self, f: &F, t_limit: f64) -> Result<f64, DopriError>
    where
        F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        self.step_projected(f, t_limit, &|_: &mut SVector<f64, N>, _: &mut SVector<f64, N>| {})
    }

    /// [`Dopri5::step`], then `project(y, dy)` on the accepted state and its derivative, as
    /// [`Dopri5::project`] would do after the step, with the same result; inside the step
    /// it costs less, since it works on values the step has at hand. The dense output of
    /// the step is the unprojected one.
    #[inline]
    pub fn step_projected<F, P>(&mut self, f: &F, t_limit: f64, project: &P) -> Result<f64, DopriError>
    where
        F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
        P: Fn(&mut SVector<f64, N>, &mut SVector<f64, N>),
    {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the processor supports AVX2 (checked just above).
                return unsafe { self.step_avx2(f, t_limit, project) };
            }
        }
        self.step_body(f, t_limit, project)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn step_avx2<F, P>(&mut self, f: &F, t_limit: f64, project: &P) -> Result<f64, DopriError>
    where
        F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
        P: Fn(&mut SVector<f64, N>, &mut SVector<f64, N>),
    {
        self.step_body(f, t_limit, project)
    }

    /// [`Dopri5::step_projected`] in the baseline build for the target, whatever the processor
    /// offers (for comparisons and tests).
    #[doc(hidden)]
    pub fn step_baseline<F, P>(&mut self, f: &F, t_limit: f64, project: &P) -> Result<f64, DopriError>
    where
        F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
        P: Fn(&mut SVector<f64, N>, &mut SVector<f64, N>),
    {
        self.step_body(f, t_limit, project)
    }

    #[inline(always)]
    fn step_body<F, P>(&mut self, f: &F, t_limit: f64, project: &P) -> Result<f64, DopriError>
    where
        F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
        P: Fn(&mut SVector<f64, N>, &mut SVector<f64, N>),
    {
        let o = self.opts;
        let window = (o.max_steps / 100).max(MIN_WINDOW);
        loop {
            let used = self.stats.accepted + self.stats.rejected;
            if used >= o.max_steps {
                return Err(DopriError::TooManySteps { t: self.t, max_steps: o.max_steps, state: self.y.iter().copied().collect() });
            }
            if used >= self.window_start.0 + window {
                // the collapse test: at this window's rate, can the budget reach t_limit?
                let advanced = self.t - self.window_start.1;
                let remaining = o.max_steps - used;
                let short = advanced / window as f64 * (remaining as f64) < t_limit - self.t;
                self.slow_windows = if short && advanced <= self.slow_windows.1 { (self.slow_windows.0 + 1, advanced) } else { (0, f64::INFINITY) };
                if self.slow_windows.0 >= COLLAPSE_WINDOWS {
                    return Err(DopriError::StepSizeCollapse {
                        t: self.t,
                        h: self.h,
                        window,
                        advanced,
                        remaining,
                        max_steps: o.max_steps,
                        t_end: t_limit,
                        state: self.y.iter().copied().collect(),
                    });
                }
                self.window_start = (used, self.t);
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
            if !last && self.t + h == self.t {
                // time would not advance
                return Err(DopriError::StepSizeUnderflow { t: self.t, h, rtol: o.rtol, atol: o.atol, state: self.y.iter().copied().collect() });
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
            let (t, y, k1) = (self.t, &self.y, &self.k1);
            let k2 = f(t + C2 * h, &(y + k1 * (A21 * h)));
            let k3 = f(t + C3 * h, &(y + k1 * (A31 * h) + k2 * (A32 * h)));
            let k4 = f(t + C4 * h, &(y + k1 * (A41 * h) + k2 * (A42 * h) + k3 * (A43 * h)));
            let k5 = f(t + C5 * h, &(y + k1 * (A51 * h) + k2 * (A52 * h) + k3 * (A53 * h) + k4 * (A54 * h)));
            let y6 = y + k1 * (A61 * h) + k2 * (A62 * h) + k3 * (A63 * h) + k4 * (A64 * h) + k5 * (A65 * h);
            let k6 = f(t + h, &y6);
            let y_new = y + k1 * (A71 * h) + k3 * (A73 * h) + k4 * (A74 * h) + k5 * (A75 * h) + k6 * (A76 * h);
            let w = inverse_weights(y, &y_new, &o);
            let k7 = f(t + h, &y_new);
            self.stats.evaluations += 6;
            let e = k1 * (E1 * h) + k3 * (E3 * h) + k4 * (E4 * h) + k5 * (E5 * h) + k6 * (E6 * h) + k7 * (E7 * h);
            // the squared error norm: the controller needs only its logarithm
            let err2 = rms_norm_squared(&e, &w, &y_new, &k7);
            if err2.is_nan() || err2 == f64::INFINITY {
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
            // PI step-size control (Hairer's DOPRI5): h_new = h / fac, fac = err^EXPO1 / fac_old^β / SAFE
            // clamped to [1/FAC_MAX, 1/FAC_MIN]. Written in logarithms, h_new = h·clamp(exp(ln SAFE +
            // β ln fac_old − ½·EXPO1·ln err²), FAC_MIN, FAC_MAX): one ln and one exp per step, and no
            // division or square root on the path to the next step.
            let ln_err2 = err2.ln();
            if err2 <= 1.0 {
                // accepted
                let inv_fac = (self.ln_safe_fac_old_beta - 0.5 * EXPO1 * ln_err2).exp().clamp(FAC_MIN, FAC_MAX);
                self.ln_safe_fac_old_beta = LN_SAFE + BETA * (0.5 * ln_err2).max(LN_FAC_OLD_MIN);
                self.stats.accepted += 1;
                let ydiff = y_new - y;
                let bspl = k1 * h - ydiff;
                self.rcont = [
                    *y,
                    ydiff,
                    bspl,
                    ydiff - k7 * h - bspl,
                    k1 * (D1 * h) + k3 * (D3 * h) + k4 * (D4 * h) + k5 * (D5 * h) + k6 * (D6 * h) + k7 * (D7 * h),
                ];
                self.t_old = t;
                self.h_old = h;
                self.t = if last { t_limit } else { t + h };
                let (mut y_new, mut k7) = (y_new, k7);
                project(&mut y_new, &mut k7);
                self.y = y_new;
                self.k1 = k7;
                let mut h_new = h * inv_fac;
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
                self.h = h * FAC_MIN.max((LN_SAFE - 0.5 * EXPO1 * ln_err2).exp());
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

    /// The AVX2 copy of the step and the baseline copy compute the same bits.
    #[test]
    fn avx2_and_baseline_steps_agree_bit_for_bit() {
        let v = crate::vehicle::builtin::load("miniature-glider").unwrap();
        let model = crate::dynamics::Model::new(&v);
        let u = crate::dynamics::Controls::new(0.030, 0.005, 45f64.to_radians());
        let f = |_t: f64, y: &SVector<f64, 13>| model.field(y, &u);
        let x0 = crate::dynamics::state_from_euler([0.0; 3], 0.7, -0.4, 0.1, [0.12, 0.01, -0.02], [0.2, -0.1, 0.05]);
        let o = DopriOptions { rtol: 1e-6, atol: 1e-9, ..Default::default() };
        let mut a = Dopri5::new(&f, 0.0, x0, o).unwrap();
        let mut b = a.clone();
        while a.t() < 60.0 {
            a.step(&f, 60.0).unwrap();
            b.step_baseline(&f, 60.0, &|_: &mut SVector<f64, 13>, _: &mut SVector<f64, 13>| {}).unwrap();
            assert_eq!(a.t().to_bits(), b.t().to_bits());
            assert!(a.y().iter().zip(b.y().iter()).all(|(p, q)| p.to_bits() == q.to_bits()), "at t = {}", a.t());
            let tm = 0.5 * (a.t_previous() + a.t());
            assert!(a.dense(tm).iter().zip(b.dense(tm).iter()).all(|(p, q)| p.to_bits() == q.to_bits()));
        }
        assert_eq!(a.stats, b.stats);
        assert!(a.stats.accepted > 100, "{:?}", a.stats);
    }

    /// A projection inside the step gives what the same projection after the step gives.
    #[test]
    fn step_projected_equals_step_then_project() {
        let v = crate::vehicle::builtin::load("miniature-glider").unwrap();
        let model = crate::dynamics::Model::new(&v);
        let u = crate::dynamics::Controls::new(0.030, 0.005, 45f64.to_radians());
        let f = |_t: f64, y: &SVector<f64, 13>| model.field(y, &u);
        let x0 = crate::dynamics::state_from_euler([0.0; 3], -0.3, 0.5, 0.2, [0.3, -0.02, 0.01], [-0.1, 0.2, 0.3]);
        let o = DopriOptions { rtol: 1e-6, atol: 1e-9, ..Default::default() };
        let mut a = Dopri5::new(&f, 0.0, x0, o).unwrap();
        let mut b = a.clone();
        let bits = |p: &SVector<f64, 13>, q: &SVector<f64, 13>| p.iter().zip(q.iter()).all(|(x, y)| x.to_bits() == y.to_bits());
        while a.t() < 60.0 {
            a.step_projected(&f, 60.0, &crate::dynamics::project_quaternion).unwrap();
            b.step(&f, 60.0).unwrap();
            b.project(crate::dynamics::project_quaternion);
            assert!(bits(a.y(), b.y()) && bits(a.dy(), b.dy()), "at t = {}", a.t());
            let tm = 0.5 * (a.t_previous() + a.t());
            assert!(bits(&a.dense(tm), &b.dense(tm)));
            let q = &a.y().as_slice()[3..7];
            assert!((q.iter().map(|v| v * v).sum::<f64>() - 1.0).abs() < 1e-15);
        }
        assert_eq!(a.stats, b.stats);
    }

    #[test]
    fn the_typed_logarithms_are_those_of_the_controller_constants() {
        assert_eq!(LN_SAFE, SAFE.ln());
        assert_eq!(LN_FAC_OLD_MIN, FAC_OLD_MIN.ln());
    }
}
