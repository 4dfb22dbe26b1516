//! One coaxial point: solved at prescribed collectives, or trimmed to
//! torque balance (or a thrust ratio) and total thrust (trim step 1, contract §9) by
//! the monolithic Newton solve or the paper's nested solve, as the
//! fallback policy chooses ([`by_method`]).

use super::converged;
use super::fallback::by_method;
use super::reference::TrimReferences;
use super::results::{
    CoaxialSolution, CoaxialTrim, ReferenceRotors, RotorPerformance, Sections, SolvedBy, TrimReport,
    coaxial_figure_of_merit_eq23, coaxial_figure_of_merit_eq24, finite_value,
};
use super::settings::SolverSettings;
use super::starts::TrimStart;
use crate::checks::{check_climb, check_collective, check_separation, check_thrust};
use crate::error::{InputError, SolveError};
use crate::formulation::TrimTarget;
use crate::formulation::monolithic::{MonolithicResidual, MonolithicWorkspace};
use crate::formulation::nested::{CouplingReport, NestedTrim};
use crate::inflow::CoaxialState;
use crate::models::CoaxialRotor;
use crate::traits::{
    CoaxialCoupling, Polar, Real, Residual, StopReason, TipLoss, TrimOutcome, TrimSolver, WakeContraction,
};
use std::cell::Cell;

/// Rejects a separation or climb ratio outside the model.
pub(super) fn check_point<T: Real>(z_over_d: T, climb: T) -> Result<(), InputError> {
    check_separation(z_over_d)?;
    check_climb(climb)
}

/// A solve's solution and the coupling state it stands for.
pub(crate) type Solved<T> = (CoaxialSolution<T>, CoaxialState<T>);

/// A trimmed point's target, required thrust, separation and climb ratio.
type PointSpec<T> = (TrimTarget<T>, T, T, T);

impl<T, P, L, W, C> CoaxialRotor<T, P, L, W, C>
where
    T: Real,
    P: Polar<T> + Clone,
    L: TipLoss<T> + Clone,
    W: WakeContraction<T>,
    C: CoaxialCoupling<T>,
{
    /// Trims the pair to torque balance and total thrust C_T,req at Z/d and
    /// climb ratio λ_c (contract §9), starting from the isolated rotors trimmed
    /// to C_T,req/2.
    pub fn trim<S: TrimSolver<T>>(
        &self,
        ct_required: T,
        z_over_d: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<CoaxialTrim<T>, SolveError> {
        self.trim_to(TrimTarget::TorqueBalance, ct_required, z_over_d, climb, settings)
    }

    /// [`CoaxialRotor::trim`] to another first trim equation (a thrust ratio
    /// instead of torque balance).
    pub fn trim_to<S: TrimSolver<T>>(
        &self,
        target: TrimTarget<T>,
        ct_required: T,
        z_over_d: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<CoaxialTrim<T>, SolveError> {
        target.check()?;
        check_thrust(ct_required)?;
        check_point(z_over_d, climb)?;
        // The reference rotors' station buffers become the Newton work
        // space's upper rotor's (sized once for the whole trim).
        let locals = Cell::default();
        let references = self.trim_references_in(ct_required, climb, settings, &locals)?;
        let workspace = Cell::new(MonolithicWorkspace::with_upper_locals(locals.take()));
        self.trim_to_in(target, &references, z_over_d, settings, &workspace)
    }

    /// [`CoaxialRotor::trim`] at the thrust and climb ratio of reference
    /// rotors the caller already has ([`CoaxialRotor::trim_references`]),
    /// which are then not trimmed again: the same result as `trim` at
    /// `references.ct_required()` and `references.climb()`. An error when
    /// they were made for an upper rotor of other station or blade counts.
    pub fn trim_with_references<S: TrimSolver<T>>(
        &self,
        references: &TrimReferences<T>,
        z_over_d: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<CoaxialTrim<T>, SolveError> {
        self.trim_to_with_references(TrimTarget::TorqueBalance, references, z_over_d, settings)
    }

    /// [`CoaxialRotor::trim_with_references`] to another first trim
    /// equation (a thrust ratio instead of torque balance).
    pub fn trim_to_with_references<S: TrimSolver<T>>(
        &self,
        target: TrimTarget<T>,
        references: &TrimReferences<T>,
        z_over_d: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<CoaxialTrim<T>, SolveError> {
        self.trim_to_in(target, references, z_over_d, settings, &Cell::default())
    }

    /// [`Self::trim_to_with_references`] in the Newton work space `workspace`.
    fn trim_to_in<S: TrimSolver<T>>(
        &self,
        target: TrimTarget<T>,
        references: &TrimReferences<T>,
        z_over_d: T,
        settings: &SolverSettings<T, S>,
        workspace: &Cell<MonolithicWorkspace<T>>,
    ) -> Result<CoaxialTrim<T>, SolveError> {
        target.check()?;
        self.check_references(references)?;
        let (ct_required, climb) = (references.ct_required(), references.climb());
        check_point(z_over_d, climb)?;
        self.trim_point(
            target,
            ct_required,
            z_over_d,
            climb,
            None,
            references.rotors(),
            settings,
            workspace,
            false,
        )
        .map(|(t, _)| t)
    }

    /// The pair at prescribed collectives (no trim), reported like a trimmed
    /// point: `ct_required` is the total thrust achieved and the loss
    /// factors use reference rotors at that thrust.
    pub fn at_collectives<S: TrimSolver<T>>(
        &self,
        collectives: [T; 2],
        z_over_d: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<CoaxialTrim<T>, SolveError> {
        let (solution, solved_by) = self.solve_at_collectives_by(collectives, z_over_d, climb, settings)?;
        self.fixed_pitch_point(solution, solved_by, settings)
    }

    /// A fixed-pitch solution reported like a trimmed point
    /// ([`Self::at_collectives`]): reference rotors at its total thrust and
    /// climb ratio, and its loss factors.
    pub(crate) fn fixed_pitch_point<S: TrimSolver<T>>(
        &self,
        solution: CoaxialSolution<T>,
        solved_by: SolvedBy,
        settings: &SolverSettings<T, S>,
    ) -> Result<CoaxialTrim<T>, SolveError> {
        let ct = solution.upper.ct + solution.lower.ct;
        let reference = self.reference_rotors(ct, solution.climb_ratio, settings)?;
        let losses = Self::loss_factors(ct, &solution, &reference);
        let trim = TrimReport {
            solved_by,
            iterations: 0,
            evaluations: 1,
            residual_norm: T::zero(),
            residual_history: Vec::new(),
            coupling_sweeps: solution.coupling.sweeps,
            coupling_history: Vec::new(),
        };
        Ok(CoaxialTrim {
            ct_required: ct,
            solution,
            losses,
            reference,
            trim,
        })
    }

    /// The pair at prescribed collectives (radians), from a cold start.
    pub fn solve_at_collectives<S>(
        &self,
        collectives: [T; 2],
        z_over_d: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<CoaxialSolution<T>, SolveError> {
        self.solve_at_collectives_by(collectives, z_over_d, climb, settings)
            .map(|(s, _)| s)
    }

    /// [`Self::solve_at_collectives`], saying which solve produced it.
    fn solve_at_collectives_by<S>(
        &self,
        collectives: [T; 2],
        z_over_d: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<(CoaxialSolution<T>, SolvedBy), SolveError> {
        self.solve_at_collectives_from(collectives, (z_over_d, climb), settings, None)
            .map(|((s, _), by)| (s, by))
    }

    /// The pair at prescribed collectives from the coupling state `warm`
    /// (a nearby solve's: the Newton solve's unknowns, the nested solve's
    /// start), falling back to a cold start where that fails; without
    /// `warm`, from a cold start. Returns the solution, its coupling state
    /// and which solve produced it.
    pub(crate) fn solve_at_collectives_from<S>(
        &self,
        collectives: [T; 2],
        (z_over_d, climb): (T, T),
        settings: &SolverSettings<T, S>,
        warm: Option<&CoaxialState<T>>,
    ) -> Result<(Solved<T>, SolvedBy), SolveError> {
        check_collective("collective_upper", collectives[0])?;
        check_collective("collective_lower", collectives[1])?;
        check_point(z_over_d, climb)?;
        let nested = |warm: Option<&CoaxialState<T>>| -> Result<Solved<T>, SolveError> {
            let mut state = warm.cloned().unwrap_or_else(|| self.unloaded_state(climb));
            let report = self.couple(
                collectives,
                z_over_d,
                climb,
                &settings.coupling,
                &settings.station,
                &mut state,
                None,
            )?;
            let solution = Self::finite(self.solution(z_over_d, climb, collectives, &state, report))?;
            Ok((solution, state))
        };
        let newton = |warm: Option<&CoaxialState<T>>| -> Result<Solved<T>, SolveError> {
            let mut problem = MonolithicResidual::at_collectives(self, collectives, z_over_d, climb);
            let x0 = match warm {
                Some(state) => problem.unknowns(state, collectives),
                None => self.isolated_start(collectives, climb, settings, &problem, None)?,
            };
            let out = Self::run_newton(&mut problem, &x0, settings)?;
            let state = Self::monolithic_state(&mut problem, &out.x)?;
            let solution = self.solution(z_over_d, climb, collectives, &state, Self::no_sweeps());
            Ok((Self::finite(solution)?, state))
        };
        type Attempt<'s, T> =
            &'s dyn for<'w> Fn(Option<&'w CoaxialState<T>>) -> Result<Solved<T>, SolveError>;
        let warm_then_cold = |solve: Attempt<'_, T>| match warm {
            Some(w) => solve(Some(w)).or_else(|_| solve(None)),
            None => solve(None),
        };
        by_method(
            settings.method,
            || warm_then_cold(&nested),
            || warm_then_cold(&newton),
        )
    }

    /// One trimmed point by the method the settings ask for
    /// ([`by_method`]): a warm start (from the previous point of a sweep) is
    /// tried first, then a cold one. With `keep_state`, the point's coupling
    /// state too (for the next point's start); without, the state's buffers
    /// become the solution's sections (moved, not copied).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn trim_point<S: TrimSolver<T>>(
        &self,
        target: TrimTarget<T>,
        ct_required: T,
        z_over_d: T,
        climb: T,
        warm: Option<([T; 2], &CoaxialState<T>)>,
        reference: &ReferenceRotors<T>,
        settings: &SolverSettings<T, S>,
        workspace: &Cell<MonolithicWorkspace<T>>,
        keep_state: bool,
    ) -> Result<(CoaxialTrim<T>, Option<CoaxialState<T>>), SolveError> {
        type Attempt<'s, T> =
            &'s dyn for<'w> Fn(
                TrimStart<'w, T>,
            ) -> Result<(CoaxialTrim<T>, Option<CoaxialState<T>>), SolveError>;
        let warm_then_cold = |attempt: Attempt<'_, T>| match warm {
            Some((x, s)) => attempt(TrimStart::Warm(x, s)).or_else(|_| attempt(TrimStart::Cold)),
            None => attempt(TrimStart::Cold),
        };
        let point = (target, ct_required, z_over_d, climb);
        let nested =
            || warm_then_cold(&|start| self.trim_nested(point, start, reference, settings, keep_state));
        let newton = || {
            warm_then_cold(&|start| {
                self.trim_newton(point, start, reference, settings, workspace, keep_state)
            })
        };
        let ((mut trim, state), solved_by) = by_method(settings.method, nested, newton)?;
        trim.trim.solved_by = solved_by;
        Ok((trim, state))
    }

    /// The monolithic Newton trim of one point.
    fn trim_newton<S: TrimSolver<T>>(
        &self,
        (target, ct_required, z_over_d, climb): PointSpec<T>,
        start: TrimStart<'_, T>,
        reference: &ReferenceRotors<T>,
        settings: &SolverSettings<T, S>,
        workspace: &Cell<MonolithicWorkspace<T>>,
        keep_state: bool,
    ) -> Result<(CoaxialTrim<T>, Option<CoaxialState<T>>), SolveError> {
        let mut problem = MonolithicResidual::trimmed(self, target, ct_required, z_over_d, climb)
            .with_workspace(workspace.take());
        let result = self.trim_newton_in(
            &mut problem,
            (ct_required, z_over_d, climb),
            start,
            reference,
            settings,
            keep_state,
        );
        workspace.set(problem.into_workspace());
        result
    }

    /// [`Self::trim_newton`] on its residual.
    fn trim_newton_in<S: TrimSolver<T>>(
        &self,
        problem: &mut MonolithicResidual<'_, T, P, L, W, C>,
        (ct_required, z_over_d, climb): (T, T, T),
        start: TrimStart<'_, T>,
        reference: &ReferenceRotors<T>,
        settings: &SolverSettings<T, S>,
        keep_state: bool,
    ) -> Result<(CoaxialTrim<T>, Option<CoaxialState<T>>), SolveError> {
        let x0 = match start {
            TrimStart::Warm(x, s) => problem.unknowns(s, x),
            TrimStart::Cold => match self.doubled_start(reference) {
                Some(x) => x,
                None => {
                    let x = self.cold_collectives(ct_required, climb, reference, settings)?;
                    let known = Some(&reference.inflow_half_thrust[..]);
                    self.isolated_start(x, climb, settings, &*problem, known)?
                }
            },
        };
        let out = Self::run_newton(problem, &x0, settings)?;
        let collectives = problem.collectives(&out.x);
        let state = Self::monolithic_state(problem, &out.x)?;
        let (solution, state) = if keep_state {
            let solution = self.solution(z_over_d, climb, collectives, &state, Self::no_sweeps());
            (Self::finite(solution)?, Some(state))
        } else {
            let solution = self.owned_solution(z_over_d, climb, collectives, state, Self::no_sweeps());
            (Self::finite(solution)?, None)
        };
        let trim = TrimReport {
            solved_by: SolvedBy::Newton,
            iterations: out.iterations,
            evaluations: out.evaluations,
            residual_norm: out.residual_norm,
            residual_history: out.history,
            coupling_sweeps: 0,
            coupling_history: Vec::new(),
        };
        Ok((Self::trimmed(ct_required, solution, reference, trim), state))
    }

    /// The nested trim of one point: the coupling iteration inside the
    /// trim solver (contract §8-9).
    fn trim_nested<S: TrimSolver<T>>(
        &self,
        (target, ct_required, z_over_d, climb): PointSpec<T>,
        start: TrimStart<'_, T>,
        reference: &ReferenceRotors<T>,
        settings: &SolverSettings<T, S>,
        keep_state: bool,
    ) -> Result<(CoaxialTrim<T>, Option<CoaxialState<T>>), SolveError> {
        let (x0, state) = match start {
            TrimStart::Warm(x, s) => (x, s.clone()),
            TrimStart::Cold => (
                self.cold_collectives(ct_required, climb, reference, settings)?,
                self.unloaded_state(climb),
            ),
        };
        let mut problem = NestedTrim {
            rotor: self,
            target,
            ct_required,
            z_over_d,
            climb,
            coupling: settings.coupling,
            station: settings.station,
            good: state.clone(),
            state,
            history: Vec::new(),
            sweeps: 0,
            last_error: None,
        };
        let out = settings.trim.solve(&mut problem, &x0);
        if let (StopReason::StartFailed(_), Some(e)) = (&out.stop, problem.last_error.take()) {
            return Err(e);
        }
        let tolerance = settings.trim.tolerance().max(problem.noise_floor());
        let out = converged("coaxial", out, tolerance)?;
        let collectives = [out.x[0], out.x[1]];
        let mut state = problem.good;
        let mut history = problem.history;
        let report = self.couple(
            collectives,
            z_over_d,
            climb,
            &settings.coupling,
            &settings.station,
            &mut state,
            Some(&mut history),
        )?;
        let sweeps = problem.sweeps + report.sweeps;
        let (solution, state) = if keep_state {
            let solution = self.solution(z_over_d, climb, collectives, &state, report);
            (Self::finite(solution)?, Some(state))
        } else {
            (
                Self::finite(self.owned_solution(z_over_d, climb, collectives, state, report))?,
                None,
            )
        };
        let trim = TrimReport {
            solved_by: SolvedBy::Nested,
            iterations: out.iterations,
            evaluations: out.evaluations,
            residual_norm: out.residual_norm,
            residual_history: out.history,
            coupling_sweeps: sweeps,
            coupling_history: history,
        };
        Ok((Self::trimmed(ct_required, solution, reference, trim), state))
    }

    /// The solution a coupling state at `collectives` stands for: each
    /// rotor's performance, K_u and K_l, the thrust ratio and the coaxial
    /// FMs (eqs. 23-24), and the distributions.
    pub fn solution(
        &self,
        z_over_d: T,
        climb: T,
        collectives: [T; 2],
        state: &CoaxialState<T>,
        coupling: CouplingReport<T>,
    ) -> CoaxialSolution<T> {
        let mut upper_sections = Sections::from_inflow(self.upper.grid(), &state.upper);
        let mut lower_sections = Sections::from_inflow(self.lower.grid(), &state.lower);
        let split = self.split_thrust((z_over_d, climb), collectives, state);
        self.fold_split_thrust(split, [&mut upper_sections, &mut lower_sections]);
        let point = (z_over_d, climb, collectives);
        self.solution_with(point, state, coupling, upper_sections, lower_sections)
    }

    /// [`Self::solution`] at (Z/d, λ_c, collectives) with the distributions
    /// (upper, lower) given.
    #[inline(always)]
    fn solution_with(
        &self,
        (z_over_d, climb, collectives): (T, T, [T; 2]),
        state: &CoaxialState<T>,
        coupling: CouplingReport<T>,
        upper_sections: Sections<T>,
        lower_sections: Sections<T>,
    ) -> CoaxialSolution<T> {
        let (u, l) = (&state.upper, &state.lower);
        let ku = state.contraction;
        CoaxialSolution {
            z_over_d,
            climb_ratio: climb,
            upper: RotorPerformance::from_inflow(u, collectives[0]),
            lower: RotorPerformance::from_inflow(l, collectives[1]),
            ku,
            kl: self.far_wake_contraction() / ku,
            thrust_ratio: if u.ct != T::zero() {
                finite_value(l.ct / u.ct)
            } else {
                None
            },
            fm_coax_eq23: coaxial_figure_of_merit_eq23(u.ct, l.ct, u.cp(), l.cp()),
            fm_coax_eq24: coaxial_figure_of_merit_eq24(u.ct, l.ct, u.cp(), l.cp()),
            upper_sections,
            lower_sections,
            coupling,
        }
    }

    /// [`Self::solution`] of a state that is not kept: its buffers become
    /// the distributions (the same numbers, moved instead of copied).
    fn owned_solution(
        &self,
        z_over_d: T,
        climb: T,
        collectives: [T; 2],
        state: CoaxialState<T>,
        coupling: CouplingReport<T>,
    ) -> CoaxialSolution<T> {
        // The performance (from the state's sums) first, then the buffers.
        let point = (z_over_d, climb, collectives);
        let (upper, lower) = (Sections::empty(), Sections::empty());
        let mut solution = self.solution_with(point, &state, coupling, upper, lower);
        let split = self.split_thrust((z_over_d, climb), collectives, &state);
        let CoaxialState { upper, lower, .. } = state;
        solution.upper_sections = Sections::from_owned_inflow(self.upper.grid(), upper);
        solution.lower_sections = Sections::from_owned_inflow(self.lower.grid(), lower);
        self.fold_split_thrust(
            split,
            [&mut solution.upper_sections, &mut solution.lower_sections],
        );
        solution
    }

    /// Adds each split station's correction of C_T (`split`, upper then
    /// lower, from [`Self::split_thrust`]) to its dC_T/dr, so that the
    /// distributions integrate to the rotors' C_T: at a split station
    /// dC_T/dr is its two parts' area-weighted mean.
    fn fold_split_thrust(&self, split: [[Option<(usize, T)>; 2]; 2], sections: [&mut Sections<T>; 2]) {
        let dr = [self.upper.grid().dr, self.lower.grid().dr];
        for ((stations, s), dr) in split.into_iter().zip(sections).zip(dr) {
            for (k, dct) in stations.into_iter().flatten() {
                if let Some(v) = s.dct_dr.get_mut(k) {
                    *v += dct / dr;
                }
            }
        }
    }

    /// The last guard before an `Ok`: every number finite.
    pub(super) fn finite(solution: CoaxialSolution<T>) -> Result<CoaxialSolution<T>, SolveError> {
        if solution.is_finite() {
            Ok(solution)
        } else {
            Err(SolveError::NonFinite {
                what: "a coaxial output".into(),
                sweeps: solution.coupling.sweeps,
            })
        }
    }

    /// The coupling report of a monolithic solve: no sweeps.
    pub(super) fn no_sweeps() -> CouplingReport<T> {
        CouplingReport {
            sweeps: 0,
            delta_ct: T::zero(),
            delta_cp: T::zero(),
        }
    }

    /// Newton on the monolithic system; an error unless it converged.
    pub(super) fn run_newton<S, R: Residual<T>>(
        problem: &mut R,
        x0: &[T],
        settings: &SolverSettings<T, S>,
    ) -> Result<TrimOutcome<T>, SolveError> {
        let out = settings.newton.solve(problem, x0);
        let tolerance = settings.newton.tolerance.max(problem.noise_floor());
        converged("coaxial monolithic Newton", out, tolerance)
    }

    pub(super) fn monolithic_state(
        problem: &mut MonolithicResidual<'_, T, P, L, W, C>,
        x: &[T],
    ) -> Result<CoaxialState<T>, SolveError> {
        problem.state(x).map_err(|e| SolveError::NonFinite {
            what: e.reason,
            sweeps: 0,
        })
    }

    /// A trimmed point with its loss factors.
    pub(super) fn trimmed(
        ct_required: T,
        solution: CoaxialSolution<T>,
        reference: &ReferenceRotors<T>,
        trim: TrimReport<T>,
    ) -> CoaxialTrim<T> {
        CoaxialTrim {
            ct_required,
            losses: Self::loss_factors(ct_required, &solution, reference),
            solution,
            reference: reference.clone(),
            trim,
        }
    }
}
