//! The coaxial pair: coupling iteration (SPEC §8), torque-balance trim
//! (SPEC §9), loss factors (SPEC §10) and the sweep over separation.

use crate::error::{InputError, SolveError};
use crate::inflow::{RotorInflow, solve_rotor_stations};
use crate::models::geometry::{StationGrid, finite, interp_held, positive};
use crate::models::monolithic::{MonolithicResidual, MonolithicWorkspace};
use crate::models::results::SolvedBy;
use crate::models::results::{
    CoaxialSolution, CoaxialTrim, CouplingReport, CouplingSample, LossFactors, ReferenceRotors,
    RotorPerformance, Sections, Sweep, SweepFailure, TrimReport, coaxial_figure_of_merit_eq23,
    coaxial_figure_of_merit_eq24, finite_value, positive_ratio,
};
use crate::models::rotor::{RotorModel, check_climb, check_collective, check_thrust};
use crate::models::settings::{CoaxialMethod, SolverSettings};
use crate::traits::{
    CoaxialCoupling, LowerStationInput, Polar, Real, Residual, ResidualFailure, StopReason, TipLoss,
    TrimSolver, UpperStationInput, WakeContraction, WakeInput,
};
use std::cell::Cell;

/// A coaxial pair: two rotors, a wake-contraction model, a coupling model and
/// the far-wake contraction K_t.
#[derive(Debug, Clone)]
pub struct CoaxialRotor<T: Real, P, L, W, C> {
    /// The upper rotor.
    pub upper: RotorModel<T, P, L>,
    /// The lower rotor.
    pub lower: RotorModel<T, P, L>,
    /// Upper-to-lower wake contraction model (K_u).
    pub wake: W,
    /// Rotor-to-rotor coupling model.
    pub coupling: C,
    far_wake_contraction: T,
}

/// The state of the coupling iteration: both rotors' stations and K_u. Keep
/// it to warm-start the next solve.
#[derive(Debug, Clone, PartialEq)]
pub struct CoaxialState<T> {
    /// Upper rotor stations.
    pub upper: RotorInflow<T>,
    /// Lower rotor stations.
    pub lower: RotorInflow<T>,
    /// The contraction K_u of the last sweep.
    pub contraction: T,
}

impl<T: Real> CoaxialState<T> {
    /// Both rotors unloaded (SPEC §8's start).
    pub fn unloaded(upper_stations: usize, lower_stations: usize, climb: T) -> Self {
        Self {
            upper: RotorInflow::unloaded(upper_stations, climb),
            lower: RotorInflow::unloaded(lower_stations, climb),
            contraction: T::one(),
        }
    }
    /// Copies another state of the same sizes (no allocation).
    pub fn copy_from(&mut self, other: &Self) {
        self.upper.copy_from(&other.upper);
        self.lower.copy_from(&other.lower);
        self.contraction = other.contraction;
    }
}

/// The other rotor's loading density q = dC_T/dr at radius r: linear
/// between station midpoints, held at the end station's value between a span
/// edge and the nearest midpoint, zero outside the blade span (SPEC §6).
pub fn loading_density_at<T: Real>(grid: &StationGrid<T>, loading: &[T], r: T) -> T {
    if r < grid.root_radius || r > grid.tip_radius {
        T::zero()
    } else {
        interp_held(&grid.r, loading, r)
    }
}

/// What the first trim equation asks for (the second is always the total
/// thrust C_Tu + C_Tl = C_T,req).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrimTarget<T> {
    /// C_Qu = C_Ql: the paper's torque balance (eq. 22).
    TorqueBalance,
    /// C_Tu = ratio · C_Tl: a prescribed upper-to-lower thrust ratio.
    ThrustRatio(T),
}

impl<T: Real> TrimTarget<T> {
    /// The first residual, F_1.
    pub fn residual(&self, upper: &RotorInflow<T>, lower: &RotorInflow<T>) -> T {
        match self {
            Self::TorqueBalance => upper.cp() - lower.cp(),
            Self::ThrustRatio(r) => upper.ct - *r * lower.ct,
        }
    }

    fn check(&self) -> Result<(), InputError> {
        if let Self::ThrustRatio(r) = self {
            positive("trim.thrust_ratio", *r)?;
        }
        Ok(())
    }
}

/// Where a coaxial trim starts.
#[derive(Debug, Clone)]
enum TrimStart<'s, T> {
    /// From the isolated rotors trimmed to C_T,req/2 (SPEC §9).
    Cold,
    /// From a previous point: collectives and coupling state.
    Warm([T; 2], &'s CoaxialState<T>),
}

impl<T, P, L, W, C> CoaxialRotor<T, P, L, W, C>
where
    T: Real,
    P: Polar<T> + Clone,
    L: TipLoss<T> + Clone,
    W: WakeContraction<T>,
    C: CoaxialCoupling<T>,
{
    /// A coaxial pair. `far_wake_contraction` is K_t (0.78 in the paper).
    pub fn new(
        upper: RotorModel<T, P, L>,
        lower: RotorModel<T, P, L>,
        wake: W,
        coupling: C,
        far_wake_contraction: T,
    ) -> Result<Self, InputError> {
        positive("coupling.kt", far_wake_contraction)?;
        Ok(Self {
            upper,
            lower,
            wake,
            coupling,
            far_wake_contraction,
        })
    }

    /// K_t.
    pub fn far_wake_contraction(&self) -> T {
        self.far_wake_contraction
    }

    /// A cold coupling state sized for this pair.
    pub fn unloaded_state(&self, climb: T) -> CoaxialState<T> {
        CoaxialState::unloaded(self.upper.grid().len(), self.lower.grid().len(), climb)
    }

    /// What the wake model sees at separation Z/d with the upper rotor at
    /// thrust `ct_upper` and collective `collective_upper` (SPEC §7).
    pub fn wake_input(&self, z_over_d: T, ct_upper: T, collective_upper: T) -> WakeInput<T> {
        let g = self.upper.grid();
        WakeInput {
            separation_over_radius: T::constant(2.0) * z_over_d,
            upper_thrust: ct_upper,
            upper_solidity: self.upper.solidity(),
            upper_twist_deg: g.equivalent_linear_twist_deg(collective_upper),
            upper_blades: g.blades,
        }
    }

    /// K_u from the wake model at the upper rotor's thrust `ct_upper` (SPEC §7),
    /// unless the coupling model fixes it.
    pub fn contraction(&self, z_over_d: T, ct_upper: T, collective_upper: T) -> Result<T, SolveError> {
        if let Some(k) = self.coupling.fixed_contraction() {
            return Ok(k);
        }
        let k = self
            .wake
            .upper_to_lower_contraction(&self.wake_input(z_over_d, ct_upper, collective_upper));
        if k.is_finite() && k > T::zero() {
            Ok(k)
        } else {
            Err(SolveError::NonFinite {
                what: format!("wake contraction K_u = {}", k.to_f64()),
                sweeps: 0,
            })
        }
    }

    /// One upper-rotor pass of eq. 18 with the lower rotor's latest data.
    fn solve_upper(
        &self,
        theta: T,
        climb: T,
        settings_station: &crate::inflow::StationTolerance<T>,
        state: &mut CoaxialState<T>,
    ) {
        let (gu, gl) = (self.upper.grid(), self.lower.grid());
        let ku = state.contraction;
        let kt = self.far_wake_contraction;
        let lower = &state.lower;
        solve_rotor_stations(
            gu,
            self.upper.section_polars(),
            &self.upper.tip_loss,
            theta,
            settings_station,
            &mut state.upper,
            |i, previous| {
                let r_l = ku * gu.r[i];
                self.coupling.upper_station(&UpperStationInput {
                    climb,
                    contraction: ku,
                    far_wake_contraction: kt,
                    own_induced_previous: previous - climb,
                    lower_loading: loading_density_at(gl, &lower.loading, r_l) / r_l,
                    lower_inflow: interp_held(&gl.r, &lower.inflow, r_l),
                    lower_tip_loss: interp_held(&gl.r, &lower.tip_loss, r_l),
                })
            },
        );
    }

    /// One lower-rotor pass of eq. 19 with the upper rotor's latest data.
    fn solve_lower(
        &self,
        theta: T,
        climb: T,
        settings_station: &crate::inflow::StationTolerance<T>,
        state: &mut CoaxialState<T>,
    ) {
        let (gu, gl) = (self.upper.grid(), self.lower.grid());
        let ku = state.contraction;
        let kt = self.far_wake_contraction;
        let upper = &state.upper;
        let wake_edge = ku * gu.tip_radius;
        solve_rotor_stations(
            gl,
            self.lower.section_polars(),
            &self.lower.tip_loss,
            theta,
            settings_station,
            &mut state.lower,
            |j, _| {
                let r_l = gl.r[j];
                let inside = r_l <= wake_edge;
                let r_u = r_l / ku;
                let (upper_loading, upper_induced, upper_tip_loss) = if inside {
                    (
                        loading_density_at(gu, &upper.loading, r_u) / r_u,
                        interp_held(&gu.r, &upper.inflow, r_u) - climb,
                        interp_held(&gu.r, &upper.tip_loss, r_u),
                    )
                } else {
                    (T::zero(), T::zero(), T::one())
                };
                self.coupling.lower_station(&LowerStationInput {
                    climb,
                    contraction: ku,
                    far_wake_contraction: kt,
                    inside_upper_wake: inside,
                    upper_loading,
                    upper_induced,
                    upper_tip_loss,
                })
            },
        );
    }

    /// The coupling iteration (SPEC §8) at collectives (θ_u, θ_l), from the
    /// state given (cold or warm). Each sweep solves the upper rotor, updates
    /// K_u from its thrust, then solves the lower rotor. Converged when
    /// |ΔC_T| and |ΔC_P| of both rotors fall below the tolerances; the cap on
    /// sweeps and non-finite values end in an error.
    pub fn couple<S>(
        &self,
        collectives: [T; 2],
        z_over_d: T,
        climb: T,
        settings: &SolverSettings<T, S>,
        state: &mut CoaxialState<T>,
        mut history: Option<&mut Vec<CouplingSample<T>>>,
    ) -> Result<CouplingReport<T>, SolveError> {
        let [theta_u, theta_l] = collectives;
        state.contraction = self.contraction(z_over_d, state.upper.ct, theta_u)?;
        let tol = &settings.coupling;
        let station = crate::inflow::StationTolerance {
            max_iterations: tol.station_iterations,
            ..settings.station
        };
        let (mut delta_ct, mut delta_cp) = (T::zero(), T::zero());
        for sweep in 1..=tol.max_sweeps {
            let before = [state.upper.ct, state.upper.cp(), state.lower.ct, state.lower.cp()];
            self.solve_upper(theta_u, climb, &station, state);
            if !(state.upper.ct.is_finite() && state.upper.cp().is_finite()) {
                return Err(SolveError::NonFinite {
                    what: "upper rotor C_T or C_P".into(),
                    sweeps: sweep,
                });
            }
            state.contraction = self.contraction(z_over_d, state.upper.ct, theta_u)?;
            self.solve_lower(theta_l, climb, &station, state);
            if !(state.lower.ct.is_finite() && state.lower.cp().is_finite()) {
                return Err(SolveError::NonFinite {
                    what: "lower rotor C_T or C_P".into(),
                    sweeps: sweep,
                });
            }
            if let Some(h) = history.as_deref_mut() {
                h.push(CouplingSample {
                    ct_upper: state.upper.ct,
                    ct_lower: state.lower.ct,
                });
            }
            delta_ct = (state.upper.ct - before[0])
                .abs()
                .max((state.lower.ct - before[2]).abs());
            delta_cp = (state.upper.cp() - before[1])
                .abs()
                .max((state.lower.cp() - before[3]).abs());
            let scale_ct = state.upper.ct.abs().max(state.lower.ct.abs());
            let scale_cp = state.upper.cp().abs().max(state.lower.cp().abs());
            let (ct_tol, cp_tol) = tol.effective(scale_ct, scale_cp);
            if delta_ct < ct_tol && delta_cp < cp_tol {
                return Ok(CouplingReport {
                    sweeps: sweep,
                    delta_ct,
                    delta_cp,
                });
            }
        }
        let (ct_tol, cp_tol) = tol.effective(
            state.upper.ct.abs().max(state.lower.ct.abs()),
            state.upper.cp().abs().max(state.lower.cp().abs()),
        );
        Err(SolveError::CouplingNotConverged {
            sweeps: tol.max_sweeps,
            delta_ct: delta_ct.to_f64(),
            delta_cp: delta_cp.to_f64(),
            ct_tolerance: ct_tol.to_f64(),
            cp_tolerance: cp_tol.to_f64(),
        })
    }

    fn solution(
        &self,
        z_over_d: T,
        climb: T,
        collectives: [T; 2],
        state: &CoaxialState<T>,
        coupling: CouplingReport<T>,
    ) -> CoaxialSolution<T> {
        let (u, l) = (&state.upper, &state.lower);
        let ku = state.contraction;
        CoaxialSolution {
            z_over_d,
            climb_ratio: climb,
            upper: RotorPerformance::from_inflow(u, collectives[0]),
            lower: RotorPerformance::from_inflow(l, collectives[1]),
            ku,
            kl: self.far_wake_contraction / ku,
            thrust_ratio: if u.ct != T::zero() {
                finite_value(l.ct / u.ct)
            } else {
                None
            },
            fm_coax_eq23: coaxial_figure_of_merit_eq23(u.ct, l.ct, u.cp(), l.cp()),
            fm_coax_eq24: coaxial_figure_of_merit_eq24(u.ct, l.ct, u.cp(), l.cp()),
            upper_sections: Sections::from_inflow(self.upper.grid(), u),
            lower_sections: Sections::from_inflow(self.lower.grid(), l),
            coupling,
        }
    }

    /// The last guard before an `Ok`: every number finite.
    fn finite(solution: CoaxialSolution<T>) -> Result<CoaxialSolution<T>, SolveError> {
        if solution.is_finite() {
            Ok(solution)
        } else {
            Err(SolveError::NonFinite {
                what: "a coaxial output".into(),
                sweeps: solution.coupling.sweeps,
            })
        }
    }

    fn check_point(z_over_d: T, climb: T) -> Result<(), InputError> {
        finite("z_over_d", z_over_d)?;
        if z_over_d < T::zero() {
            return Err(InputError::new(
                "z_over_d",
                format!("must be ≥ 0, got {}", z_over_d.to_f64()),
            ));
        }
        check_climb(climb)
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
        check_collective("collective_upper", collectives[0])?;
        check_collective("collective_lower", collectives[1])?;
        Self::check_point(z_over_d, climb)?;
        let nested = || {
            let mut state = self.unloaded_state(climb);
            let report = self.couple(collectives, z_over_d, climb, settings, &mut state, None)?;
            Self::finite(self.solution(z_over_d, climb, collectives, &state, report))
        };
        let newton = || -> Result<CoaxialSolution<T>, SolveError> {
            let mut problem = MonolithicResidual::at_collectives(self, collectives, z_over_d, climb);
            let x0 = self.isolated_start(collectives, climb, settings, &problem, None)?;
            let out = Self::run_newton(&mut problem, &x0, settings)?;
            let state = Self::monolithic_state(&mut problem, &out.x)?;
            Self::finite(self.solution(z_over_d, climb, collectives, &state, Self::no_sweeps()))
        };
        match settings.method {
            CoaxialMethod::Nested => nested().map(|s| (s, SolvedBy::Nested)),
            CoaxialMethod::Newton => newton().map(|s| (s, SolvedBy::Newton)),
            CoaxialMethod::NestedThenNewton => match nested() {
                Ok(s) => Ok((s, SolvedBy::Nested)),
                Err(e @ SolveError::Input(_)) => Err(e),
                Err(first) => newton().map(|s| (s, SolvedBy::NewtonFallback)).map_err(|second| {
                    SolveError::FallbackFailed {
                        nested: Box::new(first),
                        newton: Box::new(second),
                    }
                }),
            },
            CoaxialMethod::NewtonThenNested => match newton() {
                Ok(s) => Ok((s, SolvedBy::Newton)),
                Err(e @ SolveError::Input(_)) => Err(e),
                Err(first) => nested().map(|s| (s, SolvedBy::NestedFallback)).map_err(|second| {
                    SolveError::FallbackFailed {
                        nested: Box::new(second),
                        newton: Box::new(first),
                    }
                }),
            },
        }
    }

    /// The coupling report of a monolithic solve: no sweeps.
    fn no_sweeps() -> CouplingReport<T> {
        CouplingReport {
            sweeps: 0,
            delta_ct: T::zero(),
            delta_cp: T::zero(),
        }
    }

    /// A cold start for the monolithic solve: each rotor's isolated
    /// inflow at its collective (SPEC §5), then the collectives. `known` is
    /// the upper rotor's isolated inflow at `collectives[0]` when the caller
    /// has it (the reference rotor at C_T,req/2).
    fn isolated_start<S, R>(
        &self,
        collectives: [T; 2],
        climb: T,
        settings: &SolverSettings<T, S>,
        problem: &R,
        known: Option<&[T]>,
    ) -> Result<Vec<T>, SolveError>
    where
        R: Residual<T>,
    {
        let mut x = match known.filter(|v| v.len() == self.upper.grid().len()) {
            Some(inflow) => inflow.to_vec(),
            None => {
                self.upper
                    .solve_isolated(collectives[0], climb, settings)?
                    .sections
                    .inflow
            }
        };
        if self.lower.geometry() == self.upper.geometry() && collectives[0] == collectives[1] {
            x.extend_from_within(..);
        } else {
            let lower = self.lower.solve_isolated(collectives[1], climb, settings)?;
            x.extend_from_slice(&lower.sections.inflow);
        }
        if problem.dim() == x.len() + 2 {
            x.extend_from_slice(&collectives);
        }
        Ok(x)
    }

    /// The monolithic solve's cold start when both rotors have the same
    /// geometry: each rotor at the inflow and collective of the 2N_b-blade
    /// reference rotor trimmed to the total thrust C_T,req. It is nearer the
    /// coaxial solution than the N_b-blade rotor at C_T,req/2 (whose inflow
    /// is well below the lower rotor's in the upper wake): on the built-in
    /// case Newton takes 4 iterations from it at C_T,req 0.004 and 0.014,
    /// Z/d 0.05, 0.25 and 1, against 4-5 from the half-thrust rotor.
    /// `None` otherwise (then [`Self::isolated_start`]).
    fn doubled_start(&self, reference: &ReferenceRotors<T>) -> Option<Vec<T>> {
        let inflow = &reference.inflow_double_blades;
        if self.lower.geometry() != self.upper.geometry() || inflow.len() != self.upper.grid().len() {
            return None;
        }
        let theta = reference.collective_double_blades_deg.to_radians();
        let mut x = Vec::with_capacity(2 * inflow.len() + 2);
        x.extend_from_slice(inflow);
        x.extend_from_slice(inflow);
        x.extend_from_slice(&[theta, theta]);
        Some(x)
    }

    /// Newton on the monolithic system; an error unless it converged.
    fn run_newton<S, R: Residual<T>>(
        problem: &mut R,
        x0: &[T],
        settings: &SolverSettings<T, S>,
    ) -> Result<crate::traits::TrimOutcome<T>, SolveError> {
        let out = settings.newton.solve(problem, x0);
        if out.stop != StopReason::Converged {
            return Err(SolveError::TrimNotConverged {
                problem: "coaxial monolithic Newton",
                reason: out.stop,
                iterations: out.iterations,
                evaluations: out.evaluations,
                residual_norm: out.residual_norm.to_f64(),
                tolerance: settings.newton.tolerance.max(problem.noise_floor()).to_f64(),
            });
        }
        Ok(out)
    }

    fn monolithic_state(
        problem: &mut MonolithicResidual<'_, T, P, L, W, C>,
        x: &[T],
    ) -> Result<CoaxialState<T>, SolveError> {
        problem.state(x).map_err(|e| SolveError::NonFinite {
            what: e.reason,
            sweeps: 0,
        })
    }

    /// How many lower stations lie inside the upper wake of contraction
    /// `k` (r ≤ K_u r_tip, as in the lower rotor's residual).
    fn stations_in_upper_wake(&self, k: T) -> usize {
        let edge = k * self.upper.grid().tip_radius;
        self.lower.grid().r.iter().filter(|r| **r <= edge).count()
    }

    /// The isolated reference rotors of SPEC §10 at C_T,req and climb λ_c.
    pub fn reference_rotors<S: TrimSolver<T>>(
        &self,
        ct_required: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<ReferenceRotors<T>, SolveError> {
        check_thrust(ct_required)?;
        check_climb(climb)?;
        let half = T::constant(0.5);
        let single = self.upper.trim_isolated(half * ct_required, climb, settings)?;
        let doubled = self
            .upper
            .with_blades(2 * self.upper.geometry().blades())?
            .trim_isolated(ct_required, climb, settings)?;
        Ok(ReferenceRotors {
            cp_induced_double_blades: doubled.performance.cp_induced,
            cp_induced_half_thrust: single.performance.cp_induced,
            fm_half_thrust: single.performance.fm,
            collective_half_thrust_deg: single.performance.collective_deg,
            inflow_half_thrust: single.sections.inflow,
            collective_double_blades_deg: doubled.performance.collective_deg,
            inflow_double_blades: doubled.sections.inflow,
        })
    }

    /// Loss and interference factors (SPEC §10, eqs. 26-27).
    fn loss_factors(
        ct_required: T,
        sol: &CoaxialSolution<T>,
        reference: &ReferenceRotors<T>,
    ) -> LossFactors<T> {
        let pi_coax = sol.upper.cp_induced + sol.lower.cp_induced;
        let pi_single = reference.cp_induced_half_thrust;
        let ratio_u = positive_ratio(sol.upper.cp_induced, pi_single);
        let ratio_l = positive_ratio(sol.lower.cp_induced, pi_single);
        let half_ct = (T::constant(0.5) * ct_required).pow_three_halves();
        let kappa = |ratio: Option<T>, ct: T| {
            if ct > T::zero() {
                ratio.and_then(|r| positive_ratio(r * half_ct, ct.pow_three_halves()))
            } else {
                None
            }
        };
        LossFactors {
            kappa_sep: positive_ratio(pi_coax, reference.cp_induced_double_blades),
            kappa_int: positive_ratio(pi_coax, T::constant(2.0) * pi_single),
            induced_power_ratio_upper: ratio_u,
            induced_power_ratio_lower: ratio_l,
            kappa_upper: kappa(ratio_u, sol.upper.ct),
            kappa_lower: kappa(ratio_l, sol.lower.ct),
        }
    }

    /// The collectives a cold trim starts from: the reference rotor at
    /// C_T,req/2 for the upper rotor, and for the lower rotor too when it
    /// has the same geometry (else its own isolated trim).
    fn cold_collectives<S: TrimSolver<T>>(
        &self,
        ct_required: T,
        climb: T,
        reference: &ReferenceRotors<T>,
        settings: &SolverSettings<T, S>,
    ) -> Result<[T; 2], SolveError> {
        let tu = reference.collective_half_thrust_deg.to_radians();
        let tl = if self.lower.geometry() == self.upper.geometry() {
            tu
        } else {
            let half = T::constant(0.5) * ct_required;
            self.lower
                .trim_isolated(half, climb, settings)?
                .performance
                .collective_deg
                .to_radians()
        };
        Ok([tu, tl])
    }

    /// One trimmed point by the method the settings ask for: a warm start
    /// (from the previous point of a sweep) is tried first, then a cold
    /// one; with [`CoaxialMethod::NestedThenNewton`] a failed nested solve
    /// goes on to Newton, with [`CoaxialMethod::NewtonThenNested`] (the
    /// default) a failed Newton solve goes on to the nested one.
    #[allow(clippy::too_many_arguments)]
    fn trim_point<S: TrimSolver<T>>(
        &self,
        target: TrimTarget<T>,
        ct_required: T,
        z_over_d: T,
        climb: T,
        warm: Option<([T; 2], &CoaxialState<T>)>,
        reference: &ReferenceRotors<T>,
        settings: &SolverSettings<T, S>,
        workspace: &Cell<MonolithicWorkspace<T>>,
    ) -> Result<(CoaxialTrim<T>, CoaxialState<T>), SolveError> {
        type Attempt<'s, T> =
            &'s dyn for<'w> Fn(TrimStart<'w, T>) -> Result<(CoaxialTrim<T>, CoaxialState<T>), SolveError>;
        let warm_then_cold = |attempt: Attempt<'_, T>| match warm {
            Some((x, s)) => attempt(TrimStart::Warm(x, s)).or_else(|_| attempt(TrimStart::Cold)),
            None => attempt(TrimStart::Cold),
        };
        let nested = || {
            warm_then_cold(&|start| {
                self.trim_nested(target, ct_required, z_over_d, climb, start, reference, settings)
            })
        };
        let newton = |by: SolvedBy| {
            warm_then_cold(&|start| {
                self.trim_newton(
                    target,
                    ct_required,
                    z_over_d,
                    climb,
                    start,
                    reference,
                    settings,
                    by,
                    workspace,
                )
            })
        };
        match settings.method {
            CoaxialMethod::Nested => nested(),
            CoaxialMethod::Newton => newton(SolvedBy::Newton),
            CoaxialMethod::NestedThenNewton => match nested() {
                Ok(r) => Ok(r),
                Err(e @ SolveError::Input(_)) => Err(e),
                Err(first) => newton(SolvedBy::NewtonFallback).map_err(|second| SolveError::FallbackFailed {
                    nested: Box::new(first),
                    newton: Box::new(second),
                }),
            },
            CoaxialMethod::NewtonThenNested => match newton(SolvedBy::Newton) {
                Ok(r) => Ok(r),
                Err(e @ SolveError::Input(_)) => Err(e),
                Err(first) => nested()
                    .map(|(mut t, s)| {
                        t.trim.solved_by = SolvedBy::NestedFallback;
                        (t, s)
                    })
                    .map_err(|second| SolveError::FallbackFailed {
                        nested: Box::new(second),
                        newton: Box::new(first),
                    }),
            },
        }
    }

    /// A trimmed point with its loss factors.
    fn trimmed(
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

    /// The monolithic Newton trim of one point.
    #[allow(clippy::too_many_arguments)]
    fn trim_newton<S: TrimSolver<T>>(
        &self,
        target: TrimTarget<T>,
        ct_required: T,
        z_over_d: T,
        climb: T,
        start: TrimStart<'_, T>,
        reference: &ReferenceRotors<T>,
        settings: &SolverSettings<T, S>,
        solved_by: SolvedBy,
        workspace: &Cell<MonolithicWorkspace<T>>,
    ) -> Result<(CoaxialTrim<T>, CoaxialState<T>), SolveError> {
        let mut problem = MonolithicResidual::trimmed(self, target, ct_required, z_over_d, climb)
            .with_workspace(workspace.take());
        let result = self.trim_newton_in(
            &mut problem,
            ct_required,
            z_over_d,
            climb,
            start,
            reference,
            settings,
            solved_by,
        );
        workspace.set(problem.into_workspace());
        result
    }

    /// [`Self::trim_newton`] on its residual.
    #[allow(clippy::too_many_arguments)]
    fn trim_newton_in<S: TrimSolver<T>>(
        &self,
        problem: &mut MonolithicResidual<'_, T, P, L, W, C>,
        ct_required: T,
        z_over_d: T,
        climb: T,
        start: TrimStart<'_, T>,
        reference: &ReferenceRotors<T>,
        settings: &SolverSettings<T, S>,
        solved_by: SolvedBy,
    ) -> Result<(CoaxialTrim<T>, CoaxialState<T>), SolveError> {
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
        let solution = Self::finite(self.solution(z_over_d, climb, collectives, &state, Self::no_sweeps()))?;
        let trim = TrimReport {
            solved_by,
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
    /// trim solver (SPEC §8-9).
    #[allow(clippy::too_many_arguments)]
    fn trim_nested<S: TrimSolver<T>>(
        &self,
        target: TrimTarget<T>,
        ct_required: T,
        z_over_d: T,
        climb: T,
        start: TrimStart<'_, T>,
        reference: &ReferenceRotors<T>,
        settings: &SolverSettings<T, S>,
    ) -> Result<(CoaxialTrim<T>, CoaxialState<T>), SolveError> {
        let (x0, state) = match start {
            TrimStart::Warm(x, s) => (x, s.clone()),
            TrimStart::Cold => (
                self.cold_collectives(ct_required, climb, reference, settings)?,
                self.unloaded_state(climb),
            ),
        };
        let mut problem = CoaxialTrimResidual {
            rotor: self,
            target,
            ct_required,
            z_over_d,
            climb,
            settings,
            good: state.clone(),
            state,
            history: Vec::new(),
            sweeps: 0,
            last_error: None,
        };
        let out = settings.trim.solve(&mut problem, &x0);
        if out.stop != StopReason::Converged {
            if let (StopReason::StartFailed(_), Some(e)) = (&out.stop, problem.last_error.take()) {
                return Err(e);
            }
            return Err(SolveError::TrimNotConverged {
                problem: "coaxial",
                reason: out.stop,
                iterations: out.iterations,
                evaluations: out.evaluations,
                residual_norm: out.residual_norm.to_f64(),
                tolerance: settings.trim.tolerance().max(problem.noise_floor()).to_f64(),
            });
        }
        let collectives = [out.x[0], out.x[1]];
        let mut state = problem.good;
        let mut history = problem.history;
        let report = self.couple(
            collectives,
            z_over_d,
            climb,
            settings,
            &mut state,
            Some(&mut history),
        )?;
        let sweeps = problem.sweeps + report.sweeps;
        let solution = Self::finite(self.solution(z_over_d, climb, collectives, &state, report))?;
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

    /// Trims the pair to torque balance and total thrust C_T,req at Z/d and
    /// climb ratio λ_c (SPEC §9), starting from the isolated rotors trimmed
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
        Self::check_point(z_over_d, climb)?;
        let reference = self.reference_rotors(ct_required, climb, settings)?;
        self.trim_point(
            target,
            ct_required,
            z_over_d,
            climb,
            None,
            &reference,
            settings,
            &Cell::default(),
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
        let ct = solution.upper.ct + solution.lower.ct;
        let reference = self.reference_rotors(ct, climb, settings)?;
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

    /// Trims at each separation in turn, each point warm-started from the
    /// last one that trimmed (and retried cold if that fails). Points that
    /// cannot be trimmed are listed in `failures`; the rest go on.
    pub fn sweep<S: TrimSolver<T>>(
        &self,
        ct_required: T,
        climb: T,
        z_over_d: &[T],
        settings: &SolverSettings<T, S>,
    ) -> Result<Sweep<T>, SolveError> {
        self.sweep_observed(
            TrimTarget::TorqueBalance,
            ct_required,
            climb,
            z_over_d,
            settings,
            |_, _| {},
        )
    }

    /// [`CoaxialRotor::sweep`], calling `observe(index, trimmed)` after each
    /// point (for progress reporting).
    pub fn sweep_observed<S: TrimSolver<T>>(
        &self,
        target: TrimTarget<T>,
        ct_required: T,
        climb: T,
        z_over_d: &[T],
        settings: &SolverSettings<T, S>,
        mut observe: impl FnMut(usize, bool),
    ) -> Result<Sweep<T>, SolveError> {
        target.check()?;
        check_thrust(ct_required)?;
        check_climb(climb)?;
        for (i, z) in z_over_d.iter().enumerate() {
            Self::check_point(*z, climb).map_err(|e| InputError::new(format!("z_over_d[{i}]"), e.problem))?;
        }
        let reference = self.reference_rotors(ct_required, climb, settings)?;
        let mut sweep = Sweep {
            ct_required,
            climb_ratio: climb,
            points: Vec::with_capacity(z_over_d.len()),
            failures: Vec::new(),
        };
        // One Newton work space for every point.
        let workspace = Cell::new(MonolithicWorkspace::default());
        // The last solved points (Z/d, collectives, state), oldest first,
        // at most `PREDICTOR_POINTS`: the last is the warm start, all of
        // them the Newton start's predictor.
        let mut solved: Vec<SolvedPoint<T>> = Vec::with_capacity(PREDICTOR_POINTS);
        let newton_first = matches!(
            settings.method,
            CoaxialMethod::Newton | CoaxialMethod::NewtonThenNested
        );
        for (index, &z) in z_over_d.iter().enumerate() {
            let predicted = if newton_first {
                // Extrapolate only across points whose upper wake covers
                // the same lower stations as the last one's: where the wake
                // edge crossed a station, the inflows have a kink.
                let covered = |p: &SolvedPoint<T>| self.stations_in_upper_wake(p.2.contraction);
                let last = solved.last().map(covered);
                let smooth = solved
                    .iter()
                    .rev()
                    .take_while(|p| Some(covered(p)) == last)
                    .count();
                predict_start(&solved[solved.len() - smooth..], z)
            } else {
                None
            };
            let warm = solved.last().map(|(_, x, s)| (*x, s));
            let start = predicted.as_ref().map(|(x, s)| (*x, s)).or(warm);
            let result = self.trim_point(
                target,
                ct_required,
                z,
                climb,
                start,
                &reference,
                settings,
                &workspace,
            );
            observe(index, result.is_ok());
            match result {
                Ok((point, state)) => {
                    let x = [
                        point.solution.upper.collective_deg.to_radians(),
                        point.solution.lower.collective_deg.to_radians(),
                    ];
                    if solved.len() == PREDICTOR_POINTS {
                        solved.remove(0);
                    }
                    solved.push((z, x, state));
                    sweep.points.push(point);
                }
                Err(e) => sweep.failures.push(SweepFailure {
                    z_over_d: z,
                    error: e.to_string(),
                }),
            }
        }
        Ok(sweep)
    }
}

/// Points a sweep's Newton start extrapolates from.
const PREDICTOR_POINTS: usize = 3;

/// A solved sweep point: Z/d, collectives, coupling state.
type SolvedPoint<T> = (T, [T; 2], CoaxialState<T>);

/// A sweep point's start from the points solved before it (oldest first):
/// the collectives and both rotors' inflows extrapolated in Z/d by the
/// Lagrange polynomial through them (quadratic through three points,
/// linear through two; the other state fields are the last point's).
/// `None` with fewer than two points, or unless the points and the new
/// one run one way, the new one at most twice the last spacing on.
fn predict_start<T: Real>(
    solved: &[(T, [T; 2], CoaxialState<T>)],
    z: T,
) -> Option<([T; 2], CoaxialState<T>)> {
    let n = solved.len();
    if n < 2 {
        return None;
    }
    let nodes: Vec<T> = solved.iter().map(|p| p.0).collect();
    let last_step = nodes[n - 1] - nodes[n - 2];
    let ahead = (z - nodes[n - 1]) / last_step;
    if !(ahead > T::zero() && ahead <= T::constant(2.0)) {
        return None;
    }
    if nodes.windows(2).any(|w| !((w[1] - w[0]) * last_step > T::zero())) {
        return None;
    }
    let weights: Vec<T> = (0..n)
        .map(|k| {
            (0..n)
                .filter(|&m| m != k)
                .fold(T::one(), |a, m| a * (z - nodes[m]) / (nodes[k] - nodes[m]))
        })
        .collect();
    let combine = |get: &dyn Fn(&SolvedPoint<T>) -> T| {
        solved
            .iter()
            .zip(&weights)
            .fold(T::zero(), |a, (p, w)| a + *w * get(p))
    };
    let collectives = [combine(&|p| p.1[0]), combine(&|p| p.1[1])];
    let mut state = solved[n - 1].2.clone();
    for (i, v) in state.upper.inflow.iter_mut().enumerate() {
        *v = combine(&|p| p.2.upper.inflow[i]);
    }
    for (i, v) in state.lower.inflow.iter_mut().enumerate() {
        *v = combine(&|p| p.2.lower.inflow[i]);
    }
    Some((collectives, state))
}

/// The trim residual F = [C_Qu − C_Ql, C_Tu + C_Tl − C_T,req] (eq. 22).
struct CoaxialTrimResidual<'a, T: Real, P, L, W, C, S> {
    rotor: &'a CoaxialRotor<T, P, L, W, C>,
    target: TrimTarget<T>,
    ct_required: T,
    z_over_d: T,
    climb: T,
    settings: &'a SolverSettings<T, S>,
    /// The state being iterated.
    state: CoaxialState<T>,
    /// The state of the last successful evaluation (the next one's start).
    good: CoaxialState<T>,
    history: Vec<CouplingSample<T>>,
    sweeps: usize,
    last_error: Option<SolveError>,
}

impl<T, P, L, W, C, S> Residual<T> for CoaxialTrimResidual<'_, T, P, L, W, C, S>
where
    T: Real,
    P: Polar<T> + Clone,
    L: TipLoss<T> + Clone,
    W: WakeContraction<T>,
    C: CoaxialCoupling<T>,
{
    fn dim(&self) -> usize {
        2
    }

    /// Four times the coupling's C_T tolerance in force: F's noise from
    /// stopping the coupling iteration (only above 1e-8 in f32).
    fn noise_floor(&self) -> T {
        T::constant(4.0) * self.settings.coupling.effective(self.ct_required, T::zero()).0
    }

    fn evaluate(&mut self, x: &[T], f: &mut [T]) -> Result<(), ResidualFailure> {
        let collectives = [x[0], x[1]];
        if check_collective("collective", x[0]).is_err() || check_collective("collective", x[1]).is_err() {
            return Err(ResidualFailure {
                reason: "collective beyond ±90°".into(),
            });
        }
        match self.rotor.couple(
            collectives,
            self.z_over_d,
            self.climb,
            self.settings,
            &mut self.state,
            Some(&mut self.history),
        ) {
            Ok(report) => {
                self.sweeps += report.sweeps;
                self.good.copy_from(&self.state);
                f[0] = self.target.residual(&self.state.upper, &self.state.lower);
                f[1] = self.state.upper.ct + self.state.lower.ct - self.ct_required;
                Ok(())
            }
            Err(e) => {
                self.state.copy_from(&self.good);
                let reason = e.to_string();
                self.last_error = Some(e);
                Err(ResidualFailure { reason })
            }
        }
    }
}

impl<T, P, L, W, C> CoaxialRotor<T, P, L, W, C>
where
    T: Real,
    P: Polar<T> + Clone + Sync,
    L: TipLoss<T> + Clone + Sync,
    W: WakeContraction<T> + Sync,
    C: CoaxialCoupling<T> + Sync,
{
    /// One [`CoaxialRotor::sweep`] per required thrust, run on up to
    /// `threads` threads (each sweep stays sequential, so its warm starts
    /// are kept). Results are in the order of `ct_required`; the first
    /// input error is returned.
    pub fn sweeps<S: TrimSolver<T> + Sync>(
        &self,
        ct_required: &[T],
        climb: T,
        z_over_d: &[T],
        settings: &SolverSettings<T, S>,
        threads: usize,
    ) -> Result<Vec<Sweep<T>>, SolveError> {
        use std::sync::Mutex;
        use std::sync::atomic::{AtomicUsize, Ordering};
        let next = AtomicUsize::new(0);
        type Slot<T> = Option<Result<Sweep<T>, SolveError>>;
        let results: Mutex<Vec<Slot<T>>> = Mutex::new((0..ct_required.len()).map(|_| None).collect());
        let work = || {
            loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(&ct) = ct_required.get(i) else { break };
                let r = self.sweep(ct, climb, z_over_d, settings);
                if let Ok(mut guard) = results.lock() {
                    guard[i] = Some(r);
                }
            }
        };
        let threads = threads.clamp(1, ct_required.len().max(1));
        if threads == 1 {
            work();
        } else {
            std::thread::scope(|scope| {
                for _ in 0..threads {
                    scope.spawn(work);
                }
            });
        }
        let results = results.into_inner().unwrap_or_else(|e| e.into_inner());
        results
            .into_iter()
            .map(|r| r.unwrap_or_else(|| Err(InputError::new("threads", "a worker thread stopped").into())))
            .collect()
    }
}
