//! Sweeps over separation: each point trimmed in turn, warm-started from
//! the last, its Newton start extrapolated along the sweep; and several
//! sweeps (one per required thrust) on threads.

use super::point::check_point;
use super::results::{Sweep, SweepFailure};
use super::settings::{CoaxialMethod, SolverSettings};
use super::starts::{PREDICTOR_POINTS, SolvedPoint, predict_start};
use crate::checks::{check_climb, check_thrust};
use crate::error::{InputError, SolveError};
use crate::formulation::TrimTarget;
use crate::formulation::monolithic::MonolithicWorkspace;
use crate::models::CoaxialRotor;
use crate::traits::{CoaxialCoupling, Polar, Real, TipLoss, TrimSolver, WakeContraction};
use std::cell::Cell;

impl<T, P, L, W, C> CoaxialRotor<T, P, L, W, C>
where
    T: Real,
    P: Polar<T> + Clone,
    L: TipLoss<T> + Clone,
    W: WakeContraction<T>,
    C: CoaxialCoupling<T>,
{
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
            check_point(*z, climb).map_err(|e| InputError::new(format!("z_over_d[{i}]"), e.problem))?;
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
                true,
            );
            observe(index, result.is_ok());
            match result {
                Ok((point, kept)) => {
                    let x = [
                        point.solution.upper.collective_deg.to_radians(),
                        point.solution.lower.collective_deg.to_radians(),
                    ];
                    if solved.len() == PREDICTOR_POINTS {
                        solved.remove(0);
                    }
                    // Kept (asked for above).
                    if let Some(state) = kept {
                        solved.push((z, x, state));
                    }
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
