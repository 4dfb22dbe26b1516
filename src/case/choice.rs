//! The models a case selects at run time: one enum per plug-in trait,
//! dispatching to the chosen model, and the coaxial pair built from them.

use crate::inflow::{
    BiotSavartCoupling, CoplanarCoupling, IndependentCoupling, LeishmanCoupling, PaperCoupling,
    VortexCoupling,
};
use crate::models::{
    CoaxialRotor, LinearPolar, NoTipLoss, PrandtlTipLoss, PrandtlTipRootLoss, TabulatedPolar,
};
use crate::traits::kernels::LANES;
use crate::traits::{
    CoaxialCoupling, LowerStationInput, LowerStationPartials, StationCoefficients, UpperStationInput,
    UpperStationPartials, WakeSlopes,
};
use crate::traits::{LinearLift, Polar, Real, TipLoss, TipLossInput, WakeContraction, WakeInput};
use crate::wake::IdealContraction;
use crate::wake::{ConstantContraction, Landgrebe};

/// The polar a case selects.
#[derive(Debug, Clone, PartialEq)]
pub enum PolarChoice {
    /// The linear polar.
    Linear(LinearPolar<f64>),
    /// A tabulated polar.
    Table(TabulatedPolar<f64>),
}

impl Polar<f64> for PolarChoice {
    fn cl(&self, alpha: f64) -> f64 {
        match self {
            Self::Linear(p) => p.cl(alpha),
            Self::Table(p) => p.cl(alpha),
        }
    }
    fn cd(&self, alpha: f64) -> f64 {
        match self {
            Self::Linear(p) => p.cd(alpha),
            Self::Table(p) => p.cd(alpha),
        }
    }
    fn linear_lift(&self) -> Option<LinearLift<f64>> {
        match self {
            Self::Linear(p) => p.linear_lift(),
            Self::Table(_) => None,
        }
    }
    fn cl_slope(&self, alpha: f64) -> f64 {
        match self {
            Self::Linear(p) => p.cl_slope(alpha),
            Self::Table(p) => p.cl_slope(alpha),
        }
    }
    fn cd_slope(&self, alpha: f64) -> f64 {
        match self {
            Self::Linear(p) => p.cd_slope(alpha),
            Self::Table(p) => p.cd_slope(alpha),
        }
    }
}

/// The tip-loss model a case selects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TipLossChoice {
    /// Prandtl.
    Prandtl,
    /// Prandtl tip and root.
    PrandtlTipRoot,
    /// None.
    None,
}

impl TipLoss<f64> for TipLossChoice {
    fn factor(&self, input: &TipLossInput<f64>) -> f64 {
        match self {
            Self::Prandtl => PrandtlTipLoss.factor(input),
            Self::PrandtlTipRoot => PrandtlTipRootLoss.factor(input),
            Self::None => TipLoss::<f64>::factor(&NoTipLoss, input),
        }
    }
    fn is_constant(&self) -> bool {
        matches!(self, Self::None)
    }
    fn inflow_slope(&self, input: &TipLossInput<f64>) -> f64 {
        match self {
            Self::Prandtl => PrandtlTipLoss.inflow_slope(input),
            Self::PrandtlTipRoot => PrandtlTipRootLoss.inflow_slope(input),
            Self::None => 0.0,
        }
    }
    fn factor_and_slope(&self, input: &TipLossInput<f64>) -> (f64, f64) {
        match self {
            Self::Prandtl => PrandtlTipLoss.factor_and_slope(input),
            Self::PrandtlTipRoot => PrandtlTipRootLoss.factor_and_slope(input),
            Self::None => (1.0, 0.0),
        }
    }
    fn factor_lanes(
        &self,
        inputs: &[TipLossInput<f64>; LANES],
        active: &[bool; LANES],
        out: &mut [f64; LANES],
    ) {
        match self {
            Self::Prandtl => PrandtlTipLoss.factor_lanes(inputs, active, out),
            Self::PrandtlTipRoot => PrandtlTipRootLoss.factor_lanes(inputs, active, out),
            Self::None => NoTipLoss.factor_lanes(inputs, active, out),
        }
    }
    fn factor_and_slope_lanes(
        &self,
        inputs: &[TipLossInput<f64>; LANES],
        count: usize,
        out: &mut [(f64, f64); LANES],
    ) {
        match self {
            Self::Prandtl => PrandtlTipLoss.factor_and_slope_lanes(inputs, count, out),
            Self::PrandtlTipRoot => PrandtlTipRootLoss.factor_and_slope_lanes(inputs, count, out),
            Self::None => NoTipLoss.factor_and_slope_lanes(inputs, count, out),
        }
    }
}

/// The wake model a case selects (in f64; in other `Real` types for the
/// sensitivities' dual numbers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WakeChoice<T = f64> {
    /// Landgrebe.
    Landgrebe(Landgrebe<T>),
    /// Ideal momentum.
    Ideal,
    /// Constant.
    Constant(ConstantContraction<T>),
}

impl<T: Real> WakeContraction<T> for WakeChoice<T> {
    fn upper_to_lower_contraction(&self, input: &WakeInput<T>) -> T {
        match self {
            Self::Landgrebe(w) => w.upper_to_lower_contraction(input),
            Self::Ideal => IdealContraction.upper_to_lower_contraction(input),
            Self::Constant(w) => w.upper_to_lower_contraction(input),
        }
    }
    fn contraction_slopes(&self, input: &WakeInput<T>) -> WakeSlopes<T> {
        match self {
            Self::Landgrebe(w) => w.contraction_slopes(input),
            Self::Ideal => IdealContraction.contraction_slopes(input),
            Self::Constant(w) => w.contraction_slopes(input),
        }
    }
}

/// The coupling model a case selects (in f64; in other `Real` types for
/// the sensitivities' dual numbers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CouplingChoice<T = f64> {
    /// The paper's.
    Paper(PaperCoupling<T>),
    /// Leishman's one-way.
    Leishman,
    /// Independent rotors.
    Independent,
    /// Coplanar.
    Coplanar,
    /// The two-way vortex-theory coupling (no empirical constant).
    Vortex,
    /// The vortex-theory coupling seen off the axis by Biot-Savart (no
    /// constant fitted to coaxial data).
    BiotSavart,
}

impl<T: Real> CoaxialCoupling<T> for CouplingChoice<T> {
    fn upper_station(&self, s: &UpperStationInput<T>) -> StationCoefficients<T> {
        match self {
            Self::Paper(c) => c.upper_station(s),
            Self::Leishman => LeishmanCoupling.upper_station(s),
            Self::Independent => IndependentCoupling.upper_station(s),
            Self::Coplanar => CoplanarCoupling.upper_station(s),
            Self::Vortex => VortexCoupling.upper_station(s),
            Self::BiotSavart => BiotSavartCoupling.upper_station(s),
        }
    }
    fn lower_station(&self, s: &LowerStationInput<T>) -> StationCoefficients<T> {
        match self {
            Self::Paper(c) => c.lower_station(s),
            Self::Leishman => LeishmanCoupling.lower_station(s),
            Self::Independent => IndependentCoupling.lower_station(s),
            Self::Coplanar => CoplanarCoupling.lower_station(s),
            Self::Vortex => VortexCoupling.lower_station(s),
            Self::BiotSavart => BiotSavartCoupling.lower_station(s),
        }
    }
    fn fixed_contraction(&self) -> Option<T> {
        match self {
            Self::Coplanar => CoaxialCoupling::<T>::fixed_contraction(&CoplanarCoupling),
            _ => None,
        }
    }
    fn samples_beyond_upper_wake(&self) -> bool {
        match self {
            Self::BiotSavart => CoaxialCoupling::<T>::samples_beyond_upper_wake(&BiotSavartCoupling),
            _ => false,
        }
    }
    fn upper_station_partials(&self, s: &UpperStationInput<T>) -> UpperStationPartials<T> {
        match self {
            Self::Paper(c) => c.upper_station_partials(s),
            Self::Leishman => LeishmanCoupling.upper_station_partials(s),
            Self::Independent => IndependentCoupling.upper_station_partials(s),
            Self::Coplanar => CoplanarCoupling.upper_station_partials(s),
            Self::Vortex => VortexCoupling.upper_station_partials(s),
            Self::BiotSavart => BiotSavartCoupling.upper_station_partials(s),
        }
    }
    fn lower_station_partials(&self, s: &LowerStationInput<T>) -> LowerStationPartials<T> {
        match self {
            Self::Paper(c) => c.lower_station_partials(s),
            Self::Leishman => LeishmanCoupling.lower_station_partials(s),
            Self::Independent => IndependentCoupling.lower_station_partials(s),
            Self::Coplanar => CoplanarCoupling.lower_station_partials(s),
            Self::Vortex => VortexCoupling.lower_station_partials(s),
            Self::BiotSavart => BiotSavartCoupling.lower_station_partials(s),
        }
    }
}

/// The coaxial pair a case builds.
pub type CaseCoaxial = CoaxialRotor<f64, PolarChoice, TipLossChoice, WakeChoice, CouplingChoice>;
