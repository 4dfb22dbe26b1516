//! Wake-contraction models: the upper rotor's slipstream radius at the lower
//! rotor's plane.

use super::Real;
use super::tangent::central_difference;

/// What a wake-contraction model may use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WakeInput<T> {
    /// Axial separation over the radius, Z/R = 2 Z/d (≥ 0).
    pub separation_over_radius: T,
    /// The upper rotor's current thrust coefficient (the coupling iterate).
    pub upper_thrust: T,
    /// The upper rotor's thrust-weighted solidity.
    pub upper_solidity: T,
    /// The upper rotor's linear twist, degrees per unit r (negative for wash-out).
    pub upper_twist_deg: T,
    /// The upper rotor's blade count.
    pub upper_blades: T,
}

/// Maps a separation (and the upper rotor's state) to the upper-to-lower
/// contraction ratio `K_u = y_3 / y_1` (the paper's first meaning of K_u).
pub trait WakeContraction<T: Real> {
    /// The contraction ratio at the lower rotor's plane. Must be finite and
    /// positive for every finite input.
    fn upper_to_lower_contraction(&self, input: &WakeInput<T>) -> T;
    /// ∂K_u/∂C_T,u and ∂K_u/∂θ_tw at `input` (for exact Jacobians). The
    /// default is central differences; the built-in models give them exactly.
    fn contraction_slopes(&self, input: &WakeInput<T>) -> WakeSlopes<T> {
        WakeSlopes {
            thrust: central_difference(
                |upper_thrust| {
                    self.upper_to_lower_contraction(&WakeInput {
                        upper_thrust,
                        ..*input
                    })
                },
                input.upper_thrust,
            ),
            twist_deg: central_difference(
                |upper_twist_deg| {
                    self.upper_to_lower_contraction(&WakeInput {
                        upper_twist_deg,
                        ..*input
                    })
                },
                input.upper_twist_deg,
            ),
        }
    }
}

/// The partial derivatives of K_u that the monolithic Newton solver needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WakeSlopes<T> {
    /// ∂K_u/∂C_T,u.
    pub thrust: T,
    /// ∂K_u/∂θ_tw (per degree per unit r).
    pub twist_deg: T,
}

impl<T: Real, W: WakeContraction<T> + ?Sized> WakeContraction<T> for &W {
    fn upper_to_lower_contraction(&self, input: &WakeInput<T>) -> T {
        (**self).upper_to_lower_contraction(input)
    }
    fn contraction_slopes(&self, input: &WakeInput<T>) -> WakeSlopes<T> {
        (**self).contraction_slopes(input)
    }
}

impl<T: Real, W: WakeContraction<T> + ?Sized> WakeContraction<T> for Box<W> {
    fn upper_to_lower_contraction(&self, input: &WakeInput<T>) -> T {
        (**self).upper_to_lower_contraction(input)
    }
    fn contraction_slopes(&self, input: &WakeInput<T>) -> WakeSlopes<T> {
        (**self).contraction_slopes(input)
    }
}
