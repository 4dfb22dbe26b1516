//! Coupling models other than the paper's: the isolated rotor's station
//! coefficients (SPEC §5), independent rotors, Leishman's one-way model and
//! the coplanar limit.

use crate::traits::{Real, StationCoefficients};

/// The coupling trait's partial-derivative methods for a model that is
/// generic over every `Real` (a unit struct): exact, by running the model's
/// own formulas in `Tangent` numbers.
macro_rules! exact_partials_by_tangents {
    () => {
        fn upper_station_partials(
            &self,
            s: &crate::traits::UpperStationInput<T>,
        ) -> crate::traits::UpperStationPartials<T> {
            crate::traits::upper_partials_by_tangents(self, s)
        }
        fn lower_station_partials(
            &self,
            s: &crate::traits::LowerStationInput<T>,
        ) -> crate::traits::LowerStationPartials<T> {
            crate::traits::lower_partials_by_tangents(self, s)
        }
    };
}

/// Isolated rotor, standard momentum theory with far-wake area ratio ½
/// (SPEC §5): λ = ½ λ_c + ½ √(λ_c² + T/F), i.e. dC_T = 4 F λ (λ − λ_c) r dr.
pub fn isolated_coefficients<T: Real>(climb: T) -> StationCoefficients<T> {
    let half = T::constant(0.5);
    StationCoefficients {
        prefactor: half,
        offset: half * climb,
        radicand: climb * climb,
    }
}

/// Independent rotors: each station sees only its own rotor, as if the other
/// were absent (the no-interaction baseline). Both rotors follow SPEC §5.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct IndependentCoupling;

impl<T: Real> crate::traits::CoaxialCoupling<T> for IndependentCoupling {
    fn upper_station(&self, s: &crate::traits::UpperStationInput<T>) -> StationCoefficients<T> {
        isolated_coefficients(s.climb)
    }
    fn lower_station(&self, s: &crate::traits::LowerStationInput<T>) -> StationCoefficients<T> {
        isolated_coefficients(s.climb)
    }

    exact_partials_by_tangents!();
}

/// Leishman's one-way coaxial BEMT (Leishman & Ananthan 2006; Leishman,
/// *Principles of Helicopter Aerodynamics*, 2nd ed., §3.8): the upper rotor
/// is an isolated rotor (SPEC §5); the lower rotor's stations inside the
/// upper rotor's contracted slipstream (r_l ≤ K_u r_u,tip) see the
/// slipstream's velocity as an added climb inflow,
/// λ_c,eff = λ_c + λ_iu(r_l/K_u) / K_u² (continuity through the contracted
/// streamtube), and solve the isolated equation with it; outside, the lower
/// rotor is isolated too. The lower rotor does not act on the upper.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct LeishmanCoupling;

/// The climb inflow a lower station inside the upper slipstream sees:
/// λ_c + λ_iu / K_u².
pub fn slipstream_climb_inflow<T: Real>(climb: T, upper_induced: T, contraction: T) -> T {
    climb + upper_induced / (contraction * contraction)
}

impl<T: Real> crate::traits::CoaxialCoupling<T> for LeishmanCoupling {
    fn upper_station(&self, s: &crate::traits::UpperStationInput<T>) -> StationCoefficients<T> {
        isolated_coefficients(s.climb)
    }
    fn lower_station(&self, s: &crate::traits::LowerStationInput<T>) -> StationCoefficients<T> {
        if s.inside_upper_wake {
            isolated_coefficients(slipstream_climb_inflow(s.climb, s.upper_induced, s.contraction))
        } else {
            isolated_coefficients(s.climb)
        }
    }

    exact_partials_by_tangents!();
}

/// Both rotors in one plane, as one rotor of twice the blades sharing the
/// thrust (Payne's coplanar limit): at each radius the momentum balance
/// carries both rotors' loading, 4 F λ (λ − λ_c) = T_u + T_l, so each
/// station solves λ = λ_c/2 + ½ √(λ_c² + T_other/F_other + T_own/F). The
/// contraction is 1 (same plane) whatever the wake model says. F is each
/// rotor's own N_b-blade Prandtl factor (equal for both at convergence, as
/// both see the same inflow); the 2N_b-blade factor of the combined rotor is
/// slightly closer to 1 near the tip, a difference left out.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct CoplanarCoupling;

impl<T: Real> crate::traits::CoaxialCoupling<T> for CoplanarCoupling {
    fn upper_station(&self, s: &crate::traits::UpperStationInput<T>) -> StationCoefficients<T> {
        let mut c = isolated_coefficients(s.climb);
        c.radicand += s.lower_loading / s.lower_tip_loss;
        c
    }
    fn lower_station(&self, s: &crate::traits::LowerStationInput<T>) -> StationCoefficients<T> {
        let mut c = isolated_coefficients(s.climb);
        c.radicand += s.upper_loading / s.upper_tip_loss;
        c
    }
    fn fixed_contraction(&self) -> Option<T> {
        Some(T::one())
    }

    exact_partials_by_tangents!();
}
