//! The scalar the control laws are generic over, and the f64 math of the crate.
//!
//! [`Real`] is the handful of operations the laws use. Without features it is implemented for
//! `f64` with `libm` (the no_std build that runs on the robot). With the feature `dual` it is
//! implemented for every `num_dual::DualNum<Primitive = f64>`, `f64` included (its math then
//! from std through num-dual), so that glidefish can differentiate a law exactly (forward-mode
//! AD) with the code that runs in simulation and on the robot; the simulator's f64 results are
//! then those of std's math, as before the move.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A real scalar: `f64`, or (feature `dual`) a forward-mode dual number.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// A constant.
    fn lift(x: f64) -> Self;
    /// The value (the real part of a dual number).
    fn value(&self) -> f64;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn tan(self) -> Self;
    fn atan(self) -> Self;
    fn sqrt(self) -> Self;
    fn exp_m1(self) -> Self;
    /// `self` to the real power `n` (`self` ≥ 0).
    fn powf(self, n: f64) -> Self;
    /// |self| (the derivative of |x| at 0 is taken as 0's sign: +).
    fn abs(self) -> Self {
        if self.value() < 0.0 {
            -self
        } else {
            self
        }
    }
}

#[cfg(not(feature = "dual"))]
impl Real for f64 {
    #[inline]
    fn lift(x: f64) -> Self {
        x
    }
    #[inline]
    fn value(&self) -> f64 {
        *self
    }
    #[inline]
    fn sin(self) -> Self {
        libm::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        libm::cos(self)
    }
    #[inline]
    fn tan(self) -> Self {
        libm::tan(self)
    }
    #[inline]
    fn atan(self) -> Self {
        libm::atan(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        libm::sqrt(self)
    }
    #[inline]
    fn exp_m1(self) -> Self {
        libm::expm1(self)
    }
    #[inline]
    fn powf(self, n: f64) -> Self {
        libm::pow(self, n)
    }
    #[inline]
    fn abs(self) -> Self {
        libm::fabs(self)
    }
}

#[cfg(feature = "dual")]
impl<T> Real for T
where
    T: num_dual::DualNum<Primitive = f64> + Copy,
{
    #[inline]
    fn lift(x: f64) -> Self {
        T::from(x)
    }
    #[inline]
    fn value(&self) -> f64 {
        num_dual::DualStruct::re(self)
    }
    #[inline]
    fn sin(self) -> Self {
        num_dual::DualNum::sin(&self)
    }
    #[inline]
    fn cos(self) -> Self {
        num_dual::DualNum::cos(&self)
    }
    #[inline]
    fn tan(self) -> Self {
        num_dual::DualNum::tan(&self)
    }
    #[inline]
    fn atan(self) -> Self {
        num_dual::DualNum::atan(&self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        num_dual::DualNum::sqrt(&self)
    }
    #[inline]
    fn exp_m1(self) -> Self {
        num_dual::DualNum::exp_m1(&self)
    }
    #[inline]
    fn powf(self, n: f64) -> Self {
        num_dual::DualNum::powf(&self, n)
    }
}

/// The f64 math of the crate, through [`Real`] for `f64` (libm without features, std with
/// `dual`), so that no call depends on std's inherent float methods.
pub(crate) mod math {
    use super::Real;
    pub fn sin(x: f64) -> f64 {
        Real::sin(x)
    }
    pub fn cos(x: f64) -> f64 {
        Real::cos(x)
    }
    pub fn tan(x: f64) -> f64 {
        Real::tan(x)
    }
    pub fn exp_m1(x: f64) -> f64 {
        Real::exp_m1(x)
    }
    /// ⌈x⌉ (exact in libm and std alike).
    pub fn ceil(x: f64) -> f64 {
        libm::ceil(x)
    }
}
