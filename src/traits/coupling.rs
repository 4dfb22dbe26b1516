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
//! (the coupling iteration of contract §8) does the radial mapping through the
//! contracted wake and the interpolation; the model does the algebra.

use super::Real;
use super::tangent::{Tangent, central_difference};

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
    /// Axial separation over the upper rotor's radius, ζ = Z/R = 2 Z/d.
    pub separation_over_radius: T,
    /// This station's radius r_u (by R, as the grids).
    pub radius: T,
    /// The lower rotor's tip radius r_tip,l (by R).
    pub other_tip_radius: T,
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
    /// Axial separation over the upper rotor's radius, ζ = Z/R = 2 Z/d.
    pub separation_over_radius: T,
    /// This station's radius r_l (by R, as the grids).
    pub radius: T,
    /// The upper rotor's tip radius r_tip,u (by R; its wake's radius at the
    /// lower plane is K_u r_tip,u).
    pub other_tip_radius: T,
    /// Whether r_l ≤ K_u r_u,tip (inside the upper rotor's contracted wake).
    pub inside_upper_wake: bool,
    /// The upper rotor's loading at r_u: T_u' = q_u(r_u) / r_u (0 outside;
    /// for a model that [`CoaxialCoupling::samples_beyond_upper_wake`], the
    /// upper rotor's data at its tip r_u = r_tip,u there).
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
    /// Whether a lower station outside the upper rotor's contracted wake
    /// (r_l > K_u r_tip,u) still samples the upper rotor, at its tip
    /// r_u = r_tip,u (the pair map clamps r_l/K_u to the upper span): for a
    /// model whose slipstream has no sharp edge. `false` (the default):
    /// outside, it sees no loading, no induced inflow and F = 1.
    fn samples_beyond_upper_wake(&self) -> bool {
        false
    }
    /// ∂(P, D, E)/∂ each input of an upper station (for the monolithic
    /// Newton solver's exact Jacobian). The default is central differences;
    /// the built-in models give them exactly ([`upper_partials_by_tangents`]).
    fn upper_station_partials(&self, s: &UpperStationInput<T>) -> UpperStationPartials<T> {
        let f = |g: &dyn Fn(T) -> UpperStationInput<T>, x: T| {
            coefficient_difference(|v| self.upper_station(&g(v)), x)
        };
        UpperStationPartials {
            own_induced: f(
                &|v| UpperStationInput {
                    own_induced_previous: v,
                    ..*s
                },
                s.own_induced_previous,
            ),
            lower_loading: f(
                &|v| UpperStationInput {
                    lower_loading: v,
                    ..*s
                },
                s.lower_loading,
            ),
            lower_inflow: f(
                &|v| UpperStationInput {
                    lower_inflow: v,
                    ..*s
                },
                s.lower_inflow,
            ),
            lower_tip_loss: f(
                &|v| UpperStationInput {
                    lower_tip_loss: v,
                    ..*s
                },
                s.lower_tip_loss,
            ),
            contraction: f(&|v| UpperStationInput { contraction: v, ..*s }, s.contraction),
        }
    }
    /// ∂(P, D, E)/∂ each input of a lower station; the default is central
    /// differences, the built-in models are exact ([`lower_partials_by_tangents`]).
    fn lower_station_partials(&self, s: &LowerStationInput<T>) -> LowerStationPartials<T> {
        let f = |g: &dyn Fn(T) -> LowerStationInput<T>, x: T| {
            coefficient_difference(|v| self.lower_station(&g(v)), x)
        };
        LowerStationPartials {
            upper_loading: f(
                &|v| LowerStationInput {
                    upper_loading: v,
                    ..*s
                },
                s.upper_loading,
            ),
            upper_induced: f(
                &|v| LowerStationInput {
                    upper_induced: v,
                    ..*s
                },
                s.upper_induced,
            ),
            upper_tip_loss: f(
                &|v| LowerStationInput {
                    upper_tip_loss: v,
                    ..*s
                },
                s.upper_tip_loss,
            ),
            contraction: f(&|v| LowerStationInput { contraction: v, ..*s }, s.contraction),
        }
    }
}

/// ∂(P, D, E) of an upper station with respect to each of its inputs
/// (each field holds the three partials as a [`StationCoefficients`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpperStationPartials<T> {
    /// With respect to the station's own induced inflow λ_iu.
    pub own_induced: StationCoefficients<T>,
    /// With respect to the lower rotor's loading T_l.
    pub lower_loading: StationCoefficients<T>,
    /// With respect to the lower rotor's inflow λ_l.
    pub lower_inflow: StationCoefficients<T>,
    /// With respect to the lower rotor's tip-loss factor.
    pub lower_tip_loss: StationCoefficients<T>,
    /// With respect to the contraction K_u.
    pub contraction: StationCoefficients<T>,
}

/// ∂(P, D, E) of a lower station with respect to each of its inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowerStationPartials<T> {
    /// With respect to the upper rotor's loading T_u'.
    pub upper_loading: StationCoefficients<T>,
    /// With respect to the upper rotor's induced inflow λ_iu.
    pub upper_induced: StationCoefficients<T>,
    /// With respect to the upper rotor's tip-loss factor.
    pub upper_tip_loss: StationCoefficients<T>,
    /// With respect to the contraction K_u.
    pub contraction: StationCoefficients<T>,
}

fn coefficient_difference<T: Real>(f: impl Fn(T) -> StationCoefficients<T>, x: T) -> StationCoefficients<T> {
    StationCoefficients {
        prefactor: central_difference(|v| f(v).prefactor, x),
        offset: central_difference(|v| f(v).offset, x),
        radicand: central_difference(|v| f(v).radicand, x),
    }
}

fn slopes<T: Real>(c: StationCoefficients<Tangent<T>>) -> StationCoefficients<T> {
    StationCoefficients {
        prefactor: c.prefactor.slope,
        offset: c.offset.slope,
        radicand: c.radicand.slope,
    }
}

/// Exact upper-station partials of a coupling model that also runs in
/// [`Tangent`] numbers (`lifted`, the same model with its constants lifted):
/// one evaluation per input, each seeded in turn.
pub fn upper_partials_by_tangents<T: Real, C: CoaxialCoupling<Tangent<T>>>(
    lifted: &C,
    s: &UpperStationInput<T>,
) -> UpperStationPartials<T> {
    let at = |k: usize| {
        slopes(lifted.upper_station(&UpperStationInput {
            climb: Tangent::constant(s.climb),
            contraction: Tangent::seeded(s.contraction, k == 4),
            far_wake_contraction: Tangent::constant(s.far_wake_contraction),
            separation_over_radius: Tangent::constant(s.separation_over_radius),
            radius: Tangent::constant(s.radius),
            other_tip_radius: Tangent::constant(s.other_tip_radius),
            own_induced_previous: Tangent::seeded(s.own_induced_previous, k == 0),
            lower_loading: Tangent::seeded(s.lower_loading, k == 1),
            lower_inflow: Tangent::seeded(s.lower_inflow, k == 2),
            lower_tip_loss: Tangent::seeded(s.lower_tip_loss, k == 3),
        }))
    };
    UpperStationPartials {
        own_induced: at(0),
        lower_loading: at(1),
        lower_inflow: at(2),
        lower_tip_loss: at(3),
        contraction: at(4),
    }
}

/// Exact lower-station partials by [`Tangent`] numbers, as
/// [`upper_partials_by_tangents`].
pub fn lower_partials_by_tangents<T: Real, C: CoaxialCoupling<Tangent<T>>>(
    lifted: &C,
    s: &LowerStationInput<T>,
) -> LowerStationPartials<T> {
    let at = |k: usize| {
        slopes(lifted.lower_station(&LowerStationInput {
            climb: Tangent::constant(s.climb),
            contraction: Tangent::seeded(s.contraction, k == 3),
            far_wake_contraction: Tangent::constant(s.far_wake_contraction),
            separation_over_radius: Tangent::constant(s.separation_over_radius),
            radius: Tangent::constant(s.radius),
            other_tip_radius: Tangent::constant(s.other_tip_radius),
            inside_upper_wake: s.inside_upper_wake,
            upper_loading: Tangent::seeded(s.upper_loading, k == 0),
            upper_induced: Tangent::seeded(s.upper_induced, k == 1),
            upper_tip_loss: Tangent::seeded(s.upper_tip_loss, k == 2),
        }))
    };
    LowerStationPartials {
        upper_loading: at(0),
        upper_induced: at(1),
        upper_tip_loss: at(2),
        contraction: at(3),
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
    fn samples_beyond_upper_wake(&self) -> bool {
        (**self).samples_beyond_upper_wake()
    }
    fn upper_station_partials(&self, s: &UpperStationInput<T>) -> UpperStationPartials<T> {
        (**self).upper_station_partials(s)
    }
    fn lower_station_partials(&self, s: &LowerStationInput<T>) -> LowerStationPartials<T> {
        (**self).lower_station_partials(s)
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
    fn samples_beyond_upper_wake(&self) -> bool {
        (**self).samples_beyond_upper_wake()
    }
    fn upper_station_partials(&self, s: &UpperStationInput<T>) -> UpperStationPartials<T> {
        (**self).upper_station_partials(s)
    }
    fn lower_station_partials(&self, s: &LowerStationInput<T>) -> LowerStationPartials<T> {
        (**self).lower_station_partials(s)
    }
}
