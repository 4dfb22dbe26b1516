//! The project-owned scalar trait that all physics is generic over.
//!
//! `Real` builds on num-traits: its supertraits are the num-traits traits
//! that `f32`, `f64` and num-dual's `Dual64` all implement ([`Zero`],
//! [`One`], [`Num`], [`Signed`], [`FromPrimitive`], [`FloatConst`]), so that
//! code written against num-traits meets the library's physics. It does not
//! build on `num_traits::Float`, which dual numbers do not implement; the
//! few transcendental functions the physics needs are its own methods.
//! Constants enter the physics through [`Real::constant`]; the physics never
//! casts a value back to `f64`. [`Real::to_f64`] exists only for reporting
//! (error messages, tables).

use super::kernels::{self, LANES};
use num_traits::{FloatConst, FromPrimitive, Num, One, Signed, Zero};
use std::fmt::Debug;
use std::ops::{AddAssign, DivAssign, MulAssign, SubAssign};

/// A real scalar: `f32`, `f64`, a dual number (feature `derivatives`), or
/// the crate's own [`crate::traits::Tangent`].
///
/// Comparisons (`PartialOrd`) compare values; for dual numbers that is the
/// real part, which is what control flow (branches, convergence tests)
/// needs. Zero, one and π come from num-traits (`T::zero()`, `T::one()`,
/// `T::PI()`), the absolute value from [`Signed::abs`].
pub trait Real:
    Copy
    + Debug
    + PartialOrd
    + Send
    + Sync
    + 'static
    + Zero
    + One
    + Num
    + Signed
    + FromPrimitive
    + FloatConst
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
{
    /// A constant: the value `v` with no derivative part.
    fn constant(v: f64) -> Self;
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
    /// Power with a real exponent.
    fn powf(self, n: Self) -> Self;
    /// Whether the value is neither infinite nor NaN.
    fn is_finite(self) -> bool;

    /// A count as a constant.
    fn from_count(n: usize) -> Self {
        Self::constant(n as f64)
    }
    /// Degrees to radians.
    fn to_radians(self) -> Self {
        self * Self::PI() / Self::constant(180.0)
    }
    /// Radians to degrees.
    fn to_degrees(self) -> Self {
        self * Self::constant(180.0) / Self::PI()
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
    /// Prandtl's decay u = e^{−f} and arccos(u), for an exponent f in
    /// [0, 50] (contract §4). The default is `exp` and `acos`; `f64` evaluates
    /// both by the crate's vector kernel ([`crate::traits::kernels`]),
    /// within its tested ulp bounds of libm.
    fn decay_arccos(self) -> (Self, Self) {
        let u = (-self).exp();
        (u, u.acos())
    }
    /// [`Real::decay_arccos`] of the `needed` lanes of a batch (a lockstep
    /// round of a rotor's stations; the other lanes' results are not
    /// specified): lane by lane by default; for `f64` the kernel's vector
    /// form over the groups of four lanes with a needed lane, equal lane
    /// for lane to the one-value kernel.
    fn decay_arccos_lanes(f: &[Self; LANES], needed: &[bool; LANES]) -> ([Self; LANES], [Self; LANES]) {
        let mut u = [Self::zero(); LANES];
        let mut a = [Self::zero(); LANES];
        for k in 0..LANES {
            if needed[k] {
                (u[k], a[k]) = f[k].decay_arccos();
            }
        }
        (u, a)
    }
    /// The arc cosines of [`Real::decay_arccos_lanes`] alone, written into
    /// the `needed` lanes of `out` (the others are left as they are), each
    /// equal to that function's: for a caller that does not use the decays.
    fn arccos_of_decay_lanes(f: &[Self; LANES], needed: &[bool; LANES], out: &mut [Self; LANES]) {
        for k in 0..LANES {
            if needed[k] {
                out[k] = f[k].decay_arccos().1;
            }
        }
    }
}

macro_rules! impl_real_for_float {
    ($t:ty $(, $extra:item)*) => {
        impl Real for $t {
            #[inline]
            fn constant(v: f64) -> Self {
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
            fn powf(self, n: Self) -> Self {
                <$t>::powf(self, n)
            }
            #[inline]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            $($extra)*
        }
    };
}

impl_real_for_float!(f32);
impl_real_for_float!(
    f64,
    #[inline]
    fn decay_arccos(self) -> (Self, Self) {
        kernels::decay_and_arccos(self)
    },
    #[inline]
    fn decay_arccos_lanes(f: &[Self; LANES], needed: &[bool; LANES]) -> ([Self; LANES], [Self; LANES]) {
        kernels::decay_and_arccos_lanes(f, needed)
    },
    #[inline]
    fn arccos_of_decay_lanes(f: &[Self; LANES], needed: &[bool; LANES], out: &mut [Self; LANES]) {
        kernels::arccos_of_decay_lanes(f, needed, out)
    }
);

#[cfg(test)]
mod tests {
    use super::*;

    fn hypot<T: Real>(a: T, b: T) -> T {
        (a * a + b * b).sqrt()
    }

    /// Code written against num-traits alone (no `Real`).
    fn sum_of_squares<T: Num + Copy>(v: &[T]) -> T {
        v.iter().fold(T::zero(), |a, &x| a + x * x)
    }

    #[test]
    fn generic_code_runs_in_both_precisions() {
        assert_eq!(hypot(3.0_f64, 4.0), 5.0);
        assert_eq!(hypot(3.0_f32, 4.0), 5.0);
    }

    #[test]
    fn num_traits_code_meets_the_physics_scalar() {
        fn through_real<T: Real>(a: T, b: T) -> T {
            sum_of_squares(&[a, b]).sqrt()
        }
        assert_eq!(through_real(3.0_f64, 4.0), 5.0);
        assert_eq!(<f64 as Real>::from_count(3), 3.0);
        assert_eq!(<f64 as FloatConst>::PI(), std::f64::consts::PI);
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
