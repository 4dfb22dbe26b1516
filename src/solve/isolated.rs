//! The isolated rotor's drivers (contract §5): solved at a collective, and
//! trimmed to a thrust by the bordered Newton system or, when the settings
//! ask for the paper's method or Newton fails, by the trim solver.

use super::converged;
use super::fallback::by_method;
use super::results::{IsolatedSolution, RotorPerformance, Sections};
use super::settings::{CoaxialMethod, SolverSettings};
use super::starts::collective_guess;
use crate::checks::{check_climb, check_collective, check_thrust};
use crate::error::SolveError;
use crate::formulation::isolated::{IsolatedSystem, IsolatedTrim, isolated_pass};
use crate::inflow::{RotorInflow, RotorLocals};
use crate::models::RotorModel;
use crate::traits::{Polar, Real, Residual, TipLoss, TrimSolver};
use std::cell::Cell;

impl<T: Real, P: Polar<T>, L: TipLoss<T>> RotorModel<T, P, L> {
    fn isolated_result(
        &self,
        collective: T,
        climb: T,
        state: RotorInflow<T>,
        iterations: usize,
        residual: T,
    ) -> Result<IsolatedSolution<T>, SolveError> {
        let solution = IsolatedSolution {
            climb_ratio: climb,
            performance: RotorPerformance::from_inflow(&state, collective),
            sections: Sections::from_owned_inflow(self.grid(), state),
            trim_iterations: iterations,
            trim_residual: residual,
        };
        if solution.performance.is_finite() && solution.sections.is_finite() && residual.is_finite() {
            Ok(solution)
        } else {
            Err(SolveError::NonFinite {
                what: "an isolated-rotor output".into(),
                sweeps: 0,
            })
        }
    }

    /// The isolated rotor at collective `collective` (radians, pitch at
    /// 0.75 R) and climb ratio λ_c (contract §5).
    pub fn solve_isolated<S>(
        &self,
        collective: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<IsolatedSolution<T>, SolveError> {
        check_collective("collective", collective)?;
        check_climb(climb)?;
        let mut state = RotorInflow::for_full_pass(self.grid().len(), climb);
        isolated_pass(self, collective, climb, &settings.station, &mut state);
        self.isolated_result(collective, climb, state, 0, T::zero())
    }

    /// The isolated rotor trimmed to thrust `ct` at climb ratio λ_c, by the
    /// fallback policy of every solve (the `method` of the settings) with
    /// the isolated rotor's two formulations: Newton on the bordered
    /// system, and the trim solver of the settings over full station passes. The isolated
    /// rotor has no coupling iteration to fail, so every method but the
    /// paper's ([`CoaxialMethod::Nested`]: the trim solver alone) tries
    /// Newton first; when both fail, the trim solver's error is reported.
    pub fn trim_isolated<S: TrimSolver<T>>(
        &self,
        ct: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<IsolatedSolution<T>, SolveError> {
        self.trim_isolated_in(ct, climb, settings, &Cell::default())
    }

    /// [`RotorModel::trim_isolated`] with the bordered Newton system's
    /// station buffers taken from `locals` and left there (for the next
    /// solve of a rotor of as many stations; any content works).
    pub(crate) fn trim_isolated_in<S: TrimSolver<T>>(
        &self,
        ct: T,
        climb: T,
        settings: &SolverSettings<T, S>,
        locals: &Cell<RotorLocals<T>>,
    ) -> Result<IsolatedSolution<T>, SolveError> {
        check_thrust(ct)?;
        check_climb(climb)?;
        let method = match settings.method {
            CoaxialMethod::Nested => CoaxialMethod::Nested,
            _ => CoaxialMethod::NewtonThenNested,
        };
        let by_solver = || self.trim_isolated_by_solver(ct, climb, settings);
        let newton = || self.trim_isolated_newton(ct, climb, settings, locals);
        match by_method(method, by_solver, newton) {
            Ok((solution, _)) => Ok(solution),
            Err(SolveError::FallbackFailed { nested, .. }) => Err(*nested),
            Err(e) => Err(e),
        }
    }

    /// [`RotorModel::trim_isolated`] by Newton on the bordered diagonal
    /// system ([`IsolatedSystem`]): every station's inflow and the
    /// collective at once, from the stations solved at the first-guess
    /// collective (then only θ is off, and Newton takes about 3 steps at
    /// any station count; from F taken at λ_c instead, 400 stations needed
    /// dozens of step halvings).
    fn trim_isolated_newton<S>(
        &self,
        ct: T,
        climb: T,
        settings: &SolverSettings<T, S>,
        locals: &Cell<RotorLocals<T>>,
    ) -> Result<IsolatedSolution<T>, SolveError> {
        let theta0 = collective_guess(
            self.polar_at(self.grid().len() * 3 / 4),
            self.solidity(),
            ct,
            climb,
        );
        let mut state = RotorInflow::for_full_pass(self.grid().len(), climb);
        isolated_pass(self, theta0, climb, &settings.station, &mut state);
        let mut x0 = Vec::with_capacity(state.inflow.len() + 1);
        x0.extend_from_slice(&state.inflow);
        x0.push(theta0);
        let mut problem = IsolatedSystem::new(self, ct, climb).with_locals(locals.take());
        let out = settings.newton.solve(&mut problem, &x0);
        let tolerance = settings.newton.tolerance.max(problem.noise_floor());
        let state = converged("isolated rotor Newton", out, tolerance).and_then(|out| {
            let state = problem.state(&out.x).map_err(|e| SolveError::NonFinite {
                what: e.reason,
                sweeps: 0,
            })?;
            Ok((out, state))
        });
        locals.set(problem.into_locals());
        let (out, state) = state?;
        let theta = out.x[self.grid().len()];
        let residual = (state.ct - ct).abs();
        self.isolated_result(theta, climb, state, out.iterations, residual)
    }

    /// [`RotorModel::trim_isolated`] by the trim solver of the settings
    /// (Broyden by default) over full station solves.
    fn trim_isolated_by_solver<S: TrimSolver<T>>(
        &self,
        ct: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<IsolatedSolution<T>, SolveError> {
        let mut problem = IsolatedTrim {
            rotor: self,
            ct,
            climb,
            station: settings.station,
            state: RotorInflow::unloaded(self.grid().len(), climb),
        };
        let x0 = [collective_guess(
            self.polar_at(self.grid().len() * 3 / 4),
            self.solidity(),
            ct,
            climb,
        )];
        let out = settings.trim.solve(&mut problem, &x0);
        let tolerance = settings.trim.tolerance().max(problem.noise_floor());
        let out = converged("isolated rotor", out, tolerance)?;
        let theta = out.x[0];
        let mut state = problem.state;
        isolated_pass(self, theta, climb, &settings.station, &mut state);
        let residual = (state.ct - ct).abs();
        self.isolated_result(theta, climb, state, out.iterations, residual)
    }
}
