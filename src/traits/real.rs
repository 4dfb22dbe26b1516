//! The project-owned scalar trait that all physics is generic over.
//!
//! `Real` is deliberately small and does not build on `num_traits::Float`, so
//! that dual numbers (num-dual's types, which do not implement `Float`) can
//! implement it for exact derivatives. Constants enter the physics through
//! [`Real::from_f64`]; the physics never casts a value back to `f64`.
//! [`Real::to_f64`] exists only for reporting (error messages, tables).

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real scalar: `f32`, `f64`, or (later) a dual number.
///
/// Comparisons (`PartialOrd`) compare values; for dual numbers that is the
/// real part, which is what control flow (branches, convergence tests) needs.
pub trait Real:
    Copy
    + Debug
    + PartialOrd
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
{
    /// A constant: the value `v` with no derivative part.
    fn from_f64(v: f64) -> Self;
    /// The value, for reporting only (never used inside the physics).
    fn to_f64(self) -> f64;
    /// Machine epsilon of the underlying precision.
    fn epsilon() -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Exponential.
    fn exp(self) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// Arc cosine.
    fn acos(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Power with a real exponent.
    fn powf(self, n: Self) -> Self;
    /// Whether the value is neither infinite nor NaN.
    fn is_finite(self) -> bool;

    /// Zero.
    fn zero() -> Self {
        Self::from_f64(0.0)
    }
    /// One.
    fn one() -> Self {
        Self::from_f64(1.0)
    }
    /// π.
    fn pi() -> Self {
        Self::from_f64(std::f64::consts::PI)
    }
    /// A count as a constant.
    fn from_usize(n: usize) -> Self {
        Self::from_f64(n as f64)
    }
    /// Degrees to radians.
    fn to_radians(self) -> Self {
        self * Self::pi() / Self::from_f64(180.0)
    }
    /// Radians to degrees.
    fn to_degrees(self) -> Self {
        self * Self::from_f64(180.0) / Self::pi()
    }
    /// The larger of two values (by value).
    fn max(self, other: Self) -> Self {
        if other > self { other } else { self }
    }
    /// The smaller of two values (by value).
    fn min(self, other: Self) -> Self {
        if other < self { other } else { self }
    }
    /// x^(3/2) for x ≥ 0.
    fn pow_three_halves(self) -> Self {
        self * self.sqrt()
    }
}

macro_rules! impl_real_for_float {
    ($t:ty) => {
        impl Real for $t {
            #[inline]
            fn from_f64(v: f64) -> Self {
                v as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn epsilon() -> Self {
                <$t>::EPSILON
            }
            #[inline]
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            #[inline]
            fn exp(self) -> Self {
                <$t>::exp(self)
            }
            #[inline]
            fn ln(self) -> Self {
                <$t>::ln(self)
            }
            #[inline]
            fn acos(self) -> Self {
                <$t>::acos(self)
            }
            #[inline]
            fn abs(self) -> Self {
                <$t>::abs(self)
            }
            #[inline]
            fn powf(self, n: Self) -> Self {
                <$t>::powf(self, n)
            }
            #[inline]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
        }
    };
}

impl_real_for_float!(f32);
impl_real_for_float!(f64);

#[cfg(test)]
mod tests {
    use super::*;

    fn hypot<T: Real>(a: T, b: T) -> T {
        (a * a + b * b).sqrt()
    }

    #[test]
    fn generic_code_runs_in_both_precisions() {
        assert_eq!(hypot(3.0_f64, 4.0), 5.0);
        assert_eq!(hypot(3.0_f32, 4.0), 5.0);
    }

    #[test]
    fn degrees_round_trip() {
        let x = 12.5_f64;
        assert!((x.to_radians().to_degrees() - x).abs() < 1e-12);
        assert!((Real::to_radians(180.0_f64) - std::f64::consts::PI).abs() < 1e-15);
    }

    #[test]
    fn max_min_by_value() {
        assert_eq!(Real::max(1.0_f64, 2.0), 2.0);
        assert_eq!(Real::min(1.0_f64, 2.0), 1.0);
    }
}
