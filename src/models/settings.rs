//! Solver settings: tolerances and caps of every iteration.

use crate::inflow::StationTolerance;
use crate::traits::Real;
use crate::trim::{Broyden, Newton};

/// Convergence of the coupling iteration (SPEC §8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingTolerance<T> {
    /// |ΔC_T| between sweeps, both rotors (paper: 7e-10).
    pub ct: T,
    /// |ΔC_P| between sweeps, both rotors (paper: 7e-11).
    pub cp: T,
    /// Cap on sweeps; reaching it is an error.
    pub max_sweeps: usize,
    /// λ-F fixed-point iterations per station per sweep. 0 (the default)
    /// updates each station's F once per sweep from its previous inflow, so
    /// that the sweeps converge λ and F together; the converged solution is
    /// the same, to the coupling tolerance.
    pub station_iterations: usize,
}

impl<T: Real> Default for CouplingTolerance<T> {
    fn default() -> Self {
        Self {
            ct: T::constant(7e-10),
            cp: T::constant(7e-11),
            max_sweeps: 500,
            station_iterations: 0,
        }
    }
}

impl<T: Real> CouplingTolerance<T> {
    /// The tolerances in force for coefficients of size `ct`, `cp`: the
    /// configured ones, raised to a rounding floor of 16 ε times the value
    /// where the precision cannot reach them (f32 cannot reach 7e-10 on a
    /// C_T of 0.01).
    pub fn effective(&self, ct: T, cp: T) -> (T, T) {
        let floor = T::epsilon() * T::constant(16.0);
        (self.ct.max(floor * ct.abs()), self.cp.max(floor * cp.abs()))
    }
}

/// How a coaxial point is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CoaxialMethod {
    /// The paper's method: the coupling iteration (SPEC §8) inside the
    /// trim solver `S` (SPEC §9), nothing else. Isolated trims by `S` over
    /// full station solves. The only method that records the coupling
    /// iteration's convergence history (Fig. 8).
    Nested,
    /// The paper's method, and where it fails (the coupling does not
    /// settle, or the trim stops), the monolithic Newton solve from a cold
    /// start.
    NestedThenNewton,
    /// The monolithic Newton solve only ([`crate::models::MonolithicResidual`]).
    Newton,
    /// The default: the monolithic Newton solve, and where it fails the
    /// paper's nested solve. Both solve the same discrete equations (the
    /// coupling iteration's fixed point, SPEC §6-8); Newton reaches it in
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
    /// The trim solver (isolated and coaxial trims).
    pub trim: S,
    /// The monolithic Newton solver of the coaxial pair.
    pub newton: Newton<T>,
    /// Which of the two solves a coaxial point.
    pub method: CoaxialMethod,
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
