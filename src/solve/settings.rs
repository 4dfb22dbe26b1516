//! Solver settings: tolerances and caps of every iteration.

use crate::formulation::nested::CouplingTolerance;
use crate::inflow::StationTolerance;
use crate::traits::Real;
use crate::trim::{Broyden, Newton};

/// How a coaxial point is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CoaxialMethod {
    /// The paper's method: the coupling iteration (contract §8) inside the
    /// trim solver `S` (contract §9), nothing else. Isolated trims by `S` over
    /// full station solves. The only method that records the coupling
    /// iteration's convergence history (Fig. 8).
    Nested,
    /// The paper's method, and where it fails (the coupling does not
    /// settle, or the trim stops), the monolithic Newton solve from a cold
    /// start.
    NestedThenNewton,
    /// The monolithic Newton solve only
    /// ([`crate::formulation::monolithic::MonolithicResidual`]).
    Newton,
    /// The default: the monolithic Newton solve, and where it fails the
    /// paper's nested solve. Both solve the same discrete equations (the
    /// coupling iteration's fixed point, contract §6-8); Newton reaches it in
    /// 2-5 iterations with the exact Jacobian instead of about a hundred
    /// coupling sweeps, and to a tighter residual (docs/MODEL.md).
    #[default]
    NewtonThenNested,
}

/// Every tolerance of a solve. `S` is the trim solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings<T, S = Broyden<T>> {
    /// Each station's λ-F fixed point.
    pub station: StationTolerance<T>,
    /// The rotor-to-rotor coupling iteration.
    pub coupling: CouplingTolerance<T>,
    /// The trim solver of the paper's nested solve (isolated and coaxial
    /// trims). It does every trim with [`CoaxialMethod::Nested`]
    /// ([`SolverSettings::nested`]) and the first attempt with
    /// [`CoaxialMethod::NestedThenNewton`]; with the default
    /// [`CoaxialMethod::NewtonThenNested`] it runs only where Newton fails.
    pub trim: S,
    /// The monolithic Newton solver of the coaxial pair.
    pub newton: Newton<T>,
    /// Which of the two solves a coaxial point.
    pub method: CoaxialMethod,
}

impl<T: Real, S> SolverSettings<T, S> {
    /// The paper's nested solve with `trim` as its trim solver, every other
    /// setting at its default: the way to have a trim solver of one's own
    /// do the trim (with the default [`CoaxialMethod::NewtonThenNested`],
    /// the trim solver runs only where Newton fails).
    pub fn nested(trim: S) -> Self {
        Self {
            station: StationTolerance::default(),
            coupling: CouplingTolerance::default(),
            trim,
            newton: Newton::default(),
            method: CoaxialMethod::Nested,
        }
    }
}

impl<T: Real> Default for SolverSettings<T> {
    fn default() -> Self {
        Self {
            station: StationTolerance::default(),
            coupling: CouplingTolerance::default(),
            trim: Broyden::default(),
            newton: Newton::default(),
            method: CoaxialMethod::default(),
        }
    }
}
