//! The physics of one station and one rotor, and of how two rotors see
//! each other: the station momentum equation in the common form
//! λ = D + P √(E + T/F) (isolated, contract §5; coaxial, eqs. 17-19 / contract §6)
//! with its roots and residual, one rotor's station pass and blade-element
//! sums, the coupling models that give (P, D, E), and the pair map that
//! samples the other rotor at the contracted radius.

mod biot_savart;
mod coupling;
mod edge;
mod element;
mod locals;
mod pair;
mod paper;
mod rotor;
mod station;

pub use crate::models::WakeEdge;
pub use biot_savart::{BiotSavartCoupling, CORE_OVER_RADIUS, slipstream_profile, upstream_tube_weight};
pub use coupling::{
    CoplanarCoupling, IndependentCoupling, LeishmanCoupling, isolated_coefficients, slipstream_climb_inflow,
};
pub use coupling::{
    VortexCoupling, cylinder_upstream_weight, mean_induced_inflow, own_induced_inflow, upstream_climb_inflow,
};
pub(crate) use edge::{
    PartSlopes, lower_split_at, lower_split_correction, off_lower_span, part_slopes,
    split_annulus_correction, splits, station_split_correction, upper_split_at, upper_split_correction,
    upper_station_split_correction,
};
pub(crate) use locals::{RotorLocals, rotor_locals, rotor_values};
#[cfg(feature = "derivatives")]
pub(crate) use locals::{SumSlopes, sum_slopes};
pub use pair::CoaxialState;
pub(crate) use pair::{PairMap, RotorView, Sample, lower_coefficients, outside_upper_wake};
pub use paper::{PaperCoupling, UpperPrefactor};
pub use rotor::{CtCp, RotorInflow, solve_rotor_stations};
pub(crate) use station::{StationResidual, station_residual};
pub use station::{
    StationSolution, StationTolerance, angle_of_attack, blade_element_loading, inflow_angle,
    momentum_residual, solve_bracketed, solve_linear_lift, solve_station,
};
