//! A first-order forward-mode number over any [`Real`]: `value + slope ε`
//! with ε² = 0. The built-in models use it to take their own exact partial
//! derivatives (for the monolithic Newton solver's Jacobian) by running the
//! very formulas they evaluate, with one input seeded. It needs no cargo
//! feature; num-dual's types (feature `derivatives`) remain the way to
//! differentiate whole solves.

use super::Real;
use num_traits::{FloatConst, FromPrimitive, Num, One, Signed, Zero};
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, Sub, SubAssign};

/// `value + slope ε`, ε² = 0. Comparisons compare values.
#[derive(Debug, Clone, Copy)]
pub struct Tangent<T> {
    /// The value.
    pub value: T,
    /// The derivative along the seeded direction.
    pub slope: T,
}

impl<T: Real> Tangent<T> {
    /// A constant (slope 0).
    pub fn constant(value: T) -> Self {
        Self {
            value,
            slope: T::zero(),
        }
    }
    /// The seeded variable (slope 1).
    pub fn variable(value: T) -> Self {
        Self {
            value,
            slope: T::one(),
        }
    }
    /// `value` seeded when `seed` is true, a constant otherwise.
    pub fn seeded(value: T, seed: bool) -> Self {
        if seed {
            Self::variable(value)
        } else {
            Self::constant(value)
        }
    }
    /// f(value) with derivative f'(value) (the chain rule).
    fn chain(self, value: T, derivative: T) -> Self {
        Self {
            value,
            slope: derivative * self.slope,
        }
    }
}

impl<T: Real> PartialEq for Tangent<T> {
    fn eq(&self, other: &Self) -> bool {
        self.value == other.value
    }
}

impl<T: Real> PartialOrd for Tangent<T> {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        self.value.partial_cmp(&other.value)
    }
}

impl<T: Real> Add for Tangent<T> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            value: self.value + o.value,
            slope: self.slope + o.slope,
        }
    }
}

impl<T: Real> Sub for Tangent<T> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self {
            value: self.value - o.value,
            slope: self.slope - o.slope,
        }
    }
}

impl<T: Real> Mul for Tangent<T> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self {
            value: self.value * o.value,
            slope: self.slope * o.value + self.value * o.slope,
        }
    }
}

impl<T: Real> Div for Tangent<T> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let value = self.value / o.value;
        Self {
            value,
            slope: (self.slope - value * o.slope) / o.value,
        }
    }
}

impl<T: Real> Neg for Tangent<T> {
    type Output = Self;
    fn neg(self) -> Self {
        Self {
            value: -self.value,
            slope: -self.slope,
        }
    }
}

macro_rules! assign_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<T: Real> $tr for Tangent<T> {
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

impl<T: Real> Rem for Tangent<T> {
    type Output = Self;
    /// a − b trunc(a/b): slope a′ − b′ trunc(a/b) (where a/b is not an integer).
    fn rem(self, o: Self) -> Self {
        let value = self.value % o.value;
        let quotient = (self.value - value) / o.value;
        Self {
            value,
            slope: self.slope - quotient * o.slope,
        }
    }
}

impl<T: Real> Zero for Tangent<T> {
    fn zero() -> Self {
        Self::constant(T::zero())
    }
    fn is_zero(&self) -> bool {
        self.value.is_zero()
    }
}

impl<T: Real> One for Tangent<T> {
    fn one() -> Self {
        Self::constant(T::one())
    }
}

impl<T: Real> Num for Tangent<T> {
    type FromStrRadixErr = T::FromStrRadixErr;
    fn from_str_radix(s: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        T::from_str_radix(s, radix).map(Self::constant)
    }
}

impl<T: Real> Signed for Tangent<T> {
    fn abs(&self) -> Self {
        if self.value < T::zero() { -*self } else { *self }
    }
    fn abs_sub(&self, other: &Self) -> Self {
        if self.value > other.value {
            *self - *other
        } else {
            Self::zero()
        }
    }
    fn signum(&self) -> Self {
        Self::constant(self.value.signum())
    }
    fn is_positive(&self) -> bool {
        self.value.is_positive()
    }
    fn is_negative(&self) -> bool {
        self.value.is_negative()
    }
}

impl<T: Real> FromPrimitive for Tangent<T> {
    fn from_i64(n: i64) -> Option<Self> {
        T::from_i64(n).map(Self::constant)
    }
    fn from_u64(n: u64) -> Option<Self> {
        T::from_u64(n).map(Self::constant)
    }
    fn from_f64(n: f64) -> Option<Self> {
        T::from_f64(n).map(Self::constant)
    }
}

macro_rules! float_constants {
    ($($name:ident),*) => {
        impl<T: Real> FloatConst for Tangent<T> {
            $(
                fn $name() -> Self {
                    Self::constant(T::$name())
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

impl<T: Real> Real for Tangent<T> {
    fn constant(v: f64) -> Self {
        Tangent::constant(T::constant(v))
    }
    fn to_f64(self) -> f64 {
        self.value.to_f64()
    }
    fn epsilon() -> Self {
        Self::constant(T::epsilon())
    }
    fn sqrt(self) -> Self {
        let s = self.value.sqrt();
        self.chain(s, T::constant(0.5) / s)
    }
    fn exp(self) -> Self {
        let e = self.value.exp();
        self.chain(e, e)
    }
    fn ln(self) -> Self {
        self.chain(self.value.ln(), T::one() / self.value)
    }
    fn acos(self) -> Self {
        let d = -T::one() / (T::one() - self.value * self.value).sqrt();
        self.chain(self.value.acos(), d)
    }
    fn decay_arccos(self) -> (Self, Self) {
        // u = e^{−f}: du/df = −u; arccos u: d/df = u/√(1 − u²).
        let (u, a) = self.value.decay_arccos();
        let da = u / (T::one() - u * u).sqrt();
        (self.chain(u, -u), self.chain(a, da))
    }
    fn powf(self, n: Self) -> Self {
        // x^n = exp(n ln x): d = n x^(n−1) dx + x^n ln x dn.
        let v = self.value.powf(n.value);
        let mut slope = n.value * self.value.powf(n.value - T::one()) * self.slope;
        if n.slope != T::zero() {
            slope += v * self.value.ln() * n.slope;
        }
        Self { value: v, slope }
    }
    fn is_finite(self) -> bool {
        self.value.is_finite() && self.slope.is_finite()
    }
}

/// d f/dx at `x` of a scalar function written over [`Real`], exactly
/// (forward mode).
pub fn derivative<T: Real>(f: impl FnOnce(Tangent<T>) -> Tangent<T>, x: T) -> T {
    f(Tangent::variable(x)).slope
}

/// A central-difference derivative of `f` at `x`, step ε^(1/3) max(1, |x|):
/// the fallback of the traits' derivative methods for user models that do
/// not supply their own (truncation and rounding errors both near ε^(2/3),
/// about 4e-11 relative in f64).
pub fn central_difference<T: Real>(f: impl Fn(T) -> T, x: T) -> T {
    let h = T::epsilon().powf(T::constant(1.0 / 3.0)) * x.abs().max(T::one());
    (f(x + h) - f(x - h)) / (h + h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_the_elementary_functions_by_hand() {
        let x = 0.3_f64;
        let close = |a: f64, b: f64| (a - b).abs() < 1e-14 * b.abs().max(1.0);
        assert!(close(derivative(|t| t * t * t, x), 3.0 * x * x));
        assert!(close(derivative(|t| t.sqrt(), x), 0.5 / x.sqrt()));
        assert!(close(derivative(|t| t.exp(), x), x.exp()));
        assert!(close(derivative(|t| t.ln(), x), 1.0 / x));
        assert!(close(derivative(|t| t.acos(), x), -1.0 / (1.0 - x * x).sqrt()));
        assert!(close(derivative(|t| (-t).abs(), x), 1.0));
        assert!(close(
            derivative(|t| Tangent::constant(1.0) / t, x),
            -1.0 / (x * x)
        ));
        assert!(close(
            derivative(|t| t.powf(Tangent::constant(2.5)), x),
            2.5 * x.powf(1.5)
        ));
        assert!(close(
            derivative(|t| Tangent::constant(2.0).powf(t), x),
            2f64.powf(x) * 2f64.ln()
        ));
    }

    #[test]
    fn central_difference_is_accurate_to_its_stated_order() {
        let d = central_difference(|t: f64| t.sin(), 0.7);
        assert!((d - 0.7_f64.cos()).abs() < 1e-9);
    }
}
