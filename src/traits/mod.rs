//! The plug-in points of the model: small, orthogonal traits.
//!
//! A polar knows nothing of rotors, a tip-loss model knows one station, a wake
//! model maps a separation to a contraction, a coupling model turns the other
//! rotor's data into the coefficients of a station's momentum equation, and a
//! trim solver finds a root of a residual it knows nothing about. The paper's
//! model is one combination: [`crate::models::LinearPolar`],
//! [`crate::models::PrandtlTipLoss`], [`crate::wake::Landgrebe`],
//! [`crate::inflow::PaperCoupling`] and [`crate::trim::Broyden`].

mod coupling;
pub mod kernels;
mod polar;
mod real;
mod tangent;
mod tip_loss;
mod trim;
mod wake;

pub use coupling::{
    CoaxialCoupling, LowerStationInput, LowerStationPartials, StationCoefficients, UpperStationInput,
    UpperStationPartials, lower_partials_by_tangents, upper_partials_by_tangents,
};
pub use polar::{LinearLift, Polar};
pub use real::Real;
pub use tangent::{Tangent, central_difference, derivative};
pub use tip_loss::{TipLoss, TipLossInput};
pub use trim::{Residual, ResidualFailure, StopReason, TrimOutcome, TrimSolver};
pub use wake::{WakeContraction, WakeInput, WakeSlopes};
