//! The scalar type the model is generic over.
//!
//! Every model function takes `T: Scalar`: `f64` for evaluation, or a dual number from
//! `num-dual` (e.g. `DualSVec64<N>`) for exact derivatives by forward-mode automatic
//! differentiation. Constants are lifted with `T::from(x)`; mixed arithmetic `T * f64` is
//! available through `num_dual::DualNum`.

pub use num_dual::DualNum;

/// A real scalar the model can be evaluated in: `f64` or a forward-mode dual number.
pub trait Scalar: DualNum<Primitive = f64> + Copy + Send + Sync {}

impl<T> Scalar for T where T: DualNum<Primitive = f64> + Copy + Send + Sync {}

/// Lift an `f64` constant into the scalar type.
#[inline(always)]
pub fn c<T: Scalar>(x: f64) -> T {
    T::from(x)
}
