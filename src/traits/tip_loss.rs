//! Tip-loss models: the factor F that divides a station's own loading.

use super::Real;
use super::kernels::LANES;
use super::tangent::central_difference;

/// What a tip-loss model may use at one station.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipLossInput<T> {
    /// Station radius r (by R).
    pub r: T,
    /// Total inflow ratio λ at the station (may be negative: upwash).
    pub inflow: T,
    /// Blade count of this rotor.
    pub blades: T,
    /// Root cutout r_root of this rotor.
    pub root_radius: T,
    /// Tip radius r_tip of this rotor.
    pub tip_radius: T,
}

/// A tip-loss factor F(r, λ) in (0, 1]. Each station's inflow and F are
/// iterated to a fixed point by the station solver.
pub trait TipLoss<T: Real> {
    /// The loss factor at one station. Must be finite and positive for every
    /// finite input (including λ = 0 and λ < 0).
    fn factor(&self, input: &TipLossInput<T>) -> T;
    /// True when the factor never depends on λ (no fixed point needed).
    fn is_constant(&self) -> bool {
        false
    }
    /// ∂F/∂λ at one station (for exact Jacobians). The default is 0 for a
    /// constant model and a central difference otherwise; the built-in
    /// models give it exactly.
    fn inflow_slope(&self, input: &TipLossInput<T>) -> T {
        if self.is_constant() {
            return T::zero();
        }
        central_difference(
            |inflow| self.factor(&TipLossInput { inflow, ..*input }),
            input.inflow,
        )
    }
    /// F and ∂F/∂λ together, for Jacobian assembly. The default calls
    /// [`TipLoss::factor`] and [`TipLoss::inflow_slope`]; the built-in
    /// models evaluate once in [`crate::traits::Tangent`] numbers.
    fn factor_and_slope(&self, input: &TipLossInput<T>) -> (T, T) {
        (self.factor(input), self.inflow_slope(input))
    }
    /// The factors of a batch of stations at once (a lockstep round of a
    /// rotor's stations), into the lanes of `out` that are `active` (the
    /// others are left as they are, their inputs any valid input). Each
    /// active lane must equal [`TipLoss::factor`] of its input exactly; the
    /// default evaluates them one by one, [`crate::models::PrandtlTipLoss`]
    /// as one vector batch.
    fn factor_lanes(&self, inputs: &[TipLossInput<T>; LANES], active: &[bool; LANES], out: &mut [T; LANES]) {
        for k in 0..LANES {
            if active[k] {
                out[k] = self.factor(&inputs[k]);
            }
        }
    }
    /// [`TipLoss::factor_and_slope`] of the first `count` lanes at once
    /// (a Jacobian assembly's stations in groups), each lane equal to the
    /// one-station result exactly; the default evaluates them one by one.
    fn factor_and_slope_lanes(
        &self,
        inputs: &[TipLossInput<T>; LANES],
        count: usize,
        out: &mut [(T, T); LANES],
    ) {
        for k in 0..count.min(LANES) {
            out[k] = self.factor_and_slope(&inputs[k]);
        }
    }
}

impl<T: Real, L: TipLoss<T> + ?Sized> TipLoss<T> for &L {
    fn factor(&self, input: &TipLossInput<T>) -> T {
        (**self).factor(input)
    }
    fn is_constant(&self) -> bool {
        (**self).is_constant()
    }
    fn inflow_slope(&self, input: &TipLossInput<T>) -> T {
        (**self).inflow_slope(input)
    }
    fn factor_and_slope(&self, input: &TipLossInput<T>) -> (T, T) {
        (**self).factor_and_slope(input)
    }
    fn factor_lanes(&self, inputs: &[TipLossInput<T>; LANES], active: &[bool; LANES], out: &mut [T; LANES]) {
        (**self).factor_lanes(inputs, active, out)
    }
    fn factor_and_slope_lanes(
        &self,
        inputs: &[TipLossInput<T>; LANES],
        count: usize,
        out: &mut [(T, T); LANES],
    ) {
        (**self).factor_and_slope_lanes(inputs, count, out)
    }
}

impl<T: Real, L: TipLoss<T> + ?Sized> TipLoss<T> for Box<L> {
    fn factor(&self, input: &TipLossInput<T>) -> T {
        (**self).factor(input)
    }
    fn is_constant(&self) -> bool {
        (**self).is_constant()
    }
    fn inflow_slope(&self, input: &TipLossInput<T>) -> T {
        (**self).inflow_slope(input)
    }
    fn factor_and_slope(&self, input: &TipLossInput<T>) -> (T, T) {
        (**self).factor_and_slope(input)
    }
    fn factor_lanes(&self, inputs: &[TipLossInput<T>; LANES], active: &[bool; LANES], out: &mut [T; LANES]) {
        (**self).factor_lanes(inputs, active, out)
    }
    fn factor_and_slope_lanes(
        &self,
        inputs: &[TipLossInput<T>; LANES],
        count: usize,
        out: &mut [(T, T); LANES],
    ) {
        (**self).factor_and_slope_lanes(inputs, count, out)
    }
}
