//! Coaxial coupling: how each rotor's station momentum equation sees the other
//! rotor.
//!
//! Every coupling model in this crate, and the isolated rotor, writes a
//! station's momentum balance in one form,
//!
//! ```text
//! λ = D + P √(E + T_own / F)
//! ```
//!
//! where `T_own = dC_T/(r dr)` is the station's own blade-element loading,
//! F its tip-loss factor, and (P, D, E) are the [`StationCoefficients`] that
//! a coupling model computes from the other rotor's latest data. The driver
//! (the coupling iteration of SPEC §8) does the radial mapping through the
//! contracted wake and the interpolation; the model does the algebra.

use super::Real;

/// The coefficients of `λ = D + P √(E + T_own/F)` at one station.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationCoefficients<T> {
    /// P: the far-wake area factor in front of the square root (> 0).
    pub prefactor: T,
    /// D: every term outside the square root.
    pub offset: T,
    /// E: every term under the square root except the own loading.
    pub radicand: T,
}

/// The data an upper-rotor station sees (station r_u; the lower rotor's data
/// are taken at r_l = K_u r_u).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpperStationInput<T> {
    /// Climb inflow ratio λ_c.
    pub climb: T,
    /// Upper-to-lower contraction K_u (the wake model's output).
    pub contraction: T,
    /// Far-wake contraction K_t.
    pub far_wake_contraction: T,
    /// This station's induced inflow λ_iu = λ_u − λ_c from the previous sweep.
    pub own_induced_previous: T,
    /// The lower rotor's loading at r_l: T_l = q_l(r_l) / r_l.
    pub lower_loading: T,
    /// The lower rotor's total inflow λ_l at r_l (held at the end station's
    /// value outside the lower rotor's station range).
    pub lower_inflow: T,
    /// The lower rotor's tip-loss factor at r_l (held likewise).
    pub lower_tip_loss: T,
}

/// The data a lower-rotor station sees (station r_l; the upper rotor's data
/// are taken at r_u = r_l / K_u).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowerStationInput<T> {
    /// Climb inflow ratio λ_c.
    pub climb: T,
    /// Upper-to-lower contraction K_u.
    pub contraction: T,
    /// Far-wake contraction K_t.
    pub far_wake_contraction: T,
    /// Whether r_l ≤ K_u r_u,tip (inside the upper rotor's contracted wake).
    pub inside_upper_wake: bool,
    /// The upper rotor's loading at r_u: T_u' = q_u(r_u) / r_u (0 outside).
    pub upper_loading: T,
    /// The upper rotor's induced inflow λ_iu at r_u (0 outside the wake).
    pub upper_induced: T,
    /// The upper rotor's tip-loss factor at r_u (1 outside the wake).
    pub upper_tip_loss: T,
}

/// A coaxial coupling model: turns the other rotor's data into the
/// coefficients of each station's momentum equation.
pub trait CoaxialCoupling<T: Real> {
    /// Coefficients of an upper-rotor station.
    fn upper_station(&self, input: &UpperStationInput<T>) -> StationCoefficients<T>;
    /// Coefficients of a lower-rotor station.
    fn lower_station(&self, input: &LowerStationInput<T>) -> StationCoefficients<T>;
    /// A contraction that this model imposes whatever the wake model says
    /// (1 for rotors in one plane); `None` to use the wake model.
    fn fixed_contraction(&self) -> Option<T> {
        None
    }
}

impl<T: Real, C: CoaxialCoupling<T> + ?Sized> CoaxialCoupling<T> for &C {
    fn upper_station(&self, input: &UpperStationInput<T>) -> StationCoefficients<T> {
        (**self).upper_station(input)
    }
    fn lower_station(&self, input: &LowerStationInput<T>) -> StationCoefficients<T> {
        (**self).lower_station(input)
    }
    fn fixed_contraction(&self) -> Option<T> {
        (**self).fixed_contraction()
    }
}

impl<T: Real, C: CoaxialCoupling<T> + ?Sized> CoaxialCoupling<T> for Box<C> {
    fn upper_station(&self, input: &UpperStationInput<T>) -> StationCoefficients<T> {
        (**self).upper_station(input)
    }
    fn lower_station(&self, input: &LowerStationInput<T>) -> StationCoefficients<T> {
        (**self).lower_station(input)
    }
    fn fixed_contraction(&self) -> Option<T> {
        (**self).fixed_contraction()
    }
}
