//! Inflow: the station momentum equations (isolated, SPEC §5; coaxial,
//! eqs. 17-19 / SPEC §6) and the solver of one rotor's stations.

mod paper;
mod rotor;
mod station;

pub use paper::{PaperCoupling, UpperPrefactor};
pub use rotor::{RotorInflow, SectionPolars, solve_rotor_stations};
pub use station::{
    StationSetup, StationSolution, StationTolerance, angle_of_attack, blade_element_loading, inflow_angle,
    momentum_residual, solve_bracketed, solve_linear_lift, solve_station,
};

use crate::traits::{Real, StationCoefficients};

/// Isolated rotor, standard momentum theory with far-wake area ratio ½
/// (SPEC §5): λ = ½ λ_c + ½ √(λ_c² + T/F), i.e. dC_T = 4 F λ (λ − λ_c) r dr.
pub fn isolated_coefficients<T: Real>(climb: T) -> StationCoefficients<T> {
    let half = T::from_f64(0.5);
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
}
