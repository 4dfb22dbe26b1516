//! A multi-direction first-order dual number: `re + Σ_k eps[k] ε_k` with
//! ε_j ε_k = 0, one lane a parameter. The sensitivities evaluate the
//! monolithic residual (and the outputs) once with every parameter seeded
//! in its own lane, instead of once a parameter: the real part, the
//! transcendental functions and every search or branch are computed once
//! and shared by the lanes; each lane costs only its chain-rule
//! multiply-adds.
//!
//! Each lane's arithmetic is the one of a one-direction dual number
//! (num-dual's `Dual64`), lane for lane (the quotient's in fewer
//! multiplications, the same up to rounding).

// The lane loops index two or three arrays of one width N.
#![allow(clippy::needless_range_loop)]

use crate::traits::Real;
use num_traits::{FloatConst, FromPrimitive, Num, One, Signed, Zero};
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, Sub, SubAssign};

/// The number of lanes: every parameter there is
/// ([`super::Parameter::all`]), so that any request is one pass.
pub const WIDTH: usize = 20;

/// `re + Σ eps[k] ε_k`. Comparisons compare real parts.
#[derive(Debug, Clone, Copy)]
pub struct Lanes<const N: usize> {
    /// The value.
    pub re: f64,
    /// The derivative along each lane's direction.
    pub eps: [f64; N],
}

/// The lane type of the sensitivities.
pub type D = Lanes<WIDTH>;

impl<const N: usize> Lanes<N> {
    /// A constant (every lane 0).
    #[inline]
    pub fn from_re(re: f64) -> Self {
        Self { re, eps: [0.0; N] }
    }
    /// `re` with lane `lane` seeded (derivative 1), a constant for `None`.
    #[inline]
    pub fn seeded(re: f64, lane: Option<usize>) -> Self {
        let mut v = Self::from_re(re);
        if let Some(k) = lane {
            v.eps[k] = 1.0;
        }
        v
    }
    /// f(re) with derivative `slope` = f′(re) (the chain rule, each lane).
    #[inline]
    pub fn chain(self, value: f64, slope: f64) -> Self {
        let mut eps = self.eps;
        for e in &mut eps {
            *e *= slope;
        }
        Self { re: value, eps }
    }
}

impl<const N: usize> PartialEq for Lanes<N> {
    fn eq(&self, other: &Self) -> bool {
        self.re == other.re
    }
}

impl<const N: usize> PartialOrd for Lanes<N> {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        self.re.partial_cmp(&other.re)
    }
}

impl<const N: usize> Add for Lanes<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self.re += o.re;
        for (a, b) in self.eps.iter_mut().zip(o.eps) {
            *a += b;
        }
        self
    }
}

impl<const N: usize> Sub for Lanes<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        self.re -= o.re;
        for (a, b) in self.eps.iter_mut().zip(o.eps) {
            *a -= b;
        }
        self
    }
}

impl<const N: usize> Mul for Lanes<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut eps = [0.0; N];
        for k in 0..N {
            eps[k] = self.eps[k] * o.re + o.eps[k] * self.re;
        }
        Self {
            re: self.re * o.re,
            eps,
        }
    }
}

impl<const N: usize> Div for Lanes<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        // (a′ − b′ q)/b with q = a/b: num-dual's (a′ b − a b′)/b² with two
        // multiplications a lane fewer (the same up to rounding).
        let inv = 1.0 / o.re;
        let re = self.re * inv;
        let mut eps = [0.0; N];
        for k in 0..N {
            eps[k] = (self.eps[k] - o.eps[k] * re) * inv;
        }
        Self { re, eps }
    }
}

impl<const N: usize> Mul<f64> for Lanes<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: f64) -> Self {
        let mut eps = self.eps;
        for e in &mut eps {
            *e *= o;
        }
        Self { re: self.re * o, eps }
    }
}

impl<const N: usize> Div<f64> for Lanes<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: f64) -> Self {
        let mut eps = self.eps;
        for e in &mut eps {
            *e /= o;
        }
        Self { re: self.re / o, eps }
    }
}

impl<const N: usize> Add<f64> for Lanes<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: f64) -> Self {
        self.re += o;
        self
    }
}

impl<const N: usize> Neg for Lanes<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        let mut eps = self.eps;
        for e in &mut eps {
            *e = -*e;
        }
        Self { re: -self.re, eps }
    }
}

macro_rules! assign_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const N: usize> $tr for Lanes<N> {
            #[inline]
            fn $f(&mut self, o: Self) {
                *self = *self $op o;
            }
        }
    };
}
assign_op!(AddAssign, add_assign, +);
assign_op!(SubAssign, sub_assign, -);
assign_op!(MulAssign, mul_assign, *);
assign_op!(DivAssign, div_assign, /);

impl<const N: usize> Rem for Lanes<N> {
    type Output = Self;
    /// a − b trunc(a/b): a′ − b′ trunc(a/b) (where a/b is not an integer).
    fn rem(self, o: Self) -> Self {
        let re = self.re % o.re;
        let quotient = (self.re - re) / o.re;
        let mut eps = self.eps;
        for k in 0..N {
            eps[k] -= quotient * o.eps[k];
        }
        Self { re, eps }
    }
}

impl<const N: usize> Zero for Lanes<N> {
    fn zero() -> Self {
        Self::from_re(0.0)
    }
    fn is_zero(&self) -> bool {
        self.re == 0.0
    }
}

impl<const N: usize> One for Lanes<N> {
    fn one() -> Self {
        Self::from_re(1.0)
    }
}

impl<const N: usize> Num for Lanes<N> {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
    fn from_str_radix(s: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        f64::from_str_radix(s, radix).map(Self::from_re)
    }
}

impl<const N: usize> Signed for Lanes<N> {
    fn abs(&self) -> Self {
        if self.re < 0.0 { -*self } else { *self }
    }
    fn abs_sub(&self, other: &Self) -> Self {
        if self.re > other.re {
            *self - *other
        } else {
            Self::zero()
        }
    }
    fn signum(&self) -> Self {
        Self::from_re(self.re.signum())
    }
    fn is_positive(&self) -> bool {
        self.re.is_sign_positive()
    }
    fn is_negative(&self) -> bool {
        self.re.is_sign_negative()
    }
}

impl<const N: usize> FromPrimitive for Lanes<N> {
    fn from_i64(n: i64) -> Option<Self> {
        Some(Self::from_re(n as f64))
    }
    fn from_u64(n: u64) -> Option<Self> {
        Some(Self::from_re(n as f64))
    }
    fn from_f64(n: f64) -> Option<Self> {
        Some(Self::from_re(n))
    }
}

macro_rules! float_constants {
    ($($name:ident),*) => {
        impl<const N: usize> FloatConst for Lanes<N> {
            $(
                fn $name() -> Self {
                    Self::from_re(f64::$name())
                }
            )*
        }
    };
}
float_constants!(
    E,
    FRAC_1_PI,
    FRAC_1_SQRT_2,
    FRAC_2_PI,
    FRAC_2_SQRT_PI,
    FRAC_PI_2,
    FRAC_PI_3,
    FRAC_PI_4,
    FRAC_PI_6,
    FRAC_PI_8,
    LN_10,
    LN_2,
    LOG10_E,
    LOG2_E,
    PI,
    SQRT_2
);

impl<const N: usize> Real for Lanes<N> {
    fn constant(v: f64) -> Self {
        Self::from_re(v)
    }
    fn to_f64(self) -> f64 {
        self.re
    }
    fn epsilon() -> Self {
        Self::from_re(f64::EPSILON)
    }
    #[inline]
    fn sqrt(self) -> Self {
        let rec = 1.0 / self.re;
        let s = self.re.sqrt();
        self.chain(s, s * rec * 0.5)
    }
    #[inline]
    fn exp(self) -> Self {
        let e = self.re.exp();
        self.chain(e, e)
    }
    #[inline]
    fn ln(self) -> Self {
        self.chain(self.re.ln(), 1.0 / self.re)
    }
    #[inline]
    fn acos(self) -> Self {
        let rec = 1.0 / (1.0 - self.re * self.re);
        self.chain(self.re.acos(), -rec.sqrt())
    }
    #[inline]
    fn decay_arccos(self) -> (Self, Self) {
        // The value from f64's kernel, as the f64 physics has it.
        let (u, a) = self.re.decay_arccos();
        let da = u / (1.0 - u * u).sqrt();
        (self.chain(u, -u), self.chain(a, da))
    }
    fn powf(self, n: Self) -> Self {
        // As num-dual's `powd`: exp(n ln x).
        (self.ln() * n).exp()
    }
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.eps.iter().all(|e| e.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    /// Every lane equals a one-direction dual number seeded along it.
    #[test]
    fn lanes_agree_with_dual64_lane_for_lane() {
        fn f<T: Real>(x: T, y: T) -> T {
            let a = (x * y + T::constant(0.3)).sqrt() / (y - x * T::constant(0.25)).exp();
            let b = (x / (y + T::one())).acos() + (y * y).ln() - x.powf(y);
            let (u, v) = (x + y).decay_arccos();
            a * b + u * v - (x - y).abs()
        }
        let (x, y) = (0.4, 1.3);
        let l: Lanes<2> = f(Lanes::seeded(x, Some(0)), Lanes::seeded(y, Some(1)));
        let dx = f(Dual64::from_re(x).derivative(), Dual64::from_re(y));
        let dy = f(Dual64::from_re(x), Dual64::from_re(y).derivative());
        assert_eq!(l.re, dx.re);
        for (lane, d) in [(0, dx.eps), (1, dy.eps)] {
            assert!(
                (l.eps[lane] - d).abs() <= 1e-15 * d.abs(),
                "{} vs {d}",
                l.eps[lane]
            );
        }
    }
}
