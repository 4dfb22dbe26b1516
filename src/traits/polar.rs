//! Airfoil polar: section lift and drag coefficients against angle of attack.

use super::Real;
use super::tangent::central_difference;

/// A linear lift curve c_l = a (α − α_0), which lets the station equation be
/// solved in closed form (contract §6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearLift<T> {
    /// Lift-curve slope a, per radian.
    pub slope: T,
    /// Zero-lift angle α_0, radians.
    pub zero_lift_angle: T,
}

/// Section aerodynamics of an airfoil. Knows nothing of rotors.
///
/// Implement `cl` and `cd`; implement `linear_lift` only when `cl` is exactly
/// linear in α, which unlocks the closed-form station solution. Any other polar
/// is solved station by station with a safeguarded root finder.
pub trait Polar<T: Real> {
    /// Lift coefficient at angle of attack `alpha` (radians).
    fn cl(&self, alpha: T) -> T;
    /// Profile-drag coefficient at angle of attack `alpha` (radians).
    fn cd(&self, alpha: T) -> T;
    /// `Some` when c_l is exactly linear in α over all α.
    fn linear_lift(&self) -> Option<LinearLift<T>> {
        None
    }
    /// dc_l/dα at `alpha` (for exact Jacobians). The default is a central
    /// difference; the built-in polars give it exactly.
    fn cl_slope(&self, alpha: T) -> T {
        central_difference(|a| self.cl(a), alpha)
    }
    /// dc_d/dα at `alpha`; the default is a central difference.
    fn cd_slope(&self, alpha: T) -> T {
        central_difference(|a| self.cd(a), alpha)
    }
}

impl<T: Real, P: Polar<T> + ?Sized> Polar<T> for &P {
    fn cl(&self, alpha: T) -> T {
        (**self).cl(alpha)
    }
    fn cd(&self, alpha: T) -> T {
        (**self).cd(alpha)
    }
    fn linear_lift(&self) -> Option<LinearLift<T>> {
        (**self).linear_lift()
    }
    fn cl_slope(&self, alpha: T) -> T {
        (**self).cl_slope(alpha)
    }
    fn cd_slope(&self, alpha: T) -> T {
        (**self).cd_slope(alpha)
    }
}

impl<T: Real, P: Polar<T> + ?Sized> Polar<T> for Box<P> {
    fn cl(&self, alpha: T) -> T {
        (**self).cl(alpha)
    }
    fn cd(&self, alpha: T) -> T {
        (**self).cd(alpha)
    }
    fn linear_lift(&self) -> Option<LinearLift<T>> {
        (**self).linear_lift()
    }
    fn cl_slope(&self, alpha: T) -> T {
        (**self).cl_slope(alpha)
    }
    fn cd_slope(&self, alpha: T) -> T {
        (**self).cd_slope(alpha)
    }
}
