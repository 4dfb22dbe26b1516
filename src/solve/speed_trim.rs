//! The trim by speed at fixed pitch, as a coaxial drone's motors trim it:
//! both rotors' speeds to torque balance and a total thrust, or one scale
//! on both (their ratio held) to the thrust.
//!
//! The unknowns are the two rotors' speeds as multiples x_u, x_l of a
//! reference pair of speeds (Ω_0 for the upper rotor, s_0 Ω_0 for the
//! lower). Each evaluation is a whole fixed-pitch solve at the trial
//! speeds, which the caller supplies (a pair with speed ratio s = s_0 x_l/x_u
//! at climb ratio λ_c/x_u, or a case rebuilt at those speeds where its
//! polars depend on the Reynolds number). With the trial's coefficients by
//! its own upper Ω_u R = x_u Ω_0 R, the residual is
//!
//! ```text
//! F_1 = (C_Qu − C_Ql)/(|C_Qu| + |C_Ql|),  F_2 = (x_u² (C_Tu + C_Tl) − C_T,req)/C_T,req,
//! ```
//!
//! C_Q = C_P/s for the lower rotor, C_T,req by Ω_0 R (x_u² C_T is a thrust
//! coefficient by Ω_0 R). `hold_ratio` keeps x_l = x_u and solves F_2
//! alone. Both residuals are relative, solved to
//! ‖F‖₂ < [`SPEED_TRIM_TOLERANCE`] by the trim layer's [`Broyden`] from
//! x = 1 (its Jacobian by finite differences at the start, then updated).

use super::CoaxialSolution;
use crate::error::{InputError, SolveError};
use crate::traits::{Residual, ResidualFailure, StopReason, TrimSolver};
use crate::trim::Broyden;

/// The speed trim's ‖F‖₂ tolerance: its residuals are relative, the torque
/// difference over the torques' sum and the thrust error over the thrust,
/// so both are met to about 1e-10 of their size.
pub const SPEED_TRIM_TOLERANCE: f64 = 1e-10;

/// A speed trim's outcome: the speeds found and how the root finder went.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedTrimReport {
    /// The speeds found as multiples [x_u, x_l] of the reference speeds.
    pub speeds: [f64; 2],
    /// The lower rotor's speed over the upper's at the speeds found.
    pub speed_ratio: f64,
    /// Accepted iterations of the root finder.
    pub iterations: usize,
    /// Residual evaluations, each a whole fixed-pitch solve.
    pub evaluations: usize,
}

/// What a speed trim asks of one trial.
struct SpeedResidual<F, S> {
    solve: F,
    ratio: f64,
    ct_required: f64,
    hold_ratio: bool,
    /// The last solved trial: its speeds and what the caller's solve gave.
    last: Option<([f64; 2], S)>,
    /// Why the last failed trial failed.
    failure: Option<String>,
}

impl<F, S> SpeedResidual<F, S>
where
    F: FnMut([f64; 2], f64) -> Result<S, String>,
    S: AsRef<CoaxialSolution<f64>>,
{
    fn speeds(&self, x: &[f64]) -> [f64; 2] {
        if self.hold_ratio {
            [x[0], x[0]]
        } else {
            [x[0], x[1]]
        }
    }

    fn solve_at(&mut self, x: [f64; 2]) -> Result<S, String> {
        if !(x[0] > 0.0 && x[1] > 0.0) {
            return Err(format!("a trial speed multiple {x:?} is not positive"));
        }
        (self.solve)(x, self.ratio * x[1] / x[0])
    }
}

impl<F, S> Residual<f64> for SpeedResidual<F, S>
where
    F: FnMut([f64; 2], f64) -> Result<S, String>,
    S: AsRef<CoaxialSolution<f64>>,
{
    fn dim(&self) -> usize {
        if self.hold_ratio { 1 } else { 2 }
    }

    fn evaluate(&mut self, x: &[f64], f: &mut [f64]) -> Result<(), ResidualFailure> {
        let speeds = self.speeds(x);
        let solved = self.solve_at(speeds).map_err(|reason| {
            self.failure = Some(reason.clone());
            ResidualFailure { reason }
        })?;
        let sol = solved.as_ref();
        let s = self.ratio * speeds[1] / speeds[0];
        let (u, l) = (&sol.upper, &sol.lower);
        let thrust = (speeds[0] * speeds[0] * (u.ct + l.ct) - self.ct_required) / self.ct_required;
        if self.hold_ratio {
            f[0] = thrust;
        } else {
            let (qu, ql) = (u.cp, l.cp / s);
            f[0] = (qu - ql) / (qu.abs() + ql.abs()).max(f64::MIN_POSITIVE);
            f[1] = thrust;
        }
        self.last = Some((speeds, solved));
        Ok(())
    }
}

/// Trims a fixed-pitch pair by its speeds to `ct_required` (by the
/// reference upper speed Ω_0 R): with torque balance, or with the speed
/// ratio held (`hold_ratio`). `ratio` is the reference speeds' ratio s_0 =
/// Ω_l/Ω_u; `solve(x, s)` solves the pair at speed multiples x = [x_u, x_l]
/// (speed ratio s = s_0 x_l/x_u), its coefficients by x_u Ω_0 R. Returns
/// the report and the last solve, at the speeds found.
pub fn trim_by_speeds<F, S>(
    ratio: f64,
    ct_required: f64,
    hold_ratio: bool,
    solve: F,
) -> Result<(SpeedTrimReport, S), SolveError>
where
    F: FnMut([f64; 2], f64) -> Result<S, String>,
    S: AsRef<CoaxialSolution<f64>>,
{
    crate::checks::positive("speed trim: thrust", ct_required)?;
    crate::checks::positive("speed trim: speed ratio", ratio)?;
    let mut problem = SpeedResidual {
        solve,
        ratio,
        ct_required,
        hold_ratio,
        last: None,
        failure: None,
    };
    let solver = Broyden {
        tolerance: SPEED_TRIM_TOLERANCE,
        max_step: 0.2,
        ..Broyden::default()
    };
    let start = vec![1.0; problem.dim()];
    let out = solver.solve(&mut problem, &start);
    if let (StopReason::StartFailed(_), Some(why)) = (&out.stop, &problem.failure) {
        let why = format!("cannot solve the pair at its starting speeds: {why}");
        return Err(InputError::new("speed trim", why).into());
    }
    let out = super::converged("speed", out, SPEED_TRIM_TOLERANCE)?;
    let speeds = problem.speeds(&out.x);
    let solved = match problem.last.take() {
        Some((at, s)) if at == speeds => s,
        _ => problem
            .solve_at(speeds)
            .map_err(|e| SolveError::from(InputError::new("speed trim", e)))?,
    };
    let report = SpeedTrimReport {
        speeds,
        speed_ratio: ratio * speeds[1] / speeds[0],
        iterations: out.iterations,
        evaluations: out.evaluations,
    };
    Ok((report, solved))
}

impl AsRef<CoaxialSolution<f64>> for CoaxialSolution<f64> {
    fn as_ref(&self) -> &CoaxialSolution<f64> {
        self
    }
}

impl AsRef<CoaxialSolution<f64>> for super::CoaxialTrim<f64> {
    fn as_ref(&self) -> &CoaxialSolution<f64> {
        &self.solution
    }
}

impl<P, L, W, C> crate::models::CoaxialRotor<f64, P, L, W, C>
where
    P: crate::traits::Polar<f64> + Clone,
    L: crate::traits::TipLoss<f64> + Clone,
    W: crate::traits::WakeContraction<f64> + Clone,
    C: crate::traits::CoaxialCoupling<f64> + Clone,
{
    /// Trims the pair at fixed `collectives` (radians) by its speeds
    /// ([`trim_by_speeds`]) to `ct_required` (by the upper rotor's present
    /// Ω R) at Z/d and climb ratio λ_c (by the same Ω R; the climb speed
    /// is held as the speeds change): both speeds to torque balance, or
    /// with `hold_ratio` one scale on both. The reference speeds are the
    /// pair's present ones (its [`speed_ratio`](Self::speed_ratio)). For
    /// polars that do not depend on the Reynolds number (the speeds then
    /// enter only through their ratio and λ_c); a case whose polars do is
    /// rebuilt at each trial speed by [`crate::case::Case::trim_speeds`].
    /// Returns the report and the solution at the speeds found, its
    /// coefficients by the upper rotor's Ω R found.
    pub fn trim_speeds<S>(
        &self,
        collectives: [f64; 2],
        ct_required: f64,
        (z_over_d, climb): (f64, f64),
        hold_ratio: bool,
        settings: &super::SolverSettings<f64, S>,
    ) -> Result<(SpeedTrimReport, CoaxialSolution<f64>), SolveError>
    where
        S: TrimSolver<f64>,
    {
        super::point::check_point(z_over_d, climb)?;
        trim_by_speeds(self.speed_ratio(), ct_required, hold_ratio, |x, s| {
            let pair = self.clone().with_speed_ratio(s).map_err(|e| e.to_string())?;
            pair.solve_at_collectives(collectives, z_over_d, climb / x[0], settings)
                .map_err(|e| e.to_string())
        })
    }
}
