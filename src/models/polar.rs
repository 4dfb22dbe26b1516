//! The reference polar: linear lift, quadratic drag (contract §3).

use crate::checks::{finite, positive};
use crate::error::InputError;
use crate::traits::{LinearLift, Polar, Real};
use serde::{Deserialize, Serialize};

/// c_l = a α, c_d = d_0 + d_1 α + d_2 α² (α in radians).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearPolar<T> {
    /// Lift-curve slope a, per radian (> 0).
    pub lift_slope: T,
    /// Drag coefficients [d_0, d_1, d_2].
    pub drag: [T; 3],
}

impl<T: Real> LinearPolar<T> {
    /// A validated polar.
    pub fn new(lift_slope: T, drag: [T; 3]) -> Result<Self, InputError> {
        positive("lift_slope", lift_slope)?;
        for (i, d) in drag.iter().enumerate() {
            finite(&format!("cd[{i}]"), *d)?;
        }
        Ok(Self { lift_slope, drag })
    }

    /// The same polar with every drag coefficient multiplied by `factor`
    /// (a Reynolds scaling, [`reynolds_drag_factor`]).
    pub fn with_drag_scaled(&self, factor: T) -> Self {
        Self {
            lift_slope: self.lift_slope,
            drag: self.drag.map(|d| d * factor),
        }
    }

    /// Checks a polar built by hand (fields are public).
    pub fn validate(&self) -> Result<(), InputError> {
        Self::new(self.lift_slope, self.drag).map(|_| ())
    }
}

impl<T: Real> Polar<T> for LinearPolar<T> {
    fn cl(&self, alpha: T) -> T {
        self.lift_slope * alpha
    }
    fn cd(&self, alpha: T) -> T {
        self.drag[0] + self.drag[1] * alpha + self.drag[2] * alpha * alpha
    }
    fn linear_lift(&self) -> Option<LinearLift<T>> {
        Some(LinearLift {
            slope: self.lift_slope,
            zero_lift_angle: T::zero(),
        })
    }
    fn cl_slope(&self, _alpha: T) -> T {
        self.lift_slope
    }
    fn cd_slope(&self, alpha: T) -> T {
        self.drag[1] + T::constant(2.0) * self.drag[2] * alpha
    }
}

/// Reynolds scaling of profile drag, c_d(α, Re) = c_d(α) (Re/Re_ref)^(−n):
/// the factor (Re/Re_ref)^(−n). n = 0.2 is the turbulent flat plate's
/// skin-friction exponent (c_f ∝ Re^(−1/5)), n = 0.5 the laminar one's.
pub fn reynolds_drag_factor<T: Real>(reynolds: T, reference: T, exponent: T) -> T {
    (reynolds / reference).powf(-exponent)
}
