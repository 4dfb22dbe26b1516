//! Wake-contraction models: the upper rotor's slipstream radius at the lower
//! rotor's plane.

use super::Real;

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
}

impl<T: Real, W: WakeContraction<T> + ?Sized> WakeContraction<T> for &W {
    fn upper_to_lower_contraction(&self, input: &WakeInput<T>) -> T {
        (**self).upper_to_lower_contraction(input)
    }
}

impl<T: Real, W: WakeContraction<T> + ?Sized> WakeContraction<T> for Box<W> {
    fn upper_to_lower_contraction(&self, input: &WakeInput<T>) -> T {
        (**self).upper_to_lower_contraction(input)
    }
}
