//! External moment disturbances about the body 3-axis (N·m): a constant yaw moment and a
//! random walk.
//!
//! Why the body 3-axis: it is the axis the tail's moment acts about (the δ terms of M3 in
//! (3.14)) and, at small roll and pitch, the yaw axis (ψ̇ = (sin φ ω2 + cos φ ω3)/cos θ ≈ ω3).
//! A moment there is a disturbance in the heading channel the controller of Chapter 7 acts in
//! (a matched disturbance, the one a sliding-mode law is built to reject), and it enters (3.5)
//! as T_d/J3 in ω̇3 with no coupling through the diagonal J.
//!
//! The random walk is T_w(t) = σ·W(t), W a standard Wiener process (W(0) = 0) and σ the
//! intensity (N·m/√s), sampled at the ticks t_k of whoever drives it and held between them:
//! T_w(t) = σ W(t_k) for t in [t_k, t_{k+1}), with W(t_{k+1}) − W(t_k) ~ N(0, t_{k+1} − t_k).
//! The increments come from [`GaussianNoise`] seeded with the walk's seed, so the same seed and
//! the same ticks give the same path.

use crate::sagittal::noise::GaussianNoise;

/// The largest disturbance moment (N·m) and random-walk intensity (N·m/√s) a run accepts:
/// the tail of the vehicles here makes about 10⁻³ N·m; 1 N·m is a units mistake.
pub const MAX_MOMENT: f64 = 1.0;

/// Why a disturbance was refused or a sampler misused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DisturbanceError {
    #[error("yaw moment {value} N*m: must be finite and at most {MAX_MOMENT} N*m in magnitude")]
    YawMoment { value: f64 },
    #[error("random-walk intensity {value} N*m/sqrt(s): must be finite, at least 0 and at most {MAX_MOMENT}")]
    Intensity { value: f64 },
    #[error("random-walk tick at t = {t} s is before the previous tick at t = {previous} s (ticks must not go back in time)")]
    TickBackwards { t: f64, previous: f64 },
    #[error("random-walk tick at t = {t} s: must be finite")]
    TickNonFinite { t: f64 },
}

/// A random-walk moment σ·W(t) about the body 3-axis.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RandomWalk {
    /// σ (N·m/√s): the standard deviation of the moment after 1 s.
    pub intensity: f64,
    /// Seed of the increments.
    pub seed: u64,
}

/// The disturbance moments acting on the body.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Disturbance {
    /// Constant moment about the body 3-axis (N·m).
    pub yaw_moment: f64,
    pub random_walk: Option<RandomWalk>,
}

impl Disturbance {
    /// A validated disturbance: |yaw_moment| and the intensity at most [`MAX_MOMENT`], finite.
    pub fn new(yaw_moment: f64, random_walk: Option<RandomWalk>) -> Result<Self, DisturbanceError> {
        if !(yaw_moment.abs() <= MAX_MOMENT) {
            return Err(DisturbanceError::YawMoment { value: yaw_moment });
        }
        if let Some(w) = random_walk {
            if !(w.intensity >= 0.0 && w.intensity <= MAX_MOMENT) {
                return Err(DisturbanceError::Intensity { value: w.intensity });
            }
        }
        Ok(Disturbance { yaw_moment, random_walk })
    }

    /// The constant part as a body moment (N·m).
    #[inline]
    pub fn constant_moment(&self) -> [f64; 3] {
        [0.0, 0.0, self.yaw_moment]
    }

    /// A sampler of the whole disturbance (constant + random walk) at a sequence of ticks.
    pub fn sampler(&self) -> DisturbanceSampler {
        DisturbanceSampler { constant: self.yaw_moment, walk: self.random_walk.map(RandomWalkSampler::new) }
    }
}

/// The random walk sampled sequentially: W at increasing ticks.
#[derive(Debug, Clone)]
pub struct RandomWalkSampler {
    noise: GaussianNoise,
    intensity: f64,
    t: f64,
    w: f64,
}

impl RandomWalkSampler {
    /// W(0) = 0 at t = 0.
    pub fn new(walk: RandomWalk) -> Self {
        RandomWalkSampler { noise: GaussianNoise::new(walk.seed, 1.0), intensity: walk.intensity, t: 0.0, w: 0.0 }
    }

    /// The moment σ·W(t_k) (N·m) to hold from tick `t_k` on. Ticks must not decrease; a
    /// repeated tick returns the same value, and a first tick after 0 draws the increment
    /// over [0, t_k].
    pub fn at_tick(&mut self, t_k: f64) -> Result<f64, DisturbanceError> {
        if !t_k.is_finite() {
            return Err(DisturbanceError::TickNonFinite { t: t_k });
        }
        if t_k < self.t {
            return Err(DisturbanceError::TickBackwards { t: t_k, previous: self.t });
        }
        let dt = t_k - self.t;
        if dt > 0.0 {
            // W(t_k) − W(t_{k−1}) ~ N(0, Δt)
            self.w += dt.sqrt() * self.noise.standard();
            self.t = t_k;
        }
        Ok(self.intensity * self.w)
    }
}

/// The constant moment plus the random walk, sampled at ticks.
#[derive(Debug, Clone)]
pub struct DisturbanceSampler {
    constant: f64,
    walk: Option<RandomWalkSampler>,
}

impl DisturbanceSampler {
    /// The body moment (N·m) to hold from tick `t_k` to the next (see
    /// [`RandomWalkSampler::at_tick`]).
    pub fn at_tick(&mut self, t_k: f64) -> Result<[f64; 3], DisturbanceError> {
        let w = match &mut self.walk {
            Some(s) => s.at_tick(t_k)?,
            None => 0.0,
        };
        Ok([0.0, 0.0, self.constant + w])
    }
}
