//! The paper's nested formulation: the coupling iteration (contract §8) that
//! solves the upper rotor (eq. 18), updates K_u from its thrust
//! (eqs. 20-21), then solves the lower rotor (eq. 19), sweep after sweep,
//! each rotor seeing the other's latest stations through the pair map;
//! and the trim problem (the paper's trim step 1; eq. 22 is its Jacobian)
//! with one coupling iteration per evaluation, for any trim solver
//! (`NestedTrim`).

use super::TrimTarget;
use crate::checks::collectives_in_range;
use crate::error::SolveError;
use crate::inflow::{
    CoaxialState, PairMap, RotorView, StationTolerance, lower_coefficients, lower_split_at,
    lower_split_correction, solve_rotor_stations, upper_split_at, upper_split_correction,
};
use crate::models::CoaxialRotor;
use crate::traits::{CoaxialCoupling, Polar, Real, Residual, ResidualFailure, TipLoss, WakeContraction};
use serde::{Deserialize, Serialize};

/// Convergence of the coupling iteration (contract §8).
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

/// C_T of both rotors after one coupling sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CouplingSample<T> {
    /// Upper rotor C_T.
    pub ct_upper: T,
    /// Lower rotor C_T.
    pub ct_lower: T,
}

/// How the coupling iteration (contract §8) ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CouplingReport<T> {
    /// Sweeps done.
    pub sweeps: usize,
    /// Largest |ΔC_T| over the last sweep.
    pub delta_ct: T,
    /// Largest |ΔC_P| over the last sweep.
    pub delta_cp: T,
}

impl<T, P, L, W, C> CoaxialRotor<T, P, L, W, C>
where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
    W: WakeContraction<T>,
    C: CoaxialCoupling<T>,
{
    /// A cold coupling state sized for this pair: both rotors unloaded.
    pub fn unloaded_state(&self, climb: T) -> CoaxialState<T> {
        CoaxialState::unloaded(self.upper.grid().len(), self.lower.grid().len(), climb)
    }

    /// The pair map at the state's K_u and separation Z/d.
    fn pair_map(&self, z_over_d: T, climb: T, state: &CoaxialState<T>) -> PairMap<T> {
        PairMap {
            climb,
            contraction: state.contraction,
            far_wake_contraction: self.far_wake_contraction(),
            separation_over_radius: T::constant(2.0) * z_over_d,
            edge: self.wake_edge(),
            beyond_wake: self.coupling.samples_beyond_upper_wake(),
        }
    }

    /// The split stations' corrections of C_T at a coupling state
    /// (`inflow::edge`): each rotor's crossed stations with their ΔC_T,
    /// upper then lower (none for a state without its stations).
    pub(crate) fn split_thrust(
        &self,
        (z_over_d, climb): (T, T),
        [theta_u, theta_l]: [T; 2],
        state: &CoaxialState<T>,
    ) -> [[Option<(usize, T)>; 2]; 2] {
        let (gu, gl) = (self.upper.grid(), self.lower.grid());
        if state.upper.inflow.len() != gu.len() || state.lower.inflow.len() != gl.len() {
            return [[None; 2]; 2];
        }
        let map = self.pair_map(z_over_d, climb, state);
        let (upper, lower) = (RotorView::of(gu, &state.upper), RotorView::of(gl, &state.lower));
        let c = &self.coupling;
        let thrust = |(k, d): (usize, [T; 3])| (k, d[0]);
        let u = upper_split_at(&map, (&self.upper, &lower), c, &state.upper.inflow, theta_u);
        let l = lower_split_at(&map, (&self.lower, &upper), c, &state.lower.inflow, theta_l);
        [u.map(|s| s.map(thrust)), [l.map(thrust), None]]
    }

    /// One upper-rotor pass of eq. 18 with the lower rotor's latest data.
    fn solve_upper(
        &self,
        theta: T,
        z_over_d: T,
        climb: T,
        station: &StationTolerance<T>,
        state: &mut CoaxialState<T>,
    ) {
        let map = self.pair_map(z_over_d, climb, state);
        let lower = RotorView::of(self.lower.grid(), &state.lower);
        let (gu, mut hint) = (self.upper.grid(), 0);
        let h = T::constant(0.5) * gu.dr;
        solve_rotor_stations(
            gu,
            self.upper.section_polars(),
            &self.upper.tip_loss,
            theta,
            station,
            &mut state.upper,
            |i, previous| {
                let sample = map.upper_sample((gu.r[i], h), previous, &lower, &mut hint);
                self.coupling.upper_station(&sample.input)
            },
        );
    }

    /// One lower-rotor pass of eq. 19 with the upper rotor's latest data.
    fn solve_lower(
        &self,
        theta: T,
        z_over_d: T,
        climb: T,
        station: &StationTolerance<T>,
        state: &mut CoaxialState<T>,
    ) {
        let map = self.pair_map(z_over_d, climb, state);
        let upper = RotorView::of(self.upper.grid(), &state.upper);
        let (gl, mut hint) = (self.lower.grid(), 0);
        let h = T::constant(0.5) * gl.dr;
        solve_rotor_stations(
            gl,
            self.lower.section_polars(),
            &self.lower.tip_loss,
            theta,
            station,
            &mut state.lower,
            |j, _| {
                let sample = map.lower_sample((gl.r[j], h), &upper, &mut hint);
                lower_coefficients(&self.coupling, &sample)
            },
        );
        // The station the upper wake's edge crosses, split at the edge.
        let d = lower_split_correction(
            &map,
            (&self.lower, &upper),
            &self.coupling,
            &state.lower.inflow,
            theta,
        );
        state.lower.ct += d[0];
        state.lower.cp_induced += d[1];
        state.lower.cp_profile += d[2];
    }

    /// The upper stations a lower span's edge crosses, split at the edge
    /// (`inflow::edge`), with the lower rotor's latest data: their
    /// correction of the upper rotor's sums. K_u stays the wake model's at
    /// the upper rotor's blade-element C_T.
    fn split_upper(&self, theta: T, z_over_d: T, climb: T, state: &mut CoaxialState<T>) {
        let map = self.pair_map(z_over_d, climb, state);
        let lower = RotorView::of(self.lower.grid(), &state.lower);
        let d = upper_split_correction(
            &map,
            (&self.upper, &lower),
            &self.coupling,
            &state.upper.inflow,
            theta,
        );
        state.upper.ct += d[0];
        state.upper.cp_induced += d[1];
        state.upper.cp_profile += d[2];
    }

    /// The coupling iteration (contract §8) at collectives (θ_u, θ_l), from the
    /// state given (cold or warm). Each sweep solves the upper rotor, updates
    /// K_u from its thrust, then solves the lower rotor. Converged when
    /// |ΔC_T| and |ΔC_P| of both rotors fall below the tolerances; the cap on
    /// sweeps and non-finite values end in an error.
    #[allow(clippy::too_many_arguments)]
    pub fn couple(
        &self,
        collectives: [T; 2],
        z_over_d: T,
        climb: T,
        tol: &CouplingTolerance<T>,
        station: &StationTolerance<T>,
        state: &mut CoaxialState<T>,
        mut history: Option<&mut Vec<CouplingSample<T>>>,
    ) -> Result<CouplingReport<T>, SolveError> {
        let [theta_u, theta_l] = collectives;
        let contraction = |ct_upper| {
            self.contraction(z_over_d, ct_upper, theta_u)
                .map_err(|what| SolveError::NonFinite { what, sweeps: 0 })
        };
        state.contraction = contraction(state.upper.ct)?;
        let station = StationTolerance {
            max_iterations: tol.station_iterations,
            ..*station
        };
        let (mut delta_ct, mut delta_cp) = (T::zero(), T::zero());
        for sweep in 1..=tol.max_sweeps {
            let before = [state.upper.ct, state.upper.cp(), state.lower.ct, state.lower.cp()];
            self.solve_upper(theta_u, z_over_d, climb, &station, state);
            if !(state.upper.ct.is_finite() && state.upper.cp().is_finite()) {
                return Err(SolveError::NonFinite {
                    what: "upper rotor C_T or C_P".into(),
                    sweeps: sweep,
                });
            }
            state.contraction = contraction(state.upper.ct)?;
            self.solve_lower(theta_l, z_over_d, climb, &station, state);
            self.split_upper(theta_u, z_over_d, climb, state);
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
}

/// The paper's trim problem (contract §9): the trim residual (step 1) at the
/// collectives x = [θ_u, θ_l], each evaluation a coupling iteration from
/// the last one's state.
pub(crate) struct NestedTrim<'a, T: Real, P, L, W, C> {
    pub(crate) rotor: &'a CoaxialRotor<T, P, L, W, C>,
    pub(crate) target: TrimTarget<T>,
    pub(crate) ct_required: T,
    pub(crate) z_over_d: T,
    pub(crate) climb: T,
    pub(crate) coupling: CouplingTolerance<T>,
    pub(crate) station: StationTolerance<T>,
    /// The state being iterated.
    pub(crate) state: CoaxialState<T>,
    /// The state of the last successful evaluation (the next one's start).
    pub(crate) good: CoaxialState<T>,
    pub(crate) history: Vec<CouplingSample<T>>,
    pub(crate) sweeps: usize,
    pub(crate) last_error: Option<SolveError>,
}

impl<T, P, L, W, C> Residual<T> for NestedTrim<'_, T, P, L, W, C>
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
        T::constant(4.0) * self.coupling.effective(self.ct_required, T::zero()).0
    }

    fn evaluate(&mut self, x: &[T], f: &mut [T]) -> Result<(), ResidualFailure> {
        let collectives = [x[0], x[1]];
        collectives_in_range(&collectives)?;
        match self.rotor.couple(
            collectives,
            self.z_over_d,
            self.climb,
            &self.coupling,
            &self.station,
            &mut self.state,
            Some(&mut self.history),
        ) {
            Ok(report) => {
                self.sweeps += report.sweeps;
                self.good.copy_from(&self.state);
                let (u, l) = (&self.state.upper, &self.state.lower);
                let (su, sl) = (self.rotor.upper.grid().speed, self.rotor.lower.grid().speed);
                let [first, thrust] = self.target.residual(
                    self.ct_required,
                    u.thrust_power().thrust_torque(su),
                    l.thrust_power().thrust_torque(sl),
                );
                (f[0], f[1]) = (first, thrust);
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
